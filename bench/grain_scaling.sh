#!/usr/bin/env bash
# Cost per grain-step from 342 grains (L = 10.08 cm) to 34,200 grains (L = 1008 cm): each layer
# generated and settled by granlab, then one full shaken cycle (A0 = 3 cm, f = 2 Hz,
# k_n = 1e4 N/m, velocity Verlet, dt = t_c/50) from the settled state.
#   bench/grain_scaling.sh [BUILD_DIR] [REPEATS] [FACTORS...]   (default: ./build 1 1 10 100)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
reps=${2:-1}
shift $(( $# > 2 ? 2 : $# )) || true
factors=("$@"); [ ${#factors[@]} -gt 0 ] || factors=(1 10 100)
sim=$build/server/granlab-sim
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
dt=2.139092227e-07
steps=$(python3 -c "print(round(1.0/(2.0*$dt)))")
echo "| grains | channel (m) | steps/s | ns per grain-step | relative to 342 |"
echo "|---:|---:|---:|---:|---:|"
base=""
for n in "${factors[@]}"; do
  grains=$((342 * n)); length=$(python3 -c "print(round(0.1008 * $n, 6))")
  cat > "$work/s$n.json" <<JSON
{"grains": {"count": $grains}, "channel": {"length": $length},
 "drive": {"amplitude": 0.03, "frequency": 2.0}, "contact": {"kn": 1e4},
 "integrator": {"kind": "verlet", "dt": $dt}}
JSON
  "$sim" "$work/s$n.json" --steps 1 --save-settled "$work/settled$n.csv" >/dev/null
  best=()
  for ((r = 1; r <= reps; ++r)); do
    best+=("$("$sim" "$work/s$n.json" --initial-state "$work/settled$n.csv" --no-settle \
      --steps "$steps" | python3 -c 'import json,sys; print(json.load(sys.stdin)["steps_per_second"])')")
  done
  sps=$(printf '%s\n' "${best[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
  ns=$(python3 -c "print(f'{1e9/($sps*$grains):.3f}')")
  [ -n "$base" ] || base=$ns
  echo "| $grains | $length | $(python3 -c "print(round($sps))") | $ns | $(python3 -c "print(f'{$ns/$base:.3f}')") |"
done
