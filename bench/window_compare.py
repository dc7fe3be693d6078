"""Two readings of the paper's damping, f_c compared over the same window (issue 20).

Runs the `ristow1997` layer at A0 = 3 cm with each damping model (per-pair e_n, the preset's;
one mean-pair gamma_n, the paper's literal eq. 1) at one fixed set of frequencies with
`granlab-sim`, then reads f_c from T_gran with `granlab analyze fc`: each series with its own
join-rule window, then both over each window and over their common part. T_gran is convex above
onset, so only f_c over the same window compare like with like.

    window_compare.py BUILD_DIR [--frequencies 1.0,1.3,1.45,1.6,2.0,2.5] [--cache FILE] [--smoke]

Every run's summary is kept in the cache (default var/window-compare.json) under its scene, so a
rerun simulates only what is missing. Prints a markdown table.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = ("per_pair", "mean_pair")


def scene(damping, f, a):
    s = {"preset": "ristow1997", "contact": {"kn": a.kn, "damping": damping},
         "integrator": {"kind": "verlet"}, "drive": {"amplitude": 0.03, "frequency": f},
         "run": {"transient_cycles": a.transient, "measured_cycles": a.measured}}
    if a.smoke:  # the plumbing only: a 60-grain layer
        s.update({"grains": {"count": 60}, "channel": {"length": 0.02016}})
    return s


def engine_version(build):
    out = subprocess.run([os.path.join(build, "client", "granlab"), "version"],
                         capture_output=True, text=True, check=True).stdout
    return re.search(r"engine (\d+)", out).group(1)


def simulate(build, s, cache):
    # Another engine version may give other numbers: its runs are not reused.
    key = f"engine {cache['engine']}: " + json.dumps(s, sort_keys=True)
    if key not in cache["runs"]:
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as t:
            json.dump(s, t)
        try:
            out = subprocess.run([os.path.join(build, "server", "granlab-sim"), t.name],
                                 capture_output=True, text=True, check=True).stdout
        finally:
            os.unlink(t.name)
        r = json.loads(out)
        cache["runs"][key] = {k: r[k] for k in ("e_kin", "t_gran", "cpu_seconds", "steps")}
        print(f"  {s['contact']['damping']} {s['drive']['frequency']} Hz: "
              f"{r['cpu_seconds']:.0f} s CPU", file=sys.stderr, flush=True)
    return cache["runs"][key]


def write_csv(path, points):
    """T_gran with its error bars when every run has one (3 or more measured cycles)."""
    sigma = all(r["t_gran"]["sigma"] is not None for _, r in points)
    with open(path, "w") as f:
        f.write("f_Hz,T_gran" + (",T_gran_err" if sigma else "") + "\n")
        for fr, r in points:
            t = r["t_gran"]
            f.write(f"{fr!r},{t['value']!r}" + (f",{t['sigma']!r}" if sigma else "") + "\n")


def analyze(build, csv, window=None):
    """(f_c as {value, sigma}, the window dict) or (None, the reason)."""
    cmd = [os.path.join(build, "client", "granlab"), "analyze", "fc", csv, "--json"]
    if window:
        cmd += ["--window", f"{window[0]!r}:{window[1]!r}"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode not in (0, 4):
        raise SystemExit(f"granlab analyze fc {csv}: exit {run.returncode}: {run.stderr.strip()}")
    out = json.loads(run.stdout)
    if "fc" not in out:
        return None, out.get("reason", "not determinable")
    return out["fc"], out["window"]


def line_text(w):
    return w if isinstance(w, str) else f"{w['from']:.4g}–{w['to']:.4g} Hz, {w['points']} points"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--frequencies", default="1.0,1.3,1.45,1.6,2.0,2.5")
    ap.add_argument("--kn", type=float, default=1e4)
    ap.add_argument("--transient", type=int, default=2)
    ap.add_argument("--measured", type=int, default=3)
    ap.add_argument("--cache", default=os.path.join(HERE, "..", "var", "window-compare.json"))
    ap.add_argument("--smoke", action="store_true", help="60 grains: the plumbing only (~1 min)")
    a = ap.parse_args()
    freqs = [float(x) for x in a.frequencies.split(",")]
    cache = {"runs": {}}
    if os.path.exists(a.cache):
        with open(a.cache) as f:
            cache = json.load(f)
    cache["engine"] = engine_version(a.build)
    os.makedirs(os.path.dirname(os.path.abspath(a.cache)), exist_ok=True)
    work = tempfile.mkdtemp()
    csvs, own = {}, {}
    for m in MODELS:
        pts = []
        for f in freqs:
            pts.append((f, simulate(a.build, scene(m, f, a), cache)))
            with open(a.cache, "w") as out:
                json.dump(cache, out, indent=1)
        csvs[m] = os.path.join(work, f"{m}.csv")
        write_csv(csvs[m], pts)
        fc, w = analyze(a.build, csvs[m])
        own[m] = (w["from"], w["to"]) if fc else None
        print(f"{m}: " + ", ".join(f"{f:g} Hz T_gran {r['t_gran']['value']:.3g}" for f, r in pts),
              file=sys.stderr)
    windows = [("each its own (join rule)", None)]
    for m in MODELS:
        if own[m]:
            windows.append((f"{m}'s window", own[m]))
    if own["per_pair"] and own["mean_pair"]:
        lo = max(own["per_pair"][0], own["mean_pair"][0])
        hi = min(own["per_pair"][1], own["mean_pair"][1])
        if lo < hi:
            windows.append(("common part", (lo, hi)))
    print(f"k_n = {a.kn:g} N/m, Verlet, {a.transient} + {a.measured} cycles, A0 = 3 cm, "
          f"f = {a.frequencies} Hz\n")
    print("| window | per_pair f_c (Hz) | its line | mean_pair f_c (Hz) | its line | difference |")
    print("|---|---:|---|---:|---|---:|")
    for name, w in windows:
        cells, values = [], []
        for m in MODELS:
            fc, line = analyze(a.build, csvs[m], w)
            cells += [f"{fc['value']:.4f} ± {fc['sigma']:.4f}" if fc else "—", line_text(line)]
            values.append(fc)
        diff = "—"
        if all(values):
            d = values[0]["value"] - values[1]["value"]
            s = (values[0]["sigma"] ** 2 + values[1]["sigma"] ** 2) ** 0.5
            diff = f"{d:+.4f} ({d / s:+.1f}σ)"
        print(f"| {name} | " + " | ".join(cells) + f" | {diff} |")
    mine = [r for k, r in cache["runs"].items() if k.startswith(f"engine {cache['engine']}: ")]
    cpu = sum(r["cpu_seconds"] for r in mine)
    print(f"\n{len(mine)} runs of engine {cache['engine']} in the cache, {cpu:.0f} s CPU in all.")


if __name__ == "__main__":
    main()
