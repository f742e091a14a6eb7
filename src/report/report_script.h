// The hand-written JavaScript of the HTML report and the comparison
// (src/report/js/*.js, embedded into the binary by cmake/embed_text.cmake):
// reads the embedded JSON (<script id="report-data">) and draws every
// <div class="plot"> with plotly.js (2-D SVG traces only). Private to
// src/report.
#pragma once

#include <string>

namespace ambsynth {

/// Shared helpers and the report's figure builders (by div id): the analysis
/// modules' scripts (study/analysis_module.h ReportScript), then js/report.js.
const std::string& ReportScript();

/// The comparison's extra builders, placed before ReportScript(): js/compare.js.
const std::string& CompareScript();

}  // namespace ambsynth
