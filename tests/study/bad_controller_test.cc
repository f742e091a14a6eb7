// Bad controller and closed-loop input, table-driven: each one-line mutation of
// tests/study/data/bad_controller_base.yaml (bearing fixture bearing_xy.yaml)
// is rejected by `validate` and `run` with exit code 2 and
//   FILE:LINE:COL: error: <what> (key 'k', value 'v'),
// and `run` writes nothing. Line numbers refer to the base file; the mutation
// asserts the replaced text is on that line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

struct Case {
  std::string name;
  int line;
  std::string old_text, new_text;
  std::string message, key, value;
  int error_line = 0;  ///< 0: the mutated line
};

std::vector<Case> Cases() {
  return {
      {"NegativeIntegratorTime", 20, "tau_int: 50 s", "tau_int: -50 s", "tau_int", "tau_int",
       "-50 s"},
      {"ZeroIntegratorTime", 20, "tau_int: 50 s", "tau_int: 0 s", "tau_int", "tau_int", "0 s"},
      {"ZeroCutoff", 18, "cutoff: 1100 Hz", "cutoff: 0 Hz", "cutoff must be positive", "cutoff",
       "0 Hz"},
      {"ZeroNotchQ", 25, "q: 10, on_from", "q: 0, on_from", "must be positive", "q", "0"},
      {"NegativeNotchQ", 26, "q: 10}", "q: -3}", "must be positive", "q", "-3"},
      {"LeadPoleInRightHalfPlane", 23, "pole: -3000 rad/s", "pole: 3000 rad/s", "left half-plane",
       "pole", "3000 rad/s"},
      {"LeadZeroInRightHalfPlane", 23, "zero: -1000 rad/s", "zero: 1000 rad/s", "left half-plane",
       "zero", "1000 rad/s"},
      {"LeadCentreGainBelowOne", 22, "gain: 4}", "gain: 0.5}", "gain", "gain", "0.5"},
      {"TrackingHarmonicNegative", 25, "harmonic: 1,", "harmonic: -1,", "must be positive",
       "harmonic", "-1"},
      {"SensorOnMissingNode", 13, "sensor_x: {node: 5}", "sensor_x: {node: 9}",
       "node number out of range", "node", "9"},
      {"ActuatorOnMissingNode", 11, "rotor_node: 5", "rotor_node: 12", "node number out of range",
       "rotor_node", "12"},
      {"ChainForMissingBearing", 15, "bearings: [left, right]", "bearings: [left, middle]",
       "no bearing of that name", "bearings", "middle"},
      {"ChainForUnknownAxis", 16, "kp: 2", "axes: [x, z]\n    kp: 2", "an axis is x or y", "axes",
       "z"},
      {"BandZero", 28, "band: 2000 Hz", "band: 0 Hz", "must be positive", "band", "0 Hz"},
      {"BandNegative", 28, "band: 2000 Hz", "band: -5 Hz", "must be positive", "band", "-5 Hz"},
      {"ImbalanceOnNonRotatingBody", 5, "spinning: true", "spinning: false", "non-rotating body",
       "node", "3", 32},
      {"ImbalanceNodeMissing", 32, "node: 3,", "node: 7,", "node number out of range", "node", "7"},
      {"RunoutOrderZero", 36, "order: 1,", "order: 0,", "positive integer", "order", "0"},
      {"RunoutOrderNegative", 37, "order: 2,", "order: -2,", "positive integer", "order", "-2"},
      {"RunoutOrderDuplicated", 37, "order: 2,", "order: 1,", "given twice", "order", "1"},
      {"RunoutAmplitudeNegative", 37, "amplitude: 0.5 um", "amplitude: -0.5 um",
       "must not be negative", "amplitude", "-0.5 um"},
      {"ClearanceZero", 29, "clearance: 0.25 mm", "clearance: 0 mm", "must be positive",
       "clearance", "0 mm"},
      {"ClearanceNegative", 29, "clearance: 0.25 mm", "clearance: -1 mm", "must be positive",
       "clearance", "-1 mm"},
      // A notch is addressed by its name (sweep and --set paths).
      {"DuplicateNotchName", 26, "name: f8000", "name: 1X", "a second notch of this name", "name",
       "1X"},
      {"DuplicateDefaultNotchName", 26, "{name: f8000, centre: 8000 rad/s, q: 10}",
       "{harmonic: 1, q: 5}", "default name of an earlier one", "name", "1X"},
      // A bearing whose rotor node has x and y pinned would act on nothing.
      {"BearingOnPinnedNode", 13, "sensor_x: {node: 5}",
       "sensor_x: {node: 5}\n  constraints: [{node: 5, type: pinned}]", "has x and y constrained",
       "rotor_node", "5", 11},
      {"RunoutOnMissingBearing", 34, "bearings: [left]", "bearings: [lft]", "did you mean 'left'",
       "bearings", "lft"},
      // Digital chains (control/digital.h), added after line 20 so the error is on line 21. The
      // base's highest fixed corner is lead 1's pole 5000 rad/s * sqrt(4) = 1.59 kHz, so 3 kHz
      // is below twice it.
      {"DigitalSampleRateBelowTwiceHighestCorner", 20, "tau_int: 50 s",
       "tau_int: 50 s\n    digital: {sample_rate: 3 kHz}",
       "sample_rate 3 kHz is below twice the highest controller corner (lead 1 pole at 1.59 kHz)",
       "sample_rate", "3 kHz", 21},
      {"DigitalSampleRateZero", 20, "tau_int: 50 s",
       "tau_int: 50 s\n    digital: {sample_rate: 0 Hz}", "omit 'digital' for an analog controller",
       "sample_rate", "0 Hz", 21},
      {"DigitalNegativeComputationDelay", 20, "tau_int: 50 s",
       "tau_int: 50 s\n    digital: {sample_rate: 20 kHz, computation_delay: -25 us}",
       "computation_delay must be >= 0", "computation_delay", "-25 us", 21},
      {"DigitalWithPadeDelay", 20, "tau_int: 50 s",
       "tau_int: 50 s\n    delay: {time: 50 us, order: 2}\n    digital: {sample_rate: 20 kHz}",
       "Pade delay block is not allowed in a digital controller", "delay", "{...}", 21},
      {"DigitalAntiAliasOrderThree", 20, "tau_int: 50 s",
       "tau_int: 50 s\n    digital: {sample_rate: 20 kHz, anti_alias: {frequency: 8 kHz, order: "
       "3}}",
       "must be 1 or 2", "order", "3", 21},
      {"DigitalUnknownKey", 20, "tau_int: 50 s",
       "tau_int: 50 s\n    digital: {sample_rate: 20 kHz, prewrap: true}", "did you mean 'prewarp'",
       "prewrap", "true", 21},
      // PID gains by pole placement (control/pole_placement.h) instead of kp on line 16.
      {"PolePlacementNegativeDamping", 16, "kp: 2",
       "pole_placement: {mass: 4 kg, natural_frequency: 60 Hz, damping: -0.2}",
       "damping ratio must be positive", "damping", "-0.2"},
      // 900 Hz at damping 0.7, alpha 1: the poles' sum 13.6e3 1/s is beyond the
      // fixture's 2 kHz (12.6e3 rad/s) current loop.
      {"PolePlacementTooFastForTheCurrentLoop", 16, "kp: 2",
       "pole_placement: {mass: 4 kg, natural_frequency: 900 Hz, damping: 0.7}",
       "need a faster current loop", "natural_frequency", "900 Hz"},
      {"PolePlacementWithGains", 16, "kp: 2",
       "pole_placement: {mass: 4 kg, natural_frequency: 60 Hz, damping: 0.5}",
       "give one or the other, not both", "kd", "0.002 s", 17},
      // gain_as on centre/gain leads (line 22) and not on zero/pole/gain leads (line 23).
      {"LeadGainDbNegative", 22, "gain: 4}", "gain: -3, gain_as: dB}", "must be positive", "gain",
       "-3"},
      {"LeadGainDbZero", 22, "gain: 4}", "gain: 0, gain_as: dB}", "must be positive", "gain", "0"},
      {"LeadGainAsUnknown", 22, "gain: 4}", "gain: 4, gain_as: decibel}",
       "must be one of ratio, dB", "gain_as", "decibel"},
      {"LeadGainAsOnZeroPoleLead", 23, "gain: 3}", "gain: 3, gain_as: dB}",
       "applies to leads given by 'centre' and 'gain' only", "gain_as", "dB"},
  };
}

std::string Mutate(const Case& c) {
  return ::ambsynth::testing::MutateLine("tests/study/data/bad_controller_base.yaml", c.line,
                                         c.old_text, c.new_text);
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

class BadController : public ::testing::TestWithParam<Case> {};

TEST_P(BadController, ValidateAndRunExitWithCode2AndWriteNothing) {
  const Case& c = GetParam();
  TempDir dir;
  dir.Write("bearing_xy.yaml", ReadText(SourcePath("tests/study/data/bearing_xy.yaml")));
  const std::string study = dir.Write("study.yaml", Mutate(c));
  const auto v = RunCli("validate " + Quote(study));
  EXPECT_EQ(v.exit_code, 2) << v.err;
  const std::string prefix =
      study + ":" + std::to_string(c.error_line ? c.error_line : c.line) + ":";
  EXPECT_NE(v.err.find(prefix), std::string::npos) << "expected " << prefix << " in: " << v.err;
  EXPECT_NE(v.err.find(": error: "), std::string::npos) << v.err;
  EXPECT_NE(v.err.find(c.message), std::string::npos)
      << "message '" << c.message << "' in: " << v.err;
  EXPECT_NE(v.err.find("key '" + c.key + "'"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("value '" + c.value + "'"), std::string::npos) << v.err;
  const auto r = RunCli("run " + Quote(study) + " --out " + Quote(dir.File("run")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, v.err);
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir.File("run")));
}

INSTANTIATE_TEST_SUITE_P(Table, BadController, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// The base is valid and runs (so each case fails for its mutation only).
TEST(BadControllerBase, IsValidAndRuns) {
  TempDir dir;
  dir.Write("bearing_xy.yaml", ReadText(SourcePath("tests/study/data/bearing_xy.yaml")));
  const std::string study =
      dir.Write("study.yaml", ReadText(SourcePath("tests/study/data/bad_controller_base.yaml")));
  const auto r = RunCli("run " + Quote(study) + " --out " + Quote(dir.File("run")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.File("run/stability.csv")));
}

// Named frequency-response pairs: an unknown name is an error with a hint; a
// valid pair writes frequency_response.csv.
TEST(BadControllerBase, FrequencyResponsePairs) {
  TempDir dir;
  dir.Write("bearing_xy.yaml", ReadText(SourcePath("tests/study/data/bearing_xy.yaml")));
  // Insert the analysis after line 29 (inside `analyses`).
  auto with = [&](const std::string& block) {
    std::istringstream in(ReadText(SourcePath("tests/study/data/bad_controller_base.yaml")));
    std::string line, out;
    int n = 0;
    while (std::getline(in, line)) {
      out += line + "\n";
      if (++n == 29) out += block;
    }
    return out;
  };
  const std::string bad = dir.Write(
      "bad.yaml",
      with("  frequency_response:\n    pairs: [{input: force.n1.x, output: node1.xx}]\n"));
  const auto v = RunCli("validate " + Quote(bad));
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find(bad + ":31:"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("did you mean 'node1.x'"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("value 'node1.xx'"), std::string::npos) << v.err;
  const std::string good =
      dir.Write("good.yaml", with("  frequency_response:\n    frequencies: [10 Hz, 100 Hz]\n"
                                  "    pairs: [{input: force.n1.x, output: node1.x}]\n"));
  const auto r = RunCli("run " + Quote(good) + " --out " + Quote(dir.File("run")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadText(dir.File("run/frequency_response.csv"));
  EXPECT_EQ(csv.rfind("input,output,freq_hz,magnitude,phase_deg\nforce.n1.x,node1.x,10,", 0), 0u)
      << csv;
  // The base's harmonic response wrote its tables.
  for (const char* f : {"harmonic_response.csv", "waterfall.csv", "voltage_margin.csv",
                        "current_margin.csv", "displacement_margin.csv"})
    EXPECT_TRUE(fs::exists(dir.File(std::string("run/") + f))) << f;
}

// A valid `digital` block and a lead gain in dB are read into the ControllerSpec (SI, Hz for
// the sample rate and the anti-alias corner; the lead's gain as the ratio 10^(12 / 20)).
TEST(BadControllerBase, DigitalAndDecibelLeadAreRead) {
  TempDir dir;
  dir.Write("bearing_xy.yaml", ReadText(SourcePath("tests/study/data/bearing_xy.yaml")));
  std::string text = Mutate({"", 20, "tau_int: 50 s",
                             "tau_int: 50 s\n    digital: {sample_rate: 20 kHz, computation_delay: "
                             "25 us, prewarp: false, anti_alias: {frequency: 8 kHz, order: 1}}",
                             "", "", ""});
  const std::string at = "{centre: 5000 rad/s, gain: 4}";
  text.replace(text.find(at), at.size(), "{centre: 5000 rad/s, gain: 12, gain_as: dB}");
  const Study st = LoadStudy(dir.Write("study.yaml", text));
  ASSERT_EQ(st.controllers.size(), 4u);
  for (const ControllerSpec& c : st.controllers) {
    EXPECT_NEAR(c.digital.sample_rate_hz, 20000.0, 1e-9);
    EXPECT_NEAR(c.digital.computation_delay, 25e-6, 1e-18);
    EXPECT_FALSE(c.digital.prewarp);
    EXPECT_NEAR(c.digital.anti_alias_hz, 8000.0, 1e-9);
    EXPECT_EQ(c.digital.anti_alias_order, 1);
    ASSERT_EQ(c.leads.size(), 2u);
    EXPECT_EQ(c.leads[0].gain_as, LeadGainAs::kDecibel);
    EXPECT_NEAR(c.leads[0].gain, std::pow(10.0, 12.0 / 20.0), 1e-14);  // 3.98
    EXPECT_EQ(c.leads[1].gain_as, LeadGainAs::kRatio);
  }
  // Without `digital` the chain is analog, and `gain_as: ratio` is today's reading.
  text = ReadText(SourcePath("tests/study/data/bad_controller_base.yaml"));
  text.replace(text.find(at), at.size(), "{centre: 5000 rad/s, gain: 4, gain_as: ratio}");
  const Study analog = LoadStudy(dir.Write("analog.yaml", text));
  EXPECT_FALSE(analog.controllers[0].digital.enabled());
  EXPECT_EQ(analog.controllers[0].leads[0].gain, 4.0);
}

// A bearing axis without a chain is an error at the controllers list.
TEST(BadControllerBase, AxisWithoutChain) {
  TempDir dir;
  dir.Write("bearing_xy.yaml", ReadText(SourcePath("tests/study/data/bearing_xy.yaml")));
  Case c{"", 15, "bearings: [left, right]", "bearings: [left]", "", "", ""};
  const std::string study = dir.Write("study.yaml", Mutate(c));
  const auto v = RunCli("validate " + Quote(study));
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find("bearing 'right' axis x has no controller"), std::string::npos) << v.err;
}

}  // namespace
}  // namespace ambsynth
