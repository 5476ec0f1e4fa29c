/* Tabulated data read from CSV (a header line, '#' comments, numbers only in
 * the columns asked for) and linear interpolation in the first column.
 * SPDX-License-Identifier: MIT */
#include "parse.h"
#include "zermelo/table.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAX_FIELDS 64    /* columns a CSV line may have */
#define MAX_ROWS 1000000 /* keeps rows * cols well inside int */

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* Splits a line at commas into trimmed fields; -1 if there are too many. */
static int split(char *line, char **field, int max)
{
    int n = 0;
    for (char *p = line;;) {
        if (n == max)
            return -1;
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        field[n++] = trim(p);
        if (!comma)
            return n;
        p = comma + 1;
    }
}


static zm_table *table_alloc(int rows, int cols)
{
    zm_table *t = calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->data = malloc((size_t)rows * (size_t)cols * sizeof *t->data);
    if (!t->data) {
        free(t);
        return NULL;
    }
    t->rows = rows;
    t->cols = cols;
    return t;
}

int zm_table_load_csv(const char *path, const char *const *want, int nwant, zm_table **out,
                      zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "zm_table_load_csv: out must not be NULL");
    *out = NULL;
    if (!path || !want || nwant < 1 || nwant > ZM_TABLE_MAX_COLS)
        return zm_error_set(err, ZM_EINVAL,
                            "zm_table_load_csv: need a path and 1 to %d column names (got %d)",
                            ZM_TABLE_MAX_COLS, nwant);
    for (int j = 0; j < nwant; j++)
        if (!want[j] || !*want[j] || strlen(want[j]) >= ZM_TABLE_NAME_LEN)
            return zm_error_set(err, ZM_EINVAL,
                                "zm_table_load_csv: column name %d is empty or too long", j);

    FILE *fp = fopen(path, "r");
    if (!fp)
        return zm_error_set(err, ZM_EIO, "%s: cannot open table: %s", path, strerror(errno));

    int rc = ZM_OK, lineno = 0, ncols = 0, rows = 0, cap = 0;
    int colidx[ZM_TABLE_MAX_COLS];
    char names[ZM_TABLE_MAX_COLS][ZM_TABLE_NAME_LEN];
    double *data = NULL;
    char *buf = NULL;
    size_t bufcap = 0;
    char *field[MAX_FIELDS];

    while (getline(&buf, &bufcap, fp) >= 0) {
        lineno++;
        char *start = buf;
        if (lineno == 1 && strncmp(start, "\xEF\xBB\xBF", 3) == 0)
            start += 3; /* a UTF-8 byte-order mark, as spreadsheets write */
        char *hash = strchr(start, '#'); /* comment to the end of the line */
        if (hash)
            *hash = '\0';
        char *line = trim(start);
        if (*line == '\0')
            continue;
        int n = split(line, field, MAX_FIELDS);
        if (n < 0) {
            rc = zm_error_set(err, ZM_EPARSE, "%s:%d: more than %d columns", path, lineno,
                              MAX_FIELDS);
            goto done;
        }
        if (ncols == 0) { /* the header */
            ncols = n;
            for (int j = 0; j < nwant; j++) {
                colidx[j] = -1;
                for (int i = 0; i < n; i++) {
                    if (strcasecmp(field[i], want[j]) != 0)
                        continue;
                    if (colidx[j] >= 0) {
                        rc = zm_error_set(err, ZM_EPARSE, "%s:%d: column '%s' appears twice", path,
                                          lineno, want[j]);
                        goto done;
                    }
                    colidx[j] = i;
                }
                if (colidx[j] < 0) {
                    char have[256] = "";
                    size_t len = 0;
                    for (int i = 0; i < n && len < sizeof have; i++)
                        len += (size_t)snprintf(have + len, sizeof have - len, "%s'%s'",
                                                i ? ", " : "", field[i]);
                    rc = zm_error_set(err, ZM_EPARSE,
                                      "%s:%d: column '%s': missing from the header (got %s)", path,
                                      lineno, want[j], have);
                    goto done;
                }
                snprintf(names[j], sizeof names[j], "%s", field[colidx[j]]);
            }
            continue;
        }
        if (n != ncols) {
            rc = zm_error_set(err, ZM_EPARSE, "%s:%d: %d fields where the header has %d", path,
                              lineno, n, ncols);
            goto done;
        }
        if (rows == MAX_ROWS) {
            rc = zm_error_set(err, ZM_EPARSE, "%s:%d: more than %d rows", path, lineno, MAX_ROWS);
            goto done;
        }
        if (rows == cap) {
            int ncap = cap ? 2 * cap : 32;
            double *nd = realloc(data, (size_t)ncap * (size_t)nwant * sizeof *nd);
            if (!nd) {
                rc = zm_error_set(err, ZM_ENOMEM, "%s:%d: out of memory", path, lineno);
                goto done;
            }
            data = nd;
            cap = ncap;
        }
        double *row = data + (size_t)rows * (size_t)nwant;
        for (int j = 0; j < nwant; j++) {
            if (zm_parse_finite(field[colidx[j]], &row[j]) != 0) {
                rc = zm_error_set(err, ZM_EPARSE, "%s:%d: column '%s': not a number (got '%s')",
                                  path, lineno, names[j], field[colidx[j]]);
                goto done;
            }
        }
        if (rows > 0 && !(row[0] > row[0 - nwant])) {
            rc = zm_error_set(err, ZM_EPARSE,
                              "%s:%d: column '%s': values must increase strictly (got %g after %g)",
                              path, lineno, names[0], row[0], row[0 - nwant]);
            goto done;
        }
        rows++;
    }
    if (ferror(fp)) {
        rc = zm_error_set(err, ZM_EIO, "%s:%d: read error: %s", path, lineno, strerror(errno));
        goto done;
    }
    if (ncols == 0) {
        rc = zm_error_set(err, ZM_EPARSE, "%s:%d: no header line", path, lineno);
        goto done;
    }
    if (rows < 2) {
        rc = zm_error_set(err, ZM_EPARSE, "%s:%d: a table needs at least 2 data rows (got %d)",
                          path, lineno, rows);
        goto done;
    }

    zm_table *t = calloc(1, sizeof *t);
    if (!t) {
        rc = zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
        goto done;
    }
    t->rows = rows;
    t->cols = nwant;
    t->data = data;
    data = NULL;
    memcpy(t->names, names, (size_t)nwant * sizeof names[0]);
    snprintf(t->source, sizeof t->source, "%s", path);
    *out = t;

done:
    free(buf);
    free(data);
    fclose(fp);
    return rc;
}

int zm_table_create(int rows, int cols, const double *data, zm_table **out, zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "zm_table_create: out must not be NULL");
    *out = NULL;
    if (!data || rows < 2 || rows > MAX_ROWS || cols < 1 || cols > ZM_TABLE_MAX_COLS)
        return zm_error_set(err, ZM_EINVAL,
                            "zm_table_create: need data, 2 to %d rows and 1 to %d columns "
                            "(got %d x %d)",
                            MAX_ROWS, ZM_TABLE_MAX_COLS, rows, cols);
    for (int i = 0; i < rows; i++) {
        for (int j = 0; j < cols; j++)
            if (!isfinite(data[i * cols + j]))
                return zm_error_set(err, ZM_EINVAL,
                                    "zm_table_create: row %d column %d is not finite", i, j);
        if (i > 0 && !(data[i * cols] > data[(i - 1) * cols]))
            return zm_error_set(err, ZM_EINVAL,
                                "zm_table_create: row %d: abscissa must increase strictly "
                                "(got %g after %g)",
                                i, data[i * cols], data[(i - 1) * cols]);
    }
    zm_table *t = table_alloc(rows, cols);
    if (!t)
        return zm_error_set(err, ZM_ENOMEM, "zm_table_create: out of memory");
    memcpy(t->data, data, (size_t)rows * (size_t)cols * sizeof *data);
    snprintf(t->source, sizeof t->source, "(memory)");
    *out = t;
    return ZM_OK;
}

void zm_table_destroy(zm_table *t)
{
    if (!t)
        return;
    free(t->data);
    free(t);
}

/* *outside is only ever set (to 1), never cleared, so that a caller can
 * collect "any lookup was outside" over several calls. A NaN abscissa or a
 * bad table/column gives NaN with *outside set: the caller must not miss it. */
double zm_table_eval(const zm_table *t, int col, double x, int *outside)
{
    if (!t || !t->data || t->rows < 1 || col < 0 || col >= t->cols || isnan(x)) {
        if (outside)
            *outside = 1;
        return (double)NAN;
    }
    int n = t->rows;
    if (x <= zm_table_at(t, 0, 0)) {
        if (x < zm_table_at(t, 0, 0) && outside)
            *outside = 1;
        return zm_table_at(t, 0, col);
    }
    if (x >= zm_table_at(t, n - 1, 0)) {
        if (x > zm_table_at(t, n - 1, 0) && outside)
            *outside = 1;
        return zm_table_at(t, n - 1, col);
    }
    int lo = 0, hi = n - 1; /* x0[lo] < x < x0[hi] */
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (zm_table_at(t, mid, 0) <= x)
            lo = mid;
        else
            hi = mid;
    }
    double x0 = zm_table_at(t, lo, 0), x1 = zm_table_at(t, hi, 0);
    double y0 = zm_table_at(t, lo, col), y1 = zm_table_at(t, hi, col);
    double f = (x - x0) / (x1 - x0);
    return y0 + f * (y1 - y0);
}
