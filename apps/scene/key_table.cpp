// The scene's key table: every key with its type, default, unit, meaning and limits, one
// function a section. docs/keys.md is generated from it (`bearingsim keys --markdown`);
// scene.cpp reads, checks and writes scenes against it.
#include <limits>
#include <string>
#include <vector>

#include "scene/key_table.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {
namespace {

using K = KeyType;
constexpr double inf = std::numeric_limits<double>::infinity();

// The rows' limits: intervals by their ends ("in_closed_open(0, 1)" is [0, 1)).
constexpr Limits in_closed(double a, double b) {
  return {a, b, false, false};
}
constexpr Limits in_open(double a, double b) {
  return {a, b, true, true};
}
constexpr Limits in_open_closed(double a, double b) {
  return {a, b, true, false};
}
constexpr Limits in_closed_open(double a, double b) {
  return {a, b, false, true};
}
constexpr Limits at_least(double a) {
  return {a, inf, false, true};
}
constexpr Limits above(double a) {
  return {a, inf, true, true};
}

std::vector<KeySpec> scene_keys() {
  return {
      {"scene.name", K::string, "\"\"", "-", "Free-text name of the scene, copied to the summary."},
      {"scene.description", K::string, "\"\"", "-", "Free-text description."},
      {"scene.models",
       K::string,
       "\"physical\"",
       "-",
       "Which models the keys marked 'paper models' default to: physical = the 3D Hertz ball, "
       "Holm's constriction of the Hertz ellipse, AISI 52100 steel (docs/model.md §9); paper "
       "= the paper's DEM ball stiffness, eq. (9) and its steel, to reproduce it "
       "(docs/model.md §1–8). A key set in the scene wins either way.",
       {"physical", "paper"}},
  };
}

std::vector<KeySpec> bearing_keys() {
  return {
      {"bearing.name", K::string, "\"6208\"", "-",
       "Catalogue bearing from data/bearings/NAME.toml; the bearing.* keys below override its "
       "values."},
      {"bearing.balls", K::integer, "catalogue", "-", "Number of balls Z.", {}, in_closed(1, 200)},
      {"bearing.ball_radius",
       K::number,
       "catalogue",
       "m",
       "Ball radius r_b.",
       {},
       in_closed(1e-4, 1.0)},
      {"bearing.cage_radius",
       K::number,
       "catalogue",
       "m",
       "Cage element radius r_c.",
       {},
       above(0)},
      {"bearing.inner_race_radius",
       K::number,
       "catalogue",
       "m",
       "Inner race radius R_i.",
       {},
       above(0)},
      {"bearing.outer_race_radius",
       K::number,
       "catalogue",
       "m",
       "Outer race radius R_o.",
       {},
       above(0)},
      {"bearing.inner_ring_thickness",
       K::number,
       "catalogue",
       "m",
       "Inner ring thickness t_i.",
       {},
       above(0)},
      {"bearing.outer_ring_thickness",
       K::number,
       "catalogue",
       "m",
       "Outer ring thickness t_o.",
       {},
       above(0)},
      {"bearing.depth", K::number, "catalogue", "m", "Depth l of the 2D slice.", {}, above(0)},
      {"bearing.inner_groove_conformity",
       K::number,
       "catalogue",
       "-",
       "Inner groove radius / ball diameter f (the catalogue's, else 0.52): the 3D "
       "Hertz contact's transverse radius, for the hertz3d stiffness and the lubrication.",
       {},
       in_open(0.5, 1)},
      {"bearing.outer_groove_conformity",
       K::number,
       "catalogue",
       "-",
       "Outer groove radius / ball diameter f (the catalogue's, else 0.52).",
       {},
       in_open(0.5, 1)},
      {"bearing.clearance",
       K::number,
       "0.0",
       "m",
       "Diametral clearance Pd (Harris): the outer race grows by Pd/2.",
       {},
       at_least(0)},
      {"bearing.ball_phase", K::number, "0.0", "deg",
       "Angular position ψ of ball 0, measured from the load direction."},
  };
}

std::vector<KeySpec> materials_keys() {
  return {
      {"materials.ball", K::string, "\"steel_52100\"", "-",
       "Ball material, data/materials/NAME.toml; the materials.ball_* keys below override its "
       "values."},
      {"materials.rings", K::string, "\"steel_52100\"", "-",
       "Ring (and housing) material; materials.rings_* override its values."},
      {"materials.cage", K::string, "\"polyamide\"", "-",
       "Cage material (insulating); materials.cage_* override its values."},
      {"materials.ball_youngs_modulus",
       K::number,
       "catalogue",
       "Pa",
       "Young's modulus of the balls (materials.ball's file unless set).",
       {},
       above(0)},
      {"materials.ball_poisson_ratio",
       K::number,
       "catalogue",
       "-",
       "Poisson's ratio of the balls.",
       {},
       in_closed_open(0, 0.5)},
      {"materials.ball_density",
       K::number,
       "catalogue",
       "kg/m^3",
       "Density of the balls.",
       {},
       above(0)},
      {"materials.ball_conductivity",
       K::number,
       "catalogue",
       "S/m",
       "Electrical conductivity of the balls.",
       {},
       at_least(0)},
      {"materials.rings_youngs_modulus",
       K::number,
       "catalogue",
       "Pa",
       "Young's modulus of the rings and housing (materials.rings's file unless set).",
       {},
       above(0)},
      {"materials.rings_poisson_ratio",
       K::number,
       "catalogue",
       "-",
       "Poisson's ratio of the rings and housing.",
       {},
       in_closed_open(0, 0.5)},
      {"materials.rings_density",
       K::number,
       "catalogue",
       "kg/m^3",
       "Density of the rings and housing.",
       {},
       above(0)},
      {"materials.rings_conductivity",
       K::number,
       "catalogue",
       "S/m",
       "Electrical conductivity of the rings and housing.",
       {},
       at_least(0)},
      {"materials.cage_youngs_modulus",
       K::number,
       "catalogue",
       "Pa",
       "Young's modulus of the cage (materials.cage's file unless set).",
       {},
       above(0)},
      {"materials.cage_poisson_ratio",
       K::number,
       "catalogue",
       "-",
       "Poisson's ratio of the cage.",
       {},
       in_closed_open(0, 0.5)},
      {"materials.cage_density",
       K::number,
       "catalogue",
       "kg/m^3",
       "Density of the cage.",
       {},
       above(0)},
      {"materials.cage_conductivity",
       K::number,
       "catalogue",
       "S/m",
       "Electrical conductivity of the cage.",
       {},
       at_least(0)},
  };
}

std::vector<KeySpec> rings_keys() {
  return {
      {"rings.mode",
       K::string,
       "\"rigid\"",
       "-",
       "rigid: the rings' particles move as two rigid bodies (outer fixed, inner with the "
       "shaft); elastic: every ring and housing particle is free and bonded to its neighbours "
       "by cohesive beams (rings.bond_*), the shaft carries the inner ring's bore particles and "
       "the housing is clamped over housing.clamp_* (docs/model.md §3.4).",
       {"rigid", "elastic"}},
      {"rings.particles",
       K::integer,
       "26100",
       "-",
       "Ring particles in both rings together, split between them by area (the paper: "
       "26,100).",
       {},
       in_closed(200, 2000000)},
      {"rings.polydispersity",
       K::number,
       "0.3",
       "-",
       "Relative radius spread p: radii uniform in [1−p, 1+p] × mean.",
       {},
       in_closed_open(0, 1)},
      {"rings.packing_fraction",
       K::number,
       "0.865",
       "-",
       "Target area fraction of the Lubachevsky–Stillinger packing.",
       {},
       in_open(0.5, 0.9)},
      {"rings.seed", K::integer, "1", "-", "Seed of the packing generator.", {}, at_least(0)},
      {"rings.cache_dir", K::string, "\"\"", "-",
       "Where packings are cached; empty: $BEARINGSIM_CACHE, else ~/.cache/bearingsim/packings."},

      // --- elastic rings and housing (rings.mode = "elastic", docs/model.md §3) --------
      {"rings.bond_youngs_modulus",
       K::number,
       "579e9",
       "Pa",
       "Elastic rings: Young's modulus Eµ of the cohesive beams (the default pair with "
       "rings.bond_radius_ratio is our calibration: EM = 210 GPa, νM = 0.30; the paper's is "
       "505e9, 0.5).",
       {},
       above(0)},
      {"rings.bond_radius_ratio",
       K::number,
       "0.982",
       "-",
       "Elastic rings: rµ, beam height h = rµ·(ai + aj)/2.",
       {},
       in_open_closed(0, 1)},
      {"rings.bond_tolerance",
       K::number,
       "0.01",
       "-",
       "Elastic rings: two particles are bonded when their gap is below this fraction of the "
       "mean radius.",
       {},
       in_closed_open(0, 1)},
      {"rings.bond_damping_ratio",
       K::number,
       "0.0",
       "-",
       "Elastic rings: damping ratio ζ of each beam's own (stiffness-proportional) damper.",
       {},
       at_least(0)},
      {"rings.global_damping",
       K::number,
       "0.0",
       "1/s",
       "Elastic rings: mass-proportional damping on every free body (particles, balls, cage, "
       "shaft), for static settling only (it also damps rigid motion).",
       {},
       at_least(0)},
      {"rings.threads",
       K::integer,
       "0",
       "-",
       "Elastic rings: OpenMP threads of the particle loop; 0: the OpenMP default. Results do "
       "not depend on it.",
       {},
       in_closed(0, 1024)},
  };
}

std::vector<KeySpec> housing_keys() {
  return {
      {"housing.thickness",
       K::number,
       "0.0017",
       "m",
       "Elastic rings: thickness of the housing annulus outside the outer ring, packed with the "
       "outer ring as one body at the rings' particle density (0.0017 m: ~10,000 housing "
       "particles, 36,100 ring and housing particles for rings.particles = 26100). 0: no "
       "housing, the outer ring is clamped itself.",
       {},
       in_closed(0, 0.1)},
      {"housing.clamp_centres", K::number_list, "[90.0, -90.0]", "deg",
       "Elastic rings: centres ψ (from the load direction) of the arcs over which the "
       "housing's outermost particles are clamped."},
      {"housing.clamp_half_width",
       K::number,
       "20.0",
       "deg",
       "Elastic rings: half-width of each clamp arc; 180 clamps the whole outside (a rigid "
       "support).",
       {},
       in_open_closed(0, 180)},
  };
}

std::vector<KeySpec> contact_keys() {
  return {
      {"contact.law",
       K::string,
       "\"linear\"",
       "-",
       "linear: Fn = Kn·δ (the paper); power: Fn = K·δ^N with K matching the linear law at "
       "contact.reference_overlap.",
       {"linear", "power"}},
      {"contact.ball_race_stiffness",
       K::string,
       "\"hertz3d\"",
       "-",
       "paper: the ball–particle constants of contact.law as they are (a DEM ball about 1.8x "
       "stiffer than a real one); hertz3d: scaled per race at set-up so that a ball pressed "
       "into these races follows the 3D Hertz point contact of the bearing's curvatures and "
       "groove conformities (docs/model.md).",
       {"paper", "hertz3d"}},
      {"contact.exponent",
       K::number,
       "1.5",
       "-",
       "N of the power law (3/2 Hertz point contact).",
       {},
       in_closed(1, 3)},
      {"contact.reference_overlap",
       K::number,
       "1e-5",
       "m",
       "Overlap at which the power law's force equals the linear law's.",
       {},
       above(0)},
      {"contact.friction",
       K::number,
       "0.1",
       "-",
       "Coulomb friction coefficient µ.",
       {},
       at_least(0)},
      {"contact.damping_ratio",
       K::number,
       "1.0",
       "-",
       "Damping ratio ζ (1 = critical).",
       {},
       in_closed(0, 5)},
      {"contact.normal_damping",
       K::string,
       "\"ball_approach\"",
       "-",
       "What the normal damper of a ball–race micro-contact acts on. ball_approach: the "
       "ball's approach to the race along its ray, projected on the contact normal, as on a "
       "smooth race; micro_contact: the contact's own overlap rate, in rolling mostly the "
       "rate at which the ball runs over the race's particles (the paper; it lifts a rolling "
       "ball by 6 % at 500 rad/s, 16 % at 1000 rad/s; docs/model.md §2.4).",
       {"micro_contact", "ball_approach"}},
      {"contact.neighbour_skin",
       K::number,
       "0.0",
       "m",
       "Skin of the neighbour lists; 0: the ring particles' mean radius.",
       {},
       at_least(0)},
  };
}

std::vector<KeySpec> load_keys() {
  return {
      {"load.Fr", K::number, "-6000.0", "N", "Radial load on the shaft along y (negative: down)."},
      {"load.Fx", K::number, "0.0", "N", "Load component along x."},
      {"load.ramp",
       K::number,
       "0.0002",
       "s",
       "The load rises linearly from 0 over this time.",
       {},
       at_least(0)},
      {"load.unbalance",
       K::number,
       "0.0",
       "kg·m",
       "Rotating unbalance m·e: a force m·e·ω² on the shaft turning with it.",
       {},
       at_least(0)},
      {"load.unbalance_angle", K::number, "0.0", "deg",
       "Direction ψ of the unbalance at t = 0, from the load direction."},
      {"load.sine_Fr", K::number, "0.0", "N",
       "Amplitude along y of a sine added to the load (a load varying in time)."},
      {"load.sine_Fx", K::number, "0.0", "N", "Amplitude along x of that sine."},
      {"load.sine_frequency",
       K::number,
       "0.0",
       "Hz",
       "Frequency of that sine; 0: none.",
       {},
       in_closed(0, 1e6)},
      {"load.table", K::number_list, "[]", "s, N, N",
       "A load varying in time: flat triples [t0, Fr0, Fx0, t1, Fr1, Fx1, ...] with increasing "
       "t, linear between them, held beyond the ends; replaces load.Fr and load.Fx (which "
       "still give the direction ψ is measured from)."},
  };
}

std::vector<KeySpec> shaft_keys() {
  return {
      {"shaft.speed", K::number, "500.0", "rad/s", "Shaft speed ω (counter-clockwise > 0)."},
      {"shaft.ramp_start",
       K::number,
       "0.0005",
       "s",
       "Time at which the speed ramp starts.",
       {},
       at_least(0)},
      {"shaft.ramp",
       K::number,
       "0.001",
       "s",
       "Duration of the linear speed ramp.",
       {},
       at_least(0)},
      {"shaft.extra_mass",
       K::number,
       "0.0",
       "kg",
       "Mass added to the inner ring's own mass.",
       {},
       at_least(0)},
  };
}

std::vector<KeySpec> time_keys() {
  return {
      {"time.dt",
       K::number,
       "1e-8",
       "s",
       "Time step; refused above the computed stable limit.",
       {},
       above(0)},
      {"time.duration", K::number, "0.012", "s", "Simulated time.", {}, above(0)},
      {"time.integrator",
       K::string,
       "\"verlet\"",
       "-",
       "Time integrator: explicit velocity Verlet, or SUNDIALS CVODE (rigid rings; adaptive, "
       "time.dt is then only where the run looks at the state).",
       {"verlet", "cvode"}},
      {"time.cvode_method",
       K::string,
       "\"adams\"",
       "-",
       "CVODE's method: Adams–Moulton with fixed-point iteration (non-stiff) or BDF with "
       "Newton and a dense Jacobian.",
       {"adams", "bdf"}},
      {"time.cvode_rtol", K::number, "1e-6", "-", "CVODE's relative tolerance.", {}, in_open(0, 1)},
      {"time.cvode_atol",
       K::number,
       "1e-12",
       "m",
       "CVODE's absolute tolerance on lengths (velocities are weighed by the contact "
       "frequency, angles by their radius).",
       {},
       above(0)},
      {"time.cvode_spring_atol",
       K::number,
       "1e-9",
       "m",
       "CVODE's absolute tolerance on the tangential springs (their rate jumps at stick–slip; "
       "a tolerance as tight as the positions' costs ~100× the time for no gain on Qmax or R).",
       {},
       above(0)},
      {"time.cvode_max_step",
       K::number,
       "0",
       "s",
       "Largest CVODE step; 0 = no limit.",
       {},
       at_least(0)},
      {"time.initial_state",
       K::string,
       "\"rest\"",
       "-",
       "rest: balls on the pitch circle, the load ramped on over load.ramp; equilibrium: start "
       "from the static equilibrium under the full load, solved directly (rigid rings: KINSOL, "
       "docs/model.md §5.4; elastic rings: Newton with a sparse Cholesky, §5.6), with no "
       "settling transient (load.ramp is then ignored).",
       {"rest", "equilibrium"}},
      {"time.stop_when_settled", K::boolean, "false", "-",
       "Stop early once the bearing is at rest under its load (static scenes)."},
      {"time.settle_tolerance",
       K::number,
       "1e-6",
       "-",
       "Settled when the net force on the shaft is below this fraction of the load and the "
       "kinetic energy below this fraction of the contacts' elastic energy.",
       {},
       above(0)},
  };
}

std::vector<KeySpec> effects_keys() {
  return {
      {"effects.friction", K::boolean, "true", "-", "Tangential contact forces (Coulomb)."},
      {"effects.damping", K::boolean, "true", "-", "Viscous contact damping."},
      {"effects.gravity", K::boolean, "false", "-", "Gravity along −y on balls, cage and shaft."},
      {"effects.micro_contacts", K::boolean, "true", "-",
       "Record the micro-contact list (ball, race, particle, normal load) at each output frame."},
      {"effects.cage", K::boolean, "true", "-",
       "Ball–cage contacts; off: the balls are free to bunch and the cage stands still."},
      {"effects.centrifugal", K::boolean, "true", "-",
       "The balls' centrifugal load on the outer race; off: cancelled by an inward force per "
       "ball, as in the quasi-static rigid-ring theory."},
      {"effects.gravity_acceleration", K::number, "9.81", "m/s^2", "g, when gravity is on."},
      {"effects.electrical", K::boolean, "true", "-",
       "The electrical coupling: the bearing's resistance sampled at electrical.sample_rate."},
      // effects.stress: elastic rings (docs/model.md §3.5)
      {"effects.stress", K::boolean, "false", "-",
       "Elastic rings: each particle's Love–Weber stress and von Mises value, computed at the "
       "output frames only and written to results.h5 (with results.xdmf for ParaView)."},
  };
}

std::vector<KeySpec> electrical_keys() {
  return {
      {"electrical.model",
       K::string,
       "\"hertz_constriction\"",
       "-",
       "Conduction law: paper = the paper's eq. (9) (docs/model.md §6.2), one resistance per "
       "ball from its inner and outer spot areas; holm = constriction 1/(2γa) per spot, spots "
       "in parallel, races in series; hertz_constriction = per ball and race, the 3D Hertz "
       "ellipse of the ball's load on that race, Holm's constriction of an elliptic spot plus "
       "electrical.film_resistance_area over its area, races in series (docs/model.md §9.3).",
       {"paper", "holm", "hertz_constriction"}},
      {"electrical.backend",
       K::string,
       "\"native\"",
       "-",
       "Network solver: native (MNA on Eigen), ngspice (libngspice in-process), ngspice-batch "
       "(the ngspice -b executable). The CLI's --electrical overrides it.",
       {"native", "ngspice", "ngspice-batch"}},
      {"electrical.sample_rate",
       K::number,
       "50000.0",
       "Hz",
       "Sampling rate of the resistance (independent of the mechanical step).",
       {},
       above(0)},
      {"electrical.conductivity",
       K::number,
       "0.0",
       "S/m",
       "Conductivity γ of balls and rings; 0: the materials' (eq. 9 and holm take the ball's).",
       {},
       at_least(0)},
      {"electrical.film_resistance_area",
       K::number,
       "0.0",
       "Ω·m²",
       "With electrical.model = hertz_constriction: a boundary film's (oxide, tribofilm) "
       "resistance times area, divided by each contact's Hertz area π·a·b and added to its "
       "constriction; 0: clean metal. A value to calibrate on measurements.",
       {},
       at_least(0)},
      {"electrical.spot_angle", K::number, "180.0", "deg",
       "Angle θ between a ball's inner and outer spots in eq. (9) (180 for a radial bearing)."},
      {"electrical.spectrum_peaks",
       K::integer,
       "5",
       "-",
       "How many of the spectrum's strongest peaks go into the summary.",
       {},
       in_closed(0, 10000)},
      {"electrical.statistics_from", K::number, "-1.0", "s",
       "Start of the window over which R(t)'s statistics and spectrum are taken; negative: "
       "once the load (and the speed, if any) has been ramped up."},
      {"electrical.measurement_frequency",
       K::number,
       "1000.0",
       "Hz",
       "With lubrication.model = film: the frequency at which the impedance (magnitude, phase) "
       "is measured (the probe's AC current).",
       {},
       above(0)},
      {"electrical.bridge_periods",
       K::integer,
       "0",
       "-",
       "After the run: this many periods of a measurement bridge on the last sampled network (a "
       "sine of electrical.bridge_amplitude at electrical.measurement_frequency through "
       "electrical.bridge_resistance into the inner ring; a transient analysis, IDA in the "
       "native backend); 0: none.",
       {},
       in_closed(0, 1000)},
      {"electrical.bridge_resistance",
       K::number,
       "1e6",
       "Ω",
       "The bridge's arm in series with the bearing.",
       {},
       above(0)},
      {"electrical.bridge_amplitude", K::number, "1.0", "V", "Amplitude of the bridge's sine."},
      {"electrical.netlists_from", K::number, "0.0", "s",
       "With run --netlists DIR: first sample time written as a netlist."},
      {"electrical.netlists_to", K::number, "1e30", "s",
       "With run --netlists DIR: last sample time written as a netlist."},
  };
}

std::vector<KeySpec> lubrication_keys() {
  return {
      {"lubrication.model",
       K::string,
       "\"dry\"",
       "-",
       "dry: metallic contacts through spots (the paper; electrical.model); film: each "
       "ball–race contact runs on an elastohydrodynamic film (Hamrock–Dowson, from its load and "
       "the entrainment speed of the DEM), and by its film parameter Λ is metallic (boundary), "
       "the film's capacitance in parallel with its resistance (full film) or a blend by the "
       "asperities' load fraction (mixed): the bearing becomes an impedance.",
       {"dry", "film"}},
      {"lubrication.lubricant", K::string, "\"iso_vg68\"", "-",
       "Lubricant from data/lubricants/NAME.toml (iso_vg68, iso_vg32, iso_vg2 at 40 °C); the "
       "four keys below override its values."},
      {"lubrication.viscosity",
       K::number,
       "catalogue",
       "Pa·s",
       "Dynamic viscosity η0 at the operating temperature.",
       {},
       above(0)},
      {"lubrication.pressure_viscosity",
       K::number,
       "catalogue",
       "1/Pa",
       "Pressure–viscosity coefficient α (Barus).",
       {},
       above(0)},
      {"lubrication.relative_permittivity",
       K::number,
       "catalogue",
       "-",
       "Relative permittivity εr of the oil.",
       {},
       above(0)},
      {"lubrication.resistivity",
       K::number,
       "catalogue",
       "Ω·m",
       "Electrical resistivity of the oil.",
       {},
       above(0)},
      {"lubrication.ball_roughness",
       K::number,
       "5e-8",
       "m",
       "RMS roughness σ of the balls.",
       {},
       above(0)},
      {"lubrication.inner_race_roughness",
       K::number,
       "1e-7",
       "m",
       "RMS roughness σ of the inner race.",
       {},
       above(0)},
      {"lubrication.outer_race_roughness",
       K::number,
       "1e-7",
       "m",
       "RMS roughness σ of the outer race.",
       {},
       above(0)},
      {"lubrication.outer_zone",
       K::string,
       "\"gap\"",
       "-",
       "The film's capacitance outside the Hertz zone. gap: the oil-filled gap around each "
       "contact's exact Hertz ellipse (film plus the deformed surfaces' separation) "
       "integrated out to the meniscus lubrication.meniscus_gap, and the unloaded balls' "
       "gaps too; factor: lubrication.outer_zone_factor × the Hertz zone's, unloaded balls "
       "open (docs/model.md).",
       {"gap", "factor"}},
      {"lubrication.meniscus_gap",
       K::number,
       "5e-5",
       "m",
       "With outer_zone = gap: the oil bridges the ball and the race wherever they are less than "
       "this apart (the meniscus); the outer capacitance grows as its logarithm.",
       {},
       in_open(0, 1e-3)},
      {"lubrication.outer_zone_factor",
       K::number,
       "0.7",
       "-",
       "With outer_zone = factor: the capacitance of the film outside the Hertz zone, as a "
       "fraction of the Hertz zone's ε0·εr·A/h_c.",
       {},
       at_least(0)},
      {"lubrication.boundary_lambda",
       K::number,
       "1.0",
       "-",
       "Λ below which a contact is in boundary lubrication.",
       {},
       above(0)},
      {"lubrication.full_film_lambda",
       K::number,
       "3.0",
       "-",
       "Λ above which a contact runs on a full film (mixed between the two).",
       {},
       above(0)},
  };
}

// The film's breakdown, arcs and recovery (docs/model.md §14).
std::vector<KeySpec> lubrication_breakdown_keys() {
  return {
      {"lubrication.breakdown_field",
       K::number,
       "15e6",
       "V/m",
       "With drive.model = inverter: the film's dielectric strength E_bd; a contact breaks down "
       "when the voltage across its film reaches E_bd·h_min (docs/model.md §14.3; 15 V/µm, the "
       "order of mineral oils in small gaps, 10–30 kV/mm; a value to calibrate).",
       {},
       above(0)},
      {"lubrication.threshold_floor",
       K::number,
       "0.0",
       "V",
       "With drive.model = inverter: the smallest breakdown threshold of a contact.",
       {},
       at_least(0)},
      {"lubrication.arc_voltage",
       K::number,
       "0.0",
       "V",
       "With drive.model = inverter: the burning voltage V_arc of a discharge's arc.",
       {},
       at_least(0)},
      {"lubrication.arc_resistance",
       K::number,
       "1.0",
       "Ω",
       "With drive.model = inverter: the arc's resistance R_arc.",
       {},
       above(0)},
      {"lubrication.extinction_current",
       K::number,
       "1e-3",
       "A",
       "With drive.model = inverter: the arc goes out when its current falls below this (>= 0; "
       "V_arc + R_arc·I_ext must stay below every threshold).",
       {},
       at_least(0)},
      {"lubrication.recovery_time",
       K::number,
       "0.0",
       "s",
       "With drive.model = inverter: after an arc goes out its film holds, whatever its "
       "voltage, for this long before it can break down again (the dielectric recovering; 0: at "
       "once, so the discharge rate is an upper bound). 0 to 1e-3 s; in ngspice through its "
       "executable (XSPICE parts, docs/model.md §14.3).",
       {},
       in_closed(0.0, 1e-3)},
      {"lubrication.harmful_current_density",
       K::number,
       "1e5",
       "A/m^2",
       "With drive.model = inverter: the apparent current density (peak current over the Hertz "
       "area) above which a discharge counts as harmful (0.1 A/mm², application guides).",
       {},
       above(0)},
  };
}

std::vector<KeySpec> drive_keys() {
  return {
      {"drive.model",
       K::string,
       "\"none\"",
       "-",
       "none: no drive; inverter: an inverter-fed motor's common-mode voltage (two-level "
       "three-phase sinusoidal PWM) divided onto the shaft by the motor's capacitances (motor.*), "
       "across the lubricated bearing, whose films break down and discharge (docs/model.md §14). "
       "At every drive.sample_stride-th electrical sample a transient of drive.periods switching "
       "periods, from rest (or from the last window's end: drive.inherit_charge), on the "
       "network as sampled. Needs lubrication.model = film.",
       {"none", "inverter"}},
      {"drive.dc_link_voltage",
       K::number,
       "540.0",
       "V",
       "The inverter's DC-link voltage V_dc.",
       {},
       above(0)},
      {"drive.switching_frequency",
       K::number,
       "10e3",
       "Hz",
       "Carrier (switching) frequency f_s.",
       {},
       above(0)},
      {"drive.rise_time",
       K::number,
       "100e-9",
       "s",
       "Rise time of each switching edge (a linear ramp); shorter than half a switching period.",
       {},
       above(0)},
      {"drive.modulation_index",
       K::number,
       "0.9",
       "-",
       "Modulation index m of the PWM.",
       {},
       in_closed(0, 1)},
      {"drive.output_frequency",
       K::number,
       "50.0",
       "Hz",
       "Fundamental frequency f_1 of the phase voltages.",
       {},
       at_least(0)},
      {"drive.periods",
       K::integer,
       "10",
       "-",
       "Switching periods simulated per drive transient (1 to 10000).",
       {},
       in_closed(1, 10000)},
      {"drive.points_per_period",
       K::integer,
       "200",
       "-",
       "Report times per switching period (8 to 100000); discharges are found between them.",
       {},
       in_closed(8, 100000)},
      {"drive.sample_stride",
       K::integer,
       "1",
       "-",
       "A drive transient at every this-many-th electrical sample (the first one included).",
       {},
       in_closed(1, 1000000000)},
      {"drive.inherit_charge", K::boolean, "false", "-",
       "true: each drive window after the first goes on from the node voltages (the charges) "
       "and the staircase where the last one ended, as one long drive seen on the networks of "
       "successive samples; false: each window starts from rest, the drive switching on "
       "(docs/model.md §14.5)."},
      {"drive.from", K::number, "-1.0", "s",
       "First sample time of a drive window; negative: electrical.statistics_from's (once the "
       "load and the speed are up)."},
  };
}

std::vector<KeySpec> motor_keys() {
  return {
      {"motor.winding_rotor_capacitance",
       K::number,
       "100e-12",
       "F",
       "Stray capacitance C_wr from the stator winding to the rotor.",
       {},
       above(0)},
      {"motor.winding_frame_capacitance",
       K::number,
       "5e-9",
       "F",
       "Stray capacitance C_wf from the stator winding to the grounded frame.",
       {},
       above(0)},
      {"motor.rotor_frame_capacitance",
       K::number,
       "1e-9",
       "F",
       "Stray capacitance C_rf from the rotor to the frame.",
       {},
       above(0)},
      {"motor.bearings",
       K::integer,
       "2",
       "-",
       "Bearings of the machine in parallel between rotor and frame, each as the simulated one "
       "(1 to 100); BVR = C_wr/(C_wr + C_rf + n·C_b).",
       {},
       in_closed(1, 100)},
  };
}

std::vector<KeySpec> diagnosis_keys() {
  return {
      {"diagnosis.baseline",
       K::string,
       "\"none\"",
       "-",
       "What the diagnosis compares the run with (docs/model.md §11.3): none = each line judged "
       "by its height above its own floor; healthy_twin = the same scene without its defects and "
       "abnormal loads (unbalance, sine, table), run first into OUT/healthy_twin: the shaft line "
       "must also rise diagnosis.rise_db over the twin, and a defect's line is found by the "
       "impacts beyond anything the twin showed, timed at it. The CLI's --baseline DIR (an "
       "earlier run at the same load and speed) takes its place.",
       {"none", "healthy_twin"}},
      {"diagnosis.rise_db",
       K::number,
       "6.0",
       "dB",
       "Against a baseline: the rise over it the shaft line needs besides its 10 dB above its "
       "floor.",
       {},
       at_least(0)},
      {"diagnosis.min_impacts",
       K::integer,
       "5",
       "-",
       "Against a baseline: the fewest impacts (excursions beyond the baseline's extreme) that can "
       "name a defect's line.",
       {},
       in_closed(2, 1000000)},
      {"diagnosis.impact_alpha",
       K::number,
       "0.001",
       "-",
       "Against a baseline: a defect's line is detected when the Rayleigh probability that the "
       "impacts' timing at it is chance is below this.",
       {},
       in_open_closed(0, 1)},
      {"diagnosis.impact_window",
       K::number,
       "0.0001",
       "s",
       "Against a baseline: the signal and the baseline are averaged over this window before "
       "the signal impacts are counted (a ball's contact lost over a spall outlasts the chatter "
       "of the load zone's edge balls; docs/model.md §11.3); 0 or one sample period: no "
       "averaging.",
       {},
       in_closed(0, 0.01)},
  };
}

std::vector<KeySpec> output_keys() {
  return {
      {"output.interval",
       K::number,
       "0.0001",
       "s",
       "Interval of the HDF5 frames (positions, ball loads, cage, micro-contacts).",
       {},
       above(0)},
      {"output.snapshots",
       K::number_list,
       "[]",
       "s",
       "Times at which the load distribution Q(ψ) goes into the summary (besides the final "
       "one).",
       {},
       at_least(0)},
      {"output.effective_law", K::boolean, "false", "-",
       "Also measure the ball-level law Q = K·δ^N of these races (one-ball compressions at 3 "
       "loads × 8 places) and give the rigid-ring theory for that N (summary: "
       "theory_effective_law)."},
      {"output.flush_frames",
       K::integer,
       "32",
       "-",
       "Frames buffered before each write to the HDF5 file.",
       {},
       in_closed(1, 1000000)},
      {"output.progress_interval",
       K::number,
       "2.0",
       "s",
       "Seconds between progress lines when stderr is not a terminal.",
       {},
       above(0)},
      {"output.inner_ring_frames", K::boolean, "false", "-",
       "Rigid rings: also write the inner ring's world positions at every frame "
       "(/particles/inner_ring/current_position), so that results.xdmf draws it turning with "
       "the shaft; 16 bytes per inner-ring particle and frame (155 kB a frame for the 6208)."},
  };
}

}  // namespace

// Every key of a scene, with its limits. A limit that depends on other keys (the bearing's
// proportions, a ball index below Z) is checked where the plan is made (run/setup.cpp).
std::vector<KeySpec> make_keys() {
  std::vector<KeySpec> keys;
  for (auto section :
       {scene_keys, bearing_keys, materials_keys, rings_keys, housing_keys, contact_keys, load_keys,
        shaft_keys, time_keys, effects_keys, electrical_keys, lubrication_keys,
        lubrication_breakdown_keys, drive_keys, motor_keys, diagnosis_keys, output_keys}) {
    std::vector<KeySpec> rows = section();
    keys.insert(keys.end(), rows.begin(), rows.end());
  }
  return keys;
}

const std::vector<KeySpec>& defect_keys() {
  static const std::vector<KeySpec> keys = {
      {"kind",
       K::string,
       "(required)",
       "-",
       "What the defect is: a spall (a pit) in the outer or inner race or on a ball, or a crack "
       "below a race (elastic rings).",
       {"outer_race_spall", "inner_race_spall", "ball_spall", "crack"}},
      {"angle_deg",
       K::number,
       "0.0",
       "deg",
       "Centre: outer race and crack, ψ from the load direction; inner race, its ψ at t = 0 "
       "(it turns with the shaft); ball, the angle in the ball's frame at t = 0 (from the "
       "load direction).",
       {},
       in_closed(-360, 360)},
      {"width_m", K::number, "1e-3", "m", "Width along the surface (spalls).", {}, above(0)},
      {"depth_m",
       K::number,
       "5e-5",
       "m",
       "Depth: the race's surface is recessed by it over the width; on a ball, the flat's "
       "depth below the ball's surface.",
       {},
       above(0)},
      {"ball", K::integer, "0", "-", "ball_spall: which ball (0 .. Z−1).", {}, at_least(0)},
      {"race", K::string, "\"outer\"", "-", "crack: below which race.", {"outer", "inner"}},
      {"length_m", K::number, "5e-4", "m", "crack: length of the broken segment.", {}, above(0)},
      {"below_surface_m", K::number, "2e-4", "m", "crack: depth of its centre below the race."},
      {"orientation_deg", K::number, "0.0", "deg",
       "crack: angle of the segment from the race's tangent (90: radial)."},
  };
  return keys;
}

}  // namespace bearingsim::app
