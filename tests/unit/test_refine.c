/* When iterative refinement stops (lib/solve.c, gx_refine): it must leave no
   step that would still gain a factor of 10 in the residual. White-box: after
   gx_solve, the same refinement is forced on from the solution's own state
   (internal.h) and must not beat the reported residual by 10, unless that is
   below the 1e-14 ‖b‖ the library aims at. The systems are those where a step
   is taken: random loads under the light carrier tl_random_system draws, on
   the structured solver (the dense Cholesky is backward stable: its steps
   gain little either way). Skipping refinement fails this test at 2,048 loads
   (8.0e-11 against 3.6e-12 after a step). */
#include "testlib.h"
#include "internal.h"

#include <math.h>
#include <stdio.h>

#define FORCED_STEPS 3

/* The residual ‖b − Ax‖/‖b‖ of the work's current x. */
static double relative_residual(const struct gx_work *w)
{
    return w->res.bb > 0 ? sqrt(w->res.rr / w->res.bb) : sqrt(w->res.rr);
}

static void refine_leaves_nothing(uint64_t seed, size_t n_loads)
{
    gx_system_def def;
    tl_random_system(seed, n_loads, NULL, &def);
    def.options.solver = GX_SOLVER_STRUCTURED;
    gx_system *sys = tl_system_new_ok(&def);
    gx_solution *sol = gx_solution_new();
    tl_solve_ok(sys, sol);
    struct gx_work *w = sol->work_;
    assert_int_equal(w->fac.kind, GX_SOLVER_STRUCTURED);
    double reported = sol->diagnostics.residual;
    assert_true(fabs(relative_residual(w) - reported) <= 1e-12 * reported);

    gx_layout *L = &w->lay;
    double best = reported, trail[FORCED_STEPS];
    for (int k = 0; k < FORCED_STEPS; k++) {
        double dd;
        gx_structured_refine(&w->fac, sys, L, NULL, NULL, w->r, w->x, w->q, w->xs, &dd);
        gx_residual(sys, L, w->q, w->x, w->b, w->r, &w->res);
        trail[k] = relative_residual(w);
        best = fmin(best, trail[k]);
    }
    print_message("[ REFINE   ] seed %llu, L = %zu: %d step(s), residual %.3g; %d more: %.3g %.3g %.3g\n",
                  (unsigned long long)seed, n_loads, sol->diagnostics.refinement_steps,
                  reported, FORCED_STEPS, trail[0], trail[1], trail[2]);
    if (reported > 1e-14 && best < 0.1 * reported)
        fail_msg("seed %llu, L = %zu: refinement stopped at residual %.3g, yet %d more steps reach %.3g",
                 (unsigned long long)seed, n_loads, reported, FORCED_STEPS, best);
    gx_solution_free(sol);
    gx_system_free(sys);
    tl_system_def_free(&def);
}

/* Sizes at which the structured solve refines. Before the rule on a step's
   correction (4ε‖x‖), nine of these ten systems took two steps; now eight take
   one, and the forced steps find the same noise either way (1e-11–1e-10 here,
   the carrier being light). */
static void test_refinement_leaves_no_step_that_gains(void **state)
{
    (void)state;
    static const size_t sizes[] = {2048, 4096, 16384, 65536, 100000};
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++)
        for (uint64_t seed = 1; seed <= 2; seed++) refine_leaves_nothing(7100 + seed, sizes[k]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refinement_leaves_no_step_that_gains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
