#include "report/run_dir.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "ambsynth/core/errors.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/study_config.h"

namespace ambsynth::rundir {

namespace fs = std::filesystem;

namespace {

const std::string kEmpty;

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw InputError(SourceMark{path, 0, 0}, message);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

double ToNumber(const std::string& s) {
  if (s.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' ? v : std::nan("");
}

double JsonDouble(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return std::nan("");
  const auto& v = j.at(key);
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  return std::nan("");
}

}  // namespace

int CsvTable::Col(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

double CsvTable::Num(size_t row, int col) const {
  if (col < 0 || row >= rows.size() || static_cast<size_t>(col) >= rows[row].size())
    return std::nan("");
  return ToNumber(rows[row][static_cast<size_t>(col)]);
}

const std::string& CsvTable::Str(size_t row, int col) const {
  if (col < 0 || row >= rows.size() || static_cast<size_t>(col) >= rows[row].size()) return kEmpty;
  return rows[row][static_cast<size_t>(col)];
}

bool Has(const std::string& dir, const std::string& name) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / name, ec);
}

CsvTable ReadCsv(const std::string& dir, const std::string& name) {
  const std::string path = (fs::path(dir) / name).string();
  std::ifstream in(path);
  if (!in) Fail(path, "cannot read the table");
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) Fail(path, "empty table (no header line)");
  t.header = SplitCsvLine(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    t.rows.push_back(SplitCsvLine(line));
    if (t.rows.back().size() != t.header.size())
      Fail(path, fmt::format("line {}: {} cells, the header has {}", t.rows.size() + 1,
                             t.rows.back().size(), t.header.size()));
  }
  return t;
}

nlohmann::json ReadJson(const std::string& dir, const std::string& name) {
  const std::string path = (fs::path(dir) / name).string();
  std::ifstream in(path);
  if (!in) Fail(path, "cannot read the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    Fail(path, fmt::format("invalid JSON: {}", e.what()));
  }
}

nlohmann::json ReadSummary(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) Fail(dir, "not a directory (expected a run directory)");
  if (!Has(dir, "summary.json"))
    Fail((fs::path(dir) / "summary.json").string(),
         "missing: not a run directory (see results/README.md)");
  nlohmann::json s = ReadJson(dir, "summary.json");
  if (!s.is_object())
    Fail((fs::path(dir) / "summary.json").string(), "not a JSON object (expected a run summary)");
  return s;
}

bool IsSweep(const std::string& dir) {
  return Has(dir, "store.sqlite") || Has(dir, "evaluations.csv");
}

namespace {

bool ReadStore(const std::string& dir, const std::string& run_id, std::vector<Evaluation>* out,
               std::vector<std::string>* variables) {
  const std::string path = (fs::path(dir) / "store.sqlite").string();
  if (!Has(dir, "store.sqlite")) return false;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return false;
  }
  sqlite3_stmt* st = nullptr;
  const char* sql =
      "SELECT eval_id, params, metrics, status, message, started, finished FROM evaluations "
      "WHERE (?1 = '' OR run_id = ?1) ORDER BY eval_id";
  bool ok = sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK;
  if (ok) sqlite3_bind_text(st, 1, run_id.c_str(), -1, SQLITE_TRANSIENT);
  const auto text = [&](int c) {
    const unsigned char* p = sqlite3_column_text(st, c);
    return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
  };
  std::vector<std::string> order;
  while (ok) {
    const int rc = sqlite3_step(st);
    if (rc == SQLITE_DONE) break;
    if (rc != SQLITE_ROW) {
      ok = false;
      break;
    }
    Evaluation e;
    e.eval_id = sqlite3_column_int(st, 0);
    try {
      // Parameter order as written (the study's variable order): parse keeping it.
      const std::string ptext = text(1);
      e.params = nlohmann::json::parse(ptext.empty() ? "{}" : ptext);
      const std::string mtext = text(2);
      e.metrics = nlohmann::json::parse(mtext.empty() ? "{}" : mtext);
      if (order.empty()) {
        const auto ordered = nlohmann::ordered_json::parse(ptext.empty() ? "{}" : ptext);
        for (const auto& [k, v] : ordered.items()) order.push_back(k);
      }
    } catch (const nlohmann::json::exception&) {
      ok = false;
      break;
    }
    e.status = text(3);
    e.message = text(4);
    e.started = text(5);
    e.finished = text(6);
    out->push_back(std::move(e));
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  if (!ok) {
    out->clear();
    return false;
  }
  *variables = order;
  return true;
}

}  // namespace

std::vector<Evaluation> ReadEvaluations(const std::string& dir,
                                        std::vector<std::string>* variables) {
  std::vector<Evaluation> evals;
  std::vector<std::string> vars;
  std::string run_id;
  if (Has(dir, "summary.json")) {
    const auto s = ReadJson(dir, "summary.json");
    if (s.contains("run_id") && s["run_id"].is_string()) run_id = s["run_id"].get<std::string>();
  }
  if (!ReadStore(dir, run_id, &evals, &vars) && Has(dir, "evaluations.csv")) {
    const CsvTable t = ReadCsv(dir, "evaluations.csv");
    const int id = t.Col("eval_id"), status = t.Col("status"), message = t.Col("message");
    if (id < 0 || status < 0)
      Fail((fs::path(dir) / "evaluations.csv").string(), "no eval_id or status column");
    std::vector<int> vcols, mcols;
    for (size_t c = static_cast<size_t>(status) + 1; c < t.header.size(); ++c) {
      const std::string& h = t.header[c];
      if (h == "message" || h == "seconds") continue;
      if (h.find('.') == std::string::npos && mcols.empty()) {
        vcols.push_back(static_cast<int>(c));
        vars.push_back(h);
      } else {
        mcols.push_back(static_cast<int>(c));
      }
    }
    for (size_t r = 0; r < t.rows.size(); ++r) {
      Evaluation e;
      e.eval_id = static_cast<int>(t.Num(r, id));
      e.status = t.Str(r, status);
      e.message = t.Str(r, message);
      for (int c : vcols) e.params[t.header[static_cast<size_t>(c)]] = JNum(t.Num(r, c));
      for (int c : mcols) {
        const double v = t.Num(r, c);
        if (!t.Str(r, c).empty())
          e.metrics[t.header[static_cast<size_t>(c)]] =
              std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
      }
      evals.push_back(std::move(e));
    }
  }
  std::sort(evals.begin(), evals.end(),
            [](const Evaluation& a, const Evaluation& b) { return a.eval_id < b.eval_id; });
  if (variables) *variables = vars;
  return evals;
}

std::optional<std::vector<Constraint>> ReadConstraints(const nlohmann::json& summary) {
  if (!summary.contains("optimize")) return std::nullopt;
  // Recorded by the run (engine/sweep.cc): the run directory alone suffices.
  if (summary["optimize"].contains("constraints") &&
      summary["optimize"]["constraints"].is_array()) {
    std::vector<Constraint> out;
    for (const auto& c : summary["optimize"]["constraints"]) {
      Constraint k;
      k.metric = c.value("metric", "");
      k.has_min = c.contains("min") && c["min"].is_number();
      k.has_max = c.contains("max") && c["max"].is_number();
      if (k.has_min) k.min = c["min"].get<double>();
      if (k.has_max) k.max = c["max"].get<double>();
      out.push_back(k);
    }
    return out;
  }
  // Older run directories: from the study file (relative to the directory the
  // run was started from).
  if (!summary.contains("study_file") || !summary["study_file"].is_string()) return std::nullopt;
  const std::string file = summary["study_file"].get<std::string>();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    const Study st = ParseStudy(LoadConfigFile(file), file);
    std::vector<Constraint> out;
    for (const auto& b : st.optimize.constraints)
      out.push_back(Constraint{b.metric, b.has_min, b.has_max, b.min, b.max});
    return out;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::vector<std::string> Violations(const std::vector<Constraint>& constraints,
                                    const nlohmann::json& metrics) {
  std::vector<std::string> out;
  for (const auto& c : constraints) {
    const double m = JsonDouble(metrics, c.metric.c_str());
    if (!std::isfinite(m)) {
      out.push_back(fmt::format("{} missing", c.metric));
      continue;
    }
    if (c.has_min && (c.min - m) / std::max(1.0, std::abs(c.min)) > 1e-6)
      out.push_back(fmt::format("{} = {:.6g} < min {:.6g}", c.metric, m, c.min));
    if (c.has_max && (m - c.max) / std::max(1.0, std::abs(c.max)) > 1e-6)
      out.push_back(fmt::format("{} = {:.6g} > max {:.6g}", c.metric, m, c.max));
  }
  return out;
}

nlohmann::json RunMetrics(const std::string& dir) { return ReadJson(dir, "metrics.json"); }

double Round(double x, int digits) {
  if (!std::isfinite(x) || x == 0.0) return x;
  return std::strtod(fmt::format("{:.{}g}", x, digits).c_str(), nullptr);
}

nlohmann::json JNum(double x) {
  return std::isfinite(x) ? nlohmann::json(Round(x)) : nlohmann::json(nullptr);
}

}  // namespace ambsynth::rundir
