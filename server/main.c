/*
 * gaussrxd: configuration, start, signals, graceful stop.
 *
 * SIGTERM and SIGINT are blocked before any thread starts (every thread
 * inherits the mask) and taken synchronously here with sigwait, so no signal
 * handler ever runs. On the first one the daemon stops accepting, lets the
 * requests in flight finish for up to --shutdown-timeout seconds (a second
 * signal cuts that short), answers batches still queued with 503, stops and
 * exits 0.
 */
#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "batch.h"
#include "config.h"
#include "gaussrx.h"
#include "healthcheck.h"
#include "http.h"
#include "log.h"
#include "metrics.h"
#include "routes.h"

/* Many connections need many descriptors: take the hard limit. */
/* A batch's parse tree and buffers are tens of MiB, freed at its end. By
   default glibc gives blocks that large back to the kernel, and the next
   batch pays a page fault per 4 KiB to get them again: half the parse time of
   a 10,000-case batch (make bench). Keep them in the heap instead. */
static void keep_freed_memory(void)
{
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

static unsigned long raise_nofile(void)
{
    struct rlimit rl;
    if (getrlimit(RLIMIT_NOFILE, &rl) != 0)
        return 1024;
    rlim_t was = rl.rlim_cur;
    if (rl.rlim_cur != rl.rlim_max) {
        struct rlimit want = {.rlim_cur = rl.rlim_max, .rlim_max = rl.rlim_max};
        /* An unlimited hard limit is still capped by the kernel (nr_open). */
        if (want.rlim_cur == RLIM_INFINITY)
            want.rlim_cur = 1u << 20;
        if (setrlimit(RLIMIT_NOFILE, &want) == 0)
            rl.rlim_cur = want.rlim_cur;
    }
    gxd_line l;
    gxd_line_begin(&l, "info", "nofile");
    gxd_line_uint(&l, "soft_was", (uint64_t)was);
    gxd_line_uint(&l, "soft", (uint64_t)rl.rlim_cur);
    gxd_line_uint(&l, "hard", (uint64_t)rl.rlim_max);
    gxd_line_end(&l);
    return (unsigned long)rl.rlim_cur;
}

static void log_listening(const gxd_config *cfg, const gxd_http *h)
{
    gxd_line l;
    gxd_line_begin(&l, "info", "listening");
    gxd_line_str(&l, "address", cfg->listen);
    gxd_line_uint(&l, "port", gxd_http_port(h));
    gxd_line_uint(&l, "threads", cfg->threads);
    gxd_line_uint(&l, "solver_threads", cfg->solver_threads);
    gxd_line_uint(&l, "threads_per_solve", cfg->threads_per_solve);
    gxd_line_uint(&l, "max_connections", gxd_http_connection_cap(h));
    gxd_line_uint(&l, "max_body", cfg->max_body);
    gxd_line_uint(&l, "max_loads", cfg->max_loads);
    gxd_line_uint(&l, "timeout", cfg->timeout);
    gxd_line_str(&l, "version", GX_VERSION);
    gxd_line_end(&l);
    if (gxd_http_connection_cap(h) < cfg->max_connections)
        gxd_log_msg("warn", "max_connections",
                    "--max-connections lowered to fit the open-file limit (RLIMIT_NOFILE)");
}

static int next_signal(const sigset_t *set, long wait_ms)
{
    if (wait_ms < 0) {
        int sig;
        while (sigwait(set, &sig) != 0)
            ;
        return sig;
    }
    struct timespec ts = {.tv_sec = wait_ms / 1000, .tv_nsec = wait_ms % 1000 * 1000000L};
    int sig = sigtimedwait(set, NULL, &ts);
    return sig > 0 ? sig : 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* In-flight requests finish, up to the deadline or a second signal. Then the
   batches still queued are cut short (503) and their connections resumed, as
   MHD must not be stopped with a connection suspended, and the replies already
   queued get up to the inactivity timeout to go out (another signal: not). */
static void drain(const sigset_t *set, gxd_pool *pool, const gxd_config *cfg)
{
    double deadline = now_s() + cfg->shutdown_timeout;
    int hurry = 0;
    while (gxd_http_in_flight() > 0 && now_s() < deadline && !hurry)
        hurry = next_signal(set, 10) > 0;
    long left = gxd_http_in_flight();
    if (left == 0)
        return;
    char msg[96];
    snprintf(msg, sizeof msg, "%ld requests still in flight are cut short", left);
    gxd_log_msg("warn", "drain", msg);
    gxd_pool_cancel(pool);
    deadline = now_s() + cfg->timeout;
    /* parked batches were answered 503 by the cancel; should a connection
       never take its reply, stop anyway: docker stop must end */
    double hard = now_s() + (cfg->timeout ? cfg->timeout : 30) + 5;
    int stop = 0;
    while ((gxd_http_parked() > 0 ||
            (gxd_http_replying() > 0 && !stop && (cfg->timeout == 0 || now_s() < deadline))) &&
           now_s() < hard)
        stop |= next_signal(set, 10) > 0;
}

static int serve(const gxd_config *cfg, unsigned long fds, const sigset_t *set)
{
    char err[256];
    gxd_pool *pool = gxd_pool_new(cfg->solver_threads, cfg->batch_queue);
    gxd_routes_config rc = {.max_body = cfg->max_body, .max_loads = cfg->max_loads,
                            .threads_per_solve = cfg->threads_per_solve, .pool = pool,
                            .parse_threads = cfg->solver_threads};
    if (!pool || gxd_routes_init(&rc) != 0) {
        gxd_log_msg("error", "start", "cannot start the solver threads (out of memory?)");
        gxd_pool_free(pool);
        return 1;
    }
    gxd_http *h = gxd_http_start(cfg, fds, err, sizeof err);
    if (!h) {
        gxd_log_msg("error", "start", err);
        gxd_pool_free(pool);
        gxd_routes_free();
        return 1;
    }
    log_listening(cfg, h);
    int sig = next_signal(set, -1);
    gxd_line l;
    gxd_line_begin(&l, "info", "stopping");
    gxd_line_str(&l, "signal", sig == SIGINT ? "SIGINT" : "SIGTERM");
    gxd_line_int(&l, "in_flight", gxd_http_in_flight());
    gxd_line_end(&l);
    gxd_http_quiesce(h);
    drain(set, pool, cfg);
    gxd_http_stop(h);
    gxd_pool_free(pool);
    gxd_routes_free();
    gxd_log_msg("info", "stopped", NULL);
    return 0;
}

int main(int argc, char **argv)
{
    gxd_config cfg;
    char err[256];
    if (gxd_config_load(&cfg, argc, argv, err, sizeof err) != 0) {
        fprintf(stderr, "gaussrxd: %s\n", err);
        return 2;
    }
    if (cfg.help) {
        gxd_config_usage(stdout);
        return 0;
    }
    if (cfg.version) {
        printf("gaussrxd %s\n", GX_VERSION);
        return 0;
    }
    if (cfg.health_check_url)
        return gxd_health_check(cfg.health_check_url, cfg.timeout);

    gxd_log_init(cfg.log_format);
    gxd_metrics_init();
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    int e = pthread_sigmask(SIG_BLOCK, &set, NULL);
    if (e != 0) {
        gxd_log_msg("error", "start", strerror(e));
        return 1;
    }
    signal(SIGPIPE, SIG_IGN);      /* a client gone mid-reply is an error code, not a death */
    keep_freed_memory();
    unsigned long fds = raise_nofile();
    return serve(&cfg, fds, &set);
}
