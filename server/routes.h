/*
 * Routing and replies, independent of the HTTP library: a request is plain data
 * (method, path, two headers, body) and the reply is a status plus either one of
 * the fixed replies built at start or a body appended to a caller's buffer. The
 * transport (http.c) maps this onto libmicrohttpd; a test or fuzz harness can
 * call gxd_route_sync() directly.
 *
 * A request goes through up to three steps, so that the transport can answer
 * before reading a body it would refuse:
 *   gxd_route_head()  method, path, Content-Type and Content-Length only;
 *   gxd_route_body()  once the body is in (GXD_NEED_BODY);
 *   gxd_route_finish() once a batch job is done (GXD_PENDING).
 */
#ifndef GXD_ROUTES_H
#define GXD_ROUTES_H

#include <stddef.h>

#include "batch.h"
#include "gaussrx.h"
#include "metrics.h"

typedef enum gxd_fixed {
    GXD_FIXED_NONE,
    GXD_FIXED_HEALTHZ,
    GXD_FIXED_SCHEMA_REQUEST,
    GXD_FIXED_SCHEMA_RESPONSE,
    GXD_FIXED_OPENAPI,
    GXD_FIXED_WWW_INDEX,          /* the workbench: GET / */
    GXD_FIXED_WWW_APP,
    GXD_FIXED_WWW_STYLE,
    GXD_FIXED_EXAMPLE_SOYUZ,      /* the examples it preloads */
    GXD_FIXED_EXAMPLE_ENERGIYA,
    GXD_FIXED_EXAMPLE_RAIL_STORE,
    GXD_FIXED_EXAMPLE_SOYUZ_SEPARATION,
    GXD_FIXED_EXAMPLE_RAIL_RELEASE,
    GXD_FIXED_NOT_FOUND,
    GXD_FIXED_GET_ONLY,           /* 405, Allow: GET, HEAD */
    GXD_FIXED_POST_ONLY,          /* 405, Allow: POST */
    GXD_FIXED_MEDIA_TYPE,         /* 415 */
    GXD_FIXED_TOO_LARGE,          /* 413 */
    GXD_FIXED_BUSY_CONNECTIONS,   /* 503: past --max-connections */
    GXD_FIXED_BUSY_BATCH,         /* 503: batch queue full */
    GXD_FIXED_SHUTTING_DOWN,      /* 503: batch cut short by shutdown */
    GXD_FIXED_INTERNAL,           /* 500: out of memory */
    GXD_FIXED_COUNT
} gxd_fixed;

typedef struct gxd_fixed_reply {
    int status;
    const char *content_type;
    const char *allow;            /* Allow header (405) or NULL */
    const char *retry_after;      /* Retry-After header (503) or NULL */
    int close;                    /* close the connection after it */
    const char *body;
    size_t len;
} gxd_fixed_reply;

typedef struct gxd_request {
    const char *method;
    const char *path;             /* without the query string */
    const char *content_type;     /* NULL when absent */
    long long content_length;     /* declared; -1 when absent (chunked) */
    const char *body;             /* gxd_route_body(): the whole body */
    size_t body_len;
    int body_too_large;           /* the transport stopped keeping it past max_body */
} gxd_request;

typedef struct gxd_reply {
    gxd_endpoint endpoint;
    int status;
    gxd_fixed fixed;              /* not NONE: the reply is gxd_fixed_get(fixed) */
    const char *content_type;     /* of a body in out */
    gx_buf *out;                  /* caller's buffer, body appended (fixed == NONE) */
    size_t loads;                 /* for the log line */
    long friction_iterations;
    gxd_job *job;                 /* GXD_PENDING: the batch being solved */
    gxd_job *pieces;              /* not NULL: the body is this done job's results, to be
                                     sent in place (gxd_job_pieces); the transport frees it */
    uint64_t parse_ns, solve_ns, write_ns;   /* a batch's phases, for the log line */
} gxd_reply;

typedef enum gxd_step { GXD_REPLY, GXD_NEED_BODY, GXD_PENDING } gxd_step;

typedef struct gxd_routes_config {
    size_t max_body, max_loads;
    unsigned threads_per_solve;   /* gx_limits.max_threads */
    gxd_pool *pool;               /* solves batch cases */
    unsigned parse_threads;       /* a large batch is parsed on this many threads (0: 1) */
} gxd_routes_config;

/* Build the fixed replies. 0 ok, -1 out of memory. */
int gxd_routes_init(const gxd_routes_config *cfg);
/* Free them and the calling thread's solver scratch. */
void gxd_routes_free(void);
const gxd_fixed_reply *gxd_fixed_get(gxd_fixed id);

/* rp->out must point at a buffer; the other fields are set here. */
gxd_step gxd_route_head(const gxd_request *rq, gxd_reply *rp);
gxd_step gxd_route_body(const gxd_request *rq, gxd_reply *rp);
/* The job of a GXD_PENDING reply is done: write its results, free it. */
void gxd_route_finish(gxd_reply *rp);
/* The same, but a successful job is handed over in rp->pieces instead of being
   copied into rp->out (errors still go to fixed replies). */
void gxd_route_finish_in_place(gxd_reply *rp);
/* A pending reply dropped unanswered (connection gone): free its job. */
void gxd_route_abandon(gxd_reply *rp);

/* All steps, waiting for a batch: GXD_REPLY always. For harnesses. */
gxd_step gxd_route_sync(const gxd_request *rq, gxd_reply *rp);

#endif
