/* The route files read back (zm_read_route): a hand-made voyage across the
 * antimeridian with waits, written as CSV and GeoJSON by zm_write_route and
 * read again, every leg field compared to the writer's precision; and
 * malformed files, whose errors name the file and the line and column or
 * key.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <gsl/gsl_const_mksa.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/route_io.h"
#include "zermelo/voyage.h"
#include "helpers.h"
#include "support/voyage_fixture.h"

#define KNOT GSL_CONST_MKSA_KNOT
/* 2026-01-14T00:00:00Z (Python calendar.timegm((2026, 1, 14, 0, 0, 0))). */
#define T0 1768348800.0
/* IMO MEPC.245(66) (2014 EEDI guidelines) Cf for HFO: 3.114 t CO2 / t fuel. */
#define CF_HFO 3.114

static char dir[64];

static void setup(void)
{
    temp_dir_make(dir, sizeof dir, "routeread");
}
static void teardown(void)
{
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* Four legs, the second across 180 deg, a 1.5 h wait at the departure and
 * 2 h at waypoint 4; values "high-entropy" so that a swapped field shows.
 * The distance is SOG times the sailing time, as a planned leg's is. */
static zm_voyage make_voyage(void)
{
    static const double lat[5] = {40.0, 41.1234567, 42.0, 42.5, 43.0};
    static const double lon[5] = {170.0, 175.7654321, -175.0, -170.0, -165.0};
    static const double t0[4] = {5400, 36000, 79200, 115200},
                        t1[4] = {36000, 79200, 108000, 149400};
    zm_voyage v = zt_voyage_new("minimum fuel", "Bulker 185", 4);
    for (int i = 0; i < 4; i++) {
        zm_leg *l = &v.legs[i];
        zt_leg_place(l, T0 + t0[i], lat[i], lon[i], T0 + t1[i], lat[i + 1], lon[i + 1]);
        l->heading_rad = 1.2345 + 0.3 * i;
        l->cog_rad = l->heading_rad + 0.0234;
        l->stw_mps = 7.1234 - 0.4 * i;
        l->sog_mps = l->stw_mps + 0.2345;
        l->distance_m = l->sog_mps * (l->t_end_s - l->t_start_s);
        l->prop_rev_s = 1.5123 - 0.05 * i;
        l->power_w = 8.76543e6 - 1e6 * i;
        l->fuel_kg = 15234.5678 + 1000 * i;
        l->hs_m = 2.3456 + i;
        l->t1_s = 7.2345 + i;
        l->wave_from_rad = 4.0123 + 0.2 * i;
        l->wind_speed_mps = 12.345 + i;
        l->wind_from_rad = 4.1234 + 0.1 * i;
        l->current_east_mps = 0.1234 - 0.2 * i;
        l->current_north_mps = -0.0567 + 0.1 * i;
    }
    v.legs[0].wait_s = 5400;
    v.legs[0].wait_fuel_kg = 321.5;
    v.legs[0].fuel_kg += 321.5;
    v.legs[3].wait_s = 7200;
    v.legs[3].wait_fuel_kg = 456.25;
    v.legs[3].fuel_kg += 456.25;
    v.legs[1].safety = ZM_LEG_SAFE;
    snprintf(v.legs[1].reduced_because, 96, "deck wetness, \"green water\"");
    v.legs[2].safety = ZM_LEG_WARNING;
    snprintf(v.legs[2].safety_detail, 96, "slamming 0.031/h, limit 0.03");
    v.legs[3].safety = ZM_LEG_DANGER;
    snprintf(v.legs[3].safety_detail, 96, "roll");
    zm_voyage_totals(&v, CF_HFO);
    zm_warn(&v.warnings, "forecast ends before arrival");
    return v;
}

/* An angle's difference on the circle [rad]. */
static double dang(double a, double b)
{
    return fabs(remainder(a - b, 2 * M_PI));
}

/* Every field of b against a, each within half the last digit the writer
 * prints (route_csv.c, route_geojson.c: "%.7f" positions, "%.1f" angles,
 * rpm and kW, "%.3f" knots and kg, "%.2f" Hs, T1 and wind, "%.3f" current;
 * times to the second, waits to 1e-4 h), plus 1e-9 relative for the
 * conversions. */
static void compare(const zm_voyage *a, const zm_voyage *b, const char *what)
{
    cr_assert_eq(b->nlegs, a->nlegs, "%s: %d legs", what, b->nlegs);
    const double D = M_PI / 180;
    for (int i = 0; i < a->nlegs; i++) {
        const zm_leg *x = &a->legs[i], *y = &b->legs[i];
        double dur = x->t_end_s - x->t_start_s;
        struct {
            const char *name;
            double u, v, tol;
        } f[] = {
            {"t_start_s", x->t_start_s, y->t_start_s, 0.5 + 0.18 + 1e-6},
            {"t_end_s", x->t_end_s, y->t_end_s, 0.5 + 1e-6},
            {"wait_s", x->wait_s, y->wait_s, 0.18 + 1e-6},
            {"wait_fuel_kg", x->wait_fuel_kg, y->wait_fuel_kg, 5e-4 + 1e-9},
            {"lat_start_deg", x->lat_start_deg, y->lat_start_deg, 5e-8 + 1e-12},
            {"lat_end_deg", x->lat_end_deg, y->lat_end_deg, 5e-8 + 1e-12},
            {"lon_start_deg", 0, remainder(x->lon_start_deg - y->lon_start_deg, 360), 5e-8 + 1e-12},
            {"lon_end_deg", 0, remainder(x->lon_end_deg - y->lon_end_deg, 360), 5e-8 + 1e-12},
            {"heading_rad", 0, dang(x->heading_rad, y->heading_rad), 0.05 * D + 1e-9},
            {"cog_rad", 0, dang(x->cog_rad, y->cog_rad), 0.05 * D + 1e-9},
            {"stw_mps", x->stw_mps, y->stw_mps, 5e-4 * KNOT + 1e-9},
            {"sog_mps", x->sog_mps, y->sog_mps, 5e-4 * KNOT + 1e-9},
            /* SOG's rounding times the duration, whose ends are to 0.5 s */
            {"distance_m", x->distance_m, y->distance_m, 5e-4 * KNOT * dur + x->sog_mps * 1.2},
            {"prop_rev_s", x->prop_rev_s, y->prop_rev_s, 0.05 / 60 + 1e-9},
            {"power_w", x->power_w, y->power_w, 50 + 1e-3},
            {"fuel_kg", x->fuel_kg, y->fuel_kg, 1e-3 + 1e-9},
            {"hs_m", x->hs_m, y->hs_m, 5e-3 + 1e-9},
            {"t1_s", x->t1_s, y->t1_s, 5e-3 + 1e-9},
            {"wave_from_rad", 0, dang(x->wave_from_rad, y->wave_from_rad), 0.05 * D + 1e-9},
            {"wind_speed_mps", x->wind_speed_mps, y->wind_speed_mps, 5e-3 + 1e-9},
            {"wind_from_rad", 0, dang(x->wind_from_rad, y->wind_from_rad), 0.05 * D + 1e-9},
            {"current_east_mps", x->current_east_mps, y->current_east_mps, 5e-4 + 1e-9},
            {"current_north_mps", x->current_north_mps, y->current_north_mps, 5e-4 + 1e-9},
        };
        for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
            cr_assert(fabs(f[k].u - f[k].v) <= f[k].tol, "%s: leg %d %s: %.9g read back as %.9g",
                      what, i + 1, f[k].name, f[k].u, f[k].v);
        cr_assert_eq(y->safety, x->safety, "%s: leg %d safety", what, i + 1);
        cr_assert_str_eq(y->safety_detail, x->safety_detail, "%s: leg %d", what, i + 1);
        cr_assert_str_eq(y->reduced_because, x->reduced_because, "%s: leg %d", what, i + 1);
    }
    /* totals by zm_voyage_totals: the departure keeps the first wait */
    cr_assert(fabs(b->t_depart_s - a->t_depart_s) <= 0.5 + 1e-6, "%s: departure", what);
    cr_assert(fabs(b->t_arrive_s - a->t_arrive_s) <= 0.5 + 1e-6, "%s: arrival", what);
    cr_assert(fabs(b->fuel_kg - a->fuel_kg) <= 4 * 1e-3 + 1e-6, "%s: fuel", what);
    /* the GeoJSON's CO2 factor is co2_t / fuel_t, each printed to 1e-4 t */
    double ft = a->fuel_kg / 1e3, ct = a->co2_kg / 1e3;
    double tol_co2 = CF_HFO * 4e-3 + a->co2_kg * (5e-5 / ft + 5e-5 / ct) + 1e-6;
    cr_assert(fabs(b->co2_kg - a->co2_kg) <= tol_co2, "%s: CO2 %.4f %.4f", what, b->co2_kg,
              a->co2_kg);
    cr_assert(fabs(b->max_hs_m - a->max_hs_m) <= 5e-3, "%s: max Hs", what);
}

Test(route_read, csv_and_geojson_round_trip, .init = setup, .fini = teardown)
{
    zm_voyage v = make_voyage();
    const char *ext[2] = {"csv", "geojson"};
    for (int k = 0; k < 2; k++) {
        char path[128];
        snprintf(path, sizeof path, "%s/route.%s", dir, ext[k]);
        zm_error err = {0};
        cr_assert_eq(zm_write_route(&v, path, ZM_ROUTE_UNKNOWN, &err), ZM_OK, "%s", err.msg);
        zm_voyage r;
        /* the CSV carries no CO2 factor: the ship's is given; the GeoJSON's
         * own (co2_t / fuel_t) is taken */
        cr_assert_eq(zm_read_route(path, k == 0 ? CF_HFO : 0, &r, &err), ZM_OK, "%s", err.msg);
        compare(&v, &r, ext[k]);
        if (k == 0) {
            cr_assert_str_eq(r.name, "route"); /* the file's name */
        } else {
            cr_assert_str_eq(r.name, v.name);
            cr_assert_str_eq(r.ship, v.ship);
            cr_assert_eq(r.warnings.count, 1);
            cr_assert_str_eq(r.warnings.text[0], v.warnings.text[0]);
        }
        zm_voyage_free(&r);
    }
    zm_voyage_free(&v);
}

/* Writes text to dir/name and reads it as a route: the error's message. */
static int read_route_text(const char *name, const char *text, char *msg, size_t len)
{
    char path[128];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    cr_assert(f);
    fputs(text, f);
    fclose(f);
    zm_voyage r;
    zm_error err = {0};
    int rc = zm_read_route(path, 0, &r, &err);
    snprintf(msg, len, "%s", err.msg);
    if (rc == ZM_OK) {
        zm_voyage_free(&r);
        return rc;
    }
    cr_assert_eq(r.nlegs, 0, "nothing is left in out on an error");
    cr_assert_null(r.legs);
    return rc;
}

#define HEADER                                                                                     \
    "time,wait_h,lat,lon,heading_deg,cog_deg,stw_kn,sog_kn,rpm,power_kw,fuel_kg,wait_fuel_kg,"     \
    "hs_m,t1_s,wave_from_deg,wind_mps,wind_from_deg,current_east_mps,current_north_mps,safety,"    \
    "safety_detail,reduced_because\n"
#define ROW1                                                                                       \
    "2026-01-14T00:00:00Z,0.0000,40.0,170.0,70.0,71.0,13.000,13.500,90.0,8000.0,1000.000,0.000,"   \
    "2.00,7.00,230.0,10.00,235.0,0.100,0.000,safe,,\n"
#define ARRIVAL "2026-01-14T10:00:00Z,,41.0,175.0,,,,,,,,,,,,,,,,arrival,,\n"

Test(route_read, malformed_files_name_file_and_line, .init = setup, .fini = teardown)
{
    char msg[512];
    /* the good file reads: the cases below fail for their fault alone */
    cr_assert_eq(read_route_text("good.csv", HEADER ROW1 ARRIVAL, msg, sizeof msg), ZM_OK, "%s",
                 msg);
    const struct {
        const char *name, *text, *want[2];
    } bad[] = {
        {"nohdr.csv", "time,lat,lon\n" ARRIVAL, {"nohdr.csv:1", "'wait_h'"}},
        {"num.csv",
         HEADER "2026-01-14T00:00:00Z,0.0000,40.0,170.0,70.0,71.0,13.000,fast,90.0,8000.0,"
                "1000.000,0.000,2.00,7.00,230.0,10.00,235.0,0.100,0.000,safe,,\n" ARRIVAL,
         {"num.csv:2", "'sog_kn': 'fast'"}},
        {"short.csv", HEADER ROW1, {"short.csv:2", "arrival"}},
        {"order.csv",
         HEADER ROW1 "2026-01-13T10:00:00Z,,41.0,175.0,,,,,,,,,,,,,,,,arrival,,\n",
         {"order.csv:3", "order"}},
        {"time.csv",
         HEADER "yesterday,0.0000,40.0,170.0,70.0,71.0,13.000,13.500,90.0,8000.0,1000.000,0.000,"
                "2.00,7.00,230.0,10.00,235.0,0.100,0.000,safe,,\n" ARRIVAL,
         {"time.csv:2", "'time'"}},
        {"bad.geojson",
         "{\"type\": \"FeatureCollection\", \"features\": [\n"
         "{\"type\": \"Feature\", \"geometry\": {\"type\": \"Point\", "
         "\"coordinates\": [170, 40]}, \"properties\": {\"waypoint\": 1, "
         "\"time\": \"2026-01-14T00:00:00Z\"}},\n"
         "{\"type\": \"Feature\", \"geometry\": {\"type\": \"Point\", "
         "\"coordinates\": [175, 41]}, \"properties\": {\"waypoint\": 2, "
         "\"time\": \"2026-01-14T10:00:00Z\", \"eta\": \"2026-01-14T10:00:00Z\"}}\n"
         "]}\n",
         {"bad.geojson:2", "'heading_deg' missing"}},
        {"syntax.geojson",
         "{\"type\": \"FeatureCollection\",\n \"features\": [,]}\n",
         {"syntax.geojson:2", "JSON"}},
        {"track.geojson",
         "{\"type\": \"FeatureCollection\", \"features\": []}\n",
         {"track.geojson", "waypoint"}},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        int rc = read_route_text(bad[k].name, bad[k].text, msg, sizeof msg);
        cr_assert_eq(rc, ZM_EPARSE, "%s: rc %d (%s)", bad[k].name, rc, msg);
        for (int w = 0; w < 2; w++)
            cr_assert(strstr(msg, bad[k].want[w]), "%s: '%s' does not say '%s'", bad[k].name, msg,
                      bad[k].want[w]);
    }
    /* another format, and a file that is not there */
    cr_assert_eq(read_route_text("route.gpx", "<gpx/>", msg, sizeof msg), ZM_EINVAL, "%s", msg);
    zm_voyage r;
    zm_error err = {0};
    cr_assert_eq(zm_read_route("/nonexistent/r.csv", 0, &r, &err), ZM_EIO);
    cr_assert(strstr(err.msg, "/nonexistent/r.csv"), "%s", err.msg);
}
