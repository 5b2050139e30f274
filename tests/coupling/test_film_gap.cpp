// The film's capacitance beyond the Hertz zone (docs/model.md, "Film capacitance beyond the
// Hertz zone"): Carlson's integrals against closed forms, the exact Hertz ellipse it uses
// (mechanics/contact/hertz_point) and the gap around it against scipy's independent quadrature
// (tests/coupling/film_gap_reference.py), the circular contact against Johnson's closed-form gap,
// and the unloaded limit.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coupling/bearing_circuit.hpp"
#include "race_6208.hpp"

using namespace bearingsim;
using namespace bearingsim::coupling;
using bearingsim::coupling::test::agm_elliptic_k;
constexpr double pi = std::numbers::pi;

namespace {

const mechanics::Material steel{"steel", 210e9, 0.3, 7800, 5.8e7};

ContactGeometry race(bool inner) {
  return test::race_6208(inner, steel);
}

// tests/coupling/film_gap_reference.py: race, Q, h_c, h_m, a, b, δ, ∫dA/h outside the ellipse.
struct Reference {
  bool inner;
  double load, film, meniscus, a, b, approach, outer;
};
const Reference references[] = {
    {true, 2500.0, 5.000e-07, 5.000e-05, 2.0770343944e-03, 2.2158371628e-04, 1.8088393834e-05,
     1.4031895576e+00},
    {true, 300.0, 2.000e-07, 2.000e-05, 1.0244814604e-03, 1.0929448731e-04, 4.4006906029e-06,
     1.2617898010e+00},
    {false, 2500.0, 5.000e-07, 5.000e-05, 2.0101441631e-03, 2.7731608761e-04, 1.7387091609e-05,
     1.7023480915e+00},
    {false, 300.0, 2.000e-07, 2.000e-05, 9.9148836122e-04, 1.3678405673e-04, 4.2300721313e-06,
     1.5347134431e+00},
};

// Johnson (Contact Mechanics, eq. 3.42): the gap outside a circular Hertz contact of radius
// a between bodies of effective radius R, h(r) = (a·√(r² − a²) − (2a² − r²)·acos(a/r))/(πR).
double circular_gap(double r, double a, double R) {
  return (a * std::sqrt(r * r - a * a) - (2 * a * a - r * r) * std::acos(a / r)) / (pi * R);
}

}  // namespace

TEST(FilmGap, CarlsonIntegralsAgainstClosedForms) {
  EXPECT_NEAR(carlson_rf(2.0, 2.0, 2.0) * std::sqrt(2.0), 1.0, 1e-14);
  EXPECT_NEAR(carlson_rd(3.0, 3.0, 3.0) * std::pow(3.0, 1.5), 1.0, 1e-14);
  for (double k : {0.1, 0.6, 0.95, 0.9999}) {
    // R_F(0, 1 − k², 1) = K(k); R_D(0, 1 − k², 1) = 3(K − E)/k².
    EXPECT_NEAR(carlson_rf(0.0, 1.0 - k * k, 1.0) / agm_elliptic_k(k), 1.0, 1e-13) << k;
    EXPECT_NEAR(carlson_rd(0.0, 1.0 - k * k, 1.0) /
                    (3.0 * (std::comp_ellint_1(k) - std::comp_ellint_2(k)) / (k * k)),
                1.0, 1e-12)
        << k;
  }
}

TEST(FilmGap, ExactHertzEllipseOfTheSixTwoOhEight) {
  for (const Reference& r : references) {
    const mechanics::HertzPointState h = hertz_point_contact(race(r.inner)).at_load(1.0);
    const double root = std::cbrt(r.load);
    EXPECT_NEAR(h.semi_major * root / r.a, 1.0, 1e-9);
    EXPECT_NEAR(h.semi_minor * root / r.b, 1.0, 1e-9);
    EXPECT_NEAR(h.approach * root * root / r.approach, 1.0, 1e-9);
    // Hamrock & Brewe's fits are within a per cent of it.
    const HertzEllipse fit = hertz_ellipse(race(r.inner), r.load);
    EXPECT_NEAR(fit.semi_major / r.a, 1.0, 0.015);
    EXPECT_NEAR(fit.semi_minor / r.b, 1.0, 0.015);
  }
}

TEST(FilmGap, SeparationIsZeroOnTheEllipseAndGrowsOutwards) {
  const FilmGap gap(race(true));
  for (double phi : {0.0, 0.4, 1.2, pi / 2}) {
    EXPECT_LT(gap.separation(2500.0, 1.0, phi), 1e-12) << phi;
    double previous = 0.0;
    for (double rho : {1.001, 1.01, 1.1, 1.5, 3.0, 10.0}) {
      const double g = gap.separation(2500.0, rho, phi);
      EXPECT_GT(g, previous) << phi << " " << rho;
      previous = g;
    }
  }
}

TEST(FilmGap, CircularContactFollowsJohnsonsGap) {
  // Equal radii: a circular contact of effective radius R.
  const ContactGeometry g{0.01, 0.01, 2.0 * 210e9 / (2 * 0.91)};
  const FilmGap gap(g);
  const double Q = 1000.0;
  const mechanics::HertzPointState h = hertz_point_contact(g).at_load(1.0);
  const double a = h.semi_major * std::cbrt(Q);
  EXPECT_NEAR(h.semi_minor / h.semi_major, 1.0, 1e-9);
  EXPECT_NEAR(a / std::cbrt(3.0 * Q * 0.01 / (4.0 * g.modulus / 2.0)), 1.0, 1e-9);
  for (double rho : {1.05, 1.3, 2.0, 5.0})
    EXPECT_NEAR(gap.separation(Q, rho, 0.3) / circular_gap(rho * a, a, 0.01), 1.0, 1e-8) << rho;
  // ∫ 2πr dr/(h_c + h(r)) from a to the meniscus, by the midpoint rule in ln(r − a).
  const double hc = 3e-7, hm = 2e-5;
  double rm = 2 * a;
  while (hc + circular_gap(rm, a, 0.01) < hm) rm *= 1.5;
  double lo = std::max(a * (1 + 1e-12), rm / 1.5), hi = rm;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hc + circular_gap(mid, a, 0.01) < hm ? lo : hi) = mid;
  }
  rm = 0.5 * (lo + hi);
  const int n = 200000;
  const double t0 = std::log(1e-9 * a), t1 = std::log(rm - a), dt = (t1 - t0) / n;
  double expected = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = std::exp(t0 + (i + 0.5) * dt), r = a + x;
    expected += 2 * pi * r * x * dt / (hc + circular_gap(r, a, 0.01));
  }
  EXPECT_NEAR(gap.outer_integral(Q, hc, hm) / expected, 1.0, 0.005);
  // The Hertz zone: π·a²/h_c.
  EXPECT_NEAR(gap.hertz_zone_integral(Q, hc) / (pi * a * a / hc), 1.0, 1e-9);
}

TEST(FilmGap, SixTwoOhEightOuterZoneAgainstScipy) {
  for (const Reference& r : references) {
    const FilmGap gap(race(r.inner));
    EXPECT_NEAR(gap.outer_integral(r.load, r.film, r.meniscus) / r.outer, 1.0, 0.01)
        << (r.inner ? "inner " : "outer ") << r.load << " N";
  }
}

TEST(FilmGap, UnloadedContactAndTheLightLoadLimit) {
  const ContactGeometry g = race(true);
  const FilmGap gap(g);
  // The rigid paraboloid h0 + x²/(2R_x) + y²/(2R_y), by the midpoint rule on a fine grid
  // over the quadrant where h ≤ h_m: 2π·√(R_x·R_y)·ln(h_m/h0).
  const double h0 = 2e-6, hm = 5e-5;
  const double xm = std::sqrt(2 * g.radius_x * hm), ym = std::sqrt(2 * g.radius_y * hm);
  const int n = 2000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) * xm / n, y = (j + 0.5) * ym / n;
      const double h = h0 + x * x / (2 * g.radius_x) + y * y / (2 * g.radius_y);
      if (h <= hm) sum += 4.0 * (xm / n) * (ym / n) / h;
    }
  EXPECT_NEAR(gap.unloaded_integral(h0, hm) / sum, 1.0, 0.003);
  EXPECT_EQ(gap.unloaded_integral(hm, hm), 0.0);
  // A light load tends to it: the ellipse shrinks and the gap becomes the paraboloid's.
  const double light = gap.hertz_zone_integral(0.05, h0) + gap.outer_integral(0.05, h0, hm);
  EXPECT_NEAR(light / gap.unloaded_integral(h0, hm), 1.0, 0.05);
}
