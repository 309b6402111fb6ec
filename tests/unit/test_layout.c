/* The memory layout the sweeps are written for (internal.h, gx_load): each
   load fills whole cache lines from a line's start, and the fields each
   sweep reads sit in the lines it is meant to touch. A field moved out of
   its line costs every sweep at 10⁵–10⁶ loads another line per load, and
   nothing else would say so. White-box: it reads the library's own header. */
#include "testlib.h"
#include "internal.h"

#include <stddef.h>
#include <stdint.h>

#define LINE 64
static void in_lines(const char *field, size_t off, size_t size, size_t first, size_t last)
{
    size_t end = off + size - 1;
    print_message("%-13s bytes %3zu..%3zu (lines %zu..%zu)\n", field, off, end, off / LINE, end / LINE);
    assert_true(off / LINE >= first && end / LINE <= last);
}
#define IN_LINES(field, first, last) \
    in_lines(#field, offsetof(gx_load, field), sizeof(((gx_load *)0)->field), first, last)

static void test_a_load_fills_whole_cache_lines(void **state)
{
    (void)state;
    print_message("sizeof(gx_load) %zu = %zu lines, aligned to %zu\n", sizeof(gx_load), sizeof(gx_load) / LINE,
                  (size_t)_Alignof(gx_load));
    assert_int_equal(_Alignof(gx_load), LINE);
    assert_int_equal(sizeof(gx_load) % LINE, 0);
    /* 13 lines: the 2 KiB per load at 10⁶ loads leaves room for the rest */
    assert_true(sizeof(gx_load) <= 13 * LINE);
}

static void test_each_sweep_reads_its_own_lines(void **state)
{
    (void)state;
    /* the forward sweep and Hager's solves: line 0 alone */
    IN_LINES(r0, 0, 0);
    IN_LINES(dual, 0, 0);
    /* the back pass: lines 0-2 */
    IN_LINES(rho, 0, 0);
    IN_LINES(has_friction, 0, 0);
    IN_LINES(inv_m, 0, 2);
    IN_LINES(invI, 0, 2);
    IN_LINES(a_lin, 0, 2);
    IN_LINES(a_ang, 0, 2);
    /* the residual: lines 0 and 3 */
    IN_LINES(cv, 3, 3);
    IN_LINES(cw, 3, 3);
}

static void test_the_loads_start_on_a_line(void **state)
{
    (void)state;
    for (size_t n = 1; n <= 33; n += 8) {
        gx_system_def def;
        tl_random_system(777 + n, n, NULL, &def);
        gx_system *sys = tl_system_new_ok(&def);
        assert_int_equal((uintptr_t)sys->loads % LINE, 0);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_load_fills_whole_cache_lines),
        cmocka_unit_test(test_each_sweep_reads_its_own_lines),
        cmocka_unit_test(test_the_loads_start_on_a_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
