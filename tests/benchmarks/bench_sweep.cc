// Benchmarks of the sweep engine, each a ratio of two runs in the same process:
//  - the 200-evaluation grid sweep of tests/engine/data/sweep_small.yaml with
//    --jobs 2 against --jobs 1 (`ratio_jobs2_to_jobs1`; below 1 when the two
//    threads help; measured on 2 cores: 0.58-0.79 (run to run), since sweeps run BLAS
//    single-threaded; 2.1 before, from oversubscription);
//  - the evaluator cache (study/runner.h AnalysisCache) on the flywheel's
//    closed loop, tests/engine/data/cache_flywheel.yaml: 8 controller-only
//    candidates (Kd x Kint; structure and modal basis reused) and 8 Kp
//    candidates (structure reused, basis rebuilt), each with the cache against
//    without (`ratio_cached_to_rebuilt`; measured on 2 idle cores: 0.82 for the
//    controller-only candidates, 0.89 for the Kp ones). The cache saves the model assembly and
//    the basis; the per-speed eigen-analysis, which depends on the controller,
//    dominates an evaluation, so the ratio falls with fewer speeds per candidate;
//  - --jobs 2 against --jobs 1 on that same flywheel sweep (measured: 0.60).
//
//   build/tests/bench_sweep --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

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

double RunOnce(int jobs, const std::string& file = "tests/engine/data/sweep_small.yaml",
               bool cache = true, const std::vector<std::string>& sets = {}) {
  const std::string study = std::string(AMBSYNTH_SOURCE_DIR) + "/" + file;
  const fs::path dir = fs::temp_directory_path() / ("ambsynth-bench-sweep-" + std::to_string(jobs));
  fs::remove_all(dir);
  ConfigNode root = LoadConfigFile(study);
  for (const auto& s : sets) ApplyOverride(&root, s);
  SweepOptions o;
  o.jobs = jobs;
  o.cache = cache;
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

void CacheRatio(benchmark::State& state, const std::vector<std::string>& sets) {
  const std::string file = "tests/engine/data/cache_flywheel.yaml";
  double cached = 0, rebuilt = 0;
  for (auto _ : state) {
    cached += RunOnce(1, file, true, sets);
    rebuilt += RunOnce(1, file, false, sets);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["cached_s"] = cached / n;
  state.counters["rebuilt_s"] = rebuilt / n;
  state.counters["ratio_cached_to_rebuilt"] = cached / rebuilt;
}

void BM_Cache_ControllerOnly8(benchmark::State& state) { CacheRatio(state, {}); }
BENCHMARK(BM_Cache_ControllerOnly8)->Unit(benchmark::kMillisecond)->Iterations(1);

// --jobs 2 against --jobs 1 on the same flywheel sweep as the cache ratio.
void BM_Flywheel8_Jobs2_vs_Jobs1(benchmark::State& state) {
  const std::string file = "tests/engine/data/cache_flywheel.yaml";
  double one = 0, two = 0;
  for (auto _ : state) {
    one += RunOnce(1, file);
    two += RunOnce(2, file);
  }
  state.counters["jobs1_s"] = one / static_cast<double>(state.iterations());
  state.counters["jobs2_s"] = two / static_cast<double>(state.iterations());
  state.counters["ratio_jobs2_to_jobs1"] = two / one;
}
BENCHMARK(BM_Flywheel8_Jobs2_vs_Jobs1)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Cache_Kp8(benchmark::State& state) {
  CacheRatio(state, {"sweep.variables.0.path=controllers.0.kp", "sweep.variables.0.from=6",
                     "sweep.variables.0.to=10"});
}
BENCHMARK(BM_Cache_Kp8)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
