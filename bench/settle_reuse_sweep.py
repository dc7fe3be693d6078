"""Steps and thread CPU per phase of a quick-preset sweep of 3 frequencies (k_n = 1e4 N/m, A0 = 3 cm)
through granlabd: once as one sweep job, where the layer settles once and the other runs reuse it,
once as three run jobs each in a fresh database, where each settles. docs/PERFORMANCE.md.
Usage: bench/settle_reuse_sweep.py build/server/granlabd WORKDIR"""
import json, os, subprocess, sys, time, urllib.request

granlabd, work = sys.argv[1], sys.argv[2]
FREQS = [1.3, 1.5, 1.7]
SCENE = {"preset": "ristow1997", "accuracy": "quick", "drive": {"amplitude": 0.03}}

def start(name):
    d = os.path.join(work, name); os.makedirs(d, exist_ok=True)
    pf = os.path.join(d, "port")
    if os.path.exists(pf): os.remove(pf)
    p = subprocess.Popen([granlabd, "--port", "0", "--port-file", pf, "--database",
                          os.path.join(d, "db.sqlite"), "--workers", "1", "--log-level", "warn"])
    while not os.path.exists(pf) or not open(pf).read().strip(): time.sleep(0.05)
    return p, "http://127.0.0.1:" + open(pf).read().strip()

def call(base, path, body=None):
    req = urllib.request.Request(base + path, data=None if body is None else json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    return json.load(urllib.request.urlopen(req))

def runs_of(base, body):
    job = call(base, "/v1/jobs", body)["id"]
    while call(base, f"/v1/jobs/{job}")["state"] not in ("succeeded", "failed", "cancelled"):
        time.sleep(0.5)
    return [call(base, f"/v1/runs/{r['id']}") for r in call(base, f"/v1/jobs/{job}/runs")["runs"]]

def table(title, runs):
    print(title)
    tot = {"steps": 0, "cpu": 0.0, "settle": [0, 0.0], "transient": [0, 0.0], "measured": [0, 0.0]}
    for r in runs:
        s = r["summary"]; ph = s["phases"]
        print(f"  f = {r['frequency']} Hz: steps {s['steps']}, cpu {s['cpu_seconds']:.2f} s, "
              f"settle_reused {s['settle_reused']}, settle {ph['settle']['steps']} steps {ph['settle']['cpu_seconds']:.2f} s, "
              f"transient {ph['transient']['steps']} steps {ph['transient']['cpu_seconds']:.2f} s, "
              f"measured {ph['measured']['steps']} steps {ph['measured']['cpu_seconds']:.2f} s, "
              f"solid_stop {'solid_stop' in s}")
        tot["steps"] += s["steps"]; tot["cpu"] += s["cpu_seconds"]
        for k in ("settle", "transient", "measured"):
            tot[k][0] += ph[k]["steps"]; tot[k][1] += ph[k]["cpu_seconds"]
    print(f"  total: steps {tot['steps']}, cpu {tot['cpu']:.2f} s; settle {tot['settle'][0]} steps "
          f"{tot['settle'][1]:.2f} s, transient {tot['transient'][0]} steps {tot['transient'][1]:.2f} s, "
          f"measured {tot['measured'][0]} steps {tot['measured'][1]:.2f} s")
    return tot

p, base = start("reuse")
try:
    sweep = runs_of(base, {"kind": "sweep", "scene": SCENE, "amplitudes": [0.03], "frequencies": FREQS})
finally:
    p.terminate(); p.wait()
fresh = []
for f in FREQS:
    p, base = start(f"fresh{f}")
    try:
        fresh += runs_of(base, {"kind": "run", "scene": dict(SCENE, drive={"amplitude": 0.03, "frequency": f})})
    finally:
        p.terminate(); p.wait()
a = table("with reuse (one sweep job, one database):", sweep)
b = table("without reuse (a fresh database per frequency):", fresh)
same = all(x["summary"]["cycles"] == y["summary"]["cycles"] and x["summary"]["e_kin"] == y["summary"]["e_kin"]
           for x, y in zip(sorted(sweep, key=lambda r: r["frequency"]), sorted(fresh, key=lambda r: r["frequency"])))
print(f"per-cycle means and E_kin identical: {same}")
print(f"saved: {b['steps'] - a['steps']} steps ({100 * (b['steps'] - a['steps']) / b['steps']:.1f} %), "
      f"{b['cpu'] - a['cpu']:.2f} s CPU ({100 * (b['cpu'] - a['cpu']) / b['cpu']:.1f} %)")
