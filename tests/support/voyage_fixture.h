/* Hand-made voyages of the route-file tests (test_route_io.c,
 * test_route_read.c): a voyage's frame with its legs allocated, and a leg
 * placed in space and time; each test fills in its own values.
 * Header-only (static inline, Criterion), as helpers.h: the benchmarks
 * link the support objects without Criterion.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TESTS_VOYAGE_FIXTURE_H
#define ZERMELO_TESTS_VOYAGE_FIXTURE_H

#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/voyage.h"

/* A voyage named name of ship `ship` (NULL: left empty) with n legs, all
 * zero (calloc; the test fails when out of memory). */
static inline zm_voyage zt_voyage_new(const char *name, const char *ship, int n)
{
    zm_voyage v;
    memset(&v, 0, sizeof v);
    if (name)
        snprintf(v.name, sizeof v.name, "%s", name);
    if (ship)
        snprintf(v.ship, sizeof v.ship, "%s", ship);
    v.nlegs = n;
    v.legs = calloc((size_t)n, sizeof *v.legs);
    cr_assert(v.legs);
    return v;
}

/* Leg l from (lat0, lon0) [deg] at t0_s to (lat1, lon1) at t1_s [s since
 * 1970]. */
static inline void zt_leg_place(zm_leg *l, double t0_s, double lat0, double lon0, double t1_s,
                                double lat1, double lon1)
{
    l->t_start_s = t0_s;
    l->t_end_s = t1_s;
    l->lat_start_deg = lat0;
    l->lon_start_deg = lon0;
    l->lat_end_deg = lat1;
    l->lon_end_deg = lon1;
}

#endif
