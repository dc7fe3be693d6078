#!/usr/bin/env python3
"""`granlab analyze` as a script sees it: columns by header name, exit codes 0/2/4, the JSON
schema ({"value", "sigma"} for every fitted number), on the paper's digitized points.
usage: granlab_analyze_cli_test.py BUILD_DIR DATA_DIR"""
import csv
import json
import os
import subprocess
import sys
import tempfile

from cli_check import check, finish

build, data = sys.argv[1], os.path.join(sys.argv[2], "ristow1997")
client = os.path.join(build, "client", "granlab")


def run(args, stdin=None):
    return subprocess.run([client, "analyze"] + args, input=stdin, capture_output=True,
                          text=True, timeout=60)


def column(name, col):
    with open(os.path.join(data, name)) as f:
        return [(float(r["f_Hz"]), r[col]) for r in csv.DictReader(f)]


with tempfile.TemporaryDirectory() as tmp:
    # The lab's layout: E_kin before T_gran, extra columns, a comment line.
    t = column("fig4b_Tgran_vs_f_A0_3cm.csv", "T_gran")
    e = column("fig4a_Ekin_vs_f_A0_3cm.csv", "E_kin")
    sweep = os.path.join(tmp, "sweep.csv")
    with open(sweep, "w") as f:
        f.write("# A0 = 3 cm, digitized from Ristow 1997 fig. 4\nrun,E_kin,f_Hz,T_gran\n")
        for k, ((fr, tv), (_, ev)) in enumerate(zip(t, e)):
            f.write(f"{k},{ev},{fr},{tv}\n")

    r = run(["fc", sweep, "--json", "--next", "2"])
    check(r.returncode == 0, f"fc exits 0 (got {r.returncode}: {r.stderr.strip()})")
    out = json.loads(r.stdout)
    fc = out["fc"]
    check(abs(fc["value"] - 1.40) < 0.04, f"f_c = {fc['value']:.3f} Hz within 1.40 ± 0.04")
    check(0 < fc["sigma"] < 0.04, f"sigma {fc['sigma']:.4f} reported")
    check(fc["ci95"][0] < fc["value"] < fc["ci95"][1], "95 % interval around f_c")
    check(len(out["variations"]) == 3, "three selection variations")
    check(out["cross_check_e_kin"]["determinable"], "E_kin cross-check present")
    check(len(out["next_frequencies"]) == 2, "two next frequencies suggested")

    r = run(["exponent", sweep, "--fc", str(fc["value"]), "--fc-sigma", str(fc["sigma_total"]),
             "--json"])
    check(r.returncode == 0, f"exponent exits 0 (got {r.returncode})")
    ex = json.loads(r.stdout)["exponent"]
    for q, (lo, hi) in {"E_kin": (1.10, 1.40), "T_gran": (0.85, 1.15)}.items():
        v = ex[q]["exponent"]
        check(lo <= v["value"] <= hi and v["sigma"] > 0,
              f"lambda({q}) = {v['value']:.3f} ± {v['sigma']:.3f} in [{lo}, {hi}]")

    # Human output from standard input.
    with open(sweep) as f:
        r = run(["fc", "-"], stdin=f.read())
    check(r.returncode == 0 and "f_c = " in r.stdout, "fc reads standard input")

    # Scaling: A0 in cm, two amplitudes give the constants but no slope (exit 4).
    amps = os.path.join(tmp, "amps.csv")
    with open(amps, "w") as f:
        f.write("A0_cm,fc_Hz,fc_err_Hz\n7,0.91,0.03\n3,1.40,0.04\n")
    r = run(["scaling", amps, "--json"])
    check(r.returncode == 4, f"two amplitudes: slope not determinable, exit 4 (got {r.returncode})")
    sc = json.loads(r.stdout)
    check(abs(sc["a0_fc2"]["value"] - 0.0584) < 0.002 and sc["a0_fc2"]["sigma"] > 0,
          f"A0 f_c^2 = {sc['a0_fc2']['value']:.4f} m Hz^2")
    check(abs(sc["gamma_c"]["value"] - 1.15) < 0.03, f"Gamma'_c = {sc['gamma_c']['value']:.3f}")
    with open(amps, "a") as f:
        f.write("5,1.08,0.03\n")
    r = run(["scaling", amps, "--json"])
    check(r.returncode == 0 and "slope" in json.loads(r.stdout), "three amplitudes: a slope")

    # Refusals name the cell; not-determinable results say why.
    bad = os.path.join(tmp, "bad.csv")
    with open(bad, "w") as f:
        f.write("f_Hz,T_gran\n1.0,0.1\n2.0,oops\n3.0,0.3\n")
    r = run(["fc", bad])
    check(r.returncode == 2 and "bad.csv:3 column T_gran" in r.stderr and "oops" in r.stderr,
          f"malformed cell refused with line and column (exit {r.returncode}: {r.stderr.strip()})")
    with open(bad, "w") as f:
        f.write("f_Hz,E_kin\n1.0,0.1\n")
    r = run(["fc", bad, "--json"])
    errs = json.loads(r.stdout)["errors"] if r.returncode == 2 else []
    check(errs and "T_gran" in errs[0]["path"] and "present: f_Hz, E_kin" in errs[0]["allowed"],
          "missing column named, with the columns present")
    with open(bad, "w") as f:
        f.write("f_Hz,T_gran\n1.0,0.0\n1.0,0.1\n2.0,0.2\n3.0,0.3\n")
    r = run(["fc", bad])
    check(r.returncode == 2 and "T_gran[1].f" in r.stderr, "duplicate frequency refused")
    with open(bad, "w") as f:
        f.write("f_Hz,T_gran\n0.5,1e-5\n0.6,1.2e-5\n0.7,0.9e-5\n0.8,1.1e-5\n0.9,1e-5\n")
    r = run(["fc", bad, "--json"])
    out = json.loads(r.stdout)
    check(r.returncode == 4 and not out["determinable"] and "no onset" in out["reason"]
          and "fc" not in out, f"every point solid: not determinable, no number (exit {r.returncode})")

finish()
