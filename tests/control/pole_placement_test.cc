// PID gains by characteristic-polynomial matching (control/pole_placement.h)
// against the eigenvalues (dgeevx) of the closed loop assembled from the
// axis's equations of motion: an independent computation of the same poles.
#include "ambsynth/control/pole_placement.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambsynth/linalg/dense_eigen.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// A 5 kg axis on an actuator of Ki 24 N/A, Ks 1.3e5 N/m (the closed-loop
// tests' rig, tests/testutil/amb_rig.h, in round numbers).
RigidAxisPlant Plant(double corner) {
  RigidAxisPlant p;
  p.mass = 5.0;
  p.ki = 24.0;
  p.ks = 1.3e5;
  p.amplifier_gain = 0.6;
  p.current_corner = corner;
  p.sensor_gain = 8000.0;
  return p;
}

// The closed loop from the equations of motion: states [int x, x, x', i]
// (i only with a current loop), u = -Gs (Kp x + Kd x' + KI int x).
Eigen::VectorXcd ClosedLoopPoles(const RigidAxisPlant& p, const PidPlacement& g) {
  const bool loop = p.current_corner > 0;
  const int n = loop ? 4 : 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  // u = K [int x, x, x'] with K = -Gs [KI, Kp, Kd].
  const Eigen::RowVector3d K = -p.sensor_gain * Eigen::RowVector3d(g.ki, g.kp, g.kd);
  A(0, 1) = 1.0;  // (int x)' = x
  A(1, 2) = 1.0;  // x' = v
  A(2, 1) = p.ks / p.mass;
  if (loop) {
    // m v' = Ks x + Ki i;  i' = wc (ga u - i).
    A(2, 3) = p.ki / p.mass;
    A.block(3, 0, 1, 3) = p.current_corner * p.amplifier_gain * K;
    A(3, 3) = -p.current_corner;
  } else {
    A.block(2, 0, 1, 3) += (p.ki * p.amplifier_gain / p.mass) * K;  // i = ga u
  }
  return GeneralEigen(A, false).values;
}

// Every expected pole has an eigenvalue within `tol` (relative) and the
// counts match.
void ExpectSamePoles(const Eigen::VectorXcd& got, const std::vector<cd>& want, double tol,
                     const std::string& what) {
  ASSERT_EQ(static_cast<size_t>(got.size()), want.size()) << what;
  std::vector<bool> used(want.size(), false);
  for (long i = 0; i < got.size(); ++i) {
    size_t best = want.size();
    for (size_t j = 0; j < want.size(); ++j)
      if (!used[j] &&
          (best == want.size() || std::abs(got(i) - want[j]) < std::abs(got(i) - want[best])))
        best = j;
    used[best] = true;
    EXPECT_LE(std::abs(got(i) - want[best]), tol * std::abs(want[best]))
        << what << ": eigenvalue " << got(i) << " against " << want[best];
  }
}

TEST(PolePlacement, TheSeedFormIsAPairAndARealPole) {
  const double w0 = 2 * kPi * 60.0;
  const DesiredCubic d = DesiredCubic::FromSeedForm(w0, 0.4, 1.5);
  std::vector<cd> want = {cd(-0.4 * w0, w0 * std::sqrt(1 - 0.16)),
                          cd(-0.4 * w0, -w0 * std::sqrt(1 - 0.16)), cd(-1.5 * w0, 0.0)};
  const std::vector<cd> r = d.Roots();
  Eigen::VectorXcd got(3);
  for (int i = 0; i < 3; ++i) got(i) = r[i];
  ExpectSamePoles(got, want, 1e-12, "seed form");
  const DesiredCubic q = DesiredCubic::FromPoles(want);
  EXPECT_NEAR(q.a2, d.a2, 1e-12 * d.a2);
  EXPECT_NEAR(q.a1, d.a1, 1e-12 * d.a1);
  EXPECT_NEAR(q.a0, d.a0, 1e-12 * d.a0);
}

// The gains place the requested poles to 1e-9 on the assembled loop: with an
// ideal current source (a cubic) and with a current loop (a quartic whose
// fourth pole is -(wc - a2)).
TEST(PolePlacement, GainsPlaceTheRequestedPoles) {
  for (const double corner : {0.0, 2 * kPi * 1500.0})
    for (const auto& [f0, zeta, alpha] :
         {std::tuple{40.0, 0.5, 1.0}, std::tuple{120.0, 0.7, 0.3}, std::tuple{25.0, 0.2, 4.0}}) {
      const RigidAxisPlant p = Plant(corner);
      const DesiredCubic d = DesiredCubic::FromSeedForm(2 * kPi * f0, zeta, alpha);
      const PidPlacement g = PlacePidPoles(p, d);
      const std::string what = "corner " + std::to_string(corner) + ", f0 " + std::to_string(f0);
      EXPECT_GT(g.kp, 0.0) << what;
      EXPECT_GT(g.kd, 0.0) << what;
      EXPECT_GT(g.ki, 0.0) << what;
      std::vector<cd> want = d.Roots();
      if (corner > 0) {
        ASSERT_EQ(g.poles.size(), 4u);
        EXPECT_NEAR(g.poles.back().real(), -(corner - d.a2), 1e-9 * corner);
        want.push_back(g.poles.back());
      }
      ExpectSamePoles(ClosedLoopPoles(p, g), want, 1e-9, what);
    }
  // Three real poles, given directly.
  const RigidAxisPlant p = Plant(2 * kPi * 1500.0);
  const std::vector<cd> want = {cd(-300, 0), cd(-500, 0), cd(-900, 0)};
  const PidPlacement g = PlacePidPoles(p, DesiredCubic::FromPoles(want));
  std::vector<cd> all = want;
  all.push_back(g.poles.back());
  ExpectSamePoles(ClosedLoopPoles(p, g), all, 1e-9, "real poles");
}

TEST(PolePlacement, BadRequestsAreRefused) {
  const auto refused = [](auto f, const std::string& words) {
    try {
      f();
      ADD_FAILURE() << "not refused: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused([] { DesiredCubic::FromPoles({cd(-1, 2), cd(-1, -2), cd(0.5, 0)}); }, "left half-plane");
  refused([] { DesiredCubic::FromPoles({cd(-1, 2), cd(-1, 3), cd(-5, 0)}); }, "conjugate pairs");
  refused([] { DesiredCubic::FromPoles({cd(-1, 0), cd(-2, 0)}); }, "places 3 poles");
  refused([] { DesiredCubic::FromSeedForm(100.0, -0.1, 1.0); }, "damping ratio");
  // A cubic with a root on the right (a2 a1 < a0).
  refused([] { PlacePidPoles(Plant(0.0), DesiredCubic{1.0, 1.0, 5.0}); }, "left half-plane");
  // Poles too fast for the current loop: their sum beyond its corner.
  refused([] { PlacePidPoles(Plant(1000.0), DesiredCubic::FromSeedForm(600.0, 0.7, 1.0)); },
          "faster current loop");
  RigidAxisPlant bad = Plant(0.0);
  bad.mass = 0.0;
  refused([&] { PlacePidPoles(bad, DesiredCubic::FromSeedForm(100.0, 0.5, 1.0)); }, "mass");
}

}  // namespace
}  // namespace ambsynth
