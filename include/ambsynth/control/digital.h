// Digital implementation of a controller chain (ControllerSpec::digital), as control-layer
// values; the system layer puts them in the loop.
//
// Discrete state space (sample period T, s):
//
//   x[k+1] = A x[k] + B u[k],   y[k] = C x[k] + D u[k],   G_d(z) = C (z I - A)^-1 B + D.
//
// Tustin (bilinear) transform with optional prewarping at w_p (rad/s):
//
//   s = c (z - 1) / (z + 1),   c = 2 / T,   or   c = w_p / tan(w_p T / 2)   (0 < w_p < pi / T),
//
// so that G_d(z) = G(c (z - 1) / (z + 1)) exactly, and with prewarping G_d(e^{j w_p T}) =
// G(j w_p). On the unit circle z = e^{j w T} the analog frequency seen is c tan(w T / 2): without
// prewarping an analog feature at w_a appears at the digital frequency (2 / T) atan(w_a T / 2)
// (frequency warping; every analog frequency, however high, lands below Nyquist pi / T).
//
// The digital chain (DiscretizeController) is RealizeController's chain (sign e = -y, the same
// blocks in the same order, the same notch schedule and tracking centres h * omega at spin speed
// omega), each block discretised on its own by Tustin at T = spec.digital.SamplePeriod() and,
// when spec.digital.prewarp, prewarped at its characteristic frequency:
//
//   P: 1 / tau_p (tau_p = 0: a static gain, no prewarping)    D: 1 / tau_d
//   I: 1 / tau_int                                           lead: sqrt(z0 p0), its centre
//   notch: its centre w0 (tracking: h * omega), so that the discrete zeros sit exactly at
//          z = e^{+-j w0 T}                                  low-pass: its corner
//
// A block whose characteristic frequency is at or above kPrewarpLimit (0.98) of the Nyquist
// frequency pi / T is discretised without prewarping (NyquistWarnings reports it). A Pade delay
// block is not allowed in a digital chain (CheckController); the digital delay is
// DigitalSpec::computation_delay, applied by the system layer (SampledDataFactor, DiscretizeZoh
// in linalg/sampled.h).
//
// Frequency-domain loop model (the fundamental of the sampled-data loop): with the sampler, the
// controller C_d, the computation delay tau_c and the zero-order hold,
//
//   u(j w) = SampledDataFactor(d, w) C_d(e^{j w T}) e(j w),
//   SampledDataFactor = e^{-j w T / 2} sin(w T / 2) / (w T / 2) e^{-j w tau_c}
//                     = (1 - e^{-j w T}) / (j w T) e^{-j w tau_c}
//
// (the ZOH's response (1 - e^{-j w T}) / (j w) times the sampler's 1 / T). The aliased components
// at w + 2 pi k / T, k != 0, are neglected: valid while the loop (plant and anti-alias filter)
// attenuates them, i.e. well below Nyquist.
//
// Errors: std::invalid_argument("field: why") as for the blocks (control/blocks.h).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "ambsynth/control/controller.h"
#include "ambsynth/control/state_space.h"

namespace ambsynth {

/// Fraction of the Nyquist frequency pi / T from which a block is not prewarped.
inline constexpr double kPrewarpLimit = 0.98;

struct DiscreteStateSpace {
  Eigen::MatrixXd A, B, C, D;
  double T = 0.0;  ///< sample period, s

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(D.cols()); }
  int outputs() const { return static_cast<int>(D.rows()); }

  /// G_d(z) (outputs x inputs), by a dense LU solve of (z I - A); at a pole the result is not
  /// finite (inf/NaN), not an error.
  Eigen::MatrixXcd Response(std::complex<double> z) const;
  /// SISO shorthand: G_d(z)(0, 0).
  std::complex<double> Siso(std::complex<double> z) const { return Response(z)(0, 0); }
};

/// Series connection u -> first -> second -> y, G_d = G_second G_first. Throws
/// std::invalid_argument("T: ...") when the sample periods differ, and for mismatched sizes as
/// Series(StateSpace, StateSpace).
DiscreteStateSpace Series(const DiscreteStateSpace& first, const DiscreteStateSpace& second);
/// Parallel connection with summed outputs, G_d = G_a + G_b; errors as Series.
DiscreteStateSpace Parallel(const DiscreteStateSpace& a, const DiscreteStateSpace& b);

/// Tustin transform of `g` at sample period T (s), prewarped at prewarp_w (rad/s; 0: none), in
/// the balanced form (its entries are of the order of the block's own, c I - A is well
/// conditioned for stable A):
///
///   Ad = (c I - A)^-1 (c I + A),       Bd = sqrt(2 c) (c I - A)^-1 B,
///   Cd = sqrt(2 c) C (c I - A)^-1,     Dd = D + C (c I - A)^-1 B.
///
/// A pole far below Nyquist sits near z = 1 (the integrator's 1 / tau_int: z = 1 - 1e-6 at 20
/// kHz); evaluating G_d near z = 1 then loses ~log10(1 / (w T)) digits to the cancellation in
/// z I - Ad (measured: 1e-10 relative at DC for the seed's chain), inherent in the z form.
/// Throws std::invalid_argument for T <= 0 or not finite ("T: ..."), prewarp_w < 0, not finite
/// or >= pi / T ("prewarp_w: ...", tan(w_p T / 2) blows up; callers discretise without
/// prewarping then), and when c I - A is singular ("g: ...", a pole of g at s = c).
DiscreteStateSpace Tustin(const StateSpace& g, double T, double prewarp_w);

/// The digital chain at spin speed omega (rad/s): input sensor sample y[k] (V), output the
/// controller's command u[k] (V) before the computation delay and the hold. Throws as
/// CheckController, and "sample_rate: ..." for an analog spec (sample_rate_hz = 0).
DiscreteStateSpace DiscretizeController(const ControllerSpec& spec, double omega);

/// The blocks of that chain, each Tustin-discretised (the StateSpace holds the
/// discrete matrices): the parallel P + I + D block ("pid") first, then the
/// leads, notches, low-pass in series. DiscretizeController is their series.
std::vector<ControllerBlock> DiscreteChain(const ControllerSpec& spec, double omega);

/// The digital chain's states after its notch schedule changes between spin
/// speeds `omega_from` and `omega_to`, given its states `x`
/// (DiscretizeController at `omega_from`) and its input sample `e`: as
/// TransferControllerStates (control/controller.h) for the discrete blocks: a
/// block present at both speeds keeps its states, a block switched on starts
/// at its equilibrium for its input held constant (x = (I - A)^-1 B v; a
/// Tustin block keeps the analog block's gain at zero frequency, 1 for a
/// notch), a block switched off is dropped. Throws std::invalid_argument when
/// `x` does not have the chain's state count at `omega_from`.
Eigen::VectorXd TransferDiscreteControllerStates(const ControllerSpec& spec, double omega_from,
                                                 double omega_to, const Eigen::VectorXd& x,
                                                 double e);

/// The same chain evaluated from the block formulas (the *Tf functions of control/blocks.h at
/// s = c_block (z - 1) / (z + 1), c_block of each block's prewarping). Throws as
/// DiscretizeController.
std::complex<double> DiscreteControllerTf(const ControllerSpec& spec, double omega,
                                          std::complex<double> z);
/// The same at several z (the chain built once).
std::vector<std::complex<double>> DiscreteControllerTf(const ControllerSpec& spec, double omega,
                                                       const std::vector<std::complex<double>>& z);

/// The fundamental-frequency factor of sampler, zero-order hold and computation delay at w
/// (rad/s), e^{-j w T / 2} sin(w T / 2) / (w T / 2) e^{-j w tau_c} (see the top of this file;
/// aliasing neglected); 1 for an analog controller. Does not validate `d`.
std::complex<double> SampledDataFactor(const DigitalSpec& d, double w);

/// A frequency that bounds a chain's digital implementation.
struct ControllerCorner {
  std::string block;      ///< e.g. "P roll-off", "lead 1 pole", "notch '1X' centre"
  double w = 0.0;         ///< rad/s
  bool tracking = false;  ///< a tracking notch's centre (moves with speed)
};

/// The chain's corners: the P and D roll-offs 1 / tau (tau > 0), every lead's zero |z0| and pole
/// |p0|, the notch centres, the low-pass corner and (digital, anti_alias_hz > 0) the anti-alias
/// corner. omega (rad/s) given: the notches on at omega, tracking ones at h * omega; nullopt: the
/// fixed notches whatever their schedule and no tracking notches (what CheckController checks
/// the sample rate against). Does not validate (non-positive entries are skipped).
std::vector<ControllerCorner> ControllerCorners(const ControllerSpec& spec,
                                                std::optional<double> omega);

/// Warnings for a digital chain at spin speed omega (rad/s): one message per corner of
/// ControllerCorners(spec, omega) at or above the Nyquist frequency, naming the block, its
/// frequency in Hz and the Nyquist frequency (a tracking notch also the speed in rev/min), and,
/// with prewarping on, one per block whose characteristic frequency is at or above
/// kPrewarpLimit of Nyquist (discretised without prewarping). Empty for analog controllers.
/// Does not validate (CheckController rejects fixed corners above Nyquist; this function still
/// names them).
std::vector<std::string> NyquistWarnings(const ControllerSpec& spec, double omega);

}  // namespace ambsynth
