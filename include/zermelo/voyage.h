/* A voyage: the legs of a planned or sailed route with the ship's state and
 * the weather on each, and its totals. Produced by the router and the audit
 * (one leg evaluator for both), consumed by the route writers.
 * Positions in degrees (as PROJ), everything else SI.
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_VOYAGE_H
#define ZERMELO_VOYAGE_H

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Seakeeping verdict of a leg. */
typedef enum zm_leg_safety {
    ZM_LEG_SAFE = 0,
    ZM_LEG_WARNING, /* a warning level exceeded */
    ZM_LEG_DANGER   /* a limit exceeded (never in a planned route) */
} zm_leg_safety;

typedef struct zm_leg {
    double t_start_s, t_end_s;            /* UTC seconds since 1970 */
    double wait_s;                        /* waited at the start before t_start_s (weather;
                                             its idle fuel is in fuel_kg); on the first leg
                                             the wait at the departure, which the voyage's
                                             t_depart_s keeps (zm_voyage_totals) */
    double wait_fuel_kg;                  /* of fuel_kg, burnt waiting (idle) */
    double lat_start_deg, lon_start_deg;  /* waypoint at the start of the leg */
    double lat_end_deg, lon_end_deg;
    double distance_m;                    /* along the geodesic */
    double heading_rad, cog_rad;          /* true, clockwise from north */
    double stw_mps, sog_mps;
    double prop_rev_s, power_w;
    double fuel_kg;                       /* burnt on this leg */
    double hs_m, t1_s, wave_from_rad;     /* weather met (at the leg's midpoint in time) */
    double wind_speed_mps, wind_from_rad;
    double current_east_mps, current_north_mps;
    zm_leg_safety safety;
    char safety_detail[96];               /* worst phenomenon and its value, "" if none */
    char reduced_because[96];             /* why speed was reduced, "" if it was not */
} zm_leg;

typedef struct zm_voyage {
    char name[96];                        /* e.g. "minimum time" */
    char ship[96];
    int rhumb;                            /* 1: legs along rhumb lines (RTZ Loxodrome), 0:
                                             geodesics (Orthodrome) */
    int nlegs;
    zm_leg *legs;                         /* nlegs, owned (zm_voyage_free) */
    double t_depart_s, t_arrive_s;
    double distance_m, fuel_kg, co2_kg;
    double max_hs_m, max_wind_mps;
    zm_warnings warnings;
} zm_voyage;

/* Recomputes the totals (distance, times, fuel, CO2 with co2_per_fuel,
 * maxima) from the legs. The departure is the requested one: the first
 * leg's start less its wait (legs[0].wait_s), so that the duration
 * t_arrive_s - t_depart_s counts every wait. */
void zm_voyage_totals(zm_voyage *v, double co2_per_fuel);

/* The wait before leg i (0-based) at its start: legs[0].wait_s for the
 * first, the gap after the previous leg for the others (>= 0). */
double zm_voyage_wait_s(const zm_voyage *v, int i);

/* When the ship is at the start of leg i: the departure (i = 0) or the
 * arrival there, before any wait (legs[i].t_start_s - zm_voyage_wait_s). */
double zm_voyage_at_s(const zm_voyage *v, int i);

/* All the waits of the voyage (h: hours at the departure and on the way,
 * fuel: their idle fuel); either pointer may be NULL. */
void zm_voyage_waits(const zm_voyage *v, double *at_departure_s, double *on_the_way_s,
                     double *fuel_kg);

/* Frees the legs (not the struct); v may be NULL. */
void zm_voyage_free(zm_voyage *v);

#ifdef __cplusplus
}
#endif
#endif
