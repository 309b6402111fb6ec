/* Accuracy at scale (issue 5): a hundred thousand loads on the structured
   solver, checked row by row and body by body with the tests' own model; and
   extreme mass ratios, where the answer either meets the KKT route to 1e-9 or
   says it is ill-conditioned — never NaN. */
#include "testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BIG_L 100000
#define N_EXTREME 36
#define EXTREME_RTOL 1e-9

/* J q̈ + c of load i's held rows, with the size of the terms that make them. */
static void joint_rows(const tl_model *m, size_t i, const double *q, double *worst, double *scale)
{
    const tl_joint *j = &m->joint[i];
    const double *v0 = q, *w0 = q + 3, *vi = q + 6 * (1 + i), *wi = q + 6 * (1 + i) + 3;
    double a[3], t[3], u[3];
    tl_cross(t, wi, j->rho);
    tl_cross(u, w0, j->r0);
    for (int k = 0; k < 3; k++) a[k] = vi[k] + t[k] - v0[k] - u[k] + j->cv[k];
    double sv = tl_norm(vi) + tl_norm(t) + tl_norm(v0) + tl_norm(u) + tl_norm(j->cv);
    double sw = tl_norm(wi) + tl_norm(w0) + tl_norm(j->cw);
    for (int k = 0; k < j->held.nv; k++) {
        *worst = fmax(*worst, fabs(tl_dot(j->held.Bv[k], a)));
        *scale = fmax(*scale, sv);
    }
    for (int k = 0; k < j->held.nw; k++) {
        double r = j->cw[0] * j->held.Bw[k][0] + j->cw[1] * j->held.Bw[k][1] + j->cw[2] * j->held.Bw[k][2];
        for (int c = 0; c < 3; c++) r += j->held.Bw[k][c] * (wi[c] - w0[c]);
        *worst = fmax(*worst, fabs(r));
        *scale = fmax(*scale, sw);
    }
}

/* Newton–Euler of every body with the reported reactions: a load gets R at the
   pole and the couple M, the carrier −R at the pole and −M. Returns the largest
   imbalance relative to the forces involved. */
static double newton_euler_imbalance(const tl_model *m, const gx_solution *sol, const double *q)
{
    double worst = 0.0;
    double F0[3] = {0, 0, 0}, M0[3] = {0, 0, 0}, s0f = 0, s0m = 0;
    for (size_t i = 0; i < m->n; i++) {
        const tl_body *B = &m->body[1 + i];
        const double *R = sol->joints[i].force, *M = sol->joints[i].moment;
        double lhs[3], dw[3], Idw[3], mom[3], rxR[3], r0xR[3];
        for (int k = 0; k < 3; k++) {
            lhs[k] = B->m * (q[6 * (1 + i) + k] - B->a_lin[k]);
            dw[k] = q[6 * (1 + i) + 3 + k] - B->a_ang[k];
        }
        tl_mat_vec(Idw, B->inertia, dw);
        tl_cross(rxR, m->joint[i].rho, R);
        for (int k = 0; k < 3; k++) mom[k] = M[k] + rxR[k];
        double sf = tl_norm(R) + B->m * tl_norm(B->a_lin), sm = tl_norm(M) + tl_norm(rxR) + tl_norm(Idw) + 1e-300;
        for (int k = 0; k < 3; k++) {
            worst = fmax(worst, fabs(lhs[k] - R[k]) / (sf + 1e-300));
            worst = fmax(worst, fabs(Idw[k] - mom[k]) / sm);
        }
        tl_cross(r0xR, m->joint[i].r0, R);
        for (int k = 0; k < 3; k++) {
            F0[k] -= R[k];
            M0[k] -= M[k] + r0xR[k];
        }
        s0f = fmax(s0f, tl_norm(R));
        s0m = fmax(s0m, tl_norm(M) + tl_norm(r0xR));
    }
    const tl_body *C = &m->body[0];
    double lhs[3], dw[3], Idw[3];
    for (int k = 0; k < 3; k++) {
        lhs[k] = C->m * (q[k] - C->a_lin[k]);
        dw[k] = q[3 + k] - C->a_ang[k];
    }
    tl_mat_vec(Idw, C->inertia, dw);
    /* the carrier's sums run over every load: measure against the largest term times √L */
    double root = sqrt((double)m->n);
    for (int k = 0; k < 3; k++) {
        worst = fmax(worst, fabs(lhs[k] - F0[k]) / (root * s0f + 1e-300));
        worst = fmax(worst, fabs(Idw[k] - M0[k]) / (root * s0m + 1e-300));
    }
    return worst;
}

/* One big system checked with the tests' own rows and Newton–Euler equations
   (both O(L)) and the library's diagnostics. Returns 1 when it met 1e-10. */
static int check_big_system(const gx_system_def *def, const char *what, int must_meet)
{
    gx_system *sys = tl_system_new_ok(def);
    gx_solution *sol = gx_solution_new();
    tl_solve_ok(sys, sol);
    const gx_diagnostics *d = &sol->diagnostics;
    assert_int_equal(d->solver, GX_SOLVER_STRUCTURED);
    assert_int_equal(sol->n_joints, def->n_loads);

    tl_model m;
    tl_model_build(&m, def);
    assert_int_equal(d->constraint_rows, (int)m.rows);
    size_t nq = 6 * (m.n + 1);
    double *q = malloc(nq * sizeof *q);
    assert_non_null(q);
    tl_solution_q(&m, sol, q);
    assert_all_finite(q, nq, what);

    double viol = 0, scale = 0;
    for (size_t i = 0; i < m.n; i++) joint_rows(&m, i, q, &viol, &scale);
    double ne = newton_euler_imbalance(&m, sol, q);
    double lib_viol = d->constraint_violation / scale;
    double sum = 0;
    for (size_t b = 0; b <= m.n; b++) sum += sol->delta_z_by_body[b];
    double dz = fmax(fabs(d->half_b_Ainv_b - sol->min_delta_z), fabs(d->half_x_A_x - sol->min_delta_z));
    dz = fmax(dz, fabs(tl_delta_z(&m, q, NULL) - sol->min_delta_z)) / sol->min_delta_z;
    int warned = tl_has_warning(sol, "ill_conditioned");
    printf("[ SCALE    ] %s, L = %zu, structured: residual %.3g, constraint_violation %.3g (%.3g of the terms), "
           "the test's own rows %.3g of the terms, Newton-Euler %.3g, min dZ three ways %.3g, condition estimate "
           "%.3g%s, refinement steps %d\n",
           what, def->n_loads, d->residual, d->constraint_violation, lib_viol, viol / scale, ne, dz,
           d->condition_estimate, warned ? " (ill_conditioned)" : "", d->refinement_steps);
    int met = d->residual <= 1e-10 && lib_viol <= 1e-10 && viol / scale <= 1e-10 && ne <= 1e-10 && dz <= 1e-10;
    char label[160];
    snprintf(label, sizeof label, "%s: min dZ is the sum by body", what);
    assert_close_msg(sum, sol->min_delta_z, 1e-12, 0.0, label);
    if (must_meet || !warned) {
        snprintf(label, sizeof label, "%s: residual", what);
        assert_close_msg(d->residual, 0.0, 0.0, 1e-10, label);
        snprintf(label, sizeof label, "%s: library's constraint_violation relative to its terms", what);
        assert_close_msg(lib_viol, 0.0, 0.0, 1e-10, label);
        snprintf(label, sizeof label, "%s: the test's constraint rows relative to their terms", what);
        assert_close_msg(viol / scale, 0.0, 0.0, 1e-10, label);
        snprintf(label, sizeof label, "%s: Newton-Euler of every body", what);
        assert_close_msg(ne, 0.0, 0.0, 1e-10, label);
        snprintf(label, sizeof label, "%s: min dZ three ways (sum, half b'A^-1 b, half x'Ax, the test's)", what);
        assert_close_msg(dz, 0.0, 0.0, 1e-10, label);
    }
    free(q);
    tl_model_free(&m);
    gx_solution_free(sol);
    gx_system_free(sys);
    return met;
}

/* A carrier that carries its loads: as heavy as all of them together, the
   inertia of a 20 m box. Everything must hold to 1e-10. */
static void test_hundred_thousand_loads_on_a_heavy_carrier_keep_their_constraints(void **state)
{
    (void)state;
    gx_system_def def;
    tl_random_system(123456789, BIG_L, NULL, &def);
    def.options.solver = GX_SOLVER_STRUCTURED;
    double total = 0, was = def.carrier.mass;
    for (size_t i = 0; i < def.n_loads; i++) total += def.loads[i].body.mass;
    def.carrier.mass = total;
    memset(def.carrier.inertia, 0, sizeof def.carrier.inertia);
    for (int k = 0; k < 3; k++) def.carrier.inertia[k][k] = total / 12.0 * (20.0 * 20.0 + (18.0 + k) * (18.0 + k));
    def.carrier.inertia[0][1] = def.carrier.inertia[1][0] = 0.05 * def.carrier.inertia[0][0];
    if (def.carrier.motion == GX_MOTION_ACTIVE)
        for (int k = 0; k < 3; k++) {
            def.carrier.force[k] *= total / was;
            def.carrier.moment[k] *= total / was;
        }
    check_big_system(&def, "1e5 loads, heavy carrier", 1);
    tl_system_def_free(&def);
}

/* The random carrier as drawn (1–1000 kg under 1e5 loads of 1–1000 kg): a
   badly balanced system. It must meet 1e-10 or carry the ill_conditioned warning. */
static void test_hundred_thousand_loads_on_a_light_carrier_are_accurate_or_say_so(void **state)
{
    (void)state;
    gx_system_def def;
    tl_random_system(987654321, BIG_L, NULL, &def);
    def.options.solver = GX_SOLVER_STRUCTURED;
    check_big_system(&def, "1e5 loads, light carrier", 0);
    tl_system_def_free(&def);
}

static int all_finite_solution(const gx_solution *s)
{
    for (size_t i = 0; i < s->n_joints; i++) {
        const gx_joint_result *j = &s->joints[i];
        for (int k = 0; k < 3; k++)
            if (!isfinite(j->force[k]) || !isfinite(j->moment[k]) || !isfinite(j->force_load_axes[k]) ||
                !isfinite(j->moment_load_axes[k]))
                return 0;
    }
    const gx_motion *a = &s->accelerations;
    for (int k = 0; k < 3; k++)
        if (!isfinite(a->carrier.linear[k]) || !isfinite(a->carrier.angular[k])) return 0;
    for (size_t i = 0; i < s->n_joints; i++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(a->loads[i].linear[k]) || !isfinite(a->loads[i].angular[k])) return 0;
    const gx_diagnostics *d = &s->diagnostics;
    return isfinite(s->min_delta_z) && isfinite(d->half_b_Ainv_b) && isfinite(d->half_x_A_x) &&
           isfinite(d->residual) && isfinite(d->constraint_violation) && !isnan(d->condition_estimate);
}

/* The largest disagreement with the KKT route, relative to the case's scale:
   forces / max|R|, moments / max(max|M|, max|R| × 1 m), accelerations / max|q̈|. */
static double kkt_disagreement(const tl_model *m, const gx_solution *s)
{
    size_t n = m->n, nq = 6 * (n + 1);
    double *q = malloc(nq * sizeof *q), *qs = malloc(nq * sizeof *qs), *R = malloc(3 * n * sizeof *R),
           *M = malloc(3 * n * sizeof *M);
    assert_int_equal(tl_kkt_solve(m, q, NULL, R, M), 0);
    tl_solution_q(m, s, qs);
    double fs = tl_maxabs(R, 3 * n), ms = fmax(tl_maxabs(M, 3 * n), fs), as = tl_maxabs(q, nq);
    double df = 0, dm = 0, da = 0;
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) {
            df = fmax(df, fabs(s->joints[i].force[k] - R[3 * i + k]));
            dm = fmax(dm, fabs(s->joints[i].moment[k] - M[3 * i + k]));
        }
    for (size_t k = 0; k < nq; k++) da = fmax(da, fabs(qs[k] - q[k]));
    free(q); free(qs); free(R); free(M);
    return fmax(df / (fs > 0 ? fs : 1), fmax(dm / (ms > 0 ? ms : 1), da / (as > 0 ? as : 1)));
}

static void test_extreme_mass_ratios_are_accurate_or_say_so(void **state)
{
    (void)state;
    gx_solution *sol = gx_solution_new();
    int met = 0, warned = 0, refused = 0, silent = 0;
    double worst_met = 0, worst_warned = 0, worst_silent = 0;
    for (int solver = 0; solver < 2; solver++)
        for (uint64_t seed = 1; seed <= N_EXTREME; seed++) {
            tl_system_opts o;
            tl_system_opts_default(&o);
            o.extreme = 1;
            gx_system_def def;
            tl_random_system(90000 + seed, 1 + seed % 6, &o, &def);
            def.options.solver = solver ? GX_SOLVER_STRUCTURED : GX_SOLVER_DENSE;
            gx_system *sys = tl_system_new_ok(&def);
            gx_error err;
            gx_error_clear(&err);
            gx_code rc = gx_solve(sys, sol, &err);
            char label[160];
            snprintf(label, sizeof label, "extreme seed %llu (%s, L=%zu): gx_solve returns ok or ill_conditioned",
                     (unsigned long long)seed, gx_solver_name(def.options.solver), def.n_loads);
            if (rc != GX_OK && rc != GX_ILL_CONDITIONED)
                fail_msg("%s: got %s (%s)", label, gx_code_name(rc), err.message);
            if (rc == GX_ILL_CONDITIONED) {
                refused++;
            } else {
                snprintf(label, sizeof label, "extreme seed %llu (%s): no NaN or infinity in the solution",
                         (unsigned long long)seed, gx_solver_name(def.options.solver));
                if (!all_finite_solution(sol)) fail_msg("%s", label);
                tl_model m;
                tl_model_build(&m, &def);
                double dis = kkt_disagreement(&m, sol);
                if (tl_has_warning(sol, "ill_conditioned")) {
                    warned++;
                    worst_warned = fmax(worst_warned, dis);
                } else if (dis > EXTREME_RTOL) {
                    /* every such case is listed before the test fails */
                    print_error("extreme seed %llu (%s, L=%zu): disagrees with the KKT route by %.3g relative "
                                "without an ill_conditioned warning (condition estimate %.3g, residual %.3g, "
                                "constraint_violation %.3g, carrier inertia %.3g kg m^2)\n",
                                (unsigned long long)seed, gx_solver_name(def.options.solver), def.n_loads, dis,
                                sol->diagnostics.condition_estimate, sol->diagnostics.residual,
                                sol->diagnostics.constraint_violation, m.body[0].inertia[0][0]);
                    silent++;
                    worst_silent = fmax(worst_silent, dis);
                } else {
                    met++;
                    worst_met = fmax(worst_met, dis);
                }
                tl_model_free(&m);
            }
            gx_system_free(sys);
            tl_system_def_free(&def);
        }
    gx_solution_free(sol);
    printf("[ SCALE    ] extreme ratios, %d systems x 2 solvers: %d meet the KKT route to 1e-9 (worst %.3g), %d carry "
           "ill_conditioned (worst %.3g), %d refused as ill_conditioned, %d miss 1e-9 silently (worst %.3g)\n",
           N_EXTREME, met, worst_met, warned, worst_warned, refused, silent, worst_silent);
    assert_int_equal(silent, 0);
}

/* A number from a "key value" line of a /proc file, or -1. */
static long proc_number(const char *path, const char *key)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[256];
    long v = -1;
    size_t n = strlen(key);
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, key, n) && (line[n] == ' ' || line[n] == ':' || line[n] == '\t')) {
            v = strtol(line + n + 1 + strspn(line + n + 1, " \t:"), NULL, 10);
            break;
        }
    fclose(f);
    return v;
}

/* The solver's large arrays ask for transparent huge pages (work.c): where the
   kernel grants them on request only ([madvise]), a 50,000-load solve must end
   up holding some, or the kernel must have tried and fallen back (counted in
   /proc/vmstat). [always] or [never], or no /proc: nothing to tell apart. */
static void test_large_work_arrays_ask_for_huge_pages(void **state)
{
    (void)state;
    char mode[128] = "";
    FILE *f = fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
    if (f) {
        if (!fgets(mode, sizeof mode, f)) mode[0] = 0;
        fclose(f);
    }
    if (!strstr(mode, "[madvise]")) {
        print_message("transparent huge pages: %s; not checked\n", mode[0] ? mode : "unknown");
        skip();
    }
    long before = proc_number("/proc/self/smaps_rollup", "AnonHugePages");
    long tried = proc_number("/proc/vmstat", "thp_fault_alloc") + proc_number("/proc/vmstat", "thp_fault_fallback");
    gx_system_def def;
    tl_random_system(424242, 50000, NULL, &def);
    def.options.solver = GX_SOLVER_STRUCTURED;
    gx_system *sys = tl_system_new_ok(&def);
    gx_solution *sol = gx_solution_new();
    tl_solve_ok(sys, sol);
    long after = proc_number("/proc/self/smaps_rollup", "AnonHugePages");
    long tried_after =
        proc_number("/proc/vmstat", "thp_fault_alloc") + proc_number("/proc/vmstat", "thp_fault_fallback");
    print_message("AnonHugePages %ld -> %ld kB; huge page faults tried (system-wide) %ld -> %ld\n", before, after,
                  tried, tried_after);
    assert_true(after > before || tried_after > tried);
    gx_solution_free(sol);
    gx_system_free(sys);
    tl_system_def_free(&def);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hundred_thousand_loads_on_a_heavy_carrier_keep_their_constraints),
        cmocka_unit_test(test_hundred_thousand_loads_on_a_light_carrier_are_accurate_or_say_so),
        cmocka_unit_test(test_extreme_mass_ratios_are_accurate_or_say_so),
        cmocka_unit_test(test_large_work_arrays_ask_for_huge_pages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
