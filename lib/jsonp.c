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
#define SNIP_MAX 32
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
    if (na < nb) {
        char snip[SNIP_MAX * 4 + 8];
        snippet(snip, sizeof snip, na, nb);
        snprintf(e->text, sizeof e->text, "%s near '%s'", msg, snip);
    } else if (at >= P->end && P->end) {
        snprintf(e->text, sizeof e->text, "%s near end of file", msg);
    } else {
        snprintf(e->text, sizeof e->text, "%s", msg);
    }
    /* a cut text must not end inside a UTF-8 sequence */
    size_t n = strlen(e->text);
    if (n == sizeof e->text - 1) {
        size_t k = n;
        while (k > 0 && ((uchar)e->text[k - 1] & 0xC0) == 0x80) k--;
        if (k > 0 && (uchar)e->text[k - 1] >= 0xC0) {
            size_t want = (uchar)e->text[k - 1] >= 0xF0 ? 4 : (uchar)e->text[k - 1] >= 0xE0 ? 3 : 2;
            if (n - (k - 1) < want) e->text[k - 1] = 0;
        }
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
    if (P->err) snprintf(P->err->text, sizeof P->err->text, "out of memory");
    return NULL;
}

static inline int is_word(uchar c)
{
    return (c >= '0' && c <= '9') || ((c | 0x20) >= 'a' && (c | 0x20) <= 'z') || c == '.' || c == '+' || c == '-' ||
           c == '_';
}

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
            if (str_special(x)) break;
            p += 8;
        }
        uchar c = 0;
        while (p < end && (c = *p) >= 0x20 && c < 0x80 && c != '"' && c != '\\') p++;
        if (p == end) return fail(P, end, q, end, "premature end of input");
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

static const double pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static inline int is_digit(uchar c) { return c >= '0' && c <= '9'; }

/* The number token at p (p[0] is '-' or a digit) into *v; the byte after it,
   or NULL (error set). */
static const uchar *parse_number(jp_parser *P, const uchar *p, jp_value *v)
{
    const uchar *s = p, *end = P->end;
    int neg = 0, integer = 1, many = 0;
    uint64_t m = 0; /* the first 19 significant digits */
    int nd = 0;     /* digits in m */
    long e10 = 0;   /* from the fraction digits taken into m */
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
        long x = 0;
        do {
            if (x < 100000) x = x * 10 + (*p - '0');
            p++;
        } while (p < end && is_digit(*p));
        e10 += eneg ? -x : x;
    }
    if (p < end && is_word(*p)) return fail(P, p, s, word_end(P, p), "invalid number");

    double d;
#if FLT_EVAL_METHOD == 0
    if (!many) {
        if (m == 0) {
            d = 0.0;
            goto done;
        }
        if (m <= (1ull << 53)) {
            if (e10 >= -22 && e10 <= 22) {
                d = (double)m;
                d = e10 < 0 ? d / pow10_exact[-e10] : d * pow10_exact[e10];
                goto done;
            }
            if (e10 > 22 && e10 <= 22 + 15) {
                /* m · 10^(e10 − 22) still exact below 2^53, then one rounding */
                uint64_t mm = m;
                long k = e10 - 22;
                while (k-- > 0 && mm <= (1ull << 53)) mm *= 10;
                if (mm <= (1ull << 53)) {
                    d = (double)mm * 1e22;
                    goto done;
                }
            }
        }
    }
#else
    (void)many;
    (void)m;
    (void)neg;
#endif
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
        d = strtod(buf, &ep);
        int bad = ep != buf + len;
        if (buf != local) P->al.release(P->al.ctx, buf);
        if (bad) return fail(P, s, s, p, "invalid number");
        if (isinf(d)) return fail(P, s, s, p, "number out of range");
        v->type = JP_NUMBER;
        v->n = 0;
        v->is_integer = integer;
        v->u.num = d;
        return p;
    }
#if FLT_EVAL_METHOD == 0
done:
    v->type = JP_NUMBER;
    v->n = 0;
    v->is_integer = integer;
    v->u.num = neg ? -d : d;
    return p;
#endif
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

static inline const uchar *skip_ws(const uchar *p, const uchar *end)
{
    while (p < end) {
        uchar c = *p;
        if (c > ' ' || (c != ' ' && c != '\n' && c != '\r' && c != '\t')) break;
        p++;
    }
    return p;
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
    jp_value v;
    jp_frame *f;
    p = skip_ws(p, end);

value:
    if (p == end) return fail(P, p, p, p, "unexpected token");
    switch (*p) {
    case '"':
        v.type = JP_STRING;
        v.is_integer = 0;
        p = parse_string(P, p, &v.u.str, &v.n);
        if (!p) return NULL;
        goto done;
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
        p = parse_number(P, p, &v);
        if (!p) return NULL;
        goto done;
    case '{':
    case '[':
        if (P->nf == JP_MAX_DEPTH) return fail(P, p, p, p + 1, "maximum nesting depth reached");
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
        if (p < end && *p == ']') {
            size_t n = P->nv - f->start;
            if (n > UINT32_MAX) return fail(P, p, p, p + 1, "too many array items");
            jp_value *items = arena(P, n * sizeof *items, _Alignof(jp_value));
            if (!items) return fail_oom(P, p);
            memcpy(items, P->vals + f->start, n * sizeof *items);
            P->nv = f->start;
            P->nf--;
            p++;
            v.type = JP_ARRAY;
            v.n = (uint32_t)n;
            v.is_integer = 0;
            v.u.items = items;
            goto done;
        }
        return fail(P, p, p, p < end ? p + 1 : p, "']' expected");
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

jp_doc *jp_parse_with(const char *buf, size_t len, const jp_allocator *a, jp_error *err)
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

jp_doc *jp_parse(const char *buf, size_t len, jp_error *err) { return jp_parse_with(buf, len, NULL, err); }

const jp_value *jp_root(const jp_doc *d) { return d ? &d->root : NULL; }

size_t jp_doc_bytes(const jp_doc *d) { return d ? d->bytes : 0; }

void jp_free(jp_doc *d)
{
    if (!d) return;
    jp_allocator al = d->al;
    blocks_free(&al, d->blocks);
}

const jp_value *jp_getn(const jp_value *obj, const char *key, size_t key_len)
{
    if (!obj || obj->type != JP_OBJECT || !key) return NULL;
    for (uint32_t i = 0; i < obj->n; i++) {
        const jp_member *m = &obj->u.members[i];
        if (m->key_len == key_len && memcmp(m->key, key, key_len) == 0) return &m->value;
    }
    return NULL;
}

const jp_value *jp_get(const jp_value *obj, const char *key)
{
    return key ? jp_getn(obj, key, strlen(key)) : NULL;
}

const jp_value *jp_at(const jp_value *arr, size_t i)
{
    if (!arr || arr->type != JP_ARRAY || i >= arr->n) return NULL;
    return &arr->u.items[i];
}
