/* Output files of the formats layer (internal, not API): a file replaced
 * atomically (temporary in the same directory, fsync, rename), and the
 * escaping of XML text that the GPX and RTZ writers share.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ATOMIC_FILE_H
#define ZERMELO_ATOMIC_FILE_H

#include <stdio.h>

#include "zermelo/error.h"

typedef struct zm_atomic_file {
    FILE *f;          /* write here between open and commit/abort */
    char *path;       /* final name */
    char *tmp;        /* temporary name, in path's directory */
    int slot;         /* its slot in the table of temporaries (zermelo/tempfiles.h) */
} zm_atomic_file;

/* Creates the temporary file beside path (mode 0666 less the umask, as a
 * plain fopen would). ZM_EIO naming path and the system's reason when the
 * directory does not exist or cannot be written; ZM_ENOMEM. On failure
 * nothing is left and af needs no abort. */
int zm_atomic_open(zm_atomic_file *af, const char *path, zm_error *err);

/* Whether a file can be created at path, before any work is done: not a
 * directory, in a directory that exists and that this process may create
 * files in. ZM_EINVAL (path names a directory) or ZM_EIO naming path, the
 * directory and the system's reason. */
int zm_atomic_check_path(const char *path, zm_error *err);

/* Flushes, checks the stream for earlier write errors, fsyncs, closes and
 * renames the temporary over path, then fsyncs the directory. On any
 * failure the temporary is removed, path is untouched, and ZM_EIO names
 * path and the reason. af is released either way. */
int zm_atomic_commit(zm_atomic_file *af, zm_error *err);

/* The two halves of zm_atomic_commit, for writing a set of files all or
 * nothing (zm_write_routes): finish flushes, checks, fsyncs and closes the
 * temporary, which stays (on failure it is removed, af released and ZM_EIO
 * returned); then either rename puts it in place (af released either way;
 * ZM_EIO naming path if the rename fails, the temporary removed) or abort
 * removes it. */
int zm_atomic_finish(zm_atomic_file *af, zm_error *err);
int zm_atomic_rename(zm_atomic_file *af, zm_error *err);

/* Closes and removes the temporary; path is untouched. NULL-safe and safe
 * after a failed open. */
void zm_atomic_abort(zm_atomic_file *af);

/* Writes s with XML's five special characters as entities and tab, newline
 * and carriage return as character references (valid in text and in quoted
 * attributes); other control characters, which XML 1.0 forbids, become '?'. */
void zm_fput_xml(FILE *f, const char *s);

#endif
