// The frequency_response analysis module (src/analyses/frequency_response):
// registration, its place in the closed-loop speed range, and the static
// compliance of the AMB rig against the closed form.
#include "ambsynth/analyses/frequency_response.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>

#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::SourcePath;

constexpr double kPi = 3.14159265358979323846;

// tests/study/data/amb_rig.yaml with the pair force.n1.x -> node1.x at 0.01 Hz
// at spin speed `speed`.
Study RigWithPair(const std::string& speed) {
  testing::TempDir dir;
  const std::string file = dir.Write(
      "rig.yaml", testing::ReadText(SourcePath("tests/study/data/amb_rig.yaml")) +
                      "  frequency_response: {speed: " + speed +
                      ", frequencies: [0.01 Hz], pairs: [{input: force.n1.x, output: node1.x}]}\n");
  return LoadStudy(file);
}

TEST(FrequencyResponseModule, IsRegisteredOnTheClosedLoop) {
  EXPECT_EQ(FindAnalysisModule("frequency_response"), &FrequencyResponseAnalysis());
  EXPECT_EQ(FrequencyResponseAnalysis().stage(), AnalysisStage::kClosedLoop);
}

// The rig's closed-loop speeds reach 20,000 rpm; a response at 30,000 rpm
// extends the closed-loop speed range (which sets the default band).
TEST(FrequencyResponseModule, ItsSpeedIsPartOfTheClosedLoopRange) {
  EXPECT_NEAR(MaxClosedLoopSpeed(RigWithPair("0 rpm")), 20000 * kPi / 30, 1e-9);
  EXPECT_NEAR(MaxClosedLoopSpeed(RigWithPair("30000 rpm")), 30000 * kPi / 30, 1e-9);
}

// At 0.01 Hz the 5 kg mass on the bearing and its beam is static: x / F =
// 1 / (k_beam + Ki ga Gs Kp - Ks), with the beam a guided cantilever (node 2
// fixed, node 1's rotations fixed) of Timoshenko theory, 1 / k_beam = L^3 /
// (12 EI) + L / (kappa G A), kappa = Cowper's 6 (1 + nu) / (7 + 6 nu) for a
// solid circle, and the bearing's Ki, Ks from the magnetic circuit
// (magnetics/actuator.h, checked against its closed forms in
// tests/magnetics). Inertia (m w^2 / k ~ 1e-7) and the controller's derivative
// and roll-off (~1e-6) are below the 1e-5 tolerance.
TEST(FrequencyResponseModule, StaticComplianceOfTheRigMatchesTheClosedForm) {
  const Study st = RigWithPair("0 rpm");
  const RunResults res = RunAnalyses(st);
  const auto* out =
      dynamic_cast<const FrequencyResponseOutput*>(res.ModuleOutput("frequency_response"));
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(out->responses.size(), 1u);
  ASSERT_EQ(out->responses[0].value.size(), 1u);
  const double E = 200e9, nu = 0.3, d = 5e-3, L = 0.1;
  const double I = kPi * std::pow(d, 4) / 64, A = kPi * d * d / 4, G = E / (2 * (1 + nu));
  const double kappa = 6 * (1 + nu) / (7 + 6 * nu);
  const double k_beam = 1.0 / (L * L * L / (12 * E * I) + L / (kappa * G * A));
  const BearingSpec& b = st.bearings.front();
  const Actuator act(b.actuator);
  const double k_amb = act.Ki() * b.amplifier.gain * b.sensor_x.gain * 3.0 - act.Ks();
  const double expected = 1.0 / (k_beam + k_amb);
  const std::complex<double> h = out->responses[0].value[0];
  EXPECT_NEAR(std::abs(h), expected, 1e-5 * expected);
  EXPECT_NEAR(std::arg(h), 0.0, 1e-4);
  EXPECT_GT(k_amb, 0.0);
}

}  // namespace
}  // namespace ambsynth
