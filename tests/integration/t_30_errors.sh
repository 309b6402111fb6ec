# Every error status: the JSON error object, its code, pointer, line and column.

section "errors"
start_daemon errors || return 0
ONE=$FIXTURES/one-fixed.request.json

# is_error STATUS CODE: the last reply has that status and error code.
is_error() {
    status_is "$1" && jis "$OUT/body" /status error && jis "$OUT/body" /error/code "$2" &&
        header_is Content-Type application/json
}

printf '{"carrier": {"mass": 1,\n  "inertia": [1, 1, 1],,}' > "$OUT/malformed.json"
post /v1/solve "$OUT/malformed.json"
check "malformed JSON is 400 malformed_json" is_error 400 malformed_json
check "... at line 2" jis "$OUT/body" /error/line 2
check "... with a column" gt "$(jget "$OUT/body" /error/column)" 0

http GET /nope
check "an unknown path is 404 not_found" is_error 404 not_found
http GET /v1/solve/
check "a trailing slash is not the endpoint (404)" is_error 404 not_found

http GET /v1/solve
check "GET /v1/solve is 405 method_not_allowed" is_error 405 method_not_allowed
check "... with Allow: POST" header_is Allow POST
http PUT /v1/solve/batch -H 'Content-Type: application/json' --data-binary "@$ONE"
check "PUT /v1/solve/batch is 405" is_error 405 method_not_allowed
check "... with Allow: POST" header_is Allow POST
http POST /healthz -H 'Content-Type: application/json' -d '{}'
check "POST /healthz is 405" is_error 405 method_not_allowed
check "... with Allow: GET, HEAD" header_is Allow "GET, HEAD"
http DELETE /metrics
check "DELETE /metrics is 405" is_error 405 method_not_allowed

http POST /v1/solve -H 'Content-Type: text/plain' --data-binary "@$ONE"
check "Content-Type text/plain is 415 unsupported_media_type" is_error 415 unsupported_media_type
http POST /v1/solve -H 'Content-Type:' --data-binary "@$ONE"
check "no Content-Type is 415" is_error 415 unsupported_media_type
http POST /v1/solve -H 'Content-Type: application/jsonx' --data-binary "@$ONE"
check "Content-Type application/jsonx is 415" is_error 415 unsupported_media_type
http POST /v1/solve -H 'Content-Type: Application/JSON; charset=utf-8' --data-binary "@$ONE"
check "Content-Type Application/JSON; charset=utf-8 is accepted" status_is 200

# edit FIXTURE PYTHON-STATEMENT > FILE: the fixture with one change.
edit() {
    python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
exec(sys.argv[2])
print(json.dumps(d))' "$1" "$2"
}
edit "$ONE" 'd["gravty"] = [0, 0, -9.81]' > "$OUT/unknown-field.json"
post /v1/solve "$OUT/unknown-field.json"
check "an unknown field is 422 invalid_request" is_error 422 invalid_request
check "... pointing at /gravty" jis "$OUT/body" /error/pointer /gravty
check "... line null" jis "$OUT/body" /error/line null
edit "$ONE" 'd["loads"][0]["mass"] = -5.0' > "$OUT/bad-mass.json"
post /v1/solve "$OUT/bad-mass.json"
check "a negative mass is 422 invalid_physics" is_error 422 invalid_physics
check "... pointing at /loads/0/mass" jis "$OUT/body" /error/pointer /loads/0/mass

# Nothing a client sends is a 500: a few hostile bodies.
python3 - "$OUT" <<'PY'
import os, sys
out = sys.argv[1]
bodies = {
    "empty": b"",
    "nul": b"\0\0\0",
    "binary": bytes(range(256)) * 8,
    "deep": b"[" * 100000 + b"]" * 100000,
    "huge-number": b'{"carrier": {"mass": 1e999999}}',
    "bad-utf8": b'{"carrier": {"name": "\xff\xfe"}}',
    "scalar": b"42",
    "loads-object": b'{"carrier": {"mass": 1, "inertia": [1,1,1]}, "loads": {}}',
}
for name, body in bodies.items():
    open(os.path.join(out, "hostile-" + name), "wb").write(body)
PY
for f in "$OUT"/hostile-*; do
    post /v1/solve "$f"
    check "hostile body ${f##*/hostile-} gets a 4xx" test "$STATUS" -ge 400 -a "$STATUS" -lt 500
    post /v1/solve/batch "$f"
    check "hostile batch ${f##*/hostile-} gets a 4xx" test "$STATUS" -ge 400 -a "$STATUS" -lt 500
done
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0

section "limits: --max-body 4096, --max-loads 2"
start_daemon limits --max-body 4096 --max-loads 2 || return 0
python3 -c 'import json, sys; print(json.dumps({"pad": "x" * 10000}))' > "$OUT/10k.json"
post /v1/solve "$OUT/10k.json"
check "a 10 kB body (Content-Length) is 413 too_large" is_error 413 too_large
check "... and the connection is closed" header_is Connection close
post /v1/solve "$OUT/10k.json" -H 'Transfer-Encoding: chunked'
check "a 10 kB chunked body is 413 too_large" is_error 413 too_large
python3 -c 'import sys; sys.stdout.write("x" * 3000000)' > "$OUT/3m.json"
post /v1/solve "$OUT/3m.json" -H 'Expect: 100-continue'
check "a 3 MB body with Expect: 100-continue is 413 too_large" is_error 413 too_large
post /v1/solve/batch "$OUT/10k.json"
check "a 10 kB batch is 413 too_large" is_error 413 too_large
post /v1/solve "$ONE"
check "a body under the limit is solved" status_is 200
post /v1/solve "$FIXTURES/five-mixed.request.json" -H 'Content-Type: application/json'
if [ "$(wc -c < "$FIXTURES/five-mixed.request.json")" -le 4096 ]; then
    check "five loads over --max-loads 2 is 413 too_large" is_error 413 too_large
fi
edit "$FIXTURES/five-mixed.request.json" 'pass' > "$OUT/five-compact.json"
post /v1/solve "$OUT/five-compact.json"
check "five loads (compact, under the body limit) over --max-loads 2 is 413 too_large" is_error 413 too_large
http GET /healthz
check "the daemon still answers after the 413s" status_is 200
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0

section "overload: --max-connections 1"
start_daemon overload --max-connections 1 || return 0
exec 3<> "/dev/tcp/127.0.0.1/$PORT"    # holds the one connection served
sleep 0.2
http GET /healthz
check "a second connection is 503 overloaded" is_error 503 overloaded
check "... with Retry-After" header_is Retry-After 1
check "... and Connection: close" header_is Connection close
printf 'GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n' >&3
first_line=$(head -n 1 <&3 | tr -d '\r')
check "the connection within the limit is served" test "$first_line" = "HTTP/1.1 200 OK"
exec 3<&-
served=0
for i in $(seq 1 50); do
    http GET /healthz
    [ "$STATUS" = 200 ] && { served=1; break; }
    sleep 0.05
done
check "once it closes, a new connection is served" test "$served" = 1
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
