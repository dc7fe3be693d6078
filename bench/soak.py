#!/usr/bin/python3
"""A lab server's hour (issue 41): mixed load on one granlabd, restarted every few minutes.

  bench/soak.py BUILD [--minutes 60] [--restart-every 300] [--backup-every 600] [--out DIR]

Three users (named tokens, role submit) submit small runs and sweeps, each following its
jobs by long polls; a dashboard reader polls the job list, /metrics and the page; an admin
backs up every --backup-every seconds (the copy's integrity checked) and prunes once, half way.
granlabd is stopped (SIGTERM) and started again every --restart-every seconds on the same port
and database: running runs are checkpointed and continue. Recorded every 10 s: the daemon's
RSS and open file descriptors. At the end, submissions stop, every job is waited for, and the
database's size is set beside what docs/deploy.md's bytes per run and per sample predict.
Prints one JSON summary (also DIR/soak.json); a request answered 5xx, or a 4xx other than the
ones provoked on purpose, is an error. Connections refused while the daemon restarts are
counted apart and retried.
"""
import argparse
import http.client
import json
import os
import random
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

BYTES_PER_SAMPLE, BYTES_PER_RUN = 85, 8300  # docs/deploy.md, "Sizing the disk"


def small_scene(frequency):
    return {"preset": "ristow1997", "grains": {"count": 40}, "channel": {"length": 0.0168},
            "contact": {"kn": 1e4}, "integrator": {"kind": "verlet", "steps_per_contact": 25},
            "drive": {"amplitude": 0.01, "frequency": frequency},
            "run": {"transient_cycles": 1, "measured_cycles": 4, "samples_per_cycle": 50}}


class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.counts = {}
        self.errors = []

    def add(self, key, n=1):
        with self.lock:
            self.counts[key] = self.counts.get(key, 0) + n

    def error(self, text):
        with self.lock:
            self.errors.append(text)
            self.counts["errors"] = self.counts.get("errors", 0) + 1


class Daemon:
    def __init__(self, build, work, port):
        # A copy: a rebuild of BUILD during the soak must not change the binary it restarts.
        self.binary = os.path.join(work, "granlabd")
        shutil.copy2(os.path.join(build, "server", "granlabd"), self.binary)
        self.work, self.port = work, port
        self.proc = None
        self.lives = []  # per process: start, end, rss and fds samples

    def start(self):
        log = open(os.path.join(self.work, "granlabd.log"), "a")
        self.proc = subprocess.Popen(
            ["nice", "-n", "15", self.binary, "--database", os.path.join(self.work, "db.sqlite"),
             "--port", str(self.port), "--workers", "2", "--checkpoint-interval", "5",
             "--token-file", os.path.join(self.work, "tokens")], stdout=log, stderr=subprocess.STDOUT)
        self.lives.append({"pid": self.proc.pid, "started": time.time(), "samples": []})
        for _ in range(300):
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.2).close()
                return
            except OSError:
                time.sleep(0.1)
        sys.exit("granlabd did not start; see " + log.name)

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        self.proc.wait(timeout=120)
        self.lives[-1]["ended"] = time.time()
        self.lives[-1]["exit"] = self.proc.returncode

    def sample(self):
        pid = self.proc.pid
        try:
            rss = next(int(l.split()[1]) for l in open("/proc/%d/status" % pid) if l.startswith("VmRSS"))
            fds = len(os.listdir("/proc/%d/fd" % pid))
        except (OSError, StopIteration):
            return
        self.lives[-1]["samples"].append((round(time.time() - self.lives[-1]["started"], 1), rss, fds))


class Api:
    def __init__(self, port, token, tally, restarting):
        self.base = "http://127.0.0.1:%d" % port
        self.token, self.tally, self.restarting = token, tally, restarting

    def call(self, method, path, body=None, expect=(200, 202), timeout=120, raw=False):
        """The answer's body (JSON unless raw); retried while the daemon restarts."""
        for attempt in range(600):
            req = urllib.request.Request(self.base + path, method=method,
                                         data=None if body is None else json.dumps(body).encode())
            req.add_header("Content-Type", "application/json")
            req.add_header("Authorization", "Bearer " + self.token)
            try:
                with urllib.request.urlopen(req, timeout=timeout) as r:
                    self.tally.add("requests")
                    data = r.read()
                    return data if raw else json.loads(data or b"null")
            except urllib.error.HTTPError as e:
                self.tally.add("requests")
                text = e.read().decode(errors="replace")
                if e.code in expect:
                    self.tally.add("expected_%d" % e.code)
                    return None
                self.tally.error("%s %s: %d %s" % (method, path, e.code, text[:300]))
                return None
            except (urllib.error.URLError, ConnectionError, socket.timeout, TimeoutError,
                    http.client.HTTPException):
                # Refused or reset while granlabd restarts: counted apart, tried again.
                self.tally.add("refused_while_restarting" if self.restarting.is_set() or attempt else "refused")
                time.sleep(0.5)
        self.tally.error("%s %s: no answer for 5 minutes" % (method, path))
        return None


def user_loop(api, name, stop, jobs, tally, rng):
    """Submit a run or a 3-point sweep every ~20 s and follow it by long polls until it ends."""
    while not stop.is_set():
        if rng.random() < 0.5:
            body = {"kind": "run", "scene": small_scene(round(rng.uniform(2, 8), 4))}
        else:
            f = round(rng.uniform(2, 6), 4)
            body = {"kind": "sweep", "scene": small_scene(f), "amplitudes": [0.01],
                    "frequencies": [f, round(f + 0.5, 4), round(f + 1.0, 4)]}
        job = api.call("POST", "/v1/jobs", body)
        if not job:
            time.sleep(5)
            continue
        tally.add("submitted")
        jobs.append((name, job["id"]))
        # A provoked refusal now and then: a 422 naming the field, as expected.
        if rng.random() < 0.1:
            api.call("POST", "/v1/jobs", {"kind": "run", "scene": {"grains": {"count": -1}}}, expect=(422,))
        last = 0
        while True:
            r = api.call("GET", "/v1/jobs/%d/events?after=%d&wait=30" % (job["id"], last))
            if r is None:
                break
            tally.add("long_polls")
            last = r["last_event_id"]
            if r["job"]["state"] in ("succeeded", "failed", "cancelled"):
                break
        stop.wait(rng.uniform(5, 20))


def dashboard_loop(api, stop, tally):
    while not stop.is_set():
        api.call("GET", "/", raw=True)
        api.call("GET", "/v1/jobs?limit=50")
        api.call("GET", "/metrics", raw=True)
        tally.add("dashboard_refreshes")
        stop.wait(5)


def backup_once(api, work, tally):
    t0 = time.time()
    data = api.call("POST", "/v1/admin/backup", raw=True, timeout=600)
    if data is None:
        return
    path = os.path.join(work, "backup.sqlite")
    with open(path, "wb") as f:
        f.write(data)
    with sqlite3.connect(path) as c:
        ok = c.execute("PRAGMA integrity_check").fetchone()[0]
    os.remove(path)
    tally.add("backups")
    if ok != "ok":
        tally.error("backup integrity_check: " + ok)
    tally.counts.setdefault("backup_seconds", []).append(round(time.time() - t0, 2))
    tally.counts.setdefault("backup_bytes", []).append(len(data))


def database_figures(path):
    with sqlite3.connect("file:%s?mode=ro" % path, uri=True) as c:
        one = lambda sql: c.execute(sql).fetchone()[0]
        pages, size, free = one("PRAGMA page_count"), one("PRAGMA page_size"), one("PRAGMA freelist_count")
        runs, samples = one("SELECT count(*) FROM runs"), one("SELECT count(*) FROM samples")
        states = dict(c.execute("SELECT state, count(*) FROM jobs GROUP BY state").fetchall())
        audit = dict(c.execute("SELECT action, count(*) FROM audit_log GROUP BY action").fetchall())
    used = (pages - free) * size
    predicted = runs * BYTES_PER_RUN + samples * BYTES_PER_SAMPLE
    return {"bytes": pages * size, "bytes_in_use": used, "runs": runs, "samples": samples,
            "predicted_bytes": predicted, "in_use_over_predicted": round(used / predicted, 3),
            "jobs_by_state": states, "audit_entries": audit}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--minutes", type=float, default=60)
    ap.add_argument("--restart-every", type=float, default=300)
    ap.add_argument("--backup-every", type=float, default=600)
    ap.add_argument("--out", default="var/soak")
    a = ap.parse_args()
    work = os.path.abspath(a.out)
    if os.path.exists(os.path.join(work, "db.sqlite")):
        sys.exit(work + "/db.sqlite exists: give a fresh --out")
    os.makedirs(work, exist_ok=True)
    granlabd = os.path.join(a.build, "server", "granlabd")
    tokens = {}
    for name, role in (("alice", "submit"), ("bob", "submit"), ("carol", "submit"), ("root", "admin")):
        out = subprocess.run([granlabd, "--token-file", os.path.join(work, "tokens"), "--add-token", name, role],
                             check=True, capture_output=True, text=True).stdout
        tokens[name] = out.strip()
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()

    tally, stop, restarting = Tally(), threading.Event(), threading.Event()
    daemon = Daemon(a.build, work, port)
    daemon.start()
    jobs = []
    rng = random.Random(41)
    threads = [threading.Thread(target=user_loop, daemon=True,
                                args=(Api(port, tokens[n], tally, restarting), n, stop, jobs, tally,
                                      random.Random(rng.random())))
               for n in ("alice", "bob", "carol")]
    threads.append(threading.Thread(target=dashboard_loop, daemon=True,
                                    args=(Api(port, tokens["root"], tally, restarting), stop, tally)))
    for t in threads:
        t.start()
    admin = Api(port, tokens["root"], tally, restarting)
    t0 = time.time()
    end = t0 + 60 * a.minutes
    next_restart, next_backup, pruned = t0 + a.restart_every, t0 + a.backup_every, False
    while time.time() < end:
        time.sleep(10)
        daemon.sample()
        now = time.time()
        if now >= next_backup:
            backup_once(admin, work, tally)
            next_backup += a.backup_every
        if not pruned and now >= t0 + 30 * a.minutes:
            r = admin.call("POST", "/v1/admin/prune", {"samples_older_than_seconds": 600}, timeout=600)
            tally.counts["prune"] = r
            pruned = True
        if now >= next_restart:
            restarting.set()
            daemon.stop()
            daemon.start()
            restarting.clear()
            tally.add("restarts")
            next_restart += a.restart_every
    stop.set()
    for t in threads:
        t.join(timeout=900)
    # Every job submitted must end, and end succeeded.
    deadline = time.time() + 1800
    states = {}
    for name, job in jobs:
        while time.time() < deadline:
            j = admin.call("GET", "/v1/jobs/%d" % job)
            if j and j["state"] in ("succeeded", "failed", "cancelled"):
                states[j["state"]] = states.get(j["state"], 0) + 1
                if j["state"] != "succeeded":
                    tally.error("job %d of %s ended %s: %s" % (job, name, j["state"], j.get("error", "")))
                break
            time.sleep(2)
    daemon.sample()
    daemon.stop()
    lives = []
    for life in daemon.lives:
        smp = life["samples"]
        lives.append({"pid": life["pid"], "seconds": round(life.get("ended", time.time()) - life["started"]),
                      "exit": life.get("exit"),
                      "rss_kb_first": smp[0][1] if smp else None, "rss_kb_last": smp[-1][1] if smp else None,
                      "rss_kb_max": max((x[1] for x in smp), default=None),
                      "fds_first": smp[0][2] if smp else None, "fds_last": smp[-1][2] if smp else None,
                      "fds_max": max((x[2] for x in smp), default=None)})
    summary = {"minutes": a.minutes, "restart_every_s": a.restart_every, "backup_every_s": a.backup_every,
               "jobs_submitted": len(jobs), "jobs_ended": states, "tally": tally.counts,
               "errors": tally.errors[:50], "lives": lives,
               "database": database_figures(os.path.join(work, "db.sqlite"))}
    with open(os.path.join(work, "soak.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(json.dumps(summary, indent=1))
    return 0 if not tally.errors and states.get("succeeded", 0) == len(jobs) else 1


if __name__ == "__main__":
    sys.exit(main())
