#!/usr/bin/env bash
# The workbench page (GET /) in a real browser: starts gaussrxd on a free port,
# drives Debian's chromium with playwright-core (workbench.test.mjs), stops the
# daemon whatever happens. Screenshots go to tests/out/browser/.
#   BUILD=build        where gaussrxd is
#   CHROMIUM=/usr/bin/chromium
#   GAUSSRXD_WRAP      runs the daemon under a tool, e.g. "valgrind -q"
#   GAUSSRX_SHARED     shared/ with fixtures/ (default: beside the repository,
#                      as for the integration tests); each fixture is pasted,
#                      solved and checked too
# Prints "N passed, N failed" last; exits 1 on a failure, 2 when it cannot run.
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
cd "$ROOT" || exit 2
BUILD=${BUILD:-build}
case $BUILD in /*) BIN=$BUILD ;; *) BIN=$ROOT/$BUILD ;; esac
GAUSSRXD=$BIN/gaussrxd
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
OUT=$ROOT/tests/out/browser

cannot() { echo "tests/browser: $*" >&2; echo "0 passed, 1 failed"; exit 2; }
[ -x "$GAUSSRXD" ] || cannot "missing $GAUSSRXD: build first (make all)"
[ -x "$CHROMIUM" ] || cannot "missing $CHROMIUM (make deps installs Debian's chromium)"
command -v node > /dev/null || cannot "node is needed (make deps)"
[ -d "$HERE/node_modules/playwright-core" ] || cannot "playwright-core is not installed: cd tests/browser && npm ci"

TOP=$(git rev-parse --show-toplevel 2> /dev/null || echo "$ROOT")
SHARED=${GAUSSRX_SHARED:-$TOP/../shared}
FIXTURES=
ls "$SHARED"/fixtures/*.request.json > /dev/null 2>&1 && FIXTURES=$(cd "$SHARED/fixtures" && pwd)
[ -n "$FIXTURES" ] || echo "tests/browser: no fixtures in $SHARED/fixtures: the examples only" >&2

mkdir -p "$OUT"
rm -f "$OUT"/*.png "$OUT"/fixtures/*.png
WORK=$(mktemp -d "${TMPDIR:-/tmp}/gaussrx-browser.XXXXXX")
DPID=
cleanup() {
    if [ -n "$DPID" ]; then
        kill "$DPID" 2> /dev/null
        wait "$DPID" 2> /dev/null
    fi
    rm -rf "$WORK"       # chromium's profile was made in here too
}
trap cleanup EXIT
trap 'exit 130' INT TERM

${GAUSSRXD_WRAP:-} "$GAUSSRXD" --port 0 --log-format json 2> "$OUT/daemon.log" &
DPID=$!
PORT=
for _ in $(seq 200); do
    # port=N (text log) or "port":N (json log)
    PORT=$(grep -oE '(port=|"port":)[0-9]+' "$OUT/daemon.log" 2> /dev/null | head -n 1 | grep -oE '[0-9]+$')
    [ -n "$PORT" ] && break
    kill -0 "$DPID" 2> /dev/null || break
    sleep 0.05
done
[ -n "$PORT" ] || { cat "$OUT/daemon.log" >&2; cannot "gaussrxd did not start"; }

# TMPDIR: playwright makes chromium's fresh user-data dir under it.
TMPDIR=$WORK node "$HERE/workbench.test.mjs" \
    --base "http://127.0.0.1:$PORT" --chromium "$CHROMIUM" --out "$OUT" --root "$ROOT" \
    ${FIXTURES:+--fixtures "$FIXTURES"}
rc=$?
if ! kill -0 "$DPID" 2> /dev/null; then
    echo "tests/browser: gaussrxd died during the test (log: $OUT/daemon.log)" >&2
    [ $rc -eq 0 ] && rc=1
fi
exit $rc
