#include "report/run_dir.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "ambsynth/core/errors.h"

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

// The evaluations of the store (study/result_store.h); false when there is
// none or it cannot be read (then evaluations.csv is read instead).
bool ReadStore(const std::string& dir, const std::string& run_id, std::vector<Evaluation>* out,
               std::vector<std::string>* variables) {
  if (!Has(dir, "store.sqlite")) return false;
  try {
    const ResultStore store((fs::path(dir) / "store.sqlite").string(),
                            ResultStore::Access::kReadOnly);
    std::vector<std::string> order;
    for (const StoredEvaluation& r : store.Rows(run_id)) {
      Evaluation e;
      e.eval_id = r.eval_id;
      e.params = nlohmann::json::parse(r.params.empty() ? "{}" : r.params);
      e.metrics = nlohmann::json::parse(r.metrics.empty() ? "{}" : r.metrics);
      if (order.empty()) {  // the study's variable order, as written
        const auto ordered = nlohmann::ordered_json::parse(r.params.empty() ? "{}" : r.params);
        for (const auto& [k, v] : ordered.items()) order.push_back(k);
      }
      e.status = r.status;
      e.message = r.message;
      e.started = r.started;
      e.finished = r.finished;
      out->push_back(std::move(e));
    }
    *variables = order;
    return true;
  } catch (const std::exception&) {
    out->clear();
    return false;
  }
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
      const auto st = EvaluationStatusFromString(t.Str(r, status));
      if (!st)
        Fail((fs::path(dir) / "evaluations.csv").string(),
             fmt::format("line {}: status '{}' (expected ok or failed)", r + 2, t.Str(r, status)));
      e.status = *st;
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

std::optional<OptimizationGoal> ReadGoal(const nlohmann::json& summary, bool* constraints_known) {
  *constraints_known = false;
  if (!summary.is_object() || !summary.contains("optimize")) return std::nullopt;
  try {
    return OptimizationGoal::FromJson(summary["optimize"], constraints_known);
  } catch (const std::invalid_argument&) {
    *constraints_known = false;
    return std::nullopt;
  }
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
