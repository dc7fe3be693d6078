"""bench/window_compare.py on the 60-grain smoke layer: both damping models at six frequencies
with granlab-sim, f_c of each over its own window and over the other's, and a rerun that
simulates nothing (12 short runs).
One ctest entry (window_compare.TestWindowCompare):
    python3 -m pytest -c tests/pytest.ini tests/cli/window_compare_test.py --build-dir BUILD"""
import os
import re
import subprocess
import sys

import pytest

here = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(here, "..", "..", "bench", "window_compare.py")
FC = r"(\d\.\d{4}) ± \d\.\d{4}"


def run_tool(build_dir, cache):
    return subprocess.run([sys.executable, TOOL, build_dir, "--smoke", "--transient", "0",
                           "--measured", "1", "--cache", cache],
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def runs(build_dir, tmp_path_factory):
    cache = str(tmp_path_factory.mktemp("window") / "cache.json")
    return run_tool(build_dir, cache), run_tool(build_dir, cache)


class TestWindowCompare:
    """One ctest entry: the 12 runs are simulated once for all three checks."""

    def test_table_gives_both_fc_over_their_own_windows(self, runs):
        first = runs[0]
        assert first.returncode == 0, first.stderr
        row = next(l for l in first.stdout.splitlines() if l.startswith("| each its own"))
        assert len(re.findall(FC, row)) == 2 and "Hz, " in row, row

    def test_each_models_window_is_applied_to_the_other(self, runs):
        rows = [l for l in runs[0].stdout.splitlines() if "'s window |" in l]
        assert len(rows) == 2 and all(len(re.findall(FC, r)) == 2 for r in rows), runs[0].stdout

    def test_rerun_simulates_nothing_and_prints_the_same_table(self, runs):
        first, second = runs
        assert second.returncode == 0, second.stderr
        assert "s CPU" not in second.stderr, second.stderr  # one line per simulated run
        assert second.stdout == first.stdout
