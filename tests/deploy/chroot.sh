#!/usr/bin/env bash
# make deploy-chroot-test: docker/Dockerfile's build and runtime stages, each
# in its own fresh Debian bookworm (debootstrap --variant=minbase) root: the
# closest thing to `docker build` without a Docker engine. Every instruction
# of the two stages runs as docker build would (apt-get lines, WORKDIR, COPY
# from the clone with .dockerignore applied, COPY --from=build); then the
# daemon runs in the runtime root as the image's USER with the image's ENV,
# the HEALTHCHECK passes there and it solves a request.
#
# Root only; slow (debootstrap, then `make deps` downloads the build
# packages: several minutes), so not part of CI's deploy-test.
# Environment: DEPLOY_CHROOT_BASE=DIR (a minbase root to copy; created by
# debootstrap the first time, reused after), DEPLOY_PYTHON, KEEP_OUT=1.
# Last line: "N passed, N failed"; exit 1 on a failure.
set -u

TESTDIR=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$TESTDIR/../.." && pwd)
cd "$ROOT" || exit 2
DOCKERFILE=docker/Dockerfile
PY=${DEPLOY_PYTHON:-python3}
PY=$("$PY" -c 'import sys; print(sys.executable)') || { echo "no python3" >&2; exit 2; }
TOOL=("$PY" "$TESTDIR/deploytool.py")

[ "$(id -u)" = 0 ] || { echo "deploy-chroot-test: chroot needs root" >&2; exit 2; }
if ! command -v debootstrap > /dev/null; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap ||
        { echo "deploy-chroot-test: cannot install debootstrap" >&2; exit 2; }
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

C=$(mktemp -d "${TMPDIR:-/var/tmp}/gaussrx-chroot.XXXXXX")
DPID=
MOUNTS=()
cleanup() {
    local m
    if [ -n "$DPID" ]; then
        kill -TERM "$DPID" 2> /dev/null
        sleep 0.5
        kill -KILL "$DPID" 2> /dev/null
    fi
    for m in "${MOUNTS[@]}"; do umount "$m" 2> /dev/null || umount -l "$m" 2> /dev/null; done
    if [ "${KEEP_OUT:-0}" = 1 ] || [ "$FAILED" -gt 0 ]; then
        echo "roots and logs kept in $C"
    else
        rm -rf --one-file-system "$C"
    fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---------------------------------------------------------------- roots
section "fresh bookworm roots in $C"
BASE=${DEPLOY_CHROOT_BASE:-$C/base}
if [ ! -x "$BASE/bin/sh" ]; then
    echo "       debootstrap --variant=minbase bookworm $BASE (log: $C/debootstrap.log)"
    if ! debootstrap --variant=minbase bookworm "$BASE" > "$C/debootstrap.log" 2>&1; then
        tail -n 20 "$C/debootstrap.log"; fail "debootstrap"; echo "$PASSED passed, $FAILED failed"; exit 1
    fi
fi
for r in build runtime; do
    cp -a "$BASE" "$C/$r" && mount -t proc proc "$C/$r/proc" && MOUNTS+=("$C/$r/proc")
done
check "two copies of a minbase bookworm, /proc mounted" [ "${#MOUNTS[@]}" = 2 ]
TOP=$(git rev-parse --show-toplevel 2> /dev/null || echo "$ROOT")
context() { git clone -q --no-hardlinks "$TOP" "$C/context" && "${TOOL[@]}" dockerignore "$C/context" .dockerignore; }
check "git clone of the repository (HEAD $(git -C "$TOP" rev-parse --short HEAD)), .dockerignore applied" context

# ---------------------------------------------------------------- stages
section "stage build, in the build root"
T0=$(date +%s)
check "every instruction of the build stage succeeds" \
    "${TOOL[@]}" replay "$DOCKERFILE" "$C/context" --stage build --chroot "$C/build" --log "$C/build.log"
echo "       took $(($(date +%s) - T0)) s"
section "stage runtime, in the runtime root"
check "every instruction of the runtime stage succeeds" \
    "${TOOL[@]}" replay "$DOCKERFILE" "$C/context" --stage runtime --chroot "$C/runtime" \
    --from-root "$C/build" --log "$C/runtime.log"
no_toolchain() { local f; for f in cc gcc make; do [ -e "$C/runtime/usr/bin/$f" ] && { echo "       $f present"; return 1; }; done; return 0; }
check "the runtime root has no compiler and no make" no_toolchain
ldd_ok() {
    chroot "$C/runtime" ldd /usr/local/bin/gaussrxd > "$C/ldd.txt" 2>&1 && ! grep -q 'not found' "$C/ldd.txt" ||
        { sed 's/^/       /' "$C/ldd.txt"; return 1; }
}
check "every library of /usr/local/bin/gaussrxd resolves in the runtime root" ldd_ok
echo "       runtime root: $(du -sh --exclude=proc "$C/runtime" 2> /dev/null | cut -f1) (minbase $(du -sh --exclude=proc "$BASE" | cut -f1))"

# ---------------------------------------------------------------- run it
section "the runtime root as the image would run"
USR=$("${TOOL[@]}" stage-get "$DOCKERFILE" runtime USER)
ENTRY=$("${TOOL[@]}" stage-get "$DOCKERFILE" runtime ENTRYPOINT)
mapfile -t RENV < <("${TOOL[@]}" stage-env "$DOCKERFILE" runtime)
PORT=$("${TOOL[@]}" free-port)
echo "       USER $USR, ENTRYPOINT $ENTRY, ENV ${RENV[*]} (GAUSSRX_LISTEN=127.0.0.1 GAUSSRX_PORT=$PORT here)"
in_image() {    # in_image COMMAND...: in the runtime root, as USER, with the image's ENV
    exec chroot --userspec="$USR" "$C/runtime" /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
        "${RENV[@]}" GAUSSRX_LISTEN=127.0.0.1 GAUSSRX_PORT="$PORT" "$@"
}
# shellcheck disable=SC2086  # ENTRYPOINT is words
(in_image $ENTRY) 2> "$C/gaussrxd.log" &
DPID=$!
for i in $(seq 1 100); do grep -q '"event":"listening"' "$C/gaussrxd.log" && break; sleep 0.05; done
check "gaussrxd starts in the runtime root as $USR" grep -q '"event":"listening"' "$C/gaussrxd.log"
HC=$("${TOOL[@]}" healthcheck "$DOCKERFILE")
sh_in_image() { (in_image /bin/sh -c "$1"); }
check "the HEALTHCHECK command passes there: $HC" sh_in_image "$HC"
solve_ok() {
    local body
    body=$(curl -s --max-time 30 -H 'Content-Type: application/json' --data-binary @examples/soyuz.json \
        "http://127.0.0.1:$PORT/v1/solve")
    case $body in '{"status":"ok"'*) return 0 ;; esac
    echo "       $(echo "$body" | head -c 300)"; return 1
}
check "it solves examples/soyuz.json" solve_ok
kill -TERM "$DPID"
wait "$DPID"
RC=$?
DPID=
check "SIGTERM: it stops with status 0" [ "$RC" = 0 ]

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
