# The GET endpoints: health, schemas (served byte for byte), OpenAPI, metrics.

section "GET endpoints"
start_daemon endpoints || return 0

http GET /healthz
check "GET /healthz is 200" status_is 200
check "... with {\"status\":\"ok\"}" jis "$OUT/body" /status ok
check "... as application/json" header_is Content-Type application/json
http GET '/healthz?probe=1'
check "GET /healthz?probe=1 ignores the query" status_is 200
http HEAD /healthz
check "HEAD /healthz is 200" status_is 200
check "... with the Content-Length of the GET" header_is Content-Length 15
# On the wire: nothing after the blank line that ends the headers.
raw_head() {
    exec 3<> "/dev/tcp/127.0.0.1/$PORT"
    printf 'HEAD /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n' >&3
    cat <&3 > "$OUT/raw-head"
    exec 3<&-
    [ "$(tail -c 4 "$OUT/raw-head" | od -An -c | tr -d ' ')" = '\r\n\r\n' ]
}
check "... and no body on the wire" raw_head

for pair in request:schemas/request.schema.json response:schemas/response.schema.json; do
    name=${pair%%:*}; file=${pair#*:}
    http GET "/v1/schema/$name"
    check "GET /v1/schema/$name is 200" status_is 200
    check "... byte-identical to $file" cmp -s "$OUT/body" "$file"
    check "... as application/json" header_is Content-Type application/json
done
http GET /openapi.json
check "GET /openapi.json is 200" status_is 200
check "... byte-identical to schemas/openapi.json" cmp -s "$OUT/body" schemas/openapi.json

http GET /metrics
check "GET /metrics is 200" status_is 200
check "... in the Prometheus text format" header_is Content-Type "text/plain; version=0.0.4; charset=utf-8"
check "... with the build info" grep -q "^gaussrx_build_info{version=\"$VERSION\"} 1$" "$OUT/body"
check "... counting the health checks so far" grep -q '^gaussrx_http_requests_total{endpoint="/healthz",status="200"} 4$' "$OUT/body"

# Keep-alive: two requests on one connection.
curl -s -o /dev/null -o /dev/null -w '%{num_connects}\n' "http://127.0.0.1:$PORT/healthz" \
    "http://127.0.0.1:$PORT/healthz" > "$OUT/connects"
check "two GETs reuse one connection" test "$(awk '{ s += $1 } END { print s }' "$OUT/connects")" = 1

stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
