// The time_simulation analysis module (src/analyses/time_simulation): its
// responses against independent solutions of the same loop, the physics of
// the inertial load, voltage saturation against a hand-checked coil, and bad
// input.
#include "ambsynth/analyses/time_simulation.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

constexpr double kPi = 3.14159265358979323846;
constexpr double kGn = 9.80665;

const std::string kStudy = "tests/analyses/data/time_step.yaml";

const TimeSimulationOutput& Output(const RunResults& r) {
  const auto* o = r.ModuleOutput("time_simulation");
  EXPECT_NE(o, nullptr);
  return static_cast<const TimeSimulationOutput&>(*o);
}

int Column(const TimeSimulationOutput& r, const std::string& name) {
  for (size_t k = 0; k < r.names.size(); ++k)
    if (r.names[k] == name) return static_cast<int>(k);
  ADD_FAILURE() << "no output " << name;
  return 0;
}

TEST(TimeSimulationModule, IsRegisteredOnTheClosedLoop) {
  EXPECT_EQ(FindAnalysisModule("time_simulation"), &TimeSimulationAnalysis());
  EXPECT_EQ(TimeSimulationAnalysis().stage(), AnalysisStage::kClosedLoop);
}

// A step force at the disk against the exact solution of the same reduced
// loop, computed apart: with A = V diag(lambda) V^-1 (LAPACK dgeevx), a step
// F0 at t0 gives y(t) = C V diag((e^{lambda tau} - 1) / lambda) V^-1 b F0,
// tau = t - t0. The stated tolerance: the global error of each output stays
// within 10 (rtol + d / 10 um) of its peak, d the absolute displacement
// tolerance (every response here peaks above 10 um at the disk); measured
// 4.4e-6 at rtol 1e-6 and 1.3e-7 at rtol 1e-9 with d = 1e-12 m (there the
// error is d-limited: ~3 d), and 7.8e-7 at rtol 1e-11 with d = 1e-11 m.
TEST(TimeSimulationModule, StepLoadEqualsTheExactSolutionOfTheLoop) {
  for (const auto& [rtol, d] :
       {std::pair<const char*, double>{"1e-6", 1e-12}, {"1e-9", 1e-12}, {"1e-11", 1e-11}}) {
    const double r0 = std::stod(rtol);
    const Study st =
        LoadStudy(SourcePath(kStudy),
                  {"analyses.time_simulation.tolerances.relative=" + std::string(rtol),
                   fmt::format("analyses.time_simulation.tolerances.displacement={:g} m", d),
                   fmt::format("analyses.time_simulation.tolerances.states={:g}", r0 * 1e-3)});
    const RunResults res = RunAnalyses(st);
    const TimeSimulationOutput& r = Output(res);

    const ClosedLoopSetup setup = MakeClosedLoopSetup(st);
    const ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K,
                                       MakeClosedLoopOptions(st), MaxClosedLoopSpeed(st));
    const double w = RpmToRadPerSec(6000.0), F0 = -50.0, t0 = 2e-3;
    Eigen::MatrixXd B, C, D;
    const Eigen::MatrixXd A = solver.ReducedMatrix(w, 0, &B, &C, &D);
    const ClosedLoopBlocks blocks = AssembleClosedLoop(setup.def, w);
    const int in = SignalIndex(blocks.inputs, "force.n15.y");
    const GeneralEigenResult e = GeneralEigen(A);
    ASSERT_EQ(e.info, 0);
    const Eigen::VectorXcd z =
        e.vectors.partialPivLu().solve(B.col(in).cast<std::complex<double>>());
    for (const char* name : {"node15.y", "disp.left.y", "disp.right.y", "current.right.y"}) {
      const int col = Column(r, name);
      const int out = SignalIndex(blocks.outputs, name);
      const Eigen::RowVectorXcd cv = C.row(out).cast<std::complex<double>>() * e.vectors;
      double err = 0.0, peak = 0.0;
      for (size_t k = 0; k < r.time.size(); ++k) {
        const double tau = r.time[k] - t0;
        std::complex<double> y = 0.0;
        if (tau > 0)
          for (int i = 0; i < A.rows(); ++i)
            y += cv(i) * z(i) * (std::exp(e.values(i) * tau) - 1.0) / e.values(i);
        const double exact = F0 * y.real() + (tau >= 0 ? D(out, in) * F0 : 0.0);
        err = std::max(err, std::abs(r.values(static_cast<Eigen::Index>(k), col) - exact));
        peak = std::max(peak, std::abs(exact));
      }
      ASSERT_GT(peak, 0.0) << name;
      if (std::string(name) == "node15.y") {
        EXPECT_GT(peak, 1e-5);
      }
      EXPECT_LT(err / peak, 10 * (r0 + d / 1e-5)) << name << " at rtol " << rtol;
    }
  }
}

// Digital controllers sampled in time (digital: sampled) against the
// sampled-data model the stability verdict is taken from
// (ClosedLoopModalSolver::Analysed: the reduced kOpen plant discretised
// exactly with its zero-order hold and delay, linalg/sampled.h, and the
// Tustin controllers): the machine of time_step.yaml with its PD controller
// digital at 10 kHz with a 30 us computation delay (not a whole number of
// samples: the hold's output straddles two samples), a 0.1 V step injected
// at the left y controller input from t = 0. At every sample instant the
// controller inputs of the time simulation (the CVODE integration of the
// continuous plant between samples, the discrete controllers stepped and
// their commands held at the breakpoints) equal the recursion x[k+1] =
// A x[k] + B u, y[k] = C x[k] + D u of that model to 1e-6 of their peak
// (measured: 4e-9; the same run without the 30 us delay is 2 % off), and
// differ from the delay model's run (by 4 % of the peak, measured).
TEST(TimeSimulationModule, SampledControllersMatchTheSampledDataModel) {
  const std::vector<std::string> sets = {
      "controllers.0.digital.sample_rate=10 kHz",
      "controllers.0.digital.computation_delay=30 us",
      "analyses.time_simulation.inputs.0.signal=inject.left.y",
      "analyses.time_simulation.inputs.0.step=0.1 V",
      "analyses.time_simulation.inputs.0.at=0 s",
      "analyses.time_simulation.duration=20 ms",
      "analyses.time_simulation.output_step=0.1 ms",
      "analyses.time_simulation.tolerances.relative=1e-10",
      "analyses.time_simulation.tolerances.displacement=1e-12 m",
      "analyses.time_simulation.tolerances.states=1e-12",
      "analyses.time_simulation.outputs.0=ctrl_in.left.y",
  };
  std::vector<std::string> sampled = sets;
  sampled.push_back("analyses.time_simulation.digital=sampled");
  const Study st = LoadStudy(SourcePath(kStudy), sampled);
  ASSERT_TRUE(st.controllers[0].digital.enabled());
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  EXPECT_NEAR(r.sample_rate_hz, 1e4, 1e-9);
  EXPECT_GE(r.samples_taken, 200);

  const ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  const ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K,
                                     MakeClosedLoopOptions(st), MaxClosedLoopSpeed(st));
  const double w = RpmToRadPerSec(6000.0);
  const AnalysedLoop an = solver.Analysed(w);
  ASSERT_NEAR(an.T, 1e-4, 1e-15);
  int axis = -1;
  for (size_t k = 0; k < an.inputs.size(); ++k)
    if (an.inputs[k].name == "inject.left.y") axis = static_cast<int>(k);
  ASSERT_GE(axis, 0);
  ASSERT_EQ(an.outputs[axis].name, "ctrl_in.left.y");
  Eigen::VectorXd u = Eigen::VectorXd::Zero(an.B.cols());
  u(axis) = 0.1;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(an.A.rows());
  std::vector<double> ref;
  for (int k = 0; k <= 200; ++k) {
    ref.push_back((an.C * x + an.D * u)(axis));
    x = an.A * x + an.B * u;
  }
  const int c = Column(r, "ctrl_in.left.y");
  double err = 0.0, peak = 0.0;
  int compared = 0;
  for (size_t k = 0; k < r.time.size(); ++k) {
    const long s = std::lround(r.time[k] / 1e-4);
    if (s > 200 || std::abs(r.time[k] - s * 1e-4) > 1e-12) continue;
    err = std::max(err, std::abs(r.values(static_cast<Eigen::Index>(k), c) - ref[s]));
    peak = std::max(peak, std::abs(ref[s]));
    ++compared;
  }
  EXPECT_EQ(compared, 201);
  ASSERT_GT(peak, 0.0);
  EXPECT_LT(err / peak, 1e-6) << "peak " << peak;
  // The delay model (the default) is a different, continuous loop.
  const TimeSimulationOutput& d = Output(RunAnalyses(LoadStudy(SourcePath(kStudy), sets)));
  double diff = 0.0;
  for (size_t k = 0; k < d.time.size() && k < r.time.size(); ++k)
    diff = std::max(diff, std::abs(d.values(static_cast<Eigen::Index>(k), c) -
                                   r.values(static_cast<Eigen::Index>(k), c)));
  EXPECT_GT(diff / peak, 1e-4);
}

// The ground's acceleration is the inertial load -M a on every mass. Settled
// under a = 1 gn (y), the bearings carry the rotor: the actuator forces
// Ki ic + Ks r of the two y axes add up to m_rotor a (force balance; the
// machine has no stator bodies, so the rotor is every free mass). m_rotor:
// the 0.8 m x 40 mm steel shaft (7850 kg/m^3: 7.891 kg) and the 8 kg disk.
TEST(TimeSimulationModule, AccelerationStepIsCarriedByTheBearings) {
  const Study st = LoadStudy(
      SourcePath(kStudy),
      {"analyses.time_simulation.inputs.0.signal=acceleration.y",
       "analyses.time_simulation.inputs.0.step=1 gn", "analyses.time_simulation.duration=300 ms",
       "analyses.time_simulation.output_step=1 ms", "analyses.time_simulation.speed=0 rpm"});
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  const double m_rotor = 7850.0 * kPi * 0.02 * 0.02 * 0.8 + 8.0;
  double force = 0.0;
  const Eigen::Index last = r.values.rows() - 1;
  for (const auto& b : st.bearings) {
    const Actuator act(b.actuator);
    force += act.Ki() * r.values(last, Column(r, "current." + b.name + ".y")) +
             act.Ks() * r.values(last, Column(r, "disp." + b.name + ".y"));
  }
  // The load -m a pushes the rotor down; the bearings pull it back up.
  EXPECT_NEAR(force / (m_rotor * kGn), 1.0, 1e-4);
  // Settled: the last 50 ms move less than 1e-4 of the deflection.
  const int c = Column(r, "disp.right.y");
  EXPECT_LT(std::abs(r.values(last, c) - r.values(last - 50, c)),
            1e-4 * std::abs(r.values(last, c)));
  EXPECT_TRUE(r.settling_defined);
  EXPECT_LT(r.settling_time, 0.3);
}

// The actuators' nonlinear force (actuator: nonlinear). Under a 0.5 gn
// ground acceleration (the soft PD loop deflects ~93 um of the 0.5 mm gap)
// the loop settles where the magnets' force law, not its linearisation,
// carries the rotor: the sum over the y axes of Actuator::Force(r, ic)
// (k (i0 + ic)^2 / (ge - r cos a)^2 - k (i0 - ic)^2 / (ge + r cos a)^2,
// evaluated here from the settled displacement and control current) equals
// m_rotor a to 1e-4 (measured: 4e-6), while the linearised forces
// Ki ic + Ks r of that state differ from it by more than 1 % (measured:
// 1.5 %): the nonlinearity is in the loop. The same load on the linear loop
// deflects the rotor less (the force law's negative stiffness grows with the
// displacement). At 1 gn this loop is pulled onto the magnet: the run stops
// where the rotor closes 90 % of the effective gap at an axis (a located
// root, between two samples), names the axis and keeps the trace to there;
// the linear loop's 183 um there is not a state the machine can hold.
TEST(TimeSimulationModule, NonlinearForceCarriesTheLoadByTheMagnetsForceLaw) {
  const auto run = [](const std::string& law) {
    return RunAnalyses(LoadStudy(
        SourcePath(kStudy),
        {"analyses.time_simulation.inputs.0.signal=acceleration.y",
         "analyses.time_simulation.inputs.0.step=0.5 gn",
         "analyses.time_simulation.duration=300 ms", "analyses.time_simulation.output_step=1 ms",
         "analyses.time_simulation.speed=0 rpm", "analyses.time_simulation.actuator=" + law}));
  };
  const Study st = LoadStudy(SourcePath(kStudy));
  const RunResults nl = run("nonlinear"), lin = run("linear");
  const TimeSimulationOutput& r = Output(nl);
  const double m_rotor = 7850.0 * kPi * 0.02 * 0.02 * 0.8 + 8.0;
  double force = 0.0, linearised = 0.0;
  const Eigen::Index last = r.values.rows() - 1;
  for (const auto& b : st.bearings) {
    const Actuator act(b.actuator);
    const double ic = r.values(last, Column(r, "current." + b.name + ".y"));
    const double x = r.values(last, Column(r, "disp." + b.name + ".y"));
    force += act.Force(x, ic);
    linearised += act.Ki() * ic + act.Ks() * x;
  }
  EXPECT_NEAR(force / (0.5 * m_rotor * kGn), 1.0, 1e-4);
  EXPECT_GT(std::abs(linearised / force - 1.0), 0.01) << linearised << " vs " << force;
  const TimeSimulationOutput& l = Output(lin);
  const int c = Column(r, "disp.right.y");
  EXPECT_GT(std::abs(r.values(last, c)), std::abs(l.values(last, c)));
  bool noted = false;
  for (const std::string& n : r.notes) noted |= n.find("nonlinear force") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_TRUE(r.pole_contact_axis.empty());
  // 1 gn: pulled onto the right bearing's lower pole (y: the load is down).
  const RunResults pulled = RunAnalyses(LoadStudy(
      SourcePath(kStudy),
      {"analyses.time_simulation.inputs.0.signal=acceleration.y",
       "analyses.time_simulation.inputs.0.step=1 gn", "analyses.time_simulation.speed=0 rpm",
       "analyses.time_simulation.actuator=nonlinear"}));
  const TimeSimulationOutput& p = Output(pulled);
  EXPECT_EQ(p.pole_contact_axis, "right.y");
  ASSERT_GE(p.time.size(), 2u);
  EXPECT_LE(p.time[p.time.size() - 2], p.pole_contact_time);
  EXPECT_GE(p.time.back(), p.pole_contact_time);
  EXPECT_LT(p.time.back(), 0.04);  // stopped before the 40 ms duration
  const double ge = Actuator(st.bearings[1].actuator).effective_gap();
  const int d = Column(p, "disp.right.y");
  EXPECT_LT(std::abs(p.values(static_cast<Eigen::Index>(p.time.size()) - 2, d)), 0.9 * ge);
  EXPECT_GE(std::abs(p.values(static_cast<Eigen::Index>(p.time.size()) - 1, d)), 0.9 * ge);
}

// The coils' nonlinear flux linkage (actuator: nonlinear), hand-checked on a
// coil driven onto its supply (tests/analyses/data/time_flux.yaml): with the
// rotor settled 55 um off centre under 0.5 gn, a -10 V injection clips the
// left y coil at +150 V. Each of its two coils has lambda = L ge i / (ge -
// x cos a) (Actuator::FluxLinkage); the control current then follows
// dLambda/dt = v - R i with Lambda = (lambda(x, i0 + i) - lambda(-x, i0 -
// i)) / 2, so that at every clipped sample
//   i' = (Vmax - R i - dLambda/dx x') / dLambda/di,
//   dLambda/di = L ge^2 / (ge^2 - x^2 cos^2 a),
//   dLambda/dx = L ge cos a [(i0 + i) / (ge - x cos a)^2 + (i0 - i) / (ge + x cos a)^2] / 2,
// checked to 1e-4 at the 71 clipped samples (measured: 2e-5; slopes by
// central differences as in the linear case below), while the linear coil's
// (Vmax - R i - Kb x') / L is off by more than 0.5 % there (measured: 1.4 %;
// the inductance is 1.2 % larger off centre).
TEST(TimeSimulationModule, NonlinearFluxLinkageDrivesTheCoilOnItsSupply) {
  const Study st = LoadStudy(SourcePath("tests/analyses/data/time_flux.yaml"));
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  const Actuator act(st.bearings[0].actuator);
  const double R = act.Resistance(), L = act.Inductance(), V = 150.0, h = 1e-5;
  const double Kb = act.BackEmfCoefficient(), ge = act.effective_gap();
  const double ca = std::cos(st.bearings[0].actuator.pole_angle);
  const double i0 = st.bearings[0].actuator.bias_current;
  const int v = Column(r, "voltage.left.y"), i = Column(r, "current.left.y");
  const int x = Column(r, "disp.left.y");
  const auto at = [&](size_t k, int c) { return r.values(static_cast<Eigen::Index>(k), c); };
  int checked = 0;
  double linear_off = 0.0;
  for (size_t k = 1; k + 1 < r.time.size(); ++k) {
    if (std::abs(at(k - 1, v)) < V - 1e-9 || std::abs(at(k, v)) < V - 1e-9 ||
        std::abs(at(k + 1, v)) < V - 1e-9)
      continue;
    const double slope = (at(k + 1, i) - at(k - 1, i)) / (2 * h);
    const double rate = (at(k + 1, x) - at(k - 1, x)) / (2 * h);
    const double xk = at(k, x), ik = at(k, i);
    const double li = L * ge * ge / (ge * ge - xk * xk * ca * ca);
    const double lx =
        0.5 * L * ge * ca *
        ((i0 + ik) / std::pow(ge - xk * ca, 2) + (i0 - ik) / std::pow(ge + xk * ca, 2));
    EXPECT_NEAR(slope / ((at(k, v) - R * ik - lx * rate) / li), 1.0, 1e-4) << r.time[k];
    linear_off = std::max(linear_off, std::abs(slope / ((at(k, v) - R * ik - Kb * rate) / L) - 1));
    ++checked;
  }
  EXPECT_GE(checked, 10);
  EXPECT_GT(linear_off, 0.005);
  // The static deflection the check runs at (0.11 of the gap).
  EXPECT_NEAR(at(25000, x) / ge, -0.11, 0.01);
}

// Saturation, hand-checked. A 10 V step injected at the left y controller
// input makes the PD controller ask the amplifier for up to Kpa ga |u| =
// 51.16 V/A x 0.6 A/V x |u|, far above its 150 V supply (the linear loop's
// peak is checked against that product below). Clipped, the coil sees the
// supply: L ic' = -Vmax - R ic - Kb r' (the command is negative: the
// controller inverts). Checked at every clipped sample with clipped
// neighbours (10 us apart): the coil voltage is exactly -150 V and the
// current's slope is (-Vmax - R ic - Kb r') / L to 1e-4 (R = 0.8 ohm, L =
// 5.43 mH, Kb = Ki / 2 = 30.1 V s/m, the actuator's; r' the rotor's velocity
// at the bearing, both slopes by central differences, whose error (R h /
// L)^2 / 12 is ~2e-8). The back-EMF grows to about 0.5 V as the rotor moves. The time in
// saturation located by root-finding equals the clipped samples' span to
// two samples.
TEST(TimeSimulationModule, VoltageSaturationClipsAndMatchesACoilOnTheSupply) {
  const std::vector<std::string> sets = {"analyses.time_simulation.inputs.0.signal=inject.left.y",
                                         "analyses.time_simulation.inputs.0.step=10 V",
                                         "analyses.time_simulation.duration=4 ms",
                                         "analyses.time_simulation.output_step=0.01 ms",
                                         "analyses.time_simulation.speed=0 rpm",
                                         "analyses.time_simulation.tolerances.relative=1e-9"};
  std::vector<std::string> clipped = sets;
  clipped.push_back("analyses.time_simulation.saturation.voltage=true");
  const Study st = LoadStudy(SourcePath(kStudy), clipped);
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  const Actuator act(st.bearings[0].actuator);
  const double R = act.Resistance(), L = act.Inductance(), V = 150.0, h = 1e-5;
  const double Kb = act.BackEmfCoefficient();
  const int v = Column(r, "voltage.left.y"), i = Column(r, "current.left.y");
  const int x = Column(r, "disp.left.y");
  const auto at = [&](size_t k, int c) { return r.values(static_cast<Eigen::Index>(k), c); };
  int clipped_samples = 0, checked = 0;
  for (size_t k = 1; k + 1 < r.time.size(); ++k) {
    if (std::abs(at(k, v)) < V - 1e-9) continue;
    ++clipped_samples;
    EXPECT_NEAR(at(k, v), -V, 1e-9) << r.time[k];
    if (std::abs(at(k - 1, v)) < V - 1e-9 || std::abs(at(k + 1, v)) < V - 1e-9) continue;
    const double slope = (at(k + 1, i) - at(k - 1, i)) / (2 * h);
    const double rate = (at(k + 1, x) - at(k - 1, x)) / (2 * h);
    EXPECT_NEAR(slope / ((-V - R * at(k, i) - Kb * rate) / L), 1.0, 1e-4) << r.time[k];
    ++checked;
  }
  EXPECT_GE(checked, 10);
  EXPECT_TRUE(r.saturation_modelled);
  EXPECT_GE(r.saturation_events, 1);
  EXPECT_NEAR(r.saturation_time_max, clipped_samples * h, 2 * h);
  EXPECT_NEAR(r.voltage_peak, V, 1e-9);
  // Unclipped, the same command needs more than the supply.
  const RunResults lin = RunAnalyses(LoadStudy(SourcePath(kStudy), sets));
  EXPECT_GT(Output(lin).voltage_peak, 1.5 * V);
}

// The steady state in time equals the harmonic response. The machine under
// its imbalance and a 1X/2X/5X runout at 6000 rpm, integrated for 0.6 s
// (the slowest closed-loop transient has decayed by far more than 1e-6
// then), and the last 10 revolutions (400 samples, an integer number of
// periods of every harmonic) projected onto each harmonic h:
// X_h = (2/N) sum y_k e^{-j h Omega t_k}. Against the harmonic response at
// the same speed (the sum of its sources' phasors per harmonic, on the full
// second-order model: independent of the time simulation's reduced model
// and integrator) to 1e-3 of the largest harmonic of each output, the coil
// voltages (the waterfall's lines) included. The difference is the reduced
// model's modal truncation (it has no static correction of the truncated
// modes): measured 1e-4 at 40 modes, 1e-5 at 80 (all but 4 DOF), 1.5e-3
// at the default 22 (5x the 1 kHz band), so the test retains 40.
TEST(TimeSimulationModule, SteadyStateEqualsTheHarmonicResponse) {
  const Study st =
      LoadStudy(SourcePath("tests/analyses/data/time_steady.yaml"), {"numerics.modes=40"});
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  const double w = RpmToRadPerSec(6000.0);
  std::map<std::pair<std::string, int>, std::complex<double>> harmonic;  // (output, h)
  for (const auto& row : res.harmonic.rows) harmonic[{row.output, row.harmonic}] += row.value;
  const size_t n = 400, first = r.time.size() - n - 1;  // t in [0.5, 0.6) s
  ASSERT_NEAR(r.time[first], 0.5, 1e-12);
  int compared = 0;
  for (size_t c = 0; c < r.names.size(); ++c) {
    double largest = 0.0;
    for (int h : {1, 2, 5}) largest = std::max(largest, std::abs(harmonic[{r.names[c], h}]));
    ASSERT_GT(largest, 0.0) << r.names[c];
    for (int h : {1, 2, 5}) {
      std::complex<double> x = 0.0;
      for (size_t k = first; k < first + n; ++k)
        x += r.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) *
             std::polar(1.0, -h * w * r.time[k]);
      x *= 2.0 / n;
      const std::complex<double> ref = harmonic[{r.names[c], h}];
      EXPECT_LT(std::abs(x - ref) / largest, 1e-3)
          << r.names[c] << " " << h << "X: time " << x << ", harmonic response " << ref;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 8 * 3);
  // The waterfall's coil-voltage lines are those amplitudes.
  for (const auto& wf : res.harmonic.waterfall) {
    const std::string name = "voltage." + wf.bearing + "." + wf.axis;
    EXPECT_NEAR(wf.voltage, std::abs(harmonic[{name, wf.harmonic}]), 1e-9 * wf.voltage + 1e-15);
  }
}

// Touchdown on the catcher bearing (tests/analyses/data/time_catcher.yaml):
// a 300 N step at the disk is more than the soft PD loop holds within the
// 0.25 mm clearance. The first touchdown is a located root (between the two
// samples where |r| passes the clearance), the rotor rebounds (separations)
// and comes to rest on the right catcher, where statics decide: the
// penetration is Fn / k (no velocity left), and the forces on the rotor
// balance, bearings (Ki ic + Ks r per axis) + load + contact = 0, the
// contact's magnitude Fn sqrt(1 + mu^2) (the journal slips at Omega R, so
// friction is at its Coulomb value).
TEST(TimeSimulationModule, CatcherTouchdownReboundAndRestFollowStatics) {
  const Study st = LoadStudy(SourcePath("tests/analyses/data/time_catcher.yaml"));
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  ASSERT_TRUE(r.catchers_modelled);
  ASSERT_EQ(r.catchers.size(), 2u);
  const auto& right = r.catchers[1];
  EXPECT_EQ(right.bearing, "right");
  EXPECT_GE(right.touchdowns, 2);  // touchdown, rebound, touchdown again
  EXPECT_GE(right.separations, 1);
  EXPECT_EQ(r.contact_count, r.catchers[0].touchdowns + right.touchdowns);
  const double c = 0.25e-3, k = 5e7, mu = 0.1;
  const int rx = Column(r, "disp.right.x"), ry = Column(r, "disp.right.y");
  const auto radial = [&](size_t i) {
    return std::hypot(r.values(static_cast<Eigen::Index>(i), rx),
                      r.values(static_cast<Eigen::Index>(i), ry));
  };
  size_t first = 0;
  while (first < r.time.size() && radial(first) <= c) ++first;
  ASSERT_LT(first, r.time.size());
  EXPECT_GT(right.first_touchdown, r.time[first - 1]);
  EXPECT_LE(right.first_touchdown, r.time[first]);
  // At rest on the catcher (the last sample).
  const Eigen::Index last = r.values.rows() - 1;
  const double fn = r.values(last, Column(r, "contact.right"));
  ASSERT_GT(fn, 0.0);
  EXPECT_NEAR((radial(static_cast<size_t>(last)) - c) / (fn / k), 1.0, 1e-6);
  Eigen::Vector2d total(0.0, -300.0);  // the load at the disk
  for (const auto& b : st.bearings) {
    const Actuator act(b.actuator);
    for (int a = 0; a < 2; ++a) {
      const std::string ax = a == 0 ? ".x" : ".y";
      total(a) += act.Ki() * r.values(last, Column(r, "current." + b.name + ax)) +
                  act.Ks() * r.values(last, Column(r, "disp." + b.name + ax));
    }
  }
  EXPECT_NEAR(total.norm() / (fn * std::sqrt(1 + mu * mu)), 1.0, 1e-4);
  // The contact pushes outward-in: opposite to the rotor's offset, turned by friction.
  const Eigen::Vector2d offset(r.values(last, rx), r.values(last, ry));
  EXPECT_GT(total.dot(offset), 0.0);  // bearings + load push the rotor into the catcher
  EXPECT_NEAR(right.force_peak, r.contact_force_peak, 1e-9);
  EXPECT_GT(right.penetration_peak, radial(static_cast<size_t>(last)) - c);  // the impact
}

// Run-up through a critical speed (tests/analyses/data/time_runup.yaml): held
// at 1200 rpm for 0.5 s, then 1200 -> 3600 rpm through the right bearing's
// critical speed near 2420 rpm (AF 2.2). The machine is isotropic, so the
// imbalance orbit is a forward circle and its radius at each instant is the
// response amplitude; against the steady-state amplitude at the same speed
// (harmonic_response, every 20 rpm, linear between), a slow run-up
// converges to it: at 1000 rpm/s the radius stays within 6 % of it (4.5 %
// measured, near the critical speed, where the run-up lags), four times
// faster it departs three times as far (15 %); past the critical speed
// (3200-3600 rpm) the slow one follows it to 1 % (the fast one 2.4 %). The
// run-up peak comes later than the steady-state one (by 32 and 150 rpm).
TEST(TimeSimulationModule, SlowRunUpConvergesToTheSteadyStateResponse) {
  struct Pass {
    double deviation = 0.0, after = 0.0, peak = 0.0, peak_rpm = 0.0, steady_peak_rpm = 0.0;
  };
  const auto run = [](double rate) {
    const Study st =
        LoadStudy(SourcePath("tests/analyses/data/time_runup.yaml"),
                  {fmt::format("analyses.time_simulation.speed.rate={} rpm/s", rate),
                   fmt::format("analyses.time_simulation.duration={} s", 0.5 + 2400.0 / rate)});
    const RunResults res = RunAnalyses(st);
    const TimeSimulationOutput& r = Output(res);
    std::vector<std::pair<double, double>> steady;  // rpm, amplitude at the right bearing
    for (const auto& row : res.harmonic.rows)
      if (row.output == "disp.right.x")
        steady.emplace_back(RadPerSecToRpm(row.speed), std::abs(row.value));
    const auto at = [&](double rpm) { return ::ambsynth::testing::Interpolate(steady, rpm); };
    Pass p;
    for (const auto& [rpm, a] : steady)
      if (a > at(p.steady_peak_rpm)) p.steady_peak_rpm = rpm;
    const int x = Column(r, "disp.right.x"), y = Column(r, "disp.right.y");
    for (size_t k = 0; k < r.time.size(); ++k) {
      if (r.time[k] < 0.5) continue;
      const double rpm = std::min(3600.0, 1200.0 + rate * (r.time[k] - 0.5));
      const double radius = std::hypot(r.values(static_cast<Eigen::Index>(k), x),
                                       r.values(static_cast<Eigen::Index>(k), y));
      const double dev = std::abs(radius / at(rpm) - 1.0);
      p.deviation = std::max(p.deviation, dev);
      if (rpm > 3200) p.after = std::max(p.after, dev);
      if (radius > p.peak) {
        p.peak = radius;
        p.peak_rpm = rpm;
      }
    }
    return p;
  };
  const Pass slow = run(1000.0), fast = run(4000.0);
  EXPECT_LT(slow.deviation, 0.06);
  EXPECT_GT(fast.deviation, 2.5 * slow.deviation);
  EXPECT_LT(slow.after, 0.01);
  EXPECT_GT(fast.after, slow.after);
  EXPECT_NEAR(slow.steady_peak_rpm, 2420.0, 20.0);  // api617.csv of the machine
  EXPECT_GT(slow.peak_rpm, slow.steady_peak_rpm);
  EXPECT_LT(slow.peak_rpm - slow.steady_peak_rpm, fast.peak_rpm - fast.steady_peak_rpm);
}

// Every one of the listed outputs stays at its value at `t0` (the static
// equilibrium under the load) to `tol` of that value from `t0` to the end.
void ExpectAtRestFrom(const TimeSimulationOutput& r, double t0, double tol) {
  size_t at = 0;
  while (r.time[at] < t0 - 1e-12) ++at;
  for (const char* name : {"disp.right.y", "command.left.y", "node15.y"}) {
    const int c = Column(r, name);
    const double ref = r.values(static_cast<Eigen::Index>(at), c);
    ASSERT_GT(std::abs(ref), 0.0) << name;
    double dev = 0.0;
    for (size_t k = at; k < r.time.size(); ++k)
      dev = std::max(dev, std::abs(r.values(static_cast<Eigen::Index>(k), c) - ref));
    EXPECT_LT(dev / std::abs(ref), tol) << name << ": static value " << ref;
  }
}

// A speed table across notch schedule switches
// (tests/analyses/data/time_switch.yaml: n2500 on at 3000 rpm, n2000 off at
// 4000 rpm, on a shaft that does not spin, so that the structure does not
// depend on the speed). The loop sits at its static equilibrium under a
// 200 N load when the speed rises. A notch has unit gain at zero frequency,
// so the equilibrium is the same with or without it, and a correct transfer
// of the controller's states (a notch switched on starts at its equilibrium,
// one switched off is dropped) leaves the rotor at rest: the displacement
// and the controller's command stay at their static values to the
// integrator's tolerance (measured: 9e-9 relative). Starting the switched-on
// notch from zero states instead moves the command by 0.22 and the
// displacement by 0.0075 of their static values (measured with that mutation
// when writing this test). The switches are located at
// the speeds of the table's ramps (3000 rpm at 0.4 + 1000/1500 x 10 ms, 4000
// rpm at 0.5 + 500/1500 x 10 ms) and change the loop by 2 states per axis.
TEST(TimeSimulationModule, NotchSwitchesCarryTheLoopAcrossTheSchedule) {
  const Study st = LoadStudy(SourcePath("tests/analyses/data/time_switch.yaml"));
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  ASSERT_EQ(r.switches.size(), 2u);
  EXPECT_NEAR(r.switches[0].time, 0.4 + 0.01 / 1.5, 1e-12);
  EXPECT_NEAR(RadPerSecToRpm(r.switches[0].speed), 3000.0, 1e-9);
  EXPECT_EQ(r.switches[0].what, "on: n2500");
  EXPECT_EQ(r.switches[0].states_after, r.switches[0].states_before + 4 * 2);
  EXPECT_NEAR(r.switches[1].time, 0.5 + 0.005 / 1.5, 1e-12);
  EXPECT_EQ(r.switches[1].what, "off: n2000");
  EXPECT_EQ(r.switches[1].states_after, r.switches[1].states_before - 4 * 2);
  ExpectAtRestFrom(r, 0.4, 1e-6);
  // The summary records the switches.
  TempDir dir;
  const std::string out = dir.path() + "/run";
  const auto cli =
      RunCli("run " + SourcePath("tests/analyses/data/time_switch.yaml") + " --out " + out);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const nlohmann::json sum = nlohmann::json::parse(ReadText(out + "/summary.json"));
  const auto& sw = sum["time_simulation"]["notch_switches"];
  ASSERT_EQ(sw.size(), 2u);
  EXPECT_NEAR(sw[1]["speed_rpm"].get<double>(), 4000.0, 1e-6);
  EXPECT_EQ(sw[1]["switched"], "off: n2000");
}

// The same switches with the controller digital at 10 kHz and sampled in
// time (digital: sampled): the discrete chain's states are carried at the
// first sample after each switch (TransferDiscreteControllerStates, a notch
// switched on at its equilibrium), and the rotor stays at rest under its load
// as in the continuous case, to 1e-6 (starting the notch from zero states
// instead moves the command by 0.12 of its static value: measured with that
// mutation when writing this test).
TEST(TimeSimulationModule, SampledControllersCarryTheLoopAcrossTheSchedule) {
  const Study st = LoadStudy(
      SourcePath("tests/analyses/data/time_switch.yaml"),
      {"controllers.0.digital.sample_rate=10 kHz", "analyses.time_simulation.digital=sampled"});
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  ASSERT_EQ(r.switches.size(), 2u);
  EXPECT_GT(r.samples_taken, 5000);
  ExpectAtRestFrom(r, 0.4, 1e-6);
}

// After the switches the loop is the one the linear analyses take at that
// speed: the same machine under its sensor runout (1X, 2X and 5X) instead of
// the load, through the switches by 0.11 s and held at 5000 rpm, settles to
// the harmonic response at 5000 rpm (notch n2500 on, n2000 off) to 1e-3 of
// each output's largest line (measured: ~1e-6).
TEST(TimeSimulationModule, AfterTheSwitchesTheSteadyStateIsTheHarmonicResponse) {
  const Study st = LoadStudy(SourcePath("tests/analyses/data/time_switch_runout.yaml"));
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  ASSERT_EQ(r.switches.size(), 2u);
  std::map<std::pair<std::string, int>, std::complex<double>> harmonic;  // (output, h)
  for (const auto& row : res.harmonic.rows) harmonic[{row.output, row.harmonic}] += row.value;
  // The lines are referenced to the rotor's angle (the integral of the speed).
  const size_t n = 480, first = r.time.size() - n - 1;  // 0.12 s: 10 revolutions
  int compared = 0;
  for (const char* name : {"disp.left.y", "disp.right.y", "node15.y", "command.left.y"}) {
    const int c = Column(r, name);
    double largest = 0.0;
    for (int h : {1, 2, 5}) largest = std::max(largest, std::abs(harmonic[{name, h}]));
    ASSERT_GT(largest, 0.0) << name;
    for (int h : {1, 2, 5}) {
      std::complex<double> x = 0.0;
      for (size_t k = first; k < first + n; ++k)
        x += r.values(static_cast<Eigen::Index>(k), c) *
             std::polar(1.0, -h * r.profile.Angle(r.time[k]));
      x *= 2.0 / n;
      const std::complex<double> ref = harmonic[{name, h}];
      EXPECT_LT(std::abs(x - ref) / largest, 1e-3)
          << name << " " << h << "X: time " << x << ", harmonic response " << ref;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 4 * 3);
}

// Free decay equals the closed-loop eigenvalues. Started in a mode of the
// analysed loop (`initial.mode`), the response of every output is one damped
// sinusoid Re(c e^{lambda t}); a second-order linear prediction fitted to the
// samples, y[k+1] = p y[k] + q y[k-1] (least squares; exact for one mode),
// gives z = e^{lambda h} and so lambda (testutil DampedSinusoidEigenvalue). Against the closed-loop
// analysis of the same run (closed_loop_modes.csv: an independent eigen-solve with its own
// refinement) to 1e-3 relative, for a lightly damped (600.5 Hz, 1.7 %) and a heavily damped mode
// (37.9 Hz, 19.7 %) at 6000 rpm (measured: 1-2e-8).
TEST(TimeSimulationModule, FreeDecayHasTheClosedLoopEigenvalues) {
  for (const double f : {600.53, 37.915}) {
    TempDir dir;
    const std::string out = dir.File("decay");
    const double period = 1.0 / f;
    const auto r = RunCli(fmt::format(
        "run {} --set analyses.time_simulation.imbalance=false --set "
        "analyses.time_simulation.runout=false --set 'analyses.time_simulation.initial.mode={} "
        "Hz' --set 'analyses.time_simulation.duration={} s' --set "
        "'analyses.time_simulation.output_step={} s' --set "
        "analyses.time_simulation.tolerances.relative=1e-10 --out {}",
        SourcePath("tests/analyses/data/time_steady.yaml"), f, 8 * period, period / 64, out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto s = nlohmann::json::parse(ReadText(out + "/summary.json"))["time_simulation"];
    const std::complex<double> start(s["initial_mode"]["real_per_s"].get<double>(),
                                     s["initial_mode"]["imag_rad_per_s"].get<double>());
    // The closed-loop analysis's mode nearest it.
    const auto modes = ::ambsynth::testing::ReadCsvCells(out + "/closed_loop_modes.csv");
    std::complex<double> ref = 0.0;
    for (size_t k = 1; k < modes.size(); ++k) {
      const std::complex<double> l(std::stod(modes[k][4]), std::stod(modes[k][5]));
      if (std::abs(l - start) < std::abs(ref - start)) ref = l;
    }
    ASSERT_NEAR(ref.imag() / (2 * kPi), f, 0.01 * f);
    const auto ts = ::ambsynth::testing::ReadCsvCells(out + "/timeseries.csv");
    for (int c : {2, 4}) {  // disp.left.y, disp.right.y (um)
      const double h = std::stod(ts[2][0]) - std::stod(ts[1][0]);
      std::vector<double> y;
      for (size_t k = 1; k < ts.size(); ++k) y.push_back(std::stod(ts[k][c]));
      const std::complex<double> lambda = ::ambsynth::testing::DampedSinusoidEigenvalue(y, h);
      EXPECT_LT(std::abs(lambda - ref) / std::abs(ref), 1e-3)
          << f << " Hz, column " << c << ": time " << lambda << ", eigenvalue " << ref;
    }
  }
}

// The amplifier's current limit, hand-checked. With max_current 4 A above a
// 3 A bias the control current may reach 1 A. A 10 V step injected at the
// left y controller input asks for far more (ga Kp 10 V = 18 A), so from the
// located entry t_e the current loop's reference is held at -1 A. The loop
// (PI, its zero on the coil's pole) is then first order with the corner
// wc = Kpa / L = 51.16 V/A / 5.43 mH = 9425 rad/s:
// ic(t) = -1 A + (ic(t_e) + 1 A) e^{-wc (t - t_e)}, to 1 % in the first
// 0.3 ms (the rotor's back-EMF then grows and the loop lags its ramp by up
// to 2 %). The current never exceeds the limit; unlimited, it would reach
// several amperes.
TEST(TimeSimulationModule, CurrentLimitHoldsTheReferenceAndTheLoopTracksIt) {
  std::vector<std::string> sets = {"analyses.time_simulation.inputs.0.signal=inject.left.y",
                                   "analyses.time_simulation.inputs.0.step=10 V",
                                   "analyses.time_simulation.duration=4 ms",
                                   "analyses.time_simulation.output_step=0.005 ms",
                                   "analyses.time_simulation.speed=0 rpm",
                                   "analyses.time_simulation.tolerances.relative=1e-9",
                                   "model.bearings.left.amplifier.max_current=4 A",
                                   "model.bearings.right.amplifier.max_current=4 A"};
  const RunResults lin = RunAnalyses(LoadStudy(SourcePath(kStudy), sets));
  EXPECT_GT(Output(lin).current_peak, 3.0 + 3.0);
  sets.push_back("analyses.time_simulation.saturation.current=true");
  const Study st = LoadStudy(SourcePath(kStudy), sets);
  const RunResults res = RunAnalyses(st);
  const TimeSimulationOutput& r = Output(res);
  ASSERT_TRUE(r.current_limit_modelled);
  const double te = r.current_limit_first[1];  // left.y
  ASSERT_GT(te, 2e-3);
  ASSERT_LT(te, 2.05e-3);
  EXPECT_GE(r.current_limit_events, 1);
  EXPECT_GT(r.current_limit_time[1], 0.5e-3);
  const int i = Column(r, "current.left.y");
  const auto ic_at = [&](double t) {  // linear between samples
    const size_t k = static_cast<size_t>(t / 5e-6);
    const double w = (t - r.time[k]) / (r.time[k + 1] - r.time[k]);
    return (1 - w) * r.values(static_cast<Eigen::Index>(k), i) +
           w * r.values(static_cast<Eigen::Index>(k + 1), i);
  };
  const Actuator act(st.bearings[0].actuator);
  const Amplifier amp(st.bearings[0].amplifier, act.Resistance(), act.Inductance());
  const double wc = amp.LoopGain() / act.Inductance(), i0 = ic_at(te);
  for (double tau : {0.05e-3, 0.1e-3, 0.2e-3, 0.3e-3}) {
    const double expected = -1.0 + (i0 + 1.0) * std::exp(-wc * tau);
    EXPECT_NEAR(ic_at(te + tau) / expected, 1.0, 0.01) << tau;
  }
  double peak = 0.0;
  for (Eigen::Index k = 0; k < r.values.rows(); ++k)
    peak = std::max(peak, std::abs(r.values(k, i)));
  EXPECT_LE(peak, 1.0 + 1e-6);
  EXPECT_GT(peak, 0.97);
  EXPECT_LE(r.current_peak, 4.0 + 1e-6);
}

// The module's outputs through the command line: timeseries.csv, the
// summary, the metrics, and the report section.
TEST(TimeSimulationModule, RunWritesTheTableSummaryAndMetrics) {
  TempDir dir;
  const std::string out = dir.File("run");
  const auto r = RunCli("run " + SourcePath(kStudy) + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadText(out + "/timeseries.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time_s,disp.left.x_um,disp.left.y_um,disp.right.x_um,disp.right.y_um,node15.y_um,"
            "current.left.y_A,voltage.left.y_V,current.right.y_A,voltage.right.y_V");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 801);  // 0..40 ms every 0.05 ms
  const auto s = nlohmann::json::parse(ReadText(out + "/summary.json"));
  const auto& t = s["time_simulation"];
  EXPECT_EQ(t["samples"], 801);
  EXPECT_GT(t["integrator"]["steps"].get<int>(), 10);
  EXPECT_GT(t["displacement_peak_um"].get<double>(), t["displacement_final_um"].get<double>());
  const auto m = nlohmann::json::parse(ReadText(out + "/metrics.json"));
  for (const char* k : {"time.displacement_peak_um", "time.displacement_final_um",
                        "time.voltage_peak_V", "time.current_peak_A", "time.settling_time_s"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_FALSE(m.contains("time.saturation_time_s"));
  EXPECT_NEAR(m["time.displacement_peak_um"].get<double>(), t["displacement_peak_um"].get<double>(),
              1e-9);
  const std::string html = ReadText(out + "/report.html");
  for (const char* id : {"sec-time-simulation", "plot-time-traces", "plot-time-orbit"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
}

// Bad input: exit code 2 at the value (a --set value's place is the command
// line), nothing written.
TEST(TimeSimulationModule, BadInputIsAnErrorAtTheValue) {
  TempDir dir;
  const std::string base = SourcePath(kStudy);
  const struct {
    std::string set, message;
  } cases[] = {
      {"analyses.time_simulation.inputs.0.signal=force.n15.z", "no input 'force.n15.z'"},
      {"analyses.time_simulation.inputs.0.signal=inject.lfet.y", "did you mean 'inject.left.y'?"},
      {"analyses.time_simulation.inputs.0.signal=force.n99.y", "no input 'force.n99.y'"},
      {"analyses.time_simulation.tolerances.relative=-1e-6", "relative"},
      {"analyses.time_simulation.tolerances.displacement=-1 nm", "displacement"},
      {"analyses.time_simulation.duration=0 s", "duration"},
      {"analyses.time_simulation.output_step=1 s", "longer than the duration"},
      {"analyses.time_simulation.outputs.0=disp.left.z", "no output 'disp.left.z'"},
      {"analyses.time_simulation.inputs.0.at=-1 ms", "at"},
      {"analyses.time_simulation.runout=true", "the study has no disturbances.runout"},
      {"analyses.time_simulation.saturation.current=true", "no amplifier max_current"},
      {"analyses.time_simulation.catcher.stiffness=1e8 N/m' --set "
       "'analyses.time_simulation.catcher.clearance=0 mm",
       "clearance"},
      {"analyses.time_simulation.catcher.stiffness=-1e8 N/m", "stiffness"},
      {"analyses.time_simulation.actuator=quadratic", "actuator"},
      {"analyses.time_simulation.digital=sampled", "'sampled' needs digital controllers"},
      {"analyses.time_simulation.catcher.stiffness=1e8 N/m' --set "
       "'analyses.time_simulation.catcher.surface=middle",
       "surface"},
  };
  for (const auto& c : cases) {
    const std::string out = dir.File("out");
    const auto r = RunCli("run " + base + " --set '" + c.set + "' --out " + out);
    EXPECT_EQ(r.exit_code, 2) << c.set << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.set << "\n" << r.err;
    EXPECT_NE(r.err.find("<command line>: error:"), std::string::npos) << c.set << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.set;
  }
  // A table whose times do not ascend, and two kinds of function in one input.
  const std::string text = ReadText(base);
  const std::string step = "      - {signal: force.n15.y, step: -50 N, at: 2 ms}\n";
  ASSERT_NE(text.find(step), std::string::npos);
  const auto with = [&](const std::string& input) {
    std::string t = text;
    t.replace(t.find(step), step.size(), input);
    return dir.Write("bad.yaml", t);
  };
  auto r = RunCli("validate " +
                  with("      - {signal: force.n15.y, table: {time: [0 s, 2 ms, 1 ms], value: "
                       "[0 N, 1 N, 2 N]}}\n"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("table times must ascend strictly"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 ms"), std::string::npos) << r.err;  // the offending value
  r = RunCli("validate " +
             with("      - {signal: force.n15.y, step: 1 N, sine: {amplitude: 1 N, frequency: 1 "
                  "Hz}}\n"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("exactly one of step"), std::string::npos) << r.err;
  r = RunCli("validate " + with("      - {signal: force.n15.y, step: 1 V}\n"));
  EXPECT_EQ(r.exit_code, 2) << r.err;  // a voltage where a force is driven
  // A speed table whose times do not ascend.
  const std::string table = dir.Write(
      "table.yaml", "include: " + base +
                        "\nanalyses:\n  time_simulation:\n    speed: {time: [0 s, 1 s, 1 s], "
                        "speed: [0 rpm, 100 rpm, 200 rpm]}\n");
  r = RunCli("validate " + table);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("ascend strictly"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ambsynth
