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
#pragma once

#include <array>
#include <complex>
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
};

struct WaterfallRow {
  double speed = 0.0;
  std::string bearing, axis;
  int harmonic = 1;
  double freq_hz = 0.0;
  double voltage = 0.0;  ///< V amplitude (combined sources)
};

struct VoltageMarginRow {
  double speed = 0.0;
  std::string bearing, axis;
  double peak = 0.0, rms = 0.0, limit = 0.0, margin = 0.0;  ///< limit 0 / margin NaN: no limit
  int worst_harmonic = 0;                                   ///< harmonic with the largest amplitude
};

struct CurrentMarginRow {
  double speed = 0.0;
  std::string bearing, axis;
  double peak_current = 0.0, current_limit = 0.0, current_margin = 0.0;
  double force_demand = 0.0, load_capacity = 0.0;
};

struct DisplacementMarginRow {
  double speed = 0.0;
  std::string location;
  double peak = 0.0, clearance = 0.0, ratio = 0.0;  ///< m, m
  std::string zone;
};

struct HarmonicResponseResult {
  std::vector<HarmonicRow> rows;
  std::vector<WaterfallRow> waterfall;
  std::vector<VoltageMarginRow> voltage;
  std::vector<CurrentMarginRow> current;
  std::vector<DisplacementMarginRow> displacement;
  int harmonics = 0;  ///< distinct harmonics per speed
};

/// ISO 14839-2 zone of a displacement ratio.
std::string DisplacementZone(double ratio, const std::array<double, 3>& zones);

/// The responses of `def` (its force_nodes must include the imbalance nodes).
HarmonicResponseResult HarmonicResponse(const ClosedLoopDefinition& def,
                                        const std::vector<ImbalanceSpec>& imbalance,
                                        const std::vector<RunoutSpec>& runout,
                                        const HarmonicResponseOptions& options);

}  // namespace ambsynth
