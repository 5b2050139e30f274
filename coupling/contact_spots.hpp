// From micro-contact loads to Hertz spot areas (MODEL §6, eq. 10): each micro-contact of a
// ball on a race particle is a sphere-like Hertz contact of area π·(3qR*/(4E*))^(2/3).
#pragma once

#include <span>
#include <vector>

#include "mechanics/rigid_bearing.hpp"

namespace bearingsim::coupling {

// 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2.
double reduced_modulus(const mechanics::Material& a, const mechanics::Material& b);
// π·(3·q·R*/(4·E*))^(2/3) [m²]; zero for q ≤ 0.
double hertz_spot_area(double normal_load, double effective_radius, double reduced_modulus);

// The spots of one ball on its two races.
struct BallSpots {
  std::vector<double> inner_areas, outer_areas;  // [m²] one per loaded micro-contact
  double inner_total() const;
  double outer_total() const;
  bool touches_both() const { return !inner_areas.empty() && !outer_areas.empty(); }
};

// Groups a micro-contact list by ball and race and converts each load to a spot area. The
// particle radii come from the ring packings (R* = 1/(1/r_ball + 1/r_particle)).
class SpotCalculator {
 public:
  SpotCalculator(double ball_radius, const mechanics::Material& ball_material,
                 const mechanics::Material& ring_material,
                 std::span<const double> outer_particle_radius,
                 std::span<const double> inner_particle_radius);
  void compute(std::span<const mechanics::MicroContact> contacts, int balls,
               std::vector<BallSpots>& out) const;

 private:
  double ball_radius_, reduced_modulus_;
  std::vector<double> outer_radius_, inner_radius_;
};

}  // namespace bearingsim::coupling
