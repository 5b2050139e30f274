// `bearingsim diagnose RUN --baseline DIR` on bad input (docs/commands.md): exit 2, one line
// naming RUN, --baseline or --set, nothing written. The folders are made up of a scene.toml
// (as `bearingsim scene` prints it) and a results.h5 that is not one: every check named
// here comes before the signal is read, except the last, which reads it. The diagnosis of
// real runs is in test_diagnosis_runs.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::fresh_dir;

namespace {

const std::string kScene = std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_defect_outer.toml";

// A run folder of the shipped outer-spall scene with `sets`, whose results.h5 is empty.
fs::path made_up_run(const std::string& name, const std::string& sets) {
  const fs::path dir = fresh_dir("diagnose_" + name);
  fs::create_directories(dir);
  const std::string print = std::string(BEARINGSIM_CLI) + " scene " + kScene + sets + " > " +
                            (dir / "scene.toml").string();
  EXPECT_EQ(std::system(print.c_str()), 0) << print;
  std::ofstream(dir / "results.h5");
  return dir;
}

}  // namespace

TEST(DiagnoseCommand, BadInputExitsWithTwoNamingTheArgumentAndWritesNothing) {
  const fs::path run = made_up_run("run", "");
  const auto bad = [&](const std::string& args, const std::string& named,
                       const std::string& also = "") {
    const auto r = cli("diagnose " + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(also), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(run / "diagnosis.json")) << args;
  };
  bad((run / "missing").string(), "RUN", "no such folder");
  const fs::path no_results = fresh_dir("diagnose_no_results");
  fs::create_directories(no_results);
  std::ofstream(no_results / "scene.toml") << "[scene]\n";
  bad(no_results.string(), "RUN", "results.h5");

  bad(run.string() + " --baseline " + (run / "missing").string(), "--baseline", "results.h5");
  bad(run.string() + " --baseline", "--baseline");
  // Another machine state: the baseline is the same bearing at the same load and speed,
  // sampled alike, and at least as long (its extremes are the impact thresholds).
  const fs::path faster = made_up_run("faster", " --set shaft.speed=600");
  bad(run.string() + " --baseline " + faster.string(), "--baseline", "shaft.speed");
  const fs::path loaded = made_up_run("loaded", " --set load.Fr=-4000");
  bad(run.string() + " --baseline " + loaded.string(), "--baseline", "load.Fr");
  const fs::path other = made_up_run("other", " --set bearing.name=6308");
  bad(run.string() + " --baseline " + other.string(), "--baseline", "bearing.name");
  const fs::path sampled = made_up_run("sampled", " --set electrical.sample_rate=25000");
  bad(run.string() + " --baseline " + sampled.string(), "--baseline", "electrical.sample_rate");
  const fs::path shorter = made_up_run("shorter", " --set time.duration=0.1");
  bad(run.string() + " --baseline " + shorter.string(), "--baseline", "time.duration");

  // The run is done: only the rule's keys may change.
  bad(run.string() + " --set time.duration=0.1", "--set", "time.duration");
  bad(run.string() + " --set diagnosis.impact_window=1", "diagnosis.impact_window");
  // A results.h5 without the electrical signal (here: not an HDF5 file at all).
  bad(run.string(), "RUN", "no electrical signal");
  bad(run.string() + " --baseline " + run.string(), "RUN", "no electrical signal");
  for (const fs::path& dir : {run, no_results, faster, loaded, other, sampled, shorter})
    fs::remove_all(dir);
}
