#include "ambsynth/linalg/sampled.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace ambsynth {

namespace {

[[noreturn]] void Bad(const char* field, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {}", field, why));
}

// exp([[A, B / beta], [0, 0]] t): e^{A t} and int_0^t e^{A s} ds B.
void AugmentedExp(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double beta, double t,
                  Eigen::MatrixXd* e_at, Eigen::MatrixXd* integral) {
  const Eigen::Index n = a.rows(), m = b.cols();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = a * t;
  aug.topRightCorner(n, m) = b * (t / beta);
  const Eigen::MatrixXd e = aug.exp();
  *e_at = e.topLeftCorner(n, n);
  *integral = beta * e.topRightCorner(n, m);
}

}  // namespace

ZohDiscretization DiscretizeZoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T,
                                double delay) {
  if (A.rows() != A.cols()) Bad("A", fmt::format("must be square (got {}x{})", A.rows(), A.cols()));
  if (B.rows() != A.rows())
    Bad("B", fmt::format("must have as many rows as A ({}; got {})", A.rows(), B.rows()));
  if (!A.allFinite()) Bad("A", "has non-finite entries");
  if (!B.allFinite()) Bad("B", "has non-finite entries");
  if (!(T > 0) || !std::isfinite(T))
    Bad("T", fmt::format("the sample period must be positive and finite (got {} s)", T));
  if (!(delay >= 0) || !std::isfinite(delay))
    Bad("delay", fmt::format("must be >= 0 and finite (got {} s)", delay));
  const double whole = std::floor(delay / T);
  if (!(whole < std::numeric_limits<int>::max() - 1))
    Bad("delay", fmt::format("{} s is too many samples of {} s", delay, T));
  ZohDiscretization z;
  z.T = T;
  z.whole_delay = static_cast<int>(whole);
  double frac = delay - whole * T;
  // delay / T just below an integer (rounding): the next whole sample, not a tau' of ~T.
  if (frac > T * (1.0 - 1e-12)) {
    ++z.whole_delay;
    frac = 0.0;
  }
  if (frac < 0) frac = 0.0;
  const Eigen::Index n = A.rows(), m = B.cols();
  // Scaling B to A's norm (at least 1 / T) keeps ||B|| from raising the number of squarings; the
  // integral is linear in B, so the scaling is exact.
  const double na = n > 0 ? A.cwiseAbs().colwise().sum().maxCoeff() : 0.0;  // operator 1-norms
  const double nb = m > 0 && n > 0 ? B.cwiseAbs().colwise().sum().maxCoeff() : 0.0;
  const double beta = nb > 0 ? nb / std::max(na, 1.0 / T) : 1.0;
  Eigen::MatrixXd e1, g1;
  AugmentedExp(A, B, beta, T - frac, &e1, &g1);
  z.Gamma0 = std::move(g1);
  if (frac == 0) {
    z.Phi = std::move(e1);
    z.Gamma1 = Eigen::MatrixXd::Zero(n, m);
    return z;
  }
  Eigen::MatrixXd e2, g2;
  AugmentedExp(A, B, beta, frac, &e2, &g2);
  z.Phi = e1 * e2;
  z.Gamma1 = e1 * g2;
  return z;
}

}  // namespace ambsynth
