// Nonlinear least squares for model updating and identification (Ceres):
// find parameters p (with bounds) that minimise
//   sum_i rho( ((model_i(p) - measured_i) / scale_i)^2 )
// with rho a robust loss (Huber with the given width, or none). The model is a
// black box (a study evaluation), so the Jacobian is by central numeric
// differences on the model; parameters are scaled to O(1) internally by their
// initial values.
//
// Stopping: `FitProblem::stop_requested` is polled before every model
// evaluation and after every iteration; once it returns true the model is not
// evaluated again, Ceres is ended by its own mechanism (an IterationCallback
// returning SOLVER_ABORT; a failing cost evaluation in between), no exception
// crosses Ceres' frames, and the result has `stopped` set.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace ambsynth {

struct FitProblem {
  std::vector<double> p0, lower, upper;
  std::vector<double> measured, scale;  ///< scale 0: |measured|
  std::function<std::vector<double>(const std::vector<double>&)> model;
  double huber = 0.0;  ///< 0: plain least squares
  std::function<bool()> stop_requested;  ///< empty: never stop early
};

struct FitResult {
  std::vector<double> p;
  std::vector<double> residuals;  ///< (model - measured) / scale at p
  double cost = 0.0;
  int iterations = 0;
  bool converged = false;
  bool stopped = false;  ///< stopped on request (p: the last accepted iterate; no residuals)
  std::string message;
};

FitResult Fit(const FitProblem& problem, int max_iterations = 100);

}  // namespace ambsynth
