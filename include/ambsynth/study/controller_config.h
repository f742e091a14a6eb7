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
//                                         # centre leads: gain_as: ratio (default) | dB
//       notches:
//         - {name: 1X, harmonic: 1, q: 10, on_from: 8000 rpm, on_to: ...}   # tracking h * Omega
//         - {name: f7500, centre: 7500 rad/s, q: 10, on_from: 16000 rpm}  # fixed
//       lowpass: {frequency: 3 kHz, order: 1}
//       delay: {time: 50 us, order: 2}    # Pade; not together with `digital`
//       digital: {sample_rate: 20 kHz, computation_delay: 25 us, prewarp: true,
//                 anti_alias: {frequency: 8 kHz, order: 2}}   # optional; default analog
//
// A centre/gain lead's `gain` is the high/low gain ratio g (> 1) of a unit-DC-gain lead, or
// with `gain_as: dB` 20 log10 g (> 0); LeadSpec stores the ratio (control/controller.h).
// `digital` (control/controller.h DigitalSpec, control/digital.h): `sample_rate` > 0 (Hz or
// any frequency unit), at least twice the highest fixed controller corner; `computation_delay`
// >= 0 (default 0; may exceed a sample); `prewarp` (default true) prewarps each block's Tustin
// transform at its own frequency; `anti_alias` (optional) an analog low-pass before the sampler,
// `order` 1 or 2 (default 2).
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
