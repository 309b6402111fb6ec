#include "batch.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

#include "metrics.h"

/* Chunks per solver thread in one batch: more than one, so that a thread that
   drew cheap cases takes another chunk while one with expensive cases works on. */
#define CHUNKS_PER_THREAD 4
/* A chunk reserves room for its items up front only below this. */
#define RESERVE_HINT_MAX ((size_t)256 << 20)

typedef struct chunk {
    size_t lo, hi;                 /* cases [lo, hi) */
    gx_buf out;                    /* their items, comma-separated */
    size_t ok, loads;
    long iterations;
    int cancelled, out_of_memory;
} chunk;

struct gxd_job {
    gxd_pool *pool;
    gx_batch *batch;
    gx_limits lim;
    size_t n_chunks;
    chunk *chunks;
    size_t next;                   /* next chunk to hand out (pool lock) */
    gxd_job *queue_next;           /* (pool lock) */
    atomic_size_t remaining;       /* chunks not finished */
    pthread_mutex_t lock;          /* done, wake, arg */
    pthread_cond_t done_cond;
    int done;
    uint64_t submitted_ns, done_ns;
    void (*wake)(void *);
    void *arg;
};

struct gxd_pool {
    pthread_mutex_t lock;
    pthread_cond_t work;
    gxd_job *head, *tail;          /* jobs with chunks not handed out yet */
    unsigned depth, cap;
    int stop;
    atomic_int cancel;
    unsigned n_threads;
    pthread_t *threads;
};

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* ---------------------------------------------------------------- workers */

/* The next chunk to run, or NULL when the pool stops with nothing queued. */
static gxd_job *take(gxd_pool *p, size_t *ci)
{
    pthread_mutex_lock(&p->lock);
    while (!p->head && !p->stop)
        pthread_cond_wait(&p->work, &p->lock);
    gxd_job *j = p->head;
    if (j) {
        *ci = j->next++;
        if (j->next == j->n_chunks) {
            p->head = j->queue_next;
            if (!p->head)
                p->tail = NULL;
            p->depth--;
            gxd_metrics_batch_queue((long)p->depth);
        }
    }
    pthread_mutex_unlock(&p->lock);
    return j;
}

static void run_chunk(gxd_job *j, chunk *c, gx_solution *scratch)
{
    if (!scratch) {
        c->out_of_memory = 1;
        return;
    }
    size_t i;
    for (i = c->lo; i < c->hi; i++) {
        if (atomic_load_explicit(&j->pool->cancel, memory_order_relaxed)) {
            c->cancelled = 1;
            break;
        }
        if (i > c->lo && gx_buf_append(&c->out, ",", 1) != 0) {
            c->out_of_memory = 1;
            break;
        }
        gx_request_stats st = {0};
        size_t before = c->out.len;
        int status = gx_solve_batch_case(j->batch, i, &j->lim, &c->out, scratch, &st);
        if (c->out.len == before) {        /* not even an error item could be written */
            c->out_of_memory = 1;
            break;
        }
        if (i == c->lo && c->hi - c->lo > 1) {
            /* room for the rest at the first item's size and an eighth more:
               a chunk's buffer is not grown by doubling copies */
            size_t item = c->out.len - before + 1, rest = c->hi - c->lo - 1;
            if (item < RESERVE_HINT_MAX / rest)
                (void)gx_buf_reserve(&c->out, rest * (item + item / 8));   /* a hint: may fail */
        }
        c->ok += status == 200;
        c->loads += st.n_loads;
        c->iterations += st.friction_iterations;
    }
    size_t ran = i - c->lo;
    gxd_metrics_solves((unsigned)c->ok, (unsigned)(ran - c->ok), c->loads, (uint64_t)c->iterations);
}

/* Nothing of j is touched after the unlock: once woken, its owner may free it. */
static void finish(gxd_job *j)
{
    pthread_mutex_lock(&j->lock);
    j->done = 1;
    j->done_ns = now_ns();
    void (*wake)(void *) = j->wake;
    void *arg = j->arg;
    pthread_cond_broadcast(&j->done_cond);
    pthread_mutex_unlock(&j->lock);
    if (wake)
        wake(arg);
}

static void *worker(void *arg)
{
    gxd_pool *p = arg;
    gx_solution *scratch = gx_solution_new();
    size_t ci;
    gxd_job *j;
    while ((j = take(p, &ci)) != NULL) {
        run_chunk(j, &j->chunks[ci], scratch);
        if (atomic_fetch_sub(&j->remaining, 1) == 1)
            finish(j);
    }
    gx_solution_free(scratch);
    return NULL;
}

/* ---------------------------------------------------------------- pool */

gxd_pool *gxd_pool_new(unsigned threads, unsigned queue_cap)
{
    gxd_pool *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->threads = calloc(threads, sizeof *p->threads);
    if (!p->threads) {
        free(p);
        return NULL;
    }
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->work, NULL);
    p->cap = queue_cap;
    atomic_init(&p->cancel, 0);
    for (; p->n_threads < threads; p->n_threads++)
        if (pthread_create(&p->threads[p->n_threads], NULL, worker, p) != 0)
            break;
    if (p->n_threads == 0) {
        gxd_pool_free(p);
        return NULL;
    }
    return p;
}

void gxd_pool_cancel(gxd_pool *p) { atomic_store(&p->cancel, 1); }

void gxd_pool_free(gxd_pool *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&p->lock);
    p->stop = 1;
    pthread_cond_broadcast(&p->work);
    pthread_mutex_unlock(&p->lock);
    for (unsigned i = 0; i < p->n_threads; i++)
        pthread_join(p->threads[i], NULL);
    pthread_cond_destroy(&p->work);
    pthread_mutex_destroy(&p->lock);
    free(p->threads);
    free(p);
}

/* ---------------------------------------------------------------- jobs */

static gxd_job *job_new(gxd_pool *p, gx_batch *b, const gx_limits *lim)
{
    size_t n = gx_batch_count(b);
    size_t most = (size_t)p->n_threads * CHUNKS_PER_THREAD;
    gxd_job *j = calloc(1, sizeof *j);
    if (!j)
        return NULL;
    j->n_chunks = n < most ? n : most;
    j->chunks = calloc(j->n_chunks ? j->n_chunks : 1, sizeof *j->chunks);
    if (!j->chunks) {
        free(j);
        return NULL;
    }
    for (size_t k = 0; k < j->n_chunks; k++) {
        j->chunks[k].lo = n * k / j->n_chunks;
        j->chunks[k].hi = n * (k + 1) / j->n_chunks;
    }
    j->pool = p;
    j->batch = b;
    j->lim = *lim;
    j->done = j->n_chunks == 0;
    atomic_init(&j->remaining, j->n_chunks);
    pthread_mutex_init(&j->lock, NULL);
    pthread_cond_init(&j->done_cond, NULL);
    return j;
}

gxd_job *gxd_job_submit(gxd_pool *p, gx_batch *b, const gx_limits *lim, int *overloaded)
{
    *overloaded = 0;
    gxd_job *j = job_new(p, b, lim);
    if (!j)
        return NULL;
    if (j->n_chunks == 0)
        return j;
    j->submitted_ns = now_ns();
    pthread_mutex_lock(&p->lock);
    int full = p->depth >= p->cap || p->stop;
    if (!full) {
        if (p->tail)
            p->tail->queue_next = j;
        else
            p->head = j;
        p->tail = j;
        p->depth++;
        gxd_metrics_batch_queue((long)p->depth);
        pthread_cond_broadcast(&p->work);
    }
    pthread_mutex_unlock(&p->lock);
    if (full) {
        j->batch = NULL;            /* not taken */
        gxd_job_free(j);
        *overloaded = 1;
        return NULL;
    }
    return j;
}

int gxd_job_park(gxd_job *j, void (*park)(void *), void (*wake)(void *), void *arg)
{
    pthread_mutex_lock(&j->lock);
    int done = j->done;
    if (!done) {
        park(arg);
        j->wake = wake;
        j->arg = arg;
    }
    pthread_mutex_unlock(&j->lock);
    return done;
}

void gxd_job_wait(gxd_job *j)
{
    pthread_mutex_lock(&j->lock);
    while (!j->done)
        pthread_cond_wait(&j->done_cond, &j->lock);
    pthread_mutex_unlock(&j->lock);
}

void gxd_job_stats_get(const gxd_job *j, gxd_job_stats *st)
{
    *st = (gxd_job_stats){0};
    st->solve_ns = j->done_ns > j->submitted_ns ? j->done_ns - j->submitted_ns : 0;
    for (size_t k = 0; k < j->n_chunks; k++) {
        const chunk *c = &j->chunks[k];
        st->cases += c->hi - c->lo;
        st->ok += c->ok;
        st->loads += c->loads;
        st->friction_iterations += c->iterations;
        st->cancelled |= c->cancelled;
        st->out_of_memory |= c->out_of_memory;
    }
}

int gxd_job_write(const gxd_job *j, gx_buf *out)
{
    static const char open[] = "{\"results\":[", close[] = "]}";
    if (gx_buf_append(out, open, sizeof open - 1) != 0)
        return -1;
    for (size_t k = 0; k < j->n_chunks; k++) {
        const gx_buf *c = &j->chunks[k].out;
        if (k > 0 && gx_buf_append(out, ",", 1) != 0)
            return -1;
        if (c->len && gx_buf_append(out, c->data, c->len) != 0)
            return -1;
    }
    return gx_buf_append(out, close, sizeof close - 1);
}

size_t gxd_job_piece_count(const gxd_job *j) { return 2 * j->n_chunks + 1; }

size_t gxd_job_pieces(const gxd_job *j, gxd_piece *out, size_t *total)
{
    static const char open[] = "{\"results\":[", close[] = "]}";
    size_t n = 0, sum = 0;
    out[n++] = (gxd_piece){open, sizeof open - 1};
    for (size_t k = 0; k < j->n_chunks; k++) {
        const gx_buf *c = &j->chunks[k].out;
        if (k > 0)
            out[n++] = (gxd_piece){",", 1};
        if (c->len)
            out[n++] = (gxd_piece){c->data, c->len};
    }
    out[n++] = (gxd_piece){close, sizeof close - 1};
    for (size_t k = 0; k < n; k++)
        sum += out[k].len;
    *total = sum;
    return n;
}

void gxd_job_drop_batch(gxd_job *j)
{
    gx_batch_free(j->batch);
    j->batch = NULL;
}

void gxd_job_free(gxd_job *j)
{
    if (!j)
        return;
    for (size_t k = 0; k < j->n_chunks; k++)
        gx_buf_free(&j->chunks[k].out);
    free(j->chunks);
    if (j->batch)
        gx_batch_free(j->batch);
    pthread_cond_destroy(&j->done_cond);
    pthread_mutex_destroy(&j->lock);
    free(j);
}
