"""granlab-sim --snapshots: the frames a scene's output.snapshots asks for, as ParaView and
OVITO open them. The .vtp files parse as XML with a point per grain and VTK's own reader loads
them; the .pvd collection lists every frame; each frame's kinetic energy, recomputed from the
dump text, is the run's sample e_kin at that step, bit for bit. One check per function:
    python3 -m pytest -c tests/pytest.ini tests/cli/snapshot_cli_test.py --build-dir BUILD"""
import csv
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

GRAINS = 60
SCENE = {"grains": {"count": GRAINS}, "channel": {"length": 0.02016}, "contact": {"kn": 1e4},
         "integrator": {"kind": "verlet"}, "drive": {"amplitude": 0.03, "frequency": 2.0},
         "run": {"transient_cycles": 0, "measured_cycles": 2, "samples_per_cycle": 100},
         "output": {"snapshots": {"every_cycles": 1, "phases": [0, 0.25, 0.5, 0.75]}}}


@pytest.fixture(scope="module")
def frames(build_dir, tmp_path_factory):
    d = tmp_path_factory.mktemp("snapshots")
    (d / "scene.json").write_text(json.dumps(SCENE))
    r = subprocess.run([os.path.join(build_dir, "server", "granlab-sim"), str(d / "scene.json"),
                        "--snapshots", str(d / "out"), "--series", str(d / "series.csv")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return {"dir": d / "out", "summary": json.loads(r.stdout),
            "series": {int(row["step"]): row for row in csv.DictReader(open(d / "series.csv"))}}


def dump_frames(path):
    lines = open(path).read().split("\n")
    out, i = [], 0
    while i < len(lines):
        if lines[i] == "ITEM: TIMESTEP":
            n = int(lines[i + 3])
            out.append((int(lines[i + 1]), [l.split() for l in lines[i + 9:i + 9 + n]]))
            i += 9 + n
        else:
            i += 1
    return out


def test_two_cycles_at_four_phases_are_eight_frames(frames):
    assert frames["summary"]["snapshots"] == 8
    pvd = ET.parse(frames["dir"] / "layer.pvd").getroot()
    grains = [ds for ds in pvd.iter("DataSet") if ds.get("part") == "0"]
    files = [ds.get("file") for ds in grains]
    assert len(files) == 8 and all((frames["dir"] / f).exists() for f in files)
    times = [float(ds.get("timestep")) for ds in grains]
    assert times == sorted(times) and times[0] == 0.0
    # The bottom, part 1, once: in the container frame it stays where it is.
    assert [(ds.get("file"), ds.get("timestep")) for ds in pvd.iter("DataSet")
            if ds.get("part") == "1"] == [("bottom.vtp", "0")]


def test_every_vtp_has_a_point_and_a_vertex_per_grain_and_the_arrays(frames):
    for path in sorted(frames["dir"].glob("frame_*.vtp")):
        piece = ET.parse(path).getroot().find("PolyData/Piece")
        assert piece.get("NumberOfPoints") == str(GRAINS)
        assert piece.get("NumberOfVerts") == str(GRAINS)
        arrays = {a.get("Name"): a for a in piece.iter("DataArray")}
        for name, comps in [("Radius", 1), ("Velocity", 3), ("AngularVelocity", 3),
                            ("Contacts", 1), ("Points", 3)]:
            assert arrays[name].get("NumberOfComponents") == str(comps), name
            assert len(arrays[name].text.split()) == GRAINS * comps, name


def test_vtks_own_reader_loads_a_frame(frames):
    vtk = pytest.importorskip("vtk") if os.environ.get("GRANLAB_NO_VTK") else __import__("vtk")
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(frames["dir"] / "frame_00003.vtp"))
    reader.Update()
    data = reader.GetOutput()
    assert data.GetNumberOfPoints() == GRAINS and data.GetNumberOfVerts() == GRAINS
    assert data.GetPointData().GetArray("Velocity").GetNumberOfComponents() == 3
    bottom = vtk.vtkXMLPolyDataReader()
    bottom.SetFileName(str(frames["dir"] / "bottom.vtp"))
    bottom.Update()
    assert bottom.GetOutput().GetNumberOfPoints() > 0, "the glued bottom row, once"


def test_a_frames_kinetic_energy_is_the_samples_e_kin(frames):
    dumped = dump_frames(frames["dir"] / "layer.dump")
    assert len(dumped) == 8
    for step, atoms in dumped:
        assert len(atoms) == GRAINS
        # columns: id type x y z vx vy vz omegaz radius mass contacts
        e_kin = sum(float(a[10]) * (float(a[5]) ** 2 + float(a[6]) ** 2) for a in atoms) / (2 * GRAINS)
        assert e_kin == float(frames["series"][step]["e_kin"]), step


def test_the_contact_counts_add_up_to_the_samples_contacts(frames):
    # Each grain pair is counted by both grains, each bottom contact by its grain: the sum of
    # the counts lies between the sample's contacts and twice it.
    for step, atoms in dump_frames(frames["dir"] / "layer.dump"):
        total = sum(int(a[11]) for a in atoms)
        contacts = int(frames["series"][step]["contacts"])
        assert contacts <= total <= 2 * contacts, (step, total, contacts)


def test_snapshots_without_the_scene_option_are_refused_naming_it(build_dir, tmp_path):
    scene = dict(SCENE)
    del scene["output"]
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    r = subprocess.run([os.path.join(build_dir, "server", "granlab-sim"),
                        str(tmp_path / "scene.json"), "--snapshots", str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "output.snapshots" in r.stderr, r.stderr


def test_a_phase_outside_a_period_is_refused_naming_the_field(build_dir, tmp_path):
    scene = json.loads(json.dumps(SCENE))
    scene["output"]["snapshots"]["phases"] = [0, 1.5]
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    r = subprocess.run([os.path.join(build_dir, "server", "granlab-sim"),
                        str(tmp_path / "scene.json"), "--canonical"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "output.snapshots.phases" in r.stderr and "1.5" in r.stderr, r.stderr


def points(path):
    return [float(v) for v in ET.parse(path).getroot().find("PolyData/Piece/Points/DataArray")
            .text.split()]


def test_in_the_lab_frame_the_bottom_moves_with_the_container(build_dir, tmp_path):
    scene = json.loads(json.dumps(SCENE))
    scene["output"]["snapshots"]["frame"] = "lab"
    scene["run"]["measured_cycles"] = 1
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    r = subprocess.run([os.path.join(build_dir, "server", "granlab-sim"), str(tmp_path / "scene.json"),
                        "--snapshots", str(tmp_path / "out")], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "out"
    pvd = ET.parse(out / "layer.pvd").getroot()
    bottoms = [ds.get("file") for ds in pvd.iter("DataSet") if ds.get("part") == "1"]
    assert bottoms == [f"bottom_{k:05d}.vtp" for k in range(4)]
    # Each frame's bottom sits where the container is: its first sphere's x minus the dump's
    # box origin (X(t)) is the same in every frame, while X(t) itself changes.
    boxes = [float(l.split()[0]) for i, l in enumerate(open(out / "layer.dump").read().split("\n"))
             if i % (9 + GRAINS) == 5]
    offsets = [points(out / b)[0] - x0 for b, x0 in zip(bottoms, boxes)]
    assert len(boxes) == 4 and max(boxes) - min(boxes) > 0.01, boxes
    assert max(offsets) - min(offsets) < 1e-12, offsets
