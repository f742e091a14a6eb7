#include "ambsynth/control/blocks.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ambsynth {

namespace {

using Complex = std::complex<double>;

constexpr int kMaxPadeOrder = 8;

[[noreturn]] void Bad(const char* field, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {}", field, why));
}

void CheckFinite(const char* field, double v) {
  if (!std::isfinite(v)) Bad(field, fmt::format("must be finite (got {})", v));
}

// ---- Parameter checks, shared by the factories and the *Tf functions -------------------------

void CheckProportional(double kp, double tau) {
  CheckFinite("kp", kp);
  if (!(tau >= 0) || !std::isfinite(tau))
    Bad("tau", fmt::format("the proportional time constant must be >= 0 (got {})", tau));
}

void CheckDerivative(double kd, double tau) {
  CheckFinite("kd", kd);
  if (!(tau > 0) || !std::isfinite(tau))
    Bad("tau", fmt::format("the derivative time constant must be positive (got {})", tau));
}

void CheckIntegrator(double kint, double tau_int) {
  CheckFinite("kint", kint);
  if (!(tau_int > 0) || !std::isfinite(tau_int))
    Bad("tau_int", fmt::format("the integrator time constant must be positive (got {})", tau_int));
}

void CheckLead(double kld, double z0, double p0) {
  if (!(kld != 0) || !std::isfinite(kld))
    Bad("kld", fmt::format("the lead gain must be non-zero and finite (got {})", kld));
  if (!(z0 < 0) || !std::isfinite(z0))
    Bad("z0", fmt::format("the lead's zero must lie in the left half-plane (got {})", z0));
  if (!(p0 < 0) || !std::isfinite(p0))
    Bad("p0", fmt::format("the lead's pole must lie in the left half-plane (got {})", p0));
}

void CheckLeadFromCentre(double centre, double gain) {
  if (!(centre > 0) || !std::isfinite(centre))
    Bad("centre", fmt::format("the lead's centre frequency must be positive (got {})", centre));
  if (!(gain > 1) || !std::isfinite(gain))
    Bad("gain", fmt::format("the lead's gain ratio must exceed 1 (got {})", gain));
}

void CheckNotch(double w0, double q) {
  if (!(w0 > 0) || !std::isfinite(w0))
    Bad("w0", fmt::format("the notch frequency must be positive (got {})", w0));
  if (!(q > 0) || !std::isfinite(q))
    Bad("q", fmt::format("the notch quality factor must be positive (got {})", q));
}

void CheckLowPass(double w, int order) {
  if (!(w > 0) || !std::isfinite(w))
    Bad("lowpass", fmt::format("the low-pass corner frequency must be positive (got {})", w));
  if (order != 1 && order != 2) Bad("lowpass_order", fmt::format("must be 1 or 2 (got {})", order));
}

void CheckPade(double delay, int order) {
  if (!(delay >= 0) || !std::isfinite(delay))
    Bad("delay", fmt::format("the delay must be >= 0 (got {})", delay));
  if (order < 0 || order > kMaxPadeOrder)
    Bad("delay_order", fmt::format("must lie in 0..{} (got {})", kMaxPadeOrder, order));
}

// Pade coefficients c_k = (2n - k)! n! / ((2n)! k! (n - k)!), k = 0..n (c_0 = 1), by the
// recurrence c_{k+1} / c_k = (n - k) / ((2n - k) (k + 1)).
std::vector<double> PadeCoefficients(int n) {
  std::vector<double> c(static_cast<size_t>(n) + 1);
  c[0] = 1.0;
  for (int k = 0; k < n; ++k)
    c[static_cast<size_t>(k) + 1] =
        c[static_cast<size_t>(k)] * (n - k) / (static_cast<double>(2 * n - k) * (k + 1));
  return c;
}

double Factorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

// Single-input single-output system from its matrices.
StateSpace Siso(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, double d) {
  StateSpace g;
  g.A = std::move(a);
  g.B = std::move(b);
  g.C = std::move(c);
  g.D = Eigen::MatrixXd::Constant(1, 1, d);
  return g;
}

// First-order lag a / (s + a) scaled to unit DC gain, times k at the output.
StateSpace FirstOrder(double a, double k) {
  return Siso(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, a),
              Eigen::MatrixXd::Constant(1, 1, k), 0.0);
}

}  // namespace

// ---- Realisations -------------------------------------------------------------------------------

StateSpace ProportionalBlock(double kp, double tau) {
  CheckProportional(kp, tau);
  if (tau == 0) return StaticGain(kp);
  // x = u / (tau s + 1), y = kp x.
  return FirstOrder(1.0 / tau, kp);
}

StateSpace DerivativeBlock(double kd, double tau) {
  CheckDerivative(kd, tau);
  // Two cascaded unit-DC lags a / (s + a), a = 1 / tau: x2 = u / (tau s + 1)^2, and
  // y = kd s x2 = kd (a x1 - a x2).
  const double a = 1.0 / tau;
  Eigen::MatrixXd am(2, 2), bm(2, 1), cm(1, 2);
  am << -a, 0.0, a, -a;
  bm << a, 0.0;
  cm << kd * a, -kd * a;
  return Siso(am, bm, cm, 0.0);
}

StateSpace IntegratorBlock(double kint, double tau_int) {
  CheckIntegrator(kint, tau_int);
  return FirstOrder(1.0 / tau_int, kint);
}

StateSpace LeadBlock(double kld, double z0, double p0) {
  CheckLead(kld, z0, p0);
  // kld (s - z0) / (s - p0) = kld + kld (p0 - z0) / (s - p0); the state is the unit-DC lag
  // x = -p0 / (s - p0) u, so y = kld u + kld (z0 - p0) / p0 x.
  return Siso(Eigen::MatrixXd::Constant(1, 1, p0), Eigen::MatrixXd::Constant(1, 1, -p0),
              Eigen::MatrixXd::Constant(1, 1, kld * (z0 - p0) / p0), kld);
}

StateSpace LeadFromCentre(double centre, double gain) {
  CheckLeadFromCentre(centre, gain);
  const double r = std::sqrt(gain);
  return LeadBlock(gain, -centre / r, -centre * r);
}

StateSpace NotchBlock(double w0, double q) {
  CheckNotch(w0, q);
  // N = 1 - (w0 / Q) s / (s^2 + (w0 / Q) s + w0^2). States scaled by w0:
  //   x1' = w0 x2,  x2' = -w0 x1 - (w0 / Q) x2 + w0 u,  so x2 = w0 s u / den, and
  //   y = u - x2 / Q.
  Eigen::MatrixXd am(2, 2), bm(2, 1), cm(1, 2);
  am << 0.0, w0, -w0, -w0 / q;
  bm << 0.0, w0;
  cm << 0.0, -1.0 / q;
  return Siso(am, bm, cm, 1.0);
}

StateSpace LowPassBlock(double w, int order) {
  CheckLowPass(w, order);
  if (order == 1) return FirstOrder(w, 1.0);
  // x1' = w x2,  x2' = -w x1 - sqrt(2) w x2 + w u: x1 = w^2 u / (s^2 + sqrt(2) w s + w^2).
  Eigen::MatrixXd am(2, 2), bm(2, 1), cm(1, 2);
  am << 0.0, w, -w, -std::sqrt(2.0) * w;
  bm << 0.0, w;
  cm << 1.0, 0.0;
  return Siso(am, bm, cm, 0.0);
}

StateSpace PadeDelay(double delay, int order) {
  CheckPade(delay, order);
  const int n = order;
  if (n == 0 || delay == 0) return StaticGain(1.0);
  // In the scaled variable mu = s T / r, r = (c_0 / c_n)^(1/n) (the geometric mean of the pole
  // magnitudes in s T), the denominator is monic with unit constant term:
  //   d(mu) = mu^n + sum_{k<n} d_k mu^k,  d_k = c_k r^k / (c_n r^n),
  // and the numerator is d(-mu). The controllable companion form in mu has O(1) entries;
  // mapping back to s scales A and B by r / T.
  const std::vector<double> c = PadeCoefficients(n);
  const double r = std::pow(c[0] / c[static_cast<size_t>(n)], 1.0 / n);
  std::vector<double> d(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
    d[static_cast<size_t>(k)] = c[static_cast<size_t>(k)] / c[static_cast<size_t>(n)] *
                                std::pow(r, static_cast<double>(k - n));
  const double sign_n = (n % 2 == 0) ? 1.0 : -1.0;  // the numerator's leading coefficient
  const double scale = r / delay;
  Eigen::MatrixXd am = Eigen::MatrixXd::Zero(n, n), bm = Eigen::MatrixXd::Zero(n, 1), cm(1, n);
  for (int k = 0; k + 1 < n; ++k) am(k, k + 1) = scale;
  for (int k = 0; k < n; ++k) {
    const double dk = d[static_cast<size_t>(k)];
    am(n - 1, k) = -scale * dk;
    // Strictly proper part of d(-mu) / d(mu): b_k = d_k ((-1)^k - (-1)^n).
    cm(0, k) = dk * ((k % 2 == 0 ? 1.0 : -1.0) - sign_n);
  }
  bm(n - 1, 0) = scale;
  return Siso(am, bm, cm, sign_n);
}

// ---- Transfer functions from the formulas -----------------------------------------------------

Complex ProportionalTf(double kp, double tau, Complex s) {
  CheckProportional(kp, tau);
  return kp / (tau * s + 1.0);
}

Complex DerivativeTf(double kd, double tau, Complex s) {
  CheckDerivative(kd, tau);
  const Complex den = tau * s + 1.0;
  return kd * s / (den * den);
}

Complex IntegratorTf(double kint, double tau_int, Complex s) {
  CheckIntegrator(kint, tau_int);
  return kint / (tau_int * s + 1.0);
}

Complex LeadTf(double kld, double z0, double p0, Complex s) {
  CheckLead(kld, z0, p0);
  return kld * (s - z0) / (s - p0);
}

Complex NotchTf(double w0, double q, Complex s) {
  CheckNotch(w0, q);
  const Complex s2 = s * s, w2 = w0 * w0;
  return (s2 + w2) / (s2 + (w0 / q) * s + w2);
}

Complex LowPassTf(double w, int order, Complex s) {
  CheckLowPass(w, order);
  if (order == 1) return w / (s + w);
  return w * w / (s * s + std::sqrt(2.0) * w * s + w * w);
}

Complex PadeTf(double delay, int order, Complex s) {
  CheckPade(delay, order);
  if (order == 0 || delay == 0) return 1.0;
  // The coefficients straight from the factorials (the realisation uses the recurrence).
  const int n = order;
  const Complex x = s * delay;
  Complex num = 0.0, den = 0.0, xk = 1.0;
  for (int k = 0; k <= n; ++k) {
    const double ck =
        Factorial(2 * n - k) * Factorial(n) / (Factorial(2 * n) * Factorial(k) * Factorial(n - k));
    num += ck * ((k % 2 == 0) ? xk : -xk);  // c_k (-sT)^k
    den += ck * xk;                         // c_k (sT)^k
    xk *= x;
  }
  return num / den;
}

}  // namespace ambsynth
