// Bearing currents from a scene (drive.model = "inverter", docs/model.md §14): bad drive,
// motor and breakdown values refused with one line naming the key; the run's bearing
// voltage ratio against the capacitive divider's closed form, every discharge at its film's
// threshold E_bd·h_min with h_min from Hamrock–Dowson's formula for the recorded load and
// speed, and the summary's counts and rates against the recorded discharges.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cli_helpers.hpp"
#include "output/h5file.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::CliResult;
using bearingsim::app::testing::fresh_dir;
using nlohmann::json;

namespace {

const std::string kInverter = std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_inverter.toml";
// Twenty steps: enough to read and check the scene.
const std::string kTwentySteps =
    "run --quiet " + kInverter +
    " --set rings.particles=3000 --set time.dt=2e-8 --set time.duration=4e-7 ";

// Of a run's discharges: how many broke a film (ball, race) again within `recovery` of the
// end of its last one in the same drive window, and how many films broke down at all.
struct FilmRepeats {
  int within = 0;
  std::size_t films = 0;
};
FilmRepeats film_repeats(const fs::path& run, double recovery) {
  const auto f = bearingsim::output::H5File::open_read_only(run / "results.h5");
  const std::string g = "/observables/discharges/";
  const auto run_time = f.read_double_dataset(g + "run_time").values;
  const auto duration = f.read_double_dataset(g + "duration").values;
  const auto ball = f.read_int64_dataset(g + "ball").values;
  const auto race = f.read_int64_dataset(g + "race").values;
  const auto windows = f.read_double_dataset("/observables/drive/window_time").values;
  std::map<std::pair<std::int64_t, std::int64_t>, std::pair<std::size_t, double>> last;
  FilmRepeats out;
  for (std::size_t k = 0; k < run_time.size(); ++k) {
    const std::size_t window = std::size_t(
        std::upper_bound(windows.begin(), windows.end(), run_time[k]) - windows.begin());
    const auto film = std::pair{ball[k], race[k]};
    if (const auto e = last.find(film);
        e != last.end() && e->second.first == window && run_time[k] < e->second.second + recovery)
      ++out.within;
    last[film] = {window, run_time[k] + duration[k]};
  }
  out.films = last.size();
  return out;
}

void expect_refused(const std::string& set, const std::vector<std::string>& words) {
  SCOPED_TRACE(set);
  const fs::path out = fresh_dir("inverter_refused");
  const CliResult r = cli(kTwentySteps + set + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

TEST(InverterScene, BadDriveValuesAreRefusedNamingTheKey) {
  expect_refused("--set motor.winding_rotor_capacitance=0", {"motor.winding_rotor_capacitance"});
  expect_refused("--set motor.rotor_frame_capacitance=-1e-9", {"motor.rotor_frame_capacitance"});
  expect_refused("--set motor.winding_frame_capacitance=nan", {"motor.winding_frame_capacitance"});
  // 10 kHz: half a period is 50 µs.
  expect_refused("--set drive.rise_time=6e-5", {"drive.rise_time", "half a switching period"});
  expect_refused("--set lubrication.breakdown_field=0", {"lubrication.breakdown_field"});
  expect_refused("--set lubrication.breakdown_field=-15e6", {"lubrication.breakdown_field"});
  expect_refused("--set drive.modulation_index=1.5", {"drive.modulation_index"});
  expect_refused("--set drive.dc_link_voltage=0", {"drive.dc_link_voltage"});
  expect_refused("--set drive.periods=0", {"drive.periods"});
  expect_refused("--set motor.bearings=0", {"motor.bearings"});
  expect_refused("--set lubrication.arc_resistance=0", {"lubrication.arc_resistance"});
  expect_refused("--set lubrication.model=\"dry\"", {"drive.model", "lubrication.model"});
  expect_refused("--set effects.electrical=false", {"drive.model", "effects.electrical"});
}

namespace {

// Hamrock & Dowson's (1977) minimum film of a ball–race contact, written out from the
// formula (docs/model.md §6.6) for the 6208 of data/bearings/6208.toml in steel (E = 210 GPa,
// ν = 0.3) and the scene's oil: η0 = 0.0196 Pa·s, α = 2.2e-8 1/Pa.
double hamrock_dowson_minimum(int race, double load, double speed) {
  const double rb = 0.0063, f = 0.52, E_prime = 210e9 / (1.0 - 0.3 * 0.3);
  const double eta = 0.0196, alpha = 2.2e-8;
  const double Rx = race == 1 ? rb * 0.024 / (0.024 + rb) : rb * 0.0366 / (0.0366 - rb);
  const double Ry = rb * (2.0 * f * rb) / (2.0 * f * rb - rb);
  const double k = 1.0339 * std::pow(Ry / Rx, 0.636);
  const double U = eta * speed / (E_prime * Rx), G = alpha * E_prime;
  const double W = load / (E_prime * Rx * Rx);
  return 3.63 * std::pow(U, 0.68) * std::pow(G, 0.49) * std::pow(W, -0.073) *
         (1.0 - std::exp(-0.68 * k)) * Rx;
}

}  // namespace

// The shipped scene on coarse rings: once the load and the speed are up, every drive window
// divides the common-mode voltage as the closed form BVR = C_wr/(C_wr + C_rf + 2·C_b) with
// the run's own sampled capacitance C_b (/observables/capacitance), every loaded film's
// threshold is 15 V/µm × Hamrock–Dowson's h_min for the recorded load and entrainment speed,
// each discharge starts at its film's threshold, and the summary's counts, rates and energy
// are those of the recorded discharges.
// `capacitive`: every loaded contact's film holds the bearing as a capacitor, so that the
// transient's divider is the capacitive one and the films break down; else asperity
// contacts short the bearing (mixed films) and its voltage stays below the critical one.
void check_inverter_run(const std::string& name, const std::string& extra, bool capacitive) {
  const fs::path out = fresh_dir(name);
  const CliResult r =
      cli("run --quiet " + kInverter + " --set rings.particles=3000 --set time.dt=2e-8 " + extra +
          " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const json s = json::parse(in)["discharges"];
  EXPECT_EQ(s["errors"], 0) << s.value("error", "");
  const auto f = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const auto window = f.read_double_dataset("/observables/drive/window_time").values;
  const auto bvr = f.read_double_dataset("/observables/drive/bvr_closed_form").values;
  const auto measured = f.read_double_dataset("/observables/drive/bvr_measured").values;
  const auto threshold = f.read_double_dataset("/observables/drive/threshold").values;
  const auto load = f.read_double_dataset("/observables/drive/contact_load").values;
  const auto speed = f.read_double_dataset("/observables/drive/entrainment_speed").values;
  const auto capacitance = f.read_double_series("/observables/capacitance");
  // Windows from 1.5 ms (the speed is up) every second 0.1 ms sample to 2.5 ms.
  ASSERT_EQ(window.size(), 6u);
  EXPECT_EQ(s["windows"], 6);
  const std::size_t contacts = 18;
  ASSERT_EQ(threshold.size(), window.size() * contacts);
  int gaps = 0;
  for (std::size_t w = 0; w < window.size(); ++w) {
    const auto at = std::find_if(capacitance.time.begin(), capacitance.time.end(),
                                 [&](double t) { return std::abs(t - window[w]) < 1e-9; });
    ASSERT_NE(at, capacitance.time.end()) << window[w];
    const double Cb = capacitance.value.values[std::size_t(at - capacitance.time.begin())];
    const double closed = 100e-12 / (100e-12 + 1e-9 + 2.0 * Cb);
    EXPECT_NEAR(bvr[w], closed, 1e-12 * closed);
    // The films' RC (ρ·ε ≈ 0.2 s) against the report step and the period: the transient's
    // divider departs from the capacitive one by ~1e-6.
    if (capacitive) {
      EXPECT_NEAR(measured[w] / closed, 1.0, 1e-5);
    }
    for (std::size_t i = 0; i < contacts; ++i) {
      const std::size_t k = w * contacts + i;
      if (!std::isfinite(threshold[k])) continue;
      ++gaps;
      const double h = hamrock_dowson_minimum(int(i % 2), load[k], speed[k]);
      EXPECT_NEAR(threshold[k], 15e6 * h, 1e-9 * threshold[k])
          << "window " << w << " contact " << i;
    }
  }
  EXPECT_GE(gaps, 6 * 2);  // at least one loaded ball's two films per window
  // Each discharge at its film's threshold.
  const auto when = f.read_double_dataset("/observables/discharges/window_time").values;
  const auto ball = f.read_int64_dataset("/observables/discharges/ball").values;
  const auto race = f.read_int64_dataset("/observables/discharges/race").values;
  const auto voltage = f.read_double_dataset("/observables/discharges/voltage").values;
  const auto energy = f.read_double_dataset("/observables/discharges/energy").values;
  // The films break down only where the bearing's voltage reaches its critical voltage.
  const double reached = s["bearing_voltage_max_V"].get<double>();
  const double critical = s["critical_voltage_V"]["min"].get<double>();
  EXPECT_EQ(!voltage.empty(), capacitive) << "bearing voltage " << reached << " V";
  if (voltage.empty()) {
    EXPECT_LT(reached, critical);
  }
  double total = 0.0;
  for (std::size_t d = 0; d < voltage.size(); ++d) {
    const std::size_t w =
        std::size_t(std::find(window.begin(), window.end(), when[d]) - window.begin());
    ASSERT_LT(w, window.size());
    const double th = threshold[w * contacts + 2 * std::size_t(ball[d]) + std::size_t(race[d])];
    EXPECT_NEAR(voltage[d], th, 1e-6 * th) << "discharge " << d;
    EXPECT_GT(energy[d], 0.0);
    total += energy[d];
  }
  EXPECT_EQ(s["count"].get<std::size_t>(), voltage.size());
  const double simulated = 6 * 5 * 1e-4;  // windows × periods × 1/f_s
  EXPECT_NEAR(s["simulated_s"].get<double>(), simulated, 1e-15);
  EXPECT_NEAR(s["rate_per_s"].get<double>(), double(voltage.size()) / simulated, 1e-9);
  if (total > 0.0) {
    EXPECT_NEAR(s["energy_J"]["total"].get<double>(), total, 1e-12 * total);
  }
  std::printf(
      "inverter scene %s: %zu discharges in %g s (%.4g /s), thresholds %.3g-%.3g V, BVR %.5g\n",
      name.c_str(), voltage.size(), simulated, s["rate_per_s"].get<double>(),
      s["threshold_V"]["min"].get<double>(), s["threshold_V"]["max"].get<double>(),
      s["bearing_voltage_ratio"]["closed_form"]["mean"].get<double>());
  fs::remove_all(out);
}

TEST(InverterScene, DischargesAndBearingVoltageRatioFollowTheFilmsAndTheDivider) {
  check_inverter_run("inverter_run", "", true);
}

// 600 N at 2000 rpm: mixed films whose asperity contacts conduct beside picofarad films
// (where IDACalcIC alone did not find consistent restarts): the bearing is shorted, its
// voltage stays below the films' critical voltage and nothing discharges.
TEST(InverterScene, MixedFilmsShortTheBearingAtLightLoadAndLowSpeed) {
  check_inverter_run("inverter_light", "--set shaft.speed=209.44 --set load.Fr=-600", false);
}

// The comparison with "The Influence of Load and Speed on the Initial Breakdown of Rolling
// Bearings Exposed to Electrical Currents" (Lubricants 12(1):1, 2024; docs/studies.md,
// "Bearing currents: critical voltage and discharge rate over speed and load"), on the
// shipped scene's coarse rings and 6 windows of one period (the critical voltage is the
// films' thresholds through each ball's divider: no long transient needed). Measured first
// breakdowns, Table A1: 3–4.5 V at 2000 rpm and 5–6 V at 7000 rpm (Fr = 1800 N, Fa = 900 N),
// 1.5–2.5 V at Fr = 600 N (7000 rpm).
// - Agrees: the largest critical voltage rises with speed, 2000 < 4000 < 7000 rpm at 1800 N
//   (thicker films: h_min ∝ u^0.68), and with load, 600 < 1200 < 1800 N at 7000 rpm.
// - But not through the film's load term (h_min ∝ W^−0.073 thins it under load): through
//   the entrainment speed, which the skidding balls lose at light load, and through which
//   balls are loaded (light load: thin films of barely loaded balls set the minimum). The
//   skid is the balls' spin-up after the start from rest (docs/model.md §8.2; the windows
//   end at 2.5 ms, the cage reaches its kinematic speed after ~8 ms at 600 N and ~3 ms at
//   1800 N; BallKinematics.* in test_kinematics.cpp): not a steady-state trend.
// - Disagrees at 2000 rpm: the mixed films' asperity contacts short the bearing, nothing
//   breaks down (its voltage stays below the critical one), where the measurement found
//   first breakdowns.
TEST(InverterScene, CriticalVoltageRisesWithSpeedAndLoadAsTheLubricantsMeasurements) {
  struct Case {
    double rpm, load;
    double critical_max = 0.0, critical_min = 0.0, bearing_max = 0.0;
    double most_loaded_threshold = 0.0;  // [V] mean over windows of the most loaded film's
    double most_loaded_speed = 0.0;      // [m/s] its entrainment speed, as the threshold
    int count = 0;
  };
  std::vector<Case> cases = {{2000, 1800}, {4000, 1800}, {7000, 1800}, {7000, 1200}, {7000, 600}};
  for (Case& c : cases) {
    const fs::path out = fresh_dir("inverter_lubricants");
    const double omega = c.rpm * 2.0 * std::numbers::pi / 60.0;
    const CliResult r = cli("run --quiet " + kInverter +
                            " --set rings.particles=3000 --set time.dt=2e-8 --set drive.periods=1"
                            " --set shaft.speed=" +
                            std::to_string(omega) + " --set load.Fr=-" + std::to_string(c.load) +
                            " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(out / "summary.json");
    const json s = json::parse(in)["discharges"];
    EXPECT_EQ(s["errors"], 0) << c.rpm << " rpm, " << c.load << " N";
    EXPECT_EQ(s["windows"], 6);
    c.critical_max = s["critical_voltage_V"]["max"].get<double>();
    c.critical_min = s["critical_voltage_V"]["min"].get<double>();
    c.bearing_max = s["bearing_voltage_max_V"].get<double>();
    c.count = s["count"].get<int>();
    const auto f = bearingsim::output::H5File::open_read_only(out / "results.h5");
    const auto threshold = f.read_double_dataset("/observables/drive/threshold").values;
    const auto load = f.read_double_dataset("/observables/drive/contact_load").values;
    const auto speed = f.read_double_dataset("/observables/drive/entrainment_speed").values;
    const std::size_t contacts = 18, windows = threshold.size() / contacts;
    ASSERT_EQ(windows, 6u);
    // The most loaded film that carries a gap (a film in mixed lubrication may carry none).
    int gapped = 0;
    for (std::size_t w = 0; w < windows; ++w) {
      std::size_t most = contacts * windows;
      for (std::size_t k = w * contacts; k < (w + 1) * contacts; ++k)
        if (std::isfinite(threshold[k]) && (most == contacts * windows || load[k] > load[most]))
          most = k;
      if (most == contacts * windows) continue;
      c.most_loaded_threshold += threshold[most];
      c.most_loaded_speed += speed[most];
      ++gapped;
    }
    if (c.rpm > 2000) {
      EXPECT_EQ(gapped, 6) << c.rpm << " rpm, " << c.load << " N";
    }
    if (gapped > 0) {
      c.most_loaded_threshold /= gapped;
      c.most_loaded_speed /= gapped;
    }
    std::printf(
        "%5.0f rpm %5.0f N: critical voltage %.2f-%.2f V, most loaded film %.2f V at %.2f m/s, "
        "%d discharges, bearing voltage up to %.3g V\n",
        c.rpm, c.load, c.critical_min, c.critical_max, c.most_loaded_threshold, c.most_loaded_speed,
        c.count, c.bearing_max);
    fs::remove_all(out);
  }
  const Case &slow = cases[0], &mid = cases[1], &fast = cases[2];
  const Case &medium_load = cases[3], &light = cases[4];
  // Speed, as measured: rising.
  EXPECT_LT(slow.critical_max, mid.critical_max);
  EXPECT_LT(mid.critical_max, fast.critical_max);
  // Load, as measured: rising at 7000 rpm ...
  EXPECT_LT(light.critical_max, medium_load.critical_max);
  EXPECT_LT(medium_load.critical_max, fast.critical_max);
  // ... but not through Hamrock–Dowson's load term, which alone thins the film under 3× the
  // load by 7.7 % (×0.923): the most loaded film's threshold rises with the load, because
  // its entrainment speed does (the balls skid at light load, and the film thins with
  // u^0.68).
  EXPECT_GT(fast.most_loaded_threshold, light.most_loaded_threshold);
  EXPECT_GT(fast.most_loaded_speed, light.most_loaded_speed);
  // 2000 rpm: shorted, no breakdown (the measurement: breakdowns at 3–4.5 V).
  EXPECT_EQ(slow.count, 0);
  EXPECT_LT(slow.bearing_max, slow.critical_min);
  // Above 2000 rpm the films break down in the model too.
  EXPECT_GT(mid.count, 0);
  EXPECT_GT(fast.count, 0);
  EXPECT_GT(light.count, 0);
  std::printf(
      "speed 2000->7000 rpm at 1800 N: critical voltage x%.2f (measured x1.1-2.0, "
      "Hamrock-Dowson's film x%.2f); load 600->1800 N at 7000 rpm: x%.2f (measured x2-4)\n",
      fast.critical_max / slow.critical_max, std::pow(3.5, 0.68),
      fast.critical_max / light.critical_max);
}

// The drive's transient in ngspice (`--electrical ngspice`: the films' gaps as switches with
// hysteresis) against the native IDA with root finding, on the scene reduced to two windows
// of two periods: the same discharges (ball, race) at the same times within one report step,
// at the same voltages, with the same charges, and both transients' divider the closed form.
TEST(InverterScene, NgspiceAndNativeDriveTransientsAgreeOnTheDischarges) {
  const std::string reduced =
      "run --quiet " + kInverter +
      " --set rings.particles=3000 --set time.dt=2e-8 --set time.duration=1.7e-3"
      " --set drive.periods=2 ";
  std::map<std::string, bearingsim::output::H5File> runs;
  std::vector<fs::path> folders;
  for (const std::string backend : {"native", "ngspice"}) {
    const fs::path out = fresh_dir("inverter_" + backend);
    const CliResult r = cli(reduced + "--electrical " + backend + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(out / "summary.json");
    EXPECT_EQ(json::parse(in)["discharges"]["errors"], 0) << backend;
    runs.emplace(backend, bearingsim::output::H5File::open_read_only(out / "results.h5"));
    folders.push_back(out);
  }
  const auto& native = runs.at("native");
  const auto& spice = runs.at("ngspice");
  auto both = [&](const std::string& name) {
    return std::pair{native.read_double_dataset(name).values,
                     spice.read_double_dataset(name).values};
  };
  const auto [bvr_n, bvr_s] = both("/observables/drive/bvr_measured");
  const auto [closed, closed_s] = both("/observables/drive/bvr_closed_form");
  ASSERT_EQ(closed.size(), 2u);
  for (std::size_t w = 0; w < closed.size(); ++w) {
    EXPECT_NEAR(closed_s[w], closed[w], 1e-9 * closed[w]);  // C_b of the same network
    EXPECT_NEAR(bvr_n[w] / closed[w], 1.0, 1e-5);
    EXPECT_NEAR(bvr_s[w] / closed[w], 1.0, 1e-5);
  }
  const std::string d = "/observables/discharges/";
  const auto [time_n, time_s] = both(d + "time");
  const auto [volt_n, volt_s] = both(d + "voltage");
  const auto [charge_n, charge_s] = both(d + "charge");
  const auto ball_n = native.read_int64_dataset(d + "ball").values;
  const auto ball_s = spice.read_int64_dataset(d + "ball").values;
  const auto race_n = native.read_int64_dataset(d + "race").values;
  const auto race_s = spice.read_int64_dataset(d + "race").values;
  ASSERT_GT(time_n.size(), 10u);
  ASSERT_EQ(time_s.size(), time_n.size());
  const double step = 1e-4 / 200;  // a period over points_per_period
  double worst_time = 0.0, worst_charge = 0.0;
  for (std::size_t k = 0; k < time_n.size(); ++k) {
    EXPECT_EQ(ball_s[k], ball_n[k]) << k;
    EXPECT_EQ(race_s[k], race_n[k]) << k;
    EXPECT_NEAR(time_s[k], time_n[k], step) << k;
    EXPECT_NEAR(volt_s[k], volt_n[k], 0.01 * volt_n[k]) << k;
    EXPECT_NEAR(charge_s[k], charge_n[k], 0.01 * charge_n[k]) << k;
    worst_time = std::max(worst_time, std::abs(time_s[k] - time_n[k]));
    worst_charge = std::max(worst_charge, std::abs(charge_s[k] / charge_n[k] - 1.0));
  }
  std::printf(
      "drive in ngspice vs native: %zu discharges, times within %.3g s, charges within %.3g\n",
      time_n.size(), worst_time, worst_charge);
  for (const fs::path& f : folders) fs::remove_all(f);
}

// At 60 rad/s the loaded balls run in mixed films: their milliohm asperity contacts short
// the bearing beside the unloaded balls' picofarad films. Both transients run every window
// (the native consistent start's dense solve had its columns of farads and siemens 19
// decades apart; ngspice cut its step to 1e-20 s at the drive's edges, its current
// tolerance a nanoampere of the edges' amperes: docs/model.md §14.3), and they agree on the
// bearing's voltage, a divider of the edges' currents C_wr·dv/dt over the metallic resistance.
TEST(InverterScene, AShortedBearingRunsEveryWindowInBothBackends) {
  const std::string slow = "run --quiet " + kInverter +
                           " --set rings.particles=3000 --set time.dt=2e-8"
                           " --set shaft.speed=60 --set drive.periods=2 ";
  std::map<std::string, bearingsim::output::H5File> runs;
  std::vector<fs::path> folders;
  for (const std::string backend : {"native", "ngspice"}) {
    const fs::path out = fresh_dir("inverter_shorted_" + backend);
    const CliResult r = cli(slow + "--electrical " + backend + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(out / "summary.json");
    const json d = json::parse(in)["discharges"];
    EXPECT_EQ(d["errors"], 0) << backend << ": " << d.value("error", "");
    EXPECT_EQ(d["windows"], 6) << backend;
    EXPECT_EQ(d["count"], 0) << backend;  // shorted: no film reaches its threshold
    runs.emplace(backend, bearingsim::output::H5File::open_read_only(out / "results.h5"));
    folders.push_back(out);
  }
  const auto v_n = runs.at("native").read_double_dataset("/observables/drive/bearing_voltage");
  const auto v_s = runs.at("ngspice").read_double_dataset("/observables/drive/bearing_voltage");
  ASSERT_EQ(v_n.values.size(), v_s.values.size());
  double largest = 0.0;
  for (double v : v_n.values) largest = std::max(largest, std::abs(v));
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(largest, 1e-3);  // microvolts: the films never see their volts
  // On an edge, both carry the same voltage; between edges, none (the short's R·C is
  // femtoseconds), but for ngspice's trapezoidal ringing of its stiffest capacitors.
  double worst_edge = 0.0, worst_between = 0.0;
  int edges = 0;
  for (std::size_t k = 0; k < v_n.values.size(); ++k) {
    if (std::abs(v_n.values[k]) > 0.01 * largest) {
      ++edges;
      worst_edge = std::max(worst_edge, std::abs(v_s.values[k] / v_n.values[k] - 1.0));
    } else {
      worst_between = std::max(worst_between, std::abs(v_s.values[k]));
    }
  }
  EXPECT_GT(edges, 6);
  EXPECT_LT(worst_edge, 1e-5);
  EXPECT_LT(worst_between, 0.01 * largest);
  std::printf(
      "shorted bearing: %.3g V on %d edge points, ngspice vs native within %.3g there; "
      "between edges below %.3g V\n",
      largest, edges, worst_edge, worst_between);
  for (const fs::path& f : folders) fs::remove_all(f);
}

// drive.inherit_charge: each window after the first goes on from the last one's end — the
// bearing's voltage at its start is the voltage the last window left (the rotor's charge),
// the first window alone starts from rest. lubrication.recovery_time: fewer discharges (a
// film recovers before it can break down again), the same in ngspice as in native.
TEST(InverterScene, WindowsGoOnFromTheLastOnesChargeAndFilmsRecover) {
  const std::string reduced =
      "run --quiet " + kInverter +
      " --set rings.particles=3000 --set time.dt=2e-8 --set time.duration=1.7e-3"
      " --set drive.periods=2 ";
  const fs::path out = fresh_dir("inverter_inherit");
  CliResult r = cli(reduced + "--set drive.inherit_charge=true --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  {
    const auto f = bearingsim::output::H5File::open_read_only(out / "results.h5");
    const auto from_rest = f.read_int64_dataset("/observables/drive/from_rest").values;
    ASSERT_EQ(from_rest, (std::vector<std::int64_t>{1, 0}));
    const auto v = f.read_double_dataset("/observables/drive/bearing_voltage").values;
    const std::size_t p = v.size() / 2;
    EXPECT_NEAR(v[p], v[p - 1], 1e-9 * std::max(1.0, std::abs(v[p - 1])));
    EXPECT_NE(v[p - 1], 0.0);
  }
  std::ifstream in(out / "summary.json");
  const json inherited = json::parse(in)["discharges"];
  EXPECT_EQ(inherited["errors"], 0);
  EXPECT_EQ(inherited["drive"]["inherit_charge"], true);
  const fs::path quick = fresh_dir("inverter_recovery_0"), slow = fresh_dir("inverter_recovery");
  ASSERT_EQ(cli(reduced + "--out " + quick.string()).code, 0);
  r = cli(reduced + "--set lubrication.recovery_time=5e-5 --out " + slow.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream qin(quick / "summary.json"), sin(slow / "summary.json");
  const json q = json::parse(qin)["discharges"], s = json::parse(sin)["discharges"];
  EXPECT_EQ(s["errors"], 0);
  EXPECT_GT(q["count"].get<int>(), 0);
  // Without recovery a film breaks down again within 50 µs; with it none does, so the
  // bearing's voltage either discharges less or breaks another film (which films are ready
  // depends on the balls' dynamics: with the ball_approach damper 52 discharges of 2 films
  // become 52 of 8, with the paper's 48 of 6).
  const FilmRepeats quick_repeats = film_repeats(quick, 5e-5),
                    slow_repeats = film_repeats(slow, 5e-5);
  EXPECT_GT(quick_repeats.within, 0);
  EXPECT_EQ(slow_repeats.within, 0);
  EXPECT_TRUE(s["count"].get<int>() < q["count"].get<int>() ||
              slow_repeats.films > quick_repeats.films);
  std::printf(
      "recovery 0: %d discharges of %zu films (%d within 50 us of the film's last); "
      "50 us: %d of %zu\n",
      q["count"].get<int>(), quick_repeats.films, quick_repeats.within, s["count"].get<int>(),
      slow_repeats.films);
  // Going on with a recovery time: a film held at a window's end is held on in the next
  // (DriveState::held_for), so no film breaks down before its recovery ends, across windows
  // as within them; in ngspice too (the hold handed on a PWL step, the recovery XSPICE's
  // delayed buffer), with the same discharges at the same times within one report step.
  struct Chain {
    std::vector<double> time;
    std::vector<std::int64_t> ball, race;
  };
  const auto chained_run = [&](const std::string& backend, const fs::path& folder) {
    const CliResult run =
        cli(reduced +
            "--set lubrication.recovery_time=5e-5 --set drive.inherit_charge=true "
            "--electrical " +
            backend + " --out " + folder.string());
    EXPECT_EQ(run.code, 0) << run.err;
    std::ifstream summary(folder / "summary.json");
    EXPECT_EQ(json::parse(summary)["discharges"]["errors"], 0) << backend;
    const auto f = bearingsim::output::H5File::open_read_only(folder / "results.h5");
    const std::string g = "/observables/discharges/";
    const auto run_time = f.read_double_dataset(g + "run_time").values;
    const auto duration = f.read_double_dataset(g + "duration").values;
    Chain chain{f.read_double_dataset(g + "time").values, f.read_int64_dataset(g + "ball").values,
                f.read_int64_dataset(g + "race").values};
    const auto windows = f.read_double_dataset("/observables/drive/window_time").values;
    EXPECT_EQ(windows.size(), 2u);
    if (windows.size() != 2u) return chain;
    const double window_end = windows[0] + 2e-4, recovery = 5e-5;  // two periods of 10 kHz
    std::map<std::pair<std::int64_t, std::int64_t>, double> last_end;
    int held_across = 0;
    for (std::size_t k = 0; k < run_time.size(); ++k) {
      const auto film = std::pair{chain.ball[k], chain.race[k]};
      // The drive's time runs on: window 2's t = 0 is window 1's end.
      const double start =
          run_time[k] < windows[1] ? run_time[k] : window_end + run_time[k] - windows[1];
      if (const auto e = last_end.find(film); e != last_end.end()) {
        EXPECT_GE(start, e->second + recovery - 1e-12) << backend << k;
        if (run_time[k] >= windows[1] && e->second < window_end &&
            e->second + recovery > window_end)
          ++held_across;
      }
      last_end[film] = start + duration[k];
    }
    EXPECT_GT(held_across, 0) << backend;  // some film was held over the hand-over
    std::printf("%s chained recovery: %zu discharges, %d films held across the hand-over\n",
                backend.c_str(), run_time.size(), held_across);
    return chain;
  };
  const fs::path chained = fresh_dir("inverter_recovery_chained"),
                 chained_spice = fresh_dir("inverter_recovery_ngspice");
  const Chain native = chained_run("native", chained);
  const Chain spice = chained_run("ngspice", chained_spice);
  ASSERT_EQ(spice.time.size(), native.time.size());
  const double step = 1e-4 / 200;  // a period over points_per_period
  double worst = 0.0;
  for (std::size_t k = 0; k < native.time.size(); ++k) {
    EXPECT_EQ(spice.ball[k], native.ball[k]) << k;
    EXPECT_EQ(spice.race[k], native.race[k]) << k;
    EXPECT_NEAR(spice.time[k], native.time[k], step) << k;
    worst = std::max(worst, std::abs(spice.time[k] - native.time[k]));
  }
  std::printf("chained recovery, ngspice vs native: %zu discharges, times within %.3g s\n",
              native.time.size(), worst);
  for (const fs::path& f : {out, quick, slow, chained, chained_spice}) fs::remove_all(f);
}
