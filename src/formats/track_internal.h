/* Shared by the track readers (internal, not API): points are handed one
 * by one to a builder that checks ranges, order and gaps and, in skip_bad
 * mode, turns each problem into a note naming its line (track_build.c).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TRACK_INTERNAL_H
#define ZERMELO_TRACK_INTERNAL_H

#include "zermelo/isotime.h"
#include "zermelo/track.h"
#include "zermelo/types.h"

typedef struct track_builder {
    zm_track *t;
    const zm_track_options *o;
    double max_gap_s;
    int fuel_cumulative;     /* points carry a counter (fuel_kg = the counter) */
    double last_counter_kg;  /* counter at the last accepted point (NaN: none) */
    double pending_fuel_kg;  /* per-leg fuel of dropped points, for the next point */
    int cap;
    int stay;                /* tb_add_stay: the point is a stay, not a gap */
    zm_track_problem *problem;
    zm_error *err;
} track_builder;

/* A problem on a line: ZM_OK after a note (skip_bad), else the error
 * (code from the problem kind) with "PATH:LINE: " before the message. */
int tb_problem(track_builder *b, zm_track_problem p, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* The same, an error also in skip_bad mode (a header that cannot be read:
 * nothing after it can be). */
int tb_fatal(track_builder *b, zm_track_problem p, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Checks and appends one point (p->line set; fuel_kg per leg, or the
 * counter when fuel_cumulative). ZM_OK also when the point was dropped
 * with a note. */
int tb_add(track_builder *b, const zm_track_point *p);

/* The same for the end of a stay (a route file's wait: the ship leaves the
 * previous point's position at p's time): no gap limit applies to it. */
int tb_add_stay(track_builder *b, const zm_track_point *p);

/* A point with every measurement NaN. */
void tb_point_init(zm_track_point *p, int line);

int zm_track_read_csv(FILE *f, track_builder *b);
int zm_track_read_gpx(const char *text, track_builder *b);
int zm_track_read_rtz(const char *text, track_builder *b);
int zm_track_read_geojson(const char *text, track_builder *b);

#endif
