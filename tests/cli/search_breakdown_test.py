"""bench/search_breakdown.py on a small real job (the quick preset's k_n = 1e4 on a 60-grain
layer, a 4-run sweep at A0 = 3 cm, one run below the force-balance estimate): read through the
API and from the database, its totals add up to the job's own counts.
One ctest entry per test function or class (ctest: search_breakdown.<check>):
    python3 -m pytest -c tests/pytest.ini tests/cli/search_breakdown_test.py --build-dir BUILD"""
import importlib.util
import json
import os
import subprocess
import sys

import pytest

here = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(here, "..", "..", "bench", "search_breakdown.py")
FREQUENCIES = [1.0, 2.0, 2.5, 3.0]


def run_tool(source, job_id, *args):
    return subprocess.run([sys.executable, TOOL, source, str(job_id), *args],
                          capture_output=True, text=True, timeout=120)


def breakdown(source, job_id, *args):
    r = run_tool(source, job_id, *args)
    assert r.returncode == 0, f"search_breakdown.py exits {r.returncode}: {r.stderr.strip()}"
    return r.stdout


@pytest.fixture(scope="module")
def job(daemon):
    d = daemon
    scene = {"preset": "ristow1997", "accuracy": "quick", "grains": {"count": 60},
             "channel": {"length": 0.02016}, "drive": {"amplitude": 0.03, "frequency": 2.0}}
    status, body, _ = d.request("POST", "/v1/jobs", {"kind": "sweep", "scene": scene,
                                                      "amplitudes": [0.03],
                                                      "frequencies": FREQUENCIES})
    assert status == 202, body
    done = d.wait_job(body["id"], timeout=500)
    assert done["state"] == "succeeded", done
    result = d.get(f"/v1/jobs/{body['id']}/result")
    return {"id": body["id"], "result": result, "url": f"http://127.0.0.1:{d.port}",
            "db": d.database}


class TestSearchJob:
    """One ctest entry: the search runs once for both checks."""

    def test_totals_add_up_to_the_jobs_own_cost(self, job):
        b = json.loads(breakdown(job["url"], job["id"], "--json"))
        cost = job["result"]["cost"]
        t = b["totals"]
        assert t["all"]["runs"] == cost["runs"] == len(FREQUENCIES), t
        assert t["all"]["steps"] == cost["steps"], (t, cost)
        assert t["all"]["cpu_seconds"] == pytest.approx(cost["cpu_seconds"], rel=1e-9), (t, cost)
        kinds = [t[k] for k in ("solid-stopped", "full length") if k in t]
        assert sum(k["runs"] for k in kinds) == cost["runs"] - cost["cached_runs"]
        assert sum(k["steps"] for k in kinds) == cost["steps"]
        assert t.get("solid-stopped", {"runs": 0})["runs"] == cost["solid_stops"]
        # The phases split every step of every run, and their CPU adds up to the runs' CPU.
        ph = b["phases"]
        assert ph["settle"]["steps"] + ph["drive"]["steps"] == cost["steps"], ph
        assert ph["transient"]["steps"] > 0 and ph["measured"]["steps"] > 0, ph
        assert ph["setup"]["cpu_seconds"] + ph["settle"]["cpu_seconds"] + ph["drive"]["cpu_seconds"] \
            == pytest.approx(cost["cpu_seconds"], rel=1e-9), ph
        # Below and above the job's f_c split the runs at it.
        fc = job["result"]["amplitudes"][0]["fc"]
        assert fc is not None, job["result"]["amplitudes"][0]["analysis"]["fc"].get("reason")
        assert b["fc"]["value"] == fc["value"], b["fc"]
        below = sum(1 for f in FREQUENCIES if f < fc["value"])
        assert t["below f_c"]["runs"] == below and t["above f_c"]["runs"] == len(FREQUENCIES) - below
        assert t["below f_c"]["steps"] + t["above f_c"]["steps"] == cost["steps"]
        assert t["below f_c"]["cpu_seconds"] + t["above f_c"]["cpu_seconds"] == \
            pytest.approx(cost["cpu_seconds"], rel=1e-9)

    def test_database_read_only_gives_the_api_figures_and_the_markdown_tables(self, job):
        db = os.path.abspath(job["db"])
        from_db = json.loads(breakdown(db, job["id"], "--json"))
        from_api = json.loads(breakdown(job["url"], job["id"], "--json"))
        assert from_db["totals"] == from_api["totals"]
        assert from_db["phases"] == from_api["phases"]
        # Read-only: a database that is not there is refused by name, not created.
        missing = db + ".missing"
        r = run_tool(missing, job["id"])
        assert r.returncode != 0 and "DB_OR_URL" in r.stderr, r.stderr
        assert not os.path.exists(missing)
        text = breakdown(db, job["id"])
        run_rows = [line for line in text.splitlines()
                    if line.startswith("| ") and line.split("|")[3].strip() == "point"]
        assert len(run_rows) == len(FREQUENCIES), text
        for name in ("| all |", "| below f_c |", "| above f_c |", "| settle |", "| drive |"):
            assert name in text, text
        assert f"{job['result']['cost']['steps']:,} steps" in text, text


# The engine's own per-phase figures, in the summary's `phases` (steps and thread CPU per
# phase; the run's CPU also has its setup), are used as recorded, and the rest is setup.


def test_recorded_phases_are_taken_as_they_are_and_the_rest_is_setup():
    spec = importlib.util.spec_from_file_location("search_breakdown", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    summary = {"settle_steps": 1000, "drive_steps": 9000, "dt": 1e-4, "wall_seconds": 3.0,
               "steps_per_second": 5000.0,
               "phases": {"settle": {"steps": 1000, "cpu_seconds": 0.5},
                          "transient": {"steps": 2500, "cpu_seconds": 0.75},
                          "measured": {"steps": 6500, "cpu_seconds": 1.5}}}
    run = tool.run_record(1, 4.0, "search", "succeeded", None, 10000, 3.0, 3.0, summary,
                          {"run": {"transient_cycles": 1}})
    phases, how = tool.phase_costs(run)
    assert how == "recorded"
    assert [phases[k]["steps"] for k in ("settle", "transient", "measured")] == [1000, 2500, 6500]
    assert [phases[k]["cpu"] for k in ("settle", "transient", "measured")] == [0.5, 0.75, 1.5]
    assert phases["setup"]["cpu"] == pytest.approx(0.25)
    # Without them: the same steps from the cycle count (one transient cycle of 1/(f dt) =
    # 2500 steps), the CPU split estimated.
    del summary["phases"]
    phases, how = tool.phase_costs(run)
    assert how.startswith("est.")
    assert [phases[k]["steps"] for k in ("settle", "transient", "measured")] == [1000, 2500, 6500]
    assert sum(p["cpu"] for p in phases.values()) == pytest.approx(3.0)
