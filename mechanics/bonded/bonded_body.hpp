// An elastic body made of bonded disks (docs/model.md §3.3): the particles of a packing, every one
// free (x, y, θ), held together by the co-rotational beams of beam_bond.hpp. It is the
// material engine of the elastic rings and housing, and of the calibration specimens.
//
// Layout. Particles and bonds are structures of arrays. Bonds are made once, at
// construction, between the pairs whose gap is below tolerance × mean radius, and
// persist (no decohesion yet). They are sorted by (i, j), and the packing numbers its
// disks in spatial cell order, so a bond's two particles are close in memory.
//
// The force loop, the hot loop, has no per-bond branch or indirect call:
//  1. per bond (in parallel, vectorised): the beam's loads on its two ends into the bond's
//     own slots (force and torque on i, and on j: minus the force, its own torque);
//  2. per particle: the external load plus its bonds' loads, in bond order (the bonds
//     where it is the j end, then those where it is the i end: bonds are sorted by (i, j)),
//     read through a table of bond ends laid out 8 particles side by side, so that 8 sums
//     are one vector and a particle's varying bond count costs no branch. A particle's
//     bonds all have their i end at or below it, so the bond pass sums each chunk of
//     particles right after its bonds, while their loads are in the cache (those bonded
//     to another thread's particles after the pass);
//  3. per particle (in parallel): the velocity Verlet kick and drift, in chunks that stay
//     in the L1 cache.
// Every sum is over a fixed sequence whatever the thread count, so results are bit for bit
// the same for any number of threads (and from run to run). Whether bond damping and
// global damping run is a template parameter, chosen once when the settings are made.
//
// Deferred resultants (for a model that steps by phases, the elastic bearing):
// compute_bond_loads() runs passes 1 and 2 (the sums it can do in its own pass); the rest
// of the resultants are summed when first needed — by add_force() for that particle (a
// contact), resultant(), or, for all the rest, inside the next kick_and_drift()'s own
// pass. The sums are the same, in the same order, as
// compute_forces()'s: the results do not depend on which path ran.
//
// Orientation: each particle carries θ (reported) and the unit vector (cos θ, sin θ) that
// the kernel uses; the drift turns the vector by ω·Δt with short series of cos and sin
// (exact to rounding for |ω·Δt| < 0.05 rad, i.e. always below the stable step) and
// renormalises it, so no trigonometric call runs per step.
//
// Contacts between particles that are not bonded are not modelled (a bonded steel ring
// deforms by ~1e-4 of a radius: its non-bonded neighbours never touch). They belong to a
// later change (defects, decohesion).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "mechanics/bonded/beam_bond.hpp"
#include "mechanics/packing/packing.hpp"

namespace bearingsim::mechanics {

// A straight cut through the body (a crack, docs/model.md §10.3): the bonds whose centre
// line crosses the segment (x0, y0)–(x1, y1) [m] are not made.
struct BondCut {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};

// Whether the segment from (ax, ay) to (bx, by) crosses the cut (proper crossing: the two
// segments' ends lie strictly on opposite sides of each other's line).
bool crosses(const BondCut& cut, double ax, double ay, double bx, double by);

struct BondedBodySettings {
  double youngs_modulus = 505e9;  // Eµ of the beams [Pa] (the paper's calibrated value)
  double radius_ratio = 0.5;      // rµ: beam height h = rµ·(ai + aj)/2
  double depth = 0.01;            // l [m], depth of the slice (cylinders, beam sections)
  double density = 7800.0;        // [kg/m³]
  // Two disks are bonded when their gap < bond_tolerance × mean radius. The packings are
  // jammed with contact gaps ~1e-4 radius; 1e-2 also bonds the near-contacts that pure
  // jamming leaves open (coordination 4.29 against 3.75 at 1e-3), which takes most
  // rattlers into the network: at 1e-3 a sixth of the disks have fewer than two bonds and
  // the solid is softer and less homogeneous. 1e-2 of a radius is 1 µm at the rings'
  // scale: those pairs do touch for any practical purpose.
  double bond_tolerance = 1e-2;
  // ζ of each bond's own (stiffness-proportional) damper, per unit of its axial and
  // bending two-body modes; 0 = undamped. Leaves rigid motion undamped.
  double bond_damping_ratio = 0.0;
  // Mass-proportional damping on the absolute velocities [1/s] (force −c·m·v, torque
  // −c·J·ω): for quasi-static relaxation only (it damps rigid motion too). 0 = off.
  double global_damping = 0.0;
  int threads = 0;            // OpenMP threads for the force loop; 0 = the OpenMP default
  std::vector<BondCut> cuts;  // cracks: no bond across them
};

// Work of a model that steps this body by phases, run by every thread inside a pass's
// parallel region on the thread's share [begin, end) of the particles (the share it moved
// in that pass: its data are in that core's cache) — thread t of `threads`. One call per
// thread and pass: a plain function and its context.
struct ParticleShareTask {
  void (*run)(void* context, std::ptrdiff_t begin, std::ptrdiff_t end, int thread,
              int threads) = nullptr;
  void* context = nullptr;
};

struct BondedEnergy {
  double kinetic = 0.0;  // [J] translation and rotation of the particles
  double elastic = 0.0;  // [J] the beams
  double total() const { return kinetic + elastic; }
};

class BondedBody {
 public:
  BondedBody(const Packing& packing, const BondedBodySettings& settings);

  // --- sizes and structure -------------------------------------------------------------
  std::size_t size() const { return x_.size(); }
  std::size_t bond_count() const { return bond_i_.size(); }
  double mean_coordination() const { return 2.0 * bond_count() / size(); }
  int bond_i(std::size_t b) const { return bond_i_[b]; }
  int bond_j(std::size_t b) const { return bond_j_[b]; }
  // The touching pairs (i < j) that settings.cuts kept from being bonded (cracks).
  const std::vector<std::pair<int, int>>& cut_bonds() const { return cut_bonds_; }
  BeamStiffness bond_stiffness(std::size_t b) const;
  std::size_t bonds_of(std::size_t i) const {
    return std::size_t(jend_start_[i + 1] - jend_start_[i]) +
           std::size_t(iend_start_[i + 1] - iend_start_[i]);
  }
  const BondedBodySettings& settings() const { return settings_; }
  double mean_radius() const { return mean_radius_; }

  // --- state ---------------------------------------------------------------------------
  std::span<const double> x() const { return x_; }
  std::span<const double> y() const { return y_; }
  std::span<const double> theta() const { return th_; }
  std::span<const double> vx() const { return vx_; }
  std::span<const double> vy() const { return vy_; }
  std::span<const double> omega() const { return w_; }
  std::span<const double> radius() const { return radius_; }
  std::span<const double> mass() const { return mass_; }
  std::span<const double> inertia() const { return inertia_; }
  // Resultant on each particle from its bonds and external loads, as of the last force
  // computation (also on fixed particles: a clamp's reaction is minus this).
  std::span<const double> force_x() const {
    settle_resultants();
    return fx_;
  }
  std::span<const double> force_y() const {
    settle_resultants();
    return fy_;
  }
  std::span<const double> torque() const {
    settle_resultants();
    return tq_;
  }
  // One particle's resultant, summed now if it was deferred (the others stay deferred).
  void resultant(std::size_t i, double& fx, double& fy, double& torque) {
    if (resultants_pending_) gather_one(i);
    fx = fx_[i];
    fy = fy_[i];
    torque = tq_[i];
  }

  void set_pose(std::size_t i, double x, double y, double theta);
  void set_velocity(std::size_t i, double vx, double vy, double omega);
  void translate(std::span<const int> group, double dx, double dy);

  // --- boundary conditions -------------------------------------------------------------
  // A fixed degree of freedom keeps its velocity (zero unless set_velocity gives one: a
  // prescribed motion) whatever the forces.
  void fix(std::size_t i, bool x, bool y, bool rotation);
  void clamp(std::size_t i) { fix(i, true, true, true); }
  void set_external_load(std::size_t i, double fx, double fy, double torque);
  // Sum of the resultants over a group [N]: with the group fixed, minus its reaction.
  void group_force(std::span<const int> group, double& fx, double& fy) const;

  // --- stepping ------------------------------------------------------------------------
  void set_time_step(double dt) { dt_ = dt; }
  double time_step() const { return dt_; }
  double time() const { return time_; }
  long long steps() const { return steps_; }
  // Velocity Verlet: kick ½, drift, forces, kick ½. The first kick uses the resultants of
  // the last force computation (redone first if the state was edited since).
  void step();
  void run(long long steps);
  void compute_forces();  // bond loads and resultants at the current state
  // Bond loads at the current state; the resultants deferred (see the header comment).
  // `then` runs in the same parallel region once every bond load is done (it may sum and
  // add to resultants: add_force, resultant, settle, each thread on particles of its own).
  void compute_bond_loads(ParticleShareTask then = {});

  // --- stepping by phases, for a model that adds its own loads (the elastic bearing) ----
  // The same velocity Verlet, split so that contact forces can be added between
  // compute_forces() and the second kick: kick(h), drift(dt), compute_forces(),
  // add_force(...) for each contact, kick(h). Each pass is one parallel loop over the
  // particles (bit-identical for any thread count). time() and steps() are not advanced.
  // compute_bond_loads() may stand for compute_forces(): kick_and_drift() then sums the
  // deferred resultants in its own pass.
  void kick(double h);
  void drift(double dt);
  // kick(h) then drift(dt), in one pass; `then` runs on each thread's share once that
  // thread has moved it (it may read and set those particles' state).
  void kick_and_drift(double h, double dt, ParticleShareTask then = {});
  // Adds to the resultant of the last force computation (a contact's load on particle i).
  void add_force(std::size_t i, double fx, double fy, double torque) {
    if (resultants_pending_) gather_one(i);
    fx_[i] += fx;
    fy_[i] += fy;
    tq_[i] += torque;
  }
  // Sums the deferred resultants of these particles now (those not summed yet).
  void settle(std::span<const int> particles);
  // The number of threads the passes run on (1 below a thousand particles).
  int thread_count() const { return threads(); }
  // The share [begin, end) of the particles thread t of nt moves in every pass.
  // Shares are whole groups of kLanes particles (the last one may be short).
  static void share_of(std::ptrdiff_t n, int t, int nt, std::ptrdiff_t& begin,
                       std::ptrdiff_t& end) {
    const std::ptrdiff_t groups = (n + kLanes - 1) / kLanes;
    const std::ptrdiff_t q = groups / nt, r = groups % nt;
    const std::ptrdiff_t first = t * q + std::min<std::ptrdiff_t>(t, r);
    begin = std::min(n, first * kLanes);
    end = std::min(n, (first + q + (t < r ? 1 : 0)) * kLanes);
  }
  // Particles are summed in groups of this many, side by side (see the slots below).
  static constexpr std::ptrdiff_t kLanes = 8;
  // A prescribed pose and velocity (a particle carried by a rigid body): (c, s) =
  // (cos θ, sin θ), given so that a caller moving many particles by one angle computes
  // them once.
  void set_driven_state(std::size_t i, double x, double y, double theta, double c, double s,
                        double vx, double vy, double omega) {
    x_[i] = x;
    y_[i] = y;
    th_[i] = theta;
    co_[i] = c;
    si_[i] = s;
    vx_[i] = vx;
    vy_[i] = vy;
    w_[i] = omega;
  }
  // Σ f ⊗ r of each particle's bonds (Love–Weber numerator; r from the particle's centre to
  // the bond's contact point, which divides the centre line in the ratio of the radii),
  // from the bond loads of the last force computation, added to the 4 arrays (xx, xy, yx,
  // yy: f_x r_y is xy). Not parallel: called at output times only.
  void add_bond_virial(std::span<double> sxx, std::span<double> sxy, std::span<double> syx,
                       std::span<double> syy) const;
  bool is_fixed(std::size_t i) const { return inv_mx_[i] == 0.0 && inv_my_[i] == 0.0; }

  // Stable step of the explicit scheme, from a Gershgorin bound on the largest frequency
  // of the mass-scaled beam stiffness (every bond's 6×6 local matrix), reduced for the
  // bonds' damping ratio: 2/ω_max · (sqrt(1 + ζ²) − ζ).
  double critical_time_step() const;
  // The same limit from the largest eigenvalue of M⁻¹K itself, linearised at the current
  // state (K·u by a finite difference of the bond forces), found by power iteration on
  // M^-1/2 K M^-1/2 until its Rayleigh quotient changes by < 2e-5 five times running (at most
  // `iterations`).
  // The Gershgorin bound above can be 2–3× too strict on polydisperse packings with stiff
  // beams (rµ near 1: the small disks' rotations); this one is sharp, and 5 % is taken off
  // ω for the iteration's approach from below. Costs ~iterations force evaluations.
  double spectral_time_step(int iterations = 400) const;
  BondedEnergy energy() const;

 public:
  struct GatherData;  // the gather kernels' view of the arrays (bonded_body.cpp)

 private:
  GatherData gather_data(std::uint32_t now) const;
  // The bonds of this thread's particles, and the resultants they complete (stamped now).
  template <bool kBondDamping>
  void bond_pass(std::uint32_t now);
  template <bool kGlobalDamping>
  void kick_drift(double h, double dt);
  template <bool kGlobalDamping>
  void kick_only(double h);
  // Resultants (those not summed yet), then the second half kick h2 and, when dt > 0, the
  // next step's first half kick h1 and drift (fused: one pass and one barrier less per
  // step; the arithmetic is the same as in separate passes). h2 = 0: resultants only.
  // `now`: the evaluation's stamp.
  template <bool kGlobalDamping>
  void gather_kick(double h2, double h1, double dt, std::uint32_t now);
  // The deferred resultants of particles [begin, end) that are not summed yet (stamp ≠ now).
  void gather_range(std::ptrdiff_t begin, std::ptrdiff_t end, std::uint32_t now) const;
  void gather_range(std::ptrdiff_t begin, std::ptrdiff_t end) const {
    gather_range(begin, end, evaluation_);
  }
  void gather_one(std::size_t i) const;
  void settle_resultants() const;                      // every deferred resultant, now (parallel)
  void run_share_task(const ParticleShareTask& task);  // inside a region: this thread's share
  void begin_evaluation();  // a new set of bond loads: every resultant is deferred
  void fresh_stamps();      // no particle counts as summed
  void select_kernels();
  void build_slots();  // the slot layout, from the incidence
  int threads() const;

  BondedBodySettings settings_;
  double mean_radius_ = 0.0;
  // particles
  std::vector<double> x_, y_, th_, co_, si_, vx_, vy_, w_;
  // The resultants: summed lazily from the bond loads (hence mutable; see the header).
  mutable std::vector<double> fx_, fy_, tq_;
  std::vector<double> ext_fx_, ext_fy_, ext_tq_;
  std::vector<double> radius_, mass_, inertia_;
  std::vector<double> inv_mx_, inv_my_, inv_j_;  // 0 on a fixed degree of freedom
  // bonds (i < j), sorted by (i, j)
  std::vector<int> bond_i_, bond_j_;
  std::vector<std::pair<int, int>> cut_bonds_;
  std::vector<double> bond_len_, bond_ka_, bond_kb_, bond_n0x_, bond_n0y_;
  std::vector<double> bond_eta_a_, bond_eta_b_;  // damper time constants [s]
  // The loads of bond b on its ends, one array per component (vector stores in the bond
  // pass): end 2b is i, 2b + 1 is j (the force on j is minus that on i); end 2·nb is an
  // unused slot's −0.0.
  std::vector<double> end_fx_, end_fy_, end_tq_;
  // The slots: the bond ends each particle sums, in its order (its bonds where it is the j
  // end, then where it is the i end: bond order), the kLanes particles of a group side by
  // side: particle p's k-th is slot_end_[group_base_[p / kLanes] + k·kLanes + p % kLanes]
  // (a sliced ELLPACK layout). A group has as many rows as its particle with most bonds;
  // the others' extra slots name end 2·nb. A group's sums are then kLanes-wide vector adds,
  // one per row (no branch per particle or bond).
  std::vector<std::int32_t> group_width_, group_base_;
  std::vector<std::int32_t> group_first_i_;  // lowest i end of the group's j-end bonds
  std::vector<std::int32_t> slot_end_;
  // Incidence, in bond order: particle p is the j end of bonds jend_bond_[jend_start_[p]
  // .. jend_start_[p+1]) and the i end of bonds [iend_start_[p], iend_start_[p+1]) (all of
  // its j-end bonds come first: their i is below p).
  std::vector<std::int32_t> jend_start_, jend_bond_, iend_start_;
  // Deferred resultants: particle i's is summed iff summed_at_[i] == evaluation_.
  mutable std::vector<std::uint32_t> summed_at_;
  std::uint32_t evaluation_ = 0;
  mutable bool resultants_pending_ = false;

  double dt_ = 1e-8, time_ = 0.0;
  long long steps_ = 0;
  bool forces_stale_ = true;
  void (BondedBody::*bond_pass_)(std::uint32_t) = nullptr;
  void (BondedBody::*kick_drift_)(double, double) = nullptr;
  void (BondedBody::*kick_only_)(double) = nullptr;
  void (BondedBody::*gather_kick_)(double, double, double, std::uint32_t) = nullptr;
};

}  // namespace bearingsim::mechanics
