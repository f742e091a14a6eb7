// PID gains by pole placement (control/pole_placement.h) on the tool's own
// closed loop (system/closed_loop.h, analysis/closed_loop_modal.h): the rig
// of tests/testutil/amb_rig.h (a 5 kg mass on one bearing) with an ideal
// sensor, closed by the placed gains in the chain's realisation (a D roll-off
// at 50 kHz, the integrator's corner 1000 times below the poles). The loop
// keeps what the placement's model leaves out (the coil's back-EMF in the
// current loop, the roll-off, the leaky integrator): the requested poles are
// met to the deviation that adds, measured here and bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <cstdio>
#include <vector>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/control/pole_placement.h"
#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/magnetics/bearing.h"
#include "testutil/amb_rig.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

TEST(PolePlacementLoop, TheToolsLoopHasTheRequestedPoles) {
  testing::Rig r = testing::MakeRig();
  BearingSpec& b = r.def.bearings[0];
  b.sensor_x.bandwidth_hz = b.sensor_y.bandwidth_hz = 0.0;  // ideal sensor
  const Actuator act(b.actuator);
  const Amplifier amp(b.amplifier, act.Resistance(), act.Inductance());
  RigidAxisPlant p;
  p.mass = r.m;
  p.ki = act.Ki();
  p.ks = act.Ks();
  p.amplifier_gain = amp.gain();
  p.current_corner = amp.CornerRadPerSec();
  p.sensor_gain = b.sensor_x.gain;
  const double w0 = 2 * kPi * 80.0;
  const PidPlacement g = PlacePidPoles(p, DesiredCubic::FromSeedForm(w0, 0.5, 1.0));
  for (auto& c : r.def.controllers) {
    c.kp = g.kp;
    c.tau_p = 0.0;
    c.kd = g.kd;
    c.tau_d = 1.0 / (2 * kPi * 50e3);
    c.tau_int = 1000.0 / w0;
    c.kint = g.ki * c.tau_int;
  }
  const RotorModel model(testing::RigModel(r));
  const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
  ASSERT_TRUE(solver.ok()) << solver.message();
  const ClosedLoopModalResult res = solver.Solve(0.0);
  ASSERT_TRUE(res.stability.stable);
  double worst = 0.0;
  for (const cd& want : g.poles) {
    if (want.imag() < 0) continue;
    double best = 1e300;
    for (const Mode& m : res.modal.modes) best = std::min(best, std::abs(m.lambda - want));
    worst = std::max(worst, best / std::abs(want));
    std::printf("requested %.6g%+.6gj: nearest closed-loop root %.2e relative\n", want.real(),
                want.imag(), best / std::abs(want));
  }
  // Measured: the real pole 1.9 %, the pair 0.63 %, the fourth pole 0.85 %
  // away (the back-EMF, roll-off and leaky integrator the placement's model
  // leaves out); the bound is 1.5 times the largest.
  EXPECT_LT(worst, 0.03);
}

}  // namespace
}  // namespace ambsynth
