# Sourced by the HTTP benchmarks (http_bench.sh, http_load_mix.sh): a private granlabd with 2
# workers and 2 HTTP threads on loopback, stopped and removed on exit, and helpers to drive it.
# Needs $build. Sets $dir, $pid, $url; bench_pollers may list more pids to kill on exit.
dir=$(mktemp -d)
"$build/server/granlabd" --port 0 --port-file "$dir/port" --database "$dir/db.sqlite" \
  --workers 2 --http-threads 2 --log-level warn 2>"$dir/log" &
pid=$!
bench_pollers=()
trap 'kill "${bench_pollers[@]}" $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$dir"' EXIT
for _ in $(seq 100); do [ -s "$dir/port" ] && break; sleep 0.05; done
url=http://127.0.0.1:$(cat "$dir/port")
scene() {  # a small layer; $1 = frequency, $2 = measured cycles
  echo "{\"preset\":\"ristow1997\",\"grains\":{\"count\":60},\"channel\":{\"length\":0.02016},\"contact\":{\"kn\":1e4},\"integrator\":{\"kind\":\"verlet\"},\"drive\":{\"amplitude\":0.03,\"frequency\":$1},\"run\":{\"transient_cycles\":0,\"measured_cycles\":$2}}"
}
post() { curl -sf -X POST "$url/v1/jobs" -H 'Content-Type: application/json' -d "$1" >/dev/null; }
busy() { curl -sf "$url/metrics" | awk '$1=="granlab_workers_busy" {print $2}'; }
# Job 1: one short run, ended, then read by the benchmarks.
post "{\"kind\":\"run\",\"scene\":$(scene 2.0 1)}"
until curl -sf "$url/v1/jobs/1" | grep -q '"state":"succeeded"'; do sleep 0.2; done
# Jobs 2 and 3 on demand: two long runs that keep both workers computing.
start_long_runs() {
  post "{\"kind\":\"run\",\"scene\":$(scene 2.01 4000)}"
  post "{\"kind\":\"run\",\"scene\":$(scene 2.02 4000)}"
  until [ "$(busy)" = 2 ]; do sleep 0.1; done
}
