/* The voyage report: one self-contained HTML file (no external fonts,
 * scripts, styles or tiles: the pictures are embedded as data URIs, the
 * script and style inline) that opens from a USB stick on a ship with no
 * network. It holds the summary table, the map frames with a time control
 * to step through the voyage, the plots, each route's legs table, the
 * warnings and the blocked baselines with their reasons, and the run's
 * JSON document (the same as --json) for machines. Written atomically.
 * Layer: report
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_REPORT_H
#define ZERMELO_REPORT_H

#include "zermelo/error.h"
#include "zermelo/voyage.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A picture already drawn (zermelo/draw.h): a PNG file, embedded. */
typedef struct zm_report_image {
    const char *path;
    const char *caption; /* NULL: none */
} zm_report_image;

/* A map frame of the time control: its PNG and its time [s since 1970]. */
typedef struct zm_report_frame {
    const char *path;
    double t_s;
} zm_report_frame;

/* A baseline or route that could not be sailed, and why. */
typedef struct zm_report_blocked {
    const char *name;
    const char *why;
} zm_report_blocked;

/* A figure of the summary beyond the routes' own (a saving, an audit's
 * statistic): label, value and unit, printed with decimals digits, the
 * same rounding as the --json document's. */
typedef struct zm_report_fact {
    const char *label;
    double value;
    const char *unit;
    int decimals;
    const char *json_key; /* its key in the JSON document (data-json-key in the page), or NULL */
} zm_report_fact;

/* A cell of a table of the report's own (zm_report_table): text, or
 * (text NULL) a number printed with decimals digits as the --json
 * document rounds it (NaN: an em dash); json_key its dotted path in the
 * JSON document ("departures.planned.3.ensemble.measure_h": data-json-key
 * in the page, compared with the document by tests/browser), or NULL. */
typedef struct zm_report_cell {
    const char *text;
    double value;
    int decimals;
    const char *json_key;
} zm_report_cell;

/* A table of the summary beyond the routes' rows (a departure window's
 * departures): ncols headers, nrows x ncols cells row by row, the row
 * highlighted (the recommended one; -1: none) in bold. */
typedef struct zm_report_table {
    const char *title; /* its heading; NULL: none */
    int ncols, nrows;
    const char *const *headers;
    const zm_report_cell *cells;
    int highlight;
} zm_report_table;

typedef struct zm_report {
    const char *title;    /* e.g. "Ushant to New York" */
    const char *subtitle; /* ship, condition, departure; NULL: none */
    const char *kind;     /* "route", "compare" or "audit" */
    /* The routes (their summary rows and legs tables), in the order of
     * the JSON document's routes; each row's numbers with the decimals of
     * the --json output (distance 2, duration 3, fuel and CO2 3, Hs and
     * wind 2) */
    int nvoyages;
    const zm_voyage *const *voyages;
    int nblocked;
    const zm_report_blocked *blocked;
    int nfacts;
    const zm_report_fact *facts;
    int ntables; /* after the facts */
    const zm_report_table *tables;
    int nframes;
    const zm_report_frame *frames;
    int nplots;
    const zm_report_image *plots;
    const char *json; /* the run's --json document, embedded verbatim; NULL: none */
    const char *generated_by; /* version and command line, shown in the footer; NULL: none */
} zm_report;

/* Checks that path can be written (its directory exists and is writable,
 * ZM_EIO naming it otherwise), before anything is computed. */
int zm_report_check_path(const char *path, zm_error *err);

/* Writes the report to path atomically (a temporary beside it, renamed):
 * an error (an image that cannot be read, a full disk) leaves no partial
 * file and names what failed. */
int zm_report_write(const zm_report *r, const char *path, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
