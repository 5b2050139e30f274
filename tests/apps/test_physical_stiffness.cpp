// contact.ball_race_stiffness = "hertz3d" (docs/model.md, "Ball–race stiffness of the real
// bearing"): the static 6208 at 6 kN against the N = 3/2 discrete rigid-ring theory of its
// 3D Hertz ball law (Harris), which the DEM's own ball law with "paper" is 1.8x stiffer than.
// The static solver (KINSOL) settles each case in milliseconds; the load direction is turned
// to put the balls on other places of the packing, whose local stiffness scatters by ~10 %.
// The same at 13,050 and 52,200 ring particles (Hertz3dParticleCount, long), and the rolling
// bearing's deflection from 20 ms runs (Hertz3dRolling, long).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "commands/static.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"

namespace fs = std::filesystem;
using namespace bearingsim::app;
using nlohmann::json;

namespace {

json static_6208(const std::string& stiffness, double load_angle_deg) {
  const double a = load_angle_deg * std::numbers::pi / 180.0;
  const fs::path out = fs::temp_directory_path() /
                       ("bearingsim_hertz3d_" + stiffness + "_" + std::to_string(getpid()));
  const json s = run_static(
      Scene::from_file(std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml",
                       {"contact.ball_race_stiffness=\"" + stiffness + "\"",
                        "load.Fr=" + std::to_string(-6000.0 * std::cos(a)),
                        "load.Fx=" + std::to_string(6000.0 * std::sin(a))}),
      {out, true});
  fs::remove_all(out);
  EXPECT_EQ(s["status"], "complete");
  return s;
}

}  // namespace

TEST(Hertz3dStiffness, ShaftDeflectionAndQmaxFollowThePointContactTheory) {
  // Six load directions over one ball spacing (40°); the means over them are compared.
  const std::vector<double> angles = {0, 7, 13, 20, 27, 33};
  double deflection = 0.0, qmax = 0.0;
  for (double angle : angles) {
    SCOPED_TRACE(angle);
    const json s = static_6208("hertz3d", angle);
    const json& theory = s["theory"]["point_contact"];
    // Harris's numbers for the 6208: 0.4873·Fr on the top ball, δr ≈ 39.4 µm.
    EXPECT_NEAR(theory["Qmax_N"].get<double>(), 2923.5, 0.5);
    EXPECT_NEAR(theory["radial_deflection_m"].get<double>(), 39.4e-6, 0.2e-6);
    deflection += s["load_distribution"]["shaft_deflection_m"].get<double>() /
                  theory["radial_deflection_m"].get<double>() / double(angles.size());
    qmax += s["load_distribution"]["Qmax_N"].get<double>() / theory["Qmax_N"].get<double>() /
            double(angles.size());
    // What was applied: the calibrated ball's approach at the reference load is Hertz's.
    const json& st = s["ball_race_stiffness"];
    EXPECT_EQ(st["model"], "hertz3d");
    EXPECT_NEAR(st["ball_approach_at_reference_m"].get<double>() /
                    st["hertz_ball_approach_at_reference_m"].get<double>(),
                1.0, 0.01);
    EXPECT_LT(st["scale_outer"].get<double>(), 1.0);  // the DEM race is too stiff
    EXPECT_LT(st["scale_inner"].get<double>(), 1.0);
  }
  EXPECT_NEAR(deflection, 1.0, 0.05);
  EXPECT_NEAR(qmax, 1.0, 0.06);
}

TEST(Hertz3dStiffness, ThePaperStiffnessIsStifferThanTheRealBall) {
  // The paper's micro-contacts: the shaft sinks ~28 µm instead of Hertz's ~39 µm, and no
  // scale is applied.
  const json s = static_6208("paper", 0.0);
  const double ratio = s["load_distribution"]["shaft_deflection_m"].get<double>() /
                       s["theory"]["point_contact"]["radial_deflection_m"].get<double>();
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 0.8);
  EXPECT_EQ(s["ball_race_stiffness"]["model"], "paper");
  EXPECT_EQ(s["ball_race_stiffness"]["scale_outer"].get<double>(), 1.0);
  EXPECT_FALSE(s["ball_race_stiffness"].contains("ball_law"));
}

namespace {

// The mean and the sample standard deviation of Qmax/theory, and the mean of δ_shaft/δr, over
// `directions` load directions evenly over one ball spacing (40°), at `particles` ring
// particles: the balls on as many places of the packing.
struct PlacementStatistics {
  double qmax_mean = 0.0, qmax_sd = 0.0, deflection_mean = 0.0;
  int count = 0;
};
PlacementStatistics hertz3d_placements(int particles, int directions) {
  std::vector<double> q, d;
  for (int k = 0; k < directions; ++k) {
    const double angle = 40.0 * k / directions;
    SCOPED_TRACE(angle);
    const double a = angle * std::numbers::pi / 180.0;
    const fs::path out =
        fs::temp_directory_path() / ("bearingsim_hertz3d_count_" + std::to_string(getpid()));
    const json s = run_static(
        Scene::from_file(std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml",
                         {"contact.ball_race_stiffness=\"hertz3d\"",
                          "rings.particles=" + std::to_string(particles),
                          "load.Fr=" + std::to_string(-6000.0 * std::cos(a)),
                          "load.Fx=" + std::to_string(6000.0 * std::sin(a))}),
        {out, true});
    fs::remove_all(out);
    EXPECT_EQ(s["status"], "complete");
    const json& theory = s["theory"]["point_contact"];
    q.push_back(s["load_distribution"]["Qmax_N"].get<double>() / theory["Qmax_N"].get<double>());
    d.push_back(s["load_distribution"]["shaft_deflection_m"].get<double>() /
                theory["radial_deflection_m"].get<double>());
  }
  PlacementStatistics p;
  for (std::size_t i = 0; i < q.size(); ++i) {
    p.qmax_mean += q[i] / double(q.size());
    p.deflection_mean += d[i] / double(d.size());
  }
  for (double v : q) p.qmax_sd += (v - p.qmax_mean) * (v - p.qmax_mean) / double(q.size() - 1);
  p.qmax_sd = std::sqrt(p.qmax_sd);
  p.count = int(q.size());
  return p;
}

// A 20 ms run of 6208_physical_dynamic.toml (hertz3d, 6 kN): the mean shaft deflection over
// the frames after the run-up, over the theory's δr.
double rolling_deflection_ratio(double speed, const std::string& normal_damping) {
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_hertz3d_rolling_" + std::to_string(getpid()));
  RunOptions options;
  options.out_dir = out;
  options.quiet = true;
  const RunOutcome outcome = run_scene(
      Scene::from_file(
          std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_physical_dynamic.toml",
          {"time.duration=0.02", "output.snapshots=[0.02]", "shaft.speed=" + std::to_string(speed),
           "contact.normal_damping=\"" + normal_damping + "\""}),
      options);
  fs::remove_all(out);
  EXPECT_EQ(outcome.status, "complete") << outcome.error;
  const json& s = outcome.summary;
  EXPECT_EQ(s["ball_race_stiffness"]["model"], "hertz3d");
  // Harris's δr for the 6208 at 6 kN with its 3D Hertz ball: 39.4 µm.
  const double dr = s["theory"]["point_contact"]["radial_deflection_m"].get<double>();
  EXPECT_NEAR(dr, 39.4e-6, 0.2e-6);
  return s["load_statistics"]["shaft_deflection_mean_m"].get<double>() / dr;
}

}  // namespace

TEST(Hertz3dParticleCount, QmaxFollowsTheTheoryIndependentlyOfTheParticleCount) {
  // 13,050, 26,100 and 52,200 ring particles, 18 placements each (every 2.2°; the packing's
  // scatter of Qmax between them: 10 %, 5 %, 5 % standard deviation). Each mean is
  // within 6 % of 2923.5 N (δ within 5 % of δr), and every two of them differ by less than
  // two standard errors of their difference: what the packing's place-to-place scatter
  // allows, so no trend with the particle count is seen beyond it.
  const int counts[] = {13050, 26100, 52200};
  std::vector<PlacementStatistics> at;
  for (int n : counts) {
    SCOPED_TRACE(n);
    at.push_back(hertz3d_placements(n, 18));
    const PlacementStatistics& p = at.back();
    EXPECT_NEAR(p.qmax_mean, 1.0, 0.06);
    EXPECT_NEAR(p.deflection_mean, 1.0, 0.05);
    std::printf("%d ring particles: Qmax/theory %.4f ± %.4f (sd of %d), δ/δr %.4f\n", n,
                p.qmax_mean, p.qmax_sd, p.count, p.deflection_mean);
  }
  for (std::size_t i = 0; i < at.size(); ++i)
    for (std::size_t j = i + 1; j < at.size(); ++j) {
      SCOPED_TRACE(std::to_string(counts[i]) + " vs " + std::to_string(counts[j]));
      const double standard_error = std::sqrt(at[i].qmax_sd * at[i].qmax_sd / at[i].count +
                                              at[j].qmax_sd * at[j].qmax_sd / at[j].count);
      EXPECT_LT(std::abs(at[i].qmax_mean - at[j].qmax_mean), 2.0 * standard_error);
    }
}

TEST(Hertz3dRolling, ShaftDeflectionIsTheHertzApproachAtAnySpeed) {
  // docs/model.md §2.4: with the ball_approach damper the rolling ball sits where its law
  // says, at 500 and at 1000 rad/s alike; the paper's micro-contact damper lifts it by a
  // speed-dependent force (16 % at 1000 rad/s).
  const double at_500 = rolling_deflection_ratio(500.0, "ball_approach");
  const double at_1000 = rolling_deflection_ratio(1000.0, "ball_approach");
  EXPECT_NEAR(at_500, 1.0, 0.05);
  EXPECT_NEAR(at_1000, 1.0, 0.05);
  EXPECT_NEAR(at_1000, at_500, 0.03);
  const double micro_contact = rolling_deflection_ratio(1000.0, "micro_contact");
  EXPECT_LT(micro_contact, at_1000 - 0.1);
  std::printf(
      "rolling δ/δr: ball_approach %.4f (500 rad/s), %.4f (1000 rad/s); "
      "micro_contact %.4f (1000 rad/s)\n",
      at_500, at_1000, micro_contact);
}
