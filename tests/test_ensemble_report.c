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

/* The PNG at path, of the layout's size (draw.h: the fixed page, no
 * cropping). */
static void read_sized(const char *path, const zm_dist_layout *L, zt_png *png)
{
    char why[256];
    cr_assert_eq(zt_png_read(path, png, why, sizeof why), 0, "%s", why);
    cr_assert_eq(png->width, L->width_px);
    cr_assert_eq(png->height, L->height_px);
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
    read_sized(path, &L, &png);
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
    zm_series_plot p = {
        .n = 4, .t_s = t, .y = y, .marked = 1, .rgb = 0x1f77b4, .y_label = "passage [h]"};
    zm_dist_layout L;
    double y0, y1;
    zm_error err = {0};
    cr_assert_eq(zm_series_plot_layout(&p, &L, &y0, &y1, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_draw_series(&p, path, &err), ZM_OK, "%s", err.msg);
    zt_png png;
    read_sized(path, &L, &png);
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

/* The summary's row of the JSON's "route" (a departure window's
 * recommended route): its duration, fuel and distance as the JSON has
 * them. */
static void route_row_matches(const char *page, const char *json)
{
    const char *rt = strstr(json, "\"route\": {");
    cr_assert(rt, "%s", json);
    char name[96], want[64], got[64];
    sscanf(strstr(rt, "\"name\": \"") + 9, "%95[^\"]", name);
    const char *keys[] = {"duration_h", "fuel_t", "distance_nm"};
    for (int i = 0; i < 3; i++) {
        json_text_after(rt, keys[i], want, sizeof want);
        cell_text(page, name, keys[i], got, sizeof got);
        cr_assert_str_eq(got, want, "%s", keys[i]);
    }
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

/* The end of a report test: the JSON embedded, the browser check, the
 * page, the run and the test's directory freed. */
static void page_done(const char *dir, const char *rep, char *page, run *r)
{
    cr_assert(strstr(page, "id=\"zermelo-json\""));
    browser_check(dir, rep);
    free(page);
    free(r);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* route --ensemble with the report into dir/REPORT on 5 members (a storm
 * shifted per member, ens_files.h, written to dir/ens.nc) on a 1 deg grid
 * from 40 N 42 W to 40 N 28 W, maps every 24 h, the JSON on stdout, mode
 * the departure options (and any others); the report's path into rep. */
static run *ensemble_run(const char *dir, const char *mode, const char *report, char *rep,
                         size_t len)
{
    char fc[300], args[2048];
    snprintf(fc, sizeof fc, "%s/ens.nc", dir);
    snprintf(rep, len, "%s/%s", dir, report);
    const zt_ens_grid g = {46.0, -46.0, 1.0, 13, 23};
    const int numbers[5] = {0, 1, 2, 3, 4};
    cr_assert_eq(zt_ens_write_netcdf(fc, &g, "number", numbers, 5, 1, T0, 6, 13), 0, "%s",
                 zt_ens_error);
    snprintf(args, sizeof args,
             "route --ship ships/bulker-185.ship --from 40,-42 --to 40,-28 %s --resolution 1 "
             "--no-land --threads 2 --ensemble --forecast %s --quiet --json --report %s "
             "--report-step 24",
             mode, fc, rep);
    run *r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    return r;
}

/* route --ensemble --report on 5 members (a storm shifted per member,
 * ens_files.h) on a 1 deg grid: the page names every candidate of the
 * JSON, its facts equal the JSON's against_control numbers (the same
 * text: the page prints them with the JSON's rounding, html-status
 * conventions), the recommended route's summary row equals the JSON's
 * "routes" entry, and it holds the two distribution plots' captions. */
Test(ensemble_report, ensemble_report_holds_the_json, .timeout = 240)
{
    char dir[256], rep[300];
    temp_dir_make(dir, sizeof dir, "ensrep");
    run *r = ensemble_run(dir, "--depart 2026-01-01T00:00Z", "ens.html", rep, sizeof rep);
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
    page_done(dir, rep, page, r);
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
    route_row_matches(page, w->out);
    cr_assert(strstr(page, "Passage time (departure to arrival") &&
              strstr(page, "Fuel against the departure") && strstr(page, "Legs at a seakeeping"));
    page_done(dir, rep, page, w);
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

/* The series plot with a box per point (a departure's distribution over
 * the members) and a limit line: each box's colour at its P50 (the bar is 4
 * pt = 8 px high at 150 dpi: a 2 px radius and 40 per channel for the
 * antialiasing stay inside it), the tint, not the colour, inside the box
 * away from the bar, the limit red (0xcc0000, the dashed line 1.2 pt =
 * 2.5 px) at the limit's pixel row between points, and the y range
 * holding the worst member (the layout's y_max above it). */
Test(ensemble_report, series_boxes_and_limit)
{
    char dir[256], path[300];
    temp_dir_make(dir, sizeof dir, "ensrep");
    snprintf(path, sizeof path, "%s/boxes.png", dir);
    double t[3] = {T0, T0 + 6 * 3600.0, T0 + 12 * 3600.0};
    double y[3] = {50, 49, 51};
    const zm_dist_row box[3] = {{NULL, 0, 47, 50, 52, 50, 55, 0},
                                {NULL, 0, 46, 48.5, 50, 49, 51, 0},
                                {NULL, 0, 48, 51, 53, 51, 60, 0}};
    zm_series_plot p = {.n = 3,
                        .t_s = t,
                        .y = y,
                        .marked = 1,
                        .rgb = 0x1f77b4,
                        .y_label = "passage [h]",
                        .box = box,
                        .has_limit = 1,
                        .y_limit = 45};
    zm_dist_layout L;
    double y0, y1;
    zm_error err = {0};
    cr_assert_eq(zm_series_plot_layout(&p, &L, &y0, &y1, &err), ZM_OK, "%s", err.msg);
    cr_assert_gt(y1, 60, "the worst member (60 h) outside the range: %g", y1);
    cr_assert_lt(y0, 45, "the limit (45) outside the range: %g", y0);
    cr_assert_eq(zm_draw_series(&p, path, &err), ZM_OK, "%s", err.msg);
    zt_png png;
    read_sized(path, &L, &png);
    for (int i = 0; i < 3; i++) {
        int x = (int)(L.frame_left_px + (t[i] - L.x_min) / (L.x_max - L.x_min) * L.frame_width_px);
        int yp = (int)(L.frame_top_px + (y1 - box[i].p50) / (y1 - y0) * L.frame_height_px);
        /* the bar's colour 6 px beside the box's centre line (off the
         * recommended departure's vertical mark) */
        cr_assert_gt(zt_png_count_near(&png, x + 6, yp, 2, p.rgb, 40), 0,
                     "box %d: %06x not at its P50 (%d, %d): %06x", i, p.rgb, x + 6, yp,
                     zt_png_pixel(&png, x + 6, yp));
        int yq = (int)(L.frame_top_px + (y1 - (box[i].p10 + 0.25 * (box[i].p50 - box[i].p10))) /
                                            (y1 - y0) * L.frame_height_px);
        cr_assert_eq(zt_png_count_near(&png, x + 12, yq, 1, p.rgb, 40), 0,
                     "box %d: the box is the full colour: %06x", i, zt_png_pixel(&png, x + 12, yq));
    }
    /* the limit line between the first two points, in the limit red; a
     * dashed line: some of 40 px along it */
    int xm = (int)(L.frame_left_px +
                   (t[0] + 3 * 3600.0 - L.x_min) / (L.x_max - L.x_min) * L.frame_width_px);
    int yl = (int)(L.frame_top_px + (y1 - 45) / (y1 - y0) * L.frame_height_px);
    cr_assert_gt(zt_png_count_near(&png, xm, yl, 20, 0xcc0000, 50), 0, "no limit line at %d", yl);
    zt_png_free(&png);
    /* a malformed box: P10 above P50 */
    zm_dist_row bad[3] = {box[0], box[1], {NULL, 0, 52, 50, 53, 51, 60, 0}};
    p.box = bad;
    cr_assert_eq(zm_draw_series(&p, path, &err), ZM_EINVAL);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* The number of the JSON at a dotted path's last key after the n-th
 * "departure": "..." of the departures (the table's row n). */
static void departure_value(const char *json, int n, const char *key, char *out, size_t len)
{
    const char *p = strstr(json, "\"planned\": [");
    cr_assert(p);
    for (int i = 0; i <= n; i++) {
        p = strstr(p + 1, "\"departure\": \"");
        cr_assert(p, "no departure %d", n);
    }
    json_text_after(p, key, out, len);
}

/* route --ensemble --depart-window --report (5 members of the shifted
 * storm, ens_files.h, 1 deg; two departures 6 h apart): the table's cells
 * of each departure equal the JSON's departures.planned[i] (the same text:
 * the page prints the JSON's rounding), the recommended row is marked, the
 * summary's route equals the JSON's "route", the facts equal the
 * recommended departure's row, the three pictures against the departure are
 * there; the page passes the browser check. */
Test(ensemble_report, enswin_report_holds_the_json, .timeout = 300)
{
    char dir[256], rep[300];
    temp_dir_make(dir, sizeof dir, "ensrep");
    run *r = ensemble_run(dir,
                          "--risk p90 --depart-window 2026-01-01T00:00Z/2026-01-01T06:00Z "
                          "--depart-step 6h",
                          "enswin.html", rep, sizeof rep);
    char *page = read_text(rep);
    cr_assert(page, "no report at %s", rep);
    const char *keys[] = {"duration_h.p10", "duration_h.p50", "duration_h.p90", "measure_h",
                          "p50_arrival",    "fuel_t.p50",     "p_exceedance"};
    for (int i = 0; i < 2; i++)
        for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
            char want[64], got[64], key[128], last[32];
            const char *dot = strrchr(keys[k], '.');
            snprintf(last, sizeof last, "%s", strchr(keys[k], '.') && dot ? dot + 1 : keys[k]);
            if (strncmp(keys[k], "duration_h.", 11) == 0 || strncmp(keys[k], "fuel_t.", 7) == 0) {
                /* the distribution's object first, then its member */
                const char *p = strstr(r->out, "\"planned\": [");
                for (int n = 0; n <= i; n++)
                    p = strstr(p + 1, "\"departure\": \"");
                char obj[32];
                snprintf(obj, sizeof obj, "%.*s", (int)(dot - keys[k]), keys[k]);
                char pat[48];
                snprintf(pat, sizeof pat, "\"%s\"", obj);
                json_text_after(strstr(p, pat), last, want, sizeof want);
            } else {
                departure_value(r->out, i, last, want, sizeof want);
            }
            if (want[0] == '"') /* a string: the cell has it unquoted */
                memmove(want, want + 1, strlen(want));
            if (want[0] && want[strlen(want) - 1] == '"')
                want[strlen(want) - 1] = '\0';
            snprintf(key, sizeof key, "departures.planned.%d.ensemble.%s", i, keys[k]);
            cell_text(page, NULL, key, got, sizeof got);
            cr_assert_str_eq(got, want, "%s", key);
        }
    cr_assert(strstr(page, "<tr class=\"zm-highlight\">"), "no recommended row");
    /* the summary's route: the JSON's "route" */
    route_row_matches(page, r->out);
    cr_assert(strstr(page, "Duration of each departure") &&
              strstr(page, "Fuel of each departure") &&
              strstr(page, "Share of the members with a seakeeping exceedance"));
    page_done(dir, rep, page, r);
}

/* The --ensemble option checks come before anything is read: with a
 * forecast file that does not exist, each bad combination is refused as a
 * usage error (exit 2, cli.h's EXIT_USAGE) or a bad report path (exit 3)
 * without naming the file; --report with --ensemble --depart-window is no
 * longer refused (the forecast is then what fails: exit 3 naming it). */
Test(ensemble_report, ensemble_options_before_any_reading)
{
    char dir[256], args[1400];
    temp_dir_make(dir, sizeof dir, "ensrep");
    const char *win = "--depart-window 2026-01-10T00:00Z/2026-01-10T12:00Z";
    struct {
        const char *opts;
        int code;
    } bad[] = {
        {"--depart 2026-01-10T00:00Z --risk p90", 2},
        {"--depart 2026-01-10T00:00Z --ensemble --risk p150", 2},
        {"--depart 2026-01-10T00:00Z --ensemble --max-exceedance-probability 1.5", 2},
        {"--depart 2026-01-10T00:00Z --ensemble --method isochrone", 2},
        {"--depart 2026-01-10T00:00Z --ensemble --objective fuel --eta 2026-01-12T00:00Z --refine", 2},
        {"--depart 2026-01-10T00:00Z --ensemble --max-late-probability 0.2", 2},
        {"--ensemble --risk cvar:2 DEPART-WINDOW --report DIR/r.html", 2},
        {"--ensemble DEPART-WINDOW --report DIR/missing/r.html", 3},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char opts[600] = "";
        const char *s = bad[i].opts;
        while (*s) { /* DEPART-WINDOW and DIR substituted */
            if (strncmp(s, "DEPART-WINDOW", 13) == 0) {
                strncat(opts, win, sizeof opts - strlen(opts) - 1);
                s += 13;
            } else if (strncmp(s, "DIR", 3) == 0) {
                strncat(opts, dir, sizeof opts - strlen(opts) - 1);
                s += 3;
            } else {
                strncat(opts, s, 1);
                s++;
            }
        }
        snprintf(args, sizeof args,
                 "route --ship ships/bulker-185.ship --forecast %s/none.nc --from 42,-28 --to "
                 "42,-22 --quiet %s",
                 dir, opts);
        run *r = zm(args);
        cr_assert_eq(r->code, bad[i].code, "%s: %d: %s", opts, r->code, r->err);
        cr_assert_null(strstr(r->err, "none.nc"), "%s: the forecast was opened first: %s", opts,
                       r->err);
        free(r);
    }
    snprintf(args, sizeof args,
             "route --ship ships/bulker-185.ship --forecast %s/none.nc --from 42,-28 --to 42,-22 "
             "--quiet --ensemble %s --report %s/r.html",
             dir, win, dir);
    run *r = zm(args);
    cr_assert_eq(r->code, 3, "%d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "none.nc"), "not the forecast's error: %s", r->err);
    cr_assert_null(strstr(r->err, "not drawn"), "%s", r->err);
    free(r);
    cr_assert_eq(temp_dir_remove(dir), 0);
}
