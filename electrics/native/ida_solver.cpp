// RAII wrapper of SUNDIALS IDA, the only file that touches IDA's handles (see ida_solver.hpp).
#include "electrics/native/ida_solver.hpp"

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bearingsim::electrics {

namespace {

// Everything IDA allocates, freed in reverse order whatever happens.
class Ida {
 public:
  Ida(const LinearDae& dae, const DaeOptions& options) : dae_(dae), b_(dae.size) {
    const auto n = sunindextype(dae.size);
    check(SUNContext_Create(nullptr, &context_) == 0, "SUNContext_Create");
    y_ = N_VNew_Serial(n, context_);
    yp_ = N_VNew_Serial(n, context_);
    id_ = N_VNew_Serial(n, context_);
    check(y_ && yp_ && id_, "N_VNew_Serial");
    N_VConst(0.0, y_);
    N_VConst(0.0, yp_);
    if (!dae.initial_state.empty())
      std::copy(dae.initial_state.begin(), dae.initial_state.end(), N_VGetArrayPointer(y_));
    if (!dae.initial_slope.empty())
      std::copy(dae.initial_slope.begin(), dae.initial_slope.end(), N_VGetArrayPointer(yp_));
    // Differential unknowns: 1; algebraic: 0 (LinearDae::algebraic).
    double* id = N_VGetArrayPointer(id_);
    for (std::size_t j = 0; j < dae.size; ++j) {
      id[j] = 0.0;
      for (std::size_t i = 0; i < dae.size; ++i)
        if (dae.capacitance[i * dae.size + j] != 0.0) id[j] = 1.0;
      if (!dae.algebraic.empty() && dae.algebraic[j]) id[j] = 0.0;
    }
    ida_ = IDACreate(context_);
    check(ida_ != nullptr, "IDACreate");
    check(IDAInit(ida_, &Ida::residual, 0.0, y_, yp_), "IDAInit");
    check(IDASStolerances(ida_, options.relative_tolerance, options.absolute_tolerance),
          "IDASStolerances");
    check(IDASetUserData(ida_, this), "IDASetUserData");
    check(IDASetId(ida_, id_), "IDASetId");
    // The algebraic unknowns (nodes without capacitors, source currents) follow the sources
    // at once, so they start with the wrong slope (x' = 0 from rest); they are exact given
    // the differential ones, so only those are in the error test (index-1 DAE practice).
    check(IDASetSuppressAlg(ida_, SUNTRUE), "IDASetSuppressAlg");
    if (options.max_step > 0.0) check(IDASetMaxStep(ida_, options.max_step), "IDASetMaxStep");
    check(IDASetMaxNumSteps(ida_, 1000000), "IDASetMaxNumSteps");
    // Its messages would go to stderr: they become the exception's text instead.
    IDASetErrHandlerFn(ida_, &Ida::on_error, this);
    matrix_ = SUNDenseMatrix(n, n, context_);
    linear_ = SUNLinSol_Dense(y_, matrix_, context_);
    check(matrix_ && linear_, "dense matrix / linear solver");
    check(IDASetLinearSolver(ida_, linear_, matrix_), "IDASetLinearSolver");
    check(IDASetJacFn(ida_, &Ida::jacobian), "IDASetJacFn");
  }

  // The differential unknowns' x'(0) (and the algebraic x(0), 0 from rest) made consistent
  // with F = 0, holding the algebraic slopes given: a capacitor on a source-driven node
  // starts charging at once, which x' = 0 would miss (IDA's first steps would then fail).
  void consistent_start(double first_output) { consistent(0.0, first_output, "IDACalcIC"); }
  ~Ida() {
    if (ida_) IDAFree(&ida_);
    if (linear_) SUNLinSolFree(linear_);
    if (matrix_) SUNMatDestroy(matrix_);
    for (N_Vector v : {y_, yp_, id_})
      if (v) N_VDestroy(v);
    if (context_) SUNContext_Free(&context_);
  }
  Ida(const Ida&) = delete;
  Ida& operator=(const Ida&) = delete;

  void stop_at(double t) { check(IDASetStopTime(ida_, t), "IDASetStopTime"); }
  void state(std::vector<double>& x) const {
    const double* y = N_VGetArrayPointer(y_);
    x.assign(y, y + dae_.size);
  }

  // Advances to `t` (interpolating when IDA stepped past it) and copies x(t) out.
  void solve_to(double t, std::vector<double>& x) {
    double reached = 0.0;
    const int flag = IDASolve(ida_, t, &reached, y_, yp_, IDA_NORMAL);
    check(flag, "IDASolve to t = " + std::to_string(t) + " s");
    const double* y = N_VGetArrayPointer(y_);
    x.assign(y, y + dae_.size);
  }

  // --- switching elements (DaeSwitching) ----------------------------------------------
  void watch_roots(const DaeSwitching& switching) {
    switching_ = &switching;
    check(IDARootInit(ida_, int(switching.roots), &Ida::roots), "IDARootInit");
  }
  // One internal step (or on to `t` in one call), stopping at a root: returns the time
  // reached, x then, and whether a root stopped it.
  double advance(double t, bool one_step, std::vector<double>& x, bool& at_root) {
    double reached = 0.0;
    const int flag = IDASolve(ida_, t, &reached, y_, yp_, one_step ? IDA_ONE_STEP : IDA_NORMAL);
    check(flag, "IDASolve to t = " + std::to_string(t) + " s");
    at_root = flag == IDA_ROOT_RETURN;
    const double* y = N_VGetArrayPointer(y_);
    x.assign(y, y + dae_.size);
    return reached;
  }
  void roots_found(std::vector<int>& found) {
    found.assign(switching_->roots, 0);
    check(IDAGetRootInfo(ida_, found.data()), "IDAGetRootInfo");
  }
  // After the DAE changed at t: restart from x(t), slopes and algebraic unknowns made
  // consistent with the new equations towards `toward`.
  void restart(double t, double toward) {
    if (dae_.algebraic_slopes) {
      std::vector<double> slope(dae_.size, std::numeric_limits<double>::quiet_NaN());
      dae_.algebraic_slopes(t, slope);
      double* yp = N_VGetArrayPointer(yp_);
      for (std::size_t j = 0; j < dae_.size; ++j)
        if (!std::isnan(slope[j])) yp[j] = slope[j];
    }
    check(IDAReInit(ida_, t, y_, yp_), "IDAReInit");
    consistent(t, toward,
               "IDACalcIC at t = " + std::to_string(t) + " s towards " + std::to_string(toward));
  }

 private:
  // IDACalcIC; where its Newton iteration does not converge (stiff networks: ohms of
  // asperity contacts beside picofarad films), the same consistent values from one dense
  // solve (consistent_values).
  void consistent(double t, double toward, const std::string& what) {
    if (IDACalcIC(ida_, IDA_YA_YDP_INIT, toward) >= 0) return;
    const std::size_t n = dae_.size;
    const double* id = N_VGetArrayPointer(id_);
    std::vector<bool> differential(n);
    for (std::size_t j = 0; j < n; ++j) differential[j] = id[j] != 0.0;
    if (!consistent_values(dae_, t, differential, std::span<double>(N_VGetArrayPointer(y_), n),
                           std::span<double>(N_VGetArrayPointer(yp_), n)))
      check(-1, what + " (and the direct solve: singular)");
    message_.clear();
    check(IDAReInit(ida_, t, y_, yp_), "IDAReInit");
  }

  void check(bool ok, const std::string& what) {
    if (!ok) throw DaeError("IDA: " + what + " failed" + (message_.empty() ? "" : ": " + message_));
  }
  void check(int flag, const std::string& what) {
    if (flag < 0)
      throw DaeError("IDA: " + what + " failed (flag " + std::to_string(flag) + ")" +
                     (message_.empty() ? "" : ": " + message_));
  }

  // F(t, x, x') = C·x' + G·x − b(t).
  static int residual(double t, N_Vector y, N_Vector yp, N_Vector r, void* data) {
    auto* self = static_cast<Ida*>(data);
    const LinearDae& d = self->dae_;
    const double* x = N_VGetArrayPointer(y);
    const double* xp = N_VGetArrayPointer(yp);
    double* out = N_VGetArrayPointer(r);
    try {
      d.source(t, self->b_);
    } catch (...) {
      return -1;
    }
    for (std::size_t i = 0; i < d.size; ++i) {
      double sum = -self->b_[i];
      const double* c = d.capacitance.data() + i * d.size;
      const double* g = d.conductance.data() + i * d.size;
      for (std::size_t j = 0; j < d.size; ++j) sum += c[j] * xp[j] + g[j] * x[j];
      out[i] = sum;
    }
    return 0;
  }

  // ∂F/∂x + cj·∂F/∂x' = G + cj·C: constant but for cj.
  static int jacobian(double, double cj, N_Vector, N_Vector, N_Vector, SUNMatrix J, void* data,
                      N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Ida*>(data);
    const LinearDae& d = self->dae_;
    for (std::size_t i = 0; i < d.size; ++i)
      for (std::size_t j = 0; j < d.size; ++j)
        SM_ELEMENT_D(J, sunindextype(i), sunindextype(j)) =
            d.conductance[i * d.size + j] + cj * d.capacitance[i * d.size + j];
    return 0;
  }

  static int roots(double t, N_Vector y, N_Vector, double* g, void* data) {
    auto* self = static_cast<Ida*>(data);
    const std::size_t n = self->dae_.size;
    const double* x = N_VGetArrayPointer(y);
    self->switching_->root_functions(t, std::span<const double>(x, n),
                                     std::span<double>(g, self->switching_->roots));
    return 0;
  }

  static void on_error(int, const char*, const char* function, char* message, void* data) {
    static_cast<Ida*>(data)->message_ =
        std::string(function ? function : "") + ": " + (message ? message : "");
  }

  const LinearDae& dae_;
  const DaeSwitching* switching_ = nullptr;
  std::vector<double> b_;
  std::string message_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr, yp_ = nullptr, id_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_ = nullptr;
  void* ida_ = nullptr;
};

// The loop of integrate_linear_dae with switching elements: every stop (a source corner, a
// report time) is reached through IDA's root finding; at a root the switching elements
// change the DAE and IDA restarts there.
std::vector<std::vector<double>> integrate_switched(Ida& ida, std::span<const double> times,
                                                    const DaeOptions& options,
                                                    std::vector<std::vector<double>> out) {
  const DaeSwitching& switching = *options.switching;
  ida.watch_roots(switching);
  std::vector<double> x;
  std::vector<int> found;
  auto breakpoint = options.breakpoints.begin();
  double t = 0.0;
  // CalcIC after a restart at t looks towards a later time (which sets the size of its trial
  // step): the next report time, not a corner that may follow within nanoseconds.
  auto restart = [&](std::size_t k) {
    double toward = times[k];
    if (!(toward > t)) toward = k + 1 < times.size() ? times[k + 1] : t * (1.0 + 1e-9) + 1e-15;
    ida.restart(t, toward);
  };
  for (std::size_t k = 1; k < times.size(); ++k) {
    while (true) {
      while (breakpoint != options.breakpoints.end() && *breakpoint <= t) ++breakpoint;
      const bool to_corner = breakpoint != options.breakpoints.end() && *breakpoint < times[k];
      const double stop = to_corner ? *breakpoint : times[k];
      ida.stop_at(stop);
      const bool one_step = switching.stepping && switching.stepping();
      bool at_root = false;
      t = ida.advance(stop, one_step, x, at_root);
      if (one_step && switching.observe) switching.observe(t, x);
      if (at_root) {
        ida.roots_found(found);
        if (switching.on_root(t, x, found)) restart(k);
        // A root on the report time itself (a recovery ending there): reported, and no
        // solve of zero length from it.
        if (t >= times[k]) break;
        continue;
      }
      // A source's corner is a kink in the solution's slope: the multistep history across it
      // is no use (with a film discharged to millivolts, the error test cannot pass a kink of
      // the drive's edges at any step), so IDA starts afresh there.
      if (to_corner && t >= stop) {
        restart(k);
        continue;
      }
      if (t >= times[k]) break;
    }
    out.push_back(x);
  }
  return out;
}

}  // namespace

bool consistent_values(const LinearDae& dae, double t, const std::vector<bool>& differential,
                       std::span<double> x, std::span<double> slope) {
  const std::size_t n = dae.size;
  std::vector<double> b(n);
  dae.source(t, b);
  Eigen::MatrixXd m(n, n);
  Eigen::VectorXd rhs(n);
  for (std::size_t i = 0; i < n; ++i) {
    rhs[Eigen::Index(i)] = b[i];
    for (std::size_t j = 0; j < n; ++j) {
      const double c = dae.capacitance[i * n + j], g = dae.conductance[i * n + j];
      m(Eigen::Index(i), Eigen::Index(j)) = differential[j] ? c : g;
      rhs[Eigen::Index(i)] -= differential[j] ? g * x[j] : c * slope[j];
    }
  }
  // Columns of slopes (farads) beside columns of values (siemens: a milliohm metallic contact
  // is 1e4 S, a femtofarad film 1e-15 F) differ by 1e19: scaled to a largest entry of 1 per
  // column, then per row, before the LU, or its rank test would call the slopes' columns
  // zero (docs/model.md §14.3).
  const Eigen::VectorXd column_scale = m.cwiseAbs().colwise().maxCoeff().transpose();
  if ((column_scale.array() == 0.0).any()) return false;
  m = m * column_scale.cwiseInverse().asDiagonal();
  const Eigen::VectorXd row_scale = m.cwiseAbs().rowwise().maxCoeff();
  if ((row_scale.array() == 0.0).any()) return false;
  m = row_scale.cwiseInverse().asDiagonal() * m;
  rhs = rhs.cwiseQuotient(row_scale);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  if (!lu.isInvertible()) return false;
  const Eigen::VectorXd z = lu.solve(rhs).cwiseQuotient(column_scale);
  for (std::size_t j = 0; j < n; ++j) (differential[j] ? slope[j] : x[j]) = z[Eigen::Index(j)];
  return true;
}

std::vector<std::vector<double>> integrate_linear_dae(const LinearDae& dae,
                                                      std::span<const double> times,
                                                      const DaeOptions& options) {
  const std::size_t n = dae.size;
  if (dae.capacitance.size() != n * n || dae.conductance.size() != n * n || !dae.source)
    throw std::invalid_argument("integrate_linear_dae: C and G must be size × size, b given");
  if (times.empty() || times[0] != 0.0 || !std::is_sorted(times.begin(), times.end()))
    throw std::invalid_argument("integrate_linear_dae: the times must rise from 0");
  const bool from_rest = dae.initial_state.empty();
  if (!from_rest && dae.initial_state.size() != n)
    throw std::invalid_argument("integrate_linear_dae: the initial state must have size values");
  std::vector<double> b(n);
  dae.source(0.0, b);
  for (double v : b)
    if (v != 0.0 && from_rest)
      throw std::invalid_argument(
          "integrate_linear_dae: the sources must be 0 at t = 0 (the system starts from rest)");
  std::vector<std::vector<double>> out;
  out.reserve(times.size());
  out.emplace_back(n, 0.0);
  if (n == 0) {
    out.resize(times.size());
    return out;
  }
  Ida ida(dae, options);
  ida.consistent_start(times.size() > 1 ? times[1] : 1.0);
  if (!from_rest) ida.state(out.front());  // the algebraic unknowns made consistent
  if (options.switching) return integrate_switched(ida, times, options, std::move(out));
  std::vector<double> x;
  auto breakpoint = options.breakpoints.begin();
  for (std::size_t k = 1; k < times.size(); ++k) {
    // Corners of the sources before this output time: stop on each (IDA never steps across
    // one), then go on.
    while (breakpoint != options.breakpoints.end() && *breakpoint < times[k]) {
      if (*breakpoint > times[k - 1]) {
        ida.stop_at(*breakpoint);
        ida.solve_to(*breakpoint, x);
      }
      ++breakpoint;
    }
    // Stopping at every report time makes IDA land on it rather than interpolate there: the
    // algebraic unknowns, out of the error test, are then exact solutions of the constraints.
    ida.stop_at(times[k]);
    ida.solve_to(times[k], x);
    out.push_back(x);
  }
  return out;
}

}  // namespace bearingsim::electrics
