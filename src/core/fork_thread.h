/* Forking a child process from a thread of its own, for the library's
 * guarded children: the forecast reader's guard (weather/file_guard.c) and
 * GMT's figures (report/gmt_run.c). Private to the library.
 * SPDX-License-Identifier: MIT */
#ifndef ZM_CORE_FORK_THREAD_H
#define ZM_CORE_FORK_THREAD_H

#include <sys/types.h>

/* Forks from a new thread of this process and waits for that thread to
 * end: the child's only thread then owns no OpenMP pool, so OpenMP starts
 * afresh in the child (libgomp hangs in a child forked by a thread whose
 * pool threads did not survive the fork). The child runs child(arg), which
 * must not return (it ends with _exit; if it returned, the child would end
 * with _exit(127)). Returns the child's process id in the parent and sets
 * *err_no to 0, or returns -1 and sets *err_no to the error: that of
 * pthread_create, or fork's errno. */
pid_t zm_fork_from_thread(void (*child)(void *arg), void *arg, int *err_no);

#endif
