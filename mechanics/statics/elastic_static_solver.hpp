// Static equilibrium of the elastic-ring bearing solved directly (docs/model.md §5.6):
// Newton on the equilibrium of every free particle of the bonded rings and housing, the
// shaft and the balls, without time stepping. The residual is the model's own force
// evaluation (the co-rotational beams and the ball–particle contacts of the time-stepped
// model, at rest); the Jacobian is the beams' linear stiffness about the packing plus the
// tangent stiffness of the closed ball–particle contacts (the active set, re-read at every
// iterate), factorised by a sparse Cholesky (LDLᵀ) whose ordering is analysed once. The
// balls keep their angles (the cage holds them) and move along their rays; their nine
// unknowns are eliminated by a Schur complement so that the sparse pattern never changes.
#pragma once

#include "mechanics/bearing/elastic_bearing.hpp"
#include "mechanics/statics/static_solver.hpp"

namespace bearingsim::mechanics {

struct ElasticStaticOptions {
  // Converged when every force residual is below tolerance × Fr/Z (torques divided by the
  // mean particle radius) and the last step moved nothing by more than 1e-6 of a mean
  // particle radius.
  double tolerance = 1e-6;
  int max_iterations = 60;
};

struct ElasticStaticFacts {
  long unknowns = 0;         // in the sparse system (particles' and shaft's)
  long matrix_nonzeros = 0;  // of the assembled stiffness
  long factor_nonzeros = 0;  // of L
  long factorisations = 0;
  long active_contacts = 0;  // closed ball–particle contacts at the solution
  double analyse_s = 0.0, factorise_s = 0.0, residual_s = 0.0;  // wall time by phase
};

// Solves with the full load applied, from the bearing's current (as built) state; on return
// `bearing` holds the equilibrium and a recording force evaluation of it (ball_loads(),
// micro_contacts(), stress when on). `facts`, if given, receives the solver's figures.
StaticEquilibrium solve_static_equilibrium(ElasticBearing& bearing,
                                           const ElasticStaticOptions& options = {},
                                           ElasticStaticFacts* facts = nullptr);

}  // namespace bearingsim::mechanics
