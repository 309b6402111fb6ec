/*
 * Separation (physics.md §6, issue 3): the checks of the release analysis on
 * seeded random systems — momentum unchanged, ΔS = min ΔZ for a full release,
 * Pythagoras for a partial one, Carnot's analogue without angular velocity —
 * released loads moving freely, the relative pole accelerations, and the held
 * joints keeping their friction (compared with the system that never had the
 * released loads).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testlib.h"

enum { NSYS = 120 };   /* seeded systems per identity */

/* ---------------------------------------------------------------- helpers */

static gx_system *solve_ok(const gx_system_def *def, gx_solution *sol)
{
    gx_system *sys = tl_system_new_ok(def);
    tl_solve_ok(sys, sol);
    return sys;
}

/* A motion (own axes) as q in carrier coordinates. */
static void motion_q(const tl_model *m, const gx_motion *mo, double *q)
{
    memcpy(q, mo->carrier.linear, 3 * sizeof *q);
    memcpy(q + 3, mo->carrier.angular, 3 * sizeof *q);
    for (size_t i = 0; i < m->n; i++) {
        tl_matT_vec(q + 6 * (1 + i), m->body[1 + i].C, mo->loads[i].linear);
        tl_matT_vec(q + 6 * (1 + i) + 3, m->body[1 + i].C, mo->loads[i].angular);
    }
}

/* m_0 V̇_0 + Σ m_i V̇_i, carrier coordinates; scale: Σ m_b |V̇_b|. */
static void momentum_rate(const tl_model *m, const double *q, double *p, double *scale)
{
    p[0] = p[1] = p[2] = 0;
    *scale = 0;
    for (size_t b = 0; b <= m->n; b++) {
        for (int k = 0; k < 3; k++) p[k] += m->body[b].m * q[6 * b + k];
        *scale += m->body[b].m * tl_norm(q + 6 * b);
    }
}

/* S = Σ ½(m V̇² + ω̇ᵀIω̇) + ω̇·(ω × Iω) (1.3) */
static double energy_s(const tl_model *m, const double *q)
{
    double S = 0;
    for (size_t b = 0; b <= m->n; b++) {
        const tl_body *B = &m->body[b];
        const double *v = q + 6 * b, *e = v + 3;
        double Ie[3], Iw[3], g[3];
        tl_mat_vec(Ie, B->inertia, e);
        tl_mat_vec(Iw, B->inertia, B->w);
        tl_cross(g, B->w, Iw);
        S += 0.5 * (B->m * tl_dot(v, v) + tl_dot(e, Ie)) + tl_dot(e, g);
    }
    return S;
}

/* ½ Σ Δq̇ᵀ M Δq̇ */
static double delta_s(const tl_model *m, const double *q1, const double *q0)
{
    double S = 0;
    for (size_t b = 0; b <= m->n; b++) {
        const tl_body *B = &m->body[b];
        double d[6], Id[3];
        for (int k = 0; k < 6; k++) d[k] = q1[6 * b + k] - q0[6 * b + k];
        tl_mat_vec(Id, B->inertia, d + 3);
        S += 0.5 * (B->m * tl_dot(d, d) + tl_dot(d + 3, Id));
    }
    return S;
}

/* J_i q̈ + c_i over all six directions (carrier axes). */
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

/* Release a random non-empty subset (all of them when all is set); names
   must outlive the system def. Returns how many. */
static size_t choose_release(gx_system_def *def, uint64_t seed, int all, int proper, const char **names)
{
    size_t n = def->n_loads, k = 0;
    if (all) {
        def->options.release_all = 1;
        return n;
    }
    tl_rng r;
    tl_rng_seed(&r, seed * 7919u + 17);
    do {
        k = 0;
        for (size_t i = 0; i < n; i++)
            if (tl_uniform01(&r) < 0.4) names[k++] = def->loads[i].body.name;
    } while (k == 0 || (proper && k == n));
    def->options.release = names;
    def->options.n_release = k;
    return k;
}

static int is_released(const gx_solution *s, size_t i)
{
    for (size_t k = 0; k < s->separation.n_released; k++)
        if (s->separation.released[k] == i) return 1;
    return 0;
}

/* The reported separation numbers against the test's own recomputation from
   the reported accelerations, and the momentum check. */
static void check_common(const gx_system_def *def, const gx_solution *s, uint64_t seed)
{
    tl_model m;
    tl_model_build(&m, def);
    size_t nq = 6 * (m.n + 1);
    double *q0 = malloc(nq * sizeof *q0), *q1 = malloc(nq * sizeof *q1);
    assert_non_null(q0);
    assert_non_null(q1);
    tl_solution_q(&m, s, q0);
    motion_q(&m, &s->separation.accelerations_after, q1);
    assert_all_finite(q1, nq, "accelerations_after");
    const gx_separation *sp = &s->separation;
    char label[96];
    snprintf(label, sizeof label, "seed %llu", (unsigned long long)seed);

    /* momentum: internal forces, before = after = Σ m_b a_b (free, friction-free) */
    double p0[3], p1[3], pf[3] = {0, 0, 0}, s0, s1;
    momentum_rate(&m, q0, p0, &s0);
    momentum_rate(&m, q1, p1, &s1);
    for (size_t b = 0; b <= m.n; b++)
        for (int k = 0; k < 3; k++) pf[k] += m.body[b].m * m.body[b].a_lin[k];
    double ps = fmax(s0, s1);
    assert_vec_close_msg(p1, p0, 3, 0, 1e-12 * ps, label);
    assert_vec_close_msg(p0, pf, 3, 0, 1e-12 * ps, label);

    /* the reported energies are those of the reported accelerations */
    double ds = delta_s(&m, q1, q0), e0 = energy_s(&m, q0), e1 = energy_s(&m, q1);
    double escale = fabs(e0) + fabs(e1) + ds;
    assert_close_msg(sp->delta_s, ds, 1e-10, 1e-300, label);
    assert_close_msg(sp->energy_before, e0, 0, 1e-12 * escale, label);
    assert_close_msg(sp->energy_after, e1, 0, 1e-12 * escale, label);
    assert_close_msg(sp->min_delta_z_before, s->min_delta_z, 0, 0, label);

    /* released loads move freely: their free accelerations (own axes) */
    assert_int_equal(sp->n_joints_after + sp->n_released, m.n);
    for (size_t k = 0; k < sp->n_released; k++) {
        size_t i = sp->released[k];
        double al[3], aa[3];
        tl_mat_vec(al, m.body[1 + i].C, m.body[1 + i].a_lin);
        tl_mat_vec(aa, m.body[1 + i].C, m.body[1 + i].a_ang);
        double sc = tl_norm(al) + tl_norm(aa) + 1e-300;
        assert_vec_close_msg(sp->accelerations_after.loads[i].linear, al, 3, 0, 1e-12 * sc, label);
        assert_vec_close_msg(sp->accelerations_after.loads[i].angular, aa, 3, 0, 1e-12 * sc, label);
        /* relative pole accelerations: J_i q̈⁺ + c_i */
        double lin[3], ang[3];
        rel_acc(&m, q1, i, lin, ang);
        assert_int_equal(sp->relative[k].load, i);
        double rs = tl_norm(lin) + tl_norm(ang) + tl_norm(q1) + tl_norm(q1 + 6 * (1 + i));
        assert_vec_close_msg(sp->relative[k].linear, lin, 3, 0, 1e-12 * rs, label);
        assert_vec_close_msg(sp->relative[k].angular, ang, 3, 0, 1e-12 * rs, label);
    }
    /* joints_after: exactly the held joints, in order */
    size_t j = 0;
    for (size_t i = 0; i < m.n; i++)
        if (!is_released(s, i)) assert_int_equal(sp->joints_after[j++].load, i);
    free(q0);
    free(q1);
    tl_model_free(&m);
}

/* ---------------------------------------------------------------- frictionless identities */

static void test_release_all_delta_s_is_min_delta_z(void **state)
{
    (void)state;
    gx_solution *s = gx_solution_new();
    double worst = 0;
    for (uint64_t seed = 1; seed <= NSYS; seed++) {
        gx_system_def def;
        tl_random_system(seed, 1 + (size_t)(seed % 8), NULL, &def);
        choose_release(&def, seed, 1, 0, NULL);
        gx_system *sys = solve_ok(&def, s);
        assert_true(s->has_separation);
        const gx_separation *sp = &s->separation;
        assert_int_equal(sp->n_released, def.n_loads);
        assert_int_equal(sp->n_joints_after, 0);
        check_common(&def, s, seed);
        char label[64];
        snprintf(label, sizeof label, "seed %llu: delta_s vs min ΔZ", (unsigned long long)seed);
        assert_close_msg(sp->delta_s, sp->min_delta_z_before, 1e-10, 1e-300, label);
        assert_close_msg(sp->min_delta_z_after, 0, 0, 1e-12 * sp->min_delta_z_before, label);
        worst = fmax(worst, fabs(sp->delta_s - sp->min_delta_z_before) / sp->min_delta_z_before);
        /* everything free, the carrier too */
        tl_model m;
        tl_model_build(&m, &def);
        double sc = tl_norm(m.body[0].a_lin) + tl_norm(m.body[0].a_ang);
        assert_vec_close_msg(sp->accelerations_after.carrier.linear, m.body[0].a_lin, 3, 0, 1e-12 * sc, label);
        assert_vec_close_msg(sp->accelerations_after.carrier.angular, m.body[0].a_ang, 3, 0, 1e-12 * sc, label);
        tl_model_free(&m);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    print_message("release all: max |ΔS − min ΔZ| / min ΔZ = %.3g over %d systems\n", worst, NSYS);
    gx_solution_free(s);
}

static void test_release_some_pythagoras(void **state)
{
    (void)state;
    gx_solution *s = gx_solution_new();
    const char *names[16];
    double worst = 0;
    for (uint64_t seed = 101; seed <= 100 + NSYS; seed++) {
        gx_system_def def;
        tl_random_system(seed, 2 + (size_t)(seed % 8), NULL, &def);
        choose_release(&def, seed, 0, 1, names);
        gx_system *sys = solve_ok(&def, s);
        const gx_separation *sp = &s->separation;
        check_common(&def, s, seed);
        assert_true(sp->friction_after.converged);
        char label[64];
        snprintf(label, sizeof label, "seed %llu: Pythagoras", (unsigned long long)seed);
        assert_close_msg(sp->min_delta_z_after + sp->delta_s, sp->min_delta_z_before, 1e-10, 1e-300, label);
        worst = fmax(worst, fabs(sp->min_delta_z_after + sp->delta_s - sp->min_delta_z_before) / sp->min_delta_z_before);
        /* min ΔZ after is ΔZ of the accelerations after (frictionless) */
        tl_model m;
        tl_model_build(&m, &def);
        double *q1 = malloc(6 * (m.n + 1) * sizeof *q1);
        assert_non_null(q1);
        motion_q(&m, &sp->accelerations_after, q1);
        assert_close_msg(tl_delta_z(&m, q1, NULL), sp->min_delta_z_after, 1e-10, 1e-12 * sp->min_delta_z_before, label);
        free(q1);
        tl_model_free(&m);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    print_message("release some: max |ΔZ⁺ + ΔS − ΔZ⁻| / ΔZ⁻ = %.3g over %d systems\n", worst, NSYS);
    gx_solution_free(s);
}

static void test_carnot_without_rotation(void **state)
{
    (void)state;
    gx_solution *s = gx_solution_new();
    const char *names[16];
    double worst = 0;
    tl_system_opts o;
    tl_system_opts_default(&o);
    o.no_rotation = 1;
    for (uint64_t seed = 301; seed <= 300 + NSYS; seed++) {
        gx_system_def def;
        tl_random_system(seed, 1 + (size_t)(seed % 8), &o, &def);
        choose_release(&def, seed, seed % 4 == 0, 0, names);
        gx_system *sys = solve_ok(&def, s);
        const gx_separation *sp = &s->separation;
        check_common(&def, s, seed);
        double scale = fmax(fabs(sp->energy_before), fmax(fabs(sp->energy_after), sp->delta_s));
        char label[64];
        snprintf(label, sizeof label, "seed %llu: S⁺ − S⁻ vs ΔS", (unsigned long long)seed);
        assert_close_msg(sp->energy_after - sp->energy_before, sp->delta_s, 0, 1e-10 * scale, label);
        worst = fmax(worst, fabs(sp->energy_after - sp->energy_before - sp->delta_s) / scale);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    print_message("Carnot: max |S⁺ − S⁻ − ΔS| / max(S⁻, S⁺, ΔS) = %.3g over %d systems\n", worst, NSYS);
    gx_solution_free(s);
}

/* ---------------------------------------------------------------- friction */

/* The state after release is that of the system without the released loads:
   they exert nothing on the carrier any more. */
static void test_held_joints_keep_friction(void **state)
{
    (void)state;
    gx_solution *s = gx_solution_new(), *r = gx_solution_new();
    const char *names[16];
    tl_system_opts o;
    tl_system_opts_default(&o);
    o.p_friction = 1.0;
    int slipping = 0, sticking = 0, inconsistent = 0;
    for (uint64_t seed = 501; seed <= 500 + NSYS; seed++) {
        gx_system_def def;
        tl_random_system(seed, 2 + (size_t)(seed % 7), &o, &def);
        /* a third of the joints at relative rest, so some stick */
        for (size_t i = 0; i < def.n_loads; i += 3) {
            memset(def.loads[i].joint.relative_velocity, 0, sizeof def.loads[i].joint.relative_velocity);
            def.loads[i].body.has_angular_velocity = 0;
        }
        choose_release(&def, seed, 0, 1, names);
        gx_system *sys = solve_ok(&def, s);
        const gx_separation *sp = &s->separation;
        check_common(&def, s, seed);
        char label[64];
        snprintf(label, sizeof label, "seed %llu", (unsigned long long)seed);
        if (!s->friction.converged || !sp->friction_after.converged) {
            /* random systems can land in the Painlevé regime with no consistent
               solution (seed 590 after release: min over N ≥ 0 of |g(N) − N| is
               4.9 by an independent KKT search); that must be said, not hidden */
            if (!tl_has_warning(s, "friction_inconsistent") && !tl_has_warning(s, "stick_slip_cycle"))
                fail_msg("%s: friction converged %d before, %d after release, without a warning", label,
                         s->friction.converged, sp->friction_after.converged);
            inconsistent++;
            gx_system_free(sys);
            tl_system_def_free(&def);
            continue;
        }

        /* the reduced system: the held loads only */
        gx_system_def red;
        tl_system_def_copy(&red, &def);
        red.options.release = NULL;
        red.options.n_release = 0;
        size_t k = 0;
        for (size_t i = 0; i < def.n_loads; i++)
            if (!is_released(s, i)) red.loads[k++] = red.loads[i];
        red.n_loads = k;
        /* names point into the copy's block: still valid after the move */
        gx_system *rs = solve_ok(&red, r);
        assert_int_equal(r->n_joints, sp->n_joints_after);
        assert_true(r->friction.converged);
        double scale = 0, ascale = 0;
        for (size_t j = 0; j < r->n_joints; j++)
            scale = fmax(scale, fmax(tl_norm(r->joints[j].force), tl_norm(r->joints[j].moment)));
        for (size_t j = 0; j < r->n_joints; j++) {
            const gx_joint_result *a = &sp->joints_after[j], *b = &r->joints[j];
            assert_int_equal(a->slide, b->slide);
            assert_int_equal(a->turn, b->turn);
            assert_vec_close_msg(a->force, b->force, 3, 0, 1e-8 * scale, label);
            assert_vec_close_msg(a->moment, b->moment, 3, 0, 1e-8 * scale, label);
            assert_vec_close_msg(a->friction_force, b->friction_force, 3, 0, 1e-8 * scale, label);
            assert_vec_close_msg(a->friction_moment, b->friction_moment, 3, 0, 1e-8 * scale, label);
            slipping += (a->slide == GX_STATE_SLIP) + (a->turn == GX_STATE_SLIP);
            sticking += (a->slide == GX_STATE_STICK) + (a->turn == GX_STATE_STICK);
            /* a slipping channel carries μN (μ r_f N) */
            const gx_joint_def *jd = &def.loads[a->load].joint;
            double N = tl_norm(a->force);
            if (a->slide == GX_STATE_SLIP)
                assert_close_msg(tl_norm(a->friction_force), jd->friction_coefficient * N, 1e-8, 1e-8 * scale, label);
            if (a->turn == GX_STATE_SLIP)
                assert_close_msg(tl_norm(a->friction_moment), jd->friction_coefficient * jd->friction_radius * N, 1e-8,
                                 1e-8 * scale, label);
        }
        ascale = tl_norm(r->accelerations.carrier.linear) + tl_norm(r->accelerations.carrier.angular);
        assert_vec_close_msg(sp->accelerations_after.carrier.linear, r->accelerations.carrier.linear, 3, 0, 1e-8 * ascale,
                             label);
        assert_vec_close_msg(sp->accelerations_after.carrier.angular, r->accelerations.carrier.angular, 3, 0,
                             1e-8 * ascale, label);
        for (size_t j = 0; j < r->n_joints; j++) {
            size_t i = sp->joints_after[j].load;
            const gx_body_motion *a = &sp->accelerations_after.loads[i], *b = &r->accelerations.loads[j];
            double ls = tl_norm(b->linear) + tl_norm(b->angular);
            assert_vec_close_msg(a->linear, b->linear, 3, 0, 1e-8 * ls, label);
            assert_vec_close_msg(a->angular, b->angular, 3, 0, 1e-8 * ls, label);
        }
        assert_close_msg(sp->min_delta_z_after, r->min_delta_z, 1e-8, 1e-300, label);
        gx_system_free(rs);
        tl_system_def_free(&red);
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    print_message("held joints after release: %d slipping and %d sticking channels; %d of %d systems "
                  "without a consistent friction solution\n", slipping, sticking, inconsistent, NSYS);
    assert_true(slipping > 50 && sticking > 5);
    assert_true(inconsistent <= NSYS / 20);
    gx_solution_free(s);
    gx_solution_free(r);
}

/* With friction, momentum is still unchanged and released loads still move
   freely (check_common); the energy identities hold only approximately, so
   only their numbers are checked (against the accelerations). */
static void test_friction_release_all_and_some(void **state)
{
    (void)state;
    gx_solution *s = gx_solution_new();
    const char *names[16];
    tl_system_opts o;
    tl_system_opts_default(&o);
    o.p_friction = 1.0;
    for (uint64_t seed = 701; seed <= 700 + NSYS; seed++) {
        gx_system_def def;
        tl_random_system(seed, 1 + (size_t)(seed % 8), &o, &def);
        choose_release(&def, seed, seed % 3 == 0, 0, names);
        gx_system *sys = solve_ok(&def, s);
        check_common(&def, s, seed);
        if (def.options.release_all) {
            assert_int_equal(s->separation.n_joints_after, 0);
            assert_true(s->separation.friction_after.converged);
            assert_int_equal(s->separation.friction_after.iterations, 0);
        }
        gx_system_free(sys);
        tl_system_def_free(&def);
    }
    gx_solution_free(s);
}

/* A released fixed joint: the parts begin to part at the relative
   acceleration of their free motions (closed form, no rotation). */
static void test_released_fixed_joint_parts(void **state)
{
    (void)state;
    gx_system_def def;
    gx_load_def load;
    gx_system_def_init(&def);
    def.loads = &load;
    def.n_loads = 1;
    def.carrier.mass = 1000;
    def.carrier.inertia[0][0] = def.carrier.inertia[1][1] = def.carrier.inertia[2][2] = 2000;
    def.carrier.motion = GX_MOTION_FREE_ACCELERATION;
    def.carrier.linear[0] = 1.0;
    def.carrier.angular[2] = 0.05;
    gx_load_def_init(&load);
    load.body.name = "pod";
    load.body.mass = 100;
    load.body.inertia[0][0] = load.body.inertia[1][1] = load.body.inertia[2][2] = 10;
    load.body.motion = GX_MOTION_FREE_ACCELERATION;
    load.body.linear[0] = -2.0;
    load.body.linear[1] = 0.5;
    load.body.angular[0] = 0.3;
    load.joint.type = GX_JOINT_FIXED;
    load.joint.pole_load[2] = 0.5;
    load.joint.pole_carrier[1] = 2.0;
    load.joint.has_friction = 1;
    load.joint.friction_coefficient = 0.4;
    load.joint.friction_radius = 0.1;
    def.options.release_all = 1;
    gx_solution *s = gx_solution_new();
    gx_system *sys = solve_ok(&def, s);
    check_common(&def, s, 0);
    const gx_relative_pole *rp = &s->separation.relative[0];
    /* a_S − a_P with ω = 0: V̇_1 + ω̇_1 × ρ − V̇_0 − ω̇_0 × r_0, free accelerations */
    double rho[3] = {0, 0, 0.5}, r0[3] = {0, 2.0, 0}, w1[3] = {0.3, 0, 0}, w0[3] = {0, 0, 0.05}, t[3], u[3];
    tl_cross(t, w1, rho);
    tl_cross(u, w0, r0);
    double lin[3] = {-2.0 + t[0] - 1.0 - u[0], 0.5 + t[1] - u[1], t[2] - u[2]};
    double ang[3] = {0.3, 0, -0.05};
    assert_vec_close(rp->linear, lin, 3, 1e-14, 0);
    assert_vec_close(rp->angular, ang, 3, 1e-14, 0);
    assert_true(tl_norm(rp->linear) > 1);
    /* a fixed joint has no friction channel: nothing to iterate */
    assert_int_equal(s->joints[0].state, GX_STATE_NONE);
    gx_system_free(sys);
    gx_solution_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_release_all_delta_s_is_min_delta_z),
        cmocka_unit_test(test_release_some_pythagoras),
        cmocka_unit_test(test_carnot_without_rotation),
        cmocka_unit_test(test_held_joints_keep_friction),
        cmocka_unit_test(test_friction_release_all_and_some),
        cmocka_unit_test(test_released_fixed_joint_parts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
