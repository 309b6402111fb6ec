#include "metrics.h"

#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>

#include "gaussrx.h"

static const char *const ENDPOINT_NAMES[GXD_EP_COUNT] = {
    "/v1/solve",         "/v1/solve/batch", "/v1/schema/request", "/v1/schema/response",
    "/openapi.json",     "/healthz",        "/metrics",           "workbench",
    "other",
};

const char *gxd_endpoint_name(gxd_endpoint ep)
{
    return (unsigned)ep < GXD_EP_COUNT ? ENDPOINT_NAMES[ep] : "other";
}

/* Statuses the daemon answers with; anything else is counted as "other". */
static const int STATUSES[] = {200, 400, 404, 405, 413, 415, 422, 500, 503};
#define N_STATUS (sizeof STATUSES / sizeof STATUSES[0])
#define ST_OTHER N_STATUS
#define ST_NONE (N_STATUS + 1)     /* ended without a reply */

/* Upper bounds of the latency buckets, nanoseconds; +Inf is implicit. */
static const uint64_t BUCKETS_NS[] = {
    100000,    250000,    500000,     1000000,    2500000,    5000000,
    10000000,  25000000,  50000000,   100000000,  250000000,  500000000,
    1000000000, 2500000000, 5000000000, 10000000000,
};
#define N_BUCKETS (sizeof BUCKETS_NS / sizeof BUCKETS_NS[0])

typedef struct endpoint_stats {
    atomic_uint_fast64_t by_status[N_STATUS + 2];
    atomic_uint_fast64_t bucket[N_BUCKETS + 1];   /* not cumulative; last is +Inf */
    atomic_uint_fast64_t duration_ns;
} endpoint_stats;

static struct {
    endpoint_stats ep[GXD_EP_COUNT];
    atomic_uint_fast64_t bytes_in, bytes_out;
    atomic_uint_fast64_t solves_ok, solves_failed, loads, friction_iterations;
    atomic_long open_connections;
    atomic_uint_fast64_t connections, connections_shed, connections_cut;
    atomic_long batch_queue;
    atomic_uint_fast64_t batches_rejected;
    double start_time;
} M;

void gxd_metrics_init(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    M.start_time = (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static size_t status_index(int status)
{
    if (status <= 0)
        return ST_NONE;
    for (size_t i = 0; i < N_STATUS; i++)
        if (STATUSES[i] == status)
            return i;
    return ST_OTHER;
}

static void add(atomic_uint_fast64_t *c, uint64_t v)
{
    atomic_fetch_add_explicit(c, v, memory_order_relaxed);
}

void gxd_metrics_request(gxd_endpoint ep, int status, uint64_t duration_ns, uint64_t bytes_in,
                         uint64_t bytes_out)
{
    endpoint_stats *s = &M.ep[(unsigned)ep < GXD_EP_COUNT ? ep : GXD_EP_OTHER];
    add(&s->by_status[status_index(status)], 1);
    size_t b = 0;
    while (b < N_BUCKETS && duration_ns > BUCKETS_NS[b])
        b++;
    add(&s->bucket[b], 1);
    add(&s->duration_ns, duration_ns);
    add(&M.bytes_in, bytes_in);
    add(&M.bytes_out, bytes_out);
}

void gxd_metrics_solves(unsigned ok, unsigned failed, uint64_t loads, uint64_t iterations)
{
    add(&M.solves_ok, ok);
    add(&M.solves_failed, failed);
    add(&M.loads, loads);
    add(&M.friction_iterations, iterations);
}

long gxd_metrics_connection_opened(void)
{
    add(&M.connections, 1);
    return atomic_fetch_add_explicit(&M.open_connections, 1, memory_order_relaxed) + 1;
}

void gxd_metrics_connection_closed(void)
{
    atomic_fetch_sub_explicit(&M.open_connections, 1, memory_order_relaxed);
}

void gxd_metrics_connection_shed(void) { add(&M.connections_shed, 1); }

void gxd_metrics_connections_cut(unsigned n) { add(&M.connections_cut, n); }

long gxd_metrics_open_connections(void)
{
    return atomic_load_explicit(&M.open_connections, memory_order_relaxed);
}

void gxd_metrics_batch_queue(long depth)
{
    atomic_store_explicit(&M.batch_queue, depth, memory_order_relaxed);
}

void gxd_metrics_batch_rejected(void) { add(&M.batches_rejected, 1); }

/* ---------------------------------------------------------------- rendering */

static int appendf(gx_buf *out, const char *fmt, ...)
{
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof line)
        return -1;
    return gx_buf_append(out, line, (size_t)n);
}

static uint64_t get(atomic_uint_fast64_t *c)
{
    return atomic_load_explicit(c, memory_order_relaxed);
}

static int counter(gx_buf *out, const char *name, const char *help, uint64_t v)
{
    return appendf(out, "# HELP %s %s\n# TYPE %s counter\n%s %llu\n", name, help, name, name,
                   (unsigned long long)v);
}

static int gauge(gx_buf *out, const char *name, const char *help, double v)
{
    return appendf(out, "# HELP %s %s\n# TYPE %s gauge\n%s %.17g\n", name, help, name, name, v);
}

static int render_requests(gx_buf *out)
{
    int rc = appendf(out, "# HELP gaussrx_http_requests_total HTTP requests by endpoint and "
                          "status (status \"none\": ended without a reply).\n"
                          "# TYPE gaussrx_http_requests_total counter\n");
    for (unsigned e = 0; e < GXD_EP_COUNT; e++)
        for (size_t s = 0; s < N_STATUS + 2; s++) {
            uint64_t v = get(&M.ep[e].by_status[s]);
            if (!v)
                continue;
            char st[16];
            if (s < N_STATUS)
                snprintf(st, sizeof st, "%d", STATUSES[s]);
            else
                snprintf(st, sizeof st, "%s", s == ST_OTHER ? "other" : "none");
            rc |= appendf(out, "gaussrx_http_requests_total{endpoint=\"%s\",status=\"%s\"} %llu\n",
                          ENDPOINT_NAMES[e], st, (unsigned long long)v);
        }
    return rc;
}

static int render_histogram(gx_buf *out)
{
    const char *h = "gaussrx_http_request_duration_seconds";
    int rc = appendf(out, "# HELP %s From the end of the request's headers to the reply sent.\n"
                          "# TYPE %s histogram\n", h, h);
    for (unsigned e = 0; e < GXD_EP_COUNT; e++) {
        uint64_t cum = 0, n = 0;
        for (size_t b = 0; b <= N_BUCKETS; b++)
            n += get(&M.ep[e].bucket[b]);
        if (!n)
            continue;
        for (size_t b = 0; b <= N_BUCKETS; b++) {
            cum += get(&M.ep[e].bucket[b]);
            char le[24];
            if (b < N_BUCKETS)
                snprintf(le, sizeof le, "%g", (double)BUCKETS_NS[b] * 1e-9);
            else
                snprintf(le, sizeof le, "+Inf");
            rc |= appendf(out, "%s_bucket{endpoint=\"%s\",le=\"%s\"} %llu\n", h, ENDPOINT_NAMES[e],
                          le, (unsigned long long)cum);
        }
        rc |= appendf(out, "%s_sum{endpoint=\"%s\"} %.9f\n%s_count{endpoint=\"%s\"} %llu\n", h,
                      ENDPOINT_NAMES[e], (double)get(&M.ep[e].duration_ns) * 1e-9, h,
                      ENDPOINT_NAMES[e], (unsigned long long)cum);
    }
    return rc;
}

int gxd_metrics_render(gx_buf *out)
{
    int rc = appendf(out, "# HELP gaussrx_build_info Version of the daemon.\n"
                          "# TYPE gaussrx_build_info gauge\n"
                          "gaussrx_build_info{version=\"%s\"} 1\n", GX_VERSION);
    rc |= gauge(out, "process_start_time_seconds", "Start time, seconds since the epoch.",
                M.start_time);
    rc |= render_requests(out);
    rc |= render_histogram(out);
    rc |= counter(out, "gaussrx_http_request_body_bytes_total", "Request body bytes received.",
                  get(&M.bytes_in));
    rc |= counter(out, "gaussrx_http_response_body_bytes_total", "Response body bytes sent.",
                  get(&M.bytes_out));
    rc |= appendf(out, "# HELP gaussrx_solves_total Requests and batch cases handed to the "
                       "solver, by outcome.\n# TYPE gaussrx_solves_total counter\n"
                       "gaussrx_solves_total{outcome=\"ok\"} %llu\n"
                       "gaussrx_solves_total{outcome=\"error\"} %llu\n",
                  (unsigned long long)get(&M.solves_ok), (unsigned long long)get(&M.solves_failed));
    rc |= counter(out, "gaussrx_loads_total", "Loads in the systems handed to the solver.",
                  get(&M.loads));
    rc |= counter(out, "gaussrx_friction_iterations_total", "Friction iterations run.",
                  get(&M.friction_iterations));
    rc |= gauge(out, "gaussrx_open_connections", "Open HTTP connections.",
                (double)atomic_load_explicit(&M.open_connections, memory_order_relaxed));
    rc |= counter(out, "gaussrx_connections_total", "HTTP connections accepted.",
                  get(&M.connections));
    rc |= counter(out, "gaussrx_connections_shed_total",
                  "Connections answered 503 for being past --max-connections.",
                  get(&M.connections_shed));
    rc |= counter(out, "gaussrx_connections_cut_total",
                  "Connections closed for sending a request's headers or body too slowly.",
                  get(&M.connections_cut));
    rc |= gauge(out, "gaussrx_batch_queue_depth", "Batches waiting for a solver thread.",
                (double)atomic_load_explicit(&M.batch_queue, memory_order_relaxed));
    rc |= counter(out, "gaussrx_batches_rejected_total", "Batches refused with 503 (queue full).",
                  get(&M.batches_rejected));
    return rc ? -1 : 0;
}
