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
#include "testutil/verdict_reference.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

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

// A CI-sized share of the benchmark's set (tests/benchmarks/verdict_agreement.cc):
// Latin-hypercube designs over the seed's range, designs with random
// actuator geometry (turns, bias) and pairs 0.5 % either side of the counted
// stability boundary agree with the full model (dense dgeevx of the assembled
// loop). At the boundary the reduced model alone can be wrong (a 1.22 kHz
// mode whose real part moves +0.42, +0.26, -0.06 1/s from 107 to 133 modes to
// the full model): those roots are close calls, decided on the full model
// (analysis/full_refine.h), and at least one of the pairs needs it.
TEST(StabilityCountFlywheel, CountedVerdictsAgreeWithTheFullModel) {
  testing::VerdictReference ref(testing::SourcePath("studies/flywheel_rootlocus.yaml"));
  std::vector<testing::VerdictCase> cases =
      testing::VerdictReference::LatinHypercube(10, 11, false);
  for (const auto& c : testing::VerdictReference::LatinHypercube(5, 13, true)) cases.push_back(c);
  int mismatches = 0, unstable = 0;
  for (const auto& c : cases) {
    const testing::VerdictOutcome o = ref.Check(c);
    if (o.full > 0) ++unstable;
    if (o.counted_stable != (o.full == 0)) {
      ++mismatches;
      ADD_FAILURE() << c.kind << ": kp " << c.kp << ", kd " << c.kd << ", " << c.rpm
                    << " rpm, turns x" << c.turns << ", bias x" << c.bias << ": counted "
                    << o.counted[0] << "/" << o.counted[1] << ", full " << o.full;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(unstable, 3);
  EXPECT_LT(unstable, static_cast<int>(cases.size()) - 3);
  int boundary = 0, stable = 0, refined = 0, reduced_wrong = 0;
  for (const auto& c : ref.BoundaryCases(3, 0.005, 5)) {
    ++boundary;
    const testing::VerdictOutcome o = ref.Check(c);
    EXPECT_EQ(o.counted_stable, o.full == 0)
        << "kp " << c.kp << ", kd " << c.kd << ", " << c.rpm << " rpm: counted " << o.counted[0]
        << "/" << o.counted[1] << ", full " << o.full;
    EXPECT_TRUE(o.certified) << "kp " << c.kp << ", kd " << c.kd << ", " << c.rpm << " rpm";
    if (o.counted_stable) ++stable;
    if (o.refined > 0) ++refined;
    if ((ref.ReducedEigenvalueCount(c) == 0) != (o.full == 0)) ++reduced_wrong;
  }
  EXPECT_EQ(boundary, 6);
  EXPECT_GE(stable, 3);   // the lower member of each pair
  EXPECT_GE(refined, 1);  // close calls occur at the boundary and go to the full model
  std::printf(
      "boundary pairs: %d designs, %d decided on the full model, %d where the reduced "
      "loop's own eigenvalues are on the wrong side\n",
      boundary, refined, reduced_wrong);
}

}  // namespace
}  // namespace ambsynth
