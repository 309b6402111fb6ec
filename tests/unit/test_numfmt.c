/* The response writer's numbers read back to the same double, bit for bit. */
#include "testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void expect_text(double v, const char *want)
{
    char buf[40];
    gx_format_double(v, buf);
    if (strcmp(buf, want)) fail_msg("%.17g printed as %s, expected %s", v, buf, want);
}

static void test_short_numbers_stay_short(void **state)
{
    (void)state;
    expect_text(0.1, "0.1");
    expect_text(7.6, "7.6");
    expect_text(1640.6158071017, "1640.6158071017");
    expect_text(0.0, "0.0");
    expect_text(-0.0, "-0.0");
    expect_text(1.0, "1.0");
    expect_text(-2.5, "-2.5");
    expect_text(1e-6, "1e-6");
    expect_text(123456.0, "123456.0");
    expect_text(5e-324, "5e-324");
    expect_text(1.7976931348623157e308, "1.7976931348623157e+308");
    /* the shortest digits, and of those the closest (as Python's repr picks) */
    expect_text(0.3, "0.3");
    expect_text(2.0 / 3.0, "0.6666666666666666");
    expect_text(1e23, "1e+23");
    expect_text(1152921504606846976.0, "1.152921504606847e+18");   /* 2^60 */
    expect_text(1e-5, "0.00001");
    expect_text(1.5e-5, "0.000015");
    expect_text(9.5e-6, "9.5e-6");
    expect_text(1e17, "1e+17");
    expect_text(123456789012345680.0, "1.2345678901234568e+17");
    expect_text(1.5e-323, "1.5e-323");
    expect_text(4.35e-311, "4.35e-311");
    expect_text(3.515438005395328e+161, "3.515438005395328e+161");
    expect_text(-4.789896687487539e-186, "-4.789896687487539e-186");
    expect_text(6.6360289801666435e-202, "6.6360289801666435e-202");
    expect_text(9007199254740991.0, "9007199254740991.0");     /* 2^53 - 1: the integer path */
    expect_text(9007199254740992.0, "9007199254740992.0");     /* 2^53: the general path */
    expect_text(-990000.0, "-990000.0");
}

static void check_round_trip(double v)
{
    char buf[40];
    int n = gx_format_double(v, buf);
    assert_true(n > 0 && n < 32);
    assert_int_equal((size_t)n, strlen(buf));
    double r = strtod(buf, NULL);
    if (memcmp(&r, &v, sizeof v)) fail_msg("%.17g printed as %s reads back as %.17g", v, buf, r);
}

/* Significant digits of a formatted number. */
static int significant_digits(const char *s)
{
    int n = 0, lead = 1, zeros = 0;
    for (; *s && *s != 'e'; s++) {
        if (*s < '0' || *s > '9') continue;
        if (lead && *s == '0') continue;
        lead = 0;
        if (*s == '0') zeros++;
        else { n += zeros + 1; zeros = 0; }
    }
    return n;
}

/* No decimal with one digit fewer reads back to v. Where the neighbours of v
   are equally far (not at a power of two), the correctly rounded one with
   that many digits (printf) is the one to try. */
static void check_shortest(double v)
{
    char buf[40], fewer[48];
    gx_format_double(v, buf);
    int n = significant_digits(buf);
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    if (n < 2 || (bits & 0x000FFFFFFFFFFFFFull) == 0) return;
    snprintf(fewer, sizeof fewer, "%.*e", n - 2, v);
    double r = strtod(fewer, NULL);
    if (r == v) fail_msg("%.17g printed as %s, but %s reads back too", v, buf, fewer);
}

static void test_every_double_reads_back_exactly(void **state)
{
    (void)state;
    tl_rng rng;
    tl_rng_seed(&rng, 20261213);
    for (long i = 0; i < 400000; i++) {
        uint64_t bits = tl_rng_u64(&rng);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v)) check_round_trip(v);
        check_round_trip(tl_uniform(&rng, -1, 1) * pow(10, tl_int(&rng, -30, 30)));
        check_round_trip((double)(bits >> 11));             /* integers up to 2^53 */
        check_round_trip((double)(bits >> 1));              /* and past it */
        check_round_trip((double)tl_int(&rng, -100000, 100000) / 1000.0);
    }
    for (int e = -1074; e < 1024; e++) {                    /* every binade's edges */
        double p = ldexp(1.0, e);
        check_round_trip(p);
        check_round_trip(nextafter(p, 0));
        check_round_trip(nextafter(p, INFINITY));
    }
    for (double v = 1; v < 1e300; v *= 10) { check_round_trip(v); check_round_trip(nextafter(v, 0)); }
    check_round_trip(2.2250738585072014e-308);
    check_round_trip(4.9406564584124654e-324);
    check_round_trip(9007199254740993.0);
}

static void test_digits_are_the_shortest(void **state)
{
    (void)state;
    tl_rng rng;
    tl_rng_seed(&rng, 20261214);
    for (long i = 0; i < 200000; i++) {
        uint64_t bits = tl_rng_u64(&rng);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v)) check_shortest(v);
        check_shortest(tl_uniform(&rng, -1, 1) * pow(10, tl_int(&rng, -30, 30)));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_short_numbers_stay_short),
        cmocka_unit_test(test_every_double_reads_back_exactly),
        cmocka_unit_test(test_digits_are_the_shortest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
