// Recursive least squares and ARMAX identification (control/identification.h)
// against the known system that generated the data and against the batch
// least-squares solution of the same data (an independent computation: the
// normal equations solved at once).
#include "ambsynth/control/identification.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace ambsynth {
namespace {

// y[k] = 1.5 y[k-1] - 0.7 y[k-2] + 1.0 u[k-1] + 0.5 u[k-2] + e[k] + c e[k-1]:
// a = [-1.5, 0.7], b = [1.0, 0.5] (delay 1), C = 1 + c q^-1.
struct Data {
  std::vector<double> u, y;
};
Data Simulate(int n, double sigma, double c, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> un(0.0, 1.0), en(0.0, sigma);
  Data d;
  double y1 = 0, y2 = 0, u1 = 0, u2 = 0, e1 = 0;
  for (int k = 0; k < n; ++k) {
    const double u = un(rng), e = sigma > 0 ? en(rng) : 0.0;
    const double y = 1.5 * y1 - 0.7 * y2 + 1.0 * u1 + 0.5 * u2 + e + c * e1;
    d.u.push_back(u);
    d.y.push_back(y);
    y2 = y1;
    y1 = y;
    u2 = u1;
    u1 = u;
    e1 = e;
  }
  return d;
}

const Eigen::Vector4d kTrue(-1.5, 0.7, 1.0, 0.5);

TEST(Identification, NoiseFreeArxIsRecovered) {
  const Data d = Simulate(2000, 0.0, 0.0, 1);
  ArmaxIdentifier id({2, 1, 0, 1}, 1.0, 1e8);
  for (size_t k = 0; k < d.u.size(); ++k) id.Update(d.u[k], d.y[k]);
  EXPECT_LE((id.theta() - kTrue).cwiseAbs().maxCoeff(), 1e-8) << id.theta().transpose();
}

// With forgetting factor lambda the recursion is the batch solution of the
// weighted, regularised normal equations: weights lambda^(N-1-k) and prior
// lambda^N / p0 (lambda = 1: plain regularised least squares).
TEST(Identification, RlsEqualsTheWeightedBatchSolution) {
  const Data d = Simulate(800, 0.05, 0.0, 2);
  for (const double lambda : {1.0, 0.99}) {
    const double p0 = 100.0;
    ArmaxIdentifier id({2, 1, 0, 1}, lambda, p0);
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(4, 4);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(4);
    const int n = static_cast<int>(d.u.size());
    for (int k = 0; k < n; ++k) {
      id.Update(d.u[k], d.y[k]);
      // The same regressor, built here from the data.
      Eigen::Vector4d phi(k >= 1 ? -d.y[k - 1] : 0.0, k >= 2 ? -d.y[k - 2] : 0.0,
                          k >= 1 ? d.u[k - 1] : 0.0, k >= 2 ? d.u[k - 2] : 0.0);
      const double w = std::pow(lambda, n - 1 - k);
      N += w * phi * phi.transpose();
      r += w * phi * d.y[k];
    }
    N += std::pow(lambda, n) / p0 * Eigen::MatrixXd::Identity(4, 4);
    const Eigen::VectorXd batch = N.ldlt().solve(r);
    EXPECT_LE((id.theta() - batch).norm(), 1e-9 * batch.norm()) << "lambda " << lambda;
  }
}

// Noisy ARX data: the estimate is within four standard errors of the truth
// (covariance sigma^2 (Phi^T Phi)^-1, sigma the noise level).
TEST(Identification, NoisyArxWithinItsStandardErrors) {
  const double sigma = 0.1;
  const Data d = Simulate(5000, sigma, 0.0, 3);
  ArmaxIdentifier id({2, 1, 0, 1}, 1.0, 1e6);
  for (size_t k = 0; k < d.u.size(); ++k) id.Update(d.u[k], d.y[k]);
  // P ~ (Phi^T Phi)^-1 after many samples (the prior 1e-6 is negligible).
  for (int i = 0; i < 4; ++i) {
    const double se = sigma * std::sqrt(id.rls().P()(i, i));
    EXPECT_LE(std::abs(id.theta()(i) - kTrue(i)), 4.0 * se) << "parameter " << i;
    EXPECT_GT(se, 0.0);
  }
}

// Coloured noise (C = 1 + 0.6 q^-1): extended least squares identifies C as
// well, every coefficient within five of its standard errors (sigma^2 P, as
// above; ELS is consistent, its residuals converge to the noise), and those
// are small (below 0.01 at 20,000 samples).
TEST(Identification, ArmaxByExtendedLeastSquares) {
  const double sigma = 0.1;
  const Data d = Simulate(20000, sigma, 0.6, 4);
  ArmaxIdentifier id({2, 1, 1, 1}, 1.0, 1e6);
  for (size_t k = 0; k < d.u.size(); ++k) id.Update(d.u[k], d.y[k]);
  const Eigen::VectorXd truth = (Eigen::VectorXd(5) << -1.5, 0.7, 1.0, 0.5, 0.6).finished();
  for (int i = 0; i < 5; ++i) {
    const double se = sigma * std::sqrt(id.rls().P()(i, i));
    EXPECT_LE(std::abs(id.theta()(i) - truth(i)), 5.0 * se)
        << "parameter " << i << ": " << id.theta()(i) << ", se " << se;
    EXPECT_LT(se, 0.01);
  }
}

TEST(Identification, BadSettingsAreRefused) {
  EXPECT_THROW(RecursiveLeastSquares(3, 0.0), std::invalid_argument);
  EXPECT_THROW(RecursiveLeastSquares(3, 1.2), std::invalid_argument);
  EXPECT_THROW(RecursiveLeastSquares(3, -0.5), std::invalid_argument);
  EXPECT_THROW(RecursiveLeastSquares(3, 0.98, 0.0), std::invalid_argument);
  EXPECT_THROW(RecursiveLeastSquares(0, 0.98), std::invalid_argument);
  EXPECT_THROW(ArmaxIdentifier({2, 1, 0, -1}, 0.98), std::invalid_argument);
  RecursiveLeastSquares r(2, 1.0);
  EXPECT_THROW(r.Update(Eigen::Vector3d(1, 2, 3), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ambsynth
