// Controller configs: the study's `controllers` list (decentralised: one chain
// per bearing axis).
//
//   controllers:
//     - bearings: [brg_left, brg_right]   # default: every bearing
//       axes: [x, y]                      # default: both
//       include: ../configs/controllers/X.yaml   # optional; keys here override
//       kp: 8                             # P: Kp / (tau_p s + 1)
//       kd: 0.0008 s                      # D: Kd s / (tau_d s + 1)^2
//       cutoff: 1100 Hz                   # sets tau_p = tau_d = 1 / (2 pi cutoff); or
//       tau_p: ..., tau_d: ...            #   give the time constants
//       kint: 80                          # I: Kint / (tau_int s + 1)
//       tau_int: 50 s
//       leads: [{centre: 10000 rad/s, gain: 18} | {zero: -500 rad/s, pole: -5000 rad/s, gain: 10}]
//       notches:
//         - {name: 1X, harmonic: 1, q: 10, on_from: 8000 rpm, on_to: ...}   # tracking h * Omega
//         - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}  # fixed
//       lowpass: {frequency: 3 kHz, order: 1}
//       delay: {time: 50 us, order: 2}
//
// A lead's `zero`/`pole` are the z0, p0 of Kld (s - z0) / (s - p0): negative
// (left half-plane); a pole at or right of the imaginary axis is an error.
// Every bearing axis gets exactly one chain; a chain naming a bearing that does
// not exist, or an axis twice, is an error at its value.
#pragma once

#include <vector>

#include "ambsynth/control/controller.h"
#include "ambsynth/magnetics/bearing.h"
#include "ambsynth/study/config_tree.h"

namespace ambsynth {

/// One ControllerSpec per bearing axis, [2 b + 0] x and [2 b + 1] y, in the
/// order of `bearings`. `node` is the `controllers` list; `where` marks errors
/// about missing chains.
std::vector<ControllerSpec> ParseControllers(const ConfigNode& node,
                                             const std::vector<BearingSpec>& bearings);

}  // namespace ambsynth
