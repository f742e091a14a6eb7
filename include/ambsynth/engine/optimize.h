// Optimisers behind one interface: minimise f(x) subject to g_i(x) <= 0 and
// lower <= x <= upper.
//
// Algorithms (OptimizerOptions::algorithm):
//   NLopt, derivative-free:
//     "DIRECT_L", "CRS2" (global, bounds only: constraints enter as a quadratic
//     penalty 1e3 * sum max(0, g)^2 / scale), "ISRES" (global, constraints),
//     "COBYLA" (local, constraints), "BOBYQA", "SBPLX" (local, bounds only:
//     penalty as above). `polish` runs a local algorithm (COBYLA when there are
//     constraints, else BOBYQA) from the global result; `multistart` repeats
//     the whole from further Sobol starting points and keeps the best.
//   "IPOPT": interior point for smooth problems, gradients of f and g by central
//     differences (step 1e-6 max(1, |x|)), limited-memory Hessian. Use it when
//     the objective and constraints are smooth in x (e.g. a Kreisselmeier-
//     Steinhauser smooth max of eigenvalue real parts); the spectral abscissa
//     itself is not differentiable where two modes cross, and there the
//     derivative-free NLopt algorithms are the right choice.
// Ceres (least squares, model updating): engine/fit.h.
//
// Every algorithm is deterministic for a given seed (NLopt's random seed is set).
//
// Stopping: `OptimizationProblem::stop_requested` is polled after every
// objective evaluation; once it returns true the optimiser is stopped through
// its own mechanism (nlopt_force_stop; Ipopt's intermediate callback returning
// false and eval_f failing), never by an exception through NLopt's C or
// Ipopt's frames, and the result has `stopped` set. No further starts or
// polishing run after a stop.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ambsynth/study/sweep_config.h"  // OptimizerAlgorithm

namespace ambsynth {

struct OptimizationProblem {
  std::vector<double> lower, upper, x0;
  std::function<double(const std::vector<double>&)> objective;
  std::vector<std::function<double(const std::vector<double>&)>> constraints;  ///< g(x) <= 0
  /// Polled after each objective evaluation (empty: never stop early).
  std::function<bool()> stop_requested;
};

struct OptimizerOptions {
  OptimizerAlgorithm algorithm = OptimizerAlgorithm::kCobyla;
  bool polish = false;
  int max_evaluations = 2000;
  double xtol_rel = 1e-8;
  double ftol_rel = 1e-12;
  double constraint_tolerance = 1e-8;
  int seed = 1;
  /// NLopt's initial step per variable as a fraction of its range (0: NLopt's
  /// default, which for COBYLA is a large step); a small step keeps a local
  /// search near a good start (e.g. a feasible hand-tuned design).
  double initial_step = 0.0;
  /// Starts of the (local) algorithm: x0, then multistart - 1 Sobol points in
  /// the bounds; the best result is returned. max_evaluations applies per start.
  int multistart = 1;
};

struct OptimizationResult {
  std::vector<double> x;
  double f = 0.0;
  double max_violation = 0.0;  ///< max_i max(0, g_i(x))
  bool feasible = false;       ///< max_violation <= constraint_tolerance
  int evaluations = 0;         ///< objective evaluations
  bool stopped = false;        ///< stopped on request (x, f: the last start's state)
  std::string message;
};

/// Throws std::invalid_argument for an unknown algorithm or inconsistent sizes.
OptimizationResult Optimize(const OptimizationProblem& problem, const OptimizerOptions& options);

}  // namespace ambsynth
