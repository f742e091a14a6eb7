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
#include <limits>
#include <string>
#include <vector>

#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/modal.h"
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
  /// False when the loop is unstable at that speed: ISO 14839-3 does not
  /// apply (peak NaN, zone "n/a").
  bool valid = true;
};

/// The worst ISO 14839-3 peak over the main speed and the peak speeds; not
/// valid when the loop is unstable at any of them (the metric is then absent).
struct SensitivitySummary {
  bool valid = true;
  double peak_max = 0.0;
  std::string zone_worst = "A";
  double at_speed = 0.0;               ///< rad/s
  std::vector<double> invalid_speeds;  ///< rad/s
};
SensitivitySummary SummariseSensitivity(
    double speed, const std::vector<SensitivityPeak>& peaks,
    const std::vector<std::pair<double, std::vector<SensitivityPeak>>>& speed_peaks);

/// Marks peaks as not applicable (the loop is unstable at their speed).
void InvalidateSensitivityPeaks(std::vector<SensitivityPeak>* peaks);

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

/// Peaks refined adaptively: for every axis the candidates are each local
/// maximum of the grid and each closed-loop mode in `modes` with damping
/// ratio below 0.2 inside the grid (a sharp peak may fall between grid
/// points), located on a local grid of 41 points over +-max(3 zeta, 1 %) of
/// the cheap modal expansion `expansion` (the analysed model's S, when given)
/// or of the full model; the two best per axis are then refined by golden-
/// section search on the full model's |S_j| (to 1e-7 relative in frequency).
std::vector<SensitivityPeak> RefinedSensitivityPeaks(const ClosedLoopDefinition& def, double omega,
                                                     const std::vector<AxisResponse>& grid,
                                                     const std::vector<Mode>& modes,
                                                     const ModalLoopGain* expansion);

/// Classical and disk margins of each axis's loop (other loops closed), from
/// its sensitivity on a grid, L = 1 / S - 1 (negative feedback: the critical
/// point is L = -1):
///  - at every gain crossing |L| = 1 the phase margin 180 deg - |arg L|;
///  - at every phase crossing (L real and negative) the gain margin
///    -20 log10 |L| (dB; negative for a conditionally stable loop);
///  - the balanced disk margin alpha = 1 / max |S - 1/2| (Seiler, Packard and
///    Gahinet, IEEE Control Systems 2020), with the gain range
///    [(2 - alpha)/(2 + alpha), (2 + alpha)/(2 - alpha)] it guarantees
///    (disk_gain_margin_db, upper end) and the phase 2 atan(alpha / 2).
/// Crossings are located by linear interpolation between grid points (in log
/// frequency, log |L| and unwrapped phase).
struct Crossing {
  double freq_hz = 0.0;
  double margin = 0.0;  ///< deg (phase margin) or dB (gain margin)
};
struct LoopMargins {
  std::string bearing, axis;
  std::vector<Crossing> gain_crossings;   ///< |L| = 1, phase margins (deg)
  std::vector<Crossing> phase_crossings;  ///< arg L = 180 deg, gain margins (dB)
  double min_phase_margin_deg = std::numeric_limits<double>::quiet_NaN();
  double min_gain_margin_db = std::numeric_limits<double>::quiet_NaN();
  double disk_margin = 0.0;  ///< alpha
  double disk_gain_margin_db = 0.0, disk_phase_margin_deg = 0.0;
  double disk_freq_hz = 0.0;  ///< where |S - 1/2| peaks
};
std::vector<LoopMargins> ComputeLoopMargins(const std::vector<AxisResponse>& sensitivity);

/// Controller transfer functions u/e of every bearing axis at `omega`.
std::vector<AxisResponse> ControllerBode(const ClosedLoopDefinition& def, double omega,
                                         const std::vector<double>& w);

}  // namespace ambsynth
