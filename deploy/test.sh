#!/usr/bin/env bash
# Installs what is missing, builds every target, runs the test suite (without the `slow` label);
# then builds the C++ suites again with AddressSanitizer + UndefinedBehaviorSanitizer and runs
# them there too: any sanitizer report fails the test that triggered it.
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
# Line tables only (-g1): backtraces keep file:line, the build takes ~25 % less time, and the
# code is the same (debug info never changes what GCC generates). Unity batches around the
# engine (cmake/granlab_unity.cmake): shared headers compiled once per batch of 8 files.
# The package configuration (no -march=native: the kernels' copies chosen at run time), so the
# tests run what the .deb installs, and the QEMU test can run the binaries as other CPUs.
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DGRANLAB_UNITY=ON -DGRANLAB_NATIVE=OFF
cmake --build "$build" --parallel "$(nproc)"
# The Slurm executor's tests (label slurm) run against a real single-node cluster on this
# machine; brought down afterwards if this script brought it up. It needs root.
exclude=slow
if [ "$(id -u)" -eq 0 ]; then
  if ! "$top/deploy/slurm-dev-cluster.sh" status >/dev/null 2>&1; then
    trap '"$top/deploy/slurm-dev-cluster.sh" down >/dev/null 2>&1 || true' EXIT  # even half up
    "$top/deploy/slurm-dev-cluster.sh" up
  fi
else
  echo "test.sh: not root: the Slurm dev cluster cannot start here, label 'slurm' is skipped" >&2
  exclude='slow|slurm'
fi
(cd "$build" && ctest --output-on-failure --label-exclude "$exclude" --parallel "$(nproc)" --timeout 900)
[ "$sanitize" = 1 ] || exit 0

echo "test.sh: the suite again under AddressSanitizer + UndefinedBehaviorSanitizer"
san=$build-sanitize
# The C++ suites only (unit, hard cases, daemon without sockets, fuzz corpus): the process-level
# Python tests ran above, and building the client and the daemon twice would push CI past 30 min.
# -O1 with line tables: a 10.5 min build on 2 cores instead of ~12.5 min at -O2 -g, line numbers
# still in reports; the engine stays at -O3 whatever the build type, scene and analysis at -O1.
cmake -S "$top" -B "$san" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DGRANLAB_SANITIZE=ON -DGRANLAB_BUILD_BENCH=OFF -DGRANLAB_UNITY=ON -DGRANLAB_NATIVE=OFF \
  -DGRANLAB_SIMD_TARGETS=avx512  # the kernels twice, not three times: scalar and the widest
cmake --build "$san" --parallel "$(nproc)" \
  --target granlab_tests granlab_hard_case_tests granlabd_tests scene_fuzz_replay http_fuzz_replay
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$san"
# The longest instrumented tests, whose paths shorter ones cover, are left to the first pass.
skip=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' "$top/tests/sanitizer_skip.txt" |
  sed 's/\./\\./g' | paste -sd'|')
ctest --output-on-failure --label-exclude 'slow|process' --exclude-regex "^($skip)\$" \
  --parallel "$(nproc)" --timeout 1800
