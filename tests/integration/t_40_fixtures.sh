# POST /v1/solve answers exactly what the command line prints for the same file.

section "fixtures: HTTP against the command line"
start_daemon fixtures || return 0
n=0
for f in "$FIXTURES"/*.request.json; do
    name=${f##*/}; name=${name%.request.json}
    "$GAUSSRX" solve "$f" > "$OUT/cli-$name.json"
    post /v1/solve "$f"
    check "$name: 200" status_is 200
    # The command line ends its output with a newline; the HTTP body does not.
    { cat "$OUT/body"; echo; } > "$OUT/http-$name.json"
    check "$name: byte-identical to gaussrx solve" cmp -s "$OUT/http-$name.json" "$OUT/cli-$name.json"
    n=$((n + 1))
done
check "all $n fixtures were compared" test "$n" -ge 14

# The same holds for a refused request.
python3 -c 'import json, sys
d = json.load(open(sys.argv[1])); d["loads"][0]["joint"]["type"] = "welded"; print(json.dumps(d))' \
    "$FIXTURES/one-fixed.request.json" > "$OUT/bad-joint.json"
"$GAUSSRX" solve "$OUT/bad-joint.json" > "$OUT/cli-bad-joint.json" 2> /dev/null
post /v1/solve "$OUT/bad-joint.json"
check "an unknown joint type is 422" status_is 422
{ cat "$OUT/body"; echo; } > "$OUT/http-bad-joint.json"
check "... with the same error JSON as gaussrx solve" cmp -s "$OUT/http-bad-joint.json" "$OUT/cli-bad-joint.json"
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
