// Per-axis controller chain, from sensor voltage to amplifier command.
//
//   e = -y_sensor                       (reference 0: the chain sees the error)
//   u = Delay( LowPass( Notches( Leads( (P + I + D)(e) ))))
//
// with P = Kp / (tau_p s + 1), D = Kd s / (tau_d s + 1)^2, I = Kint / (tau_int s + 1)
// (blocks.h), any number of cascaded leads and notches, an optional low-pass
// and an optional Pade delay. The seed's controller cutoff fc sets
// tau_p = tau_d = 1 / (2 pi fc) (its eqs. 29-30 share one time constant).
//
// Notches are fixed (centre w0) or tracking (centre harmonic * Omega), each
// switched on only within [on_from, on_to) in spin speed (on_to <= 0: no
// upper limit). At a speed where a notch is off it is left out of the
// realisation entirely (its states vanish), so the closed-loop state count may
// change with speed; the Campbell tracking matches structural shapes only. A
// tracking notch whose centre would be below `min_tracking_frequency` (e.g. at
// standstill) is also left out.
//
// Decentralised control (one chain per bearing axis) is the baseline; a MIMO
// controller would replace AxisController by a multi-input StateSpace.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ambsynth/control/state_space.h"

namespace ambsynth {

struct LeadSpec {
  // Either zero/pole/gain (seed eq. 31) ...
  double z0 = 0.0, p0 = 0.0, kld = 0.0;
  // ... or centre/gain (LeadFromCentre); used when centre > 0.
  double centre = 0.0, gain = 0.0;
};

struct NotchSpec {
  std::string name;
  bool tracking = false;
  double centre = 0.0;    ///< rad/s (fixed)
  double harmonic = 0.0;  ///< multiple of the spin speed (tracking)
  double q = 10.0;
  double on_from = 0.0;  ///< rad/s spin speed at which the notch switches on
  double on_to = 0.0;    ///< rad/s at which it switches off again; <= 0: never
  /// Centre frequency at spin speed `omega` (rad/s).
  double CentreAt(double omega) const { return tracking ? harmonic * omega : centre; }
  /// Whether the notch is part of the controller at `omega`.
  bool OnAt(double omega, double min_tracking_frequency) const;
};

struct ControllerSpec {
  double kp = 0.0, tau_p = 0.0;
  double kd = 0.0, tau_d = 0.0;
  double kint = 0.0, tau_int = 0.0;  ///< kint = 0: no integrator
  std::vector<LeadSpec> leads;
  std::vector<NotchSpec> notches;
  double lowpass = 0.0;  ///< rad/s; 0: none
  int lowpass_order = 1;
  double delay = 0.0;  ///< s; 0: none
  int delay_order = 2;
  /// rad/s (1 Hz); must stay positive, or a tracking notch at standstill would
  /// have a zero centre frequency (RealizeController then throws "w0: ...").
  double min_tracking_frequency = 2.0 * 3.14159265358979323846;
};

/// The chain realised at spin speed `omega`: input = sensor voltage y (V),
/// output = amplifier command u (V), including the sign e = -y.
/// Throws std::invalid_argument("field: why") for invalid parameters.
StateSpace RealizeController(const ControllerSpec& spec, double omega);

/// The same chain's transfer function u/y evaluated from the block formulas.
std::complex<double> ControllerTf(const ControllerSpec& spec, double omega, std::complex<double> s);

/// Validates every block (same errors as RealizeController, at any speed).
void CheckController(const ControllerSpec& spec);

}  // namespace ambsynth
