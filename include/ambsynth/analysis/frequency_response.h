// Per-axis frequency responses of the closed loop: ISO 14839-3 sensitivity
// and the controller's Bode plot.
//
// Sensitivity of bearing axis j at spin speed Omega with the other loops
// closed: S_j(j w) = ctrl_in_j / inject_j of the full model
// (system/closed_loop.h), by sparse complex solves; its peak over the
// frequency grid, in absolute and dB, and the ISO 14839-3 zone of the peak:
// A below 3 (9.5 dB), B below 4 (12 dB), C below 5 (14 dB), D above.
// Controller Bode: C_j(j w) = u_j / e_j with e = -y (the chain as designed:
// positive Kp at DC), at Omega (tracking notches and schedule applied).
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "ambsynth/system/closed_loop.h"

namespace ambsynth {

struct AxisResponse {
  std::string bearing, axis;
  std::vector<double> freq_hz;
  std::vector<std::complex<double>> value;
};

struct SensitivityPeak {
  std::string bearing, axis;
  double peak = 0.0, peak_db = 0.0, freq_hz = 0.0;
  std::string zone;
};

/// ISO 14839-3 zone of a sensitivity peak (absolute).
std::string IsoZone(double peak);

/// Sensitivity of every bearing axis at `omega` over `w` (rad/s).
std::vector<AxisResponse> Sensitivity(const ClosedLoopDefinition& def, double omega,
                                      const std::vector<double>& w);

/// Open-loop gain of each axis with the other loops closed, L = 1 / S - 1.
std::vector<AxisResponse> LoopGain(const std::vector<AxisResponse>& sensitivity);

/// Dynamic compliance of each bearing axis: rotor-minus-stator displacement
/// along the axis per unit force on the rotor node along the same axis (m/N),
/// all loops closed. Needs force inputs at the bearings' rotor nodes.
std::vector<AxisResponse> DynamicCompliance(const ClosedLoopDefinition& def, double omega,
                                            const std::vector<double>& w);

/// Any named input/output pairs of the full model (names as in
/// system/closed_loop.h); throws std::invalid_argument naming an unknown signal.
struct SignalPair {
  std::string input, output;
};
std::vector<AxisResponse> PairResponses(const ClosedLoopDefinition& def, double omega,
                                        const std::vector<double>& w,
                                        const std::vector<SignalPair>& pairs);

/// Sensitivity and dynamic compliance together, from one sparse factorisation
/// per frequency (what the `sensitivity` analysis uses).
void SensitivityAndCompliance(const ClosedLoopDefinition& def, double omega,
                              const std::vector<double>& w, std::vector<AxisResponse>* sensitivity,
                              std::vector<AxisResponse>* compliance);

/// Peak of each response (largest magnitude on the grid).
std::vector<SensitivityPeak> SensitivityPeaks(const std::vector<AxisResponse>& s);

/// Controller transfer functions u/e of every bearing axis at `omega`.
std::vector<AxisResponse> ControllerBode(const ClosedLoopDefinition& def, double omega,
                                         const std::vector<double>& w);

}  // namespace ambsynth
