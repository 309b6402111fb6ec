# The workbench page (GET /) in a real browser: tests/browser/ drives Debian's
# chromium with playwright-core from npm (its own package.json and lock; never
# a browser download). Screenshots go to tests/out/browser/.

EXTRA_DEB_PACKAGES += chromium fonts-dejavu-core
# node and npm: Debian's, unless the machine has them already (NodeSource's
# nodejs carries its own npm and conflicts with Debian's npm package).
ifeq ($(shell command -v node 2> /dev/null),)
EXTRA_DEB_PACKAGES += nodejs
endif
ifeq ($(shell command -v npm 2> /dev/null),)
EXTRA_DEB_PACKAGES += npm
endif

BROWSER_DIR := tests/browser
BROWSER_STAMP := $(BROWSER_DIR)/node_modules/.npm-ci-done

$(BROWSER_STAMP): $(BROWSER_DIR)/package.json $(BROWSER_DIR)/package-lock.json
	cd $(BROWSER_DIR) && npm ci --no-audit --no-fund
	@touch $@

# BUILD is passed through, as for the integration tests; GAUSSRXD_WRAP runs the
# daemon under a tool. Closes with "N passed, N failed".
.PHONY: test-browser
test-browser: $(BUILD)/gaussrxd $(BROWSER_STAMP)
	BUILD=$(BUILD) bash $(BROWSER_DIR)/run.sh
