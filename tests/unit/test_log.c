/* The daemon's log lines: the numbers server/log.c writes by hand (no printf),
   checked against snprintf, and the time stamp's shape. White-box: the line is
   read from its buffer before it would be written. */
#include <limits.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "../../server/log.c"

/* The line after `"key":` in JSON form, up to the end of the buffer. */
static const char *value_of(gxd_line *l, const char *key)
{
    static char out[64];
    l->buf[l->len] = 0;
    char pat[40];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(l->buf, pat);
    assert_non_null(p);
    p += strlen(pat);
    size_t n = strcspn(p, ",}");
    assert_true(n < sizeof out);
    memcpy(out, p, n);
    out[n] = 0;
    return out;
}

static void test_unsigned_and_signed(void **state)
{
    (void)state;
    const uint64_t u[] = {0, 1, 9, 10, 99, 100, 12345, 4294967295u, 4294967296u, 10000000000000000000u,
                          UINT64_MAX};
    for (size_t k = 0; k < sizeof u / sizeof *u; k++) {
        gxd_line l;
        gxd_line_begin(&l, "info", NULL);
        gxd_line_uint(&l, "v", u[k]);
        char want[32];
        snprintf(want, sizeof want, "%llu", (unsigned long long)u[k]);
        assert_string_equal(value_of(&l, "v"), want);
    }
    const long long s[] = {0, 1, -1, 7, -10, 1000, -123456789, LLONG_MAX, LLONG_MIN};
    for (size_t k = 0; k < sizeof s / sizeof *s; k++) {
        gxd_line l;
        gxd_line_begin(&l, "info", NULL);
        gxd_line_int(&l, "v", s[k]);
        char want[32];
        snprintf(want, sizeof want, "%lld", s[k]);
        assert_string_equal(value_of(&l, "v"), want);
    }
}

static void test_milliseconds(void **state)
{
    (void)state;
    const uint64_t ns[] = {0, 999, 1000, 1500, 999999, 1000000, 1234567, 2188000, 59999999999u,
                           1000000000000u, UINT64_MAX};
    for (size_t k = 0; k < sizeof ns / sizeof *ns; k++) {
        gxd_line l;
        gxd_line_begin(&l, "info", NULL);
        gxd_line_ms(&l, "d", ns[k]);
        char want[40];
        snprintf(want, sizeof want, "%llu.%03llu", (unsigned long long)(ns[k] / 1000000u),
                 (unsigned long long)(ns[k] / 1000u % 1000u));
        assert_string_equal(value_of(&l, "d"), want);
    }
}

static void test_time_stamp(void **state)
{
    (void)state;
    for (int k = 0; k < 50; k++) {
        char t[40];
        size_t n = format_time(t);
        assert_int_equal(n, strlen(t));
        assert_int_equal(n, 24);   /* 2026-12-13T19:31:04.394Z */
        for (size_t i = 0; i < n; i++) {
            char c = t[i];
            switch (i) {
            case 4: case 7: assert_int_equal(c, '-'); break;
            case 10: assert_int_equal(c, 'T'); break;
            case 13: case 16: assert_int_equal(c, ':'); break;
            case 19: assert_int_equal(c, '.'); break;
            case 23: assert_int_equal(c, 'Z'); break;
            default: assert_true(c >= '0' && c <= '9');
            }
        }
    }
}

/* The text form takes the same digits after key=. */
static void test_text_form(void **state)
{
    (void)state;
    gxd_log_init(GXD_LOG_TEXT);
    gxd_line l;
    gxd_line_begin(&l, "info", "e");
    gxd_line_int(&l, "status", -42);
    gxd_line_ms(&l, "duration_ms", 1234567);
    l.buf[l.len] = 0;
    assert_non_null(strstr(l.buf, " status=-42 duration_ms=1.234"));
    gxd_log_init(GXD_LOG_JSON);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unsigned_and_signed),
        cmocka_unit_test(test_milliseconds),
        cmocka_unit_test(test_time_stamp),
        cmocka_unit_test(test_text_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
