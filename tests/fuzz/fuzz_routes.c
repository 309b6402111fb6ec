/*
 * libFuzzer harness: the daemon's own request handling without sockets. The
 * input is a request in a small HTTP-like text form,
 *
 *     METHOD SP PATH [?QUERY] LF
 *     Name: value LF          (Content-Type, Content-Length; X-Too-Large: the
 *     ...                      transport stopped keeping the body past max_body)
 *     LF
 *     BODY...
 *
 * fed to gxd_route_sync() (routes.c, batch.c, metrics.c: the server objects
 * but main.c and http.c), as http.c would: method, path without the query,
 * the two headers, the body with a NUL after it. The method and path also go
 * through the per-request log line (log.c) as http.c writes it.
 *
 * Oracles, beyond the sanitizers: a reply always comes, with a status the
 * daemon may answer and never 500; a fixed reply is the one built at start;
 * a JSON body is one object whose "status" and error code agree with the
 * status; POST-only and GET-only routes keep to their methods; the log line
 * stays within GXD_LINE_MAX, on one line, and is valid JSON.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "batch.h"
#include "check.h"
#include "log.h"
#include "metrics.h"
#include "routes.h"

#define FZ_MAX_BODY 16384   /* small, so that 413 is reachable */
#define FZ_MAX_LOADS 16

static gxd_pool *g_pool;

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void fz_atexit(void)
{
    gxd_pool_free(g_pool);
    gxd_routes_free();
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    gxd_log_init(GXD_LOG_JSON);
    gxd_metrics_init();
    /* One solver thread: the chunks of a batch run in order on one scratch,
       so that an input replays the same way. */
    g_pool = gxd_pool_new(1, 4);
    gxd_routes_config rc = {.max_body = FZ_MAX_BODY, .max_loads = FZ_MAX_LOADS, .pool = g_pool};
    if (!g_pool || gxd_routes_init(&rc) != 0)
        abort();
    atexit(fz_atexit);
    return 0;
}

/* Up to the next LF (a CR before it dropped) as a NUL-terminated copy. */
static char *take_line(const uint8_t **p, const uint8_t *end)
{
    const uint8_t *s = *p, *e = s;
    while (e < end && *e != '\n')
        e++;
    size_t n = (size_t)(e - s);
    if (n && s[n - 1] == '\r')
        n--;
    char *line = malloc(n + 1);
    if (!line)
        abort();
    memcpy(line, s, n);
    line[n] = '\0';
    *p = e < end ? e + 1 : e;
    return line;
}

/* As http.c's declared_length(). */
static long long declared_length(const char *v)
{
    char *end;
    long long n = strtoll(v, &end, 10);
    return end == v || n < 0 ? -1 : n;
}

/* The log line of http.c's log_request(), kept in memory instead of written. */
static void check_log_line(const char *method, const char *path, int status)
{
    char m[16], pth[256];
    snprintf(m, sizeof m, "%s", method);
    snprintf(pth, sizeof pth, "%s", path);
    gxd_line l;
    gxd_line_begin(&l, "info", NULL);
    gxd_line_str(&l, "method", m);
    gxd_line_str(&l, "path", pth);
    gxd_line_int(&l, "status", status);
    gxd_line_ms(&l, "duration_ms", 1234567);
    gxd_line_uint(&l, "bytes_in", (uint64_t)INT64_MAX);   /* jansson reads up to int64 */
    FZ_REQUIRE(l.len + 2 <= GXD_LINE_MAX, "log line of %zu bytes", l.len);
    l.buf[l.len++] = '}';   /* what gxd_line_end() adds */
    FZ_REQUIRE(memchr(l.buf, '\n', l.len) == NULL, "a newline inside a log line");
    json_t *j = fz_parse_object(l.buf, l.len, "log line");
    FZ_REQUIRE(json_integer_value(json_object_get(j, "status")) == status, "log status");
    json_decref(j);
}

static void check_reply(const gxd_request *rq, const gxd_reply *rp)
{
    int status = rp->status;
    FZ_REQUIRE(fz_status_ok(status), "status %d for %s %s", status, rq->method, rq->path);
    FZ_REQUIRE(rp->job == NULL, "a job left after gxd_route_sync");
    const char *body;
    size_t len;
    const char *type;
    if (rp->fixed != GXD_FIXED_NONE) {
        const gxd_fixed_reply *f = gxd_fixed_get(rp->fixed);
        FZ_REQUIRE(f != NULL, "fixed reply %d does not exist", (int)rp->fixed);
        FZ_REQUIRE(f->status == status, "fixed reply %d: status %d, reply says %d", (int)rp->fixed,
                   f->status, status);
        body = f->body;
        len = f->len;
        type = f->content_type;
    } else {
        FZ_REQUIRE(rp->out->len > 0, "an empty body for %s %s", rq->method, rq->path);
        body = rp->out->data;
        len = rp->out->len;
        type = rp->content_type;
    }
    FZ_REQUIRE(type != NULL, "no content type");
    if (strcmp(type, "application/json") == 0) {
        json_t *j = fz_parse_object(body, len, "reply body");
        if (json_object_get(j, "status") && (status != 200 || rp->endpoint == GXD_EP_SOLVE))
            fz_check_result(j, status, -1, "reply body");
        if (status == 200 && rp->endpoint == GXD_EP_BATCH) {
            json_t *results = json_object_get(j, "results");
            FZ_REQUIRE(json_is_array(results), "a batch reply without results");
            for (size_t i = 0; i < json_array_size(results); i++) {
                json_t *it = json_array_get(results, i);
                const char *st = json_string_value(json_object_get(it, "status"));
                FZ_REQUIRE(st != NULL, "batch item %zu without a status", i);
                if (strcmp(st, "ok") == 0) {
                    fz_check_result(it, 200, (long)i, "batch item");
                } else {
                    const char *code = json_string_value(
                        json_object_get(json_object_get(it, "error"), "code"));
                    FZ_REQUIRE(code != NULL, "batch item %zu without a code", i);
                    int s = fz_code_status(code);
                    FZ_REQUIRE(s >= 400 && s < 500, "batch item %zu: %s", i, code);
                    fz_check_result(it, s, (long)i, "batch item");
                }
            }
        }
        json_decref(j);
    }
    /* Routes keep to their methods. */
    int post = rp->endpoint == GXD_EP_SOLVE || rp->endpoint == GXD_EP_BATCH;
    if (status == 200 && post)
        FZ_REQUIRE(strcmp(rq->method, "POST") == 0, "200 for %s on a POST route", rq->method);
    if (status == 200 && !post) {
        FZ_REQUIRE(rp->endpoint != GXD_EP_OTHER, "200 for an unknown path");
        FZ_REQUIRE(!strcmp(rq->method, "GET") || !strcmp(rq->method, "HEAD"),
                   "200 for %s on a GET route", rq->method);
    }
    if (rp->endpoint == GXD_EP_OTHER)
        FZ_REQUIRE(status == 404, "status %d for an unknown path", status);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const uint8_t *p = data, *end = data + size;
    char *start = take_line(&p, end);
    char *sp = strchr(start, ' ');
    const char *method = start, *path = "";
    if (sp) {
        *sp = '\0';
        path = sp + 1;
        char *q = strchr(sp + 1, '?');      /* MHD hands the path without the query */
        if (q)
            *q = '\0';
    }
    char *headers[16];
    int nh = 0;
    const char *content_type = NULL;
    long long content_length = -1;
    int too_large = 0;
    while (p < end && nh < 16) {
        char *h = take_line(&p, end);
        headers[nh++] = h;
        if (h[0] == '\0')
            break;
        char *colon = strchr(h, ':');
        if (!colon)
            continue;
        *colon = '\0';
        char *v = colon + 1;
        v += strspn(v, " \t");
        if (!strcasecmp(h, "content-type"))
            content_type = v;
        else if (!strcasecmp(h, "content-length"))
            content_length = declared_length(v);
        else if (!strcasecmp(h, "x-too-large"))
            too_large = 1;
    }
    /* The body, kept by the transport with a NUL after it. */
    size_t body_len = (size_t)(end - p);
    char *body = malloc(body_len + 1);
    if (!body)
        abort();
    memcpy(body, p, body_len);
    body[body_len] = '\0';

    gx_buf out = {0};
    gxd_reply rp = {.out = &out};
    gxd_request rq = {
        .method = method,
        .path = path,
        .content_type = content_type,
        .content_length = content_length,
        .body = body,
        .body_len = body_len,
        .body_too_large = too_large || body_len > FZ_MAX_BODY,
    };
    FZ_REQUIRE(gxd_route_sync(&rq, &rp) == GXD_REPLY, "gxd_route_sync did not reply");
    check_reply(&rq, &rp);
    check_log_line(method, path, rp.status);

    gx_buf_free(&out);
    free(body);
    for (int i = 0; i < nh; i++)
        free(headers[i]);
    free(start);
    return 0;
}
