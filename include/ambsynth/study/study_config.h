// Typed study configuration and its strict loader.
//
// Schema (keys; values may carry units, see core/units.h):
//
//   study:    {name, description}
//   model:    a rotor model (usually `include: ../configs/rotors/X.yaml`):
//     name
//     materials: [{name, E, nu | G, density}]
//     bodies:    [{name, spinning, mass: consistent|lumped, z0,
//                  damping: structural (Rayleigh) damping C_body = alpha M + beta K of
//                    the body's elements, exactly one of
//                    {ratio, at}          beta = 2 ratio / at (0 <= ratio < 1, at > 0)
//                    {loss_factor, at}    beta = loss_factor / at: the loss factor eta
//                                         read as its equivalent viscous damping at
//                                         `at` (ratio eta / 2 there, 0 <= eta < 2)
//                    {alpha, beta}        either or both (alpha in 1/s, beta in s, >= 0)
//                    {ratio: [z1, z2], at: [f1, f2]}  Rayleigh through both points,
//                                         z_i = alpha / (2 w_i) + beta w_i / 2 (f1 != f2,
//                                         alpha, beta >= 0);
//                    on a spinning body it is internal damping and also gives the
//                    circulatory stiffness Omega Kc, Kc = -C_body J (rotor/rotor_model.h),
//                  sections: [{length, outer_diameter, inner_diameter, material,
//                              elements, shear_coefficient, added_mass_per_length}]
//                  | import: {M, K, C, G, dof_map}}]
//     disks:     [{node, mass, Id, Ip} | {node, material, outer_diameter, inner_diameter, width}]
//     point_masses: [{node, mass}]
//     springs:   [{name, node, to (node number or "ground"), k | kxx kxy kyx kyy,
//                  c | cxx cxy cyx cyy, k_tilt, c_tilt}]
//     constraints: [{node, dofs: [x, y, a, b]} | {node, type: pinned | fixed}]
//     gravity:   {x, y}  accelerations in model axes, e.g. {y: -1 gn} for a
//                horizontal machine: the bearings' static load and the control
//                current it takes (analysis/static_load.h); absent: none
//     bearings:  [{name, rotor_node, stator_node, include: ../bearings/X.yaml, ...}]
//                magnetic bearings, see study/bearing_config.h; one with
//                `equivalent_pd` also becomes a spring of its name
//   numerics: {modes, check_modes, closed_loop_check_modes, modal_shift, refine,
//              short_element_ratio, sampled_data: exact | delay_model}
//   analyses:
//     modal:           {speed | speeds, max_frequency, shapes}
//     campbell:        {speeds, max_frequency, mac_threshold}
//     critical_speeds: {harmonics: [1, 2, ...]}
//     ucs_map:         {springs: [names], stiffness: GRID, critical_speeds}
//                      (a module: src/analyses/ucs_map/ucs_map.cc)
//     closed_loop:     {speeds: GRID, band, mac_threshold,   (needs `controllers`)
//                       verdict: eigen | count,
//                       exclude: [{above, below, label, reason, max_loop_gain_db}]}
//                      verdict: count takes sweep/optimisation verdicts from
//                      the certified root count (analysis/stability_count.h)
//                      the verdict covers every retained mode; an exclusion
//                      (frequency range in Hz and/or label, a reason required)
//                      takes a mode out only when |L| < max_loop_gain_db
//                      (default -6 dB) around it (analysis/closed_loop_modal.h)
//     sensitivity:     {speed, frequencies: GRID}            (needs `controllers`)
//     frequency_response: {speed, frequencies: GRID, pairs: [{input, output}]}
//                      named signals of system/closed_loop.h (needs `controllers`;
//                      a module: src/analyses/frequency_response/)
//     harmonic_response: {speeds: GRID, clearance, zones: [0.3, 0.4, 0.5],
//                       nodes: [N | {node, name, clearance}],
//                       operating_range: {from, to}}
//                      imbalance and runout response, waterfall, margins; the
//                      absolute orbit at any node (1-based); API 617
//                      amplification factors and separation margins of the
//                      imbalance response (analysis/harmonic_response.h;
//                      needs `controllers` and `disturbances`)
//   controllers: [...]  one chain per bearing axis, see study/controller_config.h
//   disturbances: {imbalance, iso1940, runout}, see study/disturbance_config.h
//   sweep: {method, seed, samples, variables, list}, see engine/sweep.h
//   A speed or stiffness GRID is a list of values or {from, to, points, scale: linear | log}.
//
// Node numbers are global and 1-based, body after body in the order listed.
// Every error is an InputError at the offending value; nothing is half-loaded.
#pragma once

#include <string>
#include <vector>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/analysis/harmonic_response.h"
#include "ambsynth/control/controller.h"
#include "ambsynth/magnetics/bearing.h"
#include "ambsynth/rotor/rotor_model.h"
#include "ambsynth/study/analysis_module.h"
#include "ambsynth/study/config_tree.h"
#include "ambsynth/study/disturbance_config.h"
#include "ambsynth/study/sweep_config.h"

namespace ambsynth {

struct ModalAnalysisSpec {
  bool enabled = false;
  std::vector<double> speeds;  ///< rad/s
  double max_frequency_hz = 0.0;
  bool shapes = true;
};

struct CampbellSpec {
  bool enabled = false;
  std::vector<double> speeds;  ///< rad/s
  double max_frequency_hz = 0.0;
  double mac_threshold = 0.5;
};

struct CriticalSpeedsSpec {
  bool enabled = false;
  std::vector<int> harmonics;
};

struct ClosedLoopAnalysisSpec {
  bool enabled = false;
  std::vector<double> speeds;  ///< rad/s
  double band_hz = 0.0;        ///< band of the modal basis; 0: default
  double mac_threshold = 0.5;
  /// Modes left out of the verdict when gain-stabilised (closed_loop_modal.h).
  std::vector<ModeExclusion> exclusions;
  /// `verdict: count`: sweep and optimisation evaluations take the verdict
  /// from the certified root count (analysis/stability_count.h; no modes, no
  /// damping metrics), reported designs from the eigen-analysis; the modal
  /// basis then uses each bearing's Ks as its nominal stiffness (independent
  /// of the controllers, so that every candidate shares the per-speed plant).
  bool count = false;
  /// Set by the study engine for its evaluations (engine/sweep.cc).
  bool evaluation = false;
  /// Set by the study engine with `count`: the base study's Ks per bearing
  /// (N/m) as the basis's nominal stiffness, so that candidates that change
  /// the actuator geometry share one basis and the per-speed port-form
  /// counters (analysis/stability_count.h "Geometry changes"); empty: each
  /// candidate's own Ks.
  std::vector<double> basis_ks;
};

struct SensitivitySpec {
  bool enabled = false;
  double speed = -1.0;              ///< rad/s; < 0: top of the closed-loop speed range (or 0)
  std::vector<double> frequencies;  ///< rad/s
  /// Further speeds (rad/s) where only the peaks of |S| are computed
  /// (sensitivity_speeds.csv); summary.json and the metric sensitivity.peak_max
  /// take the largest peak over `speed` and these.
  std::vector<double> peak_speeds;
};

struct HarmonicResponseSpec {
  bool enabled = false;
  HarmonicResponseOptions options;
};

struct NumericsSpec {
  int modes = 0;
  int check_modes = 0;
  /// Finer level of the closed-loop convergence check (> modes); 0: automatic.
  int closed_loop_check_modes = 0;
  /// `sampled_data: delay_model`: digital controllers' verdicts from the
  /// continuous delay model instead of the exact sampled-data loop.
  bool sampled_data_delay_model = false;
  double modal_shift = 0.0;  ///< (rad/s)^2
  bool refine = true;
};

struct Study {
  std::string name;
  std::string description;
  std::string file;  ///< path of the study file
  RotorModelSpec model;
  std::vector<BearingSpec> bearings;  ///< magnetic bearings (model.bearings)
  /// The `model` config without its `bearings` (CanonicalText): candidates
  /// with equal keys have the same structure (study/runner.h AnalysisCache).
  std::string structure_key;
  NumericsSpec numerics;
  ModalAnalysisSpec modal;
  CampbellSpec campbell;
  CriticalSpeedsSpec critical_speeds;
  std::vector<ControllerSpec> controllers;  ///< per bearing axis (when `controllers` is given)
  ClosedLoopAnalysisSpec closed_loop;
  SensitivitySpec sensitivity;
  DisturbanceSpec disturbances;
  HarmonicResponseSpec harmonic_response;
  /// The analyses that are modules (study/analysis_module.h: ucs_map, ...),
  /// in registry order.
  std::vector<ModuleAnalysis> modules;
  SweepSpec sweep;        ///< `sweep` (engine/sweep.h)
  OptimizeSpec optimize;  ///< `optimize` (engine/sweep.h)
  FitSpec fit;            ///< `fit` (engine/sweep.h RunFit)
  /// Warnings about the input itself (config_reader.h BareNumberWarnings):
  /// printed by validate and run, and a single run's summary.json `warnings`.
  std::vector<std::string> input_warnings;
};

/// Builds the typed study from a merged tree (after overrides).
Study ParseStudy(const ConfigNode& root, const std::string& file);

/// Loads a study file, applies "--set PATH=VALUE" overrides in order, parses.
Study LoadStudy(const std::string& path, const std::vector<std::string>& overrides = {});

/// The rotor-model part alone (used by ParseStudy and by component tests);
/// the model's magnetic bearings go to `bearings` when given.
RotorModelSpec ParseRotorModel(const ConfigNode& node,
                               std::vector<BearingSpec>* bearings = nullptr);

}  // namespace ambsynth
