// studies/flywheel_codesign.yaml at a CI resolution (9 closed-loop speeds,
// 21 disturbance speeds, 80 retained modes, 150 sensitivity frequencies, 16
// evaluations): the study's
// declared acceptance passes (a feasible design, below the baseline's 5647 V),
// the optimum improves on the start design, every constraint holds at the
// optimum, and a second run with the same seed gives the same rows. The full
// study (41 + 101 speeds, 107 modes, 120 evaluations) is run by hand; its
// results are in the study file.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

std::vector<std::tuple<int, std::string, std::string>> Rows(const std::string& db_path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT eval_id, params, metrics FROM evaluations ORDER BY eval_id", -1,
                     &st, nullptr);
  std::vector<std::tuple<int, std::string, std::string>> rows;
  while (sqlite3_step(st) == SQLITE_ROW)
    rows.emplace_back(sqlite3_column_int(st, 0),
                      reinterpret_cast<const char*>(sqlite3_column_text(st, 1)),
                      reinterpret_cast<const char*>(sqlite3_column_text(st, 2)));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return rows;
}

const char* kCiResolution =
    " --set analyses.closed_loop.speeds.points=9 --set analyses.harmonic_response.speeds.points=21"
    " --set numerics.modes=80 --set optimize.max_evaluations=16"
    " --set 'analyses.sensitivity.frequencies.from=1 Hz'"
    " --set 'analyses.sensitivity.frequencies.to=4400 Hz'"
    " --set analyses.sensitivity.frequencies.points=150"
    " --set analyses.sensitivity.frequencies.scale=log";

TEST(Codesign, FindsAFeasibleDesignBetterThanTheStartAndIsReproducible) {
  TempDir dir;
  const std::string study = SourcePath("studies/flywheel_codesign.yaml");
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
  EXPECT_LE(m["stability.spectral_abscissa_max_per_s"].get<double>(), -0.1 + 1e-6);
  EXPECT_GE(m["stability.min_damping_ratio"].get<double>(), 0.001 - 1e-6);
  EXPECT_LE(m["sensitivity.peak_max"].get<double>(), 3.0 + 3e-6);
  EXPECT_GE(m["voltage.margin_min"].get<double>(), 0.2 - 1e-6);
  EXPECT_LE(m["displacement.ratio_max"].get<double>(), 0.3 + 1e-6);
  EXPECT_GE(m["actuator.load_capacity_N"].get<double>(), 90.0);
  EXPECT_LE(m["actuator.bias_flux_ratio"].get<double>(), 0.5 + 1e-6);
  // Better than the start design (evaluation 0) and far below the baseline.
  const auto rows = Rows(a + "/store.sqlite");
  ASSERT_GE(rows.size(), 10u);
  const double start =
      nlohmann::json::parse(std::get<2>(rows[0]))["voltage.peak_max_V"].get<double>();
  EXPECT_LT(m["voltage.peak_max_V"].get<double>(), 0.95 * start);
  EXPECT_LT(m["voltage.peak_max_V"].get<double>(), 120.0);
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
  EXPECT_EQ(single["voltage"]["peak_max_V"].get<double>(), m["voltage.peak_max_V"].get<double>());
  EXPECT_EQ(single["sensitivity"]["peak_max"].get<double>(),
            m["sensitivity.peak_max"].get<double>());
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
