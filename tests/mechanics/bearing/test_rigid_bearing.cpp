// The rigid-ring DEM engine against closed-form results: the rigid-ring load distribution
// where each ball meets one particle per race (so the ball law is the contact law), energy
// conservation of the undamped frictionless system, and neighbour lists that miss nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mechanics/integrators/integrator.hpp"
#include "mechanics/statics/static_solver.hpp"
#include "mechanics/theory.hpp"
#include "tests/mechanics/bearing_fixtures.hpp"

using namespace bearingsim::mechanics;
using namespace bearingsim::mechanics::testing;
constexpr double pi = std::numbers::pi;

namespace {

BearingConfig static_config(ContactLawKind law, double exponent) {
  BearingConfig c;  // the paper's 6208, steel balls and rings, polyamide cage
  c.ball_material = {"steel", 210e9, 0.3, 7800, 5.8e7};
  c.ring_material = c.ball_material;
  c.cage_material = {"polyamide", 3e9, 0.4, 1140, 0};
  c.contact.law = law;
  c.contact.exponent = exponent;
  c.drive.load_y = -6000.0;
  c.drive.load_ramp = 2e-4;
  c.drive.speed = 0.0;
  return c;
}

// Runs until the shaft's net force is below 1e-6 of the load; returns the steps taken.
long settle(RigidBearing& bearing, Integrator& integrator, double t_max) {
  long steps = 0;
  while (bearing.time() < t_max) {
    integrator.step(bearing);
    ++steps;
    if (steps % 500 == 0 && bearing.time() > 3e-4 &&
        std::hypot(bearing.shaft_force_x(), bearing.shaft_force_y()) < 6000.0 * 1e-6)
      break;
  }
  bearing.request_recording();
  bearing.compute_forces();
  return steps;
}

void expect_rigid_ring_theory(ContactLawKind law, double exponent) {
  const auto config = static_config(law, exponent);
  const auto& g = config.geometry;
  RigidBearing bearing(config, particle_under_each_ball(g.outer_race_radius, 1e-3, true, 9),
                       particle_under_each_ball(g.inner_race_radius, 1e-3, false, 9));
  VerletIntegrator verlet;
  verlet.init(bearing, 0.5 * bearing.critical_time_step());
  settle(bearing, verlet, 0.02);
  const auto& loads = bearing.ball_loads();
  const auto theory = rigid_ring_theory(loads.psi, 6000.0, exponent);
  double qmax = 0;
  for (double q : loads.outer_Q) qmax = std::max(qmax, q);
  EXPECT_NEAR(qmax / theory.Qmax, 1.0, 0.005) << "Qmax " << qmax << " vs " << theory.Qmax;
  int loaded = 0;
  for (int b = 0; b < 9; ++b) {
    EXPECT_NEAR(loads.outer_Q[b], theory.Q[b], 0.005 * theory.Qmax) << "ball " << b;
    EXPECT_NEAR(loads.inner_Q[b], loads.outer_Q[b], 1e-3 * theory.Qmax) << "ball " << b;
    if (loads.outer_Q[b] > 1.0) ++loaded;
  }
  EXPECT_EQ(loaded, 5);
}

}  // namespace

TEST(RigidBearing, LinearLawMatchesDiscreteRigidRingTheory) {
  expect_rigid_ring_theory(ContactLawKind::linear, 1.0);
}

TEST(RigidBearing, HertzLawMatchesItsOwnRigidRingTheory) {
  expect_rigid_ring_theory(ContactLawKind::power, 1.5);
}

TEST(RigidBearing, UndampedFrictionlessSystemConservesEnergy) {
  RigidBearing bearing = rattling_bearing(static_config(ContactLawKind::linear, 1.0));
  VerletIntegrator verlet;
  const double dt = 2e-9;
  ASSERT_LT(dt, bearing.critical_time_step());
  verlet.init(bearing, dt);
  const double e0 = bearing.energy().total();
  double worst = 0.0, elastic_peak = 0.0;
  for (int i = 0; i < 100000; ++i) {
    verlet.step(bearing);
    if (i % 100 == 0) {
      const auto e = bearing.energy();
      worst = std::max(worst, std::abs(e.total() - e0) / e0);
      elastic_peak = std::max(elastic_peak, e.potential);
    }
  }
  EXPECT_LT(worst, 1e-6);
  // The test means something only if contacts really stored energy on the way.
  EXPECT_GT(elastic_peak, 0.05 * e0);
}

TEST(RigidBearing, NeighbourSkinDoesNotChangeTheTrajectory) {
  // A skin that misses contacts would change the forces: two skins, same motion.
  auto run = [](double skin) {
    auto config = static_config(ContactLawKind::linear, 1.0);
    config.neighbour_skin = skin;
    config.drive.speed = 300.0;
    config.drive.speed_start = 1e-4;
    config.drive.speed_ramp = 2e-4;
    const auto& g = config.geometry;
    RigidBearing bearing(config, race_layer(g.outer_race_radius, 1.1e-4, true),
                         race_layer(g.inner_race_radius, 1.1e-4, false, 0.1));
    VerletIntegrator verlet;
    verlet.init(bearing, 5e-8);
    for (int i = 0; i < 10000; ++i) verlet.step(bearing);
    return std::vector<double>(bearing.ball_x().begin(), bearing.ball_x().end());
  };
  const auto thin = run(2e-6), thick = run(4e-4);
  for (int b = 0; b < 9; ++b) EXPECT_NEAR(thin[b], thick[b], 1e-12) << "ball " << b;
}

TEST(RigidBearing, InvalidGeometryIsRefused) {
  auto config = static_config(ContactLawKind::linear, 1.0);
  config.geometry.ball_radius = -0.001;
  const auto& g = config.geometry;
  EXPECT_THROW(RigidBearing(config, race_layer(g.outer_race_radius, 1e-4, true),
                            race_layer(g.inner_race_radius, 1e-4, false)),
               std::invalid_argument);
  config = static_config(ContactLawKind::linear, 1.0);
  config.geometry.balls = 30;  // 30 balls and cage elements do not fit on the pitch circle
  EXPECT_THROW(RigidBearing(config, race_layer(g.outer_race_radius, 1e-4, true),
                            race_layer(g.inner_race_radius, 1e-4, false)),
               std::invalid_argument);
}

TEST(RigidBearing, WatchdogNamesTheBallThatLeavesTheBearing) {
  auto config = static_config(ContactLawKind::linear, 1.0);
  const auto& g = config.geometry;
  RigidBearing bearing(config, race_layer(g.outer_race_radius, 1.1e-4, true),
                       race_layer(g.inner_race_radius, 1.1e-4, false));
  EXPECT_EQ(bearing.check_state(), "");
  // Ball 4 thrown outwards at 2 km/s: far too fast for the race's springs to stop it
  // within their layer at this (stable, but not for this) step.
  const double psi = 2 * pi * 4 / 9;
  bearing.set_ball_velocity(4, 2000.0 * std::sin(psi), -2000.0 * std::cos(psi), 0.0);
  VerletIntegrator verlet;
  verlet.init(bearing, 1e-7);
  std::string problem;
  for (int i = 0; i < 2000 && problem.empty(); ++i) {
    verlet.step(bearing);
    problem = bearing.check_state();
  }
  EXPECT_NE(problem.find("ball 4"), std::string::npos) << problem;
}

TEST(StaticSolver, KinsolEquilibriumMatchesRigidRingTheoryForBothLaws) {
  for (auto [law, N] :
       {std::pair{ContactLawKind::linear, 1.0}, std::pair{ContactLawKind::power, 1.5}}) {
    SCOPED_TRACE(N);
    const auto config = static_config(law, N);
    const auto& g = config.geometry;
    RigidBearing bearing(config, particle_under_each_ball(g.outer_race_radius, 1e-3, true, 9),
                         particle_under_each_ball(g.inner_race_radius, 1e-3, false, 9));
    const auto eq = solve_static_equilibrium(bearing);
    ASSERT_TRUE(eq.solver.converged) << eq.solver.message;
    const auto& loads = bearing.ball_loads();
    const auto theory = rigid_ring_theory(loads.psi, 6000.0, N);
    for (int b = 0; b < 9; ++b)
      EXPECT_NEAR(loads.outer_Q[b], theory.Q[b], 0.005 * theory.Qmax) << b;
    // The shaft is in equilibrium: the solver's residual is the net force.
    EXPECT_LT(std::hypot(bearing.shaft_force_x(), bearing.shaft_force_y()), 1e-3);
  }
}

// With effects.centrifugal off, a ball orbiting at speed v on radius ρ (touching nothing:
// the bearing has clearance) feels the inward force m·v²/ρ that cancels its centrifugal
// load; with it on, it feels nothing until a race stops it.
TEST(RigidBearing, CentrifugalCancellationIsTheOrbitsInwardForce) {
  for (bool centrifugal : {true, false}) {
    auto config = static_config(ContactLawKind::linear, 1.0);
    config.drive.load_y = 0.0;
    config.geometry.clearance = 1e-3;
    config.effects.centrifugal = centrifugal;
    config.effects.cage = false;
    const auto& g = config.geometry;
    RigidBearing bearing(config, race_layer(g.effective_outer_race_radius(), 1.1e-4, true),
                         race_layer(g.inner_race_radius, 1.1e-4, false, 0.3));
    const double x = bearing.ball_x()[0], y = bearing.ball_y()[0];
    const double rho = std::hypot(x, y), v = 6.0;  // [m/s] the orbit at 500 rad/s
    bearing.set_ball_velocity(0, -v * y / rho, v * x / rho, 0.0);
    bearing.compute_forces();
    const double radial = (bearing.ball_force_x()[0] * x + bearing.ball_force_y()[0] * y) / rho;
    const double expected = centrifugal ? 0.0 : -bearing.ball_mass() * v * v / rho;
    EXPECT_NEAR(radial, expected, 1e-9 * bearing.ball_mass() * v * v / rho)
        << "centrifugal " << centrifugal;
  }
}

TEST(RigidBearing, StableStepEstimateFallsMonotonicallyAndStaysValidAtAnyLoad) {
  // docs/model.md §5.2: the estimate over the load, every decade from 1 N to 1e308 N, for the
  // linear and the power law. It must never rise with the load (a stiffer contact and more
  // of them), stay finite and non-negative, and — for the linear law, whose stiffness does
  // not depend on the overlap — never exceed the undamped limit 2/ω of a ball on a single
  // contact per race, ω = sqrt(2·Kn/m_b), with the paper's Kn = 4·E·r_b·a/(r_b + a).
  for (const auto law : {ContactLawKind::linear, ContactLawKind::power}) {
    SCOPED_TRACE(law == ContactLawKind::linear ? "linear" : "power");
    double previous = 1e300;
    for (int decade = 0; decade <= 308; decade += 4) {
      const double load = std::pow(10.0, std::min(decade, 308));
      SCOPED_TRACE(load);
      auto config = static_config(law, 1.5);
      config.drive.load_y = -load;
      const auto& g = config.geometry;
      const RigidBearing bearing(config, race_layer(g.outer_race_radius, 1.1e-4, true),
                                 race_layer(g.inner_race_radius, 1.1e-4, false, 0.1));
      const double dt = bearing.critical_time_step();
      EXPECT_TRUE(std::isfinite(dt));
      EXPECT_GE(dt, 0.0);
      EXPECT_LE(dt, previous * (1.0 + 1e-12));
      previous = dt;
      if (law == ContactLawKind::linear) {
        const double rb = g.ball_radius, a = 1.1e-4;
        const double kn = 4.0 * 210e9 * rb * a / (rb + a);
        const double mb = 4.0 / 3.0 * pi * rb * rb * rb * 7800.0;
        EXPECT_LT(dt, 2.0 / std::sqrt(2.0 * kn / mb));
        EXPECT_GT(dt, 0.0);  // a linear contact is never infinitely stiff
      }
    }
  }
}
