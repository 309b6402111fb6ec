/* The independent route (physics.md §3, §7): the full KKT system
   [M −Jᵀ; J 0][q̈; λ] = [M a; −c], built by the test from the description
   (testlib's own model, own bases of the held directions) and solved with
   LAPACK, against gx_solve with each solver. Reactions R_i, M_i in carrier and
   load axes and the accelerations (own axes) must agree to 1e-10 of the case's
   scale; dense and structured to 1e-12 when the condition estimate is < 1e4. */
#include "testlib.h"

#include <lapacke.h>
#undef I /* <complex.h>, from lapacke.h */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_SYSTEMS 320
#define KKT_RTOL 1e-10
#define SOLVERS_RTOL 1e-12

typedef struct agreement {
    double force, moment, accel;    /* largest relative disagreement over the suite */
} agreement;

static double worst3(const agreement *a)
{
    double w = a->force;
    if (a->moment > w) w = a->moment;
    if (a->accel > w) w = a->accel;
    return w;
}

static size_t loads_of(uint64_t seed) { return 1 + (size_t)(seed % 8); }

/* The reference answer of one case in the forms the library reports them. */
typedef struct reference {
    size_t n;
    double *q;                      /* 6(n+1), carrier coordinates */
    double *R, *M;                  /* 3n, carrier axes */
    double *R_load, *M_load;        /* 3n, load axes */
    double *acc_own;                /* 6(n+1): each body's accelerations in its own axes */
    double force_scale, moment_scale, accel_scale;
} reference;

static void reference_build(reference *ref, const tl_model *m)
{
    size_t n = m->n;
    ref->n = n;
    ref->q = calloc(6 * (n + 1), sizeof(double));
    ref->acc_own = calloc(6 * (n + 1), sizeof(double));
    ref->R = calloc(3 * n, sizeof(double));
    ref->M = calloc(3 * n, sizeof(double));
    ref->R_load = calloc(3 * n, sizeof(double));
    ref->M_load = calloc(3 * n, sizeof(double));
    assert_non_null(ref->q);
    assert_int_equal(tl_kkt_solve(m, ref->q, NULL, ref->R, ref->M), 0);
    for (size_t b = 0; b <= n; b++)
        for (int h = 0; h < 2; h++) tl_mat_vec(ref->acc_own + 6 * b + 3 * h, m->body[b].C, ref->q + 6 * b + 3 * h);
    for (size_t i = 0; i < n; i++) {
        tl_mat_vec(ref->R_load + 3 * i, m->body[1 + i].C, ref->R + 3 * i);
        tl_mat_vec(ref->M_load + 3 * i, m->body[1 + i].C, ref->M + 3 * i);
    }
    ref->force_scale = tl_maxabs(ref->R, 3 * n);
    /* ball joints have no couple: moments are measured against force × 1 m too */
    ref->moment_scale = fmax(tl_maxabs(ref->M, 3 * n), ref->force_scale * 1.0);
    ref->accel_scale = tl_maxabs(ref->acc_own, 6 * (n + 1));
    if (ref->force_scale == 0) ref->force_scale = 1;
    if (ref->moment_scale == 0) ref->moment_scale = 1;
    if (ref->accel_scale == 0) ref->accel_scale = 1;
}

static void reference_free(reference *ref)
{
    free(ref->q); free(ref->acc_own); free(ref->R); free(ref->M); free(ref->R_load); free(ref->M_load);
}

static double max_diff(const double *a, const double *b, int n)
{
    double d = 0;
    for (int k = 0; k < n; k++) d = fmax(d, fabs(a[k] - b[k]));
    return d;
}

/* Compare one solution with the reference; fold its disagreement into *worst. */
static void compare_with_reference(const gx_solution *sol, const reference *ref, uint64_t seed, agreement *worst)
{
    char label[128];
    assert_int_equal(sol->n_joints, ref->n);
    agreement a = {0, 0, 0};
    for (size_t i = 0; i < ref->n; i++) {
        const gx_joint_result *jr = &sol->joints[i];
        assert_int_equal(jr->load, i);
        a.force = fmax(a.force, max_diff(jr->force, ref->R + 3 * i, 3) / ref->force_scale);
        a.force = fmax(a.force, max_diff(jr->force_load_axes, ref->R_load + 3 * i, 3) / ref->force_scale);
        a.moment = fmax(a.moment, max_diff(jr->moment, ref->M + 3 * i, 3) / ref->moment_scale);
        a.moment = fmax(a.moment, max_diff(jr->moment_load_axes, ref->M_load + 3 * i, 3) / ref->moment_scale);
    }
    a.accel = fmax(max_diff(sol->accelerations.carrier.linear, ref->acc_own, 3),
                   max_diff(sol->accelerations.carrier.angular, ref->acc_own + 3, 3));
    for (size_t i = 0; i < ref->n; i++) {
        a.accel = fmax(a.accel, max_diff(sol->accelerations.loads[i].linear, ref->acc_own + 6 * (1 + i), 3));
        a.accel = fmax(a.accel, max_diff(sol->accelerations.loads[i].angular, ref->acc_own + 6 * (1 + i) + 3, 3));
    }
    a.accel /= ref->accel_scale;
    snprintf(label, sizeof label, "seed %llu (L=%zu, %s): reactions vs KKT, relative", (unsigned long long)seed,
             ref->n, gx_solver_name(sol->diagnostics.solver));
    assert_close_msg(a.force, 0.0, 0.0, KKT_RTOL, label);
    assert_close_msg(a.moment, 0.0, 0.0, KKT_RTOL, label);
    snprintf(label, sizeof label, "seed %llu (L=%zu, %s): accelerations vs KKT, relative",
             (unsigned long long)seed, ref->n, gx_solver_name(sol->diagnostics.solver));
    assert_close_msg(a.accel, 0.0, 0.0, KKT_RTOL, label);
    worst->force = fmax(worst->force, a.force);
    worst->moment = fmax(worst->moment, a.moment);
    worst->accel = fmax(worst->accel, a.accel);
}

static void kkt_suite(gx_solver_kind solver)
{
    agreement worst = {0, 0, 0};
    gx_solution *sol = gx_solution_new();
    assert_non_null(sol);
    int joints_seen[GX_JOINT_TYPE_COUNT] = {0};
    for (uint64_t seed = 1; seed <= N_SYSTEMS; seed++) {
        gx_system_def def;
        tl_random_system(seed, loads_of(seed), NULL, &def);
        def.options.solver = solver;
        tl_model model;
        tl_model_build(&model, &def);
        reference ref;
        reference_build(&ref, &model);
        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        assert_int_equal(sol->diagnostics.solver, solver);
        compare_with_reference(sol, &ref, seed, &worst);
        for (size_t i = 0; i < def.n_loads; i++) joints_seen[def.loads[i].joint.type]++;
        gx_system_free(sys);
        reference_free(&ref);
        tl_model_free(&model);
        tl_system_def_free(&def);
    }
    for (int t = 0; t < GX_JOINT_TYPE_COUNT; t++) assert_true(joints_seen[t] > 0);
    gx_solution_free(sol);
    printf("[ KKT      ] %s solver, %d systems: largest disagreement with the KKT route, relative to the case's "
           "scale: forces %.3g, moments %.3g, accelerations %.3g (worst %.3g)\n",
           gx_solver_name(solver), N_SYSTEMS, worst.force, worst.moment, worst.accel, worst3(&worst));
}

static void test_dense_solver_agrees_with_the_kkt_system(void **state)
{
    (void)state;
    kkt_suite(GX_SOLVER_DENSE);
}

static void test_structured_solver_agrees_with_the_kkt_system(void **state)
{
    (void)state;
    kkt_suite(GX_SOLVER_STRUCTURED);
}

/* The reference checked on its own before it judges the library: its q̈ keeps
   the test's constraint rows (J q̈ + c = 0) and with its λ every body obeys
   Newton–Euler, M(q̈ − a) = Jᵀλ. */
static void test_kkt_reference_satisfies_newton_euler_and_the_constraints(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 40; seed++) {
        gx_system_def def;
        tl_random_system(1000 + seed, loads_of(seed), NULL, &def);
        tl_model m;
        tl_model_build(&m, &def);
        size_t nq = 6 * (m.n + 1);
        double *q = calloc(nq, sizeof *q), *lam = calloc(m.rows, sizeof *lam), *J, *c;
        assert_int_equal(tl_kkt_solve(&m, q, lam, NULL, NULL), 0);
        tl_model_jacobian(&m, &J, &c);
        /* J q + c = 0 */
        double cscale = tl_maxabs(c, m.rows) + 1.0;
        for (size_t r = 0; r < m.rows; r++) {
            double s = c[r];
            for (size_t k = 0; k < nq; k++) s += J[r * nq + k] * q[k];
            assert_close_msg(s, 0.0, 0.0, 1e-11 * cscale * (1.0 + tl_maxabs(q, nq)), "constraint row of the KKT q");
        }
        /* M (q − a) = Jᵀ λ, body by body */
        for (size_t b = 0; b <= m.n; b++) {
            const tl_body *B = &m.body[b];
            double lhs[6], rhs[6] = {0, 0, 0, 0, 0, 0}, dw[3];
            for (int k = 0; k < 3; k++) {
                lhs[k] = B->m * (q[6 * b + k] - B->a_lin[k]);
                dw[k] = q[6 * b + 3 + k] - B->a_ang[k];
            }
            tl_mat_vec(lhs + 3, B->inertia, dw);
            for (size_t r = 0; r < m.rows; r++)
                for (int k = 0; k < 6; k++) rhs[k] += J[r * nq + 6 * b + k] * lam[r];
            assert_vec_close_msg(lhs, rhs, 6, 1e-11, 1e-11 * tl_maxabs(lam, m.rows), "Newton-Euler of a body");
        }
        free(q); free(lam); free(J); free(c);
        tl_model_free(&m);
        tl_system_def_free(&def);
    }
}

static void test_dense_and_structured_solvers_agree(void **state)
{
    (void)state;
    gx_solution *sd = gx_solution_new(), *ss = gx_solution_new();
    double worst = 0.0;
    int compared = 0;
    for (uint64_t seed = 1; seed <= N_SYSTEMS; seed++) {
        gx_system_def def;
        tl_random_system(seed, loads_of(seed), NULL, &def);
        def.options.solver = GX_SOLVER_DENSE;
        gx_system *sysd = tl_system_new_ok(&def);
        def.options.solver = GX_SOLVER_STRUCTURED;
        gx_system *syss = tl_system_new_ok(&def);
        tl_solve_ok(sysd, sd);
        tl_solve_ok(syss, ss);
        /* the dense solver's estimate is LAPACK's dpocon; the structured one is an
           O(L) upper bound that may overshoot: gate on the former */
        if (sd->diagnostics.condition_estimate < 1e4) {
            size_t n = def.n_loads;
            double fs = 0, ms = 0, df = 0, dm = 0, as = 0, da = 0;
            for (size_t i = 0; i < n; i++) {
                fs = fmax(fs, tl_maxabs(sd->joints[i].force, 3));
                ms = fmax(ms, tl_maxabs(sd->joints[i].moment, 3));
                df = fmax(df, max_diff(sd->joints[i].force, ss->joints[i].force, 3));
                dm = fmax(dm, max_diff(sd->joints[i].moment, ss->joints[i].moment, 3));
                as = fmax(as, fmax(tl_maxabs(sd->accelerations.loads[i].linear, 3),
                                   tl_maxabs(sd->accelerations.loads[i].angular, 3)));
                da = fmax(da, fmax(max_diff(sd->accelerations.loads[i].linear, ss->accelerations.loads[i].linear, 3),
                                   max_diff(sd->accelerations.loads[i].angular, ss->accelerations.loads[i].angular,
                                            3)));
            }
            as = fmax(as, fmax(tl_maxabs(sd->accelerations.carrier.linear, 3),
                               tl_maxabs(sd->accelerations.carrier.angular, 3)));
            da = fmax(da, fmax(max_diff(sd->accelerations.carrier.linear, ss->accelerations.carrier.linear, 3),
                               max_diff(sd->accelerations.carrier.angular, ss->accelerations.carrier.angular, 3)));
            ms = fmax(ms, fs);
            double rel = fmax(df / (fs > 0 ? fs : 1), fmax(dm / (ms > 0 ? ms : 1), da / (as > 0 ? as : 1)));
            char label[96];
            snprintf(label, sizeof label, "seed %llu: dense vs structured, relative", (unsigned long long)seed);
            assert_close_msg(rel, 0.0, 0.0, SOLVERS_RTOL, label);
            assert_close_msg(sd->min_delta_z, ss->min_delta_z, SOLVERS_RTOL, 0.0, label);
            worst = fmax(worst, rel);
            compared++;
        }
        gx_system_free(sysd);
        gx_system_free(syss);
        tl_system_def_free(&def);
    }
    assert_true(compared >= N_SYSTEMS / 2);
    gx_solution_free(sd);
    gx_solution_free(ss);
    printf("[ KKT      ] dense vs structured over %d systems with a (dense) condition estimate < 1e4: largest relative "
           "difference %.3g\n",
           compared, worst);
}

/* ‖A‖₁‖A⁻¹‖₁ of the dense solver's A (options.include_matrix), A⁻¹ by LAPACK. */
static double exact_condition(const gx_solution *sol)
{
    size_t n = sol->matrix_n;
    double *A = malloc(n * n * sizeof *A);
    assert_non_null(A);
    memcpy(A, sol->matrix_A, n * n * sizeof *A);
    double anorm = 0, inorm = 0;
    for (size_t c = 0; c < n; c++) {
        double s = 0;
        for (size_t r = 0; r < n; r++) s += fabs(A[r * n + c]);
        anorm = fmax(anorm, s);
    }
    assert_int_equal(LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n), 0);
    assert_int_equal(LAPACKE_dpotri(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n), 0);
    for (size_t c = 0; c < n; c++) {
        double s = 0;
        for (size_t r = 0; r < n; r++) s += fabs(r >= c ? A[r * n + c] : A[c * n + r]);
        inorm = fmax(inorm, s);
    }
    free(A);
    return anorm * inorm;
}

/* The structured solver's O(L) condition estimate is a bound; where the bound
   would warn it is sharpened (a unit column of A⁻¹, then Hager's method, both
   lower bounds of ‖A⁻¹‖₁, times a bound of ‖A‖₁). On light carriers, where the
   bound warns, it must neither hide the ill-conditioning (not far below the
   exact ‖A‖₁‖A⁻¹‖₁) nor cry wolf (not far above it). */
static void test_structured_condition_estimate_is_near_the_exact_one(void **state)
{
    (void)state;
    gx_solution *sd = gx_solution_new(), *ss = gx_solution_new();
    double lo = INFINITY, hi = 0;
    int sharpened = 0;
    for (uint64_t seed = 1; seed <= 60; seed++) {
        gx_system_def def;
        tl_random_system(seed, 4 + (size_t)(seed % 29), NULL, &def);
        tl_scale_carrier(&def, 1e-6);   /* the coupling term dominates A */
        def.options.solver = GX_SOLVER_DENSE;
        def.options.include_matrix = 1;
        gx_system *sysd = tl_system_new_ok(&def);
        def.options.solver = GX_SOLVER_STRUCTURED;
        def.options.include_matrix = 0;
        gx_system *syss = tl_system_new_ok(&def);
        tl_solve_ok(sysd, sd);
        tl_solve_ok(syss, ss);
        double kappa = exact_condition(sd), est = ss->diagnostics.condition_estimate;
        char label[96];
        snprintf(label, sizeof label, "seed %llu: estimate %.3g, exact %.3g", (unsigned long long)seed, est, kappa);
        if (!(est >= kappa / 10 && est <= kappa * 10)) fail_msg("%s: outside [exact/10, exact*10]", label);
        lo = fmin(lo, est / kappa);
        hi = fmax(hi, est / kappa);
        sharpened += est > 1e8;
        gx_system_free(sysd);
        gx_system_free(syss);
        tl_system_def_free(&def);
    }
    printf("[ KKT      ] structured condition estimate over 60 light-carrier systems (%d above 1e8): %.3g to %.3g "
           "times the exact one\n",
           sharpened, lo, hi);
    assert_true(sharpened >= 30);
    gx_solution_free(sd);
    gx_solution_free(ss);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kkt_reference_satisfies_newton_euler_and_the_constraints),
        cmocka_unit_test(test_dense_solver_agrees_with_the_kkt_system),
        cmocka_unit_test(test_structured_solver_agrees_with_the_kkt_system),
        cmocka_unit_test(test_dense_and_structured_solvers_agree),
        cmocka_unit_test(test_structured_condition_estimate_is_near_the_exact_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
