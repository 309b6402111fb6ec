-- wrk -s tests/deploy/post.lua URL: POST the file named by $GAUSSRX_WRK_BODY
-- as application/json on every request; the last line is one "wrk-result"
-- line for run.sh to read.
local path = assert(os.getenv("GAUSSRX_WRK_BODY"), "set GAUSSRX_WRK_BODY to a request file")
local f = assert(io.open(path, "rb"))
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"

function done(summary, latency, requests)
  local e = summary.errors
  io.write(string.format(
    "wrk-result requests=%d duration_us=%d connect=%d read=%d write=%d status=%d timeout=%d p50_us=%d p99_us=%d\n",
    summary.requests, summary.duration, e.connect, e.read, e.write, e.status, e.timeout,
    latency:percentile(50), latency:percentile(99)))
end
