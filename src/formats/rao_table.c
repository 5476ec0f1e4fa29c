/* RAO table files, CSV (strip theory, panel codes): the file's columns,
 * grouping and numbers checked with line numbers and read into plain arrays
 * in SI (zermelo/rao_file.h), from which the physics builds the table
 * (zm_rao_table_create, rao.c). The layout: ships/README.md.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../core/parse.h"
#include "zermelo/rao_file.h"

#define RAO_COLS 7
static const char *const rao_cols[RAO_COLS] = {"omega_rad_s",     "heading_deg", "heave_m_m",
                                               "heave_phase_deg", "pitch_deg_m", "pitch_phase_deg",
                                               "roll_deg_m"};

/* One CSV field: trims blanks; returns the start of the next field or NULL. */
static char *field(char *s, char **out)
{
    while (*s == ' ' || *s == '\t')
        s++;
    *out = s;
    char *comma = strchr(s, ',');
    char *end = comma ? comma : s + strlen(s);
    while (end > s && isspace((unsigned char)end[-1]))
        end--;
    char *next = comma ? comma + 1 : NULL;
    *end = '\0';
    return next;
}

/* The checked rows (omega, heading, heave, its phase, pitch, its phase,
 * roll in the file's units) as the table's arrays in SI. */
static int to_si(const double *rows, int n, int nfreq, int nhead, const char *path,
                 zm_rao_data *out, zm_error *err)
{
    /* the table's arrays in SI (the physics builds the table from them; one
     * allocation, owned by out->omega) */
    double *a = malloc(sizeof(double) * ((size_t)nfreq + (size_t)nhead + 5 * (size_t)n));
    if (!a)
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    double *omega = a, *head = omega + nfreq, *heave = head + nhead, *heave_ph = heave + n;
    double *pitch = heave_ph + n, *pitch_ph = pitch + n, *roll = pitch_ph + n;
    const double deg = M_PI / 180.0;
    for (int r = 0; r < n; r++) {
        const double *row = rows + r * RAO_COLS;
        if (r < nfreq)
            omega[r] = row[0];
        if (r % nfreq == 0)
            head[r / nfreq] = row[1] * deg;
        heave[r] = row[2];
        heave_ph[r] = row[3] * deg;
        pitch[r] = row[4] * deg;
        pitch_ph[r] = row[5] * deg;
        roll[r] = row[6] * deg;
    }
    out->nfreq = nfreq;
    out->nhead = nhead;
    out->omega = omega;
    out->heading_rad = head;
    out->heave_m_m = heave;
    out->heave_phase_rad = heave_ph;
    out->pitch_rad_m = pitch;
    out->pitch_phase_rad = pitch_ph;
    out->roll_rad_m = roll;
    return ZM_OK;
}

int zm_rao_file_read(const char *path, zm_rao_data *out, zm_error *err)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "r");
    if (!f)
        return zm_error_set(err, ZM_EIO, "%s: cannot open RAO table: %s", path, strerror(errno));
    char line[1024];
    int lineno = 0, col[RAO_COLS], have_header = 0, n = 0, cap = 0, rc = ZM_OK;
    double *rows = NULL;
    int *rowline = NULL;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *p = line;
        if (lineno == 1 && strncmp(p, "\xEF\xBB\xBF", 3) == 0)
            p += 3; /* a UTF-8 byte-order mark, as spreadsheets write */
        while (isspace((unsigned char)*p))
            p++;
        if (*p == '#' || *p == '\0')
            continue;
        char *fld[32];
        int nf = 0;
        for (char *q = p; q && nf < 32;)
            q = field(q, &fld[nf++]);
        if (!have_header) {
            for (int k = 0; k < RAO_COLS; k++) {
                col[k] = -1;
                for (int j = 0; j < nf; j++)
                    if (strcasecmp(fld[j], rao_cols[k]) == 0)
                        col[k] = j;
                if (col[k] < 0) {
                    rc = zm_error_set(err, ZM_EPARSE, "%s:%d: RAO table lacks column '%s'", path,
                                      lineno, rao_cols[k]);
                    goto done;
                }
            }
            have_header = 1;
            continue;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 256;
            double *r2 = realloc(rows, sizeof(double) * (size_t)cap * RAO_COLS);
            int *l2 = realloc(rowline, sizeof(int) * (size_t)cap);
            if (r2)
                rows = r2;
            if (l2)
                rowline = l2;
            if (!r2 || !l2) {
                rc = zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
                goto done;
            }
        }
        for (int k = 0; k < RAO_COLS; k++) {
            const char *s = col[k] < nf ? fld[col[k]] : "";
            double v;
            if (zm_parse_finite(s, &v) != 0) {
                rc = zm_error_set(err, ZM_EPARSE, "%s:%d: column '%s': not a number ('%s')", path,
                                  lineno, rao_cols[k], s);
                goto done;
            }
            rows[n * RAO_COLS + k] = v;
        }
        rowline[n++] = lineno;
    }
    if (!have_header || n == 0) {
        rc = zm_error_set(err, ZM_EPARSE, "%s: RAO table has no %s", path,
                          have_header ? "rows" : "header line");
        goto done;
    }
    /* rows grouped by heading, frequencies increasing within each group and
     * the same in every group */
    int nfreq = 1;
    while (nfreq < n && rows[nfreq * RAO_COLS + 1] == rows[1])
        nfreq++;
    if (n % nfreq) {
        rc = zm_error_set(err, ZM_EPARSE,
                          "%s: %d rows are not headings x %d frequencies (rows grouped by "
                          "heading_deg)",
                          path, n, nfreq);
        goto done;
    }
    int nhead = n / nfreq;
    for (int r = 0; r < n; r++) {
        int ih = r / nfreq, i = r % nfreq;
        const double *row = rows + r * RAO_COLS, *first = rows + ih * nfreq * RAO_COLS;
        if (row[1] != first[1]) {
            rc = zm_error_set(err, ZM_EPARSE,
                              "%s:%d: heading_deg %g where the heading %g group of %d frequencies "
                              "continues",
                              path, rowline[r], row[1], first[1], nfreq);
            goto done;
        }
        if (i > 0 && !(row[0] > row[-RAO_COLS])) {
            rc = zm_error_set(err, ZM_EPARSE,
                              "%s:%d: omega_rad_s must increase within a heading (got %g after %g)",
                              path, rowline[r], row[0], row[-RAO_COLS]);
            goto done;
        }
        if (row[0] != rows[i * RAO_COLS]) {
            rc = zm_error_set(err, ZM_EPARSE,
                              "%s:%d: omega_rad_s %g differs from %g of the first heading", path,
                              rowline[r], row[0], rows[i * RAO_COLS]);
            goto done;
        }
        if (!(row[0] > 0) || row[2] < 0 || row[4] < 0 || row[6] < 0) {
            rc = zm_error_set(err, ZM_EPARSE,
                              "%s:%d: frequencies must be positive and amplitudes non-negative",
                              path, rowline[r]);
            goto done;
        }
        if (i == 0 && ih > 0 && !(row[1] > rows[(ih - 1) * nfreq * RAO_COLS + 1])) {
            rc = zm_error_set(err, ZM_EPARSE,
                              "%s:%d: heading_deg must increase from group to group (got %g after "
                              "%g)",
                              path, rowline[r], row[1], rows[(ih - 1) * nfreq * RAO_COLS + 1]);
            goto done;
        }
    }
    if (nfreq < 2 || nhead < 2 || rows[1] != 0.0 || rows[(n - 1) * RAO_COLS + 1] != 180.0) {
        rc = zm_error_set(err, ZM_EPARSE,
                          "%s: RAO table must give at least 2 frequencies and headings from 0 "
                          "(head) to 180 deg (following); got %d x %d, headings %g..%g deg",
                          path, nfreq, nhead, rows[1], rows[(n - 1) * RAO_COLS + 1]);
        goto done;
    }
    rc = to_si(rows, n, nfreq, nhead, path, out, err);
done:
    fclose(f);
    free(rows);
    free(rowline);
    return rc;
}

void zm_rao_data_free(zm_rao_data *d)
{
    if (!d)
        return;
    free(d->omega);
    memset(d, 0, sizeof *d);
}
