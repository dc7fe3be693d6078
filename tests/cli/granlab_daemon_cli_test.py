"""granlab's daemon commands against a real granlabd: every command, --json output parsed and
checked, exit codes, unit parsing (and a bad unit), non-terminal output, a stopped daemon.
One ctest entry per test function or class (ctest: granlab_daemon_cli.<check>):
    python3 -m pytest -c tests/pytest.ini tests/cli/granlab_daemon_cli_test.py --build-dir BUILD"""
import json
import os
import re
import subprocess

import pytest

from daemon_process import Daemon, small_scene

QUICK_SWEEP = ["--set", "grains.count=60", "--set", "channel.length=0.02016", "--set", "contact.kn=1e4",
               "--set", "integrator.kind=verlet", "--set", "run.transient_cycles=0",
               "--set", "run.measured_cycles=1"]


@pytest.fixture(scope="module")
def granlab(build_dir):
    binary = os.path.join(build_dir, "client", "granlab")

    def run(*args, env=None, stdin=None):
        e = dict(os.environ, **(env or {}))
        p = subprocess.run([binary, *args], capture_output=True, text=True, timeout=300, env=e, input=stdin)
        return p.returncode, p.stdout, p.stderr
    return run


@pytest.fixture(scope="module")
def server(daemon):
    return ["--server", f"http://127.0.0.1:{daemon.port}"]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("granlab_cli")


@pytest.fixture(scope="module")
def scene_file(workdir):
    path = workdir / "scene.json"
    path.write_text(json.dumps(small_scene()))
    return str(path)


@pytest.fixture(scope="module")
def waited_run(granlab, server, scene_file):
    rc, out, err = granlab("submit", scene_file, "--wait", "--json", *server)
    assert out, f"submit --wait --json printed nothing (exit {rc}): {err}"
    return {"rc": rc, "job": json.loads(out), "err": err}


@pytest.fixture(scope="module")
def run_id(daemon, waited_run):
    return daemon.get(f"/v1/jobs/{waited_run['job']['id']}/runs")["runs"][0]["id"]


@pytest.fixture(scope="module")
def sweep(granlab, server):
    """A three-point sweep submitted with units and a range, then waited for."""
    rc, out, err = granlab("submit", "--preset", "ristow1997", *QUICK_SWEEP, "--amplitude", "3cm",
                           "--frequency", "2.0:3.0:3", *server)
    assert rc == 0, f"submit sweep: exit {rc}: {err}"
    wait_rc, _, _ = granlab("wait", out.strip(), "--timeout", "5m", *server)
    return {"out": out, "id": int(out.strip()), "wait_rc": wait_rc}


class TestWaitedRun:
    """One ctest entry: the run is submitted and waited for once for these checks."""

    def test_submit_wait_json_succeeds(self, waited_run):
        assert waited_run["rc"] == 0 and waited_run["job"]["state"] == "succeeded", waited_run

    def test_progress_on_stderr_without_carriage_returns(self, waited_run):
        assert "job " in waited_run["err"] and "\r" not in waited_run["err"], waited_run["err"]

    def test_series_csv(self, granlab, server, run_id):
        rc, out, _ = granlab("series", str(run_id), "--quantity", "e_kin,t_gran", "--every", "10", *server)
        lines = out.strip().splitlines()
        assert rc == 0 and lines[0] == "step,e_kin,t_gran" and len(lines) > 5, (rc, lines[:3], len(lines))

    def test_series_json(self, granlab, server, run_id):
        rc, out, _ = granlab("series", str(run_id), "--format", "json", *server)
        assert rc == 0 and json.loads(out)["count"] > 50, rc

    def test_jobs_table(self, granlab, server, waited_run):
        rc, out, _ = granlab("jobs", *server)
        assert rc == 0 and out.splitlines()[0].split()[:3] == ["ID", "KIND", "STATE"], (rc, out)

    def test_show_json(self, granlab, server, waited_run):
        rc, out, _ = granlab("show", str(waited_run["job"]["id"]), "--json", *server)
        assert rc == 0 and json.loads(out)["id"] == waited_run["job"]["id"], (rc, out)

    def test_show_text_gives_steps_in_figures_with_share_and_eta(self, granlab, server, waited_run):
        rc, out, _ = granlab("show", str(waited_run["job"]["id"]), *server)
        assert rc == 0 and re.search(r"steps [0-9.e+]+ of [0-9.e+]+ \([0-9.]+ %\), ETA \S+", out), out


class TestSweep:
    """One ctest entry: these checks share one three-run sweep."""

    def test_submit_sweep_prints_the_id_alone_on_stdout(self, sweep):
        assert sweep["out"].strip().isdigit() and sweep["out"].endswith("\n"), sweep["out"]

    def test_units_and_ranges_reach_the_request(self, daemon, sweep):
        body = daemon.get(f"/v1/jobs/{sweep['id']}")["request"]
        assert body["amplitudes"] == [0.03] and body["frequencies"] == [2.0, 2.5, 3.0], body

    def test_wait_exits_0_when_the_job_succeeds(self, sweep):
        assert sweep["wait_rc"] == 0

    def test_result_json_is_the_apis_result(self, granlab, server, sweep):
        rc, out, _ = granlab("result", str(sweep["id"]), "--json", *server)
        res = json.loads(out)
        assert rc == 0 and res["amplitudes"][0]["amplitude"] == 0.03 and res["cost"]["runs"] == 3, (rc, res)

    def test_result_table_has_the_papers_values(self, granlab, server, sweep):
        rc, out, _ = granlab("result", str(sweep["id"]), *server)
        assert rc == 0, rc
        for text in ("f_c (Hz)", "paper", "λ(E_kin)", "cost:"):
            assert text in out, f"{text!r} missing from:\n{out}"

    @pytest.mark.parametrize("ext", ["png", "svg"])
    def test_plot_writes_an_image(self, granlab, server, sweep, workdir, ext):
        path = workdir / f"sweep.{ext}"
        rc, _, err = granlab("plot", str(sweep["id"]), "-o", str(path), *server)
        assert rc == 0, (rc, err)
        assert path.stat().st_size > 5000, f"{path.stat().st_size} bytes"

    def test_plot_refuses_other_formats_by_name(self, granlab, server, sweep, workdir):
        rc, _, err = granlab("plot", str(sweep["id"]), "-o", str(workdir / "x.jpg"), *server)
        assert rc == 1 and ".png or .svg" in err, (rc, err)

    def test_jobs_json_filters_by_state(self, granlab, server, waited_run, sweep):
        rc, out, _ = granlab("jobs", "--json", "--state", "succeeded", *server)
        ids = [j["id"] for j in json.loads(out)["jobs"]]
        assert rc == 0 and waited_run["job"]["id"] in ids and sweep["id"] in ids, (rc, ids)


@pytest.fixture(scope="module")
def long_job(granlab, server, workdir):
    """A long run: waited for 1 s, cancelled, watched, cancelled again."""
    path = workdir / "long.json"
    path.write_text(json.dumps(small_scene(2.0, 400)))
    rc, out, err = granlab("submit", str(path), *server)
    assert rc == 0, err
    job_id = out.strip()
    seen = {"wait": granlab("wait", job_id, "--timeout", "1s", *server),
            "cancel": granlab("cancel", job_id, "--json", *server)}
    seen["watch"] = granlab("watch", job_id, *server)
    seen["cancel_again"] = granlab("cancel", job_id, *server)
    return seen


class TestLongJob:
    """One ctest entry: the states of one long job, waited for, cancelled, watched."""

    def test_wait_timeout_on_a_long_job_exits_3(self, long_job):
        assert long_job["wait"][0] == 3, long_job["wait"]

    def test_cancel_json(self, long_job):
        rc, out, _ = long_job["cancel"]
        assert rc == 0 and json.loads(out)["state"] == "cancelled", (rc, out)

    def test_watch_on_a_cancelled_job_exits_2(self, long_job):
        assert long_job["watch"][0] == 2, long_job["watch"]

    def test_cancel_again_exits_1_with_the_servers_words(self, long_job):
        rc, _, err = long_job["cancel_again"]
        assert rc == 1 and "409" in err, (rc, err)


@pytest.fixture(scope="module")
def fc_job(granlab, server):
    return granlab("fc", "--preset", "ristow1997_quick", "--set", "grains.count=60", "--set",
                   "channel.length=0.02016", "--set", "run.transient_cycles=0", "--set",
                   "run.measured_cycles=1", "--amplitude", "30mm", "--tolerance", "10%",
                   "--max-runs", "12", "--wait", "--json", *server)


class TestFcJob:
    """One ctest entry: the f_c search runs once for both checks."""

    def test_fc_wait_json_carries_units_and_tolerance(self, fc_job):
        rc, out, err = fc_job
        assert out, f"fc --wait --json printed nothing (exit {rc}): {err}"
        job = json.loads(out)
        assert job["kind"] == "fc_search", job["kind"]
        assert job["request"]["amplitude"] == 0.03 and job["request"]["tolerance"] == 0.1, job["request"]
        assert rc == (0 if job["state"] == "succeeded" else 5), f"{job['state']}, exit {rc}"

    def test_fc_result_names_the_points_of_its_line(self, granlab, server, fc_job):
        job = json.loads(fc_job[1])
        rc, out, _ = granlab("result", str(job["id"]), "--json", *server)
        a = json.loads(out)["amplitudes"][0]
        rc, text, _ = granlab("result", str(job["id"]), *server)
        assert rc == 0, rc
        if a["fc"] is None:  # the small layer's search may end undetermined: its reason is shown
            assert "f_c: " + a["analysis"]["fc"]["reason"] in text, text
        else:
            w = a["analysis"]["fc"]["window"]
            assert w["rule"] == "join" and w["points"] >= 3, w
            assert f"f_c's line: {w['points']} T_gran points" in text, text


def test_bad_unit_names_the_option_value_and_units(granlab, server):
    rc, _, err = granlab("fc", "--amplitude", "3 parsecs", *server)
    assert rc == 1 and "--amplitude" in err and "parsecs" in err and "cm" in err, (rc, err)


def test_negative_frequency_refused_by_the_client(granlab, server, scene_file):
    rc, _, err = granlab("submit", scene_file, "--amplitude", "3cm", "--frequency", "-1", *server)
    assert rc == 1 and "--frequency" in err, (rc, err)


def test_servers_field_error_is_shown(granlab, server, workdir):
    path = workdir / "bad.json"
    path.write_text(json.dumps(dict(small_scene(), grains={"count": -5})))
    rc, _, err = granlab("submit", str(path), *server)
    assert rc == 1 and "scene.grains.count" in err, (rc, err)


def test_server_status_json(granlab, server):
    rc, out, _ = granlab("server", "status", "--json", *server)
    assert rc == 0 and json.loads(out)["workers"] == 2, (rc, out)


def test_granlab_server_variable_used_without_server_option(granlab, daemon):
    rc, _, err = granlab("jobs", "--json", env={"GRANLAB_SERVER": f"http://127.0.0.1:{daemon.port}"})
    assert rc == 0, (rc, err)


def test_help_exit_codes(granlab):
    rc, out, _ = granlab("help", "exit-codes")
    assert rc == 0 and "3  wait --timeout" in out, (rc, out)


@pytest.fixture(scope="module")
def token_server(build_dir, workdir):
    """A daemon that wants a token."""
    token_file = workdir / "token"
    token_file.write_text("lab-token-123\n")
    token_file.chmod(0o600)
    d = Daemon(build_dir, extra_args=["--token-file", str(token_file)]).start()
    yield {"server": ["--server", f"http://127.0.0.1:{d.port}"], "token_file": str(token_file)}
    d.stop()


def test_no_token_exits_4(granlab, token_server):
    rc, _, err = granlab("jobs", *token_server["server"])
    assert rc == 4 and "401" in err, (rc, err)


def test_token_file_option_accepted(granlab, token_server):
    rc, _, err = granlab("jobs", "--token-file", token_server["token_file"], *token_server["server"])
    assert rc == 0, (rc, err)


def test_granlab_token_file_variable_accepted(granlab, token_server):
    rc, _, err = granlab("jobs", *token_server["server"], env={"GRANLAB_TOKEN_FILE": token_server["token_file"]})
    assert rc == 0, (rc, err)


def test_stopped_daemon_is_one_line(granlab, build_dir):
    d = Daemon(build_dir).start()
    d.stop()
    rc, _, err = granlab("jobs", "--server", f"http://127.0.0.1:{d.port}")
    assert rc == 1 and "no granlabd at" in err and err.count("\n") == 1, (rc, err)


def test_server_audit_shows_who_did_what_to_an_admin_only(granlab, build_dir, workdir, scene_file):
    """Named tokens made by granlabd --add-token; alice submits, bob (read) tries to; the admin
    reads both in `granlab server audit`, alice may not read it."""
    granlabd = os.path.join(build_dir, "server", "granlabd")
    tokens = workdir / "named-tokens"
    mine = {}
    for name, role in (("alice", "submit"), ("bob", "read"), ("root", "admin")):
        p = subprocess.run([granlabd, "--token-file", str(tokens), "--add-token", name, role],
                           capture_output=True, text=True, timeout=30)
        assert p.returncode == 0, p.stderr
        mine[name] = workdir / f"{name}.token"
        mine[name].write_text(p.stdout.strip() + "\n")
        mine[name].chmod(0o600)
    d = Daemon(build_dir, extra_args=["--token-file", str(tokens)]).start()
    try:
        server = ["--server", f"http://127.0.0.1:{d.port}"]
        rc, out, err = granlab("submit", scene_file, "--token-file", str(mine["alice"]), *server)
        assert rc == 0, (rc, err)
        job = int(out.strip())
        rc, _, err = granlab("submit", scene_file, "--token-file", str(mine["bob"]), *server)
        assert rc == 4 and "403" in err, (rc, err)
        rc, _, err = granlab("server", "audit", "--token-file", str(mine["alice"]), *server)
        assert rc == 4 and "admin role" in err, (rc, err)
        rc, out, err = granlab("server", "audit", "--json", "--token-file", str(mine["root"]), *server)
        assert rc == 0, (rc, err)
        entries = json.loads(out)["entries"]
        assert [(e["user"], e["action"], e["status"]) for e in entries] == [
            ("bob", "submit", 403), ("alice", "submit", 202)], entries
        assert entries[1]["target"] == f"job {job}"
        rc, out, err = granlab("server", "audit", "--user", "alice", "--token-file", str(mine["root"]), *server)
        assert rc == 0 and f"job {job}" in out and "bob" not in out, (rc, out, err)
        for t in mine.values():
            assert t.read_text().strip() not in out
    finally:
        d.stop()
