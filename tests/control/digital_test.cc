// Digital controller chain (control/digital.h), sampled-data factor, and the ZOH discretisation
// with input delay (linalg/sampled.h).
//
// Provenance of the checked numbers:
//  - Tustin's map s = c (z - 1) / (z + 1) worked by hand: for a / (s + a) the discrete pole is
//    (c - a) / (c + a) and G_d(z) = a (z + 1) / ((c + a) z + (a - c)); on the unit circle
//    s = j c tan(w T / 2), so with prewarping at w_p (c = w_p / tan(w_p T / 2)) G_d(e^{j w_p T})
//    = G(j w_p) and a notch's zeros s = +-j w0 map to z = e^{+-j w0 T}; without prewarping
//    (c = 2 / T) they map to the angle 2 atan(w0 T / 2) (frequency warping);
//  - convergence: c tan(w T / 2) = w (1 + (w^2 - w_p^2) T^2 / 12 + O(T^4)), so the digital chain
//    tends to the analog one with error O(T^2) (ratio 4 per halving of T);
//  - the seed's controller, configs/controllers/flywheel_seed002.yaml: Kp 8, Kd 0.0008 s,
//    cut-off 1100 Hz, Kint 80, tau_int 50 s, leads centred at 10000, 6630, 7812 rad/s with
//    gains 18, 4, 6, Q = 10 notches 1X (on from 8000 rpm), 6X, 11X, 12X, 13X, 7500 rad/s (on
//    from 16000 rpm), 10500 rad/s; its lead 1 pole is 10000 sqrt(18) rad/s = 6.75 kHz;
//  - ZOH closed forms (Astrom & Wittenmark, Computer-Controlled Systems, sec. 2.3, by hand):
//    scalar Phi = e^{aT}, int_0^t e^{as} ds b = (e^{at} - 1) b / a; the double integrator
//    e^{At} = [[1, t], [0, 1]], int_0^t e^{As} ds B = [t^2 / 2, t];
//  - the sampled-data factor (1 - e^{-j w T}) / (j w T) e^{-j w tau_c}
//    = e^{-j w (T / 2 + tau_c)} sin(w T / 2) / (w T / 2) (by hand).
#include "ambsynth/control/digital.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ambsynth/control/blocks.h"
#include "ambsynth/control/controller.h"
#include "ambsynth/linalg/sampled.h"

namespace ambsynth {
namespace {

using Complex = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kRpm = kTwoPi / 60.0;  // rad/s per rev/min
const Complex kJ(0.0, 1.0);

::testing::AssertionResult RelNear(Complex a, Complex b, double rtol) {
  const double err = std::abs(a - b);
  if (err <= rtol * std::abs(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " vs " << b << ": relative error " << err / std::abs(b) << " > " << rtol;
}

template <typename F>
void ExpectFieldError(F&& f, const std::string& field, const std::string& contains = "") {
  try {
    f();
    ADD_FAILURE() << "no error, expected '" << field << ": ...'";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(field + ":", 0), 0u) << "expected '" << field << ":...', got: " << what;
    EXPECT_NE(what.find(contains), std::string::npos) << "'" << contains << "' in: " << what;
  }
}

// Zeros of a SISO system with D != 0: the eigenvalues of A - B C / D; here 2 x 2, by hand.
std::pair<Complex, Complex> Zeros2x2(const DiscreteStateSpace& g) {
  EXPECT_EQ(g.states(), 2);
  const Eigen::Matrix2d m = g.A - g.B * g.C / g.D(0, 0);
  const double tr = m.trace(), det = m.determinant();
  const Complex root = std::sqrt(Complex(tr * tr - 4.0 * det, 0.0));
  return {(tr + root) / 2.0, (tr - root) / 2.0};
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

// configs/controllers/flywheel_seed002.yaml, sampled at `rate_hz`.
ControllerSpec Flywheel002(double rate_hz) {
  ControllerSpec c;
  c.kp = 8.0;
  c.kd = 8e-4;
  c.kint = 80.0;
  c.tau_int = 50.0;
  c.tau_p = c.tau_d = 1.0 / (kTwoPi * 1100.0);
  c.leads = {Lead(10000.0, 18.0), Lead(6630.0, 4.0), Lead(7812.0, 6.0)};
  c.notches = {Tracking("1X", 1.0, 8000.0 * kRpm),
               Fixed("10500", 10500.0),
               Tracking("6X", 6.0),
               Tracking("11X", 11.0),
               Tracking("12X", 12.0),
               Tracking("13X", 13.0),
               Fixed("7500", 7500.0, 16000.0 * kRpm)};
  c.digital.sample_rate_hz = rate_hz;
  return c;
}

// A static proportional gain and one notch, digital at `rate_hz`.
ControllerSpec GainAndNotch(double rate_hz, const NotchSpec& n) {
  ControllerSpec c;
  c.kp = 2.0;
  c.notches = {n};
  c.digital.sample_rate_hz = rate_hz;
  return c;
}

bool Contains(const std::vector<std::string>& v, const std::string& a, const std::string& b) {
  for (const auto& s : v)
    if (s.find(a) != std::string::npos && s.find(b) != std::string::npos) return true;
  return false;
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + "\n";
  return out;
}

// ---- Tustin ----------------------------------------------------------------------------------

TEST(TustinTest, FirstOrderLagMatchesClosedForm) {
  const double T = 1.0 / 20000.0, a = kTwoPi * 500.0, c = 2.0 / T;
  const StateSpace g = LowPassBlock(a, 1);  // a / (s + a)
  const DiscreteStateSpace d = Tustin(g, T, 0.0);
  EXPECT_EQ(d.T, T);
  ASSERT_EQ(d.states(), 1);
  // Pole (c - a) / (c + a) (by hand, see the top).
  EXPECT_NEAR(d.A(0, 0), (c - a) / (c + a), 1e-15);
  for (double w : {0.0, 100.0, 3000.0, 20000.0, 60000.0}) {
    const Complex z = std::polar(1.0, w * T);
    EXPECT_TRUE(RelNear(d.Siso(z), a * (z + 1.0) / ((c + a) * z + (a - c)), 1e-13)) << w;
  }
  // Prewarped at its corner: G_d(e^{j a T}) = G(j a) = 1 / (1 + j).
  const DiscreteStateSpace p = Tustin(g, T, a);
  EXPECT_TRUE(RelNear(p.Siso(std::polar(1.0, a * T)), 1.0 / Complex(1.0, 1.0), 1e-13));
  // Unprewarped, the corner is off: the analog frequency seen is c tan(a T / 2) = 1.00206 a,
  // so |G_d(e^{j a T})| = 1 / sqrt(1 + 1.00206^2) = 1 / sqrt(2) - 7.3e-4.
  EXPECT_NEAR(std::abs(d.Siso(std::polar(1.0, a * T))) - std::sqrt(0.5), -7.3e-4, 0.05e-4);
  // Static gains pass through.
  EXPECT_EQ(Tustin(StaticGain(3.0), T, 0.0).D(0, 0), 3.0);
}

TEST(TustinTest, EveryBlockMatchesTheMappedFormula) {
  // G_d(z) = G(c (z - 1) / (z + 1)) for each realisation of control/blocks.h, prewarped or not.
  const double T = 1.0 / 20000.0;
  const double tau = 1.0 / (kTwoPi * 1100.0);
  struct B {
    StateSpace g;
    std::function<Complex(Complex)> tf;
    double w;
  };
  const std::vector<B> blocks = {
      {ProportionalBlock(8.0, tau), [&](Complex s) { return ProportionalTf(8.0, tau, s); },
       1 / tau},
      {DerivativeBlock(8e-4, tau), [&](Complex s) { return DerivativeTf(8e-4, tau, s); }, 1 / tau},
      {IntegratorBlock(80.0, 50.0), [](Complex s) { return IntegratorTf(80.0, 50.0, s); }, 0.02},
      {LeadFromCentre(10000.0, 18.0),
       [](Complex s) {
         return LeadTf(18.0, -10000.0 / std::sqrt(18.0), -10000.0 * std::sqrt(18.0), s);
       },
       10000.0},
      {NotchBlock(10500.0, 10.0), [](Complex s) { return NotchTf(10500.0, 10.0, s); }, 10500.0},
      {LowPassBlock(20000.0, 2), [](Complex s) { return LowPassTf(20000.0, 2, s); }, 20000.0}};
  for (size_t i = 0; i < blocks.size(); ++i) {
    for (bool prewarp : {false, true}) {
      const double wp = prewarp ? blocks[i].w : 0.0;
      const double c = prewarp ? wp / std::tan(wp * T / 2) : 2.0 / T;
      const DiscreteStateSpace d = Tustin(blocks[i].g, T, wp);
      for (int k = 1; k < 40; ++k) {
        const Complex z = std::polar(1.0, kPi * k / 40.0);
        EXPECT_TRUE(RelNear(d.Siso(z), blocks[i].tf(c * (z - 1.0) / (z + 1.0)), 1e-12))
            << "block " << i << " prewarp " << prewarp << " k " << k;
      }
      // Exact at the prewarping frequency (the notch's zero there: PrewarpedNotchKeepsItsCentre).
      // Near z = 1 (the integrator's 0.02 rad/s, w T = 1e-6) z - 1 and z - Ad cancel: relative
      // rounding ~ eps / (w T).
      if (prewarp && i != 4) {
        EXPECT_TRUE(RelNear(d.Siso(std::polar(1.0, wp * T)), blocks[i].tf(kJ * wp),
                            1e-12 + 1e-15 / (wp * T)))
            << "block " << i;
      }
    }
  }
}

TEST(TustinTest, PrewarpedNotchKeepsItsCentre) {
  const double T = 1.0 / 20000.0;
  const double w0 = 0.5 * kPi / T;  // Nyquist / 2 = 5 kHz
  const DiscreteStateSpace n = Tustin(NotchBlock(w0, 10.0), T, w0);
  // The discrete zeros sit on the unit circle at the angle w0 T (1e-9 relative), so the
  // response vanishes there (the numerator's rounding: < 1e-12).
  const auto [z1, z2] = Zeros2x2(n);
  for (Complex z : {z1, z2}) {
    EXPECT_NEAR(std::abs(z), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(std::arg(z)), w0 * T, 1e-9 * w0 * T);
  }
  EXPECT_LT(std::abs(n.Siso(std::polar(1.0, w0 * T))), 1e-12);
  // Without prewarping the zero warps to (2 / T) atan(w0 T / 2) = 40 kHz atan(pi / 4) / (2 pi)
  // = 4238.4 Hz instead of 5000 Hz, and the notch misses its centre: more than 10 % of the gain
  // is left at w0.
  const DiscreteStateSpace u = Tustin(NotchBlock(w0, 10.0), T, 0.0);
  const auto [u1, u2] = Zeros2x2(u);
  EXPECT_NEAR(std::abs(std::arg(u1)), 2.0 * std::atan(w0 * T / 2.0), 1e-9);
  EXPECT_NEAR(std::abs(std::arg(u2)), 2.0 * std::atan(w0 * T / 2.0), 1e-9);
  EXPECT_NEAR(2.0 / T * std::atan(w0 * T / 2.0) / kTwoPi, 4238.4, 0.1);
  EXPECT_GT(std::abs(u.Siso(std::polar(1.0, w0 * T))), 0.1);
}

TEST(TustinTest, PrewarpedTrackingNotchKeepsItsCentreAtSpeed) {
  // 13X at 30000 rpm: centre 13 * 3141.6 rad/s = 6.5 kHz, 0.65 Nyquist at 20 kHz.
  const double omega = 30000.0 * kRpm, w0 = 13.0 * omega;
  const ControllerSpec c = GainAndNotch(20000.0, Tracking("13X", 13.0));
  const DiscreteStateSpace d = DiscretizeController(c, omega);
  const double T = c.digital.SamplePeriod();
  const auto [z1, z2] = Zeros2x2(d);
  for (Complex z : {z1, z2}) {
    EXPECT_NEAR(std::abs(z), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(std::arg(z)), w0 * T, 1e-9 * w0 * T);
  }
  EXPECT_LT(std::abs(d.Siso(std::polar(1.0, w0 * T))), 1e-12 * c.kp);
  EXPECT_LT(std::abs(DiscreteControllerTf(c, omega, std::polar(1.0, w0 * T))), 1e-12 * c.kp);
  // At another speed the zero follows: 13 * 20000 rpm.
  const double w1 = 13.0 * 20000.0 * kRpm;
  EXPECT_LT(std::abs(DiscretizeController(c, 20000.0 * kRpm).Siso(std::polar(1.0, w1 * T))),
            1e-12 * c.kp);
}

TEST(TustinTest, RejectsBadArguments) {
  const StateSpace g = LowPassBlock(1000.0, 1);
  ExpectFieldError([&] { Tustin(g, 0.0, 0.0); }, "T");
  ExpectFieldError([&] { Tustin(g, -1e-4, 0.0); }, "T");
  ExpectFieldError([&] { Tustin(g, 1e-4, -1.0); }, "prewarp_w");
  // At Nyquist pi / T tan(w_p T / 2) blows up.
  ExpectFieldError([&] { Tustin(g, 1e-4, kPi / 1e-4); }, "prewarp_w");
  // A pole at s = c = 2 / T.
  StateSpace unstable = g;
  unstable.A(0, 0) = 2.0 / 1e-4;
  ExpectFieldError([&] { Tustin(unstable, 1e-4, 0.0); }, "g");
}

TEST(DiscreteStateSpaceTest, SeriesAndParallelMultiplyAndAdd) {
  const double T = 1e-4;
  const DiscreteStateSpace a = Tustin(LowPassBlock(2000.0, 2), T, 2000.0);
  const DiscreteStateSpace b = Tustin(LeadFromCentre(5000.0, 4.0), T, 5000.0);
  const Complex z = std::polar(1.0, 0.3);
  EXPECT_TRUE(RelNear(Series(a, b).Siso(z), a.Siso(z) * b.Siso(z), 1e-12));
  EXPECT_TRUE(RelNear(Parallel(a, b).Siso(z), a.Siso(z) + b.Siso(z), 1e-12));
  EXPECT_EQ(Series(a, b).T, T);
  DiscreteStateSpace other = b;
  other.T = 2 * T;
  ExpectFieldError([&] { Series(a, other); }, "T");
  ExpectFieldError([&] { Parallel(a, other); }, "T");
}

// ---- The digital chain -----------------------------------------------------------------------

// Crossing a notch schedule switch in a digital chain
// (TransferDiscreteControllerStates): the seed's flywheel chain at 20 kHz
// across 8000 rpm, where its 1X notch switches on (its other tracking
// notches left out: their discrete realisations move with the speed, which
// would change the output by itself), with arbitrary states and input
// sample. Blocks on both sides keep their states; the switched-on
// notch starts at its equilibrium (x = A x + B v on its states: they do not
// move), and as a Tustin notch keeps the unit gain at zero frequency the
// chain's output is the same before and after (bumpless, to rounding);
// switching off again restores the states exactly.
TEST(DigitalControllerTest, NotchSwitchCarriesTheStatesBumplessly) {
  ControllerSpec c = Flywheel002(20000.0);
  c.notches = {c.notches[0], c.notches[1], c.notches[6]};  // 1X, 10500, 7500
  const double below = 7999.0 * kRpm, above = 8000.0 * kRpm;
  const DiscreteStateSpace g0 = DiscretizeController(c, below), g1 = DiscretizeController(c, above);
  ASSERT_EQ(g1.states(), g0.states() + 2);
  const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(g0.states(), -1.0, 2.0);
  const double e = 0.37;
  const Eigen::VectorXd x1 = TransferDiscreteControllerStates(c, below, above, x0, e);
  ASSERT_EQ(x1.size(), g1.states());
  const double y0 = g0.C.row(0).dot(x0) + g0.D(0, 0) * e;
  const double y1 = g1.C.row(0).dot(x1) + g1.D(0, 0) * e;
  EXPECT_NEAR(y1, y0, 1e-11 * std::abs(y0));
  // The new states: the old ones with two inserted; those two do not move.
  int moved = 0;
  const Eigen::VectorXd next = g1.A * x1 + g1.B.col(0) * e;
  Eigen::Index notch = -1;
  for (Eigen::Index k = 0; k + 2 <= x1.size(); ++k)
    if (x1.head(k).isApprox(x0.head(k)) &&
        x1.tail(x1.size() - k - 2).isApprox(x0.tail(x0.size() - k)) &&
        (k == 0 || x1.head(k) == x0.head(k)))
      notch = k;
  ASSERT_GE(notch, 0);
  for (Eigen::Index k = notch; k < notch + 2; ++k)
    if (std::abs(next(k) - x1(k)) > 1e-9 * (1.0 + std::abs(x1(k)))) ++moved;
  EXPECT_EQ(moved, 0);
  EXPECT_EQ(TransferDiscreteControllerStates(c, above, below, x1, e), x0);
  EXPECT_THROW(TransferDiscreteControllerStates(c, below, above, x1, e), std::invalid_argument);
}

TEST(DigitalControllerTest, Flywheel002StateSpaceMatchesFormulas) {
  for (bool prewarp : {true, false}) {
    SCOPED_TRACE(prewarp);
    ControllerSpec c = Flywheel002(20000.0);
    c.digital.prewarp = prewarp;
    for (double rpm : {0.0, 10000.0, 20000.0}) {
      SCOPED_TRACE(rpm);
      const DiscreteStateSpace d = DiscretizeController(c, rpm * kRpm);
      // Same states as the analog chain (its notches switch with speed the same way).
      EXPECT_EQ(d.states(), RealizeController(c, rpm * kRpm).states());
      if (rpm == 20000.0) {
        EXPECT_EQ(d.states(), 21);  // 1 + 1 + 2 + 3 + 7 * 2
      }
      for (int k = 0; k < 200; ++k) {
        // 0.99 Hz to 0.99 Nyquist (9.9 kHz), log-spaced.
        const double w = kTwoPi * 0.99 * std::pow(10.0, 4.0 * k / 199.0);
        const Complex z = std::polar(1.0, w * d.T);
        EXPECT_TRUE(RelNear(d.Siso(z), DiscreteControllerTf(c, rpm * kRpm, z), 1e-10))
            << w << " rad/s";
      }
    }
  }
}

TEST(DigitalControllerTest, ConvergesToAnalogAtSecondOrder) {
  // 10000 rpm: 1X at 167 Hz and 6X-13X at 1-2.2 kHz on, the 7500 rad/s notch off; 50, 400 and
  // 700 Hz stay clear of every notch centre.
  const double omega = 10000.0 * kRpm;
  for (double f : {50.0, 400.0, 700.0}) {
    SCOPED_TRACE(f);
    const double w = kTwoPi * f;
    const Complex analog = ControllerTf(Flywheel002(20000.0), omega, kJ * w);
    std::vector<double> err;
    for (double rate : {20e3, 40e3, 80e3, 160e3, 320e3}) {
      const ControllerSpec c = Flywheel002(rate);
      err.push_back(std::abs(DiscreteControllerTf(c, omega, std::polar(1.0, w / rate)) - analog) /
                    std::abs(analog));
    }
    // Error ratio per halving of T: 4 (O(T^2)); measured 4.000-4.009 from 40 kHz on, and a
    // relative error of 1.5e-5 (50 Hz) to 7.9e-5 (700 Hz) at 320 kHz.
    for (size_t i = 1; i < err.size(); ++i) EXPECT_NEAR(err[i - 1] / err[i], 4.0, 0.05) << i;
    EXPECT_LT(err.back(), 1e-4);
  }
}

TEST(DigitalControllerTest, SignAndDcGainAreTheAnalogChains) {
  // At z = 1 (DC) every Tustin block keeps its DC gain: C_d(1) = C(0) = -(Kp + Kint) (the
  // derivative has none; leads and notches unit DC gain). The integrator's pole sits at
  // z = 1 - 1e-6 (w T = 0.02 rad/s * 50 us): rounding ~ eps / 1e-6 relative.
  const ControllerSpec c = Flywheel002(20000.0);
  EXPECT_TRUE(RelNear(DiscretizeController(c, 0.0).Siso(1.0), -(8.0 + 80.0), 1e-9));
  EXPECT_TRUE(RelNear(DiscreteControllerTf(c, 0.0, 1.0), -(8.0 + 80.0), 1e-15));
}

TEST(DigitalControllerTest, BlockNearNyquistIsNotPrewarped) {
  // A low-pass at 0.99 Nyquist (4.95 kHz at 10 kHz) cannot be prewarped; it is discretised by
  // the plain bilinear transform (c = 2 / T) and reported.
  ControllerSpec c;
  c.kp = 1.0;
  c.lowpass = 0.99 * kTwoPi * 5000.0;
  c.digital.sample_rate_hz = 10000.0;
  const DiscreteStateSpace d = DiscretizeController(c, 0.0);
  const DiscreteStateSpace plain = Tustin(LowPassBlock(c.lowpass, 1), 1e-4, 0.0);
  const Complex z = std::polar(1.0, 0.7);
  EXPECT_TRUE(RelNear(d.Siso(z), -plain.Siso(z), 1e-13));
  const auto w = NyquistWarnings(c, 0.0);
  EXPECT_TRUE(Contains(w, "low-pass", "could not be prewarped")) << Join(w);
  c.digital.prewarp = false;
  EXPECT_TRUE(NyquistWarnings(c, 0.0).empty()) << Join(NyquistWarnings(c, 0.0));
}

TEST(DigitalControllerTest, AnalogSpecIsUnchanged) {
  ControllerSpec c = Flywheel002(0.0);
  EXPECT_FALSE(c.digital.enabled());
  EXPECT_EQ(c.digital.SamplePeriod(), 0.0);
  EXPECT_NO_THROW(CheckController(c));
  EXPECT_TRUE(NyquistWarnings(c, 1e5).empty());
  EXPECT_EQ(SampledDataFactor(c.digital, 1e4), Complex(1.0, 0.0));
  EXPECT_EQ(AntiAliasFilter(c.digital).states(), 0);
  ExpectFieldError([&] { DiscretizeController(c, 0.0); }, "sample_rate");
  ExpectFieldError([&] { DiscreteControllerTf(c, 0.0, 1.0); }, "sample_rate");
}

TEST(DigitalControllerTest, AntiAliasFilterIsTheLowPassBlock) {
  DigitalSpec d;
  d.sample_rate_hz = 20000.0;
  d.anti_alias_hz = 8000.0;
  d.anti_alias_order = 2;
  const StateSpace f = AntiAliasFilter(d);
  const Complex s = kJ * kTwoPi * 3000.0;
  EXPECT_TRUE(RelNear(f.Siso(s), LowPassTf(kTwoPi * 8000.0, 2, s), 1e-13));
  d.anti_alias_hz = 0.0;
  EXPECT_EQ(AntiAliasFilter(d).states(), 0);
  d.anti_alias_hz = 8000.0;
  d.anti_alias_order = 3;
  ExpectFieldError([&] { AntiAliasFilter(d); }, "anti_alias_order");
}

// ---- Validation ------------------------------------------------------------------------------

TEST(DigitalControllerTest, CheckControllerValidatesDigital) {
  // The seed's lead 1 pole 10000 sqrt(18) rad/s = 6.75 kHz needs at least 13.5 kHz.
  ExpectFieldError([] { CheckController(Flywheel002(3000.0)); }, "sample_rate",
                   "3 kHz is below twice the highest controller corner (lead 1 pole at 6.75 kHz)");
  ExpectFieldError([] { CheckController(Flywheel002(13000.0)); }, "sample_rate", "lead 1 pole");
  EXPECT_NO_THROW(CheckController(Flywheel002(13600.0)));
  ExpectFieldError([] { CheckController(Flywheel002(-1.0)); }, "sample_rate");
  ExpectFieldError([] { CheckController(Flywheel002(std::nan(""))); }, "sample_rate");
  ControllerSpec c = Flywheel002(20000.0);
  c.digital.computation_delay = -25e-6;
  ExpectFieldError([&] { CheckController(c); }, "computation_delay", "must be >= 0 (got");
  c = Flywheel002(20000.0);
  c.digital.computation_delay = 75e-6;  // three samples: allowed
  EXPECT_NO_THROW(CheckController(c));
  c.delay = 50e-6;
  ExpectFieldError([&] { CheckController(c); }, "delay", "not allowed in a digital controller");
  c = Flywheel002(20000.0);
  c.digital.anti_alias_hz = 8000.0;
  c.digital.anti_alias_order = 3;
  ExpectFieldError([&] { CheckController(c); }, "anti_alias_order");
  c.digital.anti_alias_order = 1;
  c.digital.anti_alias_hz = -5.0;
  ExpectFieldError([&] { CheckController(c); }, "anti_alias_hz");
  // The anti-alias corner counts: 9 kHz needs 18 kHz.
  c.digital.anti_alias_hz = 9000.0;
  c.digital.sample_rate_hz = 17000.0;
  ExpectFieldError([&] { CheckController(c); }, "sample_rate", "anti-alias corner at 9 kHz");
  // A fixed notch counts whatever its schedule; tracking notches do not (NyquistWarnings).
  ControllerSpec n = GainAndNotch(10000.0, Fixed("f6k", kTwoPi * 6000.0, 1e9));
  ExpectFieldError([&] { CheckController(n); }, "sample_rate", "notch 'f6k' centre at 6 kHz");
  EXPECT_NO_THROW(CheckController(GainAndNotch(10000.0, Tracking("13X", 13.0))));
}

TEST(NyquistWarningsTest, NamesFixedNotchAboveNyquist) {
  // 10 kHz: Nyquist 5 kHz; a fixed notch at 6 kHz (CheckController rejects it, but the warning
  // still names it).
  const ControllerSpec c = GainAndNotch(10000.0, Fixed("f6k", kTwoPi * 6000.0));
  const auto w = NyquistWarnings(c, 0.0);
  EXPECT_TRUE(Contains(w, "notch 'f6k' centre at 6 kHz", "Nyquist frequency 5 kHz")) << Join(w);
  EXPECT_TRUE(Contains(w, "notch 'f6k'", "could not be prewarped")) << Join(w);
}

TEST(NyquistWarningsTest, NamesTrackingNotchThatCrossesNyquistAtHighSpeed) {
  // 13X crosses 5 kHz at 5000 * 60 / 13 = 23077 rpm.
  const ControllerSpec c = GainAndNotch(10000.0, Tracking("13X", 13.0));
  EXPECT_TRUE(NyquistWarnings(c, 20000.0 * kRpm).empty()) << Join(NyquistWarnings(c, 0.0));
  const auto w = NyquistWarnings(c, 30000.0 * kRpm);
  // 13 * 500 Hz = 6.5 kHz.
  EXPECT_TRUE(
      Contains(w, "notch '13X' centre at 6.5 kHz (at 30000 rev/min)", "Nyquist frequency 5 kHz"))
      << Join(w);
  // Between 0.98 and 1 of Nyquist: not prewarped, reported (13 * 22800 rpm / 60 = 4940 Hz).
  const auto near = NyquistWarnings(c, 22800.0 * kRpm);
  EXPECT_EQ(near.size(), 1u) << Join(near);
  EXPECT_TRUE(Contains(near, "notch '13X'", "could not be prewarped")) << Join(near);
  // The seed's chain at 20 kHz and 20000 rpm: nothing near Nyquist (10 kHz).
  EXPECT_TRUE(NyquistWarnings(Flywheel002(20000.0), 20000.0 * kRpm).empty());
}

// ---- Sampled-data factor ---------------------------------------------------------------------

TEST(SampledDataFactorTest, HoldAndDelayPhaseAndMagnitude) {
  DigitalSpec d;
  d.sample_rate_hz = 20000.0;
  d.computation_delay = 25e-6;
  const double T = 5e-5;
  for (double f : {10.0, 1000.0, 5000.0, 9000.0}) {
    const double w = kTwoPi * f, x = w * T / 2;
    const Complex h = SampledDataFactor(d, w);
    EXPECT_NEAR(std::abs(h), std::sin(x) / x, 1e-14) << f;
    // The phase -w (T / 2 + tau_c), wrapped to (-pi, pi].
    EXPECT_NEAR(std::arg(h * std::polar(1.0, w * (T / 2 + 25e-6))), 0.0, 1e-12) << f;
    // The ZOH form (1 - e^{-j w T}) / (j w T) e^{-j w tau_c}.
    EXPECT_TRUE(RelNear(h, (1.0 - std::exp(-kJ * w * T)) / (kJ * w * T) * std::exp(-kJ * w * 25e-6),
                        1e-12));
  }
  EXPECT_EQ(SampledDataFactor(d, 0.0), Complex(1.0, 0.0));
  // One more sample of computation delay adds exactly -w T of phase, nothing in magnitude.
  DigitalSpec later = d;
  later.computation_delay = d.computation_delay + T;
  for (double f : {100.0, 3000.0}) {
    const double w = kTwoPi * f;
    EXPECT_TRUE(RelNear(SampledDataFactor(later, w) / SampledDataFactor(d, w),
                        std::polar(1.0, -w * T), 1e-14));
  }
}

// ---- ZOH discretisation with input delay -----------------------------------------------------

Eigen::MatrixXd Scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

TEST(ZohTest, ScalarClosedForms) {
  const double a = -3.0, b = 2.0, T = 0.1;
  const ZohDiscretization z = DiscretizeZoh(Scalar(a), Scalar(b), T, 0.0);
  EXPECT_EQ(z.whole_delay, 0);
  EXPECT_NEAR(z.Phi(0, 0), std::exp(a * T), 1e-15);
  EXPECT_NEAR(z.Gamma0(0, 0), (std::exp(a * T) - 1) * b / a, 1e-15);
  EXPECT_EQ(z.Gamma1(0, 0), 0.0);
  // Fractional delay tau' = 0.3 T.
  const double tp = 0.3 * T;
  const ZohDiscretization f = DiscretizeZoh(Scalar(a), Scalar(b), T, tp);
  EXPECT_EQ(f.whole_delay, 0);
  EXPECT_NEAR(f.Phi(0, 0), std::exp(a * T), 1e-15);
  EXPECT_NEAR(f.Gamma0(0, 0), (std::exp(a * (T - tp)) - 1) * b / a, 1e-15);
  EXPECT_NEAR(f.Gamma1(0, 0), std::exp(a * (T - tp)) * (std::exp(a * tp) - 1) * b / a, 1e-15);
  // Gamma0 + Gamma1 is the undelayed Gamma (a constant input is delayed into itself).
  EXPECT_NEAR(f.Gamma0(0, 0) + f.Gamma1(0, 0), z.Gamma0(0, 0), 1e-15);
  // a = 0 (singular): pure integrator, Gamma0 = b (T - tau'), Gamma1 = b tau'.
  const ZohDiscretization i = DiscretizeZoh(Scalar(0.0), Scalar(b), T, tp);
  EXPECT_NEAR(i.Phi(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(i.Gamma0(0, 0), b * (T - tp), 1e-15);
  EXPECT_NEAR(i.Gamma1(0, 0), b * tp, 1e-15);
}

TEST(ZohTest, DoubleIntegratorClosedForms) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double T = 0.02;
  const ZohDiscretization z = DiscretizeZoh(A, B, T, 0.0);
  Eigen::Matrix2d phi;
  phi << 1, T, 0, 1;
  EXPECT_LT((z.Phi - phi).norm(), 1e-15);
  EXPECT_NEAR(z.Gamma0(0, 0), T * T / 2, 1e-17);
  EXPECT_NEAR(z.Gamma0(1, 0), T, 1e-16);
  // tau' = 0.4 T: Gamma0 = [(T - tau')^2 / 2, T - tau'],
  // Gamma1 = e^{A (T - tau')} [tau'^2 / 2, tau'] = [tau'^2 / 2 + (T - tau') tau', tau'].
  const double tp = 0.4 * T, r = T - tp;
  const ZohDiscretization f = DiscretizeZoh(A, B, T, tp);
  EXPECT_LT((f.Phi - phi).norm(), 1e-15);
  EXPECT_NEAR(f.Gamma0(0, 0), r * r / 2, 1e-17);
  EXPECT_NEAR(f.Gamma0(1, 0), r, 1e-16);
  EXPECT_NEAR(f.Gamma1(0, 0), tp * tp / 2 + r * tp, 1e-17);
  EXPECT_NEAR(f.Gamma1(1, 0), tp, 1e-16);
}

TEST(ZohTest, WholeAndFractionalDelay) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, -4, -0.5;
  B << 0, 1;
  const double T = 0.1;
  // 1.5 T = one whole sample plus tau' = 0.5 T: the same Gamma0/Gamma1 as a delay of 0.5 T.
  const ZohDiscretization half = DiscretizeZoh(A, B, T, 0.5 * T);
  const ZohDiscretization one_half = DiscretizeZoh(A, B, T, 1.5 * T);
  EXPECT_EQ(half.whole_delay, 0);
  EXPECT_EQ(one_half.whole_delay, 1);
  EXPECT_LT((one_half.Gamma0 - half.Gamma0).norm(), 1e-14 * half.Gamma0.norm());
  EXPECT_LT((one_half.Gamma1 - half.Gamma1).norm(), 1e-14 * half.Gamma1.norm());
  // Exactly two samples: no fractional part.
  const ZohDiscretization two = DiscretizeZoh(A, B, T, 2 * T);
  EXPECT_EQ(two.whole_delay, 2);
  EXPECT_EQ(two.Gamma1.norm(), 0.0);
  // 0.7 / 0.1 rounds to 6.999...: taken as 7 whole samples, not 6 and a tau' of ~T.
  const ZohDiscretization seven = DiscretizeZoh(A, B, 0.1, 0.7);
  EXPECT_EQ(seven.whole_delay, 7);
  EXPECT_EQ(seven.Gamma1.norm(), 0.0);
  ExpectFieldError([&] { DiscretizeZoh(A, B, T, -1e-3); }, "delay");
  ExpectFieldError([&] { DiscretizeZoh(A, B, 0.0, 0.0); }, "T");
  ExpectFieldError([&] { DiscretizeZoh(A, Eigen::MatrixXd(3, 1), T, 0.0); }, "B");
  ExpectFieldError([&] { DiscretizeZoh(Eigen::MatrixXd(2, 3), B, T, 0.0); }, "A");
}

TEST(ZohTest, RandomStableSystemMatchesRk4) {
  // x' = A x + B u(t - delay), u piecewise constant, delay = 1.3 T (d = 1, tau' = 0.3 T); A with
  // a negative definite symmetric part (stable), entries O(1..10).
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 6, m = 2, steps = 40;
  Eigen::MatrixXd M(n, n), K(n, n), B(n, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      M(i, j) = g(rng);
      K(i, j) = 3.0 * g(rng);
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) B(i, j) = g(rng);
  const Eigen::MatrixXd A =
      -(M * M.transpose() + Eigen::MatrixXd::Identity(n, n)) + (K - K.transpose());
  const double T = 0.05, delay = 1.3 * T, tp = 0.3 * T;
  std::vector<Eigen::VectorXd> u(steps);
  for (auto& v : u) {
    v.resize(m);
    for (int j = 0; j < m; ++j) v(j) = g(rng);
  }
  const auto input = [&](int k) -> Eigen::VectorXd {
    return k >= 0 ? u[static_cast<size_t>(k)] : Eigen::VectorXd::Zero(m);
  };
  const ZohDiscretization z = DiscretizeZoh(A, B, T, delay);
  ASSERT_EQ(z.whole_delay, 1);
  // RK4 over each sample in two pieces on which the delayed input is constant: [kT, kT + tau')
  // sees u[k - 2], [kT + tau', (k + 1) T) sees u[k - 1]; 600 steps per piece (h ||A|| ~ 1e-3,
  // RK4 error ~ (h ||A||)^4 per step).
  const auto rk4 = [&](Eigen::VectorXd x, const Eigen::VectorXd& uk, double span) {
    const int sub = 600;
    const double h = span / sub;
    const Eigen::VectorXd bu = B * uk;
    const auto f = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd { return A * y + bu; };
    for (int i = 0; i < sub; ++i) {
      const Eigen::VectorXd k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2),
                            k4 = f(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
  };
  Eigen::VectorXd xs = Eigen::VectorXd::Zero(n), xd = xs;
  xs(0) = 1.0;
  xd(0) = 1.0;
  double worst = 0.0, scale = 0.0;
  for (int k = 0; k < steps; ++k) {
    xs = rk4(rk4(xs, input(k - 2), tp), input(k - 1), T - tp);
    xd = z.Phi * xd + z.Gamma0 * input(k - 1) + z.Gamma1 * input(k - 2);
    worst = std::max(worst, (xs - xd).norm());
    scale = std::max(scale, xs.norm());
  }
  EXPECT_LT(worst, 1e-9 * scale) << "scale " << scale;
}

TEST(ZohTest, LargeSystemIsAccurate) {
  // 350 states, ||A|| T ~ 10: Phi against e^{A T} from the eigen-decomposition of a
  // block-diagonal A of damped oscillators (closed form per 2 x 2 block, rotated by a random
  // orthogonal Q: A = Q blkdiag Q^T, e^{A T} = Q blkdiag(e^{..}) Q^T).
  const int blocks = 175, n = 2 * blocks;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> wdist(0.1, 9.5), zdist(0.0, 0.05);
  const double T = 1.0;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n), E = Eigen::MatrixXd::Zero(n, n);
  for (int b = 0; b < blocks; ++b) {
    // [[-s, w], [-w, -s]]: e^{.. t} = e^{-s t} [[cos wt, sin wt], [-sin wt, cos wt]].
    const double w = wdist(rng), s = zdist(rng) * w;
    D.block(2 * b, 2 * b, 2, 2) << -s, w, -w, -s;
    const double e = std::exp(-s * T), c = std::cos(w * T), sn = std::sin(w * T);
    E.block(2 * b, 2 * b, 2, 2) << e * c, e * sn, -e * sn, e * c;
  }
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) R(i, j) = g(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(R).householderQ();
  const Eigen::MatrixXd A = Q * D * Q.transpose();
  const Eigen::MatrixXd B = Q.leftCols(3);
  const ZohDiscretization z = DiscretizeZoh(A, B, T, 0.25 * T);
  const Eigen::MatrixXd phi = Q * E * Q.transpose();
  EXPECT_LT((z.Phi - phi).norm(), 1e-12 * phi.norm());  // measured 6e-15
  // Gamma0 + Gamma1 = int_0^T e^{As} ds B = A^-1 (e^{AT} - I) B (A is invertible here).
  const Eigen::MatrixXd gamma = A.partialPivLu().solve((phi - Eigen::MatrixXd::Identity(n, n)) * B);
  EXPECT_LT((z.Gamma0 + z.Gamma1 - gamma).norm(), 1e-12 * gamma.norm());  // 1e-14
  // The input matrix's size does not change that (B is scaled inside the exponential).
  const ZohDiscretization big = DiscretizeZoh(A, 1e6 * B, T, 0.25 * T);
  EXPECT_LT((big.Gamma0 + big.Gamma1 - 1e6 * gamma).norm(), 1e-12 * 1e6 * gamma.norm());
}

}  // namespace
}  // namespace ambsynth
