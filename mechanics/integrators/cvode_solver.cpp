#include "mechanics/integrators/cvode_solver.hpp"

#include "support/interrupt.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace bearingsim::mechanics {

struct CvodeSolver::Impl {
  Rhs rhs;
  Roots roots;
  SUNContext context = nullptr;
  std::size_t n = 0;
  N_Vector y = nullptr, abs_tol = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear = nullptr;
  SUNNonlinearSolver fixed_point = nullptr;
  void* cvode = nullptr;
  long steps_before = 0, rhs_before = 0;  // counts of the solvers already released

  static int evaluate(double t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    if (support::interrupt_requested()) {  // unrecoverable: CVode returns at once
      self->interrupted = true;
      return -1;
    }
    try {
      self->rhs(t, {N_VGetArrayPointer(y), self->n}, {N_VGetArrayPointer(ydot), self->n});
      return 0;
    } catch (...) {
      return -1;
    }
  }
  static int evaluate_roots(double t, N_Vector y, double* g, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->roots(t, {N_VGetArrayPointer(y), self->n}, {g, std::size_t(self->root_count)});
      return 0;
    } catch (...) {
      return -1;
    }
  }
  int root_count = 0;
  bool interrupted = false;  // the last failure was an interrupt request
  // CVODE's own messages (it would print them to stderr): kept for the exception's text.
  std::string messages;
  static void collect(int /*code*/, const char* module, const char* function, char* msg,
                      void* data) {
    auto& text = static_cast<Impl*>(data)->messages;
    if (!text.empty()) text += '\n';
    text += std::string("[") + module + " " + function + "] " + msg;
  }

  void release() {
    if (cvode) {
      long s = 0, f = 0;
      CVodeGetNumSteps(cvode, &s);
      CVodeGetNumRhsEvals(cvode, &f);
      steps_before += s;
      rhs_before += f;
      CVodeFree(&cvode);
    }
    if (linear) SUNLinSolFree(linear);
    if (jacobian) SUNMatDestroy(jacobian);
    if (fixed_point) SUNNonlinSolFree(fixed_point);
    for (N_Vector v : {y, abs_tol})
      if (v) N_VDestroy(v);
    linear = nullptr;
    jacobian = nullptr;
    fixed_point = nullptr;
    y = abs_tol = nullptr;
  }
  ~Impl() {
    release();
    if (context) SUNContext_Free(&context);
  }
};

namespace {
// CVodeGetReturnFlagName returns a malloc'd string the caller owns.
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string text = name ? name : "?";
  std::free(name);
  return text;
}

void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE: ") + what + " failed (" + flag_name(flag) + ")");
}
}  // namespace

CvodeSolver::CvodeSolver(CvodeOptions options, Rhs rhs, Roots roots)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (options_.method != "adams" && options_.method != "bdf")
    throw std::invalid_argument("unknown CVODE method '" + options_.method +
                                "' (known: adams, bdf)");
  if (!(options_.relative_tolerance > 0.0) || !(options_.absolute_tolerance > 0.0) ||
      !(options_.spring_absolute_tolerance > 0.0))
    throw std::invalid_argument("CVODE tolerances must be positive");
  impl_->rhs = std::move(rhs);
  impl_->roots = std::move(roots);
  if (SUNContext_Create(nullptr, &impl_->context) != 0)
    throw std::runtime_error("CVODE: SUNContext_Create failed");
}

CvodeSolver::~CvodeSolver() = default;

void CvodeSolver::reset(double t0, std::span<const double> y0,
                        std::span<const double> tolerance_scale, std::size_t root_count) {
  Impl& s = *impl_;
  const bool same_size = s.cvode != nullptr && y0.size() == s.n;
  if (!same_size) {
    s.release();
    s.n = y0.size();
    s.y = N_VNew_Serial(sunindextype(s.n), s.context);
    s.abs_tol = N_VNew_Serial(sunindextype(s.n), s.context);
    if (!s.y || !s.abs_tol) throw std::runtime_error("CVODE: N_VNew_Serial failed");
  }
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(s.y));
  double* tol = N_VGetArrayPointer(s.abs_tol);
  for (std::size_t i = 0; i < s.n; ++i) tol[i] = options_.absolute_tolerance * tolerance_scale[i];
  if (same_size) {
    long steps = 0, rhs = 0;  // CVodeReInit zeroes its counters: keep them
    CVodeGetNumSteps(s.cvode, &steps);
    CVodeGetNumRhsEvals(s.cvode, &rhs);
    s.steps_before += steps;
    s.rhs_before += rhs;
    check(CVodeReInit(s.cvode, t0, s.y), "CVodeReInit");
  } else {
    s.cvode = CVodeCreate(options_.method == "bdf" ? CV_BDF : CV_ADAMS, s.context);
    if (!s.cvode) throw std::runtime_error("CVODE: CVodeCreate failed");
    check(CVodeSetErrHandlerFn(s.cvode, &Impl::collect, &s), "CVodeSetErrHandlerFn");
    check(CVodeInit(s.cvode, &Impl::evaluate, t0, s.y), "CVodeInit");
    check(CVodeSetUserData(s.cvode, &s), "CVodeSetUserData");
    check(CVodeSetMaxNumSteps(s.cvode, 1000000), "CVodeSetMaxNumSteps");
    if (options_.max_step > 0.0)
      check(CVodeSetMaxStep(s.cvode, options_.max_step), "CVodeSetMaxStep");
    if (options_.method == "bdf") {
      s.jacobian = SUNDenseMatrix(sunindextype(s.n), sunindextype(s.n), s.context);
      s.linear = SUNLinSol_Dense(s.y, s.jacobian, s.context);
      if (!s.jacobian || !s.linear) throw std::runtime_error("CVODE: dense solver failed");
      check(CVodeSetLinearSolver(s.cvode, s.linear, s.jacobian), "CVodeSetLinearSolver");
    } else {
      s.fixed_point = SUNNonlinSol_FixedPoint(s.y, 0, s.context);
      if (!s.fixed_point) throw std::runtime_error("CVODE: SUNNonlinSol_FixedPoint failed");
      check(CVodeSetNonlinearSolver(s.cvode, s.fixed_point), "CVodeSetNonlinearSolver");
    }
  }
  check(CVodeSVtolerances(s.cvode, options_.relative_tolerance, s.abs_tol), "CVodeSVtolerances");
  s.root_count = int(root_count);
  check(CVodeRootInit(s.cvode, s.root_count, root_count ? &Impl::evaluate_roots : nullptr),
        "CVodeRootInit");
  // A restart sits on the root that caused it: that function starts at zero, by design.
  if (root_count) check(CVodeSetNoInactiveRootWarn(s.cvode), "CVodeSetNoInactiveRootWarn");
}

void CvodeSolver::set_stop_time(double t) {
  check(CVodeSetStopTime(impl_->cvode, t), "CVodeSetStopTime");
}

CvodeSolver::Outcome CvodeSolver::advance(double tout, std::span<double> y, double& t_reached) {
  Impl& s = *impl_;
  const int flag = CVode(s.cvode, tout, s.y, &t_reached, CV_NORMAL);
  if (flag < 0 && s.interrupted) {
    s.interrupted = false;
    s.messages.clear();
    throw Interrupted("CVODE: interrupted at t = " + std::to_string(t_reached) + " s");
  }
  if (flag < 0) {
    // First line: what failed; then CVODE's own account (the run writes it to run.log).
    std::string what = std::string("CVODE: CVode failed (") + flag_name(flag) +
                       ") at t = " + std::to_string(t_reached) + " s";
    if (!s.messages.empty()) what += "\n" + s.messages;
    s.messages.clear();
    throw std::runtime_error(what);
  }
  s.messages.clear();  // warnings of a step that went well
  const double* p = N_VGetArrayPointer(s.y);
  std::copy(p, p + s.n, y.begin());
  return flag == CV_ROOT_RETURN ? Outcome::root : Outcome::reached;
}

long CvodeSolver::steps() const {
  long n = 0;
  if (impl_->cvode) CVodeGetNumSteps(impl_->cvode, &n);
  return impl_->steps_before + n;
}

long CvodeSolver::rhs_evaluations() const {
  long n = 0;
  if (impl_->cvode) CVodeGetNumRhsEvals(impl_->cvode, &n);
  return impl_->rhs_before + n;
}

}  // namespace bearingsim::mechanics
