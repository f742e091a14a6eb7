#!/usr/bin/env bash
# Sets up, builds and runs the bundled example study; prints where the results are.
#
#   bash scripts/run_example.sh [STUDY.yaml] [extra ambsynth run arguments...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
STUDY=${1:-studies/flywheel_baseline.yaml}
shift || true
out=$(./build/ambsynth run "$STUDY" "$@")
echo
echo "results written to: $out"
ls "$out"
