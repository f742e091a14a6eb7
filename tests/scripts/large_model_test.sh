#!/usr/bin/env bash
# A generated rotor + stator + housing model of 20,380 DOF
# (scripts/make_large_model.py 38: the flywheel with every element split in
# 38) runs its open-loop modal analysis and a closed-loop verdict through the
# sparse modal basis (analysis/modal.h kSparseModalDofs). Reference: the
# same flywheel at 548 DOF (factor 1, the dense path): the loop's least
# damped mode, the housing's at 1125.4 Hz, converges with the mesh to within
# 0.1 % (1124.6 Hz measured at factors 10, 20 and 38), and the verdict is the
# same (stable).
set -euo pipefail
src=$1
cli=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$src/scripts/make_large_model.py" 1 "$work/x1.yaml" > /dev/null
python3 "$src/scripts/make_large_model.py" 38 "$work/x38.yaml" > /dev/null
for f in 1 38; do
  OPENBLAS_NUM_THREADS=1 "$cli" run "$work/x$f.yaml" --out "$work/r$f" > /dev/null 2>&1
done
dof=$(jq '.model.dof' "$work/r38/summary.json")
[ "$dof" -ge 20000 ] || { echo "only $dof DOF"; exit 1; }
for f in 1 38; do
  [ "$(jq '.stability.stable' "$work/r$f/summary.json")" = true ] || { echo "x$f not stable"; exit 1; }
done
[ "$(jq '.analyses | index("modal") != null' "$work/r38/summary.json")" = true ] || {
  echo "no modal analysis"; exit 1; }
python3 - "$work/r1/summary.json" "$work/r38/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["stability"]["worst_mode"]["freq_hz"] for p in sys.argv[1:])
print(f"least damped mode: {a:.2f} Hz at 548 DOF, {b:.2f} Hz at 20380 DOF")
assert abs(b - a) <= 1e-3 * a, (a, b)
PY
echo "large model: $dof DOF, stable, least damped mode converged"
