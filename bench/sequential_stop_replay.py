"""What run.target_sigma would have changed in one finished f_c search: each run's measurement
cut where the engine's sequential stop would have ended it (a stopped run is the full run's
prefix, bit for bit, so its cycle means are the first cycles of the full run's), then f_c and
the exponents analysed as the daemon does (f_c from the search runs' T_gran, the exponents
from all runs), beside the search's own figures and the drive steps each target saves.

    sequential_stop_replay.py BUILD_DIR URL JOB_ID [--targets 0.05,0.02,0.01]

The refining batches are those the search chose from the full runs; a search run with the
target would have seen slightly different points and may have chosen other frequencies."""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy_study import converged_cycles, estimate, point  # noqa: E402


def get(url):
    with urllib.request.urlopen(url) as r:
        return json.load(r)


def analyse(granlab, points, search_freqs):
    tmp = tempfile.mkdtemp(prefix="seqstop_")

    def csv(name, pts):
        path = os.path.join(tmp, name)
        with open(path, "w") as f:
            f.write("f_Hz,T_gran,T_gran_err,E_kin,E_kin_err\n")
            for p in sorted(pts, key=lambda p: p["f"]):
                f.write(f"{p['f']!r},{p['t']!r},{p['t_err']!r},{p['e']!r},{p['e_err']!r}\n")
        return path

    fc = json.loads(subprocess.run(
        [granlab, "analyze", "fc", csv("fc.csv", [p for p in points if p["f"] in search_freqs]),
         "--json"], capture_output=True, text=True).stdout)
    out = {"fc": None}
    if not fc.get("determinable"):
        return out
    out["fc"] = (fc["fc"]["value"], fc["fc"]["sigma_total"])
    ex = json.loads(subprocess.run(
        [granlab, "analyze", "exponent", csv("all.csv", points), "--fc", repr(out["fc"][0]),
         "--fc-sigma", repr(out["fc"][1]), "--json"], capture_output=True, text=True).stdout)
    for name in ("E_kin", "T_gran"):
        e = ex.get("exponent", {}).get(name)
        if e and e.get("determinable"):
            out[name] = (e["exponent"]["value"], e["exponent"]["sigma"])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("url")
    ap.add_argument("job", type=int)
    ap.add_argument("--targets", default="0.05,0.02,0.01")
    a = ap.parse_args()
    granlab = os.path.join(a.build, "client", "granlab")
    runs = []
    for r in get(f"{a.url}/v1/jobs/{a.job}/runs")["runs"]:
        if r["state"] == "succeeded":
            runs.append(get(f"{a.url}/v1/runs/{r['id']}") | {"purpose": r["purpose"]})
    search = {r["frequency"] for r in runs if r["purpose"] == "search"}
    print("| target | runs cut short | measured cycles | drive steps | f_c (Hz) | λ(E_kin) | "
          "λ(T_gran) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for target in ["off"] + [float(t) for t in a.targets.split(",")]:
        pts, cut, cycles, steps = [], 0, 0, 0
        for r in runs:
            s = r["scene"]["run"]
            first, most = s["transient_cycles"], s["measured_cycles"]
            cyc = r["summary"]["cycles"]
            solid = r["summary"].get("solid_stop")
            n = most if target == "off" or solid else converged_cycles(cyc, target, first, most)
            per_cycle = r["summary"]["drive_steps"] / max(1, len([c for c in cyc
                                                                   if c["samples"] > 1]))
            if solid:  # its own stop: the recorded point
                pts.append(point(r["frequency"], (r["e_kin"]["value"], r["e_kin"]["sigma"]),
                                 (r["t_gran"]["value"], r["t_gran"]["sigma"])))
                steps += r["summary"]["drive_steps"]
                continue
            cut += n < most
            cycles += n
            steps += r["summary"]["drive_steps"] if n == most else per_cycle * (first + n)
            use = [c for c in cyc if first <= c["cycle"] < first + n]
            pts.append(point(r["frequency"], estimate([c["e_kin"] for c in use]),
                             estimate([c["t_gran"] for c in use])))
        res = analyse(granlab, pts, search)
        fmt = lambda v: f"{v[0]:.4f} ± {v[1]:.4f}" if v else "—"  # noqa: E731
        print(f"| {target} | {cut} of {len(runs)} | {cycles} | {steps:.3g} | {fmt(res['fc'])} | "
              f"{fmt(res.get('E_kin'))} | {fmt(res.get('T_gran'))} |")


if __name__ == "__main__":
    main()
