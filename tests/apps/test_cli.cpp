// The CLI end to end: exit codes, one-line errors, nothing half-written, the output layout,
// and an interrupted run that keeps what it wrote.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "cli_helpers.hpp"
#include "output/h5file.hpp"
#include "summary_checks.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::vertical_sum;
using nlohmann::json;

using bearingsim::app::testing::cli;
using bearingsim::app::testing::CliResult;
using bearingsim::app::testing::fresh_dir;

namespace {

// A small, quick version of the default scene (coarse rings, short).
const std::string kSmall =
    "--set rings.particles=3000 --set time.duration=0.0006 --set time.dt=2e-8 "
    "--set shaft.ramp_start=0.0001 --set shaft.ramp=0.0002 --set output.snapshots=[0.0005] "
    "--quiet";

}  // namespace

TEST(Cli, BadInputExitsWithTwoAndOneLine) {
  const fs::path out = fresh_dir("bad");
  for (const std::string args :
       {"run --set load.Frr=1", "run --set bearing.ball_radius=-0.001", "run --set bearing.balls=0",
        "run --set bearing.balls=40", "run /nonexistent/scene.toml", "run --set time.dt=1e-5",
        "run --set contact.ball_race_stiffness=soft", "run --bogus-flag"}) {
    SCOPED_TRACE(args);
    const CliResult r =
        cli(args + " --out " + out.string() + " --set rings.particles=3000 --quiet");
    EXPECT_EQ(r.code, 2) << r.err;
    // One line, saying it is an error.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    EXPECT_FALSE(fs::exists(out / "results.h5"));
  }
  const CliResult dt =
      cli("run --set time.dt=1e-5 --set rings.particles=3000 --out " + out.string());
  EXPECT_NE(dt.err.find("time.dt"), std::string::npos) << dt.err;
  EXPECT_NE(dt.err.find("stable limit"), std::string::npos) << dt.err;
  // A groove at or below the ball's own radius (f ≤ 0.5) holds no ball: the key is named.
  for (const std::string key :
       {"bearing.inner_groove_conformity", "bearing.outer_groove_conformity"})
    for (const std::string value : {"0.5", "0.45"}) {
      const CliResult r = cli("run --set " + key + "=" + value +
                              " --set rings.particles=3000 --quiet --out " + out.string());
      EXPECT_EQ(r.code, 2) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out / "summary.json"));
    }
}

TEST(Cli, ShortRunWritesTheDocumentedLayout) {
  const fs::path out = fresh_dir("run");
  const CliResult r = cli("run " + kSmall + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const json s = json::parse(in);
  EXPECT_EQ(s["status"], "complete");
  for (const char* group :
       {"elements", "time", "load_distribution", "theory", "kinematics", "timing"})
    EXPECT_TRUE(s.contains(group)) << group;
  for (const char* key : {"balls", "cage", "ring_particles", "total"})
    EXPECT_TRUE(s["elements"].contains(key));
  for (const char* key : {"dt_s", "dt_critical_s", "steps", "simulated_s"})
    EXPECT_TRUE(s["time"].contains(key));
  for (const char* key : {"t_s", "psi_deg", "Q_N", "Qmax_N", "loaded_balls"})
    EXPECT_TRUE(s["load_distribution"].contains(key));
  for (const char* key : {"Qmax_N", "epsilon", "N"}) EXPECT_TRUE(s["theory"].contains(key));
  for (const char* key : {"cage_rad_s", "cage_theory_rad_s"})
    EXPECT_TRUE(s["kinematics"].contains(key));
  for (const char* key : {"wall_s", "element_steps_per_s"}) EXPECT_TRUE(s["timing"].contains(key));
  EXPECT_EQ(s["elements"]["total"].get<int>(), s["elements"]["ring_particles"].get<int>() + 19);
  EXPECT_EQ(s["time"]["steps"].get<long>(), 30000);
  EXPECT_EQ(s["load_distribution_snapshots"].size(), 1u);
  // Equilibrium of the shaft: the balls' loads carry Fr (the run is short and dynamic,
  // so only roughly).
  EXPECT_NEAR(vertical_sum(s["load_distribution"]), 6000.0, 600.0);

  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  EXPECT_EQ(file.string_attribute("/", "status"), "complete");
  const auto load = file.read_double_series("/observables/ball_load");
  EXPECT_EQ(load.value.shape, (bearingsim::output::Shape{load.frames(), 9}));
  EXPECT_GE(load.frames(), 6u);  // every 0.1 ms over 0.6 ms, plus t = 0
  const auto pos = file.read_double_series("/particles/balls/position");
  EXPECT_EQ(pos.value.shape, (bearingsim::output::Shape{pos.frames(), 9, 2}));
  EXPECT_TRUE(file.exists("/particles/outer_ring/position"));
  EXPECT_TRUE(file.exists("/observables/micro_contacts/normal_force"));
  EXPECT_TRUE(fs::exists(out / "scene.toml"));
}

TEST(Cli, InterruptedRunKeepsWhatItWrote) {
  const fs::path out = fresh_dir("interrupt");
  // Long enough to be interrupted; flushed every frame so that frames are on disk.
  const std::string cmd =
      std::string(BEARINGSIM_CLI) + " run --quiet --set rings.particles=3000 " +
      "--set time.duration=1.0 --set time.dt=2e-8 --set output.flush_frames=1 " +
      "--set output.interval=1e-5 --out " + out.string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " 2>/dev/null").c_str(), nullptr);
    _exit(127);
  }
  // Wait for frames to appear, then interrupt.
  for (int i = 0; i < 600 && !fs::exists(out / "results.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in) << "an interrupted run still writes its summary";
  const json s = json::parse(in);
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_LT(s["time"]["simulated_s"].get<double>(), 1.0);
  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  EXPECT_EQ(file.string_attribute("/", "status"), "interrupted");
  EXPECT_GT(file.read_double_series("/observables/ball_load").frames(), 1u);
}

namespace {

std::string run_capture(const std::string& cmd) {
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), int(buffer.size()), pipe)) out += buffer.data();
  pclose(pipe);
  return out;
}

}  // namespace

TEST(Cli, ExportedNetlistRunsInNgspiceAloneAndGivesTheNativeResistance) {
  const fs::path out = fresh_dir("netlists");
  const CliResult r = cli("run " + kSmall + " --out " + out.string() + " --netlists " +
                          (out / "cir").string() + " --set electrical.netlists_from=0.0005");
  ASSERT_EQ(r.code, 0) << r.err;
  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const auto R = file.read_double_series("/observables/resistance");
  ASSERT_GT(R.frames(), 20u);  // 0.6 ms at 50 kHz
  // The netlists of the samples from 0.5 ms on: the last one is the last sample.
  std::vector<fs::path> netlists;
  for (const auto& e : fs::directory_iterator(out / "cir")) netlists.push_back(e.path());
  std::sort(netlists.begin(), netlists.end());
  ASSERT_GE(netlists.size(), 5u);
  const double native = R.value.values.back();
  ASSERT_TRUE(std::isfinite(native));
  const std::string printed =
      run_capture("ngspice -b " + netlists.back().string() + " 2>/dev/null");
  const auto at = printed.find("resistance = ");
  ASSERT_NE(at, std::string::npos) << printed;
  const double spice = std::stod(printed.substr(at + 13));
  EXPECT_NEAR(spice / native, 1.0, 1e-6) << printed;
}

TEST(Cli, NetlistCommandWritesTheNetworkAtAnInstant) {
  const fs::path out = fresh_dir("netlist_cmd");
  fs::create_directories(out);
  const CliResult r = cli("netlist --at 0.0004 --out " + (out / "bearing.cir").string() +
                          " --quiet --set rings.particles=3000 --set time.dt=2e-8");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "bearing.cir");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find(".control"), std::string::npos);
  EXPECT_NE(text.find("ball 0"), std::string::npos);  // comments name each ball
  EXPECT_NE(text.find(".end"), std::string::npos);
  // One probe source (the circuit's own), and `ngspice -b` runs it to exit 0, printing R.
  std::istringstream lines(text);
  int current_sources = 0;
  for (std::string line; std::getline(lines, line);)
    current_sources += !line.empty() && line[0] == 'i';
  EXPECT_EQ(current_sources, 1) << text;
  const std::string printed = run_capture("ngspice -b " + (out / "bearing.cir").string() +
                                          " 2>/dev/null; echo \"exit=$?\"");
  EXPECT_NE(printed.find("exit=0"), std::string::npos) << printed;
  const auto at = printed.find("resistance = ");
  ASSERT_NE(at, std::string::npos) << printed;
  EXPECT_GT(std::stod(printed.substr(at + 13)), 0.0);
}

// A run that stops before --at (here settled, time.stop_when_settled) gives no netlist of
// another time: one line, exit 2, no file.
TEST(Cli, NetlistPastWhereTheRunStoppedIsRefused) {
  const fs::path out = fresh_dir("netlist_settled");
  fs::create_directories(out);
  const CliResult r =
      cli("netlist --at 0.05 --out " + (out / "bearing.cir").string() +
          " --quiet --set rings.particles=3000 --set time.dt=2e-8"
          " --set time.stop_when_settled=true --set time.initial_state=equilibrium");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--at"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "bearing.cir"));
}

// --at below a microsecond is the run's duration to every digit (std::to_string wrote
// 1e-7 as "0.000000", a zero duration refused as bad input).
TEST(Cli, NetlistAtASubMicrosecondTime) {
  const fs::path out = fresh_dir("netlist_submicro");
  fs::create_directories(out);
  const CliResult r = cli("netlist --at 1e-7 --out " + (out / "bearing.cir").string() +
                          " --quiet --set rings.particles=3000"
                          " --set time.initial_state=equilibrium");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream netlist(out / "bearing.cir");
  std::string title;
  std::getline(netlist, title);
  EXPECT_NE(title.find("at t = 1e-07 s"), std::string::npos) << title;
  fs::remove_all(out);
}

// A run that fails before --at (the watchdog's path: any status but complete; here CVODE
// refusing tolerances below what doubles resolve) writes no netlist, leaves an earlier file
// at --out as it was, and ends with the run's exit code and one line that names the run's
// kept folder (its run.log holds the solver's full text).
TEST(Cli, NetlistOfARunThatFailsBeforeAtIsRefused) {
  const fs::path out = fresh_dir("netlist_failed");
  fs::create_directories(out);
  std::ofstream(out / "bearing.cir") << "an older netlist\n";
  const CliResult r = cli("netlist --at 1e-5 --out " + (out / "bearing.cir").string() +
                          " --quiet --set rings.particles=3000 --set time.dt=2e-8"
                          " --set time.integrator=cvode --set time.cvode_rtol=1e-300"
                          " --set time.cvode_atol=1e-300");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("netlist: no netlist for --at"), std::string::npos) << r.err;
  std::ifstream earlier(out / "bearing.cir");
  std::string line;
  std::getline(earlier, line);
  EXPECT_EQ(line, "an older netlist");
  const std::string marker = "(the run's folder: ";
  const std::size_t at = r.err.rfind(marker);
  ASSERT_NE(at, std::string::npos) << r.err;
  const fs::path kept = r.err.substr(at + marker.size(), r.err.rfind(')') - at - marker.size());
  EXPECT_TRUE(fs::exists(kept / "run.log")) << kept;
  EXPECT_TRUE(fs::exists(kept / "summary.json")) << kept;
  fs::remove_all(kept);
  fs::remove_all(out);
}

// Snapshots past a duration shortened with --set are dropped without a word (the user chose
// the duration, not the scene's list); a list given with --set past the end is said so.
TEST(Cli, SnapshotWarningsOnlyForSnapshotsTheUserSet) {
  const std::string quick =
      " --set rings.particles=3000 --set time.duration=2e-5 --set time.dt=2e-8";
  const fs::path a = fresh_dir("snap_default"), b = fresh_dir("snap_set");
  const CliResult shortened = cli("run" + quick + " --out " + a.string());
  ASSERT_EQ(shortened.code, 0) << shortened.err;
  EXPECT_EQ(shortened.err.find("output.snapshots"), std::string::npos) << shortened.err;
  const CliResult asked = cli("run" + quick + " --set output.snapshots=[1.0] --out " + b.string());
  ASSERT_EQ(asked.code, 0) << asked.err;
  EXPECT_NE(asked.err.find("output.snapshots: 1 s lies past time.duration"), std::string::npos)
      << asked.err;
  fs::remove_all(a);
  fs::remove_all(b);
}

// SIGINT while `ngspice -b` hangs: the child is killed at once and the run ends interrupted
// (exit 130, status "interrupted"), not after ngspice's 30 s timeout.
TEST(Cli, InterruptWhileNgspiceBatchHangsEndsAtOnce) {
  const fs::path out = fresh_dir("hung_ngspice");
  const fs::path bin = out.string() + "_bin";
  fs::create_directories(bin);
  const fs::path pid_file = bin / "pid";
  {
    std::ofstream script(bin / "ngspice");
    script << "#!/bin/sh\necho $$ > " << pid_file.string() << "\nexec sleep 600\n";
  }
  fs::permissions(bin / "ngspice", fs::perms::owner_all);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    ::setenv("PATH", (bin.string() + ":/usr/bin:/bin").c_str(), 1);
    const std::string out_text = out.string();
    ::execl(BEARINGSIM_CLI, BEARINGSIM_CLI, "run", "--quiet", "--set", "rings.particles=3000",
            "--set", "time.dt=2e-8", "--set", "time.duration=0.0006", "--electrical",
            "ngspice-batch", "--out", out_text.c_str(), nullptr);
    ::_exit(127);
  }
  for (int i = 0; i < 2400 && !fs::exists(pid_file); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_TRUE(fs::exists(pid_file)) << "ngspice was never called";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the child is sleeping
  pid_t child = 0;
  std::ifstream(pid_file) >> child;
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(waited, 10.0);  // ngspice's own timeout is 30 s
  EXPECT_NE(::kill(child, 0), 0) << "the hung ngspice " << child << " is still alive";
  std::ifstream in(out / "summary.json");
  EXPECT_EQ(json::parse(in)["status"], "interrupted");
  fs::remove_all(bin);
  fs::remove_all(out);
}

// SIGTERM inside one long CVODE step (a step of 10 ms: ~10^4 internal steps, seconds of
// CPU): the right-hand side stops the solver at once, the run ends interrupted (exit 130)
// short of that step's end, and the record it keeps is the last accepted state.
TEST(Cli, TermInsideALongCvodeStepStopsWithinIt) {
  const fs::path out = fresh_dir("cvode_term");
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    const std::string out_text = out.string();
    ::execl(BEARINGSIM_CLI, BEARINGSIM_CLI, "run", "--quiet", "--set", "rings.particles=3000",
            "--set", "time.integrator=\"cvode\"", "--set", "time.dt=1e-2", "--set",
            "time.duration=0.04", "--set", "effects.electrical=false", "--out", out_text.c_str(),
            nullptr);
    ::_exit(127);
  }
  // The loop has started once the first frame (step 0) is in results.h5.
  for (int i = 0; i < 2400 && !fs::exists(out / "results.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_TRUE(fs::exists(out / "results.h5"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream in(out / "summary.json");
  const json summary = json::parse(in);
  EXPECT_EQ(summary["status"], "interrupted");
  // Before, the step ran to its end (0.01 s) and the loop saw the signal only then.
  EXPECT_LT(summary["time"]["simulated_s"].get<double>(), 0.01);
  EXPECT_EQ(summary["time"]["steps"].get<double>(), 0.0);
  fs::remove_all(out);
}

TEST(Cli, MissingBackendIsBadInputNamingIt) {
  const fs::path out = fresh_dir("backend_missing");
  // ngspice-batch with no ngspice on the PATH: refused before anything is written.
  const std::string cmd = "PATH=/nonexistent " + std::string(BEARINGSIM_CLI) + " run " + kSmall +
                          " --electrical ngspice-batch --out " + out.string() + " 2>&1";
  const std::string err = run_capture(cmd + "; echo \"exit=$?\"");
  EXPECT_NE(err.find("exit=2"), std::string::npos) << err;
  EXPECT_NE(err.find("ngspice-batch"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(Cli, BackendFailingMidRunNamesItselfAndKeepsTheResults) {
  const fs::path out = fresh_dir("backend_fail");
  const fs::path bin = out.string() + "_bin";
  fs::create_directories(bin);
  // An ngspice that answers three times, then fails as a broken install would.
  {
    std::ofstream script(bin / "ngspice");
    script << "#!/bin/sh\nn=$(cat " << (bin / "count").string() << " 2>/dev/null || echo 0)\n"
           << "n=$((n+1)); echo $n > " << (bin / "count").string() << "\n"
           << "if [ $n -gt 3 ]; then echo 'simulated failure' >&2; exit 1; fi\n"
           << "exec /usr/bin/ngspice \"$@\"\n";
  }
  fs::permissions(bin / "ngspice", fs::perms::owner_all);
  const std::string cmd = "PATH=" + bin.string() + ":/usr/bin:/bin " + std::string(BEARINGSIM_CLI) +
                          " run " + kSmall + " --electrical ngspice-batch --out " + out.string() +
                          " 2>&1";
  const std::string err = run_capture(cmd + "; echo \"exit=$?\"");
  EXPECT_NE(err.find("exit=2"), std::string::npos) << err;
  EXPECT_NE(err.find("ngspice-batch"), std::string::npos) << err;
  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  EXPECT_EQ(file.string_attribute("/", "status"), "failed");
  // The samples before the failure are kept: at least the three ngspice answered (samples
  // with no conducting ball need no backend), and fewer than the run's 31.
  const auto frames = file.read_double_series("/observables/resistance").frames();
  EXPECT_GE(frames, 3u);
  EXPECT_LT(frames, 31u);
  std::ifstream in(out / "summary.json");
  EXPECT_EQ(json::parse(in)["status"], "failed");
  fs::remove_all(bin);
}

TEST(Cli, LoadSweepTabulatesResistanceFallingWithLoad) {
  const fs::path out = fresh_dir("sweep");
  const CliResult r = cli("sweep " + kSmall + " --vary load.Fr=-2000,-8000 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "sweep.json");
  const json table = json::parse(in);
  ASSERT_EQ(table["runs"].size(), 2u);
  EXPECT_TRUE(fs::exists(out / "sweep.csv"));
  EXPECT_TRUE(fs::exists(out / table["runs"][0]["folder"].get<std::string>() / "summary.json"));
  EXPECT_GT(table["runs"][0]["R_mean_ohm"].get<double>(),
            table["runs"][1]["R_mean_ohm"].get<double>());
}

TEST(Cli, EveryBackendGivesTheSameResistanceOnEverySample) {
  // The mechanics is deterministic, so the three runs see the same micro-contacts: their
  // R(t) must agree sample by sample (1e-6, read at full precision).
  std::map<std::string, std::vector<double>> series;
  for (const char* backend : {"native", "ngspice", "ngspice-batch"}) {
    const fs::path out = fresh_dir(std::string("agree_") + backend);
    const CliResult r =
        cli("run " + kSmall + " --electrical " + backend + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << backend << ": " << r.err;
    series[backend] = bearingsim::output::H5File::open_read_only(out / "results.h5")
                          .read_double_series("/observables/resistance")
                          .value.values;
  }
  const auto& native = series["native"];
  ASSERT_EQ(native.size(), 31u);
  int finite = 0;
  for (const char* backend : {"ngspice", "ngspice-batch"}) {
    ASSERT_EQ(series[backend].size(), native.size()) << backend;
    for (std::size_t i = 0; i < native.size(); ++i) {
      if (!std::isfinite(native[i])) {
        EXPECT_FALSE(std::isfinite(series[backend][i])) << backend << " sample " << i;
        continue;
      }
      ++finite;
      EXPECT_NEAR(series[backend][i] / native[i], 1.0, 1e-6) << backend << " sample " << i;
    }
  }
  EXPECT_GT(finite, 40);  // most samples of both comparisons conduct
}

TEST(Cli, StudyOfAStaticSceneMeasuresErrorAgainstKinsolAndMarksTheParetoFront) {
  const fs::path out = fresh_dir("study");
  const std::string scene =
      std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml";
  const CliResult r =
      cli("study " + scene + " --vary time.dt=2e-8,8e-8 --set rings.particles=3000 " +
          "--set output.effective_law=false --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "study.json");
  const json t = json::parse(in);
  ASSERT_EQ(t["runs"].size(), 2u);
  int front = 0;
  for (const json& row : t["runs"]) {
    EXPECT_EQ(row["status"], "complete");
    // Settled at any stable step, the DEM is the KINSOL equilibrium of the same packings.
    EXPECT_LT(row["Qmax_error"].get<double>(), 0.01) << row.dump();
    EXPECT_LT(row["distribution_error"].get<double>(), 0.02) << row.dump();
    front += row["pareto"].get<bool>();
  }
  EXPECT_GE(front, 1);
  EXPECT_TRUE(fs::exists(out / "study.csv"));
  EXPECT_TRUE(fs::exists(out / "study.md"));
}
