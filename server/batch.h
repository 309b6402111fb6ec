/*
 * The batch solver pool. HTTP worker threads own their connections and must not
 * block on a long batch, so a batch becomes a job: its cases are cut into chunks
 * that the pool's threads take from a FIFO queue; each thread writes a chunk
 * into the chunk's own gx_buf, reusing one gx_solution of its own. The thread
 * that finishes the last chunk calls the job's wake function; the items are
 * then joined in case order by gxd_job_write().
 */
#ifndef GXD_BATCH_H
#define GXD_BATCH_H

#include <stddef.h>

#include "gaussrx.h"

typedef struct gxd_pool gxd_pool;
typedef struct gxd_job gxd_job;

/* threads ≥ 1 solver threads; at most queue_cap jobs wait for them. NULL on failure. */
gxd_pool *gxd_pool_new(unsigned threads, unsigned queue_cap);
/* From now on, cases not yet started are answered "overloaded" (shutdown). */
void gxd_pool_cancel(gxd_pool *p);
/* Runs what is queued (quickly, once cancelled), joins the threads, frees. */
void gxd_pool_free(gxd_pool *p);

/* Queue the cases of b. The job takes b (freed with the job). NULL, with b not
   taken, when the queue is full (*overloaded = 1) or memory ran out. */
gxd_job *gxd_job_submit(gxd_pool *p, gx_batch *b, const gx_limits *lim, int *overloaded);

/* Arrange for wake(arg) once the job is done. If it is not done yet, park(arg)
   is called first, under the job's lock (so wake cannot overtake it), and 0 is
   returned; if it is done already, neither is called and 1 is returned. */
int gxd_job_park(gxd_job *j, void (*park)(void *), void (*wake)(void *), void *arg);
/* Block until done: for callers without an event loop (tests, fuzzing). */
void gxd_job_wait(gxd_job *j);

typedef struct gxd_job_stats {
    size_t cases, ok;            /* ok: HTTP 200 items */
    size_t loads;
    long friction_iterations;
    uint64_t solve_ns;           /* from submission to the last chunk's end */
    int cancelled;               /* some case was skipped by gxd_pool_cancel */
    int out_of_memory;
} gxd_job_stats;

/* After done: {"results":[...]} appended to out. 0 ok, -1 out of memory. */
int gxd_job_write(const gxd_job *j, gx_buf *out);

/* After done, the same text without a copy: pieces that point into the job
   (and at constants), to be sent in order while the job lives. At most
   gxd_job_piece_count(j) of them are written to out; returns how many, and
   their total length in *total. */
typedef struct gxd_piece {
    const char *data;
    size_t len;
} gxd_piece;
size_t gxd_job_piece_count(const gxd_job *j);
size_t gxd_job_pieces(const gxd_job *j, gxd_piece *out, size_t *total);
/* After done: free the batch document (the results no longer need it). */
void gxd_job_drop_batch(gxd_job *j);
void gxd_job_stats_get(const gxd_job *j, gxd_job_stats *st);
void gxd_job_free(gxd_job *j);

#endif
