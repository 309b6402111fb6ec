/* The description turned into the solver's model: every vector and inertia
   in carrier coordinates (physics.md §1), the held and free directions of each
   joint (§2) and the free accelerations without friction. */
#include "internal.h"
#include "pole.h"
#include "vec3.h"

#include <float.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void gx_options_default(gx_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->friction_tolerance = 1e-10;
    opt->friction_max_iterations = 100;
    opt->friction_method = GX_FRICTION_ACCELERATED;
    opt->solver = GX_SOLVER_AUTO;
    opt->threads = 1;
}

void gx_load_def_init(gx_load_def *load)
{
    memset(load, 0, sizeof *load);
    load->orientation_kind = GX_ORIENTATION_IDENTITY;
}

void gx_system_def_init(gx_system_def *def)
{
    memset(def, 0, sizeof *def);
    gx_options_default(&def->options);
}

/* Two unit vectors p1, p2 with p1 × p2 = e: the plane normal to e. */
static void perpendicular_pair(const double *e, double *p1, double *p2)
{
    int k = 0;
    for (int j = 1; j < 3; j++)
        if (fabs(e[j]) < fabs(e[k])) k = j;
    double h[3] = {0, 0, 0};
    h[k] = 1.0;
    v3_axpy(h, -v3_dot(h, e), e);
    v3_scale(p1, 1.0 / v3_norm(h), h);
    v3_cross(p2, e, p1);
}

/* Orthonormal basis F of the orthogonal complement of span(rows of B). */
void gx_basis_complement(const double *B, int n, double *F, int *nf)
{
    static const double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (n == 0) {
        memcpy(F, E, sizeof E);
        *nf = 3;
    } else if (n == 1) {
        perpendicular_pair(B, F, F + 3);
        *nf = 2;
    } else if (n == 2) {
        double c[3];
        v3_cross(c, B, B + 3);
        v3_scale(F, 1.0 / v3_norm(c), c);
        *nf = 1;
    } else {
        *nf = 0;
    }
}

static void set_identity(double *B) { static const double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}; memcpy(B, E, sizeof E); }

/* D = (B Bᵀ)⁻¹ B for n ≤ 3 independent rows; returns whether B is orthonormal
   to rounding (then D = B). */
int gx_dual_basis(const double *B, int n, double *D)
{
    double G[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Gi[9], off = 0;
    for (int j = 0; j < n; j++)
        for (int k = 0; k < n; k++) {
            G[3 * j + k] = v3_dot(B + 3 * j, B + 3 * k);
            off = fmax(off, fabs(G[3 * j + k] - (j == k)));
        }
    memcpy(D, B, (size_t)(3 * n) * sizeof *D);
    if (off <= 8 * DBL_EPSILON) return 1;
    if (n == 2) {
        double det = G[0] * G[4] - G[1] * G[3];
        double g[9] = {G[4] / det, -G[1] / det, 0, -G[3] / det, G[0] / det, 0, 0, 0, 1};
        memcpy(Gi, g, sizeof g);
    } else {
        m3_inverse(Gi, G);
    }
    for (int j = 0; j < n; j++) {
        v3_zero(D + 3 * j);
        for (int k = 0; k < n; k++) v3_axpy(D + 3 * j, Gi[3 * j + k], B + 3 * k);
    }
    return 0;
}

static void joint_bases(gx_load *ld, const gx_joint_def *j)
{
    double e[3] = {0, 0, 1};
    if (j->has_axis && v3_norm(j->axis) > 0) v3_scale(e, 1.0 / v3_norm(j->axis), j->axis);
    switch (j->type) {
    case GX_JOINT_FIXED: ld->nv = 3; set_identity(ld->Bv); ld->nw = 3; set_identity(ld->Bw); break;
    case GX_JOINT_SPHERICAL: ld->nv = 3; set_identity(ld->Bv); ld->nw = 0; break;
    case GX_JOINT_REVOLUTE: ld->nv = 3; set_identity(ld->Bv); ld->nw = 2; perpendicular_pair(e, ld->Bw, ld->Bw + 3); break;
    case GX_JOINT_PRISMATIC: ld->nv = 2; perpendicular_pair(e, ld->Bv, ld->Bv + 3); ld->nw = 3; set_identity(ld->Bw); break;
    case GX_JOINT_CYLINDRICAL:
        ld->nv = 2; perpendicular_pair(e, ld->Bv, ld->Bv + 3);
        ld->nw = 2; perpendicular_pair(e, ld->Bw, ld->Bw + 3);
        break;
    case GX_JOINT_PLANAR: ld->nv = 1; v3_set(ld->Bv, e); ld->nw = 3; set_identity(ld->Bw); break;
    case GX_JOINT_CUSTOM:
    default:
        ld->nv = j->n_translation;
        for (int k = 0; k < ld->nv; k++) v3_scale(ld->Bv + 3 * k, 1.0 / v3_norm(j->translation[k]), j->translation[k]);
        ld->nw = j->n_rotation;
        for (int k = 0; k < ld->nw; k++) v3_scale(ld->Bw + 3 * k, 1.0 / v3_norm(j->rotation[k]), j->rotation[k]);
        break;
    }
    int nfv, nfw;
    gx_basis_complement(ld->Bv, ld->nv, ld->Fv, &nfv);
    gx_basis_complement(ld->Bw, ld->nw, ld->Fw, &nfw);
    ld->nfv = (unsigned char)nfv;
    ld->nfw = (unsigned char)nfw;
    double D[9];
    ld->dual = !(gx_dual_basis(ld->Bv, ld->nv, D) && gx_dual_basis(ld->Bw, ld->nw, D));
}

/* Nearest rotation by Newton–Schulz, R ← ½R(3E − RᵀR): quadratic from the
   1e-6 that validation lets through, so three steps reach rounding. */
static void nearest_rotation(double *R, const double *C)
{
    memcpy(R, C, 9 * sizeof *R);
    for (int it = 0; it < 3; it++) {
        double RtR[9], T[9], Rt[9];
        m3_transpose(Rt, R);
        m3_mul(RtR, Rt, R);
        for (int k = 0; k < 9; k++) T[k] = ((k % 4 == 0) ? 3.0 : 0.0) - RtR[k];
        m3_mul(R, R, T);
        for (int k = 0; k < 9; k++) R[k] *= 0.5;
    }
}

/* C = R(q)ᵀ: the quaternion turns load coordinates into carrier coordinates. */
static void quaternion_to_C(double *C, const double *q4)
{
    double n = sqrt(q4[0] * q4[0] + q4[1] * q4[1] + q4[2] * q4[2] + q4[3] * q4[3]);
    double w = q4[0] / n, x = q4[1] / n, y = q4[2] / n, z = q4[3] / n;
    double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                   2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                   2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    m3_transpose(C, R);
}

static void symmetrise(double *S, const double (*I)[3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) S[3 * i + j] = 0.5 * (I[i][j] + I[j][i]);
}

/* Free accelerations in carrier coordinates: V̇_a = F/m + g, ω̇_a = I⁻¹(M − ω×Iω). */
static void free_accelerations(const gx_body_def *b, const double *C, const double *Ic, const double *invIc,
                               const double *w, const double *g, double *lin, double *ang)
{
    if (b->motion == GX_MOTION_FREE_ACCELERATION) {
        m3t_mul_v(lin, C, b->linear);
        m3t_mul_v(ang, C, b->angular);
        return;
    }
    double F[3], M[3], Iw[3], gyro[3];
    m3t_mul_v(F, C, b->force);
    m3t_mul_v(M, C, b->moment);
    v3_scale(lin, 1.0 / b->mass, F);
    v3_add(lin, lin, g);
    m3_mul_v(Iw, Ic, w);
    v3_cross(gyro, w, Iw);
    v3_sub(M, M, gyro);
    m3_mul_v(ang, invIc, M);
}

static void body_inertia(const gx_body_def *b, const double *C, double *Ic, double *invIc)
{
    double S[9], Si[9], Ct[9], T[9];
    symmetrise(S, b->inertia);
    m3_inverse(Si, S);
    m3_transpose(Ct, C);
    m3_mul(T, Ct, S);
    m3_mul(Ic, T, C);
    m3_mul(T, Ct, Si);
    m3_mul(invIc, T, C);
    /* keep them exactly symmetric: the factorisations rely on it */
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++) {
            double a = 0.5 * (Ic[3 * i + j] + Ic[3 * j + i]), c = 0.5 * (invIc[3 * i + j] + invIc[3 * j + i]);
            Ic[3 * i + j] = Ic[3 * j + i] = a;
            invIc[3 * i + j] = invIc[3 * j + i] = c;
        }
}

static void build_load(struct gx_system *sys, gx_load *ld, const gx_load_def *d, const double *g)
{
    static const double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (d->orientation_kind == GX_ORIENTATION_MATRIX) nearest_rotation(ld->C, &d->orientation[0][0]);
    else if (d->orientation_kind == GX_ORIENTATION_QUATERNION) quaternion_to_C(ld->C, d->quaternion);
    else memcpy(ld->C, E, sizeof E);
    ld->type = d->joint.type;
    ld->m = d->body.mass;
    ld->inv_m = 1.0 / d->body.mass;
    body_inertia(&d->body, ld->C, ld->I, ld->invI);
    if (d->body.has_angular_velocity) m3t_mul_v(ld->w, ld->C, d->body.angular_velocity);
    else v3_set(ld->w, sys->w0);
    v3_sub(ld->wrel, ld->w, sys->w0);
    m3t_mul_v(ld->rho, ld->C, d->joint.pole_load);
    v3_set(ld->r0, d->joint.pole_carrier);
    v3_set(ld->vrel, d->joint.relative_velocity);
    free_accelerations(&d->body, ld->C, ld->I, ld->invI, ld->w, g, ld->a_lin, ld->a_ang);
    joint_bases(ld, &d->joint);
    memset(ld->hs, 0, sizeof ld->hs);
    gx_row_abs_sums(ld->r0, ld->Bv, ld->nv, 1, ld->hs);
    gx_row_abs_sums(ld->r0, ld->Bw, ld->nw, 0, ld->hs);
    ld->om = gx_pole_trace(ld);
    ld->axes = (unsigned char)((ld->nv == 3 && gx_is_axes((const double (*)[3])ld->Bv) ? GX_AX_V : 0) |
                               (ld->nw == 3 && gx_is_axes((const double (*)[3])ld->Bw) ? GX_AX_W : 0));
    /* c_iv = ω_i×(ω_i×ρ_i) − ω_0×(ω_0×r_i0) − 2ω_0×v_rel;  c_iω = ω_i×ω_0 */
    double t[3], u[3];
    v3_cross(t, ld->w, ld->rho);
    v3_cross(ld->cv, ld->w, t);
    v3_cross(t, sys->w0, ld->r0);
    v3_cross(u, sys->w0, t);
    v3_sub(ld->cv, ld->cv, u);
    v3_cross(t, sys->w0, ld->vrel);
    v3_axpy(ld->cv, -2.0, t);
    v3_cross(ld->cw, ld->w, sys->w0);
    ld->has_friction = d->joint.has_friction && d->joint.friction_coefficient > 0.0;
    ld->mu = d->joint.has_friction ? d->joint.friction_coefficient : 0.0;
    ld->rf = d->joint.has_friction ? d->joint.friction_radius : 0.0;
}

/* ---- names: open addressing over FNV-1a, so duplicates cost O(L) */

typedef struct name_table {
    size_t cap;
    size_t *slot;   /* body index + 1; 0 empty */
} name_table;

static uint64_t fnv1a(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h;
}

static const char *body_name(const struct gx_system *sys, size_t b)
{
    return b == 0 ? sys->carrier_name : sys->loads[b - 1].name;
}

/* Insert body b; returns the index of an earlier body with that name, or -1. */
static long name_insert(name_table *t, const struct gx_system *sys, size_t b)
{
    const char *s = body_name(sys, b);
    for (size_t k = fnv1a(s) & (t->cap - 1);; k = (k + 1) & (t->cap - 1)) {
        if (!t->slot[k]) { t->slot[k] = b + 1; return -1; }
        if (!strcmp(body_name(sys, t->slot[k] - 1), s)) return (long)(t->slot[k] - 1);
    }
}

static long name_find(const name_table *t, const struct gx_system *sys, const char *s)
{
    for (size_t k = fnv1a(s) & (t->cap - 1);; k = (k + 1) & (t->cap - 1)) {
        if (!t->slot[k]) return -1;
        if (!strcmp(body_name(sys, t->slot[k] - 1), s)) return (long)(t->slot[k] - 1);
    }
}

static int resolve_names(struct gx_system *sys, const gx_options *o, gx_error *err)
{
    name_table t;
    t.cap = 16;
    while (t.cap < 2 * (sys->n + 1)) t.cap <<= 1;
    t.slot = calloc(t.cap, sizeof *t.slot);
    if (!t.slot) { gx_fail(err, GX_INTERNAL, "", "out of memory"); return -1; }
    int rc = 0;
    char p[96];
    for (size_t b = 0; b <= sys->n && !rc; b++) {
        long prev = name_insert(&t, sys, b);
        if (prev >= 0) {
            snprintf(p, sizeof p, "/loads/%zu/name", b - 1);
            gx_fail(err, GX_INVALID_PHYSICS, p, "%s: duplicate name \"%s\" (also %s)", p, body_name(sys, b),
                    prev == 0 ? "the carrier's" : "an earlier load's");
            rc = -1;
        }
    }
    if (!rc && o->release_all) {
        memset(sys->released, 1, sys->n);
        sys->n_released = sys->n;
    }
    for (size_t k = 0; !rc && !o->release_all && k < o->n_release; k++) {
        snprintf(p, sizeof p, "/options/release/%zu", k);
        long b = name_find(&t, sys, o->release[k]);
        if (b <= 0) {
            gx_fail(err, GX_INVALID_PHYSICS, p, "%s: \"%s\" is not the name of a load", p, o->release[k]);
            rc = -1;
        } else if (sys->released[b - 1]) {
            gx_fail(err, GX_INVALID_REQUEST, p, "%s: \"%s\" is listed twice", p, o->release[k]);
            rc = -1;
        } else {
            sys->released[b - 1] = 1;
            sys->n_released++;
        }
    }
    free(t.slot);
    return rc;
}

static char *copy_string(char **cursor, const char *s)
{
    size_t n = strlen(s) + 1;
    char *out = *cursor;
    memcpy(out, s, n);
    *cursor += n;
    return out;
}

static int alloc_system(struct gx_system *sys, const gx_system_def *def)
{
    size_t names = strlen(def->carrier.name ? def->carrier.name : "carrier") + 1;
    for (size_t i = 0; i < def->n_loads; i++) names += strlen(def->loads[i].body.name) + 1;
    sys->n = def->n_loads;
    /* whole cache lines each (gx_load), from a line's start */
    size_t bytes = (def->n_loads ? def->n_loads : 1) * sizeof *sys->loads;
    sys->loads = aligned_alloc(_Alignof(gx_load), bytes);
    if (sys->loads) memset(sys->loads, 0, bytes);
    sys->released = calloc(def->n_loads, 1);
    sys->rows_of = malloc(def->n_loads ? def->n_loads : 1);
    sys->carrier_name = malloc(names);
    gx_advise_huge(sys->loads, def->n_loads * sizeof *sys->loads);
    return sys->loads && sys->released && sys->rows_of && sys->carrier_name ? 0 : -1;
}

gx_system *gx_system_new(const gx_system_def *def, gx_error *err)
{
    gx_error_clear(err);
    if (gx_validate_def(def, err)) return NULL;
    struct gx_system *sys = calloc(1, sizeof *sys);
    if (!sys || alloc_system(sys, def)) {
        gx_system_free(sys);
        gx_fail(err, GX_INTERNAL, "", "out of memory");
        return NULL;
    }
    char *cursor = sys->carrier_name;
    copy_string(&cursor, def->carrier.name ? def->carrier.name : "carrier");
    static const double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    sys->m0 = def->carrier.mass;
    sys->inv_m0 = 1.0 / def->carrier.mass;
    body_inertia(&def->carrier, E, sys->I0, sys->invI0);
    if (def->carrier.has_angular_velocity) v3_set(sys->w0, def->carrier.angular_velocity);
    free_accelerations(&def->carrier, E, sys->I0, sys->invI0, sys->w0, def->gravity, sys->a0, sys->a0 + 3);
    for (size_t i = 0; i < sys->n; i++) {
        sys->loads[i].name = copy_string(&cursor, def->loads[i].body.name);
        build_load(sys, &sys->loads[i], &def->loads[i], def->gravity);
        const gx_load *ld = &sys->loads[i];
        sys->any_friction |= ld->has_friction;
        sys->any_dual |= ld->dual;
        size_t held = (size_t)(ld->nv + ld->nw);
        sys->rows_of[i] = (unsigned char)(held | (unsigned)ld->nfv << 3 | (unsigned)ld->nfw << 5);
        sys->base_rows += held;
        sys->max_rows += held + (ld->has_friction ? (size_t)(ld->nfv + ld->nfw) : 0);
    }
    sys->prefetch_n = sys->n >= GX_PREFETCH_MIN ? sys->n : 0;
    sys->opt = def->options;
    sys->opt.release = NULL;
    sys->opt.n_release = 0;
    if (gx_validate_velocities(sys, err) || resolve_names(sys, &def->options, err)) {
        gx_system_free(sys);
        return NULL;
    }
    return sys;
}

void gx_system_free(gx_system *sys)
{
    if (!sys) return;
    free(sys->loads);
    free(sys->released);
    free(sys->rows_of);
    free(sys->carrier_name);
    free(sys);
}

size_t gx_system_load_count(const gx_system *sys) { return sys ? sys->n : 0; }

const char *gx_system_body_name(const gx_system *sys, size_t body)
{
    if (!sys || body > sys->n) return NULL;
    return body_name(sys, body);
}
