/* Doubles as JSON text that reads back to the same double, without printf:
 * Grisu2 (F. Loitsch, "Printing floating-point numbers quickly and
 * accurately with integers", PLDI 2010). It produces digits inside the
 * double's rounding interval (narrowed by one unit on each side), so the text
 * always parses back to the same double, and it is the shortest such text
 * for the vast majority of doubles. The powers of ten come from
 * tools/gen_pow10.py (exact rational arithmetic). snprintf with %.17g
 * round-trips too but costs several times more, and the response writer
 * prints hundreds of numbers per solution (make bench shows the share). */
#include "internal.h"
#include "pow10.h"

#include <math.h>
#include <string.h>

/* GCC and clang have the 128-bit product; __extension__ keeps -Wpedantic quiet. */
__extension__ typedef unsigned __int128 u128;

typedef struct diyfp {
    uint64_t f;
    int e;
} diyfp;

#define HIDDEN_BIT 0x0010000000000000ull
#define SIGNIFICAND_MASK 0x000FFFFFFFFFFFFFull

static diyfp from_double(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    int be = (int)((u >> 52) & 0x7FF);
    uint64_t s = u & SIGNIFICAND_MASK;
    diyfp r;
    if (be) { r.f = s + HIDDEN_BIT; r.e = be - 1075; }
    else { r.f = s; r.e = -1074; }
    return r;
}

static diyfp normalize(diyfp x)
{
    int s = __builtin_clzll(x.f);
    x.f <<= s;
    x.e -= s;
    return x;
}

static diyfp multiply(diyfp a, diyfp b)
{
    u128 p = (u128)a.f * b.f;
    diyfp r;
    r.f = (uint64_t)(p >> 64) + (uint64_t)((p >> 63) & 1);
    r.e = a.e + b.e + 64;
    return r;
}

/* The boundaries m−, m+ halfway to the neighbouring doubles, on m+'s exponent. */
static void boundaries(diyfp v, diyfp *minus, diyfp *plus)
{
    diyfp p = {(v.f << 1) + 1, v.e - 1};
    p = normalize(p);
    diyfp m = (v.f == HIDDEN_BIT) ? (diyfp){(v.f << 2) - 1, v.e - 2} : (diyfp){(v.f << 1) - 1, v.e - 1};
    m.f <<= m.e - p.e;
    m.e = p.e;
    *minus = m;
    *plus = p;
}

/* A cached power c = 10^-K with the product's exponent in [-60, -32]. */
static diyfp cached_power(int e, int *K)
{
    double dk = (-61 - e) * 0.30102999566398114 + 347;
    int k = (int)dk;
    if (dk - k > 0.0) k++;
    unsigned index = (unsigned)((k >> 3) + 1);
    *K = -(-348 + (int)index * 8);
    diyfp c = {gx_pow10[index].f, gx_pow10[index].e};
    return c;
}

static const uint64_t pow10_u64[20] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull,
                                       10000000ull, 100000000ull, 1000000000ull, 10000000000ull,
                                       100000000000ull, 1000000000000ull, 10000000000000ull,
                                       100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                                       100000000000000000ull, 1000000000000000000ull,
                                       10000000000000000000ull};

static int count_digits32(uint32_t n)
{
    int d = 1;
    while (d < 10 && n >= pow10_u64[d]) d++;
    return d;
}

/* Move the last digit towards w while the result stays inside the interval. */
static void grisu_round(char *buf, int len, uint64_t delta, uint64_t rest, uint64_t ten_kappa, uint64_t wp_w)
{
    while (rest < wp_w && delta - rest >= ten_kappa &&
           (rest + ten_kappa < wp_w || wp_w - rest > rest + ten_kappa - wp_w)) {
        buf[len - 1]--;
        rest += ten_kappa;
    }
}

static void digit_gen(diyfp w, diyfp mp, uint64_t delta, char *buf, int *len, int *K)
{
    const int shift = -mp.e;
    const uint64_t one = 1ull << shift;
    const uint64_t wp_w = mp.f - w.f;
    uint32_t p1 = (uint32_t)(mp.f >> shift);
    uint64_t p2 = mp.f & (one - 1);
    int kappa = count_digits32(p1);
    *len = 0;
    while (kappa > 0) {
        uint32_t div = (uint32_t)pow10_u64[kappa - 1];
        uint32_t d = p1 / div;
        p1 %= div;
        if (d || *len) buf[(*len)++] = (char)('0' + d);
        kappa--;
        uint64_t tmp = ((uint64_t)p1 << shift) + p2;
        if (tmp <= delta) {
            *K += kappa;
            grisu_round(buf, *len, delta, tmp, pow10_u64[kappa] << shift, wp_w);
            return;
        }
    }
    for (;;) {
        p2 *= 10;
        delta *= 10;
        char d = (char)(p2 >> shift);
        if (d || *len) buf[(*len)++] = (char)('0' + d);
        p2 &= one - 1;
        kappa--;
        if (p2 < delta) {
            *K += kappa;
            int index = -kappa;
            grisu_round(buf, *len, delta, p2, one, wp_w * (index < 20 ? pow10_u64[index] : 0));
            return;
        }
    }
}

static void grisu2(double v, char *buf, int *len, int *K)
{
    diyfp d = from_double(v), wm, wp;
    boundaries(d, &wm, &wp);
    diyfp c = cached_power(wp.e, K);
    diyfp W = multiply(normalize(d), c);
    diyfp Wp = multiply(wp, c);
    diyfp Wm = multiply(wm, c);
    Wm.f++;
    Wp.f--;
    digit_gen(W, Wp, Wp.f - Wm.f, buf, len, K);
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

/* digits × 10^K as decimal text: positional for 1e-5 ≤ |v| < 1e17, else d.ddde±x. */
static int prettify(const char *dig, int len, int K, char *out)
{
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
    if (v == 0.0) {
        memcpy(out + k, "0.0", 4);
        return k + 3;
    }
    char dig[24];
    int len, K;
    grisu2(v, dig, &len, &K);
    return k + prettify(dig, len, K, out + k);
}
