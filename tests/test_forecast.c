/* Tests of the forecast container and sampler (src/weather/forecast.c), the
 * ISO 8601 times (src/core/isotime.c) and `zermelo forecast info|sample`.
 * Expected values are hand-computed from the interpolation formulas
 * (bilinear in space, linear in time, directions as unit vectors) or come
 * from the sources named at each test.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include "support/field_fixture.h"
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "zermelo/isotime.h"
#include "../src/weather/weather_internal.h"
#include "zermelo/forecast.h"
#include "zermelo/waves.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180)
#define DATA_DIR ZM_SOURCE_DIR "/../shared/data"
#define T0 1689847200.0 /* 2023-07-20T10:00:00Z (date -u -d ... +%s) */
/* The sampler weighs in single precision (packed float lanes): relative
 * rounding about 1e-7 per operation, so 1e-5 absolute on values of order 1-10. */
#define STOL 1e-5

/* A field with role r on nt x nlat x nlon, times T0 + k*dt_s, values from fn. */
static zm_field make(zm_field_role r, int nt, double dt_s, int nlat, double lat0, double dlat,
                     int nlon, double lon0, double dlon,
                     double (*fn)(int k, int j, int i))
{
    zm_field f = zt_field_grid(r, "mem", nt, T0, dt_s, nlat, lat0, dlat, nlon, lon0, dlon);
    for (int k = 0; k < nt; k++)
        for (int j = 0; j < nlat; j++)
            for (int i = 0; i < nlon; i++)
                f.data[((size_t)k * nlat + j) * nlon + i] = (float)fn(k, j, i);
    return f;
}

static zm_forecast *new_fc(void)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    return fc;
}

static void add_ok(zm_forecast *fc, zm_field f)
{
    zm_error err = {0};
    int rc = zm_forecast_add_field(fc, &f, &err);
    cr_assert_eq(rc, ZM_OK, "add_field: %s", err.msg);
}

static double sample(const zm_forecast *fc, zm_field_role r, double t, double lat, double lon,
                     zm_sample_status want)
{
    double v = -1;
    zm_sample_status st = zm_forecast_sample_role(fc, r, t, lat, lon, &v);
    cr_assert_eq(st, want, "status %s, expected %s at t=%g lat=%g lon=%g",
                 zm_sample_status_name(st), zm_sample_status_name(want), t - T0, lat, lon);
    return v;
}

/* angle difference wrapped to (-pi, pi] */
static double dang(double a, double b) { return remainder(a - b, 2 * PI); }

/* ---- interpolation ------------------------------------------------------ */

/* Corners 1, 2, 3, 5 at the first time and twice that at the second. */
static double corners(int k, int j, int i)
{
    static const double c[2][2] = {{1, 2}, {3, 5}};
    return (k + 1) * c[j][i];
}

Test(forecast, bilinear_and_time_hand_computed)
{
    zm_forecast *fc = new_fc();
    /* lat 10, 12; lon 20, 24; times T0, T0 + 6 h */
    add_ok(fc, make(ZM_ROLE_HS, 2, 21600, 2, 10, 2, 2, 20, 4, corners));
    /* x = 0.25 (lon 21), y = 0.5 (lat 11), s = 0.25 (1.5 h):
     * t0: 0.375*1 + 0.125*2 + 0.375*3 + 0.125*5 = 2.375; t1: 4.75;
     * 0.75*2.375 + 0.25*4.75 = 2.96875 */
    double v = sample(fc, ZM_ROLE_HS, T0 + 5400, 11, 21, ZM_SAMPLE_OK);
    cr_assert_float_eq(v, 2.96875, STOL, "got %.7f", v);
    /* grid nodes give the node value exactly (weights 1 and 0) */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 12, 24, ZM_SAMPLE_OK), 5.0, STOL);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0 + 21600, 10, 20, ZM_SAMPLE_OK), 2.0, STOL);
    /* the far edges are inside: last time, last lat, last lon */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0 + 21600, 12, 24, ZM_SAMPLE_OK), 10.0, STOL);
    /* middle of the cell at mid time: mean of corners 2.75, times 1.5 */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0 + 10800, 11, 22, ZM_SAMPLE_OK), 4.125, STOL);
    zm_forecast_destroy(fc);
}

/* A bilinear function of lat, lon and linear in t is reproduced exactly
 * anywhere in the grid (the invariant of bilinear interpolation). */
static double bilin(int k, int j, int i)
{
    double lat = -3 + 0.5 * j, lon = 100 + 0.25 * i, h = 3.0 * k;
    return 2.385 + 0.31 * lat - 0.17 * lon + 0.013 * lat * lon + 0.021 * h;
}

Test(forecast, bilinear_function_reproduced_on_uneven_times)
{
    zm_forecast *fc = new_fc();
    zm_field f = make(ZM_ROLE_WIND_U, 4, 10800, 9, -3, 0.5, 17, 100, 0.25, bilin);
    f.time_s[3] = T0 + 4 * 10800.0; /* steps 3, 3, 6 h: the non-uniform path */
    for (int j = 0; j < 9; j++)
        for (int i = 0; i < 17; i++) {
            double lat = -3 + 0.5 * j, lon = 100 + 0.25 * i;
            f.data[(3 * 9 + j) * 17 + i] =
                (float)(2.385 + 0.31 * lat - 0.17 * lon + 0.013 * lat * lon + 0.021 * 12);
        }
    add_ok(fc, f);
    for (int n = 0; n < 200; n++) {
        double t = T0 + 43200.0 * n / 199, lat = -3 + 4.0 * ((n * 37) % 199) / 198;
        double lon = 100 + 4.0 * ((n * 91) % 199) / 198;
        double want = 2.385 + 0.31 * lat - 0.17 * lon + 0.013 * lat * lon + 0.021 * (t - T0) / 3600;
        double v = sample(fc, ZM_ROLE_WIND_U, t, lat, lon, ZM_SAMPLE_OK);
        /* values up to ~2: float data and weights, 1e-5 */
        cr_assert(fabs(v - want) < 2 * STOL, "n=%d: %.7f vs %.7f", n, v, want);
    }
    zm_forecast_destroy(fc);
}

/* ---- directions --------------------------------------------------------- */

static double dir_350_10(int k, int j, int i)
{
    (void)k;
    (void)j;
    return (i == 0 ? 350 : 10) * DEG;
}

Test(forecast, wave_direction_across_north)
{
    zm_forecast *fc = new_fc();
    add_ok(fc, make(ZM_ROLE_WAVE_FROM, 1, 0, 2, 0, 1, 2, 0, 1, dir_350_10));
    /* halfway between 350 and 10 deg: 0 deg (an arithmetic mean would say 180) */
    double v = sample(fc, ZM_ROLE_WAVE_FROM, T0, 0.5, 0.5, ZM_SAMPLE_OK);
    cr_assert(fabs(dang(v, 0)) < 1e-6, "got %.6f deg", v / DEG);
    cr_assert(v >= 0 && v < 2 * PI);
    /* weights 0.75 on 350 and 0.25 on 10 deg: atan2(-0.5 sin 10, cos 10)
     * = -atan(0.5 tan 10 deg) = -5.0383 deg -> 354.9617 deg (hand-computed) */
    double want = 2 * PI - atan(0.5 * tan(10 * DEG));
    v = sample(fc, ZM_ROLE_WAVE_FROM, T0, 0.3, 0.25, ZM_SAMPLE_OK);
    cr_assert(fabs(dang(v, want)) < 1e-6, "got %.6f deg, want %.6f", v / DEG, want / DEG);
    zm_forecast_destroy(fc);
}

static double g_angle;
static double const_angle(int k, int j, int i)
{
    (void)k;
    (void)j;
    (void)i;
    return g_angle;
}
static double g_u, g_v;
static double const_u(int k, int j, int i)
{
    (void)k;
    (void)j;
    (void)i;
    return g_u;
}
static double const_v(int k, int j, int i)
{
    (void)k;
    (void)j;
    (void)i;
    return g_v;
}

/* The sampler's own atan2 against libm's on a full turn of directions
 * (oracle test): stored as float cos/sin, read back within 1e-6 rad. */
Test(forecast, direction_round_trip_full_turn)
{
    for (int n = 0; n < 720; n++) {
        g_angle = (n * 0.5 + 0.123) * DEG;
        zm_forecast *fc = new_fc();
        add_ok(fc, make(ZM_ROLE_WAVE_FROM, 1, 0, 1, 5, 1, 1, 5, 1, const_angle));
        double v = sample(fc, ZM_ROLE_WAVE_FROM, T0, 5, 5, ZM_SAMPLE_OK);
        cr_assert(fabs(dang(v, g_angle)) < 1e-6, "%.4f deg read as %.7f", g_angle / DEG, v / DEG);
        zm_forecast_destroy(fc);
    }
}

Test(forecast, wind_speed_and_from_direction_from_components)
{
    /* (u, v) -> speed, "from" (meteorological: opposite to the vector):
     * (-5, 0) blows west, from east 90 deg; (3, 4) blows to 36.87 deg, from
     * 216.87 deg; (0, -7) blows south, from north 0 deg. Then a sweep against
     * libm's atan2(-u, -v). */
    const double cases[][4] = {
        {-5, 0, 5, 90}, {3, 4, 5, 180 + atan2(3, 4) / DEG}, {0, -7, 7, 0}, {2.385, 0, 2.385, 270}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0] + 360; c++) {
        double want_speed, want_from;
        if (c < 4) {
            g_u = cases[c][0];
            g_v = cases[c][1];
            want_speed = cases[c][2];
            want_from = cases[c][3] * DEG;
        } else {
            double a = ((double)(c - 4) + 0.37) * DEG;
            g_u = 11.3 * sin(a);
            g_v = 11.3 * cos(a);
            want_speed = hypot((float)g_u, (float)g_v);
            want_from = atan2(-(double)(float)g_u, -(double)(float)g_v);
        }
        zm_forecast *fc = new_fc();
        add_ok(fc, make(ZM_ROLE_WIND_U, 1, 0, 1, 0, 1, 1, 0, 1, const_u));
        add_ok(fc, make(ZM_ROLE_WIND_V, 1, 0, 1, 0, 1, 1, 0, 1, const_v));
        zm_sample s;
        zm_forecast_sample(fc, T0, 0, 0, &s);
        cr_assert_eq(s.wind, ZM_SAMPLE_OK);
        cr_assert_eq(s.waves, ZM_SAMPLE_ABSENT);
        cr_assert_eq(s.current, ZM_SAMPLE_ABSENT);
        cr_assert_float_eq(s.sea.wind_speed_mps, want_speed, 1e-5 * want_speed, "case %zu", c);
        cr_assert(fabs(dang(s.sea.wind_from_rad, want_from)) < 1e-9,
                  "case %zu: from %.9f deg, want %.9f", c, s.sea.wind_from_rad / DEG,
                  want_from / DEG);
        cr_assert(s.sea.wind_from_rad >= 0 && s.sea.wind_from_rad < 2 * PI);
        zm_forecast_destroy(fc);
    }
}

/* ---- coasts: NaN corners ------------------------------------------------ */

static double nan_corner(int k, int j, int i)
{
    if (j == 1 && i == 1)
        return k == 0 ? (double)NAN : 7;
    return 1 + j * 2 + i; /* 1, 2 / 3, NaN(t0) */
}

Test(forecast, nan_corners_reweighted)
{
    zm_forecast *fc = new_fc();
    add_ok(fc, make(ZM_ROLE_HS, 2, 3600, 2, 0, 1, 2, 0, 1, nan_corner));
    const zm_field *f = zm_forecast_field(fc, ZM_ROLE_HS);
    cr_assert_float_eq(f->missing_share, 1.0 / 8, 1e-12);
    /* cell centre at t0: the three valid corners with equal weights: (1+2+3)/3 */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0.5, 0.5, ZM_SAMPLE_OK), 2.0, STOL);
    /* x = 0.25, y = 0.5 at t0: weights 0.375, 0.125, 0.375 -> (0.375 + 0.25 +
     * 1.125)/0.875 = 2.0 */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0.5, 0.25, ZM_SAMPLE_OK), 2.0, STOL);
    /* halfway in time at the centre: t0 corners 1,2,3 (NaN) and t1 corners
     * 1,2,3,7, each weight 1/8: (6 + 13)/8 / (7/8) = 19/7 */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0 + 1800, 0.5, 0.5, ZM_SAMPLE_OK), 19.0 / 7,
                       STOL);
    /* exactly on the NaN node at t0: the only corner with weight is missing */
    sample(fc, ZM_ROLE_HS, T0, 1, 1, ZM_SAMPLE_NO_DATA);
    /* a valid node next to it is unaffected */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 1, 0, ZM_SAMPLE_OK), 3.0, STOL);
    zm_forecast_destroy(fc);
}

static double all_nan(int k, int j, int i)
{
    (void)k;
    return j == 0 && i == 0 ? 1.5 : (double)NAN;
}

Test(forecast, no_valid_corner_is_no_data_and_zero)
{
    zm_forecast *fc = new_fc();
    add_ok(fc, make(ZM_ROLE_HS, 1, 0, 3, 0, 1, 3, 0, 1, all_nan));
    add_ok(fc, make(ZM_ROLE_T1, 1, 0, 3, 0, 1, 3, 0, 1, all_nan));
    add_ok(fc, make(ZM_ROLE_WAVE_FROM, 1, 0, 3, 0, 1, 3, 0, 1, all_nan));
    zm_sample s;
    zm_forecast_sample(fc, T0, 1.5, 1.5, &s); /* cell (1..2, 1..2): all NaN */
    cr_assert_eq(s.waves, ZM_SAMPLE_NO_DATA);
    cr_assert(s.sea.hs_m == 0 && s.sea.t1_s == 0 && s.sea.wave_from_rad == 0);
    zm_forecast_sample(fc, T0, 0.5, 0.5, &s); /* one valid corner of four */
    cr_assert_eq(s.waves, ZM_SAMPLE_OK);
    cr_assert_float_eq(s.sea.hs_m, 1.5, STOL);
    cr_assert_eq(s.wind, ZM_SAMPLE_ABSENT);
    zm_forecast_destroy(fc);
}

/* ---- outside ------------------------------------------------------------ */

static double one(int k, int j, int i)
{
    (void)k;
    (void)j;
    (void)i;
    return 1.25;
}

Test(forecast, outside_in_time_and_space_is_explicit)
{
    zm_forecast *fc = new_fc();
    /* lat 50..52, lon -5..-1, T0..T0+6h */
    add_ok(fc, make(ZM_ROLE_HS, 3, 10800, 3, 50, 1, 5, -5, 1, one));
    sample(fc, ZM_ROLE_HS, T0 - 1, 51, -3, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0 + 21601, 51, -3, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 49.99, -3, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 52.01, -3, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 51, -5.01, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 51, -0.99, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 51, 180, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, NAN, 51, -3, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, NAN, -3, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 51, INFINITY, ZM_SAMPLE_OUTSIDE);
    /* the edges themselves are inside; -5 + 360 is the same meridian */
    sample(fc, ZM_ROLE_HS, T0 + 21600, 52, -1, ZM_SAMPLE_OK);
    sample(fc, ZM_ROLE_HS, T0, 50, 355, ZM_SAMPLE_OK);
    sample(fc, ZM_ROLE_T1, T0, 51, -3, ZM_SAMPLE_ABSENT);
    zm_sample s;
    /* a part lacking a field is absent, whatever its other fields say */
    zm_forecast_sample(fc, T0 + 30000, 51, -3, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_ABSENT);
    zm_forecast_destroy(fc);
}

/* ---- longitude ---------------------------------------------------------- */

static double lon_index(int k, int j, int i)
{
    (void)k;
    (void)j;
    return i;
}

Test(forecast, periodic_grid_wraps_any_longitude)
{
    zm_forecast *fc = new_fc();
    /* global 1-deg grid from 0 to 359 (360 columns, no seam column) */
    zm_field f = make(ZM_ROLE_HS, 1, 0, 3, -1, 1, 360, 0, 1, lon_index);
    add_ok(fc, f);
    cr_assert_eq(zm_forecast_field(fc, ZM_ROLE_HS)->periodic, 1, "nlon*dlon = 360 is periodic");
    /* across the seam: columns 359 (value 359) and 0 (value 0), x = 0.5 */
    const double seam[] = {359.5, -0.5, 719.5, -360.5, 1079.5};
    for (size_t k = 0; k < sizeof seam / sizeof seam[0]; k++)
        cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0, seam[k], ZM_SAMPLE_OK), 179.5, 1e-4,
                           "lon %g", seam[k]);
    /* -190 is 170 deg east; 370.25 is 10.25 */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0, -190, ZM_SAMPLE_OK), 170.0, 1e-4);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0, 370.25, ZM_SAMPLE_OK), 10.25, 1e-4);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0, -179.75, ZM_SAMPLE_OK), 180.25, 1e-4);
    zm_forecast_destroy(fc);
}

Test(forecast, grid_starting_at_minus_180)
{
    zm_forecast *fc = new_fc();
    /* CMEMS-like -180..179 (1 deg): column i is lon -180 + i */
    add_ok(fc, make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 360, -180, 1, lon_index));
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0, 179.5, ZM_SAMPLE_OK), 179.5, 1e-4);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0, 190, ZM_SAMPLE_OK), 10.0, 1e-4);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 0, 0.25, ZM_SAMPLE_OK), 180.25, 1e-4);
    zm_forecast_destroy(fc);
}

Test(forecast, regional_grid_across_the_antimeridian)
{
    zm_forecast *fc = new_fc();
    /* 170 E .. 170 W as 170..190 every 5 deg: values 0..4 */
    add_ok(fc, make(ZM_ROLE_HS, 1, 0, 2, 30, 1, 5, 170, 5, lon_index));
    cr_assert_eq(zm_forecast_field(fc, ZM_ROLE_HS)->periodic, 0);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 30, -175, ZM_SAMPLE_OK), 3.0, 1e-5);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 30, 185, ZM_SAMPLE_OK), 3.0, 1e-5);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 30, 179, ZM_SAMPLE_OK), 1.8, 1e-5);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 30, -179, ZM_SAMPLE_OK), 2.2, 1e-5);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 30, 530, ZM_SAMPLE_OK), 0.0, 1e-5);
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 30, -170, ZM_SAMPLE_OK), 4.0, 1e-5);
    sample(fc, ZM_ROLE_HS, T0, 30, -165, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 30, 169, ZM_SAMPLE_OUTSIDE);
    sample(fc, ZM_ROLE_HS, T0, 30, 0, ZM_SAMPLE_OUTSIDE);
    zm_forecast_destroy(fc);
}

/* ---- each role from its own field -------------------------------------- */

static double lat_plus_time(int k, int j, int i)
{
    (void)i;
    return 10 * k + j;
}

Test(forecast, roles_keep_their_own_grids_and_times)
{
    zm_forecast *fc = new_fc();
    /* hs: 1-deg grid at 40..44, 3-hourly x 3; t1: 0.5-deg grid 41..43, hourly x 4 */
    add_ok(fc, make(ZM_ROLE_HS, 3, 10800, 5, 40, 1, 5, 0, 1, lat_plus_time));
    add_ok(fc, make(ZM_ROLE_T1, 4, 3600, 5, 41, 0.5, 5, 0, 0.5, lat_plus_time));
    add_ok(fc, make(ZM_ROLE_WAVE_FROM, 1, 0, 2, 40, 10, 2, 0, 10, one));
    /* the wave direction has one time only: sampled at T0 it is inside */
    zm_sample s;
    /* at T0 + 1.5 h, lat 42.25: hs j = 2.25, k = 0.5 -> 5 + 2.25;
     * t1 j = 2.5, k = 1.5 -> 15 + 2.5 */
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0 + 5400, 42.25, 1, ZM_SAMPLE_OK), 7.25, STOL);
    cr_assert_float_eq(sample(fc, ZM_ROLE_T1, T0 + 5400, 42.25, 1, ZM_SAMPLE_OK), 17.5, STOL);
    zm_forecast_sample(fc, T0, 42.25, 1, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_OK);
    cr_assert_float_eq(s.sea.hs_m, 2.25, STOL);
    cr_assert_float_eq(s.sea.t1_s, 2.5, STOL);
    /* hs covers 6 h, t1 only 3 h: at 4 h waves are outside (t1) */
    sample(fc, ZM_ROLE_HS, T0 + 14400, 42, 1, ZM_SAMPLE_OK);
    sample(fc, ZM_ROLE_T1, T0 + 14400, 42, 1, ZM_SAMPLE_OUTSIDE);
    zm_forecast_sample(fc, T0 + 14400, 42, 1, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_OUTSIDE);
    cr_assert(s.sea.hs_m == 0, "parts not OK are zero");
    /* lat 40.5: inside hs's grid, outside t1's */
    sample(fc, ZM_ROLE_T1, T0, 40.5, 1, ZM_SAMPLE_OUTSIDE);
    zm_forecast_destroy(fc);
}

Test(forecast, time_range_is_the_common_window)
{
    zm_forecast *fc = new_fc();
    double a, b;
    add_ok(fc, make(ZM_ROLE_HS, 5, 3600, 2, 0, 1, 2, 0, 1, one));
    cr_assert_eq(zm_forecast_time_range(fc, &a, &b), ZM_EINVAL, "no t1, wave_from yet");
    add_ok(fc, make(ZM_ROLE_T1, 3, 7200, 2, 0, 1, 2, 0, 1, one));
    add_ok(fc, make(ZM_ROLE_WAVE_FROM, 4, 3600, 2, 0, 1, 2, 0, 1, one));
    cr_assert_eq(zm_forecast_time_range(fc, &a, &b), ZM_OK);
    cr_assert(a == T0 && b == T0 + 3 * 3600, "%g..%g", a - T0, b - T0);
    zm_field w = make(ZM_ROLE_WIND_U, 2, 3600, 2, 0, 1, 2, 0, 1, one);
    w.time_s[0] += 3600;
    w.time_s[1] += 3600;
    add_ok(fc, w);
    cr_assert_eq(zm_forecast_time_range(fc, &a, &b), ZM_OK);
    cr_assert(a == T0 + 3600 && b == T0 + 7200);
    zm_field c = make(ZM_ROLE_CURRENT_U, 1, 0, 2, 0, 1, 2, 0, 1, one);
    c.time_s[0] = T0 + 86400;
    add_ok(fc, c);
    cr_assert_eq(zm_forecast_time_range(fc, &a, &b), ZM_ERANGE, "disjoint windows");
    zm_forecast_destroy(fc);
}

/* ---- errors of add_field ------------------------------------------------ */

static void add_fails(zm_forecast *fc, zm_field f, int code, const char *needle)
{
    zm_error err = {0};
    zm_field copy = f;
    int rc = zm_forecast_add_field(fc, &copy, &err);
    cr_assert_eq(rc, code, "rc %d (%s), expected %d", rc, err.msg, code);
    cr_assert(strstr(err.msg, needle), "message '%s' lacks '%s'", err.msg, needle);
    cr_assert(copy.data == NULL && copy.time_s == NULL, "ownership passes also on error");
}

Test(forecast, add_field_rejects_bad_fields)
{
    zm_forecast *fc = new_fc();
    zm_field f = make(ZM_ROLE_HS, 3, 3600, 2, 0, 1, 2, 0, 1, one);
    f.time_s[2] = f.time_s[1];
    add_fails(fc, f, ZM_EINVAL, "not strictly increasing");
    f = make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, one);
    f.dlat_deg = -1;
    add_fails(fc, f, ZM_EINVAL, "must be positive");
    f = make(ZM_ROLE_HS, 1, 0, 3, 89, 1, 2, 0, 1, one);
    add_fails(fc, f, ZM_ERANGE, "leave -90..90");
    f = make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 361, 0, 1, one);
    add_fails(fc, f, ZM_ERANGE, "more than 360");
    f = make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 10, 0, 1, one);
    f.periodic = 1;
    add_fails(fc, f, ZM_EINVAL, "periodic");
    f = make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, one);
    f.data[3] = INFINITY;
    add_fails(fc, f, ZM_ERANGE, "infinite");
    f = make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, one);
    f.role = ZM_ROLE_COUNT;
    add_fails(fc, f, ZM_EINVAL, "role");
    f = make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, one);
    f.nlat = 0;
    add_fails(fc, f, ZM_EINVAL, "empty grid");
    add_ok(fc, make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, one));
    f = make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, one);
    snprintf(f.variable, sizeof f.variable, "swh");
    add_fails(fc, f, ZM_EINVAL, "already has hs");
    zm_forecast_destroy(fc);
    zm_forecast_destroy(NULL);
    cr_assert_null(zm_forecast_field(NULL, ZM_ROLE_HS));
}

Test(forecast, names_of_roles_and_statuses)
{
    for (int r = 0; r < ZM_ROLE_COUNT; r++)
        cr_assert_eq(zm_field_role_parse(zm_field_role_name((zm_field_role)r)), r);
    cr_assert_eq(zm_field_role_parse("swh"), -1);
    cr_assert_null(zm_field_role_name(ZM_ROLE_COUNT));
    cr_assert_str_eq(zm_sample_status_name(ZM_SAMPLE_NO_DATA), "no data");
    cr_assert_str_eq(zm_sample_status_name(ZM_SAMPLE_OUTSIDE), "outside");
    cr_assert_str_eq(zm_sample_status_name(ZM_SAMPLE_OK), "ok");
}

/* ---- T1 ----------------------------------------------------------------- */

typedef struct mom_par {
    int n;
    zm_spectrum_kind kind;
} mom_par;

static double mom_f(double w, void *p)
{
    const mom_par *m = p;
    return pow(w, m->n) * zm_spectrum(m->kind, 2.385, 7.3, w);
}

static double moment(zm_spectrum_kind kind, int n)
{
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
    mom_par p = {n, kind};
    gsl_function F = {mom_f, &p};
    double r = 0, e = 0;
    int rc = gsl_integration_qagiu(&F, 1e-6, 0, 1e-11, 1000, ws, &r, &e);
    gsl_integration_workspace_free(ws);
    cr_assert_eq(rc, 0, "GSL integration failed");
    return r;
}

/* ITTC (1978) two-parameter spectrum in T1 (ITTC 7.5-02-07-01.1): Tz = 0.921 T1
 * and Tp = 1.296 T1 [PUB]; Tm-1,0/T1 from the moments [CALC]. Integrating
 * the library's spectrum (Hs 2.385 m, T1 7.3 s) with GSL: */
Test(forecast, t1_ratios_from_the_spectrum_moments)
{
    double m_1 = moment(ZM_SPECTRUM_ITTC, -1), m0 = moment(ZM_SPECTRUM_ITTC, 0);
    double m1 = moment(ZM_SPECTRUM_ITTC, 1), m2 = moment(ZM_SPECTRUM_ITTC, 2);
    double t1 = 2 * PI * m0 / m1, tm10 = 2 * PI * m_1 / m0, tz = 2 * PI * sqrt(m0 / m2);
    /* T1 of the spectrum is its nominal T1 within the 691/173 rounding (0.01 %) */
    cr_assert_float_eq(t1, 7.3, 7.3 * 2e-4, "T1 %.5f", t1);
    /* Tm-1,0/T1 = Gamma(5/4)Gamma(3/4) = pi/(2 sqrt2) = 1.110721: integration to 1e-6 */
    cr_assert_float_eq(tm10 / t1, PI / (2 * sqrt(2.0)), 1e-6, "Tm-1,0/T1 %.7f", tm10 / t1);
    /* ITTC's rounded 0.921: 0.92044 from the moments, within 6e-4 */
    cr_assert_float_eq(tz / t1, 0.921, 1e-3, "Tz/T1 %.6f", tz / t1);
    /* peak of S: w_p = (4B/5)^(1/4) with B = 691/T1^4 -> Tp/T1 = 1.29572 */
    double tp = 2 * PI / pow(4.0 * 691.0 / (5 * pow(7.3, 4)), 0.25);
    cr_assert_float_eq(tp / 7.3, 1.296, 1e-3, "Tp/T1 %.6f", tp / 7.3);
    cr_assert(fabs(zm_spectrum(ZM_SPECTRUM_ITTC, 2.385, 7.3, 2 * PI / tp * 1.001) -
                   zm_spectrum(ZM_SPECTRUM_ITTC, 2.385, 7.3, 2 * PI / tp * 0.999)) <
              1e-3 * zm_spectrum(ZM_SPECTRUM_ITTC, 2.385, 7.3, 2 * PI / tp));
}

static double g_period;
static double period(int k, int j, int i)
{
    (void)k;
    (void)j;
    (void)i;
    return g_period;
}

static double derived_t1(zm_field_role src, double value, const char *needle)
{
    g_period = value;
    zm_forecast *fc = new_fc();
    add_ok(fc, make(src, 1, 0, 2, 0, 1, 2, 0, 1, period));
    zm_warnings w = {0};
    zm_error err = {0};
    cr_assert_eq(zm_forecast_derive_t1(fc, &w, &err), ZM_OK, "%s", err.msg);
    const zm_field *t1 = zm_forecast_field(fc, ZM_ROLE_T1);
    cr_assert_not_null(t1);
    cr_assert(strstr(t1->conversion, needle), "conversion '%s'", t1->conversion);
    cr_assert_str_eq(t1->variable, zm_field_role_name(src), "keeps the source's variable");
    cr_assert(w.count == 1 && strstr(w.text[0], needle), "warning says so");
    cr_assert_not_null(zm_forecast_field(fc, src), "the source stays");
    double v = sample(fc, ZM_ROLE_T1, T0, 0.5, 0.5, ZM_SAMPLE_OK);
    zm_forecast_destroy(fc);
    return v;
}

Test(forecast, t1_derived_from_each_period)
{
    /* ITTC (1978) spectrum: Tp = 1.296 T1 -> Tp 10.368 s is T1 8 s */
    cr_assert_float_eq(derived_t1(ZM_ROLE_TP, 10.368, "Tp -> T1"), 8.0, STOL);
    /* Tz = 0.921 T1 -> T1 = 7.368/0.921 = 8.0 */
    cr_assert_float_eq(derived_t1(ZM_ROLE_TM02, 7.368, "Tm02 -> T1"), 8.0, STOL);
    /* Tm-1,0 = 1.110721 T1 (moments above) -> 8.88577 s is T1 8.0 */
    cr_assert_float_eq(derived_t1(ZM_ROLE_TM10, 8.0 * PI / (2 * sqrt(2.0)), "Tm-1,0 -> T1"), 8.0,
                       STOL);
}

Test(forecast, t1_priority_given_then_tm10_tm02_tp)
{
    zm_warnings w = {0};
    zm_error err = {0};
    zm_forecast *fc = new_fc();
    g_period = 10.368;
    add_ok(fc, make(ZM_ROLE_TP, 1, 0, 2, 0, 1, 2, 0, 1, period));
    g_period = 7.368;
    add_ok(fc, make(ZM_ROLE_TM02, 1, 0, 2, 0, 1, 2, 0, 1, period));
    g_period = 9.0;
    add_ok(fc, make(ZM_ROLE_TM10, 1, 0, 2, 0, 1, 2, 0, 1, period));
    cr_assert_eq(zm_forecast_derive_t1(fc, &w, &err), ZM_OK);
    cr_assert(strstr(zm_forecast_field(fc, ZM_ROLE_T1)->conversion, "Tm-1,0"));
    cr_assert_float_eq(sample(fc, ZM_ROLE_T1, T0, 0, 0, ZM_SAMPLE_OK), 9.0 * 2 * sqrt(2.0) / PI,
                       STOL);
    zm_forecast_destroy(fc);

    fc = new_fc();
    g_period = 10.368;
    add_ok(fc, make(ZM_ROLE_TP, 1, 0, 2, 0, 1, 2, 0, 1, period));
    g_period = 7.368;
    add_ok(fc, make(ZM_ROLE_TM02, 1, 0, 2, 0, 1, 2, 0, 1, period));
    cr_assert_eq(zm_forecast_derive_t1(fc, &w, &err), ZM_OK);
    cr_assert(strstr(zm_forecast_field(fc, ZM_ROLE_T1)->conversion, "Tm02"));
    zm_forecast_destroy(fc);

    /* a T1 in the files is taken as it is */
    fc = new_fc();
    g_period = 6.5;
    add_ok(fc, make(ZM_ROLE_T1, 1, 0, 2, 0, 1, 2, 0, 1, period));
    g_period = 10.368;
    add_ok(fc, make(ZM_ROLE_TP, 1, 0, 2, 0, 1, 2, 0, 1, period));
    zm_warnings_clear(&w);
    cr_assert_eq(zm_forecast_derive_t1(fc, &w, &err), ZM_OK);
    cr_assert_str_eq(zm_forecast_field(fc, ZM_ROLE_T1)->conversion, "");
    cr_assert_eq(w.count, 0);
    cr_assert_float_eq(sample(fc, ZM_ROLE_T1, T0, 0, 0, ZM_SAMPLE_OK), 6.5, STOL);
    /* the other periods are sampled from their own data */
    cr_assert_float_eq(sample(fc, ZM_ROLE_TP, T0, 0.5, 0.5, ZM_SAMPLE_OK), 10.368, STOL);
    zm_forecast_destroy(fc);

    /* nothing to derive from: no T1, no error */
    fc = new_fc();
    cr_assert_eq(zm_forecast_derive_t1(fc, &w, &err), ZM_OK);
    cr_assert_null(zm_forecast_field(fc, ZM_ROLE_T1));
    zm_forecast_destroy(fc);
}

/* Hs 0.25, 1, 2.25, 4 m at the corners (T1 1.93, 3.86, 5.79, 7.72 s). */
static double hs_squares(int k, int j, int i)
{
    (void)k;
    double r = 0.5 * (1 + i + 2 * j);
    return r * r;
}

/* --t1-from-hs: T1 = 3.86 sqrt(Hs) at every grid point (IMO MEPC.1/Circ.796,
 * Part 1, 2.3.3), stated in the field, a warning and zm_forecast_t1_from_hs. */
Test(forecast, t1_from_hs_where_the_files_have_no_period)
{
    zm_warnings w = {0};
    zm_error err = {0};
    zm_forecast *fc = new_fc();
    add_ok(fc, make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, hs_squares));
    /* no period: zm_forecast_derive_t1 derives nothing */
    cr_assert_eq(zm_forecast_derive_t1(fc, &w, &err), ZM_OK);
    cr_assert_null(zm_forecast_field(fc, ZM_ROLE_T1));
    cr_assert_eq(zm_forecast_t1_from_hs(fc), 0);
    cr_assert_eq(zm_forecast_derive_t1_from_hs(fc, &w, &err), ZM_OK, "%s", err.msg);
    const zm_field *t1 = zm_forecast_field(fc, ZM_ROLE_T1);
    cr_assert_not_null(t1);
    cr_assert_eq(zm_forecast_t1_from_hs(fc), 1);
    cr_assert(strstr(t1->conversion, "Hs -> T1") && strstr(t1->conversion, "3.86 sqrt(Hs)") &&
                  strstr(t1->conversion, "MEPC.1/Circ.796"),
              "conversion '%s'", t1->conversion);
    cr_assert_str_eq(t1->variable, "hs", "keeps the source's variable");
    cr_assert(w.count == 1 && strstr(w.text[0], "derived from Hs") &&
                  strstr(w.text[0], "MEPC.1/Circ.796"),
              "warning: %s", w.count ? w.text[0] : "(none)");
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            double hs = hs_squares(0, j, i);
            cr_assert_float_eq(sample(fc, ZM_ROLE_T1, T0, j, i, ZM_SAMPLE_OK), 3.86 * sqrt(hs),
                               STOL, "at Hs %g", hs);
        }
    /* IMO's Beaufort 6 sea state: Hs 3.0 m, T 6.7 s (Table 2.1) */
    cr_assert(fabs(3.86 * sqrt(3.0) - 6.7) < 0.05);
    /* the sea state is complete: routing can sample it */
    g_period = 1.0;
    add_ok(fc, make(ZM_ROLE_WAVE_FROM, 1, 0, 2, 0, 1, 2, 0, 1, period));
    zm_sample s;
    zm_forecast_sample(fc, T0, 0, 1, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_OK);
    cr_assert_float_eq(s.sea.t1_s, 3.86 * sqrt(1.0), STOL);
    /* once there, nothing more is derived */
    zm_warnings_clear(&w);
    cr_assert_eq(zm_forecast_derive_t1_from_hs(fc, &w, &err), ZM_OK);
    cr_assert_eq(w.count, 0);
    zm_forecast_destroy(fc);

    /* a period in the files wins: T1 from Tp, not from Hs */
    fc = new_fc();
    add_ok(fc, make(ZM_ROLE_HS, 1, 0, 2, 0, 1, 2, 0, 1, hs_squares));
    g_period = 10.368;
    add_ok(fc, make(ZM_ROLE_TP, 1, 0, 2, 0, 1, 2, 0, 1, period));
    cr_assert_eq(zm_forecast_derive_t1(fc, &w, &err), ZM_OK);
    zm_warnings_clear(&w);
    cr_assert_eq(zm_forecast_derive_t1_from_hs(fc, &w, &err), ZM_OK);
    cr_assert_eq(w.count, 0);
    cr_assert_eq(zm_forecast_t1_from_hs(fc), 0);
    cr_assert(strstr(zm_forecast_field(fc, ZM_ROLE_T1)->conversion, "Tp -> T1"));
    cr_assert_float_eq(sample(fc, ZM_ROLE_T1, T0, 0, 0, ZM_SAMPLE_OK), 8.0, STOL);
    zm_forecast_destroy(fc);

    /* no Hs: nothing to derive, not an error */
    fc = new_fc();
    add_ok(fc, make(ZM_ROLE_WAVE_FROM, 1, 0, 2, 0, 1, 2, 0, 1, period));
    cr_assert_eq(zm_forecast_derive_t1_from_hs(fc, &w, &err), ZM_OK);
    cr_assert_null(zm_forecast_field(fc, ZM_ROLE_T1));
    zm_forecast_destroy(fc);
    cr_assert_eq(zm_forecast_derive_t1_from_hs(NULL, &w, &err), ZM_EINVAL);
    cr_assert_eq(zm_forecast_t1_from_hs(NULL), 0);
}

/* ---- files: sniffing, opening and merging ------------------------------ */

static void write_bytes(const char *path, const void *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    cr_assert_not_null(f);
    cr_assert_eq(fwrite(b, 1, n, f), n);
    fclose(f);
}

Test(forecast, sniff_tells_grib_from_netcdf)
{
    char dir[64];
    temp_dir_make(dir, sizeof dir, "fc_sniff");
    char p[128];
    zm_error err = {0};
    snprintf(p, sizeof p, "%s/a.grb", dir);
    write_bytes(p, "GRIB\0\0\0\x01", 8);
    cr_assert_eq(zm_forecast_sniff(p, &err), 1);
    unlink(p);
    snprintf(p, sizeof p, "%s/b.grb", dir);
    write_bytes(p, "\n\nFOUS11 KWBC\nGRIB\x02", 19); /* after a bulletin header */
    cr_assert_eq(zm_forecast_sniff(p, &err), 1);
    unlink(p);
    snprintf(p, sizeof p, "%s/c.nc", dir);
    write_bytes(p, "CDF\x02\0\0", 6);
    cr_assert_eq(zm_forecast_sniff(p, &err), 0);
    unlink(p);
    snprintf(p, sizeof p, "%s/d.nc", dir);
    write_bytes(p, "\x89HDF\r\n\x1a\n", 8);
    cr_assert_eq(zm_forecast_sniff(p, &err), 0);
    unlink(p);
    snprintf(p, sizeof p, "%s/e.txt", dir);
    write_bytes(p, "time,lat,lon,hs\n", 16);
    cr_assert_eq(zm_forecast_sniff(p, &err), -1);
    cr_assert_eq(err.code, ZM_EPARSE);
    cr_assert(strstr(err.msg, "e.txt") && strstr(err.msg, "neither NetCDF nor GRIB"), "%s",
              err.msg);
    unlink(p);
    snprintf(p, sizeof p, "%s/f.nc", dir);
    write_bytes(p, "", 0);
    cr_assert_eq(zm_forecast_sniff(p, &err), -1);
    cr_assert(strstr(err.msg, "empty"), "%s", err.msg);
    unlink(p);
    cr_assert_eq(zm_forecast_sniff(p, &err), -1);
    cr_assert_eq(err.code, ZM_EIO);
    cr_assert(strstr(err.msg, "f.nc"), "%s", err.msg);
    rmdir(dir);
}

/* A small CF file written by ncgen: 2 times, 3 x 4 points, given variables. */
static void write_cdl(const char *dir, const char *name, const char *vars, const char *data)
{
    char cdl[256], nc[256], cmd[700];
    snprintf(cdl, sizeof cdl, "%s/%s.cdl", dir, name);
    snprintf(nc, sizeof nc, "%s/%s.nc", dir, name);
    FILE *f = fopen(cdl, "w");
    cr_assert_not_null(f);
    fprintf(f,
            "netcdf %s {\n"
            "dimensions: time = 2 ; latitude = 3 ; longitude = 4 ;\n"
            "variables:\n"
            "  double time(time) ; time:units = \"hours since 2023-07-20 10:00:00\" ;\n"
            "  float latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
            "  float longitude(longitude) ; longitude:units = \"degrees_east\" ;\n"
            "%s"
            "data:\n"
            "  time = 0, 3 ;\n  latitude = 54, 54.5, 55 ;\n  longitude = 13, 13.5, 14, 14.5 ;\n"
            "%s}\n",
            name, vars, data);
    fclose(f);
    snprintf(cmd, sizeof cmd, "ncgen -k nc4 -o '%s' '%s'", nc, cdl);
    cr_assert_eq(system(cmd), 0, "%s", cmd);
    unlink(cdl);
}

static const char *const ramp = "0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6,\n"
                                "1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.6 ;\n";

Test(forecast, open_merges_files_first_wins_with_warning)
{
    char dir[64];
    temp_dir_make(dir, sizeof dir, "fc_merge");
    char v1[600], d1[600], v2[600], d2[600];
    snprintf(v1, sizeof v1,
             "  float VHM0(time, latitude, longitude) ; VHM0:units = \"m\" ;\n"
             "  VHM0:standard_name = \"sea_surface_wave_significant_height\" ;\n"
             "  float VTPK(time, latitude, longitude) ; VTPK:units = \"s\" ;\n"
             "  VTPK:standard_name = \"sea_surface_wave_period_at_variance_spectral_density_"
             "maximum\" ;\n");
    snprintf(d1, sizeof d1, "  VHM0 = %s  VTPK = %s", ramp, ramp);
    write_cdl(dir, "waves", v1, d1);
    snprintf(v2, sizeof v2,
             "  float swh(time, latitude, longitude) ; swh:units = \"m\" ;\n"
             "  swh:standard_name = \"sea_surface_wave_significant_height\" ;\n"
             "  float u10(time, latitude, longitude) ; u10:units = \"m s-1\" ;\n"
             "  u10:standard_name = \"eastward_wind\" ;\n"
             "  float v10(time, latitude, longitude) ; v10:units = \"m s-1\" ;\n"
             "  v10:standard_name = \"northward_wind\" ;\n");
    snprintf(d2, sizeof d2, "  swh = %s  u10 = %s  v10 = %s", ramp, ramp, ramp);
    write_cdl(dir, "wind", v2, d2);
    char p1[128], p2[128];
    snprintf(p1, sizeof p1, "%s/waves.nc", dir);
    snprintf(p2, sizeof p2, "%s/wind.nc", dir);
    const char *paths[] = {p1, p2};
    zm_forecast *fc = NULL;
    zm_warnings w = {0};
    zm_error err = {0};
    int rc = zm_forecast_open(paths, 2, NULL, &fc, &w, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    const zm_field *hs = zm_forecast_field(fc, ZM_ROLE_HS);
    cr_assert_str_eq(hs->variable, "VHM0", "the first file wins");
    cr_assert_str_eq(hs->file, p1);
    cr_assert_str_eq(zm_forecast_field(fc, ZM_ROLE_WIND_U)->file, p2, "wind from the second");
    int dup = 0, derived = 0;
    for (int k = 0; k < w.count; k++) {
        dup |= strstr(w.text[k], "hs is in") && strstr(w.text[k], "VHM0") &&
               strstr(w.text[k], "swh");
        derived |= strstr(w.text[k], "Tp -> T1") != NULL;
    }
    cr_assert(dup, "duplicate warning missing (%d warnings, first '%s')", w.count,
              w.count ? w.text[0] : "");
    cr_assert(derived, "T1 derived at open");
    /* the ramp at 54.25 N, 13.25 E, 10:00: corners 0.5 0.6 0.9 1.0 -> 0.75;
     * T1 = 0.75/1.296 */
    zm_sample s;
    zm_forecast_sample(fc, T0, 54.25, 13.25, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_ABSENT, "no wave direction in these files");
    cr_assert_float_eq(sample(fc, ZM_ROLE_HS, T0, 54.25, 13.25, ZM_SAMPLE_OK), 0.75, STOL);
    cr_assert_float_eq(sample(fc, ZM_ROLE_T1, T0, 54.25, 13.25, ZM_SAMPLE_OK), 0.75 / 1.296,
                       STOL);
    cr_assert_eq(s.wind, ZM_SAMPLE_OK);
    cr_assert_float_eq(s.sea.wind_speed_mps, 0.75 * sqrt(2.0), STOL);
    cr_assert_float_eq(s.sea.wind_from_rad, 225 * DEG, 1e-6, "u = v > 0 blows from SW");
    zm_forecast_destroy(fc);

    /* a --var naming a variable no file has is an error naming it */
    zm_var_override ov = {ZM_ROLE_WAVE_FROM, "VMDR_nonexistent"};
    zm_forecast_options opt;
    memset(&opt, 0, sizeof opt);
    opt.overrides = &ov;
    opt.noverrides = 1;
    fc = NULL;
    rc = zm_forecast_open(paths, 2, &opt, &fc, &w, &err);
    cr_assert_neq(rc, ZM_OK);
    cr_assert_null(fc);
    cr_assert(strstr(err.msg, "VMDR_nonexistent"), "%s", err.msg);

    /* a file that is neither format */
    char p3[128];
    snprintf(p3, sizeof p3, "%s/notes.txt", dir);
    write_bytes(p3, "hello", 5);
    const char *bad[] = {p1, p3};
    rc = zm_forecast_open(bad, 2, NULL, &fc, &w, &err);
    cr_assert_eq(rc, ZM_EPARSE);
    cr_assert(strstr(err.msg, "notes.txt"), "%s", err.msg);
    rc = zm_forecast_open(bad, 0, NULL, &fc, &w, &err);
    cr_assert_eq(rc, ZM_EINVAL);
    unlink(p1);
    unlink(p2);
    unlink(p3);
    rmdir(dir);
}

/* The real Baltic file (MANIFEST.md): values by hand from `ncdump -v
 * VHM0,VTPK,VMDR,utotal,vtotal` at the nodes (54.577, 13.079) and
 * (54.660, 13.079), 10Z and 13Z; sampled midway in space and time. */
Test(forecast, open_and_sample_the_real_baltic_file)
{
    const char *path = DATA_DIR "/cmems-gfs_baltic-arkona_2023-07-20.nc";
    struct stat sb;
    if (stat(path, &sb) != 0)
        cr_skip_test("../shared/data is absent: real-file test skipped");
    zm_forecast *fc = NULL;
    zm_warnings w = {0};
    zm_error err = {0};
    cr_assert_eq(zm_forecast_open(&path, 1, NULL, &fc, &w, &err), ZM_OK, "%s", err.msg);
    cr_assert(strstr(zm_forecast_field(fc, ZM_ROLE_T1)->conversion, "Tp -> T1"),
              "the file has only VTPK");
    double a, b;
    cr_assert_eq(zm_forecast_time_range(fc, &a, &b), ZM_OK);
    cr_assert(a == T0 && b == T0 + 27 * 3600, "10 steps of 3 h from 10Z");
    /* 10Z, midway in latitude: VHM0 (0.748465 + 0.759335)/2; VTPK (3.818533
     * + 3.857215)/2/1.296; VMDR unit-vector mean of 280.9722, 277.8219 deg */
    zm_sample s;
    zm_forecast_sample(fc, T0, 54.6185, 13.079, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_OK);
    cr_assert_float_eq(s.sea.hs_m, 0.753900, 2e-6);
    cr_assert_float_eq(s.sea.t1_s, 2.961322, 2e-6);
    cr_assert_float_eq(s.sea.wave_from_rad / DEG, 279.3971, 1e-4);
    /* 11:30Z: halfway to 13Z (VHM0 0.811333, 0.819428 there): mean of four */
    zm_forecast_sample(fc, T0 + 5400, 54.6185, 13.079, &s);
    cr_assert_float_eq(s.sea.hs_m, 0.784640, 2e-6);
    cr_assert_eq(s.current, ZM_SAMPLE_OK);
    cr_assert_float_eq(s.sea.current_east_mps, 0.1729595, 2e-6);
    cr_assert_float_eq(s.sea.current_north_mps, 0.0582996, 2e-6);
    cr_assert_eq(s.wind, ZM_SAMPLE_OK);
    /* Rügen (54.5 N, 13.5 E) is land for the waves; the day after is outside */
    zm_forecast_sample(fc, T0, 54.5, 13.5, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_NO_DATA);
    zm_forecast_sample(fc, T0 + 30 * 3600, 54.6, 13.1, &s);
    cr_assert_eq(s.waves, ZM_SAMPLE_OUTSIDE);
    cr_assert_eq(s.wind, ZM_SAMPLE_OUTSIDE);
    zm_forecast_destroy(fc);
}

/* ---- ISO 8601 ----------------------------------------------------------- */

Test(isotime, parses_the_accepted_forms)
{
    double t;
    char why[300];
    /* epoch seconds from `date -u -d TEXT +%s` */
    const struct {
        const char *text;
        double t;
    } ok[] = {
        {"2026-01-14T06:00:00Z", 1768370400},  {"2026-01-14T06Z", 1768370400},
        {"2026-01-14 06:00", 1768370400},      {"2026-01-14T06:00", 1768370400},
        {"2026-01-14t06:00:00z", 1768370400},  {"2026-01-14T08:00:00+02:00", 1768370400},
        {"2026-01-14T01:30-04:30", 1768370400}, {"2026-01-14T04:30:00Z", 1768365000},
        {"2023-07-20T10:00:00Z", 1689847200},  {"1950-01-01T00:00:00Z", -631152000},
        {"2024-02-29 23:59:59", 1709251199},   {"0001-01-01T00:00:00Z", -62135596800.0},
        {"9999-12-31T23:59:59Z", 253402300799.0}, {"2026-01-14", 1768348800},
        {"2026-01-14T06:00:00.25Z", 1768370400.25},
    };
    for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
        int rc = zm_iso_time_parse(ok[k].text, &t, why, sizeof why);
        cr_assert_eq(rc, 0, "'%s': %s", ok[k].text, why);
        cr_assert(fabs(t - ok[k].t) < 1e-6, "'%s' -> %.3f, want %.3f", ok[k].text, t, ok[k].t);
    }
}

Test(isotime, errors_name_the_text)
{
    const struct {
        const char *text, *why;
    } bad[] = {
        {"2026-13-01T00Z", "month"},      {"2023-02-29T00Z", "no such day"},
        {"1900-02-29", "no such day"},    {"2026-01-14T24:00Z", "hour"},
        {"2026-01-14T06:60Z", "minutes"}, {"2026-01-14T06:00:61Z", "seconds"},
        {"2026-1-14T06Z", "YYYY-MM-DD"},  {"14.01.2026 06:00", "YYYY-MM-DD"},
        {"2026-01-14T6Z", "hour"},        {"2026-01-14T06:00Zulu", "unexpected"},
        {"", "YYYY-MM-DD"},               {"2026-01-14T06:00+25:00", "zone"},
        {"2026-01-14T06:00:00.Z", "decimal"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        double t = 0;
        char why[300] = "";
        cr_assert_eq(zm_iso_time_parse(bad[k].text, &t, why, sizeof why), -1, "'%s' accepted",
                     bad[k].text);
        char quoted[80];
        snprintf(quoted, sizeof quoted, "'%s'", bad[k].text);
        cr_assert(strstr(why, quoted), "message '%s' does not name the text", why);
        cr_assert(strstr(why, bad[k].why), "message '%s' lacks '%s'", why, bad[k].why);
    }
    /* 2000 is a leap year (divisible by 400) */
    double t;
    cr_assert_eq(zm_iso_time_parse("2000-02-29T12Z", &t, NULL, 0), 0);
}

Test(isotime, formats_and_round_trips)
{
    char buf[32];
    zm_iso_time_format(1689847200, buf, sizeof buf);
    cr_assert_str_eq(buf, "2023-07-20T10:00:00Z");
    zm_iso_time_format(-631152000, buf, sizeof buf);
    cr_assert_str_eq(buf, "1950-01-01T00:00:00Z");
    zm_iso_time_format(1709251199.4, buf, sizeof buf); /* rounded to the second */
    cr_assert_str_eq(buf, "2024-02-29T23:59:59Z");
    zm_iso_time_format(-1, buf, sizeof buf);
    cr_assert_str_eq(buf, "1969-12-31T23:59:59Z");
    zm_iso_time_format(NAN, buf, sizeof buf);
    cr_assert_str_eq(buf, "invalid");
    zm_iso_time_format(1e15, buf, sizeof buf);
    cr_assert_str_eq(buf, "invalid");
    /* every day from 1899 to 2101 (leap rules on both centuries) round-trips */
    for (double t = -2240524800.0; t < 4133980800.0; t += 86400 + 3661) {
        double back;
        zm_iso_time_format(t, buf, sizeof buf);
        cr_assert_eq(zm_iso_time_parse(buf, &back, NULL, 0), 0, "%s", buf);
        cr_assert(back == t, "%s: %.0f vs %.0f", buf, back, t);
    }
}

/* ---- command line ------------------------------------------------------- */


/* The subcommand is dispatched by src/cli/main.c; skip (saying so) until it is. */
static int have_forecast_cmd(void)
{
    run *r = zm("forecast --help");
    int ok = r->code == 0 && strstr(r->out, "forecast info");
    free(r);
    return ok;
}

static int have_data(const char *name)
{
    char p[512];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", DATA_DIR, name);
    return stat(p, &sb) == 0;
}

#define BALTIC "../shared/data/cmems-gfs_baltic-arkona_2023-07-20.nc"

Test(forecast_cli, info_json_on_the_baltic_file)
{
    if (!have_forecast_cmd())
        cr_skip_test("'zermelo forecast' is not dispatched by this build's main.c yet");
    if (!have_data("cmems-gfs_baltic-arkona_2023-07-20.nc"))
        cr_skip_test("../shared/data is absent: real-file test skipped");
    run *r = zm("forecast info " BALTIC " --json");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    const char *keys[] = {"time_start", "time_end", "lat_min", "lat_max", "lon_min", "lon_max",
                          "fields", "role", "file", "variable", "units", "conversion", "nt",
                          "nlat", "nlon", "dlat_deg", "dlon_deg", "missing_share",
                          "missing_for_routing", NULL};
    has_keys(r->out, keys);
    /* MANIFEST.md: 10 steps of 3 h from 2023-07-20T10Z; only VTPK as period */
    cr_assert(strstr(r->out, "\"time_start\": \"2023-07-20T10:00:00Z\""), "%s", r->out);
    cr_assert(strstr(r->out, "\"time_end\": \"2023-07-21T13:00:00Z\""), "%s", r->out);
    cr_assert(strstr(r->out, "\"variable\": \"VHM0\""));
    cr_assert(strstr(r->out, "Tp -> T1"), "T1 derived from VTPK");
    cr_assert(strstr(r->out, "\"routing_possible\": true"));
    cr_assert(strstr(r->err, "Tp -> T1"), "and a warning says so: %s", r->err);
    free(r);
}

Test(forecast_cli, sample_json_on_the_baltic_file)
{
    if (!have_forecast_cmd())
        cr_skip_test("'zermelo forecast' is not dispatched by this build's main.c yet");
    if (!have_data("cmems-gfs_baltic-arkona_2023-07-20.nc"))
        cr_skip_test("../shared/data is absent: real-file test skipped");
    /* midway between the nodes (54.577, 13.079) and (54.66, 13.079) at 10Z:
     * ncdump gives VHM0 0.748465 and 0.759335 -> 0.753900; VTPK 3.818533 and
     * 3.857215 -> T1 = 3.837874/1.296 = 2.961322 s; VMDR 280.9722 and
     * 277.8219 deg -> 279.3971 (unit-vector mean) */
    run *r = zm("forecast sample " BALTIC " --at 2023-07-20T10Z --pos 54.6185,13.079 --json");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    const char *keys[] = {"hs_m", "t1_s", "wave_from_deg", "wind_speed_mps", "wind_from_deg",
                          "current_east_mps", "current_north_mps", "current_speed_mps",
                          "current_to_deg", "status", "waves_status", "wind_status",
                          "current_status", "sources", "file", "variable", NULL};
    has_keys(r->out, keys);
    double hs = 0, t1 = 0, dir = 0;
    const char *p = strstr(r->out, "\"hs_m\": ");
    cr_assert(p && sscanf(p, "\"hs_m\": %lf", &hs) == 1);
    p = strstr(r->out, "\"t1_s\": ");
    cr_assert(p && sscanf(p, "\"t1_s\": %lf", &t1) == 1);
    p = strstr(r->out, "\"wave_from_deg\": ");
    cr_assert(p && sscanf(p, "\"wave_from_deg\": %lf", &dir) == 1);
    /* printed with 4 and 3 decimals */
    cr_assert_float_eq(hs, 0.7539, 1e-4, "%s", r->out);
    cr_assert_float_eq(t1, 2.9613, 1e-4);
    cr_assert_float_eq(dir, 279.397, 2e-3);
    cr_assert(strstr(r->out, "\"status\": \"ok\""));
    free(r);
    /* outside in time, outside in space, and a bad time */
    r = zm("forecast sample " BALTIC " --at 2023-07-22T00Z --pos 54.6,13.1 --json");
    cr_assert_eq(r->code, 0);
    cr_assert(strstr(r->out, "\"status\": \"outside\""), "%s", r->out);
    cr_assert(strstr(r->out, "\"hs_m\": null"));
    free(r);
    r = zm("forecast sample " BALTIC " --at 2023-07-20T12Z --pos 54.6,15 --json");
    cr_assert(strstr(r->out, "\"status\": \"outside\""), "%s", r->out);
    free(r);
    r = zm("forecast sample " BALTIC " --at 2023-07-32T12Z --pos 54.6,13.1");
    cr_assert_eq(r->code, 2);
    cr_assert(strstr(r->err, "'2023-07-32T12Z'"), "%s", r->err);
    free(r);
}

Test(forecast_cli, usage_errors)
{
    if (!have_forecast_cmd())
        cr_skip_test("'zermelo forecast' is not dispatched by this build's main.c yet");
    run *r = zm("forecast info");
    cr_assert_eq(r->code, 2);
    cr_assert(strstr(r->err, "FILE"), "%s", r->err);
    free(r);
    r = zm("forecast info x.nc --var height=VHM0");
    cr_assert_eq(r->code, 2);
    cr_assert(strstr(r->err, "unknown role 'height'"), "%s", r->err);
    free(r);
    r = zm("forecast info /nonexistent/x.nc");
    cr_assert_eq(r->code, 3);
    cr_assert(strstr(r->err, "/nonexistent/x.nc"), "%s", r->err);
    free(r);
    r = zm("forecast sample x.nc --pos 1,2");
    cr_assert_eq(r->code, 2);
    cr_assert(strstr(r->err, "--at"), "%s", r->err);
    free(r);
    r = zm("forecast frobnicate");
    cr_assert_eq(r->code, 2);
    free(r);
}
