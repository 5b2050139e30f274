#include "mechanics/statics/kinsol_solver.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <stdexcept>

namespace bearingsim::mechanics {

struct KinsolSolver::Impl {
  std::size_t n = 0;
  Residual residual;
  SUNContext context = nullptr;
  N_Vector u = nullptr, u_scale = nullptr, f_scale = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear = nullptr;
  void* kinsol = nullptr;

  static int evaluate(N_Vector u, N_Vector f, void* data) {
    auto* self = static_cast<Impl*>(data);
    const std::span<const double> in(N_VGetArrayPointer(u), self->n);
    const std::span<double> out(N_VGetArrayPointer(f), self->n);
    try {
      return self->residual(in, out) ? 0 : 1;  // > 0: recoverable, KINSOL backs off
    } catch (...) {
      return -1;
    }
  }

  ~Impl() {
    if (kinsol) KINFree(&kinsol);
    if (linear) SUNLinSolFree(linear);
    if (jacobian) SUNMatDestroy(jacobian);
    for (N_Vector v : {u, u_scale, f_scale})
      if (v) N_VDestroy(v);
    if (context) SUNContext_Free(&context);
  }
};

KinsolSolver::KinsolSolver(std::size_t size, Residual residual) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.n = size;
  s.residual = std::move(residual);
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::runtime_error(std::string("KINSOL: ") + what + " failed");
  };
  check(SUNContext_Create(nullptr, &s.context) == 0, "SUNContext_Create");
  const auto n = sunindextype(size);
  s.u = N_VNew_Serial(n, s.context);
  s.u_scale = N_VNew_Serial(n, s.context);
  s.f_scale = N_VNew_Serial(n, s.context);
  check(s.u && s.u_scale && s.f_scale, "N_VNew_Serial");
  s.kinsol = KINCreate(s.context);
  check(s.kinsol != nullptr, "KINCreate");
  check(KINInit(s.kinsol, &Impl::evaluate, s.u) == KIN_SUCCESS, "KINInit");
  check(KINSetUserData(s.kinsol, &s) == KIN_SUCCESS, "KINSetUserData");
  s.jacobian = SUNDenseMatrix(n, n, s.context);
  s.linear = SUNLinSol_Dense(s.u, s.jacobian, s.context);
  check(s.jacobian && s.linear, "dense matrix / linear solver");
  check(KINSetLinearSolver(s.kinsol, s.linear, s.jacobian) == KIN_SUCCESS, "KINSetLinearSolver");
  // Contacts open and close as the unknowns move: the Jacobian is piecewise constant, so
  // it is refreshed at every iteration rather than reused.
  check(KINSetMaxSetupCalls(s.kinsol, 1) == KIN_SUCCESS, "KINSetMaxSetupCalls");
  KINSetErrHandlerFn(
      s.kinsol, [](int, const char*, const char*, char*, void*) {}, nullptr);
}

KinsolSolver::~KinsolSolver() = default;

KinsolResult KinsolSolver::solve(std::vector<double>& u, std::span<const double> u_scale,
                                 std::span<const double> f_scale, double tolerance,
                                 long max_iterations, bool line_search) {
  Impl& s = *impl_;
  if (u.size() != s.n || u_scale.size() != s.n || f_scale.size() != s.n)
    throw std::invalid_argument("KinsolSolver::solve: vector sizes differ from the system's");
  std::copy(u.begin(), u.end(), N_VGetArrayPointer(s.u));
  // KINSOL's scales are inverse magnitudes.
  for (std::size_t i = 0; i < s.n; ++i) {
    N_VGetArrayPointer(s.u_scale)[i] = 1.0 / u_scale[i];
    N_VGetArrayPointer(s.f_scale)[i] = 1.0 / f_scale[i];
  }
  KINSetFuncNormTol(s.kinsol, tolerance);
  KINSetScaledStepTol(s.kinsol, 1e-14);
  KINSetNumMaxIters(s.kinsol, max_iterations);
  KinsolResult r;
  r.flag = KINSol(s.kinsol, s.u, line_search ? KIN_LINESEARCH : KIN_NONE, s.u_scale, s.f_scale);
  r.converged = r.flag == KIN_SUCCESS || r.flag == KIN_INITIAL_GUESS_OK;
  KINGetNumNonlinSolvIters(s.kinsol, &r.iterations);
  KINGetNumFuncEvals(s.kinsol, &r.residual_evaluations);
  KINGetFuncNorm(s.kinsol, &r.residual_norm);
  char* name = KINGetReturnFlagName(r.flag);
  r.message = name ? name : "?";
  free(name);
  std::copy(N_VGetArrayPointer(s.u), N_VGetArrayPointer(s.u) + s.n, u.begin());
  return r;
}

}  // namespace bearingsim::mechanics
