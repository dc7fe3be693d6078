#!/usr/bin/env bash
# GET /v1/jobs/{id} under wrk on loopback: requests/s and latency with the workers idle, then
# with every worker running an engine. Repeats each case and prints every figure and medians.
#   bench/http_bench.sh [BUILD_DIR] [REPEATS] [SECONDS] [CONNECTIONS]
set -euo pipefail
build=${1:-build}
repeats=${2:-3}
seconds=${3:-10}
conns=${4:-32}
command -v wrk >/dev/null || { echo "http_bench: wrk missing (deploy/install-deps.sh)" >&2; exit 1; }
source "$(dirname "$0")/bench_daemon.sh"

run_wrk() {  # $1 = job id; prints: requests/s p50_ms p99_ms
  wrk -t1 -c"$conns" -d"${seconds}s" --latency "$url/v1/jobs/$1" | awk '
    /Requests\/sec/ {rps=$2}
    /^ +50%/ {p50=$2} /^ +99%/ {p99=$2}
    function ms(x) { if (x ~ /us$/) return x/1000; if (x ~ /ms$/) return x+0; if (x ~ /s$/) return x*1000; return x }
    END {printf "%.0f %.2f %.2f\n", rps, ms(p50), ms(p99)}'
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }

echo "wrk -t1 -c$conns -d${seconds}s, $repeats repeats; granlabd --workers 2 --http-threads 2"
echo "  idle: GET /v1/jobs/1 (ended) with the workers idle"
echo "  busy: GET /v1/jobs/1 (ended) while both workers run an engine"
echo "  live: GET /v1/jobs/2 (running: progress computed per request) while both run"
declare -A rps p99
for phase in idle busy live; do
  if [ $phase = busy ]; then
    start_long_runs  # both workers computing for the whole measurement
  fi
  job=1
  [ $phase = live ] && job=2
  for r in $(seq "$repeats"); do
    read -r q p50 p <<<"$(run_wrk $job)"
    echo "  $phase repeat $r: $q requests/s, p50 $p50 ms, p99 $p ms, workers busy after: $(busy)"
    rps[$phase]+="$q "
    p99[$phase]+="$p "
  done
done
echo
printf "%-6s %14s %12s\n" phase "median req/s" "median p99"
for phase in idle busy live; do
  printf "%-6s %14s %9s ms\n" $phase "$(tr ' ' '\n' <<<"${rps[$phase]}" | grep . | median)" \
    "$(tr ' ' '\n' <<<"${p99[$phase]}" | grep . | median)"
done
