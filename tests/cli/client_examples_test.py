"""The client examples (client/examples/) against a real daemon: the standard-library Python
script prints an f_c line, the curl walk-through fetches a result and a CSV series.
    client_examples_test.py BUILD_DIR"""
import os
import subprocess
import sys

here = os.path.dirname(__file__)
sys.path.insert(0, here)
sys.path.insert(0, os.path.join(here, "..", "integration"))
from cli_check import check, finish  # noqa: E402
from daemon_process import Daemon  # noqa: E402

examples = os.path.join(here, "..", "..", "client", "examples")
d = Daemon(sys.argv[1]).start()
url = f"http://127.0.0.1:{d.port}"
try:
    p = subprocess.run([sys.executable, os.path.join(examples, "sweep_fc.py"), "--server", url, "--small"],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0 and p.stdout.startswith("A0 = 0.03 m: f_c"), f"sweep_fc.py: {p.stdout.strip()}")
    p = subprocess.run(["sh", os.path.join(examples, "curl_walkthrough.sh"), url],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0 and '"kind":"run"' in p.stdout and "step,e_kin,t_gran" in p.stdout,
          f"curl_walkthrough.sh: exit {p.returncode}")
finally:
    d.stop()
finish()
