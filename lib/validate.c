/* Stage 1: validate a description. Every rule names the field it concerns by
   the JSON pointer it has in a request document, so the C API and the JSON
   codec report the same place. Tolerances are those of request-format.md. */
#include "internal.h"
#include "vec3.h"

#include <stdio.h>
#include <string.h>

#define SYMMETRY_RTOL 1e-9      /* inertia: |I_ij − I_ji| ≤ 1e-9 max|I| */
#define PD_RATIO 1e-12          /* smallest eigenvalue > 1e-12 × largest */
#define ROTATION_TOL 1e-6       /* ‖CCᵀ − E‖_F, |‖q‖ − 1| */
#define AXIS_MIN 1e-12          /* a direction shorter than this is zero */
#define GRAM_MIN 1e-14          /* normalised directions: Gram determinant below this is dependent */

static int all_finite(const double *a, int n)
{
    for (int k = 0; k < n; k++)
        if (!isfinite(a[k])) return 0;
    return 1;
}

/* Eigenvalues of a symmetric 3×3, ascending (closed form, Smith 1961). */
int gx_sym_eig3(const double *A, double *ev)
{
    double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
    if (p1 == 0.0) {
        double d[3] = {A[0], A[4], A[8]};
        for (int i = 0; i < 2; i++)
            for (int j = i + 1; j < 3; j++)
                if (d[j] < d[i]) { double t = d[i]; d[i] = d[j]; d[j] = t; }
        memcpy(ev, d, sizeof d);
        return 0;
    }
    double q = (A[0] + A[4] + A[8]) / 3.0;
    double p2 = (A[0] - q) * (A[0] - q) + (A[4] - q) * (A[4] - q) + (A[8] - q) * (A[8] - q) + 2.0 * p1;
    double p = sqrt(p2 / 6.0);
    double B[9];
    for (int k = 0; k < 9; k++) B[k] = (A[k] - ((k % 4 == 0) ? q : 0.0)) / p;
    double r = m3_det(B) / 2.0;
    if (r < -1.0) r = -1.0;
    if (r > 1.0) r = 1.0;
    double phi = acos(r) / 3.0;
    double e1 = q + 2.0 * p * cos(phi);
    double e3 = q + 2.0 * p * cos(phi + 2.0943951023931957); /* + 2π/3 */
    ev[0] = e3;
    ev[1] = 3.0 * q - e1 - e3;
    ev[2] = e1;
    return 0;
}

#define AT(field) (snprintf(p, sizeof p, "%s" field, at), p)

static int nonfinite(gx_error *err, const char *p)
{
    gx_fail(err, GX_INVALID_REQUEST, p, "%s: numbers must be finite", p);
    return -1;
}

static int check_finite_body(const gx_body_def *b, const char *at, gx_error *err)
{
    char p[GX_POINTER_MAX];
    if (!isfinite(b->mass)) return nonfinite(err, AT("/mass"));
    if (!all_finite(&b->inertia[0][0], 9)) return nonfinite(err, AT("/inertia"));
    if (b->has_angular_velocity && !all_finite(b->angular_velocity, 3)) return nonfinite(err, AT("/angular_velocity"));
    if (b->motion == GX_MOTION_ACTIVE && !(all_finite(b->force, 3) && all_finite(b->moment, 3)))
        return nonfinite(err, AT("/active"));
    if (b->motion == GX_MOTION_FREE_ACCELERATION && !(all_finite(b->linear, 3) && all_finite(b->angular, 3)))
        return nonfinite(err, AT("/free_acceleration"));
    return 0;
}


static int check_inertia(const double (*I)[3], const char *at, gx_error *err)
{
    char p[GX_POINTER_MAX];
    double big = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (fabs(I[i][j]) > big) big = fabs(I[i][j]);
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (fabs(I[i][j] - I[j][i]) > SYMMETRY_RTOL * big) {
                AT("/inertia");
                gx_fail(err, GX_INVALID_PHYSICS, p, "%s is not symmetric (element [%d][%d] %.17g vs [%d][%d] %.17g)",
                        p, i, j, I[i][j], j, i, I[j][i]);
                return -1;
            }
    double S[9], ev[3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) S[3 * i + j] = 0.5 * (I[i][j] + I[j][i]);
    gx_sym_eig3(S, ev);
    if (!(ev[2] > 0.0) || !(ev[0] > PD_RATIO * ev[2])) {
        AT("/inertia");
        gx_fail(err, GX_INVALID_PHYSICS, p,
                "%s is not positive definite (eigenvalues %.6g, %.6g, %.6g; the smallest must exceed 1e-12 x the largest)",
                p, ev[0], ev[1], ev[2]);
        return -1;
    }
    return 0;
}

static int check_body(const gx_body_def *b, const char *at, gx_error *err)
{
    if (check_finite_body(b, at, err)) return -1;
    if (!(b->mass > 0.0)) {
        char p[GX_POINTER_MAX];
        snprintf(p, sizeof p, "%s/mass", at);
        gx_fail(err, GX_INVALID_PHYSICS, p, "%s must be > 0 (got %.17g)", p, b->mass);
        return -1;
    }
    return check_inertia(b->inertia, at, err);
}

/* Pointers are formatted only on failure: validation runs on every request. */
static int check_orientation(const gx_load_def *ld, const char *at, gx_error *err)
{
    char p[GX_POINTER_MAX];
    if (ld->orientation_kind == GX_ORIENTATION_MATRIX) {
        const double *C = &ld->orientation[0][0];
        if (!all_finite(C, 9)) return nonfinite(err, AT("/orientation"));
        double e2 = 0.0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = v3_dot(C + 3 * i, C + 3 * j) - (i == j ? 1.0 : 0.0);
                e2 += s * s;
            }
        if (sqrt(e2) > ROTATION_TOL) {
            gx_fail(err, GX_INVALID_PHYSICS, AT("/orientation"), "%s is not orthonormal (||C C^T - E|| = %.3g > 1e-6)",
                    p, sqrt(e2));
            return -1;
        }
        if (!(m3_det(C) > 0.0)) {
            gx_fail(err, GX_INVALID_PHYSICS, AT("/orientation"), "%s is not a proper rotation (det = %.6g)", p,
                    m3_det(C));
            return -1;
        }
    } else if (ld->orientation_kind == GX_ORIENTATION_QUATERNION) {
        const double *q = ld->quaternion;
        if (!all_finite(q, 4)) return nonfinite(err, AT("/orientation/quaternion"));
        double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (fabs(n - 1.0) > ROTATION_TOL) {
            gx_fail(err, GX_INVALID_PHYSICS, AT("/orientation/quaternion"), "%s must have unit norm to 1e-6 (norm %.17g)",
                    p, n);
            return -1;
        }
    }
    return 0;
}

static int check_directions(const double (*d)[3], int n, const char *p, gx_error *err)
{
    double u[3][3];
    for (int k = 0; k < n; k++) {
        if (!all_finite(d[k], 3)) {
            gx_fail(err, GX_INVALID_REQUEST, p, "%s/%d: numbers must be finite", p, k);
            return -1;
        }
        double len = v3_norm(d[k]);
        if (!(len > AXIS_MIN)) {
            char q[GX_POINTER_MAX];
            snprintf(q, sizeof q, "%s/%d", p, k);
            gx_fail(err, GX_INVALID_PHYSICS, q, "%s is a zero direction", q);
            return -1;
        }
        v3_scale(u[k], 1.0 / len, d[k]);
    }
    double gram = 1.0;
    if (n == 2) {
        double c = v3_dot(u[0], u[1]);
        gram = 1.0 - c * c;
    } else if (n == 3) {
        double det = m3_det(&u[0][0]);
        gram = det * det;
    }
    if (n >= 2 && !(gram > GRAM_MIN)) {
        gx_fail(err, GX_INVALID_PHYSICS, p, "%s: the directions are linearly dependent (Gram determinant %.3g)", p, gram);
        return -1;
    }
    return 0;
}

static int check_joint(const gx_joint_def *j, const char *at, gx_error *err)
{
    char p[GX_POINTER_MAX];
    if ((unsigned)j->type >= GX_JOINT_TYPE_COUNT) {
        gx_fail(err, GX_INVALID_REQUEST, AT("/joint/type"), "%s: unknown joint type", p);
        return -1;
    }
    if (!all_finite(j->pole_load, 3) || !all_finite(j->pole_carrier, 3)) return nonfinite(err, AT("/joint/pole"));
    if (!all_finite(j->relative_velocity, 3)) return nonfinite(err, AT("/joint/relative_velocity"));
    int needs_axis = j->type == GX_JOINT_REVOLUTE || j->type == GX_JOINT_PRISMATIC ||
                     j->type == GX_JOINT_CYLINDRICAL || j->type == GX_JOINT_PLANAR;
    if (needs_axis) {
        if (!j->has_axis) {
            gx_fail(err, GX_INVALID_REQUEST, AT("/joint"), "%s: a %s joint requires \"axis\"", p,
                    gx_joint_type_name(j->type));
            return -1;
        }
        if (!all_finite(j->axis, 3)) return nonfinite(err, AT("/joint/axis"));
        if (!(v3_norm(j->axis) > AXIS_MIN)) {
            gx_fail(err, GX_INVALID_PHYSICS, AT("/joint/axis"), "%s must be nonzero", p);
            return -1;
        }
    }
    if (j->type == GX_JOINT_CUSTOM) {
        if (j->n_translation < 0 || j->n_translation > 3 || j->n_rotation < 0 || j->n_rotation > 3 ||
            j->n_translation + j->n_rotation == 0) {
            gx_fail(err, GX_INVALID_REQUEST, AT("/joint/constrained"), "%s: 0 to 3 directions each, at least one in all",
                    p);
            return -1;
        }
        if (check_directions(j->translation, j->n_translation, AT("/joint/constrained/translation"), err)) return -1;
        if (check_directions(j->rotation, j->n_rotation, AT("/joint/constrained/rotation"), err)) return -1;
    }
    if (j->has_friction) {
        if (!isfinite(j->friction_coefficient) || j->friction_coefficient < 0.0) {
            gx_fail(err, GX_INVALID_PHYSICS, AT("/joint/friction/coefficient"), "%s must be finite and >= 0", p);
            return -1;
        }
        if (!isfinite(j->friction_radius) || j->friction_radius < 0.0) {
            gx_fail(err, GX_INVALID_PHYSICS, AT("/joint/friction/radius"), "%s must be finite and >= 0", p);
            return -1;
        }
    }
    return 0;
}

static int check_options(const gx_options *o, gx_error *err)
{
    if (!isfinite(o->friction_tolerance) || !(o->friction_tolerance > 0.0)) {
        gx_fail(err, GX_INVALID_REQUEST, "/options/friction/tolerance", "/options/friction/tolerance must be > 0");
        return -1;
    }
    if (o->friction_max_iterations < 1 || o->friction_max_iterations > 10000) {
        gx_fail(err, GX_INVALID_REQUEST, "/options/friction/max_iterations",
                "/options/friction/max_iterations must be 1 to 10000");
        return -1;
    }
    if ((unsigned)o->friction_method > GX_FRICTION_FIXED_POINT) {
        gx_fail(err, GX_INVALID_REQUEST, "/options/friction/method", "unknown friction method");
        return -1;
    }
    if ((unsigned)o->solver > GX_SOLVER_STRUCTURED) {
        gx_fail(err, GX_INVALID_REQUEST, "/options/solver", "unknown solver");
        return -1;
    }
    if (o->threads > GX_THREADS_MAX && o->threads != GX_THREADS_AUTO) {
        gx_fail(err, GX_INVALID_REQUEST, "/options/threads", "/options/threads must be 1 to %d or \"auto\"",
                GX_THREADS_MAX);
        return -1;
    }
    if (!o->release_all && o->n_release > 0 && !o->release) {
        gx_fail(err, GX_INVALID_REQUEST, "/options/release", "release names missing");
        return -1;
    }
    for (size_t k = 0; !o->release_all && k < o->n_release; k++) {
        if (!o->release[k] || !o->release[k][0]) {
            char p[64];
            snprintf(p, sizeof p, "/options/release/%zu", k);
            gx_fail(err, GX_INVALID_REQUEST, p, "%s: empty load name", p);
            return -1;
        }
    }
    return 0;
}

static void load_prefix(char *at, size_t i)
{
    char tmp[24];
    int n = 0, k = 7;
    memcpy(at, "/loads/", 7);
    do { tmp[n++] = (char)('0' + i % 10); i /= 10; } while (i);
    while (n) at[k++] = tmp[--n];
    at[k] = '\0';
}

int gx_validate_def(const gx_system_def *def, gx_error *err)
{
    if (!def) {
        gx_fail(err, GX_INVALID_REQUEST, "", "no description");
        return -1;
    }
    if (def->n_loads == 0 || !def->loads) {
        gx_fail(err, GX_INVALID_REQUEST, "/loads", "/loads must hold at least one load");
        return -1;
    }
    if (!all_finite(def->gravity, 3)) {
        gx_fail(err, GX_INVALID_REQUEST, "/gravity", "/gravity: numbers must be finite");
        return -1;
    }
    if (def->carrier.name && !def->carrier.name[0]) {
        gx_fail(err, GX_INVALID_REQUEST, "/carrier/name", "/carrier/name must not be empty");
        return -1;
    }
    if (check_body(&def->carrier, "/carrier", err)) return -1;
    char at[64];
    for (size_t i = 0; i < def->n_loads; i++) {
        const gx_load_def *ld = &def->loads[i];
        load_prefix(at, i);
        if (!ld->body.name || !ld->body.name[0]) {
            char p[80];
            snprintf(p, sizeof p, "%s/name", at);
            gx_fail(err, GX_INVALID_REQUEST, p, "%s: a load needs a non-empty name", p);
            return -1;
        }
        if (check_body(&ld->body, at, err) || check_orientation(ld, at, err) || check_joint(&ld->joint, at, err))
            return -1;
    }
    return check_options(&def->options, err);
}

/* A joint's velocities must lie in its free directions: a component along a
   held direction means the input is not a state of this joint. */
static int check_along(const double *B, int n, const double *v, size_t i, const char *field, const char *what,
                       gx_error *err)
{
    double tol = 1e-9 + 1e-9 * v3_norm(v);
    for (int k = 0; k < n; k++) {
        double c = v3_dot(B + 3 * k, v);
        if (fabs(c) > tol) {
            char p[96];
            snprintf(p, sizeof p, "/loads/%zu%s", i, field);
            gx_fail(err, GX_INVALID_PHYSICS, p,
                    "%s: the %s has a component %.6g along held direction [%.6g, %.6g, %.6g] (tolerance %.3g)", p,
                    what, c, B[3 * k], B[3 * k + 1], B[3 * k + 2], tol);
            return -1;
        }
    }
    return 0;
}

int gx_validate_velocities(const struct gx_system *sys, gx_error *err)
{
    for (size_t i = 0; i < sys->n; i++) {
        const gx_load *ld = &sys->loads[i];
        if (check_along(ld->Bv, ld->nv, ld->vrel, i, "/joint/relative_velocity", "relative velocity", err)) return -1;
        if (check_along(ld->Bw, ld->nw, ld->wrel, i, "/angular_velocity", "relative angular velocity (carrier axes)", err))
            return -1;
    }
    return 0;
}
