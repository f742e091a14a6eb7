// System identification of the closed loop from simulated data, as an
// analysis module (study/analysis_module.h; the `000` seed's sec. 4):
//
//   analyses:
//     identification:
//       input: inject.left.y          # a closed-loop input (default: the first inject.*)
//       output: ctrl_in.left.y        # a closed-loop output (default: the first ctrl_in.*)
//       states: 4                     # the simulated plant: the loop reduced to this order
//       sample_rate: 2 kHz
//       samples: 4000
//       excitation: 0.1               # RMS of the white input (SI of the input)
//       noise: 0                      # RMS of white output noise (SI of the output)
//       orders: {na: 4, nb: 4, nc: 0, delay: 0}   # default: na = nb = states
//       forgetting: 1                 # RLS forgetting factor, (0, 1]
//       p0: 1e6
//       seed: 1
//       speed: 0 rpm
//
// The simulated plant: the stable closed loop at the speed from the input to
// the output (system/closed_loop.h ClosedLoopStateSpace) reduced by balanced
// truncation (control/model_reduction.h) to `states` and sampled with a
// zero-order hold (linalg/sampled.h). It is driven by seeded white noise;
// the ARMAX model (control/identification.h) is fitted sample by sample.
// When the orders are the plant's (na = nb = states, delay 0) its exact
// coefficients are known: the denominator is the characteristic polynomial
// of the sampled A, the numerator D det(zI - A) + det(zI - A + B C) -
// det(zI - A), and the relative parameter error is reported per sample.
//
// Output: identification.csv (sample, parameter_error, prediction_error),
// identification_parameters.csv (parameter, identified, true), summary.json
// `identification`, metric identification.parameter_error (the last).
#include "ambsynth/analyses/identification.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "ambsynth/control/model_reduction.h"
#include "ambsynth/linalg/dense_eigen.h"
#include "ambsynth/linalg/sampled.h"
#include "ambsynth/study/config_reader.h"
#include "ambsynth/study/study_config.h"
#include "ambsynth/system/closed_loop.h"
#include "analyses/registry.h"

namespace ambsynth {

namespace embedded {
extern const char* const kModuleJs_identification_chunks[];
extern const std::size_t kModuleJs_identification_count;
}  // namespace embedded

namespace {

constexpr double kPi = 3.14159265358979323846;
using cd = std::complex<double>;

// Monic polynomial with the eigenvalues of A as roots, z^n first.
Eigen::VectorXd CharPoly(const Eigen::MatrixXd& A) {
  const GeneralEigenResult e = GeneralEigen(A, false);
  if (e.info != 0) throw std::runtime_error("identification: dgeevx failed");
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(A.rows() + 1);
  c(0) = 1.0;
  for (long k = 0; k < e.values.size(); ++k)
    for (long j = k + 1; j >= 1; --j) c(j) -= e.values(k) * c(j - 1);
  return c.real();
}

class IdentificationModule final : public AnalysisModule {
 public:
  std::string_view name() const override { return "identification"; }
  AnalysisStage stage() const override { return AnalysisStage::kClosedLoop; }
  double TopSpeed(const AnalysisOptions& options) const override {
    return static_cast<const IdentificationOptions&>(options).speed;
  }

  std::unique_ptr<AnalysisOptions> Parse(const ConfigNode& block,
                                         const Study& study) const override {
    auto out = std::make_unique<IdentificationOptions>();
    IdentificationOptions& o = *out;
    MapReader c(block, "analyses.identification");
    o.speed = c.NonNegative("speed", dim::Frequency(), 0.0);
    std::vector<int> force_nodes, output_nodes;
    DefaultSignalNodes(study.bearings, &force_nodes, &output_nodes);
    std::vector<std::string> ins, outs;
    for (const auto& x : ClosedLoopInputs(study.bearings, force_nodes)) ins.push_back(x.name);
    for (const auto& x : ClosedLoopOutputs(study.bearings, output_nodes)) outs.push_back(x.name);
    const auto signal = [&](const char* key, const std::vector<std::string>& list,
                            const char* prefix) {
      if (c.Has(key)) {
        const std::string s = c.String(key);
        if (std::find(list.begin(), list.end(), s) == list.end()) {
          const std::string hint = ClosestMatch(s, list);
          c.Fail(key, fmt::format("no closed-loop signal of that name at the bearings{}",
                                  hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint)));
        }
        return s;
      }
      for (const auto& s : list)
        if (s.rfind(prefix, 0) == 0) return s;
      c.Fail(key, "no default signal: name one");
    };
    o.input = signal("input", ins, "inject.");
    o.output = signal("output", outs, "ctrl_in.");
    o.states = c.Int("states", 4);
    if (o.states < 1) c.Fail("states", "must be at least 1");
    o.sample_rate = c.Quantity("sample_rate", dim::Frequency()) / (2 * kPi);
    if (!(o.sample_rate > 0)) c.Fail("sample_rate", "must be positive");
    o.samples = c.Int("samples", 4000);
    if (o.samples < 10) c.Fail("samples", "must be at least 10");
    o.excitation = c.Quantity("excitation", dim::None(), 0.1);
    if (!(o.excitation > 0)) c.Fail("excitation", "must be positive");
    o.noise = c.Quantity("noise", dim::None(), 0.0);
    if (!(o.noise >= 0)) c.Fail("noise", "must not be negative");
    o.orders = {o.states, o.states, 0, 0};
    if (const ConfigNode* n = c.Node("orders")) {
      MapReader r(*n, "analyses.identification.orders");
      o.orders.na = r.Int("na", o.states);
      o.orders.nb = r.Int("nb", o.states);
      o.orders.nc = r.Int("nc", 0);
      o.orders.delay = r.Int("delay", 0);
      for (const char* k : {"na", "nb", "nc", "delay"})
        if (r.Has(k) && r.Int(k) < 0) r.Fail(k, "must not be negative");
      r.Finish();
    }
    o.forgetting = c.Quantity("forgetting", dim::None(), 1.0);
    if (!(o.forgetting > 0 && o.forgetting <= 1))
      c.Fail("forgetting", "the forgetting factor must be in (0, 1]");
    o.p0 = c.Quantity("p0", dim::None(), 1e6);
    if (!(o.p0 > 0)) c.Fail("p0", "must be positive");
    const int seed = c.Int("seed", 1);
    if (seed < 0) c.Fail("seed", "must not be negative");
    o.seed = static_cast<unsigned>(seed);
    c.Finish();
    return out;
  }

  std::unique_ptr<AnalysisOutput> Run(const AnalysisOptions& options,
                                      const AnalysisRunContext& context) const override {
    const auto& o = static_cast<const IdentificationOptions&>(options);
    auto out = std::make_unique<IdentificationOutput>();
    IdentificationOutput& r = *out;
    const StateSpace full = ClosedLoopStateSpace(*context.loop, o.speed, {o.input}, {o.output});
    ReducedModel red;
    try {
      red = BalancedTruncation(full, std::min(o.states, full.states()));
    } catch (const std::exception& e) {
      r.skipped = e.what();
      context.warnings->push_back(fmt::format("identification: {}; nothing identified", r.skipped));
      return out;
    }
    const StateSpace& g = red.system;
    const double T = 1.0 / o.sample_rate;
    const ZohDiscretization z = DiscretizeZoh(g.A, g.B, T, 0.0);
    const Eigen::MatrixXd& Phi = z.Phi;
    const Eigen::MatrixXd& Gam = z.Gamma0;
    const int n = g.states();
    ArmaxIdentifier id(o.orders, o.forgetting, o.p0);
    // The plant's exact coefficients when the orders are its own.
    if (o.orders.na == n && o.orders.nb == n && o.orders.nc == 0 && o.orders.delay == 0) {
      const Eigen::VectorXd den = CharPoly(Phi);
      const Eigen::VectorXd num = g.D(0, 0) * den + CharPoly(Phi - Gam * g.C) - den;  // z^n first
      r.truth.resize(2 * n + 1);
      r.truth.head(n) = den.tail(n);
      r.truth.tail(n + 1) = num;
    }
    for (int i = 0; i < o.orders.na; ++i) r.names.push_back(fmt::format("a_{}", i + 1));
    for (int i = 0; i <= o.orders.nb; ++i) r.names.push_back(fmt::format("b_{}", i));
    for (int i = 0; i < o.orders.nc; ++i) r.names.push_back(fmt::format("c_{}", i + 1));
    std::mt19937 rng(o.seed);
    std::normal_distribution<double> nd(0.0, 1.0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const double tn = r.truth.size() ? r.truth.norm() : 0.0;
    for (int k = 0; k < o.samples; ++k) {
      const double u = o.excitation * nd(rng);
      const double e = o.noise > 0 ? o.noise * nd(rng) : 0.0;
      const double y = (g.C * x)(0) + g.D(0, 0) * u + e;
      r.prediction_error.push_back(id.Update(u, y));
      r.parameter_error.push_back(r.truth.size() ? (id.theta() - r.truth).norm() / tn
                                                 : std::numeric_limits<double>::quiet_NaN());
      x = Phi * x + Gam * u;
    }
    r.identified = id.theta();
    r.final_error = r.parameter_error.back();
    r.ran = true;
    return out;
  }

  void AddMetrics(const AnalysisOutput& output, MetricMap* metrics) const override {
    const auto& r = static_cast<const IdentificationOutput&>(output);
    if (r.ran && std::isfinite(r.final_error))
      (*metrics)["identification.parameter_error"] = r.final_error;
  }

  std::vector<std::string> MetricNames(const AnalysisOptions&) const override {
    return {"identification.parameter_error"};
  }

  void Write(const AnalysisOutput& output, const std::string& dir,
             nlohmann::json* summary) const override {
    const auto& r = static_cast<const IdentificationOutput&>(output);
    nlohmann::json s;
    s["ran"] = r.ran;
    if (!r.skipped.empty()) s["skipped"] = r.skipped;
    if (r.ran) {
      const std::filesystem::path p(dir);
      std::ofstream f(p / "identification.csv");
      f << "sample,parameter_error,prediction_error\n";
      for (size_t k = 0; k < r.parameter_error.size(); ++k)
        f << fmt::format("{},{},{:.10g}\n", k + 1,
                         std::isfinite(r.parameter_error[k])
                             ? fmt::format("{:.10g}", r.parameter_error[k])
                             : std::string(),
                         r.prediction_error[k]);
      std::ofstream t(p / "identification_parameters.csv");
      t << "parameter,identified,true\n";
      for (size_t i = 0; i < r.names.size(); ++i)
        t << fmt::format(
            "{},{:.12g},{}\n", r.names[i], r.identified(static_cast<long>(i)),
            r.truth.size() ? fmt::format("{:.12g}", r.truth(static_cast<long>(i))) : std::string());
      s["parameters"] = r.names.size();
      if (std::isfinite(r.final_error)) s["parameter_error"] = r.final_error;
    }
    (*summary)["identification"] = s;
  }

  std::vector<ReportSection> Report(const ReportContext& context,
                                    nlohmann::json* data) const override {
    if (!context.Has("identification.csv")) return {};
    (*data)["identification"] =
        context.Columns("identification.csv", {"sample", "parameter_error"});
    const nlohmann::json& s = context.summary()["identification"];
    return {{"sec-identification", "Identification",
             fmt::format("<p class=\"note\">ARMAX model of the reduced closed loop fitted by "
                         "recursive least squares from simulated data ({} parameters; "
                         "identification_parameters.csv).{}</p>\n",
                         s.value("parameters", 0),
                         s.contains("parameter_error")
                             ? fmt::format(" Final relative parameter error {:.3g}.",
                                           s.value("parameter_error", 0.0))
                             : std::string()) +
                 context.Plot("plot-identification")}};
  }

  std::string ReportScript() const override {
    return JoinChunks(embedded::kModuleJs_identification_chunks,
                      embedded::kModuleJs_identification_count);
  }
};

}  // namespace

const AnalysisModule& IdentificationAnalysis() {
  static const IdentificationModule module;
  return module;
}

}  // namespace ambsynth
