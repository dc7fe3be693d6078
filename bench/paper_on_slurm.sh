#!/usr/bin/env bash
# The `paper` preset at one amplitude the way a lab runs it when 2 cores are too few:
# `granlab reproduce ristow1997 --accuracy paper --amplitudes A0 --no-sensitivity` against a
# granlabd whose executor is Slurm (here the single-node dev cluster, deploy/slurm-dev-cluster.sh;
# on a real cluster only the daemon's config differs). Resumable, across machines too:
#   bench/paper_on_slurm.sh [BUILD_DIR] [A0] run     start or continue; the report goes to
#                                                   docs/reproduction/paper-A0/
#   bench/paper_on_slurm.sh [BUILD_DIR] [A0] stop    the daemon stops and its Slurm jobs are
#                                                   cancelled; their runs continue at the next
#                                                   `run` from their last checkpoint in the
#                                                   database (granlabd stores a Slurm run's
#                                                   checkpoints there as they come, ≤ 60 s old)
#   bench/paper_on_slurm.sh [BUILD_DIR] [A0] seed    after `stop`: the database to bench/data/
# It shares var/paper-A0 and its seed with bench/paper_preset.sh (the same search on the local
# pool): a run that one checkpointed continues in the other, and the study follows the search
# job already in the database instead of submitting a second one. NICE (default 10, as the
# pool's engine threads) is the workers' niceness.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$top/build}" && pwd)  # absolute: Slurm starts the worker elsewhere
amplitude=${2:-7cm}
action=${3:-run}
source "$top/bench/paper_preset_paths.sh"  # $dir, $db, $seed
state=$dir/study-state.json
cluster=$top/deploy/slurm-dev-cluster.sh

daemon_alive() { [ -s "$dir/daemon.pid" ] && kill -0 "$(cat "$dir/daemon.pid")" 2>/dev/null; }

case $action in
  run)
    if daemon_alive; then
      echo "a granlabd already serves $db (pid $(cat "$dir/daemon.pid")): stop it first" >&2
      exit 1
    fi
    cmake --build "$build" --target granlabd granlab granlab-sim
    "$cluster" up
    eval "$("$cluster" env)"
    mkdir -p "$dir"
    if [ ! -f "$db" ] && [ -f "$seed" ]; then
      cp "$seed" "$db"
      echo "paper-$amplitude: continuing from $seed" >&2
    fi
    # The worker as Slurm starts it, at the pool's niceness (the nodes here are this machine),
    # from a copy: a rebuild meanwhile does not change the program of the jobs still to start.
    cp "$build/server/granlab-sim" "$dir/granlab-sim"
    cat >"$dir/worker.sh" <<EOF
#!/bin/sh
exec nice -n ${NICE:-10} "$dir/granlab-sim" "\$@"
EOF
    chmod +x "$dir/worker.sh"
    cat >"$dir/slurm.json" <<EOF
{"executor": "slurm",
 "slurm": {"spool_dir": "$dir/spool", "worker_program": "$dir/worker.sh",
           "checkpoint_seconds": 60, "poll_seconds": 5}}
EOF
    # The search bench/paper_preset.sh submitted (`granlab fc`, the same request): the study's
    # item is that job, so no run is simulated twice.
    job=$(sqlite3 "file:$db?mode=ro" "SELECT id FROM jobs WHERE kind = 'fc_search' ORDER BY id
          LIMIT 1" 2>/dev/null || true)
    if [ ! -f "$state" ] && [ -n "$job" ]; then
      a0=$(sqlite3 "file:$db?mode=ro" "SELECT json_extract(request, '$.amplitude') FROM jobs
           WHERE id = $job")
      cat >"$state" <<EOF
{"accuracy": "paper", "items": {"fc/A0=$amplitude": {"job": $job, "request":
 {"amplitude": $a0, "kind": "fc_search", "scene": {"accuracy": "paper", "preset": "ristow1997"}}}},
 "study": "ristow1997"}
EOF
    fi
    rm -f "$dir/port"
    timeout 24h "$build/server/granlabd" --port 0 --port-file "$dir/port" --database "$db" \
      --config "$dir/slurm.json" >>"$dir/daemon.log" 2>&1 &
    echo $! >"$dir/daemon.pid"
    for _ in $(seq 100); do [ -s "$dir/port" ] && break; sleep 0.1; done
    [ -s "$dir/port" ] || { echo "granlabd did not start: $dir/daemon.log" >&2; exit 1; }
    export GRANLAB_SERVER=http://127.0.0.1:$(cat "$dir/port")
    cd "$top"
    "$build/client/granlab" reproduce ristow1997 --accuracy paper --amplitudes "$amplitude" \
      --no-sensitivity --state "$state" --report "docs/reproduction/paper-$amplitude"
    ;;
  stop)
    if daemon_alive; then
      kill "$(cat "$dir/daemon.pid")"
      while daemon_alive; do sleep 0.2; done
    fi
    eval "$("$cluster" env)"
    # Only this database's jobs: another granlabd may share the cluster (the CI's Slurm tests
    # on the dev cluster did, and lost their queued jobs to a cancel by name).
    [ -f "$db" ] && sqlite3 "$db" "SELECT slurm_job_id FROM slurm_runs WHERE slurm_job_id > 0" |
      xargs -r scancel
    # Without their Slurm jobs the runs are the database's: the next start requeues them, and
    # each continues from its last stored checkpoint (on this machine or another).
    [ -f "$db" ] && sqlite3 "$db" "DELETE FROM slurm_runs"
    rm -rf "$dir/spool"
    ;;
  seed)
    if daemon_alive; then echo "the daemon still runs: $0 $build $amplitude stop first" >&2; exit 1; fi
    sqlite3 "$db" ".backup '$seed.tmp'"
    sqlite3 "$seed.tmp" "PRAGMA journal_mode = DELETE" >/dev/null && mv "$seed.tmp" "$seed"
    sqlite3 "file:$seed?mode=ro" \
      "SELECT state, count(*), round(sum(cpu_seconds)) FROM runs GROUP BY state" |
      sed 's/^/runs (state, count, CPU s): /'
    sqlite3 "file:$seed?mode=ro" "SELECT run_id, step, samples FROM run_checkpoints" |
      sed 's/^/checkpoint (run, drive step, samples): /'
    ;;
  *)
    echo "usage: $0 [BUILD_DIR] [3cm|7cm] run|stop|seed" >&2
    exit 2
    ;;
esac
