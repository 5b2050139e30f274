// Tests of the bonded-disk body (mechanics/bonded/bonded_body.hpp) against beam theory (a
// cantilever chain, an axial chain), rigid motions of a whole packing, energy conservation,
// the stable step and the determinism of the parallel force loop.
#include "mechanics/bonded/bonded_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace bearingsim::mechanics {
namespace {

constexpr double kPi = std::numbers::pi;

// n equal touching disks of radius a along x from the origin.
Packing chain(int n, double a) {
  Packing p;
  for (int k = 0; k < n; ++k) {
    p.x.push_back(2.0 * a * k);
    p.y.push_back(0.0);
    p.radius.push_back(a);
  }
  return p;
}

// A calibration-like specimen at the rings' particle scale (mean radius ~0.11 mm).
const Packing& specimen() {
  static const Packing packing = [] {
    PackingSpec spec;
    spec.region.shape = PackingRegion::Shape::rectangle;
    spec.region.width = 0.0162;
    spec.region.height = 0.0081;
    spec.particle_count = 3000;
    spec.seed = 21;
    return load_or_generate_packing(spec, default_packing_cache_dir());
  }();
  return packing;
}

BondedBodySettings steel(double r_mu = 0.5) {
  BondedBodySettings s;
  s.youngs_modulus = 210e9;
  s.radius_ratio = r_mu;
  s.threads = 1;  // results do not depend on it (tested below); keeps a loaded machine fast
  return s;
}

// Relaxes a structure whose first mode is ~w1 with critical mass-proportional damping.
void relax(BondedBody& body, double w1, double decay_times) {
  body.set_time_step(0.8 * body.critical_time_step());
  body.run(static_cast<long long>(decay_times / (w1 * body.time_step())));
}

TEST(BondedBody, ChainBondsOnlyNeighbours) {
  const BondedBody body(chain(10, 1e-4), steel());
  EXPECT_EQ(body.bond_count(), 9u);
  for (std::size_t b = 0; b < 9; ++b) {
    EXPECT_EQ(body.bond_i(b), static_cast<int>(b));
    EXPECT_EQ(body.bond_j(b), static_cast<int>(b) + 1);
  }
  EXPECT_EQ(body.bonds_of(0), 1u);
  EXPECT_EQ(body.bonds_of(5), 2u);
}

// Cantilever of 10 bonded disks clamped at the first, tip load P at the last: Euler–
// Bernoulli gives the tip deflection P·L³/(3EI) (each beam element is exact for nodal
// loads, so the chain is too) and the tip rotation P·L²/(2EI).
TEST(BondedBody, CantileverTipDeflection) {
  const double a = 1e-4, l = 0.01, E = 210e9, r_mu = 0.5;
  const int n = 10;
  const double L = 2.0 * a * (n - 1), h = r_mu * a, EI = E * l * h * h * h / 12.0;
  const double expected = 1e-4 * L;  // small deflection
  const double P = 3.0 * EI * expected / (L * L * L);
  BondedBodySettings s = steel(r_mu);
  const double mbar = 7800.0 * kPi * a * a * l / (2.0 * a);
  const double w1 = 1.875 * 1.875 * std::sqrt(EI / (mbar * L * L * L * L));
  s.global_damping = 2.0 * w1;
  BondedBody body(chain(n, a), s);
  body.clamp(0);
  body.set_external_load(n - 1, 0.0, P, 0.0);
  relax(body, w1, 40.0);
  const double tip = body.y()[n - 1];
  EXPECT_NEAR(tip / expected, 1.0, 0.01) << "tip " << tip << " expected " << expected;
  EXPECT_NEAR(body.theta()[n - 1] / (P * L * L / (2 * EI)), 1.0, 0.01);
  // the clamp holds the whole load: the beam pulls it with P and turns it with P·L (its
  // reaction is minus that)
  EXPECT_NEAR(body.force_y()[0], P, 1e-3 * P);
  EXPECT_NEAR(body.torque()[0], P * L, 1e-3 * P * L);
}

// Axial load on the same chain: tip displacement P·L/(EA), EA = E·h·l.
TEST(BondedBody, ChainAxialStiffness) {
  const double a = 1e-4, l = 0.01, E = 210e9, r_mu = 0.5;
  const int n = 10;
  const double L = 2.0 * a * (n - 1), EA = E * r_mu * a * l;
  const double P = 1e-5 * EA;  // strain 1e-5
  BondedBodySettings s = steel(r_mu);
  const double m = 7800.0 * kPi * a * a * l;
  const double w1 = 0.5 * kPi * std::sqrt(EA / (m / (2.0 * a) * L * L));
  s.global_damping = 2.0 * w1;
  BondedBody body(chain(n, a), s);
  body.clamp(0);
  body.set_external_load(n - 1, P, 0.0, 0.0);
  relax(body, w1, 40.0);
  const double u = body.x()[n - 1] - L;
  EXPECT_NEAR(u / (P * L / EA), 1.0, 0.005);
  EXPECT_NEAR(std::abs(body.y()[n - 1]), 0.0, 1e-6 * u);
}

// A whole bonded packing turned rigidly (in 90 increments, to 3.3π) and translated: no
// bond loads anything beyond rounding.
TEST(BondedBody, RigidMotionOfAPackingLoadsNothing) {
  BondedBody body(specimen(), steel());
  ASSERT_GT(body.mean_coordination(), 3.5);
  const std::vector<double> x0(body.x().begin(), body.x().end());
  const std::vector<double> y0(body.y().begin(), body.y().end());
  const double cx = 0.008, cy = 0.004;
  // the scale: a bond strain of 1e-6
  const BeamStiffness k0 = body.bond_stiffness(0);
  const double f_scale = 1e-6 * k0.axial * k0.length;
  for (int step = 0; step <= 90; ++step) {
    const double turn = 3.3 * kPi * step / 90.0, c = std::cos(turn), s = std::sin(turn);
    const double tx = 0.05 * step, ty = -0.01 * step;
    for (std::size_t i = 0; i < body.size(); ++i) {
      const double dx = x0[i] - cx, dy = y0[i] - cy;
      body.set_pose(i, cx + tx + c * dx - s * dy, cy + ty + s * dx + c * dy, turn);
    }
    body.compute_forces();
    double worst = 0.0, worst_t = 0.0;
    for (std::size_t i = 0; i < body.size(); ++i) {
      worst = std::max(worst, std::hypot(body.force_x()[i], body.force_y()[i]));
      worst_t = std::max(worst_t, std::abs(body.torque()[i]));
    }
    ASSERT_LE(worst, 1e-3 * f_scale) << "turn " << turn;
    ASSERT_LE(worst_t, 1e-3 * f_scale * k0.length) << "turn " << turn;
    EXPECT_NEAR(body.energy().elastic, 0.0, 1e-12 * f_scale * k0.length);
  }
}

// A rigid rotation speed loads no bond damper (they act on the deformation rates).
TEST(BondedBody, BondDampingLeavesRigidRotationAlone) {
  BondedBodySettings s = steel();
  s.bond_damping_ratio = 0.7;
  BondedBody body(specimen(), s);
  const double w = 500.0, cx = 0.008, cy = 0.004;
  for (std::size_t i = 0; i < body.size(); ++i) {
    body.set_velocity(i, -w * (body.y()[i] - cy), w * (body.x()[i] - cx), w);
  }
  body.compute_forces();
  const BeamStiffness k0 = body.bond_stiffness(0);
  double worst = 0.0;
  for (std::size_t i = 0; i < body.size(); ++i) {
    worst = std::max(worst, std::hypot(body.force_x()[i], body.force_y()[i]));
  }
  EXPECT_LE(worst, 1e-9 * k0.axial * k0.length);
  // while a relative velocity is damped: a pair pulled apart feels a restoring force
  body.set_velocity(body.bond_j(0), 1.0, 0.0, 0.0);
  for (std::size_t i = 0; i < body.size(); ++i) body.set_velocity(i, 0.0, 0.0, 0.0);
  body.set_velocity(body.bond_j(0), body.x()[body.bond_j(0)] - body.x()[body.bond_i(0)], 0, 0);
  body.compute_forces();
  EXPECT_GT(std::hypot(body.force_x()[body.bond_j(0)], body.force_y()[body.bond_j(0)]), 0.0);
}

// docs/model.md §5.2: EA/L ~ 1.3e9 N/m, ~4 bonds, ~3e-6 kg give a stable step of order 5e-8 s.
// Undamped, velocity Verlet keeps the energy at a small step and stays bounded at 0.95 of
// the estimate.
TEST(BondedBody, StableStepAndEnergyConservation) {
  BondedBody body(specimen(), steel());
  const double dt_c = body.critical_time_step();
  EXPECT_GT(dt_c, 1e-8);
  EXPECT_LT(dt_c, 1e-7);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1e-3);
  for (std::size_t i = 0; i < body.size(); ++i) body.set_velocity(i, g(rng), g(rng), 10 * g(rng));
  auto spread = [&](double fraction, int steps) {
    BondedBody b = body;
    b.set_time_step(fraction * dt_c);
    const double e0 = b.energy().total();
    double emax = e0, emin = e0;
    for (int k = 0; k < 20; ++k) {
      b.run(steps / 20);
      const double e = b.energy().total();
      emax = std::max(emax, e);
      emin = std::min(emin, e);
    }
    return (emax - emin) / e0;
  };
  EXPECT_LT(spread(0.1, 2000), 2e-3) << "dt_c " << dt_c;
  EXPECT_LT(spread(0.95, 4000), 0.2) << "dt_c " << dt_c;
}

// The parallel force loop sums in a fixed order: one thread twice, and two threads, give
// the same bits.
TEST(BondedBody, DeterministicAcrossRunsAndThreads) {
  auto run = [](int threads) {
    BondedBodySettings s = steel();
    s.threads = threads;
    s.bond_damping_ratio = 0.1;
    BondedBody body(specimen(), s);
    std::mt19937_64 rng(17);
    std::normal_distribution<double> g(0.0, 1e-2);
    for (std::size_t i = 0; i < body.size(); ++i) body.set_velocity(i, g(rng), g(rng), g(rng));
    body.set_time_step(0.5 * body.critical_time_step());
    body.run(300);
    std::vector<double> state(body.x().begin(), body.x().end());
    state.insert(state.end(), body.theta().begin(), body.theta().end());
    state.insert(state.end(), body.vy().begin(), body.vy().end());
    return state;
  };
  const auto a = run(1), b = run(1), c = run(2);
  ASSERT_EQ(a.size(), b.size());
  std::size_t diff_runs = 0, diff_threads = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff_runs += a[k] != b[k];
    diff_threads += a[k] != c[k];
  }
  EXPECT_EQ(diff_runs, 0u);
  EXPECT_EQ(diff_threads, 0u);
}

// Deferred resultants (compute_bond_loads: each particle's sum taken when add_force,
// resultant() or the next kick_and_drift() first needs it) step exactly as the resultants
// summed at once (compute_forces), on 1 and 2 threads, with contact-like loads added to a
// few particles between the force evaluation and the kick.
TEST(BondedBody, DeferredResultantsGiveTheBitsOfComputeForces) {
  auto run = [](int threads, bool deferred) {
    BondedBodySettings s = steel();
    s.threads = threads;
    s.bond_damping_ratio = 0.1;
    BondedBody body(specimen(), s);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0.0, 1e-2);
    for (std::size_t i = 0; i < body.size(); ++i) body.set_velocity(i, g(rng), g(rng), g(rng));
    const double dt = 0.5 * body.critical_time_step(), h = 0.5 * dt;
    body.compute_forces();
    double shaft = 0.0;  // what a rigid body carried by particle 7 would read
    for (int step = 0; step < 200; ++step) {
      body.kick_and_drift(step == 0 ? h : dt, dt);
      if (deferred)
        body.compute_bond_loads();
      else
        body.compute_forces();
      for (std::size_t i : {3u, 11u, 11u, 2000u}) body.add_force(i, 1e-3 * step, -2e-3, 1e-9);
      double fx, fy, tq;
      body.resultant(7, fx, fy, tq);
      shaft += fx + fy + tq;
    }
    body.kick(h);
    std::vector<double> state(body.x().begin(), body.x().end());
    for (auto part : {body.y(), body.theta(), body.vx(), body.vy(), body.omega(), body.force_x(),
                      body.force_y(), body.torque()})
      state.insert(state.end(), part.begin(), part.end());
    state.push_back(shaft);
    return state;
  };
  const auto eager = run(1, false);
  for (int threads : {1, 2}) {
    const auto deferred = run(threads, true);
    ASSERT_EQ(deferred.size(), eager.size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < eager.size(); ++k) differ += deferred[k] != eager[k];
    EXPECT_EQ(differ, 0u) << threads << " threads";
  }
}

}  // namespace
}  // namespace bearingsim::mechanics
