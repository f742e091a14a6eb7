// PID gains of one AMB axis from desired closed-loop poles: characteristic-
// polynomial matching (the `003` seed's eqs. 48-59, re-derived here: the OCR
// of its algebra is garbled and its eqs. 52-59 do not follow from its 48-51).
//
// Model (one axis of a rigid rotor; m the mass the bearing carries, for a
// symmetric rotor on two bearings half its mass):
//
//   m x'' = Ks x + Ki i                  (Ks > 0: the negative stiffness)
//   i = ga u                             (ideal current source), or
//   i = ga wc / (s + wc) u               (the current loop, corner wc; the
//                                         amplifier of magnetics/bearing.h)
//   y = Gs x,  e = -y,  u = (Kp + KI / s + Kd s) e   (ideal PID)
//
// With g = Ki ga Gs the characteristic polynomial is
//
//   ideal current:  m s^3 + g Kd s^2 + (g Kp - Ks) s + g KI,
//   current loop:   m s (s + wc)(s^2 - Ks / m) + g wc (Kd s^2 + Kp s + KI)
//                 = m [s^4 + wc s^3 + ((g wc Kd - Ks) / m) s^2
//                      + (wc (g Kp - Ks) / m) s + g wc KI / m].
//
// Desired: a monic cubic s^3 + a2 s^2 + a1 s + a0, from three poles or from
// the seed's form (51),
//
//   s^3 + w0 (2 zeta + alpha) s^2 + w0^2 (1 + 2 zeta alpha) s + alpha w0^3
//     = (s + alpha w0)(s^2 + 2 zeta w0 s + w0^2):
//
// a pair of natural frequency w0 and damping ratio zeta (the seed's epsilon)
// and a real pole at -alpha w0. Matching coefficients:
//
//   ideal current:  Kd = m a2 / g,  Kp = (m a1 + Ks) / g,  KI = m a0 / g;
//   current loop:   the s^3 coefficient is wc whatever the gains, so the
//                   quartic is (s + p)(cubic) with p = wc - a2 (the fourth
//                   pole, -p, must be stable: a2 < wc), and
//                   Kd = (m (p a2 + a1) + Ks) / (g wc),
//                   Kp = (m (p a1 + a0) / wc + Ks) / g,
//                   KI = m p a0 / (g wc).
//
// The model leaves out the back-EMF, eddy currents, the sensor's bandwidth,
// the chain's roll-offs and the rotor's flexibility: the study's closed-loop
// analysis of the resulting controller shows where its poles really are.
// ControllerSpec realises the integrator as Kint / (tau_int s + 1), so KI is
// Kint / tau_int with tau_int well below the requested poles' frequencies.
#pragma once

#include <complex>
#include <vector>

namespace ambsynth {

struct RigidAxisPlant {
  double mass = 0.0;            ///< kg carried by the axis
  double ki = 0.0;              ///< N/A
  double ks = 0.0;              ///< N/m (negative stiffness, > 0)
  double amplifier_gain = 0.0;  ///< A/V
  double current_corner = 0.0;  ///< rad/s; 0: ideal current source
  double sensor_gain = 0.0;     ///< V/m
};

/// The desired cubic s^3 + a2 s^2 + a1 s + a0.
struct DesiredCubic {
  double a2 = 0.0, a1 = 0.0, a0 = 0.0;
  /// The seed's form (51): w0 (rad/s) > 0, zeta > 0, alpha > 0.
  static DesiredCubic FromSeedForm(double w0, double zeta, double alpha);
  /// Three poles (complex ones in conjugate pairs), all with Re < 0.
  static DesiredCubic FromPoles(const std::vector<std::complex<double>>& poles);
  std::vector<std::complex<double>> Roots() const;
};

struct PidPlacement {
  double kp = 0.0;  ///< V/V
  double kd = 0.0;  ///< V s/V
  double ki = 0.0;  ///< V/(V s): the ideal integral gain KI
  /// The closed loop's poles the gains give (the cubic's, and with a current
  /// loop the fourth, -(wc - a2)).
  std::vector<std::complex<double>> poles;
};

/// The gains (see header). Throws std::invalid_argument, naming the quantity,
/// when the plant is not physical (mass, Ki, gains <= 0, Ks < 0), the cubic
/// has a root with Re >= 0, or the fourth pole of a current loop would not
/// be stable (a2 >= wc: the requested poles need a faster current loop).
PidPlacement PlacePidPoles(const RigidAxisPlant& plant, const DesiredCubic& desired);

}  // namespace ambsynth
