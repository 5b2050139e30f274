// `bearingsim compare A B` (docs/commands.md): the table's numbers are the summaries' own,
// the relative differences are |a − b|/max(|a|, |b|) computed here from the JSON, exit 0
// within --rtol, 1 beyond, 2 with one line naming the bad argument.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::fresh_dir;
using nlohmann::json;

namespace {

const std::string kScene = std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml";
const std::string kQuick =
    " --quiet --set rings.particles=3000 --set time.duration=0.0003 --set time.dt=2e-8 ";

struct Output {
  int code = -1;
  std::string out;
};

Output run_compare(const std::string& args) {
  const std::string cmd = std::string(BEARINGSIM_CLI) + " compare " + args + " 2>/dev/null";
  Output r;
  FILE* pipe = popen(cmd.c_str(), "r");
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

json summary_of(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  return json::parse(in);
}

// The row of `quantity` in the table: A, B and the relative difference as printed.
bool row(const std::string& table, const std::string& quantity, double& a, double& b, double& rel,
         bool& marked) {
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string name;
    words >> name;
    if (name != quantity) continue;
    words >> a >> b >> rel;
    std::string mark;
    marked = bool(words >> mark) && mark == "*";
    return true;
  }
  return false;
}

}  // namespace

TEST(Compare, TablesTwoRunsAndExitsByTheTolerance) {
  const fs::path a = fresh_dir("compare_a"), b = fresh_dir("compare_b");
  ASSERT_EQ(cli("run " + kScene + kQuick + "--set load.Fr=-4000 --out " + a.string()).code, 0);
  ASSERT_EQ(cli("run " + kScene + kQuick + "--set load.Fr=-4400 --out " + b.string()).code, 0);
  const double qa = summary_of(a)["load_distribution"]["Qmax_N"].get<double>();
  const double qb = summary_of(b)["load_distribution"]["Qmax_N"].get<double>();
  const double expected = std::abs(qa - qb) / std::max(std::abs(qa), std::abs(qb));
  ASSERT_GT(expected, 0.01);  // 10 % more load: the top ball's load grows

  // A run against itself (folder and file): every number within any tolerance.
  const Output same = run_compare(a.string() + " " + (a / "summary.json").string());
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_NE(same.out.find(" 0 beyond"), std::string::npos) << same.out;

  const Output differ = run_compare(a.string() + " " + b.string());
  EXPECT_EQ(differ.code, 1);
  double ta = 0, tb = 0, rel = 0;
  bool marked = false;
  ASSERT_TRUE(row(differ.out, "load_distribution.Qmax_N", ta, tb, rel, marked)) << differ.out;
  EXPECT_NEAR(ta, qa, 1e-9 * qa);
  EXPECT_NEAR(tb, qb, 1e-9 * qb);
  EXPECT_NEAR(rel, expected, 2e-3 * expected);  // printed to 3 digits
  EXPECT_TRUE(marked);
  // Numbers that do not depend on the load agree: the ball count, the step.
  ASSERT_TRUE(row(differ.out, "time.dt_s", ta, tb, rel, marked));
  EXPECT_EQ(rel, 0.0);
  EXPECT_FALSE(marked);
  // Machine-dependent sections are not compared.
  EXPECT_EQ(differ.out.find("timing."), std::string::npos);
  EXPECT_EQ(differ.out.find("provenance"), std::string::npos);

  // A tolerance above every difference: exit 0; --differences lists only those beyond.
  EXPECT_EQ(run_compare(a.string() + " " + b.string() + " --rtol 1").code, 0);
  const Output only = run_compare(a.string() + " " + b.string() + " --differences");
  EXPECT_EQ(only.code, 1);
  EXPECT_EQ(only.out.find("time.dt_s"), std::string::npos);
  EXPECT_NE(only.out.find("load_distribution.Qmax_N"), std::string::npos);

  // Bad input: exit 2, one line naming the argument, nothing on stdout.
  const auto bad = [&](const std::string& args, const std::string& named) {
    const auto r = cli("compare " + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  bad(a.string() + " " + (a / "missing").string(), "B = ");
  bad((b / "missing").string() + " " + a.string(), "A = ");
  bad(a.string() + " " + b.string() + " --rtol -1", "--rtol");
  bad(a.string() + " " + b.string() + " --rtol abc", "--rtol");
  bad(a.string() + " " + b.string() + " --atol nan", "--atol");
  bad(a.string(), "B");
  const fs::path not_json = fresh_dir("compare_not_json");
  fs::create_directories(not_json);
  std::ofstream(not_json / "summary.json") << "{ not json";
  bad(a.string() + " " + not_json.string(), "not JSON");
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(not_json);
}
