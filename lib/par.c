/* A pool of worker threads for the sweeps over the loads (par.h). The caller
   runs chunks too; caller and workers claim chunks from one word tagged with
   the job's generation (CLAIM), so a worker that wakes late for a job already
   finished claims nothing of the next. Between jobs a worker spins a little before it
   sleeps: a solve's sweeps follow one another within microseconds. */
#define _GNU_SOURCE   /* sched_getaffinity, CPU_COUNT */
#include "par.h"
#include "pole.h"

#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define CPU_RELAX() _mm_pause()
#else
#define CPU_RELAX() ((void)0)
#endif

#define SPIN_IDLE 20000     /* pauses a worker spins for the next job (~0.1–0.5 ms) */

typedef struct gx_pool {
    pthread_mutex_t mu;
    pthread_cond_t go;
    pthread_t tid[GX_THREADS_MAX];
    unsigned n;                             /* workers running */
    size_t done_before;                     /* the caller's: done when the current job began */
    /* Each line below is written by one side and read by the other at most
       once a job: the workers spin on gen alone, so that setting up a job
       does not take the job's line from them store by store. */
    /* the current job: written while the claim word is closed (nothing left), before gen moves */
    _Alignas(64) _Atomic(gx_chunk_fn) fn;
    _Atomic(void *) ctx;
    atomic_size_t n_loads;
    _Alignas(64) atomic_ulong gen;          /* bumped for each job */
    atomic_int quit;
    atomic_uint sleepers;                   /* workers waiting on go: only then is it signalled */
    _Alignas(64) atomic_uint_fast64_t next; /* the claim word (CLAIM) */
    _Alignas(64) atomic_size_t done;        /* chunks finished, all jobs together */
} gx_pool;

/* The claim word: the job's generation, then the next chunk from the front
   and one past the last left from the back. The caller claims from the
   front and the workers from the back, so that in every sweep of a solve
   each thread takes about the same loads as in the sweep before and finds
   their data in its own core's caches: where the host put the two cores
   far apart, claiming in turn from one end sent every chunk's data from
   one core to the other each sweep, and 256 loads on two threads took
   1.1 times one thread's time. */
#define CLAIM(g, f, b) ((uint_fast64_t)(g) << 32 | (uint_fast64_t)(f) << 16 | (uint_fast64_t)(b))
#define CLAIM_GEN(v) ((uint32_t)((v) >> 32))
#define CLAIM_FRONT(v) ((size_t)((v) >> 16 & 0xffffu))
#define CLAIM_BACK(v) ((size_t)((v) & 0xffffu))
#define CLAIM_MAX_CHUNKS 0xffffu

/* Claims and runs chunks of generation g, from the front or the back, until
   none is left. */
static void run_chunks(gx_pool *p, uint32_t g, int front, gx_chunk_fn fn, void *ctx, size_t n)
{
    uint_fast64_t v = atomic_load_explicit(&p->next, memory_order_acquire);
    for (;;) {
        size_t f = CLAIM_FRONT(v), b = CLAIM_BACK(v);
        if (CLAIM_GEN(v) != g || f >= b) return;
        uint_fast64_t want = front ? CLAIM(g, f + 1, b) : CLAIM(g, f, b - 1);
        if (!atomic_compare_exchange_weak_explicit(&p->next, &v, want, memory_order_acq_rel, memory_order_acquire))
            continue;
        size_t c = front ? f : b - 1, i0, i1;
        gx_chunk_bounds(n, c, &i0, &i1);
        fn(ctx, c, i0, i1);
        atomic_fetch_add_explicit(&p->done, 1, memory_order_release);
        v = atomic_load_explicit(&p->next, memory_order_acquire);
    }
}

static void *worker(void *arg)
{
    gx_pool *p = arg;
    unsigned long seen = atomic_load(&p->gen);
    for (;;) {
        unsigned long g = atomic_load_explicit(&p->gen, memory_order_acquire);
        for (int s = 0; g == seen && s < SPIN_IDLE && !atomic_load_explicit(&p->quit, memory_order_relaxed); s++) {
            CPU_RELAX();
            g = atomic_load_explicit(&p->gen, memory_order_acquire);
        }
        if (g == seen) {
            /* counted before gen is looked at again (both sequentially
               consistent): a caller that saw no sleeper stored gen first */
            pthread_mutex_lock(&p->mu);
            atomic_fetch_add(&p->sleepers, 1);
            while ((g = atomic_load(&p->gen)) == seen && !atomic_load(&p->quit)) pthread_cond_wait(&p->go, &p->mu);
            atomic_fetch_sub(&p->sleepers, 1);
            pthread_mutex_unlock(&p->mu);
        }
        if (atomic_load(&p->quit)) return NULL;
        seen = g;
        run_chunks(p, (uint32_t)g, 0, atomic_load_explicit(&p->fn, memory_order_relaxed),
                   atomic_load_explicit(&p->ctx, memory_order_relaxed),
                   atomic_load_explicit(&p->n_loads, memory_order_relaxed));
    }
}

static void pool_stop(gx_pool *p)
{
    pthread_mutex_lock(&p->mu);
    atomic_store(&p->quit, 1);
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    for (unsigned k = 0; k < p->n; k++) pthread_join(p->tid[k], NULL);
    pthread_cond_destroy(&p->go);
    pthread_mutex_destroy(&p->mu);
    free(p);
}

/* Workers enough for p->threads (the caller is one), or as many as start. */
static gx_pool *pool_get(gx_par *par)
{
    unsigned want = par->threads - 1;
    gx_pool *p = par->pool;
    if (!p) {
        p = aligned_alloc(_Alignof(gx_pool), sizeof *p);   /* its lines apart: _Alignas(64) */
        if (!p) return NULL;
        memset(p, 0, sizeof *p);
        if (pthread_mutex_init(&p->mu, NULL)) { free(p); return NULL; }
        if (pthread_cond_init(&p->go, NULL)) { pthread_mutex_destroy(&p->mu); free(p); return NULL; }
        atomic_init(&p->gen, 0);
        atomic_init(&p->quit, 0);
        atomic_init(&p->fn, NULL);
        atomic_init(&p->ctx, NULL);
        atomic_init(&p->n_loads, 0);
        atomic_init(&p->next, CLAIM(0, 0, 0));
        atomic_init(&p->done, 0);
        atomic_init(&p->sleepers, 0);
        par->pool = p;
    }
    while (p->n < want && pthread_create(&p->tid[p->n], NULL, worker, p) == 0) p->n++;
    return p->n ? p : NULL;
}

void gx_par_chunks(gx_par *par, size_t n, gx_chunk_fn fn, void *ctx)
{
    size_t nc = gx_chunks(n);
    gx_pool *p = par->threads > 1 && nc > 1 && nc <= CLAIM_MAX_CHUNKS ? pool_get(par) : NULL;
    if (!p) {
        for (size_t c = 0; c < nc; c++) {
            size_t i0, i1;
            gx_chunk_bounds(n, c, &i0, &i1);
            fn(ctx, c, i0, i1);
        }
        return;
    }
    /* no worker may claim a chunk while the job's fields change */
    unsigned long g = atomic_load(&p->gen) + 1;
    atomic_store(&p->next, CLAIM((uint32_t)g, 0, 0));
    atomic_store_explicit(&p->fn, fn, memory_order_relaxed);
    atomic_store_explicit(&p->ctx, ctx, memory_order_relaxed);
    atomic_store_explicit(&p->n_loads, n, memory_order_relaxed);
    atomic_store(&p->next, CLAIM((uint32_t)g, 0, nc));   /* releases the fields */
    atomic_store(&p->gen, g);
    if (atomic_load(&p->sleepers)) {
        pthread_mutex_lock(&p->mu);
        pthread_cond_broadcast(&p->go);
        pthread_mutex_unlock(&p->mu);
    }
    run_chunks(p, (uint32_t)g, 1, fn, ctx, n);
    /* the chunks left are running on workers */
    size_t end = p->done_before + nc;
    for (unsigned s = 0; atomic_load_explicit(&p->done, memory_order_acquire) != end; s++) {
        if (s < 4096) CPU_RELAX();
        else sched_yield();
    }
    p->done_before = end;
}

/* gx_cs_sum (pole.h) over more than one chunk. */
void gx_cs_sum_chunks(const gx_par *par, size_t nc, size_t off, int n, double *out)
{
    double lvl[GX_PS_LEVELS][36];
    unsigned long full = 0;
    for (size_t c = 0; c + 1 < nc; c++) {
        const double *t = (const double *)((const unsigned char *)gx_part(par, c) + off);
        double cur[36];
        for (int j = 0; j < n; j++) cur[j] = t[j];
        unsigned long b = full++;
        int k = 0;
        for (; b & 1; b >>= 1, k++)
            for (int j = 0; j < n; j++) cur[j] += lvl[k][j];
        for (int j = 0; j < n; j++) lvl[k][j] = cur[j];
    }
    const double *t = (const double *)((const unsigned char *)gx_part(par, nc - 1) + off);
    for (int j = 0; j < n; j++) out[j] = t[j];
    for (int k = 0; (full >> k) != 0; k++)
        if ((full >> k) & 1)
            for (int j = 0; j < n; j++) out[j] += lvl[k][j];
}

/* Read once a process: sysconf reads a file under /sys, which cost a
   256-load solve on "auto" a third of its time when asked at each one. */
unsigned gx_cpus(void)
{
    static atomic_uint cached;
    unsigned c = atomic_load_explicit(&cached, memory_order_relaxed);
    if (c) return c;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0 && CPU_COUNT(&set) < n)
        n = CPU_COUNT(&set);
    c = n < 1 ? 1u : (unsigned long)n > GX_THREADS_MAX ? GX_THREADS_MAX : (unsigned)n;
    atomic_store_explicit(&cached, c, memory_order_relaxed);
    return c;
}

void gx_par_set_threads(gx_par *p, unsigned asked, size_t n)
{
    if (n < GX_PAR_MIN) { p->threads = 1; return; }
    unsigned t = asked == GX_THREADS_AUTO ? gx_cpus() : asked ? asked : 1;
    p->threads = t > GX_THREADS_MAX ? GX_THREADS_MAX : t;
}

int gx_par_reserve(gx_par *p, size_t n)
{
    size_t nc = gx_chunks(n);
    if (nc <= p->cap_parts) return 0;
    void *q = aligned_alloc(64, nc * GX_PART_BYTES);
    if (!q) return -1;
    free(p->parts);
    p->parts = q;
    p->cap_parts = nc;
    return 0;
}

unsigned gx_par_used(const gx_par *p)
{
    if (p->threads <= 1 || !p->pool) return 1;
    return p->pool->n + 1 < p->threads ? p->pool->n + 1 : p->threads;
}

void gx_par_free(gx_par *p)
{
    if (p->pool) pool_stop(p->pool);
    free(p->parts);
    memset(p, 0, sizeof *p);
}
