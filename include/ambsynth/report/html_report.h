// The HTML run report (report.html): one self-contained file, built from a
// run directory alone (the CSV tables, summary.json and, for sweeps and
// optimisations, store.sqlite / evaluations.csv; results/README.md), with
// plotly.js (third_party/plotly, compiled into the binary) inlined, the data
// embedded as one JSON blob and a small script that draws each figure into
// its <div class="plot" id="...">. It opens from disk with no network.
//
// Sections (each present when its table exists; ids are stable, the browser
// test and tests/report check them):
//   sec-model        model, bearings (derived properties, warnings), controller
//                    chain per axis (summary.json)
//   sec-campbell     plot-campbell-open / plot-campbell-closed (campbell.csv,
//                    critical_speeds.csv): nX lines, critical speeds, whirl by
//                    marker, damping ratio by colour
//   sec-stability    plot-stability (stability.csv)
//   sec-root-locus   plot-root-locus (root_locus.csv)
//   sec-stability-map plot-stability-map (stability_map.csv, worst spectral
//                    abscissa over speeds per grid point, contour at 0)
//   sec-controller   plot-bode-controller (bode_controller.csv)
//   sec-sensitivity  plot-sensitivity (sensitivity.csv, ISO 14839-3 zones)
//   sec-waterfall    plot-waterfall (waterfall.csv)
//   sec-voltage      plot-voltage-margin (voltage_margin.csv), plot-current-margin
//   sec-displacement plot-displacement (displacement_margin.csv, ISO 14839-2 zones)
//   sec-modal        plot-mode-shapes (modes.csv, mode_shapes.csv), plot-ucs (ucs_map.csv)
//   sec-sweep        plot-history, plot-candidates, plot-pareto (pareto.csv),
//                    the optimum against the first evaluation
//   sec-provenance   study file, overrides, versions, times, machine
//
// The report is deterministic: the same run directory gives the same bytes
// (no generation time; nothing from the directory's path).
#pragma once

#include <string>

namespace ambsynth {

/// The report of the run directory `run_dir` as one HTML document.
/// InputError (naming the file) when `run_dir` is not a run directory or a
/// table is malformed.
std::string BuildRunReportHtml(const std::string& run_dir);

/// Writes `out_path` (default: RUN_DIR/report.html) atomically; throws like
/// BuildRunReportHtml.
void WriteRunReportFile(const std::string& run_dir, const std::string& out_path = {});

/// Writes RUN_DIR/report.html for `ambsynth run`: never throws; a failure is
/// logged as a warning (the run's tables stay) and returns false.
bool WriteRunReport(const std::string& run_dir) noexcept;

/// The vendored plotly.js bundle compiled into the binary.
const std::string& PlotlyJs();

/// A complete self-contained page: `title`, the `body` HTML, `data` (a JSON
/// document, embedded as <script type="application/json" id="report-data">)
/// and `script` (JavaScript run after plotly.js). Used by the report and the
/// comparison.
std::string HtmlPage(const std::string& title, const std::string& body, const std::string& data,
                     const std::string& script);

/// `text` with &, <, >, " escaped for HTML.
std::string HtmlEscape(const std::string& text);

}  // namespace ambsynth
