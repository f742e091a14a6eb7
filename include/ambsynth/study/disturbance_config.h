// Disturbances of a study (`disturbances`) for the harmonic response.
//
//   disturbances:
//     imbalance:                      # forward rotating at 1X, force amount * Omega^2
//       - {node: 81, amount: 2.8e-6 kg*m, phase: 0 deg}
//       - {node: 113, mass: 4.435 kg, eccentricity: 0.635 um, phase: 90 deg}
//     iso1940: {grade: 2.5 mm/s, rotor_mass: 8.87 kg, max_speed: 20000 rpm,
//               planes: [81, 113], phases: [0 deg, 90 deg]}
//     runout:                         # per bearing's sensors
//       - {bearings: [brg_left, brg_right], include: ../configs/disturbances/runout_seed002.yaml}
//       # the table: harmonics: [{order, amplitude, phase}]
//
// Conventions (signals are Re(X e^{j w t})):
//  - Imbalance at a node: F_x = U Omega^2 cos(Omega t + phase),
//    F_y = U Omega^2 sin(Omega t + phase) (forward, x -> y), U = amount = mass *
//    eccentricity. Imbalance is allowed on nodes of spinning bodies only.
//  - ISO 1940: the permissible residual unbalance U = rotor_mass * G / Omega_max
//    (G the grade in mm/s = the permissible e * Omega), split equally over the
//    planes, with the given phases (default 0).
//  - Runout: a sensor at angle 0 (the model x axis) sees
//    r(t) = sum_h amplitude_h cos(h Omega t + phase_h); a sensor at angle theta
//    (bearing frame_angle + sensor angle) sees the same surface a time theta /
//    Omega later, so harmonic h is delayed by h theta:
//    cos(h Omega t + phase_h - h theta). The y sensor at 90 deg thus sees the
//    1X runout 90 deg behind the x sensor, like a forward-whirling orbit.
//  - Harmonic orders are positive integers, each at most once per table;
//    amplitudes are not negative.
#pragma once

#include <string>
#include <vector>

#include "ambsynth/analysis/harmonic_response.h"
#include "ambsynth/magnetics/bearing.h"
#include "ambsynth/rotor/rotor_model.h"
#include "ambsynth/study/config_tree.h"

namespace ambsynth {

struct DisturbanceSpec {
  std::vector<ImbalanceSpec> imbalance;
  std::vector<RunoutSpec> runout;
  bool empty() const { return imbalance.empty() && runout.empty(); }
};

/// Parses `disturbances`; node numbers are checked against the model (and
/// imbalance nodes against its spinning bodies).
DisturbanceSpec ParseDisturbances(const ConfigNode& node, const RotorModelSpec& model,
                                  const std::vector<BearingSpec>& bearings);

}  // namespace ambsynth
