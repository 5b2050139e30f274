// Time integrators behind one small interface, after MFEM's ODESolver: init() once, then
// step() advances the system by dt. Explicit velocity Verlet is the DEM's own scheme; a
// SUNDIALS integrator implements the same interface.
#pragma once

#include <memory>
#include <string>

#include "mechanics/bearing_model.hpp"

namespace bearingsim::mechanics {

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  virtual void init(BearingModel& system, double dt) = 0;
  virtual void step(BearingModel& system) = 0;
};

// Velocity Verlet (kick–drift–kick). Forces are evaluated with the half-step velocities,
// as DEM codes do for velocity-dependent (damping) forces. Symplectic without damping.
class VerletIntegrator final : public Integrator {
 public:
  std::string name() const override { return "verlet"; }
  void init(BearingModel& system, double dt) override;
  void step(BearingModel& system) override;

 private:
  double dt_ = 0.0;
};

// Built from the scene's `time.integrator` string; unknown names throw, listing the known.
std::unique_ptr<Integrator> make_integrator(const std::string& name);

}  // namespace bearingsim::mechanics
