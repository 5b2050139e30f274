#include "coupling/contact_spots.hpp"

#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace bearingsim::coupling {

double reduced_modulus(const mechanics::Material& a, const mechanics::Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

double hertz_spot_area(double normal_load, double effective_radius, double modulus) {
  if (normal_load <= 0.0) return 0.0;
  // x^(2/3) as cbrt(x)²: the same number, at a fraction of pow()'s cost per spot.
  const double root = std::cbrt(3.0 * normal_load * effective_radius / (4.0 * modulus));
  return std::numbers::pi * root * root;
}

double BallSpots::inner_total() const {
  return std::accumulate(inner_areas.begin(), inner_areas.end(), 0.0);
}
double BallSpots::outer_total() const {
  return std::accumulate(outer_areas.begin(), outer_areas.end(), 0.0);
}

SpotCalculator::SpotCalculator(double ball_radius, const mechanics::Material& ball_material,
                               const mechanics::Material& ring_material,
                               std::span<const double> outer_particle_radius,
                               std::span<const double> inner_particle_radius)
    : ball_radius_(ball_radius),
      reduced_modulus_(reduced_modulus(ball_material, ring_material)),
      outer_radius_(outer_particle_radius.begin(), outer_particle_radius.end()),
      inner_radius_(inner_particle_radius.begin(), inner_particle_radius.end()) {}

void SpotCalculator::compute(std::span<const mechanics::MicroContact> contacts, int balls,
                             std::vector<BallSpots>& out) const {
  out.resize(std::size_t(balls));
  for (BallSpots& b : out) {
    b.inner_areas.clear();
    b.outer_areas.clear();
  }
  for (const mechanics::MicroContact& c : contacts) {
    if (c.normal_force <= 0.0) continue;
    const bool inner = c.race == mechanics::inner_race;
    const auto& radii = inner ? inner_radius_ : outer_radius_;
    const double particle = radii.at(std::size_t(c.particle));
    const double effective = 1.0 / (1.0 / ball_radius_ + 1.0 / particle);
    const double area = hertz_spot_area(c.normal_force, effective, reduced_modulus_);
    BallSpots& b = out.at(std::size_t(c.ball));
    (inner ? b.inner_areas : b.outer_areas).push_back(area);
  }
}

}  // namespace bearingsim::coupling
