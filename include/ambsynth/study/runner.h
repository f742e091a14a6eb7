// Runs the analyses of a study on its model (no file I/O; report/ writes).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/analysis/closed_loop_modal.h"
#include "ambsynth/analysis/frequency_response.h"
#include "ambsynth/study/study_config.h"

namespace ambsynth {

struct RunResults {
  std::unique_ptr<RotorModel> model;
  std::vector<ModalResult> modal;  ///< one per modal speed
  CampbellResult campbell;
  std::vector<CriticalSpeed> critical_speeds;
  UcsResult ucs;
  std::vector<std::string> warnings;
  std::vector<std::string> analyses;  ///< names of the analyses run
  int retained_modes = 0;
  int check_modes = 0;
  double max_convergence_change = 0.0;
  double max_backward_error = 0.0;
  double seconds = 0.0;
  // Closed loop (analyses closed_loop / sensitivity).
  std::unique_ptr<RotorModel> loop_model;  ///< the structure without bearing springs
  std::vector<double> closed_loop_speeds;
  std::vector<StabilityMetrics> stability;
  CampbellResult closed_campbell;
  int closed_loop_states = 0;  ///< largest over the speeds (full model)
  int closed_loop_reduced_states = 0;
  int closed_loop_modes = 0, closed_loop_check_modes = 0;
  double closed_loop_band_hz = 0.0;
  double closed_loop_convergence = 0.0;  ///< max relative change between the two levels
  double closed_loop_backward_error = 0.0;
  double sensitivity_speed = 0.0;
  std::vector<AxisResponse> sensitivity, controller_bode, loop_gain, compliance;
  std::vector<AxisResponse> pair_responses;  ///< analysis frequency_response
  HarmonicResponseResult harmonic;           ///< analysis harmonic_response
  std::vector<SensitivityPeak> sensitivity_peaks;
};

/// The closed loop of a study: the structure without the bearings' equivalent
/// springs, the loop definition, and the basis stiffness (structure plus each
/// bearing's nominal stiffness Ki ga Gs Kp - Ks from its controller's DC P
/// gain, or Ks when that is not positive).
struct ClosedLoopSetup {
  std::unique_ptr<RotorModel> model;
  ClosedLoopDefinition def;
  SparseMatrixD basis_K;
};
ClosedLoopSetup MakeClosedLoopSetup(const Study& study);
ClosedLoopModalOptions MakeClosedLoopOptions(const Study& study);

/// Options of the modal solver derived from a study's numerics and a band.
ModalOptions MakeModalOptions(const Study& study, double max_frequency_hz);

RunResults RunAnalyses(const Study& study);

}  // namespace ambsynth
