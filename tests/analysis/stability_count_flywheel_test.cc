// The certified root count (analysis/stability_count.h) on the flywheel loop
// of studies/flywheel_rootlocus.yaml: against the eigenvalues of the same
// analysed loop over the seed's whole gain range, and against the full model
// (dense dgeevx of the assembled first-order loop, continuous delay model).
#include <gtest/gtest.h>

#include <random>

#include "ambsynth/analysis/stability_count.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Unstable eigenvalues of the full assembled loop (dense dgeevx).
int FullModelCount(ClosedLoopDefinition def, const std::vector<ControllerSpec>& specs, double omega,
                   double tol = 1e-9) {
  def.controllers = specs;
  const Eigen::MatrixXd A =
      Eigen::MatrixXd(ToStateSpace(ToDescriptor(AssembleClosedLoop(def, omega))).A);
  const GeneralEigenResult e = GeneralEigen(A, false);
  int n = 0;
  for (long i = 0; i < e.values.size(); ++i)
    if (e.values(i).real() > tol * std::abs(e.values(i))) ++n;
  return n;
}

TEST(StabilityCountFlywheel, SeedRangeAgreesWithTheEigenvalues) {
  const Study study = LoadStudy(testing::SourcePath("studies/flywheel_rootlocus.yaml"));
  ClosedLoopSetup setup = MakeClosedLoopSetup(study);
  const ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K,
                                     MakeClosedLoopOptions(study));
  ASSERT_TRUE(solver.ok());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ukp(0.0, 80.0), ukd(0.0, 0.05);
  int mismatches = 0, total = 0, unstable = 0;
  for (double rpm : {0.0, 10000.0, 20000.0}) {
    const double w = RpmToRadPerSec(rpm);
    const LoopPlant plant = solver.Plant(w);
    StabilityCountOptions o;
    o.w_ref = 2 * kPi * solver.band_hz();
    const StabilityCounter counter(plant,
                                   AnalysedControllerBlocks(solver, setup.def.controllers, w), o);
    ASSERT_TRUE(counter.ok()) << counter.message();
    for (int d = 0; d < 30; ++d) {
      std::vector<ControllerSpec> specs = setup.def.controllers;
      const double kp = ukp(rng), kd = ukd(rng);
      for (auto& s : specs) {
        s.kp = kp;
        s.kd = kd;
      }
      const auto k = AnalysedControllerBlocks(solver, specs, w);
      const StabilityCount c = counter.Count(k);
      const int ref = EigenvalueCount(plant, k);
      ++total;
      if (ref > 0) ++unstable;
      ASSERT_TRUE(c.certified) << rpm << " rpm, kp " << kp << ", kd " << kd << ": " << c.reason;
      if (c.unstable != ref) {
        ++mismatches;
        ADD_FAILURE() << rpm << " rpm, kp " << kp << ", kd " << kd << ": count " << c.unstable
                      << ", eigenvalues " << ref;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(unstable, 10);
  EXPECT_LT(unstable, total);
}

TEST(StabilityCountFlywheel, CountedVerdictsAgreeWithTheFullModel) {
  const Study study = LoadStudy(testing::SourcePath("studies/flywheel_rootlocus.yaml"),
                                {"numerics.sampled_data=delay_model"});
  ClosedLoopSetup setup = MakeClosedLoopSetup(study);
  const ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K,
                                     MakeClosedLoopOptions(study));
  ASSERT_TRUE(solver.ok());
  ASSERT_FALSE(solver.sampled());
  std::mt19937 rng(11);
  const int n = 24;
  // A Latin hypercube over Kp 0-80, Kd 0-0.05 s, speed 0-20,000 rpm.
  std::vector<std::vector<double>> u(3, std::vector<double>(n));
  for (auto& col : u) {
    for (int i = 0; i < n; ++i)
      col[i] = (i + std::uniform_real_distribution<double>(0.0, 1.0)(rng)) / n;
    std::shuffle(col.begin(), col.end(), rng);
  }
  int mismatches = 0, unstable = 0;
  for (int i = 0; i < n; ++i) {
    const double kp = 80.0 * u[0][i], kd = 0.05 * u[1][i], w = RpmToRadPerSec(20000.0 * u[2][i]);
    std::vector<ControllerSpec> specs = setup.def.controllers;
    for (auto& s : specs) {
      s.kp = kp;
      s.kd = kd;
    }
    const auto k = AnalysedControllerBlocks(solver, specs, w);
    int counted[2] = {0, 0};
    for (int level = 0; level < 2; ++level) {
      const int m = level == 0 ? solver.retained_modes() : solver.check_modes();
      StabilityCountOptions o;
      o.w_ref = 2 * kPi * solver.band_hz();
      const StabilityCounter counter(solver.Plant(w, m),
                                     AnalysedControllerBlocks(solver, setup.def.controllers, w), o);
      const StabilityCount c = counter.Count(k);
      counted[level] = c.certified ? c.unstable : EigenvalueCount(counter.plant(), k);
    }
    const bool stable = counted[0] == 0 && counted[1] == 0;
    const int full = FullModelCount(setup.def, specs, w);
    if (full > 0) ++unstable;
    if (stable != (full == 0)) {
      ++mismatches;
      ADD_FAILURE() << "kp " << kp << ", kd " << kd << ", " << RadPerSecToRpm(w) << " rpm: counted "
                    << counted[0] << "/" << counted[1] << ", full " << full;
    }
  }
  std::printf("full-model comparison: %d designs, %d unstable, %d mismatches\n", n, unstable,
              mismatches);
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace ambsynth
