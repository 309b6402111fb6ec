#include "deadline.h"

#include <pthread.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <time.h>

#include "log.h"
#include "metrics.h"

/* How often the watches are looked at: deadlines are kept to within this. */
#define PERIOD_NS 250000000L

struct gxd_deadlines {
    pthread_mutex_t lock;
    gxd_watch *head;
    pthread_t thread;
    atomic_int stop;
};

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

void gxd_watch_set(gxd_watch *w, unsigned seconds)
{
    atomic_store_explicit(&w->at, seconds ? now_ns() + seconds * 1000000000ull : 0,
                          memory_order_relaxed);
}

/* shutdown(2), not close: the descriptor stays MHD's, so it cannot be reused
   under MHD's feet; MHD sees the end of the stream and closes. */
static unsigned cut_late(gxd_deadlines *d)
{
    uint64_t now = now_ns();
    unsigned n = 0;
    pthread_mutex_lock(&d->lock);
    for (gxd_watch *w = d->head; w; w = w->next) {
        uint64_t at = atomic_load_explicit(&w->at, memory_order_relaxed);
        if (at && now > at) {
            atomic_store_explicit(&w->at, 0, memory_order_relaxed);
            shutdown(w->fd, SHUT_RDWR);
            n++;
        }
    }
    pthread_mutex_unlock(&d->lock);
    return n;
}

static void *run(void *arg)
{
    gxd_deadlines *d = arg;
    const struct timespec period = {.tv_sec = 0, .tv_nsec = PERIOD_NS};
    while (!atomic_load(&d->stop)) {
        nanosleep(&period, NULL);
        unsigned n = cut_late(d);
        if (n) {
            gxd_metrics_connections_cut(n);
            gxd_line l;
            gxd_line_begin(&l, "warn", "deadline");
            gxd_line_uint(&l, "connections_cut", n);
            gxd_line_end(&l);
        }
    }
    return NULL;
}

gxd_deadlines *gxd_deadlines_start(void)
{
    gxd_deadlines *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    pthread_mutex_init(&d->lock, NULL);
    atomic_init(&d->stop, 0);
    if (pthread_create(&d->thread, NULL, run, d) != 0) {
        pthread_mutex_destroy(&d->lock);
        free(d);
        return NULL;
    }
    return d;
}

void gxd_deadlines_stop(gxd_deadlines *d)
{
    if (!d)
        return;
    atomic_store(&d->stop, 1);
    pthread_join(d->thread, NULL);
    pthread_mutex_destroy(&d->lock);
    free(d);
}

void gxd_watch_add(gxd_deadlines *d, gxd_watch *w, int fd)
{
    w->fd = fd;
    w->prev = NULL;
    pthread_mutex_lock(&d->lock);
    w->next = d->head;
    if (d->head)
        d->head->prev = w;
    d->head = w;
    pthread_mutex_unlock(&d->lock);
}

void gxd_watch_remove(gxd_deadlines *d, gxd_watch *w)
{
    pthread_mutex_lock(&d->lock);
    if (w->prev)
        w->prev->next = w->next;
    else
        d->head = w->next;
    if (w->next)
        w->next->prev = w->prev;
    pthread_mutex_unlock(&d->lock);
    w->prev = w->next = NULL;
}
