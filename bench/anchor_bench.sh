# Sourced by the benchmarks on the LAMMPS anchor's settled layers (bench/lammps_compare.sh,
# bench/spring_cost.sh), which set `top` and `build` first. Checks granlab-sim and the anchor
# deck, pins the runs to GRANLAB_BENCH_CPU (a core this process may run on: `pin`), and makes a
# temporary `work` directory holding the layers as CSV (k1e4.csv, k1e6.csv); dt_of KN prints
# the deck's dt at t_c/50.
anchor=${GRANLAB_ANCHOR:-$top/../shared/anchors/lammps}
sim=$build/server/granlab-sim
[ -x "$sim" ] || { echo "build granlab-sim first ($sim)" >&2; exit 1; }
[ -d "$anchor" ] || { echo "anchor deck not found: $anchor (set GRANLAB_ANCHOR)" >&2; exit 1; }
pin=()
if [ -n "${GRANLAB_BENCH_CPU:-}" ]; then
  command -v taskset >/dev/null || { echo "GRANLAB_BENCH_CPU needs taskset (util-linux)" >&2; exit 1; }
  [[ "$GRANLAB_BENCH_CPU" =~ ^[0-9]+$ ]] && taskset -c "$GRANLAB_BENCH_CPU" true 2>/dev/null || {
    echo "GRANLAB_BENCH_CPU: got '$GRANLAB_BENCH_CPU'; allowed: a core this process may run on" \
      "($(taskset -cp $$ | sed 's/.*: //'))" >&2
    exit 1
  }
  pin=(taskset -c "$GRANLAB_BENCH_CPU")
fi
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for kn in 1e4 1e6; do
  python3 "$top/bench/lammps_data_to_csv.py" "$anchor/settled_k$kn.data" "$work/k$kn.csv" >/dev/null
done
dt_of() { python3 "$anchor/params.py" "$1" 50 | sed -E 's/.*-var dt ([^ ]+).*/\1/'; }
