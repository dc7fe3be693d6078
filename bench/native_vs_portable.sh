#!/usr/bin/env bash
# The package build (GRANLAB_NATIVE=OFF: the kernels' copies chosen at run time) against the
# native one (-march=native), in one run, alternating, on the LAMMPS anchor's settled layers:
#   bench/native_vs_portable.sh NATIVE_BUILD PORTABLE_BUILD [REPEATS]     (default 3)
# Cases: the layer at rest (k_n = 1e6, 200,000 steps) with Verlet and with Gear, and one shaken
# cycle (k_n = 1e4, A0 = 3 cm, f = 2 Hz) with Verlet. Rows: native; portable on the path it
# takes; portable restricted to avx2 and to scalar (GRANLAB_SIMD). Medians of steps/s, each
# against native. GRANLAB_BENCH_CPU=N pins every run to core N. Needs the anchor deck.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
native=$1 portable=$2 reps=${3:-3}
build=$native
source "$top/bench/anchor_bench.sh"  # pin, work with the layers, dt_of (and checks the native sim)
[ -x "$portable/server/granlab-sim" ] || { echo "build $portable/server/granlab-sim first" >&2; exit 1; }
dt4=$(dt_of 1e4); dt6=$(dt_of 1e6)
cycle4=$(python3 -c "print(round(1.0/(2.0*$dt4)))")
scene() {  # name kn dt drive integrator
  local drive='{"amplitude": 0.03, "frequency": 2.0}'
  [ "$4" = rest ] && drive='{"kind": "none", "frequency": 2.0}'
  echo "{\"drive\": $drive, \"contact\": {\"kn\": $2, \"damping\": \"mean_pair\"},
         \"integrator\": {\"kind\": \"$5\", \"dt\": $3}}" > "$work/$1.json"
}
scene rest_verlet 1e6 "$dt6" rest verlet
scene rest_gear 1e6 "$dt6" rest gear5
scene cycle_verlet 1e4 "$dt4" shaken verlet
sps() {  # build simd case kn steps -> steps/s and the path taken
  GRANLAB_SIMD=$2 "${pin[@]}" "$1/server/granlab-sim" "$work/$3.json" --initial-state "$work/k$4.csv" \
    --no-settle --steps "$5" |
    python3 -c 'import json,sys; j=json.load(sys.stdin); print(round(j["steps_per_second"]), j.get("simd", "-"))'
}
declare -A runs path
rows=("native:" "portable:" "portable:avx2" "portable:scalar")
cases=("rest_verlet 1e6 200000" "rest_gear 1e6 200000" "cycle_verlet 1e4 $cycle4")
for ((r = 1; r <= reps; ++r)); do
  for c in "${cases[@]}"; do
    set -- $c
    for row in "${rows[@]}"; do  # alternating: every row once per case per repeat
      b=${row%%:*}; simd=${row#*:}
      dir=$native; [ "$b" = portable ] && dir=$portable
      read -r v p < <(sps "$dir" "$simd" "$1" "$2" "$3")
      runs["$row|$1"]+="$v "; path["$row|$1"]=$p
    done
  done
  echo "repeat $r/$reps done" >&2
done
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo
[ ${#pin[@]} -gt 0 ] && echo "every run on core $GRANLAB_BENCH_CPU"
echo "| build (path) | at rest, Verlet | at rest, Gear | shaken cycle, Verlet |"
echo "|---|---:|---:|---:|"
for row in "${rows[@]}"; do
  line="| $row (${path["$row|rest_verlet"]})"
  for c in rest_verlet rest_gear cycle_verlet; do
    m=$(median ${runs["$row|$c"]}); base=$(median ${runs["native:|$c"]})
    line+=" | $m ($(python3 -c "print(f'{$m/$base:.2f}')"))"
  done
  echo "$line |"
done
echo
for row in "${rows[@]}"; do
  for c in rest_verlet rest_gear cycle_verlet; do echo "$row $c: ${runs["$row|$c"]}"; done
done
