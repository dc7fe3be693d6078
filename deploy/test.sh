#!/usr/bin/env bash
# Installs what is missing, builds every target, runs the test suite (without the `slow` label);
# then builds the suite again with AddressSanitizer + UndefinedBehaviorSanitizer and runs it
# there too: any sanitizer report fails the test that triggered it.
#   deploy/test.sh [BUILD_DIR] [--no-sanitize]   default build dir: ./build (sanitized: BUILD_DIR-sanitize)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=$top/build
sanitize=1
for arg in "$@"; do
  case $arg in
    --no-sanitize) sanitize=0 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    -*) echo "test.sh: unknown option '$arg' (allowed: --no-sanitize)" >&2; exit 1 ;;
    *) build=$arg ;;
  esac
done
"$top/deploy/install-deps.sh"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build" --parallel "$(nproc)"
(cd "$build" && ctest --output-on-failure --label-exclude slow --parallel "$(nproc)" --timeout 900)
[ "$sanitize" = 1 ] || exit 0

echo "test.sh: the suite again under AddressSanitizer + UndefinedBehaviorSanitizer"
san=$build-sanitize
cmake -S "$top" -B "$san" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANLAB_SANITIZE=ON \
  -DGRANLAB_BUILD_BENCH=OFF
cmake --build "$san" --parallel "$(nproc)"
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$san"
ctest --output-on-failure --label-exclude slow --parallel "$(nproc)" --timeout 1800
