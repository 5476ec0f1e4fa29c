/* An in-memory forecast field on a regular grid for the forecast tests
 * (test_forecast.c, test_join.c): its grid and time axis set, its values
 * allocated for the test to fill. Header-only (static inline, Criterion),
 * as helpers.h: the benchmarks link the support objects without Criterion.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TESTS_FIELD_FIXTURE_H
#define ZERMELO_TESTS_FIELD_FIXTURE_H

#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/forecast.h"

/* A field of role `role` from "file" `file` (its variable the role's
 * name, units "SI") on nt x nlat x nlon points: latitudes lat0 + j dlat,
 * longitudes lon0 + i dlon [deg], times t0 + k dt [s since 1970]; data
 * allocated (nt * nlat * nlon values, index (k * nlat + j) * nlon + i) and
 * unset. The test fails when out of memory. */
static inline zm_field zt_field_grid(zm_field_role role, const char *file, int nt, double t0,
                                     double dt, int nlat, double lat0, double dlat, int nlon,
                                     double lon0, double dlon)
{
    zm_field f;
    memset(&f, 0, sizeof f);
    f.role = role;
    snprintf(f.file, sizeof f.file, "%s", file);
    snprintf(f.variable, sizeof f.variable, "%s", zm_field_role_name(role));
    snprintf(f.units, sizeof f.units, "SI");
    f.nt = nt;
    f.nlat = nlat;
    f.nlon = nlon;
    f.lat0_deg = lat0;
    f.dlat_deg = dlat;
    f.lon0_deg = lon0;
    f.dlon_deg = dlon;
    f.time_s = malloc((size_t)nt * sizeof *f.time_s);
    f.data = malloc((size_t)nt * (size_t)nlat * (size_t)nlon * sizeof *f.data);
    cr_assert(f.time_s && f.data);
    for (int k = 0; k < nt; k++)
        f.time_s[k] = t0 + k * dt;
    return f;
}

#endif
