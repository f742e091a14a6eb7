// Benchmark: the 200-evaluation grid sweep of tests/engine/data/sweep_small.yaml
// with --jobs 2 against --jobs 1 in the same run (the counter `ratio_jobs2_to_jobs1`;
// below 1 when the two threads help; measured on 2 cores: about 0.58, since
// sweeps run BLAS single-threaded; 2.1 before, from oversubscription). The evaluator cache
// (controller-only changes reusing the structure) is not built yet, so there is no cache ratio.
//
//   build/tests/bench_sweep --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>

#include "ambsynth/engine/sweep.h"
#include "ambsynth/study/config_tree.h"

namespace {

using namespace ambsynth;
namespace fs = std::filesystem;

double SecondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double RunOnce(int jobs) {
  const std::string study =
      std::string(AMBSYNTH_SOURCE_DIR) + "/tests/engine/data/sweep_small.yaml";
  const fs::path dir = fs::temp_directory_path() / ("ambsynth-bench-sweep-" + std::to_string(jobs));
  fs::remove_all(dir);
  const ConfigNode root = LoadConfigFile(study);
  SweepOptions o;
  o.jobs = jobs;
  const double s = SecondsOf([&] { RunSweep(root, study, dir.string(), o); });
  fs::remove_all(dir);
  return s;
}

void BM_Sweep200_Jobs2_vs_Jobs1(benchmark::State& state) {
  double one = 0, two = 0;
  for (auto _ : state) {
    one += RunOnce(1);
    two += RunOnce(2);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["jobs1_s"] = one / n;
  state.counters["jobs2_s"] = two / n;
  state.counters["ratio_jobs2_to_jobs1"] = two / one;
}
BENCHMARK(BM_Sweep200_Jobs2_vs_Jobs1)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
