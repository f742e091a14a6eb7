#include "ambsynth/control/pole_placement.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ambsynth/linalg/dense_eigen.h"

namespace ambsynth {
namespace {

using cd = std::complex<double>;

std::string Format(const std::vector<cd>& r) {
  std::string s;
  for (const cd& x : r) {
    if (!s.empty()) s += ", ";
    s += x.imag() == 0.0 ? fmt::format("{:.6g}", x.real())
                         : fmt::format("{:.6g}{:+.6g}j", x.real(), x.imag());
  }
  return s;
}

void Positive(const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("pole placement: {} must be positive (got {})", what, v));
}

}  // namespace

DesiredCubic DesiredCubic::FromSeedForm(double w0, double zeta, double alpha) {
  Positive("the natural frequency", w0);
  Positive("the damping ratio", zeta);
  Positive("alpha (the real pole at -alpha w0)", alpha);
  return {w0 * (2 * zeta + alpha), w0 * w0 * (1 + 2 * zeta * alpha), alpha * w0 * w0 * w0};
}

DesiredCubic DesiredCubic::FromPoles(const std::vector<cd>& poles) {
  if (poles.size() != 3)
    throw std::invalid_argument(
        fmt::format("pole placement: a PID places 3 poles (got {})", poles.size()));
  for (const cd& p : poles)
    if (!(p.real() < 0) || !std::isfinite(p.real()) || !std::isfinite(p.imag()))
      throw std::invalid_argument(fmt::format(
          "pole placement: the requested pole {} is not in the left half-plane", Format({p})));
  // (s - p1)(s - p2)(s - p3): real coefficients only for conjugate pairs.
  const cd c2 = -(poles[0] + poles[1] + poles[2]);
  const cd c1 = poles[0] * poles[1] + poles[0] * poles[2] + poles[1] * poles[2];
  const cd c0 = -poles[0] * poles[1] * poles[2];
  const double scale = std::abs(c2) + std::abs(c1) + std::abs(c0);
  if (std::abs(c2.imag()) + std::abs(c1.imag()) + std::abs(c0.imag()) > 1e-12 * scale)
    throw std::invalid_argument(fmt::format(
        "pole placement: complex poles must come in conjugate pairs (got {})", Format(poles)));
  return {c2.real(), c1.real(), c0.real()};
}

std::vector<cd> DesiredCubic::Roots() const {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, 3);  // companion matrix
  c(0, 0) = -a2;
  c(0, 1) = -a1;
  c(0, 2) = -a0;
  c(1, 0) = c(2, 1) = 1.0;
  const GeneralEigenResult e = GeneralEigen(c, false);
  return {e.values.data(), e.values.data() + e.values.size()};
}

PidPlacement PlacePidPoles(const RigidAxisPlant& plant, const DesiredCubic& d) {
  Positive("the mass", plant.mass);
  Positive("Ki", plant.ki);
  Positive("the amplifier gain", plant.amplifier_gain);
  Positive("the sensor gain", plant.sensor_gain);
  if (!(plant.ks >= 0) || !std::isfinite(plant.ks))
    throw std::invalid_argument(fmt::format("pole placement: Ks must be >= 0 (got {})", plant.ks));
  if (!(plant.current_corner >= 0) || !std::isfinite(plant.current_corner))
    throw std::invalid_argument(fmt::format(
        "pole placement: the current-loop corner must be >= 0 (got {})", plant.current_corner));
  // Routh-Hurwitz for the cubic: every root in the open left half-plane.
  if (!(d.a2 > 0 && d.a0 > 0 && d.a2 * d.a1 > d.a0))
    throw std::invalid_argument(
        fmt::format("pole placement: the requested poles ({}) are not all in the left half-plane",
                    Format(d.Roots())));
  const double m = plant.mass, ks = plant.ks;
  const double g = plant.ki * plant.amplifier_gain * plant.sensor_gain;
  PidPlacement out;
  out.poles = d.Roots();
  const double wc = plant.current_corner;
  if (wc == 0.0) {
    out.kd = m * d.a2 / g;
    out.kp = (m * d.a1 + ks) / g;
    out.ki = m * d.a0 / g;
    return out;
  }
  const double p = wc - d.a2;  // the fourth pole is -p
  if (!(p > 0))
    throw std::invalid_argument(fmt::format(
        "pole placement: the requested poles need a faster current loop: their sum "
        "{:.6g} 1/s must stay below the current-loop corner {:.6g} rad/s (the fourth pole is "
        "at -(corner - sum))",
        d.a2, wc));
  out.kd = (m * (p * d.a2 + d.a1) + ks) / (g * wc);
  out.kp = (m * (p * d.a1 + d.a0) / wc + ks) / g;
  out.ki = m * p * d.a0 / (g * wc);
  out.poles.push_back(-p);
  return out;
}

}  // namespace ambsynth
