/* Invariance (physics.md §7): turning the whole description (carrier axes by
   a rotation Q) turns the carrier-axes answers by Q and leaves the load-axes
   answers and ΔZ as they were; another basis of the same held directions
   changes the multipliers λ but not the reactions R, M. */
#include "testlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_SYSTEMS 300
#define RTOL 1e-11

static void rot(double v[3], const double Q[3][3])
{
    double t[3];
    tl_mat_vec(t, Q, v);
    memcpy(v, t, sizeof t);
}

/* Q I Qᵀ */
static void rot_tensor(double I[3][3], const double Q[3][3])
{
    double Qt[3][3], T[3][3];
    tl_transpose(Qt, Q);
    tl_mat_mul(T, Q, I);
    tl_mat_mul(I, T, Qt);
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++) I[i][j] = I[j][i] = 0.5 * (I[i][j] + I[j][i]);
}

/* Hamilton product p ⊗ q: R(p ⊗ q) = R(p) R(q). */
static void quat_mul(double out[4], const double p[4], const double q[4])
{
    double t[4] = {p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
                   p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
                   p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
                   p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0]};
    memcpy(out, t, sizeof t);
}

/* The description seen from carrier axes turned by Q (v' = Q v): every carrier-
   axes vector and the carrier's own quantities turn, a load's C_i becomes
   C_i Qᵀ (its quaternion q_Q ⊗ q), a load's own quantities stay. */
static void rotate_description(gx_system_def *d, const double qQ[4])
{
    double Q[3][3], Qt[3][3];
    tl_quat_to_R(Q, qQ);
    tl_transpose(Qt, Q);
    gx_body_def *c = &d->carrier;
    rot_tensor(c->inertia, TL_CM(Q));
    rot(c->angular_velocity, TL_CM(Q));
    rot(c->force, TL_CM(Q));
    rot(c->moment, TL_CM(Q));
    rot(c->linear, TL_CM(Q));
    rot(c->angular, TL_CM(Q));
    rot(d->gravity, TL_CM(Q));
    for (size_t i = 0; i < d->n_loads; i++) {
        gx_load_def *ld = &d->loads[i];
        if (ld->orientation_kind == GX_ORIENTATION_QUATERNION) {
            quat_mul(ld->quaternion, qQ, ld->quaternion);
        } else {
            double C[3][3];
            tl_load_C(ld, C);
            tl_mat_mul(ld->orientation, C, Qt);
            ld->orientation_kind = GX_ORIENTATION_MATRIX;
        }
        gx_joint_def *j = &ld->joint;
        rot(j->pole_carrier, TL_CM(Q));
        rot(j->axis, TL_CM(Q));
        rot(j->relative_velocity, TL_CM(Q));
        for (int k = 0; k < j->n_translation; k++) rot(j->translation[k], TL_CM(Q));
        for (int k = 0; k < j->n_rotation; k++) rot(j->rotation[k], TL_CM(Q));
    }
}

static double solution_force_scale(const gx_solution *s)
{
    double f = 0;
    for (size_t i = 0; i < s->n_joints; i++)
        f = fmax(f, fmax(tl_maxabs(s->joints[i].force, 3), tl_maxabs(s->joints[i].moment, 3)));
    return f > 0 ? f : 1.0;
}

static double solution_accel_scale(const gx_solution *s)
{
    double a = fmax(tl_maxabs(s->accelerations.carrier.linear, 3), tl_maxabs(s->accelerations.carrier.angular, 3));
    for (size_t i = 0; i < s->n_joints; i++)
        a = fmax(a, fmax(tl_maxabs(s->accelerations.loads[i].linear, 3),
                         tl_maxabs(s->accelerations.loads[i].angular, 3)));
    return a > 0 ? a : 1.0;
}

static void test_turning_every_frame_turns_the_answers(void **state)
{
    (void)state;
    gx_solution *s0 = gx_solution_new(), *s1 = gx_solution_new();
    tl_rng r;
    tl_rng_seed(&r, 4242);
    for (uint64_t seed = 1; seed <= N_SYSTEMS; seed++) {
        gx_system_def def, turned;
        tl_random_system(7000 + seed, 1 + seed % 8, NULL, &def);
        def.options.solver = (seed % 3 == 0) ? GX_SOLVER_DENSE : (seed % 3 == 1) ? GX_SOLVER_STRUCTURED
                                                                                  : GX_SOLVER_AUTO;
        tl_system_def_copy(&turned, &def);
        double qQ[4], Q[3][3];
        tl_random_quaternion(&r, qQ);
        tl_quat_to_R(Q, qQ);
        rotate_description(&turned, qQ);
        gx_system *sys0 = tl_system_new_ok(&def), *sys1 = tl_system_new_ok(&turned);
        tl_solve_ok(sys0, s0);
        tl_solve_ok(sys1, s1);
        double fs = solution_force_scale(s0), as = solution_accel_scale(s0);
        char label[128];
        snprintf(label, sizeof label, "seed %llu: reactions turn with the carrier axes", (unsigned long long)seed);
        for (size_t i = 0; i < def.n_loads; i++) {
            double want[3];
            tl_mat_vec(want, Q, s0->joints[i].force);
            assert_vec_close_msg(s1->joints[i].force, want, 3, 0.0, RTOL * fs, label);
            tl_mat_vec(want, Q, s0->joints[i].moment);
            assert_vec_close_msg(s1->joints[i].moment, want, 3, 0.0, RTOL * fs, label);
        }
        snprintf(label, sizeof label, "seed %llu: load-axes reactions do not change", (unsigned long long)seed);
        for (size_t i = 0; i < def.n_loads; i++) {
            assert_vec_close_msg(s1->joints[i].force_load_axes, s0->joints[i].force_load_axes, 3, 0.0, RTOL * fs,
                                 label);
            assert_vec_close_msg(s1->joints[i].moment_load_axes, s0->joints[i].moment_load_axes, 3, 0.0, RTOL * fs,
                                 label);
        }
        snprintf(label, sizeof label, "seed %llu: the carrier's accelerations turn", (unsigned long long)seed);
        double want[3];
        tl_mat_vec(want, Q, s0->accelerations.carrier.linear);
        assert_vec_close_msg(s1->accelerations.carrier.linear, want, 3, 0.0, RTOL * as, label);
        tl_mat_vec(want, Q, s0->accelerations.carrier.angular);
        assert_vec_close_msg(s1->accelerations.carrier.angular, want, 3, 0.0, RTOL * as, label);
        snprintf(label, sizeof label, "seed %llu: the loads' accelerations (own axes) do not change",
                 (unsigned long long)seed);
        for (size_t i = 0; i < def.n_loads; i++) {
            assert_vec_close_msg(s1->accelerations.loads[i].linear, s0->accelerations.loads[i].linear, 3, 0.0,
                                 RTOL * as, label);
            assert_vec_close_msg(s1->accelerations.loads[i].angular, s0->accelerations.loads[i].angular, 3, 0.0,
                                 RTOL * as, label);
        }
        snprintf(label, sizeof label, "seed %llu: dZ does not change", (unsigned long long)seed);
        assert_close_msg(s1->min_delta_z, s0->min_delta_z, 1e-10, 1e-300, label);
        for (size_t b = 0; b <= def.n_loads; b++)
            assert_close_msg(s1->delta_z_by_body[b], s0->delta_z_by_body[b], 0.0, 1e-10 * s0->min_delta_z, label);
        gx_system_free(sys0);
        gx_system_free(sys1);
        tl_system_def_free(&turned);
        tl_system_def_free(&def);
    }
    gx_solution_free(s0);
    gx_solution_free(s1);
}

/* d' = T d for an invertible T (n×n), rows rescaled: another basis of the span. */
static void remix(tl_rng *r, double d[3][3], int n, int orthonormalise)
{
    if (n == 0) return;
    double out[3][3] = {{0}};
    if (orthonormalise) {
        /* Gram–Schmidt of the given rows, in a shuffled order */
        int order[3] = {0, 1, 2};
        for (int k = n - 1; k > 0; k--) {
            int j = tl_int(r, 0, k);
            int t = order[k];
            order[k] = order[j];
            order[j] = t;
        }
        for (int k = 0; k < n; k++) {
            memcpy(out[k], d[order[k]], sizeof out[k]);
            for (int l = 0; l < k; l++) {
                double s = tl_dot(out[k], out[l]);
                for (int c = 0; c < 3; c++) out[k][c] -= s * out[l][c];
            }
            double len = tl_norm(out[k]);
            for (int c = 0; c < 3; c++) out[k][c] /= len;
        }
    } else {
        for (;;) {
            double T[3][3];
            for (int a = 0; a < n; a++)
                for (int b = 0; b < n; b++) T[a][b] = (a == b ? 1.0 : 0.0) + tl_uniform(r, -0.6, 0.6);
            double det = n == 1 ? T[0][0] : n == 2 ? T[0][0] * T[1][1] - T[0][1] * T[1][0] : 0;
            if (n == 3) {
                det = T[0][0] * (T[1][1] * T[2][2] - T[1][2] * T[2][1]) - T[0][1] * (T[1][0] * T[2][2] - T[1][2] * T[2][0]) +
                      T[0][2] * (T[1][0] * T[2][1] - T[1][1] * T[2][0]);
            }
            if (fabs(det) < 0.3) continue;
            for (int a = 0; a < n; a++)
                for (int b = 0; b < n; b++)
                    for (int c = 0; c < 3; c++) out[a][c] += T[a][b] * d[b][c];
            /* rows rescaled: the library normalises them */
            for (int a = 0; a < n; a++) {
                double s = tl_uniform(r, 0.5, 2.0) / tl_norm(out[a]);
                for (int c = 0; c < 3; c++) out[a][c] *= s;
            }
            break;
        }
    }
    memcpy(d, out, (size_t)n * sizeof out[0]);
}

static int is_orthonormal_rows(const double B[3][3], int n)
{
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            if (fabs(tl_dot(B[a], B[b]) - (a == b)) > 1e-12) return 0;
    return 1;
}

/* The reported basis and multipliers reproduce the reactions. */
static void check_multipliers(const gx_joint_result *jr, const char *label)
{
    double R[3] = {0, 0, 0}, M[3] = {0, 0, 0};
    for (int k = 0; k < jr->n_translation; k++)
        for (int c = 0; c < 3; c++) R[c] += jr->multipliers_translation[k] * jr->basis_translation[k][c];
    for (int k = 0; k < jr->n_rotation; k++)
        for (int c = 0; c < 3; c++) M[c] += jr->multipliers_rotation[k] * jr->basis_rotation[k][c];
    double s = fmax(tl_maxabs(jr->force, 3), tl_maxabs(jr->moment, 3)) + 1e-300;
    assert_vec_close_msg(R, jr->force, 3, 0.0, 1e-12 * s, label);
    assert_vec_close_msg(M, jr->moment, 3, 0.0, 1e-12 * s, label);
    for (int k = 0; k < jr->n_translation; k++) assert_close_msg(tl_norm(jr->basis_translation[k]), 1.0, 1e-14, 0, label);
    for (int k = 0; k < jr->n_rotation; k++) assert_close_msg(tl_norm(jr->basis_rotation[k]), 1.0, 1e-14, 0, label);
}

static void test_another_basis_of_the_held_directions_changes_no_reaction(void **state)
{
    (void)state;
    gx_solution *s0 = gx_solution_new(), *s1 = gx_solution_new();
    tl_rng r;
    tl_rng_seed(&r, 99);
    int changed_lambda = 0, rebased = 0;
    for (uint64_t seed = 1; seed <= N_SYSTEMS; seed++) {
        gx_system_def def, alt;
        tl_random_system(8000 + seed, 1 + seed % 8, NULL, &def);
        def.options.solver = (seed & 1) ? GX_SOLVER_DENSE : GX_SOLVER_STRUCTURED;
        tl_system_def_copy(&alt, &def);
        for (size_t i = 0; i < alt.n_loads; i++) {
            gx_joint_def *j = &alt.loads[i].joint;
            if (j->type == GX_JOINT_CUSTOM) {
                int ortho = tl_int(&r, 0, 1);
                remix(&r, j->translation, j->n_translation, ortho);
                remix(&r, j->rotation, j->n_rotation, ortho);
                rebased++;
            } else if (j->has_axis) {
                /* the same joint about −e, scaled: same held directions */
                double s = -tl_uniform(&r, 0.2, 5.0);
                for (int c = 0; c < 3; c++) j->axis[c] *= s;
                rebased++;
            }
        }
        gx_system *sys0 = tl_system_new_ok(&def), *sys1 = tl_system_new_ok(&alt);
        tl_solve_ok(sys0, s0);
        tl_solve_ok(sys1, s1);
        double fs = solution_force_scale(s0), as = solution_accel_scale(s0);
        char label[128];
        for (size_t i = 0; i < def.n_loads; i++) {
            const gx_joint_result *a = &s0->joints[i], *b = &s1->joints[i];
            snprintf(label, sizeof label, "seed %llu load %zu (%s): another basis, same R and M",
                     (unsigned long long)seed, i, gx_joint_type_name(a->type));
            assert_vec_close_msg(b->force, a->force, 3, 0.0, RTOL * fs, label);
            assert_vec_close_msg(b->moment, a->moment, 3, 0.0, RTOL * fs, label);
            assert_vec_close_msg(b->force_load_axes, a->force_load_axes, 3, 0.0, RTOL * fs, label);
            assert_int_equal(a->n_translation, b->n_translation);
            assert_int_equal(a->n_rotation, b->n_rotation);
            snprintf(label, sizeof label, "seed %llu load %zu: multipliers x basis = reaction", (unsigned long long)seed,
                     i);
            check_multipliers(a, label);
            check_multipliers(b, label);
            if (def.loads[i].joint.type == GX_JOINT_CUSTOM) {
                double dl = 0;
                for (int k = 0; k < a->n_translation; k++)
                    dl = fmax(dl, fabs(a->multipliers_translation[k] - b->multipliers_translation[k]));
                for (int k = 0; k < a->n_rotation; k++)
                    dl = fmax(dl, fabs(a->multipliers_rotation[k] - b->multipliers_rotation[k]));
                if (dl > 1e-6 * fs) changed_lambda++;
            }
        }
        snprintf(label, sizeof label, "seed %llu: another basis, same motion", (unsigned long long)seed);
        assert_vec_close_msg(s1->accelerations.carrier.linear, s0->accelerations.carrier.linear, 3, 0.0, RTOL * as,
                             label);
        assert_vec_close_msg(s1->accelerations.carrier.angular, s0->accelerations.carrier.angular, 3, 0.0, RTOL * as,
                             label);
        for (size_t i = 0; i < def.n_loads; i++) {
            assert_vec_close_msg(s1->accelerations.loads[i].linear, s0->accelerations.loads[i].linear, 3, 0.0,
                                 RTOL * as, label);
            assert_vec_close_msg(s1->accelerations.loads[i].angular, s0->accelerations.loads[i].angular, 3, 0.0,
                                 RTOL * as, label);
        }
        assert_close_msg(s1->min_delta_z, s0->min_delta_z, 1e-10, 1e-300, label);
        gx_system_free(sys0);
        gx_system_free(sys1);
        tl_system_def_free(&alt);
        tl_system_def_free(&def);
    }
    /* the rebasing did something: λ of the custom joints moved */
    assert_true(rebased > N_SYSTEMS);
    assert_true(changed_lambda > 20);
    gx_solution_free(s0);
    gx_solution_free(s1);
}

/* Named joints: the library's basis for a fixed joint's six rows is its own
   choice; whatever it is, the reported basis is orthonormal and the
   multipliers along it give R and M. */
static void test_named_joints_report_an_orthonormal_basis(void **state)
{
    (void)state;
    gx_solution *s = gx_solution_new();
    for (uint64_t seed = 1; seed <= 60; seed++) {
        tl_system_opts o;
        tl_system_opts_default(&o);
        o.joint_types = TL_ALL_JOINTS & ~TL_JOINT_BIT(GX_JOINT_CUSTOM);
        gx_system_def def;
        tl_random_system(9000 + seed, 6, &o, &def);
        gx_system *sys = tl_system_new_ok(&def);
        tl_solve_ok(sys, s);
        for (size_t i = 0; i < def.n_loads; i++) {
            const gx_joint_result *jr = &s->joints[i];
            tl_held h;
            tl_held_directions(&def.loads[i].joint, &h);
            assert_int_equal(jr->n_translation, h.nv);
            assert_int_equal(jr->n_rotation, h.nw);
            assert_true(is_orthonormal_rows(TL_CM(jr->basis_translation), jr->n_translation));
            assert_true(is_orthonormal_rows(TL_CM(jr->basis_rotation), jr->n_rotation));
            /* and it spans the test's held directions: no component along the test's free ones */
            for (int k = 0; k < jr->n_translation; k++)
                for (int f = 0; f < h.nfv; f++)
                    assert_close_msg(tl_dot(jr->basis_translation[k], h.Fv[f]), 0.0, 0.0, 1e-12, "held translation span");
            for (int k = 0; k < jr->n_rotation; k++)
                for (int f = 0; f < h.nfw; f++)
                    assert_close_msg(tl_dot(jr->basis_rotation[k], h.Fw[f]), 0.0, 0.0, 1e-12, "held rotation span");
            check_multipliers(jr, "named joint: multipliers x basis = reaction");
        }
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    gx_solution_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_turning_every_frame_turns_the_answers),
        cmocka_unit_test(test_another_basis_of_the_held_directions_changes_no_reaction),
        cmocka_unit_test(test_named_joints_report_an_orthonormal_basis),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
