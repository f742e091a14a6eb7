#include "report/report_script.h"

#include <cstddef>

#include "ambsynth/study/analysis_module.h"

namespace ambsynth {

namespace embedded {
extern const char* const kReportJs_chunks[];
extern const std::size_t kReportJs_count;
extern const char* const kCompareJs_chunks[];
extern const std::size_t kCompareJs_count;
}  // namespace embedded

namespace {

std::string Join(const char* const* chunks, std::size_t count) {
  std::string s;
  for (std::size_t i = 0; i < count; ++i) s += chunks[i];
  return s;
}

}  // namespace

const std::string& ReportScript() {
  static const std::string js = [] {
    std::string s;
    for (const AnalysisModule* m : AnalysisModules()) s += m->ReportScript() + "\n";
    return s + Join(embedded::kReportJs_chunks, embedded::kReportJs_count);
  }();
  return js;
}

const std::string& CompareScript() {
  static const std::string js = Join(embedded::kCompareJs_chunks, embedded::kCompareJs_count);
  return js;
}

}  // namespace ambsynth
