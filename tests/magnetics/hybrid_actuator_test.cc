// The hybrid (PM-biased) actuator (magnetics/hybrid_actuator.h): its
// linearised constants against derivatives of its own nonlinear circuit
// (central differences of the exact 2 x 2 solution), the energy balance
// (the back-EMF equals Ki, d lambda / di = L), and the bias flux against the
// series circuit of a magnet and two gaps in parallel done by hand.
#include "ambsynth/magnetics/hybrid_actuator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ambsynth/magnetics/actuator.h"

namespace ambsynth {
namespace {

// A NdFeB-biased pair: Br 1.2 T, 3 mm thick, 2 cm^2; poles of 3 cm^2 at
// 22.5 deg, 0.5 mm gaps; 100 control turns per pole.
HybridActuatorSpec Spec() {
  HybridActuatorSpec s;
  s.control_turns = 100;
  s.gap = 0.5e-3;
  s.pole_area = 3e-4;
  s.pole_angle = 22.5 * 3.14159265358979323846 / 180;
  s.remanence = 1.2;
  s.recoil_permeability = 1.05;
  s.magnet_length = 3e-3;
  s.magnet_area = 2e-4;
  s.resistance = 1.5;
  return s;
}

TEST(HybridActuator, BiasFluxOfTheSeriesCircuit) {
  const HybridActuator a(Spec());
  // By hand: Fm = Br lm / (mu0 mu_rec) = 1.2 * 3e-3 / (mu0 1.05) = 2728.4 A;
  // Rm = lm / (mu0 mu_rec Am) = 1.1368e7 1/H; each gap Rg = g0 / (mu0 A)
  // = 1.3263e6 1/H, two in parallel Rg / 2; total flux Fm / (Rm + Rg / 2),
  // half through each pole face of 3 cm^2.
  const double Fm = 1.2 * 3e-3 / (kMu0 * 1.05), Rm = 3e-3 / (kMu0 * 1.05 * 2e-4);
  const double Rg = 0.5e-3 / (kMu0 * 3e-4);
  const double B0 = 0.5 * Fm / (Rm + 0.5 * Rg) / 3e-4;
  EXPECT_NEAR(a.BiasFlux(), B0, 1e-12 * B0);
  EXPECT_GT(a.BiasFlux(), 0.3);  // a working point of a real design (0.3-0.8 T)
  EXPECT_LT(a.BiasFlux(), 0.8);
  double p1, p2;
  a.Fluxes(0.0, 0.0, &p1, &p2);
  EXPECT_NEAR(p1, p2, 1e-15);
  EXPECT_NEAR(a.Force(0.0, 0.0), 0.0, 1e-12);
}

TEST(HybridActuator, LinearisedConstantsAreTheCircuitsDerivatives) {
  const HybridActuator a(Spec());
  const double hi = 1e-4, hx = 1e-9;
  const double ki = (a.Force(0, hi) - a.Force(0, -hi)) / (2 * hi);
  const double ks = (a.Force(hx, 0) - a.Force(-hx, 0)) / (2 * hx);
  EXPECT_NEAR(ki, a.Ki(), 1e-7 * a.Ki());
  EXPECT_NEAR(ks, a.Ks(), 1e-5 * a.Ks());
  const double L = (a.FluxLinkage(0, hi) - a.FluxLinkage(0, -hi)) / (2 * hi);
  EXPECT_NEAR(L, a.Inductance(), 1e-9 * a.Inductance());
  // Energy balance of the coil pair: the back-EMF coefficient d lambda / dx
  // is the force per ampere.
  const double emf = (a.FluxLinkage(hx, 0) - a.FluxLinkage(-hx, 0)) / (2 * hx);
  EXPECT_NEAR(emf, a.Ki(), 1e-5 * a.Ki());
  EXPECT_EQ(a.BackEmfCoefficient(), a.Ki());
  // The force is odd in (x, i) together and pulls towards the closing gap.
  EXPECT_NEAR(a.Force(1e-5, 0.5), -a.Force(-1e-5, -0.5), 1e-9 * std::abs(a.Force(1e-5, 0.5)));
  EXPECT_GT(a.Force(1e-5, 0.0), 0.0);
}

TEST(HybridActuator, BadSpecsAreRefused) {
  const auto bad = [](auto edit, const char* field) {
    HybridActuatorSpec s = Spec();
    edit(s);
    try {
      HybridActuator a(s);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field, 0), 0u) << e.what();
    }
  };
  bad([](HybridActuatorSpec& s) { s.control_turns = 0; }, "control_turns");
  bad([](HybridActuatorSpec& s) { s.gap = 0.0; }, "gap");
  bad([](HybridActuatorSpec& s) { s.remanence = -1.0; }, "remanence");
  bad([](HybridActuatorSpec& s) { s.magnet_length = 0.0; }, "magnet_length");
  bad([](HybridActuatorSpec& s) { s.pole_angle = 2.0; }, "pole_angle");
  const HybridActuator a(Spec());
  EXPECT_THROW(a.Force(0.6e-3 / std::cos(Spec().pole_angle), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace ambsynth
