/* Guarded reading of untrusted forecast files (not installed; not API).
 *
 * The libraries underneath (ecCodes, netCDF-C, HDF5) can crash, loop or
 * exhaust memory on a damaged file. zm_read_guarded therefore runs the
 * reader (zm_read_netcdf or zm_read_grib) in a child process, forked from a
 * fresh thread, with a time limit (the parent kills it past the limit) and
 * a memory limit (RLIMIT_AS; not under AddressSanitizer, which reserves
 * terabytes of address space), and receives the fields' descriptions,
 * warnings and error through a pipe; the values it copies straight out of
 * the child's memory (process_vm_readv, field after field, the child
 * releasing each one copied), or, where the system refuses that (seccomp,
 * Yama's ptrace_scope 2 or 3), through the pipe too. The parent never calls
 * the libraries on the file; the child's answer is checked (sizes, magic
 * numbers; an address the child does not have is a garbled answer). A child
 * that dies by a signal, exits without sending a complete answer, passes
 * its time or memory limit, or fails an ecCodes assertion gives ZM_EDAMAGED
 * with "FILE is damaged: the reader crashed (signal 11, Segmentation
 * fault)" / "hung (no answer within T s)" / "ran out of memory (limit M MB)".
 *
 * Contract:
 * - POSIX (fork, pipe, socketpair, poll, waitpid, setrlimit) and, on Linux,
 *   process_vm_readv (elsewhere the values come through the pipe); no
 *   printing.
 * - The child is forked from a thread created for the purpose, so that an
 *   OpenMP pool of the calling thread does not hang the child's OpenMP
 *   (libgomp is not fork-safe in the thread that owns a pool). The child
 *   ends with _exit: no atexit handlers, stdio flushes or leak checks run.
 * - Do not call it while other threads of the process use netCDF, HDF5 or
 *   ecCodes (a lock held at fork time would stay held in the child).
 * - Cost: one fork (about 3 ms) and one copy of the values into fresh
 *   memory: for the demo forecast's 169 MB 0.03-0.04 s more than reading in
 *   this process, 0.06-0.4 s more through the pipe (measured on the
 *   project's shared 2-core VM, whose speed varies with its load).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_FILE_GUARD_H
#define ZERMELO_FILE_GUARD_H

#include <stddef.h>

#include "zermelo/forecast.h"

/* Limits of a guarded run. timeout_s <= 0: 60 s plus 0.1 s per MB of the
 * file; memory_mb <= 0: three quarters of the machine's memory (added to
 * the address space the process already has). */
typedef struct zm_guard_limits {
    double timeout_s;
    double memory_mb;
} zm_guard_limits;

/* A forecast file reader: zm_read_netcdf or zm_read_grib (weather_internal.h). */
typedef int (*zm_field_reader)(const char *path, const zm_forecast_options *opt,
                               zm_field **fields, int *nfields, zm_warnings *warn, zm_error *err);

/* read(path, ...) in a guarded child (see above); uses_hdf5: the reader
 * goes through HDF5, whose error printing is silenced in the child. The
 * guard is handed the reader rather than naming it, so that the readers,
 * which report internal failures through zm_guard_child_fail, and the guard
 * do not call each other. With guarding off (zm_forecast_set_guard), the
 * reader runs in this process. */
int zm_read_guarded(zm_field_reader read, int uses_hdf5, const char *path,
                    const zm_forecast_options *opt, zm_field **fields, int *nfields,
                    zm_warnings *warn, zm_error *err);

/* The guard itself, for any function: fn(arg, fd) runs in the child and
 * writes its answer to fd; the parent reads it with zm_guard_recv and ends
 * with zm_guard_end, which reports how the child ended. */
typedef struct zm_guard {
    int pid, fd;
    double deadline; /* monotonic seconds */
    double timeout_s, memory_mb;
    const char *path;
    int failed; /* ZM_EDAMAGED already reported */
} zm_guard;

int zm_guard_start(zm_guard *g, const char *path, const zm_guard_limits *lim,
                   int (*fn)(void *arg, int fd), void *arg, zm_error *err);
/* Exactly n bytes of the child's answer, ZM_OK; or, when the child dies,
 * hangs or stops short, ZM_EDAMAGED with the message (the child is then
 * killed and reaped). */
int zm_guard_recv(zm_guard *g, void *buf, size_t n, zm_error *err);
/* Reaps the child: ZM_OK if it exited with status 0 after its answer, else
 * ZM_EDAMAGED with the message (unless already reported). */
int zm_guard_end(zm_guard *g, zm_error *err);

/* In a guarded child: sends "the reader failed an internal check: msg" as
 * the answer and ends the child (ecCodes' assertion handler). Outside a
 * child: returns 0 and does nothing. */
int zm_guard_child_fail(const char *msg);

/* How zm_read_guarded's parent gets the fields' values: 1 (the default)
 * copied out of the child's memory (process_vm_readv) where the system
 * allows it, else through the pipe; 0 always through the pipe (for tests). */
void zm_guard_set_remote_copy(int enabled);
/* Bytes of values the last zm_read_guarded received through the pipe and
 * copied out of the child's memory (for tests and measurements). */
void zm_guard_last_values(size_t *by_pipe, size_t *copied);

/* How many files zm_read_files reads at once, each in its own guarded
 * child (threads of the caller wait for them): n, or with n <= 0 (the
 * default) as many as processors online, in either case at most
 * ZM_GUARD_MAX_CHILDREN (each child holds one file's values until the
 * parent has copied them: the memory of the children grows with n). Set
 * before reading, not while another thread reads (tests, benchmarks). The
 * fields, warnings and error do not depend on it. */
#define ZM_GUARD_MAX_CHILDREN 2
void zm_guard_set_children(int n);
/* The number of children zm_read_files uses for nfiles files: 1 with
 * guarding off (the readers then run in this process, one at a time). */
int zm_guard_children(int nfiles);

/* The limits and the switch of zm_read_guarded (zm_forecast_set_guard). */
void zm_guard_get(int *enabled, zm_guard_limits *lim);

#endif
