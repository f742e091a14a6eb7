// The digital controller in the loop (analysis/closed_loop_modal.h, sampled
// data; system/closed_loop.h, frequency responses).
//
// Exact z-domain characteristic polynomial of the analytic rig (testutil/
// amb_rig.h: a mass on one bearing, coil current loop with back-EMF, sensor
// with bandwidth, P + D), per axis, written out by hand:
//   plant (command u -> sensor y)  P(s) = N(s) / D(s),
//     N = Ki Kpa ga Gs ws (L s + R),
//     D = (s + ws) [(m s^2 - Ks)(L s + R)(L s + Kpa) + Ki Kb L s^2];
//   zero-order hold, the command applied tau = d T + tau' after the sample
//   (0 <= tau' < T); with the step response s(t) = P0 + sum r_i e^{p_i t}
//   (P0 = P(0), r_i the residues of P(s)/s at the roots p_i of D), the pulse
//   response sampled at nT is s(nT - tau') - s((n-1)T - tau'), so
//     P_d(z) = z^-d [P0 / z + (z - 1) / z sum_i r_i e^{p_i (T - tau')} / (z - e^{p_i T})];
//   controller: Tustin, prewarped per block at its corner,
//     s -> c (z - 1)/(z + 1), c = w_b / tan(w_b T / 2), w_b = 1 / tau_b:
//     C_d = -(Kp (z + 1) / a_p + Kd c_d (z^2 - 1) / a_d^2),
//     a_b = (tau_b c_b + 1) z + (1 - tau_b c_b);
//   loop: u = C_d y, y = P_d u, so 1 - P_d C_d = 0, i.e.
//     F(z) = z^{d+1} prod(z - e^{p_i T}) a_p a_d^2 - numP(z) numC(z) = 0,
//   degree 9 (5 plant, 1 delay line, 3 controller states) for d = 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/control/blocks.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "testutil/amb_rig.h"
#include "testutil/poly.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
using ::ambsynth::testing::Add;
using ::ambsynth::testing::Eval;
using ::ambsynth::testing::EvalDerivative;
using ::ambsynth::testing::MakeRig;
using ::ambsynth::testing::Mul;
using ::ambsynth::testing::Poly;
using ::ambsynth::testing::Rig;
using ::ambsynth::testing::RigModel;
using ::ambsynth::testing::Roots;
using ::ambsynth::testing::Scale;

constexpr double kSampleRate = 10e3;  // Hz; Nyquist 5 kHz, above the rig's 1.45 kHz corner

Rig DigitalRig(double computation_delay, double amplifier_delay) {
  Rig r = MakeRig();
  for (auto& c : r.def.controllers) {
    c.digital.sample_rate_hz = kSampleRate;
    c.digital.computation_delay = computation_delay;
  }
  r.def.bearings[0].amplifier.delay = amplifier_delay;
  return r;
}

// Roots of F(z) (header) for the rig with total delay tau.
std::vector<cd> ZDomainRoots(const Rig& r, double tau) {
  const double T = 1.0 / kSampleRate;
  const int d = static_cast<int>(std::floor(tau / T + 1e-12));
  const double tf = tau - d * T;
  const Poly den =
      Add(Mul(Mul({-r.Ks, 0.0, r.m}, {r.R, r.L}), {r.Kpa, r.L}), {0.0, 0.0, r.Ki * r.Kb * r.L});
  const Poly D = Mul({r.ws, 1.0}, den);
  const Poly N = Scale({r.R, r.L}, r.Ki * r.Kpa * r.ga * r.Gs * r.ws);
  const std::vector<cd> p = Roots(D, 1e4);
  const cd P0 = Eval(N, 0.0) / Eval(D, 0.0);
  Poly Q = {1.0}, sum = {0.0};
  for (size_t i = 0; i < p.size(); ++i) Q = Mul(Q, {-std::exp(p[i] * T), 1.0});
  for (size_t i = 0; i < p.size(); ++i) {
    const cd res = Eval(N, p[i]) / (p[i] * EvalDerivative(D, p[i]));
    Poly term = {res * std::exp(p[i] * (T - tf))};
    for (size_t j = 0; j < p.size(); ++j)
      if (j != i) term = Mul(term, {-std::exp(p[j] * T), 1.0});
    sum = Add(sum, term);
  }
  const Poly numP = Add(Scale(Q, P0), Mul({-1.0, 1.0}, sum));
  Poly denP = Q;
  for (int k = 0; k <= d; ++k) denP = Mul(denP, {0.0, 1.0});
  const auto block = [T](double tau_b) {
    const double w = 1.0 / tau_b, c = w / std::tan(w * T / 2.0);
    return std::make_pair(c, Poly{1.0 - tau_b * c, tau_b * c + 1.0});
  };
  const auto [cp, ap] = block(r.ctrl.tau_p);
  const auto [cdd, ad] = block(r.ctrl.tau_d);
  const Poly numC = Scale(Add(Scale(Mul({1.0, 1.0}, Mul(ad, ad)), r.ctrl.kp),
                              Scale(Mul({-1.0, 0.0, 1.0}, ap), r.ctrl.kd * cdd)),
                          -1.0);
  const Poly denC = Mul(ap, Mul(ad, ad));
  const Poly F = Add(Mul(denP, denC), Scale(Mul(numP, numC), -1.0));
  return Roots(F, 1.0);
}

std::vector<cd> ToolEigenvalues(const Rig& r, bool delay_model, double* T = nullptr) {
  const RotorModel model(RigModel(r));
  ClosedLoopModalOptions o;
  o.delay_model = delay_model;
  const ClosedLoopModalSolver solver(model, r.def, model.K(), o);
  EXPECT_TRUE(solver.ok()) << solver.message();
  const AnalysedLoop an = solver.Analysed(0.0);
  if (T) *T = an.T;
  const GeneralEigenResult e = GeneralEigen(an.A, false);
  return std::vector<cd>(e.values.data(), e.values.data() + e.values.size());
}

// Every root twice (x and y), matched greedily.
void ExpectSameRoots(const std::vector<cd>& roots, const std::vector<cd>& eig, double rtol) {
  ASSERT_EQ(eig.size(), 2 * roots.size());
  std::vector<bool> used(eig.size(), false);
  for (const cd& root : roots)
    for (int copy = 0; copy < 2; ++copy) {
      size_t best = eig.size();
      double bd = 1e300;
      for (size_t k = 0; k < eig.size(); ++k)
        if (!used[k] && std::abs(eig[k] - root) < bd) {
          bd = std::abs(eig[k] - root);
          best = k;
        }
      ASSERT_LT(best, eig.size());
      used[best] = true;
      EXPECT_LT(bd, rtol * std::max(std::abs(root), 1e-3)) << "root " << root;
    }
}

TEST(SampledData, PolesAreTheRootsOfTheExactZDomainPolynomial) {
  const double T = 1.0 / kSampleRate;
  // A fractional computation delay (d = 0), and a delay of 1.5 samples shared
  // with the amplifier (d = 1, tau' = T / 2).
  for (const auto& [tc, ta] : {std::pair{0.3 * T, 0.0}, std::pair{1.3 * T, 0.2 * T}}) {
    const Rig r = DigitalRig(tc, ta);
    double Ts = 0.0;
    const std::vector<cd> eig = ToolEigenvalues(r, false, &Ts);
    EXPECT_DOUBLE_EQ(Ts, T);
    const std::vector<cd> roots = ZDomainRoots(r, tc + ta);
    ASSERT_EQ(roots.size(), tc + ta < T ? 9u : 10u);
    ExpectSameRoots(roots, eig, 1e-9);
    for (const cd& z : eig) EXPECT_LT(std::abs(z), 1.0) << z;  // the rig is stable
  }
}

// The verdict's s-plane eigenvalues (ln z / T) of the rig's dominant modes
// against the continuous delay model (system/closed_loop.h): the analog
// prototype with a Pade delay of T/2 + tau_c. The delay model neglects
// Tustin's warping, a relative frequency error up to (w_b T)^2 / 12 for the
// blocks prewarped at their corners w_b (6250 and 9091 rad/s here: up to 7 %),
// and the hold's sinc, O((w T)^2): the bound asserted is their sum.
TEST(SampledData, DelayModelApproximatesTheDominantModes) {
  const Rig r = DigitalRig(0.5 / kSampleRate, 0.0);
  double T = 0.0;
  const std::vector<cd> z = ToolEigenvalues(r, false, &T);
  const std::vector<cd> s = ToolEigenvalues(r, true);
  std::vector<cd> dominant;
  for (const cd& v : z) {
    const cd l(std::log(std::abs(v)) / T, std::arg(v) / T);
    if (l.imag() > 0 && std::abs(l) * T < 0.2) dominant.push_back(l);
  }
  ASSERT_FALSE(dominant.empty());
  for (const cd& l : dominant) {
    double best = 1e300;
    for (const cd& m : s) best = std::min(best, std::abs(m - l));
    const double wt = std::abs(l) * T, wb = T / r.ctrl.tau_d;  // the highest corner
    EXPECT_LT(best / std::abs(l), wb * wb / 12.0 + wt * wt) << l;
  }
}

// A computation delay of one sample shifts the loop gain's phase at the
// crossover by exactly w T (the frequency responses use e^{-j w tau} exactly),
// and the delay model's Pade approximant reproduces the shift to its own
// accuracy (order 4: a phase error below 1e-8 rad at w tau < 0.3).
TEST(SampledData, OneSampleOfDelayShiftsThePhaseAtCrossoverByOmegaT) {
  const double T = 1.0 / kSampleRate;
  const Rig r0 = DigitalRig(0.0, 0.0), r1 = DigitalRig(T, 0.0);
  std::vector<double> w;
  for (int i = 0; i < 2000; ++i) w.push_back(2 * kPi * std::pow(10.0, 1.0 + 2.5 * i / 1999.0));
  const std::vector<AxisResponse> s0 = Sensitivity(r0.def, 0.0, w);
  // Crossover |L| = 1 of the undelayed loop, by bisection between grid points.
  const auto L = [&](const Rig& rig, double wk) {
    const cd s = Sensitivity(rig.def, 0.0, {wk})[0].value[0];
    return 1.0 / s - 1.0;
  };
  double lo = 0.0, hi = 0.0;
  for (size_t k = 0; k + 1 < w.size(); ++k) {
    const double a = std::abs(1.0 / s0[0].value[k] - 1.0) - 1.0;
    const double b = std::abs(1.0 / s0[0].value[k + 1] - 1.0) - 1.0;
    if (a > 0 && b <= 0) {
      lo = w[k];
      hi = w[k + 1];
      break;
    }
  }
  ASSERT_GT(hi, 0.0);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::abs(L(r0, mid)) > 1.0 ? lo : hi) = mid;
  }
  const double wc = 0.5 * (lo + hi);
  const cd ratio = L(r1, wc) / L(r0, wc);
  EXPECT_NEAR(std::abs(ratio), 1.0, 1e-9);
  EXPECT_NEAR(std::arg(ratio), -wc * T, 1e-9);
  // The delay model's controllers with and without the extra sample.
  const cd j(0.0, wc);
  const cd dm = ControllerTf(DelayModelController(r1.def.controllers[0]), 0.0, j) /
                ControllerTf(DelayModelController(r0.def.controllers[0]), 0.0, j);
  EXPECT_NEAR(std::abs(dm), 1.0, 1e-12);  // Pade approximants are all-pass
  EXPECT_NEAR(std::arg(dm), -wc * T, 1e-8);
}

// A tracking notch that moves above the Nyquist frequency is reported.
TEST(SampledData, NotchAboveNyquistWarns) {
  ::ambsynth::testing::TempDir dir;
  const std::string study = dir.Write(
      "study.yaml", "include: " + ::ambsynth::testing::SourcePath("tests/study/data/amb_rig.yaml") +
                        "\ncontrollers:\n  - {kp: 3, kd: 0.004 s, tau_p: 0.16 ms, tau_d: 0.11 ms,\n"
                        "     digital: {sample_rate: 5 kHz},\n"
                        "     notches: [{name: 10X, harmonic: 10, q: 10, on_from: 1000 rpm}]}\n"
                        "analyses:\n  closed_loop: {speeds: [2000 rpm, 12000 rpm]}\n");
  const auto r = ::ambsynth::testing::RunCli("run " + study + " --out " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 10X at 12,000 rpm is 2 kHz, below Nyquist (2.5 kHz); at the top speed of
  // the study it is what NyquistWarnings checks: 12,000 rpm.
  EXPECT_EQ(r.err.find("Nyquist"), std::string::npos) << r.err;
  const std::string study2 = dir.Write("study2.yaml", ::ambsynth::testing::ReadText(study) + "");
  const auto r2 = ::ambsynth::testing::RunCli("run " + study2 + " --out " + dir.File("out2") +
                                              " --set analyses.closed_loop.speeds.1=\"20000 rpm\"");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_NE(r2.err.find("Nyquist"), std::string::npos) << r2.err;  // 3.33 kHz > 2.5 kHz
  EXPECT_NE(r2.err.find("10X"), std::string::npos) << r2.err;
}

}  // namespace
}  // namespace ambsynth
