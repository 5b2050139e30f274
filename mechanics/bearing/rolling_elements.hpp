// The bodies both bearing models share (docs/model.md §15): Z balls
// (3 DOF), Z cage elements (1 DOF, ψ on the pitch circle, turning with the cage about the
// centre) and the shaft (free to translate, turned at the drive's speed), as one structure
// of arrays with their kick, drift, kinetic energy, ball angles, shaft deflection and
// applied load, and the ball–cage contacts (one templated loop and its energy). The races
// are the models' own.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "mechanics/bearing/ball_flat.hpp"
#include "mechanics/bearing/bearing_config.hpp"
#include "mechanics/contact/contact_law.hpp"

namespace bearingsim::mechanics {

inline double sphere_mass(double radius, double density) {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
}

// Stable step of a damped oscillator under the explicit scheme: 2/ω·(sqrt(1+ζ²) − ζ).
inline double damped_step_limit(double omega, double zeta) {
  return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

// The smaller of a step limit and another body's: a NaN (a stiffness beyond double's range,
// at a load near 1e308 N) leaves no stable step, 0, instead of being passed over by std::min.
inline double min_step(double limit, double step) {
  return std::isnan(step) ? 0.0 : std::min(limit, step);
}

// The deepest a ball may sink into a race, in mean particle radii: half the race layer
// (docs/model.md §2.5); deeper, the watchdog stops the run.
constexpr double kDeepestBallSink = 3.0;

// The micro-contacts a ball can have on one race at once (docs/model.md §5.2): the particles
// whose tips its surface dips below at overlap `overlap`, a zone of half-width
// sqrt(2·R·δ) plus a particle, counted in particle diameters. δ is taken no deeper than a
// ball may sink (kDeepestBallSink) and the count is never more than the race layer holds,
// in double: the count, and so the stable step, is monotonic and finite at any load.
inline double micro_contacts_per_race(double overlap, double relative_radius, double mean_radius,
                                      double layer_particles) {
  const double depth = std::min(overlap, kDeepestBallSink * mean_radius);
  const double half_width = std::sqrt(2.0 * relative_radius * depth) + mean_radius;
  return std::min(2.0 * std::ceil(half_width / (2.0 * mean_radius)) + 1.0, layer_particles);
}

// a in (−π, π].
inline double principal_angle(double a) {
  constexpr double pi = std::numbers::pi;
  while (a > pi) a -= 2.0 * pi;
  while (a <= -pi) a += 2.0 * pi;
  return a;
}

// e plus a contact's spring energy: the normal law's at overlap delta (none when open) and
// the tangential spring ut's, ½·kt·ut², in that order.
template <class Law>
double add_contact_energy(const Law& law, const PairConstants& pair, double delta, double ut,
                          double e) {
  if (delta <= 0.0) return e;
  e += law.energy(pair.k, delta);
  const double kt = pair.kt_ratio * law.tangent(pair.k, delta);
  e += 0.5 * kt * ut * ut;
  return e;
}

// One ball's contacts with one race's particles, summed as both bearing models' contact
// loops need them: the force on the ball in world components and its torque about the
// ball's centre. A spalled ball's force acts at the contact point's lever (rx, ry); a round
// ball's tangential force at its arm r_b − δ/2 (docs/model.md §2.5, §10.2).
struct BallRaceSums {
  double fx = 0.0, fy = 0.0, torque = 0.0;
  struct WorldForce {
    double x, y;
  };
  // Adds one contact's force (normal along c's n, from the particle to the ball) and
  // returns it in world components: what the particle takes back with the opposite sign.
  template <bool kFlat>
  WorldForce add(const ContactForce& f, const FlatContact& c, double ball_arm) {
    const double Fx = f.normal * c.nx - f.tangential * c.ny;
    const double Fy = f.normal * c.ny + f.tangential * c.nx;
    fx += Fx;
    fy += Fy;
    if constexpr (kFlat)
      torque += c.rx * Fy - c.ry * Fx;
    else
      torque -= ball_arm * f.tangential;
    return {Fx, Fy};
  }
};

struct RollingElements {
  // Masses from the materials; balls at ψ = phase + 2πk/Z from the load direction, cage
  // elements half-way between them, all on the pitch circle and at rest. The shaft's mass
  // is the model's (set_shaft_mass).
  explicit RollingElements(const BearingConfig& config);

  // --- constants ------------------------------------------------------------------------
  int count = 0;  // Z: balls, and cage elements
  double ball_radius = 0.0, ball_mass = 0.0, ball_inertia = 0.0;
  // A cage element's generalised inertia: its own plus m·R_pitch² (it turns with the cage).
  double cage_radius = 0.0, cage_mass = 0.0, cage_inertia = 0.0, pitch_radius = 0.0;
  double load_direction = 0.0;  // [rad] world angle ψ is measured from
  PairConstants ball_cage;
  double shaft_mass = 0.0;  // what the shaft's kick moves (the model's)
  // Per ball: its flat, if it has a spall (config.ball_spalls); such a ball's race contacts
  // take the general geometry of ball_flat.hpp, the others the round ball's.
  std::vector<BallFlat> ball_flat;

  // --- state ----------------------------------------------------------------------------
  std::vector<double> ball_x, ball_y, ball_angle, ball_vx, ball_vy, ball_w;
  std::vector<double> ball_fx, ball_fy, ball_torque;
  std::vector<double> cage_psi, cage_w, cage_torque;
  std::vector<std::array<double, 2>> cage_tangential;  // ut with cage b−1 and cage b
  std::vector<std::array<int, 2>> cage_ode_index;      // where an ODE form holds them, or −1
  double shaft_x = 0.0, shaft_y = 0.0, shaft_vx = 0.0, shaft_vy = 0.0;
  double shaft_fx = 0.0, shaft_fy = 0.0, shaft_angle = 0.0, shaft_w = 0.0;
  double time = 0.0;

  // velocities += accelerations·h; with kDamped, less rate_h·velocity (mass-proportional
  // damping, rate_h = rate·h).
  template <bool kDamped>
  void kick(double h, double rate_h = 0.0);
  // positions += velocities·dt; time += dt; the shaft's angle and speed from the drive.
  void drift(double dt, const Drive& drive);
  // Balls (translation and spin), cage, and the shaft's translation with the mass given.
  double kinetic_energy(double shaft_translating_mass) const;
  double ball_psi(int ball) const {
    return principal_angle(std::atan2(ball_y[ball], ball_x[ball]) - load_direction);
  }
  // Shaft displacement along the load direction [m] (δr of the theory).
  double shaft_deflection(const Drive& drive) const;
  double applied_load_x(const Drive& drive) const { return drive.load_x_at(time); }
  double applied_load_y(const Drive& drive) const { return drive.load_y_at(time); }
  double mean_cage_speed() const;
  // A world point in a race's frame: the world for the outer race, the shaft's turning
  // frame for the inner one.
  void to_race_frame(int race, double wx, double wy, double& lx, double& ly) const;

  // Start of a force evaluation: ball and cage resultants zeroed, then gravity and (with
  // effects.centrifugal off) the cancelled centrifugal load on the balls.
  void begin_forces(const BearingConfig& config);
  // The shaft's resultant before its contacts: the applied load and, with gravity, the
  // weight of `weighed_mass`.
  void load_shaft(const BearingConfig& config, double weighed_mass);
  // Ball b sits between cage elements b−1 and b on the closed chain. kOde: the springs are
  // read from ode_y at cage_ode_index and their rates written to ode_ydot, the own springs
  // left alone (an ODE form's right-hand side).
  template <class Law, bool kFriction, bool kDamping, bool kOde = false>
  void ball_cage_forces(const Law& law, double mu, double dt, bool cage_on,
                        const double* ode_y = nullptr, double* ode_ydot = nullptr);
  // e plus the ball–cage contacts' spring energy (added in the order of the contacts).
  template <class Law>
  double add_ball_cage_energy(const Law& law, bool cage_on, double e) const;
  // Overlap of ball b with a race particle of radius `radius` at (px, py): through its flat
  // where the ball has one (docs/model.md, ball spalls), else of two disks. For the energy;
  // the force loops take the contact's normal and arms from the same geometry.
  double particle_overlap(int b, double px, double py, double radius) const {
    return ball_flat[b].present ? flat_ball_contact(ball_flat[b], ball_angle[b], ball_x[b],
                                                    ball_y[b], ball_radius, px, py, radius)
                                      .delta
                                : ball_radius + radius - std::hypot(ball_x[b] - px, ball_y[b] - py);
  }

  // Ball b's ray from the race body's centre (the shaft's for the inner race, the origin for
  // the outer) as ball_approach damping uses it (docs/model.md §2.4): the origin and the
  // unit vector e_r towards the ball.
  struct BallRay {
    double ox, oy, erx, ery;
  };
  BallRay ball_ray(int b, bool inner) const {
    const double ox = inner ? shaft_x : 0.0, oy = inner ? shaft_y : 0.0;
    const double length = std::hypot(ball_x[b] - ox, ball_y[b] - oy);
    return {ox, oy, (ball_x[b] - ox) / length, (ball_y[b] - oy) / length};
  }

  // The watchdog: empty when all is well, else a description naming the element. A ball
  // may sink into a race by three mean particle radii (half the race layer searched).
  std::string check(const BearingGeometry& geometry, double mean_particle_radius) const;
};

template <bool kDamped>
void RollingElements::kick(double h, double rate_h) {
  auto add = [rate_h](double& v, double dv) {
    if constexpr (kDamped)
      v += dv - rate_h * v;
    else
      v += dv;
  };
  const int Z = count;
  const double inv_m = h / ball_mass, inv_j = h / ball_inertia;
  for (int b = 0; b < Z; ++b) {
    add(ball_vx[b], ball_fx[b] * inv_m);
    add(ball_vy[b], ball_fy[b] * inv_m);
    add(ball_w[b], ball_torque[b] * inv_j);
  }
  const double inv_c = h / cage_inertia;
  for (int c = 0; c < Z; ++c) add(cage_w[c], cage_torque[c] * inv_c);
  add(shaft_vx, shaft_fx * h / shaft_mass);
  add(shaft_vy, shaft_fy * h / shaft_mass);
}

template <class Law, bool kFriction, bool kDamping, bool kOde>
void RollingElements::ball_cage_forces(const Law& law, double mu, double dt, bool cage_on,
                                       const double* ode_y, double* ode_ydot) {
  const int Z = count;
  const double rb = ball_radius, rc = cage_radius, R = pitch_radius;
  const int cage_balls = cage_on ? Z : 0;
  for (int b = 0; b < cage_balls; ++b) {
    for (int side = 0; side < 2; ++side) {
      const int c = side == 0 ? (b + Z - 1) % Z : b;
      const double cpsi = std::cos(cage_psi[c]), spsi = std::sin(cage_psi[c]);
      const double cx = R * cpsi, cy = R * spsi;
      const double dx = ball_x[b] - cx, dy = ball_y[b] - cy;
      const double rsum = rb + rc;
      const double d2 = dx * dx + dy * dy;
      double& ut = cage_tangential[b][side];
      if (d2 >= rsum * rsum) {
        if constexpr (!kOde) ut = 0.0;
        continue;
      }
      const double d = std::sqrt(d2);
      const double nx = dx / d, ny = dy / d;
      const double delta = rsum - d;
      const double ball_arm = rb - 0.5 * delta, cage_arm = rc - 0.5 * delta;
      const double w = cage_w[c];
      // The cage element's contact point turns with the cage about the bearing centre.
      const double qx = cx + nx * cage_arm, qy = cy + ny * cage_arm;
      const double vx = ball_vx[b] + ball_w[b] * ny * ball_arm - (-w * qy);
      const double vy = ball_vy[b] - ball_w[b] * nx * ball_arm - (w * qx);
      const double vn = vx * nx + vy * ny;
      const double vt = -vx * ny + vy * nx;
      ContactForce f;
      if constexpr (kOde) {
        const int i = kFriction ? cage_ode_index[b][side] : -1;
        const double u = i >= 0 ? ode_y[i] : 0.0;
        double capped = u;
        f = contact_force<Law, kFriction, kDamping>(law, ball_cage, mu, delta, vn, vt, 0.0, capped);
        // u' = vt, except while sliding further the way it slides (the spring holds at
        // its cap; the form's next preparation restores the cap itself).
        if (i >= 0) ode_ydot[i] = (capped != u && vt * u > 0.0) ? 0.0 : vt;
      } else {
        f = contact_force<Law, kFriction, kDamping>(law, ball_cage, mu, delta, vn, vt, dt, ut);
      }
      const double Fx = f.normal * nx - f.tangential * ny;
      const double Fy = f.normal * ny + f.tangential * nx;
      ball_fx[b] += Fx;
      ball_fy[b] += Fy;
      ball_torque[b] -= ball_arm * f.tangential;
      cage_torque[c] -= qx * Fy - qy * Fx;
    }
  }
}

template <class Law>
double RollingElements::add_ball_cage_energy(const Law& law, bool cage_on, double e) const {
  const int cage_balls = cage_on ? count : 0;
  for (int b = 0; b < cage_balls; ++b) {
    for (int side = 0; side < 2; ++side) {
      const int c = side == 0 ? (b + count - 1) % count : b;
      const double cx = pitch_radius * std::cos(cage_psi[c]);
      const double cy = pitch_radius * std::sin(cage_psi[c]);
      const double delta = ball_radius + cage_radius - std::hypot(ball_x[b] - cx, ball_y[b] - cy);
      e = add_contact_energy(law, ball_cage, delta, cage_tangential[b][side], e);
    }
  }
  return e;
}

}  // namespace bearingsim::mechanics
