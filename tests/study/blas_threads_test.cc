// Determinism of single runs: `ambsynth run` fixes BLAS at one thread, so the
// outputs of a bundled study are byte-identical with OPENBLAS_NUM_THREADS=1
// and 2 (README "Determinism"). Without the fix this study's tables differ in
// their last digits (multi-threaded BLAS reductions round differently), which
// moves mode tracking and the Campbell rows.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

TEST(BlasThreads, SingleRunOutputsDoNotDependOnTheThreadCount) {
  TempDir dir;
  const std::string study = SourcePath("studies/flywheel137_openloop.yaml");
  for (const char* n : {"1", "2"}) {
    setenv("OPENBLAS_NUM_THREADS", n, 1);
    const auto r = RunCli("run " + study + " --out " + dir.File(std::string("t") + n));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  unsetenv("OPENBLAS_NUM_THREADS");
  int compared = 0;
  for (const auto& e : fs::directory_iterator(dir.File("t1"))) {
    const std::string name = e.path().filename().string();
    if (name == "summary.json" || name == "report.html") continue;  // times and run ids
    EXPECT_EQ(ReadText(e.path().string()), ReadText(dir.File("t2/" + name))) << name;
    ++compared;
  }
  EXPECT_GE(compared, 5);  // campbell, critical speeds, modes, shapes, UCS map, metrics
  // summary.json without its times and run id.
  auto strip = [](nlohmann::json j) {
    for (const char* k : {"run_id", "started", "finished", "elapsed_s"}) j.erase(k);
    return j;
  };
  EXPECT_EQ(strip(nlohmann::json::parse(ReadText(dir.File("t1/summary.json")))),
            strip(nlohmann::json::parse(ReadText(dir.File("t2/summary.json")))));
}

}  // namespace
}  // namespace ambsynth
