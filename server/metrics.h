/*
 * Process-wide counters (C11 atomics, relaxed: each is a sum, no ordering
 * between them is promised) and their Prometheus text rendering.
 */
#ifndef GXD_METRICS_H
#define GXD_METRICS_H

#include <stddef.h>
#include <stdint.h>

#include "gaussrx.h"

typedef enum gxd_endpoint {
    GXD_EP_SOLVE,
    GXD_EP_BATCH,
    GXD_EP_SCHEMA_REQUEST,
    GXD_EP_SCHEMA_RESPONSE,
    GXD_EP_OPENAPI,
    GXD_EP_HEALTHZ,
    GXD_EP_METRICS,
    GXD_EP_WORKBENCH,          /* GET / and its assets */
    GXD_EP_OTHER,              /* unknown paths */
    GXD_EP_COUNT
} gxd_endpoint;

const char *gxd_endpoint_name(gxd_endpoint ep);

/* A request that got a reply (status > 0) or ended without one (status 0). */
void gxd_metrics_request(gxd_endpoint ep, int status, uint64_t duration_ns, uint64_t bytes_in,
                         uint64_t bytes_out);
/* Solves handed to the library: ok (HTTP 200) or not, loads and friction iterations. */
void gxd_metrics_solves(unsigned ok, unsigned failed, uint64_t loads, uint64_t iterations);
void gxd_metrics_init(void);      /* records the start time */
long gxd_metrics_connection_opened(void);   /* returns the open count, this one included */
void gxd_metrics_connection_closed(void);
void gxd_metrics_connection_shed(void);
void gxd_metrics_connections_cut(unsigned n);   /* past a request deadline */
long gxd_metrics_open_connections(void);
void gxd_metrics_batch_queue(long depth);
void gxd_metrics_batch_rejected(void);

/* Append the exposition text. 0 ok, -1 out of memory. */
int gxd_metrics_render(gx_buf *out);

#endif
