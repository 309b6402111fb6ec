/* One configuration solved from start to end: the ideal joints, the
   directions of friction, the stick/slip rounds (physics.md §4), each round
   factoring A once and running the friction iteration on it. */
#include "internal.h"
#include "vec3.h"

#include <stdlib.h>
#include <string.h>

#define ZERO_VELOCITY 1e-9      /* m/s, rad/s */
#define ZERO_IMPENDING 1e-12    /* m/s², rad/s² */
#define MAX_ROUNDS 20

/* Sliding F_f = −μ N û and turning M_f = −μ r_f N ŵ, for the channels that slip. */
void gx_friction_forces(const struct gx_system *sys, struct gx_work *w, const double *N)
{
    for (size_t i = 0; i < sys->n; i++) {
        const gx_load *ld = &sys->loads[i];
        double *P = w->Pf + 3 * i, *Q = w->Qf + 3 * i;
        v3_zero(P);
        v3_zero(Q);
        if (!w->lay.held[i] || !ld->has_friction) continue;
        if (w->kind_v[i] == GX_CH_VELOCITY || w->kind_v[i] == GX_CH_IMPENDING)
            v3_scale(P, -ld->mu * N[i], w->dir_v + 3 * i);
        if (w->kind_w[i] == GX_CH_VELOCITY || w->kind_w[i] == GX_CH_IMPENDING)
            v3_scale(Q, -ld->mu * ld->rf * N[i], w->dir_w + 3 * i);
    }
}

/* b = −(J a_f + c) at the current friction forces, x = A⁻¹ b, q̈, and
   iterative refinement on the residual b − Ax = −(J q̈ + c) when the
   condition estimate says rounding may have cost digits. */
int gx_solve_at_friction(const struct gx_system *sys, struct gx_work *w)
{
    gx_layout *L = &w->lay;
    size_t n = L->n_rows;
    const double *Pf = w->fric ? w->Pf : NULL, *Qf = w->fric ? w->Qf : NULL;
    gx_apply_pole_forces(sys, L, NULL, Pf, Qf, 1, w->af);
    gx_rows_of(sys, L, w->af, 1, w->b);
    for (size_t r = 0; r < n; r++) w->x[r] = w->b[r] = -w->b[r];
    gx_factor_solve(&w->fac, sys, L, w->x);
    gx_apply_pole_forces(sys, L, w->x, Pf, Qf, 1, w->q);
    if (n == 0) return 0;
    /* The residual is looked at whatever the condition estimate: the structured
       (Woodbury) route is not backward stable, and at estimates of only 1e3–1e5
       its residual can be 1e3 times rounding. Refine while the residual exceeds
       1e-14 ‖b‖ and each step still gains a factor of 2. */
    double bn = 0;
    for (size_t r = 0; r < n; r++) bn += w->b[r] * w->b[r];
    double prev = INFINITY;
    for (int step = 0; step < 3; step++) {
        gx_rows_of(sys, L, w->q, 1, w->r);
        double rn = 0;
        for (size_t r = 0; r < n; r++) { w->r[r] = -w->r[r]; rn += w->r[r] * w->r[r]; }
        if (rn <= 1e-28 * bn) break;
        if (!(rn < prev * 0.25) || rn == 0) break;
        prev = rn;
        gx_factor_solve(&w->fac, sys, L, w->r);
        for (size_t r = 0; r < n; r++) w->x[r] += w->r[r];
        gx_apply_pole_forces(sys, L, w->x, Pf, Qf, 1, w->q);
        w->refinement_steps++;
    }
    return 0;
}

/* x of the convergence test: every joint's R and M stacked. */
void gx_stack_xs(const struct gx_system *sys, const struct gx_work *w, double *xs)
{
    for (size_t i = 0; i < sys->n; i++) {
        if (!w->lay.held[i]) { memset(xs + 6 * i, 0, 6 * sizeof *xs); continue; }
        gx_reaction_split(sys, &w->lay, i, w->x, xs + 6 * i, xs + 6 * i + 3, NULL, NULL);
    }
}

/* ΔZ (2.2) body by body: ½ (a − q̈)ᵀ 𝓜 (a − q̈), with a the free motion
   friction included, so a − q̈ is what the reactions alone accelerate. */
double gx_min_delta_z(const struct gx_system *sys, struct gx_work *w, double *by_body)
{
    gx_apply_pole_forces(sys, &w->lay, w->x, NULL, NULL, 0, w->dq);
    return gx_delta_z_of(sys, w->dq, by_body);
}

/* The same from Δq̈ = q̈ − a already at hand. */
double gx_delta_z_of(const struct gx_system *sys, const double *dq, double *by_body)
{
    double total = 0;
    for (size_t b = 0; b <= sys->n; b++) {
        const double *d = dq + 6 * b;
        double m = b ? sys->loads[b - 1].m : sys->m0;
        const double *I = b ? sys->loads[b - 1].I : sys->I0;
        double Iw[3];
        m3_mul_v(Iw, I, d + 3);
        double z = 0.5 * (m * v3_dot(d, d) + v3_dot(d + 3, Iw));
        if (by_body) by_body[b] = z;
        total += z;
    }
    return total;
}

/* Room for iteration k: cap_iter iterations of hist_n joints each. It grows
   with the iterations and with the joints (a larger system solved later within
   the work's capacity). A realloc moves the rows, so the iterations already
   recorded in this round are pointed at their new place. */
static int history_reserve(const struct gx_system *sys, struct gx_work *w, size_t k)
{
    size_t n = sys->n ? sys->n : 1;
    if (k < w->cap_iter && n <= w->hist_n) return 0;
    size_t cap = w->cap_iter ? w->cap_iter : 8;
    while (cap <= k) cap *= 2;
    gx_iteration *it = realloc(w->iters, cap * sizeof *it);
    if (!it) return -1;
    w->iters = it;
    gx_history_joint *h = realloc(w->hist, cap * n * sizeof *h);
    if (!h) return -1;
    w->hist = h;
    w->cap_iter = cap;
    w->hist_n = n;
    for (size_t j = 0; j < k; j++) w->iters[j].joints = w->hist + j * sys->n;
    return 0;
}

/* One row of friction.history: the joints' reactions and friction (or
   holding) at iteration k, and its least constraint. */
void gx_record_iteration(const struct gx_system *sys, struct gx_work *w, int k, int has_rel, double rel)
{
    if (!w->record) return;
    if (history_reserve(sys, w, (size_t)k)) { w->record = 0; return; }
    gx_iteration *it = &w->iters[k];
    it->iteration = k;
    it->has_relative_change = has_rel;
    it->relative_change = rel;
    it->min_delta_z = gx_min_delta_z(sys, w, NULL);
    it->joints = w->hist + (size_t)k * sys->n;
    size_t j = 0;
    for (size_t i = 0; i < sys->n; i++) {
        if (!w->lay.held[i]) continue;
        gx_history_joint *h = &it->joints[j++];
        double Hv[3], Hw[3];
        gx_reaction_split(sys, &w->lay, i, w->x, h->force, h->moment, Hv, Hw);
        v3_set(h->friction_force, w->kind_v[i] == GX_CH_STUCK ? Hv : w->Pf + 3 * i);
        v3_set(h->friction_moment, w->kind_w[i] == GX_CH_STUCK ? Hw : w->Qf + 3 * i);
    }
    w->n_iter = (size_t)k + 1;
}

/* Project v on the span of the orthonormal rows of F. */
void gx_project(const double *F, int nf, const double *v, double *out)
{
    v3_zero(out);
    for (int k = 0; k < nf; k++) v3_axpy(out, v3_dot(F + 3 * k, v), F + 3 * k);
}

/* Directions of the channels: the relative velocity where it is not zero,
   else the impending relative acceleration of the ideal solution in w. */
static void channels_init(const struct gx_system *sys, struct gx_work *w, int *any_stuck)
{
    *any_stuck = 0;
    for (size_t i = 0; i < sys->n; i++) {
        const gx_load *ld = &sys->loads[i];
        w->kind_v[i] = w->kind_w[i] = GX_CH_NONE;
        if (!w->held[i] || !ld->has_friction) continue;
        double lin[3], ang[3], u[3];
        gx_rel_acc(sys, i, w->q, 1, lin, ang);
        for (int ch = 0; ch < 2; ch++) {
            int nf = ch ? ld->nfw : ld->nfv;
            if (!nf || (ch && !(ld->rf > 0))) continue;
            const double *F = ch ? ld->Fw : ld->Fv;
            unsigned char *kind = ch ? &w->kind_w[i] : &w->kind_v[i];
            double *dir = (ch ? w->dir_w : w->dir_v) + 3 * i;
            gx_project(F, nf, ch ? ld->wrel : ld->vrel, u);
            double s = v3_norm(u);
            if (s > ZERO_VELOCITY) { *kind = GX_CH_VELOCITY; v3_scale(dir, 1.0 / s, u); continue; }
            gx_project(F, nf, ch ? ang : lin, u);
            s = v3_norm(u);
            if (s > ZERO_IMPENDING) { *kind = GX_CH_IMPENDING; v3_scale(dir, 1.0 / s, u); }
            else { *kind = GX_CH_STUCK; v3_zero(dir); *any_stuck = 1; }
        }
    }
}

static int factor_layout(const struct gx_system *sys, struct gx_work *w, gx_error *err)
{
    gx_layout *L = &w->lay;
    gx_solver_kind kind = w->solver;
    if (kind == GX_SOLVER_DENSE) {
        size_t need = 12 * L->n_rows;
        if (need > w->cap_hbuf) {
            double *p = realloc(w->hbuf, need * sizeof *p);
            if (!p) { gx_fail(err, GX_INTERNAL, "", "out of memory"); return -1; }
            w->hbuf = p;
            w->cap_hbuf = need;
        }
    }
    if (gx_factor_build(&w->fac, sys, L, kind, w->hbuf, err)) return -1;
    w->cond = gx_condition_estimate(&w->fac, sys, L, w->tmp, w->tmp2);
    return 0;
}

static int relayout(const struct gx_system *sys, struct gx_work *w, gx_error *err)
{
    unsigned char *sv = w->lay.stick_v, *sw = w->lay.stick_w;
    for (size_t i = 0; i < sys->n; i++) {
        sv[i] = w->kind_v[i] == GX_CH_STUCK;
        sw[i] = w->kind_w[i] == GX_CH_STUCK;
    }
    gx_layout_build(&w->lay, sys, w->held, sv, sw);
    return factor_layout(sys, w, err);
}

int gx_solve_config(const struct gx_system *sys, struct gx_work *w, const unsigned char *held, gx_config_result *cr,
                    gx_error *err)
{
    memset(cr, 0, sizeof *cr);
    cr->converged = 1;
    cr->method = sys->opt.friction_method;
    if (held != w->held) memcpy(w->held, held, sys->n);
    gx_layout_build(&w->lay, sys, w->held, NULL, NULL);
    if (factor_layout(sys, w, err)) return -1;
    if (w->fric) {
        memset(w->Pf, 0, 3 * sys->n * sizeof *w->Pf);
        memset(w->Qf, 0, 3 * sys->n * sizeof *w->Qf);
    }
    gx_solve_at_friction(sys, w);
    int any_friction = 0;
    for (size_t i = 0; i < sys->n; i++) any_friction |= held[i] && sys->loads[i].has_friction;
    int any_stuck = 0;
    if (any_friction) channels_init(sys, w, &any_stuck);
    else memset(w->kind_v, 0, sys->n), memset(w->kind_w, 0, sys->n);
    if (!any_friction) {
        w->n_iter = 0;
        return 0;
    }
    for (int round = 0; round < MAX_ROUNDS; round++) {
        if ((round > 0 || any_stuck) && relayout(sys, w, err)) return -1;
        gx_round_result rr;
        if (gx_friction_round(sys, w, &rr)) {
            gx_fail(err, GX_INTERNAL, "", "out of memory");
            return -1;
        }
        cr->rounds = round + 1;
        cr->converged = rr.converged;
        cr->iterations = rr.iterations;
        cr->method = rr.method;
        cr->warn_indeterminate = rr.indeterminate;
        cr->warn_inconsistent = rr.inconsistent;
        cr->warn_not_converged = !rr.converged && !rr.inconsistent;
        if (!gx_channels_update(sys, w)) return 0;
    }
    cr->converged = 0;
    cr->warn_cycle = 1;
    return 0;
}
