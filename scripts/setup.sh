#!/usr/bin/env bash
# Installs the Debian packages ambsynth needs (only those missing) and builds
# it into build/ (Release). Idempotent: a second run only rebuilds what changed.
#
#   bash scripts/setup.sh            # install + configure + build
#   BUILD_DIR=build-dbg BUILD_TYPE=Debug bash scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}

# Why each package is here: see README "Dependencies".
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev liblapacke-dev libopenblas-dev libsuitesparse-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev
  libnlopt-dev coinor-libipopt-dev libceres-dev
  # The time_simulation analysis integrates the closed loop with CVODE.
  libsundials-dev
  # Sparse shift-invert Lanczos (header-only) for the modal basis of large
  # models (analysis/modal.h).
  libspectra-dev
  # The browser test of the HTML reports (CTest report_browser): headless
  # Chromium driven by the npm package playwright-core (tests/browser).
  chromium
  # scripts/nightly.sh reads `ambsynth compare --format json` with jq.
  jq
  # CTest export_scipy: SciPy checks the exported analysed model independently.
  python3-scipy
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm for the browser test: by command, not by package, because a
# machine may carry another Node.js build (e.g. NodeSource's nodejs, which
# bundles npm and conflicts with Debian's npm package); Debian's packages only
# when the commands are missing.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The browser test's npm dependency (pinned by tests/browser/package-lock.json).
if [ ! -d tests/browser/node_modules ]; then
  npm ci --prefix tests/browser --no-audit --no-fund >/dev/null
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)"
