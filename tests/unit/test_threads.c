/* options.threads (lib/par.c): a structured solve shares its sweeps over the
   loads out in chunks (gx_chunk_loads) and sums chunk by chunk in order, so
   its answers must not depend on the number of threads, to the bit: every
   reported number of the solution, friction history and separation
   included, on 1, 2 and 3 threads, on systems past GX_PAR_MIN and past
   GX_SPEC_MIN loads (where the back pass runs the refinement's first sweep).
   The chunks' pairwise sums must also be those of one pass over all the
   loads, to the bit, where each load takes a term (the carrier's
   acceleration). */
#include "testlib.h"
#include "internal.h"
#include "pole.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define SAME(a, b, what) same_bits(&(a), &(b), sizeof(a), what, __LINE__)

static void same_bits(const void *a, const void *b, size_t n, const char *what, int line)
{
    if (memcmp(a, b, n) == 0) return;
    fail_msg("%s differs between thread counts (line %d)", what, line);
}

static void same_motion(const gx_motion *a, const gx_motion *b, size_t n)
{
    SAME(a->carrier, b->carrier, "carrier's accelerations");
    for (size_t i = 0; i < n; i++) SAME(a->loads[i], b->loads[i], "a load's accelerations");
}

static void same_joints(const gx_joint_result *a, const gx_joint_result *b, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        SAME(a[k].load, b[k].load, "joint order");
        SAME(a[k].force, b[k].force, "force");
        SAME(a[k].moment, b[k].moment, "moment");
        SAME(a[k].force_load_axes, b[k].force_load_axes, "force in load axes");
        /* (only the first n_translation, n_rotation are set) */
        assert_int_equal(a[k].n_translation, b[k].n_translation);
        assert_int_equal(a[k].n_rotation, b[k].n_rotation);
        same_bits(a[k].multipliers_translation, b[k].multipliers_translation,
                  (size_t)a[k].n_translation * sizeof(double), "multipliers", __LINE__);
        same_bits(a[k].multipliers_rotation, b[k].multipliers_rotation, (size_t)a[k].n_rotation * sizeof(double),
                  "multipliers", __LINE__);
        SAME(a[k].friction_force, b[k].friction_force, "friction force");
        SAME(a[k].friction_moment, b[k].friction_moment, "friction moment");
        SAME(a[k].state, b[k].state, "friction state");
    }
}

static void same_friction(const gx_friction_report *a, const gx_friction_report *b, size_t joints)
{
    SAME(a->iterations, b->iterations, "friction iterations");
    SAME(a->rounds, b->rounds, "friction rounds");
    SAME(a->converged, b->converged, "friction convergence");
    assert_int_equal(a->n_history, b->n_history);
    for (size_t k = 0; k < a->n_history; k++) {
        SAME(a->history[k].relative_change, b->history[k].relative_change, "history's change");
        SAME(a->history[k].min_delta_z, b->history[k].min_delta_z, "history's min ΔZ");
        for (size_t j = 0; j < joints; j++) SAME(a->history[k].joints[j], b->history[k].joints[j], "history's joint");
    }
}

static void same_solution(const gx_solution *a, const gx_solution *b, size_t n)
{
    assert_int_equal(a->n_joints, b->n_joints);
    same_joints(a->joints, b->joints, a->n_joints);
    same_motion(&a->accelerations, &b->accelerations, n);
    SAME(a->min_delta_z, b->min_delta_z, "min ΔZ");
    for (size_t i = 0; i <= n; i++) SAME(a->delta_z_by_body[i], b->delta_z_by_body[i], "ΔZ of a body");
    const gx_diagnostics *da = &a->diagnostics, *db = &b->diagnostics;
    SAME(da->half_b_Ainv_b, db->half_b_Ainv_b, "½ bᵀA⁻¹b");
    SAME(da->half_x_A_x, db->half_x_A_x, "½ xᵀAx");
    SAME(da->residual, db->residual, "residual");
    SAME(da->constraint_violation, db->constraint_violation, "constraint violation");
    SAME(da->condition_estimate, db->condition_estimate, "condition estimate");
    SAME(da->backward_error, db->backward_error, "backward error");
    SAME(da->smallest_pivot, db->smallest_pivot, "smallest pivot");
    SAME(da->refinement_steps, db->refinement_steps, "refinement steps");
    same_friction(&a->friction, &b->friction, a->n_joints);
    assert_int_equal(a->n_warnings, b->n_warnings);
    assert_int_equal(a->has_separation, b->has_separation);
    if (!a->has_separation) return;
    const gx_separation *sa = &a->separation, *sb = &b->separation;
    assert_int_equal(sa->n_joints_after, sb->n_joints_after);
    same_joints(sa->joints_after, sb->joints_after, sa->n_joints_after);
    same_motion(&sa->accelerations_after, &sb->accelerations_after, n);
    SAME(sa->delta_s, sb->delta_s, "ΔS");
    SAME(sa->min_delta_z_after, sb->min_delta_z_after, "min ΔZ after release");
    same_friction(&sa->friction_after, &sb->friction_after, sa->n_joints_after);
}

typedef struct case_def {
    uint64_t seed;
    size_t loads;
    double p_friction;
    size_t released;   /* every so many loads released, or none */
} case_def;

static void threads_agree(const case_def *cd)
{
    tl_system_opts o;
    tl_system_opts_default(&o);
    o.p_friction = cd->p_friction;
    gx_system_def def;
    tl_random_system(cd->seed, cd->loads, &o, &def);
    def.options.solver = GX_SOLVER_STRUCTURED;
    const char **names = NULL;
    if (cd->released) {
        names = calloc(cd->loads / cd->released + 1, sizeof *names);
        for (size_t i = 0; i < cd->loads; i += cd->released) names[def.options.n_release++] = def.loads[i].body.name;
        def.options.release = names;
    }
    static const unsigned counts[] = {1, 2, 3};
    gx_solution *sol[3];
    for (int t = 0; t < 3; t++) {
        def.options.threads = counts[t];
        gx_system *sys = tl_system_new_ok(&def);
        sol[t] = gx_solution_new();
        tl_solve_ok(sys, sol[t]);
        /* a second solve on the same solution: the workers kept, the sums the
           same; after a pause, so that they have gone to sleep and are woken */
        nanosleep(&(struct timespec){0, 20 * 1000 * 1000}, NULL);
        tl_solve_ok(sys, sol[t]);
        assert_int_equal(sol[t]->diagnostics.threads, (int)counts[t]);
        if (t) same_solution(sol[0], sol[t], cd->loads);
        gx_system_free(sys);
    }
    printf("  %zu loads%s%s: the same on 1, 2 and 3 threads (residual %.2e, %d refinement steps)\n", cd->loads,
           cd->p_friction > 0 ? ", friction" : "", cd->released ? ", released" : "", sol[0]->diagnostics.residual,
           sol[0]->diagnostics.refinement_steps);
    for (int t = 0; t < 3; t++) gx_solution_free(sol[t]);
    free(names);
    tl_system_def_free(&def);
}

static void test_the_answers_do_not_depend_on_the_threads(void **state)
{
    (void)state;
    static const case_def cases[] = {
        {15, GX_PAR_MIN, 0.0, 0},
        {16, 1000, 0.3, 0},
        {17, 2500, 0.0, 3},
        {11, 16384 + 1000, 0.0, 0},
        {12, GX_SPEC_MIN + 3 * GX_CHUNK_MAX + 17, 0.0, 0},
        {13, 16384 + 123, 0.3, 0},
        {14, 16384 + GX_CHUNK_MAX, 0.0, 7},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) threads_agree(&cases[k]);
}

/* Below GX_PAR_MIN loads a solve stays on the caller's thread. */
static void test_small_systems_stay_on_one_thread(void **state)
{
    (void)state;
    gx_system_def def;
    tl_random_system(5, GX_PAR_MIN - 1, NULL, &def);
    def.options.threads = GX_THREADS_AUTO;
    gx_system *sys = tl_system_new_ok(&def);
    gx_solution *sol = gx_solution_new();
    tl_solve_ok(sys, sol);
    assert_int_equal(sol->diagnostics.threads, 1);
    assert_null(sol->work_->par.pool);
    gx_solution_free(sol);
    gx_system_free(sys);
    tl_system_def_free(&def);
}

/* A joint block that cannot be factored in a middle chunk: the solve is
   refused at the first such load whatever the threads, the chunks after it
   still laid out within the rows (on one thread each chunk starts where the
   one before stopped), and the solution serves the next system. */
static void test_a_bad_block_in_a_middle_chunk_is_refused(void **state)
{
    (void)state;
    gx_system_def def;
    tl_random_system(21, 300, NULL, &def);
    def.options.solver = GX_SOLVER_STRUCTURED;
    for (unsigned t = 1; t <= 2; t++) {
        def.options.threads = t;
        gx_system *good = tl_system_new_ok(&def);
        gx_system *sys = tl_system_new_ok(&def);
        size_t first = SIZE_MAX;
        for (size_t i = 150; i < sys->n; i++) {
            gx_load *ld = &sys->loads[i];
            ld->m = ld->I[0] = ld->I[4] = NAN;   /* the block's pivots: not finite */
            if (first == SIZE_MAX && ld->nfv + ld->nfw > 0) first = i;
        }
        assert_true(first != SIZE_MAX);
        gx_solution *sol = gx_solution_new();
        gx_error err;
        assert_int_equal(gx_solve(sys, sol, &err), GX_ILL_CONDITIONED);
        char ptr[64];
        snprintf(ptr, sizeof ptr, "/loads/%zu/joint", first);
        if (strcmp(err.pointer, ptr)) fail_msg("refused at %s (%s), not %s", err.pointer, err.message, ptr);
        tl_solve_ok(good, sol);
        assert_int_equal(sol->n_joints, 300);
        gx_solution_free(sol);
        gx_system_free(sys);
        gx_system_free(good);
    }
    tl_system_def_free(&def);
}

/* gx_ps_add_block (the factor's lanes hand their sums over as blocks): a
   block joins whatever the block in progress holds, which is closed, not
   lost; and blocks and terms mixed sum as one pass would (integers: exact). */
static void test_blocks_join_the_pairwise_sums(void **state)
{
    (void)state;
    for (int before = 0; before < 3 * GX_PS_BLOCK; before += 7) {
        gx_psum p;
        gx_ps_init(&p, 6);
        double want[6] = {0, 0, 0, 0, 0, 0};
        long t = 1;
        for (int round = 0; round < 40; round++) {
            for (int i = 0; i < before + round % 5; i++, t++) {
                for (int k = 0; k < 6; k++) {
                    p.cur[k] += (double)(t * (k + 1));
                    want[k] += (double)(t * (k + 1));
                }
                gx_ps_next(&p);
            }
            double blk[6];
            for (int k = 0; k < 6; k++) {
                blk[k] = (double)(1000 * round + k);
                want[k] += blk[k];
            }
            gx_ps_add_block(&p, blk);
        }
        double got[6];
        gx_ps_total(&p, got);
        for (int k = 0; k < 6; k++)
            if (got[k] != want[k]) fail_msg("%d terms before each block: sum %d is %.17g, not %.17g", before, k, got[k], want[k]);
    }
}

/* gx_cs_sum over chunks of gx_psum totals against gx_psum over every term at once. */
static void test_chunked_pairwise_sums_are_the_single_pass(void **state)
{
    (void)state;
    tl_rng r;
    tl_rng_seed(&r, 77);
    static const size_t sizes[] = {1, GX_CHUNK_MIN - 1, GX_CHUNK_MIN, GX_CHUNK_MIN + 1, 1000, 4096, 5000,
                                   GX_CHUNKS_WANTED * GX_CHUNK_MAX - 1, GX_CHUNKS_WANTED * GX_CHUNK_MAX,
                                   11 * GX_CHUNK_MAX + 333, 64 * GX_CHUNK_MAX + 5};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        size_t n = sizes[s], nc = gx_chunks(n);
        double *v = malloc(6 * n * sizeof *v);
        for (size_t k = 0; k < 6 * n; k++) v[k] = tl_normal(&r) * exp(tl_uniform(&r, -20, 20));
        gx_par par = {0};
        assert_int_equal(gx_par_reserve(&par, n), 0);
        gx_psum all;
        gx_ps_init(&all, 6);
        for (size_t c = 0; c < nc; c++) {
            gx_psum p;
            gx_ps_init(&p, 6);
            size_t i0, i1;
            gx_chunk_bounds(n, c, &i0, &i1);
            for (size_t i = i0; i < i1; i++) {
                for (int k = 0; k < 6; k++) {
                    p.cur[k] += v[6 * i + k];
                    all.cur[k] += v[6 * i + k];
                }
                gx_ps_next(&p);
                gx_ps_next(&all);
            }
            gx_ps_total(&p, (double *)gx_part(&par, c));
        }
        double one[6], chunked[6];
        gx_ps_total(&all, one);
        gx_cs_sum(&par, nc, 0, 6, chunked);
        assert_memory_equal(one, chunked, sizeof one);
        gx_par_free(&par);
        free(v);
    }
}

/* The chunks cover the loads in order, each a power of two of loads from
   GX_CHUNK_MIN to GX_CHUNK_MAX and a multiple of GX_PS_BLOCK (a subtree of
   the pairwise sums), GX_CHUNKS_WANTED of them or more where they are larger
   than the least, and no larger chunk would leave that many. */
static void test_the_chunks_grow_with_the_system(void **state)
{
    (void)state;
    static const size_t sizes[] = {1, 127, 128, 129, 255, 256, 1000, 2048, 2049, 4096, 16383, 16384, 30000,
                                   65535, 65536, 65537, 1000000};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        size_t n = sizes[s], k = gx_chunk_loads(n), nc = gx_chunks(n);
        assert_true(k >= GX_CHUNK_MIN && k <= GX_CHUNK_MAX);
        assert_int_equal(k & (k - 1), 0);
        assert_int_equal(k % GX_PS_BLOCK, 0);
        if (k > GX_CHUNK_MIN) assert_true(n >= GX_CHUNKS_WANTED * k);
        if (k < GX_CHUNK_MAX) assert_true(n < GX_CHUNKS_WANTED * 2 * k);
        assert_int_equal(nc, n <= GX_CHUNK_MIN ? 1 : (n + k - 1) / k);
        size_t next = 0;
        for (size_t c = 0; c < nc; c++) {
            assert_int_equal(gx_chunk_start(n, c), next);
            next = gx_chunk_end(n, c);
            assert_true(next > gx_chunk_start(n, c) || n == 0);
        }
        assert_int_equal(next, n);
    }
    assert_int_equal(gx_chunk_loads(256), 128);
    assert_int_equal(gx_chunk_loads(4096), 256);
    assert_int_equal(gx_chunk_loads(16384), 1024);
    assert_int_equal(gx_chunk_loads(1000000), 4096);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_answers_do_not_depend_on_the_threads),
        cmocka_unit_test(test_small_systems_stay_on_one_thread),
        cmocka_unit_test(test_chunked_pairwise_sums_are_the_single_pass),
        cmocka_unit_test(test_blocks_join_the_pairwise_sums),
        cmocka_unit_test(test_the_chunks_grow_with_the_system),
        cmocka_unit_test(test_a_bad_block_in_a_middle_chunk_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
