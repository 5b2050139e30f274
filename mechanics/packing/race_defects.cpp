#include "mechanics/packing/race_defects.hpp"

#include <cmath>
#include <numbers>

namespace bearingsim::mechanics {
namespace {

constexpr double pi = std::numbers::pi;

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * pi);
  return a;
}

bool in_arc(double x, double y, double race_radius, const RaceSpall& spall) {
  const double half_angle = 0.5 * spall.width / race_radius;
  return std::abs(wrap_angle(std::atan2(y, x) - spall.angle)) <= half_angle;
}

}  // namespace

std::vector<int> recess_race_spall(Packing& ring, double race_radius, bool race_is_inner_edge,
                                   const RaceSpall& spall) {
  std::vector<int> moved;
  const double shift = race_is_inner_edge ? spall.depth : -spall.depth;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (!in_arc(ring.x[i], ring.y[i], race_radius, spall)) continue;
    const double rho = std::hypot(ring.x[i], ring.y[i]);
    const double scale = (rho + shift) / rho;
    ring.x[i] *= scale;
    ring.y[i] *= scale;
    moved.push_back(int(i));
  }
  return moved;
}

int remove_race_spall(Packing& ring, double race_radius, bool race_is_inner_edge,
                      const RaceSpall& spall, Packing* removed_particles) {
  Packing kept;
  kept.fraction = ring.fraction;
  int removed = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const double rho = std::hypot(ring.x[i], ring.y[i]);
    const double below = race_is_inner_edge ? (rho - ring.radius[i]) - race_radius
                                            : race_radius - (rho + ring.radius[i]);
    if (in_arc(ring.x[i], ring.y[i], race_radius, spall) && below < spall.depth) {
      ++removed;
      if (removed_particles != nullptr) {
        removed_particles->x.push_back(ring.x[i]);
        removed_particles->y.push_back(ring.y[i]);
        removed_particles->radius.push_back(ring.radius[i]);
      }
      continue;
    }
    kept.x.push_back(ring.x[i]);
    kept.y.push_back(ring.y[i]);
    kept.radius.push_back(ring.radius[i]);
  }
  ring.x = std::move(kept.x);
  ring.y = std::move(kept.y);
  ring.radius = std::move(kept.radius);
  return removed;
}

}  // namespace bearingsim::mechanics
