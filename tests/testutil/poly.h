// Complex polynomials (ascending powers) for the analytic tests: products,
// sums, evaluation, roots (companion matrix with balancing, Newton-polished).
#pragma once

#include <complex>
#include <vector>

#include "ambsynth/linalg/dense_eigen.h"

namespace ambsynth::testing {

using Poly = std::vector<std::complex<double>>;

inline Poly Mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

inline Poly Add(Poly a, const Poly& b) {
  if (b.size() > a.size()) a.resize(b.size(), 0.0);
  for (size_t i = 0; i < b.size(); ++i) a[i] += b[i];
  return a;
}

inline Poly Scale(Poly a, std::complex<double> k) {
  for (auto& c : a) c *= k;
  return a;
}

inline std::complex<double> Eval(const Poly& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (size_t i = p.size(); i-- > 0;) v = v * s + p[i];
  return v;
}

inline std::complex<double> EvalDerivative(const Poly& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (size_t i = p.size(); i-- > 1;) v = v * s + static_cast<double>(i) * p[i];
  return v;
}

/// Roots of a polynomial with real coefficients: the companion matrix of the
/// polynomial in the scaled variable t = s / scale (dgeevx, balanced), then
/// Newton polishing on the original.
inline std::vector<std::complex<double>> Roots(const Poly& p, double scale) {
  const int n = static_cast<int>(p.size()) - 1;
  Poly q(p.size());
  for (int i = 0; i <= n; ++i) q[i] = p[i] * std::pow(scale, i);
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) comp(i, n - 1) = -(q[i] / q[n]).real();
  const GeneralEigenResult e = GeneralEigen(comp, false);
  std::vector<std::complex<double>> roots;
  for (int i = 0; i < n; ++i) {
    std::complex<double> s = e.values(i) * scale;
    for (int it = 0; it < 30; ++it) {
      const std::complex<double> d = EvalDerivative(p, s);
      if (std::abs(d) == 0.0) break;
      const std::complex<double> step = Eval(p, s) / d;
      s -= step;
      if (std::abs(step) < 1e-16 * std::max(std::abs(s), 1.0)) break;
    }
    roots.push_back(s);
  }
  return roots;
}

}  // namespace ambsynth::testing
