/*
 * testlib — shared helpers of the cmocka unit tests (tests/unit/test_*.c).
 *
 * Everything here is the tests' own code, written from physics.md and
 * request-format.md; nothing reads the library's internals. The library is
 * only called through include/gaussrx.h.
 *
 *  - assert_close(got, want, rtol, atol): |got − want| ≤ atol + rtol·|want|,
 *    else a cmocka failure printing both numbers with %.17g and the label.
 *  - tl_rng: a seeded splitmix64 generator (never rand()).
 *  - tl_random_system(seed, L, opts, def): a random, valid system of L loads
 *    covering every joint type; the def owns its loads array and the loads'
 *    names (free with tl_system_def_free, copy with tl_system_def_copy).
 *  - tl_held_directions(load): the test's own orthonormal bases of the held and
 *    free directions of a joint (independent of the library's choice).
 *  - tl_model: the system in carrier coordinates (physics.md §1–2) computed by
 *    the tests from the def; tl_kkt_solve solves the full KKT system of §3.
 *
 * Conventions: 3×3 matrices are double[3][3], row-major; a generalised
 * acceleration vector q holds 6 numbers per body, body 0 the carrier, load i
 * body 1+i, (V̇, ω̇) in carrier coordinates.
 */
#ifndef TESTLIB_H
#define TESTLIB_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "gaussrx.h"

/* ---------------------------------------------------------------- assertions */

/* Fails (cmocka fail) unless |got − want| ≤ atol + rtol·|want|; prints the label,
   both values with %.17g, the difference and the tolerance. NaN always fails. */
void tl_assert_close(double got, double want, double rtol, double atol, const char *label, const char *file,
                     int line);
#define assert_close(got, want, rtol, atol) \
    tl_assert_close((got), (want), (rtol), (atol), #got " vs " #want, __FILE__, __LINE__)
#define assert_close_msg(got, want, rtol, atol, label) \
    tl_assert_close((got), (want), (rtol), (atol), (label), __FILE__, __LINE__)

/* Componentwise on n numbers: |got_k − want_k| ≤ atol + rtol·max_k|want_k|
   (the tolerance is relative to the vector's scale, not each component's). */
void tl_assert_vec_close(const double *got, const double *want, int n, double rtol, double atol, const char *label,
                         const char *file, int line);
#define assert_vec_close(got, want, n, rtol, atol) \
    tl_assert_vec_close((got), (want), (n), (rtol), (atol), #got " vs " #want, __FILE__, __LINE__)
#define assert_vec_close_msg(got, want, n, rtol, atol, label) \
    tl_assert_vec_close((got), (want), (n), (rtol), (atol), (label), __FILE__, __LINE__)

/* Fails unless every one of n numbers is finite. */
void tl_assert_finite(const double *v, size_t n, const char *label, const char *file, int line);
#define assert_all_finite(v, n, label) tl_assert_finite((v), (n), (label), __FILE__, __LINE__)

/* ---------------------------------------------------------------- PRNG (splitmix64) */

typedef struct tl_rng {
    uint64_t s;
} tl_rng;

void tl_rng_seed(tl_rng *r, uint64_t seed);
uint64_t tl_rng_u64(tl_rng *r);
double tl_uniform01(tl_rng *r);                   /* [0, 1) */
double tl_uniform(tl_rng *r, double lo, double hi);
double tl_log_uniform(tl_rng *r, double lo, double hi);   /* lo, hi > 0 */
double tl_normal(tl_rng *r);                      /* standard normal */
int tl_int(tl_rng *r, int lo, int hi);            /* uniform in [lo, hi], inclusive */
void tl_unit_vector(tl_rng *r, double v[3]);
void tl_gaussian_vector(tl_rng *r, double scale, double v[3]);
void tl_random_quaternion(tl_rng *r, double q[4]);        /* unit, [w, x, y, z] */
void tl_random_rotation(tl_rng *r, double R[3][3]);       /* proper rotation */

/* ---------------------------------------------------------------- 3-vector / 3×3 math */

double tl_dot(const double a[3], const double b[3]);
double tl_norm(const double a[3]);
void tl_cross(double out[3], const double a[3], const double b[3]);
/* Matrix arguments may be const or not: the macros cast (ISO C11 does not
   convert double (*)[3] to const double (*)[3] by itself). */
#define TL_CM(A) ((const double(*)[3])(A))
void tl_mat_vec_(double out[3], const double A[3][3], const double v[3]);
void tl_matT_vec_(double out[3], const double A[3][3], const double v[3]);
void tl_mat_mul_(double out[3][3], const double A[3][3], const double B[3][3]);
void tl_transpose_(double out[3][3], const double A[3][3]);
void tl_mat_inverse_(double out[3][3], const double A[3][3]);
#define tl_mat_vec(out, A, v) tl_mat_vec_((out), TL_CM(A), (v))        /* out = A v */
#define tl_matT_vec(out, A, v) tl_matT_vec_((out), TL_CM(A), (v))      /* out = Aᵀ v */
#define tl_mat_mul(out, A, B) tl_mat_mul_((out), TL_CM(A), TL_CM(B))   /* out = A B */
#define tl_transpose(out, A) tl_transpose_((out), TL_CM(A))
#define tl_mat_inverse(out, A) tl_mat_inverse_((out), TL_CM(A))
void tl_skew(double out[3][3], const double a[3]);        /* ã: ã u = a × u */
/* Hamilton R(q), [w,x,y,z]: load coordinates -> carrier coordinates (C = R(q)ᵀ). */
void tl_quat_to_R(double R[3][3], const double q[4]);
/* C_i of a load def (carrier -> load), whatever its orientation kind. */
void tl_load_C(const gx_load_def *ld, double C[3][3]);
double tl_maxabs(const double *v, size_t n);

/* ---------------------------------------------------------------- random systems */

/* bit masks of joint types for tl_system_opts.joint_types */
#define TL_JOINT_BIT(t) (1u << (unsigned)(t))
#define TL_ALL_JOINTS ((1u << GX_JOINT_TYPE_COUNT) - 1u)

typedef struct tl_system_opts {
    unsigned joint_types;      /* TL_JOINT_BIT mask; TL_ALL_JOINTS by default. Load i takes the
                                  types in turn (i mod count) so that every allowed type appears
                                  once L ≥ count; custom joints vary their direction counts */
    int extreme;               /* load/carrier mass ratios 1e-9..1e9, inertias 1e-9..1e12 (times
                                  the mass scale), angular velocities up to 100 rad/s */
    int no_rotation;           /* every angular velocity exactly zero (carrier and loads, given) */
    int no_gravity;            /* gravity zero (default: a random vector, |g| up to 10) */
    double p_default_omega;    /* probability a load leaves its angular velocity to the default
                                  (the carrier's); 0.25 by default */
    double p_free_acceleration;/* probability a body is given by free_acceleration; 0.25 */
    double p_friction;         /* probability a joint gets friction (μ in [0, 0.5], r_f in
                                  [0, 0.3] m); 0 by default */
    double max_omega;          /* largest angular velocity magnitude (rad/s); 0 (default):
                                  2 rad/s, or 100 with extreme */
    int no_relative_velocity;  /* relative velocities (translation and rotation) left zero */
} tl_system_opts;

void tl_system_opts_default(tl_system_opts *o);

/* Fill *out (gx_system_def_init'ed here) with a random valid system: a carrier
   and L loads of the allowed joint types, random orientations (identity, matrix
   and quaternion), inertias from rotated boxes (often full matrices), masses
   within a ratio of 1e3 (or extreme), poles, random carrier angular velocity,
   load angular velocities consistent with the joint (relative angular velocity
   only in the free rotational directions) or left to the default, relative pole
   velocities in the free translational directions, active force/moment or
   free_acceleration, gravity. opts NULL: defaults. Deterministic in seed. */
void tl_random_system(uint64_t seed, size_t L, const tl_system_opts *opts, gx_system_def *out);
void tl_system_def_free(gx_system_def *def);
/* Deep copy (loads array and names); free the copy with tl_system_def_free. */
void tl_system_def_copy(gx_system_def *dst, const gx_system_def *src);
/* The carrier's mass and inertia times f, its forces as drawn (f = 1e-6: the
   coupling term dominates A, and the structured condition bound is sharpened). */
void tl_scale_carrier(gx_system_def *def, double f);

/* The test's own orthonormal bases of a joint (carrier axes, rows): the span of
   the held translation / rotation directions and its orthogonal complement. */
typedef struct tl_held {
    int nv, nw;                /* held translation / rotation directions */
    double Bv[3][3], Bw[3][3]; /* orthonormal rows spanning them */
    int nfv, nfw;              /* free directions: 3 − nv, 3 − nw */
    double Fv[3][3], Fw[3][3]; /* orthonormal rows of the complement */
} tl_held;

void tl_held_directions(const gx_joint_def *j, tl_held *h);

/* ---------------------------------------------------------------- the model (carrier coordinates) */

typedef struct tl_body {
    double m;
    double inertia[3][3];      /* about the centre of mass, carrier coordinates */
    double inv_inertia[3][3];
    double C[3][3];            /* carrier -> own axes (identity for the carrier) */
    double w[3];               /* absolute angular velocity, carrier coordinates */
    double a_lin[3], a_ang[3]; /* free accelerations (no friction), carrier coordinates */
} tl_body;

typedef struct tl_joint {
    double rho[3];             /* pole from the load's centre of mass, carrier coordinates */
    double r0[3];              /* pole from the carrier's centre of mass */
    double vrel[3];
    double cv[3], cw[3];       /* c_iv, c_iω of physics.md §2 */
    tl_held held;
} tl_joint;

typedef struct tl_model {
    size_t n;                  /* loads */
    tl_body *body;             /* n + 1: [0] carrier */
    tl_joint *joint;           /* n */
    size_t rows;               /* Σ (nv + nw) */
} tl_model;

void tl_model_build(tl_model *m, const gx_system_def *def);
void tl_model_free(tl_model *m);

/* The constraint rows of §2 in the model's own held bases (tl_held: Bv rows then
   Bw rows per load): J (rows × 6(n+1), row-major, allocated) and c (rows). */
void tl_model_jacobian(const tl_model *m, double **J, double **c);

/* ΔZ(q) = ½ Σ_b (a_b − q_b)ᵀ M_b (a_b − q_b); by_body (n+1) may be NULL. */
double tl_delta_z(const tl_model *m, const double *q, double *by_body);

/* The solution's accelerations (own axes) back in carrier coordinates: q, 6(n+1). */
void tl_solution_q(const tl_model *m, const gx_solution *sol, double *q);

/* Full KKT route of physics.md §3: [M −Jᵀ; J 0][q; λ] = [M a; −c], solved with
   LAPACKE_dgesv and refined in long double. Fills q (6(n+1)), lambda (rows, in
   the model's held bases; may be NULL), R and M per load (carrier axes, 3n each;
   may be NULL). Returns 0, or the LAPACK info on failure. */
int tl_kkt_solve(const tl_model *m, double *q, double *lambda, double *R, double *Mc);

/* ---------------------------------------------------------------- library shorthands */

/* gx_system_new, failing the test (with the error message) when it fails. */
gx_system *tl_system_new_ok(const gx_system_def *def);
/* gx_solve with options.solver overridden is not possible on a built system:
   set def->options.solver before tl_system_new_ok. This solves and asserts GX_OK. */
void tl_solve_ok(const gx_system *sys, gx_solution *sol);
/* 1 if the solution carries a warning with this code. */
int tl_has_warning(const gx_solution *sol, const char *code);

#endif
