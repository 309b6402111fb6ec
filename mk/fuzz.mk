# --- reliability and security (issue 6): fuzzing, hostile input, leaks, soak
#
#   make fuzz          the libFuzzer harnesses of tests/fuzz/ built with clang,
#                      ASan and UBSan into build-fuzz/; the regression inputs are
#                      replayed, then each harness runs FUZZ_SECONDS (60) from the
#                      seed corpus (tests/fuzz/corpus/) and what it has found
#                      before (build-fuzz/corpus/). A crash is saved under
#                      build-fuzz/artifacts/HARNESS/; keep it in
#                      tests/fuzz/regressions/HARNESS/.
#   make fuzz-replay   the same harnesses without libFuzzer ($(CC), $(BUILD)): the
#                      regression inputs and the seed corpus once each. A normal
#                      test; `make fuzz-replay-san` does it under ASan+UBSan.
#   make fuzz-seeds    rewrite tests/fuzz/corpus/ from examples/*.json, the
#                      fixtures and tests/hostile/catalogue.py
#   make hostile       tests/hostile/: hostile input, slow clients, 2,000 idle
#                      connections, concurrency, SIGTERM/SIGKILL; then fuzz-replay
#   make leak-check    the integration suite and the hostile-input suite with
#                      gaussrxd under valgrind memcheck (no leak, no error), then
#                      fuzz-replay-san and hostile-san (ASan + LeakSanitizer)
#   make hostile-san   t_input and t_concurrency against build-san/gaussrxd
#   make hostile-tsan  t_concurrency and t_signals against a ThreadSanitizer daemon
#   make soak          wrk on loopback, SOAK_SECONDS (60) at SOAK_CONNECTIONS (256),
#                      valid and invalid requests mixed; no failed valid request,
#                      no 5xx, VmRSS at the end within 10 % of that at 10 s
#
# Every script ends with "N passed, N failed" and exits non-zero on a failure.

EXTRA_DEB_PACKAGES += clang libclang-rt-14-dev valgrind wrk python3

FUZZ_CC      ?= clang
FUZZ_DIR     ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_MAX_LEN ?= 65536
FUZZ_ARGS    ?=
FUZZ_HARNESSES := solve routes
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=undefined
FUZZ_CFLAGS  := $(STD) -O1 -g -fno-omit-frame-pointer -Wall -Wextra -Iinclude -Ilib -Iserver $(FUZZ_SAN)
FUZZ_LIB_OBJ := $(LIB_SRC:%.c=$(FUZZ_DIR)/obj/%.o)
# The server objects without main.c and http.c (no sockets, no MHD).
FUZZ_SERVER_NAMES := routes batch metrics log
FUZZ_SRV_OBJ := $(FUZZ_SERVER_NAMES:%=$(FUZZ_DIR)/obj/server/%.o) $(FUZZ_DIR)/obj/gen/embed.o
FUZZ_BINS    := $(FUZZ_HARNESSES:%=$(FUZZ_DIR)/fuzz_%)
FUZZ_HDRS    := $(wildcard include/*.h lib/*.h server/*.h) tests/fuzz/check.h

# The shared fixtures: ../shared beside the repository (as CI lays it out).
FUZZ_SHARED  ?= $(firstword $(GAUSSRX_SHARED) $(wildcard ../shared))

.PHONY: fuzz fuzz-build fuzz-replay fuzz-replay-san fuzz-seeds hostile hostile-san hostile-tsan leak-check soak

$(FUZZ_DIR)/obj/%.o: %.c $(FUZZ_HDRS)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

# The embedded schemas: the generated source of the normal build.
$(FUZZ_DIR)/obj/gen/embed.o: $(BUILD)/gen/embed.c server/embed.h
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -c $< -o $@

$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_HDRS) $(FUZZ_LIB_OBJ) $(FUZZ_SRV_OBJ)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer -o $@ $< $(FUZZ_LIB_OBJ) $(FUZZ_SRV_OBJ) $(LDLIBS)

# Kept: they are intermediate files of the pattern rules.
.SECONDARY: $(FUZZ_LIB_OBJ) $(FUZZ_SRV_OBJ)

fuzz-build: $(FUZZ_BINS)

fuzz: $(FUZZ_BINS)
	FUZZ_DIR=$(FUZZ_DIR) FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_MAX_LEN=$(FUZZ_MAX_LEN) \
	  FUZZ_ARGS="$(FUZZ_ARGS)" bash tests/fuzz/run.sh $(FUZZ_HARNESSES)

# --- the harnesses as plain programs (tests/fuzz/replay.c for main)
FUZZ_REPLAY_DIR = $(BUILD)/fuzz-replay
FUZZ_REPLAY_OBJ = $(FUZZ_SERVER_NAMES:%=$(BUILD)/server/%.o) $(BUILD)/gen/embed.o $(BUILD)/libgaussrx.a

$(FUZZ_REPLAY_DIR)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/replay.c $(FUZZ_HDRS) $(FUZZ_REPLAY_OBJ)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Iserver -o $@ $< tests/fuzz/replay.c $(FUZZ_REPLAY_OBJ) $(LDFLAGS) $(LDLIBS)

fuzz-replay: $(FUZZ_HARNESSES:%=$(FUZZ_REPLAY_DIR)/fuzz_%)
	@rc=0; for h in $(FUZZ_HARNESSES); do \
	  echo "== replay tests/fuzz/regressions/$$h and tests/fuzz/corpus/$$h"; \
	  $(FUZZ_REPLAY_DIR)/fuzz_$$h tests/fuzz/regressions/$$h tests/fuzz/corpus/$$h || rc=1; \
	done; exit $$rc

# As `make sanitize` builds: ASan (LeakSanitizer included) and UBSan, build-san/.
SAN_MAKE = $(MAKE) --no-print-directory BUILD=build-san OPT="-O1 -g -fno-omit-frame-pointer" \
  EXTRA_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined" \
  LDFLAGS="-fsanitize=address,undefined"

fuzz-replay-san:
	$(SAN_MAKE) fuzz-replay

# The hostile-input and concurrency tests against the ASan+UBSan daemon: a
# memory error aborts it, a leak makes its exit status non-zero at SIGTERM.
hostile-san:
	$(SAN_MAKE) build-san/gaussrxd
	BUILD=build-san python3 tests/hostile/run.py t_input t_concurrency

fuzz-seeds:
	python3 tests/fuzz/seeds.py --out tests/fuzz/corpus --examples examples \
	  $(if $(FUZZ_SHARED),--fixtures $(FUZZ_SHARED)/fixtures)

# --- integration tests of hostile input, load and faults (tests/hostile/)
HOSTILE_TESTS ?= t_input t_slow t_concurrency t_signals

# Each part runs whatever the one before said; the status is their worst.
hostile: $(BUILD)/gaussrxd
	@rc=0; BUILD=$(BUILD) python3 tests/hostile/run.py $(HOSTILE_TESTS) || rc=1; \
	$(MAKE) --no-print-directory fuzz-replay || rc=1; exit $$rc

# valgrind memcheck on the daemon of every integration test: any leak (definite,
# indirect or possible) or error is exit status 99, which the tests' "exits 0"
# checks see. The hostile-input suite runs under it too, without its 10 MB and
# 100,000-deep bodies (HOSTILE_QUICK), which memcheck makes slow.
# --fair-sched=yes: valgrind runs one thread at a time, and its default lock
# lets a busy solver thread starve the others for seconds (a SIGTERM or a
# /metrics request then waits until the batch is solved).
LEAK_VALGRIND ?= valgrind -q --fair-sched=yes --leak-check=full --show-leak-kinds=definite,indirect,possible \
  --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=99 \
  --suppressions=tests/hostile/valgrind.supp

# The concurrency and signal tests against a ThreadSanitizer daemon (in
# build-fuzz/tsan/): a data race is TSan's exit status 66 at SIGTERM.
TSAN_MAKE = $(MAKE) --no-print-directory BUILD=$(FUZZ_DIR)/tsan OPT="-O1 -g" \
  EXTRA_CFLAGS="-fsanitize=thread -Wno-error" LDFLAGS="-fsanitize=thread"

hostile-tsan:
	$(TSAN_MAKE) $(FUZZ_DIR)/tsan/gaussrxd
	BUILD=$(FUZZ_DIR)/tsan python3 tests/hostile/run.py t_concurrency t_signals

# (GAUSSRX_NO_LANES: valgrind hides AVX-512, so the daemon under it factors
# without the lanes, and the suite compares its answers with the CLI's, run
# natively: both go without them, to the same bits)
leak-check: $(BUILD)/gaussrxd $(BUILD)/gaussrx
	@rc=0; echo "== integration suite, gaussrxd under valgrind"; \
	GAUSSRX_NO_LANES=1 BUILD=$(BUILD) GAUSSRXD_WRAP="$(LEAK_VALGRIND)" bash tests/integration/run.sh || rc=1; \
	echo "== t_input, gaussrxd under valgrind"; \
	BUILD=$(BUILD) GAUSSRXD_WRAP="$(LEAK_VALGRIND)" HOSTILE_QUICK=1 python3 tests/hostile/run.py t_input || rc=1; \
	$(MAKE) --no-print-directory fuzz-replay-san || rc=1; \
	$(MAKE) --no-print-directory hostile-san || rc=1; exit $$rc

SOAK_SECONDS     ?= 60
SOAK_CONNECTIONS ?= 256
soak: $(BUILD)/gaussrxd
	BUILD=$(BUILD) SOAK_SECONDS=$(SOAK_SECONDS) SOAK_CONNECTIONS=$(SOAK_CONNECTIONS) \
	  python3 tests/hostile/soak.py
