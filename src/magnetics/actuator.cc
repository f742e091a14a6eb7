#include "ambsynth/magnetics/actuator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ambsynth {

namespace {
constexpr double kPiLocal = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
[[noreturn]] void Bad(const char* field, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {}", field, why));
}
}  // namespace

double AwgDiameter(int gauge) {
  if (gauge < 0 || gauge > 40)
    throw std::invalid_argument(fmt::format("unknown wire gauge AWG {} (0-40 supported)", gauge));
  return 0.127e-3 * std::pow(92.0, (36.0 - gauge) / 39.0);
}

double CopperResistivity(double temperature) {
  return 1.7241e-8 * (1.0 + 0.00393 * (temperature - 293.15));
}

Actuator::Actuator(ActuatorSpec spec) : spec_(std::move(spec)) {
  const ActuatorSpec& s = spec_;
  if (s.turns <= 0) Bad("turns", "must be positive");
  if (!(s.gap > 0)) Bad("gap", "must be positive");
  if (!(s.pole_area > 0)) Bad("pole_area", "must be positive");
  if (!(s.pole_angle >= 0 && s.pole_angle < 0.5 * kPiLocal))
    Bad("pole_angle", "must lie in [0, 90) degrees");
  if (!(s.bias_current >= 0)) Bad("bias_current", "must not be negative");
  if (s.max_current > 0 && s.bias_current > s.max_current)
    Bad("bias_current", fmt::format("exceeds max_current ({} A)", s.max_current));
  if (s.iron_path_length > 0 && !(s.iron_relative_permeability > 0))
    Bad("iron_relative_permeability", "must be given and positive with iron_path_length");
  if (s.axes != 1 && s.axes != 2) Bad("axes", "must be 1 or 2");
  if (s.max_control_current < 0) Bad("max_control_current", "must not be negative");
  if (s.max_current < 0) Bad("max_current", "must not be negative");
  if (s.saturation_flux_density < 0) Bad("saturation_flux_density", "must not be negative");
  if (!(s.current_density_limit > 0)) Bad("current_density_limit", "must be positive");
  if (s.static_load < 0) Bad("static_load", "must not be negative");
  if (s.winding.fill_factor < 0 || s.winding.fill_factor > 1)
    Bad("fill_factor", "must lie in (0, 1]");
  if (!(s.winding.temperature > 0)) Bad("temperature", "must be above absolute zero");
  const WindingSpec& w = s.winding;
  if (w.resistance) {
    if (!(*w.resistance > 0)) Bad("resistance", "must be positive");
    if (w.mean_turn_length > 0)
      Bad("mean_turn_length", "is unused when the resistance is given (give one or the other)");
  }
  if (w.wire_gauge != -1 && (w.wire_gauge < 0 || w.wire_gauge > 40))
    Bad("wire_gauge", "unknown wire gauge (AWG 0 to 40 are known)");
  if (w.wire_gauge >= 0 && w.wire_diameter > 0)
    Bad("wire_gauge", "give wire_gauge or wire_diameter, not both");
  if (w.wire_diameter < 0) Bad("wire_diameter", "must be positive");
  if (!w.resistance) {
    if (!(w.wire_diameter > 0) && w.wire_gauge < 0)
      Bad("winding", "give resistance, or wire_diameter or wire_gauge with mean_turn_length");
    if (!(w.mean_turn_length > 0)) Bad("mean_turn_length", "must be positive");
  }
  cos_a_ = std::cos(s.pole_angle);
  k_ = kMu0 * s.turns * s.turns * s.pole_area * cos_a_ / 4.0;
  ge_ = s.gap +
        (s.iron_path_length > 0 ? s.iron_path_length / (2.0 * s.iron_relative_permeability) : 0.0);
}

double Actuator::Ki() const { return 4.0 * k_ * spec_.bias_current / (ge_ * ge_); }
double Actuator::Ks() const {
  const double i0 = spec_.bias_current;
  return 4.0 * k_ * i0 * i0 * cos_a_ / (ge_ * ge_ * ge_);
}
double Actuator::Inductance() const {
  return kMu0 * spec_.turns * spec_.turns * spec_.pole_area / (2.0 * ge_);
}
double Actuator::WireArea() const {
  const WindingSpec& w = spec_.winding;
  double d =
      w.wire_diameter > 0 ? w.wire_diameter : (w.wire_gauge >= 0 ? AwgDiameter(w.wire_gauge) : 0.0);
  return d > 0 ? kPiLocal / 4.0 * d * d : kNaN;
}
double Actuator::Resistance() const {
  const WindingSpec& w = spec_.winding;
  if (w.resistance) return *w.resistance;
  return CopperResistivity(w.temperature) * spec_.turns * w.mean_turn_length / WireArea();
}
double Actuator::ElectricalBandwidthHz() const {
  return Resistance() / (2.0 * kPiLocal * Inductance());
}
double Actuator::BiasFlux() const { return kMu0 * spec_.turns * spec_.bias_current / (2.0 * ge_); }
double Actuator::LoadCapacity() const {
  const double b = spec_.saturation_flux_density;
  return b > 0 ? b * b * spec_.pole_area * cos_a_ / kMu0 : kNaN;
}
double Actuator::SlewRate(double max_voltage) const { return Ki() * max_voltage / Inductance(); }
double Actuator::CopperLossAtBias() const {
  const double i0 = spec_.bias_current;
  return 2.0 * spec_.axes * Resistance() * i0 * i0;
}
double Actuator::CurrentDensityAtBias() const { return spec_.bias_current / WireArea(); }
double Actuator::SlotArea() const {
  const double f = spec_.winding.fill_factor;
  return f > 0 ? spec_.turns * WireArea() / f : kNaN;
}

double Actuator::MagnetForce(double x, double i) const {
  const double g = ge_ - x * cos_a_;
  return k_ * i * i / (g * g);
}
double Actuator::Force(double x, double ic) const {
  const double i0 = spec_.bias_current;
  return MagnetForce(x, i0 + ic) - MagnetForce(-x, i0 - ic);
}
double Actuator::FluxLinkage(double x, double i) const {
  return kMu0 * spec_.turns * spec_.turns * spec_.pole_area * i / (2.0 * (ge_ - x * cos_a_));
}

double Actuator::ControlCurrentFor(double x, double force, bool* saturated) const {
  const double i0 = spec_.bias_current;
  if (saturated) *saturated = false;
  const double hi = Force(x, i0), lo = Force(x, -i0);
  if (force >= hi || force <= lo) {
    if (saturated) *saturated = true;
    return force >= hi ? i0 : -i0;
  }
  const double a1 = ge_ - x * cos_a_, a2 = ge_ + x * cos_a_;
  const double p = 1.0 / (a1 * a1), q = 1.0 / (a2 * a2);
  const double A = p - q, B = 2.0 * i0 * (p + q), G = A * i0 * i0 - force / k_;
  const double disc = std::max(0.0, B * B - 4.0 * A * G);
  return -2.0 * G / (B + std::sqrt(disc));
}

std::vector<std::string> Actuator::Warnings() const {
  std::vector<std::string> w;
  const ActuatorSpec& s = spec_;
  if (s.saturation_flux_density > 0 && BiasFlux() > 0.5 * s.saturation_flux_density)
    w.push_back(
        fmt::format("bias flux {:.3g} T is above half of saturation ({:.3g} T): little "
                    "control range is left before the iron saturates",
                    BiasFlux(), 0.5 * s.saturation_flux_density));
  const double j = CurrentDensityAtBias();
  if (std::isfinite(j) && j > s.current_density_limit)
    w.push_back(fmt::format("current density at bias {:.3g} A/mm^2 exceeds the limit {:.3g} A/mm^2",
                            j * 1e-6, s.current_density_limit * 1e-6));
  if (s.max_current > 0 && s.max_control_current > 0 &&
      s.bias_current + s.max_control_current > s.max_current)
    w.push_back(fmt::format("bias + max control current {:.3g} A exceeds max_current {:.3g} A",
                            s.bias_current + s.max_control_current, s.max_current));
  // Plausibility: radial AMB air gaps lie between about 0.2 and 2 mm; a gap
  // far outside (a value in the wrong unit, 0.5 m for 0.5 mm) is named.
  if (s.gap < 0.1e-3 || s.gap > 3e-3)
    w.push_back(
        fmt::format("air gap {:.4g} mm is far outside AMB practice (0.1-3 mm): a value in "
                    "the wrong unit? (a bare number is metres)",
                    s.gap * 1e3));
  if (s.max_control_current > s.bias_current)
    w.push_back(fmt::format(
        "max control current {:.3g} A exceeds the bias {:.3g} A: beyond the bias one magnet is "
        "off (a coil current cannot go below zero), so the force is no longer Ki ic and the "
        "linearised model does not hold there",
        s.max_control_current, s.bias_current));
  const double fmax = LoadCapacity();
  if (s.static_load > 0 && std::isfinite(fmax) && fmax < s.static_load)
    w.push_back(fmt::format("load capacity {:.4g} N is below the declared static load {:.4g} N",
                            fmax, s.static_load));
  if (s.static_load > 0 && !std::isfinite(fmax))
    w.push_back(
        "a static load is declared but saturation_flux_density is not: load capacity unknown");
  return w;
}

}  // namespace ambsynth
