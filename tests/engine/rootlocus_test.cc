// studies/flywheel_rootlocus.yaml: its stability map at a few grid points
// (counted verdicts) equals a direct evaluation of the same candidate (the
// eigen-analysis), and a one-variable sweep writes a root locus equal to the
// direct closed-loop eigenvalues.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ambsynth/core/units.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  return ::ambsynth::testing::ReadCsvCells(path);
}

TEST(RootLocus, StabilityMapMatchesDirectEvaluations) {
  TempDir dir;
  const std::string study = SourcePath("studies/flywheel_rootlocus.yaml");
  const auto r =
      RunCli("run " + study + " --out " + dir.File("rl") +
             " --jobs 2 --set sweep.variables.kp.points=2 --set sweep.variables.kd.from=0.0008 "
             "--set sweep.variables.kd.to=0.01 --set sweep.variables.kd.points=2 "
             "--set analyses.closed_loop.speeds.points=3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto map = ReadCsv(dir.File("rl/stability_map.csv"));
  ASSERT_EQ(map.size(), 1u + 4u * 3u);  // header + 4 candidates x 3 speeds
  EXPECT_EQ(map[0][0], "kp");
  EXPECT_EQ(map[0][1], "kd");
  // Direct evaluation of two of the grid points: (kp 80, kd 0.0008) and (kp 0, kd 0.01).
  for (int row : {7, 4}) {
    const std::string kp = map[row][0], kd = map[row][1];
    const Study st = LoadStudy(study, {"controllers.0.kp=" + kp, "controllers.0.kd=" + kd,
                                       "analyses.closed_loop.speeds.points=3"});
    const RunResults res = RunAnalyses(st);
    ASSERT_EQ(res.stability.size(), 3u);
    // The three rows of this candidate start at the first row with the same kp, kd.
    int first = 1;
    while (!(map[first][0] == kp && map[first][1] == kd)) ++first;
    // The study's verdict: count: the sweep's verdicts are root counts
    // (analysis/stability_count.h, no eigenvalues: empty abscissa and damping
    // cells); the direct run is the eigen-analysis of the same model.
    for (int s = 0; s < 3; ++s) {
      const auto& c = map[first + s];
      EXPECT_NEAR(std::stod(c[2]), RadPerSecToRpm(res.closed_loop_speeds[s]), 1e-9);
      EXPECT_EQ(c[3], "");
      EXPECT_EQ(c[4], "");
      EXPECT_EQ(c[5], res.stability[s].stable ? "true" : "false");
    }
  }
  // Kp = 0 cannot hold the rotor (seed: K > K_MB is necessary, L425-427).
  for (size_t i = 1; i < map.size(); ++i)
    if (std::stod(map[i][0]) == 0.0) {
      EXPECT_EQ(map[i][5], "false");
    }
}

TEST(RootLocus, OneVariableSweepWritesTheRootLocus) {
  TempDir dir;
  std::ifstream in(SourcePath("studies/flywheel_rootlocus.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  for (size_t at; (at = text.find("../configs/")) != std::string::npos;)
    text.replace(at, 11, SourcePath("configs") + "/");
  text = text.substr(0, text.find("sweep:")) +
         "sweep:\n  method: grid\n  variables:\n    - {name: kp, path: controllers.0.kp, values: "
         "[6, 8]}\n";
  const std::string study = dir.Write("kp.yaml", text);
  const auto r = RunCli("run " + study + " --out " + dir.File("rl") +
                        " --set analyses.closed_loop.speeds.points=2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rl = ReadCsv(dir.File("rl/root_locus.csv"));
  ASSERT_GT(rl.size(), 10u);
  EXPECT_EQ(rl[0], (std::vector<std::string>{"param", "value", "speed_rpm", "real_per_s",
                                             "imag_rad_per_s", "mode"}));
  // Direct: kp 8 at the second speed (20,000 rpm).
  const Study st = LoadStudy(study, {"controllers.0.kp=8", "analyses.closed_loop.speeds.points=2"});
  const RunResults res = RunAnalyses(st);
  const auto& modes = res.closed_campbell.points.back().modes;
  size_t matched = 0;
  for (size_t i = 1; i < rl.size(); ++i) {
    if (rl[i][1] != "8" || std::abs(std::stod(rl[i][2]) - 20000.0) > 1e-6) continue;
    const int k = std::stoi(rl[i][5]) - 1;
    ASSERT_LT(k, static_cast<int>(modes.size()));
    // The controller is digital: lambda = ln(z) / T resolves a slow pole (the
    // integrator's, near z = 1) only to about eps ||F|| / T ~ 1e-6 rad/s absolute,
    // and the sweep (single-threaded BLAS) and this run round differently.
    const double tol = 1e-9 * std::abs(modes[k].lambda) + 1e-6;
    EXPECT_NEAR(std::stod(rl[i][3]), modes[k].lambda.real(), tol);
    EXPECT_NEAR(std::stod(rl[i][4]), modes[k].lambda.imag(), tol);
    ++matched;
  }
  EXPECT_EQ(matched, modes.size());
}

// A stable sampled-data design with roots within damping 1e-3 of the
// boundary (the scan's Kp 6, Kd 0: one pair, two roots, at 8000 rpm) reports them, the same
// per speed by the eigen-analysis of a single run and by the counted verdict
// of a sweep (the count below damping 1e-3 against the count at the
// boundary: an independent method on the same model), with a run warning.
TEST(RootLocus, SampledDataCloseCallsAreReported) {
  const std::string study = SourcePath("studies/flywheel_rootlocus.yaml");
  const Study st = LoadStudy(study, {"controllers.0.kp=6", "controllers.0.kd=0"});
  const RunResults res = RunAnalyses(st);
  ASSERT_EQ(res.stability.size(), 6u);
  std::vector<int> eigen;
  for (const auto& s : res.stability) {
    EXPECT_TRUE(s.stable);
    eigen.push_back(s.close_calls);
  }
  EXPECT_EQ(eigen, (std::vector<int>{0, 0, 2, 0, 0, 0}));
  bool warned = false;
  for (const auto& w : res.warnings)
    warned |= w.find("within damping ratio 0.001") != std::string::npos;
  EXPECT_TRUE(warned);

  // The sweep: the first candidate (Kp 6, a plant's first design) is decided
  // by its eigenvalues, the second (Kp 6.0001) by the count.
  TempDir dir;
  const auto r = RunCli("run " + study + " --out " + dir.File("rl") +
                        " --jobs 1 --set sweep.variables.kp.from=6 "
                        "--set sweep.variables.kp.to=6.0001 --set sweep.variables.kp.points=2 "
                        "--set sweep.variables.kd.to=0 --set sweep.variables.kd.points=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto map = ReadCsv(dir.File("rl/stability_map.csv"));
  ASSERT_EQ(map[0].back(), "close_calls");
  std::vector<int> first, counted;
  for (size_t i = 1; i < map.size(); ++i)
    (map[i][0] == "6" ? first : counted).push_back(std::stoi(map[i].back()));
  EXPECT_EQ(first, eigen);
  EXPECT_EQ(counted, eigen);
}

// A counted sweep over actuator geometry and Kp on the continuous delay model
// of the flywheel: a design whose actuator geometry is new at a speed is
// counted in the port form (analysis/stability_count.h "Geometry changes",
// details.counted.ports), in the basis of the study's own geometry; every
// candidate's verdict per speed equals a direct run's eigen-analysis of the
// same candidate (its own basis, its own loop).
TEST(RootLocus, GeometrySweepCountsOnThePortForm) {
  TempDir dir;
  const std::string study = dir.Write(
      "geometry.yaml", fmt::format(R"(
study: {{name: geometry_scan, description: counted verdicts over actuator geometry}}
model: {{include: {}}}
numerics: {{modes: 107, sampled_data: delay_model}}
controllers:
  - include: {}
    kd: 0.0024 s
analyses:
  closed_loop: {{speeds: {{from: 0 rpm, to: 20000 rpm, points: 2}}, verdict: count}}
sweep:
  method: grid
  variables:
    - name: turns
      paths: [model.bearings.brg_left.actuator.turns, model.bearings.brg_right.actuator.turns]
      from: 120
      to: 140
      points: 2
      integer: true
    - {{name: kp, path: controllers.0.kp, from: 6, to: 14, points: 2}}
)",
                                   SourcePath("configs/rotors/flywheel137.yaml"),
                                   SourcePath("configs/controllers/flywheel_seed002.yaml")));
  const auto r = RunCli("run " + study + " --out " + dir.File("g") + " --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto map = ReadCsv(dir.File("g/stability_map.csv"));
  ASSERT_EQ(map.size(), 1u + 4u * 2u);
  ASSERT_EQ(map[0][0], "turns");
  int stable = 0;
  for (size_t i = 1; i < map.size(); i += 2) {
    const std::string turns = map[i][0], kp = map[i][1];
    const Study st = LoadStudy(
        study, {"model.bearings.brg_left.actuator.turns=" + turns,
                "model.bearings.brg_right.actuator.turns=" + turns, "controllers.0.kp=" + kp});
    const RunResults res = RunAnalyses(st);
    ASSERT_EQ(res.stability.size(), 2u);
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(map[i + s][5], res.stability[s].stable ? "true" : "false")
          << "turns " << turns << ", kp " << kp << ", speed " << s;
      stable += res.stability[s].stable;
    }
  }
  EXPECT_GE(stable, 2);  // Kp 6 at 120 turns is stable at both speeds
  EXPECT_LE(stable, 6);
  // The third candidate (140 turns, Kp 6) is the first of its geometry: both
  // of its speeds' retained levels are counted in the port form.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(dir.File("g/store.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db,
                               "select eval_id, json_extract(details, '$.counted.ports') from "
                               "evaluations order by eval_id",
                               -1, &q, nullptr),
            SQLITE_OK);
  std::vector<int> ports;
  while (sqlite3_step(q) == SQLITE_ROW) ports.push_back(sqlite3_column_int(q, 1));
  sqlite3_finalize(q);
  sqlite3_close(db);
  ASSERT_EQ(ports.size(), 4u);
  EXPECT_EQ(ports[0], 0);  // a plant's first design: eigenvalues
  EXPECT_EQ(ports[1], 0);  // the same geometry: the plain counter
  EXPECT_GE(ports[2], 2);  // a new geometry: the port form
}

}  // namespace
}  // namespace ambsynth
