/* Stage 4: Coulomb friction (physics.md §4). A round keeps its factorisation
 * and channel directions; friction only moves b, so each iteration is one
 * back-substitution. The iteration's state is the vector N of the joints'
 * normal reactions |R_i|: given N, friction is known, one solve gives new
 * reactions and so g(N). The paper iterates N ← g(N); the accelerated method
 * is Anderson mixing on the same map (window 5), which converges where the
 * plain map contracts slowly or not at all (Painlevé: N = |n0 + μ g N| with
 * μ|g| ≥ 1).
 */
#include "internal.h"
#include "vec3.h"

#include <stdlib.h>
#include <string.h>

#define AA_WINDOW 5
#define STICK_ATOL 1e-12
#define SLIP_RTOL 1e-9

typedef struct run {
    int converged, diverged, iterations;
    double first_ratio;     /* ‖f_2‖/‖f_1‖: contraction of one plain step */
} run;

static double norm2(const double *v, size_t n)
{
    double s = 0;
    for (size_t k = 0; k < n; k++) s += v[k] * v[k];
    return sqrt(s);
}

static size_t collect_slipping(const struct gx_system *sys, struct gx_work *w)
{
    size_t nf = 0;
    for (size_t i = 0; i < sys->n; i++) {
        int sv = w->kind_v[i] == GX_CH_VELOCITY || w->kind_v[i] == GX_CH_IMPENDING;
        int sw = w->kind_w[i] == GX_CH_VELOCITY || w->kind_w[i] == GX_CH_IMPENDING;
        if (w->lay.held[i] && (sv || sw)) w->fidx[nf++] = i;
    }
    return nf;
}

/* |R_i| of the slipping joints' own held directions, never friction or holding. */
static void normals_of(const struct gx_system *sys, const struct gx_work *w, size_t nf, double *u)
{
    (void)sys;
    for (size_t k = 0; k < nf; k++) u[k] = v3_norm(w->xs + 6 * w->fidx[k]);
}

/* Solve at the friction of normals u (over the slipping joints), record the
   iteration, and return g(u) in g. */
static void evaluate(const struct gx_system *sys, struct gx_work *w, size_t nf, const double *u, double *g)
{
    memset(w->N, 0, sys->n * sizeof *w->N);
    for (size_t k = 0; k < nf; k++) w->N[w->fidx[k]] = u[k];
    gx_friction_forces(sys, w, w->N);
    gx_solve_at_friction(sys, w, 0);
    normals_of(sys, w, nf, g);
}

/* The change of the joints' R, M since the last iteration, ‖Δx‖² and ‖x‖²
   summed by chunk (par.h); xs_prev takes xs. */
typedef struct change_part {
    double step, size;
} change_part;

static GX_ALWAYS_INLINE void change_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    struct gx_work *w = ctx;
    const double *xs = w->xs;
    double *prev = w->xs_prev, step = 0, size = 0;
    for (size_t j = 6 * i0; j < 6 * i1; j++) {
        double a = xs[j], d = a - prev[j];
        step += d * d;
        size += a * a;
        prev[j] = a;
    }
    change_part *p = gx_part(w->lay.par, c);
    p->step = step;
    p->size = size;
}

/* Bookkeeping shared by both methods after the solve of iteration k. */
static int step_done(const struct gx_system *sys, struct gx_work *w, int k, double *steps, run *out)
{
    double step = 0, size = 0;
    GX_PAR_RUN(w->lay.par, sys->n, change_chunk, w);
    for (size_t c = 0; c < gx_chunks(sys->n); c++) {
        const change_part *p = gx_part(w->lay.par, c);
        step += p->step;
        size += p->size;
    }
    double rel = size > 0 ? sqrt(step / size) : sqrt(step);
    steps[k % 4] = sqrt(step);
    gx_record_iteration(sys, w, k, 1, rel);
    out->iterations = k;
    if (!isfinite(rel)) { out->diverged = 1; return 1; }
    if (rel < sys->opt.friction_tolerance) { out->converged = 1; return 1; }
    /* diverging: the change grew three iterations running */
    if (k >= 4 && steps[k % 4] > steps[(k - 1) % 4] && steps[(k - 1) % 4] > steps[(k - 2) % 4] &&
        steps[(k - 2) % 4] > steps[(k - 3) % 4])
        out->diverged = 1;
    return 0;
}

static void iteration_zero(const struct gx_system *sys, struct gx_work *w)
{
    /* the layout's ideal solution may be in w already (gx_solve_config's first solve) */
    if (!(w->fric_zero && w->have_zero)) {
        gx_friction_zero(sys, w);
        gx_solve_at_friction(sys, w, 1);
    }
    memcpy(w->xs_prev, w->xs, 6 * sys->n * sizeof *w->xs);
    w->n_iter = 0;
    gx_record_iteration(sys, w, 0, 0, 0.0);
}

static run run_plain(const struct gx_system *sys, struct gx_work *w, size_t nf, int stop_on_divergence)
{
    run out = {0, 0, 0, 0};
    double steps[4] = {0, 0, 0, 0};
    double *u = w->aa, *g = w->aa + nf;
    iteration_zero(sys, w);
    normals_of(sys, w, nf, u);
    for (int k = 1; k <= sys->opt.friction_max_iterations; k++) {
        evaluate(sys, w, nf, u, g);
        if (step_done(sys, w, k, steps, &out)) break;
        if (out.diverged && stop_on_divergence) break;
        memcpy(u, g, nf * sizeof *u);
    }
    return out;
}

/* γ = argmin ‖f − ΔF γ‖ by modified Gram–Schmidt; columns that add nothing
   new are dropped (γ = 0). Q overwrites ΔF's copy in q. */
static void least_squares(double *dF, size_t nf, int m, const double *f, double *gamma, double *Rm)
{
    int keep[AA_WINDOW];
    for (int j = 0; j < m; j++) {
        double *qj = dF + (size_t)j * nf;
        double n0 = norm2(qj, nf);
        for (int i = 0; i < j; i++) {
            if (!keep[i]) { Rm[i * AA_WINDOW + j] = 0; continue; }
            double *qi = dF + (size_t)i * nf, d = 0;
            for (size_t k = 0; k < nf; k++) d += qi[k] * qj[k];
            Rm[i * AA_WINDOW + j] = d;
            for (size_t k = 0; k < nf; k++) qj[k] -= d * qi[k];
        }
        double nn = norm2(qj, nf);
        keep[j] = nn > 1e-10 * n0 && nn > 0;
        Rm[j * AA_WINDOW + j] = keep[j] ? nn : 1.0;
        if (keep[j])
            for (size_t k = 0; k < nf; k++) qj[k] /= nn;
    }
    for (int j = m - 1; j >= 0; j--) {
        if (!keep[j]) { gamma[j] = 0; continue; }
        double s = 0, *qj = dF + (size_t)j * nf;
        for (size_t k = 0; k < nf; k++) s += qj[k] * f[k];
        for (int i = j + 1; i < m; i++) s -= Rm[j * AA_WINDOW + i] * gamma[i];
        gamma[j] = s / Rm[j * AA_WINDOW + j];
    }
}

/* Anderson mixing: u_{k+1} = g_k − ΔG γ, γ fitting the latest residual
   f_k = g_k − u_k by the window's residual differences ΔF. */
static run run_anderson(const struct gx_system *sys, struct gx_work *w, size_t nf)
{
    run out = {0, 0, 0, 0};
    double steps[4] = {0, 0, 0, 0};
    double *u = w->aa, *g = u + nf, *f = g + nf, *fp = f + nf, *gp = fp + nf, *work = gp + nf;
    double *dF = work + nf, *dG = dF + AA_WINDOW * nf, *Q = dG + AA_WINDOW * nf;
    double gamma[AA_WINDOW], Rm[AA_WINDOW * AA_WINDOW], f1 = 0;
    int m = 0, head = 0, stalls = 0;
    iteration_zero(sys, w);
    normals_of(sys, w, nf, u);
    for (int k = 1; k <= sys->opt.friction_max_iterations; k++) {
        evaluate(sys, w, nf, u, g);
        for (size_t j = 0; j < nf; j++) f[j] = g[j] - u[j];
        double fn = norm2(f, nf);
        if (k == 1) f1 = fn;
        if (k == 2) out.first_ratio = f1 > 0 ? fn / f1 : 0;
        if (step_done(sys, w, k, steps, &out)) {
            /* a mixed input can repeat itself without being a fixed point:
               that is a stall (e.g. normals clamped at 0), not convergence */
            if (!out.converged || fn <= 10 * sys->opt.friction_tolerance * (norm2(g, nf) + 1e-300)) break;
            out.converged = 0;
            if (++stalls >= 3) break;
        } else {
            stalls = 0;
        }
        out.diverged = 0;
        if (k > 1) {
            for (size_t j = 0; j < nf; j++) {
                dF[(size_t)head * nf + j] = f[j] - fp[j];
                dG[(size_t)head * nf + j] = g[j] - gp[j];
            }
            head = (head + 1) % AA_WINDOW;
            if (m < AA_WINDOW) m++;
        }
        memcpy(fp, f, nf * sizeof *f);
        memcpy(gp, g, nf * sizeof *g);
        memcpy(u, g, nf * sizeof *u);
        if (m > 0) {
            memcpy(Q, dF, (size_t)m * nf * sizeof *Q);
            least_squares(Q, nf, m, f, gamma, Rm);
            for (int c = 0; c < m; c++)
                for (size_t j = 0; j < nf; j++) u[j] -= gamma[c] * dG[(size_t)c * nf + j];
        }
        for (size_t j = 0; j < nf; j++)
            if (!(u[j] >= 0)) u[j] = 0;   /* a normal is a magnitude; NaN goes too */
    }
    return out;
}

/* Would the plain iteration diverge at the converged N*? Power steps of the
   map's Jacobian by finite differences: growth three times running says yes. */
static int plain_unstable(const struct gx_system *sys, struct gx_work *w, size_t nf)
{
    double *ustar = w->aa, *v = ustar + nf, *gv = v + nf;
    int saved = w->record;
    w->record = 0;
    normals_of(sys, w, nf, ustar);   /* the converged solution's normals */
    double scale = norm2(ustar, nf);
    double h = 1e-7 * (scale > 0 ? scale : 1.0);
    for (size_t j = 0; j < nf; j++) v[j] = ustar[j] + h / sqrt((double)nf);
    int grew = 0;
    for (int s = 0; s < 8 && grew < 3; s++) {
        evaluate(sys, w, nf, v, gv);
        double d = 0;
        for (size_t j = 0; j < nf; j++) d += (gv[j] - ustar[j]) * (gv[j] - ustar[j]);
        d = sqrt(d);
        if (!(d > 0)) break;
        grew = d > h ? grew + 1 : 0;   /* one plain step amplified the deviation */
        for (size_t j = 0; j < nf; j++) v[j] = ustar[j] + (gv[j] - ustar[j]) * (h / d);
    }
    evaluate(sys, w, nf, ustar, gv);   /* restore the converged state */
    w->record = saved;
    return grew >= 3;
}

static int reserve_aa(struct gx_work *w, size_t n)
{
    size_t need = (6 + 3 * AA_WINDOW) * (n ? n : 1);
    if (need > w->cap_aa) {
        double *p = realloc(w->aa, need * sizeof *p);
        if (!p) return -1;
        w->aa = p;
        w->cap_aa = need;
    }
    if (n > w->cap_fidx) {
        size_t *q = realloc(w->fidx, n * sizeof *q);
        if (!q) return -1;
        w->fidx = q;
        w->cap_fidx = n;
    }
    return 0;
}

int gx_friction_round(const struct gx_system *sys, struct gx_work *w, gx_round_result *rr)
{
    memset(rr, 0, sizeof *rr);
    rr->method = sys->opt.friction_method;
    if (reserve_aa(w, sys->n)) return -1;
    size_t nf = collect_slipping(sys, w);
    if (nf == 0) {
        iteration_zero(sys, w);
        rr->converged = 1;
        return 0;
    }
    if (rr->method == GX_FRICTION_FIXED_POINT) {
        run p = run_plain(sys, w, nf, 1);
        rr->iterations = p.iterations;
        rr->converged = p.converged;
        if (p.converged || !p.diverged) return 0;
        run a = run_anderson(sys, w, nf);
        rr->method = GX_FRICTION_ACCELERATED;
        rr->iterations = a.iterations;
        rr->converged = a.converged;
        rr->indeterminate = a.converged;
        rr->inconsistent = !a.converged;
        return 0;
    }
    run a = run_anderson(sys, w, nf);
    rr->iterations = a.iterations;
    rr->converged = a.converged;
    if (a.converged) {
        rr->indeterminate = a.first_ratio > 0.5 && plain_unstable(sys, w, nf);
        return 0;
    }
    run p = run_plain(sys, w, nf, 1);
    if (p.converged) {
        rr->method = GX_FRICTION_FIXED_POINT;
        rr->iterations = p.iterations;
        rr->converged = 1;
        return 0;
    }
    /* neither converged: return Anderson's run, the method the report names
       (the plain run's diverging iterates are no answer) */
    rr->inconsistent = p.diverged;
    run again = run_anderson(sys, w, nf);
    rr->iterations = again.iterations;
    return 0;
}

/* After a round: every channel tested against the round's solution, all
   states changed at once. Returns whether any changed. */
int gx_channels_update(const struct gx_system *sys, struct gx_work *w)
{
    int changed = 0;
    w->resp_valid = 0;   /* the directions may move */
    for (size_t i = 0; i < sys->n; i++) {
        const gx_load *ld = &sys->loads[i];
        if (!w->lay.held[i] || !ld->has_friction) continue;
        /* a channel that slips with a velocity keeps its direction */
        int kv = w->kind_v[i], kw = w->kind_w[i];
        if ((kv == GX_CH_NONE || kv == GX_CH_VELOCITY) && (kw == GX_CH_NONE || kw == GX_CH_VELOCITY)) continue;
        double lin[3], ang[3], R[3], M[3], Hv[3], Hw[3];
        gx_rel_acc(sys, i, w->q, 1, lin, ang);
        gx_reaction_split(sys, &w->lay, i, w->x, R, M, Hv, Hw);
        double N = v3_norm(R);
        for (int ch = 0; ch < 2; ch++) {
            unsigned char *kind = ch ? &w->kind_w[i] : &w->kind_v[i];
            double *dir = (ch ? w->dir_w : w->dir_v) + 3 * i;
            if (*kind == GX_CH_IMPENDING) {
                double a[3];
                gx_project(ch ? ld->Fw : ld->Fv, ch ? ld->nfw : ld->nfv, ch ? ang : lin, a);
                double an = v3_norm(a);
                if (v3_dot(a, dir) <= STICK_ATOL * (an > 1 ? an : 1)) { *kind = GX_CH_STUCK; changed = 1; }
            } else if (*kind == GX_CH_STUCK) {
                const double *H = ch ? Hw : Hv;
                double hn = v3_norm(H), limit = ld->mu * N * (ch ? ld->rf : 1.0);
                if (hn > limit * (1 + SLIP_RTOL)) {
                    v3_scale(dir, -1.0 / hn, H);
                    *kind = GX_CH_IMPENDING;
                    changed = 1;
                }
            }
        }
    }
    return changed;
}
