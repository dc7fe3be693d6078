"""A run's particle frames through granlabd: GET /v1/runs/{id}/frames lists them,
/frames/{k}?format=vtp|dump serves each (the kinetic energy of the dump is the stored sample's
e_kin at its step), a cached run serves its source's, bad input is refused naming the field,
and `granlab frames RUN -o DIR` writes what ParaView and OVITO open. One ctest entry per test.
    python3 -m pytest -c tests/pytest.ini tests/integration/frames_api_test.py --build-dir B"""
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

from daemon_process import Daemon, small_scene

GRAINS = 60


def scene():
    s = small_scene(frequency=2.0, measured_cycles=2)
    s["output"] = {"snapshots": {"every_cycles": 1, "phases": [0, 0.5]}}
    return s


@pytest.fixture(scope="module")
def daemon(build_dir):
    d = Daemon(build_dir, workers=2).start()
    yield d
    d.stop()


@pytest.fixture(scope="module")
def run_id(daemon):
    status, job, _ = daemon.request("POST", "/v1/jobs", {"kind": "run", "scene": scene()})
    assert status == 202, job
    assert daemon.wait_job(job["id"])["state"] == "succeeded"
    return daemon.get(f"/v1/jobs/{job['id']}/runs")["runs"][0]["id"]


def test_the_frames_are_listed_in_time_order(daemon, run_id):
    frames = daemon.get(f"/v1/runs/{run_id}/frames")
    assert frames["count"] == 4, frames  # two cycles, two phases each
    assert [f["k"] for f in frames["frames"]] == [0, 1, 2, 3]
    assert [f["cycle"] for f in frames["frames"]] == [0, 0, 1, 1]
    assert all(f["grains"] == GRAINS for f in frames["frames"])


def test_a_frame_as_vtp_and_as_dump_with_the_samples_e_kin(daemon, run_id):
    status, vtp, r = daemon.request("GET", f"/v1/runs/{run_id}/frames/2?format=vtp")
    assert status == 200 and r.getheader("Content-Type") == "application/xml"
    piece = ET.fromstring(vtp).find("PolyData/Piece")
    assert piece.get("NumberOfPoints") == str(GRAINS)
    status, dump, _ = daemon.request("GET", f"/v1/runs/{run_id}/frames/2?format=dump")
    assert status == 200
    lines = dump.split("\n")
    step = int(lines[1])
    atoms = [l.split() for l in lines[9:9 + GRAINS]]
    e_kin = sum(float(a[10]) * (float(a[5]) ** 2 + float(a[6]) ** 2) for a in atoms) / (2 * GRAINS)
    series = daemon.get(f"/v1/runs/{run_id}/series?quantity=step,e_kin")["columns"]
    assert e_kin == series["e_kin"][series["step"].index(step)]


def test_the_bottom_row_of_a_frame_in_the_lab_frame_moves_with_the_container(daemon):
    s = scene()
    s["output"]["snapshots"]["frame"] = "lab"
    status, job, _ = daemon.request("POST", "/v1/jobs", {"kind": "run", "scene": s})
    assert status == 202 and daemon.wait_job(job["id"])["state"] == "succeeded"
    run = daemon.get(f"/v1/jobs/{job['id']}/runs")["runs"][0]["id"]
    first_x, shift = [], []
    for k in (0, 1):
        status, vtp, r = daemon.request("GET", f"/v1/runs/{run}/frames/{k}?format=bottom_vtp")
        assert status == 200 and r.getheader("Content-Type") == "application/xml"
        first_x.append(float(ET.fromstring(vtp).find("PolyData/Piece/Points/DataArray")
                             .text.split()[0]))
        dump = daemon.request("GET", f"/v1/runs/{run}/frames/{k}?format=dump")[1]
        shift.append(float(dump.split("\n")[5].split()[0]))  # the box's x origin: X(t)
    assert abs(shift[1] - shift[0]) > 1e-3, shift  # the container moved between the frames
    assert first_x[1] - first_x[0] == pytest.approx(shift[1] - shift[0], abs=1e-12)


def test_bad_frame_requests_are_refused_naming_what(daemon, run_id):
    status, body, _ = daemon.request("GET", f"/v1/runs/{run_id}/frames/0?format=png")
    assert status == 400 and body["errors"][0]["path"] == "format", body
    status, body, _ = daemon.request("GET", f"/v1/runs/{run_id}/frames/99")
    assert status == 404 and "no frame 99" in body["detail"], body
    status, body, _ = daemon.request("GET", f"/v1/runs/{run_id}/frames/-1")
    assert status == 404 and "frame index" in body["detail"], body


def test_a_cached_run_serves_its_sources_frames(daemon, run_id):
    status, job, _ = daemon.request("POST", "/v1/jobs", {"kind": "run", "scene": scene()})
    assert daemon.wait_job(job["id"])["state"] == "succeeded"
    cached = daemon.get(f"/v1/jobs/{job['id']}/runs")["runs"][0]["id"]
    status, frames, r = daemon.request("GET", f"/v1/runs/{cached}/frames")
    assert frames["source_run_id"] == run_id and frames["count"] == 4
    assert r.getheader("X-Granlab-Source-Run") == str(run_id)


def test_granlab_frames_writes_a_pvd_collection_and_a_dump(build_dir, daemon, run_id, tmp_path):
    out = tmp_path / "frames"
    r = subprocess.run([os.path.join(build_dir, "client", "granlab"), "frames", str(run_id),
                        "-o", str(out), "--server", f"http://127.0.0.1:{daemon.port}"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    sets = [(ds.get("part"), ds.get("file"))
            for ds in ET.parse(out / "layer.pvd").getroot().iter("DataSet")]
    files = [f for part, f in sets if part == "0"]
    assert len(files) == 4 and all((out / f).exists() for f in files)
    # The bottom row once (container frame), from ?format=bottom_vtp.
    assert [f for part, f in sets if part == "1"] == ["bottom.vtp"]
    bottom = ET.parse(out / "bottom.vtp").getroot().find("PolyData/Piece")
    assert int(bottom.get("NumberOfPoints")) > 0
    assert open(out / "layer.dump").read().count("ITEM: TIMESTEP") == 4
