// Benchmark: the closed-loop eigen-analysis of the flagship
// (studies/flywheel_baseline.yaml) as ambsynth does it (the exact sampled-data
// loop of the reduced pseudo-modal model: matrix exponentials of the plant,
// left and right eigenvectors, per-mode loop gains, the finer convergence
// level) against a dense dgeev-style solve (dgeevx, eigenvalues only) of the
// assembled full closed-loop matrix (the continuous delay model of the digital
// controller, about 1250 states), both at 20,000 rpm in the same run; and the
// full closed-loop Campbell (21 speeds, 0-20,000 rpm) against the same dense
// solve. The counters `ratio_to_dense` are the figures to compare across
// machines; the dense solve is the baseline only for time: its eigenvalues are
// not what ambsynth trusts (README "Numerics"). The two spectral abscissae
// (counters tool_abscissa / dense_abscissa) agree here: both are the housing's
// 1125 Hz mode, which the loop does not touch.
//
//   build/tests/bench_closed_loop --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <functional>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"

namespace {

using namespace ambsynth;

const Study& Baseline() {
  static const Study st =
      LoadStudy(std::string(AMBSYNTH_SOURCE_DIR) + "/studies/flywheel_baseline.yaml");
  return st;
}

double SecondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Fixture {
  ClosedLoopSetup setup = MakeClosedLoopSetup(Baseline());
  Eigen::MatrixXd dense;
  double dense_s = 1e300;
  double dense_abscissa = -1e300;  // over every eigenvalue, for comparison only
  Fixture() {
    const double w = RpmToRadPerSec(20000.0);
    dense = Eigen::MatrixXd(ToStateSpace(ToDescriptor(AssembleClosedLoop(setup.def, w))).A);
    for (int i = 0; i < 3; ++i)
      dense_s = std::min(dense_s, SecondsOf([&] {
                           benchmark::DoNotOptimize(GeneralEigen(dense, false).values.data());
                         }));
    const GeneralEigenResult e = GeneralEigen(dense, false);
    for (int k = 0; k < e.values.size(); ++k)
      dense_abscissa = std::max(dense_abscissa, e.values(k).real());
  }
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

void BM_ClosedLoopEigen_Tool_vs_Dense(benchmark::State& state) {
  Fixture& f = Shared();
  ClosedLoopModalSolver solver(*f.setup.model, f.setup.def, f.setup.basis_K,
                               MakeClosedLoopOptions(Baseline()));
  const double w = RpmToRadPerSec(20000.0);
  double total = 0.0;
  double tool_abscissa = 0.0;
  for (auto _ : state)
    total += SecondsOf([&] { tool_abscissa = solver.Solve(w).stability.spectral_abscissa; });
  const double per = total / static_cast<double>(state.iterations());
  state.counters["states"] = static_cast<double>(f.dense.rows());
  state.counters["tool_s"] = per;
  state.counters["dense_dgeev_s"] = f.dense_s;
  state.counters["ratio_to_dense"] = per / f.dense_s;
  // Spectral abscissa (1/s): the tool's, and what dense dgeevx on the
  // assembled matrix claims (its error is of order eps ||A||).
  state.counters["tool_abscissa"] = tool_abscissa;
  state.counters["dense_abscissa"] = f.dense_abscissa;
}
BENCHMARK(BM_ClosedLoopEigen_Tool_vs_Dense)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ClosedLoopCampbell21(benchmark::State& state) {
  Fixture& f = Shared();
  double total = 0.0;
  for (auto _ : state) {
    total += SecondsOf([&] {
      ClosedLoopModalSolver solver(*f.setup.model, f.setup.def, f.setup.basis_K,
                                   MakeClosedLoopOptions(Baseline()));
      std::vector<ModalResult> pts;
      for (int i = 0; i <= 20; ++i) pts.push_back(solver.Solve(RpmToRadPerSec(1000.0 * i)).modal);
      CampbellResult c = TrackModes(std::move(pts), 0.5, solver.mac_length());
      benchmark::DoNotOptimize(c.points.data());
    });
  }
  const double per = total / static_cast<double>(state.iterations());
  state.counters["campbell_s"] = per;
  state.counters["dense_dgeev_s"] = f.dense_s;
  state.counters["ratio_to_dense"] = per / f.dense_s;
}
BENCHMARK(BM_ClosedLoopCampbell21)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
