// What the coupling tests share: the 6208's ball–race contacts of steel and an independent
// complete elliptic integral, so that each test compares the library against the same bearing
// and the same closed form.
#pragma once

#include <cmath>
#include <numbers>

#include "coupling/bearing_circuit.hpp"

namespace bearingsim::coupling::test {

// K(e) = π/(2·AGM(1, √(1 − e²))): independent of std::comp_ellint_1.
inline double agm_elliptic_k(double e) {
  double a = 1.0, b = std::sqrt(1.0 - e * e);
  for (int i = 0; i < 40; ++i) {
    const double m = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = m;
  }
  return std::numbers::pi / (2.0 * a);
}

// The 6208's races (ball 6.3 mm, races 24 and 36.6 mm, conformity 0.52) for balls and rings
// of `steel` (only its elastic constants enter the geometry).
inline ContactGeometry race_6208(bool inner, const mechanics::Material& steel) {
  return race_contact_geometry(0.0063, inner ? 0.024 : 0.0366, inner ? +1 : -1, 0.52,
                               reduced_modulus(steel, steel));
}

}  // namespace bearingsim::coupling::test
