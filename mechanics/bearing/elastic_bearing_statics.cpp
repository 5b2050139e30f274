// The elastic bearing at rest, for the direct static solve (docs/model.md §5.6): set a
// configuration, then compute_forces() gives its residual.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mechanics/bearing/elastic_bearing.hpp"

namespace bearingsim::mechanics {

void ElasticBearing::set_static_configuration(const StaticPose& pose) {
  RollingElements& e = elements_;
  const std::size_t Z = std::size_t(geometry_.balls);
  BondedBody& bb = *solid_;
  if (pose.ball_x.size() != Z || pose.ball_y.size() != Z)
    throw std::invalid_argument("set_static_configuration: one position per ball");
  for (auto s : {pose.particle_x, pose.particle_y, pose.particle_theta})
    if (s.size() != bb.size())
      throw std::invalid_argument("set_static_configuration: one pose per particle");
  e.time = pose.t;
  e.shaft_angle = config_.drive.angle_at(pose.t);
  e.shaft_w = 0.0;
  e.shaft_x = pose.shaft_x;
  e.shaft_y = pose.shaft_y;
  e.shaft_vx = e.shaft_vy = 0.0;
  for (std::size_t b = 0; b < Z; ++b) {
    e.ball_x[b] = pose.ball_x[b];
    e.ball_y[b] = pose.ball_y[b];
    e.ball_vx[b] = e.ball_vy[b] = e.ball_w[b] = 0.0;
  }
  std::fill(e.cage_w.begin(), e.cage_w.end(), 0.0);
  for (auto& pair : e.cage_tangential) pair = {0.0, 0.0};
  for (std::size_t i = 0; i < bb.size(); ++i) {
    if (!bb.is_fixed(i))
      bb.set_pose(i, pose.particle_x[i], pose.particle_y[i], pose.particle_theta[i]);
    bb.set_velocity(i, 0.0, 0.0, 0.0);
  }
  place_shaft_particles();  // the bore particles follow the shaft (with its zero speed)
  pending_kick_ = 0.0;
  movement_fresh_ = false;  // the particles moved since the last drift's check
  update_neighbours();
  for (auto& race_lists : lists_)
    for (NeighbourList& list : race_lists)
      std::fill(list.tangential.begin(), list.tangential.end(), 0.0);
}

void ElasticBearing::reference_position(std::size_t i, double& x, double& y) const {
  const Packing* p = &ring_packing_[outer_race];
  std::size_t k = i;
  if (i >= inner_first_) {
    p = &ring_packing_[inner_race];
    k = i - inner_first_;
  } else if (i >= outer_ring_count_) {
    p = &housing_packing_;
    k = i - outer_ring_count_;
  }
  x = p->x.at(k);
  y = p->y.at(k);
}

}  // namespace bearingsim::mechanics
