// Speed of the elastic bearing's whole step (mechanics/bearing/elastic_bearing.hpp): balls, cage,
// shaft, and every ring and housing particle moved through the BearingModel interface by
// the velocity Verlet integrator, under Fr = -6 kN at 500 rad/s. Default: the paper's
// 6208 with 26,100 ring particles and a 1.7 mm housing (36,100 particles in all).
//
//   cmake --build build --target bench_elastic
//   build/bin/bench_elastic [steps] [ring_particles] [threads] [dt] [bond_damping_ratio]
//
// The paper's dynamic scene (data/scenes/6208_elastic_dynamic.toml) damps its bonds
// (ζ = 0.05): give 1e-8 0.05 to time that kernel.
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <span>
#include <string>

#include "mechanics/bearing/elastic_bearing.hpp"
#include "mechanics/integrators/integrator.hpp"
#include "mechanics/packing/packing.hpp"

using namespace bearingsim::mechanics;

int main(int argc, char** argv) {
  const long long steps = argc > 1 ? std::atoll(argv[1]) : 2000;
  const int ring_particles = argc > 2 ? std::atoi(argv[2]) : 26100;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
  const double dt = argc > 4 ? std::atof(argv[4]) : 1e-8;
  const double zeta = argc > 5 ? std::atof(argv[5]) : 0.0;
  constexpr double pi = std::numbers::pi;
  const BearingGeometry g;
  const double housing = 0.0017;
  const double Ro = g.outer_race_radius, Ri = g.inner_race_radius;
  const double R1 = Ro + g.outer_ring_thickness + housing;
  const double ring_outer = pi * (std::pow(Ro + g.outer_ring_thickness, 2) - Ro * Ro);
  const double ring_inner = pi * (Ri * Ri - std::pow(Ri - g.inner_ring_thickness, 2));
  const double density = ring_particles / (ring_outer + ring_inner);
  PackingSpec outer, inner;
  outer.region.inner_radius = Ro;
  outer.region.outer_radius = R1;
  outer.particle_count = int(std::lround(density * pi * (R1 * R1 - Ro * Ro)));
  outer.seed = 1;
  inner.region.inner_radius = Ri - g.inner_ring_thickness;
  inner.region.outer_radius = Ri;
  inner.particle_count = ring_particles - int(std::lround(density * ring_outer));
  inner.seed = 2;
  const auto t0 = std::chrono::steady_clock::now();
  const Packing po = load_or_generate_packing(outer, default_packing_cache_dir());
  const Packing pi_ = load_or_generate_packing(inner, default_packing_cache_dir());
  std::printf("packings: %zu + %zu particles, %.1f s (cached after the first run)\n", po.size(),
              pi_.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

  ElasticBearingConfig c;
  c.base.ball_material = {"steel", 210e9, 0.3, 7800, 5.8e7};
  c.base.ring_material = c.base.ball_material;
  c.base.cage_material = {"polyamide", 3e9, 0.4, 1140, 0};
  c.base.drive.load_y = -6000.0;
  c.base.drive.load_ramp = 2e-4;
  c.base.drive.speed = 500.0;
  c.base.drive.speed_ramp = 1e-4;  // from rest: a sudden 500 rad/s would be a shock
  c.elastic.housing_thickness = housing;
  c.elastic.threads = threads;
  c.elastic.bond_damping_ratio = zeta;
  ElasticBearing bearing(c, po, pi_);
  const double particles = double(bearing.solid().size());
  std::printf("%.0f particles, %zu bonds, %zu clamped, %zu on the shaft, critical step %.3g s\n",
              particles, bearing.solid().bond_count(), bearing.clamped_particles(),
              bearing.shaft_particles(), bearing.critical_time_step());
  std::printf("unbonded disks left out: %zu\n", bearing.unbonded_dropped());
  std::printf("bonds alone: Gershgorin bound %.3g s, spectral (power iteration) %.3g s\n",
              bearing.solid().critical_time_step(), bearing.solid().spectral_time_step());
  VerletIntegrator verlet;
  verlet.init(bearing, dt);
  for (int s = 0; s < 100; ++s) verlet.step(bearing);  // warm-up
  // CPU time beside the wall time: on a shared machine the process's CPU seconds (all
  // threads) move much less with the load than its wall seconds.
  auto cpu_seconds = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  };
  const double cpu0 = cpu_seconds();
  const auto t1 = std::chrono::steady_clock::now();
  for (long long s = 0; s < steps; ++s) verlet.step(bearing);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const double cpu = cpu_seconds() - cpu0;
  const double rate = particles * double(steps) / wall;
  std::printf(
      "threads %d  %lld steps  %.3f s  %.1f M particle-steps/s  (%.1f ns/particle-step, %.0f "
      "us/step)  cpu %.3f s\n",
      threads, steps, wall, rate * 1e-6, 1e9 / rate, 1e6 * wall / steps, cpu);
  bearing.request_recording();
  bearing.compute_forces();
  const auto e = bearing.energy();
  const std::string state = bearing.check_state();
  std::printf("dt %.3g s: t = %.3g s, kinetic %.4g J, elastic %.4g J, state: %s\n", dt,
              bearing.time(), e.kinetic, e.potential, state.empty() ? "ok" : state.c_str());
  // FNV-1a over the bits of every particle's and ball's state: two builds (or thread
  // counts) that step alike print the same hash.
  std::uint64_t hash = 0xcbf29ce484222325ull;
  auto mix = [&](std::span<const double> values) {
    for (double v : values) {
      const auto bits = std::bit_cast<std::uint64_t>(v);
      for (int k = 0; k < 8; ++k) hash = (hash ^ ((bits >> (8 * k)) & 0xff)) * 0x100000001b3ull;
    }
  };
  const BondedBody& solid = bearing.solid();
  for (auto values : {solid.x(), solid.y(), solid.theta(), solid.vx(), solid.vy(), solid.omega(),
                      bearing.ball_x(), bearing.ball_y()})
    mix(values);
  std::printf("state hash %016llx\n", static_cast<unsigned long long>(hash));
  return 0;
}
