# gaussrx — one flat Makefile; areas add targets in mk/*.mk.
PREFIX  ?= /usr/local
CC      ?= cc
STD     := -std=c11 -D_POSIX_C_SOURCE=200809L
WARN    := -Wall -Wextra -Wpedantic -Werror -Wshadow -Wwrite-strings -Wundef
# Instruction scheduling tuned to the CPU that builds, where the compiler
# can: the instruction set stays the target's (a binary runs wherever the
# untuned one does, and answers to the same bits); 2-4 % on the solver here
# (bench/NOTES.md). `make TUNE=` builds untuned. The compiler is asked
# once (:=), not at every command the flags expand in.
ifeq ($(origin TUNE),undefined)
TUNE    := $(shell $(CC) -mtune=native -E -x c /dev/null >/dev/null 2>&1 && echo -mtune=native)
endif
OPT     ?= -O3 -g $(TUNE)
CFLAGS  ?=
BUILD   ?= build
ALL_CFLAGS = $(STD) $(WARN) $(OPT) -fPIC -Iinclude -Ilib $(FILE_CFLAGS) $(CFLAGS) $(EXTRA_CFLAGS)
# The factor pass closes a pairwise sum's block (lib/pole.h: 6 to 21 doubles
# copied, then cleared) 24 times every 128 loads, and GCC makes those loops
# calls of memmove and memset, whose start-up costs more than the copy; kept
# loops, 256 loads take 0.977 of the time, 1,024 0.983 (friction too), 4,096
# 0.98-0.995, 262,144 and the Soyuz-like solves even (bench/NOTES.md).
# The bits are the same.
# Explicit memcpy and memset stay calls. Where the compiler has the flag.
NODIST  := $(shell $(CC) -Werror -fno-tree-loop-distribute-patterns -c -x c /dev/null -o /dev/null 2>/dev/null && echo -fno-tree-loop-distribute-patterns)
$(BUILD)/lib/factor.o: FILE_CFLAGS := $(NODIST)
LDLIBS  := -llapacke -llapack -lblas -ljansson -lm -lpthread
SERVER_LDLIBS := -lmicrohttpd

DEB_PACKAGES := build-essential pkg-config liblapacke-dev liblapack-dev libblas-dev \
  libjansson-dev libmicrohttpd-dev libcmocka-dev curl python3 python3-jsonschema wrk

LIB_SRC := $(wildcard lib/*.c)
LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/%.o)
SERVER_SRC := $(filter-out server/main.c,$(wildcard server/*.c))
SERVER_OBJ := $(SERVER_SRC:%.c=$(BUILD)/%.o)

.PHONY: all deps run test unit integration install sanitize tsan-unit clones-check bench clean
all: $(BUILD)/libgaussrx.a $(BUILD)/libgaussrx.so $(BUILD)/gaussrxd $(BUILD)/gaussrx

$(BUILD)/%.o: %.c $(wildcard include/*.h lib/*.h server/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/libgaussrx.a: $(LIB_OBJ)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/libgaussrx.so: $(LIB_OBJ)
	$(CC) -shared -Wl,-soname,libgaussrx.so.0 -o $@ $^ $(LDFLAGS) $(LDLIBS)

$(BUILD)/gaussrxd: $(BUILD)/server/main.o $(SERVER_OBJ) $(BUILD)/libgaussrx.a
	$(CC) $(OPT) $(CFLAGS) $(EXTRA_CFLAGS) -o $@ $^ $(LDFLAGS) $(SERVER_LDLIBS) $(LDLIBS)

$(BUILD)/gaussrx: $(BUILD)/cli/gaussrx.o $(BUILD)/libgaussrx.a
	$(CC) $(OPT) $(CFLAGS) $(EXTRA_CFLAGS) -o $@ $^ $(LDFLAGS) $(LDLIBS)

# Installs what is missing (as root), else prints the command to run.
deps:
	@missing=""; for p in $(DEB_PACKAGES) $(EXTRA_DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; \
	elif [ "$$(id -u)" = 0 ]; then echo "deps: installing$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "deps: missing$$missing; run: sudo apt-get install -y$$missing"; exit 1; fi

run: deps all
	./$(BUILD)/gaussrxd $(RUN_ARGS)

# --- unit tests (cmocka): one binary per tests/unit/test_*.c
UNIT_SRC := $(wildcard tests/unit/test_*.c)
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%)
UNIT_HELPERS := $(filter-out tests/unit/test_%.c,$(wildcard tests/unit/*.c))

$(BUILD)/tests/%: tests/unit/%.c $(UNIT_HELPERS) $(wildcard tests/unit/*.h) $(BUILD)/libgaussrx.a
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests/unit -o $@ $< $(UNIT_HELPERS) $(BUILD)/libgaussrx.a $(LDFLAGS) -lcmocka $(LDLIBS)

# test_log includes the daemon's log.c itself (white-box)
$(BUILD)/tests/test_log: server/log.c server/log.h server/config.h

unit: $(UNIT_BIN)
	@set -e; for t in $(UNIT_BIN); do echo "== $$t"; ./$$t; done

test: deps all unit integration schema-test schema-diff test-browser

install: all
	install -d $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/gaussrx/schemas
	install -m 644 include/gaussrx.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(BUILD)/libgaussrx.a $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(BUILD)/libgaussrx.so $(DESTDIR)$(PREFIX)/lib/libgaussrx.so.0
	ln -sf libgaussrx.so.0 $(DESTDIR)$(PREFIX)/lib/libgaussrx.so
	install -m 755 $(BUILD)/gaussrxd $(BUILD)/gaussrx $(DESTDIR)$(PREFIX)/bin/
	install -m 644 schemas/*.json $(DESTDIR)$(PREFIX)/share/gaussrx/schemas/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|0.1.0|' gaussrx.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/gaussrx.pc

# The whole suite again, built with ASan + UBSan into build-san/.
sanitize:
	$(MAKE) BUILD=build-san OPT="-O1 -g -fno-omit-frame-pointer" \
	  EXTRA_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined" \
	  LDFLAGS="-fsanitize=address,undefined" all unit integration

# The shared sweeps (options.threads) under ThreadSanitizer, into build-tsan/:
# test_threads solves on 1, 2 and 3 threads; a data race fails it.
tsan-unit:
	$(MAKE) BUILD=build-tsan OPT="-O1 -g" EXTRA_CFLAGS="-fsanitize=thread" LDFLAGS="-fsanitize=thread" \
	  build-tsan/tests/test_threads
	TSAN_OPTIONS=halt_on_error=1 ./build-tsan/tests/test_threads

# The sweeps' x86-64-v4 and baseline clones (GX_SWEEP, lib/internal.h) answer
# to the same bits: each request solved natively and under valgrind, which
# hides AVX-512 from the program (tests/clones.sh).
clones-check: all $(BUILD)/bench
	BUILD=$(BUILD) bash tests/clones.sh

# Benchmarks (never in make test): the solver table and the daemon under wrk.
$(BUILD)/bench: bench/bench.c $(BUILD)/libgaussrx.a
	$(CC) $(STD) -D_GNU_SOURCE $(WARN) -O2 -g -Iinclude -o $@ $< $(BUILD)/libgaussrx.a $(LDFLAGS) $(LDLIBS)

bench: all $(BUILD)/bench
	./$(BUILD)/bench $(BENCH_ARGS)
	@if [ -x bench/http.sh ]; then bench/http.sh $(BUILD)/gaussrxd; fi

clean:
	rm -rf build build-san build-tsan build-fuzz

-include mk/*.mk
