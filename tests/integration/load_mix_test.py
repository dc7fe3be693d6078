"""bench/http_load_mix.sh at CI size (5 s, 16 connections; the full size, 60 s and 64, is in
docs/PERFORMANCE.md): reads, submissions and long polls while both workers compute. No
socket error, no 5xx, only the answers the API promises, every long poll answered. One
ctest entry:
    python3 -m pytest -c tests/pytest.ini tests/integration/load_mix_test.py --build-dir BUILD"""
import json
import os
import subprocess

import pytest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "bench", "http_load_mix.sh")


@pytest.fixture(scope="class")
def load(build_dir):
    p = subprocess.run([SCRIPT, build_dir, "5", "16"], capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stdout + p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


class TestLoadMix:
    def test_no_socket_error_and_no_5xx(self, load):
        assert load["socket_errors"] == 0, load
        assert not [s for s in load["statuses"] if int(s) >= 500], load

    def test_only_the_answers_the_api_promises(self, load):
        assert set(load["statuses"]) <= {"200", "202", "429"}, load
        assert load["statuses"].get("202", 0) > 0 and load["requests"] > 1000, load

    def test_every_long_poll_is_answered(self, load):
        assert load["long_polls"] >= 8 and load["long_polls_not_200"] == 0, load
