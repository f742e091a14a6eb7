#!/usr/bin/env bash
# Fuzzes the study loader (tests/fuzz/config_fuzzer.cc: LoadConfigString,
# --set overrides, ParseStudy) with libFuzzer + ASan + UBSan for SECONDS
# (default 60). Exits non-zero on any crash, non-InputError exception,
# sanitizer report, timeout or out-of-memory, after printing the artefacts.
#
#   bash scripts/fuzz.sh              # CI: the regression inputs, then 60 s
#   bash scripts/fuzz.sh 3600         # a longer hunt
#   FUZZ_SEED=7 bash scripts/fuzz.sh  # another deterministic run
#   FUZZ_CORPUS=~/ambsynth-corpus bash scripts/fuzz.sh 3600   # keep the corpus
#
# Installs Clang and its libFuzzer runtime if missing (apt-get, like
# scripts/setup.sh; the other build dependencies are setup.sh's) and builds
# build-fuzz/. The inputs of tests/fuzz/regressions/ (each once crashed or
# hung the loader) run first; the seed corpus is every *.yaml of studies/ and
# configs/, copied at run time. New corpus entries and crash artefacts go to
# a temporary directory (removed after a clean run unless FUZZ_KEEP=1), never
# into the repository.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

SECONDS_TO_FUZZ=${1:-60}
FUZZ_SEED=${FUZZ_SEED:-1}
BUILD_DIR=build-fuzz
FUZZER=$ROOT/$BUILD_DIR/tests/fuzz/config_fuzzer

PACKAGES=(clang libclang-rt-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fuzz: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Release code with debug info (readable stacks); the test suites are not
# needed, and only the fuzzer target is built.
CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DAMBSYNTH_FUZZ=ON -DBUILD_TESTING=OFF -DAMBSYNTH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)" --target config_fuzzer

WORK=$(mktemp -d "${TMPDIR:-/tmp}/ambsynth-fuzz.XXXXXX")
CORPUS=${FUZZ_CORPUS:-$WORK/corpus}
SEEDS=$WORK/seeds
ARTIFACTS=$WORK/artifacts
mkdir -p "$CORPUS" "$SEEDS" "$ARTIFACTS"
# Seed corpus: the bundled studies and components, flattened (a path-derived
# name keeps same-named files apart).
while IFS= read -r -d '' f; do
  rel=${f#./}
  cp "$f" "$SEEDS/${rel//\//__}"
done < <(find ./studies ./configs -name '*.yaml' -type f -print0)
# The --set files of studies/ (*.sets, e.g. the co-design variants) on the
# study they name, as "#set" lines of the fuzzer's input format.
for sets in studies/*.sets; do
  [ -e "$sets" ] || continue
  study=$(grep -o 'studies/[A-Za-z0-9_]*\.yaml' "$sets" | head -n 1 || true)
  [ -n "$study" ] && [ -e "$study" ] || continue
  { grep -v '^[[:space:]]*\(#\|$\)' "$sets" | sed 's/^/#set /'; cat "$study"; } \
    >"$SEEDS/$(basename "$sets" .sets)_with_sets.yaml"
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The loader does no linear algebra; OpenBLAS's idle thread pool only costs.
export OPENBLAS_NUM_THREADS=1

# Leak detection stays on (libFuzzer's default with ASan): yaml-cpp keeps the
# nodes of a document in one shared pool (detail::memory_holder) and links
# them by plain pointers, so a recursive alias (`a: &a [*a]`, see
# tests/fuzz/regressions/recursive_alias.yaml) is no shared_ptr cycle and
# leaks nothing; a leak report is a real finding.
FLAGS=(
  -rss_limit_mb=2048 -timeout=10 -max_len=16384
  -dict="$ROOT/tests/fuzz/yaml.dict"
  -artifact_prefix="$ARTIFACTS/"
  -print_final_stats=1
)

status=0
report() {
  echo "fuzz: FAILED; artefacts in $ARTIFACTS:"
  for a in "$ARTIFACTS"/*; do
    [ -e "$a" ] || continue
    echo "---- $a ($(stat -c %s "$a") bytes)"
    head -c 4096 "$a" | cat -v
    echo
  done
  echo "fuzz: reproduce: (cd studies && AMBSYNTH_FUZZ_VERBOSE=1 $FUZZER $ARTIFACTS/<file>)"
  echo "      minimise: add -minimize_crash=1 -runs=10000 -artifact_prefix=$ARTIFACTS/min-"
  echo "      then add the input as tests/fuzz/regressions/<what-it-broke>.yaml"
  echo "fuzz: work directory kept: $WORK"
}

# The fuzzer runs from studies/, so that paths in --set values resolve there
# (config_fuzzer.cc screens every path against studies/ and configs/).
cd "$ROOT/studies"
regressions=("$ROOT"/tests/fuzz/regressions/*.yaml)
if [ -e "${regressions[0]}" ]; then
  echo "fuzz: ${#regressions[@]} regression inputs"
  "$FUZZER" "${FLAGS[@]}" "${regressions[@]}" >"$WORK/regressions.log" 2>&1 || status=$?
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$WORK/regressions.log"
    echo "fuzz: a regression input of tests/fuzz/regressions fails again (the log above names it)"
    report
    exit "$status"
  fi
fi

echo "fuzz: ${SECONDS_TO_FUZZ} s, seed ${FUZZ_SEED}, corpus $CORPUS"
"$FUZZER" "${FLAGS[@]}" -max_total_time="$SECONDS_TO_FUZZ" -seed="$FUZZ_SEED" \
  "$CORPUS" "$SEEDS" "$ROOT/tests/fuzz/regressions" >"$WORK/fuzz.log" 2>&1 || status=$?
grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|^stat::|^Done ' "$WORK/fuzz.log" || true
if [ "$status" -eq 72 ] && ! compgen -G "$ARTIFACTS/*" >/dev/null; then
  # libFuzzer's exit code for SIGINT/SIGTERM: no finding, but no clean run.
  echo "fuzz: interrupted by a signal; no artefacts; work directory kept: $WORK"
  exit "$status"
fi
if [ "$status" -ne 0 ] || compgen -G "$ARTIFACTS/*" >/dev/null; then
  tail -n 80 "$WORK/fuzz.log"
  report
  exit $((status == 0 ? 1 : status))
fi
echo "fuzz: clean ($(find "$CORPUS" -type f | wc -l) corpus entries)"
if [ "${FUZZ_KEEP:-0}" = 1 ]; then
  echo "fuzz: work directory kept: $WORK"
else
  rm -rf "$WORK"
fi
