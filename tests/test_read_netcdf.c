/* Tests of the NetCDF forecast reader (src/weather/read_netcdf.c), its CF
 * time parser and unit wrapper: real files in ../shared/data, CDL fixtures
 * (tests/fixtures/cdl, turned into .nc by ncgen at test time) for each layout
 * of the products' documentation (CMEMS, ERA5, GFS, HYCOM, WW3) and for
 * each input the reader must refuse.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <dlfcn.h>
#include <stdint.h>
#include <sys/wait.h>
#include <math.h>
#include <netcdf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../src/weather/cftime.h"
#include "../src/weather/units.h"
#include "../src/weather/weather_internal.h"
#include "helpers.h"

#define PI 3.14159265358979323846
#define DATA_DIR ZM_SOURCE_DIR "/../shared/data"
#define CDL_DIR ZM_SOURCE_DIR "/tests/fixtures/cdl"
/* Values stored as float on the internal layout: relative rounding 6e-8; the
 * unpacking arithmetic adds nothing comparable. */
#define FTOL(x) (1e-6 * fabs(x) + 1e-7)

typedef struct tmpnc {
    char dir[64];
    char path[128];
} tmpnc;

/* ncgen -k KIND (classic, nc6 = 64-bit offset, nc4) into a fresh directory. */
static void make_nc(tmpnc *t, const char *name, const char *kind)
{
    temp_dir_make(t->dir, sizeof t->dir, "ncread");
    snprintf(t->path, sizeof t->path, "%s/%s.nc", t->dir, name);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "ncgen -k %s -o '%s' '%s/%s.cdl'", kind, t->path, CDL_DIR, name);
    cr_assert(system(cmd) == 0, "ncgen failed: %s", cmd);
}

static void drop_nc(tmpnc *t)
{
    unlink(t->path);
    rmdir(t->dir);
}

static void free_fields(zm_field *f, int n)
{
    for (int k = 0; k < n; k++) {
        free(f[k].data);
        free(f[k].time_s);
    }
    free(f);
}

static const zm_field *role(const zm_field *f, int n, zm_field_role r)
{
    for (int k = 0; k < n; k++)
        if (f[k].role == r)
            return &f[k];
    return NULL;
}

static double at(const zm_field *f, int t, int j, int i)
{
    return (double)f->data[((size_t)t * (size_t)f->nlat + (size_t)j) * (size_t)f->nlon +
                           (size_t)i];
}

static int read_file(const char *path, const zm_region *rg, zm_field **f, int *n,
                     zm_warnings *w, zm_error *e)
{
    zm_forecast_options o;
    memset(&o, 0, sizeof o);
    if (rg)
        o.region = *rg;
    zm_warnings_clear(w);
    zm_error_clear(e);
    return zm_read_netcdf(path, &o, f, n, w, e);
}

static int has_warning(const zm_warnings *w, const char *needle)
{
    for (int k = 0; k < w->count; k++)
        if (strstr(w->text[k], needle))
            return 1;
    return 0;
}

static int exists(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0;
}

/* Every value of a region read equals the full read at the same (lat, lon)
 * and time: a region is a slice, never a re-interpolation. */
static void assert_slice(const zm_field *full, const zm_field *part)
{
    cr_assert_eq(full->nlat > 0 && part->nlat > 0, 1);
    int toff = -1;
    for (int k = 0; k < full->nt; k++)
        if (full->time_s[k] == part->time_s[0])
            toff = k;
    cr_assert(toff >= 0, "region time not in full read");
    for (int t = 0; t < part->nt; t++)
        for (int j = 0; j < part->nlat; j++) {
            double lat = part->lat0_deg + j * part->dlat_deg;
            int jf = (int)lround((lat - full->lat0_deg) / full->dlat_deg);
            cr_assert(jf >= 0 && jf < full->nlat);
            for (int i = 0; i < part->nlon; i++) {
                double lon = part->lon0_deg + i * part->dlon_deg;
                long ifl = lround((lon - full->lon0_deg) / full->dlon_deg);
                ifl = ((ifl % full->nlon) + full->nlon) % full->nlon;
                double a = at(part, t, j, i), b = at(full, toff + t, jf, (int)ifl);
                cr_assert((isnan(a) && isnan(b)) || a == b,
                          "slice differs at t=%d lat=%g lon=%g: %g vs %g", t, lat, lon, a, b);
            }
        }
}

/* ---- CF time and units -------------------------------------------------- */

Test(ncread, cftime_forms)
{
    zm_cftime c;
    zm_error e;
    /* Reference epochs: 1900-01-01 is -2208988800 s and 1990-01-01 is
     * 631152000 s from 1970 (days_from_civil, cross-checked with GNU
     * `date -u -d 1900-01-01 +%s`). */
    cr_assert_eq(zm_cftime_parse("hours since 1900-01-01 00:00:00.0", "gregorian", "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, -2208988800.0, 0.0);
    cr_assert_float_eq(c.unit_s, 3600.0, 0.0);
    cr_assert_eq(zm_cftime_parse("seconds since 1970-01-01", "proleptic_gregorian", "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, 0.0, 0.0);
    cr_assert_eq(zm_cftime_parse("days since 1990-01-01T00:00:00Z", NULL, "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, 631152000.0, 0.0);
    cr_assert_float_eq(c.unit_s, 86400.0, 0.0);
    /* 2023-07-20T10:00Z = 1689847200 s (date -u -d 2023-07-20T10:00 +%s). */
    cr_assert_eq(zm_cftime_parse("hours since 2023-07-20T10:00:00", "", "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, 1689847200.0, 0.0);
    cr_assert_eq(zm_cftime_parse("hour since 1980-01-14 14:00:00", NULL, "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, 316706400.0, 0.0); /* date -u -d '1980-01-14 14:00' +%s */
    cr_assert_eq(zm_cftime_parse("milliseconds since 1970-01-01 00:00:00", NULL, "t", &c, &e), 0);
    cr_assert_float_eq(c.unit_s, 1e-3, 0.0);
    /* UTC offsets: local 2000-01-01 05:30 at +5:30 is 2000-01-01 00:00 UTC
     * = 946684800 s; "-0600" means UTC is six hours later. */
    cr_assert_eq(zm_cftime_parse("minutes since 2000-1-1 5:30:0 +5:30", NULL, "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, 946684800.0, 0.0);
    cr_assert_eq(zm_cftime_parse("seconds since 2000-01-01 00:00:00 -0600", NULL, "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, 946684800.0 + 21600.0, 0.0);
    cr_assert_eq(zm_cftime_parse("days since 2024-01-03 00:00:00 UTC", NULL, "t", &c, &e), 0);
    cr_assert_float_eq(c.ref_s, 1704240000.0, 0.0);
}

Test(ncread, cftime_rejects)
{
    zm_cftime c;
    zm_error e;
    cr_assert_eq(zm_cftime_parse("months since 2000-01-01", NULL, "f.nc: variable 'time'", &c, &e),
                 ZM_EPARSE);
    cr_assert(strstr(e.msg, "months") && strstr(e.msg, "'time'"), "%s", e.msg);
    cr_assert_eq(zm_cftime_parse("days since 2000-01-01", "360_day", "v", &c, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "calendar") && strstr(e.msg, "360_day"), "%s", e.msg);
    cr_assert_eq(zm_cftime_parse("days since 2000-01-01", "noleap", "v", &c, &e), ZM_EPARSE);
    cr_assert_eq(zm_cftime_parse("days since 1500-01-01", "standard", "v", &c, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "1582"), "%s", e.msg);
    cr_assert_eq(zm_cftime_parse("days since 1500-01-01", "proleptic_gregorian", "v", &c, &e), 0);
    cr_assert_eq(zm_cftime_parse("days after 2000-01-01", NULL, "v", &c, &e), ZM_EPARSE);
    cr_assert_eq(zm_cftime_parse("days since 2000-13-01", NULL, "v", &c, &e), ZM_EPARSE);
    cr_assert_eq(zm_cftime_parse("days since 2000-01-01 garbage", NULL, "v", &c, &e), ZM_EPARSE);
    cr_assert_eq(zm_cftime_parse("", NULL, "v", &c, &e), ZM_EPARSE);
}

Test(ncread, units)
{
    double a, b;
    zm_error e;
    /* International knot = 1852/3600 m/s exactly (udunits2 database). */
    cr_assert_eq(zm_units_linear("knots", ZM_UNIT_MPS, "v", &a, &b, &e), 0);
    cr_assert_float_eq(a, 1852.0 / 3600.0, 1e-12);
    cr_assert_float_eq(b, 0.0, 1e-15);
    cr_assert_eq(zm_units_linear("km/h", ZM_UNIT_MPS, "v", &a, &b, &e), 0);
    cr_assert_float_eq(a, 1.0 / 3.6, 1e-12);
    cr_assert_eq(zm_units_linear("m s**-1", ZM_UNIT_MPS, "v", &a, &b, &e), 0);
    cr_assert_float_eq(a, 1.0, 1e-12);
    cr_assert_eq(zm_units_linear("cm/s", ZM_UNIT_MPS, "v", &a, &b, &e), 0);
    cr_assert_float_eq(a, 0.01, 1e-14);
    cr_assert_eq(zm_units_linear("Degree true", ZM_UNIT_RAD, "v", &a, &b, &e), 0);
    cr_assert_float_eq(a, PI / 180.0, 1e-15);
    cr_assert_eq(zm_units_linear("degree", ZM_UNIT_RAD, "v", &a, &b, &e), 0);
    cr_assert_eq(zm_units_linear("hours", ZM_UNIT_S, "v", &a, &b, &e), 0);
    cr_assert_float_eq(a, 3600.0, 1e-9);
    cr_assert_eq(zm_units_linear("cm", ZM_UNIT_M, "v", &a, &b, &e), 0);
    cr_assert_float_eq(a, 0.01, 1e-14);
    /* udunits2 would "convert" s to 1/s by 1/x; that is no unit conversion. */
    cr_assert_eq(zm_units_linear("s-1", ZM_UNIT_S, "f.nc: variable 'fp'", &a, &b, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "'fp'") && strstr(e.msg, "s-1"), "%s", e.msg);
    cr_assert_eq(zm_units_convertible("s-1", ZM_UNIT_HZ), 1);
    cr_assert_eq(zm_units_convertible("s", ZM_UNIT_HZ), 0);
    cr_assert_eq(zm_units_linear("m", ZM_UNIT_MPS, "f.nc: variable 'uo'", &a, &b, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "'uo'") && strstr(e.msg, "'m'"), "%s", e.msg);
    cr_assert_eq(zm_units_linear("furlongz", ZM_UNIT_M, "f.nc: variable 'VHM0'", &a, &b, &e),
                 ZM_EPARSE);
    cr_assert(strstr(e.msg, "furlongz") && strstr(e.msg, "VHM0"), "%s", e.msg);
    cr_assert_eq(zm_units_linear("", ZM_UNIT_M, "f.nc: variable 'VHM0'", &a, &b, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "units"), "%s", e.msg);
}

/* ---- real files -------------------------------------------------------- */

Test(ncread, real_baltic)
{
    const char *path = DATA_DIR "/cmems-gfs_baltic-arkona_2023-07-20.nc";
    if (!exists(path))
        cr_skip_test("%s absent (../shared/data not available)", path);
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *hs = role(f, n, ZM_ROLE_HS), *tp = role(f, n, ZM_ROLE_TP);
    const zm_field *dir = role(f, n, ZM_ROLE_WAVE_FROM), *cu = role(f, n, ZM_ROLE_CURRENT_U);
    const zm_field *cv = role(f, n, ZM_ROLE_CURRENT_V), *wu = role(f, n, ZM_ROLE_WIND_U);
    const zm_field *wv = role(f, n, ZM_ROLE_WIND_V);
    cr_assert(hs && tp && dir && cu && cv && wu && wv, "missing roles (%d fields)", n);
    cr_assert_null(role(f, n, ZM_ROLE_T1)); /* MANIFEST.md: only VTPK */
    cr_assert_str_eq(hs->variable, "VHM0");
    cr_assert_str_eq(cu->variable, "utotal");
    cr_assert_str_eq(wu->variable, "u-component_of_wind_height_above_ground");
    cr_assert_eq(hs->nt, 10);
    cr_assert_eq(hs->nlat, 12);
    cr_assert_eq(hs->nlon, 12);
    /* ncdump -v latitude,longitude,time: 54.079 .. 54.992, 13.079 .. 13.992,
     * "hours since 2023-07-20T10:00:00" 0..27 (2023-07-20T10Z = 1689847200 s). */
    cr_assert_float_eq(hs->lat0_deg, 54.079, 1e-9);
    cr_assert_float_eq(hs->dlat_deg, 0.083, 1e-6);
    cr_assert_float_eq(hs->lon0_deg, 13.079, 1e-9);
    cr_assert_eq(hs->periodic, 0);
    cr_assert_float_eq(hs->time_s[0], 1689847200.0, 0.0);
    cr_assert_float_eq(hs->time_s[9], 1689847200.0 + 27 * 3600.0, 0.0);
    /* Spot values, `ncdump -p 9,17 -v VAR` at [time][latitude][longitude]
     * (with depth index 0 first for utotal/vtotal, height index 0 = 10 m
     * second for the winds):
     *   VHM0[3][10][2] = 0.83427037945747862, VTPK[3][10][2] = 4.1865104459254061,
     *   VMDR[3][10][2] = 272.86706046549546 degree,
     *   utotal[0][3][10][2] = -0.00067020191293811837,
     *   vtotal[0][7][1][10] = -0.0028550517084553429,
     *   u-component...[3][0][6][7] = 8.6437961938730297,
     *   v-component...[9][0][11][11] = 1.6161248805374719. */
    cr_assert_float_eq(at(hs, 3, 10, 2), 0.83427037945747862, FTOL(0.834));
    cr_assert_float_eq(at(tp, 3, 10, 2), 4.1865104459254061, FTOL(4.19));
    cr_assert_float_eq(at(dir, 3, 10, 2), 272.86706046549546 * PI / 180.0, FTOL(4.76));
    cr_assert_float_eq(at(cu, 3, 10, 2), -0.00067020191293811837, FTOL(6.7e-4));
    cr_assert_float_eq(at(cv, 7, 1, 10), -0.0028550517084553429, FTOL(2.9e-3));
    cr_assert_float_eq(at(wu, 3, 6, 7), 8.6437961938730297, FTOL(8.6));
    cr_assert_float_eq(at(wv, 9, 11, 11), 1.6161248805374719, FTOL(1.6));
    /* ncdump shows "_" (NaN) at VHM0[3][6][7] while VMDR[3][6][7] =
     * 282.93786193196689: the land masks differ between variables. */
    cr_assert(isnan(at(hs, 3, 6, 7)));
    cr_assert_float_eq(at(dir, 3, 6, 7), 282.93786193196689 * PI / 180.0, FTOL(4.9));
    cr_assert(hs->missing_share > 0.1 && hs->missing_share < 0.9, "%g", hs->missing_share);
    cr_assert_float_eq(wu->missing_share, 0.0, 0.0);
    /* The 10 m level exists: no power-law conversion, no warning. */
    cr_assert(!has_warning(&w, "power law"));
    free_fields(f, n);
}

Test(ncread, real_global_currents)
{
    const char *path = DATA_DIR "/cmems-currents_global-1deg_2024-01.nc";
    if (!exists(path))
        cr_skip_test("%s absent (../shared/data not available)", path);
    zm_field *f, *g;
    int n, m;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *u = role(f, n, ZM_ROLE_CURRENT_U), *v = role(f, n, ZM_ROLE_CURRENT_V);
    cr_assert(u && v);
    /* ncdump -v latitude: -79.54166 .. 89.45834 by 1, then 90 (a last step of
     * 0.54): the reader resamples onto 1-degree rows, which coincide with the
     * file's rows, so the 90 N row drops out and values are copied. */
    cr_assert(has_warning(&w, "irregular"));
    cr_assert_eq(u->nlat, 170);
    cr_assert_eq(u->nlon, 360);
    cr_assert_eq(u->periodic, 1);
    cr_assert_float_eq(u->lat0_deg, -79.54166, 1e-4);
    cr_assert_float_eq(u->lon0_deg, -179.54166, 1e-4);
    /* time int64 "days since 2024-01-03 00:00:00" = 0, 5, ..., 25 ->
     * 1704240000 s (2024-01-03T00Z) + k * 5 days. */
    cr_assert_eq(u->nt, 6);
    cr_assert_float_eq(u->time_s[0], 1704240000.0, 0.0);
    cr_assert_float_eq(u->time_s[5], 1704240000.0 + 25 * 86400.0, 0.0);
    /* `ncdump -p 9,17 -v uo` / `-v vo` at [time][latitude][longitude]:
     * uo[2][100][10] = 0.0282623768, vo[5][40][300] = 0.0565845557,
     * uo[0][99][359] = 0.0231183693, uo[1][169][200] = -0.0266862866. */
    cr_assert_float_eq(at(u, 2, 100, 10), 0.0282623768, 1e-9);
    cr_assert_float_eq(at(v, 5, 40, 300), 0.0565845557, 1e-9);
    cr_assert_float_eq(at(u, 0, 99, 359), 0.0231183693, 1e-9);
    cr_assert_float_eq(at(u, 1, 169, 200), -0.0266862866, 1e-9);
    cr_assert(isnan(at(u, 0, 0, 0))); /* uo[0][0][0] = _ (Antarctica) */

    /* Region across the antimeridian (the grid's seam is at -179.54):
     * a slice of the full read, two columns of bracketing included. */
    zm_region rg = {10.0, 20.0, 170.0, 190.0, 0.0, 0.0};
    cr_assert_eq(read_file(path, &rg, &g, &m, &w, &e), 0, "%s", e.msg);
    const zm_field *ur = role(g, m, ZM_ROLE_CURRENT_U);
    cr_assert_eq(ur->nlat, 12);
    cr_assert_eq(ur->nlon, 22);
    cr_assert_eq(ur->periodic, 0);
    cr_assert(ur->lon0_deg <= 170.0 && ur->lon0_deg + 21 * ur->dlon_deg >= 190.0);
    assert_slice(u, ur);
    free_fields(g, m);
    free_fields(f, n);
}

/* ---- layouts (CDL fixtures) --------------------------------------------- */

static double era5_raw(int v, int t, int e, int j, int i)
{
    return (double)((v * 101 + t * 7 + e * 3 + j * 13 + i * 5) % 2000 - 1000);
}

Test(ncread, era5_legacy)
{
    tmpnc t;
    make_nc(&t, "era5_legacy", "nc6");
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *hs = role(f, n, ZM_ROLE_HS), *tm = role(f, n, ZM_ROLE_TM10);
    const zm_field *d = role(f, n, ZM_ROLE_WAVE_FROM), *u = role(f, n, ZM_ROLE_WIND_U);
    cr_assert(hs && tm && d && u);
    /* ECMWF mwp is the inverse-moment period Tm-1,0 (ECMWF parameter database, param 140232). */
    cr_assert_str_eq(tm->variable, "mwp");
    cr_assert_null(role(f, n, ZM_ROLE_T1));
    cr_assert_eq(hs->nlat, 5);
    cr_assert_eq(hs->nlon, 12);
    cr_assert_float_eq(hs->lat0_deg, -60.0, 0.0); /* stored ascending */
    cr_assert_float_eq(hs->dlat_deg, 30.0, 1e-12);
    cr_assert_float_eq(hs->lon0_deg, 0.0, 0.0);
    cr_assert_eq(hs->periodic, 1);
    /* 1086960 h since 1900-01-01 = 2024-01-01T00Z = 1704067200 s. */
    cr_assert_float_eq(hs->time_s[0], 1704067200.0, 0.0);
    cr_assert_float_eq(hs->time_s[1], 1704067200.0 + 6 * 3600.0, 0.0);
    cr_assert(strstr(hs->conversion, "expver"), "%s", hs->conversion);
    /* Every value: file row 4-j (descending), expver = t (CDL comment). */
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 5; j++)
            for (int i = 0; i < 12; i++) {
                double want = era5_raw(0, k, k, 4 - j, i) * 1e-4 + 3.0;
                cr_assert_float_eq(at(hs, k, j, i), want, FTOL(want));
                double wd = (era5_raw(2, k, k, 4 - j, i) * 0.01 + 180.0) * PI / 180.0;
                cr_assert_float_eq(at(d, k, j, i), wd, FTOL(wd));
                double wu = era5_raw(3, k, k, 4 - j, i) * 1e-3;
                cr_assert_float_eq(at(u, k, j, i), wu, FTOL(wu));
            }
    cr_assert_float_eq(hs->missing_share, 0.0, 0.0);

    /* Regions on the periodic 0..330 grid: across the antimeridian and
     * across its seam at 0; each a slice of the full read. */
    /* Latitudes 0..35 and -35..-5 take the top and bottom rows of the
     * north-to-south file (partial, flipped hyperslabs). */
    zm_region across[2] = {{0.0, 35.0, 170.0, 190.0, 0, 0}, {-35.0, -5.0, -20.0, 20.0, 0, 0}};
    double lon0[2] = {150.0, 330.0}, lat0[2] = {0.0, -60.0};
    for (int r = 0; r < 2; r++) {
        zm_field *g;
        int m;
        cr_assert_eq(read_file(t.path, &across[r], &g, &m, &w, &e), 0, "%s", e.msg);
        const zm_field *h2 = role(g, m, ZM_ROLE_HS);
        cr_assert_eq(h2->nlon, 3);
        cr_assert_eq(h2->nlat, 3); /* bracketing rows included */
        cr_assert_float_eq(h2->lat0_deg, lat0[r], 1e-9);
        cr_assert_float_eq(h2->lon0_deg, lon0[r], 1e-9);
        assert_slice(hs, h2);
        free_fields(g, m);
    }

    /* Time window: [t0 + 6 h, t0 + 7 h] keeps only the second step. */
    zm_region tw = {0, 0, 0, 0, 1704067200.0 + 6 * 3600.0, 1704067200.0 + 7 * 3600.0};
    zm_field *g;
    int m;
    cr_assert_eq(read_file(t.path, &tw, &g, &m, &w, &e), 0, "%s", e.msg);
    cr_assert_eq(g[0].nt, 1);
    cr_assert_float_eq(g[0].time_s[0], 1704067200.0 + 6 * 3600.0, 0.0);
    free_fields(g, m);
    zm_region off = {0, 0, 0, 0, 1.8e9, 1.9e9};
    cr_assert_eq(read_file(t.path, &off, &g, &m, &w, &e), ZM_ERANGE);
    cr_assert(strstr(e.msg, "time window"), "%s", e.msg);
    free_fields(f, n);
    drop_nc(&t);
}

Test(ncread, era5_cds_new)
{
    tmpnc t;
    make_nc(&t, "era5_cds", "nc4");
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *hs = role(f, n, ZM_ROLE_HS), *t1 = role(f, n, ZM_ROLE_T1);
    const zm_field *tm = role(f, n, ZM_ROLE_TM10), *d = role(f, n, ZM_ROLE_WAVE_FROM);
    const zm_field *v = role(f, n, ZM_ROLE_WIND_V);
    cr_assert(hs && t1 && tm && d && v);
    cr_assert_str_eq(t1->variable, "mp1");
    cr_assert_str_eq(tm->variable, "mwp");
    cr_assert_str_eq(v->units, "m s**-1");
    /* valid_time int64 seconds since 1970: 1704067200, +3 h. */
    cr_assert_float_eq(hs->time_s[1], 1704078000.0, 0.0);
    cr_assert_float_eq(hs->lat0_deg, 48.5, 0.0);
    cr_assert_float_eq(hs->lon0_deg, -10.0, 0.0);
    cr_assert_float_eq(hs->dlon_deg, 0.5, 1e-12);
    cr_assert_eq(hs->periodic, 0);
    /* CDL: value = 1 + 0.5 v + 0.25 t + 0.125 jfile + 0.0625 i, jfile = 3 - j. */
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 4; j++)
            for (int i = 0; i < 5; i++) {
                double base = 0.25 * k + 0.125 * (3 - j) + 0.0625 * i;
                if (k == 1 && j == 3 && i == 0)
                    cr_assert(isnan(at(hs, k, j, i)));
                else
                    cr_assert_float_eq(at(hs, k, j, i), 1.0 + base, FTOL(2.0));
                cr_assert_float_eq(at(d, k, j, i), (2.5 + base) * PI / 180.0, 1e-7);
                cr_assert_float_eq(at(v, k, j, i), 3.5 + base, FTOL(4.0));
            }
    cr_assert_float_eq(hs->missing_share, 1.0 / 40.0, 1e-12);
    free_fields(f, n);

    /* User override: role tp taken from the variable the user names. */
    zm_var_override ov[1] = {{ZM_ROLE_TP, "mp1"}};
    zm_forecast_options o;
    memset(&o, 0, sizeof o);
    o.overrides = ov;
    o.noverrides = 1;
    cr_assert_eq(zm_read_netcdf(t.path, &o, &f, &n, &w, &e), 0, "%s", e.msg);
    cr_assert_str_eq(role(f, n, ZM_ROLE_TP)->variable, "mp1");
    free_fields(f, n);
    /* A name this file lacks: the role is left out here (it may be in
     * another file of the forecast; the container reports it if in none),
     * without falling back to the usual names. */
    zm_var_override ov2[1] = {{ZM_ROLE_HS, "VHM0_typo"}};
    o.overrides = ov2;
    cr_assert_eq(zm_read_netcdf(t.path, &o, &f, &n, &w, &e), 0, "%s", e.msg);
    cr_assert_null(role(f, n, ZM_ROLE_HS));
    cr_assert_not_null(role(f, n, ZM_ROLE_T1));
    free_fields(f, n);
    drop_nc(&t);
}

static double hycom_raw(int v, int t, int j, int i)
{
    return (double)((v * 37 + t * 11 + j * 17 + i * 3) * 10 - 1500);
}

Test(ncread, hycom_packed_0_360)
{
    tmpnc t;
    make_nc(&t, "hycom", "classic");
    zm_field *f, *g;
    int n, m;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *u = role(f, n, ZM_ROLE_CURRENT_U), *v = role(f, n, ZM_ROLE_CURRENT_V);
    cr_assert(u && v);
    cr_assert_str_eq(u->variable, "water_u");
    cr_assert_eq(u->periodic, 1);
    cr_assert_float_eq(u->lon0_deg, 0.0, 0.0);
    /* 210384 h since 2000-01-01 = 2024-01-01T00Z. */
    cr_assert_float_eq(u->time_s[0], 1704067200.0, 0.0);
    /* scale_factor is the float 0.001f: unpacked = raw * (double)0.001f. */
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 5; j++)
            for (int i = 0; i < 8; i++) {
                if (k == 0 && j == 4) {
                    cr_assert(isnan(at(u, k, j, i)), "fill -30000 must be NaN");
                    continue;
                }
                double want = hycom_raw(1, k, j, i) * (double)0.001f;
                cr_assert_float_eq(at(v, k, j, i), want, FTOL(want));
            }
    cr_assert_float_eq(u->missing_share, 8.0 / 80.0, 1e-12);
    /* Region across the grid's seam at 0 E: 315, 0, 45 (two hyperslabs). */
    zm_region rg = {-40.0, 40.0, -20.0, 20.0, 0, 0};
    cr_assert_eq(read_file(t.path, &rg, &g, &m, &w, &e), 0, "%s", e.msg);
    const zm_field *ur = role(g, m, ZM_ROLE_CURRENT_U);
    cr_assert_eq(ur->nlon, 3);
    cr_assert_float_eq(ur->lon0_deg, 315.0, 1e-9);
    cr_assert_eq(ur->nlat, 5); /* -60 and 60 bracket -40 and 40 */
    assert_slice(u, ur);
    free_fields(g, m);
    free_fields(f, n);
    drop_nc(&t);
}

Test(ncread, cmems_time_depth_lat_lon)
{
    tmpnc t;
    make_nc(&t, "cmems_currents", "nc4");
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *u = role(f, n, ZM_ROLE_CURRENT_U);
    cr_assert(u);
    cr_assert_eq(u->nlat, 3);
    cr_assert_eq(u->nlon, 6);
    cr_assert_eq(u->periodic, 1);
    cr_assert_float_eq(u->lon0_deg, -180.0, 0.0);
    /* 648672 h since 1950-01-01 = 2024-01-01T00Z; then +24 h. */
    cr_assert_float_eq(u->time_s[0], 1704067200.0, 0.0);
    cr_assert_float_eq(u->time_s[1], 1704153600.0, 0.0);
    cr_assert_float_eq(at(u, 0, 0, 0), 0.11, FTOL(0.11));
    cr_assert_float_eq(at(u, 1, 2, 4), 1.35, FTOL(1.35));
    cr_assert(isnan(at(u, 0, 1, 1)));   /* _FillValue NaN */
    cr_assert(isnan(at(u, 0, 2, 5)));   /* 7.5 > valid_max 5 */
    cr_assert_float_eq(u->missing_share, 3.0 / 36.0, 1e-12);
    free_fields(f, n);
    drop_nc(&t);
}

Test(ncread, antimeridian_regional)
{
    tmpnc t;
    make_nc(&t, "antimeridian", "classic");
    zm_field *f, *g;
    int n, m;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    cr_assert_eq(f[0].nlon, 5);
    cr_assert_float_eq(f[0].lon0_deg, 170.0, 0.0);
    cr_assert_float_eq(f[0].dlon_deg, 5.0, 1e-12);
    cr_assert_eq(f[0].periodic, 0);
    /* "days since 1990-01-01T00:00:00Z": 12418 d = 2024-01-01, +0.125 d = 3 h. */
    cr_assert_float_eq(f[0].time_s[1], 1704067200.0 + 10800.0, 1e-6);
    cr_assert_float_eq(at(&f[0], 1, 2, 4), 2.24, FTOL(2.24)); /* t=1, j=2, lon -170 */
    /* A region written west of -180 (-185 .. -172 = 175 .. 188 E). */
    zm_region rg = {-18.0, -12.0, -185.0, -172.0, 0, 0};
    cr_assert_eq(read_file(t.path, &rg, &g, &m, &w, &e), 0, "%s", e.msg);
    cr_assert_float_eq(g[0].lon0_deg, 175.0, 1e-9);
    cr_assert_eq(g[0].nlon, 4); /* 175, 180, 185, 190 */
    cr_assert_eq(g[0].nlat, 3);
    assert_slice(&f[0], &g[0]);
    free_fields(g, m);
    /* A region that misses the grid. */
    zm_region out = {-18.0, -12.0, 0.0, 20.0, 0, 0};
    cr_assert_eq(read_file(t.path, &out, &g, &m, &w, &e), ZM_ERANGE);
    cr_assert(strstr(e.msg, "VHM0") && strstr(e.msg, "longitudes"), "%s", e.msg);
    free_fields(f, n);
    drop_nc(&t);
}

Test(ncread, gfs_winds_several_heights)
{
    tmpnc t;
    make_nc(&t, "gfs_heights", "nc4");
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *u = role(f, n, ZM_ROLE_WIND_U), *v = role(f, n, ZM_ROLE_WIND_V);
    cr_assert(u && v);
    /* No 10 m level: the 20 m wind times (10/20)^(1/7) = 0.905723664
     * (ISO 15016:2015 Annex C 1/7 power law), with a warning. */
    const double fac = pow(0.5, 1.0 / 7.0);
    cr_assert_float_eq(fac, 0.905723664, 1e-9);
    cr_assert_float_eq(at(u, 0, 1, 2), 5.12 * fac, FTOL(5.0));
    cr_assert_float_eq(at(u, 1, 0, 0), 6.00 * fac, FTOL(5.0));
    cr_assert_float_eq(at(v, 1, 1, 1), -6.11 * fac, FTOL(5.0));
    cr_assert(has_warning(&w, "power law"));
    cr_assert(strstr(u->conversion, "20 m -> 10 m"), "%s", u->conversion);
    /* int64 "hours since 2023-07-20T10:00:00" = 0, 3. */
    cr_assert_float_eq(u->time_s[1], 1689847200.0 + 10800.0, 0.0);
    free_fields(f, n);
    drop_nc(&t);
}

Test(ncread, wind_scalar_height)
{
    tmpnc t;
    make_nc(&t, "wind_scalar_height", "nc4");
    zm_var_override ov[2] = {{ZM_ROLE_WIND_U, "u100"}, {ZM_ROLE_WIND_V, "v100"}};
    zm_forecast_options o;
    memset(&o, 0, sizeof o);
    o.overrides = ov;
    o.noverrides = 2;
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    zm_warnings_clear(&w);
    cr_assert_eq(zm_read_netcdf(t.path, &o, &f, &n, &w, &e), 0, "%s", e.msg);
    const zm_field *u = role(f, n, ZM_ROLE_WIND_U);
    cr_assert(u);
    /* (10/100)^(1/7) = 0.719685673 (ISO 15016:2015 power law). */
    const double fac = pow(0.1, 1.0 / 7.0);
    cr_assert_float_eq(fac, 0.719685673, 1e-9);
    cr_assert_float_eq(at(u, 0, 1, 1), 13.0 * fac, FTOL(9.4));
    cr_assert(has_warning(&w, "100 m"));
    free_fields(f, n);
    drop_nc(&t);
}

Test(ncread, ww3_names_and_units)
{
    tmpnc t;
    make_nc(&t, "ww3", "classic");
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), 0, "%s", e.msg);
    cr_assert_eq(n, 8); /* hs t01 fp dir uwnd vwnd ucur vcur */
    const zm_field *tp = role(f, n, ZM_ROLE_TP), *t1 = role(f, n, ZM_ROLE_T1);
    const zm_field *d = role(f, n, ZM_ROLE_WAVE_FROM), *cu = role(f, n, ZM_ROLE_CURRENT_U);
    cr_assert(tp && t1 && d && cu);
    cr_assert_str_eq(t1->variable, "t01");
    /* fp = 0.125 s-1 -> Tp = 8 s; 0.05 -> 20 s. */
    cr_assert_float_eq(at(tp, 0, 0, 1), 8.0, FTOL(8.0));
    cr_assert_float_eq(at(tp, 0, 1, 1), 20.0, FTOL(20.0));
    cr_assert_float_eq(at(d, 0, 1, 0), 1.5 * PI, FTOL(4.7)); /* 270 degree */
    cr_assert_float_eq(at(cu, 0, 1, 1), 0.40, FTOL(0.4));   /* 40 cm/s */
    free_fields(f, n);
    drop_nc(&t);
}

/* ---- inputs the reader must refuse -------------------------------------- */

static void expect_reject(const char *name, const char *kind, int code, const char *n1,
                          const char *n2)
{
    tmpnc t;
    make_nc(&t, name, kind);
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w;
    zm_error e;
    int rc = read_file(t.path, NULL, &f, &n, &w, &e);
    cr_assert_eq(rc, code, "%s: rc %d (%s)", name, rc, e.msg);
    cr_assert_null(f);
    cr_assert(strstr(e.msg, name), "%s: message must name the file: %s", name, e.msg);
    cr_assert(strstr(e.msg, n1), "%s: message must name '%s': %s", name, n1, e.msg);
    cr_assert(!n2 || strstr(e.msg, n2), "%s: message must name '%s': %s", name, n2, e.msg);
    drop_nc(&t);
}

Test(ncread, reject_curvilinear) { expect_reject("bad_curvilinear", "nc4", ZM_EPARSE, "VHM0", "2-D"); }
Test(ncread, reject_lambert)
{
    expect_reject("bad_lambert", "nc4", ZM_EPARSE, "projection_lambert", "lambert_conformal_conic");
}
Test(ncread, reject_rotated)
{
    expect_reject("bad_rotated", "nc4", ZM_EPARSE, "swh", "rotated_latitude_longitude");
    expect_reject("bad_rotated_nogm", "nc4", ZM_EPARSE, "swh", "rotated-pole");
}
Test(ncread, reject_grid_relative_wind)
{
    expect_reject("bad_gridwind", "classic", ZM_EPARSE, "x_wind_10m", "grid-relative");
}
Test(ncread, reject_irregular_lon)
{
    expect_reject("bad_irregular_lon", "classic", ZM_EPARSE, "longitude", "regularly");
}
Test(ncread, reject_time_not_increasing)
{
    expect_reject("bad_time", "classic", ZM_EPARSE, "'time'", "strictly increasing");
}
Test(ncread, reject_unknown_unit) { expect_reject("bad_units", "classic", ZM_EPARSE, "VHM0", "furlongz"); }
Test(ncread, reject_calendar) { expect_reject("bad_calendar", "classic", ZM_EPARSE, "calendar", "360_day"); }
Test(ncread, reject_ensemble_dim) { expect_reject("bad_ensemble", "classic", ZM_EPARSE, "VHM0", "'number'"); }

Test(ncread, reject_wind_on_pressure_level)
{
    expect_reject("bad_wind_pressure", "nc4", ZM_EPARSE, "pressure_level", "hPa");
    expect_reject("bad_wind_pressure", "nc4", ZM_EPARSE, "variable 'u'", NULL);
}

Test(ncread, reject_truncated)
{
    /* netCDF-C reads zeros past the end of a short classic file; the reader
     * checks the size the header promises. netCDF-4: HDF5 fails to open. */
    const char *kinds[2] = {"nc6", "nc4"};
    for (int k = 0; k < 2; k++) {
        tmpnc t;
        make_nc(&t, "era5_legacy", kinds[k]);
        struct stat sb;
        cr_assert_eq(stat(t.path, &sb), 0);
        cr_assert_eq(truncate(t.path, sb.st_size * 3 / 4), 0);
        zm_field *f = NULL;
        int n = 0;
        zm_warnings w;
        zm_error e;
        cr_assert_eq(read_file(t.path, NULL, &f, &n, &w, &e), ZM_EIO, "%s", e.msg);
        cr_assert(strstr(e.msg, "era5_legacy") && strstr(e.msg, "truncated"), "%s", e.msg);
        drop_nc(&t);
    }
}

Test(ncread, reject_not_netcdf)
{
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(CDL_DIR "/hycom.cdl", NULL, &f, &n, &w, &e), ZM_EIO);
    cr_assert(strstr(e.msg, "hycom.cdl"), "%s", e.msg);
}

/* A variable compressed with a filter this netCDF lacks (no zstd in Debian
 * 12's netCDF-C 4.9.0). To write one, a forked child registers a
 * pass-through HDF5 filter under zstd's id 32015 (HDF5 registered-filter
 * list), defines it on VHM0 and writes the file; the parent, where no such
 * filter exists, must refuse the variable naming the filter. HDF5 is reached
 * through dlsym (it is loaded as netCDF's dependency), so the test needs no
 * extra link flags; the struct mirrors H5Z_class2_t of HDF5 1.10. */
typedef struct h5z_class2 {
    int version;
    int id;
    unsigned encoder_present, decoder_present;
    const char *name;
    void *can_apply, *set_local;
    size_t (*filter)(unsigned flags, size_t nparams, const unsigned *params, size_t nbytes,
                     size_t *buf_size, void **buf);
} h5z_class2;

static size_t pass_through(unsigned flags, size_t nparams, const unsigned *params, size_t nbytes,
                           size_t *buf_size, void **buf)
{
    (void)flags, (void)nparams, (void)params, (void)buf_size, (void)buf;
    return nbytes;
}

static int write_filtered(const char *path)
{
    void *self = dlopen(NULL, RTLD_NOW);
    int (*reg)(const void *) = NULL;
    if (!self)
        return 1;
    *(void **)&reg = dlsym(self, "H5Zregister");
    if (!reg)
        return 2;
    h5z_class2 cls = {1, 32015, 1, 1, "fake zstd", NULL, NULL, pass_through};
    if (reg(&cls) < 0)
        return 3;
    int nc, d[3], v[4];
    if (nc_create(path, NC_NETCDF4 | NC_CLOBBER, &nc) != NC_NOERR)
        return 4;
    nc_def_dim(nc, "time", 1, &d[0]);
    nc_def_dim(nc, "latitude", 2, &d[1]);
    nc_def_dim(nc, "longitude", 2, &d[2]);
    nc_def_var(nc, "time", NC_DOUBLE, 1, &d[0], &v[0]);
    nc_def_var(nc, "latitude", NC_DOUBLE, 1, &d[1], &v[1]);
    nc_def_var(nc, "longitude", NC_DOUBLE, 1, &d[2], &v[2]);
    nc_def_var(nc, "VHM0", NC_FLOAT, 3, d, &v[3]);
    nc_put_att_text(nc, v[0], "units", 20, "hours since 2024-1-1");
    nc_put_att_text(nc, v[3], "units", 1, "m");
    if (nc_def_var_filter(nc, v[3], 32015, 0, NULL) != NC_NOERR)
        return 5;
    double t = 0, la[2] = {50, 51}, lo[2] = {1, 2};
    float hs[4] = {1, 2, 3, 4};
    nc_put_var_double(nc, v[0], &t);
    nc_put_var_double(nc, v[1], la);
    nc_put_var_double(nc, v[2], lo);
    nc_put_var_float(nc, v[3], hs);
    return nc_close(nc) == NC_NOERR ? 0 : 6;
}

Test(ncread, reject_missing_filter)
{
    char dir[64], path[128];
    temp_dir_make(dir, sizeof dir, "ncread");
    snprintf(path, sizeof path, "%s/zstd.nc", dir);
    pid_t pid = fork();
    cr_assert(pid >= 0);
    if (pid == 0)
        _exit(write_filtered(path));
    int status = 0;
    waitpid(pid, &status, 0);
    cr_assert(WIFEXITED(status) && WEXITSTATUS(status) == 0, "writer failed: %d",
              WEXITSTATUS(status));
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(path, NULL, &f, &n, &w, &e), ZM_EPARSE, "%s", e.msg);
    cr_assert(strstr(e.msg, "VHM0") && strstr(e.msg, "32015") && strstr(e.msg, "zstd"), "%s",
              e.msg);
    unlink(path);
    rmdir(dir);
}

/* ---- bounded memory ----------------------------------------------------- */

/* A global 1/12-degree, ten-day, 3-hourly VHM0 (4320 x 2041 x 80 floats =
 * 2.8 GB if read whole; the CMEMS GLOBAL_ANALYSISFORECAST_WAV_001_027
 * grid) written as netCDF-4 with
 * chunks that are never written except one patch, so the file stays small.
 * A 2 x 2 degree region must come back as about 26 x 26 x nt values. */
Test(ncread, region_bounds_memory)
{
    char dir[64], path[128];
    temp_dir_make(dir, sizeof dir, "ncread");
    snprintf(path, sizeof path, "%s/global.nc", dir);
    int nc, dt, dy, dx, vt, vy, vx, vh;
    const size_t NT = 80, NY = 2041, NX = 4320;
    cr_assert_eq(nc_create(path, NC_NETCDF4 | NC_CLOBBER, &nc), NC_NOERR);
    nc_def_dim(nc, "time", NT, &dt);
    nc_def_dim(nc, "latitude", NY, &dy);
    nc_def_dim(nc, "longitude", NX, &dx);
    nc_def_var(nc, "time", NC_DOUBLE, 1, &dt, &vt);
    nc_def_var(nc, "latitude", NC_FLOAT, 1, &dy, &vy);
    nc_def_var(nc, "longitude", NC_FLOAT, 1, &dx, &vx);
    int dims[3] = {dt, dy, dx};
    nc_def_var(nc, "VHM0", NC_FLOAT, 3, dims, &vh);
    size_t chunk[3] = {1, 256, 256};
    nc_def_var_chunking(nc, vh, NC_CHUNKED, chunk);
    float nanf_ = NAN;
    nc_put_att_float(nc, vh, "_FillValue", NC_FLOAT, 1, &nanf_);
    nc_put_att_text(nc, vt, "units", 25, "hours since 1950-01-01 00");
    nc_put_att_text(nc, vy, "units", 13, "degrees_north");
    nc_put_att_text(nc, vx, "units", 12, "degrees_east");
    nc_put_att_text(nc, vh, "units", 1, "m");
    nc_enddef(nc);
    double *tv = malloc(NT * sizeof *tv);
    float *la = malloc(NY * sizeof *la), *lo = malloc(NX * sizeof *lo);
    for (size_t k = 0; k < NT; k++)
        tv[k] = 648672.0 + 3.0 * (double)k;
    for (size_t j = 0; j < NY; j++)
        la[j] = (float)(-80.0 + (double)j / 12.0);
    for (size_t i = 0; i < NX; i++)
        lo[i] = (float)(-180.0 + (double)i / 12.0);
    nc_put_var_double(nc, vt, tv);
    nc_put_var_float(nc, vy, la);
    nc_put_var_float(nc, vx, lo);
    /* One patch of real values at 50..52 N, 0..2 E, all times: 2.5 m + the
     * column index / 1000. */
    size_t st[3] = {0, (size_t)(130 * 12), 2160}, ct[3] = {NT, 25, 25};
    float *patch = malloc(NT * 25 * 25 * sizeof *patch);
    for (size_t q = 0; q < NT * 25 * 25; q++)
        patch[q] = 2.5f + (float)(q % 25) / 1000.0f;
    cr_assert_eq(nc_put_vara_float(nc, vh, st, ct, patch), NC_NOERR);
    cr_assert_eq(nc_close(nc), NC_NOERR);
    free(tv);
    free(la);
    free(lo);
    free(patch);

    zm_region rg = {50.0, 52.0, 0.0, 2.0, 1704067200.0, 1704067200.0 + 86400.0};
    zm_field *f;
    int n;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(read_file(path, &rg, &f, &n, &w, &e), 0, "%s", e.msg);
    cr_assert_eq(n, 1);
    /* 2 degrees at 1/12 = 24 steps + 1 point; bracketing may add one row or
     * column for float coordinates; 1 day at 3 h = 9 steps. */
    cr_assert(f[0].nlat >= 25 && f[0].nlat <= 27, "nlat %d", f[0].nlat);
    cr_assert(f[0].nlon >= 25 && f[0].nlon <= 27, "nlon %d", f[0].nlon);
    cr_assert_eq(f[0].nt, 9);
    size_t cells = (size_t)f[0].nt * (size_t)f[0].nlat * (size_t)f[0].nlon;
    cr_assert(cells * sizeof(float) < 100000, "region holds %zu values", cells);
    /* The value at 51 N, 1 E (patch row 12, column 12): 2.512 m. */
    int j = (int)lround((51.0 - f[0].lat0_deg) / f[0].dlat_deg);
    int i = (int)lround((1.0 - f[0].lon0_deg) / f[0].dlon_deg);
    cr_assert_float_eq(at(&f[0], 0, j, i), 2.512, FTOL(2.5));
    free_fields(f, n);
    unlink(path);
    rmdir(dir);
}
