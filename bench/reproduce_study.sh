#!/usr/bin/env bash
# The paper's whole study through the product: `granlab reproduce ristow1997` against a private
# granlabd (one worker per core) whose database lives in var/study-ACCURACY, resumable across
# machines like bench/paper_preset.sh:
#   bench/reproduce_study.sh [BUILD_DIR] [ACCURACY] run     start or continue; at the end write
#                                                          docs/REPRODUCTION.md and
#                                                          docs/reproduction/results.json
#   bench/reproduce_study.sh [BUILD_DIR] [ACCURACY] seed    copy the database to bench/data/
#                                                          (without the time series once done)
# `run` on a fresh checkout starts from bench/data/study_ACCURACY.sqlite and the state file
# beside it when they exist: finished runs are served from the store, running ones continue
# from their checkpoints. ACCURACY defaults to quick. The quick study's report is docs/; another
# preset's goes to docs/reproduction/ACCURACY/ (REPORT_DIR overrides), and STUDY_ARGS adds
# options of `granlab reproduce` (e.g. STUDY_ARGS=--no-causes).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
accuracy=${2:-quick}
action=${3:-run}
dir=$top/var/study-$accuracy
seed=$top/bench/data/study_$accuracy.sqlite
db=$dir/db.sqlite
state=$dir/state.json
# Relative to the checkout (the report prints the command that wrote it).
if [ "$accuracy" = quick ]; then report=${REPORT_DIR:-docs}; else report=${REPORT_DIR:-docs/reproduction/$accuracy}; fi

case $action in
  run)
    cmake --build "$build" --target granlabd granlab
    mkdir -p "$dir"
    if [ ! -f "$db" ] && [ -f "$seed" ]; then
      cp "$seed" "$db"
      [ -f "$seed.state.json" ] && cp "$seed.state.json" "$state"
      echo "study: continuing from $seed" >&2
    fi
    rm -f "$dir/port"
    timeout 24h "$build/server/granlabd" --port 0 --port-file "$dir/port" --database "$db" \
      --workers 0 >>"$dir/daemon.log" 2>&1 &
    echo $! >"$dir/daemon.pid"
    trap 'kill "$(cat "$dir/daemon.pid")" 2>/dev/null || true' EXIT
    for _ in $(seq 100); do [ -s "$dir/port" ] && break; sleep 0.1; done
    [ -s "$dir/port" ] || { echo "granlabd did not start: $dir/daemon.log" >&2; exit 1; }
    export GRANLAB_SERVER=http://127.0.0.1:$(cat "$dir/port")
    cd "$top"
    # shellcheck disable=SC2086 # STUDY_ARGS is a list of options
    "$build/client/granlab" reproduce ristow1997 --accuracy "$accuracy" --state "$state" \
      --report "$report" ${STUDY_ARGS:-} >/dev/null
    ;;
  seed)
    [ -f "$db" ] || { echo "no $db: nothing to seed" >&2; exit 1; }
    mkdir -p "$(dirname "$seed")"
    sqlite3 "$db" ".backup '$seed.tmp'"
    # A finished study needs its runs' results, not their time series (tens of MB): those go,
    # unless a run is still open and will resume from its checkpoint and samples.
    open=$(sqlite3 "$seed.tmp" "SELECT count(*) FROM runs WHERE state IN ('queued', 'running')")
    if [ "$open" = 0 ]; then
      sqlite3 "$seed.tmp" "DELETE FROM samples; DELETE FROM run_checkpoints; VACUUM"
      echo "study finished: seed without the time series" >&2
    else
      # An ended run's series is in its result already; an open one resumes from its checkpoint
      # and needs the samples up to it.
      sqlite3 "$seed.tmp" "DELETE FROM samples WHERE run_id IN (SELECT id FROM runs WHERE state
        NOT IN ('queued', 'running')); VACUUM"
      echo "study open ($open runs): seed with the open runs' samples and checkpoints" >&2
    fi
    sqlite3 "$seed.tmp" "PRAGMA journal_mode = DELETE" >/dev/null && mv "$seed.tmp" "$seed"
    cp "$state" "$seed.state.json"
    sqlite3 "file:$seed?mode=ro" "SELECT state, count(*) FROM jobs GROUP BY state" |
      sed 's/^/jobs (state, count): /'
    ;;
  *)
    echo "usage: $0 [BUILD_DIR] [ACCURACY] run|seed" >&2
    exit 2
    ;;
esac
