/* Growable output buffer of the codec. */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

int gx_buf_reserve(gx_buf *b, size_t extra)
{
    if (b->len + extra + 1 <= b->cap) return 0;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + extra + 1) cap *= 2;
    char *p = realloc(b->data, cap);
    if (!p) return -1;
    b->data = p;
    b->cap = cap;
    return 0;
}

int gx_buf_append(gx_buf *b, const char *s, size_t n)
{
    if (gx_buf_reserve(b, n)) return -1;
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
    return 0;
}

void gx_buf_free(gx_buf *b)
{
    free(b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}
