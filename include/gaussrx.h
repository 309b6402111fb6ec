/*
 * gaussrx — joint reactions of a carrier-plus-loads system by Gauss's principle
 * of least constraint (A. P. Leutin, J. Appl. Math. Mech. 68 (2004) 785–791).
 *
 * One public header. Ownership, once:
 *  - *_def structs are plain data filled by the caller; strings in them are
 *    borrowed and only read during gx_system_new().
 *  - gx_system_new() copies what it needs: the def may be freed right after.
 *    A gx_system is immutable; any number of threads may solve it at once.
 *  - gx_solution is owned by the caller (gx_solution_new / gx_solution_free);
 *    gx_solve() fills it, reusing its memory from one solve to the next. Every
 *    pointer inside it belongs to it and is valid until the next gx_solve() on
 *    it or gx_solution_free().
 *  - Every function that can fail takes a gx_error * (NULL allowed) and fills it
 *    on failure; the first error wins.
 *
 * Units SI (kg, m, s, N, N·m, rad). Frames as ../shared/design/request-format.md:
 * a body's own quantities in its own axes, joint geometry in carrier axes, the
 * pole on the load in load axes. C_i (orientation) takes carrier coordinates to
 * load coordinates.
 */
#ifndef GAUSSRX_H
#define GAUSSRX_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GX_VERSION "0.1.0"

/* ---------------------------------------------------------------- errors */

/* XX(enum suffix, wire name, HTTP status) */
#define GX_ERROR_MAP(XX)                                  \
    XX(OK, "ok", 200)                                     \
    XX(MALFORMED_JSON, "malformed_json", 400)             \
    XX(INVALID_REQUEST, "invalid_request", 422)           \
    XX(INVALID_PHYSICS, "invalid_physics", 422)           \
    XX(ILL_CONDITIONED, "ill_conditioned", 422)           \
    XX(TOO_LARGE, "too_large", 413)                       \
    XX(UNSUPPORTED_MEDIA_TYPE, "unsupported_media_type", 415) \
    XX(NOT_FOUND, "not_found", 404)                       \
    XX(METHOD_NOT_ALLOWED, "method_not_allowed", 405)     \
    XX(OVERLOADED, "overloaded", 503)                     \
    XX(INTERNAL, "internal", 500)

typedef enum gx_code {
#define GX_XX_ENUM(e, name, http) GX_##e,
    GX_ERROR_MAP(GX_XX_ENUM)
#undef GX_XX_ENUM
    GX_CODE_COUNT
} gx_code;

#define GX_MESSAGE_MAX 256
#define GX_POINTER_MAX 256

typedef struct gx_error {
    gx_code code;                   /* GX_OK when nothing went wrong */
    char message[GX_MESSAGE_MAX];
    char pointer[GX_POINTER_MAX];   /* JSON pointer (RFC 6901) of the offending input, "" if none */
    int line, column;               /* malformed_json only (1-based); 0 otherwise */
} gx_error;

const char *gx_code_name(gx_code code);   /* "invalid_physics", ... */
int gx_code_http_status(gx_code code);    /* 422, ... */
void gx_error_clear(gx_error *err);

/* ---------------------------------------------------------------- description */

typedef enum gx_joint_type {
    GX_JOINT_FIXED,
    GX_JOINT_SPHERICAL,
    GX_JOINT_REVOLUTE,
    GX_JOINT_PRISMATIC,
    GX_JOINT_CYLINDRICAL,
    GX_JOINT_PLANAR,
    GX_JOINT_CUSTOM,
    GX_JOINT_TYPE_COUNT
} gx_joint_type;

const char *gx_joint_type_name(gx_joint_type t);   /* "spherical", ... */

typedef enum gx_motion_kind {
    GX_MOTION_ACTIVE,             /* force and moment given: free accelerations derived */
    GX_MOTION_FREE_ACCELERATION   /* free accelerations given as they are (no gravity) */
} gx_motion_kind;

typedef struct gx_body_def {
    const char *name;           /* loads: required, non-empty; carrier: NULL means "carrier" */
    double mass;                /* kg, > 0 */
    double inertia[3][3];       /* kg·m² about the centre of mass, own axes; symmetric PD */
    int has_angular_velocity;   /* 0: carrier 0, load the carrier's (no relative turning) */
    double angular_velocity[3]; /* absolute, own axes, rad/s */
    gx_motion_kind motion;
    double force[3];            /* N, own axes, about the centre of mass (GX_MOTION_ACTIVE) */
    double moment[3];           /* N·m, own axes */
    double linear[3];           /* m/s², own axes (GX_MOTION_FREE_ACCELERATION) */
    double angular[3];          /* rad/s², own axes */
} gx_body_def;

typedef enum gx_orientation_kind {
    GX_ORIENTATION_IDENTITY,
    GX_ORIENTATION_MATRIX,      /* C_i: carrier axes -> load axes, ‖CCᵀ−E‖_F ≤ 1e-6, det > 0 */
    GX_ORIENTATION_QUATERNION   /* [w,x,y,z], load -> carrier (Hamilton); C_i = R(q)ᵀ; |‖q‖−1| ≤ 1e-6 */
} gx_orientation_kind;

typedef struct gx_joint_def {
    gx_joint_type type;
    double pole_load[3];        /* pole S_i from the load's centre of mass, load axes (m) */
    double pole_carrier[3];     /* pole S_i from the carrier's centre of mass, carrier axes (m) */
    int has_axis;
    double axis[3];             /* carrier axes; revolute, prismatic, cylindrical, planar */
    int n_translation;          /* custom: 0..3 held translation directions (carrier axes) */
    double translation[3][3];
    int n_rotation;             /* custom: 0..3 held rotation directions (carrier axes) */
    double rotation[3][3];
    double relative_velocity[3];/* pole relative to the carrier, carrier axes (m/s) */
    int has_friction;
    double friction_coefficient;/* μ ≥ 0 */
    double friction_radius;     /* r_f ≥ 0 (m); 0: no turning friction */
} gx_joint_def;

typedef struct gx_load_def {
    gx_body_def body;
    gx_orientation_kind orientation_kind;
    double orientation[3][3];   /* GX_ORIENTATION_MATRIX */
    double quaternion[4];       /* GX_ORIENTATION_QUATERNION */
    gx_joint_def joint;
} gx_load_def;

typedef enum gx_friction_method {
    GX_FRICTION_ACCELERATED,    /* Anderson mixing on the paper's fixed point (default) */
    GX_FRICTION_FIXED_POINT     /* the paper's plain iteration */
} gx_friction_method;

const char *gx_friction_method_name(gx_friction_method m);

typedef enum gx_solver_kind {
    GX_SOLVER_AUTO,
    GX_SOLVER_DENSE,            /* LAPACK Cholesky of the formed A */
    GX_SOLVER_STRUCTURED        /* O(L): loads eliminated through the carrier; never forms A */
} gx_solver_kind;

const char *gx_solver_name(gx_solver_kind s);

#define GX_THREADS_AUTO 0xffffffffu
#define GX_THREADS_MAX 64

typedef struct gx_options {
    double friction_tolerance;      /* > 0; default 1e-10 */
    int friction_max_iterations;    /* 1..10000; default 100 */
    gx_friction_method friction_method;
    gx_solver_kind solver;
    int include_matrix;             /* return A and b */
    /* Threads one structured solve may share its sweeps over the loads with:
       1 (default) or 0 the caller's alone; GX_THREADS_AUTO as many as the CPUs
       this process may use (counted once, at the first solve that asks);
       at most GX_THREADS_MAX. Systems under 256 loads solve on
       the caller's thread.
       The answers are the same to the bit whatever the number. Workers start
       at the first solve that uses them and stay with the gx_solution, idle,
       until gx_solution_free(). */
    unsigned threads;
    int release_all;                /* release every joint */
    size_t n_release;               /* or these loads (borrowed names) */
    const char *const *release;
} gx_options;

void gx_options_default(gx_options *opt);

typedef struct gx_system_def {
    gx_body_def carrier;
    size_t n_loads;             /* ≥ 1 */
    gx_load_def *loads;
    double gravity[3];          /* carrier axes, m/s²; added to bodies given by `active` */
    gx_options options;
} gx_system_def;

/* Zero the def and set the documented defaults (options, identity orientation). */
void gx_system_def_init(gx_system_def *def);
void gx_load_def_init(gx_load_def *load);

typedef struct gx_system gx_system;

/* Validate and copy. NULL with err filled (invalid_request / invalid_physics and
   the pointer of the field, as in the JSON request) when the description is bad. */
gx_system *gx_system_new(const gx_system_def *def, gx_error *err);
void gx_system_free(gx_system *sys);
size_t gx_system_load_count(const gx_system *sys);
const char *gx_system_body_name(const gx_system *sys, size_t body); /* 0 carrier, 1+i load i */

/* ---------------------------------------------------------------- solution */

typedef enum gx_friction_state { GX_STATE_NONE, GX_STATE_SLIP, GX_STATE_STICK } gx_friction_state;

const char *gx_friction_state_name(gx_friction_state s);

typedef struct gx_joint_result {
    size_t load;                      /* load index */
    gx_joint_type type;
    double force[3], moment[3];       /* R_i, M_i of the carrier on the load, carrier axes */
    double force_load_axes[3], moment_load_axes[3];
    int n_translation, n_rotation;    /* columns of B_v, B_ω */
    /* the unit directions used (rows, carrier axes); they point into the
       gx_system, valid while it lives */
    const double (*basis_translation)[3];
    const double (*basis_rotation)[3];
    double multipliers_translation[3];/* λ_iv, λ_iω along that basis */
    double multipliers_rotation[3];
    gx_friction_state state, slide, turn;
    double friction_force[3];         /* on the load, carrier axes: sliding friction or holding force */
    double friction_moment[3];        /* turning friction or holding moment */
} gx_joint_result;

typedef struct gx_body_motion {
    double linear[3];                 /* actual accelerations, own axes */
    double angular[3];
} gx_body_motion;

typedef struct gx_motion {
    gx_body_motion carrier;
    gx_body_motion *loads;            /* n_loads */
} gx_motion;

typedef struct gx_history_joint {
    double force[3], moment[3];
    double friction_force[3], friction_moment[3];
} gx_history_joint;

typedef struct gx_iteration {
    int iteration;                    /* 0: the ideal joints */
    int has_relative_change;          /* 0 for iteration 0 */
    double relative_change;
    double min_delta_z;
    gx_history_joint *joints;         /* n_joints of the configuration, in joint order */
} gx_iteration;

typedef struct gx_friction_report {
    int active;                       /* some joint has friction */
    int converged;
    gx_friction_method method;        /* whichever ran */
    int iterations;
    int rounds;                       /* stick/slip rounds */
    size_t n_history;
    gx_iteration *history;            /* of the last round */
} gx_friction_report;

typedef struct gx_warning {
    char code[32];
    char message[GX_MESSAGE_MAX];
    char pointer[GX_POINTER_MAX];
} gx_warning;

typedef struct gx_diagnostics {
    int constraint_rows;              /* held rows, stuck friction channels included */
    double half_b_Ainv_b;
    double half_x_A_x;
    double residual;                  /* ‖Ax − b‖ / ‖b‖ (‖Ax − b‖ when b = 0) */
    double constraint_violation;      /* max |J q̈ + c| */
    double condition_estimate;        /* dense: LAPACK dpocon (1-norm); structured: an O(L) bound, see README */
    double backward_error;            /* ‖Ax − b‖ / (‖A‖‖x‖ + ‖b‖) */
    double smallest_pivot;            /* smallest Cholesky pivot (diagonal of L) */
    gx_solver_kind solver;            /* dense or structured: what ran */
    int refinement_steps;
    int threads;                      /* the threads the sweeps over the loads ran on (options.threads) */
} gx_diagnostics;

typedef struct gx_relative_pole {
    size_t load;
    double linear[3], angular[3];     /* carrier axes */
} gx_relative_pole;

typedef struct gx_separation {
    size_t n_released;
    size_t *released;                 /* load indices */
    gx_motion accelerations_after;
    size_t n_joints_after;
    gx_joint_result *joints_after;    /* the joints still held */
    gx_friction_report friction_after;
    double delta_s, energy_before, energy_after;
    double min_delta_z_before, min_delta_z_after;
    gx_relative_pole *relative;       /* n_released */
} gx_separation;

typedef struct gx_solution {
    size_t n_joints;
    gx_joint_result *joints;
    gx_motion accelerations;
    double min_delta_z;               /* Σ by_body */
    double *delta_z_by_body;          /* 1 + n_loads: [0] carrier, [1+i] load i */
    gx_friction_report friction;
    int has_separation;
    gx_separation separation;         /* its arrays exist once a release has been solved */
    size_t n_warnings;
    gx_warning *warnings;
    gx_diagnostics diagnostics;
    size_t matrix_n;                  /* options.include_matrix: A (row-major n×n) and b */
    double *matrix_A, *matrix_b;
    struct gx_work *work_;            /* private */
} gx_solution;

gx_solution *gx_solution_new(void);
void gx_solution_free(gx_solution *sol);

/* Solve. Returns GX_OK or the error code (also in err). Never leaves NaN in sol. */
gx_code gx_solve(const gx_system *sys, gx_solution *sol, gx_error *err);

/* ---------------------------------------------------------------- JSON codec */

typedef struct gx_limits {
    size_t max_loads;                 /* more loads: too_large; 0 = no limit */
    unsigned max_threads;             /* options.threads above it ("auto": the CPUs) is lowered to
                                         it; 0 = 1, every solve on its caller's thread */
} gx_limits;

/* Decode a request document (request-format.md) and validate it. */
gx_system *gx_decode(const char *json, size_t len, const gx_limits *lim, gx_error *err);

/* A parsed batch document {"cases": [...]}: cases decode independently, and
   concurrently from several threads (distinct or not). */
typedef struct gx_batch gx_batch;
gx_batch *gx_batch_parse(const char *json, size_t len, gx_error *err);
/* The same, a large batch (1 MiB and more) parsed on up to threads threads
   (this one included): the same cases, the same errors. */
gx_batch *gx_batch_parse_threads(const char *json, size_t len, unsigned threads, gx_error *err);
size_t gx_batch_count(const gx_batch *b);
gx_system *gx_batch_decode_case(const gx_batch *b, size_t i, const gx_limits *lim, gx_error *err);
void gx_batch_free(gx_batch *b);

/* Growable output buffer. */
typedef struct gx_buf {
    char *data;
    size_t len, cap;
} gx_buf;
int gx_buf_reserve(gx_buf *b, size_t extra);   /* 0 ok, -1 out of memory */
int gx_buf_append(gx_buf *b, const char *s, size_t n);
void gx_buf_free(gx_buf *b);

/* Append the JSON of a solution (response-format.md) or an error. index ≥ 0 adds
   "index" (batch items). pretty: indent by two spaces. 0 ok, -1 out of memory. */
int gx_encode_solution(const gx_system *sys, const gx_solution *sol, long index, int pretty, gx_buf *out);
int gx_encode_error(const gx_error *err, long index, int pretty, gx_buf *out);

/* Append a double the way the codec writes it: shortest-ish text that reads
   back to the same double. Returns characters written (at most 32). */
int gx_format_double(double v, char *out);

typedef struct gx_request_stats {
    size_t n_loads;
    int friction_iterations;
    uint64_t decode_ns, solve_ns, encode_ns;
} gx_request_stats;

/* Decode, solve and encode one request: the solution or the error JSON is
   appended to out. Returns the HTTP status (200, 400, 413, 422, 500). */
int gx_solve_json(const char *json, size_t len, const gx_limits *lim, int pretty,
                  gx_buf *out, gx_solution *scratch, gx_request_stats *stats);

/* The same for one case of a parsed batch (index added to the item). */
int gx_solve_batch_case(const gx_batch *b, size_t i, const gx_limits *lim, gx_buf *out,
                        gx_solution *scratch, gx_request_stats *stats);

#ifdef __cplusplus
}
#endif

#endif /* GAUSSRX_H */
