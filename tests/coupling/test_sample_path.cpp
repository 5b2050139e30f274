// The per-sample path made fast without changing its answers: the cube root against a long
// double root and std::cbrt, the spot calculator on every path (chunks, the std::cbrt
// fallback, bad indices), and a circuit's samples against fresh solves.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "coupling/bearing_circuit.hpp"

using namespace bearingsim;
using namespace bearingsim::coupling;

namespace {

// |a - b| in units of the last place of b.
double ulps(double a, long double b) {
  const double rounded = static_cast<double>(b);
  const double ulp = std::nextafter(std::fabs(rounded), std::numeric_limits<double>::infinity()) -
                     std::fabs(rounded);
  return static_cast<double>(std::fabs(static_cast<long double>(a) - b) / ulp);
}

mechanics::Material steel() {
  return {"steel", 210e9, 0.3, 7800, 5.8e7};
}

}  // namespace

TEST(CubeRoot, WithinOneUlpOfTheExactRoot) {
  if (std::numeric_limits<long double>::digits < 64)
    GTEST_SKIP() << "needs a long double wider than double as the reference";
  std::mt19937_64 random(2024);
  double worst = 0.0, worst_vs_std = 0.0;
  for (int k = 0; k < 400000; ++k) {
    // Mantissas uniform, exponents over the whole fast range [2^-511, 2^513).
    const double mantissa = 1.0 + std::ldexp(double(random() >> 11), -53);
    const double x = std::ldexp(mantissa, int(random() % 1024) - 511);
    const double root = cube_root(x);
    worst = std::max(worst, ulps(root, std::cbrt(static_cast<long double>(x))));
    worst_vs_std = std::max(worst_vs_std, ulps(root, std::cbrt(x)));
  }
  EXPECT_LE(worst, 1.0);
  // glibc's std::cbrt is itself up to 3 ulp off (measured against the same reference).
  EXPECT_LE(worst_vs_std, 4.0);
}

TEST(CubeRoot, ExactCubesAndSpecialValues) {
  for (double r : {1.0, 2.0, 3.0, 0.5, 0.25, 10.0, 1e-5, 12345.0, 0x1p-150, 0x1p150}) {
    const double x = r * r * r;
    if (std::cbrt(static_cast<long double>(x)) == static_cast<long double>(r)) {
      EXPECT_EQ(cube_root(x), r) << r;
    }
  }
  EXPECT_EQ(cube_root(0.0), 0.0);
  EXPECT_TRUE(std::signbit(cube_root(-0.0)));
  EXPECT_EQ(cube_root(-8.0), -2.0);
  EXPECT_EQ(cube_root(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(cube_root(std::nan(""))));
  // The ends of the fast range; past them (subnormals, the largest doubles, negatives)
  // std::cbrt answers.
  for (double x : {0x1p-511, std::nextafter(0x1p-511, 1.0), std::nextafter(0x1p513, 0.0)})
    EXPECT_LE(ulps(cube_root(x), std::cbrt(static_cast<long double>(x))), 1.0) << x;
  for (double x :
       {std::nextafter(0x1p-511, 0.0), 0x1p513, 1e-300, 1e300, 4e-320,
        std::numeric_limits<double>::min(), std::numeric_limits<double>::max(), -1e-3, -1e300})
    EXPECT_EQ(cube_root(x), std::cbrt(x)) << x;
}

TEST(SpotCalculator, EveryContactAGoodArea) {
  // More contacts than one chunk, in no order, with loads that skip (<= 0) and loads whose
  // root argument leaves the fast range (taken by std::cbrt).
  std::mt19937 random(7);
  std::vector<double> outer(50), inner(60);
  for (double& r : outer) r = 5e-5 + 1e-6 * double(random() % 100);
  for (double& r : inner) r = 5e-5 + 1e-6 * double(random() % 100);
  const SpotCalculator calculator(0.0063, steel(), steel(), outer, inner);
  const double modulus = reduced_modulus(steel(), steel());
  std::vector<mechanics::MicroContact> contacts;
  for (int k = 0; k < 300; ++k) {
    const int race = int(random() % 2);
    const int particles = race == mechanics::inner_race ? 60 : 50;
    double load = std::pow(10.0, double(random() % 700) / 100.0 - 2.0);
    if (k % 17 == 0) load = -load;
    if (k % 23 == 0) load = 0.0;
    if (k % 41 == 0) load = 1e-150;  // q·3R*/(4E*) below 2^-511: std::cbrt's
    contacts.push_back({int(random() % 9), race, int(random() % unsigned(particles)), load});
  }
  std::vector<BallSpots> spots;
  calculator.compute(contacts, 9, spots);
  ASSERT_EQ(spots.size(), 9u);
  std::vector<std::size_t> inner_seen(9), outer_seen(9);
  for (const mechanics::MicroContact& c : contacts) {
    if (c.normal_force <= 0.0) continue;
    const bool in = c.race == mechanics::inner_race;
    const double particle = (in ? inner : outer)[std::size_t(c.particle)];
    const double effective = 1.0 / (1.0 / 0.0063 + 1.0 / particle);
    const double expected = hertz_spot_area(c.normal_force, effective, modulus);
    const std::vector<double>& areas =
        in ? spots[std::size_t(c.ball)].inner_areas : spots[std::size_t(c.ball)].outer_areas;
    std::size_t& seen = (in ? inner_seen : outer_seen)[std::size_t(c.ball)];
    ASSERT_LT(seen, areas.size());
    EXPECT_NEAR(areas[seen++] / expected, 1.0, 1e-14) << c.normal_force;
  }
  for (std::size_t b = 0; b < 9; ++b) {
    EXPECT_EQ(inner_seen[b], spots[b].inner_areas.size());
    EXPECT_EQ(outer_seen[b], spots[b].outer_areas.size());
  }
  // The same spots again into the same vectors (cleared, not appended to).
  std::vector<BallSpots> again = spots;
  calculator.compute(contacts, 9, again);
  for (std::size_t b = 0; b < 9; ++b) {
    EXPECT_EQ(again[b].inner_areas, spots[b].inner_areas);
    EXPECT_EQ(again[b].outer_areas, spots[b].outer_areas);
  }
}

TEST(SpotCalculator, BadIndicesAreOutOfRange) {
  const std::vector<double> radii(10, 1e-4);
  const SpotCalculator calculator(0.0063, steel(), steel(), radii, radii);
  std::vector<BallSpots> spots;
  using MC = mechanics::MicroContact;
  for (const MC& bad :
       {MC{9, 0, 1, 100.0}, MC{-1, 1, 1, 100.0}, MC{2, 0, 10, 100.0}, MC{2, 1, -3, 100.0}}) {
    const std::vector<MC> contacts = {{0, 0, 0, 50.0}, bad};
    EXPECT_THROW(calculator.compute(contacts, 9, spots), std::out_of_range);
  }
  // An unloaded contact is skipped before its indices matter, as it always was.
  const std::vector<MC> unloaded = {{42, 0, 99, 0.0}};
  EXPECT_NO_THROW(calculator.compute(unloaded, 9, spots));
}

TEST(BearingCircuit, SamplesAreFreshSolves) {
  // Balls enter and leave contact (the network's pattern changes) and loads change every
  // sample; each sample's resistance is the one a fresh backend gives for its network,
  // and the paper law's ball resistances are eq. (9) to the last digit.
  const std::vector<double> radii(200, 1e-4);
  std::mt19937 random(11);
  for (const char* law : {"paper", "holm"}) {
    BearingCircuit circuit(9, make_conduction_law(law, {5.8e7, 0.0063, 2.0}),
                           electrics::make_backend("native"),
                           SpotCalculator(0.0063, steel(), steel(), radii, radii));
    for (int sample = 0; sample < 300; ++sample) {
      std::vector<mechanics::MicroContact> contacts;
      for (int b = 0; b < 9; ++b) {
        if (random() % 4 == 0) continue;
        for (int k = 0; k < 3; ++k) {
          const double load = 10.0 + double(random() % 3000);
          if (random() % 5)
            contacts.push_back({b, mechanics::inner_race, int(random() % 200), load});
          if (random() % 5)
            contacts.push_back({b, mechanics::outer_race, int(random() % 200), load});
        }
      }
      const ElectricalSample s = circuit.sample(contacts, sample, 0.0);
      if (s.conducting_balls == 0) {
        EXPECT_TRUE(s.open());
        continue;
      }
      const double fresh = electrics::make_backend("native")
                               ->solve_dc(circuit.network())
                               .voltage(circuit.inner_node());
      EXPECT_EQ(s.resistance, fresh) << law << " sample " << sample;
      if (std::string(law) == "paper")
        for (std::size_t b = 0; b < 9; ++b) {
          const BallSpots& spots = circuit.spots()[b];
          const double expected =
              spots.touches_both() ? paper_ball_resistance(spots.inner_total(), spots.outer_total(),
                                                           5.8e7, 0.0063, 2.0)
                                   : std::numeric_limits<double>::infinity();
          EXPECT_EQ(s.ball_resistance[b], expected) << b;
        }
    }
  }
}
