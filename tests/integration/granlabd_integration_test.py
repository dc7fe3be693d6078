"""granlabd end to end: a real daemon on an ephemeral port and a temporary database, driven
over HTTP. Submit, follow, fetch results and series (also straight from SQLite), cancel,
stop with SIGTERM and restart (queued and interrupted jobs come back), 50 clients at once,
limits, keep-alive and configuration precedence. Every answer is checked against openapi.json
(daemon_process.Daemon.request). One check per test function; ctest runs each on its own:
    python3 -m pytest -c tests/pytest.ini tests/integration/granlabd_integration_test.py \\
        --build-dir BUILD [::test_name]"""
import http.client
import json
import os
import signal
import socket
import sqlite3
import subprocess
import threading
import time

import pytest

from daemon_process import Daemon, small_scene
from openapi_schema import OpenApi, check_response
from raw_http import read_response


def submit(d, body):
    status, job, r = d.request("POST", "/v1/jobs", body)
    assert status == 202, (status, job)
    return job["id"], r.getheader("Location")


def wait_state(d, job_ids, state, timeout=20):
    deadline = time.time() + timeout
    while time.time() < deadline and not all(d.get(f"/v1/jobs/{i}")["state"] == state for i in job_ids):
        time.sleep(0.05)


# --- one run from submission to its stored series ---------------------------------------

@pytest.fixture(scope="module")
def finished_run(daemon):
    job_id, location = submit(daemon, {"kind": "run", "scene": small_scene()})
    job = daemon.wait_job(job_id)
    run = daemon.get(f"/v1/jobs/{job_id}/runs")["runs"][0]
    db = sqlite3.connect(f"file:{daemon.database}?mode=ro", uri=True)
    yield {"id": job_id, "location": location, "job": job, "run": run, "db": db}
    db.close()


def test_submit_answers_202_with_location(finished_run):
    assert finished_run["location"] == f"/v1/jobs/{finished_run['id']}"


def test_run_followed_by_long_poll_succeeds(finished_run):
    assert finished_run["job"]["state"] == "succeeded", finished_run["job"]


def test_progress_at_the_end_counts_the_run_and_its_steps(finished_run):
    p = finished_run["job"]["progress"]
    assert p["runs_done"] == 1 and p["steps_done"] > 0, p


def test_result_has_e_kin_and_cost(daemon, finished_run):
    result = daemon.get(f"/v1/jobs/{finished_run['id']}/result")
    assert result["run"]["e_kin"]["value"] > 0, result["run"]["e_kin"]
    assert result["cost"]["cpu_seconds"] > 0, result["cost"]


def sample_rows(finished_run):
    return finished_run["db"].execute("SELECT step, e_kin FROM samples WHERE run_id = ? ORDER BY step",
                                      (finished_run["run"]["id"],)).fetchall()


def test_series_count_equals_the_samples_table(daemon, finished_run):
    series = daemon.get(f"/v1/runs/{finished_run['run']['id']}/series?quantity=e_kin,t_gran")
    rows = sample_rows(finished_run)
    assert series["count"] == len(rows) > 50, f"{series['count']} samples over HTTP, {len(rows)} rows"


def test_series_values_equal_the_sql_rows(daemon, finished_run):
    series = daemon.get(f"/v1/runs/{finished_run['run']['id']}/series?quantity=e_kin,t_gran")
    assert series["columns"]["e_kin"] == [r[1] for r in sample_rows(finished_run)]


def test_cycle_averages_stored(finished_run):
    cycles = finished_run["db"].execute("SELECT count(*) FROM cycle_averages WHERE run_id = ?",
                                        (finished_run["run"]["id"],)).fetchone()[0]
    assert cycles >= 1


def test_series_as_csv(daemon, finished_run):
    status, csv, r = daemon.request("GET", f"/v1/runs/{finished_run['run']['id']}/series?format=csv&every=10")
    assert status == 200 and r.getheader("Content-Type") == "text/csv", (status, r.getheader("Content-Type"))
    assert csv.startswith("step,time,e_kin,t_gran\n"), csv[:80]


def test_job_events_stored_in_order(finished_run):
    events = finished_run["db"].execute("SELECT state FROM job_events WHERE job_id = ? ORDER BY id",
                                        (finished_run["id"],)).fetchall()
    # accepted, started, run ended, succeeded
    assert [e[0] for e in events] == ["queued", "running", "running", "succeeded"]


def test_run_body_has_its_canonical_scene_and_summary(daemon, finished_run):
    run = daemon.get(f"/v1/runs/{finished_run['run']['id']}")
    assert run["scene"]["grains"]["count"] == 60, run["scene"]["grains"]
    assert run["summary"]["status"] == "completed", run["summary"].get("status")


@pytest.fixture(scope="module")
def sweep_job(daemon):
    job_id, _ = submit(daemon, {"kind": "sweep", "scene": small_scene(), "amplitudes": [0.03],
                                "frequencies": [1.5, 2.0, 2.5]})
    assert daemon.wait_job(job_id)["state"] == "succeeded"
    return job_id


@pytest.fixture(scope="module")
def sweep_result(daemon, sweep_job):
    return daemon.get(f"/v1/jobs/{sweep_job}/result")


def test_sweep_result_has_the_amplitude_with_its_three_points(sweep_result):
    amps = sweep_result["amplitudes"]
    assert [(a["amplitude"], a["points"]) for a in amps] == [(0.03, 3)], amps
    assert sweep_result["cost"]["runs"] == 3 and sweep_result["scaling"] is None, sweep_result["cost"]


def test_sweep_settles_its_layer_at_most_once(daemon, sweep_job):
    # The three frequencies share a settle key: at most one run settles (none when an earlier
    # run of this daemon stored the layer), and each run's phases add up to its steps.
    runs = [daemon.get(f"/v1/runs/{r['id']}")["summary"]
            for r in daemon.get(f"/v1/jobs/{sweep_job}/runs")["runs"]]
    assert len({s["settle_key"] for s in runs}) == 1, [s["settle_key"] for s in runs]
    assert sum(not s["settle_reused"] for s in runs) <= 1, [s["settle_reused"] for s in runs]
    for s in runs:
        assert sum(p["steps"] for p in s["phases"].values()) == s["steps"], s["phases"]
        assert (s["settle_steps"] == 0) == s["settle_reused"], s


def test_presets_listed_in_order(daemon):
    assert [p["name"] for p in daemon.get("/v1/presets")["presets"]] == ["quick", "standard", "stiff", "paper"]


def test_served_openapi_is_the_document_the_tests_check_against(daemon):
    # A build older than server/daemon/http/openapi.json would be checked against the wrong text.
    assert daemon.get("/v1/openapi.json") == OpenApi().doc, \
        "granlabd serves another openapi.json than server/daemon/http/openapi.json: rebuild it"


def test_schema_check_refuses_what_openapi_json_does_not_document(daemon):
    # The check itself must be able to fail: an extra member, a missing one, an unlisted status.
    health = daemon.get("/v1/health")
    for body, status, expect in [(dict(health, colour="red"), 200, "colour"),
                                 ({k: v for k, v in health.items() if k != "workers"}, 200, "workers"),
                                 (health, 418, "418")]:
        with pytest.raises(AssertionError, match=expect):
            check_response("GET", "/v1/health", status, "application/json", body)


# --- refusals, limits, connections ------------------------------------------------------

def test_cancel_of_an_ended_job_is_409(daemon, finished_run):
    status, p, _ = daemon.request("POST", f"/v1/jobs/{finished_run['id']}/cancel")
    assert status == 409 and "succeeded" in p["detail"], (status, p)


def test_result_of_a_cancelled_job_is_409(daemon):
    job_id, _ = submit(daemon, {"kind": "run", "scene": small_scene(2.15, 400)})
    daemon.request("POST", f"/v1/jobs/{job_id}/cancel")
    status, p, _ = daemon.request("GET", f"/v1/jobs/{job_id}/result")
    assert status == 409 and "cancelled" in p["detail"], (status, p)


def test_bad_query_parameter_400_names_it(daemon):
    status, p, _ = daemon.request("GET", "/v1/jobs?limit=0")
    assert status == 400 and [e["path"] for e in p["errors"]] == ["limit"], (status, p)


def test_invalid_sweep_422_names_the_field(daemon):
    status, p, r = daemon.request("POST", "/v1/jobs", {"kind": "sweep", "scene": small_scene(),
                                                       "amplitudes": [0.03], "frequencies": [2, "x"]})
    assert status == 422 and r.getheader("Content-Type") == "application/problem+json", status
    assert p["errors"][0]["path"] == "frequencies[1]", p


def test_oversized_body_refused_from_its_content_length(daemon):
    # A body over the limit is refused from its Content-Length, before it is read.
    with socket.create_connection(("127.0.0.1", daemon.port), timeout=10) as s:
        s.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  b"Content-Length: 2097152\r\n\r\n{")
        status, headers, body = read_response(s)
    assert status == 413
    ctype = headers.get("content-type", "")
    check_response("POST", "/v1/jobs", status, ctype, json.loads(body) if "json" in ctype else body.decode())


def test_unknown_job_404_names_it(daemon):
    status, p, _ = daemon.request("GET", "/v1/jobs/999")
    assert status == 404 and "999" in p["detail"], (status, p)


def test_keep_alive_serves_20_requests_on_one_connection(daemon):
    c = http.client.HTTPConnection("127.0.0.1", daemon.port, timeout=10)
    codes = [daemon.request("GET", "/v1/health", conn=c)[0] for _ in range(20)]
    c.close()
    assert codes == [200] * 20


def test_metrics_in_prometheus_text(daemon, finished_run):
    metrics = daemon.request("GET", "/metrics")[1]
    assert "granlab_workers 2" in metrics, metrics
    assert 'granlab_runs{state="succeeded"}' in metrics, metrics


@pytest.fixture(scope="module")
def token_daemon(build_dir, tmp_path_factory):
    token_file = tmp_path_factory.mktemp("token") / "token"
    token_file.write_text("lab-token-123\n")
    token_file.chmod(0o600)
    d = Daemon(build_dir, extra_args=["--token-file", str(token_file)]).start()
    yield d
    d.kill()


def test_without_the_token_401_names_the_scheme(token_daemon):
    status, p, r = token_daemon.request("GET", "/v1/jobs")
    assert status == 401 and r.getheader("WWW-Authenticate") == "Bearer", (status, p)


def test_with_the_token_accepted(token_daemon):
    status, p, _ = token_daemon.request("GET", "/v1/jobs", headers={"Authorization": "Bearer lab-token-123"})
    assert status == 200, (status, p)


def test_health_and_openapi_open_without_the_token(token_daemon):
    assert [token_daemon.request("GET", path)[0] for path in ("/v1/health", "/v1/openapi.json")] == [200, 200]


def refusal(build_dir, *args):
    p = subprocess.run([os.path.join(build_dir, "server", "granlabd"), *args],
                       capture_output=True, text=True, timeout=10)
    return p.returncode, p.stderr


def test_an_open_address_without_a_token_is_refused_before_listening(build_dir, tmp_path):
    code, err = refusal(build_dir, "--bind", "0.0.0.0", "--port", "0", "--database", str(tmp_path / "db"))
    assert code == 2 and 'bind: got "0.0.0.0"' in err and "unless token_file is set" in err, (code, err)
    assert not (tmp_path / "db").exists()


def test_a_token_file_others_can_read_is_refused_with_its_mode(build_dir, tmp_path):
    token_file = tmp_path / "token"
    token_file.write_text("lab-token-123\n")
    token_file.chmod(0o644)
    code, err = refusal(build_dir, "--token-file", str(token_file), "--port", "0",
                        "--database", str(tmp_path / "db"))
    assert code == 2 and "(mode 0644)" in err and f"chmod 600 {token_file}" in err, (code, err)
    assert "lab-token-123" not in err


def test_public_reads_serve_gets_and_keep_submissions_behind_the_token(build_dir, tmp_path):
    token_file = tmp_path / "token"
    token_file.write_text("lab-token-123\n")
    token_file.chmod(0o600)
    d = Daemon(build_dir, workdir=str(tmp_path),
               extra_args=["--token-file", str(token_file), "--public-reads"]).start()
    try:
        assert d.request("GET", "/v1/jobs")[0] == 200
        status, p, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": small_scene()})
        assert status == 401, (status, p)
        assert d.get("/v1/jobs")["jobs"] == []
    finally:
        d.kill()
    log = d.log_text()
    assert "token for submissions and cancellations" in log and "lab-token-123" not in log, log


# --- cancel, stop, restart, crash -------------------------------------------------------

def test_cancel_reaches_the_running_engine_within_a_second(own_daemon):
    d = own_daemon
    job_id, _ = submit(d, {"kind": "run", "scene": small_scene(2.0, measured_cycles=400)})
    wait_state(d, [job_id], "running")
    t0 = time.time()
    status, job, _ = d.request("POST", f"/v1/jobs/{job_id}/cancel")
    while "granlab_workers_busy 0" not in d.request("GET", "/metrics")[1] and time.time() - t0 < 5:
        time.sleep(0.02)
    dt = time.time() - t0
    assert status == 200 and job["state"] == "cancelled", (status, job)
    assert dt < 1.0, f"the engine stopped {dt:.3f} s after the cancel"


@pytest.fixture(scope="module")
def restart_scenario(build_dir):
    """Two long runs occupy both workers, a short one waits; SIGTERM, then a new start."""
    d = Daemon(build_dir).start()
    seen = {}
    try:
        long_ids = [submit(d, {"kind": "run", "scene": small_scene(2.0 + 0.01 * i, 400)})[0] for i in (1, 2)]
        short_id, _ = submit(d, {"kind": "run", "scene": small_scene(2.7)})
        wait_state(d, long_ids, "running")
        seen["short_before_stop"] = d.get(f"/v1/jobs/{short_id}")["state"]
        t0 = time.time()
        seen["stop_rc"] = d.stop(signal.SIGTERM)
        seen["stop_seconds"] = time.time() - t0
        db = sqlite3.connect(d.database)
        seen["run_states"] = dict(db.execute("SELECT job_id, state FROM runs WHERE job_id IN (?, ?, ?)",
                                             (*long_ids, short_id)).fetchall())
        db.close()
        d.start()
        wait_state(d, long_ids, "running")
        seen["long_after_restart"] = [d.get(f"/v1/jobs/{i}")["state"] for i in long_ids]
        seen["long_messages"] = [e["message"] for e in d.get(f"/v1/jobs/{long_ids[0]}/events")["events"]]
        for i in long_ids:
            d.request("POST", f"/v1/jobs/{i}/cancel")
        seen["short_after_restart"] = d.wait_job(short_id, timeout=60)["state"]
        seen["ids"] = (*long_ids, short_id)
        yield seen
    finally:
        d.kill()


class TestRestart:
    """One ctest entry: the six checks share one SIGTERM and restart (~5 s)."""

    def test_third_job_queues_behind_two_running(self, restart_scenario):
        assert restart_scenario["short_before_stop"] == "queued"

    def test_sigterm_exits_0_within_5_s(self, restart_scenario):
        assert restart_scenario["stop_rc"] == 0 and restart_scenario["stop_seconds"] < 5, restart_scenario

    def test_sigterm_leaves_every_unfinished_run_queued(self, restart_scenario):
        states = restart_scenario["run_states"]
        assert all(states[i] == "queued" for i in restart_scenario["ids"]), states

    def test_interrupted_jobs_run_again_after_restart(self, restart_scenario):
        assert restart_scenario["long_after_restart"] == ["running", "running"]

    def test_requeue_is_in_the_job_events(self, restart_scenario):
        msgs = restart_scenario["long_messages"]
        assert any("requeued" in m for m in msgs), msgs

    def test_queued_job_runs_after_restart(self, restart_scenario):
        assert restart_scenario["short_after_restart"] == "succeeded"


def test_sigkill_run_requeued_at_next_start(own_daemon):
    d = own_daemon
    job_id, _ = submit(d, {"kind": "run", "scene": small_scene(2.05, 400)})
    wait_state(d, [job_id], "running")
    d.stop(signal.SIGKILL)
    d.start()
    job = d.get(f"/v1/jobs/{job_id}")
    msgs = [e["message"] for e in d.get(f"/v1/jobs/{job_id}/events")["events"]]
    d.request("POST", f"/v1/jobs/{job_id}/cancel")
    assert job["state"] == "running", job
    assert "requeued: granlabd restarted while it ran" in msgs, msgs


def test_sigterm_after_work_is_a_clean_stop(own_daemon):
    job_id, _ = submit(own_daemon, {"kind": "run", "scene": small_scene(2.2)})
    own_daemon.wait_job(job_id)
    assert own_daemon.stop() == 0


# --- 50 clients at once -----------------------------------------------------------------

@pytest.fixture(scope="module")
def many_clients(daemon):
    n = 50
    ids, lock, errors_seen = {}, threading.Lock(), []

    def client(k):
        try:
            job_id, _ = submit(daemon, {"kind": "run", "scene": small_scene(3.0 + 0.01 * k)})
            with lock:
                ids[k] = job_id
            deadline = time.time() + 300
            while time.time() < deadline:
                s = daemon.get(f"/v1/jobs/{job_id}")["state"]
                if s in ("succeeded", "failed", "cancelled"):
                    return
                time.sleep(0.2)
            errors_seen.append(f"client {k}: job {job_id} still {s}")
        except Exception as e:  # noqa: BLE001 - every failure is reported by the checks
            errors_seen.append(f"client {k}: {e!r}")

    threads = [threading.Thread(target=client, args=(k,)) for k in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    jobs = daemon.get("/v1/jobs?limit=500")["jobs"]
    return {"n": n, "ids": set(ids.values()), "errors": errors_seen,
            "mine": [j for j in jobs if j["id"] in set(ids.values())]}


class TestManyClients:
    """One ctest entry: both checks look at the same 50 jobs (~10 s)."""

    def test_50_concurrent_clients_without_errors(self, many_clients):
        assert not many_clients["errors"], many_clients["errors"][:3]

    def test_50_clients_get_50_distinct_jobs_that_succeed(self, many_clients):
        mine, n = many_clients["mine"], many_clients["n"]
        assert len(many_clients["ids"]) == n and len(mine) == n, f"{len(many_clients['ids'])} ids, {len(mine)} listed"
        assert all(j["state"] == "succeeded" for j in mine), [j["state"] for j in mine]


# --- configuration precedence -----------------------------------------------------------

@pytest.fixture
def config_file(tmp_path):
    cfg = tmp_path / "granlabd.json"
    cfg.write_text(json.dumps({"workers": 3, "http_threads": 1}))
    return cfg


def workers_reported(build_dir, workdir, cfg, workers, env):
    d = Daemon(build_dir, workdir=str(workdir), workers=workers, extra_args=["--config", str(cfg)],
               env=env).start()
    try:
        return d.get("/v1/health")["workers"]
    finally:
        d.stop()


def test_environment_overrides_the_config_file(build_dir, tmp_path, config_file):
    env = dict(os.environ, GRANLAB_WORKERS="4")
    assert workers_reported(build_dir, tmp_path, config_file, None, env) == 4


def test_workers_flag_overrides_the_environment(build_dir, tmp_path, config_file):
    env = dict(os.environ, GRANLAB_WORKERS="4")
    assert workers_reported(build_dir, tmp_path, config_file, 5, env) == 5


def test_unknown_config_key_refused(build_dir, tmp_path):
    cfg = tmp_path / "granlabd.json"
    cfg.write_text(json.dumps({"workers": 3, "colour": "red"}))
    p = subprocess.run([os.path.join(build_dir, "server", "granlabd"), "--config", str(cfg)],
                       capture_output=True, text=True, timeout=10)
    assert p.returncode == 2 and "colour" in p.stderr, (p.returncode, p.stderr)
