// Element and assembly invariants of the rotor layer.
// Provenance: exact properties of the continuum (rigid-body motions carry no
// strain energy; total mass rho A L; skew-symmetric gyroscopic coupling) and
// the closed-form tube section formulas.
#include "ambsynth/rotor/elements.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "ambsynth/core/units.h"
#include "ambsynth/rotor/rotor_model.h"

namespace ambsynth {
namespace {

const BeamMaterial kSteel{211e9, 211e9 / 2.6, 7810.0};

TEST(TubeSection, AreaInertiaAndCowper) {
  TubeSection s{0.1, 0.06};
  EXPECT_NEAR(s.Area(), kPi / 4 * (0.01 - 0.0036), 1e-15);
  EXPECT_NEAR(s.SecondMoment(), kPi / 64 * (1e-4 - 0.06 * 0.06 * 0.06 * 0.06), 1e-18);
  // Solid circle: kappa = 6 (1 + nu) / (7 + 6 nu) (Cowper 1966).
  TubeSection solid{0.1, 0.0};
  EXPECT_NEAR(solid.CowperShearCoefficient(0.3), 6 * 1.3 / (7 + 1.8), 1e-15);
}

class BeamElementTest : public ::testing::TestWithParam<MassModel> {};

TEST_P(BeamElementTest, SymmetryDefinitenessAndRigidModes) {
  const double L = 0.05;
  TubeSection s{0.08, 0.03};
  ElementMatrices e = TimoshenkoBeam(L, s, kSteel, GetParam());
  EXPECT_LT((e.M - e.M.transpose()).norm(), 1e-14 * e.M.norm());
  EXPECT_LT((e.K - e.K.transpose()).norm(), 1e-14 * e.K.norm());
  EXPECT_LT((e.G + e.G.transpose()).norm(), 1e-14 * e.G.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 8, 8>> km(e.K), mm(e.M);
  EXPECT_GT(mm.eigenvalues().minCoeff(), 0.0);
  // K: exactly four zero eigenvalues (translation and rotation in each plane).
  const double kmax = km.eigenvalues().maxCoeff();
  int zeros = 0;
  for (int i = 0; i < 8; ++i) {
    EXPECT_GT(km.eigenvalues()(i), -1e-12 * kmax);
    if (km.eigenvalues()(i) < 1e-10 * kmax) ++zeros;
  }
  EXPECT_EQ(zeros, 4);
  // Rigid translation in x and rigid rotation in the x-z plane (x = b z).
  Eigen::Matrix<double, 8, 1> tx = Eigen::Matrix<double, 8, 1>::Zero(), rb = tx;
  tx(0) = tx(4) = 1.0;
  rb(3) = rb(7) = 1.0;
  rb(4) = L;  // x2 = b L
  EXPECT_LT((e.K * tx).norm(), 1e-12 * kmax);
  EXPECT_LT((e.K * rb).norm(), 1e-10 * kmax);
  // Rigid rotation in the y-z plane: a = -dy/dz, so y2 = -a L.
  Eigen::Matrix<double, 8, 1> ra = Eigen::Matrix<double, 8, 1>::Zero();
  ra(2) = ra(6) = 1.0;
  ra(5) = -L;
  EXPECT_LT((e.K * ra).norm(), 1e-10 * kmax);
  // Total translational mass: tx^T M tx = rho A L.
  EXPECT_NEAR(tx.dot(e.M * tx), kSteel.density * s.Area() * L,
              1e-12 * kSteel.density * s.Area() * L);
}

INSTANTIATE_TEST_SUITE_P(MassModels, BeamElementTest,
                         ::testing::Values(MassModel::kConsistent, MassModel::kLumped));

TEST(RigidDisk, GyroscopicSign) {
  DiskMatrices d = RigidDisk(10.0, 0.2, 0.3);
  // Id a'' + Omega Ip b' = Ma (see elements.h).
  EXPECT_EQ(d.G(kDofA, kDofB), 0.3);
  EXPECT_EQ(d.G(kDofB, kDofA), -0.3);
  EXPECT_EQ(d.M(kDofX, kDofX), 10.0);
  EXPECT_EQ(d.M(kDofA, kDofA), 0.2);
}

TEST(BeamElement, GyroscopicIsTwiceRotaryInertiaCoupling) {
  // For a tube Ip = 2 I: the (a, b) coupling of G equals 2x the rotary inertia
  // block. In the lumped model that block is rho I L / 2 per node.
  TubeSection s{0.05, 0.0};
  const double L = 0.1;
  ElementMatrices e = TimoshenkoBeam(L, s, kSteel, MassModel::kLumped);
  const double rI = kSteel.density * s.SecondMoment() * L / 2;
  EXPECT_NEAR(e.M(kDofA, kDofA), rI, 1e-15);
  EXPECT_NEAR(e.G(kDofA, kDofB), 2 * rI, 1e-15);
  EXPECT_NEAR(e.G(kDofB, kDofA), -2 * rI, 1e-15);
}

TEST(RotorModel, AssemblySpringsAndConstraints) {
  RotorModelSpec spec;
  spec.materials.push_back({"steel", 211e9, 211e9 / 2.6, 7810.0});
  BodySpec shaft;
  shaft.name = "shaft";
  shaft.spinning = true;
  shaft.sections.push_back({0.5, 0.05, 0.0, 0, 10, 0.0, 0.0});
  BodySpec stator;
  stator.name = "stator";
  stator.sections.push_back({0.5, 0.2, 0.15, 0, 4, 0.0, 0.0});
  spec.bodies = {shaft, stator};
  SpringSpec s;
  s.name = "brg";
  s.node_i = 2;
  s.node_j = 12;  // first node of the stator body (11 shaft nodes: 0..10)
  s.k << 1e7, 2e5, -2e5, 1e7;
  spec.springs.push_back(s);
  spec.constraints.push_back({14, {true, true, false, false}});
  RotorModel m(spec);
  EXPECT_EQ(m.nodes(), 11 + 5);
  EXPECT_EQ(m.dof(), 64);
  EXPECT_EQ(m.free_dofs().size(), 62u);
  // Spring between bodies: K(i,i) += k, K(i,j) -= k.
  const Eigen::MatrixXd Ks = Eigen::MatrixXd(m.SpringStiffness(spec.springs));
  EXPECT_EQ(Ks(8, 8), 1e7);
  EXPECT_EQ(Ks(8, 9), 2e5);
  EXPECT_EQ(Ks(8, 48), -1e7);
  EXPECT_EQ(Ks(48, 49), 2e5);
  // Only the spinning body has gyroscopics.
  const Eigen::MatrixXd G = Eigen::MatrixXd(m.G());
  EXPECT_GT(G.topLeftCorner(44, 44).norm(), 0.0);
  EXPECT_EQ(G.bottomRightCorner(20, 20).norm(), 0.0);
  // Body mass = rho A L.
  EXPECT_NEAR(m.BodyMass(0), 7810.0 * kPi / 4 * 0.05 * 0.05 * 0.5, 1e-9);
}

}  // namespace
}  // namespace ambsynth
