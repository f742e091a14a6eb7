// Optimisers and the least-squares fit on problems with known answers.
//  - Rosenbrock on the unit disk: min (1 - x)^2 + 100 (y - x^2)^2, x^2 + y^2 <= 1;
//    solution (0.7864152, 0.6176983), f = 0.0456748 (the textbook constrained
//    example, e.g. MATLAB's fmincon documentation).
//  - Hock-Schittkowski 71: min x1 x4 (x1 + x2 + x3) + x3, x1 x2 x3 x4 >= 25,
//    sum x_i^2 = 40, 1 <= x_i <= 5; solution (1, 4.7429996, 3.8211500, 1.3794083),
//    f = 17.0140173 (Hock & Schittkowski 1981; the equality as two inequalities).
//  - Ceres: spring stiffness and Young's modulus of a rotor recovered from its own
//    synthetic modal frequencies.
#include "ambsynth/engine/optimize.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ambsynth/engine/fit.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::SourcePath;

OptimizationProblem Rosenbrock(std::vector<double> x0) {
  OptimizationProblem p;
  p.lower = {-2, -2};
  p.upper = {2, 2};
  p.x0 = std::move(x0);
  p.objective = [](const std::vector<double>& x) {
    return (1 - x[0]) * (1 - x[0]) + 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
  };
  p.constraints = {[](const std::vector<double>& x) { return x[0] * x[0] + x[1] * x[1] - 1.0; }};
  return p;
}

OptimizationProblem Hs071() {
  OptimizationProblem p;
  p.lower = {1, 1, 1, 1};
  p.upper = {5, 5, 5, 5};
  p.x0 = {1, 5, 5, 1};
  p.objective = [](const std::vector<double>& x) {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  };
  auto sq = [](const std::vector<double>& x) {
    return x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  };
  p.constraints = {[](const std::vector<double>& x) { return 25.0 - x[0] * x[1] * x[2] * x[3]; },
                   [sq](const std::vector<double>& x) { return sq(x) - 40.0; },
                   [sq](const std::vector<double>& x) { return 40.0 - sq(x); }};
  return p;
}

void ExpectRosenbrockSolution(const OptimizationResult& r, double tol) {
  ASSERT_EQ(r.x.size(), 2u) << r.message;
  EXPECT_NEAR(r.x[0], 0.7864152, tol) << r.message;
  EXPECT_NEAR(r.x[1], 0.6176983, tol) << r.message;
  EXPECT_NEAR(r.f, 0.0456748, tol) << r.message;
  EXPECT_TRUE(r.feasible) << r.max_violation;
}

TEST(Optimize, RosenbrockOnTheDisk) {
  OptimizerOptions o;
  o.algorithm = OptimizerAlgorithm::kCobyla;
  o.max_evaluations = 20000;
  ExpectRosenbrockSolution(Optimize(Rosenbrock({0, 0}), o), 1e-4);
  o.algorithm = OptimizerAlgorithm::kIpopt;
  ExpectRosenbrockSolution(Optimize(Rosenbrock({0, 0}), o), 1e-6);
  // Global then local polish, through the same interface.
  o.algorithm = OptimizerAlgorithm::kIsres;
  o.max_evaluations = 20000;
  o.polish = true;
  ExpectRosenbrockSolution(Optimize(Rosenbrock({-1.5, 1.5}), o), 1e-4);
  o.algorithm = OptimizerAlgorithm::kDirectL;
  o.max_evaluations = 3000;
  ExpectRosenbrockSolution(Optimize(Rosenbrock({-1.5, 1.5}), o), 1e-4);
}

TEST(Optimize, HockSchittkowski71) {
  const double xs[4] = {1.0, 4.7429996, 3.8211500, 1.3794083};
  for (const OptimizerAlgorithm algo : {OptimizerAlgorithm::kIpopt, OptimizerAlgorithm::kCobyla}) {
    OptimizerOptions o;
    o.algorithm = algo;
    o.max_evaluations = 50000;
    o.constraint_tolerance = 1e-7;  // the equality as two inequalities has no interior
    const OptimizationResult r = Optimize(Hs071(), o);
    ASSERT_EQ(r.x.size(), 4u) << ToString(algo);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.x[i], xs[i], 1e-4) << ToString(algo) << " x" << i + 1;
    EXPECT_NEAR(r.f, 17.0140173, 1e-5) << ToString(algo);
    EXPECT_TRUE(r.feasible) << ToString(algo) << " " << r.max_violation;
  }
}

// Multistart: f(x) = (x^2 - 1)^2 + 0.3 x on [-2, 2] has a local minimum near
// x = 0.96 and the global one near x = -1.04 (roots of f' = 4x^3 - 4x + 0.3,
// found here by Newton's method). A local search from 1.5 stops at the local
// one; with 4 starts (x0 and 3 Sobol points: 0.5, 0.75, 0.25 of the range,
// i.e. 0, 1, -1) it finds the global one.
TEST(Optimize, MultistartFindsTheGlobalOfTwoMinima) {
  OptimizationProblem p;
  p.lower = {-2};
  p.upper = {2};
  p.x0 = {1.5};
  p.objective = [](const std::vector<double>& x) {
    return std::pow(x[0] * x[0] - 1, 2) + 0.3 * x[0];
  };
  const auto root = [](double x) {
    for (int k = 0; k < 50; ++k) x -= (4 * x * x * x - 4 * x + 0.3) / (12 * x * x - 4);
    return x;
  };
  const double local = root(1.0), global = root(-1.0);
  OptimizerOptions o;
  o.algorithm = OptimizerAlgorithm::kBobyqa;
  o.max_evaluations = 500;
  EXPECT_NEAR(Optimize(p, o).x[0], local, 1e-5);
  o.multistart = 4;
  const OptimizationResult r = Optimize(p, o);
  EXPECT_NEAR(r.x[0], global, 1e-5) << r.message;
  EXPECT_NE(r.message.find("best of 4 starts"), std::string::npos) << r.message;
}

TEST(Optimize, DeterministicForASeed) {
  OptimizerOptions o;
  o.algorithm = OptimizerAlgorithm::kIsres;
  o.max_evaluations = 3000;
  o.seed = 5;
  const auto a = Optimize(Rosenbrock({0, 0}), o), b = Optimize(Rosenbrock({0, 0}), o);
  EXPECT_EQ(a.x, b.x);
  EXPECT_THROW(Optimize(Rosenbrock({3, 0}), OptimizerOptions{}), std::invalid_argument);
}

// Model updating: the 20-element shaft of tests/engine/data/sweep_small.yaml,
// its bearing stiffness `a` and the steel's modulus recovered from its own
// first four distinct modal frequencies at 0 rpm.
TEST(Fit, RecoversStiffnessAndModulusFromModalFrequencies) {
  const std::string study = SourcePath("tests/engine/data/sweep_small.yaml");
  auto model = [&](const std::vector<double>& p) {
    const Study st = LoadStudy(study, {fmt::format("model.springs.a.k={:.17g}", p[0]),
                                       fmt::format("model.materials.steel.E={:.17g}", p[1]),
                                       "analyses.modal.speeds.1=0", "sweep.method=grid"});
    const RunResults r = RunAnalyses(st);
    std::vector<double> f;
    const auto& modes = r.modal.front().modes;
    for (size_t k = 0; k + 1 < modes.size() && f.size() < 4; k += 2) f.push_back(modes[k].freq_hz);
    return f;
  };
  const std::vector<double> truth = {3.2e6, 207e9};
  FitProblem fp;
  fp.model = model;
  fp.measured = model(truth);
  ASSERT_EQ(fp.measured.size(), 4u);
  fp.p0 = {1.0e6, 180e9};
  fp.lower = {1e5, 100e9};
  fp.upper = {1e8, 300e9};
  const FitResult r = Fit(fp);
  EXPECT_NEAR(r.p[0] / truth[0], 1.0, 1e-6) << r.message;
  EXPECT_NEAR(r.p[1] / truth[1], 1.0, 1e-6) << r.message;
  for (double res : r.residuals) EXPECT_LT(std::abs(res), 1e-9);
  // A robust loss changes nothing on consistent data.
  fp.huber = 0.01;
  const FitResult h = Fit(fp);
  EXPECT_NEAR(h.p[0] / truth[0], 1.0, 1e-6);
}

// The one table of algorithm and sweep-method names (study/sweep_config.h):
// every enum value round-trips; an unknown name lists the known ones.
TEST(Optimize, AlgorithmAndMethodNamesRoundTrip) {
  for (const std::string& n : OptimizerAlgorithmNames())
    EXPECT_EQ(ToString(OptimizerAlgorithmFromString(n)), n);
  EXPECT_EQ(OptimizerAlgorithmNames().size(), 7u);
  EXPECT_EQ(ToString(OptimizerAlgorithm::kIpopt), "IPOPT");
  for (const std::string& n : SweepMethodNames()) EXPECT_EQ(ToString(SweepMethodFromString(n)), n);
  try {
    OptimizerAlgorithmFromString("NOPE");
    ADD_FAILURE() << "accepted NOPE";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DIRECT_L, CRS2, ISRES, COBYLA, BOBYQA, SBPLX, IPOPT"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SweepMethodFromString("random"), std::invalid_argument);
}

}  // namespace
}  // namespace ambsynth
