// Recursive least squares with exponential forgetting and the ARMAX model it
// identifies from sampled input/output data (the `000` seed's sec. 4; its
// equations are re-derived here, the OCR is garbled).
//
// Model (sample k, input delay d >= 0 samples):
//
//   A(q^-1) y[k] = B(q^-1) u[k - d] + C(q^-1) e[k],   e white,
//   A = 1 + a_1 q^-1 + ... + a_na q^-na,
//   B = b_0 + b_1 q^-1 + ... + b_nb q^-nb,
//   C = 1 + c_1 q^-1 + ... + c_nc q^-nc,
//
// as the linear regression y[k] = phi[k]^T theta + e[k] with
//
//   phi[k] = [-y[k-1] ... -y[k-na], u[k-d] ... u[k-d-nb], r[k-1] ... r[k-nc]],
//   theta  = [a_1 ... a_na, b_0 ... b_nb, c_1 ... c_nc],
//
// where the unmeasured noise e is replaced by the posterior residuals
// r[k] = y[k] - phi[k]^T theta[k] (extended least squares; nc = 0 is the ARX
// model and plain least squares). Samples before the first are zero.
//
// RLS with forgetting factor lambda in (0, 1]:
//
//   g     = P phi / (lambda + phi^T P phi)
//   theta = theta + g (y - phi^T theta)
//   P     = (P - g phi^T P) / lambda,     P0 = p0 I,  theta0 given (default 0).
//
// With lambda = 1 this is exactly the regularised batch solution
// theta = (Phi^T Phi + I / p0)^-1 (Phi^T Y + theta0 / p0); lambda < 1 weighs a
// sample of age j by lambda^j (memory about 1 / (1 - lambda) samples), so that
// a slowly changing plant stays tracked (self-tuning control).
#pragma once

#include <Eigen/Dense>
#include <deque>
#include <string>

namespace ambsynth {

class RecursiveLeastSquares {
 public:
  /// `n` parameters, forgetting factor `lambda` in (0, 1], P0 = p0 I (p0 > 0).
  /// Throws std::invalid_argument otherwise.
  RecursiveLeastSquares(int n, double lambda, double p0 = 1e6,
                        Eigen::VectorXd theta0 = Eigen::VectorXd());
  /// One sample: returns the prior prediction error y - phi^T theta.
  double Update(const Eigen::VectorXd& phi, double y);
  const Eigen::VectorXd& theta() const { return theta_; }
  const Eigen::MatrixXd& P() const { return P_; }
  double lambda() const { return lambda_; }

 private:
  Eigen::VectorXd theta_;
  Eigen::MatrixXd P_;
  double lambda_ = 1.0;
};

struct ArmaxOrders {
  int na = 2, nb = 1, nc = 0;
  int delay = 1;  ///< d, samples (>= 0)
  int parameters() const { return na + nb + 1 + nc; }
};

/// An ARMAX model identified sample by sample (see header).
class ArmaxIdentifier {
 public:
  ArmaxIdentifier(ArmaxOrders orders, double lambda, double p0 = 1e6);
  /// Feeds u[k] and y[k] (in this order of time: the regressor of y[k] uses
  /// u up to u[k - d]); returns the prior prediction error.
  double Update(double u, double y);
  const ArmaxOrders& orders() const { return orders_; }
  /// theta = [a_1..a_na, b_0..b_nb, c_1..c_nc].
  const Eigen::VectorXd& theta() const { return rls_.theta(); }
  Eigen::VectorXd a() const { return theta().head(orders_.na); }
  Eigen::VectorXd b() const { return theta().segment(orders_.na, orders_.nb + 1); }
  Eigen::VectorXd c() const { return theta().tail(orders_.nc); }
  const RecursiveLeastSquares& rls() const { return rls_; }
  /// The regressor phi[k] the next y would be fitted with (after feeding u[k]).
  Eigen::VectorXd Regressor() const;

 private:
  ArmaxOrders orders_;
  RecursiveLeastSquares rls_;
  std::deque<double> y_, u_, r_;  // newest first
};

}  // namespace ambsynth
