/* The ensemble's and the departure window's voyage reports: the
 * distribution plot puts each candidate's colour at its P50's pixel (the
 * fixed layout of zm_dist_plot_layout), the series plot circles the
 * recommended departure; route --ensemble --report on a small synthetic
 * ensemble and route --depart-window --report on a small window write a
 * page holding the candidates' names and the JSON's numbers; a bad report
 * path fails before any work.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "helpers.h"
#include "support/ens_files.h"
#include "support/png_read.h"
#include "zermelo/draw.h"

#define T0 1767225600.0 /* 2026-01-01T00Z, the ensemble helpers' fields' start */

/* The pixel of value x in row k of a distribution plot (draw.h's layout). */
static void dist_pixel(const zm_dist_layout *L, int nrows, int k, double x, int *px, int *py)
{
    *px = (int)floor(L->frame_left_px + (x - L->x_min) / (L->x_max - L->x_min) * L->frame_width_px);
    *py = (int)floor(L->frame_top_px + (k + 0.5) * L->frame_height_px / nrows);
}

/* Three rows of known values: the PNG has the layout's size, each row's
 * colour lies at its P50 (the bar is 4 pt = 8 px wide at 150 dpi: a 2 px
 * radius and a tolerance of 40 per channel for antialiasing stay inside
 * it), not inside its box away from the bar (the box is a tint: the test
 * finds the bar, not the box), and not at another row's P50 outside its
 * box. */
Test(ensemble_report, distribution_colour_at_p50)
{
    char dir[256], path[300];
    temp_dir_make(dir, sizeof dir, "ensrep");
    snprintf(path, sizeof path, "%s/dist.png", dir);
    const zm_dist_row rows[3] = {
        {"control", 0x1f77b4, 100, 104, 110, 105, 118, 0},
        {"member 1", 0xd62728, 96, 99, 101, 99.5, 103, 1},
        {"great circle", 0x2ca02c, 108, 115, 125, 116, 140, 0},
    };
    zm_dist_plot p = {3, rows, "duration [h]", "test"};
    zm_dist_layout L;
    zm_error err = {0};
    cr_assert_eq(zm_dist_plot_layout(&p, &L, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_draw_distribution(&p, path, &err), ZM_OK, "%s", err.msg);
    zt_png png;
    char why[256];
    cr_assert_eq(zt_png_read(path, &png, why, sizeof why), 0, "%s", why);
    cr_assert_eq(png.width, L.width_px);
    cr_assert_eq(png.height, L.height_px);
    for (int k = 0; k < 3; k++) {
        int x, y;
        dist_pixel(&L, 3, k, rows[k].p50, &x, &y);
        cr_assert_gt(zt_png_count_near(&png, x, y, 2, rows[k].rgb, 40), 0,
                     "row %d: %06x not at its P50 (%d, %d): %06x", k, rows[k].rgb, x, y,
                     zt_png_pixel(&png, x, y));
        /* inside the box away from the bar (a quarter of the way from P10 to
         * P50): the tint (3:1 with white), not the full colour */
        dist_pixel(&L, 3, k, rows[k].p10 + 0.25 * (rows[k].p50 - rows[k].p10), &x, &y);
        cr_assert_eq(zt_png_count_near(&png, x, y, 1, rows[k].rgb, 40), 0,
                     "row %d: the box is the full colour: %06x", k, zt_png_pixel(&png, x, y));
        /* row 1's P50 (99) lies outside the great circle's box (108-125) */
        dist_pixel(&L, 3, 2, rows[1].p50, &x, &y);
        cr_assert_eq(zt_png_count_near(&png, x, y, 2, rows[2].rgb, 40), 0);
    }
    zt_png_free(&png);
    /* a malformed row: P10 above P50 */
    zm_dist_row bad = {"x", 0, 5, 4, 6, 5, 7, 0};
    zm_dist_plot pb = {1, &bad, NULL, NULL};
    cr_assert_eq(zm_draw_distribution(&pb, path, &err), ZM_EINVAL);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* The series plot: the recommended point circled in the limit red
 * (0xcc0000) at its pixel (x in s since 1970 across the frame, y from
 * the layout's range), within 6 px (the circle's radius is 0.225 cm = 13
 * px at 150 dpi: its ring passes within that of the centre's row). */
Test(ensemble_report, series_marks_the_recommended)
{
    char dir[256], path[300];
    temp_dir_make(dir, sizeof dir, "ensrep");
    snprintf(path, sizeof path, "%s/series.png", dir);
    double t[4] = {T0, T0 + 6 * 3600.0, T0 + 12 * 3600.0, T0 + 18 * 3600.0};
    double y[4] = {60, 55, NAN, 58};
    zm_series_plot p = {.n = 4, .t_s = t, .y = y, .marked = 1, .rgb = 0x1f77b4,
                        .y_label = "passage [h]"};
    zm_dist_layout L;
    double y0, y1;
    zm_error err = {0};
    cr_assert_eq(zm_series_plot_layout(&p, &L, &y0, &y1, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_draw_series(&p, path, &err), ZM_OK, "%s", err.msg);
    zt_png png;
    char why[256];
    cr_assert_eq(zt_png_read(path, &png, why, sizeof why), 0, "%s", why);
    cr_assert_eq(png.width, L.width_px);
    cr_assert_eq(png.height, L.height_px);
    int x = (int)(L.frame_left_px + (t[1] - L.x_min) / (L.x_max - L.x_min) * L.frame_width_px);
    int yy = (int)(L.frame_top_px + (y1 - y[1]) / (y1 - y0) * L.frame_height_px);
    cr_assert_gt(zt_png_count_near(&png, x, yy, 16, 0xcc0000, 50), 0, "no red mark near (%d, %d)",
                 x, yy);
    /* and no red mark at the first point */
    int x0 = (int)(L.frame_left_px + (t[0] - L.x_min) / (L.x_max - L.x_min) * L.frame_width_px);
    int y0p = (int)(L.frame_top_px + (y1 - y[0]) / (y1 - y0) * L.frame_height_px);
    cr_assert_eq(zt_png_count_near(&png, x0, y0p, 6, 0xcc0000, 50), 0);
    zt_png_free(&png);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* The text of the JSON number after "key": from p (the object it is in). */
static void json_text_after(const char *p, const char *key, char *out, size_t len)
{
    char k[96];
    snprintf(k, sizeof k, "\"%s\": ", key);
    const char *q = strstr(p, k);
    cr_assert(q, "no %s", key);
    q += strlen(k);
    size_t n = strcspn(q, ",\n}");
    snprintf(out, len, "%.*s", (int)n, q);
}

/* The page's cell text for data-json-key KEY (and data-route ROUTE). */
static void cell_text(const char *page, const char *route, const char *key, char *out, size_t len)
{
    char pat[256];
    if (route)
        snprintf(pat, sizeof pat, "data-route=\"%s\" data-json-key=\"%s\">", route, key);
    else
        snprintf(pat, sizeof pat, "data-json-key=\"%s\">", key);
    const char *p = strstr(page, pat);
    cr_assert(p, "no cell %s", pat);
    p += strlen(pat);
    size_t n = strcspn(p, "<");
    snprintf(out, len, "%.*s", (int)n, p);
}

/* The page in headless Chromium (tests/browser/check-report.mjs): every
 * data-json-key cell equal to the embedded JSON, no console error, the time
 * control. Where Chromium or Node is absent, said and passed over (the
 * page's own checks above still run). */
static void browser_check(const char *dir, const char *report)
{
    if (access("/usr/bin/chromium", X_OK) != 0 || access("/usr/bin/node", X_OK) != 0) {
        cr_log_info("ensemble_report: /usr/bin/chromium or /usr/bin/node is absent "
                    "(scripts/install-deps installs them): the browser check is skipped");
        return;
    }
    char cmd[1400], errpath[320];
    snprintf(errpath, sizeof errpath, "%s/browser.err", dir);
    snprintf(cmd, sizeof cmd,
             "/usr/bin/node '%s/tests/browser/check-report.mjs' '%s' '%s/shot.png' --timeout 90 "
             ">'%s/browser.out' 2>'%s'",
             ZM_SOURCE_DIR, report, dir, dir, errpath);
    int st = system(cmd);
    char *why = read_text(errpath);
    cr_assert(WIFEXITED(st) && WEXITSTATUS(st) == 0, "check-report.mjs: %d: %s", st,
              why ? why : "");
    free(why);
}

/* route --ensemble --report on 5 members (a storm shifted per member,
 * ens_files.h) on a 1 deg grid: the page names every candidate of the
 * JSON, its facts equal the JSON's against_control numbers (the same
 * text: the page prints them with the JSON's rounding, html-status
 * conventions), the recommended route's summary row equals the JSON's
 * "routes" entry, and it holds the two distribution plots' captions. */
Test(ensemble_report, ensemble_report_holds_the_json, .timeout = 240)
{
    char dir[256], fc[300], rep[300], args[2048];
    temp_dir_make(dir, sizeof dir, "ensrep");
    snprintf(fc, sizeof fc, "%s/ens.nc", dir);
    snprintf(rep, sizeof rep, "%s/ens.html", dir);
    const zt_ens_grid g = {46.0, -46.0, 1.0, 13, 23};
    const int numbers[5] = {0, 1, 2, 3, 4};
    cr_assert_eq(zt_ens_write_netcdf(fc, &g, "number", numbers, 5, 1, T0, 6, 13), 0, "%s",
                 zt_ens_error);
    snprintf(args, sizeof args,
             "route --ship ships/bulker-185.ship --from 40,-42 --to 40,-28 "
             "--depart 2026-01-01T00:00Z --resolution 1 --no-land --threads 2 --ensemble "
             "--forecast %s --quiet --json --report %s --report-step 24",
             fc, rep);
    run *r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    char *page = read_text(rep);
    cr_assert(page, "no report at %s", rep);
    /* every candidate's name */
    const char *c = strstr(r->out, "\"candidates\"");
    cr_assert(c);
    int ncand = 0;
    for (const char *p = strstr(c, "\"name\": \""); p && p < strstr(c, "\"chosen\"");
         p = strstr(p + 1, "\"name\": \"")) {
        char name[96];
        sscanf(p + 9, "%95[^\"]", name);
        char pat[128];
        snprintf(pat, sizeof pat, "data-route=\"%s\"", name);
        cr_assert(strstr(page, pat), "candidate %s not in the page", name);
        ncand++;
    }
    cr_assert_geq(ncand, 2, "%s", r->out);
    /* the facts against the control */
    const char *ac = strstr(r->out, "\"against_control\"");
    cr_assert(ac, "%s", r->out);
    const char *keys[] = {"mean", "p_exceedance"};
    for (int i = 0; i < 2; i++) {
        char want[64], got[64], key[96];
        json_text_after(ac, keys[i], want, sizeof want);
        snprintf(key, sizeof key, "ensemble.chosen.against_control.%s", keys[i]);
        cell_text(page, NULL, key, got, sizeof got);
        cr_assert_str_eq(got, want, "%s", key);
    }
    /* the recommended route (the first of "routes") in the summary */
    const char *routes = strstr(r->out, "\"routes\"");
    cr_assert(routes, "%s", r->out);
    char name[96], want[64], got[64];
    sscanf(strstr(routes, "\"name\": \"") + 9, "%95[^\"]", name);
    const char *ch = strstr(r->out, "\"chosen\"");
    cr_assert(strstr(ch, name) == strstr(ch, "\"name\": \"") + 9, "routes[0] is not the chosen");
    json_text_after(routes, "duration_h", want, sizeof want);
    cell_text(page, name, "duration_h", got, sizeof got);
    cr_assert_str_eq(got, want);
    cr_assert(strstr(page, "Duration of each candidate route") &&
              strstr(page, "Fuel of each candidate route"));
    cr_assert(strstr(page, "id=\"zermelo-json\""));
    browser_check(dir, rep);
    free(page);
    free(r);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* route --depart-window --report (two departures 12 h apart on the
 * synthetic storm, 2 deg): the recommended route's summary equals the
 * JSON's "route", the three plots against the departure are there. */
Test(ensemble_report, window_report_holds_the_json, .timeout = 240)
{
    char dir[256], fc[300], rep[300], args[1400];
    temp_dir_make(dir, sizeof dir, "ensrep");
    snprintf(fc, sizeof fc, "%s/storm.nc", dir);
    snprintf(rep, sizeof rep, "%s/window.html", dir);
    snprintf(args, sizeof args,
             "synth --scenario north-atlantic-storm --out %s --res 1 --step-hours 6 "
             "--region 40,56,-40,-10 --hours 96",
             fc);
    zm_ok(args);
    snprintf(args, sizeof args,
             "route --forecast %s --ship ships/bulker-185.ship --from 50,-15 --to 46,-33 "
             "--resolution 2 --no-land --quiet --json --depart-window "
             "2026-01-10T00:00Z/2026-01-10T12:00Z --depart-step 12h --report %s --report-step 24",
             fc, rep);
    run *w = zm(args);
    cr_assert_eq(w->code, 0, "%s", w->err);
    char *page = read_text(rep);
    cr_assert(page, "no report at %s", rep);
    const char *rt = strstr(w->out, "\"route\"");
    cr_assert(rt, "%s", w->out);
    char name[96], want[64], got[64];
    sscanf(strstr(rt, "\"name\": \"") + 9, "%95[^\"]", name);
    const char *keys[] = {"duration_h", "fuel_t", "distance_nm"};
    for (int i = 0; i < 3; i++) {
        json_text_after(rt, keys[i], want, sizeof want);
        cell_text(page, name, keys[i], got, sizeof got);
        cr_assert_str_eq(got, want, "%s", keys[i]);
    }
    cr_assert(strstr(page, "Passage time (departure to arrival") &&
              strstr(page, "Fuel against the departure") && strstr(page, "Legs at a seakeeping"));
    browser_check(dir, rep);
    free(page);
    free(w);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* A report into a missing directory: refused before the forecast is
 * opened (exit 3 as a bad --out, cmd_route.c), for both modes, no file. */
Test(ensemble_report, bad_report_path_before_any_work)
{
    char dir[256], args[1024], path[300];
    temp_dir_make(dir, sizeof dir, "ensrep");
    snprintf(path, sizeof path, "%s/missing/r.html", dir);
    const char *modes[2] = {"--ensemble", "--depart-window 2026-01-10T00:00Z/2026-01-11T00:00Z"};
    for (int i = 0; i < 2; i++) {
        snprintf(args, sizeof args,
                 "route --ship ships/bulker-185.ship --forecast %s/none.nc --from 42,-28 --to "
                 "42,-22 %s %s --quiet --report %s",
                 dir, i ? "" : "--depart 2026-01-10T06:00Z", modes[i], path);
        run *r = zm(args);
        cr_assert_eq(r->code, 3, "%s: %d: %s", modes[i], r->code, r->err);
        cr_assert(strstr(r->err, "--report") && strstr(r->err, "missing"), "%s", r->err);
        cr_assert_null(strstr(r->err, "none.nc"), "the forecast was opened first: %s", r->err);
        struct stat st;
        cr_assert_neq(stat(path, &st), 0);
        free(r);
    }
    cr_assert_eq(temp_dir_remove(dir), 0);
}
