// The model_reduction analysis module (src/analyses/model_reduction/; the
// study block and outputs are described there): its option and result types.
#pragma once

#include <string>
#include <vector>

#include "ambsynth/control/model_reduction.h"
#include "ambsynth/study/analysis_module.h"

namespace ambsynth {

struct ModelReductionOptions : AnalysisOptions {
  double speed = 0.0;  ///< rad/s
  int states = 10;
  std::vector<std::string> inputs, outputs;  ///< closed-loop signal names
  std::vector<double> frequencies;           ///< rad/s
  bool modal = true, balanced = true;
  ModalRanking ranking = ModalRanking::kFrequency;
  bool match_dc = false;
};

struct ModelReductionOutput : AnalysisOutput {
  int full_states = 0;
  bool stable = false;  ///< the full closed loop at the speed
  std::string skipped;  ///< why nothing was reduced (an unstable loop)
  std::vector<std::string> inputs, outputs;
  std::vector<double> frequencies;  ///< rad/s
  std::vector<double> sigma_full;
  struct Method {
    std::string name;  ///< "modal" or "balanced"
    bool ok = false;
    std::string message;  ///< why it failed
    ReducedModel model;
    std::vector<double> sigma;        ///< sigma_max of the reduced model
    std::vector<double> sigma_error;  ///< sigma_max(G - G_r)
    double max_error = 0.0;           ///< max of sigma_error over the grid
    double relative_error = 0.0;      ///< max_error / max sigma_full
  };
  std::vector<Method> methods;
};

/// The module's descriptor (registered in src/analyses/registry.cc).
const AnalysisModule& ModelReductionAnalysis();

}  // namespace ambsynth
