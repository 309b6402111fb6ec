# --- docker/ and its test on this machine (tests/deploy/, issue 7)
#
#   make deploy-test     without a Docker engine: replays docker/Dockerfile's
#                        build stage on a fresh clone and checks the runtime
#                        stage against what it installed; runs three gaussrxd
#                        behind nginx with docker/nginx.conf, kills one in the
#                        middle of a run (no request may fail) and brings it
#                        back; measures wrk throughput (1 direct, 3 behind
#                        nginx). DEPLOY_BENCH_SECONDS=0 skips wrk; see
#                        tests/deploy/run.sh for the other DEPLOY_* knobs.

EXTRA_DEB_PACKAGES += nginx

# What the deploy test itself runs (installed by `make deps` too).
DEPLOY_DEB_PACKAGES := nginx wrk curl git python3 python3-yaml binutils util-linux
DEPLOY_BENCH_SECONDS ?= 10

.PHONY: deploy-test

# deps of the deploy test only (the deps recipe, with just those packages),
# then the daemon, then the test: one after the other, also under make -j.
deploy-test:
	@$(MAKE) --no-print-directory deps DEB_PACKAGES="$(DEPLOY_DEB_PACKAGES)" EXTRA_DEB_PACKAGES=
	@$(MAKE) --no-print-directory $(BUILD)/gaussrxd
	BUILD=$(BUILD) DEPLOY_BENCH_SECONDS=$(DEPLOY_BENCH_SECONDS) bash tests/deploy/run.sh

# Not in CI (minutes: debootstrap and the build packages' download): the
# Dockerfile's build and runtime stages, each in a fresh bookworm root.
# DEPLOY_CHROOT_BASE=DIR keeps the debootstrapped root for the next run.
.PHONY: deploy-chroot-test
deploy-chroot-test:
	bash tests/deploy/chroot.sh
