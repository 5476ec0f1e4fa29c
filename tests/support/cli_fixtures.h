/* Fixtures of the command-line tests: the calm synthetic forecast and the
 * short voyage along 42 N of test_cli_route.c and test_cli_report.c, the
 * 5-member NetCDF ensemble of the `route --ensemble` tests, and a number
 * read from the --json output. Header-only (static inline, Criterion), as
 * helpers.h: the benchmarks link the support objects without Criterion.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TESTS_CLI_FIXTURES_H
#define ZERMELO_TESTS_CLI_FIXTURES_H

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../helpers.h"
#include "ens_files.h"

/* A new temporary folder dir (helpers.h's temp_dir_make, tagged tag)
 * holding calm.nc: `zermelo synth --scenario calm` over 38..46 N,
 * 32..18 W at 0.5 deg for `hours` h; the test fails if synth fails. */
static inline void zt_calm_forecast(char *dir, size_t len, const char *tag, int hours)
{
    temp_dir_make(dir, len, tag);
    char a[256];
    snprintf(a, sizeof a,
             "synth --scenario calm --region 38,46,-32,-18 --res 0.5 --hours %d --out %s/calm.nc",
             hours, dir);
    run *r = zm(a);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
}

/* `zermelo route` of the bulk carrier on dir's calm.nc from 42 N 28 W to
 * 42 N 22 W (6 deg along 42 N, about 18 h at the service setting),
 * departing 2026-01-10T06:00Z, on a `resolution` deg grid (the option's
 * text), without the land mask, quiet, with the options `more`. */
static inline run *zt_calm_route(const char *dir, const char *resolution, const char *more)
{
    char a[1024];
    snprintf(a, sizeof a,
             "route --ship ships/bulker-185.ship --forecast %s/calm.nc --from 42,-28 --to 42,-22 "
             "--depart 2026-01-10T06:00Z --resolution %s --no-land --quiet %s",
             dir, resolution, more);
    return zm(a);
}

/* The 5-member ensemble of the `route --ensemble` tests at path: NetCDF
 * with a `number` dimension (members 0..4, tests/support/ens_files.h's
 * analytic fields, which differ by member) on a 1 deg grid over 46..34 N,
 * 46..24 W (13 x 23), 13 6-hourly steps from base_s; the test fails if it
 * cannot be written. */
static inline void zt_ens_cli_file(const char *path, double base_s)
{
    const zt_ens_grid g = {46.0, -46.0, 1.0, 13, 23};
    const int numbers[5] = {0, 1, 2, 3, 4};
    cr_assert_eq(zt_ens_write_netcdf(path, &g, "number", numbers, 5, 1, base_s, 6, 13), 0, "%s",
                 zt_ens_error);
}

/* The number after "key": at or after `from` in json (NAN if absent). */
static inline double zt_num_after(const char *from, const char *key)
{
    char pat[80];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = from ? strstr(from, pat) : NULL;
    return p ? strtod(p + strlen(pat), NULL) : (double)NAN;
}

#endif
