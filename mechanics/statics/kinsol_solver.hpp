// The one place that touches SUNDIALS' KINSOL: a small RAII wrapper around a Newton
// solve with a dense difference-quotient Jacobian and a line search.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace bearingsim::mechanics {

struct KinsolResult {
  bool converged = false;
  int flag = 0;         // KINSOL's return flag
  long iterations = 0;  // nonlinear iterations
  long residual_evaluations = 0;
  double residual_norm = 0.0;  // scaled, at the end
  std::string message;
};

class KinsolSolver {
 public:
  // residual(u, f): f = F(u); returns false if F cannot be evaluated at u (KINSOL then
  // shortens the step).
  using Residual = std::function<bool(std::span<const double> u, std::span<double> f)>;

  KinsolSolver(std::size_t size, Residual residual);
  ~KinsolSolver();
  KinsolSolver(const KinsolSolver&) = delete;
  KinsolSolver& operator=(const KinsolSolver&) = delete;

  // Solves F(u) = 0 from the initial guess in u. Scales: typical magnitudes of u and F
  // (KINSOL works with u/u_scale and F/f_scale). Tolerance on the scaled max-norm of F.
  // line_search: KINSOL's backtracking on the scaled 2-norm; without it, full Newton steps.
  KinsolResult solve(std::vector<double>& u, std::span<const double> u_scale,
                     std::span<const double> f_scale, double tolerance, long max_iterations,
                     bool line_search = true);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bearingsim::mechanics
