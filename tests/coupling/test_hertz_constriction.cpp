// The hertz_constriction conduction law (docs/model.md, "Conduction through the Hertz
// ellipse") against closed forms: Holm's circular spot, the complete elliptic integral by the
// arithmetic–geometric mean, the exact Hertz ellipse of the 6208's contacts (independent
// numbers from scipy), the load exponents of the two terms, and its network.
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

const mechanics::Material steel{"steel_52100", 210e9, 0.3, 7810, 4.57e6};

ContactGeometry race(bool inner) {
  return test::race_6208(inner, steel);
}

ConductionParameters parameters(double film = 0.0) {
  ConductionParameters p;
  p.conductivity = p.ring_conductivity = steel.conductivity;
  p.ball_radius = 0.0063;
  p.spot_angle = pi;
  p.inner_contact = race(true);
  p.outer_contact = race(false);
  p.film_resistance_area = film;
  return p;
}

}  // namespace

TEST(HertzConstriction, CircularSpotIsHolmsRhoOverTwoA) {
  // Between equal bodies: (ρ + ρ)/2 · (π/2)/(π·a) = ρ/(2a), the holm law's 1/(2γa).
  const double a = 1e-4, rho = 1.0 / 4.57e6;
  EXPECT_NEAR(elliptic_constriction_resistance(a, a, rho) / (rho / (2.0 * a)), 1.0, 1e-14);
  EXPECT_NEAR(
      elliptic_constriction_resistance(a, a, rho) / holm_contact_resistance({pi * a * a}, 4.57e6),
      1.0, 1e-12);
  EXPECT_TRUE(std::isinf(elliptic_constriction_resistance(a, 0.0, rho)));
}

TEST(HertzConstriction, EllipticSpotFollowsTheEllipticIntegral) {
  const double rho = 2e-7;
  for (double ratio : {0.9, 0.5, 0.1, 0.02}) {
    const double a = 2e-3, b = ratio * a;
    const double e = std::sqrt(1.0 - ratio * ratio);
    const double expected = rho * agm_elliptic_k(e) / (pi * a);
    EXPECT_NEAR(elliptic_constriction_resistance(a, b, rho) / expected, 1.0, 1e-12) << ratio;
    EXPECT_NEAR(elliptic_constriction_resistance(b, a, rho) / expected, 1.0, 1e-12) << ratio;
  }
  // A long thin spot conducts nearly as a strip: K → ln(4a/b) (to 1 % at b/a = 0.02).
  EXPECT_NEAR(elliptic_constriction_resistance(1.0, 0.02, 1.0) * pi / std::log(4.0 / 0.02), 1.0,
              0.01);
}

TEST(HertzConstriction, SixTwoOhEightContactsOnTheExactHertzEllipse) {
  // Generated with scipy (the exact Hertz ellipse: the eccentricity from K and E by brentq,
  // a³ = 3Q(K − E)/(2πE*·e²·A)) for Q = 2900 N, ρ = 1/4.57e6 Ω·m:
  //   inner: a = 2.18238e-3 m, b = 2.32822e-4 m, R = 1.15908e-4 Ω
  //   outer: a = 2.11209e-3 m, b = 2.91381e-4 m, R = 1.11414e-4 Ω
  // (/usr/bin/python3: see tests/coupling/film_gap_reference.py's hertz()). The law uses the
  // exact ellipse of mechanics/contact/hertz_point: to the table's 6 digits.
  const double rho = 1.0 / 4.57e6;
  const HertzConstriction inner(race(true), rho, 0.0), outer(race(false), rho, 0.0);
  EXPECT_NEAR(inner.resistance(2900.0) / 1.15908e-4, 1.0, 1e-5);
  EXPECT_NEAR(outer.resistance(2900.0) / 1.11414e-4, 1.0, 1e-5);
  // The same from the semi-axes with K by the AGM (the table's R is consistent with them).
  const double a_i = 2.18238e-3, b_i = 2.32822e-4;
  EXPECT_NEAR(
      rho * agm_elliptic_k(std::sqrt(1 - b_i * b_i / (a_i * a_i))) / (pi * a_i) / 1.15908e-4, 1.0,
      1e-4);
  // Tens of µΩ per contact: a dry 6208 of bearing steel is a milliohm-free conductor.
  EXPECT_GT(inner.resistance(2900.0), 5e-5);
  EXPECT_LT(inner.resistance(2900.0), 2e-4);
}

TEST(HertzConstriction, LoadExponentsOfTheTwoTerms) {
  // Clean metal: R ∝ 1/a ∝ Q^(−1/3); a film term dominating: R ∝ 1/(πab) ∝ Q^(−2/3).
  const double rho = 1.0 / 4.57e6;
  const HertzConstriction clean(race(true), rho, 0.0), filmed(race(true), rho, 1e-6);
  const double Q1 = 1000.0, Q2 = 8000.0;
  EXPECT_NEAR(std::log(clean.resistance(Q2) / clean.resistance(Q1)) / std::log(Q2 / Q1), -1.0 / 3.0,
              1e-12);
  const double slope = std::log(filmed.resistance(Q2) / filmed.resistance(Q1)) / std::log(Q2 / Q1);
  EXPECT_LT(slope, -0.66);
  EXPECT_GT(slope, -2.0 / 3.0 - 1e-12);
  // The film term itself is the film resistance over the Hertz area.
  const double area = hertz_point_contact(race(true)).at_load(Q1).area();
  EXPECT_NEAR((filmed.resistance(Q1) - clean.resistance(Q1)) / (1e-6 / area), 1.0, 1e-9);
  EXPECT_TRUE(std::isinf(clean.resistance(0.0)));
}

TEST(HertzConstriction, BallsInParallelRacesInSeriesFromTheBallsLoads) {
  const std::vector<double> radii(100, 1e-4);
  BearingCircuit c(9, make_conduction_law("hertz_constriction", parameters(1e-12)),
                   electrics::make_backend("native"),
                   SpotCalculator(0.0063, steel, steel, radii, radii));
  using MC = mechanics::MicroContact;
  // Ball 0: 2 + 1 micro-contacts; ball 4: 1 + 2; ball 6: outer race only (open).
  const std::vector<MC> contacts = {{0, 1, 3, 800.0}, {0, 1, 4, 400.0}, {0, 0, 7, 1200.0},
                                    {4, 1, 5, 300.0}, {4, 0, 6, 100.0}, {4, 0, 8, 200.0},
                                    {6, 0, 9, 900.0}};
  const auto s = c.sample(contacts, 0, 0.0);
  const double rho = 1.0 / 4.57e6;
  const HertzConstriction hi(race(true), rho, 1e-12), ho(race(false), rho, 1e-12);
  const double r0 = hi.resistance(1200.0) + ho.resistance(1200.0);
  const double r4 = hi.resistance(300.0) + ho.resistance(300.0);
  EXPECT_EQ(s.conducting_balls, 2);
  EXPECT_NEAR(s.ball_resistance[0] / r0, 1.0, 1e-12);
  EXPECT_NEAR(s.ball_resistance[4] / r4, 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(s.ball_resistance[6]));
  EXPECT_NEAR(s.resistance / (r0 * r4 / (r0 + r4)), 1.0, 1e-9);
  // The law works on the balls' loads: the spot lists are not built.
  EXPECT_TRUE(c.spots()[0].inner_areas.empty());
  EXPECT_DOUBLE_EQ(c.spots()[0].inner_load, 1200.0);
  // The same network through ngspice.
  BearingCircuit n(9, make_conduction_law("hertz_constriction", parameters(1e-12)),
                   electrics::make_backend("ngspice"),
                   SpotCalculator(0.0063, steel, steel, radii, radii));
  EXPECT_NEAR(n.sample(contacts, 0, 0.0).resistance / s.resistance, 1.0, 1e-6);
}

TEST(HertzConstriction, RefusesANegativeFilmAndAMissingGeometry) {
  EXPECT_THROW(make_conduction_law("hertz_constriction", parameters(-1e-12)),
               std::invalid_argument);
  ConductionParameters p = parameters();
  p.inner_contact = {};
  EXPECT_THROW(make_conduction_law("hertz_constriction", p), std::invalid_argument);
  EXPECT_THROW(make_conduction_law("hertz_constrictoin", parameters()), std::invalid_argument);
}
