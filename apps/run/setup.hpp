// From a scene to what the mechanics needs: every value checked once here, with errors
// that name the scene key.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coupling/bearing_circuit.hpp"
#include "coupling/lubrication.hpp"
#include "mechanics/bearing/elastic_bearing.hpp"
#include "mechanics/bearing/rigid_bearing.hpp"
#include "mechanics/contact/hertz_calibration.hpp"
#include "mechanics/integrators/integrator.hpp"
#include "mechanics/packing/packing.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {

// The plans hold no defaults of their own: plan_run fills every member from the scene, whose
// defaults are the key table's (apps/scene/scene.cpp) and nowhere else. Members start zeroed.
struct OutputPlan {
  double interval = 0.0;                  // [s]
  std::vector<double> snapshots;          // [s]
  std::vector<double> skipped_snapshots;  // [s] asked for, but past time.duration
  int flush_frames = 0;
  bool effective_law = false;
  double progress_interval = 0.0;  // [s] of wall time
  bool inner_ring_frames = false;  // rigid rings: the inner ring's world positions per frame
};

struct ElectricalPlan {
  bool enabled = false;
  std::string model, backend;
  double sample_rate = 0.0;           // [Hz]
  double conductivity = 0.0;          // [S/m] of the balls
  double ring_conductivity = 0.0;     // [S/m] of the rings (hertz_constriction)
  double film_resistance_area = 0.0;  // [Ω·m²] (hertz_constriction)
  double spot_angle = 0.0;            // [rad]
  int spectrum_peaks = 0;
  double statistics_from = 0.0;                   // [s], resolved (never negative)
  double netlists_from = 0.0, netlists_to = 0.0;  // [s]
  // lubrication.model = "film": the lubricated contacts (measurement frequency included).
  bool lubricated = false;
  coupling::LubricationSettings lubrication;
  coupling::BridgeSettings bridge;  // periods = 0: no bridge transient
  // drive.model = "inverter": a drive transient on the network at every drive_stride-th
  // sample (docs/model.md §14).
  bool drive = false;
  coupling::DriveSettings drive_settings;
  int drive_stride = 0;
  double drive_from = 0.0;  // [s], resolved (never negative)
};

// One [[defects]] entry, checked (docs/model.md §10.2).
struct DefectPlan {
  std::string kind;    // outer_race_spall, inner_race_spall, ball_spall, crack
  double angle = 0.0;  // [rad] as in the scene: ψ from the load direction
  double width = 0.0;  // [m]
  double depth = 0.0;  // [m]
  int ball = 0;        // ball_spall
  int race = 0;        // mechanics::RaceId: the race of a spall or crack
  double length = 0.0, below_surface = 0.0, orientation = 0.0;  // crack [m, m, rad]
};

struct RunPlan {
  std::string name, description;
  std::string bearing_name;
  mechanics::BearingConfig bearing;
  bool hertz3d_stiffness = false;  // contact.ball_race_stiffness = "hertz3d"
  // Set by calibrate_ball_race_stiffness once the packings exist (hertz3d only).
  std::optional<mechanics::HertzStiffnessCalibration> stiffness_calibration;
  // With elastic rings, outer_packing is the annulus of the outer ring and the housing
  // together (one bonded body).
  mechanics::PackingSpec outer_packing, inner_packing;
  bool elastic = false;  // rings.mode = "elastic"
  mechanics::ElasticSettings elastic_settings;
  int housing_particles_planned = 0;  // of outer_packing's count
  std::filesystem::path packing_cache;
  double dt = 0.0, duration = 0.0;
  std::string integrator;
  mechanics::IntegratorOptions integrator_options;
  bool stop_when_settled = false;
  bool start_from_equilibrium = false;
  double settle_tolerance = 0.0;
  OutputPlan output;
  ElectricalPlan electrical;
  std::vector<std::string> effects_on;  // what runs, for the summary
  std::vector<DefectPlan> defects;
};

// Reads the catalogue files (bearings, materials, lubricants) the scene leaves values to
// (with_catalogue_values); throws SceneError.
RunPlan plan_run(const Scene& scene);

// The packings of a plan, from the cache or generated (then cached).
// What make_ring_packings cut into the packings, by race (mechanics::outer_race,
// inner_race), for the output's defect marks (docs/output.md, "Defects").
struct AppliedDefects {
  std::array<std::vector<int>, 2> recessed;   // rigid rings: the particles a spall moved
  std::array<mechanics::Packing, 2> removed;  // elastic rings: those a spall removed, as built
};

struct RingPackings {
  mechanics::Packing outer, inner;
  AppliedDefects defects;
};
RingPackings make_ring_packings(const RunPlan& plan);

// contact.ball_race_stiffness = "hertz3d": measures these races' ball law and sets
// plan.bearing.ball_race_stiffness_scale and plan.stiffness_calibration from it (nothing for
// "paper"). The reference load is the top ball's of the N = 3/2 theory at the scene's load.
void calibrate_ball_race_stiffness(RunPlan& plan, const RingPackings& rings);

}  // namespace bearingsim::app
