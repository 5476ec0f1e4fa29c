/* GMT figures in a child process: the session, its messages, the
 * temporary directory and the atomic copy to the figure's path
 * (gmt_run.h). Uses GMT's C API (Wessel et al. 2019; the GMT 6 API
 * documentation, "GMT_Create_Session", "GMT_Call_Module").
 * SPDX-License-Identifier: MIT */
#include "gmt_run.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio_ext.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gmt.h>

#include "../core/fork_thread.h"
#include "../formats/atomic_file.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---- the child --------------------------------------------------------- */

/* GMT's messages of the child's session: the last ones kept for an error. */
static char gmt_said[1024];

static int capture(FILE *fp, const char *msg)
{
    (void)fp;
    size_t have = strlen(gmt_said), add = strlen(msg);
    if (add >= sizeof gmt_said) {
        msg += add - (sizeof gmt_said - 1);
        add = sizeof gmt_said - 1;
    }
    if (have + add >= sizeof gmt_said) { /* keep the newest */
        size_t drop = have + add - (sizeof gmt_said - 1);
        memmove(gmt_said, gmt_said + drop, have - drop + 1);
        have -= drop;
    }
    memcpy(gmt_said + have, msg, add + 1);
    return 0;
}

/* The first error line GMT printed ("module [ERROR]: ..."), else its last
 * line, without the newline. */
static const char *last_said(char *buf, size_t n)
{
    const char *e = strstr(gmt_said, "[ERROR]");
    if (e) {
        while (e > gmt_said && e[-1] != '\n')
            e--;
        size_t k = strcspn(e, "\n");
        k = k < n - 1 ? k : n - 1;
        memcpy(buf, e, k);
        buf[k] = 0;
        return buf;
    }
    size_t len = strlen(gmt_said);
    while (len > 0 && (gmt_said[len - 1] == '\n' || gmt_said[len - 1] == ' '))
        len--;
    size_t start = len;
    while (start > 0 && gmt_said[start - 1] != '\n')
        start--;
    size_t k = len - start < n - 1 ? len - start : n - 1;
    memcpy(buf, gmt_said + start, k);
    buf[k] = 0;
    return k ? buf : "(GMT said nothing)";
}

int zm_gmt_call(void *api, zm_error *err, const char *module, const char *fmt, ...)
{
    char args[8192];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof args)
        return zm_error_set(err, ZM_EINVAL, "GMT %s: arguments longer than %zu bytes", module,
                            sizeof args - 1);
    gmt_said[0] = 0;
    int rc = GMT_Call_Module(api, module, GMT_MODULE_CMD, args);
    if (rc != GMT_NOERROR) {
        char line[400];
        return zm_error_set(err, ZM_EIO, "GMT %s failed (%d): %s", module, rc,
                            last_said(line, sizeof line));
    }
    return ZM_OK;
}

int zm_gmt_table(const char *name, const double *v, int n, int ncol, zm_error *err)
{
    FILE *f = fopen(name, "w");
    if (!f)
        return zm_error_set(err, ZM_EIO, "GMT data %s: %s", name, strerror(errno));
    for (int i = 0; i < n; i++) {
        int bad = 0;
        for (int c = 0; c < ncol; c++)
            bad |= !isfinite(v[(size_t)i * (size_t)ncol + (size_t)c]);
        if (bad) {
            fputs(">\n", f);
            continue;
        }
        for (int c = 0; c < ncol; c++)
            fprintf(f, c ? " %.10g" : "%.10g", v[(size_t)i * (size_t)ncol + (size_t)c]);
        fputc('\n', f);
    }
    if (fclose(f) != 0)
        return zm_error_set(err, ZM_EIO, "GMT data %s: %s", name, strerror(errno));
    return ZM_OK;
}

typedef struct child_job {
    const char *dir;
    zm_image_format fmt;
    const char *convert;
    zm_gmt_draw_fn fn;
    void *user;
    int fds[2];
} child_job;

static void report_and_exit(int fd, const zm_error *e)
{
    size_t len = strlen(e->msg);
    ssize_t w = write(fd, e->msg, len);
    (void)w;
    _exit(1);
}

static void child_main(void *arg)
{
    child_job *j = arg;
    close(j->fds[0]);
    /* what the parent had buffered is the parent's to write, not ours
     * again; GMT and Ghostscript print nothing on the caller's terminal
     * (GMT's messages are captured, below) */
    __fpurge(stdout);
    __fpurge(stderr);
    int null_fd = open("/dev/null", O_RDWR);
    if (null_fd >= 0) {
        dup2(null_fd, 1);
        dup2(null_fd, 2);
        if (null_fd > 2)
            close(null_fd);
    }
    if (null_fd >= 0) /* nothing read from the terminal either */
        dup2(1, 0);
    /* a process group of its own, Ghostscript (psconvert's child) in it:
     * zm_draw_abort_all ends them together */
    setpgid(0, 0);
    /* the caller's fatal-signal handling is the parent's, not ours */
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    signal(SIGPIPE, SIG_IGN);
    /* the same input, the same file: Ghostscript (run by GMT's end, in this
     * child) dates a PDF by SOURCE_DATE_EPOCH when it is set (the
     * Reproducible Builds convention, reproducible-builds.org/specs) */
    if (!getenv("SOURCE_DATE_EPOCH"))
        setenv("SOURCE_DATE_EPOCH", "0", 1);
    struct rlimit core = {0, 0};
    setrlimit(RLIMIT_CORE, &core);
    zm_error e = {0};
    /* GMT keeps its session files under GMT_TMPDIR and reads user settings
     * from GMT_USERDIR: both the private directory, so that concurrent
     * figures never share a session and a user's gmt.conf changes nothing;
     * Ghostscript's temporaries (TMPDIR) there too, removed with it. */
    if (chdir(j->dir) != 0 || setenv("GMT_TMPDIR", j->dir, 1) != 0 ||
        setenv("GMT_USERDIR", j->dir, 1) != 0 || setenv("TMPDIR", j->dir, 1) != 0) {
        zm_error_set(&e, ZM_EIO, "cannot enter %s: %s", j->dir, strerror(errno));
        report_and_exit(j->fds[1], &e);
    }
    void *api = GMT_Create_Session("zermelo", 2U, GMT_SESSION_NOEXIT, capture);
    if (!api) {
        zm_error_set(&e, ZM_EIO, "GMT could not start a session: %s", gmt_said);
        report_and_exit(j->fds[1], &e);
    }
    /* begin, then figure with the conversion's options: GMT 6.4 through
     * the API takes them from `figure` (those given to `begin` are not
     * passed on to psconvert at `end`) */
    int rc = zm_gmt_call(api, &e, "begin", "%s", "");
    if (rc == ZM_OK)
        rc = zm_gmt_call(api, &e, "figure", "fig %s %s", j->fmt == ZM_IMAGE_PDF ? "pdf" : "png",
                         j->convert);
    if (rc == ZM_OK)
        rc = j->fn(api, j->user, &e);
    if (rc == ZM_OK)
        rc = zm_gmt_call(api, &e, "end", "%s", "");
    GMT_Destroy_Session(api);
    if (rc != ZM_OK)
        report_and_exit(j->fds[1], &e);
    _exit(0);
}

/* ---- the parent -------------------------------------------------------- */

static void remove_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        struct dirent *e;
        char p[4096 + 256];
        while ((e = readdir(d)) != NULL) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
                continue;
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            struct stat sb;
            if (lstat(p, &sb) == 0 && S_ISDIR(sb.st_mode))
                remove_dir(p);
            else
                unlink(p);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* ---- the children being drawn, for a fatal-signal handler ------------- */

/* Each slot: the child's temporary directory (set before the fork) and its
 * process id (after it; 0 while there is none). */
#define LIVE_SLOTS 32
static char live_dir[LIVE_SLOTS][4096];
static volatile sig_atomic_t live_used[LIVE_SLOTS];
static volatile sig_atomic_t live_pid[LIVE_SLOTS];
static pthread_mutex_t live_lock = PTHREAD_MUTEX_INITIALIZER;

static int live_add(const char *dir)
{
    pthread_mutex_lock(&live_lock);
    int k = 0;
    while (k < LIVE_SLOTS && live_used[k])
        k++;
    if (k < LIVE_SLOTS) {
        snprintf(live_dir[k], sizeof live_dir[k], "%s", dir);
        live_pid[k] = 0;
        live_used[k] = 1;
    }
    pthread_mutex_unlock(&live_lock);
    return k < LIVE_SLOTS ? k : -1;
}

static void live_drop(int k)
{
    if (k < 0)
        return;
    pthread_mutex_lock(&live_lock);
    live_used[k] = 0;
    live_pid[k] = 0;
    pthread_mutex_unlock(&live_lock);
}

/* Linux's getdents64 record (getdents(2)). */
struct dirent64_rec {
    unsigned long long d_ino;
    long long d_off;
    unsigned short d_reclen;
    unsigned char d_type;
    char d_name[];
};

/* Removes directory fd's entries and, below depth 4, its subdirectories'
 * (GMT's session directory in the child's): only open, getdents64,
 * unlinkat, lseek and close, which a signal handler may call. Passes
 * until one finds nothing but "." and "..", at most 8. */
static void remove_below(int fd, int depth)
{
    char buf[4096] __attribute__((aligned(8)));
    for (int pass = 0; pass < 8; pass++) {
        int found = 0;
        lseek(fd, 0, SEEK_SET);
        for (;;) {
            long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (n <= 0)
                break;
            for (long off = 0; off < n;) {
                struct dirent64_rec *e = (struct dirent64_rec *)(void *)(buf + off);
                off += e->d_reclen;
                if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
                    continue;
                found = 1;
                if (unlinkat(fd, e->d_name, 0) == 0 || errno != EISDIR || depth >= 4)
                    continue;
                int sub = openat(fd, e->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
                if (sub >= 0) {
                    remove_below(sub, depth + 1);
                    close(sub);
                }
                unlinkat(fd, e->d_name, AT_REMOVEDIR);
            }
        }
        if (!found)
            break;
    }
}

void zm_draw_abort_all(void)
{
    int e = errno;
    for (int k = 0; k < LIVE_SLOTS; k++) {
        if (!live_used[k])
            continue;
        pid_t pid = (pid_t)live_pid[k];
        if (pid > 0) { /* the child and Ghostscript (its process group) */
            kill(-pid, SIGKILL);
            kill(pid, SIGKILL);
            while (waitpid(pid, NULL, 0) < 0 && errno == EINTR) {
            }
        }
        int fd = open(live_dir[k], O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (fd >= 0) {
            remove_below(fd, 0);
            close(fd);
        }
        rmdir(live_dir[k]);
        live_used[k] = 0;
    }
    errno = e;
}

int zm_gmt_start(zm_gmt_job *job, const char *path, const char *convert, zm_gmt_draw_fn fn,
                 void *user, zm_error *err)
{
    memset(job, 0, sizeof *job);
    job->pid = -1;
    job->fd = -1;
    job->slot = -1;
    int rc = zm_image_format_parse(path, &job->fmt, err);
    if (rc != ZM_OK)
        return rc;
    if ((rc = zm_draw_check_path(path, err)) != ZM_OK)
        return rc;
    if (strlen(path) >= sizeof job->path)
        return zm_error_set(err, ZM_EINVAL, "%.200s...: path too long", path);
    snprintf(job->path, sizeof job->path, "%s", path);
    const char *tmp = getenv("TMPDIR");
    snprintf(job->dir, sizeof job->dir, "%s/zermelo-draw-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(job->dir))
        return zm_error_set(err, ZM_EIO, "%s: cannot make a temporary directory for GMT: %s", path,
                            strerror(errno));
    job->slot = live_add(job->dir);
    if (!convert || !*convert)
        convert = ZM_GMT_CONVERT;
    if (strchr(convert, ' ')) {
        remove_dir(job->dir);
        live_drop(job->slot);
        return zm_error_set(err, ZM_EINVAL, "GMT figure options '%s' contain a space", convert);
    }
    child_job j = {job->dir, job->fmt, convert, fn, user, {-1, -1}};
    if (pipe(j.fds) != 0) {
        rc = zm_error_set(err, ZM_EIO, "%s: cannot start GMT: pipe: %s", path, strerror(errno));
        remove_dir(job->dir);
        live_drop(job->slot);
        return rc;
    }
    /* from a thread of its own (as the forecast reader's guard): the
     * child's only thread owns no OpenMP pool */
    int e = 0;
    pid_t pid = zm_fork_from_thread(child_main, &j, &e);
    close(j.fds[1]);
    if (pid < 0) {
        close(j.fds[0]);
        remove_dir(job->dir);
        live_drop(job->slot);
        return zm_error_set(err, ZM_EIO, "%s: cannot start GMT: %s", path, strerror(e));
    }
    job->pid = pid;
    job->fd = j.fds[0];
    if (job->slot >= 0)
        live_pid[job->slot] = pid;
    job->deadline_s = now_s() + ZM_GMT_TIMEOUT_S;
    return ZM_OK;
}

/* Copies the child's figure to the job's path, atomically. */
static int copy_figure(const zm_gmt_job *job, zm_error *err)
{
    char src[4096 + 16];
    snprintf(src, sizeof src, "%s/fig.%s", job->dir, job->fmt == ZM_IMAGE_PDF ? "pdf" : "png");
    FILE *in = fopen(src, "rb");
    if (!in)
        return zm_error_set(err, ZM_EIO, "%s: GMT wrote no figure (%s)", job->path,
                            strerror(errno));
    zm_atomic_file af;
    int rc = zm_atomic_open(&af, job->path, err);
    if (rc != ZM_OK) {
        fclose(in);
        return rc;
    }
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, af.f) != n)
            break;
    int bad = ferror(in);
    fclose(in);
    if (bad) {
        zm_atomic_abort(&af);
        return zm_error_set(err, ZM_EIO, "%s: cannot read GMT's figure", job->path);
    }
    return zm_atomic_commit(&af, err);
}

int zm_gmt_finish(zm_gmt_job *job, zm_error *err)
{
    if (job->pid <= 0)
        return zm_error_set(err, ZM_EINVAL, "no figure being drawn");
    char msg[ZM_ERROR_MSG_LEN];
    size_t have = 0;
    int timed_out = 0;
    for (;;) {
        double left = job->deadline_s - now_s();
        if (left <= 0) {
            timed_out = 1;
            break;
        }
        struct pollfd p = {job->fd, POLLIN, 0};
        int r = poll(&p, 1, (int)(left * 1000) + 1);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            continue;
        ssize_t k = read(job->fd, msg + have, sizeof msg - 1 - have);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            break;
        have += (size_t)k;
        if (have >= sizeof msg - 1)
            break;
    }
    msg[have] = 0;
    if (timed_out)
        kill(job->pid, SIGKILL);
    int st = 0;
    while (waitpid(job->pid, &st, 0) < 0 && errno == EINTR) {
    }
    if (job->slot >= 0) /* reaped: no longer a child to end */
        live_pid[job->slot] = 0;
    close(job->fd);
    job->fd = -1;
    job->pid = -1;
    int rc = ZM_OK;
    if (timed_out)
        rc = zm_error_set(err, ZM_EIO, "%s: GMT did not finish within %.0f s", job->path,
                          ZM_GMT_TIMEOUT_S);
    else if (WIFSIGNALED(st))
        rc = zm_error_set(err, ZM_EIO, "%s: GMT crashed (signal %d, %s)", job->path, WTERMSIG(st),
                          strsignal(WTERMSIG(st)));
    else if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        rc = zm_error_set(err, ZM_EIO, "%s: %s", job->path,
                          have ? msg : "GMT failed and said nothing");
    else
        rc = copy_figure(job, err);
    remove_dir(job->dir);
    live_drop(job->slot);
    job->slot = -1;
    return rc;
}

int zm_gmt_figure(const char *path, const char *convert, zm_gmt_draw_fn fn, void *user,
                  zm_error *err)
{
    zm_gmt_job job;
    int rc = zm_gmt_start(&job, path, convert, fn, user, err);
    if (rc != ZM_OK)
        return rc;
    return zm_gmt_finish(&job, err);
}
