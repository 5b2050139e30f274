#include "summary/physical_summary.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "mechanics/contact/hertz_calibration.hpp"
#include "mechanics/theory.hpp"
#include "summary/ball_table.hpp"

namespace bearingsim::app {

using nlohmann::json;
namespace {
constexpr double pi = std::numbers::pi;
json law_json(const mechanics::PowerLawFit& f) {
  return {{"K", f.stiffness}, {"N", f.exponent}, {"fit_rms_log", f.fit_rms}};
}
}  // namespace

json ball_race_stiffness_json(const RunPlan& plan) {
  const auto& scale = plan.bearing.ball_race_stiffness_scale;
  json j = {{"model", plan.hertz3d_stiffness ? "hertz3d" : "paper"},
            {"scale_outer", scale[mechanics::outer_race]},
            {"scale_inner", scale[mechanics::inner_race]}};
  if (!plan.stiffness_calibration) return j;
  const mechanics::HertzStiffnessCalibration& c = *plan.stiffness_calibration;
  using mechanics::inner_race;
  using mechanics::outer_race;
  j["reference_load_N"] = c.reference_load;
  j["directions"] = c.directions;
  j["race_law_unscaled"] = {{"outer", law_json(c.race_law[outer_race])},
                            {"inner", law_json(c.race_law[inner_race])}};
  j["approach_scatter"] = {{"outer", c.approach_scatter[outer_race]},
                           {"inner", c.approach_scatter[inner_race]}};
  j["hertz_K"] = {{"outer", c.hertz_stiffness[outer_race]},
                  {"inner", c.hertz_stiffness[inner_race]},
                  {"ball", c.hertz_ball_stiffness}};
  j["hertz_approach_at_reference_m"] = {{"outer", c.hertz_approach[outer_race]},
                                        {"inner", c.hertz_approach[inner_race]}};
  j["ball_law"] = law_json(c.ball_law);
  j["ball_approach_at_reference_m"] = c.ball_approach_at_reference;
  j["hertz_ball_approach_at_reference_m"] =
      c.hertz_approach[outer_race] + c.hertz_approach[inner_race];
  return j;
}

json point_contact_theory_json(const mechanics::BearingModel& bearing, const RunPlan& plan) {
  const auto& loads = bearing.ball_loads();
  const double Fr = std::hypot(plan.bearing.drive.load_x, plan.bearing.drive.load_y);
  const auto hertz = mechanics::bearing_hertz_contacts(plan.bearing);
  const double K = mechanics::series_hertz_stiffness(hertz[0].stiffness(), hertz[1].stiffness());
  const double Pd = plan.bearing.geometry.clearance;
  const auto t = mechanics::point_contact_theory(loads.psi, Fr, K, Pd);
  // The most loaded ball now, and its 3D Hertz approach (inner + outer) at its load.
  double q_top = 0.0;
  for (std::size_t b = 0; b < loads.outer_Q.size(); ++b)
    q_top = std::max(q_top, 0.5 * (loads.outer_Q[b] + loads.inner_Q[b]));
  const double top_approach = hertz[0].at_load(q_top).approach + hertz[1].at_load(q_top).approach;
  return {{"N", 1.5},
          {"ball_K", K},
          {"clearance_m", Pd},
          {"Qmax_N", t.Qmax},
          {"Q_N", in_order(balls_by_psi(loads.psi), t.Q)},
          {"epsilon", t.epsilon},
          {"loaded_balls", t.loaded_balls},
          {"radial_deflection_m", t.radial_deflection},
          {"top_ball_Q_N", q_top},
          {"top_ball_hertz_approach_m", top_approach},
          {"top_ball_hertz_deflection_m", top_approach + 0.5 * Pd}};
}

SpinSample relative_spin(const mechanics::BearingModel& bearing) {
  const auto spin = bearing.ball_spin();
  const auto& loads = bearing.ball_loads();
  const double w = bearing.mean_cage_speed();
  SpinSample s;
  s.most_loaded = std::numeric_limits<double>::quiet_NaN();
  double q_max = 0.0;
  for (std::size_t b = 0; b < spin.size(); ++b) {
    const double r = std::abs(spin[b] - w);
    s.all += r / double(spin.size());
    if (b < loads.outer_Q.size() && loads.outer_Q[b] > q_max) {
      q_max = loads.outer_Q[b];
      s.most_loaded = r;
    }
  }
  return s;
}

json measured_kinematics_json(double shaft_speed, int balls, double cage_speed,
                              double spin_most_loaded, double spin_all) {
  auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  const double f_cage = cage_speed / (2.0 * pi), f_shaft = shaft_speed / (2.0 * pi);
  return {{"ftf_measured_hz", number(f_cage)},
          {"bpfo_measured_hz", number(balls * f_cage)},
          {"bpfi_measured_hz", number(balls * (f_shaft - f_cage))},
          {"bsf_measured_hz", number(spin_most_loaded / (2.0 * pi))},
          {"bsf_all_balls_measured_hz", number(spin_all / (2.0 * pi))}};
}

}  // namespace bearingsim::app
