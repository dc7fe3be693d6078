#!/usr/bin/env bash
# Cost per grain-step from 342 grains (L = 10.08 cm) to 34,200 grains (L = 1008 cm): each layer
# generated and settled by granlab, then one full shaken cycle (A0 = 3 cm, f = 2 Hz,
# k_n = 1e4 N/m, velocity Verlet, dt = t_c/50) from the settled state.
#   bench/grain_scaling.sh [BUILD_DIR] [REPEATS] [FACTORS...]   (default: ./build 1 1 10 100)
# The sizes are interleaved within each repeat (342, 3420, 34200, 342, ...), so a change in the
# machine's background load hits every size alike; the table gives medians and each repeat's
# ratio to 342 grains, whose median is the figure to quote. Within a repeat a size's cycle is
# run again until its runs add up to MIN_SECONDS (default 20) of driving, and its figure is
# their total time over their total grain-steps: a 3 s run of the small layer samples the
# machine's load over as long a stretch as the long layer's single 4-minute run does.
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
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
least() { printf '%s\n' "$@" | sort -g | head -1; }

for n in "${factors[@]}"; do
  grains=$((342 * n)); length=$(python3 -c "print(round(0.1008 * $n, 6))")
  cat > "$work/s$n.json" <<JSON
{"grains": {"count": $grains}, "channel": {"length": $length},
 "drive": {"amplitude": 0.03, "frequency": 2.0}, "contact": {"kn": 1e4},
 "integrator": {"kind": "verlet", "dt": $dt}}
JSON
  echo "settling $grains grains" >&2
  "$sim" "$work/s$n.json" --steps 1 --save-settled "$work/settled$n.csv" >/dev/null
done

declare -A ns ratio
for ((r = 1; r <= reps; ++r)); do
  base=""
  for n in "${factors[@]}"; do
    wall=0; runs=0
    while [ "$runs" -eq 0 ] || python3 -c "import sys; sys.exit(0 if $wall < ${MIN_SECONDS:-20} else 1)"; do
      echo "repeat $r/$reps: $((342 * n)) grains, $steps steps, run $((runs + 1))" >&2
      w=$("$sim" "$work/s$n.json" --initial-state "$work/settled$n.csv" --no-settle \
        --steps "$steps" | python3 -c 'import json,sys; d = json.load(sys.stdin); print(d["drive_steps"] / d["steps_per_second"])')
      wall=$(python3 -c "print($wall + $w)"); runs=$((runs + 1))
    done
    v=$(python3 -c "print(f'{1e9 * $wall / ($runs * $steps * 342 * $n):.3f}')")
    ns[$n]="${ns[$n]:-} $v"
    [ -n "$base" ] || base=$v
    ratio[$n]="${ratio[$n]:-} $(python3 -c "print(f'{$v/$base:.3f}')")"
  done
done
# The fastest repeat of each size is its cost on the quietest stretch of the machine: another
# tenant's load only ever adds time. Its ratio is quoted beside the median of the ratios.
read -r -a a0 <<<"${ns[${factors[0]}]}"; best0=$(least "${a0[@]}")
echo "| grains | channel (m) | ns per grain-step (median) | relative to 342 (median of repeats) | fastest repeat: ns (ratio) | all repeats: ns (ratio) |"
echo "|---:|---:|---:|---:|---:|---|"
for n in "${factors[@]}"; do
  read -r -a a <<<"${ns[$n]}"; read -r -a q <<<"${ratio[$n]}"
  all=""; for ((k = 0; k < ${#a[@]}; ++k)); do all+="${a[$k]} (${q[$k]}) "; done
  best=$(least "${a[@]}")
  echo "| $((342 * n)) | $(python3 -c "print(round(0.1008 * $n, 6))") | $(median "${a[@]}") | $(median "${q[@]}") | $best ($(python3 -c "print(f'{$best/$best0:.3f}')")) | $all|"
done
