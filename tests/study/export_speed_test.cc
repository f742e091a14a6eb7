// `ambsynth export --speed`: a bare number is rpm (the option's unit); a value
// with a unit is read like any speed of a study; a negative speed, a unit of
// another dimension or a malformed number is exit code 2 naming the value.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

TEST(ExportSpeed, ABareNumberIsRpmAndUnitsAreRead) {
  TempDir dir;
  const std::string study = SourcePath("tests/study/data/amb_rig.yaml");
  std::string a_matrix;
  int k = 0;
  // 10,000 rpm = 1047.19755... rad/s = 166.666... Hz.
  for (const char* speed :
       {"10000", "'10000 rpm'", "'1047.1975511965977 rad/s'", "'166.66666666666666 Hz'"}) {
    const std::string out = dir.File("x" + std::to_string(k++));
    const auto r = RunCli("export " + study + " --speed " + speed + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << speed << ": " << r.err;
    const auto index = nlohmann::json::parse(ReadText(out + "/index.json"));
    EXPECT_NEAR(index["speed_rpm"].get<double>(), 10000.0, 1e-9) << speed;
    const std::string a = ReadText(out + "/A.mtx");
    if (a_matrix.empty()) a_matrix = a;
    if (k == 2) {  // "10000 rpm" is the same number as 10000
      EXPECT_EQ(a, a_matrix) << speed;
    }
    EXPECT_EQ(a.size(), a_matrix.size()) << speed;
  }
}

TEST(ExportSpeed, BadSpeedsAreExitCode2NamingTheValue) {
  TempDir dir;
  const std::string study = SourcePath("tests/study/data/amb_rig.yaml");
  for (const char* speed : {"-5", "'10000 m'", "fast", "'1e400 rpm'"}) {
    const auto r = RunCli("export " + study + " --speed " + speed + " --out " + dir.File("bad"));
    EXPECT_EQ(r.exit_code, 2) << speed << ": " << r.err;
    EXPECT_NE(r.err.find("--speed"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace ambsynth
