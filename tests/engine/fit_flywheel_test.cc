// Model updating with the Ceres fit: the representative flywheel model
// (configs/rotors/flywheel137.yaml) fitted towards the `002` seed's published
// open-loop frequencies, the highest rigid-body mode 148.6 Hz (933.9 rad/s,
// L353-354) and the first bending mode 549.16 Hz (3450.5 rad/s, L354-355), by
// adjusting the steel's Young's modulus (stator spindle, housing) and the
// bearings' equivalent proportional gain Kp (both bearings tied). The model
// starts 0.009 Hz and 0.093 Hz off (its header); two data, two parameters: the
// fit must take the residuals to zero. The fitted values are reported.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "ambsynth/analysis/modal.h"
#include "ambsynth/engine/fit.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::SourcePath;

TEST(FitFlywheel, TowardsTheSeedsPublishedFrequencies) {
  const std::string study = SourcePath("studies/flywheel137_openloop.yaml");
  auto model = [&](const std::vector<double>& p) {
    const Study st =
        LoadStudy(study, {fmt::format("model.materials.steel.E={:.17g}", p[0]),
                          fmt::format("model.bearings.brg_left.equivalent_pd.kp={:.17g}", p[1]),
                          fmt::format("model.bearings.brg_right.equivalent_pd.kp={:.17g}", p[1])});
    RotorModel m(st.model);
    ModalSolver solver(m, MakeModalOptions(st, 700.0));
    const ModalResult r = solver.Solve(0.0);
    if (r.modes.size() < 9) throw std::runtime_error("fewer modes than expected");
    return std::vector<double>{r.modes[7].freq_hz, r.modes[8].freq_hz};
  };
  FitProblem fp;
  fp.model = model;
  fp.measured = {148.6, 549.16};
  fp.p0 = {200e9, 6.0};
  fp.lower = {150e9, 3.0};
  fp.upper = {250e9, 12.0};
  const std::vector<double> start = model(fp.p0);
  EXPECT_NEAR(start[0], 148.591, 1e-3);  // the model header's values
  EXPECT_NEAR(start[1], 549.253, 1e-3);
  const FitResult r = Fit(fp, 50);
  std::cout << "fit: E = " << r.p[0] * 1e-9 << " GPa, Kp = " << r.p[1] << "; residuals "
            << r.residuals[0] << ", " << r.residuals[1] << " (" << r.message << ")\n";
  for (double res : r.residuals) EXPECT_LT(std::abs(res), 1e-8);
  // The bending mode is the stator's (speed invariant, E-controlled): E drops by
  // about (549.16 / 549.253)^2 - 1 = -0.034 %; Kp moves the rotor-stator tilt.
  EXPECT_NEAR(r.p[0] / 200e9, std::pow(549.16 / 549.253, 2), 2e-4);
  EXPECT_GT(r.p[1], 3.0);
  EXPECT_LT(r.p[1], 12.0);
}

}  // namespace
}  // namespace ambsynth
