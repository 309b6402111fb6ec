/*
 * Oracles shared by the fuzz harnesses: what every reply of gaussrx must be,
 * whatever the input. A broken oracle aborts, which libFuzzer (or replay.c)
 * reports as a crash with the input that caused it.
 */
#ifndef GX_FUZZ_CHECK_H
#define GX_FUZZ_CHECK_H

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gaussrx.h"

#define FZ_REQUIRE(cond, ...)                                                  \
    do {                                                                       \
        if (!(cond)) {                                                         \
            fprintf(stderr, "fuzz oracle failed at %s:%d: %s\n  ", __FILE__,   \
                    __LINE__, #cond);                                          \
            fprintf(stderr, __VA_ARGS__);                                      \
            fputc('\n', stderr);                                               \
            abort();                                                           \
        }                                                                      \
    } while (0)

/* A status the library or the daemon may answer with. 500 is never the
   input's fault (the harnesses do not simulate out of memory). */
static inline int fz_status_ok(int status)
{
    switch (status) {
    case 200: case 400: case 404: case 405: case 413: case 415: case 422: case 503:
        return 1;
    default:
        return 0;
    }
}

/* The wire name of a code and its HTTP status, from the public map. */
static inline int fz_code_status(const char *name)
{
    for (int c = 0; c < GX_CODE_COUNT; c++)
        if (strcmp(gx_code_name((gx_code)c), name) == 0)
            return gx_code_http_status((gx_code)c);
    return -1;
}

/* The body is one JSON object without duplicate keys (jansson also refuses
   NaN, Infinity and invalid UTF-8). Returns it; the caller decrefs. */
static inline json_t *fz_parse_object(const char *data, size_t len, const char *what)
{
    json_error_t je;
    json_t *j = json_loadb(data, len, JSON_REJECT_DUPLICATES, &je);
    FZ_REQUIRE(j != NULL, "%s is not JSON (%s at %d:%d): %.*s", what, je.text, je.line,
               je.column, (int)(len > 400 ? 400 : len), data);
    FZ_REQUIRE(json_is_object(j), "%s is not a JSON object", what);
    return j;
}

/* A solution or an error object, consistent with the HTTP status it came with
   (item: a batch item, which has "index" and whose status is its own). */
static inline void fz_check_result(json_t *j, int status, long index, const char *what)
{
    const char *st = json_string_value(json_object_get(j, "status"));
    FZ_REQUIRE(st != NULL, "%s has no \"status\"", what);
    if (index >= 0) {
        json_t *ix = json_object_get(j, "index");
        FZ_REQUIRE(json_is_integer(ix) && json_integer_value(ix) == index,
                   "%s: \"index\" is not %ld", what, index);
    }
    if (status == 200) {
        FZ_REQUIRE(strcmp(st, "ok") == 0, "%s: status 200 but \"status\": \"%s\"", what, st);
        FZ_REQUIRE(json_is_array(json_object_get(j, "joints")), "%s: a solution without joints", what);
        return;
    }
    FZ_REQUIRE(strcmp(st, "error") == 0, "%s: status %d but \"status\": \"%s\"", what, status, st);
    json_t *e = json_object_get(j, "error");
    FZ_REQUIRE(json_is_object(e), "%s: error without an error object", what);
    const char *code = json_string_value(json_object_get(e, "code"));
    FZ_REQUIRE(code != NULL, "%s: error without a code", what);
    FZ_REQUIRE(fz_code_status(code) == status, "%s: code %s with status %d", what, code, status);
    FZ_REQUIRE(json_is_string(json_object_get(e, "message")), "%s: error without a message", what);
    json_t *ptr = json_object_get(e, "pointer");
    FZ_REQUIRE(json_is_string(ptr), "%s: error without a pointer", what);
    const char *p = json_string_value(ptr);
    FZ_REQUIRE(p[0] == '\0' || p[0] == '/', "%s: pointer '%s' is not a JSON pointer", what, p);
    json_t *line = json_object_get(e, "line");
    FZ_REQUIRE(json_is_null(line) || (json_is_integer(line) && json_integer_value(line) >= 1),
               "%s: bad line", what);
}

#endif
