#include "ambsynth/report/html_report.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "ambsynth/core/errors.h"
#include "ambsynth/core/files.h"
#include "ambsynth/study/analysis_module.h"
#include "ambsynth/version.h"
#include "report/report_script.h"
#include "report/run_dir.h"

namespace ambsynth {

namespace embedded {
extern const char* const kPlotlyJs_chunks[];
extern const std::size_t kPlotlyJs_count;
}  // namespace embedded

namespace fs = std::filesystem;
using json = nlohmann::json;
using rundir::CsvTable;
using rundir::Has;
using rundir::JNum;

const std::string& PlotlyJs() {
  static const std::string js = [] {
    std::string s;
    for (std::size_t i = 0; i < embedded::kPlotlyJs_count; ++i) s += embedded::kPlotlyJs_chunks[i];
    return s;
  }();
  return js;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Arial, Helvetica, sans-serif; font-size: 14px; color: #111;
       max-width: 1180px; margin: 0 auto; padding: 12px 24px 48px; background: #fff; }
h1 { font-size: 22px; margin: 8px 0 4px; }
h2 { font-size: 18px; border-bottom: 2px solid #345; padding-bottom: 3px; margin-top: 32px; }
h3 { font-size: 15px; margin: 18px 0 6px; }
p.note, .note { color: #444; font-size: 13px; }
table { border-collapse: collapse; margin: 6px 0 12px; font-size: 13px; }
th, td { border: 1px solid #bbb; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #eef1f5; }
td.num { text-align: right; font-family: "DejaVu Sans Mono", monospace; }
td.best { background: #d9f2d9; font-weight: bold; }
td.bad, span.bad { color: #b00000; font-weight: bold; }
span.ok { color: #006400; font-weight: bold; }
nav.toc { border: 1px solid #ccc; background: #fafafa; padding: 6px 14px; display: inline-block; }
nav.toc ol { margin: 4px 0; padding-left: 20px; }
div.plot { width: 100%; height: 440px; margin: 6px 0 14px; }
div.plot.tall { height: 640px; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: 12px; }
)css";

std::string Fmt(double v) {
  if (!std::isfinite(v)) return "&ndash;";
  return fmt::format("{:.6g}", v);
}

std::string JsonText(const json& v) {
  if (v.is_null()) return "&ndash;";
  if (v.is_number()) return Fmt(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return HtmlEscape(v.get<std::string>());
  if (v.is_array()) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + JsonText(x);
    return s.empty() ? "&ndash;" : s;
  }
  return HtmlEscape(v.dump());
}

// The value at a dotted path of nested objects (a key may itself hold dots:
// the whole remaining path is tried first), or nullptr.
const json* Find(const json& j, const std::string& path) {
  if (!j.is_object()) return nullptr;
  if (auto it = j.find(path); it != j.end()) return &*it;
  const size_t dot = path.find('.');
  if (dot == std::string::npos) return nullptr;
  auto it = j.find(path.substr(0, dot));
  return it == j.end() ? nullptr : Find(*it, path.substr(dot + 1));
}

double Get(const json& j, const std::string& path) {
  const json* p = Find(j, path);
  if (!p) return std::nan("");
  if (p->is_boolean()) return p->get<bool>() ? 1.0 : 0.0;
  return p->is_number() ? p->get<double>() : std::nan("");
}

std::string Row(const std::string& key, const std::string& value_html, bool num = true) {
  return fmt::format("<tr><th>{}</th><td{}>{}</td></tr>\n", key, num ? " class=\"num\"" : "",
                     value_html);
}

// Columns of a table as JSON arrays (numbers rounded to 6 digits, text kept),
// for the rows where keep(r) holds.
json Columns(const CsvTable& t, const std::vector<std::string>& names,
             const std::function<bool(size_t)>& keep = {}) {
  json out = json::object();
  for (const auto& name : names) {
    const int c = t.Col(name);
    if (c < 0) continue;
    bool numeric = true;
    for (size_t r = 0; r < t.rows.size() && r < 50; ++r)
      if (!t.Str(r, c).empty() && !std::isfinite(t.Num(r, c)) && t.Str(r, c) != "nan" &&
          t.Str(r, c) != "inf" && t.Str(r, c) != "-inf")
        numeric = false;
    json col = json::array();
    for (size_t r = 0; r < t.rows.size(); ++r) {
      if (keep && !keep(r)) continue;
      if (numeric)
        col.push_back(JNum(t.Num(r, c)));
      else
        col.push_back(t.Str(r, c));
    }
    out[name] = col;
  }
  return out;
}

struct Section {
  std::string id, title, html;
};

// What an analysis module's report section reads (study/analysis_module.h).
class ModuleReportContext final : public ReportContext {
 public:
  ModuleReportContext(const std::string& dir, const json& summary) : dir_(dir), summary_(summary) {}
  bool Has(const std::string& file) const override { return rundir::Has(dir_, file); }
  json Columns(const std::string& file, const std::vector<std::string>& columns) const override {
    return ::ambsynth::Columns(rundir::ReadCsv(dir_, file), columns);
  }
  const json& summary() const override { return summary_; }
  std::string Plot(const std::string& id, bool tall) const override {
    return fmt::format("<div class=\"plot{}\" id=\"{}\"></div>\n", tall ? " tall" : "", id);
  }

 private:
  std::string dir_;
  const json& summary_;
};

// ---- Model summary (summary.json) --------------------------------------------

std::string ControllerChain(const json& c) {
  std::vector<std::string> parts;
  std::string pid = fmt::format("PID: Kp {}", Fmt(Get(c, "kp")));
  if (Get(c, "kd_s") != 0) pid += fmt::format(", Kd {} s", Fmt(Get(c, "kd_s")));
  if (Get(c, "kint") != 0)
    pid += fmt::format(", Kint {} (&tau;<sub>int</sub> {} s)", Fmt(Get(c, "kint")),
                       Fmt(Get(c, "tau_int_s")));
  if (Get(c, "tau_p_s") > 0 || Get(c, "tau_d_s") > 0)
    pid += fmt::format(" (roll-off &tau;<sub>p</sub> {} s, &tau;<sub>d</sub> {} s)",
                       Fmt(Get(c, "tau_p_s")), Fmt(Get(c, "tau_d_s")));
  parts.push_back(pid);
  if (c.contains("leads"))
    for (const auto& l : c["leads"])
      parts.push_back(fmt::format(
          "lead ({}zero {} Hz, pole {} Hz, gain {}{})",
          l.contains("centre_hz") ? fmt::format("centre {} Hz, ", Fmt(Get(l, "centre_hz")))
                                  : std::string(),
          Fmt(Get(l, "zero_hz")), Fmt(Get(l, "pole_hz")), Fmt(Get(l, "gain")),
          l.value("gain_as", std::string()) == "dB" ? ", given in dB" : ""));
  if (c.contains("notches"))
    for (const auto& n : c["notches"]) {
      std::string s = "notch " + HtmlEscape(n.value("name", std::string()));
      if (n.value("tracking", false))
        s += fmt::format(" (tracking {}&times;&Omega;", Fmt(Get(n, "harmonic")));
      else
        s += fmt::format(" ({} Hz", Fmt(Get(n, "centre_hz")));
      s += fmt::format(", Q {}, on {}", Fmt(Get(n, "q")), Fmt(Get(n, "on_from_rpm")));
      s += Get(n, "on_to_rpm") > 0 ? fmt::format("&ndash;{} rpm)", Fmt(Get(n, "on_to_rpm")))
                                   : std::string(" rpm and above)");
      parts.push_back(s);
    }
  if (Get(c, "lowpass_hz") > 0)
    parts.push_back(fmt::format("low-pass {} Hz (order {})", Fmt(Get(c, "lowpass_hz")),
                                Fmt(Get(c, "lowpass_order"))));
  if (Get(c, "delay_s") > 0)
    parts.push_back(fmt::format("delay {} s (Pad&eacute; order {})", Fmt(Get(c, "delay_s")),
                                Fmt(Get(c, "delay_order"))));
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : " &rarr; ") + p;
  if (c.contains("digital") && Get(c, "digital.sample_rate_hz") > 0)
    out += fmt::format(
        "<br>digital: {} Hz, every block Tustin{}; computation delay {} s{}",
        Fmt(Get(c, "digital.sample_rate_hz")),
        c["digital"].value("prewarp", true) ? " (prewarped at its corner)" : "",
        Fmt(Get(c, "digital.computation_delay_s")),
        Get(c, "digital.anti_alias_hz") > 0
            ? fmt::format("; anti-alias {} Hz (order {})", Fmt(Get(c, "digital.anti_alias_hz")),
                          Fmt(Get(c, "digital.anti_alias_order")))
            : std::string());
  return out;
}

std::string ModelSection(const json& s) {
  std::string h;
  const json& m = s["model"];
  h += "<table>\n";
  h += Row("model", JsonText(m.value("name", json())), false);
  h += Row("bodies", Fmt(m.contains("bodies") ? static_cast<double>(m["bodies"].size()) : NAN));
  h += Row("nodes", JsonText(m.value("nodes", json())));
  h += Row("DOF (4 per node)", JsonText(m.value("dof", json())));
  h += Row("free DOF", JsonText(m.value("free_dof", json())));
  if (s.contains("closed_loop")) {
    h += Row("closed-loop states", JsonText(s["closed_loop"].value("states", json())));
    h += Row("reduced (analysed) states",
             JsonText(s["closed_loop"].value("reduced_states", json())));
    h += Row("closed-loop retained modes / check",
             JsonText(s["closed_loop"].value("retained_modes", json())) + " / " +
                 JsonText(s["closed_loop"].value("check_modes", json())));
    h += Row("closed-loop max convergence change",
             JsonText(s["closed_loop"].value("max_convergence_change", json())));
  } else {
    h += Row("first-order states", JsonText(m.value("states", json())));
  }
  if (s.contains("numerics") && Get(s, "numerics.retained_modes") > 0) {
    h += Row("structural retained modes / check",
             JsonText(s["numerics"].value("retained_modes", json())) + " / " +
                 JsonText(s["numerics"].value("check_modes", json())));
    h += Row("max backward error", JsonText(s["numerics"].value("max_backward_error", json())));
  }
  if (s.contains("analyses")) h += Row("analyses", JsonText(s["analyses"]), false);
  h += "</table>\n";
  if (m.contains("bodies") && m["bodies"].is_array()) {
    h += "<h3>Bodies</h3>\n<table><tr><th>body</th><th>spinning</th><th>nodes</th>"
         "<th>mass (kg)</th></tr>\n";
    for (const auto& b : m["bodies"])
      h += fmt::format(
          "<tr><td>{}</td><td>{}</td><td class=\"num\">{}&ndash;{}</td><td class=\"num\">{}</td>"
          "</tr>\n",
          JsonText(b.value("name", json())), JsonText(b.value("spinning", json())),
          JsonText(b.value("first_node", json())), JsonText(b.value("last_node", json())),
          JsonText(b.value("mass_kg", json())));
    h += "</table>\n";
  }
  if (s.contains("bearings") && s["bearings"].is_object() && !s["bearings"].empty()) {
    const json& bs = s["bearings"];
    struct P {
      const char* label;
      const char* path;
    };
    const P props[] = {
        {"rotor node / stator node", ""},
        {"K<sub>i</sub> (N/A)", "ki_N_per_A"},
        {"K<sub>s</sub> (N/m, positive = destabilising)", "ks_N_per_m"},
        {"inductance (H)", "inductance_H"},
        {"resistance (&Omega;)", "resistance_ohm"},
        {"coil corner R/(2 pi L) (Hz)", "coil_corner_Hz"},
        {"bias flux density (T)", "bias_flux_T"},
        {"load capacity (N)", "load_capacity_N"},
        {"slew rate (N/s)", "slew_rate_N_per_s"},
        {"copper loss at bias (W)", "copper_loss_W"},
        {"current density at bias (A/mm&sup2;)", "current_density_A_per_mm2"},
        {"amplifier gain (A/V)", "amplifier.gain_A_per_V"},
        {"amplifier bandwidth (Hz)", "amplifier.bandwidth_Hz"},
        {"amplifier max voltage (V)", "amplifier.max_voltage_V"},
        {"amplifier max current (A)", "amplifier.max_current_A"},
        {"equivalent PD: Kp", "equivalent_pd.kp"},
        {"equivalent PD: Kd (s)", "equivalent_pd.kd_s"},
        {"equivalent stiffness x, y (N/m)", "equivalent_pd.k_N_per_m"},
        {"equivalent damping x, y (N s/m)", "equivalent_pd.c_N_s_per_m"},
    };
    h += "<h3>Magnetic bearings (derived actuator properties)</h3>\n<table><tr><th></th>";
    for (const auto& [name, b] : bs.items()) h += "<th>" + HtmlEscape(name) + "</th>";
    h += "</tr>\n";
    for (const auto& p : props) {
      h += fmt::format("<tr><th>{}</th>", p.label);
      for (const auto& [name, b] : bs.items()) {
        if (std::string(p.path).empty()) {
          h += "<td class=\"num\">" + JsonText(b.value("rotor_node", json())) + " / " +
               JsonText(b.value("stator_node", json())) + "</td>";
          continue;
        }
        const json* v = Find(b, p.path);
        h += "<td class=\"num\">" + (v ? JsonText(*v) : std::string("&ndash;")) + "</td>";
      }
      h += "</tr>\n";
    }
    h += "<tr><th>warnings</th>";
    for (const auto& [name, b] : bs.items()) {
      const bool any = b.contains("warnings") && b["warnings"].is_array() && !b["warnings"].empty();
      h += any ? "<td class=\"bad\">" + JsonText(b["warnings"]) + "</td>" : "<td>none</td>";
    }
    h += "</tr>\n</table>\n";
  }
  if (s.contains("controllers") && s["controllers"].is_array() && !s["controllers"].empty()) {
    h += "<h3>Controller chain per axis</h3>\n<p class=\"note\">e = &minus;(sensor voltage) "
         "&rarr; blocks in cascade &rarr; amplifier command.</p>\n"
         "<table><tr><th>bearing</th><th>axis</th><th>chain</th></tr>\n";
    for (const auto& c : s["controllers"])
      h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                       JsonText(c.value("bearing", json())), JsonText(c.value("axis", json())),
                       ControllerChain(c));
    h += "</table>\n";
  }
  if (s.contains("warnings") && s["warnings"].is_array() && !s["warnings"].empty()) {
    h += "<h3>Warnings of the run</h3>\n<ul>\n";
    for (const auto& w : s["warnings"]) h += "<li>" + JsonText(w) + "</li>\n";
    h += "</ul>\n";
  }
  return h;
}

std::string KeyResults(const json& s) {
  std::string h;
  const auto verdict = [](bool good, const std::string& text) {
    return fmt::format("<span class=\"{}\">{}</span>", good ? "ok" : "bad", text);
  };
  if (s.contains("stability")) {
    const bool stable = Get(s, "stability.stable") == 1.0;
    const json& st = s["stability"];
    std::string text;
    if (stable) {
      text = "stable at every speed (every retained mode)";
    } else {
      text = fmt::format("UNSTABLE at {} speed(s), up to {} unstable mode(s)",
                         Fmt(Get(s, "stability.unstable_speeds")),
                         Fmt(Get(s, "stability.unstable_modes_max")));
      if (st.contains("worst_mode"))
        text += fmt::format("; worst {} Hz ({}) at {} rpm", Fmt(Get(st, "worst_mode.freq_hz")),
                            HtmlEscape(st["worst_mode"].value("label", std::string())),
                            Fmt(Get(st, "worst_mode.speed_rpm")));
    }
    h += Row("closed loop", verdict(stable, text), false);
    h += Row("minimum damping ratio (-)", Fmt(Get(s, "stability.min_damping_ratio")));
    h += Row("worst spectral abscissa (1/s)", Fmt(Get(s, "stability.spectral_abscissa_max_per_s")));
    h += Row("highest stable modal frequency (Hz, lowest over speeds)",
             Fmt(Get(s, "stability.max_stable_freq_hz")));
    if (Get(s, "stability.excluded_max") > 0)
      h += Row("modes excluded as gain-stabilised (most at one speed)",
               Fmt(Get(s, "stability.excluded_max")) + " (listed under Stability)", false);
    if (st.value("verdict_converged", true) == false)
      h += Row("convergence in the modes", verdict(false, "the verdict changes with the modes"),
               false);
  }
  if (s.contains("sensitivity")) {
    if (s["sensitivity"].value("valid", true)) {
      const std::string zone = s["sensitivity"].value("zone_worst", std::string("?"));
      h += Row(
          "sensitivity peak (-) / ISO 14839-3 zone",
          Fmt(Get(s, "sensitivity.peak_max")) + " / " + verdict(zone == "A" || zone == "B", zone),
          true);
    } else {
      h += Row("sensitivity / ISO 14839-3 zone",
               verdict(false, "not applicable: the loop is unstable"), false);
    }
  }
  if (s.contains("margins") && s["margins"].value("valid", false) &&
      s["margins"].contains("axes")) {
    double pm = std::numeric_limits<double>::infinity(), dm = pm;
    for (const auto& a : s["margins"]["axes"]) {
      if (a["phase_margin_min_deg"].is_number()) pm = std::min(pm, Get(a, "phase_margin_min_deg"));
      if (a["disk_margin"].is_number()) dm = std::min(dm, Get(a, "disk_margin"));
    }
    if (std::isfinite(pm)) h += Row("smallest phase margin (deg, any gain crossing)", Fmt(pm));
    if (std::isfinite(dm)) h += Row("smallest disk margin (-)", Fmt(dm));
  }
  const bool steady =
      !s.contains("harmonic_response") || Get(s, "harmonic_response.invalid_speeds") == 0.0;
  const bool none = s.contains("harmonic_response") && Get(s, "harmonic_response.invalid_speeds") ==
                                                           Get(s, "harmonic_response.speeds");
  if (s.contains("voltage")) {
    if (none) {
      h += Row("coil voltage, current, orbit",
               verdict(false, "no steady state at any speed (the loop is unstable)"), false);
    } else {
      const double mm = Get(s, "voltage.margin_min");
      const std::string part = steady ? std::string() : " (stable speeds only)";
      h += Row("peak coil voltage (V)" + part, Fmt(Get(s, "voltage.peak_max_V")));
      h += Row("smallest voltage margin (-)" + part,
               std::isfinite(mm) ? verdict(mm > 0 && steady, Fmt(mm)) : std::string("&ndash;"));
    }
  }
  if (s.contains("displacement") && !none) {
    const std::string zone = s["displacement"].value("zone_worst", std::string("?"));
    h += Row("displacement / clearance (-) / ISO 14839-2 zone",
             Fmt(Get(s, "displacement.ratio_max")) + " / " +
                 verdict((zone == "A" || zone == "B") && steady, zone));
  }
  if (s.contains("critical_speeds") && s["critical_speeds"].is_array()) {
    std::string cs;
    for (const auto& c : s["critical_speeds"])
      cs += (cs.empty() ? "" : ", ") + fmt::format("{:.0f} rpm ({}X, {})", Get(c, "speed_rpm"),
                                                   Fmt(Get(c, "harmonic")),
                                                   HtmlEscape(c.value("whirl", std::string())));
    h += Row("critical speeds (open loop, bearings as springs)", cs.empty() ? "none in range" : cs,
             false);
  }
  return h.empty() ? h : "<table>\n" + h + "</table>\n";
}

// ---- Sweeps and optimisations ----------------------------------------------------

const char* kPrimaryPreference[] = {"stability.spectral_abscissa_max_per_s", "voltage.peak_max_V",
                                    "sensitivity.peak_max", "stability.min_damping_ratio",
                                    "modal.f1_hz"};

json SweepData(const std::string& dir, const json& s, std::string* table_html) {
  std::vector<std::string> vars;
  const auto evals = rundir::ReadEvaluations(dir, &vars);
  json d = json::object();
  d["variables"] = vars;
  const bool optimize = s.contains("optimize");
  // The objective and feasibility of an optimisation as the engine recorded
  // them (study/optimization_goal.h); for a sweep, a primary metric.
  bool constraints_known = false;
  std::optional<OptimizationGoal> goal;
  if (optimize) goal = rundir::ReadGoal(s, &constraints_known);
  if (!goal) {
    goal.emplace();
    if (optimize) {
      goal->objective = s["optimize"].value("objective", std::string());
    } else {
      std::set<std::string> names;
      for (const auto& e : evals)
        for (const auto& [k, v] : e.metrics.items()) names.insert(k);
      for (const char* p : kPrimaryPreference)
        if (names.count(p)) {
          goal->objective = p;
          break;
        }
      if (goal->objective.empty() && !names.empty()) goal->objective = *names.begin();
    }
  }
  const auto objective_of = [&](const json& m) { return goal->Objective(MetricsFromJson(m)); };
  json ids = json::array(), cls = json::array(), obj = json::array(), msg = json::array();
  json params = json::object();
  for (const auto& v : vars) params[v] = json::array();
  for (const auto& e : evals) {
    ids.push_back(e.eval_id);
    std::string c;
    if (e.status != EvaluationStatus::kOk) {
      c = "failed";
    } else if (constraints_known) {
      c = goal->Feasible(MetricsFromJson(e.metrics)) ? "feasible" : "infeasible";
    } else if (e.metrics.contains("stability.stable") &&
               e.metrics["stability.stable"].is_number()) {
      c = e.metrics["stability.stable"].get<double>() == 1.0 ? "ok, stable" : "ok, unstable";
    } else {
      c = "ok";
    }
    cls.push_back(c);
    obj.push_back(JNum(objective_of(e.metrics)));
    msg.push_back(e.message);
    for (const auto& v : vars) params[v].push_back(JNum(Get(e.params, v)));
  }
  d["eval_id"] = ids;
  d["class"] = cls;
  d["objective"] = obj;
  d["message"] = msg;
  d["params"] = params;
  d["objective_name"] = goal->objective.empty() ? std::string("objective") : goal->ObjectiveName();
  d["optimize"] = optimize;
  d["maximize"] = optimize && goal->maximize;
  if (Has(dir, "pareto.csv")) {
    const CsvTable t = rundir::ReadCsv(dir, "pareto.csv");
    json p = Columns(t, t.header);
    p["metric"] = s.contains("pareto") ? s["pareto"].value("metric", std::string())
                                       : (t.header.size() > 3 ? t.header[3] : std::string());
    d["pareto"] = p;
  }
  // Tables: run summary, and the optimum against the first evaluation.
  std::string h = "<table>\n";
  if (s.contains("sweep")) {
    const json& w = s["sweep"];
    h += Row("method", JsonText(w.value("method", json())), false);
    h += Row("evaluations (stored / planned)", JsonText(w.value("stored", json())) + " / " +
                                                   JsonText(w.value("evaluations", json())));
    h += Row("ok / failed",
             JsonText(w.value("ok", json())) + " / " + JsonText(w.value("failed", json())));
    h += Row("complete", JsonText(w.value("complete", json())), false);
  }
  if (optimize) {
    const json& o = s["optimize"];
    h += Row("algorithm", JsonText(o.value("algorithm", json())), false);
    h += Row("objective",
             JsonText(o.value("objective", json())) + " (" +
                 JsonText(o.value("direction", json())) + ")",
             false);
    h += Row("evaluations", JsonText(o.value("evaluations", json())));
    h += Row("optimiser message", JsonText(o.value("message", json())), false);
    h += Row("complete", JsonText(o.value("complete", json())), false);
    std::string cs;
    if (constraints_known) {
      for (const auto& c : goal->constraints)
        cs += (cs.empty() ? "" : "; ") + HtmlEscape(c.metric) +
              (c.has_min ? " &ge; " + Fmt(c.min) : "") + (c.has_max ? " &le; " + Fmt(c.max) : "");
      if (cs.empty()) cs = "none";
    } else {
      cs = "not recorded in summary.json (a run directory of an older version): points are "
           "coloured by status only";
    }
    h += Row("constraints", cs, false);
    if (s.contains("acceptance"))
      h += Row("acceptance",
               s["acceptance"].value("passed", false)
                   ? "<span class=\"ok\">passed</span>"
                   : "<span class=\"bad\">failed: " +
                         JsonText(s["acceptance"].value("failures", json())) + "</span>",
               false);
  }
  h += "</table>\n";
  if (optimize && s.contains("optimum") && s["optimum"].is_object() && !evals.empty()) {
    const json& opt = s["optimum"];
    const rundir::Evaluation& base = evals.front();
    h += fmt::format(
        "<h3>Optimum (evaluation {}) against the start design (evaluation {})</h3>\n"
        "<table><tr><th></th><th>start (eval {})</th><th>optimum (eval {})</th></tr>\n",
        JsonText(opt.value("eval_id", json())), base.eval_id, base.eval_id,
        JsonText(opt.value("eval_id", json())));
    for (const auto& v : vars)
      h += fmt::format(
          "<tr><th>{} (variable)</th><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
          HtmlEscape(v), Fmt(Get(base.params, v)),
          Fmt(opt.contains("parameters") ? Get(opt["parameters"], v) : NAN));
    h += fmt::format(
        "<tr><th>objective</th><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
        Fmt(objective_of(base.metrics)), JsonText(opt.value("objective", json())));
    if (opt.contains("metrics") && opt["metrics"].is_object())
      for (const auto& [k, v] : opt["metrics"].items())
        h += fmt::format("<tr><th>{}</th><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                         HtmlEscape(k), Fmt(Get(base.metrics, k)), JsonText(v));
    h += "</table>\n";
  } else if (optimize) {
    h += "<p class=\"note\">No feasible design was stored (summary.json <code>optimum</code> is "
         "null).</p>\n";
  }
  *table_html = h;
  return d;
}

// ---- Stability map: worst spectral abscissa over speeds per grid point ----------

json StabilityMap(const CsvTable& t) {
  const int sc = t.Col("speed_rpm"), ac = t.Col("spectral_abscissa_per_s"),
            zc = t.Col("min_damping_ratio"), vc = t.Col("stable");
  json d = json::object();
  if (sc <= 0) return d;
  std::vector<std::string> vars(t.header.begin(), t.header.begin() + sc);
  const int nv = std::min(2, sc);
  std::map<std::pair<double, double>, std::pair<double, double>> worst;
  std::set<double> xs, ys;
  bool counted = false;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const double x = rundir::Round(t.Num(r, 0), 10);
    const double y = nv > 1 ? rundir::Round(t.Num(r, 1), 10) : 0.0;
    double a = t.Num(r, ac);
    const double z = t.Num(r, zc);
    // A counted verdict (no eigenvalues): -1 stable, +1 unstable, so that the
    // contour at 0 still outlines the stable region.
    if (!std::isfinite(a) && vc >= 0) {
      a = t.Str(r, vc) == "true" ? -1.0 : 1.0;
      counted = true;
    }
    xs.insert(x);
    ys.insert(y);
    auto it = worst.find({x, y});
    if (it == worst.end())
      worst[{x, y}] = {a, z};
    else
      it->second = {std::max(it->second.first, a), std::min(it->second.second, z)};
  }
  d["counted"] = counted;
  d["variables"] = std::vector<std::string>(vars.begin(), vars.begin() + nv);
  d["reduced_over"] = std::vector<std::string>(vars.begin() + nv, vars.end());
  json jx = json::array(), jy = json::array();
  for (double x : xs) jx.push_back(JNum(x));
  for (double y : ys) jy.push_back(JNum(y));
  d["x"] = jx;
  d["y"] = jy;
  json za = json::array(), zz = json::array();
  for (double y : ys) {
    json ra = json::array(), rz = json::array();
    for (double x : xs) {
      auto it = worst.find({x, y});
      ra.push_back(it == worst.end() ? json(nullptr) : JNum(it->second.first));
      rz.push_back(it == worst.end() ? json(nullptr) : JNum(it->second.second));
    }
    za.push_back(ra);
    zz.push_back(rz);
  }
  d["abscissa"] = za;
  d["damping"] = zz;
  return d;
}

// ---- Provenance -------------------------------------------------------------------

std::string Provenance(const std::string& dir, const json& s) {
  std::string h = "<table>\n";
  h += Row("study", JsonText(s.value("study", json())), false);
  h += Row("study file (as given to ambsynth run)",
           "<code>" + JsonText(s.value("study_file", json())) + "</code>", false);
  std::string ov;
  if (s.contains("overrides") && s["overrides"].is_array())
    for (const auto& o : s["overrides"]) ov += "<code>--set " + JsonText(o) + "</code><br>";
  h += Row("overrides", ov.empty() ? std::string("none") : ov, false);
  h += Row("run id", JsonText(s.value("run_id", json())), false);
  if (s.contains("config_hash")) h += Row("config hash", JsonText(s["config_hash"]), false);
  h += Row("ambsynth version (run)",
           s.contains("ambsynth_version") ? JsonText(s["ambsynth_version"])
                                          : std::string("not recorded in summary.json"),
           false);
  h += Row("git revision (run)",
           s.contains("ambsynth_revision") ? JsonText(s["ambsynth_revision"])
                                           : std::string("not recorded in summary.json"),
           false);
  std::string started = s.value("started", std::string()),
              finished = s.value("finished", std::string());
  std::string source = "summary.json";
  if (started.empty() && rundir::IsSweep(dir)) {
    std::vector<std::string> vars;
    for (const auto& e : rundir::ReadEvaluations(dir, &vars)) {
      if (!e.started.empty() && (started.empty() || e.started < started)) started = e.started;
      if (!e.finished.empty() && e.finished > finished) finished = e.finished;
    }
    source = "first and last stored evaluation";
  }
  h += Row("started (UTC)",
           started.empty() ? "not recorded" : HtmlEscape(started) + " (" + source + ")", false);
  h += Row("finished (UTC)", finished.empty() ? "not recorded" : HtmlEscape(finished), false);
  if (s.contains("elapsed_s")) h += Row("analysis wall time (s)", Fmt(Get(s, "elapsed_s")));
  if (s.contains("machine") && s["machine"].is_object())
    h += Row("machine",
             JsonText(s["machine"].value("hostname", json())) + ", " +
                 JsonText(s["machine"].value("cores", json())) + " cores",
             false);
  else
    h += Row("machine", "not recorded in summary.json", false);
  h += Row("report generated by", fmt::format("ambsynth {} ({})", kVersion, kGitRevision), false);
  h += "</table>\n";
  return h;
}

}  // namespace

std::string HtmlPage(const std::string& title, const std::string& body, const std::string& data,
                     const std::string& script) {
  std::string safe_data = data;
  // Inside <script>, "</" could end the element: JSON allows "<\/" for "</".
  for (size_t p = 0; (p = safe_data.find("</", p)) != std::string::npos; p += 3)
    safe_data.replace(p, 2, "<\\/");
  std::string html;
  html.reserve(PlotlyJs().size() + safe_data.size() + body.size() + 20000);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  html += HtmlEscape(title);
  html += "</title>\n<style>";
  html += kStyle;
  html += "</style>\n</head>\n<body>\n";
  html += body;
  html += "\n<script>/* plotly.js (MIT licence, third_party/plotly/LICENSE) */\n";
  html += PlotlyJs();
  html += "\n</script>\n<script type=\"application/json\" id=\"report-data\">";
  html += safe_data;
  html += "</script>\n<script>\n";
  html += script;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

std::string BuildRunReportHtml(const std::string& dir) {
  const json s = rundir::ReadSummary(dir);
  json data = json::object();
  std::vector<Section> sections;
  const auto plot = [](const std::string& id, bool tall = false) {
    return fmt::format("<div class=\"plot{}\" id=\"{}\"></div>\n", tall ? " tall" : "", id);
  };
  const std::string study = s.value("study", std::string("run"));

  if (s.contains("model") && s["model"].is_object())
    sections.push_back({"sec-model", "Model summary", ModelSection(s)});

  if (Has(dir, "campbell.csv")) {
    const CsvTable t = rundir::ReadCsv(dir, "campbell.csv");
    data["campbell"] =
        Columns(t, {"speed_rpm", "mode", "freq_hz", "damping_ratio", "whirl", "loop", "label"});
    bool open = false, closed = false;
    const int lc = t.Col("loop");
    for (size_t r = 0; r < t.rows.size(); ++r) {
      open |= t.Str(r, lc) == "open";
      closed |= t.Str(r, lc) == "closed";
    }
    std::string h =
        "<p class=\"note\">Damped natural frequency of each tracked mode against spin speed. "
        "Marker: &#9650; forward whirl, &#9660; backward, &#9679; mixed/real; colour: damping "
        "ratio (red outline: negative, unstable). Dashed lines: n&times; running speed; a "
        "crossing of the 1&times; line is a critical speed (red &times;).</p>\n";
    if (Has(dir, "critical_speeds.csv"))
      data["critical"] = Columns(rundir::ReadCsv(dir, "critical_speeds.csv"),
                                 {"harmonic", "mode", "speed_rpm", "freq_hz", "whirl"});
    if (open) h += "<h3>Open loop (bearings as springs)</h3>\n" + plot("plot-campbell-open");
    if (closed) {
      const double band = Get(s, "stability.band_hz");
      if (std::isfinite(band) && band > 0) data["campbell_band_hz"] = band;
      h += "<h3>Closed loop</h3>\n<p class=\"note\">Every retained mode; the view opens on the " +
           Fmt(band) +
           " Hz band of the controller's poles and zeros (double-click the plot for all).</p>\n" +
           plot("plot-campbell-closed");
    }
    sections.push_back({"sec-campbell", "Campbell diagrams", h});
  }
  if (Has(dir, "stability.csv")) {
    const CsvTable t = rundir::ReadCsv(dir, "stability.csv");
    data["stability"] = Columns(t, t.header);
    std::string h =
        "<p class=\"note\">Per speed, over every retained closed-loop mode (except exclusions "
        "shown to be gain-stabilised, listed below): the largest real part (stable below 0), the "
        "smallest damping ratio, and the highest stable modal frequency (the largest frequency of "
        "a stable mode below the lowest unstable one). Red markers: unstable speeds. "
        "closed_loop_modes.csv has every mode with its loop-gain peak |L| and whether it is gain- "
        "or phase-stabilised.</p>\n";
    if (s.contains("stability") && s["stability"].contains("exclusions")) {
      for (const auto& e : s["stability"]["exclusions"]) {
        h += fmt::format(
            "<h3>Exclusion: {}</h3>\n<p class=\"note\">Modes from {} Hz{}{}; taken out only when "
            "|L| stays below {} dB around them. {} excluded, {} refused (kept in the "
            "verdict).</p>\n",
            JsonText(e.value("reason", json())), Fmt(Get(e, "above_hz")),
            e.contains("below_hz") ? " to " + Fmt(Get(e, "below_hz")) + " Hz" : std::string(),
            e.contains("label") ? ", label " + JsonText(e["label"]) : std::string(),
            Fmt(Get(e, "max_loop_gain_db")), e["excluded"].size(), e["refused"].size());
        std::string rows;
        size_t shown = 0;
        for (const char* kind : {"refused", "excluded"})
          for (const auto& m : e[kind]) {
            if (++shown > 200) break;
            rows += fmt::format(
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td "
                "class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>\n",
                kind, Fmt(Get(m, "speed_rpm")), Fmt(Get(m, "freq_hz")),
                Fmt(Get(m, "damping_ratio")), Fmt(Get(m, "loop_gain_peak_db")),
                HtmlEscape(m.value("label", std::string())),
                m.value("unstable", false) ? "<span class=\"bad\">unstable</span>" : "stable");
          }
        if (!rows.empty())
          h += "<table><tr><th></th><th>rpm</th><th>Hz</th><th>damping ratio</th><th>|L| peak "
               "(dB)</th><th>label</th><th></th></tr>\n" +
               rows + "</table>\n";
      }
    }
    sections.push_back(
        {"sec-stability", "Stability against speed", h + plot("plot-stability", true)});
  }
  if (Has(dir, "root_locus.csv")) {
    const CsvTable t = rundir::ReadCsv(dir, "root_locus.csv");
    data["root_locus"] = Columns(t, t.header);
    sections.push_back(
        {"sec-root-locus", "Root locus",
         "<p class=\"note\">In-band closed-loop eigenvalues of every candidate, coloured by the "
         "swept parameter; right of the dashed line is unstable.</p>\n" +
             plot("plot-root-locus")});
  }
  if (Has(dir, "stability_map.csv")) {
    data["stability_map"] = StabilityMap(rundir::ReadCsv(dir, "stability_map.csv"));
    sections.push_back(
        {"sec-stability-map", "Stability map",
         "<p class=\"note\">Worst spectral abscissa over all speeds per candidate (colour, 1/s; "
         "blue stable, red unstable; counted verdicts, which have no eigenvalues: -1 stable at "
         "every speed, +1 not); the black contour at 0 outlines the stable region.</p>\n" +
             plot("plot-stability-map")});
  }
  if (Has(dir, "bode_controller.csv")) {
    data["bode"] = Columns(rundir::ReadCsv(dir, "bode_controller.csv"),
                           {"bearing", "axis", "freq_hz", "magnitude", "phase_deg"});
    sections.push_back(
        {"sec-controller", "Controller frequency response",
         fmt::format("<p class=\"note\">Controller chain u/e per axis (V/V) at {} rpm, with that "
                     "speed's notch schedule.</p>\n",
                     Fmt(Get(s, "sensitivity.speed_rpm"))) +
             plot("plot-bode-controller", true)});
  }
  if (Has(dir, "sensitivity.csv")) {
    data["sensitivity"] = Columns(rundir::ReadCsv(dir, "sensitivity.csv"),
                                  {"bearing", "axis", "freq_hz", "magnitude", "phase_deg"});
    std::string peaks;
    if (Has(dir, "sensitivity_peaks.csv")) {
      const CsvTable t = rundir::ReadCsv(dir, "sensitivity_peaks.csv");
      peaks =
          "<table><tr><th>bearing</th><th>axis</th><th>peak (-)</th><th>peak (dB)</th>"
          "<th>at (Hz)</th><th>zone</th></tr>\n";
      for (size_t r = 0; r < t.rows.size(); ++r)
        peaks += fmt::format(
            "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
            "<td class=\"num\">{}</td><td>{}</td></tr>\n",
            HtmlEscape(t.Str(r, t.Col("bearing"))), HtmlEscape(t.Str(r, t.Col("axis"))),
            Fmt(t.Num(r, t.Col("peak"))), Fmt(t.Num(r, t.Col("peak_db"))),
            Fmt(t.Num(r, t.Col("freq_hz"))), HtmlEscape(t.Str(r, t.Col("zone"))));
      peaks += "</table>\n";
    }
    const bool valid = !s.contains("sensitivity") || s["sensitivity"].value("valid", true);
    if (!valid)
      peaks = "<p class=\"bad\">Not applicable: the loop is unstable at " +
              JsonText(s["sensitivity"].value("not_applicable_at_rpm", json())) +
              " rpm. The curves are drawn for diagnosis only; ISO 14839-3 zones and margins "
              "need a stable loop.</p>\n" +
              peaks;
    if (valid && s.contains("margins") && s["margins"].contains("axes")) {
      peaks +=
          "<h3>Margins per axis</h3>\n<p class=\"note\">Other loops closed (margins.csv): the "
          "smallest phase margin over the gain crossings, the gain margin nearest 0 dB over the "
          "phase crossings (negative: a gain loss the loop around the negative stiffness "
          "tolerates), and the balanced disk margin with the gain and phase variations it "
          "guarantees together.</p>\n<table><tr><th>bearing</th><th>axis</th><th>phase margin "
          "(deg)</th><th>gain margin (dB)</th><th>disk margin (-)</th><th>disk gain (&plusmn; "
          "dB)</th><th>disk phase (&plusmn; deg)</th></tr>\n";
      for (const auto& a : s["margins"]["axes"])
        peaks += fmt::format(
            "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td "
            "class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
            JsonText(a.value("bearing", json())), JsonText(a.value("axis", json())),
            Fmt(Get(a, "phase_margin_min_deg")), Fmt(Get(a, "gain_margin_min_db")),
            Fmt(Get(a, "disk_margin")), Fmt(Get(a, "disk_gain_margin_db")),
            Fmt(Get(a, "disk_phase_margin_deg")));
      peaks += "</table>\n";
    }
    sections.push_back(
        {"sec-sensitivity", "Sensitivity (ISO 14839-3)",
         fmt::format("<p class=\"note\">|S| = |1/(1+L)| at the controller input of each axis "
                     "with the other loops closed, at {} rpm; peaks refined on the full model. "
                     "Zones: A below 3 (9.5 dB), B below 4 (12 dB), C below 5 (14 dB), D "
                     "above.</p>\n",
                     Fmt(Get(s, "sensitivity.speed_rpm"))) +
             plot("plot-sensitivity") + peaks});
  }
  if (Has(dir, "loop_gain.csv")) {
    data["loop_gain"] = Columns(rundir::ReadCsv(dir, "loop_gain.csv"),
                                {"bearing", "axis", "freq_hz", "magnitude", "phase_deg"});
    sections.push_back(
        {"sec-loop-gain", "Loop gain and Nyquist",
         fmt::format("<p class=\"note\">Loop gain L = 1/S - 1 of each axis with the other "
                     "loops closed, at {} rpm (loop_gain.csv): Bode, and the Nyquist curve "
                     "against the critical point -1 and the unit circle (the margins table "
                     "above reads off both).</p>\n",
                     Fmt(Get(s, "sensitivity.speed_rpm"))) +
             plot("plot-loop-gain") + plot("plot-nyquist")});
  }
  if (Has(dir, "compliance.csv")) {
    data["compliance"] = Columns(rundir::ReadCsv(dir, "compliance.csv"),
                                 {"bearing", "axis", "freq_hz", "magnitude", "phase_deg"});
    sections.push_back(
        {"sec-compliance", "Compliance",
         fmt::format("<p class=\"note\">Displacement per force at each bearing axis (m/N, "
                     "compliance.csv), closed loop at {} rpm: the dynamic stiffness the "
                     "bearing offers, its resonances the modes the loads excite.</p>\n",
                     Fmt(Get(s, "sensitivity.speed_rpm"))) +
             plot("plot-compliance")});
  }
  if (Has(dir, "waterfall.csv")) {
    data["waterfall"] =
        Columns(rundir::ReadCsv(dir, "waterfall.csv"),
                {"speed_rpm", "bearing", "axis", "harmonic", "freq_hz", "coil_voltage_V"});
    sections.push_back(
        {"sec-waterfall", "Coil-voltage waterfall",
         "<p class=\"note\">Stacked spectra: the control-coil voltage amplitude of every harmonic "
         "(imbalance and runout added) drawn as a stem above the baseline of its speed; the "
         "stem scale is in the title, the exact value in the hover. Choose the bearing axis with "
         "the buttons.</p>\n" +
             plot("plot-waterfall", true)});
  }
  if (Has(dir, "voltage_margin.csv")) {
    data["voltage"] = Columns(
        rundir::ReadCsv(dir, "voltage_margin.csv"),
        {"speed_rpm", "bearing", "axis", "peak_voltage_V", "limit_V", "margin", "worst_harmonic"});
    std::string h =
        "<p class=\"note\">Worst-case peak coil voltage (sum of harmonic amplitudes) against "
        "speed; dashed: the amplifier's maximum voltage.</p>\n" +
        plot("plot-voltage-margin");
    if (Has(dir, "current_margin.csv")) {
      data["current"] = Columns(rundir::ReadCsv(dir, "current_margin.csv"),
                                {"speed_rpm", "bearing", "axis", "peak_current_A", "limit_A"});
      h += "<p class=\"note\">Bias plus worst-case control current; dashed: the current "
           "limit.</p>\n" +
           plot("plot-current-margin");
    }
    sections.push_back({"sec-voltage", "Voltage and current margins", h});
  }
  if (Has(dir, "displacement_margin.csv")) {
    data["displacement"] =
        Columns(rundir::ReadCsv(dir, "displacement_margin.csv"),
                {"speed_rpm", "location", "peak_um", "clearance_um", "ratio", "zone"});
    sections.push_back(
        {"sec-displacement", "Displacement against clearance (ISO 14839-2)",
         "<p class=\"note\">Worst-case orbit over the catcher clearance at each bearing "
         "(rotor minus stator) and rotor node; shaded: the default ISO 14839-2 zone limits "
         "0.3 / 0.4 / 0.5 (the zone column of the table, as configured, is in the hover).</p>\n" +
             plot("plot-displacement")});
  }
  if (Has(dir, "modes.csv")) {
    std::string h;
    {
      const CsvTable t = rundir::ReadCsv(dir, "modes.csv");
      h += "<h3>Modes at the first modal speed</h3>\n<table><tr><th>mode</th><th>speed (rpm)"
           "</th><th>frequency (Hz)</th><th>damping ratio (-)</th><th>whirl</th></tr>\n";
      const std::string first = t.rows.empty() ? "" : t.Str(0, t.Col("speed_rpm"));
      for (size_t r = 0; r < t.rows.size() && r < 12; ++r) {
        if (t.Str(r, t.Col("speed_rpm")) != first) break;
        h += fmt::format(
            "<tr><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
            "<td class=\"num\">{}</td><td>{}</td></tr>\n",
            HtmlEscape(t.Str(r, t.Col("mode"))), Fmt(t.Num(r, t.Col("speed_rpm"))),
            Fmt(t.Num(r, t.Col("freq_hz"))), Fmt(t.Num(r, t.Col("damping_ratio"))),
            HtmlEscape(t.Str(r, t.Col("whirl"))));
      }
      h += "</table>\n";
      if (Has(dir, "mode_shapes.csv")) {
        // Decimated: the first modal speed, the first six modes.
        const CsvTable ms = rundir::ReadCsv(dir, "mode_shapes.csv");
        const int sc = ms.Col("speed_rpm"), mc = ms.Col("mode");
        const std::string s0 = ms.rows.empty() ? "" : ms.Str(0, sc);
        data["shapes"] =
            Columns(ms, {"mode", "node", "body", "z_m", "x_re", "y_re"},
                    [&](size_t r) { return ms.Str(r, sc) == s0 && ms.Num(r, mc) <= 6; });
        json freqs = json::object();
        for (size_t r = 0; r < t.rows.size(); ++r)
          if (t.Str(r, t.Col("speed_rpm")) == first)
            freqs[t.Str(r, t.Col("mode"))] = JNum(t.Num(r, t.Col("freq_hz")));
        data["shape_freqs"] = freqs;
        h += "<p class=\"note\">Mode shapes (real parts of x and y, scaled so the largest "
             "translation is 1) along the shaft axis, per body.</p>\n" +
             plot("plot-mode-shapes");
      }
    }
    sections.push_back({"sec-modal", "Modes", h});
  }
  {  // The analysis modules' sections (study/analysis_module.h), in registry order.
    const ModuleReportContext context(dir, s);
    for (const AnalysisModule* m : AnalysisModules())
      for (auto& sec : m->Report(context, &data))
        sections.push_back({std::move(sec.id), std::move(sec.title), std::move(sec.html)});
  }
  if (rundir::IsSweep(dir)) {
    std::string tables;
    data["sweep"] = SweepData(dir, s, &tables);
    std::string h = tables;
    h += "<p class=\"note\">History: " +
         HtmlEscape(data["sweep"]["objective_name"].get<std::string>()) +
         " per evaluation, coloured by feasibility or status.</p>\n" + plot("plot-history");
    if (!data["sweep"]["variables"].empty())
      h += "<p class=\"note\">Candidates in the space of the design variables.</p>\n" +
           plot("plot-candidates");
    if (data["sweep"].contains("pareto"))
      h += "<p class=\"note\">Pareto front (epsilon-constraint): the best feasible objective per "
           "bound on the Pareto metric; hollow markers are dominated.</p>\n" +
           plot("plot-pareto");
    if (s.contains("fit") && s["fit"].contains("parameters")) {
      // Model updating: the fitted parameters and each datum against the model.
      const json& f = s["fit"];
      std::string t = "<table>\n";
      for (const auto& [name, value] : f["parameters"].items())
        t += Row(HtmlEscape(name), Fmt(value.is_number() ? value.get<double>() : std::nan("")));
      t += Row("cost", Fmt(Get(f, "cost")));
      t += Row("converged", f.value("converged", false) ? "yes" : "no", false);
      t += "</table>\n<table>\n<tr><th>metric</th><th>measured</th><th>model</th><th>residual "
           "(model - measured) / scale</th></tr>\n";
      for (const auto& r : f["residuals"])
        t += fmt::format(
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td "
            "class=\"num\">{}</td></tr>\n",
            HtmlEscape(r.value("metric", "")), Fmt(Get(r, "measured")), Fmt(Get(r, "model")),
            Fmt(Get(r, "residual")));
      t += "</table>\n";
      h = "<p class=\"note\">Least-squares fit (Ceres) of the model to the data file " +
          HtmlEscape(f.value("data_file", "")) + ": " + HtmlEscape(f.value("message", "")) +
          "</p>\n" + t + h;
    }
    sections.push_back({"sec-sweep",
                        s.contains("optimize") ? "Optimisation"
                        : s.contains("fit")    ? "Fit (model updating)"
                                               : "Sweep",
                        h});
  }
  sections.push_back({"sec-provenance", "Provenance", Provenance(dir, s)});

  std::string body = "<h1>ambsynth run report: " + HtmlEscape(study) + "</h1>\n";
  if (s.contains("description") && s["description"].is_string() &&
      !s["description"].get<std::string>().empty())
    body += "<p>" + HtmlEscape(s["description"].get<std::string>()) + "</p>\n";
  body += "<p class=\"note\">Run " + JsonText(s.value("run_id", json())) +
          ". Tables and columns: results/README.md. Every figure is interactive (zoom, hover, "
          "legend clicks).</p>\n";
  const std::string key = KeyResults(s);
  if (!key.empty()) body += "<h3 id=\"key-results\">Key results</h3>\n" + key;
  body += "<nav class=\"toc\"><b>Contents</b><ol>\n";
  for (const auto& sec : sections)
    body += fmt::format("<li><a href=\"#{}\">{}</a></li>\n", sec.id, sec.title);
  body += "</ol></nav>\n";
  for (const auto& sec : sections)
    body += fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n{}</section>\n", sec.id, sec.title,
                        sec.html);
  return HtmlPage("ambsynth report: " + study, body, data.dump(), ReportScript());
}

void WriteRunReportFile(const std::string& run_dir, const std::string& out_path) {
  const std::string html = BuildRunReportHtml(run_dir);
  const fs::path out = out_path.empty() ? fs::path(run_dir) / "report.html" : fs::path(out_path);
  WriteFileAtomically(out.string(), html);  // unique temporary, removed on failure
}

bool WriteRunReport(const std::string& run_dir) noexcept {
  try {
    WriteRunReportFile(run_dir);
    return true;
  } catch (const std::exception& e) {
    try {
      spdlog::warn("report.html not written (the tables are complete): {}", e.what());
    } catch (...) {
    }
    return false;
  }
}

}  // namespace ambsynth
