/* Tests of the GRIB reader: the real GFS files in ../shared/data, and
 * fixtures built at test time from ecCodes' sample templates.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <eccodes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../src/weather/weather_internal.h"
#include "helpers.h"

#define PI 3.14159265358979323846
#define DATA ZM_SOURCE_DIR "/../shared/data/"
#define MISS 9999.0

/* ---- fixtures ---------------------------------------------------------- */

static char tmpdir[64];
static char made[16][128];
static int nmade;

static void setup_dir(void)
{
    temp_dir_make(tmpdir, sizeof tmpdir, "grib");
    nmade = 0;
}

static void cleanup_dir(void)
{
    temp_dir_remove(tmpdir);
}

static const char *tmp_file(const char *name)
{
    cr_assert(nmade < 16);
    snprintf(made[nmade], sizeof made[nmade], "%s/%s", tmpdir, name);
    unlink(made[nmade]);
    return made[nmade++];
}

static void set_l(codes_handle *h, const char *key, long v)
{
    int e = codes_set_long(h, key, v);
    cr_assert_eq(e, 0, "codes_set_long(%s=%ld): %s", key, v, codes_get_error_message(e));
}

static void set_d(codes_handle *h, const char *key, double v)
{
    int e = codes_set_double(h, key, v);
    cr_assert_eq(e, 0, "codes_set_double(%s=%g): %s", key, v, codes_get_error_message(e));
}

static void set_s(codes_handle *h, const char *key, const char *v)
{
    size_t n = strlen(v);
    int e = codes_set_string(h, key, v, &n);
    cr_assert_eq(e, 0, "codes_set_string(%s=%s): %s", key, v, codes_get_error_message(e));
}

/* Regular lat-lon geometry, points given in scanning order. */
typedef struct geom {
    long ni, nj;
    double lat1, lon1, lat2, lon2, di, dj;
    long jpos, ineg;
} geom;

static void set_grid(codes_handle *h, const geom *g)
{
    set_l(h, "Ni", g->ni);
    set_l(h, "Nj", g->nj);
    set_l(h, "jScansPositively", g->jpos);
    set_l(h, "iScansNegatively", g->ineg);
    set_d(h, "latitudeOfFirstGridPointInDegrees", g->lat1);
    set_d(h, "longitudeOfFirstGridPointInDegrees", g->lon1);
    set_d(h, "latitudeOfLastGridPointInDegrees", g->lat2);
    set_d(h, "longitudeOfLastGridPointInDegrees", g->lon2);
    set_d(h, "iDirectionIncrementInDegrees", g->di);
    set_d(h, "jDirectionIncrementInDegrees", g->dj);
}

/* Latitude and east-relative longitude of scanned point (r, c). */
static void point_of(const geom *g, long r, long c, double *lat, double *lon)
{
    *lat = g->lat1 + (g->jpos ? 1.0 : -1.0) * g->dj * (double)r;
    double x = g->lon1 + (g->ineg ? -1.0 : 1.0) * g->di * (double)c;
    x = fmod(x + 180.0, 360.0);
    if (x < 0)
        x += 360.0;
    *lon = x - 180.0;
}

/* Analytic test field: distinct in every coordinate, so a flipped or
 * shifted axis cannot pass. */
static double analytic(int kind, double lat, double lon, double step_h)
{
    return 1.0 + 0.05 * (double)kind + 0.01 * lat + 0.002 * lon + 0.1 * step_h;
}

/* Land: fixed blocks of points (for the bitmaps of both wave fixtures). */
static int is_land(double lat, double lon)
{
    return (lat >= 55.0 && lon >= 10.0) || (lat >= 56.0 && lon >= 3.5);
}

static void fill(const geom *g, int kind, double step_h, int land, double *v)
{
    for (long r = 0; r < g->nj; r++)
        for (long c = 0; c < g->ni; c++) {
            double lat, lon;
            point_of(g, r, c, &lat, &lon);
            v[r * g->ni + c] = land && is_land(lat, lon) ? MISS : analytic(kind, lat, lon, step_h);
        }
}

static void write_values(codes_handle *h, const geom *g, int kind, double step_h, int land)
{
    size_t n = (size_t)(g->ni * g->nj);
    double *v = malloc(n * sizeof *v);
    fill(g, kind, step_h, land, v);
    if (land) {
        set_l(h, "bitmapPresent", 1);
        set_d(h, "missingValue", MISS);
    }
    int e = codes_set_double_array(h, "values", v, n);
    cr_assert_eq(e, 0, "set values: %s", codes_get_error_message(e));
    free(v);
}

static void append(codes_handle *h, const char *path)
{
    int e = codes_write_message(h, path, "a");
    cr_assert_eq(e, 0, "write %s: %s", path, codes_get_error_message(e));
    codes_handle_delete(h);
}

/* GRIB2 message of shortName (or discipline/category/number when sn is
 * NULL) at level "surface", time 2024-03-05 06Z + step. */
static codes_handle *grib2_msg(const char *sn, long disc, long cat, long num, const geom *g)
{
    codes_handle *h = codes_grib_handle_new_from_samples(NULL, "regular_ll_sfc_grib2");
    cr_assert(h != NULL);
    set_grid(h, g);
    set_l(h, "dataDate", 20240305);
    set_l(h, "dataTime", 600);
    if (sn)
        set_s(h, "shortName", sn);
    else {
        set_l(h, "discipline", disc);
        set_l(h, "parameterCategory", cat);
        set_l(h, "parameterNumber", num);
    }
    set_l(h, "typeOfFirstFixedSurface", 1);
    return h;
}

static const double T_REF_2024 = 1709618400.0; /* 2024-03-05T06:00Z (date -u -d ... +%s) */

/* GFS-Wave-like GRIB2: 8 x 5 points, 60 -> 40 N (N->S), 350 -> 25 E
 * (crossing 0), 3 steps; swh and mwd with a land bitmap, perpw, dirpw,
 * UGRD/VGRD at "surface", shww (to exercise overrides). */
static const geom WAVE_G = {8, 5, 60.0, 350.0, 40.0, 25.0, 5.0, 5.0, 0, 0};

static const char *make_wave_file(const char *name)
{
    const char *path = tmp_file(name);
    const long steps[] = {0, 3, 6};
    for (int k = 0; k < 3; k++) {
        struct {
            const char *sn;
            long d, c, n;
            int kind, land;
        } p[] = {
            {"swh", 0, 0, 0, 0, 1},   {"mwd", 0, 0, 0, 1, 1},  {NULL, 10, 0, 11, 2, 1},
            {NULL, 10, 0, 10, 3, 1},  {NULL, 0, 2, 2, 4, 0},   {NULL, 0, 2, 3, 5, 0},
            {"shww", 0, 0, 0, 6, 1},
        };
        for (size_t q = 0; q < sizeof p / sizeof p[0]; q++) {
            codes_handle *h = grib2_msg(p[q].sn, p[q].d, p[q].c, p[q].n, &WAVE_G);
            set_l(h, "step", steps[k]);
            write_values(h, &WAVE_G, p[q].kind, (double)steps[k], p[q].land);
            append(h, path);
        }
    }
    return path;
}

static void free_fields(zm_field *f, int n)
{
    for (int k = 0; k < n; k++) {
        free(f[k].time_s);
        free(f[k].data);
    }
    free(f);
}

static const zm_field *find(const zm_field *f, int n, zm_field_role role)
{
    for (int k = 0; k < n; k++)
        if (f[k].role == role)
            return &f[k];
    return NULL;
}

static float at(const zm_field *f, int t, int j, int i)
{
    return f->data[((size_t)t * (size_t)f->nlat + (size_t)j) * (size_t)f->nlon + (size_t)i];
}

/* Value at output (t, j, i) must equal the analytic field at its
 * coordinates; float storage of values near 1-2 is exact to ~1e-7, so
 * 1e-5 (x scale) is a comfortable bound. */
static void check_analytic(const zm_field *f, int kind, const double *steps_h, double scale,
                           int land)
{
    int nan = 0;
    for (int t = 0; t < f->nt; t++)
        for (int j = 0; j < f->nlat; j++)
            for (int i = 0; i < f->nlon; i++) {
                double lat = f->lat0_deg + f->dlat_deg * j;
                double lon = f->lon0_deg + f->dlon_deg * i;
                lon = fmod(lon + 540.0, 360.0) - 180.0;
                double v = (double)at(f, t, j, i);
                if (land && is_land(lat, lon)) {
                    cr_assert(isnan(v), "t%d lat %g lon %g should be land (NaN), got %g", t,
                              lat, lon, v);
                    nan++;
                    continue;
                }
                double want = analytic(kind, lat, lon, steps_h[t]) * scale;
                cr_assert(fabs(v - want) < 1e-5 * scale,
                          "t%d lat %g lon %g: got %.7g want %.7g", t, lat, lon, v, want);
            }
    double share = (double)nan / ((double)f->nt * f->nlat * f->nlon);
    cr_assert(fabs(f->missing_share - share) < 1e-12, "missing_share %g vs %g",
              f->missing_share, share);
}

/* ---- real files -------------------------------------------------------- */

static int have(const char *path)
{
    return access(path, R_OK) == 0;
}

Test(read_grib, real_gfs_biscay_grib1)
{
    const char *path = DATA "gfs-wind_biscay_2013-02-14.grb";
    if (!have(path))
        cr_skip_test("%s absent (../shared/data not available)", path);
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    zm_error err = {0};
    int rc = zm_read_grib(path, NULL, &f, &n, &w, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    cr_assert_eq(n, 2, "only 10u/10v are wind/wave/current (MANIFEST.md), got %d fields", n);
    const zm_field *u = find(f, n, ZM_ROLE_WIND_U), *v = find(f, n, ZM_ROLE_WIND_V);
    cr_assert(u && v);
    cr_assert_str_eq(u->variable, "10u/165");
    /* MANIFEST.md: 85 x 47 at 0.5 deg, 48 -> 25 N, -30 -> 12 E, 13 steps
     * from 2013-02-14 06Z (1360821600 = date -u -d 2013-02-14T06:00Z +%s). */
    cr_assert_eq(u->nt, 13);
    cr_assert_eq(u->nlat, 47);
    cr_assert_eq(u->nlon, 85);
    cr_assert_eq(u->periodic, 0);
    cr_assert(fabs(u->lat0_deg - 25.0) < 1e-9 && fabs(u->dlat_deg - 0.5) < 1e-9);
    cr_assert(fabs(u->lon0_deg + 30.0) < 1e-9 && fabs(u->dlon_deg - 0.5) < 1e-9);
    cr_assert(fabs(u->time_s[0] - 1360821600.0) < 1e-6);
    for (int k = 1; k < u->nt; k++)
        cr_assert(fabs(u->time_s[k] - u->time_s[k - 1] - 6 * 3600.0) < 1e-6, "6-hourly steps");
    /* The file encodes jDirectionIncrement = 33.268 deg (grib_ls -p
     * jDirectionIncrementInDegrees); the reader takes 0.5 from the first/last
     * latitudes and says so. */
    int warned = 0;
    for (int k = 0; k < w.count; k++)
        warned |= strstr(w.text[k], "increments") != NULL;
    cr_assert(warned, "expected a warning about the encoded increment");
    /* Spot values by hand: grib_get_data -w shortName=10u,step=0 FILE | sed -n 552p
     * (line 2 + row*85 + col; its latitude labels are wrong because of the
     * increment above, the values and their order are right):
     *   row 6 (45 N), col 40 (10 W), step 0:  10u = 8.8100024414
     *   row 21 (37.5 N), col 19 (20.5 W), step 36 (line 1806):  10u = 4.95
     *   row 0 (48 N), col 84 (12 E), step 72 (line 86):  10u = -0.59
     *   10v step 72 row 35 (30.5 N) col 71 (5.5 E) (line 3048): 0.03
     *   10v step 0 row 46 (25 N) col 0 (30 W) (line 3912): -2.75
     * Output rows ascend: j = 46 - row. Tolerance 1e-5: float storage of
     * values below 10 (GRIB packs to 0.01 m/s, decoded identically). */
    cr_assert(fabs((double)at(u, 0, 46 - 6, 40) - 8.8100024414) < 1e-5);
    cr_assert(fabs((double)at(u, 6, 46 - 21, 19) - 4.95) < 1e-5);
    cr_assert(fabs((double)at(u, 12, 46 - 0, 84) + 0.59) < 1e-5);
    cr_assert(fabs((double)at(v, 12, 46 - 35, 71) - 0.03) < 1e-5);
    cr_assert(fabs((double)at(v, 0, 0, 0) + 2.75) < 1e-5);
    cr_assert_eq(u->missing_share, 0.0);
    free_fields(f, n);
}

Test(read_grib, real_gfs_biscay_window_and_region_equal_slice)
{
    const char *path = DATA "gfs-wind_biscay_2013-02-14.grb";
    if (!have(path))
        cr_skip_test("%s absent (../shared/data not available)", path);
    zm_field *full = NULL, *part = NULL;
    int nf = 0, np = 0;
    zm_error err = {0};
    cr_assert_eq(zm_read_grib(path, NULL, &full, &nf, NULL, &err), ZM_OK, "%s", err.msg);
    zm_forecast_options opt = {0};
    const double t0 = 1360821600.0;
    /* Window +13 h .. +30 h: the bracketing steps +12 h .. +30 h are kept. */
    opt.region = (zm_region){.lat_min_deg = 40.3, .lat_max_deg = 44.0, .lon_min_deg = -12.2,
                             .lon_max_deg = -2.0, .t_start_s = t0 + 13 * 3600.0,
                             .t_end_s = t0 + 30 * 3600.0};
    cr_assert_eq(zm_read_grib(path, &opt, &part, &np, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(np, nf);
    for (int k = 0; k < np; k++) {
        const zm_field *a = &full[k], *b = &part[k];
        cr_assert_eq(a->role, b->role);
        cr_assert_eq(b->nt, 4, "steps 12, 18, 24, 30 h");
        cr_assert(fabs(b->time_s[0] - (t0 + 12 * 3600.0)) < 1e-6);
        /* Box covering 40.3..44 N, 12.2..2 W on the 0.5 deg grid: 40..44 N
         * (9 rows), 12.5..2 W (22 columns). */
        cr_assert(fabs(b->lat0_deg - 40.0) < 1e-9 && b->nlat == 9);
        cr_assert(fabs(b->lon0_deg + 12.5) < 1e-9 && b->nlon == 22);
        int j0 = (int)lround((b->lat0_deg - a->lat0_deg) / a->dlat_deg);
        int i0 = (int)lround((b->lon0_deg - a->lon0_deg) / a->dlon_deg);
        for (int t = 0; t < b->nt; t++)
            for (int j = 0; j < b->nlat; j++)
                for (int i = 0; i < b->nlon; i++)
                    cr_assert_eq(at(b, t, j, i), at(a, t + 2, j + j0, i + i0));
    }
    free_fields(full, nf);
    free_fields(part, np);
}

Test(read_grib, real_gfs_global_grib2)
{
    const char *path = DATA "gfs-global-2p5deg_2011-01-10.grib2";
    if (!have(path))
        cr_skip_test("%s absent (../shared/data not available)", path);
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    zm_error err = {0};
    cr_assert_eq(zm_read_grib(path, NULL, &f, &n, &w, &err), ZM_OK, "%s", err.msg);
    /* Of 343 messages only 10u/10v at 10 m qualify (u/v at other levels
     * are isobaric, tropopause, 1829 m above sea, ...). */
    cr_assert_eq(n, 2);
    const zm_field *u = find(f, n, ZM_ROLE_WIND_U), *v = find(f, n, ZM_ROLE_WIND_V);
    cr_assert(u && v);
    cr_assert_str_eq(u->variable, "10u/165");
    cr_assert_str_eq(v->variable, "10v/166");
    cr_assert_eq(w.count, 0, "no conversion expected: %s", w.text[0]);
    /* MANIFEST.md: 144 x 73, 90 -> -90, 0 -> 357.5; run 2011-01-10 12Z + 120 h
     * = 2011-01-15T12Z = 1295092800 s (date -u -d 2011-01-15T12:00Z +%s). */
    cr_assert_eq(u->nt, 1);
    cr_assert_eq(u->nlat, 73);
    cr_assert_eq(u->nlon, 144);
    cr_assert_eq(u->periodic, 1);
    cr_assert(fabs(u->lat0_deg + 90.0) < 1e-9 && fabs(u->dlat_deg - 2.5) < 1e-9);
    cr_assert(fabs(u->lon0_deg) < 1e-9 && fabs(u->dlon_deg - 2.5) < 1e-12);
    cr_assert(fabs(u->time_s[0] - 1295092800.0) < 1e-6);
    /* grib_get_data -w shortName=10u FILE (and 10v), lines with these
     * coordinates: (lat, lon) -> 10u, 10v
     *   (50, 350) 9.69, 16.96;  (-40, 20) 11.69, -7.37;  (0, 0) -1.26, 2.57;
     *   (90, 0) -7.11, 0.13;  (-90, 357.5) -3.03, -1.12.
     * j = (lat + 90)/2.5, i = lon/2.5; tolerance 1e-5 (float storage). */
    const struct {
        double lat, lon, u, v;
    } s[] = {{50, 350, 9.69, 16.96}, {-40, 20, 11.69, -7.37}, {0, 0, -1.26, 2.57},
             {90, 0, -7.11, 0.13},   {-90, 357.5, -3.03, -1.12}};
    for (size_t k = 0; k < sizeof s / sizeof s[0]; k++) {
        int j = (int)lround((s[k].lat + 90.0) / 2.5), i = (int)lround(s[k].lon / 2.5);
        cr_assert(fabs((double)at(u, 0, j, i) - s[k].u) < 1e-5, "10u at %g %g", s[k].lat,
                  s[k].lon);
        cr_assert(fabs((double)at(v, 0, j, i) - s[k].v) < 1e-5, "10v at %g %g", s[k].lat,
                  s[k].lon);
    }

    /* A region across the 0 meridian of this 0..357.5 grid is cut out of
     * the periodic axis: 40..55 N, 20 W..10 E -> 7 rows, 13 columns from
     * lon -20. It must equal the slice of the full read. */
    zm_forecast_options opt = {0};
    opt.region = (zm_region){.lat_min_deg = 40, .lat_max_deg = 55, .lon_min_deg = -20,
                             .lon_max_deg = 10};
    zm_field *p = NULL;
    int np = 0;
    cr_assert_eq(zm_read_grib(path, &opt, &p, &np, NULL, &err), ZM_OK, "%s", err.msg);
    const zm_field *pu = find(p, np, ZM_ROLE_WIND_U);
    cr_assert(pu);
    cr_assert_eq(pu->nlat, 7);
    cr_assert_eq(pu->nlon, 13);
    cr_assert_eq(pu->periodic, 0);
    cr_assert(fabs(pu->lon0_deg + 20.0) < 1e-9 && fabs(pu->lat0_deg - 40.0) < 1e-9);
    for (int j = 0; j < pu->nlat; j++)
        for (int i = 0; i < pu->nlon; i++) {
            int jf = j + 52, i_f = (i - 8 + 144) % 144; /* 40 N = row 52, -20 = col 136 */
            cr_assert_eq(at(pu, 0, j, i), at(u, 0, jf, i_f), "j%d i%d", j, i);
        }
    free_fields(p, np);
    free_fields(f, n);
}

/* ---- fixtures: layouts ------------------------------------------------- */

Test(read_grib, grib2_waves_bitmap_and_names, .init = setup_dir, .fini = cleanup_dir)
{
    const char *path = make_wave_file("wave.grib2");
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    zm_error err = {0};
    cr_assert_eq(zm_read_grib(path, NULL, &f, &n, &w, &err), ZM_OK, "%s", err.msg);
    const double steps[] = {0, 3, 6};
    const zm_field *hs = find(f, n, ZM_ROLE_HS), *dir = find(f, n, ZM_ROLE_WAVE_FROM),
                   *tp = find(f, n, ZM_ROLE_TP), *u = find(f, n, ZM_ROLE_WIND_U),
                   *v = find(f, n, ZM_ROLE_WIND_V);
    cr_assert(hs && dir && tp && u && v, "hs, wave_from, tp, wind_u, wind_v expected");
    cr_assert_eq(n, 5);
    cr_assert_str_eq(hs->variable, "swh/140229");
    cr_assert_str_eq(hs->units, "m");
    /* mwd is preferred to dirpw (primary-wave direction). */
    cr_assert_str_eq(dir->variable, "mwd/140230");
    cr_assert(strstr(dir->conversion, "rad") != NULL, "%s", dir->conversion);
    /* PERPW is 1/fp in WW3 output: Tp, with the reason in the conversion. */
    cr_assert_str_eq(tp->variable, "perpw/260234");
    cr_assert(strstr(tp->conversion, "Tp") != NULL, "%s", tp->conversion);
    /* GFS-Wave UGRD/VGRD at level "surface" are the 10 m wind, unconverted. */
    cr_assert_str_eq(u->variable, "u/131");
    cr_assert(strstr(u->conversion, "surface") != NULL, "%s", u->conversion);
    /* Grid: 60 -> 40 N stored N->S, 350 -> 25 E across 0: internally lat
     * ascending from 40, lon from -10, 8 columns of 5 deg, not global. */
    cr_assert_eq(hs->nt, 3);
    cr_assert_eq(hs->nlat, 5);
    cr_assert_eq(hs->nlon, 8);
    cr_assert_eq(hs->periodic, 0);
    cr_assert(fabs(hs->lat0_deg - 40.0) < 1e-9 && fabs(hs->dlat_deg - 5.0) < 1e-9);
    cr_assert(fabs(hs->lon0_deg + 10.0) < 1e-9 && fabs(hs->dlon_deg - 5.0) < 1e-9);
    for (int k = 0; k < 3; k++)
        cr_assert(fabs(hs->time_s[k] - (T_REF_2024 + steps[k] * 3600.0)) < 1e-6);
    check_analytic(hs, 0, steps, 1.0, 1);
    check_analytic(dir, 1, steps, PI / 180.0, 1);
    check_analytic(tp, 2, steps, 1.0, 1);
    check_analytic(u, 4, steps, 1.0, 0);
    check_analytic(v, 5, steps, 1.0, 0);
    cr_assert(hs->missing_share > 0.1, "the land blocks cover 9 of 40 points");
    free_fields(f, n);
}

Test(read_grib, grib2_overrides, .init = setup_dir, .fini = cleanup_dir)
{
    const char *path = make_wave_file("wave.grib2");
    const double steps[] = {0, 3, 6};
    zm_field *f = NULL;
    int n = 0;
    zm_error err = {0};
    /* hs named by shortName (wind-sea height), wave_from by paramId of dirpw. */
    zm_var_override ov[] = {{ZM_ROLE_HS, "shww"}, {ZM_ROLE_WAVE_FROM, "260233"}};
    zm_forecast_options opt = {.overrides = ov, .noverrides = 2};
    cr_assert_eq(zm_read_grib(path, &opt, &f, &n, NULL, &err), ZM_OK, "%s", err.msg);
    const zm_field *hs = find(f, n, ZM_ROLE_HS), *dir = find(f, n, ZM_ROLE_WAVE_FROM);
    cr_assert(hs && dir);
    cr_assert_str_eq(hs->variable, "shww/140234");
    cr_assert_str_eq(dir->variable, "dirpw/260233");
    check_analytic(hs, 6, steps, 1.0, 1);
    check_analytic(dir, 3, steps, PI / 180.0, 1);
    free_fields(f, n);

    /* The names forecast info shows ("shortName/paramId") are accepted. */
    zm_var_override ov3[] = {{ZM_ROLE_HS, "shww/140234"}, {ZM_ROLE_WAVE_FROM, "DIRPW/260233"}};
    opt = (zm_forecast_options){.overrides = ov3, .noverrides = 2};
    cr_assert_eq(zm_read_grib(path, &opt, &f, &n, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert(find(f, n, ZM_ROLE_HS) && find(f, n, ZM_ROLE_WAVE_FROM));
    cr_assert_str_eq(find(f, n, ZM_ROLE_HS)->variable, "shww/140234");
    cr_assert_str_eq(find(f, n, ZM_ROLE_WAVE_FROM)->variable, "dirpw/260233");
    free_fields(f, n);

    /* NCEP's name for swh is accepted too. */
    zm_var_override ov2[] = {{ZM_ROLE_HS, "HTSGW"}};
    opt = (zm_forecast_options){.overrides = ov2, .noverrides = 1};
    cr_assert_eq(zm_read_grib(path, &opt, &f, &n, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_str_eq(find(f, n, ZM_ROLE_HS)->variable, "swh/140229");
    free_fields(f, n);

    /* A name whose table units do not fit the role is refused. */
    zm_var_override bad[] = {{ZM_ROLE_WAVE_FROM, "swh"}};
    opt = (zm_forecast_options){.overrides = bad, .noverrides = 1};
    int rc = zm_read_grib(path, &opt, &f, &n, NULL, &err);
    cr_assert_eq(rc, ZM_EPARSE);
    cr_assert(strstr(err.msg, "swh") && strstr(err.msg, "units 'm'") &&
                  strstr(err.msg, "wave_from"),
              "%s", err.msg);
}

Test(read_grib, grib2_region_and_window_equal_slice, .init = setup_dir, .fini = cleanup_dir)
{
    const char *path = make_wave_file("wave.grib2");
    zm_field *a = NULL, *b = NULL;
    int na = 0, nb = 0;
    zm_error err = {0};
    cr_assert_eq(zm_read_grib(path, NULL, &a, &na, NULL, &err), ZM_OK, "%s", err.msg);
    zm_forecast_options opt = {0};
    /* 47..53 N, 1..11 E, window +4 h..+5 h -> rows 45..55, cols 0..15 E,
     * steps 3 and 6 h. */
    opt.region = (zm_region){47, 53, 1, 11, T_REF_2024 + 4 * 3600.0, T_REF_2024 + 5 * 3600.0};
    cr_assert_eq(zm_read_grib(path, &opt, &b, &nb, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(na, nb);
    for (int k = 0; k < nb; k++) {
        const zm_field *x = &a[k], *y = &b[k];
        cr_assert_eq(y->nt, 2);
        cr_assert_eq(y->nlat, 3);
        cr_assert_eq(y->nlon, 4);
        cr_assert(fabs(y->lat0_deg - 45.0) < 1e-9 && fabs(y->lon0_deg - 0.0) < 1e-9);
        for (int t = 0; t < 2; t++)
            for (int j = 0; j < 3; j++)
                for (int i = 0; i < 4; i++) {
                    float p = at(y, t, j, i), q = at(x, t + 1, j + 1, i + 2);
                    cr_assert((isnan(p) && isnan(q)) || p == q);
                }
    }
    free_fields(b, nb);

    /* A window ending and starting on steps needs no step beyond them. */
    opt.region = (zm_region){0, 0, 0, 0, T_REF_2024 + 3 * 3600.0, T_REF_2024 + 6 * 3600.0};
    cr_assert_eq(zm_read_grib(path, &opt, &b, &nb, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(b[0].nt, 2);
    cr_assert_eq(b[0].nlat, a[0].nlat, "zero box: the whole grid");
    cr_assert(fabs(b[0].time_s[0] - (T_REF_2024 + 3 * 3600.0)) < 1e-6);
    free_fields(a, na);
    free_fields(b, nb);

    /* A region outside the grid is an error naming the file. */
    opt.region = (zm_region){-30, -20, 100, 120, 0, 0};
    int rc = zm_read_grib(path, &opt, &b, &nb, NULL, &err);
    cr_assert_eq(rc, ZM_ERANGE);
    cr_assert(strstr(err.msg, "wave.grib2") && strstr(err.msg, "outside the grid"), "%s",
              err.msg);
}

/* met.no WAM style (MET Norway's WAM GRIB files, ECMWF's local table
 * 128): GRIB1, centre 88, local table 128
 * params 100 (Hs) and 107 (direction), S->N scanning, lon 358 -> 6 across 0,
 * land bitmap. */
Test(read_grib, grib1_metno_local_table, .init = setup_dir, .fini = cleanup_dir)
{
    const char *path = tmp_file("wam.grb");
    const geom g = {9, 5, 53.0, 358.0, 57.0, 6.0, 1.0, 1.0, 1, 0};
    const long steps[] = {0, 1};
    for (int k = 0; k < 2; k++)
        for (int q = 0; q < 2; q++) {
            codes_handle *h = codes_grib_handle_new_from_samples(NULL, "GRIB1");
            cr_assert(h != NULL);
            set_l(h, "centre", 88);
            set_l(h, "table2Version", 128);
            set_l(h, "indicatorOfParameter", q == 0 ? 100 : 107);
            set_l(h, "indicatorOfTypeOfLevel", 1);
            set_l(h, "level", 0);
            set_l(h, "dataDate", 20240305);
            set_l(h, "dataTime", 600);
            set_l(h, "step", steps[k]);
            set_grid(h, &g);
            write_values(h, &g, q, (double)steps[k], 1);
            append(h, path);
        }
    zm_field *f = NULL;
    int n = 0;
    zm_error err = {0};
    cr_assert_eq(zm_read_grib(path, NULL, &f, &n, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(n, 2);
    const zm_field *hs = find(f, n, ZM_ROLE_HS), *dir = find(f, n, ZM_ROLE_WAVE_FROM);
    cr_assert(hs && dir);
    cr_assert_str_eq(hs->variable, "param100/table128");
    cr_assert_str_eq(hs->units, "m");
    cr_assert_eq(hs->nlat, 5);
    cr_assert_eq(hs->nlon, 9);
    cr_assert(fabs(hs->lat0_deg - 53.0) < 1e-9 && fabs(hs->lon0_deg + 2.0) < 1e-9);
    cr_assert(fabs(hs->dlon_deg - 1.0) < 1e-9 && hs->periodic == 0);
    const double st[] = {0, 1};
    check_analytic(hs, 0, st, 1.0, 1);
    check_analytic(dir, 1, st, PI / 180.0, 1);
    cr_assert(hs->missing_share > 0.05, "6 of 45 points are land");
    free_fields(f, n);
    /* The names forecast info shows for these local-table messages are what
     * --var accepts: here Hs and wave direction named explicitly. */
    zm_var_override ov[] = {{ZM_ROLE_HS, "param100/table128"},
                            {ZM_ROLE_WAVE_FROM, "param107/table128"}};
    zm_forecast_options opt = {.overrides = ov, .noverrides = 2};
    cr_assert_eq(zm_read_grib(path, &opt, &f, &n, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(n, 2);
    cr_assert(find(f, n, ZM_ROLE_HS) && find(f, n, ZM_ROLE_WAVE_FROM));
    cr_assert_str_eq(find(f, n, ZM_ROLE_HS)->variable, "param100/table128");
    free_fields(f, n);
}

/* A global grid starting at 180 (ECMWF open data), also scanned west-ward
 * (iScansNegatively = 1), and a region across the antimeridian. */
Test(read_grib, grib2_start_180_and_i_negative, .init = setup_dir, .fini = cleanup_dir)
{
    const geom ge = {36, 3, 60.0, 180.0, 50.0, 170.0, 10.0, 5.0, 0, 0};
    const geom gw = {36, 3, 60.0, 170.0, 50.0, 180.0, 10.0, 5.0, 0, 1};
    const char *pe = tmp_file("east.grib2"), *pw = tmp_file("west.grib2");
    codes_handle *h = grib2_msg("swh", 0, 0, 0, &ge);
    write_values(h, &ge, 0, 0.0, 0);
    append(h, pe);
    h = grib2_msg("swh", 0, 0, 0, &gw);
    write_values(h, &gw, 0, 0.0, 0);
    append(h, pw);
    zm_field *e = NULL, *w = NULL;
    int ne = 0, nw = 0;
    zm_error err = {0};
    cr_assert_eq(zm_read_grib(pe, NULL, &e, &ne, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_read_grib(pw, NULL, &w, &nw, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(ne, 1);
    cr_assert_eq(nw, 1);
    const double st[] = {0};
    for (int k = 0; k < 2; k++) {
        const zm_field *x = k ? w : e;
        cr_assert_eq(x->periodic, 1, "36 x 10 deg wraps");
        cr_assert_eq(x->nlon, 36);
        cr_assert(fabs(x->lon0_deg + 180.0) < 1e-9, "starts at 180 = -180, got %g",
                  x->lon0_deg);
        cr_assert(fabs(x->lat0_deg - 50.0) < 1e-9);
        check_analytic(x, 0, st, 1.0, 0);
    }
    for (int i = 0; i < 36 * 3; i++)
        cr_assert_eq(e->data[i], w->data[i]);
    free_fields(w, nw);

    /* 165 E .. 195 E (crossing 180): columns 160, 170, 180, 190, 200 -> 5. */
    zm_forecast_options opt = {0};
    opt.region = (zm_region){.lat_min_deg = 50, .lat_max_deg = 60, .lon_min_deg = 165,
                             .lon_max_deg = 195};
    cr_assert_eq(zm_read_grib(pe, &opt, &w, &nw, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(w->nlon, 5);
    cr_assert_eq(w->periodic, 0);
    cr_assert(fabs(w->lon0_deg - 160.0) < 1e-9, "lon0 %g", w->lon0_deg);
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 5; i++)
            cr_assert_eq(at(w, 0, j, i), at(e, 0, j, (34 + i) % 36));
    check_analytic(w, 0, st, 1.0, 0);
    free_fields(w, nw);

    /* A box spanning all longitudes keeps the grid periodic. */
    opt.region.lon_min_deg = -30;
    opt.region.lon_max_deg = 330;
    cr_assert_eq(zm_read_grib(pe, &opt, &w, &nw, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(w->nlon, 36);
    cr_assert_eq(w->periodic, 1);
    check_analytic(w, 0, st, 1.0, 0);
    free_fields(w, nw);
    free_fields(e, ne);
}

/* Wind at 80 m only: converted with the 1/7 power law (ISO 15016:2015
 * Annex C), factor (10/80)^(1/7) = 0.742997 [a closed form], with a warning;
 * with 10 m present as well, 10 m is taken and nothing is converted. */
Test(read_grib, wind_height_power_law, .init = setup_dir, .fini = cleanup_dir)
{
    const geom g = {4, 3, 50.0, 0.0, 40.0, 15.0, 5.0, 5.0, 0, 0};
    const char *p80 = tmp_file("w80.grib2"), *pboth = tmp_file("wboth.grib2");
    for (int q = 0; q < 4; q++) {
        codes_handle *h = grib2_msg(NULL, 0, 2, 2 + q % 2, &g);
        set_l(h, "typeOfFirstFixedSurface", 103);
        set_l(h, "scaleFactorOfFirstFixedSurface", 0);
        set_l(h, "scaledValueOfFirstFixedSurface", q < 2 ? 80 : 10);
        write_values(h, &g, 4 + q % 2 + (q < 2 ? 0 : 2), 0.0, 0);
        if (q < 2) {
            codes_handle *c = codes_handle_clone(h);
            append(c, p80);
        }
        append(h, pboth);
    }
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    zm_error err = {0};
    cr_assert_eq(zm_read_grib(p80, NULL, &f, &n, &w, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(n, 2);
    const double st[] = {0};
    const double factor = pow(10.0 / 80.0, 1.0 / 7.0);
    cr_assert(fabs(factor - 0.742997) < 1e-6);
    const zm_field *u = find(f, n, ZM_ROLE_WIND_U);
    cr_assert(u);
    check_analytic(u, 4, st, factor, 0);
    check_analytic(find(f, n, ZM_ROLE_WIND_V), 5, st, factor, 0);
    cr_assert(strstr(u->conversion, "80 m -> 10 m") != NULL, "%s", u->conversion);
    cr_assert(w.count >= 1 && strstr(w.text[0], "power law") != NULL, "warning expected");
    free_fields(f, n);

    zm_warnings_clear(&w);
    cr_assert_eq(zm_read_grib(pboth, NULL, &f, &n, &w, &err), ZM_OK, "%s", err.msg);
    u = find(f, n, ZM_ROLE_WIND_U);
    cr_assert_str_eq(u->variable, "10u/165");
    check_analytic(u, 6, st, 1.0, 0);
    check_analytic(find(f, n, ZM_ROLE_WIND_V), 7, st, 1.0, 0);
    cr_assert_eq(w.count, 0);
    free_fields(f, n);
}

/* ---- fixtures: what the router cannot use ------------------------------ */

static void expect_error(const char *path, int code, const char *const *parts, int nparts)
{
    zm_field *f = (zm_field *)1;
    int n = 7;
    zm_error err = {0};
    int rc = zm_read_grib(path, NULL, &f, &n, NULL, &err);
    cr_assert_eq(rc, code, "rc %d: %s", rc, err.msg);
    cr_assert(f == NULL && n == 0, "no fields on error");
    for (int k = 0; k < nparts; k++)
        cr_assert(strstr(err.msg, parts[k]) != NULL, "'%s' not in: %s", parts[k], err.msg);
}

Test(read_grib, rejects_non_latlon_grids, .init = setup_dir, .fini = cleanup_dir)
{
    const char *samples[] = {"reduced_gg_sfc_grib2", "regular_gg_sfc_grib2",
                             "rotated_ll_sfc_grib2", "polar_stereographic_sfc_grib2",
                             "lambert_bf_grib2",     "reduced_gg_sfc_grib1"};
    const char *types[] = {"reduced_gg", "regular_gg", "rotated_ll", "polar_stereographic",
                           "lambert_bf", "reduced_gg"};
    for (size_t k = 0; k < sizeof samples / sizeof samples[0]; k++) {
        const char *path = tmp_file(samples[k]);
        /* A harmless temperature first, so the bad one is message 2. */
        codes_handle *h = codes_grib_handle_new_from_samples(NULL, samples[k]);
        cr_assert(h != NULL, "%s", samples[k]);
        append(codes_handle_clone(h), path);
        set_s(h, "shortName", strstr(samples[k], "grib1") ? "10u" : "swh");
        append(h, path);
        const char *parts[] = {path, "message 2", types[k], "regular_ll"};
        expect_error(path, ZM_EPARSE, parts, 4);
    }
    /* Mercator: GRIB2 grid template 3.10 on the regular_ll sample. */
    const char *path = tmp_file("mercator.grib2");
    codes_handle *h = codes_grib_handle_new_from_samples(NULL, "regular_ll_sfc_grib2");
    set_l(h, "gridDefinitionTemplateNumber", 10);
    set_s(h, "shortName", "swh");
    append(h, path);
    const char *parts[] = {path, "message 1", "mercator"};
    expect_error(path, ZM_EPARSE, parts, 3);
}

Test(read_grib, rejects_grid_relative_wind, .init = setup_dir, .fini = cleanup_dir)
{
    const geom g = {4, 3, 50.0, 0.0, 40.0, 15.0, 5.0, 5.0, 0, 0};
    const char *path = tmp_file("gridrel.grib2");
    codes_handle *h = grib2_msg(NULL, 0, 2, 2, &g);
    set_l(h, "uvRelativeToGrid", 1);
    write_values(h, &g, 0, 0.0, 0);
    append(h, path);
    const char *parts[] = {path, "message 1", "uvRelativeToGrid = 1"};
    expect_error(path, ZM_EPARSE, parts, 3);
}

Test(read_grib, rejects_truncated_file, .init = setup_dir, .fini = cleanup_dir)
{
    const char *full = make_wave_file("full.grib2");
    const char *cut = tmp_file("cut.grib2");
    FILE *in = fopen(full, "rb"), *out = fopen(cut, "wb");
    cr_assert(in && out);
    fseek(in, 0, SEEK_END);
    long size = ftell(in);
    rewind(in);
    char *buf = malloc((size_t)size);
    cr_assert_eq(fread(buf, 1, (size_t)size, in), (size_t)size);
    /* Cut inside the last message (all 21 have the same size, so a cut at a
     * round fraction could fall on a message boundary). */
    fwrite(buf, 1, (size_t)(size - 50), out);
    free(buf);
    fclose(in);
    fclose(out);
    const char *parts[] = {cut, "truncated", "after message 20"};
    expect_error(cut, ZM_EIO, parts, 2);

    const char *junk = tmp_file("junk.grib");
    out = fopen(junk, "wb");
    fputs("not a grib file\n", out);
    fclose(out);
    const char *parts2[] = {junk, "no GRIB message"};
    expect_error(junk, ZM_EPARSE, parts2, 2);
}

Test(read_grib, rejects_duplicate_step, .init = setup_dir, .fini = cleanup_dir)
{
    const geom g = {4, 3, 50.0, 0.0, 40.0, 15.0, 5.0, 5.0, 0, 0};
    const char *path = tmp_file("dup.grib2");
    const long steps[] = {0, 6, 3, 6};
    for (int k = 0; k < 4; k++) {
        codes_handle *h = grib2_msg("swh", 0, 0, 0, &g);
        set_l(h, "step", steps[k]);
        write_values(h, &g, 0, (double)steps[k], 0);
        append(h, path);
    }
    const char *parts[] = {path, "messages 2 and 4", "swh", "duplicate"};
    expect_error(path, ZM_EPARSE, parts, 4);
}
