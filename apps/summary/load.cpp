#include <algorithm>
#include <cmath>
#include <numbers>

#include "mechanics/contact/ball_race_law.hpp"
#include "mechanics/theory.hpp"
#include "run/setup.hpp"
#include "summary/ball_table.hpp"
#include "summary/sections.hpp"

namespace bearingsim::app {
namespace {

using nlohmann::json;
constexpr double pi = std::numbers::pi;

double loaded_threshold(double Fr) {
  return 1e-3 * std::max(1.0, std::abs(Fr));
}

// One instant of the load distribution, as the summary holds it.
json load_distribution_json(const mechanics::BearingModel& bearing, double t, double Fr) {
  const auto& loads = bearing.ball_loads();
  const std::vector<int> order = balls_by_psi(loads.psi);
  json balls = json::array(), contacts = json::array();
  double qmax = 0.0, psi_max = 0.0;
  int loaded = 0;
  for (int b : order) {
    balls.push_back(b);
    contacts.push_back(json::array({loads.inner_contacts[b], loads.outer_contacts[b]}));
    if (loads.outer_Q[b] > qmax) {
      qmax = loads.outer_Q[b];
      psi_max = loads.psi[b] * 180.0 / pi;
    }
    if (loads.outer_Q[b] > loaded_threshold(Fr)) ++loaded;
  }
  return {{"t_s", t},
          {"psi_deg", in_order(order, loads.psi, 180.0 / pi)},
          {"Q_N", in_order(order, loads.outer_Q)},
          {"Q_inner_N", in_order(order, loads.inner_Q)},
          {"ball", balls},
          {"Qmax_N", qmax},
          {"psi_at_Qmax_deg", psi_max},
          {"loaded_balls", loaded},
          {"micro_contacts_inner_outer", contacts}};
}

// The rigid-ring theory (Stribeck–Sjoväll, docs/model.md) at the model's shaft deflection.
json theory_json(const mechanics::BearingModel& bearing, const RunPlan& plan) {
  const auto& loads = bearing.ball_loads();
  const double Fr = std::hypot(plan.bearing.drive.load_x, plan.bearing.drive.load_y);
  const double N = plan.bearing.contact.exponent_used();
  const double Pd = plan.bearing.geometry.clearance;
  const double deflection = bearing.shaft_deflection();
  if (Pd > 0.0 && deflection <= 0.0)
    return {{"Qmax_N", nullptr}, {"epsilon", nullptr}, {"N", N}, {"note", "no deflection yet"}};
  const auto t = mechanics::rigid_ring_theory(loads.psi, Fr, N, Pd, deflection);
  return {{"Qmax_N", t.Qmax},
          {"epsilon", t.epsilon},
          {"N", N},
          {"Q_N", in_order(balls_by_psi(loads.psi), t.Q)},
          {"loaded_balls", t.loaded_balls},
          {"continuous_Qmax_N",
           Fr / (plan.bearing.geometry.balls * mechanics::radial_integral(t.epsilon, N))},
          {"radial_deflection_m", deflection}};
}

// The ball law these races give (measured apart from this run), and the rigid-ring theory
// for it: what the DEM's distribution should follow if only the law differs.
json effective_law_json(const mechanics::BearingModel& bearing, const RunPlan& plan, double Fr) {
  const double Fr_abs = std::max(1.0, Fr);
  const std::vector<double> loads = {0.05 * Fr_abs, 0.15 * Fr_abs, 0.5 * Fr_abs};
  const auto law = mechanics::measure_ball_race_law(plan.bearing, bearing.ring_packing(0),
                                                    bearing.ring_packing(1), loads, 8);
  const auto& ball_loads = bearing.ball_loads();
  const auto t =
      mechanics::rigid_ring_theory(ball_loads.psi, Fr, law.exponent,
                                   plan.bearing.geometry.clearance, bearing.shaft_deflection());
  return {{"N", law.exponent},
          {"K", law.stiffness},
          {"fit_rms_log", law.fit_rms},
          {"points", law.load.size()},
          {"Qmax_N", t.Qmax},
          {"epsilon", t.epsilon},
          {"Q_N", in_order(balls_by_psi(ball_loads.psi), t.Q)}};
}

}  // namespace

void LoadSummariser::on_frame(const FrameView& frame) {
  const auto& outer_Q = frame.model.ball_loads().outer_Q;
  times_.push_back(frame.t);
  qmax_.push_back(*std::max_element(outer_Q.begin(), outer_Q.end()));
  deflection_.push_back(frame.model.shaft_deflection());
  if (frame.snapshot) snapshots_.push_back(load_distribution_json(frame.model, frame.t, Fr_));
}

void LoadSummariser::write(const SummaryInputs& in, json& summary) {
  const double Fr = in.radial_load();
  summary["load_distribution"] = load_distribution_json(in.model, in.model.time(), Fr);
  summary["load_distribution_snapshots"] = snapshots_;
  // Qmax over the output frames once the load (and speed) ramps are done: what a study
  // compares, since an instant's Qmax moves as balls roll over particles.
  const double from = in.plan.electrical.statistics_from;
  RunningStats qmax, deflection;
  for (std::size_t i = 0; i < times_.size(); ++i)
    if (times_[i] >= from - 0.5 * in.plan.dt) {
      qmax.add(qmax_[i]);
      deflection.add(deflection_[i]);
    }
  if (qmax.count > 0)
    summary["load_statistics"] = {{"from_s", from},
                                  {"frames", qmax.count},
                                  {"Qmax_mean_N", qmax.mean()},
                                  {"Qmax_std_N", qmax.std_dev()},
                                  {"Qmax_min_N", qmax.min},
                                  {"Qmax_max_N", qmax.max},
                                  {"shaft_deflection_mean_m", deflection.mean()},
                                  {"shaft_deflection_std_m", deflection.std_dev()}};
  summary["load_distribution"]["shaft_deflection_m"] = in.model.shaft_deflection();
  summary["theory"] = theory_json(in.model, in.plan);
  if (in.plan.output.effective_law)
    summary["theory_effective_law"] = effective_law_json(in.model, in.plan, Fr);
}

}  // namespace bearingsim::app
