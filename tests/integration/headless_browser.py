"""Headless Chromium driven over the W3C WebDriver protocol (Debian's chromium-driver), with
nothing but the standard library: start chromedriver on a free loopback port, open a session,
load pages, run scripts, read the console, take screenshots. It stops itself after `lifetime`."""
import base64
import json
import os
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import urllib.error
import urllib.request


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Browser:
    def __init__(self, width=1400, height=1000, lifetime=600):
        self.driver = shutil.which("chromedriver")
        if not self.driver:
            raise RuntimeError("chromedriver is not installed (deploy/install-deps.sh installs "
                               "chromium and chromium-driver)")
        self.port = free_port()
        self.profile = tempfile.mkdtemp(prefix="granlab_chromium_")
        self.proc = subprocess.Popen([self.driver, f"--port={self.port}", "--allowed-ips=127.0.0.1"],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.timer = threading.Timer(lifetime, self.proc.kill)
        self.timer.daemon = True
        self.timer.start()
        try:
            self._start_session(width, height)
        except BaseException:  # no chromedriver or profile left behind by a failed start
            self.proc.kill()
            self.proc.wait()
            self.timer.cancel()
            shutil.rmtree(self.profile, ignore_errors=True)
            raise

    def _start_session(self, width, height):
        deadline = time.time() + 20
        while True:
            try:
                self._call("GET", "/status")
                break
            except (urllib.error.URLError, ConnectionError):
                if time.time() > deadline:
                    raise RuntimeError("chromedriver did not start")
                time.sleep(0.1)
        args = ["--headless=new", f"--window-size={width},{height}", "--disable-gpu",
                f"--user-data-dir={self.profile}", "--no-first-run"]
        if os.geteuid() == 0:
            args.append("--no-sandbox")  # Chromium refuses to run as root with its sandbox
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"args": args},
            "goog:loggingPrefs": {"browser": "ALL"}}}}
        self.session = self._call("POST", "/session", caps)["value"]["sessionId"]

    def _call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}", data=data,
                                     method=method, headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=120) as r:
                return json.loads(r.read())
        except urllib.error.HTTPError as e:
            raise RuntimeError(f"WebDriver {method} {path}: {e.read().decode()}") from None

    def _session(self, method, path, body=None):
        return self._call(method, f"/session/{self.session}{path}", body)["value"]

    def open(self, url):
        self._session("POST", "/url", {"url": url})

    def run(self, script, *args):
        """The value of a function body run in the page (`return ...`)."""
        return self._session("POST", "/execute/sync", {"script": script, "args": list(args)})

    def wait_for(self, script, timeout=60, what="the page"):
        """Polls `script` until it returns a truthy value; returns it."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            v = self.run(script)
            if v:
                return v
            time.sleep(0.2)
        raise TimeoutError(f"{what}: not true after {timeout} s: {script}")

    def console(self):
        """The browser console's entries since the last call (level, message)."""
        return self._session("POST", "/se/log", {"type": "browser"})

    def screenshot(self, path):
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        with open(path, "wb") as f:
            f.write(base64.b64decode(self._session("GET", "/screenshot")))

    def close(self):
        try:
            self._call("DELETE", f"/session/{self.session}")
        finally:
            self.proc.kill()
            self.proc.wait()
            self.timer.cancel()
            shutil.rmtree(self.profile, ignore_errors=True)
