/* Tests of the route writers (CSV, GeoJSON, GPX, RTZ) on a small hand-made
 * voyage across the antimeridian: structure and values read back, RTZ
 * validated against the IEC 61174 schema with xmllint, the antimeridian
 * split, atomic replacement on failure, voyage totals and every check.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <dirent.h>
#include <errno.h>
#include <gsl/gsl_const_mksa.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "zermelo/route_io.h"
#include "zermelo/voyage.h"
#include "helpers.h"
#include "support/voyage_fixture.h"

#define KNOT GSL_CONST_MKSA_KNOT
#define RTZ_XSD ZM_RTZ_XSD

/* 2026-01-14T00:00:00Z (Python calendar.timegm((2026, 1, 14, 0, 0, 0))). */
#define T0 1768348800.0

/* --------------------------------------------------------------- fixture */

/* Five waypoints in the North Pacific; leg 2 crosses 180 deg eastwards,
 * the ship waits 2 h at waypoint 4. Values are arbitrary but plausible,
 * "high-entropy" so that a swapped field shows. */
static const double wp_lat[5] = {40.0, 41.0, 42.0, 42.5, 43.0};
static const double wp_lon[5] = {170.0, 175.0, -175.0, -170.0, -165.0};
static const double t_start[4] = {0, 36000, 79200, 115200}; /* s after T0 */
static const double t_end[4] = {36000, 79200, 108000, 149400};
static const double dist_m[4] = {431234.5, 512345.25, 350123.75, 402468.125};
static const double heading[4] = {1.2345, 1.4567, 1.6789, 6.2831};
static const double stw[4] = {7.123, 6.789, 5.432, 7.5};
static const double rev[4] = {1.5, 1.45, 1.2, 1.55};
static const double power[4] = {8.765e6, 8.1e6, 5.2e6, 9.0e6};
static const double fuel[4] = {15234.5, 17890.25, 9876.5, 16543.75};
static const double hs[4] = {2.35, 4.85, 6.2, 3.1};
static const double t1[4] = {7.2, 9.1, 10.4, 8.0};
static const double wave_from[4] = {4.0, 4.5, 5.0, 3.0};
static const double wind[4] = {12.3, 18.7, 22.4, 9.8};
static const double wind_from[4] = {4.1, 4.6, 5.2, 2.9};
static const double cur_e[4] = {0.12, -0.3, 0.0, 0.5};
static const double cur_n[4] = {-0.05, 0.25, 0.0, 0.0};

/* IMO MEPC.245(66) (2014 EEDI guidelines) Cf for HFO: 3.114 t CO2 / t fuel. */
#define CF_HFO 3.114

static zm_voyage make_voyage(void)
{
    zm_voyage v = zt_voyage_new("minimum time", "Bulker \"185\" & co", 4);
    for (int i = 0; i < 4; i++) {
        zm_leg *l = &v.legs[i];
        zt_leg_place(l, T0 + t_start[i], wp_lat[i], wp_lon[i], T0 + t_end[i], wp_lat[i + 1],
                     wp_lon[i + 1]);
        l->distance_m = dist_m[i];
        l->heading_rad = heading[i];
        l->cog_rad = heading[i] + 0.02;
        l->stw_mps = stw[i];
        l->sog_mps = stw[i] + 0.2;
        l->prop_rev_s = rev[i];
        l->power_w = power[i];
        l->fuel_kg = fuel[i];
        l->hs_m = hs[i];
        l->t1_s = t1[i];
        l->wave_from_rad = wave_from[i];
        l->wind_speed_mps = wind[i];
        l->wind_from_rad = wind_from[i];
        l->current_east_mps = cur_e[i];
        l->current_north_mps = cur_n[i];
    }
    v.legs[1].safety = ZM_LEG_SAFE;
    snprintf(v.legs[1].reduced_because, 96, "deck wetness \"green water\"");
    v.legs[2].safety = ZM_LEG_WARNING;
    snprintf(v.legs[2].safety_detail, 96, "slamming 0.031/h, limit 0.03");
    snprintf(v.legs[2].reduced_because, 96, "slamming");
    v.legs[3].safety = ZM_LEG_WARNING;
    snprintf(v.legs[3].safety_detail, 96, "roll & pitch <limit>");
    zm_voyage_totals(&v, CF_HFO);
    zm_warn(&v.warnings, "forecast ends before arrival: last field held");
    return v;
}

/* A voyage of n legs through the given points, other fields plausible. */
static zm_voyage make_track(int n, const double *lat, const double *lon)
{
    zm_voyage v = zt_voyage_new(NULL, NULL, n);
    for (int i = 0; i < n; i++) {
        zm_leg *l = &v.legs[i];
        zt_leg_place(l, T0 + 3600.0 * i, lat[i], lon[i], T0 + 3600.0 * (i + 1), lat[i + 1],
                     lon[i + 1]);
        l->distance_m = 1e5;
        l->stw_mps = l->sog_mps = 6.5;
    }
    zm_voyage_totals(&v, CF_HFO);
    return v;
}

/* --------------------------------------------------------------- helpers */

static char *capture(int (*w)(FILE *, const zm_voyage *, zm_error *), const zm_voyage *v, int *rc,
                     zm_error *err)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    cr_assert(f);
    *rc = w(f, v, err);
    fclose(f);
    return buf;
}

static int count(const char *hay, const char *needle)
{
    int k = 0;
    for (const char *p = hay; (p = strstr(p, needle)); p += strlen(needle))
        k++;
    return k;
}

static char tmpdir[64];

static void make_tmpdir(void)
{
    temp_dir_make(tmpdir, sizeof tmpdir, "route");
}

static void remove_tmpdir(void)
{
    temp_dir_remove(tmpdir);
}

static int have_xmllint(void)
{
    return system("command -v xmllint >/dev/null 2>&1") == 0;
}

static int xmllint(const char *args, const char *path)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "xmllint --noout %s '%s' 2>/dev/null", args, path);
    return system(cmd);
}

/* Printed values are rounded to their last decimal: read back, they agree
 * within half a unit of it (plus a little for binary representation). */
#define assert_printed(got, want, half)                                                            \
    cr_assert(fabs((got) - (want)) <= (half) * 1.0001, "%s = %.9g, want %.9g (+-%g)", #got,        \
              (double)(got), (double)(want), (double)(half))

/* ---------------------------------------------------------------- totals */

Test(route_io, totals_sum_the_legs)
{
    zm_voyage v = make_voyage();
    /* Sums of the fixture's legs, written out by hand; double
     * addition of these short binary fractions is exact. */
    cr_assert_eq(v.distance_m, 431234.5 + 512345.25 + 350123.75 + 402468.125);
    cr_assert_eq(v.fuel_kg, 59545.0);
    cr_assert(fabs(v.co2_kg - 59545.0 * 3.114) <= 1e-9 * v.co2_kg);
    cr_assert_eq(v.max_hs_m, 6.2);
    cr_assert_eq(v.max_wind_mps, 22.4);
    cr_assert_eq(v.t_depart_s, T0);
    cr_assert_eq(v.t_arrive_s, T0 + 149400);
    /* A NaN in a leg reaches the totals (so that the writers refuse it). */
    v.legs[1].hs_m = NAN; /* before the largest, 6.2 */
    v.legs[2].fuel_kg = NAN;
    zm_voyage_totals(&v, CF_HFO);
    cr_assert(isnan(v.max_hs_m) && isnan(v.fuel_kg) && isnan(v.co2_kg));
    zm_voyage_free(&v);
    cr_assert_null(v.legs);
    cr_assert_eq(v.nlegs, 0);
    zm_voyage_free(&v); /* twice, and NULL: nothing */
    zm_voyage_free(NULL);
}

/* ------------------------------------------------------------ formatting */

Test(route_io, time_and_angles)
{
    char t[ZM_ROUTE_TIME_LEN];
    cr_assert_eq(zm_route_time_utc(0, t, NULL), ZM_OK);
    cr_assert_str_eq(t, "1970-01-01T00:00:00Z");
    cr_assert_eq(zm_route_time_utc(T0 + 59.6, t, NULL), ZM_OK); /* rounds to the second */
    cr_assert_str_eq(t, "2026-01-14T00:01:00Z");
    cr_assert_eq(zm_route_time_utc(-1.0, t, NULL), ZM_OK);
    cr_assert_str_eq(t, "1969-12-31T23:59:59Z");
    zm_error err;
    cr_assert_eq(zm_route_time_utc(NAN, t, &err), ZM_ERANGE);
    cr_assert_eq(zm_route_time_utc(1e12, t, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "0000-9999"), "%s", err.msg);

    /* Exact decimal results of reductions by 360 [by hand]. */
    cr_assert_eq(zm_route_lon_deg(190.0, 7), -170.0);
    cr_assert_eq(zm_route_lon_deg(180.0, 7), -180.0);
    cr_assert_eq(zm_route_lon_deg(-180.0, 7), -180.0);
    cr_assert_eq(zm_route_lon_deg(540.0, 7), -180.0);
    cr_assert_eq(zm_route_lon_deg(179.99999999, 7), -180.0); /* rounds to 180, then wraps */
    cr_assert_eq(zm_route_lon_deg(-359.5, 1), 0.5);
    cr_assert(!signbit(zm_route_lon_deg(-1e-9, 7)));
    cr_assert_eq(zm_route_dir_deg(M_PI, 1), 180.0);
    cr_assert_eq(zm_route_dir_deg(-M_PI / 2, 1), 270.0);
    cr_assert_eq(zm_route_dir_deg(2 * M_PI - 1e-6, 1), 0.0); /* 359.99994 -> 360.0 -> 0 */
    cr_assert_eq(zm_route_dir_deg(5 * M_PI, 1), 180.0);
}

Test(route_io, format_from_path)
{
    cr_assert_eq(zm_route_format_from_path("out/route.csv"), ZM_ROUTE_CSV);
    cr_assert_eq(zm_route_format_from_path("route.GeoJSON"), ZM_ROUTE_GEOJSON);
    cr_assert_eq(zm_route_format_from_path("route.json"), ZM_ROUTE_GEOJSON);
    cr_assert_eq(zm_route_format_from_path("a.b/route.gpx"), ZM_ROUTE_GPX);
    cr_assert_eq(zm_route_format_from_path("ROUTE.RTZ"), ZM_ROUTE_RTZ);
    cr_assert_eq(zm_route_format_from_path("route.kml"), ZM_ROUTE_UNKNOWN);
    cr_assert_eq(zm_route_format_from_path("a.b/route"), ZM_ROUTE_UNKNOWN);
    cr_assert_eq(zm_route_format_from_path(".rtz"), ZM_ROUTE_UNKNOWN); /* a hidden file */
    zm_route_format f;
    zm_error err;
    cr_assert_eq(zm_route_format_parse("x/route.kml", &f, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "'.kml'"), "%s", err.msg);
    cr_assert_eq(zm_route_format_parse("x.d/route", &f, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "no file extension"), "%s", err.msg);
    /* zm_write_route with UNKNOWN takes the extension, and names a bad one. */
    zm_voyage v = make_voyage();
    cr_assert_eq(zm_write_route(&v, "/nonexistent-dir/route.kmz", ZM_ROUTE_UNKNOWN, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "'.kmz'"), "%s", err.msg);
    zm_voyage_free(&v);
}

/* ------------------------------------------------------------------- CSV */

Test(route_io, csv_rows_read_back)
{
    zm_voyage v = make_voyage();
    int rc;
    zm_error err;
    char *s = capture(zm_route_write_csv, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    const char *header = "time,wait_h,lat,lon,heading_deg,cog_deg,stw_kn,sog_kn,rpm,power_kw,"
                         "fuel_kg,wait_fuel_kg,hs_m,t1_s,wave_from_deg,wind_mps,wind_from_deg,"
                         "current_east_mps,current_north_mps,safety,safety_detail,"
                         "reduced_because\n";
    cr_assert(strncmp(s, header, strlen(header)) == 0, "header: %.300s", s);
    cr_assert_eq(count(s, "\n"), 6, "header + one row per leg + the arrival");
    const char *row = s + strlen(header);
    /* the time is when the ship is at the leg's start: at waypoint 4 it
     * arrives at 06:00 and waits 2 h (the gap after leg 3) */
    static const char *const times[4] = {"2026-01-14T00:00:00Z", "2026-01-14T10:00:00Z",
                                         "2026-01-14T22:00:00Z", "2026-01-15T06:00:00Z"};
    for (int i = 0; i < 4; i++) {
        char t[32], safety[16];
        double x[16], wait_h, wait_fuel;
        int used = 0;
        int got = sscanf(row,
                         "%31[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,"
                         "%lf,%lf,%15[^,],%n",
                         t, &wait_h, &x[0], &x[1], &x[2], &x[3], &x[4], &x[5], &x[6], &x[7], &x[8],
                         &wait_fuel, &x[9], &x[10], &x[11], &x[12], &x[13], &x[14], &x[15], safety,
                         &used);
        cr_assert_eq(got, 20, "row %d: %.200s", i + 1, row);
        cr_assert_str_eq(t, times[i]);
        assert_printed(wait_h, i == 3 ? 2.0 : 0.0, 5e-5);
        assert_printed(wait_fuel, 0.0, 5e-4);
        assert_printed(x[0], wp_lat[i], 5e-8);
        assert_printed(x[1], wp_lon[i], 5e-8); /* already in [-180, 180) */
        double hd = fmod(heading[i] * 180 / M_PI, 360);
        if (i == 3)
            hd = 0.0; /* 6.2831 rad = 359.9946 deg, printed to 0.1 deg: 360.0 -> 0.0 */
        assert_printed(x[2], hd, 0.05);
        /* cog 6.3031 rad = 361.14 deg on leg 4: written reduced to 1.1. */
        assert_printed(x[3], fmod((heading[i] + 0.02) * 180 / M_PI, 360), 0.05);
        assert_printed(x[4], stw[i] / KNOT, 5e-4); /* kn = (m/s) / (1852/3600) */
        assert_printed(x[5], (stw[i] + 0.2) / KNOT, 5e-4);
        assert_printed(x[6], rev[i] * 60, 0.05);
        assert_printed(x[7], power[i] / 1e3, 0.05);
        assert_printed(x[8], fuel[i], 5e-4);
        assert_printed(x[9], hs[i], 5e-3);
        assert_printed(x[10], t1[i], 5e-3);
        assert_printed(x[11], wave_from[i] * 180 / M_PI, 0.05);
        assert_printed(x[12], wind[i], 5e-3);
        assert_printed(x[13], wind_from[i] * 180 / M_PI, 0.05);
        assert_printed(x[14], cur_e[i], 5e-4);
        assert_printed(x[15], cur_n[i], 5e-4);
        cr_assert_str_eq(safety, i >= 2 ? "warning" : "safe");
        const char *rest = row + used;
        const char *eol = strchr(rest, '\n');
        cr_assert(eol);
        char tail[200];
        snprintf(tail, sizeof tail, "%.*s", (int)(eol - rest), rest);
        /* RFC 4180: fields with commas or quotes are quoted, quotes doubled. */
        static const char *const tails[4] = {
            ",", ",\"deck wetness \"\"green water\"\"\"",
            "\"slamming 0.031/h, limit 0.03\",slamming", "roll & pitch <limit>,"};
        cr_assert_str_eq(tail, tails[i]);
        row = eol + 1;
    }
    /* the arrival: its time and position, the leg fields empty */
    char arr[160];
    snprintf(arr, sizeof arr, "%s,,%.7f,%.7f,,,,,,,,,,,,,,,,arrival,,\n", "2026-01-15T17:30:00Z",
             wp_lat[4], zm_route_lon_deg(wp_lon[4], 7));
    cr_assert_str_eq(row, arr);
    free(s);
    zm_voyage_free(&v);
}

/* --------------------------------------------------------------- GeoJSON */

/* The latitude text after the first occurrence of `lon_text` at or after p. */
static const char *find_coord(const char *p, const char *lon_text, char *lat, size_t n)
{
    const char *q = strstr(p, lon_text);
    cr_assert(q, "no %s in %.300s", lon_text, p);
    q += strlen(lon_text);
    size_t k = strcspn(q, "]");
    snprintf(lat, n, "%.*s", (int)k, q);
    return q;
}

Test(route_io, geojson_split_at_antimeridian)
{
    zm_voyage v = make_voyage();
    int rc;
    zm_error err;
    char *s = capture(zm_route_write_geojson, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    cr_assert(strstr(s, "\"type\": \"FeatureCollection\""));
    cr_assert(strstr(s, "\"type\": \"MultiLineString\""));
    /* Two parts: [[170,40],[175,41],[180,c]] and [[-180,c],[-175,42],...].
     * Leg 2 runs from 175 E to 175 W: the crossing is half-way in
     * longitude, so at latitude 41.5 and at 10 h + 6 h = 16:00 [by hand]. */
    const char *g = strstr(s, "\"coordinates\": [[[170.0000000, 40.0000000], [175.0000000, "
                              "41.0000000], [180.0000000, ");
    cr_assert(g, "first part: %.400s", s);
    char lat_e[32], lat_w[32];
    const char *p = find_coord(g, "[180.0000000, ", lat_e, sizeof lat_e);
    p = find_coord(p, "]], [[-180.0000000, ", lat_w, sizeof lat_w);
    cr_assert_str_eq(lat_e, lat_w, "both parts end at the same latitude");
    cr_assert_str_eq(lat_e, "41.5000000");
    /* waypoint 4 twice: arriving, and leaving after the 2 h wait */
    cr_assert(strstr(p, ", [-175.0000000, 42.0000000], [-170.0000000, 42.5000000], "
                        "[-170.0000000, 42.5000000], [-165.0000000, 43.0000000]]]}"),
              "second part: %.300s", p);
    /* coordTimes aligned with the two parts, the crossing interpolated. */
    cr_assert(strstr(s, "\"coordTimes\": [[\"2026-01-14T00:00:00Z\", \"2026-01-14T10:00:00Z\", "
                        "\"2026-01-14T16:00:00Z\"], [\"2026-01-14T16:00:00Z\", "
                        "\"2026-01-14T22:00:00Z\", "),
              "%.2000s", s);
    /* Totals: 59545 kg = 59.5450 t; 149400 s = 41.5 h [by hand]. */
    cr_assert(strstr(s, "\"fuel_t\": 59.5450"));
    cr_assert(strstr(s, "\"duration_h\": 41.5000"));
    cr_assert(strstr(s, "\"max_hs_m\": 6.20"));
    cr_assert(strstr(s, "\"ship\": \"Bulker \\\"185\\\" & co\""));
    cr_assert(strstr(s, "\"warnings\": [\"forecast ends before arrival: last field held\"]"));
    /* One Point per waypoint; the last carries only its times. */
    cr_assert_eq(count(s, "\"type\": \"Point\""), 5);
    cr_assert(strstr(s, "\"waypoint\": 3, \"time\": \"2026-01-14T22:00:00Z\", \"eta\": "
                        "\"2026-01-14T22:00:00Z\", \"heading_deg\": 96.2"));
    cr_assert(strstr(s, "\"waypoint\": 4, \"time\": \"2026-01-15T08:00:00Z\", \"eta\": "
                        "\"2026-01-15T06:00:00Z\", \"wait_h\": 2.0000, \"wait_fuel_kg\": 0.000"),
              "the 2 h wait shows");
    cr_assert(strstr(s, "\"2026-01-15T06:00:00Z\", \"2026-01-15T08:00:00Z\", "
                        "\"2026-01-15T17:30:00Z\"]]"),
              "coordTimes: %.2000s", s);
    cr_assert(strstr(s, "\"duration_h\": 41.5000, \"wait_h\": 2.0000, "
                        "\"wait_at_departure_h\": 0.0000"));
    cr_assert(strstr(s, "[-165.0000000, 43.0000000]}, \"properties\": {\"waypoint\": 5, "
                        "\"time\": \"2026-01-15T17:30:00Z\", \"eta\": \"2026-01-15T17:30:00Z\"}}"));
    cr_assert(strstr(s, "\"safety_detail\": \"slamming 0.031/h, limit 0.03\""));
    cr_assert_eq(count(s, "nan") + count(s, "inf"), 0);
    free(s);
    zm_voyage_free(&v);
}

Test(route_io, geojson_westward_and_edge_cases)
{
    int rc;
    zm_error err;
    /* Westward: 175 W -> 175 E crosses -180 half-way, at 10.5 N [by hand]. */
    double lat[3] = {10.0, 11.0, 12.0}, lon[3] = {-175.0, 175.0, 170.0};
    zm_voyage v = make_track(2, lat, lon);
    char *s = capture(zm_route_write_geojson, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    cr_assert(strstr(s, "{\"type\": \"MultiLineString\", \"coordinates\": [[[-175.0000000, "
                        "10.0000000], [-180.0000000, 10.5000000]], [[180.0000000, 10.5000000], "
                        "[175.0000000, 11.0000000], [170.0000000, 12.0000000]]]}"),
              "%.400s", s);
    free(s);
    zm_voyage_free(&v);

    /* Starting on the antimeridian and going west: no one-point part; the
     * line starts at +180 (RFC 7946 allows either sign). */
    double lat2[3] = {0.0, 1.0, 2.0}, lon2[3] = {180.0, 179.0, 178.0};
    v = make_track(2, lat2, lon2);
    s = capture(zm_route_write_geojson, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    cr_assert(strstr(s, "{\"type\": \"LineString\", \"coordinates\": [[180.0000000, 0.0000000], "
                        "[179.0000000, 1.0000000], [178.0000000, 2.0000000]]}"),
              "%.400s", s);
    free(s);
    zm_voyage_free(&v);

    /* Not crossing: a LineString; lon 350 is written as -10. */
    double lat3[3] = {50.0, 49.5, 49.0}, lon3[3] = {350.0, -15.0, -20.0};
    v = make_track(2, lat3, lon3);
    s = capture(zm_route_write_geojson, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    cr_assert(strstr(s, "{\"type\": \"LineString\", \"coordinates\": [[-10.0000000, 50.0000000], "
                        "[-15.0000000, 49.5000000], [-20.0000000, 49.0000000]]}"),
              "%.400s", s);
    cr_assert_eq(count(s, "MultiLineString"), 0);
    free(s);
    zm_voyage_free(&v);
}

/* ------------------------------------------------------------- GPX / RTZ */

Test(route_io, gpx_structure, .init = make_tmpdir, .fini = remove_tmpdir)
{
    zm_voyage v = make_voyage();
    char path[128];
    snprintf(path, sizeof path, "%s/route.gpx", tmpdir);
    zm_error err;
    cr_assert_eq(zm_write_route(&v, path, zm_route_format_from_path(path), &err), ZM_OK, "%s",
                 err.msg);
    char *s = read_text(path);
    cr_assert(s);
    cr_assert(strstr(s, "<gpx version=\"1.1\" creator=\"Zermelo "));
    cr_assert(strstr(s, "xmlns=\"http://www.topografix.com/GPX/1/1\""));
    cr_assert(strstr(s, "xmlns:opencpn=\"http://www.opencpn.org\""));
    cr_assert(strstr(s, "<opencpn:planned_departure>2026-01-14T00:00:00Z"
                        "</opencpn:planned_departure>"));
    /* Mean SOG = 1696171.625 m / 149400 s / (1852/3600) = 22.07 kn [by hand]. */
    double mean_kn = 1696171.625 / 149400.0 / KNOT;
    char want[96];
    snprintf(want, sizeof want, "<opencpn:planned_speed>%.2f</opencpn:planned_speed>", mean_kn);
    cr_assert(strstr(s, want), "%s", want);
    cr_assert_eq(count(s, "<rtept "), 5);
    cr_assert(strstr(s, "<rtept lat=\"42.0000000\" lon=\"-175.0000000\">\n      "
                        "<time>2026-01-14T22:00:00Z</time>\n      <name>WP 3</name>"));
    /* Leg 2's SOG arrives at waypoint 3: (6.789 + 0.2) / 0.514444 = 13.585 kn. */
    snprintf(want, sizeof want, "planned_speed=\"%.3f\" etd=\"2026-01-14T22:00:00Z\"",
             (6.789 + 0.2) / KNOT);
    cr_assert(strstr(s, want), "%s", want);
    cr_assert(strstr(s, "<desc>Bulker &quot;185&quot; &amp; co</desc>"));
    free(s);
    if (!have_xmllint()) {
        zm_voyage_free(&v);
        remove_tmpdir(); /* a skip does not run .fini */
        cr_skip_test("xmllint not installed: GPX well-formedness not checked");
    }
    cr_assert_eq(xmllint("", path), 0, "xmllint: %s is not well-formed", path);
    zm_voyage_free(&v);
}

Test(route_io, rtz_valid_against_schema, .init = make_tmpdir, .fini = remove_tmpdir)
{
    zm_voyage v = make_voyage();
    char path[128];
    snprintf(path, sizeof path, "%s/route.rtz", tmpdir);
    zm_error err;
    cr_assert_eq(zm_write_route(&v, path, ZM_ROUTE_RTZ, &err), ZM_OK, "%s", err.msg);
    char *s = read_text(path);
    cr_assert(s);
    cr_assert(strstr(s, "<route xmlns=\"http://www.cirm.org/RTZ/1/2\" version=\"1.2\">"));
    cr_assert(strstr(s, "routeName=\"minimum time\""));
    cr_assert(strstr(s, "vesselName=\"Bulker &quot;185&quot; &amp; co\""));
    cr_assert_eq(count(s, "<waypoint id="), 5);
    cr_assert_eq(count(s, "revision=\"0\""), 5);
    cr_assert_eq(count(s, "geometryType=\"Orthodrome\""), 4,
                 "a leg on every waypoint but the first");
    cr_assert(strstr(s, "<waypoint id=\"3\" revision=\"0\" name=\"WP 3\">\n      <position "
                        "lat=\"42.0000000\" lon=\"-175.0000000\"/>"));
    cr_assert_eq(count(s, "<scheduleElement "), 5);
    cr_assert(strstr(s, "<scheduleElement waypointId=\"1\" etd=\"2026-01-14T00:00:00Z\"/>"));
    /* The 2 h wait at waypoint 4 as stay; leg 3: SOG 5.632 m/s = 10.95 kn,
     * wind 22.4 m/s = 43.5 kn, no current, rpm 72, 9.8765 t [by hand]. */
    char want[256];
    snprintf(want, sizeof want,
             "<scheduleElement waypointId=\"4\" eta=\"2026-01-15T06:00:00Z\" "
             "etd=\"2026-01-15T08:00:00Z\" stay=\"PT7200S\" speed=\"%.2f\" windSpeed=\"%.1f\" "
             "windDirection=\"%.1f\" currentSpeed=\"0.00\" currentDirection=\"0.0\" rpm=\"72\" "
             "fuel=\"9.877\"",
             5.632 / KNOT, 22.4 / KNOT, 5.2 * 180 / M_PI);
    cr_assert(strstr(s, want), "%s\nin\n%s", want, s);
    cr_assert(strstr(s, "Note=\"warning: slamming 0.031/h, limit 0.03; speed reduced: "
                        "slamming\""));
    /* Leg 1's current 0.12 E, -0.05 N sets towards atan2(0.12, -0.05) =
     * 112.6 deg at 0.13 m/s = 0.25 kn [by hand]. */
    cr_assert(strstr(s, "currentSpeed=\"0.25\" currentDirection=\"112.6\""));
    cr_assert(strstr(s, "hs_m=\"6.20\" t1_s=\"10.40\""));
    cr_assert(strstr(s, "safety_detail=\"roll &amp; pitch &lt;limit&gt;\""));
    free(s);
    if (!have_xmllint() || access(RTZ_XSD, R_OK) != 0) {
        zm_voyage_free(&v);
        remove_tmpdir(); /* a skip does not run .fini */
        cr_skip_test("xmllint or " RTZ_XSD " absent: RTZ schema validation skipped");
    }
    cr_assert_eq(xmllint("--schema '" RTZ_XSD "'", path), 0,
                 "%s does not validate against RTZ 1.2", path);
    /* The validation has teeth: the schema rejects lon = 180 (maxExclusive). */
    char bad[160];
    snprintf(bad, sizeof bad, "%s/bad.rtz", tmpdir);
    s = read_text(path);
    char *q = strstr(s, "lon=\"-175.0000000\"");
    cr_assert(q);
    memcpy(q, "lon=\" 180.0000000\"", 18);
    write_text(bad, s);
    free(s);
    cr_assert_neq(xmllint("--schema '" RTZ_XSD "'", bad), 0, "schema accepted lon = 180");
    zm_voyage_free(&v);
}

/* ----------------------------------------------------------------- waits */

/* The ship waits 1.5 h at the departure (weather), burning 600 kg idle of
 * leg 1's 15234.5 kg: the voyage keeps the requested departure T0 - 1.5 h,
 * its duration counts the wait (41.5 + 1.5 = 43 h), and every file says
 * so: the CSV's first row at T0 - 1.5 h with wait_h 1.5 and the fuel split
 * (14634.5 kg sailing, 600 kg waiting), GeoJSON's departure and its first
 * position twice in coordTimes, GPX's first <time> and its etd, RTZ's first
 * waypoint eta, etd and stay with the "stay" extension [by hand]. */
Test(route_io, wait_at_departure_in_every_file, .init = make_tmpdir, .fini = remove_tmpdir)
{
    zm_voyage v = make_voyage();
    v.legs[0].wait_s = 5400;
    v.legs[0].wait_fuel_kg = 600;
    zm_voyage_totals(&v, CF_HFO);
    cr_assert_eq(v.t_depart_s, T0 - 5400);
    cr_assert_eq(v.t_arrive_s - v.t_depart_s, 43 * 3600.0);
    double dep, way, wfuel;
    zm_voyage_waits(&v, &dep, &way, &wfuel);
    cr_assert(dep == 5400 && way == 7200 && wfuel == 600, "%g %g %g", dep, way, wfuel);
    int rc;
    zm_error err;
    char *s = capture(zm_route_write_csv, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    const char *row = strchr(s, '\n') + 1;
    cr_assert(strncmp(row, "2026-01-13T22:30:00Z,1.5000,40.0000000,170.0000000,", 51) == 0,
              "%.200s", row);
    cr_assert(strstr(row, ",14634.500,600.000,2.35,"), "%.300s", row);
    free(s);
    s = capture(zm_route_write_geojson, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    cr_assert(strstr(s, "\"departure\": \"2026-01-13T22:30:00Z\""), "%.1500s", s);
    cr_assert(strstr(s, "\"duration_h\": 43.0000, \"wait_h\": 3.5000, "
                        "\"wait_at_departure_h\": 1.5000, \"fuel_t\": 59.5450, "
                        "\"wait_fuel_t\": 0.6000"),
              "%.1500s", s);
    cr_assert(strstr(s, "[[[170.0000000, 40.0000000], [170.0000000, 40.0000000], [175.0000000"));
    cr_assert(strstr(s, "\"coordTimes\": [[\"2026-01-13T22:30:00Z\", \"2026-01-14T00:00:00Z\", "
                        "\"2026-01-14T10:00:00Z\""));
    cr_assert(strstr(s, "\"waypoint\": 1, \"time\": \"2026-01-14T00:00:00Z\", \"wait_h\": "
                        "1.5000, \"wait_fuel_kg\": 600.000, "));
    cr_assert(strstr(s, "\"fuel_kg\": 14634.500"));
    free(s);
    s = capture(zm_route_write_gpx, &v, &rc, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    cr_assert(strstr(s, "<opencpn:planned_departure>2026-01-13T22:30:00Z<"), "%s", s);
    cr_assert(strstr(s, "<time>2026-01-13T22:30:00Z</time>\n      <name>Departure</name>\n"
                        "      <extensions>\n        <opencpn:rte_properties "
                        "etd=\"2026-01-14T00:00:00Z\"/>"),
              "%s", s);
    free(s);
    char path[128];
    snprintf(path, sizeof path, "%s/wait.rtz", tmpdir);
    cr_assert_eq(zm_write_route(&v, path, ZM_ROUTE_RTZ, &err), ZM_OK, "%s", err.msg);
    s = read_text(path);
    cr_assert(strstr(s, "<scheduleElement waypointId=\"1\" eta=\"2026-01-13T22:30:00Z\" "
                        "etd=\"2026-01-14T00:00:00Z\" stay=\"PT5400S\">\n          <extensions>\n"
                        "            <extension manufacturer=\"Zermelo\" name=\"stay\" "
                        "version=\"1\" wait_h=\"1.5000\" fuel_t=\"0.6000\"/>"),
              "%s", s);
    cr_assert(strstr(s, "duration_h=\"43.0000\""));
    cr_assert(strstr(s, "waypointId=\"2\" eta=\"2026-01-14T10:00:00Z\""));
    cr_assert(strstr(s, "fuel=\"14.63"), "leg 1's sailing fuel on waypoint 2");
    free(s);
    if (have_xmllint() && access(RTZ_XSD, R_OK) == 0)
        cr_assert_eq(xmllint("--schema '" RTZ_XSD "'", path), 0,
                     "%s does not validate against RTZ 1.2", path);
    else
        cr_log_info("xmllint or " RTZ_XSD " absent: RTZ schema validation skipped");
    /* the checks: a wait is not negative, its fuel not more than the leg's */
    v.legs[0].wait_s = -1;
    cr_assert_eq(zm_route_check(&v, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "leg 1 of 4: wait_s must not be negative"), "%s", err.msg);
    v.legs[0].wait_s = 5400;
    v.legs[0].wait_fuel_kg = 20000;
    cr_assert_eq(zm_route_check(&v, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "leg 1 of 4: wait_fuel_kg 20000 is more than"), "%s", err.msg);
    zm_voyage_free(&v);
}

/* ---------------------------------------------------------------- atomic */

Test(route_io, missing_directory_leaves_nothing, .init = make_tmpdir, .fini = remove_tmpdir)
{
    zm_voyage v = make_voyage();
    char path[160];
    snprintf(path, sizeof path, "%s/no-such-dir/route.csv", tmpdir);
    zm_error err;
    cr_assert_eq(zm_write_route(&v, path, ZM_ROUTE_CSV, &err), ZM_EIO);
    cr_assert(strstr(err.msg, path), "%s", err.msg);
    cr_assert(strstr(err.msg, strerror(ENOENT)), "%s", err.msg);
    cr_assert_eq(count_entries(tmpdir), 0);
    /* The path is a directory: the rename fails, the temporary is removed. */
    snprintf(path, sizeof path, "%s/adir", tmpdir);
    cr_assert_eq(mkdir(path, 0700), 0);
    cr_assert_eq(zm_write_route(&v, path, ZM_ROUTE_RTZ, &err), ZM_EIO);
    cr_assert(strstr(err.msg, path), "%s", err.msg);
    cr_assert_eq(count_entries(tmpdir), 1, "only adir");
    zm_voyage_free(&v);
}

Test(route_io, unwritable_directory, .fini = remove_tmpdir)
{
    if (geteuid() == 0)
        cr_skip_test("running as root: directory permissions do not stop writes");
    make_tmpdir(); /* after the skip, which does not run .fini */
    zm_voyage v = make_voyage();
    char dir[160], path[200];
    snprintf(dir, sizeof dir, "%s/ro", tmpdir);
    cr_assert_eq(mkdir(dir, 0500), 0);
    snprintf(path, sizeof path, "%s/route.gpx", dir);
    zm_error err;
    cr_assert_eq(zm_write_route(&v, path, ZM_ROUTE_GPX, &err), ZM_EIO);
    cr_assert(strstr(err.msg, path) && strstr(err.msg, strerror(EACCES)), "%s", err.msg);
    cr_assert_eq(count_entries(dir), 0);
    zm_voyage_free(&v);
}

/* A write that fails half-way (file size limit, which holds even for root)
 * leaves the existing file as it was and no temporary. */
Test(route_io, failed_write_keeps_old_file, .init = make_tmpdir, .fini = remove_tmpdir)
{
    zm_voyage v = make_voyage();
    char path[160];
    snprintf(path, sizeof path, "%s/route.rtz", tmpdir);
    write_text(path, "old content\n");
    struct rlimit old, lim;
    cr_assert_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 200; /* bytes: the RTZ text is several kB */
    signal(SIGXFSZ, SIG_IGN);
    cr_assert_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
    zm_error err;
    int rc = zm_write_route(&v, path, ZM_ROUTE_RTZ, &err);
    setrlimit(RLIMIT_FSIZE, &old);
    cr_assert_eq(rc, ZM_EIO);
    cr_assert(strstr(err.msg, path), "%s", err.msg);
    char *s = read_text(path);
    cr_assert_str_eq(s, "old content\n");
    free(s);
    cr_assert_eq(count_entries(tmpdir), 1, "no temporary left");

    /* And a successful write replaces it, leaving only the new file. */
    cr_assert_eq(zm_write_route(&v, path, ZM_ROUTE_RTZ, &err), ZM_OK, "%s", err.msg);
    s = read_text(path);
    cr_assert(strstr(s, "<route xmlns=\"http://www.cirm.org/RTZ/1/2\""));
    free(s);
    cr_assert_eq(count_entries(tmpdir), 1);
    zm_voyage_free(&v);
}

/* ------------------------------------------------------------ bad voyage */

Test(route_io, nan_is_an_error_naming_leg_and_field, .init = make_tmpdir, .fini = remove_tmpdir)
{
    zm_voyage v = make_voyage();
    v.legs[2].power_w = NAN;
    char path[160];
    snprintf(path, sizeof path, "%s/route.geojson", tmpdir);
    write_text(path, "old\n");
    static const zm_route_format fmts[4] = {ZM_ROUTE_CSV, ZM_ROUTE_GEOJSON, ZM_ROUTE_GPX,
                                            ZM_ROUTE_RTZ};
    for (int k = 0; k < 4; k++) {
        zm_error err;
        cr_assert_eq(zm_write_route(&v, path, fmts[k], &err), ZM_EINVAL);
        cr_assert(strstr(err.msg, "leg 3 of 4: power_w is not finite"), "%s", err.msg);
        cr_assert(strstr(err.msg, path), "%s", err.msg);
    }
    char *s = read_text(path);
    cr_assert_str_eq(s, "old\n");
    free(s);
    cr_assert_eq(count_entries(tmpdir), 1);
    /* The stream writers refuse too, and write nothing. */
    int rc;
    zm_error err;
    s = capture(zm_route_write_csv, &v, &rc, &err);
    cr_assert_eq(rc, ZM_EINVAL);
    cr_assert_str_eq(s, "");
    free(s);
    v.legs[2].power_w = 5.2e6;
    v.legs[0].current_north_mps = INFINITY;
    s = capture(zm_route_write_rtz, &v, &rc, &err);
    cr_assert_eq(rc, ZM_EINVAL);
    cr_assert(strstr(err.msg, "leg 1 of 4: current_north_mps is not finite"), "%s", err.msg);
    free(s);
    v.legs[0].current_north_mps = 0;
    v.fuel_kg = NAN;
    cr_assert_eq(zm_route_check(&v, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "voyage total fuel_kg"), "%s", err.msg);
    zm_voyage_free(&v);
}

Test(route_io, check_rejects_bad_voyages)
{
    zm_voyage v = make_voyage();
    zm_error err;
    cr_assert_eq(zm_route_check(&v, &err), ZM_OK);

    v.legs[1].sog_mps = -0.5;
    cr_assert_eq(zm_route_check(&v, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "leg 2 of 4: sog_mps must not be negative"), "%s", err.msg);
    v.legs[1].sog_mps = 7.0;

    v.legs[2].lat_start_deg = 42.01; /* does not start where leg 2 ended */
    cr_assert_eq(zm_route_check(&v, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "leg 3 of 4 starts at"), "%s", err.msg);
    v.legs[2].lat_start_deg = 42.0;

    v.legs[2].lon_start_deg = 185.0; /* the same meridian as -175: fine */
    cr_assert_eq(zm_route_check(&v, &err), ZM_OK, "%s", err.msg);

    v.legs[3].t_start_s = v.legs[2].t_end_s - 60; /* starts before leg 3 ended */
    cr_assert_eq(zm_route_check(&v, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "leg 4 of 4 starts at t ="), "%s", err.msg);
    v.legs[3].t_start_s = T0 + 115200;

    v.legs[0].t_end_s = v.legs[0].t_start_s - 1;
    cr_assert_eq(zm_route_check(&v, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "leg 1 of 4: t_end_s"), "%s", err.msg);
    v.legs[0].t_end_s = T0 + 36000;

    v.legs[0].lat_start_deg = 91;
    cr_assert_eq(zm_route_check(&v, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "latitude 91"), "%s", err.msg);
    v.legs[0].lat_start_deg = 40;

    v.legs[1].safety = (zm_leg_safety)7;
    cr_assert_eq(zm_route_check(&v, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "leg 2 of 4: safety 7"), "%s", err.msg);
    v.legs[1].safety = ZM_LEG_SAFE;

    memset(v.legs[1].safety_detail, 'x', sizeof v.legs[1].safety_detail);
    cr_assert_eq(zm_route_check(&v, &err), ZM_EINVAL);
    v.legs[1].safety_detail[0] = '\0';

    cr_assert_eq(zm_route_check(&v, &err), ZM_OK, "%s", err.msg);
    int n = v.nlegs;
    v.nlegs = 0;
    cr_assert_eq(zm_route_check(&v, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "no legs"), "%s", err.msg);
    v.nlegs = n;
    cr_assert_eq(zm_route_check(NULL, &err), ZM_EINVAL);
    cr_assert_eq(zm_write_route(&v, NULL, ZM_ROUTE_CSV, &err), ZM_EINVAL);
    cr_assert_eq(zm_write_route(&v, "", ZM_ROUTE_CSV, &err), ZM_EINVAL);
    zm_voyage_free(&v);
}
