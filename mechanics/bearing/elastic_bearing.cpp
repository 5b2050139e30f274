#include "mechanics/bearing/elastic_bearing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#ifdef _OPENMP
#define ELASTIC_OMP(text) _Pragma(text)
#else
#define ELASTIC_OMP(text)
#endif

namespace bearingsim::mechanics {
namespace {

constexpr double pi = std::numbers::pi;

void append_particle(Packing& to, const Packing& from, std::size_t i) {
  to.x.push_back(from.x[i]);
  to.y.push_back(from.y[i]);
  to.radius.push_back(from.radius[i]);
}

// Area fraction of a packing in the annulus [r0, r1], or the generator's own figure.
double area_fraction(const Packing& p, double r0, double r1) {
  if (p.fraction > 0.0) return p.fraction;
  double area = 0.0;
  for (double a : p.radius) area += pi * a * a;
  return area / (pi * (r1 * r1 - r0 * r0));
}

// The packing without its disks that no bond holds (rattlers of the jammed packing): with
// no contact between particles of a body, nothing would keep them in place. The area
// fraction drops with the area they leave.
Packing without_unbonded(const Packing& p, const BondedBodySettings& settings,
                         std::size_t& dropped) {
  const BondedBody probe(p, settings);
  Packing out;
  double kept_area = 0.0, area = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    area += p.radius[i] * p.radius[i];
    if (probe.bonds_of(i) == 0) {
      ++dropped;
      continue;
    }
    append_particle(out, p, i);
    kept_area += p.radius[i] * p.radius[i];
  }
  out.fraction = area > 0.0 ? p.fraction * kept_area / area : p.fraction;
  out.jammed = p.jammed;
  return out;
}

}  // namespace

ElasticBearing::ElasticBearing(const ElasticBearingConfig& config,
                               const Packing& outer_and_housing_in, const Packing& inner_ring_in)
    : RollingBearing(config.base), elastic_(config.elastic) {
  const BearingConfig& base = config_;
  const ElasticSettings& el = elastic_;
  if (outer_and_housing_in.size() == 0)
    throw std::invalid_argument("the outer ring packing is empty");
  if (inner_ring_in.size() == 0) throw std::invalid_argument("the inner ring packing is empty");
  if (!(el.housing_thickness >= 0.0)) throw std::invalid_argument("housing thickness must be >= 0");
  if (!(el.clamp_half_width > 0.0) || el.clamp_centres.empty())
    throw std::invalid_argument("the housing needs at least one clamp arc of positive width");
  const int Z = geometry_.balls;
  const double depth = geometry_.depth;
  const double Ro = geometry_.effective_outer_race_radius(), Ri = geometry_.inner_race_radius;
  const double ring_outside = Ro + geometry_.outer_ring_thickness;
  const double housing_outside = ring_outside + el.housing_thickness;
  const double bore = Ri - geometry_.inner_ring_thickness;

  BondedBodySettings bs;
  bs.youngs_modulus = el.bond_youngs_modulus;
  bs.radius_ratio = el.bond_radius_ratio;
  bs.depth = depth;
  bs.density = base.ring_material.density;
  bs.bond_tolerance = el.bond_tolerance;
  bs.bond_damping_ratio = el.bond_damping_ratio;
  bs.global_damping = el.global_damping;
  bs.threads = el.threads;
  bs.cuts = el.cracks;
  const Packing outer_and_housing = without_unbonded(outer_and_housing_in, bs, unbonded_dropped_);
  const Packing inner_ring = without_unbonded(inner_ring_in, bs, unbonded_dropped_);

  // --- the outer body: ring particles first, then housing, each in packing order -------
  Packing outer_body_packing;
  {
    Packing& ring = ring_packing_[outer_race];
    for (std::size_t i = 0; i < outer_and_housing.size(); ++i)
      if (std::hypot(outer_and_housing.x[i], outer_and_housing.y[i]) < ring_outside)
        append_particle(ring, outer_and_housing, i);
    for (std::size_t i = 0; i < outer_and_housing.size(); ++i)
      if (std::hypot(outer_and_housing.x[i], outer_and_housing.y[i]) >= ring_outside)
        append_particle(housing_packing_, outer_and_housing, i);
    outer_ring_count_ = ring.size();
    housing_count_ = housing_packing_.size();
    inner_first_ = outer_ring_count_ + housing_count_;
    outer_body_packing = ring;
    outer_body_packing.x.insert(outer_body_packing.x.end(), housing_packing_.x.begin(),
                                housing_packing_.x.end());
    outer_body_packing.y.insert(outer_body_packing.y.end(), housing_packing_.y.begin(),
                                housing_packing_.y.end());
    outer_body_packing.radius.insert(outer_body_packing.radius.end(),
                                     housing_packing_.radius.begin(),
                                     housing_packing_.radius.end());
    ring.fraction = housing_packing_.fraction = outer_and_housing.fraction;
  }
  if (outer_ring_count_ == 0) throw std::invalid_argument("the outer ring has no particles");
  ring_packing_[inner_race] = inner_ring;
  outer_fraction_ = area_fraction(outer_and_housing, Ro, housing_outside);
  inner_fraction_ = area_fraction(inner_ring, bore, Ri);

  {
    Packing all = outer_body_packing;
    all.x.insert(all.x.end(), inner_ring.x.begin(), inner_ring.x.end());
    all.y.insert(all.y.end(), inner_ring.y.begin(), inner_ring.y.end());
    all.radius.insert(all.radius.end(), inner_ring.radius.begin(), inner_ring.radius.end());
    solid_ = std::make_unique<BondedBody>(all, bs);
  }

  double mean = 0.0;
  for (double a : solid_->radius()) mean += a;
  mean /= double(solid_->size());
  mean_particle_radius_ = mean;
  skin_ = base.neighbour_skin > 0.0 ? base.neighbour_skin : mean;

  // --- the shaft carries the bore's particles -------------------------------------------
  double bore_mass = 0.0;
  for (std::size_t i = 0; i < inner_ring.size(); ++i) {
    const double rho = std::hypot(inner_ring.x[i], inner_ring.y[i]);
    if (rho - inner_ring.radius[i] < bore + 0.5 * mean) {
      bore_.push_back(int(inner_first_ + i));
      bore_ref_x_.push_back(inner_ring.x[i]);
      bore_ref_y_.push_back(inner_ring.y[i]);
      solid_->clamp(inner_first_ + i);
      bore_mass += solid_->mass()[inner_first_ + i];
    }
  }
  if (bore_.empty()) throw std::invalid_argument("no inner ring particle touches the bore");
  // The shaft is a solid steel disk filling the bore (docs/model.md §3.4).
  shaft_disk_mass_ = pi * bore * bore * depth * base.ring_material.density + base.shaft_extra_mass;
  elements_.shaft_mass = shaft_disk_mass_ + bore_mass;

  // --- clamps on the outside of the housing ---------------------------------------------
  for (std::size_t i = 0; i < outer_body_packing.size(); ++i) {
    const double px = outer_body_packing.x[i], py = outer_body_packing.y[i];
    if (housing_outside - (std::hypot(px, py) + outer_body_packing.radius[i]) >= 0.5 * mean)
      continue;
    const double psi = principal_angle(std::atan2(py, px) - elements_.load_direction);
    bool in_arc = el.clamp_half_width >= pi;
    for (double c : el.clamp_centres)
      in_arc = in_arc || std::abs(principal_angle(psi - c)) <= el.clamp_half_width;
    if (!in_arc) continue;
    clamped_.push_back(int(i));
    solid_->clamp(i);
  }
  if (clamped_.empty()) throw std::invalid_argument("the clamp arcs hold no housing particle");

  if (base.effects.gravity) {
    const double g = base.drive.gravity;
    for (std::size_t i = 0; i < solid_->size(); ++i)
      solid_->set_external_load(i, 0.0, -solid_->mass()[i] * g, 0.0);
  }

  build_race(outer_race, Ro, false);
  build_race(inner_race, Ri, true);

  for (int race : {0, 1}) lists_[race].assign(Z, NeighbourList{});
  for (int race : {0, 1}) {
    race_fx_[race].assign(std::size_t(Z), 0.0);
    race_fy_[race].assign(std::size_t(Z), 0.0);
    race_torque_[race].assign(std::size_t(Z), 0.0);
  }
  bore_fx_.assign(bore_.size(), 0.0);
  bore_fy_.assign(bore_.size(), 0.0);
  bore_tq_.assign(bore_.size(), 0.0);
  select_kernels<ElasticBearing>();
  critical_dt_ = estimate_critical_time_step();
  update_neighbours();
}

void ElasticBearing::build_race(int race, double race_radius, bool particles_inside_race) {
  Race& r = races_[race];
  const BondedBody& bb = *solid_;
  const std::size_t first = race == outer_race ? 0 : inner_first_;
  const std::size_t last = race == outer_race ? outer_ring_count_ : bb.size();
  const double layer = 6.0 * mean_particle_radius_;
  std::vector<int> order;
  for (std::size_t i = first; i < last; ++i) {
    const double rho = std::hypot(bb.x()[i], bb.y()[i]);
    const double a = bb.radius()[i];
    const double below = particles_inside_race ? race_radius - (rho + a) : (rho - a) - race_radius;
    if (below < layer && !bb.is_fixed(i)) order.push_back(int(i));
  }
  std::vector<double> angle(bb.size());
  for (int i : order) angle[i] = std::atan2(bb.y()[i], bb.x()[i]);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return angle[a] < angle[b]; });
  for (int i : order) {
    // Shaft and race frames coincide with the world at t = 0: the reference is as built.
    r.particle.push_back(i);
    r.ref_x.push_back(bb.x()[i]);
    r.ref_y.push_back(bb.y()[i]);
    r.radius.push_back(bb.radius()[i]);
    r.angle.push_back(angle[i]);
    r.max_radius = std::max(r.max_radius, bb.radius()[i]);
    // A ball on a free particle: the reduced mass is the pair's (the particle's, nearly).
    const double mp = bb.mass()[i];
    const double reduced = elements_.ball_mass * mp / (elements_.ball_mass + mp);
    r.with_ball.push_back(ball_particle_constants(bb.radius()[i], reduced, race));
  }
  r.built_x = r.ref_x;
  r.built_y = r.ref_y;
  r.by_index = r.particle;
  std::sort(r.by_index.begin(), r.by_index.end());
  for (const int i : r.by_index) {  // as built: the race frames coincide with the world
    r.by_index_built_x.push_back(bb.x()[i]);
    r.by_index_built_y.push_back(bb.y()[i]);
  }
  r.contact_anchor = r.by_index.empty() ? 0 : r.by_index[r.by_index.size() / 2];
  const double reach = elements_.ball_radius + r.max_radius + 2.0 * skin_;
  r.window = std::asin(std::min(1.0, reach / elements_.pitch_radius)) + 1e-3;
}

double ElasticBearing::layer_movement(int race, std::ptrdiff_t begin, std::ptrdiff_t end) const {
  const Race& r = races_[race];
  const auto first = std::lower_bound(r.by_index.begin(), r.by_index.end(), begin);
  const auto last = std::lower_bound(first, r.by_index.end(), end);
  const std::ptrdiff_t k0 = first - r.by_index.begin(), k1 = last - r.by_index.begin();
  const double* __restrict px = solid_->x().data();
  const double* __restrict py = solid_->y().data();
  const int* __restrict layer = r.by_index.data();
  const double* __restrict bx = r.by_index_built_x.data();
  const double* __restrict by = r.by_index_built_y.data();
  // The same arithmetic as the frame change of update_neighbours, the frame's choice
  // taken out of the loop so that it vectorises (a maximum does not depend on the order).
  double moved2 = 0.0;
  if (race == inner_race) {
    const double c = std::cos(elements_.shaft_angle), s = std::sin(elements_.shaft_angle);
    const double sx = elements_.shaft_x, sy = elements_.shaft_y;
    ELASTIC_OMP("omp simd reduction(max : moved2)")
    for (std::ptrdiff_t k = k0; k < k1; ++k) {
      const double dx = px[layer[k]] - sx, dy = py[layer[k]] - sy;
      const double ex = (c * dx + s * dy) - bx[k], ey = (-s * dx + c * dy) - by[k];
      moved2 = std::max(moved2, ex * ex + ey * ey);
    }
  } else {
    ELASTIC_OMP("omp simd reduction(max : moved2)")
    for (std::ptrdiff_t k = k0; k < k1; ++k) {
      const double ex = px[layer[k]] - bx[k], ey = py[layer[k]] - by[k];
      moved2 = std::max(moved2, ex * ex + ey * ey);
    }
  }
  return moved2;
}

void ElasticBearing::update_neighbours() {
  const double ball_limit2 = 0.25 * skin_ * skin_;
  const double layer_limit2 = 0.0625 * skin_ * skin_;  // (skin/4)²
  const double c = std::cos(elements_.shaft_angle), s = std::sin(elements_.shaft_angle);
  for (int race : {0, 1}) {
    Race& r = races_[race];
    const BondedBody& bb = *solid_;
    const double* px = bb.x().data();
    const double* py = bb.y().data();
    const bool inner = race == inner_race;
    // A layer particle in the race's frame (what to_race_frame does, with the shaft's angle
    // taken once for the whole layer rather than per particle).
    auto in_race_frame = [&](int i, double& lx, double& ly) {
      lx = px[i];
      ly = py[i];
      if (inner) {
        const double dx = lx - elements_.shaft_x, dy = ly - elements_.shaft_y;
        lx = c * dx + s * dy;
        ly = -s * dx + c * dy;
      }
    };
    // The layer's largest movement since the race's last rebuild: found by the threads
    // in the drift's pass, each on its own particles (after_drift), or here.
    double moved2 = 0.0;
    if (movement_fresh_)
      for (const LayerMovement& m : movement_) moved2 = std::max(moved2, m.moved2[race]);
    else
      moved2 = layer_movement(race, 0, std::ptrdiff_t(bb.size()));
    const bool race_moved = moved2 > layer_limit2;
    if (race_moved) {
      for (std::size_t k = 0; k < r.particle.size(); ++k)
        in_race_frame(r.particle[k], r.built_x[k], r.built_y[k]);
      for (std::size_t k = 0; k < r.by_index.size(); ++k)
        in_race_frame(r.by_index[k], r.by_index_built_x[k], r.by_index_built_y[k]);
    }
    for (int b = 0; b < geometry_.balls; ++b) {
      double lx, ly;
      elements_.to_race_frame(race, elements_.ball_x[b], elements_.ball_y[b], lx, ly);
      NeighbourList& list = lists_[race][b];
      const double dx = lx - list.built_x, dy = ly - list.built_y;
      if (race_moved || !list.built || dx * dx + dy * dy > ball_limit2) {
        rebuild_neighbour_list(list, r.angle, r.built_x, r.built_y, r.radius, r.window,
                               elements_.ball_radius, skin_, lx, ly, false);
        ++list_rebuilds_;
      }
    }
  }
  movement_fresh_ = false;
}

void ElasticBearing::kick(double h) {
  // Mass-proportional damping (static settling) acts on the balls, cage and shaft too, as
  // on the particles: all free bodies relax at the same rate.
  elements_.kick<true>(h, elastic_.global_damping * h);
  // The particles' half kicks: owed until the drift, which applies them in its own pass.
  if (kick_now_) {
    solid_->kick(h);
    kick_now_ = false;
  } else {
    pending_kick_ += h;
  }
}

void ElasticBearing::place_shaft_particles(std::ptrdiff_t begin, std::ptrdiff_t end) {
  const double c = std::cos(elements_.shaft_angle), s = std::sin(elements_.shaft_angle);
  // bore_ is in particle order (the inner ring's packing order).
  const auto first = std::lower_bound(bore_.begin(), bore_.end(), begin);
  for (std::size_t k = std::size_t(first - bore_.begin()); k < bore_.size() && bore_[k] < end;
       ++k) {
    const double rx = c * bore_ref_x_[k] - s * bore_ref_y_[k];
    const double ry = s * bore_ref_x_[k] + c * bore_ref_y_[k];
    solid_->set_driven_state(std::size_t(bore_[k]), elements_.shaft_x + rx, elements_.shaft_y + ry,
                             elements_.shaft_angle, c, s,
                             elements_.shaft_vx - elements_.shaft_w * ry,
                             elements_.shaft_vy + elements_.shaft_w * rx, elements_.shaft_w);
  }
}

void ElasticBearing::after_drift(void* self, std::ptrdiff_t begin, std::ptrdiff_t end, int thread,
                                 int /*threads*/) {
  ElasticBearing& bearing = *static_cast<ElasticBearing*>(self);
  bearing.place_shaft_particles(begin, end);
  LayerMovement& m = bearing.movement_[std::size_t(thread)];
  for (int race : {0, 1}) m.moved2[race] = bearing.layer_movement(race, begin, end);
}

void ElasticBearing::drift(double dt) {
  elements_.drift(dt, config_.drive);
  // The particles' kick and drift, then, on each thread's own particles, the shaft's
  // particles placed and the layers' movement found (for update_neighbours).
  movement_.assign(std::size_t(std::max(1, solid_->thread_count())), LayerMovement{});
  solid_->kick_and_drift(pending_kick_, dt, {&ElasticBearing::after_drift, this});
  pending_kick_ = 0.0;
  movement_fresh_ = true;
}

template <class Law, bool kFriction, bool kDamping, bool kApproach, bool kRecord>
void ElasticBearing::race_contacts(const Law& law, int race, double* ball_fx, double* ball_fy,
                                   double* ball_torque) {
  const int Z = geometry_.balls;
  const double dt = dt_;
  const double mu = config_.contact.friction;
  const bool stress = elastic_.stress;
  const RollingElements& e = elements_;
  const double rb = e.ball_radius;
  const Race& r = races_[race];
  BondedBody& bb = *solid_;
  const double* px = bb.x().data();
  const double* py = bb.y().data();
  const double* pvx = bb.vx().data();
  const double* pvy = bb.vy().data();
  const double* pw = bb.omega().data();
  const bool inner = race == inner_race;
  for (int b = 0; b < Z; ++b) {
    NeighbourList& list = lists_[race][b];
    const double xb = e.ball_x[b], yb = e.ball_y[b];
    const double vxb = e.ball_vx[b], vyb = e.ball_vy[b], wb = e.ball_w[b];
    BallRaceSums sums;
    double radial_load = 0.0;
    int count = 0;
    // ball_approach damping (docs/model.md §2.4): the ball's approach along its ray e_r to
    // the particle's material, the ring's rotation with the shaft taken out.
    const auto [ray_ox, ray_oy, erx, ery] = e.ball_ray(b, inner);
    const double spin = inner ? e.shaft_w : 0.0;
    // kFlat: the ball has a spall; its contacts take the flattened ball's geometry
    // (ball_flat.hpp), with the contact point's lever (rx, ry) from the ball's centre.
    auto contacts = [&]<bool kFlat>() {
      const std::size_t n = list.slot.size();
      for (std::size_t k = 0; k < n; ++k) {
        const int s = list.slot[k];
        const int i = r.particle[s];
        const double a = r.radius[s];
        FlatContact c;  // n: from the particle to the ball
        if constexpr (kFlat)
          c = flat_ball_contact(e.ball_flat[b], e.ball_angle[b], xb, yb, rb, px[i], py[i], a);
        else
          c = round_ball_contact(xb, yb, rb, px[i], py[i], a);
        if (c.open) {
          list.tangential[k] = 0.0;
          continue;
        }
        const double nx = c.nx, ny = c.ny, delta = c.delta, rx = c.rx, ry = c.ry;
        const double ball_arm = rb - 0.5 * delta, particle_arm = a - 0.5 * delta;
        // Contact point velocities: ball's minus particle's.
        double vx, vy;
        if constexpr (kFlat) {
          vx = vxb - wb * ry - (pvx[i] - pw[i] * ny * particle_arm);
          vy = vyb + wb * rx - (pvy[i] + pw[i] * nx * particle_arm);
        } else {
          vx = vxb + wb * ny * ball_arm - (pvx[i] - pw[i] * ny * particle_arm);
          vy = vyb - wb * nx * ball_arm - (pvy[i] + pw[i] * nx * particle_arm);
        }
        double vn = vx * nx + vy * ny;
        if constexpr (kApproach) {
          const double rel_x = vxb - pvx[i] - spin * (py[i] - ray_oy);
          const double rel_y = vyb - pvy[i] + spin * (px[i] - ray_ox);
          vn = (rel_x * erx + rel_y * ery) * (erx * nx + ery * ny);
        }
        const double vt = -vx * ny + vy * nx;
        const ContactForce f = contact_force<Law, kFriction, kDamping>(
            law, r.with_ball[s], mu, delta, vn, vt, dt, list.tangential[k]);
        const auto [Fx, Fy] = sums.add<kFlat>(f, c, ball_arm);
        bb.add_force(std::size_t(i), -Fx, -Fy, -particle_arm * f.tangential);
        if constexpr (kRecord) {
          const double cx = px[i] + nx * particle_arm, cy = py[i] + ny * particle_arm;
          radial_load += radial_load_share(race, f.normal, nx, ny, xb, yb);
          if (f.normal > 0.0) {
            ++count;
            micro_contacts_.push_back(
                {b, race, inner ? i - int(inner_first_) : i, f.normal, cx, cy});
          }
          if (stress)
            particle_loads_.push_back({i, -Fx, -Fy, nx * particle_arm, ny * particle_arm});
        }
      }
    };
    if (e.ball_flat[b].present)
      contacts.template operator()<true>();
    else
      contacts.template operator()<false>();
    ball_fx[b] = sums.fx;
    ball_fy[b] = sums.fy;
    ball_torque[b] = sums.torque;
    if constexpr (kRecord) record_race_load(race, b, radial_load, count);
  }
}

namespace {
template <class Law>
struct ContactsContext {
  ElasticBearing* bearing;
  const Law* law;
};
}  // namespace

template <class Law, bool kFriction, bool kDamping, bool kApproach>
void ElasticBearing::contacts_task(void* context, std::ptrdiff_t begin, std::ptrdiff_t end,
                                   int /*thread*/, int /*threads*/) {
  const auto& c = *static_cast<const ContactsContext<Law>*>(context);
  ElasticBearing& self = *c.bearing;
  BondedBody& bb = *self.solid_;
  // The shaft's particles of this share: their resultants, summed now into the shaft's
  // arrays (the shaft adds them up in bore order after the region).
  const auto first = std::lower_bound(self.bore_.begin(), self.bore_.end(), begin);
  const auto last = std::lower_bound(first, self.bore_.end(), end);
  bb.settle(std::span<const int>(first, last));
  for (auto k = std::size_t(first - self.bore_.begin()); k < std::size_t(last - self.bore_.begin());
       ++k)
    bb.resultant(std::size_t(self.bore_[k]), self.bore_fx_[k], self.bore_fy_[k], self.bore_tq_[k]);
  for (int race : {0, 1}) {
    const int anchor = self.races_[race].contact_anchor;
    if (begin <= anchor && anchor < end)
      self.race_contacts<Law, kFriction, kDamping, kApproach, false>(
          *c.law, race, self.race_fx_[race].data(), self.race_fy_[race].data(),
          self.race_torque_[race].data());
  }
}

template <class Law, bool kFriction, bool kDamping, bool kApproach, bool kRecord>
void ElasticBearing::forces(const Law& law) {
  const int Z = geometry_.balls;
  const double dt = dt_;
  const double mu = config_.contact.friction;
  // Bonds first: the contacts add to the resultants they leave.
  // A recording evaluation is followed by output reading velocities: the next half kick
  // is applied at once, and a half kick still owed (an evaluation outside the step, as at
  // the end of a run) is paid first, with the resultants it belongs to.
  if constexpr (kRecord) {
    if (pending_kick_ != 0.0) {
      solid_->kick(pending_kick_);
      pending_kick_ = 0.0;
    }
    kick_now_ = true;
  }
  // Outside a recording the resultants are deferred: each particle's is summed when a
  // contact or the shaft first needs it, the rest in the next drift's pass (the same sums).
  // The contacts and the shaft's particles are then done in the bond pass's parallel
  // region, each race and particle by the thread that moves it (contacts_task); a
  // recording does them here, in order, with its lists.
  if constexpr (kRecord) {
    solid_->compute_forces();
  } else {
    ContactsContext<Law> context{this, &law};
    solid_->compute_bond_loads(
        {&ElasticBearing::contacts_task<Law, kFriction, kDamping, kApproach>, &context});
  }
  RollingElements& e = elements_;
  e.begin_forces(config_);
  if constexpr (kRecord) {
    ++recordings_;
    begin_recording();
    particle_loads_.clear();
    for (int race = 0; race < 2; ++race)
      race_contacts<Law, kFriction, kDamping, kApproach, true>(
          law, race, race_fx_[race].data(), race_fy_[race].data(), race_torque_[race].data());
  }
  for (int race = 0; race < 2; ++race)
    for (int b = 0; b < Z; ++b) {
      e.ball_fx[b] += race_fx_[race][b];
      e.ball_fy[b] += race_fy_[race][b];
      e.ball_torque[b] += race_torque_[race][b];
    }

  e.ball_cage_forces<Law, kFriction, kDamping>(law, mu, dt, config_.effects.cage);

  // The shaft: the load, its own weight, and what the bonds pull on the particles it carries.
  e.load_shaft(config_, shaft_disk_mass_);
  double torque = 0.0;
  for (std::size_t k = 0; k < bore_.size(); ++k) {
    if constexpr (kRecord) {
      const int i = bore_[k];
      double fxi, fyi, tqi;
      solid_->resultant(std::size_t(i), fxi, fyi, tqi);
      e.shaft_fx += fxi;
      e.shaft_fy += fyi;
      const double rx = solid_->x()[i] - e.shaft_x, ry = solid_->y()[i] - e.shaft_y;
      torque += rx * fyi - ry * fxi + tqi;
    } else {
      e.shaft_fx += bore_fx_[k];
      e.shaft_fy += bore_fy_[k];
    }
  }
  // The torque the ring puts on the shaft (what the drive must overcome, with a sign).
  if constexpr (kRecord) finish_recording(torque);
}

template <class Law>
double ElasticBearing::potential_energy(const Law& law) const {
  double e = 0.0;
  for (int race = 0; race < 2; ++race) {
    const Race& r = races_[race];
    const BondedBody& bb = *solid_;
    for (int b = 0; b < geometry_.balls; ++b) {
      const NeighbourList& list = lists_[race][b];
      for (std::size_t k = 0; k < list.slot.size(); ++k) {
        const int s = list.slot[k], i = r.particle[s];
        const double delta = elements_.particle_overlap(b, bb.x()[i], bb.y()[i], r.radius[s]);
        e = add_contact_energy(law, r.with_ball[s], delta, list.tangential[k], e);
      }
    }
  }
  return elements_.add_ball_cage_energy(law, config_.effects.cage, e);
}

EnergyBreakdown ElasticBearing::energy() const {
  EnergyBreakdown e;
  // The shaft disk's translation (its imposed rotation is the drive's, not the system's);
  // the particles it carries are in the inner body's energy.
  e.kinetic = elements_.kinetic_energy(shaft_disk_mass_);
  const BondedEnergy particles = solid_->energy();
  e.kinetic += particles.kinetic;
  e.potential = kernels_.potential_energy(*this) + particles.elastic;
  return e;
}

std::size_t ElasticBearing::part_offset(int part) const {
  if (part == part_outer_ring) return 0;
  if (part == part_housing) return outer_ring_count_;
  return inner_first_;
}

const Packing& ElasticBearing::part_packing(int part) const {
  if (part == part_outer_ring) return ring_packing_[outer_race];
  if (part == part_inner_ring) return ring_packing_[inner_race];
  return housing_packing_;
}

void ElasticBearing::part_positions(int part, std::vector<double>& xy) const {
  const BondedBody& bb = *solid_;
  const std::size_t first = part_offset(part);
  const std::size_t n = part_size(part);
  xy.resize(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    xy[2 * k] = bb.x()[first + k];
    xy[2 * k + 1] = bb.y()[first + k];
  }
}

void ElasticBearing::part_displacements(int part, std::vector<double>& uv) const {
  const Packing& ref = part_packing(part);
  part_positions(part, uv);
  const double c = std::cos(elements_.shaft_angle), s = std::sin(elements_.shaft_angle);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    double lx = uv[2 * k], ly = uv[2 * k + 1];
    if (part == part_inner_ring) {
      const double dx = lx - elements_.shaft_x, dy = ly - elements_.shaft_y;
      lx = c * dx + s * dy;
      ly = -s * dx + c * dy;
    }
    uv[2 * k] = lx - ref.x[k];
    uv[2 * k + 1] = ly - ref.y[k];
  }
}

void ElasticBearing::part_stress(int part, std::vector<double>& stress,
                                 std::vector<double>& von_mises) {
  if (!elastic_.stress) throw std::logic_error("part_stress: the stress effect is off");
  if (stress_of_ != recordings_) {  // once per recording, for all parts (with φ = 1)
    love_weber_stress(*solid_, 1.0, particle_loads_, stress_);
    stress_of_ = recordings_;
  }
  const std::size_t first = part_offset(part), n = part_size(part);
  const double fraction = part == part_inner_ring ? inner_fraction_ : outer_fraction_;
  stress.resize(3 * n);
  von_mises.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    stress[3 * k] = fraction * stress_.xx[first + k];
    stress[3 * k + 1] = fraction * stress_.yy[first + k];
    stress[3 * k + 2] = fraction * stress_.xy[first + k];
    von_mises[k] = fraction * stress_.von_mises[first + k];
  }
}

void ElasticBearing::clamp_reaction(double& fx, double& fy) const {
  solid_->group_force(clamped_, fx, fy);
  fx = -fx;
  fy = -fy;
}

BondedBodyFacts ElasticBearing::bonded_facts() const {
  BondedBodyFacts facts;
  facts.bonds = solid_->bond_count();
  facts.coordination = solid_->mean_coordination();
  facts.clamped_particles = clamped_.size();
  facts.shaft_carried_particles = bore_.size();
  facts.shaft_mass = shaft_mass();
  clamp_reaction(facts.clamp_reaction_x, facts.clamp_reaction_y);
  facts.neighbour_list_rebuilds = list_rebuilds_;
  facts.cut_bonds = solid_->cut_bonds().size();
  return facts;
}

std::vector<int> ElasticBearing::crack_face_particles(int part) const {
  const std::size_t first = part_offset(part), n = part_size(part);
  std::vector<int> faces;
  for (const auto& [i, j] : solid_->cut_bonds())
    for (const int k : {i, j})
      if (std::size_t(k) >= first && std::size_t(k) < first + n) faces.push_back(int(k - first));
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

std::string ElasticBearing::check_state() const {
  if (std::string problem = elements_.check(geometry_, mean_particle_radius_); !problem.empty())
    return problem;
  // A ring particle that moved half a mean radius from its place has left the solid.
  const double mean = mean_particle_radius_;
  const double limit2 = 0.25 * mean * mean;
  std::ostringstream msg;
  const char* names[3] = {"outer ring", "inner ring", "housing"};
  std::vector<double> uv;
  for (int part : {part_outer_ring, part_inner_ring, part_housing}) {
    part_displacements(part, uv);
    for (std::size_t k = 0; k < uv.size() / 2; ++k) {
      const double u2 = uv[2 * k] * uv[2 * k] + uv[2 * k + 1] * uv[2 * k + 1];
      if (!(u2 <= limit2)) {
        msg << names[part] << " particle " << k
            << (std::isfinite(u2) ? " left its place by more than half a particle radius"
                                  : " has a non-finite position");
        return msg.str();
      }
    }
  }
  return {};
}

double ElasticBearing::estimate_critical_time_step() const {
  const ContactSettings& c = config_.contact;
  const double zeta = config_.effects.damping ? c.damping_ratio : 0.0;
  // Bonds alone (each body's Gershgorin bound, with the bonds' own damping).
  const double dt_bonds = solid_->spectral_time_step();
  // A layer particle under a ball: its bonds and the contact in parallel. For the power law
  // the contact's tangent stiffness is taken at the overlap carrying twice the load alone
  // (the rigid model's bound).
  const double load = std::max(1.0, 2.0 * std::hypot(config_.drive.load_x, config_.drive.load_y));
  const double N = c.exponent_used();
  auto tangent = [&](double k) {
    const double delta = std::pow(load / k, 1.0 / N);
    return N * k * std::pow(delta, N - 1.0);
  };
  double k_contact = 0.0, m_min = 1e300;
  for (int race : {0, 1}) {
    const Race& r = races_[race];
    for (std::size_t s = 0; s < r.particle.size(); ++s) {
      k_contact = std::max(k_contact, tangent(r.with_ball[s].k));
      m_min = std::min(m_min, solid_->mass()[r.particle[s]]);
    }
  }
  double limit = dt_bonds;
  if (k_contact > 0.0) {
    const double w_bonds = 2.0 / dt_bonds, w_contact = std::sqrt(k_contact / m_min);
    const double w = std::sqrt(w_bonds * w_bonds + w_contact * w_contact);
    limit = min_step(limit, damped_step_limit(w, zeta * w_contact / w));
  }
  // A ball on all the micro-contacts it can have (as the rigid model counts them) and two
  // cage elements; a cage element between two balls.
  {
    const double mean = mean_particle_radius_;
    const double delta_max = std::pow(load / std::max(1.0, k_contact), 1.0 / N);
    const double relative_radius =
        1.0 / (1.0 / elements_.ball_radius - 1.0 / geometry_.effective_outer_race_radius());
    const double per_race = micro_contacts_per_race(
        delta_max, relative_radius, mean,
        double(std::max(races_[0].particle.size(), races_[1].particle.size())));
    const double k_cage = tangent(elements_.ball_cage.k);
    const double k = 2 * per_race * k_contact + 2 * k_cage;
    const double w = std::sqrt(k / elements_.ball_mass);
    limit = min_step(limit, damped_step_limit(w, 0.0));
    const double track_mass =
        elements_.cage_inertia / (elements_.pitch_radius * elements_.pitch_radius);
    limit = min_step(limit, damped_step_limit(std::sqrt(2 * k_cage / track_mass), zeta));
  }
  // The shaft on the bonds to the particles it carries.
  {
    std::vector<char> carried(solid_->size(), 0);
    for (int i : bore_) carried[i] = 1;
    double k = 0.0;
    for (std::size_t b = 0; b < solid_->bond_count(); ++b) {
      if (carried[solid_->bond_i(b)] == carried[solid_->bond_j(b)]) continue;
      const BeamStiffness s = solid_->bond_stiffness(b);
      k += s.axial + 12.0 * s.bending / (s.length * s.length);
    }
    if (k > 0.0)
      limit = min_step(limit, damped_step_limit(std::sqrt(k / elements_.shaft_mass), 0.0));
  }
  return limit;
}

}  // namespace bearingsim::mechanics
