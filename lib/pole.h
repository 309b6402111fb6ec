/* Per-load kernels of the passes over the loads, in "pole space": six-vectors
   (linear, angular) of accelerations at a joint's pole and wrenches (force,
   couple) acting there, carrier coordinates. With Ψ_i the carrier's motion
   carried to the pole of joint i, Ψ v = (v_lin + v_ang × r0, v_ang), the rows
   of joint i are J_i q̈ = S_i (pole(q̈_i) − Ψ_i q̈_0), S_i its held
   directions (physics.md §2). Inlined into every pass that needs them. */
#ifndef GX_POLE_H
#define GX_POLE_H

#include "internal.h"
#include "vec3.h"

#include <string.h>

/* Sums over the loads, pairwise: the loads' terms go into cur, and every
   GX_PS_BLOCK loads the block joins a binary counter of partial sums, so that
   rounding grows with log L rather than L (the carrier's right-hand side, K
   and its acceleration are such sums, and at 10⁵ loads a plain running sum
   costs the residual two digits). */
#define GX_PS_BLOCK 16
#define GX_PS_LEVELS 48
typedef struct gx_psum {
    int n, in_block;
    unsigned long blocks;
    double cur[36];
    double lvl[GX_PS_LEVELS][36];
} gx_psum;

/* (loops, not memset and memcpy: n is 6 to 21, where the string
   instructions' start-up costs more than the copy; GCC makes calls of them
   all the same but in the factor pass, Makefile NODIST) */
static inline void gx_ps_init(gx_psum *p, int n)
{
    p->n = n;
    p->in_block = 0;
    p->blocks = 0;
    for (int j = 0; j < n; j++) p->cur[j] = 0.0;
}

/* after each load's terms */
static inline void gx_ps_next(gx_psum *p)
{
    if (++p->in_block < GX_PS_BLOCK) return;
    p->in_block = 0;
    unsigned long b = p->blocks++;
    int k = 0;
    for (; b & 1; b >>= 1, k++)
        for (int j = 0; j < p->n; j++) p->cur[j] += p->lvl[k][j];
    for (int j = 0; j < p->n; j++) {
        p->lvl[k][j] = p->cur[j];
        p->cur[j] = 0.0;
    }
}

/* A sum formed elsewhere (blk, of any number of terms) as a block of its
   own: the block in progress is closed first, however many terms it holds. */
static inline void gx_ps_add_block(gx_psum *p, const double *blk)
{
    if (p->in_block) {
        p->in_block = GX_PS_BLOCK - 1;
        gx_ps_next(p);
    }
    for (int j = 0; j < p->n; j++) p->cur[j] = blk[j];
    p->in_block = GX_PS_BLOCK - 1;
    gx_ps_next(p);
}

/* (memcpy: in the factor pass, where GCC keeps loops loops (Makefile,
   NODIST), a loop over n here took a Soyuz-like solve 1.02 of the time) */
static inline void gx_ps_total(const gx_psum *p, double *out)
{
    memcpy(out, p->cur, (size_t)p->n * sizeof *out);
    for (int k = 0; (p->blocks >> k) != 0; k++)
        if ((p->blocks >> k) & 1)
            for (int j = 0; j < p->n; j++) out[j] += p->lvl[k][j];
}

/* A sum over the chunks of a sweep (par.h): each chunk's gx_ps_total, at
   offset off of its slot, joins a binary counter in the chunks' order as a
   block joins gx_psum's, the last chunk's taking the place of the block in
   progress. A chunk (gx_chunk_loads) of loads that each took one gx_ps_next is a
   whole subtree of gx_psum's, so where every load takes one (the carrier's
   acceleration, say) the sum is to the bit the one of a single pass over
   all the loads. Either way it does not depend on the threads. */
void gx_cs_sum_chunks(const gx_par *par, size_t nc, size_t off, int n, double *out);   /* par.c */

static inline void gx_cs_sum(const gx_par *par, size_t nc, size_t off, int n, double *out)
{
    if (nc > 1) { gx_cs_sum_chunks(par, nc, off, n, out); return; }
    const double *t = (const double *)((const unsigned char *)gx_part(par, 0) + off);
    for (int j = 0; j < n; j++) out[j] = t[j];
}

/* Ψ v */
static inline void gx_psi(const double *r0, const double *v, double *out)
{
    double t[3];
    v3_cross(t, v + 3, r0);
    v3_add(out, v, t);
    v3_set(out + 3, v + 3);
}

/* Ψᵀ w: a wrench at the pole moved to the carrier's centre of mass */
static inline void gx_psit(const double *r0, const double *w, double *out)
{
    double t[3];
    v3_cross(t, r0, w);
    v3_set(out, w);
    v3_add(out + 3, w + 3, t);
}

/* The acceleration of the load's pole from its centre of mass's (lin, ang):
   lin + ang × ρ (out may be lin). */
static inline void gx_pole_acc(const gx_load *ld, const double *lin, const double *ang, double *out)
{
    double t[3];
    v3_cross(t, ang, ld->rho);
    v3_add(out, lin, t);
}

/* What the wrench w at the pole alone does to the load: its centre's
   acceleration lin = w/m and ω̇ = I⁻¹(ρ × w + w_ang). */
static inline void gx_wrench_acc(const gx_load *ld, const double *w, double *lin, double *ang)
{
    double t[3];
    v3_cross(t, ld->rho, w);
    v3_add(t, t, w + 3);
    m3_mul_v(ang, ld->invI, t);
    v3_scale(lin, ld->inv_m, w);
}

/* ξ_i = J_i a_f + c_i over all six directions: how the pole would part if
   the joint let go, with friction (P, Q at the pole, or none) on the load and
   the carrier's free acceleration a0 (friction on it included). b_i = −S_i ξ_i. */
static inline void gx_xi(const gx_load *ld, const double *a0, const double *P, const double *Q, double *xi)
{
    double al[3], aw[3], t[3];
    v3_set(al, ld->a_lin);
    v3_set(aw, ld->a_ang);
    if (P) {
        double W[6], fl[3], fw[3];
        v3_set(W, P);
        v3_set(W + 3, Q);
        gx_wrench_acc(ld, W, fl, fw);
        v3_add(al, al, fl);
        v3_add(aw, aw, fw);
    }
    gx_pole_acc(ld, al, aw, xi);
    v3_cross(t, a0 + 3, ld->r0);
    v3_sub(xi, xi, t);
    v3_sub(xi, xi, a0);
    v3_add(xi, xi, ld->cv);
    v3_sub(xi + 3, aw, a0 + 3);
    v3_add(xi + 3, xi + 3, ld->cw);
}

/* The rows of load i (first row e, nt translation rows) applied to a six-vector;
   ax (gx_layout) says which groups are the carrier's axes, where it is a copy. */
static inline void gx_rows_dot(const double (*e)[3], int nt, int n, unsigned ax, const double *v, double *out)
{
    int k = 0;
    if (ax & GX_AX_V) { v3_set(out, v); k = 3; }
    else for (; k < nt; k++) out[k] = v3_dot(e[k], v);
    if (ax & GX_AX_W) v3_set(out + k, v + 3);
    else for (; k < n; k++) out[k] = v3_dot(e[k], v + 3);
}

/* Σ_k x_k e_k: the force (translation rows) and couple (rotation rows) at the pole. */
static inline void gx_rows_sum(const double (*e)[3], int nt, int n, unsigned ax, const double *x, double *w)
{
    int k = 0;
    if (ax & GX_AX_V) { v3_set(w, x); k = 3; }
    else { v3_zero(w); for (; k < nt; k++) v3_axpy(w, x[k], e[k]); }
    if (ax & GX_AX_W) v3_set(w + 3, x + k);
    else { v3_zero(w + 3); for (; k < n; k++) v3_axpy(w + 3, x[k], e[k]); }
}

/* The wrench W of load i's rows at x, and its held part R, M into xs (the
   stuck friction rows' part is friction, not reaction). */
static inline void gx_wrench(const struct gx_system *sys, const gx_layout *L, size_t i, const double *x, double *W,
                             double *xs)
{
    int n = lay_rows(L, i);
    if (!n) {
        memset(W, 0, 6 * sizeof *W);
        memset(xs, 0, 6 * sizeof *xs);
        return;
    }
    gx_rows_sum((const double (*)[3])L->e[L->off[i]], L->ntr[i], n, L->ax[i], x + L->off[i], W);
    if (L->stick_v[i] || L->stick_w[i]) { gx_reaction_split(sys, L, i, x, xs, xs + 3, NULL, NULL); return; }
    v3_set(xs, W);
    v3_set(xs + 3, W + 3);
}

/* The load's acceleration under the wrench w at its pole, free motion
   included; the carrier takes −Ψᵀw (accumulated in f0). */
static inline void gx_push(const gx_load *ld, const double *w, double *qi, double *f0)
{
    double c[6];
    gx_wrench_acc(ld, w, qi, qi + 3);
    v3_add(qi + 3, qi + 3, ld->a_ang);
    v3_add(qi, qi, ld->a_lin);
    gx_psit(ld->r0, w, c);
    for (int k = 0; k < 6; k++) f0[k] -= c[k];
}

/* ΔZ (2.2) of load i: ½ (a − q̈)ᵀ 𝓜 (a − q̈) with a the free motion friction
   included, so a − q̈ is what the wrench of its rows alone accelerates; the
   carrier takes −Ψᵀ(wrench) into f0. */
static inline double gx_load_delta_z(const gx_load *ld, const double *xs, double *f0)
{
    double t[3], u[3], c[6];
    v3_cross(t, ld->rho, xs);
    v3_add(t, t, xs + 3);
    m3_mul_v(u, ld->invI, t);
    gx_psit(ld->r0, xs, c);
    for (int k = 0; k < 6; k++) f0[k] -= c[k];
    return 0.5 * (ld->inv_m * v3_dot(xs, xs) + v3_dot(t, u));
}

/* gx_push and gx_load_delta_z of the same wrench w in one, their arithmetic
   shared (the same bits as the two): the acceleration, −Ψᵀw into f0 (a
   pairwise sum's block) and into z0f (a plain sum), and min ΔZ returned. */
static inline double gx_push_dz(const gx_load *ld, const double *w, double *qi, double *f0, double *z0f)
{
    double t[3], u[3], c[6];
    v3_cross(t, ld->rho, w);
    v3_add(t, t, w + 3);
    m3_mul_v(u, ld->invI, t);
    v3_scale(qi, ld->inv_m, w);
    v3_add(qi + 3, u, ld->a_ang);
    v3_add(qi, qi, ld->a_lin);
    gx_psit(ld->r0, w, c);
    for (int k = 0; k < 6; k++) {
        f0[k] -= c[k];
        z0f[k] -= c[k];
    }
    return 0.5 * (ld->inv_m * v3_dot(w, w) + v3_dot(t, u));
}

/* (J q̈ + c)_i of load i's rows at the carrier's acceleration q0 and the
   load's qi: S_i (pole(q̈_i) − Ψ_i q̈_0 + c_i). */
static inline void gx_rows_rate(const struct gx_system *sys, const gx_layout *L, size_t i, int n, const double *q0,
                                const double *qi, double *v)
{
    const gx_load *ld = &sys->loads[i];
    double rel[6], p0[6];
    gx_psi(ld->r0, q0, p0);
    gx_pole_acc(ld, qi, qi + 3, rel);
    v3_sub(rel, rel, p0);
    v3_add(rel, rel, ld->cv);
    v3_sub(rel + 3, qi + 3, p0 + 3);
    v3_add(rel + 3, rel + 3, ld->cw);
    gx_rows_dot((const double (*)[3])L->e[L->off[i]], L->ntr[i], n, L->ax[i], rel, v);
}

/* Load i's rows (n > 0) of r = b − Ax = −(J q̈ + c), into r unless it is
   NULL, and their terms of the sums in z (gx_residual's, in its order). */
static inline void gx_resid_load(const struct gx_system *sys, const gx_layout *L, size_t i, int n, const double *q,
                                 const double *x, const double *b, double *r, gx_resid *z)
{
    double v[6];
    size_t o = L->off[i];
    gx_rows_rate(sys, L, i, n, q, q + 6 * (i + 1), v);
    for (int k = 0; k < n; k++) {
        double vk = v[k], xk = x[o + k], bk = b[o + k];
        if (r) r[o + k] = -vk;
        z->bx += bk * xk;
        z->rx += vk * xk;
        z->rr += vk * vk;
        z->bb += bk * bk;
        z->xx += xk * xk;
        if (fabs(vk) > z->viol) z->viol = fabs(vk);
    }
}

/* A chunk's residual sums into the sweep's (par.h). */
static inline void gx_resid_add(gx_resid *z, const gx_resid *c)
{
    z->bx += c->bx;
    z->rx += c->rx;
    z->rr += c->rr;
    z->bb += c->bb;
    z->xx += c->xx;
    if (c->viol > z->viol) z->viol = c->viol;
}

/* The carrier's acceleration: a0 + 𝓜_0⁻¹ f0. */
static inline void gx_carrier_acc(const struct gx_system *sys, const double *f0, double *q0)
{
    double t[3];
    v3_scale(q0, sys->inv_m0, f0);
    v3_add(q0, q0, sys->a0);
    m3_mul_v(t, sys->invI0, f0 + 3);
    v3_add(q0 + 3, t, sys->a0 + 3);
}

/* The column sums of |h| over n rows e into s: a translation row's h is
   −(e, r0×e), a rotation row's −(0, e) (the bound of ‖A‖₁, factor.c). */
static inline void gx_row_abs_sums(const double *r0, const double *e, int n, int translation, double *s)
{
    for (int k = 0; k < n; k++) {
        const double *ek = e + 3 * k;
        if (translation) {
            double t[3];
            v3_cross(t, r0, ek);
            for (int c = 0; c < 3; c++) { s[c] += fabs(ek[c]); s[3 + c] += fabs(t[c]); }
        } else {
            for (int c = 0; c < 3; c++) s[3 + c] += fabs(ek[c]);
        }
    }
}

/* trace Ω = 3/m + (1 + |ρ|²) trace I⁻¹ − ρᵀI⁻¹ρ, Ω the load's inverse mass seen
   at its pole: a bound of ‖Ω‖₂. */
static inline double gx_pole_trace(const gx_load *ld)
{
    double u[3];
    const double *iI = ld->invI;
    m3_mul_v(u, iI, ld->rho);
    double tr = iI[0] + iI[4] + iI[8];
    return 3.0 * ld->inv_m + (1.0 + v3_dot(ld->rho, ld->rho)) * tr - v3_dot(ld->rho, u);
}

/* 𝓜_p: the load's spatial inertia about its pole, wrench = 𝓜_p (pole acceleration, ω̇):
   [[m E, B], [Bᵀ, C]], B = m[ρ×], C = I + m(|ρ|²E − ρρᵀ), ρ the pole from the
   centre of mass. Its two blocks (factor.c lays 𝓜_p out from them): */
static inline void gx_pole_blocks(const gx_load *ld, double (*B)[3], double (*C)[3])
{
    const double m = ld->m, *r = ld->rho;
    double rr = v3_dot(r, r);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) C[i][j] = ld->I[3 * i + j] + m * ((i == j ? rr : 0.0) - r[i] * r[j]);
    B[0][0] = 0;          B[0][1] = -m * r[2];  B[0][2] = m * r[1];
    B[1][0] = m * r[2];   B[1][1] = 0;          B[1][2] = -m * r[0];
    B[2][0] = -m * r[1];  B[2][1] = m * r[0];   B[2][2] = 0;
}

#endif
