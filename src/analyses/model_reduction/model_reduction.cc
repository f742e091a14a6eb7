// Model reduction of the closed loop with its singular-value check, as an
// analysis module (study/analysis_module.h; the `000` seed's sec. 5.1):
//
//   analyses:
//     model_reduction:
//       states: 10                    # kept states
//       speed: 0 rpm
//       inputs: [force.n1.y, ...]     # closed-loop inputs (default: every inject.*)
//       outputs: [disp.left.y, ...]   # closed-loop outputs (default: every ctrl_in.*)
//       methods: [modal, balanced]    # default both
//       ranking: frequency            # modal: lowest modes first, or dominance
//       match_dc: false               # modal: keep the static gain
//       frequencies: GRID             # default 400 log-spaced points, 1 Hz - 4.4 kHz
//
// The full closed loop at the speed (system/closed_loop.h kStates: every
// state, controllers in the loop, a digital chain by its delay model) from the
// inputs to the outputs, as a dense state-space model, is reduced by modal
// and by balanced truncation (control/model_reduction.h). The check: the
// largest singular value of the full and of each reduced frequency response,
// and of their difference, over the grid. Only a stable loop is reduced (the
// H-infinity error and the Hankel singular values of an unstable one mean
// nothing): otherwise a warning, and no tables.
//
// Output: model_reduction.csv (freq_hz, sigma_full, then per method sigma_<m>
// and error_<m>), model_reduction_hankel.csv (index, hankel_sv),
// reduced_<method>.json (the reduced model: states, inputs, outputs, A, B, C,
// D row-major, kept eigenvalues for modal), summary.json `model_reduction`,
// metrics model_reduction.<method>_error (max sigma_max(G - G_r) over the
// grid relative to max sigma_max(G)) and model_reduction.balanced_bound (the
// bound 2 sum of the removed Hankel singular values, relative likewise).
#include "ambsynth/analyses/model_reduction.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/study/config_reader.h"
#include "ambsynth/study/study_config.h"
#include "ambsynth/system/closed_loop.h"
#include "analyses/registry.h"

namespace ambsynth {

namespace embedded {
extern const char* const kModuleJs_model_reduction_chunks[];
extern const std::size_t kModuleJs_model_reduction_count;
}  // namespace embedded

namespace {

constexpr double kPi = 3.14159265358979323846;
using cd = std::complex<double>;

nlohmann::json Matrix(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

class ModelReductionModule final : public AnalysisModule {
 public:
  std::string_view name() const override { return "model_reduction"; }
  AnalysisStage stage() const override { return AnalysisStage::kClosedLoop; }
  double TopSpeed(const AnalysisOptions& options) const override {
    return static_cast<const ModelReductionOptions&>(options).speed;
  }

  std::unique_ptr<AnalysisOptions> Parse(const ConfigNode& block,
                                         const Study& study) const override {
    auto out = std::make_unique<ModelReductionOptions>();
    ModelReductionOptions& o = *out;
    MapReader c(block, "analyses.model_reduction");
    o.states = c.Int("states", 10);
    if (o.states < 1) c.Fail("states", "must be at least 1");
    o.speed = c.NonNegative("speed", dim::Frequency(), 0.0);
    if (const ConfigNode* g = c.Node("frequencies")) {
      o.frequencies = ParseGrid(*g, "frequencies", dim::Frequency(), "analyses.model_reduction");
      if (!(o.frequencies.front() > 0)) c.Fail("frequencies", "frequencies must be positive");
    } else {
      for (int i = 0; i < 400; ++i) o.frequencies.push_back(2 * kPi * std::pow(4400.0, i / 399.0));
    }
    std::vector<int> force_nodes, output_nodes;
    DefaultSignalNodes(study.bearings, &force_nodes, &output_nodes);
    std::vector<std::string> ins, outs;
    for (const auto& x : ClosedLoopInputs(study.bearings, force_nodes)) ins.push_back(x.name);
    for (const auto& x : ClosedLoopOutputs(study.bearings, output_nodes)) outs.push_back(x.name);
    const auto names = [&](const char* key, const std::vector<std::string>& list,
                           const char* prefix) {
      std::vector<std::string> v;
      if (const ConfigNode* n = c.Node(key)) {
        for (const auto& item : RequireSeq(*n, key).items()) {
          const std::string s = ScalarString(item, key);
          if (std::find(list.begin(), list.end(), s) == list.end()) {
            const std::string hint = ClosestMatch(s, list);
            throw InputError(
                item.mark(),
                fmt::format("analyses.model_reduction: no closed-loop {} of that "
                            "name at the bearings{}",
                            key, hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)),
                key, s);
          }
          v.push_back(s);
        }
        if (v.empty()) c.Fail(key, "list at least one signal");
      } else {
        for (const auto& s : list)
          if (s.rfind(prefix, 0) == 0) v.push_back(s);
      }
      return v;
    };
    o.inputs = names("inputs", ins, "inject.");
    o.outputs = names("outputs", outs, "ctrl_in.");
    if (const ConfigNode* m = c.Node("methods")) {
      o.modal = o.balanced = false;
      for (const auto& item : RequireSeq(*m, "methods").items()) {
        const std::string s = ScalarString(item, "methods");
        if (s == "modal")
          o.modal = true;
        else if (s == "balanced")
          o.balanced = true;
        else
          throw InputError(item.mark(), "analyses.model_reduction: a method is modal or balanced",
                           "methods", s);
      }
      if (!o.modal && !o.balanced) c.Fail("methods", "list at least one method");
    }
    o.ranking = c.Choice("ranking", {"frequency", "dominance"}, "frequency") == "dominance"
                    ? ModalRanking::kDominance
                    : ModalRanking::kFrequency;
    o.match_dc = c.Bool("match_dc", false);
    c.Finish();
    return out;
  }

  std::unique_ptr<AnalysisOutput> Run(const AnalysisOptions& options,
                                      const AnalysisRunContext& context) const override {
    const auto& o = static_cast<const ModelReductionOptions&>(options);
    auto out = std::make_unique<ModelReductionOutput>();
    ModelReductionOutput& r = *out;
    const StateSpace g = ClosedLoopStateSpace(*context.loop, o.speed, o.inputs, o.outputs);
    r.full_states = g.states();
    r.inputs = o.inputs;
    r.outputs = o.outputs;
    r.frequencies = o.frequencies;
    const GeneralEigenResult e = GeneralEigen(g.A, false);
    r.stable = e.info == 0;
    for (long i = 0; r.stable && i < e.values.size(); ++i) r.stable = e.values(i).real() < 0;
    if (!r.stable) {
      r.skipped = fmt::format("the closed loop at {:.6g} rpm is not stable", o.speed * 30 / kPi);
      context.warnings->push_back("model_reduction: " + r.skipped + "; nothing reduced");
      return out;
    }
    if (o.states >= r.full_states) {
      r.skipped = fmt::format("{} states asked of a loop of {}", o.states, r.full_states);
      context.warnings->push_back("model_reduction: " + r.skipped + "; nothing reduced");
      return out;
    }
    const FrequencyResponder full(g);
    for (const double w : o.frequencies)
      r.sigma_full.push_back(Eigen::JacobiSVD<Eigen::MatrixXcd>(full(w)).singularValues()(0));
    const double peak = *std::max_element(r.sigma_full.begin(), r.sigma_full.end());
    const auto run = [&](const std::string& name, const std::function<ReducedModel()>& f) {
      ModelReductionOutput::Method m;
      m.name = name;
      try {
        m.model = f();
        m.ok = true;
      } catch (const std::exception& ex) {
        m.message = ex.what();
        context.warnings->push_back(fmt::format("model_reduction: {}: {}", name, m.message));
        r.methods.push_back(std::move(m));
        return;
      }
      m.sigma = MaxSingularValues(m.model.system, o.frequencies);
      for (const double w : o.frequencies) {
        const Eigen::MatrixXcd diff = full(w) - m.model.system.Response(cd(0, w));
        m.sigma_error.push_back(Eigen::JacobiSVD<Eigen::MatrixXcd>(diff).singularValues()(0));
      }
      m.max_error = *std::max_element(m.sigma_error.begin(), m.sigma_error.end());
      m.relative_error = peak > 0 ? m.max_error / peak : 0.0;
      r.methods.push_back(std::move(m));
    };
    if (o.modal)
      run("modal", [&] {
        ModalTruncationOptions mo;
        mo.ranking = o.ranking;
        mo.match_dc = o.match_dc;
        return ModalTruncation(g, o.states, mo);
      });
    if (o.balanced) run("balanced", [&] { return BalancedTruncation(g, o.states); });
    return out;
  }

  void AddMetrics(const AnalysisOutput& output, MetricMap* metrics) const override {
    const auto& r = static_cast<const ModelReductionOutput&>(output);
    const double peak =
        r.sigma_full.empty() ? 0.0 : *std::max_element(r.sigma_full.begin(), r.sigma_full.end());
    for (const auto& m : r.methods) {
      if (!m.ok) continue;
      (*metrics)["model_reduction." + m.name + "_error"] = m.relative_error;
      if (m.name == "balanced" && peak > 0)
        (*metrics)["model_reduction.balanced_bound"] = m.model.error_bound / peak;
    }
  }

  std::vector<std::string> MetricNames(const AnalysisOptions& options) const override {
    const auto& o = static_cast<const ModelReductionOptions&>(options);
    std::vector<std::string> v;
    if (o.modal) v.push_back("model_reduction.modal_error");
    if (o.balanced) {
      v.push_back("model_reduction.balanced_error");
      v.push_back("model_reduction.balanced_bound");
    }
    return v;
  }

  void Write(const AnalysisOutput& output, const std::string& dir,
             nlohmann::json* summary) const override {
    const auto& r = static_cast<const ModelReductionOutput&>(output);
    nlohmann::json s;
    s["full_states"] = r.full_states;
    s["stable"] = r.stable;
    s["inputs"] = r.inputs;
    s["outputs"] = r.outputs;
    if (!r.skipped.empty()) s["skipped"] = r.skipped;
    const std::filesystem::path p(dir);
    if (!r.sigma_full.empty()) {
      std::ofstream f(p / "model_reduction.csv");
      f << "freq_hz,sigma_full";
      for (const auto& m : r.methods)
        if (m.ok) f << ",sigma_" << m.name << ",error_" << m.name;
      f << "\n";
      for (size_t i = 0; i < r.frequencies.size(); ++i) {
        f << fmt::format("{:.10g},{:.10g}", r.frequencies[i] / (2 * kPi), r.sigma_full[i]);
        for (const auto& m : r.methods)
          if (m.ok) f << fmt::format(",{:.10g},{:.10g}", m.sigma[i], m.sigma_error[i]);
        f << "\n";
      }
    }
    for (const auto& m : r.methods) {
      nlohmann::json j;
      j["ok"] = m.ok;
      if (!m.ok) {
        j["message"] = m.message;
        s[m.name] = j;
        continue;
      }
      j["states"] = m.model.system.states();
      j["max_error"] = m.max_error;
      j["relative_error"] = m.relative_error;
      nlohmann::json model;
      model["states"] = m.model.system.states();
      model["inputs"] = r.inputs;
      model["outputs"] = r.outputs;
      model["A"] = Matrix(m.model.system.A);
      model["B"] = Matrix(m.model.system.B);
      model["C"] = Matrix(m.model.system.C);
      model["D"] = Matrix(m.model.system.D);
      if (m.name == "modal") {
        nlohmann::json kept = nlohmann::json::array();
        for (const cd& l : m.model.kept) {
          kept.push_back({{"real", l.real()}, {"imag", l.imag()}, {"hz", std::abs(l) / (2 * kPi)}});
        }
        model["kept_eigenvalues"] = kept;
        j["kept_eigenvalues"] = kept;
      } else {
        j["error_bound"] = m.model.error_bound;
        std::ofstream h(p / "model_reduction_hankel.csv");
        h << "index,hankel_sv\n";
        for (size_t i = 0; i < m.model.hankel.size(); ++i)
          h << fmt::format("{},{:.10g}\n", i + 1, m.model.hankel[i]);
      }
      std::ofstream(p / ("reduced_" + m.name + ".json")) << model.dump(1) << "\n";
      s[m.name] = j;
    }
    (*summary)["model_reduction"] = s;
  }

  std::vector<ReportSection> Report(const ReportContext& context,
                                    nlohmann::json* data) const override {
    if (!context.Has("model_reduction.csv")) return {};
    std::vector<std::string> cols = {"freq_hz", "sigma_full"};
    for (const char* m : {"modal", "balanced"})
      if (context.summary().contains("model_reduction") &&
          context.summary()["model_reduction"].contains(m) &&
          context.summary()["model_reduction"][m].value("ok", false)) {
        cols.push_back(std::string("sigma_") + m);
        cols.push_back(std::string("error_") + m);
      }
    (*data)["model_reduction"] = context.Columns("model_reduction.csv", cols);
    const nlohmann::json& s = context.summary()["model_reduction"];
    std::string note = fmt::format(
        "<p class=\"note\">The closed loop ({} states) from {} input(s) to {} output(s), reduced "
        "to {} states; the largest singular value of each frequency response and of the error "
        "(model_reduction.csv; the reduced models in reduced_*.json).",
        s.value("full_states", 0), s["inputs"].size(), s["outputs"].size(),
        s.contains("modal") ? s["modal"].value("states", 0) : s["balanced"].value("states", 0));
    for (const char* m : {"modal", "balanced"})
      if (s.contains(m) && s[m].value("ok", false))
        note += fmt::format(
            " {}: largest error {:.3g} of the peak{}.", m, s[m].value("relative_error", 0.0),
            s[m].contains("error_bound")
                ? fmt::format(" (bound {:.3g} absolute)", s[m].value("error_bound", 0.0))
                : "");
    note += "</p>\n";
    return {
        {"sec-model-reduction", "Model reduction", note + context.Plot("plot-model-reduction")}};
  }

  std::string ReportScript() const override {
    return JoinChunks(embedded::kModuleJs_model_reduction_chunks,
                      embedded::kModuleJs_model_reduction_count);
  }
};

}  // namespace

const AnalysisModule& ModelReductionAnalysis() {
  static const ModelReductionModule module;
  return module;
}

}  // namespace ambsynth
