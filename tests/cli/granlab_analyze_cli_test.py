"""`granlab analyze` as a script sees it: columns by header name, exit codes 0/2/4, the JSON
schema ({"value", "sigma"} for every fitted number), on the paper's digitized points.
One check per test function (ctest: granlab_analyze_cli.<check>):
    python3 -m pytest -c tests/pytest.ini tests/cli/granlab_analyze_cli_test.py --build-dir BUILD"""
import csv
import json
import os
import subprocess

import pytest

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "ristow1997")


@pytest.fixture(scope="module")
def analyze(build_dir):
    client = os.path.join(build_dir, "client", "granlab")

    def run(args, stdin=None):
        return subprocess.run([client, "analyze"] + args, input=stdin, capture_output=True,
                              text=True, timeout=60)
    return run


def column(name, col):
    with open(os.path.join(DATA, name)) as f:
        return [(float(r["f_Hz"]), r[col]) for r in csv.DictReader(f)]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """The lab's layout: E_kin before T_gran, extra columns, a comment line."""
    t = column("fig4b_Tgran_vs_f_A0_3cm.csv", "T_gran")
    e = column("fig4a_Ekin_vs_f_A0_3cm.csv", "E_kin")
    path = tmp_path_factory.mktemp("analyze") / "sweep.csv"
    lines = ["# A0 = 3 cm, digitized from Ristow 1997 fig. 4", "run,E_kin,f_Hz,T_gran"]
    lines += [f"{k},{ev},{fr},{tv}" for k, ((fr, tv), (_, ev)) in enumerate(zip(t, e))]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.fixture(scope="module")
def fc_run(analyze, sweep):
    return analyze(["fc", sweep, "--json", "--next", "2"])


@pytest.fixture(scope="module")
def fc_out(fc_run):
    assert fc_run.returncode == 0, f"fc exits {fc_run.returncode}: {fc_run.stderr.strip()}"
    return json.loads(fc_run.stdout)


def test_fc_exits_0(fc_run):
    assert fc_run.returncode == 0, fc_run.stderr


def test_fc_within_1_40_plus_minus_0_04(fc_out):
    assert abs(fc_out["fc"]["value"] - 1.40) < 0.04, fc_out["fc"]


def test_fc_sigma_reported(fc_out):
    assert 0 < fc_out["fc"]["sigma"] < 0.04, fc_out["fc"]


def test_fc_95_percent_interval_around_the_value(fc_out):
    fc = fc_out["fc"]
    assert fc["ci95"][0] < fc["value"] < fc["ci95"][1], fc


def test_fc_three_selection_variations(fc_out):
    assert len(fc_out["variations"]) == 3, fc_out["variations"]


def test_fc_e_kin_cross_check_present(fc_out):
    assert fc_out["cross_check_e_kin"]["determinable"], fc_out["cross_check_e_kin"]


def test_fc_two_next_frequencies_suggested(fc_out):
    assert len(fc_out["next_frequencies"]) == 2, fc_out["next_frequencies"]


@pytest.mark.parametrize("quantity,lo,hi", [("E_kin", 1.10, 1.40), ("T_gran", 0.85, 1.15)])
def test_exponent_within_the_paper_range(analyze, sweep, fc_out, quantity, lo, hi):
    fc = fc_out["fc"]
    r = analyze(["exponent", sweep, "--fc", str(fc["value"]), "--fc-sigma", str(fc["sigma_total"]),
                 "--json"])
    assert r.returncode == 0, f"exponent exits {r.returncode}: {r.stderr.strip()}"
    v = json.loads(r.stdout)["exponent"][quantity]["exponent"]
    assert lo <= v["value"] <= hi and v["sigma"] > 0, f"lambda({quantity}) = {v} not in [{lo}, {hi}]"


def test_fc_reads_standard_input(analyze, sweep):
    with open(sweep) as f:
        r = analyze(["fc", "-"], stdin=f.read())
    assert r.returncode == 0 and "f_c = " in r.stdout, (r.returncode, r.stdout, r.stderr)


def test_fc_reports_the_join_rules_window(fc_out):
    w = fc_out["window"]
    assert w["rule"] == "join" and w["points"] == fc_out["points_above_onset"], w
    assert w["from"] == fc_out["above_onset_from"] and w["points_above_window"] == 0, w


def test_fc_window_given_back_reproduces_the_fc(analyze, sweep, fc_out):
    w = fc_out["window"]
    r = analyze(["fc", sweep, "--json", "--window", f"{w['from']!r}:{w['to']!r}"])
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["window"]["rule"] == "fixed" and out["fc"] == fc_out["fc"], (out["fc"], fc_out["fc"])


def test_fc_narrow_window_leaves_the_higher_points_out_and_says_so(analyze, sweep):
    r = analyze(["fc", sweep, "--window", "1.45:2.2"])
    assert r.returncode == 0, r.stderr
    assert "fixed by --window; 12 points above it not used" in r.stdout, r.stdout


def test_fc_window_malformed_refused_naming_the_option(analyze, sweep):
    r = analyze(["fc", sweep, "--window", "1.5-2.2"])
    assert r.returncode == 2 and "--window" in r.stderr and "LOW:HIGH" in r.stderr, r.stderr


@pytest.fixture
def amps(tmp_path):
    """A0 in cm: two amplitudes give the constants but no slope."""
    path = tmp_path / "amps.csv"
    path.write_text("A0_cm,fc_Hz,fc_err_Hz\n7,0.91,0.03\n3,1.40,0.04\n")
    return path


def test_scaling_two_amplitudes_slope_not_determinable_exit_4(analyze, amps):
    r = analyze(["scaling", str(amps), "--json"])
    assert r.returncode == 4, (r.returncode, r.stderr)


def test_scaling_two_amplitudes_give_a0_fc2_and_gamma_c(analyze, amps):
    sc = json.loads(analyze(["scaling", str(amps), "--json"]).stdout)
    assert abs(sc["a0_fc2"]["value"] - 0.0584) < 0.002 and sc["a0_fc2"]["sigma"] > 0, sc["a0_fc2"]
    assert abs(sc["gamma_c"]["value"] - 1.15) < 0.03, sc["gamma_c"]


def test_scaling_three_amplitudes_give_a_slope(analyze, amps):
    with open(amps, "a") as f:
        f.write("5,1.08,0.03\n")
    r = analyze(["scaling", str(amps), "--json"])
    assert r.returncode == 0 and "slope" in json.loads(r.stdout), (r.returncode, r.stdout)


def bad_file(tmp_path, text):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    return str(path)


def test_malformed_cell_refused_with_line_and_column(analyze, tmp_path):
    r = analyze(["fc", bad_file(tmp_path, "f_Hz,T_gran\n1.0,0.1\n2.0,oops\n3.0,0.3\n")])
    assert r.returncode == 2, r.returncode
    assert "bad.csv:3 column T_gran" in r.stderr and "oops" in r.stderr, r.stderr


def test_missing_column_named_with_the_columns_present(analyze, tmp_path):
    r = analyze(["fc", bad_file(tmp_path, "f_Hz,E_kin\n1.0,0.1\n"), "--json"])
    assert r.returncode == 2, r.returncode
    errs = json.loads(r.stdout)["errors"]
    assert errs and "T_gran" in errs[0]["path"] and "present: f_Hz, E_kin" in errs[0]["allowed"], errs


def test_duplicate_frequency_refused(analyze, tmp_path):
    r = analyze(["fc", bad_file(tmp_path, "f_Hz,T_gran\n1.0,0.0\n1.0,0.1\n2.0,0.2\n3.0,0.3\n")])
    assert r.returncode == 2 and "T_gran[1].f" in r.stderr, (r.returncode, r.stderr)


def test_all_solid_not_determinable_and_no_number(analyze, tmp_path):
    text = "f_Hz,T_gran\n0.5,1e-5\n0.6,1.2e-5\n0.7,0.9e-5\n0.8,1.1e-5\n0.9,1e-5\n"
    r = analyze(["fc", bad_file(tmp_path, text), "--json"])
    out = json.loads(r.stdout)
    assert r.returncode == 4, r.returncode
    assert not out["determinable"] and "no onset" in out["reason"] and "fc" not in out, out
