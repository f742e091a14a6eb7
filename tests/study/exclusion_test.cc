// The closed-loop verdict covers every retained mode; exclusions need a reason
// and are taken only for gain-stabilised modes (analysis/closed_loop_modal.h).
//
// The rig (tests/study/data/amb_rig.yaml): a mass on one magnetic bearing and,
// not connected to it, a spinning Jeffcott wheel whose forward whirl is
// unstable at 20,000 rpm (internal damping beta = 1e-4 s against 20 N s/m
// external), far above the study's 100 Hz band. Provenance of the numbers:
//  - the wheel's frequency: a central disk on a fixed-fixed shaft,
//    k = 192 E I / L^3 = 2.356e6 N/m (E 200 GPa, d 10 mm, L 200 mm), mass
//    1 kg + 0.371 of the shaft's 0.123 kg (Rayleigh), f = sqrt(k / m) / 2 pi =
//    238.5 Hz; shear and rotary inertia (Timoshenko) lower it by about 1 %:
//    asserted within 3 %;
//  - its onset speed Omega = wn (1 + ce / ci), ci = beta k = 235.6 N s/m:
//    about 1.085 wn = 15,500 rpm, so it is stable at 0 rpm and unstable at
//    20,000 rpm (the Jeffcott closed form, tests/analysis/rotating_damping_test.cc);
//  - its loop gain: the wheel is not coupled to the bearing, so |L| around it
//    is the rig's own loop gain there, well below -6 dB (|L| of the modal
//    expansion is checked against the full sparse model below).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/core/units.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadCsvCells;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

constexpr double kWheelHz = 238.5;  // Jeffcott estimate (header)

// A study that includes the rig and adds `exclude` to its closed-loop analysis.
std::string RigStudy(const TempDir& dir, const std::string& exclude) {
  std::string text = "include: " + SourcePath("tests/study/data/amb_rig.yaml") + "\n";
  if (!exclude.empty())
    text += "analyses:\n  closed_loop:\n    exclude:\n      - " + exclude + "\n";
  return dir.Write("study.yaml", text);
}

// The stability.csv row of a speed as column -> value.
std::map<std::string, std::string> StabilityRow(const std::string& dir, const std::string& rpm) {
  const auto rows = ReadCsvCells(dir + "/stability.csv");
  std::map<std::string, std::string> out;
  for (size_t r = 1; r < rows.size(); ++r)
    if (rows[r][0] == rpm)
      for (size_t c = 0; c < rows[0].size() && c < rows[r].size(); ++c)
        out[rows[0][c]] = rows[r][c];
  return out;
}

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(ReadText(dir + "/summary.json"));
}

TEST(Exclusion, UnstableModeAboveTheBandMakesTheLoopUnstableAndIsNamed) {
  TempDir dir;
  const std::string out = dir.File("out");
  const auto r = RunCli("run " + RigStudy(dir, "") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("closed loop: UNSTABLE at 1 of 2 speeds"), std::string::npos) << r.err;
  auto at0 = StabilityRow(out, "0"), at20k = StabilityRow(out, "20000");
  EXPECT_EQ(at0["stable"], "true");
  EXPECT_EQ(at20k["stable"], "false");
  EXPECT_EQ(at20k["unstable_modes"], "1");
  EXPECT_EQ(at20k["worst_mode_label"], "structure");
  EXPECT_NEAR(std::stod(at20k["worst_mode_hz"]), kWheelHz, 0.03 * kWheelHz);
  EXPECT_LT(std::stod(at20k["worst_damping_ratio"]), 0.0);
  const nlohmann::json s = Summary(out);
  EXPECT_FALSE(s["stability"]["stable"].get<bool>());
  EXPECT_NEAR(s["stability"]["worst_mode"]["freq_hz"].get<double>(), kWheelHz, 0.03 * kWheelHz);
  EXPECT_LT(s["stability"]["band_hz"].get<double>(), kWheelHz);  // the mode is above the band
}

TEST(Exclusion, RefusedWhenTheLoopGainIsAboveTheThreshold) {
  TempDir dir;
  const std::string out = dir.File("out");
  // The rig's |L| near the wheel is about -16 dB: above a -40 dB threshold.
  const auto r = RunCli("run " +
                        RigStudy(dir,
                                 "{above: 200 Hz, below: 300 Hz, label: structure, reason: "
                                 "\"the wheel is not coupled to the bearing\", "
                                 "max_loop_gain_db: -40}") +
                        " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("refused"), std::string::npos) << r.err;
  auto at20k = StabilityRow(out, "20000");
  EXPECT_EQ(at20k["stable"], "false");
  EXPECT_EQ(at20k["excluded"], "0");
  EXPECT_EQ(at20k["refused"], "2");  // the wheel's forward and backward whirl
  const nlohmann::json ex = Summary(out)["stability"]["exclusions"];
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_TRUE(ex[0]["excluded"].empty());
  ASSERT_EQ(ex[0]["refused"].size(), 4u);  // two modes at each of the two speeds
  for (const auto& m : ex[0]["refused"]) EXPECT_GT(m["loop_gain_peak_db"].get<double>(), -40.0);
}

TEST(Exclusion, GainStabilisedModeIsExcludedAndListed) {
  TempDir dir;
  const std::string out = dir.File("out");
  const std::string reason = "the wheel is not coupled to the bearing";
  const auto r =
      RunCli("run " +
             RigStudy(dir, "{above: 200 Hz, below: 300 Hz, label: structure, reason: \"" + reason +
                               "\"}") +
             " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("closed loop: STABLE"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("takes out 1 unstable mode"), std::string::npos) << r.err;
  auto at20k = StabilityRow(out, "20000");
  EXPECT_EQ(at20k["stable"], "true");
  EXPECT_EQ(at20k["excluded"], "2");
  EXPECT_EQ(at20k["excluded_unstable"], "1");
  EXPECT_EQ(at20k["refused"], "0");
  // Listed by frequency: the wheel's backward and forward whirl.
  const std::string hz = at20k["excluded_hz"];
  ASSERT_NE(hz.find(';'), std::string::npos) << hz;
  for (const std::string& f : {hz.substr(0, hz.find(';')), hz.substr(hz.find(';') + 1)})
    EXPECT_NEAR(std::stod(f), kWheelHz, 0.03 * kWheelHz) << hz;
  const nlohmann::json ex = Summary(out)["stability"]["exclusions"];
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(ex[0]["reason"], reason);
  EXPECT_NEAR(ex[0]["max_loop_gain_db"].get<double>(), -6.0, 1e-12);
  int unstable = 0;
  for (const auto& m : ex[0]["excluded"]) {
    EXPECT_NEAR(m["freq_hz"].get<double>(), kWheelHz, 0.03 * kWheelHz);
    EXPECT_LT(m["loop_gain_peak_db"].get<double>(), -6.0);
    if (m["unstable"].get<bool>()) {
      ++unstable;
      EXPECT_EQ(m["speed_rpm"].get<double>(), 20000.0);
      EXPECT_LT(m["damping_ratio"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(unstable, 1);
  // closed_loop_modes.csv marks them.
  const auto modes = ReadCsvCells(out + "/closed_loop_modes.csv");
  int excluded = 0;
  const auto col = [&](const std::string& name) {
    for (size_t c = 0; c < modes[0].size(); ++c)
      if (modes[0][c] == name) return c;
    return modes[0].size();
  };
  for (size_t k = 1; k < modes.size(); ++k) excluded += modes[k][col("excluded")] == "excluded";
  EXPECT_EQ(excluded, 4);
}

TEST(Exclusion, NeedsAReason) {
  TempDir dir;
  const std::string study = RigStudy(dir, "{above: 200 Hz}");
  const auto r = RunCli("validate " + study);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("study.yaml:5:9: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("needs a 'reason'"), std::string::npos) << r.err;
  const auto r2 = RunCli("validate " + RigStudy(dir, "{above: 200 Hz, reason: \"  \"}"));
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("must not be empty"), std::string::npos) << r2.err;
}

// The loop gains of the modal expansion (what the per-mode |L| and the
// exclusion evidence use) equal the full sparse model's L = 1/S - 1.
TEST(ModalLoopGain, EqualsTheFullModelLoopGain) {
  const Study st = LoadStudy(SourcePath("tests/study/data/amb_rig.yaml"));
  ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  const ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K,
                                     MakeClosedLoopOptions(st));
  ASSERT_TRUE(solver.ok());
  const double omega = RpmToRadPerSec(10000.0);
  const ClosedLoopModalResult r = solver.Solve(omega);
  ASSERT_TRUE(r.expansion);
  std::vector<double> w;
  for (double f : {5.0, 50.6, 120.0, 236.9, 500.0, 2000.0}) w.push_back(2 * kPi * f);
  const std::vector<AxisResponse> s = Sensitivity(setup.def, omega, w);
  ASSERT_EQ(s.size(), 2u);
  for (size_t k = 0; k < w.size(); ++k) {
    const Eigen::VectorXcd se = r.expansion->Sensitivity(w[k]);
    for (int j = 0; j < 2; ++j)
      EXPECT_LT(std::abs(se(j) - s[j].value[k]), 1e-8 * std::abs(s[j].value[k]))
          << "axis " << j << " at " << w[k] / (2 * kPi) << " Hz";
  }
}

}  // namespace
}  // namespace ambsynth
