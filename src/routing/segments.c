/* The --via loop of the route planners (segments.h): one request's
 * segments between its waypoints, planned in turn by the grid search or the
 * isochrones.
 * SPDX-License-Identifier: MIT */
#include "segments.h"

#include <stdio.h>
#include <string.h>

/* Segment k (0 .. q->nvia) of q: from (lat, lon), leaving at t_s, to the
 * next waypoint or the destination, without via points. */
static zm_route_request segment_request(const zm_route_request *q, int k, double lat, double lon,
                                        double t_s)
{
    zm_route_request s = *q;
    s.nvia = 0;
    s.lat_from_deg = lat;
    s.lon_from_deg = lon;
    s.lat_to_deg = k < q->nvia ? q->via_lat_deg[k] : q->lat_to_deg;
    s.lon_to_deg = k < q->nvia ? q->via_lon_deg[k] : q->lon_to_deg;
    s.t_depart_s = t_s;
    return s;
}

/* err (code rc) prefixed with the segment it came from, where q has via
 * points: "segment 2 of 3 (to waypoint 44.000,-30.000): ...". */
static void segment_error(const zm_route_request *q, int k, const zm_route_request *s, int rc,
                          zm_error *err)
{
    if (q->nvia <= 0 || !err)
        return;
    char why[ZM_ERROR_MSG_LEN];
    snprintf(why, sizeof why, "%s", err->msg);
    zm_error_set(err, rc, "segment %d of %d (to %s %.3f,%.3f): %s", k + 1, q->nvia + 1,
                 k < q->nvia ? "waypoint" : "the destination", s->lat_to_deg, s->lon_to_deg, why);
}

int zm_route_segments(const zm_route_request *q, const char *name, zm_segment_planner plan_one,
                      void *ctx, zm_voyage *v, zm_error *err)
{
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", name);
    if (q->nvia < 0 || q->nvia > ZM_ROUTE_MAX_VIA)
        return zm_error_set(err, ZM_EINVAL, "between 0 and %d intermediate waypoints, got %d",
                            ZM_ROUTE_MAX_VIA, q->nvia);
    int rc = ZM_OK;
    double plat = q->lat_from_deg, plon = q->lon_from_deg;
    for (int k = 0; k <= q->nvia && !rc; k++) {
        zm_route_request sq = segment_request(
            q, k, plat, plon, v->nlegs ? v->legs[v->nlegs - 1].t_end_s : q->t_depart_s);
        int before = v->nlegs;
        rc = plan_one(ctx, k, &sq, v, err);
        if (rc)
            segment_error(q, k, &sq, rc, err);
        if (!rc && v->nlegs == before)
            rc = zm_error_set(err, ZM_EINVAL, "segment %d: waypoint repeats the previous one",
                              k + 1);
        plat = sq.lat_to_deg;
        plon = sq.lon_to_deg;
    }
    if (rc) {
        zm_voyage_free(v);
        return rc;
    }
    zm_voyage_totals(v, zm_leg_evaluator_ship(q->ev)->engine.co2_per_fuel);
    return ZM_OK;
}
