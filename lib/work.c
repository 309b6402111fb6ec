/* The solver's scratch memory: sized for the largest system seen, kept with
   the solution, so that repeated solves of same-size systems allocate nothing. */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

static int grow(void **p, size_t bytes)
{
    void *q = realloc(*p, bytes ? bytes : 1);
    if (!q) return -1;
    *p = q;
    return 0;
}

#define GROW(ptr, count) (grow((void **)&(ptr), (count) * sizeof *(ptr)))

int gx_work_reserve(struct gx_work *w, size_t n)
{
    if (w->cap >= n) return 0;
    size_t rows = 6 * n, q = 6 * (n + 1);
    gx_layout *L = &w->lay;
    if (GROW(L->off, n) || GROW(L->held, n) || GROW(L->stick_v, n) || GROW(L->stick_w, n) || GROW(L->ntr, n) ||
        GROW(L->nro, n) || GROW(L->e, rows) || GROW(w->held, n) || GROW(w->x, rows) || GROW(w->b, rows) ||
        GROW(w->r, rows) || GROW(w->tmp, rows) || GROW(w->tmp2, rows) || GROW(w->q, q) || GROW(w->af, q) ||
        GROW(w->dq, q) || GROW(w->q_before, q) || GROW(w->Pf, 3 * n) || GROW(w->Qf, 3 * n) ||
        GROW(w->dir_v, 3 * n) || GROW(w->dir_w, 3 * n) || GROW(w->kind_v, n) || GROW(w->kind_w, n) ||
        GROW(w->N, n) || GROW(w->xs, rows) || GROW(w->xs_prev, rows))
        return -1;
    w->cap = n;
    /* history is sized by iterations too: drop it, it regrows on demand */
    w->cap_iter = 0;
    return 0;
}

void gx_work_free(struct gx_work *w)
{
    if (!w) return;
    gx_layout *L = &w->lay;
    free(L->off); free(L->held); free(L->stick_v); free(L->stick_w); free(L->ntr); free(L->nro); free(L->e);
    gx_factor_free(&w->fac);
    free(w->held); free(w->x); free(w->b); free(w->r); free(w->tmp); free(w->tmp2); free(w->hbuf);
    free(w->q); free(w->af); free(w->dq); free(w->q_before); free(w->Pf); free(w->Qf);
    free(w->dir_v); free(w->dir_w); free(w->kind_v); free(w->kind_w); free(w->N);
    free(w->xs); free(w->xs_prev); free(w->aa); free(w->fidx); free(w->iters); free(w->hist);
    memset(w, 0, sizeof *w);
}
