/* Tabulated data: columns of numbers read from CSV, interpolated linearly in
 * the first column. Used for measured curves that override a method
 * (calm-water resistance, wind coefficients, K_T/K_Q, SFOC).
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TABLE_H
#define ZERMELO_TABLE_H

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ZM_TABLE_MAX_COLS 8
#define ZM_TABLE_NAME_LEN 48

/* rows x cols numbers; column 0 is the abscissa, strictly increasing. */
typedef struct zm_table {
    int rows;
    int cols;
    char names[ZM_TABLE_MAX_COLS][ZM_TABLE_NAME_LEN]; /* header names as written */
    double *data;                                    /* row-major, rows*cols */
    char source[256];                                /* file it came from */
} zm_table;

/* Reads a CSV file whose first non-comment line is a header. Lines starting
 * with '#' are comments. `want` lists the column names required, in the order
 * they are to be stored (want[0] is the abscissa); other columns are ignored.
 * Errors (ZM_EIO, ZM_EPARSE) name the file, line and column. */
int zm_table_load_csv(const char *path, const char *const *want, int nwant, zm_table **out,
                      zm_error *err);

/* Builds a table from memory (copies data, row-major rows x cols). */
int zm_table_create(int rows, int cols, const double *data, zm_table **out, zm_error *err);

void zm_table_destroy(zm_table *t);

/* Value of column `col` at abscissa x, linear between rows. Outside the
 * abscissa range the end value is held and *outside (if non-NULL) set to 1. */
double zm_table_eval(const zm_table *t, int col, double x, int *outside);

static inline double zm_table_at(const zm_table *t, int row, int col)
{
    return t->data[row * t->cols + col];
}

#ifdef __cplusplus
}
#endif
#endif
