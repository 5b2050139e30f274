// Hard cases stay numerically stable (reduced rings, 3,000 particles): each runs to its end
// with finite outputs, or is refused before it starts.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "mechanics/integrators/integrator.hpp"
#include "output/h5file.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"
#include "summary_checks.hpp"

namespace fs = std::filesystem;
using namespace bearingsim::app;
using bearingsim::app::testing::vertical_sum;
using nlohmann::json;

namespace {

std::vector<std::string> small(std::vector<std::string> extra) {
  std::vector<std::string> o = {"rings.particles=3000", "time.duration=0.0015",
                                "shaft.ramp_start=0.0002", "shaft.ramp=0.0004",
                                "output.snapshots=[]", "time.dt=2e-8",
                                // The paper's stiffness, which these cases were written for.
                                "contact.ball_race_stiffness=\"paper\""};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

RunOutcome run(const std::vector<std::string>& overrides, const std::string& tag) {
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_hard_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(out);
  RunOptions options;
  options.out_dir = out;
  options.quiet = true;
  RunOutcome o = run_scene(Scene::embedded_default(overrides), options);
  fs::remove_all(out);
  return o;
}

// A run whose output folder is kept for the test to read; removed by the caller.
struct KeptRun {
  RunOutcome outcome;
  fs::path out;
};
KeptRun run_kept(const std::vector<std::string>& overrides, const std::string& tag) {
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_hard_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(out);
  RunOptions options;
  options.out_dir = out;
  options.quiet = true;
  return {run_scene(Scene::embedded_default(overrides), options), out};
}

// Every number in the summary is finite (infinities are written as the strings "inf").
void expect_finite(const json& j, const std::string& path = "") {
  if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << path;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) expect_finite(*it, path + "/" + it.key());
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_finite(j[i], path + "/" + std::to_string(i));
  }
}

}  // namespace

TEST(HardCases, TenTimesTheLoad) {
  const RunOutcome o = run(small({"load.Fr=-60000"}), "load60k");
  ASSERT_EQ(o.status, "complete") << o.error;
  expect_finite(o.summary);
  EXPECT_NEAR(vertical_sum(o.summary["load_distribution"]), 60000.0, 0.1 * 60000.0);
}

TEST(HardCases, TenTimesTheSpeed) {
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_hard_speed_" + std::to_string(getpid()));
  RunOptions options;
  options.out_dir = out;
  options.quiet = true;
  const RunOutcome o = run_scene(
      Scene::embedded_default(small({"shaft.speed=5000", "output.interval=1e-5"})), options);
  ASSERT_EQ(o.status, "complete") << o.error;
  expect_finite(o.summary);
  // Stability, not accuracy, is asked of this case: the shaft stays pressed into the
  // balls, its deflection bounded (at 120 m/s over the particles' bumps the light rigid
  // ring chatters, so instants can catch it airborne). The cage is not asserted: balls out
  // of the load zone, pressed on the outer race alone by ~1 kN of centrifugal force, are
  // braked there and the cage skids below ω/2·(1 − γ) at this speed.
  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const auto shaft = file.read_double_series("/observables/shaft");
  double mean = 0.0, largest = 0.0;
  int frames = 0;
  for (std::size_t f = 0; f < shaft.frames(); ++f) {
    if (shaft.time[f] < 0.0008) continue;
    const double deflection = shaft.value.values[f * 6 + 5];
    mean += deflection;
    largest = std::max(largest, std::abs(deflection));
    ++frames;
  }
  ASSERT_GT(frames, 50);
  mean /= frames;
  const double static_deflection = o.summary["theory"]["radial_deflection_m"].get<double>();
  EXPECT_GT(mean, 0.0);
  EXPECT_LT(largest, 5.0 * std::abs(static_deflection) + 1e-5);
  fs::remove_all(out);
}

TEST(HardCases, StepAtNineTenthsOfTheLimitRunsAndAboveIsRefused) {
  // The limit of this scene, as the program computes it.
  const RunOutcome probe = run(small({"time.duration=1e-6"}), "probe");
  const double limit = probe.summary["time"]["dt_critical_s"].get<double>();
  ASSERT_GT(limit, 0.0);
  auto dt = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << "time.dt=" << v;
    return os.str();
  };
  const std::string at = dt(0.9 * limit);
  const KeptRun k = run_kept(small({at, "electrical.sample_rate=20000"}), "dt09");
  ASSERT_EQ(k.outcome.status, "complete") << k.outcome.error;
  expect_finite(k.outcome.summary);
  // The balls carry the load on average over the frames after the ramps (0.6 ms): at one
  // instant the shaft's inertia takes part of it (on these coarse races the last frame's
  // Σ Q cos ψ scatters by ±12 % with the ball_approach damper, ±7 % with the paper's).
  {
    auto file = bearingsim::output::H5File::open_read_only(k.out / "results.h5");
    const auto load = file.read_double_series("/observables/ball_load");
    const auto psi = file.read_double_series("/observables/ball_psi");
    const std::size_t balls = load.value.values.size() / load.frames();
    double sum = 0.0;
    int frames = 0;
    for (std::size_t f = 0; f < load.frames(); ++f) {
      if (load.time[f] < 0.0006) continue;
      for (std::size_t b = 0; b < balls; ++b)
        sum += load.value.values[f * balls + b] * std::cos(psi.value.values[f * balls + b]);
      ++frames;
    }
    ASSERT_GT(frames, 5);
    EXPECT_NEAR(sum / frames, 6000.0, 0.1 * 6000.0);
  }
  fs::remove_all(k.out);
  EXPECT_THROW(run(small({dt(1.01 * limit), "electrical.sample_rate=20000"}), "dt101"), SceneError);
}

// Openings and closings of the bearing's circuit (no ball touching both races, then one
// again) over the samples from `from` on.
struct CircuitChanges {
  int openings = 0, closings = 0, samples = 0;
};
CircuitChanges circuit_changes(const fs::path& out, double from) {
  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const auto conducting = file.read_double_series("/observables/conducting_balls");
  CircuitChanges c;
  int previous = -1;
  for (std::size_t k = 0; k < conducting.frames(); ++k) {
    if (conducting.time[k] < from) continue;
    const int closed = conducting.value.values[k] > 0.0 ? 1 : 0;
    if (previous == 1 && closed == 0) ++c.openings;
    if (previous == 0 && closed == 1) ++c.closings;
    previous = closed;
    ++c.samples;
  }
  return c;
}

// At 1 N nothing holds the balls between the races: the shaft bounces on them, and the
// bearing's circuit opens and closes again and again at speed; under the nominal 6 kN the
// same scene's load zone never lets go (at least three balls always conduct).
TEST(HardCases, NearZeroLoadBallsChatter) {
  const KeptRun chatter = run_kept(small({"load.Fr=-1"}), "chatter");
  const KeptRun loaded = run_kept(small({}), "loaded");
  ASSERT_EQ(chatter.outcome.status, "complete") << chatter.outcome.error;
  ASSERT_EQ(loaded.outcome.status, "complete") << loaded.outcome.error;
  expect_finite(chatter.outcome.summary);
  const json& e = chatter.outcome.summary["electrical"];
  const double from = e["statistics_from_s"].get<double>();  // at speed, after the ramps
  const CircuitChanges at_1N = circuit_changes(chatter.out, from);
  const CircuitChanges at_6kN = circuit_changes(loaded.out, from);
  ASSERT_GT(at_1N.samples, 20);
  // Contacts open and close, repeatedly: the bearing is neither always open nor always closed.
  EXPECT_GE(at_1N.openings, 3);
  EXPECT_GE(at_1N.closings, 3);
  EXPECT_GT(e["open_samples"].get<int>(), 0);
  EXPECT_LT(e["open_samples"].get<int>(), e["samples_in_window"].get<int>());
  EXPECT_EQ(at_6kN.openings, 0);
  EXPECT_EQ(loaded.outcome.summary["electrical"]["open_samples"].get<int>(), 0);
  fs::remove_all(chatter.out);
  fs::remove_all(loaded.out);
}

TEST(HardCases, ClearanceNarrowsTheLoadZoneAndOpensBallCircuits) {
  const RunOutcome tight = run(small({}), "noclear");
  const RunOutcome loose = run(small({"bearing.clearance=4e-5"}), "clear");
  ASSERT_EQ(loose.status, "complete") << loose.error;
  expect_finite(loose.summary);
  EXPECT_LT(loose.summary["theory"]["epsilon"].get<double>(), 0.5);
  EXPECT_LT(loose.summary["load_distribution"]["loaded_balls"].get<int>(),
            tight.summary["load_distribution"]["loaded_balls"].get<int>());
  EXPECT_LT(loose.summary["electrical"]["conducting_balls_mean"].get<double>(),
            tight.summary["electrical"]["conducting_balls_mean"].get<double>());
}

TEST(HardCases, AllBallsOutOfContactIsAnOpenBearingNotANaN) {
  // No load and clearance: nothing presses the balls on both races.
  const RunOutcome o = run(small({"load.Fr=0", "bearing.clearance=4e-5", "shaft.speed=0"}), "open");
  ASSERT_EQ(o.status, "complete") << o.error;
  expect_finite(o.summary);
  const json& e = o.summary["electrical"];
  EXPECT_TRUE(e["open"].get<bool>());
  EXPECT_EQ(e["open_samples"].get<int>(), e["samples_in_window"].get<int>());
  EXPECT_TRUE(e["R_mean_ohm"].is_null());
}

// H = kinetic + contact energy − F·x_shaft (the constant load's potential) over the frames
// from `from` on: its largest departure from its first value, and the scale F·|δ|max of
// the load's work, for a frictionless, undamped run (gravity off).
struct EnergyDrift {
  double drift = 0.0, scale = 0.0, kinetic_max = 0.0;
  int frames = 0;
};
EnergyDrift energy_drift(const fs::path& out, double from, double Fr) {
  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const auto energy = file.read_double_series("/observables/energy");
  const auto shaft = file.read_double_series("/observables/shaft");
  EnergyDrift d;
  double first = 0.0;
  for (std::size_t f = 0; f < energy.frames(); ++f) {
    if (energy.time[f] < from) continue;
    const double kinetic = energy.value.values[2 * f], contacts = energy.value.values[2 * f + 1];
    const double y = shaft.value.values[6 * f + 1];  // the load acts along y
    const double h = kinetic + contacts - Fr * y;
    if (d.frames++ == 0) first = h;
    d.drift = std::max(d.drift, std::abs(h - first));
    d.scale = std::max(d.scale, std::abs(Fr * y));
    d.kinetic_max = std::max(d.kinetic_max, kinetic);
  }
  return d;
}

// Without friction and damping every force is conservative once the load's ramp is over:
// with the shaft still, H is a constant of the motion. Velocity Verlet keeps it to a drift
// that shrinks with the step (measured 1e-7 of the load's work at 2e-8 s, 1.8× less at
// 1e-8 s: between first and second order, as contacts close and open inside steps).
// Turning, the shaft's imposed rotation does work through the particles' bumps; there the
// energy must stay below what the balls would have moving with the inner race's surface
// (a frictionless ball is only knocked by the bumps, never dragged along).
TEST(HardCases, FrictionlessUndampedRunsStayBounded) {
  const std::vector<std::string> conservative = {"effects.friction=false", "effects.damping=false",
                                                 "load.ramp=0.0005", "output.interval=1e-5",
                                                 "effects.electrical=false"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> o = conservative;
    o.insert(o.end(), extra.begin(), extra.end());
    return small(o);
  };
  const double Fr = -6000.0, ramp_end = 0.0005;
  const KeptRun still = run_kept(with({"shaft.speed=0"}), "still");
  const KeptRun still_fine = run_kept(with({"shaft.speed=0", "time.dt=1e-8"}), "still_fine");
  ASSERT_EQ(still.outcome.status, "complete") << still.outcome.error;
  ASSERT_EQ(still_fine.outcome.status, "complete") << still_fine.outcome.error;
  const EnergyDrift coarse = energy_drift(still.out, ramp_end, Fr);
  const EnergyDrift fine = energy_drift(still_fine.out, ramp_end, Fr);
  ASSERT_GT(coarse.frames, 50);
  ASSERT_GT(coarse.scale, 0.0);
  EXPECT_LT(coarse.drift, 1e-5 * coarse.scale);
  EXPECT_LT(fine.drift, coarse.drift)
      << coarse.drift << " J at 2e-8 s, " << fine.drift << " J at 1e-8 s";

  const KeptRun turning = run_kept(with({}), "turning");
  ASSERT_EQ(turning.outcome.status, "complete") << turning.outcome.error;
  expect_finite(turning.outcome.summary);
  // The embedded default scene's 6208 (data/bearings/6208.toml), steel balls, 500 rad/s.
  const double rb = 0.0063, inner_race_radius = 0.024, balls = 9.0;
  const double surface_speed = 500.0 * inner_race_radius;
  const double ball_mass = 4.0 / 3.0 * std::numbers::pi * rb * rb * rb * 7800.0;
  const EnergyDrift turned = energy_drift(turning.out, ramp_end, Fr);
  EXPECT_LT(turned.kinetic_max, balls * 0.5 * ball_mass * surface_speed * surface_speed);
  for (const KeptRun* r : {&still, &still_fine, &turning}) fs::remove_all(r->out);
}

TEST(InitialState, EquilibriumStartCarriesTheLoadFromTheFirstFrame) {
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_eqstart_" + std::to_string(getpid()));
  RunOptions options;
  options.out_dir = out;
  options.quiet = true;
  const RunOutcome o =
      run_scene(Scene::embedded_default(small({"time.initial_state=equilibrium"})), options);
  ASSERT_EQ(o.status, "complete") << o.error;
  EXPECT_EQ(o.summary["time"]["initial_state"]["kind"], "equilibrium");
  auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const auto inner = file.read_double_series("/observables/ball_load_inner");
  const auto psi = file.read_double_series("/observables/ball_psi");
  ASSERT_GT(inner.frames(), 1u);
  double sum = 0.0;
  for (std::size_t b = 0; b < 9; ++b) sum += inner.value.values[b] * std::cos(psi.value.values[b]);
  // Frame 0, t = 0: no settling transient. (The shaft's balance is exact in the solve; Q is
  // the radial part of each ball's micro-contact forces, whose normals lean a little off
  // the radial line, hence the 0.5 %.)
  EXPECT_NEAR(sum, 6000.0, 5e-3 * 6000.0);
  fs::remove_all(out);
}

// Without the cage nothing turns it: the cage stands still while the balls still carry Fr.
TEST(Effects, WithoutTheCageTheBallsStillCarryTheLoad) {
  const RunOutcome o = run(small({"effects.cage=false", "effects.electrical=false"}), "nocage");
  ASSERT_EQ(o.status, "complete") << o.error;
  EXPECT_EQ(o.summary["kinematics"]["cage_rad_s"].get<double>(), 0.0);
  EXPECT_NEAR(vertical_sum(o.summary["load_distribution"]), 6000.0, 0.1 * 6000.0);
  const auto& effects = o.summary["effects"];
  EXPECT_EQ(std::find(effects.begin(), effects.end(), "cage"), effects.end());
}

// CVODE through the same hard cases, with the state looked at every 1e-6 s (8× the
// explicit limit, which does not bind an adaptive integrator): chattering balls at
// near-zero load (contacts closing and opening all the time), and ten times the load.
TEST(HardCases, CvodeThroughChatterAndTenTimesTheLoad) {
  // The paper's damper: with ball_approach CVODE does not get past 0.42 ms at 60 kN (the
  // speed ramp; docs/model.md §5.3), where it took 2 s for the whole 1.5 ms.
  for (const char* load : {"load.Fr=-1", "load.Fr=-60000"}) {
    const RunOutcome o =
        run(small({load, "time.integrator=\"cvode\"", "time.dt=1e-6",
                   "electrical.sample_rate=20000", "contact.normal_damping=\"micro_contact\""}),
            "cvode");
    ASSERT_EQ(o.status, "complete") << load << ": " << o.error;
    expect_finite(o.summary);
    EXPECT_GT(o.summary["time"]["contact_events"].get<double>(), 0.0) << load;
    // At 60 kN the balls carry the load; at 1 N they chatter, and an instant's loads are
    // impacts, not a balance (as in the Verlet case, only stability is asked there).
    if (std::string(load) == "load.Fr=-60000") {
      EXPECT_NEAR(vertical_sum(o.summary["load_distribution"]), 60000.0, 0.1 * 60000.0);
    }
  }
}
