/*
 * lib/jsonp: the strict JSON parser.
 *
 *  - equivalence with jansson (json_loadb, JSON_DECODE_ANY | JSON_REJECT_DUPLICATES):
 *    the .json files of examples/ and ../shared/fixtures/, seeded random documents
 *    (nesting, escapes, multi-byte UTF-8, numbers in all forms) parse to the
 *    same tree; every prefix of those documents gets jansson's verdict; seeded
 *    byte mutations get jansson's verdict (and, when accepted, the same tree);
 *  - numbers bit-identical with strtod, overflow rejected, underflow accepted;
 *  - a catalogue of invalid documents, each with its line, column, position
 *    and a piece of its text;
 *  - nesting depth, duplicate keys in small and 100k-member objects, a 10 MB
 *    string, out of memory at every allocation, concurrent parses and reads.
 *
 * Every parse reads a heap copy of exactly len bytes (no NUL after it), so
 * that ASan and valgrind see any read past buf + len.
 *
 * JSONP_BENCH=1: also times jansson and jsonp on examples/soyuz.json and on a
 * batch of 1000 copies {"cases":[...]} and prints the figures.
 * JSONP_QUICK=1: every 7th prefix only (for valgrind runs).
 */
#include <dirent.h>
#include <jansson.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "jsonp.h"
#include "testlib.h"

/* ---------------------------------------------------------------- helpers */

typedef struct {
    char *s;
    size_t n, cap;
} sbuf;

static void sb_grow(sbuf *b, size_t more)
{
    if (b->n + more + 1 <= b->cap) return;
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->n + more + 1) cap *= 2;
    b->s = realloc(b->s, cap);
    assert_non_null(b->s);
    b->cap = cap;
}

static void sb_add(sbuf *b, const void *p, size_t n)
{
    sb_grow(b, n);
    memcpy(b->s + b->n, p, n);
    b->n += n;
    b->s[b->n] = 0;
}

static void sb_str(sbuf *b, const char *s) { sb_add(b, s, strlen(s)); }
static void sb_ch(sbuf *b, char c) { sb_add(b, &c, 1); }

static void sb_fmt(sbuf *b, const char *fmt, ...)
{
    char tmp[128];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    assert_true(n >= 0 && (size_t)n < sizeof tmp);
    sb_add(b, tmp, (size_t)n);
}

/* CPU seconds of the process: the time limits below hold on a loaded machine too */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int quick(void) { return getenv("JSONP_QUICK") != NULL; }

/* fails if a step took more than limit CPU seconds (not with JSONP_QUICK: valgrind) */
static void time_limit(double t0, double limit, const char *what)
{
    double dt = cpu_now() - t0;
    if (!quick() && dt > limit) fail_msg("%s took %.3f s of CPU", what, dt);
}

/* jp_parse on a heap copy of exactly n bytes */
static jp_doc *parse_exact(const char *s, size_t n, jp_error *e)
{
    char *copy = malloc(n ? n : 1);
    assert_non_null(copy);
    memcpy(copy, s, n);
    jp_doc *d = jp_parse(copy, n, e);
    free(copy);
    return d;
}

static json_t *jansson_exact(const char *s, size_t n, json_error_t *je)
{
    char *copy = malloc(n ? n : 1);
    assert_non_null(copy);
    memcpy(copy, s, n);
    json_t *j = json_loadb(copy, n, JSON_DECODE_ANY | JSON_REJECT_DUPLICATES, je);
    free(copy);
    return j;
}

/* line and column (1-based, in characters) of byte offset pos, counted here */
static void line_col(const char *s, size_t pos, int *line, int *col)
{
    int l = 1, c = 1;
    for (size_t i = 0; i < pos; i++) {
        if (s[i] == '\n') {
            l++;
            c = 1;
        } else if (((unsigned char)s[i] & 0xC0) != 0x80) {
            c++;
        }
    }
    *line = l;
    *col = c;
}

/* the error is well-formed for input s of n bytes: position inside, line and
   column matching it, a non-empty valid-UTF-8 text */
static void check_error_shape(const char *s, size_t n, const jp_error *e)
{
    assert_true(e->position <= n);
    int l, c;
    line_col(s, e->position, &l, &c);
    if (e->line != l || e->column != c)
        fail_msg("error at %zu: line %d column %d, counted %d %d (%s)", e->position, e->line, e->column, l, c,
                 e->text);
    assert_true(e->text[0] != 0);
    assert_true(strlen(e->text) < sizeof e->text);
    /* valid UTF-8: jansson agrees */
    json_t *j = json_string(e->text);
    if (!j) fail_msg("error text is not UTF-8: %s", e->text);
    json_decref(j);
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    sbuf b = {0};
    char tmp[8192];
    size_t k;
    while ((k = fread(tmp, 1, sizeof tmp, f)) > 0) sb_add(&b, tmp, k);
    fclose(f);
    if (!b.s) sb_grow(&b, 1);
    *len = b.n;
    return b.s;
}

/* the repository root: the working directory when run by make unit */
static const char *repo_root(void)
{
    static const char *const tries[] = {".", "..", "../..", "../../.."};
    static char found[64];
    for (size_t i = 0; i < sizeof tries / sizeof *tries; i++) {
        char p[256];
        snprintf(p, sizeof p, "%s/examples/soyuz.json", tries[i]);
        FILE *f = fopen(p, "rb");
        if (f) {
            fclose(f);
            snprintf(found, sizeof found, "%s", tries[i]);
            return found;
        }
    }
    fail_msg("examples/soyuz.json not found from the working directory");
    return ".";
}

typedef struct {
    char **paths;
    size_t n;
} file_list;

static void list_json(file_list *fl, const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t k = strlen(de->d_name);
        if (k < 6 || strcmp(de->d_name + k - 5, ".json")) continue;
        fl->paths = realloc(fl->paths, (fl->n + 1) * sizeof *fl->paths);
        size_t need = strlen(dir) + k + 2;
        fl->paths[fl->n] = malloc(need);
        snprintf(fl->paths[fl->n], need, "%s/%s", dir, de->d_name);
        fl->n++;
    }
    closedir(d);
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* the .json files of examples/, then of ../shared/fixtures/ (or tests/fixtures/) */
static file_list corpus(size_t *n_examples)
{
    file_list fl = {0};
    const char *root = repo_root();
    char dir[256];
    snprintf(dir, sizeof dir, "%s/examples", root);
    list_json(&fl, dir);
    qsort(fl.paths, fl.n, sizeof *fl.paths, cmp_str);
    *n_examples = fl.n;
    size_t before = fl.n;
    snprintf(dir, sizeof dir, "%s/../shared/fixtures", root);
    list_json(&fl, dir);
    if (fl.n == before) {
        snprintf(dir, sizeof dir, "%s/tests/fixtures", root);
        list_json(&fl, dir);
    }
    if (fl.n == before) print_message("note: no shared fixtures found, examples only\n");
    qsort(fl.paths + before, fl.n - before, sizeof *fl.paths, cmp_str);
    return fl;
}

static void file_list_free(file_list *fl)
{
    for (size_t i = 0; i < fl->n; i++) free(fl->paths[i]);
    free(fl->paths);
}

/* ---------------------------------------------------------------- tree comparison */

static uint64_t bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* 0 if the jsonp tree a equals the jansson tree j, else 1 with why filled */
static int same_tree(const jp_value *a, const json_t *j, char *why, size_t whysz)
{
    switch (a->type) {
    case JP_NULL:
        if (json_is_null(j)) return 0;
        break;
    case JP_TRUE:
        if (json_is_true(j)) return 0;
        break;
    case JP_FALSE:
        if (json_is_false(j)) return 0;
        break;
    case JP_NUMBER:
        if (json_is_integer(j)) {
            /* jansson keeps "-0" as integer 0: equal value, sign lost */
            if (a->is_integer && a->u.num == (double)json_integer_value(j)) return 0;
            snprintf(why, whysz, "integer %lld vs %.17g (is_integer %d)", (long long)json_integer_value(j),
                     a->u.num, a->is_integer);
            return 1;
        }
        if (json_is_real(j)) {
            if (!a->is_integer && bits(a->u.num) == bits(json_real_value(j))) return 0;
            snprintf(why, whysz, "real %.17g vs %.17g (is_integer %d)", json_real_value(j), a->u.num,
                     a->is_integer);
            return 1;
        }
        break;
    case JP_STRING:
        if (json_is_string(j) && json_string_length(j) == a->n && memcmp(json_string_value(j), a->u.str, a->n) == 0 &&
            a->u.str[a->n] == 0)
            return 0;
        snprintf(why, whysz, "string of %u bytes differs", a->n);
        return 1;
    case JP_ARRAY:
        if (!json_is_array(j) || json_array_size(j) != a->n) break;
        for (uint32_t i = 0; i < a->n; i++)
            if (same_tree(&a->u.items[i], json_array_get(j, i), why, whysz)) return 1;
        return 0;
    case JP_OBJECT: {
        if (!json_is_object(j) || json_object_size(j) != a->n) break;
        void *it = json_object_iter((json_t *)j);
        for (uint32_t i = 0; i < a->n; i++, it = json_object_iter_next((json_t *)j, it)) {
            const jp_member *m = &a->u.members[i];
            if (!it || json_object_iter_key_len(it) != m->key_len ||
                memcmp(json_object_iter_key(it), m->key, m->key_len) || m->key[m->key_len] != 0) {
                snprintf(why, whysz, "member %u: key or order differs", i);
                return 1;
            }
            if (same_tree(&m->value, json_object_iter_value(it), why, whysz)) return 1;
        }
        return 0;
    }
    }
    snprintf(why, whysz, "type %d vs jansson type %d", (int)a->type, (int)json_typeof(j));
    return 1;
}

/* 0 if two jsonp trees are equal (numbers bit-identical) */
static int jp_same(const jp_value *a, const jp_value *b)
{
    if (a->type != b->type || a->n != b->n) return 1;
    switch (a->type) {
    case JP_NUMBER: return a->is_integer != b->is_integer || bits(a->u.num) != bits(b->u.num);
    case JP_STRING: return memcmp(a->u.str, b->u.str, a->n + 1) != 0;
    case JP_ARRAY:
        for (uint32_t i = 0; i < a->n; i++)
            if (jp_same(&a->u.items[i], &b->u.items[i])) return 1;
        return 0;
    case JP_OBJECT:
        for (uint32_t i = 0; i < a->n; i++) {
            const jp_member *x = &a->u.members[i], *y = &b->u.members[i];
            if (x->key_len != y->key_len || memcmp(x->key, y->key, x->key_len + 1) || jp_same(&x->value, &y->value))
                return 1;
        }
        return 0;
    default: return 0;
    }
}

/* jansson's errors that jsonp does not share: integers beyond long long */
static int jansson_only_error(const json_error_t *je) { return strstr(je->text, "too big integer") || strstr(je->text, "too big negative integer"); }

/* jansson 2.14 accepts some NUL bytes outside strings ("{\"a\":1\0}" is
   {"a":1}); jsonp rejects every input with a NUL byte. Counted, not failed. */
static size_t jansson_nul_quirks;
static int jansson_nul_quirk(const char *s, size_t n) { return memchr(s, 0, n) != NULL; }

/* Both parsers on s: the same verdict, and the same tree when accepted.
   Returns 1 if accepted. */
static int agree(const char *s, size_t n, const char *what)
{
    jp_error e;
    json_error_t je;
    jp_doc *d = parse_exact(s, n, &e);
    json_t *j = jansson_exact(s, n, &je);
    int ok = d != NULL;
    if (d && jansson_nul_quirk(s, n)) fail_msg("%s: accepted with a NUL byte", what);
    if (!d && j) {
        if (jansson_nul_quirk(s, n)) {
            jansson_nul_quirks++;
            json_decref(j);
            j = NULL;
        } else {
            fail_msg("%s: jsonp rejects (%d:%d %s), jansson accepts", what, e.line, e.column, e.text);
        }
    }
    if (d && !j && !jansson_only_error(&je))
        fail_msg("%s: jsonp accepts, jansson rejects (%d:%d %s)", what, je.line, je.column, je.text);
    if (d && j) {
        char why[200];
        if (same_tree(jp_root(d), j, why, sizeof why)) fail_msg("%s: trees differ: %s", what, why);
        assert_int_equal(e.text[0], 0);
    }
    if (!d) check_error_shape(s, n, &e);
    jp_free(d);
    json_decref(j);
    return ok;
}

/* every proper prefix of the valid document s: jansson's verdict; a failure
   is at the cut (position n) */
static size_t check_prefixes(const char *s, size_t len, size_t step, const char *what)
{
    size_t checked = 0;
    for (size_t n = 0; n < len; n += step) {
        jp_error e;
        json_error_t je;
        jp_doc *d = parse_exact(s, n, &e);
        json_t *j = jansson_exact(s, n, &je);
        if (!d && j) fail_msg("%s: prefix %zu: jsonp rejects (%s), jansson accepts", what, n, e.text);
        if (d && !j && !jansson_only_error(&je))
            fail_msg("%s: prefix %zu: jsonp accepts, jansson rejects (%s)", what, n, je.text);
        if (!d) {
            check_error_shape(s, n, &e);
            if (e.position != n) fail_msg("%s: prefix %zu: error at %zu, not at the cut: %s", what, n, e.position, e.text);
        }
        jp_free(d);
        json_decref(j);
        checked++;
    }
    return checked;
}

/* ---------------------------------------------------------------- random documents */

typedef struct {
    tl_rng r;
    int max_depth;
    int dup_rate; /* per mille of objects that get a duplicate key */
    size_t limit; /* past this many bytes of output: scalars only */
} gen;

static uint32_t rnd(gen *g, uint32_t n) { return (uint32_t)(tl_rng_u64(&g->r) % n); }

static void gen_ws(gen *g, sbuf *b)
{
    static const char ws[] = " \t\n\r";
    if (rnd(g, 3)) return;
    for (uint32_t k = rnd(g, 3) + 1; k; k--) sb_ch(b, ws[rnd(g, 4)]);
}

static void put_utf8(sbuf *b, uint32_t cp)
{
    char o[4];
    size_t n;
    if (cp < 0x80) {
        o[0] = (char)cp;
        n = 1;
    } else if (cp < 0x800) {
        o[0] = (char)(0xC0 | cp >> 6);
        o[1] = (char)(0x80 | (cp & 0x3F));
        n = 2;
    } else if (cp < 0x10000) {
        o[0] = (char)(0xE0 | cp >> 12);
        o[1] = (char)(0x80 | (cp >> 6 & 0x3F));
        o[2] = (char)(0x80 | (cp & 0x3F));
        n = 3;
    } else {
        o[0] = (char)(0xF0 | cp >> 18);
        o[1] = (char)(0x80 | (cp >> 12 & 0x3F));
        o[2] = (char)(0x80 | (cp >> 6 & 0x3F));
        o[3] = (char)(0x80 | (cp & 0x3F));
        n = 4;
    }
    sb_add(b, o, n);
}

static uint32_t gen_cp(gen *g)
{
    switch (rnd(g, 10)) {
    case 0: return 1 + rnd(g, 0x1F); /* control: must be escaped */
    case 1: return 0x80 + rnd(g, 0x800 - 0x80);
    case 2: {
        uint32_t c = 0x800 + rnd(g, 0x10000 - 0x800);
        return c >= 0xD800 && c <= 0xDFFF ? c - 0x800 : c;
    }
    case 3: return 0x10000 + rnd(g, 0x110000 - 0x10000);
    case 4: return "\"\\/"[rnd(g, 3)];
    default: return 0x20 + rnd(g, 0x5F); /* printable ASCII and DEL */
    }
}

/* decoded content: n random code points as UTF-8 (no NUL) */
static void gen_content(gen *g, sbuf *out, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) put_utf8(out, gen_cp(g));
}

static void put_u(gen *g, sbuf *b, uint32_t u)
{
    sb_fmt(b, rnd(g, 2) ? "\\u%04x" : "\\u%04X", u);
}

/* the string literal of the UTF-8 content c[0..n), escapes chosen at random */
static void gen_literal(gen *g, sbuf *b, const char *c, size_t n)
{
    sb_ch(b, '"');
    for (size_t i = 0; i < n;) {
        unsigned char ch = (unsigned char)c[i];
        uint32_t cp;
        size_t k;
        if (ch < 0x80) {
            cp = ch;
            k = 1;
        } else if (ch < 0xE0) {
            cp = (uint32_t)(ch & 0x1F) << 6 | (c[i + 1] & 0x3F);
            k = 2;
        } else if (ch < 0xF0) {
            cp = (uint32_t)(ch & 0x0F) << 12 | (uint32_t)(c[i + 1] & 0x3F) << 6 | (c[i + 2] & 0x3F);
            k = 3;
        } else {
            cp = (uint32_t)(ch & 0x07) << 18 | (uint32_t)(c[i + 1] & 0x3F) << 12 | (uint32_t)(c[i + 2] & 0x3F) << 6 |
                 (c[i + 3] & 0x3F);
            k = 4;
        }
        int esc = rnd(g, 4) == 0;
        const char *short_esc = NULL;
        switch (cp) {
        case '"': short_esc = "\\\""; break;
        case '\\': short_esc = "\\\\"; break;
        case '/': short_esc = "\\/"; break;
        case '\b': short_esc = "\\b"; break;
        case '\f': short_esc = "\\f"; break;
        case '\n': short_esc = "\\n"; break;
        case '\r': short_esc = "\\r"; break;
        case '\t': short_esc = "\\t"; break;
        default: break;
        }
        if (cp == '"' || cp == '\\' || cp < 0x20) esc = 1;
        if (!esc) {
            sb_add(b, c + i, k);
        } else if (short_esc && rnd(g, 3)) {
            sb_str(b, short_esc);
        } else if (cp >= 0x10000) {
            uint32_t v = cp - 0x10000;
            put_u(g, b, 0xD800 | v >> 10);
            put_u(g, b, 0xDC00 | (v & 0x3FF));
        } else {
            put_u(g, b, cp);
        }
        i += k;
    }
    sb_ch(b, '"');
}

static void gen_digits(gen *g, sbuf *b, uint32_t n, int first_nonzero)
{
    for (uint32_t i = 0; i < n; i++) sb_ch(b, (char)('0' + (i == 0 && first_nonzero ? 1 + rnd(g, 9) : rnd(g, 10))));
}

/* a number token: integers fit a long long (jansson's limit) */
static void gen_number(gen *g, sbuf *b)
{
    uint32_t form = rnd(g, 8);
    if (form == 0) {
        /* %.17g of a random finite double */
        double x;
        do {
            uint64_t u = tl_rng_u64(&g->r);
            memcpy(&x, &u, sizeof x);
        } while (!isfinite(x));
        char tmp[40];
        snprintf(tmp, sizeof tmp, rnd(g, 2) ? "%.17g" : "%.15g", x);
        sb_str(b, tmp);
        return;
    }
    if (form == 1) {
        /* a short decimal such as a request holds */
        sb_fmt(b, "%.*f", (int)rnd(g, 8), tl_uniform(&g->r, -1e6, 1e6));
        return;
    }
    if (rnd(g, 3) == 0) sb_ch(b, '-');
    if (rnd(g, 4) == 0)
        sb_ch(b, '0');
    else
        gen_digits(g, b, 1 + rnd(g, form == 2 ? 18 : 25), 1);
    if (form == 2) return; /* integer */
    int frac = form != 7 || rnd(g, 2);
    if (frac) {
        sb_ch(b, '.');
        gen_digits(g, b, 1 + rnd(g, form == 3 ? 40 : 18), 0);
    }
    if (form >= 5 || !frac) {
        sb_ch(b, rnd(g, 2) ? 'e' : 'E');
        uint32_t s = rnd(g, 3);
        if (s) sb_ch(b, s == 1 ? '+' : '-');
        uint32_t e = rnd(g, 4) == 0 ? rnd(g, 400) : rnd(g, 40);
        if (s != 2 && e > 280) e = 280; /* no overflow */
        if (rnd(g, 8) == 0) sb_str(b, "00");
        sb_fmt(b, "%u", e);
    }
}

static void gen_value(gen *g, sbuf *b, int depth)
{
    gen_ws(g, b);
    uint32_t k = rnd(g, depth < g->max_depth && b->n < g->limit ? 10 : 7);
    switch (k) {
    case 0: sb_str(b, "null"); break;
    case 1: sb_str(b, rnd(g, 2) ? "true" : "false"); break;
    case 2:
    case 3: gen_number(g, b); break;
    case 4:
    case 5:
    case 6: {
        sbuf c = {0};
        gen_content(g, &c, rnd(g, 4) ? rnd(g, 12) : rnd(g, b->n < g->limit ? 200 : 12));
        gen_literal(g, b, c.s ? c.s : "", c.n);
        free(c.s);
        break;
    }
    case 7:
    case 8: {
        sb_ch(b, '[');
        uint32_t n = rnd(g, 3) ? rnd(g, 6) : rnd(g, 80);
        for (uint32_t i = 0; i < n; i++) {
            if (i) sb_ch(b, ',');
            gen_value(g, b, depth + 1);
        }
        gen_ws(g, b);
        sb_ch(b, ']');
        break;
    }
    default: {
        sb_ch(b, '{');
        uint32_t n = rnd(g, 3) ? rnd(g, 6) : rnd(g, 60);
        int dup = n > 1 && (int)rnd(g, 1000) < g->dup_rate;
        uint32_t dup_at = dup ? 1 + rnd(g, n - 1) : 0, dup_of = dup ? rnd(g, dup_at) : 0;
        sbuf *keys = calloc(n ? n : 1, sizeof *keys);
        for (uint32_t i = 0; i < n; i++) {
            if (i) sb_ch(b, ',');
            gen_ws(g, b);
            if (dup && i == dup_at) {
                sb_add(&keys[i], keys[dup_of].s ? keys[dup_of].s : "", keys[dup_of].n);
            } else {
                /* distinct: random content, then the index */
                gen_content(g, &keys[i], rnd(g, 6));
                sb_fmt(&keys[i], "#%u", i);
            }
            gen_literal(g, b, keys[i].s ? keys[i].s : "", keys[i].n);
            gen_ws(g, b);
            sb_ch(b, ':');
            gen_value(g, b, depth + 1);
        }
        for (uint32_t i = 0; i < n; i++) free(keys[i].s);
        free(keys);
        gen_ws(g, b);
        sb_ch(b, '}');
        break;
    }
    }
    gen_ws(g, b);
}

/* ---------------------------------------------------------------- tests: API */

static void test_api_basics(void **state)
{
    (void)state;
    const char *s = " {\"a\": [1, -2.5e3, \"x\\u00e9\", true, false, null, [], {}], \"b\": {\"c\": \"\"}} ";
    jp_error e;
    memset(&e, 0x55, sizeof e);
    jp_doc *d = parse_exact(s, strlen(s), &e);
    assert_non_null(d);
    assert_string_equal(e.text, "");
    assert_int_equal(e.line, 0);
    assert_int_equal(e.position, 0);
    const jp_value *r = jp_root(d);
    assert_int_equal(r->type, JP_OBJECT);
    assert_int_equal(r->n, 2);
    assert_string_equal(r->u.members[0].key, "a");
    assert_int_equal(r->u.members[0].key_len, 1);
    const jp_value *a = jp_get(r, "a");
    assert_non_null(a);
    assert_int_equal(a->type, JP_ARRAY);
    assert_int_equal(a->n, 8);
    assert_int_equal(jp_at(a, 0)->type, JP_NUMBER);
    assert_true(jp_at(a, 0)->is_integer);
    assert_true(jp_at(a, 0)->u.num == 1.0);
    assert_false(jp_at(a, 1)->is_integer);
    assert_true(jp_at(a, 1)->u.num == -2500.0);
    assert_int_equal(jp_at(a, 2)->type, JP_STRING);
    assert_int_equal(jp_at(a, 2)->n, 3);
    assert_string_equal(jp_at(a, 2)->u.str, "x\xc3\xa9");
    assert_int_equal(jp_at(a, 3)->type, JP_TRUE);
    assert_int_equal(jp_at(a, 4)->type, JP_FALSE);
    assert_int_equal(jp_at(a, 5)->type, JP_NULL);
    assert_int_equal(jp_at(a, 6)->type, JP_ARRAY);
    assert_int_equal(jp_at(a, 6)->n, 0);
    assert_int_equal(jp_at(a, 7)->type, JP_OBJECT);
    assert_int_equal(jp_at(a, 7)->n, 0);
    assert_null(jp_at(a, 8));
    assert_null(jp_at(a, (size_t)-1));
    assert_null(jp_at(r, 0));                  /* not an array */
    assert_null(jp_at(NULL, 0));
    assert_null(jp_get(a, "a"));               /* not an object */
    assert_null(jp_get(NULL, "a"));
    assert_null(jp_get(r, NULL));
    assert_null(jp_get(r, "zz"));
    assert_null(jp_get(r, ""));
    const jp_value *b = jp_get(r, "b");
    assert_non_null(b);
    assert_string_equal(jp_get(b, "c")->u.str, "");
    assert_int_equal(jp_get(b, "c")->n, 0);
    assert_ptr_equal(jp_getn(r, "bxyz", 1), b);
    assert_null(jp_getn(r, "b", 0));
    assert_true(jp_doc_bytes(d) >= 16384);
    jp_free(d);
    jp_free(NULL);
    assert_null(jp_root(NULL));

    /* scalars at the top level, err may be NULL */
    static const char *const tops[] = {"0", "-0", "\"s\"", "true", "false", "null", " 7 ", "[]", "{}", "\t\r\n1\n"};
    for (size_t i = 0; i < sizeof tops / sizeof *tops; i++) {
        d = parse_exact(tops[i], strlen(tops[i]), NULL);
        if (!d) fail_msg("top-level %s rejected", tops[i]);
        jp_free(d);
    }
    d = jp_parse("-0", 2, NULL);
    assert_true(jp_root(d)->is_integer);
    assert_true(signbit(jp_root(d)->u.num));
    jp_free(d);
    /* a buffer that goes on after len: only len bytes count */
    d = jp_parse("[1]xyz", 3, NULL);
    assert_non_null(d);
    jp_free(d);
    d = jp_parse("123", 2, NULL);
    assert_true(jp_root(d)->u.num == 12.0);
    jp_free(d);
    assert_null(jp_parse(NULL, 0, &e));
    assert_string_equal(e.text, "unexpected token near end of file");
    assert_null(jp_parse(NULL, 5, &e));
    assert_null(jp_parse("", 0, NULL));
}

/* ---------------------------------------------------------------- tests: jansson equivalence */

static void test_files_match_jansson(void **state)
{
    (void)state;
    size_t n_ex;
    file_list fl = corpus(&n_ex);
    assert_true(n_ex >= 4);
    for (size_t i = 0; i < fl.n; i++) {
        size_t len;
        char *s = slurp(fl.paths[i], &len);
        assert_non_null(s);
        if (!agree(s, len, fl.paths[i])) fail_msg("%s rejected", fl.paths[i]);
        free(s);
    }
    print_message("%zu files (%zu examples) parse as with jansson\n", fl.n, n_ex);
    file_list_free(&fl);
}

static void test_file_prefixes(void **state)
{
    (void)state;
    size_t n_ex, total = 0;
    file_list fl = corpus(&n_ex);
    for (size_t i = 0; i < fl.n; i++) {
        size_t len;
        char *s = slurp(fl.paths[i], &len);
        total += check_prefixes(s, len, quick() ? 7 : 1, fl.paths[i]);
        free(s);
    }
    print_message("%zu prefixes of %zu files: jansson's verdict, error at the cut\n", total, fl.n);
    file_list_free(&fl);
}

static void test_random_documents(void **state)
{
    (void)state;
    gen g;
    tl_rng_seed(&g.r, 20240611);
    g.limit = 6000;
    g.dup_rate = 0;
    size_t docs = 4000, bytes = 0, prefixes = 0;
    for (size_t i = 0; i < docs; i++) {
        g.max_depth = (int)rnd(&g, 7);
        sbuf b = {0};
        gen_value(&g, &b, 0);
        char what[64];
        snprintf(what, sizeof what, "random document %zu", i);
        if (!agree(b.s, b.n, what)) fail_msg("%s rejected: %.200s", what, b.s);
        bytes += b.n;
        if (i % 20 == 0 && b.n < 1500) prefixes += check_prefixes(b.s, b.n, quick() ? 7 : 1, what);
        free(b.s);
    }
    print_message("%zu random documents (%zu bytes) as jansson parses them, %zu of their prefixes\n", docs, bytes,
                  prefixes);
}

static void test_random_duplicates(void **state)
{
    (void)state;
    gen g;
    tl_rng_seed(&g.r, 77);
    g.limit = 6000;
    g.dup_rate = 300;
    size_t rejected = 0, docs = 1500;
    for (size_t i = 0; i < docs; i++) {
        g.max_depth = 4;
        sbuf b = {0};
        gen_value(&g, &b, 0);
        char what[64];
        snprintf(what, sizeof what, "random document with duplicates %zu", i);
        rejected += !agree(b.s, b.n, what);
        free(b.s);
    }
    assert_true(rejected > docs / 10);
    print_message("%zu documents with random duplicate keys, %zu rejected as by jansson\n", docs, rejected);
}

static const unsigned char interesting[] = {'"', '\\', '[', ']', '{', '}', ',', ':', '0', '1', '-', '+', '.', 'e',
                                            'E', 'u', 'n', 't', ' ', '\n', 0x00, 0x1F, 0x7F, 0x80, 0xBF, 0xC0, 0xC3,
                                            0xE0, 0xED, 0xEF, 0xF0, 0xF4, 0xF5, 0xFF, 'D', '8', 'd', 'c'};

static void test_mutations(void **state)
{
    (void)state;
    gen g;
    tl_rng_seed(&g.r, 4242);
    g.limit = 6000;
    g.dup_rate = 0;
    size_t seeds_ex;
    file_list fl = corpus(&seeds_ex);
    size_t len0;
    char *soyuz = NULL;
    for (size_t i = 0; i < fl.n && !soyuz; i++)
        if (strstr(fl.paths[i], "examples/soyuz.json")) soyuz = slurp(fl.paths[i], &len0);
    assert_non_null(soyuz);
    file_list_free(&fl);
    size_t n = 30000, accepted = 0;
    for (size_t i = 0; i < n; i++) {
        sbuf b = {0};
        if (i % 4 == 0) {
            sb_add(&b, soyuz, len0);
        } else {
            g.max_depth = 3;
            gen_value(&g, &b, 0);
        }
        for (uint32_t k = 1 + rnd(&g, 3); k; k--) {
            size_t at = b.n ? rnd(&g, (uint32_t)b.n) : 0;
            unsigned char c = rnd(&g, 4) ? interesting[rnd(&g, sizeof interesting)] : (unsigned char)rnd(&g, 256);
            switch (rnd(&g, 3)) {
            case 0:
                if (b.n) b.s[at] = (char)c;
                break;
            case 1:
                if (b.n) {
                    memmove(b.s + at, b.s + at + 1, b.n - at - 1);
                    b.n--;
                }
                break;
            default:
                sb_grow(&b, 1);
                memmove(b.s + at + 1, b.s + at, b.n - at);
                b.s[at] = (char)c;
                b.n++;
                break;
            }
        }
        char what[64];
        snprintf(what, sizeof what, "mutant %zu", i);
        accepted += agree(b.s ? b.s : "", b.n, what);
        free(b.s);
    }
    free(soyuz);
    print_message("%zu mutated documents (%zu still valid) get jansson's verdict (%zu jansson NUL quirks)\n", n,
                  accepted, jansson_nul_quirks);
}

/* ---------------------------------------------------------------- tests: numbers */

/* s must parse to exactly strtod's double, or be rejected as out of range */
static void number_as_strtod(const char *s)
{
    jp_error e;
    jp_doc *d = parse_exact(s, strlen(s), &e);
    double want = strtod(s, NULL);
    if (isinf(want)) {
        if (d) fail_msg("%s: accepted, overflows", s);
        if (!strstr(e.text, "number out of range")) fail_msg("%s: %s", s, e.text);
        assert_int_equal(e.column, 1);
        return;
    }
    if (!d) fail_msg("%s rejected: %s", s, e.text);
    const jp_value *v = jp_root(d);
    assert_int_equal(v->type, JP_NUMBER);
    if (bits(v->u.num) != bits(want)) fail_msg("%s: %.17g, strtod %.17g", s, v->u.num, want);
    assert_int_equal(v->is_integer, strpbrk(s, ".eE") == NULL);
    jp_free(d);
}

static void test_numbers(void **state)
{
    (void)state;
    static const char *const fixed[] = {
        "0", "-0", "0.0", "-0.0", "1", "-1", "1.5", "0.1", "0.3", "1e22", "1e23", "1e-22", "1e-23", "123e-22",
        "9007199254740992", "9007199254740993", "9007199254740995", "18014398509481985", "1e37", "9e36",
        "123456789012345678", "1234567890123456789", "12345678901234567890", "123456789012345678901234567890",
        "2.2250738585072011e-308", "2.2250738585072012e-308", "2.2250738585072014e-308", "4.9e-324",
        "4.9406564584124654e-324", "2.4703282292062327e-324", "2.4703282292062328e-324", "2e-324", "1e-400",
        "-1e-400", "1e-99999", "0e999999", "-0e-999999", "1.7976931348623157e308", "1.7976931348623158e308",
        "1.7976931348623159e308", "1e308", "1e309", "-1e309", "1e400", "-1e400", "1E+2", "1e-0", "1.0e+00",
        "0.000000000000000000000000000001e30", "100000000000000000000000e-23", "8.98846567431158e307",
        "40095.00000000001", "1428634.166666667", "-1200.0", "3.141592653589793", "2.718281828459045",
        "0.1000000000000000055511151231257827", "7.2057594037927933e16", "89255.0e-22", "1448997445238699",
        "4503599627370496.5", "4503599627370497.5", "1e-5", "123.456e-7",
    };
    for (size_t i = 0; i < sizeof fixed / sizeof *fixed; i++) number_as_strtod(fixed[i]);

    /* long tokens (strtod on a heap copy) */
    sbuf b = {0};
    sb_str(&b, "0.");
    for (int i = 0; i < 800; i++) sb_ch(&b, (char)('0' + i % 10));
    number_as_strtod(b.s);
    b.n = 0;
    sb_str(&b, "1");
    for (int i = 0; i < 400; i++) sb_ch(&b, '0');
    number_as_strtod(b.s); /* an integer beyond the doubles */
    b.n = 0;
    sb_str(&b, "1");
    for (int i = 0; i < 300; i++) sb_ch(&b, '0');
    number_as_strtod(b.s);
    b.n = 0;
    sb_str(&b, "0.");
    for (int i = 0; i < 5000; i++) sb_ch(&b, '0');
    sb_str(&b, "1e5000");
    number_as_strtod(b.s);
    free(b.s);

    /* random: the fast path's range, the edges and anything */
    tl_rng r;
    tl_rng_seed(&r, 99);
    size_t count = 0;
    for (int i = 0; i < 300000; i++) {
        char s[96];
        uint64_t u = tl_rng_u64(&r);
        switch (i % 9) {
        case 0: {
            double x;
            do {
                uint64_t v = tl_rng_u64(&r);
                memcpy(&x, &v, sizeof x);
            } while (!isfinite(x));
            snprintf(s, sizeof s, "%.17g", x);
            break;
        }
        case 1: /* up to 16 digits, exponent around the exact powers */
            snprintf(s, sizeof s, "%llue%d", (unsigned long long)(u % 10000000000000000ull), (int)(u >> 54) % 80 - 40);
            break;
        case 2: /* mantissas at 2^53 */
            snprintf(s, sizeof s, "%llue%d", (unsigned long long)((1ull << 53) - 50 + u % 100), (int)(u >> 58) % 50 - 25);
            break;
        case 3: /* 17 to 19 digits with a point */
            snprintf(s, sizeof s, "%llu.%llue%d", (unsigned long long)(u % 100000000ull),
                     (unsigned long long)(u >> 20), (int)(u % 700) - 350);
            break;
        case 4: /* short decimals */
            snprintf(s, sizeof s, "-%llu.%03llu", (unsigned long long)(u % 100000), (unsigned long long)(u >> 40) % 1000);
            break;
        case 6: /* 19 digits, any exponent */
            snprintf(s, sizeof s, "%llu%se%d", (unsigned long long)(1000000000000000000ull + u % 9000000000000000000ull),
                     u & 1 ? "" : ".0", (int)((u >> 20) % 680) - 360);
            break;
        case 7:
        case 8: { /* near the middle of two neighbouring doubles */
            double x;
            do {
                uint64_t v = tl_rng_u64(&r) >> (i % 2 ? 1 : 12);
                memcpy(&x, &v, sizeof x);
            } while (!isfinite(x) || x == 0);
            double y = nextafter(x, INFINITY);
            long double mid = ((long double)x + (long double)y) / 2;
            snprintf(s, sizeof s, i % 2 ? "%.18Le" : "%.16Le", mid);
            break;
        }
        default: /* near overflow and underflow */
            snprintf(s, sizeof s, "%llu.%llue%d", (unsigned long long)(u % 10), (unsigned long long)(u >> 30),
                     u & 1 ? 308 : -(int)(320 + u % 10));
            break;
        }
        number_as_strtod(s);
        count++;
    }
    print_message("%zu numbers bit-identical with strtod\n", count);
}

/* ---------------------------------------------------------------- tests: rejection catalogue */

typedef struct {
    const char *in;
    size_t len; /* 0: strlen */
    int line, col;
    const char *text; /* a piece of the message */
} bad_case;

static void expect_error(const char *in, size_t len, int line, int col, const char *text)
{
    jp_error e;
    jp_doc *d = parse_exact(in, len, &e);
    if (d) fail_msg("accepted: %.*s", (int)len, in);
    check_error_shape(in, len, &e);
    if (e.line != line || e.column != col || !strstr(e.text, text))
        fail_msg("%.*s: got %d:%d '%s', want %d:%d '%s'", (int)len, in, e.line, e.column, e.text, line, col, text);
    /* jansson rejects it too */
    json_error_t je;
    json_t *j = jansson_exact(in, len, &je);
    if (j) fail_msg("jansson accepts %.*s", (int)len, in);
}

static void test_rejections(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        /* not JSON numbers */
        {"NaN", 0, 1, 1, "invalid token near 'NaN'"},
        {"nan", 0, 1, 2, "invalid token"},
        {"Infinity", 0, 1, 1, "invalid token near 'Infinity'"},
        {"-Infinity", 0, 1, 2, "invalid number near '-Infinity'"},
        {"[1, -NaN]", 0, 1, 6, "invalid number"},
        {"1e400", 0, 1, 1, "number out of range near '1e400'"},
        {"-1e400", 0, 1, 1, "number out of range near '-1e400'"},
        {"[0, 1.8e308]", 0, 1, 5, "number out of range"},
        {"01", 0, 1, 2, "invalid number near '01'"},
        {"-01", 0, 1, 3, "invalid number"},
        {"[00]", 0, 1, 3, "invalid number"},
        {"+1", 0, 1, 1, "invalid token near '+1'"},
        {"1.", 0, 1, 3, "invalid number near '1.'"},
        {"[1.]", 0, 1, 4, "invalid number near '1.'"},
        {"1.e5", 0, 1, 3, "invalid number"},
        {".5", 0, 1, 1, "invalid token near '.5'"},
        {"1e", 0, 1, 3, "invalid number near '1e'"},
        {"1e+", 0, 1, 4, "invalid number"},
        {"1E-x", 0, 1, 4, "invalid number"},
        {"-", 0, 1, 2, "invalid number near '-'"},
        {"- 1", 0, 1, 2, "invalid number"},
        {"1x", 0, 1, 2, "invalid number near '1x'"},
        {"1.5.3", 0, 1, 4, "invalid number"},
        {"0x10", 0, 1, 2, "invalid number"},
        {"1e5e3", 0, 1, 4, "invalid number"},
        /* strings: escapes */
        {"\"\\u0000\"", 0, 1, 2, "\\u0000 is not allowed"},
        {"{\"a\\u0000\":1}", 0, 1, 4, "\\u0000 is not allowed"},
        {"\"\\ud800\"", 0, 1, 2, "invalid Unicode '\\uD800'"},
        {"\"\\udc00x\"", 0, 1, 2, "invalid Unicode '\\uDC00'"},
        {"\"ab\\uDBFF\"", 0, 1, 4, "invalid Unicode '\\uDBFF'"},
        {"\"\\ud800\\u0041\"", 0, 1, 2, "invalid Unicode '\\uD800\\u0041'"},
        {"\"\\ud800\\ud800\"", 0, 1, 2, "invalid Unicode"},
        {"\"\\ud800\\n\"", 0, 1, 2, "invalid Unicode '\\uD800'"},
        {"\"\\ud800\\uzzzz\"", 0, 1, 8, "invalid escape"},
        {"\"\\x\"", 0, 1, 3, "invalid escape near '\"\\x'"},
        {"\"\\U0041\"", 0, 1, 3, "invalid escape"},
        {"\"\\u12g4\"", 0, 1, 2, "invalid escape"},
        {"\"\\u12\"", 0, 1, 2, "invalid escape"},
        {"\"\\'\"", 0, 1, 3, "invalid escape"},
        /* strings: UTF-8 of the input */
        {"\"\xC0\x80\"", 0, 1, 2, "unable to decode byte 0xc0"},
        {"\"\xC1\xBF\"", 0, 1, 2, "unable to decode byte 0xc1"},
        {"\"\xE0\x80\xAF\"", 0, 1, 2, "unable to decode byte 0xe0"},
        {"\"\xF0\x80\x80\xAF\"", 0, 1, 2, "unable to decode byte 0xf0"},
        {"\"\xED\xA0\x80\"", 0, 1, 2, "unable to decode byte 0xed"},
        {"\"\xED\xBF\xBF\"", 0, 1, 2, "unable to decode byte 0xed"},
        {"\"\xF4\x90\x80\x80\"", 0, 1, 2, "unable to decode byte 0xf4"},
        {"\"\xF5\x80\x80\x80\"", 0, 1, 2, "unable to decode byte 0xf5"},
        {"\"\xFF\"", 0, 1, 2, "unable to decode byte 0xff"},
        {"\"\x80\"", 0, 1, 2, "unable to decode byte 0x80"},
        {"\"ab\xBF\"", 0, 1, 4, "unable to decode byte 0xbf"},
        {"\"\xE2\x82\"", 0, 1, 2, "unable to decode byte 0xe2"},
        {"\"\xE2\x82", 0, 1, 3, "premature end of input"},
        {"\"\xF0\x9F\x98", 0, 1, 3, "premature end of input"},
        {"\"\xF0\x8F\x98", 0, 1, 2, "unable to decode byte 0xf0"},
        {"\"\xE2\x28", 0, 1, 2, "unable to decode byte 0xe2"},
        {"\"\xF0\x9F\x98\"", 0, 1, 2, "unable to decode byte 0xf0"},
        {"\"\xC3\xA9\xC3\"", 0, 1, 3, "unable to decode byte 0xc3"},
        {"\"\xE2\x82\xAC\xE2\x28\xA1\"", 0, 1, 3, "unable to decode byte 0xe2"},
        {"\xEF\xBB\xBF{}", 0, 1, 1, "invalid token"},
        {"[\x80]", 0, 1, 2, "invalid token near '\\x80'"},
        /* strings: control characters, termination */
        {"\"a\tb\"", 0, 1, 3, "control character 0x9"},
        {"\"\x01\"", 0, 1, 2, "control character 0x1"},
        {"\"\x1f\"", 0, 1, 2, "control character 0x1f"},
        {"[\"a\nb\"]", 0, 1, 4, "control character 0xa"},
        {"\"x\x00y\"", 5, 1, 3, "control character 0x0"},
        {"\"abc", 0, 1, 5, "premature end of input near '\"abc'"},
        {"\"abc\\", 0, 1, 6, "premature end of input"},
        {"\"abc\\\"", 0, 1, 7, "premature end of input"},
        {"[\"a", 0, 1, 4, "premature end of input"},
        {"{\"a", 0, 1, 4, "premature end of input"},
        {"\"", 0, 1, 2, "premature end of input"},
        /* structure */
        {"", 0, 1, 1, "unexpected token near end of file"},
        {"   ", 0, 1, 4, "unexpected token near end of file"},
        {"[1,]", 0, 1, 4, "unexpected token near ']'"},
        {"[1,2,,3]", 0, 1, 6, "unexpected token near ','"},
        {"[,1]", 0, 1, 2, "unexpected token near ','"},
        {"{\"a\":1,}", 0, 1, 8, "string or '}' expected near '}'"},
        {"{,}", 0, 1, 2, "string or '}' expected"},
        {"{\"a\":1,,\"b\":2}", 0, 1, 8, "string or '}' expected"},
        {"[1 2]", 0, 1, 4, "']' expected near '2'"},
        {"[1}", 0, 1, 3, "']' expected near '}'"},
        {"[1", 0, 1, 3, "']' expected near end of file"},
        {"[", 0, 1, 2, "unexpected token near end of file"},
        {"{", 0, 1, 2, "string or '}' expected near end of file"},
        {"{\"a\"", 0, 1, 5, "':' expected near end of file"},
        {"{\"a\":", 0, 1, 6, "unexpected token near end of file"},
        {"{\"a\":1", 0, 1, 7, "'}' expected near end of file"},
        {"{\"a\" 1}", 0, 1, 6, "':' expected near '1'"},
        {"{\"a\"::1}", 0, 1, 6, "unexpected token near ':'"},
        {"{1:2}", 0, 1, 2, "string or '}' expected near '1'"},
        {"{a:2}", 0, 1, 2, "string or '}' expected"},
        {"{'a':2}", 0, 1, 2, "string or '}' expected"},
        {"{\"a\":1 \"b\":2}", 0, 1, 8, "'}' expected near '\"'"},
        {"{\"a\":1]", 0, 1, 7, "'}' expected near ']'"},
        {"]", 0, 1, 1, "unexpected token near ']'"},
        {":", 0, 1, 1, "unexpected token"},
        {"tru", 0, 1, 4, "invalid token near 'tru'"},
        {"truex", 0, 1, 5, "invalid token near 'truex'"},
        {"nul", 0, 1, 4, "invalid token near 'nul'"},
        {"null0", 0, 1, 5, "invalid token"},
        {"fals", 0, 1, 5, "invalid token"},
        {"True", 0, 1, 1, "invalid token near 'True'"},
        {"undefined", 0, 1, 1, "invalid token"},
        {"'a'", 0, 1, 1, "invalid token"},
        {"/* c */ 1", 0, 1, 1, "invalid token"},
        {"// c\n1", 0, 1, 1, "invalid token"},
        {"[1] // c", 0, 1, 5, "end of file expected"},
        {"\x00", 1, 1, 1, "invalid token near '\\x00'"},
        {"\x0b 1", 0, 1, 1, "invalid token"},
        {"\xC2\xA0 1", 0, 1, 1, "invalid token"},
        /* garbage after the value */
        {"[1] x", 0, 1, 5, "end of file expected near 'x'"},
        {"1 2", 0, 1, 3, "end of file expected near '2'"},
        {"{}}", 0, 1, 3, "end of file expected near '}'"},
        {"\"a\"\"b\"", 0, 1, 4, "end of file expected"},
        {"[1]\x00", 4, 1, 4, "end of file expected near '\\x00'"},
        {"null,", 0, 1, 5, "end of file expected"},
        /* duplicate keys */
        {"{\"a\":1,\"a\":2}", 0, 1, 8, "duplicate object key near '\"a\"'"},
        {"{\"a\":1,\"\\u0061\":2}", 0, 1, 8, "duplicate object key near '\"\\u0061\"'"},
        {"{\"k\xC3\xA9y\":1,\"k\\u00e9y\":2}", 0, 1, 10, "duplicate object key"},
        {"{\"\":1,\"\":2}", 0, 1, 7, "duplicate object key near '\"\"'"},
        {"[{\"x\":{},\"y\":[],\"x\":null}]", 0, 1, 17, "duplicate object key near '\"x\"'"},
        /* positions on later lines, columns in characters */
        {"{\n  \"a\": 1,\n  \"b\": [1, 2,]\n}", 0, 3, 14, "unexpected token near ']'"},
        {"[\r\n1,\r\n\t2 3]", 0, 3, 4, "']' expected"},
        {"[\"\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80\", x]", 0, 1, 9, "invalid token near 'x'"},
        {"\n\n\n", 0, 4, 1, "unexpected token near end of file"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        const bad_case *c = &cases[i];
        expect_error(c->in, c->len ? c->len : strlen(c->in), c->line, c->col, c->text);
    }
    print_message("%zu invalid documents rejected with line, column and text\n", sizeof cases / sizeof *cases);

    /* every lone control character in a string, every byte that cannot start a value */
    char s[4];
    for (int c = 0; c < 0x20; c++) {
        s[0] = '"';
        s[1] = (char)c;
        s[2] = '"';
        expect_error(s, 3, 1, 2, "control character");
    }
    for (int c = 0; c < 256; c++) {
        if (strchr("\"-0123456789[{tfn \t\r\n", c) && c != 0) continue;
        s[0] = (char)c;
        jp_error e;
        jp_doc *d = parse_exact(s, 1, &e);
        assert_null(d);
        assert_int_equal(e.position, 0);
    }
    /* every invalid lead or continuation in two-byte windows */
    size_t checked = 0;
    for (int a = 0x80; a < 0x100; a++)
        for (int b = 0; b < 0x100; b++) {
            char t[5] = {'"', (char)a, (char)b, '"'};
            jp_error e;
            json_error_t je;
            jp_doc *d = parse_exact(t, 4, &e);
            json_t *j = jansson_exact(t, 4, &je);
            if (!!d != !!j) fail_msg("bytes %02x %02x: jsonp %s, jansson %s", a, b, d ? "accepts" : e.text, j ? "accepts" : je.text);
            jp_free(d);
            json_decref(j);
            checked++;
        }
    /* every 3- and 4-byte lead with boundary continuations */
    static const unsigned char conts[] = {0x7F, 0x80, 0x8F, 0x90, 0x9F, 0xA0, 0xBF, 0xC0};
    for (int a = 0xE0; a < 0x100; a++)
        for (size_t x = 0; x < sizeof conts; x++)
            for (size_t y = 0; y < sizeof conts; y++)
                for (size_t z = 0; z < sizeof conts; z++) {
                    char t[6] = {'"', (char)a, (char)conts[x], (char)conts[y], (char)conts[z], '"'};
                    jp_error e;
                    json_error_t je;
                    jp_doc *d = parse_exact(t, 6, &e);
                    json_t *j = jansson_exact(t, 6, &je);
                    if (!!d != !!j) fail_msg("bytes %02x %02x %02x %02x: jsonp %s, jansson %s", a, conts[x], conts[y], conts[z], d ? "accepts" : e.text, j ? "accepts" : je.text);
                    jp_free(d);
                    json_decref(j);
                    checked++;
                }
    print_message("%zu byte sequences in strings: jansson's verdict\n", checked);
}

/* ---------------------------------------------------------------- tests: depth */

static void test_depth(void **state)
{
    (void)state;
    sbuf b = {0};
    /* 2048 open arrays are fine, with or without a value inside */
    for (int i = 0; i < JP_MAX_DEPTH; i++) sb_ch(&b, '[');
    size_t open = b.n;
    for (int i = 0; i < JP_MAX_DEPTH; i++) sb_ch(&b, ']');
    jp_doc *d = parse_exact(b.s, b.n, NULL);
    assert_non_null(d);
    const jp_value *v = jp_root(d);
    for (int i = 1; i < JP_MAX_DEPTH; i++) {
        assert_int_equal(v->type, JP_ARRAY);
        assert_int_equal(v->n, 1);
        v = jp_at(v, 0);
    }
    assert_int_equal(v->n, 0);
    jp_free(d);
    b.n = open;
    sb_str(&b, "1");
    for (int i = 0; i < JP_MAX_DEPTH; i++) sb_ch(&b, ']');
    d = parse_exact(b.s, b.n, NULL);
    assert_non_null(d);
    jp_free(d);
    /* objects and arrays mixed, 2048 deep */
    b.n = 0;
    for (int i = 0; i < JP_MAX_DEPTH; i++) sb_str(&b, i % 2 ? "[" : "{\"k\":");
    sb_str(&b, "0");
    for (int i = JP_MAX_DEPTH - 1; i >= 0; i--) sb_str(&b, i % 2 ? "]" : "}");
    d = parse_exact(b.s, b.n, NULL);
    assert_non_null(d);
    jp_free(d);

    /* 2049: fails at the 2049th bracket */
    b.n = 0;
    for (int i = 0; i <= JP_MAX_DEPTH; i++) sb_ch(&b, '[');
    for (int i = 0; i <= JP_MAX_DEPTH; i++) sb_ch(&b, ']');
    expect_error(b.s, b.n, 1, JP_MAX_DEPTH + 1, "maximum nesting depth reached");
    b.n = 0;
    for (int i = 0; i <= JP_MAX_DEPTH; i++) sb_str(&b, "{\"a\":");
    sb_str(&b, "1");
    for (int i = 0; i <= JP_MAX_DEPTH; i++) sb_ch(&b, '}');
    jp_error e;
    assert_null(parse_exact(b.s, b.n, &e));
    assert_string_equal(e.text, "maximum nesting depth reached near '{'");
    assert_int_equal(e.position, 5 * JP_MAX_DEPTH);

    /* 100,000 and 10,000,000 deep: fail cleanly and quickly */
    size_t deep[] = {100000, 10000000};
    for (size_t k = 0; k < 2; k++) {
        b.n = 0;
        sb_grow(&b, 2 * deep[k]);
        memset(b.s, '[', deep[k]);
        memset(b.s + deep[k], ']', deep[k]);
        b.n = 2 * deep[k];
        double t0 = cpu_now();
        assert_null(parse_exact(b.s, deep[k], &e));
        assert_string_equal(e.text, "maximum nesting depth reached near '['");
        assert_int_equal(e.column, JP_MAX_DEPTH + 1);
        assert_null(parse_exact(b.s, b.n, &e));
        assert_int_equal(e.position, JP_MAX_DEPTH);
        time_limit(t0, 2.0, "a very deep input");
    }
    free(b.s);
}

/* ---------------------------------------------------------------- tests: duplicates */

static void test_duplicates_small_and_boundary(void **state)
{
    (void)state;
    /* objects of 1..60 members, a duplicate of member i at position j: found
       in the linear scan and in the hash table alike */
    size_t cases = 0;
    for (int n = 2; n <= 60; n++)
        for (int j = 1; j < n; j++)
            for (int i = 0; i < j; i += (j > 20 ? 7 : 1)) {
                sbuf b = {0};
                sb_ch(&b, '{');
                size_t at = 0;
                for (int k = 0; k < n; k++) {
                    if (k) sb_ch(&b, ',');
                    if (k == j) at = b.n;
                    sb_fmt(&b, "\"key%d\":%d", k == j ? i : k, k);
                }
                sb_ch(&b, '}');
                jp_error e;
                assert_null(parse_exact(b.s, b.n, &e));
                char want[64];
                snprintf(want, sizeof want, "duplicate object key near '\"key%d\"'", i);
                if (strcmp(e.text, want) || e.position != at)
                    fail_msg("n %d dup %d of %d: %s at %zu", n, j, i, e.text, e.position);
                free(b.s);
                cases++;
            }
    /* no duplicates: accepted, order kept */
    for (int n = 0; n <= 80; n++) {
        sbuf b = {0};
        sb_ch(&b, '{');
        for (int k = 0; k < n; k++) sb_fmt(&b, "%s\"%c%d\":%d", k ? "," : "", 'a' + k % 26, k, k);
        sb_ch(&b, '}');
        jp_doc *d = parse_exact(b.s, b.n, NULL);
        assert_non_null(d);
        assert_int_equal(jp_root(d)->n, n);
        for (int k = 0; k < n; k++) {
            char key[16];
            snprintf(key, sizeof key, "%c%d", 'a' + k % 26, k);
            assert_string_equal(jp_root(d)->u.members[k].key, key);
            assert_true(jp_get(jp_root(d), key)->u.num == k);
        }
        jp_free(d);
        free(b.s);
    }
    /* the same keys in sibling and nested objects are fine */
    const char *ok = "{\"a\":{\"a\":{\"a\":1}},\"b\":[{\"a\":1},{\"a\":2}]}";
    jp_doc *d = parse_exact(ok, strlen(ok), NULL);
    assert_non_null(d);
    jp_free(d);
    print_message("%zu duplicate placements found\n", cases);
}

static void big_object(sbuf *b, int n, int dup_of, const char *prefix)
{
    b->n = 0;
    sb_ch(b, '{');
    for (int k = 0; k < n; k++) sb_fmt(b, "%s\"%s%d\":%d", k ? "," : "", prefix, k, k);
    if (dup_of >= 0) sb_fmt(b, ",\"%s%d\":0", prefix, dup_of);
    sb_ch(b, '}');
}

static void test_duplicates_large(void **state)
{
    (void)state;
    sbuf b = {0};
    const int n = 100000;
    big_object(&b, n, -1, "member-");
    double t0 = cpu_now();
    jp_doc *d = parse_exact(b.s, b.n, NULL);
    time_limit(t0, 1.0, "a 100k-member object");
    assert_non_null(d);
    assert_int_equal(jp_root(d)->n, n);
    assert_true(jp_get(jp_root(d), "member-99999")->u.num == 99999);
    assert_string_equal(jp_root(d)->u.members[54321].key, "member-54321");
    jp_free(d);

    jp_error e;
    big_object(&b, n, 12345, "member-");
    t0 = cpu_now();
    assert_null(parse_exact(b.s, b.n, &e));
    time_limit(t0, 1.0, "a 100k-member object with a duplicate");
    assert_string_equal(e.text, "duplicate object key near '\"member-12345\"'");
    big_object(&b, n, 0, "");
    assert_null(parse_exact(b.s, b.n, &e));
    assert_string_equal(e.text, "duplicate object key near '\"0\"'");

    /* large objects inside large objects, each with its own table */
    b.n = 0;
    sb_ch(&b, '[');
    for (int o = 0; o < 3; o++) {
        sb_str(&b, o ? ",{" : "{");
        for (int k = 0; k < 200; k++) {
            sb_fmt(&b, "%s\"k%d\":", k ? "," : "", k);
            if (k == 100) {
                sb_ch(&b, '{');
                for (int m = 0; m < 300; m++) sb_fmt(&b, "%s\"k%d\":%d", m ? "," : "", m, m);
                sb_ch(&b, '}');
            } else {
                sb_fmt(&b, "%d", k);
            }
        }
        sb_ch(&b, '}');
    }
    size_t keep = b.n;
    sb_ch(&b, ']');
    d = parse_exact(b.s, b.n, NULL);
    assert_non_null(d);
    assert_int_equal(jp_at(jp_root(d), 2)->n, 200);
    assert_int_equal(jp_get(jp_at(jp_root(d), 2), "k100")->n, 300);
    jp_free(d);
    b.n = keep - 1; /* a duplicate in the outer object after the inner one closed */
    sb_str(&b, ",\"k100\":1}]");
    assert_null(parse_exact(b.s, b.n, &e));
    assert_string_equal(e.text, "duplicate object key near '\"k100\"'");
    free(b.s);
}

/* ---------------------------------------------------------------- tests: big strings */

static void test_big_string(void **state)
{
    (void)state;
    const size_t n = 10u << 20;
    char *s = malloc(n + 2);
    assert_non_null(s);
    s[0] = '"';
    for (size_t i = 0; i < n; i++) s[1 + i] = (char)('a' + i % 26);
    s[n + 1] = '"';
    double t0 = cpu_now();
    jp_doc *d = parse_exact(s, n + 2, NULL);
    time_limit(t0, 1.0, "a 10 MB string");
    assert_non_null(d);
    assert_int_equal(jp_root(d)->type, JP_STRING);
    assert_int_equal(jp_root(d)->n, n);
    assert_int_equal(memcmp(jp_root(d)->u.str, s + 1, n), 0);
    assert_int_equal(jp_root(d)->u.str[n], 0);
    jp_free(d);

    /* escapes and multi-byte characters throughout; decoded like jansson */
    sbuf b = {0};
    sb_ch(&b, '"');
    while (b.n < n) sb_str(&b, "abc\\n\\u00e9\xC3\xA9\xE2\x82\xAC\\ud83d\\ude00\xF0\x9F\x98\x80 \\\"/\\/xyzxyzxyzxyzxyzxyzxyz");
    sb_ch(&b, '"');
    t0 = cpu_now();
    d = parse_exact(b.s, b.n, NULL);
    time_limit(t0, 1.0, "a 10 MB string with escapes");
    jp_free(d);
    assert_true(agree(b.s, b.n, "10 MB escaped string"));
    /* an error at the very end: its position, and the tail of the string near it */
    b.s[b.n - 1] = '\x01';
    jp_error e;
    assert_null(parse_exact(b.s, b.n, &e));
    check_error_shape(b.s, b.n, &e);
    assert_int_equal(e.position, b.n - 1);
    assert_non_null(strstr(e.text, "control character 0x1 near '..."));
    assert_non_null(strstr(e.text, "xyz\\x01'"));
    b.s[b.n - 1] = 'x';
    assert_null(parse_exact(b.s, b.n, &e));
    assert_int_equal(e.position, b.n);
    assert_non_null(strstr(e.text, "premature end of input near '..."));
    free(b.s);
    free(s);
}

/* ---------------------------------------------------------------- tests: out of memory */

typedef struct {
    long calls, fail_at, live;
    size_t bytes_live;
} counting;

static void *cnt_alloc(void *ctx, size_t n)
{
    counting *c = ctx;
    if (++c->calls == c->fail_at) return NULL;
    size_t *p = malloc(n + 16);
    if (!p) return NULL;
    p[0] = n;
    c->live++;
    c->bytes_live += n;
    return (char *)p + 16;
}

static void cnt_release(void *ctx, void *p)
{
    counting *c = ctx;
    size_t *q = (size_t *)((char *)p - 16);
    c->live--;
    c->bytes_live -= q[0];
    free(q);
}

static void oom_document(sbuf *b)
{
    /* exercises every allocation: frames beyond the first 32, > 64 items,
       > 32 members, a hash table and its growth, a long number, a string
       larger than a block, several blocks */
    sb_str(b, "{\"deep\":");
    for (int i = 0; i < 40; i++) sb_ch(b, '[');
    for (int i = 0; i < 40; i++) sb_ch(b, ']');
    sb_str(b, ",\"items\":[");
    for (int i = 0; i < 3000; i++) sb_fmt(b, "%s%d.5", i ? "," : "", i);
    sb_str(b, "],\"members\":{");
    for (int i = 0; i < 200; i++) sb_fmt(b, "%s\"m%d\":\"v\\n%d\"", i ? "," : "", i, i);
    sb_str(b, "},\"long\":0.");
    for (int i = 0; i < 100; i++) sb_ch(b, '7');
    sb_str(b, ",\"big\":\"");
    for (int i = 0; i < 100000; i++) sb_ch(b, 'x');
    sb_str(b, "\"}");
}

static void test_out_of_memory(void **state)
{
    (void)state;
    sbuf b = {0};
    oom_document(&b);
    counting c = {0};
    jp_allocator al = {cnt_alloc, cnt_release, &c};
    jp_doc *d = jp_parse_with(b.s, b.n, &al, NULL);
    assert_non_null(d);
    long total = c.calls;
    assert_true(total > 8);
    jp_doc *ref = jp_parse(b.s, b.n, NULL);
    assert_int_equal(jp_same(jp_root(d), jp_root(ref)), 0);
    jp_free(ref);
    jp_free(d);
    assert_int_equal(c.live, 0);
    for (long k = 1; k <= total; k++) {
        counting cc = {0, k, 0, 0};
        jp_allocator a2 = {cnt_alloc, cnt_release, &cc};
        jp_error e;
        d = jp_parse_with(b.s, b.n, &a2, &e);
        if (d) fail_msg("allocation %ld failing: parsed", k);
        assert_string_equal(e.text, "out of memory");
        check_error_shape(b.s, b.n, &e);
        if (cc.live) fail_msg("allocation %ld failing: %ld blocks leaked", k, cc.live);
    }
    print_message("each of %ld allocations failing: \"out of memory\", nothing leaked\n", total);
    free(b.s);
}

/* ---------------------------------------------------------------- tests: threads */

typedef struct {
    const char *s;
    size_t n;
    const jp_value *ref;
    int bad;
} thread_arg;

static void *parse_thread(void *p)
{
    thread_arg *a = p;
    for (int i = 0; i < 300; i++) {
        jp_doc *d = jp_parse(a->s, a->n, NULL);
        if (!d || jp_same(jp_root(d), a->ref)) a->bad++;
        /* and read the shared document */
        if (jp_get(a->ref, "carrier") == NULL) a->bad++;
        jp_free(d);
    }
    return NULL;
}

static void test_threads(void **state)
{
    (void)state;
    char path[256];
    snprintf(path, sizeof path, "%s/examples/soyuz.json", repo_root());
    size_t n;
    char *s = slurp(path, &n);
    assert_non_null(s);
    jp_doc *ref = jp_parse(s, n, NULL);
    assert_non_null(ref);
    pthread_t t[4];
    thread_arg a[4];
    for (int i = 0; i < 4; i++) {
        a[i] = (thread_arg){s, n, jp_root(ref), 0};
        assert_int_equal(pthread_create(&t[i], NULL, parse_thread, &a[i]), 0);
    }
    for (int i = 0; i < 4; i++) {
        pthread_join(t[i], NULL);
        assert_int_equal(a[i].bad, 0);
    }
    jp_free(ref);
    free(s);
}

/* ---------------------------------------------------------------- benchmark (JSONP_BENCH=1) */

static double best_of(int reps, int iters, int which, const char *s, size_t n)
{
    double best = 1e30;
    for (int r = 0; r < reps; r++) {
        double t0 = cpu_now();
        for (int i = 0; i < iters; i++) {
            if (which) {
                jp_doc *d = jp_parse(s, n, NULL);
                if (!d) abort();
                jp_free(d);
            } else {
                json_error_t je;
                json_t *j = json_loadb(s, n, JSON_DECODE_ANY | JSON_REJECT_DUPLICATES, &je);
                if (!j) abort();
                json_decref(j);
            }
        }
        double dt = (cpu_now() - t0) / iters;
        if (dt < best) best = dt;
    }
    return best;
}

static void test_benchmark(void **state)
{
    (void)state;
    if (!getenv("JSONP_BENCH")) {
        skip();
        return;
    }
    char path[256];
    snprintf(path, sizeof path, "%s/examples/soyuz.json", repo_root());
    size_t n;
    char *s = slurp(path, &n);
    assert_non_null(s);
    double tj = best_of(7, 3000, 0, s, n), tp = best_of(7, 3000, 1, s, n);
    print_message("soyuz.json (%zu bytes): jansson %.2f us, jsonp %.2f us per parse: %.1fx\n", n, tj * 1e6, tp * 1e6,
                  tj / tp);
    sbuf b = {0};
    sb_str(&b, "{\"cases\":[");
    for (int i = 0; i < 1000; i++) {
        if (i) sb_ch(&b, ',');
        sb_add(&b, s, n);
    }
    sb_str(&b, "]}");
    double bj = best_of(5, 3, 0, b.s, b.n), bp = best_of(5, 3, 1, b.s, b.n);
    print_message("batch of 1000 (%.2f MB): jansson %.2f ms = %.0f MB/s, jsonp %.2f ms = %.0f MB/s: %.1fx\n",
                  b.n / 1e6, bj * 1e3, b.n / bj / 1e6, bp * 1e3, b.n / bp / 1e6, bj / bp);
    jp_doc *d = jp_parse(b.s, b.n, NULL);
    print_message("batch arena: %.2f MB\n", jp_doc_bytes(d) / 1e6);
    jp_free(d);
    /* numbers as clients print them: 100k random doubles, shortest round trip (%.17g) */
    tl_rng r;
    tl_rng_seed(&r, 5);
    b.n = 0;
    sb_ch(&b, '[');
    for (int i = 0; i < 100000; i++) sb_fmt(&b, "%s%.17g", i ? "," : "", tl_uniform(&r, -1e4, 1e4));
    sb_ch(&b, ']');
    bj = best_of(5, 3, 0, b.s, b.n);
    bp = best_of(5, 3, 1, b.s, b.n);
    print_message("100k %%.17g numbers (%.2f MB): jansson %.2f ms = %.0f MB/s, jsonp %.2f ms = %.0f MB/s: %.1fx\n",
                  b.n / 1e6, bj * 1e3, b.n / bj / 1e6, bp * 1e3, b.n / bp / 1e6, bj / bp);
    free(b.s);
    free(s);
    assert_true(tj / tp >= 5.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_api_basics),
        cmocka_unit_test(test_files_match_jansson),
        cmocka_unit_test(test_file_prefixes),
        cmocka_unit_test(test_random_documents),
        cmocka_unit_test(test_random_duplicates),
        cmocka_unit_test(test_mutations),
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_rejections),
        cmocka_unit_test(test_depth),
        cmocka_unit_test(test_duplicates_small_and_boundary),
        cmocka_unit_test(test_duplicates_large),
        cmocka_unit_test(test_big_string),
        cmocka_unit_test(test_out_of_memory),
        cmocka_unit_test(test_threads),
        cmocka_unit_test(test_benchmark),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
