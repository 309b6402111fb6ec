/* Small value math for 3-vectors and row-major 3×3 matrices. */
#ifndef GX_VEC3_H
#define GX_VEC3_H

#include <math.h>
#include <string.h>

static inline void v3_set(double *o, const double *a) { o[0] = a[0]; o[1] = a[1]; o[2] = a[2]; }
static inline void v3_zero(double *o) { o[0] = o[1] = o[2] = 0.0; }
static inline double v3_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double v3_norm(const double *a) { return sqrt(v3_dot(a, a)); }
static inline void v3_add(double *o, const double *a, const double *b)
{
    o[0] = a[0] + b[0]; o[1] = a[1] + b[1]; o[2] = a[2] + b[2];
}
static inline void v3_sub(double *o, const double *a, const double *b)
{
    o[0] = a[0] - b[0]; o[1] = a[1] - b[1]; o[2] = a[2] - b[2];
}
static inline void v3_scale(double *o, double s, const double *a)
{
    o[0] = s * a[0]; o[1] = s * a[1]; o[2] = s * a[2];
}
/* o += s a */
static inline void v3_axpy(double *o, double s, const double *a)
{
    o[0] += s * a[0]; o[1] += s * a[1]; o[2] += s * a[2];
}
static inline void v3_cross(double *o, const double *a, const double *b)
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}
static inline int v3_finite(const double *a) { return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]); }
static inline double v3_maxabs(const double *a)
{
    double m = fabs(a[0]);
    if (fabs(a[1]) > m) m = fabs(a[1]);
    if (fabs(a[2]) > m) m = fabs(a[2]);
    return m;
}

/* o = M a */
static inline void m3_mul_v(double *o, const double *M, const double *a)
{
    double x = M[0] * a[0] + M[1] * a[1] + M[2] * a[2];
    double y = M[3] * a[0] + M[4] * a[1] + M[5] * a[2];
    double z = M[6] * a[0] + M[7] * a[1] + M[8] * a[2];
    o[0] = x; o[1] = y; o[2] = z;
}
/* o = Mᵀ a */
static inline void m3t_mul_v(double *o, const double *M, const double *a)
{
    double x = M[0] * a[0] + M[3] * a[1] + M[6] * a[2];
    double y = M[1] * a[0] + M[4] * a[1] + M[7] * a[2];
    double z = M[2] * a[0] + M[5] * a[1] + M[8] * a[2];
    o[0] = x; o[1] = y; o[2] = z;
}
/* o = A B */
static inline void m3_mul(double *o, const double *A, const double *B)
{
    double t[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    memcpy(o, t, sizeof t);
}
static inline void m3_transpose(double *o, const double *A)
{
    double t[9] = {A[0], A[3], A[6], A[1], A[4], A[7], A[2], A[5], A[8]};
    memcpy(o, t, sizeof t);
}
static inline double m3_det(const double *A)
{
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}
/* Inverse by cofactors; the caller has checked the matrix is well away from singular. */
static inline void m3_inverse(double *o, const double *A)
{
    double d = m3_det(A);
    double t[9] = {
        (A[4] * A[8] - A[5] * A[7]) / d, (A[2] * A[7] - A[1] * A[8]) / d, (A[1] * A[5] - A[2] * A[4]) / d,
        (A[5] * A[6] - A[3] * A[8]) / d, (A[0] * A[8] - A[2] * A[6]) / d, (A[2] * A[3] - A[0] * A[5]) / d,
        (A[3] * A[7] - A[4] * A[6]) / d, (A[1] * A[6] - A[0] * A[7]) / d, (A[0] * A[4] - A[1] * A[3]) / d,
    };
    memcpy(o, t, sizeof t);
}

#endif
