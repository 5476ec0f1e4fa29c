/* Internal to src/routing: what blocked the legs a search tried, kept for
 * the message when nothing gets through ("every route is blocked, mostly
 * by ..., between ... and ... from ..."), shared by the grid search and the
 * isochrones (positions and times in them: messages.h).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ROUTING_BLOCKS_H
#define ZERMELO_ROUTING_BLOCKS_H

#include <stddef.h>

#include "messages.h"
#include "zermelo/leg.h"

typedef struct zm_block_stats {
    long count[ZM_BLOCK_SEAKEEPING + 1]; /* by zm_block */
    long total;                          /* blocked legs noted */
    double lat_min, lat_max, lon_min, lon_max, t_first;
    /* the legs blocked as outside the forecast after its last time: the
     * ship got that far before the forecast ended */
    long past_end;
    double past_lat_min, past_lat_max, past_lon_min, past_lon_max;
} zm_block_stats;

/* Notes a blocked leg (r->block != ZM_BLOCK_NONE): its reason, where and
 * when; forecast_end_s is the end of the forecast's time range
 * (zm_forecast_time_range), which tells a leg that ran past the forecast's
 * end from one outside its area. */
void zm_block_stats_note(zm_block_stats *b, const zm_leg_result *r, double forecast_end_s);

/* Adds b into a (counts summed, extents and first time joined: the result
 * does not depend on the order of merging). */
void zm_block_stats_merge(zm_block_stats *a, const zm_block_stats *b);

/* ZM_ENOTATTAINABLE with "every route is blocked<detail>, mostly by <the
 * commonest reason>, between <SW corner> and <NE corner> from <first time>",
 * or with `none` when nothing was noted. Where legs ran past the forecast's
 * end (forecast_end_s) and the commonest reason is not weather (land and
 * depth block legs near every coast, however the search ends), the reason
 * is the forecast's end: "every route is blocked<detail> by the end of the
 * forecast at <time>: the ship does not arrive before it (legs run past it
 * between <SW corner> and <NE corner>)". */
int zm_block_stats_message(const zm_block_stats *b, const char *detail, const char *none,
                           double forecast_end_s, zm_error *err);

/* The end of the time range of ev's forecast [s] (INFINITY if unknown). */
double zm_block_forecast_end(const zm_leg_evaluator *ev);

/* 1 where weather (which may pass: waiting may cure it) blocked a leg, 0
 * for land, depth and the forecast's edge. */
int zm_block_is_weather(zm_block b);

#endif
