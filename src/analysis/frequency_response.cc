#include "ambsynth/analysis/frequency_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace ambsynth {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
}

std::string IsoZone(double peak) {
  if (peak < 3.0) return "A";
  if (peak < 4.0) return "B";
  if (peak < 5.0) return "C";
  return "D";
}

namespace {

// Per bearing axis: (inject -> ctrl_in) for sensitivity, (force at the rotor
// node -> bearing displacement) for compliance.
std::vector<SignalPair> AxisPairs(const ClosedLoopDefinition& def, bool compliance) {
  std::vector<SignalPair> pairs;
  for (const auto& b : def.bearings)
    for (const char* a : {"x", "y"}) {
      const std::string p = b.name + "." + a;
      if (compliance)
        pairs.push_back({"force.n" + std::to_string(b.rotor_node + 1) + "." + a, "disp." + p});
      else
        pairs.push_back({"inject." + p, "ctrl_in." + p});
    }
  return pairs;
}

// Names pair responses by bearing and axis (same order as AxisPairs).
std::vector<AxisResponse> ByAxis(std::vector<AxisResponse> r, const ClosedLoopDefinition& def) {
  size_t k = 0;
  for (const auto& b : def.bearings)
    for (const char* a : {"x", "y"}) {
      r[k].bearing = b.name;
      r[k].axis = a;
      ++k;
    }
  return r;
}

}  // namespace

std::vector<AxisResponse> Sensitivity(const ClosedLoopDefinition& def, double omega,
                                      const std::vector<double>& w) {
  return ByAxis(PairResponses(def, omega, w, AxisPairs(def, false)), def);
}

void SensitivityAndCompliance(const ClosedLoopDefinition& def, double omega,
                              const std::vector<double>& w, std::vector<AxisResponse>* sensitivity,
                              std::vector<AxisResponse>* compliance) {
  std::vector<SignalPair> pairs = AxisPairs(def, false);
  const size_t n = pairs.size();
  for (const auto& p : AxisPairs(def, true)) pairs.push_back(p);
  std::vector<AxisResponse> all =
      PairResponses(def, omega, w, pairs);  // one factorisation per frequency
  *sensitivity = ByAxis(std::vector<AxisResponse>(all.begin(), all.begin() + n), def);
  *compliance = ByAxis(std::vector<AxisResponse>(all.begin() + n, all.end()), def);
}

std::vector<SensitivityPeak> SensitivityPeaks(const std::vector<AxisResponse>& s) {
  std::vector<SensitivityPeak> out;
  for (const auto& r : s) {
    SensitivityPeak p;
    p.bearing = r.bearing;
    p.axis = r.axis;
    for (size_t k = 0; k < r.value.size(); ++k)
      if (std::abs(r.value[k]) > p.peak) {
        p.peak = std::abs(r.value[k]);
        p.freq_hz = r.freq_hz[k];
      }
    p.peak_db = 20.0 * std::log10(p.peak);
    p.zone = IsoZone(p.peak);
    out.push_back(p);
  }
  return out;
}

SensitivitySummary SummariseSensitivity(
    double speed, const std::vector<SensitivityPeak>& peaks,
    const std::vector<std::pair<double, std::vector<SensitivityPeak>>>& speed_peaks) {
  SensitivitySummary s;
  s.at_speed = speed;
  const auto add = [&s](double w, const std::vector<SensitivityPeak>& ps) {
    bool bad = false;
    for (const auto& p : ps) {
      if (!p.valid) {
        bad = true;
        continue;
      }
      if (p.peak > s.peak_max) {
        s.peak_max = p.peak;
        s.at_speed = w;
      }
      s.zone_worst = std::max(s.zone_worst, p.zone);
    }
    if (bad) {
      s.valid = false;
      s.invalid_speeds.push_back(w);
    }
  };
  add(speed, peaks);
  for (const auto& [w, ps] : speed_peaks) add(w, ps);
  return s;
}

void InvalidateSensitivityPeaks(std::vector<SensitivityPeak>* peaks) {
  for (auto& p : *peaks) {
    p.valid = false;
    p.peak = p.peak_db = p.freq_hz = std::numeric_limits<double>::quiet_NaN();
    p.zone = "n/a";
  }
}

namespace {

// Golden-section search for the maximum of f on [a, b].
template <class F>
double GoldenMax(F&& f, double a, double b, double* fbest) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 60 && (b - a) > 1e-7 * b; ++it) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  *fbest = std::max(fc, fd);
  return fc > fd ? c : d;
}

}  // namespace

std::vector<SensitivityPeak> RefinedSensitivityPeaks(const ClosedLoopDefinition& def, double omega,
                                                     const std::vector<AxisResponse>& grid,
                                                     const std::vector<Mode>& modes,
                                                     const ModalLoopGain* expansion) {
  std::vector<SensitivityPeak> peaks = SensitivityPeaks(grid);
  const std::vector<SignalInfo> inputs = ClosedLoopInputs(def.bearings, def.force_nodes);
  const std::vector<SignalInfo> outputs = ClosedLoopOutputs(def.bearings, def.output_nodes);
  std::vector<int> in, out;
  for (const auto& p : AxisPairs(def, false)) {
    in.push_back(FindSignal(inputs, p.input));
    out.push_back(FindSignal(outputs, p.output));
  }
  ClosedLoopFrequencyEvaluator eval(def, omega, in, out);
  for (size_t j = 0; j < grid.size() && j < peaks.size(); ++j) {
    const AxisResponse& r = grid[j];
    if (r.freq_hz.size() < 3) continue;
    const auto mag = [&](double w) {
      return std::abs(eval.Evaluate(w)(static_cast<long>(j), static_cast<long>(j)));
    };
    const auto cheap = [&](double w) {
      return expansion ? std::abs(expansion->Sensitivity(w)(static_cast<long>(j))) : mag(w);
    };
    // Brackets [lo, hi] (rad/s) with the value that suggested them.
    std::vector<std::tuple<double, double, double>> brackets;
    const size_t nf = r.freq_hz.size();
    for (size_t k = 1; k + 1 < nf; ++k) {
      const double v = std::abs(r.value[k]);
      if (v >= std::abs(r.value[k - 1]) && v >= std::abs(r.value[k + 1]) && v > 1.0)
        brackets.emplace_back(kTwoPi * r.freq_hz[k - 1], kTwoPi * r.freq_hz[k + 1], v);
    }
    const double fmin = r.freq_hz.front(), fmax = r.freq_hz.back();
    for (const Mode& md : modes) {
      if (!(md.damping_ratio < 0.2) || md.freq_hz <= fmin || md.freq_hz >= fmax) continue;
      const double half = std::max(3.0 * std::abs(md.damping_ratio), 0.01);
      const double lo = kTwoPi * md.freq_hz * (1 - half), hi = kTwoPi * md.freq_hz * (1 + half);
      // The best of a local grid on the full model decides the bracket.
      double best = -1.0, at = lo, step = (hi - lo) / 40.0;
      for (int i = 0; i <= 40; ++i) {
        const double v = cheap(lo + i * step);
        if (v > best) {
          best = v;
          at = lo + i * step;
        }
      }
      if (best > 1.0) brackets.emplace_back(std::max(at - step, 1e-9), at + step, best);
    }
    std::sort(brackets.begin(), brackets.end(),
              [](const auto& a, const auto& b) { return std::get<2>(a) > std::get<2>(b); });
    if (brackets.size() > 2) brackets.resize(2);
    for (const auto& [lo, hi, v0] : brackets) {
      double v = 0.0;
      const double w = GoldenMax(mag, lo, hi, &v);
      if (v > peaks[j].peak) {
        peaks[j].peak = v;
        peaks[j].freq_hz = w / kTwoPi;
      }
    }
    peaks[j].peak_db = 20.0 * std::log10(peaks[j].peak);
    peaks[j].zone = IsoZone(peaks[j].peak);
  }
  return peaks;
}

std::vector<LoopMargins> ComputeLoopMargins(const std::vector<AxisResponse>& sensitivity) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  std::vector<LoopMargins> out;
  for (const auto& r : sensitivity) {
    LoopMargins m;
    m.bearing = r.bearing;
    m.axis = r.axis;
    const size_t n = r.value.size();
    std::vector<std::complex<double>> L(n);
    for (size_t k = 0; k < n; ++k) L[k] = 1.0 / r.value[k] - 1.0;
    double worst = -1.0;
    for (size_t k = 0; k < n; ++k) {
      const double d = std::abs(r.value[k] - 0.5);
      if (d > worst) {
        worst = d;
        m.disk_freq_hz = r.freq_hz[k];
      }
    }
    m.disk_margin = worst > 0 ? 1.0 / worst : std::numeric_limits<double>::infinity();
    const double a = m.disk_margin;
    m.disk_gain_margin_db =
        a < 2 ? 20.0 * std::log10((2 + a) / (2 - a)) : std::numeric_limits<double>::infinity();
    m.disk_phase_margin_deg = 2.0 * std::atan(a / 2.0) * kDeg;
    for (size_t k = 0; k + 1 < n; ++k) {
      const double f0 = std::log(r.freq_hz[k]), f1 = std::log(r.freq_hz[k + 1]);
      const double g0 = std::log(std::abs(L[k])), g1 = std::log(std::abs(L[k + 1]));
      // Phase of L relative to -1: arg(-L) in (-pi, pi]; a phase crossing is
      // where it passes through 0 (L real negative), continuously.
      const double p0 = std::arg(-L[k]), p1 = p0 + std::arg(-L[k + 1] / -L[k]);
      if ((g0 < 0) != (g1 < 0) && std::isfinite(g0) && std::isfinite(g1)) {
        const double t = g0 / (g0 - g1);
        const double p = p0 + t * (p1 - p0);
        m.gain_crossings.push_back(
            {std::exp(f0 + t * (f1 - f0)),
             std::abs(std::remainder(p, 2.0 * 3.14159265358979323846)) * kDeg});
      }
      if ((p0 < 0) != (p1 < 0) && std::abs(p1 - p0) < 3.14159265358979323846) {
        const double t = p0 / (p0 - p1);
        const double g = g0 + t * (g1 - g0);
        m.phase_crossings.push_back({std::exp(f0 + t * (f1 - f0)), -20.0 * g / std::log(10.0)});
      }
    }
    for (const auto& c : m.gain_crossings)
      if (std::isnan(m.min_phase_margin_deg) || c.margin < m.min_phase_margin_deg)
        m.min_phase_margin_deg = c.margin;
    for (const auto& c : m.phase_crossings)
      if (std::isnan(m.min_gain_margin_db) || std::abs(c.margin) < std::abs(m.min_gain_margin_db))
        m.min_gain_margin_db = c.margin;
    out.push_back(m);
  }
  return out;
}

std::vector<AxisResponse> ControllerBode(const ClosedLoopDefinition& def, double omega,
                                         const std::vector<double>& w) {
  std::vector<AxisResponse> res;
  for (size_t b = 0; b < def.bearings.size(); ++b)
    for (int a = 0; a < 2; ++a) {
      AxisResponse r;
      r.bearing = def.bearings[b].name;
      r.axis = a == 0 ? "x" : "y";
      for (double wk : w) {
        r.freq_hz.push_back(wk / kTwoPi);
        r.value.push_back(
            -AxisControllerResponse(def.controllers[2 * b + a], AmplifierSpec{}, omega, wk));
      }
      res.push_back(r);
    }
  return res;
}

std::vector<AxisResponse> LoopGain(const std::vector<AxisResponse>& sensitivity) {
  std::vector<AxisResponse> out = sensitivity;
  for (auto& r : out)
    for (auto& v : r.value) v = 1.0 / v - 1.0;
  return out;
}

std::vector<AxisResponse> PairResponses(const ClosedLoopDefinition& def, double omega,
                                        const std::vector<double>& w,
                                        const std::vector<SignalPair>& pairs) {
  const std::vector<SignalInfo> inputs = ClosedLoopInputs(def.bearings, def.force_nodes);
  const std::vector<SignalInfo> outputs = ClosedLoopOutputs(def.bearings, def.output_nodes);
  std::vector<int> in, out;
  std::vector<AxisResponse> res;
  for (const auto& p : pairs) {
    const int i = FindSignal(inputs, p.input), o = FindSignal(outputs, p.output);
    if (i < 0) throw std::invalid_argument("input: no input named '" + p.input + "'");
    if (o < 0) throw std::invalid_argument("output: no output named '" + p.output + "'");
    in.push_back(i);
    out.push_back(o);
    AxisResponse r;
    r.bearing = p.input;
    r.axis = p.output;
    for (double wk : w) r.freq_hz.push_back(wk / kTwoPi);
    res.push_back(r);
  }
  if (pairs.empty()) return res;
  const auto h = ClosedLoopFrequencyResponse(def, omega, w, in, out);
  for (size_t k = 0; k < w.size(); ++k)
    for (size_t j = 0; j < res.size(); ++j) res[j].value.push_back(h[k](j, j));
  return res;
}

std::vector<AxisResponse> DynamicCompliance(const ClosedLoopDefinition& def, double omega,
                                            const std::vector<double>& w) {
  return ByAxis(PairResponses(def, omega, w, AxisPairs(def, true)), def);
}

}  // namespace ambsynth
