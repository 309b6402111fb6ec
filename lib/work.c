/* The solver's scratch memory: sized for the largest system seen, kept with
   the solution, so that repeated solves of same-size systems allocate nothing. */
#define _DEFAULT_SOURCE   /* madvise's MADV_HUGEPAGE */
#include "internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#define HUGE_PAGE ((uintptr_t)2 << 20)

/* Past a few MiB, every sweep over the loads walks the page tables once per
   4 KiB of each of its arrays (10⁶ loads, warm: 1.1× faster with huge pages;
   a first solve gains more, having fewer pages to fault in). Where the kernel
   gives transparent huge pages on request (its "madvise" mode, Debian's
   default), the whole 2 MiB pages inside the block are asked for. A hint
   only: an old kernel or a failure changes nothing. */
void gx_advise_huge(void *p, size_t bytes)
{
#ifdef MADV_HUGEPAGE
    if (!p || bytes < 2 * HUGE_PAGE) return;
    uintptr_t a = ((uintptr_t)p + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    uintptr_t e = ((uintptr_t)p + bytes) & ~(HUGE_PAGE - 1);
    if (e > a) (void)madvise((void *)a, e - a, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

static int grow(void **p, size_t bytes)
{
    void *q = realloc(*p, bytes ? bytes : 1);
    if (!q) return -1;
    *p = q;
    gx_advise_huge(q, bytes);
    return 0;
}

#define GROW(ptr, count) (grow((void **)&(ptr), (count) * sizeof *(ptr)))

/* Per-load arrays (n) and per-row arrays (rows); the friction iteration's
   only for systems with friction. */
int gx_work_reserve(struct gx_work *w, const struct gx_system *sys)
{
    size_t n = sys->n, rows = sys->max_rows, q = 6 * (n + 1);
    gx_layout *L = &w->lay;
    if (w->cap < n) {
        if (GROW(L->off, n) || GROW(L->held, n) || GROW(L->stick_v, n) || GROW(L->stick_w, n) ||
            GROW(L->ntr, n) || GROW(L->nro, n) || GROW(L->ax, n) || GROW(w->held, n) || GROW(w->q, q) || GROW(w->xs, 6 * n) ||
            GROW(w->kind_v, n) || GROW(w->kind_w, n) || GROW(L->chunk_row, gx_chunks(n) + 1) ||
            GROW(L->chunk_held, gx_chunks(n) + 1) || gx_par_reserve(&w->par, n))
            return -1;
        /* sized by capacity when first needed (below): drop the old size */
        free(w->q_before);
        w->q_before = NULL;
        w->cap = n;
        w->cap_fric = 0;
        w->cap_iter = 0;   /* history is sized by loads too: it regrows on demand */
    }
    if (sys->n_released && !w->q_before && GROW(w->q_before, 6 * (w->cap + 1))) return -1;
    if (w->cap_rows < rows) {
        size_t r = rows ? rows : 1;
        if (GROW(L->e, r + 3) || GROW(w->x, r) || GROW(w->b, r) || GROW(w->r, r)) return -1;
        w->cap_rows = rows;
    }
    /* dual rows only where a custom joint's directions are not orthonormal */
    if (sys->any_dual && w->cap_ed < rows) {
        if (GROW(L->ed, rows)) return -1;
        w->cap_ed = rows;
    }
    if (sys->any_friction && w->cap_fric < n) {
        size_t m = w->cap;
        if (GROW(w->Pf, 3 * m) || GROW(w->Qf, 3 * m) || GROW(w->dir_v, 3 * m) || GROW(w->dir_w, 3 * m) ||
            GROW(w->N, m) || GROW(w->xs_prev, 6 * m) || GROW(w->ph, 6 * m) || GROW(w->uh, 6 * m))
            return -1;
        w->cap_fric = m;
    }
    w->fric = sys->any_friction;
    L->par = &w->par;
    gx_par_set_threads(&w->par, sys->opt.threads, n);
    return 0;
}

void gx_work_free(struct gx_work *w)
{
    if (!w) return;
    gx_layout *L = &w->lay;
    free(L->off); free(L->held); free(L->stick_v); free(L->stick_w); free(L->ntr); free(L->nro); free(L->ax); free(L->e); free(L->ed);
    free(L->chunk_row); free(L->chunk_held);
    gx_par_free(&w->par);
    gx_factor_free(&w->fac);
    free(w->held); free(w->x); free(w->b); free(w->r);
    free(w->q); free(w->q_before); free(w->Pf); free(w->Qf); free(w->ph); free(w->uh);
    free(w->dir_v); free(w->dir_w); free(w->kind_v); free(w->kind_w); free(w->N);
    free(w->xs); free(w->xs_prev); free(w->aa); free(w->fidx); free(w->iters); free(w->hist);
    memset(w, 0, sizeof *w);
}
