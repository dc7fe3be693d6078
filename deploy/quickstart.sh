#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job. Until the daemon and the client
# exist, the main job is the engine itself on the ristow1997 scene at A0 = 3 cm: one frequency
# below the paper's f_c = 1.4 Hz and one above, printing E_kin and T_gran for each.
#   deploy/quickstart.sh [BUILD_DIR]     default build dir: ./build
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
"$top/deploy/install-deps.sh"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target granlab-sim granlab

out=$top/var/quickstart
mkdir -p "$out"
# Short runs: springs softened from the paper's 1e6 to 1e4 N/m (t_c 10x longer, 10x fewer
# steps), velocity Verlet, 1 transient + 2 measured cycles. Accuracy is the paper's only in kind.
kn=1e4
for f in 1.2 2.0; do
  cat > "$out/scene_$f.json" <<JSON
{"preset": "ristow1997", "drive": {"amplitude": 0.03, "frequency": $f},
 "contact": {"kn": $kn}, "integrator": {"kind": "verlet"},
 "run": {"transient_cycles": 1, "measured_cycles": 2}}
JSON
done
echo "Running the ristow1997 scene at A0 = 3 cm, k_n = $kn N/m (softened; paper: 1e6), two frequencies in parallel:"
pids=()
for f in 1.2 2.0; do
  "$build/server/granlab-sim" "$out/scene_$f.json" --progress --series "$out/series_$f.csv" \
    > "$out/summary_$f.json" 2> >(sed -u "s/^/  f = $f Hz  /" >&2) &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done

python3 - "$out" "$top/tests/data/ristow1997" <<'PY'
import csv, json, math, sys
out, ref = sys.argv[1], sys.argv[2]
runs = {f: json.load(open(f"{out}/summary_{f}.json")) for f in ("1.2", "2.0")}
def fmt(e):
    return f"{e['value']:.3e} +- {e['sigma']:.1e}" if e["sigma"] is not None else f"{e['value']:.3e}"
print()
print(f"{'f (Hz)':>7} {'E_kin (J)':>22} {'T_gran (J)':>22} {'E_kin/(m(A0w)^2/2)':>19} {'steps':>10} {'wall (s)':>9}")
for f, r in runs.items():
    s = r["scene"]
    d = s["grains"]["diameter"]
    m = s["grains"]["density"] * math.pi * d ** 3 / 6
    scale = 0.5 * m * (s["drive"]["amplitude"] * 2 * math.pi * float(f)) ** 2
    print(f"{f:>7} {fmt(r['e_kin']):>22} {fmt(r['t_gran']):>22} {r['e_kin']['value'] / scale:>19.3g}"
          f" {r['steps']:>10} {r['wall_seconds']:>9.1f}")
ours_e = runs["2.0"]["e_kin"]["value"] / runs["1.2"]["e_kin"]["value"]
ours_t = runs["2.0"]["t_gran"]["value"] / runs["1.2"]["t_gran"]["value"]
def paper(name, f):
    rows = list(csv.reader(open(f"{ref}/{name}")))[1:]
    return min(((abs(float(a) - f), float(b)) for a, b in rows))[1]
pe = paper("fig4a_Ekin_vs_f_A0_3cm.csv", 2.0) / paper("fig4a_Ekin_vs_f_A0_3cm.csv", 1.25)
pt = paper("fig4b_Tgran_vs_f_A0_3cm.csv", 2.0) / paper("fig4b_Tgran_vs_f_A0_3cm.csv", 1.25)
print(f"\nrise from 1.2 to 2.0 Hz: E_kin x{ours_e:.0f}, T_gran x{ours_t:.0f} here;"
      f" the paper (Fig. 4, 1.25 to 2.0 Hz): E_kin x{pe:.0f}, T_gran x{pt:.0f}")
print("The paper finds f_c = 1.4 Hz at A0 = 3 cm from T_gran (fitting f_c needs more frequencies:")
print("the analysis and the daemon's f_c search come with granlab's next releases).")
r = runs["2.0"]
print(f"kernel: {r['effects']['kernel']}")
print(f"dt = {r['dt']:.3e} s ({r['steps_per_contact']:.0f} steps per contact), "
      f"{r['steps_per_second']:.3g} steps/s while shaken at 2 Hz")
print(f"series (CSV) and summaries (JSON): {out}/")
PY
