// The elastic bearing's static equilibrium solved directly (Newton, sparse Cholesky), on the
// reduced 6208 of test_elastic_bearing.cpp (1,500 ring particles and a housing), against
// numbers that do not come from the solver: the same bearing settled by damped time
// stepping (the DEM's own answer), the load balance Σ Q·cos ψ = Fr and the clamps'
// reaction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "../bearing/reduced_elastic_6208.hpp"
#include "mechanics/bearing/elastic_bearing.hpp"
#include "mechanics/integrators/integrator.hpp"
#include "mechanics/packing/packing.hpp"
#include "mechanics/statics/elastic_static_solver.hpp"

using namespace bearingsim::mechanics;
using namespace bearingsim::mechanics::test;
constexpr double pi = std::numbers::pi;

namespace {

constexpr double kLoad = 6000.0;

ElasticBearingConfig static_config() {
  ElasticBearingConfig c;
  BearingConfig& b = c.base;
  b.ball_material = {"steel", 210e9, 0.3, 7800, 5.8e7};
  b.ring_material = b.ball_material;
  b.cage_material = {"polyamide", 3e9, 0.4, 1140, 0};
  b.drive.load_y = -kLoad;
  b.drive.load_ramp = 5e-5;
  b.drive.speed = 0.0;
  c.elastic.housing_thickness = kHousing;
  c.elastic.global_damping = 1.5e4;  // quasi-static settling
  c.elastic.threads = 1;
  return c;
}

double qmax(const BallLoads& loads) {
  return *std::max_element(loads.outer_Q.begin(), loads.outer_Q.end());
}

double vertical_sum(const BallLoads& loads) {
  double s = 0.0;
  for (std::size_t b = 0; b < loads.psi.size(); ++b) s += loads.outer_Q[b] * std::cos(loads.psi[b]);
  return s;
}

void step(BearingModel& bearing, double duration, double dt) {
  VerletIntegrator verlet;
  verlet.init(bearing, dt);
  const long long steps = std::llround(duration / dt);
  for (long long s = 0; s < steps; ++s) verlet.step(bearing);
  bearing.request_recording();
  bearing.compute_forces();
}

struct Settled {
  BallLoads loads;
  double deflection = 0.0;
};

// The DEM's answer: the load ramped on over 50 µs, then 1.2 ms of settling under
// mass-proportional damping (≈ 9 e-folds of its 0.13 ms time constant).
const Settled& settled_by_time_stepping() {
  static const Settled s = [] {
    ElasticBearing bearing(static_config(), reduced_packings().outer_and_housing,
                           reduced_packings().inner);
    step(bearing, 1.2e-3, 0.5 * bearing.critical_time_step());
    return Settled{bearing.ball_loads(), bearing.shaft_deflection()};
  }();
  return s;
}

}  // namespace

// The must-show of docs/performance.md at reduced size: the direct solve's Qmax is the
// settled DEM's within 1 %. (The balls are held on their rays (docs/model.md §5.6) where the
// DEM's sticking friction and cage hold them: on these coarse particles, one micro-contact
// per ball and race, that leaves the shaft deflection 2 % and single balls up to 3 % of
// Qmax apart; on the 26,100-particle rings Qmax agrees within 0.3 %.)
TEST(ElasticStatics, DirectSolveGivesTheSettledDemQmax) {
  ElasticBearing bearing(static_config(), reduced_packings().outer_and_housing,
                         reduced_packings().inner);
  ElasticStaticFacts facts;
  const StaticEquilibrium eq = solve_static_equilibrium(bearing, {}, &facts);
  ASSERT_TRUE(eq.solver.converged) << eq.solver.message;
  EXPECT_LE(eq.solver.iterations, 20) << "Newton with the active-set Jacobian";
  const Settled& dem = settled_by_time_stepping();
  const double q_dem = qmax(dem.loads);
  EXPECT_NEAR(qmax(bearing.ball_loads()), q_dem, 0.01 * q_dem);
}

// Statics alone, two conservation laws. The whole bearing: the clamps carry the shaft load
// plus what holds the balls on their rays (each ball's net force, across its ray) — exact
// at equilibrium. And the balls carry the load to the outer ring, Σ Q cos ψ = Fr, within
// the 2 % that the settled DEM is held to (test_elastic_bearing.cpp).
TEST(ElasticStatics, BallLoadsBalanceTheShaftLoad) {
  ElasticBearing bearing(static_config(), reduced_packings().outer_and_housing,
                         reduced_packings().inner);
  const StaticEquilibrium eq = solve_static_equilibrium(bearing);
  ASSERT_TRUE(eq.solver.converged) << eq.solver.message;
  double fx = 0.0, fy = 0.0;
  bearing.clamp_reaction(fx, fy);
  double hold_x = 0.0, hold_y = 0.0;  // the net force on the balls, what the rays hold
  for (int b = 0; b < bearing.balls(); ++b) {
    hold_x += bearing.ball_force_x()[std::size_t(b)];
    hold_y += bearing.ball_force_y()[std::size_t(b)];
  }
  EXPECT_NEAR(fx - hold_x, 0.0, 1e-6 * kLoad);
  EXPECT_NEAR(fy - hold_y, kLoad, 1e-6 * kLoad);
  EXPECT_LT(std::hypot(bearing.shaft_force_x(), bearing.shaft_force_y()), 1e-6 * kLoad)
      << "the shaft's residual [N]";
  EXPECT_NEAR(vertical_sum(bearing.ball_loads()), kLoad, 0.02 * kLoad);
}
