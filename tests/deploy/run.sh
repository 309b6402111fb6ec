#!/usr/bin/env bash
# make deploy-test: docker/ tested on this machine, without a Docker engine.
#
#  1. The Dockerfile's build stage, as written: its RUN lines run in a fresh
#     clone (with .dockerignore applied) and a fresh PREFIX; the runtime
#     stage's COPY sources must be there, its packages must own the daemon's
#     libraries, and its HEALTHCHECK must pass against the installed daemon,
#     run with the runtime stage's ENV as an unprivileged user.
#  2. Three gaussrxd on loopback behind nginx running docker/nginx.conf (only
#     its "deploy-test:" lines rewritten): solves through nginx must equal
#     direct answers; one replica is SIGKILLed in the middle of a run and no
#     request may fail; restarted, it must get traffic again. Another gets
#     SIGTERM mid-run (docker stop): no request may fail, and it must stop.
#  3. Throughput with wrk: one daemon direct, then three behind nginx.
#
# Environment: BUILD (default build), DEPLOY_REQUESTS (300),
# DEPLOY_KILL_REQUESTS (1500, the kill after a third of them),
# DEPLOY_CONCURRENCY (8), DEPLOY_BENCH_SECONDS (10; 0 skips wrk),
# DEPLOY_BENCH_CONNECTIONS (64), DEPLOY_BENCH_EXTRA=1 (also nginx in front of
# one replica, and replicas with --threads 1), DEPLOY_APT=1 (run the build
# stage's apt-get lines too), DEPLOY_PYTHON (python3), KEEP_OUT=1 (keep the
# scratch directory). Last line: "N passed, N failed"; exit 1 on a failure.
set -u

TESTDIR=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$TESTDIR/../.." && pwd)
cd "$ROOT" || exit 2

BUILD=${BUILD:-build}
case $BUILD in /*) BIN=$BUILD ;; *) BIN=$ROOT/$BUILD ;; esac
GAUSSRXD=$BIN/gaussrxd
PY=${DEPLOY_PYTHON:-python3}
# The interpreter itself, not a version manager's shim in front of it.
PY=$("$PY" -c 'import sys; print(sys.executable)') || { echo "no python3 (make deps)" >&2; exit 2; }
TOOL=("$PY" "$TESTDIR/deploytool.py")
REQUESTS=${DEPLOY_REQUESTS:-300}
KILL_REQUESTS=${DEPLOY_KILL_REQUESTS:-1500}
CONCURRENCY=${DEPLOY_CONCURRENCY:-8}
BENCH_SECONDS=${DEPLOY_BENCH_SECONDS:-10}
BENCH_CONNECTIONS=${DEPLOY_BENCH_CONNECTIONS:-64}
DOCKERFILE=docker/Dockerfile
NGINX_CONF=docker/nginx.conf
EXAMPLES=(examples/*.json)
BENCH_BODY=examples/soyuz.json

NGINX=$(command -v nginx || echo /usr/sbin/nginx)
[ -x "$GAUSSRXD" ] || { echo "missing $GAUSSRXD: build first (make all)" >&2; exit 2; }
for tool in git curl "$PY" readelf "$NGINX"; do
    command -v "$tool" > /dev/null || { echo "$tool is needed (make deps)" >&2; exit 2; }
done
if [ "$BENCH_SECONDS" != 0 ] && ! command -v wrk > /dev/null; then
    echo "wrk is needed (make deps), or DEPLOY_BENCH_SECONDS=0" >&2; exit 2
fi

PASSED=0
FAILED=0
pass() { PASSED=$((PASSED + 1)); printf '  ok   %s\n' "$1"; }
fail() { FAILED=$((FAILED + 1)); printf '  FAIL %s\n' "$1"; }
check() {
    local what=$1; shift
    if "$@"; then pass "$what"; else fail "$what"; fi
}
section() { printf '== %s\n' "$1"; }
fails() { ! "$@"; }
now() { date +%s.%N; }

# nginx's workers run as www-data when the test is root: they must reach
# their temp paths under $T.
T=$(mktemp -d "${TMPDIR:-/tmp}/gaussrx-deploy.XXXXXX")
chmod 755 "$T"
# One copy of the daemon for every replica and restart, whatever rebuilds
# $BUILD meanwhile.
cp "$GAUSSRXD" "$T/gaussrxd" && GAUSSRXD=$T/gaussrxd
PIDS=()
cleanup() {
    local p i
    for p in "${PIDS[@]}"; do kill -TERM "$p" 2> /dev/null; done
    for p in "${PIDS[@]}"; do
        for i in $(seq 1 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
        kill -KILL "$p" 2> /dev/null
    done
    if [ "${KEEP_OUT:-0}" = 1 ] || [ "$FAILED" -gt 0 ]; then
        echo "logs kept in $T"
    else
        rm -rf "$T"
    fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Background processes are disowned (bash reaps them all the same) so that a
# SIGKILLed replica is not reported as a job; `gone PID` waits for one to exit.
gone() {
    local i
    for i in $(seq 1 100); do kill -0 "$1" 2> /dev/null || return 0; sleep 0.05; done
    return 1
}

forget() {    # forget PID: no longer ours to stop (it exited)
    local p keep=()
    for p in "${PIDS[@]}"; do [ "$p" = "$1" ] || keep+=("$p"); done
    PIDS=("${keep[@]}")
}

# launch NAME COMMAND...: runs a gaussrxd command in the background, its log
# (stderr) in $T/NAME.log; waits for its "listening" line; sets LPID, LPORT.
launch() {
    local name=$1 i; shift
    "$@" 2> "$T/$name.log" > /dev/null &
    LPID=$!
    disown "$LPID"
    PIDS+=("$LPID")
    LPORT=
    for i in $(seq 1 200); do
        LPORT=$(sed -n 's/.*"event":"listening".*"port":\([0-9]*\).*/\1/p' "$T/$name.log" | head -n 1)
        [ -n "$LPORT" ] && return 0
        kill -0 "$LPID" 2> /dev/null || break
        sleep 0.05
    done
    echo "       $name did not start; its log:"; sed 's/^/       /' "$T/$name.log"
    return 1
}

stop() {      # stop PID: SIGTERM, and wait for it to exit
    kill -TERM "$1" 2> /dev/null
    gone "$1" || kill -KILL "$1" 2> /dev/null
    forget "$1"
}

solve_ok() {  # solve_ok PORT FILE: HTTP 200 with "status":"ok"
    local body
    body=$(curl -s --max-time 30 -H 'Content-Type: application/json' \
        --data-binary "@$2" "http://127.0.0.1:$1/v1/solve") || return 1
    case $body in '{"status":"ok"'*) return 0 ;; esac
    echo "       $body" | head -c 300; echo
    return 1
}

# start_nginx NAME HOST:PORT,...: docker/nginx.conf rendered into $T/NAME/ for
# those upstreams and a free port, checked with nginx -t, started in the
# foreground (its own prefix, pid file and temp paths, not the system's);
# sets NPID, NPORT.
start_nginx() {
    local name=$1 ups=$2 dir=$T/$1 i
    mkdir -p "$dir" && chmod 755 "$dir"
    NPORT=$("${TOOL[@]}" free-port)
    NPID=
    "${TOOL[@]}" render-nginx "$NGINX_CONF" "$dir/nginx.conf" --listen "127.0.0.1:$NPORT" \
        --upstream "$ups" --dir "$dir" || return 1
    local g="daemon off; pid $dir/nginx.pid;"
    if ! "$NGINX" -t -q -p "$dir/" -c "$dir/nginx.conf" -e stderr -g "$g" 2> "$dir/test.log"; then
        echo "       nginx -t:"; sed 's/^/       /' "$dir/test.log"; return 1
    fi
    "$NGINX" -p "$dir/" -c "$dir/nginx.conf" -e stderr -g "$g" 2> "$dir/error.log" &
    NPID=$!
    disown "$NPID"
    PIDS+=("$NPID")
    for i in $(seq 1 100); do
        [ "$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$NPORT/healthz")" = 200 ] && return 0
        kill -0 "$NPID" 2> /dev/null || break
        sleep 0.05
    done
    echo "       nginx did not answer; its log:"; sed 's/^/       /' "$dir/error.log"
    return 1
}

stop_nginx() { [ -n "$NPID" ] && stop "$NPID"; NPID=; }

# wrk_run NAME URL: wrk POSTing $BENCH_BODY; sets RPS, P50, P99 (ms), WRK_ERRORS.
wrk_run() {
    local name=$1 url=$2 line
    GAUSSRX_WRK_BODY=$BENCH_BODY wrk -t2 -c"$BENCH_CONNECTIONS" -d"${BENCH_SECONDS}s" \
        -s "$TESTDIR/post.lua" "$url/v1/solve" > "$T/wrk-$name.txt" 2>&1
    line=$(grep '^wrk-result' "$T/wrk-$name.txt" | tail -n 1)
    [ -n "$line" ] || { RPS=0 P50=0 P99=0 WRK_ERRORS=unknown; sed 's/^/       /' "$T/wrk-$name.txt"; return 1; }
    eval "$(echo "$line" | tr ' ' '\n' | grep '=' | sed 's/^/W_/')"
    RPS=$(awk -v n="$W_requests" -v us="$W_duration_us" 'BEGIN { printf "%.0f", n / (us / 1e6) }')
    P50=$(awk -v v="$W_p50_us" 'BEGIN { printf "%.2f", v / 1e3 }')
    P99=$(awk -v v="$W_p99_us" 'BEGIN { printf "%.2f", v / 1e3 }')
    WRK_ERRORS=$((W_connect + W_read + W_write + W_status + W_timeout))
    printf '       %-34s %7s req/s  p50 %6s ms  p99 %6s ms  %s requests, %s errors\n' \
        "$name" "$RPS" "$P50" "$P99" "$W_requests" "$WRK_ERRORS"
    [ "$WRK_ERRORS" = 0 ]
}

json_field() { "$PY" -c 'import json,sys; v=json.load(open(sys.argv[1])).get(sys.argv[2]); print("" if v is None else (f"{v:.2f}" if isinstance(v,float) else v))' "$1" "$2"; }

# ---------------------------------------------------------------- 1. Dockerfile
section "$DOCKERFILE: the build stage on a clean clone, PREFIX=$T/prefix"
TOP=$(git rev-parse --show-toplevel 2> /dev/null || echo "$ROOT")
check "git clone of the repository (HEAD $(git -C "$TOP" rev-parse --short HEAD 2> /dev/null))" \
    git clone -q --no-hardlinks "$TOP" "$T/src"
check ".dockerignore keeps build outputs (and .git) out of the build context" \
    "${TOOL[@]}" dockerignore "$T/src" .dockerignore
APT=()
[ "${DEPLOY_APT:-0}" = 1 ] && APT=(--apt)
check "the build stage's RUN lines succeed in the clone" \
    "${TOOL[@]}" replay "$DOCKERFILE" "$T/src" --prefix "$T/prefix" --log "$T/replay.log" "${APT[@]}"
check "every COPY --from=build of the runtime stage finds its source in PREFIX" \
    "${TOOL[@]}" copies "$DOCKERFILE" "$T/prefix"
if [ -x "$T/prefix/bin/gaussrxd" ]; then
    check "the runtime stage installs the package of every library gaussrxd links" \
        "${TOOL[@]}" libs "$DOCKERFILE" "$T/prefix/bin/gaussrxd"
    # The runtime stage's ENV, but loopback only on this machine.
    mapfile -t RENV < <("${TOOL[@]}" stage-env "$DOCKERFILE" runtime)
    HPORT=$("${TOOL[@]}" free-port)
    AS=()
    if [ "$(id -u)" = 0 ] && command -v setpriv > /dev/null; then
        AS=(setpriv --reuid=nobody --regid=nogroup --clear-groups)
    fi
    echo "       runtime ENV: ${RENV[*]} (GAUSSRX_LISTEN=127.0.0.1 GAUSSRX_PORT=$HPORT here)"
    if check "the installed gaussrxd starts with that environment${AS:+ as nobody}" \
        launch installed env "${RENV[@]}" GAUSSRX_LISTEN=127.0.0.1 GAUSSRX_PORT="$HPORT" \
        "${AS[@]}" "$T/prefix/bin/gaussrxd"; then
        IPID=$LPID
        HC=$("${TOOL[@]}" healthcheck "$DOCKERFILE")
        echo "       HEALTHCHECK CMD $HC"
        check "the HEALTHCHECK command exits 0" \
            env PATH="$T/prefix/bin:$PATH" GAUSSRX_PORT="$HPORT" sh -c "$HC"
        check "the installed gaussrxd solves examples/soyuz.json" solve_ok "$HPORT" examples/soyuz.json
        stop "$IPID"
        check "the HEALTHCHECK command fails once the daemon is gone" \
            fails env PATH="$T/prefix/bin:$PATH" GAUSSRX_PORT="$HPORT" sh -c "$HC" 2> /dev/null
    fi
fi

check "docker/compose.yaml, $NGINX_CONF, $DOCKERFILE and gaussrxd agree (names, ports, body limit, timeouts)" \
    "${TOOL[@]}" consistency docker/compose.yaml "$NGINX_CONF" "$DOCKERFILE" "$GAUSSRXD"

# ---------------------------------------------------------------- 2. nginx
section "three gaussrxd behind nginx running $NGINX_CONF ($("$NGINX" -v 2>&1 | sed 's/.*version: //'))"
R_PID=() R_PORT=()
for i in 1 2 3; do
    if launch "replica$i" "$GAUSSRXD" --port 0; then
        R_PID[i]=$LPID R_PORT[i]=$LPORT
    fi
done
check "three replicas listening on 127.0.0.1: ${R_PORT[*]}" [ "${#R_PORT[@]}" = 3 ]
UPS="127.0.0.1:${R_PORT[1]},127.0.0.1:${R_PORT[2]},127.0.0.1:${R_PORT[3]}"
if ! check "nginx -t accepts $NGINX_CONF rendered for loopback, and nginx answers" start_nginx lb "$UPS"; then
    echo "$PASSED passed, $FAILED failed"; exit 1
fi
echo "       $(diff "$NGINX_CONF" "$T/lb/nginx.conf" | grep -c '^>') lines differ from $NGINX_CONF, all marked deploy-test:"
LB=http://127.0.0.1:$NPORT
DIRECT=http://127.0.0.1:${R_PORT[1]}
ACCESS=$T/lb/access.log

T0=$(now)
check "$REQUESTS solves through nginx: all HTTP 200, each body equal to the direct answer" \
    "${TOOL[@]}" load --url "$LB" --direct "$DIRECT" --requests "$REQUESTS" \
    --concurrency "$CONCURRENCY" --report "$T/first.json" "${EXAMPLES[@]}"
"${TOOL[@]}" accesslog "$ACCESS" --since "$T0" > "$T/first.access"
for i in 1 2 3; do
    n=$(awk -v a="127.0.0.1:${R_PORT[i]}" '$1 == "served" && $2 == a { print $3 }' "$T/first.access")
    check "replica $i (port ${R_PORT[i]}) served ${n:-0} of them" [ "${n:-0}" -gt 0 ]
done

# The batch endpoint through nginx, and the body limit at its edge: nginx
# must pass what the daemon accepts, and refuse one byte more itself.
"${TOOL[@]}" batch "$T/batch.json" "${EXAMPLES[@]}"
post_file() {   # post_file URL PATH FILE OUT: prints the HTTP status
    curl -s --max-time 120 -o "$4" -w '%{http_code}' -H 'Content-Type: application/json' \
        --data-binary "@$3" "$1$2"
}
same_batch() {
    local a b
    a=$(post_file "$LB" /v1/solve/batch "$T/batch.json" "$T/batch.lb")
    b=$(post_file "$DIRECT" /v1/solve/batch "$T/batch.json" "$T/batch.direct")
    [ "$a" = 200 ] && [ "$b" = 200 ] && cmp -s "$T/batch.lb" "$T/batch.direct"
}
check "POST /v1/solve/batch of the ${#EXAMPLES[@]} examples through nginx: 200, the direct answer" same_batch
LIMIT=$("${TOOL[@]}" body-limit "$NGINX_CONF")
"${TOOL[@]}" pad examples/soyuz.json "$T/limit.json" "$LIMIT"
"${TOOL[@]}" pad examples/soyuz.json "$T/over.json" "$((LIMIT + 1))"
at_limit() {
    local s
    s=$(post_file "$LB" /v1/solve "$T/limit.json" "$T/limit.out")
    [ "$s" = 200 ] && grep -q '^{"status":"ok"' "$T/limit.out" || { echo "       HTTP $s"; return 1; }
}
over_limit() {    # nginx's own 413 (HTML), not the daemon's (JSON)
    local s
    s=$(post_file "$LB" /v1/solve "$T/over.json" "$T/over.out")
    [ "$s" = 413 ] && grep -qi nginx "$T/over.out" || { echo "       HTTP $s: $(head -c 120 "$T/over.out")"; return 1; }
}
check "a $LIMIT-byte solve (client_max_body_size) passes nginx and the daemon solves it" at_limit
check "one byte more gets nginx's own 413" over_limit
rm -f "$T/limit.json" "$T/over.json"

# ---------------------------------------------------------------- 3. SIGKILL
section "SIGKILL replica 2 in the middle of a run"
KILL_AFTER=$((KILL_REQUESTS / 3))
check "$KILL_REQUESTS solves, replica 2 killed after $KILL_AFTER: none failed, all equal to the direct answers" \
    "${TOOL[@]}" load --url "$LB" --direct "$DIRECT" --requests "$KILL_REQUESTS" \
    --concurrency "$CONCURRENCY" --kill-pid "${R_PID[2]}" --kill-after "$KILL_AFTER" \
    --report "$T/kill.json" "${EXAMPLES[@]}"
gone "${R_PID[2]}"
forget "${R_PID[2]}"
KILL_T=$(json_field "$T/kill.json" kill_t)
KILL_SENT=$(json_field "$T/kill.json" sent)
KILL_FAILED=$(json_field "$T/kill.json" failed)
KILL_MAX_MS=$(json_field "$T/kill.json" max_ms_after_kill)
# nginx may not have written the last lines yet: read the log again before concluding
for _ in 1 2 3 4 5; do
    "${TOOL[@]}" accesslog "$ACCESS" --since "${KILL_T:-0}" > "$T/kill.access"
    RETRIED=$(awk '$1 == "retried" { print $2 }' "$T/kill.access")
    [ "${RETRIED:-0}" -gt 0 ] && break
    sleep 0.2
done
RECOVER_S=$(awk '$1 == "recover_s" { print $2 }' "$T/kill.access")
echo "       after the kill: nginx retried $RETRIED requests on another replica, the last" \
     "${RECOVER_S}s after the kill; slowest answer then ${KILL_MAX_MS} ms"
check "nginx did send requests to the dead replica and retried them elsewhere" [ "${RETRIED:-0}" -gt 0 ]

# The load goes on through the restart: how soon nginx sends the replica
# traffic again is then nginx's doing (fail_timeout), not the test's.
"${TOOL[@]}" load --url "$LB" --direct "$DIRECT" --requests 100000 --max-seconds 20 \
    --concurrency "$CONCURRENCY" --until-metric "http://127.0.0.1:${R_PORT[2]}/metrics" \
    --report "$T/revive.json" --ready-file "$T/revive.started" "${EXAMPLES[@]}" > "$T/revive.out" 2>&1 &
REVIVE_LOAD=$!
for i in $(seq 1 100); do [ -e "$T/revive.started" ] && break; sleep 0.05; done
sleep 0.2
RESTART_T=$(now)
if check "replica 2 restarted on its port ${R_PORT[2]}" launch replica2b "$GAUSSRXD" --port "${R_PORT[2]}"; then
    R_PID[2]=$LPID
    READY_T=$(now)
    echo "       listening again $(awk -v a="$RESTART_T" -v b="$READY_T" 'BEGIN { printf "%.2f", b - a }')s after the restart"
fi
wait "$REVIVE_LOAD"
REVIVE_RC=$?
cat "$T/revive.out"
check "replica 2 gets solves through nginx again (its /metrics counter moves), none failed meanwhile" [ "$REVIVE_RC" = 0 ]
SEEN_T=$(json_field "$T/revive.json" seen_t)
if [ -n "$SEEN_T" ] && [ -n "${READY_T:-}" ]; then
    REJOIN_S=$(awk -v a="$READY_T" -v b="$SEEN_T" 'BEGIN { printf "%.2f", b - a }')
fi
echo "       replica 2 served its first solve through nginx ${REJOIN_S:-?}s after it was listening" \
     "(nginx's fail_timeout: $(sed -n 's/.*fail_timeout=\([0-9a-z]*\).*/\1/p' "$NGINX_CONF" | head -n 1))"
# ---------------------------------------------------------------- 4. SIGTERM
section "SIGTERM replica 3 in the middle of a run (docker stop, a rolling update)"
check "$KILL_REQUESTS solves, replica 3 sent SIGTERM after $KILL_AFTER: none failed, all equal to the direct answers" \
    "${TOOL[@]}" load --url "$LB" --direct "$DIRECT" --requests "$KILL_REQUESTS" \
    --concurrency "$CONCURRENCY" --kill-pid "${R_PID[3]}" --kill-signal TERM --kill-after "$KILL_AFTER" \
    --report "$T/term.json" "${EXAMPLES[@]}"
TERM_SENT=$(json_field "$T/term.json" sent)
TERM_FAILED=$(json_field "$T/term.json" failed)
stopped_in_time() {   # within the daemon's --shutdown-timeout (30 s) and a margin
    local i
    for i in $(seq 1 350); do
        kill -0 "${R_PID[3]}" 2> /dev/null || break
        sleep 0.1
    done
    grep -q '"event":"stopped"' "$T/replica3.log" || { grep -v '"method"' "$T/replica3.log" | tail -n 3 | sed 's/^/       /'; return 1; }
    echo "       $(grep -o '"event":"stopping"[^}]*' "$T/replica3.log"); gone $((i / 10)).$((i % 10)) s after the run"
}
check "replica 3 finished its in-flight requests and stopped (\"stopped\" logged)" stopped_in_time
forget "${R_PID[3]}"
if launch replica3b "$GAUSSRXD" --port "${R_PORT[3]}"; then R_PID[3]=$LPID; else fail "replica 3 restarted"; fi
stop_nginx

# ---------------------------------------------------------------- 5. wrk
if [ "$BENCH_SECONDS" != 0 ]; then
    section "throughput: wrk -t2 -c$BENCH_CONNECTIONS -d${BENCH_SECONDS}s, POST /v1/solve $BENCH_BODY, $(nproc) cores"
    echo "       load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
    check "one gaussrxd direct (--threads default): no errors" wrk_run "1 gaussrxd direct" "$DIRECT"
    RPS_DIRECT=$RPS
    if start_nginx bench3 "$UPS"; then
        check "three gaussrxd behind nginx: no errors" wrk_run "3 gaussrxd behind nginx" "http://127.0.0.1:$NPORT"
        RPS_NGINX3=$RPS
        stop_nginx
    else
        fail "nginx for the benchmark"
    fi
    if [ "${DEPLOY_BENCH_EXTRA:-0}" = 1 ]; then
        start_nginx bench1 "127.0.0.1:${R_PORT[1]}" &&
            check "one gaussrxd behind nginx: no errors" wrk_run "1 gaussrxd behind nginx" "http://127.0.0.1:$NPORT"
        stop_nginx
        for i in 1 2 3; do stop "${R_PID[i]}"; done
        T1=()
        for i in 1 2; do launch "t1-$i" "$GAUSSRXD" --port 0 --threads 1 && T1+=("127.0.0.1:$LPORT") && R_PID[i]=$LPID; done
        check "one gaussrxd --threads 1 direct: no errors" wrk_run "1 gaussrxd --threads 1 direct" "http://${T1[0]}"
        start_nginx bench2t1 "${T1[0]},${T1[1]}" &&
            check "two gaussrxd --threads 1 behind nginx: no errors" wrk_run "2 gaussrxd --threads 1 behind nginx" "http://127.0.0.1:$NPORT"
        stop_nginx
    fi
fi

echo "figures: $REQUESTS + ${KILL_SENT:-?} + ${TERM_SENT:-?} requests through nginx;" \
     "${KILL_FAILED:-?} failed in the SIGKILL run, ${TERM_FAILED:-?} in the SIGTERM run;" \
     "recovered ${RECOVER_S:-?}s after the kill (${RETRIED:-?} retried);" \
     "replica back in rotation ${REJOIN_S:-?}s after it listened again" \
     "${RPS_DIRECT:+; 1 direct ${RPS_DIRECT} req/s, 3 behind nginx ${RPS_NGINX3:-?} req/s}"
echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
