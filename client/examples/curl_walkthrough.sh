#!/bin/sh
# The API by hand with curl: health, submit a run, follow it, fetch result and series.
#   curl_walkthrough.sh [SERVER]     default http://127.0.0.1:8765
set -eu
S=${1:-http://127.0.0.1:8765}
curl -sf "$S/v1/health"; echo
# A 60-grain layer shaken at 2 Hz, one measured cycle: under a second of computing.
JOB=$(curl -sf -X POST "$S/v1/jobs" -H 'Content-Type: application/json' -d '{
  "kind": "run",
  "scene": {"preset": "ristow1997_quick", "grains": {"count": 60}, "channel": {"length": 0.02016},
            "drive": {"amplitude": 0.03, "frequency": 2.0},
            "run": {"transient_cycles": 0, "measured_cycles": 1}}}' |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
echo "job $JOB"
# Long poll until the job has ended (each call returns within 10 s).
until curl -sf "$S/v1/jobs/$JOB/events?wait=10" | grep -q '"state":"\(succeeded\|failed\|cancelled\)"'; do :; done
curl -sf "$S/v1/jobs/$JOB/result"; echo
RUN=$(curl -sf "$S/v1/jobs/$JOB/runs" | python3 -c 'import json,sys; print(json.load(sys.stdin)["runs"][0]["id"])')
curl -sf "$S/v1/runs/$RUN/series?quantity=e_kin,t_gran&every=20&format=csv"
