/*
 * Coulomb friction in the joints (physics.md §4, issue 3): closed forms for a
 * rail, a hinge and a cylindrical joint; the Coulomb conditions at convergence
 * on seeded random systems; stick and slip from rest; the two methods, the
 * Painlevé regime and the iteration history.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testlib.h"

/* ---------------------------------------------------------------- helpers */

/* absolute tolerances: |got − want| ≤ tol, componentwise for vectors */
#define CLOSE(got, want, tol) assert_close((got), (want), 0.0, (tol))
#define CLOSE3(got, want, tol) assert_vec_close((got), (want), 3, 0.0, (tol))

static double norm3(const double *a) { return tl_norm(a); }
static double dot3(const double *a, const double *b) { return tl_dot(a, b); }
static void set3(double *o, double x, double y, double z) { o[0] = x; o[1] = y; o[2] = z; }

static void diag_body(gx_body_def *b, const char *name, double m, double ixx, double iyy, double izz)
{
    b->name = name;
    b->mass = m;
    memset(b->inertia, 0, sizeof b->inertia);
    b->inertia[0][0] = ixx;
    b->inertia[1][1] = iyy;
    b->inertia[2][2] = izz;
}

static void free_acc(gx_body_def *b, double ax, double ay, double az, double ex, double ey, double ez)
{
    b->motion = GX_MOTION_FREE_ACCELERATION;
    set3(b->linear, ax, ay, az);
    set3(b->angular, ex, ey, ez);
}

/* Solve def into sol; the system is returned for the caller to free. */
static gx_system *solve_ok(const gx_system_def *def, gx_solution *sol)
{
    gx_system *sys = tl_system_new_ok(def);
    tl_solve_ok(sys, sol);
    return sys;
}

static void assert_solution_finite(const gx_solution *s)
{
    for (size_t j = 0; j < s->n_joints; j++) {
        const gx_joint_result *r = &s->joints[j];
        assert_all_finite(r->force, 3, "force");
        assert_all_finite(r->moment, 3, "moment");
        assert_all_finite(r->friction_force, 3, "friction_force");
        assert_all_finite(r->friction_moment, 3, "friction_moment");
    }
    assert_all_finite(s->accelerations.carrier.linear, 3, "carrier linear");
    assert_all_finite(s->accelerations.carrier.angular, 3, "carrier angular");
    assert_all_finite(&s->min_delta_z, 1, "min_delta_z");
    for (size_t h = 0; h < s->friction.n_history; h++) {
        assert_all_finite(&s->friction.history[h].min_delta_z, 1, "history min_delta_z");
        assert_all_finite(&s->friction.history[h].relative_change, 1, "history relative_change");
    }
}

static const char *warning_list(const gx_solution *s)
{
    static char buf[256];
    buf[0] = 0;
    for (size_t k = 0; k < s->n_warnings; k++) {
        strncat(buf, k ? "," : "", sizeof buf - strlen(buf) - 1);
        strncat(buf, s->warnings[k].code, sizeof buf - strlen(buf) - 1);
    }
    return buf;
}

/* ---------------------------------------------------------------- closed forms */

/* Carrier and one load whose pole sits at both centres of mass: translations
   and rotations decouple, so the reaction is the reduced mass times the
   relative free acceleration in the held directions and does not depend on
   friction. */
typedef struct pair {
    gx_system_def def;
    gx_load_def load;
} pair;

static void pair_init(pair *p, gx_joint_type type, double mu, double rf)
{
    gx_system_def_init(&p->def);
    p->def.loads = &p->load;
    p->def.n_loads = 1;
    diag_body(&p->def.carrier, "carrier", 5000, 8000, 9000, 10000);
    free_acc(&p->def.carrier, 0.3, -0.2, 1.5, 0.01, -0.02, 0.03);
    gx_load_def_init(&p->load);
    diag_body(&p->load.body, "load", 200, 30, 40, 50);
    free_acc(&p->load.body, 2.0, 0.5, -8.0, 0.1, 0.2, -0.3);
    p->load.joint.type = type;
    p->load.joint.has_axis = 1;
    set3(p->load.joint.axis, 0, 0, 1);
    p->load.joint.has_friction = 1;
    p->load.joint.friction_coefficient = mu;
    p->load.joint.friction_radius = rf;
}

static const double M0 = 5000, M1 = 200;
static const double I0[3] = {8000, 9000, 10000}, I1[3] = {30, 40, 50};

static void test_rail_slip_closed_form(void **state)
{
    (void)state;
    pair p;
    pair_init(&p, GX_JOINT_PRISMATIC, 0.2, 0.0);
    set3(p.load.joint.axis, 1, 0, 0);
    set3(p.load.joint.relative_velocity, -1.5, 0, 0);
    gx_solution *s = gx_solution_new();
    gx_system *sys = solve_ok(&p.def, s);

    double mred = M0 * M1 / (M0 + M1);
    double a1[3] = {2.0, 0.5, -8.0}, a0[3] = {0.3, -0.2, 1.5};
    double R[3] = {0, -mred * (a1[1] - a0[1]), -mred * (a1[2] - a0[2])};
    double N = norm3(R), mu = 0.2;
    double F[3] = {mu * N, 0, 0};   /* velocity −x: friction on the load +x */
    double tolF = 1e-12 * N;
    const gx_joint_result *j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_true(s->friction.active);
    assert_true(s->friction.iterations <= 3);
    assert_int_equal(j->slide, GX_STATE_SLIP);
    assert_int_equal(j->turn, GX_STATE_NONE);
    assert_int_equal(j->state, GX_STATE_SLIP);
    CLOSE3(j->force, R, tolF);
    CLOSE3(j->friction_force, F, tolF);
    CLOSE(norm3(j->friction_moment), 0, tolF);
    /* the couple: rotations locked together, (I1⁻¹ + I0⁻¹) M = −(α1 − α0) */
    double al1[3] = {0.1, 0.2, -0.3}, al0[3] = {0.01, -0.02, 0.03}, Mc[3];
    for (int k = 0; k < 3; k++) Mc[k] = -(al1[k] - al0[k]) / (1 / I1[k] + 1 / I0[k]);
    CLOSE3(j->moment, Mc, 1e-12 * N);
    /* accelerations: the load along the rail feels friction only */
    double v1[3], v0[3];
    for (int k = 0; k < 3; k++) {
        v1[k] = a1[k] + (R[k] + F[k]) / M1;
        v0[k] = a0[k] - (R[k] + F[k]) / M0;
    }
    CLOSE3(s->accelerations.loads[0].linear, v1, 1e-12);
    CLOSE3(s->accelerations.carrier.linear, v0, 1e-12);
    CLOSE(s->accelerations.loads[0].linear[0], a1[0] + mu * N / M1, 1e-12);
    CLOSE(s->accelerations.loads[0].linear[1] - s->accelerations.carrier.linear[1], 0, 1e-12);
    CLOSE(s->accelerations.loads[0].linear[2] - s->accelerations.carrier.linear[2], 0, 1e-12);
    assert_int_equal(s->diagnostics.constraint_rows, 5);
    gx_system_free(sys);

    /* the same rail tilted, the load turned: translation closed form unchanged */
    double e[3] = {1 / sqrt(3.0), -1 / sqrt(3.0), 1 / sqrt(3.0)};
    memcpy(p.load.joint.axis, e, sizeof e);
    for (int k = 0; k < 3; k++) p.load.joint.relative_velocity[k] = 0.7 * e[k];
    static const double Cl[3][3] = {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};
    p.load.orientation_kind = GX_ORIENTATION_MATRIX;
    memcpy(p.load.orientation, Cl, sizeof Cl);
    /* free accelerations are given in own axes: a1 (carrier) = Cᵀ a1_own */
    double a1c[3];
    tl_matT_vec(a1c, Cl, p.load.body.linear);
    sys = solve_ok(&p.def, s);
    double rel[3], along = 0;
    for (int k = 0; k < 3; k++) rel[k] = a1c[k] - a0[k];
    along = dot3(rel, e);
    for (int k = 0; k < 3; k++) R[k] = -mred * (rel[k] - along * e[k]);
    N = norm3(R);
    for (int k = 0; k < 3; k++) F[k] = -mu * N * e[k];
    j = &s->joints[0];
    assert_true(s->friction.converged);
    CLOSE3(j->force, R, 1e-12 * N);
    CLOSE3(j->friction_force, F, 1e-12 * N);
    double got1[3];
    tl_matT_vec(got1, Cl, s->accelerations.loads[0].linear);   /* own axes -> carrier axes */
    CLOSE(dot3(got1, e), dot3(a1c, e) - mu * N / M1, 1e-12);
    gx_system_free(sys);
    gx_solution_free(s);
}

static void test_hinge_pin_friction(void **state)
{
    (void)state;
    pair p;
    double mu = 0.25, rf = 0.05, w = 3.0;
    pair_init(&p, GX_JOINT_REVOLUTE, mu, rf);
    p.load.body.has_angular_velocity = 1;
    set3(p.load.body.angular_velocity, 0, 0, w);
    gx_solution *s = gx_solution_new();
    gx_system *sys = solve_ok(&p.def, s);
    double mred = M0 * M1 / (M0 + M1);
    double a1[3] = {2.0, 0.5, -8.0}, a0[3] = {0.3, -0.2, 1.5};
    double al1[3] = {0.1, 0.2, -0.3}, al0[3] = {0.01, -0.02, 0.03};
    double R[3], Mc[3];
    for (int k = 0; k < 3; k++) R[k] = -mred * (a1[k] - a0[k]);
    for (int k = 0; k < 2; k++) Mc[k] = -(al1[k] - al0[k]) / (1 / I1[k] + 1 / I0[k]);
    Mc[2] = 0;
    double N = norm3(R), Mf = mu * rf * N;
    const gx_joint_result *j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_int_equal(j->slide, GX_STATE_NONE);
    assert_int_equal(j->turn, GX_STATE_SLIP);
    CLOSE3(j->force, R, 1e-12 * N);
    CLOSE3(j->moment, Mc, 1e-12 * N);
    double want_mf[3] = {0, 0, -Mf};   /* opposite the relative angular velocity +z */
    CLOSE3(j->friction_moment, want_mf, 1e-12 * N);
    CLOSE(norm3(j->friction_force), 0, 0);
    CLOSE(s->accelerations.loads[0].angular[2], al1[2] - Mf / I1[2], 1e-12);
    CLOSE(s->accelerations.carrier.angular[2], al0[2] + Mf / I0[2], 1e-12);
    gx_system_free(sys);

    /* turning the other way reverses the moment; r_f = 0 means no turning friction */
    p.load.body.angular_velocity[2] = -w;
    sys = solve_ok(&p.def, s);
    CLOSE(s->joints[0].friction_moment[2], Mf, 1e-12 * N);
    gx_system_free(sys);
    p.load.joint.friction_radius = 0;
    sys = solve_ok(&p.def, s);
    assert_int_equal(s->joints[0].turn, GX_STATE_NONE);
    CLOSE(norm3(s->joints[0].friction_moment), 0, 0);
    gx_system_free(sys);
    gx_solution_free(s);
}

static void test_cylindrical_both_slip(void **state)
{
    (void)state;
    pair p;
    double mu = 0.3, rf = 0.1;
    pair_init(&p, GX_JOINT_CYLINDRICAL, mu, rf);
    set3(p.load.joint.relative_velocity, 0, 0, 0.8);
    p.load.body.has_angular_velocity = 1;
    set3(p.load.body.angular_velocity, 0, 0, -2);
    gx_solution *s = gx_solution_new();
    gx_system *sys = solve_ok(&p.def, s);
    double mred = M0 * M1 / (M0 + M1);
    double a1[3] = {2.0, 0.5, -8.0}, a0[3] = {0.3, -0.2, 1.5};
    double al1[3] = {0.1, 0.2, -0.3}, al0[3] = {0.01, -0.02, 0.03};
    double R[3] = {-mred * (a1[0] - a0[0]), -mred * (a1[1] - a0[1]), 0}, Mc[3];
    for (int k = 0; k < 2; k++) Mc[k] = -(al1[k] - al0[k]) / (1 / I1[k] + 1 / I0[k]);
    Mc[2] = 0;
    double N = norm3(R);
    const gx_joint_result *j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_int_equal(j->slide, GX_STATE_SLIP);
    assert_int_equal(j->turn, GX_STATE_SLIP);
    assert_int_equal(j->state, GX_STATE_SLIP);
    double F[3] = {0, 0, -mu * N}, Q[3] = {0, 0, mu * rf * N};
    CLOSE3(j->force, R, 1e-12 * N);
    CLOSE3(j->moment, Mc, 1e-12 * N);
    CLOSE3(j->friction_force, F, 1e-12 * N);
    CLOSE3(j->friction_moment, Q, 1e-12 * N);
    CLOSE(s->accelerations.loads[0].linear[2], a1[2] - mu * N / M1, 1e-12);
    CLOSE(s->accelerations.carrier.linear[2], a0[2] + mu * N / M0, 1e-12);
    CLOSE(s->accelerations.loads[0].angular[2], al1[2] + mu * rf * N / I1[2], 1e-12);
    CLOSE(s->accelerations.carrier.angular[2], al0[2] - mu * rf * N / I0[2], 1e-12);
    assert_int_equal(s->diagnostics.constraint_rows, 4);
    gx_system_free(sys);
    gx_solution_free(s);
}

/* ---------------------------------------------------------------- at rest: stick or slip */

/* Cylindrical joint at rest: relative free accelerations along the axis az
   and about it ez; N = mred |(a1 − a0)_xy| = 5 mred. */
static gx_system *cyl_rest(gx_solution *s, double mu, double rf, double az, double ez)
{
    pair p;
    pair_init(&p, GX_JOINT_CYLINDRICAL, mu, rf);
    free_acc(&p.def.carrier, 0, 0, 0, 0, 0, 0);
    free_acc(&p.load.body, 3, -4, az, 0, 0, ez);
    return solve_ok(&p.def, s);
}

static void test_cylindrical_rest_stick_and_slip(void **state)
{
    (void)state;
    double mred = M0 * M1 / (M0 + M1), ired = 1 / (1 / I1[2] + 1 / I0[2]);
    double N = 5 * mred, mu = 0.5, rf = 0.2;
    gx_solution *s = gx_solution_new();

    /* both stick: holding force mred·az ≤ μN, holding moment ired·ez ≤ μ r_f N */
    double az = 0.4, ez = 0.3;
    assert_true(mred * az < mu * N && ired * ez < mu * rf * N);
    gx_system *sys = cyl_rest(s, mu, rf, az, ez);
    const gx_joint_result *j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_int_equal(j->slide, GX_STATE_STICK);
    assert_int_equal(j->turn, GX_STATE_STICK);
    assert_int_equal(j->state, GX_STATE_STICK);
    assert_int_equal(s->diagnostics.constraint_rows, 6);
    CLOSE(norm3(j->force), N, 1e-12 * N);
    double H[3] = {0, 0, -mred * az}, Hm[3] = {0, 0, -ired * ez};
    CLOSE3(j->friction_force, H, 1e-12 * N);
    CLOSE3(j->friction_moment, Hm, 1e-12 * N);
    assert_true(norm3(j->friction_force) <= mu * N * (1 + 1e-9));
    assert_true(norm3(j->friction_moment) <= mu * rf * N * (1 + 1e-9));
    CLOSE(s->accelerations.loads[0].linear[2], s->accelerations.carrier.linear[2], 1e-12);
    CLOSE(s->accelerations.loads[0].angular[2], s->accelerations.carrier.angular[2], 1e-12);
    gx_system_free(sys);

    /* the slide sticks, the turn slips (ired·ez > μ r_f N): the moment is μ r_f N against ez */
    ez = 4.0;
    assert_true(ired * ez > mu * rf * N);
    sys = cyl_rest(s, mu, rf, az, ez);
    j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_int_equal(j->slide, GX_STATE_STICK);
    assert_int_equal(j->turn, GX_STATE_SLIP);
    assert_int_equal(j->state, GX_STATE_STICK);
    assert_int_equal(s->diagnostics.constraint_rows, 5);
    CLOSE3(j->friction_force, H, 1e-12 * N);
    double Qs[3] = {0, 0, -mu * rf * N};
    CLOSE3(j->friction_moment, Qs, 1e-9 * N);
    CLOSE(s->accelerations.loads[0].angular[2], ez - mu * rf * N / I1[2], 1e-9);
    /* it still turns the way the ideal joint would */
    assert_true(s->accelerations.loads[0].angular[2] - s->accelerations.carrier.angular[2] > 0);
    gx_system_free(sys);

    /* the reverse: slide slips (mred·|az| > μN) backwards, turn sticks */
    az = -3.0; ez = 0.3;
    sys = cyl_rest(s, mu, rf, az, ez);
    j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_int_equal(j->slide, GX_STATE_SLIP);
    assert_int_equal(j->turn, GX_STATE_STICK);
    double Fs[3] = {0, 0, mu * N};
    CLOSE3(j->friction_force, Fs, 1e-9 * N);
    double rel = s->accelerations.loads[0].linear[2] - s->accelerations.carrier.linear[2];
    CLOSE(rel, az + mu * N / M1 + mu * N / M0, 1e-9);
    assert_true(rel < 0);
    gx_system_free(sys);
    gx_solution_free(s);
}

/* Prismatic along x, pushed along it by ax, pressed by 9.8 m/s², sliding at vx. */
static gx_system *rail_moving(gx_solution *s, double mu, double ax, double vx)
{
    pair p;
    pair_init(&p, GX_JOINT_PRISMATIC, mu, 0);
    set3(p.load.joint.axis, 1, 0, 0);
    set3(p.load.joint.relative_velocity, vx, 0, 0);
    free_acc(&p.def.carrier, 0, 0, 0, 0, 0, 0);
    free_acc(&p.load.body, ax, 0, -9.8, 0, 0, 0);
    return solve_ok(&p.def, s);
}

static gx_system *rail_rest(gx_solution *s, double mu, double ax) { return rail_moving(s, mu, ax, 0.0); }

static void test_rail_rest_stick_or_slip(void **state)
{
    (void)state;
    double mred = M0 * M1 / (M0 + M1), N = 9.8 * mred;
    gx_solution *s = gx_solution_new();

    /* μ = 0.3: holding mred·1 ≤ 0.3·9.8·mred: sticks */
    gx_system *sys = rail_rest(s, 0.3, 1.0);
    const gx_joint_result *j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_int_equal(j->slide, GX_STATE_STICK);
    assert_int_equal(s->diagnostics.constraint_rows, 6);
    CLOSE(j->friction_force[0], -mred * 1.0, 1e-12 * N);
    CLOSE(s->accelerations.loads[0].linear[0], s->accelerations.carrier.linear[0], 1e-12);
    CLOSE(norm3(j->force), N, 1e-12 * N);
    gx_system_free(sys);

    /* μ = 0.05: slips from rest, friction against the impending motion (+x) */
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        sys = rail_rest(s, 0.05, 1.0 * sgn);
        j = &s->joints[0];
        assert_true(s->friction.converged);
        assert_int_equal(j->slide, GX_STATE_SLIP);
        assert_int_equal(s->diagnostics.constraint_rows, 5);
        CLOSE(j->friction_force[0], -sgn * 0.05 * N, 1e-12 * N);
        double rel = s->accelerations.loads[0].linear[0] - s->accelerations.carrier.linear[0];
        CLOSE(rel, sgn * (1.0 - 0.05 * N / mred), 1e-12);
        assert_true(rel * sgn > 0);
        gx_system_free(sys);
    }

    /* no impending motion at all (≤ 1e-12): the channel starts and stays stuck, holding nothing */
    sys = rail_rest(s, 0.05, 0.0);
    j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_int_equal(j->slide, GX_STATE_STICK);
    CLOSE(norm3(j->friction_force), 0, 1e-12 * N);
    gx_system_free(sys);

    /* an impending acceleration at most 1e-12 is none: stuck from the start */
    sys = rail_rest(s, 0.05, 5e-13);
    assert_int_equal(s->joints[0].slide, GX_STATE_STICK);
    assert_int_equal(s->friction.rounds, 1);
    CLOSE(s->joints[0].friction_force[0], -mred * 5e-13, 1e-12 * N);
    gx_system_free(sys);
    sys = rail_rest(s, 0.05, 1e-11);   /* defined, and held by friction: slips, then sticks */
    assert_int_equal(s->joints[0].slide, GX_STATE_STICK);
    assert_int_equal(s->friction.rounds, 2);
    gx_system_free(sys);

    /* relative velocity at most 1e-9 m/s is rest: it may stick; above, it slips against it */
    sys = rail_moving(s, 0.3, 1.0, 5e-10);
    assert_int_equal(s->joints[0].slide, GX_STATE_STICK);
    gx_system_free(sys);
    sys = rail_moving(s, 0.3, 1.0, -2e-9);
    assert_int_equal(s->joints[0].slide, GX_STATE_SLIP);
    CLOSE(s->joints[0].friction_force[0], 0.3 * N, 1e-12 * N);   /* against v, not against the push */
    gx_system_free(sys);

    /* exactly at the limit μN = mred·ax: sticks (holding within 1e-9 of μN) */
    sys = rail_rest(s, 0.1, 0.98);
    j = &s->joints[0];
    assert_true(s->friction.converged);
    assert_true(norm3(j->friction_force) <= 0.1 * N * (1 + 1e-9));
    gx_system_free(sys);
    gx_solution_free(s);
}

/* ---------------------------------------------------------------- Coulomb conditions, random */

/* A random system with friction on every joint; about p_rest of the joints
   left at relative rest (no relative velocity, the carrier's angular velocity). */
static void random_friction_system(uint64_t seed, size_t n, double p_rest, gx_system_def *def)
{
    tl_system_opts o;
    tl_system_opts_default(&o);
    o.p_friction = 1.0;
    tl_random_system(seed, n, &o, def);
    tl_rng r;
    tl_rng_seed(&r, seed ^ 0xf1c7u);
    for (size_t i = 0; i < n; i++) {
        gx_joint_def *j = &def->loads[i].joint;
        j->has_friction = 1;
        if (j->friction_coefficient < 0.02) j->friction_coefficient = 0.02;
        if (tl_uniform01(&r) < p_rest) {
            set3(j->relative_velocity, 0, 0, 0);
            def->loads[i].body.has_angular_velocity = 0;
        }
    }
}

/* Relative acceleration of joint i (carrier axes), J_i q̈ + c_i, from q. */
static void rel_acc(const tl_model *m, const double *q, size_t i, double *lin, double *ang)
{
    const tl_joint *j = &m->joint[i];
    const double *q0 = q, *qi = q + 6 * (1 + i);
    double t[3], u[3];
    tl_cross(t, qi + 3, j->rho);
    tl_cross(u, q0 + 3, j->r0);
    for (int k = 0; k < 3; k++) {
        lin[k] = qi[k] + t[k] - q0[k] - u[k] + j->cv[k];
        ang[k] = qi[3 + k] - q0[3 + k] + j->cw[k];
    }
}

/* Project v on the span of the n orthonormal rows F. */
static void project(const double (*F)[3], int n, const double *v, double *out)
{
    set3(out, 0, 0, 0);
    for (int k = 0; k < n; k++) {
        double d = tl_dot(F[k], v);
        for (int c = 0; c < 3; c++) out[c] += d * F[k][c];
    }
}

typedef struct coulomb_stats { int slip_v, slip_rest, stick, joints; } coulomb_stats;

/* The Coulomb conditions of every friction channel of s (physics.md §4). */
static void check_coulomb(const gx_system_def *def, const gx_solution *s, uint64_t seed, coulomb_stats *st)
{
    tl_model m;
    tl_model_build(&m, def);
    double *q = malloc(6 * (m.n + 1) * sizeof *q);
    assert_non_null(q);
    tl_solution_q(&m, s, q);
    double xs = 0;
    for (size_t j = 0; j < s->n_joints; j++)
        xs += dot3(s->joints[j].force, s->joints[j].force) + dot3(s->joints[j].moment, s->joints[j].moment);
    xs = sqrt(xs);
    double tol = def->options.friction_tolerance;
    char label[160];
    for (size_t jj = 0; jj < s->n_joints; jj++) {
        const gx_joint_result *r = &s->joints[jj];
        size_t i = r->load;
        const gx_joint_def *jd = &def->loads[i].joint;
        const tl_joint *tj = &m.joint[i];
        double mu = jd->friction_coefficient, N = norm3(r->force);
        double lin[3], ang[3], wrel[3];
        rel_acc(&m, q, i, lin, ang);
        for (int k = 0; k < 3; k++) wrel[k] = m.body[1 + i].w[k] - m.body[0].w[k];
        double ascale = 1 + norm3(lin) + norm3(ang);
        st->joints++;
        for (int ch = 0; ch < 2; ch++) {
            gx_friction_state stt = ch ? r->turn : r->slide;
            const double *F = ch ? r->friction_moment : r->friction_force;
            double radius = ch ? jd->friction_radius : 1.0;
            double lim = mu * N * radius;
            /* friction follows N of the iteration before: tolerance × ‖x‖ */
            double slack = 10 * tol * xs * mu * radius + 1e-12 * lim;
            const double (*Fr)[3] = ch ? TL_CM(tj->held.Fw) : TL_CM(tj->held.Fv);
            int nfree = ch ? tj->held.nfw : tj->held.nfv;
            double vel[3], a[3];
            project(Fr, nfree, ch ? wrel : tj->vrel, vel);
            project(Fr, nfree, ch ? ang : lin, a);
            snprintf(label, sizeof label, "seed %llu joint %zu (%s) %s", (unsigned long long)seed, i,
                     gx_joint_type_name(jd->type), ch ? "turn" : "slide");
            int expect_channel = nfree > 0 && mu > 0 && radius > 0;
            if (stt == GX_STATE_NONE) {
                if (expect_channel) fail_msg("%s: a friction channel in state none", label);
                assert_close_msg(norm3(F), 0, 0, 0, label);
                continue;
            }
            if (!expect_channel) fail_msg("%s: state %s but no channel", label, gx_friction_state_name(stt));
            if (stt == GX_STATE_SLIP) {
                /* |F| = μN (μ r_f N) */
                assert_close_msg(norm3(F), lim, 0, slack, label);
                if (norm3(vel) > 1e-9) {
                    st->slip_v++;
                    /* against the relative velocity: F = −|F| v/|v| */
                    double want[3];
                    for (int k = 0; k < 3; k++) want[k] = -norm3(F) * vel[k] / norm3(vel);
                    assert_vec_close_msg(F, want, 3, 1e-12, 1e-300, label);
                } else {
                    st->slip_rest++;
                    /* from rest: in the free directions only, and against the
                       relative acceleration that results (else it would stick) */
                    double fp[3];
                    project(Fr, nfree, F, fp);
                    assert_vec_close_msg(fp, F, 3, 1e-12, 0, label);
                    /* (N = 0, e.g. a custom joint holding no translation: no friction to check) */
                    if (lim > 0 && norm3(a) > 1e-9 * ascale && !(dot3(F, a) < 0))
                        fail_msg("%s: slipping from rest but F·a = %g ≥ 0", label, dot3(F, a));
                    if (lim > 0 && nfree == 1 && norm3(a) > 1e-9 * ascale) {
                        double want[3];
                        for (int k = 0; k < 3; k++) want[k] = -norm3(F) * a[k] / norm3(a);
                        assert_vec_close_msg(F, want, 3, 1e-9, 0, label);
                    }
                }
            } else {
                st->stick++;
                if (norm3(vel) > 1e-9) fail_msg("%s: sticks while moving (|v| = %g)", label, norm3(vel));
                if (norm3(F) > lim * (1 + 1e-9))
                    fail_msg("%s: holding %.17g > μN %.17g", label, norm3(F), lim);
                /* held: no relative acceleration in the free directions */
                if (norm3(a) > 1e-9 * ascale) fail_msg("%s: stuck channel accelerates (%g)", label, norm3(a));
            }
        }
    }
    free(q);
    tl_model_free(&m);
}

static void test_coulomb_conditions_random(void **state)
{
    (void)state;
    gx_solution *s = gx_solution_new();
    coulomb_stats st = {0, 0, 0, 0};
    int not_converged = 0, fallback = 0, max_rounds = 0;
    for (uint64_t seed = 1; seed <= 300; seed++) {
        gx_system_def def;
        size_t n = 1 + (size_t)(seed % 9);
        random_friction_system(seed, n, seed % 3 == 0 ? 0.8 : 0.25, &def);
        def.options.friction_method = seed % 2 ? GX_FRICTION_ACCELERATED : GX_FRICTION_FIXED_POINT;
        def.options.friction_max_iterations = 1000;
        gx_system *sys = solve_ok(&def, s);
        assert_solution_finite(s);
        if (!s->friction.converged) {
            not_converged++;
            print_message("seed %llu: not converged (%s, %d iterations, %d rounds; %s)\n", (unsigned long long)seed,
                          gx_friction_method_name(s->friction.method), s->friction.iterations, s->friction.rounds,
                          warning_list(s));
        } else {
            if (s->friction.rounds > max_rounds) max_rounds = s->friction.rounds;
            /* the last round's history, whatever the number of rounds */
            assert_int_equal((int)s->friction.n_history, s->friction.iterations + 1);
            if (s->friction.iterations > 0)
                assert_true(s->friction.history[s->friction.n_history - 1].relative_change < def.options.friction_tolerance);
            if (s->friction.method != def.options.friction_method) fallback++;
            check_coulomb(&def, s, seed, &st);
        }
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    print_message("coulomb: %d joints; %d channels slip with velocity, %d slip from rest, %d stick; %d fallbacks; "
                  "up to %d stick/slip rounds\n", st.joints, st.slip_v, st.slip_rest, st.stick, fallback, max_rounds);
    assert_int_equal(not_converged, 0);
    assert_true(st.slip_v > 100 && st.slip_rest > 10 && st.stick > 10);
    gx_solution_free(s);
}

/* ---------------------------------------------------------------- methods and the Painlevé regime */

/* A point contact (custom joint holding translation along z only, rotation
   free) at ρ = (1, 0, −1) from the centre of mass of a load of mass 1 and
   isotropic inertia 0.1, sliding along +x; the carrier's pole at its centre
   of mass. One row: A λ = b + μ k |λ| with A = 1 + 1/m0 + (ρx² + ρy²)/J and
   k = −ρx ρz / J = 10: the friction's moment about the load's centre turns it
   into the contact, and the normal reaction grows with μ. Plain iteration
   contracts by μk/A. b = −(a1z − a0z). */
static const double ROD_M0 = 1000;
static double rod_A(void) { return 1 + 1 / ROD_M0 + 10; }
static const double ROD_K = 10;

static gx_system *rod(gx_solution *s, double mu, double a1z, gx_friction_method m, int max_it, gx_error *err)
{
    gx_system_def def;
    gx_load_def load;
    gx_system_def_init(&def);
    def.loads = &load;
    def.n_loads = 1;
    diag_body(&def.carrier, "table", ROD_M0, 500, 500, 500);
    free_acc(&def.carrier, 0, 0, 0, 0, 0, 0);
    gx_load_def_init(&load);
    diag_body(&load.body, "rod", 1, 0.1, 0.1, 0.1);
    free_acc(&load.body, 0.5, 0, a1z, 0, 0, 0);
    load.joint.type = GX_JOINT_CUSTOM;
    load.joint.n_translation = 1;
    set3(load.joint.translation[0], 0, 0, 1);
    set3(load.joint.pole_load, 1, 0, -1);
    set3(load.joint.relative_velocity, 1, 0, 0);
    load.joint.has_friction = 1;
    load.joint.friction_coefficient = mu;
    def.options.friction_method = m;
    if (max_it) def.options.friction_max_iterations = max_it;
    gx_system *sys = gx_system_new(&def, err);
    if (!sys) fail_msg("gx_system_new: %s", err->message);
    gx_code c = gx_solve(sys, s, err);
    if (c != GX_OK) fail_msg("gx_solve: %s", err->message);
    return sys;
}

static void test_rod_closed_form_and_methods(void **state)
{
    (void)state;
    gx_error err;
    gx_solution *sa = gx_solution_new(), *sp = gx_solution_new();
    double A = rod_A();
    /* b = 9.81 > 0: pressed down; λ = b / (A − μk), μk/A = 0.545 */
    double mu = 0.6, b = 9.81, lam = b / (A - mu * ROD_K);
    gx_system *s1 = rod(sa, mu, -b, GX_FRICTION_ACCELERATED, 0, &err);
    gx_system *s2 = rod(sp, mu, -b, GX_FRICTION_FIXED_POINT, 0, &err);
    assert_true(sa->friction.converged);
    assert_true(sp->friction.converged);
    assert_int_equal(sa->friction.method, GX_FRICTION_ACCELERATED);
    assert_int_equal(sp->friction.method, GX_FRICTION_FIXED_POINT);
    assert_false(tl_has_warning(sa, "friction_indeterminate"));
    assert_false(tl_has_warning(sp, "friction_indeterminate"));
    assert_int_equal(sa->n_warnings, 0);
    assert_int_equal(sp->n_warnings, 0);
    CLOSE(sa->joints[0].force[2], lam, 1e-9 * lam);
    CLOSE(sp->joints[0].force[2], lam, 1e-9 * lam);
    CLOSE(sa->joints[0].friction_force[0], -mu * lam, 1e-9 * lam);
    for (int k = 0; k < 3; k++) {
        CLOSE(sa->joints[0].force[k], sp->joints[0].force[k], 1e-9 * lam);
        CLOSE(sa->joints[0].friction_force[k], sp->joints[0].friction_force[k], 1e-9 * lam);
        CLOSE(sa->accelerations.loads[0].angular[k], sp->accelerations.loads[0].angular[k], 1e-8);
    }
    /* plain contracts by 0.545 per step: ~38 iterations to 1e-10; Anderson a handful */
    print_message("rod μ=0.6: accelerated %d iterations, fixed_point %d\n", sa->friction.iterations, sp->friction.iterations);
    assert_true(sp->friction.iterations >= 30);
    assert_true(sa->friction.iterations < sp->friction.iterations / 3);
    gx_system_free(s1);
    gx_system_free(s2);

    /* μ = 1: μk/A = 0.909, plain needs ~250 */
    mu = 1.0;
    lam = b / (A - mu * ROD_K);
    s1 = rod(sa, mu, -b, GX_FRICTION_ACCELERATED, 0, &err);
    s2 = rod(sp, mu, -b, GX_FRICTION_FIXED_POINT, 1000, &err);
    assert_true(sa->friction.converged && sp->friction.converged);
    CLOSE(sa->joints[0].force[2], lam, 1e-9 * lam);
    CLOSE(sp->joints[0].force[2], lam, 1e-8 * lam);
    print_message("rod μ=1.0: accelerated %d iterations, fixed_point %d\n", sa->friction.iterations, sp->friction.iterations);
    assert_true(sa->friction.iterations < 10);
    assert_true(sp->friction.iterations > 150);
    gx_system_free(s1);
    gx_system_free(s2);
    gx_solution_free(sa);
    gx_solution_free(sp);
}

static void test_painleve_two_solutions(void **state)
{
    (void)state;
    gx_error err;
    gx_solution *s = gx_solution_new();
    double A = rod_A();
    /* b = −9.81 (pulled off the contact), μk/A = 2.7: N = |b|/(A + μk) (λ < 0) and
       N = |b|/(μk − A) (λ > 0) are both consistent, and plain iteration
       leaves both */
    double mu = 3.0, b = -9.81;
    double lam1 = b / (A + mu * ROD_K), lam2 = b / (A - mu * ROD_K);
    gx_system *sys = rod(s, mu, -b, GX_FRICTION_ACCELERATED, 0, &err);
    assert_solution_finite(s);
    print_message("two solutions, accelerated: converged %d method %s iterations %d, λ = %.17g (%.17g or %.17g), warnings %zu%s%s\n",
                  s->friction.converged, gx_friction_method_name(s->friction.method), s->friction.iterations,
                  s->joints[0].force[2], lam1, lam2, s->n_warnings, s->n_warnings ? " " : "",
                  s->n_warnings ? s->warnings[0].code : "");
    assert_true(s->friction.converged);
    double got = s->joints[0].force[2];
    assert_true(fabs(got - lam1) <= 1e-9 * fabs(lam1) || fabs(got - lam2) <= 1e-9 * fabs(lam2));
    assert_true(tl_has_warning(s, "friction_indeterminate"));
    assert_false(tl_has_warning(s, "friction_not_converged"));
    gx_system_free(sys);

    sys = rod(s, mu, -b, GX_FRICTION_FIXED_POINT, 0, &err);
    assert_solution_finite(s);
    print_message("two solutions, fixed_point: converged %d method %s iterations %d, λ = %.17g, warnings %zu%s%s\n",
                  s->friction.converged, gx_friction_method_name(s->friction.method), s->friction.iterations,
                  s->joints[0].force[2], s->n_warnings, s->n_warnings ? " " : "", s->n_warnings ? s->warnings[0].code : "");
    if (s->friction.converged) {
        assert_int_equal(s->friction.method, GX_FRICTION_ACCELERATED);
        assert_true(tl_has_warning(s, "friction_indeterminate"));
        got = s->joints[0].force[2];
        assert_true(fabs(got - lam1) <= 1e-9 * fabs(lam1) || fabs(got - lam2) <= 1e-9 * fabs(lam2));
    } else {
        assert_true(tl_has_warning(s, "friction_inconsistent"));
    }
    gx_system_free(sys);
    gx_solution_free(s);
}

static void test_painleve_no_solution(void **state)
{
    (void)state;
    gx_error err;
    gx_solution *s = gx_solution_new();
    /* b = 9.81, μk/A = 1.8: λ = b/(A − μk) < 0 contradicts λ > 0, and no λ < 0 either */
    for (int m = 0; m < 2; m++) {
        gx_friction_method meth = m ? GX_FRICTION_FIXED_POINT : GX_FRICTION_ACCELERATED;
        gx_system *sys = rod(s, 2.0, -9.81, meth, 0, &err);
        assert_solution_finite(s);
        print_message("no solution, %s: converged %d method %s iterations %d, warnings %zu%s%s\n",
                      gx_friction_method_name(meth), s->friction.converged, gx_friction_method_name(s->friction.method),
                      s->friction.iterations, s->n_warnings, s->n_warnings ? " " : "",
                      s->n_warnings ? s->warnings[0].code : "");
        assert_false(s->friction.converged);
        assert_true(tl_has_warning(s, "friction_inconsistent"));
        assert_false(tl_has_warning(s, "friction_indeterminate"));
        assert_int_equal((int)s->friction.n_history, s->friction.iterations + 1);
        gx_system_free(sys);
    }
    gx_solution_free(s);
}

static void test_max_iterations_two(void **state)
{
    (void)state;
    gx_error err;
    gx_solution *s = gx_solution_new();
    for (int m = 0; m < 2; m++) {
        gx_friction_method meth = m ? GX_FRICTION_FIXED_POINT : GX_FRICTION_ACCELERATED;
        gx_system *sys = rod(s, 0.6, -9.81, meth, 2, &err);
        assert_solution_finite(s);
        assert_false(s->friction.converged);
        assert_true(tl_has_warning(s, "friction_not_converged"));
        assert_false(tl_has_warning(s, "friction_inconsistent"));
        assert_int_equal(s->friction.iterations, 2);
        assert_int_equal((int)s->friction.n_history, 3);
        gx_system_free(sys);
    }
    /* the message's count, one digit and two (report.c formats it itself) */
    for (int it = 2; it <= 12; it += 10) {
        gx_system *sys = rod(s, 0.6, -9.81, GX_FRICTION_FIXED_POINT, it, &err);
        char want[96];
        snprintf(want, sizeof want, "friction iteration stopped after %d iterations without reaching the tolerance", it);
        int seen = 0;
        for (size_t k = 0; k < s->n_warnings; k++) {
            if (strcmp(s->warnings[k].code, "friction_not_converged")) continue;
            assert_string_equal(s->warnings[k].message, want);
            assert_string_equal(s->warnings[k].pointer, "/options/friction");
            seen = 1;
        }
        assert_true(seen);
        gx_system_free(sys);
    }
    gx_solution_free(s);
}

static void test_methods_agree_random(void **state)
{
    (void)state;
    gx_solution *sa = gx_solution_new(), *sp = gx_solution_new();
    int fewer = 0, compared = 0;
    for (uint64_t seed = 1000; seed < 1100; seed++) {
        gx_system_def def;
        random_friction_system(seed, 1 + (size_t)(seed % 6), 0.0, &def);
        def.options.friction_max_iterations = 2000;
        def.options.friction_method = GX_FRICTION_ACCELERATED;
        gx_system *s1 = solve_ok(&def, sa);
        def.options.friction_method = GX_FRICTION_FIXED_POINT;
        gx_system *s2 = solve_ok(&def, sp);
        if (sa->friction.converged && sp->friction.converged && sp->friction.method == GX_FRICTION_FIXED_POINT) {
            compared++;
            double scale = 0;
            for (size_t j = 0; j < sa->n_joints; j++)
                scale = fmax(scale, fmax(norm3(sa->joints[j].force), norm3(sa->joints[j].moment)));
            for (size_t j = 0; j < sa->n_joints; j++) {
                CLOSE3(sa->joints[j].force, sp->joints[j].force, 1e-8 * scale);
                CLOSE3(sa->joints[j].moment, sp->joints[j].moment, 1e-8 * scale);
                CLOSE3(sa->joints[j].friction_force, sp->joints[j].friction_force, 1e-8 * scale);
                CLOSE3(sa->joints[j].friction_moment, sp->joints[j].friction_moment, 1e-8 * scale);
            }
            fewer += sa->friction.iterations <= sp->friction.iterations;
        }
        gx_system_free(s1);
        gx_system_free(s2);
        tl_system_def_free(&def);
    }
    print_message("methods agree on %d of 100 random systems; accelerated no slower on %d\n", compared, fewer);
    assert_true(compared >= 90);
    gx_solution_free(sa);
    gx_solution_free(sp);
}

/* ---------------------------------------------------------------- history */

static void check_history(const gx_system_def *def, const gx_solution *s, const gx_solution *ideal, int monotone)
{
    const gx_friction_report *f = &s->friction;
    assert_true(f->n_history >= 2);
    assert_int_equal((int)f->n_history, f->iterations + 1);
    const gx_iteration *h0 = &f->history[0];
    assert_int_equal(h0->iteration, 0);
    assert_false(h0->has_relative_change);
    double scale = 0;
    for (size_t j = 0; j < ideal->n_joints; j++) scale = fmax(scale, norm3(ideal->joints[j].force));
    for (size_t j = 0; j < s->n_joints; j++) {
        CLOSE(norm3(h0->joints[j].friction_force), 0, 0);
        CLOSE(norm3(h0->joints[j].friction_moment), 0, 0);
        /* iteration 0 is the frictionless solution */
        CLOSE3(h0->joints[j].force, ideal->joints[j].force, 1e-12 * scale);
        CLOSE3(h0->joints[j].moment, ideal->joints[j].moment, 1e-12 * scale);
    }
    CLOSE(h0->min_delta_z, ideal->min_delta_z, 1e-12 * ideal->min_delta_z);
    for (size_t k = 1; k < f->n_history; k++) {
        assert_int_equal(f->history[k].iteration, (int)k);
        assert_true(f->history[k].has_relative_change);
        if (monotone && k >= 2)
            assert_true(f->history[k].relative_change <= f->history[k - 1].relative_change);
    }
    const gx_iteration *hl = &f->history[f->n_history - 1];
    assert_true(hl->relative_change < def->options.friction_tolerance);
    for (size_t j = 0; j < s->n_joints; j++) {
        CLOSE3(hl->joints[j].force, s->joints[j].force, 1e-9 * scale);
        CLOSE3(hl->joints[j].friction_force, s->joints[j].friction_force, 1e-9 * scale);
        CLOSE3(hl->joints[j].friction_moment, s->joints[j].friction_moment, 1e-9 * scale);
    }
}

/* ---------------------------------------------------------------- the two solvers */

static double hist_scale(const gx_solution *s)
{
    double m = 0;
    for (size_t k = 0; k < s->friction.n_history; k++)
        for (size_t j = 0; j < s->n_joints; j++) {
            const gx_history_joint *h = &s->friction.history[k].joints[j];
            m = fmax(m, fmax(fmax(tl_maxabs(h->force, 3), tl_maxabs(h->moment, 3)),
                             fmax(tl_maxabs(h->friction_force, 3), tl_maxabs(h->friction_moment, 3))));
        }
    return m > 0 ? m : 1;
}

static double vdiff(const double *a, const double *b)
{
    return fmax(fabs(a[0] - b[0]), fmax(fabs(a[1] - b[1]), fabs(a[2] - b[2])));
}

/* The structured solver's friction iterations move the ideal solution by the
   friction alone (gx_structured_friction); the dense one solves each
   iteration's b afresh. Every iteration of the history must agree. */
static void test_dense_and_structured_friction_agree(void **state)
{
    (void)state;
    gx_solution *sd = gx_solution_new(), *ss = gx_solution_new();
    int compared = 0, iterations = 0;
    double worst = 0;
    for (uint64_t seed = 1; seed <= 200; seed++) {
        gx_system_def def;
        random_friction_system(seed, 1 + (size_t)(seed % 12), seed % 3 == 0 ? 0.8 : 0.25, &def);
        def.options.friction_method = seed % 2 ? GX_FRICTION_ACCELERATED : GX_FRICTION_FIXED_POINT;
        def.options.friction_max_iterations = 6;
        def.options.solver = GX_SOLVER_DENSE;
        gx_system *sysd = solve_ok(&def, sd);
        def.options.solver = GX_SOLVER_STRUCTURED;
        gx_system *syss = solve_ok(&def, ss);
        assert_int_equal(ss->diagnostics.solver, GX_SOLVER_STRUCTURED);
        /* a stick/slip test at its threshold may go either way in the last bit */
        if (sd->friction.rounds == ss->friction.rounds && sd->friction.n_history == ss->friction.n_history) {
            double scale = hist_scale(sd), rel = 0;
            for (size_t k = 0; k < sd->friction.n_history; k++) {
                const gx_iteration *a = &sd->friction.history[k], *b = &ss->friction.history[k];
                for (size_t j = 0; j < sd->n_joints; j++) {
                    const gx_history_joint *x = &a->joints[j], *y = &b->joints[j];
                    rel = fmax(rel, fmax(fmax(vdiff(x->force, y->force), vdiff(x->moment, y->moment)),
                                         fmax(vdiff(x->friction_force, y->friction_force),
                                              vdiff(x->friction_moment, y->friction_moment))) / scale);
                }
                CLOSE(b->min_delta_z, a->min_delta_z,
                      1e-10 * fmax(1.0, sd->diagnostics.condition_estimate / 1e4) * fmax(1.0, fabs(a->min_delta_z)));
                iterations++;
            }
            for (size_t j = 0; j < sd->n_joints; j++)
                rel = fmax(rel, fmax(vdiff(sd->joints[j].force, ss->joints[j].force),
                                     vdiff(sd->joints[j].moment, ss->joints[j].moment)) / scale);
            /* 1e-12 where the (dense, LAPACK) estimate is below 1e4, a digit
               lost per factor of 10 above (issue 5's rule for the ideal
               joints), with room for the iterations' own rounding */
            double cond = sd->diagnostics.condition_estimate, tol = 1e-12 * fmax(1.0, cond / 1e4);
            if (getenv("DBG")) printf("seed %llu cond %.3g rel %.3g ratio %.3g\n", (unsigned long long)seed, cond, rel, rel / tol);
            if (rel > tol)
                fail_msg("seed %llu: dense and structured friction iterations differ by %.3g (relative; condition "
                         "estimate %.3g)", (unsigned long long)seed, rel, cond);
            worst = fmax(worst, rel / tol);
            compared++;
        }
        gx_system_free(sysd);
        gx_system_free(syss);
        tl_system_def_free(&def);
    }
    print_message("dense vs structured with friction: %d systems, %d iterations compared, largest difference %.3g "
                  "of the tolerance\n", compared, iterations, worst);
    assert_true(compared >= 180);
    assert_true(iterations >= 1000);
    gx_solution_free(sd);
    gx_solution_free(ss);
}

static void test_history(void **state)
{
    (void)state;
    gx_error err;
    gx_solution *s = gx_solution_new(), *ideal = gx_solution_new();
    for (int m = 0; m < 2; m++) {
        gx_friction_method meth = m ? GX_FRICTION_FIXED_POINT : GX_FRICTION_ACCELERATED;
        gx_system *sys = rod(s, 0.6, -9.81, meth, 0, &err);
        gx_system *sys0 = rod(ideal, 0.0, -9.81, meth, 0, &err);
        assert_false(ideal->friction.active);
        gx_system_def def;
        gx_system_def_init(&def);
        check_history(&def, s, ideal, meth == GX_FRICTION_FIXED_POINT);
        gx_system_free(sys);
        gx_system_free(sys0);
    }
    /* random systems, moving joints (no stick rounds): iteration 0 is the frictionless solve */
    for (uint64_t seed = 2000; seed < 2040; seed++) {
        gx_system_def def;
        random_friction_system(seed, 1 + (size_t)(seed % 5), 0.0, &def);
        def.options.friction_method = seed % 2 ? GX_FRICTION_FIXED_POINT : GX_FRICTION_ACCELERATED;
        gx_system *sys = solve_ok(&def, s);
        assert_true(s->friction.converged);
        for (size_t i = 0; i < def.n_loads; i++) def.loads[i].joint.has_friction = 0;
        gx_system *sys0 = solve_ok(&def, ideal);
        if (s->friction.rounds == 1 && s->friction.iterations > 0) check_history(&def, s, ideal, 0);
        gx_system_free(sys);
        gx_system_free(sys0);
        tl_system_def_free(&def);
    }
    gx_solution_free(s);
    gx_solution_free(ideal);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rail_slip_closed_form),
        cmocka_unit_test(test_hinge_pin_friction),
        cmocka_unit_test(test_cylindrical_both_slip),
        cmocka_unit_test(test_cylindrical_rest_stick_and_slip),
        cmocka_unit_test(test_rail_rest_stick_or_slip),
        cmocka_unit_test(test_coulomb_conditions_random),
        cmocka_unit_test(test_rod_closed_form_and_methods),
        cmocka_unit_test(test_painleve_two_solutions),
        cmocka_unit_test(test_painleve_no_solution),
        cmocka_unit_test(test_max_iterations_two),
        cmocka_unit_test(test_methods_agree_random),
        cmocka_unit_test(test_history),
        cmocka_unit_test(test_dense_and_structured_friction_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
