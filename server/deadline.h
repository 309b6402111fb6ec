/*
 * Request deadlines. MHD's connection timeout is an inactivity timeout: a
 * client sending one header byte a second is never idle, and holds its
 * connection (and a --max-connections slot) as long as it likes. Each
 * connection is therefore watched here with a deadline for the phase it is in
 * (headers, body); a thread shuts down the sockets past theirs, and MHD then
 * closes those connections as it would any the client dropped.
 */
#ifndef GXD_DEADLINE_H
#define GXD_DEADLINE_H

#include <stdatomic.h>
#include <stdint.h>

typedef struct gxd_watch {
    struct gxd_watch *prev, *next;     /* (the registry's lock) */
    int fd;
    atomic_uint_fast64_t at;           /* CLOCK_MONOTONIC ns; 0: none */
} gxd_watch;

typedef struct gxd_deadlines gxd_deadlines;

/* Starts the thread. NULL on failure. */
gxd_deadlines *gxd_deadlines_start(void);
/* Joins the thread and frees; no watch may be registered any more. */
void gxd_deadlines_stop(gxd_deadlines *d);

void gxd_watch_add(gxd_deadlines *d, gxd_watch *w, int fd);
/* After this the watch's socket is never touched: call it before the socket
   is closed (MHD's "connection closed" notice comes first). */
void gxd_watch_remove(gxd_deadlines *d, gxd_watch *w);
/* From now, seconds (0: no deadline). Any thread. */
void gxd_watch_set(gxd_watch *w, unsigned seconds);

#endif
