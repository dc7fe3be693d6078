"""Turns the accuracy study (accuracy_study.py's JSON) into docs/ACCURACY.md, the Pareto plot
docs/accuracy_pareto.png (gnuplot) and common/scene/accuracy_figures.json, the presets'
figures that granlab and granlabd compile in.

    accuracy_report.py STUDY_JSON [--docs DIR] [--figures FILE]"""
import argparse
import json
import math
import os
import subprocess
import tempfile

here = os.path.dirname(os.path.abspath(__file__))


def rel(a, b):
    return None if a is None or b is None else (a - b) / b


def diff(a, b):
    return None if a is None or b is None else a["value"] - b["value"]


def relative_sigma(est):
    return "—" if not est.get("fc") else f"{100 * est['fc_sigma'] / est['fc']:.2f} %"


def window_text(est):
    if not est.get("fc"):
        return "—"
    lo, hi = est["window"]
    return f"{lo:.3f}–{hi:.3f} ({est['points']})"


def adaptive_side_by_side(w, st, ad):
    """The grid and today's fc_search run side by side (accuracy_study.py --adaptive)."""
    g, a = ad["grid_rerun"], ad["search_fit"]
    n_ex, n_grid = len(st.get("exponent_points", [])), len(st["grid"])
    n_exp_runs = ad["runs"] - ad["search_runs"]
    w("## Adaptive search against a uniform grid\n")
    served = ("" if not (g.get("cached_runs") or ad.get("cached_runs")) else
              f" ({g.get('cached_runs', 0)} of the grid's and {ad.get('cached_runs', 0)} of the "
              "search's runs served from the store: their CPU is that of the runs they copy)")
    w(f"Measured side by side through one granlabd on {ad['measured']} "
      f"(`python3 bench/accuracy_study.py BUILD --adaptive`){served}: the base setting's "
      f"uniform grid ({n_grid} points from 0.8 to 2.0 f0, and the {n_ex} exponent points) and an "
      f"`fc_search` given the grid's own σ(f_c)/f_c as its tolerance "
      f"({100 * ad['tolerance']:.2f} %) and asked for {n_ex} exponent points. Runs are counted "
      f"with the exponent points; f_c is fitted to the grid's {n_grid} points and to the "
      "search's search points, by the join rule.\n")
    w("| way | runs | f_c (Hz) | σ(f_c)/f_c | line over (Hz, points) | CPU (s) |")
    w("|---|---:|---:|---:|---|---:|")
    w(f"| uniform grid, {n_grid} points (the base setting) | {n_grid} + {n_ex} | "
      f"{fmt(g.get('fc'), '.4f')} | "
      f"{relative_sigma(g)} | {window_text(g)} | {g['cpu_seconds']:.0f} |")
    w(f"| adaptive `fc_search` | {ad['search_runs']} + {n_exp_runs} | "
      f"{fmt(a.get('fc'), '.4f')} | {relative_sigma(a)} | {window_text(a)} | {ad['cpu_seconds']:.0f} |\n")
    if not (g.get("fc") and a.get("fc")):
        return
    dz = (a["fc"] - g["fc"]) / math.hypot(a["fc_sigma"], g["fc_sigma"])
    skipped = ("" if n_exp_runs >= n_ex else
               f" (it ran {n_exp_runs} of its {n_ex} exponent points: the planner leaves out one "
               "within 3 % of a frequency already measured)")
    w(f"The search took {ad['runs']} runs against the grid's {g['runs']}{skipped} and "
      f"{ad['cpu_seconds'] / g['cpu_seconds']:.2f}× its CPU, for σ(f_c)/f_c {relative_sigma(a)} against "
      f"{relative_sigma(g)}. Its f_c differs from the grid's by {100 * (a['fc'] / g['fc'] - 1):+.2f} % "
      f"({dz:+.1f}σ of the difference).\n")
    gs, sg = ad.get("grid_over_search_window", {}), ad.get("search_over_grid_window", {})
    if gs.get("fc") and sg.get("fc"):
        w("Over each other's window (`granlab analyze fc --window`), which separates the points "
          "from the choice of the line's range:\n")
        w("| points | over the grid's window | over the search's window |")
        w("|---|---:|---:|")
        w(f"| the grid's | {fmt(g['fc'], '.4f')} ± {fmt(g['fc_sigma'], '.4f')} ({g['points']}) | "
          f"{fmt(gs['fc'], '.4f')} ± {fmt(gs['fc_sigma'], '.4f')} ({gs['points']}) |")
        w(f"| the search's | {fmt(sg['fc'], '.4f')} ± {fmt(sg['fc_sigma'], '.4f')} "
          f"({sg['points']}) | {fmt(a['fc'], '.4f')} ± {fmt(a['fc_sigma'], '.4f')} "
          f"({a['points']}) |\n")
        w(f"Over the same window the two differ by {100 * (sg['fc'] / g['fc'] - 1):+.2f} % (the "
          f"grid's window) and {100 * (a['fc'] / gs['fc'] - 1):+.2f} % (the search's); the same "
          f"points over the two windows move f_c by {100 * (gs['fc'] / g['fc'] - 1):+.2f} % (the "
          f"grid's) and {100 * (a['fc'] / sg['fc'] - 1):+.2f} % (the search's). Each σ includes "
          "the selection term (the f_c of the line without its lowest or highest point).\n")
        if sg["window"] == a["window"] and sg["points"] == a["points"]:
            w(f"The grid's window ({g['window'][0]:.3f}–{g['window'][1]:.3f} Hz) holds no "
              "search point that the search's own "
              f"line leaves out, so the search's points give the same fit over both.\n")
    same = g.get("fc") is not None and g["fc"] == g.get("study_fc")
    w(f"The grid run again here gives f_c = {fmt(g['fc'], '.6f')} Hz; the study's base runs "
      f"(measured {st['date']}, their first 5 cycles) gave {fmt(g['study_fc'], '.6f')} Hz: "
      + ("the same number to the last bit, so the engine's results for this layer have not "
         "changed since." if same else
         f"they differ by {100 * (g['fc'] / g['study_fc'] - 1):+.4f} %: the engine's results "
         "for this layer have changed since.") + "\n")
    for old in st.get("adaptive_history", []):
        if old.get("fc") and g.get("study_fc"):
            w(f"Before: the search of {old.get('measured', st['date'])} (the planner and the "
              f"engine of that day; given {100 * old['tolerance']:.2f} %) took {old['runs']} "
              f"runs and {old['cpu_seconds']:.0f} s CPU (the grid {g['study_cpu']:.0f} s on the "
              f"same engine) and found f_c = {old['fc']:.4f} ± {old['fc_sigma']:.4f} Hz, "
              f"{100 * (old['fc'] / g['study_fc'] - 1):+.2f} % from the grid's.\n")


def adaptive_against_study(w, st, ad, base5):
    """The adaptive row of a whole study run (the grid taken from the study's base runs)."""
    w("## Adaptive search against a uniform grid\n")
    w("Runs are counted with the exponent points (the grid's three, the search's own).\n")
    w("| way | runs | f_c (Hz) | σ(f_c)/f_c | CPU (s) |")
    w("|---|---:|---:|---:|---:|")
    n_ex = len(st.get("exponent_points", []))
    w(f"| uniform grid, 8 points (the base setting) | 8 + {n_ex} | {fmt(base5['fc'], '.4f')} | "
      f"{relative_sigma(base5)} | {base5['cost']['cpu_seconds']:.0f} |")
    w(f"| adaptive `fc_search`, tolerance {100 * ad['tolerance']:.2f} % (the grid's own σ) | "
      f"{ad['runs']} | {fmt(ad.get('fc'), '.4f')} | {relative_sigma(ad)} | {ad['cpu_seconds']:.0f} |\n")
    if ad.get("fc") and base5["fc"]:
        dz = (ad["fc"] - base5["fc"]) / math.hypot(ad["fc_sigma"], base5["fc_sigma"])
        w(f"The two f_c differ by {100 * (ad['fc'] / base5['fc'] - 1):+.2f} % ({dz:+.1f} σ of "
          "the difference): the linear extrapolation of T_gran depends on which frequencies "
          "above onset it is fitted to; compare f_c only between searches over the same "
          "frequencies or windows.\n")


def fmt(x, spec=".2f", none="—"):
    return none if x is None else format(x, spec)


def pct(x, none="—"):
    return none if x is None else f"{100 * x:+.2f} %"


def errors(row, ref):
    """The row's errors against the reference row, and the σ of the f_c difference."""
    out = {"fc_err": rel(row["fc"], ref["fc"]),
           "lambda_e_err": diff(row["lambda_e"], ref["lambda_e"]),
           "lambda_t_err": diff(row["lambda_t"], ref["lambda_t"]),
           "e_kin_err": rel(row["e_kin_fixed"], ref["e_kin_fixed"])}
    if row["fc"] and ref["fc"]:
        # Both from the same seed and mostly the same physics: the quadrature sum is an upper
        # bound on the σ of the difference, not an estimate of it.
        out["fc_err_sigma"] = math.hypot(row["fc_sigma"], ref["fc_sigma"]) / ref["fc"]
    return out


def lambda_z(r, key):
    """|Delta lambda| in units of the two results' sigma added in quadrature."""
    a, b = r.get(key.replace("_err", "")), r["_ref"].get(key.replace("_err", ""))
    if r.get(key) is None or not a or not b:
        return None
    return abs(r[key]) / math.hypot(a["sigma"], b["sigma"])


def verdict(r):
    name = f"{r['knob']} = {r['value']}"
    saved = f"{r['cost_ratio']:.2f}× the reference's CPU"
    if r.get("fc_err") is None:
        return f"{name}: f_c not determinable ({r.get('why', '')}), at {saved} — unusable."
    z = abs(r["fc_err"]) / r["fc_err_sigma"] if r.get("fc_err_sigma") else math.inf
    zs = [("f_c", z)] + [(q, lambda_z(r, k)) for q, k in (("λ(E_kin)", "lambda_e_err"),
                                                         ("λ(T_gran)", "lambda_t_err"))]
    worst_name, worst = max(((n, v) for n, v in zs if v is not None), key=lambda x: x[1])
    lam = ", ".join(f"Δλ({q}) {r[k]:+.3f} ({lambda_z(r, k):.1f}σ)"
                    for q, k in (("E_kin", "lambda_e_err"), ("T_gran", "lambda_t_err"))
                    if lambda_z(r, k) is not None)
    tag = ("free within the error bars" if worst <= 1 else
           f"a 1–2σ shift of {worst_name}: usable with care" if worst <= 2 else
           f"changes {worst_name} by {worst:.1f}σ: avoid for results")
    extra = f"; {r['solid_stops']} of {r['cost']['runs']} runs ended early as solid" if r.get("solid_stops") else ""
    return (f"{name}: {saved}, Δf_c {100 * r['fc_err']:+.2f} % ({z:.1f}σ), {lam}{extra} — {tag}.")


def plotted_cpu(r, base_cpu):
    """CPU on the study's scale: a row re-measured beside its own reference (another day's
    engine) at its CPU ratio times the study's base setting, else its own CPU."""
    ref = r.get("_ref")
    if ref is not None and r.get("measured") and r.get("measured") == ref.get("measured"):
        return r["cost_ratio"] * base_cpu
    return r["cost"]["cpu_seconds"]


def pareto_plot(rows, path):
    # The dashed line: the median sigma of the differences, below which a shift is not seen.
    sig = sorted(r["fc_err_sigma"] for r in rows if r.get("fc_err_sigma"))
    resolution = sig[len(sig) // 2] if sig else 0.01
    base_cpu = next(r for r in rows if r["knob"] == "cycles averaged"
                    and r["value"] == "5")["cost"]["cpu_seconds"]
    data = tempfile.NamedTemporaryFile("w", suffix=".dat", delete=False)
    for r in rows:
        if r.get("fc_err") is None or r is r.get("_ref"):
            continue
        y = max(abs(r["fc_err"]), 1e-4)
        label = f"{r['knob'].split(' (')[0]} {r['value']}".replace('"', "")
        data.write(f"{plotted_cpu(r, base_cpu):.6g} {y:.6g} \"{label}\"\n")
    data.close()
    script = f"""
set terminal pngcairo size 1000,650 font ",10"
set output "{path}"
set logscale xy
set xlabel "CPU seconds for one amplitude's sweep (8 + 3 frequencies)"
set xrange [50:4000]
set yrange [5e-5:0.1]
set ylabel "|f_c error| relative to the knob's most accurate value (floor 1e-4)"
set grid
set key off
set label "median σ of the differences" at 60,{resolution * 1.15} font ",8" tc rgb "gray"
plot "{data.name}" using 1:2 with points pt 7 ps 1.3, \\
     "" using 1:2:3 with labels offset 1,0.6 left font ",8", \\
     {resolution} with lines dt 2 lc rgb "gray"
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)
    os.unlink(data.name)


def transients(w, docs):
    """Which presets' points near f_c are transients: the study's slow chains measured how long
    the layer takes to settle after a step in f (docs/reproduction/results.json)."""
    for name, path, report in (
            ("quick", os.path.join(docs, "reproduction", "results.json"), "docs/REPRODUCTION.md"),
            ("stiff", os.path.join(docs, "reproduction", "stiff", "reproduction", "results.json"),
             "docs/reproduction/stiff/REPRODUCTION.md")):
        if not os.path.exists(path):
            continue
        slow = json.load(open(path)).get("hysteresis_slow") or {}
        if not slow.get("computed"):
            continue
        steps = [r for r in slow["relaxation"] if r.get("determined", True)]
        slower = slow["slower_than_preset"]
        w(f"\n### Transients near f_c ({name} preset)\n")
        by_eps = {}
        for r in steps:
            by_eps.setdefault(round(r["epsilon"], 3), []).append(r)
        cells = []
        for eps in sorted(by_eps):
            rs = by_eps[eps]
            cyc = sorted(r["cycles"] for r in rs)
            lower = any(not r["steady"] for r in rs)
            cells.append(f"ε = {eps:+.2f}: {cyc[len(cyc) // 2]}{'+' if lower else ''} cycles "
                         f"(median of {len(rs)})")
        w(f"After a step in f the layer took this long to settle (the study's slow chains at "
          f"3 cm, `{report}`; cycles until T_gran's 4-cycle means stay within 3σ of "
          f"its last 12 cycles; a frozen step: the cycle it went solid): " + "; ".join(cells) +
          ".")
        if slower.get("epsilon_range"):
            lo, hi = slower["epsilon_range"]
            w(f"A run of the preset lasts {slower['preset_cycles']} cycles, so its points at "
              f"ε = {lo:+.2f} to {hi:+.2f} (of the range the chains cover, −0.10 to +0.10) are "
              f"transients, not steady states: {len(slower['search_points'])} "
              f"{'point' if len(slower['search_points']) == 1 else 'points'} of the 3 cm "
              f"search {'lies' if len(slower['search_points']) == 1 else 'lie'} there. They are what the f_c fit's lowest points, the exponent fits' "
              "smallest ε and the early stop of solid runs rest on; longer runs there are the "
              "remedy, at the cost the table above gives for more cycles.")
        else:
            w(f"Every step settled within one run of the preset ({slower['preset_cycles']} "
              "cycles): its points there are steady states.")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("--docs", default=os.path.join(here, "..", "docs"))
    ap.add_argument("--figures", default=os.path.join(here, "..", "common", "scene",
                                                      "accuracy_figures.json"))
    a = ap.parse_args()
    st = json.load(open(a.study))
    rows = st["rows"]
    knobs = []
    for r in rows:
        if r["knob"] not in knobs:
            knobs.append(r["knob"])
    for k in knobs:
        ref = next((r for r in rows if r["knob"] == k and r["best"]), None) if k != "preset" else None
        for r in rows:
            if r["knob"] == k and ref is not None:
                r.update(errors(r, ref))
                r["_ref"] = ref
                r["cost_ratio"] = r["cost"]["cpu_seconds"] / ref["cost"]["cpu_seconds"]
    # The presets against the stiffest springs measured (the k_n knob's reference).
    stiff = next((r for r in rows if r["knob"].startswith("k_n") and r["best"]), None)
    for r in rows:
        if r["knob"] == "preset" and stiff:
            r.update(errors(r, stiff))
            r["_ref"] = stiff
            r["cost_ratio"] = r["cost"]["cpu_seconds"] / stiff["cost"]["cpu_seconds"]

    md = []
    w = md.append
    w("# What accuracy costs in time\n")
    w(f"Generated by `bench/accuracy_report.py` from the study of {st['date']} "
      f"(`./bench/accuracy_study.sh`: {st['study_runs']} runs, {st['study_cpu_seconds'] / 3600:.1f} "
      f"CPU-hours, {st['workers']} workers on the 2-core machine of docs/PERFORMANCE.md). "
      "Do not edit by hand: "
      "rerun the study (its runs are cached in `var/accuracy-study`, so a rerun that changes "
      "nothing takes a minute).\n")
    for m in st.get("remeasured", []):
        ref = next((r for r in rows if r["knob"] == m["knob"] and r["best"]), None)
        is_ref = ref is not None and ref["value"] == m["value"]
        same_day = ref is not None and ref.get("measured") == m["date"]
        w(f"- Re-measured on {m['date']} with `bench/accuracy_study.py --only "
          f"'{m['knob']}={m['value']}'` ({m['cpu_seconds']:.0f} s CPU), the other rows as they "
          "were; " + ("it is its knob's reference." if is_ref else
                      "its knob's reference was measured the same day." if same_day else
                      "Δ and × ref CPU are against a reference measured on another day, on the "
                      "same machine model only if PERFORMANCE.md says so."))
    if st.get("remeasured"):
        w("")
    w("## How it was measured\n")
    w(f"- The paper's 342-grain layer (`ristow1997`) at A0 = {st['amplitude'] * 100:.0f} cm, "
      f"one sweep over the same {len(st['grid'])} frequencies for every setting: "
      f"{', '.join(f'{f:g}' for f in st['grid'])} Hz (0.8 to 2.0 × the force-balance estimate "
      "1.300 Hz, uniform), for f_c; and, for the exponent fits only, "
      f"{', '.join(f'{f:g}' for f in st.get('exponent_points', []))} Hz further above onset "
      "(the grid alone spans less than the decade of ε a fit of λ needs).")
    b = st["base"]
    w(f"- The base setting: k_n = {b['contact']['kn']:g} N/m, {b['integrator']['kind']}, "
      "dt from the contact law (`\"auto\"`: t_c/50 for velocity Verlet at e_n = 0.75), "
      f"{b['run']['transient_cycles']} transient + {st['measured_cycles']} measured cycles, "
      "100 samples per cycle, seed 1. Each knob is moved alone; the base's own runs go on to "
      "10 measured cycles, and the cycle, sample and frequency-point knobs are taken from "
      "those runs (prefixes of the cycles, every k-th sample, subsets of the grid), so they cost "
      "no runs of their own; their CPU time is the share of the base runs they would have needed.")
    w("- Every setting is analysed the same way: `granlab analyze fc` (f_c from T_gran, with σ "
      "from the fit and the point selection) and `granlab analyze exponent` (λ with f_c's σ "
      "propagated) on its points. E_kin at fixed ε is E_kin at "
      f"{st.get('fixed_frequency', 2.1548):g} Hz (ε ≈ 0.5).")
    w("- Errors are against the most accurate value of the same knob (marked **ref**). "
      "Δf_c is relative; its ± is the two results' σ added in quadrature, an upper bound (both "
      "use the same seed and largely the same motion). CPU is the sum of the runs' thread CPU "
      "time; the machine is shared, so single figures carry ~10–30 % of noise "
      "(docs/PERFORMANCE.md).\n")
    w("## The table\n")
    w("| knob | value | f_c (Hz) | Δf_c | λ(E_kin) | Δλ(E_kin) | λ(T_gran) | Δλ(T_gran) | "
      "ΔE_kin at ε≈0.5 | CPU (s) | × ref CPU |")
    w("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        is_ref = r.get("_ref") is r
        fc = "not determinable" if r["fc"] is None else f"{r['fc']:.4f} ± {r['fc_sigma']:.4f}"
        le = "—" if not r["lambda_e"] else f"{r['lambda_e']['value']:.3f} ± {r['lambda_e']['sigma']:.3f}"
        lt = "—" if not r["lambda_t"] else f"{r['lambda_t']['value']:.3f} ± {r['lambda_t']['sigma']:.3f}"
        dfc = "**ref**" if is_ref else (
            pct(r.get("fc_err")) + (f" ± {100 * r['fc_err_sigma']:.2f} %" if r.get("fc_err_sigma") else ""))
        w(f"| {r['knob']} | {r['value']} | {fc} | {dfc} | {le} | "
          f"{'' if is_ref else fmt(r.get('lambda_e_err'), '+.3f')} | {lt} | "
          f"{'' if is_ref else fmt(r.get('lambda_t_err'), '+.3f')} | "
          f"{'' if is_ref else pct(r.get('e_kin_err'))} | {r['cost']['cpu_seconds']:.0f} | "
          f"{fmt(r.get('cost_ratio'), '.2f')} |")
    w(f"\nThe preset rows are against the k_n knob's reference (k_n = {stiff['value'] if stiff else '?'} "
      "N/m, the stiffest springs measured).\n")
    w("![error of f_c against CPU time](accuracy_pareto.png)\n")
    sig = sorted(r["fc_err_sigma"] for r in rows if r.get("fc_err_sigma"))
    lam = sorted(math.hypot(r["lambda_e"]["sigma"], r["_ref"]["lambda_e"]["sigma"]) for r in rows
                 if r.get("_ref") is not None and r["_ref"] is not r and r.get("lambda_e")
                 and r["_ref"].get("lambda_e"))
    if sig:
        w("## The study's own uncertainty\n")
        w(f"One seed per setting. A Δf_c is resolved when it exceeds its σ: the median σ of the "
          f"differences here is {100 * sig[len(sig) // 2]:.2f} % of f_c (range "
          f"{100 * sig[0]:.2f}–{100 * sig[-1]:.2f} %)"
          + (f", and that of Δλ(E_kin) {lam[len(lam) // 2]:.3f}" if lam else "")
          + ". Smaller shifts are below what this study can see; a second seed per setting would "
          "halve the variance at twice the cost.\n")
    w("## Reading it\n")
    w("Each shortcut, cheapest first: what it saves and how far it moves f_c, in units of the "
      "σ of the difference (≤ 1σ: free within the error bars; > 2σ: it changes the answer).\n")
    for r in sorted((r for r in rows if r.get("_ref") is not None and r.get("_ref") is not r),
                    key=lambda r: r["cost_ratio"]):
        w("- " + verdict(r))
    w("")
    phys = [r for r in rows if r["knob"].split(" ")[0] in ("k_n", "dt", "integrator")
            and r.get("_ref") is not r and r.get("fc_err") is not None]
    low = [r for r in phys if r["fc_err"] < 0]
    if phys:
        w(f"In direction, {len(low)} of the {len(phys)} cheaper settings of the springs, dt and "
          "integrator give a lower f_c than the knob's reference (by "
          f"{100 * min(-r['fc_err'] for r in low):.1f}–{100 * max(-r['fc_err'] for r in low):.1f} %), "
          "so their biases add rather than cancel: alone they move f_c by "
          f"{min(abs(r['fc_err']) / r['fc_err_sigma'] for r in low):.1f}–"
          f"{max(abs(r['fc_err']) / r['fc_err_sigma'] for r in low):.1f}σ, and a preset that takes "
          "several (quick: softer springs, fewer cycles) moves f_c by about their sum. The "
          "softest springs are the dangerous shortcut: they move the exponents too. The "
          "statistical knobs "
          "(cycles averaged, samples per cycle, frequency points) and the early stop move f_c by "
          "less than their σ and cost only precision.\n")

    warm = [r for r in rows if r["knob"] == "start" and r.get("_ref") is not r
            and r.get("fc_err") is not None]
    if warm:
        w("Warm starts (knob 'start'): each run of one chained sweep starts from the end state of "
          "the run before it (`\"chain\": true`, docs/api.md), and is run with no transient "
          "cycle; the reference starts every run from the settled layer, with one. Measured: " +
          "; ".join(f"with f {r['value'].split(', ')[1].split()[1]}: {r['cost_ratio']:.2f}× the "
                    f"CPU, Δf_c {100 * r['fc_err']:+.2f} % "
                    f"({abs(r['fc_err']) / r['fc_err_sigma']:.1f}σ)"
                    + (f", Δλ(E_kin) {r['lambda_e_err']:+.3f} ({lambda_z(r, 'lambda_e_err'):.1f}σ)"
                       if lambda_z(r, "lambda_e_err") is not None else "")
                    for r in warm) +
          ". The first run of a chain starts from the settled layer with no transient cycle "
          "either (f falling: the highest exponent point; f rising: the lowest grid point, "
          "below onset). A chain runs one run at a time: its wall time is its CPU time whatever "
          "the number of workers, where independent runs share them.\n")

    ad = st["adaptive"]
    base5 = next(r for r in rows if r["knob"] == "cycles averaged" and r["value"] == "5")
    if "grid_rerun" in ad:
        adaptive_side_by_side(w, st, ad)
    else:
        adaptive_against_study(w, st, ad, base5)

    # Presets' figures, compiled into the client and the daemon.
    figs = {}
    for name in ("quick", "standard"):
        r = next((x for x in rows if x["knob"] == "preset" and x["value"] == name), None)
        if r is None or r.get("fc_err") is None:
            figs[name] = {"why": "not determinable in the study"}
            continue
        figs[name] = {
            "measured": r.get("measured", st["date"]), "fc_error": abs(r["fc_err"]),
            "fc_error_sigma": r.get("fc_err_sigma"), "fc_sigma": r["fc_sigma"] / r["fc"],
            "lambda_e_error": None if r.get("lambda_e_err") is None else abs(r["lambda_e_err"]),
            "lambda_t_error": None if r.get("lambda_t_err") is None else abs(r["lambda_t_err"]),
            "cpu_seconds_per_amplitude": r["cost"]["cpu_seconds"], "runs_per_amplitude": r["cost"]["runs"],
            "reference": f"k_n = {stiff and stiff['value']} N/m, {b['integrator']['kind']}, "
                         f"1 + {st['measured_cycles']} cycles"}
    gear = next((r for r in rows if r["knob"] == "integrator" and r["value"] == "gear5"), None)
    verlet = next((r for r in rows if r["knob"] == "integrator" and r["value"] == "verlet"), None)
    # The paper's settings, not run: the stiffest Verlet sweep measured, times what Gear cost
    # over Verlet at the base's springs, times 5 + 10 cycles over the study's 1 + 5.
    cycles = 15 / (1 + st["measured_cycles"])
    if gear and verlet:
        paper_cpu = stiff["cost"]["cpu_seconds"] * gear["cost"]["cpu_seconds"] / verlet["cost"]["cpu_seconds"] * cycles
        paper_how = (f"the k_n = {stiff['value']} N/m sweep × Gear/Verlet "
                     f"({gear['cost']['cpu_seconds'] / verlet['cost']['cpu_seconds']:.2f}) × 15/6 cycles")
    else:
        paper_cpu, paper_how = math.nan, "no Gear row"
    figs["paper"] = {"measured": st["date"], "why": "the reference itself would be the paper's "
                     "settings; too costly for the study", "cpu_seconds_per_amplitude": paper_cpu,
                     "cost_estimated": True,
                     "runs_per_amplitude": len(st["grid"]) + len(st.get("exponent_points", []))}
    # The paper preset run for real at 3 cm (bench/paper_preset.sh build 3cm seed writes its result):
    # measured figures replace the estimate, against the same reference as the other presets.
    paper_run = os.path.join(here, "data", "paper_preset_3cm.result.json")
    if os.path.exists(paper_run) and stiff:
        saved = json.load(open(paper_run))
        amp = saved["result"]["amplitudes"][0]
        ex = amp.get("exponents") or {}
        row = {"fc": amp["fc"]["value"], "fc_sigma": amp["fc"]["sigma"],
               "lambda_e": ex.get("e_kin"), "lambda_t": ex.get("t_gran"), "e_kin_fixed": None}
        e = errors(row, stiff)
        cost = saved["result"]["cost"]
        figs["paper"] = {
            "measured": saved["created"][:10], "fc_error": abs(e["fc_err"]),
            "fc_error_sigma": e.get("fc_err_sigma"), "fc_sigma": row["fc_sigma"] / row["fc"],
            "lambda_e_error": None if e["lambda_e_err"] is None else abs(e["lambda_e_err"]),
            "lambda_t_error": None if e["lambda_t_err"] is None else abs(e["lambda_t_err"]),
            "cpu_seconds_per_amplitude": cost["cpu_seconds"], "runs_per_amplitude": cost["runs"],
            "reference": f"k_n = {stiff['value']} N/m, {b['integrator']['kind']}, "
                         f"1 + {st['measured_cycles']} cycles",
            "fc": row["fc"], "fc_sigma_hz": row["fc_sigma"], "fc_shift": e["fc_err"],
            "lambda_e": (row["lambda_e"] or {}).get("value"),
            "lambda_t": (row["lambda_t"] or {}).get("value")}
    # The stiff preset is the study's reference (standard's shortcuts at k_n = 1e6): its error is
    # the paper preset's shift read the other way, its cost the reference sweep's.
    if stiff and "fc_shift" in figs["paper"]:
        p = figs["paper"]
        figs["stiff"] = {
            "measured": p["measured"], "fc_error": p["fc_error"],
            "fc_error_sigma": p["fc_error_sigma"], "fc_sigma": stiff["fc_sigma"] / stiff["fc"],
            "lambda_e_error": p["lambda_e_error"], "lambda_t_error": p["lambda_t_error"],
            "cpu_seconds_per_amplitude": stiff["cost"]["cpu_seconds"],
            "runs_per_amplitude": stiff["cost"]["runs"],
            "reference": "the paper preset at A0 = 3 cm (gear5, dt \"auto\", 5 + 10 cycles)"}
    else:
        figs["stiff"] = {"why": "the paper preset's run at 3 cm is its reference: not run yet"}
    figs = {name: figs[name] for name in ("quick", "standard", "stiff", "paper")}
    with open(a.figures, "w") as f:
        json.dump(figs, f, indent=1)
        f.write("\n")
    w("## Presets\n")
    w("`granlab presets` prints these, and every use of a preset prints its line. Knob values: "
      "`common/scene/accuracy_presets.cpp`.\n")
    # A study from before the standard preset stopped solid runs early took its row from the
    # k_n = 1e5 sweep, which ran every run to its end.
    std = next((r for r in rows if r["knob"] == "preset" and r["value"] == "standard"), None)
    kn5 = next((r for r in rows if r["knob"].startswith("k_n") and r["value"] == "1e5"), None)
    stop = next((r for r in rows if r["knob"] == "solid runs" and r["value"] == "stop when solid"), None)
    if std and kn5 and stop and std.get("job") == kn5.get("job") and stop.get("fc_err") is not None:
        w("The standard row is the k_n = 1e5 N/m sweep, measured when the preset still ran every "
          "run to its end. The preset now stops solid runs early, which the 'solid runs' rows "
          f"measured at Δf_c {pct(stop['fc_err'])} for {stop['cost_ratio']:.2f}× the CPU: its "
          "error figures stand, and its CPU figure is an upper bound.\n")
    w("The quick and standard presets run velocity Verlet at dt = t_c/25 (Gear, if a scene "
      "picks it: t_c/40, its stability bound with six contacts being t_c/36.3), not at "
      "`\"auto\"` (t_c/50, Gear t_c/80). `\"auto\"` holds the restitution of every head-on "
      "collision within 1 % of e_n wherever in a step the contact starts; at t_c/25 the worst "
      "start is 2.2 % off, but the mean over the start, which is what a layer whose grains touch "
      "at random points of a step feels, is within 0.1 % (Gear at t_c/40: 0.25 %), and t_c "
      "within 0.7 % (`build/bench/restitution_by_touch_phase`, the paper's layer at "
      "k_n = 10⁶ N/m). The row 'dt t_c/25' measures the choice at the base setting.\n")
    w("The f_c error is one seed's: its ± is the σ of the difference from the reference, so two "
      "presets whose errors differ by less than that are not ranked by them.\n")
    w("| preset | f_c error | its σ | λ(E_kin) error | λ(T_gran) error | CPU per amplitude (8 + 3 points) |")
    w("|---|---:|---:|---:|---:|---:|")
    for name in ("quick", "standard", "stiff", "paper"):
        f = figs[name]
        fe = "not measured" if f.get("fc_error") is None else f"{100 * f['fc_error']:.2f} %"
        if f.get("fc_error_sigma"):
            fe += f" ± {100 * f['fc_error_sigma']:.2f} %"
        w(f"| {name} | {fe} | "
          f"{'—' if f.get('fc_sigma') is None else format(100 * f['fc_sigma'], '.2f') + ' %'} | "
          f"{fmt(f.get('lambda_e_error'), '.3f')} | {fmt(f.get('lambda_t_error'), '.3f')} | "
          f"{'~' if f.get('cost_estimated') else ''}{fmt((f.get('cpu_seconds_per_amplitude') or math.nan) / 60, '.0f')} CPU-min"
          f"{' (estimated: ' + paper_how + ')' if f.get('cost_estimated') else ''} |")
    p = figs["paper"]
    if not p.get("cost_estimated"):
        w(f"\nThe paper row is its preset run for real at A0 = 3 cm (`bench/paper_preset.sh build 3cm`, "
          f"{p['measured']}; its runs are in `bench/data/paper_preset_3cm.sqlite`): f_c = "
          f"{p['fc']:.4f} ± {p['fc_sigma_hz']:.4f} Hz ({pct(p['fc_shift'])} from the reference's "
          f"{stiff['fc']:.4f} Hz; the paper: 1.40 Hz), λ(E_kin) = {fmt(p.get('lambda_e'), '.3f')}, "
          f"λ(T_gran) = {fmt(p.get('lambda_t'), '.3f')}, {p['runs_per_amplitude']} runs, "
          f"{p['cpu_seconds_per_amplitude'] / 3600:.1f} CPU-hours on 2 workers (its wall time "
          "spans the sessions and machines it was resumed on, and its pauses during other "
          "measurements: not a figure of its speed). Its error is "
          "against the same reference as the other presets; the paper preset is the one of the "
          "three closest to the paper's own model, so this row says how far the reference is "
          "from it as much as the reverse.")
    if figs["paper"].get("cost_estimated"):
        w("\nThe paper preset run for real at 3 cm, through a private granlabd, is "
          "`bench/paper_preset.sh build 3cm` (several hours on 2 cores; resumable on another machine "
          "from the runs it has finished, `bench/data/paper_preset_3cm.sqlite`). Its measured "
          "f_c, exponents and cost replace this row when it ends.")
    transients(w, a.docs)
    w("")
    with open(os.path.join(a.docs, "ACCURACY.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    pareto_plot(rows, os.path.join(a.docs, "accuracy_pareto.png"))
    print("wrote", os.path.join(a.docs, "ACCURACY.md"), a.figures)


if __name__ == "__main__":
    main()
