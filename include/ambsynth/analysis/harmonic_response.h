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

struct HarmonicResponseOptions {
  std::vector<double> speeds;  ///< rad/s (> 0)
  double clearance = 0.0;      ///< m; 0: each bearing's catcher_clearance
  std::array<double, 3> zones{0.3, 0.4, 0.5};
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

struct HarmonicResponseResult {
  std::vector<HarmonicRow> rows;
  std::vector<WaterfallRow> waterfall;
  std::vector<VoltageMarginRow> voltage;
  std::vector<CurrentMarginRow> current;
  std::vector<DisplacementMarginRow> displacement;
  int harmonics = 0;  ///< distinct harmonics per speed
};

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

/// The responses of `def` (its force_nodes must include the imbalance nodes).
HarmonicResponseResult HarmonicResponse(const ClosedLoopDefinition& def,
                                        const std::vector<ImbalanceSpec>& imbalance,
                                        const std::vector<RunoutSpec>& runout,
                                        const HarmonicResponseOptions& options);

}  // namespace ambsynth
