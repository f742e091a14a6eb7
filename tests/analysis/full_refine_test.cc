// Close calls refined on the full model (analysis/full_refine.h), on the
// analytic rig of tests/testutil/amb_rig.h: against the dense eigenvalues
// (dgeevx) of the same full first-order loop, an independent method.
#include "ambsynth/analysis/full_refine.h"

#include <gtest/gtest.h>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "testutil/amb_rig.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::MakeRig;
using ::ambsynth::testing::Rig;
using ::ambsynth::testing::RigModel;
using cd = std::complex<double>;

struct RigLoop {
  Rig rig = MakeRig();
  RotorModel model{RigModel(rig)};
  ClosedLoopModalSolver solver{model, rig.def, model.K(), ClosedLoopModalOptions{}};
  Descriptor full = ToDescriptor(AssembleClosedLoop(rig.def, 0.0));
  Eigen::VectorXcd dense =
      GeneralEigen(Eigen::MatrixXd(ToStateSpace(full).A), false).values;  // the reference
  cd Nearest(cd l) const {
    long best = 0;
    for (long i = 1; i < dense.size(); ++i)
      if (std::abs(dense(i) - l) < std::abs(dense(best) - l)) best = i;
    return dense(best);
  }
};

// Every oscillating root of the reduced rig loop refines to the dense full
// model's eigenvalue to 1e-9 relative (the rig's reduction is exact to
// rounding, so the start is close; what is checked is the iteration, the
// Ritz step and the bound: the refined value must sit within its bound).
TEST(FullRefine, RefinedRootsAreTheFullModelsEigenvalues) {
  const RigLoop r;
  Eigen::MatrixXd A, B;
  CloseAtControllers(r.solver.Plant(0.0), r.solver.Controllers(r.rig.def.controllers, 0.0), &A, &B);
  const Eigen::VectorXcd reduced = GeneralEigen(A, false).values;
  std::vector<cd> start;
  for (long i = 0; i < reduced.size(); ++i)
    if (reduced(i).imag() > 0) start.push_back(reduced(i));
  ASSERT_GE(start.size(), 4u);
  const std::vector<RefinedRoot> out = RefineOnFullModel(r.full, start);
  ASSERT_EQ(out.size(), start.size());
  for (const RefinedRoot& x : out) {
    ASSERT_TRUE(x.ok) << x.reduced << ": " << x.message;
    EXPECT_TRUE(x.decided) << x.reduced << ": " << x.message;
    const cd ref = r.Nearest(x.lambda);
    EXPECT_LE(std::abs(x.lambda - ref), 1e-9 * std::abs(ref)) << x.reduced;
    EXPECT_LE(std::abs(x.lambda - ref), x.bound + 1e-12 * std::abs(ref)) << x.reduced;
    EXPECT_LE(x.backward_error, 1e-12);
  }
}

// A start 3 % off (to the right, towards the boundary, and in frequency)
// comes back to the full model's root: the shift follows the Ritz values.
TEST(FullRefine, AStartAFewPercentOffComesBack) {
  const RigLoop r;
  cd target = 0.0;
  for (long i = 0; i < r.dense.size(); ++i)
    if (r.dense(i).imag() > 0 && (target == 0.0 || r.dense(i).imag() < target.imag()))
      target = r.dense(i);
  ASSERT_LT(target.real(), 0.0);
  const cd start = target + 0.03 * std::abs(target) * cd(0.8, 0.6);
  const std::vector<RefinedRoot> out = RefineOnFullModel(r.full, {start});
  ASSERT_TRUE(out[0].ok) << out[0].message;
  EXPECT_TRUE(out[0].decided) << out[0].message;
  EXPECT_LE(std::abs(out[0].lambda - target), 1e-9 * std::abs(target));
}

// A start far from every root (the iteration converges elsewhere) is
// refused with the reason, not taken.
TEST(FullRefine, AStartFarFromEveryRootIsRefused) {
  const RigLoop r;
  double top = 0.0;
  for (long i = 0; i < r.dense.size(); ++i) top = std::max(top, r.dense(i).imag());
  // Halfway (in log) between the two lowest distinct frequencies would do; a
  // point far above the highest one is simplest: the nearest root is >5 % away.
  const cd start(-1.0, 3.0 * top + 1e3);
  const std::vector<RefinedRoot> out = RefineOnFullModel(r.full, {start});
  EXPECT_FALSE(out[0].ok);
  EXPECT_NE(out[0].message.find("another root"), std::string::npos) << out[0].message;
}

}  // namespace
}  // namespace ambsynth
