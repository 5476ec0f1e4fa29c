/* The response models' file store (src/formats/response_cache.c): images
 * (bytes, made and checked by zm_response_encode/zm_response_decode of
 * zermelo/response.h) kept one file per set in a directory, named by the
 * set's key, written atomically, read back whole, pruned to a size. What a
 * file holds is not looked at here; building or reading a set of models
 * through the store is zermelo/model_cache.h's.
 * Layer: formats
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_RESPONSE_CACHE_H
#define ZERMELO_RESPONSE_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ZM_RESPONSE_CACHE_ABSENT 1 /* zm_response_file_read: no such file (not an error) */

/* The cache files of a directory take at most this many bytes (about 34
 * sets of five models): after a save, the least recently used files
 * (response-*.zmr; a file read back counts as used) are removed. */
#define ZM_RESPONSE_CACHE_MAX_BYTES ((uint64_t)512 << 20)

/* The file of the set with this key (zm_response_cache_key's 16 hex
 * digits) in directory dir, "<dir>/response-<key>.zmr", into path[cap].
 * ZM_EINVAL naming dir when it does not fit. */
int zm_response_file_path(const char *dir, const char *key, char *path, size_t cap, zm_error *err);

/* Writes bytes[0..len-1] to path atomically (temporary file, fsync,
 * rename: a reader never sees a partial file). ZM_EIO naming path and the
 * reason when it cannot be written; nothing is left behind then. */
int zm_response_file_write(const char *path, const unsigned char *bytes, size_t len, zm_error *err);

/* Reads the whole file path into *bytes (malloc'ed, the caller frees it)
 * of *len bytes. ZM_RESPONSE_CACHE_ABSENT (positive) when there is no such
 * file; ZM_EPARSE naming path when it is not a regular file or larger than
 * any image (1 GiB); ZM_EIO when it cannot be read; ZM_ENOMEM. On any
 * outcome but ZM_OK *bytes is NULL. */
int zm_response_file_read(const char *path, unsigned char **bytes, size_t *len, zm_error *err);

/* Marks path as just used (its modification time: the last to be pruned);
 * a failure only ages it. */
void zm_response_file_touch(const char *path);

/* Removes the least recently used cache files (response-*.zmr, by
 * modification time) of dir until they take at most max_bytes, never keep
 * (the file just written). Returns how many were removed; files it cannot
 * stat or remove are left. */
int zm_response_file_prune(const char *dir, const char *keep, uint64_t max_bytes);

#ifdef __cplusplus
}
#endif
#endif
