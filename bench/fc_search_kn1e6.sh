#!/usr/bin/env bash
# Issue 19's target command, end to end: a fresh granlabd with 2 workers on an empty database,
# then `granlab fc --accuracy standard --set contact.kn=1e6 --amplitude 3cm --tolerance 2%
# --wait` (plus any EXTRA arguments, e.g. --set integrator.kind=gear5). Prints the wall time,
# the job's result line and bench/search_breakdown.py's per-run table; keeps the database.
#   bench/fc_search_kn1e6.sh [BUILD_DIR] [OUT_DIR] [EXTRA...]   (defaults: build, a temp dir)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
out=${2:-$(mktemp -d)}
shift $(($# < 2 ? $# : 2))
mkdir -p "$out"
rm -f "$out/db.sqlite"* "$out/port"
"$build/server/granlabd" --port 0 --port-file "$out/port" --database "$out/db.sqlite" \
  --workers 2 --log-level info 2>"$out/daemon.log" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null' EXIT
for _ in $(seq 100); do [ -s "$out/port" ] && break; sleep 0.1; done
export GRANLAB_SERVER=http://127.0.0.1:$(cat "$out/port")
echo "fc_search_kn1e6: $(date -u +%FT%TZ), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)," \
  "family $(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | xargs), commit $(git -C "$top" rev-parse --short HEAD)"
t0=$(date +%s.%N)
"$build/client/granlab" fc --accuracy standard --set contact.kn=1e6 --amplitude 3cm \
  --tolerance 2% "$@" --wait --json >"$out/job.json" 2>"$out/progress.txt" || true
t1=$(date +%s.%N)
python3 - "$out/job.json" "$t0" "$t1" <<'PY'
import json, sys
job = json.load(open(sys.argv[1]))
print(f"wall {float(sys.argv[3]) - float(sys.argv[2]):.1f} s, job {job['id']} {job['state']}")
PY
"$build/client/granlab" result "$(python3 -c "import json; print(json.load(open('$out/job.json'))['id'])")" || true
python3 "$top/bench/search_breakdown.py" "$GRANLAB_SERVER" \
  "$(python3 -c "import json; print(json.load(open('$out/job.json'))['id'])")" || true
