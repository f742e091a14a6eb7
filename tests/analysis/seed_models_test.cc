// Example models of the seed papers (studies/seesaw000_openloop.yaml and
// studies/overhung001_{3,5}disk_openloop.yaml): golden values of these representative models, an
// independent rebuild of the paper's lumped model, and the comparison with the papers' tables at
// the tolerances the model files' headers claim (configs/rotors/seesaw000.yaml,
// configs/rotors/overhung001_*.yaml).
//
// Provenance tags used below:
// - [golden]: output of this ambsynth model (the study as committed), recorded when the model was
//   made and asserted at rtol 1e-6. A regression value, NOT a paper value.
// - [000 Lnnn]: quoted from the `000` seed text (thesis), line nnn.
// - [001 Lnnn]: quoted from the `001` seed text (paper), line nnn.
// - [assumed]: an assumption stated in the model file's header.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/modal.h"
#include "ambsynth/core/units.h"
#include "ambsynth/rotor/rotor_model.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::SourcePath;

constexpr double kGoldenRtol = 1e-6;

::testing::AssertionResult RelNear(double actual, double expected, double rtol) {
  const double err = std::abs(actual - expected) / std::abs(expected);
  if (err <= rtol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << actual << " vs " << expected << ": relative difference " << err << " > " << rtol;
}

double RelDiff(double actual, double reference) { return (actual - reference) / reference; }

// ---------------------------------------------------------------------------------------------
// 000: pinned see-saw beam.
// ---------------------------------------------------------------------------------------------

const char* kSeesawStudy = "studies/seesaw000_openloop.yaml";

struct SeesawModes {
  std::vector<Mode> rigid;      // entries below 1 Hz
  std::vector<double> flex_hz;  // the others, ascending
  int nodes = 0;
};

SeesawModes SolveSeesaw() {
  const Study st = LoadStudy(SourcePath(kSeesawStudy));
  const RotorModel model(st.model);
  const ModalSolver solver(model, MakeModalOptions(st, st.modal.max_frequency_hz));
  const ModalResult r = solver.Solve(st.modal.speeds.at(0));
  EXPECT_TRUE(r.ok) << r.message;
  SeesawModes out;
  out.nodes = model.nodes();
  for (const Mode& m : r.modes) {
    if (m.freq_hz < 1.0) {
      out.rigid.push_back(m);
    } else {
      out.flex_hz.push_back(m.freq_hz);
    }
  }
  return out;
}

TEST(SeedSeesaw000, ModelIsTheQuotedBar) {
  const Study st = LoadStudy(SourcePath(kSeesawStudy));
  const RotorModel model(st.model);
  EXPECT_EQ(model.nodes(), 81);  // "81 nodes" [000 L206-208]
  // y and pitch free at 81 nodes, minus the pin's y: 161 (the thesis's 2 DOF per node, L314).
  EXPECT_EQ(model.free_dofs().size(), 161u);
  // Mass of the quoted 0.5 x 0.04 x 0.003 m bar at 7700 kg/m^3 [000 L208-212] = 0.462 kg. The
  // thesis quotes 0.9394 kg (L212), which this model does NOT have (see the header). rtol 1e-5: the
  // diameter and the added mass in the file are rounded to 7 digits.
  EXPECT_TRUE(RelNear(model.BodyMass(0), 7700.0 * 0.5 * 0.04 * 0.003, 1e-5));
}

// [golden] Flexible modes below 1000 Hz, Hz (seesaw000.yaml header table, column "this model").
const std::vector<double> kSeesawGoldenHz = {40.48061286, 177.3987713, 253.3871795, 574.1346426,
                                             708.3942509};

TEST(SeedSeesaw000, GoldenFrequencies) {
  const SeesawModes m = SolveSeesaw();
  ASSERT_EQ(m.flex_hz.size(), kSeesawGoldenHz.size());
  for (size_t k = 0; k < kSeesawGoldenHz.size(); ++k)
    EXPECT_TRUE(RelNear(m.flex_hz[k], kSeesawGoldenHz[k], kGoldenRtol))
        << "flexible mode " << k + 1;

  // The rigid pitch mode (0 Hz, [000 L266]). ambsynth reports it as one or two entries: a round-off
  // pair of real eigenvalues +-eps. Each must be a zero eigenvalue (|lambda| far below the first
  // flexible omega) with the pitch shape: y(1) = -y(81), y(41) = 0.
  ASSERT_GE(m.rigid.size(), 1u);
  ASSERT_LE(m.rigid.size(), 2u);
  const double w1 = 2.0 * kPi * kSeesawGoldenHz[0];
  for (const Mode& r : m.rigid) {
    EXPECT_LT(std::abs(r.lambda), 1e-4 * w1);
    const auto y = [&](int node) { return r.shape(kDofPerNode * (node - 1) + kDofY); };
    EXPECT_NEAR(std::abs(y(1)), 1.0, 1e-9);
    EXPECT_LT(std::abs(y(1) + y(81)), 1e-6);
    EXPECT_LT(std::abs(y(41)), 1e-9);
  }
}

// The model is the bar the text describes: continuum Euler-Bernoulli frequencies of the half-beams
// (symmetric modes clamped-free, antisymmetric pinned-free, half length 0.25 m), with EI = 210e9 *
// 0.04 * 0.003^3 / 12 and m' = 7700 * 0.04 * 0.003 [000 L208-212]. The FE model sits 0.03-0.3 %
// below (shear, rotary inertia, 80 elements with lumped added mass); the header claims agreement
// within 0.5 %.
TEST(SeedSeesaw000, AgreesWithContinuumEulerBernoulli) {
  const double EI = 210e9 * 0.04 * std::pow(0.003, 3) / 12.0;
  const double mass_per_length = 7700.0 * 0.04 * 0.003;
  const double l = 0.25;
  // beta*l roots: clamped-free 1.875104, 4.694091, 7.854757; pinned-free 3.926602, 7.068583
  // (standard tables), in ascending order of frequency.
  const std::vector<double> beta_l = {1.875104069, 3.926602312, 4.694091133, 7.068582745,
                                      7.854757438};
  const SeesawModes m = SolveSeesaw();
  ASSERT_EQ(m.flex_hz.size(), beta_l.size());
  for (size_t k = 0; k < beta_l.size(); ++k) {
    const double f = beta_l[k] * beta_l[k] / (2.0 * kPi * l * l) * std::sqrt(EI / mass_per_length);
    EXPECT_LT(std::abs(RelDiff(m.flex_hz[k], f)), 0.005)
        << "mode " << k + 2 << ": " << m.flex_hz[k] << " Hz vs continuum " << f << " Hz";
  }
}

// Thesis Table 2.1 (ANSYS) [000 L219-258]: 78.9, 171.4, 479.0, 622.7 Hz for modes 2-5. The header's
// honest statement: modes 3 and 5 are within 3.5 % / 7.8 %; modes 2 and 4 come out at about half
// (-48.7 %, -47.1 %). The model does NOT reproduce the table; this test keeps that statement true.
TEST(SeedSeesaw000, ComparisonWithThesisTable21) {
  const std::vector<double> table21 = {78.9, 171.4, 479.0, 622.7};
  const SeesawModes m = SolveSeesaw();
  ASSERT_GE(m.flex_hz.size(), 4u);
  EXPECT_LT(std::abs(RelDiff(m.flex_hz[1], table21[1])), 0.04);  // mode 3: +3.5 %
  EXPECT_LT(std::abs(RelDiff(m.flex_hz[3], table21[3])), 0.08);  // mode 5: -7.8 %
  EXPECT_LT(RelDiff(m.flex_hz[0], table21[0]), -0.45);           // mode 2: -48.7 %
  EXPECT_LT(RelDiff(m.flex_hz[2], table21[2]), -0.45);           // mode 4: -47.1 %
  // Five flexible modes below 1000 Hz; the thesis designed for four (L163): a 5th is not in the
  // table.
  EXPECT_EQ(m.flex_hz.size(), 5u);
}

// ---------------------------------------------------------------------------------------------
// 001: overhung rotor, 3-disk and 5-disk lumped models.
// ---------------------------------------------------------------------------------------------

const char* k3DiskStudy = "studies/overhung001_3disk_openloop.yaml";
const char* k5DiskStudy = "studies/overhung001_5disk_openloop.yaml";

struct Criticals {
  std::vector<double> fw_rpm, bw_rpm;  // ascending
  int campbell_branches = 0;
  bool all_converged = true;
  int mixed = 0;
};

Criticals RunCriticals(const Study& st) {
  const RotorModel model(st.model);
  const ModalSolver solver(model, MakeModalOptions(st, st.campbell.max_frequency_hz));
  CampbellOptions co;
  co.speeds = st.campbell.speeds;
  co.mac_threshold = st.campbell.mac_threshold;
  const CampbellResult c = Campbell(solver, co);
  const std::vector<CriticalSpeed> cs = CriticalSpeeds(solver, c, st.critical_speeds.harmonics);
  Criticals out;
  out.campbell_branches = c.mode_count;
  for (const CriticalSpeed& s : cs) {
    out.all_converged = out.all_converged && s.converged;
    if (s.whirl == Whirl::kForward) {
      out.fw_rpm.push_back(RadPerSecToRpm(s.speed));
    } else if (s.whirl == Whirl::kBackward) {
      out.bw_rpm.push_back(RadPerSecToRpm(s.speed));
    } else {
      ++out.mixed;
    }
  }
  return out;
}

// Imaginary parts (rad/s) of the modes at 0 rpm, and whether each consecutive pair is backward +
// forward.
std::vector<double> RestFrequencies(const Study& st, bool* pairs_ok) {
  const RotorModel model(st.model);
  const ModalSolver solver(model, MakeModalOptions(st, st.modal.max_frequency_hz));
  const ModalResult r = solver.Solve(0.0);
  std::vector<double> w;
  *pairs_ok = r.ok && r.modes.size() % 2 == 0;
  for (size_t k = 0; k + 1 < r.modes.size(); k += 2) {
    *pairs_ok =
        *pairs_ok && r.modes[k].whirl == Whirl::kBackward &&
        r.modes[k + 1].whirl == Whirl::kForward &&
        std::abs(r.modes[k].lambda - r.modes[k + 1].lambda) <= 1e-9 * std::abs(r.modes[k].lambda);
    w.push_back(r.modes[k].lambda.imag());
  }
  return w;
}

// Independent rebuild of the paper's lumped model (eq. 7 element stiffness, diagonal M, journals at
// zero displacement), one plane: DOFs (R_i, beta_i) per node, journal R removed. Synchronous whirl
// of an axisymmetric rotor at omega = Omega: tilt inertia J_t - J_p (forward) or J_t + J_p
// (backward).
struct LumpedRotor {
  double EI = 0.0;
  std::vector<double> L, m, Jt, Jp;
  std::vector<int> journals;  // 0-based paper node indices
};

// Eq. 7 [001 L183-201]: EI/L^3 [12 6L -12 6L; 6L 4L^2 -6L 2L^2; ...] on (R_i, beta_i, R_j, beta_j),
// assembled over the spans (eq. 8), full (journal DOFs included).
Eigen::MatrixXd PaperStiffness(const LumpedRotor& p) {
  const int n = static_cast<int>(p.m.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (int e = 0; e + 1 < n; ++e) {
    const double L = p.L[e];
    Eigen::Matrix4d k;
    // clang-format off
    k <<     12,  6 * L,       -12,  6 * L,
          6 * L,  4 * L * L, -6 * L, 2 * L * L,
            -12, -6 * L,        12, -6 * L,
          6 * L,  2 * L * L, -6 * L, 4 * L * L;
    // clang-format on
    K.block<4, 4>(2 * e, 2 * e) += p.EI / (L * L * L) * k;
  }
  return K;
}

// whirl: 0 at rest (no gyroscopics), +1 forward, -1 backward synchronous. Returns rad/s, ascending.
std::vector<double> ReferenceFrequencies(const LumpedRotor& p, int whirl) {
  const int n = static_cast<int>(p.m.size());
  const Eigen::MatrixXd K = PaperStiffness(p);
  Eigen::VectorXd M(2 * n);
  for (int i = 0; i < n; ++i) {
    M(2 * i) = p.m[i];
    M(2 * i + 1) = p.Jt[i] - whirl * p.Jp[i];
  }
  std::vector<int> keep;
  for (int d = 0; d < 2 * n; ++d)
    if (d % 2 == 1 || std::find(p.journals.begin(), p.journals.end(), d / 2) == p.journals.end())
      keep.push_back(d);
  const int nk = static_cast<int>(keep.size());
  Eigen::MatrixXd Kr(nk, nk), Mr = Eigen::MatrixXd::Zero(nk, nk);
  for (int i = 0; i < nk; ++i) {
    Mr(i, i) = M(keep[i]);
    for (int j = 0; j < nk; ++j) Kr(i, j) = K(keep[i], keep[j]);
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ge(Kr, Mr);
  std::vector<double> w;
  for (int i = 0; i < nk; ++i) w.push_back(std::sqrt(ge.eigenvalues()(i)));
  return w;
}

// Static deflection of the overhung disk R1Y with the rotor resting on the back-up bearings
// (journals at -0.7 / +0.7 mm) under gravity [001 L733-746]: the evidence for E = 70 GPa in the
// header.
double StaticTipDeflection(const LumpedRotor& p) {
  const int n = static_cast<int>(p.m.size());
  const Eigen::MatrixXd K = PaperStiffness(p);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2 * n), u = Eigen::VectorXd::Zero(2 * n);
  for (int i = 0; i < n; ++i) f(2 * i) = -9.81 * p.m[i];
  u(2 * p.journals[0]) = -0.0007;
  u(2 * p.journals[1]) = +0.0007;
  std::vector<int> free;
  for (int d = 0; d < 2 * n; ++d)
    if (d != 2 * p.journals[0] && d != 2 * p.journals[1]) free.push_back(d);
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd A(nf, nf);
  Eigen::VectorXd b(nf);
  for (int i = 0; i < nf; ++i) {
    b(i) = f(free[i]) - K.row(free[i]).dot(u);
    for (int j = 0; j < nf; ++j) A(i, j) = K(free[i], free[j]);
  }
  const Eigen::VectorXd x = A.ldlt().solve(b);
  return x(0);  // free[0] is R1
}

// The paper's 3-disk model. m, J_t1, J_t2: Table 1 [001 L656-666]; J_t3 = 7.9e-5 (OCR "7.9 x
// 10^-9") [assumed]; EI = 70e9 [assumed] * 1.4e-9 (Table 3, L812-845); lengths 0.334 = L1 + L2,
// 0.168 = L3 + L4 [assumed, from Table 3]; J_p = m r^2 / 2 [assumed]; journals: paper nodes 2, 3
// [001 L448-458].
LumpedRotor Paper3Disk(double E = 70e9) {
  LumpedRotor p;
  p.EI = E * 1.4e-9;
  p.L = {0.334, 0.168};
  p.m = {0.228, 0.192, 0.130};
  p.Jt = {0.000638, 0.000657, 7.9e-5};
  p.Jp = {1.4364e-4, 1.2715e-5, 9.561e-6};
  p.journals = {1, 2};
  return p;
}

// The paper's 5-disk model. L, m2, m5, J_t1..3, J_t5: Table 3 [001 L812-845]; m1 = .197, m3 =
// .1455, m4 = .031, J_t4 = 7.291e-5 [assumed, inferred from Table 1 and the lumping rules]; EI, J_p
// as above; journals: paper nodes 3, 5 [001 L766-767].
LumpedRotor Paper5Disk(double E = 70e9) {
  LumpedRotor p;
  p.EI = E * 1.4e-9;
  p.L = {0.167, 0.167, 0.084, 0.084};
  p.m = {0.197, 0.062, 0.1455, 0.031, 0.1145};
  p.Jt = {0.000349, 0.000578, 0.00033, 7.291e-5, 0.000042};
  p.Jp = {1.4298e-4, 1.309e-6, 1.1734e-5, 6.54e-7, 9.234e-6};
  p.journals = {2, 4};
  return p;
}

// [golden] 1X critical speeds of studies/overhung001_3disk_openloop.yaml, rpm.
const std::vector<double> k3DiskGoldenFw = {1422.109811, 13474.99297, 21136.38913};
const std::vector<double> k3DiskGoldenBw = {1408.139784, 11062.03019, 20201.10088};
// [golden] its modes at rest, rad/s (each a backward/forward pair).
const std::vector<double> k3DiskGoldenRest = {148.1881057, 1266.277767, 2156.376333, 5529.589488};
// Table 2 [001 L668-680], rpm (the rpm column; FW(1)'s "148 rad/sec" disagrees with its 1429 rpm).
const std::vector<double> kTable2Fw = {1429, 13254, 21075};
const std::vector<double> kTable2Bw = {1416, 11220, 20302};

// [golden] 1X critical speeds of studies/overhung001_5disk_openloop.yaml, rpm.
const std::vector<double> k5DiskGoldenFw = {1489.991676, 13848.07405, 22212.96533, 35803.32327,
                                            40884.56842};
const std::vector<double> k5DiskGoldenBw = {1474.355379, 11328.60747, 21048.66698, 32559.35462,
                                            36242.56404};
// [golden] its modes at rest below 1000 Hz, rad/s (each a backward/forward pair).
const std::vector<double> k5DiskGoldenRest = {155.2090295, 1302.642675, 2255.049752,
                                              3563.310677, 3905.104572, 6235.02869};
// Table 4 [001 L847-883], rpm.
const std::vector<double> kTable4Fw = {1490, 13598, 22078, 35237, 40298};
const std::vector<double> kTable4Bw = {1471, 11488, 21123, 32754, 36478};

void ExpectAllNear(const std::vector<double>& actual, const std::vector<double>& expected,
                   double rtol, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (size_t k = 0; k < expected.size(); ++k)
    EXPECT_TRUE(RelNear(actual[k], expected[k], rtol)) << what << " " << k + 1;
}

TEST(SeedOverhung001, ThreeDiskGolden) {
  const Study st = LoadStudy(SourcePath(k3DiskStudy));
  const Criticals c = RunCriticals(st);
  EXPECT_TRUE(c.all_converged);
  EXPECT_EQ(c.mixed, 0);
  EXPECT_EQ(c.campbell_branches, 8);  // 4 modes per plane [001 L703], forward and backward
  ExpectAllNear(c.fw_rpm, k3DiskGoldenFw, kGoldenRtol, "FW");
  ExpectAllNear(c.bw_rpm, k3DiskGoldenBw, kGoldenRtol, "BW");
  bool pairs_ok = false;
  ExpectAllNear(RestFrequencies(st, &pairs_ok), k3DiskGoldenRest, kGoldenRtol, "rest");
  EXPECT_TRUE(pairs_ok);
}

TEST(SeedOverhung001, FiveDiskGolden) {
  const Study st = LoadStudy(SourcePath(k5DiskStudy));
  const Criticals c = RunCriticals(st);
  EXPECT_TRUE(c.all_converged);
  EXPECT_EQ(c.mixed, 0);
  EXPECT_EQ(c.campbell_branches, 12);  // 6 modes per plane below 1500 Hz, forward and backward
  ExpectAllNear(c.fw_rpm, k5DiskGoldenFw, kGoldenRtol, "FW");
  ExpectAllNear(c.bw_rpm, k5DiskGoldenBw, kGoldenRtol, "BW");
  bool pairs_ok = false;
  ExpectAllNear(RestFrequencies(st, &pairs_ok), k5DiskGoldenRest, kGoldenRtol, "rest");
  EXPECT_TRUE(pairs_ok);
}

// The ambsynth models (massless Timoshenko spans with shear_coefficient 1e12, extra massless nodes,
// pinned journals) are the paper's lumped models: without the alpha dampers, the critical speeds
// and the frequencies at rest equal those of the independent rebuild above to 1e-6.
void ExpectMatchesReference(const char* study, const LumpedRotor& p, size_t criticals_per_whirl,
                            size_t rest_modes) {
  Study st = LoadStudy(SourcePath(study));
  st.model.springs.clear();  // the alpha dampers: the reference is undamped
  const Criticals c = RunCriticals(st);
  const std::vector<double> fw = ReferenceFrequencies(p, +1), bw = ReferenceFrequencies(p, -1);
  ASSERT_EQ(c.fw_rpm.size(), criticals_per_whirl);
  ASSERT_EQ(c.bw_rpm.size(), criticals_per_whirl);
  ASSERT_LE(criticals_per_whirl, fw.size());
  for (size_t k = 0; k < c.fw_rpm.size(); ++k)
    EXPECT_TRUE(RelNear(RpmToRadPerSec(c.fw_rpm[k]), fw[k], 1e-6)) << "FW " << k + 1;
  for (size_t k = 0; k < c.bw_rpm.size(); ++k)
    EXPECT_TRUE(RelNear(RpmToRadPerSec(c.bw_rpm[k]), bw[k], 1e-6)) << "BW " << k + 1;
  bool pairs_ok = false;
  const std::vector<double> rest = RestFrequencies(st, &pairs_ok);
  const std::vector<double> ref = ReferenceFrequencies(p, 0);
  EXPECT_TRUE(pairs_ok);
  ASSERT_EQ(rest.size(), rest_modes);
  for (size_t k = 0; k < rest.size(); ++k)
    EXPECT_TRUE(RelNear(rest[k], ref[k], 1e-6)) << "rest " << k + 1;
}

TEST(SeedOverhung001, ThreeDiskIsThePapersLumpedModel) {
  ExpectMatchesReference(k3DiskStudy, Paper3Disk(), 3, 4);
}

TEST(SeedOverhung001, FiveDiskIsThePapersLumpedModel) {
  ExpectMatchesReference(k5DiskStudy, Paper5Disk(), 5, 6);
}

// Header claim: every critical speed is within 2 % of Table 2 / Table 4 (largest: 3-disk FW(2)
// +1.67 %, 5-disk FW(2) +1.84 %). Not within 1 %: the forward/backward split of mode 2 is wider
// than the paper's (our J_p is a geometric estimate, not a fit).
TEST(SeedOverhung001, ThreeDiskWithinTwoPercentOfTable2) {
  const Criticals c = RunCriticals(LoadStudy(SourcePath(k3DiskStudy)));
  ExpectAllNear(c.fw_rpm, kTable2Fw, 0.02, "FW vs Table 2");
  ExpectAllNear(c.bw_rpm, kTable2Bw, 0.02, "BW vs Table 2");
  EXPECT_GT(RelDiff(c.fw_rpm[1], kTable2Fw[1]), 0.01);   // FW(2) +1.67 %
  EXPECT_LT(RelDiff(c.bw_rpm[1], kTable2Bw[1]), -0.01);  // BW(2) -1.41 %
}

TEST(SeedOverhung001, FiveDiskWithinTwoPercentOfTable4) {
  const Criticals c = RunCriticals(LoadStudy(SourcePath(k5DiskStudy)));
  ExpectAllNear(c.fw_rpm, kTable4Fw, 0.02, "FW vs Table 4");
  ExpectAllNear(c.bw_rpm, kTable4Bw, 0.02, "BW vs Table 4");
  EXPECT_GT(RelDiff(c.fw_rpm[1], kTable4Fw[1]), 0.01);   // FW(2) +1.84 %
  EXPECT_LT(RelDiff(c.bw_rpm[1], kTable4Bw[1]), -0.01);  // BW(2) -1.39 %
}

// Header claim: E = 70 GPa, not the OCR'd 30 GPa of Table 3. (a) The paper's static initial state
// [001 L746] has R1Y = -.0039 m; 70 GPa gives -3.91 mm, 30 GPa -4.48 mm. (b) With 30 GPa, FW(1)
// falls about 35 % below Table 2's 1429 rpm.
TEST(SeedOverhung001, AluminiumModulusNotThirtyGPa) {
  EXPECT_NEAR(StaticTipDeflection(Paper3Disk(70e9)), -0.0039,
              0.00005);  // within the printed rounding
  EXPECT_LT(StaticTipDeflection(Paper3Disk(30e9)), -0.0044);
  const Criticals c30 =
      RunCriticals(LoadStudy(SourcePath(k3DiskStudy), {"model.materials.0.E=30 GPa"}));
  ASSERT_FALSE(c30.fw_rpm.empty());
  EXPECT_NEAR(RelDiff(c30.fw_rpm[0], kTable2Fw[0]), -0.35, 0.01);
}

}  // namespace
}  // namespace ambsynth

namespace ambsynth {
namespace {

// Regression: the 3-disk rotor as the paper's bare 3-node lumped model (one
// element per span, journals pinned) leaves a single node free to translate;
// mode tracking must still pair modes correctly (MAC includes rotations) and
// give the undamped critical speeds of the independent rebuild of the
// paper's lumped model (ReferenceFrequencies above) to 1e-6.
TEST(SeedOverhung001, BareThreeNodeModelTracksModes) {
  const char* text = R"(study: {name: three_node}
model:
  materials: [{name: shaft, E: 70 GPa, nu: 0.33, density: 1e-6 kg/m^3}]
  bodies:
    - name: rotor
      spinning: true
      mass: lumped
      sections:
        - {length: 334 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 1, shear_coefficient: 1e12}
        - {length: 168 mm, outer_diameter: 12.995396 mm, material: shaft, elements: 1, shear_coefficient: 1e12}
  disks:
    - {node: 1, mass: 0.228 kg, Id: 0.000638 kg*m^2, Ip: 1.4364e-4 kg*m^2}
    - {node: 2, mass: 0.192 kg, Id: 0.000657 kg*m^2, Ip: 1.2715e-5 kg*m^2}
    - {node: 3, mass: 0.130 kg, Id: 7.9e-5 kg*m^2, Ip: 9.561e-6 kg*m^2}
  constraints: [{node: 2, type: pinned}, {node: 3, type: pinned}]
analyses:
  campbell: {speeds: {from: 0 rpm, to: 30000 rpm, points: 61}, max_frequency: 1000 Hz}
  critical_speeds: {harmonics: [1]}
)";
  const Study st = ParseStudy(LoadConfigString(text, "three_node.yaml"), "three_node.yaml");
  const Criticals c = RunCriticals(st);
  EXPECT_TRUE(c.all_converged);
  EXPECT_EQ(c.mixed, 0);
  const std::vector<double> fw = ReferenceFrequencies(Paper3Disk(), +1);
  const std::vector<double> bw = ReferenceFrequencies(Paper3Disk(), -1);
  ASSERT_EQ(c.fw_rpm.size(), 3u);
  ASSERT_EQ(c.bw_rpm.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(RelNear(RpmToRadPerSec(c.fw_rpm[k]), fw[k], 1e-6)) << "FW " << k + 1;
    EXPECT_TRUE(RelNear(RpmToRadPerSec(c.bw_rpm[k]), bw[k], 1e-6)) << "BW " << k + 1;
  }
}

}  // namespace
}  // namespace ambsynth
