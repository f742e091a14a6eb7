#!/usr/bin/env bash
# Acceptance check of the flagship's verdict by an independent tool: export the
# analysed model of studies/flywheel_baseline.yaml at three speeds and let SciPy
# (Debian's python3-scipy, installed by scripts/setup.sh) compute its
# eigenvalues (tests/scripts/export_scipy_check.py).
#   export_scipy_test.sh SOURCE_DIR AMBSYNTH
set -euo pipefail
src=$1
cli=$2
py=/usr/bin/python3
"$py" -c "import scipy" || { echo "python3-scipy is missing (scripts/setup.sh installs it)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for rpm in 0 10000 20000; do
  "$cli" export "$src/studies/flywheel_baseline.yaml" --speed "$rpm" --out "$tmp/x$rpm" > /dev/null
  echo -n "$rpm rpm: "
  "$py" "$src/tests/scripts/export_scipy_check.py" "$tmp/x$rpm" 1e-8
done
