// The reduced elastic 6208 the mechanics tests share: 1,500 ring particles (rings about ten
// particles thick) and a 1.7 mm housing, from fixed seeds, so that every test that uses it
// reads the same packing cache files and compares the same bearing.
#pragma once

#include <cmath>
#include <numbers>

#include "mechanics/bearing/bearing_config.hpp"
#include "mechanics/packing/packing.hpp"

namespace bearingsim::mechanics::test {

constexpr int kRingParticles = 1500;
constexpr double kHousing = 0.0017;  // [m]

struct ReducedPackings {
  Packing outer_and_housing, inner;
};

// The two packings (the outer ring with its housing, the inner ring) at one particle density.
inline const ReducedPackings& reduced_packings() {
  static const ReducedPackings p = [] {
    constexpr double pi = std::numbers::pi;
    const BearingGeometry g;
    const double Ro = g.outer_race_radius, Ri = g.inner_race_radius;
    const double ring_outer = pi * (std::pow(Ro + g.outer_ring_thickness, 2) - Ro * Ro);
    const double ring_inner = pi * (Ri * Ri - std::pow(Ri - g.inner_ring_thickness, 2));
    const double density = kRingParticles / (ring_outer + ring_inner);  // particles per m²
    const double R1 = Ro + g.outer_ring_thickness + kHousing;
    PackingSpec outer;
    outer.region.inner_radius = Ro;
    outer.region.outer_radius = R1;
    outer.particle_count = int(std::lround(density * pi * (R1 * R1 - Ro * Ro)));
    outer.seed = 11;
    PackingSpec inner;
    inner.region.inner_radius = Ri - g.inner_ring_thickness;
    inner.region.outer_radius = Ri;
    inner.particle_count = int(std::lround(density * ring_inner));
    inner.seed = 12;
    const auto dir = default_packing_cache_dir();
    return ReducedPackings{load_or_generate_packing(outer, dir),
                           load_or_generate_packing(inner, dir)};
  }();
  return p;
}

}  // namespace bearingsim::mechanics::test
