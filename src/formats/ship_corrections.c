/* A calibrated copy of a ship file: the original text with its
 * [corrections] section replaced (or added), written atomically to a new
 * path; the original is never touched.
 * SPDX-License-Identifier: MIT */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "zermelo/ship_file.h"

/* 1 if the line (up to its end) is a section header; *is_corr if it is
 * [corrections]. */
static int section_line(const char *s, const char *end, int *is_corr)
{
    while (s < end && (*s == ' ' || *s == '\t'))
        s++;
    if (s >= end || *s != '[')
        return 0;
    const char *close = memchr(s, ']', (size_t)(end - s));
    if (!close)
        return 0;
    const char *n = s + 1;
    while (n < close && isspace((unsigned char)*n))
        n++;
    const char *ne = close;
    while (ne > n && isspace((unsigned char)ne[-1]))
        ne--;
    *is_corr = (size_t)(ne - n) == strlen("corrections") &&
               strncasecmp(n, "corrections", (size_t)(ne - n)) == 0;
    return 1;
}

int zm_ship_write_corrected(const char *src_path, const char *dst_path, const zm_corrections *c,
                            const char *comment, zm_error *err)
{
    struct stat s1, s2;
    if (strcmp(src_path, dst_path) == 0 ||
        (stat(src_path, &s1) == 0 && stat(dst_path, &s2) == 0 && s1.st_dev == s2.st_dev &&
         s1.st_ino == s2.st_ino))
        return zm_error_set(err, ZM_EINVAL,
                            "%s: the calibrated copy must not overwrite the original ship file",
                            dst_path);
    FILE *f = fopen(src_path, "rb");
    if (!f)
        return zm_error_set(err, ZM_EIO, "%s: cannot open: %s", src_path, strerror(errno));
    size_t cap = 1 << 16, n = 0;
    char *text = malloc(cap);
    int rc = ZM_OK;
    while (text) {
        if (n + 1 >= cap) {
            char *t2 = realloc(text, cap *= 2);
            if (!t2) {
                free(text);
                text = NULL;
                break;
            }
            text = t2;
        }
        size_t k = fread(text + n, 1, cap - n - 1, f);
        n += k;
        if (k == 0)
            break;
    }
    int rerr = ferror(f);
    fclose(f);
    if (!text)
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", src_path);
    if (rerr) {
        free(text);
        return zm_error_set(err, ZM_EIO, "%s: read error", src_path);
    }
    text[n] = '\0';
    zm_atomic_file af;
    if ((rc = zm_atomic_open(&af, dst_path, err))) {
        free(text);
        return rc;
    }
    /* copy every line outside [corrections]; the new section goes where
     * the old one was, or at the end */
    int in_corr = 0, written = 0;
    const char *p = text, *end = text + n;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        const char *le = nl ? nl + 1 : end;
        int is_corr = 0;
        if (section_line(p, le, &is_corr)) {
            in_corr = is_corr;
            if (is_corr && !written) {
                fputs("[corrections]\n", af.f);
                if (comment)
                    fprintf(af.f, "# %s\n", comment);
                fprintf(af.f,
                        "calm_resistance_factor = %.4f\nwind_factor = %.4f\nwave_factor = %.4f\n\n",
                        c->calm_resistance, c->wind, c->waves);
                written = 1;
            }
        }
        if (!in_corr)
            fwrite(p, 1, (size_t)(le - p), af.f);
        p = le;
    }
    if (!written) {
        if (n && text[n - 1] != '\n')
            fputc('\n', af.f);
        fputs("\n[corrections]\n", af.f);
        if (comment)
            fprintf(af.f, "# %s\n", comment);
        fprintf(af.f, "calm_resistance_factor = %.4f\nwind_factor = %.4f\nwave_factor = %.4f\n",
                c->calm_resistance, c->wind, c->waves);
    }
    free(text);
    return zm_atomic_commit(&af, err);
}
