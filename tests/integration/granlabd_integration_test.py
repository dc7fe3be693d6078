"""granlabd end to end: a real daemon on an ephemeral port and a temporary database, driven
over HTTP. Submit, follow, fetch results and series (also straight from SQLite), cancel,
stop with SIGTERM and restart (queued and interrupted jobs come back), 50 clients at once,
limits, keep-alive and configuration precedence.
    granlabd_integration_test.py BUILD_DIR"""
import http.client
import json
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "cli"))
from cli_check import check, finish  # noqa: E402
from daemon_process import Daemon, small_scene  # noqa: E402

build = sys.argv[1]


def submit(d, body):
    status, job, r = d.request("POST", "/v1/jobs", body)
    assert status == 202, (status, job)
    return job["id"], r.getheader("Location")


def lifecycle(d):
    job_id, location = submit(d, {"kind": "run", "scene": small_scene()})
    check(location == f"/v1/jobs/{job_id}", f"POST /v1/jobs: 202 with Location {location}")
    job = d.wait_job(job_id)
    check(job["state"] == "succeeded", f"run job followed by long poll to {job['state']}")
    check(job["progress"]["runs_done"] == 1 and job["progress"]["steps_done"] > 0,
          f"progress at the end: {job['progress']['runs_done']} run, {job['progress']['steps_done']:.0f} steps")
    result = d.get(f"/v1/jobs/{job_id}/result")
    check(result["run"]["e_kin"]["value"] > 0 and result["cost"]["cpu_seconds"] > 0,
          "result: E_kin and the cost")
    run = d.get(f"/v1/jobs/{job_id}/runs")["runs"][0]
    series = d.get(f"/v1/runs/{run['id']}/series?quantity=e_kin,t_gran")
    db = sqlite3.connect(f"file:{d.database}?mode=ro", uri=True)
    rows = db.execute("SELECT step, e_kin FROM samples WHERE run_id = ? ORDER BY step",
                      (run["id"],)).fetchall()
    check(series["count"] == len(rows) > 50, f"series: {series['count']} samples over HTTP, "
          f"{len(rows)} rows in the samples table")
    check(series["columns"]["e_kin"] == [r[1] for r in rows], "series values equal the SQL rows")
    cycles = db.execute("SELECT count(*) FROM cycle_averages WHERE run_id = ?", (run["id"],)).fetchone()[0]
    check(cycles >= 1, f"cycle averages stored: {cycles}")
    status, csv, r = d.request("GET", f"/v1/runs/{run['id']}/series?format=csv&every=10")
    check(status == 200 and r.getheader("Content-Type") == "text/csv" and csv.startswith("step,time,e_kin,t_gran\n"),
          "series as CSV")
    events = db.execute("SELECT state FROM job_events WHERE job_id = ? ORDER BY id", (job_id,)).fetchall()
    check([e[0] for e in events] == ["queued", "running", "running", "succeeded"],
          f"job_events (accepted, started, run ended, succeeded): {events}")
    db.close()


def errors(d):
    status, p, r = d.request("POST", "/v1/jobs", {"kind": "sweep", "scene": small_scene(),
                                                   "amplitudes": [0.03], "frequencies": [2, "x"]})
    check(status == 422 and r.getheader("Content-Type") == "application/problem+json"
          and p["errors"][0]["path"] == "frequencies[1]", f"422 names frequencies[1]: {p.get('detail')}")
    # A body over the limit is refused from its Content-Length, before it is read.
    with socket.create_connection(("127.0.0.1", d.port), timeout=10) as s:
        s.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  b"Content-Length: 2097152\r\n\r\n{")
        reply = s.recv(4096).decode(errors="replace")
    check(reply.startswith("HTTP/1.1 413"), f"a 2 MiB body is refused: {reply.splitlines()[0]}")
    status, p, _ = d.request("GET", "/v1/jobs/999")
    check(status == 404 and "999" in p["detail"], "unknown job: 404 naming it")
    # Keep-alive: several requests on one connection.
    c = http.client.HTTPConnection("127.0.0.1", d.port, timeout=10)
    codes = [d.request("GET", "/v1/health", conn=c)[0] for _ in range(20)]
    check(codes == [200] * 20, "20 requests on one keep-alive connection")
    c.close()
    metrics = d.request("GET", "/metrics")[1]
    check("granlab_workers 2" in metrics and 'granlab_runs{state="succeeded"}' in metrics,
          "metrics in Prometheus text")


def cancel(d):
    job_id, _ = submit(d, {"kind": "run", "scene": small_scene(2.0, measured_cycles=400)})
    deadline = time.time() + 20
    while d.get(f"/v1/jobs/{job_id}")["state"] != "running" and time.time() < deadline:
        time.sleep(0.05)
    t0 = time.time()
    status, job, _ = d.request("POST", f"/v1/jobs/{job_id}/cancel")
    while True:
        m = d.request("GET", "/metrics")[1]
        if "granlab_workers_busy 0" in m or time.time() - t0 > 5:
            break
        time.sleep(0.02)
    dt = time.time() - t0
    check(status == 200 and job["state"] == "cancelled" and dt < 1.0,
          f"cancel reaches the running engine in {dt:.3f} s")


def restart(d):
    # Two long runs occupy both workers, a short one waits behind them.
    long_ids = [submit(d, {"kind": "run", "scene": small_scene(2.0 + 0.01 * i, 400)})[0] for i in (1, 2)]
    short_id, _ = submit(d, {"kind": "run", "scene": small_scene(2.7)})
    deadline = time.time() + 20
    while time.time() < deadline and not all(d.get(f"/v1/jobs/{i}")["state"] == "running" for i in long_ids):
        time.sleep(0.05)
    check(d.get(f"/v1/jobs/{short_id}")["state"] == "queued", "third job queued behind two running")
    t0 = time.time()
    rc = d.stop(signal.SIGTERM)
    check(rc == 0 and time.time() - t0 < 5, f"SIGTERM: exit {rc} in {time.time() - t0:.2f} s")
    db = sqlite3.connect(d.database)
    states = dict(db.execute("SELECT job_id, state FROM runs WHERE job_id IN (?, ?, ?)",
                             (*long_ids, short_id)).fetchall())
    db.close()
    check(all(states[i] == "queued" for i in (*long_ids, short_id)),
          f"after the stop every unfinished run is queued again: {states}")
    d.start()
    deadline = time.time() + 20
    while time.time() < deadline and not all(d.get(f"/v1/jobs/{i}")["state"] == "running" for i in long_ids):
        time.sleep(0.05)
    running = [d.get(f"/v1/jobs/{i}")["state"] for i in long_ids]
    check(running == ["running", "running"], f"after restart the interrupted jobs run again: {running}")
    msgs = [e["message"] for e in d.get(f"/v1/jobs/{long_ids[0]}/events")["events"]]
    check(any("requeued" in m for m in msgs), f"its events tell: {msgs[-2:]}")
    for i in long_ids:
        d.request("POST", f"/v1/jobs/{i}/cancel")
    job = d.wait_job(short_id, timeout=60)
    check(job["state"] == "succeeded", "after restart the queued job ran too")


def crash(d):
    """SIGKILL while a run runs: the next start requeues it."""
    job_id, _ = submit(d, {"kind": "run", "scene": small_scene(2.05, 400)})
    deadline = time.time() + 20
    while d.get(f"/v1/jobs/{job_id}")["state"] != "running" and time.time() < deadline:
        time.sleep(0.05)
    d.stop(signal.SIGKILL)
    d.start()
    job = d.get(f"/v1/jobs/{job_id}")
    msgs = [e["message"] for e in d.get(f"/v1/jobs/{job_id}/events")["events"]]
    check(job["state"] == "running" and "requeued: granlabd restarted while it ran" in msgs,
          f"after SIGKILL the run is requeued at start: {job['state']}")
    d.request("POST", f"/v1/jobs/{job_id}/cancel")


def many_clients(d, n=50):
    ids, lock, errors_seen = {}, threading.Lock(), []

    def client(k):
        try:
            job_id, _ = submit(d, {"kind": "run", "scene": small_scene(3.0 + 0.01 * k)})
            with lock:
                ids[k] = job_id
            deadline = time.time() + 300
            while time.time() < deadline:
                s = d.get(f"/v1/jobs/{job_id}")["state"]
                if s in ("succeeded", "failed", "cancelled"):
                    return
                time.sleep(0.2)
            errors_seen.append(f"client {k}: job {job_id} still {s}")
        except Exception as e:  # noqa: BLE001 - every failure is reported below
            errors_seen.append(f"client {k}: {e!r}")

    t0 = time.time()
    threads = [threading.Thread(target=client, args=(k,)) for k in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    jobs = d.get("/v1/jobs?limit=500")["jobs"]
    mine = [j for j in jobs if j["id"] in set(ids.values())]
    check(not errors_seen, f"{n} concurrent clients without errors {errors_seen[:3]}")
    check(len(set(ids.values())) == n and len(mine) == n and all(j["state"] == "succeeded" for j in mine),
          f"{n} clients, {len(mine)} distinct jobs listed, all succeeded, in {time.time() - t0:.1f} s")


def config_precedence():
    tmp = tempfile.mkdtemp(prefix="granlabd_cfg_")
    cfg = os.path.join(tmp, "granlabd.json")
    json.dump({"workers": 3, "http_threads": 1}, open(cfg, "w"))
    env = dict(os.environ, GRANLAB_WORKERS="4")
    d = Daemon(build, workdir=tmp, workers=None, extra_args=["--config", cfg], env=env).start()
    check(d.get("/v1/health")["workers"] == 4, "GRANLAB_WORKERS overrides the config file")
    d.stop()
    d = Daemon(build, workdir=tmp, workers=5, extra_args=["--config", cfg], env=env).start()
    check(d.get("/v1/health")["workers"] == 5, "--workers overrides the environment")
    d.stop()
    json.dump({"workers": 3, "colour": "red"}, open(cfg, "w"))
    p = subprocess.run([os.path.join(build, "server", "granlabd"), "--config", cfg],
                       capture_output=True, text=True, timeout=10)
    check(p.returncode == 2 and "colour" in p.stderr, f"an unknown config key is refused: {p.stderr.strip()}")


d = Daemon(build).start()
try:
    lifecycle(d)
    errors(d)
    cancel(d)
    restart(d)
    crash(d)
    many_clients(d)
    rc = d.stop()
    check(rc == 0, "clean stop")
finally:
    d.kill()
config_precedence()
finish()
