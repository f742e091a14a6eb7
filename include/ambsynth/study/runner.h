// Runs the analyses of a study on its model (no file I/O; report/ writes).
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/analysis/stability_count.h"
#include "ambsynth/analysis/static_load.h"
#include "ambsynth/study/study_config.h"

namespace ambsynth {

/// What the counted verdicts of a run did (analyses.closed_loop.verdict: count).
struct CountStats {
  int counts = 0;       ///< root counts (speeds x levels)
  int escalated = 0;    ///< decided by the reduced eigenvalues (close calls included)
  int refined = 0;      ///< close-call roots decided on the full model
  int full_model = 0;   ///< levels the dense full model decided
  int close_calls = 0;  ///< sampled data: close calls left to the reduced model
  int ports = 0;        ///< levels counted in the port form (another actuator geometry, same plant)
  long points = 0;      ///< contour evaluations
  std::vector<std::string> reasons;  ///< the first few escalations' reasons
};

struct RunResults {
  std::shared_ptr<const RotorModel> model;
  std::vector<ModalResult> modal;  ///< one per modal speed
  CampbellResult campbell;
  std::vector<CriticalSpeed> critical_speeds;
  /// Per bearing, when the study gives model.gravity or a declared
  /// static_load (analysis/static_load.h); empty otherwise.
  std::vector<BearingStaticLoad> static_loads;
  std::vector<std::string> warnings;
  std::vector<std::string> analyses;  ///< names of the analyses run
  /// The closed-loop verdicts came from root counts (no modes, NaN damping).
  bool closed_loop_counted = false;
  CountStats counts;
  int retained_modes = 0;  ///< largest level a modal solve used (analysis/modal.h)
  int check_modes = 0;
  double max_convergence_change = 0.0;
  /// Over the modes reported unrefined only (refinement off): what the
  /// "raise numerics.modes" warning is about.
  double max_unrefined_convergence_change = 0.0;
  int unrefined_modes = 0;
  int refused_modes = 0;  ///< reduced eigenvalues that did not refine (not reported)
  double max_backward_error = 0.0;
  double seconds = 0.0;
  // Closed loop (analyses closed_loop / sensitivity).
  std::shared_ptr<const RotorModel> loop_model;  ///< the structure without bearing springs
  std::vector<double> closed_loop_speeds;
  std::vector<StabilityMetrics> stability;
  CampbellResult closed_campbell;
  int closed_loop_states = 0;  ///< largest over the speeds (full model)
  int closed_loop_reduced_states = 0;
  int closed_loop_modes = 0, closed_loop_check_modes = 0;
  double closed_loop_band_hz = 0.0;
  std::vector<ModeExclusion> closed_loop_exclusions;
  double closed_loop_convergence = 0.0;  ///< max relative change between the two levels
  double closed_loop_backward_error = 0.0;
  double sensitivity_speed = 0.0;
  std::vector<AxisResponse> sensitivity, controller_bode, loop_gain, compliance;
  HarmonicResponseResult harmonic;  ///< analysis harmonic_response
  /// API 617 peaks of the imbalance response (analysis/harmonic_response.h);
  /// empty without imbalance or when the loop is unstable at a speed.
  std::vector<Api617Peak> api617;
  std::vector<SensitivityPeak> sensitivity_peaks;  ///< refined (frequency_response.h)
  bool sensitivity_valid = true;                   ///< the loop is stable at sensitivity_speed
  std::vector<LoopMargins> margins;                ///< per axis at sensitivity_speed
  /// analysis sensitivity, peak_speeds: the peaks at each further speed.
  std::vector<std::pair<double, std::vector<SensitivityPeak>>> sensitivity_speed_peaks;
  /// The results of the analyses that are modules (study/analysis_module.h),
  /// in the order they ran.
  std::vector<ModuleResult> modules;

  /// The output of the module `name` (null when it did not run); cast to
  /// the module's own type (include/ambsynth/analyses/NAME.h).
  const AnalysisOutput* ModuleOutput(std::string_view name) const {
    for (const auto& r : modules)
      if (r.module->name() == name) return r.output.get();
    return nullptr;
  }
};

/// A cache key (AnalysisCache): typed, named fields in an unambiguous
/// encoding (each field `name=type:length:value`, numbers exactly, as 17
/// significant digits), compared whole. Each cached computation builds its key
/// in one function from exactly the inputs it takes (ModelKey, StructureKey,
/// ClosedLoopBasisKey below), and tests/engine/cache_test.cc checks that
/// changing any one of them changes the key.
class CacheKey {
 public:
  CacheKey& Add(std::string_view name, const std::string& value);
  CacheKey& Add(std::string_view name, double value);
  CacheKey& Add(std::string_view name, int value);
  /// A spring: every field of SpringSpec (name, nodes, k, c, tilt).
  CacheKey& Add(std::string_view name, const SpringSpec& spring);
  const std::string& text() const { return text_; }
  bool operator==(const CacheKey& o) const { return text_ == o.text_; }
  bool operator!=(const CacheKey& o) const { return text_ != o.text_; }

 private:
  void Field(std::string_view name, char type, const std::string& value);
  std::string text_;
};

/// The whole model with its springs (bearings as their equivalent springs):
/// the structure config, the short-element ratio, every spring.
CacheKey ModelKey(const Study& study);
/// The loop structure (the model without its bearings' springs, restricted):
/// the structure config, the short-element ratio, the bearings' names.
CacheKey StructureKey(const Study& study);
/// The closed-loop modal basis (analysis/closed_loop_modal.h
/// ComputeClosedLoopBasis): the structure, each bearing's nominal spring, the
/// basis options it reads (modes, check_modes, shift) and the band.
CacheKey ClosedLoopBasisKey(const CacheKey& structure, const std::vector<SpringSpec>& nominal,
                            const ClosedLoopModalOptions& options, double band_hz);
/// The plant the controllers close at one speed and level of modes
/// (ClosedLoopModalSolver::Plant): the basis, the speed, the level, whether
/// it is sampled data, and what the assembly reads of each bearing axis (its
/// nodes and directions, Ki, Ks, coil R and L, amplifier loop gain,
/// transconductance and delay, back-EMF, sensor gain, bandwidth and nodes,
/// eddy-current corner) and of each controller's digital implementation
/// (sample rate, computation delay, anti-alias filter).
CacheKey LoopPlantKey(const CacheKey& basis, const ClosedLoopDefinition& def, bool sampled,
                      double omega, int modes);

/// The closed loop of a study: the structure without the bearings' equivalent
/// springs, the loop definition, and the basis stiffness (structure plus each
/// bearing's nominal stiffness Ki ga Gs Kp - Ks from its controller's DC P
/// gain, or Ks when that is not positive).
struct ClosedLoopSetup {
  std::shared_ptr<const RotorModel> model;
  ClosedLoopDefinition def;
  SparseMatrixD basis_K;
  CacheKey structure_key;           ///< StructureKey(study)
  std::vector<SpringSpec> nominal;  ///< each bearing's nominal spring (basis_K's part)
};
class AnalysisCache;
ClosedLoopSetup MakeClosedLoopSetup(const Study& study, AnalysisCache* cache = nullptr);
ClosedLoopModalOptions MakeClosedLoopOptions(const Study& study);
/// The top of every speed range of the study's closed-loop analyses (rad/s).
double MaxClosedLoopSpeed(const Study& study);
/// The study states a static load: it has magnetic bearings and gives
/// model.gravity or an actuator's static_load (RunResults::static_loads).
bool HasStaticLoad(const Study& study);
/// Warnings about the closed-loop verdict of a run: unstable speeds and the
/// worst mode, an unconverged verdict, refused exclusions and unstable modes
/// that an exclusion takes out.
void ClosedLoopVerdictWarnings(const RunResults& res, std::vector<std::string>* warnings);

/// Options of the modal solver derived from a study's numerics and a band.
ModalOptions MakeModalOptions(const Study& study, double max_frequency_hz);

/// What candidates of a sweep or optimisation share (engine/sweep.cc holds one
/// per run): the loop structure (the model without its bearings' springs,
/// assembled and restricted to the free DOFs), keyed by Study::structure_key,
/// and the closed-loop modal basis, keyed by the structure, the basis
/// stiffness (each bearing's nominal stiffness Ki ga Gs Kp - Ks, so actuator,
/// amplifier and sensor gains and the controllers' P gains are part of it),
/// the modal options and the band. A candidate that changes only controller
/// parameters other than Kp and the roll-off (Kd, integrator, leads, notches,
/// low-pass above the band's corner) reuses both; one that changes Kp or the
/// actuator reuses the structure. The per-speed eigen-analysis and the
/// harmonic solves depend on the controllers and are never cached. Results
/// are bit-identical with and without the cache (tests/engine/cache_test.cc).
/// Thread-safe; least-recently-used entries beyond `capacity` are dropped.
class AnalysisCache {
 public:
  explicit AnalysisCache(size_t capacity = 4) : capacity_(capacity) {}
  struct Stats {
    int model_hits = 0, model_misses = 0;
    int structure_hits = 0, structure_misses = 0, basis_hits = 0, basis_misses = 0;
    int counter_hits = 0, counter_misses = 0;
  };
  Stats stats() const;

  struct Structure {
    std::shared_ptr<const RotorModel> model;
    SparseMatrixD M, K, C, G;
    SparseMatrixD Kc;  ///< circulatory stiffness per unit speed; empty when zero
    std::vector<int> free_index;
  };
  /// The whole model (bearings as their equivalent springs), keyed by the
  /// structure key and every spring's values.
  std::shared_ptr<const RotorModel> GetModel(const std::string& key,
                                             const std::function<RotorModel()>& make);
  std::shared_ptr<const Structure> GetStructure(const std::string& key,
                                                const std::function<Structure()>& make);
  std::shared_ptr<const ClosedLoopBasis> GetBasis(const std::string& key,
                                                  const std::function<ClosedLoopBasis()>& make);
  /// The per-speed root counters of `verdict: count` (LoopPlantKey), kept
  /// for up to kCounterCapacity speeds and levels (about 8 MB each).
  std::shared_ptr<const StabilityCounter> GetCounter(
      const std::string& key, const std::function<std::shared_ptr<const StabilityCounter>()>& make);
  /// Whether `key` was asked for before (and records it): a counter pays off
  /// from a plant's second design on, so the first is decided by eigenvalues.
  bool SeenBefore(const std::string& key);
  static constexpr size_t kCounterCapacity = 48;

 private:
  template <class T>
  struct Lru {
    std::vector<std::pair<std::string, std::shared_ptr<const T>>> entries;  // newest last
  };
  template <class T>
  std::shared_ptr<const T> Get(Lru<T>* lru, const std::string& key, const std::function<T()>& make,
                               int* hits, int* misses);
  template <class T>
  std::shared_ptr<const T> GetShared(Lru<T>* lru, const std::string& key,
                                     const std::function<std::shared_ptr<const T>()>& make,
                                     int* hits, int* misses, size_t capacity);

  size_t capacity_;
  mutable std::mutex mutex_;
  Lru<RotorModel> models_;
  Lru<Structure> structures_;
  Lru<ClosedLoopBasis> bases_;
  Lru<StabilityCounter> counters_;
  std::set<std::string> seen_;
  Stats stats_;
};

/// Runs the study's analyses; with a cache, reuses what it holds (see above).
RunResults RunAnalyses(const Study& study, AnalysisCache* cache = nullptr);

}  // namespace ambsynth
