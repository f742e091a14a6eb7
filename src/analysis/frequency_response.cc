#include "ambsynth/analysis/frequency_response.h"

#include <cmath>
#include <stdexcept>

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
        r.value.push_back(-ControllerTf(def.controllers[2 * b + a], omega, {0.0, wk}));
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
  const Descriptor d = ToDescriptor(AssembleClosedLoop(def, omega));
  std::vector<int> in, out;
  std::vector<AxisResponse> res;
  for (const auto& p : pairs) {
    const int i = FindSignal(d.inputs, p.input), o = FindSignal(d.outputs, p.output);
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
  const auto h = FrequencyResponse(d, w, in, out);
  for (size_t k = 0; k < w.size(); ++k)
    for (size_t j = 0; j < res.size(); ++j) res[j].value.push_back(h[k](j, j));
  return res;
}

std::vector<AxisResponse> DynamicCompliance(const ClosedLoopDefinition& def, double omega,
                                            const std::vector<double>& w) {
  return ByAxis(PairResponses(def, omega, w, AxisPairs(def, true)), def);
}

}  // namespace ambsynth
