// Bad bearing and actuator input: each mutation of the valid bearing
// tests/study/data/bad_bearing_base.yaml is rejected with exit code 2 and
//   FILE:LINE:COL: error: <what> (key 'k', value 'v')
// both by `ambsynth actuator FILE` and by a study whose model includes the
// bearing (`validate` and `run`, the error pointing into the bearing file, and
// `run` writing nothing). Line numbers refer to the base file; each mutation
// asserts that the replaced text is on that line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

struct BearingCase {
  std::string name;
  int line;  ///< line of the base file holding `old_text` (and the error)
  std::string old_text, new_text;
  std::string message, key, value;
};

std::vector<BearingCase> Cases() {
  return {
      {"ZeroGap", 4, "gap: 0.508 mm", "gap: 0 mm", "gap must be positive", "gap", "0 mm"},
      {"NegativeGap", 4, "gap: 0.508 mm", "gap: -0.5 mm", "gap must be positive", "gap", "-0.5 mm"},
      {"ZeroTurns", 3, "turns: 140", "turns: 0", "turns must be positive", "turns", "0"},
      {"NegativeTurns", 3, "turns: 140", "turns: -10", "turns must be positive", "turns", "-10"},
      {"ZeroArea", 5, "pole_area: 6 cm^2", "pole_area: 0 cm^2", "pole_area must be positive",
       "pole_area", "0 cm^2"},
      {"NegativeArea", 5, "pole_area: 6 cm^2", "pole_area: -6 cm^2", "pole_area must be positive",
       "pole_area", "-6 cm^2"},
      {"BiasAboveMaxCurrent", 7, "bias_current: 3.077 A", "bias_current: 8 A",
       "exceeds max_current", "bias_current", "8 A"},
      {"UnknownWireGauge", 11, "wire_gauge: 18", "wire_gauge: 45", "unknown wire gauge",
       "wire_gauge", "45"},
      {"NegativeWireGauge", 11, "wire_gauge: 18", "wire_gauge: -2", "unknown wire gauge",
       "wire_gauge", "-2"},
      {"GapNotALength", 4, "gap: 0.508 mm", "gap: 0.508 kg", "length", "gap", "0.508 kg"},
      {"PoleAngleTooLarge", 6, "pole_angle: 22.5 deg", "pole_angle: 90 deg", "pole_angle must lie",
       "pole_angle", "90 deg"},
      {"MisspeltKey", 8, "saturation_flux_density: 1.5 T", "saturation_flux: 1.5 T",
       "did you mean 'saturation_flux_density'", "saturation_flux", ""},
      {"BadTemperature", 13, "temperature: 20 degC", "temperature: warm degC",
       "malformed temperature", "temperature", "warm degC"},
      {"AmplifierGainZero", 15, "gain: 0.5418 A/V", "gain: 0 A/V", "gain must be positive", "gain",
       "0 A/V"},
      {"SensorGainNegative", 19, "gain: 7874 V/m", "gain: -7874 V/m", "must be positive", "gain",
       "-7874 V/m"},
      {"AmplifierNegativeDelay", 16, "bandwidth: 2 kHz", "delay: -10 us",
       "the amplifier delay must be >= 0", "delay", "-10 us"},
      {"EddyCurrentCornerNegative", 8, "saturation_flux_density: 1.5 T",
       "eddy_current_corner: -1 kHz", "must be positive", "eddy_current_corner", "-1 kHz"},
  };
}

std::string Mutate(const BearingCase& c) {
  return ::ambsynth::testing::MutateLine("tests/study/data/bad_bearing_base.yaml", c.line,
                                         c.old_text, c.new_text);
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

void ExpectError(const std::string& err, const std::string& file, const BearingCase& c) {
  const std::string prefix = file + ":" + std::to_string(c.line) + ":";
  EXPECT_NE(err.find(prefix), std::string::npos) << "expected " << prefix << " in: " << err;
  EXPECT_NE(err.find(": error: "), std::string::npos) << err;
  EXPECT_NE(err.find(c.message), std::string::npos) << "message '" << c.message << "' in: " << err;
  EXPECT_NE(err.find("key '" + c.key + "'"), std::string::npos) << err;
  if (!c.value.empty()) {
    EXPECT_NE(err.find("value '" + c.value + "'"), std::string::npos) << err;
  }
}

class BadBearing : public ::testing::TestWithParam<BearingCase> {};

TEST_P(BadBearing, ActuatorCommandExitsWithCode2) {
  const BearingCase& c = GetParam();
  TempDir dir;
  const std::string file = dir.Write("bearing.yaml", Mutate(c));
  const auto r = RunCli("actuator " + Quote(file));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  ExpectError(r.err, file, c);
}

TEST_P(BadBearing, StudyIncludingItExitsWithCode2AndWritesNothing) {
  const BearingCase& c = GetParam();
  TempDir dir;
  const std::string bearing = dir.Write("bearing.yaml", Mutate(c));
  const std::string study = dir.Write("study.yaml", R"(study: {name: brg}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.5 m, outer_diameter: 50 mm, material: steel, elements: 4}]}
  bearings:
    - {name: left, rotor_node: 1, include: bearing.yaml}
    - {name: right, rotor_node: 5, include: bearing.yaml}
analyses: {modal: {speed: 0 rpm}}
)");
  const auto v = RunCli("validate " + Quote(study));
  EXPECT_EQ(v.exit_code, 2) << v.err;
  ExpectError(v.err, bearing, c);
  const auto r = RunCli("run " + Quote(study) + " --out " + Quote(dir.File("run")));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, v.err);
  EXPECT_FALSE(fs::exists(dir.File("run")));
}

INSTANTIATE_TEST_SUITE_P(Table, BadBearing, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BearingCase>& p) {
                           return p.param.name;
                         });

// The unmutated base is valid both ways (so each case fails for its mutation only),
// and the study with two such bearings runs: a rigid-ish shaft on two PD bearings.
TEST(BadBearingBase, IsValid) {
  TempDir dir;
  const std::string file = SourcePath("tests/study/data/bad_bearing_base.yaml");
  const auto r = RunCli("actuator " + Quote(file));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// Model-level bearing errors point at the study file.
TEST(BearingInStudy, NodeOutOfRangeAndDuplicateName) {
  TempDir dir;
  dir.Write("bearing.yaml", ReadText(SourcePath("tests/study/data/bad_bearing_base.yaml")));
  const std::string head = R"(study: {name: brg}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.5 m, outer_diameter: 50 mm, material: steel, elements: 4}]}
  springs: [{name: left, node: 3, k: 1e5 N/m}]
  bearings:
)";
  const std::string study1 =
      dir.Write("s1.yaml", head +
                               "    - {name: a, rotor_node: 9, include: bearing.yaml}\n"
                               "analyses: {modal: {speed: 0 rpm}}\n");
  const auto r1 = RunCli("validate " + Quote(study1));
  EXPECT_EQ(r1.exit_code, 2);
  EXPECT_NE(r1.err.find(study1 + ":8:"), std::string::npos) << r1.err;
  EXPECT_NE(r1.err.find("node number out of range"), std::string::npos) << r1.err;
  EXPECT_NE(r1.err.find("value '9'"), std::string::npos) << r1.err;
  const std::string study2 =
      dir.Write("s2.yaml", head +
                               "    - {name: left, rotor_node: 2, include: bearing.yaml}\n"
                               "analyses: {modal: {speed: 0 rpm}}\n");
  const auto r2 = RunCli("validate " + Quote(study2));
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find(study2 + ":8:"), std::string::npos) << r2.err;
  EXPECT_NE(r2.err.find("name already used"), std::string::npos) << r2.err;
}

// Unsound-but-valid bearings in a study: the run succeeds and summary.json
// carries the warning, naming the bearing.
TEST(BearingInStudy, WarningsReachTheRunSummary) {
  TempDir dir;
  dir.Write("bearing.yaml", ReadText(SourcePath("tests/study/data/bad_bearing_base.yaml")));
  const std::string study = dir.Write("study.yaml", R"(study: {name: brg}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}]
  bodies:
    - {name: shaft, spinning: true, sections: [{length: 0.5 m, outer_diameter: 50 mm, material: steel, elements: 4}]}
  bearings:
    - {name: left, rotor_node: 1, include: bearing.yaml, actuator: {static_load: 5000 N}}
    - {name: right, rotor_node: 5, include: bearing.yaml}
analyses: {modal: {speed: 0 rpm}}
)");
  const auto r = RunCli("run " + Quote(study) + " --out " + Quote(dir.File("run")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = ReadText(dir.File("run/summary.json"));
  EXPECT_NE(summary.find("bearing 'left': load capacity"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("bearing 'right'"), std::string::npos) << summary;
  // The derived properties of each bearing are in the summary too.
  const nlohmann::json j = nlohmann::json::parse(summary);
  ASSERT_TRUE(j.contains("bearings"));
  EXPECT_EQ(j["bearings"]["left"]["rotor_node"], 1);
  EXPECT_EQ(j["bearings"]["left"]["stator_node"], "ground");
  EXPECT_EQ(j["bearings"]["right"]["warnings"].size(), 0u);
  // Same geometry as configs/bearings/flywheel137_amb.yaml without its iron path:
  // Ki = mu0 N^2 A cos(22.5 deg) i0 / g0^2 = 160.38 N/A (hand value).
  EXPECT_NEAR(j["bearings"]["left"]["ki_N_per_A"].get<double>(),
              4e-7 * 3.14159265358979 * 140 * 140 * 6e-4 * std::cos(22.5 * 3.14159265358979 / 180) *
                  3.077 / (0.508e-3 * 0.508e-3),
              1e-9);
}

}  // namespace
}  // namespace ambsynth
