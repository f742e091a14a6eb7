// The identification analysis module (src/analyses/identification/; the
// study block and outputs are described there): its option and result types.
#pragma once

#include <string>
#include <vector>

#include "ambsynth/control/identification.h"
#include "ambsynth/study/analysis_module.h"

namespace ambsynth {

struct IdentificationOptions : AnalysisOptions {
  double speed = 0.0;  ///< rad/s
  std::string input, output;
  int states = 4;            ///< the simulated plant: the loop reduced to this many states
  double sample_rate = 0.0;  ///< Hz
  int samples = 4000;
  double excitation = 0.1;  ///< RMS of the white input (input's SI unit)
  double noise = 0.0;       ///< RMS of white output noise (output's SI unit)
  ArmaxOrders orders;       ///< default na = nb = states, nc 0, delay 0
  double forgetting = 1.0;  ///< lambda in (0, 1]
  double p0 = 1e6;
  unsigned seed = 1;
};

struct IdentificationOutput : AnalysisOutput {
  bool ran = false;
  std::string skipped;
  std::vector<std::string> names;        ///< a_1.., b_0.., c_1..
  Eigen::VectorXd identified, truth;     ///< truth empty when the orders differ from the plant's
  std::vector<double> parameter_error;   ///< ||theta_k - theta_true|| / ||theta_true|| per sample
  std::vector<double> prediction_error;  ///< prior one-step error per sample
  double final_error = 0.0;              ///< NaN without a truth
};

/// The module's descriptor (registered in src/analyses/registry.cc).
const AnalysisModule& IdentificationAnalysis();

}  // namespace ambsynth
