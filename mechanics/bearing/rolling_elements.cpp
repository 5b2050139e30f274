#include "mechanics/bearing/rolling_elements.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

#include "mechanics/bearing/body_forces.hpp"

namespace bearingsim::mechanics {

RollingElements::RollingElements(const BearingConfig& config) {
  constexpr double pi = std::numbers::pi;
  const BearingGeometry& g = config.geometry;
  const int Z = count = g.balls;
  ball_radius = g.ball_radius;
  cage_radius = g.cage_radius;
  pitch_radius = g.pitch_radius();
  ball_mass = sphere_mass(ball_radius, config.ball_material.density);
  ball_inertia = 0.4 * ball_mass * ball_radius * ball_radius;
  cage_mass = sphere_mass(cage_radius, config.cage_material.density);
  cage_inertia =
      0.4 * cage_mass * cage_radius * cage_radius + cage_mass * pitch_radius * pitch_radius;
  {
    const double E =
        pair_modulus(config.ball_material.youngs_modulus, config.cage_material.youngs_modulus);
    const double kn = linear_normal_stiffness(E, ball_radius, cage_radius);
    const double cage_track_mass = cage_inertia / (pitch_radius * pitch_radius);
    const double reduced = ball_mass * cage_track_mass / (ball_mass + cage_track_mass);
    ball_cage.k = law_stiffness(config.contact, kn);
    ball_cage.sqrt_k = std::sqrt(ball_cage.k);
    ball_cage.kt_ratio = tangential_stiffness_ratio(
        0.5 * (config.ball_material.poisson_ratio + config.cage_material.poisson_ratio));
    ball_cage.damp_coef = 2.0 * config.contact.damping_ratio * std::sqrt(reduced);
  }
  for (auto* v : {&ball_x, &ball_y, &ball_angle, &ball_vx, &ball_vy, &ball_w, &ball_fx, &ball_fy,
                  &ball_torque, &cage_psi, &cage_w, &cage_torque})
    v->assign(Z, 0.0);
  cage_tangential.assign(Z, {0.0, 0.0});
  cage_ode_index.assign(Z, {-1, -1});
  // ψ is measured from the load direction (ψ = 0 is the "south pole" for Fr along −y).
  load_direction = config.drive.load_direction();
  for (int k = 0; k < Z; ++k) {
    const double psi = config.ball_phase + 2.0 * pi * k / Z;
    ball_x[k] = pitch_radius * std::cos(load_direction + psi);
    ball_y[k] = pitch_radius * std::sin(load_direction + psi);
    cage_psi[k] = load_direction + psi + pi / Z;  // cage angle in the world frame
  }
  ball_flat.assign(Z, BallFlat{});
  for (const BallSpall& spall : config.ball_spalls) {
    if (spall.ball < 0 || spall.ball >= Z)
      throw std::invalid_argument("ball spall on ball " + std::to_string(spall.ball) +
                                  ": the bearing has balls 0.." + std::to_string(Z - 1));
    if (ball_flat[spall.ball].present)
      throw std::invalid_argument("ball " + std::to_string(spall.ball) +
                                  " has two spalls (one per ball)");
    if (!(spall.width > 0.0) || !(spall.depth > 0.0) || !(spall.depth < ball_radius))
      throw std::invalid_argument(
          "ball spall: width and depth must be positive, depth below "
          "the ball radius");
    // ball_angle is 0 at t = 0: the flat's normal is then at the spall's angle from the load
    // direction.
    ball_flat[spall.ball] =
        ball_flat_of_pit(ball_radius, load_direction + spall.angle, spall.width, spall.depth);
  }
}

void RollingElements::drift(double dt, const Drive& drive) {
  const int Z = count;
  for (int b = 0; b < Z; ++b) {
    ball_x[b] += ball_vx[b] * dt;
    ball_y[b] += ball_vy[b] * dt;
    ball_angle[b] += ball_w[b] * dt;
  }
  for (int c = 0; c < Z; ++c) cage_psi[c] += cage_w[c] * dt;
  shaft_x += shaft_vx * dt;
  shaft_y += shaft_vy * dt;
  time += dt;
  shaft_angle = drive.angle_at(time);
  shaft_w = drive.speed_at(time);
}

double RollingElements::kinetic_energy(double shaft_translating_mass) const {
  double e = 0.0;
  for (int b = 0; b < count; ++b)
    e += 0.5 * ball_mass * (ball_vx[b] * ball_vx[b] + ball_vy[b] * ball_vy[b]) +
         0.5 * ball_inertia * ball_w[b] * ball_w[b];
  for (int c = 0; c < count; ++c) e += 0.5 * cage_inertia * cage_w[c] * cage_w[c];
  e += 0.5 * shaft_translating_mass * (shaft_vx * shaft_vx + shaft_vy * shaft_vy);
  return e;
}

double RollingElements::shaft_deflection(const Drive& drive) const {
  const double lx = drive.load_x, ly = drive.load_y;
  const double norm = std::hypot(lx, ly);
  if (norm == 0.0) return -shaft_y;
  return (shaft_x * lx + shaft_y * ly) / norm;
}

double RollingElements::mean_cage_speed() const {
  double s = 0.0;
  for (double w : cage_w) s += w;
  return s / double(cage_w.size());
}

void RollingElements::to_race_frame(int race, double wx, double wy, double& lx, double& ly) const {
  if (race == 0) {  // the outer race: the world
    lx = wx;
    ly = wy;
    return;
  }
  const double dx = wx - shaft_x, dy = wy - shaft_y;
  const double c = std::cos(shaft_angle), s = std::sin(shaft_angle);
  lx = c * dx + s * dy;
  ly = -s * dx + c * dy;
}

void RollingElements::begin_forces(const BearingConfig& config) {
  const int Z = count;
  std::fill(ball_fx.begin(), ball_fx.end(), 0.0);
  std::fill(ball_fy.begin(), ball_fy.end(), 0.0);
  std::fill(ball_torque.begin(), ball_torque.end(), 0.0);
  std::fill(cage_torque.begin(), cage_torque.end(), 0.0);
  if (config.effects.gravity) {
    const double g = config.drive.gravity;
    for (int b = 0; b < Z; ++b) ball_fy[b] -= ball_mass * g;
    for (int c = 0; c < Z; ++c)
      cage_torque[c] -= cage_mass * g * pitch_radius * std::cos(cage_psi[c]);
  }
  if (!config.effects.centrifugal)
    cancel_centrifugal_load(ball_mass, ball_x, ball_y, ball_vx, ball_vy, ball_fx, ball_fy);
}

void RollingElements::load_shaft(const BearingConfig& config, double weighed_mass) {
  shaft_fx = applied_load_x(config.drive);
  shaft_fy = applied_load_y(config.drive);
  if (config.effects.gravity) shaft_fy -= weighed_mass * config.drive.gravity;
}

std::string RollingElements::check(const BearingGeometry& g, double mean) const {
  // A ball may sink into a race by at most half the race layer before it could pass
  // particles that are not in its neighbour search: past that, the run is wrong.
  const double rmin = g.inner_race_radius + g.ball_radius - kDeepestBallSink * mean;
  const double rmax = g.effective_outer_race_radius() - g.ball_radius + kDeepestBallSink * mean;
  auto finite = [](double v) { return std::isfinite(v); };
  // Nothing in a bearing moves faster than sound in steel (~5.9 km/s): a speed beyond is a
  // run that has blown up, whatever its positions still say.
  constexpr double kMaxSpeed = 5000.0;  // [m/s]
  std::ostringstream msg;
  for (std::size_t b = 0; b < ball_x.size(); ++b) {
    if (!finite(ball_x[b]) || !finite(ball_y[b]) || !finite(ball_vx[b]) || !finite(ball_vy[b]) ||
        !finite(ball_w[b])) {
      msg << "ball " << b << " has a non-finite position or velocity";
      return msg.str();
    }
    if (std::hypot(ball_vx[b], ball_vy[b]) > kMaxSpeed) {
      msg << "ball " << b << " moves faster than " << kMaxSpeed << " m/s";
      return msg.str();
    }
    const double rho_outer = std::hypot(ball_x[b], ball_y[b]);
    const double rho_inner = std::hypot(ball_x[b] - shaft_x, ball_y[b] - shaft_y);
    if (rho_outer > rmax || rho_inner < rmin) {
      msg << "ball " << b << " left the bearing (sank "
          << (rho_outer > rmax ? "into the outer race" : "into the inner race")
          << " deeper than its particles' layer)";
      return msg.str();
    }
  }
  for (std::size_t c = 0; c < cage_psi.size(); ++c)
    if (!finite(cage_psi[c]) || !finite(cage_w[c])) {
      msg << "cage element " << c << " has a non-finite position or speed";
      return msg.str();
    }
  if (!finite(shaft_x) || !finite(shaft_y) || !finite(shaft_vx) || !finite(shaft_vy))
    return "the shaft has a non-finite position or velocity";
  // The shaft rides on the balls: off centre by more than a ball radius it has left them.
  if (std::hypot(shaft_x, shaft_y) > g.ball_radius)
    return "the shaft left the bearing (more than a ball radius off centre)";
  if (std::hypot(shaft_vx, shaft_vy) > kMaxSpeed) return "the shaft moves faster than 5000 m/s";
  return {};
}

}  // namespace bearingsim::mechanics
