"""`granlab reproduce ristow1997` against a real granlabd, on a 60-grain layer at 1, 3 and 7 cm
with the sensitivity and cause searches, the high-ε sweep and the hysteresis chains (one to
three minutes on 2 cores): a first call stopped by --timeout, a second that continues the same
jobs to the end and writes the report, its figures and results.json, a third that finds
everything done and submits nothing. The checks on that study share it: one ctest entry,
reproduce_cli.TestReproduce. Bad input is reproduce_cli.an_unknown_study_or_preset_...
    python3 -m pytest -c tests/pytest.ini tests/cli/reproduce_cli_test.py --build-dir BUILD"""
import json
import os
import subprocess
import time

import pytest

SMALL = ["--accuracy", "quick", "--set", "grains.count=60", "--set", "channel.length=0.02016",
         "--set", "run.transient_cycles=0", "--set", "run.measured_cycles=1",
         "--amplitudes", "1cm,3cm,7cm", "--no-causes", "--hysteresis-seeds", "2",
         "--hysteresis-wait", "8"]
# amplitudes, sensitivity searches, high-ε sweep, two chains, two slow chains per packing
ITEMS = 3 + 5 + 1 + 2 + 2 * 2


@pytest.fixture(scope="module")
def study(build_dir, daemon, tmp_path_factory):
    work = tmp_path_factory.mktemp("study")
    binary = os.path.join(build_dir, "client", "granlab")
    env = dict(os.environ, GRANLAB_SERVER=f"http://127.0.0.1:{daemon.port}")
    state = str(work / "state.json")

    def run(*args):
        t0 = time.time()
        p = subprocess.run([binary, "reproduce", "ristow1997", *SMALL, "--state", state, *args],
                           capture_output=True, text=True, timeout=900, env=env, cwd=work)
        return {"rc": p.returncode, "out": p.stdout, "err": p.stderr, "seconds": time.time() - t0}

    def job_ids():
        return sorted(j["id"] for j in daemon.get("/v1/jobs?limit=200")["jobs"])

    s = {"work": work, "state": state}
    s["first"] = run("--timeout", "3s")
    s["jobs_after_first"] = job_ids()
    s["second"] = run("--report", str(work / "docs"))
    s["jobs_after_second"] = job_ids()
    s["results"] = json.loads((work / "docs" / "reproduction" / "results.json").read_text())
    s["report"] = (work / "docs" / "REPRODUCTION.md").read_text()
    s["third"] = run("--json")
    s["jobs_after_third"] = job_ids()
    # Another preset's results beside these: the same numbers, but one verdict turned round.
    other = json.loads(json.dumps(s["results"]))
    other["preset"] = "stiff"
    other["sensitivity"]["L=7.56cm"]["shift"] = {"value": 1.0, "sigma": 0.01}
    (work / "other.json").write_text(json.dumps(other))
    s["beside"] = run("--beside", str(work / "other.json"))
    (work / "broken.json").write_text("{\"preset\": 1}")
    s["beside_broken"] = run("--beside", str(work / "broken.json"))
    s["env"] = env
    s["binary"] = binary
    return s


class TestReproduce:
    """One study, one ctest entry (reproduce_cli.TestReproduce): its checks share it."""

    def test_a_study_stopped_by_its_timeout_exits_3_and_keeps_its_jobs(self, study):
        first = study["first"]
        assert first["rc"] == 3, first
        assert "run the same command again" in first["err"], first["err"]
        assert 0 < len(study["jobs_after_first"]) <= ITEMS
        assert json.load(open(study["state"]))["study"] == "ristow1997"


    def test_the_second_call_continues_the_same_jobs_to_the_end(self, study):
        second = study["second"]
        assert second["rc"] == 0, second["err"]
        first_jobs = study["jobs_after_first"]
        assert study["jobs_after_second"][:len(first_jobs)] == first_jobs
        assert len(study["jobs_after_second"]) == ITEMS, "a job was submitted twice"


    def test_results_json_has_every_number_the_issue_names(self, study):
        r = study["results"]
        assert r["preset"] == "quick" and r["cost"]["runs"] > 0
        # No amount of cores makes the study shorter than its serial part, and that part holds
        # every search's critical path (a study without 3 cm read none, issue 37).
        c = r["cost"]
        assert c["longest_search_wall_seconds"] >= c["base_search_wall_seconds"] > 0, c
        assert c["serial_seconds"] >= c["longest_search_wall_seconds"], c
        assert c["serial_seconds"] >= c["base_search_wall_seconds"] + c["longest_chain_cpu_seconds"], c
        assert c["wall_seconds"]["64"] >= c["serial_seconds"], c
        assert [a["A0_m"] for a in r["amplitudes"]] == [0.01, 0.03, 0.07]
        for a in r["amplitudes"]:
            assert set(a["fc"]) == {"value", "sigma"} and a["fc"]["value"] > 0, a
            for q in ("e_kin", "t_gran"):
                assert set(a["exponents"][q]) == {"value", "sigma"}, a
        # f_c falls with A0: the 60-grain layer still shows the paper's ordering.
        fcs = [a["fc"]["value"] for a in r["amplitudes"]]
        assert fcs == sorted(fcs, reverse=True), fcs
        assert set(r["scaling"]["slope"]) == {"value", "sigma"}
        assert -1.0 < r["scaling"]["slope"]["value"] < 0.0, r["scaling"]["slope"]
        for key in ("mu=0", "mu=1", "e_n=0.9", "L=7.56cm", "L=15.12cm"):
            assert set(r["sensitivity"][key]["shift"]) == {"value", "sigma"}, key
        # Friction raises f_c: μ = 0 below the base search, μ = 1 above it.
        assert r["sensitivity"]["mu=0"]["shift"]["value"] < 0 < r["sensitivity"]["mu=1"]["shift"]["value"]
        assert r["high_epsilon"]["above_3"]["points"] == 6
        assert r["collapse"]["amplitudes_m"] == [0.01, 0.03, 0.07]
        assert r["causes"] == {}, "--no-causes planned cause searches"
        # The chains ran (8 points each way); one measured cycle gives no error bars, which the
        # comparison needs, and the result says so.
        h = r["hysteresis"]
        assert h["computed"] and len(h["jobs"]) == 2, h
        assert not h["t_gran"]["determinable"] and "sigma" in h["t_gran"]["reason"], h
        # Like with like: the paper's fig. 4b points read by the same estimator give back the
        # text's f_c, and ours are fitted over the window that reading chose.
        for key, text_fc, lo, hi in (("A0=3cm", 1.4, 1.5022, 4.7496),
                                     ("A0=7cm", 0.91, 1.0015, 2.2018)):
            w = r["paper_window"][key]
            assert w["paper"]["window_hz"] == [lo, hi], w
            assert abs(w["paper"]["value"] - text_fc) < 0.03 and 0 < w["paper"]["sigma"] < 0.03, w
            csv = os.path.join(os.path.dirname(__file__), "..", "data", "ristow1997",
                               f"fig4b_Tgran_vs_f_A0_{key[3:]}.csv")
            read = subprocess.run([study["binary"], "analyze", "fc", csv, "--json"],
                                  capture_output=True, text=True, check=True)
            assert json.loads(read.stdout)["fc"]["value"] == pytest.approx(w["paper"]["value"])
            if w["ours"]["value"] is not None:
                assert lo <= w["ours"]["window_hz"][0] <= w["ours"]["window_hz"][1] <= hi, w
                assert w["difference"]["value"] == pytest.approx(
                    w["ours"]["value"] - w["paper"]["value"])


    def test_the_report_has_a_row_per_claim_with_a_verdict(self, study):
        text = study["report"]
        for claim in ("f_c at A0 = 7 cm", "f_c at A0 = 3 cm", "slope", "Γ'_c", "λ(E_kin)",
                      "λ(T_gran)", "ε > 3", "mu=0", "mu=1", "e_n=0.9", "L=7.56cm", "L=15.12cm",
                      "hysteresis of T_gran", "hysteresis of E_kin", "over the paper's window"):
            assert claim in text, claim
        assert "agrees" in text or "differs" in text
        for figure in ("fig4a_ekin_vs_f.png", "fig4b_tgran_vs_f.png", "fc_vs_amplitude.png", "collapse.png",
                       "epsilon_e_kin.png", "epsilon_t_gran.png", "hysteresis_slow.png"):
            png = study["work"] / "docs" / "reproduction" / figure
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", figure
            assert f"(reproduction/{figure})" in text, figure
        assert f"{study['results']['amplitudes'][1]['fc']['value']:.4g}" in text


    def test_beside_puts_a_second_presets_verdicts_in_a_column_and_marks_the_changed_one(self, study):
        b = study["beside"]
        assert b["rc"] == 0, b["err"]
        assert "| granlab, quick | verdict | granlab, stiff | verdict |" in b["out"], b["out"]
        changed = [l for l in b["out"].splitlines() if "depends on the preset" in l and "|" in l]
        assert len(changed) == 1 and "L=7.56cm" in changed[0], changed
        assert "1 of " in b["out"] and "verdicts depend on the preset" in b["out"]
        broken = study["beside_broken"]
        assert broken["rc"] == 1 and "--beside" in broken["err"], broken


    def test_the_figures_hold_the_papers_points(self, study):
        r = study["results"]
        # fig. 6: the paper's own fig. 4a points by our collapse rule cross zero near its 1.07.
        paper = r["collapse"]["paper_points"]
        assert paper["points"] >= 3 and 0.8 < paper["gamma_c_omega2"]["value"] < 1.4, paper
        assert set(r["collapse"]["line_omega2"]) == {"intercept", "slope"}


    def test_the_slow_chains_give_the_loop_at_each_wait_and_the_relaxation_times(self, study):
        s = study["results"]["hysteresis_slow"]
        assert s["computed"], s
        assert s["seeds"] == [1, 2] and s["waits"] == [0, 8]  # the standard waits up to 8
        for w in s["width"]:
            assert len(w["per_seed"]) == 2 and w["sigma"] >= 0, w
        # Each step ran the wait (8) plus the 4-cycle window, or stopped as solid.
        steps = s["relaxation"]
        assert len(steps) == 2 * 2 * 5, steps
        for r in steps:
            assert r["measured_cycles"] == 12 or r["solid_at"] is not None, r
        assert "is_hysteretic" not in s and isinstance(s["verdict"], str)
        assert "the loop against the waiting time" in study["report"]


    def test_a_third_call_submits_nothing_and_gives_the_same_numbers(self, study):
        third = study["third"]
        assert third["rc"] == 0, third["err"]
        assert study["jobs_after_third"] == study["jobs_after_second"]
        assert json.loads(third["out"]) == study["results"]
        assert third["seconds"] < 10, third["seconds"]


def test_an_unknown_study_or_preset_is_refused_naming_it(build_dir, daemon):
    for args, named in ((["ristow1998"], "ristow1998"),
                        (["ristow1997", "--accuracy", "fast"], "fast")):
        p = subprocess.run([os.path.join(build_dir, "client", "granlab"), "reproduce", *args],
                           capture_output=True, text=True, timeout=30,
                           env=dict(os.environ, GRANLAB_SERVER=f"http://127.0.0.1:{daemon.port}"))
        assert p.returncode == 1 and named in p.stderr and "allowed" in p.stderr, p.stderr
