// Sweeps whose cases run in parallel (--jobs), over MPI ranks, or as shards collected
// afterwards: every way must give the table a sequential run gives (the DEM is
// deterministic, so every figure but the wall time is the same to the last digit), and a
// case that fails must be reported in it without stopping the others.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::CliResult;
using bearingsim::app::testing::fresh_dir;
using nlohmann::json;

namespace {

const std::string kSmall =
    "--set rings.particles=3000 --set time.duration=0.0006 --set time.dt=2e-8 "
    "--set shaft.ramp_start=0.0001 --set shaft.ramp=0.0002 --set output.snapshots=[0.0005] "
    "--quiet";
const std::string kLoads = " --vary load.Fr=-2000,-8000,-4000 ";

// The table without its timing column: every other cell must agree exactly.
std::vector<std::string> table_without_wall_time(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  std::string line;
  int wall = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (wall < 0)
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "wall_s") wall = int(i);
    std::string kept;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (int(i) != wall) kept += cells[i] + ",";
    rows.push_back(kept);
  }
  return rows;
}

const std::vector<std::string>& sequential_table() {
  static const std::vector<std::string> table = [] {
    const fs::path out = fresh_dir("sweep_sequential");
    const CliResult r = cli("sweep " + kSmall + kLoads + "--out " + out.string());
    EXPECT_EQ(r.code, 0) << r.err;
    auto t = table_without_wall_time(out / "sweep.csv");
    fs::remove_all(out);
    return t;
  }();
  return table;
}

}  // namespace

TEST(SweepCases, TwoJobsGiveTheSequentialTable) {
  const auto& reference = sequential_table();
  ASSERT_EQ(reference.size(), 4u);  // header and three cases
  const fs::path out = fresh_dir("sweep_jobs2");
  const CliResult r = cli("sweep " + kSmall + kLoads + "--jobs 2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(table_without_wall_time(out / "sweep.csv"), reference);
  fs::remove_all(out);
}

TEST(SweepCases, ShardsCollectedGiveTheSequentialTable) {
  const auto& reference = sequential_table();
  const fs::path out = fresh_dir("sweep_shards");
  for (const char* shard : {"1/2", "0/2"}) {
    const CliResult r =
        cli("sweep " + kSmall + kLoads + "--shard " + shard + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(out / "sweep.csv")) << "a shard writes no table";
  }
  const CliResult r = cli("collect " + out.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(table_without_wall_time(out / "sweep.csv"), reference);
  fs::remove_all(out);
}

TEST(SweepCases, CollectReportsAMissingShard) {
  const fs::path out = fresh_dir("sweep_missing_shard");
  ASSERT_EQ(cli("sweep " + kSmall + kLoads + "--shard 0/2 --out " + out.string()).code, 0);
  const CliResult r = cli("collect " + out.string() + " --quiet");
  EXPECT_EQ(r.code, 3) << r.err;
  std::ifstream in(out / "sweep.json");
  const json table = json::parse(in);
  ASSERT_EQ(table["runs"].size(), 3u);
  EXPECT_EQ(table["runs"][0]["status"], "complete");
  EXPECT_EQ(table["runs"][1]["status"], "missing");  // case 1 is shard 1's
  EXPECT_EQ(table["runs"][2]["status"], "complete");
  EXPECT_FALSE(table["complete"].get<bool>());
  fs::remove_all(out);
}

TEST(SweepCases, BadShardAndJobsAreRefusedBeforeAnyRun) {
  const fs::path out = fresh_dir("sweep_bad_options");
  for (const char* option : {"--shard 2/2", "--shard x", "--jobs 0"}) {
    const CliResult r = cli("sweep " + kSmall + kLoads + option + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << option;
    EXPECT_NE(r.err.find(std::string(option).substr(0, 6)), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << option;
  }
}

TEST(SweepCases, AFailingCaseIsReportedAndTheOthersRun) {
  // ngspice-batch through an ngspice that always fails: that case fails at its first
  // sample; the native case after it must still run, in parallel or not.
  const fs::path bin = fresh_dir("sweep_failing_ngspice");
  fs::create_directories(bin);
  {
    std::ofstream script(bin / "ngspice");
    script << "#!/bin/sh\necho 'simulated failure' >&2\nexit 1\n";
  }
  fs::permissions(bin / "ngspice", fs::perms::owner_all);
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = fresh_dir(std::string("sweep_failing_") + jobs);
    const std::string cmd = "PATH=" + bin.string() + ":/usr/bin:/bin " +
                            std::string(BEARINGSIM_CLI) + " sweep " + kSmall +
                            " --vary electrical.backend=ngspice-batch,native --jobs " + jobs +
                            " --out " + out.string() + " >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << "jobs " << jobs;  // the failed case's exit code
    std::ifstream in(out / "sweep.json");
    const json table = json::parse(in);
    ASSERT_EQ(table["runs"].size(), 2u);
    EXPECT_EQ(table["runs"][0]["status"], "failed") << "jobs " << jobs;
    EXPECT_NE(table["runs"][0]["error"].get<std::string>().find("ngspice"), std::string::npos);
    EXPECT_EQ(table["runs"][1]["status"], "complete") << "jobs " << jobs;
    EXPECT_TRUE(table["runs"][1]["R_mean_ohm"].is_number());
    fs::remove_all(out);
  }
  fs::remove_all(bin);
}

#ifdef BEARINGSIM_MPIEXEC
TEST(SweepCases, ThreeMpiRanksGiveTheSequentialTable) {
  const auto& reference = sequential_table();
  const fs::path out = fresh_dir("sweep_mpi3");
  // Oversubscribed: CI has 2 cores; as root (CI) Open MPI needs to be told it may be.
  const CliResult r = [&] {
    const fs::path err = out.string() + ".err";
    const std::string cmd = "OMP_NUM_THREADS=1 " + std::string(BEARINGSIM_MPIEXEC) +
                            " --oversubscribe --allow-run-as-root -np 3 " +
                            std::string(BEARINGSIM_CLI) + " sweep " + kSmall + kLoads + "--out " +
                            out.string() + " >/dev/null 2>" + err.string();
    const int status = std::system(cmd.c_str());
    CliResult res;
    res.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    res.err.assign(std::istreambuf_iterator<char>(in), {});
    fs::remove(err);
    return res;
  }();
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(table_without_wall_time(out / "sweep.csv"), reference);
  fs::remove_all(out);
}
#endif

TEST(SweepCases, StudyWithTwoJobsGivesTheSameErrors) {
  // A study's errors (against the KINSOL equilibrium) do not depend on how its cases ran;
  // only the timings (and so the Pareto marks) may.
  const std::string scene =
      std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml";
  const std::string args = "study " + scene +
                           " --vary time.dt=2e-8,8e-8 --set rings.particles=3000 "
                           "--set output.effective_law=false --quiet";
  std::vector<json> tables;
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = fresh_dir(std::string("study_jobs") + jobs);
    const CliResult r = cli(args + " --jobs " + jobs + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(out / "study.json");
    tables.push_back(json::parse(in));
    fs::remove_all(out);
  }
  ASSERT_EQ(tables[0]["runs"].size(), 2u);
  ASSERT_EQ(tables[1]["runs"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const json& a = tables[0]["runs"][i];
    const json& b = tables[1]["runs"][i];
    EXPECT_EQ(a["status"], "complete");
    EXPECT_EQ(b["status"], "complete");
    for (const char* key : {"time.dt", "Qmax_N", "Qmax_error", "distribution_error", "error"})
      EXPECT_EQ(a[key], b[key]) << key;
  }
}

TEST(SweepCases, StudyCaseThatFailsHasNoErrorFigure) {
  // A case refused at set-up (a step above the stable limit) is a row with its status and
  // no error figure: an error of 0 would put the failed run on the Pareto front's best end.
  const std::string scene =
      std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml";
  const fs::path out = fresh_dir("study_failed_case");
  const CliResult r = cli("study " + scene +
                          " --vary time.dt=2e-8,1e-5 --set rings.particles=3000 "
                          "--set output.effective_law=false --quiet --out " +
                          out.string());
  EXPECT_EQ(r.code, 2) << r.err;  // the failed case's own code (bad input)
  std::ifstream in(out / "study.json");
  const json table = json::parse(in);
  ASSERT_EQ(table["runs"].size(), 2u);
  const json& good = table["runs"][0];
  const json& bad = table["runs"][1];
  EXPECT_EQ(good["status"], "complete");
  EXPECT_TRUE(good["error"].is_number());
  EXPECT_TRUE(good["pareto"].get<bool>());
  EXPECT_NE(bad["status"], "complete");
  EXPECT_TRUE(bad["error"].is_null()) << bad.dump();
  EXPECT_FALSE(bad["pareto"].get<bool>());
  fs::remove_all(out);
}
