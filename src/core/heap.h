/* A binary min-heap of (key, node) pairs for the grid searches (the route
 * search, the sea path): push grows the array by doubling, pop returns the
 * smallest key. Internal to the library.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_CORE_HEAP_H
#define ZERMELO_CORE_HEAP_H

#include <stdlib.h>

typedef struct zm_heap_item {
    double key;
    int node;
} zm_heap_item;

typedef struct zm_heap {
    zm_heap_item *a;
    size_t n, cap;
} zm_heap; /* {NULL, 0, 0} is empty; free(h.a) when done */

/* 0, or -1 when out of memory (the heap is unchanged). */
static inline int zm_heap_push(zm_heap *h, double key, int node)
{
    if (h->n == h->cap) {
        size_t cap = h->cap ? 2 * h->cap : 1024;
        zm_heap_item *a = realloc(h->a, cap * sizeof *a);
        if (!a)
            return -1;
        h->a = a;
        h->cap = cap;
    }
    size_t k = h->n++;
    while (k > 0 && h->a[(k - 1) / 2].key > key) {
        h->a[k] = h->a[(k - 1) / 2];
        k = (k - 1) / 2;
    }
    h->a[k].key = key;
    h->a[k].node = node;
    return 0;
}

/* The item of smallest key; the heap must not be empty. */
static inline zm_heap_item zm_heap_pop(zm_heap *h)
{
    zm_heap_item top = h->a[0], last = h->a[--h->n];
    size_t k = 0;
    for (;;) {
        size_t c = 2 * k + 1;
        if (c >= h->n)
            break;
        if (c + 1 < h->n && h->a[c + 1].key < h->a[c].key)
            c++;
        if (h->a[c].key >= last.key)
            break;
        h->a[k] = h->a[c];
        k = c;
    }
    if (h->n > 0)
        h->a[k] = last;
    return top;
}

#endif
