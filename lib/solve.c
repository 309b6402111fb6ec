/* One configuration solved from start to end: the ideal joints, the
   directions of friction, the stick/slip rounds (physics.md §4), each round
   factoring A once and running the friction iteration on it. */
#include "internal.h"
#include "pole.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

#define ZERO_VELOCITY 1e-9      /* m/s, rad/s */
#define ZERO_IMPENDING 1e-12    /* m/s², rad/s² */
#define MAX_ROUNDS 20

/* Joint i's friction at normal N: sliding F_f = −μ N û and turning
   M_f = −μ r_f N ŵ, for the channels that slip. */
static void joint_slip(const struct gx_system *sys, const struct gx_work *w, size_t i, double N, double *P,
                       double *Q)
{
    const gx_load *ld = &sys->loads[i];
    v3_zero(P);
    v3_zero(Q);
    if (!w->lay.held[i] || !ld->has_friction) return;
    if (w->kind_v[i] == GX_CH_VELOCITY || w->kind_v[i] == GX_CH_IMPENDING)
        v3_scale(P, -ld->mu * N, w->dir_v + 3 * i);
    if (w->kind_w[i] == GX_CH_VELOCITY || w->kind_w[i] == GX_CH_IMPENDING)
        v3_scale(Q, -ld->mu * ld->rf * N, w->dir_w + 3 * i);
}

typedef struct resp_job {
    const struct gx_system *sys;
    struct gx_work *w;
} resp_job;

static GX_ALWAYS_INLINE void resp_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    const resp_job *j = ctx;
    const struct gx_system *sys = j->sys;
    struct gx_work *w = j->w;
    double *ph = w->ph, *uh = w->uh;
    (void)c;
    for (size_t i = i0; i < i1; i++) {
        if (!sys->loads[i].has_friction) continue;
        double g[6];
        joint_slip(sys, w, i, 1.0, g, g + 3);
        gx_structured_unit_response(&w->fac, sys, &w->lay, i, g, ph + 6 * i, uh + 6 * i);
    }
    gx_structured_unit_solve(&w->fac, sys, uh, i0, i1);
}

/* The structured solver's per-round response to each joint's unit friction
   (gx_structured_friction), once the round's factor and channels are set. */
static void unit_responses(const struct gx_system *sys, struct gx_work *w)
{
    if (w->resp_valid) return;
    resp_job j = {sys, w};
    GX_PAR_RUN(w->lay.par, sys->n, resp_chunk, &j);
    w->resp_valid = 1;
}

typedef struct slip_job {
    const struct gx_system *sys;
    struct gx_work *w;
    const double *N;
} slip_job;

static GX_ALWAYS_INLINE void slip_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    const slip_job *j = ctx;
    const struct gx_system *sys = j->sys;
    const struct gx_work *w = j->w;
    const double *N = j->N;
    double *Pf = w->Pf, *Qf = w->Qf;
    (void)c;
    for (size_t i = i0; i < i1; i++) joint_slip(sys, w, i, N[i], Pf + 3 * i, Qf + 3 * i);
}

/* The friction at normals N. What the carrier takes back (f0, a0f) waits
   for ensure_b: a structured iteration has it in its unit responses. */
void gx_friction_forces(const struct gx_system *sys, struct gx_work *w, const double *N)
{
    slip_job j = {sys, w, N};
    GX_PAR_RUN(w->lay.par, sys->n, slip_chunk, &j);
    w->fric_zero = 0;
    w->b_fric = 0;
}

/* The carrier's share of the friction: f0 = −Σ Ψ_iᵀ(P_i, Q_i) and its free
   acceleration a0f = a0 + 𝓜₀⁻¹ f0. */
static void friction_on_carrier(const struct gx_system *sys, struct gx_work *w)
{
    gx_psum fs;
    gx_ps_init(&fs, 6);
    for (size_t i = 0; i < sys->n; i++, gx_ps_next(&fs)) {
        const gx_load *ld = &sys->loads[i];
        if (!w->lay.held[i] || !ld->has_friction) continue;
        double W[6], c[6];
        v3_set(W, w->Pf + 3 * i);
        v3_set(W + 3, w->Qf + 3 * i);
        gx_psit(ld->r0, W, c);
        for (int k = 0; k < 6; k++) fs.cur[k] -= c[k];
    }
    gx_ps_total(&fs, w->f0);
    gx_carrier_acc(sys, w->f0, w->a0f);
}

void gx_friction_zero(const struct gx_system *sys, struct gx_work *w)
{
    if (w->fric) {
        memset(w->Pf, 0, 3 * sys->n * sizeof *w->Pf);
        memset(w->Qf, 0, 3 * sys->n * sizeof *w->Qf);
    }
    memcpy(w->a0f, sys->a0, sizeof w->a0f);
    memset(w->f0, 0, sizeof w->f0);
    w->fric_zero = 1;
}

/* The friction forces on the loads, or NULL when there are none (all zero). */
static const double *friction_P(const struct gx_work *w) { return w->fric && !w->fric_zero ? w->Pf : NULL; }

/* b = −(J a_f + c) at the current friction, unless w has it already. */
static void ensure_b(const struct gx_system *sys, struct gx_work *w)
{
    if (w->fric_zero ? w->b_ideal : w->b_fric) return;
    const double *Pf = friction_P(w), *Qf = Pf ? w->Qf : NULL;
    if (Pf) friction_on_carrier(sys, w);
    gx_rhs_rows(sys, &w->lay, w->a0f, Pf, Qf, w->b);
    w->b_ideal = w->fric_zero;
    w->b_fric = !w->fric_zero;
}

/* x = A⁻¹ b at the current friction forces, q̈ and the joints' R, M; with
   check, gx_refine too. A friction iteration leaves the check to the end of
   its round: its intermediate iterates need no refinement, and the residual
   pass would cost as much as the solve. The structured solver needs no b
   (gx_structured_friction), so b is made only for the check; nor does an
   iteration need q̈, only the joints (and, for the history, min ΔZ), so
   the accelerations wait for gx_refine at the end of the round. */
int gx_solve_at_friction(const struct gx_system *sys, struct gx_work *w, int check)
{
    gx_layout *L = &w->lay;
    gx_factor *F = &w->fac;
    size_t n = L->n_rows;
    const double *Pf = friction_P(w), *Qf = Pf ? w->Qf : NULL;
    w->q_stale = w->dz_valid = w->dz_by_body = 0;
    if (F->kind == GX_SOLVER_STRUCTURED) {
        if (Pf) {
            unit_responses(sys, w);
            int it = !check;
            gx_structured_friction(F, sys, L, w->N, w->ph, w->uh, Pf, Qf, w->x, it ? NULL : w->q, w->xs,
                                   it && w->record ? &w->dz : NULL);
            w->q_stale = it;
            w->dz_valid = it && w->record;
        } else {
            /* a friction round's history starts from this solution; a report
               that follows at once, where no step is expected (GX_DZ_BACK_MAX),
               takes min ΔZ body by body from it */
            int by_body = w->dz_body && w->report_next && check && sys->n < GX_DZ_BACK_MAX && !w->step_seen;
            int z = (w->record && sys->any_friction) || by_body;
            int probe = !F->sharpened && !F->have_probe && gx_would_warn(w->cond, 0.0);
            w->dz_by_body = gx_structured_back(F, sys, L, NULL, NULL, w->x, w->q, w->xs, z ? &w->dz : NULL,
                                               by_body ? w->dz_body : NULL, probe, check && sys->n >= GX_SPEC_MIN);
            w->dz_valid = z;
        }
    } else {
        ensure_b(sys, w);
        memcpy(w->x, w->b, n * sizeof *w->x);
        gx_factor_solve(F, sys, L, w->x);
        gx_apply(sys, L, w->x, Pf, Qf, w->q, w->xs);
    }
    w->have_zero = w->fric_zero;
    w->checked = 0;
    if (check) gx_refine(sys, w);
    return 0;
}

/* The residual of the current x into w->r, w->res; from GX_SPEC_MIN loads
   with the first sweep of the refinement step it will usually call for. */
static void residual(const struct gx_system *sys, struct gx_work *w)
{
    if (w->fac.kind == GX_SOLVER_STRUCTURED && sys->n >= GX_SPEC_MIN)
        gx_structured_residual(&w->fac, sys, &w->lay, w->q, w->x, w->b, w->r, &w->res);
    else
        gx_residual(sys, &w->lay, w->q, w->x, w->b, w->r, &w->res);   /* no F->spec is set below GX_SPEC_MIN */
    w->res_pending = 0;
}

/* Whether a residual rr asks for a refinement step after one of prev. */
static int step_wanted(const gx_resid *res, double prev)
{
    double rn = res->rr;
    if (rn <= 1e-28 * res->bb) return 0;
    return rn < prev * 1e-2 && rn != 0;
}

/* Refinement from the residual in w (blind: from the step the back pass
   began, GX_SPEC_BACK, before any residual). */
static void refine_steps(const struct gx_system *sys, struct gx_work *w, int blind)
{
    gx_layout *L = &w->lay;
    gx_factor *F = &w->fac;
    size_t n = L->n_rows;
    const double *Pf = friction_P(w), *Qf = Pf ? w->Qf : NULL;
    /* The residual is looked at whatever the condition estimate: the structured
       (Woodbury) route is not backward stable, and at estimates of only 1e3–1e5
       its residual can be 1e3 times rounding. Refine while the residual exceeds
       1e-14 ‖b‖ and the last step gained a factor of 10: below that the
       residual is at the noise of its own evaluation (10⁶ loads: ~1e-14).
       Nor after a step whose correction was within 4ε‖x‖: having gained 10×,
       it left an error of a tenth of that, under x's own rounding, and a
       further step only moves x by an ulp or two at random (measured at
       65,536 and 10⁶ loads: steps after the first change x by 0.9ε‖x‖ and
       leave the residual where it was, or raise it). A step after which
       refinement stops whatever the residual (the third, or by that rule)
       leaves the residual to the report pass, which reads the same rows: it
       is only for the diagnostics. With the first step's first sweep in
       the back pass (GX_SPEC_MIN), 10⁶ loads take four sweeps, not seven:
       factor, back, the step's second, report. */
    double prev = INFINITY;
    for (int step = 0; step < 3; step++) {
        if (!blind || step > 0) {
            if (!step_wanted(&w->res, prev)) break;
            prev = w->res.rr;
        }
        double dd = 0, xx = 0;
        if (F->kind == GX_SOLVER_STRUCTURED) {
            gx_structured_refine(F, sys, L, Pf, Qf, w->r, w->x, w->q, w->xs, &dd, &xx);
        } else {
            gx_factor_solve(F, sys, L, w->r);
            for (size_t r = 0; r < n; r++) {
                w->x[r] += w->r[r];
                dd += w->r[r] * w->r[r];
                xx += w->x[r] * w->x[r];
            }
            gx_apply(sys, L, w->x, Pf, Qf, w->q, w->xs);
        }
        w->refinement_steps++;
        w->dz_valid = w->dz_by_body = 0;
        if (step == 2 || dd <= 16 * DBL_EPSILON * DBL_EPSILON * xx) {
            w->res_pending = 1;
            break;
        }
        residual(sys, w);
    }
}

/* The residual b − Ax = −(J q̈ + c) of the current solution, for the
   diagnostics, and iterative refinement while it says rounding cost digits. */
void gx_refine(const struct gx_system *sys, struct gx_work *w)
{
    if (w->checked) return;
    w->checked = 1;
    gx_layout *L = &w->lay;
    gx_factor *F = &w->fac;
    size_t n = L->n_rows;
    const double *Pf = friction_P(w), *Qf = Pf ? w->Qf : NULL;
    if (w->q_stale) gx_apply(sys, L, w->x, Pf, Qf, w->q, w->xs);
    w->q_stale = 0;
    ensure_b(sys, w);
    /* where the back pass ran a step's first sweep (GX_SPEC_BACK), the step is
       taken without the residual before it: from GX_SPEC_MIN loads a step is
       the rule, and summing the residual first would cost the sweep saved */
    int blind = F->spec == GX_SPEC_BACK && n > 0;
    w->refine_open = 0;
    int defer = !blind && n > 0 && w->report_next && sys->n < GX_DEFER_MAX;
    if (defer && !w->step_seen) {
        w->res_pending = w->refine_open = 1;
        return;
    }
    if (!blind) residual(sys, w);
    if (n == 0) return;
    int steps = w->refinement_steps;
    refine_steps(sys, w, blind);
    if (defer) w->step_seen = w->refinement_steps > steps;
}

/* After a report pass that summed the residual gx_refine left to it: the
   steps that residual asks for (none, as a rule), from the residual again
   with its rows (the report keeps only the sums). Returns 1 when x moved
   and the report is to run again. */
int gx_refine_resume(const struct gx_system *sys, struct gx_work *w)
{
    if (!w->refine_open) return 0;
    w->refine_open = 0;
    w->step_seen = step_wanted(&w->res, INFINITY);
    if (!w->step_seen) return 0;
    residual(sys, w);
    refine_steps(sys, w, 0);
    return 1;
}

double gx_carrier_delta_z(const struct gx_system *sys, const double *f0)
{
    double u[3];
    m3_mul_v(u, sys->invI0, f0 + 3);
    return 0.5 * (sys->inv_m0 * v3_dot(f0, f0) + v3_dot(f0 + 3, u));
}

/* gx_row_wrench's case of a load whose friction sticks: all its rows' wrench. */
const double *gx_row_wrench_stuck(const struct gx_work *w, size_t i, double *buf)
{
    const gx_layout *L = &w->lay;
    gx_rows_sum((const double (*)[3])L->e[L->off[i]], L->ntr[i], lay_rows(L, i), L->ax[i], w->x + L->off[i], buf);
    return buf;
}

/* min ΔZ body by body at the current solution. */
double gx_min_delta_z(const struct gx_system *sys, const struct gx_work *w, double *by_body)
{
    double f0[6] = {0, 0, 0, 0, 0, 0}, total = 0;
    /* by chunks, as the sweeps that sum it too (par.h) */
    for (size_t c = 0; c < gx_chunks(sys->n); c++) {
        double fc[6] = {0, 0, 0, 0, 0, 0}, tc = 0;
        size_t i0, i1;
        gx_chunk_bounds(sys->n, c, &i0, &i1);
        for (size_t i = i0; i < i1; i++) {
            double W[6];
            double z = gx_load_delta_z(&sys->loads[i], gx_row_wrench(w, i, W), fc);
            if (by_body) by_body[i + 1] = z;
            tc += z;
        }
        for (int k = 0; k < 6; k++) f0[k] += fc[k];
        total += tc;
    }
    double z0 = gx_carrier_delta_z(sys, f0);
    if (by_body) by_body[0] = z0;
    return total + z0;
}

/* Joint i's friction: the slipping force and couple, or where a channel
   sticks, what its stuck rows hold (inline here: the history calls it for
   every joint at every iteration). */
static inline void joint_friction(const struct gx_system *sys, const struct gx_work *w, size_t i, double *force,
                                  double *moment)
{
    if (w->fric) {
        v3_set(force, w->Pf + 3 * i);
        v3_set(moment, w->Qf + 3 * i);
    } else {
        v3_zero(force);
        v3_zero(moment);
    }
    if (w->kind_v[i] == GX_CH_STUCK || w->kind_w[i] == GX_CH_STUCK) {
        double R[3], M[3], Hv[3], Hw[3];
        gx_reaction_split(sys, &w->lay, i, w->x, R, M, Hv, Hw);
        if (w->kind_v[i] == GX_CH_STUCK) v3_set(force, Hv);
        if (w->kind_w[i] == GX_CH_STUCK) v3_set(moment, Hw);
    }
}

void gx_joint_friction(const struct gx_system *sys, const struct gx_work *w, size_t i, double *force, double *moment)
{
    joint_friction(sys, w, i, force, moment);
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

typedef struct record_job {
    const struct gx_system *sys;
    const struct gx_work *w;
    gx_history_joint *out;
} record_job;

/* The held joints of loads [i0, i1), from the chunk's first (chunk_held). */
static GX_ALWAYS_INLINE void record_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    const record_job *rj = ctx;
    const struct gx_system *sys = rj->sys;
    const struct gx_work *w = rj->w;
    const unsigned char *held = w->lay.held;
    const double *xs = w->xs;
    gx_history_joint *out = rj->out;
    size_t j = w->lay.chunk_held[c];
    for (size_t i = i0; i < i1; i++) {
        if (!held[i]) continue;
        gx_history_joint *h = &out[j++];
        v3_set(h->force, xs + 6 * i);
        v3_set(h->moment, xs + 6 * i + 3);
        joint_friction(sys, w, i, h->friction_force, h->friction_moment);
    }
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
    it->min_delta_z = w->dz_valid ? w->dz : gx_min_delta_z(sys, w, NULL);
    it->joints = w->hist + (size_t)k * sys->n;
    record_job rj = {sys, w, it->joints};
    GX_PAR_RUN(w->lay.par, sys->n, record_chunk, &rj);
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
    w->resp_valid = 0;
    for (size_t i = 0; i < sys->n; i++) {
        const gx_load *ld = &sys->loads[i];
        w->kind_v[i] = w->kind_w[i] = GX_CH_NONE;
        if (!w->held[i] || !ld->has_friction) continue;
        double lin[3], ang[3], u[3];
        int acc = 0;   /* the relative acceleration, where a velocity is zero */
        for (int ch = 0; ch < 2; ch++) {
            int nf = ch ? ld->nfw : ld->nfv;
            if (!nf || (ch && !(ld->rf > 0))) continue;
            const double *F = ch ? ld->Fw : ld->Fv;
            unsigned char *kind = ch ? &w->kind_w[i] : &w->kind_v[i];
            double *dir = (ch ? w->dir_w : w->dir_v) + 3 * i;
            gx_project(F, nf, ch ? ld->wrel : ld->vrel, u);
            double s = v3_norm(u);
            if (s > ZERO_VELOCITY) { *kind = GX_CH_VELOCITY; v3_scale(dir, 1.0 / s, u); continue; }
            if (!acc) { gx_rel_acc(sys, i, w->q, 1, lin, ang); acc = 1; }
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
    if (gx_factor_build(&w->fac, sys, L, w->solver, w->b, err)) return -1;
    w->b_ideal = 1;
    w->b_fric = 0;
    w->have_zero = 0;
    w->resp_valid = 0;
    w->cond = gx_condition_estimate(&w->fac, L);
    return 0;
}

static int relayout(const struct gx_system *sys, struct gx_work *w, gx_error *err)
{
    unsigned char *sv = w->lay.stick_v, *sw = w->lay.stick_w;
    for (size_t i = 0; i < sys->n; i++) {
        sv[i] = w->kind_v[i] == GX_CH_STUCK;
        sw[i] = w->kind_w[i] == GX_CH_STUCK;
    }
    gx_layout_marks(&w->lay, sys, w->held, sv, sw);
    return factor_layout(sys, w, err);
}

int gx_solve_config(const struct gx_system *sys, struct gx_work *w, const unsigned char *held, gx_config_result *cr,
                    gx_error *err)
{
    memset(cr, 0, sizeof *cr);
    cr->converged = 1;
    cr->method = sys->opt.friction_method;
    if (held != w->held) memcpy(w->held, held, sys->n);
    gx_layout_marks(&w->lay, sys, w->held, NULL, NULL);
    if (factor_layout(sys, w, err)) return -1;
    gx_friction_zero(sys, w);
    int any_friction = 0;
    for (size_t i = 0; sys->any_friction && i < sys->n; i++) any_friction |= held[i] && sys->loads[i].has_friction;
    w->report_next = !any_friction;
    gx_solve_at_friction(sys, w, 1);
    w->report_next = 0;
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
        gx_refine(sys, w);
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
