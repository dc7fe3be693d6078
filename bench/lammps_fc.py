"""f_c at A0 = 3 cm from an independent engine: LAMMPS on the anchor's deck (issue 20).

Runs ../shared/anchors/lammps/in.shake (one γ_n for every contact, from the mean pair, like
granlab's `contact.damping: "mean_pair"`; velocity Verlet at t_c/50; its own settled layer) at
the frequencies of bench/window_compare.py, averages the container-frame T_gran over whole
cycles after the transient, and reads f_c with `granlab analyze fc` — by the join rule, and
over the fixed windows bench/window_compare.py reports granlab's f_c over, so the two engines
compare over the same points.

Beside it, granlab-sim on the same model: LAMMPS's settled layer (converted), one γ_n from the
mean pair, Verlet at the same dt, the same cycles. One difference stays: the deck's tangential
damping is γ_t = 1000 γ_n, 20–40× the explicit stable bound, so a sticking contact's tangential
force flips sign every step up to the Coulomb cap; granlab caps γ_s at that bound (SPEC.md §4),
which it takes for any larger value.

    lammps_fc.py BUILD_DIR [--frequencies 1.0,1.3,1.45,1.6,2.0,2.5] [--jobs 2] [--cache FILE]
                 [--smoke]

Each run's cycle means are kept in the cache (default var/lammps-fc.json) under its settings,
so a rerun simulates only what is missing. Prints a markdown table.
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ANCHOR = os.path.join(HERE, "..", "..", "shared", "anchors", "lammps")
sys.path.insert(0, HERE)
from window_compare import analyze, write_csv  # noqa: E402


def params(kn, spc):
    out = subprocess.run([sys.executable, os.path.join(ANCHOR, "params.py"), str(kn), str(spc)],
                         capture_output=True, text=True, check=True).stdout.split()
    return out, float(out[out.index("dt") + 1])


def simulate(f, a):
    """Cycle means of T_gran and E_kin over the measured cycles of one LAMMPS run."""
    var, dt = params(a.kn, 50)
    per_sample = max(1, round(1.0 / (f * dt * a.samples_per_cycle)))
    work = tempfile.mkdtemp(prefix="lammps_fc_")
    subprocess.run(["cp", os.path.join(ANCHOR, "in.common"), work], check=True)
    data = os.path.join(ANCHOR, "settled_k1e4.data" if a.kn == 1e4 else "settled_k1e6.data")
    cycles = a.transient + a.measured
    subprocess.run(["lmp", "-in", os.path.join(ANCHOR, "in.shake"), *var, "-var", "datain", data,
                    "-var", "A", "0.03", "-var", "f", repr(f), "-var", "ncyc", str(cycles),
                    "-var", "nout", str(per_sample), "-var", "tsfile", "ts.dat",
                    "-var", "skin", "0.02e-3", "-var", "nevery", "10", "-var", "e2dgrp", "mobile",
                    "-log", "log", "-screen", "none"],
                   cwd=work, check=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    sums = {}
    with open(os.path.join(work, "ts.dat")) as ts:
        for line in ts:
            if line.startswith("#"):
                continue
            _, t, ekin, tgran = (float(x) for x in line.split()[:4])
            c = int(math.floor(t * f))
            if a.transient <= c < cycles:
                s = sums.setdefault(c, [0.0, 0.0, 0])
                s[0] += ekin
                s[1] += tgran
                s[2] += 1
    subprocess.run(["rm", "-rf", work], check=True)
    means = [(s[0] / s[2], s[1] / s[2]) for _, s in sorted(sums.items())]

    def estimate(values):
        m = sum(values) / len(values)
        sd = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1)) if len(values) > 1 else None
        return {"value": m, "sigma": sd / math.sqrt(len(values)) if sd is not None else None}

    return {"e_kin": estimate([e for e, _ in means]), "t_gran": estimate([t for _, t in means]),
            "cycles": len(means)}


def granlab_scene(f, a, dt, gamma_s):
    return {"drive": {"amplitude": 0.03, "frequency": f},
            "contact": {"kn": a.kn, "damping": "mean_pair"},
            "friction": {"gamma_s": gamma_s},
            "integrator": {"kind": "verlet", "dt": dt},
            "run": {"transient_cycles": a.transient, "measured_cycles": a.measured,
                    "samples_per_cycle": a.samples_per_cycle}}


def simulate_granlab(f, a, gamma_s):
    """granlab-sim from the deck's settled layer, the deck's model and dt: its cycle means."""
    var, dt = params(a.kn, 50)
    work = tempfile.mkdtemp(prefix="granlab_fc_")
    data = os.path.join(ANCHOR, "settled_k1e4.data" if a.kn == 1e4 else "settled_k1e6.data")
    state = os.path.join(work, "settled.csv")
    subprocess.run([sys.executable, os.path.join(HERE, "lammps_data_to_csv.py"), data, state],
                   check=True, capture_output=True)
    scene = os.path.join(work, "scene.json")
    with open(scene, "w") as out:
        json.dump(granlab_scene(f, a, dt, gamma_s), out)
    run = subprocess.run([os.path.join(a.build, "server", "granlab-sim"), scene,
                          "--initial-state", state, "--no-settle"],
                         capture_output=True, text=True, check=True)
    subprocess.run(["rm", "-rf", work], check=True)
    r = json.loads(run.stdout)
    return {k: r[k] for k in ("e_kin", "t_gran", "cpu_seconds", "steps")}


def sigma(fc):
    """The estimate's σ as the study reports f_c: fit ⊕ point selection, when given."""
    return fc.get("sigma_total") or fc["sigma"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--frequencies", default="1.0,1.3,1.45,1.6,2.0,2.5")
    ap.add_argument("--kn", type=float, default=1e4)
    ap.add_argument("--transient", type=int, default=2)
    ap.add_argument("--measured", type=int, default=3)
    ap.add_argument("--samples-per-cycle", type=int, default=100)
    ap.add_argument("--jobs", type=int, default=2, help="LAMMPS processes at once")
    ap.add_argument("--cache", default=os.path.join(HERE, "..", "var", "lammps-fc.json"))
    ap.add_argument("--smoke", action="store_true", help="one frequency, 1 + 1 cycles (~1 min)")
    ap.add_argument("--no-granlab", action="store_true", help="LAMMPS only")
    ap.add_argument("--json", help="also write the f_c of both engines here, for the study's "
                    "report (docs/reproduction/independent_engine.json)")
    a = ap.parse_args()
    if a.smoke:
        a.frequencies, a.transient, a.measured = "2.5", 1, 1
    freqs = [float(x) for x in a.frequencies.split(",")]
    cache = {}
    if os.path.exists(a.cache):
        with open(a.cache) as f:
            cache = json.load(f)
    key = lambda f: f"kn {a.kn:g}, {a.transient}+{a.measured} cycles, {a.samples_per_cycle}/cycle, f {f!r}"
    var, dt = params(a.kn, 50)
    engines = [("LAMMPS", "", lambda f: simulate(f, a))]
    if not a.no_granlab:
        version = subprocess.run([os.path.join(a.build, "client", "granlab"), "version"],
                                 capture_output=True, text=True, check=True).stdout.split("\n")[0]
        engines.append(("granlab", f"{version}, gamma_s max: ",
                        lambda f: simulate_granlab(f, a, "max")))

    def save():
        os.makedirs(os.path.dirname(os.path.abspath(a.cache)), exist_ok=True)
        with open(a.cache, "w") as out:
            json.dump(cache, out, indent=1)

    work = tempfile.mkdtemp()
    results = []
    for label, prefix, run in engines:
        todo = [f for f in freqs if prefix + key(f) not in cache]
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            for f, r in zip(todo, pool.map(run, todo)):
                cache[prefix + key(f)] = r
                save()
                print(f"  {label} {f:g} Hz: T_gran {r['t_gran']['value']:.4g}", file=sys.stderr)
        points = [(f, cache[prefix + key(f)]) for f in freqs]
        csv = os.path.join(work, f"{len(results)}.csv")
        write_csv(csv, points)
        results.append((label, points, csv))
    print(f"k_n = {a.kn:g} N/m, one γ_n from the mean pair, Verlet at dt = {dt:.4g} s (t_c/50), "
          f"{a.transient} + {a.measured} cycles, A0 = 3 cm, from the deck's settled layer\n")
    print("| f | " + " | ".join(f"{label}: T_gran (J)" for label, _, _ in results) + " |")
    print("|---:|" + "---|" * len(results))
    for k, f in enumerate(freqs):
        cells = []
        for _, points, _ in results:
            t = points[k][1]["t_gran"]
            cells.append(f"{t['value']:.4g}" + (f" ± {t['sigma']:.2g}" if t["sigma"] else ""))
        print(f"| {f:g} Hz | " + " | ".join(cells) + " |")
    print("\n| window | " + " | ".join(f"{label}: f_c (Hz)" for label, _, _ in results) +
          " | granlab − LAMMPS |")
    print("|---|" + "---:|" * len(results) + "---|")
    # The join rule, and the two windows bench/window_compare.py reports granlab's f_c over
    # (docs/VALIDATION.md): the same points for every engine.
    windows = []
    for name, window in (("join rule", None), ("fixed 1.6–2.5 Hz", (1.6, 2.5)),
                         ("fixed 1.45–2.5 Hz", (1.45, 2.5))):
        fcs = [analyze(a.build, csv, window) for _, _, csv in results]
        cells = []
        for fc, line in fcs:
            text = line if isinstance(line, str) else f"{line['from']:.4g}–{line['to']:.4g} Hz"
            cells.append(f"{fc['value']:.4f} ± {sigma(fc):.4f} ({text})" if fc else f"— ({text})")
        diffs = []
        for fc, _ in fcs[1:]:
            base = fcs[0][0]
            if fc and base:
                d = fc["value"] - base["value"]
                diffs.append(f"{d:+.4f} Hz ({d / math.hypot(sigma(fc), sigma(base)):+.1f}σ)")
            else:
                diffs.append("—")
        print(f"| {name} | " + " | ".join(cells) + " | " + "; ".join(diffs) + " |")
        if len(fcs) == 2:
            entry = {"name": name}
            for label, (fc, line) in zip(("lammps", "granlab"), fcs):
                entry[label] = ({"value": fc["value"], "sigma": sigma(fc),
                                 "window_hz": [line["from"], line["to"]]} if fc else
                                {"value": None, "sigma": None, "reason": line})
            if fcs[0][0] and fcs[1][0]:
                entry["difference"] = {"value": fcs[1][0]["value"] - fcs[0][0]["value"],
                                       "sigma": math.hypot(sigma(fcs[0][0]), sigma(fcs[1][0]))}
            windows.append(entry)
    print("\nσ: the fit's and the point selection's in quadrature, as the study reports f_c.")
    if a.json:
        out = {"command": "python3 bench/lammps_fc.py " + " ".join(sys.argv[1:]),
               "engine": "LAMMPS (Debian's lmp, ../shared/anchors/lammps/in.shake)",
               "settings": f"k_n = {a.kn:g} N/m, one γ_n from the mean pair, velocity Verlet at "
                           f"t_c/50, {a.transient} + {a.measured} cycles, A0 = 3 cm, f = "
                           f"{a.frequencies} Hz, both from LAMMPS's settled layer; granlab's γ_s "
                           "at its stable bound, the deck's γ_t = 1000 γ_n above it",
               "windows": windows}
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
            f.write("\n")

if __name__ == "__main__":
    main()
