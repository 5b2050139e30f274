// The physical conduction law in a run (docs/model.md, "Conduction through the Hertz
// ellipse"): the settled 6208 of bearing steel against Holm's formula on the exact 3D Hertz
// ellipses of its own ball loads; the load exponents of clean metal and of a boundary film;
// and the bad input of its keys.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "cli_helpers.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"

namespace fs = std::filesystem;
using namespace bearingsim::app;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::CliResult;
using bearingsim::app::testing::fresh_dir;
using nlohmann::json;
constexpr double pi = std::numbers::pi;

namespace {

json run_static(const std::vector<std::string>& extra, const std::string& tag) {
  std::vector<std::string> overrides = {
      "electrical.model=\"hertz_constriction\"", "materials.ball=\"steel_52100\"",
      "materials.rings=\"steel_52100\"", "time.initial_state=\"equilibrium\"",
      "output.effective_law=false"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  const fs::path out = fresh_dir("conduction_" + tag);
  RunOptions options;
  options.out_dir = out;
  options.quiet = true;
  const RunOutcome outcome = run_scene(
      Scene::from_file(std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml",
                       overrides),
      options);
  EXPECT_EQ(outcome.status, "complete") << outcome.error;
  fs::remove_all(out);
  return outcome.summary;
}

// The exact Hertz ellipse of a ball (6.3 mm) on a race of radius R (+1 inner, −1 outer) in a
// groove of conformity 0.52, by bisection on the eccentricity with K, E from the AGM (Legendre
// forms, not the code's): returns Holm's constriction ρ·K(e)/(π·a).
double elliptic_k_e(double m, double& E) {
  // K and E of parameter m by the arithmetic–geometric mean (Abramowitz & Stegun 17.6).
  double a = 1.0, b = std::sqrt(1.0 - m), c2sum = 0.5 * m, power = 0.5;
  for (int i = 0; i < 40; ++i) {
    const double an = 0.5 * (a + b), cn = 0.5 * (a - b);
    b = std::sqrt(a * b);
    a = an;
    power *= 2.0;
    c2sum += power * cn * cn;
  }
  const double K = pi / (2.0 * a);
  E = K * (1.0 - c2sum);
  return K;
}
double holm_on_hertz(double Q, double race_radius, int curvature, double resistivity) {
  const double rb = 0.0063, groove = 0.52 * 2 * rb;
  const double Rx = rb * race_radius / (race_radius + curvature * rb);
  const double Ry = rb * groove / (groove - rb);
  const double Estar = 210e9 / (2 * (1 - 0.09));
  const double A = 0.5 / Ry, B = 0.5 / Rx;
  double lo = 1e-12, hi = 1 - 1e-15, E = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    const double K = elliptic_k_e(m, E);
    ((E / (1 - m) - K) / (K - E) < B / A ? lo : hi) = m;
  }
  const double m = 0.5 * (lo + hi);
  const double K = elliptic_k_e(m, E);
  const double a = std::cbrt(3 * Q * (K - E) / (2 * pi * Estar * m * A));
  return resistivity * K / (pi * a);
}

double predicted_resistance(const json& distribution, double resistivity) {
  double conductance = 0.0;
  for (std::size_t i = 0; i < distribution["Q_N"].size(); ++i) {
    const double Qo = distribution["Q_N"][i].get<double>();
    const double Qi = distribution["Q_inner_N"][i].get<double>();
    if (Qo <= 0.0 || Qi <= 0.0) continue;
    conductance += 1.0 / (holm_on_hertz(Qi, 0.024, +1, resistivity) +
                          holm_on_hertz(Qo, 0.0366, -1, resistivity));
  }
  return 1.0 / conductance;
}

}  // namespace

TEST(HertzConstrictionRun, CleanSteelBearingIsHolmOnItsOwnBallLoads) {
  const json s = run_static({}, "clean");
  const double R = s["electrical"]["R_mean_ohm"].get<double>();
  const double expected = predicted_resistance(s["load_distribution"], 1.0 / 4.57e6);
  EXPECT_NEAR(R / expected, 1.0, 0.02) << R << " vs " << expected;
  // Tens of µΩ: a dry bearing of clean steel is nearly a short circuit.
  EXPECT_GT(R, 1e-5);
  EXPECT_LT(R, 1e-4);
  EXPECT_EQ(s["electrical"]["model"], "hertz_constriction");
}

TEST(HertzConstrictionRun, LoadExponentOfCleanMetalAndOfABoundaryFilm) {
  // d ln R/d ln Fr: −1/3 for clean metal (R ∝ 1/a), −2/3 with the film term dominating
  // (R ∝ 1/(πab)), if the load zone kept its shape (no clearance, Q ∝ δ^N). The DEM's ball
  // law is a power law only on average: from 6 to 12 kN the balls at ±80° gain 2.3–3.2× their
  // load where the one at 0° doubles, which steepens the fall by about 0.02 (clean: −0.357).
  auto R = [](const json& s) { return s["electrical"]["R_mean_ohm"].get<double>(); };
  // The scene's 6 kN and its double (the equilibrium start's static solve converges at any
  // load: StaticLoads.RigidStaticConvergesAndBalancesFrom300NTo4kN).
  const json clean_low = run_static({}, "clean_low");
  const json clean_high = run_static({"load.Fr=-12000.0"}, "clean_high");
  const double clean = std::log(R(clean_high) / R(clean_low)) / std::log(2.0);
  EXPECT_NEAR(clean, -1.0 / 3.0, 0.03);
  const std::string film = "electrical.film_resistance_area=1e-6";
  const json film_low = run_static({film}, "film_low");
  const json film_high = run_static({"load.Fr=-12000.0", film}, "film_high");
  const double filmed = std::log(R(film_high) / R(film_low)) / std::log(2.0);
  EXPECT_NEAR(filmed, -2.0 / 3.0, 0.03);
  std::printf("load exponents: clean %.4f, film %.4f\n", clean, filmed);
}

TEST(HertzConstrictionRun, BadInputNamesTheKey) {
  const fs::path out = fresh_dir("conduction_bad");
  const std::pair<std::string, std::string> cases[] = {
      {"--set electrical.model=\\\"hertz_constriction\\\" "
       "--set electrical.film_resistance_area=-1e-12",
       "electrical.film_resistance_area"},
      {"--set electrical.model=\\\"hertz\\\"", "electrical.model"},
      {"--set lubrication.model=\\\"film\\\" --set lubrication.meniscus_gap=-1e-5",
       "lubrication.meniscus_gap"},
      {"--set lubrication.outer_zone=\\\"everywhere\\\"", "lubrication.outer_zone"}};
  for (const auto& [args, key] : cases) {
    SCOPED_TRACE(args);
    const CliResult r =
        cli("run " + args + " --set rings.particles=3000 --quiet --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
  }
}

namespace {

// The rolling bearing's mean resistance by theory: the N = 3/2 discrete rigid-ring loads of
// the 6208 without clearance (Q_k = Qmax·cos^(3/2) ψ_k, Σ Q_k cos ψ_k = Fr) with the cage at
// phase φ, each ball Holm's constriction of its inner and outer Hertz ellipses in series,
// the balls in parallel, averaged over a ball pass (φ uniform over 2π/Z: the cage turns
// steadily). The centrifugal force (~10 N on the outer contacts) is left out: 0.1 %.
double ball_pass_mean_resistance(double Fr, double resistivity) {
  constexpr int Z = 9, phases = 400;
  double sum = 0.0;
  for (int p = 0; p < phases; ++p) {
    const double phi = 2 * pi / Z * (p + 0.5) / phases;
    double weights = 0.0;
    for (int k = 0; k < Z; ++k) {
      const double c = std::cos(phi + 2 * pi * k / Z);
      if (c > 0.0) weights += std::pow(c, 2.5);
    }
    double conductance = 0.0;
    for (int k = 0; k < Z; ++k) {
      const double c = std::cos(phi + 2 * pi * k / Z);
      if (!(c > 0.0)) continue;
      const double Q = Fr / weights * std::pow(c, 1.5);
      conductance += 1.0 / (holm_on_hertz(Q, 0.024, +1, resistivity) +
                            holm_on_hertz(Q, 0.0366, -1, resistivity));
    }
    sum += 1.0 / conductance;
  }
  return sum / phases;
}

}  // namespace

TEST(ConductionConvergence, MeanResistanceOfThePhysicalModelsIsTheTheoryAtEveryParticleCount) {
  // The embedded default scene, the physical models (hertz3d, hertz_constriction, AISI
  // 52100, the ball_approach damper): the rigid 6208 at 6 kN and 500 rad/s, rolling for
  // three ball passes after the ramps
  // (1.5 ms + 3/BPFO), at 13,050, 26,100 and 52,200 ring particles. The mean R is a property
  // of the bearing, not of the particle size: each within 3 % of the theory's, and within
  // 3 % of each other (docs/studies.md, "Conduction that converges with the ring particle
  // size"; the paper's eq. (9) grows by 27–30 % a doubling).
  const double theory = ball_pass_mean_resistance(6000.0, 1.0 / 4.57e6);
  EXPECT_NEAR(theory, 66.19e-6, 0.01e-6);  // the closed form's own value, for the record
  const double duration = 0.0015 + 3.0 / 283.64;
  double lowest = 1e300, highest = 0.0;
  for (int particles : {13050, 26100, 52200}) {
    SCOPED_TRACE(particles);
    const fs::path out = fresh_dir("conduction_count_" + std::to_string(particles));
    RunOptions options;
    options.out_dir = out;
    options.quiet = true;
    const Scene scene = Scene::embedded_default({"rings.particles=" + std::to_string(particles),
                                                 "time.duration=" + std::to_string(duration),
                                                 "output.interval=0.001", "output.snapshots=[]",
                                                 "effects.micro_contacts=false"});
    EXPECT_EQ(scene.string("contact.normal_damping"), "ball_approach");
    const RunOutcome outcome = run_scene(scene, options);
    fs::remove_all(out);
    ASSERT_EQ(outcome.status, "complete") << outcome.error;
    const json& e = outcome.summary["electrical"];
    EXPECT_EQ(e["model"], "hertz_constriction");
    EXPECT_EQ(outcome.summary["ball_race_stiffness"]["model"], "hertz3d");
    const double R = e["R_mean_ohm"].get<double>();
    EXPECT_NEAR(R / theory, 1.0, 0.03);
    lowest = std::min(lowest, R);
    highest = std::max(highest, R);
    std::printf("%d ring particles: mean R %.4g µΩ (theory %.4g µΩ, %+.2f %%), %.2f balls\n",
                particles, R * 1e6, theory * 1e6, 100.0 * (R / theory - 1.0),
                e["conducting_balls_mean"].get<double>());
  }
  EXPECT_LE(highest / lowest - 1.0, 0.03);
}
