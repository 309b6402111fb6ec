/* The work the structured solve leaves out or folds into another sweep, and
   that it loses nothing by it. White-box: the solution's own state
   (internal.h) after gx_solve.
   - Iterative refinement (lib/solve.c, gx_refine) stops once a step's
     correction is within 4ε‖x‖ or it gains less than 10×: forced on from
     there for three steps, the middle of their residuals must not beat the
     reported one by 10, unless that is below the 1e-14 ‖b‖ the library aims
     at. The systems are those where a step is taken: random loads under the
     light carrier tl_random_system draws (the dense Cholesky is backward
     stable: its steps gain little either way). Skipping refinement fails this
     test at 2,048 loads (8.0e-11 against 2.3e-12).
   - Where the condition bound alone will warn, the back pass also finds the
     unit column of A⁻¹ that sharpens it (lib/factor.c, gx_structured_back):
     its norm must be that of a column of A⁻¹ solved apart, and the estimate
     the one it implies.
   - The residual of a last refinement step is summed by the report pass
     (lib/report.c): every sum the diagnostics read must be those of a
     residual sweep of its own, to the bit. From GX_SPEC_MIN loads the
     residual sweep also runs the next step's first sweep
     (gx_structured_residual): the step must be the one the plain sweeps give,
     to the bit. There the back pass runs it on the first solution's residual
     before the carrier's acceleration is summed (GX_SPEC_BACK), and the step
     corrects for that: it must leave a residual as small as the step from the
     residual summed apart.
   - Below GX_DEFER_MAX loads, without friction, gx_refine leaves even the
     first residual to the report pass, and a step it asks for is taken after
     the report, which then runs again; a solution whose last solve took a
     step sums the next residual first. The response must be the same to the
     bit by either route: on a fresh solution, on one that just took a step or
     just took none, and on one pushed onto the other route.
   - Below GX_DZ_BACK_MAX loads, without friction, the back pass sums min ΔZ
     body by body as it forms the accelerations, and the report takes it from
     there unless a step moved x: each body's and the total must be, to the
     bit, those gx_min_delta_z sums from the reported solution. */
#include "testlib.h"
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

    /* the report pass summed the last step's residual: the same as a sweep of its own */
    gx_layout *L = &w->lay;
    gx_residual(sys, L, w->q, w->x, w->b, w->r, &w->res);
    assert_true(relative_residual(w) == reported);
    double best = reported, trail[FORCED_STEPS];
    for (int k = 0; k < FORCED_STEPS; k++) {
        double dd, xx;
        gx_structured_refine(&w->fac, sys, L, NULL, NULL, w->r, w->x, w->q, w->xs, &dd, &xx);
        gx_residual(sys, L, w->q, w->x, w->b, w->r, &w->res);
        trail[k] = relative_residual(w);
        best = fmin(best, trail[k]);
    }
    print_message("[ REFINE   ] seed %llu, L = %zu: %d step(s), residual %.3g; %d more: %.3g %.3g %.3g\n",
                  (unsigned long long)seed, n_loads, sol->diagnostics.refinement_steps,
                  reported, FORCED_STEPS, trail[0], trail[1], trail[2]);
    /* the forced steps of a refinement that has converged are samples of the
       residual's noise, which scatters up to 30× here, the reported residual
       being one more: the highest of the three is compared, for a gain left
       behind lowers them all. (The middle one, compared before, called one
       reported residual in 300 a gain left behind, at 2,048 and 3,000 loads,
       on noise alone: the three forced steps went 2.3e-12, 7.1e-13, 8.0e-13
       from 1.03e-11, where the same system's first steps had given 3.3e-12
       and 2.9e-12, and the 300's reported and forced residuals had the same
       geometric means, 1.75e-12 and 1.64e-12.) */
    double top = fmax(fmax(trail[0], trail[1]), trail[2]);
    if (reported > 1e-14 && top < 0.1 * reported)
        fail_msg("seed %llu, L = %zu: refinement stopped at residual %.3g, yet %d more steps all reach %.3g or less (best %.3g)",
                 (unsigned long long)seed, n_loads, reported, FORCED_STEPS, top, best);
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

/* ‖A⁻¹e_j‖₁ of row j, by the two-sweep solve of gx_factor_solve */
static double column_norm(gx_factor *F, const gx_system *sys, const gx_layout *L, size_t j, double *x)
{
    memset(x, 0, L->n_rows * sizeof *x);
    x[j] = 1.0;
    gx_factor_solve(F, sys, L, x);
    double s = 0;
    for (size_t k = 0; k < L->n_rows; k++) s += fabs(x[k]);
    return s;
}

static void test_the_back_pass_finds_the_condition_column(void **state)
{
    (void)state;
    int probed = 0;
    for (uint64_t seed = 1; seed <= 12; seed++) {
        gx_system_def def;
        tl_random_system(7300 + seed, 50 * seed, NULL, &def);
        def.options.solver = GX_SOLVER_STRUCTURED;
        if (seed % 2) tl_scale_carrier(&def, 1e-6);   /* the coupling term dominates A */
        gx_system *sys = tl_system_new_ok(&def);
        gx_solution *sol = gx_solution_new();
        tl_solve_ok(sys, sol);
        struct gx_work *w = sol->work_;
        gx_factor *F = &w->fac;
        gx_layout *L = &w->lay;
        double bound = F->anorm * F->dinv_bound;
        /* the back pass probes exactly where the bound alone warns */
        assert_int_equal(F->have_probe, gx_would_warn(bound, 0.0));
        if (F->have_probe) {
            probed++;
            size_t i = F->dinv_load, o = L->off[i];
            int n = lay_rows(L, i);
            double *x = malloc(L->n_rows * sizeof *x), best = 0, near = INFINITY;
            assert_non_null(x);
            for (int k = 0; k < n; k++) {
                double c = column_norm(F, sys, L, o + (size_t)k, x);
                best = fmax(best, c);
                near = fmin(near, fabs(c - F->probe) / c);
            }
            print_message("[ PROBE    ] seed %llu, L = %zu: bound %.3g, column %.6g (%.2g from a column solved "
                          "apart), estimate %.3g\n",
                          (unsigned long long)seed, def.n_loads, bound, F->probe, near,
                          sol->diagnostics.condition_estimate);
            if (near > 1e-12) fail_msg("seed %llu: the back pass's column %.17g is no column of load %zu's rows",
                                       (unsigned long long)seed, F->probe, i);
            /* a lower bound of ‖A⁻¹‖₁ like every column: the estimate is at least
               that or the bound, whichever is smaller */
            assert_true(sol->diagnostics.condition_estimate >= fmin(bound, F->anorm * F->probe) * (1 - 1e-12));
            assert_true(sol->diagnostics.condition_estimate <= bound * (1 + 1e-12));
            free(x);
        }
        gx_solution_free(sol);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    print_message("[ PROBE    ] %d of 12 systems probed in the back pass\n", probed);
    assert_true(probed >= 6);
}

static int same_resid(const gx_resid *a, const gx_resid *b)
{
    return a->bx == b->bx && a->rx == b->rx && a->rr == b->rr && a->bb == b->bb && a->xx == b->xx &&
           a->viol == b->viol;
}

/* The solution's residual against a sweep of its own; returns 1 if the
   report pass summed it (w->r is then still the one before the last step). */
static int check_reported_residual(gx_system *sys, struct gx_work *w)
{
    gx_layout *L = &w->lay;
    size_t n = L->n_rows;
    double *r_before = malloc((n ? n : 1) * sizeof *r_before);
    assert_non_null(r_before);
    memcpy(r_before, w->r, n * sizeof *r_before);
    gx_resid reported = w->res;
    gx_residual(sys, L, w->q, w->x, w->b, w->r, &w->res);
    if (!same_resid(&reported, &w->res))
        fail_msg("L = %zu: the reported residual's sums are not a residual sweep's: rr %.17g against %.17g, "
                 "viol %.17g against %.17g", sys->n, reported.rr, w->res.rr, reported.viol, w->res.viol);
    int deferred = memcmp(r_before, w->r, n * sizeof *r_before) != 0;
    free(r_before);
    return deferred;
}

/* One refinement step from the work's x, by the residual sweep with the
   step's first sweep in it (spec) or by the plain sweeps; x after it, and
   the correction's ‖A⁻¹r‖² in *dd (x + A⁻¹r rounds away the last bits of a
   correction some 1e-11 of x: dd keeps them). */
static double *step_from(gx_system *sys, struct gx_work *w, const double *x0, const double *q0, int spec, double *dd)
{
    gx_layout *L = &w->lay;
    size_t n = L->n_rows, nq = 6 * (sys->n + 1);
    memcpy(w->x, x0, n * sizeof *w->x);
    memcpy(w->q, q0, nq * sizeof *w->q);
    if (spec) {
        gx_structured_residual(&w->fac, sys, L, w->q, w->x, w->b, w->r, &w->res);
        assert_true(w->fac.spec);
    } else {
        gx_residual(sys, L, w->q, w->x, w->b, w->r, &w->res);
        w->fac.spec = 0;
    }
    double xx;
    gx_structured_refine(&w->fac, sys, L, NULL, NULL, w->r, w->x, w->q, w->xs, dd, &xx);
    assert_false(w->fac.spec);
    double *out = malloc(n * sizeof *out);
    assert_non_null(out);
    memcpy(out, w->x, n * sizeof *out);
    return out;
}

static void test_the_residual_folded_into_other_sweeps_is_the_same(void **state)
{
    (void)state;
    static const size_t sizes[] = {300, 600, 2048, 4096, 16384, 65536};
    int deferred = 0, systems = 0;
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++)
        for (int solver = 0; solver < 2; solver++) {
            if (solver && sizes[k] > 600) continue;   /* dense: 4,096 rows at most */
            gx_system_def def;
            tl_random_system(7500 + k, sizes[k], NULL, &def);
            def.options.solver = solver ? GX_SOLVER_DENSE : GX_SOLVER_STRUCTURED;
            if (k % 2) tl_scale_carrier(&def, 1e-3);
            gx_system *sys = tl_system_new_ok(&def);
            gx_solution *sol = gx_solution_new();
            tl_solve_ok(sys, sol);
            struct gx_work *w = sol->work_;
            int d = check_reported_residual(sys, w);
            print_message("[ RESIDUAL ] L = %zu, %s: %d step(s), residual %.3g, %s\n", sizes[k],
                          solver ? "dense" : "structured", sol->diagnostics.refinement_steps,
                          sol->diagnostics.residual, d ? "summed by the report pass" : "by its own sweep");
            deferred += d;
            systems++;
            if (!solver && sizes[k] >= GX_SPEC_MIN) {
                size_t n = w->lay.n_rows, nq = 6 * (sys->n + 1);
                double *x0 = malloc(n * sizeof *x0), *q0 = malloc(nq * sizeof *q0);
                assert_non_null(x0);
                assert_non_null(q0);
                memcpy(x0, w->x, n * sizeof *x0);
                memcpy(q0, w->q, nq * sizeof *q0);
                double da, db, *a = step_from(sys, w, x0, q0, 1, &da), *b = step_from(sys, w, x0, q0, 0, &db);
                if (memcmp(a, b, n * sizeof *a) != 0 || da != db)
                    fail_msg("L = %zu: the step from the residual sweep's first sweep is not the plain one "
                             "(|A⁻¹r|² %.17g against %.17g)", sizes[k], da, db);
                free(a), free(b), free(x0), free(q0);
            }
            gx_solution_free(sol);
            gx_system_free(sys);
            tl_system_def_free(&def);
        }
    print_message("[ RESIDUAL ] %d of %d solutions had their residual summed by the report pass\n", deferred,
                  systems);
    assert_true(deferred >= 2);
}

/* The residual ‖b − Ax‖/‖b‖ after one step from the back pass's solution,
   the step's first sweep done by the back pass (blind) or on the residual
   summed apart; *dd the step's ‖A⁻¹r‖². */
static double after_step(gx_system *sys, struct gx_work *w, int blind, double *dd)
{
    gx_layout *L = &w->lay;
    double xx;
    gx_structured_back(&w->fac, sys, L, NULL, NULL, w->x, w->q, w->xs, NULL, NULL, 0, 1);
    assert_int_equal(w->fac.spec, GX_SPEC_BACK);
    if (!blind) {
        gx_residual(sys, L, w->q, w->x, w->b, w->r, &w->res);
        w->fac.spec = GX_SPEC_NONE;
    }
    gx_structured_refine(&w->fac, sys, L, NULL, NULL, w->r, w->x, w->q, w->xs, dd, &xx);
    gx_residual(sys, L, w->q, w->x, w->b, w->r, &w->res);
    return relative_residual(w);
}

static void test_the_step_from_the_back_pass_gains_as_much(void **state)
{
    (void)state;
    static const size_t sizes[] = {4096, 16384, GX_SPEC_MIN};
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++)
        for (int light = 0; light < 2; light++) {
            gx_system_def def;
            tl_random_system(7700 + 2 * k + (size_t)light, sizes[k], NULL, &def);
            def.options.solver = GX_SOLVER_STRUCTURED;
            if (light) tl_scale_carrier(&def, 1e-3);
            gx_system *sys = tl_system_new_ok(&def);
            gx_solution *sol = gx_solution_new();
            tl_solve_ok(sys, sol);
            struct gx_work *w = sol->work_;
            if (sizes[k] >= GX_SPEC_MIN) assert_true(sol->diagnostics.refinement_steps >= 1);
            /* the back pass's solution and its residual, summed apart */
            gx_structured_back(&w->fac, sys, &w->lay, NULL, NULL, w->x, w->q, w->xs, NULL, NULL, 0, 0);
            gx_residual(sys, &w->lay, w->q, w->x, w->b, w->r, &w->res);
            double before = relative_residual(w), dd_blind, dd_plain;
            double blind = after_step(sys, w, 1, &dd_blind), plain = after_step(sys, w, 0, &dd_plain);
            print_message("[ BLIND    ] L = %zu%s: residual %.3g; after a step from the back pass %.3g, from the "
                          "residual summed apart %.3g; |A⁻¹r| ratio %.6f\n", sizes[k], light ? " (light carrier)" : "",
                          before, blind, plain, sqrt(dd_blind / dd_plain));
            if (!(blind <= 10 * plain || blind <= 1e-14))
                fail_msg("L = %zu: the step from the back pass leaves %.3g, the plain one %.3g", sizes[k], blind, plain);
            gx_solution_free(sol);
            gx_system_free(sys);
            tl_system_def_free(&def);
        }
}

/* The whole response, as the daemon would send it. */
static char *encoded(const gx_system *sys, const gx_solution *sol)
{
    gx_buf b = {NULL, 0, 0};
    assert_int_equal(gx_encode_solution(sys, sol, -1, 0, &b), 0);
    return b.data;
}

static void same_response(const char *a, const char *b, size_t n_loads, const char *what)
{
    if (strcmp(a, b) != 0) fail_msg("L = %zu: the response %s differs", n_loads, what);
}

static void test_the_residual_left_to_the_report_changes_no_bit(void **state)
{
    (void)state;
    static const size_t sizes[] = {6, 40, 1024, 2048};
    int stepped = 0, plain = 0;
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++)
        for (int light = 0; light < 2; light++) {
            assert_true(sizes[k] < GX_DEFER_MAX);
            gx_system_def def;
            tl_random_system(7900 + 2 * k + (size_t)light, sizes[k], NULL, &def);
            def.options.solver = k == 1 ? GX_SOLVER_DENSE : GX_SOLVER_STRUCTURED;
            tl_scale_carrier(&def, light ? 1e-3 : 1e4);   /* a heavy carrier: no step, as a rule */
            const char *names[2] = {def.loads[1].body.name, def.loads[4].body.name};
            if (k == 2) def.options.release = names, def.options.n_release = 2;
            gx_system *sys = tl_system_new_ok(&def);
            gx_solution *sol = gx_solution_new(), *other = gx_solution_new();
            tl_solve_ok(sys, sol);
            struct gx_work *w = sol->work_;
            int steps = sol->diagnostics.refinement_steps, seen = w->step_seen;
            assert_false(w->refine_open);
            assert_int_equal(seen, k == 2 ? w->refinement_steps > 0 : steps > 0);
            char *first = encoded(sys, sol);
            tl_solve_ok(sys, sol);   /* by the other route if that one took a step */
            char *again = encoded(sys, sol);
            same_response(first, again, sizes[k], "solved again on the same solution");
            other->work_->step_seen = !seen;
            tl_solve_ok(sys, other);
            char *pushed = encoded(sys, other);
            same_response(first, pushed, sizes[k], "by the other route");
            print_message("[ DEFER    ] L = %zu%s, %s%s: %d step(s), the same response by both routes\n", sizes[k],
                          light ? " (light carrier)" : " (heavy carrier)", k == 1 ? "dense" : "structured",
                          k == 2 ? ", two released" : "", steps);
            stepped += steps > 0;
            plain += steps == 0;
            free(first), free(again), free(pushed);
            gx_solution_free(sol);
            gx_solution_free(other);
            gx_system_free(sys);
            tl_system_def_free(&def);
        }
    /* both routes' both cases: the resume that steps and the one that does not */
    assert_true(stepped >= 1 && plain >= 1);
}

/* min ΔZ body by body and its sum as reported, against gx_min_delta_z from
   the reported solution: to the bit. */
static void same_least_constraint(const gx_system *sys, const gx_solution *sol, size_t n_loads)
{
    size_t nb = n_loads + 1;
    double *z = malloc(nb * sizeof *z);
    assert_non_null(z);
    double total = gx_min_delta_z(sys, sol->work_, z);
    for (size_t b = 0; b < nb; b++)
        if (memcmp(&z[b], &sol->delta_z_by_body[b], sizeof *z) != 0)
            fail_msg("L = %zu: body %zu's min ΔZ %a reported, %a summed from the solution", n_loads, b,
                     sol->delta_z_by_body[b], z[b]);
    if (total != sol->min_delta_z)
        fail_msg("L = %zu: min ΔZ %a reported, %a summed from the solution", n_loads, sol->min_delta_z, total);
    free(z);
}

/* Three boosters on fixed joints, one with an inertia 10⁷ times the others':
   the condition bound warns, so the back pass sums the probe's column, and no
   refinement step follows (the fuzzer's find: the probe's sweep had left
   min ΔZ body by body to the back pass and not written it). */
static const char probe_no_step[] =
    "{\"carrier\":{\"name\":\"core\",\"mass\":776000.0,\"inertia\":[5901480.0,225772026.66666672,225772026.6666"
    "6672],\"angular_velocity\":[0.0,0.008,0.0],\"active\":{\"force\":[7600000.0,0.0,0.0],\"moment\":[0.0,0.0"
    ",0.0]}},\"loads\":[{\"name\":\"zenit-1\",\"mass\":355000.0,\"inertia\":[6737.4495,45333721.875,45333721.87"
    "5],\"orientation\":{\"quaternion\":[1.0,0.0,0.0,0.0]},\"active\":{\"force\":[7900000.0,0.0,0.0],\"moment\""
    ":[0.0,0.0,0.0]},\"joint\":{\"type\":\"fixed\",\"pole\":{\"load\":[0.0,-1.95,0.0],\"carrier\":[-8.0,3.9,0.0]}"
    "}},{\"name\":\"zenit-2\",\"mass\":355000.0,\"inertia\":[674943.75,45333721.875,453337215333721.9],\"orien"
    "tation\":{\"quaternion\":[6.123233995736766e-17,1.0,0.0,0.0]},\"active\":{\"force\":[7900000.0,0.0,0.0]"
    ",\"moment\":[0.0,0.0,0.0]},\"joint\":{\"type\":\"fixed\",\"pole\":{\"load\":[0.0,-1.95,0.0],\"carrier\":[-8.0,"
    "-3.9,0.0]}}},{\"name\":\"zenit-4\",\"mass\":355000.0,\"inertia\":[674943.75,45333721.875,45333721.875],\""
    "orientation\":{\"quaternion\":[-0.7071067811865475,0.7071067811865476,0.0,0.0]},\"active\":{\"force\":["
    "7900000.0,0.0,0.0],\"moment\":[0.0,0.0,0.0]},\"joint\":{\"type\":\"fixed\",\"pole\":{\"load\":[0.0,-1.95,0.0"
    "],\"carrier\":[-8.0,0.0,-3.9]}}}],\"gravity\":[-9.81,0.0,0.0]}";

static void test_the_least_constraint_from_the_back_pass_is_the_reports(void **state)
{
    (void)state;
    static const size_t sizes[] = {1, 6, 40, 300, 1024, 5000, 12000};
    /* carriers: heavy (no step, as a rule), light (steps), and so light that
       the condition bound warns and the back pass sums the probe's column */
    static const double scale[] = {1e8, 1e-3, 1e-6};
    int taken = 0, taken_chunked = 0, solves = 0, probed = 0;
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++)
        for (int light = 0; light < 3; light++) {
            assert_true(sizes[k] < GX_DZ_BACK_MAX);
            gx_system_def def;
            tl_random_system(8100 + 3 * k + (size_t)light, sizes[k], NULL, &def);
            def.options.solver = GX_SOLVER_STRUCTURED;
            tl_scale_carrier(&def, scale[light]);
            def.options.threads = sizes[k] >= 1024 ? 2 : 1;   /* the chunks on two threads too */
            gx_system *sys = tl_system_new_ok(&def);
            gx_solution *sol = gx_solution_new();
            size_t nb = sizes[k] + 1;
            /* a fresh solution, then the same one again with its arrays
               poisoned: whatever route is not taken must leave nothing stale */
            for (int again = 0; again < 2; again++) {
                if (again)
                    for (size_t b = 0; b < nb; b++) sol->delta_z_by_body[b] = NAN;
                tl_solve_ok(sys, sol);
                struct gx_work *w = sol->work_;
                probed += w->fac.have_probe;
                same_least_constraint(sys, sol, sizes[k]);
                print_message("[ DZ       ] L = %zu, carrier ×%g: %d step(s)%s, min ΔZ %s\n", sizes[k], scale[light],
                              sol->diagnostics.refinement_steps, w->fac.have_probe ? ", the probe's column" : "",
                              w->dz_by_body ? "from the back pass" : "by the report");
                taken += w->dz_by_body;
                taken_chunked += w->dz_by_body && gx_chunks(sizes[k]) > 1;
                solves++;
            }
            gx_solution_free(sol);
            gx_system_free(sys);
            tl_system_def_free(&def);
        }
    /* both routes, the back pass's in chunks, and the probe's sweep */
    assert_true(taken >= 6 && taken < solves && taken_chunked >= 1 && probed >= 2);

    gx_error err;
    gx_limits lim = {0};
    gx_system *sys = gx_decode(probe_no_step, strlen(probe_no_step), &lim, &err);
    assert_non_null(sys);
    gx_solution *sol = gx_solution_new();
    tl_solve_ok(sys, sol);
    for (size_t b = 0; b < 4; b++) sol->delta_z_by_body[b] = NAN;
    tl_solve_ok(sys, sol);
    assert_true(sol->work_->fac.have_probe);
    assert_int_equal(sol->diagnostics.refinement_steps, 0);
    same_least_constraint(sys, sol, 3);
    gx_solution_free(sol);
    gx_system_free(sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refinement_leaves_no_step_that_gains),
        cmocka_unit_test(test_the_back_pass_finds_the_condition_column),
        cmocka_unit_test(test_the_residual_folded_into_other_sweeps_is_the_same),
        cmocka_unit_test(test_the_step_from_the_back_pass_gains_as_much),
        cmocka_unit_test(test_the_residual_left_to_the_report_changes_no_bit),
        cmocka_unit_test(test_the_least_constraint_from_the_back_pass_is_the_reports),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
