"""bench/accuracy_study.py --only: one setting re-measured into a stored study, the other rows
kept as they were, on the study's 60-grain smoke layer (a real daemon, 6 short runs).
One ctest entry per test function or class (ctest: accuracy_study_only.<check>):
    python3 -m pytest -c tests/pytest.ini tests/cli/accuracy_study_only_test.py --build-dir BUILD"""
import copy
import json
import os
import sqlite3
import subprocess
import sys

import pytest

here = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(here, "..", "..", "bench", "accuracy_study.py")
CHOSEN = "k_n (N/m)=1e3"  # in the smoke configuration's settings

# A stored study as the tool writes it, its rows marked so a test sees which were replaced.
STORED = {
    "date": "2026-01-01", "amplitude": 0.03, "grid": [], "exponent_points": [],
    "rows": [
        {"knob": "k_n (N/m)", "value": "1e3", "best": False, "fc": 9.0, "mark": "old"},
        {"knob": "k_n (N/m)", "value": "1e4", "best": False, "fc": 8.0, "mark": "kept"},
        {"knob": "solid runs", "value": "stop when solid", "best": False, "fc": 7.0,
         "mark": "kept"},
    ],
}


def run_study(build_dir, out, *args):
    return subprocess.run([sys.executable, STUDY, build_dir, "--smoke", "--workers", "2",
                           "--out", out, "--db", os.path.join(out, "db"), *args],
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def remeasured(build_dir, tmp_path_factory):
    out = str(tmp_path_factory.mktemp("study"))
    with open(os.path.join(out, "accuracy_study.json"), "w") as f:
        json.dump(STORED, f)
    r = run_study(build_dir, out, "--only", CHOSEN)
    assert r.returncode == 0, f"accuracy_study.py --only exits {r.returncode}: {r.stderr[-2000:]}"
    with open(os.path.join(out, "accuracy_study.json")) as f:
        return json.load(f)


class TestRemeasured:
    """One ctest entry: the chosen row is measured once for the three checks."""

    def test_the_chosen_row_is_measured_again(self, remeasured):
        rows = [r for r in remeasured["rows"] if (r["knob"], r["value"]) == ("k_n (N/m)", "1e3")]
        assert len(rows) == 1, remeasured["rows"]
        row = rows[0]
        assert "mark" not in row, row  # the stored row is gone, not merged into
        # Three grid points are plumbing, not physics: f_c, or the analysis's reason why not.
        assert row["points"] == 3, row
        assert (row["fc"] is not None and row["fc"] > 0) or row.get("why"), row
        assert row["cost"]["runs"] == 6 and row["cost"]["cpu_seconds"] > 0, row["cost"]
        assert row["measured"] and row["job"], row

    def test_the_other_rows_are_kept_in_their_order(self, remeasured):
        assert [(r["knob"], r["value"]) for r in remeasured["rows"]] == \
            [(r["knob"], r["value"]) for r in STORED["rows"]]
        kept = [r for r in remeasured["rows"] if r.get("mark") == "kept"]
        assert kept == [r for r in STORED["rows"] if r["mark"] == "kept"], kept
        rest = copy.deepcopy(remeasured)
        del rest["rows"], rest["remeasured"]
        assert rest == {k: v for k, v in STORED.items() if k != "rows"}, rest

    def test_the_study_says_what_was_measured_again(self, remeasured):
        (m,) = remeasured["remeasured"]
        assert (m["knob"], m["value"]) == ("k_n (N/m)", "1e3"), m
        assert m["cpu_seconds"] > 0 and m["date"], m


def test_an_unknown_setting_is_refused_before_anything_runs(build_dir, tmp_path):
    r = run_study(build_dir, str(tmp_path), "--only", "preset=fast")
    assert r.returncode != 0
    assert "'preset=fast'" in r.stderr and "allowed:" in r.stderr and CHOSEN in r.stderr, r.stderr
    assert not os.path.exists(tmp_path / "db"), "a daemon database was made for a refused setting"


def test_without_a_stored_study_it_says_so(build_dir, tmp_path):
    r = run_study(build_dir, str(tmp_path), "--only", CHOSEN)
    assert r.returncode != 0
    assert "no accuracy_study.json" in r.stderr, r.stderr


WARM = "start=warm, f falling, 0 + 5 cycles"


class TestWarmStartRow:
    """One ctest entry: a warm-start row is one chained sweep, f falling, with no transient."""

    def test_a_warm_row_is_one_chain_in_falling_f(self, build_dir, tmp_path):
        out = str(tmp_path)
        with open(os.path.join(out, "accuracy_study.json"), "w") as f:
            json.dump(STORED, f)
        r = run_study(build_dir, out, "--only", WARM)
        assert r.returncode == 0, f"accuracy_study.py --only exits {r.returncode}: {r.stderr[-2000:]}"
        with open(os.path.join(out, "accuracy_study.json")) as f:
            study = json.load(f)
        knob, value = WARM.split("=", 1)
        (row,) = [r for r in study["rows"] if (r["knob"], r["value"]) == (knob, value)]
        assert row["cost"]["runs"] == 6 and row["cost"]["cpu_seconds"] > 0, row["cost"]
        (job,) = row["job"]  # one job: the grid and the exponent points in one chain
        con = sqlite3.connect(os.path.join(out, "db", "granlab.db"))
        runs = con.execute("SELECT frequency, chained, scene, started, finished FROM runs "
                           "WHERE job_id = ? ORDER BY id", (job,)).fetchall()
        con.close()
        freqs = [r[0] for r in runs]
        assert len(runs) == 6 and freqs == sorted(freqs, reverse=True), freqs
        assert all(r[1] == 1 for r in runs), runs
        assert all(json.loads(r[2])["run"]["transient_cycles"] == 0 for r in runs)
        # One at a time: each run starts once the one before it has ended (its end state is
        # the next one's start; that the state is passed on is chained_sweep_test.cpp's).
        for before, after in zip(runs, runs[1:]):
            assert before[4] <= after[3], (before, after)


def test_a_base_setting_row_is_the_stored_base_and_runs_nothing(build_dir, tmp_path):
    base = {"knob": "cycles averaged", "value": "5", "best": False, "derived": True,
            "fc": 1.43, "fc_sigma": 0.009, "cost": {"cpu_seconds": 400.0, "runs": 6}}
    with open(os.path.join(tmp_path, "accuracy_study.json"), "w") as f:
        json.dump(STORED | {"rows": STORED["rows"] + [base]}, f)
    r = run_study(build_dir, str(tmp_path), "--only", "k_n (N/m)=1e4")
    assert r.returncode == 0, r.stderr[-2000:]
    with open(os.path.join(tmp_path, "accuracy_study.json")) as f:
        study = json.load(f)
    (row,) = [x for x in study["rows"] if (x["knob"], x["value"]) == ("k_n (N/m)", "1e4")]
    assert row["fc"] == 1.43 and row["cost"] == base["cost"] and "mark" not in row, row
    assert "remeasured" not in study, study.get("remeasured")  # nothing was measured again
    con = sqlite3.connect(os.path.join(tmp_path, "db", "granlab.db"))
    assert con.execute("SELECT count(*) FROM runs").fetchone() == (0,)
    con.close()


def test_only_and_adaptive_are_refused_together(build_dir, tmp_path):
    r = run_study(build_dir, str(tmp_path), "--only", CHOSEN, "--adaptive")
    assert r.returncode != 0 and "one at a time" in r.stderr, r.stderr
    assert not os.path.exists(tmp_path / "db")


def test_the_base_row_needs_a_stored_base(build_dir, tmp_path):
    with open(os.path.join(tmp_path, "accuracy_study.json"), "w") as f:
        json.dump(STORED, f)  # no 'cycles averaged' = 5 row
    # k_n = 1e4 is the base setting itself: its row is the stored base runs' 1 + 5 cycles.
    r = run_study(build_dir, str(tmp_path), "--only", "k_n (N/m)=1e4")
    assert r.returncode != 0
    assert "no base row" in r.stderr, r.stderr
