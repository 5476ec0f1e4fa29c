/* Fixtures of the route-search tests (test_route.c, test_isochrone.c,
 * test_refine.c): the request for a voyage on helpers.h's in-memory
 * forecasts, and the passage time in a uniform current by the vector
 * triangle. Header-only (static inline, Criterion), as helpers.h: the
 * benchmarks link the support objects without Criterion.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TESTS_ROUTE_FIXTURES_H
#define ZERMELO_TESTS_ROUTE_FIXTURES_H

#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "zermelo/zermelo.h"

/* The voyage from (la1, lo1) to (la2, lo2) [deg] on ev, departing
 * 2026-01-01T06Z (6 h after helpers.h's fields' start), on a res deg grid
 * with nb directions; the other members zero. */
static inline zm_route_request zt_route_request(const zm_leg_evaluator *ev, double la1, double lo1,
                                                double la2, double lo2, double res, int nb)
{
    zm_route_request q;
    memset(&q, 0, sizeof q);
    q.ev = ev;
    q.lat_from_deg = la1;
    q.lon_from_deg = lo1;
    q.lat_to_deg = la2;
    q.lon_to_deg = lo2;
    q.t_depart_s = 1767225600 + 6 * 3600;
    q.resolution_deg = res;
    q.neighbourhood = nb;
    return q;
}

/* The passage time [s] of ship s at its service rating due north along the
 * meridian from (la1, lo) to (la2, lo) in a uniform current (ce east, cn
 * north [m/s]), by the vector triangle: the speed through the water V from
 * the full solver heading north on that track (zm_speed_solve with
 * solve_track; the relative wind in a current differs from calm water, so
 * the solver, not the calm speed, gives it), the ground speed along the
 * track cn + sqrt(V^2 - ce^2), over the geodesic distance. */
static inline double zt_vector_triangle_s(const zm_ship *s, double ce, double cn, double la1,
                                          double la2, double lo)
{
    zm_error err = {0};
    zm_speed_request r;
    memset(&r, 0, sizeof r);
    r.ship = s;
    r.engine = zm_speed_default_setting(s);
    r.sea.current_east_mps = ce;
    r.sea.current_north_mps = cn;
    r.heading_rad = 0;
    r.solve_track = 1;
    zm_speed_result sr;
    cr_assert_eq(zm_speed_solve(&r, &sr, &err), ZM_OK, "%s", err.msg);
    double V = sr.stw_mps;
    double sog = cn + sqrt(V * V - ce * ce);
    double geo, a1, a2;
    zm_geo_inverse(la1, lo, la2, lo, &geo, &a1, &a2, NULL);
    return geo / sog;
}

#endif
