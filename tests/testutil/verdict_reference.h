// The counted verdict (analysis/stability_count.h) against the full model:
// dense dgeevx (eigenvalues only) of the assembled first-order loop, on the
// continuous delay model of studies/flywheel_rootlocus.yaml (the model a dense
// full-matrix reference exists for; measured on the flywheel it agrees with
// the full modal model to 5.5e-7). Shared by
// tests/analysis/stability_count_flywheel_test.cc (a CI-sized set) and
// tests/benchmarks/verdict_agreement.cc (the full set of the benchmark).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "ambsynth/analysis/stability_count.h"
#include "ambsynth/core/units.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"

namespace ambsynth::testing {

struct VerdictCase {
  double kp = 0.0, kd = 0.0, rpm = 0.0;
  double turns = 1.0, bias = 1.0;  ///< scale of each actuator's turns and bias current
  const char* kind = "lhs";
};

struct VerdictOutcome {
  int counted[2] = {0, 0};  ///< unstable roots at the retained and the check level
  bool counted_stable = true, certified = true;
  int full = 0;             ///< unstable eigenvalues of the full model
  int refined = 0;          ///< close-call roots decided on the full model
  bool full_eigen = false;  ///< a level was decided by the dense full model
};

class VerdictReference {
 public:
  explicit VerdictReference(const std::string& study_path, std::vector<std::string> overrides = {})
      : study_(LoadStudy(study_path, Overrides(std::move(overrides)))) {}

  /// Unstable roots of `c` counted at both levels against the study's own
  /// controllers at that speed (the sweep's path once the plant is cached,
  /// DecideCount: close calls decided on the full model, an uncertified
  /// count by eigenvalues). `certified`: no level needed the eigenvalues for
  /// another reason than a close call.
  ///
  /// A case with another actuator geometry is counted as a sweep over
  /// geometry counts it: on the port-form counters of the nominal geometry's
  /// loop (its basis) at that speed, the design's actuators from its own
  /// geometry (analysis/stability_count.h "Geometry changes").
  VerdictOutcome Counted(const VerdictCase& c) {
    if (c.turns != 1.0 || c.bias != 1.0) return CountedPorts(c);
    Loop& loop = LoopOf(c);
    const double w = RpmToRadPerSec(c.rpm);
    const auto k = AnalysedControllerBlocks(*loop.solver, Specs(loop, c), w);
    std::optional<Descriptor> full_model;
    const std::function<Descriptor()> full = [&] {
      if (!full_model) {
        ClosedLoopDefinition def = loop.setup.def;
        def.controllers = Specs(loop, c);
        full_model = ToDescriptor(AssembleClosedLoop(def, w));
      }
      return *full_model;
    };
    return BothLevels([&](int level) {
      const StabilityCounter& counter = CounterOf(loop, w, level);
      return DecideCount(&counter, counter.plant(), k, full);
    });
  }

  VerdictOutcome CountedPorts(const VerdictCase& c) {
    VerdictCase nominal = c;
    nominal.turns = nominal.bias = 1.0;
    Loop& loop = LoopOf(nominal);
    const double w = RpmToRadPerSec(c.rpm);
    ClosedLoopDefinition def = loop.setup.def;
    def.controllers = Specs(loop, c);
    def.bearings = Bearings(c);
    const auto k = AnalysedAxisDesigns(*loop.solver, def.bearings, def.controllers, w);
    std::optional<Descriptor> full_model;
    const std::function<Descriptor()> full = [&] {
      if (!full_model) full_model = ToDescriptor(AssembleClosedLoop(def, w));
      return *full_model;
    };
    return BothLevels([&](int level) {
      const StabilityCounter& counter = CounterOf(loop, w, level + 2);
      return DecideCount(&counter, counter.plant(), k, full);
    });
  }

  /// The unstable eigenvalues of the reduced loop at the retained level.
  int ReducedEigenvalueCount(const VerdictCase& c) {
    Loop& loop = LoopOf(c);
    const double w = RpmToRadPerSec(c.rpm);
    return EigenvalueCount(CounterOf(loop, w, 0).plant(),
                           AnalysedControllerBlocks(*loop.solver, Specs(loop, c), w));
  }

  /// And the full model's unstable eigenvalues.
  VerdictOutcome Check(const VerdictCase& c) {
    VerdictOutcome out = Counted(c);
    VerdictCase nominal = c;
    nominal.turns = nominal.bias = 1.0;
    Loop& loop = LoopOf(nominal);
    ClosedLoopDefinition def = loop.setup.def;
    def.controllers = Specs(loop, c);
    def.bearings = Bearings(c);
    const double w = RpmToRadPerSec(c.rpm);
    const Eigen::MatrixXd A =
        Eigen::MatrixXd(ToStateSpace(ToDescriptor(AssembleClosedLoop(def, w))).A);
    const GeneralEigenResult e = GeneralEigen(A, false);
    for (long i = 0; i < e.values.size(); ++i)
      if (e.values(i).real() > 1e-9 * std::abs(e.values(i))) ++out.full;
    return out;
  }

  /// Designs within `rel` of the stability boundary: Kp bisected (counted
  /// verdict, 1e-4 relative) between a stable and an unstable gain at
  /// random Kd and speed, then Kp (1 - rel) and (1 + rel).
  std::vector<VerdictCase> BoundaryCases(int pairs, double rel, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ukd(0.0008, 0.004), urpm(0.0, 20000.0);
    std::vector<VerdictCase> out;
    for (int tries = 0; static_cast<int>(out.size()) < 2 * pairs && tries < 20 * pairs; ++tries) {
      VerdictCase lo{8.0, ukd(rng), urpm(rng)}, hi = lo;
      hi.kp = 80.0;
      if (!Counted(lo).counted_stable || Counted(hi).counted_stable) continue;
      while (hi.kp - lo.kp > 1e-4 * hi.kp) {
        VerdictCase mid = lo;
        mid.kp = 0.5 * (lo.kp + hi.kp);
        (Counted(mid).counted_stable ? lo : hi) = mid;
      }
      for (double f : {1.0 - rel, 1.0 + rel}) {
        VerdictCase c = lo;
        c.kp = lo.kp * f;
        c.kind = "boundary";
        out.push_back(c);
      }
    }
    return out;
  }

  static std::vector<VerdictCase> LatinHypercube(int n, unsigned seed, bool geometry) {
    std::mt19937 rng(seed);
    const int dims = geometry ? 5 : 3;
    std::vector<std::vector<double>> u(dims, std::vector<double>(n));
    for (auto& col : u) {
      for (int i = 0; i < n; ++i)
        col[i] = (i + std::uniform_real_distribution<double>(0.0, 1.0)(rng)) / n;
      std::shuffle(col.begin(), col.end(), rng);
    }
    std::vector<VerdictCase> out;
    for (int i = 0; i < n; ++i) {
      VerdictCase c;
      if (geometry) {  // near the stable region, turns and bias +-15 %
        c.kp = 4.0 + 14.0 * u[0][i];
        c.kd = 0.0005 + 0.004 * u[1][i];
        c.turns = 0.85 + 0.3 * u[3][i];
        c.bias = 0.85 + 0.3 * u[4][i];
        c.kind = "geometry";
      } else {
        c.kp = 80.0 * u[0][i];
        c.kd = 0.05 * u[1][i];
      }
      c.rpm = 20000.0 * u[2][i];
      out.push_back(c);
    }
    return out;
  }

 private:
  // The outcome of a decision at the retained (0) and the check level (1).
  static VerdictOutcome BothLevels(const std::function<DecidedCount(int)>& decide) {
    VerdictOutcome out;
    for (int level = 0; level < 2; ++level) {
      const DecidedCount r = decide(level);
      out.certified &= r.reason.empty();
      out.refined += r.refined;
      out.full_eigen |= r.full_eigen;
      out.counted[level] = r.unstable;
    }
    out.counted_stable = out.counted[0] == 0 && out.counted[1] == 0;
    return out;
  }
  static std::vector<std::string> Overrides(std::vector<std::string> o) {
    o.insert(o.begin(), "numerics.sampled_data=delay_model");
    return o;
  }
  struct Loop {
    Study study;
    ClosedLoopSetup setup;
    std::unique_ptr<ClosedLoopModalSolver> solver;
    std::map<std::pair<double, int>, std::unique_ptr<StabilityCounter>> counters;
  };
  // The loop's controllers with the case's gains.
  static std::vector<ControllerSpec> Specs(const Loop& loop, const VerdictCase& c) {
    std::vector<ControllerSpec> specs = loop.setup.def.controllers;
    for (auto& s : specs) {
      s.kp = c.kp;
      s.kd = c.kd;
    }
    return specs;
  }
  // The study's bearings with the case's actuator geometry.
  std::vector<BearingSpec> Bearings(const VerdictCase& c) const {
    std::vector<BearingSpec> out = study_.bearings;
    for (auto& b : out) {
      b.actuator.turns = static_cast<int>(std::lround(b.actuator.turns * c.turns));
      b.actuator.bias_current *= c.bias;
    }
    return out;
  }
  Loop& LoopOf(const VerdictCase& c) {
    const auto key = std::make_pair(c.turns, c.bias);
    auto it = loops_.find(key);
    if (it != loops_.end()) return *it->second;
    auto loop = std::make_unique<Loop>();
    loop->study = study_;
    loop->study.bearings = Bearings(c);
    loop->setup = MakeClosedLoopSetup(loop->study);
    loop->solver = std::make_unique<ClosedLoopModalSolver>(*loop->setup.model, loop->setup.def,
                                                           loop->setup.basis_K,
                                                           MakeClosedLoopOptions(loop->study));
    if (loops_.size() > 8) loops_.clear();
    return *(loops_[key] = std::move(loop));
  }
  // Level 0 and 1: the retained and the check level; 2 and 3: the same in
  // the port form.
  StabilityCounter& CounterOf(Loop& loop, double w, int level) {
    if (loop.counters.size() > 16 && !loop.counters.count({w, level}))
      loop.counters.clear();  // about 8 MB each (port form 25 MB)
    auto& slot = loop.counters[{w, level}];
    if (!slot) {
      const int m = level % 2 == 0 ? loop.solver->retained_modes() : loop.solver->check_modes();
      StabilityCountOptions o;
      o.w_ref = 2 * 3.14159265358979323846 * loop.solver->band_hz();
      const ClosedLoopDefinition& def = loop.setup.def;
      slot = level < 2
                 ? std::make_unique<StabilityCounter>(
                       loop.solver->Plant(w, m),
                       AnalysedControllerBlocks(*loop.solver, def.controllers, w), o)
                 : std::make_unique<StabilityCounter>(
                       loop.solver->PortPlant(w, m),
                       AnalysedAxisDesigns(*loop.solver, def.bearings, def.controllers, w), o);
    }
    return *slot;
  }

  Study study_;
  std::map<std::pair<double, double>, std::unique_ptr<Loop>> loops_;
};

}  // namespace ambsynth::testing
