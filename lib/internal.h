/* Private to the library: the validated system, the row layout of one
   configuration, the factorisations and the solver stages. */
#ifndef GX_INTERNAL_H
#define GX_INTERNAL_H

#include "gaussrx.h"
#include "par.h"
#include <float.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

/* For a kernel whose callers pass constants that should specialise it. */
#if defined(__GNUC__)
#define GX_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define GX_ALWAYS_INLINE inline
#endif

/* The sweeps' chunk functions: everything they call inlined (flatten; GCC
   left the kernels of the small sweeps out of line, as cold calls), and
   compiled twice where GCC and the loader can choose between them when the
   library loads (target_clones, an IFUNC: glibc's, so not with musl): for
   x86-64-v4, whose 32 vector registers spare the per-load kernels most of
   their spills, and for the baseline. Neither build contracts a multiply
   and an add (ISO C's default here), so both give the same bits (make
   clones-check). -DGX_NO_CLONES builds the baseline alone, as
   ThreadSanitizer does: the loader runs the IFUNC's resolver before TSan's
   runtime is up, and TSan instruments it. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__) && \
    !defined(__SANITIZE_THREAD__) && !defined(GX_NO_CLONES)
#define GX_SWEEP __attribute__((target_clones("arch=x86-64-v4", "default"), flatten))
#elif defined(__GNUC__)
#define GX_SWEEP __attribute__((flatten))
#else
#define GX_SWEEP
#endif


/* A load as the solver sees it: everything in carrier coordinates. The
   array is aligned to cache lines and each load fills whole lines (model.c),
   the fields the sweeps read first: the forward sweep and Hager's solves
   read line 0 alone, the residual lines 0 and 3, the back pass lines 0–2,
   the factor and the report these and the warm ones after (13 lines). */
typedef struct gx_load {
    _Alignas(64) double r0[3];  /* pole from the carrier's centre of mass */
    double rho[3];              /* pole from the load's centre of mass */
    unsigned char dual;         /* Bv or Bw not orthonormal: the layout carries dual rows */
    unsigned char has_friction;
    unsigned char nv, nw;       /* held directions (rows of Bv, Bw) */
    unsigned char nfv, nfw;     /* orthonormal bases of the free directions */
    unsigned char axes;         /* GX_AX_V, GX_AX_W: Bv, Bw are exactly the carrier's axes */
    unsigned char type;         /* gx_joint_type */
    double inv_m, m;
    double invI[9];             /* inverse inertia, carrier coordinates */
    double a_lin[3], a_ang[3];  /* free accelerations, no friction */
    double cv[3], cw[3];        /* velocity terms c_iv, c_iω of (3.2), (3.3) */
    /* warm: the factor's, the layout's, the report's */
    double C[9];                /* carrier -> load */
    double I[9];                /* inertia, carrier coordinates: the factor's */
    double Fv[9], Fw[9];        /* the free directions: the factor's */
    double om, hs[6];           /* the factor's bounds: gx_pole_trace, gx_row_abs_sums of Bv, Bw */
    double w[3];                /* absolute angular velocity */
    double vrel[3];             /* relative velocity of the pole */
    double wrel[3];             /* relative angular velocity, C_iᵀω_i − ω_0 */
    double Bv[9], Bw[9];
    double mu, rf;
    char *name;
} gx_load;

struct gx_system {
    size_t n;
    gx_load *loads;
    char *carrier_name;
    double m0, inv_m0, I0[9], invI0[9], w0[3];
    double a0[6];               /* free acceleration (linear, angular), no friction */
    gx_options opt;             /* release names resolved into released[] */
    unsigned char *released;    /* per load: 1 when options.release names it */
    size_t n_released;
    int any_friction;
    int any_dual;               /* some load has ld->dual */
    size_t base_rows;           /* every joint's held directions */
    size_t max_rows;            /* rows a configuration can have: those, and the free
                                   directions of each friction channel that may stick */
    size_t prefetch_n;          /* n where the sweeps prefetch (gx_prefetch_load), else 0 */
    unsigned char *rows_of;     /* per load: nv + nw | nfv << 3 | nfw << 5 (gx_layout_marks) */
};

/* Past the caches a sweep waits on each load's lines: the loads lie 13 lines
   apart and a sweep reads 1 to 13 of each, which the hardware prefetchers do
   not follow as they follow the dense arrays. So each sweep asks for the lines
   it reads of the load GX_PREFETCH_AHEAD on (16,384 to 10⁶ loads: 16–26 %
   faster, interleaved), on systems of GX_PREFETCH_MIN loads or more (14 MB of
   per-load data; from the last-level cache the 60 instructions a load cost
   more than they save: 2,048 loads +3 %, 4,096 +2 %, 8,192 even). last is the
   last line read, GX_LOAD_LINE(field) that of a field's last byte. */
#define GX_PREFETCH_AHEAD 4
#define GX_PREFETCH_MIN 8192
#define GX_LOAD_LINE(field) ((offsetof(gx_load, field) + sizeof(((gx_load *)0)->field) - 1) / 64)
static inline void gx_prefetch_lines(const void *p, size_t last)
{
#if defined(__GNUC__)
    for (size_t l = 0; l <= last; l++) __builtin_prefetch((const char *)p + 64 * l);
#else
    (void)p, (void)last;
#endif
}
static inline void gx_prefetch_load(const struct gx_system *sys, size_t i, size_t last)
{
    if (i + GX_PREFETCH_AHEAD < sys->prefetch_n) gx_prefetch_lines(&sys->loads[i + GX_PREFETCH_AHEAD], last);
}

/* From this many loads a refinement step's first sweep runs in the sweep
   before it: the back pass's, whose solution then takes a step without its
   residual being summed first (GX_SPEC_BACK), or the residual's
   (gx_structured_residual). There a step is the rule (the bench's systems
   refine from 4,096 loads) and the sweep saved reads the loads from memory:
   with the report pass's residual (gx_refine), 262,144 loads 0.71–0.96 and
   10⁶ 0.69–0.90 interleaved, 65,536 0.95–1.01. Below, the wider sweep costs
   more than the sweep it saves (4,096 loads +3 % in two runs, 16,384 up to
   +3 %: in the caches) or a step is rare. */
#define GX_SPEC_MIN 65536

/* Below this many loads, where a solution without friction goes straight to
   the report, gx_refine leaves its residual to the report pass, which reads
   the same rows, and gx_refine_resume takes a step afterwards if the
   residual asks for one (the report then runs again). The bench's systems
   take no step there (they do from 16,384 loads) and save the residual's
   sweep: interleaved, 256 loads 0.982–0.993, 1,024 0.983–0.997, 2,048
   0.981–0.986 (paired medians of three runs; 4,096 and 8,192 even with the
   bound raised to 16,384, 262,144 even). A system
   that does refine pays one more report pass (1,024 loads under a light
   carrier: 1.18), so a solution whose last such solve took a step sums its
   next residual first, as above. Either way the answer is the same to the
   bit: the sums are the same, in the same order. */
#define GX_DEFER_MAX 4096

/* Below this many loads, where a solution without friction goes straight to
   the report and a refinement step is rare (the bench's systems take one
   from 16,384 loads, and some between 3,000 and 14,000), the back pass sums
   min ΔZ body by body as it forms the accelerations, from the arithmetic
   they share (gx_push_dz), and the report pass takes it from there unless a
   step has moved x since. Interleaved: 256 loads 0.966, 1,024 0.964, 2,048
   0.966, 8,192 0.978, 12,000 0.984; 7,000, which takes a step and so sums
   it twice, 1.003; the Soyuz-like solve 0.993. The same bits either way:
   the same arithmetic, summed in the same order. */
#define GX_DZ_BACK_MAX 16384

/* What F->pg, F->tspec hold: nothing; the first sweep on the residual in
   w->r (gx_structured_residual); or on the residual of the solution that
   gx_structured_back formed, with the carrier at its predicted acceleration
   p0 rather than the q̈_0 its reactions sum to, which moves each load's rows
   by S_iΨ_iδ, δ = q̈_0 − p0 (the residual itself is neither stored nor
   summed). */
enum { GX_SPEC_NONE = 0, GX_SPEC_RESID, GX_SPEC_BACK };

/* The rows of J for one configuration: per load, its held rows in the order
   [Bv | Bw | stuck sliding (Fv) | stuck turning (Fw)]. */
typedef struct gx_layout {
    size_t n_loads, n_rows;
    size_t *off;                /* first row of load i */
    unsigned char *held;        /* joint present in this configuration */
    unsigned char *stick_v, *stick_w;
    unsigned char *ntr, *nro;   /* translation rows [Bv | stuck Fv], then rotation rows [Bw | stuck Fw] */
    unsigned char *ax;          /* GX_AX_V, GX_AX_W: that group is exactly the carrier's axes */
    double (*e)[3];             /* row directions */
    double (*ed)[3];            /* their dual basis, per joint group; only for loads with ld->dual */
    size_t *chunk_row;          /* per chunk (par.h): its first row; past the last, a bound */
    size_t *chunk_held;         /* the same: the held joints before it */
    int in_order;               /* one thread: each chunk's entries are set by the one before (factor_chunk) */
    gx_par *par;                /* the work's: the threads its sweeps run on */
} gx_layout;

enum { GX_AX_V = 1, GX_AX_W = 2 };

/* The same, and the layout rows of that load (at most 6 × 24 bytes), for the
   sweeps after the factor, which laid them out: their stream has gaps the
   prefetchers lose too (65,536 and 10⁶ loads: 7–8 % faster). One test for
   both: with two, GCC compiled the friction sweeps' vector code less well
   (+250 instructions a Soyuz-like solve). */
static inline void gx_prefetch_load_rows(const struct gx_system *sys, const gx_layout *L, size_t i, size_t last)
{
    if (i + GX_PREFETCH_AHEAD >= sys->prefetch_n) return;
    gx_prefetch_lines(&sys->loads[i + GX_PREFETCH_AHEAD], last);
    gx_prefetch_lines(L->e[L->off[i + GX_PREFETCH_AHEAD]], 2);
}

static inline int lay_rows(const gx_layout *L, size_t i) { return L->ntr[i] + L->nro[i]; }

/* Factorisation of A for one layout. */
typedef struct gx_factor {
    gx_solver_kind kind;
    size_t n;                   /* rows */
    /* structured (factor.c): per load P_i = S_iᵀ D_i⁻¹ S_i, 6×6 row-major */
    double *P;
    double *pb;                 /* per load P_i β_i of the current right-hand side (6) */
    double *pg;                 /* the same for gx_factor_solve's (6) */
    unsigned char *ball;        /* per load: P_i has its translation block only */
    double u0[6];               /* K⁻¹ t, t the carrier's right-hand side of the factor pass's b:
                                   q̈_0 − a0 of the solution without friction */
    double K[36], LK[36];       /* carrier's effective inertia and its factor */
    int spec;                   /* pg and tspec hold the first sweep of a refinement step: GX_SPEC_* */
    double tspec[6];
    double dspec[6];            /* GX_SPEC_BACK: δ = q̈_0 − p0 (gx_structured_back) */
    /* dense */
    double *A;                  /* n×n, row-major; lower triangle holds the factor */
    double *hbuf;               /* H and 𝓜₀⁻¹Hᵀ while A is formed: 12 rows */
    size_t cap_hbuf;
    double anorm, rcond, min_pivot, cond;
    int sharpened;              /* structured: cond is Hager's, not only the bound */
    int have_probe;             /* structured: probe holds ‖A⁻¹e_j‖₁ of this factor (unit_probe) */
    double probe;
    double dinv_bound;          /* structured: max_i trace(D_i⁻¹) = max_i trace(P_i) */
    size_t dinv_load;           /* structured: the load i of that maximum */
    size_t cap_P, cap_pb, cap_pg, cap_ball, cap_A;
    double *hv;                 /* Hager's two vectors (rows each), once a solve sharpened */
    size_t cap_hv;
} gx_factor;

/* What the last residual pass saw: r = b − Ax = −(J q̈ + c), with b and x. */
typedef struct gx_resid {
    double bx, rx, rr, bb, xx, viol;
} gx_resid;

/* Channel kinds of a friction joint during a round. */
enum {
    GX_CH_NONE = 0,     /* no such channel (or μ = 0, or r_f = 0 for turning) */
    GX_CH_VELOCITY,     /* slipping, direction of the relative velocity */
    GX_CH_IMPENDING,    /* slipping from rest, direction d of the impending motion */
    GX_CH_STUCK         /* held: extra rows */
};

/* Scratch arrays, grown on demand and kept with the solution between solves.
   Accelerations q are 6 per body, body 0 the carrier, carrier coordinates. */
struct gx_work {
    size_t cap;                 /* loads the arrays are sized for */
    gx_par par;
    size_t cap_rows, cap_fric;  /* rows; loads of the friction arrays */
    size_t cap_ed;              /* rows of lay.ed */
    int fric;                   /* this system has friction: Pf.. are there */
    gx_layout lay;
    gx_factor fac;
    unsigned char *held;
    double *x, *b, *r;          /* rows */
    double *q, *q_before;       /* 6 (n+1) */
    double *xs;                 /* R, M of every joint at x (0 when not held), 6 n */
    gx_resid res;               /* of x */
    double a0f[6];              /* the carrier's free acceleration, friction on it included */
    double f0[6];               /* the friction's wrench on the carrier (a0f = a0 + 𝓜₀⁻¹ f0); both
                                   found by ensure_b (solve.c) */
    int fric_zero;              /* Pf, Qf are all zero (a0f = a0) */
    int b_ideal, b_fric;        /* b is that of no friction (the factor pass leaves it), or of
                                   the current friction (a structured solve does not write b:
                                   ensure_b in solve.c does, when the residual needs it) */
    int have_zero;              /* x, q̈ are the current layout's solution without friction */
    int checked;                /* gx_refine has seen the current x */
    int res_pending;            /* res is not yet that of x: the report pass sums it (gx_refine) */
    int report_next;            /* the report pass follows gx_refine (no friction to iterate) */
    int refine_open;            /* gx_refine left its test to the report's residual (GX_DEFER_MAX) */
    int step_seen;              /* the last such test took a step: the next is not left (GX_DEFER_MAX) */
    int q_stale;                /* a structured friction iteration left q̈ behind x (gx_refine mends it) */
    int dz_valid;               /* dz is min ΔZ at the current x (that iteration's sweep found it) */
    double dz;
    double *dz_body;            /* where the back pass may leave min ΔZ body by body for the report:
                                   the solution's delta_z_by_body, or NULL (not owned) */
    int dz_by_body;             /* dz_body holds it at the current x, and dz is their sum */
    double *Pf, *Qf;            /* friction force / couple on each load at its pole, 3 n */
    double *ph, *uh;            /* structured: each load's response to its unit friction, 6 n */
    int resp_valid;             /* ph, uh are those of the current factor and channels */
    double *dir_v, *dir_w;      /* channel directions, 3 n */
    unsigned char *kind_v, *kind_w;
    double *N;                  /* |R_i| of the last solve, n */
    double *xs_prev;            /* xs of the previous iteration, 6 n */
    double *aa;                 /* Anderson: vectors and differences over the friction joints */
    size_t *fidx;               /* the loads whose channels slip this round */
    size_t cap_aa, cap_fidx;
    double cond;                /* of the current factorisation */
    gx_solver_kind solver;      /* what ran */
    int refinement_steps;
    /* history of the last round */
    int record;
    size_t n_iter, cap_iter;
    size_t hist_n;              /* joints per iteration hist was sized for */
    gx_iteration *iters;
    gx_history_joint *hist;     /* cap_iter × hist_n */
};

/* error.c */
void gx_fail(gx_error *err, gx_code code, const char *pointer, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* model.c: the description -> the solver's model */
void gx_basis_complement(const double *B, int n, double *F, int *nf);
int gx_dual_basis(const double *B, int n, double *D);

/* validate.c */
int gx_validate_def(const gx_system_def *def, gx_error *err);
int gx_validate_velocities(const struct gx_system *sys, gx_error *err);
int gx_sym_eig3(const double *A, double *ev);   /* eigenvalues ascending */

/* assemble.c */
int gx_is_axes(const double (*e)[3]);
void gx_layout_marks(gx_layout *L, const struct gx_system *sys, const unsigned char *held,
                     const unsigned char *stick_v, const unsigned char *stick_w);
size_t gx_layout_load_rest(gx_layout *L, const struct gx_system *sys, size_t i, size_t r);
/* Load i's rows from row r on, by its marks; returns the next free row. The
   structured factor calls it as it goes, so the layout costs no sweep of its
   own. Rows from end on belong to loads laid out elsewhere (another chunk;
   SIZE_MAX: none). Inline for the common case, a held joint whose bases are
   orthonormal and whose friction does not stick (every load of every solve). */
static inline size_t gx_layout_load(gx_layout *L, const struct gx_system *sys, size_t i, size_t r, size_t end)
{
    const gx_load *ld = &sys->loads[i];
    if (!L->held[i] || ld->dual || L->stick_v[i] || L->stick_w[i]) return gx_layout_load_rest(L, sys, i, r);
    /* without loops: both bases whole, Bw's over Bv's unused rows, and past
       the load's own rows (the rows have three to spare: gx_work_reserve)
       where the next load's come after */
    int nt = ld->nv, nr = ld->nw;
    L->off[i] = r;
    if (r + (size_t)nt + 3 <= end) {
        memcpy(L->e[r], ld->Bv, sizeof ld->Bv);
        memcpy(L->e[r + (size_t)nt], ld->Bw, sizeof ld->Bw);
    } else {
        memcpy(L->e[r], ld->Bv, (size_t)nt * sizeof L->e[0]);
        memcpy(L->e[r + (size_t)nt], ld->Bw, (size_t)nr * sizeof L->e[0]);
    }
    L->ntr[i] = (unsigned char)nt;
    L->nro[i] = (unsigned char)nr;
    L->ax[i] = (unsigned char)(((nt == 3 && (ld->axes & GX_AX_V)) ? GX_AX_V : 0) |
                               ((nr == 3 && (ld->axes & GX_AX_W)) ? GX_AX_W : 0));
    return r + (size_t)(nt + nr);
}
size_t gx_layout_rows(gx_layout *L, const struct gx_system *sys);
void gx_apply(const struct gx_system *sys, const gx_layout *L, const double *x, const double *Pf,
              const double *Qf, double *q, double *xs);
void gx_residual(const struct gx_system *sys, const gx_layout *L, const double *q, const double *x,
                 const double *b, double *r, gx_resid *st);
void gx_rhs_rows(const struct gx_system *sys, const gx_layout *L, const double *a0, const double *Pf,
                 const double *Qf, double *b);
void gx_rel_acc(const struct gx_system *sys, size_t i, const double *q, int with_c, double *lin, double *ang);
void gx_reaction_split(const struct gx_system *sys, const gx_layout *L, size_t i, const double *x,
                       double *R, double *M, double *Hv, double *Hw);
void gx_form_dense(const struct gx_system *sys, const gx_layout *L, double *A, double *hbuf);
void gx_load_rows(const struct gx_system *sys, const gx_layout *L, size_t i, double (*g)[6], double (*h)[6]);
double gx_wdot(double inv_m, const double *invI, const double *u, const double *v);

/* The condition estimate's warnings (report.c): above GX_COND_WARN, or where
   the estimated relative error of the answer, estimate × backward error (at
   least ε), exceeds GX_FWD_WARN: below the 1e12 of the contract, double
   precision can still lose more digits than analysts expect. */
#define GX_COND_WARN 1e12
#define GX_FWD_WARN 1e-7
static inline int gx_would_warn(double cond, double berr)
{
    return cond > GX_COND_WARN || cond * (berr > DBL_EPSILON ? berr : DBL_EPSILON) > GX_FWD_WARN;
}

/* factor.c */
int gx_factor_build(gx_factor *F, const struct gx_system *sys, gx_layout *L, gx_solver_kind kind, double *b,
                    gx_error *err);
void gx_factor_solve(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x);
int gx_structured_back(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *Pf,
                       const double *Qf, double *x, double *q, double *xs, double *dz, double *dz_body, int probe,
                       int spec);
void gx_structured_unit_response(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, size_t i,
                                 const double *g, double *ph, double *uh);
void gx_structured_unit_solve(const gx_factor *F, const struct gx_system *sys, double *uh, size_t i0, size_t i1);
void gx_structured_friction(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *N,
                            const double *ph, const double *uh, const double *Pf, const double *Qf, double *x,
                            double *q, double *xs, double *dz);
void gx_structured_refine(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *Pf,
                          const double *Qf, const double *r, double *x, double *q, double *xs, double *dd,
                          double *xx);
void gx_structured_residual(gx_factor *F, const struct gx_system *sys, const gx_layout *L, const double *q,
                            const double *x, const double *b, double *r, gx_resid *st);
double gx_condition_estimate(gx_factor *F, const gx_layout *L);
double gx_condition_sharpen(gx_factor *F, const struct gx_system *sys, const gx_layout *L);
void gx_factor_free(gx_factor *F);

/* solve.c: one configuration */
typedef struct gx_config_result {
    int converged, iterations, rounds;
    gx_friction_method method;
    int warn_cycle, warn_indeterminate, warn_inconsistent, warn_not_converged;
} gx_config_result;

int gx_solve_config(const struct gx_system *sys, struct gx_work *w, const unsigned char *held,
                    gx_config_result *cr, gx_error *err);
int gx_solve_at_friction(const struct gx_system *sys, struct gx_work *w, int check);
void gx_refine(const struct gx_system *sys, struct gx_work *w);
int gx_refine_resume(const struct gx_system *sys, struct gx_work *w);
void gx_friction_forces(const struct gx_system *sys, struct gx_work *w, const double *N);
double gx_min_delta_z(const struct gx_system *sys, const struct gx_work *w, double *by_body);
double gx_carrier_delta_z(const struct gx_system *sys, const double *f0);
void gx_friction_zero(const struct gx_system *sys, struct gx_work *w);
const double *gx_row_wrench_stuck(const struct gx_work *w, size_t i, double *buf);
/* The wrench of all load i's rows, stuck friction rows included: xs unless
   it sticks (inline: the report and min ΔZ ask it of every load). */
static inline const double *gx_row_wrench(const struct gx_work *w, size_t i, double *buf)
{
    const gx_layout *L = &w->lay;
    return L->stick_v[i] || L->stick_w[i] ? gx_row_wrench_stuck(w, i, buf) : w->xs + 6 * i;
}
void gx_joint_friction(const struct gx_system *sys, const struct gx_work *w, size_t i, double *force, double *moment);
void gx_record_iteration(const struct gx_system *sys, struct gx_work *w, int k, int has_rel, double rel);

/* friction.c: the friction iteration of one round */
typedef struct gx_round_result {
    int converged, iterations;
    gx_friction_method method;
    int indeterminate, inconsistent;
} gx_round_result;
int gx_friction_round(const struct gx_system *sys, struct gx_work *w, gx_round_result *rr);
int gx_channels_update(const struct gx_system *sys, struct gx_work *w);
void gx_project(const double *F, int nf, const double *v, double *out);

/* report.c */
double gx_energy_s(const struct gx_system *sys, const double *q);
int gx_work_reserve(struct gx_work *w, const struct gx_system *sys);
/* Asks for transparent huge pages inside a large block (a hint; see work.c). */
void gx_advise_huge(void *p, size_t bytes);
void gx_work_free(struct gx_work *w);

#endif
