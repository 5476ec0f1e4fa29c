/* Guarded reading of untrusted forecast files: the reader in a forked
 * child with a time and a memory limit (file_guard.h).
 * SPDX-License-Identifier: MIT */
/* process_vm_readv (Linux): the fields' values copied out of the child */
#define _GNU_SOURCE 1
#include "file_guard.h"

#include "weather_internal.h"

#include "../core/fork_thread.h"

#include <errno.h>
#include <hdf5.h>
#include <malloc.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <fcntl.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ZM_GUARD_NO_RLIMIT 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define ZM_GUARD_NO_RLIMIT 1
#endif
#endif

#define MAGIC_ANSWER 0x5a4d4731u /* "ZMG1" */
#define MAGIC_FAIL 0x5a4d4746u   /* "ZMGF" */
#define MAGIC_END 0x5a4d4745u    /* "ZMGE" */

/* Settings of zm_read_guarded (zm_forecast_set_guard); set before any
 * reading, not while another thread reads. */
static int guard_on = 1;
static zm_guard_limits guard_lim = {0.0, 0.0};

void zm_forecast_set_guard(int enabled, double timeout_s, double memory_mb)
{
    guard_on = enabled != 0;
    guard_lim.timeout_s = timeout_s;
    guard_lim.memory_mb = memory_mb;
}

/* zm_guard_set_children's setting (0: as many as processors online, at
 * most ZM_GUARD_MAX_CHILDREN). */
static int guard_children;

void zm_guard_set_children(int n)
{
    guard_children = n < 0 ? 0 : n;
}

int zm_guard_children(int nfiles)
{
    int n = guard_children;
    if (n <= 0) {
        long online = sysconf(_SC_NPROCESSORS_ONLN);
        n = online > 1 ? (int)online : 1;
    }
    n = n > ZM_GUARD_MAX_CHILDREN ? ZM_GUARD_MAX_CHILDREN : n;
    n = n > nfiles ? nfiles : n;
    return guard_on && n > 1 ? n : 1;
}

void zm_guard_get(int *enabled, zm_guard_limits *lim)
{
    if (enabled)
        *enabled = guard_on;
    if (lim)
        *lim = guard_lim;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the parent's guard descriptors ------------------------------------ */

/* Guarded reads may run in several threads at once (zm_read_files reads
 * files on several children): a child forked for one read would inherit
 * the pipes and sockets of the others, and a child or parent waiting for
 * the other end to close (an end of file, the sign that a child died or the
 * parent gave up) would wait for the unrelated child too. So every such
 * descriptor is created, and closed, under fd_lock, noted with its owner
 * (the guard's arg), and the forks happen under the same lock: a child
 * closes the descriptors of every other owner first (child_main). */
#define MAX_GUARD_FDS 64
static pthread_mutex_t fd_lock = PTHREAD_MUTEX_INITIALIZER;
static struct {
    int fd;
    const void *owner;
} guard_fds[MAX_GUARD_FDS];
static int n_guard_fds;

/* pipe (sock 0) or socketpair (sock 1) into fds, noted for owner; the
 * caller holds fd_lock. 0, or -1 with errno. */
static int open_pair_locked(int sock, int fds[2], const void *owner)
{
    if (n_guard_fds + 2 > MAX_GUARD_FDS) {
        errno = EMFILE;
        return -1;
    }
    int r = sock ? socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) : pipe(fds);
    if (r != 0)
        return -1;
    for (int k = 0; k < 2; k++) {
        guard_fds[n_guard_fds].fd = fds[k];
        guard_fds[n_guard_fds++].owner = owner;
    }
    return 0;
}

static void close_locked(int *fd)
{
    if (*fd < 0)
        return;
    for (int k = 0; k < n_guard_fds; k++)
        if (guard_fds[k].fd == *fd) {
            guard_fds[k] = guard_fds[--n_guard_fds];
            break;
        }
    close(*fd);
    *fd = -1;
}

/* Closes a guard descriptor (and forgets it): *fd becomes -1. */
static void close_guard_fd(int *fd)
{
    if (*fd < 0)
        return;
    pthread_mutex_lock(&fd_lock);
    close_locked(fd);
    pthread_mutex_unlock(&fd_lock);
}

/* ---- the child --------------------------------------------------------- */

static int child_fd = -1; /* the answer pipe, in a guarded child only */

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* The head of every answer. */
typedef struct head {
    uint32_t magic;
    int32_t rc, nfields, pad;
    zm_error err;
    zm_warnings warn;
} head;

int zm_guard_child_fail(const char *msg)
{
    if (child_fd < 0)
        return 0;
    static head h; /* static: no stack or heap use in a failing library */
    memset(&h, 0, sizeof h);
    h.magic = MAGIC_FAIL;
    h.rc = ZM_EDAMAGED;
    zm_error_set(&h.err, ZM_EDAMAGED, "the reader failed an internal check: %s",
                 msg ? msg : "(no message)");
    write_all(child_fd, &h, sizeof h);
    _exit(0);
}

typedef struct start_job {
    const zm_guard_limits *lim;
    int (*fn)(void *arg, int fd);
    void *arg;
    int fds[2];
} start_job;

/* The child (forked by zm_fork_from_thread: its only thread owns no OpenMP
 * pool). Does not return. */
static void child_main(void *arg)
{
    start_job *j = arg;
    /* the other guarded reads' descriptors (the table as it was at the
     * fork; its lock is not taken here: the forking thread holds it) */
    for (int k = 0; k < n_guard_fds; k++)
        if (guard_fds[k].owner != j->arg)
            close(guard_fds[k].fd);
    close(j->fds[0]);
    child_fd = j->fds[1];
    signal(SIGPIPE, SIG_IGN); /* a parent gone: write fails, the child ends */
    struct rlimit core = {0, 0}; /* a damaged file's crash leaves no core */
    setrlimit(RLIMIT_CORE, &core);
#ifndef ZM_GUARD_NO_RLIMIT
    if (j->lim->memory_mb > 0) {
        /* the address space already mapped (libraries, thread stacks) plus
         * the allowance */
        unsigned long long vm_pages = 0;
        FILE *f = fopen("/proc/self/statm", "r");
        if (f) {
            if (fscanf(f, "%llu", &vm_pages) != 1)
                vm_pages = 0;
            fclose(f);
        }
        double lim = (double)vm_pages * (double)sysconf(_SC_PAGESIZE) +
                     j->lim->memory_mb * 1048576.0;
        struct rlimit as = {(rlim_t)lim, (rlim_t)lim};
        setrlimit(RLIMIT_AS, &as);
    }
#endif
    int rc = j->fn(j->arg, child_fd);
    _exit(rc == 0 ? 0 : 1);
}

/* ---- the parent -------------------------------------------------------- */

static double default_timeout_s(const char *path)
{
    struct stat sb;
    double mb = path && stat(path, &sb) == 0 ? (double)sb.st_size / 1048576.0 : 0.0;
    return 60.0 + 0.1 * mb;
}

static double default_memory_mb(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || size <= 0)
        return 0.0; /* unknown: no limit */
    return 0.75 * (double)pages * (double)size / 1048576.0;
}

int zm_guard_start(zm_guard *g, const char *path, const zm_guard_limits *lim,
                   int (*fn)(void *arg, int fd), void *arg, zm_error *err)
{
    memset(g, 0, sizeof *g);
    g->pid = -1;
    g->fd = -1;
    g->path = path;
    g->timeout_s = lim && lim->timeout_s > 0 ? lim->timeout_s : default_timeout_s(path);
    g->memory_mb = lim && lim->memory_mb > 0 ? lim->memory_mb : default_memory_mb();
    zm_guard_limits eff = {g->timeout_s, g->memory_mb};
    start_job j = {&eff, fn, arg, {-1, -1}};
    pthread_mutex_lock(&fd_lock);
    if (open_pair_locked(0, j.fds, arg) != 0) {
        int e = errno;
        pthread_mutex_unlock(&fd_lock);
        return zm_error_set(err, ZM_EIO, "%s: cannot start the guarded reader: pipe: %s", path,
                            strerror(e));
    }
    int e = 0;
    pid_t pid = zm_fork_from_thread(child_main, &j, &e);
    if (pid < 0) {
        close_locked(&j.fds[0]);
        close_locked(&j.fds[1]);
        pthread_mutex_unlock(&fd_lock);
        return zm_error_set(err, ZM_EIO, "%s: cannot start the guarded reader: %s", path,
                            strerror(e));
    }
    close_locked(&j.fds[1]);
    pthread_mutex_unlock(&fd_lock);
#ifdef F_SETPIPE_SZ
    fcntl(j.fds[0], F_SETPIPE_SZ, 1 << 20); /* fewer round trips; best effort */
#endif
    g->pid = pid;
    g->fd = j.fds[0];
    g->deadline = now_s() + g->timeout_s;
    return ZM_OK;
}

/* Waits for the child (killing it first when kill_it) and describes how it
 * ended: ZM_OK for exit status 0, else ZM_EDAMAGED with the message. */
static int reap(zm_guard *g, int kill_it, int timed_out, zm_error *err)
{
    if (g->pid <= 0)
        return ZM_OK;
    if (kill_it)
        kill(g->pid, SIGKILL);
    int st = 0;
    while (waitpid(g->pid, &st, 0) < 0 && errno == EINTR) {
    }
    g->pid = -1;
    close_guard_fd(&g->fd);
    if (g->failed)
        return ZM_EDAMAGED;
    if (timed_out) {
        g->failed = 1;
        return zm_error_set(err, ZM_EDAMAGED,
                            "%s is damaged: the reader hung (no answer within %.0f s)", g->path,
                            g->timeout_s);
    }
    if (WIFSIGNALED(st)) {
        g->failed = 1;
        int sig = WTERMSIG(st);
        return zm_error_set(err, ZM_EDAMAGED,
                            "%s is damaged: the reader crashed (signal %d, %s)%s", g->path, sig,
                            strsignal(sig),
                            sig == SIGKILL ? " (killed: out of memory?)" : "");
    }
    if (WIFEXITED(st) && WEXITSTATUS(st) != 0) {
        g->failed = 1;
        return zm_error_set(err, ZM_EDAMAGED,
                            "%s is damaged: the reader crashed (exit status %d)", g->path,
                            WEXITSTATUS(st));
    }
    return ZM_OK;
}

/* The child closed its end or is gone before its answer was complete: how
 * it ended (reap), or, where it exited with status 0, "stopped before its
 * answer was complete"; ZM_EDAMAGED either way. */
static int stopped_short(zm_guard *g, zm_error *err)
{
    int rc = reap(g, 0, 0, err);
    if (rc != ZM_OK)
        return rc;
    g->failed = 1;
    return zm_error_set(err, ZM_EDAMAGED,
                        "%s is damaged: the reader stopped before its answer was complete",
                        g->path);
}

/* Waits until fd can be read (or poll fails otherwise than by a signal:
 * the read that follows tells) within the guard's deadline: 1; past the
 * deadline the child is killed and reaped: what reap says (ZM_EDAMAGED
 * "hung", or ZM_OK where it was already reaped). */
static int wait_readable(zm_guard *g, int fd, zm_error *err)
{
    for (;;) {
        double left = g->deadline - now_s();
        if (left <= 0)
            return reap(g, 1, 1, err);
        struct pollfd pf = {fd, POLLIN, 0};
        int ms = left > 1e6 ? 1000000000 : (int)(left * 1000.0) + 1;
        int r = poll(&pf, 1, ms);
        if ((r < 0 && errno == EINTR) || r == 0)
            continue; /* the deadline is checked above */
        return 1;
    }
}

int zm_guard_recv(zm_guard *g, void *buf, size_t n, zm_error *err)
{
    char *p = buf;
    while (n > 0) {
        if (g->fd < 0)
            return g->failed ? ZM_EDAMAGED
                             : zm_error_set(err, ZM_EDAMAGED, "%s is damaged: the reader "
                                                              "stopped",
                                            g->path);
        int rc = wait_readable(g, g->fd, err);
        if (rc != 1)
            return rc;
        ssize_t got = read(g->fd, p, n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0) /* the child closed its end: it ended, or is ending */
            return stopped_short(g, err);
        p += got;
        n -= (size_t)got;
    }
    return ZM_OK;
}

int zm_guard_end(zm_guard *g, zm_error *err)
{
    /* the answer is complete: the child is exiting; kill it if it lingers */
    if (g->pid > 0) {
        double until = now_s() + 5.0;
        int st = 0;
        pid_t w;
        while ((w = waitpid(g->pid, &st, WNOHANG)) == 0 && now_s() < until) {
            struct timespec ts = {0, 1000000};
            nanosleep(&ts, NULL);
        }
        if (w == g->pid) {
            g->pid = -1;
            close_guard_fd(&g->fd);
            if (WIFSIGNALED(st) || (WIFEXITED(st) && WEXITSTATUS(st) != 0)) {
                g->failed = 1;
                if (WIFSIGNALED(st))
                    return zm_error_set(err, ZM_EDAMAGED,
                                        "%s is damaged: the reader crashed (signal %d, %s)",
                                        g->path, WTERMSIG(st), strsignal(WTERMSIG(st)));
                return zm_error_set(err, ZM_EDAMAGED,
                                    "%s is damaged: the reader crashed (exit status %d)", g->path,
                                    WEXITSTATUS(st));
            }
            return ZM_OK;
        }
        return reap(g, 1, 0, err);
    }
    close_guard_fd(&g->fd);
    return g->failed ? ZM_EDAMAGED : ZM_OK;
}

/* ---- the forecast readers in the guard --------------------------------- */

/* The answer of the reader's child: the head; for each field its struct,
 * its times and the address of its values in the child; MAGIC_END. The
 * child then obeys command bytes on its own channel: CMD_FREE, release the
 * next field's values (the parent has copied them) and answer CMD_FREE;
 * CMD_PIPE, send the values of the fields not yet released through the
 * pipe, field after field, and end; anything else (CMD_DONE, or the
 * channel closed): end. The parent copies the values straight out of the
 * waiting child's memory with process_vm_readv (one copy, no pipe), field
 * after field, and has the child release each field before it copies the
 * next: the next copy then reuses those pages (on a virtual machine fresh
 * memory costs the host's page faults, more than the copy itself). Where
 * the system refuses process_vm_readv (a seccomp filter, Yama's
 * ptrace_scope 2 or 3, a kernel without it), it asks for CMD_PIPE. */
#define CMD_DONE 'D'
#define CMD_FREE 'F'
#define CMD_PIPE 'P'

/* Returns the pages of a field's values to the system (the child exits
 * without freeing them; the whole pages inside the block only, malloc's
 * own data lies outside). */
static void release_values(void *p, size_t bytes)
{
    long ps = sysconf(_SC_PAGESIZE);
    if (ps <= 0 || !p)
        return;
    uintptr_t a = ((uintptr_t)p + (uintptr_t)ps - 1) & ~((uintptr_t)ps - 1);
    uintptr_t z = ((uintptr_t)p + bytes) & ~((uintptr_t)ps - 1);
    if (z > a)
        madvise((void *)a, z - a, MADV_DONTNEED);
}

typedef struct read_job {
    zm_field_reader read;
    int uses_hdf5;
    const char *path;
    const zm_forecast_options *opt;
    int cmd[2]; /* socketpair: [0] the parent's end, [1] the child's */
} read_job;

/* Values a field holds: its rows' (forecast.h, zm_field_row), or the
 * whole grid's. */
static size_t held_values(const zm_field *f)
{
    return f->rows ? f->nvalues : (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon;
}

static int read_child(void *arg, int fd)
{
    const read_job *j = arg;
    close(j->cmd[0]);
    static head h;
    memset(&h, 0, sizeof h);
    zm_field *f = NULL;
    int n = 0;
    /* HDF5's error stack is per thread in its thread-safe builds, and
     * netCDF-C silenced it in the thread that first opened a file: silence
     * it in this one too, or HDF5 prints its traces on stderr */
    if (j->uses_hdf5)
        H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    /* malloc keeps what is freed in the child's heap rather than giving it
     * back (mmap'd blocks unmapped, the heap's top trimmed at each free):
     * the reader allocates and frees a message's values per field, and on a
     * virtual machine each fresh page costs a fault (5-10 us; page faults
     * were a sixth of a child's time on ECMWF ENS files, mostly in
     * decoding into a freshly mapped block). The child is short-lived and
     * ends with _exit: nothing is lost. */
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 16 << 20);
    int rc = j->read(j->path, j->opt, &f, &n, &h.warn, &h.err);
    h.magic = MAGIC_ANSWER;
    h.rc = rc;
    h.nfields = rc == ZM_OK ? n : 0;
    if (write_all(fd, &h, sizeof h))
        return 1;
    for (int k = 0; k < h.nfields; k++) {
        uint64_t at = (uint64_t)(uintptr_t)f[k].data;
        size_t nrows = f[k].rows ? (size_t)f[k].nt * (size_t)f[k].nlat : 0;
        if (write_all(fd, &f[k], sizeof f[k]) ||
            write_all(fd, f[k].time_s, (size_t)f[k].nt * sizeof *f[k].time_s) ||
            (nrows && write_all(fd, f[k].rows, nrows * sizeof *f[k].rows)) ||
            write_all(fd, &at, sizeof at))
            return 1;
    }
    uint32_t end = MAGIC_END;
    if (write_all(fd, &end, sizeof end))
        return 1;
    if (h.nfields == 0)
        return 0;
    for (int k = 0;;) {
        char cmd = 0;
        ssize_t r;
        while ((r = read(j->cmd[1], &cmd, 1)) < 0 && errno == EINTR) {
        }
        if (r == 1 && cmd == CMD_FREE && k < h.nfields) {
            release_values(f[k].data, held_values(&f[k]) * sizeof *f[k].data);
            k++;
            if (write_all(j->cmd[1], &cmd, 1))
                return 0; /* the parent is gone */
            continue;
        }
        if (r != 1 || cmd != CMD_PIPE)
            return 0; /* the parent has the values (or gave up) */
        for (; k < h.nfields; k++)
            if (write_all(fd, f[k].data, held_values(&f[k]) * sizeof *f[k].data))
                return 1;
        return 0;
    }
}

/* The switch of zm_guard_set_remote_copy, and how the last read's values
 * came (zm_guard_last_values). */
static int remote_copy = 1;
/* per thread: zm_read_files may read files in several threads at once */
static _Thread_local size_t last_by_pipe, last_copied;

void zm_guard_set_remote_copy(int enabled)
{
    remote_copy = enabled != 0;
}

void zm_guard_last_values(size_t *by_pipe, size_t *copied)
{
    if (by_pipe)
        *by_pipe = last_by_pipe;
    if (copied)
        *copied = last_copied;
}

/* Sends a command byte to the reader's child; with CMD_FREE, waits for
 * its answer (within the guard's deadline). ZM_OK, or ZM_EDAMAGED with how
 * the child ended. */
static int child_command(zm_guard *g, int sock, char cmd, zm_error *err)
{
    char back = 0;
    ssize_t r = send(sock, &cmd, 1, MSG_NOSIGNAL);
    while (r == 1 && cmd == CMD_FREE) {
        int rc = wait_readable(g, sock, err);
        if (rc != 1)
            return rc;
        while ((r = recv(sock, &back, 1, 0)) < 0 && errno == EINTR) {
        }
        if (r == 1 && back == CMD_FREE)
            return ZM_OK;
        r = -1;
    }
    if (r == 1)
        return ZM_OK;
    return stopped_short(g, err); /* the child is gone */
}

/* Copies n bytes at address at in the child into buf: ZM_OK; 1 if the
 * system does not let this process read the child's memory (then the pipe
 * must do); else ZM_EDAMAGED (the child gave an address it does not have,
 * or died). */
static int copy_from_child(zm_guard *g, uint64_t at, void *buf, size_t n, zm_error *err)
{
#ifndef __linux__
    (void)g, (void)at, (void)buf, (void)n, (void)err;
    return 1; /* no process_vm_readv: the pipe */
#endif
    char *p = buf;
    while (n > 0) {
        struct iovec mine = {p, n};
        struct iovec theirs = {(void *)(uintptr_t)at, n};
        ssize_t got = process_vm_readv(g->pid, &mine, 1, &theirs, 1, 0);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0 && (errno == EPERM || errno == EACCES || errno == ENOSYS))
            return 1;
        if (got < 0 && errno == ESRCH)
            return stopped_short(g, err);
        if (got <= 0) {
            g->failed = 1;
            return zm_error_set(err, ZM_EDAMAGED, "%s is damaged: the reader's answer is garbled",
                                g->path);
        }
        p += got;
        at += (uint64_t)got;
        n -= (size_t)got;
    }
    return ZM_OK;
}

/* A ragged field's nrows rows from the child, in order within its values
 * (zm_forecast_add_field checks the rest of the layout). */
static int recv_rows(zm_guard *g, zm_field *f, size_t nrows, const char *path, zm_error *err)
{
    int rc = zm_guard_recv(g, f->rows, nrows * sizeof *f->rows, err);
    size_t off = 0;
    int bad = 0;
    for (size_t q = 0; rc == ZM_OK && q < nrows && !bad; q++) {
        bad = f->rows[q].off != off || f->rows[q].n < 0 || f->rows[q].n > f->nlon;
        off += (size_t)f->rows[q].n;
    }
    if (rc == ZM_OK && (bad || off != f->nvalues)) {
        g->failed = 1;
        rc = zm_error_set(err, ZM_EDAMAGED, "%s is damaged: the reader's answer is garbled", path);
    }
    return rc;
}

/* Checks a field description received from the child (sizes it cannot
 * have filled: negative, a product that overflows, more values than the
 * grid) and allocates its arrays; *nrows: its rows (0 dense). */
static int alloc_received(zm_guard *g, zm_field *f, int ragged, size_t *nrows, const char *path,
                          zm_error *err)
{
    if (f->nt < 0 || f->nlat < 0 || f->nlon < 0 ||
        (f->nt > 0 && f->nlat > 0 && f->nlon > 0 &&
         (size_t)f->nlat * (size_t)f->nlon > SIZE_MAX / sizeof(float) / 2 / (size_t)f->nt) ||
        (ragged && f->nvalues > (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon)) {
        g->failed = 1;
        return zm_error_set(err, ZM_EDAMAGED, "%s is damaged: the reader's answer is garbled",
                            path);
    }
    size_t plane = (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon;
    *nrows = ragged ? (size_t)f->nt * (size_t)f->nlat : 0;
    size_t nv = ragged ? f->nvalues : plane;
    f->time_s = malloc(((size_t)f->nt + 1) * sizeof *f->time_s);
    f->data = zm_field_data_alloc((nv + 1) * sizeof *f->data);
    f->rows = ragged ? malloc((*nrows ? *nrows : 1) * sizeof *f->rows) : NULL;
    if (!f->time_s || !f->data || (ragged && !f->rows))
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    return ZM_OK;
}

static void free_fields(zm_field *f, int n)
{
    for (int k = 0; k < n; k++)
        zm_field_free(&f[k]);
    free(f);
}

int zm_read_guarded(zm_field_reader read, int uses_hdf5, const char *path,
                    const zm_forecast_options *opt,
                    zm_field **fields, int *nfields, zm_warnings *warn, zm_error *err)
{
    *fields = NULL;
    *nfields = 0;
    if (!guard_on)
        return read(path, opt, fields, nfields, warn, err);
    last_by_pipe = last_copied = 0;
    read_job j = {read, uses_hdf5, path, opt, {-1, -1}};
    pthread_mutex_lock(&fd_lock);
    int sp = open_pair_locked(1, j.cmd, &j), sp_errno = errno;
    pthread_mutex_unlock(&fd_lock);
    if (sp != 0)
        return zm_error_set(err, ZM_EIO, "%s: cannot start the guarded reader: socketpair: %s",
                            path, strerror(sp_errno));
    zm_guard g;
    int rc = zm_guard_start(&g, path, &guard_lim, read_child, &j, err);
    close_guard_fd(&j.cmd[1]);
    if (rc != ZM_OK) {
        close_guard_fd(&j.cmd[0]);
        return rc;
    }
    head *h = malloc(sizeof *h);
    uint64_t *at = NULL;
    if (!h) {
        reap(&g, 1, 0, NULL);
        close_guard_fd(&j.cmd[0]);
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    }
    zm_field *out = NULL;
    int got = 0;
    rc = zm_guard_recv(&g, h, sizeof *h, err);
    if (rc == ZM_OK && h->magic != MAGIC_ANSWER && h->magic != MAGIC_FAIL) {
        g.failed = 1;
        rc = zm_error_set(err, ZM_EDAMAGED, "%s is damaged: the reader's answer is garbled",
                          path);
    }
    if (rc == ZM_OK) {
        /* the child's warnings, as if the reader had run here */
        for (int k = 0; k < h->warn.count && k < ZM_MAX_WARNINGS; k++) {
            h->warn.text[k][ZM_WARNING_LEN - 1] = '\0';
            zm_warn(warn, "%s", h->warn.text[k]);
        }
        if (warn)
            warn->dropped += h->warn.dropped;
        h->err.msg[ZM_ERROR_MSG_LEN - 1] = '\0';
        if (h->magic == MAGIC_FAIL)
            rc = zm_error_set(err, ZM_EDAMAGED, "%s is damaged: %s", path, h->err.msg);
        else if (h->rc == ZM_ENOMEM && g.memory_mb > 0)
            rc = zm_error_set(err, ZM_EDAMAGED,
                              "%s is damaged or too large for this machine: the reader ran out "
                              "of memory (limit %.0f MB): %s",
                              path, g.memory_mb, h->err.msg);
        else if (h->rc != ZM_OK) {
            rc = h->rc;
            if (err) {
                err->code = h->rc;
                memcpy(err->msg, h->err.msg, sizeof err->msg);
            }
        }
    }
    if (rc == ZM_OK && h->nfields > 0) {
        out = calloc((size_t)h->nfields, sizeof *out);
        at = calloc((size_t)h->nfields, sizeof *at);
        if (!out || !at)
            rc = zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    }
    /* the fields' descriptions and times, and where their values are */
    for (int k = 0; rc == ZM_OK && k < h->nfields; k++) {
        zm_field *f = &out[k];
        rc = zm_guard_recv(&g, f, sizeof *f, err);
        int ragged = f->rows != NULL; /* (the child's addresses) */
        f->time_s = NULL;
        f->data = NULL;
        f->rows = NULL;
        if (rc != ZM_OK)
            break;
        got = k + 1;
        size_t nrows = 0;
        if ((rc = alloc_received(&g, f, ragged, &nrows, path, err)) != ZM_OK)
            break;
        rc = zm_guard_recv(&g, f->time_s, (size_t)f->nt * sizeof *f->time_s, err);
        if (rc == ZM_OK && ragged)
            rc = recv_rows(&g, f, nrows, path, err);
        if (rc == ZM_OK)
            rc = zm_guard_recv(&g, &at[k], sizeof at[k], err);
    }
    uint32_t end = 0;
    if (rc == ZM_OK && h->magic == MAGIC_ANSWER && h->rc == ZM_OK) {
        rc = zm_guard_recv(&g, &end, sizeof end, err);
        if (rc == ZM_OK && end != MAGIC_END) {
            g.failed = 1;
            rc = zm_error_set(err, ZM_EDAMAGED, "%s is damaged: the reader's answer is garbled",
                              path);
        }
    }
    /* the values: out of the waiting child's memory, each field released
     * there before the next is copied, or through the pipe */
    int by_pipe = !remote_copy, k = 0;
    for (; rc == ZM_OK && !by_pipe && k < got; k++) {
        size_t plane = held_values(&out[k]);
        int r = copy_from_child(&g, at[k], out[k].data, plane * sizeof *out[k].data, err);
        if (r == 1) {
            by_pipe = 1;
            break;
        }
        rc = r;
        if (rc == ZM_OK) {
            last_copied += plane * sizeof *out[k].data;
            if (k + 1 < got)
                rc = child_command(&g, j.cmd[0], CMD_FREE, err);
        }
    }
    if (rc == ZM_OK && got > 0)
        rc = child_command(&g, j.cmd[0], by_pipe ? CMD_PIPE : CMD_DONE, err);
    for (; rc == ZM_OK && by_pipe && k < got; k++) {
        size_t plane = held_values(&out[k]);
        rc = zm_guard_recv(&g, out[k].data, plane * sizeof *out[k].data, err);
        if (rc == ZM_OK)
            last_by_pipe += plane * sizeof *out[k].data;
    }
    close_guard_fd(&j.cmd[0]); /* a child still waiting for its command ends */
    free(h);
    free(at);
    if (rc != ZM_OK) {
        /* the reader's own error (the child is ending), or ours: close our
         * end first so that a child still writing stops */
        close_guard_fd(&g.fd);
        zm_guard_end(&g, NULL);
        free_fields(out, got);
        return rc;
    }
    if ((rc = zm_guard_end(&g, err)) != ZM_OK) {
        free_fields(out, got);
        return rc;
    }
    *fields = out;
    *nfields = got;
    return ZM_OK;
}
