/* zermelo route's places and outputs (issue 14, section 4): a point in a
 * lake or far from navigable water, in water not joined to the departure's
 * sea, outside the forecast or arriving after it; --out paths checked
 * before the search and written all or nothing; a killed synth leaves no
 * temporary; RTZ loxodromes and the GeoJSON ship name. On small synthetic
 * calm forecasts in a directory of this test's own; needs GSHHG (installed
 * by scripts/install-deps), else skips.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static char dir[64];

static int have_gshhg(void)
{
    struct stat st;
    return stat(ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_l.nc", &st) == 0 ||
           stat(ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_i.nc", &st) == 0;
}

static void synth(const char *name, const char *region)
{
    char a[256];
    snprintf(a, sizeof a, "synth --scenario calm --region %s --res 0.5 --hours 96 --out %s/%s",
             region, dir, name);
    zm_ok(a);
}

static void setup(void)
{
    temp_dir_make(dir, sizeof dir, "cliplaces");
}

static void teardown(void)
{
    cr_assert_eq(temp_dir_remove(dir), 0);
}

static run *route(const char *fc, const char *more)
{
    char a[1024];
    snprintf(a, sizeof a,
             "route --ship ships/bulker-185.ship --forecast %s/%s %s --quiet %s", dir, fc,
             strstr(more, "--depart") ? "" : "--depart 2026-01-10T06:00Z", more);
    return zm(a);
}

Test(cli_places, lake_far_water_and_other_seas, .init = setup, .fini = teardown, .timeout = 240)
{
    if (!have_gshhg()) {
        cr_skip_test("GSHHG not installed (scripts/install-deps)");
        return;
    }
    synth("irish.nc", "50,58,-12,0");
    /* Lough Neagh: 29.7 nm from the Irish Sea, beyond the 5 nm default */
    run *r = route("irish.nc", "--from 53.5,-5.0 --to 54.6,-6.45");
    cr_assert_eq(r->code, 4, "%d %s", r->code, r->err);
    cr_assert(strstr(r->err, "destination 54.6000,-6.4500 is in a lake") &&
                  strstr(r->err, "29.7 nm away") && strstr(r->err, "snap limit of 5.0 nm") &&
                  strstr(r->err, "--snap-limit"),
              "%s", r->err);
    free(r);
    /* allowed explicitly: moved, with a warning */
    r = route("irish.nc", "--from 53.5,-5.0 --to 54.6,-6.45 --snap-limit 40");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->err, "warning: destination 54.6000,-6.4500 is in a lake; moved 29.7 nm"),
              "%s", r->err);
    free(r);
    /* a --via waypoint on land (the Isle of Man's interior) is named */
    r = route("irish.nc", "--from 53.5,-5.0 --via 54.23,-4.55 --to 54.0,-3.6 --snap-limit 1");
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "waypoint 1 54.2300,-4.5500 is on land"), "%s", r->err);
    free(r);
    /* the Caspian: a lake, with no sea within the search; in nautical miles */
    synth("caspian.nc", "36,48,44,58");
    r = route("caspian.nc", "--from 42,51 --to 40,52");
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "departure 42.0000,51.0000 is in a lake, with no navigable water "
                             "(at least 2.0 nm from the coast) within 108 nm"),
              "%s", r->err);
    free(r);
    /* the Black Sea from the Aegean: the Bosphorus is narrower than 2 nm */
    synth("black.nc", "34,47,20,44");
    r = route("black.nc", "--from 38,25 --to 43,34");
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "destination 43.0000,34.0000 lies in water not connected to the "
                             "departure's sea"),
              "%s", r->err);
    free(r);
}

Test(cli_places, outside_the_forecast_before_the_search, .init = setup, .fini = teardown,
     .timeout = 240)
{
    synth("calm.nc", "38,46,-32,-18");
    /* a destination beyond the grid: named, with what the forecast covers */
    run *r = route("calm.nc", "--from 42,-28 --to 49,-22 --no-land");
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "destination 49.0000,-22.0000 lies outside the forecast, which "
                             "around the route covers lat 39.00..46.00") &&
                  strstr(r->err, "from 2026-01-10T00:00:00Z to 2026-01-14T00:00:00Z"),
              "%s", r->err);
    cr_assert(!strstr(r->err, "blocked"), "%s", r->err);
    free(r);
    /* a deadline after the forecast's end */
    r = route("calm.nc",
              "--from 42,-28 --to 42,-22 --no-land --objective fuel --eta 2026-01-15T00:00Z");
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "--eta 2026-01-15T00:00:00Z lies after the forecast's end (it runs "
                             "from 2026-01-10T00:00:00Z to 2026-01-14T00:00:00Z)"),
              "%s", r->err);
    free(r);
    /* leaving 4 h before the end: even at the greatest speed 266 nm take longer */
    r = route("calm.nc", "--from 42,-28 --to 42,-22 --no-land --depart 2026-01-13T20:00Z");
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "no route can arrive within the forecast: the shortest way through "
                             "the waypoints, 26"),
              "%s", r->err);
    free(r);
}

Test(cli_places, outputs_checked_first_and_written_all_or_nothing, .init = setup,
     .fini = teardown, .timeout = 240)
{
    synth("calm.nc", "38,46,-32,-18");
    char more[512];
    mkdir(strcat(strcpy(more, dir), "/out"), 0755);
    snprintf(more, sizeof more,
             "--from 42,-28 --to 42,-22 --no-land --out %s/out/a.gpx --out %s/nodir/x.rtz", dir,
             dir);
    run *r = route("calm.nc", more);
    cr_assert_eq(r->code, 3, "%d %s", r->code, r->err);
    cr_assert(strstr(r->err, "nodir/x.rtz: directory") && strstr(r->err, "No such file"), "%s",
              r->err);
    /* refused before the search: no route printed, nothing written */
    cr_assert(!strstr(r->out, "minimum time"), "%s", r->out);
    snprintf(more, sizeof more, "%s/out", dir);
    cr_assert_eq(count_entries(more), 0);
    free(r);
    /* the set written: every file, each ship-named */
    snprintf(more, sizeof more,
             "--from 42,-28 --to 42,-22 --no-land --out %s/out/a.gpx --out %s/out/a.geojson "
             "--out %s/out/a.rtz",
             dir, dir, dir);
    r = route("calm.nc", more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    snprintf(more, sizeof more, "%s/out", dir);
    cr_assert_eq(count_entries(more), 3);
    snprintf(more, sizeof more, "%s/out/a.geojson", dir);
    FILE *f = fopen(more, "r");
    cr_assert(f);
    char buf[4096];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    cr_assert(strstr(buf, "\"ship\": \"Bulker 185\""), "%.600s", buf);
}

Test(cli_places, killed_synth_leaves_no_temporary, .init = setup, .fini = teardown,
     .timeout = 120)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && { '%s' synth --scenario calm --region 0,60,-80,0 --res 0.05 --hours 96 "
             "--out %s/big.nc >/dev/null 2>&1 & echo $! > %s/pid; }",
             ZM_SOURCE_DIR, ZM_CLI_PATH, dir, dir);
    cr_assert_eq(system(cmd), 0);
    char pidf[128];
    snprintf(pidf, sizeof pidf, "%s/pid", dir);
    FILE *f = fopen(pidf, "r");
    cr_assert(f);
    long pid = 0;
    cr_assert_eq(fscanf(f, "%ld", &pid), 1);
    fclose(f);
    remove(pidf);
    /* wait until the temporary exists, then kill */
    int seen = 0;
    for (int k = 0; k < 200 && !seen; k++) {
        seen = count_entries(dir) > 0;
        struct timespec ts = {0, 25000000};
        nanosleep(&ts, NULL);
    }
    cr_assert(seen, "synth wrote no temporary within 5 s");
    cr_assert_eq(kill((pid_t)pid, SIGTERM), 0);
    for (int k = 0; k < 200 && kill((pid_t)pid, 0) == 0; k++) {
        struct timespec ts = {0, 25000000};
        nanosleep(&ts, NULL);
    }
    cr_assert_eq(count_entries(dir), 0, "a temporary is left in %s", dir);
}

Test(cli_places, rtz_rhumb_legs_are_loxodromes)
{
    zm_leg legs[2];
    memset(legs, 0, sizeof legs);
    for (int k = 0; k < 2; k++) {
        legs[k].t_start_s = 1.7e9 + k * 3600;
        legs[k].t_end_s = legs[k].t_start_s + 3600;
        legs[k].lat_start_deg = 40;
        legs[k].lon_start_deg = -30 + 0.2 * k;
        legs[k].lat_end_deg = 40;
        legs[k].lon_end_deg = -30 + 0.2 * (k + 1);
        legs[k].distance_m = 17000;
        legs[k].heading_rad = legs[k].cog_rad = M_PI / 2;
        legs[k].stw_mps = legs[k].sog_mps = 4.7;
    }
    zm_voyage v;
    memset(&v, 0, sizeof v);
    v.legs = legs;
    v.nlegs = 2;
    zm_voyage_totals(&v, 3.114);
    for (int rh = 0; rh < 2; rh++) {
        v.rhumb = rh;
        char *text = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&text, &len);
        zm_error err = {0};
        cr_assert_eq(zm_route_write_rtz(f, &v, &err), ZM_OK, "%s", err.msg);
        fclose(f);
        cr_assert(strstr(text, rh ? "geometryType=\"Loxodrome\"" : "geometryType=\"Orthodrome\""),
                  "%s", text);
        cr_assert(!strstr(text, rh ? "Orthodrome" : "Loxodrome"), "%s", text);
        free(text);
    }
}

/* Plan, sail, audit: the route's own CSV, RTZ, GPX and GeoJSON audited as
 * tracks give the planned distance and duration, and all but GPX its fuel. */
Test(cli_places, route_files_audit_as_tracks, .init = setup, .fini = teardown, .timeout = 240)
{
    synth("calm.nc", "38,46,-32,-18");
    char more[512];
    snprintf(more, sizeof more,
             "--from 42,-28 --to 42,-22 --no-land --out %s/r.csv --out %s/r.rtz --out %s/r.gpx "
             "--out %s/r.geojson",
             dir, dir, dir, dir);
    run *r = route("calm.nc", more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    double nm, h, t;
    const char *p = strstr(r->out, "minimum time");
    cr_assert(p && sscanf(p, "minimum time %lf nm %lf h", &nm, &h) == 2, "%s", r->out);
    p = strstr(p, "fuel");
    cr_assert(p && sscanf(p, "fuel %lf t", &t) == 1, "%s", r->out);
    free(r);
    const char *ext[] = {"csv", "rtz", "gpx", "geojson"};
    for (int k = 0; k < 4; k++) {
        char a[512];
        snprintf(a, sizeof a,
                 "audit --ship ships/bulker-185.ship --forecast %s/calm.nc --track %s/r.%s", dir,
                 dir, ext[k]);
        r = zm(a);
        cr_assert_eq(r->code, 0, "%s: %s", ext[k], r->err);
        double anm, ah, pred, rep;
        p = strstr(r->out, "legs ");
        cr_assert(p && (p = strstr(p, "), ")) && sscanf(p, "), %lf nm in %lf h", &anm, &ah) == 2,
                  "%s: %s", ext[k], r->out);
        cr_assert(fabs(anm - nm) < 0.15 && fabs(ah - h) < 0.015, "%s: %.1f nm %.2f h, planned %.1f %.2f",
                  ext[k], anm, ah, nm, h);
        p = strstr(r->out, "fuel predicted ");
        cr_assert(p && sscanf(p, "fuel predicted %lf t", &pred) == 1, "%s", r->out);
        cr_assert(fabs(pred - t) < 0.02, "%s: predicted %.3f t, planned %.2f t", ext[k], pred, t);
        if (k != 2) { /* GPX carries no fuel */
            p = strstr(p, "reported ");
            cr_assert(p && sscanf(p, "reported %lf t", &rep) == 1, "%s", r->out);
            cr_assert(fabs(rep - t) < 0.02, "%s: reported %.3f t, planned %.2f t", ext[k], rep, t);
        }
        free(r);
    }
}

/* Minimum fuel that waits at the start: on a small storm forecast the seas
 * at 42 N 55 W stay above --max-hs 5.5 m until about 21:00, so the route
 * waits 9 h. The summary keeps the requested departure, counts the wait in
 * the duration and says so; every route file read as a track (audit) gives
 * the same departure, distance and duration, the wait a stationary leg and
 * not sailing, and the fuel of the sailing (the route's less the wait's
 * idle fuel, CSV column wait_fuel_kg). Also: audit --out into a missing
 * directory fails before the audit. */
Test(cli_places, wait_at_departure_kept_in_summary_and_files, .init = setup, .fini = teardown,
     .timeout = 300)
{
    char a[1024];
    snprintf(a, sizeof a,
             "synth --scenario north-atlantic-storm --region 34,50,-66,-40 --res 0.5 --hours 120 "
             "--out %s/storm.nc",
             dir);
    zm_ok(a);
    char more[600];
    snprintf(more, sizeof more,
             "--depart 2026-01-13T12:00Z --from 42,-55 --to 41,-50 --max-hs 5.5 --resolution 0.5 "
             "--no-land --objective fuel --eta 2026-01-14T23:00Z --out %s/w.csv --out %s/w.rtz "
             "--out %s/w.gpx --out %s/w.geojson",
             dir, dir, dir, dir);
    run *r = route("storm.nc", more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    const char *p = strstr(r->out, "minimum fuel");
    double nm, h, fuel, wait;
    char dep[32], arr[32];
    cr_assert(p && sscanf(p, "minimum fuel %lf nm %lf h %31s -> %31s fuel %lf t", &nm, &h, dep,
                          arr, &fuel) == 5,
              "%s", r->out);
    cr_assert_str_eq(dep, "2026-01-13T12:00:00Z", "the requested departure: %s", r->out);
    const char *w = strstr(p, "waits ");
    cr_assert(w && w < strchr(p, '\n') && sscanf(w, "waits %lf h at departure", &wait) == 1,
              "no wait on the summary line: %s", r->out);
    cr_assert(wait >= 3 && wait <= 24, "%s", r->out);
    int dd, hh, mi, ss;
    cr_assert_eq(sscanf(arr, "2026-01-%2dT%2d:%2d:%2dZ", &dd, &hh, &mi, &ss), 4, "%s", arr);
    double arr_h = (dd - 13) * 24.0 + (hh - 12) + mi / 60.0 + ss / 3600.0; /* from the departure */
    cr_assert(fabs(arr_h - h) < 0.01, "duration %.2f h, arrival %.2f h after the departure", h,
              arr_h);
    free(r);
    /* the wait's idle fuel, from the CSV's first row (column 12) */
    char path[256];
    snprintf(path, sizeof path, "%s/w.csv", dir);
    FILE *f = fopen(path, "r");
    cr_assert(f);
    char line[2048];
    cr_assert(fgets(line, sizeof line, f) && strstr(line, "time,wait_h,"));
    cr_assert(fgets(line, sizeof line, f));
    fclose(f);
    cr_assert(strncmp(line, "2026-01-13T12:00:00Z,", 21) == 0, "%s", line);
    double csv_wait_h, wait_fuel_kg;
    char *q = line;
    for (int k = 0; k < 11; k++)
        q = strchr(q, ',') + 1;
    cr_assert_eq(sscanf(line + 21, "%lf", &csv_wait_h), 1);
    cr_assert_eq(sscanf(q, "%lf", &wait_fuel_kg), 1, "%s", line);
    cr_assert(fabs(csv_wait_h - wait) < 0.051, "%s", line);
    cr_assert(wait_fuel_kg > 0, "%s", line);
    const char *ext[] = {"csv", "rtz", "gpx", "geojson"};
    for (int k = 0; k < 4; k++) {
        snprintf(a, sizeof a,
                 "audit --ship ships/bulker-185.ship --forecast %s/storm.nc --track %s/w.%s", dir,
                 dir, ext[k]);
        r = zm(a);
        cr_assert_eq(r->code, 0, "%s: %s", ext[k], r->err);
        char tdep[32];
        p = strstr(r->out, "points, ");
        cr_assert(p && sscanf(p, "points, %31s", tdep) == 1, "%s", r->out);
        cr_assert_str_eq(tdep, "2026-01-13T12:00:00Z", "%s", ext[k]);
        double anm, ah, pred;
        p = strstr(r->out, "legs ");
        cr_assert(p && (p = strstr(p, "), ")) && sscanf(p, "), %lf nm in %lf h", &anm, &ah) == 2,
                  "%s: %s", ext[k], r->out);
        cr_assert(fabs(anm - nm) < 0.15 && fabs(ah - h) < 0.015,
                  "%s: %.1f nm %.2f h, planned %.1f %.2f", ext[k], anm, ah, nm, h);
        cr_assert(strstr(r->out, "stationary (0 m in "), "%s: the wait: %s", ext[k], r->out);
        p = strstr(r->out, "fuel predicted ");
        cr_assert(p && sscanf(p, "fuel predicted %lf t", &pred) == 1, "%s", r->out);
        cr_assert(fabs(pred - (fuel - wait_fuel_kg / 1000)) < 0.02,
                  "%s: predicted %.3f t, planned %.2f t less the wait's %.3f t", ext[k], pred,
                  fuel, wait_fuel_kg / 1000);
        free(r);
    }
    snprintf(a, sizeof a,
             "audit --ship ships/bulker-185.ship --forecast %s/storm.nc --track %s/w.csv --out "
             "%s/nodir/a.csv",
             dir, dir, dir);
    r = zm(a);
    cr_assert_eq(r->code, 3, "%s", r->err);
    cr_assert(strstr(r->err, "nodir") && !strstr(r->out, "legs "), "%s%s", r->out, r->err);
    free(r);
}
