// Benchmark: the 26-speed open-loop Campbell diagram of the 548-DOF flywheel
// model (studies/flywheel137_openloop.yaml), against a baseline measured in
// the same run: one 548-DOF symmetric generalised eigen-solve (dsygvd), the
// unavoidable cost of any modal analysis of this model. The counter
// `ratio_to_baseline` is the figure to compare across machines (measured
// here: 0.48 s for the Campbell diagram, about 9 dense solves).
//
//   build/tests/bench_campbell --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <functional>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"

namespace {

using namespace ambsynth;

const Study& FlywheelStudy() {
  static const Study st =
      LoadStudy(std::string(AMBSYNTH_SOURCE_DIR) + "/studies/flywheel137_openloop.yaml");
  return st;
}

void BM_Baseline_DenseGeneralizedEigen548(benchmark::State& state) {
  RotorModel model(FlywheelStudy().model);
  Eigen::MatrixXd M = Eigen::MatrixXd(model.Restrict(model.M()));
  Eigen::MatrixXd K = Eigen::MatrixXd(model.Restrict(model.K()));
  for (auto _ : state) {
    auto r = SymmetricGeneralizedEigen(M, K + 4000.0 * M);
    benchmark::DoNotOptimize(r.values.data());
  }
}
BENCHMARK(BM_Baseline_DenseGeneralizedEigen548)->Unit(benchmark::kMillisecond);

double SecondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_Campbell26_Flywheel548(benchmark::State& state) {
  const Study& st = FlywheelStudy();
  RotorModel model(st.model);
  CampbellOptions co;
  for (int i = 0; i < 26; ++i) co.speeds.push_back(RpmToRadPerSec(1000.0 * i));
  // Baseline in the same run: the best of 5 dense 548-DOF dsygvd solves.
  Eigen::MatrixXd M = Eigen::MatrixXd(model.Restrict(model.M()));
  Eigen::MatrixXd K = Eigen::MatrixXd(model.Restrict(model.K()));
  double baseline = 1e300;
  for (int i = 0; i < 5; ++i)
    baseline = std::min(baseline, SecondsOf([&] { SymmetricGeneralizedEigen(M, K + 4000.0 * M); }));
  double total = 0.0;
  for (auto _ : state) {
    total += SecondsOf([&] {
      ModalSolver solver(model, MakeModalOptions(st, st.campbell.max_frequency_hz));
      CampbellResult r = Campbell(solver, co);
      benchmark::DoNotOptimize(r.points.data());
    });
  }
  const double per_run = total / static_cast<double>(state.iterations());
  state.counters["campbell_s"] = per_run;
  state.counters["baseline_dsygvd_s"] = baseline;
  state.counters["ratio_to_baseline"] = per_run / baseline;
}
BENCHMARK(BM_Campbell26_Flywheel548)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
