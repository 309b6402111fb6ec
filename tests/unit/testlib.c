/* testlib — the unit tests' shared helpers (see testlib.h). Written from
   physics.md and request-format.md; the library is used only through
   gaussrx.h. */
#include "testlib.h"

#include <lapacke.h>
#undef I /* <complex.h>, from lapacke.h */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- assertions */

void tl_assert_close(double got, double want, double rtol, double atol, const char *label, const char *file,
                     int line)
{
    double diff = fabs(got - want), tol = atol + rtol * fabs(want);
    if (!(diff <= tol)) {
        print_error("%s: got %.17g, want %.17g (|diff| %.17g > tol %.17g = %.3g + %.3g x |want|)\n", label, got,
                    want, diff, tol, atol, rtol);
        _fail(file, line);
    }
}

void tl_assert_vec_close(const double *got, const double *want, int n, double rtol, double atol, const char *label,
                         const char *file, int line)
{
    double scale = 0.0;
    for (int k = 0; k < n; k++)
        if (fabs(want[k]) > scale) scale = fabs(want[k]);
    double tol = atol + rtol * scale;
    for (int k = 0; k < n; k++) {
        double diff = fabs(got[k] - want[k]);
        if (!(diff <= tol)) {
            print_error("%s[%d]: got %.17g, want %.17g (|diff| %.17g > tol %.17g = %.3g + %.3g x %.17g)\n", label, k,
                        got[k], want[k], diff, tol, atol, rtol, scale);
            _fail(file, line);
        }
    }
}

void tl_assert_finite(const double *v, size_t n, const char *label, const char *file, int line)
{
    for (size_t k = 0; k < n; k++)
        if (!isfinite(v[k])) {
            print_error("%s[%zu] is not finite (%.17g)\n", label, k, v[k]);
            _fail(file, line);
        }
}

/* ---------------------------------------------------------------- PRNG */

void tl_rng_seed(tl_rng *r, uint64_t seed) { r->s = seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull; }

uint64_t tl_rng_u64(tl_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double tl_uniform01(tl_rng *r) { return (double)(tl_rng_u64(r) >> 11) * 0x1.0p-53; }

double tl_uniform(tl_rng *r, double lo, double hi) { return lo + (hi - lo) * tl_uniform01(r); }

double tl_log_uniform(tl_rng *r, double lo, double hi) { return exp(tl_uniform(r, log(lo), log(hi))); }

double tl_normal(tl_rng *r)
{
    double u = tl_uniform01(r), v = tl_uniform01(r);
    return sqrt(-2.0 * log(1.0 - u)) * cos(6.283185307179586 * v);
}

int tl_int(tl_rng *r, int lo, int hi) { return lo + (int)(tl_rng_u64(r) % (uint64_t)(hi - lo + 1)); }

void tl_gaussian_vector(tl_rng *r, double scale, double v[3])
{
    for (int k = 0; k < 3; k++) v[k] = scale * tl_normal(r);
}

void tl_unit_vector(tl_rng *r, double v[3])
{
    double n;
    do {
        tl_gaussian_vector(r, 1.0, v);
        n = tl_norm(v);
    } while (n < 1e-3);
    for (int k = 0; k < 3; k++) v[k] /= n;
}

void tl_random_quaternion(tl_rng *r, double q[4])
{
    double n;
    do {
        n = 0.0;
        for (int k = 0; k < 4; k++) {
            q[k] = tl_normal(r);
            n += q[k] * q[k];
        }
        n = sqrt(n);
    } while (n < 1e-3);
    for (int k = 0; k < 4; k++) q[k] /= n;
}

void tl_random_rotation(tl_rng *r, double R[3][3])
{
    double q[4];
    tl_random_quaternion(r, q);
    tl_quat_to_R(R, q);
}

/* ---------------------------------------------------------------- 3-vector / 3×3 math */

double tl_dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double tl_norm(const double a[3]) { return sqrt(tl_dot(a, a)); }

void tl_cross(double out[3], const double a[3], const double b[3])
{
    double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, t, sizeof t);
}

void tl_mat_vec_(double out[3], const double A[3][3], const double v[3])
{
    double t[3];
    for (int i = 0; i < 3; i++) t[i] = A[i][0] * v[0] + A[i][1] * v[1] + A[i][2] * v[2];
    memcpy(out, t, sizeof t);
}

void tl_matT_vec_(double out[3], const double A[3][3], const double v[3])
{
    double t[3];
    for (int i = 0; i < 3; i++) t[i] = A[0][i] * v[0] + A[1][i] * v[1] + A[2][i] * v[2];
    memcpy(out, t, sizeof t);
}

void tl_mat_mul_(double out[3][3], const double A[3][3], const double B[3][3])
{
    double t[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) t[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    memcpy(out, t, sizeof t);
}

void tl_transpose_(double out[3][3], const double A[3][3])
{
    double t[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) t[i][j] = A[j][i];
    memcpy(out, t, sizeof t);
}

void tl_mat_inverse_(double out[3][3], const double A[3][3])
{
    double c[3][3];
    c[0][0] = A[1][1] * A[2][2] - A[1][2] * A[2][1];
    c[0][1] = A[0][2] * A[2][1] - A[0][1] * A[2][2];
    c[0][2] = A[0][1] * A[1][2] - A[0][2] * A[1][1];
    c[1][0] = A[1][2] * A[2][0] - A[1][0] * A[2][2];
    c[1][1] = A[0][0] * A[2][2] - A[0][2] * A[2][0];
    c[1][2] = A[0][2] * A[1][0] - A[0][0] * A[1][2];
    c[2][0] = A[1][0] * A[2][1] - A[1][1] * A[2][0];
    c[2][1] = A[0][1] * A[2][0] - A[0][0] * A[2][1];
    c[2][2] = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    double det = A[0][0] * c[0][0] + A[0][1] * c[1][0] + A[0][2] * c[2][0];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[i][j] = c[i][j] / det;
}

void tl_skew(double out[3][3], const double a[3])
{
    out[0][0] = 0; out[0][1] = -a[2]; out[0][2] = a[1];
    out[1][0] = a[2]; out[1][1] = 0; out[1][2] = -a[0];
    out[2][0] = -a[1]; out[2][1] = a[0]; out[2][2] = 0;
}

void tl_quat_to_R(double R[3][3], const double q4[4])
{
    double n = sqrt(q4[0] * q4[0] + q4[1] * q4[1] + q4[2] * q4[2] + q4[3] * q4[3]);
    double w = q4[0] / n, x = q4[1] / n, y = q4[2] / n, z = q4[3] / n;
    R[0][0] = 1 - 2 * (y * y + z * z); R[0][1] = 2 * (x * y - w * z); R[0][2] = 2 * (x * z + w * y);
    R[1][0] = 2 * (x * y + w * z); R[1][1] = 1 - 2 * (x * x + z * z); R[1][2] = 2 * (y * z - w * x);
    R[2][0] = 2 * (x * z - w * y); R[2][1] = 2 * (y * z + w * x); R[2][2] = 1 - 2 * (x * x + y * y);
}

void tl_load_C(const gx_load_def *ld, double C[3][3])
{
    if (ld->orientation_kind == GX_ORIENTATION_MATRIX) {
        memcpy(C, ld->orientation, 9 * sizeof(double));
    } else if (ld->orientation_kind == GX_ORIENTATION_QUATERNION) {
        double R[3][3];
        tl_quat_to_R(R, ld->quaternion);
        tl_transpose(C, R);
    } else {
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) C[i][j] = i == j ? 1.0 : 0.0;
    }
}

double tl_maxabs(const double *v, size_t n)
{
    double m = 0.0;
    for (size_t k = 0; k < n; k++)
        if (fabs(v[k]) > m) m = fabs(v[k]);
    return m;
}

/* ---------------------------------------------------------------- held directions (the tests' own) */

static void normalise(double v[3])
{
    double n = tl_norm(v);
    for (int k = 0; k < 3; k++) v[k] /= n;
}

/* A fixed rotation for joints that hold all three directions: the tests' basis
   is deliberately not the coordinate axes. */
static void odd_basis(double (*B)[3])
{
    static const double q[4] = {0.8, 0.2, -0.4, 0.4};   /* unit: .64+.04+.16+.16 */
    double R[3][3];
    tl_quat_to_R(R, q);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) B[i][j] = R[i][j];
}

/* p1, p2 orthonormal, both ⊥ e (unit), p1 × p2 = e. */
static void perp_pair(const double e[3], double p1[3], double p2[3])
{
    double a[3] = {0, 0, 0};
    if (fabs(e[0]) < 0.8) a[0] = 1.0;
    else a[1] = 1.0;
    tl_cross(p1, e, a);
    normalise(p1);
    tl_cross(p2, e, p1);
    normalise(p2);
}

/* Rows d[0..n-1] (independent): orthonormal rows of their span by modified
   Gram–Schmidt, twice. */
static void orthonormalise(const double (*d)[3], int n, double (*B)[3])
{
    for (int k = 0; k < n; k++) {
        memcpy(B[k], d[k], sizeof B[k]);
        normalise(B[k]);
        for (int pass = 0; pass < 2; pass++)
            for (int l = 0; l < k; l++) {
                double s = tl_dot(B[k], B[l]);
                for (int c = 0; c < 3; c++) B[k][c] -= s * B[l][c];
            }
        normalise(B[k]);
    }
}

/* F: orthonormal rows of the complement of the span of the n orthonormal rows of B. */
static void complement(const double (*B)[3], int n, double (*F)[3])
{
    if (n == 0) {
        odd_basis(F);
    } else if (n == 1) {
        perp_pair(B[0], F[0], F[1]);
    } else if (n == 2) {
        tl_cross(F[0], B[0], B[1]);
        normalise(F[0]);
    }
}

void tl_held_directions(const gx_joint_def *j, tl_held *h)
{
    memset(h, 0, sizeof *h);
    double e[3] = {0, 0, 1}, p1[3], p2[3];
    if (j->type != GX_JOINT_CUSTOM && tl_norm(j->axis) > 0) {
        memcpy(e, j->axis, sizeof e);
        normalise(e);
    }
    perp_pair(e, p1, p2);
    switch (j->type) {
    case GX_JOINT_FIXED:
        h->nv = 3; odd_basis(h->Bv);
        h->nw = 3; odd_basis(h->Bw);
        break;
    case GX_JOINT_SPHERICAL:
        h->nv = 3; odd_basis(h->Bv);
        h->nw = 0;
        break;
    case GX_JOINT_REVOLUTE:
        h->nv = 3; odd_basis(h->Bv);
        h->nw = 2; memcpy(h->Bw[0], p1, sizeof p1); memcpy(h->Bw[1], p2, sizeof p2);
        break;
    case GX_JOINT_PRISMATIC:
        h->nv = 2; memcpy(h->Bv[0], p1, sizeof p1); memcpy(h->Bv[1], p2, sizeof p2);
        h->nw = 3; odd_basis(h->Bw);
        break;
    case GX_JOINT_CYLINDRICAL:
        h->nv = 2; memcpy(h->Bv[0], p1, sizeof p1); memcpy(h->Bv[1], p2, sizeof p2);
        h->nw = 2; memcpy(h->Bw[0], p1, sizeof p1); memcpy(h->Bw[1], p2, sizeof p2);
        break;
    case GX_JOINT_PLANAR:
        h->nv = 1; memcpy(h->Bv[0], e, sizeof e);
        h->nw = 3; odd_basis(h->Bw);
        break;
    case GX_JOINT_CUSTOM:
    default:
        h->nv = j->n_translation;
        orthonormalise(j->translation, h->nv, h->Bv);
        h->nw = j->n_rotation;
        orthonormalise(j->rotation, h->nw, h->Bw);
        break;
    }
    h->nfv = 3 - h->nv;
    h->nfw = 3 - h->nw;
    complement(TL_CM(h->Bv), h->nv, h->Fv);
    complement(TL_CM(h->Bw), h->nw, h->Fw);
}

/* ---------------------------------------------------------------- random systems */

void tl_system_opts_default(tl_system_opts *o)
{
    memset(o, 0, sizeof *o);
    o->joint_types = TL_ALL_JOINTS;
    o->p_default_omega = 0.25;
    o->p_free_acceleration = 0.25;
    o->p_friction = 0.0;
    o->max_omega = 0.0;   /* 2 rad/s, 100 with extreme */
}

#define TL_NAME_MAX 32

/* One block: the loads, then their names. */
static gx_load_def *alloc_loads(size_t L)
{
    gx_load_def *loads = calloc(1, L * sizeof *loads + L * TL_NAME_MAX);
    if (!loads) {
        fprintf(stderr, "testlib: out of memory for %zu loads\n", L);
        abort();
    }
    return loads;
}

static char *name_slot(gx_load_def *loads, size_t L, size_t i) { return (char *)(loads + L) + i * TL_NAME_MAX; }

void tl_system_def_free(gx_system_def *def)
{
    free(def->loads);
    def->loads = NULL;
    def->n_loads = 0;
}

void tl_scale_carrier(gx_system_def *def, double f)
{
    def->carrier.mass *= f;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) def->carrier.inertia[a][b] *= f;
}

void tl_system_def_copy(gx_system_def *dst, const gx_system_def *src)
{
    *dst = *src;
    dst->loads = alloc_loads(src->n_loads);
    memcpy(dst->loads, src->loads, src->n_loads * sizeof *src->loads);
    for (size_t i = 0; i < src->n_loads; i++) {
        char *s = name_slot(dst->loads, src->n_loads, i);
        snprintf(s, TL_NAME_MAX, "%s", src->loads[i].body.name);
        dst->loads[i].body.name = s;
    }
}

/* Inertia of a box of the given mass, rotated in its own axes half the time;
   extreme: scaled to a random magnitude 1e-9..1e12 kg·m². */
static void random_inertia(tl_rng *r, double m, int extreme, double (*I)[3])
{
    double a = tl_uniform(r, 0.2, 3.0), b = tl_uniform(r, 0.2, 3.0), c = tl_uniform(r, 0.2, 3.0);
    double d[3] = {m / 12.0 * (b * b + c * c), m / 12.0 * (a * a + c * c), m / 12.0 * (a * a + b * b)};
    if (extreme) {
        double s = tl_log_uniform(r, 1e-9, 1e12) / d[0];
        for (int k = 0; k < 3; k++) d[k] *= s;
    }
    memset(I, 0, 9 * sizeof(double));
    if (tl_uniform01(r) < 0.5) {
        for (int k = 0; k < 3; k++) I[k][k] = d[k];
        return;
    }
    double R[3][3];
    tl_random_rotation(r, R);
    for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++) {
            double s = 0.0;
            for (int k = 0; k < 3; k++) s += R[i][k] * d[k] * R[j][k];
            I[i][j] = I[j][i] = s;
        }
}

static void random_motion(tl_rng *r, const tl_system_opts *o, gx_body_def *b)
{
    double tr = (b->inertia[0][0] + b->inertia[1][1] + b->inertia[2][2]) / 3.0;
    if (tl_uniform01(r) < o->p_free_acceleration) {
        b->motion = GX_MOTION_FREE_ACCELERATION;
        tl_gaussian_vector(r, 5.0, b->linear);
        tl_gaussian_vector(r, 2.0, b->angular);
    } else {
        b->motion = GX_MOTION_ACTIVE;
        tl_gaussian_vector(r, 5.0 * b->mass, b->force);
        tl_gaussian_vector(r, 2.0 * tr, b->moment);
    }
}

/* n independent directions (rows, not normalised), sometimes orthogonal,
   sometimes not (Gram determinant of the normalised rows ≥ 0.05). */
static void random_directions(tl_rng *r, int n, double (*d)[3])
{
    if (n == 0) return;
    if (tl_uniform01(r) < 0.35) {
        double R[3][3];
        tl_random_rotation(r, R);
        for (int k = 0; k < n; k++)
            for (int c = 0; c < 3; c++) d[k][c] = R[k][c];
    } else {
        for (;;) {
            double u[3][3];
            for (int k = 0; k < n; k++) tl_unit_vector(r, u[k]);
            double gram = 1.0;
            if (n == 2) {
                double c = tl_dot(u[0], u[1]);
                gram = 1.0 - c * c;
            } else if (n == 3) {
                double x[3];
                tl_cross(x, u[1], u[2]);
                double det = tl_dot(u[0], x);
                gram = det * det;
            }
            if (gram >= 0.05) {
                memcpy(d, u, (size_t)n * sizeof u[0]);
                break;
            }
        }
    }
    for (int k = 0; k < n; k++) {
        double s = tl_uniform(r, 0.3, 3.0);
        for (int c = 0; c < 3; c++) d[k][c] *= s;
    }
}

void tl_random_system(uint64_t seed, size_t L, const tl_system_opts *opts, gx_system_def *out)
{
    tl_system_opts o;
    if (opts) o = *opts;
    else tl_system_opts_default(&o);
    if (!o.joint_types) o.joint_types = TL_ALL_JOINTS;
    double max_omega = o.max_omega > 0 ? o.max_omega : o.extreme ? 100.0 : 2.0;

    tl_rng r;
    tl_rng_seed(&r, seed);
    gx_system_def_init(out);

    int types[GX_JOINT_TYPE_COUNT], ntypes = 0;
    for (int t = 0; t < GX_JOINT_TYPE_COUNT; t++)
        if (o.joint_types & TL_JOINT_BIT(t)) types[ntypes++] = t;
    int first = tl_int(&r, 0, ntypes - 1);

    /* carrier */
    gx_body_def *c = &out->carrier;
    c->name = NULL;
    c->mass = tl_log_uniform(&r, 1.0, 1e3);
    random_inertia(&r, c->mass, o.extreme, c->inertia);
    double w0[3] = {0, 0, 0};
    if (!o.no_rotation && tl_uniform01(&r) < 0.85) {
        double u[3];
        tl_unit_vector(&r, u);
        double s = tl_uniform(&r, 0.0, max_omega);
        for (int k = 0; k < 3; k++) w0[k] = s * u[k];
    }
    c->has_angular_velocity = (w0[0] != 0 || w0[1] != 0 || w0[2] != 0) || tl_uniform01(&r) < 0.5;
    memcpy(c->angular_velocity, w0, sizeof w0);
    random_motion(&r, &o, c);

    if (!o.no_gravity) {
        double u[3];
        tl_unit_vector(&r, u);
        double s = tl_uniform(&r, 0.0, 10.0);
        for (int k = 0; k < 3; k++) out->gravity[k] = s * u[k];
    }

    out->n_loads = L;
    out->loads = alloc_loads(L);
    for (size_t i = 0; i < L; i++) {
        gx_load_def *ld = &out->loads[i];
        gx_load_def_init(ld);
        char *name = name_slot(out->loads, L, i);
        snprintf(name, TL_NAME_MAX, "load%zu", i);
        ld->body.name = name;

        /* body */
        ld->body.mass = o.extreme ? c->mass * pow(10.0, tl_uniform(&r, -9.0, 9.0)) : tl_log_uniform(&r, 1.0, 1e3);
        random_inertia(&r, ld->body.mass, o.extreme, ld->body.inertia);

        /* orientation */
        double u = tl_uniform01(&r), q[4];
        tl_random_quaternion(&r, q);
        if (u < 0.2) {
            ld->orientation_kind = GX_ORIENTATION_IDENTITY;
        } else if (u < 0.6) {
            double R[3][3];
            tl_quat_to_R(R, q);
            ld->orientation_kind = GX_ORIENTATION_MATRIX;
            tl_transpose(ld->orientation, R);
        } else {
            ld->orientation_kind = GX_ORIENTATION_QUATERNION;
            memcpy(ld->quaternion, q, sizeof q);
        }
        double C[3][3];
        tl_load_C(ld, C);

        /* joint */
        gx_joint_def *j = &ld->joint;
        j->type = (gx_joint_type)types[((size_t)first + i) % (size_t)ntypes];
        tl_gaussian_vector(&r, 1.0, j->pole_load);
        tl_gaussian_vector(&r, 2.0, j->pole_carrier);
        if (j->type == GX_JOINT_REVOLUTE || j->type == GX_JOINT_PRISMATIC || j->type == GX_JOINT_CYLINDRICAL ||
            j->type == GX_JOINT_PLANAR) {
            double e[3];
            tl_unit_vector(&r, e);
            double s = tl_uniform(&r, 0.5, 2.0);
            j->has_axis = 1;
            for (int k = 0; k < 3; k++) j->axis[k] = s * e[k];
        } else if (j->type == GX_JOINT_CUSTOM) {
            do {
                j->n_translation = tl_int(&r, 0, 3);
                j->n_rotation = tl_int(&r, 0, 3);
            } while (j->n_translation + j->n_rotation == 0);
            random_directions(&r, j->n_translation, j->translation);
            random_directions(&r, j->n_rotation, j->rotation);
        }
        tl_held h;
        tl_held_directions(j, &h);

        /* velocities consistent with the joint: the relative angular velocity
           C_iᵀω_i − ω_0 only in the free rotational directions, or the default */
        if (tl_uniform01(&r) < o.p_default_omega) {
            ld->body.has_angular_velocity = 0;
        } else {
            double wc[3] = {w0[0], w0[1], w0[2]};
            if (!o.no_rotation && !o.no_relative_velocity)
                for (int k = 0; k < h.nfw; k++) {
                    double s = tl_uniform(&r, -0.5, 0.5) * max_omega;
                    for (int cc = 0; cc < 3; cc++) wc[cc] += s * h.Fw[k][cc];
                }
            ld->body.has_angular_velocity = 1;
            tl_mat_vec(ld->body.angular_velocity, C, wc);
        }
        if (!o.no_relative_velocity)
            for (int k = 0; k < h.nfv; k++) {
                double s = tl_uniform(&r, -2.0, 2.0);
                for (int cc = 0; cc < 3; cc++) j->relative_velocity[cc] += s * h.Fv[k][cc];
            }

        random_motion(&r, &o, &ld->body);

        if (o.p_friction > 0 && tl_uniform01(&r) < o.p_friction) {
            j->has_friction = 1;
            j->friction_coefficient = tl_uniform(&r, 0.0, 0.5);
            j->friction_radius = tl_uniform01(&r) < 0.5 ? 0.0 : tl_uniform(&r, 0.0, 0.3);
        }
    }
}

/* ---------------------------------------------------------------- the model */

static void free_accelerations(const gx_body_def *b, const double C[3][3], const tl_body *m, const double g[3],
                               double lin[3], double ang[3])
{
    if (b->motion == GX_MOTION_FREE_ACCELERATION) {
        tl_matT_vec(lin, C, b->linear);
        tl_matT_vec(ang, C, b->angular);
        return;
    }
    double F[3], M[3], Iw[3], gyro[3];
    tl_matT_vec(F, C, b->force);
    tl_matT_vec(M, C, b->moment);
    for (int k = 0; k < 3; k++) lin[k] = F[k] / b->mass + g[k];
    tl_mat_vec(Iw, m->inertia, m->w);
    tl_cross(gyro, m->w, Iw);
    for (int k = 0; k < 3; k++) M[k] -= gyro[k];
    tl_mat_vec(ang, m->inv_inertia, M);
}

static void body_model(tl_body *m, const gx_body_def *b, const double C[3][3], const double w0[3])
{
    double S[3][3], Ct[3][3], T[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) S[i][j] = 0.5 * (b->inertia[i][j] + b->inertia[j][i]);
    m->m = b->mass;
    memcpy(m->C, C, sizeof m->C);
    tl_transpose(Ct, C);
    tl_mat_mul(T, Ct, S);
    tl_mat_mul(m->inertia, T, C);
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++) m->inertia[i][j] = m->inertia[j][i] = 0.5 * (m->inertia[i][j] + m->inertia[j][i]);
    tl_mat_inverse(m->inv_inertia, m->inertia);
    if (b->has_angular_velocity) tl_matT_vec(m->w, C, b->angular_velocity);
    else memcpy(m->w, w0, sizeof m->w);
}

void tl_model_build(tl_model *m, const gx_system_def *def)
{
    static const double E[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const double zero[3] = {0, 0, 0};
    m->n = def->n_loads;
    m->body = calloc(m->n + 1, sizeof *m->body);
    m->joint = calloc(m->n, sizeof *m->joint);
    if (!m->body || !m->joint) abort();
    tl_body *c = &m->body[0];
    body_model(c, &def->carrier, E, zero);
    free_accelerations(&def->carrier, E, c, def->gravity, c->a_lin, c->a_ang);
    m->rows = 0;
    for (size_t i = 0; i < m->n; i++) {
        const gx_load_def *ld = &def->loads[i];
        tl_body *b = &m->body[1 + i];
        tl_joint *j = &m->joint[i];
        double C[3][3];
        tl_load_C(ld, C);
        body_model(b, &ld->body, TL_CM(C), c->w);
        free_accelerations(&ld->body, TL_CM(C), b, def->gravity, b->a_lin, b->a_ang);
        tl_matT_vec(j->rho, C, ld->joint.pole_load);
        memcpy(j->r0, ld->joint.pole_carrier, sizeof j->r0);
        memcpy(j->vrel, ld->joint.relative_velocity, sizeof j->vrel);
        /* c_iv = ω_i×(ω_i×ρ_i) − ω_0×(ω_0×r_i0) − 2ω_0×v_rel;  c_iω = ω_i×ω_0 */
        double t[3], u[3], v[3];
        tl_cross(t, b->w, j->rho);
        tl_cross(u, b->w, t);
        tl_cross(t, c->w, j->r0);
        tl_cross(v, c->w, t);
        tl_cross(t, c->w, j->vrel);
        for (int k = 0; k < 3; k++) j->cv[k] = u[k] - v[k] - 2.0 * t[k];
        tl_cross(j->cw, b->w, c->w);
        tl_held_directions(&ld->joint, &j->held);
        m->rows += (size_t)(j->held.nv + j->held.nw);
    }
}

void tl_model_free(tl_model *m)
{
    free(m->body);
    free(m->joint);
    m->body = NULL;
    m->joint = NULL;
}

void tl_model_jacobian(const tl_model *m, double **Jout, double **cout)
{
    size_t nq = 6 * (m->n + 1);
    double *J = calloc(m->rows * nq + 1, sizeof *J);
    double *c = calloc(m->rows + 1, sizeof *c);
    if (!J || !c) abort();
    size_t row = 0;
    for (size_t i = 0; i < m->n; i++) {
        const tl_joint *jt = &m->joint[i];
        size_t li = 6 * (1 + i);
        for (int k = 0; k < jt->held.nv; k++, row++) {
            const double *e = jt->held.Bv[k];
            double *Jr = J + row * nq;
            /* eᵀ[V̇_i − ρ̃ ω̇_i − V̇_0 + r̃_0 ω̇_0]: −e·(ρ × ω̇_i) = (ρ × e)·ω̇_i and
               e·(r_0 × ω̇_0) = (e × r_0)·ω̇_0 */
            double re[3], er0[3];
            tl_cross(re, jt->rho, e);
            tl_cross(er0, e, jt->r0);
            for (int a = 0; a < 3; a++) {
                Jr[li + a] = e[a];
                Jr[li + 3 + a] = re[a];
                Jr[a] = -e[a];
                Jr[3 + a] = er0[a];
            }
            c[row] = tl_dot(e, jt->cv);
        }
        for (int k = 0; k < jt->held.nw; k++, row++) {
            const double *e = jt->held.Bw[k];
            double *Jr = J + row * nq;
            for (int a = 0; a < 3; a++) {
                Jr[li + 3 + a] = e[a];
                Jr[3 + a] = -e[a];
            }
            c[row] = tl_dot(e, jt->cw);
        }
    }
    *Jout = J;
    *cout = c;
}

double tl_delta_z(const tl_model *m, const double *q, double *by_body)
{
    double total = 0.0;
    for (size_t b = 0; b <= m->n; b++) {
        const tl_body *B = &m->body[b];
        double dv[3], dw[3], Idw[3];
        for (int k = 0; k < 3; k++) {
            dv[k] = B->a_lin[k] - q[6 * b + k];
            dw[k] = B->a_ang[k] - q[6 * b + 3 + k];
        }
        tl_mat_vec(Idw, B->inertia, dw);
        double z = 0.5 * (B->m * tl_dot(dv, dv) + tl_dot(dw, Idw));
        if (by_body) by_body[b] = z;
        total += z;
    }
    return total;
}

void tl_solution_q(const tl_model *m, const gx_solution *sol, double *q)
{
    memcpy(q, sol->accelerations.carrier.linear, 3 * sizeof *q);
    memcpy(q + 3, sol->accelerations.carrier.angular, 3 * sizeof *q);
    for (size_t i = 0; i < m->n; i++) {
        const tl_body *B = &m->body[1 + i];
        tl_matT_vec(q + 6 * (1 + i), B->C, sol->accelerations.loads[i].linear);
        tl_matT_vec(q + 6 * (1 + i) + 3, B->C, sol->accelerations.loads[i].angular);
    }
}

/* ---------------------------------------------------------------- the KKT route */

int tl_kkt_solve(const tl_model *m, double *q, double *lambda, double *R, double *Mc)
{
    size_t nq = 6 * (m->n + 1), nr = m->rows, N = nq + nr;
    double *J, *c;
    tl_model_jacobian(m, &J, &c);
    /* Symmetric scaling: unknowns q = S y (S = diag M^{-1/2}), λ = T μ, with T making
       the rows of J S of unit size; equations scaled by S and T alike. The scaled
       system [S M S, −S Jᵀ T; T J S, 0] is well balanced even at extreme mass ratios. */
    double *K = calloc(N * N, sizeof *K), *LU = calloc(N * N, sizeof *LU);
    double *rhs = calloc(N, sizeof *rhs), *x = calloc(N, sizeof *x), *d = calloc(N, sizeof *d);
    double *s = calloc(N, sizeof *s);
    lapack_int *ipiv = calloc(N, sizeof *ipiv);
    if (!K || !LU || !rhs || !x || !d || !s || !ipiv) abort();
    double *Mfull = calloc(nq * nq, sizeof *Mfull);
    double *ma = calloc(nq, sizeof *ma);
    if (!Mfull || !ma) abort();
    for (size_t b = 0; b <= m->n; b++) {
        const tl_body *B = &m->body[b];
        size_t o = 6 * b;
        for (int k = 0; k < 3; k++) Mfull[(o + k) * nq + o + k] = B->m;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) Mfull[(o + 3 + i) * nq + o + 3 + j] = B->inertia[i][j];
        for (int k = 0; k < 3; k++) {
            ma[o + k] = B->m * B->a_lin[k];
            ma[o + 3 + k] = B->inertia[k][0] * B->a_ang[0] + B->inertia[k][1] * B->a_ang[1] + B->inertia[k][2] * B->a_ang[2];
        }
    }
    for (size_t k = 0; k < nq; k++) s[k] = 1.0 / sqrt(Mfull[k * nq + k]);
    for (size_t r = 0; r < nr; r++) {
        double big = 0.0;
        for (size_t k = 0; k < nq; k++) {
            double v = fabs(J[r * nq + k] * s[k]);
            if (v > big) big = v;
        }
        s[nq + r] = 1.0 / big;
    }
    for (size_t i = 0; i < nq; i++)
        for (size_t j = 0; j < nq; j++) K[i * N + j] = s[i] * Mfull[i * nq + j] * s[j];
    for (size_t r = 0; r < nr; r++)
        for (size_t k = 0; k < nq; k++) {
            double v = s[nq + r] * J[r * nq + k] * s[k];
            K[(nq + r) * N + k] = v;
            K[k * N + nq + r] = -v;
        }
    for (size_t k = 0; k < nq; k++) rhs[k] = s[k] * ma[k];
    for (size_t r = 0; r < nr; r++) rhs[nq + r] = -s[nq + r] * c[r];

    memcpy(LU, K, N * N * sizeof *K);
    memcpy(x, rhs, N * sizeof *x);
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)N, 1, LU, (lapack_int)N, ipiv, x, 1);
    if (info == 0) {
        /* two steps of refinement, residual in long double */
        for (int it = 0; it < 2; it++) {
            for (size_t i = 0; i < N; i++) {
                long double acc = rhs[i];
                for (size_t j = 0; j < N; j++) acc -= (long double)K[i * N + j] * x[j];
                d[i] = (double)acc;
            }
            LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)N, 1, LU, (lapack_int)N, ipiv, d, 1);
            for (size_t i = 0; i < N; i++) x[i] += d[i];
        }
        for (size_t k = 0; k < nq; k++) q[k] = s[k] * x[k];
        size_t row = 0;
        for (size_t i = 0; i < m->n; i++) {
            const tl_held *h = &m->joint[i].held;
            double Ri[3] = {0, 0, 0}, Mi[3] = {0, 0, 0};
            for (int k = 0; k < h->nv; k++, row++) {
                double l = s[nq + row] * x[nq + row];
                if (lambda) lambda[row] = l;
                for (int a = 0; a < 3; a++) Ri[a] += l * h->Bv[k][a];
            }
            for (int k = 0; k < h->nw; k++, row++) {
                double l = s[nq + row] * x[nq + row];
                if (lambda) lambda[row] = l;
                for (int a = 0; a < 3; a++) Mi[a] += l * h->Bw[k][a];
            }
            if (R) memcpy(R + 3 * i, Ri, sizeof Ri);
            if (Mc) memcpy(Mc + 3 * i, Mi, sizeof Mi);
        }
    }
    free(J); free(c); free(K); free(LU); free(rhs); free(x); free(d); free(s); free(ipiv); free(Mfull); free(ma);
    return (int)info;
}

/* ---------------------------------------------------------------- library shorthands */

gx_system *tl_system_new_ok(const gx_system_def *def)
{
    gx_error err;
    gx_error_clear(&err);
    gx_system *sys = gx_system_new(def, &err);
    if (!sys) fail_msg("gx_system_new: %s: %s (at \"%s\")", gx_code_name(err.code), err.message, err.pointer);
    return sys;
}

void tl_solve_ok(const gx_system *sys, gx_solution *sol)
{
    gx_error err;
    gx_error_clear(&err);
    gx_code rc = gx_solve(sys, sol, &err);
    if (rc != GX_OK) fail_msg("gx_solve: %s: %s (at \"%s\")", gx_code_name(rc), err.message, err.pointer);
}

int tl_has_warning(const gx_solution *sol, const char *code)
{
    for (size_t k = 0; k < sol->n_warnings; k++)
        if (!strcmp(sol->warnings[k].code, code)) return 1;
    return 0;
}
