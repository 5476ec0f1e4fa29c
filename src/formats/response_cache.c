/* The response models' file store: images of a set of models (bytes,
 * made and checked by src/physics/response_io.c) kept in a directory, one
 * file per set named by its key, written atomically, read back whole,
 * pruned to a size (least recently used first). The contract is
 * include/zermelo/response_cache.h; building or reading models through it
 * is src/routing/model_cache.c's.
 * SPDX-License-Identifier: MIT */
#include "zermelo/response_cache.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "atomic_file.h"

int zm_response_file_path(const char *dir, const char *key, char *path, size_t cap, zm_error *err)
{
    size_t dl = strlen(dir);
    int w =
        snprintf(path, cap, "%s%sresponse-%s.zmr", dir, dl && dir[dl - 1] == '/' ? "" : "/", key);
    if (w < 0 || (size_t)w >= cap)
        return zm_error_set(err, ZM_EINVAL, "response-model cache: directory name too long: %s",
                            dir);
    return ZM_OK;
}

int zm_response_file_write(const char *path, const unsigned char *bytes, size_t len, zm_error *err)
{
    zm_atomic_file af;
    int rc = zm_atomic_open(&af, path, err);
    if (rc)
        return rc;
    fwrite(bytes, 1, len, af.f); /* errors: zm_atomic_commit checks the stream */
    return zm_atomic_commit(&af, err);
}

/* Files larger than this are not images of ours (64 models of 3 MB). */
#define MAX_FILE_BYTES ((uint64_t)1 << 30)

int zm_response_file_read(const char *path, unsigned char **bytes, size_t *len, zm_error *err)
{
    *bytes = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (errno == ENOENT)
            return ZM_RESPONSE_CACHE_ABSENT;
        return zm_error_set(err, ZM_EIO, "%s: cannot open: %s", path, strerror(errno));
    }
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode) ||
        (uint64_t)st.st_size > MAX_FILE_BYTES) {
        fclose(f);
        return zm_error_set(err, ZM_EPARSE, "%s: not a response-model cache file (%s)", path,
                            S_ISREG(st.st_mode) ? "too large" : "not a regular file");
    }
    size_t n = (size_t)st.st_size;
    unsigned char *image = malloc(n ? n : 1);
    if (!image) {
        fclose(f);
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory (%zu bytes)", path, n);
    }
    size_t got = fread(image, 1, n, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(image);
        return zm_error_set(err, ZM_EIO, "%s: cannot read: %s", path, strerror(errno));
    }
    *bytes = image;
    *len = got;
    return ZM_OK;
}

void zm_response_file_touch(const char *path)
{
    (void)utimensat(AT_FDCWD, path, NULL, 0);
}

/* ---- pruning ------------------------------------------------------------ */

/* Least recently used by modification time: a file read back is touched. */
int zm_response_file_prune(const char *dir, const char *keep, uint64_t max_bytes)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    struct ent {
        char path[1024];
        uint64_t size;
        struct timespec mtime;
    } *e = NULL;
    size_t n = 0, cap = 0;
    uint64_t total = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t len = strlen(de->d_name);
        if (strncmp(de->d_name, "response-", 9) != 0 || len < 13 ||
            strcmp(de->d_name + len - 4, ".zmr") != 0)
            continue;
        if (n == cap) {
            size_t nc = cap ? 2 * cap : 32;
            struct ent *ne = realloc(e, nc * sizeof *ne);
            if (!ne)
                break;
            e = ne;
            cap = nc;
        }
        struct stat st;
        snprintf(e[n].path, sizeof e[n].path, "%s/%s", dir, de->d_name);
        if (stat(e[n].path, &st) != 0 || !S_ISREG(st.st_mode))
            continue;
        e[n].size = (uint64_t)st.st_size;
        e[n].mtime = st.st_mtim;
        total += e[n].size;
        n++;
    }
    closedir(d);
    int removed = 0;
    while (total > max_bytes) {
        size_t old = n; /* the oldest that is not keep */
        for (size_t i = 0; i < n; i++) {
            if (e[i].size == 0 || strcmp(e[i].path, keep) == 0)
                continue;
            if (old == n || e[i].mtime.tv_sec < e[old].mtime.tv_sec ||
                (e[i].mtime.tv_sec == e[old].mtime.tv_sec &&
                 e[i].mtime.tv_nsec < e[old].mtime.tv_nsec))
                old = i;
        }
        if (old == n)
            break;
        if (remove(e[old].path) == 0)
            removed++;
        total -= e[old].size;
        e[old].size = 0; /* done with (removed or not removable) */
    }
    free(e);
    return removed;
}
