// The elastic-ring bearing on a reduced 6208 (about 4,000 bonded particles: rings and a
// housing), against numbers that do not come from the model: equilibrium with the applied
// load, the symmetry of the load case, the rigid model on the same packings (elastic rings
// share the load more evenly), a bonded block under a known uniform stress for the
// Love–Weber average, clamps that hold, and bit-identical steps for any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mechanics/bearing/elastic_bearing.hpp"
#include "mechanics/bearing/rigid_bearing.hpp"
#include "mechanics/bonded/particle_stress.hpp"
#include "mechanics/integrators/integrator.hpp"
#include "mechanics/packing/packing.hpp"
#include "reduced_elastic_6208.hpp"

using namespace bearingsim::mechanics;
using namespace bearingsim::mechanics::test;
constexpr double pi = std::numbers::pi;

namespace {

// The reduced bearing of reduced_elastic_6208.hpp.

ElasticBearingConfig static_config() {
  ElasticBearingConfig c;
  BearingConfig& b = c.base;
  b.ball_material = {"steel", 210e9, 0.3, 7800, 5.8e7};
  b.ring_material = b.ball_material;
  b.cage_material = {"polyamide", 3e9, 0.4, 1140, 0};
  b.drive.load_y = -6000.0;
  b.drive.load_ramp = 5e-5;
  b.drive.speed = 0.0;
  c.elastic.housing_thickness = kHousing;
  // Quasi-static settling: mass-proportional damping on every free body.
  c.elastic.global_damping = 1.5e4;
  c.elastic.threads = 1;  // a test is never timed; one thread is the reference
  return c;
}

double vertical_sum(const BallLoads& loads) {
  double s = 0.0;
  for (std::size_t b = 0; b < loads.psi.size(); ++b) s += loads.outer_Q[b] * std::cos(loads.psi[b]);
  return s;
}

double qmax(const BallLoads& loads) {
  return *std::max_element(loads.outer_Q.begin(), loads.outer_Q.end());
}

// Q of the ball nearest to ψ [rad].
double load_at(const BallLoads& loads, double psi) {
  std::size_t best = 0;
  for (std::size_t b = 0; b < loads.psi.size(); ++b)
    if (std::abs(loads.psi[b] - psi) < std::abs(loads.psi[best] - psi)) best = b;
  return loads.outer_Q[best];
}

void settle(BearingModel& bearing, double duration, double dt) {
  VerletIntegrator verlet;
  verlet.init(bearing, dt);
  const long long steps = std::llround(duration / dt);
  for (long long s = 0; s < steps; ++s) verlet.step(bearing);
  bearing.request_recording();
  bearing.compute_forces();
}

// The packing seen in a mirror x → −x (a valid packing of the same annulus).
Packing mirrored(const Packing& p) {
  Packing m = p;
  for (double& x : m.x) x = -x;
  return m;
}

// ctest runs each test in its own process: each computes only the settled states it needs.
struct StaticResult {
  BallLoads loads;
  double clamp_fx = 0, clamp_fy = 0, shaft_residual = 0, max_clamped_motion = 0;
  std::string state;
};

StaticResult settled_elastic(const Packing& outer_and_housing, const Packing& inner) {
  StaticResult out;
  ElasticBearing elastic(static_config(), outer_and_housing, inner);
  std::vector<double> before, after;
  elastic.part_positions(part_housing, before);
  settle(elastic, 0.6e-3, 0.5 * elastic.critical_time_step());
  out.loads = elastic.ball_loads();
  elastic.clamp_reaction(out.clamp_fx, out.clamp_fy);
  out.shaft_residual = std::hypot(elastic.shaft_force_x(), elastic.shaft_force_y());
  out.state = elastic.check_state();
  elastic.part_positions(part_housing, after);
  const std::size_t first = elastic.part_offset(part_housing);
  for (int i : elastic.clamped()) {
    const std::size_t k = std::size_t(i) - first;
    out.max_clamped_motion =
        std::max(out.max_clamped_motion,
                 std::hypot(after[2 * k] - before[2 * k], after[2 * k + 1] - before[2 * k + 1]));
  }
  return out;
}

const StaticResult& elastic_result() {
  static const StaticResult r =
      settled_elastic(reduced_packings().outer_and_housing, reduced_packings().inner);
  return r;
}

// The rigid model on the same ring packings (the outer ring's part of the annulus, as the
// elastic model splits it).
BallLoads settled_rigid() {
  const auto& p = reduced_packings();
  const ElasticBearing split(static_config(), p.outer_and_housing, p.inner);
  RigidBearing rigid(static_config().base, split.ring_packing(outer_race),
                     split.ring_packing(inner_race));
  settle(rigid, 0.5e-3, 0.5 * rigid.critical_time_step());
  return rigid.ball_loads();
}

}  // namespace

TEST(ElasticBearing, StaticLoadIsCarriedInEquilibriumAndTheClampsHold) {
  const StaticResult& r = elastic_result();
  EXPECT_EQ(r.state, "");
  // The balls carry the load to the outer ring (Σ Q cos ψ = Fr) and the clamps carry it
  // to the ground.
  EXPECT_NEAR(vertical_sum(r.loads), 6000.0, 0.02 * 6000.0);
  EXPECT_NEAR(r.clamp_fy, 6000.0, 0.02 * 6000.0) << "clamps carry the load";
  EXPECT_NEAR(r.clamp_fx, 0.0, 0.02 * 6000.0);
  EXPECT_LT(r.shaft_residual, 0.02 * 6000.0);
  EXPECT_EQ(r.max_clamped_motion, 0.0) << "a clamped particle moved";
}

// A random packing is not symmetric, and with these coarse particles (one micro-contact
// per ball) the ±ψ balls differ by ~15 %: what must hold exactly is that the model adds
// no bias of its own. The mirrored packings must give the mirrored distribution.
TEST(ElasticBearing, MirroredPackingsGiveTheMirroredDistribution) {
  const BallLoads& elastic = elastic_result().loads;
  const auto& p = reduced_packings();
  const BallLoads mirror = settled_elastic(mirrored(p.outer_and_housing), mirrored(p.inner)).loads;
  const double q = qmax(elastic);
  for (std::size_t b = 0; b < elastic.psi.size(); ++b) {
    const double psi = elastic.psi[b];
    EXPECT_NEAR(load_at(mirror, -psi), elastic.outer_Q[b], 0.01 * q)
        << "ball at ψ = " << psi * 180 / pi << "°";
  }
}

TEST(ElasticBearing, ElasticRingsCarryALowerQmaxThanRigidOnTheSamePackings) {
  const BallLoads& elastic = elastic_result().loads;
  const BallLoads rigid = settled_rigid();
  EXPECT_LT(qmax(elastic), qmax(rigid));
  // ... and share it among more balls: the loaded zone does not shrink.
  auto loaded = [](const BallLoads& l) {
    return std::count_if(l.outer_Q.begin(), l.outer_Q.end(), [](double q) { return q > 6.0; });
  };
  EXPECT_GE(loaded(elastic), loaded(rigid));
}

// A 4 mm × 300 µm spall on the ball at ψ = 0, facing the outer race: the flat the race
// touches is 300 µm deep (ball_flat.hpp), more than twice as deep as the reduced bearing's
// shaft sinks under the load (77 µm with every ball, 134 µm without that one), so that
// ball's contacts open and its neighbours carry the load instead — still all of it
// (Σ Q cos ψ = Fr). (A shallower flat leaves the ball loaded on the flat: the ball is
// free to follow the race outwards by the flat's depth.)
TEST(ElasticBearing, BallSpallFacingTheOuterRaceUnloadsItsBall) {
  const auto& p = reduced_packings();
  ElasticBearingConfig c = static_config();
  c.base.ball_spalls.push_back({0, 0.0, 4e-3, 3e-4});
  ElasticBearing elastic(c, p.outer_and_housing, p.inner);
  settle(elastic, 0.6e-3, 0.5 * elastic.critical_time_step());
  const BallLoads& flat = elastic.ball_loads();
  const BallLoads& round = elastic_result().loads;
  ASSERT_NEAR(flat.psi[0], 0.0, 0.05);
  EXPECT_LT(flat.outer_Q[0], 0.05 * round.outer_Q[0]) << "round: " << round.outer_Q[0];
  EXPECT_NEAR(vertical_sum(flat), 6000.0, 0.02 * 6000.0);
  EXPECT_EQ(elastic.check_state(), "");
}

// The force loop sums in a fixed order whatever the thread count: 1 and 2 threads give the
// same bits, and one thread twice the same bits too.
TEST(ElasticBearing, StepsAreBitIdenticalForAnyThreadCount) {
  const auto& p = reduced_packings();
  auto run = [&](int threads) {
    ElasticBearingConfig c = static_config();
    c.elastic.threads = threads;
    c.elastic.global_damping = 0.0;
    c.base.drive.speed = 500.0;  // turning, loaded, with friction and damping
    c.base.drive.load_ramp = 1e-5;
    ElasticBearing bearing(c, p.outer_and_housing, p.inner);
    VerletIntegrator verlet;
    verlet.init(bearing, 1e-8);
    for (int s = 0; s < 1500; ++s) verlet.step(bearing);
    std::vector<double> xy;
    bearing.part_positions(part_inner_ring, xy);
    std::vector<double> outer;
    bearing.part_positions(part_outer_ring, outer);
    xy.insert(xy.end(), outer.begin(), outer.end());
    xy.insert(xy.end(), bearing.ball_x().begin(), bearing.ball_x().end());
    return xy;
  };
  // Three threads: the races' contacts and the shaft's particles then fall to other
  // threads than with two (each is done by the thread that moves its particles).
  const auto one = run(1), again = run(1), two = run(2), three = run(3);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_TRUE(one == again) << "one thread, run twice";
  EXPECT_TRUE(one == two) << "one thread against two";
  EXPECT_TRUE(one == three) << "one thread against three";
}

// Love–Weber on a bonded block in uniaxial tension: the grips pull with a known force F,
// so the mean stress in the gauge section is σ_xx = F/(H·l), σ_yy = σ_xy = 0.
TEST(ParticleStress, LoveWeberAverageRecoversAUniformUniaxialStress) {
  PackingSpec spec;
  spec.region.shape = PackingRegion::Shape::rectangle;
  spec.region.width = 0.01;
  spec.region.height = 0.005;
  spec.particle_count = 800;
  spec.seed = 5;
  const Packing packing = load_or_generate_packing(spec, default_packing_cache_dir());
  BondedBodySettings s;
  s.youngs_modulus = 579e9;
  s.radius_ratio = 0.982;
  s.threads = 1;
  BondedBody body(packing, s);
  const double L = spec.region.width, H = spec.region.height;
  const double grip = 2.0 * body.mean_radius(), strain = 1e-4;
  std::vector<int> fixed, moving;
  for (std::size_t i = 0; i < body.size(); ++i) {
    if (packing.x[i] < grip) fixed.push_back(int(i));
    if (packing.x[i] > L - grip) moving.push_back(int(i));
  }
  // Rollers: x held, y and θ free; one disk also held in y against rigid motion.
  for (int i : fixed) body.fix(i, true, false, false);
  for (int i : moving) body.fix(i, true, false, false);
  body.fix(fixed.front(), true, true, false);
  // The affine guess, then a dynamic relaxation (critical damping of the first mode).
  for (std::size_t i = 0; i < body.size(); ++i)
    body.set_pose(i, packing.x[i] * (1.0 + strain), packing.y[i] * (1.0 - 0.3 * strain), 0.0);
  for (int i : fixed) body.set_pose(i, packing.x[i], packing.y[i] * (1.0 - 0.3 * strain), 0.0);
  BondedBodySettings damped = s;
  const double c_wave = std::sqrt(210e9 / 7800.0);
  damped.global_damping = 2.0 * (pi * c_wave / (2.0 * L));
  BondedBody relaxed = [&] {
    BondedBody b(packing, damped);
    for (int i : fixed) b.fix(i, true, false, false);
    for (int i : moving) b.fix(i, true, false, false);
    b.fix(fixed.front(), true, true, false);
    for (std::size_t i = 0; i < b.size(); ++i) b.set_pose(i, body.x()[i], body.y()[i], 0.0);
    return b;
  }();
  relaxed.set_time_step(0.5 * relaxed.critical_time_step());
  relaxed.run(20000);
  relaxed.compute_forces();
  double F = 0.0, dummy = 0.0;
  relaxed.group_force(moving, dummy, F);  // (x, y): take x below
  relaxed.group_force(moving, F, dummy);
  const double sigma = -F / (H * s.depth);  // the grip pulls: minus the bonds' pull on it
  ASSERT_GT(sigma, 0.0);
  const double fraction = packing.fraction;
  ParticleStress st;
  love_weber_stress(relaxed, fraction, {}, st);
  double area = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < relaxed.size(); ++i) {
    const double x = packing.x[i], y = packing.y[i];
    if (x < 0.25 * L || x > 0.75 * L || y < 0.1 * H || y > 0.9 * H) continue;
    const double a = pi * packing.radius[i] * packing.radius[i] / fraction;
    area += a;
    sxx += a * st.xx[i];
    syy += a * st.yy[i];
    sxy += a * st.xy[i];
  }
  sxx /= area;
  syy /= area;
  sxy /= area;
  EXPECT_NEAR(sxx / sigma, 1.0, 0.05);
  EXPECT_NEAR(syy / sigma, 0.0, 0.05);
  EXPECT_NEAR(sxy / sigma, 0.0, 0.05);
  // Von Mises of a uniaxial stress is the stress itself.
  EXPECT_NEAR(von_mises_plane_stress(sxx, syy, sxy) / sigma, 1.0, 0.06);
}
