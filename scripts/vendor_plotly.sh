#!/usr/bin/env bash
# Vendors plotly.js (the npm package plotly.js-dist-min) into third_party/plotly/:
# plotly.min.js and its LICENSE. The HTML reports embed this file (it is
# compiled into the ambsynth binary, see cmake/embed_text.cmake), so a report
# opens from disk with no network.
#
#   bash scripts/vendor_plotly.sh           # the version pinned below
#   bash scripts/vendor_plotly.sh 4.2.0     # another version; then update
#                                           # third_party/plotly/README.md
set -euo pipefail
cd "$(dirname "$0")/.."
VERSION=${1:-4.1.2}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
npm install --prefix "$scratch" --no-audit --no-fund --no-save "plotly.js-dist-min@${VERSION}" >/dev/null
pkg="$scratch/node_modules/plotly.js-dist-min"
if grep -q '</script' "$pkg/plotly.min.js"; then
  echo "vendor_plotly: plotly.min.js contains '</script' and cannot be inlined" >&2
  exit 1
fi
cp "$pkg/plotly.min.js" third_party/plotly/plotly.min.js
cp "$pkg/LICENSE" third_party/plotly/LICENSE
echo "vendored plotly.js-dist-min $(node -p "require('$pkg/package.json').version") into third_party/plotly/"
