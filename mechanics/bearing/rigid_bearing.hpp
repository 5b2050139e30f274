// The rigid-ring DEM bearing of docs/model.md §1: Z balls (3 DOF), Z cage elements (1 DOF on the
// pitch circle) and the shaft (free to translate, turned at an imposed speed), between two
// rings that are dense particle packings moved as rigid bodies: the outer ring fixed, the
// inner ring carried by the shaft. Balls touch the rings' particles (micro-contacts) and the
// cage elements; cage elements touch balls only.
//
// Layout: structure of arrays; each ball keeps, per race, a neighbour list of the race's
// particles within a skin, built in the race's own frame (where its particles never move)
// and rebuilt only when the ball has moved half a skin in that frame. The force kernel is a
// template on the contact law and the enabled effects, chosen once at construction.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "mechanics/bearing/bearing_model.hpp"
#include "mechanics/bearing/race_search.hpp"
#include "mechanics/bearing/rolling_bearing.hpp"
#include "mechanics/contact/contact_law.hpp"
#include "mechanics/packing/packing.hpp"

namespace bearingsim::mechanics {

class RigidBearing final : public RollingBearing, public OdeModel {
 public:
  RigidBearing(const BearingConfig& config, Packing outer_ring, Packing inner_ring);

  void kick(double h) override;       // velocities += accelerations·h
  void drift(double dt) override;     // positions += velocities·dt; time += dt; shaft pose updated
  void update_neighbours() override;  // rebuild the lists of the balls that moved half a skin
  std::size_t ring_particles(int race) const { return ring_packing_[race].size(); }
  EnergyBreakdown energy() const override;
  // A finite-state check for the watchdog: returns an empty string when all is well, else
  // a description naming the element ("ball 3 left the bearing ...").
  std::string check_state() const override;

  // Sets ball velocities (tests: energy conservation, impacts).
  void set_ball_velocity(int ball, double vx, double vy, double spin);

  // Places the shaft and the balls, at rest, with every contact's tangential spring
  // relaxed, at time t (which sets the load and the shaft's angle): what a static solver
  // evaluates the forces at. Neighbour lists are updated; forces are not computed.
  void set_static_configuration(double t, double shaft_x, double shaft_y,
                                std::span<const double> ball_x, std::span<const double> ball_y);
  std::span<const double> ball_force_x() const { return elements_.ball_fx; }
  std::span<const double> ball_force_y() const { return elements_.ball_fy; }

  // --- the ODE form (rigid_bearing_ode.cpp) --------------------------------------------
  std::size_t ode_prepare() override;
  void ode_state(std::span<double> y) const override;
  void ode_tolerance_scale(std::span<double> scale) const override;
  std::size_t ode_first_spring() const override { return ode_body_size(); }
  void ode_set_state(double t, std::span<const double> y) override;
  void ode_rhs(double t, std::span<const double> y, std::span<double> ydot) override;
  std::size_t ode_root_count() const override { return std::size_t(6 * geometry_.balls); }
  void ode_roots(double t, std::span<const double> y, std::span<double> g) override;
  void ode_observe() override;

 private:
  struct Race {
    // The race layer of a ring: the particles a ball can reach, sorted by polar angle in
    // the ring's own frame.
    std::vector<double> local_x, local_y, radius, angle;
    std::vector<int> packing_index;
    std::vector<PairConstants> with_ball;  // contact constants for a ball on this particle
    double max_radius = 0.0;
    double window = 0.0;  // angular half-window of the neighbour search [rad]
  };

  void build_race(int race, double race_radius, bool particles_inside_race);
  void rebuild_list(int race, int ball, double local_x, double local_y);
  double estimate_critical_time_step() const;

  // kApproach: the ball–race dampers take the ball's approach along its ray
  // (contact.normal_damping = "ball_approach"), not each contact's own normal speed.
  // kOde: the springs are read from ode_y_ and their rates written to ode_ydot_, the lists'
  // own springs are left alone (the ODE form's right-hand side).
  template <class Law, bool kFriction, bool kDamping, bool kApproach, bool kRecord,
            bool kOde = false>
  void forces(const Law& law);
  std::size_t ode_body_size() const { return std::size_t(8 * geometry_.balls + 4); }
  // Normalised gaps (d² − r_sum²)/r_sum², < 0 when overlapping: ball and race slot s (cs,
  // sn: the shaft's angle), ball and its cage element on side 0 (b − 1) or 1 (b).
  double slot_gap(int race, int ball, int s, double cs, double sn) const;
  double cage_gap(int ball, int side) const;
  template <class Law>
  double potential_energy(const Law& law) const;
  friend class RollingBearing;  // its kernel table instantiates forces and potential_energy

  std::array<Race, 2> races_;
  std::array<std::vector<NeighbourList>, 2> lists_;
  const double* ode_y_ = nullptr;  // set only while the ODE kernel runs
  double* ode_ydot_ = nullptr;
  std::size_t ode_size_ = 0;
};

}  // namespace bearingsim::mechanics
