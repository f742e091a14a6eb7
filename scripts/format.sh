#!/usr/bin/env bash
# Formats all C++ sources with the repository's .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
find include src tests -name '*.h' -o -name '*.cc' | xargs clang-format -i
