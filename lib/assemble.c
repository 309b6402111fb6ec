/* Stage 2: assemble. The rows of J (physics.md §2) for one configuration,
   and the products the solvers need — J q̈ + c, Jᵀλ applied to the bodies,
   and the dense A = J M⁻¹ Jᵀ — without ever storing J itself: a row is its
   direction e, and the rest follows from the joint's geometry. */
#include "internal.h"
#include "pole.h"

#include <string.h>

/* Three rows that are exactly the carrier's axes (identity bases are set so). */
int gx_is_axes(const double (*e)[3])
{
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            if (e[a][b] != (a == b ? 1.0 : 0.0)) return 0;
    return 1;
}

/* Where each chunk of loads (par.h) starts among the rows and the held
   joints, so that the sweeps can lay out and report the chunks in any order:
   from bytes alone (rows_of), 5 MB at 10⁶ loads. The entry past the last
   chunk bounds its rows (gx_layout_load); the totals are the sweeps' own.
   On one thread the chunks are laid out in order, each from where the one
   before ended (factor_chunk, gx_layout_rows): nothing to count (23
   instructions a load, 1 % of a solve). */
static void chunk_starts(gx_layout *L, const struct gx_system *sys)
{
    size_t n = sys->n, nc = gx_chunks(n), rows = 0, held = 0;
    L->chunk_row[0] = L->chunk_held[0] = 0;
    L->in_order = nc == 1 || L->par->threads <= 1;
    if (L->in_order) {
        L->chunk_row[1] = L->chunk_held[1] = SIZE_MAX;
        return;
    }
    const unsigned char *ro = sys->rows_of;
    for (size_t c = 0; c < nc; c++) {
        L->chunk_row[c] = rows;
        L->chunk_held[c] = held;
        unsigned r = 0, h = 0;
        size_t i0, i1;
        gx_chunk_bounds(n, c, &i0, &i1);
        for (size_t i = i0; i < i1; i++) {
            unsigned k = ro[i], hi = L->held[i];
            h += hi;
            r += hi * (k & 7u) + L->stick_v[i] * (k >> 3 & 3u) + L->stick_w[i] * (k >> 5);
        }
        rows += r;
        held += h;
    }
    L->chunk_row[nc] = rows;
    L->chunk_held[nc] = held;
}

/* Which joints are held and which friction channels stick: a layout's marks. */
void gx_layout_marks(gx_layout *L, const struct gx_system *sys, const unsigned char *held,
                     const unsigned char *stick_v, const unsigned char *stick_w)
{
    size_t n = sys->n;
    if (held) memcpy(L->held, held, n);
    else memset(L->held, 1, n);
    if (stick_v) for (size_t i = 0; i < n; i++) L->stick_v[i] = L->held[i] && stick_v[i];
    else memset(L->stick_v, 0, n);
    if (stick_w) for (size_t i = 0; i < n; i++) L->stick_w[i] = L->held[i] && stick_w[i];
    else memset(L->stick_w, 0, n);
    L->n_loads = n;
    chunk_starts(L, sys);
}

/* gx_layout_load's other cases (internal.h): a joint let go, dual rows, or
   the free directions of stuck friction as rows; these write only the load's
   own rows, so they need no bound. */
size_t gx_layout_load_rest(gx_layout *L, const struct gx_system *sys, size_t i, size_t r)
{
    const gx_load *ld = &sys->loads[i];
    L->off[i] = r;
    if (!L->held[i]) { L->ntr[i] = L->nro[i] = L->ax[i] = 0; return r; }
    int nt = 0, nr = 0;
    if (ld->dual) {
        int a = 0, c = 0;
        double Dv[9], Dw[9];
        gx_dual_basis(ld->Bv, ld->nv, Dv);
        gx_dual_basis(ld->Bw, ld->nw, Dw);
        for (int k = 0; k < ld->nv; k++) v3_set(L->ed[r + a++], Dv + 3 * k);
        for (int k = 0; L->stick_v[i] && k < ld->nfv; k++) v3_set(L->ed[r + a++], ld->Fv + 3 * k);
        for (int k = 0; k < ld->nw; k++) v3_set(L->ed[r + a + c++], Dw + 3 * k);
        for (int k = 0; L->stick_w[i] && k < ld->nfw; k++) v3_set(L->ed[r + a + c++], ld->Fw + 3 * k);
    }
    for (int k = 0; k < ld->nv; k++) v3_set(L->e[r + nt++], ld->Bv + 3 * k);
    for (int k = 0; L->stick_v[i] && k < ld->nfv; k++) v3_set(L->e[r + nt++], ld->Fv + 3 * k);
    for (int k = 0; k < ld->nw; k++) v3_set(L->e[r + nt + nr++], ld->Bw + 3 * k);
    for (int k = 0; L->stick_w[i] && k < ld->nfw; k++) v3_set(L->e[r + nt + nr++], ld->Fw + 3 * k);
    L->ntr[i] = (unsigned char)nt;
    L->nro[i] = (unsigned char)nr;
    /* a group of held rows alone has the load's own mark (model.c) */
    int av = nt == 3 && (L->stick_v[i] ? gx_is_axes((const double (*)[3])(L->e + r)) : (ld->axes & GX_AX_V));
    int aw = nr == 3 && (L->stick_w[i] ? gx_is_axes((const double (*)[3])(L->e + r + nt)) : (ld->axes & GX_AX_W));
    L->ax[i] = (unsigned char)((av ? GX_AX_V : 0) | (aw ? GX_AX_W : 0));
    return r + (size_t)(nt + nr);
}

/* Every load's rows by the marks (the dense solver forms A from them first). */
size_t gx_layout_rows(gx_layout *L, const struct gx_system *sys)
{
    size_t r = 0, held = 0, n = sys->n;
    for (size_t c = 0; c < gx_chunks(n); c++) {
        L->chunk_row[c] = r;
        L->chunk_held[c] = held;
        size_t i0, i1;
        gx_chunk_bounds(n, c, &i0, &i1);
        for (size_t i = i0; i < i1; i++) {
            r = gx_layout_load(L, sys, i, r, SIZE_MAX);
            held += L->held[i];
        }
    }
    return L->n_rows = r;
}

/* Force R (translation rows) and couple M (rotation rows) that the rows of
   load i carry for multipliers x; Hv, Hw the parts on stuck friction rows. */
void gx_reaction_split(const struct gx_system *sys, const gx_layout *L, size_t i, const double *x, double *R,
                       double *M, double *Hv, double *Hw)
{
    const gx_load *ld = &sys->loads[i];
    size_t r = L->off[i];
    v3_zero(R); v3_zero(M);
    if (Hv) v3_zero(Hv);
    if (Hw) v3_zero(Hw);
    for (int k = 0; k < L->ntr[i]; k++, r++) {
        double *dst = (k < ld->nv) ? R : Hv;
        if (dst) v3_axpy(dst, x[r], L->e[r]);
    }
    for (int k = 0; k < L->nro[i]; k++, r++) {
        double *dst = (k < ld->nw) ? M : Hw;
        if (dst) v3_axpy(dst, x[r], L->e[r]);
    }
}

/* q̈ = a + 𝓜⁻¹ (Jᵀx + friction), and every joint's R, M (xs): each pole
   wrench (rows and friction) acts on the load at its pole and, opposite, on
   the carrier at its pole. */
void gx_apply(const struct gx_system *sys, const gx_layout *L, const double *x, const double *Pf, const double *Qf,
              double *q, double *xs)
{
    double f0[6];
    gx_psum fs;
    gx_ps_init(&fs, 6);
    for (size_t i = 0; i < sys->n; i++) {
        double W[6];
        gx_wrench(sys, L, i, x, W, xs + 6 * i);
        if (Pf) { v3_add(W, W, Pf + 3 * i); v3_add(W + 3, W + 3, Qf + 3 * i); }
        gx_push(&sys->loads[i], W, q + 6 * (i + 1), fs.cur);
        gx_ps_next(&fs);
    }
    gx_ps_total(&fs, f0);
    gx_carrier_acc(sys, f0, q);
}

/* b = −(J a_f + c), a0 the carrier's free acceleration with friction on it. */
void gx_rhs_rows(const struct gx_system *sys, const gx_layout *L, const double *a0, const double *Pf,
                 const double *Qf, double *b)
{
    for (size_t i = 0; i < sys->n; i++) {
        int n = lay_rows(L, i);
        if (!n) continue;
        double xi[6], *bi = b + L->off[i];
        gx_xi(&sys->loads[i], a0, Pf ? Pf + 3 * i : NULL, Qf ? Qf + 3 * i : NULL, xi);
        gx_rows_dot((const double (*)[3])L->e[L->off[i]], L->ntr[i], n, L->ax[i], xi, bi);
        for (int k = 0; k < n; k++) bi[k] = -bi[k];
    }
}

/* r = b − Ax = −(J q̈ + c) at q̈ from x, and the sums the diagnostics and the
   refinement test need, in one sweep. */
typedef struct resid_job {
    const struct gx_system *sys;
    const gx_layout *L;
    const double *q, *x, *b;
    double *r;
} resid_job;

GX_SWEEP static void resid_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    /* the job's fields as locals: the stores to r could alias them */
    const resid_job *j = ctx;
    const struct gx_system *sys = j->sys;
    const gx_layout *L = j->L;
    const double *q = j->q, *x = j->x, *b = j->b;
    double *r = j->r;
    gx_resid z = {0, 0, 0, 0, 0, 0};
    for (size_t i = i0; i < i1; i++) {
        gx_prefetch_load_rows(sys, L, i, GX_LOAD_LINE(cw));
        int n = lay_rows(L, i);
        if (n) gx_resid_load(sys, L, i, n, q, x, b, r, &z);
    }
    *(gx_resid *)gx_part(L->par, c) = z;
}

void gx_residual(const struct gx_system *sys, const gx_layout *L, const double *q, const double *x,
                 const double *b, double *r, gx_resid *st)
{
    resid_job j = {sys, L, q, x, b, r};
    GX_PAR_RUN(L->par, sys->n, resid_chunk, &j);
    gx_resid z = {0, 0, 0, 0, 0, 0};
    for (size_t c = 0; c < gx_chunks(sys->n); c++) gx_resid_add(&z, gx_part(L->par, c));
    *st = z;
}

/* Relative acceleration of joint i seen from the carrier (all six directions):
   lin = V̇_i + ω̇_i×ρ_i − V̇_0 − ω̇_0×r_i0 [+ c_iv],  ang = ω̇_i − ω̇_0 [+ c_iω]. */
void gx_rel_acc(const struct gx_system *sys, size_t i, const double *q, int with_c, double *lin, double *ang)
{
    const gx_load *ld = &sys->loads[i];
    const double *qi = q + 6 * (i + 1);
    double t[3];
    gx_pole_acc(ld, qi, qi + 3, lin);
    v3_sub(lin, lin, q);
    v3_cross(t, q + 3, ld->r0);
    v3_sub(lin, lin, t);
    v3_sub(ang, qi + 3, q + 3);
    if (with_c) { v3_add(lin, lin, ld->cv); v3_add(ang, ang, ld->cw); }
}

/* The 6-wide rows of load i on the load (g) and on the carrier (h):
   translation e: g = (e, ρ×e), h = −(e, r0×e); rotation e: g = (0, e), h = −(0, e). */
void gx_load_rows(const struct gx_system *sys, const gx_layout *L, size_t i, double (*g)[6], double (*h)[6])
{
    const gx_load *ld = &sys->loads[i];
    size_t r = L->off[i];
    int n = lay_rows(L, i);
    for (int k = 0; k < n; k++, r++) {
        const double *e = L->e[r];
        if (k < L->ntr[i]) {
            v3_set(g[k], e);
            v3_cross(g[k] + 3, ld->rho, e);
            v3_scale(h[k], -1.0, e);
            v3_cross(h[k] + 3, e, ld->r0);
        } else {
            v3_zero(g[k]);
            v3_set(g[k] + 3, e);
            v3_zero(h[k]);
            v3_scale(h[k] + 3, -1.0, e);
        }
    }
}

/* u W v for a body's inverse mass matrix W = diag(E/m, I⁻¹). */
double gx_wdot(double inv_m, const double *invI, const double *u, const double *v)
{
    double t[3];
    m3_mul_v(t, invI, v + 3);
    return inv_m * v3_dot(u, v) + v3_dot(u + 3, t);
}

/* A = J M⁻¹ Jᵀ, n_rows × n_rows row-major: the per-load blocks G_i W_i G_iᵀ
   plus the carrier's coupling H W_0 Hᵀ of every pair of rows. hbuf holds
   12 n_rows doubles (H and W_0 Hᵀ). */
void gx_form_dense(const struct gx_system *sys, const gx_layout *L, double *A, double *hbuf)
{
    size_t n = L->n_rows;
    memset(A, 0, n * n * sizeof *A);
    double g[6][6], h[6][6];
    double (*H)[6] = (double (*)[6])hbuf, (*WH)[6] = (double (*)[6])(hbuf + 6 * n);
    for (size_t i = 0; i < sys->n; i++) {
        int ni = lay_rows(L, i);
        if (!ni) continue;
        size_t o = L->off[i];
        gx_load_rows(sys, L, i, g, h);
        for (int a = 0; a < ni; a++) {
            memcpy(H[o + a], h[a], sizeof h[a]);
            v3_scale(WH[o + a], sys->inv_m0, h[a]);
            m3_mul_v(WH[o + a] + 3, sys->invI0, h[a] + 3);
            for (int b = 0; b <= a; b++) {
                double v = gx_wdot(sys->loads[i].inv_m, sys->loads[i].invI, g[a], g[b]);
                A[(o + a) * n + o + b] = A[(o + b) * n + o + a] = v;
            }
        }
    }
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b <= a; b++) {
            double v = 0;
            for (int k = 0; k < 6; k++) v += H[b][k] * WH[a][k];
            A[a * n + b] += v;
            if (a != b) A[b * n + a] += v;
        }
}
