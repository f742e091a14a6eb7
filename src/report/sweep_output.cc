#include "ambsynth/report/sweep_output.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "ambsynth/core/files.h"

namespace ambsynth {

namespace fs = std::filesystem;

std::string SweepNumber(double v) { return fmt::format("{:.17g}", v); }

namespace {

nlohmann::json ParseOr(const std::string& text, nlohmann::json fallback) {
  return text.empty() ? fallback : nlohmann::json::parse(text);
}

// Writes DIR/name through a temporary beside it and a rename.
template <typename Body>
void WriteTable(const std::string& dir, const char* name, Body body) {
  const fs::path target = fs::path(dir) / name;
  const fs::path tmp = TemporaryName(target.string(), "tmp");
  {
    std::ofstream f(tmp);
    body(f);
  }
  fs::rename(tmp, target);
}

}  // namespace

void WriteSweepTables(const std::vector<StoredEvaluation>& rows,
                      const std::vector<SweepVariable>& variables, const std::string& dir) {
  std::set<std::string> metric_names;
  std::vector<nlohmann::json> metrics, params, details;
  for (const auto& r : rows) {
    metrics.push_back(ParseOr(r.metrics, nlohmann::json::object()));
    for (const auto& [k, v] : metrics.back().items()) metric_names.insert(k);
    params.push_back(ParseOr(r.params, nlohmann::json::object()));
    details.push_back(ParseOr(r.details, nlohmann::json::object()));
  }
  WriteTable(dir, "evaluations.csv", [&](std::ofstream& f) {
    f << "eval_id,status";
    for (const auto& v : variables) f << "," << v.name;
    for (const auto& m : metric_names) f << "," << m;
    f << ",message,seconds\n";
    for (size_t i = 0; i < rows.size(); ++i) {
      f << rows[i].eval_id << "," << ToString(rows[i].status);
      for (const auto& v : variables) f << "," << SweepNumber(params[i].value(v.name, 0.0));
      for (const auto& m : metric_names) {
        f << ",";
        if (metrics[i].contains(m) && !metrics[i][m].is_null())
          f << SweepNumber(metrics[i][m].get<double>());
      }
      std::string msg = rows[i].message;
      for (char& c : msg)
        if (c == '"') c = '\'';
      f << ",\"" << msg << "\"," << SweepNumber(rows[i].seconds) << "\n";
    }
  });
  bool any_stability = false, any_eigs = false;
  for (const auto& d : details) {
    any_stability |= d.contains("stability");
    any_eigs |= d.contains("eigenvalues");
  }
  if (any_stability)
    WriteTable(dir, "stability_map.csv", [&](std::ofstream& f) {
      for (const auto& v : variables) f << v.name << ",";
      f << "speed_rpm,spectral_abscissa_per_s,min_damping_ratio,stable,close_calls\n";
      for (size_t i = 0; i < rows.size(); ++i) {
        if (!details[i].contains("stability")) continue;
        for (const auto& s : details[i]["stability"]) {
          for (const auto& v : variables) f << SweepNumber(params[i].value(v.name, 0.0)) << ",";
          // A counted verdict (analyses.closed_loop.verdict: count) has no
          // eigenvalues: its abscissa and damping cells are empty.
          const auto cell = [](const nlohmann::json& v) {
            return v.is_null() ? std::string() : SweepNumber(v.get<double>());
          };
          // close_calls: roots within damping 1e-3 of the boundary the reduced
          // model decided (sampled data); stores written before it: empty.
          f << SweepNumber(s[0].get<double>()) << "," << cell(s[1]) << "," << cell(s[2]) << ","
            << (s[3].get<int>() ? "true" : "false") << ","
            << (s.size() > 4 ? std::to_string(s[4].get<int>()) : std::string()) << "\n";
        }
      }
    });
  if (any_eigs)
    WriteTable(dir, "root_locus.csv", [&](std::ofstream& f) {
      f << "param,value,speed_rpm,real_per_s,imag_rad_per_s,mode\n";
      const std::string name = variables.front().name;
      for (size_t i = 0; i < rows.size(); ++i) {
        if (!details[i].contains("eigenvalues")) continue;
        for (const auto& e : details[i]["eigenvalues"])
          f << name << "," << SweepNumber(params[i].value(name, 0.0)) << ","
            << SweepNumber(e[0].get<double>()) << "," << SweepNumber(e[1].get<double>()) << ","
            << SweepNumber(e[2].get<double>()) << "," << e[3].get<int>() << "\n";
      }
    });
}

void WriteParetoCsv(const std::vector<ParetoPoint>& points, const std::string& metric,
                    const std::vector<SweepVariable>& variables, const std::string& dir) {
  WriteTable(dir, "pareto.csv", [&](std::ofstream& f) {
    f << "epsilon,eval_id,objective," << metric << ",dominated";
    for (const auto& v : variables) f << "," << v.name;
    f << "\n";
    for (const auto& p : points) {
      f << SweepNumber(p.epsilon) << ",";
      if (!p.row) {
        f << ",,,";
        for (size_t v = 0; v < variables.size(); ++v) f << ",";
        f << "\n";
        continue;
      }
      f << p.row->eval_id << "," << SweepNumber(p.objective) << "," << SweepNumber(p.metric) << ","
        << (p.dominated ? "true" : "false");
      const nlohmann::json params = ParseOr(p.row->params, nlohmann::json::object());
      for (const auto& v : variables) f << "," << SweepNumber(params.value(v.name, 0.0));
      f << "\n";
    }
  });
}

void WriteBestOverrides(const nlohmann::json& params, const std::vector<SweepVariable>& variables,
                        const std::string& dir) {
  WriteTable(dir, "best_overrides.txt", [&](std::ofstream& f) {
    for (const auto& v : variables)
      for (const auto& path : v.paths)
        f << path << "=" << SweepNumber(params.value(v.name, 0.0))
          << (v.dimension == dim::None() ? "" : " " + SiUnitText(v.dimension)) << "\n";
  });
}

void WriteSweepSummary(const nlohmann::json& summary, const std::string& dir) {
  WriteFileAtomically((fs::path(dir) / "summary.json").string(), summary.dump(2) + "\n");
}

}  // namespace ambsynth
