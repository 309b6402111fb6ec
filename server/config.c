/*
 * Options are one table: flag, environment variable, kind, bounds, help. Loading
 * walks it twice (environment, then argv) so the precedence is in one place.
 */
#define _GNU_SOURCE   /* sched_getaffinity, CPU_COUNT */
#include "config.h"

#include <ctype.h>
#include <sched.h>
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

typedef enum opt_kind { OPT_STR, OPT_UINT, OPT_SIZE, OPT_LOGFMT, OPT_URL, OPT_FLAG } opt_kind;

typedef struct opt {
    const char *flag;
    const char *env;           /* NULL: flag only */
    opt_kind kind;
    size_t offset;             /* into gxd_config */
    unsigned long long min, max;
    const char *arg;           /* metavariable in --help */
    const char *help;
} opt;

#define OFF(field) offsetof(gxd_config, field)
#define KIB 1024ull
#define MIB (1024ull * 1024ull)

static const opt OPTS[] = {
    {"--listen", "GAUSSRX_LISTEN", OPT_STR, OFF(listen), 0, 0, "ADDR",
     "address to bind: IPv4, IPv6 or a host name"},
    {"--port", "GAUSSRX_PORT", OPT_UINT, OFF(port), 0, 65535, "N",
     "TCP port; 0 picks a free one (logged at start)"},
    {"--threads", "GAUSSRX_THREADS", OPT_UINT, OFF(threads), 1, 1024, "N",
     "HTTP worker threads"},
    {"--solver-threads", "GAUSSRX_SOLVER_THREADS", OPT_UINT, OFF(solver_threads), 1, 1024, "N",
     "threads solving the cases of batches"},
    {"--threads-per-solve", "GAUSSRX_THREADS_PER_SOLVE", OPT_UINT, OFF(threads_per_solve), 1, 64, "N",
     "most threads one solve may share its sweeps with, when its options.threads asks (256 loads and up)"},
    {"--batch-queue", "GAUSSRX_BATCH_QUEUE", OPT_UINT, OFF(batch_queue), 1, 1000000, "N",
     "batches waiting for a solver thread; more are refused with 503"},
    {"--max-body", "GAUSSRX_MAX_BODY", OPT_SIZE, OFF(max_body), 1, 1ull << 40, "BYTES",
     "largest request body (suffix k, m, g: KiB, MiB, GiB); more is 413"},
    {"--max-loads", "GAUSSRX_MAX_LOADS", OPT_SIZE, OFF(max_loads), 0, 1ull << 40, "N",
     "most loads per request or batch case, 0 no limit; more is 413"},
    {"--timeout", "GAUSSRX_TIMEOUT", OPT_UINT, OFF(timeout), 0, 86400, "SECONDS",
     "drop a connection idle this long, or this long sending a request's headers; 0 never"},
    {"--request-timeout", "GAUSSRX_REQUEST_TIMEOUT", OPT_UINT, OFF(request_timeout), 0, 86400,
     "SECONDS", "drop a connection this long sending a request's body; 0 never"},
    {"--shutdown-timeout", "GAUSSRX_SHUTDOWN_TIMEOUT", OPT_UINT, OFF(shutdown_timeout), 0, 86400,
     "SECONDS", "on SIGTERM/SIGINT, wait this long for in-flight requests"},
    {"--max-connections", "GAUSSRX_MAX_CONNECTIONS", OPT_UINT, OFF(max_connections), 1, 1000000,
     "N", "open connections served; the ones past it get 503"},
    {"--log-format", "GAUSSRX_LOG_FORMAT", OPT_LOGFMT, OFF(log_format), 0, 0, "FMT",
     "json, text or none (none: no per-request lines; start/stop still logged as text)"},
    {"--health-check", NULL, OPT_URL, OFF(health_check_url), 0, 0, "URL",
     "GET URL (http://host:port/path), exit 0 on 200, else 1; then exit"},
    {"--help", NULL, OPT_FLAG, OFF(help), 0, 0, NULL, "print this and exit"},
    {"--version", NULL, OPT_FLAG, OFF(version), 0, 0, NULL, "print the version and exit"},
};
#define N_OPTS (sizeof OPTS / sizeof OPTS[0])

static const char *const LOG_FORMATS[] = {"json", "text", "none"};

const char *gxd_log_format_name(gxd_log_format f)
{
    return (unsigned)f < 3 ? LOG_FORMATS[f] : "?";
}

/* The CPUs this process may run on: in a container limited by cpuset (or
   taskset), fewer than the machine has online. */
static unsigned online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0 && CPU_COUNT(&set) < n)
        n = CPU_COUNT(&set);
    return n < 1 ? 1u : n > 1024 ? 1024u : (unsigned)n;
}

static void set_defaults(gxd_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    strcpy(cfg->listen, "127.0.0.1");
    cfg->port = 8080;
    cfg->threads = online_cpus();
    cfg->solver_threads = 0;          /* resolved to threads after loading */
    cfg->threads_per_solve = 1;       /* the worker threads already use every CPU */
    cfg->batch_queue = 64;
    cfg->max_body = 64 * MIB;
    cfg->max_loads = 100000;
    cfg->timeout = 30;
    cfg->request_timeout = 120;
    cfg->shutdown_timeout = 30;
    cfg->max_connections = 1024;
    cfg->log_format = GXD_LOG_JSON;
}

/* Digits with an optional binary suffix: 65536, 64k, 64M, 64MiB. */
static int parse_size(const char *s, unsigned long long *out)
{
    if (!isdigit((unsigned char)*s))
        return -1;
    errno = 0;
    char *end;
    unsigned long long v = strtoull(s, &end, 10);
    if (errno)
        return -1;
    unsigned long long mul = 1;
    switch (tolower((unsigned char)*end)) {
    case 'k': mul = KIB; end++; break;
    case 'm': mul = MIB; end++; break;
    case 'g': mul = 1024 * MIB; end++; break;
    default: break;
    }
    if (mul > 1 && (strcasecmp(end, "ib") == 0 || strcasecmp(end, "b") == 0))
        end += strlen(end);
    if (*end || v > UINT64_MAX / mul)
        return -1;
    *out = v * mul;
    return 0;
}

static int set_value(gxd_config *cfg, const opt *o, const char *val, char *err, size_t errlen)
{
    char *field = (char *)cfg + o->offset;
    unsigned long long v = 0;
    switch (o->kind) {
    case OPT_STR:
        if (!*val || strlen(val) >= sizeof cfg->listen)
            goto bad;
        strcpy(field, val);
        return 0;
    case OPT_URL:
        *(const char **)(void *)field = val;
        return 0;
    case OPT_LOGFMT:
        for (unsigned i = 0; i < 3; i++)
            if (strcmp(val, LOG_FORMATS[i]) == 0) {
                *(gxd_log_format *)(void *)field = (gxd_log_format)i;
                return 0;
            }
        goto bad;
    case OPT_UINT:
    case OPT_SIZE:
        if (parse_size(val, &v) != 0 || v < o->min || v > o->max)
            goto bad;
        if (o->kind == OPT_UINT)
            *(unsigned *)(void *)field = (unsigned)v;
        else
            *(size_t *)(void *)field = (size_t)v;
        return 0;
    case OPT_FLAG:
        *(int *)(void *)field = 1;
        return 0;
    }
bad:
    snprintf(err, errlen, "invalid value '%s' for %s%s%s", val, o->flag,
             o->kind == OPT_UINT || o->kind == OPT_SIZE ? " (out of range or not a number)" : "",
             o->kind == OPT_LOGFMT ? " (json, text or none)" : "");
    return -1;
}

static const opt *find_flag(const char *arg, size_t len)
{
    for (size_t i = 0; i < N_OPTS; i++)
        if (strlen(OPTS[i].flag) == len && strncmp(OPTS[i].flag, arg, len) == 0)
            return &OPTS[i];
    return NULL;
}

static int load_env(gxd_config *cfg, char *err, size_t errlen)
{
    for (size_t i = 0; i < N_OPTS; i++) {
        const char *v = OPTS[i].env ? getenv(OPTS[i].env) : NULL;
        if (v && *v && set_value(cfg, &OPTS[i], v, err, errlen) != 0) {
            size_t n = strlen(err);
            snprintf(err + n, errlen - n, " (from %s)", OPTS[i].env);
            return -1;
        }
    }
    return 0;
}

/* --flag VALUE and --flag=VALUE both work. */
static int load_args(gxd_config *cfg, int argc, char **argv, char *err, size_t errlen)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *eq = strchr(a, '=');
        const opt *o = find_flag(a, eq ? (size_t)(eq - a) : strlen(a));
        if (!o) {
            snprintf(err, errlen, "unknown argument '%s' (see --help)", a);
            return -1;
        }
        const char *val = eq ? eq + 1 : NULL;
        if (o->kind == OPT_FLAG) {
            if (val) {
                snprintf(err, errlen, "%s takes no value", o->flag);
                return -1;
            }
        } else if (!val) {
            if (i + 1 >= argc) {
                snprintf(err, errlen, "%s needs a value", o->flag);
                return -1;
            }
            val = argv[++i];
        }
        if (set_value(cfg, o, val ? val : "", err, errlen) != 0)
            return -1;
    }
    return 0;
}

int gxd_config_load(gxd_config *cfg, int argc, char **argv, char *err, size_t errlen)
{
    set_defaults(cfg);
    if (load_env(cfg, err, errlen) != 0 || load_args(cfg, argc, argv, err, errlen) != 0)
        return -1;
    if (cfg->solver_threads == 0)
        cfg->solver_threads = cfg->threads;
    return 0;
}

static void print_default(FILE *out, const opt *o, const gxd_config *d)
{
    const char *field = (const char *)d + o->offset;
    switch (o->kind) {
    case OPT_STR: fprintf(out, " (default %s)", field); break;
    case OPT_UINT: fprintf(out, " (default %u)", *(const unsigned *)(const void *)field); break;
    case OPT_SIZE: fprintf(out, " (default %zu)", *(const size_t *)(const void *)field); break;
    case OPT_LOGFMT:
        fprintf(out, " (default %s)", gxd_log_format_name(*(const gxd_log_format *)(const void *)field));
        break;
    case OPT_URL:
    case OPT_FLAG: break;
    }
}

void gxd_config_usage(FILE *out)
{
    gxd_config d;
    set_defaults(&d);
    fprintf(out,
            "usage: gaussrxd [OPTION...]\n"
            "HTTP daemon computing joint reactions by Gauss's principle.\n"
            "Endpoints: POST /v1/solve, POST /v1/solve/batch, GET /v1/schema/request,\n"
            "GET /v1/schema/response, GET /openapi.json, GET /healthz, GET /metrics;\n"
            "GET / is the workbench page (its assets are built in).\n\n"
            "Options (each also read from the environment variable shown; a flag wins):\n");
    for (size_t i = 0; i < N_OPTS; i++) {
        const opt *o = &OPTS[i];
        char lhs[64];
        snprintf(lhs, sizeof lhs, "%s%s%s", o->flag, o->arg ? " " : "", o->arg ? o->arg : "");
        fprintf(out, "  %-26s %s", lhs, o->help);
        if (o->offset == OFF(threads))
            fprintf(out, " (default: the CPUs this process may use, %u here)", d.threads);
        else if (o->offset == OFF(solver_threads))
            fprintf(out, " (default: --threads)");
        else
            print_default(out, o, &d);
        if (o->env)
            fprintf(out, " [%s]", o->env);
        fputc('\n', out);
    }
    fprintf(out, "\nSIGTERM or SIGINT: stop accepting, finish in-flight requests, exit 0.\n");
}
