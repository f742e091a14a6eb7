// A study's `fit` block (engine/sweep.h RunFit) through the CLI: Ceres
// recovers the two support stiffnesses of tests/engine/data/fit_small.yaml
// (2e6 and 5e5 N/m, the values the synthetic data fit_small.csv was computed
// at) to 1e-6 relative from three starts, stops in the other local minimum
// from a fourth (documented in the study file), replays the store on --resume,
// and rejects bad data files with file:line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

nlohmann::json Summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

TEST(FitStudy, RecoversKnownStiffnessesFromSyntheticFrequencies) {
  TempDir dir;
  const std::string study = SourcePath("tests/engine/data/fit_small.yaml");
  const char* starts[] = {"", " --set fit.variables.ka.start=3e6 --set fit.variables.kb.start=3e5",
                          " --set fit.variables.ka.start=1e6 --set fit.variables.kb.start=1e5"};
  int k = 0;
  for (const char* s : starts) {
    const std::string out = dir.File("fit" + std::to_string(k++));
    const auto r = RunCli("run " + study + " --out " + out + s);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json f = Summary(out)["fit"];
    EXPECT_TRUE(f["converged"].get<bool>()) << f.dump(2);
    EXPECT_NEAR(f["parameters"]["ka"].get<double>() / 2e6, 1.0, 1e-6) << s;
    EXPECT_NEAR(f["parameters"]["kb"].get<double>() / 5e5, 1.0, 1e-6) << s;
    for (const auto& res : f["residuals"]) EXPECT_LT(std::abs(res["residual"].get<double>()), 1e-8);
    EXPECT_EQ(f["residuals"].size(), 3u);
    EXPECT_NE(ReadText(out + "/best_overrides.txt").find("model.springs.a.k="), std::string::npos);
  }
  // Local method: from 1e6 / 1e6 another minimum, with residuals of per cent.
  const std::string other = dir.File("other");
  const auto r = RunCli("run " + study + " --out " + other +
                        " --set fit.variables.ka.start=1e6 --set fit.variables.kb.start=1e6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double worst = 0;
  const nlohmann::json other_summary = Summary(other);
  for (const auto& res : other_summary["fit"]["residuals"])
    worst = std::max(worst, std::abs(res["residual"].get<double>()));
  EXPECT_GT(worst, 1e-3);
  // --resume replays the stored evaluations: the same result, no new rows.
  const std::string first = dir.File("fit0");
  const nlohmann::json before = Summary(first)["fit"];
  const auto again = RunCli("run " + study + " --out " + first + " --resume");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json after = Summary(first)["fit"];
  EXPECT_EQ(after["parameters"], before["parameters"]);
  EXPECT_EQ(after["evaluations"], before["evaluations"]);
}

TEST(FitStudy, BadDataFileIsAnInputErrorAtItsLine) {
  TempDir dir;
  const std::string yaml = ReadText(SourcePath("tests/engine/data/fit_small.yaml"));
  const std::string study = dir.File("fit.yaml");
  std::ofstream(study) << yaml;
  std::ofstream(dir.File("fit_small.csv"))
      << "metric,value,scale\nmodal.f1_hz,49.5\nmodal.f3_hz,abc\n";
  const auto r = RunCli("validate " + study);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir.File("fit_small.csv") + ":3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("abc"), std::string::npos) << r.err;
  std::ofstream(dir.File("fit_small.csv")) << "modal.f1_hz,49.5\nmodal.f1_hz,50\n";
  const auto twice = RunCli("validate " + study);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("given twice"), std::string::npos) << twice.err;
  std::remove(dir.File("fit_small.csv").c_str());
  const auto missing = RunCli("validate " + study);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("fit_small.csv"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace ambsynth
