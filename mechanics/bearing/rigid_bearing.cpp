#include "mechanics/bearing/rigid_bearing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mechanics/bearing/race_search.hpp"

namespace bearingsim::mechanics {
namespace {

constexpr double pi = std::numbers::pi;

}  // namespace

RigidBearing::RigidBearing(const BearingConfig& config, Packing outer_ring, Packing inner_ring)
    : RollingBearing(config) {
  ring_packing_[outer_race] = std::move(outer_ring);
  ring_packing_[inner_race] = std::move(inner_ring);
  for (int race : {0, 1})
    if (ring_packing_[race].size() == 0)
      throw std::invalid_argument(race == 0 ? "the outer ring packing is empty"
                                            : "the inner ring packing is empty");
  const int Z = geometry_.balls;
  const double depth = geometry_.depth;
  double inner_ring_mass = 0.0;
  for (double r : ring_packing_[inner_race].radius)
    inner_ring_mass += pi * r * r * depth * config_.ring_material.density;
  elements_.shaft_mass = inner_ring_mass + config_.shaft_extra_mass;

  double mean_radius = 0.0;
  for (int race : {0, 1})
    for (double r : ring_packing_[race].radius) mean_radius += r;
  mean_radius /= double(ring_packing_[0].size() + ring_packing_[1].size());
  mean_particle_radius_ = mean_radius;
  skin_ = config_.neighbour_skin > 0.0 ? config_.neighbour_skin : mean_radius;

  build_race(outer_race, geometry_.effective_outer_race_radius(), false);
  build_race(inner_race, geometry_.inner_race_radius, true);
  for (int race : {0, 1}) lists_[race].assign(Z, NeighbourList{});

  select_kernels<RigidBearing>();
  critical_dt_ = estimate_critical_time_step();
  update_neighbours();
}

void RigidBearing::build_race(int race, double race_radius, bool particles_inside_race) {
  const Packing& p = ring_packing_[race];
  Race& r = races_[race];
  double mean = 0.0, max_r = 0.0;
  for (double a : p.radius) {
    mean += a;
    max_r = std::max(max_r, a);
  }
  mean /= double(p.size());
  // The race layer: particles whose surface lies within a few diameters of the race
  // circle. Deeper ones are out of any ball's reach (the watchdog stops a ball that
  // would go deeper than half this layer).
  const double layer = 6.0 * mean;
  std::vector<int> order;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i], p.y[i]);
    const double depth_below_race = particles_inside_race ? race_radius - (rho + p.radius[i])
                                                          : (rho - p.radius[i]) - race_radius;
    if (depth_below_race < layer) order.push_back(int(i));
  }
  std::vector<double> angle(p.size());
  for (int i : order) angle[i] = std::atan2(p.y[i], p.x[i]);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return angle[a] < angle[b]; });
  // The ring moves as one rigid body: the reduced mass of a ball–particle contact is the
  // ball's with the ring's (the fixed outer ring has infinite mass).
  const double ball_mass = elements_.ball_mass;
  const double body_mass = race == outer_race ? 0.0 : elements_.shaft_mass;
  const double reduced =
      body_mass > 0.0 ? ball_mass * body_mass / (ball_mass + body_mass) : ball_mass;
  for (int i : order) {
    r.local_x.push_back(p.x[i]);
    r.local_y.push_back(p.y[i]);
    r.radius.push_back(p.radius[i]);
    r.angle.push_back(angle[i]);
    r.packing_index.push_back(i);
    r.with_ball.push_back(ball_particle_constants(p.radius[i], reduced, race));
  }
  r.max_radius = max_r;
  const double reach = elements_.ball_radius + max_r + skin_;
  r.window = std::asin(std::min(1.0, reach / elements_.pitch_radius)) + 1e-3;
}

void RigidBearing::update_neighbours() {
  const double limit2 = 0.25 * skin_ * skin_;
  for (int race : {0, 1}) {
    const Race& r = races_[race];
    for (int b = 0; b < geometry_.balls; ++b) {
      double lx, ly;
      elements_.to_race_frame(race, elements_.ball_x[b], elements_.ball_y[b], lx, ly);
      NeighbourList& list = lists_[race][b];
      const double dx = lx - list.built_x, dy = ly - list.built_y;
      if (!list.built || dx * dx + dy * dy > limit2)
        rebuild_neighbour_list(list, r.angle, r.local_x, r.local_y, r.radius, r.window,
                               elements_.ball_radius, skin_, lx, ly, true);
    }
  }
}

void RigidBearing::kick(double h) {
  elements_.kick<false>(h);
}

void RigidBearing::drift(double dt) {
  elements_.drift(dt, config_.drive);
}

template <class Law, bool kFriction, bool kDamping, bool kApproach, bool kRecord, bool kOde>
void RigidBearing::forces(const Law& law) {
  RollingElements& e = elements_;
  const int Z = geometry_.balls;
  const double dt = dt_;
  const double mu = config_.contact.friction;
  e.begin_forces(config_);
  e.load_shaft(config_, e.shaft_mass);
  double shaft_torque = 0.0;
  if constexpr (kRecord) begin_recording();
  const double cs = std::cos(e.shaft_angle), sn = std::sin(e.shaft_angle);
  const double rb = e.ball_radius;

  for (int race = 0; race < 2; ++race) {
    const Race& r = races_[race];
    const bool inner = race == inner_race;
    for (int b = 0; b < Z; ++b) {
      NeighbourList& list = lists_[race][b];
      const double xb = e.ball_x[b], yb = e.ball_y[b];
      const double vxb = e.ball_vx[b], vyb = e.ball_vy[b], wb = e.ball_w[b];
      BallRaceSums sums;
      double radial_load = 0.0;
      int count = 0;
      // With ball_approach damping (docs/model.md §2.4) every contact's damper takes the
      // ball's approach to the race along its ray, (v_ball − v_race)·e_r, projected on its
      // normal: e_r·n · approach. The race's rotation is perpendicular to e_r.
      const auto [ray_ox, ray_oy, erx, ery] = e.ball_ray(b, inner);
      const double approach =
          (vxb - (inner ? e.shaft_vx : 0.0)) * erx + (vyb - (inner ? e.shaft_vy : 0.0)) * ery;
      // kFlat: the ball has a spall; its contacts take the flattened ball's geometry
      // (ball_flat.hpp), with the contact point's lever (rx, ry) from the ball's centre.
      auto contacts = [&]<bool kFlat>() {
        const std::size_t n = list.slot.size();
        for (std::size_t k = 0; k < n; ++k) {
          const int s = list.slot[k];
          double px = r.local_x[s], py = r.local_y[s];
          if (inner) {
            const double lx = px, ly = py;
            px = e.shaft_x + cs * lx - sn * ly;
            py = e.shaft_y + sn * lx + cs * ly;
          }
          FlatContact c;  // n: from the particle to the ball
          if constexpr (kFlat)
            c = flat_ball_contact(e.ball_flat[b], e.ball_angle[b], xb, yb, rb, px, py, r.radius[s]);
          else
            c = round_ball_contact(xb, yb, rb, px, py, r.radius[s]);
          if (c.open) {
            if constexpr (!kOde) list.tangential[k] = 0.0;  // the contact is open: its history goes
            continue;
          }
          const double nx = c.nx, ny = c.ny, delta = c.delta, rx = c.rx, ry = c.ry;
          const double ball_arm = rb - 0.5 * delta;
          // Velocity of the ball's contact point minus the ring's.
          double vx, vy;
          if constexpr (kFlat) {
            vx = vxb - wb * ry;
            vy = vyb + wb * rx;
          } else {
            vx = vxb + wb * ny * ball_arm;
            vy = vyb - wb * nx * ball_arm;
          }
          if (inner) {
            const double cx = px + nx * (r.radius[s] - 0.5 * delta) - e.shaft_x;
            const double cy = py + ny * (r.radius[s] - 0.5 * delta) - e.shaft_y;
            vx -= e.shaft_vx - e.shaft_w * cy;
            vy -= e.shaft_vy + e.shaft_w * cx;
          }
          const double vn = kApproach ? approach * (erx * nx + ery * ny) : vx * nx + vy * ny;
          const double vt = -vx * ny + vy * nx;
          ContactForce f;
          if constexpr (kOde) {
            const int i = kFriction ? list.ode_index[k] : -1;
            const double ut = i >= 0 ? ode_y_[i] : 0.0;
            double capped = ut;
            f = contact_force<Law, kFriction, kDamping>(law, r.with_ball[s], mu, delta, vn, vt, 0.0,
                                                        capped);
            // ut' = vt, except while sliding further the way it slides: the spring then
            // holds at its cap instead of winding up (the cap itself is restored when the
            // form is next prepared).
            if (i >= 0) ode_ydot_[i] = (capped != ut && vt * ut > 0.0) ? 0.0 : vt;
          } else {
            f = contact_force<Law, kFriction, kDamping>(law, r.with_ball[s], mu, delta, vn, vt, dt,
                                                        list.tangential[k]);
          }
          const auto [Fx, Fy] = sums.add<kFlat>(f, c, ball_arm);
          if constexpr (kRecord) {
            const double cx = px + nx * (r.radius[s] - 0.5 * delta);
            const double cy = py + ny * (r.radius[s] - 0.5 * delta);
            if (inner) shaft_torque -= (cx - e.shaft_x) * Fy - (cy - e.shaft_y) * Fx;
            radial_load += radial_load_share(race, f.normal, nx, ny, xb, yb);
            if (f.normal > 0.0) {
              ++count;
              micro_contacts_.push_back({b, race, r.packing_index[s], f.normal, cx, cy});
            }
          }
        }
      };
      if (e.ball_flat[b].present)
        contacts.template operator()<true>();
      else
        contacts.template operator()<false>();
      e.ball_fx[b] += sums.fx;
      e.ball_fy[b] += sums.fy;
      e.ball_torque[b] += sums.torque;
      if (inner) {
        e.shaft_fx -= sums.fx;
        e.shaft_fy -= sums.fy;
      }
      if constexpr (kRecord) record_race_load(race, b, radial_load, count);
    }
  }
  e.ball_cage_forces<Law, kFriction, kDamping, kOde>(law, mu, dt, config_.effects.cage, ode_y_,
                                                     ode_ydot_);
  if constexpr (kRecord) finish_recording(shaft_torque);
}

template <class Law>
double RigidBearing::potential_energy(const Law& law) const {
  const RollingElements& el = elements_;
  double e = 0.0;
  const double cs = std::cos(el.shaft_angle), sn = std::sin(el.shaft_angle);
  for (int race = 0; race < 2; ++race) {
    const Race& r = races_[race];
    for (int b = 0; b < geometry_.balls; ++b) {
      const NeighbourList& list = lists_[race][b];
      for (std::size_t k = 0; k < list.slot.size(); ++k) {
        const int s = list.slot[k];
        double px = r.local_x[s], py = r.local_y[s];
        if (race == inner_race) {
          const double lx = px, ly = py;
          px = el.shaft_x + cs * lx - sn * ly;
          py = el.shaft_y + sn * lx + cs * ly;
        }
        const double delta = el.particle_overlap(b, px, py, r.radius[s]);
        e = add_contact_energy(law, r.with_ball[s], delta, list.tangential[k], e);
      }
    }
  }
  return el.add_ball_cage_energy(law, config_.effects.cage, e);
}

EnergyBreakdown RigidBearing::energy() const {
  EnergyBreakdown e;
  e.kinetic = elements_.kinetic_energy(elements_.shaft_mass);
  e.potential = kernels_.potential_energy(*this);
  return e;
}

void RigidBearing::set_ball_velocity(int ball, double vx, double vy, double spin) {
  elements_.ball_vx.at(ball) = vx;
  elements_.ball_vy.at(ball) = vy;
  elements_.ball_w.at(ball) = spin;
}

void RigidBearing::set_static_configuration(double t, double shaft_x, double shaft_y,
                                            std::span<const double> ball_x,
                                            std::span<const double> ball_y) {
  RollingElements& e = elements_;
  const int Z = geometry_.balls;
  if (int(ball_x.size()) != Z || int(ball_y.size()) != Z)
    throw std::invalid_argument("set_static_configuration: one position per ball");
  e.time = t;
  e.shaft_angle = config_.drive.angle_at(t);
  e.shaft_w = 0.0;
  e.shaft_x = shaft_x;
  e.shaft_y = shaft_y;
  e.shaft_vx = e.shaft_vy = 0.0;
  for (int b = 0; b < Z; ++b) {
    e.ball_x[b] = ball_x[b];
    e.ball_y[b] = ball_y[b];
    e.ball_vx[b] = e.ball_vy[b] = e.ball_w[b] = 0.0;
  }
  std::fill(e.cage_w.begin(), e.cage_w.end(), 0.0);
  for (auto& pair : e.cage_tangential) pair = {0.0, 0.0};
  update_neighbours();
  for (auto& race_lists : lists_)
    for (NeighbourList& list : race_lists)
      std::fill(list.tangential.begin(), list.tangential.end(), 0.0);
}

std::string RigidBearing::check_state() const {
  return elements_.check(geometry_, mean_particle_radius_);
}

double RigidBearing::estimate_critical_time_step() const {
  // The worst case a body meets: every contact it can have at once, each at the overlap
  // that would carry the whole load alone (for the power law, whose stiffness grows with
  // overlap). The count of micro-contacts per race follows from the width of the zone in
  // which the ball's surface dips below the race's particle tips at that overlap.
  const ContactSettings& c = config_.contact;
  const double load = std::max(1.0, std::hypot(config_.drive.load_x, config_.drive.load_y) * 2.0);
  double kmax_particle = 0.0, mean_radius = 0.0;
  std::size_t count = 0;
  for (int race : {0, 1}) {
    for (const PairConstants& p : races_[race].with_ball)
      kmax_particle = std::max(kmax_particle, p.k);
    for (double a : races_[race].radius) mean_radius += a;
    count += races_[race].radius.size();
  }
  mean_radius /= double(std::max<std::size_t>(1, count));
  const double N = c.exponent_used();
  auto tangent = [&](double k) {
    const double delta = std::pow(load / k, 1.0 / N);
    return N * k * std::pow(delta, N - 1.0);
  };
  const double delta_max = std::pow(load / kmax_particle, 1.0 / N);
  const double relative_radius =
      1.0 / (1.0 / elements_.ball_radius - 1.0 / geometry_.effective_outer_race_radius());
  const double per_race =
      micro_contacts_per_race(delta_max, relative_radius, mean_radius,
                              double(std::max(races_[0].radius.size(), races_[1].radius.size())));
  const double k_particle = tangent(kmax_particle);
  const double k_cage = tangent(elements_.ball_cage.k);
  const double zeta = config_.effects.damping ? c.damping_ratio : 0.0;
  const double kt_ratio = races_[0].with_ball.empty() ? 0.8 : races_[0].with_ball[0].kt_ratio;

  double limit = 1e300;
  auto body = [&](double stiffness_sum, double inertia, double damping_sum) {
    const double omega = std::sqrt(stiffness_sum / inertia);
    const double z = damping_sum / (2.0 * std::sqrt(stiffness_sum * inertia));
    limit = min_step(limit, damped_step_limit(omega, z));
  };
  // Ball, translation: its micro-contacts on both races and two cage elements.
  {
    const double ring_reduced = elements_.ball_mass;
    const double k = 2 * per_race * k_particle + 2 * k_cage;
    const double cdamp = zeta * (2 * per_race * 2.0 * std::sqrt(k_particle * ring_reduced) +
                                 2 * 2.0 * std::sqrt(k_cage * elements_.ball_mass));
    body(k, elements_.ball_mass, cdamp);
    // Spin: tangential springs at the ball's radius against J = 2/5 m r².
    if (config_.effects.friction) {
      const double kr = kt_ratio * k * elements_.ball_radius * elements_.ball_radius;
      body(kr, elements_.ball_inertia,
           cdamp * std::sqrt(kt_ratio) * elements_.ball_radius * elements_.ball_radius);
    }
  }
  // Cage element along its track, between two balls.
  {
    const double track_mass =
        elements_.cage_inertia / (elements_.pitch_radius * elements_.pitch_radius);
    const double reduced = elements_.ball_mass * track_mass / (elements_.ball_mass + track_mass);
    body(2 * k_cage, track_mass, zeta * 2 * 2.0 * std::sqrt(k_cage * reduced));
  }
  // Shaft: all balls' inner micro-contacts at once.
  {
    const double reduced =
        elements_.ball_mass * elements_.shaft_mass / (elements_.ball_mass + elements_.shaft_mass);
    const double n = double(geometry_.balls * per_race);
    body(n * k_particle, elements_.shaft_mass, zeta * n * 2.0 * std::sqrt(k_particle * reduced));
  }
  return limit;
}

}  // namespace bearingsim::mechanics
