/* Shared by the libFuzzer harnesses (fuzz/README.md): the readers take a
 * path, so each input is written to a file of this process first.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_FUZZ_COMMON_H
#define ZERMELO_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "zermelo/zermelo.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The input as the file "/dev/shm (or $TMPDIR)/zm-fuzz-PID.EXT"; its path. */
static inline const char *fuzz_file(const uint8_t *data, size_t size, const char *ext)
{
    static char path[256];
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/zm-fuzz-%ld.%s", dir ? dir : "/tmp", (long)getpid(), ext);
    FILE *f = fopen(path, "wb");
    if (!f)
        abort();
    if (size && fwrite(data, 1, size, f) != size)
        abort();
    fclose(f);
    return path;
}

#endif
