# --- cross-check against Simbody (tests/peer/, issue 8)
#
#   make test-peer            gaussrx vs the Simbody peer: examples, frictionless
#                             fixtures and $(PEER_CASES) generated systems
#   make test-peer-self       the peer itself vs the fixture answers and vs the
#                             plain-Python KKT route (no gaussrx needed)
#   make time-peer            Simbody's time per solve (simbody_peer --time K) on
#                             the Soyuz-like example and on bench's generated
#                             $(PEER_TIME_LOADS)-load systems (bench --emit), K as
#                             make bench uses it; make bench itself calls
#                             --time whenever $(PEER_BIN) exists
#
# Debian's Simbody crashes in realizeTopology when the program is built with
# -DNDEBUG: the peer is built without it, whatever CFLAGS say.

EXTRA_DEB_PACKAGES += libsimbody-dev g++

PEER_DIR      := $(BUILD)/peer
PEER_BIN      := $(PEER_DIR)/simbody_peer
PEER_CXX      ?= g++
PEER_CXXFLAGS ?= -O2 -g -Wall -Wextra
PEER_SIMBODY_CFLAGS = $(patsubst -I%,-isystem %,$(filter-out -std=%,$(shell pkg-config --cflags simbody 2>/dev/null || echo -I/usr/include/simbody)))
PEER_SIMBODY_LIBS   = $(shell pkg-config --libs simbody 2>/dev/null || echo -lSimTKsimbody -lSimTKmath -lSimTKcommon -llapack -lblas -lpthread)
PEER_SEED     ?= 2024
PEER_CASES    ?= 240
PEER_TOL      ?= 1e-9
# the convention fixtures: tests/fixtures if the repository holds them, else the shared copy
PEER_FIXTURE_DIR ?= $(firstword $(wildcard tests/fixtures $(CURDIR)/../shared/fixtures))
PEER_FIXTURES  = $(if $(PEER_FIXTURE_DIR),$(wildcard $(PEER_FIXTURE_DIR)/*.request.json))
PEER_EXAMPLES  = $(wildcard examples/*.json)
PEER_CASE_DIR := $(PEER_DIR)/cases
PEER_CASE_STAMP := $(PEER_CASE_DIR)/index.json

PEER_TIME_LOADS ?= 1 4 16 64 256 1024 4096
PEER_TIME_SOYUZ ?= examples/soyuz.json
.PHONY: test-peer test-peer-self time-peer peer

peer: $(PEER_BIN)

$(PEER_BIN): tests/peer/simbody_peer.cpp mk/peer.mk
	@mkdir -p $(dir $@)
	$(PEER_CXX) -std=c++14 $(PEER_CXXFLAGS) -UNDEBUG $(PEER_SIMBODY_CFLAGS) -o $@ $< $(PEER_SIMBODY_LIBS) -ljansson

$(PEER_CASE_STAMP): tests/peer/gen_cases.py mk/peer.mk
	rm -rf $(PEER_CASE_DIR)
	python3 tests/peer/gen_cases.py --seed $(PEER_SEED) --count $(PEER_CASES) --out $(PEER_CASE_DIR)

# Friction cases among the fixtures are reported as skipped (no Simbody
# counterpart); everything else must agree to $(PEER_TOL) relative.
test-peer: $(BUILD)/gaussrx $(PEER_BIN) $(PEER_CASE_STAMP)
	python3 tests/peer/compare.py --peer $(PEER_BIN) --gaussrx $(BUILD)/gaussrx --tol $(PEER_TOL) \
	  $(PEER_EXAMPLES) $(PEER_FIXTURES) $(PEER_CASE_DIR)

test-peer-self: $(PEER_BIN) $(PEER_CASE_STAMP)
	$(if $(PEER_FIXTURES),python3 tests/peer/compare.py --peer $(PEER_BIN) --reference expected --tol 1e-12 $(PEER_FIXTURES))
	python3 tests/peer/compare.py --peer $(PEER_BIN) --reference kkt --tol 1e-11 $(PEER_CASE_DIR)

# One JSON line per system; K as bench/bench.c's time_simbody chooses it.
time-peer: $(PEER_BIN) $(BUILD)/bench
	$(PEER_BIN) --time 22000 $(PEER_TIME_SOYUZ)
	@set -e; for L in $(PEER_TIME_LOADS); do \
	  f=$(PEER_DIR)/time-$$L.json; $(BUILD)/bench --emit $$L $$f; \
	  if [ $$L -ge 1024 ]; then k=22; elif [ $$L -ge 64 ]; then k=220; else k=22000; fi; \
	  echo "$(PEER_BIN) --time $$k $$f"; $(PEER_BIN) --time $$k $$f; rm -f $$f; \
	done
