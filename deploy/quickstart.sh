#!/usr/bin/env bash
# Installs what is missing, builds, starts granlabd on the embedded defaults (database
# ./var/granlab.db, one worker per core, http://127.0.0.1:8765) and runs the main job through
# the client: an adaptive f_c search at A0 = 3 cm with the quick accuracy preset, with
# progress, then the result beside the paper's values. The daemon keeps running afterwards.
#   deploy/quickstart.sh [BUILD_DIR]     default build dir: ./build
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
"$top/deploy/install-deps.sh"
cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANLAB_UNITY=ON >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target granlabd granlab

granlab="$build/client/granlab"
var=$top/var
mkdir -p "$var"
if "$granlab" server status >/dev/null 2>&1; then
  echo "quickstart: using the granlabd already running at http://127.0.0.1:8765"
else
  # Started from $top so the default database ./var/granlab.db is $top/var/granlab.db.
  pushd "$top" >/dev/null
  nohup "$build/server/granlabd" >>"$var/granlabd.log" 2>&1 &
  echo $! >"$var/granlabd.pid"
  popd >/dev/null
  for _ in $(seq 100); do "$granlab" server status >/dev/null 2>&1 && break; sleep 0.1; done
  echo "quickstart: started granlabd (pid $(cat "$var/granlabd.pid"), log $var/granlabd.log)"
fi
"$granlab" server status
echo "quickstart: the dashboard (queue, live progress, plots): http://127.0.0.1:8765/"

echo
echo "Searching f_c at A0 = 3 cm with the quick accuracy preset (springs 100x softer than the"
echo "paper's, velocity Verlet at t_c/25, 1 + 3 cycles per run, solid runs stopped early; granlab presets"
echo "lists all three). The daemon picks the frequencies itself:"
set +e
job=$("$granlab" fc --accuracy quick --amplitude 3cm --wait)
rc=$?
set -e
echo
"$granlab" result "$job" || true
"$granlab" plot "$job" -o "$var/quickstart_fc.png" || true
cat <<TXT

The paper (Ristow 1997) finds f_c = 1.4 Hz at A0 = 3 cm from T_gran, and the exponents
1.25 ± 0.15 (E_kin) and 1.0 ± 0.15 (T_gran). What the quick preset costs in accuracy, measured:
docs/ACCURACY.md (and granlab presets). The plot: $var/quickstart_fc.png; the job's page on
the dashboard: http://127.0.0.1:8765/#/jobs/$job.
More: granlab jobs, granlab result $job --json, docs/api.md, docs/cli.md.
granlabd keeps running (database $var/granlab.db); stop it with:
  kill \$(cat $var/granlabd.pid)
TXT
exit $rc
