// analyses.sensitivity.peak_speeds: the peaks of |S| at further speeds
// (sensitivity_speeds.csv) equal the full sensitivity analysis run at that
// speed (sensitivity_peaks.csv of a second run), and summary.json's peak_max
// is the largest over all speeds (the same numbers, read back).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

// The data rows (header dropped).
std::vector<std::vector<std::string>> Csv(const std::string& path) {
  auto rows = ::ambsynth::testing::ReadCsvCells(path);
  if (!rows.empty()) rows.erase(rows.begin());
  return rows;
}

TEST(SensitivitySpeeds, PeaksAtFurtherSpeedsEqualTheFullAnalysisThere) {
  TempDir dir;
  // The small AMB rig (stable below 15,000 rpm, tests/study/exclusion_test.cc).
  const std::string text = ReadText(SourcePath("tests/study/data/amb_rig.yaml"));
  const std::string analyses = "analyses:\n";
  ASSERT_NE(text.find(analyses), std::string::npos);
  const std::string study = dir.File("study.yaml");
  auto write = [&](const std::string& sens) {
    std::string t = text;
    t.replace(t.find(analyses), analyses.size(), analyses + "  sensitivity: " + sens + "\n");
    std::ofstream(study) << t;
  };
  write("{speed: 10000 rpm, peak_speeds: [2000 rpm, 6000 rpm]}");
  const auto a = RunCli("run " + study + " --out " + dir.File("a"));
  write("{speed: 6000 rpm}");
  const auto b = RunCli("run " + study + " --out " + dir.File("b"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto speeds = Csv(dir.File("a") + "/sensitivity_speeds.csv");
  const auto at6000 = Csv(dir.File("b") + "/sensitivity_peaks.csv");
  ASSERT_EQ(speeds.size(), 2 * at6000.size());  // 2 speeds x 2 axes
  ASSERT_EQ(at6000.size(), 2u);
  for (size_t k = 0; k < at6000.size(); ++k) {
    const auto& row = speeds[at6000.size() + k];  // the 6000 rpm rows
    EXPECT_EQ(row[0], "6000");
    EXPECT_EQ(row[1], at6000[k][0]);                      // bearing
    EXPECT_EQ(row[3], at6000[k][2]) << row[1] << row[2];  // peak, same digits
  }
  std::ifstream in(dir.File("a") + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  double largest = 0;
  for (const auto& r : speeds) largest = std::max(largest, std::stod(r[3]));
  for (const auto& r : Csv(dir.File("a") + "/sensitivity_peaks.csv"))
    largest = std::max(largest, std::stod(r[2]));
  EXPECT_NEAR(j["sensitivity"]["peak_max"].get<double>(), largest, 1e-9 * largest);
  EXPECT_EQ(j["sensitivity"]["peak_speeds_rpm"].size(), 2u);
}

}  // namespace
}  // namespace ambsynth
