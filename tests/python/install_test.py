"""The Python client installs as a lab installs it: `pip install` of client/python into a
virtual environment, offline (no index: the system's setuptools builds it), and imports there.
    python3 -m pytest -c tests/pytest.ini tests/python/install_test.py"""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "..", "..", "client", "python")


def test_pip_installs_the_package_offline_into_a_venv(tmp_path):
    src = tmp_path / "src"  # a copy: pip's build leaves build/ and egg-info beside the sources
    shutil.copytree(PACKAGE, src, ignore=shutil.ignore_patterns("build", "*.egg-info",
                                                               "__pycache__", ".mypy_cache"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    pip = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-index",
                          "--no-build-isolation", str(src)], capture_output=True, text=True,
                         timeout=300)
    assert pip.returncode == 0, pip.stdout + pip.stderr
    r = subprocess.run([str(venv / "bin" / "python"), "-c",
                        "import granlab, os; print(granlab.__version__, granlab.__file__)"],
                       capture_output=True, text=True, cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr
    version, path = r.stdout.split()
    assert version == "0.1.0" and str(venv) in path, r.stdout
    typed = os.path.join(os.path.dirname(path), "py.typed")
    assert os.path.exists(typed), "py.typed is installed: type checkers use the package's hints"
