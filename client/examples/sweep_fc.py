#!/usr/bin/env python3
"""Submit a frequency sweep to granlabd over HTTP, wait for it, print f_c per amplitude.
Standard library only: copy this file anywhere.
    sweep_fc.py [--server http://127.0.0.1:8765] [--small]
--small runs a 60-grain layer (seconds instead of minutes; what the test suite uses)."""
import argparse
import json
import sys
import urllib.error
import urllib.request


def call(server, method, path, body=None):
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(server + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=90) as r:
            return json.load(r)
    except urllib.error.HTTPError as e:
        problem = json.load(e)  # application/problem+json: the server says what is wrong
        sys.exit(f"{method} {path}: {e.code} {problem['title']}: {problem['detail']}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", default="http://127.0.0.1:8765")
    ap.add_argument("--small", action="store_true")
    args = ap.parse_args()
    scene = {"preset": "ristow1997_quick"}
    frequencies = [1.2, 1.3, 1.4, 1.5, 1.6, 1.8, 2.0, 2.3, 2.6]
    if args.small:
        scene.update({"grains": {"count": 60}, "channel": {"length": 0.02016},
                      "run": {"transient_cycles": 0, "measured_cycles": 1}})
        frequencies = [1.6, 2.0, 2.4, 2.8]
    job = call(args.server, "POST", "/v1/jobs",
               {"kind": "sweep", "scene": scene, "amplitudes": [0.03], "frequencies": frequencies})
    print(f"job {job['id']}: {job['progress']['runs_planned']} runs", file=sys.stderr)
    after = 0
    while True:  # long poll: the server answers as soon as something happens
        ev = call(args.server, "GET", f"/v1/jobs/{job['id']}/events?after={after}&wait=10")
        after = ev["last_event_id"]
        p = ev["job"]["progress"]
        print(f"  {ev['job']['state']}: {p['runs_done']}/{p['runs_planned']} runs", file=sys.stderr)
        if ev["job"]["state"] in ("succeeded", "failed", "cancelled"):
            break
    if ev["job"]["state"] != "succeeded":
        sys.exit(f"job {job['id']} {ev['job']['state']}: {ev['job'].get('error', '')}")
    result = call(args.server, "GET", f"/v1/jobs/{job['id']}/result")
    for a in result["amplitudes"]:
        fc = a["fc"]
        if fc is None:
            print(f"A0 = {a['amplitude']} m: f_c not determinable: {a['analysis']['fc']['reason']}")
        else:
            print(f"A0 = {a['amplitude']} m: f_c = {fc['value']:.3f} ± {fc['sigma']:.3f} Hz")


if __name__ == "__main__":
    main()
