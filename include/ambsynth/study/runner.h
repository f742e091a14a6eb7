// Runs the analyses of a study on its model (no file I/O; report/ writes).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ambsynth/analysis/campbell.h"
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
};

/// Options of the modal solver derived from a study's numerics and a band.
ModalOptions MakeModalOptions(const Study& study, double max_frequency_hz);

RunResults RunAnalyses(const Study& study);

}  // namespace ambsynth
