// Benchmark: one closed-loop verdict of the flywheel root-locus loop
// (studies/flywheel_rootlocus.yaml: the flagship's model and digital
// controller, the exact sampled-data loop at 107 + 133 modes) at 20,000 rpm,
// against a dense dgeevx (eigenvalues only) of the assembled full closed-loop
// matrix (the continuous delay model, about 1250 states) measured in the same
// run (min of 3):
//   - ControllerChange: the certified root count (analysis/stability_count.h)
//     of 200 Latin-hypercube designs over Kp 0-80, Kd 0-0.05 s against a
//     base design at the speed (the counters built once, as a sweep caches
//     them); a verdict counts the retained level and, when that is stable,
//     the check level. Counter speedup = dense time / verdict time.
//   - GeometryChange: designs that change the actuators' turns and bias
//     current: the basis, the plant and the verdict (eigenvalues of the
//     analysed loop, as the counted path decides a plant's first design).
//   - Isolated: a design with nothing cached: the counted path's verdict
//     against today's full Solve (eigenvectors, residuals, loop gains).
// Repeats report min and median of the per-design mean; BLAS one thread.
//
//   build/tests/bench_verdict --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <random>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/stability_count.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "ambsynth/system/closed_loop.h"

namespace {

using namespace ambsynth;
constexpr double kPi = 3.14159265358979323846;

double SecondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// n points of a two-dimensional Latin hypercube on [0, 1)^2 (seeded).
std::vector<std::pair<double, double>> LatinSquare(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<double> a(n), b(n);
  for (int i = 0; i < n; ++i) {
    a[i] = (i + std::uniform_real_distribution<double>(0, 1)(rng)) / n;
    b[i] = (i + std::uniform_real_distribution<double>(0, 1)(rng)) / n;
  }
  std::shuffle(b.begin(), b.end(), rng);
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < n; ++i) out.emplace_back(a[i], b[i]);
  return out;
}

struct Fixture {
  Study study = LoadStudy(std::string(AMBSYNTH_SOURCE_DIR) + "/studies/flywheel_rootlocus.yaml");
  ClosedLoopSetup setup = MakeClosedLoopSetup(study);
  ClosedLoopModalOptions options = MakeClosedLoopOptions(study);
  double w = RpmToRadPerSec(20000.0);
  double dense_s = 1e300;
  int dense_states = 0;
  std::vector<std::pair<double, double>> designs;  // (kp, kd)
  Fixture() {
    const Eigen::MatrixXd dense =
        Eigen::MatrixXd(ToStateSpace(ToDescriptor(AssembleClosedLoop(setup.def, w))).A);
    dense_states = static_cast<int>(dense.rows());
    for (int i = 0; i < 3; ++i)
      dense_s = std::min(dense_s, SecondsOf([&] {
                           benchmark::DoNotOptimize(GeneralEigen(dense, false).values.data());
                         }));
    for (const auto& [a, b] : LatinSquare(200, 2026)) designs.emplace_back(80.0 * a, 0.05 * b);
  }
  std::vector<ControllerSpec> Specs(double kp, double kd) const {
    std::vector<ControllerSpec> s = setup.def.controllers;
    for (auto& c : s) {
      c.kp = kp;
      c.kd = kd;
    }
    return s;
  }
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

void BM_Verdict_ControllerChange(benchmark::State& state) {
  Fixture& f = Shared();
  const ClosedLoopModalSolver solver(*f.setup.model, f.setup.def, f.setup.basis_K, f.options);
  StabilityCountOptions co;
  co.w_ref = 2 * kPi * solver.band_hz();
  const auto base = AnalysedControllerBlocks(solver, f.setup.def.controllers, f.w);
  const StabilityCounter retained(solver.Plant(f.w, solver.retained_modes()), base, co);
  const StabilityCounter check(solver.Plant(f.w, solver.check_modes()), base, co);
  std::vector<double> per;
  int uncertified = 0, unstable = 0, close_calls = 0;
  long points = 0;
  for (auto _ : state) {
    uncertified = unstable = close_calls = 0;
    points = 0;
    per.push_back(SecondsOf([&] {
                    for (const auto& [kp, kd] : f.designs) {
                      // The sweep's path (study/runner.cc CountedStability):
                      // DecideCount at the retained level, then at the check
                      // level when stable (sampled data: no full model).
                      const auto k = AnalysedControllerBlocks(solver, f.Specs(kp, kd), f.w);
                      DecidedCount c = DecideCount(&retained, retained.plant(), k, {}, false);
                      points += c.points;
                      close_calls += c.close_calls;
                      if (!c.reason.empty()) ++uncertified;
                      if (c.unstable == 0) {
                        c = DecideCount(&check, check.plant(), k, {}, true);
                        points += c.points;
                        if (!c.reason.empty()) ++uncertified;
                      }
                      if (c.unstable > 0) ++unstable;
                    }
                  }) /
                  static_cast<double>(f.designs.size()));
  }
  const double best = *std::min_element(per.begin(), per.end()), med = Median(per);
  state.counters["dense_states"] = f.dense_states;
  state.counters["dense_ms"] = 1e3 * f.dense_s;
  state.counters["verdict_ms_min"] = 1e3 * best;
  state.counters["verdict_ms_median"] = 1e3 * med;
  state.counters["speedup_min"] = f.dense_s / med;  // the slower (median) verdict
  state.counters["speedup_best"] = f.dense_s / best;
  state.counters["points_per_verdict"] = static_cast<double>(points) / f.designs.size();
  state.counters["close_calls"] = close_calls;
  state.counters["unstable"] = unstable;
  state.counters["uncertified"] = uncertified;
}
BENCHMARK(BM_Verdict_ControllerChange)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_Verdict_GeometryChange(benchmark::State& state) {
  Fixture& f = Shared();
  AnalysisCache cache;
  std::vector<double> per;
  const int n = 6;
  for (auto _ : state) {
    per.push_back(SecondsOf([&] {
                    for (int i = 0; i < n; ++i) {
                      Study st = f.study;
                      for (auto& b : st.bearings) {
                        b.actuator.turns = static_cast<int>(b.actuator.turns * (0.9 + 0.04 * i));
                        b.actuator.bias_current *= 1.1 - 0.035 * i;
                      }
                      const ClosedLoopSetup s = MakeClosedLoopSetup(st, &cache);
                      const ClosedLoopModalSolver solver(*s.model, s.def, s.basis_K, f.options);
                      const auto k = AnalysedControllerBlocks(solver, s.def.controllers, f.w);
                      int z = EigenvalueCount(solver.Plant(f.w, solver.retained_modes()), k);
                      if (z == 0) z = EigenvalueCount(solver.Plant(f.w, solver.check_modes()), k);
                      benchmark::DoNotOptimize(z);
                    }
                  }) /
                  n);
  }
  const double med = Median(per);
  state.counters["dense_ms"] = 1e3 * f.dense_s;
  state.counters["verdict_ms_min"] = 1e3 * *std::min_element(per.begin(), per.end());
  state.counters["verdict_ms_median"] = 1e3 * med;
  state.counters["speedup_min"] = f.dense_s / med;
}
BENCHMARK(BM_Verdict_GeometryChange)->Unit(benchmark::kMillisecond)->Iterations(3);

// After a geometry change on the continuous loop (the delay model of the
// same study, the dense reference's own model): the port-form counters
// (analysis/stability_count.h "Geometry changes": the plant split at the
// actuators as well, built once per speed as a sweep caches them) count
// each new geometry's design; close calls go to that geometry's full model.
void BM_Verdict_GeometryChangePorts(benchmark::State& state) {
  Fixture& f = Shared();
  ClosedLoopModalOptions options = f.options;
  options.delay_model = true;
  const ClosedLoopModalSolver solver(*f.setup.model, f.setup.def, f.setup.basis_K, options);
  StabilityCountOptions co;
  co.w_ref = 2 * kPi * solver.band_hz();
  const auto base = AnalysedAxisDesigns(solver, f.setup.def.bearings, f.setup.def.controllers, f.w);
  const StabilityCounter retained(solver.PortPlant(f.w, solver.retained_modes()), base, co);
  const StabilityCounter check(solver.PortPlant(f.w, solver.check_modes()), base, co);
  // 40 geometries: turns and bias current each within +-15 % (Latin hypercube).
  const int n = 40;
  std::vector<std::vector<BearingSpec>> geometries;
  for (const auto& [a, b] : LatinSquare(n, 7)) {
    std::vector<BearingSpec> g = f.setup.def.bearings;
    for (auto& bs : g) {
      bs.actuator.turns = static_cast<int>(std::lround(bs.actuator.turns * (0.85 + 0.3 * a)));
      bs.actuator.bias_current *= 0.85 + 0.3 * b;
    }
    geometries.push_back(std::move(g));
  }
  std::vector<double> per;
  int uncertified = 0, unstable = 0, refined = 0, escalated = 0;
  long points = 0;
  for (auto _ : state) {
    uncertified = unstable = refined = escalated = 0;
    points = 0;
    per.push_back(SecondsOf([&] {
                    for (const auto& g : geometries) {
                      ClosedLoopDefinition def = f.setup.def;
                      def.bearings = g;
                      const std::function<Descriptor()> full = [&] {
                        return ToDescriptor(AssembleClosedLoop(def, f.w));
                      };
                      const auto k = AnalysedAxisDesigns(solver, g, def.controllers, f.w);
                      DecidedCount c = DecideCount(&retained, retained.plant(), k, full, false);
                      points += c.points;
                      refined += c.refined;
                      escalated += c.reduced_eigen;
                      if (!c.reason.empty()) ++uncertified;
                      if (c.unstable == 0) {
                        c = DecideCount(&check, check.plant(), k, full, true);
                        points += c.points;
                        refined += c.refined;
                        escalated += c.reduced_eigen;
                        if (!c.reason.empty()) ++uncertified;
                      }
                      if (c.unstable > 0) ++unstable;
                    }
                  }) /
                  n);
  }
  const double med = Median(per);
  state.counters["dense_ms"] = 1e3 * f.dense_s;
  state.counters["verdict_ms_min"] = 1e3 * *std::min_element(per.begin(), per.end());
  state.counters["verdict_ms_median"] = 1e3 * med;
  state.counters["speedup_min"] = f.dense_s / med;
  state.counters["points_per_verdict"] = static_cast<double>(points) / n;
  state.counters["unstable"] = unstable;
  state.counters["refined"] = refined;
  state.counters["escalated"] = escalated;
  state.counters["uncertified"] = uncertified;
}
BENCHMARK(BM_Verdict_GeometryChangePorts)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_Verdict_Isolated(benchmark::State& state) {
  Fixture& f = Shared();
  std::vector<double> today, counted;
  for (auto _ : state) {
    const ClosedLoopModalSolver solver(*f.setup.model, f.setup.def, f.setup.basis_K, f.options);
    today.push_back(
        SecondsOf([&] { benchmark::DoNotOptimize(solver.Solve(f.w).stability.stable); }));
    counted.push_back(SecondsOf([&] {
      const auto k = AnalysedControllerBlocks(solver, f.setup.def.controllers, f.w);
      int z = EigenvalueCount(solver.Plant(f.w, solver.retained_modes()), k);
      if (z == 0) z = EigenvalueCount(solver.Plant(f.w, solver.check_modes()), k);
      benchmark::DoNotOptimize(z);
    }));
  }
  state.counters["solve_ms_median"] = 1e3 * Median(today);
  state.counters["counted_ms_median"] = 1e3 * Median(counted);
  state.counters["ratio_to_solve"] = Median(counted) / Median(today);  // <= 1: no slower
}
BENCHMARK(BM_Verdict_Isolated)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
