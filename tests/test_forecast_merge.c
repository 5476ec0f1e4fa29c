/* Forecast files that split one product by time (one file per forecast
 * step or per day, as NOMADS and the ECMWF open data serve them) are joined
 * in time when they share variable and grid.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "zermelo/zermelo.h"
#include "helpers.h"

Test(forecast_merge, files_split_in_time_are_joined)
{
    char dir[64];
    temp_dir_make(dir, sizeof dir, "merge");
    char p1[128], p2[128], p3[128];
    snprintf(p1, sizeof p1, "%s/day1.nc", dir);
    snprintf(p2, sizeof p2, "%s/day2.nc", dir);
    snprintf(p3, sizeof p3, "%s/day2b.nc", dir);
    zm_synth_params sp;
    zm_synth_defaults(&sp, ZM_SYNTH_UNIFORM_CURRENT);
    sp.lat_min_deg = 40;
    sp.lat_max_deg = 42;
    sp.lon_min_deg = -20;
    sp.lon_max_deg = -18;
    sp.res_deg = 1;
    sp.step_s = 6 * 3600;
    sp.duration_s = 18 * 3600; /* 4 steps: 00, 06, 12, 18 */
    sp.current_mps = 0.5;
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&sp, p1, &err), ZM_OK, "%s", err.msg);
    double t0 = sp.t_start_s;
    sp.t_start_s = t0 + 18 * 3600; /* 18 (again), 24, 30, 36 */
    sp.current_mps = 0.7;
    cr_assert_eq(zm_synth_write(&sp, p2, &err), ZM_OK, "%s", err.msg);
    const char *paths[] = {p2, p1}; /* order of the files does not matter for time */
    zm_forecast *fc = NULL;
    zm_warnings w = {0};
    cr_assert_eq(zm_forecast_open(paths, 2, NULL, &fc, &w, &err), ZM_OK, "%s", err.msg);
    const zm_field *cu = zm_forecast_field(fc, ZM_ROLE_CURRENT_U);
    cr_assert_not_null(cu);
    cr_assert_eq(cu->nt, 7, "steps 00..36 every 6 h, 18 h once: got %d", cu->nt);
    for (int k = 1; k < cu->nt; k++)
        cr_assert_float_eq(cu->time_s[k] - cu->time_s[k - 1], 6 * 3600.0, 1e-6);
    /* the step in both files comes from the file named first (day 2) */
    int dup = 0;
    for (int k = 0; k < w.count; k++)
        dup |= strstr(w.text[k], "in both") != NULL;
    cr_assert(dup, "a warning must name the shared step");
    zm_sample s;
    zm_forecast_sample(fc, t0 + 6 * 3600, 41, -19, &s);
    cr_assert_eq(s.current, ZM_SAMPLE_OK);
    cr_assert_float_eq(hypot(s.sea.current_east_mps, s.sea.current_north_mps), 0.5, 1e-5);
    zm_forecast_sample(fc, t0 + 30 * 3600, 41, -19, &s);
    cr_assert_float_eq(hypot(s.sea.current_east_mps, s.sea.current_north_mps), 0.7, 1e-5);
    zm_forecast_sample(fc, t0 + 18 * 3600, 41, -19, &s);
    cr_assert_float_eq(hypot(s.sea.current_east_mps, s.sea.current_north_mps), 0.7, 1e-5);
    zm_forecast_destroy(fc);
    /* a file that adds nothing new (same steps) is a duplicate: first wins */
    sp.current_mps = 0.9;
    cr_assert_eq(zm_synth_write(&sp, p3, &err), ZM_OK, "%s", err.msg);
    const char *dups[] = {p2, p3};
    zm_warnings_clear(&w);
    cr_assert_eq(zm_forecast_open(dups, 2, NULL, &fc, &w, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_forecast_field(fc, ZM_ROLE_CURRENT_U)->nt, 4);
    zm_forecast_sample(fc, t0 + 24 * 3600, 41, -19, &s);
    cr_assert_float_eq(hypot(s.sea.current_east_mps, s.sea.current_north_mps), 0.7, 1e-5);
    zm_forecast_destroy(fc);
    unlink(p1);
    unlink(p2);
    unlink(p3);
    rmdir(dir);
}
