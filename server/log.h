/*
 * Structured log lines on stderr. A line is built in a caller-owned buffer and
 * written with one write(2), so lines of concurrent threads never interleave and
 * no lock is taken.
 *
 *   gxd_line l;
 *   gxd_line_begin(&l, "info", "listening");
 *   gxd_line_str(&l, "address", addr);
 *   gxd_line_uint(&l, "port", port);
 *   gxd_line_end(&l);
 */
#ifndef GXD_LOG_H
#define GXD_LOG_H

#include <stdint.h>

#include "config.h"

#define GXD_LINE_MAX 2048

typedef struct gxd_line {
    char buf[GXD_LINE_MAX];
    size_t len;
    int json;
} gxd_line;

void gxd_log_init(gxd_log_format f);
int gxd_log_requests(void);          /* per-request lines wanted */

/* Begins a line with time, level and (when not NULL) event. */
void gxd_line_begin(gxd_line *l, const char *level, const char *event);
void gxd_line_str(gxd_line *l, const char *key, const char *val);
void gxd_line_strn(gxd_line *l, const char *key, const char *val, size_t n);
void gxd_line_uint(gxd_line *l, const char *key, uint64_t v);
void gxd_line_int(gxd_line *l, const char *key, long long v);
void gxd_line_ms(gxd_line *l, const char *key, uint64_t ns);   /* milliseconds, 3 decimals */
void gxd_line_end(gxd_line *l);

/* One-field shortcut: {"level", "event", "message"}. */
void gxd_log_msg(const char *level, const char *event, const char *message);

#endif
