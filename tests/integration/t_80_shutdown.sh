# --health-check, and the graceful stop on SIGTERM / SIGINT.

section "health check mode"
start_daemon health || return 0
check "--health-check of /healthz exits 0" "$GAUSSRXD" --health-check "http://127.0.0.1:$PORT/healthz"
check "--health-check of a 404 exits 1" expect_fail "$GAUSSRXD" --health-check "http://127.0.0.1:$PORT/nope"
check "--health-check of a bad URL exits 1" expect_fail "$GAUSSRXD" --health-check "ftp://x/"
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
check "--health-check of a closed port exits 1" expect_fail "$GAUSSRXD" --health-check "http://127.0.0.1:$PORT/healthz"

section "graceful stop"
start_daemon stop-batch --solver-threads 1 || return 0
# A batch that takes a few seconds on one solver thread.
python3 - "$FIXTURES/five-mixed.request.json" "$OUT" <<'PY'
import copy, json, os, sys
d = json.load(open(sys.argv[1]))
base = d["loads"]
d["loads"] = []
for i in range(2000):
    load = copy.deepcopy(base[i % len(base)])
    load["name"] = "L%d" % i
    d["loads"].append(load)
json.dump({"cases": [d] * 24}, open(os.path.join(sys.argv[2], "slow.json"), "w"))
PY
curl -s -o "$OUT/slow-result.json" -w '%{http_code}' -H 'Content-Type: application/json' \
    --data-binary "@$OUT/slow.json" "http://127.0.0.1:$PORT/v1/solve/batch" > "$OUT/slow-status" &
slow=$!
# wait_queued: until a batch is queued (the gauge).
wait_queued() {
    local i
    for i in $(seq 1 400); do
        [ "$(metric gaussrx_batch_queue_depth)" = 1 ] && return 0
        sleep 0.05
    done
    return 1
}
# SIGTERM once the batch is being solved.
check "the batch is queued" wait_queued
kill -TERM "$DPID"
refused() { ! curl -s -o /dev/null --max-time 2 "http://127.0.0.1:$PORT/healthz"; }
# the daemon closes its listening socket soon after the signal; under valgrind
# "soon" is slower, so poll for it (up to 5 s) rather than sleep a fixed time
refused_soon() {
    local i
    for i in $(seq 1 50); do
        refused && return 0
        sleep 0.1
    done
    return 1
}
still_running() { kill -0 "$slow" 2> /dev/null; }
if still_running; then
    check "while it drains, new connections are refused" refused_soon
fi
wait_daemon                                # (a second signal would cut it short)
wait "$slow"
check "a batch in flight at SIGTERM completes: 200" test "$(cat "$OUT/slow-status")" = 200
check "... with all 24 results" jis "$OUT/slow-result.json" /results/23/status ok
check "gaussrxd then exits 0" test "$DSTATUS" = 0
check "... having logged stopping and stopped" grep -q '"event":"stopped"' "$DLOG"
check "... and no longer accepts" refused

start_daemon stop-int || return 0
http GET /healthz
stop_daemon INT
check "SIGINT: gaussrxd exits 0" test "$DSTATUS" = 0
check "... logged as SIGINT" grep -q '"signal":"SIGINT"' "$DLOG"

start_daemon stop-cut --shutdown-timeout 0 --solver-threads 1 || return 0
# Cut short: SIGTERM while the batch is still queued.
curl -s -o "$OUT/cut-result.json" -w '%{http_code}' -H 'Content-Type: application/json' \
    --data-binary "@$OUT/slow.json" "http://127.0.0.1:$PORT/v1/solve/batch" > "$OUT/cut-status" &
cut=$!
check "the batch is queued" wait_queued
stop_daemon TERM
wait "$cut"
check "--shutdown-timeout 0: the batch is cut short with 503" test "$(cat "$OUT/cut-status")" = 503
check "... shutting down" jis "$OUT/cut-result.json" /error/message "shutting down"
check "... and gaussrxd exits 0" test "$DSTATUS" = 0
