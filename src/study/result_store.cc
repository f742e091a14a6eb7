#include "ambsynth/study/result_store.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <stdexcept>

namespace ambsynth {

const char* ToString(EvaluationStatus s) {
  switch (s) {
    case EvaluationStatus::kOk:
      return "ok";
    case EvaluationStatus::kFailed:
      return "failed";
  }
  return "failed";
}

std::optional<EvaluationStatus> EvaluationStatusFromString(std::string_view s) {
  if (s == "ok") return EvaluationStatus::kOk;
  if (s == "failed") return EvaluationStatus::kFailed;
  return std::nullopt;
}

namespace {

// A prepared statement, finalised however the scope is left.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) {
      const std::string m = sqlite3_errmsg(db);
      sqlite3_finalize(st_);
      throw std::runtime_error(fmt::format("result store {}: {}", path, m));
    }
  }
  ~Statement() { sqlite3_finalize(st_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int i, const std::string& s) {
    sqlite3_bind_text(st_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  void Bind(int i, int v) { sqlite3_bind_int(st_, i, v); }
  void Bind(int i, double v) { sqlite3_bind_double(st_, i, v); }
  int Step() { return sqlite3_step(st_); }
  std::string Text(int c) const {
    const unsigned char* t = sqlite3_column_text(st_, c);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  }
  int Int(int c) const { return sqlite3_column_int(st_, c); }
  double Double(int c) const { return sqlite3_column_double(st_, c); }
  const char* Error() const { return sqlite3_errmsg(db_); }

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

}  // namespace

ResultStore::ResultStore(const std::string& path, Access access) : path_(path) {
  // sqlite3_open allocates a handle even when it fails, and a damaged file
  // fails in the first statement: close the handle on every failure here (the
  // destructor does not run for a constructor that throws).
  try {
    const int flags = access == Access::kReadOnly ? SQLITE_OPEN_READONLY
                                                  : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK)
      throw std::runtime_error(
          fmt::format("cannot open the result store {}: {}", path, sqlite3_errmsg(db_)));
    // Another process (a report, a test, a resume check) may hold the database
    // for a moment: wait for it instead of failing.
    sqlite3_busy_timeout(db_, 30000);
    if (access == Access::kReadWrite) {
      Exec("PRAGMA journal_mode=WAL");
      Exec("PRAGMA synchronous=NORMAL");
      Exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)");
      Exec(
          "CREATE TABLE IF NOT EXISTS evaluations (run_id TEXT, eval_id INTEGER, params TEXT, "
          "metrics TEXT, "
          "status TEXT, message TEXT, started TEXT, finished TEXT, seconds REAL, worker INTEGER, "
          "details TEXT, PRIMARY KEY (run_id, eval_id))");
    } else {
      Statement probe(db_, "SELECT COUNT(*) FROM evaluations", path_);  // not a store: throws
      if (probe.Step() != SQLITE_ROW)
        throw std::runtime_error(fmt::format("result store {}: {}", path_, probe.Error()));
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultStore::~ResultStore() { sqlite3_close(db_); }

void ResultStore::Exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string m = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw std::runtime_error(fmt::format("result store {}: {}", path_, m));
  }
}

std::string ResultStore::Meta(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mu_);
  Statement st(db_, "SELECT value FROM meta WHERE key = ?", path_);
  st.Bind(1, key);
  return st.Step() == SQLITE_ROW ? st.Text(0) : std::string();
}

void ResultStore::SetMeta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lock(mu_);
  Statement st(db_, "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)", path_);
  st.Bind(1, key);
  st.Bind(2, value);
  if (st.Step() != SQLITE_DONE)
    throw std::runtime_error(fmt::format("result store {}: {}", path_, st.Error()));
}

std::set<int> ResultStore::Completed(const std::string& run_id) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::set<int> ids;
  Statement st(db_, "SELECT eval_id FROM evaluations WHERE run_id = ?", path_);
  st.Bind(1, run_id);
  while (st.Step() == SQLITE_ROW) ids.insert(st.Int(0));
  return ids;
}

void ResultStore::Insert(const std::string& run_id, const StoredEvaluation& r) {
  std::lock_guard<std::mutex> lock(mu_);
  Statement st(db_,
               "INSERT OR REPLACE INTO evaluations (run_id, eval_id, params, metrics, status, "
               "message, started, finished, seconds, worker, details) VALUES (?, ?, ?, ?, ?, ?, "
               "?, ?, ?, ?, ?)",
               path_);
  st.Bind(1, run_id);
  st.Bind(2, r.eval_id);
  st.Bind(3, r.params);
  st.Bind(4, r.metrics);
  st.Bind(5, std::string(ToString(r.status)));
  st.Bind(6, r.message);
  st.Bind(7, r.started);
  st.Bind(8, r.finished);
  st.Bind(9, r.seconds);
  st.Bind(10, r.worker);
  st.Bind(11, r.details);
  if (st.Step() != SQLITE_DONE)
    throw std::runtime_error(fmt::format("result store {}: {}", path_, st.Error()));
}

std::vector<StoredEvaluation> ResultStore::Rows(const std::string& run_id) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<StoredEvaluation> rows;
  Statement st(db_,
               "SELECT eval_id, params, metrics, status, message, started, finished, seconds, "
               "worker, details FROM evaluations WHERE (?1 = '' OR run_id = ?1) ORDER BY eval_id",
               path_);
  st.Bind(1, run_id);
  int rc;
  while ((rc = st.Step()) == SQLITE_ROW) {
    StoredEvaluation r;
    r.eval_id = st.Int(0);
    r.params = st.Text(1);
    r.metrics = st.Text(2);
    const std::string status = st.Text(3);
    const auto s = EvaluationStatusFromString(status);
    if (!s)
      throw std::runtime_error(
          fmt::format("result store {}: evaluation {} has status '{}' (not "
                      "ok or failed)",
                      path_, r.eval_id, status));
    r.status = *s;
    r.message = st.Text(4);
    r.started = st.Text(5);
    r.finished = st.Text(6);
    r.seconds = st.Double(7);
    r.worker = st.Int(8);
    r.details = st.Text(9);
    rows.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE)
    throw std::runtime_error(fmt::format("result store {}: {}", path_, st.Error()));
  return rows;
}

}  // namespace ambsynth
