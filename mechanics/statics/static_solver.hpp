// Static equilibrium of a rigid-ring bearing solved directly (KINSOL), without time
// stepping: the shaft's displacement and each ball's radial position such that the
// contact forces balance the load, for the scene's contact law, clearance, ball positions
// and packings. Balls keep their angular positions (the cage holds them there); at rest
// no tangential force acts, so friction and damping drop out.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mechanics/bearing/rigid_bearing.hpp"
#include "mechanics/statics/kinsol_solver.hpp"

namespace bearingsim::mechanics {

struct StaticEquilibrium {
  KinsolResult solver;
  double shaft_x = 0.0, shaft_y = 0.0;  // [m]
  std::vector<double> ball_radius;      // [m] distance of each ball centre from the centre
  double seconds = 0.0;                 // wall time of the solve
  std::string method;                   // what solved it, in words (for the summary)
  // The solver's own figures (unknowns, factorisations, ...), by name, for the summary.
  std::vector<std::pair<std::string, double>> figures;
};

// Solves with the full load applied; on return `bearing` holds the equilibrium and a
// recording force evaluation of it (ball_loads(), micro_contacts()).
StaticEquilibrium solve_static_equilibrium(RigidBearing& bearing, double tolerance = 1e-9);

}  // namespace bearingsim::mechanics
