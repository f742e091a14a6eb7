#!/usr/bin/env bash
# scripts/nightly.sh (issue 7, acceptance 3) on the flywheel baseline at a
# coarse resolution: the first night passes with nothing to compare, a second
# unchanged night passes ("no regression"), and a night with the derivative
# gain lowered from 0.0024 to 0.0003 s fails with exit code 1 and names the
# regressed metric: less derivative action means less damping of the
# rigid-body modes, a higher sensitivity peak or none at all (an unstable
# loop: the metric is missing, which the script also reports as a
# regression; the test checks the verdict).
#   usage: nightly_test.sh SOURCE_DIR AMBSYNTH_BINARY
set -uo pipefail
SRC=$1
export AMBSYNTH=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
STUDY=$SRC/studies/flywheel_baseline.yaml
FAST=(--set analyses.closed_loop.speeds.points=5 --set analyses.harmonic_response.speeds.points=11
      --set analyses.sensitivity.peak_speeds.points=3 --set numerics.modes=80)
fail() { echo "FAIL: $*"; exit 1; }

out=$(bash "$SRC/scripts/nightly.sh" "$STUDY" --results "$tmp" -- "${FAST[@]}" 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || fail "first night: exit $rc"
echo "$out" | grep -q "nothing to compare" || fail "first night: expected 'nothing to compare'"
sleep 1  # run directories are named by the second
out=$(bash "$SRC/scripts/nightly.sh" "$STUDY" --results "$tmp" -- "${FAST[@]}" 2>&1); rc=$?
echo "$out"
[ $rc -eq 0 ] || fail "unchanged night: exit $rc"
echo "$out" | grep -q "no regression" || fail "unchanged night: expected 'no regression'"
n=$(ls -1d "$tmp"/flywheel_baseline/*/ | wc -l)
[ "$n" -eq 2 ] || fail "expected 2 run directories, found $n"
last=$(ls -1d "$tmp"/flywheel_baseline/*/ | sort | tail -1)
[ -f "$last/compare.html" ] && [ -f "$last/compare.json" ] || fail "no comparison report in $last"
sleep 1
out=$(bash "$SRC/scripts/nightly.sh" "$STUDY" --results "$tmp" -- "${FAST[@]}" \
      --set controllers.0.kd=0.0003 2>&1); rc=$?
echo "$out"
[ $rc -eq 1 ] || fail "worse controller: expected exit 1, got $rc"
echo "$out" | grep -q "REGRESSION sensitivity.peak_max" || fail "worse controller: sensitivity regression not named"
echo "PASS"
