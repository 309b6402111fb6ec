/* Stage 3: factor A once per set of held rows, then solve by substitution.
 *
 * structured (physics.md §3): A = D + H 𝓜_0⁻¹ Hᵀ, D block diagonal with one
 *   block D_i = S_i Ω_i S_iᵀ (≤ 6×6) per load, Ω_i the load's inverse mass
 *   seen at its pole and S_i the joint's held directions. By Woodbury,
 *     A⁻¹ = D⁻¹ − D⁻¹ H K⁻¹ Hᵀ D⁻¹,   K = 𝓜_0 + Σ Ψ_iᵀ P_i Ψ_i,
 *   with P_i = S_iᵀ D_i⁻¹ S_i. P_i is never found by inverting D_i: for the
 *   spatial inertia 𝓜_p of the load at its pole and the joint's free
 *   directions F_i (the complement of S_i),
 *     S_iᵀ (S_i 𝓜_p⁻¹ S_iᵀ)⁻¹ S_i = 𝓜_p − 𝓜_p F_iᵀ (F_i 𝓜_p F_iᵀ)⁻¹ F_i 𝓜_p,
 *   the load's inertia as the carrier feels it through the joint (the
 *   articulated inertia of Featherstone's method): nothing to factor for a
 *   fixed joint, a 1×1 for a hinge, at most 3×3. K is the carrier's 6×6
 *   effective inertia. A solve of A x = b is two O(L) passes:
 *     t = −Σ Ψ_iᵀ P_i β_i  (β_i = S_iᵀ b_i),  K u = t,  x_i = S_i P_i (β_i + Ψ_i u),
 *   u being q̈_0 minus the carrier's free acceleration.
 *   These blocks are at most 6×6, where a LAPACK call costs more than the
 *   arithmetic, so the small kernels are written out here.
 * dense: A formed, LAPACK dpotrf/dpotrs, dpocon for the estimate.
 */
#include "internal.h"
#include "pole.h"

#include <float.h>
#include <stdatomic.h>
#include <stdio.h>
#include <lapacke.h>
#undef I   /* complex.h's, through lapacke.h: gx_load has a field I */
#include <stdlib.h>
#include <string.h>

/* G = L D Lᵀ of the n×n block a (n ≤ 6, leading dimension ld, lower
   triangle read), in place: unit L below the diagonal, 1/d_j on it, so
   substitutions multiply. The pivots are a chain, each waiting on the one
   before, and each link here is a division alone, where Cholesky's would
   add a square root. Returns the row of the first bad pivot + 1, or 0. */
static inline int ldl_small(double *a, int n, int ld)
{
    double t[6][6];   /* t[i][l] = L_il d_l, before the division */
#pragma GCC unroll 6
    for (int j = 0; j < n; j++) {
        double *aj = a + j * ld;
#pragma GCC unroll 6
        for (int l = 0; l < j; l++) {
            double s = aj[l];
#pragma GCC unroll 6
            for (int m = 0; m < l; m++) s -= t[j][m] * a[l * ld + m];
            t[j][l] = s;
            aj[l] = s * a[l * ld + l];
        }
        double d = aj[j];
#pragma GCC unroll 6
        for (int l = 0; l < j; l++) d -= t[j][l] * aj[l];
        if (!(d > 0.0) || !isfinite(d)) return j + 1;
        aj[j] = 1.0 / d;
    }
    return 0;
}


/* Symmetric 6×6 blocks (𝓜_p, P_i, K's sums) are kept as their lower
   triangle, row by row: element (a, c), c ≤ a, at a(a+1)/2 + c, and read
   as symmetric (sym_at): 21 numbers a load rather than 36. The downdates
   (y_j z_jᵀ, z_j = y_j/d_j) form the lower triangle's elements alone, so a
   block is symmetric as it is kept, whatever the rounding of its mirror. */
#define TRI(a, c) ((a) * ((a) + 1) / 2 + (c))
#define NTRI 21

static inline double sym_at(const double *p, int a, int c)
{
    return a >= c ? p[TRI(a, c)] : p[TRI(c, a)];
}

/* out = M v, row by row in the order of a full row times v */
static inline void smv6(const double *p, const double *v, double *out)
{
#pragma GCC unroll 6
    for (int i = 0; i < 6; i++)
        out[i] = sym_at(p, i, 0) * v[0] + sym_at(p, i, 1) * v[1] + sym_at(p, i, 2) * v[2] +
                 sym_at(p, i, 3) * v[3] + sym_at(p, i, 4) * v[4] + sym_at(p, i, 5) * v[5];
}

static inline const double *P_of(const gx_factor *F, size_t i)
{
    return F->P + NTRI * i;
}

/* out = P_i v; a ball joint's P_i has its translation block only */
static inline void pmv(const gx_factor *F, size_t i, const double *v, double *out)
{
    const double *P = P_of(F, i);
    if (F->ball[i]) {
#pragma GCC unroll 3
        for (int a = 0; a < 3; a++) out[a] = sym_at(P, a, 0) * v[0] + sym_at(P, a, 1) * v[1] + sym_at(P, a, 2) * v[2];
        out[3] = out[4] = out[5] = 0.0;
    } else {
        smv6(P, v, out);
    }
}

/* 𝓜_p at the load's pole, [[m E, B], [Bᵀ, C]] (gx_pole_blocks), packed */
static inline void pole_inertia(const gx_load *ld, double *p)
{
    double B[3][3], C[3][3];
    gx_pole_blocks(ld, B, C);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j <= i; j++) {
            p[TRI(i, j)] = i == j ? ld->m : 0.0;
            p[TRI(3 + i, 3 + j)] = C[i][j];
        }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) p[TRI(3 + a, b)] = B[b][a];
}

/* P = 𝓜_p − Σ_j y_j z_jᵀ (z_j = y_j / d_j; the lower triangle), with the
   rank known (the loops then unroll). A macro: the factor's lanes run the
   same sums on vectors of loads (lanes_articulate). */
#define DOWNDATE(M, Y, Z, k)                                                                       \
    do {                                                                                           \
        switch (k) {                                                                               \
        case 1:                                                                                    \
            for (int a_ = 0; a_ < 6; a_++)                                                         \
                for (int b_ = 0; b_ <= a_; b_++) (M)[TRI(a_, b_)] -= (Y)[0][a_] * (Z)[0][b_];      \
            break;                                                                                 \
        case 2:                                                                                    \
            for (int a_ = 0; a_ < 6; a_++)                                                         \
                for (int b_ = 0; b_ <= a_; b_++)                                                   \
                    (M)[TRI(a_, b_)] -= (Y)[0][a_] * (Z)[0][b_] + (Y)[1][a_] * (Z)[1][b_];         \
            break;                                                                                 \
        case 3:                                                                                    \
            for (int a_ = 0; a_ < 6; a_++)                                                         \
                for (int b_ = 0; b_ <= a_; b_++)                                                   \
                    (M)[TRI(a_, b_)] -= (Y)[0][a_] * (Z)[0][b_] + (Y)[1][a_] * (Z)[1][b_] +        \
                                        (Y)[2][a_] * (Z)[2][b_];                                   \
            break;                                                                                 \
        default:                                                                                   \
            for (int j_ = 0; j_ < (k); j_++)                                                       \
                for (int a_ = 0; a_ < 6; a_++)                                                     \
                    for (int b_ = 0; b_ <= a_; b_++) (M)[TRI(a_, b_)] -= (Y)[j_][a_] * (Z)[j_][b_]; \
        }                                                                                          \
    } while (0)

static inline void downdate(double *M, const double (*Y)[6], const double (*Z)[6], int k)
{
    DOWNDATE(M, Y, Z, k);
}

/* All three rotations free (a ball joint): F = [0 E], so with 𝓜_p = [[mE, B], [Bᵀ, C]]
   P = [[mE − B C⁻¹ Bᵀ, 0], [0, 0]], the rotation block exactly zero. Only the
   translation block is formed (pmv and add_shifted_ball read no more of a
   ball's P), from 𝓜_p's blocks rather than 𝓜_p itself. */
static int articulate_ball(const gx_load *ld, double *P)
{
    double W[3][3], Z[3][3], C[3][3];   /* W: B's rows, then L⁻¹ applied to each; Z = W D⁻¹ */
    gx_pole_blocks(ld, W, C);
    int bad = ldl_small(&C[0][0], 3, 3);
    if (bad) return bad;
    for (int a = 0; a < 3; a++) {
        W[a][1] -= C[1][0] * W[a][0];
        W[a][2] -= C[2][0] * W[a][0] + C[2][1] * W[a][1];
        for (int j = 0; j < 3; j++) Z[a][j] = W[a][j] * C[j][j];
    }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b <= a; b++) P[TRI(a, b)] = (a == b ? ld->m : 0.0) - v3_dot(W[a], Z[b]);
    return 0;
}

/* 𝓜_p → P = 𝓜_p − U G⁻¹ Uᵀ = 𝓜_p − Σ_j y_j y_jᵀ / d_j, U = 𝓜_p Fᵀ, G = F 𝓜_p Fᵀ
   = L D Lᵀ over the free directions (the sliding ones unless they stick, the
   turning ones likewise), the y_j the rows of Y (those of (U L⁻ᵀ)ᵀ; not for
   a ball joint), 1/d_j into dinv. Returns the free direction of the first
   bad pivot + 1, or 0. */
static int articulate(const gx_load *ld, int nt, int nr, double *M, double (*Y)[6], double *dinv)
{
    int k = nt + nr;
    if (!k) return 0;
    double U[6][6], G[6][6];
    const double *d[6];
    for (int j = 0; j < nt; j++) {
        d[j] = ld->Fv + 3 * j;
        for (int c = 0; c < 6; c++)
            U[j][c] = sym_at(M, c, 0) * d[j][0] + sym_at(M, c, 1) * d[j][1] + sym_at(M, c, 2) * d[j][2];
    }
    for (int j = nt; j < k; j++) {
        d[j] = ld->Fw + 3 * (j - nt);
        for (int c = 0; c < 6; c++)
            U[j][c] = sym_at(M, c, 3) * d[j][0] + sym_at(M, c, 4) * d[j][1] + sym_at(M, c, 5) * d[j][2];
    }
    for (int a = 0; a < k; a++)
        for (int b = 0; b <= a; b++) G[a][b] = v3_dot(d[a], U[b] + (a < nt ? 0 : 3));
    int bad = ldl_small(&G[0][0], k, 6);
    if (bad) return bad;
    /* Y = U L⁻ᵀ column by column (row j of Y here), Z = Y D⁻¹ */
    double Z[6][6];
    for (int j = 0; j < k; j++) {
        dinv[j] = G[j][j];
        for (int c = 0; c < 6; c++) {
            double s = U[j][c];
            for (int l = 0; l < j; l++) s -= G[j][l] * Y[l][c];
            Y[j][c] = s;
            Z[j][c] = s * dinv[j];
        }
    }
    downdate(M, (const double (*)[6])Y, (const double (*)[6])Z, k);
    return 0;
}

/* K = 𝓜₀ + Σ Ψ_iᵀ P_i Ψ_i, and with P_i = 𝓜_p − Σ_j y_j y_jᵀ/d_j each term is
   Ψᵀ𝓜_pΨ, the load as if fixed to the carrier (its inertia about the
   carrier's centre of mass), less the rank-k Σ_j (Ψᵀy_j)(Ψᵀy_j)ᵀ/d_j: ten
   numbers and k outer products rather than two 6×6 products per load.
   The rigid part, with ρ' = ρ − r0 the carrier's centre of mass from the
   load's: m, m ρ', I + m(|ρ'|²E − ρ'ρ'ᵀ). */
static inline void add_rigid(double *c, const gx_load *ld)
{
    double p[3], m = ld->m;
    const double *In = ld->I;
    v3_sub(p, ld->rho, ld->r0);
    double pp = v3_dot(p, p);
    c[0] += m;
    c[1] += m * p[0];
    c[2] += m * p[1];
    c[3] += m * p[2];
    c[4] += In[0] + m * (pp - p[0] * p[0]);
    c[5] += In[1] - m * p[0] * p[1];
    c[6] += In[2] - m * p[0] * p[2];
    c[7] += In[4] + m * (pp - p[1] * p[1]);
    c[8] += In[5] - m * p[1] * p[2];
    c[9] += In[8] + m * (pp - p[2] * p[2]);
}

/* The rigid sums into K as pole_inertia lays an inertia out:
   [[m E, [mρ'×]], [−[mρ'×], J]]. */
static void rigid_into(double *K, const double *c)
{
    const double B[3][3] = {{0, -c[3], c[2]}, {c[3], 0, -c[1]}, {-c[2], c[1], 0}};
    const double J[3][3] = {{c[4], c[5], c[6]}, {c[5], c[7], c[8]}, {c[6], c[8], c[9]}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            if (i == j) K[7 * i] += c[0];
            K[6 * i + 3 + j] += B[i][j];
            K[6 * (3 + j) + i] += B[i][j];
            K[6 * (3 + i) + 3 + j] += J[i][j];
        }
}

/* K −= g hᵀ for g = Ψᵀy = (y_f, y_n + r0 × y_f) of each row y of Y, h = g / d.
   The sums into K are kept for its lower triangle only (TRI): the carrier's
   LDLᵀ reads no more. */
static inline void sub_free(double *K, const double (*Y)[6], const double *dinv, int k, const double *r)
{
    for (int j = 0; j < k; j++) {
        double g[6], h[6], t[3];
        v3_cross(t, r, Y[j]);
        v3_set(g, Y[j]);
        v3_add(g + 3, Y[j] + 3, t);
        for (int a = 0; a < 6; a++) h[a] = g[a] * dinv[j];
        for (int a = 0; a < 6; a++)
            for (int c = 0; c <= a; c++) K[TRI(a, c)] -= g[a] * h[c];
    }
}

/* The same for a ball joint's P = [[A, 0], [0, 0]]: Ψᵀ P Ψ = [[A, AY], [YᵀA, YᵀAY]],
   row i of AY being r0 × a_i and column j of Yᵀ(AY) r0 × (column j of AY). */
static inline void add_shifted_ball(double *K, const double *Pp, const double *r)
{
    double Z[3][3], c[3], P[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) P[i][j] = sym_at(Pp, i, j);
    for (int i = 0; i < 3; i++) v3_cross(Z[i], r, P[i]);
    for (int j = 0; j < 3; j++) {
        double col[3] = {Z[0][j], Z[1][j], Z[2][j]};
        v3_cross(c, r, col);
        for (int i = 0; i < 3; i++) {
            if (i >= j) K[TRI(i, j)] += P[i][j];
            K[TRI(3 + j, i)] += Z[i][j];
            if (i >= j) K[TRI(3 + i, 3 + j)] += c[i];
        }
    }
}

/* K from its lower triangle's sums */
static void unpack_tri(const double *t, double *K)
{
    for (int a = 0; a < 6; a++)
        for (int c = 0; c <= a; c++) K[6 * a + c] = K[6 * c + a] = t[TRI(a, c)];
}

/* A bound of ‖D_i‖₁ (D_i = S_i Ω_i S_iᵀ, n rows): √n ‖D_i‖₂ ≤ √n trace Ω_i; and
   the column sums s of |H_i|. Both are the load's own (gx_load: om, hs) but
   for the rows of stuck friction channels. */
static inline double block_norms(const gx_load *ld, const gx_layout *L, size_t i, int n, double *s)
{
    for (int c = 0; c < 6; c++) s[c] += ld->hs[c];
    if (L->stick_v[i]) gx_row_abs_sums(ld->r0, ld->Fv, ld->nfv, 1, s);
    if (L->stick_w[i]) gx_row_abs_sums(ld->r0, ld->Fw, ld->nfw, 0, s);
    return sqrt((double)n) * ld->om;
}

/* *p holds at least need elements of size bytes (cap counts elements) */
static int grow_n(void **p, size_t *cap, size_t need, size_t size)
{
    if (*cap >= need) return 0;
    void *q = realloc(*p, need * size);
    if (!q) return -1;
    *p = q;
    *cap = need;
    gx_advise_huge(q, need * size);
    return 0;
}
#define GROW(ptr, cap, need) grow_n((void **)&(ptr), &(cap), (need), sizeof *(ptr))

/* The right-hand side of load i from ξ_i: its rows b_i = −S_i ξ_i, P_i β_i = −P_i ξ_i,
   and its share −Ψᵀ P_i β_i of t. */
static inline void rhs_load(const gx_factor *F, size_t i, const gx_load *ld, const double (*e)[3], int nt, int n,
                            unsigned ax, const double *xi, double *b, double *pb, double *t)
{
    double c[6], nx[6];
    for (int k = 0; k < 6; k++) nx[k] = -xi[k];   /* once, not on each result */
    gx_rows_dot(e, nt, n, ax, nx, b);
    pmv(F, i, nx, pb);
    gx_psit(ld->r0, pb, c);
    for (int k = 0; k < 6; k++) t[k] -= c[k];
}

/* u ← K⁻¹ u = L⁻ᵀ D⁻¹ L⁻¹ u */
static void carrier_solve(const gx_factor *F, double *u)
{
    const double *l = F->LK;
#pragma GCC unroll 6
    for (int i = 0; i < 6; i++) {
        double s = u[i];
#pragma GCC unroll 6
        for (int k = 0; k < i; k++) s -= l[6 * i + k] * u[k];
        u[i] = s;
    }
    for (int i = 0; i < 6; i++) u[i] *= l[7 * i];
#pragma GCC unroll 6
    for (int i = 5; i >= 0; i--) {
        double s = u[i];
#pragma GCC unroll 6
        for (int k = i + 1; k < 6; k++) s -= l[6 * k + i] * u[k];
        u[i] = s;
    }
}

/* K⁻¹ on m ≤ 4 vectors at once, held side by side (X[i][c] is element i of
   vector c): one substitution is a chain of dependent multiply-adds, and
   running four side by side pays its latency once a group rather than once
   a vector, in instructions that work on pairs (the unit responses are n_f
   such solves). */
static void carrier_solve_group(const gx_factor *F, double *const *v, int m)
{
    const double *l = F->LK;
    double X[6][4];
    for (int i = 0; i < 6; i++)
        for (int c = 0; c < 4; c++) X[i][c] = c < m ? v[c][i] : 0.0;
    /* unrolled whole, so that X stays in registers (GCC leaves these
       triangular loops rolled, X on the stack, each step a store and reload) */
#pragma GCC unroll 6
    for (int i = 0; i < 6; i++) {
#pragma GCC unroll 6
        for (int k = 0; k < i; k++)
            for (int c = 0; c < 4; c++) X[i][c] -= l[6 * i + k] * X[k][c];
    }
#pragma GCC unroll 6
    for (int i = 0; i < 6; i++)
        for (int c = 0; c < 4; c++) X[i][c] *= l[7 * i];
#pragma GCC unroll 6
    for (int i = 5; i >= 0; i--) {
#pragma GCC unroll 6
        for (int k = i + 1; k < 6; k++)
            for (int c = 0; c < 4; c++) X[i][c] -= l[6 * k + i] * X[k][c];
    }
    for (int c = 0; c < m; c++)
        for (int i = 0; i < 6; i++) v[c][i] = X[i][c];
}

/* A load between the two halves of its factor step. */
typedef struct pending {
    size_t i;
    int n, ft, fr, ball;
    double Y[6][6], dinv[6];
} pending;

/* The first half: 𝓜_p articulated into P_i (in F->P) through the joint's free
   directions, Y and D their rank-k factor. */
static int articulate_load(gx_factor *F, const struct gx_system *sys, const gx_layout *L, size_t i, int n,
                           pending *c)
{
    const gx_load *ld = &sys->loads[i];
    /* formed in place: a copy from the stack would read back in 16-byte
       loads what the kernels stored in 8, which the stores cannot forward */
    double *M = F->P + NTRI * i;
    int ft = L->stick_v[i] ? 0 : ld->nfv, fr = L->stick_w[i] ? 0 : ld->nfw;
    int ball = ft == 0 && fr == 3;
    int bad;
    if (ball) {
        bad = articulate_ball(ld, M);
    } else {
        pole_inertia(ld, M);
        bad = articulate(ld, ft, fr, M, c->Y, c->dinv);
    }
    if (bad) return bad;
    c->i = i;
    c->n = n;
    c->ft = ft;
    c->fr = fr;
    c->ball = ball;
    return 0;
}

typedef struct factor_sums {
    double s[6], r0max, anorm, dinv;
    size_t dinv_load;
    gx_psum ks, ts, rs;
} factor_sums;

/* The largest trace of a D_i⁻¹ and the first load (in the loads' order) that
   has it, whatever order the loads are factored in. */
static inline void note_trace(factor_sums *fs, double tr, size_t i)
{
    if (tr > fs->dinv || (tr == fs->dinv && i < fs->dinv_load)) {
        fs->dinv = tr;
        fs->dinv_load = i;
    }
}

/* Load i's share of the bounds of the condition estimate: the column sums s of
   |H| and ‖A‖₁'s bound, in the loads' order (s is summed). */
static inline void load_bounds(const struct gx_system *sys, const gx_layout *L, size_t i, int n, factor_sums *fs)
{
    const gx_load *ld = &sys->loads[i];
    double row = block_norms(ld, L, i, n, fs->s);
    fs->anorm = row > fs->anorm ? row : fs->anorm;
    double rr = v3_dot(ld->r0, ld->r0);
    fs->r0max = rr > fs->r0max ? rr : fs->r0max;
}

/* The second half: load i's share of K, of the right-hand side and (bounds) of the bounds. */
static GX_ALWAYS_INLINE void finish_load(gx_factor *F, const struct gx_system *sys, const gx_layout *L,
                                         const pending *c, double *b, factor_sums *fs, int bounds)
{
    size_t i = c->i;
    int n = c->n, ball = c->ball;
    const gx_load *ld = &sys->loads[i];
    const double *M = P_of(F, i);
    double tr = M[TRI(0, 0)] + M[TRI(1, 1)] + M[TRI(2, 2)];
    if (!ball) tr = tr + M[TRI(3, 3)] + M[TRI(4, 4)] + M[TRI(5, 5)];
    note_trace(fs, tr, i);
    if (bounds) load_bounds(sys, L, i, n, fs);
    F->ball[i] = (unsigned char)ball;
    if (ball) {
        add_shifted_ball(fs->ks.cur, M, ld->r0);
    } else {
        add_rigid(fs->rs.cur, ld);
        sub_free(fs->ks.cur, (const double (*)[6])c->Y, c->dinv, c->ft + c->fr, ld->r0);
        gx_ps_next(&fs->rs);
    }
    if (b) {
        double xi[6];
        const double (*e)[3] = (const double (*)[3])L->e[L->off[i]];
        gx_xi(ld, sys->a0, NULL, NULL, xi);
        rhs_load(F, i, ld, e, L->ntr[i], n, L->ax[i], xi, b + L->off[i], F->pb + 6 * i, fs->ts.cur);
        gx_ps_next(&fs->ts);
    }
    gx_ps_next(&fs->ks);
}

/* Loads factored side by side: GX_LANES loads of one shape (the same free
   directions ft, fr, so the same loops) in the lanes of GCC's vector types,
   each lane doing one load's arithmetic of the kernels above in their order,
   so that P_i, P_iβ_i and b_i come out to the bit the same. Only the sums into
   K, t and the rigid terms are taken in another order: each lane sums its
   loads over GX_PS_BLOCK groups, and each lane's sum joins gx_psum's as a
   block (gx_ps_add_block). The loads' fields are read from their records
   eight doubles at a time and transposed into lanes (an element at a time,
   the gathers cost what the lanes saved). Ball joints (in lanes, 1.05 of
   the time), dual rows and stuck friction channels go by the kernels above,
   as do the loads of a shape too few in a chunk to fill GX_LANE_MIN lanes,
   chunks of fewer than GX_LANES_FROM loads, and every load where the CPU has
   no AVX-512 (lanes_vector). Interleaved against the build before, from
   varied paths: 64 loads 0.974 of the time, 256 0.925, 1,024 0.907, 2,048
   0.914, 8,192 0.898, 16,384 0.940, 65,536 1.01 (from the memory); the
   Soyuz-like solve 1.004, its friction solve 1.000. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(GX_NO_LANES)   /* __builtin_shuffle: GCC's */
#define GX_LANES 8
#define GX_LANE_MIN 4
#define GX_LANES_FROM 16
typedef double lane_v __attribute__((vector_size(8 * GX_LANES)));
typedef long long lane_m __attribute__((vector_size(8 * GX_LANES)));

/* a field's place in a record, in doubles (gx_load is 64-byte aligned) */
#define LOFF(f) (offsetof(gx_load, f) / sizeof(double))
#define REC_DOUBLES (sizeof(gx_load) / sizeof(double))
#define REC_WINDOWS ((REC_DOUBLES + 7) / 8)
_Static_assert(sizeof(gx_load) % 64 == 0, "records read eight doubles at a time stay inside them");
_Static_assert(offsetof(gx_load, m) % sizeof(double) == 0 && offsetof(gx_load, I) % sizeof(double) == 0 &&
                   offsetof(gx_load, Bv) % sizeof(double) == 0 && offsetof(gx_load, Fv) % sizeof(double) == 0,
               "the fields the lanes read are doubles in place");

/* Where the lanes run: on x86-64-v4 (AVX-512), whose 32 vector registers hold
   a lane vector each, unless GAUSSRX_NO_LANES is set (read once). Elsewhere
   they would cost: compiled for AVX2, each vector split in two and spilled,
   256 loads took 1.9 times as long; for the baseline 2.2 times; and the
   lanes' sums formed load by load, to the same bits, 1.09–1.11. So there the
   loads go by the kernels above, in their order, and the last bits of a
   large system's answers differ from an AVX-512 machine's (by rounding: at
   most 1.4e-13 of their vectors on 14 requests of 300–9,000 loads). */
#define LANES_V4 __attribute__((target("arch=x86-64-v4"), flatten, noinline))
static int lanes_vector(void)
{
    static atomic_int cached;   /* 0 unknown, 1 no, 2 yes */
    int c = atomic_load_explicit(&cached, memory_order_relaxed);
    if (!c) {
        const char *off = getenv("GAUSSRX_NO_LANES");
        int v4 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                 __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
        c = v4 && !(off && *off && strcmp(off, "0")) ? 2 : 1;
        atomic_store_explicit(&cached, c, memory_order_relaxed);
    }
    return c == 2;
}

typedef struct lane_group {
    int m;                      /* lanes filled */
    size_t idx[GX_LANES];
} lane_group;

enum { LS_K = 0, LS_R = NTRI, LS_T = NTRI + 10, LS_N = NTRI + 16 };
typedef struct lane_state {
    lane_group g[16];           /* by shape: 4 ft + fr */
    lane_v acc[LS_N];           /* the block's K (lower triangle), rigid sums and t, lane by lane */
    int steps;                  /* groups in the block (acc is cleared at its first) */
    size_t bad_load;            /* the first load whose block failed (SIZE_MAX: none) */
    int bad;
} lane_state;

static inline int lane_shape(const gx_load *ld, const gx_layout *L, size_t i)
{
    if (ld->dual || L->stick_v[i] || L->stick_w[i]) return -1;
    if (ld->nfv == 0 && ld->nfw == 3) return -1;   /* a ball joint: articulate_ball */
    return 4 * ld->nfv + ld->nfw;
}

/* the block's sums, lane by lane, as blocks of the chunk's */
static void lanes_flush(lane_state *ls, factor_sums *fs)
{
    if (!ls->steps) return;
    double t[GX_LANES][LS_N];
    for (int e = 0; e < LS_N; e++)
        for (int l = 0; l < GX_LANES; l++) t[l][e] = ls->acc[e][l];
    for (int l = 0; l < GX_LANES; l++) {
        gx_ps_add_block(&fs->ks, t[l] + LS_K);
        gx_ps_add_block(&fs->rs, t[l] + LS_R);
        gx_ps_add_block(&fs->ts, t[l] + LS_T);
    }
    ls->steps = 0;
}

/* Functions here take and return vectors through pointers: by value, their
   ABI would depend on the vector extensions enabled (GCC warns, -Wpsabi). */

/* 𝓜_p of each lane's load, as pole_inertia and gx_pole_blocks form it */
static GX_ALWAYS_INLINE void lanes_pole_inertia(const lane_v *mp, const lane_v *In, const lane_v *r, lane_v *M)
{
    const lane_v z = {0}, m = *mp;
    lane_v rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j <= i; j++) {
            M[TRI(i, j)] = i == j ? m : z;
            M[TRI(3 + i, 3 + j)] = In[3 * i + j] + m * ((i == j ? rr : z) - r[i] * r[j]);
        }
    lane_v mn = -m;
    lane_v B[3][3] = {{z, mn * r[2], m * r[1]}, {m * r[2], z, mn * r[0]}, {mn * r[1], m * r[0], z}};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) M[TRI(3 + a, b)] = B[b][a];
}

#define LSYM(p, a, c) ((a) >= (c) ? (p)[TRI((a), (c))] : (p)[TRI((c), (a))])

/* articulate's arithmetic (ldl_small's within it) in lanes; *ok is all ones
   in a lane whose pivots all passed */
static GX_ALWAYS_INLINE void lanes_articulate(int ft, int fr, const lane_v (*d)[3], lane_v *M, lane_v (*Y)[6],
                                              lane_v *dinv, lane_m *ok)
{
    int k = ft + fr;
    lane_v U[6][6], G[6][6], t[6][6], Z[6][6];
    for (int j = 0; j < k; j++) {
        int o = j < ft ? 0 : 3;
        for (int c = 0; c < 6; c++)
            U[j][c] = LSYM(M, c, o) * d[j][0] + LSYM(M, c, o + 1) * d[j][1] + LSYM(M, c, o + 2) * d[j][2];
    }
    for (int a = 0; a < k; a++) {
        int o = a < ft ? 0 : 3;
        for (int b = 0; b <= a; b++) G[a][b] = d[a][0] * U[b][o] + d[a][1] * U[b][o + 1] + d[a][2] * U[b][o + 2];
    }
    const lane_v z = {0}, one = z + 1.0, big = z + DBL_MAX;
    lane_m good = ~(lane_m){0};
    for (int j = 0; j < k; j++) {
        for (int l = 0; l < j; l++) {
            lane_v s = G[j][l];
            for (int m = 0; m < l; m++) s -= t[j][m] * G[l][m];
            t[j][l] = s;
            G[j][l] = s * G[l][l];
        }
        lane_v dj = G[j][j];
        for (int l = 0; l < j; l++) dj -= t[j][l] * G[j][l];
        good &= (dj > z) & (dj <= big);   /* ldl_small's d > 0 and finite */
        G[j][j] = one / dj;
    }
    *ok = good;
    for (int j = 0; j < k; j++) {
        dinv[j] = G[j][j];
        for (int c = 0; c < 6; c++) {
            lane_v s = U[j][c];
            for (int l = 0; l < j; l++) s -= G[j][l] * Y[l][c];
            Y[j][c] = s;
            Z[j][c] = s * dinv[j];
        }
    }
    DOWNDATE(M, Y, Z, k);   /* downdate's sums, grouped as it groups them (k = 0: none) */
}

/* eight rows of eight doubles into their eight columns: out[j][l] = r[l][j] */
static GX_ALWAYS_INLINE void lanes_transpose(const lane_v *r, lane_v *out)
{
    const lane_m lo = {0, 8, 2, 10, 4, 12, 6, 14}, hi = {1, 9, 3, 11, 5, 13, 7, 15};
    const lane_m plo = {0, 1, 8, 9, 4, 5, 12, 13}, phi = {2, 3, 10, 11, 6, 7, 14, 15};
    const lane_m qlo = {0, 1, 2, 3, 8, 9, 10, 11}, qhi = {4, 5, 6, 7, 12, 13, 14, 15};
    lane_v t[8], u[8];
    for (int k = 0; k < 8; k += 2) {
        t[k] = __builtin_shuffle(r[k], r[k + 1], lo);
        t[k + 1] = __builtin_shuffle(r[k], r[k + 1], hi);
    }
    for (int k = 0; k < 8; k += 4) {
        u[k] = __builtin_shuffle(t[k], t[k + 2], plo);
        u[k + 2] = __builtin_shuffle(t[k], t[k + 2], phi);
        u[k + 1] = __builtin_shuffle(t[k + 1], t[k + 3], plo);
        u[k + 3] = __builtin_shuffle(t[k + 1], t[k + 3], phi);
    }
    for (int j = 0; j < 4; j++) {
        out[j] = __builtin_shuffle(u[j], u[j + 4], qlo);
        out[j + 4] = __builtin_shuffle(u[j], u[j + 4], qhi);
    }
}

/* a × b in lanes, v3_cross's order */
static inline void lcross(lane_v *o, const lane_v *a, const lane_v *b)
{
    lane_v x = a[1] * b[2] - a[2] * b[1];
    lane_v y = a[2] * b[0] - a[0] * b[2];
    lane_v w = a[0] * b[1] - a[1] * b[0];
    o[0] = x;
    o[1] = y;
    o[2] = w;
}

/* The loads of group g, of shape ft, fr (their rows are their records' Bv
   and Bw, laid out already: not dual, nothing stuck): P_i into F->P, their
   shares of K, of the rigid sums and (b given) of t into ls->acc, their rows
   b_i and P_iβ_i. Lanes past g->m compute lane 0's load again and add
   nothing. Out of line: inlined, it made the chunk function large enough to
   slow the small systems' solves (the Soyuz-like 1.13). */
LANES_V4 static void lanes_factor(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *b, int ft,
                                  int fr, const lane_group *g, lane_state *ls, factor_sums *fs)
{
    int k = ft + fr, nt = 3 - ft, n = nt + 3 - fr;
    const double *rec[GX_LANES];
    lane_v act = {0};
    lane_m axv = {0}, axw = {0};
    for (int l = 0; l < GX_LANES; l++) {
        size_t i = g->idx[l < g->m ? l : 0];
        rec[l] = (const double *)&sys->loads[i];
        act[l] = l < g->m ? 1.0 : 0.0;
        axv[l] = (L->ax[i] & GX_AX_V) ? -1 : 0;
        axw[l] = (L->ax[i] & GX_AX_W) ? -1 : 0;
    }
    /* W[w][j]: double 8w + j of each lane's record, for the windows read */
    lane_v W[REC_WINDOWS][8];
    size_t last = fr ? LOFF(Fw) + 3 * (size_t)fr - 1 : ft ? LOFF(Fv) + 3 * (size_t)ft - 1 : LOFF(I) + 8;
    size_t rows_from = LOFF(Bv) / 8, rows_to = (LOFF(Bw) + 8) / 8;
    for (size_t w = 0; w < REC_WINDOWS; w++) {
        if (w > last / 8 && (!b || w < rows_from || w > rows_to)) continue;
        lane_v r[8];
        for (int l = 0; l < GX_LANES; l++) memcpy(&r[l], rec[l] + 8 * w, sizeof r[l]);
        lanes_transpose(r, W[w]);
    }
#define FLD(f) W[(f) / 8][(f) % 8]
    lane_v m = FLD(LOFF(m)), In[9], rho[3], r0[3], d[6][3], al[3], aw[3], cv[3], cw[3], e[6][3];
    for (int c = 0; c < 9; c++) In[c] = FLD(LOFF(I) + c);
    for (int c = 0; c < 3; c++) {
        r0[c] = FLD(LOFF(r0) + c);
        rho[c] = FLD(LOFF(rho) + c);
        al[c] = FLD(LOFF(a_lin) + c);
        aw[c] = FLD(LOFF(a_ang) + c);
        cv[c] = FLD(LOFF(cv) + c);
        cw[c] = FLD(LOFF(cw) + c);
    }
    for (int j = 0; j < ft; j++)
        for (int c = 0; c < 3; c++) d[j][c] = FLD(LOFF(Fv) + 3 * j + c);
    for (int j = 0; j < fr; j++)
        for (int c = 0; c < 3; c++) d[ft + j][c] = FLD(LOFF(Fw) + 3 * j + c);
    if (b)
        for (int r = 0; r < n; r++)
            for (int c = 0; c < 3; c++) e[r][c] = r < nt ? FLD(LOFF(Bv) + 3 * r + c) : FLD(LOFF(Bw) + 3 * (r - nt) + c);
#undef FLD
    lane_v M[NTRI], Y[6][6], dinv[6];
    lane_m ok;
    lanes_pole_inertia(&m, In, rho, M);
    lanes_articulate(ft, fr, (const lane_v (*)[3])d, M, Y, dinv, &ok);
    for (int l = 0; l < g->m; l++) {
        if (ok[l]) continue;
        /* the kernels above tell which free direction failed */
        pending pd;
        size_t i = g->idx[l];
        int bad = articulate_load(F, sys, L, i, n, &pd);
        if (bad && i < ls->bad_load) {
            ls->bad_load = i;
            ls->bad = bad;
        }
    }
    if (ls->bad_load != SIZE_MAX) return;
    if (ls->steps == 0)
        for (int c = 0; c < LS_N; c++) ls->acc[c] = (lane_v){0};
    lane_v tr = M[TRI(0, 0)] + M[TRI(1, 1)] + M[TRI(2, 2)];
    tr = tr + M[TRI(3, 3)] + M[TRI(4, 4)] + M[TRI(5, 5)];
    {   /* add_rigid */
        lane_v p[3], *c = ls->acc + LS_R;
        for (int a = 0; a < 3; a++) p[a] = rho[a] - r0[a];
        lane_v pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        c[0] += m * act;
        c[1] += (m * p[0]) * act;
        c[2] += (m * p[1]) * act;
        c[3] += (m * p[2]) * act;
        c[4] += (In[0] + m * (pp - p[0] * p[0])) * act;
        c[5] += (In[1] - m * p[0] * p[1]) * act;
        c[6] += (In[2] - m * p[0] * p[2]) * act;
        c[7] += (In[4] + m * (pp - p[1] * p[1])) * act;
        c[8] += (In[5] - m * p[1] * p[2]) * act;
        c[9] += (In[8] + m * (pp - p[2] * p[2])) * act;
    }
    for (int j = 0; j < k; j++) {   /* sub_free */
        lane_v gg[6], h[6], t[3];
        lcross(t, r0, Y[j]);
        for (int a = 0; a < 3; a++) {
            gg[a] = Y[j][a];
            gg[3 + a] = Y[j][3 + a] + t[a];
        }
        for (int a = 0; a < 6; a++) h[a] = gg[a] * dinv[j] * act;
        for (int a = 0; a < 6; a++)
            for (int c = 0; c <= a; c++) ls->acc[LS_K + TRI(a, c)] -= gg[a] * h[c];
    }
    lane_v bro[6], pb[6];
    if (b) {   /* gx_xi without friction, then rhs_load */
        lane_v xi[6], t[3], a0w[3], a0l[3], nx[6];
        for (int a = 0; a < 3; a++) {
            a0l[a] = (lane_v){0} + sys->a0[a];
            a0w[a] = (lane_v){0} + sys->a0[3 + a];
        }
        lcross(t, aw, rho);
        for (int a = 0; a < 3; a++) xi[a] = al[a] + t[a];
        lcross(t, a0w, r0);
        for (int a = 0; a < 3; a++) xi[a] = ((xi[a] - t[a]) - a0l[a]) + cv[a];
        for (int a = 0; a < 3; a++) xi[3 + a] = (aw[a] - a0w[a]) + cw[a];
        for (int a = 0; a < 6; a++) nx[a] = -xi[a];
        for (int r = 0; r < n; r++) {
            int o = r < nt ? 0 : 3;
            lane_v dot = e[r][0] * nx[o] + e[r][1] * nx[o + 1] + e[r][2] * nx[o + 2];
            /* gx_rows_dot copies a group that is the carrier's axes */
            lane_m ax = r < nt ? axv : axw;
            lane_v cp = nx[o + (r < nt ? r : r - nt)];
            bro[r] = (lane_v)(((lane_m)cp & ax) | ((lane_m)dot & ~ax));
        }
        for (int a = 0; a < 6; a++)
            pb[a] = LSYM(M, a, 0) * nx[0] + LSYM(M, a, 1) * nx[1] + LSYM(M, a, 2) * nx[2] + LSYM(M, a, 3) * nx[3] +
                    LSYM(M, a, 4) * nx[4] + LSYM(M, a, 5) * nx[5];
        lcross(t, r0, pb);
        for (int a = 0; a < 3; a++) {
            ls->acc[LS_T + a] -= pb[a] * act;
            ls->acc[LS_T + 3 + a] -= (pb[3 + a] + t[a]) * act;
        }
    }
    /* each lane's P_i (and P_iβ_i) transposed back into its own row, stored
       a vector at a time: element by element, the scatter was a third of
       the kernel */
    const lane_v z = {0};
    lane_v Pt[3][8], Bt[8];
    lanes_transpose(M, Pt[0]);
    lanes_transpose(M + 8, Pt[1]);
    const lane_v tail[8] = {M[16], M[17], M[18], M[19], M[20], z, z, z};
    lanes_transpose(tail, Pt[2]);
    if (b) {
        const lane_v pbs[8] = {pb[0], pb[1], pb[2], pb[3], pb[4], pb[5], z, z};
        lanes_transpose(pbs, Bt);
    }
    for (int l = 0; l < g->m; l++) {
        size_t i = g->idx[l];
        double *P = F->P + NTRI * i;
        memcpy(P, &Pt[0][l], 8 * sizeof *P);
        memcpy(P + 8, &Pt[1][l], 8 * sizeof *P);
        memcpy(P + 16, &Pt[2][l], (NTRI - 16) * sizeof *P);
        F->ball[i] = 0;
        note_trace(fs, tr[l], i);
        if (!b) continue;
        double *bi = b + L->off[i], *pbi = F->pb + 6 * i;
        for (int r = 0; r < n; r++) bi[r] = bro[r][l];
        memcpy(pbi, &Bt[l], 6 * sizeof *pbi);
    }
    if (++ls->steps == GX_PS_BLOCK) lanes_flush(ls, fs);
}

#endif

/* One chunk's share of the factor pass (factor_part), and the first load
   whose block failed, if one did (bad its free direction). */
typedef struct factor_part {
    double s[6], r0max, anorm, dinv;
    double ks[NTRI], rs[10], ts[6];
    size_t dinv_load, bad_load, rows_end;
    int bad;
} factor_part;
_Static_assert(sizeof(factor_part) <= GX_PART_BYTES, "a chunk's slot holds its sums");

typedef struct factor_job {
    gx_factor *F;
    const struct gx_system *sys;
    gx_layout *L;
    double *b;
} factor_job;

/* On one thread (L->in_order) where the next chunk starts. */
static inline void chunk_laid_out(gx_layout *L, size_t c, size_t next, size_t held)
{
    L->chunk_row[c + 1] = next;
    L->chunk_held[c + 1] = L->chunk_held[c] + held;
}

#ifdef GX_LANES
/* The loads by the kernels above where the lanes run, software-pipelined as
   in factor_chunk (the bounds are summed as the loads are met). */
typedef struct scalar_pipe {
    pending pd[2];
    int cur, have;
} scalar_pipe;

static GX_ALWAYS_INLINE int scalar_load(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *b,
                                        size_t i, int n, scalar_pipe *sp, factor_sums *fs)
{
    int bad = articulate_load(F, sys, L, i, n, &sp->pd[sp->cur]);
    if (bad) return bad;
    if (sp->have) finish_load(F, sys, L, &sp->pd[sp->cur ^ 1], b, fs, 0);
    sp->have = 1;
    sp->cur ^= 1;
    return 0;
}

/* factor_chunk's loop where the lanes run: the loads of each shape queued
   until GX_LANES are there, the others by the kernels above. Out of line, so
   that factor_chunk's own loop stays as it was (folded into one function,
   the Soyuz-like solve took 1.04 of its time with the lanes compiled out).
   Returns the first failing load's free direction + 1 (its index in
   *bad_load), or 0. */
LANES_V4 static int factor_loads_lanes(gx_factor *F, const struct gx_system *sys, gx_layout *L, double *b, size_t c,
                                       size_t i0, size_t i1, factor_sums *fs, size_t *next_row, size_t *held_out,
                                       size_t *bad_load)
{
    scalar_pipe sp;
    sp.cur = sp.have = 0;
    int bad = 0;
    lane_state ls;   /* no initialiser: acc is cleared where a block starts */
    for (int s = 0; s < 16; s++) ls.g[s].m = 0;
    ls.steps = 0;
    ls.bad_load = SIZE_MAX;
    ls.bad = 0;
    *bad_load = SIZE_MAX;
    int in_order = L->in_order;
    size_t next = L->chunk_row[c], end = in_order ? SIZE_MAX : L->chunk_row[c + 1], held = 0;
    for (size_t i = i0; i < i1; i++) {
        gx_prefetch_load(sys, i, GX_LOAD_LINE(Bw));
        next = gx_layout_load(L, sys, i, next, end);
        held += L->held[i];
        int n = lay_rows(L, i);
        if (!n || bad) continue;   /* after a failed block, the layout alone */
        load_bounds(sys, L, i, n, fs);
        int shape = lane_shape(&sys->loads[i], L, i);
        if (shape >= 0) {
            lane_group *g = &ls.g[shape];
            g->idx[g->m++] = i;
            if (g->m == GX_LANES) {
                lanes_factor(F, sys, L, b, shape >> 2, shape & 3, g, &ls, fs);
                g->m = 0;
                if (ls.bad) { bad = ls.bad; *bad_load = ls.bad_load; }
            }
            continue;
        }
        int bd = scalar_load(F, sys, L, b, i, n, &sp, fs);
        if (bd) { bad = bd; *bad_load = i; }
    }
    /* the part-filled groups, in lanes or by the kernels above */
    for (int s = 0; s < 16 && !bad; s++) {
        lane_group *g = &ls.g[s];
        if (g->m >= GX_LANE_MIN) {
            lanes_factor(F, sys, L, b, s >> 2, s & 3, g, &ls, fs);
            if (ls.bad) { bad = ls.bad; *bad_load = ls.bad_load; }
        } else {
            for (int l = 0; l < g->m && !bad; l++) {
                int bd = scalar_load(F, sys, L, b, g->idx[l], lay_rows(L, g->idx[l]), &sp, fs);
                if (bd) { bad = bd; *bad_load = g->idx[l]; }
            }
        }
        g->m = 0;
    }
    if (!bad) {
        lanes_flush(&ls, fs);
        if (sp.have) finish_load(F, sys, L, &sp.pd[sp.cur ^ 1], b, fs, 0);
    } else {
        /* the loads went out of order (lanes by shape): the first that fails
           in their order, as one pass in order finds it, is at or before *bad_load */
        for (size_t i = i0; i < *bad_load; i++) {
            int n = lay_rows(L, i);
            pending pd;
            int bd = n ? articulate_load(F, sys, L, i, n, &pd) : 0;
            if (bd) {
                bad = bd;
                *bad_load = i;
                break;
            }
        }
    }
    *next_row = next;
    *held_out = held;
    return bad;
}
#endif

/* A chunk's sums into its slot. */
static void chunk_sums(factor_part *out, const factor_sums *fs)
{
    for (int k = 0; k < 6; k++) out->s[k] = fs->s[k];
    out->r0max = fs->r0max;
    out->anorm = fs->anorm;
    out->dinv = fs->dinv;
    out->dinv_load = fs->dinv_load;
    gx_ps_total(&fs->ks, out->ks);
    gx_ps_total(&fs->rs, out->rs);
    gx_ps_total(&fs->ts, out->ts);
}

/* The loads [i0, i1) of chunk c: their rows laid out from the chunk's first
   (gx_layout_marks found it), P_i, and their sums. Software-pipelined: load
   i's articulation, whose pivots are a chain of square roots and divisions,
   is issued before load i−1's sums, which then do not wait on it. From
   GX_LANES_FROM loads a chunk, factor_loads_lanes. */
GX_SWEEP static void factor_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    const factor_job *j = ctx;
    gx_factor *F = j->F;
    const struct gx_system *sys = j->sys;
    gx_layout *L = j->L;
    double *b = j->b;   /* a local: the stores to b and P could alias the job */
    factor_part *out = gx_part(L->par, c);
    factor_sums fs;   /* no initialiser: it would clear the partial sums' levels (41 KB) too */
    for (int k = 0; k < 6; k++) fs.s[k] = 0.0;
    fs.r0max = 1.0;
    fs.anorm = fs.dinv = 0.0;
    fs.dinv_load = 0;
    gx_ps_init(&fs.ks, NTRI);
    gx_ps_init(&fs.ts, 6);
    gx_ps_init(&fs.rs, 10);
    out->bad = 0;
#ifdef GX_LANES
    if (i1 - i0 >= GX_LANES_FROM && lanes_vector()) {
        size_t next, held, bad_load;
        int bad = factor_loads_lanes(F, sys, L, b, c, i0, i1, &fs, &next, &held, &bad_load);
        out->rows_end = next;
        if (L->in_order) chunk_laid_out(L, c, next, held);
        if (bad) {
            out->bad = bad;
            out->bad_load = bad_load;
            return;
        }
        chunk_sums(out, &fs);
        return;
    }
#endif
    pending pd[2];
    int cur = 0, have = 0;
    int in_order = L->in_order;
    size_t next = L->chunk_row[c], end = in_order ? SIZE_MAX : L->chunk_row[c + 1], held = 0;
    for (size_t i = i0; i < i1; i++) {
        gx_prefetch_load(sys, i, GX_LOAD_LINE(Bw));
        next = gx_layout_load(L, sys, i, next, end);
        held += L->held[i];
        int n = lay_rows(L, i);
        if (!n) continue;
        int bad = articulate_load(F, sys, L, i, n, &pd[cur]);
        if (bad) {
            out->bad = bad;
            out->bad_load = i;
            /* the chunks after this one still run, from a row of this one's */
            if (in_order) chunk_laid_out(L, c, next, held);
            return;
        }
        if (have) finish_load(F, sys, L, &pd[cur ^ 1], b, &fs, 1);
        have = 1;
        cur ^= 1;
    }
    if (have) finish_load(F, sys, L, &pd[cur ^ 1], b, &fs, 1);
    out->rows_end = next;
    if (in_order) chunk_laid_out(L, c, next, held);
    chunk_sums(out, &fs);
}

/* The chunks' sums in their order: the bounds as one pass takes them (the
   first load of the largest trace), K and t pairwise (gx_cs_sum). */
static int factor_merge(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *s, double *anorm,
                        double *r0max, double *tri, double *rigid, gx_error *err)
{
    size_t nc = gx_chunks(sys->n);
    const gx_par *par = L->par;
    for (size_t c = 0; c < nc; c++) {
        const factor_part *p = gx_part(par, c);
        if (!p->bad) continue;
        char ptr[64];
        snprintf(ptr, sizeof ptr, "/loads/%zu/joint", p->bad_load);
        gx_fail(err, GX_ILL_CONDITIONED, ptr,
                "the joint block of load %zu cannot be factored in double precision (free direction %d)",
                p->bad_load, p->bad);
        return -1;
    }
    double dinv = 0.0;
    size_t dl = 0;
    *anorm = 0.0;
    *r0max = 1.0;
    for (int k = 0; k < 6; k++) s[k] = 0.0;
    for (size_t c = 0; c < nc; c++) {
        const factor_part *p = gx_part(par, c);
        for (int k = 0; k < 6; k++) s[k] += p->s[k];
        if (p->anorm > *anorm) *anorm = p->anorm;
        if (p->r0max > *r0max) *r0max = p->r0max;
        if (p->dinv > dinv) { dinv = p->dinv; dl = p->dinv_load; }
    }
    F->dinv_bound = dinv;
    F->dinv_load = dl;
    gx_cs_sum(par, nc, offsetof(factor_part, ks), NTRI, tri);
    gx_cs_sum(par, nc, offsetof(factor_part, rs), 10, rigid);
    gx_cs_sum(par, nc, offsetof(factor_part, ts), 6, F->u0);
    return 0;
}

/* One sweep: the layout's rows (its marks are set), P_i, K, the bounds of the
   condition estimate and, when b is given, the right-hand side without
   friction (the first solve of a layout). */
static int factor_structured(gx_factor *F, const struct gx_system *sys, gx_layout *L, double *b, gx_error *err)
{
    size_t cap = sys->n ? sys->n : 1;
    if (GROW(F->P, F->cap_P, NTRI * cap) || GROW(F->pb, F->cap_pb, 6 * cap) || GROW(F->pg, F->cap_pg, 6 * cap) ||
        GROW(F->ball, F->cap_ball, cap)) {
        gx_fail(err, GX_INTERNAL, "", "out of memory");
        return -1;
    }
    factor_job job = {F, sys, L, b};
    GX_PAR_RUN(L->par, sys->n, factor_chunk, &job);
    /* ‖A‖₁ ≤ max_j Σ_k |D_jk| + s·m: row j of H𝓜₀⁻¹Hᵀ sums to at most s·|𝓜₀⁻¹h_j|,
       s = Σ_k |h_k| from this pass and m bounding |𝓜₀⁻¹h_j| elementwise: |h_j| ≤ 1
       in its linear part and ≤ max(1, |r0|) in its angular part */
    double s[6], anorm, r0max, rigid[10], tri[NTRI];
    if (factor_merge(F, sys, L, s, &anorm, &r0max, tri, rigid, err)) return -1;
    size_t next = ((const factor_part *)gx_part(L->par, gx_chunks(sys->n) - 1))->rows_end;
    L->n_rows = next;
    F->n = next;
    unpack_tri(tri, F->K);
    rigid_into(F->K, rigid);
    for (int k = 0; k < 3; k++) F->K[7 * k] += sys->m0;
    for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++) F->K[6 * (3 + a) + 3 + c] += sys->I0[3 * a + c];
    memcpy(F->LK, F->K, sizeof F->LK);
    if (ldl_small(F->LK, 6, 6)) {
        gx_fail(err, GX_ILL_CONDITIONED, "", "the carrier's effective inertia cannot be factored in double precision");
        return -1;
    }
    carrier_solve(F, F->u0);
    r0max = sqrt(r0max);
    for (int k = 0; k < 3; k++) {
        anorm += s[k] * sys->inv_m0;
        anorm += s[3 + k] * r0max * v3_norm(sys->invI0 + 3 * k);
    }
    F->anorm = anorm;
    /* A ⪰ D, so every Cholesky pivot of A is at least √λ_min(D) ≥ 1/√max trace(D_i⁻¹) */
    F->min_pivot = F->dinv_bound > 0 ? 1.0 / sqrt(F->dinv_bound) : 0.0;
    return 0;
}

/* The rows x is read against: D_i⁻¹ = Ẽ_i P_i Ẽ_iᵀ with Ẽ_i = (S_i S_iᵀ)⁻¹ S_i,
   which is S_i itself unless a custom joint's directions are not orthonormal. */
static inline const double (*dual_rows(const struct gx_system *sys, const gx_layout *L, size_t i))[3]
{
    return (const double (*)[3])(sys->loads[i].dual ? L->ed[L->off[i]] : L->e[L->off[i]]);
}

/* Load i's part of the first sweep for its rows' y (n > 0): P_i β_i into pg,
   and its term −Ψ_iᵀ P_i β_i into t. */
static inline void forward_load(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, size_t i,
                                int n, const double *y, double *pg, double *t)
{
    double beta[6], c[6];
    gx_rows_sum(dual_rows(sys, L, i), L->ntr[i], n, L->ax[i], y, beta);
    pmv(F, i, beta, pg);
    gx_psit(sys->loads[i].r0, pg, c);
    for (int k = 0; k < 6; k++) t[k] -= c[k];
}

/* Load i's rows xi of the second sweep (n > 0): x_i = Ẽ_i (P_i Ψ_i u + pg),
   pg its P_i β_i from the first (NULL: none). */
static inline void back_load(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, size_t i, int n,
                             const double *u, const double *pg, double *xi)
{
    double pu[6], W[6];
    gx_psi(sys->loads[i].r0, u, pu);
    pmv(F, i, pu, W);
    if (pg)
        for (int k = 0; k < 6; k++) W[k] += pg[k];
    gx_rows_dot(dual_rows(sys, L, i), L->ntr[i], n, L->ax[i], W, xi);
}

/* The condition estimate's unit column A⁻¹e_j (unit_probe): its load i, the
   first sweep's term of that load (pg) and the carrier's t. */
typedef struct probe_col {
    size_t i;
    double pg[6], t[6];
} probe_col;

/* The column j of the load with the largest trace P_i (the bound's), at the
   row where D_i⁻¹ has its largest diagonal: it reaches the bound where the
   bound is tight. Returns 0 if there is none. */
static int probe_setup(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, probe_col *pc)
{
    size_t i = F->dinv_load;
    if (i >= sys->n) return 0;
    int n = lay_rows(L, i), best = 0;
    if (!n) return 0;
    double dmax = -1.0;
    for (int k = 0; k < n; k++) {
        double y[6] = {0, 0, 0, 0, 0, 0}, g[6], Pg[6];
        y[k] = 1.0;
        gx_rows_sum(dual_rows(sys, L, i), L->ntr[i], n, L->ax[i], y, g);
        pmv(F, i, g, Pg);
        double d = 0;
        for (int c = 0; c < 6; c++) d += g[c] * Pg[c];
        if (d > dmax) { dmax = d; best = k; }
    }
    double y[6] = {0, 0, 0, 0, 0, 0};
    y[best] = 1.0;
    pc->i = i;
    for (int k = 0; k < 6; k++) pc->t[k] = 0.0;
    forward_load(F, sys, L, i, n, y, pc->pg, pc->t);
    carrier_solve(F, pc->t);
    return 1;
}

/* Load i's part of ‖A⁻¹e_j‖₁, summed in the order of norm1 over the whole column */
static inline double probe_load(const gx_factor *F, const struct gx_system *sys, const gx_layout *L,
                                const probe_col *pc, size_t i, int n, double s)
{
    double xp[6];
    back_load(F, sys, L, i, n, pc->t, i == pc->i ? pc->pg : NULL, xp);
    for (int k = 0; k < n; k++) s += fabs(xp[k]);
    return s;
}

/* One chunk's sums of a back sweep. */
typedef struct back_part {
    double d2, x2, p1, z, z0f[6], f0[6], ts[6];
} back_part;
_Static_assert(sizeof(back_part) <= GX_PART_BYTES, "a chunk's slot holds its sums");

/* A back sweep's arguments (back_sweep), shared by its chunks. */
typedef struct back_job {
    const gx_factor *F;
    const struct gx_system *sys;
    const gx_layout *L;
    const double *Pf, *Qf, *base, *N, *ph, *u;
    double *x, *q, *xs;
    int dz;
    const probe_col *pc;
    const double *p0;
    double *pgs;
    double *zb;                 /* with dz: min ΔZ body by body (the carrier's first), or NULL */
} back_job;

/* Loads [i0, i1): x_i = Ẽ_i (base_i + P_i Ψ_i u − N_i p̂_i) (add: x_i += that,
   with ‖dx‖², ‖x‖²; N_i p̂_i only on loads with friction, when N is given),
   and what follows from x in the same sweep: every joint's R, M (xs), the
   accelerations q̈ unless q is NULL (a friction iteration needs only the
   joints; the carrier's waits for back_run), and with dz the least
   constraint min ΔZ as gx_min_delta_z has it (the history's, and the
   report's, at no sweep of its own), and with zb (q given and kept, no
   friction nor p0) each body's min ΔZ into zb too, and with p0
   (q̈ given) a refinement step's first sweep on the rows' residual at the
   carrier's acceleration p0, into pgs and the part's ts
   (gx_structured_back). Without keep, the loads' R, M and q̈ are formed
   but not stored: the step that follows a p0 sweep stores its own over
   them, and from GX_SPEC_MIN loads, past the caches, the stores cost their
   lines' reads too. Inlined into one function per use, whose constant
   arguments prune it. */
static GX_ALWAYS_INLINE void back_sweep(const gx_factor *F, const struct gx_system *sys, const gx_layout *L,
                                        const double *Pf, const double *Qf, const double *base, const double *N,
                                        const double *ph, const double *u, int add, double *x, double *q,
                                        double *xs, int keep, int dz, double *zb, const probe_col *pc,
                                        const double *p0, double *pgs, size_t i0, size_t i1, back_part *out)
{
    double d2 = 0, x2 = 0, p1 = 0;
    double z0f[6] = {0, 0, 0, 0, 0, 0}, z = 0;
    gx_psum fs, ts;
    gx_ps_init(&fs, 6);
    if (p0) gx_ps_init(&ts, 6);
    for (size_t i = i0; i < i1; i++) {
        gx_prefetch_load_rows(sys, L, i, p0 ? GX_LOAD_LINE(cw) : GX_LOAD_LINE(a_ang));
        const gx_load *ld = &sys->loads[i];
        int n = lay_rows(L, i);
        double W[6];
        if (n) {
            double pu[6], Pu[6], dx[6], *xi = x + L->off[i];
            gx_psi(ld->r0, u, pu);
            pmv(F, i, pu, Pu);
            for (int k = 0; k < 6; k++) W[k] = base[6 * i + k] + Pu[k];
            if (N && ld->has_friction) {
                double nn = N[i];
                for (int k = 0; k < 6; k++) W[k] -= nn * ph[6 * i + k];
            }
            if (add) {
                gx_rows_dot(dual_rows(sys, L, i), L->ntr[i], n, L->ax[i], W, dx);
                for (int k = 0; k < n; k++) {
                    xi[k] += dx[k];
                    d2 += dx[k] * dx[k];
                    x2 += xi[k] * xi[k];
                }
            } else {
                gx_rows_dot(dual_rows(sys, L, i), L->ntr[i], n, L->ax[i], W, xi);
            }
            if (pc) p1 = probe_load(F, sys, L, pc, i, n, p1);
        }
        double xs_dead[6], q_dead[6];
        gx_wrench(sys, L, i, x, W, keep ? xs + 6 * i : xs_dead);
        if (zb) {   /* back_dz: min ΔZ from the arithmetic of q̈ (gx_push_dz) */
            double zi = gx_push_dz(ld, W, q + 6 * (i + 1), fs.cur, z0f);
            gx_ps_next(&fs);
            z += zi;
            zb[i + 1] = zi;
            continue;
        }
        if (dz) z += gx_load_delta_z(ld, W, z0f);
        if (!q) continue;
        if (Pf) { v3_add(W, W, Pf + 3 * i); v3_add(W + 3, W + 3, Qf + 3 * i); }
        double *qi = keep ? q + 6 * (i + 1) : q_dead;
        gx_push(ld, W, qi, fs.cur);
        gx_ps_next(&fs);
        if (p0 && n) {
            double v[6];
            gx_rows_rate(sys, L, i, n, p0, qi, v);
            for (int k = 0; k < n; k++) v[k] = -v[k];
            forward_load(F, sys, L, i, n, v, pgs + 6 * i, ts.cur);
            gx_ps_next(&ts);
        }
    }
    out->d2 = d2;
    out->x2 = x2;
    out->p1 = p1;
    out->z = z;
    for (int k = 0; k < 6; k++) out->z0f[k] = z0f[k];
    if (p0) gx_ps_total(&ts, out->ts);
    if (q) gx_ps_total(&fs, out->f0);
}

#define BACK_PART(j, c) ((back_part *)gx_part((j)->L->par, (c)))

/* The back sweeps, one function per use (GCC's inlining budget is per
   function: with several sweeps in one it left pmv and gx_wrench out of
   line), called by back_run for a single chunk and by the workers. */
GX_SWEEP static void back_spec_probe(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, j->Pf, j->Qf, j->base, NULL, NULL, j->u, 0, j->x, j->q, j->xs, 0, j->dz, NULL,
               j->pc, j->p0, j->pgs, i0, i1, BACK_PART(j, c));
}
GX_SWEEP static void back_spec(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, j->Pf, j->Qf, j->base, NULL, NULL, j->u, 0, j->x, j->q, j->xs, 0, j->dz, NULL,
               NULL, j->p0, j->pgs, i0, i1, BACK_PART(j, c));
}
GX_SWEEP static void back_probe(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, j->Pf, j->Qf, j->base, NULL, NULL, j->u, 0, j->x, j->q, j->xs, 1, j->dz, NULL,
               j->pc, NULL, NULL, i0, i1, BACK_PART(j, c));
}
GX_SWEEP static void back_plain(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, j->Pf, j->Qf, j->base, NULL, NULL, j->u, 0, j->x, j->q, j->xs, 1, j->dz, NULL,
               NULL, NULL, NULL, i0, i1, BACK_PART(j, c));
}
/* back_plain with min ΔZ body by body, no friction (zb given) */
GX_SWEEP static void back_dz(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, NULL, NULL, j->base, NULL, NULL, j->u, 0, j->x, j->q, j->xs, 1, 1, j->zb, NULL,
               NULL, NULL, i0, i1, BACK_PART(j, c));
}
GX_SWEEP static void back_friction(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, j->Pf, j->Qf, j->base, j->N, j->ph, j->u, 0, j->x, j->q, j->xs, 1, j->dz, NULL,
               NULL, NULL, NULL, i0, i1, BACK_PART(j, c));
}
/* a friction iteration's: no q̈ */
GX_SWEEP static void back_iterate(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, NULL, NULL, j->base, j->N, j->ph, j->u, 0, j->x, NULL, j->xs, 1, j->dz, NULL,
               NULL, NULL, NULL, i0, i1, BACK_PART(j, c));
}
GX_SWEEP static void back_add(void *ctx, size_t c, size_t i0, size_t i1)
{
    const back_job *j = ctx;
    back_sweep(j->F, j->sys, j->L, j->Pf, j->Qf, j->base, NULL, NULL, j->u, 1, j->x, j->q, j->xs, 1, 0, NULL, NULL,
               NULL, NULL, i0, i1, BACK_PART(j, c));
}

/* Sums over the chunks of a back sweep run by fn, in their order; the
   carrier's q̈ once the loads' reactions are summed. */
typedef struct back_sums {
    double dd, xx, probe, dz, tspec[6];
} back_sums;

static void back_run(const back_job *j, gx_chunk_fn fn, back_sums *out)
{
    const struct gx_system *sys = j->sys;
    size_t nc = gx_chunks(sys->n);
    GX_PAR_RUN(j->L->par, sys->n, fn, (void *)j);
    double d2 = 0, x2 = 0, p1 = 0, z = 0, z0f[6] = {0, 0, 0, 0, 0, 0};
    for (size_t c = 0; c < nc; c++) {
        const back_part *p = BACK_PART(j, c);
        if (fn == back_add) {
            d2 += p->d2;
            x2 += p->x2;
        }
        if (j->pc) p1 += p->p1;
        if (!j->dz) continue;
        z += p->z;
        for (int k = 0; k < 6; k++) z0f[k] += p->z0f[k];
    }
    out->dd = d2;
    out->xx = x2;
    out->probe = p1;
    double z0 = j->dz ? gx_carrier_delta_z(sys, z0f) : 0.0;
    if (j->zb) j->zb[0] = z0;
    out->dz = j->dz ? z + z0 : 0.0;
    if (j->p0) gx_cs_sum(j->L->par, nc, offsetof(back_part, ts), 6, out->tspec);
    if (!j->q) return;
    double f0[6];
    gx_cs_sum(j->L->par, nc, offsetof(back_part, f0), 6, f0);
    gx_carrier_acc(sys, f0, j->q);
}

/* The back pass of the solution without friction (min ΔZ too with dz, and
   into dz_body body by body where it can: returns 1 if it did). With
   probe, the condition estimate's unit column is found in the same sweep, its
   norm kept for gx_condition_sharpen: the caller asks where the bound alone
   will warn, whatever the backward error (the column costs no sweep of its
   own). With spec, the first sweep of a refinement step runs in it too, on the
   rows' residual at the carrier's acceleration p0 = a0 + u its x implies
   (GX_SPEC_BACK): the sum of the loads' reactions gives q̈_0 only at the end
   of the sweep. */
int gx_structured_back(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *Pf,
                       const double *Qf, double *x, double *q, double *xs, double *dz, double *dz_body, int probe,
                       int spec)
{
    probe_col pc;
    int have_pc = probe && probe_setup(F, sys, L, &pc);
    spec = spec && L->n_rows > 0;   /* gx_refine takes the step (back_add) only on rows */
    if (have_pc) F->have_probe = 1;
    double p0[6];
    for (int k = 0; k < 6; k++) p0[k] = sys->a0[k] + F->u0[k];
    back_job j = {F, sys, L, Pf, Qf, F->pb, NULL, NULL, F->u0, x, q, xs, dz != NULL, have_pc ? &pc : NULL,
                  spec ? p0 : NULL, spec ? F->pg : NULL, NULL};
    /* min ΔZ body by body by back_dz alone: not with the probe's column, a
       step's first sweep or friction */
    int by_body = dz && dz_body && q && !Pf && !spec && !have_pc;
    back_sums r;
    if (spec) {
        back_run(&j, have_pc ? back_spec_probe : back_spec, &r);
    } else if (have_pc) {
        back_run(&j, back_probe, &r);
    } else if (by_body) {
        j.zb = dz_body;
        back_run(&j, back_dz, &r);
    } else {
        back_run(&j, back_plain, &r);
    }
    if (dz) *dz = r.dz;
    if (have_pc) F->probe = r.probe;
    if (!spec) return by_body;
    memcpy(F->tspec, r.tspec, sizeof F->tspec);
    for (int k = 0; k < 6; k++) F->dspec[k] = q[k] - p0[k];
    F->spec = GX_SPEC_BACK;
    return 0;
}

/* The solve at friction, from the ideal right-hand side the factor pass
   left: x is affine in the friction, and ξ_i moves by δ_i − Ψ_i Δa0 (δ_i the
   pole acceleration of load i's own friction (P, Q), Δa0 = 𝓜₀⁻¹ f0 the
   carrier's, f0 = −Σ Ψ_iᵀ(P, Q)), so t moves by f0 + Σ Ψ_iᵀ P_i δ_i − (K − 𝓜₀) Δa0
   and u + Δa0 = K⁻¹(t + f0 + Σ Ψ_iᵀ P_i δ_i). Within a round the friction is
   N_i g_i, g_i fixed by the channels: so P_i δ_i = N_i p̂_i and u + Δa0 =
   K⁻¹t + Σ N_i û_i, with p̂_i, û_i found once per round (below). An iteration
   is then one back sweep, taking N_i p̂_i off the loads with friction; the
   loads without friction, whatever their number, cost nothing more than
   that sweep. b is left to the caller. */

/* Load i's response to its unit friction wrench g (force, couple at the
   pole): p̂ = P_i δ(g), and ĉ = Ψ_iᵀ(p̂ − g) in uh, which
   gx_structured_unit_solve turns into û = K⁻¹ĉ. */
void gx_structured_unit_response(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, size_t i,
                                 const double *g, double *ph, double *uh)
{
    const gx_load *ld = &sys->loads[i];
    double d[6], c[6];
    if (!lay_rows(L, i)) {
        memset(ph, 0, 6 * sizeof *ph);
        memset(uh, 0, 6 * sizeof *uh);
        return;
    }
    gx_wrench_acc(ld, g, d, d + 3);
    gx_pole_acc(ld, d, d + 3, d);
    pmv(F, i, d, ph);
    for (int k = 0; k < 6; k++) c[k] = ph[k] - g[k];
    gx_psit(ld->r0, c, uh);
}

/* û_i = K⁻¹ĉ_i for the loads [i0, i1) with friction, four at a time (each
   vector's arithmetic is its own: the groups do not change it). */
void gx_structured_unit_solve(const gx_factor *F, const struct gx_system *sys, double *uh, size_t i0, size_t i1)
{
    double *v[4];
    int m = 0;
    for (size_t i = i0; i < i1; i++) {
        if (!sys->loads[i].has_friction) continue;
        v[m++] = uh + 6 * i;
        if (m == 4) { carrier_solve_group(F, v, m); m = 0; }
    }
    if (m) carrier_solve_group(F, v, m);
}

typedef struct unit_job {
    const struct gx_system *sys;
    const gx_layout *L;
    const double *N, *uh;
} unit_job;

/* Σ N_i û_i over a chunk's loads with friction, pairwise. */
static GX_ALWAYS_INLINE void unit_sum_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    const unit_job *j = ctx;
    const struct gx_system *sys = j->sys;
    const gx_layout *L = j->L;
    const double *N = j->N, *uh = j->uh;
    gx_psum us;
    gx_ps_init(&us, 6);
    for (size_t i = i0; i < i1; i++) {
        if (!sys->loads[i].has_friction || !lay_rows(L, i)) continue;
        double nn = N[i];
        for (int k = 0; k < 6; k++) us.cur[k] += nn * uh[6 * i + k];
        gx_ps_next(&us);
    }
    gx_ps_total(&us, (double *)gx_part(L->par, c));
}

/* x, xs at normals N (ph, uh from gx_structured_unit_response, 6 per load
   with friction), q̈ too unless q is NULL, and min ΔZ with dz. */
void gx_structured_friction(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *N,
                            const double *ph, const double *uh, const double *Pf, const double *Qf, double *x,
                            double *q, double *xs, double *dz)
{
    double u[6];
    unit_job uj = {sys, L, N, uh};
    GX_PAR_RUN(L->par, sys->n, unit_sum_chunk, &uj);
    gx_cs_sum(L->par, gx_chunks(sys->n), 0, 6, u);
    for (int k = 0; k < 6; k++) u[k] += F->u0[k];
    /* an iteration's sweep (no q̈) compiled apart from the round's last */
    back_job j = {F, sys, L, Pf, Qf, F->pb, N, ph, u, x, q, xs, dz != NULL, NULL, NULL, NULL, NULL};
    back_sums r;
    if (q) back_run(&j, back_friction, &r);
    else back_run(&j, back_iterate, &r);
    if (dz) *dz = r.dz;
}

/* One chunk of a first sweep (forward_sweep, gx_structured_residual): its
   share of t, and of the residual's sums. */
typedef struct fwd_part {
    double ts[6];
    gx_resid z;
} fwd_part;
_Static_assert(sizeof(fwd_part) <= GX_PART_BYTES, "a chunk's slot holds its sums");

typedef struct fwd_job {
    gx_factor *F;
    const struct gx_system *sys;
    const gx_layout *L;
    const double *y, *q, *x, *b;
    double *r;
} fwd_job;

/* P_i β_i into F->pg, and the chunk's t, for the rows y. */
GX_SWEEP static void forward_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    /* the job's fields as locals: the stores to pg could alias them */
    const fwd_job *j = ctx;
    const gx_factor *F = j->F;
    const struct gx_system *sys = j->sys;
    const gx_layout *L = j->L;
    const double *y = j->y;
    double *pg = F->pg;
    gx_psum ts;
    gx_ps_init(&ts, 6);
    for (size_t i = i0; i < i1; i++) {
        gx_prefetch_load_rows(sys, L, i, GX_LOAD_LINE(dual));
        int n = lay_rows(L, i);
        if (!n) continue;
        forward_load(F, sys, L, i, n, y + L->off[i], pg + 6 * i, ts.cur);
        gx_ps_next(&ts);
    }
    gx_ps_total(&ts, ((fwd_part *)gx_part(L->par, c))->ts);
}

/* The same on the residual r it forms, with the residual's sums. */
GX_SWEEP static void residual_chunk(void *ctx, size_t c, size_t i0, size_t i1)
{
    const fwd_job *j = ctx;
    const gx_factor *F = j->F;
    const struct gx_system *sys = j->sys;
    const gx_layout *L = j->L;
    const double *q = j->q, *x = j->x, *b = j->b;
    double *r = j->r, *pg = F->pg;
    fwd_part *out = gx_part(L->par, c);
    gx_resid z = {0, 0, 0, 0, 0, 0};
    gx_psum ts;
    gx_ps_init(&ts, 6);
    for (size_t i = i0; i < i1; i++) {
        gx_prefetch_load_rows(sys, L, i, GX_LOAD_LINE(cw));
        int n = lay_rows(L, i);
        if (!n) continue;
        gx_resid_load(sys, L, i, n, q, x, b, r, &z);
        forward_load(F, sys, L, i, n, r + L->off[i], pg + 6 * i, ts.cur);
        gx_ps_next(&ts);
    }
    gx_ps_total(&ts, out->ts);
    out->z = z;
}

/* The first sweep of a solve for any right-hand side y (rows): P_i β_i into
   F->pg, and the carrier's t (K⁻¹ not yet applied). */
static void forward_sweep(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *y, double *t)
{
    F->spec = GX_SPEC_NONE;
    fwd_job j = {F, sys, L, y, NULL, NULL, NULL, NULL};
    GX_PAR_RUN(L->par, sys->n, forward_chunk, &j);
    gx_cs_sum(L->par, gx_chunks(sys->n), offsetof(fwd_part, ts), 6, t);
}

/* gx_residual, and in the same sweep forward_sweep on the r it forms, for the
   refinement step that follows it from GX_SPEC_MIN loads (F->spec): the rows
   are in cache as they are formed, and the same sums in the same order give
   the same step. */
void gx_structured_residual(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *q,
                            const double *x, const double *b, double *r, gx_resid *st)
{
    fwd_job j = {F, sys, L, NULL, q, x, b, r};
    GX_PAR_RUN(L->par, sys->n, residual_chunk, &j);
    size_t nc = gx_chunks(sys->n);
    gx_cs_sum(L->par, nc, offsetof(fwd_part, ts), 6, F->tspec);
    gx_resid z = {0, 0, 0, 0, 0, 0};
    for (size_t c = 0; c < nc; c++) gx_resid_add(&z, &((const fwd_part *)gx_part(L->par, c))->z);
    F->spec = GX_SPEC_RESID;
    *st = z;
}

/* One step of refinement: x += A⁻¹ r, with R, M and q̈ of the new x from the
   same sweep; *dd = ‖A⁻¹ r‖², *xx the new ‖x‖². The first sweep is the
   residual's or the back pass's where they ran it (F->spec). From the back
   pass's, r = r* + S_iΨ_iδ load by load (GX_SPEC_BACK), and δ's share
   follows in closed form: β_i moves by S̃_iᵀS_iΨ_iδ, so P_iβ_i by P_iΨ_iδ
   (P_i S̃_iᵀS_i = P_i) and t by −(K − 𝓜₀)δ; the second sweep then takes
   u + δ against the pg it left. */
void gx_structured_refine(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *Pf,
                          const double *Qf, const double *r, double *x, double *q, double *xs, double *dd,
                          double *xx)
{
    double u[6], d[6] = {0, 0, 0, 0, 0, 0};
    if (F->spec) memcpy(u, F->tspec, sizeof u);
    else forward_sweep(F, sys, L, r, u);
    if (F->spec == GX_SPEC_BACK) {
        double Md[6];
        memcpy(d, F->dspec, sizeof d);
        v3_scale(Md, sys->m0, d);
        m3_mul_v(Md + 3, sys->I0, d + 3);
        for (int a = 0; a < 6; a++) {
            double s = 0;
            for (int c = 0; c < 6; c++) s += F->K[6 * a + c] * d[c];
            u[a] -= s - Md[a];
        }
    }
    F->spec = GX_SPEC_NONE;
    carrier_solve(F, u);
    for (int k = 0; k < 6; k++) u[k] += d[k];
    back_job j = {F, sys, L, Pf, Qf, F->pg, NULL, NULL, u, x, q, xs, 0, NULL, NULL, NULL, NULL};
    back_sums sums;
    back_run(&j, back_add, &sums);
    *dd = sums.dd;
    *xx = sums.xx;
}

/* x ← A⁻¹ x for any right-hand side in x (Hager's condition estimate). */
static void solve_structured(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x)
{
    double t[6];
    forward_sweep(F, sys, L, x, t);
    carrier_solve(F, t);
    for (size_t i = 0; i < sys->n; i++) {
        int n = lay_rows(L, i);
        if (n) back_load(F, sys, L, i, n, t, F->pg + 6 * i, x + L->off[i]);
    }
}

static int factor_dense(gx_factor *F, const struct gx_system *sys, const gx_layout *L, gx_error *err)
{
    size_t n = L->n_rows;
    if (GROW(F->A, F->cap_A, n > 0 ? n * n : 1) || GROW(F->hbuf, F->cap_hbuf, n > 0 ? 12 * n : 1)) {
        gx_fail(err, GX_INTERNAL, "", "out of memory");
        return -1;
    }
    gx_form_dense(sys, L, F->A, F->hbuf);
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

/* L has its marks (gx_layout_marks); the rows are laid out here. */
int gx_factor_build(gx_factor *F, const struct gx_system *sys, gx_layout *L, gx_solver_kind kind, double *b,
                    gx_error *err)
{
    F->kind = kind;
    F->cond = 0;
    F->spec = GX_SPEC_NONE;   /* pg is of the factor before, or of none */
    if (kind == GX_SOLVER_DENSE) {
        F->n = gx_layout_rows(L, sys);
        if (factor_dense(F, sys, L, err)) return -1;
        if (b) gx_rhs_rows(sys, L, sys->a0, NULL, NULL, b);
        return 0;
    }
    return factor_structured(F, sys, L, b, err);
}

void gx_factor_solve(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x)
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

/* ‖A⁻¹e_j‖₁, a lower bound of ‖A⁻¹‖₁, for probe_setup's column j: the first
   sweep has one load's term only, so the solve is the second sweep alone
   (10⁶ loads: one sweep, where Hager took three solves, six sweeps, to reach
   the bound). gx_structured_back finds the same number, summed in the same
   order (by chunks, as its sweep), where it knows in time that it will be
   asked for. */
static double unit_probe(const gx_factor *F, const struct gx_system *sys, const gx_layout *L)
{
    probe_col pc;
    if (!probe_setup(F, sys, L, &pc)) return 0.0;
    double s = 0;
    for (size_t c = 0; c < gx_chunks(sys->n); c++) {
        double sc = 0;
        size_t l0, l1;
        gx_chunk_bounds(sys->n, c, &l0, &l1);
        for (size_t l = l0; l < l1; l++) {
            int nl = lay_rows(L, l);
            if (nl) sc = probe_load(F, sys, L, &pc, l, nl, sc);
        }
        s += sc;
    }
    return s;
}

/* ‖A⁻¹‖₁ by Hager's method (Higham's variant, A symmetric so A⁻ᵀ = A⁻¹):
   a lower bound, almost always exact, at a few O(L) solves. */
static double inv_norm1_hager(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x,
                              double *y, double cap)
{
    size_t n = L->n_rows;
    for (size_t k = 0; k < n; k++) x[k] = 1.0 / (double)n;
    gx_factor_solve(F, sys, L, x);
    double est = norm1(x, n);
    size_t j = 0;
    for (int it = 0; it < 4 && est < cap; it++) {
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
    /* the estimate only grows: once at the cap, nothing below it can come */
    if (est >= cap) return est;
    /* Higham's extra test vector guards against the method's rare failures */
    for (size_t k = 0; k < n; k++) y[k] = ((k & 1) ? -1.0 : 1.0) * (1.0 + (double)k / (double)(n > 1 ? n - 1 : 1));
    gx_factor_solve(F, sys, L, y);
    double alt = 2.0 * norm1(y, n) / (3.0 * (double)n);
    return alt > est ? alt : est;
}

double gx_condition_estimate(gx_factor *F, const gx_layout *L)
{
    F->sharpened = F->have_probe = 0;
    if (L->n_rows == 0) return F->cond = 1.0;
    if (F->kind == GX_SOLVER_DENSE) return F->cond;
    /* A ⪰ D (the carrier's term is positive semidefinite), so ‖A⁻¹‖₂ ≤ max trace(D_i⁻¹):
       with the row-sum bound of ‖A‖ an upper bound of the condition, O(L) and
       nearly free. It overshoots when the carrier is light next to its loads;
       gx_condition_sharpen tightens it where that matters. */
    return F->cond = F->anorm * F->dinv_bound;
}

/* A sharper estimate of ‖A⁻¹‖₁ in place of the bound, where the bound is
   worse: one unit column of A⁻¹ (one sweep, or none where the back pass found
   it), and where that does not reach the bound, Hager's estimate (five to ten
   solves: more sweeps than the solve itself). The caller asks only where the
   bound would raise a warning. */
double gx_condition_sharpen(gx_factor *F, const struct gx_system *sys, const gx_layout *L)
{
    if (F->kind == GX_SOLVER_DENSE || F->sharpened || L->n_rows == 0) return F->cond;
    F->sharpened = 1;
    /* Hager's vectors are kept once needed: a system that sharpens once (10⁶
       loads: 28 MB a vector) sharpens at every solve, and fresh pages cost
       15 % there; the column needs none, only its norm. Both estimates bound
       ‖A⁻¹‖₁ from below: where one reaches the bound it cannot beat it, and
       the bound stands; Hager stops there too. */
    size_t n = L->n_rows;
    double cap = F->cond / F->anorm, best = F->have_probe ? F->probe : unit_probe(F, sys, L);
    if (best >= cap) return F->cond;
    if (!GROW(F->hv, F->cap_hv, 2 * n)) {
        double h = inv_norm1_hager(F, sys, L, F->hv, F->hv + n, cap);
        if (h > best) best = h;
    }
    if (F->anorm * best < F->cond) F->cond = F->anorm * best;
    return F->cond;
}

void gx_factor_free(gx_factor *F)
{
    free(F->P);
    free(F->pb);
    free(F->pg);
    free(F->hv);
    free(F->ball);
    free(F->A);
    free(F->hbuf);
    memset(F, 0, sizeof *F);
}
