/* Closed forms (physics.md §7): a fixed load moves with the carrier as one
   rigid body; a ball joint on a non-rotating pair is a 3×3 system solved by
   Cramer's rule; a prismatic joint transmits nothing along its rail; inputs
   that describe the same motion give the same answer. */
#include "testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_CASES 60
#define RTOL 1e-11

static void add_scaled(double out[3], const double a[3], double s)
{
    for (int k = 0; k < 3; k++) out[k] += s * a[k];
}

/* Inertia of a point mass m at d about the origin, added to I: m(|d|²E − d dᵀ). */
static void parallel_axis(double I[3][3], double m, const double d[3])
{
    double dd = tl_dot(d, d);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) I[i][j] += m * ((i == j ? dd : 0.0) - d[i] * d[j]);
}

/* The active force and moment of a body in carrier coordinates, gravity added to the force. */
static void active_carrier_axes(const gx_body_def *b, const double C[3][3], const double g[3], double F[3],
                                double M[3])
{
    tl_matT_vec(F, C, b->force);
    tl_matT_vec(M, C, b->moment);
    add_scaled(F, g, b->mass);
}

static double det3(const double A[3][3])
{
    return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
           A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

/* Solve A x = b by Cramer's rule. */
static void cramer(const double A[3][3], const double b[3], double x[3])
{
    double d = det3(A);
    for (int c = 0; c < 3; c++) {
        double Ac[3][3];
        memcpy(Ac, A, sizeof Ac);
        for (int r = 0; r < 3; r++) Ac[r][c] = b[r];
        x[c] = det3(TL_CM(Ac)) / d;
    }
}

static void one_load_opts(tl_system_opts *o, gx_joint_type t)
{
    tl_system_opts_default(o);
    o->joint_types = TL_JOINT_BIT(t);
    o->no_rotation = 1;
    o->p_free_acceleration = 0.0;
}

static void expect_vec(const double got[3], const double want[3], double scale, const char *what, uint64_t seed)
{
    char label[96];
    snprintf(label, sizeof label, "seed %llu: %s", (unsigned long long)seed, what);
    assert_vec_close_msg(got, want, 3, 0.0, RTOL * scale, label);
}

/* (a) Fixed joint, nothing rotating: carrier and load are one rigid body. */
static void test_fixed_load_moves_as_one_body(void **state)
{
    (void)state;
    gx_solution *sol = gx_solution_new();
    for (uint64_t seed = 1; seed <= N_CASES; seed++) {
        tl_system_opts o;
        one_load_opts(&o, GX_JOINT_FIXED);
        gx_system_def def;
        tl_random_system(100 + seed, 1, &o, &def);
        const gx_load_def *ld = &def.loads[0];
        double C[3][3], Ct[3][3], T[3][3];
        tl_load_C(ld, C);
        tl_transpose(Ct, C);

        double m0 = def.carrier.mass, m1 = ld->body.mass, m = m0 + m1;
        double rho[3], p1[3], cm[3], d0[3], d1[3];
        tl_matT_vec(rho, C, ld->joint.pole_load);                /* pole from O1, carrier axes */
        for (int k = 0; k < 3; k++) p1[k] = ld->joint.pole_carrier[k] - rho[k];   /* O1 from O */
        for (int k = 0; k < 3; k++) {
            cm[k] = m1 * p1[k] / m;
            d0[k] = -cm[k];
            d1[k] = p1[k] - cm[k];
        }
        double I0[3][3], I1[3][3], I[3][3], Iinv[3][3];
        memcpy(I0, def.carrier.inertia, sizeof I0);
        tl_mat_mul(T, Ct, ld->body.inertia);
        tl_mat_mul(I1, T, C);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) I[i][j] = I0[i][j] + I1[i][j];
        parallel_axis(I, m0, d0);
        parallel_axis(I, m1, d1);
        tl_mat_inverse(Iinv, I);

        double E[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        double F0[3], M0[3], F1[3], M1[3], F[3], Mc[3], t[3];
        active_carrier_axes(&def.carrier, TL_CM(E), def.gravity, F0, M0);
        active_carrier_axes(&ld->body, TL_CM(C), def.gravity, F1, M1);
        for (int k = 0; k < 3; k++) {
            F[k] = F0[k] + F1[k];
            Mc[k] = M0[k] + M1[k];
        }
        tl_cross(t, d0, F0);
        add_scaled(Mc, t, 1.0);
        tl_cross(t, d1, F1);
        add_scaled(Mc, t, 1.0);

        double acm[3], alpha[3], a1[3], a0[3];
        for (int k = 0; k < 3; k++) acm[k] = F[k] / m;
        tl_mat_vec(alpha, Iinv, Mc);
        tl_cross(t, alpha, d1);
        for (int k = 0; k < 3; k++) a1[k] = acm[k] + t[k];
        tl_cross(t, alpha, d0);
        for (int k = 0; k < 3; k++) a0[k] = acm[k] + t[k];

        /* R = m1 a1 − F1 (F1 with gravity); couple from the load's Euler equation
           I1 α = M1 + M + ρ × R (no rotation: no gyroscopic term) */
        double R[3], M[3], I1a[3], rxR[3];
        for (int k = 0; k < 3; k++) R[k] = m1 * a1[k] - F1[k];
        tl_mat_vec(I1a, I1, alpha);
        tl_cross(rxR, rho, R);
        for (int k = 0; k < 3; k++) M[k] = I1a[k] - M1[k] - rxR[k];

        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        double fscale = fmax(tl_maxabs(R, 3), m1 * tl_norm(def.gravity)) + tl_maxabs(F1, 3);
        double mscale = fmax(tl_maxabs(M, 3), fscale);
        expect_vec(sol->joints[0].force, R, fscale, "R of a fixed load", seed);
        expect_vec(sol->joints[0].moment, M, mscale, "M of a fixed load", seed);
        double own[3];
        tl_mat_vec(own, C, R);
        expect_vec(sol->joints[0].force_load_axes, own, fscale, "R of a fixed load, load axes", seed);
        double ascale = tl_maxabs(a1, 3) + tl_maxabs(a0, 3) + tl_maxabs(alpha, 3);
        expect_vec(sol->accelerations.carrier.linear, a0, ascale, "carrier acceleration", seed);
        expect_vec(sol->accelerations.carrier.angular, alpha, ascale, "carrier angular acceleration", seed);
        tl_mat_vec(own, C, a1);
        expect_vec(sol->accelerations.loads[0].linear, own, ascale, "load acceleration, load axes", seed);
        tl_mat_vec(own, C, alpha);
        expect_vec(sol->accelerations.loads[0].angular, own, ascale, "load angular acceleration, load axes", seed);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    gx_solution_free(sol);
}

/* (b) Ball joint, every angular velocity zero: A R = b with the 3×3
   A = (E/m1 + ρ̃ I1⁻¹ ρ̃ᵀ) + (E/m0 + r̃0 I0⁻¹ r̃0ᵀ), b = (a0 + α0 × r0) − (a1 + α1 × ρ). */
static void test_ball_joint_reaction_is_the_three_by_three_closed_form(void **state)
{
    (void)state;
    gx_solution *sol = gx_solution_new();
    for (uint64_t seed = 1; seed <= N_CASES; seed++) {
        tl_system_opts o;
        one_load_opts(&o, GX_JOINT_SPHERICAL);
        o.p_free_acceleration = 0.3;            /* both ways of giving the motion */
        gx_system_def def;
        tl_random_system(200 + seed, 1, &o, &def);
        tl_model m;                              /* the tests' own carrier-coordinate quantities */
        tl_model_build(&m, &def);
        const tl_body *B0 = &m.body[0], *B1 = &m.body[1];
        const double *rho = m.joint[0].rho, *r0 = m.joint[0].r0;

        double A[3][3], sr[3][3], s0[3][3], T[3][3], U[3][3];
        tl_skew(sr, rho);
        tl_skew(s0, r0);
        /* ρ̃ I⁻¹ ρ̃ᵀ = −ρ̃ I⁻¹ ρ̃ */
        tl_mat_mul(T, sr, B1->inv_inertia);
        tl_mat_mul(U, T, sr);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) A[i][j] = -U[i][j] + (i == j ? 1.0 / B1->m + 1.0 / B0->m : 0.0);
        tl_mat_mul(T, s0, B0->inv_inertia);
        tl_mat_mul(U, T, s0);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) A[i][j] -= U[i][j];

        double p0[3], p1[3], b[3], R[3], t[3];
        tl_cross(t, B0->a_ang, r0);
        for (int k = 0; k < 3; k++) p0[k] = B0->a_lin[k] + t[k];
        tl_cross(t, B1->a_ang, rho);
        for (int k = 0; k < 3; k++) p1[k] = B1->a_lin[k] + t[k];
        for (int k = 0; k < 3; k++) b[k] = p0[k] - p1[k];
        cramer(TL_CM(A), b, R);

        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        double scale = tl_maxabs(R, 3) + tl_maxabs(b, 3) / fmax(tl_maxabs(&A[0][0], 9), 1e-300);
        expect_vec(sol->joints[0].force, R, scale, "R of a ball joint", seed);
        double zero[3] = {0, 0, 0};
        expect_vec(sol->joints[0].moment, zero, scale, "a ball joint transmits no couple", seed);
        assert_int_equal(sol->joints[0].n_rotation, 0);
        /* and the load's angular acceleration is its free one plus I1⁻¹(ρ × R) */
        double w1[3], own[3];
        tl_cross(t, rho, R);
        tl_mat_vec(w1, B1->inv_inertia, t);
        add_scaled(w1, B1->a_ang, 1.0);
        tl_mat_vec(own, B1->C, w1);
        expect_vec(sol->accelerations.loads[0].angular, own, tl_maxabs(own, 3) + tl_maxabs(B1->a_ang, 3),
                   "load angular acceleration of a ball joint", seed);
        gx_system_free(sys);
        tl_model_free(&m);
        tl_system_def_free(&def);
    }
    gx_solution_free(sol);
}

/* (c) A prismatic joint holds nothing along its rail: V̇_i·e = F_i·e/m_i
   (gravity included) and R_i·e = 0 — for one load at rest, and for several
   prismatic loads on a spinning carrier among other joints (the reaction
   stays ⊥ e whatever the rest does). */
static void check_rails(const gx_system_def *def, const gx_solution *sol, uint64_t seed)
{
    for (size_t i = 0; i < def->n_loads; i++) {
        const gx_load_def *ld = &def->loads[i];
        if (ld->joint.type != GX_JOINT_PRISMATIC) continue;
        double C[3][3], e[3], F[3], Mdummy[3], V[3];
        tl_load_C(ld, C);
        memcpy(e, ld->joint.axis, sizeof e);
        double n = tl_norm(e);
        for (int k = 0; k < 3; k++) e[k] /= n;
        if (ld->body.motion == GX_MOTION_ACTIVE) {
            active_carrier_axes(&ld->body, TL_CM(C), def->gravity, F, Mdummy);
        } else {
            tl_matT_vec(F, C, ld->body.linear);
            for (int k = 0; k < 3; k++) F[k] *= ld->body.mass;
        }
        tl_matT_vec(V, C, sol->accelerations.loads[i].linear);
        char label[96];
        double fscale = tl_maxabs(sol->joints[i].force, 3) + tl_norm(F);
        snprintf(label, sizeof label, "seed %llu load %zu: V.e = F.e/m on a rail", (unsigned long long)seed, i);
        assert_close_msg(tl_dot(V, e), tl_dot(F, e) / ld->body.mass, 0.0, RTOL * fscale / ld->body.mass, label);
        snprintf(label, sizeof label, "seed %llu load %zu: R.e = 0 on a rail", (unsigned long long)seed, i);
        assert_close_msg(tl_dot(sol->joints[i].force, e), 0.0, 0.0, RTOL * fscale, label);
        assert_int_equal(sol->joints[i].n_translation, 2);
        assert_int_equal(sol->joints[i].n_rotation, 3);
    }
}

static void test_prismatic_joint_transmits_nothing_along_its_rail(void **state)
{
    (void)state;
    gx_solution *sol = gx_solution_new();
    for (uint64_t seed = 1; seed <= N_CASES; seed++) {
        tl_system_opts o;
        one_load_opts(&o, GX_JOINT_PRISMATIC);
        gx_system_def def;
        tl_random_system(300 + seed, 1, &o, &def);
        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        check_rails(&def, sol, seed);
        gx_system_free(sys);
        tl_system_def_free(&def);

        tl_system_opts_default(&o);          /* rotating, mixed joints, both motion kinds */
        tl_random_system(400 + seed, 2 + seed % 9, &o, &def);
        sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, sol);
        check_rails(&def, sol, seed);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    gx_solution_free(sol);
}

/* Everything the solution reports about reactions and motion, compared. */
static void expect_same_solution(const gx_solution *a, const gx_solution *b, double rtol, const char *what,
                                 uint64_t seed)
{
    char label[128];
    double fs = 0, as = 0;
    for (size_t i = 0; i < a->n_joints; i++)
        fs = fmax(fs, fmax(tl_maxabs(a->joints[i].force, 3), tl_maxabs(a->joints[i].moment, 3)));
    as = fmax(tl_maxabs(a->accelerations.carrier.linear, 3), tl_maxabs(a->accelerations.carrier.angular, 3));
    for (size_t i = 0; i < a->n_joints; i++)
        as = fmax(as, fmax(tl_maxabs(a->accelerations.loads[i].linear, 3),
                           tl_maxabs(a->accelerations.loads[i].angular, 3)));
    assert_int_equal(a->n_joints, b->n_joints);
    snprintf(label, sizeof label, "seed %llu: %s, reactions", (unsigned long long)seed, what);
    for (size_t i = 0; i < a->n_joints; i++) {
        assert_vec_close_msg(b->joints[i].force, a->joints[i].force, 3, 0.0, rtol * fs, label);
        assert_vec_close_msg(b->joints[i].moment, a->joints[i].moment, 3, 0.0, rtol * fs, label);
    }
    snprintf(label, sizeof label, "seed %llu: %s, accelerations", (unsigned long long)seed, what);
    assert_vec_close_msg(b->accelerations.carrier.linear, a->accelerations.carrier.linear, 3, 0.0, rtol * as, label);
    assert_vec_close_msg(b->accelerations.carrier.angular, a->accelerations.carrier.angular, 3, 0.0, rtol * as,
                         label);
    for (size_t i = 0; i < a->n_joints; i++) {
        assert_vec_close_msg(b->accelerations.loads[i].linear, a->accelerations.loads[i].linear, 3, 0.0, rtol * as,
                             label);
        assert_vec_close_msg(b->accelerations.loads[i].angular, a->accelerations.loads[i].angular, 3, 0.0,
                             rtol * as, label);
    }
    snprintf(label, sizeof label, "seed %llu: %s, min delta Z", (unsigned long long)seed, what);
    assert_close_msg(b->min_delta_z, a->min_delta_z, 1e3 * rtol, 1e-300, label);
}

/* The free accelerations of an `active` body, in its own axes, computed from the
   own-axes formulas of request-format.md: V̇_a = F/m + C g, ω̇_a = I⁻¹(M − ω × Iω). */
static void to_free_acceleration(gx_body_def *b, const double C[3][3], const double g[3], const double w_own[3])
{
    double Cg[3], Iw[3], gyro[3], M[3], Iinv[3][3];
    tl_mat_vec(Cg, C, g);
    for (int k = 0; k < 3; k++) b->linear[k] = b->force[k] / b->mass + Cg[k];
    tl_mat_vec(Iw, b->inertia, w_own);
    tl_cross(gyro, w_own, Iw);
    for (int k = 0; k < 3; k++) M[k] = b->moment[k] - gyro[k];
    tl_mat_inverse(Iinv, b->inertia);
    tl_mat_vec(b->angular, Iinv, M);
    b->motion = GX_MOTION_FREE_ACCELERATION;
}

/* (d) `free_acceleration` equal to what `active` gives is the same input. */
static void test_free_acceleration_equals_the_equivalent_active_input(void **state)
{
    (void)state;
    gx_solution *sa = gx_solution_new(), *sf = gx_solution_new();
    for (uint64_t seed = 1; seed <= N_CASES; seed++) {
        tl_system_opts o;
        tl_system_opts_default(&o);
        o.p_free_acceleration = 0.0;
        gx_system_def def, alt;
        tl_random_system(500 + seed, 1 + seed % 6, &o, &def);
        tl_system_def_copy(&alt, &def);
        static const double E[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        double w0[3] = {0, 0, 0};
        if (def.carrier.has_angular_velocity) memcpy(w0, def.carrier.angular_velocity, sizeof w0);
        to_free_acceleration(&alt.carrier, E, def.gravity, w0);
        for (size_t i = 0; i < def.n_loads; i++) {
            gx_load_def *ld = &alt.loads[i];
            double C[3][3], w[3];
            tl_load_C(ld, C);
            if (ld->body.has_angular_velocity) memcpy(w, ld->body.angular_velocity, sizeof w);
            else tl_mat_vec(w, C, w0);             /* the default: the carrier's, in own axes */
            to_free_acceleration(&ld->body, TL_CM(C), def.gravity, w);
        }
        /* gravity is not added to bodies given by free_acceleration: leaving it in alt checks that too */
        gx_system *sys = tl_system_new_ok(&def), *sysf = tl_system_new_ok(&alt);
        tl_solve_ok(sys, sa);
        tl_solve_ok(sysf, sf);
        expect_same_solution(sa, sf, 1e-12, "free_acceleration vs active", seed);
        gx_system_free(sys);
        gx_system_free(sysf);
        tl_system_def_free(&alt);
        tl_system_def_free(&def);
    }
    gx_solution_free(sa);
    gx_solution_free(sf);
}

/* (d) A uniform field on bodies that are all `active` accelerates everything
   by g and changes no reaction. */
static void test_gravity_on_active_bodies_changes_no_reaction(void **state)
{
    (void)state;
    gx_solution *sg = gx_solution_new(), *s0 = gx_solution_new();
    for (uint64_t seed = 1; seed <= N_CASES; seed++) {
        tl_system_opts o;
        tl_system_opts_default(&o);
        o.p_free_acceleration = 0.0;
        gx_system_def def, flat;
        tl_random_system(600 + seed, 1 + seed % 7, &o, &def);
        double g[3];
        tl_rng r;
        tl_rng_seed(&r, seed);
        tl_unit_vector(&r, g);
        for (int k = 0; k < 3; k++) def.gravity[k] = 9.81 * g[k];
        tl_system_def_copy(&flat, &def);
        memset(flat.gravity, 0, sizeof flat.gravity);
        gx_system *sys = tl_system_new_ok(&def), *sysf = tl_system_new_ok(&flat);
        tl_solve_ok(sys, sg);
        tl_solve_ok(sysf, s0);
        char label[96];
        double fs = 0, gs = 0, as = 0;
        for (size_t i = 0; i < def.n_loads; i++) {
            fs = fmax(fs, fmax(tl_maxabs(s0->joints[i].force, 3), tl_maxabs(s0->joints[i].moment, 3)));
            gs = fmax(gs, def.loads[i].body.mass * 9.81);
            as = fmax(as, tl_maxabs(s0->accelerations.loads[i].linear, 3));
        }
        gs = fmax(gs, def.carrier.mass * 9.81);
        as = fmax(as, tl_maxabs(s0->accelerations.carrier.linear, 3)) + 9.81;
        snprintf(label, sizeof label, "seed %llu: gravity changes no reaction", (unsigned long long)seed);
        for (size_t i = 0; i < def.n_loads; i++) {
            assert_vec_close_msg(sg->joints[i].force, s0->joints[i].force, 3, 0.0, 1e-12 * (fs + gs), label);
            assert_vec_close_msg(sg->joints[i].moment, s0->joints[i].moment, 3, 0.0, 1e-12 * (fs + gs), label);
        }
        /* and every body falls with g: carrier axes for the carrier, C g for a load */
        snprintf(label, sizeof label, "seed %llu: every body gains g", (unsigned long long)seed);
        double want[3];
        for (int k = 0; k < 3; k++) want[k] = s0->accelerations.carrier.linear[k] + def.gravity[k];
        assert_vec_close_msg(sg->accelerations.carrier.linear, want, 3, 0.0, 1e-12 * as, label);
        for (size_t i = 0; i < def.n_loads; i++) {
            double C[3][3], Cg[3];
            tl_load_C(&def.loads[i], C);
            tl_mat_vec(Cg, C, def.gravity);
            for (int k = 0; k < 3; k++) want[k] = s0->accelerations.loads[i].linear[k] + Cg[k];
            assert_vec_close_msg(sg->accelerations.loads[i].linear, want, 3, 0.0, 1e-12 * as, label);
            assert_vec_close_msg(sg->accelerations.loads[i].angular, s0->accelerations.loads[i].angular, 3, 0.0,
                                 1e-12 * as, label);
        }
        assert_close_msg(sg->min_delta_z, s0->min_delta_z, 1e-10, 1e-300, label);
        gx_system_free(sys);
        gx_system_free(sysf);
        tl_system_def_free(&flat);
        tl_system_def_free(&def);
    }
    gx_solution_free(sg);
    gx_solution_free(s0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed_load_moves_as_one_body),
        cmocka_unit_test(test_ball_joint_reaction_is_the_three_by_three_closed_form),
        cmocka_unit_test(test_prismatic_joint_transmits_nothing_along_its_rail),
        cmocka_unit_test(test_free_acceleration_equals_the_equivalent_active_input),
        cmocka_unit_test(test_gravity_on_active_bodies_changes_no_reaction),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
