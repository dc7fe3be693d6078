#!/usr/bin/env bash
# granlab against LAMMPS on the anchor's scene, serially, same settled layer, same dt, in one run.
#   bench/lammps_compare.sh [BUILD_DIR] [REPEATS]     (default: ./build, 3)
#   GRANLAB_BENCH_CPU=N pins both programs to core N (taskset): the cores of a shared VM can
#   differ by 30 % and more, and a ratio should compare the two on one core.
# Prints a markdown table of median steps/s and the ratio. Needs: deploy/install-deps.sh --bench
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
reps=${2:-3}
command -v lmp >/dev/null || { echo "lmp not found: deploy/install-deps.sh --bench" >&2; exit 1; }
source "$top/bench/anchor_bench.sh"  # sim, anchor, pin, work with the layers, dt_of

# The same model as the deck: velocity Verlet, one gamma_n from the mean pair, no clipping.
scene() {  # kn dt drive
  local drive='{"amplitude": 0.03, "frequency": 2.0}'
  [ "$3" = rest ] && drive='{"kind": "none", "frequency": 2.0}'
  echo "{\"drive\": $drive, \"contact\": {\"kn\": $1, \"damping\": \"mean_pair\"},
         \"integrator\": {\"kind\": \"verlet\", \"dt\": $2}}" > "$work/scene.json"
}
granlab_sps() {  # kn steps
  "${pin[@]}" "$sim" "$work/scene.json" --initial-state "$work/k$1.csv" --no-settle --steps "$2" |
    python3 -c 'import json,sys; print(round(json.load(sys.stdin)["steps_per_second"]))'
}
lammps_sps() {  # kn steps|cycle A0
  "${pin[@]}" bash "$anchor/run-throughput.sh" "$1" "$2" 50 "$3" 2.0 | sed -n 's/lammps_steps_per_second: //p'
}
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

dt4=$(dt_of 1e4); dt6=$(dt_of 1e6)
cycle4=$(python3 -c "print(round(1.0/(2.0*$dt4)))")
cycle6=$(python3 -c "print(round(1.0/(2.0*$dt6)))")
declare -a lc gc lr gr g6
for ((r = 1; r <= reps; ++r)); do
  echo "repeat $r/$reps: shaken cycle, k_n = 1e4 ($cycle4 steps)" >&2
  lc+=("$(lammps_sps 1e4 cycle 0.03)")
  scene 1e4 "$dt4" shaken; gc+=("$(granlab_sps 1e4 "$cycle4")")
  echo "repeat $r/$reps: at rest, k_n = 1e6 (200000 steps)" >&2
  lr+=("$(lammps_sps 1e6 200000 0)")
  scene 1e6 "$dt6" rest; gr+=("$(granlab_sps 1e6 200000)")
  echo "repeat $r/$reps: granlab shaken cycle, k_n = 1e6 ($cycle6 steps)" >&2
  scene 1e6 "$dt6" shaken; g6+=("$(granlab_sps 1e6 "$cycle6")")
done
mlc=$(median "${lc[@]}"); mgc=$(median "${gc[@]}"); mlr=$(median "${lr[@]}"); mgr=$(median "${gr[@]}")
mg6=$(median "${g6[@]}")
ratio() { python3 -c "print(f'{$1/$2:.1f}')"; }
echo
[ ${#pin[@]} -gt 0 ] && echo "both programs on core $GRANLAB_BENCH_CPU"
echo "| case | LAMMPS steps/s | granlab steps/s | ratio |"
echo "|---|---:|---:|---:|"
echo "| one shaken cycle, A0 = 3 cm, f = 2 Hz, k_n = 1e4 N/m, dt = $dt4 s | $mlc | $mgc | $(ratio "$mgc" "$mlc") |"
echo "| settled layer at rest, k_n = 1e6 N/m, 200000 steps, dt = $dt6 s | $mlr | $mgr | $(ratio "$mgr" "$mlr") |"
echo "| one shaken cycle, k_n = 1e6 N/m (granlab only) | | $mg6 | |"
echo
echo "all runs (steps/s): LAMMPS cycle ${lc[*]}; granlab cycle ${gc[*]}; LAMMPS rest ${lr[*]};" \
     "granlab rest ${gr[*]}; granlab cycle 1e6 ${g6[*]}"
