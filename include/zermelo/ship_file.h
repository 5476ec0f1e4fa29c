/* Ship description files (INI, keys in ships/README.md): read into the
 * plain zm_ship of zermelo/ship.h, and the audit's calibrated corrections
 * written back into a copy of the file.
 * Layer: formats
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SHIP_FILE_H
#define ZERMELO_SHIP_FILE_H

#include "zermelo/error.h"
#include "zermelo/ship.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads a ship file. On error returns ZM_EIO/ZM_EPARSE/ZM_ERANGE with a
 * message naming the file, line and key; implausible but possible values
 * produce warnings. *out is owned by the caller (zm_ship_destroy). */
int zm_ship_load(const char *path, zm_ship **out, zm_warnings *warn, zm_error *err);

/* Writes a copy of the ship file src_path to dst_path (atomically; never
 * the same file) with its [corrections] section replaced by c (or added at
 * the end), the rest of the text unchanged (`zermelo audit --calibrate`). ZM_EINVAL when dst_path names
 * src_path; ZM_EIO naming the file otherwise. */
int zm_ship_write_corrected(const char *src_path, const char *dst_path, const zm_corrections *c,
                            const char *comment, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
