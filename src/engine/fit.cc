#include "ambsynth/engine/fit.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace ambsynth {

namespace {

bool StopRequested(const FitProblem& p) { return p.stop_requested && p.stop_requested(); }

// Ends the solve after the iteration in which a stop was requested.
class StopCallback : public ceres::IterationCallback {
 public:
  explicit StopCallback(const FitProblem& p) : p_(p) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return StopRequested(p_) ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const FitProblem& p_;
};

// Residuals of the scaled parameters u = p / p0 (|p0| > 0) or u = p (p0 = 0),
// Jacobian by central differences on the model (a black box).
class Residuals : public ceres::CostFunction {
 public:
  Residuals(const FitProblem& p, std::vector<double> unit) : p_(p), unit_(std::move(unit)) {
    set_num_residuals(static_cast<int>(p.measured.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(p.p0.size()));
  }
  std::vector<double> Eval(const double* u) const {
    std::vector<double> par(unit_.size());
    for (size_t i = 0; i < unit_.size(); ++i) par[i] = u[i] * unit_[i];
    const std::vector<double> m = p_.model(par);
    if (m.size() != p_.measured.size())
      throw std::runtime_error("fit: the model returned the wrong number of values");
    std::vector<double> r(m.size());
    for (size_t k = 0; k < m.size(); ++k) {
      const double s =
          p_.scale.size() > k && p_.scale[k] > 0 ? p_.scale[k] : std::abs(p_.measured[k]);
      r[k] = (m[k] - p_.measured[k]) / (s > 0 ? s : 1.0);
    }
    return r;
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    if (StopRequested(p_)) return false;  // Ceres rejects the step; the callback ends the solve
    const double* u = params[0];
    const size_t n = unit_.size();
    std::vector<double> r;
    try {
      r = Eval(u);
    } catch (const std::exception&) {
      return false;
    }
    for (size_t k = 0; k < r.size(); ++k) residuals[k] = r[k];
    if (jacobians && jacobians[0]) {
      std::vector<double> x(u, u + n);
      for (size_t i = 0; i < n; ++i) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
        const double xi = x[i];
        x[i] = xi + h;
        std::vector<double> rp, rm;
        try {
          rp = Eval(x.data());
          x[i] = xi - h;
          rm = Eval(x.data());
        } catch (const std::exception&) {
          return false;
        }
        x[i] = xi;
        for (size_t k = 0; k < r.size(); ++k) jacobians[0][k * n + i] = (rp[k] - rm[k]) / (2 * h);
      }
    }
    return true;
  }

 private:
  const FitProblem& p_;
  std::vector<double> unit_;
};

}  // namespace

FitResult Fit(const FitProblem& p, int max_iterations) {
  const size_t n = p.p0.size();
  if (n == 0 || p.lower.size() != n || p.upper.size() != n)
    throw std::invalid_argument("p0: bounds and start must have the same, non-zero size");
  if (p.measured.empty()) throw std::invalid_argument("measured: no data to fit");
  std::vector<double> unit(n), u(n);
  for (size_t i = 0; i < n; ++i) {
    unit[i] = p.p0[i] != 0.0 ? std::abs(p.p0[i]) : 1.0;
    u[i] = p.p0[i] / unit[i];
  }
  ceres::Problem problem;
  auto* cost = new Residuals(p, unit);
  ceres::LossFunction* loss = p.huber > 0 ? new ceres::HuberLoss(p.huber) : nullptr;
  problem.AddResidualBlock(cost, loss, u.data());
  for (size_t i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(u.data(), static_cast<int>(i), p.lower[i] / unit[i]);
    problem.SetParameterUpperBound(u.data(), static_cast<int>(i), p.upper[i] / unit[i]);
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.max_num_iterations = max_iterations;
  opt.function_tolerance = 1e-15;
  opt.gradient_tolerance = 1e-15;
  opt.parameter_tolerance = 1e-14;
  opt.logging_type = ceres::SILENT;
  StopCallback stop(p);
  opt.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  FitResult r;
  r.p.resize(n);
  for (size_t i = 0; i < n; ++i) r.p[i] = u[i] * unit[i];
  if (StopRequested(p)) {
    r.stopped = true;
    r.cost = summary.final_cost;
    r.iterations = static_cast<int>(summary.iterations.size());
    r.message = "Ceres: stopped on request";
    return r;
  }
  r.residuals = cost->Eval(u.data());
  r.cost = summary.final_cost;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.message = summary.BriefReport();
  return r;
}

}  // namespace ambsynth
