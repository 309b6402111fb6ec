/* Private to the library: the validated system, the row layout of one
   configuration, the factorisations and the solver stages. */
#ifndef GX_INTERNAL_H
#define GX_INTERNAL_H

#include "gaussrx.h"
#include <stdarg.h>


/* A load as the solver sees it: everything in carrier coordinates. */
typedef struct gx_load {
    /* hot: read by every pass over the loads (factor, apply, rows) */
    double inv_m;
    double invI[9];             /* inverse inertia, carrier coordinates */
    double rho[3];              /* pole from the load's centre of mass */
    double r0[3];               /* pole from the carrier's centre of mass */
    double a_lin[3], a_ang[3];  /* free accelerations, no friction */
    double cv[3], cw[3];        /* velocity terms c_iv, c_iω of (3.2), (3.3) */
    int nv, nw;                 /* held directions (rows of Bv, Bw) */
    int nfv, nfw;               /* orthonormal bases of the free directions */
    int has_friction;
    gx_joint_type type;
    /* warm: layout, reports, energies */
    double m;
    double I[9];                /* inertia, carrier coordinates */
    double C[9];                /* carrier -> load */
    double w[3];                /* absolute angular velocity */
    double vrel[3];             /* relative velocity of the pole */
    double wrel[3];             /* relative angular velocity, C_iᵀω_i − ω_0 */
    double Bv[9], Bw[9];
    double Fv[9], Fw[9];
    double mu, rf;
    char *name;
} gx_load;

struct gx_system {
    size_t n;
    gx_load *loads;
    char *carrier_name;
    double m0, inv_m0, I0[9], invI0[9], w0[3];
    double a0_lin[3], a0_ang[3];
    gx_options opt;             /* release names resolved into released[] */
    unsigned char *released;    /* per load: 1 when options.release names it */
    size_t n_released;
    int any_friction;
};

/* The rows of J for one configuration: per load, its held rows in the order
   [Bv | Bw | stuck sliding (Fv) | stuck turning (Fw)]. */
typedef struct gx_layout {
    size_t n_loads, n_rows;
    size_t *off;                /* first row of load i */
    unsigned char *held;        /* joint present in this configuration */
    unsigned char *stick_v, *stick_w;
    unsigned char *ntr, *nro;   /* translation rows [Bv | stuck Fv], then rotation rows [Bw | stuck Fw] */
    double (*e)[3];             /* row directions */
} gx_layout;

static inline int lay_rows(const gx_layout *L, size_t i) { return L->ntr[i] + L->nro[i]; }

/* Factorisation of A for one layout. */
typedef struct gx_factor {
    gx_solver_kind kind;
    size_t n;                   /* rows */
    /* structured */
    double *Ld;                 /* per load 6×6 lower Cholesky factor of D_i */
    double K[36], LK[36];       /* carrier's effective inertia and its factor */
    /* dense */
    double *A;                  /* n×n, row-major; lower triangle holds the factor */
    double anorm, rcond, min_pivot, cond;
    double dinv_bound;          /* structured: max_i trace(D_i⁻¹) */
    size_t cap_Ld, cap_A;
} gx_factor;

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
    size_t cap_rows, cap_fric;  /* rows; loads of the friction arrays */
    int fric;                   /* this system has friction: Pf.. are there */
    gx_layout lay;
    gx_factor fac;
    unsigned char *held;
    double *x, *b, *r, *tmp, *tmp2;     /* 6 n */
    double *hbuf;               /* dense only: 72 n */
    size_t cap_hbuf;
    double *q, *af, *dq, *q_before;     /* 6 (n+1) */
    double *Pf, *Qf;            /* friction force / couple on each load at its pole, 3 n */
    double *dir_v, *dir_w;      /* channel directions, 3 n */
    unsigned char *kind_v, *kind_w;
    double *N;                  /* |R_i| of the last solve, n */
    double *xs, *xs_prev;       /* stacked R, M per load, 6 n */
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

/* validate.c */
int gx_validate_def(const gx_system_def *def, gx_error *err);
int gx_validate_velocities(const struct gx_system *sys, gx_error *err);
int gx_sym_eig3(const double *A, double *ev);   /* eigenvalues ascending */

/* assemble.c */
int gx_layout_build(gx_layout *L, const struct gx_system *sys, const unsigned char *held,
                    const unsigned char *stick_v, const unsigned char *stick_w);
void gx_apply_pole_forces(const struct gx_system *sys, const gx_layout *L, const double *x,
                          const double *Pf, const double *Qf, int with_free, double *q);
void gx_rel_acc(const struct gx_system *sys, size_t i, const double *q, int with_c, double *lin, double *ang);
void gx_rows_of(const struct gx_system *sys, const gx_layout *L, const double *q, int with_c, double *out);
void gx_reaction_split(const struct gx_system *sys, const gx_layout *L, size_t i, const double *x,
                       double *R, double *M, double *Hv, double *Hw);
void gx_form_dense(const struct gx_system *sys, const gx_layout *L, double *A, double *hbuf);
void gx_load_rows(const struct gx_system *sys, const gx_layout *L, size_t i, double (*g)[6], double (*h)[6]);
double gx_wdot(double inv_m, const double *invI, const double *u, const double *v);

/* factor.c */
int gx_factor_build(gx_factor *F, const struct gx_system *sys, const gx_layout *L, gx_solver_kind kind,
                    double *hbuf, gx_error *err);
void gx_factor_solve(const gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *x);
double gx_condition_estimate(gx_factor *F, const struct gx_system *sys, const gx_layout *L, double *tmp,
                             double *tmp2);
void gx_factor_free(gx_factor *F);

/* solve.c: one configuration */
typedef struct gx_config_result {
    int converged, iterations, rounds;
    gx_friction_method method;
    int warn_cycle, warn_indeterminate, warn_inconsistent, warn_not_converged;
} gx_config_result;

int gx_solve_config(const struct gx_system *sys, struct gx_work *w, const unsigned char *held,
                    gx_config_result *cr, gx_error *err);
int gx_solve_at_friction(const struct gx_system *sys, struct gx_work *w);
void gx_friction_forces(const struct gx_system *sys, struct gx_work *w, const double *N);
void gx_stack_xs(const struct gx_system *sys, const struct gx_work *w, double *xs);
double gx_min_delta_z(const struct gx_system *sys, struct gx_work *w, double *by_body);
double gx_delta_z_of(const struct gx_system *sys, const double *dq, double *by_body);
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
void gx_work_free(struct gx_work *w);

#endif
