"""How much softening the springs moves f_c and the exponents (ctest label `slow`): the same
f_c search at A0 = 3 cm (ristow1997_quick: velocity Verlet, 1 + 3 cycles) with k_n = 10^4,
10^5 and 10^6 N/m (the paper's), one daemon, the searches in turn. Prints a table for
docs/VALIDATION.md and checks each search converged; asserts nothing about the paper.
    fc_stiffness_check.py BUILD_DIR [KN ...]"""
import os
import sys
import time

here = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(here, "..", "cli"))
sys.path.insert(0, os.path.join(here, "..", "integration"))
from cli_check import check, finish  # noqa: E402
from daemon_process import Daemon  # noqa: E402

kns = [float(k) for k in sys.argv[2:]] or [1e4, 1e5, 1e6]
d = Daemon(sys.argv[1], lifetime=6 * 3600).start()
rows = []
try:
    for kn in kns:
        t0 = time.time()
        status, job, _ = d.request("POST", "/v1/jobs", {
            "kind": "fc_search", "amplitude": 0.03, "tolerance": 0.03,
            "scene": {"preset": "ristow1997_quick", "contact": {"kn": kn}}})
        assert status == 202, job
        final = d.wait_job(job["id"], timeout=6 * 3600)
        r = d.get(f"/v1/jobs/{job['id']}/result")
        a = r["amplitudes"][0]
        check(final["state"] == "succeeded" and a["fc"] is not None, f"k_n = {kn:g}: search converged")
        rows.append((kn, a, r["cost"], time.time() - t0))
        print(f"k_n = {kn:g}: f_c = {a['fc']}, exponents {a['exponents']}, cost {r['cost']}", flush=True)
finally:
    d.stop()

def pm(v):
    return "—" if v is None else f"{v['value']:.3f} ± {v['sigma']:.3f}"

print("\n| k_n (N/m) | f_c (Hz) | λ(E_kin) | λ(T_gran) | runs | steps | CPU (s) | wall (s) |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|")
for kn, a, c, wall in rows:
    print(f"| {kn:.0e} | {pm(a['fc'])} | {pm(a['exponents']['e_kin'])} | {pm(a['exponents']['t_gran'])} "
          f"| {c['runs']} | {c['steps']:.3g} | {c['cpu_seconds']:.0f} | {wall:.0f} |")
finish()
