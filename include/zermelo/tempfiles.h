/* Temporary files the library is writing (a route file or a synthetic
 * forecast before it is renamed into place), kept in a fixed table so that a
 * program's signal handler can remove them: a killed command leaves no
 * hidden ".NAME...tmp" file behind.
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TEMPFILES_H
#define ZERMELO_TEMPFILES_H

#ifdef __cplusplus
extern "C" {
#endif

#define ZM_TEMP_MAX 32      /* temporaries registered at once */
#define ZM_TEMP_PATH 4352   /* longest path kept, with its terminator */

/* Registers path (copied) as a temporary that exists or is about to be
 * created. Returns its slot (>= 0), or -1 when the table is full or the path
 * too long (the file is then simply not removed by a signal). */
int zm_temp_register(const char *path);

/* Forgets slot (after the file was renamed into place or removed); -1 is
 * ignored. */
void zm_temp_unregister(int slot);

/* Unlinks every registered temporary. Async-signal-safe (unlink(2) on the
 * table's fixed buffers only): for a SIGINT/SIGTERM handler. */
void zm_temp_remove_all(void);

#ifdef __cplusplus
}
#endif
#endif
