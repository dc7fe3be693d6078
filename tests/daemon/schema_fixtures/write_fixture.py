#!/usr/bin/python3
"""Writes one schema fixture: runs an old granlabd on a fresh database, submits the jobs that
version can take, and leaves the file as that version wrote it.

  write_fixture.py GRANLABD SCHEMA OUT.sqlite

The jobs are small (40 grains, soft springs) so that an unoptimised old build writes them in a
minute. Each schema version adds jobs for what it introduced (make_fixtures.sh names them), so
that every table of that version has rows: settled layers (2), a checkpointed run in flight
(3), a chained sweep and its end states (4), frames (6), a spring scene's layer (7), owners (11).
"""
import contextlib
import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

SCENE = {
    "preset": "ristow1997",
    "grains": {"count": 40},
    "channel": {"length": 0.0168},
    "contact": {"kn": 1e4},
    "integrator": {"kind": "verlet", "steps_per_contact": 25},
    "drive": {"amplitude": 0.01, "frequency": 5.0},
    "run": {"transient_cycles": 0, "measured_cycles": 2, "samples_per_cycle": 20},
}


def scene(**changes):
    s = json.loads(json.dumps(SCENE))
    for path, value in changes.items():
        node = s
        keys = path.split("__")
        for k in keys[:-1]:
            node = node.setdefault(k, {})
        node[keys[-1]] = value
    return s


class Daemon:
    def __init__(self, binary, work, schema):
        self.work, self.schema = work, schema
        self.token = None
        args = [binary, "--database", os.path.join(work, "db.sqlite"), "--port", "0",
                "--port-file", os.path.join(work, "port"), "--workers", "1"]
        if schema >= 3:
            args += ["--config", self._config()]
        if schema >= 11:
            args += ["--token-file", os.path.join(work, "tokens")]
        self.proc = subprocess.Popen(args, stdout=open(os.path.join(work, "log"), "w"),
                                     stderr=subprocess.STDOUT)
        for _ in range(600):
            if os.path.exists(os.path.join(work, "port")) and open(os.path.join(work, "port")).read().strip():
                break
            if self.proc.poll() is not None:
                sys.exit("granlabd exited: " + open(os.path.join(work, "log")).read())
            time.sleep(0.1)
        self.base = "http://127.0.0.1:" + open(os.path.join(work, "port")).read().strip()

    def _config(self):
        path = os.path.join(self.work, "config.json")
        json.dump({"checkpoint_interval": 0.5}, open(path, "w"))
        return path

    def call(self, method, path, body=None, token=None):
        req = urllib.request.Request(self.base + path, method=method,
                                     data=None if body is None else json.dumps(body).encode())
        req.add_header("Content-Type", "application/json")
        if token or self.token:
            req.add_header("Authorization", "Bearer " + (token or self.token))
        try:
            with urllib.request.urlopen(req, timeout=60) as r:
                return json.loads(r.read() or b"null")
        except urllib.error.HTTPError as e:
            sys.exit("%s %s: %d %s" % (method, path, e.code, e.read().decode()))

    def submit(self, body, token=None):
        return self.call("POST", "/v1/jobs", body, token)["id"]

    def wait(self, job, token=None, timeout=900):
        end = time.time() + timeout
        while time.time() < end:
            state = self.call("GET", "/v1/jobs/%d" % job, token=token)["state"]
            if state in ("succeeded", "failed", "cancelled"):
                return state
            time.sleep(0.2)
        sys.exit("job %d did not end within %d s" % (job, timeout))

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        self.proc.wait(timeout=120)


def add_tokens(binary, work):
    tokens = {}
    path = os.path.join(work, "tokens")
    for name, role in (("alice", "admin"), ("bob", "submit")):
        out = subprocess.run([binary, "--token-file", path, "--add-token", name, role],
                             check=True, capture_output=True, text=True).stdout
        tokens[name] = out.strip().split()[-1]
    os.chmod(path, 0o600)
    return tokens


def main():
    binary, schema, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    work = tempfile.mkdtemp(prefix="granlab-fixture-")
    tokens = add_tokens(binary, work) if schema >= 11 else {}
    d = Daemon(binary, work, schema)
    alice, bob = tokens.get("alice"), tokens.get("bob")
    d.token = alice

    ended = [d.submit({"kind": "run", "scene": scene()}, alice)]
    ended.append(d.submit({"kind": "sweep", "scene": scene(), "amplitudes": [0.01],
                           "frequencies": [4.0, 6.0]}, bob))
    # A watchdog stop: settling is given far less time than it needs.
    ended.append(d.submit({"kind": "run", "scene": scene(settle__max_time=1e-3)}, bob))
    if schema >= 4:
        ended.append(d.submit({"kind": "sweep", "scene": scene(), "amplitudes": [0.01],
                               "frequencies": [6.0, 4.0], "chain": True}))
    if schema >= 6:
        ended.append(d.submit({"kind": "run", "scene": scene(output={"snapshots": {"every_cycles": 1}})}))
    if schema >= 7:
        ended.append(d.submit({"kind": "run", "scene": scene(friction__model="spring")}))
    for job in ended:
        d.wait(job)

    cancelled = d.submit({"kind": "run", "scene": scene(run__measured_cycles=10000)}, bob)
    time.sleep(1.0)
    d.call("POST", "/v1/jobs/%d/cancel" % cancelled, {}, bob)
    d.wait(cancelled)

    # A run in flight when the daemon stops: from schema 3 it has a checkpoint.
    flying = d.submit({"kind": "run", "scene": scene(run__measured_cycles=10000)}, bob)
    db = os.path.join(work, "db.sqlite")
    end = time.time() + 120
    while schema >= 3 and time.time() < end:
        with contextlib.closing(sqlite3.connect("file:%s?mode=ro" % db, uri=True)) as c:
            found = c.execute("SELECT count(*) FROM run_checkpoints").fetchone()[0]
        if found:
            break
        time.sleep(0.2)
    d.stop()

    # One file, as written: only the journal mode changes, so that no -wal file is needed.
    with contextlib.closing(sqlite3.connect(db)) as c:
        version = c.execute("SELECT version FROM schema_version").fetchone()[0]
        if version != schema:
            sys.exit("the database says schema %d, not %d" % (version, schema))
        c.execute("PRAGMA journal_mode=DELETE")
    shutil.copyfile(db, out)
    shutil.rmtree(work)
    print("schema %d: %s, %d bytes, jobs %s, in flight %d" %
          (schema, out, os.path.getsize(out), ended + [cancelled], flying))


if __name__ == "__main__":
    main()
