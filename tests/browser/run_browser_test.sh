#!/usr/bin/env bash
# CTest `report_browser`: generates report.html for the flywheel baseline and a
# small sweep and a compare.html, then renders all three in headless Chromium
# (tests/browser/check_reports.mjs): every figure must draw with data and the
# pages must log no errors. Exit 77 (CTest SKIP_RETURN_CODE) only when
# chromium, node or the npm dependency (npm ci --prefix tests/browser, done by
# scripts/setup.sh) is missing; CI installs them, so it runs there.
#
#   run_browser_test.sh AMBSYNTH_EXE SOURCE_DIR ARTIFACT_DIR
# With AMBSYNTH_UPDATE_DOCS=1 the viewport screenshot of the baseline report
# also replaces docs/report.png (the README's screenshot).
set -euo pipefail
exe=$1 src=$2 artifacts=$3
for tool in /usr/bin/chromium node; do
  command -v "$tool" >/dev/null 2>&1 || { echo "SKIP: $tool not installed (scripts/setup.sh installs it)"; exit 77; }
done
[ -d "$src/tests/browser/node_modules/playwright-core" ] ||
  { echo "SKIP: playwright-core missing (npm ci --prefix tests/browser)"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src"
# The flagship at a coarse resolution (every figure still drawn).
FAST=(--set analyses.closed_loop.speeds.points=5 --set analyses.harmonic_response.speeds.points=11
      --set analyses.sensitivity.peak_speeds.points=3 --set numerics.modes=80)
"$exe" run studies/flywheel_baseline.yaml "${FAST[@]}" --out "$work/flywheel_baseline" >/dev/null 2>"$work/log1" || { cat "$work/log1"; exit 1; }
"$exe" run studies/flywheel_baseline.yaml "${FAST[@]}" --set controllers.0.kd=0.0028 --out "$work/flywheel_kd28e-4" >/dev/null 2>"$work/log2" || { cat "$work/log2"; exit 1; }
"$exe" run tests/engine/data/sweep_small.yaml --out "$work/sweep_small" >/dev/null 2>"$work/log3" || { cat "$work/log3"; exit 1; }
"$exe" run tests/engine/data/optimize_small.yaml --out "$work/pareto_small" \
  --set optimize.constraints.0.max=1000 --set optimize.pareto.metric=modal.f3_hz \
  --set optimize.pareto.from=100 --set optimize.pareto.to=150 --set optimize.pareto.points=3 \
  >/dev/null 2>"$work/log4" || { cat "$work/log4"; exit 1; }
"$exe" run tests/engine/data/fit_small.yaml --out "$work/fit_small" >/dev/null 2>"$work/log5" ||
  { cat "$work/log5"; exit 1; }
# The open-loop 137-node flywheel: Campbell, mode shapes and the ucs_map
# module's figure (its script comes from src/analyses/ucs_map/ucs_map.js).
"$exe" run studies/flywheel137_openloop.yaml --out "$work/flywheel137_openloop" >/dev/null \
  2>"$work/log6" || { cat "$work/log6"; exit 1; }
# A 3 x 3 Kp-Kd stability map with stable and unstable candidates: the check
# asserts its colours (blue stable, red unstable).
"$exe" run tests/engine/data/stability_map_small.yaml --out "$work/stability_map_small" >/dev/null \
  2>"$work/log7" || { cat "$work/log7"; exit 1; }
# The time_simulation module's figures (time traces, orbits).
"$exe" run tests/analyses/data/time_step.yaml --out "$work/time_step" >/dev/null 2>"$work/log8" ||
  { cat "$work/log8"; exit 1; }
# The model_reduction and identification modules' figures (the see-saw at rest).
"$exe" run studies/seesaw000_closedloop.yaml --out "$work/seesaw_closedloop" >/dev/null \
  2>"$work/log9" || { cat "$work/log9"; exit 1; }
"$exe" compare "$work/flywheel_baseline" "$work/flywheel_kd28e-4" "$work/sweep_small:3" --out "$work/compare.html" >/dev/null
docs=()
[ "${AMBSYNTH_UPDATE_DOCS:-0}" = 1 ] && docs=(--docs-shot "$src/docs/report.png")
node "$src/tests/browser/check_reports.mjs" --artifacts "$artifacts" "${docs[@]}" \
  "$work/flywheel_baseline/report.html" "$work/sweep_small/report.html" "$work/compare.html" \
  "$work/pareto_small/report.html" "$work/fit_small/report.html" \
  "$work/flywheel137_openloop/report.html" "$work/stability_map_small/report.html" \
  "$work/time_step/report.html" "$work/seesaw_closedloop/report.html"
