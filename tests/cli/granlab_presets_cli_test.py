#!/usr/bin/env python3
"""`granlab presets` as a lab scientist and a script see it: the three accuracy presets, their
knob values, and the measured line each prints; `--json` is GET /v1/presets' document.
usage: granlab_presets_cli_test.py BUILD_DIR"""
import json
import os
import subprocess
import sys

from cli_check import check, finish

client = os.path.join(sys.argv[1], "client", "granlab")
r = subprocess.run([client, "presets", "--json"], capture_output=True, text=True, timeout=30)
check(r.returncode == 0, f"presets --json exits 0 (got {r.returncode}: {r.stderr.strip()})")
doc = json.loads(r.stdout)
names = [p["name"] for p in doc["presets"]]
check(names == ["quick", "standard", "paper"], f"quick, standard, paper in that order ({names})")
paper = doc["presets"][2]
check(paper["knobs"]["contact"]["kn"] == 1e6 and paper["knobs"]["integrator"]["kind"] == "gear5"
      and paper["knobs"]["run"]["measured_cycles"] == 10, "paper is the paper's own settings")
for p in doc["presets"]:
    check(p["summary"].startswith(p["name"] + ": "), f"{p['name']} has its one-line summary")
    f = p["figures"]
    check(("fc_error" in f and f["fc_error"] >= 0) or "why" in f,
          f"{p['name']}: a measured f_c error, or why there is none ({f})")
t = subprocess.run([client, "presets"], capture_output=True, text=True, timeout=30)
check(t.returncode == 0 and t.stdout.count("knobs: ") == 3 and "docs/ACCURACY.md" in t.stdout,
      "the text lists each preset's knobs and points to docs/ACCURACY.md")
finish()
