// The diagnosis of whole runs (docs/studies.md, "Diagnosis"): 6208 rigid, Fr = −6 kN,
// 500 rad/s, the physical models, 0.1 s (the shipped 0.3 s scenes shortened), each against
// its healthy twin. The 6308 and the 6205 make their twin (diagnosis.baseline =
// "healthy_twin", which the defect scenes set); the 6208 runs share one healthy run of the
// same bearing, load, speed and packing as --baseline (the twin they would make, once). The
// expected lines are the kinematic frequencies of the bearing's geometry, not numbers fitted to
// these runs.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "apps/output/h5file.hpp"
#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::fresh_dir;
using nlohmann::json;

namespace {

const std::string kScenes = std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/";
const std::string kShort = " --set time.duration=0.1";
// The defect scenes' long-run settings for a scene without defects.
const std::string kLongRun =
    " --set scene.models=physical --set time.dt=5e-8 --set output.interval=0.001 "
    "--set effects.micro_contacts=false --set output.snapshots=[]";

json summary_of(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  return json::parse(in);
}

json run(const std::string& name, const std::string& args) {
  const fs::path out = fresh_dir("diagnosis_" + name);
  const auto r = cli("run " + args + " --quiet --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  const json s = summary_of(out);
  fs::remove_all(out);
  return s;
}

// A run made once for the test processes (ctest runs each test in its own, some at once),
// under a lock, for this build of the CLI (the folder is named by its modification time).
fs::path shared_run(const std::string& name, const std::string& args) {
  const auto built = fs::last_write_time(BEARINGSIM_CLI).time_since_epoch().count();
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_diagnosis_" + name + "_" + std::to_string(built));
  const fs::path lock = fs::temp_directory_path() / ("bearingsim_diagnosis_" + name + ".lock");
  const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(fd, LOCK_EX);
  bool complete = false;
  if (fs::exists(out / "summary.json")) {
    std::ifstream in(out / "summary.json");
    complete = json::parse(in, nullptr, false).value("status", "") == "complete";
  }
  if (!complete) {
    const auto r = cli("run " + args + " --quiet --overwrite --out " + out.string());
    EXPECT_EQ(r.code, 0) << r.err;
  }
  ::flock(fd, LOCK_UN);
  ::close(fd);
  return out;
}

// The healthy 6208 of the defect scenes (6 kN, 500 rad/s, their packing), 0.1 s.
const fs::path& shared_healthy_run() {
  static const fs::path dir =
      shared_run("healthy_6208", kScenes + "6208_rigid_dynamic.toml" + kLongRun + kShort);
  return dir;
}

const std::string kAgainstHealthy = " --baseline ";

// The outer-race spall's 0.1 s run against the shared healthy run.
const fs::path& shared_outer_run() {
  static const fs::path dir =
      shared_run("outer_6208", kScenes + "6208_defect_outer.toml" + kShort + kAgainstHealthy +
                                   shared_healthy_run().string());
  return dir;
}

// The inner-race spall's 0.1 s run against the shared healthy run.
const fs::path& shared_inner_run() {
  static const fs::path dir =
      shared_run("inner_6208", kScenes + "6208_defect_inner.toml" + kShort + kAgainstHealthy +
                                   shared_healthy_run().string());
  return dir;
}

// `bearingsim diagnose RUN ARGS`, written to a scratch file: its JSON (null if it failed).
json diagnose(const fs::path& run, const std::string& args) {
  const fs::path out = fresh_dir("diagnose") += ".json";
  const auto r = cli("diagnose " + run.string() + args + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return nullptr;
  std::ifstream in(out);
  const json j = json::parse(in);
  fs::remove(out);
  return j;
}

std::vector<std::string> detected(const json& s) {
  return s["diagnosis"]["detected"].get<std::vector<std::string>>();
}

std::vector<std::string> faults(const json& s) {
  return s["diagnosis"]["faults"].get<std::vector<std::string>>();
}

// The frequency the impacts named the line at: of the test (signal or envelope) that did.
double timed_hz(const json& line) {
  const json& i = line["impacts"];
  const json& best = i["signal"]["p_value"].get<double>() <= i["envelope"]["p_value"].get<double>()
                         ? i["signal"]
                         : i["envelope"];
  return best["frequency_hz"].get<double>();
}

}  // namespace

TEST(DiagnosisRuns, HealthyAgainstAnotherPackingDetectsNothing) {
  // No defect: the same bearing on another packing (rings.seed) against the first as its
  // baseline. The varying-compliance BPFO line stands in both (the plain rule would call it
  // an outer-race fault: HealthyPhysicalBearingShowsTheVaryingComplianceLineAtBpfo), but
  // nothing rises and nothing strikes.
  const fs::path& base = shared_healthy_run();
  const json s = run("healthy_seed2", kScenes + "6208_rigid_dynamic.toml" + kLongRun + kShort +
                                          " --set rings.seed=2 --baseline " + base.string());
  EXPECT_EQ(s["diagnosis"]["baseline"]["source"], base.string());
  EXPECT_TRUE(detected(s).empty()) << s["diagnosis"]["detected"];
  EXPECT_TRUE(faults(s).empty()) << s["diagnosis"]["faults"];
  EXPECT_LE(s["diagnosis"]["resolution_hz"].get<double>(), 31.52 / 3.0);
}

// Under the physical models (hertz3d ball, Holm's constriction of the Hertz ellipse) the
// healthy bearing's R(t) is no longer buried in particle-passing noise: the set of loaded
// balls changes Z times per cage turn (varying compliance), so R(t) carries a line at
// BPFO = Z·f_cage without any defect. The plain rule (no baseline) calls it a fault; that is
// why the defect scenes diagnose against their healthy twin (docs/studies.md).
TEST(DiagnosisRuns, HealthyPhysicalBearingShowsTheVaryingComplianceLineAtBpfo) {
  // The shared healthy run, diagnosed by the plain rule (it has no baseline).
  std::ifstream in(shared_healthy_run() / "summary.json");
  const json s = json::parse(in);
  EXPECT_FALSE(s["diagnosis"].contains("baseline"));
  const json& bpfo = s["diagnosis"]["lines"]["BPFO"];
  EXPECT_NEAR(bpfo["expected_hz"].get<double>(), 283.6, 0.05);
  EXPECT_NEAR(bpfo["measured_hz"].get<double>(), 283.6, 0.02 * 283.6);
  EXPECT_GE(bpfo["snr_db"].get<double>(), s["diagnosis"]["rule"]["threshold_db"].get<double>());
  // Nothing turns with the shaft: no shaft line, no BPFI.
  EXPECT_LT(s["diagnosis"]["lines"]["shaft"]["snr_db"].get<double>(), 6.0);
  EXPECT_LT(s["diagnosis"]["lines"]["BPFI"]["snr_db"].get<double>(), 6.0);
}

TEST(DiagnosisRuns, BpfoLineOfRStandsFiveTimesAboveTheMedianOfItsSpectrum) {
  // The physical models (hertz3d, hertz_constriction, AISI 52100): the outer-race ball pass
  // is visible in R(t) itself. The strongest bin of the run's amplitude spectrum within two
  // bins of Z·f_cage (from the measured cage speed) against the median of the 50–2000 Hz
  // bins (bench/bpfo_line.py's measure; docs/studies.md, "The bearing's lines in R(t)").
  const json s = summary_of(shared_healthy_run());
  EXPECT_EQ(s["electrical"]["model"], "hertz_constriction");
  EXPECT_EQ(s["ball_race_stiffness"]["model"], "hertz3d");
  const auto file = bearingsim::output::H5File::open_read_only(shared_healthy_run() / "results.h5");
  const auto freq = file.read_double_dataset("/observables/resistance_spectrum/frequency").values;
  const auto amp = file.read_double_dataset("/observables/resistance_spectrum/amplitude").values;
  ASSERT_EQ(freq.size(), amp.size());
  ASSERT_GT(freq.size(), 2u);
  const double df = freq[1] - freq[0];
  const double bpfo = s["kinematics"]["bpfo_measured_hz"].get<double>();
  EXPECT_NEAR(bpfo, 283.6, 0.02 * 283.6);
  double line = 0.0;
  std::vector<double> band;
  for (std::size_t k = 0; k < freq.size(); ++k) {
    if (std::abs(freq[k] - bpfo) <= 2.0 * df) line = std::max(line, amp[k]);
    if (freq[k] >= 50.0 && freq[k] <= 2000.0) band.push_back(amp[k]);
  }
  ASSERT_GT(band.size(), 20u);
  std::nth_element(band.begin(), band.begin() + band.size() / 2, band.end());
  const double median = band[band.size() / 2];
  EXPECT_GE(line, 5.0 * median) << "line " << line << ", median " << median;
  std::printf("BPFO line %.4g, median 50-2000 Hz %.4g: %.1fx (%.1f Hz bins)\n", line, median,
              line / median, df);
}

TEST(DiagnosisRuns, OuterRaceSpallIsBpfoWithinTwoPercent) {
  const json s = summary_of(shared_outer_run());
  EXPECT_EQ(detected(s), std::vector<std::string>{"BPFO"});
  EXPECT_EQ(faults(s), std::vector<std::string>{"outer_race"});
  const json& bpfo = s["diagnosis"]["lines"]["BPFO"];
  // BPFO of the 6208 at 500 rad/s: Z/2·f_s·(1 − γ) = 283.6 Hz.
  EXPECT_NEAR(bpfo["expected_hz"].get<double>(), 283.6, 0.05);
  EXPECT_NEAR(timed_hz(bpfo), 283.6, 0.02 * 283.6);
  EXPECT_NEAR(bpfo["measured_hz"].get<double>(), 283.6, 0.02 * 283.6);
}

TEST(DiagnosisRuns, UnbalanceIsTheShaftLine) {
  const json s = run("unbalance", kScenes + "6208_unbalance.toml" + kShort + kAgainstHealthy +
                                      shared_healthy_run().string());
  EXPECT_EQ(detected(s), std::vector<std::string>{"shaft"});
  EXPECT_EQ(faults(s), std::vector<std::string>{"rotating_load"});
  const json& shaft = s["diagnosis"]["lines"]["shaft"];
  EXPECT_NEAR(shaft["measured_hz"].get<double>(), 500.0 / (2 * M_PI), 0.02 * 500.0 / (2 * M_PI));
  EXPECT_GE(shaft["rise_db"].get<double>(), s["diagnosis"]["rule"]["rise_db"].get<double>());
}

TEST(DiagnosisRuns, InnerRaceSpallIsBpfiNotBpfo) {
  // The spall turns with the shaft: the 2D ball bridges the 1 mm pit in the load zone's
  // middle, but a ball near the load zone's edges loses its contact on it, at BPFI. In
  // 0.1 s eight such losses, all in phase (docs/studies.md).
  const json s = summary_of(shared_inner_run());
  EXPECT_EQ(detected(s), std::vector<std::string>{"BPFI"});
  EXPECT_EQ(faults(s), std::vector<std::string>{"inner_race"});
  const json& bpfi = s["diagnosis"]["lines"]["BPFI"];
  EXPECT_NEAR(timed_hz(bpfi), bpfi["expected_hz"].get<double>(),
              0.02 * bpfi["expected_hz"].get<double>());
  EXPECT_NEAR(bpfi["sidebands"]["spacing_hz"].get<double>(), 500.0 / (2 * M_PI), 1e-9);
}

// The BPFI ± shaft sidebands of the 2D model, in closed form (docs/studies.md). Rigid rings
// without clearance: a ball at ψ from the load direction is pressed δ(ψ) = δ_r·cos ψ (δ_r
// the shaft's deflection). Over the pit (width w) it sinks w²/(8·r_eff), r_eff = r_b·R_i/
// (r_b + R_i): where δ(ψ) exceeds that sag both pit edges carry it and its path stays
// closed; where it is less, and the ball is in the load zone (|ψ| < 90°), it loses its
// contact — the impact. So the spall strikes only on the arcs θ1 < |θ| < 90° of its shaft
// phase, cos θ1 = sag/δ_r, and the ± f_shaft lines stand at c_1/c_0 = (1 − sin θ1)/(π/2 − θ1)
// of BPFI's (Diagnosis.ShaftSidebandsStandAsTheLoadZoneGatePutsThem). Over the envelope's
// noise, a line L·A above a floor N reads 10·log10(A²·(10^(snr/10) − 1) + 1) dB when
// BPFI reads snr dB.
TEST(DiagnosisRuns, InnerRaceShaftSidebandsStandWhereTheLoadZonesEdgesPutThem) {
  // On the paper's micro-contact damper (the healthy twin too), under which this closed form
  // was checked. With the physical default, ball_approach, the sidebands stand -1.5 / 1.1 dB
  // where it expects 5.0 (BPFI 13.0 dB, band 1.7-7.2 kHz, deflection 38.9 um): open
  // (docs/studies.md, "Against the healthy twin").
  const std::string paper_damper = " --set contact.normal_damping=micro_contact";
  const fs::path healthy =
      shared_run("healthy_6208_micro_contact",
                 kScenes + "6208_rigid_dynamic.toml" + kLongRun + kShort + paper_damper);
  const json s = summary_of(shared_run("inner_6208_micro_contact",
                                       kScenes + "6208_defect_inner.toml" + kShort + paper_damper +
                                           kAgainstHealthy + healthy.string()));
  const double deflection = s["load_distribution"]["shaft_deflection_m"].get<double>();
  // The 6208 (data/bearings/6208.toml): ball radius 6.3 mm, inner race radius 24 mm; the
  // shipped inner spall is 1 mm wide.
  const double r_ball = 6.3e-3, r_inner = 24e-3, width = 1e-3;
  const double sag = width * width / (8 * r_ball * r_inner / (r_ball + r_inner));
  ASSERT_LT(sag, deflection) << "the ball would lose its contact over the whole load zone";
  const double from = std::acos(sag / deflection);
  const double gate = (1 - std::sin(from)) / (M_PI / 2 - from);
  const json& bpfi = s["diagnosis"]["lines"]["BPFI"];
  const double carrier_db = bpfi["snr_db"].get<double>();
  auto over_the_floor = [&](double ratio) {
    return 10 * std::log10(ratio * ratio * (std::pow(10.0, carrier_db / 10) - 1) + 1);
  };
  const double expected = over_the_floor(gate);
  const double lower = bpfi["sidebands"]["lower"]["snr_db"].get<double>();
  const double upper = bpfi["sidebands"]["upper"]["snr_db"].get<double>();
  std::printf(
      "sag %.1f um, deflection %.1f um: arcs %.1f-90 deg, c1/c0 %.3f; BPFI %.1f dB, "
      "sidebands expected %.1f dB, measured %.1f / %.1f dB (whole load zone: %.1f)\n",
      sag * 1e6, deflection * 1e6, from * 180 / M_PI, gate, carrier_db, expected, lower, upper,
      over_the_floor(2 / M_PI));
  // 2 dB: one periodogram (0.1 s, 10 Hz bins), the strongest of the 2-3 bins within
  // max(2 %, one bin) of each sideband over their median floor. A gate over the whole load
  // zone (c_1/c_0 = 2/π) would put them 2.8 dB higher.
  EXPECT_NEAR(0.5 * (lower + upper), expected, 2.0);
  EXPECT_GT(over_the_floor(2 / M_PI) - expected, 2.0);
}

TEST(DiagnosisRuns, BallSpallIsTheBallAtTwiceItsSpinFrequency) {
  // The spall turns with ball 0 and strikes each race once per turn of the ball relative
  // to the cage: 2xBSF.
  const json s = run("ball", kScenes + "6208_defect_ball.toml" + kShort + kAgainstHealthy +
                                 shared_healthy_run().string());
  EXPECT_EQ(faults(s), std::vector<std::string>{"ball"}) << s["diagnosis"]["detected"];
  for (const char* race_or_shaft : {"BPFO", "BPFI", "shaft"})
    EXPECT_FALSE(s["diagnosis"]["lines"][race_or_shaft]["detected"].get<bool>()) << race_or_shaft;
  // Harris' ball spin frequency, contact angle 0: BSF = D/(2d)·f_s·(1 − (d/D)²), with the
  // 6208's ball diameter d = 12.6 mm and pitch diameter D = 2·(24 + 6.3) mm = 60.6 mm:
  // 183.09 Hz at 500 rad/s.
  const double d = 12.6e-3, D = 60.6e-3, fs = 500.0 / (2 * M_PI);
  const double bsf = D / (2 * d) * fs * (1 - (d / D) * (d / D));
  const json& line = s["diagnosis"]["lines"]["2xBSF"];
  EXPECT_TRUE(line["detected"].get<bool>());
  EXPECT_NEAR(line["expected_hz"].get<double>(), 2 * bsf, 1e-6 * bsf);
  EXPECT_NEAR(timed_hz(line), 2 * bsf, 0.02 * 2 * bsf);
}

TEST(DiagnosisRuns, AnotherBearingAndSpeedWithoutTuning) {
  // The same spall in the catalogue's 6308 (8 balls, rings 1.8 times larger) at 300 rad/s
  // and 8 kN: BPFO of its own kinematics, from its own healthy twin.
  const json s = run("6308", kScenes +
                                 "6208_defect_outer.toml --set bearing.name=6308 "
                                 "--set shaft.speed=300 --set load.Fr=-8000" +
                                 kShort);
  const json& bpfo = s["diagnosis"]["lines"]["BPFO"];
  EXPECT_DOUBLE_EQ(bpfo["expected_hz"].get<double>(), s["kinematics"]["bpfo_hz"].get<double>());
  EXPECT_EQ(detected(s), std::vector<std::string>{"BPFO"});
  EXPECT_NEAR(timed_hz(bpfo), bpfo["expected_hz"].get<double>(),
              0.02 * bpfo["expected_hz"].get<double>());
}

TEST(DiagnosisRuns, ASmallerBearingFasterWithoutTuning) {
  // The same spall in the catalogue's 6205 (9 balls of 7.9 mm) at 800 rad/s and 3 kN against
  // its own twin. Its load zone's edge balls chatter (single samples +23 % in the twin) above
  // the +11 % of a ball losing its contact at each pass: found by the averaged signal and the
  // band where the run is more impulsive than the twin (docs/model.md §11.3).
  const json s = run("6205", kScenes +
                                 "6208_defect_outer.toml --set bearing.name=6205 "
                                 "--set shaft.speed=800 --set load.Fr=-3000" +
                                 kShort);
  const json& bpfo = s["diagnosis"]["lines"]["BPFO"];
  EXPECT_DOUBLE_EQ(bpfo["expected_hz"].get<double>(), s["kinematics"]["bpfo_hz"].get<double>());
  EXPECT_EQ(detected(s), std::vector<std::string>{"BPFO"});
  EXPECT_EQ(faults(s), std::vector<std::string>{"outer_race"});
  EXPECT_NEAR(timed_hz(bpfo), bpfo["expected_hz"].get<double>(),
              0.02 * bpfo["expected_hz"].get<double>());
}

// `bearingsim diagnose` reads the run back from its results.h5: against the same baseline it
// is the diagnosis the run made from its samples in memory, number for number.
TEST(DiagnosisRuns, DiagnosedAfterTheRunAgainstItsBaselineItIsTheRunsOwnDiagnosis) {
  const json s = summary_of(shared_outer_run());
  const json d = diagnose(shared_outer_run(), " --baseline " + shared_healthy_run().string());
  ASSERT_FALSE(d.is_null());
  EXPECT_EQ(d["baseline"], shared_healthy_run().string());
  EXPECT_EQ(d["diagnosis"], s["diagnosis"]) << "diagnose:\n"
                                            << d["diagnosis"].dump(1) << "\nrun:\n"
                                            << s["diagnosis"].dump(1);
  EXPECT_EQ(d["diagnosis"]["detected"], json::array({"BPFO"}));
}

// Without --baseline: the run's own rule (this run had none: the plain rule, which calls the
// healthy bearing's varying-compliance line at BPFO), again the run's own diagnosis.
TEST(DiagnosisRuns, DiagnosedAfterTheRunWithoutABaselineItIsThePlainRule) {
  const json s = summary_of(shared_healthy_run());
  const json d = diagnose(shared_healthy_run(), "");
  ASSERT_FALSE(d.is_null());
  EXPECT_FALSE(d.contains("baseline"));
  EXPECT_FALSE(d["diagnosis"].contains("baseline"));
  EXPECT_EQ(d["diagnosis"], s["diagnosis"]);
}

// The healthy record against a record of the same machine with the spall: nothing strikes
// beyond what the faulty record showed, so nothing is detected (the rule is one-sided);
// and a diagnosis.* key changes only the rule (a shorter averaging window, in samples).
TEST(DiagnosisRuns, DiagnosedAgainstAFaultyRecordTheHealthyOneShowsNothing) {
  const json d = diagnose(shared_healthy_run(), " --baseline " + shared_outer_run().string() +
                                                    " --set diagnosis.impact_window=4e-5");
  ASSERT_FALSE(d.is_null());
  EXPECT_TRUE(d["diagnosis"]["detected"].empty()) << d["diagnosis"]["detected"];
  EXPECT_DOUBLE_EQ(d["diagnosis"]["rule"]["impact_window_s"].get<double>(), 4e-5);
  const double rate =
      summary_of(shared_healthy_run())["electrical"]["sample_rate_hz"].get<double>();
  EXPECT_EQ(d["diagnosis"]["baseline"]["impact_window_samples"].get<int>(),
            int(std::lround(4e-5 * rate)));
}

// An interrupted baseline's record is shorter than its scene's time.duration says: its
// extremes, the impact thresholds, would be lower. diagnose counts the samples: exit 2,
// naming --baseline, nothing written.
TEST(DiagnosisRuns, ABaselineRecordShorterThanTheRunIsRefused) {
  const fs::path cut = fresh_dir("diagnose_cut_baseline");
  const auto r = cli("run " + kScenes + "6208_rigid_dynamic.toml" + kLongRun +
                     " --set time.duration=0.01 --quiet --out " + cut.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // As an interrupted run of the shared healthy run's scene would have left it.
  std::ifstream in(shared_healthy_run() / "scene.toml");
  std::ofstream(cut / "scene.toml") << in.rdbuf();
  const fs::path out = fresh_dir("diagnose_cut") += ".json";
  const auto refused = cli("diagnose " + shared_healthy_run().string() + " --baseline " +
                           cut.string() + " --out " + out.string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--baseline"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("samples"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(cut);
}
