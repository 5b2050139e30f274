#include "scene/scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bearingsim/embedded_scene.hpp"
#include "install_paths.hpp"
#include "support/registry.hpp"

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

// Every key of a scene, with its limits. A limit that depends on other keys (the bearing's
// proportions, a ball index below Z) is checked where the plan is made (run/setup.cpp).
std::vector<KeySpec> make_keys() {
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
       "\"micro_contact\"",
       "-",
       "What the normal damper of a ball–race micro-contact acts on. micro_contact: the "
       "contact's own overlap rate, in rolling mostly the rate at which the ball runs over "
       "the race's particles (the paper; it stiffens a rolling ball by 6 % at 500 rad/s); "
       "ball_approach: the ball's approach to the race along its ray, projected on the "
       "contact normal, as on a smooth race (6208_physical_dynamic.toml; docs/model.md §2.4).",
       {"micro_contact", "ball_approach"}},
      {"contact.neighbour_skin",
       K::number,
       "0.0",
       "m",
       "Skin of the neighbour lists; 0: the ring particles' mean radius.",
       {},
       at_least(0)},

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
       "once, so the discharge rate is an upper bound). 0 to 1e-3 s; the native backend only "
       "(docs/model.md §14.3).",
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

const std::map<std::string, std::size_t>& key_index() {
  static const std::map<std::string, std::size_t> index = [] {
    std::map<std::string, std::size_t> m;
    const auto& keys = scene_keys();
    for (std::size_t i = 0; i < keys.size(); ++i) m[keys[i].key] = i;
    return m;
  }();
  return index;
}

const char* type_name(KeyType t) {
  switch (t) {
    case K::number:
      return "a number";
    case K::integer:
      return "an integer";
    case K::boolean:
      return "true or false";
    case K::string:
      return "a string";
    case K::number_list:
      return "a list of numbers";
  }
  return "?";
}

// A limit or a value as the messages and docs/keys.md print it: integers in full, others
// in their shortest exact form.
std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string((long long)v);
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

SceneError limit_error(const KeySpec& spec, const std::string& got, const std::string& where) {
  const std::string key = where.empty() ? spec.key : where + ": " + spec.key;
  return SceneError(key + ": must be in " + spec.limits.text() + " (got " + got + ")");
}

// "unknown key 'load.Frr'; did you mean 'load.Fr'? (every key is listed ...)"
SceneError unknown_key(const std::string& prefix, const std::string& key,
                       const std::vector<KeySpec>& keys, const std::string& shown_prefix = "") {
  std::vector<std::string> names;
  for (const KeySpec& k : keys) names.push_back(k.key);
  const std::string near = support::nearest_name(key, names);
  return SceneError(prefix + "unknown key '" + shown_prefix + key + "'" +
                    (near.empty() ? "" : "; did you mean '" + shown_prefix + near + "'?") +
                    " (every key is listed by `bearingsim keys` and in docs/keys.md)");
}

std::string describe(const toml::node& node) {
  if (node.is_string()) return "a string";
  if (node.is_integer()) return "an integer";
  if (node.is_floating_point()) return "a number";
  if (node.is_boolean()) return "a boolean";
  if (node.is_array()) return "a list";
  if (node.is_table()) return "a table";
  return "a value";
}

// Converts a TOML node to the key's type and checks it against the key's limits, or throws
// naming the key.
SceneValue convert(const KeySpec& spec, const toml::node& node, const std::string& where) {
  auto wrong = [&]() -> SceneError {
    return SceneError(where + ": " + spec.key + " must be " + type_name(spec.type) + ", got " +
                      describe(node));
  };
  switch (spec.type) {
    case K::number: {
      double v = 0.0;
      if (auto d = node.value_exact<double>())
        v = *d;
      else if (auto i = node.value_exact<int64_t>())
        v = double(*i);
      else
        throw wrong();
      check_limits(spec, v, where);
      return v;
    }
    case K::integer:
      if (auto v = node.value_exact<int64_t>()) {
        if (!spec.limits.admits(double(*v))) throw limit_error(spec, std::to_string(*v), where);
        return (long long)*v;
      }
      throw wrong();
    case K::boolean:
      if (auto v = node.value_exact<bool>()) return *v;
      throw wrong();
    case K::string: {
      auto v = node.value_exact<std::string>();
      if (!v) throw wrong();
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), *v) == spec.choices.end())
        throw SceneError(where + ": " + spec.key + ": " +
                         support::unknown_name_message("", *v, spec.choices));
      return *v;
    }
    case K::number_list: {
      const toml::array* array = node.as_array();
      if (!array) throw wrong();
      std::vector<double> out;
      for (const toml::node& item : *array) {
        if (auto v = item.value_exact<double>())
          out.push_back(*v);
        else if (auto i = item.value_exact<int64_t>())
          out.push_back(double(*i));
        else
          throw SceneError(where + ": " + spec.key + " must be a list of numbers");
        check_limits(spec, out.back(), where);
      }
      return out;
    }
  }
  throw wrong();
}

// One [[defects]] entry: every key known, each of its type.
SceneTable read_defect(const toml::node& node, std::size_t index, const std::string& where) {
  SceneTable entry(&defect_keys(), "defects[" + std::to_string(index) + "]");
  const toml::table* table = node.as_table();
  if (!table) throw SceneError(where + ": defects must be an array of tables ([[defects]])");
  for (const auto& [name, value] : *table) {
    const std::string key(name.str());
    const auto& keys = defect_keys();
    const auto it =
        std::find_if(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.key == key; });
    if (it == keys.end()) throw unknown_key(where + ": ", key, keys, entry.where() + ".");
    KeySpec named = *it;
    named.key = entry.where() + "." + key;
    entry.values()[key] = convert(named, value, where);
  }
  if (!entry.is_set("kind")) throw SceneError(where + ": " + entry.where() + ".kind is missing");
  return entry;
}

void collect(const toml::table& table, const std::string& prefix, const std::string& where,
             std::map<std::string, SceneValue>& out) {
  for (const auto& [name, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (key == "defects") continue;  // an array of tables, read by read_defect
    if (const toml::table* sub = node.as_table()) {
      collect(*sub, key, where, out);
      continue;
    }
    auto it = key_index().find(key);
    if (it == key_index().end()) throw unknown_key(where + ": ", key, scene_keys());
    out[key] = convert(scene_keys()[it->second], node, where);
  }
}

// The shortest decimal that reads back as the same double (std::to_chars), as a TOML float:
// "0.3", not "0.29999999999999999"; "26100.0", not "26100".
std::string toml_float(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  std::string text(buffer, end);
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

std::string toml_literal(const SceneValue& v) {
  std::ostringstream os;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>) {
          os << toml::value<std::string>(x);
        } else if constexpr (std::is_same_v<T, bool>) {
          os << (x ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          os << "[";
          for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << toml_float(x[i]);
          os << "]";
        } else if constexpr (std::is_same_v<T, double>) {
          os << toml_float(x);
        } else {
          os << x;
        }
      },
      v);
  return os.str();
}

}  // namespace

const std::vector<KeySpec>& scene_keys() {
  static const std::vector<KeySpec> keys = make_keys();
  return keys;
}

bool Limits::bounded() const {
  return std::isfinite(min) || std::isfinite(max);
}

bool Limits::admits(double v) const {
  const bool above_min = min_open ? v > min : v >= min;
  const bool below_max = max_open ? v < max : v <= max;
  return above_min && below_max;
}

std::string Limits::text() const {
  if (!bounded()) return "any";
  return std::string(min_open || !std::isfinite(min) ? "(" : "[") + number_text(min) + ", " +
         number_text(max) + (max_open || !std::isfinite(max) ? ")" : "]");
}

void check_limits(const KeySpec& spec, double value, const std::string& where) {
  if (!std::isfinite(value)) {
    const std::string key = where.empty() ? spec.key : where + ": " + spec.key;
    throw SceneError(key + ": must be finite (got " + number_text(value) + ")");
  }
  if (!spec.limits.admits(value)) throw limit_error(spec, number_text(value), where);
}

void check_limits(const std::string& key, double value, const std::string& where) {
  const auto it = key_index().find(key);
  if (it == key_index().end()) throw std::logic_error("scene key not declared: " + key);
  check_limits(scene_keys()[it->second], value, where);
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

SceneValue SceneTable::value_or_default(const std::string& key) const {
  auto it = values_.find(key);
  if (it != values_.end()) return it->second;
  for (const KeySpec& k : *keys_)
    if (k.key == key) {
      toml::table parsed = toml::parse("v = " + k.default_text);
      return convert(k, *parsed.get("v"), "default");
    }
  throw std::logic_error("table key not declared: " + key);
}
double SceneTable::number(const std::string& key) const {
  return std::get<double>(value_or_default(key));
}
long long SceneTable::integer(const std::string& key) const {
  return std::get<long long>(value_or_default(key));
}
std::string SceneTable::string(const std::string& key) const {
  return std::get<std::string>(value_or_default(key));
}

const std::map<std::string, std::string>& paper_model_defaults() {
  // The paper's choice for each key whose default is a physical model (docs/model.md §13).
  static const std::map<std::string, std::string> table = {
      {"contact.ball_race_stiffness", "\"paper\""},
      {"electrical.model", "\"paper\""},
      {"materials.ball", "\"steel\""},
      {"materials.rings", "\"steel\""},
  };
  return table;
}

std::string key_default_phrase(const KeySpec& spec) {
  const auto& paper = paper_model_defaults();
  const auto it = paper.find(spec.key);
  if (it == paper.end()) return spec.default_text;
  return spec.default_text + " (paper models: " + it->second + ")";
}

namespace {
// The limits column of docs/keys.md: an interval, the allowed strings, or "-".
std::string limits_markdown(const KeySpec& k) {
  switch (k.type) {
    case K::number:
      return k.limits.bounded() ? k.limits.text() : "finite";
    case K::integer:
      return k.limits.text();
    case K::number_list:
      return (k.limits.bounded() ? k.limits.text() : "finite") + " each";
    case K::string: {
      if (k.choices.empty()) return "-";
      std::string out;
      for (const auto& c : k.choices) out += (out.empty() ? "`" : ", `") + c + "`";
      return out;
    }
    case K::boolean:
      return "-";
  }
  return "-";
}

void key_rows_markdown(std::ostream& os, const std::vector<KeySpec>& keys,
                       const std::string& prefix) {
  for (const KeySpec& k : keys) {
    std::string default_cell = "`" + k.default_text + "`";
    if (prefix.empty())
      if (const auto paper = paper_model_defaults().find(k.key);
          paper != paper_model_defaults().end())
        default_cell += " (paper models: `" + paper->second + "`)";
    os << "| `" << prefix << k.key << "` | " << type_name(k.type) << " | " << default_cell << " | "
       << k.unit << " | " << limits_markdown(k) << " | " << k.doc << " |\n";
  }
}
}  // namespace

std::string scene_keys_markdown() {
  std::ostringstream os;
  os << "| key | type | default | unit | limits | meaning |\n|---|---|---|---|---|---|\n";
  key_rows_markdown(os, scene_keys(), "");
  key_rows_markdown(os, defect_keys(), "defects[].");
  return os.str();
}

Scene Scene::from_text(const std::string& toml_text, const std::string& origin,
                       const std::vector<std::string>& overrides) {
  Scene scene;
  scene.origin_ = origin;
  scene.text_ = toml_text;
  toml::table table;
  try {
    table = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << origin << ":" << e.source().begin.line << ": malformed TOML: " << e.description();
    throw SceneError(os.str());
  }
  collect(table, "", origin, scene.values_);
  if (const toml::node* defects = table.get("defects")) {
    const toml::array* array = defects->as_array();
    if (!array) throw SceneError(origin + ": defects must be an array of tables ([[defects]])");
    for (std::size_t i = 0; i < array->size(); ++i)
      scene.defects_.push_back(read_defect(*array->get(i), i, origin));
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw SceneError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    auto it = key_index().find(key);
    if (it == key_index().end()) throw unknown_key("--set: ", key, scene_keys());
    const KeySpec& spec = scene_keys()[it->second];
    // The value is read as TOML; a bare word for a string key is taken as that string.
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
      if (spec.type != K::string) throw SceneError("--set " + key + ": cannot read '" + text + "'");
      parsed = toml::table{{"v", text}};
    }
    if (spec.type == K::string && !parsed["v"].is_string()) parsed = toml::table{{"v", text}};
    scene.values_[key] = convert(spec, *parsed.get("v"), "--set");
    scene.overrides_.push_back(o);
  }
  return scene;
}

Scene Scene::from_file(const std::filesystem::path& path,
                       const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw SceneError(path.string() + ": cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return from_text(buffer.str(), path.string(), overrides);
}

Scene Scene::embedded_default(const std::vector<std::string>& overrides) {
  return from_text(kEmbeddedDefaultScene, "<embedded default scene>", overrides);
}

Scene Scene::load(const std::string& path, const std::vector<std::string>& overrides) {
  if (!path.empty() && std::filesystem::is_directory(path))
    throw SceneError("scene: '" + path + "' is a folder, not a scene file");
  return path.empty() ? embedded_default(overrides) : from_file(path, overrides);
}

const KeySpec& Scene::spec(const std::string& key) const {
  auto it = key_index().find(key);
  if (it == key_index().end()) throw std::logic_error("scene key not declared: " + key);
  return scene_keys()[it->second];
}

SceneValue Scene::value_or_default(const std::string& key) const {
  const KeySpec& s = spec(key);
  auto it = values_.find(key);
  if (it != values_.end()) return it->second;
  if (s.default_text == "catalogue")
    throw std::logic_error(key + " has no default of its own (it comes from the catalogue)");
  std::string default_text = s.default_text;
  if (const auto paper = paper_model_defaults().find(key); paper != paper_model_defaults().end())
    if (const auto models = values_.find("scene.models");
        models != values_.end() && std::get<std::string>(models->second) == "paper")
      default_text = paper->second;
  toml::table parsed = toml::parse("v = " + default_text);
  return convert(s, *parsed.get("v"), "default");
}

double Scene::number(const std::string& key) const {
  return std::get<double>(value_or_default(key));
}
long long Scene::integer(const std::string& key) const {
  return std::get<long long>(value_or_default(key));
}
bool Scene::boolean(const std::string& key) const {
  return std::get<bool>(value_or_default(key));
}
std::string Scene::string(const std::string& key) const {
  return std::get<std::string>(value_or_default(key));
}
std::vector<double> Scene::number_list(const std::string& key) const {
  return std::get<std::vector<double>>(value_or_default(key));
}

void Scene::set(const std::string& key, SceneValue value) {
  const KeySpec& s = spec(key);
  if (const double* v = std::get_if<double>(&value)) check_limits(s, *v, "set");
  if (const long long* v = std::get_if<long long>(&value); v && !s.limits.admits(double(*v)))
    throw limit_error(s, std::to_string(*v), "set");
  values_[key] = std::move(value);
}

std::string Scene::effective_toml() const {
  // Grouped by table, in the declaration order of the keys.
  std::ostringstream os;
  std::string table;
  for (const KeySpec& k : scene_keys()) {
    auto it = values_.find(k.key);
    if (it == values_.end() && k.default_text == "catalogue") continue;
    const auto dot = k.key.find('.');
    const std::string t = k.key.substr(0, dot);
    if (t != table) {
      os << (table.empty() ? "" : "\n") << "[" << t << "]\n";
      table = t;
    }
    os << k.key.substr(dot + 1) << " = " << toml_literal(value_or_default(k.key)) << "\n";
  }
  for (const SceneTable& d : defects_) {
    os << "\n[[defects]]\n";
    for (const KeySpec& k : defect_keys())
      if (d.is_set(k.key)) os << k.key << " = " << toml_literal(d.values().at(k.key)) << "\n";
  }
  return os.str();
}

std::filesystem::path data_directory() {
  if (const char* env = std::getenv("BEARINGSIM_DATA"); env && *env) return env;
  if (const auto share = installed_share_directory(); !share.empty()) return share / "data";
  std::filesystem::path compiled = BEARINGSIM_DATA_DIR;
  if (std::filesystem::exists(compiled / "bearings")) return compiled;
  return compiled;  // the error about a missing catalogue file names this path
}

}  // namespace bearingsim::app
