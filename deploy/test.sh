#!/usr/bin/env bash
# Installs what is missing, builds every target, runs the test suite (without the `slow` label).
#   deploy/test.sh [BUILD_DIR]     default build dir: ./build
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
"$top/deploy/install-deps.sh"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build" --parallel "$(nproc)"
cd "$build"
ctest --output-on-failure --label-exclude slow --parallel "$(nproc)" --timeout 900
