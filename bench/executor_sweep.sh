#!/usr/bin/env bash
# The same sweep through both executors, side by side: a fresh granlabd with the local pool
# (2 workers) and one with the Slurm executor on the dev cluster (deploy/slurm-dev-cluster.sh,
# 2 CPUs), alternating, REPEATS times each; prints each wall time (submission to the job's
# end) and the medians. Run as root (the dev cluster).
#   bench/executor_sweep.sh [BUILD_DIR] [REPEATS] [FREQUENCIES] [MEASURED_CYCLES]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
repeats=${2:-3}
freqs=${3:-1.5,1.75,2.0,2.25,2.5,2.75,3.0,3.25}
cycles=${4:-3}
"$top/deploy/slurm-dev-cluster.sh" up >/dev/null
eval "$("$top/deploy/slurm-dev-cluster.sh" env)"
work=$(mktemp -d /tmp/granlab_executor_sweep.XXXX)
body=$(cat <<EOF
{"kind": "sweep", "amplitudes": [0.03], "frequencies": [$freqs],
 "scene": {"preset": "ristow1997", "grains": {"count": 60}, "channel": {"length": 0.02016},
           "contact": {"kn": 1e4}, "integrator": {"kind": "verlet"},
           "drive": {"amplitude": 0.03, "frequency": 2.0},
           "run": {"transient_cycles": 1, "measured_cycles": $cycles}}}
EOF
)

one() {  # one EXECUTOR: prints the wall seconds of the sweep through a fresh daemon
  local d=$work/$1-$RANDOM
  mkdir -p "$d"
  local args=(--port 0 --port-file "$d/port" --database "$d/db.sqlite")
  if [ "$1" = slurm ]; then
    printf '{"executor": "slurm", "slurm": {"spool_dir": "%s/spool", "poll_seconds": 0.5}}' "$d" >"$d/cfg.json"
    args+=(--config "$d/cfg.json")
  else
    args+=(--workers 2)
  fi
  "$build/server/granlabd" "${args[@]}" >"$d/log" 2>&1 &
  local pid=$!
  for _ in $(seq 100); do [ -s "$d/port" ] && break; sleep 0.1; done
  export GRANLAB_SERVER=http://127.0.0.1:$(cat "$d/port")
  local t0 id
  t0=$(date +%s.%N)
  id=$(curl -sf -X POST "$GRANLAB_SERVER/v1/jobs" -H 'Content-Type: application/json' -d "$body" |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
  "$build/client/granlab" watch "$id" >/dev/null 2>&1 || true
  python3 -c "import sys; print(round($(date +%s.%N) - $t0, 2))"
  kill "$pid"
  wait "$pid" 2>/dev/null || true
}

declare -A times
for r in $(seq "$repeats"); do
  for ex in local slurm; do
    t=$(one $ex)
    times[$ex]+="$t "
    echo "repeat $r: $ex $t s"
  done
done
for ex in local slurm; do
  echo "$ex: ${times[$ex]}-> median $(printf '%s\n' ${times[$ex]} | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}') s"
done
rm -rf "$work"
