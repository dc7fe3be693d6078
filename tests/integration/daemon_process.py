"""A real granlabd for integration tests: loopback, an ephemeral port, a temporary database,
and a watchdog timer so a test that hangs cannot leave the daemon running."""
import http.client
import json
import os
import signal
import sqlite3
import subprocess
import tempfile
import threading
import time

from openapi_schema import check_response


class Daemon:
    def __init__(self, build_dir, workdir=None, workers=2, extra_args=(), env=None, lifetime=600):
        self.binary = os.path.join(build_dir, "server", "granlabd")
        self.dir = workdir or tempfile.mkdtemp(prefix="granlabd_it_")
        self.database = os.path.join(self.dir, "granlab.db")
        self.workers = workers
        self.extra_args = list(extra_args)
        self.env = env
        self.lifetime = lifetime
        self.proc = None
        self.port = None

    def start(self, port=0):
        """`port` 0: an ephemeral one; a daemon restarted with its old port keeps its address."""
        port_file = os.path.join(self.dir, "port")
        if os.path.exists(port_file):
            os.remove(port_file)
        self.log = open(os.path.join(self.dir, "granlabd.log"), "ab")
        args = [self.binary, "--bind", "127.0.0.1", "--port", str(port), "--port-file", port_file,
                "--database", self.database] + self.extra_args
        if self.workers is not None:
            args += ["--workers", str(self.workers)]
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=self.log,
                                     env=self.env if self.env is not None else os.environ.copy())
        # Stops by itself: whatever happens to the test, the daemon dies after `lifetime` s.
        self.timer = threading.Timer(self.lifetime, self.kill)
        self.timer.daemon = True
        self.timer.start()
        deadline = time.time() + 20
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"granlabd exited with {self.proc.returncode}: {self.log_text()}")
            if os.path.exists(port_file) and open(port_file).read().strip():
                self.port = int(open(port_file).read())
                return self
            time.sleep(0.05)
        raise RuntimeError("granlabd did not start: " + self.log_text())

    def stop(self, sig=signal.SIGTERM, timeout=30):
        self.proc.send_signal(sig)
        rc = self.proc.wait(timeout)
        self.timer.cancel()
        return rc

    def kill(self):
        if self.proc and self.proc.poll() is None:
            self.proc.kill()

    def log_text(self):
        with open(os.path.join(self.dir, "granlabd.log"), "rb") as f:
            return f.read().decode(errors="replace")

    def request(self, method, path, body=None, headers=None, conn=None):
        """One request; the answer is checked against openapi.json before it is returned."""
        c = conn or http.client.HTTPConnection("127.0.0.1", self.port, timeout=90)
        h = dict(headers or {})
        data = None
        if body is not None:
            data = body if isinstance(body, (bytes, str)) else json.dumps(body)
            h.setdefault("Content-Type", "application/json")
        c.request(method, path, body=data, headers=h)
        r = c.getresponse()
        raw = r.read()
        if conn is None:
            c.close()
        ctype = r.getheader("Content-Type", "")
        payload = json.loads(raw) if "json" in ctype and raw else raw.decode()
        check_response(method, path, r.status, ctype, payload)
        return r.status, payload, r

    def get(self, path):
        return self.request("GET", path)[1]

    def wait_job(self, job_id, timeout=120):
        """Follows a job by long poll on its events until it ends; returns the job body."""
        after, deadline = 0, time.time() + timeout
        while time.time() < deadline:
            status, body, _ = self.request("GET", f"/v1/jobs/{job_id}/events?after={after}&wait=5")
            assert status == 200, body
            after = body["last_event_id"]
            if body["job"]["state"] in ("succeeded", "failed", "cancelled"):
                return body["job"]
        raise TimeoutError(f"job {job_id} still {body['job']['state']} after {timeout} s")


def rows(database, sql, *args):
    """A query on a test daemon's SQLite file, read-only (the daemon may be writing)."""
    db = sqlite3.connect(f"file:{database}?mode=ro", uri=True)
    try:
        return db.execute(sql, args).fetchall()
    finally:
        db.close()


def small_scene(frequency=2.0, measured_cycles=1):
    return {"preset": "ristow1997", "grains": {"count": 60}, "channel": {"length": 0.02016},
            "contact": {"kn": 1e4}, "integrator": {"kind": "verlet"},
            "drive": {"amplitude": 0.03, "frequency": frequency},
            "run": {"transient_cycles": 0, "measured_cycles": measured_cycles}}
