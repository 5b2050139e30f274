#include "mechanics/integrator.hpp"

#include <stdexcept>

namespace bearingsim::mechanics {

void VerletIntegrator::init(BearingModel& system, double dt) {
  dt_ = dt;
  system.set_time_step(dt);
  system.update_neighbours();
  system.compute_forces();
}

void VerletIntegrator::step(BearingModel& system) {
  const double half = 0.5 * dt_;
  system.kick(half);
  system.drift(dt_);
  system.update_neighbours();
  system.compute_forces();
  system.kick(half);
  system.count_step();
}

std::unique_ptr<Integrator> make_integrator(const std::string& name) {
  if (name == "verlet") return std::make_unique<VerletIntegrator>();
  throw std::invalid_argument("unknown integrator '" + name + "' (known: verlet)");
}

}  // namespace bearingsim::mechanics
