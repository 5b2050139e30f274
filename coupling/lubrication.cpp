#include "coupling/lubrication.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bearingsim::coupling {

namespace {
constexpr double pi = std::numbers::pi;
constexpr double vacuum_permittivity = 8.8541878128e-12;  // ε0 [F/m]
}  // namespace

ContactGeometry race_contact_geometry(double ball_radius, double race_radius, int race_curvature,
                                      double groove_conformity, double reduced_modulus_star) {
  if (!(ball_radius > 0.0) || !(race_radius > ball_radius))
    throw std::invalid_argument("lubrication: the race radius must exceed the ball radius");
  if (!(groove_conformity > 0.5))
    throw std::invalid_argument("lubrication: the groove conformity must be above 0.5");
  ContactGeometry g;
  g.radius_x = ball_radius * race_radius / (race_radius + race_curvature * ball_radius);
  const double groove = groove_conformity * 2.0 * ball_radius;
  g.radius_y = ball_radius * groove / (groove - ball_radius);
  g.modulus = 2.0 * reduced_modulus_star;
  return g;
}

double HertzEllipse::area() const {
  return pi * semi_major * semi_minor;
}

double ellipticity(const ContactGeometry& g) {
  return 1.0339 * std::pow(g.radius_y / g.radius_x, 0.636);
}

HertzEllipse hertz_ellipse(const ContactGeometry& g, double load) {
  HertzEllipse h;
  h.ellipticity = ellipticity(g);
  if (!(load > 0.0)) return h;
  const double integral = 1.0003 + 0.5968 * g.radius_x / g.radius_y;  // ℰ
  const double R = 1.0 / (1.0 / g.radius_x + 1.0 / g.radius_y);
  const double k = h.ellipticity;
  h.semi_major = std::cbrt(6.0 * k * k * integral * load * R / (pi * g.modulus));
  h.semi_minor = std::cbrt(6.0 * integral * load * R / (pi * k * g.modulus));
  return h;
}

FilmThickness hamrock_dowson(const Lubricant& lub, const ContactGeometry& g, double load,
                             double entrainment_speed) {
  if (!(load > 0.0)) throw std::invalid_argument("hamrock_dowson: the load must be positive");
  FilmThickness f;
  f.U = lub.viscosity * std::abs(entrainment_speed) / (g.modulus * g.radius_x);
  f.G = lub.pressure_viscosity * g.modulus;
  f.W = load / (g.modulus * g.radius_x * g.radius_x);
  f.k = ellipticity(g);
  if (f.U == 0.0) return f;  // a contact at rest entrains no oil
  const double Hc = 2.69 * std::pow(f.U, 0.67) * std::pow(f.G, 0.53) * std::pow(f.W, -0.067) *
                    (1.0 - 0.61 * std::exp(-0.73 * f.k));
  const double Hmin = 3.63 * std::pow(f.U, 0.68) * std::pow(f.G, 0.49) * std::pow(f.W, -0.073) *
                      (1.0 - std::exp(-0.68 * f.k));
  f.central = Hc * g.radius_x;
  f.minimum = Hmin * g.radius_x;
  return f;
}

double film_parameter(double minimum_film, double ball_roughness, double race_roughness) {
  const double sigma = std::hypot(ball_roughness, race_roughness);
  if (!(sigma > 0.0)) throw std::invalid_argument("film_parameter: the roughness must be > 0");
  return minimum_film / sigma;
}

const char* to_string(Regime regime) {
  switch (regime) {
    case Regime::boundary:
      return "boundary";
    case Regime::mixed:
      return "mixed";
    case Regime::full_film:
      return "full_film";
  }
  return "?";
}

Regime lubrication_regime(double lambda, const RegimeThresholds& t) {
  if (lambda < t.boundary_below) return Regime::boundary;
  if (lambda > t.full_film_above) return Regime::full_film;
  return Regime::mixed;
}

double asperity_load_fraction(double lambda, const RegimeThresholds& t) {
  if (lambda <= t.boundary_below) return 1.0;
  if (lambda >= t.full_film_above) return 0.0;
  const double x = (lambda - t.boundary_below) / (t.full_film_above - t.boundary_below);
  return 1.0 - x * x * (3.0 - 2.0 * x);
}

LubricatedContact lubricated_contact(const LubricationSettings& s, const ContactGeometry& g,
                                     double race_roughness, double load, double entrainment_speed,
                                     double metallic_conductance) {
  LubricatedContact c;
  c.load = load;
  c.entrainment_speed = entrainment_speed;
  if (!(load > 0.0)) return c;  // no contact: open, and no film to speak of
  c.film = hamrock_dowson(s.lubricant, g, load, entrainment_speed);
  c.lambda = film_parameter(c.film.minimum, s.ball_roughness, race_roughness);
  c.regime = lubrication_regime(c.lambda, s.thresholds);
  c.asperity_fraction = asperity_load_fraction(c.lambda, s.thresholds);
  c.hertz_area = hertz_ellipse(g, load).area();
  const double f = c.asperity_fraction;
  c.element.conductance = f * metallic_conductance;
  if (f < 1.0) {
    // Full film over the Hertz zone: a parallel-plate capacitor of gap h_c (plus the outer
    // zone) and the oil's resistance across the same gap.
    const double h = c.film.central;
    const double film_capacitance = (1.0 + s.outer_zone_factor) * vacuum_permittivity *
                                    s.lubricant.relative_permittivity * c.hertz_area / h;
    const double film_conductance = c.hertz_area / (s.lubricant.resistivity * h);
    c.element.conductance += (1.0 - f) * film_conductance;
    c.element.capacitance = (1.0 - f) * film_capacitance;
  }
  return c;
}

BearingKinematics bearing_kinematics(const mechanics::BearingModel& b) {
  BearingKinematics k;
  k.ball_x = b.ball_x();
  k.ball_y = b.ball_y();
  k.ball_vx = b.ball_vx();
  k.ball_vy = b.ball_vy();
  k.ball_spin = b.ball_spin();
  k.shaft_x = b.shaft_x();
  k.shaft_y = b.shaft_y();
  k.shaft_speed = b.shaft_speed();
  k.inner_race_radius = b.geometry().inner_race_radius;
  k.outer_race_radius = b.geometry().effective_outer_race_radius();
  k.ball_radius = b.geometry().ball_radius;
  return k;
}

double entrainment_speed(const BearingKinematics& k, int ball, int race) {
  const std::size_t i = std::size_t(ball);
  const bool inner = race == mechanics::inner_race;
  const double ox = inner ? k.shaft_x : 0.0, oy = inner ? k.shaft_y : 0.0;
  const double dx = k.ball_x[i] - ox, dy = k.ball_y[i] - oy;
  const double distance = std::hypot(dx, dy);
  if (!(distance > 0.0)) return 0.0;
  const double ex = dx / distance, ey = dy / distance;  // radial unit vector
  const double tx = -ey, ty = ex;                       // along the race, counter-clockwise
  const double race_radius = inner ? k.inner_race_radius : k.outer_race_radius;
  // The contact point P = O + R·e moves round O with the ball's orbital speed Ω.
  const double orbital = (dx * k.ball_vy[i] - dy * k.ball_vx[i]) / (distance * distance);
  const double point_speed = orbital * race_radius;
  // Ball surface at P: v_c + ω × (P − c), with P − c = (R − |d|)·e.
  const double ball_surface =
      tx * k.ball_vx[i] + ty * k.ball_vy[i] + k.ball_spin[i] * (race_radius - distance);
  const double race_surface = inner ? k.shaft_speed * race_radius : 0.0;
  return 0.5 * std::abs((ball_surface - point_speed) + (race_surface - point_speed));
}

}  // namespace bearingsim::coupling
