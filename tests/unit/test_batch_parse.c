/* A large batch parsed in slices on several threads gives what the one-piece
   parse gives: the same cases, solved to the same bytes, or the same error
   (code, message, pointer, line, column) for a document that is not right. */
#include "testlib.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One case, and variants that make the document or the case wrong. */
static const char CASE[] =
    "{\"carrier\":{\"name\":\"core\",\"mass\":1000.0,\"inertia\":[10,20,30]},\"loads\":["
    "{\"name\":\"a\",\"mass\":10,\"inertia\":[1,1,1],\"joint\":{\"type\":\"spherical\","
    "\"pole\":{\"load\":[1,0,0],\"carrier\":[0,1,0]}}},"
    "{\"name\":\"b\",\"mass\":10,\"inertia\":[1,2,1],\"joint\":{\"type\":\"fixed\","
    "\"pole\":{\"load\":[0,0,1],\"carrier\":[0,2,0]}}}]}";
/* names that look like case boundaries and brackets inside strings */
static const char TRICKY[] =
    "{\"carrier\":{\"name\":\"c},{\\\"x\\\":[1]},\",\"mass\":1000.0,\"inertia\":[10,20,30]},\"loads\":["
    "{\"name\":\"]}, {\",\"mass\":10,\"inertia\":[1,1,1],\"joint\":{\"type\":\"spherical\","
    "\"pole\":{\"load\":[1,0,0],\"carrier\":[0,1,0]}}}]}";

#define COPIES 4000   /* about 1.3 MB: past the size that is sliced (1 MiB) */

typedef struct text {
    char *s;
    size_t n, cap;
} text;

static void add(text *t, const char *s, size_t n)
{
    if (t->n + n + 1 > t->cap) {
        t->cap = (t->n + n + 1) * 2;
        t->s = realloc(t->s, t->cap);
        assert_non_null(t->s);
    }
    memcpy(t->s + t->n, s, n);
    t->n += n;
    t->s[t->n] = '\0';
}
#define ADD(t, lit) add(t, lit, strlen(lit))

/* {"cases":[CASE,...]} with case k replaced by `odd` (NULL: none), and `sep`
   between the cases. */
static text batch(const char *head, const char *sep, size_t k, const char *odd, const char *tail)
{
    text t = {0};
    ADD(&t, head);
    for (size_t i = 0; i < COPIES; i++) {
        if (i) ADD(&t, sep);
        if (i == k && odd) ADD(&t, odd);
        else if (i % 7 == 3) ADD(&t, TRICKY);
        else ADD(&t, CASE);
    }
    ADD(&t, tail);
    return t;
}

static void same_error(const gx_error *a, const gx_error *b, const char *what)
{
    if (a->code != b->code || strcmp(a->message, b->message) || strcmp(a->pointer, b->pointer) ||
        a->line != b->line || a->column != b->column)
        fail_msg("%s: one piece says %s \"%s\" at %s %d:%d, sliced says %s \"%s\" at %s %d:%d", what,
                 gx_code_name(a->code), a->message, a->pointer, a->line, a->column, gx_code_name(b->code),
                 b->message, b->pointer, b->line, b->column);
}

/* Parses t both ways and compares; returns 1 if it parsed. */
static int check(const text *t, const char *what)
{
    gx_error e1, e4;
    gx_batch *b1 = gx_batch_parse(t->s, t->n, &e1);
    gx_batch *b4 = gx_batch_parse_threads(t->s, t->n, 4, &e4);
    if (!b1 || !b4) {
        if (b1 || b4) fail_msg("%s: parsed only %s", what, b1 ? "in one piece" : "in slices");
        same_error(&e1, &e4, what);
        return 0;
    }
    size_t n = gx_batch_count(b1);
    if (gx_batch_count(b4) != n) fail_msg("%s: %zu cases in one piece, %zu sliced", what, n, gx_batch_count(b4));
    gx_solution *scratch = gx_solution_new();
    gx_buf o1 = {0}, o4 = {0};
    gx_limits lim = {0};
    for (size_t i = 0; i < n; i++) {
        o1.len = o4.len = 0;
        int s1 = gx_solve_batch_case(b1, i, &lim, &o1, scratch, NULL);
        int s4 = gx_solve_batch_case(b4, i, &lim, &o4, scratch, NULL);
        if (s1 != s4 || o1.len != o4.len || memcmp(o1.data, o4.data, o1.len))
            fail_msg("%s: case %zu differs (%d / %d)", what, i, s1, s4);
    }
    gx_buf_free(&o1);
    gx_buf_free(&o4);
    gx_solution_free(scratch);
    gx_batch_free(b1);
    gx_batch_free(b4);
    return 1;
}

static void test_a_sliced_batch_has_the_same_cases(void **state)
{
    (void)state;
    static const char *const seps[] = {",", " ,\n  ", "\n,\t"};
    for (size_t s = 0; s < 3; s++) {
        text t = batch(s ? " {\n \"cases\" : [\n  " : "{\"cases\":[", seps[s], 0, NULL, s ? "\n ]\n}\n" : "]}");
        assert_true(check(&t, "well-formed batch"));
        free(t.s);
    }
    /* cases that are JSON but not requests: errors of their own, in place */
    static const char *const odd[] = {"5", "[]", "{}", "\"x\"", "[{},{}]", "{\"loads\":[{},{}]}", "null"};
    for (size_t k = 0; k < sizeof odd / sizeof *odd; k++) {
        text t = batch("{\"cases\":[", ",", 100 + 37 * k, odd[k], "]}");
        assert_true(check(&t, odd[k]));
        free(t.s);
    }
}

static void test_a_sliced_batch_reports_the_first_error(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "{\"carrier\":{}",                  /* an object left open */
        "{\"carrier\":{}}}",                /* one close too many */
        "{\"a\":1,\"a\":2}",                /* duplicate key */
        "{\"a\":01}",                       /* leading zero */
        "{\"a\":\"x\ty\"}",                 /* control character in a string */
        "{\"a\":\"\xff\"}",                 /* not UTF-8 */
        "{\"a\":[1,2,]}",                   /* trailing comma in an array */
        "",                                 /* an empty case: ",," */
        "{\"a\":1e999}",                    /* out of range */
        "{\"a\":tru}",                      /* bad literal */
        "]",                                /* the array closed early */
        "{\"a\":\"unterminated}",           /* a string that runs on */
    };
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        for (size_t at = 1; at < COPIES; at += COPIES / 3) {   /* first slice, middle, last */
            text t = batch("{\"cases\":[", ",", at, bad[k], "]}");
            char what[96];
            snprintf(what, sizeof what, "bad case %zu at %zu", k, at);
            if (check(&t, what)) fail_msg("%s parsed", what);
            free(t.s);
        }
    }
    /* wrong around the cases */
    static const char *const tails[] = {"],\"x\":1}", "]} x", "]", "]}}", ",]}"};
    for (size_t k = 0; k < sizeof tails / sizeof *tails; k++) {
        text t = batch("{\"cases\":[", ",", 0, NULL, tails[k]);
        assert_false(check(&t, tails[k]));
        free(t.s);
    }
    static const char *const heads[] = {"{\"cases\":[,", "{\"x\":1,\"cases\":[", "{\"cases\":{", "[",
                                        "{\"cas\\u0065s\":["};
    for (size_t k = 0; k < sizeof heads / sizeof *heads; k++) {
        text t = batch(heads[k], ",", 0, NULL, "]}");
        check(&t, heads[k]);   /* some of these parse (one piece): then both agree on the cases */
        free(t.s);
    }
}

/* The deepest case: the document nests JP_MAX_DEPTH (2048) levels; one more
   is malformed, sliced or not. */
static void test_a_sliced_batch_counts_depth_from_the_document(void **state)
{
    (void)state;
    for (int extra = 0; extra <= 1; extra++) {
        text deep = {0};
        ADD(&deep, "{\"carrier\":");
        int m = 2048 - 3 + extra;   /* "{" "[" of the batch and "{" of the case */
        for (int i = 0; i < m; i++) ADD(&deep, "[");
        for (int i = 0; i < m; i++) ADD(&deep, "]");
        ADD(&deep, "}");
        text t = batch("{\"cases\":[", ",", COPIES / 2, deep.s, "]}");
        int parsed = check(&t, extra ? "one level too deep" : "deepest");
        assert_int_equal(parsed, !extra);
        free(t.s);
        free(deep.s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_sliced_batch_has_the_same_cases),
        cmocka_unit_test(test_a_sliced_batch_reports_the_first_error),
        cmocka_unit_test(test_a_sliced_batch_counts_depth_from_the_document),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
