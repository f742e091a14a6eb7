#include "ambsynth/analysis/time_integration.h"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <lapacke.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <vector>

namespace ambsynth {

namespace {

// What the C callbacks reach through CVODE's user data. A callback never lets
// an exception unwind through CVODE's frames: it stores it, returns -1 (an
// unrecoverable failure, so CVODE returns at once) and the caller rethrows.
struct CallbackData {
  const OdeSystem* system = nullptr;
  int n = 0;
  Eigen::VectorXd x, xdot, g;
  Eigen::MatrixXd J;
  std::exception_ptr error;
  std::string message;  // CVODE's last error message
};

Eigen::Map<Eigen::VectorXd> View(N_Vector v, int n) {
  return Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v), n);
}

int Rhs(double t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    d->x = View(y, d->n);
    d->system->rhs(t, d->x, &d->xdot);
    if (!d->xdot.allFinite()) return 1;  // recoverable: CVODE retries a smaller step
    View(ydot, d->n) = d->xdot;
    return 0;
  } catch (...) {
    d->error = std::current_exception();
    return -1;
  }
}

int Jac(double t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user, N_Vector, N_Vector,
        N_Vector) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    d->x = View(y, d->n);
    d->system->jacobian(t, d->x, &d->J);
    // SUNDIALS' dense matrices are column-major with leading dimension n.
    Eigen::Map<Eigen::MatrixXd>(SM_DATA_D(J), d->n, d->n) = d->J;
    return 0;
  } catch (...) {
    d->error = std::current_exception();
    return -1;
  }
}

int Roots(double t, N_Vector y, double* gout, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    d->x = View(y, d->n);
    d->system->root_functions(t, d->x, &d->g);
    Eigen::Map<Eigen::VectorXd>(gout, d->system->roots) = d->g;
    return 0;
  } catch (...) {
    d->error = std::current_exception();
    return -1;
  }
}

void ErrorHandler(int /*code*/, const char* module, const char* function, char* msg, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  d->message =
      fmt::format("{} {}: {}", module ? module : "", function ? function : "", msg ? msg : "");
}

// A dense direct linear solver on LAPACK (dgetrf/dgetrs through OpenBLAS)
// in place of SUNDIALS' own dense LU, which is unblocked: on a 472-state
// flywheel loop its factorisation and solves took 80 % of a simulation. The
// Newton matrix I - gamma J that CVODE assembles in the SUNDIALS dense matrix
// is copied and factorised at each setup; solves reuse the factors.
struct LapackLu {
  int n = 0;
  std::vector<double> lu;
  std::vector<lapack_int> pivots;
};

SUNLinearSolver_Type LuType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID LuId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int LuInitialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
int LuSetup(SUNLinearSolver S, SUNMatrix A) {
  auto* c = static_cast<LapackLu*>(S->content);
  std::copy(SM_DATA_D(A), SM_DATA_D(A) + static_cast<size_t>(c->n) * c->n, c->lu.begin());
  const lapack_int info =
      LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, c->n, c->n, c->lu.data(), c->n, c->pivots.data());
  return info == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;  // > 0: CVODE retries a smaller step
}
int LuSolve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, double) {
  auto* c = static_cast<LapackLu*>(S->content);
  std::copy(N_VGetArrayPointer(b), N_VGetArrayPointer(b) + c->n, N_VGetArrayPointer(x));
  const lapack_int info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', c->n, 1, c->lu.data(), c->n,
                                              c->pivots.data(), N_VGetArrayPointer(x), c->n);
  return info == 0 ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
}
int LuFree(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<LapackLu*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver NewLapackLu(int n, SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->ops->gettype = LuType;
  S->ops->getid = LuId;
  S->ops->initialize = LuInitialize;
  S->ops->setup = LuSetup;
  S->ops->solve = LuSolve;
  S->ops->free = LuFree;
  auto* c = new LapackLu;
  c->n = n;
  c->lu.assign(static_cast<size_t>(n) * n, 0.0);
  c->pivots.assign(n, 0);
  S->content = c;
  return S;
}

struct Sundials {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNMatrix J = nullptr;
  SUNLinearSolver ls = nullptr;
  void* cvode = nullptr;
  ~Sundials() {
    if (cvode) CVodeFree(&cvode);
    if (ls) SUNLinSolFree(ls);
    if (J) SUNMatDestroy(J);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

}  // namespace

TimeIntegrationStats IntegrateOde(
    const OdeSystem& system, double t0, const Eigen::VectorXd& x0,
    const std::vector<double>& output_times, std::vector<double> breakpoints,
    const TimeIntegrationOptions& options,
    const std::function<void(double, const Eigen::VectorXd&)>& observe,
    const std::function<bool()>& stop) {
  const int n = system.size;
  if (n <= 0 || x0.size() != n) throw std::invalid_argument("IntegrateOde: state size mismatch");
  if (!system.rhs || !system.jacobian)
    throw std::invalid_argument("IntegrateOde: the system needs a rhs and a jacobian");
  const Eigen::VectorXd& at = options.absolute_tolerance;
  if (!(options.relative_tolerance > 0) || at.size() == 0 || (at.size() != 1 && at.size() != n) ||
      !(at.minCoeff() > 0))
    throw std::invalid_argument("IntegrateOde: tolerances must be positive");
  for (size_t k = 0; k < output_times.size(); ++k)
    if (!(output_times[k] > (k ? output_times[k - 1] : t0)))
      throw std::invalid_argument("IntegrateOde: output times must ascend from t0");

  CallbackData data;
  data.system = &system;
  data.n = n;
  data.xdot.resize(n);
  data.J.resize(n, n);
  data.g.resize(std::max(system.roots, 0));

  Sundials s;
  const auto check = [&](int flag, const char* what) {
    if (data.error) std::rethrow_exception(data.error);
    if (flag < 0)
      throw std::runtime_error(fmt::format("time integration: {} failed ({}){}", what,
                                           CVodeGetReturnFlagName(flag),
                                           data.message.empty() ? "" : ": " + data.message));
  };
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  s.y = N_VNew_Serial(n, s.ctx);
  s.atol = N_VNew_Serial(n, s.ctx);
  View(s.y, n) = x0;
  View(s.atol, n) = at.size() == 1 ? Eigen::VectorXd::Constant(n, at(0)) : at;
  s.J = SUNDenseMatrix(n, n, s.ctx);
  s.ls = NewLapackLu(n, s.ctx);
  s.cvode = CVodeCreate(CV_BDF, s.ctx);
  if (!s.y || !s.atol || !s.J || !s.ls || !s.cvode)
    throw std::runtime_error("time integration: SUNDIALS allocation failed");
  check(CVodeSetErrHandlerFn(s.cvode, ErrorHandler, &data), "CVodeSetErrHandlerFn");
  check(CVodeInit(s.cvode, Rhs, t0, s.y), "CVodeInit");
  check(CVodeSetUserData(s.cvode, &data), "CVodeSetUserData");
  check(CVodeSVtolerances(s.cvode, options.relative_tolerance, s.atol), "CVodeSVtolerances");
  check(CVodeSetLinearSolver(s.cvode, s.ls, s.J), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(s.cvode, Jac), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(s.cvode, options.max_steps_per_output), "CVodeSetMaxNumSteps");
  if (options.max_step > 0) check(CVodeSetMaxStep(s.cvode, options.max_step), "CVodeSetMaxStep");
  check(CVodeSetMaxOrd(s.cvode, options.max_order), "CVodeSetMaxOrd");
  check(CVodeSetStabLimDet(s.cvode, options.stability_limit_detection ? SUNTRUE : SUNFALSE),
        "CVodeSetStabLimDet");
  if (system.roots > 0) check(CVodeRootInit(s.cvode, system.roots, Roots), "CVodeRootInit");

  TimeIntegrationStats stats;
  const auto add_stats = [&] {
    long v = 0;
    CVodeGetNumSteps(s.cvode, &v);
    stats.steps += v;
    CVodeGetNumRhsEvals(s.cvode, &v);
    stats.rhs_evaluations += v;
    CVodeGetNumJacEvals(s.cvode, &v);
    stats.jacobian_evaluations += v;
    CVodeGetNumErrTestFails(s.cvode, &v);
    stats.error_test_failures += v;
  };
  const auto restart = [&](double t) {
    add_stats();
    ++stats.restarts;
    check(CVodeReInit(s.cvode, t, s.y), "CVodeReInit");
  };

  observe(t0, x0);
  const double t_end = output_times.empty() ? t0 : output_times.back();
  std::sort(breakpoints.begin(), breakpoints.end());
  breakpoints.erase(std::remove_if(breakpoints.begin(), breakpoints.end(),
                                   [&](double b) { return !(b > t0 && b < t_end); }),
                    breakpoints.end());
  breakpoints.erase(std::unique(breakpoints.begin(), breakpoints.end()), breakpoints.end());
  size_t next_break = 0;
  double t = t0;
  std::vector<int> found(std::max(system.roots, 0));
  for (double tout : output_times) {
    if (stop && stop()) break;
    const auto near = SameTime;  // times within rounding are one
    while (t < tout && !near(t, tout)) {
      while (next_break < breakpoints.size() &&
             (breakpoints[next_break] <= t || near(breakpoints[next_break], t)))
        ++next_break;
      // The next stop: the output time or a breakpoint before it (one at the
      // output time within `near` is taken there).
      const bool at_break =
          next_break < breakpoints.size() &&
          (breakpoints[next_break] <= tout || near(breakpoints[next_break], tout));
      const double target =
          at_break && !near(breakpoints[next_break], tout) ? breakpoints[next_break] : tout;
      check(CVodeSetStopTime(s.cvode, target), "CVodeSetStopTime");
      double reached = t;
      const int flag = CVode(s.cvode, target, s.y, &reached, CV_NORMAL);
      check(flag, "CVode");
      t = reached;
      if (flag == CV_ROOT_RETURN) {
        check(CVodeGetRootInfo(s.cvode, found.data()), "CVodeGetRootInfo");
        ++stats.roots;
        if (system.on_root) system.on_root(t, View(s.y, n), found);
        restart(t);
        continue;
      }
      // CV_TSTOP_RETURN or CV_SUCCESS at the target.
      t = target;
      if (at_break) {
        ++next_break;
        if (system.on_breakpoint) system.on_breakpoint(t, View(s.y, n));
        if (t < t_end && !near(t, t_end)) restart(t);
      }
    }
    observe(tout, View(s.y, n));
  }
  add_stats();
  return stats;
}

}  // namespace ambsynth
