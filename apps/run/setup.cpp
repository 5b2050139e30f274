#include "run/setup.hpp"

#include "mechanics/packing/race_defects.hpp"
#include "scene/catalogue.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "mechanics/contact/contact_law.hpp"
#include "mechanics/theory.hpp"

namespace bearingsim::app {
namespace {

constexpr double pi = std::numbers::pi;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The material a scene's materials.PART names, its values resolved into the scene (each
// checked against its key's limits).
mechanics::Material read_material(const Scene& scene, const std::string& key) {
  mechanics::Material m;
  m.name = scene.string(key);
  m.youngs_modulus = scene.number(key + "_youngs_modulus");
  m.poisson_ratio = scene.number(key + "_poisson_ratio");
  m.density = scene.number(key + "_density");
  m.conductivity = scene.number(key + "_conductivity");
  return m;
}

void require(bool ok, const std::string& key, const std::string& problem, double value) {
  if (!ok) throw SceneError(key + ": " + problem + " (got " + num(value) + ")");
}

// An integer key, narrowed to int: the key table's limits (checked when the scene was read)
// keep it within int, so 2^32 + 9 balls are refused there, never become 9.
int int_key(const Scene& scene, const std::string& key) {
  return int(scene.integer(key));
}

// drive.model = "inverter": the inverter, the motor's capacitances and the films' breakdown
// (docs/model.md §14). A drive needs the lubricated films of an electrical run.
void read_drive(const Scene& scene, ElectricalPlan& el) {
  el.drive = scene.string("drive.model") == "inverter";
  if (!el.drive) return;
  require(el.enabled, "drive.model", "needs effects.electrical = true", 0.0);
  if (!el.lubricated)
    throw SceneError(
        "drive.model: an inverter drive needs lubricated contacts (lubrication.model = \"film\"): "
        "a dry bearing has no film to charge");
  // Every constant bound (positive, >= 0, [0, 1]) is the key table's and was checked when the
  // scene was read; only the bounds that tie keys together are checked here.
  coupling::DriveSettings& d = el.drive_settings;
  d.inverter.dc_link_voltage = scene.number("drive.dc_link_voltage");
  d.inverter.switching_frequency = scene.number("drive.switching_frequency");
  d.inverter.rise_time = scene.number("drive.rise_time");
  require(d.inverter.rise_time < 0.5 / d.inverter.switching_frequency, "drive.rise_time",
          "must be shorter than half a switching period 1/(2·drive.switching_frequency)",
          d.inverter.rise_time);
  d.inverter.modulation_index = scene.number("drive.modulation_index");
  d.inverter.output_frequency = scene.number("drive.output_frequency");
  d.periods = int_key(scene, "drive.periods");
  d.points_per_period = int_key(scene, "drive.points_per_period");
  el.drive_stride = int_key(scene, "drive.sample_stride");
  el.drive_from = scene.number("drive.from");
  if (el.drive_from < 0.0) el.drive_from = el.statistics_from;
  d.motor.winding_rotor = scene.number("motor.winding_rotor_capacitance");
  d.motor.winding_frame = scene.number("motor.winding_frame_capacitance");
  d.motor.rotor_frame = scene.number("motor.rotor_frame_capacitance");
  d.motor.bearings = int_key(scene, "motor.bearings");
  d.breakdown_field = scene.number("lubrication.breakdown_field");
  d.threshold_floor = scene.number("lubrication.threshold_floor");
  d.arc_voltage = scene.number("lubrication.arc_voltage");
  d.arc_resistance = scene.number("lubrication.arc_resistance");
  d.extinction_current = scene.number("lubrication.extinction_current");
  d.harmful_current_density = scene.number("lubrication.harmful_current_density");
  d.recovery_time = scene.number("lubrication.recovery_time");
  d.inherit_charge = scene.boolean("drive.inherit_charge");
  // The arc must go out below any threshold it could strike at: with a floor, every
  // threshold is at least the floor (a film's own E_bd·h_min is checked by the solver).
  const double extinction = d.arc_voltage + d.arc_resistance * d.extinction_current;
  if (d.threshold_floor > 0.0)
    require(extinction < d.threshold_floor, "lubrication.threshold_floor",
            "must be above the arc's extinction voltage lubrication.arc_voltage + "
            "lubrication.arc_resistance·lubrication.extinction_current",
            d.threshold_floor);
}

// The lubricant (catalogue values, overridden key by key) and the film's settings.
void read_lubrication(const Scene& scene, coupling::LubricationSettings& s) {
  const std::string name = scene.string("lubrication.lubricant");
  auto value = [&](const std::string& field) { return scene.number("lubrication." + field); };
  s.lubricant.name = name;
  s.lubricant.viscosity = value("viscosity");
  s.lubricant.pressure_viscosity = value("pressure_viscosity");
  s.lubricant.relative_permittivity = value("relative_permittivity");
  s.lubricant.resistivity = value("resistivity");
  s.ball_roughness = scene.number("lubrication.ball_roughness");
  s.inner_race_roughness = scene.number("lubrication.inner_race_roughness");
  s.outer_race_roughness = scene.number("lubrication.outer_race_roughness");
  s.outer_zone = scene.string("lubrication.outer_zone") == "factor" ? coupling::OuterZone::factor
                                                                    : coupling::OuterZone::gap;
  s.meniscus_gap = scene.number("lubrication.meniscus_gap");
  s.outer_zone_factor = scene.number("lubrication.outer_zone_factor");
  s.thresholds.boundary_below = scene.number("lubrication.boundary_lambda");
  s.thresholds.full_film_above = scene.number("lubrication.full_film_lambda");
  require(s.thresholds.full_film_above > s.thresholds.boundary_below,
          "lubrication.full_film_lambda", "must be above lubrication.boundary_lambda",
          s.thresholds.full_film_above);
  s.measurement_frequency = scene.number("electrical.measurement_frequency");
}

// Unbalance, sine and table loads (docs/model.md §10.1).
void read_abnormal_loads(const Scene& scene, mechanics::Drive& d) {
  d.unbalance = scene.number("load.unbalance");
  d.unbalance_phase = scene.number("load.unbalance_angle") * pi / 180.0;
  d.sine_y = scene.number("load.sine_Fr");
  d.sine_x = scene.number("load.sine_Fx");
  d.sine_frequency = scene.number("load.sine_frequency");
  const std::vector<double> table = scene.number_list("load.table");
  require(table.size() % 3 == 0, "load.table", "must hold triples (t, Fr, Fx): its length",
          double(table.size()));
  d.table.clear();
  for (std::size_t i = 0; i < table.size(); i += 3) {
    require(d.table.empty() || table[i] > d.table.back().t, "load.table",
            "times must increase, at entry", double(i / 3));
    d.table.push_back({table[i], table[i + 2], table[i + 1]});
  }
}

// A crack's segment in the world frame at t = 0 (docs/model.md §10.3): its centre at ψ from
// the load direction, below_surface into the ring from its race, turned orientation from
// the race's tangent.
mechanics::BondCut crack_cut(const DefectPlan& d, const RunPlan& plan) {
  const mechanics::BearingGeometry& g = plan.bearing.geometry;
  const bool outer = d.race == mechanics::outer_race;
  const double race = outer ? g.effective_outer_race_radius() : g.inner_race_radius;
  const double r = outer ? race + d.below_surface : race - d.below_surface;
  const double psi = plan.bearing.drive.load_direction() + d.angle;
  const double cx = r * std::cos(psi), cy = r * std::sin(psi);
  const double along = psi + 0.5 * pi + d.orientation;  // the tangent, turned
  const double hx = 0.5 * d.length * std::cos(along), hy = 0.5 * d.length * std::sin(along);
  return {cx - hx, cy - hy, cx + hx, cy + hy};
}

// The [[defects]] entries, each checked against the bearing it is cut into (the key
// table has checked each value on its own).
std::vector<DefectPlan> read_defects(const Scene& scene, const RunPlan& plan) {
  const mechanics::BearingGeometry& g = plan.bearing.geometry;
  std::vector<DefectPlan> out;
  for (const SceneTable& entry : scene.defects()) {
    const std::string at = entry.where() + ".";
    DefectPlan d;
    d.kind = entry.string("kind");
    d.angle = entry.number("angle_deg") * pi / 180.0;
    d.width = entry.number("width_m");
    d.depth = entry.number("depth_m");
    if (d.kind == "crack") {
      d.race = entry.string("race") == "inner" ? mechanics::inner_race : mechanics::outer_race;
      d.length = entry.number("length_m");
      d.below_surface = entry.number("below_surface_m");
      d.orientation = entry.number("orientation_deg") * pi / 180.0;
      const double thickness =
          d.race == mechanics::inner_race ? g.inner_ring_thickness : g.outer_ring_thickness;
      require(plan.elastic, at + "kind",
              "crack needs rings.mode = \"elastic\" (rigid rings have no bonds to break)", 0.0);
      const double reach = 0.5 * d.length * std::abs(std::sin(d.orientation));
      require(d.below_surface - reach >= 0.0 && d.below_surface + reach <= thickness,
              at + "below_surface_m",
              "puts the crack outside its ring (ring thickness " + num(thickness) + " m)",
              d.below_surface);
      out.push_back(d);
      continue;
    }
    if (d.kind == "ball_spall") {
      d.ball = int(entry.integer("ball"));
      require(d.ball < g.balls, at + "ball",
              "is not a ball of this bearing (0.." + std::to_string(g.balls - 1) + ")", d.ball);
      require(d.width < 2.0 * pi * g.ball_radius, at + "width_m",
              "must be below the ball's circumference " + num(2.0 * pi * g.ball_radius) + " m",
              d.width);
      require(d.depth < g.ball_radius, at + "depth_m", "must be below the ball radius", d.depth);
      for (const DefectPlan& earlier : out)
        require(earlier.kind != "ball_spall" || earlier.ball != d.ball, at + "ball",
                "already has a spall (one per ball)", d.ball);
      out.push_back(d);
      continue;
    }
    d.race = d.kind == "inner_race_spall" ? mechanics::inner_race : mechanics::outer_race;
    const double R =
        d.race == mechanics::inner_race ? g.inner_race_radius : g.effective_outer_race_radius();
    const double thickness =
        d.race == mechanics::inner_race ? g.inner_ring_thickness : g.outer_ring_thickness;
    require(d.width < 2.0 * pi * R, at + "width_m",
            "must be below the race's circumference " + num(2.0 * pi * R) + " m", d.width);
    require(d.depth < thickness, at + "depth_m",
            "must be below the ring's thickness " + num(thickness) + " m", d.depth);
    out.push_back(d);
  }
  return out;
}

// What the contact law can carry: the watchdog stops a ball that sinks deeper than three
// mean particle radii into a race (the layer searched). Even shared by ten particle contacts
// per ball on every ball at once, a larger load cannot be carried; such a run would only end
// in the watchdog, or in positions of 1e94 m. The load is the largest it gets: the static
// load (or the table's largest), the sine's amplitude and the unbalance's m·e·ω² added.
void check_load_capacity(const RunPlan& plan, double mean_radius) {
  const mechanics::BearingGeometry& g = plan.bearing.geometry;
  const mechanics::ContactSettings& c = plan.bearing.contact;
  const mechanics::Drive& d = plan.bearing.drive;
  const double k = mechanics::linear_normal_stiffness(
      mechanics::pair_modulus(plan.bearing.ball_material.youngs_modulus,
                              plan.bearing.ring_material.youngs_modulus),
      g.ball_radius, mean_radius);
  const double depth = 3.0 * mean_radius;
  const double per_contact =
      c.law == mechanics::ContactLawKind::linear
          ? k * depth
          : k * c.reference_overlap * std::pow(depth / c.reference_overlap, c.exponent);
  const double capacity = 10.0 * double(g.balls) * per_contact;
  double base = std::hypot(d.load_x, d.load_y);
  std::string key = std::abs(d.load_x) > std::abs(d.load_y) ? "load.Fx" : "load.Fr";
  if (!d.table.empty()) {
    base = 0.0;
    key = "load.table";
    for (const auto& p : d.table) base = std::max(base, std::hypot(p.x, p.y));
  }
  const double sine = std::hypot(d.sine_x, d.sine_y);
  const double unbalance = d.unbalance * d.speed * d.speed;
  if (sine > base && sine >= unbalance)
    key = std::abs(d.sine_x) > std::abs(d.sine_y) ? "load.sine_Fx" : "load.sine_Fr";
  if (unbalance > base && unbalance > sine) key = "load.unbalance";
  const double load = base + sine + unbalance;
  if (!(load <= capacity))
    throw SceneError(key + ": a load of " + num(load) +
                     " N is beyond what the contact law can carry (about " + num(capacity) +
                     " N with this contact stiffness (contact.*, materials.ball_youngs_modulus, "
                     "materials.rings_youngs_modulus): the balls would sink deeper than the "
                     "races' particle layer)");
}

// The lengths of a bearing against its ball (its radius from a tenth of a millimetre to a
// metre, the key's limits), the rest within the proportions of real deep-groove bearings
// (docs/model.md §12). Outside them the scene is no bearing: a ring thinner than a tenth of the
// ball, a race gap wider than the ball by half its radius, a cage element smaller than a twentieth
// of it; each would otherwise surface later as a packing, a time-step or a NaN error naming no key.
void check_geometry_proportions(const mechanics::BearingGeometry& g) {
  // Bounds hold to a part in 10^9: 0.015551 + 2·0.003969 is 0.023489 in decimal, not in binary.
  auto within = [](double value, double lo, double hi, const std::string& field,
                   const std::string& bounds) {
    const double slack = 1e-9 * std::abs(hi);
    require(std::isfinite(value) && value >= lo - slack && value <= hi + slack, "bearing." + field,
            "must be in " + bounds + " = [" + num(lo) + ", " + num(hi) + "] m", value);
  };
  // The ball radius itself is within the key's limits [0.1 mm, 1 m].
  const double rb = g.ball_radius;
  within(g.cage_radius, 0.05 * rb, rb, "cage_radius", "[0.05, 1]·ball_radius");
  within(g.inner_race_radius, rb, 1000.0 * rb, "inner_race_radius", "[1, 1000]·ball_radius");
  within(g.outer_race_radius, g.inner_race_radius + 2.0 * rb, g.inner_race_radius + 2.5 * rb,
         "outer_race_radius", "inner_race_radius + [2, 2.5]·ball_radius");
  within(g.inner_ring_thickness, 0.1 * rb, 20.0 * rb, "inner_ring_thickness",
         "[0.1, 20]·ball_radius");
  within(g.outer_ring_thickness, 0.1 * rb, 20.0 * rb, "outer_ring_thickness",
         "[0.1, 20]·ball_radius");
  within(g.depth, 0.01 * rb, 100.0 * rb, "depth", "[0.01, 100]·ball_radius");
  require(std::isfinite(g.clearance) && g.clearance >= 0.0 && g.clearance <= 0.5 * rb,
          "bearing.clearance", "must be in [0, 0.5]·ball_radius = [0, " + num(0.5 * rb) + "] m",
          g.clearance);
}

// --- bearing: catalogue values, overridden key by key, and the materials --------------
void read_bearing(const Scene& scene, RunPlan& plan) {
  plan.bearing_name = scene.string("bearing.name");
  mechanics::BearingGeometry& g = plan.bearing.geometry;
  g.balls = int_key(scene, "bearing.balls");
  g.ball_radius = scene.number("bearing.ball_radius");
  g.cage_radius = scene.number("bearing.cage_radius");
  g.inner_race_radius = scene.number("bearing.inner_race_radius");
  g.outer_race_radius = scene.number("bearing.outer_race_radius");
  g.inner_ring_thickness = scene.number("bearing.inner_ring_thickness");
  g.outer_ring_thickness = scene.number("bearing.outer_ring_thickness");
  g.depth = scene.number("bearing.depth");
  g.clearance = scene.number("bearing.clearance");
  check_geometry_proportions(g);
  g.inner_groove_conformity = scene.number("bearing.inner_groove_conformity");
  g.outer_groove_conformity = scene.number("bearing.outer_groove_conformity");
  try {
    g.validate();
  } catch (const std::invalid_argument& e) {
    throw SceneError(std::string("bearing.") + e.what());
  }
  // Any finite angle is reduced to (-180, 180] before it becomes radians (1e308 degrees
  // would otherwise turn into a NaN position).
  plan.bearing.ball_phase = std::remainder(scene.number("bearing.ball_phase"), 360.0) * pi / 180.0;

  plan.bearing.ball_material = read_material(scene, "materials.ball");
  plan.bearing.ring_material = read_material(scene, "materials.rings");
  plan.bearing.cage_material = read_material(scene, "materials.cage");
}

// What the ring section decides that later sections need.
struct RingAreas {
  long long particles = 0;
  double outer_area = 0.0, inner_area = 0.0;  // [m²] of the two rings
  int outer_count = 0;                        // particles of the outer ring
  double mean_radius = 0.0;                   // [m] of a ring particle
};

// --- rings: two annuli filled by the packing generator --------------------------------
RingAreas read_rings(const Scene& scene, RunPlan& plan) {
  const mechanics::BearingGeometry& g = plan.bearing.geometry;
  RingAreas a;
  a.particles = scene.integer("rings.particles");
  const double p = scene.number("rings.polydispersity");
  const double fraction = scene.number("rings.packing_fraction");
  const long long seed = scene.integer("rings.seed");
  const double Ro = g.effective_outer_race_radius(), Ri = g.inner_race_radius;
  a.outer_area = pi * ((Ro + g.outer_ring_thickness) * (Ro + g.outer_ring_thickness) - Ro * Ro);
  a.inner_area = pi * (Ri * Ri - (Ri - g.inner_ring_thickness) * (Ri - g.inner_ring_thickness));
  a.outer_count =
      int(std::llround(double(a.particles) * a.outer_area / (a.outer_area + a.inner_area)));
  for (auto* spec : {&plan.outer_packing, &plan.inner_packing}) {
    spec->polydispersity = p;
    spec->target_fraction = fraction;
    spec->seed = std::uint64_t(seed);
    spec->region.shape = mechanics::PackingRegion::Shape::annulus;
  }
  plan.outer_packing.region.inner_radius = Ro;
  plan.outer_packing.region.outer_radius = Ro + g.outer_ring_thickness;
  plan.outer_packing.particle_count = a.outer_count;
  plan.inner_packing.region.inner_radius = Ri - g.inner_ring_thickness;
  plan.inner_packing.region.outer_radius = Ri;
  plan.inner_packing.particle_count = int(a.particles) - a.outer_count;
  plan.inner_packing.seed = std::uint64_t(seed) + 1;  // the two rings differ
  const std::string cache = scene.string("rings.cache_dir");
  plan.packing_cache =
      cache.empty() ? mechanics::default_packing_cache_dir() : std::filesystem::path(cache);
  // Particles must stay small against the ball, or a race is no longer a surface.
  a.mean_radius = std::sqrt(fraction * (a.outer_area + a.inner_area) /
                            (pi * double(a.particles) * (1 + p * p / 3)));
  // Both messages name the geometry that sets the ring area, since a smaller ball or a
  // thinner ring is as likely the cause as a low count.
  require(a.mean_radius < 0.25 * g.ball_radius, "rings.particles",
          "too few for this bearing: the mean ring particle radius " + num(a.mean_radius) +
              " m (from the ring areas of inner_race_radius, outer_race_radius, "
              "inner_ring_thickness, outer_ring_thickness) must be below a quarter of "
              "ball_radius = " +
              num(g.ball_radius) + " m",
          double(a.particles));
  require(a.mean_radius < 0.2 * std::min(g.inner_ring_thickness, g.outer_ring_thickness),
          "rings.particles",
          "too few: a ring must be at least five particles thick (inner_ring_thickness = " +
              num(g.inner_ring_thickness) +
              " m, outer_ring_thickness = " + num(g.outer_ring_thickness) +
              " m, mean particle radius " + num(a.mean_radius) + " m)",
          double(a.particles));
  return a;
}

// --- elastic rings and housing (docs/model.md §3.4) -----------------------------------
void read_elastic(const Scene& scene, RunPlan& plan, const RingAreas& a) {
  const mechanics::BearingGeometry& g = plan.bearing.geometry;
  plan.elastic = scene.string("rings.mode") == "elastic";
  mechanics::ElasticSettings& el = plan.elastic_settings;
  el.bond_youngs_modulus = scene.number("rings.bond_youngs_modulus");
  el.bond_radius_ratio = scene.number("rings.bond_radius_ratio");
  el.bond_tolerance = scene.number("rings.bond_tolerance");
  el.bond_damping_ratio = scene.number("rings.bond_damping_ratio");
  el.global_damping = scene.number("rings.global_damping");
  el.threads = int_key(scene, "rings.threads");
  el.housing_thickness = scene.number("housing.thickness");
  el.clamp_centres.clear();
  for (double c : scene.number_list("housing.clamp_centres"))
    el.clamp_centres.push_back(std::remainder(c, 360.0) * pi / 180.0);
  const double half_width = scene.number("housing.clamp_half_width");
  el.clamp_half_width = half_width * pi / 180.0;
  el.stress = scene.boolean("effects.stress");
  if (!plan.elastic) {
    if (el.stress)
      throw SceneError(
          "effects.stress: the particle stress needs rings.mode = \"elastic\" (rigid rings "
          "do not deform)");
    return;
  }
  require(!el.clamp_centres.empty() || half_width >= 180.0, "housing.clamp_centres",
          "needs at least one clamp (or housing.clamp_half_width = 180)", 0.0);
  if (el.clamp_centres.empty()) el.clamp_centres.push_back(0.0);
  // One annulus from the outer race to the housing's outside, at the rings' density.
  const double Ro = g.effective_outer_race_radius();
  const double R1 = Ro + g.outer_ring_thickness + el.housing_thickness;
  const double outer_body_area = pi * (R1 * R1 - Ro * Ro);
  const double density = double(a.particles) / (a.outer_area + a.inner_area);
  const int outer_body_count = int(std::llround(density * outer_body_area));
  plan.housing_particles_planned = outer_body_count - a.outer_count;
  plan.outer_packing.region.outer_radius = R1;
  plan.outer_packing.particle_count = outer_body_count;
  require(el.housing_thickness == 0.0 || el.housing_thickness >= 2.0 * a.mean_radius,
          "housing.thickness",
          "must be 0 or at least one particle diameter (" + num(2.0 * a.mean_radius) + " m)",
          el.housing_thickness);
}

// --- contact law ------------------------------------------------------------------------
void read_contact(const Scene& scene, RunPlan& plan) {
  mechanics::ContactSettings& c = plan.bearing.contact;
  c.law = scene.string("contact.law") == "power" ? mechanics::ContactLawKind::power
                                                 : mechanics::ContactLawKind::linear;
  c.exponent = scene.number("contact.exponent");
  c.reference_overlap = scene.number("contact.reference_overlap");
  c.friction = scene.number("contact.friction");
  // Above a few times critical the damper alone sets the explicit step limit (≈ 1/(ζω)):
  // the key's limit [0, 5].
  c.damping_ratio = scene.number("contact.damping_ratio");
  c.normal_damping = scene.string("contact.normal_damping") == "ball_approach"
                         ? mechanics::NormalDamping::ball_approach
                         : mechanics::NormalDamping::micro_contact;
  plan.hertz3d_stiffness = scene.string("contact.ball_race_stiffness") == "hertz3d";
  plan.bearing.neighbour_skin = scene.number("contact.neighbour_skin");
  // A skin beyond a quarter ball puts whole races into every ball's list.
  const double rb = plan.bearing.geometry.ball_radius;
  require(plan.bearing.neighbour_skin <= 0.25 * rb, "contact.neighbour_skin",
          "must be in [0, 0.25]·ball_radius = [0, " + num(0.25 * rb) + "] m",
          plan.bearing.neighbour_skin);
}

// --- load and speed ---------------------------------------------------------------------
void read_drive(const Scene& scene, RunPlan& plan) {
  mechanics::Drive& d = plan.bearing.drive;
  d.load_y = scene.number("load.Fr");
  d.load_x = scene.number("load.Fx");
  d.load_ramp = scene.number("load.ramp");
  d.speed = scene.number("shaft.speed");
  d.speed_start = scene.number("shaft.ramp_start");
  d.speed_ramp = scene.number("shaft.ramp");
  plan.bearing.shaft_extra_mass = scene.number("shaft.extra_mass");
  read_abnormal_loads(scene, d);
}

// --- time -------------------------------------------------------------------------------
void read_time(const Scene& scene, RunPlan& plan) {
  plan.dt = scene.number("time.dt");
  plan.duration = scene.number("time.duration");
  plan.integrator = scene.string("time.integrator");
  auto& cvode = plan.integrator_options.cvode;
  cvode.method = scene.string("time.cvode_method");
  cvode.relative_tolerance = scene.number("time.cvode_rtol");
  cvode.absolute_tolerance = scene.number("time.cvode_atol");
  cvode.max_step = scene.number("time.cvode_max_step");
  cvode.spring_absolute_tolerance = scene.number("time.cvode_spring_atol");
  plan.stop_when_settled = scene.boolean("time.stop_when_settled");
  plan.start_from_equilibrium = scene.string("time.initial_state") == "equilibrium";
  if (plan.start_from_equilibrium) plan.bearing.drive.load_ramp = 0.0;  // full load from t = 0
  plan.settle_tolerance = scene.number("time.settle_tolerance");
  require(plan.duration / plan.dt < 1e11, "time.dt",
          "gives more than 1e11 steps over time.duration = " + num(plan.duration) + " s", plan.dt);
}

// --- effects ----------------------------------------------------------------------------
void read_effects(const Scene& scene, RunPlan& plan) {
  mechanics::Effects& e = plan.bearing.effects;
  e.friction = scene.boolean("effects.friction");
  e.damping = scene.boolean("effects.damping");
  e.gravity = scene.boolean("effects.gravity");
  e.record_micro_contacts = scene.boolean("effects.micro_contacts");
  e.cage = scene.boolean("effects.cage");
  e.centrifugal = scene.boolean("effects.centrifugal");
  plan.bearing.drive.gravity = scene.number("effects.gravity_acceleration");
  plan.effects_on.push_back("contacts");
  if (e.cage) plan.effects_on.push_back("cage");
  if (e.centrifugal) plan.effects_on.push_back("centrifugal");
  if (e.friction) plan.effects_on.push_back("friction");
  if (e.damping) plan.effects_on.push_back("damping");
  if (e.gravity) plan.effects_on.push_back("gravity");
  if (e.record_micro_contacts) plan.effects_on.push_back("micro_contacts");
  if (plan.elastic_settings.stress) plan.effects_on.push_back("stress");
}

// --- electrical coupling ----------------------------------------------------------------
void read_electrical(const Scene& scene, RunPlan& plan) {
  const mechanics::Drive& d = plan.bearing.drive;
  ElectricalPlan& el = plan.electrical;
  el.enabled = scene.boolean("effects.electrical");
  el.model = scene.string("electrical.model");
  el.backend = scene.string("electrical.backend");
  el.sample_rate = scene.number("electrical.sample_rate");
  el.conductivity = scene.number("electrical.conductivity");
  el.ring_conductivity =
      el.conductivity == 0.0 ? plan.bearing.ring_material.conductivity : el.conductivity;
  if (el.conductivity == 0.0) el.conductivity = plan.bearing.ball_material.conductivity;
  el.film_resistance_area = scene.number("electrical.film_resistance_area");
  el.spot_angle = std::remainder(scene.number("electrical.spot_angle"), 360.0) * pi / 180.0;
  el.spectrum_peaks = int_key(scene, "electrical.spectrum_peaks");
  el.statistics_from = scene.number("electrical.statistics_from");
  if (el.statistics_from < 0.0)
    el.statistics_from =
        d.speed == 0.0 ? d.load_ramp : std::max(d.load_ramp, d.speed_start + d.speed_ramp);
  el.netlists_from = scene.number("electrical.netlists_from");
  el.netlists_to = scene.number("electrical.netlists_to");
  // electrical.conductivity = 0 means the materials' own: a refusal names the key it came from.
  const bool from_materials = scene.number("electrical.conductivity") == 0.0;
  require(el.conductivity > 0.0,
          from_materials ? "materials.ball_conductivity" : "electrical.conductivity",
          "must be positive (the ball material does not conduct)", el.conductivity);
  if (el.model == "hertz_constriction")
    require(el.ring_conductivity > 0.0,
            from_materials ? "materials.rings_conductivity" : "electrical.conductivity",
            "must be positive for electrical.model = \"hertz_constriction\" (the rings must "
            "conduct)",
            el.ring_conductivity);
  require(std::cos(el.spot_angle) < 1.0 - 1e-12, "electrical.spot_angle",
          "must not be 0 (the spots would coincide)", scene.number("electrical.spot_angle"));
  el.bridge.periods = int_key(scene, "electrical.bridge_periods");
  el.bridge.resistance = scene.number("electrical.bridge_resistance");
  el.bridge.amplitude = scene.number("electrical.bridge_amplitude");
  el.bridge.frequency = scene.number("electrical.measurement_frequency");
  el.bridge.points_per_period = 100;
  el.lubricated = scene.string("lubrication.model") == "film";
  if (el.lubricated) read_lubrication(scene, el.lubrication);
  read_drive(scene, el);
  if (el.enabled) {
    plan.effects_on.push_back("electrical");
    require(1.0 / el.sample_rate >= plan.dt, "electrical.sample_rate",
            "is faster than the mechanical step 1/time.dt", el.sample_rate);
  }
}

// --- output -----------------------------------------------------------------------------
void read_output(const Scene& scene, RunPlan& plan) {
  plan.output.interval = scene.number("output.interval");
  plan.output.flush_frames = int_key(scene, "output.flush_frames");
  plan.output.effective_law = scene.boolean("output.effective_law");
  plan.output.progress_interval = scene.number("output.progress_interval");
  plan.output.inner_ring_frames = scene.boolean("output.inner_ring_frames");
  // A snapshot past the end cannot be taken: it is dropped, so that a shorter
  // --set time.duration (or `netlist --at`) does not need the list edited too. It is said so
  // only where the user chose the snapshots against the duration: the list given with --set,
  // or a scene whose own duration cuts its own list.
  auto overridden = [&](const std::string& key) {
    for (const std::string& o : scene.overrides()) {
      const std::string name = o.substr(0, o.find('='));
      const auto first = name.find_first_not_of(" \t"), last = name.find_last_not_of(" \t");
      if (first != std::string::npos && name.substr(first, last - first + 1) == key) return true;
    }
    return false;
  };
  const bool say_skipped = overridden("output.snapshots") || !overridden("time.duration");
  for (double t : scene.number_list("output.snapshots")) {
    if (t <= plan.duration * (1.0 + 1e-12))
      plan.output.snapshots.push_back(t);
    else if (say_skipped)
      plan.output.skipped_snapshots.push_back(t);
  }
}

}  // namespace

// Each section reads its keys (the key table has checked each value against its limits)
// and checks what relates them to the rest of the scene.
RunPlan plan_run(const Scene& given) {
  // The catalogues' values first: from here on every value is the scene's.
  const Scene scene = with_catalogue_values(given);
  RunPlan plan;
  plan.name = scene.string("scene.name");
  plan.description = scene.string("scene.description");
  read_bearing(scene, plan);
  const RingAreas rings = read_rings(scene, plan);
  read_elastic(scene, plan, rings);
  read_contact(scene, plan);
  read_drive(scene, plan);
  check_load_capacity(plan, rings.mean_radius);
  read_time(scene, plan);
  read_effects(scene, plan);
  read_electrical(scene, plan);
  read_output(scene, plan);
  plan.defects = read_defects(scene, plan);
  // Ball spalls are the model's (they turn with their ball); race spalls are cut into the
  // packings (make_ring_packings).
  for (const DefectPlan& d : plan.defects) {
    if (d.kind == "ball_spall")
      plan.bearing.ball_spalls.push_back({d.ball, d.angle, d.width, d.depth});
    if (d.kind == "crack") plan.elastic_settings.cracks.push_back(crack_cut(d, plan));
  }
  return plan;
}

RingPackings make_ring_packings(const RunPlan& plan) {
  RingPackings rings;
  rings.outer = mechanics::load_or_generate_packing(plan.outer_packing, plan.packing_cache);
  rings.inner = mechanics::load_or_generate_packing(plan.inner_packing, plan.packing_cache);
  // Race spalls are cut into the packings here, before the model is built: the run then
  // costs what it costs without them.
  const mechanics::BearingGeometry& g = plan.bearing.geometry;
  const double load_dir = plan.bearing.drive.load_direction();
  for (const DefectPlan& d : plan.defects) {
    if (d.kind != "outer_race_spall" && d.kind != "inner_race_spall") continue;
    const bool outer = d.race == mechanics::outer_race;
    mechanics::Packing& ring = outer ? rings.outer : rings.inner;
    const double R = outer ? g.effective_outer_race_radius() : g.inner_race_radius;
    // ψ from the load direction; the inner ring's frame is the world's at t = 0.
    const mechanics::RaceSpall spall{load_dir + d.angle, d.width, d.depth};
    if (plan.elastic) {
      mechanics::remove_race_spall(ring, R, outer, spall, &rings.defects.removed[d.race]);
    } else {
      const std::vector<int> moved = mechanics::recess_race_spall(ring, R, outer, spall);
      auto& recessed = rings.defects.recessed[d.race];
      recessed.insert(recessed.end(), moved.begin(), moved.end());
    }
  }
  return rings;
}

void calibrate_ball_race_stiffness(RunPlan& plan, const RingPackings& rings) {
  if (!plan.hertz3d_stiffness) return;
  const mechanics::Drive& drive = plan.bearing.drive;
  const double Fr = std::hypot(drive.load_x, drive.load_y);
  // The top ball's load without clearance, Fr/Σcos^(5/2)ψ (independent of the stiffness);
  // at least 1 kN, so that the races of any packing touch the ball at the calibration's
  // approaches (the DEM and Hertz exponents differ by ~0.03: the match moves by 1.4 % per
  // factor 2 of load).
  double reference_load = 1000.0;
  if (Fr > 0.0) {
    std::vector<double> psi;
    const int Z = plan.bearing.geometry.balls;
    for (int k = 0; k < Z; ++k) psi.push_back(plan.bearing.ball_phase + 2.0 * pi * k / Z);
    reference_load = std::max(1000.0, mechanics::point_contact_theory(psi, Fr, 1.0).Qmax);
  }
  try {
    plan.stiffness_calibration = mechanics::calibrate_hertz_stiffness(plan.bearing, rings.outer,
                                                                      rings.inner, reference_load);
  } catch (const std::exception& e) {
    throw SceneError(std::string("contact.ball_race_stiffness = \"hertz3d\": ") + e.what());
  }
  plan.bearing.ball_race_stiffness_scale = plan.stiffness_calibration->scale;
}

}  // namespace bearingsim::app
