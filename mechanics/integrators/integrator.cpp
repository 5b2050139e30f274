#include "mechanics/integrators/integrator.hpp"

#include <map>
#include <stdexcept>

#include "support/registry.hpp"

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

void CvodeIntegrator::check(const BearingModel& system) const {
  if (dynamic_cast<const OdeModel*>(&system) == nullptr)
    throw std::invalid_argument("cvode integrates rigid rings only (their ODE form); use verlet");
}

void CvodeIntegrator::init(BearingModel& system, double dt) {
  check(system);
  ode_ = dynamic_cast<OdeModel*>(&system);
  dt_ = dt;
  start_time_ = system.time();
  start_step_ = system.steps();
  system.set_time_step(dt);
  solver_ = std::make_unique<CvodeSolver>(
      options_,
      [this](double t, std::span<const double> y, std::span<double> ydot) {
        ode_->ode_rhs(t, y, ydot);
      },
      [this](double t, std::span<const double> y, std::span<double> g) {
        ode_->ode_roots(t, y, g);
      });
  system.update_neighbours();
  restart(system);
  schedule_stop(system.steps());
  ode_->ode_observe();
}

// A new ODE form at the system's present state: which springs are states has changed.
void CvodeIntegrator::restart(BearingModel& system) {
  const std::size_t n = ode_->ode_prepare();
  y_.assign(n, 0.0);
  scale_.assign(n, 1.0);
  ode_->ode_state(y_);
  ode_->ode_tolerance_scale(scale_);
  const double spring_scale = options_.spring_absolute_tolerance / options_.absolute_tolerance;
  for (std::size_t i = ode_->ode_first_spring(); i < n; ++i) scale_[i] = spring_scale;
  solver_->reset(system.time(), y_, scale_, ode_->ode_root_count());
  if (stop_time_ > system.time()) solver_->set_stop_time(stop_time_);
  ++restarts_;
}

// The next window's end after a step; without windows, none (CVODE then steps freely and
// each step() is an interpolation).
void CvodeIntegrator::schedule_stop(long long after_step) {
  if (window_steps_ <= 0) return;
  const long long k = (after_step - start_step_) / window_steps_ + 1;
  stop_time_ = step_time(start_step_ + k * window_steps_);
  solver_->set_stop_time(stop_time_);
}

void CvodeIntegrator::step(BearingModel& system) {
  const long long next_step = system.steps() + 1;
  const double tout = step_time(next_step);
  const bool window_end = window_steps_ > 0 && (next_step - start_step_) % window_steps_ == 0;
  // y_ holds the last state the solver accepted; a failed or interrupted advance leaves the
  // model at a trial state of its right-hand side, so it is put back there.
  double accepted = system.time();
  for (;;) {
    double reached = tout;
    CvodeSolver::Outcome outcome;
    try {
      outcome = solver_->advance(tout, y_, reached);
    } catch (...) {
      ode_->ode_set_state(accepted, y_);
      throw;
    }
    ode_->ode_set_state(reached, y_);
    accepted = reached;
    if (outcome == CvodeSolver::Outcome::reached) break;
    // A contact closed or opened at `reached`: CVODE restarts there with the new form.
    ++contact_events_;
    system.update_neighbours();
    restart(system);
  }
  // The lists follow the balls; the springs of closed contacts keep their places in y.
  system.update_neighbours();
  ode_->ode_observe();
  system.count_step();
  if (window_end) schedule_stop(next_step);
}

std::vector<std::pair<std::string, double>> CvodeIntegrator::counters() const {
  return {{"cvode_steps", double(solver_ ? solver_->steps() : 0)},
          {"cvode_rhs_evaluations", double(solver_ ? solver_->rhs_evaluations() : 0)},
          {"cvode_restarts", double(restarts_)},
          {"contact_events", double(contact_events_)}};
}

namespace {
// The integrators by name, after LAMMPS's style registry: a new one is one line here.
using IntegratorRegistry = support::Registry<Integrator, const IntegratorOptions&>;
const IntegratorRegistry& integrator_registry() {
  static const IntegratorRegistry registry(
      "integrator", {{"verlet",
                      [](const IntegratorOptions&) -> std::unique_ptr<Integrator> {
                        return std::make_unique<VerletIntegrator>();
                      }},
                     {"cvode", [](const IntegratorOptions& o) -> std::unique_ptr<Integrator> {
                        return std::make_unique<CvodeIntegrator>(o.cvode);
                      }}});
  return registry;
}
}  // namespace

std::unique_ptr<Integrator> make_integrator(const std::string& name,
                                            const IntegratorOptions& options) {
  return integrator_registry().make(name, options);
}

std::vector<std::string> integrator_names() {
  return integrator_registry().names();
}

}  // namespace bearingsim::mechanics
