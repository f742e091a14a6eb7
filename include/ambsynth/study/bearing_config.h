// Magnetic bearing configs: the actuator, amplifier and sensor blocks of
// configs/bearings/*.yaml and of the study's `model.bearings` entries.
//
// A bearing (one mapping; usually `include: ../bearings/X.yaml` plus the
// model-specific keys):
//
//   name:         bearing name (also the name of its equivalent spring)
//   rotor_node:   node the actuator acts on (1-based, global)
//   stator_node:  node that takes the reaction; absent: ground
//   frame_angle:  rotation of the bearing's x/y axes from the model's (default 0)
//   actuator:
//     turns, gap, pole_area, pole_angle, bias_current,
//     iron_path_length, iron_relative_permeability, saturation_flux_density,
//     max_current, max_control_current, current_density_limit, static_load, axes,
//     eddy_current_corner (a frequency; optional first-order lag of the force),
//     winding: {resistance} | {wire_diameter | wire_gauge, mean_turn_length,
//                              temperature ("20 degC" or "293.15 K"), fill_factor}
//   amplifier:    {gain (A/V), bandwidth (Hz) | loop_gain (V/A), max_voltage, max_current,
//                  delay (s, PWM and current sensing), delay_order (Pade, default 4)}
//   sensor:       {gain (V/m), bandwidth (Hz)}  for both axes, or
//   sensor_x / sensor_y: {gain, bandwidth, node, reference_node (number or
//                 "ground"), angle (default 0 for x, 90 deg for y)}
//   catcher_clearance: radial clearance of the catcher bearing (displacement margin)
//   equivalent_pd: {kp, kd (s)}  optional: the ideal-PD reduction used by open-loop
//                 studies (magnetics/bearing.h); the bearing then becomes a spring.
//
// `ambsynth actuator FILE` reads either a bearing mapping like this one (node
// keys are then optional and not range-checked) or a bare actuator mapping.
// Every error is an InputError at the offending value; the checks of the
// magnetics layer (Actuator, Amplifier) are reported at the key they name.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ambsynth/magnetics/bearing.h"
#include "ambsynth/study/config_tree.h"

namespace ambsynth {

/// Resolves a node reference (1-based in the file) to a 0-based index, with
/// its own range check and error. Null: numbers are taken as they are.
using NodeResolver = std::function<int(const ConfigNode& value, const std::string& key)>;

ActuatorSpec ParseActuator(const ConfigNode& node);
/// Needs the coil (R, L) to check the current loop.
AmplifierSpec ParseAmplifier(const ConfigNode& node, const Actuator& coil);
BearingSpec ParseBearing(const ConfigNode& node, const NodeResolver& nodes, bool require_nodes);

/// What `ambsynth actuator FILE` reads: an actuator, optionally inside a bearing.
struct ActuatorFile {
  ActuatorSpec actuator;
  std::optional<BearingSpec> bearing;  ///< when the file is a bearing
};
ActuatorFile LoadActuatorFile(const std::string& path,
                              const std::vector<std::string>& overrides = {});

}  // namespace ambsynth
