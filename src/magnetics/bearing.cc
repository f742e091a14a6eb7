#include "ambsynth/magnetics/bearing.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace ambsynth {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
}

Amplifier::Amplifier(const AmplifierSpec& spec, double R, double L) : spec_(spec), R_(R), L_(L) {
  if (!(spec_.gain > 0)) throw std::invalid_argument("gain: must be positive");
  if (spec_.bandwidth_hz > 0 && spec_.loop_gain > 0)
    throw std::invalid_argument("bandwidth: give bandwidth or loop_gain, not both");
  if (!(R_ > 0 && L_ > 0))
    throw std::invalid_argument("coil: resistance and inductance must be positive");
  if (spec_.bandwidth_hz > 0) {
    loop_gain_ = kTwoPi * spec_.bandwidth_hz * L_;
  } else if (spec_.loop_gain > 0) {
    loop_gain_ = spec_.loop_gain;
  } else {
    throw std::invalid_argument("bandwidth: give the current-loop bandwidth or loop_gain");
  }
  if (spec_.max_voltage < 0) throw std::invalid_argument("max_voltage: must not be negative");
  if (spec_.max_current < 0) throw std::invalid_argument("max_current: must not be negative");
}

double Amplifier::LoopGain() const { return loop_gain_; }
double Amplifier::CornerRadPerSec() const { return loop_gain_ / L_; }
double Amplifier::BandwidthHz() const { return CornerRadPerSec() / kTwoPi; }

double Amplifier::VoltageLimitedBandwidthHz(double current_amplitude) const {
  if (!(spec_.max_voltage > 0) || !(current_amplitude > 0)) return 0.0;
  const double ratio = spec_.max_voltage / current_amplitude;  // |R + j w L| <= ratio
  if (ratio <= R_) return 0.0;
  return std::sqrt(ratio * ratio - R_ * R_) / (L_ * kTwoPi);
}

EquivalentStiffness EquivalentPdStiffness(const Actuator& actuator, const AmplifierSpec& amplifier,
                                          const SensorSpec& sensor, const EquivalentPd& pd) {
  const double loop = actuator.Ki() * amplifier.gain * sensor.gain;
  return {loop * pd.kp - actuator.Ks(), loop * pd.kd};
}

std::vector<std::string> BearingWarnings(const BearingSpec& b) {
  const Actuator act(b.actuator);
  std::vector<std::string> w = act.Warnings();
  const ActuatorSpec& a = b.actuator;
  const double peak = a.bias_current + a.max_control_current;
  if (b.amplifier.max_current > 0 && a.max_control_current > 0 && peak > b.amplifier.max_current)
    w.push_back(fmt::format(
        "bias + max control current {:.3g} A exceeds the amplifier's max_current {:.3g} A", peak,
        b.amplifier.max_current));
  if (b.equivalent_pd) {
    for (const auto* s : {&b.sensor_x, &b.sensor_y}) {
      const EquivalentStiffness e = EquivalentPdStiffness(act, b.amplifier, *s, *b.equivalent_pd);
      if (e.k <= 0) {
        w.push_back(
            fmt::format("equivalent PD stiffness {:.4g} N/m is not positive: Kp does not "
                        "overcome the negative stiffness Ks = {:.4g} N/m",
                        e.k, act.Ks()));
        break;
      }
    }
  }
  return w;
}

}  // namespace ambsynth
