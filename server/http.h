/*
 * The libmicrohttpd transport: connections, bodies, suspension of a connection
 * while its batch is solved, replies, the per-request log line and metrics.
 * What to answer is decided in routes.c.
 */
#ifndef GXD_HTTP_H
#define GXD_HTTP_H

#include <stddef.h>

#include "config.h"

typedef struct gxd_http gxd_http;

/* Bind and start the worker threads. fd_limit: the process's RLIMIT_NOFILE,
   which caps the connections accepted. NULL with a message in err on failure. */
gxd_http *gxd_http_start(const gxd_config *cfg, unsigned long fd_limit, char *err, size_t errlen);
unsigned gxd_http_port(const gxd_http *h);
unsigned gxd_http_connection_cap(const gxd_http *h);

/* Stop accepting connections; replies from now on close their connection. */
void gxd_http_quiesce(gxd_http *h);
/* Requests begun and not yet completed. */
long gxd_http_in_flight(void);
/* Connections suspended while their batch is solved (resumed: no longer). */
long gxd_http_parked(void);
/* Replies queued and not yet fully sent. */
long gxd_http_replying(void);
/* Close every connection and free. No connection may be suspended. */
void gxd_http_stop(gxd_http *h);

#endif
