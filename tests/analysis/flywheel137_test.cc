// The representative 137-node flywheel of seed paper 002 (Lei & Palazzolo,
// J. Sound Vib. 314 (2008) 19-38; OCR text of the `002` seed, "Lnnn"
// = line in that file) and its open-loop study.
//
// Two kinds of numbers are asserted:
//  - paper values, with the tolerance the model header
//    (configs/rotors/flywheel137.yaml) claims for the match;
//  - "representative-model golden values": what this model gives today, with
//    tight tolerances, so that a change of the model or of the solver shows up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "ambsynth/analyses/ucs_map.h"
#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/modal.h"
#include "ambsynth/core/units.h"
#include "ambsynth/rotor/rotor_model.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

constexpr double kSpeed20k = 20000.0 * 2.0 * kPi / 60.0;  // rad/s; paper L68-69, L357

const Study& FlywheelStudy() {
  static const Study study =
      LoadStudy(ambsynth::testing::SourcePath("studies/flywheel137_openloop.yaml"));
  return study;
}

const SpringSpec& SpringNamed(const RotorModelSpec& spec, const std::string& name) {
  auto it = std::find_if(spec.springs.begin(), spec.springs.end(),
                         [&](const SpringSpec& s) { return s.name == name; });
  if (it == spec.springs.end()) throw std::runtime_error("no spring " + name);
  return *it;
}

// The paper's rigid-rotor check (L209-212): stator connected to ground and an
// artificially high Young's modulus. Here: every material's E and G x 1000 and
// all four DOFs of every stator node (1-71) fixed.
RotorModelSpec StiffGroundedSpec(const RotorModelSpec& base) {
  RotorModelSpec spec = base;
  for (MaterialSpec& m : spec.materials) {
    m.E *= 1000.0;
    m.G *= 1000.0;
  }
  for (int node = 0; node < 71; ++node) {
    ConstraintSpec c;
    c.node = node;
    c.fixed = {true, true, true, true};
    spec.constraints.push_back(c);
  }
  return spec;
}

ModalOptions Options(double max_frequency_hz) {
  return MakeModalOptions(FlywheelStudy(), max_frequency_hz);
}

void ExpectSmallBackwardErrors(const ModalResult& r) {
  ASSERT_TRUE(r.ok) << r.message;
  for (const Mode& m : r.modes) {
    EXPECT_LT(m.backward_error, 1e-10) << "mode at " << m.freq_hz << " Hz";
  }
}

TEST(Flywheel137, TopologyMatchesPaper) {
  const Study& st = FlywheelStudy();
  EXPECT_EQ(st.name, "flywheel137_openloop");
  RotorModel model(st.model);
  // L72-74 and L181-182: 137 nodes, 4 DOF per node, 548 DOF.
  EXPECT_EQ(model.nodes(), 137);
  EXPECT_EQ(model.dof(), 548);
  // Model header: nothing is fixed in the open-loop model (grounding is by springs).
  EXPECT_EQ(static_cast<int>(model.free_dofs().size()), 548);
  // L181-182: stator nodes 1-71, rotor 72-126, housing 127-137, in that order.
  ASSERT_EQ(st.model.bodies.size(), 3u);
  const char* names[3] = {"stator", "rotor", "housing"};
  const int first[3] = {1, 72, 127}, last[3] = {71, 126, 137};
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(st.model.bodies[b].name, names[b]);
    EXPECT_EQ(st.model.bodies[b].NodeCount(), last[b] - first[b] + 1);
    // L129-130: lumped mass.
    EXPECT_EQ(st.model.bodies[b].mass_model, MassModel::kLumped);
    for (int n = first[b]; n <= last[b]; ++n) EXPECT_EQ(model.node_info()[n - 1].body, b);
  }
  // L172-173: only the (inside-out composite) rotor spins.
  EXPECT_FALSE(st.model.bodies[0].spinning);
  EXPECT_TRUE(st.model.bodies[1].spinning);
  EXPECT_FALSE(st.model.bodies[2].spinning);

  // L192-193: 17,513 N/m (100 lb/in) to ground at stator nodes 2 and 70.
  for (auto [name, node] :
       {std::pair<const char*, int>{"endplate_left", 2}, {"endplate_right", 70}}) {
    const SpringSpec& s = SpringNamed(st.model, name);
    EXPECT_EQ(s.node_i, node - 1);
    EXPECT_LT(s.node_j, 0);
    EXPECT_NEAR(s.k(0, 0), 17513.0, 1.0);
    EXPECT_NEAR(s.k(1, 1), 17513.0, 1.0);
  }
  // L205-206: -875,634.5 N/m (-5000 lb/in) between stator 33 and rotor 98.
  const SpringSpec& mg = SpringNamed(st.model, "motor_generator");
  EXPECT_EQ(mg.node_i, 32);
  EXPECT_EQ(mg.node_j, 97);
  EXPECT_NEAR(mg.k(0, 0), -875634.5, 1.0);
  EXPECT_NEAR(mg.k(1, 1), -875634.5, 1.0);
  // L202-203: bearings stator 16 <-> rotor 81 and stator 51 <-> rotor 113. They are
  // magnetic bearings (configs/bearings/flywheel137_amb.yaml) whose equivalent PD
  // law (Kp = 6, Kd = 0.0002 s, L553) gives the Keff of L554-555 read as
  // 17,977 lb/in = 3.148255e6 N/m (model header); the bearing file's gains were
  // rounded to 4 digits, so within 0.01 %. Damping (Kd/Kp)(Keff + Ks) = 133.6 N s/m.
  ASSERT_EQ(st.bearings.size(), 2u);
  for (auto [name, ns, nr] :
       {std::tuple<const char*, int, int>{"brg_left", 16, 81}, {"brg_right", 51, 113}}) {
    const SpringSpec& s = SpringNamed(st.model, name);
    EXPECT_EQ(s.node_i, nr - 1);
    EXPECT_EQ(s.node_j, ns - 1);
    EXPECT_NEAR(s.k(0, 0), 3.148255e6, 1e-4 * 3.148255e6);
    EXPECT_NEAR(s.k(1, 1), s.k(0, 0), 1e-9);
    EXPECT_NEAR(s.k(0, 1), 0.0, 1e-9);
    // Hand value from the bearing file: Ki = mu0 N^2 A cos(a) i0 / ge^2 = 156.567 N/A,
    // c = Kd Gsen GPA Ki = 0.0002 * 7874 * 0.5418 * 156.567 = 133.59 N s/m.
    EXPECT_NEAR(s.c(0, 0), 133.59, 0.01);
  }
  // Connected nodes at the same axial position (model header: z = 80, 230, 380 mm).
  for (auto [a, b] : {std::pair<int, int>{16, 81}, {33, 98}, {51, 113}}) {
    EXPECT_NEAR(model.node_info()[a - 1].z, model.node_info()[b - 1].z, 1e-9);
  }
  // Representative-model golden values: body masses (model header).
  EXPECT_NEAR(model.BodyMass(0), 51.08, 0.01);
  EXPECT_NEAR(model.BodyMass(1), 8.87, 0.01);
  EXPECT_NEAR(model.BodyMass(2), 30.02, 0.01);
}

TEST(Flywheel137, StiffGroundedRigidRotorModes) {
  RotorModel model(StiffGroundedSpec(FlywheelStudy().model));
  ModalSolver solver(model, Options(400.0));
  ASSERT_TRUE(solver.ok()) << solver.message();

  // At 20,000 rpm the four rigid-rotor modes are backward conical, forward
  // cylindrical, backward cylindrical, forward conical (model header).
  const ModalResult r = solver.Solve(kSpeed20k);
  ExpectSmallBackwardErrors(r);   // brief: backward error < 1e-10 for every reported mode
  ASSERT_GE(r.modes.size(), 4u);  // L209-212: "the first four modes"
  // L209-212: rigid-rotor model 67, 124, 125, 274 Hz; the header claims within 0.05 Hz.
  const double paper[4] = {67.0, 124.0, 125.0, 274.0};
  // Representative-model golden values.
  const double golden[4] = {66.993, 123.973, 124.977, 273.971};
  // Model header, interpretation (1).
  const Whirl whirl[4] = {Whirl::kBackward, Whirl::kForward, Whirl::kBackward, Whirl::kForward};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.modes[k].freq_hz, paper[k], 0.05) << "mode " << k + 1;
    EXPECT_NEAR(r.modes[k].freq_hz, golden[k], 2e-3) << "mode " << k + 1;
    EXPECT_EQ(r.modes[k].whirl, whirl[k]) << "mode " << k + 1;
  }
  // The next mode (housing on its mounts) is far above: the paper's "first four" are these.
  // Representative-model golden value.
  if (r.modes.size() > 4) {
    EXPECT_GT(r.modes[4].freq_hz, 1000.0);
  }

  // At 0 rpm the same four collapse to two double pairs (isotropic bearings), so
  // four distinct values need the spin: the reason for reading the paper's list
  // at 20,000 rpm. Representative-model golden values: 121.11 Hz and 139.24 Hz.
  const ModalResult r0 = solver.Solve(0.0);
  ExpectSmallBackwardErrors(r0);
  ASSERT_GE(r0.modes.size(), 4u);
  EXPECT_NEAR(r0.modes[0].freq_hz, 121.11, 0.01);
  EXPECT_NEAR(r0.modes[1].freq_hz, r0.modes[0].freq_hz, 1e-6 * r0.modes[0].freq_hz);
  EXPECT_NEAR(r0.modes[2].freq_hz, 139.24, 0.01);
  EXPECT_NEAR(r0.modes[3].freq_hz, r0.modes[2].freq_hz, 1e-6 * r0.modes[2].freq_hz);
  // Gyroscopic split of a rigid conical mode: f_b * f_f = f_0^2 holds only
  // approximately here (cylindrical-conical coupling), but f_f - f_b =
  // (Ip/It) * spin with Ip/It < 1 (L611-612). Representative-model golden value:
  // (273.974 - 66.993) / 333.33 = 0.621.
  EXPECT_NEAR((r.modes[3].freq_hz - r.modes[0].freq_hz) / (20000.0 / 60.0), 0.621, 0.002);
}

// The open-loop (flexible) model at 0 and 20,000 rpm, band 0-700 Hz.
class Flywheel137OpenLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new RotorModel(FlywheelStudy().model);
    solver_ = new ModalSolver(*model_, Options(700.0));
  }
  static void TearDownTestSuite() {
    delete solver_;
    delete model_;
  }
  static RotorModel* model_;
  static ModalSolver* solver_;
};
RotorModel* Flywheel137OpenLoop::model_ = nullptr;
ModalSolver* Flywheel137OpenLoop::solver_ = nullptr;

TEST_F(Flywheel137OpenLoop, RigidBodyAndFirstBendingModes) {
  ASSERT_TRUE(solver_->ok()) << solver_->message();
  const ModalResult r0 = solver_->Solve(0.0);
  const ModalResult r20 = solver_->Solve(kSpeed20k);
  ExpectSmallBackwardErrors(r0);
  ExpectSmallBackwardErrors(r20);
  // Representative-model golden value: at 0 rpm, 0-700 Hz holds 4 double
  // rigid-body pairs and the double first bending mode (study header).
  ASSERT_EQ(r0.modes.size(), 10u);
  // Representative-model golden values: assembly translation and tilt on the
  // end-plate springs, rotor-vs-stator cylindrical mode.
  EXPECT_NEAR(r0.modes[0].freq_hz, 3.841, 1e-3);
  EXPECT_NEAR(r0.modes[2].freq_hz, 5.673, 1e-3);
  EXPECT_NEAR(r0.modes[4].freq_hz, 131.106, 1e-3);
  // L353-354: highest rigid-body mode (conical) 933.9 rad/s = 148.6 Hz; the header
  // claims within 0.05 Hz. Representative-model golden value 148.591 Hz.
  EXPECT_NEAR(r0.modes[6].freq_hz, 148.6, 0.05);
  EXPECT_NEAR(r0.modes[7].freq_hz, 148.591, 1e-3);
  // L354-355: first bending mode 3450.5 rad/s = 549.16 Hz; the header claims within
  // 0.2 Hz. Representative-model golden value 549.253 Hz (damped: 0.5 % structural damping).
  EXPECT_NEAR(r0.modes[8].freq_hz, 549.16, 0.2);
  EXPECT_NEAR(r0.modes[8].freq_hz, 549.253, 1e-3);
  // It is the stator's bending: the stator carries nearly all of its motion.
  double stator = 0, total = 0;
  for (int n = 0; n < model_->nodes(); ++n) {
    const double a = std::norm(r0.modes[8].shape(4 * n)) + std::norm(r0.modes[8].shape(4 * n + 1));
    total += a;
    if (model_->node_info()[n].body == 0) stator += a;
  }
  EXPECT_GT(stator / total, 0.99);  // representative-model golden value (0.9996)

  // L385-387: the first bending mode is speed invariant. At 20,000 rpm the 9th
  // and 10th modes are the bending pair again; representative-model golden value:
  // it moves by less than 0.01 Hz.
  ASSERT_EQ(r20.modes.size(), 10u);
  EXPECT_NEAR(r20.modes[8].freq_hz, r0.modes[8].freq_hz, 0.01);
  EXPECT_NEAR(r20.modes[9].freq_hz, r0.modes[9].freq_hz, 0.01);
}

TEST_F(Flywheel137OpenLoop, ConicalModesSplitWithSpeed) {
  // Campbell 0-20,000 rpm in 1000 rpm steps, modes tracked by MAC.
  CampbellOptions co;
  for (int i = 0; i <= 20; ++i) co.speeds.push_back(RpmToRadPerSec(1000.0 * i));
  const CampbellResult c = Campbell(*solver_, co);
  ASSERT_EQ(c.points.size(), 21u);
  for (const auto& p : c.points) ExpectSmallBackwardErrors(p);

  // At 0 rpm, the conical pair is the 7th/8th mode (backward/forward member).
  const auto& m0 = c.points.front().modes;
  ASSERT_GE(m0.size(), 8u);
  ASSERT_EQ(m0[6].whirl, Whirl::kBackward);
  ASSERT_EQ(m0[7].whirl, Whirl::kForward);
  const int id_b = c.ids[0][6], id_f = c.ids[0][7];
  // Same for the assembly tilt pair (3rd/4th).
  ASSERT_EQ(m0[2].whirl, Whirl::kBackward);
  ASSERT_EQ(m0[3].whirl, Whirl::kForward);
  const int id_ab = c.ids[0][2], id_af = c.ids[0][3];

  auto freq = [&](size_t s, int id) {
    const auto& ids = c.ids[s];
    auto it = std::find(ids.begin(), ids.end(), id);
    if (it == ids.end()) return std::nan("");
    return c.points[s].modes[it - ids.begin()].freq_hz;
  };
  // L385-390 (gyroscopic stiffening) and L592-595 (forward/backward conical):
  // the forward branch rises and the backward branch falls at every step.
  for (size_t s = 1; s < c.points.size(); ++s) {
    EXPECT_GT(freq(s, id_f), freq(s - 1, id_f)) << "forward conical, step " << s;
    EXPECT_LT(freq(s, id_b), freq(s - 1, id_b)) << "backward conical, step " << s;
    EXPECT_GT(freq(s, id_af), freq(s - 1, id_af)) << "forward assembly tilt, step " << s;
    EXPECT_LT(freq(s, id_ab), freq(s - 1, id_ab)) << "backward assembly tilt, step " << s;
  }
  // Representative-model golden values at 20,000 rpm (the tracked backward branch
  // has exchanged character with the backward cylindrical mode by then).
  EXPECT_NEAR(freq(20, id_f), 274.218, 2e-3);
  EXPECT_NEAR(freq(20, id_b), 135.073, 2e-3);
  EXPECT_NEAR(freq(20, id_af), 23.367, 2e-3);
  EXPECT_NEAR(freq(20, id_ab), 1.152, 2e-3);
}

TEST_F(Flywheel137OpenLoop, CriticalSpeeds) {
  const Study& st = FlywheelStudy();
  CampbellOptions co;
  co.speeds = st.campbell.speeds;  // 0-25,000 rpm, 26 points
  const CampbellResult c = Campbell(*solver_, co);
  const std::vector<CriticalSpeed> cs = CriticalSpeeds(*solver_, c, {1});
  std::vector<double> fwd, bwd;
  for (const auto& x : cs) {
    EXPECT_TRUE(x.converged);
    (x.whirl == Whirl::kForward ? fwd : bwd).push_back(RadPerSecToRpm(x.speed));
  }
  // Representative-model golden values (rpm), as listed in the study header:
  // forward 231, 355, 8005, 13568; backward 231, 328, 7000, 8176.
  ASSERT_EQ(fwd.size(), 4u);
  ASSERT_EQ(bwd.size(), 4u);
  const double gf[4] = {230.50, 354.75, 8004.37, 13567.74};
  const double gb[4] = {230.47, 327.58, 6999.30, 8175.33};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(fwd[k], gf[k], 0.05) << k;
    EXPECT_NEAR(bwd[k], gb[k], 0.05) << k;
  }
  // L380-384: 1X meets the (forward, rising) conical mode well below 4000 rpm.
  EXPECT_LT(fwd[1], 4000.0);
  // L384-385: the bending mode's 1X crossing is above 25,000 rpm: no critical
  // speed in the 400-700 Hz part of the band.
  for (const auto& x : cs) EXPECT_LT(x.freq_hz, 400.0);

  // Cross-check with the undamped critical speed map at the model's bearing
  // stiffness: the same four rotor-stator critical speeds within 0.5 %
  // (damping moves the Campbell values slightly). Representative-model golden value.
  UcsOptions uo;
  uo.springs = {"brg_left", "brg_right"};
  uo.stiffness = {SpringNamed(st.model, "brg_left").k(0, 0)};
  uo.critical_speeds = 8;
  const std::vector<UcsPoint> ucs = UcsMap(*model_, uo).points;
  ASSERT_EQ(ucs.size(), 8u);
  const double from_campbell[4] = {gb[2], gf[2], gb[3], gf[3]};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(RadPerSecToRpm(ucs[4 + k].speed), from_campbell[k], 5e-3 * from_campbell[k]) << k;
}

TEST(Flywheel137, StudyRunsAllAnalyses) {
  const RunResults res = RunAnalyses(FlywheelStudy());
  // Study file: modal (0 and 20,000 rpm), campbell (26 speeds), critical_speeds, ucs_map.
  EXPECT_EQ(res.analyses.size(), 4u);
  ASSERT_EQ(res.modal.size(), 2u);
  for (const auto& r : res.modal) ExpectSmallBackwardErrors(r);
  EXPECT_LT(res.max_backward_error, 1e-10);
  // numerics.modes = 60 (study file comment: ~1e-5 change between levels).
  EXPECT_LT(res.max_convergence_change, 1e-3);
  EXPECT_EQ(res.campbell.points.size(), 26u);
  // 25 stiffness values x 8 critical speeds, none dropped (grid starts above the
  // static-instability limit k = 875,634.5 / 2 N/m).
  const auto* ucs = dynamic_cast<const UcsMapOutput*>(res.ModuleOutput("ucs_map"));
  ASSERT_NE(ucs, nullptr);
  EXPECT_EQ(ucs->ucs.points.size(), 25u * 8u);
}

}  // namespace
}  // namespace ambsynth
