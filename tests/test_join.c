/* Issue 17, "three providers at once": what the voyage lacks is said
 * before the search (zermelo/coverage.h) with the times and the places, a
 * role ending early, starting late or missing in a region, refused (exit 3)
 * or accepted with --partial-forecast and stated; a step present in two
 * files of different providers comes from the first named; forecast files
 * given as a directory or a glob pattern.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <netcdf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "helpers.h"
#include "support/field_fixture.h"
#include "zermelo/zermelo.h"

#define T0 1768003200.0 /* 2026-01-10T00:00Z (date -u -d 2026-01-10T00:00:00Z +%s) */
#define H 3600.0

/* ---- in-memory fields ------------------------------------------------------ */

/* A uniform field of `value` on a regular grid; periodic when nlon*dlon is 360. */
static void add_field(zm_forecast *fc, zm_field_role role, double lat0, int nlat, double dlat,
                      double lon0, int nlon, double dlon, double t0, int nt, double dt,
                      double value)
{
    zm_field f = zt_field_grid(role, "memory", nt, t0, dt, nlat, lat0, dlat, nlon, lon0, dlon);
    size_t n = (size_t)nt * (size_t)nlat * (size_t)nlon;
    for (size_t k = 0; k < n; k++)
        f.data[k] = (float)value;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
}

/* Global waves, 1 deg, periodic, 6-hourly for 10 days from T0. */
static zm_forecast *global_waves(void)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    add_field(fc, ZM_ROLE_HS, -80, 161, 1, -180, 360, 1, T0, 41, 6 * H, 2);
    add_field(fc, ZM_ROLE_T1, -80, 161, 1, -180, 360, 1, T0, 41, 6 * H, 7);
    add_field(fc, ZM_ROLE_WAVE_FROM, -80, 161, 1, -180, 360, 1, T0, 41, 6 * H, 1);
    return fc;
}

static const char *find_gap(const zm_coverage *c, const char *text)
{
    for (int k = 0; k < c->ngaps; k++)
        if (strstr(c->gap[k], text))
            return c->gap[k];
    return NULL;
}

static void log_gaps(const zm_coverage *c)
{
    for (int k = 0; k < c->ngaps; k++)
        cr_log_info("gap %d: %s", k, c->gap[k]);
}

/* Latitude where the great circle from (la1, lo1) to (la2, lo2) crosses
 * meridian lo, on the sphere: tan(lat) = (tan la1 sin(lo - lo2) - tan la2
 * sin(lo - lo1)) / sin(lo1 - lo2) (E. Williams, Aviation Formulary V1.46,
 * "Latitude of point on GC"), an oracle independent of the geodesic code. */
static double gc_lat_at(double la1, double lo1, double la2, double lo2, double lo)
{
    const double r = M_PI / 180;
    la1 *= r, lo1 *= r, la2 *= r, lo2 *= r, lo *= r;
    return atan((tan(la1) * sin(lo - lo2) - tan(la2) * sin(lo - lo1)) / sin(lo1 - lo2)) / r;
}

/* The position "DD.DD N DDD.DD E" after `after` in text into lat, lon. */
static void parse_position(const char *text, const char *after, double *lat, double *lon)
{
    const char *p = strstr(text, after);
    cr_assert(p, "'%s' in: %s", after, text);
    char ns, ew;
    cr_assert_eq(sscanf(p + strlen(after), "%lf %c %lf %c", lat, &ns, lon, &ew), 4, "%s", text);
    if (ns == 'S')
        *lat = -*lat;
    if (ew == 'W')
        *lon = -*lon;
}

/* Three providers on their own grids and axes (waves global, wind global
 * but five days only, current regional 100..170 E from 12 h late) against
 * a voyage from Yokohama towards the Aleutians' south. Expected: the wind
 * ends at T0 + 120 h while minimum time may sail until the waves end at
 * T0 + 240 h (coverage.h's window); the current starts at T0 + 12 h, after
 * the departure T0; the great circle leaves the current's grid at 170 E at
 * the latitude of the great circle there (gc_lat_at; the WGS84 geodesic
 * lies within 0.3 deg of the spherical great circle in latitude: the
 * geodetic-geocentric latitude difference is at most 0.19 deg, and the
 * two paths between the same geodetic points differ by less); the
 * longitude to the bisection's 100 m (0.0013 deg at 44 N) and the 0.01 deg
 * the message prints. */
Test(coverage, roles_ending_early_starting_late_and_missing_in_a_region)
{
    zm_forecast *fc = global_waves();
    add_field(fc, ZM_ROLE_WIND_U, -80, 161, 1, -180, 360, 1, T0, 21, 6 * H, 8);
    add_field(fc, ZM_ROLE_WIND_V, -80, 161, 1, -180, 360, 1, T0, 21, 6 * H, 0);
    add_field(fc, ZM_ROLE_CURRENT_U, 0, 61, 1, 100, 71, 1, T0 + 12 * H, 40, 6 * H, 0.5);
    add_field(fc, ZM_ROLE_CURRENT_V, 0, 61, 1, 100, 71, 1, T0 + 12 * H, 40, 6 * H, 0);
    const double lat[2] = {35.0, 45.0}, lon[2] = {140.2, -175.0};
    zm_coverage_voyage v = {.t_start_s = T0, .npoints = 2, .lat_deg = lat, .lon_deg = lon};
    zm_coverage c;
    zm_error err = {0};
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK, "%s", err.msg);
    log_gaps(&c);
    cr_assert_eq(c.ngaps, 3, "wind's end, current's start and region: %d gaps", c.ngaps);
    cr_assert(find_gap(&c, "wind ends 2026-01-15T00:00Z; the voyage's window runs to "
                           "2026-01-20T00:00Z (the end of the wave fields"));
    cr_assert(find_gap(&c, "current starts 2026-01-10T12:00Z, after the departure "
                           "2026-01-10T00:00Z"));
    const char *sp = find_gap(&c, "current covers lon 100.00..170.00 only: the voyage's region "
                                  "spans lon 140.20..185.00 (the great circle leaves it at ");
    cr_assert(sp);
    double el, eo;
    parse_position(sp, "leaves it at ", &el, &eo);
    double want = gc_lat_at(35.0, 140.2, 45.0, -175.0, 170.0);
    cr_assert(fabs(eo - 170.0) <= 0.01, "exit at lon %.3f, want 170", eo);
    cr_assert(fabs(el - want) < 0.3, "exit at lat %.3f, great circle %.3f", el, want);
    cr_assert_eq(c.roles, 1u << ZM_ROLE_WIND_U | 1u << ZM_ROLE_WIND_V | 1u << ZM_ROLE_CURRENT_U |
                              1u << ZM_ROLE_CURRENT_V);
    /* minimum fuel arriving by T0 + 96 h: the wind, ending at 120 h, is no gap */
    v.t_end_s = T0 + 96 * H;
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK);
    log_gaps(&c);
    cr_assert_eq(c.ngaps, 2, "%d gaps", c.ngaps);
    cr_assert_null(find_gap(&c, "wind"));
    cr_assert_float_eq(c.window_end_s, T0 + 96 * H, 1e-6);
    zm_forecast_destroy(fc);
}

/* Across the antimeridian: a current on 150..230 E (a grid that crosses
 * the line without wrapping) covers Yokohama to Vancouver only to 130 W
 * (= 230 E), where the great circle leaves it: the longitude exactly
 * (bisection to 100 m, printed to 0.01 deg), the latitude within 0.3 deg of
 * the spherical great circle's (as above). The global, periodic waves have
 * no gap across the line. */
Test(coverage, a_grid_across_the_antimeridian)
{
    zm_forecast *fc = global_waves();
    add_field(fc, ZM_ROLE_CURRENT_U, 0, 71, 1, 150, 81, 1, T0, 41, 6 * H, 0.3);
    add_field(fc, ZM_ROLE_CURRENT_V, 0, 71, 1, 150, 81, 1, T0, 41, 6 * H, 0);
    const double lat[2] = {35.0, 48.4}, lon[2] = {140.2, -125.2};
    zm_coverage_voyage v = {.t_start_s = T0, .npoints = 2, .lat_deg = lat, .lon_deg = lon};
    zm_coverage c;
    zm_error err = {0};
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK, "%s", err.msg);
    log_gaps(&c);
    cr_assert_eq(c.ngaps, 1, "%d gaps", c.ngaps);
    cr_assert(strstr(c.gap[0], "current covers lon 150.00..230.00 only"), "%s", c.gap[0]);
    double el, eo;
    /* the departure (140.2 E) lies west of the grid: outside from the start */
    cr_assert(strstr(c.gap[0], "(the departure at 35.00 N 140.20 E lies outside it)"), "%s",
              c.gap[0]);
    /* from inside the grid (155 E) the great circle leaves it at 130 W */
    const double lat2[2] = {40.0, 48.4}, lon2[2] = {155.0, -125.2};
    v.lat_deg = lat2;
    v.lon_deg = lon2;
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK);
    log_gaps(&c);
    cr_assert_eq(c.ngaps, 1);
    parse_position(c.gap[0], "leaves it at ", &el, &eo);
    cr_assert(fabs(eo - -130.0) <= 0.01, "exit at lon %.3f, want -130", eo);
    double want = gc_lat_at(40.0, 155.0, 48.4, -125.2, -130.0);
    cr_assert(fabs(el - want) < 0.3, "exit at lat %.3f, great circle %.3f", el, want);
    /* a voyage within the grid across the line: no gap */
    const double lat3[2] = {40.0, 45.0}, lon3[2] = {160.0, -150.0};
    v.lat_deg = lat3;
    v.lon_deg = lon3;
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK);
    cr_assert_eq(c.ngaps, 0, "%s", c.ngaps ? c.gap[0] : "");
    zm_forecast_destroy(fc);
}

/* A track (the audit) is checked at its own times: along the geodesic from
 * 40 N 160 E (T0) to 40 N 180 (T0 + 20 h), symmetric about 170 E, which it
 * crosses half way, at T0 + 10 h (the time interpolated along the track),
 * where a current on 100..170 E ends. Its window is the track's: the wind
 * ending at T0 + 12 h is a gap ("the track's end" T0 + 20 h). */
Test(coverage, a_track_at_its_times)
{
    zm_forecast *fc = global_waves();
    add_field(fc, ZM_ROLE_WIND_U, -80, 161, 1, -180, 360, 1, T0, 3, 6 * H, 5);
    add_field(fc, ZM_ROLE_WIND_V, -80, 161, 1, -180, 360, 1, T0, 3, 6 * H, 5);
    add_field(fc, ZM_ROLE_CURRENT_U, 0, 61, 1, 100, 71, 1, T0, 41, 6 * H, 0.5);
    add_field(fc, ZM_ROLE_CURRENT_V, 0, 61, 1, 100, 71, 1, T0, 41, 6 * H, 0);
    const double lat[2] = {40, 40}, lon[2] = {160, 180}, t[2] = {T0, T0 + 20 * H};
    zm_coverage_voyage v = {.t_start_s = T0,
                            .t_end_s = T0 + 20 * H,
                            .end_name = "the track's end",
                            .npoints = 2,
                            .lat_deg = lat,
                            .lon_deg = lon,
                            .t_s = t};
    zm_coverage c;
    zm_error err = {0};
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK, "%s", err.msg);
    log_gaps(&c);
    cr_assert_eq(c.ngaps, 2, "%d gaps", c.ngaps);
    cr_assert(find_gap(&c, "wind ends 2026-01-10T12:00Z; the voyage's window runs to "
                           "2026-01-10T20:00Z (the track's end)"));
    const char *g = find_gap(&c, "(the track leaves it at ");
    cr_assert(g);
    cr_assert(strstr(g, "170.00 E at 2026-01-10T10:00Z"), "%s", g);
    zm_forecast_destroy(fc);
}

/* The window keeps to the waves: a departure after them or an ETA beyond
 * them is the forecast's own limit, refused by the set-up with its own
 * message, and no role's gap; a single-step wind covers no window. */
Test(coverage, window_within_the_waves)
{
    zm_forecast *fc = global_waves();
    add_field(fc, ZM_ROLE_WIND_U, -80, 161, 1, -180, 360, 1, T0, 41, 6 * H, 5);
    add_field(fc, ZM_ROLE_WIND_V, -80, 161, 1, -180, 360, 1, T0, 41, 6 * H, 5);
    const double lat[2] = {40, 45}, lon[2] = {-30, -20};
    zm_coverage_voyage v = {
        .t_start_s = T0 + 300 * H, .npoints = 2, .lat_deg = lat, .lon_deg = lon};
    zm_coverage c;
    zm_error err = {0};
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK);
    cr_assert_eq(c.ngaps, 0, "departure after the waves: %s", c.ngaps ? c.gap[0] : "");
    v.t_start_s = T0;
    v.t_end_s = T0 + 400 * H;
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK);
    cr_assert_eq(c.ngaps, 0, "ETA after the waves: %s", c.ngaps ? c.gap[0] : "");
    cr_assert_float_eq(c.window_end_s, T0 + 240 * H, 1e-6);
    zm_forecast_destroy(fc);
    fc = global_waves();
    add_field(fc, ZM_ROLE_CURRENT_U, -80, 161, 1, -180, 360, 1, T0 + 24 * H, 1, 6 * H, 0.2);
    add_field(fc, ZM_ROLE_CURRENT_V, -80, 161, 1, -180, 360, 1, T0 + 24 * H, 1, 6 * H, 0.2);
    v.t_end_s = T0 + 48 * H;
    cr_assert_eq(zm_coverage_check(fc, &v, &c, &err), ZM_OK);
    log_gaps(&c);
    cr_assert(find_gap(&c, "current starts 2026-01-11T00:00Z"));
    cr_assert(find_gap(&c, "current ends 2026-01-11T00:00Z"));
    double a, b;
    cr_assert_eq(zm_coverage_window(fc, 1, &a, &b), ZM_OK);
    cr_assert_float_eq(b, T0 + 240 * H, 1e-6, "partial: the waves' span");
    cr_assert_eq(zm_coverage_window(fc, 0, &a, &b), ZM_OK);
    cr_assert_float_eq(b, T0 + 24 * H, 1e-6, "all roles: the single step");
    zm_forecast_destroy(fc);
}

/* ---- files of three providers ---------------------------------------------- */

typedef enum provider { WAVES, WIND, CURRENT } provider;

/* A uniform synthetic file (zm_synth_write: Hs 2 m, T1 7 s from the west,
 * wind `value` m/s from the west, current `value` m/s to the east) of
 * which only the provider's variables are seen: the others are renamed
 * 'hidden_NAME' and lose their standard_name, so that no role reads them. */
static void provider_file(const char *path, provider kind, double lat0, double lat1, double lon0,
                          double lon1, double res, double start_h, double hours, double step_h,
                          double value)
{
    zm_synth_params sp;
    zm_synth_defaults(&sp, ZM_SYNTH_UNIFORM_CURRENT);
    sp.lat_min_deg = lat0;
    sp.lat_max_deg = lat1;
    sp.lon_min_deg = lon0;
    sp.lon_max_deg = lon1;
    sp.res_deg = res;
    sp.t_start_s = T0 + start_h * H;
    sp.duration_s = hours * H;
    sp.step_s = step_h * H;
    sp.hs_m = 2;
    sp.t1_s = 7;
    sp.wave_from_rad = 1.5 * M_PI;
    sp.wind_mps = kind == WIND ? value : 8;
    sp.wind_from_rad = 1.5 * M_PI;
    sp.current_mps = kind == CURRENT ? value : 0.5;
    sp.current_to_rad = 0.5 * M_PI;
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&sp, path, &err), ZM_OK, "%s", err.msg);
    static const char *const waves[] = {"VHM0", "VTM01", "VTM02", "VMDR"};
    static const char *const wind[] = {"eastward_wind", "northward_wind"};
    static const char *const current[] = {"uo", "vo"};
    const char *const *hide[3];
    int nh = 0, count[3];
    if (kind != WAVES)
        hide[nh] = waves, count[nh++] = 4;
    if (kind != WIND)
        hide[nh] = wind, count[nh++] = 2;
    if (kind != CURRENT)
        hide[nh] = current, count[nh++] = 2;
    int nc, v;
    cr_assert_eq(nc_open(path, NC_WRITE, &nc), NC_NOERR, "%s", path);
    cr_assert_eq(nc_redef(nc), NC_NOERR);
    for (int g = 0; g < nh; g++)
        for (int k = 0; k < count[g]; k++) {
            char name[64];
            snprintf(name, sizeof name, "hidden_%s", hide[g][k]);
            cr_assert_eq(nc_inq_varid(nc, hide[g][k], &v), NC_NOERR, "%s", hide[g][k]);
            cr_assert_eq(nc_rename_var(nc, v, name), NC_NOERR);
            nc_del_att(nc, v, "standard_name");
            nc_del_att(nc, v, "long_name");
        }
    cr_assert_eq(nc_close(nc), NC_NOERR);
}

static char dir[64];

static void setup(void)
{
    temp_dir_make(dir, sizeof dir, "join");
}

static void teardown(void)
{
    temp_dir_remove(dir);
}

#define SHIP "ships/bulker-185.ship"

/* The three providers of the coverage test as files (waves global 1 deg
 * 6-hourly for 10 days; wind global 1 deg for 5 days; current 0.5 deg,
 * 3-hourly, over 0..60 N, 100..170 E): a route towards the Aleutians' south
 * is refused before the search (exit 3, README "Exit codes") with both
 * gaps; --partial-forecast plans it, wind and current calm where missing,
 * and the gaps are in the route's warnings, in the text and in JSON. */
Test(join, three_providers_refused_then_planned_with_the_gaps_stated, .init = setup,
     .fini = teardown, .timeout = 240)
{
    char w[128], u[128], c[128], args[1024];
    snprintf(w, sizeof w, "%s/waves.nc", dir);
    snprintf(u, sizeof u, "%s/wind.nc", dir);
    snprintf(c, sizeof c, "%s/cur.nc", dir);
    provider_file(w, WAVES, -80, 80, -180, 180, 1, 0, 240, 6, 0);
    provider_file(u, WIND, -80, 80, -180, 180, 1, 0, 120, 6, 8);
    provider_file(c, CURRENT, 0, 60, 100, 170, 0.5, 0, 240, 3, 0.5);
    const char *voyage = "--from 35.0,140.2 --to 45,-175 --depart 2026-01-10T00:00Z "
                         "--resolution 2";
    snprintf(args, sizeof args,
             "route --ship " SHIP " --forecast %s --forecast %s --forecast %s %s", w, u, c, voyage);
    run *r = zm(args);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "the forecast lacks part of the voyage"), "%s", r->err);
    cr_assert(strstr(r->err, "wind ends 2026-01-15T00:00Z; the voyage's window runs to "
                             "2026-01-20T00:00Z"),
              "%s", r->err);
    cr_assert(strstr(r->err, "current covers lon "), "%s", r->err);
    cr_assert(strstr(r->err, "(the great circle leaves it at "), "%s", r->err);
    cr_assert(strstr(r->err, "--partial-forecast"), "%s", r->err);
    cr_assert_eq(r->out[0], '\0', "nothing planned: %s", r->out);
    free(r);
    snprintf(args, sizeof args,
             "route --ship " SHIP " --forecast %s --forecast %s --forecast %s %s "
             "--partial-forecast --json --quiet",
             w, u, c, voyage);
    r = zm(args);
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->out, "\"partial forecast: wind ends 2026-01-15T00:00Z"), "%s", r->out);
    cr_assert(strstr(r->out, "\"partial forecast: current covers lon "), "%s", r->out);
    cr_assert(strstr(r->out, "wind and current were taken as calm where missing"), "%s", r->out);
    free(r);
    snprintf(args, sizeof args,
             "route --ship " SHIP " --forecast %s --forecast %s --forecast %s %s "
             "--partial-forecast",
             w, u, c, voyage);
    r = zm(args);
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->out, "partial forecast: wind ends 2026-01-15T00:00Z"), "%s", r->out);
    free(r);
}

/* "A step present in two files comes from the first named", across
 * providers: wind from two providers on the same grid (A: 8 m/s, steps 0..48
 * h; B: 12 m/s, steps 24..96 h), waves and current from two more files on
 * other grids. The steps 24..48 h are in both: from A when A is named first,
 * from B otherwise (forecast.h, zm_forecast_open; README "Several forecast
 * files"); 72 h is B's alone; a warning names the shared steps. Expected
 * values are the files' own uniform winds, exact in float32. */
Test(join, a_step_in_two_providers_comes_from_the_first_named, .init = setup, .fini = teardown)
{
    char w[128], a[128], b[128], c[128];
    snprintf(w, sizeof w, "%s/waves.nc", dir);
    snprintf(a, sizeof a, "%s/wind-a.nc", dir);
    snprintf(b, sizeof b, "%s/wind-b.nc", dir);
    snprintf(c, sizeof c, "%s/cur.nc", dir);
    provider_file(w, WAVES, 30, 50, -40, -10, 0.5, 0, 96, 3, 0);
    provider_file(a, WIND, 30, 50, -40, -10, 1, 0, 48, 6, 8);
    provider_file(b, WIND, 30, 50, -40, -10, 1, 24, 72, 6, 12);
    provider_file(c, CURRENT, 35, 45, -35, -15, 0.25, 0, 96, 1, 0.4);
    for (int order = 0; order < 2; order++) {
        const char *paths[4] = {w, order ? b : a, order ? a : b, c};
        zm_forecast *fc = NULL;
        zm_warnings warn = {0};
        zm_error err = {0};
        cr_assert_eq(zm_forecast_open(paths, 4, NULL, &fc, &warn, &err), ZM_OK, "%s", err.msg);
        int named = 0;
        for (int k = 0; k < warn.count; k++)
            named |= strstr(warn.text[k], "time steps are in both") != NULL;
        cr_assert(named, "a warning names the steps in both files");
        double at[3] = {36, 48, 72}, want[3] = {order ? 12 : 8, order ? 12 : 8, 12};
        for (int k = 0; k < 3; k++) {
            zm_sample s;
            zm_forecast_sample(fc, T0 + at[k] * H, 40, -25, &s);
            cr_assert_eq(s.wind, ZM_SAMPLE_OK);
            cr_assert_float_eq(s.sea.wind_speed_mps, want[k], 1e-4,
                               "order %d, %.0f h: wind %.4f m/s, want %.0f", order, at[k],
                               s.sea.wind_speed_mps, want[k]);
            cr_assert_eq(s.current, ZM_SAMPLE_OK);
            cr_assert_float_eq(hypot(s.sea.current_east_mps, s.sea.current_north_mps), 0.4, 1e-5);
        }
        const zm_field *hs = zm_forecast_field(fc, ZM_ROLE_HS);
        const zm_field *cu = zm_forecast_field(fc, ZM_ROLE_CURRENT_U);
        const zm_field *wu = zm_forecast_field(fc, ZM_ROLE_WIND_U);
        cr_assert(hs && cu && wu);
        cr_assert_float_eq(hs->dlat_deg, 0.5, 1e-12, "waves keep their own grid");
        cr_assert_float_eq(cu->dlat_deg, 0.25, 1e-12, "current keeps its own grid");
        cr_assert_eq(wu->nt, 17, "wind steps 0..96 h every 6 h once: %d", wu->nt);
        zm_forecast_destroy(fc);
    }
}

/* --forecast DIR and --forecast 'PATTERN': every GRIB or NetCDF file of the
 * directory, by name, the others skipped with a note (a GFS-style .idx); a
 * pattern through glob(3); an empty directory and a pattern that matches
 * nothing are errors naming them (exit 3). The same three providers whole
 * (all covering the voyage) plan the same route as named one by one. */
Test(join, forecast_as_a_directory_or_a_glob, .init = setup, .fini = teardown, .timeout = 240)
{
    char sub[128], w[160], u[160], c[160], idx[160], args[1024];
    snprintf(sub, sizeof sub, "%s/fc", dir);
    cr_assert_eq(mkdir(sub, 0700), 0);
    snprintf(w, sizeof w, "%s/a-waves.nc", sub);
    snprintf(u, sizeof u, "%s/b-wind.nc", sub);
    snprintf(c, sizeof c, "%s/c-cur.nc", sub);
    snprintf(idx, sizeof idx, "%s/b-wind.nc.idx", sub);
    provider_file(w, WAVES, 30, 50, -40, -10, 0.5, 0, 72, 3, 0);
    provider_file(u, WIND, 30, 50, -40, -10, 1, 0, 72, 6, 10);
    provider_file(c, CURRENT, 30, 50, -40, -10, 0.25, 0, 72, 1, 0.4);
    write_text(idx, "1:0:d=2026011000:UGRD:10 m above ground:anl:\n");
    const char *voyage = "--from 40,-30 --to 43,-20 --depart 2026-01-10T00:00Z --resolution 0.5 "
                         "--no-land --quiet";
    snprintf(args, sizeof args,
             "route --ship " SHIP " --forecast %s --forecast %s --forecast %s %s", w, u, c, voyage);
    run *r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    char *named = strdup(r->out);
    cr_assert(named);
    free(r);
    snprintf(args, sizeof args, "route --ship " SHIP " --forecast %s %s", sub, voyage);
    r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert_str_eq(r->out, named, "the directory plans as the files named one by one");
    cr_assert(strstr(r->err, "b-wind.nc.idx skipped: neither GRIB nor NetCDF"), "%s", r->err);
    free(r);
    snprintf(args, sizeof args, "route --ship " SHIP " --forecast '%s/*-*.nc*' %s", sub, voyage);
    r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert_str_eq(r->out, named, "the pattern plans as the files named one by one");
    cr_assert(strstr(r->err, "b-wind.nc.idx skipped"), "%s", r->err);
    free(r);
    snprintf(args, sizeof args, "route --ship " SHIP " --forecast '%s/gfs.t00z.pgrb2.0p25.f*' %s",
             sub, voyage);
    r = zm(args);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "gfs.t00z.pgrb2.0p25.f*': no file matches the pattern"), "%s", r->err);
    free(r);
    /* forecast info takes the same: the directory and the pattern describe
     * the three files (the .idx skipped), as named one by one */
    snprintf(args, sizeof args, "forecast info %s %s %s --json", w, u, c);
    r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    char *info = strdup(r->out);
    cr_assert(info);
    free(r);
    snprintf(args, sizeof args, "forecast info %s --json", sub);
    r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert_str_eq(r->out, info, "forecast info of the directory as of the files");
    free(r);
    snprintf(args, sizeof args, "forecast info '%s/*-*.nc*' --json", sub);
    r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert_str_eq(r->out, info, "forecast info of the pattern as of the files");
    free(r);
    free(info);
    char empty[160];
    snprintf(empty, sizeof empty, "%s/empty", dir);
    cr_assert_eq(mkdir(empty, 0700), 0);
    snprintf(args, sizeof args, "route --ship " SHIP " --forecast %s %s", empty, voyage);
    r = zm(args);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "empty: the directory holds no GRIB or NetCDF file"), "%s", r->err);
    free(r);
    free(named);
}

/* What --partial-forecast does to a leg (zm_leg_config.partial_forecast):
 * a leg from inside a current field (0.5 m/s east on 30..50 N, 40..20 W)
 * to beyond its eastern edge is blocked ("outside the forecast") without
 * it; with it the leg is sailed, the current calm beyond the edge, so the
 * leg takes longer than if the current pushed it all the way (the
 * evaluator's own leg on a field wide enough, same waves and wind) and no
 * longer than with no current at all; waves beyond their field still
 * block. Expected orderings follow from the current's sign alone. */
Test(join, partial_forecast_takes_missing_current_as_calm)
{
    zm_ship *ship = load_ship("bulker-185.ship");
    /* the response models through the tests' cache, as zm() gives the CLI */
    char cache[512];
    const char *env = getenv("ZERMELO_CACHE_DIR"), *slash = strrchr(ZM_CLI_PATH, '/');
    if (env)
        snprintf(cache, sizeof cache, "%s", env);
    else
        snprintf(cache, sizeof cache, "%.*s/test-cache", (int)(slash - ZM_CLI_PATH), ZM_CLI_PATH);
    zm_model_cache mc;
    zm_error cerr = {0};
    cr_assert_eq(zm_model_cache_init(&mc, cache, &cerr), ZM_OK, "%s", cerr.msg);
    zm_forecast *narrow = global_waves(), *wide = global_waves(), *none = global_waves();
    add_field(narrow, ZM_ROLE_CURRENT_U, 30, 21, 1, -40, 21, 1, T0, 41, 6 * H, 0.5);
    add_field(narrow, ZM_ROLE_CURRENT_V, 30, 21, 1, -40, 21, 1, T0, 41, 6 * H, 0);
    add_field(wide, ZM_ROLE_CURRENT_U, 30, 21, 1, -40, 41, 1, T0, 41, 6 * H, 0.5);
    add_field(wide, ZM_ROLE_CURRENT_V, 30, 21, 1, -40, 41, 1, T0, 41, 6 * H, 0);
    const zm_leg_request q = {
        .lat1_deg = 40, .lon1_deg = -25, .lat2_deg = 40, .lon2_deg = -15, .t_depart_s = T0};
    double hours[3];
    zm_forecast *fcs[3] = {narrow, wide, none};
    for (int k = 0; k < 3; k++) {
        zm_leg_config cfg = test_leg_config(ship, fcs[k]);
        cfg.models = &mc;
        cfg.partial_forecast = 1;
        zm_leg_evaluator *ev = test_leg_evaluator(&cfg);
        zm_leg_result res;
        zm_error err = {0};
        cr_assert_eq(zm_leg_evaluate(ev, &q, &res, &err), ZM_OK, "%s", err.msg);
        cr_assert_eq(res.block, ZM_BLOCK_NONE, "forecast %d: %s", k, zm_block_name(res.block));
        hours[k] = (res.leg.t_end_s - res.leg.t_start_s) / H;
        zm_leg_evaluator_destroy(ev);
        if (k == 0) {
            cfg.partial_forecast = 0;
            ev = test_leg_evaluator(&cfg);
            cr_assert_eq(zm_leg_evaluate(ev, &q, &res, &err), ZM_OK, "%s", err.msg);
            cr_assert_eq(res.block, ZM_BLOCK_OUTSIDE, "without the option: %s",
                         zm_block_name(res.block));
            zm_leg_evaluator_destroy(ev);
        }
    }
    cr_log_info("leg hours: current to the edge %.4f, all the way %.4f, none %.4f", hours[0],
                hours[1], hours[2]);
    cr_assert(hours[1] < hours[0] && hours[0] < hours[2], "%.4f < %.4f < %.4f", hours[1], hours[0],
              hours[2]);
    /* waves missing still block */
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    add_field(fc, ZM_ROLE_HS, 30, 21, 1, -40, 21, 1, T0, 41, 6 * H, 2);
    add_field(fc, ZM_ROLE_T1, 30, 21, 1, -40, 21, 1, T0, 41, 6 * H, 7);
    add_field(fc, ZM_ROLE_WAVE_FROM, 30, 21, 1, -40, 21, 1, T0, 41, 6 * H, 1);
    zm_leg_config cfg = test_leg_config(ship, fc);
    cfg.models = &mc;
    cfg.partial_forecast = 1;
    zm_leg_evaluator *ev = test_leg_evaluator(&cfg);
    zm_leg_result res;
    cr_assert_eq(zm_leg_evaluate(ev, &q, &res, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(res.block, ZM_BLOCK_OUTSIDE, "waves beyond their field: %s",
                 zm_block_name(res.block));
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_forecast_destroy(narrow);
    zm_forecast_destroy(wide);
    zm_forecast_destroy(none);
    zm_ship_destroy(ship);
}
