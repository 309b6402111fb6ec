#!/usr/bin/env bash
# Integration tests of gaussrxd and gaussrx, end to end over HTTP with curl.
#
#   make integration                  (BUILD=build-san under make sanitize)
#   BUILD=build bash tests/integration/run.sh [t_50_batch.sh ...]   (some only)
#
# Each t_*.sh is sourced in name order and runs its checks; the last line says
# "N passed, N failed" and the exit status is 1 if anything failed.
# Environment: BUILD (default build), GAUSSRXD_WRAP (a command to run the daemon
# under, e.g. valgrind), GAUSSRX_SHARED (default: ../shared beside the repo),
# KEEP_OUT=1 (keep the scratch directory with the daemons' logs).
set -u

TESTDIR=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$TESTDIR/../.." && pwd)
cd "$ROOT" || exit 2

BUILD=${BUILD:-build}
case $BUILD in /*) BIN=$BUILD ;; *) BIN=$ROOT/$BUILD ;; esac
GAUSSRXD=$BIN/gaussrxd
GAUSSRX=$BIN/gaussrx
GAUSSRXD_WRAP=${GAUSSRXD_WRAP:-}
# CI runs from a clone with shared/ beside the repository root.
TOP=$(git rev-parse --show-toplevel 2> /dev/null || echo "$ROOT")
SHARED=${GAUSSRX_SHARED:-$TOP/../shared}
FIXTURES=$SHARED/fixtures
VERSION=$(sed -n 's/^#define GX_VERSION "\(.*\)"/\1/p' include/gaussrx.h)

for f in "$GAUSSRXD" "$GAUSSRX"; do
    [ -x "$f" ] || { echo "missing $f: build first (make all)" >&2; exit 2; }
done
ls "$FIXTURES"/*.request.json > /dev/null 2>&1 || { echo "no fixtures in $FIXTURES" >&2; exit 2; }
command -v curl > /dev/null || { echo "curl is needed (make deps)" >&2; exit 2; }

OUT=$(mktemp -d "${TMPDIR:-/tmp}/gaussrx-integration.XXXXXX")
DPID=
cleanup() {
    [ -n "$DPID" ] && kill -KILL "$DPID" 2> /dev/null
    if [ "${KEEP_OUT:-0}" = 1 ] || [ "$FAILED" -gt 0 ]; then
        echo "logs and bodies kept in $OUT"
    else
        rm -rf "$OUT"
    fi
}
trap cleanup EXIT

# shellcheck source=tests/integration/lib.sh
. "$TESTDIR/lib.sh"

if [ $# -gt 0 ]; then TESTS=("$@"); else TESTS=("$TESTDIR"/t_*.sh); fi
for t in "${TESTS[@]}"; do
    case $t in */*) ;; *) t=$TESTDIR/$t ;; esac
    # shellcheck disable=SC1090
    . "$t"
done

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
