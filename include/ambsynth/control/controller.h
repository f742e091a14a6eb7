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

/// How a centre/gain lead's `gain` was written in the config (for reports); LeadSpec::gain is
/// always the ratio.
enum class LeadGainAs {
  kRatio,    ///< `gain_as: ratio` (default): the high- to low-frequency gain ratio g
  kDecibel,  ///< `gain_as: dB`: 20 log10 g
};

struct LeadSpec {
  // Either zero/pole/gain (seed eq. 31) ...
  double z0 = 0.0, p0 = 0.0, kld = 0.0;
  // ... or centre/gain (LeadFromCentre); used when centre > 0. `gain` is the ratio g > 1.
  double centre = 0.0, gain = 0.0;
  LeadGainAs gain_as = LeadGainAs::kRatio;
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

/// Optional digital implementation of a chain (control/digital.h):
///
///   y --[anti-alias]--> sampler (T = 1 / sample_rate_hz) --> C_d(z) --> computation delay
///     --> zero-order hold --> u
///
/// C_d is the chain with each block discretised by Tustin's method, prewarped at the block's own
/// characteristic frequency when `prewarp` (DiscretizeController). The computation delay runs
/// from the sampling instant to the DAC update and may exceed one sample. The anti-alias filter
/// is analog (AntiAliasFilter); this layer only holds and validates it, the system layer puts it
/// in the loop as a continuous block. sample_rate_hz = 0 is the analog controller (default):
/// then every other field is ignored and nothing changes anywhere.
struct DigitalSpec {
  double sample_rate_hz = 0.0;     ///< Hz; 0: analog
  double computation_delay = 0.0;  ///< s, >= 0
  bool prewarp = true;
  double anti_alias_hz = 0.0;  ///< Hz; 0: none
  int anti_alias_order = 2;    ///< 1 or 2 (LowPassBlock)

  bool enabled() const { return sample_rate_hz > 0; }
  /// T = 1 / sample_rate_hz in s; 0 for an analog controller.
  double SamplePeriod() const { return enabled() ? 1.0 / sample_rate_hz : 0.0; }
};

/// The anti-alias filter LowPassBlock(2 pi anti_alias_hz, anti_alias_order) (input: sensor
/// voltage, output: the sampler's input); StaticGain(1) when anti_alias_hz = 0 or the controller
/// is analog. Throws std::invalid_argument("anti_alias_order: ..." or "anti_alias_hz: ...") as
/// CheckController.
StateSpace AntiAliasFilter(const DigitalSpec& d);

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
  DigitalSpec digital;  ///< default: analog
};

/// One block of the chain in series, named by `label`: "pid" (the parallel P + I + D with the
/// sign e = -y), "lead.<i>", "notch.<i>" (i: the index in `spec`), "lowpass", "delay".
struct ControllerBlock {
  std::string label;
  StateSpace system;
};

/// The chain at spin speed `omega` as its blocks in series order: the notches on at `omega`
/// only. RealizeController is their series connection, its states theirs in this order.
std::vector<ControllerBlock> ControllerChain(const ControllerSpec& spec, double omega);

/// The controller's states after its schedule changes between spin speeds `omega_from` and
/// `omega_to` (a notch switched on or off), given its states `x` (RealizeController at
/// `omega_from`) and its input `e` at that instant: a block present at both speeds keeps its
/// states (a tracking notch whose centre moved included); a block switched on starts at its
/// equilibrium for the signal it now receives held constant (states -A^-1 B v, output H(0) v:
/// bumpless for the slowly varying part of the signal, as a filter enabled in steady state);
/// a block switched off is dropped (the output steps by what it was removing). Throws
/// std::invalid_argument when `x` does not have the chain's state count at `omega_from`.
Eigen::VectorXd TransferControllerStates(const ControllerSpec& spec, double omega_from,
                                         double omega_to, const Eigen::VectorXd& x, double e);

/// The mechanism of TransferControllerStates and its digital counterpart
/// (control/digital.h TransferDiscreteControllerStates): the states of the
/// series chain `to` from those of `from` (`x`, in block order) and the
/// chain's input `e`; blocks matched by label keep their states, a new one
/// starts at its equilibrium for its input held constant (continuous: A x +
/// B v = 0; `discrete`: x = A x + B v). Throws std::invalid_argument when `x`
/// does not have the state count of `from`.
Eigen::VectorXd CarryChainStates(const std::vector<ControllerBlock>& from,
                                 const std::vector<ControllerBlock>& to, const Eigen::VectorXd& x,
                                 double e, bool discrete);

/// The chain realised at spin speed `omega`: input = sensor voltage y (V),
/// output = amplifier command u (V), including the sign e = -y.
/// Throws std::invalid_argument("field: why") for invalid parameters. For a digital spec this is
/// the analog prototype that DiscretizeController (control/digital.h) discretises.
StateSpace RealizeController(const ControllerSpec& spec, double omega);

/// The same chain's transfer function u/y evaluated from the block formulas.
std::complex<double> ControllerTf(const ControllerSpec& spec, double omega, std::complex<double> s);

/// Validates every block (same errors as RealizeController, at any speed) and, for a digital
/// controller, `digital`: throws std::invalid_argument("field: why") for
///  - sample_rate: not finite or negative, or below twice the highest fixed controller corner
///    (P/D roll-off 1 / (2 pi tau), lead poles and zeros, fixed notch centres, the low-pass and
///    anti-alias corners; the message names that corner). Tracking notches move with speed and
///    are not checked here (NyquistWarnings in control/digital.h reports them);
///  - computation_delay: negative or not finite;
///  - anti_alias_order: not 1 or 2; anti_alias_hz: given (not 0) but not positive and finite;
///  - delay: a Pade delay block in a digital chain (its delay is `computation_delay`).
void CheckController(const ControllerSpec& spec);

}  // namespace ambsynth
