// studies/flywheel_codesign.yaml at a CI resolution (5 closed-loop speeds,
// 11 disturbance speeds, 80 retained modes, 150 sensitivity frequencies, |S|
// at 6000 rpm besides 20,000 rpm, 8 evaluations): the study's declared acceptance passes (a
// feasible design, below the flagship's 111 V), the optimum improves on the start design (the
// flagship), every constraint holds at the optimum, and a second run with the
// same seed gives the same rows. The full study (21 + 41 speeds, 107 modes, 80
// evaluations) is run by hand; its results are in the study file.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "ambsynth/study/result_store.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

std::vector<std::tuple<int, std::string, std::string>> Rows(const std::string& db_path) {
  std::vector<std::tuple<int, std::string, std::string>> rows;
  for (const auto& r : ResultStore(db_path, ResultStore::Access::kReadOnly).Rows(""))
    rows.emplace_back(r.eval_id, r.params, r.metrics);
  return rows;
}

const char* kCiResolution =
    " --set analyses.closed_loop.speeds.points=5 --set analyses.harmonic_response.speeds.points=11"
    " --set numerics.modes=80 --set optimize.max_evaluations=8"
    " --set 'analyses.sensitivity.frequencies.from=1 Hz'"
    " --set 'analyses.sensitivity.frequencies.to=4400 Hz'"
    " --set analyses.sensitivity.frequencies.points=150"
    " --set analyses.sensitivity.frequencies.scale=log";

TEST(Codesign, FindsAFeasibleDesignBetterThanTheStartAndIsReproducible) {
  TempDir dir;
  // The study with |S| at one further speed only (6000 rpm, where the tracking
  // notches switch on and the peak over speed sits), in the temporary directory.
  std::string text = ReadText(SourcePath("studies/flywheel_codesign.yaml"));
  for (size_t at; (at = text.find("../configs/")) != std::string::npos;)
    text.replace(at, 11, SourcePath("configs") + "/");
  const std::string list =
      "peak_speeds: [2000 rpm, 4000 rpm, 6000 rpm, 8000 rpm, 9000 rpm, 12000 rpm, 16000 rpm]";
  ASSERT_NE(text.find(list), std::string::npos);
  text.replace(text.find(list), list.size(), "peak_speeds: [6000 rpm]");
  const std::string study = dir.Write("codesign.yaml", text);
  const std::string a = dir.File("a"), b = dir.File("b");
  const auto ra = RunCli("run " + study + " --out " + a + kCiResolution);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;  // includes the study's acceptance
  std::ifstream in(a + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["acceptance"]["passed"].get<bool>()) << j.dump(2);
  const auto& opt = j["optimum"];
  ASSERT_FALSE(opt.is_null());
  const auto& m = opt["metrics"];
  // Every constraint of the study file holds at the optimum.
  EXPECT_EQ(m["stability.stable"].get<double>(), 1.0);
  EXPECT_EQ(m["stability.unstable_modes_max"].get<double>(), 0.0);
  EXPECT_GE(m["stability.min_damping_ratio"].get<double>(), 0.001 - 1e-6);
  EXPECT_LE(m["sensitivity.peak_max"].get<double>(), 3.0 + 3e-6);
  EXPECT_GE(m["voltage.margin_min"].get<double>(), 0.2 - 1e-6);
  EXPECT_GE(m["current.margin_min"].get<double>(), 0.0 - 1e-6);     // the coil rating
  EXPECT_GE(m["actuator.ki_N_per_A"].get<double>(), 155.0 - 1e-6);  // the seed's 156.58 N/A
  EXPECT_LE(m["actuator.ki_N_per_A"].get<double>(), 158.2 + 1e-6);
  EXPECT_LE(m["displacement.ratio_max"].get<double>(), 0.3 + 1e-6);
  EXPECT_GE(m["actuator.load_capacity_N"].get<double>(), 90.0);
  EXPECT_LE(m["actuator.bias_flux_ratio"].get<double>(), 0.5 + 1e-6);
  // Better than the start design (evaluation 0, the flagship) and than the
  // acceptance's 111 V.
  const auto rows = Rows(a + "/store.sqlite");
  ASSERT_GE(rows.size(), 6u);
  const double start =
      nlohmann::json::parse(std::get<2>(rows[0]))["voltage.peak_max_V"].get<double>();
  EXPECT_LT(m["voltage.peak_max_V"].get<double>(), start);
  EXPECT_LT(m["voltage.peak_max_V"].get<double>(), 111.0);
  // Reproducible: the same seed gives the same evaluations.
  const auto rb = RunCli("run " + study + " --out " + b + kCiResolution);
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_EQ(Rows(b + "/store.sqlite"), rows);
  std::ifstream best(a + "/best_overrides.txt");
  std::string line;
  std::getline(best, line);
  EXPECT_EQ(line.rfind("model.bearings.brg_left.actuator.turns=", 0), 0u) << line;
  // The optimum re-run alone (--single --set-file best_overrides.txt) at the
  // same resolution reproduces its stored metrics exactly.
  const std::string c = dir.File("c");
  const auto rc = RunCli("run " + study + " --single --out " + c + " --set-file " + a +
                         "/best_overrides.txt" + kCiResolution);
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  std::ifstream cin(c + "/summary.json");
  const nlohmann::json single = nlohmann::json::parse(cin);
  // (An optimisation runs BLAS on one thread, a single run on all: the last
  // digits may differ, the refined sensitivity peak amplifying them.)
  const double v = m["voltage.peak_max_V"].get<double>(),
               p = m["sensitivity.peak_max"].get<double>();
  EXPECT_NEAR(single["voltage"]["peak_max_V"].get<double>(), v, 1e-9 * v);
  EXPECT_NEAR(single["sensitivity"]["peak_max"].get<double>(), p, 1e-8 * p);
}

TEST(Codesign, SetFileErrorsNameTheFileAndLine) {
  TempDir dir;
  const std::string sets = dir.File("bad.sets");
  std::ofstream(sets) << "# comment\n\ncontrollers.0.kp=7\nthis line has no equals sign\n";
  const auto r =
      RunCli("validate " + SourcePath("studies/flywheel_codesign.yaml") + " --set-file " + sets);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(sets + ":4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("this line has no equals sign"), std::string::npos) << r.err;
  const auto missing = RunCli("validate " + SourcePath("studies/flywheel_codesign.yaml") +
                              " --set-file " + dir.File("none.sets"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.sets"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace ambsynth
