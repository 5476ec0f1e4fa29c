/* The memory of a forecast field (zm_field, weather_internal.h): its value
 * block, on huge pages when large, and its release. Apart from forecast.c
 * so that the readers and the guarded reader, which fill fields, and the
 * container, which calls them, do not call each other for it.
 * SPDX-License-Identifier: MIT */
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>

#include "weather_internal.h"

/* Asks for transparent huge pages in the 2 MB-aligned interior of a block
 * of 8 MB or more (weather_internal.h, zm_field_data_alloc). */
void zm_field_advise_huge(void *p, size_t bytes)
{
#ifdef MADV_HUGEPAGE
    const size_t huge = (size_t)2 << 20;
    if (p && bytes >= 4 * huge) {
        uintptr_t a = ((uintptr_t)p + huge - 1) & ~(uintptr_t)(huge - 1);
        uintptr_t z = ((uintptr_t)p + bytes) & ~(uintptr_t)(huge - 1);
        if (z > a)
            madvise((void *)a, z - a, MADV_HUGEPAGE);
    }
#else
    (void)p, (void)bytes;
#endif
}

void *zm_field_data_alloc(size_t bytes)
{
#ifdef MADV_HUGEPAGE
    /* a big block on whole huge pages: no 4 kB pages at its ends (up to
     * 2 MB of the last huge page unused) */
    const size_t huge = (size_t)2 << 20;
    if (bytes >= 4 * huge && bytes <= SIZE_MAX - huge) {
        size_t whole = (bytes + huge - 1) / huge * huge;
        void *p = NULL;
        if (posix_memalign(&p, huge, whole) == 0) {
            madvise(p, whole, MADV_HUGEPAGE);
            return p;
        }
        return NULL;
    }
#endif
    void *p = malloc(bytes);
    zm_field_advise_huge(p, bytes);
    return p;
}

void zm_field_free(zm_field *f)
{
    if (!f)
        return;
    free(f->time_s);
    free(f->data);
    f->time_s = NULL;
    f->data = NULL;
}
