// Linear MPC (control/mpc.h) against closed forms: with its limits inactive
// the QP (Ipopt) gives the unconstrained optimum (eq. 68, a linear solve);
// with one move the constrained optimum is that optimum clamped to the
// feasible interval (a convex 1-D problem); on an unstable rigid AMB axis
// the receding-horizon loop holds a step load with no steady offset and
// never exceeds its current limit.
#include "ambsynth/control/mpc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ambsynth/linalg/sampled.h"

namespace ambsynth {
namespace {

// One axis of a rigid rotor on an AMB with an ideal current source:
// m x'' = Ks x + Ki i + f, m 2 kg, Ks 2e5 N/m, Ki 50 N/A (unstable pole at
// 316 1/s), sampled at 5 kHz by a zero-order hold. States [x, x'].
struct Axis {
  Eigen::MatrixXd A, B, Bf, C;
  double T = 2e-4;
  Axis() {
    const double m = 2.0, ks = 2e5, ki = 50.0;
    Eigen::MatrixXd Ac(2, 2), Bc(2, 2);
    Ac << 0.0, 1.0, ks / m, 0.0;
    Bc << 0.0, 0.0, ki / m, 1.0 / m;  // [current, force]
    const ZohDiscretization z = DiscretizeZoh(Ac, Bc, T, 0.0);
    A = z.Phi;
    B = z.Gamma0.col(0);
    Bf = z.Gamma0.col(1);
    C = Eigen::MatrixXd(1, 2);
    C << 1.0, 0.0;
  }
};

TEST(Mpc, InactiveLimitsGiveTheUnconstrainedOptimum) {
  const Axis a;
  MpcOptions o;
  o.prediction_horizon = 40;
  o.control_horizon = 8;
  o.output_weight = 1e8;  // per m^2
  o.move_weight = 1e-2;   // per A^2
  const Eigen::Vector2d x(20e-6, 0.0), xp(19e-6, 0.0);
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(1), r = Eigen::VectorXd::Zero(1);
  const Mpc free(a.A, a.B, a.C, o);
  const Eigen::VectorXd ref = free.Unconstrained(x, xp, r);
  o.u_min = -1e3;  // far outside the moves asked
  o.u_max = 1e3;
  const Mpc wide(a.A, a.B, a.C, o);
  const Mpc::Move mv = wide.Step(x, xp, u0, r);
  ASSERT_TRUE(mv.constrained);
  EXPECT_LE((mv.du - ref).norm(), 1e-6 * ref.norm()) << mv.du.transpose() << "\n"
                                                     << ref.transpose();
  // Without limits Step is the closed form itself.
  const Mpc::Move fm = free.Step(x, xp, u0, r);
  EXPECT_FALSE(fm.constrained);
  EXPECT_LE((fm.du - ref).norm(), 1e-12 * ref.norm());
}

TEST(Mpc, OneMoveIsTheClampedOptimum) {
  const Axis a;
  MpcOptions o;
  o.prediction_horizon = 30;
  o.control_horizon = 1;
  o.output_weight = 1e8;
  o.move_weight = 1e-3;
  const Eigen::Vector2d x(50e-6, 0.0), xp(48e-6, 0.0);
  const Eigen::VectorXd r = Eigen::VectorXd::Zero(1);
  const Mpc free(a.A, a.B, a.C, o);
  const double star = free.Unconstrained(x, xp, r)(0);
  ASSERT_LT(star, -0.25);  // the move wanted: a negative current step
  // u_min -0.3: the interval [-0.4, 0.5] holds it (inactive); u_min -0.1:
  // [-0.2, 0.5] does not (the limit is the answer).
  for (const double umin : {-0.3, -0.1}) {
    o.u_min = umin;
    o.u_max = 1.0;
    o.du_max = 0.5;
    const Mpc lim(a.A, a.B, a.C, o);
    const Eigen::VectorXd u_prev = Eigen::VectorXd::Constant(1, 0.1);
    const Mpc::Move mv = lim.Step(x, xp, u_prev, r);
    const double lo = std::max(umin - 0.1, -0.5), hi = std::min(1.0 - 0.1, 0.5);
    EXPECT_NEAR(mv.du(0), std::clamp(star, lo, hi), 1e-8) << "u_min " << umin;
  }
}

// Levitation at x = 0 from 40 um off, then a step load of 40 N at sample 150 (0.8 A of the
// 1 A limit to hold): the position returns to zero (integral action), the
// current stays within +-1 A at every sample, and the held current is
// -f / Ki.
TEST(Mpc, HoldsAStepLoadWithinItsCurrentLimit) {
  const Axis a;
  MpcOptions o;
  o.prediction_horizon = 40;
  o.control_horizon = 6;
  o.output_weight = 1e8;
  o.move_weight = 1e-2;
  o.u_min = -1.0;
  o.u_max = 1.0;
  const Mpc mpc(a.A, a.B, a.C, o);
  Eigen::Vector2d x(40e-6, 0.0), xp = x;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
  const Eigen::VectorXd r = Eigen::VectorXd::Zero(1);
  double peak = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double f = k >= 150 ? 40.0 : 0.0;
    const Mpc::Move mv = mpc.Step(x, xp, u, r);
    u = mv.u;
    peak = std::max(peak, std::abs(u(0)));
    xp = x;
    x = a.A * x + a.B * u + a.Bf * f;
    ASSERT_LT(std::abs(x(0)), 1e-3) << "lost at sample " << k;
  }
  EXPECT_LE(peak, 1.0 + 1e-12);
  EXPECT_GT(peak, 0.99);  // the limit was reached (the load step asks for more)
  EXPECT_NEAR(x(0), 0.0, 1e-8);
  EXPECT_NEAR(u(0), -40.0 / 50.0, 1e-4);
}

TEST(Mpc, BadSettingsAreRefused) {
  const Axis a;
  const auto bad = [&](auto edit) {
    MpcOptions o;
    edit(o);
    EXPECT_THROW(Mpc(a.A, a.B, a.C, o), std::invalid_argument);
  };
  bad([](MpcOptions& o) { o.prediction_horizon = 0; });
  bad([](MpcOptions& o) { o.prediction_horizon = -3; });
  bad([](MpcOptions& o) { o.control_horizon = 0; });
  bad([](MpcOptions& o) { o.control_horizon = 50; });
  bad([](MpcOptions& o) { o.output_weight = 0.0; });
  bad([](MpcOptions& o) { o.move_weight = -1.0; });
  bad([](MpcOptions& o) { o.u_min = 1.0, o.u_max = -1.0; });
  bad([](MpcOptions& o) { o.du_max = 0.0; });
  EXPECT_THROW(Mpc(a.A, Eigen::MatrixXd::Ones(3, 1), a.C, {}), std::invalid_argument);
}

}  // namespace
}  // namespace ambsynth
