"""A run survives kill -9: granlabd is killed with SIGKILL at random moments after its run has
a checkpoint (GET /v1/jobs/{id} shows it), and restarted each time. The run resumes from its
last checkpoint each time, and ends with the series and the result of a run that was never
interrupted, bit for bit (straight from SQLite: Python floats are the stored doubles); the
database passes PRAGMA integrity_check and keeps no checkpoint of an ended run. Prints the work
each kill lost (steps done at the kill minus the checkpoint resumed from).
    python3 -m pytest -c tests/pytest.ini tests/integration/checkpoint_kill_test.py --build-dir B"""
import os
import random
import signal
import subprocess
import time

from daemon_process import Daemon, rows, small_scene

KILLS = 6


def scene():
    s = small_scene(frequency=2.0, measured_cycles=5)
    s["run"]["transient_cycles"] = 1
    return s


def samples(database, run_id):
    return rows(database, "SELECT step, time, cycle, e_kin, t_gran, e_rot, vx_mean, vy_mean, "
                          "y_mean, contacts FROM samples WHERE run_id = ? ORDER BY id", run_id)


def run_row(database, run_id):
    return rows(database, "SELECT state, e_kin, e_kin_sigma, t_gran, t_gran_sigma FROM runs "
                          "WHERE id = ?", run_id)[0]


def submit(d):
    status, job, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": scene()})
    assert status == 202, job
    return job["id"]


def test_a_run_killed_again_and_again_ends_as_if_never_interrupted(build_dir):
    straight = Daemon(build_dir, workers=1, extra_args=["--checkpoint-interval", "0"]).start()
    try:
        job = submit(straight)
        assert straight.wait_job(job)["state"] == "succeeded"
        run_id = straight.get(f"/v1/jobs/{job}/runs")["runs"][0]["id"]
        settle_steps = straight.get(f"/v1/runs/{run_id}")["summary"]["settle_steps"]
    finally:
        straight.stop()
    want = samples(straight.database, run_id)
    assert len(want) > 200

    rng = random.Random(20261219)
    d = Daemon(build_dir, workers=1, extra_args=["--checkpoint-interval", "0.2"]).start()
    job = submit(d)
    lost, kills = [], 0
    try:
        while kills < KILLS:
            body = d.get(f"/v1/jobs/{job}")
            if body["state"] in ("succeeded", "failed", "cancelled"):
                break
            point = body["running"][0]["last_checkpoint"] if body["running"] else None
            if point is None or point["resumed_from"]:
                time.sleep(0.02)
                continue
            time.sleep(rng.uniform(0.0, 0.4))  # somewhere between two checkpoints
            done = d.get(f"/v1/jobs/{job}")
            os.kill(d.proc.pid, signal.SIGKILL)
            d.proc.wait(10)
            kills += 1
            d.start()
            # What the restarted daemon resumed from: the last checkpoint it had.
            stored = rows(d.database, "SELECT step FROM run_checkpoints")
            if done["running"] and stored:
                lost.append(done["running"][0]["steps_done"] - settle_steps - stored[0][0])
        end = d.wait_job(job, timeout=300)
    finally:
        d.stop()
    assert end["state"] == "succeeded", end
    assert kills >= 3, f"the run ended after {kills} kills: too short to test"
    assert d.log_text().count("resumed from its checkpoint") >= kills - 1, d.log_text()
    got = samples(d.database, run_id)
    assert len(got) == len(want)
    assert got == want, "the series differs from the uninterrupted run's"
    assert run_row(d.database, run_id) == run_row(straight.database, run_id)
    assert rows(d.database, "PRAGMA integrity_check") == [("ok",)]
    assert rows(d.database, "SELECT count(*) FROM run_checkpoints") == [(0,)]
    print(f"[ figures ] {kills} kills; steps lost per kill (done at the kill minus the "
          f"checkpoint resumed from): {sorted(int(x) for x in lost)}")


def test_a_bad_checkpoint_interval_is_refused_naming_the_setting(build_dir, tmp_path):
    granlabd = os.path.join(build_dir, "server", "granlabd")
    for args, env, shown in (
            (["--checkpoint-interval", "0.01"], {}, "0.01"),
            ([], {"GRANLAB_CHECKPOINT_INTERVAL": "soon"}, "soon")):
        p = subprocess.run([granlabd, "--database", str(tmp_path / "db.sqlite")] + args,
                           capture_output=True, text=True, timeout=10,
                           env=dict(os.environ, **env))
        assert p.returncode == 2, (p.returncode, p.stderr)
        assert "CHECKPOINT_INTERVAL" in p.stderr.upper() and shown in p.stderr, p.stderr
