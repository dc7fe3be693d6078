#!/usr/bin/env bash
# Issue 36's measurement: f_c at A0 = 3 cm and 7 cm with the tangential spring matched to glass
# (friction.model "spring": beta0 = 0.44 of Foerster et al. 1994, k_t / k_n = 2/7; the paper's
# mu, mu_w, e_n and k_n kept) beside the viscous law, at the quick and the standard preset, all
# through one granlabd with 2 workers. The database is kept in OUT_DIR, so a second call
# copies every finished run (the same scene hashes) and only simulates what is missing.
# Prints one JSON line per search; bench/spring_fc_report.py turns them into the table.
#   bench/spring_fc.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, var/spring_fc)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
out=${2:-$top/var/spring_fc}
mkdir -p "$out"
rm -f "$out/port"
"$build/server/granlabd" --port 0 --port-file "$out/port" --database "$out/db.sqlite" \
  --workers 2 --log-level info 2>>"$out/daemon.log" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null' EXIT
for _ in $(seq 100); do [ -s "$out/port" ] && break; sleep 0.1; done
export GRANLAB_SERVER=http://127.0.0.1:$(cat "$out/port")
echo "spring_fc: $(date -u +%FT%TZ), family $(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | xargs)," \
  "commit $(git -C "$top" rev-parse --short HEAD)" >&2
jobs=()
for accuracy in quick standard; do
  for amplitude in 3cm 7cm; do
    for model in viscous spring; do
      id=$("$build/client/granlab" fc --accuracy "$accuracy" --amplitude "$amplitude" \
        --set friction.model=$model --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])')
      jobs+=("$id:$accuracy:$amplitude:$model")
    done
  done
done
for j in "${jobs[@]}"; do
  IFS=: read -r id accuracy amplitude model <<<"$j"
  "$build/client/granlab" wait "$id" >/dev/null 2>&1 || true
  "$build/client/granlab" result "$id" --json |
    python3 -c "import json,sys; r=json.load(sys.stdin); r['accuracy']='$accuracy'; r['amplitude']='$amplitude'; r['model']='$model'; print(json.dumps(r))" \
    >>"$out/results.jsonl"
  echo "spring_fc: $accuracy $amplitude $model done (job $id)" >&2
done
