"""granlab movie and granlab plot --run against a real granlabd: a film of a run's frames (one
picture per frame, H.264, discs coloured by speed, not a blank picture), the phase-resolved
E_kin plot of a run, and clear refusals (a run without frames, a wrong file name).
    python3 -m pytest -c tests/pytest.ini tests/cli/movie_cli_test.py --build-dir BUILD"""
import json
import os
import subprocess

import pytest

from daemon_process import Daemon, small_scene

PHASES = [k / 10 for k in range(10)]


@pytest.fixture(scope="module")
def served(build_dir):
    d = Daemon(build_dir, workers=2).start()
    ids = {}
    for name, snapshots in (("filmed", {"every_cycles": 1, "phases": PHASES}), ("plain", None)):
        scene = small_scene(frequency=2.0, measured_cycles=2)
        if snapshots:
            scene["output"] = {"snapshots": snapshots}
        status, job, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": scene})
        assert status == 202, job
        assert d.wait_job(job["id"])["state"] == "succeeded"
        ids[name] = (job["id"], d.get(f"/v1/jobs/{job['id']}/runs")["runs"][0]["id"])
    yield d, ids
    d.stop()


def granlab(build_dir, daemon, *args):
    return subprocess.run([os.path.join(build_dir, "client", "granlab"), *args,
                           "--server", f"http://127.0.0.1:{daemon.port}"],
                          capture_output=True, text=True, timeout=300)


def probe(path):
    r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                        "stream=codec_name,width,height,nb_read_frames,r_frame_rate", "-of", "json",
                        str(path)], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)["streams"][0]


def test_a_movie_has_a_picture_per_frame_coloured_by_speed(build_dir, served, tmp_path):
    d, ids = served
    _, run = ids["filmed"]
    out = tmp_path / "layer.mp4"
    r = granlab(build_dir, d, "movie", str(run), "-o", str(out), "--fps", "10")
    assert r.returncode == 0, r.stderr
    frames = d.get(f"/v1/runs/{run}/frames")["count"]
    assert frames == 2 * len(PHASES)
    s = probe(out)
    assert s["codec_name"] == "h264" and s["width"] == 1280 and s["r_frame_rate"] == "10/1", s
    assert int(s["nb_read_frames"]) == frames
    assert f"{frames} frames of run {run}" in r.stderr
    # One picture as raw RGB: the discs are coloured (saturated pixels), not a blank plot.
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", str(out), "-frames:v", "1", "-f", "rawvideo",
                          "-pix_fmt", "rgb24", "-"], capture_output=True, check=True).stdout
    assert len(raw) == 3 * s["width"] * s["height"]
    coloured = sum(1 for i in range(0, len(raw), 3)
                   if max(raw[i:i + 3]) - min(raw[i:i + 3]) > 80)
    assert coloured > 5000, coloured


def test_a_run_without_frames_or_a_wrong_name_is_refused(build_dir, served, tmp_path):
    d, ids = served
    _, plain = ids["plain"]
    r = granlab(build_dir, d, "movie", str(plain), "-o", str(tmp_path / "x.mp4"))
    assert r.returncode == 1 and "output.snapshots" in r.stderr, r.stderr
    _, filmed = ids["filmed"]
    r = granlab(build_dir, d, "movie", str(filmed), "-o", str(tmp_path / "x.avi"))
    assert r.returncode == 1
    assert 'got "' + str(tmp_path / "x.avi") + '"; allowed: a file name ending in .mp4' in r.stderr
    r = granlab(build_dir, d, "movie", str(filmed), "-o", str(tmp_path / "x.mp4"), "--window", "5", "1")
    assert r.returncode == 1 and "--window: got 5 1; allowed: FROM TO in mm" in r.stderr, r.stderr
    r = granlab(build_dir, d, "movie", "9999", "-o", str(tmp_path / "x.mp4"))
    assert r.returncode != 0 and "9999" in r.stderr, r.stderr
    assert not os.path.exists(tmp_path / "x.mp4")


def test_plot_of_a_run_shows_e_kin_over_one_cycle(build_dir, served, tmp_path):
    d, ids = served
    job, run = ids["plain"]
    out = tmp_path / "run.svg"
    r = granlab(build_dir, d, "plot", "--run", str(run), "-o", str(out), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {"run_id": run, "file": str(out)}
    svg = out.read_text()
    assert "phase tau = t f - cycle (periods)" in svg and "mean of 2 measured cycles" in svg
    # A job of one run plots that run.
    png = tmp_path / "job.png"
    r = granlab(build_dir, d, "plot", str(job), "-o", str(png), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["run_id"] == run
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
