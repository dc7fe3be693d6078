#!/usr/bin/env bash
# What the tangential spring costs per step against the viscous law, on the anchor's scene and
# settled layer (as bench/lammps_compare.sh: velocity Verlet at t_c/50, one gamma_n from the
# mean pair): at rest (k_n = 1e6 N/m, 200000 steps) and over one shaken cycle (k_n = 1e4 N/m,
# A0 = 3 cm, 2 Hz). The two laws alternate, REPEATS times each; prints the median steps/s of
# each and their ratio. With CALLGRIND=1 it counts instructions instead (one run each, 20000
# steps at rest, 50000 shaken), the figure that does not move with the machine's load.
#   bench/spring_cost.sh [BUILD_DIR] [REPEATS]     (default: ./build, 5)
#   GRANLAB_BENCH_CPU=N pins the runs to core N (taskset).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
reps=${2:-5}
source "$top/bench/anchor_bench.sh"  # sim, anchor, pin, work with the layers, dt_of
scene() {  # model kn dt rest|shaken
  local drive='{"amplitude": 0.03, "frequency": 2.0}'
  [ "$4" = rest ] && drive='{"kind": "none", "frequency": 2.0}'
  echo "{\"drive\": $drive, \"contact\": {\"kn\": $2, \"damping\": \"mean_pair\"},
         \"friction\": {\"model\": \"$1\"}, \"integrator\": {\"kind\": \"verlet\", \"dt\": $3}}" \
    >"$work/$1_$4.json"
}
dt4=$(dt_of 1e4); dt6=$(dt_of 1e6)
cycle4=$(python3 -c "print(round(1.0/(2.0*$dt4)))")
for model in viscous spring; do scene $model 1e6 "$dt6" rest; scene $model 1e4 "$dt4" shaken; done
run() {  # model rest|shaken steps
  local kn=1e4; [ "$2" = rest ] && kn=1e6
  "${pin[@]}" "$sim" "$work/$1_$2.json" --initial-state "$work/k$kn.csv" --no-settle --steps "$3"
}
if [ "${CALLGRIND:-0}" = 1 ]; then
  echo "| case | viscous instructions | spring instructions | ratio |"
  echo "|---|---:|---:|---:|"
  for case in rest shaken; do
    steps=20000; [ $case = shaken ] && steps=50000
    declare -A ir=()
    for model in viscous spring; do
      valgrind --tool=callgrind --callgrind-out-file="$work/cg.$model.$case" \
        "$sim" "$work/${model}_$case.json" --initial-state "$work/k$([ $case = rest ] && echo 1e6 || echo 1e4).csv" \
        --no-settle --steps $steps >/dev/null 2>"$work/cg.$model.$case.log"
      ir[$model]=$(sed -n 's/.*Collected : //p' "$work/cg.$model.$case.log")
    done
    echo "| $case, $steps steps | ${ir[viscous]} | ${ir[spring]} | $(python3 -c "print(f'{${ir[spring]}/${ir[viscous]}:.3f}')") |"
  done
  exit 0
fi
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
sps() { python3 -c 'import json,sys; print(round(json.load(sys.stdin)["steps_per_second"]))'; }
declare -a vr sr vc sc
for ((r = 1; r <= reps; ++r)); do
  echo "repeat $r/$reps" >&2
  vr+=("$(run viscous rest 200000 | sps)"); sr+=("$(run spring rest 200000 | sps)")
  vc+=("$(run viscous shaken "$cycle4" | sps)"); sc+=("$(run spring shaken "$cycle4" | sps)")
done
echo "spring_cost: $(date -u +%FT%TZ), family $(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | xargs)," \
  "commit $(git -C "$top" rev-parse --short HEAD), core ${GRANLAB_BENCH_CPU:-any}, medians of $reps"
echo "| case | viscous steps/s | spring steps/s | spring cost (viscous / spring) |"
echo "|---|---:|---:|---:|"
for c in rest shaken; do
  if [ $c = rest ]; then v=$(median "${vr[@]}"); s=$(median "${sr[@]}"); label="at rest, k_n = 1e6, 200000 steps"
  else v=$(median "${vc[@]}"); s=$(median "${sc[@]}"); label="one shaken cycle, k_n = 1e4, $cycle4 steps"; fi
  echo "| $label | $v | $s | $(python3 -c "print(f'{$v/$s:.2f}x')") |"
done
echo "all runs: viscous rest ${vr[*]}; spring rest ${sr[*]}; viscous shaken ${vc[*]}; spring shaken ${sc[*]}"
