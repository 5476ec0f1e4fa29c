/* Statistics of blocked legs and the message when every route is blocked
 * (blocks.h). SPDX-License-Identifier: MIT */
#include "blocks.h"

#include <math.h>
#include <stdio.h>
#include <time.h>

void zm_block_stats_note(zm_block_stats *b, const zm_leg_result *r, double forecast_end_s)
{
    if (r->block == ZM_BLOCK_OUTSIDE && r->block_time_s > forecast_end_s) {
        if (b->past_end++ == 0) {
            b->past_lat_min = b->past_lat_max = r->block_lat_deg;
            b->past_lon_min = b->past_lon_max = r->block_lon_deg;
        } else {
            b->past_lat_min = fmin(b->past_lat_min, r->block_lat_deg);
            b->past_lat_max = fmax(b->past_lat_max, r->block_lat_deg);
            b->past_lon_min = fmin(b->past_lon_min, r->block_lon_deg);
            b->past_lon_max = fmax(b->past_lon_max, r->block_lon_deg);
        }
    }
    b->count[r->block]++;
    if (b->total++ == 0) {
        b->lat_min = b->lat_max = r->block_lat_deg;
        b->lon_min = b->lon_max = r->block_lon_deg;
        b->t_first = r->block_time_s;
        return;
    }
    b->lat_min = fmin(b->lat_min, r->block_lat_deg);
    b->lat_max = fmax(b->lat_max, r->block_lat_deg);
    b->lon_min = fmin(b->lon_min, r->block_lon_deg);
    b->lon_max = fmax(b->lon_max, r->block_lon_deg);
    b->t_first = fmin(b->t_first, r->block_time_s);
}

void zm_block_stats_merge(zm_block_stats *a, const zm_block_stats *b)
{
    for (int k = 0; k <= ZM_BLOCK_SEAKEEPING; k++)
        a->count[k] += b->count[k];
    if (b->past_end && !a->past_end) {
        a->past_lat_min = b->past_lat_min;
        a->past_lat_max = b->past_lat_max;
        a->past_lon_min = b->past_lon_min;
        a->past_lon_max = b->past_lon_max;
    } else if (b->past_end) {
        a->past_lat_min = fmin(a->past_lat_min, b->past_lat_min);
        a->past_lat_max = fmax(a->past_lat_max, b->past_lat_max);
        a->past_lon_min = fmin(a->past_lon_min, b->past_lon_min);
        a->past_lon_max = fmax(a->past_lon_max, b->past_lon_max);
    }
    a->past_end += b->past_end;
    if (!b->total)
        return;
    if (!a->total) {
        a->lat_min = b->lat_min;
        a->lat_max = b->lat_max;
        a->lon_min = b->lon_min;
        a->lon_max = b->lon_max;
        a->t_first = b->t_first;
    } else {
        a->lat_min = fmin(a->lat_min, b->lat_min);
        a->lat_max = fmax(a->lat_max, b->lat_max);
        a->lon_min = fmin(a->lon_min, b->lon_min);
        a->lon_max = fmax(a->lon_max, b->lon_max);
        a->t_first = fmin(a->t_first, b->t_first);
    }
    a->total += b->total;
}

int zm_block_stats_message(const zm_block_stats *b, const char *detail, const char *none,
                           double forecast_end_s, zm_error *err)
{
    int worst = 0;
    for (int k = 1; k <= ZM_BLOCK_SEAKEEPING; k++)
        if (b->count[k] > (worst ? b->count[worst] : 0))
            worst = k;
    if (!worst)
        return zm_error_set(err, ZM_ENOTATTAINABLE, "%s", none);
    char when[32], p0[40], p1[40];
    if (b->past_end > 0 && !zm_block_is_weather((zm_block)worst))
        return zm_error_set(
            err, ZM_ENOTATTAINABLE,
            "every route is blocked%s by the end of the forecast at %s: the ship does not arrive "
            "before it (legs run past it between %s and %s)",
            detail, zm_format_utc_minute(when, sizeof when, forecast_end_s),
            zm_format_position(p0, sizeof p0, b->past_lat_min, b->past_lon_min),
            zm_format_position(p1, sizeof p1, b->past_lat_max, b->past_lon_max));
    return zm_error_set(err, ZM_ENOTATTAINABLE,
                        "every route is blocked%s, mostly by %s, between %s and %s from %s", detail,
                        zm_block_name((zm_block)worst),
                        zm_format_position(p0, sizeof p0, b->lat_min, b->lon_min),
                        zm_format_position(p1, sizeof p1, b->lat_max, b->lon_max),
                        zm_format_utc_minute(when, sizeof when, b->t_first));
}

double zm_block_forecast_end(const zm_leg_evaluator *ev)
{
    double t0, t1;
    if (zm_forecast_time_range(zm_leg_evaluator_config(ev)->forecast, &t0, &t1) != ZM_OK)
        return INFINITY;
    return t1;
}

int zm_block_is_weather(zm_block b)
{
    return b == ZM_BLOCK_HS || b == ZM_BLOCK_WIND || b == ZM_BLOCK_NO_HEADWAY ||
           b == ZM_BLOCK_STEERING || b == ZM_BLOCK_SLOW || b == ZM_BLOCK_SEAKEEPING ||
           b == ZM_BLOCK_MODEL || b == ZM_BLOCK_UNSETTLED;
}
