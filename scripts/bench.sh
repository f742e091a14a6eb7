#!/usr/bin/env bash
# Builds and runs the benchmarks. Each reports a ratio against a baseline
# measured in the same run (see tests/benchmarks/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/tests/bench_campbell --benchmark_counters_tabular=true "$@"
./build/tests/bench_closed_loop --benchmark_counters_tabular=true "$@"
./build/tests/bench_harmonic --benchmark_counters_tabular=true "$@"
./build/tests/bench_sweep --benchmark_counters_tabular=true "$@"
