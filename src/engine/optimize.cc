#include "ambsynth/engine/optimize.h"

#include <fmt/format.h>
#include <nlopt.h>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ambsynth/engine/sobol.h"

namespace ambsynth {

namespace {

struct Context {
  const OptimizationProblem* p = nullptr;
  bool penalty = false;
  int evaluations = 0;
  nlopt_opt opt = nullptr;
};

bool StopRequested(const OptimizationProblem& p) { return p.stop_requested && p.stop_requested(); }

double Violation(const OptimizationProblem& p, const std::vector<double>& x) {
  double v = 0.0;
  for (const auto& g : p.constraints) v = std::max(v, g(x));
  return v;
}

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  if (grad) throw std::logic_error("derivative-free algorithms only");
  std::vector<double> xv(x, x + n);
  ++c->evaluations;
  double f = c->p->objective(xv);
  // NLopt checks the flag after this evaluation and returns NLOPT_FORCED_STOP.
  if (StopRequested(*c->p)) nlopt_force_stop(c->opt);
  if (c->penalty)
    for (const auto& g : c->p->constraints) {
      const double v = std::max(0.0, g(xv));
      f += 1e3 * v * v;
    }
  return std::isfinite(f) ? f : std::numeric_limits<double>::max();
}

double NloptConstraint(unsigned n, const double* x, double* grad, void* data) {
  if (grad) throw std::logic_error("derivative-free algorithms only");
  const auto* g = static_cast<const std::function<double(const std::vector<double>&)>*>(data);
  const double v = (*g)(std::vector<double>(x, x + n));
  return std::isfinite(v) ? v : std::numeric_limits<double>::max();
}

struct Algo {
  nlopt_algorithm id;
  bool constraints;
};

Algo NloptAlgorithm(OptimizerAlgorithm a) {
  switch (a) {
    case OptimizerAlgorithm::kDirectL:
      return {NLOPT_GN_DIRECT_L, false};
    case OptimizerAlgorithm::kCrs2:
      return {NLOPT_GN_CRS2_LM, false};
    case OptimizerAlgorithm::kIsres:
      return {NLOPT_GN_ISRES, true};
    case OptimizerAlgorithm::kCobyla:
      return {NLOPT_LN_COBYLA, true};
    case OptimizerAlgorithm::kBobyqa:
      return {NLOPT_LN_BOBYQA, false};
    case OptimizerAlgorithm::kSbplx:
      return {NLOPT_LN_SBPLX, false};
    case OptimizerAlgorithm::kIpopt:
      break;
  }
  throw std::invalid_argument(fmt::format("algorithm: {} is not an NLopt algorithm", ToString(a)));
}

OptimizationResult RunNlopt(const OptimizationProblem& p, const OptimizerOptions& o,
                            OptimizerAlgorithm algorithm, std::vector<double> x) {
  const Algo a = NloptAlgorithm(algorithm);
  const unsigned n = static_cast<unsigned>(x.size());
  nlopt_srand(static_cast<unsigned long>(o.seed));
  nlopt_opt opt = nlopt_create(a.id, n);
  Context ctx{&p, !a.constraints && !p.constraints.empty(), 0, opt};
  nlopt_set_lower_bounds(opt, p.lower.data());
  nlopt_set_upper_bounds(opt, p.upper.data());
  nlopt_set_min_objective(opt, NloptObjective, &ctx);
  if (a.constraints)
    for (const auto& g : p.constraints)
      nlopt_add_inequality_constraint(opt, NloptConstraint,
                                      const_cast<void*>(static_cast<const void*>(&g)),
                                      o.constraint_tolerance);
  if (o.initial_step > 0) {
    std::vector<double> dx(n);
    for (unsigned i = 0; i < n; ++i) dx[i] = o.initial_step * (p.upper[i] - p.lower[i]);
    nlopt_set_initial_step(opt, dx.data());
  }
  nlopt_set_maxeval(opt, o.max_evaluations);
  nlopt_set_xtol_rel(opt, o.xtol_rel);
  nlopt_set_ftol_rel(opt, o.ftol_rel);
  if (a.id == NLOPT_GN_CRS2_LM || a.id == NLOPT_GN_ISRES) nlopt_set_population(opt, 0);
  double f = 0.0;
  const nlopt_result rc = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  OptimizationResult r;
  r.x = x;
  r.evaluations = ctx.evaluations;
  r.stopped = rc == NLOPT_FORCED_STOP;
  if (r.stopped) {
    // No evaluation after a stop request: the caller reports the stored rows.
    r.f = std::numeric_limits<double>::quiet_NaN();
    r.max_violation = std::numeric_limits<double>::infinity();
    r.message = fmt::format("NLopt {}: stopped on request", ToString(algorithm));
    return r;
  }
  r.f = p.objective(x);
  r.max_violation = Violation(p, x);
  r.feasible = r.max_violation <= o.constraint_tolerance * 10;
  // NLopt's own name of the outcome (e.g. XTOL_REACHED, MAXEVAL_REACHED).
  r.message = fmt::format("NLopt {}: {}", ToString(algorithm), nlopt_result_to_string(rc));
  if (rc < 0 && rc != NLOPT_ROUNDOFF_LIMITED) r.message += " (failure)";
  return r;
}

// Ipopt on the problem with central-difference gradients.
class Tnlp : public Ipopt::TNLP {
 public:
  Tnlp(const OptimizationProblem& p, OptimizationResult* out) : p_(p), out_(out) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(p_.x0.size());
    m = static_cast<Ipopt::Index>(p_.constraints.size());
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      xl[i] = p_.lower[i];
      xu[i] = p_.upper[i];
    }
    for (Ipopt::Index j = 0; j < m; ++j) {
      gl[j] = -1e19;
      gu[j] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = p_.x0[i];
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    // After a stop request every evaluation fails until Ipopt reaches its
    // intermediate callback (at most one iteration's line search later).
    if (StopRequested(p_)) return false;
    ++evaluations_;
    f = p_.objective(std::vector<double>(x, x + n));
    return std::isfinite(f);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !StopRequested(p_);  // false: Ipopt ends with User_Requested_Stop
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    if (StopRequested(p_)) return false;
    Gradient(p_.objective, n, x, g);
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    const std::vector<double> xv(x, x + n);
    for (Ipopt::Index j = 0; j < m; ++j) g[j] = p_.constraints[j](xv);
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* irow, Ipopt::Index* jcol, Ipopt::Number* values) override {
    if (!values) {
      for (Ipopt::Index j = 0, k = 0; j < m; ++j)
        for (Ipopt::Index i = 0; i < n; ++i, ++k) {
          irow[k] = j;
          jcol[k] = i;
        }
      return true;
    }
    std::vector<double> row(n);
    for (Ipopt::Index j = 0; j < m; ++j) {
      Gradient(p_.constraints[j], n, x, row.data());
      for (Ipopt::Index i = 0; i < n; ++i) values[j * n + i] = row[i];
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_->x.assign(x, x + n);
    out_->f = obj;
    out_->evaluations = evaluations_;
    out_->stopped = status == Ipopt::USER_REQUESTED_STOP || StopRequested(p_);
    out_->message = out_->stopped ? std::string("Ipopt: stopped on request")
                                  : fmt::format("Ipopt: status {}", static_cast<int>(status));
  }

 private:
  static void Gradient(const std::function<double(const std::vector<double>&)>& fn, Ipopt::Index n,
                       const Ipopt::Number* x, Ipopt::Number* g) {
    std::vector<double> xv(x, x + n);
    for (Ipopt::Index i = 0; i < n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(xv[i]));
      const double xi = xv[i];
      xv[i] = xi + h;
      const double fp = fn(xv);
      xv[i] = xi - h;
      const double fm = fn(xv);
      xv[i] = xi;
      g[i] = (fp - fm) / (2 * h);
    }
  }
  const OptimizationProblem& p_;
  OptimizationResult* out_;
  int evaluations_ = 0;
};

OptimizationResult RunIpopt(const OptimizationProblem& p, const OptimizerOptions& o) {
  OptimizationResult r;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new Tnlp(p, &r);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetNumericValue("constr_viol_tol", o.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", std::max(10, o.max_evaluations / 10));
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("Ipopt: initialisation failed");
  app->OptimizeTNLP(nlp);
  if (r.stopped || StopRequested(p)) {
    r.stopped = true;
    r.message = "Ipopt: stopped on request";
    r.max_violation = std::numeric_limits<double>::infinity();
    return r;
  }
  r.max_violation = r.x.empty() ? std::numeric_limits<double>::infinity() : Violation(p, r.x);
  r.feasible = r.max_violation <= o.constraint_tolerance * 10;
  return r;
}

}  // namespace

OptimizationResult Optimize(const OptimizationProblem& p, const OptimizerOptions& o) {
  const size_t n = p.x0.size();
  if (n == 0 || p.lower.size() != n || p.upper.size() != n)
    throw std::invalid_argument("x0: bounds and start must have the same, non-zero size");
  if (!p.objective) throw std::invalid_argument("objective: missing");
  for (size_t i = 0; i < n; ++i)
    if (!(p.lower[i] <= p.x0[i] && p.x0[i] <= p.upper[i]))
      throw std::invalid_argument(fmt::format("x0: component {} is outside its bounds", i));
  const auto once = [&](const std::vector<double>& x0) {
    OptimizationProblem q = p;
    q.x0 = x0;
    if (o.algorithm == OptimizerAlgorithm::kIpopt) return RunIpopt(q, o);
    OptimizationResult r = RunNlopt(q, o, o.algorithm, x0);
    if (o.polish && !r.stopped) {
      const OptimizerAlgorithm local =
          p.constraints.empty() ? OptimizerAlgorithm::kBobyqa : OptimizerAlgorithm::kCobyla;
      OptimizationResult l = RunNlopt(q, o, local, r.x);
      l.evaluations += r.evaluations;
      l.message = r.message + "; polished by " + l.message;
      if (l.stopped || l.feasible || !r.feasible) r = l;
    }
    return r;
  };
  OptimizationResult best = once(p.x0);
  if (o.multistart > 1 && !best.stopped) {
    // Further starts: the first points of the Sobol sequence scaled to the
    // bounds (deterministic; seed 0, so the same for every seed); the best
    // result wins, feasible before infeasible, then by objective.
    const auto starts = SobolPoints(o.multistart - 1, static_cast<int>(n), 0);
    int evaluations = best.evaluations;
    for (const auto& u : starts) {
      std::vector<double> x0(n);
      for (size_t i = 0; i < n; ++i) x0[i] = p.lower[i] + u[i] * (p.upper[i] - p.lower[i]);
      OptimizationResult r = once(x0);
      evaluations += r.evaluations;
      if (r.stopped) {
        best.stopped = true;
        best.message += "; stopped on request in a further start";
        break;
      }
      if ((r.feasible && !best.feasible) || (r.feasible == best.feasible && r.f < best.f)) best = r;
    }
    best.evaluations = evaluations;
    best.message += fmt::format(" (best of {} starts)", o.multistart);
  }
  return best;
}

}  // namespace ambsynth
