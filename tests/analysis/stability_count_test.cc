// The certified root count (analysis/stability_count.h) on the analytic rig
// of tests/testutil/amb_rig.h, against the eigenvalues (dgeevx) of the same
// analysed loop: an independent method on the same model.
#include "ambsynth/analysis/stability_count.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "ambsynth/linalg/dense_eigen.h"
#include "testutil/amb_rig.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::MakeRig;
using ::ambsynth::testing::Rig;
using ::ambsynth::testing::RigModel;
using cd = std::complex<double>;

Rig RigWith(bool digital) {
  Rig r = MakeRig();
  if (digital) {
    for (auto& c : r.def.controllers) {
      c.digital.sample_rate_hz = 10e3;
      c.digital.computation_delay = 30e-6;
    }
    r.def.bearings[0].amplifier.delay = 20e-6;
  }
  return r;
}

StabilityCountOptions Options(const ClosedLoopModalSolver& solver) {
  StabilityCountOptions o;
  o.w_ref = 2 * 3.14159265358979323846 * solver.band_hz();
  return o;
}

// Roots of the closed loop of damping ratio below `zc` (dgeevx; sampled
// data: of the principal log(z) / T).
int BelowDamping(const LoopPlant& plant, const std::vector<ControllerBlocks>& k, double zc) {
  std::vector<StateSpace> series;
  for (const ControllerBlocks& c : k) {
    StateSpace g = c.front();
    for (size_t i = 1; i < c.size(); ++i) g = Series(g, c[i]);
    series.push_back(g);
  }
  Eigen::MatrixXd A, B;
  CloseAtControllers(plant, series, &A, &B);
  const Eigen::VectorXcd v = GeneralEigen(A, false).values;
  int n = 0;
  for (long i = 0; i < v.size(); ++i) {
    const cd l = plant.T > 0 ? std::log(v(i)) / plant.T : v(i);
    if (l.real() > -zc * std::abs(l)) ++n;
  }
  return n;
}

// Over a grid of gains from unstable (no P against the negative stiffness, no
// D) through stable to unstable again (high D), the count is certified and
// equals the number of unstable eigenvalues, on the continuous loop and on
// the exact sampled-data loop.
TEST(StabilityCount, RigCountEqualsTheUnstableEigenvalues) {
  for (const bool digital : {false, true}) {
    const Rig r = RigWith(digital);
    const RotorModel model(RigModel(r));
    const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
    ASSERT_TRUE(solver.ok()) << solver.message();
    ASSERT_EQ(solver.sampled(), digital);
    const LoopPlant plant = solver.Plant(0.0);
    const StabilityCounter counter(plant, AnalysedControllerBlocks(solver, r.def.controllers, 0.0),
                                   Options(solver));
    ASSERT_TRUE(counter.ok()) << counter.message();
    int stable = 0, unstable = 0;
    for (double kp : {0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 40.0})
      for (double kd : {0.0, 0.0005, 0.002, 0.004, 0.01, 0.03}) {
        std::vector<ControllerSpec> specs = r.def.controllers;
        for (auto& c : specs) {
          c.kp = kp;
          c.kd = kd;
        }
        if (kp == 0.0 && kd == 0.0) continue;  // CheckController: no P, I or D
        const auto k = AnalysedControllerBlocks(solver, specs, 0.0);
        const StabilityCount c = counter.Count(k);
        const int ref = EigenvalueCount(plant, k);
        ASSERT_TRUE(c.certified) << "digital " << digital << " kp " << kp << " kd " << kd << ": "
                                 << c.reason;
        EXPECT_EQ(c.unstable, ref)
            << "digital " << digital << " kp " << kp << " kd " << kd << " winding " << c.winding;
        (ref == 0 ? stable : unstable)++;
        // The close-call boundaries: the roots of damping ratio below +-zc
        // (sampled data: of log(z) / T, the contour a closed spiral through
        // z = 1), against the same eigenvalues.
        for (const double zc : {kCloseCallDamping, -kCloseCallDamping}) {
          const StabilityCount t = counter.Count(k, zc);
          ASSERT_TRUE(t.certified) << "digital " << digital << " kp " << kp << " kd " << kd
                                   << " zc " << zc << ": " << t.reason;
          EXPECT_EQ(t.unstable, BelowDamping(plant, k, zc))
              << "digital " << digital << " kp " << kp << " kd " << kd << " zc " << zc;
        }
        EXPECT_FALSE(counter.Count(k, 0.3).certified);  // no contour kept there
      }
    // Both verdicts occur, and the unstable counts reach beyond one root pair.
    EXPECT_GT(stable, 5) << digital;
    EXPECT_GT(unstable, 5) << digital;
  }
}

// The base design itself counts its own eigenvalues (f = 1 on the contour).
TEST(StabilityCount, TheBaseCountsItsOwnEigenvalues) {
  const Rig r = RigWith(true);
  const RotorModel model(RigModel(r));
  const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
  std::vector<ControllerSpec> specs = r.def.controllers;
  for (auto& c : specs) c.kp = 0.5;  // below the negative stiffness: one real root per axis
  const auto k = AnalysedControllerBlocks(solver, specs, 0.0);
  const LoopPlant plant = solver.Plant(0.0);
  const StabilityCounter counter(plant, k, Options(solver));
  ASSERT_TRUE(counter.ok()) << counter.message();
  EXPECT_EQ(counter.base_unstable(), EigenvalueCount(plant, k));
  EXPECT_EQ(counter.base_unstable(), 2);
  const StabilityCount c = counter.Count(k);
  ASSERT_TRUE(c.certified) << c.reason;
  EXPECT_EQ(c.unstable, 2);
  EXPECT_NEAR(c.winding, 0.0, 1e-12);
}

// The plant closed by the controllers is the analysed loop: the same
// eigenvalues as Analysed (continuous: the kStates reduction; sampled data:
// the sampled kOpen plant with its delay lines and the Tustin chains).
TEST(StabilityCount, ThePlantClosedByTheControllersIsTheAnalysedLoop) {
  for (const bool digital : {false, true}) {
    const Rig r = RigWith(digital);
    const RotorModel model(RigModel(r));
    const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
    Eigen::MatrixXd A, B;
    CloseAtControllers(solver.Plant(0.0), solver.Controllers(r.def.controllers, 0.0), &A, &B);
    const AnalysedLoop an = solver.Analysed(0.0);
    ASSERT_EQ(A.rows(), an.A.rows());
    const Eigen::VectorXcd a = GeneralEigen(A, false).values, b = GeneralEigen(an.A, false).values;
    std::vector<bool> used(b.size(), false);
    for (long i = 0; i < a.size(); ++i) {
      long best = -1;
      for (long j = 0; j < b.size(); ++j)
        if (!used[j] && (best < 0 || std::abs(a(i) - b(j)) < std::abs(a(i) - b(best)))) best = j;
      used[best] = true;
      EXPECT_NEAR(std::abs(a(i) - b(best)), 0.0, 1e-9 * std::max(1.0, std::abs(a(i))))
          << "digital " << digital << " eigenvalue " << a(i);
    }
  }
}

// A controller pole on the boundary (a pure integrator, s = 0, appended to
// each chain as 1 + 1/s) leaves the count uncertified, with the reason,
// rather than counted either way.
TEST(StabilityCount, APoleOnTheBoundaryIsNotCounted) {
  const Rig r = RigWith(false);
  const RotorModel model(RigModel(r));
  const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
  const StabilityCounter counter(
      solver.Plant(0.0), AnalysedControllerBlocks(solver, r.def.controllers, 0.0), Options(solver));
  std::vector<ControllerBlocks> k = AnalysedControllerBlocks(solver, r.def.controllers, 0.0);
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 1);
  for (auto& chain : k) chain.push_back(StateSpace{Eigen::MatrixXd::Zero(1, 1), one, one, one});
  const StabilityCount c = counter.Count(k);
  EXPECT_FALSE(c.certified);
  EXPECT_NE(c.reason.find("controller pole on the boundary"), std::string::npos) << c.reason;
}

// Matches every eigenvalue of `a` to the nearest unused one of `b`: the
// largest distance relative to max(1, |a_i|).
double EigenvalueDistance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::VectorXcd a = GeneralEigen(A, false).values, b = GeneralEigen(B, false).values;
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(b.size(), false);
  double worst = 0.0;
  for (long i = 0; i < a.size(); ++i) {
    long best = -1;
    for (long j = 0; j < b.size(); ++j)
      if (!used[j] && (best < 0 || std::abs(a(i) - b(j)) < std::abs(a(i) - b(best)))) best = j;
    used[best] = true;
    worst = std::max(worst, std::abs(a(i) - b(best)) / std::max(1.0, std::abs(a(i))));
  }
  return worst;
}

// The rig with an amplifier delay and an eddy-current lag (every state of
// ActuatorModel), continuous.
Rig PortRig() {
  Rig r = RigWith(false);
  r.def.bearings[0].amplifier.delay = 20e-6;
  r.def.bearings[0].actuator.eddy_current_corner = 2 * 3.14159265358979323846 * 3000.0;
  return r;
}

// The port form (the loop split at the actuators too) closed by the
// controllers and the actuators has the eigenvalues of the plain plant
// closed by the controllers, for the base geometry and for another one (the
// plain plant of that geometry built anew).
TEST(StabilityCount, PortPlantClosedByTheActuatorsIsTheLoop) {
  const Rig r = PortRig();
  const RotorModel model(RigModel(r));
  const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
  ASSERT_TRUE(solver.ok()) << solver.message();
  const LoopPlant ports = solver.PortPlant(0.0);
  EXPECT_TRUE(ports.ports);
  EXPECT_EQ(ports.C.rows(), 6);
  for (const double turns : {120.0, 90.0}) {
    ClosedLoopDefinition def = r.def;
    def.bearings[0].actuator.turns = static_cast<int>(turns);
    def.bearings[0].actuator.bias_current = turns == 120.0 ? 2.0 : 2.6;
    const ClosedLoopModalSolver own(model, def, model.K(), ClosedLoopModalOptions{});
    Eigen::MatrixXd A, B;
    CloseAtControllers(own.Plant(0.0), own.Controllers(def.controllers, 0.0), &A, &B);
    const Eigen::MatrixXd P =
        CloseAtPorts(ports, AnalysedAxisDesigns(solver, def.bearings, def.controllers, 0.0));
    EXPECT_LE(EigenvalueDistance(P, A), 1e-9) << "turns " << turns;
  }
  EXPECT_THROW(ClosedLoopModalSolver(model, RigWith(true).def, model.K(), {}).PortPlant(0.0),
               std::invalid_argument);
}

// Over a grid of geometries (turns, bias) and gains, the port-form count
// against a base design equals the unstable eigenvalues of each design's own
// plain loop (its actuator inside the plant), at the boundary and at the
// close-call boundaries.
TEST(StabilityCount, PortFormCountsGeometryChanges) {
  const Rig r = PortRig();
  const RotorModel model(RigModel(r));
  const ClosedLoopModalSolver solver(model, r.def, model.K(), ClosedLoopModalOptions{});
  const LoopPlant ports = solver.PortPlant(0.0);
  const StabilityCounter counter(
      ports, AnalysedAxisDesigns(solver, r.def.bearings, r.def.controllers, 0.0), Options(solver));
  ASSERT_TRUE(counter.ok()) << counter.message();
  EXPECT_TRUE(counter.ports());
  int stable = 0, unstable = 0;
  for (const int turns : {80, 120, 160})
    for (const double bias : {1.2, 2.0, 3.0})
      for (const double kp : {0.5, 2.0, 5.0, 20.0})
        for (const double kd : {0.0005, 0.004, 0.03}) {
          ClosedLoopDefinition def = r.def;
          def.bearings[0].actuator.turns = turns;
          def.bearings[0].actuator.bias_current = bias;
          for (auto& c : def.controllers) {
            c.kp = kp;
            c.kd = kd;
          }
          const auto design = AnalysedAxisDesigns(solver, def.bearings, def.controllers, 0.0);
          const ClosedLoopModalSolver own(model, def, model.K(), ClosedLoopModalOptions{});
          const LoopPlant plain = own.Plant(0.0);
          const auto k = AnalysedControllerBlocks(own, def.controllers, 0.0);
          const std::string at = fmt::format("turns {} bias {} kp {} kd {}", turns, bias, kp, kd);
          const StabilityCount c = counter.Count(design);
          ASSERT_TRUE(c.certified) << at << ": " << c.reason;
          // A few hundred points at most: the trapezoid check needs the
          // right derivative of every block (a wrong one halves on).
          EXPECT_LT(c.points, 1000) << at;
          const int ref = EigenvalueCount(plain, k);
          EXPECT_EQ(c.unstable, ref) << at;
          EXPECT_EQ(EigenvalueCount(ports, design), ref) << at;
          (ref == 0 ? stable : unstable)++;
          for (const double zc : {kCloseCallDamping, -kCloseCallDamping}) {
            const StabilityCount t = counter.Count(design, zc);
            ASSERT_TRUE(t.certified) << at << " zc " << zc << ": " << t.reason;
            EXPECT_EQ(t.unstable, BelowDamping(plain, k, zc)) << at << " zc " << zc;
          }
          const DecidedCount d = DecideCount(&counter, ports, design, {});
          EXPECT_EQ(d.unstable, ref) << at;
        }
  EXPECT_GT(stable, 10);
  EXPECT_GT(unstable, 10);
  // A plain design on a port-form counter is refused, with the reason.
  const StabilityCount wrong =
      counter.Count(AnalysedControllerBlocks(solver, r.def.controllers, 0.0));
  EXPECT_FALSE(wrong.certified);
  EXPECT_NE(wrong.reason.find("port-form"), std::string::npos) << wrong.reason;
}

}  // namespace
}  // namespace ambsynth
