// Rotating (internal) damping of spinning bodies and its circulatory stiffness
// Omega Kc, Kc = -C_body J (include/ambsynth/rotor/rotor_model.h).
//
// Provenance of every reference value:
//  (a) Jeffcott rotor with internal damping ci and external damping ce, in
//      z = x + i y: m z'' + (ci + ce) z' + (k - i Omega ci) z = 0. Its roots are
//      lambda = (-(ci + ce) +- sqrt((ci + ce)^2 - 4 m (k - i Omega ci))) / (2 m)
//      (closed form), and a root lies on the imaginary axis at lambda = i wn,
//      wn = sqrt(k / m), when (ci + ce) wn = Omega ci: the onset speed of
//      instability is Omega = wn (1 + ce / ci), in forward whirl (e.g.
//      Genta, "Dynamics of Rotating Systems", sec. 7.2; derived in the header);
//  (b) algebra of the definitions: beta = 2 zeta / w (ratio), eta / w (loss
//      factor), the two-point Rayleigh fit zeta_i = alpha / (2 w_i) + beta w_i / 2,
//      Kc = -C_body J entry by entry, skew-symmetry of Kc (J C = C J for an
//      axisymmetric body);
//  (c) regression: a spinning body without damping assembles no Kc and the
//      same matrices as without the key, bit for bit;
//  (d) qualitative (signs only): on a uniform shaft with internal damping, the
//      forward first bending mode loses damping with speed and is unstable
//      above its critical speed when external damping is small.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "ambsynth/analysis/modal.h"
#include "ambsynth/core/units.h"
#include "ambsynth/rotor/elements.h"
#include "ambsynth/rotor/rotor_model.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "ambsynth/system/closed_loop.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;

// Full-size J of the header: [[0, -1], [1, 0]] on (x, y) and on (a, b) per node.
Eigen::MatrixXd RotationJ(int nodes) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(kDofPerNode * nodes, kDofPerNode * nodes);
  for (int n = 0; n < nodes; ++n) {
    const int b = kDofPerNode * n;
    J(b + kDofX, b + kDofY) = -1.0;
    J(b + kDofY, b + kDofX) = 1.0;
    J(b + kDofA, b + kDofB) = -1.0;
    J(b + kDofB, b + kDofA) = 1.0;
  }
  return J;
}

double MaxAbs(const Eigen::MatrixXd& a) { return a.size() ? a.cwiseAbs().maxCoeff() : 0.0; }

bool BitIdentical(const SparseMatrixD& a, const SparseMatrixD& b) {
  const Eigen::MatrixXd da(a), db(b);
  if (da.rows() != db.rows() || da.cols() != db.cols()) return false;
  for (long i = 0; i < da.size(); ++i)
    if (da.data()[i] != db.data()[i]) return false;
  return true;
}

// ---- (a) Jeffcott rotor ----------------------------------------------------

// One imported spinning node whose mapped DOFs are x and y only: M = m I,
// K = k I, no G; internal damping beta K (ci = beta k) or alpha M (ci = alpha m);
// external damping ce by a damper to ground.
struct Jeffcott {
  double m = 10.0;  // kg
  double k = 1e6;   // N/m -> wn = 316.23 rad/s
  double ci = 0.0;  // N s/m
  double ce = 0.0;  // N s/m
  bool mass_proportional = false;

  RotorModelSpec Spec() const {
    RotorModelSpec spec;
    BodySpec body;
    body.name = "jeffcott";
    body.spinning = true;
    ImportedMatrices im;
    im.nodes = 1;
    im.dof_map = {{0, kDofX}, {0, kDofY}};
    im.M = SparseMatrixD(2, 2);
    im.M.insert(0, 0) = m;
    im.M.insert(1, 1) = m;
    im.K = SparseMatrixD(2, 2);
    im.K.insert(0, 0) = k;
    im.K.insert(1, 1) = k;
    body.imported = im;
    if (mass_proportional) {
      body.mass_damping = ci / m;
    } else {
      body.stiffness_damping = ci / k;
    }
    spec.bodies.push_back(body);
    SpringSpec damper;
    damper.name = "external";
    damper.node_i = 0;
    damper.c = Eigen::Matrix2d::Identity() * ce;
    spec.springs.push_back(damper);
    return spec;
  }
  double wn() const { return std::sqrt(k / m); }
  // Closed-form roots of the complex equation (a).
  cd Root(double omega, double sign) const {
    const double c = ci + ce;
    const cd disc = std::sqrt(cd(c * c - 4 * m * k, 4 * m * omega * ci));
    return (-c + sign * disc) / (2 * m);
  }
};

double SpectralAbscissa(const ModalSolver& solver, double omega) {
  const ModalResult r = solver.Solve(omega);
  EXPECT_TRUE(r.ok) << r.message;
  double a = -std::numeric_limits<double>::infinity();
  for (const Mode& mode : r.modes) a = std::max(a, mode.lambda.real());
  return a;
}

// Onset speed: bisection on the sign of the spectral abscissa, to 1e-12 relative.
double OnsetSpeed(const ModalSolver& solver, double start) {
  double lo = 0.0, hi = start;
  while (SpectralAbscissa(solver, hi) <= 0.0) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e3 * start) {
      ADD_FAILURE() << "stable up to " << hi;
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (SpectralAbscissa(solver, mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(RotatingDampingJeffcott, OnsetSpeedIsWnTimesOnePlusCeOverCi) {
  // (ci, ce) pairs in N s/m; ci = 2 zeta_i m wn with zeta_i 1 % and 3 %; the
  // last pair is mass-proportional (ci = alpha m).
  struct Pair {
    double ci, ce;
    bool mass_proportional;
  };
  for (const Pair& p :
       {Pair{63.2, 31.6, false}, Pair{189.7, 379.5, false}, Pair{63.2, 6.3, true}}) {
    Jeffcott j;
    j.ci = p.ci;
    j.ce = p.ce;
    j.mass_proportional = p.mass_proportional;
    const RotorModel model(j.Spec());
    ASSERT_EQ(model.free_dofs().size(), 2u);
    // Kc = -C J = [[0, ci], [-ci, 0]] on (x, y): (b) of the provenance.
    EXPECT_NEAR(model.Kc().coeff(kDofX, kDofY), p.ci, 1e-12 * p.ci);
    EXPECT_NEAR(model.Kc().coeff(kDofY, kDofX), -p.ci, 1e-12 * p.ci);
    ModalOptions o;
    const ModalSolver solver(model, o);
    ASSERT_TRUE(solver.ok()) << solver.message();

    // The eigenvalues at a speed are the closed-form roots (a): the root with
    // Im > 0 is the forward mode (z turns x -> y); the other root, Im < 0, is
    // the backward mode, reported conjugated (Im > 0).
    const double test_speed = 1.7 * j.wn();
    const ModalResult r = solver.Solve(test_speed);
    ASSERT_EQ(r.modes.size(), 2u);
    cd fwd = j.Root(test_speed, 1.0), bwd = j.Root(test_speed, -1.0);
    if (fwd.imag() < 0) std::swap(fwd, bwd);
    ASSERT_GT(fwd.imag(), 0.0);
    ASSERT_LT(bwd.imag(), 0.0);
    int forward = 0, backward = 0;
    for (const Mode& mode : r.modes) {
      ASSERT_NE(mode.whirl, Whirl::kMixed);
      const cd exact = mode.whirl == Whirl::kForward ? fwd : std::conj(bwd);
      (mode.whirl == Whirl::kForward ? forward : backward) += 1;
      EXPECT_LT(std::abs(mode.lambda - exact), 1e-10 * std::abs(exact)) << mode.lambda;
    }
    EXPECT_EQ(forward, 1);
    EXPECT_EQ(backward, 1);

    const double expected = j.wn() * (1.0 + p.ce / p.ci);  // (a)
    const double onset = OnsetSpeed(solver, j.wn());
    // Measured: within 4e-13 relative for all three pairs.
    EXPECT_NEAR(onset, expected, 1e-6 * expected) << "ci " << p.ci << " ce " << p.ce;

    // Below the onset every eigenvalue is stable; above it the forward mode is
    // unstable, and it is the only unstable one.
    for (double f : {0.0, 0.5, 0.99}) {
      for (const Mode& mode : solver.Solve(f * expected).modes)
        EXPECT_LT(mode.lambda.real(), 0.0) << "at " << f << " x onset";
    }
    int unstable = 0;
    for (const Mode& mode : solver.Solve(1.01 * expected).modes) {
      if (mode.lambda.real() <= 0.0) continue;
      ++unstable;
      EXPECT_EQ(mode.whirl, Whirl::kForward);
      EXPECT_NEAR(mode.lambda.imag(), j.wn(), 0.05 * j.wn());
    }
    EXPECT_EQ(unstable, 1);
  }
}

TEST(RotatingDampingJeffcott, WithoutCirculatoryTermTheRotorStaysStable) {
  // The same rotor with the damping on a non-spinning body: C only, no Kc, so
  // nothing can destabilise it (all roots of m s^2 + c s + k have Re < 0).
  Jeffcott j;
  j.ci = 63.2;
  j.ce = 6.3;
  RotorModelSpec spec = j.Spec();
  spec.bodies[0].spinning = false;
  const RotorModel model(spec);
  EXPECT_EQ(model.Kc().nonZeros(), 0);
  const ModalSolver solver(model, ModalOptions{});
  EXPECT_LT(SpectralAbscissa(solver, 10.0 * j.wn()), 0.0);
}

TEST(RotatingDampingImport, HalfMappedPairIsRejected) {
  // A damped spinning import that maps x but not y: the rotating-frame term is
  // undefined there.
  Jeffcott j;
  j.ci = 63.2;
  RotorModelSpec spec = j.Spec();
  ImportedMatrices& im = *spec.bodies[0].imported;
  im.dof_map = {{0, kDofX}, {0, kDofA}};
  try {
    const RotorModel model(spec);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'jeffcott'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("circulatory"), std::string::npos) << e.what();
  }
  // Undamped, or not spinning, the same map is fine (no J needed).
  spec.bodies[0].spinning = false;
  EXPECT_NO_THROW(RotorModel{spec});
  spec.bodies[0].spinning = true;
  spec.bodies[0].stiffness_damping = 0.0;
  EXPECT_NO_THROW(RotorModel{spec});
}

// ---- (b) through the config loader ----------------------------------------

constexpr const char* kShaftStudy = R"(study: {name: rotating_damping}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7800 kg/m^3}]
  bodies:
    - name: shaft
      spinning: true
      DAMPING
      sections: [{length: 0.8 m, outer_diameter: 40 mm, material: steel, elements: 8}]
  springs:
    - {name: b1, node: 2, k: 2e7 N/m}
    - {name: b2, node: 8, k: 2e7 N/m}
analyses:
  modal: {speed: 10000 rpm, max_frequency: 1500 Hz}
)";

Study ShaftStudy(const std::string& damping_line) {
  std::string text = kShaftStudy;
  text.replace(text.find("DAMPING"), 7, damping_line);
  return ParseStudy(LoadConfigString(text, "shaft.yaml"), "shaft.yaml");
}

TEST(RotatingDampingConfig, LossFactorGivesCirculatoryStiffness) {
  const Study st = ShaftStudy("damping: {loss_factor: 0.01, at: 2.9 kHz}");
  const double at = 2.0 * kPi * 2900.0;
  EXPECT_DOUBLE_EQ(st.model.bodies[0].stiffness_damping, 0.01 / at);  // beta = eta / at
  EXPECT_EQ(st.model.bodies[0].mass_damping, 0.0);
  const RotorModel model(st.model);
  const Eigen::MatrixXd C(model.C()), Ke(model.KElements()), Kc(model.Kc());
  // No spring damping: C is beta K of the shaft's elements.
  EXPECT_LE(MaxAbs(C - (0.01 / at) * Ke), 1e-15 * MaxAbs(C));
  // Kc skew-symmetric and = -C J (J C = C J for the axisymmetric shaft).
  const Eigen::MatrixXd J = RotationJ(model.nodes());
  EXPECT_GT(MaxAbs(Kc), 0.0);
  EXPECT_LE(MaxAbs(Kc + Kc.transpose()), 1e-14 * MaxAbs(Kc));
  EXPECT_LE(MaxAbs(J * C - C * J), 1e-14 * MaxAbs(C));
  EXPECT_LE(MaxAbs(Kc + C * J), 1e-15 * MaxAbs(Kc));
  // Entry-wise on the first element: rows of node 1 (only that element
  // touches them) against -beta K_e J_e of the element matrices.
  const double le = 0.8 / 8;
  const ElementMatrices em = TimoshenkoBeam(
      le, TubeSection{0.04, 0.0}, BeamMaterial{200e9, 200e9 / 2.6, 7800.0}, MassModel::kConsistent);
  const Eigen::Matrix<double, 8, 8> Je = RotationJ(2);
  const Eigen::Matrix<double, 8, 8> expected = -(0.01 / at) * em.K * Je;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 8; ++c)
      EXPECT_NEAR(Kc(r, c), expected(r, c), 1e-12 * expected.cwiseAbs().maxCoeff())
          << "row " << r << " col " << c;
}

TEST(RotatingDampingConfig, AllFormsParse) {
  const double w549 = 2.0 * kPi * 549.0;
  {
    const Study st = ShaftStudy("damping: {ratio: 0.5 %, at: 549 Hz}");
    EXPECT_DOUBLE_EQ(st.model.bodies[0].stiffness_damping, 2.0 * 0.005 / w549);  // 2 zeta / at
  }
  {
    const Study st = ShaftStudy("damping: {beta: 1e-6 s, alpha: 2 1/s}");
    EXPECT_EQ(st.model.bodies[0].stiffness_damping, 1e-6);
    EXPECT_EQ(st.model.bodies[0].mass_damping, 2.0);
  }
  {
    const Study st = ShaftStudy("damping: {alpha: 0.5}");
    EXPECT_EQ(st.model.bodies[0].stiffness_damping, 0.0);
    EXPECT_EQ(st.model.bodies[0].mass_damping, 0.5);
  }
  {
    // Two-point Rayleigh: the fitted alpha, beta reproduce both ratios.
    const Study st = ShaftStudy("damping: {ratio: [1 %, 2 %], at: [100 Hz, 1000 Hz]}");
    const double a = st.model.bodies[0].mass_damping, b = st.model.bodies[0].stiffness_damping;
    const double w1 = 2.0 * kPi * 100.0, w2 = 2.0 * kPi * 1000.0;
    EXPECT_GT(a, 0.0);
    EXPECT_GT(b, 0.0);
    EXPECT_NEAR(a / (2 * w1) + b * w1 / 2, 0.01, 1e-15);
    EXPECT_NEAR(a / (2 * w2) + b * w2 / 2, 0.02, 1e-15);
  }
}

TEST(RotatingDampingConfig, SpinningBodyWithoutDampingIsUnchanged) {
  // (c): no key, and a zero ratio, assemble the same matrices bit for bit and no Kc.
  const RotorModel plain(ShaftStudy("").model);
  const RotorModel zero(ShaftStudy("damping: {ratio: 0, at: 100 Hz}").model);
  EXPECT_EQ(plain.Kc().nonZeros(), 0);
  EXPECT_EQ(zero.Kc().nonZeros(), 0);
  EXPECT_EQ(plain.Kc().rows(), plain.dof());
  EXPECT_TRUE(BitIdentical(plain.M(), zero.M()));
  EXPECT_TRUE(BitIdentical(plain.K(), zero.K()));
  EXPECT_TRUE(BitIdentical(plain.C(), zero.C()));
  EXPECT_TRUE(BitIdentical(plain.G(), zero.G()));
  // Damping changes C and adds Kc, but not M, K or G.
  const RotorModel damped(ShaftStudy("damping: {loss_factor: 0.01, at: 2.9 kHz}").model);
  EXPECT_TRUE(BitIdentical(plain.M(), damped.M()));
  EXPECT_TRUE(BitIdentical(plain.K(), damped.K()));
  EXPECT_TRUE(BitIdentical(plain.G(), damped.G()));
  // And the modal solution without Kc is the same bit for bit.
  ModalOptions o;
  o.max_frequency_hz = 1500.0;
  const ModalResult a = ModalSolver(plain, o).Solve(1000.0);
  const ModalResult b = ModalSolver(zero, o).Solve(1000.0);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (size_t i = 0; i < a.modes.size(); ++i) EXPECT_EQ(a.modes[i].lambda, b.modes[i].lambda);
}

TEST(RotatingDampingConfig, ClosedLoopStiffnessIncludesOmegaKc) {
  // The runner passes the free-DOF Kc into the loop definition, and the
  // assembled loop's K' is K + Omega Kc (no bearings: nothing else in K').
  const Study st = ShaftStudy("damping: {loss_factor: 0.01, at: 2.9 kHz}");
  const ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  const RotorModel& m = *setup.model;
  ASSERT_GT(setup.def.Kc.nonZeros(), 0);
  EXPECT_TRUE(BitIdentical(setup.def.Kc, m.Restrict(m.Kc())));
  const double omega = 1000.0;
  const ClosedLoopBlocks b = AssembleClosedLoop(setup.def, omega);
  const Eigen::MatrixXd expected =
      Eigen::MatrixXd(setup.def.K) + omega * Eigen::MatrixXd(setup.def.Kc);
  EXPECT_LE(MaxAbs(Eigen::MatrixXd(b.Kp) - expected), 1e-15 * MaxAbs(expected));
  // Without damping the definition carries no Kc.
  EXPECT_EQ(MakeClosedLoopSetup(ShaftStudy("")).def.Kc.nonZeros(), 0);
}

// ---- (d) beam rotor --------------------------------------------------------

TEST(RotatingDampingShaft, ForwardBendingModeLosesDampingAboveCriticalSpeed) {
  // Uniform steel shaft 1 m x 40 mm, 20 elements, on two stiff isotropic
  // springs at the ends (non-rotating supports) with a little damping; internal
  // damping 1 % at about the first bending frequency (~80 Hz pinned-pinned).
  RotorModelSpec spec;
  spec.materials.push_back({"steel", 200e9, 200e9 / 2.6, 7800.0});
  BodySpec body;
  body.name = "shaft";
  body.spinning = true;
  body.sections.push_back({1.0, 0.04, 0.0, 0, 20, 0.0, 0.0});
  const double w_ref = 2.0 * kPi * 80.0;
  body.stiffness_damping = 2.0 * 0.01 / w_ref;
  spec.bodies.push_back(body);
  for (int node : {0, 20}) {
    SpringSpec s;
    s.name = node == 0 ? "left" : "right";
    s.node_i = node;
    s.k = Eigen::Matrix2d::Identity() * 1e8;
    s.c = Eigen::Matrix2d::Identity() * 20.0;
    spec.springs.push_back(s);
  }
  const RotorModel model(spec);
  ModalOptions o;
  o.max_frequency_hz = 300.0;
  const ModalSolver solver(model, o);
  ASSERT_TRUE(solver.ok()) << solver.message();

  // At standstill every mode is damped.
  const ModalResult r0 = solver.Solve(0.0);
  ASSERT_FALSE(r0.modes.empty());
  for (const Mode& mode : r0.modes) EXPECT_GT(mode.damping_ratio, 0.0) << mode.freq_hz << " Hz";
  const double w1 = r0.modes.front().lambda.imag();  // first bending, rad/s
  ASSERT_GT(w1, 2.0 * kPi * 60.0);
  ASSERT_LT(w1, 2.0 * kPi * 100.0);

  // The forward first bending mode: the lowest forward mode at each speed.
  auto forward_first = [&](double omega) {
    for (const Mode& mode : solver.Solve(omega).modes)
      if (mode.whirl == Whirl::kForward) return mode;
    ADD_FAILURE() << "no forward mode at " << omega;
    return Mode{};
  };
  double previous = std::numeric_limits<double>::infinity();
  for (double f : {0.25, 0.5, 0.75, 0.95}) {
    const Mode mode = forward_first(f * w1);
    EXPECT_GT(mode.damping_ratio, 0.0) << "at " << f << " w1";
    EXPECT_LT(mode.damping_ratio, previous) << "at " << f << " w1";
    previous = mode.damping_ratio;
  }
  const Mode above = forward_first(1.5 * w1);
  EXPECT_LT(above.damping_ratio, 0.0);
  EXPECT_GT(above.lambda.real(), 0.0);
  // The backward mode stays damped above the critical speed.
  for (const Mode& mode : solver.Solve(1.5 * w1).modes) {
    if (mode.whirl == Whirl::kBackward) {
      EXPECT_GT(mode.damping_ratio, 0.0) << mode.freq_hz;
    }
  }
}

}  // namespace
}  // namespace ambsynth
