/*
 * jsonp — strict JSON parser into one arena (see jsonp.h).
 *
 * One pass over the input with an explicit stack of open containers: the
 * items of open arrays wait on a growable value stack, the members of open
 * objects on a member stack; when a container closes, its entries are copied
 * contiguously into the arena and popped. Strings are scanned once (8 bytes
 * at a time while nothing needs a look), validated (UTF-8, control
 * characters) and copied; only strings with escapes take a second, decoding
 * pass. Numbers: the grammar is checked here, then the value is computed
 * exactly when the decimal mantissa fits 53 bits and the power of ten is
 * exact (one correctly rounded IEEE operation), else by strtod on a
 * NUL-terminated copy. Duplicate keys: a linear scan of the object's members
 * while it has at most DUP_LINEAR of them, then a per-object hash table.
 */
#include "jsonp.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIRST_BLOCK ((size_t)16 << 10) /* bytes of the first arena block */
#define MAX_BLOCK ((size_t)8 << 20)    /* blocks double up to this size */
#define DUP_LINEAR 16                  /* objects up to this size: linear duplicate scan */
#define NUM_BUF 64                     /* number tokens shorter than this are copied on the stack */

typedef unsigned char uchar;

/* ---------------------------------------------------------------- arena */

typedef struct jp_block {
    struct jp_block *next;
    size_t size; /* bytes of the whole block */
} jp_block;

#define BLOCK_HDR ((sizeof(jp_block) + _Alignof(max_align_t) - 1) / _Alignof(max_align_t) * _Alignof(max_align_t))

struct jp_doc {
    jp_value root;
    jp_block *blocks;
    size_t bytes;
    jp_allocator al;
};

typedef struct {
    size_t start;  /* first entry of this container on the value or member stack */
    uint32_t *tab; /* duplicate-key hash table (objects with > DUP_LINEAR members): pairs hash, index+1 */
    size_t tabcap; /* slots (power of two) */
    int is_obj;
} jp_frame;

typedef struct {
    const uchar *beg, *end;
    jp_error *err;
    jp_allocator al;
    jp_block *head; /* block being filled; every block is on its list */
    uchar *cur;     /* next free byte of head */
    size_t left;    /* free bytes of head */
    size_t next_size, bytes;
    uint64_t seed;
    jp_value *vals, *vals_inline;
    size_t nv, cv;
    jp_member *mems, *mems_inline;
    size_t nm, cm;
    jp_frame *fr, *fr_inline;
    size_t nf, cf;
    size_t max_depth;
    int items;      /* jp_parse_items: frame 0 is an array without brackets */
} jp_parser;

static void *std_alloc(void *ctx, size_t n)
{
    (void)ctx;
    return malloc(n);
}

static void std_release(void *ctx, void *p)
{
    (void)ctx;
    free(p);
}

/* A block of size bytes (header included) put on the list; NULL if out of memory. */
static jp_block *block_new(jp_parser *P, size_t size)
{
    jp_block *b = P->al.alloc(P->al.ctx, size);
    if (!b) return NULL;
    b->size = size;
    P->bytes += size;
    return b;
}

static void *arena_slow(jp_parser *P, size_t n, size_t align)
{
    if (n > SIZE_MAX / 2 - BLOCK_HDR - align) return NULL;
    size_t need = BLOCK_HDR + n + align;
    if (need > P->next_size / 2) {
        /* a big allocation gets a block of its own, behind the current one */
        jp_block *b = block_new(P, need);
        if (!b) return NULL;
        b->next = P->head->next;
        P->head->next = b;
        uchar *d = (uchar *)b + BLOCK_HDR;
        return d; /* BLOCK_HDR keeps max_align_t alignment */
    }
    jp_block *b = block_new(P, P->next_size);
    if (!b) return NULL;
    b->next = P->head;
    P->head = b;
    P->cur = (uchar *)b + BLOCK_HDR;
    P->left = P->next_size - BLOCK_HDR;
    if (P->next_size < MAX_BLOCK) P->next_size *= 2;
    size_t pad = (size_t)(-(uintptr_t)P->cur) & (align - 1);
    void *r = P->cur + pad;
    P->cur += pad + n;
    P->left -= pad + n;
    return r;
}

static inline void *arena(jp_parser *P, size_t n, size_t align)
{
    size_t pad = (size_t)(-(uintptr_t)P->cur) & (align - 1);
    if (n + pad <= P->left) {
        void *r = P->cur + pad;
        P->cur += pad + n;
        P->left -= pad + n;
        return r;
    }
    return arena_slow(P, n, align);
}

/* Gives back the tail of the latest allocation p of had bytes, keeping used. */
static inline void arena_shrink(jp_parser *P, uchar *p, size_t had, size_t used)
{
    if (p + had == P->cur) {
        P->cur = p + used;
        P->left += had - used;
    }
}

static void blocks_free(const jp_allocator *al, jp_block *b)
{
    while (b) {
        jp_block *next = b->next;
        al->release(al->ctx, b);
        b = next;
    }
}

/* Grows a stack of elements of size sz to at least twice its capacity. */
static int grow(jp_parser *P, void **base, void *inline_base, size_t *cap, size_t sz)
{
    size_t ncap = *cap * 2;
    if (ncap < *cap || ncap > SIZE_MAX / sz) return -1;
    void *n = P->al.alloc(P->al.ctx, ncap * sz);
    if (!n) return -1;
    memcpy(n, *base, *cap * sz);
    if (*base != inline_base) P->al.release(P->al.ctx, *base);
    *base = n;
    *cap = ncap;
    return 0;
}

/* ---------------------------------------------------------------- errors */

/* Length of the valid UTF-8 sequence with lead byte p[0] >= 0x80; 0 if it
   is invalid, -1 if it is a valid beginning cut by end. */
static inline int utf8_seq(const uchar *p, const uchar *end)
{
    unsigned c = p[0], lo = 0x80, hi = 0xBF;
    int need;
    if (c < 0xC2) return 0;
    if (c < 0xE0) {
        need = 2;
    } else if (c < 0xF0) {
        need = 3;
        if (c == 0xE0) lo = 0xA0; /* overlong */
        if (c == 0xED) hi = 0x9F; /* surrogates */
    } else if (c < 0xF5) {
        need = 4;
        if (c == 0xF0) lo = 0x90; /* overlong */
        if (c == 0xF4) hi = 0x8F; /* beyond U+10FFFF */
    } else {
        return 0;
    }
    size_t avail = (size_t)(end - p);
    if (avail >= (size_t)need) {
        if (p[1] < lo || p[1] > hi) return 0;
        if (need > 2 && (p[2] & 0xC0) != 0x80) return 0;
        if (need > 3 && (p[3] & 0xC0) != 0x80) return 0;
        return need;
    }
    if (avail > 1 && (p[1] < lo || p[1] > hi)) return 0;
    if (avail > 2 && (p[2] & 0xC0) != 0x80) return 0;
    return -1;
}

/* The bytes [a, b) for an error text: the last SNIP_MAX of them at most
   (after "..."), printable ASCII and valid UTF-8 as they are, others \xNN. */
#define SNIP_MAX 24
static void snippet(char *out, size_t outsz, const uchar *a, const uchar *b)
{
    size_t o = 0;
    if ((size_t)(b - a) > SNIP_MAX) {
        a = b - SNIP_MAX;
        while (a < b && (*a & 0xC0) == 0x80) a++;
        memcpy(out, "...", 3);
        o = 3;
    }
    while (a < b && o + 5 < outsz) {
        uchar c = *a;
        int k;
        if (c >= 0x20 && c < 0x7F) {
            out[o++] = (char)c;
            a++;
        } else if (c >= 0x80 && (k = utf8_seq(a, b)) > 0) {
            memcpy(out + o, a, (size_t)k);
            o += k;
            a += k;
        } else {
            static const char hex[] = "0123456789abcdef";
            out[o++] = '\\';
            out[o++] = 'x';
            out[o++] = hex[c >> 4];
            out[o++] = hex[c & 15];
            a++;
        }
    }
    out[o] = 0;
}

/* Appends s to the error text t (of sizeof(jp_error.text) bytes) at *n, cut to fit. */
static void text_add(char *t, size_t *n, const char *s)
{
    const size_t cap = sizeof(((jp_error *)0)->text);
    size_t k = strlen(s);
    if (k > cap - 1 - *n) k = cap - 1 - *n;
    memcpy(t + *n, s, k);
    *n += k;
    t[*n] = 0;
}

/* Fills P->err: fmt at the offending byte at, " near '<bytes [na, nb)>'" (or
   " near end of file" when they are empty and at is the end). Returns NULL. */
static const uchar *fail(jp_parser *P, const uchar *at, const uchar *na, const uchar *nb, const char *fmt, ...)
{
    jp_error *e = P->err;
    if (!e) return NULL;
    char msg[96];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    size_t n = 0;
    text_add(e->text, &n, msg);
    if (na < nb) {
        /* messages are short: the snippet always fits whole (with room to spare) */
        char snip[SNIP_MAX * 4 + 8];
        size_t room = sizeof e->text - n - sizeof " near ''";
        snippet(snip, room < sizeof snip ? room + 1 : sizeof snip, na, nb);
        text_add(e->text, &n, " near '");
        text_add(e->text, &n, snip);
        text_add(e->text, &n, "'");
    } else if (at >= P->end && P->end) {
        text_add(e->text, &n, " near end of file");
    }
    /* line and column (in characters) of at */
    size_t line = 1;
    const uchar *ls = P->beg, *q = P->beg;
    if (q) {
        while (q < at) {
            const uchar *nl = memchr(q, '\n', (size_t)(at - q));
            if (!nl) break;
            line++;
            q = ls = nl + 1;
        }
    }
    size_t col = 1;
    for (q = ls; q && q < at; q++) col += (*q & 0xC0) != 0x80;
    e->line = line > INT32_MAX ? INT32_MAX : (int)line;
    e->column = col > INT32_MAX ? INT32_MAX : (int)col;
    e->position = P->beg ? (size_t)(at - P->beg) : 0;
    return NULL;
}

static const uchar *fail_oom(jp_parser *P, const uchar *at)
{
    fail(P, at, at, at, "out of memory");
    if (P->err) memcpy(P->err->text, "out of memory", sizeof "out of memory");
    return NULL;
}

/* byte classes: whitespace, word (letters, digits, . + - _: what may go on
   a number or literal token), digit, plain string byte (printable ASCII but
   '"' and '\\', DEL included) */
enum { C_WS = 1, C_WORD = 2, C_DIGIT = 4, C_PLAIN = 8 };
static const uchar byte_class[256] = {
     0,  0,  0,  0,  0,  0,  0,  0,  0,  1,  1,  0,  0,  1,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     9,  8,  0,  8,  8,  8,  8,  8,  8,  8,  8, 10,  8, 10, 10,  8,
    14, 14, 14, 14, 14, 14, 14, 14, 14, 14,  8,  8,  8,  8,  8,  8,
     8, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10,
    10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10,  8,  0,  8,  8, 10,
     8, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10,
    10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10,  8,  8,  8,  8,  8,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
     0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,  0,
};

static inline int is_word(uchar c) { return byte_class[c] & C_WORD; }

/* End of the run of letters, digits and . + - _ from p (at least p + 1 when p < end). */
static const uchar *word_end(const jp_parser *P, const uchar *p)
{
    if (p < P->end) p++;
    while (p < P->end && is_word(*p)) p++;
    return p;
}

/* ---------------------------------------------------------------- strings */

#define ONES 0x0101010101010101ull
#define HIGHS 0x8080808080808080ull

/* Nonzero when one of the 8 bytes of x is '"', '\\', < 0x20 or >= 0x80. */
static inline uint64_t str_special(uint64_t x)
{
    uint64_t q = x ^ (ONES * '"'), b = x ^ (ONES * '\\');
    return (((q - ONES) & ~q) | ((b - ONES) & ~b) | ((x - ONES * 0x20) & ~x) | x) & HIGHS;
}

static inline int hexval(uchar c)
{
    if (c >= '0' && c <= '9') return c - '0';
    c |= 0x20;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

/* The code unit of the 4 hex digits at p, or -1. */
static inline long hex4(const uchar *p)
{
    int a = hexval(p[0]), b = hexval(p[1]), c = hexval(p[2]), d = hexval(p[3]);
    if ((a | b | c | d) < 0) return -1;
    return (long)a << 12 | b << 8 | c << 4 | d;
}

/* Decodes the escapes of the string body [s, e) (already checked for control
   characters and UTF-8) into o; the end of the output, or NULL (error set). */
static uchar *unescape(jp_parser *P, const uchar *q, const uchar *s, const uchar *e, uchar *o)
{
    while (s < e) {
        const uchar *bs = memchr(s, '\\', (size_t)(e - s));
        if (!bs) bs = e;
        memcpy(o, s, (size_t)(bs - s));
        o += bs - s;
        s = bs;
        if (s == e) break;
        /* s[0] is a backslash, s + 1 < e */
        switch (s[1]) {
        case '"': *o++ = '"'; break;
        case '\\': *o++ = '\\'; break;
        case '/': *o++ = '/'; break;
        case 'b': *o++ = '\b'; break;
        case 'f': *o++ = '\f'; break;
        case 'n': *o++ = '\n'; break;
        case 'r': *o++ = '\r'; break;
        case 't': *o++ = '\t'; break;
        case 'u': {
            long cp = e - s >= 6 ? hex4(s + 2) : -1;
            if (cp < 0) {
                fail(P, s, q, s + (e - s < 6 ? e - s : 6), "invalid escape");
                return NULL;
            }
            if (cp >= 0xD800 && cp <= 0xDBFF) {
                long lo = e - s >= 12 && s[6] == '\\' && s[7] == 'u' ? hex4(s + 8) : -2;
                if (lo == -1) {
                    fail(P, s + 6, q, s + 12, "invalid escape");
                    return NULL;
                }
                if (lo < 0xDC00 || lo > 0xDFFF) {
                    if (lo >= 0)
                        fail(P, s, q, s + 12, "invalid Unicode '\\u%04lX\\u%04lX'", cp, lo);
                    else
                        fail(P, s, q, s + 6, "invalid Unicode '\\u%04lX'", cp);
                    return NULL;
                }
                cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                o[0] = (uchar)(0xF0 | cp >> 18);
                o[1] = (uchar)(0x80 | (cp >> 12 & 0x3F));
                o[2] = (uchar)(0x80 | (cp >> 6 & 0x3F));
                o[3] = (uchar)(0x80 | (cp & 0x3F));
                o += 4;
                s += 12;
                continue;
            }
            if (cp >= 0xDC00 && cp <= 0xDFFF) {
                fail(P, s, q, s + 6, "invalid Unicode '\\u%04lX'", cp);
                return NULL;
            }
            if (cp == 0) {
                fail(P, s, q, s + 6, "\\u0000 is not allowed");
                return NULL;
            }
            if (cp < 0x80) {
                *o++ = (uchar)cp;
            } else if (cp < 0x800) {
                o[0] = (uchar)(0xC0 | cp >> 6);
                o[1] = (uchar)(0x80 | (cp & 0x3F));
                o += 2;
            } else {
                o[0] = (uchar)(0xE0 | cp >> 12);
                o[1] = (uchar)(0x80 | (cp >> 6 & 0x3F));
                o[2] = (uchar)(0x80 | (cp & 0x3F));
                o += 3;
            }
            s += 6;
            continue;
        }
        default:
            fail(P, s + 1, q, s + 2, "invalid escape");
            return NULL;
        }
        s += 2;
    }
    return o;
}

/* The string whose opening quote is at q: its decoded copy in the arena.
   Returns the byte after the closing quote, or NULL (error set). */
static const uchar *parse_string(jp_parser *P, const uchar *q, const char **out, uint32_t *out_len)
{
    const uchar *s = q + 1, *p = s, *end = P->end;
    int esc = 0;
    for (;;) {
        while (end - p >= 8) {
            uint64_t x;
            memcpy(&x, p, 8);
            uint64_t sp = str_special(x);
            if (sp) {
#if !(defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)
                p += __builtin_ctzll(sp) >> 3;   /* the lowest flag is exact */
#endif
                break;
            }
            p += 8;
        }
        while (p < end && (byte_class[*p] & C_PLAIN)) p++;
        if (p == end) return fail(P, end, q, end, "premature end of input");
        uchar c = *p;
        if (c == '"') break;
        if (c == '\\') {
            if (end - p < 2) return fail(P, end, q, end, "premature end of input");
            esc = 1;
            p += 2;
        } else if (c < 0x20) {
            return fail(P, p, q, p + 1, "control character 0x%x", (unsigned)c);
        } else {
            int k = utf8_seq(p, end);
            if (k <= 0) {
                if (k < 0) return fail(P, end, q, end, "premature end of input");
                return fail(P, p, q, p, "unable to decode byte 0x%x", (unsigned)c);
            }
            p += k;
        }
    }
    size_t raw = (size_t)(p - s);
    if (raw >= UINT32_MAX) return fail(P, q, q, q + 1, "string too long");
    uchar *d = arena(P, raw + 1, 1);
    if (!d) return fail_oom(P, q);
    size_t n = raw;
    if (!esc) {
        memcpy(d, s, raw);
    } else {
        uchar *o = unescape(P, q, s, p, d);
        if (!o) return NULL;
        n = (size_t)(o - d);
        arena_shrink(P, d, raw + 1, n + 1);
    }
    d[n] = 0;
    *out = (const char *)d;
    *out_len = (uint32_t)n;
    return p + 1;
}

/* ---------------------------------------------------------------- numbers */

#if FLT_EVAL_METHOD == 0
static const double pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
#endif

static inline int is_digit(uchar c) { return (unsigned)(c - '0') < 10; }

/* Eisel–Lemire (as in Go's strconv and fast_float): the double nearest to
   man · 10^e10 for an exact mantissa man != 0 of at most 19 digits, from a
   128-bit truncated approximation of 10^e10; returns 0 when the result cannot
   be decided that way (halfway cases, subnormals, overflow, e10 out of the
   table), and strtod decides. */
#define POW10_MIN (-342)
#define POW10_MAX 308
typedef struct {
    uint64_t hi, lo;
} pow10_128_t;
static const pow10_128_t pow10_128[POW10_MAX - POW10_MIN + 1];

#if defined(__SIZEOF_INT128__)
__extension__ typedef unsigned __int128 jp_u128;
#endif

static inline void mul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
#if defined(__SIZEOF_INT128__)
    jp_u128 r = (jp_u128)a * b;
    *hi = (uint64_t)(r >> 64);
    *lo = (uint64_t)r;
#else
    uint64_t a0 = (uint32_t)a, a1 = a >> 32, b0 = (uint32_t)b, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (uint32_t)p01 + (uint32_t)p10;
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    *lo = mid << 32 | (uint32_t)p00;
#endif
}

static inline int clz64(uint64_t x)
{
#if defined(__GNUC__)
    return __builtin_clzll(x);
#else
    int n = 0;
    while (!(x & 0x8000000000000000ull)) {
        x <<= 1;
        n++;
    }
    return n;
#endif
}

static int eisel_lemire(uint64_t man, int64_t e10, double *out)
{
#if DBL_MANT_DIG == 53 && DBL_MAX_EXP == 1024 && FLT_RADIX == 2
    if (e10 < POW10_MIN || e10 > POW10_MAX) return 0;
    int lz = clz64(man);
    man <<= lz;
    /* floor(e10 · log2(10)) without shifting a negative number */
    int64_t t = 217706 * e10;
    int64_t fl = t >= 0 ? t >> 16 : -((-t + 65535) >> 16);
    int64_t e2 = fl + 64 + 1023 - lz;
    const pow10_128_t *pw = &pow10_128[e10 - POW10_MIN];
    uint64_t xhi, xlo;
    mul64(man, pw->hi, &xhi, &xlo);
    if ((xhi & 0x1FF) == 0x1FF && xlo + man < man) {
        uint64_t yhi, ylo;
        mul64(man, pw->lo, &yhi, &ylo);
        uint64_t mhi = xhi, mlo = xlo + yhi;
        if (mlo < xlo) mhi++;
        if ((mhi & 0x1FF) == 0x1FF && mlo + 1 == 0 && ylo + man < man) return 0;
        xhi = mhi;
        xlo = mlo;
    }
    uint64_t msb = xhi >> 63;
    uint64_t mant = xhi >> (msb + 9);
    e2 -= (int64_t)(1 ^ msb);
    if (xlo == 0 && (xhi & 0x1FF) == 0 && (mant & 3) == 1) return 0;
    mant += mant & 1;
    mant >>= 1;
    if (mant >> 53) {
        mant >>= 1;
        e2++;
    }
    if (e2 <= 0 || e2 >= 0x7FF) return 0;
    uint64_t b = (uint64_t)e2 << 52 | (mant & 0x000FFFFFFFFFFFFFull);
    memcpy(out, &b, sizeof b);
    return 1;
#else
    (void)man;
    (void)e10;
    (void)out;
    return 0;
#endif
}

/* The number token at p (p[0] is '-' or a digit) into *num, and whether it
   has no fraction or exponent; the byte after it, or NULL (error set). */
static const uchar *parse_number(jp_parser *P, const uchar *p, double *num, int *is_integer)
{
    const uchar *s = p, *end = P->end;
    int neg = 0, integer = 1, many = 0;
    uint64_t m = 0; /* the first 19 significant digits */
    int nd = 0;     /* digits in m */
    int64_t e10 = 0; /* from the fraction digits taken into m, and the exponent */
    if (*p == '-') {
        neg = 1;
        p++;
        if (p == end || !is_digit(*p)) return fail(P, p, s, word_end(P, p), "invalid number");
    }
    if (*p == '0') {
        p++;
        if (p < end && is_digit(*p)) return fail(P, p, s, word_end(P, p), "invalid number");
    } else {
        do {
            if (nd < 19) {
                m = m * 10 + (uint64_t)(*p - '0');
                nd++;
            } else {
                many = 1;
            }
            p++;
        } while (p < end && is_digit(*p));
    }
    if (p < end && *p == '.') {
        integer = 0;
        p++;
        if (p == end || !is_digit(*p)) return fail(P, p, s, word_end(P, p - 1), "invalid number");
        do {
            unsigned dg = (unsigned)(*p - '0');
            if (nd < 19) {
                if (m || dg) {
                    m = m * 10 + dg;
                    nd++;
                }
                e10--;
            } else {
                many = 1;
            }
            p++;
        } while (p < end && is_digit(*p));
    }
    if (p < end && (*p | 0x20) == 'e') {
        integer = 0;
        p++;
        int eneg = 0;
        if (p < end && (*p == '+' || *p == '-')) eneg = *p++ == '-';
        if (p == end || !is_digit(*p)) return fail(P, p, s, word_end(P, p - 1), "invalid number");
        int64_t x = 0;
        do {
            if (x < 100000) x = x * 10 + (*p - '0');
            p++;
        } while (p < end && is_digit(*p));
        e10 += eneg ? -x : x;
    }
    if (p < end && is_word(*p)) return fail(P, p, s, word_end(P, p), "invalid number");

    double d;
    if (!many) {
        if (m == 0) {
            d = 0.0;
            goto done;
        }
#if FLT_EVAL_METHOD == 0
        if (m <= (1ull << 53)) {
            if (e10 >= -22 && e10 <= 22) {
                d = (double)m;
                d = e10 < 0 ? d / pow10_exact[-e10] : d * pow10_exact[e10];
                goto done;
            }
            if (e10 > 22 && e10 <= 22 + 15) {
                /* m · 10^(e10 − 22) still exact below 2^53, then one rounding */
                uint64_t mm = m;
                int64_t k = e10 - 22;
                while (k-- > 0 && mm <= (1ull << 53)) mm *= 10;
                if (mm <= (1ull << 53)) {
                    d = (double)mm * 1e22;
                    goto done;
                }
            }
        }
#endif
        if (eisel_lemire(m, e10, &d)) goto done;
    }
    {
        size_t len = (size_t)(p - s);
        char local[NUM_BUF];
        char *buf = local;
        if (len >= NUM_BUF) {
            buf = P->al.alloc(P->al.ctx, len + 1);
            if (!buf) return fail_oom(P, s);
        }
        memcpy(buf, s, len);
        buf[len] = 0;
        char *ep;
        int saved = errno;
        d = strtod(buf, &ep);
        errno = saved;
        int bad = ep != buf + len;
        if (buf != local) P->al.release(P->al.ctx, buf);
        if (bad) return fail(P, s, s, p, "invalid number");
        if (isinf(d)) return fail(P, s, s, p, "number out of range");
        *is_integer = integer;
        *num = d;
        return p;
    }
done:
    *is_integer = integer;
    *num = neg ? -d : d;
    return p;
}

/* ---------------------------------------------------------------- duplicates */

static inline uint64_t mix64(uint64_t x)
{
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ull;
    x ^= x >> 33;
    return x;
}

static uint32_t key_hash(const jp_parser *P, const char *k, size_t n)
{
    uint64_t h = P->seed ^ ((uint64_t)n * 0x9E3779B97F4A7C15ull);
    while (n >= 8) {
        uint64_t w;
        memcpy(&w, k, 8);
        h = (h ^ w) * 0x9FB21C651E98DF25ull;
        h ^= h >> 29;
        k += 8;
        n -= 8;
    }
    uint64_t w = 0;
    memcpy(&w, k, n);
    return (uint32_t)mix64(h ^ w);
}

/* Puts member index i (hash h) into f's table, which has room. */
static void tab_put(jp_frame *f, uint32_t h, size_t i)
{
    size_t mask = f->tabcap - 1, j = h & mask;
    while (f->tab[2 * j + 1]) j = (j + 1) & mask;
    f->tab[2 * j] = h;
    f->tab[2 * j + 1] = (uint32_t)(i + 1);
}

/* (Re)builds f's table with cap slots from the members [f->start, nm). */
static int tab_build(jp_parser *P, jp_frame *f, size_t cap)
{
    if (cap > SIZE_MAX / (2 * sizeof(uint32_t))) return -1;
    uint32_t *t = P->al.alloc(P->al.ctx, cap * 2 * sizeof(uint32_t));
    if (!t) return -1;
    memset(t, 0, cap * 2 * sizeof(uint32_t));
    uint32_t *old = f->tab;
    size_t oldcap = f->tabcap;
    f->tab = t;
    f->tabcap = cap;
    if (old) {
        for (size_t j = 0; j < oldcap; j++)
            if (old[2 * j + 1]) tab_put(f, old[2 * j], old[2 * j + 1] - 1);
        P->al.release(P->al.ctx, old);
    } else {
        for (size_t i = 0; i + f->start < P->nm; i++) {
            const jp_member *m = &P->mems[f->start + i];
            tab_put(f, key_hash(P, m->key, m->key_len), i);
        }
    }
    return 0;
}

/* 1 if the object of frame f already has the key, 0 if not, -1 out of
   memory; when it has not and the object is large, the key (the member about
   to be pushed at index nm) enters the table. */
static int dup_check(jp_parser *P, jp_frame *f, const char *key, uint32_t len)
{
    size_t have = P->nm - f->start;
    const jp_member *mem = P->mems + f->start;
    if (have < DUP_LINEAR) {
        for (size_t i = 0; i < have; i++)
            if (mem[i].key_len == len && memcmp(mem[i].key, key, len) == 0) return 1;
        return 0;
    }
    if (!f->tab && tab_build(P, f, 64)) return -1;
    uint32_t h = key_hash(P, key, len);
    size_t mask = f->tabcap - 1, j = h & mask;
    for (;;) {
        uint32_t idx = f->tab[2 * j + 1];
        if (!idx) break;
        if (f->tab[2 * j] == h) {
            const jp_member *o = &mem[idx - 1];
            if (o->key_len == len && memcmp(o->key, key, len) == 0) return 1;
        }
        j = (j + 1) & mask;
    }
    if (have >= UINT32_MAX - 1) return -1;
    if ((have + 1) * 2 > f->tabcap) {
        if (f->tabcap > SIZE_MAX / 2 || tab_build(P, f, f->tabcap * 2)) return -1;
    }
    tab_put(f, h, have);
    return 0;
}

/* ---------------------------------------------------------------- parser */

/* Index of the first nonzero byte of x (x != 0) in memory order. */
static inline int first_nonzero_byte(uint64_t x)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    return __builtin_clzll(x) >> 3;
#else
    return __builtin_ctzll(x) >> 3;
#endif
}

/* Every token starts above ' ', so most calls end at the first test; after a
   whitespace byte (a newline, say), a run of spaces (indentation) is
   skipped 8 bytes at a time. */
static inline const uchar *skip_ws(const uchar *p, const uchar *end)
{
    for (;;) {
        if (p == end || *p > ' ' || !(byte_class[*p] & C_WS)) return p;
        p++;
        while (end - p >= 8) {
            uint64_t x;
            memcpy(&x, p, 8);
            x ^= ONES * ' ';
            if (x) {
                p += first_nonzero_byte(x);
                break;
            }
            p += 8;
        }
    }
}

static void parser_release(jp_parser *P)
{
    for (size_t i = 0; i < P->nf; i++)
        if (P->fr[i].tab) P->al.release(P->al.ctx, P->fr[i].tab);
    if (P->vals != P->vals_inline) P->al.release(P->al.ctx, P->vals);
    if (P->mems != P->mems_inline) P->al.release(P->al.ctx, P->mems);
    if (P->fr != P->fr_inline) P->al.release(P->al.ctx, P->fr);
}

/* The literal lit (of n bytes) at p: the byte after it, or NULL (error set). */
static const uchar *literal(jp_parser *P, const uchar *p, const char *lit, size_t n)
{
    size_t i = 0;
    while (i < n && p + i < P->end && p[i] == (uchar)lit[i]) i++;
    if (i == n && (p + n == P->end || !is_word(p[n]))) return p + n;
    return fail(P, p + i, p, word_end(P, p + i), "invalid token");
}

static const uchar *parse_doc(jp_parser *P, jp_value *root)
{
    const uchar *p = P->beg, *end = P->end;
    /* v's address is never taken (the tokens' parsers write to locals), so it
       stays in registers: built in memory field by field, its copy into vals
       was read back in wider loads than the stores, which could not forward
       them (a stall at every value) */
    jp_value v;
    jp_frame *f;
    p = skip_ws(p, end);
    if (P->items) {   /* the open array of jp_parse_items: at least one value */
        f = &P->fr[P->nf++];
        f->tab = NULL;
        f->tabcap = 0;
        f->is_obj = 0;
        f->start = P->nv;
    }

value:
    if (p == end) return fail(P, p, p, p, "unexpected token");
    switch (*p) {
    case '"': {
        const char *str;
        uint32_t len;
        p = parse_string(P, p, &str, &len);
        if (!p) return NULL;
        v.type = JP_STRING;
        v.n = len;
        v.is_integer = 0;
        v.u.str = str;
        goto done;
    }
    case '-':
    case '0':
    case '1':
    case '2':
    case '3':
    case '4':
    case '5':
    case '6':
    case '7':
    case '8':
    case '9':
    {
        double num;
        int is_integer;
        p = parse_number(P, p, &num, &is_integer);
        if (!p) return NULL;
        v.type = JP_NUMBER;
        v.n = 0;
        v.is_integer = is_integer;
        v.u.num = num;
        goto done;
    }
    case '{':
    case '[':
        if (P->nf == P->max_depth) return fail(P, p, p, p + 1, "maximum nesting depth reached");
        if (P->nf == P->cf && grow(P, (void **)&P->fr, P->fr_inline, &P->cf, sizeof *P->fr)) return fail_oom(P, p);
        f = &P->fr[P->nf++];
        f->tab = NULL;
        f->tabcap = 0;
        if (*p == '[') {
            f->is_obj = 0;
            f->start = P->nv;
            p = skip_ws(p + 1, end);
            if (p < end && *p == ']') {
                p++;
                P->nf--;
                v.type = JP_ARRAY;
                v.n = 0;
                v.is_integer = 0;
                v.u.items = NULL;
                goto done;
            }
            goto value;
        }
        f->is_obj = 1;
        f->start = P->nm;
        p = skip_ws(p + 1, end);
        if (p < end && *p == '}') {
            p++;
            P->nf--;
            v.type = JP_OBJECT;
            v.n = 0;
            v.is_integer = 0;
            v.u.members = NULL;
            goto done;
        }
        goto key;
    case 't':
        if (!(p = literal(P, p, "true", 4))) return NULL;
        v.type = JP_TRUE;
        goto scalar;
    case 'f':
        if (!(p = literal(P, p, "false", 5))) return NULL;
        v.type = JP_FALSE;
        goto scalar;
    case 'n':
        if (!(p = literal(P, p, "null", 4))) return NULL;
        v.type = JP_NULL;
        goto scalar;
    case ']':
    case '}':
    case ',':
    case ':':
        return fail(P, p, p, p + 1, "unexpected token");
    default:
        return fail(P, p, p, is_word(*p) ? word_end(P, p) : p + 1, "invalid token");
    }

scalar:
    v.n = 0;
    v.is_integer = 0;
    v.u.num = 0.0;
done:
    if (P->nf == 0) {
        *root = v;
        return p;
    }
    f = &P->fr[P->nf - 1];
    p = skip_ws(p, end);
    if (!f->is_obj) {
        if (P->nv == P->cv && grow(P, (void **)&P->vals, P->vals_inline, &P->cv, sizeof *P->vals))
            return fail_oom(P, p);
        P->vals[P->nv++] = v;
        if (p < end && *p == ',') {
            p = skip_ws(p + 1, end);
            goto value;
        }
        int implicit = P->items && P->nf == 1;
        if (implicit ? p == end : p < end && *p == ']') {
            size_t n = P->nv - f->start;
            if (n > UINT32_MAX) return fail(P, p, p, p + 1, "too many array items");
            jp_value *items = arena(P, n * sizeof *items, _Alignof(jp_value));
            if (!items) return fail_oom(P, p);
            memcpy(items, P->vals + f->start, n * sizeof *items);
            P->nv = f->start;
            P->nf--;
            if (!implicit) p++;
            v.type = JP_ARRAY;
            v.n = (uint32_t)n;
            v.is_integer = 0;
            v.u.items = items;
            goto done;
        }
        return fail(P, p, p, p < end ? p + 1 : p, implicit ? "',' or end of input expected" : "']' expected");
    }
    P->mems[P->nm - 1].value = v;
    if (p < end && *p == ',') {
        p = skip_ws(p + 1, end);
        goto key;
    }
    if (p < end && *p == '}') {
        size_t n = P->nm - f->start;
        jp_member *mem = arena(P, n * sizeof *mem, _Alignof(jp_member));
        if (!mem) return fail_oom(P, p);
        memcpy(mem, P->mems + f->start, n * sizeof *mem);
        if (f->tab) {
            P->al.release(P->al.ctx, f->tab);
            f->tab = NULL;
        }
        P->nm = f->start;
        P->nf--;
        p++;
        v.type = JP_OBJECT;
        v.n = (uint32_t)n;
        v.is_integer = 0;
        v.u.members = mem;
        goto done;
    }
    return fail(P, p, p, p < end ? p + 1 : p, "'}' expected");

key: {
    /* p: where a member's key should start; f: its object */
    if (p == end || *p != '"') return fail(P, p, p, p < end ? p + 1 : p, "string or '}' expected");
    const uchar *q = p;
    const char *k;
    uint32_t klen;
    p = parse_string(P, p, &k, &klen);
    if (!p) return NULL;
    int dup = dup_check(P, f, k, klen);
    if (dup < 0) return fail_oom(P, q);
    if (dup) return fail(P, q, q, p, "duplicate object key");
    if (P->nm == P->cm && grow(P, (void **)&P->mems, P->mems_inline, &P->cm, sizeof *P->mems)) return fail_oom(P, q);
    jp_member *m = &P->mems[P->nm++];
    m->key = k;
    m->key_len = klen;
    p = skip_ws(p, end);
    if (p == end || *p != ':') return fail(P, p, p, p < end ? p + 1 : p, "':' expected");
    p = skip_ws(p + 1, end);
    goto value;
}
}

static jp_doc *parse_with(const char *buf, size_t len, const jp_allocator *a, jp_error *err, int items,
                          size_t max_depth)
{
    jp_value vals[64];
    jp_member mems[32];
    jp_frame frames[32];
    jp_parser P;
    memset(&P, 0, sizeof P);
    if (a) {
        P.al = *a;
    } else {
        P.al.alloc = std_alloc;
        P.al.release = std_release;
    }
    if (!buf && !len) buf = "";
    P.beg = (const uchar *)buf;
    P.end = buf ? (const uchar *)buf + len : NULL;
    P.err = err;
    if (err) {
        err->text[0] = 0;
        err->line = err->column = 0;
        err->position = 0;
    }
    if (!buf && len) {
        fail(&P, NULL, NULL, NULL, "no input");
        return NULL;
    }
    P.vals = P.vals_inline = vals;
    P.cv = sizeof vals / sizeof *vals;
    P.mems = P.mems_inline = mems;
    P.cm = sizeof mems / sizeof *mems;
    P.fr = P.fr_inline = frames;
    P.cf = sizeof frames / sizeof *frames;
    P.items = items;
    P.max_depth = max_depth < 1 ? 1 : max_depth;

    jp_block *b = block_new(&P, FIRST_BLOCK);
    if (!b) {
        fail_oom(&P, P.beg);
        return NULL;
    }
    b->next = NULL;
    P.head = b;
    P.cur = (uchar *)b + BLOCK_HDR;
    P.left = FIRST_BLOCK - BLOCK_HDR;
    P.next_size = FIRST_BLOCK * 2;
    jp_doc *d = arena(&P, sizeof *d, _Alignof(jp_doc));
    /* an address-derived seed: the hash table layout differs between runs */
    P.seed = mix64((uint64_t)(uintptr_t)b ^ ((uint64_t)(uintptr_t)&P << 17) ^ (uint64_t)len);

    const uchar *p = parse_doc(&P, &d->root);
    if (p) {
        p = skip_ws(p, P.end);
        if (p != P.end) p = fail(&P, p, p, is_word(*p) ? word_end(&P, p) : p + 1, "end of file expected");
    }
    parser_release(&P);
    if (!p) {
        blocks_free(&P.al, P.head);
        return NULL;
    }
    d->blocks = P.head;
    d->bytes = P.bytes;
    d->al = P.al;
    return d;
}

jp_doc *jp_parse_with(const char *buf, size_t len, const jp_allocator *a, jp_error *err)
{
    return parse_with(buf, len, a, err, 0, JP_MAX_DEPTH);
}

jp_doc *jp_parse(const char *buf, size_t len, jp_error *err) { return jp_parse_with(buf, len, NULL, err); }

jp_doc *jp_parse_items(const char *buf, size_t len, size_t max_depth, const jp_allocator *a, jp_error *err)
{
    return parse_with(buf, len, a, err, 1, max_depth);
}

const jp_value *jp_root(const jp_doc *d) { return d ? &d->root : NULL; }

size_t jp_doc_bytes(const jp_doc *d) { return d ? d->bytes : 0; }

void jp_free(jp_doc *d)
{
    if (!d) return;
    jp_allocator al = d->al;
    blocks_free(&al, d->blocks);
}

/* 10^e for e in [POW10_MIN, POW10_MAX]: the 128 bits after the leading one
   included, normalised (top bit set), truncated. */
static const pow10_128_t pow10_128[POW10_MAX - POW10_MIN + 1] = {
    {0xeef453d6923bd65aull, 0x113faa2906a13b3full},
    {0x9558b4661b6565f8ull, 0x4ac7ca59a424c507ull},
    {0xbaaee17fa23ebf76ull, 0x5d79bcf00d2df649ull},
    {0xe95a99df8ace6f53ull, 0xf4d82c2c107973dcull},
    {0x91d8a02bb6c10594ull, 0x79071b9b8a4be869ull},
    {0xb64ec836a47146f9ull, 0x9748e2826cdee284ull},
    {0xe3e27a444d8d98b7ull, 0xfd1b1b2308169b25ull},
    {0x8e6d8c6ab0787f72ull, 0xfe30f0f5e50e20f7ull},
    {0xb208ef855c969f4full, 0xbdbd2d335e51a935ull},
    {0xde8b2b66b3bc4723ull, 0xad2c788035e61382ull},
    {0x8b16fb203055ac76ull, 0x4c3bcb5021afcc31ull},
    {0xaddcb9e83c6b1793ull, 0xdf4abe242a1bbf3dull},
    {0xd953e8624b85dd78ull, 0xd71d6dad34a2af0dull},
    {0x87d4713d6f33aa6bull, 0x8672648c40e5ad68ull},
    {0xa9c98d8ccb009506ull, 0x680efdaf511f18c2ull},
    {0xd43bf0effdc0ba48ull, 0x0212bd1b2566def2ull},
    {0x84a57695fe98746dull, 0x014bb630f7604b57ull},
    {0xa5ced43b7e3e9188ull, 0x419ea3bd35385e2dull},
    {0xcf42894a5dce35eaull, 0x52064cac828675b9ull},
    {0x818995ce7aa0e1b2ull, 0x7343efebd1940993ull},
    {0xa1ebfb4219491a1full, 0x1014ebe6c5f90bf8ull},
    {0xca66fa129f9b60a6ull, 0xd41a26e077774ef6ull},
    {0xfd00b897478238d0ull, 0x8920b098955522b4ull},
    {0x9e20735e8cb16382ull, 0x55b46e5f5d5535b0ull},
    {0xc5a890362fddbc62ull, 0xeb2189f734aa831dull},
    {0xf712b443bbd52b7bull, 0xa5e9ec7501d523e4ull},
    {0x9a6bb0aa55653b2dull, 0x47b233c92125366eull},
    {0xc1069cd4eabe89f8ull, 0x999ec0bb696e840aull},
    {0xf148440a256e2c76ull, 0xc00670ea43ca250dull},
    {0x96cd2a865764dbcaull, 0x380406926a5e5728ull},
    {0xbc807527ed3e12bcull, 0xc605083704f5ecf2ull},
    {0xeba09271e88d976bull, 0xf7864a44c633682eull},
    {0x93445b8731587ea3ull, 0x7ab3ee6afbe0211dull},
    {0xb8157268fdae9e4cull, 0x5960ea05bad82964ull},
    {0xe61acf033d1a45dfull, 0x6fb92487298e33bdull},
    {0x8fd0c16206306babull, 0xa5d3b6d479f8e056ull},
    {0xb3c4f1ba87bc8696ull, 0x8f48a4899877186cull},
    {0xe0b62e2929aba83cull, 0x331acdabfe94de87ull},
    {0x8c71dcd9ba0b4925ull, 0x9ff0c08b7f1d0b14ull},
    {0xaf8e5410288e1b6full, 0x07ecf0ae5ee44dd9ull},
    {0xdb71e91432b1a24aull, 0xc9e82cd9f69d6150ull},
    {0x892731ac9faf056eull, 0xbe311c083a225cd2ull},
    {0xab70fe17c79ac6caull, 0x6dbd630a48aaf406ull},
    {0xd64d3d9db981787dull, 0x092cbbccdad5b108ull},
    {0x85f0468293f0eb4eull, 0x25bbf56008c58ea5ull},
    {0xa76c582338ed2621ull, 0xaf2af2b80af6f24eull},
    {0xd1476e2c07286faaull, 0x1af5af660db4aee1ull},
    {0x82cca4db847945caull, 0x50d98d9fc890ed4dull},
    {0xa37fce126597973cull, 0xe50ff107bab528a0ull},
    {0xcc5fc196fefd7d0cull, 0x1e53ed49a96272c8ull},
    {0xff77b1fcbebcdc4full, 0x25e8e89c13bb0f7aull},
    {0x9faacf3df73609b1ull, 0x77b191618c54e9acull},
    {0xc795830d75038c1dull, 0xd59df5b9ef6a2417ull},
    {0xf97ae3d0d2446f25ull, 0x4b0573286b44ad1dull},
    {0x9becce62836ac577ull, 0x4ee367f9430aec32ull},
    {0xc2e801fb244576d5ull, 0x229c41f793cda73full},
    {0xf3a20279ed56d48aull, 0x6b43527578c1110full},
    {0x9845418c345644d6ull, 0x830a13896b78aaa9ull},
    {0xbe5691ef416bd60cull, 0x23cc986bc656d553ull},
    {0xedec366b11c6cb8full, 0x2cbfbe86b7ec8aa8ull},
    {0x94b3a202eb1c3f39ull, 0x7bf7d71432f3d6a9ull},
    {0xb9e08a83a5e34f07ull, 0xdaf5ccd93fb0cc53ull},
    {0xe858ad248f5c22c9ull, 0xd1b3400f8f9cff68ull},
    {0x91376c36d99995beull, 0x23100809b9c21fa1ull},
    {0xb58547448ffffb2dull, 0xabd40a0c2832a78aull},
    {0xe2e69915b3fff9f9ull, 0x16c90c8f323f516cull},
    {0x8dd01fad907ffc3bull, 0xae3da7d97f6792e3ull},
    {0xb1442798f49ffb4aull, 0x99cd11cfdf41779cull},
    {0xdd95317f31c7fa1dull, 0x40405643d711d583ull},
    {0x8a7d3eef7f1cfc52ull, 0x482835ea666b2572ull},
    {0xad1c8eab5ee43b66ull, 0xda3243650005eecfull},
    {0xd863b256369d4a40ull, 0x90bed43e40076a82ull},
    {0x873e4f75e2224e68ull, 0x5a7744a6e804a291ull},
    {0xa90de3535aaae202ull, 0x711515d0a205cb36ull},
    {0xd3515c2831559a83ull, 0x0d5a5b44ca873e03ull},
    {0x8412d9991ed58091ull, 0xe858790afe9486c2ull},
    {0xa5178fff668ae0b6ull, 0x626e974dbe39a872ull},
    {0xce5d73ff402d98e3ull, 0xfb0a3d212dc8128full},
    {0x80fa687f881c7f8eull, 0x7ce66634bc9d0b99ull},
    {0xa139029f6a239f72ull, 0x1c1fffc1ebc44e80ull},
    {0xc987434744ac874eull, 0xa327ffb266b56220ull},
    {0xfbe9141915d7a922ull, 0x4bf1ff9f0062baa8ull},
    {0x9d71ac8fada6c9b5ull, 0x6f773fc3603db4a9ull},
    {0xc4ce17b399107c22ull, 0xcb550fb4384d21d3ull},
    {0xf6019da07f549b2bull, 0x7e2a53a146606a48ull},
    {0x99c102844f94e0fbull, 0x2eda7444cbfc426dull},
    {0xc0314325637a1939ull, 0xfa911155fefb5308ull},
    {0xf03d93eebc589f88ull, 0x793555ab7eba27caull},
    {0x96267c7535b763b5ull, 0x4bc1558b2f3458deull},
    {0xbbb01b9283253ca2ull, 0x9eb1aaedfb016f16ull},
    {0xea9c227723ee8bcbull, 0x465e15a979c1cadcull},
    {0x92a1958a7675175full, 0x0bfacd89ec191ec9ull},
    {0xb749faed14125d36ull, 0xcef980ec671f667bull},
    {0xe51c79a85916f484ull, 0x82b7e12780e7401aull},
    {0x8f31cc0937ae58d2ull, 0xd1b2ecb8b0908810ull},
    {0xb2fe3f0b8599ef07ull, 0x861fa7e6dcb4aa15ull},
    {0xdfbdcece67006ac9ull, 0x67a791e093e1d49aull},
    {0x8bd6a141006042bdull, 0xe0c8bb2c5c6d24e0ull},
    {0xaecc49914078536dull, 0x58fae9f773886e18ull},
    {0xda7f5bf590966848ull, 0xaf39a475506a899eull},
    {0x888f99797a5e012dull, 0x6d8406c952429603ull},
    {0xaab37fd7d8f58178ull, 0xc8e5087ba6d33b83ull},
    {0xd5605fcdcf32e1d6ull, 0xfb1e4a9a90880a64ull},
    {0x855c3be0a17fcd26ull, 0x5cf2eea09a55067full},
    {0xa6b34ad8c9dfc06full, 0xf42faa48c0ea481eull},
    {0xd0601d8efc57b08bull, 0xf13b94daf124da26ull},
    {0x823c12795db6ce57ull, 0x76c53d08d6b70858ull},
    {0xa2cb1717b52481edull, 0x54768c4b0c64ca6eull},
    {0xcb7ddcdda26da268ull, 0xa9942f5dcf7dfd09ull},
    {0xfe5d54150b090b02ull, 0xd3f93b35435d7c4cull},
    {0x9efa548d26e5a6e1ull, 0xc47bc5014a1a6dafull},
    {0xc6b8e9b0709f109aull, 0x359ab6419ca1091bull},
    {0xf867241c8cc6d4c0ull, 0xc30163d203c94b62ull},
    {0x9b407691d7fc44f8ull, 0x79e0de63425dcf1dull},
    {0xc21094364dfb5636ull, 0x985915fc12f542e4ull},
    {0xf294b943e17a2bc4ull, 0x3e6f5b7b17b2939dull},
    {0x979cf3ca6cec5b5aull, 0xa705992ceecf9c42ull},
    {0xbd8430bd08277231ull, 0x50c6ff782a838353ull},
    {0xece53cec4a314ebdull, 0xa4f8bf5635246428ull},
    {0x940f4613ae5ed136ull, 0x871b7795e136be99ull},
    {0xb913179899f68584ull, 0x28e2557b59846e3full},
    {0xe757dd7ec07426e5ull, 0x331aeada2fe589cfull},
    {0x9096ea6f3848984full, 0x3ff0d2c85def7621ull},
    {0xb4bca50b065abe63ull, 0x0fed077a756b53a9ull},
    {0xe1ebce4dc7f16dfbull, 0xd3e8495912c62894ull},
    {0x8d3360f09cf6e4bdull, 0x64712dd7abbbd95cull},
    {0xb080392cc4349decull, 0xbd8d794d96aacfb3ull},
    {0xdca04777f541c567ull, 0xecf0d7a0fc5583a0ull},
    {0x89e42caaf9491b60ull, 0xf41686c49db57244ull},
    {0xac5d37d5b79b6239ull, 0x311c2875c522ced5ull},
    {0xd77485cb25823ac7ull, 0x7d633293366b828bull},
    {0x86a8d39ef77164bcull, 0xae5dff9c02033197ull},
    {0xa8530886b54dbdebull, 0xd9f57f830283fdfcull},
    {0xd267caa862a12d66ull, 0xd072df63c324fd7bull},
    {0x8380dea93da4bc60ull, 0x4247cb9e59f71e6dull},
    {0xa46116538d0deb78ull, 0x52d9be85f074e608ull},
    {0xcd795be870516656ull, 0x67902e276c921f8bull},
    {0x806bd9714632dff6ull, 0x00ba1cd8a3db53b6ull},
    {0xa086cfcd97bf97f3ull, 0x80e8a40eccd228a4ull},
    {0xc8a883c0fdaf7df0ull, 0x6122cd128006b2cdull},
    {0xfad2a4b13d1b5d6cull, 0x796b805720085f81ull},
    {0x9cc3a6eec6311a63ull, 0xcbe3303674053bb0ull},
    {0xc3f490aa77bd60fcull, 0xbedbfc4411068a9cull},
    {0xf4f1b4d515acb93bull, 0xee92fb5515482d44ull},
    {0x991711052d8bf3c5ull, 0x751bdd152d4d1c4aull},
    {0xbf5cd54678eef0b6ull, 0xd262d45a78a0635dull},
    {0xef340a98172aace4ull, 0x86fb897116c87c34ull},
    {0x9580869f0e7aac0eull, 0xd45d35e6ae3d4da0ull},
    {0xbae0a846d2195712ull, 0x8974836059cca109ull},
    {0xe998d258869facd7ull, 0x2bd1a438703fc94bull},
    {0x91ff83775423cc06ull, 0x7b6306a34627ddcfull},
    {0xb67f6455292cbf08ull, 0x1a3bc84c17b1d542ull},
    {0xe41f3d6a7377eecaull, 0x20caba5f1d9e4a93ull},
    {0x8e938662882af53eull, 0x547eb47b7282ee9cull},
    {0xb23867fb2a35b28dull, 0xe99e619a4f23aa43ull},
    {0xdec681f9f4c31f31ull, 0x6405fa00e2ec94d4ull},
    {0x8b3c113c38f9f37eull, 0xde83bc408dd3dd04ull},
    {0xae0b158b4738705eull, 0x9624ab50b148d445ull},
    {0xd98ddaee19068c76ull, 0x3badd624dd9b0957ull},
    {0x87f8a8d4cfa417c9ull, 0xe54ca5d70a80e5d6ull},
    {0xa9f6d30a038d1dbcull, 0x5e9fcf4ccd211f4cull},
    {0xd47487cc8470652bull, 0x7647c3200069671full},
    {0x84c8d4dfd2c63f3bull, 0x29ecd9f40041e073ull},
    {0xa5fb0a17c777cf09ull, 0xf468107100525890ull},
    {0xcf79cc9db955c2ccull, 0x7182148d4066eeb4ull},
    {0x81ac1fe293d599bfull, 0xc6f14cd848405530ull},
    {0xa21727db38cb002full, 0xb8ada00e5a506a7cull},
    {0xca9cf1d206fdc03bull, 0xa6d90811f0e4851cull},
    {0xfd442e4688bd304aull, 0x908f4a166d1da663ull},
    {0x9e4a9cec15763e2eull, 0x9a598e4e043287feull},
    {0xc5dd44271ad3cdbaull, 0x40eff1e1853f29fdull},
    {0xf7549530e188c128ull, 0xd12bee59e68ef47cull},
    {0x9a94dd3e8cf578b9ull, 0x82bb74f8301958ceull},
    {0xc13a148e3032d6e7ull, 0xe36a52363c1faf01ull},
    {0xf18899b1bc3f8ca1ull, 0xdc44e6c3cb279ac1ull},
    {0x96f5600f15a7b7e5ull, 0x29ab103a5ef8c0b9ull},
    {0xbcb2b812db11a5deull, 0x7415d448f6b6f0e7ull},
    {0xebdf661791d60f56ull, 0x111b495b3464ad21ull},
    {0x936b9fcebb25c995ull, 0xcab10dd900beec34ull},
    {0xb84687c269ef3bfbull, 0x3d5d514f40eea742ull},
    {0xe65829b3046b0afaull, 0x0cb4a5a3112a5112ull},
    {0x8ff71a0fe2c2e6dcull, 0x47f0e785eaba72abull},
    {0xb3f4e093db73a093ull, 0x59ed216765690f56ull},
    {0xe0f218b8d25088b8ull, 0x306869c13ec3532cull},
    {0x8c974f7383725573ull, 0x1e414218c73a13fbull},
    {0xafbd2350644eeacfull, 0xe5d1929ef90898faull},
    {0xdbac6c247d62a583ull, 0xdf45f746b74abf39ull},
    {0x894bc396ce5da772ull, 0x6b8bba8c328eb783ull},
    {0xab9eb47c81f5114full, 0x066ea92f3f326564ull},
    {0xd686619ba27255a2ull, 0xc80a537b0efefebdull},
    {0x8613fd0145877585ull, 0xbd06742ce95f5f36ull},
    {0xa798fc4196e952e7ull, 0x2c48113823b73704ull},
    {0xd17f3b51fca3a7a0ull, 0xf75a15862ca504c5ull},
    {0x82ef85133de648c4ull, 0x9a984d73dbe722fbull},
    {0xa3ab66580d5fdaf5ull, 0xc13e60d0d2e0ebbaull},
    {0xcc963fee10b7d1b3ull, 0x318df905079926a8ull},
    {0xffbbcfe994e5c61full, 0xfdf17746497f7052ull},
    {0x9fd561f1fd0f9bd3ull, 0xfeb6ea8bedefa633ull},
    {0xc7caba6e7c5382c8ull, 0xfe64a52ee96b8fc0ull},
    {0xf9bd690a1b68637bull, 0x3dfdce7aa3c673b0ull},
    {0x9c1661a651213e2dull, 0x06bea10ca65c084eull},
    {0xc31bfa0fe5698db8ull, 0x486e494fcff30a62ull},
    {0xf3e2f893dec3f126ull, 0x5a89dba3c3efccfaull},
    {0x986ddb5c6b3a76b7ull, 0xf89629465a75e01cull},
    {0xbe89523386091465ull, 0xf6bbb397f1135823ull},
    {0xee2ba6c0678b597full, 0x746aa07ded582e2cull},
    {0x94db483840b717efull, 0xa8c2a44eb4571cdcull},
    {0xba121a4650e4ddebull, 0x92f34d62616ce413ull},
    {0xe896a0d7e51e1566ull, 0x77b020baf9c81d17ull},
    {0x915e2486ef32cd60ull, 0x0ace1474dc1d122eull},
    {0xb5b5ada8aaff80b8ull, 0x0d819992132456baull},
    {0xe3231912d5bf60e6ull, 0x10e1fff697ed6c69ull},
    {0x8df5efabc5979c8full, 0xca8d3ffa1ef463c1ull},
    {0xb1736b96b6fd83b3ull, 0xbd308ff8a6b17cb2ull},
    {0xddd0467c64bce4a0ull, 0xac7cb3f6d05ddbdeull},
    {0x8aa22c0dbef60ee4ull, 0x6bcdf07a423aa96bull},
    {0xad4ab7112eb3929dull, 0x86c16c98d2c953c6ull},
    {0xd89d64d57a607744ull, 0xe871c7bf077ba8b7ull},
    {0x87625f056c7c4a8bull, 0x11471cd764ad4972ull},
    {0xa93af6c6c79b5d2dull, 0xd598e40d3dd89bcfull},
    {0xd389b47879823479ull, 0x4aff1d108d4ec2c3ull},
    {0x843610cb4bf160cbull, 0xcedf722a585139baull},
    {0xa54394fe1eedb8feull, 0xc2974eb4ee658828ull},
    {0xce947a3da6a9273eull, 0x733d226229feea32ull},
    {0x811ccc668829b887ull, 0x0806357d5a3f525full},
    {0xa163ff802a3426a8ull, 0xca07c2dcb0cf26f7ull},
    {0xc9bcff6034c13052ull, 0xfc89b393dd02f0b5ull},
    {0xfc2c3f3841f17c67ull, 0xbbac2078d443ace2ull},
    {0x9d9ba7832936edc0ull, 0xd54b944b84aa4c0dull},
    {0xc5029163f384a931ull, 0x0a9e795e65d4df11ull},
    {0xf64335bcf065d37dull, 0x4d4617b5ff4a16d5ull},
    {0x99ea0196163fa42eull, 0x504bced1bf8e4e45ull},
    {0xc06481fb9bcf8d39ull, 0xe45ec2862f71e1d6ull},
    {0xf07da27a82c37088ull, 0x5d767327bb4e5a4cull},
    {0x964e858c91ba2655ull, 0x3a6a07f8d510f86full},
    {0xbbe226efb628afeaull, 0x890489f70a55368bull},
    {0xeadab0aba3b2dbe5ull, 0x2b45ac74ccea842eull},
    {0x92c8ae6b464fc96full, 0x3b0b8bc90012929dull},
    {0xb77ada0617e3bbcbull, 0x09ce6ebb40173744ull},
    {0xe55990879ddcaabdull, 0xcc420a6a101d0515ull},
    {0x8f57fa54c2a9eab6ull, 0x9fa946824a12232dull},
    {0xb32df8e9f3546564ull, 0x47939822dc96abf9ull},
    {0xdff9772470297ebdull, 0x59787e2b93bc56f7ull},
    {0x8bfbea76c619ef36ull, 0x57eb4edb3c55b65aull},
    {0xaefae51477a06b03ull, 0xede622920b6b23f1ull},
    {0xdab99e59958885c4ull, 0xe95fab368e45ecedull},
    {0x88b402f7fd75539bull, 0x11dbcb0218ebb414ull},
    {0xaae103b5fcd2a881ull, 0xd652bdc29f26a119ull},
    {0xd59944a37c0752a2ull, 0x4be76d3346f0495full},
    {0x857fcae62d8493a5ull, 0x6f70a4400c562ddbull},
    {0xa6dfbd9fb8e5b88eull, 0xcb4ccd500f6bb952ull},
    {0xd097ad07a71f26b2ull, 0x7e2000a41346a7a7ull},
    {0x825ecc24c873782full, 0x8ed400668c0c28c8ull},
    {0xa2f67f2dfa90563bull, 0x728900802f0f32faull},
    {0xcbb41ef979346bcaull, 0x4f2b40a03ad2ffb9ull},
    {0xfea126b7d78186bcull, 0xe2f610c84987bfa8ull},
    {0x9f24b832e6b0f436ull, 0x0dd9ca7d2df4d7c9ull},
    {0xc6ede63fa05d3143ull, 0x91503d1c79720dbbull},
    {0xf8a95fcf88747d94ull, 0x75a44c6397ce912aull},
    {0x9b69dbe1b548ce7cull, 0xc986afbe3ee11abaull},
    {0xc24452da229b021bull, 0xfbe85badce996168ull},
    {0xf2d56790ab41c2a2ull, 0xfae27299423fb9c3ull},
    {0x97c560ba6b0919a5ull, 0xdccd879fc967d41aull},
    {0xbdb6b8e905cb600full, 0x5400e987bbc1c920ull},
    {0xed246723473e3813ull, 0x290123e9aab23b68ull},
    {0x9436c0760c86e30bull, 0xf9a0b6720aaf6521ull},
    {0xb94470938fa89bceull, 0xf808e40e8d5b3e69ull},
    {0xe7958cb87392c2c2ull, 0xb60b1d1230b20e04ull},
    {0x90bd77f3483bb9b9ull, 0xb1c6f22b5e6f48c2ull},
    {0xb4ecd5f01a4aa828ull, 0x1e38aeb6360b1af3ull},
    {0xe2280b6c20dd5232ull, 0x25c6da63c38de1b0ull},
    {0x8d590723948a535full, 0x579c487e5a38ad0eull},
    {0xb0af48ec79ace837ull, 0x2d835a9df0c6d851ull},
    {0xdcdb1b2798182244ull, 0xf8e431456cf88e65ull},
    {0x8a08f0f8bf0f156bull, 0x1b8e9ecb641b58ffull},
    {0xac8b2d36eed2dac5ull, 0xe272467e3d222f3full},
    {0xd7adf884aa879177ull, 0x5b0ed81dcc6abb0full},
    {0x86ccbb52ea94baeaull, 0x98e947129fc2b4e9ull},
    {0xa87fea27a539e9a5ull, 0x3f2398d747b36224ull},
    {0xd29fe4b18e88640eull, 0x8eec7f0d19a03aadull},
    {0x83a3eeeef9153e89ull, 0x1953cf68300424acull},
    {0xa48ceaaab75a8e2bull, 0x5fa8c3423c052dd7ull},
    {0xcdb02555653131b6ull, 0x3792f412cb06794dull},
    {0x808e17555f3ebf11ull, 0xe2bbd88bbee40bd0ull},
    {0xa0b19d2ab70e6ed6ull, 0x5b6aceaeae9d0ec4ull},
    {0xc8de047564d20a8bull, 0xf245825a5a445275ull},
    {0xfb158592be068d2eull, 0xeed6e2f0f0d56712ull},
    {0x9ced737bb6c4183dull, 0x55464dd69685606bull},
    {0xc428d05aa4751e4cull, 0xaa97e14c3c26b886ull},
    {0xf53304714d9265dfull, 0xd53dd99f4b3066a8ull},
    {0x993fe2c6d07b7fabull, 0xe546a8038efe4029ull},
    {0xbf8fdb78849a5f96ull, 0xde98520472bdd033ull},
    {0xef73d256a5c0f77cull, 0x963e66858f6d4440ull},
    {0x95a8637627989aadull, 0xdde7001379a44aa8ull},
    {0xbb127c53b17ec159ull, 0x5560c018580d5d52ull},
    {0xe9d71b689dde71afull, 0xaab8f01e6e10b4a6ull},
    {0x9226712162ab070dull, 0xcab3961304ca70e8ull},
    {0xb6b00d69bb55c8d1ull, 0x3d607b97c5fd0d22ull},
    {0xe45c10c42a2b3b05ull, 0x8cb89a7db77c506aull},
    {0x8eb98a7a9a5b04e3ull, 0x77f3608e92adb242ull},
    {0xb267ed1940f1c61cull, 0x55f038b237591ed3ull},
    {0xdf01e85f912e37a3ull, 0x6b6c46dec52f6688ull},
    {0x8b61313bbabce2c6ull, 0x2323ac4b3b3da015ull},
    {0xae397d8aa96c1b77ull, 0xabec975e0a0d081aull},
    {0xd9c7dced53c72255ull, 0x96e7bd358c904a21ull},
    {0x881cea14545c7575ull, 0x7e50d64177da2e54ull},
    {0xaa242499697392d2ull, 0xdde50bd1d5d0b9e9ull},
    {0xd4ad2dbfc3d07787ull, 0x955e4ec64b44e864ull},
    {0x84ec3c97da624ab4ull, 0xbd5af13bef0b113eull},
    {0xa6274bbdd0fadd61ull, 0xecb1ad8aeacdd58eull},
    {0xcfb11ead453994baull, 0x67de18eda5814af2ull},
    {0x81ceb32c4b43fcf4ull, 0x80eacf948770ced7ull},
    {0xa2425ff75e14fc31ull, 0xa1258379a94d028dull},
    {0xcad2f7f5359a3b3eull, 0x096ee45813a04330ull},
    {0xfd87b5f28300ca0dull, 0x8bca9d6e188853fcull},
    {0x9e74d1b791e07e48ull, 0x775ea264cf55347dull},
    {0xc612062576589ddaull, 0x95364afe032a819dull},
    {0xf79687aed3eec551ull, 0x3a83ddbd83f52204ull},
    {0x9abe14cd44753b52ull, 0xc4926a9672793542ull},
    {0xc16d9a0095928a27ull, 0x75b7053c0f178293ull},
    {0xf1c90080baf72cb1ull, 0x5324c68b12dd6338ull},
    {0x971da05074da7beeull, 0xd3f6fc16ebca5e03ull},
    {0xbce5086492111aeaull, 0x88f4bb1ca6bcf584ull},
    {0xec1e4a7db69561a5ull, 0x2b31e9e3d06c32e5ull},
    {0x9392ee8e921d5d07ull, 0x3aff322e62439fcfull},
    {0xb877aa3236a4b449ull, 0x09befeb9fad487c2ull},
    {0xe69594bec44de15bull, 0x4c2ebe687989a9b3ull},
    {0x901d7cf73ab0acd9ull, 0x0f9d37014bf60a10ull},
    {0xb424dc35095cd80full, 0x538484c19ef38c94ull},
    {0xe12e13424bb40e13ull, 0x2865a5f206b06fb9ull},
    {0x8cbccc096f5088cbull, 0xf93f87b7442e45d3ull},
    {0xafebff0bcb24aafeull, 0xf78f69a51539d748ull},
    {0xdbe6fecebdedd5beull, 0xb573440e5a884d1bull},
    {0x89705f4136b4a597ull, 0x31680a88f8953030ull},
    {0xabcc77118461cefcull, 0xfdc20d2b36ba7c3dull},
    {0xd6bf94d5e57a42bcull, 0x3d32907604691b4cull},
    {0x8637bd05af6c69b5ull, 0xa63f9a49c2c1b10full},
    {0xa7c5ac471b478423ull, 0x0fcf80dc33721d53ull},
    {0xd1b71758e219652bull, 0xd3c36113404ea4a8ull},
    {0x83126e978d4fdf3bull, 0x645a1cac083126e9ull},
    {0xa3d70a3d70a3d70aull, 0x3d70a3d70a3d70a3ull},
    {0xccccccccccccccccull, 0xccccccccccccccccull},
    {0x8000000000000000ull, 0x0000000000000000ull},
    {0xa000000000000000ull, 0x0000000000000000ull},
    {0xc800000000000000ull, 0x0000000000000000ull},
    {0xfa00000000000000ull, 0x0000000000000000ull},
    {0x9c40000000000000ull, 0x0000000000000000ull},
    {0xc350000000000000ull, 0x0000000000000000ull},
    {0xf424000000000000ull, 0x0000000000000000ull},
    {0x9896800000000000ull, 0x0000000000000000ull},
    {0xbebc200000000000ull, 0x0000000000000000ull},
    {0xee6b280000000000ull, 0x0000000000000000ull},
    {0x9502f90000000000ull, 0x0000000000000000ull},
    {0xba43b74000000000ull, 0x0000000000000000ull},
    {0xe8d4a51000000000ull, 0x0000000000000000ull},
    {0x9184e72a00000000ull, 0x0000000000000000ull},
    {0xb5e620f480000000ull, 0x0000000000000000ull},
    {0xe35fa931a0000000ull, 0x0000000000000000ull},
    {0x8e1bc9bf04000000ull, 0x0000000000000000ull},
    {0xb1a2bc2ec5000000ull, 0x0000000000000000ull},
    {0xde0b6b3a76400000ull, 0x0000000000000000ull},
    {0x8ac7230489e80000ull, 0x0000000000000000ull},
    {0xad78ebc5ac620000ull, 0x0000000000000000ull},
    {0xd8d726b7177a8000ull, 0x0000000000000000ull},
    {0x878678326eac9000ull, 0x0000000000000000ull},
    {0xa968163f0a57b400ull, 0x0000000000000000ull},
    {0xd3c21bcecceda100ull, 0x0000000000000000ull},
    {0x84595161401484a0ull, 0x0000000000000000ull},
    {0xa56fa5b99019a5c8ull, 0x0000000000000000ull},
    {0xcecb8f27f4200f3aull, 0x0000000000000000ull},
    {0x813f3978f8940984ull, 0x4000000000000000ull},
    {0xa18f07d736b90be5ull, 0x5000000000000000ull},
    {0xc9f2c9cd04674edeull, 0xa400000000000000ull},
    {0xfc6f7c4045812296ull, 0x4d00000000000000ull},
    {0x9dc5ada82b70b59dull, 0xf020000000000000ull},
    {0xc5371912364ce305ull, 0x6c28000000000000ull},
    {0xf684df56c3e01bc6ull, 0xc732000000000000ull},
    {0x9a130b963a6c115cull, 0x3c7f400000000000ull},
    {0xc097ce7bc90715b3ull, 0x4b9f100000000000ull},
    {0xf0bdc21abb48db20ull, 0x1e86d40000000000ull},
    {0x96769950b50d88f4ull, 0x1314448000000000ull},
    {0xbc143fa4e250eb31ull, 0x17d955a000000000ull},
    {0xeb194f8e1ae525fdull, 0x5dcfab0800000000ull},
    {0x92efd1b8d0cf37beull, 0x5aa1cae500000000ull},
    {0xb7abc627050305adull, 0xf14a3d9e40000000ull},
    {0xe596b7b0c643c719ull, 0x6d9ccd05d0000000ull},
    {0x8f7e32ce7bea5c6full, 0xe4820023a2000000ull},
    {0xb35dbf821ae4f38bull, 0xdda2802c8a800000ull},
    {0xe0352f62a19e306eull, 0xd50b2037ad200000ull},
    {0x8c213d9da502de45ull, 0x4526f422cc340000ull},
    {0xaf298d050e4395d6ull, 0x9670b12b7f410000ull},
    {0xdaf3f04651d47b4cull, 0x3c0cdd765f114000ull},
    {0x88d8762bf324cd0full, 0xa5880a69fb6ac800ull},
    {0xab0e93b6efee0053ull, 0x8eea0d047a457a00ull},
    {0xd5d238a4abe98068ull, 0x72a4904598d6d880ull},
    {0x85a36366eb71f041ull, 0x47a6da2b7f864750ull},
    {0xa70c3c40a64e6c51ull, 0x999090b65f67d924ull},
    {0xd0cf4b50cfe20765ull, 0xfff4b4e3f741cf6dull},
    {0x82818f1281ed449full, 0xbff8f10e7a8921a4ull},
    {0xa321f2d7226895c7ull, 0xaff72d52192b6a0dull},
    {0xcbea6f8ceb02bb39ull, 0x9bf4f8a69f764490ull},
    {0xfee50b7025c36a08ull, 0x02f236d04753d5b4ull},
    {0x9f4f2726179a2245ull, 0x01d762422c946590ull},
    {0xc722f0ef9d80aad6ull, 0x424d3ad2b7b97ef5ull},
    {0xf8ebad2b84e0d58bull, 0xd2e0898765a7deb2ull},
    {0x9b934c3b330c8577ull, 0x63cc55f49f88eb2full},
    {0xc2781f49ffcfa6d5ull, 0x3cbf6b71c76b25fbull},
    {0xf316271c7fc3908aull, 0x8bef464e3945ef7aull},
    {0x97edd871cfda3a56ull, 0x97758bf0e3cbb5acull},
    {0xbde94e8e43d0c8ecull, 0x3d52eeed1cbea317ull},
    {0xed63a231d4c4fb27ull, 0x4ca7aaa863ee4bddull},
    {0x945e455f24fb1cf8ull, 0x8fe8caa93e74ef6aull},
    {0xb975d6b6ee39e436ull, 0xb3e2fd538e122b44ull},
    {0xe7d34c64a9c85d44ull, 0x60dbbca87196b616ull},
    {0x90e40fbeea1d3a4aull, 0xbc8955e946fe31cdull},
    {0xb51d13aea4a488ddull, 0x6babab6398bdbe41ull},
    {0xe264589a4dcdab14ull, 0xc696963c7eed2dd1ull},
    {0x8d7eb76070a08aecull, 0xfc1e1de5cf543ca2ull},
    {0xb0de65388cc8ada8ull, 0x3b25a55f43294bcbull},
    {0xdd15fe86affad912ull, 0x49ef0eb713f39ebeull},
    {0x8a2dbf142dfcc7abull, 0x6e3569326c784337ull},
    {0xacb92ed9397bf996ull, 0x49c2c37f07965404ull},
    {0xd7e77a8f87daf7fbull, 0xdc33745ec97be906ull},
    {0x86f0ac99b4e8dafdull, 0x69a028bb3ded71a3ull},
    {0xa8acd7c0222311bcull, 0xc40832ea0d68ce0cull},
    {0xd2d80db02aabd62bull, 0xf50a3fa490c30190ull},
    {0x83c7088e1aab65dbull, 0x792667c6da79e0faull},
    {0xa4b8cab1a1563f52ull, 0x577001b891185938ull},
    {0xcde6fd5e09abcf26ull, 0xed4c0226b55e6f86ull},
    {0x80b05e5ac60b6178ull, 0x544f8158315b05b4ull},
    {0xa0dc75f1778e39d6ull, 0x696361ae3db1c721ull},
    {0xc913936dd571c84cull, 0x03bc3a19cd1e38e9ull},
    {0xfb5878494ace3a5full, 0x04ab48a04065c723ull},
    {0x9d174b2dcec0e47bull, 0x62eb0d64283f9c76ull},
    {0xc45d1df942711d9aull, 0x3ba5d0bd324f8394ull},
    {0xf5746577930d6500ull, 0xca8f44ec7ee36479ull},
    {0x9968bf6abbe85f20ull, 0x7e998b13cf4e1ecbull},
    {0xbfc2ef456ae276e8ull, 0x9e3fedd8c321a67eull},
    {0xefb3ab16c59b14a2ull, 0xc5cfe94ef3ea101eull},
    {0x95d04aee3b80ece5ull, 0xbba1f1d158724a12ull},
    {0xbb445da9ca61281full, 0x2a8a6e45ae8edc97ull},
    {0xea1575143cf97226ull, 0xf52d09d71a3293bdull},
    {0x924d692ca61be758ull, 0x593c2626705f9c56ull},
    {0xb6e0c377cfa2e12eull, 0x6f8b2fb00c77836cull},
    {0xe498f455c38b997aull, 0x0b6dfb9c0f956447ull},
    {0x8edf98b59a373fecull, 0x4724bd4189bd5eacull},
    {0xb2977ee300c50fe7ull, 0x58edec91ec2cb657ull},
    {0xdf3d5e9bc0f653e1ull, 0x2f2967b66737e3edull},
    {0x8b865b215899f46cull, 0xbd79e0d20082ee74ull},
    {0xae67f1e9aec07187ull, 0xecd8590680a3aa11ull},
    {0xda01ee641a708de9ull, 0xe80e6f4820cc9495ull},
    {0x884134fe908658b2ull, 0x3109058d147fdcddull},
    {0xaa51823e34a7eedeull, 0xbd4b46f0599fd415ull},
    {0xd4e5e2cdc1d1ea96ull, 0x6c9e18ac7007c91aull},
    {0x850fadc09923329eull, 0x03e2cf6bc604ddb0ull},
    {0xa6539930bf6bff45ull, 0x84db8346b786151cull},
    {0xcfe87f7cef46ff16ull, 0xe612641865679a63ull},
    {0x81f14fae158c5f6eull, 0x4fcb7e8f3f60c07eull},
    {0xa26da3999aef7749ull, 0xe3be5e330f38f09dull},
    {0xcb090c8001ab551cull, 0x5cadf5bfd3072cc5ull},
    {0xfdcb4fa002162a63ull, 0x73d9732fc7c8f7f6ull},
    {0x9e9f11c4014dda7eull, 0x2867e7fddcdd9afaull},
    {0xc646d63501a1511dull, 0xb281e1fd541501b8ull},
    {0xf7d88bc24209a565ull, 0x1f225a7ca91a4226ull},
    {0x9ae757596946075full, 0x3375788de9b06958ull},
    {0xc1a12d2fc3978937ull, 0x0052d6b1641c83aeull},
    {0xf209787bb47d6b84ull, 0xc0678c5dbd23a49aull},
    {0x9745eb4d50ce6332ull, 0xf840b7ba963646e0ull},
    {0xbd176620a501fbffull, 0xb650e5a93bc3d898ull},
    {0xec5d3fa8ce427affull, 0xa3e51f138ab4cebeull},
    {0x93ba47c980e98cdfull, 0xc66f336c36b10137ull},
    {0xb8a8d9bbe123f017ull, 0xb80b0047445d4184ull},
    {0xe6d3102ad96cec1dull, 0xa60dc059157491e5ull},
    {0x9043ea1ac7e41392ull, 0x87c89837ad68db2full},
    {0xb454e4a179dd1877ull, 0x29babe4598c311fbull},
    {0xe16a1dc9d8545e94ull, 0xf4296dd6fef3d67aull},
    {0x8ce2529e2734bb1dull, 0x1899e4a65f58660cull},
    {0xb01ae745b101e9e4ull, 0x5ec05dcff72e7f8full},
    {0xdc21a1171d42645dull, 0x76707543f4fa1f73ull},
    {0x899504ae72497ebaull, 0x6a06494a791c53a8ull},
    {0xabfa45da0edbde69ull, 0x0487db9d17636892ull},
    {0xd6f8d7509292d603ull, 0x45a9d2845d3c42b6ull},
    {0x865b86925b9bc5c2ull, 0x0b8a2392ba45a9b2ull},
    {0xa7f26836f282b732ull, 0x8e6cac7768d7141eull},
    {0xd1ef0244af2364ffull, 0x3207d795430cd926ull},
    {0x8335616aed761f1full, 0x7f44e6bd49e807b8ull},
    {0xa402b9c5a8d3a6e7ull, 0x5f16206c9c6209a6ull},
    {0xcd036837130890a1ull, 0x36dba887c37a8c0full},
    {0x802221226be55a64ull, 0xc2494954da2c9789ull},
    {0xa02aa96b06deb0fdull, 0xf2db9baa10b7bd6cull},
    {0xc83553c5c8965d3dull, 0x6f92829494e5acc7ull},
    {0xfa42a8b73abbf48cull, 0xcb772339ba1f17f9ull},
    {0x9c69a97284b578d7ull, 0xff2a760414536efbull},
    {0xc38413cf25e2d70dull, 0xfef5138519684abaull},
    {0xf46518c2ef5b8cd1ull, 0x7eb258665fc25d69ull},
    {0x98bf2f79d5993802ull, 0xef2f773ffbd97a61ull},
    {0xbeeefb584aff8603ull, 0xaafb550ffacfd8faull},
    {0xeeaaba2e5dbf6784ull, 0x95ba2a53f983cf38ull},
    {0x952ab45cfa97a0b2ull, 0xdd945a747bf26183ull},
    {0xba756174393d88dfull, 0x94f971119aeef9e4ull},
    {0xe912b9d1478ceb17ull, 0x7a37cd5601aab85dull},
    {0x91abb422ccb812eeull, 0xac62e055c10ab33aull},
    {0xb616a12b7fe617aaull, 0x577b986b314d6009ull},
    {0xe39c49765fdf9d94ull, 0xed5a7e85fda0b80bull},
    {0x8e41ade9fbebc27dull, 0x14588f13be847307ull},
    {0xb1d219647ae6b31cull, 0x596eb2d8ae258fc8ull},
    {0xde469fbd99a05fe3ull, 0x6fca5f8ed9aef3bbull},
    {0x8aec23d680043beeull, 0x25de7bb9480d5854ull},
    {0xada72ccc20054ae9ull, 0xaf561aa79a10ae6aull},
    {0xd910f7ff28069da4ull, 0x1b2ba1518094da04ull},
    {0x87aa9aff79042286ull, 0x90fb44d2f05d0842ull},
    {0xa99541bf57452b28ull, 0x353a1607ac744a53ull},
    {0xd3fa922f2d1675f2ull, 0x42889b8997915ce8ull},
    {0x847c9b5d7c2e09b7ull, 0x69956135febada11ull},
    {0xa59bc234db398c25ull, 0x43fab9837e699095ull},
    {0xcf02b2c21207ef2eull, 0x94f967e45e03f4bbull},
    {0x8161afb94b44f57dull, 0x1d1be0eebac278f5ull},
    {0xa1ba1ba79e1632dcull, 0x6462d92a69731732ull},
    {0xca28a291859bbf93ull, 0x7d7b8f7503cfdcfeull},
    {0xfcb2cb35e702af78ull, 0x5cda735244c3d43eull},
    {0x9defbf01b061adabull, 0x3a0888136afa64a7ull},
    {0xc56baec21c7a1916ull, 0x088aaa1845b8fdd0ull},
    {0xf6c69a72a3989f5bull, 0x8aad549e57273d45ull},
    {0x9a3c2087a63f6399ull, 0x36ac54e2f678864bull},
    {0xc0cb28a98fcf3c7full, 0x84576a1bb416a7ddull},
    {0xf0fdf2d3f3c30b9full, 0x656d44a2a11c51d5ull},
    {0x969eb7c47859e743ull, 0x9f644ae5a4b1b325ull},
    {0xbc4665b596706114ull, 0x873d5d9f0dde1feeull},
    {0xeb57ff22fc0c7959ull, 0xa90cb506d155a7eaull},
    {0x9316ff75dd87cbd8ull, 0x09a7f12442d588f2ull},
    {0xb7dcbf5354e9beceull, 0x0c11ed6d538aeb2full},
    {0xe5d3ef282a242e81ull, 0x8f1668c8a86da5faull},
    {0x8fa475791a569d10ull, 0xf96e017d694487bcull},
    {0xb38d92d760ec4455ull, 0x37c981dcc395a9acull},
    {0xe070f78d3927556aull, 0x85bbe253f47b1417ull},
    {0x8c469ab843b89562ull, 0x93956d7478ccec8eull},
    {0xaf58416654a6babbull, 0x387ac8d1970027b2ull},
    {0xdb2e51bfe9d0696aull, 0x06997b05fcc0319eull},
    {0x88fcf317f22241e2ull, 0x441fece3bdf81f03ull},
    {0xab3c2fddeeaad25aull, 0xd527e81cad7626c3ull},
    {0xd60b3bd56a5586f1ull, 0x8a71e223d8d3b074ull},
    {0x85c7056562757456ull, 0xf6872d5667844e49ull},
    {0xa738c6bebb12d16cull, 0xb428f8ac016561dbull},
    {0xd106f86e69d785c7ull, 0xe13336d701beba52ull},
    {0x82a45b450226b39cull, 0xecc0024661173473ull},
    {0xa34d721642b06084ull, 0x27f002d7f95d0190ull},
    {0xcc20ce9bd35c78a5ull, 0x31ec038df7b441f4ull},
    {0xff290242c83396ceull, 0x7e67047175a15271ull},
    {0x9f79a169bd203e41ull, 0x0f0062c6e984d386ull},
    {0xc75809c42c684dd1ull, 0x52c07b78a3e60868ull},
    {0xf92e0c3537826145ull, 0xa7709a56ccdf8a82ull},
    {0x9bbcc7a142b17ccbull, 0x88a66076400bb691ull},
    {0xc2abf989935ddbfeull, 0x6acff893d00ea435ull},
    {0xf356f7ebf83552feull, 0x0583f6b8c4124d43ull},
    {0x98165af37b2153deull, 0xc3727a337a8b704aull},
    {0xbe1bf1b059e9a8d6ull, 0x744f18c0592e4c5cull},
    {0xeda2ee1c7064130cull, 0x1162def06f79df73ull},
    {0x9485d4d1c63e8be7ull, 0x8addcb5645ac2ba8ull},
    {0xb9a74a0637ce2ee1ull, 0x6d953e2bd7173692ull},
    {0xe8111c87c5c1ba99ull, 0xc8fa8db6ccdd0437ull},
    {0x910ab1d4db9914a0ull, 0x1d9c9892400a22a2ull},
    {0xb54d5e4a127f59c8ull, 0x2503beb6d00cab4bull},
    {0xe2a0b5dc971f303aull, 0x2e44ae64840fd61dull},
    {0x8da471a9de737e24ull, 0x5ceaecfed289e5d2ull},
    {0xb10d8e1456105dadull, 0x7425a83e872c5f47ull},
    {0xdd50f1996b947518ull, 0xd12f124e28f77719ull},
    {0x8a5296ffe33cc92full, 0x82bd6b70d99aaa6full},
    {0xace73cbfdc0bfb7bull, 0x636cc64d1001550bull},
    {0xd8210befd30efa5aull, 0x3c47f7e05401aa4eull},
    {0x8714a775e3e95c78ull, 0x65acfaec34810a71ull},
    {0xa8d9d1535ce3b396ull, 0x7f1839a741a14d0dull},
    {0xd31045a8341ca07cull, 0x1ede48111209a050ull},
    {0x83ea2b892091e44dull, 0x934aed0aab460432ull},
    {0xa4e4b66b68b65d60ull, 0xf81da84d5617853full},
    {0xce1de40642e3f4b9ull, 0x36251260ab9d668eull},
    {0x80d2ae83e9ce78f3ull, 0xc1d72b7c6b426019ull},
    {0xa1075a24e4421730ull, 0xb24cf65b8612f81full},
    {0xc94930ae1d529cfcull, 0xdee033f26797b627ull},
    {0xfb9b7cd9a4a7443cull, 0x169840ef017da3b1ull},
    {0x9d412e0806e88aa5ull, 0x8e1f289560ee864eull},
    {0xc491798a08a2ad4eull, 0xf1a6f2bab92a27e2ull},
    {0xf5b5d7ec8acb58a2ull, 0xae10af696774b1dbull},
    {0x9991a6f3d6bf1765ull, 0xacca6da1e0a8ef29ull},
    {0xbff610b0cc6edd3full, 0x17fd090a58d32af3ull},
    {0xeff394dcff8a948eull, 0xddfc4b4cef07f5b0ull},
    {0x95f83d0a1fb69cd9ull, 0x4abdaf101564f98eull},
    {0xbb764c4ca7a4440full, 0x9d6d1ad41abe37f1ull},
    {0xea53df5fd18d5513ull, 0x84c86189216dc5edull},
    {0x92746b9be2f8552cull, 0x32fd3cf5b4e49bb4ull},
    {0xb7118682dbb66a77ull, 0x3fbc8c33221dc2a1ull},
    {0xe4d5e82392a40515ull, 0x0fabaf3feaa5334aull},
    {0x8f05b1163ba6832dull, 0x29cb4d87f2a7400eull},
    {0xb2c71d5bca9023f8ull, 0x743e20e9ef511012ull},
    {0xdf78e4b2bd342cf6ull, 0x914da9246b255416ull},
    {0x8bab8eefb6409c1aull, 0x1ad089b6c2f7548eull},
    {0xae9672aba3d0c320ull, 0xa184ac2473b529b1ull},
    {0xda3c0f568cc4f3e8ull, 0xc9e5d72d90a2741eull},
    {0x8865899617fb1871ull, 0x7e2fa67c7a658892ull},
    {0xaa7eebfb9df9de8dull, 0xddbb901b98feeab7ull},
    {0xd51ea6fa85785631ull, 0x552a74227f3ea565ull},
    {0x8533285c936b35deull, 0xd53a88958f87275full},
    {0xa67ff273b8460356ull, 0x8a892abaf368f137ull},
    {0xd01fef10a657842cull, 0x2d2b7569b0432d85ull},
    {0x8213f56a67f6b29bull, 0x9c3b29620e29fc73ull},
    {0xa298f2c501f45f42ull, 0x8349f3ba91b47b8full},
    {0xcb3f2f7642717713ull, 0x241c70a936219a73ull},
    {0xfe0efb53d30dd4d7ull, 0xed238cd383aa0110ull},
    {0x9ec95d1463e8a506ull, 0xf4363804324a40aaull},
    {0xc67bb4597ce2ce48ull, 0xb143c6053edcd0d5ull},
    {0xf81aa16fdc1b81daull, 0xdd94b7868e94050aull},
    {0x9b10a4e5e9913128ull, 0xca7cf2b4191c8326ull},
    {0xc1d4ce1f63f57d72ull, 0xfd1c2f611f63a3f0ull},
    {0xf24a01a73cf2dccfull, 0xbc633b39673c8cecull},
    {0x976e41088617ca01ull, 0xd5be0503e085d813ull},
    {0xbd49d14aa79dbc82ull, 0x4b2d8644d8a74e18ull},
    {0xec9c459d51852ba2ull, 0xddf8e7d60ed1219eull},
    {0x93e1ab8252f33b45ull, 0xcabb90e5c942b503ull},
    {0xb8da1662e7b00a17ull, 0x3d6a751f3b936243ull},
    {0xe7109bfba19c0c9dull, 0x0cc512670a783ad4ull},
    {0x906a617d450187e2ull, 0x27fb2b80668b24c5ull},
    {0xb484f9dc9641e9daull, 0xb1f9f660802dedf6ull},
    {0xe1a63853bbd26451ull, 0x5e7873f8a0396973ull},
    {0x8d07e33455637eb2ull, 0xdb0b487b6423e1e8ull},
    {0xb049dc016abc5e5full, 0x91ce1a9a3d2cda62ull},
    {0xdc5c5301c56b75f7ull, 0x7641a140cc7810fbull},
    {0x89b9b3e11b6329baull, 0xa9e904c87fcb0a9dull},
    {0xac2820d9623bf429ull, 0x546345fa9fbdcd44ull},
    {0xd732290fbacaf133ull, 0xa97c177947ad4095ull},
    {0x867f59a9d4bed6c0ull, 0x49ed8eabcccc485dull},
    {0xa81f301449ee8c70ull, 0x5c68f256bfff5a74ull},
    {0xd226fc195c6a2f8cull, 0x73832eec6fff3111ull},
    {0x83585d8fd9c25db7ull, 0xc831fd53c5ff7eabull},
    {0xa42e74f3d032f525ull, 0xba3e7ca8b77f5e55ull},
    {0xcd3a1230c43fb26full, 0x28ce1bd2e55f35ebull},
    {0x80444b5e7aa7cf85ull, 0x7980d163cf5b81b3ull},
    {0xa0555e361951c366ull, 0xd7e105bcc332621full},
    {0xc86ab5c39fa63440ull, 0x8dd9472bf3fefaa7ull},
    {0xfa856334878fc150ull, 0xb14f98f6f0feb951ull},
    {0x9c935e00d4b9d8d2ull, 0x6ed1bf9a569f33d3ull},
    {0xc3b8358109e84f07ull, 0x0a862f80ec4700c8ull},
    {0xf4a642e14c6262c8ull, 0xcd27bb612758c0faull},
    {0x98e7e9cccfbd7dbdull, 0x8038d51cb897789cull},
    {0xbf21e44003acdd2cull, 0xe0470a63e6bd56c3ull},
    {0xeeea5d5004981478ull, 0x1858ccfce06cac74ull},
    {0x95527a5202df0ccbull, 0x0f37801e0c43ebc8ull},
    {0xbaa718e68396cffdull, 0xd30560258f54e6baull},
    {0xe950df20247c83fdull, 0x47c6b82ef32a2069ull},
    {0x91d28b7416cdd27eull, 0x4cdc331d57fa5441ull},
    {0xb6472e511c81471dull, 0xe0133fe4adf8e952ull},
    {0xe3d8f9e563a198e5ull, 0x58180fddd97723a6ull},
    {0x8e679c2f5e44ff8full, 0x570f09eaa7ea7648ull},
};
