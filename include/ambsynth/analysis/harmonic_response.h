// Disturbance response: imbalance and sensor runout against speed, the coil
// voltage waterfall, voltage, current and displacement margins.
//
// For each speed of the grid the closed loop of that speed (tracking notches
// and schedule applied) is assembled and, for each harmonic h of the
// disturbances (1 for imbalance, the runout orders), the steady state at
// h Omega is solved on the second-order form (system/closed_loop.h
// HarmonicSolver: sparse complex LU, symbolic analysis reused across the
// harmonics of a speed). Sources are solved separately ("imbalance",
// "runout:<bearing>") and added per harmonic for the combined results:
//  - an axis signal with harmonic phasors X_h has worst-case peak sum_h |X_h|
//    and RMS sqrt(sum_h |X_h|^2 / 2);
//  - an orbit (x, y phasors of one harmonic) has major semi-axis
//    |X + jY|/2 + |X - jY|/2 (forward plus backward circle); its worst-case peak
//    is the sum over harmonics;
//  - voltage margin per bearing axis: 1 - peak / max_voltage (the control-coil
//    voltage v = R ic + L ic' + (Ki/2) x' against the amplifier's supply);
//  - current: i0 + sum_h |I_h| against min(actuator, amplifier max_current);
//    force demand Ki sum_h |I_h| + Ks (peak displacement) against the load capacity;
//  - displacement: the rotor-minus-stator orbit at each bearing ("<bearing>")
//    and the rotor node's absolute orbit ("<bearing>.rotor") against the
//    catcher-bearing clearance; ISO 14839-2 zone A/B/C/D at ratios below
//    zones[0], zones[1], zones[2] and above.
// A speed where the loop is unstable has no steady state: its rows are
// computed but marked valid = false (MarkInvalidSpeeds; study/runner.cc takes
// the verdict from the closed-loop eigen-analysis), and every peak, margin
// and metric is taken over the valid speeds only.
#pragma once

#include <array>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "ambsynth/system/closed_loop.h"

namespace ambsynth {

// Disturbances (configured in study/disturbance_config.h, which states the
// conventions).
struct ImbalanceSpec {
  int node = -1;        ///< 0-based
  double amount = 0.0;  ///< kg m
  double phase = 0.0;   ///< rad
};

struct RunoutHarmonic {
  int order = 1;
  double amplitude = 0.0;  ///< m
  double phase = 0.0;      ///< rad
};

struct RunoutSpec {
  int bearing = -1;  ///< index into the study's bearings
  std::vector<RunoutHarmonic> harmonics;
};

/// A node whose absolute orbit is reported besides the bearings' (a disk, a
/// seal, an impeller): `nodes` of analysis harmonic_response.
struct ResponseNode {
  int node = -1;           ///< 0-based
  std::string name;        ///< "node<N>" (1-based) unless given
  double clearance = 0.0;  ///< m; 0: none (no ratio or zone)
};

struct HarmonicResponseOptions {
  std::vector<double> speeds;  ///< rad/s (> 0)
  double clearance = 0.0;      ///< m; 0: each bearing's catcher_clearance
  std::array<double, 3> zones{0.3, 0.4, 0.5};
  std::vector<ResponseNode> nodes;
  /// The operating speed range (rad/s), for the API 617 separation margins;
  /// both 0: not given (amplification factors only).
  double min_operating_speed = 0.0, max_operating_speed = 0.0;
};

struct HarmonicRow {
  double speed = 0.0;
  std::string source;
  int harmonic = 1;
  double freq_hz = 0.0;
  std::string output;
  std::complex<double> value;
  bool valid = true;  ///< false: the loop is unstable at this speed (no steady state)
};

struct WaterfallRow {
  double speed = 0.0;
  std::string bearing, axis;
  int harmonic = 1;
  double freq_hz = 0.0;
  double voltage = 0.0;  ///< V amplitude (combined sources)
  bool valid = true;     ///< false: the loop is unstable at this speed (no steady state)
};

struct VoltageMarginRow {
  double speed = 0.0;
  std::string bearing, axis;
  double peak = 0.0, rms = 0.0, limit = 0.0, margin = 0.0;  ///< limit 0 / margin NaN: no limit
  int worst_harmonic = 0;                                   ///< harmonic with the largest amplitude
  bool valid = true;  ///< false: the loop is unstable at this speed (no steady state)
};

struct CurrentMarginRow {
  double speed = 0.0;
  std::string bearing, axis;
  double peak_current = 0.0, current_limit = 0.0, current_margin = 0.0;
  double force_demand = 0.0, load_capacity = 0.0;
  bool valid = true;  ///< false: the loop is unstable at this speed (no steady state)
};

struct DisplacementMarginRow {
  double speed = 0.0;
  std::string location;
  double peak = 0.0, clearance = 0.0, ratio = 0.0;  ///< m, m
  std::string zone;
  bool valid = true;  ///< false: the loop is unstable at this speed (no steady state)
};

/// The imbalance response alone (1X): the major semi-axis of the orbit at a
/// location (a bearing's rotor-minus-stator orbit "<bearing>", its rotor
/// node's absolute orbit "<bearing>.rotor", a response node by its name).
struct UnbalanceRow {
  double speed = 0.0;
  std::string location;
  double amplitude = 0.0;  ///< m
  bool valid = true;       ///< false: the loop is unstable at this speed
};

struct HarmonicResponseResult {
  std::vector<HarmonicRow> rows;
  std::vector<WaterfallRow> waterfall;
  std::vector<VoltageMarginRow> voltage;
  std::vector<CurrentMarginRow> current;
  std::vector<DisplacementMarginRow> displacement;
  std::vector<UnbalanceRow> unbalance;  ///< empty without imbalance
  int harmonics = 0;                    ///< distinct harmonics per speed
};

/// API 617 (and API 684) assessment of one peak of an unbalance response.
///   amplification factor  AF = Nc / (N2 - N1), N1 < Nc < N2 the speeds where
///                         the amplitude is 1/sqrt(2) of the peak (half power);
///   separation margin required when AF >= 2.5 (below AF 2.5 the response is
///   critically damped and none is):
///     Nc below the operating range:  SM = min(16, 17 (1 - 1 / (AF - 1.5))) %
///                                    of Nc, against (N_min - Nc) / Nc;
///     Nc above it:                   SM = min(26, 10 + 17 (1 - 1 / (AF - 1.5))) %
///                                    of N_max, against (Nc - N_max) / N_max;
///     Nc inside it:                  fails.
/// Peaks are the interior local maxima of the amplitude on the speed grid,
/// located by a parabola through the three grid points around each; the half-
/// power speeds are interpolated linearly between grid points, each searched
/// within the peak's own flank (up to the next valley: a crossing beyond it
/// belongs to a neighbouring peak). A peak without a half-power point on a
/// side (a shoulder on a neighbour's flank, or the grid's end) has no AF
/// (NaN, with a note) and, like an under-resolved one, is judged against the
/// largest separation margin any AF requires (16 % below the range, 26 %
/// above): API 617's requirement is bounded by those, so a peak that meets
/// them meets the requirement whatever its AF.
struct Api617Peak {
  std::string location;
  double speed = 0.0;                                    ///< rad/s, Nc
  double amplitude = 0.0;                                ///< m, at the peak
  double n1 = std::numeric_limits<double>::quiet_NaN();  ///< rad/s
  double n2 = std::numeric_limits<double>::quiet_NaN();  ///< rad/s
  double amplification_factor = std::numeric_limits<double>::quiet_NaN();
  /// Fractions (0.12 = 12 %); NaN when not applicable (no range, AF < 2.5 or unknown).
  double separation_margin_required = std::numeric_limits<double>::quiet_NaN();
  double separation_margin = std::numeric_limits<double>::quiet_NaN();
  bool meets = true;  ///< false: an SM is required and not met (or Nc lies in the range)
  /// The half-power band holds at least kApi617MinBandSpeeds grid speeds.
  /// A coarser grid flattens a sharp peak (its AF is then a lower bound):
  /// the peak is not called critically damped, and its separation margin
  /// is met only if it meets the largest requirement of any AF (16 % below
  /// the range, 26 % above).
  bool resolved = true;
  int band_speeds = 0;  ///< grid speeds strictly inside (n1, n2)
  std::string note;
};

inline constexpr int kApi617MinBandSpeeds = 3;

/// The peaks of one amplitude curve `amplitude` over ascending `speeds`
/// (rad/s), assessed against [min_speed, max_speed] (both 0: no range).
std::vector<Api617Peak> Api617Peaks(const std::string& location, const std::vector<double>& speeds,
                                    const std::vector<double>& amplitude, double min_speed,
                                    double max_speed);

/// Every location of `r.unbalance`, over its valid speeds; empty when any
/// speed is invalid (no steady state: the peaks of the rest mean nothing).
std::vector<Api617Peak> Api617Assessment(const HarmonicResponseResult& r,
                                         const HarmonicResponseOptions& options);

/// The worst cases over the valid speeds (what summary.json and the metrics
/// report): peak coil voltage and smallest voltage margin (with where), peak
/// current and smallest current margin, largest force demand over load
/// capacity, largest displacement ratio and worst zone.
struct HarmonicSummary {
  int speeds = 0, invalid_speeds = 0;
  bool complete() const { return invalid_speeds == 0; }
  double voltage_peak_max = 0.0;
  double voltage_margin_min = std::numeric_limits<double>::infinity();  ///< inf: no limit
  double voltage_margin_speed = 0.0;
  std::string voltage_margin_at;  ///< "<bearing>.<axis>"
  double current_peak_max = 0.0;
  double current_margin_min = std::numeric_limits<double>::infinity();
  double force_demand_ratio_max = 0.0;
  double displacement_ratio_max = 0.0;
  std::string displacement_zone_worst = "A";
};
HarmonicSummary SummariseHarmonic(const HarmonicResponseResult& r,
                                  const std::vector<double>& speeds);

/// Marks the rows of every speed listed as unstable in `stable_at`
/// (speed, stable) as not valid.
void MarkInvalidSpeeds(HarmonicResponseResult* result,
                       const std::vector<std::pair<double, bool>>& stable_at);

/// ISO 14839-2 zone of a displacement ratio.
std::string DisplacementZone(double ratio, const std::array<double, 3>& zones);

/// One line of a disturbance on one input of the loop: the signal
/// Re(amplitude e^{j (order phi + phase)}) with phi the rotor's angle, times
/// Omega^2 for imbalance (study/disturbance_config.h conventions: imbalance
/// forward at 1X, F_y 90 deg behind F_x; a sensor at angle theta sees runout
/// harmonic h delayed by h theta). The one place these conventions are coded:
/// the harmonic response and the time simulation both build on it.
struct DisturbanceLine {
  int input = -1;  ///< index into the loop's inputs
  double amplitude = 0.0, phase = 0.0;
  int order = 1;
  bool imbalance = false;
  int runout_table = -1;  ///< index into `runout`; -1 for imbalance
};
std::vector<DisturbanceLine> DisturbanceLines(const ClosedLoopDefinition& def,
                                              const std::vector<SignalInfo>& inputs,
                                              const std::vector<ImbalanceSpec>& imbalance,
                                              const std::vector<RunoutSpec>& runout);

/// The responses of `def` (its force_nodes must include the imbalance nodes).
HarmonicResponseResult HarmonicResponse(const ClosedLoopDefinition& def,
                                        const std::vector<ImbalanceSpec>& imbalance,
                                        const std::vector<RunoutSpec>& runout,
                                        const HarmonicResponseOptions& options);

}  // namespace ambsynth
