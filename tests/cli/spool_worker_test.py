"""granlab-sim --spool DIR, the Slurm executor's worker, without Slurm: what it leaves in the
spool, a SIGTERM (Slurm's time limit) that checkpoints and a second job that continues from it
bit for bit, a stored settled layer that drives as the run that settled it, and a scene it
cannot run. One check per test function (ctest: spool_worker.<check>):
    python3 -m pytest -c tests/pytest.ini tests/cli/spool_worker_test.py --build-dir BUILD"""
import json
import os
import shutil
import signal
import subprocess
import time

import pytest

SCENE = {"grains": {"count": 60}, "channel": {"length": 0.02016}, "contact": {"kn": 1e4},
         "integrator": {"kind": "verlet"}, "drive": {"amplitude": 0.03, "frequency": 2.0},
         "run": {"transient_cycles": 1, "measured_cycles": 12, "samples_per_cycle": 500}}
RECORD = 80  # bytes per sample record (server/spool/run_spool.hpp)


@pytest.fixture(scope="module")
def sim(build_dir):
    return os.path.join(build_dir, "server", "granlab-sim")


def spool(tmp_path, name, scene=SCENE):
    d = tmp_path / name
    d.mkdir()
    (d / "scene.json").write_text(json.dumps(scene))
    return d


def work(sim, d, *extra):
    return subprocess.run([sim, "--spool", str(d), *extra], capture_output=True, text=True,
                          timeout=300)


@pytest.fixture(scope="module")
def whole(sim, tmp_path_factory):
    """One uninterrupted spooled run: the reference for the others."""
    d = spool(tmp_path_factory.mktemp("whole"), "run")
    r = work(sim, d)
    assert r.returncode == 0, r.stderr
    return d


def result(d):
    return json.loads((d / "result.json").read_text())


def test_a_run_leaves_its_result_samples_and_layer(whole):
    res = result(whole)
    assert res["status"] == "completed"
    assert res["samples"] > 0
    assert os.path.getsize(whole / "samples.bin") == res["samples"] * RECORD
    assert len(res["cycles"]) == 13 and res["e_kin"]["count"] == 12  # the transient one too
    layer = json.loads((whole / "settled_out.json").read_text())
    assert len(layer["grains"]) == 60 and layer["settle_steps"] > 0
    assert len(res["final_state"]) == 60


def test_sigterm_checkpoints_and_the_next_job_continues_bit_for_bit(sim, whole, tmp_path):
    d = spool(tmp_path, "stopped")
    p = subprocess.Popen([sim, "--spool", str(d), "--checkpoint-seconds", "0.2"],
                         stderr=subprocess.PIPE, text=True)
    # Stop it once it is well into the drive: a checkpoint has been taken.
    deadline = time.time() + 60
    while not (d / "checkpoint.bin").exists() and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(0.3)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    if p.returncode == 0:
        pytest.fail("the run ended before the signal; make SCENE longer")
    assert p.returncode == 4, err
    assert not (d / "result.json").exists(), "a stopped job leaves no result"
    assert (d / "checkpoint.bin").exists()
    again = work(sim, d)
    assert again.returncode == 0, again.stderr
    assert "resuming from the checkpoint" in again.stderr
    a, b = result(whole), result(d)
    for key in ("samples", "steps", "cycles", "e_kin", "t_gran", "final_state"):
        assert a[key] == b[key], key
    assert (whole / "samples.bin").read_bytes() == (d / "samples.bin").read_bytes()


def test_a_stored_settled_layer_drives_as_the_run_that_settled_it(sim, whole, tmp_path):
    d = spool(tmp_path, "from_layer")
    shutil.copy(whole / "settled_out.json", d / "settled_layer.json")
    r = work(sim, d)
    assert r.returncode == 0, r.stderr
    assert not (d / "settled_out.json").exists(), "it did not settle again"
    a, b = result(whole), result(d)
    assert b["summary"]["settle_reused"] is True
    for key in ("samples", "cycles", "e_kin", "t_gran", "final_state"):
        assert a[key] == b[key], key
    assert (whole / "samples.bin").read_bytes() == (d / "samples.bin").read_bytes()


def test_a_scene_it_cannot_run_is_a_failed_result_naming_the_field(sim, tmp_path):
    d = spool(tmp_path, "bad", dict(SCENE, contact={"kn": -5}))
    r = work(sim, d)
    assert r.returncode == 1
    res = result(d)
    assert res["status"] == "failed"
    assert "contact.kn" in res["error"] and "-5" in res["error"], res["error"]
