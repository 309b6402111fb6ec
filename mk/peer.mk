# --- cross-check against Simbody (tests/peer/, issue 8)
#
#   make test-peer            gaussrx vs the Simbody peer: examples, frictionless
#                             fixtures and $(PEER_CASES) generated systems
#   make test-peer-self       the peer itself vs the fixture answers and vs the
#                             plain-Python KKT route (no gaussrx needed)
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

.PHONY: test-peer test-peer-self peer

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
