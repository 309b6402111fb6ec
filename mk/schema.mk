# --- schemas/ and their tests (tests/schema/)
#
#   make schema-test     the schemas are valid JSON Schema 2020-12 / OpenAPI 3.1,
#                        every fixture and examples/*.json is a valid request, a
#                        catalogue of broken requests and responses is rejected.
#                        SCHEMA_RESPONSES=DIR also checks the daemon answers
#                        dumped in DIR against response.schema.json.
#   make schema-diff     differential test: seeded mutants of the valid requests
#                        go to the schema and to $(BUILD)/gaussrxd (started by
#                        differential.py with --port 0, its port read from its
#                        log, stopped after); verdicts must agree.
#                        SCHEMA_DIFF_ARGS adds options (--seed N, --per-base N,
#                        --dump DIR, ...).
#
# python3 with python-jsonschema >= 4.10 (Debian's python3-jsonschema).

SCHEMA_PYTHON    ?= python3
SCHEMA_RESPONSES ?=
SCHEMA_DIFF_ARGS ?=

.PHONY: schema-test schema-diff

schema-test:
	$(SCHEMA_PYTHON) tests/schema/check_schemas.py $(foreach d,$(SCHEMA_RESPONSES),--responses $(d))

schema-diff: $(BUILD)/gaussrxd
	$(SCHEMA_PYTHON) tests/schema/differential.py --start $(BUILD)/gaussrxd $(SCHEMA_DIFF_ARGS)
