/* The response writer's numbers read back to the same double, bit for bit. */
#include "testlib.h"

#include <math.h>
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
    }
    for (double v = 1; v < 1e300; v *= 10) { check_round_trip(v); check_round_trip(nextafter(v, 0)); }
    check_round_trip(2.2250738585072014e-308);
    check_round_trip(4.9406564584124654e-324);
    check_round_trip(9007199254740993.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_short_numbers_stay_short),
        cmocka_unit_test(test_every_double_reads_back_exactly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
