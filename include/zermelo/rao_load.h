/* The ship's RAO table, from its file to the physics' table: read by the
 * formats layer (zermelo/rao_file.h), built by the physics
 * (zm_rao_table_create, zermelo/seakeeping.h). Above both, so in routing.
 * Layer: routing
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_RAO_LOAD_H
#define ZERMELO_RAO_LOAD_H

#include "zermelo/error.h"
#include "zermelo/seakeeping.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads an RAO table file (layout: zermelo/rao_file.h) into a table.
 * Errors (ZM_EIO, ZM_EPARSE, ZM_ENOMEM) name the file, line and item; a
 * value the table cannot take is the file's fault (ZM_EPARSE). *out is NULL
 * on error; else owned by the caller (zm_rao_table_destroy). */
int zm_rao_table_load(const char *path, zm_rao_table **out, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
