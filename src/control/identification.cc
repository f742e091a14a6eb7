#include "ambsynth/control/identification.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace ambsynth {

RecursiveLeastSquares::RecursiveLeastSquares(int n, double lambda, double p0,
                                             Eigen::VectorXd theta0)
    : lambda_(lambda) {
  if (n <= 0) throw std::invalid_argument(fmt::format("RLS: {} parameters (> 0 needed)", n));
  if (!(lambda > 0 && lambda <= 1))
    throw std::invalid_argument(
        fmt::format("RLS: the forgetting factor must be in (0, 1] (got {})", lambda));
  if (!(p0 > 0) || !std::isfinite(p0))
    throw std::invalid_argument(fmt::format("RLS: p0 must be positive (got {})", p0));
  if (theta0.size() == 0) theta0 = Eigen::VectorXd::Zero(n);
  if (theta0.size() != n)
    throw std::invalid_argument(
        fmt::format("RLS: theta0 has {} entries for {} parameters", theta0.size(), n));
  theta_ = std::move(theta0);
  P_ = p0 * Eigen::MatrixXd::Identity(n, n);
}

double RecursiveLeastSquares::Update(const Eigen::VectorXd& phi, double y) {
  if (phi.size() != theta_.size())
    throw std::invalid_argument(
        fmt::format("RLS: a regressor of {} entries for {} parameters", phi.size(), theta_.size()));
  const Eigen::VectorXd Pphi = P_ * phi;
  const double den = lambda_ + phi.dot(Pphi);
  const Eigen::VectorXd g = Pphi / den;
  const double err = y - phi.dot(theta_);
  theta_ += g * err;
  P_ = (P_ - g * Pphi.transpose()) / lambda_;
  P_ = 0.5 * (P_ + P_.transpose());  // symmetric against rounding
  return err;
}

namespace {

void CheckOrders(const ArmaxOrders& o) {
  if (o.na < 0 || o.nb < 0 || o.nc < 0 || o.delay < 0)
    throw std::invalid_argument(fmt::format(
        "ARMAX: orders na {}, nb {}, nc {} and delay {} must be >= 0", o.na, o.nb, o.nc, o.delay));
}

}  // namespace

ArmaxIdentifier::ArmaxIdentifier(ArmaxOrders orders, double lambda, double p0)
    : orders_((CheckOrders(orders), orders)), rls_(orders.parameters(), lambda, p0) {}

Eigen::VectorXd ArmaxIdentifier::Regressor() const {
  const ArmaxOrders& o = orders_;
  Eigen::VectorXd phi(o.parameters());
  const auto at = [](const std::deque<double>& h, int i) {
    return i < static_cast<int>(h.size()) ? h[static_cast<size_t>(i)] : 0.0;
  };
  // y_ holds y[k-1], y[k-2], ... ; u_ holds u[k], u[k-1], ... ; r_ as y_.
  for (int i = 0; i < o.na; ++i) phi(i) = -at(y_, i);
  for (int i = 0; i <= o.nb; ++i) phi(o.na + i) = at(u_, o.delay + i);
  for (int i = 0; i < o.nc; ++i) phi(o.na + o.nb + 1 + i) = at(r_, i);
  return phi;
}

double ArmaxIdentifier::Update(double u, double y) {
  const ArmaxOrders& o = orders_;
  u_.push_front(u);
  if (static_cast<int>(u_.size()) > o.delay + o.nb + 1) u_.pop_back();
  const Eigen::VectorXd phi = Regressor();
  const double err = rls_.Update(phi, y);
  const double r = y - phi.dot(rls_.theta());  // posterior residual
  y_.push_front(y);
  if (static_cast<int>(y_.size()) > o.na) y_.pop_back();
  r_.push_front(r);
  if (static_cast<int>(r_.size()) > o.nc) r_.pop_back();
  return err;
}

}  // namespace ambsynth
