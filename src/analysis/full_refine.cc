#include "ambsynth/analysis/full_refine.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "ambsynth/analysis/modal.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
using SparseMatrixC = Eigen::SparseMatrix<cd>;

constexpr int kIterations = 10;
constexpr int kPolishIterations = 3;  // after a shift moved to the Ritz values
constexpr int kRounds = 4;
constexpr int kExtraVectors = 2;
constexpr double kClusterGap = 0.01;  // relative distance that joins two roots
constexpr double kCoincide = 1e-6;    // Ritz values bounded as one group
constexpr double kMaxBackwardError = 1e-10;
constexpr double kMaxJump = 0.05;  // refined vs reduced, relative
constexpr double kSafety = 10.0;   // |Re lambda| against the bound

Eigen::MatrixXcd Orthonormal(const Eigen::MatrixXcd& X) {
  Eigen::HouseholderQR<Eigen::MatrixXcd> qr(X);
  return qr.householderQ() * Eigen::MatrixXcd::Identity(X.rows(), X.cols());
}

// Subspace inverse iteration X <- orth(lu^-1 (E X)) from a fixed start.
// From `start` (orthonormal, kPolishIterations steps) or a fixed
// pseudo-random block (kIterations steps).
template <typename Lu>
Eigen::MatrixXcd Subspace(const Lu& lu, const SparseMatrixC& E, const Eigen::MatrixXcd* start,
                          long n, int p, unsigned seed, bool* ok) {
  Eigen::MatrixXcd X(n, p);
  if (start) {
    X = *start;
  } else {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (long c = 0; c < p; ++c)
      for (long r = 0; r < n; ++r) X(r, c) = cd(u(rng), u(rng));
    X = Orthonormal(X);
  }
  const int steps = start ? kPolishIterations : kIterations;
  for (int it = 0; it < steps; ++it) {
    const Eigen::MatrixXcd EX = E * X;
    Eigen::MatrixXcd Y = lu.solve(EX);
    if (!Y.allFinite()) {
      *ok = false;
      return X;
    }
    X = Orthonormal(Y);
  }
  *ok = true;
  return X;
}

}  // namespace

std::vector<RefinedRoot> RefineOnFullModel(const Descriptor& full, const std::vector<cd>& reduced) {
  std::vector<RefinedRoot> out(reduced.size());
  for (size_t i = 0; i < reduced.size(); ++i) out[i].reduced = reduced[i];
  if (reduced.empty()) return out;
  const long n = full.A.rows();
  const SparseMatrixC E = full.E.cast<cd>(), A = full.A.cast<cd>();
  const SparseMatrixC Et = SparseMatrixC(E.adjoint()), At = SparseMatrixC(A.adjoint());
  const double nE = OneNorm(full.E), nA = OneNorm(full.A);

  // Clusters of nearby roots (chained), in order of frequency.
  std::vector<size_t> order(reduced.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return reduced[a].imag() < reduced[b].imag(); });
  std::vector<std::vector<size_t>> clusters;
  for (size_t i : order) {
    if (!clusters.empty()) {
      const cd last = reduced[clusters.back().back()];
      if (std::abs(reduced[i] - last) <=
          kClusterGap * std::max(std::abs(reduced[i]), std::abs(last))) {
        clusters.back().push_back(i);
        continue;
      }
    }
    clusters.push_back({i});
  }

  for (const std::vector<size_t>& cl : clusters) {
    const int k = static_cast<int>(cl.size());
    const int p = std::min<long>(k + kExtraVectors, n);
    cd sigma = 0.0;
    for (size_t i : cl) sigma += reduced[i];
    sigma /= static_cast<double>(k);
    const auto fail_all = [&](const std::string& why) {
      for (size_t i : cl) out[i].message = why;
    };
    // Rounds of subspace inverse iteration at a shift, the shift moved to the
    // Ritz values of the cluster after each round that has not converged.
    Eigen::MatrixXcd X, Y;
    std::string failed;
    for (int round = 0; round < kRounds; ++round) {
      SparseMatrixC P = sigma * E - A;
      P.makeCompressed();
      Eigen::UmfPackLU<SparseMatrixC> lu;
      lu.compute(P);
      if (lu.info() != Eigen::Success) {
        failed = fmt::format("the full model is singular at the shift {:.6g}{:+.6g}j", sigma.real(),
                             sigma.imag());
        break;
      }
      bool ok = false;
      X = Subspace(lu, E, round == 0 ? nullptr : &X, n, p, 20261222u, &ok);
      if (!ok) {
        failed = "the inverse iteration on the full model did not stay finite";
        break;
      }
      const Eigen::MatrixXcd G = X.adjoint() * (A * X), F = X.adjoint() * (E * X);
      Eigen::ComplexEigenSolver<Eigen::MatrixXcd> rr(F.partialPivLu().solve(G));
      if (rr.info() != Eigen::Success) {
        failed = "the Rayleigh-Ritz step on the full model failed";
        break;
      }
      // The cluster's Ritz values (nearest its roots) and their backward errors.
      std::vector<char> taken(static_cast<size_t>(p), 0);
      cd centre = 0.0;
      double worst = 0.0;
      for (size_t i : cl) {
        int best = -1;
        for (int c = 0; c < p; ++c)
          if (!taken[static_cast<size_t>(c)] &&
              (best < 0 || std::abs(rr.eigenvalues()(c) - reduced[i]) <
                               std::abs(rr.eigenvalues()(best) - reduced[i])))
            best = c;
        if (best < 0) break;
        taken[static_cast<size_t>(best)] = 1;
        const cd l = rr.eigenvalues()(best);
        const Eigen::VectorXcd x = (X * rr.eigenvectors().col(best)).normalized();
        worst = std::max(worst, (A * x - l * (E * x)).norm() / (std::abs(l) * nE + nA));
        centre += l;
      }
      if (worst <= 1e-2 * kMaxBackwardError) break;
      sigma = centre / static_cast<double>(k);
    }
    if (!failed.empty()) {
      fail_all(failed);
      continue;
    }
    {
      SparseMatrixC PH = SparseMatrixC((sigma * E - A).adjoint());
      PH.makeCompressed();
      Eigen::UmfPackLU<SparseMatrixC> luh;
      luh.compute(PH);
      bool ok = luh.info() == Eigen::Success;
      if (ok) Y = Subspace(luh, Et, nullptr, n, p, 20261223u, &ok);
      if (!ok) {
        fail_all("the left inverse iteration on the full model failed");
        continue;
      }
    }
    // Rayleigh-Ritz on (A, E) in the right subspace and on (A^H, E^H) in the left.
    const Eigen::MatrixXcd G = X.adjoint() * (A * X), F = X.adjoint() * (E * X);
    const Eigen::MatrixXcd Gl = Y.adjoint() * (At * Y), Fl = Y.adjoint() * (Et * Y);
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> rr(F.partialPivLu().solve(G)),
        rl(Fl.partialPivLu().solve(Gl));
    if (rr.info() != Eigen::Success || rl.info() != Eigen::Success) {
      fail_all("the Rayleigh-Ritz step on the full model failed");
      continue;
    }
    const Eigen::VectorXcd theta = rr.eigenvalues(), thl = rl.eigenvalues();
    Eigen::MatrixXcd xr = X * rr.eigenvectors(), yl = Y * rl.eigenvectors();
    for (int c = 0; c < p; ++c) {
      xr.col(c).normalize();
      yl.col(c).normalize();
    }
    std::vector<char> used(static_cast<size_t>(p), 0);
    for (size_t i : cl) {
      RefinedRoot& r = out[i];
      int best = -1;
      for (int c = 0; c < p; ++c)
        if (!used[static_cast<size_t>(c)] &&
            (best < 0 || std::abs(theta(c) - reduced[i]) < std::abs(theta(best) - reduced[i])))
          best = c;
      if (best < 0) {
        r.message = "no Ritz value left for this root";
        continue;
      }
      used[static_cast<size_t>(best)] = 1;
      const cd l = theta(best);
      r.lambda = l;
      const Eigen::VectorXcd x = xr.col(best);
      const Eigen::VectorXcd res = A * x - l * (E * x);
      const double rn = res.norm();
      r.backward_error = rn / (std::abs(l) * nE + nA);
      // The group of Ritz values that coincide with l, right and left.
      std::vector<int> gr, gl;
      for (int c = 0; c < p; ++c)
        if (std::abs(theta(c) - l) <= kCoincide * std::abs(l)) gr.push_back(c);
      std::vector<std::pair<double, int>> near;
      for (int c = 0; c < p; ++c) near.emplace_back(std::abs(std::conj(thl(c)) - l), c);
      std::sort(near.begin(), near.end());
      for (size_t g = 0; g < gr.size(); ++g) gl.push_back(near[g].second);
      Eigen::MatrixXcd Xg(n, static_cast<long>(gr.size())), Yg(n, static_cast<long>(gl.size()));
      for (size_t g = 0; g < gr.size(); ++g) {
        Xg.col(static_cast<long>(g)) = xr.col(gr[g]);
        Yg.col(static_cast<long>(g)) = yl.col(gl[g]);
      }
      // The first-order error of the group: with R = A X - E X Theta, the
      // exact eigenvalues are those of Theta + (Y^H E X)^-1 Y^H R up to
      // second order, so ||(Y^H E X)^-1 Y^H R|| estimates the error (twice
      // it, plus a rounding floor, is the bound). Cauchy-Schwarz on the same
      // (||R|| / sigma_min) is the loose bound the left Ritz values are
      // checked against.
      Eigen::MatrixXcd Rg = A * Xg - E * Xg;
      for (size_t g = 0; g < gr.size(); ++g)
        Rg.col(static_cast<long>(g)) =
            A * Xg.col(static_cast<long>(g)) - theta(gr[g]) * (E * Xg.col(static_cast<long>(g)));
      const Eigen::MatrixXcd YEX = Yg.adjoint() * (E * Xg);
      const Eigen::MatrixXcd Cg = YEX.fullPivLu().solve(Yg.adjoint() * Rg);
      const double first_order = Eigen::JacobiSVD<Eigen::MatrixXcd>(Cg).singularValues()(0);
      const Eigen::MatrixXcd W = Orthonormal(Yg).adjoint() * (E * Orthonormal(Xg));
      const double smin = Eigen::JacobiSVD<Eigen::MatrixXcd>(W).singularValues().minCoeff();
      const double left_gap = near[gr.size() - 1].first;
      const double loose = smin > 0 ? rn / smin : std::numeric_limits<double>::infinity();
      r.bound = std::isfinite(first_order) && std::isfinite(loose)
                    ? 2.0 * first_order + 1e-13 * std::abs(l)
                    : std::numeric_limits<double>::infinity();
      const double jump = std::abs(l - reduced[i]);
      if (!(r.backward_error <= kMaxBackwardError)) {
        r.message = fmt::format("the refinement did not converge (backward error {:.1e})",
                                r.backward_error);
      } else if (jump > kMaxJump * std::abs(reduced[i])) {
        r.message = fmt::format("the refinement moved {:.3g} % away: another root",
                                100.0 * jump / std::abs(reduced[i]));
      } else if (!(left_gap <= 1e-6 * std::abs(l) + 10.0 * loose) || !std::isfinite(r.bound)) {
        r.message = "the left and right refinements disagree";
      } else {
        r.ok = true;
        r.decided = std::abs(l.real()) > kSafety * r.bound;
        if (!r.decided)
          r.message = fmt::format("|Re lambda| {:.3g} within ten times its error bound {:.3g}",
                                  std::abs(l.real()), r.bound);
      }
    }
  }
  return out;
}

}  // namespace ambsynth
