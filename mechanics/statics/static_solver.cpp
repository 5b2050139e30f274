#include "mechanics/statics/static_solver.hpp"

#include <chrono>
#include <cmath>

namespace bearingsim::mechanics {

namespace {

// KINSOL's line search needs sufficient decrease of the scaled 2-norm along the Newton
// direction, and the residual is only piecewise smooth: every contact that opens or closes
// is a kink (docs/model.md §5.4). Near one the search can fail although the iterate is
// close (KIN_LINESEARCH_NONCONV at a scaled residual of 1e-4, at loads from 300 N to 4 kN
// on the 6208's packings). Then: full Newton steps from there, which cross kinks; failing
// that, continuation in load from a fifth of it, each stage from the last one's solution.
KinsolResult solve_robustly(KinsolSolver& solver, std::vector<double>& u,
                            std::span<const double> u_scale, std::span<const double> f_scale,
                            double tolerance, double& load_scale) {
  auto attempt = [&](std::vector<double>& v) {
    KinsolResult r = solver.solve(v, u_scale, f_scale, tolerance, 200, true);
    if (r.converged) return r;
    const long iterations = r.iterations, evaluations = r.residual_evaluations;
    r = solver.solve(v, u_scale, f_scale, tolerance, 200, false);
    r.iterations += iterations;
    r.residual_evaluations += evaluations;
    return r;
  };
  const std::vector<double> start = u;
  load_scale = 1.0;
  KinsolResult r = attempt(u);
  if (r.converged) return r;
  long iterations = r.iterations, evaluations = r.residual_evaluations;
  u = start;
  for (double fraction : {0.2, 0.4, 0.6, 0.8, 1.0}) {
    load_scale = fraction;
    r = attempt(u);
    iterations += r.iterations;
    evaluations += r.residual_evaluations;
    if (!r.converged) break;
  }
  load_scale = 1.0;
  r.iterations = iterations;
  r.residual_evaluations = evaluations;
  if (r.converged) r.message += " (continuation in load)";
  return r;
}

}  // namespace

StaticEquilibrium solve_static_equilibrium(RigidBearing& bearing, double tolerance) {
  const auto start = std::chrono::steady_clock::now();
  const int Z = bearing.balls();
  const auto& drive = bearing.config().drive;
  const double t = std::max(bearing.time(), drive.load_ramp);  // the full load
  const double Fx = drive.load_x, Fy = drive.load_y;
  const double F = std::max(1.0, std::hypot(Fx, Fy));
  // Each ball stays on its ray from the centre: its angle now.
  std::vector<double> ex(Z), ey(Z);
  double pitch = 0.0;
  for (int b = 0; b < Z; ++b) {
    const double r = std::hypot(bearing.ball_x()[b], bearing.ball_y()[b]);
    ex[b] = bearing.ball_x()[b] / r;
    ey[b] = bearing.ball_y()[b] / r;
    pitch += r / Z;
  }
  // A ball out of contact feels no force wherever it is: a spring far weaker than any
  // contact (1e-9 of a ball–particle Kn) holds it on the pitch circle so that the system
  // stays regular; on a loaded ball it moves the balance by ~1e-6 N.
  const double mean_k = linear_normal_stiffness(bearing.config().ball_material.youngs_modulus,
                                                bearing.geometry().ball_radius, 1e-4);
  const double k_hold = 1e-9 * mean_k;
  std::vector<double> bx(Z), by(Z);
  // The load's fraction (1: the full load; below 1 only while continuing in load, where the
  // shaft's residual takes back the part of the load not yet applied).
  double load_scale = 1.0;
  auto residual = [&](std::span<const double> u, std::span<double> f) {
    for (int b = 0; b < Z; ++b) {
      bx[b] = u[2 + b] * ex[b];
      by[b] = u[2 + b] * ey[b];
    }
    bearing.set_static_configuration(t, u[0], u[1], bx, by);
    bearing.compute_forces();
    f[0] = bearing.shaft_force_x() - (1.0 - load_scale) * Fx;
    f[1] = bearing.shaft_force_y() - (1.0 - load_scale) * Fy;
    for (int b = 0; b < Z; ++b)
      f[2 + b] = bearing.ball_force_x()[b] * ex[b] + bearing.ball_force_y()[b] * ey[b] -
                 k_hold * (u[2 + b] - pitch);
    return std::isfinite(f[0]) && std::isfinite(f[1]);
  };
  // Initial guess: the shaft pressed in by what one micro-contact would take of half the
  // load, the balls half-way — enough contacts for a first Jacobian that is not empty.
  const double N = bearing.config().contact.exponent_used();
  const double k = law_stiffness(bearing.config().contact, mean_k);
  const double guess = std::pow(0.5 * F / k, 1.0 / N);
  std::vector<double> u(2 + Z);
  u[0] = bearing.shaft_x() + guess * Fx / F;
  u[1] = bearing.shaft_y() + guess * Fy / F;
  for (int b = 0; b < Z; ++b)
    u[2 + b] = pitch + 0.5 * guess * std::max(0.0, (Fx * ex[b] + Fy * ey[b]) / F);
  std::vector<double> u_scale(2 + Z, guess), f_scale(2 + Z, F / Z);
  KinsolSolver solver(u.size(), residual);
  StaticEquilibrium out;
  out.solver = solve_robustly(solver, u, u_scale, f_scale, tolerance, load_scale);
  // Leave the bearing at the solution, with its loads recorded.
  std::vector<double> f(u.size());
  bearing.request_recording();
  residual(u, f);
  out.shaft_x = u[0];
  out.shaft_y = u[1];
  out.ball_radius.assign(u.begin() + 2, u.end());
  out.method = "KINSOL (Newton, dense difference-quotient Jacobian, line search)";
  out.figures = {{"unknowns", double(u.size())}};
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace bearingsim::mechanics
