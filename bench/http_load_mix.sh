#!/usr/bin/env bash
# granlabd under a mixed load while both workers compute: wrk on loopback with CONNECTIONS
# connections reading jobs, lists and a running job's progress and submitting (1 in 20), and
# 8 clients on long polls of job events beside it. Prints the answers by status, socket
# errors, p50/p99, and granlabd's resident memory after warm-up and at the end; the last line
# is one JSON object (tests/integration/load_mix_test.py reads it at CI size).
#   bench/http_load_mix.sh [BUILD_DIR] [SECONDS] [CONNECTIONS]     (defaults: build 60 64)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
seconds=${2:-60}
conns=${3:-64}
command -v wrk >/dev/null || { echo "http_load_mix: wrk missing (deploy/install-deps.sh)" >&2; exit 1; }
source "$top/bench/bench_daemon.sh"
rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$pid/status"; }

start_long_runs  # jobs 2 and 3: both workers compute the whole time (job 2's progress is read)
# Submissions of job 1's scene: accepted (202), served from the stored run, never simulated.
export GRANLAB_LOAD_SUBMIT="{\"kind\":\"run\",\"scene\":$(scene 2.0 1)}"

poll_loop() {  # long polls on job 2's events, 2 s each, until killed; counts non-200 answers
  local bad=0 n=0
  while :; do
    code=$(curl -s -o /dev/null -w '%{http_code}' "$url/v1/jobs/2/events?after=1000000&wait=2")
    n=$((n + 1))
    [ "$code" = 200 ] || bad=$((bad + 1))
    echo "$n $bad" >"$dir/poll.$1"
  done
}
for i in 1 2 3 4 5 6 7 8; do poll_loop $i & bench_pollers+=($!); done

warm=$((seconds / 6 > 1 ? seconds / 6 : 1))
(sleep "$warm"; rss_kb >"$dir/rss_warm") &
wrk -t2 -c"$conns" -d"${seconds}s" --latency -s "$top/bench/http_load_mix.lua" "$url" >"$dir/wrk.out"
rss_end=$(rss_kb)
kill "${bench_pollers[@]}" 2>/dev/null || true
wait "${bench_pollers[@]}" 2>/dev/null || true
polls=$(cat "$dir"/poll.* | awk '{n+=$1; b+=$2} END {print n+0, b+0}')
read -r poll_n poll_bad <<<"$polls"
rss_warm=$(cat "$dir/rss_warm")
wrk_json=$(sed -n 's/^WRK //p' "$dir/wrk.out")
sed '/^WRK /d' "$dir/wrk.out"
echo "long polls (8 clients, 2 s each): $poll_n, not 200: $poll_bad"
echo "granlabd RSS: $rss_warm kB after ${warm} s, $rss_end kB at the end"
echo "workers busy at the end: $(busy); 5xx in the log: $(grep -c ' error ' "$dir/log" || true)"
python3 - "$wrk_json" "$poll_n" "$poll_bad" "$rss_warm" "$rss_end" "$seconds" "$conns" <<'PY'
import json, sys
w = json.loads(sys.argv[1])
w.update(long_polls=int(sys.argv[2]), long_polls_not_200=int(sys.argv[3]),
         rss_warm_kb=int(sys.argv[4]), rss_end_kb=int(sys.argv[5]),
         duration_s=int(sys.argv[6]), connections=int(sys.argv[7]))
print(json.dumps(w))
PY
