#include "ambsynth/magnetics/hybrid_actuator.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "ambsynth/magnetics/actuator.h"  // kMu0

namespace ambsynth {
namespace {

void Positive(const char* field, double v) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("{}: hybrid actuator: must be positive (got {})", field, v));
}

}  // namespace

HybridActuator::HybridActuator(const HybridActuatorSpec& s) : spec_(s) {
  if (s.control_turns <= 0)
    throw std::invalid_argument(fmt::format(
        "control_turns: hybrid actuator: must be a positive integer (got {})", s.control_turns));
  Positive("gap", s.gap);
  Positive("pole_area", s.pole_area);
  Positive("remanence", s.remanence);
  Positive("recoil_permeability", s.recoil_permeability);
  Positive("magnet_length", s.magnet_length);
  Positive("magnet_area", s.magnet_area);
  if (!(s.resistance >= 0) || !std::isfinite(s.resistance))
    throw std::invalid_argument(
        fmt::format("resistance: hybrid actuator: must be >= 0 (got {})", s.resistance));
  if (!(std::abs(s.pole_angle) < 0.5 * 3.14159265358979323846))
    throw std::invalid_argument(fmt::format(
        "pole_angle: hybrid actuator: must be below 90 deg (got {} rad)", s.pole_angle));
  Fm_ = s.remanence * s.magnet_length / (kMu0 * s.recoil_permeability);
  Rm_ = s.magnet_length / (kMu0 * s.recoil_permeability * s.magnet_area);
  cos_a_ = std::cos(s.pole_angle);
}

void HybridActuator::Fluxes(double x, double i, double* phi1, double* phi2) const {
  const double A = spec_.pole_area, g = spec_.gap, c = x * cos_a_;
  if (!(std::abs(c) < g))
    throw std::invalid_argument(
        fmt::format("hybrid actuator: displacement {:.6g} m closes a gap of {:.6g} m", x, g));
  const double R1 = (g - c) / (kMu0 * A), R2 = (g + c) / (kMu0 * A);
  const double Nc = spec_.control_turns;
  // [Rm + R1, Rm; Rm, Rm + R2] [phi1; phi2] = [Fm + Nc i; Fm - Nc i].
  const double a11 = Rm_ + R1, a12 = Rm_, a22 = Rm_ + R2;
  const double det = a11 * a22 - a12 * a12;
  const double b1 = Fm_ + Nc * i, b2 = Fm_ - Nc * i;
  *phi1 = (a22 * b1 - a12 * b2) / det;
  *phi2 = (a11 * b2 - a12 * b1) / det;
}

double HybridActuator::Force(double x, double i) const {
  double p1, p2;
  Fluxes(x, i, &p1, &p2);
  return cos_a_ * (p1 * p1 - p2 * p2) / (2 * kMu0 * spec_.pole_area);
}

double HybridActuator::FluxLinkage(double x, double i) const {
  double p1, p2;
  Fluxes(x, i, &p1, &p2);
  return spec_.control_turns * (p1 - p2);
}

double HybridActuator::BiasFlux() const {
  const double Rg = spec_.gap / (kMu0 * spec_.pole_area);
  return Fm_ / ((2 * Rm_ + Rg) * spec_.pole_area);
}

double HybridActuator::Ki() const {
  return 2 * spec_.pole_area * BiasFlux() * spec_.control_turns * cos_a_ / spec_.gap;
}

double HybridActuator::Ks() const {
  const double B0 = BiasFlux();
  return 2 * spec_.pole_area * B0 * B0 * cos_a_ * cos_a_ / (kMu0 * spec_.gap);
}

double HybridActuator::Inductance() const {
  const double Nc = spec_.control_turns;
  return 2 * kMu0 * Nc * Nc * spec_.pole_area / spec_.gap;
}

}  // namespace ambsynth
