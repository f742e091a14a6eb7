// The result store of a sweep, optimisation or fit: `DIR/store.sqlite`, the
// one definition of its schema and the one reader and writer of it (the
// engine writes and resumes through it, the report and the tests read
// through it).
//
// Schema (SQLite, WAL journal):
//   meta(key TEXT PRIMARY KEY, value TEXT)
//     run_id, study, study_file, study_tree (the fingerprint a resume checks)
//   evaluations(run_id TEXT, eval_id INTEGER, params TEXT, metrics TEXT,
//               status TEXT, message TEXT, started TEXT, finished TEXT,
//               seconds REAL, worker INTEGER, details TEXT,
//               PRIMARY KEY (run_id, eval_id))
//     params: JSON object variable -> value, in the study's variable order;
//     metrics: JSON object metric -> number or null (study/metrics.h);
//     status: `ok` or `failed` (EvaluationStatus); message: the failure;
//     started, finished: UTC ISO 8601; seconds: wall time; worker: the
//     thread; details: JSON (per-speed stability, root-locus eigenvalues).
// Each Insert is its own transaction, so a killed run loses only the
// evaluations in flight.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;

namespace ambsynth {

/// The outcome of one evaluation, stored as text (`ok`, `failed`).
enum class EvaluationStatus { kOk, kFailed };

const char* ToString(EvaluationStatus s);
/// Parses `ok` / `failed`; nullopt for anything else.
std::optional<EvaluationStatus> EvaluationStatusFromString(std::string_view s);

/// One row of `evaluations` (the JSON columns as text, exactly as stored).
struct StoredEvaluation {
  int eval_id = 0;
  std::string params = "{}";
  std::string metrics = "{}";
  EvaluationStatus status = EvaluationStatus::kFailed;
  std::string message;
  std::string started, finished;
  double seconds = 0.0;
  int worker = 0;
  std::string details;

  bool ok() const { return status == EvaluationStatus::kOk; }
};

class ResultStore {
 public:
  enum class Access { kReadWrite, kReadOnly };

  /// Opens (read-write: creates) the store at `path`. std::runtime_error
  /// naming the file when it cannot be opened or is not a store; a damaged
  /// file fails here, not at the first insert.
  explicit ResultStore(const std::string& path, Access access = Access::kReadWrite);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// The value of a meta key ("" when absent).
  std::string Meta(const std::string& key) const;
  void SetMeta(const std::string& key, const std::string& value);

  /// The eval_ids stored for `run_id`.
  std::set<int> Completed(const std::string& run_id) const;
  /// Commits one row (thread-safe; replaces a row of the same id).
  void Insert(const std::string& run_id, const StoredEvaluation& row);
  /// The rows of `run_id` (every run id when empty), sorted by eval_id.
  /// std::runtime_error when a row's status is neither ok nor failed.
  std::vector<StoredEvaluation> Rows(const std::string& run_id) const;

 private:
  void Exec(const char* sql);

  sqlite3* db_ = nullptr;
  std::string path_;
  mutable std::mutex mu_;
};

}  // namespace ambsynth
