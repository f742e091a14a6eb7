// Model reduction (control/model_reduction.h) and the Lyapunov solver
// (linalg/lyapunov.h) against closed forms: the defining equations, the sum
// of the kept modes' transfer functions, the Hankel singular values as the
// square roots of eig(P Q), balanced truncation's error bound, and the
// largest singular value as the square root of the largest eigenvalue of
// G^H G.
#include "ambsynth/control/model_reduction.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/linalg/lyapunov.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;

// Five lightly damped second-order modes (natural frequencies 10, 30, 70,
// 150, 400 rad/s, damping 2 %), 2 inputs, 3 outputs, in random coordinates
// x = S z. Each mode's transfer is known in closed form.
struct Modes {
  StateSpace g;
  std::vector<double> wn;
  std::vector<Eigen::MatrixXd> b, c;  // per mode: 2 x m, p x 2 (in z)
  double zeta = 0.02;
};
Modes MakeModes(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  Modes m;
  m.wn = {10, 30, 70, 150, 400};
  const int n = 10, in = 2, out = 3;
  Eigen::MatrixXd Az = Eigen::MatrixXd::Zero(n, n), Bz(n, in), Cz(out, n);
  for (int i = 0; i < 5; ++i) {
    const double w = m.wn[i];
    Az(2 * i, 2 * i + 1) = 1.0;
    Az(2 * i + 1, 2 * i) = -w * w;
    Az(2 * i + 1, 2 * i + 1) = -2 * m.zeta * w;
    Eigen::MatrixXd b(2, in), c(out, 2);
    for (int j = 0; j < in; ++j) b(0, j) = 0.0, b(1, j) = nd(rng);
    for (int j = 0; j < out; ++j) c(j, 0) = w * nd(rng), c(j, 1) = nd(rng);
    Bz.block(2 * i, 0, 2, in) = b;
    Cz.block(0, 2 * i, out, 2) = c;
    m.b.push_back(b);
    m.c.push_back(c);
  }
  Eigen::MatrixXd S(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) S(i, j) = (i == j ? 3.0 : 0.0) + 0.3 * nd(rng);
  const Eigen::MatrixXd Si = S.inverse();
  m.g = {S * Az * Si, S * Bz, Cz * Si, Eigen::MatrixXd::Zero(out, in)};
  return m;
}

// Mode i's transfer c (s I - A_i)^-1 b.
Eigen::MatrixXcd ModeResponse(const Modes& m, int i, cd s) {
  const double w = m.wn[i];
  Eigen::Matrix2cd A;
  A << 0.0, 1.0, -w * w, -2 * m.zeta * w;
  return m.c[i].cast<cd>() * (s * Eigen::Matrix2cd::Identity() - A).inverse() * m.b[i].cast<cd>();
}

TEST(Lyapunov, SolvesItsEquation) {
  const Modes m = MakeModes(1);
  const Eigen::MatrixXd Q = m.g.B * m.g.B.transpose();
  const Eigen::MatrixXd X = SolveLyapunov(m.g.A, Q);
  const Eigen::MatrixXd res = m.g.A * X + X * m.g.A.transpose() + Q;
  EXPECT_LE(res.norm(), 1e-10 * (m.g.A.norm() * X.norm() + Q.norm()));
  EXPECT_LE((X - X.transpose()).norm(), 1e-12 * X.norm());
  // A with eigenvalues +-1: singular.
  Eigen::MatrixXd A(2, 2);
  A << 1.0, 0.0, 0.0, -1.0;
  EXPECT_THROW(SolveLyapunov(A, Eigen::MatrixXd::Identity(2, 2)), std::runtime_error);
}

// Keeping the three lowest modes (6 states) gives exactly their sum.
TEST(ModelReduction, ModalTruncationKeepsTheLowestModes) {
  const Modes m = MakeModes(2);
  const ReducedModel r = ModalTruncation(m.g, 6);
  ASSERT_EQ(r.system.states(), 6);
  ASSERT_EQ(r.kept.size(), 3u);
  for (const double w : {0.0, 5.0, 10.0, 31.0, 100.0, 1000.0}) {
    const cd s(0.0, w);
    Eigen::MatrixXcd want = Eigen::MatrixXcd::Zero(3, 2);
    for (int i = 0; i < 3; ++i) want += ModeResponse(m, i, s);
    EXPECT_LE((r.system.Response(s) - want).norm(), 1e-9 * want.norm()) << "w " << w;
  }
  // match_dc: the static gain is the full system's.
  ModalTruncationOptions o;
  o.match_dc = true;
  const ReducedModel d = ModalTruncation(m.g, 6, o);
  EXPECT_LE((d.system.Response(0.0) - m.g.Response(0.0)).norm(), 1e-9 * m.g.Response(0.0).norm());
  // Ranking by dominance keeps the largest peaks (here: every mode's peak
  // |c| |b| / (2 zeta w) scaled by w in c, so not simply the lowest modes);
  // the kept modes' sum again.
  o = {};
  o.ranking = ModalRanking::kDominance;
  const ReducedModel p = ModalTruncation(m.g, 4, o);
  ASSERT_EQ(p.kept.size(), 2u);
  std::vector<int> which;
  for (const cd& l : p.kept)
    for (int i = 0; i < 5; ++i)
      if (std::abs(std::abs(l) - m.wn[i]) < 1e-6 * m.wn[i]) which.push_back(i);
  ASSERT_EQ(which.size(), 2u);
  const cd s(0.0, 50.0);
  const Eigen::MatrixXcd want = ModeResponse(m, which[0], s) + ModeResponse(m, which[1], s);
  EXPECT_LE((p.system.Response(s) - want).norm(), 1e-9 * want.norm());
  // A count that splits a pair, and counts outside [1, n].
  EXPECT_THROW(ModalTruncation(m.g, 5), std::invalid_argument);
  EXPECT_THROW(ModalTruncation(m.g, 0), std::invalid_argument);
  EXPECT_THROW(ModalTruncation(m.g, 11), std::invalid_argument);
}

// Hankel singular values = sqrt(eig(P Q)); the reduced error stays within
// 2 sum of the removed ones on a fine grid; keeping every state reproduces G.
TEST(ModelReduction, BalancedTruncationMeetsItsBound) {
  const Modes m = MakeModes(3);
  const ReducedModel r = BalancedTruncation(m.g, 4);
  ASSERT_EQ(r.hankel.size(), 10u);
  const Eigen::MatrixXd P = SolveLyapunov(m.g.A, m.g.B * m.g.B.transpose());
  const Eigen::MatrixXd Q = SolveLyapunov(m.g.A.transpose(), m.g.C.transpose() * m.g.C);
  const GeneralEigenResult pq = GeneralEigen(P * Q, false);
  std::vector<double> ref;
  for (long i = 0; i < pq.values.size(); ++i)
    ref.push_back(std::sqrt(std::abs(pq.values(i).real())));
  std::sort(ref.rbegin(), ref.rend());
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(r.hankel[i], ref[i], 1e-7 * ref[0]) << i;
  double tail = 0.0;
  for (int i = 4; i < 10; ++i) tail += r.hankel[i];
  EXPECT_NEAR(r.error_bound, 2 * tail, 1e-12 * tail);
  double worst = 0.0;
  for (int k = 0; k <= 4000; ++k) {
    const double w = std::pow(10.0, -1.0 + 5.0 * k / 4000.0);
    const Eigen::MatrixXcd e = m.g.Response(cd(0, w)) - r.system.Response(cd(0, w));
    worst = std::max(worst, Eigen::JacobiSVD<Eigen::MatrixXcd>(e).singularValues()(0));
  }
  EXPECT_LE(worst, r.error_bound);
  EXPECT_GE(worst, 0.5 * r.hankel[4]);  // and not far below sigma_{r+1} (the lower bound)
  const ReducedModel all = BalancedTruncation(m.g, 10);
  EXPECT_LE((all.system.Response(cd(0, 20)) - m.g.Response(cd(0, 20))).norm(),
            1e-8 * m.g.Response(cd(0, 20)).norm());
  StateSpace unstable = m.g;
  unstable.A(0, 0) += 1e4;
  EXPECT_THROW(BalancedTruncation(unstable, 4), std::invalid_argument);
}

TEST(ModelReduction, MaxSingularValueIsTheLargestOfGHG) {
  const Modes m = MakeModes(4);
  const std::vector<double> w = {1.0, 10.0, 29.0, 300.0};
  const std::vector<double> s = MaxSingularValues(m.g, w);
  for (size_t i = 0; i < w.size(); ++i) {
    const Eigen::MatrixXcd h = m.g.Response(cd(0, w[i]));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> e(h.adjoint() * h);
    EXPECT_NEAR(s[i], std::sqrt(e.eigenvalues().maxCoeff()), 1e-10 * s[i]) << w[i];
  }
}

}  // namespace
}  // namespace ambsynth
