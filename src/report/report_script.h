// The hand-written JavaScript of the HTML report and the comparison: reads the
// embedded JSON (<script id="report-data">) and draws every <div class="plot">
// with plotly.js (2-D SVG traces only). Private to src/report.
#pragma once

namespace ambsynth {

/// Shared helpers and the report's figure builders (by div id).
const char* ReportScript();

}  // namespace ambsynth
