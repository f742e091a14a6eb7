#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite through CTest, then fuzzes the
# study loader for a minute (scripts/fuzz.sh: libFuzzer + ASan/UBSan in its
# own build-fuzz/, the regression inputs first; README "Hostile input, fuzzing
# and sanitizers"). With ctest arguments (a tier, a filter) only those tests
# run, without the fuzzing.
#
#   bash scripts/test.sh                 # everything (what CI runs)
#   bash scripts/test.sh -L fast         # the fast tier only
#   AMBSYNTH_FUZZ_SECONDS=300 bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"
if [ $# -eq 0 ]; then
  bash scripts/fuzz.sh "${AMBSYNTH_FUZZ_SECONDS:-60}"
fi
