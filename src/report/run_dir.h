// Reading a run directory (results/README.md): CSV tables, summary.json, the
// sweep store, and the metrics of a single run under the sweep metric names.
// Private to src/report (the HTML report and the comparison).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ambsynth/study/optimization_goal.h"
#include "ambsynth/study/result_store.h"

namespace ambsynth::rundir {

/// A CSV table as text cells (quoted cells unquoted).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Column index of `name`, -1 when absent.
  int Col(const std::string& name) const;
  /// Cell as a number (NaN when empty or not a number, or the column is absent).
  double Num(size_t row, int col) const;
  const std::string& Str(size_t row, int col) const;
};

/// Whether DIR/name exists as a regular file.
bool Has(const std::string& dir, const std::string& name);
/// Reads DIR/name; InputError naming the file when it cannot be read.
CsvTable ReadCsv(const std::string& dir, const std::string& name);
/// Parses DIR/name; InputError naming the file when missing or invalid.
nlohmann::json ReadJson(const std::string& dir, const std::string& name);
/// summary.json of a run directory, checking that `dir` is one (InputError otherwise).
nlohmann::json ReadSummary(const std::string& dir);

/// Whether the run directory holds a sweep or an optimisation (store.sqlite or
/// evaluations.csv).
bool IsSweep(const std::string& dir);

/// One stored evaluation of a sweep or optimisation.
struct Evaluation {
  int eval_id = 0;
  EvaluationStatus status = EvaluationStatus::kFailed;
  std::string message;            ///< failure message
  std::string started, finished;  ///< UTC ISO 8601 (store only; empty from the CSV)
  nlohmann::json params = nlohmann::json::object();   ///< variable -> value
  nlohmann::json metrics = nlohmann::json::object();  ///< metric -> number or null
};

/// The evaluations sorted by eval_id, from store.sqlite (exact), or from
/// evaluations.csv when the store cannot be read (variables: the columns
/// between `status` and the first column whose name has a '.'). `variables`
/// gets the variable names in their order.
std::vector<Evaluation> ReadEvaluations(const std::string& dir,
                                        std::vector<std::string>* variables);

/// The optimisation goal recorded in summary.json `optimize` (objective,
/// direction, terms, constraints: study/optimization_goal.h, the rules the
/// engine optimised with); nullopt when the run is not an optimisation or the
/// record is malformed. `constraints_known` is false for run directories
/// written before the constraints were recorded: their feasibility is not
/// known from the run directory (the study file is not read again).
std::optional<OptimizationGoal> ReadGoal(const nlohmann::json& summary, bool* constraints_known);

/// The metrics of a single run directory (its metrics.json, written by the
/// run with study/metrics.h: the names sweeps and optimisations store). Each
/// value a number, or null when not finite. InputError when missing.
nlohmann::json RunMetrics(const std::string& dir);

/// A number rounded to `digits` significant digits (for compact embedded data).
double Round(double x, int digits = 6);
/// A JSON number rounded to 6 significant digits, or null when not finite.
nlohmann::json JNum(double x);

}  // namespace ambsynth::rundir
