# Helpers for the integration tests: sourced by run.sh, never run alone.
#
# A test is a shell function in a t_*.sh file; `check DESCRIPTION COMMAND...`
# counts COMMAND's exit status as a pass or a failure. `start_daemon` runs
# gaussrxd on port 0 and reads the port it logged.

PASSED=0
FAILED=0

pass() { PASSED=$((PASSED + 1)); printf '  ok   %s\n' "$1"; }
fail() { FAILED=$((FAILED + 1)); printf '  FAIL %s\n' "$1"; [ -n "${2:-}" ] && printf '       %s\n' "$2"; return 0; }

# check DESCRIPTION COMMAND [ARG...]
check() {
    local what=$1; shift
    if "$@"; then pass "$what"; else fail "$what" "($*)"; fi
}

section() { printf '%s\n' "== $1"; }

# ---------------------------------------------------------------- daemon

# start_daemon NAME [GAUSSRXD ARGS...]: sets DPID, PORT, DLOG. The daemon's
# stderr (its log) goes to $OUT/NAME.log.
start_daemon() {
    local name=$1; shift
    DLOG=$OUT/$name.log
    : > "$DLOG"                      # exists before the first look at it
    # GAUSSRXD_WRAP: e.g. valgrind; unquoted on purpose (a command with options).
    $GAUSSRXD_WRAP "$GAUSSRXD" --port 0 "$@" 2> "$DLOG" &
    DPID=$!
    PORT=
    local i
    for i in $(seq 1 300); do
        PORT=$(sed -n 's/.*"event":"listening".*"port":\([0-9]*\).*/\1/p; s/.* event=listening .*port=\([0-9]*\).*/\1/p' "$DLOG" | head -n 1)
        [ -n "$PORT" ] && return 0
        kill -0 "$DPID" 2> /dev/null || break
        sleep 0.05
    done
    echo "gaussrxd ($name) did not start (or its port was not found); its log:" >&2
    cat "$DLOG" >&2
    kill -KILL "$DPID" 2> /dev/null
    fail "gaussrxd ($name) starts"
    return 1
}

# stop_daemon [SIGNAL]: signals DPID and waits; sets DSTATUS to its exit status.
stop_daemon() {
    kill -"${1:-TERM}" "$DPID" 2> /dev/null
    wait_daemon
}

# wait_daemon: waits for DPID (signalled already); sets DSTATUS.
wait_daemon() {
    DSTATUS=0
    wait "$DPID" || DSTATUS=$?
}

# ---------------------------------------------------------------- HTTP

# http METHOD PATH [CURL ARGS...]: body in $OUT/body, headers in $OUT/headers,
# status in STATUS.
http() {
    local method=$1 path=$2; shift 2
    local how=(-X "$method")
    [ "$method" = HEAD ] && how=(--head)     # -X HEAD would wait for a body
    rm -f "$OUT/body" "$OUT/headers"
    STATUS=$(curl -s -o "$OUT/body" -D "$OUT/headers" -w '%{http_code}' "${how[@]}" \
        --max-time 60 "$@" "http://127.0.0.1:$PORT$path")
}

# post PATH FILE [CURL ARGS...]: POST FILE as application/json.
post() {
    local path=$1 file=$2; shift 2
    http POST "$path" -H 'Content-Type: application/json' --data-binary "@$file" "$@"
}

status_is() { [ "$STATUS" = "$1" ]; }

# header_is NAME VALUE: the last response has header NAME equal to VALUE.
header_is() {
    local got
    got=$(tr -d '\r' < "$OUT/headers" | sed -n "s/^$1: //Ip" | tail -n 1)
    [ "$got" = "$2" ] || { echo "       header $1: '$got', want '$2'"; return 1; }
}

# ---------------------------------------------------------------- JSON

# jget FILE POINTER: the value at the JSON pointer (strings bare, the rest as
# JSON; "<missing>" if there is none).
jget() { python3 "$TESTDIR/json_get.py" "$1" "$2"; }

# jis FILE POINTER VALUE
jis() {
    local got
    got=$(jget "$1" "$2")
    [ "$got" = "$3" ] || { echo "       $2: '$got', want '$3'"; return 1; }
}

# ---------------------------------------------------------------- metrics

# metric SERIES: its value on /metrics now (0 when absent). SERIES as printed,
# labels included: gaussrx_solves_total{outcome="ok"}
metric() {
    curl -s "http://127.0.0.1:$PORT/metrics" |
        awk -v s="$1" 'index($0, s " ") == 1 { v = $2 } END { print (v == "" ? 0 : v) }'
}

# gt A B: A > B numerically.
gt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a > b) }'; }

# expect_fail COMMAND...: COMMAND exits non-zero (its output discarded).
expect_fail() { ! "$@" > /dev/null 2>&1; }
