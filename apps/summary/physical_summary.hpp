// The summary's parts about the real bearing (docs/model.md, "Ball–race stiffness of the
// real bearing"): the hertz3d calibration, the N = 3/2 point-contact theory with the scene's
// clearance, and the kinematic frequencies measured from the cage and the balls' spin.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "mechanics/bearing/bearing_model.hpp"
#include "run/setup.hpp"

namespace bearingsim::app {

// contact.ball_race_stiffness: the model, and with hertz3d the scales applied and the
// laws before and after.
nlohmann::json ball_race_stiffness_json(const RunPlan& plan);

// The discrete rigid-ring theory of point contacts (Harris, N = 3/2) at the balls' present
// angles, its δr solved from the 3D Hertz ball law (inner and outer contact in series) with
// the scene's clearance; and the 3D Hertz approach of the most loaded ball at its measured
// load (what the shaft's deflection is to be compared with).
nlohmann::json point_contact_theory_json(const mechanics::BearingModel& bearing,
                                         const RunPlan& plan);

// Per output frame, the balls' spin relative to the cage, |ω_ball − ω_cage|: of the most
// loaded ball (which rolls; NaN when no ball is loaded), and averaged over all balls (those
// out of the load zone are dragged by the cage and barely spin).
struct SpinSample {
  double most_loaded = 0.0, all = 0.0;
};
SpinSample relative_spin(const mechanics::BearingModel& bearing);

// FTF, BPFO, BPFI and BSF [Hz] from a measured cage speed and relative ball spins [rad/s].
nlohmann::json measured_kinematics_json(double shaft_speed, int balls, double cage_speed,
                                        double spin_most_loaded, double spin_all);

}  // namespace bearingsim::app
