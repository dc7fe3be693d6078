"""granlabd under crowds and slow clients: past --max-connections a connection is answered
429 with Retry-After (not refused, not hung), and clients that dribble a byte at a time or
park on a long poll cost a connection each, never an I/O thread: with one HTTP thread the
others are still served at once. One daemon for all checks (one ctest entry):
    python3 -m pytest -c tests/pytest.ini tests/integration/connection_limits_test.py --build-dir BUILD"""
import json
import socket
import threading
import time

import pytest

from daemon_process import Daemon, small_scene
from raw_http import read_response

LIMIT = 8


def health_seconds(d):
    t0 = time.time()
    status, _, _ = d.request("GET", "/v1/health")
    assert status == 200
    return time.time() - t0


@pytest.fixture(scope="class")
def daemon(build_dir, tmp_path_factory):
    d = Daemon(build_dir, workdir=str(tmp_path_factory.mktemp("conn")), workers=1,
               extra_args=["--http-threads", "1", "--max-connections", str(LIMIT)], lifetime=300).start()
    yield d
    d.kill()


class TestConnections:
    def test_one_past_the_limit_is_answered_429_with_retry_after(self, daemon):
        idle = [socket.create_connection(("127.0.0.1", daemon.port)) for _ in range(LIMIT)]
        time.sleep(0.3)  # all accepted
        try:
            with socket.create_connection(("127.0.0.1", daemon.port), timeout=5) as s:
                s.sendall(b"GET /v1/jobs HTTP/1.1\r\nHost: x\r\n\r\n")
                t0 = time.time()
                status, headers, body = read_response(s)
                assert time.time() - t0 < 2.5
            assert status == 429, (status, body)
            assert headers.get("retry-after") == "1"
            problem = json.loads(body)
            assert problem["status"] == 429 and "max_connections" in problem["detail"], problem
            assert headers.get("content-type") == "application/problem+json"
        finally:
            for s in idle:
                s.close()
        time.sleep(0.3)  # their sessions end
        assert daemon.request("GET", "/v1/jobs")[0] == 200

    def test_dribbling_and_parked_clients_do_not_hold_up_the_others(self, daemon):
        status, job, _ = daemon.request("POST", "/v1/jobs",
                                        {"kind": "run", "scene": small_scene(2.0, measured_cycles=200)})
        assert status == 202
        stop = threading.Event()
        request = b"GET /v1/presets HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"

        def dribble():  # one byte every 50 ms: a request that takes ~2.5 s to arrive
            with socket.create_connection(("127.0.0.1", daemon.port), timeout=10) as s:
                for b in request:
                    if stop.is_set():
                        return
                    s.send(bytes([b]))
                    time.sleep(0.05)
                assert read_response(s)[0] == 200

        parked = socket.create_connection(("127.0.0.1", daemon.port), timeout=10)
        parked.sendall(f"GET /v1/jobs/{job['id']}/events?after=1000&wait=30 HTTP/1.1\r\nHost: x\r\n\r\n".encode())
        slow = [threading.Thread(target=dribble) for _ in range(LIMIT - 3)]
        for t in slow:
            t.start()
        time.sleep(0.5)
        try:
            times = [health_seconds(daemon) for _ in range(10)]
            assert max(times) < 0.5, times
        finally:
            stop.set()
            for t in slow:
                t.join()
            parked.close()
            daemon.request("POST", f"/v1/jobs/{job['id']}/cancel")
