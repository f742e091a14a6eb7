// The optimisation specification: the objective an optimisation minimises or
// maximises and the constraints that make a design feasible. One definition
// of the rules, used by the engine (which optimises with it and records it in
// summary.json `optimize`) and by the report and the comparison (which read it
// back from summary.json alone to classify stored evaluations); the study
// file is not read again.
//
// Rules:
//   objective    a metric, or a weighted sum of terms  sum_k w_k m_k / s_k;
//                NaN when a metric it needs is missing or not finite.
//   constraint   {metric, min, max}: the scaled values
//                  g_min = (min - m) / max(1, |min|),  g_max = (m - max) / max(1, |max|)
//                must be <= 0; a missing or non-finite metric counts as g = 1
//                (violated). A design is feasible when every g <= kConstraintTolerance
//                (1e-6), the tolerance the optimisers are given.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambsynth/study/config_tree.h"

namespace ambsynth {

/// Named scalar metrics of one evaluation (study/metrics.h).
using MetricMap = std::map<std::string, double>;

/// The metrics of a stored JSON object (metric -> number or null): nulls and
/// non-numbers are left out (a missing metric).
MetricMap MetricsFromJson(const nlohmann::json& metrics);

/// Tolerance of a scaled constraint value (see above).
inline constexpr double kConstraintTolerance = 1e-6;

/// A bound on a named metric: min <= metric <= max (either may be absent).
struct MetricBound {
  std::string metric;
  bool has_min = false, has_max = false;
  double min = 0.0, max = 0.0;
  SourceMark mark;

  /// The scaled value of the lower (`lower`) or upper bound (see above).
  double Value(const MetricMap& m, bool lower) const;
};

/// One term of a weighted-sum objective: weight * metric / scale.
struct ObjectiveTerm {
  std::string metric;
  double weight = 1.0;
  double scale = 1.0;
  SourceMark mark;  ///< of the metric name in the study
};

struct OptimizationGoal {
  std::string objective;             ///< metric name, or "weighted_sum" with `terms`
  SourceMark objective_mark;         ///< of the metric name in the study
  std::vector<ObjectiveTerm> terms;  ///< the weighted sum (empty: `objective` alone)
  bool maximize = false;
  std::vector<MetricBound> constraints;

  /// The objective of a design (NaN when a metric it needs is missing).
  double Objective(const MetricMap& m) const;
  /// The objective as minimised (negated when maximising).
  double Minimised(const MetricMap& m) const { return maximize ? -Objective(m) : Objective(m); }
  /// "weighted sum" or the objective's metric.
  std::string ObjectiveName() const;

  /// The violated constraints of `m` ("metric = value > max 1.2", "metric
  /// missing"), with `extra` bounds after the goal's own (a Pareto stage's
  /// epsilon); empty when feasible.
  std::vector<std::string> Violations(const MetricMap& m,
                                      const std::vector<MetricBound>& extra = {}) const;
  bool Feasible(const MetricMap& m, const std::vector<MetricBound>& extra = {}) const;

  /// {objective, direction, constraints [{metric, min, max}], terms [...]
  /// (only for a weighted sum)}: the keys of summary.json `optimize`.
  nlohmann::json ToJson() const;
  /// The goal recorded in summary.json `optimize`. Run directories written
  /// before constraints were recorded have none: `constraints_known` false.
  /// std::invalid_argument when the object is malformed.
  static OptimizationGoal FromJson(const nlohmann::json& optimize, bool* constraints_known);
};

}  // namespace ambsynth
