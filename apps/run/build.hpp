// From a plan to the objects a run steps: the bearing model on its packings, the integrator
// and, with electrical coupling, the bearing's circuit. Every refusal is a SceneError naming
// the scene key, raised before anything is written.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>

#include "coupling/bearing_circuit.hpp"
#include "mechanics/bearing/bearing_model.hpp"
#include "mechanics/integrators/integrator.hpp"
#include "mechanics/statics/static_solver.hpp"
#include "run/setup.hpp"

namespace bearingsim::app {

struct BearingBuild {
  std::unique_ptr<mechanics::BearingModel> model;
  // Solves the static equilibrium of the model in place (docs/model.md §5.4 rigid, §5.6
  // elastic rings).
  std::function<mechanics::StaticEquilibrium()> solve_static;
};

// The bearing model the plan asks for (rings.mode), built on the plan's packings; throws
// SceneError for a geometry the model refuses.
BearingBuild make_bearing_model(const RunPlan& plan, RingPackings rings);

// The circuit of the plan's electrical section on the model's rings.
std::unique_ptr<coupling::BearingCircuit> make_bearing_circuit(
    const RunPlan& plan, const mechanics::BearingModel& model);

struct RunParts {
  std::unique_ptr<mechanics::BearingModel> model;
  std::unique_ptr<mechanics::Integrator> integrator;
  std::unique_ptr<coupling::BearingCircuit> circuit;  // null without electrical coupling
  double dt_critical = 0.0;                           // [s]
  double packing_s = 0.0;                             // wall time of making the packings
  double calibration_s = 0.0;    // wall time of the hertz3d ball–race stiffness calibration
  nlohmann::json initial_state;  // "rest" or the equilibrium's solve
  AppliedDefects defects;        // what the packings' spalls moved or removed
};

// Everything a run of `plan` steps, checked; `quiet` silences the notes on stderr. With
// contact.ball_race_stiffness = "hertz3d" the plan's ball–race stiffness is calibrated on
// the packings first (calibrate_ball_race_stiffness), hence the plan is updated.
RunParts build_run(RunPlan& plan, bool quiet);

}  // namespace bearingsim::app
