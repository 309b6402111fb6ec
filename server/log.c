#include "log.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Room kept free for the line's end ("}\n"), so a long value is cut rather than
   the line. */
#define RESERVE 4

static gxd_log_format g_format = GXD_LOG_JSON;

void gxd_log_init(gxd_log_format f) { g_format = f; }

int gxd_log_requests(void) { return g_format != GXD_LOG_NONE; }

static void put(gxd_line *l, const char *s, size_t n)
{
    size_t room = GXD_LINE_MAX - RESERVE - l->len;
    if (n > room)
        n = room;
    memcpy(l->buf + l->len, s, n);
    l->len += n;
}

static void putc_(gxd_line *l, char c) { put(l, &c, 1); }

/* Decimal digits of v, at least width of them (zero-padded), ending at end;
   returns where they start. By hand: LAPACK's Fortran runtime registers a
   printf modifier (libquadmath), which sends every printf of the process
   down glibc's slow positional path, and a request line has nine numbers. */
static char *digits(char *end, uint64_t v, int width)
{
    char *p = end;
    int n = 0;
    do {
        *--p = (char)('0' + v % 10);
        v /= 10;
        n++;
    } while (v != 0 || n < width);
    return p;
}

/* Bytes outside printable ASCII become \u00XX: the line stays valid JSON (and
   one line) whatever a client put in a path. */
static void put_escaped(gxd_line *l, const char *s, size_t n)
{
    static const char hex[] = "0123456789abcdef";
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '"' || c == '\\') {
            char e[2] = {'\\', (char)c};
            put(l, e, 2);
        } else if (c < 0x20 || c >= 0x7f) {
            char e[6] = {'\\', 'u', '0', '0', hex[c >> 4], hex[c & 15]};
            put(l, e, 6);
        } else {
            putc_(l, (char)c);
        }
    }
}

static int needs_quotes(const char *s, size_t n)
{
    if (n == 0)
        return 1;
    for (size_t i = 0; i < n; i++)
        if (s[i] == ' ' || s[i] == '"' || s[i] == '=' || (unsigned char)s[i] < 0x21 ||
            (unsigned char)s[i] >= 0x7f)
            return 1;
    return 0;
}

static void put_key(gxd_line *l, const char *key)
{
    if (l->json) {
        put(l, ",\"", 2);
        put(l, key, strlen(key));
        put(l, "\":", 2);
    } else {
        putc_(l, ' ');
        put(l, key, strlen(key));
        putc_(l, '=');
    }
}

/* The formatted second is cached per thread: one strftime a second, not a line. */
static size_t format_time(char *out)
{
    static _Thread_local time_t cached_sec = (time_t)-1;
    static _Thread_local char cached[24];
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    if (ts.tv_sec != cached_sec) {
        struct tm tm;
        gmtime_r(&ts.tv_sec, &tm);
        strftime(cached, sizeof cached, "%Y-%m-%dT%H:%M:%S", &tm);
        cached_sec = ts.tv_sec;
    }
    size_t n = strlen(cached);
    char ms[4], *d = digits(ms + 3, (uint64_t)(ts.tv_nsec / 1000000L), 3);
    memcpy(out, cached, n);
    out[n] = '.';
    memcpy(out + n + 1, d, 3);
    out[n + 4] = 'Z';
    out[n + 5] = 0;
    return n + 5;
}

void gxd_line_begin(gxd_line *l, const char *level, const char *event)
{
    char t[40];
    size_t tn = format_time(t);
    l->len = 0;
    l->json = g_format == GXD_LOG_JSON;
    if (l->json) {
        put(l, "{\"time\":\"", 9);
        put(l, t, tn);
        putc_(l, '"');
        gxd_line_str(l, "level", level);
    } else {
        put(l, t, tn);
        putc_(l, ' ');
        put(l, level, strlen(level));
    }
    if (event)
        gxd_line_str(l, "event", event);
}

void gxd_line_strn(gxd_line *l, const char *key, const char *val, size_t n)
{
    put_key(l, key);
    int quote = l->json || needs_quotes(val, n);
    if (quote)
        putc_(l, '"');
    put_escaped(l, val, n);
    if (quote)
        putc_(l, '"');
}

void gxd_line_str(gxd_line *l, const char *key, const char *val)
{
    gxd_line_strn(l, key, val ? val : "", val ? strlen(val) : 0);
}

void gxd_line_uint(gxd_line *l, const char *key, uint64_t v)
{
    char num[24], *d = digits(num + sizeof num, v, 1);
    put_key(l, key);
    put(l, d, (size_t)(num + sizeof num - d));
}

void gxd_line_int(gxd_line *l, const char *key, long long v)
{
    char num[24], *d = digits(num + sizeof num, v < 0 ? 0u - (uint64_t)v : (uint64_t)v, 1);
    if (v < 0)
        *--d = '-';
    put_key(l, key);
    put(l, d, (size_t)(num + sizeof num - d));
}

/* ns as milliseconds with three decimals (microseconds) */
void gxd_line_ms(gxd_line *l, const char *key, uint64_t ns)
{
    char num[32], *end = num + sizeof num;
    char *d = digits(end - 4, ns / 1000000u, 1);
    end[-4] = '.';
    digits(end, ns / 1000u % 1000u, 3);
    put_key(l, key);
    put(l, d, (size_t)(end - d));
}

void gxd_line_end(gxd_line *l)
{
    if (l->json)
        l->buf[l->len++] = '}';
    l->buf[l->len++] = '\n';
    /* One write(2): a pipe keeps writes of up to PIPE_BUF (4096 on Linux, more
       than GXD_LINE_MAX) whole, so concurrent lines never interleave. */
    size_t off = 0;
    while (off < l->len) {
        ssize_t w = write(STDERR_FILENO, l->buf + off, l->len - off);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            break;
        off += (size_t)w;
    }
}

void gxd_log_msg(const char *level, const char *event, const char *message)
{
    gxd_line l;
    gxd_line_begin(&l, level, event);
    if (message)
        gxd_line_str(&l, "message", message);
    gxd_line_end(&l);
}
