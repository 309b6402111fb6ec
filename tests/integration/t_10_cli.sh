# The command line: gaussrx and the flags of gaussrxd.

section "gaussrx command line"
ONE=$FIXTURES/one-fixed.request.json

exit_is() { local want=$1; shift; "$@" > "$OUT/stdout" 2> "$OUT/stderr"; [ $? -eq "$want" ]; }
stdout_has() { grep -q -- "$1" "$OUT/stdout"; }
stderr_has() { grep -q -- "$1" "$OUT/stderr"; }

check "gaussrx --version exits 0" exit_is 0 "$GAUSSRX" --version
check "gaussrx --version prints $VERSION" stdout_has "gaussrx $VERSION"
check "gaussrx --help exits 0" exit_is 0 "$GAUSSRX" --help
check "gaussrx --help shows usage" stdout_has "usage: gaussrx solve"
check "gaussrx without a command exits 2" exit_is 2 "$GAUSSRX"
check "gaussrx with an unknown command exits 2" exit_is 2 "$GAUSSRX" frobnicate
check "gaussrx with an unknown option exits 2" exit_is 2 "$GAUSSRX" solve --bogus "$ONE"
check "gaussrx with two files exits 2" exit_is 2 "$GAUSSRX" solve "$ONE" "$ONE"
check "gaussrx solve of a missing file exits 1" exit_is 1 "$GAUSSRX" solve "$OUT/no-such-file.json"

check "gaussrx validate of a fixture exits 0" exit_is 0 "$GAUSSRX" validate "$ONE"
check "gaussrx validate prints ok" stdout_has "^ok$"

python3 - "$ONE" > "$OUT/bad-mass.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["carrier"]["mass"] = -1.0; print(json.dumps(d))
PY
check "gaussrx validate of a negative mass exits 1" exit_is 1 "$GAUSSRX" validate "$OUT/bad-mass.json"
check "... and names the pointer on stderr" stderr_has "/carrier/mass"
check "gaussrx solve of a negative mass exits 1" exit_is 1 "$GAUSSRX" solve "$OUT/bad-mass.json"
check "... prints the error JSON" stdout_has '"code":"invalid_physics"'
check "... and the pointer on stderr" stderr_has "invalid_physics.*/carrier/mass"

printf '{"carrier": {"mass": 1,\n  "inertia": [1, 1, 1],,}' > "$OUT/malformed.json"
check "gaussrx solve of malformed JSON exits 1" exit_is 1 "$GAUSSRX" solve "$OUT/malformed.json"
check "... with line and column on stderr" stderr_has "malformed_json.*line 2, column"

"$GAUSSRX" solve "$ONE" > "$OUT/solve-file.json"
"$GAUSSRX" solve < "$ONE" > "$OUT/solve-stdin.json"
"$GAUSSRX" solve - < "$ONE" > "$OUT/solve-dash.json"
check "gaussrx solve reads standard input when no file is given" cmp -s "$OUT/solve-file.json" "$OUT/solve-stdin.json"
check "gaussrx solve reads standard input for -" cmp -s "$OUT/solve-file.json" "$OUT/solve-dash.json"
"$GAUSSRX" solve --pretty "$ONE" > "$OUT/solve-pretty.json"
same_json() { python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1])) != json.load(open(sys.argv[2])))' "$1" "$2"; }
more_lines() { [ "$(wc -l < "$1")" -gt "$(wc -l < "$2")" ]; }
check "gaussrx solve --pretty indents" more_lines "$OUT/solve-pretty.json" "$OUT/solve-file.json"
check "gaussrx solve --pretty is the same document" same_json "$OUT/solve-pretty.json" "$OUT/solve-file.json"

section "gaussrxd flags"
check "gaussrxd --version exits 0" exit_is 0 "$GAUSSRXD" --version
check "gaussrxd --version prints $VERSION" stdout_has "gaussrxd $VERSION"
check "gaussrxd --help exits 0" exit_is 0 "$GAUSSRXD" --help
for flag in --listen --port --threads --solver-threads --batch-queue --max-body --max-loads \
    --timeout --request-timeout --shutdown-timeout --max-connections --log-format --health-check; do
    check "gaussrxd --help documents $flag" stdout_has "^  $flag"
done
for d in "default 127.0.0.1" "default 8080" "default 67108864" "default 100000" "default 30" "default 120" \
    "default json" "default 1024" "CPUs this process may use" "GAUSSRX_PORT"; do
    check "gaussrxd --help states '$d'" stdout_has "$d"
done
check "gaussrxd with an unknown flag exits 2" exit_is 2 "$GAUSSRXD" --bogus
check "gaussrxd --port 70000 exits 2" exit_is 2 "$GAUSSRXD" --port 70000
check "gaussrxd --max-body 12q exits 2" exit_is 2 "$GAUSSRXD" --max-body 12q
check "gaussrxd --log-format xml exits 2" exit_is 2 "$GAUSSRXD" --log-format xml
check "gaussrxd --threads without a value exits 2" exit_is 2 "$GAUSSRXD" --threads
check "GAUSSRX_PORT=x exits 2 naming the variable" exit_is 2 env GAUSSRX_PORT=x "$GAUSSRXD"
check "... on stderr" stderr_has "GAUSSRX_PORT"
