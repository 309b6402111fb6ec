/* Gauss's principle of least constraint itself (physics.md §5, §7): among all
   accelerations compatible with the joints, the solution's has the least ΔZ,
   and min ΔZ = ½ xᵀAx = ½ bᵀA⁻¹b. ΔZ and the constraint rows are the tests'
   own (testlib's model); the compatible perturbations δ span the null space of
   the test's J, found by SVD. */
#include "testlib.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_SYSTEMS 300
#define N_DELTAS 8

/* Orthonormal rows spanning the null space of J (rows × nq): the last nq − rows
   right singular vectors. Returns their count; *N allocated (count × nq). */
static size_t null_space(const double *J, size_t rows, size_t nq, double **N)
{
    double *a = malloc(rows * nq * sizeof *a + 1), *s = malloc((rows + nq) * sizeof *s);
    double *vt = malloc(nq * nq * sizeof *vt), *superb = malloc((rows + nq) * sizeof *superb);
    assert_non_null(a);
    memcpy(a, J, rows * nq * sizeof *a);
    lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', (lapack_int)rows, (lapack_int)nq, a,
                                     (lapack_int)nq, s, NULL, 1, vt, (lapack_int)nq, superb);
    assert_int_equal(info, 0);
    /* J has full row rank (independent held directions): rows singular values > 0 */
    assert_true(s[rows - 1] > 1e-8 * s[0]);
    size_t k = nq - rows;
    *N = malloc(k * nq * sizeof **N + 1);
    memcpy(*N, vt + rows * nq, k * nq * sizeof **N);
    free(a); free(s); free(vt); free(superb);
    return k;
}

static double qscale(const double *q, size_t n)
{
    double s = tl_maxabs(q, n);
    return s > 0 ? s : 1.0;
}

/* Any constraint-compatible q̈ + δ has a larger ΔZ; the excess is exactly
   ½ δᵀMδ (the solution's gradient M(q̈ − a) = Jᵀλ is orthogonal to δ). */
static void test_any_compatible_acceleration_has_a_larger_delta_z(void **state)
{
    (void)state;
    gx_solution *sol = gx_solution_new();
    tl_rng r;
    tl_rng_seed(&r, 77);
    double worst_gradient = 0.0;
    for (uint64_t seed = 1; seed <= N_SYSTEMS; seed++) {
        gx_system_def def;
        tl_random_system(3000 + seed, 1 + seed % 8, NULL, &def);
        def.options.solver = (seed & 1) ? GX_SOLVER_DENSE : GX_SOLVER_STRUCTURED;
        tl_model m;
        tl_model_build(&m, &def);
        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        size_t nq = 6 * (m.n + 1);
        double *q = malloc(nq * sizeof *q), *qd = malloc(nq * sizeof *qd), *J, *c, *N;
        tl_solution_q(&m, sol, q);
        tl_model_jacobian(&m, &J, &c);
        size_t k = null_space(J, m.rows, nq, &N);
        double z0 = tl_delta_z(&m, q, NULL);
        /* the gradient of ΔZ at the solution, M(q̈ − a) */
        double *grad = malloc(nq * sizeof *grad);
        for (size_t b = 0; b <= m.n; b++) {
            const tl_body *B = &m.body[b];
            double dw[3];
            for (int a = 0; a < 3; a++) {
                grad[6 * b + a] = B->m * (q[6 * b + a] - B->a_lin[a]);
                dw[a] = q[6 * b + 3 + a] - B->a_ang[a];
            }
            tl_mat_vec(grad + 6 * b + 3, B->inertia, dw);
        }
        double gnorm = 0;
        for (size_t j = 0; j < nq; j++) gnorm += grad[j] * grad[j];
        gnorm = sqrt(gnorm);
        double s = qscale(q, nq);
        for (int t = 0; t < N_DELTAS; t++) {
            double *delta = calloc(nq, sizeof *delta);
            /* sizes from 1e-3 to 1 of the acceleration scale */
            double size = s * pow(10.0, -3.0 + 3.0 * tl_uniform01(&r));
            for (size_t l = 0; l < k; l++) {
                double zl = size * tl_normal(&r);
                for (size_t j = 0; j < nq; j++) delta[j] += zl * N[l * nq + j];
            }
            double half_dMd = 0, gd = 0, dn = 0;
            for (size_t b = 0; b <= m.n; b++) {
                const tl_body *B = &m.body[b];
                double Id[3];
                tl_mat_vec(Id, B->inertia, delta + 6 * b + 3);
                half_dMd += 0.5 * (B->m * tl_dot(delta + 6 * b, delta + 6 * b) + tl_dot(delta + 6 * b + 3, Id));
            }
            for (size_t j = 0; j < nq; j++) {
                gd += grad[j] * delta[j];
                dn += delta[j] * delta[j];
                qd[j] = q[j] + delta[j];
            }
            dn = sqrt(dn);
            double z1 = tl_delta_z(&m, qd, NULL);
            char label[128];
            snprintf(label, sizeof label, "seed %llu: dZ(q + delta) > dZ(q) for a compatible delta",
                     (unsigned long long)seed);
            if (!(z1 > z0)) fail_msg("%s: %.17g vs %.17g", label, z1, z0);
            snprintf(label, sizeof label, "seed %llu: dZ(q + delta) - dZ(q) = half delta'M delta",
                     (unsigned long long)seed);
            assert_close_msg(z1 - z0, half_dMd, 1e-6, 1e-12 * z0, label);
            /* first-order optimality: the gradient has no component along δ */
            double cosang = gnorm > 0 ? fabs(gd) / (gnorm * dn) : 0.0;
            snprintf(label, sizeof label, "seed %llu: gradient of dZ orthogonal to compatible deltas",
                     (unsigned long long)seed);
            assert_close_msg(cosang, 0.0, 0.0, 1e-9, label);
            worst_gradient = fmax(worst_gradient, cosang);
            free(delta);
        }
        free(q); free(qd); free(J); free(c); free(N); free(grad);
        gx_system_free(sys);
        tl_model_free(&m);
        tl_system_def_free(&def);
    }
    gx_solution_free(sol);
    printf("[ GAUSS    ] %d systems x %d compatible perturbations: largest |cos| between grad dZ and delta %.3g\n",
           N_SYSTEMS, N_DELTAS, worst_gradient);
}

/* min ΔZ three ways (Σ by body, ½ bᵀA⁻¹b, ½ xᵀAx) and the test's own ΔZ of
   the solution, body by body; the residual and the constraint rows. */
static void test_least_constraint_three_ways_agree(void **state)
{
    (void)state;
    gx_solution *sol = gx_solution_new();
    double worst_three = 0, worst_viol = 0, worst_res = 0;
    for (uint64_t seed = 1; seed <= N_SYSTEMS; seed++) {
        gx_system_def def;
        tl_random_system(4000 + seed, 1 + seed % 8, NULL, &def);
        def.options.solver = (seed & 1) ? GX_SOLVER_STRUCTURED : GX_SOLVER_DENSE;
        tl_model m;
        tl_model_build(&m, &def);
        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        char label[128];
        const gx_diagnostics *d = &sol->diagnostics;
        double sum = 0;
        for (size_t b = 0; b <= m.n; b++) sum += sol->delta_z_by_body[b];
        snprintf(label, sizeof label, "seed %llu: min_delta_z is the sum by body", (unsigned long long)seed);
        assert_close_msg(sol->min_delta_z, sum, 1e-14, 1e-300, label);
        snprintf(label, sizeof label, "seed %llu: min dZ = half b'A^-1 b", (unsigned long long)seed);
        assert_close_msg(d->half_b_Ainv_b, sol->min_delta_z, 1e-12, 1e-300, label);
        snprintf(label, sizeof label, "seed %llu: min dZ = half x'Ax", (unsigned long long)seed);
        assert_close_msg(d->half_x_A_x, sol->min_delta_z, 1e-12, 1e-300, label);
        worst_three = fmax(worst_three, fabs(d->half_b_Ainv_b - sol->min_delta_z) / sol->min_delta_z);
        worst_three = fmax(worst_three, fabs(d->half_x_A_x - sol->min_delta_z) / sol->min_delta_z);

        size_t nq = 6 * (m.n + 1);
        double *q = malloc(nq * sizeof *q), *by = malloc((m.n + 1) * sizeof *by), *J, *c;
        tl_solution_q(&m, sol, q);
        double z = tl_delta_z(&m, q, by);
        snprintf(label, sizeof label, "seed %llu: the test's dZ of the solution", (unsigned long long)seed);
        assert_close_msg(sol->min_delta_z, z, 1e-10, 1e-300, label);
        for (size_t b = 0; b <= m.n; b++) {
            snprintf(label, sizeof label, "seed %llu: dZ of body %zu", (unsigned long long)seed, b);
            assert_close_msg(sol->delta_z_by_body[b], by[b], 0.0, 1e-10 * z, label);
        }
        /* the test's own rows: J q̈ + c = 0 to rounding of the terms */
        tl_model_jacobian(&m, &J, &c);
        double viol = 0, scale = tl_maxabs(c, m.rows);
        for (size_t r = 0; r < m.rows; r++) {
            double s = c[r], t = fabs(c[r]);
            for (size_t j = 0; j < nq; j++) {
                s += J[r * nq + j] * q[j];
                t += fabs(J[r * nq + j] * q[j]);
            }
            viol = fmax(viol, fabs(s));
            scale = fmax(scale, t);
        }
        snprintf(label, sizeof label, "seed %llu: constraint rows of the solution (test's J)",
                 (unsigned long long)seed);
        assert_close_msg(viol / scale, 0.0, 0.0, 1e-12, label);
        snprintf(label, sizeof label, "seed %llu: the library's constraint_violation", (unsigned long long)seed);
        assert_close_msg(d->constraint_violation / scale, 0.0, 0.0, 1e-12, label);
        snprintf(label, sizeof label, "seed %llu: residual", (unsigned long long)seed);
        assert_close_msg(d->residual, 0.0, 0.0, 1e-11, label);
        assert_int_equal(d->constraint_rows, (int)m.rows);
        assert_true(d->smallest_pivot > 0.0);
        assert_true(d->condition_estimate >= 1.0);
        worst_viol = fmax(worst_viol, viol / scale);
        worst_res = fmax(worst_res, d->residual);
        free(q); free(by); free(J); free(c);
        gx_system_free(sys);
        tl_model_free(&m);
        tl_system_def_free(&def);
    }
    gx_solution_free(sol);
    printf("[ GAUSS    ] %d systems: min dZ three ways agree to %.3g relative; constraint rows %.3g of their terms; "
           "residual up to %.3g\n",
           N_SYSTEMS, worst_three, worst_viol, worst_res);
}

/* When the free motion already satisfies every joint (all bodies given the same
   uniform free acceleration, nothing turning), the least constraint is zero:
   no reaction, no couple, min ΔZ = 0. */
static void test_compatible_free_motion_needs_no_constraint(void **state)
{
    (void)state;
    gx_solution *sol = gx_solution_new();
    for (uint64_t seed = 1; seed <= 40; seed++) {
        tl_system_opts o;
        tl_system_opts_default(&o);
        o.no_rotation = 1;
        gx_system_def def;
        tl_random_system(5000 + seed, 1 + seed % 5, &o, &def);
        /* every body given the same uniform free acceleration: compatible with any joint at rest */
        double a[3];
        tl_rng r;
        tl_rng_seed(&r, seed);
        tl_gaussian_vector(&r, 3.0, a);
        def.carrier.motion = GX_MOTION_FREE_ACCELERATION;
        memcpy(def.carrier.linear, a, sizeof a);
        memset(def.carrier.angular, 0, sizeof def.carrier.angular);
        for (size_t i = 0; i < def.n_loads; i++) {
            gx_load_def *ld = &def.loads[i];
            double C[3][3];
            tl_load_C(ld, C);
            ld->body.motion = GX_MOTION_FREE_ACCELERATION;
            tl_mat_vec(ld->body.linear, C, a);
            memset(ld->body.angular, 0, sizeof ld->body.angular);
            memset(ld->joint.relative_velocity, 0, sizeof ld->joint.relative_velocity);
        }
        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        double fs = 0;
        for (size_t i = 0; i < def.n_loads; i++) fs = fmax(fs, def.loads[i].body.mass * tl_norm(a));
        for (size_t i = 0; i < def.n_loads; i++) {
            double zero[3] = {0, 0, 0};
            assert_vec_close_msg(sol->joints[i].force, zero, 3, 0.0, 1e-12 * fs, "no reaction needed");
            assert_vec_close_msg(sol->joints[i].moment, zero, 3, 0.0, 1e-12 * fs, "no couple needed");
        }
        assert_close_msg(sol->min_delta_z, 0.0, 0.0, 1e-24 * fs * tl_norm(a), "min dZ of a compatible free motion");
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    gx_solution_free(sol);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_any_compatible_acceleration_has_a_larger_delta_z),
        cmocka_unit_test(test_least_constraint_three_ways_agree),
        cmocka_unit_test(test_compatible_free_motion_needs_no_constraint),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
