# /metrics: the counters move with the requests.

section "metrics"
start_daemon metrics || return 0
m() { metric "$1"; }
# moved_by SERIES BEFORE N: SERIES is now BEFORE + N.
moved_by() {
    local now
    now=$(m "$1")
    awk -v a="$now" -v b="$2" -v n="$3" 'BEGIN { exit !(a == b + n) }' ||
        { echo "       $1: $now, want $2 + $3"; return 1; }
}

H='gaussrx_http_requests_total{endpoint="/healthz",status="200"}'
S='gaussrx_http_requests_total{endpoint="/v1/solve",status="200"}'
N='gaussrx_http_requests_total{endpoint="other",status="404"}'
U='gaussrx_http_requests_total{endpoint="/v1/solve",status="422"}'
OK='gaussrx_solves_total{outcome="ok"}'
ERR='gaussrx_solves_total{outcome="error"}'
IT=gaussrx_friction_iterations_total
LD=gaussrx_loads_total
BI=gaussrx_http_request_body_bytes_total
BO=gaussrx_http_response_body_bytes_total
HC='gaussrx_http_request_duration_seconds_count{endpoint="/v1/solve"}'
h0=$(m "$H"); s0=$(m "$S"); n0=$(m "$N"); u0=$(m "$U"); ok0=$(m "$OK"); err0=$(m "$ERR")
it0=$(m "$IT"); ld0=$(m "$LD"); bi0=$(m "$BI"); bo0=$(m "$BO"); hc0=$(m "$HC")

for i in 1 2 3; do http GET /healthz; done
http GET /no/such/thing
post /v1/solve "$FIXTURES/rail-slip.request.json"
post /v1/solve "$FIXTURES/five-mixed.request.json"
python3 -c 'import json, sys
d = json.load(open(sys.argv[1])); d["carrier"]["mass"] = 0; print(json.dumps(d))' \
    "$FIXTURES/one-fixed.request.json" > "$OUT/zero-mass.json"
post /v1/solve "$OUT/zero-mass.json"
sent=$(( $(wc -c < "$FIXTURES/rail-slip.request.json") + $(wc -c < "$FIXTURES/five-mixed.request.json") + $(wc -c < "$OUT/zero-mass.json") ))

check "requests_total counts 3 health checks" moved_by "$H" "$h0" 3
check "requests_total counts 2 solves answered 200" moved_by "$S" "$s0" 2
check "requests_total counts the 422 under /v1/solve" moved_by "$U" "$u0" 1
check "requests_total counts the 404 under other" moved_by "$N" "$n0" 1
check "solves_total{ok} moved by 2" moved_by "$OK" "$ok0" 2
check "solves_total{error} moved by 1" moved_by "$ERR" "$err0" 1
check "loads_total counts 1 + 5 (+ the refused one's 0 or 1)" gt "$(m "$LD")" "$((ld0 + 5))"
check "friction_iterations_total moved (rail-slip has friction)" gt "$(m "$IT")" "$it0"
check "request body bytes moved by what was sent" moved_by "$BI" "$bi0" "$sent"
check "response body bytes moved" gt "$(m "$BO")" "$bo0"
check "the /v1/solve latency histogram counted 3" moved_by "$HC" "$hc0" 3
check "open connections is at least 1 (this one)" gt "$(m gaussrx_open_connections)" 0
check "connections_total counts accepted connections" gt "$(m gaussrx_connections_total)" 8
http GET /metrics
check "the histogram has a +Inf bucket" grep -q 'gaussrx_http_request_duration_seconds_bucket{endpoint="/healthz",le="+Inf"}' "$OUT/body"
check "every sample line is NAME{LABELS} VALUE" awk '!/^#/ && !/^[a-z_]+(\{[^}]*\})? [0-9.e+-]+$/ { bad = 1; print "       " $0 } END { exit bad }' "$OUT/body"
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
