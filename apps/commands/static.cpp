#include "commands/static.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "mechanics/theory.hpp"
#include "output/json_file.hpp"
#include "run/build.hpp"
#include "run/provenance.hpp"
#include "run/setup.hpp"
#include "summary/ball_table.hpp"
#include "summary/physical_summary.hpp"

namespace bearingsim::app {

using nlohmann::json;

json run_static(const Scene& scene, const StaticOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Provenance provenance = provenance_now();
  RunPlan plan = plan_run(scene);
  RingPackings rings = make_ring_packings(plan);
  calibrate_ball_race_stiffness(plan, rings);
  const std::size_t particles = rings.outer.size() + rings.inner.size();
  BearingBuild build = make_bearing_model(plan, std::move(rings));
  const mechanics::BearingModel* bearing = build.model.get();
  const auto eq = build.solve_static();
  const auto& loads = bearing->ball_loads();
  const double Fr = std::hypot(plan.bearing.drive.load_x, plan.bearing.drive.load_y);
  const double pi = std::numbers::pi;

  const std::vector<int> order = balls_by_psi(loads.psi);
  const json psi = in_order(order, loads.psi, 180.0 / pi), Q = in_order(order, loads.outer_Q);
  double qmax = 0.0;
  int loaded = 0;
  const double N = plan.bearing.contact.exponent_used();
  const auto theory = mechanics::rigid_ring_theory(
      loads.psi, Fr, N, plan.bearing.geometry.clearance, bearing->shaft_deflection());
  const json Q_theory = in_order(order, theory.Q);
  for (int b : order) {
    qmax = std::max(qmax, loads.outer_Q[b]);
    if (loads.outer_Q[b] > 1e-3 * std::max(1.0, Fr)) ++loaded;
  }
  json summary;
  summary["status"] = eq.solver.converged ? "complete" : "failed";
  if (!eq.solver.converged)
    summary["error"] = "the static solve did not converge: " + eq.solver.message;
  summary["scene"] = {
      {"name", plan.name}, {"origin", scene.origin()}, {"overrides", scene.overrides()}};
  summary["method"] = "static equilibrium, " + eq.method;
  summary["elements"] = {{"balls", plan.bearing.geometry.balls},
                         {"ring_particles", particles},
                         {"total", std::size_t(2 * plan.bearing.geometry.balls + 1) + particles}};
  summary["load_distribution"] = {{"psi_deg", psi},
                                  {"Q_N", Q},
                                  {"Qmax_N", qmax},
                                  {"loaded_balls", loaded},
                                  {"shaft_deflection_m", bearing->shaft_deflection()}};
  summary["theory"] = {
      {"Qmax_N", theory.Qmax}, {"epsilon", theory.epsilon}, {"N", N}, {"Q_N", Q_theory}};
  summary["theory"]["point_contact"] = point_contact_theory_json(*bearing, plan);
  summary["ball_race_stiffness"] = ball_race_stiffness_json(plan);
  summary["solver"] = {{"converged", eq.solver.converged},
                       {"flag", eq.solver.message},
                       {"iterations", eq.solver.iterations},
                       {"residual_evaluations", eq.solver.residual_evaluations},
                       {"scaled_residual_norm", eq.solver.residual_norm},
                       {"unknowns", 2 + plan.bearing.geometry.balls}};
  for (const auto& [name, value] : eq.figures) summary["solver"][name] = value;
  if (const auto* fields = build.model->particle_fields()) {
    const mechanics::BondedBodyFacts facts = fields->bonded_facts();
    summary["elements"]["housing_particles"] = fields->part_size(mechanics::part_housing);
    summary["elastic"] = {
        {"bonds", facts.bonds},
        {"clamp_reaction_N", json::array({facts.clamp_reaction_x, facts.clamp_reaction_y})}};
  }
  summary["timing"] = {
      {"solve_s", eq.seconds},
      {"wall_s",
       std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count()}};
  summary["provenance"] = provenance_json(provenance);
  std::filesystem::create_directories(options.out_dir);
  output::write_json_atomically(options.out_dir / "summary.json", summary);
  return summary;
}

}  // namespace bearingsim::app
