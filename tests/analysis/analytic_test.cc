// Analytic verification of the rotor FE model and the modal solver.
//
// Provenance of every reference value:
//  (a) free-free Euler-Bernoulli beam: beta_n L = 4.7300408, 7.8532046,
//      10.9956078, 14.1371655 (roots of cos x cosh x = 1; Blevins, "Formulas
//      for natural frequency and mode shape", table 8-1);
//  (b) simply supported Timoshenko beam: exact frequencies from the 2x2
//      determinant of Timoshenko's equations with w = W sin(k z), psi = P cos(k z),
//      k = n pi / L (derived in the comment of TimoshenkoSimplySupported);
//  (c) rigid rotor on isotropic springs: translation omega^2 = 2k/m, tilt
//      Id w^2 -/+ Ip Omega w - 2 k a^2 = 0 (forward/backward) — closed form;
//  (d) structural invariants (symmetry, definiteness, skew G) and the
//      backward error of the quadratic eigenproblem (exact = 0);
//  (e) the over-fine mesh agrees with a converged coarse mesh (discretisation
//      error bound measured by Richardson extrapolation in the same test) and
//      with the symmetric generalised solve (LAPACK dsygvd) at Omega = 0.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/modal.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/rotor/rotor_model.h"

namespace ambsynth {
namespace {

constexpr double kE = 211e9, kNu = 0.3, kRho = 7810.0;

RotorModelSpec UniformShaft(double L, double d, int elements, MassModel mm, bool spinning = true,
                            double di = 0.0) {
  RotorModelSpec spec;
  spec.materials.push_back({"steel", kE, kE / (2 * (1 + kNu)), kRho});
  BodySpec b;
  b.name = "shaft";
  b.spinning = spinning;
  b.mass_model = mm;
  b.sections.push_back({L, d, di, 0, elements, 0.0, 0.0});
  spec.bodies.push_back(b);
  return spec;
}

// Distinct bending frequencies (Hz) from a modal result: each appears twice
// (x and y planes); drop rigid-body modes below `floor_hz`.
std::vector<double> DistinctFrequencies(const ModalResult& r, double floor_hz) {
  std::vector<double> f;
  for (const auto& m : r.modes) {
    if (m.freq_hz < floor_hz) continue;
    if (!f.empty() && std::abs(m.freq_hz - f.back()) < 1e-6 * m.freq_hz) continue;
    f.push_back(m.freq_hz);
  }
  return f;
}

ModalResult SolveAtZero(const RotorModel& model, double band_hz) {
  ModalOptions o;
  o.max_frequency_hz = band_hz;
  ModalSolver solver(model, o);
  EXPECT_TRUE(solver.ok()) << solver.message();
  return solver.Solve(0.0);
}

// ---------------------------------------------------------------- (a)
const double kBetaL[] = {4.730040745, 7.853204624, 10.99560784, 14.13716549};

double FreeFreeEulerBernoulliHz(int n, double L, double d) {
  const double I = kPi * std::pow(d, 4) / 64, A = kPi * d * d / 4;
  const double b = kBetaL[n] / L;
  return b * b * std::sqrt(kE * I / (kRho * A)) / (2 * kPi);
}

TEST(AnalyticBeam, FreeFreeSlenderBeamFirstFourModes) {
  // Slender limit: L/d = 500, so shear and rotary inertia change the 4th
  // frequency by about (beta_4 r)^2 ~ 2e-5.
  const double L = 1.0, d = 0.002;
  RotorModel model(UniformShaft(L, d, 40, MassModel::kConsistent));
  ModalResult r = SolveAtZero(model, 1.5 * FreeFreeEulerBernoulliHz(3, L, d));
  std::vector<double> f = DistinctFrequencies(r, 1e-2);
  ASSERT_GE(f.size(), 4u);
  for (int n = 0; n < 4; ++n) {
    const double ref = FreeFreeEulerBernoulliHz(n, L, d);
    EXPECT_NEAR(f[n] / ref, 1.0, 1e-3) << "mode " << n + 1;
  }
  // Four rigid-body modes (translation and tilt in two planes) at ~0 Hz.
  int rigid = 0;
  for (const auto& m : r.modes) rigid += m.freq_hz < 1e-2;
  EXPECT_EQ(rigid, 4);
}

TEST(AnalyticBeam, FreeFreeMeshConvergence) {
  // Cubic (Hermite/Timoshenko interdependent) elements converge like h^4 in
  // frequency. Against a 320-element solution of the same discrete model,
  // the error of modes 2-4 must fall by 16x per mesh doubling (accept 12-20x)
  // in the asymptotic range (10 -> 20 -> 40 elements).
  const double L = 1.0, d = 0.002;
  const double band = 2.0 * FreeFreeEulerBernoulliHz(3, L, d);
  std::vector<double> ref = DistinctFrequencies(
      SolveAtZero(RotorModel(UniformShaft(L, d, 320, MassModel::kConsistent)), band), 1e-2);
  ASSERT_GE(ref.size(), 4u);
  std::vector<std::vector<double>> err;
  for (int ne : {10, 20, 40}) {
    RotorModel model(UniformShaft(L, d, ne, MassModel::kConsistent));
    std::vector<double> f = DistinctFrequencies(SolveAtZero(model, band), 1e-2);
    ASSERT_GE(f.size(), 4u);
    err.push_back({});
    for (int n = 1; n < 4; ++n) err.back().push_back(f[n] / ref[n] - 1.0);
  }
  for (int n = 0; n < 3; ++n) {
    EXPECT_GT(err[0][n], 0.0);  // consistent mass: upper bounds (Rayleigh-Ritz)
    for (int level = 0; level < 2; ++level) {
      const double ratio = err[level][n] / err[level + 1][n];
      EXPECT_GT(ratio, 12.0) << "mode " << n + 2 << " level " << level;
      EXPECT_LT(ratio, 20.0) << "mode " << n + 2 << " level " << level;
    }
  }
}

// ---------------------------------------------------------------- (b)
// Timoshenko: rho A w'' = kGA (w'' - psi')..., rho I psi'' = EI psi'' + kGA (w' - psi).
// With w = W sin kz, psi = P cos kz:
//   (kGA k^2 - rho A w^2) W - kGA k P = 0
//   -kGA k W + (EI k^2 + kGA - rho I w^2) P = 0
// -> rho A rho I w^4 - [rho A (EI k^2 + kGA) + rho I kGA k^2] w^2 + kGA EI k^4 = 0.
double TimoshenkoSimplySupportedHz(int n, double L, double d) {
  const double A = kPi * d * d / 4, I = kPi * std::pow(d, 4) / 64;
  const double G = kE / (2 * (1 + kNu));
  const double kappa = 6 * (1 + kNu) / (7 + 6 * kNu);  // Cowper, solid circle
  const double kGA = kappa * G * A, k = n * kPi / L;
  const double a = kRho * A * kRho * I;
  const double b = -(kRho * A * (kE * I * k * k + kGA) + kRho * I * kGA * k * k);
  const double c = kGA * kE * I * std::pow(k, 4);
  const double w2 = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);  // lower branch
  return std::sqrt(w2) / (2 * kPi);
}

double EulerBernoulliSimplySupportedHz(int n, double L, double d) {
  const double A = kPi * d * d / 4, I = kPi * std::pow(d, 4) / 64;
  const double k = n * kPi / L;
  return k * k * std::sqrt(kE * I / (kRho * A)) / (2 * kPi);
}

TEST(AnalyticBeam, ThickSimplySupportedBeamMatchesTimoshenkoTheory) {
  const double L = 1.0, d = 0.2;  // L/d = 5: thick
  const int ne = 60;
  RotorModelSpec spec = UniformShaft(L, d, ne, MassModel::kConsistent, false);
  spec.constraints.push_back({0, {true, true, false, false}});
  spec.constraints.push_back({ne, {true, true, false, false}});
  RotorModel model(spec);
  ModalResult r = SolveAtZero(model, 1.2 * TimoshenkoSimplySupportedHz(3, L, d));
  std::vector<double> f = DistinctFrequencies(r, 1.0);
  ASSERT_GE(f.size(), 3u);
  for (int n = 1; n <= 3; ++n) {
    const double exact = TimoshenkoSimplySupportedHz(n, L, d);
    EXPECT_NEAR(f[n - 1] / exact, 1.0, 1e-3) << "mode " << n;
    // Euler-Bernoulli would miss them by far more than the tolerance.
    const double eb = EulerBernoulliSimplySupportedHz(n, L, d);
    EXPECT_GT(eb / exact - 1.0, 0.02 * n) << "mode " << n;
  }
}

// ---------------------------------------------------------------- (c)
TEST(AnalyticRotor, RigidDiskOnIsotropicSpringsWhirl) {
  // A disk (m, Id, Ip) at the centre of a shaft of span 2a on springs k at
  // both ends. The shaft is made 1e6x stiffer and 1e9x lighter than steel, so
  // the rotor is rigid and its mass is the disk's (effects < 1e-6 relative).
  const double a = 0.2, k = 1e6, m = 20.0, Id = 0.3, Ip = 0.5;
  RotorModelSpec spec;
  spec.materials.push_back({"rigid", kE * 1e6, kE * 1e6 / 2.6, kRho * 1e-9});
  BodySpec b;
  b.name = "rotor";
  b.spinning = true;
  b.sections.push_back({2 * a, 0.05, 0.0, 0, 2, 0.0, 0.0});
  spec.bodies.push_back(b);
  spec.disks.push_back({1, m, Id, Ip});
  for (int node : {0, 2}) {
    SpringSpec s;
    s.name = "k" + std::to_string(node);
    s.node_i = node;
    s.k = Eigen::Matrix2d::Identity() * k;
    spec.springs.push_back(s);
  }
  RotorModel model(spec);
  ModalOptions o;
  o.max_frequency_hz = 1000.0;
  ModalSolver solver(model, o);
  for (double rpm : {0.0, 5000.0, 20000.0}) {
    const double W = RpmToRadPerSec(rpm);
    ModalResult r = solver.Solve(W);
    const double wt = std::sqrt(2 * k / m);
    const double disc = std::sqrt(Ip * Ip * W * W + 4 * Id * 2 * k * a * a);
    const double wf = (Ip * W + disc) / (2 * Id), wb = (-Ip * W + disc) / (2 * Id);
    auto near = [&](double w, Whirl whirl) {
      for (const auto& md : r.modes)
        if (std::abs(md.lambda.imag() / w - 1.0) < 1e-6 && (rpm == 0 || md.whirl == whirl))
          return true;
      return false;
    };
    EXPECT_TRUE(near(wt, Whirl::kForward)) << rpm << " rpm translation fwd";
    EXPECT_TRUE(near(wt, Whirl::kBackward)) << rpm << " rpm translation bwd";
    EXPECT_TRUE(near(wf, Whirl::kForward)) << rpm << " rpm tilt forward " << wf;
    EXPECT_TRUE(near(wb, Whirl::kBackward)) << rpm << " rpm tilt backward " << wb;
  }
}

// ---------------------------------------------------------------- (d)
RotorModelSpec TestRotor(MassModel mm) {
  // Stepped shaft with two disks on anisotropic damped bearings, a stator ring
  // connected through a spring: exercises every element type.
  RotorModelSpec spec;
  spec.materials.push_back({"steel", kE, kE / 2.6, kRho});
  BodySpec shaft;
  shaft.name = "shaft";
  shaft.spinning = true;
  shaft.mass_model = mm;
  shaft.sections.push_back({0.2, 0.05, 0.0, 0, 4, 0.0, 0.0});
  shaft.sections.push_back({0.4, 0.08, 0.02, 0, 8, 0.0, 0.0});
  shaft.sections.push_back({0.2, 0.05, 0.0, 0, 4, 0.0, 0.0});
  BodySpec stator;
  stator.name = "stator";
  stator.mass_model = mm;
  stator.sections.push_back({0.8, 0.3, 0.25, 0, 8, 0.0, 0.0});
  spec.bodies = {shaft, stator};
  spec.disks.push_back({
      6,
      15.0,
      0.08,
      0.15,
  });
  spec.disks.push_back({12, 8.0, 0.05, 0.09});
  SpringSpec b1, b2, mount;
  b1.name = "b1";
  b1.node_i = 2;
  b1.node_j = 19;
  b1.k << 2e7, 1e6, -1e6, 3e7;
  b1.c << 800, 0, 0, 1200;
  b2 = b1;
  b2.name = "b2";
  b2.node_i = 14;
  b2.node_j = 23;
  mount.name = "mount";
  mount.node_i = 17;
  mount.k = Eigen::Matrix2d::Identity() * 5e7;
  mount.c = Eigen::Matrix2d::Identity() * 300;
  mount.k_tilt = 1e5;
  SpringSpec mount2 = mount;
  mount2.name = "mount2";
  mount2.node_i = 25;
  spec.springs = {b1, b2, mount, mount2};
  return spec;
}

class InvariantsTest : public ::testing::TestWithParam<MassModel> {};

TEST_P(InvariantsTest, MatrixPropertiesAndBackwardErrors) {
  RotorModel model(TestRotor(GetParam()));
  const Eigen::MatrixXd M = Eigen::MatrixXd(model.M()), K = Eigen::MatrixXd(model.K()),
                        G = Eigen::MatrixXd(model.G()), Ke = Eigen::MatrixXd(model.KElements());
  EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * M.cwiseAbs().maxCoeff());
  EXPECT_LT((Ke - Ke.transpose()).cwiseAbs().maxCoeff(), 1e-14 * Ke.cwiseAbs().maxCoeff());
  EXPECT_LT((G + G.transpose()).cwiseAbs().maxCoeff(), 1e-14 * G.cwiseAbs().maxCoeff());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> me(M), ke(Ke);
  EXPECT_GT(me.eigenvalues().minCoeff(), 0.0);  // M positive definite
  EXPECT_GT(ke.eigenvalues().minCoeff(), -1e-12 * ke.eigenvalues().maxCoeff());  // K_elements PSD
  (void)K;
  ModalOptions o;
  o.max_frequency_hz = 3000.0;
  ModalSolver solver(model, o);
  for (double rpm : {0.0, 3000.0, 12000.0, 30000.0}) {
    ModalResult r = solver.Solve(RpmToRadPerSec(rpm));
    ASSERT_TRUE(r.ok);
    ASSERT_GT(r.modes.size(), 8u);
    for (const auto& m : r.modes) {
      EXPECT_TRUE(m.refined) << rpm << " rpm, " << m.freq_hz << " Hz";
      EXPECT_LT(m.backward_error, 1e-13) << rpm << " rpm, " << m.freq_hz << " Hz";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(MassModels, InvariantsTest,
                         ::testing::Values(MassModel::kConsistent, MassModel::kLumped));

TEST(Critical, CampbellCrossingMatchesSynchronousProblem) {
  // Undamped rotor: the 1X crossings found on the Campbell diagram must equal
  // the exact synchronous critical speeds of K v = Omega^2 (M - jG) v.
  RotorModelSpec spec = TestRotor(MassModel::kConsistent);
  for (auto& s : spec.springs) {
    s.c.setZero();
    s.k(0, 1) = s.k(1, 0) = 0.0;  // symmetric K for the Hermitian reference
  }
  RotorModel model(spec);
  ModalOptions o;
  o.max_frequency_hz = 800.0;
  ModalSolver solver(model, o);
  CampbellOptions co;
  for (int i = 0; i <= 20; ++i) co.speeds.push_back(RpmToRadPerSec(2500.0 * i));
  CampbellResult c = Campbell(solver, co);
  std::vector<CriticalSpeed> cs = CriticalSpeeds(solver, c, {1});
  ASSERT_GE(cs.size(), 2u);
  // Reference: the UCS solver at the bearings' own stiffness is the same model
  // only if the varied springs are isotropic; instead solve the synchronous
  // problem directly here on the full model (dense, small).
  const Eigen::MatrixXd M = Eigen::MatrixXd(model.Restrict(model.M()));
  const Eigen::MatrixXd K = Eigen::MatrixXd(model.Restrict(model.K()));
  const Eigen::MatrixXd G = Eigen::MatrixXd(model.Restrict(model.G()));
  // K v = W^2 (M - jG) v  <=>  (M - jG) v = mu K v, mu = 1/W^2; K SPD here.
  Eigen::MatrixXcd B =
      M.cast<std::complex<double>>() - std::complex<double>(0, 1) * G.cast<std::complex<double>>();
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  ASSERT_EQ(llt.info(), Eigen::Success);
  Eigen::MatrixXd Linv = llt.matrixL().solve(Eigen::MatrixXd::Identity(K.rows(), K.cols()));
  Eigen::MatrixXcd H =
      Linv.cast<std::complex<double>>() * B * Linv.transpose().cast<std::complex<double>>();
  HermitianEigenResult he = HermitianEigen(H);
  ASSERT_EQ(he.info, 0);
  std::vector<double> exact;
  for (long j = he.values.size() - 1; j >= 0; --j)
    if (he.values(j) > 0 && 1.0 / std::sqrt(he.values(j)) <= co.speeds.back())
      exact.push_back(1.0 / std::sqrt(he.values(j)));
  ASSERT_EQ(exact.size(), cs.size());
  for (size_t i = 0; i < cs.size(); ++i) {
    EXPECT_TRUE(cs[i].converged);
    EXPECT_NEAR(cs[i].speed / exact[i], 1.0, 1e-7)
        << "critical speed " << i << " mode " << cs[i].mode << " " << ToString(cs[i].whirl)
        << " at " << RadPerSecToRpm(cs[i].speed) << " rpm vs " << RadPerSecToRpm(exact[i]);
  }
}

// ---------------------------------------------------------------- (e)
TEST(OverFineMesh, LowModesAgreeWithCoarseMeshAndGeneralisedSolve) {
  // Tube 120 mm OD / 80 mm ID, 1.2 m long, on bearings; fine mesh: 2 mm
  // elements (1/60 of the diameter) - the hostile case of the design notes.
  auto make = [](int ne, MassModel mm) {
    RotorModelSpec spec = UniformShaft(1.2, 0.12, ne, mm, true, 0.08);
    for (int node : {ne / 6, ne - ne / 6}) {
      SpringSpec s;
      s.name = "b" + std::to_string(node);
      s.node_i = node;
      s.k = Eigen::Matrix2d::Identity() * 5e7;
      spec.springs.push_back(s);
    }
    return spec;
  };
  const double band = 2500.0;
  RotorModel fine(make(600, MassModel::kConsistent));
  ASSERT_FALSE(fine.warnings().empty());  // short-element warning
  EXPECT_NE(fine.warnings()[0].find("shorter than"), std::string::npos);

  ModalResult rf = SolveAtZero(fine, band);
  std::vector<double> ff = DistinctFrequencies(rf, 1.0);
  ASSERT_GE(ff.size(), 4u);

  // Symmetric generalised solve of the same fine mesh at Omega = 0.
  const Eigen::MatrixXd M = Eigen::MatrixXd(fine.Restrict(fine.M()));
  const Eigen::MatrixXd K = Eigen::MatrixXd(fine.Restrict(fine.K()));
  SymmetricEigenResult ge = SymmetricGeneralizedEigen(K, M);
  ASSERT_EQ(ge.info, 0);
  for (size_t i = 0; i < 4; ++i) {
    const double ref = std::sqrt(ge.values(2 * i)) / (2 * kPi);
    EXPECT_NEAR(ff[i] / ref, 1.0, 1e-8) << "mode " << i + 1;
  }

  // Coarse meshes of 12, 24 and 48 elements (0.8 to 0.2 diameters):
  // Richardson extrapolation with the observed order (shear makes the
  // interdependent-interpolation element converge like h^2 here, h^4 in the
  // slender limit). The fine mesh must sit within the error estimate of the
  // 48-element mesh of the extrapolated value.
  auto coarse = [&](int ne) {
    return DistinctFrequencies(SolveAtZero(RotorModel(make(ne, MassModel::kConsistent)), band),
                               1.0);
  };
  std::vector<double> f12 = coarse(12), f24 = coarse(24), f48 = coarse(48);
  for (size_t i = 0; i < 4; ++i) {
    const double r = (f12[i] - f24[i]) / (f24[i] - f48[i]);
    ASSERT_GT(r, 3.0) << "mode " << i + 1;  // at least h^1.6 convergence
    const double extrapolated = f48[i] - (f24[i] - f48[i]) / (r - 1.0);
    const double estimate = std::abs(f48[i] - extrapolated);
    EXPECT_LT(std::abs(ff[i] - extrapolated), estimate)
        << "mode " << i + 1 << ": fine " << ff[i] << " f48 " << f48[i] << " extrapolated "
        << extrapolated;
  }

  // At speed, with gyroscopics: lowest forward/backward modes of the fine
  // lumped-mass mesh (tiny rotary inertias: M^-1 K is ~1e13) still agree with
  // the coarse lumped mesh, and every pair is refined to machine precision.
  RotorModel fine_l(make(600, MassModel::kLumped));
  RotorModel coarse_l(make(60, MassModel::kLumped));
  ModalOptions o;
  o.max_frequency_hz = band;
  ModalSolver sf(fine_l, o), sc(coarse_l, o);
  const double W = RpmToRadPerSec(30000.0);
  ModalResult a = sf.Solve(W), b = sc.Solve(W);
  ASSERT_GE(a.modes.size(), 8u);
  ASSERT_GE(b.modes.size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(a.modes[i].lambda.imag() / b.modes[i].lambda.imag(), 1.0, 2e-3) << i;
    EXPECT_EQ(a.modes[i].whirl, b.modes[i].whirl) << i;
    EXPECT_LT(a.modes[i].backward_error, 1e-13) << i;
  }
}

}  // namespace
}  // namespace ambsynth
