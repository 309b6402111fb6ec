#include "routes.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "embed.h"

static const char JSON_TYPE[] = "application/json";
static const char PROMETHEUS_TYPE[] = "text/plain; version=0.0.4; charset=utf-8";
static const char HTML_TYPE[] = "text/html; charset=utf-8";
static const char JS_TYPE[] = "text/javascript; charset=utf-8";
static const char CSS_TYPE[] = "text/css; charset=utf-8";

static gxd_routes_config g_cfg;
static gxd_fixed_reply g_fixed[GXD_FIXED_COUNT];
static gx_buf g_fixed_bodies[GXD_FIXED_COUNT];   /* the error bodies built at init */

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* ---------------------------------------------------------------- fixed replies */

static void set_fixed(gxd_fixed id, int status, const char *body, size_t len)
{
    g_fixed[id] = (gxd_fixed_reply){.status = status, .content_type = JSON_TYPE,
                                    .body = body, .len = len};
}

/* An embedded file, 200. */
static void set_asset(gxd_fixed id, const char *type, const unsigned char *body, size_t len)
{
    set_fixed(id, 200, (const char *)body, len);
    g_fixed[id].content_type = type;
}

/* An error reply whose body is the library's error encoding, once. */
static int fixed_error(gxd_fixed id, gx_code code, const char *message)
{
    gx_error e;
    gx_error_clear(&e);
    e.code = code;
    snprintf(e.message, sizeof e.message, "%s", message);
    gx_buf *b = &g_fixed_bodies[id];
    if (gx_encode_error(&e, -1, 0, b) != 0)
        return -1;
    set_fixed(id, gx_code_http_status(code), b->data, b->len);
    return 0;
}

static int build_errors(void)
{
    char too_large[GX_MESSAGE_MAX];
    snprintf(too_large, sizeof too_large, "request body larger than %zu bytes (--max-body)",
             g_cfg.max_body);
    int rc = fixed_error(GXD_FIXED_NOT_FOUND, GX_NOT_FOUND, "no such endpoint");
    rc |= fixed_error(GXD_FIXED_GET_ONLY, GX_METHOD_NOT_ALLOWED, "this endpoint takes GET or HEAD");
    rc |= fixed_error(GXD_FIXED_POST_ONLY, GX_METHOD_NOT_ALLOWED, "this endpoint takes POST");
    rc |= fixed_error(GXD_FIXED_MEDIA_TYPE, GX_UNSUPPORTED_MEDIA_TYPE,
                      "Content-Type must be application/json");
    rc |= fixed_error(GXD_FIXED_TOO_LARGE, GX_TOO_LARGE, too_large);
    rc |= fixed_error(GXD_FIXED_BUSY_CONNECTIONS, GX_OVERLOADED,
                      "too many open connections, retry later");
    rc |= fixed_error(GXD_FIXED_BUSY_BATCH, GX_OVERLOADED, "batch queue full, retry later");
    rc |= fixed_error(GXD_FIXED_SHUTTING_DOWN, GX_OVERLOADED, "shutting down");
    rc |= fixed_error(GXD_FIXED_INTERNAL, GX_INTERNAL, "out of memory");
    return rc;
}

int gxd_routes_init(const gxd_routes_config *cfg)
{
    static const char healthz[] = "{\"status\":\"ok\"}";
    g_cfg = *cfg;
    set_fixed(GXD_FIXED_HEALTHZ, 200, healthz, sizeof healthz - 1);
    set_fixed(GXD_FIXED_SCHEMA_REQUEST, 200, (const char *)gxd_embed_request_schema,
              gxd_embed_request_schema_len);
    set_fixed(GXD_FIXED_SCHEMA_RESPONSE, 200, (const char *)gxd_embed_response_schema,
              gxd_embed_response_schema_len);
    set_fixed(GXD_FIXED_OPENAPI, 200, (const char *)gxd_embed_openapi, gxd_embed_openapi_len);
    set_asset(GXD_FIXED_WWW_INDEX, HTML_TYPE, gxd_embed_www_index, gxd_embed_www_index_len);
    set_asset(GXD_FIXED_WWW_APP, JS_TYPE, gxd_embed_www_app, gxd_embed_www_app_len);
    set_asset(GXD_FIXED_WWW_STYLE, CSS_TYPE, gxd_embed_www_style, gxd_embed_www_style_len);
    set_asset(GXD_FIXED_EXAMPLE_SOYUZ, JSON_TYPE, gxd_embed_example_soyuz,
              gxd_embed_example_soyuz_len);
    set_asset(GXD_FIXED_EXAMPLE_ENERGIYA, JSON_TYPE, gxd_embed_example_energiya,
              gxd_embed_example_energiya_len);
    set_asset(GXD_FIXED_EXAMPLE_RAIL_STORE, JSON_TYPE, gxd_embed_example_rail_store,
              gxd_embed_example_rail_store_len);
    set_asset(GXD_FIXED_EXAMPLE_SOYUZ_SEPARATION, JSON_TYPE, gxd_embed_example_soyuz_separation,
              gxd_embed_example_soyuz_separation_len);
    set_asset(GXD_FIXED_EXAMPLE_RAIL_RELEASE, JSON_TYPE, gxd_embed_example_rail_release,
              gxd_embed_example_rail_release_len);
    if (build_errors() != 0) {
        gxd_routes_free();
        return -1;
    }
    g_fixed[GXD_FIXED_GET_ONLY].allow = "GET, HEAD";
    g_fixed[GXD_FIXED_POST_ONLY].allow = "POST";
    /* An early 413 leaves the body unread on the socket: the connection
       cannot carry another request. */
    g_fixed[GXD_FIXED_TOO_LARGE].close = 1;
    g_fixed[GXD_FIXED_BUSY_CONNECTIONS].close = 1;
    g_fixed[GXD_FIXED_BUSY_CONNECTIONS].retry_after = "1";
    g_fixed[GXD_FIXED_BUSY_BATCH].retry_after = "1";
    g_fixed[GXD_FIXED_SHUTTING_DOWN].close = 1;
    return 0;
}

const gxd_fixed_reply *gxd_fixed_get(gxd_fixed id)
{
    return (unsigned)id < GXD_FIXED_COUNT && id != GXD_FIXED_NONE ? &g_fixed[id] : NULL;
}

/* ---------------------------------------------------------------- solver scratch */

/* One gx_solution per HTTP worker thread, reused by every solve on it; freed
   when the thread ends. */
static pthread_key_t g_scratch_key;
static pthread_once_t g_scratch_once = PTHREAD_ONCE_INIT;
static int g_scratch_ok;

static void scratch_free(void *p) { gx_solution_free(p); }

static void scratch_key_init(void)
{
    g_scratch_ok = pthread_key_create(&g_scratch_key, scratch_free) == 0;
}

static gx_solution *thread_scratch(void)
{
    pthread_once(&g_scratch_once, scratch_key_init);
    if (!g_scratch_ok)
        return NULL;
    gx_solution *s = pthread_getspecific(g_scratch_key);
    if (!s && (s = gx_solution_new()) != NULL && pthread_setspecific(g_scratch_key, s) != 0) {
        gx_solution_free(s);
        s = NULL;
    }
    return s;
}

void gxd_routes_free(void)
{
    if (g_scratch_ok) {
        gx_solution *s = pthread_getspecific(g_scratch_key);
        pthread_setspecific(g_scratch_key, NULL);
        gx_solution_free(s);
    }
    for (int i = 0; i < GXD_FIXED_COUNT; i++)
        gx_buf_free(&g_fixed_bodies[i]);
    memset(g_fixed, 0, sizeof g_fixed);
}

/* ---------------------------------------------------------------- handlers */

static gxd_step fixed(gxd_reply *rp, gxd_fixed id)
{
    rp->fixed = id;
    rp->status = g_fixed[id].status;
    return GXD_REPLY;
}

/* A body was to be appended but nothing came: the library ran out of memory. */
static gxd_step dynamic(gxd_reply *rp, int status, size_t len_before)
{
    if (rp->out->len == len_before)
        return fixed(rp, GXD_FIXED_INTERNAL);
    rp->status = status;
    return GXD_REPLY;
}

static gxd_step solve(const gxd_request *rq, gxd_reply *rp)
{
    gx_solution *scratch = thread_scratch();
    if (!scratch)
        return fixed(rp, GXD_FIXED_INTERNAL);
    gx_limits lim = {.max_loads = g_cfg.max_loads, .max_threads = g_cfg.threads_per_solve};
    gx_request_stats st = {0};
    size_t before = rp->out->len;
    int status = gx_solve_json(rq->body, rq->body_len, &lim, 0, rp->out, scratch, &st);
    rp->loads = st.n_loads;
    rp->friction_iterations = st.friction_iterations;
    gxd_metrics_solves(status == 200, status != 200, st.n_loads, (uint64_t)st.friction_iterations);
    return dynamic(rp, status, before);
}

static gxd_step batch(const gxd_request *rq, gxd_reply *rp)
{
    static const char empty[] = "{\"results\":[]}";
    size_t before = rp->out->len;
    gx_error err;
    gx_error_clear(&err);
    uint64_t t0 = now_ns();
    gx_batch *b = gx_batch_parse_threads(rq->body, rq->body_len, g_cfg.parse_threads, &err);
    rp->parse_ns = now_ns() - t0;
    if (!b) {
        if (err.code == GX_OK || gx_encode_error(&err, -1, 0, rp->out) != 0)
            return fixed(rp, GXD_FIXED_INTERNAL);
        return dynamic(rp, gx_code_http_status(err.code), before);
    }
    if (gx_batch_count(b) == 0) {
        gx_batch_free(b);
        (void)gx_buf_append(rp->out, empty, sizeof empty - 1);   /* failed: dynamic() says 500 */
        return dynamic(rp, 200, before);
    }
    gx_limits lim = {.max_loads = g_cfg.max_loads, .max_threads = g_cfg.threads_per_solve};
    int overloaded;
    rp->job = gxd_job_submit(g_cfg.pool, b, &lim, &overloaded);
    if (!rp->job) {
        gx_batch_free(b);
        if (overloaded)
            gxd_metrics_batch_rejected();
        return fixed(rp, overloaded ? GXD_FIXED_BUSY_BATCH : GXD_FIXED_INTERNAL);
    }
    return GXD_PENDING;
}

static gxd_step metrics(const gxd_request *rq, gxd_reply *rp)
{
    (void)rq;
    size_t before = rp->out->len;
    if (gxd_metrics_render(rp->out) != 0)
        return fixed(rp, GXD_FIXED_INTERNAL);
    rp->content_type = PROMETHEUS_TYPE;
    return dynamic(rp, 200, before);
}

/* ---------------------------------------------------------------- routing */

typedef struct route {
    const char *path;
    gxd_endpoint endpoint;
    int post;                  /* POST with a JSON body; else GET/HEAD */
    gxd_fixed fixed;           /* GET: a fixed reply, or */
    gxd_step (*handler)(const gxd_request *, gxd_reply *);
} route;

static const route ROUTES[] = {
    {"/v1/solve", GXD_EP_SOLVE, 1, GXD_FIXED_NONE, solve},
    {"/v1/solve/batch", GXD_EP_BATCH, 1, GXD_FIXED_NONE, batch},
    {"/v1/schema/request", GXD_EP_SCHEMA_REQUEST, 0, GXD_FIXED_SCHEMA_REQUEST, NULL},
    {"/v1/schema/response", GXD_EP_SCHEMA_RESPONSE, 0, GXD_FIXED_SCHEMA_RESPONSE, NULL},
    {"/openapi.json", GXD_EP_OPENAPI, 0, GXD_FIXED_OPENAPI, NULL},
    {"/healthz", GXD_EP_HEALTHZ, 0, GXD_FIXED_HEALTHZ, NULL},
    {"/metrics", GXD_EP_METRICS, 0, GXD_FIXED_NONE, metrics},
    {"/", GXD_EP_WORKBENCH, 0, GXD_FIXED_WWW_INDEX, NULL},
    {"/app.js", GXD_EP_WORKBENCH, 0, GXD_FIXED_WWW_APP, NULL},
    {"/style.css", GXD_EP_WORKBENCH, 0, GXD_FIXED_WWW_STYLE, NULL},
    {"/examples/soyuz.json", GXD_EP_WORKBENCH, 0, GXD_FIXED_EXAMPLE_SOYUZ, NULL},
    {"/examples/energiya.json", GXD_EP_WORKBENCH, 0, GXD_FIXED_EXAMPLE_ENERGIYA, NULL},
    {"/examples/rail-store.json", GXD_EP_WORKBENCH, 0, GXD_FIXED_EXAMPLE_RAIL_STORE, NULL},
    {"/examples/soyuz-separation.json", GXD_EP_WORKBENCH, 0, GXD_FIXED_EXAMPLE_SOYUZ_SEPARATION,
     NULL},
    {"/examples/rail-release.json", GXD_EP_WORKBENCH, 0, GXD_FIXED_EXAMPLE_RAIL_RELEASE, NULL},
};

static const route *find_route(const char *path)
{
    for (size_t i = 0; i < sizeof ROUTES / sizeof ROUTES[0]; i++)
        if (strcmp(ROUTES[i].path, path) == 0)
            return &ROUTES[i];
    return NULL;
}

/* application/json, any case, parameters allowed: "application/json; charset=utf-8". */
static int is_json(const char *ct)
{
    static const char want[] = "application/json";
    if (!ct)
        return 0;
    ct += strspn(ct, " \t");
    if (strncasecmp(ct, want, sizeof want - 1) != 0)
        return 0;
    ct += sizeof want - 1;
    ct += strspn(ct, " \t");
    return *ct == '\0' || *ct == ';';
}

static void reply_reset(gxd_reply *rp)
{
    gx_buf *out = rp->out;
    *rp = (gxd_reply){.endpoint = GXD_EP_OTHER, .content_type = JSON_TYPE, .out = out};
}

gxd_step gxd_route_head(const gxd_request *rq, gxd_reply *rp)
{
    reply_reset(rp);
    const route *r = find_route(rq->path ? rq->path : "");
    if (!r)
        return fixed(rp, GXD_FIXED_NOT_FOUND);
    rp->endpoint = r->endpoint;
    const char *m = rq->method ? rq->method : "";
    if (!r->post) {
        if (strcmp(m, "GET") != 0 && strcmp(m, "HEAD") != 0)
            return fixed(rp, GXD_FIXED_GET_ONLY);
        return r->handler ? r->handler(rq, rp) : fixed(rp, r->fixed);
    }
    if (strcmp(m, "POST") != 0)
        return fixed(rp, GXD_FIXED_POST_ONLY);
    if (!is_json(rq->content_type))
        return fixed(rp, GXD_FIXED_MEDIA_TYPE);
    if (rq->content_length >= 0 && (unsigned long long)rq->content_length > g_cfg.max_body)
        return fixed(rp, GXD_FIXED_TOO_LARGE);
    return GXD_NEED_BODY;
}

gxd_step gxd_route_body(const gxd_request *rq, gxd_reply *rp)
{
    const route *r = find_route(rq->path ? rq->path : "");
    if (!r || !r->post)              /* gxd_route_head() said no body was wanted */
        return fixed(rp, GXD_FIXED_INTERNAL);
    if (rq->body_too_large || rq->body_len > g_cfg.max_body)
        return fixed(rp, GXD_FIXED_TOO_LARGE);
    return r->handler(rq, rp);
}

static void finish(gxd_reply *rp, int in_place)
{
    gxd_job_stats st;
    gxd_job_stats_get(rp->job, &st);
    rp->loads = st.loads;
    rp->friction_iterations = st.friction_iterations;
    rp->solve_ns = st.solve_ns;
    size_t before = rp->out->len;
    uint64_t t0 = now_ns();
    if (st.cancelled) {
        fixed(rp, GXD_FIXED_SHUTTING_DOWN);
    } else if (st.out_of_memory) {
        fixed(rp, GXD_FIXED_INTERNAL);
    } else if (in_place) {
        gxd_job_drop_batch(rp->job);
        rp->pieces = rp->job;
        rp->job = NULL;
        rp->status = 200;
    } else if (gxd_job_write(rp->job, rp->out) != 0) {
        fixed(rp, GXD_FIXED_INTERNAL);
    } else {
        dynamic(rp, 200, before);
    }
    rp->write_ns = now_ns() - t0;
    gxd_job_free(rp->job);
    rp->job = NULL;
}

void gxd_route_finish(gxd_reply *rp) { finish(rp, 0); }

void gxd_route_finish_in_place(gxd_reply *rp) { finish(rp, 1); }

void gxd_route_abandon(gxd_reply *rp)
{
    if (!rp->job)
        return;
    gxd_job_wait(rp->job);           /* its chunks may still be running */
    gxd_job_free(rp->job);
    rp->job = NULL;
}

gxd_step gxd_route_sync(const gxd_request *rq, gxd_reply *rp)
{
    gxd_step s = gxd_route_head(rq, rp);
    if (s == GXD_NEED_BODY)
        s = gxd_route_body(rq, rp);
    if (s == GXD_PENDING) {
        gxd_job_wait(rp->job);
        gxd_route_finish(rp);
    }
    return GXD_REPLY;
}
