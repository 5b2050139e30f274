// Fuzzing the input: mutated --set values and mutated scene files, each through
// `bearingsim scene` or a very short run. The only outcomes allowed are exit 0 (for a run:
// with a complete folder) or exit 2 with one line that names the key (for a scene file: one
// error line); never a crash, a hang, exit 3 on input, or a half-written folder.
// The generator is seeded (the seed is printed; BEARINGSIM_FUZZ_SEED replays it);
// docs/output.md records the counts.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "output/h5file.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::fresh_dir;

namespace {
// The cases each test runs; docs/output.md ("Fuzz test") quotes them
// (Fuzz.TheDocumentedCountsAreTheTestsOwn).
constexpr int set_cases = 300, scene_file_cases = 100, short_run_cases = 16;
}  // namespace

namespace {

// A fresh seed each run, printed with every failure; BEARINGSIM_FUZZ_SEED=N replays one.
unsigned fuzz_seed() {
  if (const char* fixed = std::getenv("BEARINGSIM_FUZZ_SEED"))
    return static_cast<unsigned>(std::strtoul(fixed, nullptr, 10));
  return std::random_device{}();
}

struct Outcome {
  int code = -1;  // 128 + signal if killed; -2 if it hung and was killed
  std::string out, err;
};

// Runs the CLI with `args` (no shell: values reach it byte for byte), stdout and stderr
// captured. After `timeout_s` it is sent `first_signal`; SIGINT asks a run to stop and keep
// what it has, so it gets 30 s more before SIGKILL (which counts as a hang).
Outcome run_cli(const std::vector<std::string>& args, double timeout_s = 60.0,
                int first_signal = SIGKILL) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) return {};
  // The child works in a scratch folder: a hostile relative path (rings.cache_dir = "-0.0")
  // is valid and is written to, and must land there, not where the tests were started.
  static const fs::path scratch = [] {
    const fs::path d = fresh_dir("fuzz_cwd");
    fs::create_directories(d);
    return d;
  }();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(scratch.c_str()) != 0) ::_exit(126);
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    std::vector<std::string> all = {BEARINGSIM_CLI};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  Outcome o;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  bool hung = false;
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0 && first_signal != SIGKILL) {
      ::kill(pid, first_signal);
      first_signal = SIGKILL;
      deadline += std::chrono::seconds(30);
      continue;
    }
    if (left <= 0) {
      hung = true;
      ::kill(pid, SIGKILL);
      break;
    }
    if (::poll(fds, 2, int(left)) <= 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP))) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n <= 0) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      } else {
        (i == 0 ? o.out : o.err).append(buffer, std::size_t(n));
      }
    }
  }
  for (const pollfd& p : fds)
    if (p.fd >= 0) ::close(p.fd);
  int status = 0;
  ::waitpid(pid, &status, 0);
  o.code = hung ? -2 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return o;
}

std::vector<std::string> scene_keys() {
  const Outcome o = run_cli({"keys"});
  std::vector<std::string> keys;
  std::istringstream in(o.out);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) keys.push_back(line.substr(0, eq));
  }
  return keys;
}

// Hostile values: wrong types, non-finite and extreme numbers, integers past 32 and 64 bits,
// unicode, long strings, paths, TOML syntax, control characters.
std::string hostile_value(std::mt19937& random) {
  static const std::vector<std::string> fixed = {"nan",
                                                 "-nan",
                                                 "inf",
                                                 "-inf",
                                                 "1e308",
                                                 "-1e308",
                                                 "1e400",
                                                 "1e-320",
                                                 "-0.0",
                                                 "0",
                                                 "-1",
                                                 "4294967305",
                                                 "9223372036854775807",
                                                 "9223372036854775808",
                                                 "-9223372036854775809",
                                                 "2147483648",
                                                 "1e94",
                                                 "-1e94",
                                                 "true",
                                                 "false",
                                                 "[]",
                                                 "[1, 2, 3]",
                                                 "[nan]",
                                                 "{a = 1}",
                                                 "\"\"",
                                                 "\"text\"",
                                                 "\"ünïcødé €😀\"",
                                                 "\"../../../../etc/passwd\"",
                                                 "\"/dev/null\"",
                                                 "\"a\nb\"",
                                                 "1\n2",
                                                 "\"\x01\x02\"",
                                                 "'single'",
                                                 "0x10",
                                                 "1_000",
                                                 "1979-05-27",
                                                 "\"power\"",
                                                 "\"cvode\"",
                                                 "\"ngspice\"",
                                                 "1e-30",
                                                 "3.5",
                                                 "-3.5",
                                                 "1.0e15",
                                                 "= 1",
                                                 "",
                                                 "\"6208\"",
                                                 "\"" + std::string(10000, 'x') + "\"",
                                                 std::string(5000, '9')};
  std::uniform_int_distribution<std::size_t> pick(0, fixed.size() + 2);
  const std::size_t i = pick(random);
  if (i < fixed.size()) return fixed[i];
  // A random number over 600 orders of magnitude, of either sign.
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  std::ostringstream os;
  os.precision(17);
  os << (random() % 2 ? -1.0 : 1.0) * std::pow(10.0, exponent(random));
  return os.str();
}

// A key as typed: mostly a real key, sometimes a mutated one.
std::string hostile_key(const std::vector<std::string>& keys, std::mt19937& random) {
  std::string key = keys[random() % keys.size()];
  switch (random() % 12) {
    case 0:
      key += "x";
      break;
    case 1:
      key = key.substr(0, key.size() - 1);
      break;
    case 2:
      key = "ünïcødé." + key;
      break;
    default:
      break;
  }
  return key;
}

bool names(const std::string& err, const std::string& key) {
  return err.find(key) != std::string::npos;
}

int lines(const std::string& s) {
  return int(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST(Fuzz, HostileSetValuesAreAcceptedOrRefusedWithOneLineNamingTheKey) {
  const unsigned seed = fuzz_seed();
  std::mt19937 random(seed);
  const std::vector<std::string> keys = scene_keys();
  ASSERT_GT(keys.size(), 50u);
  std::map<int, int> outcomes;
  const int cases = set_cases;
  for (int i = 0; i < cases; ++i) {
    const std::string key = hostile_key(keys, random);
    const std::string value = hostile_value(random);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", case " + std::to_string(i) + ": --set " + key +
                 "=" + value.substr(0, 80));
    const Outcome o = run_cli({"scene", "--set", key + "=" + value}, 20.0);
    ++outcomes[o.code];
    ASSERT_TRUE(o.code == 0 || o.code == 2) << o.code << ": " << o.err;
    if (o.code == 2) {
      EXPECT_EQ(lines(o.err), 1) << o.err;
      // The key, or the first part of it that is wrong (an unknown table).
      EXPECT_TRUE(names(o.err, key) || names(o.err, key.substr(0, key.find('.'))) ||
                  names(o.err, "--set"))
          << o.err;
    } else {
      EXPECT_TRUE(o.err.empty()) << o.err;
    }
  }
  std::printf("fuzz --set through `scene`: seed %u, %d cases: %d exit 0, %d exit 2\n", seed, cases,
              outcomes[0], outcomes[2]);
}

TEST(Fuzz, MutatedSceneFilesAreAcceptedOrRefusedWithOneLine) {
  const unsigned seed = fuzz_seed();
  std::mt19937 random(seed);
  const std::string base = run_cli({"scene"}).out;
  ASSERT_GT(base.size(), 1000u);
  const fs::path dir = fresh_dir("fuzz_scenes");
  fs::create_directories(dir);
  std::map<int, int> outcomes;
  const int cases = scene_file_cases;
  for (int i = 0; i < cases; ++i) {
    std::string text = base;
    // Replace the value of a random "key = value" line, or cut the file, or add bytes.
    std::vector<std::size_t> line_starts = {0};
    for (std::size_t p = 0; p < text.size(); ++p)
      if (text[p] == '\n') line_starts.push_back(p + 1);
    const std::size_t at = line_starts[random() % line_starts.size()];
    switch (random() % 4) {
      case 0:
        text = text.substr(0, random() % text.size());
        break;
      case 1:
        text.insert(at, std::string(1, char(random() % 256)) + "\n");
        break;
      default: {
        const std::size_t eq = text.find(" = ", at);
        const std::size_t end = text.find('\n', at);
        if (eq != std::string::npos && eq < end)
          text = text.substr(0, eq + 3) + hostile_value(random) + text.substr(end);
      }
    }
    const fs::path file = dir / ("scene_" + std::to_string(i) + ".toml");
    std::ofstream(file, std::ios::binary) << text;
    SCOPED_TRACE("seed " + std::to_string(seed) + ", case " + std::to_string(i));
    const Outcome o = run_cli({"scene", file.string()}, 20.0);
    ++outcomes[o.code];
    ASSERT_TRUE(o.code == 0 || o.code == 2) << o.code << ": " << o.err;
    if (o.code == 2) {
      EXPECT_EQ(lines(o.err), 1) << o.err;
    }
  }
  fs::remove_all(dir);
  std::printf("fuzz scene files through `scene`: seed %u, %d cases: %d exit 0, %d exit 2\n", seed,
              cases, outcomes[0], outcomes[2]);
}

TEST(Fuzz, VeryShortRunsLeaveACompleteFolderOrNothing) {
  const unsigned seed = fuzz_seed();
  std::mt19937 random(seed);
  const std::vector<std::string> keys = scene_keys();
  std::map<int, int> outcomes;
  const int cases = short_run_cases;
  for (int i = 0; i < cases; ++i) {
    const std::string key = keys[random() % keys.size()];
    const std::string value = hostile_value(random);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", case " + std::to_string(i) + ": --set " + key +
                 "=" + value.substr(0, 80));
    const fs::path out = fresh_dir("fuzz_run_" + std::to_string(i));
    // A time step or duration can make a valid run of hours (time.duration = 3.5 is 1.75e8
    // steps): that is no error, so such a run is interrupted after 20 s and must stop with
    // exit 130 and an `interrupted` folder.
    const bool lengthens = key == "time.duration" || key == "time.dt";
    // Twenty steps of coarse rings; the hostile key last, so that it wins.
    const Outcome o =
        run_cli({"run", "--quiet", "--set", "rings.particles=3000", "--set", "time.dt=2e-8",
                 "--set", "time.duration=4e-7", "--set", key + "=" + value, "--out", out.string()},
                lengthens ? 20.0 : 120.0, lengthens ? SIGINT : SIGKILL);
    ++outcomes[o.code];
    ASSERT_TRUE(o.code == 0 || o.code == 2 || (lengthens && o.code == 130))
        << o.code << ": " << o.err;
    const std::string expected_status = o.code == 130 ? "interrupted" : "complete";
    if (o.code == 2) {
      EXPECT_EQ(lines(o.err), 1) << o.err;
      // The key; for a geometry that does not fit, the key and the others involved.
      EXPECT_TRUE(names(o.err, key) || names(o.err, key.substr(key.rfind('.') + 1))) << o.err;
      EXPECT_FALSE(fs::exists(out / "results.h5"));
      EXPECT_FALSE(fs::exists(out / "summary.json"));
      EXPECT_FALSE(fs::exists(out / "scene.toml"));
    } else {
      std::ifstream in(out / "summary.json");
      EXPECT_EQ(nlohmann::json::parse(in)["status"], expected_status);
      const auto f = bearingsim::output::H5File::open_read_only(out / "results.h5");
      EXPECT_EQ(f.string_attribute("/", "status"), expected_status);
      EXPECT_TRUE(fs::exists(out / "scene.toml"));
      for (const auto& entry : fs::directory_iterator(out))
        EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos);
    }
    fs::remove_all(out);
  }
  std::printf("fuzz very short runs: seed %u, %d cases: %d exit 0, %d exit 2, %d interrupted\n",
              seed, cases, outcomes[0], outcomes[2], outcomes[130]);
}

// The counts docs/output.md gives for the three tests are the ones they run.
TEST(Fuzz, TheDocumentedCountsAreTheTestsOwn) {
  std::ifstream in(fs::path(BEARINGSIM_TEST_DATA_DIR) / ".." / "docs" / "output.md");
  ASSERT_TRUE(in) << "docs/output.md";
  std::stringstream text;
  text << in.rdbuf();
  std::string doc = text.str();
  const std::size_t start = doc.find("## Fuzz test");
  ASSERT_NE(start, std::string::npos) << "docs/output.md has no \"## Fuzz test\"";
  doc = doc.substr(start, doc.find("\n## ", start + 1) - start);
  for (char& c : doc)
    if (c == '\n') c = ' ';  // the paragraph's line breaks fall anywhere
  const auto count_of = [](int n) { return std::to_string(n) + " "; };
  EXPECT_NE(doc.find(count_of(set_cases) + "`--set` cases"), std::string::npos) << doc;
  EXPECT_NE(doc.find(count_of(scene_file_cases) + "mutated scene files"), std::string::npos) << doc;
  EXPECT_NE(doc.find(count_of(short_run_cases) + "twenty-step runs"), std::string::npos) << doc;
}
