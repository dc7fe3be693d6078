"""The corpus of malformed and hostile requests (tests/data/http_corpus, written by its
make_corpus.py) against a live granlabd, over raw sockets: each request gets the status its
file name says, as a problem+json body, and afterwards the daemon is healthy, has stored no
job, and its database passes PRAGMA integrity_check. One ctest entry:
    python3 -m pytest -c tests/pytest.ini tests/integration/hostile_requests_test.py --build-dir BUILD"""
import json
import os
import socket
import sqlite3

import pytest

from daemon_process import Daemon

CORPUS = os.path.join(os.path.dirname(__file__), "..", "data", "http_corpus")
FILES = sorted(f for f in os.listdir(CORPUS) if f.endswith(".http"))


def exchange(port, data):
    """Sends one raw request; returns (status, headers, body) of the answer."""
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        try:
            s.sendall(data)
        except (BrokenPipeError, ConnectionResetError):
            pass  # refused before it was all sent: the answer is still there to read
        reply = b""
        try:
            while True:
                chunk = s.recv(65536)
                if not chunk:
                    break
                reply += chunk
        except ConnectionResetError:
            pass
    head, _, body = reply.partition(b"\r\n\r\n")
    lines = head.decode(errors="replace").split("\r\n")
    assert lines[0].startswith("HTTP/1.1 "), reply[:200]
    headers = {k.strip().lower(): v.strip() for k, v in (h.split(":", 1) for h in lines[1:])}
    return int(lines[0].split()[1]), headers, body


@pytest.fixture(scope="class")
def daemon(build_dir, tmp_path_factory):
    d = Daemon(build_dir, workdir=str(tmp_path_factory.mktemp("hostile")), workers=1).start()
    yield d
    d.kill()


class TestHostileCorpus:
    def test_the_corpus_holds_at_least_100_requests(self):
        assert len(FILES) >= 100, len(FILES)

    @pytest.mark.parametrize("name", FILES)
    def test_each_gets_its_4xx_as_problem_json(self, daemon, name):
        with open(os.path.join(CORPUS, name), "rb") as f:
            data = f.read()
        want = int(name.split("-")[0])
        status, headers, body = exchange(daemon.port, data)
        assert status == want, (status, body[:300])
        assert headers.get("content-type") == "application/problem+json", headers
        problem = json.loads(body)
        assert problem["status"] == want and problem["title"] and problem["detail"], problem

    def test_afterwards_healthy_with_nothing_stored_and_an_intact_database(self, daemon):
        assert daemon.get("/v1/health")["ready"] is True
        assert daemon.get("/v1/jobs")["jobs"] == []
        db = sqlite3.connect(f"file:{daemon.database}?mode=ro", uri=True)
        try:
            assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
            assert db.execute("SELECT count(*) FROM runs").fetchone()[0] == 0
        finally:
            db.close()
        assert daemon.proc.poll() is None
