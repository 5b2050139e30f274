// What the coupling benchmarks share: a 6208's nine balls in pure rolling at 500 rad/s on
// the pitch circle (the kinematics a film needs) and its lubricated contacts' geometry.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "coupling/bearing_circuit.hpp"

namespace bearingsim::bench {

struct Rolling6208 {
  static constexpr double inner_race = 0.024, outer_race = 0.0366, ball_radius = 0.0063;
  static constexpr double shaft_speed = 500.0;
  std::vector<double> x, y, vx, vy, spin;

  Rolling6208() : x(9), y(9), vx(9), vy(9) {
    const double pitch = 0.5 * (inner_race + outer_race);
    const double cage = shaft_speed * inner_race / (2 * pitch);  // pure rolling
    spin.assign(9, -cage * pitch / ball_radius);
    for (int b = 0; b < 9; ++b) {
      const double psi = -std::numbers::pi / 2 + 2 * std::numbers::pi * b / 9;
      x[b] = pitch * std::cos(psi);
      y[b] = pitch * std::sin(psi);
      vx[b] = -cage * pitch * std::sin(psi);
      vy[b] = cage * pitch * std::cos(psi);
    }
  }
  coupling::BearingKinematics kinematics() const {
    return {x, y, vx, vy, spin, 0.0, 0.0, shaft_speed, inner_race, outer_race, ball_radius};
  }
  // ISO VG 68 of the given viscosity [Pa·s] between steel races (conformity 0.52) of
  // roughness 0.1 µm and balls of 0.05 µm.
  static coupling::FilmModel film(double viscosity, const mechanics::Material& steel) {
    coupling::FilmModel film;
    film.settings.lubricant = {"iso_vg68", viscosity, 2.2e-8, 2.2, 1e10};
    film.settings.ball_roughness = 5e-8;
    film.settings.inner_race_roughness = film.settings.outer_race_roughness = 1e-7;
    const double modulus = coupling::reduced_modulus(steel, steel);
    film.inner = coupling::race_contact_geometry(ball_radius, inner_race, +1, 0.52, modulus);
    film.outer = coupling::race_contact_geometry(ball_radius, outer_race, -1, 0.52, modulus);
    return film;
  }
};

}  // namespace bearingsim::bench
