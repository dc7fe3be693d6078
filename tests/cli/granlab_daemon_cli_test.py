"""granlab's daemon commands against a real granlabd: every command, --json output parsed and
checked, exit codes, unit parsing (and a bad unit), non-terminal output, a stopped daemon.
    granlab_daemon_cli_test.py BUILD_DIR"""
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(__file__)
sys.path.insert(0, here)
sys.path.insert(0, os.path.join(here, "..", "integration"))
from cli_check import check, finish  # noqa: E402
from daemon_process import Daemon, small_scene  # noqa: E402

build = sys.argv[1]
granlab = os.path.join(build, "client", "granlab")


def run(*args, env=None, stdin=None):
    e = dict(os.environ, **(env or {}))
    p = subprocess.run([granlab, *args], capture_output=True, text=True, timeout=300, env=e, input=stdin)
    return p.returncode, p.stdout, p.stderr


d = Daemon(build).start()
server = ["--server", f"http://127.0.0.1:{d.port}"]
tmp = tempfile.mkdtemp(prefix="granlab_cli_")
scene_file = os.path.join(tmp, "scene.json")
json.dump(small_scene(), open(scene_file, "w"))
try:
    rc, out, err = run("submit", scene_file, "--wait", "--json", *server)
    job = json.loads(out)
    check(rc == 0 and job["state"] == "succeeded", f"submit --wait --json: exit {rc}, {job['state']}")
    check("job " in err and "\r" not in err, "progress on stderr, no carriage returns when not a terminal")
    run_id = d.get(f"/v1/jobs/{job['id']}/runs")["runs"][0]["id"]

    rc, out, _ = run("submit", "--preset", "ristow1997", "--set", "grains.count=60", "--set",
                     "channel.length=0.02016", "--set", "contact.kn=1e4", "--set", "integrator.kind=verlet",
                     "--set", "run.transient_cycles=0", "--set", "run.measured_cycles=1",
                     "--amplitude", "3cm", "--frequency", "2.0:3.0:3", *server)
    sweep_id = int(out.strip())
    check(rc == 0, f"submit sweep prints the id alone on stdout: {out.strip()}")
    body = d.get(f"/v1/jobs/{sweep_id}")["request"]
    check(body["amplitudes"] == [0.03] and body["frequencies"] == [2.0, 2.5, 3.0],
          f"units and ranges: 3cm -> {body['amplitudes']}, 2.0:3.0:3 -> {body['frequencies']}")
    rc, _, _ = run("wait", str(sweep_id), "--timeout", "5m", *server)
    check(rc == 0, f"wait: exit {rc}")

    rc, out, _ = run("result", str(sweep_id), "--json", *server)
    res = json.loads(out)
    check(rc == 0 and res["amplitudes"][0]["amplitude"] == 0.03 and res["cost"]["runs"] == 3,
          "result --json is the API's result")
    rc, out, _ = run("result", str(sweep_id), *server)
    check(rc == 0 and "f_c (Hz)" in out and "paper" in out and "λ(E_kin)" in out and "cost:" in out,
          "result table with the paper's values for ristow1997")

    for ext in ("png", "svg"):
        path = os.path.join(tmp, f"sweep.{ext}")
        rc, _, err = run("plot", str(sweep_id), "-o", path, *server)
        check(rc == 0 and os.path.getsize(path) > 5000, f"plot -o sweep.{ext}: exit {rc}, {os.path.getsize(path) if os.path.exists(path) else 0} bytes")
    rc, _, err = run("plot", str(sweep_id), "-o", os.path.join(tmp, "x.jpg"), *server)
    check(rc == 1 and ".png or .svg" in err, "plot refuses other formats by name")

    rc, out, _ = run("series", str(run_id), "--quantity", "e_kin,t_gran", "--every", "10", *server)
    lines = out.strip().splitlines()
    check(rc == 0 and lines[0] == "step,e_kin,t_gran" and len(lines) > 5, f"series CSV: {len(lines)} lines")
    rc, out, _ = run("series", str(run_id), "--format", "json", *server)
    check(rc == 0 and json.loads(out)["count"] > 50, "series JSON")

    rc, out, _ = run("jobs", "--json", "--state", "succeeded", *server)
    ids = [j["id"] for j in json.loads(out)["jobs"]]
    check(rc == 0 and job["id"] in ids and sweep_id in ids, f"jobs --json --state succeeded: {ids}")
    rc, out, _ = run("jobs", *server)
    check(rc == 0 and out.splitlines()[0].split()[:3] == ["ID", "KIND", "STATE"], "jobs table")
    rc, out, _ = run("show", str(job["id"]), "--json", *server)
    check(rc == 0 and json.loads(out)["id"] == job["id"], "show --json")

    long_scene = os.path.join(tmp, "long.json")
    json.dump(small_scene(2.0, 400), open(long_scene, "w"))
    rc, out, _ = run("submit", long_scene, *server)
    long_id = out.strip()
    rc, _, err = run("wait", long_id, "--timeout", "1s", *server)
    check(rc == 3, f"wait --timeout 1s on a long job: exit {rc}")
    rc, out, _ = run("cancel", long_id, "--json", *server)
    check(rc == 0 and json.loads(out)["state"] == "cancelled", "cancel --json")
    rc, _, _ = run("watch", long_id, *server)
    check(rc == 2, f"watch on a cancelled job: exit {rc} (cancelled)")
    rc, _, err = run("cancel", long_id, *server)
    check(rc == 1 and "409" in err, f"cancel again: exit {rc}, the server's words: {err.strip().splitlines()[-1]}")

    rc, out, err = run("fc", "--preset", "ristow1997_quick", "--set", "grains.count=60", "--set",
                       "channel.length=0.02016", "--set", "run.transient_cycles=0", "--set",
                       "run.measured_cycles=1", "--amplitude", "30mm", "--tolerance", "10%",
                       "--max-runs", "12", "--wait", "--json", *server)
    fc_job = json.loads(out)
    check(fc_job["kind"] == "fc_search" and fc_job["request"]["amplitude"] == 0.03
          and fc_job["request"]["tolerance"] == 0.1 and rc == (0 if fc_job["state"] == "succeeded" else 5),
          f"fc --wait --json: {fc_job['state']}, exit {rc}, {fc_job['progress']['runs_done']} runs")

    rc, _, err = run("fc", "--amplitude", "3 parsecs", *server)
    check(rc == 1 and "--amplitude" in err and "parsecs" in err and "cm" in err, f"bad unit: {err.strip()}")
    rc, _, err = run("submit", scene_file, "--amplitude", "3cm", "--frequency", "-1", *server)
    check(rc == 1 and "--frequency" in err, "a negative frequency is refused by the client")
    bad = dict(small_scene(), grains={"count": -5})
    json.dump(bad, open(os.path.join(tmp, "bad.json"), "w"))
    rc, _, err = run("submit", os.path.join(tmp, "bad.json"), *server)
    check(rc == 1 and "scene.grains.count" in err, f"the server's field error is shown: {err.strip().splitlines()[-1]}")

    rc, out, _ = run("server", "status", "--json", *server)
    check(rc == 0 and json.loads(out)["workers"] == 2, "server status --json")
    rc, out, _ = run("jobs", "--json", env={"GRANLAB_SERVER": f"http://127.0.0.1:{d.port}"})
    check(rc == 0, "GRANLAB_SERVER is used when --server is not given")
    rc, out, _ = run("help", "exit-codes")
    check(rc == 0 and "3  wait --timeout" in out, "help exit-codes")
finally:
    d.stop()
# A daemon that wants a token: without it exit 4, with --token-file or GRANLAB_TOKEN_FILE it works.
token_file = os.path.join(tmp, "token")
open(token_file, "w").write("lab-token-123\n")
d2 = Daemon(build, extra_args=["--token-file", token_file]).start()
server2 = ["--server", f"http://127.0.0.1:{d2.port}"]
try:
    rc, _, err = run("jobs", *server2)
    check(rc == 4 and "401" in err, f"no token: exit {rc} (auth refused)")
    rc, _, _ = run("jobs", "--token-file", token_file, *server2)
    check(rc == 0, "--token-file: accepted")
    rc, _, _ = run("jobs", *server2, env={"GRANLAB_TOKEN_FILE": token_file})
    check(rc == 0, "GRANLAB_TOKEN_FILE: accepted")
finally:
    d2.stop()

rc, _, err = run("jobs", *server)
check(rc == 1 and "no granlabd at" in err and err.count("\n") == 1, f"a stopped daemon: one line: {err.strip()}")
finish()
