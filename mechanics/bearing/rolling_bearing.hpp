// What the rigid and the elastic bearing share (docs/model.md §15): the
// configuration, the rolling elements (balls, cage, shaft: rolling_elements.hpp), the step
// counters, the recording of ball loads and micro-contacts, and the table of force
// kernels. A model derived from it brings its races and ring bodies: the contacts of balls
// with the races' particles, the neighbour lists, the kick and drift of its rings.
//
// Kernels: a model has
//   template <class Law, bool kFriction, bool kDamping, bool kApproach, bool kRecord>
//   void forces(const Law&);
//   template <class Law> double potential_energy(const Law&) const;
// (and, with an ODE form, forces<Law, F, D, A, false, true> for its right-hand side).
// select_kernels<Model>() instantiates them for the contact law and effects of the
// configuration, once at construction: one indirect call per force evaluation, none per
// contact.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "mechanics/bearing/bearing_config.hpp"
#include "mechanics/bearing/bearing_model.hpp"
#include "mechanics/bearing/rolling_elements.hpp"
#include "mechanics/contact/contact_law.hpp"
#include "mechanics/packing/packing.hpp"

namespace bearingsim::mechanics {

// One object of each law; a kernel reads the one it was instantiated for.
struct ContactLaws {
  LinearLaw linear;
  HertzLaw hertz;
  PowerLaw power;
  template <class Law>
  const Law& get() const {
    if constexpr (std::is_same_v<Law, LinearLaw>)
      return linear;
    else if constexpr (std::is_same_v<Law, HertzLaw>)
      return hertz;
    else
      return power;
  }
};

class RollingBearing : public BearingModel {
 public:
  // --- what an integrator needs -------------------------------------------------------
  void set_time_step(double dt) override { dt_ = dt; }
  double time_step() const override { return dt_; }
  double time() const override { return elements_.time; }
  long long steps() const override { return steps_; }
  void compute_forces() override;  // with the kernel chosen at construction
  void count_step() override { ++steps_; }
  // The next compute_forces() also records per-ball loads and the micro-contact list.
  void request_recording() override { record_next_ = true; }
  // The explicit scheme's stable step (docs/model.md §5.2).
  double critical_time_step() const override { return critical_dt_; }

  // --- sizes and constants ------------------------------------------------------------
  const BearingConfig& config() const { return config_; }
  const BearingGeometry& geometry() const override { return geometry_; }
  int balls() const override { return geometry_.balls; }
  int cage_elements() const { return geometry_.balls; }
  const Packing& ring_packing(int race) const override { return ring_packing_[race]; }
  double ball_mass() const { return elements_.ball_mass; }
  double cage_mass() const { return elements_.cage_mass; }
  double shaft_mass() const { return elements_.shaft_mass; }  // what the shaft's kick moves

  // --- state --------------------------------------------------------------------------
  std::span<const double> ball_x() const override { return elements_.ball_x; }
  std::span<const double> ball_y() const override { return elements_.ball_y; }
  std::span<const double> ball_angle() const override { return elements_.ball_angle; }
  std::span<const double> ball_spin() const override { return elements_.ball_w; }
  std::span<const double> ball_vx() const override { return elements_.ball_vx; }  // [m/s]
  std::span<const double> ball_vy() const override { return elements_.ball_vy; }
  std::span<const double> cage_angle() const override { return elements_.cage_psi; }
  std::span<const double> cage_speed() const override { return elements_.cage_w; }  // [rad/s]
  double mean_cage_speed() const override { return elements_.mean_cage_speed(); }
  double shaft_x() const override { return elements_.shaft_x; }
  double shaft_y() const override { return elements_.shaft_y; }
  double shaft_angle() const override { return elements_.shaft_angle; }
  double shaft_speed() const override { return elements_.shaft_w; }
  // Net force on the shaft (load + contacts) [N]: zero at static equilibrium.
  double shaft_force_x() const override { return elements_.shaft_fx; }
  double shaft_force_y() const override { return elements_.shaft_fy; }
  double applied_load_x() const override { return elements_.applied_load_x(config_.drive); }
  double applied_load_y() const override { return elements_.applied_load_y(config_.drive); }
  // Shaft displacement along the load direction [m] (δr of the theory).
  double shaft_deflection() const override { return elements_.shaft_deflection(config_.drive); }
  double ball_psi(int ball) const override { return elements_.ball_psi(ball); }
  // Set by the last recording force evaluation.
  const BallLoads& ball_loads() const override { return ball_loads_; }
  std::span<const MicroContact> micro_contacts() const override { return micro_contacts_; }
  double shaft_friction_torque() const override { return shaft_torque_; }  // [N·m]

 protected:
  // Validates the geometry before anything is sized by it.
  explicit RollingBearing(const BearingConfig& config);

  template <class Model>
  void select_kernels();
  // A recording evaluation starts with empty ball loads and micro-contacts and ends with
  // each ball's ψ and the shaft's friction torque.
  void begin_recording();
  void finish_recording(double shaft_torque);
  // Contact constants of a ball on a particle of radius a of the race (RaceId), with the
  // reduced mass of the pair; the stiffness carries the race's ball_race_stiffness_scale.
  PairConstants ball_particle_constants(double particle_radius, double reduced_mass,
                                        int race) const;
  // A recording's radial part of a ball–race contact's normal force on the ball at
  // (xb, yb) (> 0 compressive: along the ball's radius from the race's centre), and each
  // ball's sum of them and count of closed contacts.
  double radial_load_share(int race, double normal, double nx, double ny, double xb,
                           double yb) const {
    const bool inner = race == inner_race;
    const double ex = inner ? xb - elements_.shaft_x : xb;
    const double ey = inner ? yb - elements_.shaft_y : yb;
    const double el = std::sqrt(ex * ex + ey * ey);
    return normal * (inner ? (nx * ex + ny * ey) : -(nx * ex + ny * ey)) / el;
  }
  void record_race_load(int race, int ball, double radial_load, int contacts) {
    const bool inner = race == inner_race;
    (inner ? ball_loads_.inner_Q : ball_loads_.outer_Q)[ball] = radial_load;
    (inner ? ball_loads_.inner_contacts : ball_loads_.outer_contacts)[ball] = contacts;
  }

  BearingConfig config_;
  BearingGeometry geometry_;
  RollingElements elements_;
  std::array<Packing, 2> ring_packing_;
  double skin_ = 0.0, mean_particle_radius_ = 0.0;
  double dt_ = 1e-8;
  long long steps_ = 0;
  double critical_dt_ = 0.0;
  bool record_next_ = false;

  ContactLaws laws_;
  struct Kernels {
    void (*step)(RollingBearing&) = nullptr;
    void (*recording)(RollingBearing&) = nullptr;
    void (*ode)(RollingBearing&) = nullptr;  // models with an ODE form only
    double (*potential_energy)(const RollingBearing&) = nullptr;
  } kernels_;

  BallLoads ball_loads_;
  std::vector<MicroContact> micro_contacts_;
  double shaft_torque_ = 0.0;
};

template <class Model>
void RollingBearing::select_kernels() {
  const Effects& fx = config_.effects;
  // Every combination of law and effects is its own instantiation: the choice is made
  // here, once, and never again per contact or per step.
  auto pick = [&]<class Law>(const Law&) {
    auto choose = [&]<bool F, bool D, bool A>() {
      kernels_.step = [](RollingBearing& s) {
        auto& m = static_cast<Model&>(s);
        m.template forces<Law, F, D, A, false>(m.laws_.template get<Law>());
      };
      kernels_.recording = [](RollingBearing& s) {
        auto& m = static_cast<Model&>(s);
        m.template forces<Law, F, D, A, true>(m.laws_.template get<Law>());
      };
      if constexpr (std::is_base_of_v<OdeModel, Model>)
        kernels_.ode = [](RollingBearing& s) {
          auto& m = static_cast<Model&>(s);
          m.template forces<Law, F, D, A, false, true>(m.laws_.template get<Law>());
        };
    };
    // The ball_approach damper (A) only matters where there is damping.
    const bool approach = config_.contact.normal_damping == NormalDamping::ball_approach;
    if (fx.friction && fx.damping && approach)
      choose.template operator()<true, true, true>();
    else if (fx.friction && fx.damping)
      choose.template operator()<true, true, false>();
    else if (fx.friction)
      choose.template operator()<true, false, false>();
    else if (fx.damping && approach)
      choose.template operator()<false, true, true>();
    else if (fx.damping)
      choose.template operator()<false, true, false>();
    else
      choose.template operator()<false, false, false>();
    kernels_.potential_energy = [](const RollingBearing& s) {
      const auto& m = static_cast<const Model&>(s);
      return m.potential_energy(m.laws_.template get<Law>());
    };
  };
  const ContactSettings& c = config_.contact;
  laws_.power.exponent = c.exponent;
  if (c.law == ContactLawKind::linear)
    pick(laws_.linear);
  else if (c.exponent == 1.5)
    pick(laws_.hertz);
  else
    pick(laws_.power);
}

}  // namespace bearingsim::mechanics
