// The elastic-ring DEM bearing of docs/model.md §1 and §3.4: the balls and cage of the rigid model
// between rings whose particles are all free and bonded by cohesive beams.
//
// Bodies. All particles are ONE BondedBody, numbered outer ring, housing, inner ring (each part in
// its packing's cell order); the two rings share no bond (12 mm apart). One body means one
// parallel pass per phase for all 36,000 particles. The integrator's second half kick of
// a step and the first of the next are applied together in the next drift's pass (the
// same forces, so the same arithmetic as two kicks), except after a recording force
// evaluation, when the output reads the velocities. In that same pass the particles sum
// their bonds' loads (BondedBody's deferred resultants): the force evaluation computes the
// bond loads only, and the particles a contact or the shaft touches sum theirs at once.
//  - the inner ring: its packing. Its innermost particles (those touching
//    the bore) are carried by the shaft, a rigid disk at the bore: a kinematic constraint
//    (their pose is the shaft's pose times their initial place), not beams to a rigid
//    body. So they are fixed degrees of freedom of the bonded body, moved by the shaft;
//    the shaft, free to translate and turned at the imposed speed (Drive), takes the
//    resultant of their bonds. That is what a press-fit on a stiff shaft is, and it adds
//    no stiffness of its own that would cut the stable step.
//  - the outer ring and the housing: one packing of the annulus from the outer race to
//    the housing's outside. A press-fitted ring and its housing in the same steel act as
//    one solid; packing them as one annulus gives a bonded interface as dense as the
//    material everywhere (two packings meeting at a wall bond only where their particles
//    happen to face each other, a weak and ragged seam). The particles are split by
//    where their centre lies (inside the ring's thickness: ring) for output and contacts.
//    The housing's outermost particles are clamped (position and rotation fixed) over the
//    arcs the config gives (ψ from the load direction, as for the balls).
//
// Contacts: a ball touches the particles of a race layer (those within six mean radii of
// the race, chosen once from the initial geometry) with the contact law and kernel of the
// rigid model, now with the particle's own motion and mass. Each ball keeps one candidate
// list per race, built in the race's frame (world for the outer race; the shaft's turning
// frame for the inner race) and rebuilt when the ball has moved half a skin in that frame;
// all lists of a race are rebuilt when its layer particles have moved a quarter skin from
// where they were at the race's last rebuild (then no pair can close the skin unseen:
// ball ≤ ½ skin + particle ≤ 2·¼ skin since any list's build). Contact loads go into the
// bonded body's resultants before its second kick. Disks that no bond holds (rattlers of
// the jammed packing, ~0.1 %) are left out: nothing would keep them in place.
//
// Stable step: the bonds' largest eigenfrequency by power iteration on M⁻¹K
// (BondedBody::spectral_time_step; the Gershgorin bound is ~2× too strict for rµ ≈ 1),
// combined with the stiffest ball contact on the lightest layer particle, and the balls',
// cage's and shaft's own limits.
//
// Stress (with `stress` on, at output times only): Love–Weber per particle,
// σ_ij = (1/A_p) Σ_c f_i^c r_j^c over its bonds and ball contacts, r from the particle's
// centre to the contact point, A_p = π a²/φ (φ the packing's area fraction: the particles'
// areas then tile the body, so the area-weighted mean of σ_p is the body's mean stress
// exactly). The von Mises value is the plane-stress one (σ_zz = 0: a thin slice, free
// faces): sqrt(σxx² − σxx·σyy + σyy² + 3σxy²), with σxy the symmetric part.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mechanics/bearing/bearing_model.hpp"
#include "mechanics/bearing/race_search.hpp"
#include "mechanics/bearing/rolling_bearing.hpp"
#include "mechanics/bonded/bonded_body.hpp"
#include "mechanics/bonded/particle_stress.hpp"
#include "mechanics/contact/contact_law.hpp"

namespace bearingsim::mechanics {

struct ElasticSettings {
  double bond_youngs_modulus = 579e9;  // Eµ [Pa]: our calibration (EM = 210 GPa, νM = 0.30)
  double bond_radius_ratio = 0.982;    // rµ
  double bond_tolerance = 1e-2;        // bonded when gap < this × mean radius
  double bond_damping_ratio = 0.0;     // ζ of each bond's own damper
  double global_damping = 0.0;  // [1/s] mass-proportional, on every free body (static settling)
  double housing_thickness = 0.0017;  // [m] outside the outer ring (0: no housing)
  // Clamp arcs on the outside of the housing (of the outer ring when there is no housing):
  // centres ψ [rad] from the load direction, half-width [rad]. A half-width ≥ π clamps the
  // whole circumference (a rigid housing).
  std::vector<double> clamp_centres = {1.5707963267948966, -1.5707963267948966};
  double clamp_half_width = 0.3490658503988659;  // 20°
  int threads = 0;                               // OpenMP threads; 0 = the OpenMP default
  bool stress = false;                           // Love–Weber stress at output times
  std::vector<BondCut> cracks;                   // world frame at t = 0 (docs/model.md §10.3)
};

struct ElasticBearingConfig {
  BearingConfig base;  // geometry, materials, contact law, effects, drive, ball phase
  ElasticSettings elastic;
};

// The particle fields (ParticleFields, with the ElasticPart indices) are this model's
// optional capability: the run reaches them through BearingModel::particle_fields().
class ElasticBearing final : public RollingBearing, public ParticleFields {
 public:
  // outer_and_housing: one packing of [R_o, R_o + t_o + housing_thickness];
  // inner_ring: one of [R_i − t_i, R_i]. Disks without a bond are left out (see
  // unbonded_dropped()): ring_packing() and part_packing() are what remains.
  ElasticBearing(const ElasticBearingConfig& config, const Packing& outer_and_housing,
                 const Packing& inner_ring);

  void kick(double h) override;
  void drift(double dt) override;
  void update_neighbours() override;
  EnergyBreakdown energy() const override;
  // Also: a ring or housing particle further than half a mean radius from its place
  // (in its frame), or non-finite.
  std::string check_state() const override;
  ParticleFields* particle_fields() override { return this; }
  const ParticleFields* particle_fields() const override { return this; }

  // --- the elastic parts (ParticleFields) ----------------------------------------------
  const ElasticSettings& elastic_settings() const { return elastic_; }
  // Every particle: outer ring [0, n_o), housing [n_o, n_o + n_h), inner ring after.
  const BondedBody& solid() const { return *solid_; }
  std::size_t part_offset(int part) const;
  // Reference (as built) particles of a part: outer ring and housing in the world frame,
  // the inner ring in the shaft's frame. For the outer ring, ring_packing(outer_race).
  const Packing& part_packing(int part) const override;
  std::size_t part_size(int part) const override { return part_packing(part).size(); }
  // Current world positions [m] and displacements from the reference [m] (the inner
  // ring's in the shaft's frame: its elastic displacement), interleaved x, y.
  void part_positions(int part, std::vector<double>& xy) const override;
  void part_displacements(int part, std::vector<double>& uv) const override;
  // Love–Weber stress of each particle of a part from the last recording force evaluation
  // (needs `stress` on): xx, yy, xy interleaved [Pa], and von Mises [Pa].
  void part_stress(int part, std::vector<double>& sxx_syy_sxy,
                   std::vector<double>& von_mises) override;
  bool has_stress() const override { return elastic_.stress; }
  BondedBodyFacts bonded_facts() const override;
  std::vector<int> crack_face_particles(int part) const override;
  std::size_t clamped_particles() const { return clamped_.size(); }
  std::size_t shaft_particles() const { return bore_.size(); }
  std::span<const int> clamped() const { return clamped_; }     // indices in solid()
  std::span<const int> shaft_carried() const { return bore_; }  // indices in solid()
  // Sum of the clamps' reactions on the housing [N] (what the supports carry).
  void clamp_reaction(double& fx, double& fy) const;
  long long list_rebuilds() const { return list_rebuilds_; }

  // --- statics (elastic_bearing_statics.cpp; docs/model.md §5.6) -------------------------
  // A configuration at rest, for a direct static solve: the shaft at (shaft_x, shaft_y) and
  // the drive's angle at t, the balls at (ball_x, ball_y), every particle of solid() at its
  // pose (the shaft-carried ones are then placed by the shaft, the clamped ones ignored);
  // every velocity and tangential spring zero, the lists refreshed. compute_forces() then
  // gives the static residual: solid().force_*, ball_force_*, shaft_force_*.
  struct StaticPose {
    double t = 0.0, shaft_x = 0.0, shaft_y = 0.0;
    std::span<const double> ball_x, ball_y;
    std::span<const double> particle_x, particle_y, particle_theta;
  };
  void set_static_configuration(const StaticPose& pose);
  std::span<const double> ball_force_x() const { return elements_.ball_fx; }
  std::span<const double> ball_force_y() const { return elements_.ball_fy; }
  // Reference (as built) position of particle i of solid() (the inner ring's in the shaft
  // frame).
  void reference_position(std::size_t i, double& x, double& y) const;
  // Disks of the packings that no bond holds (rattlers), left out of the bodies.
  std::size_t unbonded_dropped() const { return unbonded_dropped_; }

 private:
  struct Race {
    // Layer particles: index in the body, reference position in the race's frame, sorted
    // by polar angle of the reference.
    std::vector<int> particle;
    std::vector<double> ref_x, ref_y, radius, angle;
    std::vector<double> built_x, built_y;  // in-frame positions at the race's last rebuild
    std::vector<PairConstants> with_ball;
    double window = 0.0;
    double max_radius = 0.0;
    // The layer again in particle order, with the built positions in that order: each
    // thread checks the movement of the layer particles it drifted itself.
    std::vector<int> by_index;
    std::vector<double> by_index_built_x, by_index_built_y;
    // The race's contacts run on the thread whose share holds this layer particle (the
    // middle one in particle order): with 2 threads, the outer race on the first, the
    // inner race on the second, each on particles in its own cache.
    int contact_anchor = 0;
  };
  // Per thread, each race's largest squared layer movement since its last rebuild, found
  // in the drift's pass (one cache line per thread: no false sharing).
  struct alignas(64) LayerMovement {
    double moved2[2] = {0.0, 0.0};
  };

  void build_race(int race, double race_radius, bool particles_inside_race);
  void place_shaft_particles() { place_shaft_particles(0, std::ptrdiff_t(solid_->size())); }
  // Those of the bore particles in [begin, end) of solid().
  void place_shaft_particles(std::ptrdiff_t begin, std::ptrdiff_t end);
  // The largest squared movement of the race's layer particles in [begin, end) of solid()
  // from their places at the race's last rebuild, in the race's frame.
  double layer_movement(int race, std::ptrdiff_t begin, std::ptrdiff_t end) const;
  // In the drift's parallel pass, each thread on its share: the shaft's particles placed,
  // the layers' movement checked.
  static void after_drift(void* self, std::ptrdiff_t begin, std::ptrdiff_t end, int thread,
                          int threads);
  // One race's ball contacts (all balls): loads into the particles' resultants and each
  // ball's sums into fx, fy, torque [Z]; with kRecord also the recording's lists.
  template <class Law, bool kFriction, bool kDamping, bool kApproach, bool kRecord>
  void race_contacts(const Law& law, int race, double* fx, double* fy, double* torque);
  // In the force evaluation's parallel region once the bond loads are done, each thread on
  // its share: the resultants of the shaft's particles it holds, and the contacts of the
  // races it owns.
  template <class Law, bool kFriction, bool kDamping, bool kApproach>
  static void contacts_task(void* context, std::ptrdiff_t begin, std::ptrdiff_t end, int thread,
                            int threads);
  double estimate_critical_time_step() const;

  template <class Law, bool kFriction, bool kDamping, bool kApproach, bool kRecord>
  void forces(const Law& law);
  template <class Law>
  double potential_energy(const Law& law) const;
  friend class RollingBearing;  // its kernel table instantiates forces and potential_energy

  ElasticSettings elastic_;
  // ring_packing_: the outer ring (part of the outer body) and the inner ring.
  Packing housing_packing_;
  std::size_t outer_ring_count_ = 0, housing_count_ = 0, inner_first_ = 0;
  std::unique_ptr<BondedBody> solid_;
  double pending_kick_ = 0.0;  // half kicks owed to the particles (applied in drift)
  bool kick_now_ = false;      // after a recording evaluation: kick at once
  double outer_fraction_ = 0.865, inner_fraction_ = 0.865;
  std::vector<int> clamped_, bore_;
  std::vector<double> bore_ref_x_, bore_ref_y_;      // in the shaft frame
  std::vector<double> bore_fx_, bore_fy_, bore_tq_;  // their resultants, per evaluation
  std::array<std::vector<double>, 2> race_fx_, race_fy_, race_torque_;  // per race and ball
  std::vector<LayerMovement> movement_;  // per thread, from the last drift
  bool movement_fresh_ = false;          // movement_ is of the current positions
  std::array<Race, 2> races_;
  std::array<std::vector<NeighbourList>, 2> lists_;
  long long list_rebuilds_ = 0;
  std::size_t unbonded_dropped_ = 0;

  // The shaft disk filling the bore; elements_.shaft_mass adds the particles it carries.
  double shaft_disk_mass_ = 0.0;
  std::vector<PointLoad> particle_loads_;      // ball contacts' loads, for the stress
  long long recordings_ = 0, stress_of_ = -1;  // stress_ is of recording stress_of_
  ParticleStress stress_;                      // with φ = 1 (each part scales by its own)
};

}  // namespace bearingsim::mechanics
