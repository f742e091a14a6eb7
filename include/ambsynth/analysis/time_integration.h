// Stiff time integration of x' = f(t, x) with SUNDIALS CVODE: variable-order
// BDF (orders 1-5) with Newton iterations on a dense direct linear solver and
// the caller's Jacobian. The closed loops integrated here are reduced models
// of a few hundred states (analysis/closed_loop_modal.h ReducedMatrix), where
// a dense LU costs milliseconds; their fast coil, sensor and delay poles
// (1e4-1e5 1/s) next to millisecond-scale rotor motion make the system stiff,
// which is what BDF is for.
//
// Tolerances are CVODE's: the local error of each state is kept below
// rtol |x_i| + atol_i (a weighted RMS norm); the global error of a stable,
// well-damped system is then of the order of rtol over the run. Both are
// stated by the caller (TimeIntegrationOptions) and recorded with the results.
//
// Discontinuities of f in time (a step load, the start of a ramp, a table's
// corners) are given as breakpoints: the integrator stops exactly there
// (CVodeSetStopTime) and restarts from the state reached, so that no step
// straddles a jump and no multistep history is carried across it.
//
// Root functions g_k(t, x) (events, e.g. a rotor reaching its catcher
// bearing's clearance) are located by CVODE's root finding to its own
// tolerance; the caller's handler may change the right-hand side's mode (a
// contact opening or closing) and the integration restarts there.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace ambsynth {

struct OdeSystem {
  int size = 0;
  /// xdot = f(t, x).
  std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot)> rhs;
  /// J = df/dx (size x size), dense.
  std::function<void(double t, const Eigen::VectorXd& x, Eigen::MatrixXd* jacobian)> jacobian;
  /// Event functions g(t, x) (`roots` of them); their sign changes are located.
  int roots = 0;
  std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd* g)> root_functions;
  /// Called at each located root with the roots that changed sign (+1 rising,
  /// -1 falling, 0 none); the integration restarts from (t, x) afterwards.
  std::function<void(double t, const Eigen::VectorXd& x, const std::vector<int>& crossed)> on_root;
  /// Called at each breakpoint reached, with the state there, before the
  /// integration restarts from it (e.g. a sampled controller's update).
  std::function<void(double t, const Eigen::VectorXd& x)> on_breakpoint;
};

struct TimeIntegrationOptions {
  double relative_tolerance = 1e-6;
  /// Per state (size of the system) or one value for all.
  Eigen::VectorXd absolute_tolerance = Eigen::VectorXd::Constant(1, 1e-10);
  /// Most internal steps between two output times (CVODE's mxstep).
  long max_steps_per_output = 200000;
  /// Largest internal step (s); 0: none.
  double max_step = 0.0;
  /// Highest BDF order (1-5). Orders above 2 are not A-stable: lightly
  /// damped modes far above the time scale of interest (a rotor's high FE
  /// modes) then force tiny steps; CVODE's stability-limit detection (on)
  /// lowers the order where that happens.
  int max_order = 5;
  bool stability_limit_detection = true;
};

struct TimeIntegrationStats {
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, error_test_failures = 0,
       restarts = 0, roots = 0;
};

/// Whether two times are one to the integrator: within 1e-13 relative (an
/// output time k h and a breakpoint written as the same decimal differ in the
/// last bits, and CVODE cannot step across such a gap).
inline bool SameTime(double a, double b) {
  return std::abs(a - b) <= 1e-13 * std::max(1.0, std::abs(b));
}

/// Integrates from (t0, x0) and calls `observe(t, x)` at t0 and at each of
/// `output_times` (ascending, > t0). `breakpoints`: times of discontinuities
/// of f (any order; those outside (t0, t_end) are ignored). `stop` is polled
/// between outputs: when it returns true the integration ends early (the
/// outputs so far are kept; the returned stats say how far it got through
/// `completed`). Throws std::runtime_error with CVODE's flag and message on
/// failure (e.g. too much work, repeated error-test or convergence failures).
TimeIntegrationStats IntegrateOde(
    const OdeSystem& system, double t0, const Eigen::VectorXd& x0,
    const std::vector<double>& output_times, std::vector<double> breakpoints,
    const TimeIntegrationOptions& options,
    const std::function<void(double, const Eigen::VectorXd&)>& observe,
    const std::function<bool()>& stop = {});

}  // namespace ambsynth
