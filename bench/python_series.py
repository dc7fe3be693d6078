#!/usr/bin/env python3
"""The Python client's series reader against its anchors, side by side in one run: 10⁶ samples
of one run into a pandas DataFrame (`granlab.Client.series`), against the same CSV reply
fetched whole with `requests` (no parsing) and against pandas reading that CSV from memory.
Starts a private granlabd, makes the run once (60 grains, 10⁴ samples per cycle), repeats.
    /usr/bin/python3 bench/python_series.py BUILD_DIR [--samples 1000000] [--repeats 5]"""
import argparse
import io
import os
import statistics
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "client", "python"))
import granlab  # noqa: E402
import pandas as pd  # noqa: E402
import requests  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--samples", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="python_series_")
    port_file = os.path.join(d, "port")
    daemon = subprocess.Popen([os.path.join(a.build, "server", "granlabd"), "--port", "0",
                               "--port-file", port_file, "--database", os.path.join(d, "db"),
                               "--workers", "1"], stderr=open(os.path.join(d, "log"), "w"))
    try:
        for _ in range(100):
            if os.path.exists(port_file) and open(port_file).read().strip():
                break
            time.sleep(0.1)
        server = f"http://127.0.0.1:{open(port_file).read().strip()}"
        per_cycle = 10_000
        cycles = max(1, a.samples // per_cycle)
        scene = {"preset": "ristow1997", "grains": {"count": 60}, "channel": {"length": 0.02016},
                 "contact": {"kn": 1e4}, "integrator": {"kind": "verlet"},
                 "run": {"transient_cycles": 0, "measured_cycles": cycles,
                         "samples_per_cycle": per_cycle}}
        with granlab.Client(server) as c:
            job = c.sweep(scene, amplitudes=["3cm"], frequencies=[4.0])
            job.wait(progress=False)
            run = int(job.runs()["id"][0])
            q = ["time", "e_kin", "t_gran"]
            url = f"{server}/v1/runs/{run}/series"
            params = {"quantity": ",".join(q), "format": "csv"}
            fetch, parse, client = [], [], []
            for _ in range(a.repeats):
                t0 = time.perf_counter()
                body = requests.get(url, params=params).content
                fetch.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                pd.read_csv(io.BytesIO(body), engine="c")
                parse.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                df = c.series(run, q)
                client.append(time.perf_counter() - t0)
            print(f"samples {len(df)}, columns {list(df.columns)}, {len(body) / 1e6:.1f} MB of CSV")
            for name, t in (("requests.get (the reply, unparsed)", fetch),
                            ("pandas.read_csv of it, from memory", parse),
                            ("granlab.Client.series (stream into pandas)", client)):
                print(f"{name}: median {statistics.median(t):.3f} s over {len(t)} "
                      f"(min {min(t):.3f}, max {max(t):.3f})")
            print(f"series / (fetch + parse): "
                  f"{statistics.median(client) / (statistics.median(fetch) + statistics.median(parse)):.2f}")
    finally:
        daemon.terminate()
        daemon.wait(30)


if __name__ == "__main__":
    main()
