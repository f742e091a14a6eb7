// Force laws of the nonlinear controllers of the `001` seed (feedback
// linearisation and sliding mode), for one actuator axis carrying a mass m.
// They give the force the axis should make; the actuator's exact inverse
// (magnetics/actuator.h Actuator::ControlCurrentFor) turns it into the
// control current, so that the reluctance law's nonlinearity (force growing
// with i^2 / gap^2) and its negative stiffness cancel: feedback linearisation.
//
// Linearised outer loop:   F = -m (kp x + kd x')  (kp = w^2, kd = 2 zeta w):
//   the closed loop m x'' = F is exactly linear, poles of s^2 + kd s + kp.
// Sliding mode:  surface s = x' + lambda x;  F = -m (lambda x' + eta sat(s / phi))
//   (sat the unit saturation; phi > 0 the boundary layer, phi = 0 the sign
//   function). With a matched disturbance |d| <= m (eta - eta0), s s' <= -eta0 |s|
//   outside the layer: s reaches it within |s(0)| / eta0 and stays, then x
//   decays like e^{-lambda t}; with phi = 0 the control chatters (switches
//   sign every sample in discrete time), with phi > 0 it is continuous and the
//   error stays within phi / lambda.
#pragma once

#include <algorithm>
#include <stdexcept>

namespace ambsynth {

struct SlidingModeLaw {
  double mass = 0.0;            ///< kg
  double lambda = 0.0;          ///< 1/s, > 0
  double eta = 0.0;             ///< m/s^2, switching gain, > 0
  double boundary_layer = 0.0;  ///< m/s, phi >= 0 (0: sign)

  void Check() const {
    if (!(mass > 0) || !(lambda > 0) || !(eta > 0) || !(boundary_layer >= 0))
      throw std::invalid_argument(
          "sliding mode: mass, lambda and eta must be positive and the boundary layer >= 0");
  }
  double Surface(double x, double v) const { return v + lambda * x; }
  double Force(double x, double v) const {
    const double s = Surface(x, v);
    const double sat = boundary_layer > 0 ? std::clamp(s / boundary_layer, -1.0, 1.0)
                                          : (s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0));
    return -mass * (lambda * v + eta * sat);
  }
};

struct LinearisedPdLaw {
  double mass = 0.0, kp = 0.0, kd = 0.0;  ///< kg, 1/s^2, 1/s
  double Force(double x, double v) const { return -mass * (kp * x + kd * v); }
};

}  // namespace ambsynth
