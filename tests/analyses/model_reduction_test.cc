// The model_reduction and identification analysis modules
// (src/analyses/model_reduction, src/analyses/identification) on
// studies/seesaw000_closedloop.yaml: registration; balanced truncation within
// its error bound (theory: ||G - G_r||_inf <= 2 sum of the removed Hankel
// singular values); the exported reduced model reproduces the written
// singular values; the pole-placed pitch pair where it was requested; bad
// blocks refused with exit 2 at the value.
#include "ambsynth/analyses/model_reduction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "ambsynth/analyses/identification.h"
#include "ambsynth/control/model_reduction.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadCsvCells;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;
constexpr double kPi = 3.14159265358979323846;

TEST(ModelReductionModule, IsRegistered) {
  EXPECT_EQ(FindAnalysisModule("model_reduction"), &ModelReductionAnalysis());
  EXPECT_EQ(FindAnalysisModule("identification"), &IdentificationAnalysis());
  EXPECT_EQ(ModelReductionAnalysis().stage(), AnalysisStage::kClosedLoop);
}

Eigen::MatrixXd Matrix(const nlohmann::json& j) {
  Eigen::MatrixXd m(j.size(), j.empty() ? 0 : j[0].size());
  for (size_t i = 0; i < j.size(); ++i)
    for (size_t k = 0; k < j[i].size(); ++k) m(i, k) = j[i][k].get<double>();
  return m;
}

TEST(ModelReductionModule, SeesawReducedToTenStates) {
  TempDir dir;
  const std::string out = dir.File("run");
  const auto r = RunCli("run " + SourcePath("studies/seesaw000_closedloop.yaml") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json summary;
  std::ifstream(out + "/summary.json") >> summary;
  EXPECT_TRUE(summary["stability"]["stable"].get<bool>());
  const nlohmann::json& m = summary["model_reduction"];
  EXPECT_EQ(m["full_states"].get<int>(), 350);
  for (const char* method : {"modal", "balanced"}) {
    ASSERT_TRUE(m[method]["ok"].get<bool>()) << method;
    EXPECT_EQ(m[method]["states"].get<int>(), 10) << method;
    EXPECT_LT(m[method]["relative_error"].get<double>(), 0.1) << method;
  }
  EXPECT_LE(m["balanced"]["max_error"].get<double>(), m["balanced"]["error_bound"].get<double>());
  // The exported balanced model reproduces the written sigma_max at every
  // tenth frequency (the table's 10 digits).
  nlohmann::json red;
  std::ifstream(out + "/reduced_balanced.json") >> red;
  const StateSpace g{Matrix(red["A"]), Matrix(red["B"]), Matrix(red["C"]), Matrix(red["D"])};
  ASSERT_EQ(g.states(), 10);
  const auto csv = ReadCsvCells(out + "/model_reduction.csv");
  ASSERT_EQ(csv[0][4], "sigma_balanced");
  for (size_t i = 1; i < csv.size(); i += 10) {
    const double w = 2 * kPi * std::stod(csv[i][0]);
    const double s = MaxSingularValues(g, {w})[0];
    EXPECT_NEAR(s, std::stod(csv[i][4]), 1e-8 * s) << csv[i][0] << " Hz";
  }
  // Hankel singular values descending and positive.
  const auto hankel = ReadCsvCells(out + "/model_reduction_hankel.csv");
  ASSERT_GT(hankel.size(), 11u);
  for (size_t i = 2; i < hankel.size(); ++i)
    EXPECT_LE(std::stod(hankel[i][1]), std::stod(hankel[i - 1][1]));
  // The pitch pair the PID was placed for: 15 Hz natural frequency, damping
  // 0.6; the flexible beam, back-EMF and roll-off move it (measured 1.9 %).
  const auto modes = ReadCsvCells(out + "/closed_loop_modes.csv");
  bool found = false;
  for (size_t i = 1; i < modes.size(); ++i) {
    const double re = std::stod(modes[i][4]), im = std::stod(modes[i][5]);
    const double wn = std::hypot(re, im) / (2 * kPi), zeta = -re / std::hypot(re, im);
    if (im > 0 && std::abs(wn - 15.0) < 0.05 * 15.0) {
      found = true;
      EXPECT_NEAR(wn, 15.0, 0.03 * 15.0);
      EXPECT_NEAR(zeta, 0.6, 0.02);
    }
  }
  EXPECT_TRUE(found);
  // Identification (the study's identification block): noise-free data of the
  // 4-state sampled plant, ARX orders its own, so the recursive estimate
  // converges to the plant's exact coefficients; the floor is the prior's
  // regularisation (P0 = 1e10 I), measured 1.7e-5: bound 1e-4. The error
  // falls by at least 1e4 over the run.
  const auto id = ReadCsvCells(out + "/identification.csv");
  ASSERT_EQ(id.size(), 4001u);
  const double first = std::stod(id[1][1]), last = std::stod(id.back()[1]);
  EXPECT_LT(last, 1e-4);
  EXPECT_GT(first / last, 1e4);
  EXPECT_NEAR(summary["identification"]["parameter_error"].get<double>(), last, 1e-9);
  const auto par = ReadCsvCells(out + "/identification_parameters.csv");
  ASSERT_EQ(par.size(), 10u);  // a_1..a_4, b_0..b_4
  EXPECT_EQ(par[5][0], "b_0");
  EXPECT_NEAR(std::stod(par[5][2]), 1.0, 1e-12);  // the sensitivity's feedthrough
}

TEST(ModelReductionModule, BadBlocksAreRefused) {
  const std::string base =
      ::ambsynth::testing::ReadText(SourcePath("studies/seesaw000_closedloop.yaml"));
  struct Case {
    std::string from, to, key, value;
  };
  for (const Case& c :
       {Case{"states: 10", "states: 0", "states", "0"},
        Case{"inputs: [force.n1.y, force.n81.y]", "inputs: [force.n1.y, force.n2.y]", "inputs",
             "force.n2.y"},
        Case{"    states: 10", "    states: 10\n    methods: [modal, hankel]", "methods", "hankel"},
        Case{"    p0: 1e10", "    p0: 1e10\n    forgetting: 1.5", "forgetting", "1.5"},
        Case{"    p0: 1e10", "    p0: 1e10\n    forgetting: 0", "forgetting", "0"},
        Case{"    samples: 4000", "    samples: 4000\n    orders: {na: -1}", "na", "-1"}}) {
    TempDir dir;
    std::string text = base;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    // The includes are relative to studies/.
    const std::string rel = "../configs/";
    for (size_t p = text.find(rel); p != std::string::npos; p = text.find(rel, p))
      text.replace(p, rel.size(), SourcePath("configs/")), p += 1;
    const std::string file = dir.Write("s.yaml", text);
    const auto r = RunCli("run " + file + " --out " + dir.File("run"));
    EXPECT_EQ(r.exit_code, 2) << c.to << ": " << r.err;
    EXPECT_NE(r.err.find(file + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("key '" + c.key + "'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("value '" + c.value + "'"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace ambsynth
