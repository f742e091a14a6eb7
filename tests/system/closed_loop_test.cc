// Analytic closed loop: a rigid mass on one magnetic bearing (two identical
// axes), with coil current loop (back-EMF included), a first-order sensor and a
// P + D chain with different roll-offs.
//
// Per axis, from the equations in system/closed_loop.h (written out by hand):
//   plant      m s^2 X = Ki I + Ks X
//   current    (L s + R) I = (Kpa + Kia / s)(ga U - I) - Kb s X,  Kia = Kpa R / L
//              => (L s + R)(L s + Kpa) I = Kpa ga (L s + R) U - Kb L s^2 X
//   sensor     Y = Gs ws / (s + ws) X
//   controller U = C(s) Y,  C = -(Kp / (tp s + 1) + Kd s / (td s + 1)^2)
//                             = -Nc / Dc,  Nc = Kp (td s + 1)^2 + Kd s (tp s + 1),
//                                          Dc = (tp s + 1)(td s + 1)^2
// Characteristic polynomial (degree 8 = 2 + 2 + 1 + 3 states):
//   (m s^2 - Ks)(L s + R)(L s + Kpa)(s + ws) Dc + Ki Kpa ga Gs ws (L s + R) Nc
//     + Ki Kb L s^2 (s + ws) Dc = 0
// Sensitivity at the controller input with inject d:  S = 1 / (1 - Hs Gxu C),
//   Hs = Gs ws / (s + ws),  Gxu = Ki Kpa ga (L s + R) / den,
//   den = (m s^2 - Ks)(L s + R)(L s + Kpa) + Ki Kb L s^2.
// The sign test of Ks: with Ks entering as +Ks x (a negative stiffness), the
// loop without control (U = 0) has the real root s = +sqrt(Ks / m)
// (approximately, the current loop aside): checked below.
#include "ambsynth/system/closed_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/control/blocks.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "testutil/amb_rig.h"
#include "testutil/poly.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
using ::ambsynth::testing::Add;
using ::ambsynth::testing::Mul;
using ::ambsynth::testing::Poly;
using ::ambsynth::testing::Roots;
using ::ambsynth::testing::Scale;

using ::ambsynth::testing::MakeRig;
using ::ambsynth::testing::Rig;

Poly CharacteristicPolynomial(const Rig& r) {
  const double tp = r.ctrl.tau_p, td = r.ctrl.tau_d, Kp = r.ctrl.kp, Kd = r.ctrl.kd;
  const Poly mech = {-r.Ks, 0.0, r.m};
  const Poly coil = {r.R, r.L}, loop = {r.Kpa, r.L}, sens = {r.ws, 1.0};
  const Poly td1 = {1.0, td}, tp1 = {1.0, tp};
  const Poly Dc = Mul(tp1, Mul(td1, td1));
  const Poly Nc = Add(Scale(Mul(td1, td1), Kp), Scale(Mul({0.0, 1.0}, tp1), Kd));
  Poly p = Mul(Mul(Mul(Mul(mech, coil), loop), sens), Dc);
  p = Add(p, Scale(Mul(coil, Nc), r.Ki * r.Kpa * r.ga * r.Gs * r.ws));
  p = Add(p, Scale(Mul(Mul({0.0, 0.0, 1.0}, sens), Dc), r.Ki * r.Kb * r.L));
  return p;
}

std::vector<cd> LoopEigenvalues(const ClosedLoopDefinition& def) {
  const Descriptor d = ToDescriptor(AssembleClosedLoop(def, 0.0));
  const SparseStateSpace ss = ToStateSpace(d);
  const GeneralEigenResult e = GeneralEigen(Eigen::MatrixXd(ss.A), false);
  std::vector<cd> v(e.values.data(), e.values.data() + e.values.size());
  return v;
}

TEST(AnalyticClosedLoop, PolesAreRootsOfTheHandPolynomial) {
  const Rig r = MakeRig();
  const std::vector<cd> roots = Roots(CharacteristicPolynomial(r), 1e4);
  ASSERT_EQ(roots.size(), 8u);
  std::vector<cd> eig = LoopEigenvalues(r.def);
  ASSERT_EQ(eig.size(), 16u);  // two identical axes
  // Every root appears twice (x and y); match greedily by distance.
  std::vector<bool> used(eig.size(), false);
  for (const cd& root : roots) {
    for (int copy = 0; copy < 2; ++copy) {
      int best = -1;
      double bd = 1e300;
      for (size_t k = 0; k < eig.size(); ++k)
        if (!used[k] && std::abs(eig[k] - root) < bd) {
          bd = std::abs(eig[k] - root);
          best = static_cast<int>(k);
        }
      ASSERT_GE(best, 0);
      used[best] = true;
      EXPECT_LT(bd, 1e-9 * std::abs(root)) << "root " << root << " eigenvalue " << eig[best];
    }
  }
  // The loop is stable (the rig is designed so), and one pole sits near the
  // coil's electrical pole -R/L (moved slightly by the back-EMF).
  double near_coil = 1e300;
  for (const cd& e : eig) {
    EXPECT_LT(e.real(), 0.0) << e;
    near_coil = std::min(near_coil, std::abs(e - cd(-r.R / r.L, 0.0)));
  }
  EXPECT_LT(near_coil, 0.05 * r.R / r.L);
}

// Sign of Ks: with (almost) no control, the plant m s^2 X = Ki I + Ks X with the
// current loop's back-EMF current I = -Kb L s^2 X / ((L s + R)(L s + Kpa))
// has the real, unstable pole s > 0 of
//   (m s^2 - Ks)(L s + R)(L s + Kpa) + Ki Kb L s^2 = 0,
// near +sqrt(Ks / m). ROSS's time-domain force with the opposite sign would give
// an oscillator near +-j sqrt(Ks / m) instead.
TEST(AnalyticClosedLoop, PositionStiffnessIsDestabilising) {
  Rig r = MakeRig();
  for (auto& c : r.def.controllers) {
    c.kp = 1e-12;
    c.kd = 0.0;
  }
  const Poly open =
      Add(Mul(Mul({-r.Ks, 0.0, r.m}, {r.R, r.L}), {r.Kpa, r.L}), {0.0, 0.0, r.Ki * r.Kb * r.L});
  double unstable = 0.0;
  for (const cd& root : Roots(open, 1e3))
    if (std::abs(root.imag()) < 1e-9 * std::abs(root) && root.real() > 0) unstable = root.real();
  ASSERT_GT(unstable, 0.0);
  EXPECT_NEAR(unstable, std::sqrt(r.Ks / r.m), 0.2 * std::sqrt(r.Ks / r.m));
  const std::vector<cd> eig = LoopEigenvalues(r.def);
  int found = 0;
  for (const cd& e : eig)
    if (std::abs(e - unstable) < 1e-6 * unstable) ++found;
  EXPECT_EQ(found, 2) << "expected the real pole " << unstable << " on both axes";
  for (const cd& e : eig)
    EXPECT_GT(std::abs(e - cd(0.0, std::sqrt(r.Ks / r.m))), 0.1 * std::sqrt(r.Ks / r.m));
}

TEST(AnalyticClosedLoop, SensitivityMatchesClosedForm) {
  const Rig r = MakeRig();
  std::vector<double> w;
  for (int i = 0; i < 4000; ++i)
    w.push_back(2 * 3.14159265358979323846 * std::pow(10.0, 0.5 + 3.5 * i / 3999.0));
  const std::vector<AxisResponse> s = Sensitivity(r.def, 0.0, w);
  ASSERT_EQ(s.size(), 2u);
  double peak_closed = 0.0;
  for (size_t k = 0; k < w.size(); ++k) {
    const cd jw(0.0, w[k]);
    const cd Hs = r.Gs * r.ws / (jw + r.ws);
    const cd den = (r.m * jw * jw - r.Ks) * (r.L * jw + r.R) * (r.L * jw + r.Kpa) +
                   r.Ki * r.Kb * r.L * jw * jw;
    const cd Gxu = r.Ki * r.Kpa * r.ga * (r.L * jw + r.R) / den;
    const cd C =
        -(ProportionalTf(r.ctrl.kp, r.ctrl.tau_p, jw) + DerivativeTf(r.ctrl.kd, r.ctrl.tau_d, jw));
    const cd S = 1.0 / (1.0 - Hs * Gxu * C);
    EXPECT_LT(std::abs(s[0].value[k] - S), 1e-9 * std::abs(S)) << "at " << w[k] << " rad/s";
    peak_closed = std::max(peak_closed, std::abs(S));
  }
  const std::vector<SensitivityPeak> peaks = SensitivityPeaks(s);
  EXPECT_NEAR(peaks[0].peak, peak_closed, 1e-6 * peak_closed);
  EXPECT_NEAR(peaks[1].peak, peak_closed, 1e-6 * peak_closed);
  EXPECT_EQ(peaks[0].zone, IsoZone(peak_closed));
  // ISO 14839-3 zone boundaries (3, 4, 5).
  EXPECT_EQ(IsoZone(2.99), "A");
  EXPECT_EQ(IsoZone(3.0), "B");
  EXPECT_EQ(IsoZone(4.5), "C");
  EXPECT_EQ(IsoZone(5.0), "D");
}

// The optional eddy-current lag (magnetics/actuator.h eddy_current_corner we):
// the force is Ki I we / (s + we), so by hand
//   X / U = Ki we Kpa ga (L s + R) /
//           [(m s^2 - Ks)(s + we)(L s + R)(L s + Kpa) + Ki we Kb L s^2]
// and S = 1 / (1 - Hs (X / U) C) as above.
TEST(AnalyticClosedLoop, EddyCurrentLagMatchesClosedForm) {
  Rig r = MakeRig();
  const double we = 2 * 3.14159265358979323846 * 800.0;
  r.def.bearings[0].actuator.eddy_current_corner = we;
  std::vector<double> w;
  for (int i = 0; i < 200; ++i)
    w.push_back(2 * 3.14159265358979323846 * std::pow(10.0, 0.5 + 3.5 * i / 199.0));
  const std::vector<AxisResponse> s = Sensitivity(r.def, 0.0, w);
  for (size_t k = 0; k < w.size(); ++k) {
    const cd jw(0.0, w[k]);
    const cd Hs = r.Gs * r.ws / (jw + r.ws);
    const cd den = (r.m * jw * jw - r.Ks) * (jw + we) * (r.L * jw + r.R) * (r.L * jw + r.Kpa) +
                   r.Ki * we * r.Kb * r.L * jw * jw;
    const cd Gxu = r.Ki * we * r.Kpa * r.ga * (r.L * jw + r.R) / den;
    const cd C =
        -(ProportionalTf(r.ctrl.kp, r.ctrl.tau_p, jw) + DerivativeTf(r.ctrl.kd, r.ctrl.tau_d, jw));
    const cd S = 1.0 / (1.0 - Hs * Gxu * C);
    EXPECT_LT(std::abs(s[0].value[k] - S), 1e-9 * std::abs(S)) << "at " << w[k] << " rad/s";
  }
  // One state more per axis.
  EXPECT_EQ(AssembleClosedLoop(r.def, 0.0).nw(), AssembleClosedLoop(MakeRig().def, 0.0).nw() + 2);
}

// The descriptor's frequency response equals that of its exported state space
// (E^-1 by a sparse LU) evaluated densely, for the force -> displacement path.
TEST(AnalyticClosedLoop, DescriptorAndStateSpaceAgree) {
  const Rig r = MakeRig();
  const Descriptor d = ToDescriptor(AssembleClosedLoop(r.def, 0.0));
  const SparseStateSpace ss = ToStateSpace(d);
  const int in = FindSignal(d.inputs, "force.n1.x"), out = FindSignal(d.outputs, "node1.x");
  ASSERT_GE(in, 0);
  ASSERT_GE(out, 0);
  const std::vector<double> w = {10.0, 300.0, 2000.0, 9000.0};
  const auto h = FrequencyResponse(d, w, {in}, {out});
  const Eigen::MatrixXd A(ss.A), B(ss.B), C(ss.C);
  for (size_t k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd P =
        cd(0.0, w[k]) * Eigen::MatrixXcd::Identity(A.rows(), A.cols()) - A.cast<cd>();
    const cd g = (C.row(out).cast<cd>() * P.partialPivLu().solve(B.col(in).cast<cd>()))(0, 0);
    EXPECT_LT(std::abs(h[k](0, 0) - g), 1e-10 * std::abs(g));
  }
}

}  // namespace
}  // namespace ambsynth
