// Adaptive refinement of the ISO 14839-3 sensitivity peak
// (analysis/frequency_response.h RefinedSensitivityPeaks): on the analytic rig
// (testutil/amb_rig.h) with little derivative gain the closed-loop rigid-body
// mode is lightly damped and |S| has a sharp peak that a coarse grid misses.
// Reference: the maximum of |S| on a grid of 20,001 points over +-2 % around the
// lightly damped mode, refined by a second grid of 2001 points around its best
// point (spacing 2e-8 relative), from the same full-model frequency response.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/core/units.h"
#include "testutil/amb_rig.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::MakeRig;
using ::ambsynth::testing::Rig;
using ::ambsynth::testing::RigModel;

TEST(SensitivityPeak, RefinementFindsTheSharpPeakACoarseGridMisses) {
  Rig r = MakeRig();
  for (auto& c : r.def.controllers)
    c.kd = 0.001;  // about 1 % damping of the rigid-body mode (46.7 Hz)
  const RotorModel model(RigModel(r));
  const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
  ASSERT_TRUE(solver.ok());
  const ClosedLoopModalResult cl = solver.Solve(0.0);
  ASSERT_TRUE(cl.stability.stable);
  // The lightly damped structural mode.
  double f0 = 0.0, z0 = 1.0;
  for (const auto& m : cl.modal.modes)
    if (m.label == "structure" && m.freq_hz > 0 && m.damping_ratio < z0) {
      z0 = m.damping_ratio;
      f0 = m.freq_hz;
    }
  ASSERT_GT(f0, 0.0);
  ASSERT_LT(z0, 0.05);
  std::vector<double> coarse;
  for (int i = 0; i < 40; ++i) coarse.push_back(2 * kPi * std::pow(10.0, 3.7 * i / 39.0));
  const std::vector<AxisResponse> grid = Sensitivity(r.def, 0.0, coarse);
  const double grid_peak = SensitivityPeaks(grid)[0].peak;
  const std::vector<SensitivityPeak> refined =
      RefinedSensitivityPeaks(r.def, 0.0, grid, cl.modal.modes, cl.expansion.get());
  // Reference by brute force.
  const auto scan = [&](double lo, double hi, int n, double* at) {
    std::vector<double> w;
    for (int i = 0; i < n; ++i) w.push_back(lo + (hi - lo) * i / (n - 1));
    const std::vector<AxisResponse> s = Sensitivity(r.def, 0.0, w);
    double best = 0.0;
    for (size_t k = 0; k < w.size(); ++k)
      if (std::abs(s[0].value[k]) > best) {
        best = std::abs(s[0].value[k]);
        *at = w[k];
      }
    return best;
  };
  double at = 0.0;
  const double w0 = 2 * kPi * f0;
  scan(0.98 * w0, 1.02 * w0, 20001, &at);
  const double step = 0.04 * w0 / 20000;
  const double ref = scan(at - step, at + step, 2001, &at);
  EXPECT_LT(grid_peak, 0.8 * ref);  // the coarse grid under-reads the peak
  EXPECT_NEAR(refined[0].peak, ref, 1e-8 * ref);
  EXPECT_NEAR(refined[0].freq_hz, at / (2 * kPi), 1e-6 * at / (2 * kPi));
  EXPECT_EQ(refined[0].zone, IsoZone(ref));
}

}  // namespace
}  // namespace ambsynth
