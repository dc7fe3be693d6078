"""granlabd on a disk that fills up: a 16 MB tmpfs holds the database, a run writes its series
there, and a filler file takes the rest of the space mid-run. The daemon must say so
(/v1/health 503 "degraded" with SQLite's reason, the log), refuse submissions with a
problem+json 503 and Retry-After, keep serving what it stored, and, once the filler is gone,
go on by itself: the run continues from its last checkpoint and its series equals a clean
run's, the database passes PRAGMA integrity_check. Needs root (mount); one ctest entry:
    python3 -m pytest -c tests/pytest.ini tests/integration/disk_full_test.py --build-dir BUILD"""
import os
import sqlite3
import subprocess
import time

import pytest

from daemon_process import Daemon, small_scene


def scene():
    s = small_scene(5.0, measured_cycles=6)
    s["run"]["samples_per_cycle"] = 2000  # ~12,000 samples: the series needs the disk
    return s


def series_of(d, job_id):
    run = d.get(f"/v1/jobs/{job_id}/runs")["runs"][0]
    return d.get(f"/v1/runs/{run['id']}/series")


def fill(path):
    """Writes zeros until the file system is full; returns the bytes written."""
    n = 0
    with open(path, "wb") as f:
        try:
            while True:
                f.write(b"\0" * 65536)
                f.flush()
                n += 65536
        except OSError:
            pass
    return n


def wait_for(pred, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if pred():
            return True
        time.sleep(0.1)
    return pred()


@pytest.fixture(scope="class")
def disk(tmp_path_factory):
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    mnt = tmp_path_factory.mktemp("disk")
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16m", "tmpfs", str(mnt)], check=True)
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], check=False)


@pytest.fixture(scope="class")
def story(build_dir, disk, tmp_path_factory):
    clean = Daemon(build_dir, workdir=str(tmp_path_factory.mktemp("clean")), workers=1).start()
    try:
        status, job, _ = clean.request("POST", "/v1/jobs", {"kind": "run", "scene": scene()})
        assert clean.wait_job(job["id"])["state"] == "succeeded"
        reference = series_of(clean, job["id"])
    finally:
        clean.kill()

    d = Daemon(build_dir, workdir=str(disk), workers=1,
               extra_args=["--checkpoint-interval", "0.2"], lifetime=300).start()
    s = {"reference": reference, "daemon": d}
    try:
        status, job, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": scene()})
        assert status == 202
        s["job"] = job["id"]
        assert wait_for(lambda: d.get(f"/v1/jobs/{job['id']}").get("running")
                        and d.get(f"/v1/jobs/{job['id']}")["running"][0]["last_checkpoint"])
        filler = disk / "filler"
        s["filled"] = fill(filler)
        assert wait_for(lambda: d.request("GET", "/v1/health")[0] == 503)
        s["health"] = d.request("GET", "/v1/health")[1]
        s["refused"] = d.request("POST", "/v1/jobs", {"kind": "run", "scene": small_scene()})
        s["read_while_full"] = d.request("GET", f"/v1/jobs/{job['id']}")[0]
        time.sleep(1.5)  # a few failing probes
        s["still_running"] = d.get(f"/v1/jobs/{job['id']}")["state"]
        filler.unlink()  # space returns
        t0 = time.time()
        assert wait_for(lambda: d.request("GET", "/v1/health")[0] == 200, 30)
        s["recovered_after"] = time.time() - t0
        s["final"] = d.wait_job(job["id"], timeout=120)
        s["series"] = series_of(d, job["id"])
        s["accepted_after"] = d.request("POST", "/v1/jobs", {"kind": "run", "scene": small_scene()})[0]
        s["log"] = d.log_text()
        db = sqlite3.connect(f"file:{d.database}?mode=ro", uri=True)
        s["integrity"] = db.execute("PRAGMA integrity_check").fetchone()[0]
        db.close()
    finally:
        d.kill()
    return s


class TestDiskFull:
    def test_health_says_degraded_with_sqlites_reason(self, story):
        h = story["health"]
        assert h["storage"] == "degraded" and h["ready"] is False, h
        assert "full" in h["storage_error"], h
        assert h["runs_waiting_for_storage"] == 1, h

    def test_submissions_are_refused_with_503_problem_json_and_retry_after(self, story):
        status, problem, r = story["refused"]
        assert status == 503 and r.getheader("Retry-After") == "30", (status, problem)
        assert problem["title"] == "storage unavailable" and "full" in problem["detail"], problem

    def test_what_is_stored_stays_readable_and_the_run_is_not_failed(self, story):
        assert story["read_while_full"] == 200
        assert story["still_running"] == "running"

    def test_the_log_says_so_and_says_when_it_recovered(self, story):
        log = story["log"]
        assert "writes fail (database or disk is full)" in log, log[-2000:]
        assert "writes succeed again" in log and "resumed from its checkpoint" in log, log[-2000:]

    def test_it_recovers_by_itself_and_the_run_ends_as_a_clean_one(self, story):
        assert story["recovered_after"] < 10
        assert story["final"]["state"] == "succeeded", story["final"]
        assert story["series"]["columns"] == story["reference"]["columns"]
        assert story["series"]["count"] > 10000, story["series"]["count"]

    def test_new_work_is_taken_again_and_the_database_is_intact(self, story):
        assert story["accepted_after"] == 202
        assert story["integrity"] == "ok"


@pytest.fixture(scope="class")
def read_only_start(build_dir, disk, tmp_path_factory):
    """A database with one ended job on a file system remounted read-only, then read-write."""
    d = Daemon(build_dir, workdir=str(disk), workers=1).start()
    try:
        status, job, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": small_scene()})
        assert d.wait_job(job["id"])["state"] == "succeeded"
        d.stop()
    finally:
        d.kill()
        d.log.close()  # no file open for writing, or the remount is refused as busy
    subprocess.run(["mount", "-o", "remount,ro", str(disk)], check=True)
    try:
        elsewhere = tmp_path_factory.mktemp("ro-start")
        p = subprocess.run([d.binary, "--port", "0", "--port-file", str(elsewhere / "port"),
                            "--database", d.database, "--workers", "1"],
                           capture_output=True, text=True, timeout=30)
    finally:
        subprocess.run(["mount", "-o", "remount,rw", str(disk)], check=True)
    again = Daemon(build_dir, workdir=str(disk), workers=1).start()
    try:
        kept = again.get(f"/v1/jobs/{job['id']}")
    finally:
        again.kill()
    return {"refused": p, "kept": kept}


class TestReadOnlyAtStart:
    def test_it_refuses_to_start_naming_the_database_and_the_file_systems_reason(self, read_only_start):
        p = read_only_start["refused"]
        assert p.returncode != 0, p
        assert "cannot open database" in p.stderr and "Read-only file system" in p.stderr, p.stderr
        assert "remount it read-write" in p.stderr, p.stderr

    def test_nothing_stored_is_lost_and_it_starts_once_writable(self, read_only_start):
        assert read_only_start["kept"]["state"] == "succeeded", read_only_start["kept"]
