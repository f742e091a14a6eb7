// The flywheel flagship (studies/flywheel_baseline.yaml) and its variants.
// Provenance: the `002` seed (over 1000 closed-loop states, L588-590; stable
// 0-20,000 rpm; the low-speed instability with all notches on, L573-578; the
// coil voltage about 120 V at Kp = 8 and 70 V at Kp = 2 at the operating
// speed, L726-753; the notches lowering the voltage, L686-688), the 150 V
// amplifier and 254 um catcher clearance of the bearing file, ISO 14839-3
// zone A below 3, and representative-model golden values labelled as such
// (from the run recorded in the study header).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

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

// Rows of a CSV as column -> value maps.
std::vector<std::map<std::string, std::string>> Table(const std::string& path) {
  const auto cells = ReadCsvCells(path);
  std::vector<std::map<std::string, std::string>> rows;
  for (size_t r = 1; r < cells.size(); ++r) {
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < cells[0].size() && c < cells[r].size(); ++c)
      row[cells[0][c]] = cells[r][c];
    rows.push_back(row);
  }
  return rows;
}

// The README example, run as a user runs it.
TEST(FlywheelBaseline, FlagshipIsStableOverEveryRetainedModeWithinTheAmplifier) {
  TempDir dir;
  const std::string out = dir.File("run");
  const auto r = RunCli("run " + SourcePath("studies/flywheel_baseline.yaml") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("closed loop: STABLE at every speed 0-20000 rpm"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("error:"), std::string::npos) << r.err;  // no verdict line in red

  // Every retained mode at 21 speeds, the verdict converged (finer level).
  const auto st = Table(out + "/stability.csv");
  ASSERT_EQ(st.size(), 21u);
  for (const auto& s : st) {
    EXPECT_EQ(s.at("stable"), "true") << s.at("speed_rpm");
    EXPECT_EQ(s.at("unstable_modes"), "0");
    EXPECT_EQ(s.at("excluded"), "0");  // nothing left out
    EXPECT_EQ(s.at("verdict_converged"), "true");
    EXPECT_EQ(s.at("undecided"), "0");
    EXPECT_GT(std::stoi(s.at("retained_modes")), 150);
    EXPECT_GT(std::stod(s.at("min_damping_ratio")), 0.0);
  }
  const nlohmann::json j = nlohmann::json::parse(ReadText(out + "/summary.json"));
  // Seed L588-590: over 1096 structural states plus the controller's.
  EXPECT_GT(j["closed_loop"]["states"].get<int>(), 1096);
  EXPECT_LT(j["closed_loop"]["max_backward_error"].get<double>(), 1e-12);

  // ISO 14839-3 zone A at every checked speed; golden: 2.903 at 6000 rpm, where
  // the tracking notches switch on.
  EXPECT_TRUE(j["sensitivity"]["valid"].get<bool>());
  EXPECT_EQ(j["sensitivity"]["zone_worst"], "A");
  EXPECT_LT(j["sensitivity"]["peak_max"].get<double>(), 3.0);
  EXPECT_NEAR(j["sensitivity"]["peak_max"].get<double>(), 2.903, 0.01);
  EXPECT_NEAR(j["sensitivity"]["peak_max_at_rpm"].get<double>(), 6000.0, 1e-6);
  for (const auto& a : j["margins"]["axes"]) {
    EXPECT_GT(a["phase_margin_min_deg"].get<double>(), 25.0);  // golden 31.5-32.1 deg
    EXPECT_GT(a["disk_margin"].get<double>(), 0.45);           // golden 0.53-0.57
  }

  // Imbalance + the seed's 23 runout harmonics at 173 speeds: every speed has a
  // steady state and the coil stays within the 150 V amplifier with margin.
  EXPECT_EQ(j["harmonic_response"]["invalid_speeds"].get<int>(), 0);
  EXPECT_TRUE(j["voltage"]["complete"].get<bool>());
  EXPECT_LT(j["voltage"]["peak_max_V"].get<double>(), 150.0);
  EXPECT_GT(j["voltage"]["margin_min"].get<double>(), 0.2);
  EXPECT_NEAR(j["voltage"]["peak_max_V"].get<double>(), 111.06, 0.5);  // golden, 5800 rpm
  double at20k = 0.0;
  for (const auto& v : Table(out + "/voltage_margin.csv"))
    if (std::stod(v.at("speed_rpm")) == 20000.0)
      at20k = std::max(at20k, std::stod(v.at("peak_voltage_V")));
  EXPECT_NEAR(at20k, 98.02, 0.5);  // golden; the seed: about 120 V (L751-753)
  EXPECT_GT(j["current"]["margin_min"].get<double>(), 0.0);  // within the coil rating
  EXPECT_EQ(j["displacement"]["zone_worst"], "A");
  EXPECT_LT(j["displacement"]["ratio_max"].get<double>(), 0.3);

  // API 617 against the seed's operating speed, 20,000 rpm (the study's
  // header): golden, ten peaks on the study's speed grid (4 rpm where the
  // housing-mount peaks are sharp, so that every half-power band holds at
  // least 3 grid speeds): the largest AF 14.2 at the rotor nodes near 231
  // rpm, the right bearing's 9992 rpm and its rotor node's 10,103 rpm peaks
  // (AF 2.9-3.1), two shoulders of the bearings' relative motion near 341
  // and 353 rpm without an upper half-power point (judged against the
  // largest requirement, 16 %), every separation margin met.
  EXPECT_NE(r.err.find("API 617: 10 peak(s) of the imbalance response (2 without a half-power "
                       "point on one side: no AF, judged against the largest margin), AF 14.20 "
                       "at most; every separation margin met against the 20000 rpm operating "
                       "speed"),
            std::string::npos)
      << r.err;
  const auto api = Table(out + "/api617.csv");
  ASSERT_EQ(api.size(), 10u);
  int undetermined = 0;
  for (const auto& p : api) {
    EXPECT_EQ(p.at("meets"), "true") << p.at("location") << " " << p.at("critical_speed_rpm");
    EXPECT_EQ(p.at("resolved"), "true") << p.at("location") << " " << p.at("critical_speed_rpm");
    if (p.at("amplification_factor").empty()) {
      ++undetermined;
      EXPECT_LT(std::stod(p.at("critical_speed_rpm")), 400.0);
      EXPECT_EQ(p.at("separation_margin_required"), "0.16");  // the largest of any AF
    } else if (std::stod(p.at("amplification_factor")) >= 2.5) {
      // SM = 17 (1 - 1/(AF - 1.5)) %, about 5-16 % here; present 98 % and more.
      EXPECT_GT(std::stod(p.at("separation_margin")), 0.9);
    }
  }
  EXPECT_EQ(undetermined, 2);
}

// The flagship at one speed with the analyses cut down to what the trend needs.
double VoltageAt20k(const std::vector<std::string>& sets,
                    const std::string& study = "studies/flywheel_baseline.yaml") {
  Study st = LoadStudy(SourcePath(study), sets);
  st.sensitivity.enabled = false;
  st.modules.erase(std::remove_if(st.modules.begin(), st.modules.end(),
                                  [](const ModuleAnalysis& m) {
                                    return m.module->name() == "frequency_response";
                                  }),
                   st.modules.end());
  st.closed_loop.speeds = {RpmToRadPerSec(20000.0)};
  st.harmonic_response.options.speeds = {RpmToRadPerSec(20000.0)};
  const RunResults res = RunAnalyses(st);
  EXPECT_TRUE(res.stability.at(0).stable);
  double v = 0.0;
  for (const auto& row : res.harmonic.voltage) {
    EXPECT_TRUE(row.valid);
    v = std::max(v, row.peak);
  }
  return v;
}

// The seed's trends: the coil voltage at 20,000 rpm grows with Kp (the seed:
// 70 V at Kp = 2, Kint = 20 and 120 V at Kp = 8, Kint = 80; ratio 1.7) and the
// cascaded notches lower it (the seed: "almost 1000 V" without them).
TEST(FlywheelBaseline, VoltageTrendsOfTheSeed) {
  const double kp8 = VoltageAt20k({});
  const double kp2 = VoltageAt20k({"controllers.0.kp=2", "controllers.0.kint=20"});
  EXPECT_NEAR(kp8, 98.02, 0.5);  // golden (flagship run)
  EXPECT_NEAR(kp2, 69.76, 0.5);  // golden; the seed's 70 V
  EXPECT_GT(kp8 / kp2, 1.2);     // the seed's direction (its ratio 1.7; here 1.40)
  const double without = VoltageAt20k({}, "studies/flywheel_baseline_no_notches.yaml");
  EXPECT_NEAR(without, 198.3, 1.0);  // golden
  EXPECT_GT(without, 1.5 * kp8);
}

// With every notch on at every speed the loop is unstable at low speed through
// notch poles (labelled controller modes): the seed's observation.
TEST(FlywheelBaseline, NoScheduleIsUnstableAtLowSpeed) {
  const Study st = LoadStudy(SourcePath("studies/flywheel_baseline_no_schedule.yaml"));
  ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K, MakeClosedLoopOptions(st));
  ASSERT_TRUE(solver.ok());
  for (double rpm : {1000.0, 2000.0}) {
    const ClosedLoopModalResult r = solver.Solve(RpmToRadPerSec(rpm));
    EXPECT_FALSE(r.stability.stable) << rpm << " rpm";
    bool notch_unstable = false;
    for (const auto& m : r.modal.modes)
      if (m.unstable && m.label.find(".controller") != std::string::npos) notch_unstable = true;
    EXPECT_TRUE(notch_unstable) << rpm << " rpm";
  }
  EXPECT_TRUE(solver.Solve(RpmToRadPerSec(20000.0)).stability.stable);
}

// The seed's controller exactly (its Kd, notches and schedule): unstable where
// its notches meet this model's modes (the 1X notch at speed, the tracking
// notches at 1000-3000 rpm), stable in between.
TEST(FlywheelBaseline, SeedExactControllerIsUnstableWhereItsNotchesMeetThisModel) {
  const Study st = LoadStudy(SourcePath("studies/flywheel_seed002_exact.yaml"));
  ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  ClosedLoopModalSolver solver(*setup.model, setup.def, setup.basis_K, MakeClosedLoopOptions(st));
  ASSERT_TRUE(solver.ok());
  for (double rpm : {1000.0, 12000.0}) {
    const ClosedLoopModalResult r = solver.Solve(RpmToRadPerSec(rpm));
    EXPECT_FALSE(r.stability.stable) << rpm << " rpm";
    EXPECT_NE(r.stability.worst_label.find(".controller"), std::string::npos) << rpm << " rpm";
  }
  EXPECT_TRUE(solver.Solve(RpmToRadPerSec(5000.0)).stability.stable);
}

}  // namespace
}  // namespace ambsynth
