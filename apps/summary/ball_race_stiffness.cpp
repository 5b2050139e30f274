#include "run/setup.hpp"
#include "summary/physical_summary.hpp"
#include "summary/sections.hpp"

namespace bearingsim::app {

using nlohmann::json;

void BallRaceStiffnessSummariser::write(const SummaryInputs& in, json& summary) {
  summary["theory"]["point_contact"] = point_contact_theory_json(in.model, in.plan);
  summary["ball_race_stiffness"] = ball_race_stiffness_json(in.plan);
  summary["ball_race_stiffness"]["wall_s"] = in.calibration_s;
}

}  // namespace bearingsim::app
