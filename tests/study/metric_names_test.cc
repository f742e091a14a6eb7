// Metric names (study/metrics.h MetricNames, CheckMetricNames): the list a
// study's analyses can give is exactly what a run gives, and an objective,
// constraint, Pareto or fit metric that is not on it is a load error at its
// line with the closest name, before any evaluation.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "ambsynth/study/metrics.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

// The AMB rig (tests/study/data/amb_rig.yaml: one bearing, a PD controller;
// stable below 16,000 rpm) with every analysis that gives metrics: the names
// a run gives are exactly the names MetricNames lists.
TEST(MetricNames, AreWhatARunGives) {
  TempDir dir;
  std::string text = ReadText(SourcePath("tests/study/data/amb_rig.yaml"));
  const std::string loop = "  closed_loop: {speeds: [0 rpm, 20000 rpm], band: 100 Hz}\n";
  ASSERT_NE(text.find(loop), std::string::npos);
  text.replace(text.find(loop), loop.size(),
               "  closed_loop: {speeds: [0 rpm, 10000 rpm], band: 100 Hz}\n"
               "  sensitivity: {speed: 5000 rpm}\n"
               "  harmonic_response: {speeds: [1000 rpm, 5000 rpm], clearance: 0.25 mm}\n"
               "  modal: {speed: 0 rpm, max_frequency: 3000 Hz}\n"
               "  campbell: {speeds: [0 rpm, 5000 rpm], max_frequency: 1000 Hz}\n"
               "disturbances:\n"
               "  runout: [{bearings: [amb], harmonics: [{order: 1, amplitude: 1 um, phase: 0 "
               "deg}]}]\n");
  const Study st = LoadStudy(dir.Write("s.yaml", text));
  const auto m = Metrics(st, RunAnalyses(st));
  ASSERT_EQ(m.at("stability.stable"), 1.0);
  std::set<std::string> given;
  for (const auto& [k, v] : m) given.insert(k);
  const std::vector<std::string> listed = MetricNames(st);
  std::set<std::string> expected(listed.begin(), listed.end());
  // modal.f<k>_hz exist for the modes in the band only (up to 12).
  for (int k = 1; k <= 12; ++k) {
    const std::string f = "modal.f" + std::to_string(k) + "_hz";
    if (!given.count(f)) expected.erase(f);
  }
  EXPECT_EQ(given, expected);
  EXPECT_TRUE(given.count("voltage.peak_max_V"));
  EXPECT_TRUE(given.count("sensitivity.peak_max"));
  EXPECT_TRUE(given.count("modal.f1_hz"));
}

// Each mistyped name is exit code 2 from `validate`, at its file:line, with
// the name it should be.
TEST(MetricNames, MistypedNamesAreLoadErrorsWithAHint) {
  TempDir dir;
  const std::string base = ReadText(SourcePath("tests/engine/data/optimize_small.yaml"));
  struct Case {
    const char* what;
    std::string from, to;
    int line;
    const char* hint;
  };
  const Case cases[] = {
      {"objective", "objective: {metric: modal.f1_hz,", "objective: {metric: modal.f1,", 21,
       "did you mean 'modal.f1_hz'?"},
      {"constraint", "- {metric: modal.f1_hz, max: 30}", "- {metric: modal.f1hz, max: 30}", 23,
       "did you mean 'modal.f1_hz'?"},
      {"weighted-sum term", "objective: {metric: modal.f1_hz, direction: maximize}",
       "objective: {terms: [{metric: modal.f2_Hz}], direction: maximize}", 21,
       "did you mean 'modal.f2_hz'?"},
      {"pareto", "  constraints:\n",
       "  pareto: {metric: modal.f3, values: [100]}\n  constraints:\n", 22,
       "did you mean 'modal.f3_hz'?"},
      {"metric of an analysis not run", "- {metric: modal.f1_hz, max: 30}",
       "- {metric: stability.stable, min: 1}", 23, "no metric of that name"},
  };
  for (const auto& c : cases) {
    std::string text = base;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.what;
    text.replace(at, c.from.size(), c.to);
    const std::string file = dir.Write("bad.yaml", text);
    const auto r = RunCli("validate " + file);
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(file + ":" + std::to_string(c.line) + ":"), std::string::npos)
        << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.hint), std::string::npos) << c.what << ": " << r.err;
    // `run` refuses it the same way, before any evaluation: no run directory.
    const auto run = RunCli("run " + file + " --out " + dir.File("out"));
    EXPECT_EQ(run.exit_code, 2) << c.what;
    EXPECT_FALSE(std::ifstream(dir.File("out/store.sqlite")).good()) << c.what;
  }
}

// A fit's data file names metrics too: the error is at the CSV row.
TEST(MetricNames, FitDataMetricIsCheckedAtItsRow) {
  TempDir dir;
  dir.Write("fit_small.yaml", ReadText(SourcePath("tests/engine/data/fit_small.yaml")));
  std::string csv = ReadText(SourcePath("tests/engine/data/fit_small.csv"));
  const size_t at = csv.find("modal.f");
  ASSERT_NE(at, std::string::npos);
  csv.replace(at, 7, "modal.g");
  dir.Write("fit_small.csv", csv);
  const auto r = RunCli("validate " + dir.File("fit_small.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("fit data: no metric of that name"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(dir.File("fit_small.csv") + ":"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ambsynth
