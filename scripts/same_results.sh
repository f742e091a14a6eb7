#!/usr/bin/env bash
# Checks that a change of the code leaves every result the same: runs every
# bundled study (and the export, actuator and comparison commands) with the
# binary of a reference revision and with the current build, and compares all
# CSV/JSON/text outputs file by file, ignoring run ids, times and paths
# (scripts/compare_outputs.py says exactly what is ignored).
#
#   bash scripts/same_results.sh REF_REV [--ref-bin BIN] [--new-bin BIN] [--work DIR] [--jobs N]
#
#   REF_REV      git revision of the reference (e.g. main before a refactor);
#                built in a worktree under DIR/ref-src (binary only, Release)
#                unless --ref-bin names an existing binary of it.
#   --new-bin    the binary under test (default build/ambsynth of this tree).
#   --work DIR   scratch directory (default /tmp/ambsynth-same-results); the
#                outputs land in DIR/ref and DIR/new.
#   --jobs N     --jobs of the sweeps (default 2; rows do not depend on it).
#   --quick      the co-design optimisation at 6 evaluations instead of its 80
#                (the slowest study by far: ~45 s per evaluation on a busy
#                2-core machine); everything else as written.
#   --reuse-ref  keep the reference outputs of an earlier call with the same
#                reference binary (DIR/ref/.complete names it) and run only the
#                new binary: for checking one refactoring step after another.
#
# Both binaries run the study files of this tree, from this tree's root (the
# check is of the code, not of the studies). Optimisations and sweeps run as
# written unless --quick (the co-design's 80 evaluations take 20-60 min per
# binary on 2 cores; everything else about 10 min). Exit code 0 when every output is the same, 1 otherwise (the
# differences are printed), 2 on bad arguments.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
usage() { sed -n '2,/^set /p' "$0" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 1 ] || usage
REF_REV=$1; shift
REF_BIN=""
NEW_BIN="$ROOT/build/ambsynth"
WORK=/tmp/ambsynth-same-results
JOBS=2
REUSE_REF=0
QUICK=0
while [ $# -gt 0 ]; do
  case "$1" in
    --ref-bin) REF_BIN=$2; shift 2 ;;
    --new-bin) NEW_BIN=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --reuse-ref) REUSE_REF=1; shift ;;
    --quick) QUICK=1; shift ;;
    *) echo "same_results.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
[ -x "$NEW_BIN" ] || { echo "same_results.sh: no binary $NEW_BIN (build first: bash scripts/setup.sh)" >&2; exit 2; }
git -C "$ROOT" rev-parse --verify -q "$REF_REV^{commit}" > /dev/null ||
  { echo "same_results.sh: '$REF_REV' is not a revision of $ROOT" >&2; exit 2; }
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)

if [ -z "$REF_BIN" ]; then
  SRC="$WORK/ref-src"
  if [ ! -d "$SRC" ]; then
    git -C "$ROOT" worktree add --detach "$SRC" "$REF_REV" > /dev/null || exit 3
  else
    git -C "$SRC" checkout -q --detach "$REF_REV" || exit 3
  fi
  cmake -S "$SRC" -B "$SRC/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DAMBSYNTH_BUILD_BENCHMARKS=OFF \
    > "$WORK/ref-build.log" 2>&1 &&
    ninja -C "$SRC/build" ambsynth >> "$WORK/ref-build.log" 2>&1 ||
    { echo "same_results.sh: building $REF_REV failed (see $WORK/ref-build.log)" >&2; exit 3; }
  REF_BIN="$SRC/build/ambsynth"
fi

# One case per line: NAME<TAB>COMMAND (run from the tree's root with $BIN and
# $OUT set; $OUT/NAME is the case's output directory or file).
cases() {
  for s in studies/*.yaml; do
    n=$(basename "$s" .yaml)
    extra=""
    [ $QUICK = 1 ] && [ "$n" = flywheel_codesign ] && extra=" --set optimize.max_evaluations=6"
    printf '%s\t%s\n' "$n" "\"\$BIN\" run $s --out \"\$OUT/$n\" --jobs $JOBS$extra"
  done
  printf '%s\t%s\n' codesign_optimum \
    "\"\$BIN\" run studies/flywheel_codesign.yaml --single --set-file studies/flywheel_codesign_optimum.sets --out \"\$OUT/codesign_optimum\""
  printf '%s\t%s\n' codesign_notches_off \
    "\"\$BIN\" run studies/flywheel_codesign.yaml --single --set-file studies/flywheel_codesign_optimum.sets --set-file studies/flywheel_codesign_notches_off.sets --out \"\$OUT/codesign_notches_off\""
  printf '%s\t%s\n' export_baseline \
    "\"\$BIN\" export studies/flywheel_baseline.yaml --speed 10000 --out \"\$OUT/export_baseline\""
  for b in configs/bearings/*.yaml; do
    n=actuator_$(basename "$b" .yaml)
    printf '%s\t%s\n' "$n" "mkdir -p \"\$OUT/$n\" && \"\$BIN\" actuator $b > \"\$OUT/$n/actuator.json\""
  done
  printf '%s\t%s\n' compare_baseline \
    "mkdir -p \"\$OUT/compare_baseline\" && \"\$BIN\" compare \"\$OUT/flywheel_baseline\" \"\$OUT/flywheel_baseline_no_notches\" --format json --out \"\$OUT/compare_baseline/compare.json\""
}

status=0
for side in ref new; do
  if [ $side = ref ]; then BIN=$REF_BIN; else BIN=$NEW_BIN; fi
  OUT="$WORK/$side"
  ref_id="$REF_REV $(cd "$(dirname "$REF_BIN")" && pwd)/$(basename "$REF_BIN") $(stat -c %Y "$REF_BIN") quick=$QUICK"
  if [ $side = ref ] && [ $REUSE_REF = 1 ] && [ -f "$OUT/.complete" ] &&
     [ "$(cat "$OUT/.complete")" = "$ref_id" ]; then
    echo "== ref: reusing $OUT ($REF_REV)"
    continue
  fi
  rm -rf "$OUT"
  mkdir -p "$OUT"
  echo "== $side: $BIN"
  while IFS=$'\t' read -r name cmd; do
    t0=$(date +%s)
    (cd "$ROOT" && BIN="$BIN" OUT="$OUT" eval "$cmd") > "$OUT/$name.log" 2>&1
    rc=$?
    echo "$rc" > "$OUT/$name.rc"
    printf '  %-36s exit %d  %4d s\n' "$name" "$rc" $(( $(date +%s) - t0 ))
  done < <(cases)
  [ $side = ref ] && echo "$ref_id" > "$OUT/.complete"
done
echo "== comparing $WORK/ref and $WORK/new"
for f in "$WORK"/ref/*.rc; do
  n=$(basename "$f")
  if ! cmp -s "$f" "$WORK/new/$n"; then
    echo "${n%.rc}: exit code $(cat "$f") -> $(cat "$WORK/new/$n" 2> /dev/null || echo missing)"
    status=1
  fi
done
# The logs hold times; the outputs are compared without them.
python3 "$ROOT/scripts/compare_outputs.py" "$WORK/ref" "$WORK/new" || status=1
[ $status = 0 ] && echo "same results" || echo "RESULTS DIFFER"
exit $status
