#!/usr/bin/env python3
"""The table of bench/spring_fc.sh: f_c and the exponents with the spring and the viscous law,
and the spring's shift of f_c with its sigma, per preset and amplitude (markdown).
  python3 bench/spring_fc_report.py [var/spring_fc/results.jsonl]
"""
import json
import math
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "var/spring_fc/results.jsonl"
found = {}
for line in open(path):
    r = json.loads(line)
    a = r["amplitudes"][0]
    fc, ex = a["fc"], a["exponents"]
    found[(r["accuracy"], r["amplitude"], r["model"])] = {
        "fc": fc["value"], "sigma": fc["sigma"],
        "le": ex["e_kin"]["value"], "le_s": ex["e_kin"]["sigma"],
        "lt": ex["t_gran"]["value"], "lt_s": ex["t_gran"]["sigma"],
        "cpu": r["cost"]["cpu_seconds"], "runs": r["cost"]["runs"]}
print("| preset | A0 | viscous f_c (Hz) | spring f_c (Hz) | shift (Hz) | shift | σ | "
      "λ(E_kin) viscous / spring | λ(T_gran) viscous / spring | CPU viscous / spring |")
print("|---|---|---:|---:|---:|---:|---:|---|---|---|")
for accuracy in ("quick", "standard"):
    for amplitude in ("3cm", "7cm"):
        v, s = found.get((accuracy, amplitude, "viscous")), found.get((accuracy, amplitude, "spring"))
        if not v or not s:
            continue
        d, ds = s["fc"] - v["fc"], math.hypot(s["sigma"], v["sigma"])
        print(f"| {accuracy} | {amplitude} | {v['fc']:.4f} ± {v['sigma']:.4f} | {s['fc']:.4f} ± {s['sigma']:.4f} "
              f"| {d:+.4f} ± {ds:.4f} | {100 * d / v['fc']:+.2f} % | {d / ds:+.1f} "
              f"| {v['le']:.3f} ± {v['le_s']:.3f} / {s['le']:.3f} ± {s['le_s']:.3f} "
              f"| {v['lt']:.3f} ± {v['lt_s']:.3f} / {s['lt']:.3f} ± {s['lt_s']:.3f} "
              f"| {v['cpu']:.0f} s / {s['cpu']:.0f} s |")
