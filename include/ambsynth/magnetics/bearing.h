// Power amplifier, position sensor and the magnetic bearing that combines
// them with an actuator.
//
// Amplifier (one per controlled axis, driving that axis's control current):
// a transconductance amplifier whose inner current loop is a PI controller
// with its zero on the coil pole R/L. The command-to-current response is then
//   ic(s) / u(s) = gain / (1 + s / w_c),   w_c = loop_gain / L,
// and the voltage across the coil is v = R ic + L dic/dt + (Ki / 2) x'
// (actuator.h). Give either `bandwidth` (w_c / 2 pi, Hz) or `loop_gain` (the
// proportional gain of the current loop, V/A). The linear analyses report
// against max_voltage and max_current; time simulation saturates at them.
// An optional `delay` (PWM and current sensing) precedes the current loop.
//
// Sensor: gain (V/m) with a first-order low-pass of `bandwidth` (Hz; 0 =
// ideal), measuring its node relative to a reference node (a stator node for
// the flywheel) or to ground, along a direction at `angle` in the bearing
// plane (0 = x, 90 deg = y).
//
// Bearing: actuator + amplifier + one sensor per axis acting between a rotor
// node and a stator node (or ground). The bearing's x/y frame may be rotated by
// `frame_angle` from the model's x/y.
//
// Equivalent PD (open-loop studies before controllers exist, as ROSS's
// magnetic bearing element): an ideal PD law u = Kp e + Kd e' on the sensor
// signal e = sensor_gain x gives, per axis,
//   k_eq = Ki gain sensor_gain Kp - Ks,   c_eq = Ki gain sensor_gain Kd,
// ignoring amplifier, coil and sensor dynamics.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ambsynth/magnetics/actuator.h"

namespace ambsynth {

struct AmplifierSpec {
  double gain = 0.0;          ///< A/V, command to control current
  double bandwidth_hz = 0.0;  ///< closed current-loop bandwidth (Hz); or
  double loop_gain = 0.0;     ///< V/A, current-loop proportional gain
  double max_voltage = 0.0;   ///< V, supply; 0: not given
  double max_current = 0.0;   ///< A, amplifier output limit; 0: not given
  /// s, >= 0: PWM and current-sensing delay from the command to the current
  /// loop (a pure delay e^{-s delay} in front of ic/u; about half a PWM period
  /// plus the current filter's group delay). Frequency responses use it
  /// exactly; a continuous eigen-analysis by a Pade approximant of
  /// `delay_order` (the system layer, system/closed_loop.h); a sampled-data
  /// loop exactly, with the controller's computation delay.
  double delay = 0.0;
  int delay_order = 4;
};

/// Amplifier acting on a given coil (its R and L). With the PI zero on the coil
/// pole any positive loop gain is a stable current loop, so the bandwidth may
/// be given freely; the voltage limit then bounds the large-signal bandwidth.
class Amplifier {
 public:
  Amplifier(const AmplifierSpec& spec, double coil_resistance, double coil_inductance);
  const AmplifierSpec& spec() const { return spec_; }
  double gain() const { return spec_.gain; }
  double BandwidthHz() const;      ///< closed current-loop bandwidth
  double LoopGain() const;         ///< V/A
  double CornerRadPerSec() const;  ///< w_c = loop_gain / L
  /// Highest frequency (Hz) at which a sinusoidal control current of the given
  /// amplitude (A) fits under max_voltage: |R + j w L| ic <= Vmax (back-EMF
  /// ignored). 0 when no max_voltage is given or even DC does not fit.
  double VoltageLimitedBandwidthHz(double current_amplitude) const;

 private:
  AmplifierSpec spec_;
  double R_ = 0.0, L_ = 0.0, loop_gain_ = 0.0;
};

struct SensorSpec {
  double gain = 0.0;          ///< V/m
  double bandwidth_hz = 0.0;  ///< first-order corner; 0: ideal
  int node = -1;              ///< measured node (0-based); -1: the bearing's rotor node
  int reference_node = -1;    ///< -1: the bearing's stator node (or ground if none); -2: ground
  double angle = 0.0;         ///< rad, direction in the bearing plane
};

struct EquivalentPd {
  double kp = 0.0;  ///< V/V (controller output per sensor volt)
  double kd = 0.0;  ///< V s/V
};

struct BearingSpec {
  std::string name;
  int rotor_node = -1;       ///< 0-based
  int stator_node = -1;      ///< 0-based; -1: reacts on ground
  double frame_angle = 0.0;  ///< rad
  ActuatorSpec actuator;
  AmplifierSpec amplifier;
  SensorSpec sensor_x, sensor_y;
  std::optional<EquivalentPd> equivalent_pd;
  double catcher_clearance =
      0.0;  ///< m, radial clearance of the catcher (backup) bearing; 0: not given
};

/// k_eq (N/m) and c_eq (N s/m) of the equivalent PD law (see header).
struct EquivalentStiffness {
  double k = 0.0;
  double c = 0.0;
};
EquivalentStiffness EquivalentPdStiffness(const Actuator& actuator, const AmplifierSpec& amplifier,
                                          const SensorSpec& sensor, const EquivalentPd& pd);

/// The actuator's warnings plus those of the whole bearing: coil current
/// (bias + max control current) above the amplifier's current limit, and an
/// equivalent PD law too weak to overcome the negative stiffness Ks.
std::vector<std::string> BearingWarnings(const BearingSpec& bearing);

}  // namespace ambsynth
