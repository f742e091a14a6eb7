#include "ambsynth/study/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ambsynth/core/smooth_max.h"
#include "ambsynth/magnetics/actuator.h"
#include "ambsynth/study/runner.h"
#include "ambsynth/study/study_config.h"

namespace ambsynth {

std::map<std::string, double> Metrics(const Study& study, const RunResults& res) {
  std::map<std::string, double> m;
  if (!res.stability.empty()) {
    bool stable = true;
    double zmin = std::numeric_limits<double>::infinity(), amax = -zmin, fmin = zmin;
    int above = 0;
    for (const auto& s : res.stability) {
      stable = stable && s.stable;
      zmin = std::min(zmin, s.min_damping_ratio);
      amax = std::max(amax, s.spectral_abscissa);
      fmin = std::min(fmin, s.max_stable_freq_hz);
      above = std::max(above, s.unstable_above_band);
    }
    m["stability.stable"] = stable ? 1.0 : 0.0;
    m["stability.min_damping_ratio"] = zmin;
    m["stability.spectral_abscissa_max_per_s"] = amax;
    m["stability.max_stable_freq_hz"] = fmin;
    m["stability.unstable_above_band_max"] = above;
    m["closed_loop.states"] = res.closed_loop_states;
    // Kreisselmeier-Steinhauser smooth aggregates over the in-band modes of
    // every speed (the closed-loop Campbell points), for gradient-based
    // optimisers (Ipopt): KS_min(z) = -(1/rho) ln sum exp(-rho z_i), computed
    // shifted by the true extreme. It lies below the true minimum by at most
    // ln(N)/rho (N modes): rho = 1000 on damping ratios (N ~ 1000 gives at most
    // 0.007 below) and rho = 1 s on real parts (at most 7 1/s above the
    // spectral abscissa).
    std::vector<double> z, sigma;
    for (const auto& p : res.closed_campbell.points)
      for (const auto& md : p.modes) {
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
    double p = 0;
    for (const auto& s : res.sensitivity_peaks) p = std::max(p, s.peak);
    for (const auto& [w, peaks] : res.sensitivity_speed_peaks)
      for (const auto& s : peaks) p = std::max(p, s.peak);
    m["sensitivity.peak_max"] = p;
  }
  if (!res.harmonic.voltage.empty()) {
    double vmax = 0, mmin = std::numeric_limits<double>::infinity(), rmax = 0;
    for (const auto& v : res.harmonic.voltage) {
      vmax = std::max(vmax, v.peak);
      if (std::isfinite(v.margin)) mmin = std::min(mmin, v.margin);
    }
    for (const auto& d : res.harmonic.displacement)
      if (std::isfinite(d.ratio)) rmax = std::max(rmax, d.ratio);
    m["voltage.peak_max_V"] = vmax;
    if (std::isfinite(mmin)) m["voltage.margin_min"] = mmin;
    m["displacement.ratio_max"] = rmax;
    double imax = 0, imargin = std::numeric_limits<double>::infinity(), fratio = 0;
    for (const auto& c : res.harmonic.current) {
      imax = std::max(imax, c.peak_current);
      if (c.current_limit > 0) imargin = std::min(imargin, c.current_margin);
      if (c.load_capacity > 0 && std::isfinite(c.load_capacity))
        fratio = std::max(fratio, c.force_demand / c.load_capacity);
    }
    if (!res.harmonic.current.empty()) {
      m["current.peak_max_A"] = imax;
      if (std::isfinite(imargin)) m["current.margin_min"] = imargin;
      m["force.demand_ratio_max"] = fratio;
    }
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
  return m;
}

}  // namespace ambsynth
