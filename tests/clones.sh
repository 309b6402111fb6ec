#!/usr/bin/env bash
# The sweeps are compiled twice where GCC can (GX_SWEEP, lib/internal.h): for
# x86-64-v4 and for the baseline, the loader picking one for the CPU. Both must
# answer to the same bits. valgrind hides AVX-512 from the program it runs, so
# there the baseline clones run: each request is solved natively and under
# valgrind, and the responses compared byte for byte.
#
#   make clones-check    (BUILD=build bash tests/clones.sh; GAUSSRX_SHARED: the fixtures' ../shared)
#
# Requests: the shared fixtures, examples/, and the bench's ring of 300 and
# 3,000 loads (several chunks; the second takes a refinement step), without
# and with friction.
#
# The factor's lanes (lib/factor.c) run on AVX-512 alone and take the sums in
# another order, so under valgrind they would not run and the bits would
# differ by rounding: both runs here go without them (GAUSSRX_NO_LANES), and
# compare the clones of the rest.
set -uo pipefail
export GAUSSRX_NO_LANES=1
TOP=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-build}
CLI=$TOP/$BUILD/gaussrx
BENCH=$TOP/$BUILD/bench
SHARED=${GAUSSRX_SHARED:-$TOP/../shared}
pass=0 fail=0

if ! command -v valgrind >/dev/null; then
  echo "clones: valgrind is not installed (make deps)"; echo "0 passed, 1 failed"; exit 1
fi
for f in "$CLI" "$BENCH"; do
  [ -x "$f" ] || { echo "clones: $f is not built"; echo "0 passed, 1 failed"; exit 1; }
done
if [ "$(nm "$CLI" | grep -c 'arch_x86_64_v4')" = 0 ]; then   # (not grep -q: nm's SIGPIPE would fail the pipe)
  echo "clones: $CLI has no x86-64-v4 clones (not GCC on x86-64 glibc, or -DGX_NO_CLONES): nothing to compare"
  echo "0 passed, 0 failed"; exit 0
fi
if ! grep -qw avx512f /proc/cpuinfo; then
  echo "clones: this CPU has no AVX-512, so the baseline clones run natively too: the comparison proves nothing here"
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
reqs=()
if ! ls "$SHARED"/fixtures/*.request.json >/dev/null 2>&1; then
  echo "FAIL no fixtures under $SHARED/fixtures (GAUSSRX_SHARED)"; fail=$((fail + 1))
fi
for f in "$SHARED"/fixtures/*.request.json "$TOP"/examples/*.json; do [ -f "$f" ] && reqs+=("$f"); done
# a request that could not be made is a failure, not a case left out (both
# runs would answer its missing file alike)
for L in 300 3000; do
  if "$BENCH" --emit "$L" "$tmp/ring-$L.json" >/dev/null; then reqs+=("$tmp/ring-$L.json")
  else echo "FAIL bench --emit $L"; fail=$((fail + 1)); continue; fi
  python3 - "$tmp/ring-$L.json" "$tmp/ring-$L-friction.json" <<'EOF' && reqs+=("$tmp/ring-$L-friction.json") || { echo "FAIL the $L-load ring with friction"; fail=$((fail + 1)); }
import json, sys
d = json.load(open(sys.argv[1]))
# Coulomb friction in every joint that has free directions, five iterations
for ld in d["loads"]:
    if ld["joint"]["type"] != "fixed":
        ld["joint"]["friction"] = {"coefficient": 0.1, "radius": 0.2}
d.setdefault("options", {})["friction"] = {"method": "fixed_point", "max_iterations": 5}
json.dump(d, open(sys.argv[2], "w"))
EOF
done

for f in "${reqs[@]}"; do
  name=$(basename "$f")
  "$CLI" solve "$f" > "$tmp/native" 2>&1
  valgrind -q --error-exitcode=99 "$CLI" solve "$f" > "$tmp/baseline" 2>"$tmp/vg"
  rc=$?
  if [ $rc -eq 99 ]; then
    echo "FAIL $name: valgrind reported errors"; sed 's/^/  /' "$tmp/vg" | head -20; fail=$((fail + 1))
  elif cmp -s "$tmp/native" "$tmp/baseline"; then
    pass=$((pass + 1))
  else
    echo "FAIL $name: the x86-64-v4 and baseline clones answer differently"
    diff <(tr ',' '\n' < "$tmp/native") <(tr ',' '\n' < "$tmp/baseline") | head -10 | sed 's/^/  /'
    fail=$((fail + 1))
  fi
done
# The lanes themselves, where they run (AVX-512): the rings' answers with
# them agree with the answers without to rounding (tests/lanes_agree.py: the
# solvers' agreement of the contract, 1e-12 of each vector's norm or 1e-16
# times the condition estimate; the same structure, iterations and states)
# and are not the same bytes (so the lanes did run: they sum in another order).
if grep -qw avx512f /proc/cpuinfo; then
  for f in "${reqs[@]}"; do
    case $(basename "$f") in ring-*) ;; *) continue ;; esac
    name="lanes $(basename "$f")"
    GAUSSRX_NO_LANES=1 "$CLI" solve "$f" > "$tmp/without" 2>&1
    env -u GAUSSRX_NO_LANES "$CLI" solve "$f" > "$tmp/with" 2>&1
    if why=$(python3 "$TOP/tests/lanes_agree.py" "$tmp/without" "$tmp/with" 2>&1); then pass=$((pass + 1))
    else echo "FAIL $name: $why"; fail=$((fail + 1)); fi
  done
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
