#!/usr/bin/env bash
# Nightly job: runs a study, compares it with the previous night's run of the
# same study, writes the comparison report next to the new run, and exits 1
# when a tracked metric regressed beyond its tolerance, when the study's own
# acceptance failed, or when an optimisation found no feasible design.
#
#   bash scripts/nightly.sh STUDY.yaml [--results DIR] [--tol METRIC=TOL]... [-- RUN_ARGS...]
#
#   --results DIR   where runs accumulate (default results/nightly under the
#                   current directory, like `ambsynth run`'s results/): one
#                   directory per night, DIR/<study file name>/<UTC time>/, each a
#                   complete `ambsynth run` directory plus compare.html and
#                   compare.json (against the previous complete run); nothing is
#                   deleted, prune with e.g. `find DIR -maxdepth 2 -mtime +90`.
#   --tol M=TOL     tolerance of metric M: an absolute value (1e-4) or a
#                   percentage of the previous value (5%). Tracked by default,
#                   each at 5 %: stability.stable, stability.min_damping_ratio,
#                   sensitivity.peak_max, voltage.peak_max_V, voltage.margin_min,
#                   displacement.ratio_max; --tol adds a metric or changes its
#                   tolerance. Whether lower or higher is better comes from
#                   `ambsynth compare --format json` (metrics[].direction).
#   RUN_ARGS        passed to `ambsynth run` (e.g. --set PATH=VALUE, --jobs 2).
#
# For an optimisation the compared candidate is the optimum (summary.json
# `optimum`, as RUN_DIR:EVAL_ID); for a single run it is the run itself.
# The first night has nothing to compare with and only checks feasibility.
# Exit codes: 0 no regression, 1 regression / acceptance failed / no feasible
# design, 2 bad input (from ambsynth, or bad arguments here), 3 other errors.
#
# Cron (every night at 02:00, one log per study):
#   0 2 * * * cd /srv/ambsynth && bash scripts/nightly.sh studies/flywheel_codesign.yaml \
#       -- --jobs 2 >> results/nightly/flywheel_codesign.log 2>&1
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
AMBSYNTH=${AMBSYNTH:-$ROOT/build/ambsynth}

usage() { echo "usage: scripts/nightly.sh STUDY.yaml [--results DIR] [--tol METRIC=TOL]... [-- RUN_ARGS...]" >&2; exit 2; }
[ $# -ge 1 ] || usage
STUDY=$1; shift
RESULTS=results/nightly
declare -A TOL=(
  [stability.stable]=5% [stability.min_damping_ratio]=5% [sensitivity.peak_max]=5%
  [voltage.peak_max_V]=5% [voltage.margin_min]=5% [displacement.ratio_max]=5%
)
RUN_ARGS=()
while [ $# -gt 0 ]; do
  case $1 in
    --results) [ $# -ge 2 ] || usage; RESULTS=$2; shift 2 ;;
    --tol) [ $# -ge 2 ] || usage
           [[ $2 == *=* ]] || { echo "nightly: --tol needs METRIC=TOL, got '$2'" >&2; exit 2; }
           TOL[${2%%=*}]=${2#*=}; shift 2 ;;
    --) shift; RUN_ARGS=("$@"); break ;;
    *) echo "nightly: unknown argument '$1'" >&2; usage ;;
  esac
done
for m in "${!TOL[@]}"; do
  [[ ${TOL[$m]} =~ ^[0-9.eE+-]+%?$ ]] || { echo "nightly: bad tolerance '${TOL[$m]}' for $m" >&2; exit 2; }
done
[ -f "$STUDY" ] || { echo "nightly: no study file '$STUDY'" >&2; exit 2; }
command -v jq >/dev/null || { echo "nightly: needs jq (scripts/setup.sh installs it)" >&2; exit 3; }

NAME=$(basename "$STUDY" .yaml)
BASE="$RESULTS/$NAME"
mkdir -p "$BASE"
NEW="$BASE/$(date -u +%Y%m%dT%H%M%SZ)"
# The previous complete run (summary.json written last by every run).
PREV=""
for d in $(ls -1d "$BASE"/*/ 2>/dev/null | sort); do
  d=${d%/}
  [ "$d" != "$NEW" ] && [ -f "$d/summary.json" ] && PREV=$d
done

echo "nightly: $STUDY -> $NEW"
"$AMBSYNTH" run "$STUDY" --out "$NEW" "${RUN_ARGS[@]}" >/dev/null
rc=$?
if [ $rc -eq 2 ] || [ $rc -ge 3 ]; then echo "nightly: the run failed (exit $rc)" >&2; exit $rc; fi
[ -f "$NEW/summary.json" ] || { echo "nightly: the run wrote no summary.json" >&2; exit 3; }
failed=0
[ $rc -eq 1 ] && { echo "nightly: FAIL: the study's declared acceptance failed or the run was interrupted (see $NEW/summary.json)"; failed=1; }

# The candidate of a run directory: the optimum of an optimisation, else the run.
candidate() {
  local dir=$1
  if jq -e 'has("optimize")' "$dir/summary.json" >/dev/null; then
    local id
    id=$(jq -r '.optimum.eval_id // empty' "$dir/summary.json")
    [ -n "$id" ] && echo "$dir:$id" || echo ""
  else
    echo "$dir"
  fi
}
NEWC=$(candidate "$NEW")
if [ -z "$NEWC" ]; then
  echo "nightly: FAIL: no feasible design in $NEW"
  exit 1
fi
if [ -z "$PREV" ]; then
  echo "nightly: first run of $NAME, nothing to compare with"
  exit $failed
fi
PREVC=$(candidate "$PREV")
if [ -z "$PREVC" ]; then
  echo "nightly: the previous run $PREV had no feasible design; comparing nothing"
  exit $failed
fi
"$AMBSYNTH" compare "$PREVC" "$NEWC" --out "$NEW/compare.html" >/dev/null || { echo "nightly: compare failed" >&2; exit 3; }
"$AMBSYNTH" compare "$PREVC" "$NEWC" --format json --out "$NEW/compare.json" >/dev/null || { echo "nightly: compare failed" >&2; exit 3; }

# Regressions: for each tracked metric, old = candidates[0], new = candidates[1].
for m in $(printf '%s\n' "${!TOL[@]}" | sort); do
  tol=${TOL[$m]}
  line=$(jq -r --arg m "$m" --arg tol "$tol" '
    (.metrics[] | select(.name == $m) | .direction) as $dir
    | .candidates[0].metrics[$m] as $old | .candidates[1].metrics[$m] as $new
    | if $old == null then "skip"
      elif $new == null then "REGRESSION \($m): missing in the new run (was \($old))"
      else
        (if ($tol | endswith("%")) then (($tol | rtrimstr("%") | tonumber) / 100 * ($old | fabs))
         else ($tol | tonumber) end) as $t
        | if ($dir == "lower" and $new > $old + $t) or ($dir == "higher" and $new < $old - $t)
          then "REGRESSION \($m): \($old) -> \($new) (\($dir) is better, tolerance \($tol))"
          else "ok \($m): \($old) -> \($new)" end
      end' "$NEW/compare.json")
  [ -z "$line" ] && line="skip"
  case $line in
    REGRESSION*) echo "nightly: $line"; failed=1 ;;
    ok*) echo "nightly: $line" ;;
  esac
done
[ $failed -eq 0 ] && echo "nightly: no regression against $PREV" || echo "nightly: FAIL (report: $NEW/compare.html)"
exit $failed
