#include "http.h"

#include <microhttpd.h>
#include <netdb.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "deadline.h"
#include "log.h"
#include "metrics.h"
#include "routes.h"

/* Buffers larger than this are freed after the request instead of being kept
   for the connection's next one. */
#define KEEP_BUFFER (1u << 20)
/* A body past max_body is still read (and dropped) up to max_body more, and
   at least this much, so that even a small limit gets its 413 across. */
#define DRAIN_MIN (1u << 20)
/* fds kept for everything but client connections (listen socket, the
   wake-up fds of each thread, stderr, ...). */
#define FD_RESERVE 64

typedef struct conn {
    struct MHD_Connection *mhd;
    gxd_http *http;
    gxd_watch watch;               /* the deadline of the phase it is in */
    int shed;                      /* opened past --max-connections: 503 */
    gx_buf body, out;              /* reused by the connection's requests */
    /* the request in progress */
    uint64_t t0;
    gxd_reply rp;
    int ready;                     /* reply decided, to be queued on the next call */
    int queued;                    /* a reply was queued */
    int too_large;                 /* body past max_body: kept no more */
    uint64_t bytes_in, bytes_out;
    long long declared;            /* Content-Length, -1 if none */
    char method[16];
    char path[256];                /* for the log line; cut if longer */
} conn;

struct gxd_http {
    struct MHD_Daemon *daemon;
    MHD_socket listen_fd;          /* after quiesce: closed after stop */
    size_t max_body;
    unsigned header_timeout, body_timeout;
    gxd_deadlines *deadlines;
    unsigned soft_cap, hard_cap;
    unsigned port;
    struct MHD_Response *fixed[GXD_FIXED_COUNT];
};

static atomic_long g_in_flight;
static atomic_long g_parked;       /* connections suspended for a batch */
static atomic_long g_replying;     /* replies queued, not yet completed */
static atomic_int g_draining;

long gxd_http_in_flight(void) { return atomic_load(&g_in_flight); }

long gxd_http_parked(void) { return atomic_load(&g_parked); }

long gxd_http_replying(void) { return atomic_load(&g_replying); }

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* ---------------------------------------------------------------- responses */

static struct MHD_Response *add_headers(struct MHD_Response *r, const char *type, const char *allow,
                                        const char *retry_after, int close)
{
    if (!r)
        return NULL;
    int ok = MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, type) == MHD_YES;
    if (allow)
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_ALLOW, allow) == MHD_YES;
    if (retry_after)
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_RETRY_AFTER, retry_after) == MHD_YES;
    if (close)
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_CONNECTION, "close") == MHD_YES;
    if (!ok) {
        MHD_destroy_response(r);
        return NULL;
    }
    return r;
}

static struct MHD_Response *make_response(const char *body, size_t len, const char *type,
                                          const char *allow, const char *retry_after, int close)
{
    /* PERSISTENT: MHD sends from our memory, which outlives the response (the
       fixed bodies live until exit, a connection's buffer until the request
       completes). */
    struct MHD_Response *r =
        MHD_create_response_from_buffer(len, (void *)(uintptr_t)body, MHD_RESPMEM_PERSISTENT);
    return add_headers(r, type, allow, retry_after, close);
}

static void free_job(void *job) { gxd_job_free(job); }

/* A batch's results straight from the job's chunk buffers (no copy of tens
   of MiB into one): the response owns the job and frees it when MHD is done
   with it. NULL on failure, the job freed. */
static struct MHD_Response *make_pieces_response(gxd_job *job, const char *type, int close,
                                                 uint64_t *bytes)
{
    size_t cap = gxd_job_piece_count(job), total;
    gxd_piece *pieces = malloc(cap * sizeof *pieces);
    struct MHD_IoVec *iov = malloc(cap * sizeof *iov);
    struct MHD_Response *r = NULL;
    if (pieces && iov) {
        size_t n = gxd_job_pieces(job, pieces, &total);
        for (size_t k = 0; k < n; k++)
            iov[k] = (struct MHD_IoVec){pieces[k].data, pieces[k].len};
        r = MHD_create_response_from_iovec(iov, (unsigned)n, free_job, job);   /* iov is copied */
        *bytes = total;
    }
    free(pieces);
    free(iov);
    if (!r) {
        gxd_job_free(job);
        return NULL;
    }
    return add_headers(r, type, NULL, NULL, close);   /* a failure here frees the job too */
}

/* The fixed replies are made once and queued on any number of connections. */
static int make_fixed(gxd_http *h)
{
    for (int id = GXD_FIXED_NONE + 1; id < GXD_FIXED_COUNT; id++) {
        const gxd_fixed_reply *f = gxd_fixed_get((gxd_fixed)id);
        h->fixed[id] = make_response(f->body, f->len, f->content_type, f->allow, f->retry_after,
                                     f->close);
        if (!h->fixed[id])
            return -1;
    }
    return 0;
}

/* A fixed reply is queued as the shared response, unless the daemon drains:
   then every reply carries "Connection: close" so clients move elsewhere. */
static enum MHD_Result send_reply(conn *c)
{
    const gxd_fixed_reply *f = gxd_fixed_get(c->rp.fixed);
    int draining = atomic_load_explicit(&g_draining, memory_order_relaxed);
    struct MHD_Response *r;
    int own = 1, pieces = c->rp.pieces != NULL;
    uint64_t pieces_bytes = 0;
    if (f && !draining) {
        r = c->http->fixed[c->rp.fixed];
        own = 0;
    } else if (f) {
        r = make_response(f->body, f->len, f->content_type, f->allow, f->retry_after, 1);
    } else if (c->rp.pieces) {
        gxd_job *job = c->rp.pieces;
        c->rp.pieces = NULL;                 /* the response owns it now */
        r = make_pieces_response(job, c->rp.content_type, draining, &pieces_bytes);
    } else {
        r = make_response(c->out.data, c->out.len, c->rp.content_type, NULL, NULL, draining);
    }
    if (!r)
        return MHD_NO;
    enum MHD_Result ret = MHD_queue_response(c->mhd, (unsigned)c->rp.status, r);
    if (own)
        MHD_destroy_response(r);
    if (ret == MHD_YES)
        atomic_fetch_add(&g_replying, 1);
    c->queued = ret == MHD_YES;
    c->bytes_out = strcmp(c->method, "HEAD") == 0 ? 0 : f ? f->len : pieces ? pieces_bytes : c->out.len;
    return ret;
}

/* ---------------------------------------------------------------- requests */

static void copy_cut(char *dst, size_t cap, const char *src)
{
    size_t n = strnlen(src ? src : "", cap - 1);
    memcpy(dst, src ? src : "", n);
    dst[n] = '\0';
}

static long long declared_length(struct MHD_Connection *mc)
{
    const char *v = MHD_lookup_connection_value(mc, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
    if (!v)
        return -1;
    char *end;
    long long n = strtoll(v, &end, 10);
    return end == v || n < 0 ? -1 : n;   /* MHD itself refuses a malformed length */
}

static int has_body(struct MHD_Connection *mc, long long length)
{
    return length > 0 ||
           MHD_lookup_connection_value(mc, MHD_HEADER_KIND, MHD_HTTP_HEADER_TRANSFER_ENCODING);
}

/* First call for a request: headers are in, no body read yet. MHD closes the
   connection after any reply queued in this call, so one goes out now only to
   refuse a body unread; otherwise it waits for the next call. */
static enum MHD_Result begin(struct MHD_Connection *mc, const char *url, const char *method,
                             void **req_cls)
{
    const union MHD_ConnectionInfo *ci = MHD_get_connection_info(mc, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    conn *c = ci ? ci->socket_context : NULL;
    if (!c)
        return MHD_NO;
    c->t0 = now_ns();
    c->ready = c->queued = c->too_large = 0;
    c->bytes_in = c->bytes_out = 0;
    c->body.len = c->out.len = 0;
    c->rp = (gxd_reply){.out = &c->out, .endpoint = GXD_EP_OTHER};
    copy_cut(c->method, sizeof c->method, method);
    copy_cut(c->path, sizeof c->path, url);
    *req_cls = c;
    atomic_fetch_add(&g_in_flight, 1);
    gxd_request rq = {
        .method = method,
        .path = url,
        .content_type = MHD_lookup_connection_value(mc, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_TYPE),
        .content_length = declared_length(mc),
    };
    c->declared = rq.content_length;
    if (c->shed) {
        c->rp.fixed = GXD_FIXED_BUSY_CONNECTIONS;
        c->rp.status = gxd_fixed_get(c->rp.fixed)->status;
        c->ready = 1;
    } else {
        c->ready = gxd_route_head(&rq, &c->rp) == GXD_REPLY;
    }
    int body = has_body(mc, rq.content_length);
    gxd_watch_set(&c->watch, body && !c->ready ? c->http->body_timeout : 0);
    return c->ready && body ? send_reply(c) : MHD_YES;
}

/* A declared length past max_body was refused before reading. A chunked body
   that grows past it is read on and dropped, so that the 413 can be sent when
   it ends (MHD cannot reply in the middle of one); a client that goes on for
   long after the limit is cut off. */
#define BODY_RESERVE_MAX (8ll << 20)

static enum MHD_Result take_body(conn *c, const char *data, size_t n)
{
    uint64_t max = c->http->max_body;
    c->bytes_in += n;
    if (!c->too_large && c->body.len + n > max)
        c->too_large = 1;
    if (c->too_large)
        return c->bytes_in > 2 * max + DRAIN_MIN ? MHD_NO : MHD_YES;
    /* the declared length at once (no doubling copies), up to a bound: a client
       that declares much and sends little must not hold address space for it */
    size_t want = n + 1;
    if (c->body.len == 0 && c->declared > 0 && (uint64_t)c->declared <= max && (size_t)c->declared >= n)
        want = (size_t)(c->declared < BODY_RESERVE_MAX ? c->declared : BODY_RESERVE_MAX) + 1;
    if (gx_buf_reserve(&c->body, want) != 0)
        return MHD_NO;
    memcpy(c->body.data + c->body.len, data, n);
    c->body.len += n;
    c->body.data[c->body.len] = '\0';     /* the library gets a terminated string too */
    return MHD_YES;
}

static void park(void *arg)
{
    conn *c = arg;
    atomic_fetch_add(&g_parked, 1);
    MHD_suspend_connection(c->mhd);
}

static void wake(void *arg)
{
    conn *c = arg;
    MHD_resume_connection(c->mhd);
}

/* The body is complete. A batch suspends the connection until its job is done;
   the handler is then called once more and sends the results. */
static enum MHD_Result body_done(conn *c, const char *url, const char *method)
{
    gxd_watch_set(&c->watch, 0);          /* solving is our time, not the client's */
    gxd_request rq = {
        .method = method,
        .path = url,
        .content_length = -1,
        .body = c->body.data ? c->body.data : "",
        .body_len = c->body.len,
        .body_too_large = c->too_large,
    };
    if (gxd_route_body(&rq, &c->rp) == GXD_PENDING) {
        if (gxd_job_park(c->rp.job, park, wake, c) == 0)
            return MHD_YES;
        gxd_route_finish_in_place(&c->rp);
    }
    return send_reply(c);
}

static enum MHD_Result on_access(void *cls, struct MHD_Connection *mc, const char *url,
                                 const char *method, const char *version, const char *upload,
                                 size_t *upload_size, void **req_cls)
{
    (void)cls;
    (void)version;
    conn *c = *req_cls;
    if (!c)
        return begin(mc, url, method, req_cls);
    if (*upload_size) {
        size_t n = *upload_size;
        *upload_size = 0;
        return take_body(c, upload, n);
    }
    if (c->queued)
        return MHD_YES;
    if (c->ready)
        return send_reply(c);
    if (c->rp.job) {                      /* resumed: the batch is done */
        gxd_route_finish_in_place(&c->rp);
        enum MHD_Result ret = send_reply(c);
        /* Only now: a drain waiting for parked == 0, then replying == 0, must
           not slip between the two. */
        atomic_fetch_sub(&g_parked, 1);
        return ret;
    }
    return body_done(c, url, method);
}

static void log_request(const conn *c, uint64_t duration, enum MHD_RequestTerminationCode toe)
{
    static const char *const TOE[] = {"ok", "error", "timeout", "shutdown", "read_error",
                                      "client_abort"};
    gxd_line l;
    gxd_line_begin(&l, "info", NULL);
    gxd_line_str(&l, "method", c->method);
    gxd_line_str(&l, "path", c->path);
    gxd_line_int(&l, "status", c->queued ? c->rp.status : 0);
    gxd_line_ms(&l, "duration_ms", duration);
    gxd_line_uint(&l, "bytes_in", c->bytes_in);
    gxd_line_uint(&l, "bytes_out", c->bytes_out);
    gxd_line_uint(&l, "loads", c->rp.loads);
    gxd_line_int(&l, "friction_iterations", c->rp.friction_iterations);
    if (c->rp.endpoint == GXD_EP_BATCH && c->rp.solve_ns) {   /* where a batch's time went */
        gxd_line_ms(&l, "parse_ms", c->rp.parse_ns);
        gxd_line_ms(&l, "solve_ms", c->rp.solve_ns);
        gxd_line_ms(&l, "write_ms", c->rp.write_ns);
    }
    if (toe != MHD_REQUEST_TERMINATED_COMPLETED_OK)
        gxd_line_str(&l, "ended", (unsigned)toe < 6 ? TOE[toe] : "other");
    gxd_line_end(&l);
}

static void trim(gx_buf *b)
{
    if (b->cap > KEEP_BUFFER)
        gx_buf_free(b);
    b->len = 0;
}

static void on_completed(void *cls, struct MHD_Connection *mc, void **req_cls,
                         enum MHD_RequestTerminationCode toe)
{
    (void)cls;
    (void)mc;
    conn *c = *req_cls;
    if (!c)
        return;
    *req_cls = NULL;
    gxd_route_abandon(&c->rp);            /* no-op unless a batch lost its client */
    gxd_job_free(c->rp.pieces);           /* NULL unless a reply was never queued */
    c->rp.pieces = NULL;
    uint64_t duration = now_ns() - c->t0;
    gxd_metrics_request(c->rp.endpoint, c->queued ? c->rp.status : 0, duration, c->bytes_in,
                        c->bytes_out);
    if (gxd_log_requests())
        log_request(c, duration, toe);
    trim(&c->body);
    trim(&c->out);
    if (c->queued)
        atomic_fetch_sub(&g_replying, 1);
    gxd_watch_set(&c->watch, c->http->header_timeout);   /* the next request's headers */
    atomic_fetch_sub(&g_in_flight, 1);
}

static void on_connection(void *cls, struct MHD_Connection *mc, void **socket_context,
                          enum MHD_ConnectionNotificationCode toe)
{
    gxd_http *h = cls;
    if (toe == MHD_CONNECTION_NOTIFY_STARTED) {
        long open = gxd_metrics_connection_opened();
        conn *c = calloc(1, sizeof *c);
        const union MHD_ConnectionInfo *ci = MHD_get_connection_info(mc, MHD_CONNECTION_INFO_CONNECTION_FD);
        if (c && ci) {
            c->mhd = mc;
            c->http = h;
            c->shed = open > (long)h->soft_cap;
            if (c->shed)
                gxd_metrics_connection_shed();
            gxd_watch_set(&c->watch, h->header_timeout);
            gxd_watch_add(h->deadlines, &c->watch, ci->connect_fd);
        } else {
            free(c);
            c = NULL;
        }
        *socket_context = c;              /* NULL: its requests are refused (MHD_NO) */
        return;
    }
    conn *c = *socket_context;
    if (c) {
        gxd_watch_remove(h->deadlines, &c->watch);
        gx_buf_free(&c->body);
        gx_buf_free(&c->out);
        free(c);
    }
    *socket_context = NULL;
    gxd_metrics_connection_closed();
}

static void on_mhd_log(void *cls, const char *fmt, va_list ap)
{
    (void)cls;
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    msg[strcspn(msg, "\r\n")] = '\0';
    gxd_log_msg("warn", "mhd", msg);
}

/* ---------------------------------------------------------------- daemon */

static int resolve(const char *host, unsigned port, struct sockaddr_storage *ss, char *err,
                   size_t errlen)
{
    struct addrinfo hints = {.ai_family = AF_UNSPEC, .ai_socktype = SOCK_STREAM,
                             .ai_flags = AI_PASSIVE};
    struct addrinfo *res = NULL;
    char service[8];
    snprintf(service, sizeof service, "%u", port);
    int rc = getaddrinfo(host, service, &hints, &res);
    if (rc != 0 || !res) {
        snprintf(err, errlen, "cannot resolve --listen %s: %s", host, gai_strerror(rc));
        return -1;
    }
    memcpy(ss, res->ai_addr, res->ai_addrlen);
    freeaddrinfo(res);
    return 0;
}

/* The soft cap is --max-connections; MHD's own (hard) cap is a little higher so
   the connections past the soft one can still be told 503; both stay within
   the file descriptors the process may open. */
static void set_caps(gxd_http *h, const gxd_config *cfg, unsigned long fd_limit)
{
    unsigned long reserve = FD_RESERVE + 4ul * cfg->threads;
    unsigned long budget = fd_limit > reserve + 32 ? fd_limit - reserve : 32;
    unsigned long soft = cfg->max_connections;
    if (soft > budget / 9 * 8)
        soft = budget / 9 * 8;
    unsigned long hard = soft + (soft / 8 > 16 ? soft / 8 : 16);
    h->soft_cap = (unsigned)soft;
    h->hard_cap = (unsigned)(hard < budget ? hard : budget);
}

gxd_http *gxd_http_start(const gxd_config *cfg, unsigned long fd_limit, char *err, size_t errlen)
{
    gxd_http *h = calloc(1, sizeof *h);
    if (!h) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    h->listen_fd = MHD_INVALID_SOCKET;
    h->header_timeout = cfg->timeout;
    h->body_timeout = cfg->request_timeout;
    h->deadlines = gxd_deadlines_start();
    struct sockaddr_storage ss;
    if (!h->deadlines) {
        snprintf(err, errlen, "cannot start the deadline thread");
        goto fail;
    }
    if (resolve(cfg->listen, cfg->port, &ss, err, errlen) != 0)
        goto fail;
    h->max_body = cfg->max_body;
    set_caps(h, cfg, fd_limit);
    if (make_fixed(h) != 0) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    /* poll(2), not epoll: with epoll and internal threads, MHD_quiesce_daemon
       and a worker both take the listen socket out of the worker's epoll set,
       unlocked, and the loser panics ("Failed to remove listen FD from epoll
       set", daemon.c:5531 of 0.9.75; an open MHD defect). It aborted a SIGTERM
       once in CI, with 2,000 idle connections (tests/hostile t_slow). poll's
       quiesce only signals the workers. Measured (bench/http.sh): 42.5k req/s
       on /v1/solve against 71.8k on /healthz, as with epoll (38.7k-42.8k
       against 67.6k-82.3k); 2,000 idle connections: others served within
       4 ms (epoll: 1 ms). */
    unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_POLL | MHD_ALLOW_SUSPEND_RESUME |
                     MHD_USE_ERROR_LOG | (ss.ss_family == AF_INET6 ? MHD_USE_IPv6 : 0);
    /* No MHD_OPTION_LISTENING_ADDRESS_REUSE: left out, MHD sets SO_REUSEADDR
       (a restart binds at once despite TIME_WAIT); given as 1 it would add
       SO_REUSEPORT, and a second daemon on the port would silently share it. */
    h->daemon = MHD_start_daemon(
        flags, (uint16_t)cfg->port, NULL, NULL, on_access, h,
        MHD_OPTION_EXTERNAL_LOGGER, on_mhd_log, (void *)NULL,
        MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&ss,
        MHD_OPTION_THREAD_POOL_SIZE, (unsigned int)cfg->threads,
        MHD_OPTION_CONNECTION_LIMIT, (unsigned int)h->hard_cap,
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned int)cfg->timeout,
        MHD_OPTION_NOTIFY_COMPLETED, on_completed, (void *)h,
        MHD_OPTION_NOTIFY_CONNECTION, on_connection, (void *)h,
        MHD_OPTION_END);
    if (!h->daemon) {
        snprintf(err, errlen, "cannot listen on %s port %u (in use, or not permitted?)",
                 cfg->listen, cfg->port);
        goto fail;
    }
    const union MHD_DaemonInfo *di = MHD_get_daemon_info(h->daemon, MHD_DAEMON_INFO_BIND_PORT);
    h->port = di ? di->port : cfg->port;
    return h;
fail:
    gxd_http_stop(h);
    return NULL;
}

unsigned gxd_http_port(const gxd_http *h) { return h->port; }

unsigned gxd_http_connection_cap(const gxd_http *h) { return h->soft_cap; }

/* MHD_quiesce_daemon only stops accepting: the kernel would still complete
   handshakes into the backlog, and reset those clients at exit. shutdown(2)
   takes the socket out of LISTEN (new clients are refused at once) while its
   descriptor stays open until MHD_stop_daemon, as MHD requires. */
void gxd_http_quiesce(gxd_http *h)
{
    atomic_store(&g_draining, 1);
    if (h->daemon && h->listen_fd == MHD_INVALID_SOCKET) {
        h->listen_fd = MHD_quiesce_daemon(h->daemon);
        if (h->listen_fd != MHD_INVALID_SOCKET)
            shutdown(h->listen_fd, SHUT_RDWR);
    }
}

void gxd_http_stop(gxd_http *h)
{
    if (!h)
        return;
    if (h->daemon)
        MHD_stop_daemon(h->daemon);
    /* After MHD_stop_daemon: until then a worker may still poll it. */
    if (h->listen_fd != MHD_INVALID_SOCKET)
        close(h->listen_fd);
    gxd_deadlines_stop(h->deadlines);     /* every connection has left its watch */
    for (int id = 0; id < GXD_FIXED_COUNT; id++)
        if (h->fixed[id])
            MHD_destroy_response(h->fixed[id]);
    free(h);
}
