// The ucs_map analysis module (src/analyses/ucs_map/ucs_map.cc; the study
// block and outputs are described there): its option and result types.
#pragma once

#include "ambsynth/analysis/campbell.h"
#include "ambsynth/study/analysis_module.h"

namespace ambsynth {

struct UcsMapOptions : AnalysisOptions {
  UcsOptions ucs;
};

struct UcsMapOutput : AnalysisOutput {
  UcsResult ucs;
};

/// The module's descriptor (registered in src/analyses/registry.cc).
const AnalysisModule& UcsMapAnalysis();

}  // namespace ambsynth
