// The shipped 6208 scenes at full size (26,100 ring particles: cheap enough for CI), against
// the rigid-ring theory, bearing kinematics and conservation laws.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "commands/static.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"
#include "summary_checks.hpp"

namespace fs = std::filesystem;
using namespace bearingsim::app;
using bearingsim::app::testing::vertical_sum;
using nlohmann::json;

namespace {

json run(const std::string& scene, const std::vector<std::string>& overrides,
         const std::string& tag) {
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_physics_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(out);
  RunOptions options;
  options.out_dir = out;
  options.quiet = true;
  const RunOutcome outcome = run_scene(
      Scene::from_file(std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/" + scene, overrides),
      options);
  EXPECT_EQ(outcome.status, "complete") << outcome.error;
  fs::remove_all(out);
  return outcome.summary;
}

const json& static_summary() {
  static const json s = run("6208_rigid_static.toml", {}, "static");
  return s;
}

}  // namespace

TEST(RigidStatic, SettlesToEquilibriumUnderTheLoad) {
  const json& s = static_summary();
  EXPECT_TRUE(s["time"]["settled"].get<bool>());
  EXPECT_EQ(s["elements"]["total"].get<int>(), 26119);
  // The balls' loads carry Fr: Σ Q·cos ψ = |Fr| (the cage carries nothing radially).
  EXPECT_NEAR(vertical_sum(s["load_distribution"]), 6000.0, 0.005 * 6000.0);
  // No clearance: the load zone is ψ ∈ (−90°, 90°), balls at 0, ±40°, ±80°.
  EXPECT_EQ(s["load_distribution"]["loaded_balls"].get<int>(), 5);
  EXPECT_EQ(s["theory"]["loaded_balls"].get<int>(), 5);
}

TEST(RigidStatic, FollowsTheRigidRingTheoryOfItsOwnBallLaw) {
  // A ball meets several particles of a race, more as it presses in: the ball law is
  // Q = K·δ^N with N > 1 even for the linear micro-contact law. N is measured apart, by
  // one-ball compressions on the same packings; the DEM must follow the theory for that N
  // to within the spread of the ball stiffness between places of the packing (fit_rms_log,
  // the RMS scatter of log Q at given deflection, about 0.1).
  const json& s = static_summary();
  const json& law = s["theory_effective_law"];
  const double N = law["N"].get<double>();
  EXPECT_GT(N, 1.2);  // micro-contact stiffening is real...
  EXPECT_LT(N, 1.8);  // ...and a bed of linear springs under a sphere tends to 3/2
  const double qmax = s["load_distribution"]["Qmax_N"].get<double>();
  const double scatter = law["fit_rms_log"].get<double>();
  EXPECT_LT(scatter, 0.2);
  EXPECT_NEAR(qmax / law["Qmax_N"].get<double>(), 1.0, scatter);
  // Stiffening puts Qmax above the N = 1 theory (0.4476·Fr = 2685 N), as it must.
  EXPECT_GT(qmax, s["theory"]["Qmax_N"].get<double>());
  // The maximum sits on the ball at the south pole.
  EXPECT_NEAR(s["load_distribution"]["psi_at_Qmax_deg"].get<double>(), 0.0, 1.0);
}

TEST(RigidStatic, KinsolGivesTheSettledDemDistributionWithoutTimeStepping) {
  const fs::path out =
      fs::temp_directory_path() / ("bearingsim_kinsol_" + std::to_string(getpid()));
  const json k = run_static(
      Scene::from_file(std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml"),
      {out, true});
  fs::remove_all(out);
  ASSERT_EQ(k["status"], "complete");
  const json& dem = static_summary()["load_distribution"];
  const double qmax = dem["Qmax_N"].get<double>();
  ASSERT_EQ(k["load_distribution"]["Q_N"].size(), dem["Q_N"].size());
  for (std::size_t i = 0; i < dem["Q_N"].size(); ++i)
    EXPECT_NEAR(k["load_distribution"]["Q_N"][i].get<double>(), dem["Q_N"][i].get<double>(),
                0.01 * qmax)
        << "ball at " << dem["psi_deg"][i].get<double>() << " deg";
  EXPECT_EQ(k["load_distribution"]["loaded_balls"].get<int>(), 5);
}

TEST(RigidDynamic, CageTurnsAtTheKinematicSpeedAndTheLoadStaysNearTheStaticOne) {
  const json s = run("6208_rigid_dynamic.toml", {}, "dynamic");
  // ω/2·(1 − r_b/R_pitch) once the start-up has passed.
  EXPECT_NEAR(s["kinematics"]["cage_rad_s"].get<double>() /
                  s["kinematics"]["cage_theory_rad_s"].get<double>(),
              1.0, 0.02);
  // Measured beside the formulas: the cage's frequency is the FTF, and the most loaded ball
  // rolls, spinning relative to the cage at the BSF (pure rolling).
  const json& k = s["kinematics"];
  EXPECT_NEAR(k["ftf_measured_hz"].get<double>() / k["ftf_hz"].get<double>(), 1.0, 0.02);
  EXPECT_NEAR(k["bpfo_measured_hz"].get<double>() / k["bpfo_hz"].get<double>(), 1.0, 0.02);
  EXPECT_NEAR(k["bsf_measured_hz"].get<double>() / k["bsf_hz"].get<double>(), 1.0, 0.02);
  const double static_qmax = static_summary()["load_distribution"]["Qmax_N"].get<double>();
  ASSERT_EQ(s["load_distribution_snapshots"].size(), 3u);  // t = 10, 11, 12 ms
  for (const json& snapshot : s["load_distribution_snapshots"]) {
    SCOPED_TRACE(snapshot["t_s"].get<double>());
    EXPECT_NEAR(snapshot["Qmax_N"].get<double>() / static_qmax, 1.0, 0.15);
    // Dynamic equilibrium, roughly: the balls still carry the load.
    EXPECT_NEAR(vertical_sum(snapshot), 6000.0, 0.1 * 6000.0);
  }
  // The resistance is of the order of an ohm with the paper's parameters, never open.
  EXPECT_GT(s["electrical"]["R_mean_ohm"].get<double>(), 0.5);
  EXPECT_LT(s["electrical"]["R_mean_ohm"].get<double>(), 50.0);
  EXPECT_EQ(s["electrical"]["open_samples"].get<int>(), 0);
  EXPECT_EQ(s["electrical"]["samples"].get<int>(), 601);
}

// CVODE and Verlet on the paper's dynamic case, through the run-up (load ramp, speed ramp
// to 500 rad/s) to 3 ms: the same Qmax over the frames and the same resistance. Verlet at
// the paper's 1e-8 s is the reference; CVODE looks at the state every 1e-7 s and lands
// exactly on every 20 µs coupling window.
TEST(RigidDynamic, CvodeAndVerletAgreeOnQmaxAndResistance) {
  const std::vector<std::string> common = {"time.duration=0.003", "output.snapshots=[]"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  const json verlet = run("6208_rigid_dynamic.toml", with({}), "verlet");
  const json cvode =
      run("6208_rigid_dynamic.toml",
          with({"time.integrator=\"cvode\"", "time.dt=1e-7", "time.cvode_rtol=1e-8"}), "cvode");
  ASSERT_EQ(cvode["time"]["integrator"], "cvode");
  EXPECT_GT(cvode["time"]["contact_events"].get<double>(), 100.0);
  const double q_verlet = verlet["load_statistics"]["Qmax_mean_N"].get<double>();
  const double q_cvode = cvode["load_statistics"]["Qmax_mean_N"].get<double>();
  EXPECT_NEAR(q_cvode / q_verlet, 1.0, 0.01) << q_cvode << " vs " << q_verlet;
  const double r_verlet = verlet["electrical"]["R_mean_ohm"].get<double>();
  const double r_cvode = cvode["electrical"]["R_mean_ohm"].get<double>();
  EXPECT_NEAR(r_cvode / r_verlet, 1.0, 0.01) << r_cvode << " vs " << r_verlet;
  EXPECT_NEAR(cvode["kinematics"]["cage_rad_s"].get<double>(),
              verlet["kinematics"]["cage_rad_s"].get<double>(), 0.01 * 198.0);
}
