#!/usr/bin/env bash
# The `paper` accuracy preset run for real: `granlab fc --accuracy paper --amplitude A0` through
# a private granlabd with one worker per core. It takes longer than one sitting (~5 h on 2
# cores at 3 cm: every run to its end, Gear at t_c/80, 5 + 10 cycles; more at 7 cm, where the
# cycles are longer), so it is resumable across machines:
#   bench/paper_preset.sh [BUILD_DIR] [A0] run     start, or continue the search in var/paper-A0
#   bench/paper_preset.sh [BUILD_DIR] [A0] seed    copy the finished runs into bench/data/ (commit it)
#   bench/paper_preset.sh [BUILD_DIR] [A0] report  the job's result and cost breakdown (markdown)
# A0 is 3cm (default) or 7cm, the paper's two amplitudes with an f_c in its text. NICE=19 runs
# the daemon at the lowest priority, beside other work.
# `run` on a fresh checkout starts from bench/data/paper_preset_A0.sqlite when it exists: the
# daemon requeues the job, keeps every finished run (cached by scene hash and engine version)
# and simulates the rest. A run that was in progress when the seed was taken continues from
# its last checkpoint (granlabd checkpoints every 60 s), not from its first step.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
amplitude=${2:-3cm}
action=${3:-run}
source "$top/bench/paper_preset_paths.sh"  # $dir, $db, $seed

start_daemon() {
  mkdir -p "$dir"
  if [ ! -f "$db" ] && [ -f "$seed" ]; then
    cp "$seed" "$db"
    echo "paper-$amplitude: continuing from $seed" >&2
  fi
  rm -f "$dir/port"
  # Lives 24 h at most: a forgotten benchmark must not hold the cores for ever.
  timeout 24h nice -n "${NICE:-0}" "$build/server/granlabd" --port 0 --port-file "$dir/port" --database "$db" \
    --workers 0 >>"$dir/daemon.log" 2>&1 &
  echo $! >"$dir/daemon.pid"
  for _ in $(seq 100); do [ -s "$dir/port" ] && break; sleep 0.1; done
  [ -s "$dir/port" ] || { echo "granlabd did not start: $dir/daemon.log" >&2; exit 1; }
  # granlabd puts its engine threads at nice 10 itself: NICE above that is applied to every
  # thread once they exist (the pool's threads live as long as the daemon).
  if [ "${NICE:-0}" -gt 10 ]; then
    for t in /proc/"$(pgrep -P "$(cat "$dir/daemon.pid")" granlabd)"/task/*; do
      renice -n "$NICE" -p "${t##*/}" >/dev/null
    done
  fi
  export GRANLAB_SERVER=http://127.0.0.1:$(cat "$dir/port")
}

job_id() {  # the search job of this database, if any (one per database)
  [ -f "$db" ] || return 0
  sqlite3 "file:$db?mode=ro" "SELECT id FROM jobs WHERE kind = 'fc_search' ORDER BY id LIMIT 1"
}

case $action in
  run)
    cmake --build "$build" --target granlabd granlab
    start_daemon
    trap 'kill "$(cat "$dir/daemon.pid")" 2>/dev/null || true' EXIT
    id=$(job_id)
    if [ -z "$id" ]; then
      id=$("$build/client/granlab" fc --accuracy paper --amplitude "$amplitude")
      echo "paper-$amplitude: submitted job $id" >&2
    else
      echo "paper-$amplitude: following job $id, resumed by granlabd" >&2
    fi
    "$build/client/granlab" watch "$id" || true
    "$build/client/granlab" result "$id"
    ;;
  seed)
    [ -f "$db" ] || { echo "no $db: nothing to seed" >&2; exit 1; }
    mkdir -p "$(dirname "$seed")"
    # An online backup: consistent while the daemon writes.
    sqlite3 "$db" ".backup '$seed.tmp'"
    # One self-contained file to commit (no -wal beside it); granlabd turns WAL back on.
    sqlite3 "$seed.tmp" "PRAGMA journal_mode = DELETE" >/dev/null && mv "$seed.tmp" "$seed"
    sqlite3 "file:$seed?mode=ro" \
      "SELECT state, count(*), round(sum(cpu_seconds)) FROM runs GROUP BY state" |
      sed 's/^/runs (state, count, CPU s): /'
    # The search's result, once it has one: bench/accuracy_report.py turns it into the paper
    # preset's measured figures (granlab presets, docs/ACCURACY.md).
    python3 - "$seed" "$top/bench/data/paper_preset_$amplitude.result.json" <<'PY'
import json, sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
row = db.execute("SELECT r.result, r.created FROM results r JOIN jobs j ON j.id = r.job_id "
                 "WHERE j.kind = 'fc_search' ORDER BY j.id LIMIT 1").fetchone()
if row:
    with open(sys.argv[2], "w") as f:
        json.dump({"created": row[1], "result": json.loads(row[0])}, f, indent=1)
        f.write("\n")
    print("result:", sys.argv[2])
PY
    ;;
  report)
    id=$(job_id)
    [ -n "$id" ] || { echo "no search in $db" >&2; exit 1; }
    python3 "$top/bench/search_breakdown.py" "$db" "$id"
    ;;
  *)
    echo "usage: $0 [BUILD_DIR] [3cm|7cm] run|seed|report" >&2
    exit 2
    ;;
esac
