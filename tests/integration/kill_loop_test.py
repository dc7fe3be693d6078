"""The kill loop: while a sweep and an f_c search run on two workers, granlabd is killed with
SIGKILL at random moments — 20 times — and restarted each time. Then, against the same two
jobs in a daemon never killed: every job ends, and as succeeded; every run of each ended with
the same state, the same series bit for bit (straight from SQLite) and the same e_kin and
T_gran; the search planned the same frequencies and found the same f_c and exponents; no run
was simulated to its end twice (the log says "succeeded" once per run); PRAGMA
integrity_check is ok and no checkpoint of an ended run is left. Prints the work each kill
lost: for each run computing at the kill, the wall seconds it computed past its last stored
checkpoint (asserted at most one checkpoint interval plus one engine check and the commit),
and the kills that came before a run's first checkpoint (settling is not checkpointed).
    python3 -m pytest -c tests/pytest.ini tests/integration/kill_loop_test.py --build-dir B -s"""
import datetime
import os
import random
import re
import signal
import time

from daemon_process import Daemon, small_scene
from daemon_process import rows as query

KILLS = 20
INTERVAL = 0.2  # --checkpoint-interval, s


def scene():
    s = small_scene(frequency=2.0, measured_cycles=2)
    s["run"]["transient_cycles"] = 1
    return s


JOBS = [
    {"kind": "sweep", "scene": scene(), "amplitudes": [0.03], "frequencies": [1.6, 2.0, 2.4]},
    {"kind": "fc_search", "scene": scene(), "amplitude": 0.03, "tolerance": 0.1, "max_runs": 12,
     "exponent_points": 2},
]


def runs(database):
    """(job, purpose, frequency) -> (id, state, e_kin, e_kin_sigma, t_gran, t_gran_sigma)"""
    out = {}
    for row in query(database, "SELECT job_id, purpose, frequency, id, state, e_kin, e_kin_sigma, "
                               "t_gran, t_gran_sigma FROM runs ORDER BY id"):
        key = tuple(row[:3])
        assert key not in out, f"two runs of {key}"
        out[key] = row[3:]
    return out


def series(database, run_id):
    return query(database, "SELECT step, time, cycle, e_kin, t_gran, e_rot, vx_mean, vy_mean, "
                           "y_mean, contacts FROM samples WHERE run_id = ? ORDER BY id", run_id)


def submit_all(d):
    ids = []
    for body in JOBS:
        status, job, _ = d.request("POST", "/v1/jobs", body)
        assert status == 202, job
        ids.append(job["id"])
    return ids


def physics(result):
    """The result without its costs: what must not change."""
    drop = {"cost", "cpu_seconds", "wall_seconds", "created"}
    if isinstance(result, dict):
        return {k: physics(v) for k, v in result.items() if k not in drop}
    if isinstance(result, list):
        return [physics(v) for v in result]
    return result


def test_twenty_kills_lose_nothing_and_change_nothing(build_dir):
    clean = Daemon(build_dir, workers=2, extra_args=["--checkpoint-interval", "0"]).start()
    try:
        jobs = submit_all(clean)
        for j in jobs:
            assert clean.wait_job(j, timeout=300)["state"] == "succeeded"
        want_results = [physics(clean.get(f"/v1/jobs/{j}/result")) for j in jobs]
    finally:
        clean.stop()
    want = runs(clean.database)

    rng = random.Random(1997)
    d = Daemon(build_dir, workers=2, extra_args=["--checkpoint-interval", str(INTERVAL)]).start()
    started = datetime.datetime.now(datetime.timezone.utc)
    assert submit_all(d) == jobs
    kills, at_kill = 0, []  # at_kill: per kill, {run id: steps done} of the running runs
    try:
        while kills < KILLS:
            time.sleep(rng.uniform(0.1, 0.8))
            bodies = [d.get(f"/v1/jobs/{j}") for j in jobs]
            if all(b["state"] == "succeeded" for b in bodies):
                break
            os.kill(d.proc.pid, signal.SIGKILL)
            killed = datetime.datetime.now(datetime.timezone.utc)
            d.proc.wait(10)
            kills += 1
            stored = {r: (step, created) for r, step, created in
                      query(d.database, "SELECT run_id, step, created FROM run_checkpoints")}
            at_kill.append({r["run"]: (r["steps_done"], stored.get(r["run"]), killed, started)
                            for b in bodies for r in b["running"]})
            d.start()
            started = datetime.datetime.now(datetime.timezone.utc)
        ends = [d.wait_job(j, timeout=600) for j in jobs]
        got_results = [physics(d.get(f"/v1/jobs/{j}/result")) for j in jobs]
        summaries = {}
        for (job, purpose, f), row in runs(d.database).items():
            summaries[row[0]] = d.get(f"/v1/runs/{row[0]}")["summary"]
    finally:
        d.stop()
    log = d.log_text()

    assert kills >= KILLS, f"the jobs ended after {kills} kills: make them longer"
    assert [e["state"] for e in ends] == ["succeeded", "succeeded"], ends
    got = runs(d.database)
    assert sorted(got) == sorted(want), "the search planned other runs"
    for key, row in want.items():
        assert got[key][1:] == row[1:], f"run {key}: {got[key]} against {row}"
        assert series(d.database, got[key][0]) == series(clean.database, row[0]), f"series {key}"
    assert got_results == want_results
    simulated = {}
    for run_id in re.findall(r"run=(\d+) succeeded", log):
        simulated[run_id] = simulated.get(run_id, 0) + 1
    assert all(n == 1 for n in simulated.values()), {k: n for k, n in simulated.items() if n > 1}
    assert query(d.database, "PRAGMA integrity_check") == [("ok",)]
    assert query(d.database, "SELECT count(*) FROM run_checkpoints") == [(0,)]

    # Work lost: the wall time the run computed past its last stored checkpoint before the
    # kill (from the checkpoint, or from the restart that resumed it from an older one), and
    # the steps it had done past that checkpoint when last polled.
    lost_wall, lost_steps, before_first = [], [], 0
    for running in at_kill:
        for run_id, (done, checkpoint, killed, started) in running.items():
            if checkpoint is None:
                before_first += 1
                continue
            step, created = checkpoint
            stored = datetime.datetime.fromisoformat(created.replace("Z", "+00:00"))
            lost_wall.append((killed - max(stored, started)).total_seconds())
            lost_steps.append(done - summaries[run_id]["settle_steps"] - step)
    lost_wall.sort()
    resumed = log.count("resumed from its checkpoint")
    print(f"[ figures ] {kills} kills, {resumed} resumes from a checkpoint; per run and kill, "
          f"wall seconds since its last checkpoint: median {lost_wall[len(lost_wall) // 2]:.3f}, "
          f"max {lost_wall[-1]:.3f} (interval {INTERVAL} s); steps past it: median "
          f"{sorted(lost_steps)[len(lost_steps) // 2]:.0f}, max {max(lost_steps):.0f}; "
          f"{before_first} runs killed before their first checkpoint")
    assert resumed >= kills // 2, log
    # One interval, plus one check of the engine (16,384 steps) and the commit.
    assert lost_wall[-1] <= INTERVAL + 0.1, lost_wall
