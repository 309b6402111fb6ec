# One log line per request; formats; configuration from the environment.

section "logs and configuration"
start_daemon logs || return 0
post /v1/solve "$FIXTURES/rail-slip.request.json"
http GET /healthz
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
log_fields() {
    python3 - "$DLOG" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
reqs = [l for l in lines if "method" in l]
want = {"time", "method", "path", "status", "duration_ms", "bytes_in", "bytes_out", "loads",
        "friction_iterations"}
solve = [l for l in reqs if l["path"] == "/v1/solve"]
ok = (len(reqs) == 2 and all(want <= set(l) for l in reqs) and solve and
      solve[0]["status"] == 200 and solve[0]["loads"] == 1 and
      solve[0]["friction_iterations"] > 0 and solve[0]["bytes_in"] > 0 and
      isinstance(solve[0]["duration_ms"], float))
events = {l.get("event") for l in lines}
ok = ok and {"listening", "nofile", "stopping", "stopped"} <= events
sys.exit(0 if ok else 1)
PY
}
check "every log line is JSON; one per request with all the fields" log_fields
check "the open-file limit is logged" grep -q '"event":"nofile".*"soft":[0-9]' "$DLOG"

GAUSSRX_LOG_FORMAT=text start_daemon logs-text || return 0
http GET /healthz
stop_daemon
check "GAUSSRX_LOG_FORMAT=text: key=value lines" grep -q ' method=GET path=/healthz status=200 ' "$DLOG"
check "... the start is logged as text" grep -q ' event=listening .*port=' "$DLOG"

start_daemon logs-none --log-format none || return 0
http GET /healthz
stop_daemon
check "--log-format none: no request lines" test "$(grep -c 'path' "$DLOG")" = 0
check "... start and stop still logged" grep -q ' event=stopped' "$DLOG"

GAUSSRX_MAX_BODY=100 start_daemon env-body || return 0
post /v1/solve "$FIXTURES/one-fixed.request.json"
check "GAUSSRX_MAX_BODY=100 applies: 413" status_is 413
stop_daemon
GAUSSRX_MAX_BODY=100 start_daemon env-flag --max-body 1m || return 0
post /v1/solve "$FIXTURES/one-fixed.request.json"
check "--max-body 1m overrides GAUSSRX_MAX_BODY=100" status_is 200
stop_daemon
GAUSSRX_THREADS=3 GAUSSRX_SOLVER_THREADS=1 GAUSSRX_LISTEN=localhost start_daemon env-threads || return 0
check "GAUSSRX_THREADS, GAUSSRX_SOLVER_THREADS, GAUSSRX_LISTEN are read" \
    grep -q '"address":"localhost".*"threads":3,"solver_threads":1' "$DLOG"
http GET /healthz
check "... and it serves" status_is 200
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0

start_daemon port-owner || return 0
owner=$DPID; owner_port=$PORT
"$GAUSSRXD" --port "$owner_port" 2> "$OUT/second.log"
second=$?
check "a second daemon on a port in use exits 1" test "$second" = 1
check "... saying it cannot listen" grep -q '"event":"start".*cannot listen' "$OUT/second.log"
PORT=$owner_port
http GET /healthz
check "... and the first one keeps it" status_is 200
DPID=$owner
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
