#include "ambsynth/control/model_reduction.h"

#include <fmt/format.h>
#include <lapacke.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/linalg/lyapunov.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;

void CheckStates(const StateSpace& g, int states) {
  if (states < 1 || states > g.states())
    throw std::invalid_argument(
        fmt::format("model reduction: {} states asked of a system of {} (1 to {})", states,
                    g.states(), g.states()));
}

}  // namespace

ReducedModel ModalTruncation(const StateSpace& g, int states,
                             const ModalTruncationOptions& options) {
  CheckStates(g, states);
  const int n = g.states();
  const GeneralEigenResult e = GeneralEigen(g.A, true);
  if (e.info != 0)
    throw std::runtime_error(fmt::format("model reduction: dgeevx failed (info {})", e.info));
  const Eigen::MatrixXcd& R = e.vectors;
  const Eigen::MatrixXcd L = R.partialPivLu().inverse();  // rows: left vectors, L R = I
  const Eigen::MatrixXcd CR = g.C.cast<cd>() * R, LB = L * g.B.cast<cd>();
  // One entry per mode: real eigenvalues and the upper member of each pair.
  struct M {
    int k;
    cd lambda;
    int size;
    double rank;
  };
  std::vector<M> modes;
  std::vector<double> peaks;  // |C r_k| |l_k B| per entry of `modes`
  const double scale = std::max(1.0, e.values.cwiseAbs().maxCoeff());
  for (int k = 0; k < n; ++k) {
    const cd l = e.values(k);
    const bool real = std::abs(l.imag()) <= 1e-12 * scale;
    if (!real && l.imag() < 0) continue;
    const double peak = CR.col(k).norm() * LB.row(k).norm() / std::max(std::abs(l.real()), 1e-300);
    modes.push_back(
        {k, l, real ? 1 : 2, options.ranking == ModalRanking::kFrequency ? std::abs(l) : -peak});
    peaks.push_back(CR.col(k).norm() * LB.row(k).norm());
  }
  // Modes the inputs do not reach or the outputs do not see (residue below
  // 1e-12 of the largest) go last in either ranking.
  const double top = peaks.empty() ? 0.0 : *std::max_element(peaks.begin(), peaks.end());
  for (size_t i = 0; i < modes.size(); ++i)
    if (peaks[i] <= 1e-12 * top) modes[i].rank = std::numeric_limits<double>::infinity();
  int total = 0;
  for (const M& m : modes) total += m.size;
  if (total != n)
    throw std::runtime_error(
        "model reduction: the eigenvalues do not pair into conjugates (a defective matrix?)");
  std::stable_sort(modes.begin(), modes.end(),
                   [](const M& a, const M& b) { return a.rank < b.rank; });
  int kept = 0;
  size_t count = 0;
  while (kept < states && count < modes.size()) kept += modes[count++].size;
  if (kept != states)
    throw std::invalid_argument(
        fmt::format("model reduction: {} states would split a complex pair (keep {} or {})", states,
                    kept - 2, kept));
  ReducedModel out;
  StateSpace& r = out.system;
  const int m = g.inputs(), p = g.outputs();
  r.A = Eigen::MatrixXd::Zero(states, states);
  r.B = Eigen::MatrixXd::Zero(states, m);
  r.C = Eigen::MatrixXd::Zero(p, states);
  r.D = g.D;
  int at = 0;
  for (size_t i = 0; i < count; ++i) {
    const M& md = modes[i];
    const int k = md.k;
    out.kept.push_back(md.lambda);
    if (md.size == 1) {
      r.A(at, at) = md.lambda.real();
      r.B.row(at) = LB.row(k).real();
      r.C.col(at) = CR.col(k).real();
    } else {
      const double s = md.lambda.real(), w = md.lambda.imag();
      r.A(at, at) = s;
      r.A(at, at + 1) = -w;
      r.A(at + 1, at) = w;
      r.A(at + 1, at + 1) = s;
      r.B.row(at) = LB.row(k).real();
      r.B.row(at + 1) = LB.row(k).imag();
      r.C.col(at) = 2.0 * CR.col(k).real();
      r.C.col(at + 1) = -2.0 * CR.col(k).imag();
    }
    at += md.size;
  }
  if (options.match_dc)
    for (size_t i = count; i < modes.size(); ++i) {
      const M& md = modes[i];
      if (std::abs(md.lambda) == 0.0)
        throw std::invalid_argument("model reduction: match_dc with a removed pole at s = 0");
      const Eigen::MatrixXcd term = CR.col(md.k) * LB.row(md.k) / md.lambda;
      r.D -= md.size == 1 ? term.real() : Eigen::MatrixXd(2.0 * term.real());
    }
  return out;
}

ReducedModel BalancedTruncation(const StateSpace& g, int states) {
  CheckStates(g, states);
  const GeneralEigenResult e = GeneralEigen(g.A, false);
  if (e.info != 0)
    throw std::runtime_error(fmt::format("model reduction: dgeevx failed (info {})", e.info));
  for (long i = 0; i < e.values.size(); ++i)
    if (!(e.values(i).real() < 0))
      throw std::invalid_argument(
          fmt::format("balanced truncation needs a stable system: eigenvalue {:.6g}{:+.6g}j",
                      e.values(i).real(), e.values(i).imag()));
  const Eigen::MatrixXd P = SolveLyapunov(g.A, g.B * g.B.transpose());
  const Eigen::MatrixXd Q = SolveLyapunov(g.A.transpose(), g.C.transpose() * g.C);
  const auto root = [](const Eigen::MatrixXd& X) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> s(X);
    return Eigen::MatrixXd(s.eigenvectors() *
                           s.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal());
  };
  const Eigen::MatrixXd Lc = root(P), Lo = root(Q);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Lo.transpose() * Lc,
                                              Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  ReducedModel out;
  out.hankel.assign(s.data(), s.data() + s.size());
  if (!(s(states - 1) > 0))
    throw std::invalid_argument(fmt::format(
        "balanced truncation: only {} Hankel singular values are nonzero; ask at most that many "
        "states",
        (s.array() > 0).count()));
  const Eigen::VectorXd isq = s.head(states).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Tl =
      isq.asDiagonal() * svd.matrixU().leftCols(states).transpose() * Lo.transpose();  // x_r = Tl x
  const Eigen::MatrixXd Tr = Lc * svd.matrixV().leftCols(states) * isq.asDiagonal();   // x = Tr x_r
  out.system = {Tl * g.A * Tr, Tl * g.B, g.C * Tr, g.D};
  out.error_bound = 2.0 * s.tail(s.size() - states).sum();
  return out;
}

FrequencyResponder::FrequencyResponder(const StateSpace& g) {
  const lapack_int n = static_cast<lapack_int>(g.states());
  Eigen::MatrixXd A = g.A;
  Eigen::VectorXd s = Eigen::VectorXd::Ones(n);
  if (n > 0) {
    lapack_int ilo = 0, ihi = 0;
    if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', n, A.data(), n, &ilo, &ihi, s.data()) != 0)
      throw std::runtime_error("FrequencyResponder: dgebal failed");
  }
  const Eigen::HessenbergDecomposition<Eigen::MatrixXd> h(A);
  const Eigen::MatrixXd Q = h.matrixQ();
  H_ = h.matrixH();
  B_ = Q.transpose() * (s.cwiseInverse().asDiagonal() * g.B);
  C_ = (g.C * s.asDiagonal()) * Q;
  D_ = g.D;
}

Eigen::MatrixXcd FrequencyResponder::operator()(double w) const {
  const int n = static_cast<int>(H_.rows());
  Eigen::MatrixXcd M = -H_.cast<cd>();
  M.diagonal().array() += cd(0.0, w);
  Eigen::MatrixXcd X = B_.cast<cd>();
  // Upper Hessenberg elimination: one subdiagonal entry per column, the
  // larger of the two rows as the pivot.
  for (int k = 0; k + 1 < n; ++k) {
    if (std::norm(M(k + 1, k)) > std::norm(M(k, k))) {
      M.row(k).tail(n - k).swap(M.row(k + 1).tail(n - k));
      X.row(k).swap(X.row(k + 1));
    }
    if (M(k + 1, k) == 0.0) continue;
    const cd l = M(k + 1, k) / M(k, k);
    M.row(k + 1).tail(n - k - 1) -= l * M.row(k).tail(n - k - 1);
    M(k + 1, k) = 0.0;
    X.row(k + 1) -= l * X.row(k);
  }
  const Eigen::MatrixXcd Y = M.triangularView<Eigen::Upper>().solve(X);
  return C_.cast<cd>() * Y + D_.cast<cd>();
}

std::vector<double> MaxSingularValues(const StateSpace& g, const std::vector<double>& w) {
  const FrequencyResponder r(g);
  std::vector<double> out;
  for (const double x : w) {
    const Eigen::MatrixXcd h = r(x);
    out.push_back(h.size() ? Eigen::JacobiSVD<Eigen::MatrixXcd>(h).singularValues()(0) : 0.0);
  }
  return out;
}

}  // namespace ambsynth
