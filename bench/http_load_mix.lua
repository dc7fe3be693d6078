-- wrk's side of bench/http_load_mix.sh: reads of an ended job, of the job list, of a running
-- job's progress, and submissions (1 in 20), on every connection; counts the answers by status.
n = 0  -- per thread (each wrk thread has its own globals; done() reads them with get)
counts = {}
local threads = {}
local submit_body = os.getenv("GRANLAB_LOAD_SUBMIT")

function setup(thread)
  table.insert(threads, thread)
end

function request()
  n = n + 1
  local k = n % 20
  if k == 0 then
    return wrk.format("POST", "/v1/jobs", {["Content-Type"] = "application/json"}, submit_body)
  elseif k < 10 then
    return wrk.format("GET", "/v1/jobs/1")
  elseif k < 15 then
    return wrk.format("GET", "/v1/jobs?limit=5")
  else
    return wrk.format("GET", "/v1/jobs/2")
  end
end

function response(status)
  counts[status] = (counts[status] or 0) + 1
end

function done(summary, latency)
  local by = {}
  for _, t in ipairs(threads) do
    for status, c in pairs(t:get("counts")) do by[status] = (by[status] or 0) + c end
  end
  local parts = {}
  for status, c in pairs(by) do table.insert(parts, string.format('"%d": %d', status, c)) end
  local e = summary.errors
  io.write(string.format(
    'WRK {"requests": %d, "seconds": %.2f, "statuses": {%s}, "socket_errors": %d, ' ..
    '"p50_ms": %.3f, "p99_ms": %.3f, "max_ms": %.3f}\n',
    summary.requests, summary.duration / 1e6, table.concat(parts, ", "),
    e.connect + e.read + e.write + e.timeout, latency:percentile(50) / 1000,
    latency:percentile(99) / 1000, latency.max / 1000))
end
