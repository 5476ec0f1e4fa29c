/* A voyage's own small functions (zermelo/voyage.h): its totals from the
 * legs, the waits before each leg, freeing it. The router and the audit
 * produce voyages, the route writers read them.
 * SPDX-License-Identifier: MIT */
#include "zermelo/voyage.h"

#include <math.h>
#include <stdlib.h>

void zm_voyage_totals(zm_voyage *v, double co2_per_fuel)
{
    if (!v || v->nlegs <= 0 || !v->legs) {
        if (v)
            v->distance_m = v->fuel_kg = v->co2_kg = v->max_hs_m = v->max_wind_mps = 0;
        return;
    }
    double dist = 0, fuel = 0, hs = 0, wind = 0;
    for (int i = 0; i < v->nlegs; i++) {
        const zm_leg *l = &v->legs[i];
        dist += l->distance_m;
        fuel += l->fuel_kg;
        /* Not fmax: a NaN must reach the total, where zm_route_check
         * reports it, instead of being skipped (and it then stays). */
        if (isnan(l->hs_m) || l->hs_m > hs)
            hs = l->hs_m;
        if (isnan(l->wind_speed_mps) || l->wind_speed_mps > wind)
            wind = l->wind_speed_mps;
    }
    v->t_depart_s = v->legs[0].t_start_s - v->legs[0].wait_s;
    v->t_arrive_s = v->legs[v->nlegs - 1].t_end_s;
    v->distance_m = dist;
    v->fuel_kg = fuel;
    v->co2_kg = fuel * co2_per_fuel;
    v->max_hs_m = hs;
    v->max_wind_mps = wind;
}

double zm_voyage_wait_s(const zm_voyage *v, int i)
{
    if (i <= 0)
        return v->legs[0].wait_s;
    double d = v->legs[i].t_start_s - v->legs[i - 1].t_end_s;
    return d > 0 ? d : 0;
}

double zm_voyage_at_s(const zm_voyage *v, int i)
{
    return v->legs[i].t_start_s - zm_voyage_wait_s(v, i);
}

void zm_voyage_waits(const zm_voyage *v, double *at_departure_s, double *on_the_way_s,
                     double *fuel_kg)
{
    double a = 0, w = 0, f = 0;
    for (int i = 0; v && i < v->nlegs; i++) {
        if (i == 0)
            a = zm_voyage_wait_s(v, 0);
        else
            w += zm_voyage_wait_s(v, i);
        f += v->legs[i].wait_fuel_kg;
    }
    if (at_departure_s)
        *at_departure_s = a;
    if (on_the_way_s)
        *on_the_way_s = w;
    if (fuel_kg)
        *fuel_kg = f;
}

void zm_voyage_free(zm_voyage *v)
{
    if (!v)
        return;
    free(v->legs);
    v->legs = NULL;
    v->nlegs = 0;
}
