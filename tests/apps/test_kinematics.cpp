// The balls' spin-up after a start from rest, and their steady state, against independent
// theory (docs/model.md §8.2, "Spin-up from rest"): the light-load inverter scene at
// 7000 rpm and 600 N, whose balls skid through the scene's own 2.5 ms.
// - Spin-up: the shaft's race slides under the balls, and Coulomb's friction µQ on both
//   races is all that can drive the chain of balls and cage elements round. Its angular
//   acceleration is therefore at most 2µ·ΣQ/(Z·m_b·R_pitch), with ΣQ the balls' loads of
//   Harris's rigid-ring distribution (N = 3/2, no clearance): the cage can never be faster
//   than that bound times the time since the shaft started turning.
// - Steady state: given the time, the cage turns at ω/2·(1 − r_b/R_pitch), the most loaded
//   ball spins at pure rolling, Ω·R_pitch/r_b, and its inner-race film is entrained at
//   (ω − Ω)·R_i, the pure-rolling value.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "output/h5file.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::CliResult;
using bearingsim::app::testing::fresh_dir;
using nlohmann::json;

TEST(BallKinematics, LightlyLoadedBallsSkidAsCoulombAllowsThenRollAsPureRollingTheory) {
  const std::string scene = std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_inverter.toml";
  const double omega = 7000.0 * 2.0 * std::numbers::pi / 60.0, load = 600.0;
  const fs::path out = fresh_dir("kinematics_spin_up");
  // The mechanics alone (the drive and the circuit do not act back on it), 12 ms.
  const CliResult r = cli(
      "run --quiet " + scene +
      " --set rings.particles=3000 --set time.dt=2e-8 --set 'drive.model=\"none\"'"
      " --set effects.electrical=false --set time.duration=0.012"
      " --set output.interval=0.00025 --set shaft.speed=" +
      std::to_string(omega) + " --set load.Fr=-" + std::to_string(load) + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const json s = json::parse(in);
  const auto f = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const auto time = f.read_double_dataset("/observables/cage_speed/time").values;
  const auto cage = f.read_double_dataset("/observables/cage_speed/value").values;
  const auto spin = f.read_double_dataset("/particles/balls/spin/value").values;
  const auto inner_load = f.read_double_dataset("/observables/ball_load_inner/value").values;
  const std::size_t Z = 9;
  ASSERT_EQ(spin.size(), time.size() * Z);

  // The 6208 (data/bearings/6208.toml), steel balls, the scene's µ and shaft start.
  const double rb = 0.0063, Ri = 0.024, Ro = 0.0366, Rp = 0.5 * (Ri + Ro), mu = 0.1;
  const double ball_mass = 4.0 / 3.0 * std::numbers::pi * rb * rb * rb * 7800.0;
  const double shaft_start = 0.0005;
  const double cage_theory = 0.5 * omega * (1.0 - rb / Rp);
  EXPECT_NEAR(s["kinematics"]["cage_theory_rad_s"].get<double>(), cage_theory, 1e-9 * cage_theory);
  // Harris's 9-ball distribution with a ball at ψ = 0: ΣQ/Fr = Σcos^1.5 ψ / Σcos^2.5 ψ.
  double sum15 = 0.0, sum25 = 0.0;
  for (std::size_t k = 0; k < Z; ++k) {
    const double c = std::cos(2.0 * std::numbers::pi * double(k) / double(Z));
    if (c > 0.0) {
      sum15 += std::pow(c, 1.5);
      sum25 += std::pow(c, 2.5);
    }
  }
  const double total_load = load * sum15 / sum25;
  const double max_acceleration = 2.0 * mu * total_load / (double(Z) * ball_mass * Rp);
  // Spin-up: never faster than Coulomb's bound; at the end of the scene's own 2.5 ms the cage
  // is still below half its kinematic speed (the skid of the drive's windows is this).
  double at_scene_end = 0.0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    EXPECT_LE(cage[i], max_acceleration * std::max(0.0, time[i] - shaft_start) + 1.0)
        << "t = " << time[i];
    if (std::abs(time[i] - 0.0025) < 1e-9) at_scene_end = cage[i];
  }
  EXPECT_GT(at_scene_end, 0.0);
  EXPECT_LT(at_scene_end, 0.5 * cage_theory);
  // Steady state over the last 2 ms: the cage, the most loaded ball's spin and its inner film's
  // entrainment at their pure-rolling values.
  double cage_sum = 0.0, spin_ratio = 0.0, speed_ratio = 0.0;
  int frames = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] < 0.010 - 1e-9) continue;
    cage_sum += cage[i];
    ++frames;
    // The most loaded ball (on the inner race): the balls that enter the load zone spin up
    // there, and the last of them only after ~16 ms (docs/model.md §8.2).
    std::size_t top = 0;
    for (std::size_t b = 1; b < Z; ++b)
      if (inner_load[i * Z + b] > inner_load[i * Z + top]) top = b;
    const double w = spin[i * Z + top];  // negative: the balls turn against the shaft
    spin_ratio += -w * rb / (cage_theory * Rp);
    // Entrainment at the inner race relative to the contact point, for a ball orbiting at the
    // cage's speed: ½((Ω·R_p − ω_b·r_b − Ω·R_i) + (ω − Ω)·R_i) (coupling/lubrication.hpp).
    const double u = 0.5 * ((cage[i] * Rp - w * rb - cage[i] * Ri) + (omega - cage[i]) * Ri);
    speed_ratio += u / ((omega - cage_theory) * Ri);
  }
  ASSERT_GT(frames, 5);
  const double cage_mean = cage_sum / frames;
  spin_ratio /= frames;
  speed_ratio /= frames;
  EXPECT_NEAR(cage_mean / cage_theory, 1.0, 0.01);
  EXPECT_NEAR(spin_ratio, 1.0, 0.02);
  EXPECT_NEAR(speed_ratio, 1.0, 0.02);
  std::printf(
      "600 N, 7000 rpm: cage %.1f rad/s at 2.5 ms (theory %.1f, Coulomb's bound %.0f); over "
      "10-12 ms cage/theory %.4f, most loaded ball's spin/pure rolling %.4f, inner "
      "entrainment/pure "
      "rolling %.4f (%.2f m/s)\n",
      at_scene_end, cage_theory, max_acceleration * (0.0025 - shaft_start), cage_mean / cage_theory,
      spin_ratio, speed_ratio, speed_ratio * (omega - cage_theory) * Ri);
  fs::remove_all(out);
}
