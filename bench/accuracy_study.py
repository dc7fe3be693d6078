"""The accuracy-cost study (docs/ACCURACY.md): one knob at a time away from a base setting of
the paper's layer at A0 = 3 cm, each setting a sweep over one fixed frequency grid, every
setting analysed the same way (`granlab analyze fc` and `exponent` on its points), each
error taken against the most accurate value of that knob, beside the CPU time it took.

    accuracy_study.py BUILD_DIR [--db DIR] [--out DOCS_DIR] [--workers N] [--only KNOB=VALUE]
                               [--adaptive]

The runs live in a granlabd database (default ./var/accuracy-study): an interrupted study
resumes from the daemon's cache, and a finished one regenerates the page in a minute.
Writes DOCS_DIR/accuracy_study.json (every row) and DOCS_DIR/accuracy_presets.json (the
presets' figures, compiled into granlab); accuracy_report.py turns them into ACCURACY.md."""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "tests", "integration"))
from daemon_process import Daemon  # noqa: E402

A0 = 0.03
# The daemon's own first estimate (A0 w^2 = g tan Theta, sin Theta = d_w / (d + d_w) = 1/5).
F0 = math.sqrt(9.81 * math.tan(math.asin(0.2)) / A0) / (2 * math.pi)
GRID = [round(F0 * (0.8 + 1.2 * k / 7), 4) for k in range(8)]  # uniform, 0.8 to 2.0 x f0
# Three points further above onset (eps ~ 1.2, 1.7 and 2.1) for the exponent fits only, as
# an fc_search adds its exponent points: the grid alone spans less than the decade of eps a
# fit of lambda needs once sigma(f_c) is a few per cent (2 sigma/f_c is the lowest eps used).
EXPONENT_POINTS = [3.2, 3.9, 4.4]
MEASURED = 5  # cycles averaged by every submitted setting (the base runs 10, see below)

BASE = {"preset": "ristow1997", "contact": {"kn": 1e4},
        "integrator": {"kind": "verlet", "steps_per_contact": "auto"},
        "run": {"transient_cycles": 1, "measured_cycles": MEASURED}}


def patched(patch):
    """BASE with the patch's fields; a patch naming an accuracy preset is that preset over the
    scene preset, as the product applies it (`"accuracy": NAME` sets every knob it has)."""
    if "accuracy" in patch:
        return {"preset": BASE["preset"], "accuracy": patch["accuracy"]}
    s = json.loads(json.dumps(BASE))
    for k, v in patch.items():
        if k != "chain":  # how the runs start, not a scene field: Study.sweeps
            s.setdefault(k, {}).update(v)
    return s


# (knob, value shown, scene patch or None for a setting derived from the base runs, is
# the knob's most accurate value). The base itself appears in every knob it belongs to.
SUBMITTED = [
    ("k_n (N/m)", "1e3", {"contact": {"kn": 1e3}}, False),
    ("k_n (N/m)", "1e4", {}, False),
    ("k_n (N/m)", "1e5", {"contact": {"kn": 1e5}}, False),
    ("k_n (N/m)", "1e6", {"contact": {"kn": 1e6}}, True),  # the paper's springs
    ("dt", "t_c/10", {"integrator": {"steps_per_contact": 10}}, False),
    ("dt", "t_c/20", {"integrator": {"steps_per_contact": 20}}, False),
    ("dt", "t_c/25 (quick, standard)", {"integrator": {"steps_per_contact": 25}}, False),
    ("dt", "t_c/50 (auto)", {}, False),
    ("dt", "t_c/100", {"integrator": {"steps_per_contact": 100}}, True),
    ("integrator", "verlet", {}, False),
    ("integrator", "gear5", {"integrator": {"kind": "gear5"}}, True),
    # Warm starts: one chained sweep, each run from the end state of the one before it (the
    # grid and the exponent points in one chain, f falling or rising), with no transient cycle.
    # The reference is the base setting submitted as a sweep of its own (the patch changes
    # nothing), not the base runs' prefix: measured by the same engine as the warm rows.
    ("start", "settled layer, 1 + 5 cycles", {"run": {"transient_cycles": 1}}, True),
    ("start", "warm, f falling, 0 + 5 cycles",
     {"chain": "falling", "run": {"transient_cycles": 0}}, False),
    ("start", "warm, f rising, 0 + 5 cycles",
     {"chain": "rising", "run": {"transient_cycles": 0}}, False),
    ("solid runs", "run to the end", {}, True),
    ("solid runs", "stop when solid", {"run": {"stop_when_solid": True}}, False),
    ("preset", "quick", {"accuracy": "quick"}, False),
    ("preset", "standard", {"accuracy": "standard"}, False),
]
# From the base runs, measured over 10 cycles: prefixes, thinned samples, fewer points.
DERIVED = [("cycles averaged", c, c == 10) for c in (3, 5, 10)] + \
          [("samples per cycle", s, s == 100) for s in (100, 25, 10)] + \
          [("frequency points", p, p == 8) for p in (8, 6, 4)] + \
          [("sequential stop", t, t == "off") for t in ("off", 0.05, 0.02, 0.01)]
# The least number of measured cycles run.target_sigma judges (engine/convergence_watch.hpp).
MIN_CONVERGED_CYCLES = 3


def converged_cycles(cycles, target, first, most):
    """How many measured cycles a run with run.target_sigma = target averages: the first count
    from MIN_CONVERGED_CYCLES on whose E_kin and T_gran standard errors are both within the
    target, else `most` (the engine's rule; its stopped run is this run's prefix, bit for bit)."""
    for count in range(MIN_CONVERGED_CYCLES, most):
        cyc = [c for c in cycles if first <= c["cycle"] < first + count]
        rel = []
        for key in ("e_kin", "t_gran"):
            mean, sigma = estimate([c[key] for c in cyc])
            rel.append(sigma / abs(mean) if mean else math.inf)
        if all(x <= target for x in rel):  # a NaN sigma never stops, as in the engine
            return count
    return most


class Study:
    def __init__(self, build, daemon):
        self.granlab = os.path.join(build, "client", "granlab")
        self.d = daemon
        self.tmp = tempfile.mkdtemp(prefix="accuracy_study_")
        self.simulated = {}  # source run id -> its CPU seconds: what the whole study cost

    def sweep(self, scene, frequencies=None):
        status, job, _ = self.d.request("POST", "/v1/jobs", {
            "kind": "sweep", "scene": scene, "amplitudes": [A0],
            "frequencies": frequencies or GRID})
        assert status == 202, job
        return job["id"]

    def sweeps(self, scene, chain=None):
        """The grid and the exponent points: two jobs, one setting; or, for a chain ("falling"
        or "rising"), one chained sweep over both in that order of f."""
        if not chain:
            return (self.sweep(scene), self.sweep(scene, EXPONENT_POINTS))
        order = sorted(GRID + EXPONENT_POINTS, reverse=chain == "falling")
        status, job, _ = self.d.request("POST", "/v1/jobs", {
            "kind": "sweep", "scene": scene, "amplitudes": [A0], "frequencies": order,
            "chain": True})
        assert status == 202, job
        return (job["id"],)

    def runs(self, job_ids):
        out = []
        for job_id in job_ids:
            final = self.d.wait_job(job_id, timeout=24 * 3600)
            assert final["state"] == "succeeded", final
            out += self.runs_of(job_id)
        return out

    def runs_of(self, job_id):
        out = []
        for r in self.d.get(f"/v1/jobs/{job_id}/runs")["runs"]:
            run = self.d.get(f"/v1/runs/{r['id']}")
            # A rerun of the study is served from the cache: charge what the source cost.
            src = self.d.get(f"/v1/runs/{r['cached_from']}") if r["cached"] else run
            self.simulated[src["id"]] = src["cost"]["cpu_seconds"]
            out.append(run | {"cost": src["cost"]})
        return out

    def csv(self, name, points):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write("f_Hz,T_gran,T_gran_err,E_kin,E_kin_err\n")
            for p in sorted(points, key=lambda p: p["f"]):
                f.write(f"{p['f']!r},{p['t']!r},{p['t_err']!r},{p['e']!r},{p['e_err']!r}\n")
        return path

    # The analysis every setting gets: f_c from T_gran on the grid's points, then both
    # exponents on those and the exponent points.
    def analyse(self, points):
        grid = [p for p in points if p["f"] not in EXPONENT_POINTS]
        path = self.csv("points.csv", grid)
        fc = json.loads(subprocess.run([self.granlab, "analyze", "fc", path, "--json"],
                                       capture_output=True, text=True).stdout)
        out = {"fc": None, "fc_sigma": None, "lambda_e": None, "lambda_t": None,
               "points": len(grid)}
        if not fc.get("determinable"):
            out["why"] = fc.get("reason")
            return out
        out["fc"] = fc["fc"]["value"]
        out["fc_sigma"] = fc["fc"]["sigma_total"]
        path = self.csv("all_points.csv", points)
        ex = json.loads(subprocess.run(
            [self.granlab, "analyze", "exponent", path, "--fc", repr(out["fc"]),
             "--fc-sigma", repr(out["fc_sigma"]), "--json"], capture_output=True, text=True).stdout)
        for key, name in (("lambda_e", "E_kin"), ("lambda_t", "T_gran")):
            e = ex.get("exponent", {}).get(name)
            if e and e.get("determinable"):
                out[key] = {"value": e["exponent"]["value"], "sigma": e["exponent"]["sigma"]}
        return out


def estimate(values):
    """Mean and standard error of cycle means, as common/engine/cycle_averages.cpp does."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan")
    ss = sum((x - mean) ** 2 for x in values)
    sigma = math.sqrt(ss / (n - 1) / n)
    if n >= 4 and ss > 0:
        c1 = sum((values[i] - mean) * (values[i - 1] - mean) for i in range(1, n))
        rho = min(max(c1 / ss, 0.0), 0.95)
        sigma *= math.sqrt((1 + rho) / (1 - rho))
    return mean, sigma


def point(f, e, t):
    return {"f": f, "e": e[0], "e_err": e[1], "t": t[0], "t_err": t[1]}


def stored_points(runs):
    return [point(r["frequency"], (r["e_kin"]["value"], r["e_kin"]["sigma"]),
                  (r["t_gran"]["value"], r["t_gran"]["sigma"])) for r in runs]


def cost(runs, fraction=None):
    cpu = sum(r["cost"]["cpu_seconds"] * (fraction(r) if fraction else 1.0) for r in runs)
    return {"cpu_seconds": cpu, "runs": len(runs),
            "steps": sum(r["cost"]["steps"] * (fraction(r) if fraction else 1.0) for r in runs)}


def derived_rows(study, base_runs):
    rows = []
    first = 1  # the transient cycle
    for knob, value, best in DERIVED:
        runs, pts, frac = base_runs, [], None
        if knob == "cycles averaged":
            for r in runs:
                cyc = [c for c in r["summary"]["cycles"] if first <= c["cycle"] < first + value]
                pts.append(point(r["frequency"], estimate([c["e_kin"] for c in cyc]),
                                 estimate([c["t_gran"] for c in cyc])))

            # The same runs stopped after 1 + value cycles: the settling, and that share of the drive.
            def frac(r, c=value):
                s = r["summary"]
                return (s["settle_steps"] + s["drive_steps"] * (first + c) / (first + 10)) / s["steps"]
        elif knob == "samples per cycle":
            every = 100 // value
            for r in runs:
                cols = study.d.get(f"/v1/runs/{r['id']}/series?quantity=cycle,e_kin,t_gran"
                                   f"&every={every}")["columns"]
                per = {}
                for c, e, t in zip(cols["cycle"], cols["e_kin"], cols["t_gran"]):
                    if first <= c < first + 10:
                        per.setdefault(c, []).append((e, t))
                means = [(sum(x[0] for x in v) / len(v), sum(x[1] for x in v) / len(v))
                         for _, v in sorted(per.items())]
                pts.append(point(r["frequency"], estimate([m[0] for m in means]),
                                 estimate([m[1] for m in means])))
        elif knob == "sequential stop":  # at most the base setting's MEASURED cycles
            used = {}
            for r in runs:
                n = MEASURED if value == "off" else converged_cycles(
                    r["summary"]["cycles"], value, first, MEASURED)
                used[r["id"]] = n
                cyc = [c for c in r["summary"]["cycles"] if first <= c["cycle"] < first + n]
                pts.append(point(r["frequency"], estimate([c["e_kin"] for c in cyc]),
                                 estimate([c["t_gran"] for c in cyc])))

            def frac(r, used=used):
                s = r["summary"]
                return (s["settle_steps"] + s["drive_steps"] * (first + used[r["id"]]) /
                        (first + 10)) / s["steps"]
        else:  # frequency points: every other one (4), or without the two highest (6)
            keep = EXPONENT_POINTS + (GRID if value == 8 else (GRID[:6] if value == 6 else GRID[0::2]))
            runs = [r for r in base_runs if r["frequency"] in keep]
            pts = stored_points(runs)
        rows.append({"knob": knob, "value": str(value), "best": best, "derived": True,
                     **study.analyse(pts), "cost": cost(runs, frac),
                     **e_kin_at(pts)})
    return rows


def print_derived(rows):
    print("| knob | value | f_c (Hz) | λ(E_kin) | λ(T_gran) | CPU (s) |")
    print("|---|---|---:|---:|---:|---:|")
    for r in rows:
        lam = [f"{r[k]['value']:.3f} ± {r[k]['sigma']:.3f}" if r.get(k) else "—"
               for k in ("lambda_e", "lambda_t")]
        fc = f"{r['fc']:.4f} ± {r['fc_sigma']:.4f}" if r.get("fc") else "—"
        print(f"| {r['knob']} | {r['value']} | {fc} | {lam[0]} | {lam[1]} | "
              f"{r['cost']['cpu_seconds']:.0f} |")


def e_kin_at(pts, f=GRID[5]):
    """E_kin at one fixed frequency of the grid (epsilon ~ 0.5 above the base's f_c)."""
    for p in pts:
        if p["f"] == f:
            return {"e_kin_fixed": p["e"], "e_kin_fixed_sigma": p["e_err"]}
    return {"e_kin_fixed": None, "e_kin_fixed_sigma": None}


def submitted_row(study, knob, value, best, job):
    runs = study.runs(job)
    stops = sum(1 for r in runs if r["summary"].get("solid_stop"))
    pts = stored_points(runs)
    row = {"knob": knob, "value": value, "best": best, "derived": False, "job": job,
           "solid_stops": stops, **study.analyse(pts), "cost": cost(runs), **e_kin_at(pts),
           "measured": time.strftime("%Y-%m-%d")}
    print(f"{knob} = {value}: f_c {row['fc']} ± {row['fc_sigma']}, "
          f"CPU {row['cost']['cpu_seconds']:.0f} s", flush=True)
    return row


def chosen_settings(only):
    """The SUBMITTED settings named by --only KNOB=VALUE, or SystemExit naming the bad one."""
    names = {f"{knob}={value}": (knob, value, p, best) for knob, value, p, best in SUBMITTED}
    bad = [o for o in only if o not in names]
    if bad:
        raise SystemExit(f"--only {bad[0]!r}: not a submitted setting; allowed: " +
                         ", ".join(repr(n) for n in names))
    return [names[o] for o in only]


def base_row(st):
    """The stored study's base setting at 1 + 5 cycles, or SystemExit saying it is missing."""
    row = next((r for r in st["rows"] if r["knob"] == "cycles averaged" and r["value"] == "5"),
               None)
    if row is None or not row.get("fc"):
        raise SystemExit("the stored study has no base row with an f_c ('cycles averaged' = 5): "
                         "run the whole study first")
    return row


def remeasure(study, out_dir, only):
    """Runs only the chosen settings and puts their rows into the existing study in place of
    the old ones (a new value in its place in SUBMITTED); the rest stays as measured."""
    path = os.path.join(out_dir, "accuracy_study.json")
    with open(path) as f:
        st = json.load(f)
    chosen = chosen_settings(only)
    jobs = [(knob, value, best, study.sweeps(patched(p), p.get("chain")) if p else None)
            for knob, value, p, best in chosen]
    base5 = base_row(st) if any(job is None for *_, job in jobs) else None
    for knob, value, best, job in jobs:
        # A base-setting row is the base runs' 1 + 5 cycles, as in a whole study.
        row = (base5 | {"knob": knob, "value": value, "best": best} if job is None
               else submitted_row(study, knob, value, best, job))
        st["rows"] = [r for r in st["rows"] if (r["knob"], r["value"]) != (knob, value)] + [row]
        if job is not None:  # the latest measurement of a setting replaces an earlier one
            st["remeasured"] = [m for m in st.get("remeasured", [])
                                if (m["knob"], m["value"]) != (knob, value)] + [
                {"knob": knob, "value": value, "date": row["measured"],
                 "cpu_seconds": row["cost"]["cpu_seconds"]}]
    # The order a whole study writes: the derived rows, then the submitted ones as listed.
    order = [(k, str(v)) for k, v, _ in DERIVED] + [(k, v) for k, v, _, _ in SUBMITTED]
    st["rows"].sort(key=lambda r: order.index((r["knob"], r["value"]))
                    if (r["knob"], r["value"]) in order else len(order))
    with open(path, "w") as f:
        json.dump(st, f, indent=1)
    print("wrote", path)


def submit_search(study, tolerance):
    status, job, _ = study.d.request("POST", "/v1/jobs", {
        "kind": "fc_search", "amplitude": A0, "tolerance": tolerance,
        "exponent_points": len(EXPONENT_POINTS),  # as many as the grid gets
        "scene": patched({})})  # as the base setting's uniform grid
    assert status == 202, job
    return job["id"]


def adaptive_row(study, tolerance, job_id=None):
    job_id = job_id or submit_search(study, tolerance)
    final = study.d.wait_job(job_id, timeout=24 * 3600)
    runs = study.runs_of(job_id)
    res = study.d.get(f"/v1/jobs/{job_id}/result") if final["state"] == "succeeded" else {}
    fc = (res.get("amplitudes") or [{}])[0].get("fc")
    search = [r for r in runs if r["purpose"] == "search"]
    return {"state": final["state"], "tolerance": tolerance, "runs": len(runs),
            "cached_runs": sum(1 for r in runs if r["cached"]),
            "search_runs": len(search), "frequencies": sorted(r["frequency"] for r in runs),
            "fc": fc and fc["value"], "fc_sigma": fc and fc["sigma"],
            "cpu_seconds": sum(r["cost"]["cpu_seconds"] for r in runs),
            "search_points": stored_points(search), "measured": time.strftime("%Y-%m-%d")}


def fit_fc(study, points, window=None):
    """`granlab analyze fc` on these points: f_c, its total sigma and the line's window."""
    args = [study.granlab, "analyze", "fc", study.csv("fit.csv", points), "--json"]
    if window:  # its ends widened by 1e-4: the grid's frequencies are rounded to 4 digits
        args += ["--window", f"{window[0] * (1 - 1e-4)!r}:{window[1] * (1 + 1e-4)!r}"]
    fc = json.loads(subprocess.run(args, capture_output=True, text=True).stdout)
    if not fc.get("determinable"):
        return {"fc": None, "why": fc.get("reason")}
    w = fc["window"]
    return {"fc": fc["fc"]["value"], "fc_sigma": fc["fc"]["sigma_total"],
            "window": [w["from"], w["to"]], "points": w["points"]}


def compare_adaptive(study, out_dir):
    """The grid of the base setting and today's fc_search, side by side through one daemon, at
    the grid's own sigma; then each one's points over the other's window, since which points
    the line is fitted to moves f_c. The grid is run again (1 + 5 cycles: the base runs'
    prefix, so its f_c must be the stored one to the last digit: a check of the engine's bits
    since the study). Replaces the study's "adaptive" entry; the other rows stay."""
    path = os.path.join(out_dir, "accuracy_study.json")
    with open(path) as f:
        st = json.load(f)
    base5 = base_row(st)
    tolerance = max(round(base5["fc_sigma"] / base5["fc"], 4), 0.002)
    grid_job = study.sweeps(patched({}))
    search_job = submit_search(study, tolerance)
    grid_runs = study.runs(grid_job)
    grid_pts = [p for p in stored_points(grid_runs) if p["f"] not in EXPONENT_POINTS]
    grid = fit_fc(study, grid_pts) | cost(grid_runs)
    ad = adaptive_row(study, tolerance, search_job)
    search = fit_fc(study, ad["search_points"])
    ad["grid_rerun"] = grid | {"study_fc": base5["fc"], "study_fc_sigma": base5["fc_sigma"],
                               "study_cpu": base5["cost"]["cpu_seconds"],
                               "cached_runs": sum(1 for r in grid_runs if r["cached"])}
    ad["search_fit"] = search
    if grid["fc"] and search["fc"]:
        ad["grid_over_search_window"] = fit_fc(study, grid_pts, search["window"])
        ad["search_over_grid_window"] = fit_fc(study, ad["search_points"], grid["window"])
    old = st.get("adaptive")
    if old and "grid_rerun" not in old:  # a whole study's row: kept to be compared with
        st.setdefault("adaptive_history", []).append(old)
    st["adaptive"] = ad
    with open(path, "w") as f:
        json.dump(st, f, indent=1)
    print(json.dumps({k: v for k, v in ad.items() if k != "search_points"}, indent=1))
    print("wrote", path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--db", default=os.path.join(here, "..", "var", "accuracy-study"))
    ap.add_argument("--out", default=os.path.join(here, "..", "docs"))
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument("--port", type=int, help="use the granlabd already listening on this port")
    ap.add_argument("--derived-only", action="store_true",
                    help="the base runs and the settings derived from them only, as a table on "
                         "standard output (no files written)")
    ap.add_argument("--only", action="append", metavar="KNOB=VALUE",
                    help="simulate only this submitted setting (repeatable; e.g. "
                         "'preset=standard') and put its row into OUT/accuracy_study.json in "
                         "place of the old one; the other rows stay as they were measured")
    ap.add_argument("--adaptive", action="store_true",
                    help="run only the grid of the base setting and the adaptive fc_search "
                         "side by side, and put the comparison into OUT/accuracy_study.json in "
                         "place of the old one (~500 CPU-s)")
    ap.add_argument("--smoke", action="store_true",
                    help="the plumbing only: 60 grains, 3 frequencies, 6 settings (~3 min)")
    a = ap.parse_args()
    if a.only and a.adaptive:
        raise SystemExit("--only and --adaptive: one at a time (each rewrites the study file)")
    if a.smoke:
        global GRID, SUBMITTED
        GRID = GRID[1::3]
        SUBMITTED = [x for x in SUBMITTED if x[0] == "start" or
                     (x[0], x[1]) in {("k_n (N/m)", "1e3"), ("k_n (N/m)", "1e4"),
                                      ("integrator", "gear5")}]
        BASE.update({"grains": {"count": 60}, "channel": {"length": 0.02016}})
    if a.only:  # before a daemon starts: a typo costs nothing
        chosen_settings(a.only)
    if (a.only or a.adaptive) and not os.path.exists(os.path.join(a.out, "accuracy_study.json")):
        raise SystemExit(f"--only and --adaptive need a study to update: no "
                         f"accuracy_study.json in {a.out}")
    os.makedirs(a.db, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    d = Daemon(a.build, workdir=a.db, workers=a.workers, lifetime=24 * 3600)
    if a.port:
        d.port = a.port
    else:
        d.start()
    study = Study(a.build, d)
    if a.adaptive:
        try:
            compare_adaptive(study, a.out)
        finally:
            if not a.port:
                d.stop()
        return
    if a.only:
        try:
            remeasure(study, a.out, a.only)
        finally:
            if not a.port:
                d.stop()
        return
    try:
        base_job = study.sweeps(patched({"run": {"measured_cycles": 10}}))
        # The base setting itself (patch {}) is the base runs' first 1 + 5 cycles.
        jobs = [] if a.derived_only else [
            (knob, value, best, study.sweeps(patched(p), p.get("chain")) if p else None)
            for knob, value, p, best in SUBMITTED]
        base_runs = study.runs(base_job)
        rows = derived_rows(study, base_runs)
        if a.derived_only:
            print_derived(rows)
            return
        base5 = next(r for r in rows if r["knob"] == "cycles averaged" and r["value"] == "5")
        print(f"base done after {time.time() - t0:.0f} s", flush=True)
        for knob, value, best, job in jobs:
            if job is None:
                rows.append(base5 | {"knob": knob, "value": value, "best": best})
                continue
            rows.append(submitted_row(study, knob, value, best, job))
        # Against the uniform 8-point grid at the same 1 + 5 cycles (the base setting).
        tolerance = round(base5["fc_sigma"] / base5["fc"], 4) if base5["fc"] else 0.02
        adaptive = adaptive_row(study, max(tolerance, 0.002))
        print(f"adaptive: {adaptive}", flush=True)
    finally:
        if not a.port:
            d.stop()
    out = {"date": time.strftime("%Y-%m-%d"), "amplitude": A0, "grid": GRID,
           "exponent_points": EXPONENT_POINTS,
           "fixed_frequency": e_kin_at.__defaults__[0],
           "measured_cycles": MEASURED, "base": BASE, "rows": rows, "adaptive": adaptive,
           "study_cpu_seconds": sum(study.simulated.values()),
           "study_runs": len(study.simulated), "workers": a.workers}
    with open(os.path.join(a.out, "accuracy_study.json"), "w") as f:
        json.dump(out, f, indent=1)
    print("wrote", os.path.join(a.out, "accuracy_study.json"))


if __name__ == "__main__":
    main()
