/*
 * gaussrxd configuration: defaults, then GAUSSRX_* environment variables, then
 * command-line flags (a flag overrides the environment).
 */
#ifndef GXD_CONFIG_H
#define GXD_CONFIG_H

#include <stddef.h>
#include <stdio.h>

typedef enum gxd_log_format { GXD_LOG_JSON, GXD_LOG_TEXT, GXD_LOG_NONE } gxd_log_format;

typedef struct gxd_config {
    char listen[256];              /* address to bind (numeric or a host name) */
    unsigned port;                 /* 0: the kernel picks a free port */
    unsigned threads;              /* HTTP worker threads (MHD thread pool) */
    unsigned solver_threads;       /* batch solver threads */
    unsigned threads_per_solve;    /* most threads one solve's options.threads may have */
    unsigned batch_queue;          /* batches waiting for a solver thread before 503 */
    size_t max_body;               /* bytes */
    size_t max_loads;              /* per request / per batch case */
    unsigned timeout;              /* seconds idle, or sending a request's headers, before a
                                      connection is dropped */
    unsigned request_timeout;      /* seconds to send a request's body */
    unsigned shutdown_timeout;     /* seconds to let in-flight requests finish */
    unsigned max_connections;      /* more: the extra connections get 503 */
    gxd_log_format log_format;
    const char *health_check_url;  /* --health-check: client mode */
    int help, version;
} gxd_config;

/* Fill cfg from defaults, the environment and argv. Returns 0, or -1 with a
   message in err (a usage error: exit status 2). */
int gxd_config_load(gxd_config *cfg, int argc, char **argv, char *err, size_t errlen);

void gxd_config_usage(FILE *out);

const char *gxd_log_format_name(gxd_log_format f);

#endif
