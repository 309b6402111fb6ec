/* Stage 6: report. The pipeline of gx_solve() — the configuration before
   release, then after it — and what it leaves in the solution: reactions in
   both frames, accelerations in own axes, least constraint body by body,
   diagnostics and warnings (response-format.md). */
#include "internal.h"
#include "pole.h"

#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DENSE_MAX_ROWS 8192         /* 512 MiB of A: beyond, dense is refused */
#define MATRIX_MAX_ROWS 2048        /* include_matrix returns A in full */

gx_solution *gx_solution_new(void)
{
    gx_solution *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->work_ = calloc(1, sizeof *s->work_);
    s->warnings = calloc(16, sizeof *s->warnings);
    if (!s->work_ || !s->warnings) {
        gx_solution_free(s);
        return NULL;
    }
    return s;
}

static void free_arrays(gx_solution *s)
{
    free(s->joints); free(s->accelerations.loads); free(s->delta_z_by_body);
    free(s->separation.released); free(s->separation.accelerations_after.loads);
    free(s->separation.joints_after); free(s->separation.relative);
    free(s->matrix_A); free(s->matrix_b);
    s->joints = NULL; s->accelerations.loads = NULL; s->delta_z_by_body = NULL;
    s->separation.released = NULL; s->separation.accelerations_after.loads = NULL;
    s->separation.joints_after = NULL; s->separation.relative = NULL;
    s->matrix_A = s->matrix_b = NULL;
}

void gx_solution_free(gx_solution *s)
{
    if (!s) return;
    free_arrays(s);
    free(s->warnings);
    gx_work_free(s->work_);
    free(s->work_);
    free(s);
}

static size_t solution_cap(const gx_solution *s) { return s->work_->cap; }

static int solution_reserve(gx_solution *s, const struct gx_system *sys)
{
    size_t n = sys->n;
    int fresh = !s->joints || !s->accelerations.loads || !s->delta_z_by_body || solution_cap(s) < n;
    if (gx_work_reserve(s->work_, sys)) return -1;
    if (fresh) {
        free_arrays(s);
        n = solution_cap(s);
        s->joints = malloc(n * sizeof *s->joints);
        s->accelerations.loads = malloc(n * sizeof *s->accelerations.loads);
        s->delta_z_by_body = malloc((n + 1) * sizeof *s->delta_z_by_body);
        if (!s->joints || !s->accelerations.loads || !s->delta_z_by_body) return -1;
        gx_advise_huge(s->joints, n * sizeof *s->joints);
        gx_advise_huge(s->accelerations.loads, n * sizeof *s->accelerations.loads);
    }
    /* the separation's arrays only for systems that release something, at the
       capacity of the others (a fresh size frees them all) */
    gx_separation *have = &s->separation;
    if (sys->n_released && !(have->released && have->accelerations_after.loads && have->joints_after && have->relative)) {
        gx_separation *sp = &s->separation;
        size_t cap = solution_cap(s);
        free(sp->released); free(sp->accelerations_after.loads); free(sp->joints_after); free(sp->relative);
        sp->released = malloc(cap * sizeof *sp->released);
        sp->accelerations_after.loads = malloc(cap * sizeof *sp->accelerations_after.loads);
        sp->joints_after = malloc(cap * sizeof *sp->joints_after);
        sp->relative = malloc(cap * sizeof *sp->relative);
        if (!sp->released || !sp->accelerations_after.loads || !sp->joints_after || !sp->relative) return -1;
    }
    return 0;
}

/* Only %s and %d: the friction warnings, which the forced five-iteration
   solve of make bench raises each time. vsnprintf costs 1.6k instructions
   there, for libquadmath (LAPACK's runtime) registers a printf modifier, and
   that sends every printf of the process down glibc's positional path. */
static int plain_format(const char *f)
{
    while ((f = strchr(f, '%')) != NULL) {
        if (f[1] != 's' && f[1] != 'd') return 0;
        f += 2;
    }
    return 1;
}

static size_t append(char *out, size_t cap, size_t n, const char *s, size_t len)
{
    if (len > cap - 1 - n) len = cap - 1 - n;
    memcpy(out + n, s, len);
    return n + len;
}

static void format_plain(char *out, size_t cap, const char *f, va_list ap)
{
    size_t n = 0;
    for (;;) {
        const char *p = strchr(f, '%');
        n = append(out, cap, n, f, p ? (size_t)(p - f) : strlen(f));
        if (!p) break;
        char num[16];
        const char *a;
        if (p[1] == 's') {
            a = va_arg(ap, const char *);
        } else {
            int v = va_arg(ap, int), k = (int)sizeof num - 1;
            unsigned u = v < 0 ? 0u - (unsigned)v : (unsigned)v;
            num[k] = 0;
            do num[--k] = (char)('0' + u % 10); while ((u /= 10) != 0);
            if (v < 0) num[--k] = '-';
            a = num + k;
        }
        n = append(out, cap, n, a, strlen(a));
        f = p + 2;
    }
    out[n] = 0;
}

static void warn(gx_solution *s, const char *code, const char *pointer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static void warn(gx_solution *s, const char *code, const char *pointer, const char *fmt, ...)
{
    if (s->n_warnings >= 16) return;
    gx_warning *wn = &s->warnings[s->n_warnings++];
    size_t nc = strlen(code), np = pointer ? strlen(pointer) : 0;
    if (nc >= sizeof wn->code) nc = sizeof wn->code - 1;
    if (np >= sizeof wn->pointer) np = sizeof wn->pointer - 1;
    memcpy(wn->code, code, nc);
    wn->code[nc] = 0;
    if (np) memcpy(wn->pointer, pointer, np);
    wn->pointer[np] = 0;
    va_list ap;
    va_start(ap, fmt);
    if (plain_format(fmt)) format_plain(wn->message, sizeof wn->message, fmt, ap);
    else vsnprintf(wn->message, sizeof wn->message, fmt, ap);
    va_end(ap);
}

static gx_friction_state channel_state(unsigned char kind)
{
    if (kind == GX_CH_STUCK) return GX_STATE_STICK;
    if (kind == GX_CH_VELOCITY || kind == GX_CH_IMPENDING) return GX_STATE_SLIP;
    return GX_STATE_NONE;
}

static gx_friction_state joint_state(gx_friction_state slide, gx_friction_state turn)
{
    if (slide == GX_STATE_STICK || turn == GX_STATE_STICK) return GX_STATE_STICK;
    if (slide == GX_STATE_SLIP || turn == GX_STATE_SLIP) return GX_STATE_SLIP;
    return GX_STATE_NONE;
}

static void fill_joint(const struct gx_system *sys, const struct gx_work *w, size_t i, gx_joint_result *r)
{
    const gx_load *ld = &sys->loads[i];
    const double *xs = w->xs + 6 * i;
    r->load = i;
    r->type = ld->type;
    v3_set(r->force, xs);
    v3_set(r->moment, xs + 3);
    m3_mul_v(r->force_load_axes, ld->C, r->force);
    m3_mul_v(r->moment_load_axes, ld->C, r->moment);
    r->n_translation = ld->nv;
    r->n_rotation = ld->nw;
    r->basis_translation = (const double (*)[3])ld->Bv;
    r->basis_rotation = (const double (*)[3])ld->Bw;
    size_t o = w->lay.off[i];
    for (int k = 0; k < ld->nv; k++) r->multipliers_translation[k] = w->x[o + (size_t)k];
    for (int k = 0; k < ld->nw; k++) r->multipliers_rotation[k] = w->x[o + w->lay.ntr[i] + (size_t)k];
    if (w->fric) {
        r->slide = channel_state(w->kind_v[i]);
        r->turn = channel_state(w->kind_w[i]);
        r->state = joint_state(r->slide, r->turn);
        gx_joint_friction(sys, w, i, r->friction_force, r->friction_moment);
    } else {   /* a system without friction: no channels, and no friction call for each joint */
        r->slide = r->turn = r->state = GX_STATE_NONE;
        v3_zero(r->friction_force);
        v3_zero(r->friction_moment);
    }
}

/* One chunk's sums of the report pass. */
typedef struct report_part {
    double f0[6], total, sum;
    gx_resid rz;
    size_t j_end;
} report_part;
_Static_assert(sizeof(report_part) <= GX_PART_BYTES, "a chunk's slot holds its sums");

typedef struct report_job {
    const struct gx_system *sys;
    const struct gx_work *w;
    gx_joint_result *out;
    gx_motion *m;
    double *by_body;
    int pending;
    int have_dz;                /* the back pass left min ΔZ in by_body (w->dz_by_body) */
} report_job;

/* Loads [i0, i1): the held joints (from the chunk's first, chunk_held),
   the accelerations in own axes, min ΔZ body by body unless the back pass
   left it (have_dz), the residual where
   refinement left it to this pass (gx_refine), and the sum of every number
   written, so that one test says all are finite. */
GX_SWEEP static void report_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    /* the job's fields as locals: the stores to the results could alias them */
    const report_job *jb = ctx;
    const struct gx_system *sys = jb->sys;
    const struct gx_work *w = jb->w;
    const double *q = w->q;
    gx_body_motion *ml = jb->m->loads;
    gx_joint_result *out = jb->out;
    double *by_body = jb->by_body;
    int pending = jb->pending, have_dz = jb->have_dz;
    report_part *p = gx_part(w->lay.par, c);
    double f0[6] = {0, 0, 0, 0, 0, 0}, total = 0, sum = 0;
    gx_resid rz = {0, 0, 0, 0, 0, 0};
    size_t j = w->lay.chunk_held[c];
    for (size_t i = i0; i < i1; i++) {
        const gx_load *ld = &sys->loads[i];
        if (pending) {
            gx_prefetch_load_rows(sys, &w->lay, i, GX_LOAD_LINE(C));
            int n = lay_rows(&w->lay, i);
            if (n) gx_resid_load(sys, &w->lay, i, n, q, w->x, w->b, NULL, &rz);
        } else {
            gx_prefetch_load(sys, i, GX_LOAD_LINE(C));
        }
        const double *qi = q + 6 * (i + 1);
        m3_mul_v(ml[i].linear, ld->C, qi);
        m3_mul_v(ml[i].angular, ld->C, qi + 3);
        if (!have_dz) {
            double W[6];
            double z = gx_load_delta_z(ld, gx_row_wrench(w, i, W), f0);
            if (by_body) by_body[i + 1] = z;
            total += z;
        }
        sum += qi[0] + qi[1] + qi[2] + qi[3] + qi[4] + qi[5];
        if (!w->lay.held[i]) continue;
        gx_joint_result *r = &out[j++];
        fill_joint(sys, w, i, r);
        for (int k = 0; k < 3; k++) sum += r->force[k] + r->moment[k] + r->friction_force[k] + r->friction_moment[k];
    }
    p->j_end = j;
    for (int k = 0; k < 6; k++) p->f0[k] = f0[k];
    p->total = total;
    p->sum = sum;
    p->rz = rz;
}

/* One sweep over the loads for the report (by_body may be NULL); *acc gets
   the sum of every number written. Returns the joints written. */
static size_t report_sweep(const struct gx_system *sys, struct gx_work *w, gx_joint_result *out,
                           gx_motion *m, double *by_body, double *dz, double *acc)
{
    const double *q = w->q;
    v3_set(m->carrier.linear, q);
    v3_set(m->carrier.angular, q + 3);
    /* the back pass's sums are the ones taken here, in the same order */
    report_job jb = {sys, w, out, m, by_body, w->res_pending, by_body && w->dz_by_body && by_body == w->dz_body};
    GX_PAR_RUN(w->lay.par, sys->n, report_chunk, &jb);
    double f0[6] = {0, 0, 0, 0, 0, 0}, total = 0, sum = 0;
    gx_resid rz = {0, 0, 0, 0, 0, 0};
    size_t nc = gx_chunks(sys->n);
    for (size_t c = 0; c < nc; c++) {
        const report_part *p = gx_part(w->lay.par, c);
        for (int k = 0; k < 6; k++) f0[k] += p->f0[k];
        total += p->total;
        sum += p->sum;
        gx_resid_add(&rz, &p->rz);
    }
    if (jb.have_dz) {
        *dz = w->dz;
    } else {
        double z0 = gx_carrier_delta_z(sys, f0);
        if (by_body) by_body[0] = z0;
        *dz = total + z0;
    }
    if (jb.pending) {
        w->res = rz;
        w->res_pending = 0;
    }
    *acc = sum + q[0] + q[1] + q[2] + q[3] + q[4] + q[5];
    return ((const report_part *)gx_part(w->lay.par, nc - 1))->j_end;
}

/* The report, swept again where the residual it summed for gx_refine asked
   for a refinement step (gx_refine_resume, GX_DEFER_MAX). */
static size_t report_pass(const struct gx_system *sys, struct gx_work *w, gx_joint_result *out,
                          gx_motion *m, double *by_body, double *dz, double *acc)
{
    size_t n = report_sweep(sys, w, out, m, by_body, dz, acc);
    if (gx_refine_resume(sys, w)) n = report_sweep(sys, w, out, m, by_body, dz, acc);
    return n;
}

/* S = Σ ½(m V̇² + ω̇ᵀIω̇) + ω̇·(ω × Iω): the energy of accelerations (1.3). */
double gx_energy_s(const struct gx_system *sys, const double *q)
{
    double S = 0;
    for (size_t b = 0; b <= sys->n; b++) {
        const double *d = q + 6 * b;
        double m = b ? sys->loads[b - 1].m : sys->m0;
        const double *I = b ? sys->loads[b - 1].I : sys->I0;
        const double *w = b ? sys->loads[b - 1].w : sys->w0;
        double Ia[3], Iw[3], g[3];
        m3_mul_v(Ia, I, d + 3);
        m3_mul_v(Iw, I, w);
        v3_cross(g, w, Iw);
        S += 0.5 * (m * v3_dot(d, d) + v3_dot(d + 3, Ia)) + v3_dot(d + 3, g);
    }
    return S;
}

/* ½ bᵀx, ½ xᵀAx, ‖Ax − b‖/‖b‖, the backward error and max |J q̈ + c| of the
   state in w, from the sums of its last residual pass (Ax − b = J q̈ + c,
   since q̈ = a + 𝓜⁻¹Jᵀx). */
static void fill_diagnostics(const struct gx_system *sys, struct gx_work *w, gx_diagnostics *d)
{
    size_t n = w->lay.n_rows;
    double bx = w->res.bx, rx = w->res.rx, res = w->res.rr, bn = w->res.bb, xn = w->res.xx, viol = w->res.viol;
    d->constraint_rows = (int)n;
    d->half_b_Ainv_b = 0.5 * bx;
    d->half_x_A_x = 0.5 * (bx + rx);
    d->residual = bn > 0 ? sqrt(res / bn) : sqrt(res);
    double den = (n ? w->fac.anorm : 0) * sqrt(xn) + sqrt(bn);
    d->backward_error = den > 0 ? sqrt(res) / den : sqrt(res);
    /* the structured solver's estimate is a bound, sharpened (a column of A⁻¹,
       and Hager's solves if that falls short) only where the bound would warn */
    if (gx_would_warn(w->cond, d->backward_error)) w->cond = gx_condition_sharpen(&w->fac, sys, &w->lay);
    d->constraint_violation = viol;
    d->condition_estimate = w->cond;
    d->smallest_pivot = n ? w->fac.min_pivot : 0.0;
    d->solver = w->solver;
    d->refinement_steps = w->refinement_steps;
    d->threads = (int)gx_par_used(&w->par);
}

static void fill_friction(const struct gx_system *sys, const struct gx_work *w, const gx_config_result *cr,
                          gx_friction_report *f)
{
    f->active = 0;
    for (size_t i = 0; sys->any_friction && i < sys->n; i++) f->active |= w->lay.held[i] && sys->loads[i].has_friction;
    f->converged = cr->converged;
    f->method = cr->method;
    f->iterations = cr->iterations;
    f->rounds = cr->rounds;
    f->n_history = f->active && w->record ? w->n_iter : 0;
    f->history = f->n_history ? w->iters : NULL;
}

static void config_warnings(gx_solution *s, const gx_config_result *cr, double cond, double berr, const char *when)
{
    if (cr->warn_cycle)
        warn(s, "stick_slip_cycle", "/options/friction",
             "%sstick/slip states did not settle in 20 rounds; the last solution is returned", when);
    if (cr->warn_inconsistent)
        warn(s, "friction_inconsistent", "/options/friction",
             "%sno consistent friction solution: neither iteration converged (Painleve regime)", when);
    else if (cr->warn_not_converged)
        warn(s, "friction_not_converged", "/options/friction",
             "%sfriction iteration stopped after %d iterations without reaching the tolerance", when, cr->iterations);
    if (cr->warn_indeterminate)
        warn(s, "friction_indeterminate", "/options/friction",
             "%splain iteration diverges here but the accelerated method converged: another consistent "
             "solution may exist (Painleve regime)", when);
    if (!gx_would_warn(cond, berr)) return;
    double e = fmax(berr, DBL_EPSILON);
    if (cond > GX_COND_WARN)
        warn(s, "ill_conditioned", "", "%scondition estimate %.3g exceeds 1e12: expect fewer correct digits",
             when, cond);
    else
        warn(s, "ill_conditioned", "",
             "%scondition estimate %.3g times backward error %.3g: the reactions may have only about %.0f correct "
             "digits", when, cond, e, fmax(0.0, -log10(cond * e)));
}

/* options.solver "auto": the structured solve is the faster one from a single
   load up (make bench measures the ratio at every size), so auto is it. */
static gx_solver_kind pick_solver(const struct gx_system *sys)
{
    return sys->opt.solver == GX_SOLVER_DENSE ? GX_SOLVER_DENSE : GX_SOLVER_STRUCTURED;
}

static int include_matrix(const struct gx_system *sys, gx_solution *s)
{
    struct gx_work *w = s->work_;
    size_t n = w->lay.n_rows;
    s->matrix_n = n;
    s->matrix_A = malloc((n > 0 ? n * n : 1) * sizeof *s->matrix_A);
    s->matrix_b = malloc((n ? n : 1) * sizeof *s->matrix_b);
    double *hbuf = malloc((n > 0 ? 12 * n : 1) * sizeof *hbuf);
    if (!s->matrix_A || !s->matrix_b || !hbuf) { free(hbuf); return -1; }
    gx_form_dense(sys, &w->lay, s->matrix_A, hbuf);
    free(hbuf);
    memcpy(s->matrix_b, w->b, n * sizeof *w->b);
    return 0;
}

static int separation(const struct gx_system *sys, gx_solution *s, gx_error *err)
{
    struct gx_work *w = s->work_;
    gx_separation *sp = &s->separation;
    memcpy(w->q_before, w->q, 6 * (sys->n + 1) * sizeof *w->q);
    sp->energy_before = gx_energy_s(sys, w->q_before);
    sp->min_delta_z_before = s->min_delta_z;
    sp->n_released = 0;
    for (size_t i = 0; i < sys->n; i++) {
        w->held[i] = !sys->released[i];
        if (sys->released[i]) sp->released[sp->n_released++] = i;
    }
    gx_config_result cr;
    w->record = 0;
    if (gx_solve_config(sys, w, w->held, &cr, err)) return -1;
    double acc;
    sp->n_joints_after = report_pass(sys, w, sp->joints_after, &sp->accelerations_after, NULL,
                                     &sp->min_delta_z_after, &acc);
    fill_friction(sys, w, &cr, &sp->friction_after);
    sp->energy_after = gx_energy_s(sys, w->q);
    double ds = 0;
    for (size_t b = 0; b <= sys->n; b++) {
        double d[6];
        for (int k = 0; k < 6; k++) d[k] = w->q[6 * b + k] - w->q_before[6 * b + k];
        double m = b ? sys->loads[b - 1].m : sys->m0;
        const double *I = b ? sys->loads[b - 1].I : sys->I0;
        double Id[3];
        m3_mul_v(Id, I, d + 3);
        ds += 0.5 * (m * v3_dot(d, d) + v3_dot(d + 3, Id));
    }
    sp->delta_s = ds;
    for (size_t k = 0; k < sp->n_released; k++) {
        sp->relative[k].load = sp->released[k];
        gx_rel_acc(sys, sp->released[k], w->q, 1, sp->relative[k].linear, sp->relative[k].angular);
    }
    gx_diagnostics after;
    fill_diagnostics(sys, w, &after);
    config_warnings(s, &cr, w->cond, after.backward_error, "after release: ");
    return 0;
}

/* Every number the solution reports must be finite (response-format.md). */
static int all_finite(const gx_solution *s, double acc)
{
    acc += s->min_delta_z + s->diagnostics.half_b_Ainv_b + s->diagnostics.half_x_A_x + s->diagnostics.residual +
           s->diagnostics.constraint_violation;
    return isfinite(acc);
}

gx_code gx_solve(const gx_system *sys, gx_solution *s, gx_error *err)
{
    gx_error local;
    if (!err) err = &local;
    gx_error_clear(err);
    if (!sys || !s) { gx_fail(err, GX_INTERNAL, "", "no system or solution"); return err->code; }
    if (solution_reserve(s, sys)) { gx_fail(err, GX_INTERNAL, "", "out of memory"); return err->code; }
    struct gx_work *w = s->work_;
    s->n_warnings = 0;
    s->has_separation = 0;
    s->matrix_n = 0;
    free(s->matrix_A); free(s->matrix_b);
    s->matrix_A = s->matrix_b = NULL;
    size_t rows = sys->base_rows;
    w->solver = pick_solver(sys);
    w->refinement_steps = 0;
    if (w->solver == GX_SOLVER_DENSE && 6 * sys->n > DENSE_MAX_ROWS && rows > DENSE_MAX_ROWS / 2) {
        gx_fail(err, GX_TOO_LARGE, "/options/solver",
                "the dense solver is limited to %d constraint rows (this system has %zu or more): use \"structured\"",
                DENSE_MAX_ROWS / 2, rows);
        return err->code;
    }
    if (sys->opt.include_matrix && 6 * sys->n > MATRIX_MAX_ROWS) {
        gx_fail(err, GX_TOO_LARGE, "/options/include_matrix",
                "include_matrix is limited to systems of at most %d loads", MATRIX_MAX_ROWS / 6);
        return err->code;
    }
    memset(w->held, 1, sys->n);
    gx_config_result cr;
    w->record = 1;
    /* the back pass may leave min ΔZ in the solution's array for this report alone */
    w->dz_body = s->delta_z_by_body;
    int bad = gx_solve_config(sys, w, w->held, &cr, err);
    double acc;
    if (!bad)
        s->n_joints = report_pass(sys, w, s->joints, &s->accelerations, s->delta_z_by_body, &s->min_delta_z, &acc);
    w->dz_body = NULL;
    if (bad) return err->code;
    fill_diagnostics(sys, w, &s->diagnostics);
    fill_friction(sys, w, &cr, &s->friction);
    config_warnings(s, &cr, w->cond, s->diagnostics.backward_error, "");
    if (sys->opt.include_matrix && include_matrix(sys, s)) {
        gx_fail(err, GX_INTERNAL, "", "out of memory");
        return err->code;
    }
    if (!all_finite(s, acc)) {
        gx_fail(err, GX_ILL_CONDITIONED, "",
                "the solution is not representable in double precision (condition estimate %.3g)", w->cond);
        return err->code;
    }
    if (sys->n_released) {
        if (separation(sys, s, err)) return err->code;
        s->has_separation = 1;
    }
    return GX_OK;
}
