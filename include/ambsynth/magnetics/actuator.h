// Radial heteropolar magnetic actuator, one bearing: two orthogonal axes,
// each a pair of opposed pole pairs driven differentially (bias i0 plus and
// minus the control current ic).
//
// Geometry and symbols (SI):
//   N   turns of one pole-pair coil            g0  nominal air gap (m)
//   A   area of one pole face (m^2)             a   pole half-angle: angle between a
//   i0  bias current (A)                            pole's axis and the actuator axis
//   l_fe, mu_r  mean iron path of one pole-pair loop and its relative permeability
// A pole pair is one magnetic loop with two air gaps in series; the iron adds
// l_fe / mu_r to the air path 2 g, so the effective gap per pole is
//   ge = g0 + l_fe / (2 mu_r).
// Displacement x along the axis, towards the magnet, shortens each of its pole
// gaps by x cos(a). From the co-energy of one magnet, with
//   k = mu0 N^2 A cos(a) / 4:
//   flux linkage   lambda(x, i) = mu0 N^2 A i / (2 (ge - x cos a))
//   inductance     L = mu0 N^2 A / (2 ge)
//   magnet force   F1(x, i) = k i^2 / (ge - x cos a)^2         (towards the magnet)
//   axis force     F(x, ic) = F1(x, i0 + ic) - F1(-x, i0 - ic)
//   linearised     F = Ki ic + Ks x,  Ki = 4 k i0 / ge^2,  Ks = 4 k i0^2 cos(a) / ge^3
//   back-EMF       each control coil sees d lambda/dx = Ki / 2 (so v = R ic + L dic/dt + (Ki/2) x')
//   bias flux      B0 = mu0 N i0 / (2 ge)
//   load capacity  Fmax = Bsat^2 A cos(a) / mu0        (one magnet saturated, the other off)
//   slew limit     dF/dt = Ki Vmax / L = 2 i0 Vmax cos(a) / ge
//
// Decision (see README "Magnetic bearings"): ROSS's magnetic bearing element and
// the Schweitzer-Maslen closed form write the gap as g0 - x, i.e. Ks = 4 k i0^2 / g0^3,
// whose back-EMF would not match its force constant unless a = 0. ambsynth keeps
// the exact pole geometry (gap g0 - x cos a), so force, flux linkage and back-EMF
// derive from one co-energy: Ki is the same, Ks is cos(a) times ROSS's (0.924 for an
// 8-pole bearing); for a = 0 (the `000` seed's horseshoes) they coincide.
// Ks is reported positive; it enters the plant as the negative stiffness -Ks.
//
// The winding's resistance is given, or follows from the wire: R = rho_cu(T) N l_mt / A_wire,
// rho_cu(T) = 1.7241e-8 (1 + 0.00393 (T - 293.15 K)) ohm m (IEC 60028 annealed copper).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ambsynth {

constexpr double kMu0 = 4e-7 * 3.14159265358979323846;  ///< H/m (classical value)

/// The coil: its resistance given (a measured value; the wire, if also given,
/// then only sets the current density), or computed from the wire.
struct WindingSpec {
  std::optional<double> resistance;  ///< ohm, of one pole-pair coil; or from the wire:
  double wire_diameter = 0.0;        ///< m, bare copper (or from wire_gauge)
  int wire_gauge = -1;               ///< AWG 0..40; -1: not given
  double mean_turn_length = 0.0;     ///< m
  double temperature = 293.15;       ///< K, of the copper
  double fill_factor = 0.0;          ///< copper / slot area, for the slot area estimate
};

struct ActuatorSpec {
  int turns = 0;                            ///< per pole-pair coil
  double gap = 0.0;                         ///< m
  double pole_area = 0.0;                   ///< m^2, one pole face
  double pole_angle = 0.0;                  ///< rad, half-angle of a pole pair
  double bias_current = 0.0;                ///< A
  double iron_path_length = 0.0;            ///< m, per pole-pair loop; 0: ideal iron
  double iron_relative_permeability = 0.0;  ///< required when iron_path_length > 0
  double saturation_flux_density = 0.0;     ///< T; 0: not given
  double max_current = 0.0;                 ///< A, coil rating; 0: not given
  double max_control_current = 0.0;         ///< A; 0: not given
  double current_density_limit = 6e6;       ///< A/m^2 (continuous, at bias)
  double static_load = 0.0;                 ///< N the study declares for this bearing
  int axes = 2;                             ///< controlled axes (coils = 2 per axis)
  /// rad/s; > 0: the force lags the coil current by a first-order eddy-current
  /// lag, F = Ki ic / (1 + s / eddy_current_corner) (solid or thick-laminated
  /// iron); 0: none (the default: thin laminations). Used by the closed loop only.
  double eddy_current_corner = 0.0;
  WindingSpec winding;
};

/// AWG bare wire diameter (m): 0.127 mm * 92^((36 - n) / 39). Throws
/// std::invalid_argument outside 0..40.
double AwgDiameter(int gauge);

/// Copper resistivity at temperature T (K), ohm m.
double CopperResistivity(double temperature);

/// Immutable actuator with its derived properties. The constructor checks the
/// spec (throws std::invalid_argument naming the field).
class Actuator {
 public:
  explicit Actuator(ActuatorSpec spec);

  const ActuatorSpec& spec() const { return spec_; }
  double k() const { return k_; }                           ///< N m^2 / A^2
  double effective_gap() const { return ge_; }              ///< m
  double Ki() const;                                        ///< N/A
  double Ks() const;                                        ///< N/m, destabilising (> 0)
  double Inductance() const;                                ///< H, one coil
  double Resistance() const;                                ///< ohm, one coil
  double ElectricalBandwidthHz() const;                     ///< R / (2 pi L)
  double BiasFlux() const;                                  ///< T
  double LoadCapacity() const;                              ///< N; NaN without Bsat
  double SlewRate(double max_voltage) const;                ///< N/s
  double CopperLossAtBias() const;                          ///< W, all coils
  double WireArea() const;                                  ///< m^2; NaN without wire
  double CurrentDensityAtBias() const;                      ///< A/m^2; NaN without wire
  double SlotArea() const;                                  ///< m^2 per coil; NaN without wire/fill
  double BackEmfCoefficient() const { return 0.5 * Ki(); }  ///< V s/m per coil

  /// Force of one magnet (N, towards it) at displacement x towards it, current i.
  double MagnetForce(double x, double i) const;
  /// Net force along the axis (N) at displacement x, control current ic.
  double Force(double x, double ic) const;
  /// Flux linkage of one coil (Wb) at displacement x towards its magnet, current i.
  double FluxLinkage(double x, double i) const;
  /// The control current ic with Force(x, ic) = force: the exact inverse on
  /// |ic| <= i0 (both coil currents non-negative, where the force rises
  /// monotonically with ic; feedback linearisation). With p = 1/(ge - x cos a)^2,
  /// q = 1/(ge + x cos a)^2 the force is the quadratic
  ///   F / k = (p - q) ic^2 + 2 i0 (p + q) ic + (p - q) i0^2,
  /// solved by the root continuous with the linear one, ic = -2 g / (b + sqrt(b^2 - 4 a g)).
  /// A force outside [Force(x, -i0), Force(x, i0)] gives the limit current
  /// and sets *saturated.
  double ControlCurrentFor(double x, double force, bool* saturated = nullptr) const;

  /// Unsound-but-valid design points, as readable sentences.
  std::vector<std::string> Warnings() const;

 private:
  ActuatorSpec spec_;
  double k_ = 0.0, ge_ = 0.0, cos_a_ = 1.0;
};

}  // namespace ambsynth
