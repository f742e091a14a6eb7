// The registry of analysis modules: the one list of them (study/analysis_module.h).
// Adding an analysis: its folder under src/analyses/ (module .cc, optional .js
// figure script, embedded by CMakeLists.txt's glob), its accessor in
// registry.h, and one line below.
#include "analyses/registry.h"

namespace ambsynth {

const std::vector<const AnalysisModule*>& AnalysisModules() {
  static const std::vector<const AnalysisModule*> modules = {
      &UcsMapAnalysis(),
      &FrequencyResponseAnalysis(),
      &TimeSimulationAnalysis(),
      &ModelReductionAnalysis(),
      &IdentificationAnalysis(),
  };
  return modules;
}

const AnalysisModule* FindAnalysisModule(std::string_view name) {
  for (const AnalysisModule* m : AnalysisModules())
    if (m->name() == name) return m;
  return nullptr;
}

std::string JoinChunks(const char* const* chunks, std::size_t count) {
  std::string s;
  for (std::size_t i = 0; i < count; ++i) s += chunks[i];
  return s;
}

}  // namespace ambsynth
