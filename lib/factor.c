/* Stage 3: factor A once per set of held rows, then solve by substitution.
 *
 * structured (physics.md §3): A = D + H 𝓜_0⁻¹ Hᵀ, D block diagonal with one
 *   block D_i = G_i 𝓜_i⁻¹ G_iᵀ (≤ 6×6) per load. By Woodbury,
 *     A⁻¹ = D⁻¹ − D⁻¹ H K⁻¹ Hᵀ D⁻¹,   K = 𝓜_0 + Σ H_iᵀ D_i⁻¹ H_i,
 *   K being the carrier's 6×6 effective inertia (the loads seen through their
 *   joints). Factors: Cholesky of every D_i and of K; a solve is O(L):
 *     y = D⁻¹b,  z = K⁻¹ Hᵀy (= q̈_0 − a_0),  x = y − D⁻¹ H z.
 *   The blocks are at most 6×6, where a LAPACK call costs more than the
 *   arithmetic, so these small Cholesky kernels are written out here.
 * dense: A formed, LAPACK dpotrf/dpotrs, dpocon for the estimate.
 */
#include "internal.h"
#include "vec3.h"

#include <float.h>

/* Hager sharpens the bound where it nears the warnings (report.c: 4.5e8, 1e12) */
#define COND_SHARPEN 1e8
#include <stdio.h>
#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

/* In-place lower Cholesky of an n×n block with leading dimension ld; the
   diagonal keeps the reciprocal pivots 1/l_jj, so substitutions multiply.
   Returns the row of the first bad pivot + 1, or 0; *minp gets the smallest pivot. */
static int chol_small(double *a, int n, int ld, double *minp)
{
    for (int j = 0; j < n; j++) {
        double *aj = a + j * ld;
        double d = aj[j];
        for (int k = 0; k < j; k++) d -= aj[k] * aj[k];
        if (!(d > 0.0) || !isfinite(d)) return j + 1;
        d = sqrt(d);
        if (d < *minp) *minp = d;
        double r = 1.0 / d;
        aj[j] = r;
        for (int i = j + 1; i < n; i++) {
            double *ai = a + i * ld;
            double s = ai[j];
            for (int k = 0; k < j; k++) s -= ai[k] * aj[k];
            ai[j] = s * r;
        }
    }
    return 0;
}

/* x ← L⁻¹ x, then x ← L⁻ᵀ x (diagonal holds 1/l_jj) */
static inline void fwd_small(const double *l, int n, int ld, double *x)
{
    for (int i = 0; i < n; i++) {
        const double *li = l + i * ld;
        double s = x[i];
        for (int k = 0; k < i; k++) s -= li[k] * x[k];
        x[i] = s * li[i];
    }
}
static inline void bwd_small(const double *l, int n, int ld, double *x)
{
    for (int i = n - 1; i >= 0; i--) {
        double s = x[i];
        for (int k = i + 1; k < n; k++) s -= l[k * ld + i] * x[k];
        x[i] = s * l[i * ld + i];
    }
}

/* Z ← L⁻¹ Z for an n×6 block Z, row by row. */
static inline void fwd_rows6(const double *l, int n, double (*z)[6])
{
    for (int i = 0; i < n; i++) {
        const double *li = l + 6 * i;
        for (int k = 0; k < i; k++) {
            double c = li[k];
            for (int m = 0; m < 6; m++) z[i][m] -= c * z[k][m];
        }
        for (int m = 0; m < 6; m++) z[i][m] *= li[i];
    }
}

/* trace(D⁻¹) = ‖L⁻¹‖_F² from the Cholesky factor: it bounds ‖D⁻¹‖₂. */
static double inv_trace(const double *l, int n)
{
    /* column c of L⁻¹ starts at row c: substitute only below it */
    double t = 0;
    for (int c = 0; c < n; c++) {
        double z[6];
        z[c] = l[6 * c + c];
        t += z[c] * z[c];
        for (int i = c + 1; i < n; i++) {
            const double *li = l + 6 * i;
            double s = 0;
            for (int k = c; k < i; k++) s -= li[k] * z[k];
            z[i] = s * li[i];
            t += z[i] * z[i];
        }
    }
    return t;
}

static int grow(double **p, size_t *cap, size_t need)
{
    if (*cap >= need) return 0;
    double *q = realloc(*p, need * sizeof *q);
    if (!q) return -1;
    *p = q;
    *cap = need;
    return 0;
}

static int factor_structured(gx_factor *F, const struct gx_system *sys, const gx_layout *L, gx_error *err)
{
    if (grow(&F->Ld, &F->cap_Ld, 36 * (sys->n ? sys->n : 1))) {
        gx_fail(err, GX_INTERNAL, "", "out of memory");
        return -1;
    }
    /* ‖A‖₁ ≤ max_j Σ_k |D_jk| + s·m: row j of H𝓜₀⁻¹Hᵀ sums to at most s·|𝓜₀⁻¹h_j|,
       s = Σ_k |h_k| and m the elementwise max of |𝓜₀⁻¹h_j|, both from this one pass */
    double s[6] = {0, 0, 0, 0, 0, 0}, mw[6] = {0, 0, 0, 0, 0, 0};
    memset(F->K, 0, sizeof F->K);
    for (int k = 0; k < 3; k++) F->K[7 * k] = sys->m0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) F->K[6 * (3 + a) + 3 + b] = sys->I0[3 * a + b];
    double anorm = 0.0, minp = INFINITY, dinv = 0.0;
    double g[6][6], h[6][6], z[6][6];
    for (size_t i = 0; i < sys->n; i++) {
        int n = lay_rows(L, i);
        if (!n) continue;
        const gx_load *ld = &sys->loads[i];
        double *D = F->Ld + 36 * i;
        gx_load_rows(sys, L, i, g, h);
        /* D = G 𝓜_i⁻¹ Gᵀ: the angular parts p_a of the rows times I⁻¹ once per row,
           the linear parts (translation rows only) scaled by 1/m */
        double ip[6][3];
        int nt = L->ntr[i];
        for (int a = 0; a < n; a++) m3_mul_v(ip[a], ld->invI, g[a] + 3);
        for (int a = 0; a < n; a++)
            for (int b = 0; b <= a; b++) {
                double v = v3_dot(g[a] + 3, ip[b]);
                if (a < nt) v += ld->inv_m * v3_dot(g[a], g[b]);
                D[6 * a + b] = D[6 * b + a] = v;
            }
        for (int a = 0; a < n; a++) {
            double row = 0.0, wh[6];
            for (int b = 0; b < n; b++) row += fabs(D[6 * a + b]);
            if (row > anorm) anorm = row;
            v3_scale(wh, sys->inv_m0, h[a]);
            m3_mul_v(wh + 3, sys->invI0, h[a] + 3);
            for (int k = 0; k < 6; k++) {
                s[k] += fabs(h[a][k]);
                if (fabs(wh[k]) > mw[k]) mw[k] = fabs(wh[k]);
            }
        }
        int bad = chol_small(D, n, 6, &minp);
        if (!bad) {
            double tr = inv_trace(D, n);
            if (tr > dinv) dinv = tr;
        }
        if (bad) {
            char p[64];
            snprintf(p, sizeof p, "/loads/%zu/joint", i);
            gx_fail(err, GX_ILL_CONDITIONED, p,
                    "the joint block of load %zu cannot be factored in double precision (pivot %d)", i, bad);
            return -1;
        }
        /* K += (L_i⁻¹ H_i)ᵀ (L_i⁻¹ H_i), lower triangle (mirrored once at the end) */
        memcpy(z, h, (size_t)n * sizeof z[0]);
        fwd_rows6(D, n, z);
        for (int a = 0; a < n; a++)
            for (int p = 0; p < 6; p++) {
                double zp = z[a][p];
                for (int q = 0; q <= p; q++) F->K[6 * p + q] += zp * z[a][q];
            }
    }
    for (int p = 0; p < 6; p++)
        for (int q = 0; q < p; q++) F->K[6 * q + p] = F->K[6 * p + q];
    memcpy(F->LK, F->K, sizeof F->K);
    if (chol_small(F->LK, 6, 6, &minp)) {
        gx_fail(err, GX_ILL_CONDITIONED, "", "the carrier's effective inertia cannot be factored in double precision");
        return -1;
    }
    for (int k = 0; k < 6; k++) anorm += s[k] * mw[k];
    F->anorm = anorm;
    F->dinv_bound = dinv;
    F->min_pivot = minp;
    return 0;
}

static void solve_structured(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x)
{
    double t[6] = {0, 0, 0, 0, 0, 0};
    for (size_t i = 0; i < sys->n; i++) {
        int n = lay_rows(L, i);
        if (!n) continue;
        const double *Li = F->Ld + 36 * i;
        double *xi = x + L->off[i];
        fwd_small(Li, n, 6, xi);
        bwd_small(Li, n, 6, xi);
        /* t += H_iᵀ y_i */
        double st[3] = {0, 0, 0}, sr[3] = {0, 0, 0}, c[3];
        size_t r = L->off[i];
        int k = 0;
        for (; k < L->ntr[i]; k++) v3_axpy(st, xi[k], L->e[r + k]);
        for (; k < n; k++) v3_axpy(sr, xi[k], L->e[r + k]);
        v3_sub(t, t, st);
        v3_cross(c, sys->loads[i].r0, st);
        v3_sub(t + 3, t + 3, c);
        v3_sub(t + 3, t + 3, sr);
    }
    fwd_small(F->LK, 6, 6, t);
    bwd_small(F->LK, 6, 6, t);
    for (size_t i = 0; i < sys->n; i++) {
        int n = lay_rows(L, i);
        if (!n) continue;
        const double *Li = F->Ld + 36 * i;
        double *xi = x + L->off[i];
        /* v = H_i z: translation −e·(z_lin + z_ang × r0), rotation −e·z_ang */
        double u[3], v[6];
        v3_cross(u, t + 3, sys->loads[i].r0);
        v3_add(u, u, t);
        size_t r = L->off[i];
        int k = 0;
        for (; k < L->ntr[i]; k++) v[k] = -v3_dot(L->e[r + k], u);
        for (; k < n; k++) v[k] = -v3_dot(L->e[r + k], t + 3);
        fwd_small(Li, n, 6, v);
        bwd_small(Li, n, 6, v);
        for (k = 0; k < n; k++) xi[k] -= v[k];
    }
}

static int factor_dense(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *hbuf, gx_error *err)
{
    size_t n = L->n_rows;
    if (grow(&F->A, &F->cap_A, n > 0 ? n * n : 1)) {
        gx_fail(err, GX_INTERNAL, "", "out of memory");
        return -1;
    }
    gx_form_dense(sys, L, F->A, hbuf);
    if (n == 0) { F->anorm = 0; F->rcond = 1; F->min_pivot = 1; F->cond = 1; return 0; }
    /* A is stored in full and symmetric: its row-major buffer is its column-major one. */
    F->anorm = LAPACKE_dlansy(LAPACK_COL_MAJOR, '1', 'L', (lapack_int)n, F->A, (lapack_int)n);
    lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)n, F->A, (lapack_int)n);
    if (info != 0) {
        gx_fail(err, GX_ILL_CONDITIONED, "",
                "A is not positive definite in double precision (Cholesky pivot %d of %zu): condition estimate > %.3g",
                (int)info, n, 1.0 / DBL_EPSILON);
        return -1;
    }
    double minp = INFINITY;
    for (size_t k = 0; k < n; k++)
        if (F->A[k * n + k] < minp) minp = F->A[k * n + k];
    F->min_pivot = minp;
    double rc = 0;
    info = LAPACKE_dpocon(LAPACK_COL_MAJOR, 'L', (lapack_int)n, F->A, (lapack_int)n, F->anorm, &rc);
    F->rcond = (info == 0) ? rc : 0.0;
    F->cond = rc > 0 ? 1.0 / rc : INFINITY;
    return 0;
}

int gx_factor_build(gx_factor *F, const struct gx_system *sys, const gx_layout *L, gx_solver_kind kind,
                    double *hbuf, gx_error *err)
{
    F->kind = kind;
    F->n = L->n_rows;
    F->cond = 0;
    if (kind == GX_SOLVER_DENSE) return factor_dense(F, sys, L, hbuf, err);
    return factor_structured(F, sys, L, err);
}

void gx_factor_solve(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x)
{
    if (F->n == 0) return;
    if (F->kind == GX_SOLVER_DENSE)
        LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', (lapack_int)F->n, 1, F->A, (lapack_int)F->n, x, (lapack_int)F->n);
    else
        solve_structured(F, sys, L, x);
}

static double norm1(const double *x, size_t n)
{
    double s = 0;
    for (size_t k = 0; k < n; k++) s += fabs(x[k]);
    return s;
}

static size_t argmax_abs(const double *x, size_t n)
{
    size_t j = 0;
    for (size_t k = 1; k < n; k++)
        if (fabs(x[k]) > fabs(x[j])) j = k;
    return j;
}

/* ‖A⁻¹‖₁ by Hager's method (Higham's variant, A symmetric so A⁻ᵀ = A⁻¹):
   a lower bound, almost always exact, at a few O(L) solves. */
static double inv_norm1_hager(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x,
                              double *y)
{
    size_t n = L->n_rows;
    for (size_t k = 0; k < n; k++) x[k] = 1.0 / (double)n;
    gx_factor_solve(F, sys, L, x);
    double est = norm1(x, n);
    size_t j = 0;
    for (int it = 0; it < 4; it++) {
        for (size_t k = 0; k < n; k++) y[k] = x[k] >= 0 ? 1.0 : -1.0;
        gx_factor_solve(F, sys, L, y);
        size_t jn = argmax_abs(y, n);
        if (it > 0 && (jn == j || fabs(y[jn]) <= fabs(y[j]))) break;
        j = jn;
        memset(x, 0, n * sizeof *x);
        x[j] = 1.0;
        gx_factor_solve(F, sys, L, x);
        double e2 = norm1(x, n);
        if (e2 <= est) break;
        est = e2;
    }
    /* Higham's extra test vector guards against the method's rare failures */
    for (size_t k = 0; k < n; k++) y[k] = ((k & 1) ? -1.0 : 1.0) * (1.0 + (double)k / (double)(n > 1 ? n - 1 : 1));
    gx_factor_solve(F, sys, L, y);
    double alt = 2.0 * norm1(y, n) / (3.0 * (double)n);
    return alt > est ? alt : est;
}

double gx_condition_estimate(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *tmp,
                             double *tmp2)
{
    if (L->n_rows == 0) return F->cond = 1.0;
    if (F->kind == GX_SOLVER_DENSE) return F->cond;
    /* A ⪰ D (the carrier's term is positive semidefinite), so ‖A⁻¹‖₂ ≤ max trace(D_i⁻¹):
       with the row-sum bound of ‖A‖ an upper bound of the condition, O(L) and
       nearly free. It overshoots when the carrier is light next to its loads;
       where it is large enough to matter, Hager's estimate (a few solves) sharpens it. */
    F->cond = F->anorm * F->dinv_bound;
    if (F->cond > COND_SHARPEN) {
        double hager = F->anorm * inv_norm1_hager(F, sys, L, tmp, tmp2);
        if (hager < F->cond) F->cond = hager;
    }
    return F->cond;
}

void gx_factor_free(gx_factor *F)
{
    free(F->Ld);
    free(F->A);
    memset(F, 0, sizeof *F);
}
