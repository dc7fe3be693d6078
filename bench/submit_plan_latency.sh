#!/usr/bin/env bash
# How long granlabd takes to accept a job that plans new runs: POST /v1/jobs of a 13-point
# sweep of the paper preset at 3 cm (gear5, dt "auto") three times to a fresh daemon (one
# worker, its own database in a scratch directory), printing curl's time_total for each.
#   bench/submit_plan_latency.sh GRANLABD [LABEL]
# Alternate two builds in one session to compare them (docs/PERFORMANCE.md).
set -euo pipefail
bin=$(realpath "$1")
label=${2:-$1}
dir=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
cd "$dir"
"$bin" --port 0 --port-file port --database db.sqlite --workers 1 >daemon.log 2>&1 &
pid=$!
for _ in $(seq 100); do [ -s port ] && break; sleep 0.1; done
[ -s port ] || { echo "granlabd did not start: $(cat daemon.log)" >&2; exit 1; }
freqs="[1.2,1.25,1.3,1.35,1.4,1.45,1.5,1.55,1.6,1.65,1.7,1.75,1.8]"
for k in 1 2 3; do
  # Another measured_cycles each time: new runs to plan, none served from the store.
  body="{\"kind\":\"sweep\",\"scene\":{\"preset\":\"ristow1997\",\"accuracy\":\"paper\",\"run\":{\"measured_cycles\":$((10 + k))}},\"amplitudes\":[0.03],\"frequencies\":$freqs}"
  t=$(curl -s -o out.json -w '%{time_total}' -H 'Content-Type: application/json' -d "$body" \
    "http://127.0.0.1:$(cat port)/v1/jobs")
  grep -q '"id"' out.json || { echo "refused: $(cat out.json)" >&2; exit 1; }
  echo "$label submit $k: $t s"
done
