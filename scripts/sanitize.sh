#!/usr/bin/env bash
# Builds everything with GCC's AddressSanitizer + UndefinedBehaviorSanitizer
# into build-asan/ and runs the CTest suite there. The tests that start the
# CLI start this instrumented binary too.
#
#   bash scripts/sanitize.sh             # every tier but integration (~35 min on 2 cores)
#   bash scripts/sanitize.sh -L fast     # the fast tier (~2 min once built)
#   bash scripts/sanitize.sh -LE 'codesign|integration'   # a quicker full-physics pass
#   bash scripts/sanitize.sh -R .        # everything, integration included
#
# Any ASan report (memory error, leak) or UBSan report aborts the test that
# hit it, which CTest reports as failed with the sanitizer's stack in its
# output. Needs the packages of scripts/setup.sh (GCC ships the runtimes).
#
# Arguments replace the default `-LE integration`. The integration tier
# (nightly script, SciPy export, browser report) only drives the CLI through
# flagship runs whose code the slow tier already covers under the sanitizers,
# and its fixed 300 s TIMEOUTs are sized for uninstrumented builds: under ASan
# on 2 shared cores nightly_script (three flagship runs of ~155 s) times out
# and report_browser needs ~260 s, so by default they would only add noise.
#
# A leak whose stack stops inside a system library (built without frame
# pointers): rerun that test with ASAN_OPTIONS=...:fast_unwind_on_malloc=0 for
# the full stack down to our code.
#
# Third-party false positives go to scripts/lsan.supp (leaks) and
# scripts/ubsan.supp, each entry with its reason; never our own code.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD_DIR=build-asan

SAN_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:print_summary=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$ROOT/scripts/ubsan.supp}
# One BLAS thread, as `ambsynth run` has (README "Determinism"); also keeps
# OpenBLAS's thread pool out of the sanitizers' way. The BLAS-threads test sets
# its own value for the CLI runs it compares.
export OPENBLAS_NUM_THREADS=1

# The sanitizer variables are already set for the build: gtest_discover_tests
# runs every test binary (instrumented) to list its tests.
CC=gcc CXX=g++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="$SAN_FLAGS" -DCMAKE_CXX_FLAGS="$SAN_FLAGS" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN_FLAGS" -DCMAKE_SHARED_LINKER_FLAGS="$SAN_FLAGS" \
  -DAMBSYNTH_BUILD_BENCHMARKS=OFF -DBUILD_TESTING=ON >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)"

[ $# -gt 0 ] || set -- -LE integration
ctest --test-dir "$BUILD_DIR" -j "$(nproc)" --output-on-failure "$@"
