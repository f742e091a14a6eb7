#include "ambsynth/study/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "ambsynth/core/errors.h"
#include "ambsynth/core/smooth_max.h"
#include "ambsynth/core/units.h"
#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"
#include "ambsynth/system/closed_loop.h"

namespace ambsynth {

std::map<std::string, double> Metrics(const Study& study, const RunResults& res) {
  std::map<std::string, double> m;
  if (!res.stability.empty()) {
    const StabilityOverSpeed v = SummariseStability(res.closed_loop_speeds, res.stability);
    m["stability.stable"] = v.stable ? 1.0 : 0.0;
    m["stability.min_damping_ratio"] = v.min_damping_ratio;
    m["stability.spectral_abscissa_max_per_s"] = v.spectral_abscissa_max;
    m["stability.max_stable_freq_hz"] = v.max_stable_freq_hz;
    m["stability.unstable_modes_max"] = v.unstable_modes_max;
    m["stability.unstable_speeds"] = v.unstable_speeds;
    m["closed_loop.states"] = res.closed_loop_states;
    // Kreisselmeier-Steinhauser smooth aggregates over the modes in the verdict
    // (every retained mode not excluded) at every speed (the closed-loop Campbell points), for
    // gradient-based optimisers (Ipopt): KS_min(z) = -(1/rho) ln sum exp(-rho z_i), computed
    // shifted by the true extreme. It lies below the true minimum by at most
    // ln(N)/rho (N modes): rho = 1000 on damping ratios (N ~ 1000 gives at most
    // 0.007 below) and rho = 1 s on real parts (at most 7 1/s above the
    // spectral abscissa).
    std::vector<double> z, sigma;
    for (const auto& p : res.closed_campbell.points)
      for (const auto& md : p.modes) {
        if (md.excluded) continue;
        z.push_back(md.damping_ratio);
        sigma.push_back(md.lambda.real());
      }
    if (!z.empty()) {
      std::vector<double> neg(z.size());
      for (size_t i = 0; i < z.size(); ++i) neg[i] = -z[i];
      m["stability.ks_min_damping_ratio"] = -KsMax(neg, kKsRhoDamping);
      m["stability.ks_abscissa_per_s"] = KsMax(sigma, kKsRhoAbscissa);
    }
  }
  if (!res.sensitivity_peaks.empty()) {
    const SensitivitySummary ss = SummariseSensitivity(res.sensitivity_speed, res.sensitivity_peaks,
                                                       res.sensitivity_speed_peaks);
    // ISO 14839-3 applies to a stable loop only: absent otherwise.
    if (ss.valid) m["sensitivity.peak_max"] = ss.peak_max;
  }
  if (!res.harmonic.voltage.empty()) {
    const HarmonicSummary h =
        SummariseHarmonic(res.harmonic, study.harmonic_response.options.speeds);
    m["harmonic.invalid_speeds"] = h.invalid_speeds;
    // Steady-state results exist only where the loop is stable: the worst
    // cases over the range are absent when any speed has none.
    if (h.complete()) {
      m["voltage.peak_max_V"] = h.voltage_peak_max;
      if (std::isfinite(h.voltage_margin_min)) m["voltage.margin_min"] = h.voltage_margin_min;
      m["displacement.ratio_max"] = h.displacement_ratio_max;
      m["current.peak_max_A"] = h.current_peak_max;
      if (std::isfinite(h.current_margin_min)) m["current.margin_min"] = h.current_margin_min;
      m["force.demand_ratio_max"] = h.force_demand_ratio_max;
    }
  }
  if (!res.harmonic.voltage.empty()) {
    // At the top speed: the worst axis's peak coil voltage and its largest harmonic.
    double top = 0.0;
    for (const auto& v : res.harmonic.voltage) top = std::max(top, v.speed);
    double vtop = -1.0;
    int htop = 0;
    bool valid = true;
    for (const auto& v : res.harmonic.voltage)
      if (v.speed == top) {
        valid = valid && v.valid;
        if (v.peak > vtop) {
          vtop = v.peak;
          htop = v.worst_harmonic;
        }
      }
    if (valid && vtop >= 0) {
      m["voltage.top_speed_peak_V"] = vtop;
      m["voltage.top_speed_dominant_harmonic"] = htop;
    }
  }
  if (!study.controllers.empty()) {
    // The first axis's controller as the loop sees it (digital: with its hold
    // and delay) at the top speed: its largest gain from 10 Hz to 10 kHz (or
    // the Nyquist frequency) relative to its gain at 10 Hz (the stiffness band,
    // above the integrator's corner), and where.
    const ControllerSpec& c = study.controllers.front();
    const double omega = MaxClosedLoopSpeed(study);
    const double fmax = c.digital.enabled() ? std::min(1e4, 0.5 * c.digital.sample_rate_hz) : 1e4;
    std::vector<double> f{10.0}, w{2 * kPi * 10.0};  // the reference, then the grid
    for (int i = 0; i <= 600; ++i) {
      f.push_back(10.0 * std::pow(fmax / 10.0, i / 600.0));
      w.push_back(2 * kPi * f.back());
    }
    const std::vector<std::complex<double>> k =
        AxisControllerResponses(c, AmplifierSpec{}, omega, w);
    const double ref = std::abs(k[0]);
    double best = 0.0, at = 0.0;
    for (size_t i = 1; i < k.size(); ++i) {
      const double g = std::abs(k[i]);
      if (g > best) {
        best = g;
        at = f[i];
      }
    }
    if (ref > 0) m["controller.gain_peak_ratio"] = best / ref;
    m["controller.gain_peak_hz"] = at;
  }
  if (!study.bearings.empty()) {
    double cap = std::numeric_limits<double>::infinity(), loss = 0, flux = 0, fsat = 0;
    bool has_sat = false;
    for (const auto& b : study.bearings) {
      const Actuator a(b.actuator);
      if (std::isfinite(a.LoadCapacity())) cap = std::min(cap, a.LoadCapacity());
      loss += a.CopperLossAtBias();
      flux = std::max(flux, a.BiasFlux());
      if (b.actuator.saturation_flux_density > 0) {
        has_sat = true;
        fsat = std::max(fsat, a.BiasFlux() / b.actuator.saturation_flux_density);
      }
    }
    if (std::isfinite(cap)) m["actuator.load_capacity_N"] = cap;
    m["actuator.copper_loss_W"] = loss;
    m["actuator.bias_flux_T"] = flux;
    if (has_sat) m["actuator.bias_flux_ratio"] = fsat;
    if (!res.static_loads.empty()) {
      double ratio = 0, current = 0, force = 0, capacity = std::numeric_limits<double>::infinity();
      for (const auto& s : res.static_loads) {
        ratio = std::max(ratio, s.ratio);
        current = std::max(current, s.required_current);
        force = std::max(force, s.force);
        capacity = std::min(capacity, s.capacity);
      }
      m["static_load.current_ratio_max"] = ratio;
      m["static_load.control_current_max_A"] = current;
      m["static_load.force_max_N"] = force;
      m["static_load.capacity_min_N"] = capacity;
    }
    const Actuator a0(study.bearings.front().actuator);
    m["actuator.ki_N_per_A"] = a0.Ki();
    m["actuator.ks_N_per_m"] = a0.Ks();
  }
  if (!res.modal.empty()) {
    const auto& modes = res.modal.front().modes;
    for (size_t k = 0; k < modes.size() && k < 12; ++k)
      m[fmt::format("modal.f{}_hz", k + 1)] = modes[k].freq_hz;
  }
  if (!res.campbell.points.empty()) m["campbell.modes"] = res.campbell.mode_count;
  for (const ModuleResult& r : res.modules) r.module->AddMetrics(*r.output, &m);
  return m;
}

std::vector<std::string> MetricNames(const Study& study) {
  std::set<std::string> n;
  if (study.closed_loop.enabled)
    n.insert({"stability.stable", "stability.min_damping_ratio",
              "stability.spectral_abscissa_max_per_s", "stability.max_stable_freq_hz",
              "stability.unstable_modes_max", "stability.unstable_speeds", "closed_loop.states",
              "stability.ks_min_damping_ratio", "stability.ks_abscissa_per_s"});
  if (study.sensitivity.enabled) n.insert("sensitivity.peak_max");
  if (study.harmonic_response.enabled) {
    n.insert({"harmonic.invalid_speeds", "voltage.peak_max_V", "displacement.ratio_max",
              "current.peak_max_A", "force.demand_ratio_max", "voltage.top_speed_peak_V",
              "voltage.top_speed_dominant_harmonic"});
    // The margins need a limit: the amplifier's supply, a current rating.
    for (const auto& b : study.bearings) {
      if (b.amplifier.max_voltage > 0) n.insert("voltage.margin_min");
      if (b.actuator.max_current > 0 || b.amplifier.max_current > 0) n.insert("current.margin_min");
    }
  }
  if (!study.controllers.empty())
    n.insert({"controller.gain_peak_ratio", "controller.gain_peak_hz"});
  if (!study.bearings.empty()) {
    n.insert({"actuator.copper_loss_W", "actuator.bias_flux_T", "actuator.ki_N_per_A",
              "actuator.ks_N_per_m"});
    for (const auto& b : study.bearings) {
      if (b.actuator.saturation_flux_density > 0) n.insert("actuator.bias_flux_ratio");
      if (std::isfinite(Actuator(b.actuator).LoadCapacity())) n.insert("actuator.load_capacity_N");
    }
    if (HasStaticLoad(study))
      n.insert({"static_load.current_ratio_max", "static_load.control_current_max_A",
                "static_load.force_max_N", "static_load.capacity_min_N"});
  }
  if (study.modal.enabled)
    for (int k = 1; k <= 12; ++k) n.insert(fmt::format("modal.f{}_hz", k));
  if (study.campbell.enabled) n.insert("campbell.modes");
  for (const ModuleAnalysis& m : study.modules)
    for (auto& name : m.module->MetricNames(*m.options)) n.insert(name);
  return {n.begin(), n.end()};
}

void CheckMetricNames(const Study& study) {
  if (!study.optimize.enabled && !study.fit.enabled) return;
  const std::vector<std::string> names = MetricNames(study);
  const auto check = [&](const std::string& metric, const SourceMark& mark, const char* what) {
    if (std::binary_search(names.begin(), names.end(), metric)) return;
    // A name missing its unit suffix ("modal.f1" for "modal.f1_hz") first,
    // then the closest by edit distance.
    std::string hint;
    for (const auto& n : names)
      if (n.size() > metric.size() && n.compare(0, metric.size(), metric) == 0 &&
          n[metric.size()] == '_') {
        hint = n;
        break;
      }
    if (hint.empty()) hint = ClosestMatch(metric, names);
    throw InputError(
        mark,
        fmt::format("{}: no metric of that name from this study's analyses{} (the metrics: "
                    "include/ambsynth/study/metrics.h)",
                    what, hint.empty() ? std::string() : fmt::format("; did you mean '{}'?", hint)),
        "metric", metric);
  };
  if (study.optimize.enabled) {
    const OptimizationGoal& g = study.optimize.goal;
    if (g.terms.empty()) check(g.objective, g.objective_mark, "optimize.objective");
    for (const auto& t : g.terms) check(t.metric, t.mark, "optimize.objective term");
    for (const auto& b : g.constraints) check(b.metric, b.mark, "optimize constraint");
    if (study.optimize.pareto.enabled)
      check(study.optimize.pareto.metric, study.optimize.pareto.mark, "optimize.pareto");
  }
  if (study.fit.enabled)
    for (const auto& d : study.fit.data) check(d.metric, d.mark, "fit data");
}

}  // namespace ambsynth
