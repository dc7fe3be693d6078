#!/usr/bin/env bash
# What particle frames cost a run: granlab-sim on the paper's 342-grain layer (quick accuracy,
# A0 = 3 cm, f = 2 Hz, 1 + 3 cycles) without frames, with a frame every cycle, and with 25
# frames a cycle (what a smooth film needs), alternating, REPEATS times; prints each run's
# wall time and steps/s and the medians, with the change against no frames.
#   bench/snapshot_cost.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
repeats=${2:-3}
sim=$build/server/granlab-sim
work=$(mktemp -d /tmp/granlab_snapshot_cost_XXXXXX)
trap 'rm -rf "$work"' EXIT

base='"accuracy": "quick", "drive": {"amplitude": 0.03, "frequency": 2.0},
  "run": {"transient_cycles": 1, "measured_cycles": 3}'
echo "{$base}" >"$work/none.json"
echo "{$base, \"output\": {\"snapshots\": {\"every_cycles\": 1, \"phases\": [0]}}}" >"$work/cycle.json"
phases=$(python3 -c 'print(", ".join(str(k / 25) for k in range(25)))')
echo "{$base, \"output\": {\"snapshots\": {\"every_cycles\": 1, \"phases\": [$phases]}}}" >"$work/film.json"

declare -A rates
for r in $(seq "$repeats"); do
  for v in none cycle film; do
    args=("$work/$v.json")
    [ "$v" != none ] && args+=(--snapshots "$work/out_$v") && rm -rf "$work/out_$v"
    start=$(date +%s.%N)
    out=$("$sim" "${args[@]}")
    wall=$(python3 -c "import time; print(f'{time.time() - $start:.3f}')")
    rate=$(echo "$out" | python3 -c 'import json,sys; print(round(json.load(sys.stdin)["steps_per_second"]))')
    frames=$( [ "$v" = none ] && echo 0 || ls "$work/out_$v"/frame_*.vtp | wc -l)
    echo "repeat $r  $v: $wall s wall, $rate steps/s, $frames frames"
    rates[$v]="${rates[$v]:-} $rate"
  done
done
python3 - "${rates[none]}" "${rates[cycle]}" "${rates[film]}" <<'PY'
import statistics, sys
none, cycle, film = (statistics.median(map(int, a.split())) for a in sys.argv[1:])
print(f"median steps/s: no frames {none:,.0f}; a frame every cycle {cycle:,.0f} "
      f"({100 * (cycle / none - 1):+.1f} %); 25 frames a cycle {film:,.0f} ({100 * (film / none - 1):+.1f} %)")
PY
