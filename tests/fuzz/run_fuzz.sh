#!/usr/bin/env bash
# Runs one of the libFuzzer targets (clang, ASan + UBSan), then merges what it found into the
# kept corpus, minimised, so that ctest's replay (scene_fuzz_corpus, http_fuzz_corpus) runs it.
#   tests/fuzz/run_fuzz.sh [scene|http] [SECONDS] [BUILD_DIR]   default: scene, 600 s, ./build-fuzz
#     scene: the scene parser and validator (corpus tests/fuzz/corpus)
#     http:  granlabd's request handling, raw bytes to the API handler (corpus
#            tests/fuzz/http_corpus, seeded by the hostile requests of tests/data/http_corpus)
# Prints libFuzzer's final statistics (executions, coverage) and any crash input it saved.
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
target=scene
case ${1:-} in scene|http) target=$1; shift ;; esac
seconds=${1:-600}
build=${2:-$top/build-fuzz}
command -v clang++ >/dev/null || { echo "run_fuzz.sh: clang++ missing: run deploy/install-deps.sh --fuzz" >&2; exit 1; }
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DGRANLAB_FUZZ=ON >/dev/null
cmake --build "$build" --target "granlab_${target}_fuzzer"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
mkdir -p "$work/new" "$top/var/fuzz"
if [ "$target" = scene ]; then
  corpus=$top/tests/fuzz/corpus
  seeds=()
  # The JSON dictionary steers mutations towards the scene's own keys and values.
  # max_len is granlabd's default body limit (1 MiB): libFuzzer truncates longer inputs, and the
  # corpus's deep seeds (60,000 and 100,000 levels, 200-300 KB: depths that once overflowed the
  # stack) must stay whole. With 4096 bytes nothing deeper than 4096 levels could ever be tried.
  options=(-dict="$top/tests/fuzz/scene.dict" -max_len=1048576)
else
  corpus=$top/tests/fuzz/http_corpus
  seeds=("$top/tests/data/http_corpus")
  # The scene's words too: a body is a job request. 64 KB holds every seed but the oversized
  # ones, whose point (the limits) a shorter declared length makes as well.
  options=(-dict="$top/tests/fuzz/http.dict" -dict="$top/tests/fuzz/scene.dict" -max_len=65536)
fi
mkdir -p "$corpus"
fuzzer=$build/tests/fuzz/granlab_${target}_fuzzer
"$fuzzer" "$work/new" "$corpus" "${seeds[@]}" "${options[@]}" \
  -max_total_time="$seconds" -timeout=10 -print_final_stats=1 \
  -artifact_prefix="$top/var/fuzz/" 2>&1 | tee "$top/var/fuzz/last_run_$target.log" |
  grep -E '^(#|stat::|==|SUMMARY|artifact)' | tail -25
# Keep only inputs that add coverage: merge the new ones into the kept corpus.
"$fuzzer" -merge=1 "$corpus" "$work/new" 2>&1 | grep -E 'MERGE-OUTER' || true
echo "corpus: $(ls "$corpus" | wc -l) files in ${corpus#"$top"/}"
