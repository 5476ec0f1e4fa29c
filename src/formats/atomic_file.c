/* Atomic replacement of output files: write a temporary in the target's
 * directory (so that rename(2) stays within one file system and is atomic),
 * fsync it, rename it over the target, fsync the directory.
 * SPDX-License-Identifier: MIT */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "zermelo/tempfiles.h"

/* Directory part of path ("." when there is none), malloc'ed. */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return strdup(".");
    size_t n = slash == path ? 1 : (size_t)(slash - path);
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, path, n);
        d[n] = '\0';
    }
    return d;
}

static void release(zm_atomic_file *af)
{
    zm_temp_unregister(af->slot);
    af->slot = -1;
    free(af->path);
    free(af->tmp);
    af->path = af->tmp = NULL;
    af->f = NULL;
}

int zm_atomic_open(zm_atomic_file *af, const char *path, zm_error *err)
{
    af->f = NULL;
    af->path = af->tmp = NULL;
    af->slot = -1;
    if (!path || !path[0])
        return zm_error_set(err, ZM_EINVAL, "output path is empty");
    size_t n = strlen(path);
    if (path[n - 1] == '/')
        return zm_error_set(err, ZM_EINVAL, "%s: output path names a directory", path);
    af->path = strdup(path);
    /* "<dir>/.<base>.<pid>.<k>.tmp": hidden, and unique among writers. */
    size_t cap = n + 64;
    af->tmp = malloc(cap);
    if (!af->path || !af->tmp) {
        release(af);
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    }
    const char *slash = strrchr(path, '/');
    size_t dn = slash ? (size_t)(slash - path) + 1 : 0;
    static unsigned counter;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; attempt++) {
        snprintf(af->tmp, cap, "%.*s.%s.%ld.%u.tmp", (int)dn, path, path + dn, (long)getpid(),
                 counter++);
        /* Not mkstemp: it creates 0600, and the route file should get the
         * permissions any new file gets (0666 less the umask). */
        fd = open(af->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    /* registered once it is ours (an existing name may be another writer's),
     * so that a signal handler can remove it (zermelo/tempfiles.h) */
    if (fd >= 0)
        af->slot = zm_temp_register(af->tmp);
    if (fd < 0) {
        int e = errno;
        char *dir = dir_of(path);
        zm_error_set(err, ZM_EIO, "%s: cannot create a file in directory '%s': %s", path,
                     dir ? dir : "?", strerror(e));
        free(dir);
        release(af);
        return ZM_EIO;
    }
    af->f = fdopen(fd, "w");
    if (!af->f) {
        int e = errno;
        close(fd);
        unlink(af->tmp);
        zm_error_set(err, ZM_EIO, "%s: cannot open a stream: %s", path, strerror(e));
        release(af);
        return ZM_EIO;
    }
    return ZM_OK;
}

void zm_atomic_abort(zm_atomic_file *af)
{
    if (!af)
        return;
    if (af->f)
        fclose(af->f);
    if (af->tmp)
        unlink(af->tmp);
    release(af);
}

int zm_atomic_finish(zm_atomic_file *af, zm_error *err)
{
    const char *what = NULL;
    int e = 0;
    /* ferror catches a failed write that fflush alone would not report
     * again; fsync before rename, or a crash could leave an empty file
     * under the final name. */
    if (fflush(af->f) != 0) {
        e = errno;
        what = "cannot write";
    } else if (ferror(af->f)) {
        e = EIO;
        what = "cannot write";
    } else if (fsync(fileno(af->f)) != 0) {
        e = errno;
        what = "cannot sync";
    }
    if (fclose(af->f) != 0 && !what) {
        e = errno;
        what = "cannot close";
    }
    af->f = NULL;
    if (what) {
        unlink(af->tmp);
        zm_error_set(err, ZM_EIO, "%s: %s: %s", af->path, what, strerror(e));
        release(af);
        return ZM_EIO;
    }
    return ZM_OK;
}

int zm_atomic_rename(zm_atomic_file *af, zm_error *err)
{
    if (rename(af->tmp, af->path) != 0) {
        int e = errno;
        unlink(af->tmp);
        zm_error_set(err, ZM_EIO, "%s: cannot rename the temporary file over it: %s", af->path,
                     strerror(e));
        release(af);
        return ZM_EIO;
    }
    /* Make the rename itself durable; failure here does not undo it. */
    char *dir = dir_of(af->path);
    if (dir) {
        int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dfd >= 0) {
            fsync(dfd);
            close(dfd);
        }
        free(dir);
    }
    release(af);
    return ZM_OK;
}

int zm_atomic_commit(zm_atomic_file *af, zm_error *err)
{
    int rc = zm_atomic_finish(af, err);
    return rc != ZM_OK ? rc : zm_atomic_rename(af, err);
}

void zm_fput_xml(FILE *f, const char *s)
{
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        switch (c) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        /* As character references, so that attribute normalisation keeps them. */
        case '\t': fputs("&#9;", f); break;
        case '\n': fputs("&#10;", f); break;
        case '\r': fputs("&#13;", f); break;
        default:
            if (c < 0x20)
                fputc('?', f);
            else
                fputc(c, f);
        }
    }
}

int zm_atomic_check_path(const char *path, zm_error *err)
{
    size_t n = strlen(path);
    if (n && path[n - 1] == '/')
        return zm_error_set(err, ZM_EINVAL, "%s: output path names a directory", path);
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return zm_error_set(err, ZM_EINVAL, "%s: output path names a directory", path);
    const char *slash = strrchr(path, '/');
    char dir[4096];
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    if (stat(dir, &st) != 0)
        return zm_error_set(err, ZM_EIO, "%s: directory '%s': %s", path, dir, strerror(errno));
    if (!S_ISDIR(st.st_mode))
        return zm_error_set(err, ZM_EIO, "%s: '%s' is not a directory", path, dir);
    if (access(dir, W_OK | X_OK) != 0)
        return zm_error_set(err, ZM_EIO, "%s: cannot create a file in directory '%s': %s", path,
                            dir, strerror(errno));
    return ZM_OK;
}
