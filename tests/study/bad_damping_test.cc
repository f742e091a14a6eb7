// Bad `damping:` values of a body (study_config.h schema): each is an
// InputError at the offending value, "FILE:LINE:COL: error: ... (key 'k',
// value 'v')", and `ambsynth validate` exits with code 2. The line numbers
// refer to kStudy below (line 7 holds the damping mapping).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ambsynth/core/errors.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/study_config.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::TempDir;

constexpr const char* kStudy = R"(study: {name: bad_damping}
model:
  materials: [{name: steel, E: 200 GPa, nu: 0.3, density: 7800 kg/m^3}]
  bodies:
    - name: shaft
      spinning: true
      damping: DAMPING
      sections: [{length: 0.5 m, outer_diameter: 30 mm, material: steel, elements: 5}]
  springs:
    - {name: b1, node: 1, k: 1e7 N/m}
    - {name: b2, node: 6, k: 1e7 N/m}
analyses:
  modal: {speed: 0 rpm, max_frequency: 1000 Hz}
)";
constexpr int kDampingLine = 7;

std::string StudyText(const std::string& damping) {
  std::string text = kStudy;
  text.replace(text.find("DAMPING"), 7, damping);
  return text;
}

struct Case {
  const char* name;
  const char* damping;
  const char* key;      ///< named as (key 'k' ...)
  const char* message;  ///< substring of the message
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      {"NegativeLossFactor", "{loss_factor: -0.01, at: 1 kHz}", "loss_factor",
       "must not be negative"},
      {"LossFactorTooLarge", "{loss_factor: 2.5, at: 1 kHz}", "loss_factor", "must be below 2"},
      {"RatioOne", "{ratio: 1, at: 500 Hz}", "ratio", "must be below 1"},
      {"RatioAboveOne", "{ratio: 150 %, at: 500 Hz}", "ratio", "must be below 1"},
      {"NegativeRatio", "{ratio: -1 %, at: 500 Hz}", "ratio", "must not be negative"},
      {"ZeroAt", "{ratio: 1 %, at: 0 Hz}", "at", "must be positive"},
      {"NegativeAt", "{loss_factor: 0.01, at: -5 Hz}", "at", "must be positive"},
      {"RatioAndLossFactor", "{ratio: 1 %, loss_factor: 0.02, at: 500 Hz}", "loss_factor",
       "either ratio or loss_factor"},
      {"Nothing", "{}", "damping", "give {ratio, at}"},
      {"AtAlone", "{at: 500 Hz}", "at", "give {ratio, at}"},
      {"RatioWithoutAt", "{ratio: 1 %}", "ratio", "needs the frequency 'at'"},
      {"NegativeAlpha", "{alpha: -1 1/s}", "alpha", "must not be negative"},
      {"NegativeBeta", "{beta: -1e-6 s}", "beta", "must not be negative"},
      {"NonFiniteBeta", "{beta: inf}", "beta", "non-finite"},
      {"AlphaWithRatio", "{ratio: 1 %, at: 500 Hz, alpha: 1}", "alpha", "not both"},
      {"AtWithBeta", "{beta: 1e-6 s, at: 500 Hz}", "at", "not with alpha/beta"},
      {"BetaInHz", "{beta: 5 Hz}", "beta", "expected a time"},
      {"TwoRatiosEqualFrequencies", "{ratio: [1 %, 2 %], at: [100 Hz, 100 Hz]}", "at",
       "must differ"},
      {"TwoRatiosNegativeAlpha", "{ratio: [1 %, 20 %], at: [100 Hz, 200 Hz]}", "ratio",
       "negative Rayleigh alpha"},
      {"TwoRatiosNegativeBeta", "{ratio: [10 %, 1 %], at: [100 Hz, 200 Hz]}", "ratio",
       "negative Rayleigh beta"},
      {"TwoRatiosOneFrequency", "{ratio: [1 %, 2 %], at: 100 Hz}", "at", "two frequencies"},
      {"TwoRatiosBadItem", "{ratio: [1 %, 1.2], at: [100 Hz, 200 Hz]}", "ratio", "must be below 1"},
      {"Misspelt", "{ratio: 1 %, att: 500 Hz}", "att", "did you mean 'at'"},
  };
  return cases;
}

class BadDamping : public ::testing::TestWithParam<Case> {};

TEST_P(BadDamping, IsInputErrorAtTheValueNamingTheKey) {
  const Case& c = GetParam();
  try {
    ParseStudy(LoadConfigString(StudyText(c.damping), "bad.yaml"), "bad.yaml");
    FAIL() << "no InputError for " << c.damping;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.mark().file, "bad.yaml");
    EXPECT_EQ(e.mark().line, kDampingLine) << what;
    EXPECT_NE(what.find("bad.yaml:" + std::to_string(kDampingLine) + ":"), std::string::npos)
        << what;
    EXPECT_EQ(e.key(), c.key) << what;
    EXPECT_NE(what.find(std::string("key '") + c.key + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(c.message), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadDamping, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

TEST(BadDampingCli, ValidateExitsWith2) {
  TempDir dir;
  const std::string path = dir.Write("bad.yaml", StudyText("{loss_factor: -0.01, at: 1 kHz}"));
  const auto r = RunCli("validate '" + path + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:" + std::to_string(kDampingLine) + ":"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("key 'loss_factor'"), std::string::npos) << r.err;
  // The same study with a valid loss factor on the spinning body validates.
  const std::string good = dir.Write("good.yaml", StudyText("{loss_factor: 0.01, at: 1 kHz}"));
  const auto g = RunCli("validate '" + good + "'");
  EXPECT_EQ(g.exit_code, 0) << g.err;
}

}  // namespace
}  // namespace ambsynth
