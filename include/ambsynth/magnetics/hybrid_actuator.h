// Hybrid (permanent-magnet-biased) magnetic actuator, one axis: the `003`
// seed's actuator type (its text gives no magnetic circuit; this one is
// derived here, the standard lumped circuit of a PM-biased pair).
//
// Circuit (ideal iron, no leakage or fringing): a permanent magnet in the
// middle leg, an MMF source Fm = Br lm / (mu0 mu_rec) behind its reluctance
// Rm = lm / (mu0 mu_rec Am) (remanence Br, recoil relative permeability
// mu_rec, length lm, area Am), drives the bias flux through two opposed pole
// gaps in parallel, of reluctance
//   R1 = (g0 - x cos a) / (mu0 A),   R2 = (g0 + x cos a) / (mu0 A)
// (x along the axis towards pole 1, a the pole's angle to the axis). The
// control coils (Nc turns on each pole, in series and opposed) add +Nc i to
// the loop of gap 1 and -Nc i to that of gap 2:
//   Fm + Nc i = Rm (phi1 + phi2) + R1 phi1,
//   Fm - Nc i = Rm (phi1 + phi2) + R2 phi2,
// a 2 x 2 linear system for the gap fluxes. Force along the axis (the
// pressure B^2 / (2 mu0) on each pole face):
//   F(x, i) = cos(a) (phi1^2 - phi2^2) / (2 mu0 A),
// flux linkage of the coil pair lambda = Nc (phi1 - phi2).
// At the centre, with the bias flux density B0 = Fm / ((2 Rm + Rg) A),
// Rg = g0 / (mu0 A):
//   Ki = 2 A B0 Nc cos(a) / g0,      Ks = 2 A B0^2 cos(a)^2 / (mu0 g0),
//   L  = 2 mu0 Nc^2 A / g0,          back-EMF d lambda / dx = Ki,
// so that v = R i + L di/dt + Ki x' (the pair in series). No bias current:
// the bias is the magnet's, and only the control current heats the coils.
#pragma once

#include <string>

namespace ambsynth {

struct HybridActuatorSpec {
  int control_turns = 0;              ///< Nc per pole (the two poles' coils in series, opposed)
  double gap = 0.0;                   ///< g0, m
  double pole_area = 0.0;             ///< A, m^2 per pole face
  double pole_angle = 0.0;            ///< a, rad
  double remanence = 0.0;             ///< Br, T
  double recoil_permeability = 1.05;  ///< mu_rec (NdFeB about 1.05)
  double magnet_length = 0.0;         ///< lm, m (along its magnetisation)
  double magnet_area = 0.0;           ///< Am, m^2
  double resistance = 0.0;            ///< ohm, the coil pair
};

class HybridActuator {
 public:
  /// Throws std::invalid_argument naming the field for a non-physical spec.
  explicit HybridActuator(const HybridActuatorSpec& spec);
  const HybridActuatorSpec& spec() const { return spec_; }

  double BiasFlux() const;                            ///< B0, T, in each gap at the centre
  double Ki() const;                                  ///< N/A
  double Ks() const;                                  ///< N/m, destabilising (> 0)
  double Inductance() const;                          ///< H, the coil pair
  double BackEmfCoefficient() const { return Ki(); }  ///< V s/m, the coil pair

  /// The gap fluxes (Wb) at displacement x (m) and control current i (A).
  void Fluxes(double x, double i, double* phi1, double* phi2) const;
  double Force(double x, double i) const;        ///< N along the axis
  double FluxLinkage(double x, double i) const;  ///< Wb-turns of the coil pair

 private:
  HybridActuatorSpec spec_;
  double Fm_ = 0.0, Rm_ = 0.0, cos_a_ = 1.0;
};

}  // namespace ambsynth
