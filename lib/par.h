/* The sweeps over the loads in chunks, on one thread or several. Every sweep
   sums per chunk (gx_chunk_loads) and then over the chunks in their order,
   whichever thread ran which chunk: so the answers are the same to the bit
   for any number of threads, and for systems of at most GX_CHUNK_MIN loads the
   same as one pass over them all. */
#ifndef GX_PAR_H
#define GX_PAR_H

#include "gaussrx.h"

#include <stddef.h>

/* The loads of a chunk: a power of two from GX_CHUNK_MIN to GX_CHUNK_MAX, the
   largest that leaves a sweep GX_CHUNKS_WANTED chunks (so from 65,536 loads
   4,096), for a thread that stalls holds up the others by at most a chunk.
   Each is GX_PS_BLOCK (16) times a power of two: a whole subtree of the
   pairwise sums (gx_cs_sum). A chunk of 4,096 loads is ~0.3 ms of a sweep
   (245 chunks at 10⁶ loads); chunks of 128 there cost 4 % on one thread and
   18 % on two (the chunks' own sums, 7,813 a sweep), so the size grows with
   the system. It is fixed by the number of loads alone: it fixes the
   answers' last bits, the same for every number of threads. */
#define GX_CHUNK_MIN 128
#define GX_CHUNK_MAX 4096
#define GX_CHUNKS_WANTED 16
/* Systems below this many loads (two chunks) solve on the calling thread
   whatever the option. */
#define GX_PAR_MIN (2 * GX_CHUNK_MIN)
/* Each chunk's partial sums, in a slot of their own cache lines. */
#define GX_PART_BYTES 512

struct gx_pool;

typedef struct gx_par {
    unsigned threads;           /* for the current solve: 1, or up to GX_THREADS_MAX */
    struct gx_pool *pool;       /* started at the first sweep that shares out, kept with the work */
    unsigned char *parts;       /* GX_PART_BYTES per chunk */
    size_t cap_parts;           /* chunks */
} gx_par;

/* One chunk's work: loads [i0, i1) of chunk c. */
typedef void (*gx_chunk_fn)(void *ctx, size_t c, size_t i0, size_t i1);

/* (upwards from the least: a small system, asked at every sweep, pays two tests) */
static inline size_t gx_chunk_loads(size_t n_loads)
{
    if (n_loads >= GX_CHUNKS_WANTED * GX_CHUNK_MAX) return GX_CHUNK_MAX;
    size_t k = GX_CHUNK_MIN;
    while (2 * GX_CHUNKS_WANTED * k <= n_loads) k <<= 1;
    return k;
}

static inline size_t gx_chunks(size_t n_loads)
{
    if (n_loads <= GX_CHUNK_MIN) return 1;
    size_t k = gx_chunk_loads(n_loads);
    return (n_loads + k - 1) / k;
}

/* Chunk c's first load, and one past its last. */
static inline size_t gx_chunk_start(size_t n_loads, size_t c) { return c * gx_chunk_loads(n_loads); }
static inline size_t gx_chunk_end(size_t n_loads, size_t c)
{
    size_t e = (c + 1) * gx_chunk_loads(n_loads);
    return e < n_loads ? e : n_loads;
}
/* Both at once, for a loop over the chunk's loads (its bound then found once). */
static inline void gx_chunk_bounds(size_t n_loads, size_t c, size_t *i0, size_t *i1)
{
    *i0 = gx_chunk_start(n_loads, c);
    *i1 = gx_chunk_end(n_loads, c);
}

/* Chunk c's slot (par->parts holds gx_chunks(n) of them: gx_par_reserve). */
static inline void *gx_part(const gx_par *p, size_t c) { return p->parts + c * GX_PART_BYTES; }

int gx_par_reserve(gx_par *p, size_t n_loads);
/* The CPUs this process may use (at most GX_THREADS_MAX), as they were at the first call. */
unsigned gx_cpus(void);
/* threads asked by the options (gx_options.threads), for a system of n_loads. */
void gx_par_set_threads(gx_par *p, unsigned asked, size_t n_loads);
/* fn on every chunk of n_loads loads, on up to p->threads threads; returns
   once all are done. Where workers cannot be started it runs them all here. */
void gx_par_chunks(gx_par *p, size_t n_loads, gx_chunk_fn fn, void *ctx);
/* The same; one chunk is a plain call (the Soyuz-like solve makes five), a
   direct one where fn names a function, which may then be inlined there
   (a macro: through a pointer, an unoptimised build could not). */
#define GX_PAR_RUN(p, n_loads, fn, ctx)                           \
    do {                                                          \
        if ((n_loads) <= GX_CHUNK_MIN) (fn)((ctx), 0, 0, (n_loads)); \
        else gx_par_chunks((p), (n_loads), (fn), (ctx));          \
    } while (0)
/* The threads the sweeps run on: p->threads, or fewer where workers failed to start. */
unsigned gx_par_used(const gx_par *p);
void gx_par_free(gx_par *p);

#endif
