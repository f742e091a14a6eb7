// The ucs_map analysis module (src/analyses/ucs_map): registration, its
// block's checks, and its critical speeds against the rigid-rotor closed
// form.
#include "ambsynth/analyses/ucs_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ambsynth/core/errors.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A uniform steel shaft, 0.5 m long and 50 mm in diameter, on two equal
// springs at its ends. `ucs` is the block under analyses.ucs_map.
std::string RigidShaftStudy(const std::string& ucs) {
  return R"(study: {name: ucs_rigid}
model:
  materials: [{name: steel, E: 210 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.5 m, outer_diameter: 50 mm, material: steel, elements: 10}]}
  springs:
    - {name: left, node: 1, k: 1e7 N/m}
    - {name: right, node: 11, k: 1e7 N/m}
analyses:
  ucs_map: )" +
         ucs + "\n";
}

TEST(UcsMapModule, IsRegistered) {
  EXPECT_EQ(FindAnalysisModule("ucs_map"), &UcsMapAnalysis());
  EXPECT_EQ(FindAnalysisModule("no_such_analysis"), nullptr);
  EXPECT_EQ(UcsMapAnalysis().stage(), AnalysisStage::kStructure);
}

// Closed form for a rigid uniform cylinder (mass m, radius r, length L) on two
// springs k at its ends: bounce sqrt(2k/m) (both whirl directions); conical
// synchronous whirl (Id -/+ Ip) w^2 = k L^2 / 2 with Id = m (L^2/12 + r^2/4),
// Ip = m r^2 / 2 (forward: minus). At k = 1e4 N/m the shaft's own stiffness
// (~2.5e7 N/m in bending) changes these by ~1e-4 relative: tolerance 1e-3.
TEST(UcsMapModule, RigidShaftCriticalSpeedsMatchTheClosedForm) {
  testing::TempDir dir;
  const std::string file = dir.Write(
      "s.yaml",
      RigidShaftStudy("{springs: [left, right], stiffness: [1e4 N/m], critical_speeds: 4}"));
  const Study st = LoadStudy(file);
  ASSERT_EQ(st.modules.size(), 1u);
  const RunResults res = RunAnalyses(st);
  EXPECT_EQ(res.analyses, std::vector<std::string>{"ucs_map"});
  const auto* out = dynamic_cast<const UcsMapOutput*>(res.ModuleOutput("ucs_map"));
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(out->ucs.points.size(), 4u);
  const double r = 0.025, L = 0.5, k = 1e4;
  const double m = 7850.0 * kPi * r * r * L;
  const double Id = m * (L * L / 12 + r * r / 4), Ip = m * r * r / 2;
  const double bounce = std::sqrt(2 * k / m);
  const double conical_b = std::sqrt(k * L * L / 2 / (Id + Ip));
  const double conical_f = std::sqrt(k * L * L / 2 / (Id - Ip));
  const double expected[] = {bounce, bounce, conical_b, conical_f};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(out->ucs.points[i].order, i + 1);
    EXPECT_NEAR(out->ucs.points[i].speed, expected[i], 1e-3 * expected[i]) << "order " << i + 1;
  }
  EXPECT_EQ(out->ucs.points[2].whirl, Whirl::kBackward);
  EXPECT_EQ(out->ucs.points[3].whirl, Whirl::kForward);
}

TEST(UcsMapModule, BlockErrorsNameTheValue) {
  testing::TempDir dir;
  const struct {
    const char* block;
    const char* message;
  } cases[] = {
      {"{springs: [left, rihgt], stiffness: [1e6]}", "did you mean 'right'?"},
      {"{springs: [], stiffness: [1e6]}", "list at least one spring"},
      {"{springs: [left], stiffness: [0]}", "stiffness values must be positive"},
      {"{springs: [left], stiffness: [1e6], critical_speeds: 0}", "must be at least 1"},
      {"{springs: [left], stiffness: [1e6], modes: 3}", "modes"},
      {"{springs: [left]}", "stiffness"},
  };
  for (const auto& c : cases) {
    const std::string file = dir.Write("bad.yaml", RigidShaftStudy(c.block));
    try {
      LoadStudy(file);
      ADD_FAILURE() << "accepted: " << c.block;
    } catch (const InputError& e) {
      const std::string what = e.message() + " [" + e.key() + "]";
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_EQ(e.mark().line, 10) << c.block;  // the ucs_map line
    }
  }
}

}  // namespace
}  // namespace ambsynth
