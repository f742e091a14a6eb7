// A run-up of the flagship design under its imbalance
// (studies/flywheel_runup.yaml, 100-20,000 rpm, about 18 minutes), run as a
// user runs it in two pieces (--set): the orbit radius at both bearings
// (timeseries.csv) follows the steady-state imbalance response of the same
// run (harmonic_response.csv, computed on the full second-order model) once
// the ring of the low peaks has died out, and across the first notch
// schedule switch (6000 rpm) it follows the new steady state. Tolerances:
// the header's measured figures, each with a margin.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadCsvCells;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

int Col(const std::vector<std::string>& header, const std::string& name) {
  for (size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// A piece of the study's run-up, from `from` to `to` rpm at its 1000 rpm/s,
// beside the steady-state response at `points` speeds over the same range.
::ambsynth::testing::CliResult RunPiece(const std::string& out, double from, double to,
                                        int points) {
  return RunCli(fmt::format(
      "run {} --out {} --set 'analyses.time_simulation.speed.from={} rpm' --set "
      "'analyses.time_simulation.speed.to={} rpm' --set 'analyses.time_simulation.duration={} s' "
      "--set 'analyses.harmonic_response.speeds.from={} rpm' --set "
      "'analyses.harmonic_response.speeds.to={} rpm' --set "
      "analyses.harmonic_response.speeds.points={}",
      SourcePath("studies/flywheel_runup.yaml"), out, from, to, (to - from) / 1000.0, from, to,
      points));
}

TEST(FlywheelRunUp, OrbitFollowsTheSteadyStateImbalanceResponse) {
  TempDir dir;
  const std::string out = dir.File("runup");
  const auto r = RunPiece(out, 100.0, 5800.0, 115);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto ts = ReadCsvCells(out + "/timeseries.csv");
  const auto hr = ReadCsvCells(out + "/harmonic_response.csv");
  ASSERT_GT(ts.size(), 10000u);
  for (const std::string b : {"brg_left", "brg_right"}) {
    std::vector<std::pair<double, double>> steady;  // rpm, amplitude (m)
    const int sp = Col(hr[0], "speed_rpm"), src = Col(hr[0], "source"), o = Col(hr[0], "output"),
              amp = Col(hr[0], "amplitude");
    for (size_t k = 1; k < hr.size(); ++k)
      if (hr[k][src] == "imbalance" && hr[k][o] == "disp." + b + ".x")
        steady.emplace_back(std::stod(hr[k][sp]), std::stod(hr[k][amp]));
    ASSERT_EQ(steady.size(), 115u);
    const auto at = [&](double rpm) { return ::ambsynth::testing::Interpolate(steady, rpm); };
    const int t = Col(ts[0], "time_s"), x = Col(ts[0], "disp." + b + ".x_um"),
              y = Col(ts[0], "disp." + b + ".y_um");
    double worst = 0.0, last = 0.0;
    for (size_t k = 1; k < ts.size(); ++k) {
      const double rpm = std::min(5800.0, 100.0 + 1000.0 * std::stod(ts[k][t]));
      if (rpm < 1500.0) continue;
      const double radius = 1e-6 * std::hypot(std::stod(ts[k][x]), std::stod(ts[k][y]));
      last = radius / at(rpm) - 1.0;
      worst = std::max(worst, std::abs(last));
    }
    EXPECT_LT(worst, 0.01) << b;
    EXPECT_LT(std::abs(last), 0.008) << b;
  }
}

// Across the first switch: 4500 to 7500 rpm at 1000 rpm/s, the 6X-13X
// notches switched on at 6000 rpm (t = 1.5 s; 4 notches x 2 states x 4
// axes). Compared at the steady-state grid speeds themselves (every 50 rpm;
// the steady response steps at the switch, so it is not interpolated across
// it), from 5500 rpm, once the start's transient has died out: within 2 %
// (measured on the full run: 1.4 % at 6050-8000 rpm, the run-up's lag), the
// first grid speed after the switch included.
TEST(FlywheelRunUp, OrbitFollowsTheSteadyStateAcrossANotchSwitch) {
  TempDir dir;
  const std::string out = dir.File("switch");
  const auto r = RunPiece(out, 4500.0, 7500.0, 61);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json sum = nlohmann::json::parse(ReadText(out + "/summary.json"));
  const auto& sw = sum["time_simulation"]["notch_switches"];
  ASSERT_EQ(sw.size(), 1u) << sw.dump();
  EXPECT_NEAR(sw[0]["time_s"].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(sw[0]["speed_rpm"].get<double>(), 6000.0, 1e-6);
  EXPECT_EQ(sw[0]["switched"], "on: 6X, 11X, 12X, 13X");
  EXPECT_EQ(sw[0]["states_after"].get<int>() - sw[0]["states_before"].get<int>(), 32);
  const auto ts = ReadCsvCells(out + "/timeseries.csv");
  const auto hr = ReadCsvCells(out + "/harmonic_response.csv");
  const int sp = Col(hr[0], "speed_rpm"), src = Col(hr[0], "source"), o = Col(hr[0], "output"),
            amp = Col(hr[0], "amplitude");
  const int t = Col(ts[0], "time_s");
  for (const std::string b : {"brg_left", "brg_right"}) {
    const int x = Col(ts[0], "disp." + b + ".x_um"), y = Col(ts[0], "disp." + b + ".y_um");
    double worst = 0.0, after = -1.0;
    int compared = 0;
    for (size_t k = 1; k < hr.size(); ++k) {
      if (hr[k][src] != "imbalance" || hr[k][o] != "disp." + b + ".x") continue;
      const double rpm = std::stod(hr[k][sp]);
      if (rpm < 5500.0) continue;
      // The sample at that speed (rpm = 4500 + 1000 t; samples every 0.5 ms).
      const size_t row = 1 + static_cast<size_t>(std::llround((rpm - 4500.0) / 1000.0 / 5e-4));
      ASSERT_LT(row, ts.size());
      ASSERT_NEAR(std::stod(ts[row][t]), (rpm - 4500.0) / 1000.0, 1e-9);
      const double radius = 1e-6 * std::hypot(std::stod(ts[row][x]), std::stod(ts[row][y]));
      const double dev = std::abs(radius / std::stod(hr[k][amp]) - 1.0);
      worst = std::max(worst, dev);
      if (rpm > 6000.0 && after < 0) after = dev;
      ++compared;
    }
    EXPECT_EQ(compared, 41) << b;
    EXPECT_LT(worst, 0.02) << b;
    EXPECT_LT(after, 0.02) << b;
  }
}

}  // namespace
}  // namespace ambsynth
