// Controller blocks, the state-space combinators and the per-axis controller chain.
//
// Provenance of the checked numbers:
//  - the transfer functions of control/blocks.h (the `002` seed's eqs. 29-33,
//    transcription lines L449-498 and L712-716), evaluated by
//    the *Tf functions and by hand in the tests: realisations must agree with
//    the formulas to rounding (rtol 1e-10 per block, 1e-8 for the full chain of
//    21 states, 1e-12 for Series/Parallel against products/sums);
//  - closed forms worked out by hand and stated next to each check: the notch's
//    -3 dB edges w0 (sqrt(1 + 1/(4Q^2)) +- 1/(2Q)) (roots of |w^2 - w0^2| = w w0 / Q),
//    the lead's maximum phase asin((g - 1) / (g + 1)) at sqrt(z0 p0), the
//    Butterworth magnitude 1 / sqrt(1 + (w / wc)^4), the (n, n) Pade phase error
//    (n!)^2 / ((2n)! (2n + 1)!) (wT)^(2n+1) (the leading term of e^{-x} - R_nn(x));
//  - the `002` seed's flywheel controller: Kp 8, Kd 0.0008, Kint 80, tau_int 50 s
//    (L767-768), fc = 1100 Hz (L556), leads centred at 10000, 6630, 7812 rad/s
//    with gains 18, 4, 6 (L565-566), notches 1X, 10500 rad/s, 6X, 11X, 12X, 13X,
//    7500 rad/s (L559), Q = 10 (L498), 1X on from 8000 rev/min and 7500 rad/s on
//    from 16000 rev/min (L572-573), operating speed 20000 rev/min (L543).
#include "ambsynth/control/blocks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambsynth/control/controller.h"
#include "ambsynth/control/state_space.h"

namespace ambsynth {
namespace {

using Complex = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRpm = 2.0 * kPi / 60.0;  // rad/s per rev/min
const Complex kJ(0.0, 1.0);

/// n frequencies log-spaced over `decades` decades centred (geometrically) on `centre`.
std::vector<double> LogSpace(double centre, double decades, int n) {
  std::vector<double> w(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
    w[static_cast<size_t>(k)] = centre * std::pow(10.0, decades * (k / (n - 1.0) - 0.5));
  return w;
}

::testing::AssertionResult RelNear(Complex a, Complex b, double rtol) {
  const double err = std::abs(a - b);
  if (err <= rtol * std::abs(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " vs " << b << ": relative error " << err / std::abs(b) << " > " << rtol;
}

/// The realisation's Siso(j w) against the formula at 50 log-spaced frequencies over 3 decades
/// around `centre`.
::testing::AssertionResult MatchesFormula(const StateSpace& g,
                                          const std::function<Complex(Complex)>& tf, double centre,
                                          double rtol = 1e-10) {
  if (g.inputs() != 1 || g.outputs() != 1)
    return ::testing::AssertionFailure() << "not SISO: " << g.outputs() << " x " << g.inputs();
  for (double w : LogSpace(centre, 3.0, 50)) {
    const Complex s = kJ * w;
    ::testing::AssertionResult r = RelNear(g.Siso(s), tf(s), rtol);
    if (!r) return r << " at w = " << w << " rad/s";
  }
  return ::testing::AssertionSuccess();
}

/// Runs f, which must throw std::invalid_argument whose message starts with "field:".
template <typename F>
void ExpectFieldError(F&& f, const std::string& field) {
  EXPECT_THROW(f(), std::invalid_argument) << "field " << field;
  try {
    f();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(field + ":", 0), 0u) << "expected '" << field << ":...', got: " << what;
  }
}

// ---- (a) Each block's realisation against its formula, and the formulas by hand -------------

TEST(BlocksTest, ProportionalMatchesFormula) {
  // tau = 1 / (2 pi 1100 Hz), the seed's controller cut-off (L556).
  const double tau = 1.0 / (2.0 * kPi * 1100.0);
  const StateSpace p = ProportionalBlock(8.0, tau);
  EXPECT_EQ(p.states(), 1);
  EXPECT_TRUE(MatchesFormula(
      p, [&](Complex s) { return ProportionalTf(8.0, tau, s); }, 1 / tau));
  // By hand: Kp / (1 + j) at the corner, Kp at DC.
  EXPECT_TRUE(RelNear(ProportionalTf(8.0, tau, kJ / tau), 8.0 / Complex(1.0, 1.0), 1e-15));
  EXPECT_DOUBLE_EQ(ProportionalTf(8.0, tau, 0.0).real(), 8.0);
  // tau = 0: a pure gain without states.
  const StateSpace p0 = ProportionalBlock(8.0, 0.0);
  EXPECT_EQ(p0.states(), 0);
  EXPECT_TRUE(MatchesFormula(
      p0, [](Complex s) { return ProportionalTf(8.0, 0.0, s); }, 1e3));
  EXPECT_EQ(ProportionalTf(8.0, 0.0, kJ * 1e6), Complex(8.0, 0.0));
}

TEST(BlocksTest, DerivativeMatchesFormula) {
  const double tau = 1.0 / (2.0 * kPi * 1100.0);
  const StateSpace d = DerivativeBlock(8e-4, tau);
  EXPECT_EQ(d.states(), 2);
  EXPECT_TRUE(MatchesFormula(
      d, [&](Complex s) { return DerivativeTf(8e-4, tau, s); }, 1 / tau));
  // By hand: at w = 1/tau, Kd (j / tau) / (1 + j)^2 = Kd (j / tau) / (2 j) = Kd / (2 tau).
  EXPECT_TRUE(RelNear(DerivativeTf(8e-4, tau, kJ / tau), 8e-4 / (2.0 * tau), 1e-15));
  // Low frequency: Kd s.
  EXPECT_TRUE(RelNear(DerivativeTf(8e-4, tau, kJ * 1e-3), 8e-4 * kJ * 1e-3, 1e-6));
}

TEST(BlocksTest, IntegratorMatchesFormula) {
  // Kint 80, tau_int 50 s (the seed, L767-768).
  const StateSpace i = IntegratorBlock(80.0, 50.0);
  EXPECT_EQ(i.states(), 1);
  EXPECT_TRUE(MatchesFormula(
      i, [](Complex s) { return IntegratorTf(80.0, 50.0, s); }, 1 / 50.0));
  EXPECT_DOUBLE_EQ(IntegratorTf(80.0, 50.0, 0.0).real(), 80.0);
  EXPECT_TRUE(RelNear(IntegratorTf(80.0, 50.0, kJ / 50.0), 80.0 / Complex(1.0, 1.0), 1e-15));
}

TEST(BlocksTest, LeadMatchesFormula) {
  const double kld = 2.5, z0 = -300.0, p0 = -4000.0;
  const StateSpace l = LeadBlock(kld, z0, p0);
  EXPECT_EQ(l.states(), 1);
  EXPECT_TRUE(MatchesFormula(
      l, [&](Complex s) { return LeadTf(kld, z0, p0, s); }, std::sqrt(z0 * p0)));
  // By hand: DC gain Kld z0 / p0, high-frequency gain Kld.
  EXPECT_DOUBLE_EQ(LeadTf(kld, z0, p0, 0.0).real(), kld * z0 / p0);
  EXPECT_NEAR(std::abs(LeadTf(kld, z0, p0, kJ * 1e12)), kld, 1e-8);
}

TEST(BlocksTest, LeadFromCentreMatchesFormula) {
  // The seed's three leads (L565-566).
  for (auto [centre, gain] : {std::pair{10000.0, 18.0}, {6630.0, 4.0}, {7812.0, 6.0}}) {
    SCOPED_TRACE(centre);
    const double r = std::sqrt(gain);
    const StateSpace l = LeadFromCentre(centre, gain);
    EXPECT_EQ(l.states(), 1);
    const auto tf = [&](Complex s) { return LeadTf(gain, -centre / r, -centre * r, s); };
    EXPECT_TRUE(MatchesFormula(l, tf, centre));
    // By hand: unit DC gain, high-frequency gain `gain`, maximum lead asin((g-1)/(g+1)) at the
    // centre (and less on either side of it).
    EXPECT_NEAR(std::abs(tf(0.0)), 1.0, 1e-15);
    EXPECT_NEAR(std::abs(tf(kJ * centre * 1e9)), gain, 1e-9 * gain);
    const double phase = std::arg(tf(kJ * centre));
    EXPECT_NEAR(phase, std::asin((gain - 1) / (gain + 1)), 1e-14);
    EXPECT_LT(std::arg(tf(kJ * centre * 1.01)), phase);
    EXPECT_LT(std::arg(tf(kJ * centre / 1.01)), phase);
    EXPECT_NEAR(l.Siso(0.0).real(), 1.0, 1e-14);
  }
}

TEST(BlocksTest, NotchMatchesFormula) {
  const double w0 = 7500.0, q = 10.0;  // the seed's fixed notch (L559), Q = 10 (L498)
  const StateSpace n = NotchBlock(w0, q);
  EXPECT_EQ(n.states(), 2);
  EXPECT_TRUE(MatchesFormula(
      n, [&](Complex s) { return NotchTf(w0, q, s); }, w0));
  // Scaled realisation: no entry of A exceeds O(w0) (a companion form would hold w0^2).
  EXPECT_LE(n.A.cwiseAbs().maxCoeff(), w0);
  // By hand: exactly zero at w0, unity at DC and far above, -3 dB at the edges.
  EXPECT_EQ(NotchTf(w0, q, kJ * w0), Complex(0.0, 0.0));
  EXPECT_DOUBLE_EQ(NotchTf(w0, q, 0.0).real(), 1.0);
  EXPECT_NEAR(std::abs(NotchTf(w0, q, kJ * w0 * 1e6)), 1.0, 1e-12);
  const double a = std::sqrt(1.0 + 1.0 / (4 * q * q)), b = 1.0 / (2 * q);
  EXPECT_NEAR(std::abs(NotchTf(w0, q, kJ * w0 * (a + b))), 1.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(std::abs(NotchTf(w0, q, kJ * w0 * (a - b))), 1.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(w0 * (a + b) - w0 * (a - b), w0 / q, 1e-12 * w0);
}

TEST(BlocksTest, LowPassMatchesFormula) {
  const double wc = 2.0 * kPi * 3000.0;
  for (int order : {1, 2}) {
    SCOPED_TRACE(order);
    const StateSpace lp = LowPassBlock(wc, order);
    EXPECT_EQ(lp.states(), order);
    EXPECT_TRUE(MatchesFormula(
        lp, [&](Complex s) { return LowPassTf(wc, order, s); }, wc));
    // By hand: -3 dB at the corner for both; Butterworth 1 / sqrt(1 + (w / wc)^4) at 2 wc.
    EXPECT_NEAR(std::abs(LowPassTf(wc, order, kJ * wc)), 1.0 / std::sqrt(2.0), 1e-15);
    EXPECT_DOUBLE_EQ(LowPassTf(wc, order, 0.0).real(), 1.0);
  }
  EXPECT_NEAR(std::abs(LowPassTf(wc, 2, kJ * 2.0 * wc)), 1.0 / std::sqrt(17.0), 1e-15);
  EXPECT_NEAR(std::arg(LowPassTf(wc, 2, kJ * wc)), -kPi / 2, 1e-15);
  EXPECT_NEAR(std::arg(LowPassTf(wc, 1, kJ * wc)), -kPi / 4, 1e-15);
}

TEST(BlocksTest, PadeMatchesFormula) {
  const double delay = 50e-6;  // 50 us, a typical sampled-controller delay
  for (int order = 1; order <= 8; ++order) {
    SCOPED_TRACE(order);
    const StateSpace p = PadeDelay(delay, order);
    EXPECT_EQ(p.states(), order);
    EXPECT_TRUE(MatchesFormula(
        p, [&](Complex s) { return PadeTf(delay, order, s); }, 1 / delay));
  }
  // Order 0 and zero delay are a static unit gain.
  EXPECT_EQ(PadeDelay(delay, 0).states(), 0);
  EXPECT_EQ(PadeDelay(0.0, 3).states(), 0);
  EXPECT_EQ(PadeDelay(0.0, 3).Siso(kJ * 1e4), Complex(1.0, 0.0));
  EXPECT_EQ(PadeTf(delay, 0, kJ * 1e4), Complex(1.0, 0.0));
}

TEST(BlocksTest, PadeFormulaByHand) {
  const double delay = 1e-4;
  // Order 2 by hand: c = 1, 1/2, 1/12, so R(x) = (1 - x/2 + x^2/12) / (1 + x/2 + x^2/12).
  for (double w : {300.0, 5000.0, 40000.0}) {
    const Complex x = kJ * w * delay;
    EXPECT_TRUE(RelNear(PadeTf(delay, 2, kJ * w),
                        (1.0 - x / 2.0 + x * x / 12.0) / (1.0 + x / 2.0 + x * x / 12.0), 1e-15));
  }
  // Order 1: the bilinear (1 - sT/2) / (1 + sT/2).
  EXPECT_TRUE(RelNear(PadeTf(delay, 1, kJ * 1e4), (1.0 - kJ * 0.5) / (1.0 + kJ * 0.5), 1e-15));
  for (int n = 1; n <= 4; ++n) {
    SCOPED_TRACE(n);
    // All-pass: |R(j w)| = 1 exactly (numerator = conjugate of the denominator).
    for (double w : LogSpace(1 / delay, 4.0, 9))
      EXPECT_NEAR(std::abs(PadeTf(delay, n, kJ * w)), 1.0, 1e-14);
    // Phase -wT for wT << 1 with error (n!)^2 / ((2n)! (2n+1)!) (wT)^(2n+1) to leading order;
    // at wT = 0.5 the next term changes it by less than 10 % for every n here.
    double nf = 1, n2f = 1;
    for (int i = 1; i <= n; ++i) nf *= i;
    for (int i = 1; i <= 2 * n + 1; ++i) n2f *= i;  // (2n + 1)!
    const double c = nf * nf / (n2f / (2 * n + 1) * n2f);
    const double x = 0.5;
    const double err = std::arg(PadeTf(delay, n, kJ * x / delay)) + x;
    EXPECT_GT(err, 0.0);  // the approximant lags less than the delay
    EXPECT_NEAR(err / (c * std::pow(x, 2 * n + 1)), 1.0, 0.1);
    EXPECT_LT(std::abs(std::arg(PadeTf(delay, n, kJ * 0.01 / delay)) + 0.01), 1e-7);
  }
}

// ---- (b) Notch depth and width follow Q
// ----------------------------------------------------------

// The frequency in [lo, hi] where the monotone |g(j w)| crosses 1/sqrt(2), by bisection.
double Crossing(const std::function<double(double)>& mag, double lo, double hi) {
  const double target = 1.0 / std::sqrt(2.0);
  const bool rising = mag(hi) > mag(lo);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((mag(mid) < target) == rising) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

TEST(BlocksTest, NotchWidthFollowsQ) {
  const double w0 = 10500.0;  // the seed's second fixed notch (L559)
  for (double q : {5.0, 10.0, 30.0}) {
    SCOPED_TRACE(q);
    const StateSpace n = NotchBlock(w0, q);
    const auto formula = [&](double w) { return std::abs(NotchTf(w0, q, kJ * w)); };
    const auto realised = [&](double w) { return std::abs(n.Siso(kJ * w)); };
    for (const auto& mag :
         {std::function<double(double)>(formula), std::function<double(double)>(realised)}) {
      const double lo = Crossing(mag, 1e-3 * w0, w0), hi = Crossing(mag, w0, 1e3 * w0);
      EXPECT_NEAR((hi - lo) / (w0 / q), 1.0, 1e-8);
      EXPECT_LT(mag(w0), 1e-12);
    }
  }
}

// ---- (c)-(e) The controller chain
// ------------------------------------------------------------------

// The seed's PID (L767-768) with the shared time constant 1 / (2 pi 1100 Hz) (L556).
ControllerSpec SeedPid() {
  ControllerSpec c;
  c.kp = 8.0;
  c.kd = 8e-4;
  c.kint = 80.0;
  c.tau_int = 50.0;
  c.tau_p = c.tau_d = 1.0 / (2.0 * kPi * 1100.0);
  return c;
}

NotchSpec Tracking(const std::string& name, double harmonic, double on_from = 0.0) {
  NotchSpec n;
  n.name = name;
  n.tracking = true;
  n.harmonic = harmonic;
  n.q = 10.0;
  n.on_from = on_from;
  return n;
}

NotchSpec Fixed(const std::string& name, double centre, double on_from = 0.0) {
  NotchSpec n;
  n.name = name;
  n.centre = centre;
  n.q = 10.0;
  n.on_from = on_from;
  return n;
}

LeadSpec Lead(double centre, double gain) {
  LeadSpec l;
  l.centre = centre;
  l.gain = gain;
  return l;
}

// The seed's full flywheel chain (L559-573).
ControllerSpec Flywheel002() {
  ControllerSpec c = SeedPid();
  c.leads = {Lead(10000.0, 18.0), Lead(6630.0, 4.0), Lead(7812.0, 6.0)};
  c.notches = {Tracking("1X", 1.0, 8000.0 * kRpm),
               Fixed("10500", 10500.0),
               Tracking("6X", 6.0),
               Tracking("11X", 11.0),
               Tracking("12X", 12.0),
               Tracking("13X", 13.0),
               Fixed("7500", 7500.0, 16000.0 * kRpm)};
  return c;
}

TEST(ControllerTest, TrackingNotchMovesWithSpeed) {
  ControllerSpec bare = SeedPid();
  bare.leads = {Lead(10000.0, 18.0)};
  ControllerSpec notched = bare;
  notched.notches = {Tracking("6X", 6.0)};
  const int bare_states = RealizeController(bare, 1000.0).states();
  EXPECT_EQ(bare_states, 1 + 1 + 2 + 1);  // P, I, D, lead
  for (double omega : {1000.0, 2000.0}) {
    SCOPED_TRACE(omega);
    const StateSpace g = RealizeController(notched, omega);
    EXPECT_EQ(g.states(), bare_states + 2);
    const Complex s = kJ * (6.0 * omega);
    const double ref = std::abs(ControllerTf(bare, omega, s));
    EXPECT_LT(std::abs(ControllerTf(notched, omega, s)), 1e-10 * ref);
    EXPECT_LT(std::abs(g.Siso(s)), 1e-10 * ref);
  }
  // At 2000 rad/s the zero has moved to 12000 rad/s: 6000 rad/s passes almost unattenuated
  // (|N| = 108 / |108 + 7.2 j| = 0.998 by hand, in units of 1e6 rad^2/s^2).
  const Complex s = kJ * 6000.0;
  EXPECT_NEAR(std::abs(ControllerTf(notched, 2000.0, s) / ControllerTf(bare, 2000.0, s)),
              108.0 / std::hypot(108.0, 7.2), 1e-12);
}

TEST(ControllerTest, NotchScheduleFollowsSpeed) {
  ControllerSpec c = SeedPid();
  const int base = RealizeController(c, 0.0).states();
  EXPECT_EQ(base, 4);
  // The seed's 1X-style switch-on at 8000 rev/min = 837.758 rad/s (L572).
  c.notches = {Fixed("7500", 7500.0, 8000.0 * kRpm)};
  EXPECT_NEAR(8000.0 * kRpm, 837.758, 1e-3);
  EXPECT_EQ(RealizeController(c, 7999.0 * kRpm).states(), base);
  EXPECT_EQ(RealizeController(c, 8000.0 * kRpm).states(), base + 2);
  EXPECT_EQ(ControllerTf(c, 8000.0 * kRpm, kJ * 7500.0), Complex(0.0, 0.0));
  EXPECT_NE(ControllerTf(c, 7999.0 * kRpm, kJ * 7500.0), Complex(0.0, 0.0));
  // on_to: off again from 16000 rev/min on.
  c.notches[0].on_to = 16000.0 * kRpm;
  EXPECT_EQ(RealizeController(c, 15999.0 * kRpm).states(), base + 2);
  EXPECT_EQ(RealizeController(c, 16000.0 * kRpm).states(), base);
  EXPECT_FALSE(c.notches[0].OnAt(16000.0 * kRpm, c.min_tracking_frequency));
  // A tracking notch is left out at standstill and below min_tracking_frequency (1 Hz).
  c.notches = {Tracking("1X", 1.0)};
  EXPECT_EQ(RealizeController(c, 0.0).states(), base);
  EXPECT_EQ(RealizeController(c, 0.99 * c.min_tracking_frequency).states(), base);
  EXPECT_EQ(RealizeController(c, c.min_tracking_frequency).states(), base + 2);
  EXPECT_FALSE(c.notches[0].OnAt(0.0, c.min_tracking_frequency));
  // The threshold applies to the centre harmonic * omega, not to omega.
  c.notches = {Tracking("6X", 6.0)};
  EXPECT_EQ(RealizeController(c, 0.5 * c.min_tracking_frequency).states(), base + 2);
}

// Crossing a notch schedule switch (TransferControllerStates) on the seed's
// flywheel chain at 8000 rpm, where its 1X notch switches on (L572), with
// arbitrary states and input: the new states keep every block present on both
// sides; the switched-on notch starts at its equilibrium for its input, so its
// states do not move (x' = 0 on them) and, as its gain at zero frequency is 1,
// the chain's output is the same before and after (bumpless, to rounding);
// switching it off again restores the original states exactly.
TEST(ControllerTest, NotchSwitchCarriesTheStatesBumplessly) {
  const ControllerSpec c = Flywheel002();
  const double below = 7999.0 * kRpm, above = 8000.0 * kRpm;
  const StateSpace g0 = RealizeController(c, below), g1 = RealizeController(c, above);
  ASSERT_EQ(g1.states(), g0.states() + 2);
  const std::vector<ControllerBlock> chain = ControllerChain(c, above);
  Eigen::Index at = 0, notch = -1;
  for (const ControllerBlock& b : chain) {
    if (b.label == "notch.0") notch = at;
    at += b.system.states();
  }
  ASSERT_EQ(at, g1.states());  // the chain's states are the realisation's
  ASSERT_GE(notch, 0);
  const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(g0.states(), -1.0, 2.0);
  const double e = 0.37;
  const Eigen::VectorXd x1 = TransferControllerStates(c, below, above, x0, e);
  ASSERT_EQ(x1.size(), g1.states());
  EXPECT_TRUE(x1.head(notch).isApprox(x0.head(notch)));
  EXPECT_TRUE(x1.tail(g0.states() - notch).isApprox(x0.tail(g0.states() - notch)));
  const Eigen::VectorXd rate = g1.A * x1 + g1.B.col(0) * e;
  EXPECT_LT(rate.segment(notch, 2).norm(), 1e-9 * rate.norm());
  const double y0 = g0.C.row(0).dot(x0) + g0.D(0, 0) * e;
  const double y1 = g1.C.row(0).dot(x1) + g1.D(0, 0) * e;
  EXPECT_NEAR(y1, y0, 1e-12 * std::abs(y0));
  EXPECT_EQ(TransferControllerStates(c, above, below, x1, e), x0);
  EXPECT_THROW(TransferControllerStates(c, below, above, x1, e), std::invalid_argument);
}

TEST(ControllerTest, Flywheel002ChainMatchesFormula) {
  const ControllerSpec c = Flywheel002();
  const double omega = 20000.0 * kRpm;  // 2094.395 rad/s, the operating speed (L543)
  EXPECT_NEAR(omega, 2094.395, 1e-3);
  const StateSpace g = RealizeController(c, omega);
  EXPECT_EQ(g.states(), 1 + 1 + 2 + 3 + 2 * 7);  // P, I, D, 3 leads, all 7 notches on
  EXPECT_EQ(g.inputs(), 1);
  EXPECT_EQ(g.outputs(), 1);
  // 50 frequencies over 4 decades (10 rad/s to 100 krad/s) spanning every block.
  for (double w : LogSpace(1000.0, 4.0, 50)) {
    const Complex s = kJ * w;
    EXPECT_TRUE(RelNear(g.Siso(s), ControllerTf(c, omega, s), 1e-8)) << "w = " << w;
  }
  // Each notch centre is a zero of the chain: 1X, 6X, 11X, 12X, 13X and the fixed ones.
  for (double w0 : {omega, 6 * omega, 11 * omega, 12 * omega, 13 * omega, 7500.0, 10500.0})
    EXPECT_LT(std::abs(g.Siso(kJ * w0)), 1e-9) << "w0 = " << w0;
  // Below 8000 rev/min the 1X notch and below 16000 rev/min the 7500 rad/s notch are off.
  EXPECT_EQ(RealizeController(c, 10000.0 * kRpm).states(), g.states() - 2);
  EXPECT_EQ(RealizeController(c, 5000.0 * kRpm).states(), g.states() - 4);
}

TEST(ControllerTest, SignIsNegativeFeedback) {
  // e = -y: at w = 1 rad/s the chain without integrator is u / y = -Kp to within the D term
  // (Kd w = 8e-4) and the leads' phase (sum of (1/|z0| - 1/|p0|) w < 1e-3 rad).
  ControllerSpec c = Flywheel002();
  c.kint = 0.0;
  const double omega = 20000.0 * kRpm;
  const Complex u = RealizeController(c, omega).Siso(kJ * 1.0);
  EXPECT_NEAR(u.real(), -8.0, 1e-3 * 8.0);
  EXPECT_NEAR(ControllerTf(c, omega, kJ * 1.0).real(), -8.0, 1e-3 * 8.0);
  EXPECT_LT(std::abs(u.imag()), 1e-2);
  // With the integrator the DC gain is -(Kp + Kint).
  EXPECT_NEAR(RealizeController(Flywheel002(), omega).Siso(0.0).real(), -88.0, 1e-10);
  // A pure P chain (tau_p = 0) is the static gain -Kp.
  ControllerSpec p;
  p.kp = 3.0;
  const StateSpace gp = RealizeController(p, 0.0);
  EXPECT_EQ(gp.states(), 0);
  EXPECT_EQ(gp.Siso(kJ * 1e3), Complex(-3.0, 0.0));
}

TEST(ControllerTest, LowPassAndDelayCompleteTheChain) {
  ControllerSpec c = SeedPid();
  c.leads = {LeadSpec{-500.0, -5000.0, 2.0, 0.0, 0.0}};  // zero/pole/gain form
  c.lowpass = 2.0 * kPi * 5000.0;
  c.lowpass_order = 2;
  c.delay = 30e-6;
  c.delay_order = 3;
  const StateSpace g = RealizeController(c, 0.0);
  EXPECT_EQ(g.states(), 4 + 1 + 2 + 3);
  for (double w : LogSpace(3000.0, 4.0, 50)) {
    const Complex s = kJ * w;
    EXPECT_TRUE(RelNear(g.Siso(s), ControllerTf(c, 0.0, s), 1e-9)) << "w = " << w;
  }
}

// ---- (f) Series and Parallel
// ---------------------------------------------------------------------

StateSpace MakeSystem(int n, int m, int p, double seed) {
  // Deterministic, stable (diagonally dominant A) test systems.
  StateSpace g;
  g.A.resize(n, n);
  g.B.resize(n, m);
  g.C.resize(p, n);
  g.D.resize(p, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g.A(i, j) = (i == j) ? -(1.0 + i) * seed : std::sin(seed + i - j);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) g.B(i, j) = std::cos(seed * (i + 1) + j);
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < n; ++j) g.C(i, j) = std::sin(2 * seed + i + 3 * j);
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < m; ++j) g.D(i, j) = 0.1 * (i + 1) - 0.2 * j;
  return g;
}

::testing::AssertionResult MatrixRelNear(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b,
                                         double rtol) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure()
           << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  const double err = (a - b).cwiseAbs().maxCoeff(), ref = b.cwiseAbs().maxCoeff();
  if (err <= rtol * ref) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "relative error " << err / ref << " > " << rtol;
}

TEST(StateSpaceTest, SeriesIsTheProduct) {
  const StateSpace first = MakeSystem(2, 1, 2, 1.3), second = MakeSystem(3, 2, 1, 2.1);
  const StateSpace g = Series(first, second);
  EXPECT_EQ(g.states(), 5);
  EXPECT_EQ(g.inputs(), 1);
  EXPECT_EQ(g.outputs(), 1);
  for (Complex s : {Complex(0.0, 0.3), Complex(0.0, 2.0), Complex(-0.5, 7.0), Complex(1.0, 0.0)})
    EXPECT_TRUE(MatrixRelNear(g.Response(s), second.Response(s) * first.Response(s), 1e-12)) << s;
  // The other order (MIMO: 2 x 2).
  const StateSpace h = Series(second, first);
  EXPECT_EQ(h.inputs(), 2);
  EXPECT_EQ(h.outputs(), 2);
  EXPECT_TRUE(MatrixRelNear(h.Response(kJ), first.Response(kJ) * second.Response(kJ), 1e-12));
  // With static gains (0 states) on either side.
  const StateSpace k = Series(StaticGain(-2.0), NotchBlock(100.0, 3.0));
  EXPECT_EQ(k.states(), 2);
  EXPECT_TRUE(RelNear(k.Siso(kJ * 80.0), -2.0 * NotchTf(100.0, 3.0, kJ * 80.0), 1e-12));
  EXPECT_EQ(Series(StaticGain(2.0), StaticGain(-4.0)).Siso(kJ), Complex(-8.0, 0.0));
  EXPECT_THROW(Series(first, first), std::invalid_argument);  // 2 outputs into 1 input
}

TEST(StateSpaceTest, ParallelIsTheSum) {
  const StateSpace a = MakeSystem(2, 2, 3, 0.7), b = MakeSystem(4, 2, 3, 1.9);
  const StateSpace g = Parallel(a, b);
  EXPECT_EQ(g.states(), 6);
  for (Complex s : {Complex(0.0, 0.3), Complex(0.0, 2.0), Complex(-0.5, 7.0), Complex(1.0, 0.0)})
    EXPECT_TRUE(MatrixRelNear(g.Response(s), a.Response(s) + b.Response(s), 1e-12)) << s;
  const StateSpace k = Parallel(StaticGain(1.5), LeadBlock(2.0, -10.0, -100.0));
  EXPECT_TRUE(RelNear(k.Siso(kJ * 30.0), 1.5 + LeadTf(2.0, -10.0, -100.0, kJ * 30.0), 1e-12));
  EXPECT_THROW(Parallel(a, MakeSystem(2, 1, 3, 0.7)), std::invalid_argument);
  EXPECT_THROW(Parallel(a, MakeSystem(2, 2, 1, 0.7)), std::invalid_argument);
}

TEST(StateSpaceTest, ResponseOfStaticGainIsD) {
  const StateSpace k = StaticGain(4.5);
  EXPECT_EQ(k.states(), 0);
  EXPECT_EQ(k.inputs(), 1);
  EXPECT_EQ(k.outputs(), 1);
  EXPECT_EQ(k.Siso(kJ * 123.0), Complex(4.5, 0.0));
  // A first-order lag by hand: 1 / (s + 1) at s = j is (1 - j) / 2.
  EXPECT_TRUE(RelNear(ProportionalBlock(1.0, 1.0).Siso(kJ), Complex(0.5, -0.5), 1e-15));
}

// ---- (g) Invalid parameters
// ----------------------------------------------------------------------

TEST(BlocksTest, InvalidParametersNameTheirField) {
  ExpectFieldError([] { ProportionalBlock(1.0, -1e-3); }, "tau");
  ExpectFieldError([] { ProportionalTf(1.0, -1e-3, 1.0); }, "tau");
  ExpectFieldError([] { DerivativeBlock(1e-3, 0.0); }, "tau");
  ExpectFieldError([] { DerivativeTf(1e-3, -1.0, 1.0); }, "tau");
  ExpectFieldError([] { IntegratorBlock(80.0, 0.0); }, "tau_int");
  ExpectFieldError([] { IntegratorTf(80.0, -50.0, 1.0); }, "tau_int");
  ExpectFieldError([] { LeadBlock(2.0, 100.0, -1000.0); }, "z0");
  ExpectFieldError([] { LeadBlock(2.0, -100.0, 0.0); }, "p0");
  ExpectFieldError([] { LeadBlock(2.0, -100.0, 1000.0); }, "p0");
  ExpectFieldError([] { LeadTf(2.0, -100.0, 1000.0, 1.0); }, "p0");
  ExpectFieldError([] { LeadBlock(0.0, -100.0, -1000.0); }, "kld");
  ExpectFieldError([] { LeadFromCentre(0.0, 4.0); }, "centre");
  ExpectFieldError([] { LeadFromCentre(1000.0, 1.0); }, "gain");
  ExpectFieldError([] { LeadFromCentre(1000.0, 0.5); }, "gain");
  ExpectFieldError([] { NotchBlock(1000.0, 0.0); }, "q");
  ExpectFieldError([] { NotchBlock(1000.0, -10.0); }, "q");
  ExpectFieldError([] { NotchTf(1000.0, 0.0, 1.0); }, "q");
  ExpectFieldError([] { NotchBlock(0.0, 10.0); }, "w0");
  ExpectFieldError([] { NotchBlock(std::nan(""), 10.0); }, "w0");
  ExpectFieldError([] { LowPassBlock(0.0, 1); }, "lowpass");
  ExpectFieldError([] { LowPassBlock(1000.0, 3); }, "lowpass_order");
  ExpectFieldError([] { LowPassTf(1000.0, 0, 1.0); }, "lowpass_order");
  ExpectFieldError([] { PadeDelay(-1e-6, 2); }, "delay");
  ExpectFieldError([] { PadeDelay(1e-6, 9); }, "delay_order");
  ExpectFieldError([] { PadeDelay(1e-6, -1); }, "delay_order");
  ExpectFieldError([] { PadeTf(1e-6, 9, 1.0); }, "delay_order");
  // The documented message for an unstable lead pole.
  try {
    LeadBlock(2.0, -100.0, 1000.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("p0: the lead's pole must lie in the left half-plane", 0),
              0u)
        << e.what();
  }
}

TEST(ControllerTest, CheckControllerRejectsBadSpecs) {
  EXPECT_NO_THROW(CheckController(Flywheel002()));
  const auto expect = [](const std::function<void(ControllerSpec&)>& edit,
                         const std::string& field) {
    ControllerSpec c = Flywheel002();
    edit(c);
    SCOPED_TRACE(field);
    ExpectFieldError([&] { CheckController(c); }, field);
    // RealizeController and ControllerTf check the same, at any speed.
    ExpectFieldError([&] { RealizeController(c, 0.0); }, field);
    ExpectFieldError([&] { ControllerTf(c, 0.0, kJ); }, field);
  };
  expect([](ControllerSpec& c) { c.kp = c.kd = c.kint = 0.0; }, "kp");
  // The spec's own names for the P and D time constants (blocks.h calls both "tau").
  expect([](ControllerSpec& c) { c.tau_p = -1e-4; }, "tau_p");
  expect([](ControllerSpec& c) { c.tau_d = 0.0; }, "tau_d");
  expect([](ControllerSpec& c) { c.tau_int = 0.0; }, "tau_int");
  expect([](ControllerSpec& c) { c.leads[1].gain = 1.0; }, "gain");
  expect([](ControllerSpec& c) { c.leads[2].centre = -7812.0; }, "centre");
  expect([](ControllerSpec& c) { c.leads.push_back(LeadSpec{-100.0, 50.0, 2.0, 0.0, 0.0}); }, "p0");
  expect([](ControllerSpec& c) { c.leads.push_back(LeadSpec{100.0, -50.0, 2.0, 0.0, 0.0}); }, "z0");
  expect(
      [](ControllerSpec& c) {
        c.leads.push_back(LeadSpec{-100.0, -500.0, 0.0, 0.0, 0.0});
      },
      "kld");
  // The 1X notch is off at standstill, but it is validated regardless of speed.
  expect([](ControllerSpec& c) { c.notches[0].q = 0.0; }, "q");
  expect([](ControllerSpec& c) { c.notches[0].harmonic = 0.0; }, "harmonic");
  expect([](ControllerSpec& c) { c.notches[6].q = -10.0; }, "q");
  expect([](ControllerSpec& c) { c.notches[6].centre = 0.0; }, "centre");
  expect([](ControllerSpec& c) { c.notches[6].on_to = 16000.0 * kRpm; }, "on_to");
  expect([](ControllerSpec& c) { c.notches[6].on_to = 10000.0 * kRpm; }, "on_to");
  expect([](ControllerSpec& c) { c.lowpass = -1.0; }, "lowpass");
  expect(
      [](ControllerSpec& c) {
        c.lowpass = 1e4;
        c.lowpass_order = 3;
      },
      "lowpass_order");
  expect([](ControllerSpec& c) { c.delay = -1e-6; }, "delay");
  expect(
      [](ControllerSpec& c) {
        c.delay = 1e-5;
        c.delay_order = 9;
      },
      "delay_order");
  // The message names the offending block.
  ControllerSpec c = Flywheel002();
  c.notches[3].q = 0.0;
  try {
    CheckController(c);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("11X"), std::string::npos) << e.what();
  }
  // on_to above on_from and a lowpass/delay of 0 (none) are fine.
  c = Flywheel002();
  c.notches[6].on_to = 18000.0 * kRpm;
  c.lowpass_order = 7;  // unused without a low-pass
  c.delay_order = 99;   // unused without a delay
  EXPECT_NO_THROW(CheckController(c));
}

}  // namespace
}  // namespace ambsynth
