"""`granlab presets` as a lab scientist and a script see it: the three accuracy presets, their
knob values, and the measured line each prints; `--json` is GET /v1/presets' document.
One check per test function (ctest: granlab_presets_cli.<check>):
    python3 -m pytest -c tests/pytest.ini tests/cli/granlab_presets_cli_test.py --build-dir BUILD"""
import json
import os
import subprocess

import pytest


def presets(build_dir, *args):
    return subprocess.run([os.path.join(build_dir, "client", "granlab"), "presets", *args],
                          capture_output=True, text=True, timeout=30)


@pytest.fixture(scope="module")
def doc(build_dir):
    r = presets(build_dir, "--json")
    assert r.returncode == 0, f"presets --json exits {r.returncode}: {r.stderr.strip()}"
    return json.loads(r.stdout)


def test_quick_standard_stiff_paper_in_that_order(doc):
    assert [p["name"] for p in doc["presets"]] == ["quick", "standard", "stiff", "paper"]


def test_paper_is_the_papers_own_settings(doc):
    knobs = doc["presets"][3]["knobs"]
    assert knobs["contact"]["kn"] == 1e6, knobs
    assert knobs["integrator"]["kind"] == "gear5", knobs
    assert knobs["run"]["measured_cycles"] == 10, knobs


def test_stiff_is_standard_at_the_papers_springs(doc):
    by_name = {p["name"]: p["knobs"] for p in doc["presets"]}
    stiff, standard = by_name["stiff"], by_name["standard"]
    assert stiff["contact"]["kn"] == 1e6, stiff
    assert stiff["integrator"] == standard["integrator"] and stiff["run"] == standard["run"], stiff


def test_quick_and_standard_stop_solid_runs_early_paper_runs_each_to_its_end(doc):
    stops = {p["name"]: p["knobs"]["run"]["stop_when_solid"] for p in doc["presets"]}
    assert stops == {"quick": True, "standard": True, "stiff": True, "paper": False}, stops
    standard = doc["presets"][1]
    assert "solid runs stopped early" in standard["description"], standard["description"]


def test_each_preset_has_its_one_line_summary(doc):
    for p in doc["presets"]:
        assert p["summary"].startswith(p["name"] + ": "), p["summary"]


def test_each_preset_has_a_measured_fc_error_or_says_why_not(doc):
    for p in doc["presets"]:
        f = p["figures"]
        assert ("fc_error" in f and f["fc_error"] >= 0) or "why" in f, f"{p['name']}: {f}"


def test_text_lists_each_presets_knobs_and_points_to_accuracy_md(build_dir):
    t = presets(build_dir)
    assert t.returncode == 0, t.stderr
    assert t.stdout.count("knobs: ") == 4 and "docs/ACCURACY.md" in t.stdout, t.stdout
