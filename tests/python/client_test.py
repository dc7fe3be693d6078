"""The Python client (client/python/granlab) against a real granlabd: jobs as futures, results
as values, runs and series as DataFrames, frames as arrays, and errors that say what the server
said. Small scenes (60 grains): seconds per job.
    python3 -m pytest -c tests/pytest.ini tests/python/client_test.py --build-dir BUILD"""
import json
import math
import os
import subprocess
import sys
import threading
import time

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "client", "python"))
import granlab  # noqa: E402
from daemon_process import Daemon  # noqa: E402  (tests/conftest.py puts it on the path)

SMALL = {"preset": "ristow1997", "grains": {"count": 60}, "channel": {"length": 0.02016},
         "contact": {"kn": 1e4}, "integrator": {"kind": "verlet"},
         "run": {"transient_cycles": 0, "measured_cycles": 1}}


@pytest.fixture(scope="module")
def client(daemon):
    with granlab.Client(f"http://127.0.0.1:{daemon.port}") as c:
        yield c


@pytest.fixture(scope="module")
def search(client):
    """One small f_c search, waited for with the progress bar."""
    job = client.fc(amplitude="3cm", accuracy=None, scene=SMALL, tolerance="5%", max_runs=16)
    job.wait(timeout=600, progress=True)
    return job


def test_the_server_is_found_as_the_cli_finds_it(daemon, monkeypatch, tmp_path):
    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setenv("GRANLAB_SERVER", f"http://127.0.0.1:{daemon.port}")
    with granlab.Client() as c:
        assert c.server == f"http://127.0.0.1:{daemon.port}" and c.health()["ready"] is True
    monkeypatch.delenv("GRANLAB_SERVER")
    (tmp_path / ".config" / "granlab").mkdir(parents=True)
    (tmp_path / ".config" / "granlab" / "config.json").write_text(
        json.dumps({"server": f"http://127.0.0.1:{daemon.port}"}))
    with granlab.Client() as c:
        assert c.server.endswith(str(daemon.port))
    (tmp_path / ".config" / "granlab" / "config.json").unlink()
    assert granlab.Client().server == "http://127.0.0.1:8765"
    with pytest.raises(granlab.InvalidArgument, match="server: got 'ftp://x'"):
        granlab.Client("ftp://x")


def test_an_fc_search_gives_typed_values_and_a_table(search):
    assert search.state == "succeeded", search.error
    r = search.result()
    assert r.kind == "fc_search" and r.job_id == search.id and r.converged is True
    (a,) = r.amplitudes
    assert a.amplitude == pytest.approx(0.03)
    assert isinstance(a.fc, granlab.Estimate) and 0.5 < a.fc.value < 5 and a.fc.sigma > 0
    assert r.cost.runs >= 8 and r.cost.cpu_seconds > 0
    assert any(s.knob == "contact.kn" for s in r.cost.shortcuts)
    df = r.to_dataframe()
    assert list(df["amplitude"]) == [pytest.approx(0.03)]
    assert df["fc"][0] == a.fc.value and df["fc_sigma"][0] == a.fc.sigma


def test_runs_and_series_are_dataframes(client, search):
    runs = search.runs()
    assert len(runs) == search.result().cost.runs
    assert set(runs["state"]) == {"succeeded"} and (runs["frequency"] > 0).all()
    assert runs["t_gran"].dtype == float and runs["cpu_seconds"].sum() > 0
    one = int(runs["id"][0])
    s = client.series(one, ["time", "t_gran", "contacts"])
    assert list(s.columns) == ["step", "time", "t_gran", "contacts"] and len(s) >= 100
    assert (s["step"].diff().dropna() > 0).all()
    every = client.series(one, ["t_gran"], every=10)
    assert len(every) == math.ceil(len(s) / 10)
    with pytest.raises(granlab.InvalidArgument, match="quantities: got 'tgran'"):
        client.series(one, ["tgran"])


def test_events_iterate_to_the_end_and_as_completed_yields_every_job(client):
    jobs = [client.sweep(SMALL, amplitudes=["3cm"], frequencies=[f]) for f in (2.0, 2.5)]
    done = list(granlab.as_completed(jobs, timeout=300))
    assert sorted(j.id for j in done) == sorted(j.id for j in jobs)
    assert all(j.state == "succeeded" for j in done)
    events = list(jobs[0].events(timeout=60))  # already ended: its remaining events, then stop
    assert all("message" in e for e in events)
    assert [j.id for j in client.jobs(state="succeeded", limit=500) if j.id == jobs[0].id]


def test_an_unknown_job_is_not_found(client):
    with pytest.raises(granlab.NotFound) as e:
        client.job(999999)
    assert e.value.status == 404


def test_a_refused_scene_names_its_field(client):
    with pytest.raises(granlab.Refused) as e:
        client.sweep(SMALL, amplitudes=["3cm"], frequencies=[2.0], grains__count=-5)
    assert e.value.status == 422 and e.value.field == "scene.grains.count", e.value
    assert "grains.count" in str(e.value)


def test_bad_arguments_are_refused_before_any_request():
    c = granlab.Client("http://127.0.0.1:1")  # nothing listens there: no request may be sent
    with pytest.raises(granlab.InvalidArgument, match="amplitude: got '-3cm'"):
        c.fc(amplitude="-3cm")
    with pytest.raises(granlab.InvalidArgument, match="tolerance"):
        c.fc(tolerance="80%")
    with pytest.raises(granlab.InvalidArgument, match=r"frequencies\[1\]"):
        c.sweep(SMALL, frequencies=[2.0, -1])
    with pytest.raises(granlab.InvalidArgument, match="state"):
        c.jobs(state="done")
    with pytest.raises(granlab.ConnectionFailed, match="http://127.0.0.1:1"):
        c.health()


def test_a_cancelled_job_has_no_result(client):
    slow = dict(SMALL, run={"transient_cycles": 0, "measured_cycles": 200})
    job = client.sweep(slow, amplitudes=["3cm"], frequencies=[2.0, 2.1, 2.2])
    job.cancel()
    assert job.state == "cancelled"
    with pytest.raises(granlab.Conflict):
        job.result()


def test_without_the_token_401_and_with_it_served(build_dir, tmp_path):
    token = tmp_path / "token"
    token.write_text("py-token-7\n")
    token.chmod(0o600)
    d = Daemon(build_dir, extra_args=["--token-file", str(token)]).start()
    try:
        with pytest.raises(granlab.Unauthorized) as e:
            granlab.Client(f"http://127.0.0.1:{d.port}", token="").jobs()
        assert e.value.status == 401
        assert granlab.Client(f"http://127.0.0.1:{d.port}", token="py-token-7").jobs() == []
    finally:
        d.kill()


def test_a_wait_outlives_a_daemon_restart(build_dir, tmp_path):
    d = Daemon(build_dir, workdir=str(tmp_path)).start()
    try:
        c = granlab.Client(f"http://127.0.0.1:{d.port}")
        slow = dict(SMALL, run={"transient_cycles": 0, "measured_cycles": 12})
        job = c.sweep(slow, amplitudes=["3cm"], frequencies=[2.0, 2.4])
        port = d.port

        def restart():  # mid-wait: stop (the runs are requeued), then the same port again
            time.sleep(1.5)
            d.stop()
            time.sleep(2.0)
            d.start(port=port)
        t = threading.Thread(target=restart)
        t.start()
        job.wait(timeout=300, progress=False)
        t.join()
        assert job.state == "succeeded"
        assert len(job.result().amplitudes) == 1
        log = d.log_text()
        assert log.count("stopped cleanly") >= 1 and "requeued" in log, log[-2000:]
    finally:
        d.kill()


def test_frames_are_arrays_per_column(client):
    scene = dict(SMALL, output={"snapshots": {"every_cycles": 1, "phases": [0, 0.5]}})
    job = client.sweep(scene, amplitudes=["3cm"], frequencies=[2.0])
    job.wait(timeout=120, progress=False)
    run = int(job.runs()["id"][0])
    frames = client.frames(run)
    assert [f.k for f in frames] == list(range(len(frames))) and len(frames) == 2
    f = frames[1]
    assert f.time > frames[0].time and f.phase
    assert {"id", "x", "y", "vx", "radius", "mass", "contacts"} <= set(f.columns)
    assert len(f.columns["x"]) == 60 and (f.columns["radius"] > 0).all()


def test_the_package_type_checks():
    """mypy --strict over the package (Debian's python3-mypy)."""
    import subprocess
    here = os.path.join(os.path.dirname(__file__), "..", "..", "client", "python")
    r = subprocess.run([sys.executable, "-m", "mypy", "granlab"], cwd=here, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr


def test_ctrl_c_stops_the_wait_and_leaves_the_job_running(client, daemon):
    import signal
    import subprocess
    slow = dict(SMALL, run={"transient_cycles": 0, "measured_cycles": 400})
    job = client.sweep(slow, amplitudes=["3cm"], frequencies=[2.0])
    here = os.path.join(os.path.dirname(__file__), "..", "..", "client", "python")
    waiter = subprocess.Popen(
        [sys.executable, "-c", "import sys, granlab; sys.stdout.write('waiting\\n'); sys.stdout.flush(); "
         f"granlab.Client('http://127.0.0.1:{daemon.port}').job({job.id}).wait(progress=False)"],
        cwd=here, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert waiter.stdout.readline() == "waiting\n"
    time.sleep(1.0)
    waiter.send_signal(signal.SIGINT)
    _, err = waiter.communicate(timeout=60)
    assert waiter.returncode != 0 and "KeyboardInterrupt" in err, err
    assert job.state in ("queued", "running"), "the wait's end did not cancel the job"
    job.cancel()


def test_presets_one_run_and_a_plain_submit(client):
    names = [p["name"] for p in client.presets()]
    assert names == ["quick", "standard", "stiff", "paper"]
    job = client.submit({"kind": "run", "scene": dict(SMALL, drive={"amplitude": 0.03,
                                                                    "frequency": 2.0})})
    job.wait(timeout=120, progress=False)
    run_id = int(job.runs()["id"][0])
    run = client.run(run_id)
    assert run["id"] == run_id and run["scene"]["grains"]["count"] == 60
    assert run["summary"]["steps"] > 0
    with pytest.raises(granlab.InvalidArgument, match="request.kind"):
        client.submit({"kind": "walk"})


def test_admin_backup_prune_and_audit_with_named_users(build_dir, tmp_path):
    """An admin backs up, prunes and reads the audit log; a submit-role user may not."""
    granlabd = os.path.join(build_dir, "server", "granlabd")
    tokens = tmp_path / "tokens"
    mine = {}
    for name, role in (("ada", "submit"), ("root", "admin")):
        p = subprocess.run([granlabd, "--token-file", str(tokens), "--add-token", name, role],
                           capture_output=True, text=True, timeout=30, check=True)
        mine[name] = p.stdout.strip()
    d = Daemon(build_dir, extra_args=["--token-file", str(tokens)]).start()
    url = f"http://127.0.0.1:{d.port}"
    try:
        with granlab.Client(url, token=mine["ada"]) as ada, granlab.Client(url, token=mine["root"]) as root:
            job = ada.submit({"kind": "run", "scene": SMALL | {"drive": {"amplitude": 0.03, "frequency": 2.0}}})
            job.wait(timeout=300)
            with pytest.raises(granlab.Forbidden) as e:
                ada.audit()
            assert "admin role" in e.value.detail
            with pytest.raises(granlab.Forbidden):
                ada.prune("0s")
            copy = tmp_path / "copy.sqlite"
            assert root.backup(copy) == copy.stat().st_size > 0
            with pytest.raises(granlab.InvalidArgument):
                root.backup(copy)  # never replaces a file
            pruned = root.prune("0s")
            assert pruned["runs"] == 1 and pruned["samples"] > 0
            with pytest.raises(granlab.InvalidArgument):
                root.prune("ninety days")
            log = root.audit()
            assert list(zip(log["user"], log["action"], log["status"])) == [
                ("ada", "submit", 202), ("ada", "prune", 403), ("root", "backup", 200),
                ("root", "prune", 200)], log
            assert log["detail"][0]["owner"] == "ada"
            assert list(root.audit(user="root", action="prune")["status"]) == [200]
    finally:
        d.kill()
