/* Doubles as JSON text that reads back to the same double, without printf.
 *
 * The digits are the shortest decimal that rounds back to the double (under
 * round-to-nearest-even reading, as strtod does), and among the shortest the
 * closest to it: the Schubfach algorithm (R. Giulietti, "The Schubfach way to
 * render doubles", 2020; the formulation with round-to-odd products follows
 * A. Bolz's public-domain C++ port). One 64×128-bit product per boundary,
 * no loop over digits, no 64-bit division but by constants. The powers of ten
 * come from tools/gen_pow10.py (exact rational arithmetic).
 *
 * Integral doubles below 2^53 (1.0, 990000.0, ...) skip all that: their
 * digits are the integer's.
 *
 * Layout: positional for 1e-5 ≤ |v| < 1e17 ("0.00012", "123456.0"), else
 * d.ddde±x; integral values keep a ".0" so that they read as reals. */
#include "internal.h"
#include "pow10.h"

#include <math.h>
#include <string.h>

/* GCC and clang have the 128-bit product; __extension__ keeps -Wpedantic quiet. */
__extension__ typedef unsigned __int128 u128;

#define HIDDEN_BIT 0x0010000000000000ull
#define SIGNIFICAND_MASK 0x000FFFFFFFFFFFFFull

static const uint64_t pow10_u64[20] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull,
                                       10000000ull, 100000000ull, 1000000000ull, 10000000000ull,
                                       100000000000ull, 1000000000000ull, 10000000000000ull,
                                       100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                                       100000000000000000ull, 1000000000000000000ull,
                                       10000000000000000000ull};

static const char DIGITS2[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                 "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                 "8081828384858687888990919293949596979899";

/* floor(x / 2^n) for negative x too (no implementation-defined shift). */
static inline int floor_shift(int x, int n) { return x >= 0 ? x >> n : -((-x + (1 << n) - 1) >> n); }

/* floor(log10(2^e)) for |e| ≤ 1650, floor(log10(3/4 · 2^e)), floor(log2(10^e)). */
static inline int floor_log10_pow2(int e) { return floor_shift(e * 1262611, 22); }
static inline int floor_log10_three_quarters_pow2(int e) { return floor_shift(e * 1262611 - 524031, 22); }
static inline int floor_log2_pow10(int e) { return floor_shift(e * 1741647, 19); }

/* The upper 64 bits of g · cp / 2^64 (g 128 bits), rounded to odd: the lowest
   bit is set when anything below was cut off. */
static inline uint64_t round_to_odd(const uint64_t g[2], uint64_t cp)
{
    u128 x = (u128)g[1] * cp;
    u128 y = (u128)g[0] * cp + (uint64_t)(x >> 64);
    uint64_t y1 = (uint64_t)(y >> 64), y0 = (uint64_t)y;
    return y1 | (y0 > 1);
}

/* A positive finite double c · 2^q as the decimal s · 10^k (s < 10^17). */
static uint64_t schubfach(uint64_t bits, int *k_out)
{
    uint64_t fraction = bits & SIGNIFICAND_MASK;
    int be = (int)(bits >> 52) & 0x7FF;
    uint64_t c;
    int q;
    if (be) { c = fraction | HIDDEN_BIT; q = be - 1075; }
    else { c = fraction; q = -1074; }
    int even = (c & 1) == 0;
    int closer = fraction == 0 && be > 1;   /* the double below is half as far */
    uint64_t cbl = 4 * c - 2 + (uint64_t)closer, cb = 4 * c, cbr = 4 * c + 2;
    int k = closer ? floor_log10_three_quarters_pow2(q) : floor_log10_pow2(q);
    int h = q + floor_log2_pow10(-k) + 1;   /* 1 ≤ h ≤ 4 */
    const uint64_t *g = gx_pow10[-k - GX_POW10_K_MIN];
    uint64_t vbl = round_to_odd(g, cbl << h), vb = round_to_odd(g, cb << h), vbr = round_to_odd(g, cbr << h);
    uint64_t lower = vbl + !even, upper = vbr - !even;
    uint64_t s = vb / 4;
    if (s >= 10) {   /* one digit fewer, if one of its neighbours is inside */
        uint64_t sp = s / 10;
        int up_in = lower <= 40 * sp, wp_in = 40 * sp + 40 <= upper;
        if (up_in != wp_in) { *k_out = k + 1; return sp + (uint64_t)wp_in; }
    }
    int u_in = lower <= 4 * s, w_in = 4 * s + 4 <= upper;
    if (u_in != w_in) { *k_out = k; return s + (uint64_t)w_in; }
    uint64_t mid = 4 * s + 2;   /* both inside: the closer, ties to even */
    *k_out = k;
    return s + (uint64_t)(vb > mid || (vb == mid && (s & 1)));
}

static inline int digit_count(uint64_t v)   /* v > 0 */
{
    int t = ((64 - __builtin_clzll(v)) * 1233) >> 12;   /* floor or one under log10 */
    return t + (v >= pow10_u64[t]);
}

/* Exactly 8 digits of n < 10^8 at p: two halves of 4, each two pairs
   (x * 5243) >> 19 == x / 100 for x < 43699. */
static inline void write_8(char *p, uint32_t n)
{
    uint32_t hi = n / 10000, lo = n - hi * 10000;
    uint32_t h1 = (hi * 5243) >> 19, l1 = (lo * 5243) >> 19;
    memcpy(p, DIGITS2 + 2 * h1, 2);
    memcpy(p + 2, DIGITS2 + 2 * (hi - 100 * h1), 2);
    memcpy(p + 4, DIGITS2 + 2 * l1, 2);
    memcpy(p + 6, DIGITS2 + 2 * (lo - 100 * l1), 2);
}

/* The n decimal digits of 0 < v < 10^17, at the end of tmp: their start. */
static inline const char *digits(char tmp[24], uint64_t v, int n)
{
    char *end = tmp + 24;
    if (v < 100) {
        memcpy(end - 2, DIGITS2 + 2 * v, 2);
        return end - n;
    }
    uint64_t hi = v / 100000000;
    write_8(end - 8, (uint32_t)(v - hi * 100000000));
    if (hi) {
        uint64_t top = hi / 100000000;   /* < 10 */
        write_8(end - 16, (uint32_t)(hi - top * 100000000));
        end[-17] = (char)('0' + top);
    }
    return end - n;
}

static int write_exponent(char *out, int e)
{
    int k = 0;
    out[k++] = 'e';
    if (e < 0) { out[k++] = '-'; e = -e; }
    else out[k++] = '+';
    if (e >= 100) { out[k++] = (char)('0' + e / 100); e %= 100; out[k++] = (char)('0' + e / 10); }
    else if (e >= 10) out[k++] = (char)('0' + e / 10);
    out[k++] = (char)('0' + e % 10);
    return k;
}

/* s · 10^K (s without trailing zeros) as decimal text, NUL-terminated. */
static int layout(uint64_t s, int K, char *out)
{
    char tmp[24];
    int len = digit_count(s);
    const char *dig = digits(tmp, s, len);
    int kk = len + K;   /* 10^(kk-1) ≤ v < 10^kk */
    int k = 0;
    if (kk > 0 && kk <= 17) {
        if (K >= 0) {
            memcpy(out, dig, (size_t)len);
            k = len;
            for (int i = 0; i < K; i++) out[k++] = '0';
            out[k++] = '.';
            out[k++] = '0';
        } else {
            memcpy(out, dig, (size_t)kk);
            out[kk] = '.';
            memcpy(out + kk + 1, dig + kk, (size_t)(len - kk));
            k = len + 1;
        }
    } else if (kk <= 0 && kk > -5) {
        out[k++] = '0';
        out[k++] = '.';
        for (int i = 0; i < -kk; i++) out[k++] = '0';
        memcpy(out + k, dig, (size_t)len);
        k += len;
    } else {
        out[k++] = dig[0];
        if (len > 1) {
            out[k++] = '.';
            memcpy(out + k, dig + 1, (size_t)(len - 1));
            k += len - 1;
        }
        k += write_exponent(out + k, kk - 1);
    }
    out[k] = '\0';
    return k;
}

int gx_format_double(double v, char *out)
{
    if (!isfinite(v)) {   /* never reported (gx_solve checks); a safe token if it were */
        memcpy(out, "0.0", 4);
        return 3;
    }
    int k = 0;
    if (signbit(v)) { out[k++] = '-'; v = -v; }
    if (v < 9007199254740992.0) {   /* 2^53: integral values are their own digits */
        uint64_t n = (uint64_t)v;
        if ((double)n == v) {
            if (n == 0) { memcpy(out + k, "0.0", 4); return k + 3; }
            char tmp[24];
            int len = digit_count(n);
            memcpy(out + k, digits(tmp, n, len), (size_t)len);
            memcpy(out + k + len, ".0", 3);
            return k + len + 2;
        }
    }
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    int K;
    uint64_t s = schubfach(bits, &K);
    if (s % 10 == 0) {   /* the shortest digits may still end in zeros */
        while (s % 100000000 == 0) { s /= 100000000; K += 8; }
        if (s % 10000 == 0) { s /= 10000; K += 4; }
        if (s % 100 == 0) { s /= 100; K += 2; }
        if (s % 10 == 0) { s /= 10; K += 1; }
    }
    return k + layout(s, K, out + k);
}
