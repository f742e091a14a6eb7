// Feedback linearisation and sliding mode (control/sliding_mode.h) through
// the actuator's exact inverse (magnetics/actuator.h ControlCurrentFor) on a
// mass held by one axis of the reluctance force law (the seed-000 actuator,
// its nonlinear Force(x, ic)), integrated with classical RK4 (step 1 us):
// against the closed forms of the linear error dynamics and of the sliding
// mode's reaching time, and the chattering of the sign law.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "ambsynth/control/sliding_mode.h"
#include "ambsynth/magnetics/actuator.h"

namespace ambsynth {
namespace {

ActuatorSpec Seed000() {
  ActuatorSpec s;
  s.turns = 350;
  s.gap = 2e-3;
  s.pole_area = 1e-4;
  s.pole_angle = 0.0;
  s.bias_current = 1.5;
  s.winding.resistance = 1.1;
  return s;
}

TEST(NonlinearControl, TheInverseIsExact) {
  const Actuator a(Seed000());
  for (const double x : {-8e-4, -1e-4, 0.0, 3e-4, 9e-4})
    for (const double f : {-3.0, -0.5, 0.0, 0.2, 2.0}) {
      bool sat = true;
      const double ic = a.ControlCurrentFor(x, f, &sat);
      ASSERT_FALSE(sat) << x << " " << f;
      EXPECT_NEAR(a.Force(x, ic), f, 1e-12 * std::max(1.0, std::abs(f))) << x << " " << f;
      EXPECT_LE(std::abs(ic), Seed000().bias_current);
    }
  bool sat = false;
  EXPECT_EQ(a.ControlCurrentFor(0.0, 1e4, &sat), Seed000().bias_current);
  EXPECT_TRUE(sat);
}

// m x'' = F(x, ic(x, x')) + d, RK4 with the control held over each step
// (evaluated at the step's start, as a 1 MHz digital controller would).
struct Trajectory {
  double x, v;
  int switches = 0;
  double reached = -1.0;  // time |s| first fell inside the layer (sliding mode)
};
Trajectory Simulate(const Actuator& a, double m, const std::function<double(double, double)>& law,
                    double x0, double t_end, double d = 0.0,
                    const std::function<bool(double, double)>& inside = nullptr) {
  Trajectory r{x0, 0.0};
  const double h = 1e-6;
  double last = 0.0;
  for (double t = 0.0; t < t_end - 0.5 * h; t += h) {
    const double ic = a.ControlCurrentFor(r.x, law(r.x, r.v));
    if (ic * last < 0) ++r.switches;
    if (ic != 0) last = ic;
    const auto acc = [&](double x) { return (a.Force(x, ic) + d) / m; };
    const double k1x = r.v, k1v = acc(r.x);
    const double k2x = r.v + 0.5 * h * k1v, k2v = acc(r.x + 0.5 * h * k1x);
    const double k3x = r.v + 0.5 * h * k2v, k3v = acc(r.x + 0.5 * h * k2x);
    const double k4x = r.v + h * k3v, k4v = acc(r.x + h * k3x);
    r.x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    r.v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (inside && r.reached < 0 && inside(r.x, r.v)) r.reached = t + h;
  }
  return r;
}

// Linearised: m x'' = -m (kp x + kd x') exactly (the inverse cancels the
// reluctance law within a step's variation of x): x(t) of the damped
// oscillator from x0 at rest (x0 a quarter of the gap: the reluctance law is
// far from linear there), to the held control's error (measured 5.4e-5 of
// x0 at a 1 us hold; bound 1e-4).
TEST(NonlinearControl, FeedbackLinearisationGivesTheLinearResponse) {
  const Actuator a(Seed000());
  const double m = 0.2, w = 2 * 3.14159265358979323846 * 30.0, zeta = 0.3;
  const LinearisedPdLaw law{m, w * w, 2 * zeta * w};
  const double x0 = 5e-4, t = 0.02;
  const Trajectory r = Simulate(
      a, m, [&](double x, double v) { return law.Force(x, v); }, x0, t);
  const double wd = w * std::sqrt(1 - zeta * zeta);
  const double exact =
      x0 * std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
  EXPECT_NEAR(r.x, exact, 1e-4 * x0) << r.x << " vs " << exact;
}

// Sliding mode against a constant disturbance d (|d| / m < eta - eta0):
// the surface is reached within |s(0)| / eta0 and the state then stays
// within phi / lambda of the origin; the sign law (phi = 0) chatters, the
// boundary layer does not.
TEST(NonlinearControl, SlidingModeReachesAndHoldsItsLayer) {
  const Actuator a(Seed000());
  const double m = 0.2, d = 0.3;  // N (1.5 m/s^2)
  SlidingModeLaw law{m, 200.0, 4.0, 2e-4};
  law.Check();
  const double x0 = 5e-4, s0 = law.lambda * x0;
  const double eta0 = law.eta - d / m;  // 2.5 m/s^2
  const auto inside = [&](double x, double v) {
    return std::abs(law.Surface(x, v)) <= law.boundary_layer;
  };
  const Trajectory r = Simulate(
      a, m, [&](double x, double v) { return law.Force(x, v); }, x0, 0.1, d, inside);
  ASSERT_GE(r.reached, 0.0);
  EXPECT_LE(r.reached, s0 / eta0);
  EXPECT_LE(std::abs(law.Surface(r.x, r.v)), law.boundary_layer * 1.0001);
  EXPECT_LE(std::abs(r.x), law.boundary_layer / law.lambda);
  SlidingModeLaw sign = law;
  sign.boundary_layer = 0.0;
  const Trajectory c = Simulate(
      a, m, [&](double x, double v) { return sign.Force(x, v); }, x0, 0.1, d);
  EXPECT_GT(c.switches, 1000);  // chattering at the sampling rate
  EXPECT_LT(r.switches, 10);    // the layer makes the control continuous
  SlidingModeLaw bad = law;
  bad.lambda = 0.0;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace ambsynth
