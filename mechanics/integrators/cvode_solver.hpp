// A small RAII wrapper around SUNDIALS CVODE: the only file that sees its handles is
// cvode_solver.cpp. The system is y' = f(t, y) with root functions g(t, y); reset() starts
// a new problem (a new size re-creates the solver, the same size re-initialises it).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

namespace bearingsim::mechanics {

struct CvodeOptions {
  std::string method = "adams";  // "adams" (non-stiff, fixed point) or "bdf" (Newton, dense)
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-12;  // [m]: scaled per component by the model
  // [m] for the tangential springs: their rate jumps where a contact starts or stops
  // sliding, and a tolerance as tight as the positions' makes CVODE crawl through every
  // jump; their error acts on the motion only while they stick.
  double spring_absolute_tolerance = 1e-9;
  double max_step = 0.0;  // [s]; 0 = no limit
};

// An advance stopped by support::request_interrupt() (the run's signal handler, docs/model.md
// §5.3): CVODE's right-hand side fails at once, the solver is left at its last accepted state.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CvodeSolver {
 public:
  using Rhs = std::function<void(double t, std::span<const double> y, std::span<double> ydot)>;
  using Roots = std::function<void(double t, std::span<const double> y, std::span<double> g)>;

  CvodeSolver(CvodeOptions options, Rhs rhs, Roots roots);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  // Starts from y0 at t0; tolerance_scale weighs the absolute tolerance per component.
  void reset(double t0, std::span<const double> y0, std::span<const double> tolerance_scale,
             std::size_t root_count);
  // CVODE will not step past t (a coupling window's end).
  void set_stop_time(double t);

  enum class Outcome { reached, root };
  // Advances towards tout; y receives the solution at t_reached (tout, or a root before it).
  Outcome advance(double tout, std::span<double> y, double& t_reached);

  long steps() const;
  long rhs_evaluations() const;
  const CvodeOptions& options() const { return options_; }

 private:
  struct Impl;
  CvodeOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bearingsim::mechanics
