"""granlabd's Slurm executor against a real Slurm cluster on this machine
(deploy/slurm-dev-cluster.sh, brought up here if it is not: it is idempotent). Each class is one
ctest entry (label slurm):
- a sweep on Slurm stores what the local pool stores, bit for bit (samples, cycle means, runs);
- a spring scene's settled layer reaches the node with its springs (the spool's layer JSON);
- a cancellation through the API cancels the Slurm job;
- granlabd killed mid-sweep re-attaches at its restart: no run lost, none submitted twice;
- a job stopped by its time limit is submitted again and continues from its checkpoint;
- a run the local pool checkpointed continues on Slurm from that checkpoint when the database
  is opened by a Slurm-backed granlabd, and the other way: a Slurm run's checkpoints reach the
  database, and a local pool continues from them; both end as the uninterrupted run ends;
- a job that squeue and sacct report late is neither lost nor submitted twice, and a cluster
  without sacct is followed through squeue and the spool.
    python3 -m pytest -c tests/pytest.ini tests/integration/slurm_executor_test.py --build-dir B"""
import fcntl
import glob
import json
import os
import re
import signal
import stat
import subprocess
import tempfile
import time

import pytest

from daemon_process import Daemon, rows, small_scene

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLUSTER = os.path.join(TOP, "deploy", "slurm-dev-cluster.sh")


@pytest.fixture(scope="module")
def slurm_env():
    """The environment that points Slurm's commands at the dev cluster (started if needed)."""
    if os.geteuid() != 0:
        pytest.fail("the Slurm dev cluster runs as root (deploy/slurm-dev-cluster.sh)")
    # One `up` at a time: ctest runs these classes in parallel.
    with open(os.path.join(tempfile.gettempdir(), "granlab-slurm-up.lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        up = subprocess.run([CLUSTER, "up"], capture_output=True, text=True, timeout=600)
    assert up.returncode == 0, up.stdout + up.stderr
    env = os.environ.copy()
    line = subprocess.run([CLUSTER, "env"], capture_output=True, text=True).stdout
    env["SLURM_CONF"] = re.search(r"SLURM_CONF=(\S+)", line).group(1)
    return env


def slurm_daemon(build_dir, env, spool_extra=None, extra_args=()):
    work = tempfile.mkdtemp(prefix="granlabd_slurm_")
    slurm = {"spool_dir": os.path.join(work, "spool"), "poll_seconds": 0.5, "grace_seconds": 10,
             "checkpoint_seconds": 1}
    slurm.update(spool_extra or {})
    cfg = os.path.join(work, "granlabd.json")
    with open(cfg, "w") as f:
        json.dump({"executor": "slurm", "slurm": slurm}, f)
    return Daemon(build_dir, workdir=work, workers=None, env=env,
                  extra_args=["--config", cfg, *extra_args])


def submit(d, body):
    status, job, _ = d.request("POST", "/v1/jobs", body)
    assert status == 202, (status, job)
    return job["id"]


def stored_runs(database, job_id):
    """Per run (by frequency): its row's results, its cycle means and its samples. Not its step
    count: on Slurm the runs submitted together each settle the layer (none is stored yet),
    while the local pool settles it once; the settling is bookkeeping, the drive the same."""
    out = {}
    for run_id, f, state, e, es, t, ts, steps in rows(
            database, "SELECT id, frequency, state, e_kin, e_kin_sigma, t_gran, t_gran_sigma, "
                      "json_extract(summary, '$.drive_steps') FROM runs WHERE job_id = ? "
                      "ORDER BY id", job_id):
        out[f] = {"row": (state, e, es, t, ts, steps),
                  "cycles": rows(database, "SELECT cycle, samples, e_kin, t_gran FROM "
                                           "cycle_averages WHERE run_id = ? ORDER BY cycle", run_id),
                  "samples": rows(database, "SELECT step, time, cycle, e_kin, t_gran, e_rot, "
                                            "vx_mean, vy_mean, y_mean, contacts FROM samples "
                                            "WHERE run_id = ? ORDER BY id", run_id),
                  "frames": rows(database, "SELECT step, time, cycle, phase, grains, frame FROM "
                                           "run_frames WHERE run_id = ? ORDER BY step", run_id)}
    return out


def submissions(log):
    return re.findall(r"run=(\d+): submitted as Slurm job (\d+)", log)


def sweep(frequencies, measured_cycles=2, snapshots=False):
    scene = small_scene(measured_cycles=measured_cycles)
    if snapshots:
        scene["output"] = {"snapshots": {"every_cycles": 1, "phases": [0, 0.5]}}
    return {"kind": "sweep", "scene": scene, "amplitudes": [0.03], "frequencies": frequencies}


def wait_for(what, predicate, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    pytest.fail(f"{what() if callable(what) else what}: not within {timeout} s")


class TestSweepBitIdentical:
    def test_slurm_stores_what_the_local_pool_stores(self, build_dir, slurm_env):
        body = sweep([1.5, 2.0, 2.5], snapshots=True)
        local = Daemon(build_dir, workers=2).start()
        t0 = time.time()
        local_job = submit(local, body)
        assert local.wait_job(local_job)["state"] == "succeeded"
        local_wall = time.time() - t0
        local.stop()
        d = slurm_daemon(build_dir, slurm_env).start()
        t0 = time.time()
        job = submit(d, body)
        assert d.wait_job(job, timeout=300)["state"] == "succeeded", d.log_text()
        slurm_wall = time.time() - t0
        d.stop()
        print(f"the same 3-run sweep: local pool (2 workers) {local_wall:.1f} s, "
              f"Slurm (dev cluster) {slurm_wall:.1f} s")
        a, b = stored_runs(local.database, local_job), stored_runs(d.database, job)
        assert sorted(a) == sorted(b) == [1.5, 2.0, 2.5]
        for f in a:
            assert a[f]["row"] == b[f]["row"], f
            assert a[f]["cycles"] == b[f]["cycles"], f
            assert len(a[f]["samples"]) > 100 and a[f]["samples"] == b[f]["samples"], f
            assert len(a[f]["frames"]) == 4 and a[f]["frames"] == b[f]["frames"], f
        assert len(submissions(d.log_text())) == 3
        assert "sacct answers" in d.log_text()
        # The ended runs' spools are removed; nothing is left on Slurm's side in slurm_runs.
        assert rows(d.database, "SELECT count(*) FROM slurm_runs") == [(0,)]


class TestSpringLayerThroughTheSpool:
    def test_a_spring_layer_reaches_the_node_with_its_springs(self, build_dir, slurm_env):
        """A run of a spring scene settles and stores its layer; a second run of that settle key
        starts from it, on Slurm through the spool's settled_layer.json, springs and all: the
        same samples, cycle means and result as the local pool's second run."""
        def run_at(f):
            scene = small_scene(frequency=f)
            scene["friction"] = {"model": "spring"}
            return {"kind": "run", "scene": scene}
        stored = []
        for make in (lambda: Daemon(build_dir, workers=2), lambda: slurm_daemon(build_dir, slurm_env)):
            d = make().start()
            first = submit(d, run_at(2.0))
            assert d.wait_job(first, timeout=300)["state"] == "succeeded", d.log_text()
            second = submit(d, run_at(2.5))
            assert d.wait_job(second, timeout=300)["state"] == "succeeded", d.log_text()
            d.stop()
            reused = rows(d.database, "SELECT json_extract(summary, '$.settle_reused') FROM runs "
                                      "WHERE job_id = ?", second)
            assert reused == [(1,)], (reused, d.log_text())
            springs = rows(d.database, "SELECT length(springs) FROM settled_layers")
            assert len(springs) == 1 and springs[0][0] > 16 * 30, springs
            stored.append(stored_runs(d.database, second))
        a, b = stored
        assert list(a) == list(b) == [2.5]
        assert a[2.5]["row"] == b[2.5]["row"]
        assert a[2.5]["cycles"] == b[2.5]["cycles"]
        assert len(a[2.5]["samples"]) > 50 and a[2.5]["samples"] == b[2.5]["samples"]


class TestCancel:
    def test_cancel_through_the_api_cancels_the_slurm_job(self, build_dir, slurm_env):
        d = slurm_daemon(build_dir, slurm_env).start()
        job = submit(d, sweep([2.0], measured_cycles=400))
        wait_for("the run's Slurm job is running",
                 lambda: "RUNNING" in squeue_states(d, slurm_env), timeout=60)
        status, body, _ = d.request("POST", f"/v1/jobs/{job}/cancel")
        assert status == 200 and body["state"] == "cancelled", body
        wait_for("the Slurm job is gone from the running jobs",
                 lambda: "RUNNING" not in squeue_states(d, slurm_env), timeout=30)
        (slurm_id,) = [s for _, s in submissions(d.log_text())]
        wait_for_sacct(slurm_id, slurm_env, "CANCELLED")
        assert d.get(f"/v1/jobs/{job}/runs")["runs"][0]["state"] == "cancelled"
        d.stop()


def sacct_state(slurm_id, env):
    """The job's state in sacct's words, or what went wrong asking."""
    r = subprocess.run(["sacct", "-X", "-n", "-P", "-j", slurm_id, "-o", "State"],
                       env=env, capture_output=True, text=True)
    return r.stdout if r.returncode == 0 else f"(sacct exit {r.returncode}: {r.stderr.strip()})"


def wait_for_sacct(slurm_id, env, state, timeout=30):
    """Until sacct reports the job in this state: slurmctld hands an ended job to slurmdbd in
    its own time, so sacct may still say RUNNING after squeue has let the job go."""
    seen = [""]

    def reports():
        seen[0] = sacct_state(slurm_id, env)
        return seen[0].startswith(state)

    wait_for(lambda: f"sacct reporting job {slurm_id} {state} (it said {seen[0]!r} last)",
             reports, timeout=timeout)


def squeue_states(d, env):
    """The states squeue shows for the daemon's jobs ("" once it knows none of them), or what
    went wrong asking: a failed squeue must not read as "the jobs are gone"."""
    ids = ",".join(s for _, s in submissions(d.log_text()))
    if not ids:
        return ""
    r = subprocess.run(["squeue", "--noheader", "--states=all", "-j", ids, "-o", "%T"],
                       env=env, capture_output=True, text=True)
    if r.returncode != 0 and "Invalid job id" not in r.stderr:
        return f"(squeue exit {r.returncode}: {r.stderr.strip()})"
    return r.stdout


class TestRestartMidSweep:
    def test_a_restarted_daemon_reattaches_and_submits_nothing_twice(self, build_dir, slurm_env):
        body = sweep([1.5, 2.0, 2.5], measured_cycles=6)
        d = slurm_daemon(build_dir, slurm_env).start()
        job = submit(d, body)
        wait_for("all three runs submitted", lambda: len(submissions(d.log_text())) == 3)
        d.stop(signal.SIGKILL)  # no goodbye: the rows in slurm_runs are all it leaves
        first = d.log_text()
        # The jobs end while no daemon watches, and leave squeue (MinJobAge): only sacct
        # and their spools know them when granlabd is back.
        wait_for("the three jobs ended and gone from squeue",
                 lambda: squeue_states(d, slurm_env).strip() == "", timeout=120)
        d.start()
        assert d.wait_job(job, timeout=300)["state"] == "succeeded", d.log_text()
        log = d.log_text()
        d.stop()
        print("the restarted daemon's log:\n" + log[len(first):])
        assert log[len(first):].count("following Slurm job") == 3, log
        assert len(submissions(log)) == 3, "a run submitted twice:\n" + log
        local = Daemon(build_dir, workers=2).start()
        local_job = submit(local, body)
        assert local.wait_job(local_job)["state"] == "succeeded"
        local.stop()
        a, b = stored_runs(local.database, local_job), stored_runs(d.database, job)
        for f in a:
            assert a[f] == b[f], f


class TestTimeLimit:
    def test_a_job_stopped_by_its_time_limit_continues_from_its_checkpoint(self, build_dir,
                                                                            slurm_env):
        # Slurm's shortest limit is a minute, enforced within 30 s of its end; the run would
        # take minutes more, so the test follows its second job until it has resumed, then
        # cancels it (that the resumed run ends bit for bit as an uninterrupted one is
        # spool_worker_test.py's SIGTERM check).
        d = slurm_daemon(build_dir, slurm_env, extra_args=["--slurm-time-limit", "1"]).start()
        job = submit(d, sweep([2.0], measured_cycles=3000))
        wait_for("the time limit's TIMEOUT and a second job",
                 lambda: len(submissions(d.log_text())) >= 2, timeout=240)
        log = d.log_text()
        assert re.search(r"ended TIMEOUT.*; submitted again from its checkpoint", log), log
        ids = [s for _, s in submissions(log)]
        wait_for_sacct(ids[0], slurm_env, "TIMEOUT")
        (spool,) = glob.glob(os.path.join(d.dir, "spool", "run-*"))
        worker_log = os.path.join(spool, "worker.log")
        wait_for("the second job resuming",
                 lambda: "resuming from the checkpoint" in open(worker_log).read(), timeout=60)
        step = int(re.search(r"resuming from the checkpoint at drive step (\d+)",
                             open(worker_log).read()).group(1))
        assert step > 10**7, f"resumed at drive step {step}, not from its work of a minute"
        wait_for("its progress past the checkpoint",
                 lambda: d.get(f"/v1/jobs/{job}")["progress"]["steps_done"] > step, timeout=60)
        status, body, _ = d.request("POST", f"/v1/jobs/{job}/cancel")
        assert status == 200, body
        d.stop()


def uninterrupted(build_dir, body):
    """The sweep's runs as one local pool runs them from start to end."""
    whole = Daemon(build_dir, workers=1).start()
    job = submit(whole, body)
    assert whole.wait_job(job, timeout=300)["state"] == "succeeded"
    whole.stop()
    return stored_runs(whole.database, job)


def assert_ends_as(whole, resumed, samples_before):
    """The resumed 2 Hz run stored as the uninterrupted one: its row, cycle means and samples."""
    assert whole[2.0]["row"] == resumed[2.0]["row"]
    assert whole[2.0]["cycles"] == resumed[2.0]["cycles"]
    assert len(whole[2.0]["samples"]) > samples_before
    assert whole[2.0]["samples"] == resumed[2.0]["samples"]


@pytest.fixture(scope="module")
def whole_run(build_dir):
    """The hand-over tests' sweep (one 2 Hz run, long enough to be checkpointed mid-way) and
    its uninterrupted result, computed once for both."""
    body = sweep([2.0], measured_cycles=100)  # ~15 s of engine time; checkpoints every 1 s
    return body, uninterrupted(build_dir, body)


class TestCheckpointsBetweenExecutors:
    def test_a_run_checkpointed_by_the_pool_continues_on_slurm(self, build_dir, slurm_env,
                                                               whole_run):
        body, a = whole_run
        local = Daemon(build_dir, workers=1, extra_args=["--checkpoint-interval", "1"]).start()
        job = submit(local, body)
        wait_for("a checkpoint of the local run", lambda: rows(
            local.database, "SELECT count(*) FROM run_checkpoints WHERE step > 0") == [(1,)])
        local.stop()  # its last checkpoint, and the run back in the queue
        ((step, samples, state),) = rows(
            local.database, "SELECT c.step, c.samples, r.state FROM run_checkpoints c "
                            "JOIN runs r ON r.id = c.run_id")
        assert state == "queued" and step > 0 and samples > 0
        d = slurm_daemon(build_dir, slurm_env)
        d.database = local.database
        d.start()
        assert d.wait_job(job, timeout=300)["state"] == "succeeded", d.log_text()
        log = d.log_text()
        d.stop()
        assert f"continues through its spool from the local checkpoint at drive step {step} " \
               f"({samples} samples)" in log, log
        assert rows(d.database, "SELECT json_extract(summary, '$.resumed_at_step') FROM runs "
                                "WHERE job_id = ?", job) == [(step,)]
        assert_ends_as(a, stored_runs(d.database, job), samples)

    def test_a_slurm_runs_checkpoint_reaches_the_database_and_the_pool_continues(
            self, build_dir, slurm_env, whole_run):
        body, a = whole_run
        d = slurm_daemon(build_dir, slurm_env).start()
        job = submit(d, body)
        wait_for("a Slurm checkpoint stored in the database", lambda: rows(
            d.database, "SELECT count(*) FROM run_checkpoints WHERE step > 0") == [(1,)])
        d.stop()
        # The cluster's job goes too: the database is all the pool gets.
        for _, slurm_id in submissions(d.log_text()):
            subprocess.run(["scancel", slurm_id], env=slurm_env, check=True)
        ((step, samples),) = rows(d.database, "SELECT step, samples FROM run_checkpoints")
        assert rows(d.database, "SELECT count(*) FROM samples") == [(samples,)]
        local = Daemon(build_dir, workdir=d.dir, workers=1).start()
        assert local.wait_job(job, timeout=300)["state"] == "succeeded", local.log_text()
        local.stop()
        assert rows(local.database, "SELECT json_extract(summary, '$.resumed_at_step') FROM runs "
                                    "WHERE job_id = ?", job) == [(step,)]
        assert_ends_as(a, stored_runs(local.database, job), samples)


FAKE = """#!/bin/sh
# Slurm's {cmd} as a lagging cluster answers: nothing for the first {lag} s after {marker}.
now=$(date +%s)
if [ -f {marker} ] && [ $((now - $(cat {marker}))) -lt {lag} ]; then exit 0; fi
{tail}
"""


class TestLateAndNoAccounting:
    def test_a_job_reported_late_on_a_cluster_without_sacct(self, build_dir, slurm_env):
        fake = tempfile.mkdtemp(prefix="granlab_fake_slurm_")
        marker = os.path.join(fake, "submitted")
        real_squeue = subprocess.run(["sh", "-c", "command -v squeue"], capture_output=True,
                                     text=True).stdout.strip()
        scripts = {"squeue": FAKE.format(cmd="squeue", lag=6, marker=marker,
                                         tail=f'exec {real_squeue} "$@"'),
                   "sacct": "#!/bin/sh\necho 'sacct: error: Slurm accounting storage is "
                            "disabled' >&2\nexit 1\n",
                   # sbatch itself answers; the lag starts with it.
                   "sbatch": "#!/bin/sh\ndate +%s > " + marker + "\nexec " +
                             subprocess.run(["sh", "-c", "command -v sbatch"],
                                            capture_output=True, text=True).stdout.strip() +
                             ' "$@"\n'}
        for name, text in scripts.items():
            path = os.path.join(fake, name)
            with open(path, "w") as f:
                f.write(text)
            os.chmod(path, stat.S_IRWXU)
        env = dict(slurm_env, PATH=fake + os.pathsep + slurm_env["PATH"])
        d = slurm_daemon(build_dir, env).start()
        assert "no sacct" in d.log_text(), d.log_text()
        job = submit(d, sweep([2.0]))
        assert d.wait_job(job, timeout=120)["state"] == "succeeded", d.log_text()
        log = d.log_text()
        d.stop()
        assert len(submissions(log)) == 1, log
        assert "no longer in squeue" not in log, log


class TestParallelRunsCap:
    def test_at_most_parallel_runs_jobs_and_no_busy_wait(self, build_dir, slurm_env):
        d = slurm_daemon(build_dir, slurm_env, spool_extra={"parallel_runs": 1}).start()
        job = submit(d, sweep([1.5, 2.0, 2.5], measured_cycles=6))
        assert d.wait_job(job, timeout=120)["state"] == "succeeded", d.log_text()
        with open(f"/proc/{d.proc.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime
        log = d.log_text()
        d.stop()
        outstanding, most = 0, 0
        for line in log.splitlines():
            if "submitted as Slurm job" in line:
                outstanding += 1
            elif "succeeded on Slurm" in line:
                outstanding -= 1
            most = max(most, outstanding)
        assert most == 1 and len(submissions(log)) == 3, log
        # The runs waiting at the cap wait for the poll: the daemon does not spin meanwhile.
        # (A loop that spun at the cap used ~0.3 s of CPU per second of the sweep; it waits
        # for the poll now, 0.04 s in 6 s measured.)
        assert cpu < 1.0, f"granlabd used {cpu:.2f} s of CPU for a 3-run sweep"
