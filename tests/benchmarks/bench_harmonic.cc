// Benchmark: the full disturbance response of the flywheel baseline
// (studies/flywheel_baseline.yaml: 173 speeds x 23 harmonics, imbalance and the
// 23-harmonic runout at both bearings), as ambsynth computes it (per speed one
// closed-loop assembly and one symbolic analysis, then a sparse complex LU of
// the second-order form per harmonic), against a baseline measured in the
// same run: one dense complex LU solve of the assembled 1192-state first-order
// matrix at one frequency, the cost per frequency of the dense approach. The
// counter `ratio_to_dense_per_frequency` = waterfall time / (frequencies x
// dense solve) is the figure to compare across machines (< 1: faster than a
// dense solve per frequency). Measured here: see README "Benchmarks".
//
//   build/tests/bench_harmonic --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <complex>
#include <functional>

#include "ambsynth/analysis/harmonic_response.h"
#include "ambsynth/core/units.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"

namespace {

using namespace ambsynth;

double SecondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_Waterfall_Baseline(benchmark::State& state) {
  const Study st = LoadStudy(std::string(AMBSYNTH_SOURCE_DIR) + "/studies/flywheel_baseline.yaml");
  ClosedLoopSetup setup = MakeClosedLoopSetup(st);
  // Baseline: best of 3 dense complex LU solves of the first-order matrix.
  const double w = RpmToRadPerSec(20000.0);
  const Eigen::MatrixXd A(ToStateSpace(ToDescriptor(AssembleClosedLoop(setup.def, w))).A);
  const Eigen::MatrixXcd P =
      std::complex<double>(0.0, 2 * kPi * 300.0) * Eigen::MatrixXcd::Identity(A.rows(), A.cols()) -
      A.cast<std::complex<double>>();
  const Eigen::VectorXcd rhs = Eigen::VectorXcd::Ones(A.rows());
  double dense = 1e300;
  for (int i = 0; i < 3; ++i)
    dense = std::min(dense, SecondsOf([&] {
                       const Eigen::VectorXcd x = P.partialPivLu().solve(rhs);
                       benchmark::DoNotOptimize(x.data());
                     }));
  double total = 0.0;
  size_t rows = 0;
  int harmonics = 0;
  for (auto _ : state) {
    total += SecondsOf([&] {
      const HarmonicResponseResult r =
          HarmonicResponse(setup.def, st.disturbances.imbalance, st.disturbances.runout,
                           st.harmonic_response.options);
      rows = r.waterfall.size();
      harmonics = r.harmonics;
    });
  }
  const double per = total / static_cast<double>(state.iterations());
  const double freqs = static_cast<double>(st.harmonic_response.options.speeds.size()) * harmonics;
  state.counters["speeds"] = static_cast<double>(st.harmonic_response.options.speeds.size());
  state.counters["harmonics"] = harmonics;
  state.counters["waterfall_rows"] = static_cast<double>(rows);
  state.counters["waterfall_s"] = per;
  state.counters["dense_lu_s"] = dense;
  state.counters["ratio_to_dense_per_frequency"] = per / (freqs * dense);
}
BENCHMARK(BM_Waterfall_Baseline)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
