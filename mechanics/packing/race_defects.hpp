// Defects cut into a ring's packing before the bearing model is built (docs/model.md §10.2): they
// cost nothing at run time, and a scene without defects runs the same packing, untouched.
#pragma once

#include <vector>

#include "mechanics/packing/packing.hpp"

namespace bearingsim::mechanics {

// A spall in a race: over `width` of the race's surface, centred on the polar angle
// `angle` of the ring's own (packing) frame, the surface is recessed by `depth`.
struct RaceSpall {
  double angle = 0.0;   // [rad] in the packing's frame
  double width = 1e-3;  // [m] along the race
  double depth = 5e-5;  // [m]
};

// Rigid rings: every particle whose centre lies within the spall's arc moves radially
// away from the race by `depth` (outwards for the outer ring, whose race is its inner
// edge; inwards for the inner ring). Rigid particles never touch each other, so the
// surface there drops by exactly `depth`. Returns the indices moved.
std::vector<int> recess_race_spall(Packing& ring, double race_radius, bool race_is_inner_edge,
                                   const RaceSpall& spall);

// Elastic rings: bonded particles cannot move into each other, so the spall removes the
// particles of the arc whose surface comes within `depth` of the race (at least the
// surface layer: the pit is as deep as that layer, at least `depth`). Returns how many;
// appends them to `removed_particles` when given (the output marks the pit's edge).
int remove_race_spall(Packing& ring, double race_radius, bool race_is_inner_edge,
                      const RaceSpall& spall, Packing* removed_particles = nullptr);

}  // namespace bearingsim::mechanics
