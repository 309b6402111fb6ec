/* Decode, solve, encode in one call: what the daemon and the command line
   both do with a request, timed stage by stage for their metrics. */
#include "internal.h"

#include <string.h>
#include <time.h>

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static int respond(gx_system *sys, const gx_error *derr, long index, int pretty, gx_buf *out, gx_solution *scratch,
                   gx_request_stats *st, uint64_t t0)
{
    uint64_t t1 = now_ns();
    gx_error err = *derr;
    int status = 200;
    gx_solution *sol = scratch;
    if (sys && !sol) sol = gx_solution_new();
    if (sys && !sol) gx_fail(&err, GX_INTERNAL, "", "out of memory");
    if (sys && sol) gx_solve(sys, sol, &err);
    uint64_t t2 = now_ns();
    if (st) {
        st->n_loads = sys ? gx_system_load_count(sys) : 0;
        st->friction_iterations = sys && sol && err.code == GX_OK ? sol->friction.iterations : 0;
        st->decode_ns = t1 - t0;
        st->solve_ns = t2 - t1;
    }
    if (err.code == GX_OK) {
        if (gx_encode_solution(sys, sol, index, pretty, out)) { gx_fail(&err, GX_INTERNAL, "", "out of memory"); }
    }
    if (err.code != GX_OK) {
        status = gx_code_http_status(err.code);
        gx_encode_error(&err, index, pretty, out);
    }
    if (st) st->encode_ns = now_ns() - t2;
    if (sol != scratch) gx_solution_free(sol);
    gx_system_free(sys);
    return status;
}

int gx_solve_json(const char *json, size_t len, const gx_limits *lim, int pretty, gx_buf *out, gx_solution *scratch,
                  gx_request_stats *stats)
{
    uint64_t t0 = now_ns();
    gx_error err;
    gx_error_clear(&err);
    gx_system *sys = gx_decode(json, len, lim, &err);
    return respond(sys, &err, -1, pretty, out, scratch, stats, t0);
}

int gx_solve_batch_case(const gx_batch *b, size_t i, const gx_limits *lim, gx_buf *out, gx_solution *scratch,
                        gx_request_stats *stats)
{
    uint64_t t0 = now_ns();
    gx_error err;
    gx_error_clear(&err);
    gx_system *sys = gx_batch_decode_case(b, i, lim, &err);
    return respond(sys, &err, (long)i, 0, out, scratch, stats, t0);
}
