/* The table of temporaries (zermelo/tempfiles.h). A slot is filled before
 * its flag is set and the flag cleared before the slot is reused, with a
 * signal fence between, so that a handler running at any instant sees
 * either no path or a whole one. Registration is by the writing thread;
 * the table is not meant for concurrent writers from many threads (a
 * command writes its outputs one after the other).
 * SPDX-License-Identifier: MIT */
#include "zermelo/tempfiles.h"

#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

static char paths[ZM_TEMP_MAX][ZM_TEMP_PATH];
static volatile sig_atomic_t used[ZM_TEMP_MAX];

int zm_temp_register(const char *path)
{
    if (!path)
        return -1;
    size_t n = strlen(path);
    if (n >= ZM_TEMP_PATH)
        return -1;
    for (int k = 0; k < ZM_TEMP_MAX; k++) {
        if (used[k])
            continue;
        memcpy(paths[k], path, n + 1);
        atomic_signal_fence(memory_order_seq_cst);
        used[k] = 1;
        return k;
    }
    return -1;
}

void zm_temp_unregister(int slot)
{
    if (slot < 0 || slot >= ZM_TEMP_MAX)
        return;
    used[slot] = 0;
    atomic_signal_fence(memory_order_seq_cst);
}

void zm_temp_remove_all(void)
{
    for (int k = 0; k < ZM_TEMP_MAX; k++)
        if (used[k])
            unlink(paths[k]);
}
