// The flywheel closed-loop baseline (studies/flywheel_baseline.yaml) and its
// variants. Provenance: the `002` seed (over 1000 closed-loop states, L588-590;
// stable 0-20,000 rpm with its schedule; low-speed instability with all notches
// on, L573-578) and representative-model golden values labelled as such.
#include <gtest/gtest.h>

#include <cmath>

#include "ambsynth/core/units.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::SourcePath;

TEST(FlywheelBaseline, StableOverTheSpeedRangeWithOver1000States) {
  const Study st = LoadStudy(SourcePath("studies/flywheel_baseline.yaml"));
  ASSERT_EQ(st.bearings.size(), 2u);
  ASSERT_EQ(st.controllers.size(), 4u);
  const RunResults res = RunAnalyses(st);
  // Seed L588-590: "over 1096 structural degrees of freedom plus controller states".
  EXPECT_GE(res.closed_loop_states, 1000);
  EXPECT_EQ(
      res.closed_loop_states,
      2 * 548 + 4 * (2 + 1 + 21));  // model: 548 DOF; per axis coil 2, sensor 1, controller 21
  ASSERT_EQ(res.stability.size(), 21u);
  for (size_t i = 0; i < res.stability.size(); ++i) {
    EXPECT_TRUE(res.stability[i].stable)
        << "at " << RadPerSecToRpm(res.closed_loop_speeds[i]) << " rpm";
    EXPECT_LT(res.stability[i].spectral_abscissa, 0.0);
    EXPECT_GT(res.stability[i].min_damping_ratio, 0.0);
  }
  // Eigenpairs of the analysed (reduced) model: backward errors near machine precision.
  EXPECT_LT(res.closed_loop_backward_error, 1e-12);
  // Sensitivity at 20,000 rpm: zone A on every axis; representative-model golden
  // values 1.836 (left) and 1.558 (right) at 324 Hz.
  ASSERT_EQ(res.sensitivity_peaks.size(), 4u);
  for (const auto& p : res.sensitivity_peaks) EXPECT_EQ(p.zone, "A");
  EXPECT_NEAR(res.sensitivity_peaks[0].peak, 1.836, 0.002);
  EXPECT_NEAR(res.sensitivity_peaks[2].peak, 1.558, 0.002);
  // Closed-loop Campbell: every speed has modes, labelled.
  ASSERT_EQ(res.closed_campbell.points.size(), 21u);
  int controller_modes = 0;
  for (const auto& m : res.closed_campbell.points.back().modes)
    controller_modes += m.label != "structure";
  EXPECT_GT(controller_modes, 0);  // notch and filter poles are reported, labelled

  // Above the band the loop has unstable modes at every speed (study header);
  // representative-model golden value: the lowest near 2.75 kHz.
  for (const auto& s : res.stability) EXPECT_GT(s.unstable_above_band, 0);

  // Disturbance response: 101 speeds x 23 harmonics (imbalance at 1X with the
  // runout's 1X) x 4 bearing axes in the waterfall.
  EXPECT_EQ(res.harmonic.harmonics, 23);
  EXPECT_EQ(res.harmonic.waterfall.size(), 101u * 23u * 4u);
  EXPECT_EQ(res.harmonic.voltage.size(), 101u * 4u);
  EXPECT_EQ(res.harmonic.displacement.size(), 101u * 4u);
  // Representative-model golden values (study header): at 20,000 rpm the left
  // bearing's x coil sees 1300.9 V worst-case peak, dominated by 15X; orbits in zone A.
  for (const auto& v : res.harmonic.voltage)
    if (std::abs(RadPerSecToRpm(v.speed) - 20000.0) < 1e-6 && v.bearing == "brg_left" &&
        v.axis == "x") {
      EXPECT_NEAR(v.peak, 1300.9, 0.5);
      EXPECT_EQ(v.worst_harmonic, 15);
      EXPECT_NEAR(v.margin, 1.0 - v.peak / 150.0, 1e-12);
    }
  for (const auto& d : res.harmonic.displacement) EXPECT_EQ(d.zone, "A") << d.location;

  // The verdicts do not change between two reduction levels (107 and 160 modes).
  ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  ClosedLoopModalOptions coarse = MakeClosedLoopOptions(st);
  coarse.modes = res.closed_loop_check_modes;
  ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K, coarse);
  ASSERT_TRUE(solver.ok());
  EXPECT_EQ(solver.retained_modes(), 107);
  for (size_t i = 0; i < res.closed_loop_speeds.size(); ++i) {
    const ClosedLoopModalResult r = solver.Solve(res.closed_loop_speeds[i]);
    EXPECT_EQ(r.stability.stable, res.stability[i].stable) << i;
  }
}

// Without the notch schedule (every notch on at every speed) the loop is
// unstable at low speed, the seed's observation; the unstable modes are notch
// poles (labelled controller modes).
TEST(FlywheelBaseline, NoScheduleIsUnstableAtLowSpeed) {
  const Study st = LoadStudy(SourcePath("studies/flywheel_baseline_no_schedule.yaml"));
  ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K, MakeClosedLoopOptions(st));
  ASSERT_TRUE(solver.ok());
  for (double rpm : {1000.0, 8000.0}) {
    const ClosedLoopModalResult r = solver.Solve(RpmToRadPerSec(rpm));
    EXPECT_FALSE(r.stability.stable) << rpm << " rpm";
    bool notch_unstable = false;
    for (const auto& m : r.modal.modes)
      if (m.lambda.real() > 0 && m.label.find(".controller") != std::string::npos)
        notch_unstable = true;
    EXPECT_TRUE(notch_unstable) << rpm << " rpm";
  }
  EXPECT_TRUE(solver.Solve(RpmToRadPerSec(20000.0)).stability.stable);
}

}  // namespace
}  // namespace ambsynth
