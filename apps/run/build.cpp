#include "run/build.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>

#include "electrics/backend.hpp"
#include "mechanics/bearing/elastic_bearing.hpp"
#include "mechanics/bearing/rigid_bearing.hpp"
#include "mechanics/statics/elastic_static_solver.hpp"

namespace bearingsim::app {
namespace {

std::unique_ptr<mechanics::Integrator> make_checked_integrator(const RunPlan& plan) {
  try {
    return mechanics::make_integrator(plan.integrator, plan.integrator_options);
  } catch (const std::invalid_argument& e) {
    throw SceneError(std::string("time.integrator: ") + e.what());
  }
}

// Making a packing takes seconds; reading one from the cache does not.
RingPackings packings_with_note(const RunPlan& plan, bool quiet) {
  const bool cached = std::filesystem::exists(
                          mechanics::packing_cache_file(plan.outer_packing, plan.packing_cache)) &&
                      std::filesystem::exists(
                          mechanics::packing_cache_file(plan.inner_packing, plan.packing_cache));
  if (!quiet && !cached)
    std::fprintf(stderr, "bearingsim: packing the rings (%d + %d particles; cached in %s)\n",
                 plan.outer_packing.particle_count, plan.inner_packing.particle_count,
                 plan.packing_cache.string().c_str());
  return make_ring_packings(plan);
}

nlohmann::json start_from_equilibrium(const BearingBuild& build) {
  const auto eq = build.solve_static();
  if (!eq.solver.converged)
    throw SceneError("time.initial_state = \"equilibrium\": the static solve did not converge (" +
                     eq.solver.message + ")");
  return {{"kind", "equilibrium"},
          {"solver_iterations", eq.solver.iterations},
          {"solve_s", eq.seconds}};
}

}  // namespace

BearingBuild make_bearing_model(const RunPlan& plan, RingPackings rings) {
  BearingBuild build;
  try {
    if (plan.elastic) {
      mechanics::ElasticBearingConfig config;
      config.base = plan.bearing;
      config.elastic = plan.elastic_settings;
      auto elastic = std::make_unique<mechanics::ElasticBearing>(config, rings.outer, rings.inner);
      mechanics::ElasticBearing* bearing = elastic.get();
      build.solve_static = [bearing] { return mechanics::solve_static_equilibrium(*bearing); };
      build.model = std::move(elastic);
      return build;
    }
    auto rigid = std::make_unique<mechanics::RigidBearing>(plan.bearing, std::move(rings.outer),
                                                           std::move(rings.inner));
    mechanics::RigidBearing* bearing = rigid.get();
    build.solve_static = [bearing] { return mechanics::solve_static_equilibrium(*bearing); };
    build.model = std::move(rigid);
    return build;
  } catch (const std::invalid_argument& e) {
    throw SceneError(std::string(plan.elastic ? "rings.mode = \"elastic\": " : "") + e.what());
  }
}

std::unique_ptr<coupling::BearingCircuit> make_bearing_circuit(
    const RunPlan& plan, const mechanics::BearingModel& model) {
  const auto& el = plan.electrical;
  std::unique_ptr<electrics::Backend> backend;
  try {
    backend = electrics::make_backend(el.backend);
  } catch (const std::exception& e) {
    throw SceneError(std::string("electrical.backend: ") + e.what());
  }
  // The races' 3D Hertz geometry, for the ball-level conduction law and the films.
  const auto& g = plan.bearing.geometry;
  const double modulus =
      coupling::reduced_modulus(plan.bearing.ball_material, plan.bearing.ring_material);
  const coupling::ContactGeometry inner_contact = coupling::race_contact_geometry(
      g.ball_radius, g.inner_race_radius, +1, g.inner_groove_conformity, modulus);
  const coupling::ContactGeometry outer_contact = coupling::race_contact_geometry(
      g.ball_radius, g.effective_outer_race_radius(), -1, g.outer_groove_conformity, modulus);
  coupling::ConductionParameters parameters{el.conductivity, g.ball_radius, el.spot_angle};
  parameters.ring_conductivity = el.ring_conductivity;
  parameters.inner_contact = inner_contact;
  parameters.outer_contact = outer_contact;
  parameters.film_resistance_area = el.film_resistance_area;
  coupling::SpotCalculator spots(g.ball_radius, plan.bearing.ball_material,
                                 plan.bearing.ring_material,
                                 model.ring_packing(mechanics::outer_race).radius,
                                 model.ring_packing(mechanics::inner_race).radius);
  auto law = coupling::make_conduction_law(el.model, parameters);
  if (!el.lubricated)
    return std::make_unique<coupling::BearingCircuit>(model.balls(), std::move(law),
                                                      std::move(backend), std::move(spots));
  coupling::FilmModel film{el.lubrication, inner_contact, outer_contact};
  return std::make_unique<coupling::BearingCircuit>(
      model.balls(), std::move(law), std::move(backend), std::move(spots), std::move(film));
}

RunParts build_run(RunPlan& plan, bool quiet) {
  RunParts parts;
  parts.integrator = make_checked_integrator(plan);
  if (!quiet)
    for (double t : plan.output.skipped_snapshots)
      std::fprintf(stderr, "bearingsim: output.snapshots: %g s lies past time.duration; skipped\n",
                   t);
  const auto pack_start = std::chrono::steady_clock::now();
  RingPackings rings = packings_with_note(plan, quiet);
  parts.packing_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - pack_start).count();
  const auto calibration_start = std::chrono::steady_clock::now();
  calibrate_ball_race_stiffness(plan, rings);  // contact.ball_race_stiffness = "hertz3d"
  parts.calibration_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - calibration_start).count();
  parts.defects = rings.defects;
  BearingBuild build = make_bearing_model(plan, std::move(rings));
  parts.model = std::move(build.model);
  try {
    parts.integrator->check(*parts.model);
  } catch (const std::invalid_argument& e) {
    throw SceneError(std::string("time.integrator: ") + e.what());
  }
  parts.dt_critical = parts.model->critical_time_step();
  if (parts.integrator->is_explicit() && plan.dt > parts.dt_critical) {
    std::ostringstream os;
    os << "time.dt: " << plan.dt << " s is above this scene's stable limit " << parts.dt_critical
       << " s (explicit scheme; the limit falls with the contact stiffness and "
          "contact.damping_ratio; lower time.dt)";
    throw SceneError(os.str());
  }
  parts.initial_state = {{"kind", "rest"}};
  if (plan.start_from_equilibrium) parts.initial_state = start_from_equilibrium(build);
  if (plan.electrical.enabled) parts.circuit = make_bearing_circuit(plan, *parts.model);
  return parts;
}

}  // namespace bearingsim::app
