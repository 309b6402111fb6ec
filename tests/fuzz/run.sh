#!/usr/bin/env bash
# make fuzz: for each harness named, replay tests/fuzz/regressions/HARNESS/,
# then fuzz for FUZZ_SECONDS from the seed corpus and the corpus kept in
# FUZZ_DIR/corpus/HARNESS/. Last line "N passed, N failed" (one per replay and
# one per fuzzing run); exit status 1 on any failure.
#
#   FUZZ_DIR=build-fuzz FUZZ_SECONDS=60 bash tests/fuzz/run.sh solve routes
set -u
FUZZ_DIR=${FUZZ_DIR:-build-fuzz}
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
FUZZ_MAX_LEN=${FUZZ_MAX_LEN:-65536}
FUZZ_ARGS=${FUZZ_ARGS:-}
passed=0
failed=0
summary=()
# libFuzzer reports leaks and UBSan stops at the first report.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

for h in "$@"; do
    bin=$FUZZ_DIR/fuzz_$h
    reg=tests/fuzz/regressions/$h
    seeds=tests/fuzz/corpus/$h
    work=$FUZZ_DIR/corpus/$h
    art=$FUZZ_DIR/artifacts/$h
    mkdir -p "$work" "$art"
    echo "== $h: replay $reg"
    mapfile -t regs < <(find "$reg" -type f ! -name '.*' | sort)
    if [ "${#regs[@]}" -gt 0 ] && ! "$bin" -runs=1 "${regs[@]}" > "$FUZZ_DIR/$h.replay.log" 2>&1; then
        failed=$((failed + 1)); echo "  FAIL $h: a regression input fails (log: $FUZZ_DIR/$h.replay.log)"
        grep -E "^(==[0-9]+==ERROR|SUMMARY|fuzz oracle|Running:)" "$FUZZ_DIR/$h.replay.log" | tail -n 6 | sed 's/^/       /'
    else
        passed=$((passed + 1)); echo "  ok   $h: ${#regs[@]} regression inputs"
    fi
    echo "== $h: fuzz ${FUZZ_SECONDS} s"
    log=$FUZZ_DIR/$h.fuzz.log
    stamp=$FUZZ_DIR/$h.start
    touch "$stamp"
    # shellcheck disable=SC2086
    "$bin" -max_total_time="$FUZZ_SECONDS" -timeout=20 -rss_limit_mb=2560 -max_len="$FUZZ_MAX_LEN" \
        -dict=tests/fuzz/json.dict -artifact_prefix="$art/" -print_final_stats=1 $FUZZ_ARGS \
        "$work" "$seeds" "$reg" > "$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
    cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*' "$log" | tail -n 1)
    found=$(find "$art" -type f -newer "$stamp" | wc -l)
    line="$h: ${execs:-?} executions (${speed:-?}/s) in ${FUZZ_SECONDS} s, $cov, $found new artifacts in $art"
    summary+=("$line")
    if [ "$rc" -ne 0 ]; then
        failed=$((failed + 1)); echo "  FAIL $line (exit $rc; log: $log)"
        grep -E "^(==[0-9]+==ERROR|SUMMARY|fuzz oracle|Test unit written)" "$log" | tail -n 6 | sed 's/^/       /'
    else
        passed=$((passed + 1)); echo "  ok   $line"
    fi
done
echo "fuzzing figures:"
printf '  %s\n' "${summary[@]}"
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
