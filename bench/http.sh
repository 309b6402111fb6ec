#!/usr/bin/env bash
# Daemon throughput on loopback, one run: wrk against /v1/solve (the
# Soyuz-like example) and /healthz, then a batch of 10,000 Soyuz-like cases.
# Usage: bench/http.sh [path/to/gaussrxd]   (DURATION, CONNECTIONS, THREADS override;
# DAEMON_ARGS are passed on to the daemon; CASES=0 skips the batch)
set -euo pipefail
cd "$(dirname "$0")/.."
DAEMON=${1:-build/gaussrxd}
DURATION=${DURATION:-10}
CONNECTIONS=${CONNECTIONS:-64}
WRK_THREADS=${THREADS:-2}
CASES=${CASES:-10000}
command -v wrk >/dev/null || { echo "bench/http.sh: wrk is not installed (make deps)" >&2; exit 1; }
tmp=$(mktemp -d)
log=$tmp/daemon.log
# shellcheck disable=SC2086
"$DAEMON" --port 0 --log-format none --max-connections 4096 ${DAEMON_ARGS:-} 2>"$log" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$tmp"' EXIT
port=""
for _ in $(seq 100); do
  port=$(grep -o 'port=[0-9]*' "$log" | head -1 | cut -d= -f2 || true)
  [ -n "$port" ] && break
  sleep 0.05
done
[ -n "$port" ] || { echo "daemon did not start:"; cat "$log"; exit 1; }
url=http://127.0.0.1:$port
cat > "$tmp/post.lua" <<LUA
local f = io.open("examples/soyuz.json", "rb")
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"
LUA
run() {   # name, wrk args...
  local name=$1; shift
  wrk --latency -t"$WRK_THREADS" -c"$CONNECTIONS" -d"${DURATION}s" "$@" > "$tmp/$name.txt"
  local rps p50 p99 errs
  rps=$(awk '/Requests\/sec/ {print $2}' "$tmp/$name.txt")
  p50=$(awk '$1=="50%" {print $2}' "$tmp/$name.txt")
  p99=$(awk '$1=="99%" {print $2}' "$tmp/$name.txt")
  errs=$(awk '/Non-2xx|Socket errors/ {print}' "$tmp/$name.txt" | tr '\n' ' ')
  printf '%-12s %12s req/s   p50 %9s   p99 %9s   %s\n' "$name" "$rps" "$p50" "$p99" "${errs:-no errors}"
  echo "$rps" > "$tmp/$name.rps"
}
echo "gaussrxd on $url: wrk $WRK_THREADS threads, $CONNECTIONS connections, ${DURATION}s each ($(nproc) cores)"
run healthz "$url/healthz"
run solve -s "$tmp/post.lua" "$url/v1/solve"
python3 - "$tmp" <<'PY'
import sys
t = sys.argv[1]
h = float(open(t + "/healthz.rps").read()); s = float(open(t + "/solve.rps").read())
print("solve/healthz throughput ratio: %.2f" % (s / h))
PY
[ "$CASES" -gt 0 ] || exit 0
python3 - "$CASES" "$tmp/batch.json" <<'PY'
import json, sys
n, out = int(sys.argv[1]), sys.argv[2]
case = open("examples/soyuz.json").read()
with open(out, "w") as f:
    f.write('{"cases":[' + ",".join([case] * n) + "]}")
PY
size=$(stat -c %s "$tmp/batch.json")
for rep in 1 2 3; do
  curl -s -o "$tmp/batch.out" -w '%{http_code} %{time_total}\n' -H 'Content-Type: application/json' \
    --data-binary @"$tmp/batch.json" "$url/v1/solve/batch" > "$tmp/batch.$rep"
done
python3 - "$tmp" "$CASES" "$size" <<'PY'
import sys, json
t, n, size = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
times = sorted(float(open("%s/batch.%d" % (t, r)).read().split()[1]) for r in (1, 2, 3))
codes = {open("%s/batch.%d" % (t, r)).read().split()[0] for r in (1, 2, 3)}
res = json.load(open(t + "/batch.out"))["results"]
ok = sum(1 for r in res if r["status"] == "ok")
print("batch of %d Soyuz-like cases (%.1f MB): median %.3f s end to end = %.0f cases/s (HTTP %s, %d ok)"
      % (n, size / 1e6, times[1], n / times[1], ",".join(sorted(codes)), ok))
PY
