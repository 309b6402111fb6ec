/*
 * libFuzzer harness: the request decoder, validation, the solver and the
 * encoder, on the input bytes as one request (gx_solve_json) and as a batch
 * (gx_batch_parse + gx_solve_batch_case).
 *
 * Oracles, beyond the sanitizers: the status is one the daemon may answer and
 * never 500; the body is one JSON object (no NaN, no duplicate keys, valid
 * UTF-8) whose "status" and error code agree with the HTTP status; a solve
 * reusing the per-thread scratch gives the same answer as one with a fresh
 * solution (and the pretty form is the same JSON); a batch item is what the
 * same document sent alone would get.
 *
 *   build-fuzz/fuzz_solve CORPUS...      (make fuzz)
 *   build/fuzz-replay/fuzz_solve FILE... (make fuzz-replay: no libFuzzer)
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "gaussrx.h"

/* Bounds the work of one input (the daemon's default is 100,000). */
#define FZ_MAX_LOADS 24
/* Batch cases solved per input. */
#define FZ_MAX_CASES 6

static gx_solution *g_scratch;

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    g_scratch = gx_solution_new();
    if (!g_scratch)
        abort();
    return 0;
}

static void check_single(const char *json, size_t len, const gx_limits *lim)
{
    gx_buf out = {0}, fresh = {0}, pretty = {0};
    gx_request_stats st;
    memset(&st, 0, sizeof st);
    int status = gx_solve_json(json, len, lim, 0, &out, g_scratch, &st);
    FZ_REQUIRE(fz_status_ok(status), "gx_solve_json status %d: %.*s", status,
               (int)(out.len > 400 ? 400 : out.len), out.data ? out.data : "");
    FZ_REQUIRE(out.len > 0, "gx_solve_json status %d with no body", status);
    FZ_REQUIRE(status == 200 || st.friction_iterations == 0, "an error with friction iterations");
    json_t *j = fz_parse_object(out.data, out.len, "gx_solve_json body");
    fz_check_result(j, status, -1, "gx_solve_json body");

    /* The same request with a fresh solution: scratch reuse leaves nothing
       behind. Pretty output is the same document. */
    int status2 = gx_solve_json(json, len, lim, 0, &fresh, NULL, NULL);
    FZ_REQUIRE(status2 == status, "status %d with the scratch, %d without", status, status2);
    FZ_REQUIRE(fresh.len == out.len && memcmp(fresh.data, out.data, out.len) == 0,
               "the answer with the reused scratch differs from a fresh solve:\n"
               "scratch: %.*s\nfresh:   %.*s", (int)(out.len > 600 ? 600 : out.len), out.data,
               (int)(fresh.len > 600 ? 600 : fresh.len), fresh.data);
    int status3 = gx_solve_json(json, len, lim, 1, &pretty, g_scratch, NULL);
    FZ_REQUIRE(status3 == status, "pretty: status %d, compact %d", status3, status);
    json_t *jp = fz_parse_object(pretty.data, pretty.len, "pretty body");
    FZ_REQUIRE(json_equal(j, jp), "the pretty answer is not the compact one");
    json_decref(jp);
    json_decref(j);
    gx_buf_free(&out);
    gx_buf_free(&fresh);
    gx_buf_free(&pretty);
}

/* Case i of the batch document, alone: the item must be that answer plus
   "index". jansson writes reals with 17 digits, so the numbers come back the
   same doubles. */
static void check_alone(const char *json, size_t len, size_t i, const gx_limits *lim, json_t *item)
{
    json_t *root = json_loadb(json, len, JSON_REJECT_DUPLICATES | JSON_DECODE_ANY, NULL);
    json_t *c = root ? json_array_get(json_object_get(root, "cases"), i) : NULL;
    char *doc = c ? json_dumps(c, JSON_COMPACT | JSON_ENCODE_ANY) : NULL;
    if (!doc) {                /* jansson cannot write it back (e.g. a NUL in a key) */
        json_decref(root);
        return;
    }
    gx_buf alone = {0};
    int status = gx_solve_json(doc, strlen(doc), lim, 0, &alone, g_scratch, NULL);
    json_t *ja = fz_parse_object(alone.data, alone.len, "case alone");
    json_t *copy = json_deep_copy(item);
    json_object_del(copy, "index");
    FZ_REQUIRE(json_equal(copy, ja), "batch item %zu differs from the case alone (status %d):\n"
               "item:  %.*s\nalone: %.*s", i, status, 300, json_dumps(copy, JSON_COMPACT),
               (int)(alone.len > 300 ? 300 : alone.len), alone.data);
    json_decref(copy);
    json_decref(ja);
    gx_buf_free(&alone);
    free(doc);
    json_decref(root);
}

static void check_batch(const char *json, size_t len, const gx_limits *lim)
{
    gx_error err;
    gx_error_clear(&err);
    gx_batch *b = gx_batch_parse(json, len, &err);
    if (!b) {
        FZ_REQUIRE(err.code != GX_OK, "gx_batch_parse failed without an error");
        int s = gx_code_http_status(err.code);
        FZ_REQUIRE(s >= 400 && s < 500, "gx_batch_parse: %s (%d)", gx_code_name(err.code), s);
        gx_buf out = {0};
        FZ_REQUIRE(gx_encode_error(&err, -1, 0, &out) == 0, "gx_encode_error failed");
        json_t *j = fz_parse_object(out.data, out.len, "batch error");
        fz_check_result(j, s, -1, "batch error");
        json_decref(j);
        gx_buf_free(&out);
        return;
    }
    size_t n = gx_batch_count(b);
    for (size_t i = 0; i < n && i < FZ_MAX_CASES; i++) {
        gx_buf item = {0};
        int status = gx_solve_batch_case(b, i, lim, &item, g_scratch, NULL);
        FZ_REQUIRE(fz_status_ok(status), "batch case %zu status %d", i, status);
        json_t *j = fz_parse_object(item.data, item.len, "batch item");
        fz_check_result(j, status, (long)i, "batch item");
        check_alone(json, len, i, lim, j);
        json_decref(j);
        gx_buf_free(&item);
    }
    gx_batch_free(b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    gx_limits lim = {.max_loads = FZ_MAX_LOADS};
    /* The exact bytes, no terminator after them: a read past the end is an
       ASan report (the daemon adds a NUL; the library must not need it). */
    check_single((const char *)data, size, &lim);
    check_batch((const char *)data, size, &lim);
    return 0;
}
