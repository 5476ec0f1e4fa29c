/* The pictures and the voyage report at the command line: route --report
 * on a small synthetic calm voyage (2 deg grid, a few frames) writes an
 * HTML file holding the --json numbers; a report into a missing directory
 * fails before the search, with the exit code of a bad --out, and leaves
 * no file; zermelo plot redraws a route CSV as a map PNG; audit --report
 * shows the sailed track and the audit's figures; seakeeping
 * --polar --image draws the safety diagram (PNG and PDF).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include "support/cli_fixtures.h"
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "support/png_read.h"
#include "zermelo/draw.h"

static char dir[64];

static void setup(void)
{
    zt_calm_forecast(dir, sizeof dir, "clireport", 48);
}

static void teardown(void)
{
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* A 6 deg voyage along 42 N, about 18 h at the service setting: two map
 * frames 12 h apart. */
static run *route(const char *more)
{
    return zt_calm_route(dir, "2", more);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    cr_assert(b);
    cr_assert_eq(fread(b, 1, (size_t)n, f), (size_t)n);
    b[n] = '\0';
    fclose(f);
    return b;
}

/* The text of the JSON number after "key": in the route's object. */
static void json_text(const char *json, const char *key, char *out, size_t len)
{
    char k[64];
    snprintf(k, sizeof k, "\"%s\": ", key);
    const char *p = strstr(json, k);
    cr_assert(p, "no %s in\n%s", key, json);
    p += strlen(k);
    size_t n = strcspn(p, ",\n");
    snprintf(out, len, "%.*s", (int)n, p);
}

Test(cli_report, route_report_holds_the_json_numbers, .init = setup, .fini = teardown,
     .timeout = 240)
{
    char more[256], path[128];
    snprintf(path, sizeof path, "%s/voyage.html", dir);
    snprintf(more, sizeof more, "--json --report %s --out %s/voyage.csv", path, dir);
    run *r = route(more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    char *html = slurp(path);
    cr_assert(html, "no report at %s", path);
    /* a whole HTML document (zm_report_write, report.h) */
    cr_assert(strncmp(html, "<!DOCTYPE html>", 15) == 0, "%.80s", html);
    cr_assert(strstr(html, "</html>"), "the report is cut short");
    /* the route's summary cells hold the --json text of its numbers (the
     * page's data-json-key convention, src/report/report_html.c) */
    const char *keys[] = {"distance_nm", "duration_h", "fuel_t", "co2_t", "max_hs_m"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        char num[64], cell[160];
        json_text(r->out, keys[k], num, sizeof num);
        snprintf(cell, sizeof cell, "data-route=\"minimum time\" data-json-key=\"%s\">%s<", keys[k],
                 num);
        cr_assert(strstr(html, cell), "the report has no cell %s", cell);
    }
    /* the JSON document embedded is the one on stdout, made once */
    char *end = r->out + strlen(r->out);
    while (end > r->out && end[-1] == '\n')
        *--end = '\0';
    cr_assert(strstr(html, r->out), "the embedded JSON is not --json's");
    /* map frames: at least two (18 h every 12 h) */
    cr_assert(strstr(html, "data-frame=\"1\""), "fewer than two map frames");
    free(html);
    free(r);
}

Test(cli_report, report_path_checked_before_the_search, .init = setup, .fini = teardown)
{
    char more[256], path[128];
    /* a forecast that does not exist: had the search begun, it would say
     * so; the report's directory is refused first */
    snprintf(path, sizeof path, "%s/missing/voyage.html", dir);
    snprintf(more, sizeof more, "--report %s", path);
    char a[512];
    snprintf(a, sizeof a,
             "route --ship ships/bulker-185.ship --forecast %s/none.nc --from 42,-28 --to 42,-22 "
             "--depart 2026-01-10T06:00Z --quiet %s",
             dir, more);
    run *r = zm(a);
    /* exit 3 as for --out into a missing directory (cmd_route.c parse_run) */
    cr_assert_eq(r->code, 3, "%d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "--report") && strstr(r->err, "missing"), "%s", r->err);
    cr_assert_null(strstr(r->err, "none.nc"), "the forecast was opened first: %s", r->err);
    struct stat st;
    cr_assert_neq(stat(path, &st), 0, "a file was left at %s", path);
    free(r);
    /* not an .html path: a usage error */
    snprintf(a, sizeof a,
             "compare --ship ships/bulker-185.ship --forecast %s/none.nc --from 42,-28 --to "
             "42,-22 --depart 2026-01-10T06:00Z --report %s/voyage.txt",
             dir, dir);
    r = zm(a);
    cr_assert_eq(r->code, 2, "%d: %s", r->code, r->err);
    free(r);
}

Test(cli_report, plot_redraws_a_route_csv_as_a_map, .init = setup, .fini = teardown, .timeout = 240)
{
    char more[256], a[512], png[128];
    snprintf(more, sizeof more, "--out %s/voyage.csv", dir);
    run *r = route(more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    snprintf(png, sizeof png, "%s/map.png", dir);
    snprintf(a, sizeof a,
             "plot --route %s/voyage.csv --label 'minimum time' --forecast %s/calm.nc "
             "--at 2026-01-10T12:00Z --map %s --quiet",
             dir, dir, png);
    r = zm(a);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    zt_png img;
    char why[256];
    cr_assert_eq(zt_png_read(png, &img, why, sizeof why), 0, "%s", why);
    /* the map's default width (draw.h: 1200 px) */
    cr_assert_eq(img.width, 1200);
    /* the route in its colour (draw.h: "minimum time" by name): a line
     * 6 deg long in a region of 10 deg spans hundreds of pixels; 40 per
     * channel allows for antialiasing */
    unsigned rgb = zm_draw_route_colour("minimum time", 0);
    int n = zt_png_count_near(&img, img.width / 2, img.height / 2, img.width, rgb, 40);
    cr_assert(n >= 200, "%d pixels of the route's colour %06x", n, rgb);
    zt_png_free(&img);
    /* a route file that is not there: named, exit 3 (input) */
    snprintf(a, sizeof a, "plot --route %s/none.csv --map %s", dir, png);
    r = zm(a);
    cr_assert_eq(r->code, 3, "%d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "none.csv"), "%s", r->err);
    free(r);
}

Test(cli_report, audit_report_shows_the_sailed_track, .init = setup, .fini = teardown,
     .timeout = 240)
{
    char more[256], a[512], path[128];
    snprintf(more, sizeof more, "--out %s/voyage.csv", dir);
    run *r = route(more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    /* the planned route audited on the same weather, as the README's
     * walk-through does (a route CSV is a track) */
    snprintf(path, sizeof path, "%s/audit.html", dir);
    snprintf(a, sizeof a,
             "audit --ship ships/bulker-185.ship --forecast %s/calm.nc --track %s/voyage.csv "
             "--no-land --no-hindsight --json --report %s",
             dir, dir, path);
    r = zm(a);
    cr_assert_eq(r->code, 0, "%s", r->err);
    char *html = slurp(path);
    cr_assert(html, "no report at %s", path);
    /* the sailed track is a route of the report (its summary row) */
    cr_assert(strstr(html, "data-route=\"sailed\""), "no row of the sailed track");
    /* the audit's figures under their --json keys, with --json's text */
    const char *keys[] = {"fuel_t_predicted", "duration_h_model"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        char num[64], cell[160];
        json_text(r->out, keys[k], num, sizeof num);
        snprintf(cell, sizeof cell, "data-json-key=\"%s\">%s<", keys[k], num);
        cr_assert(strstr(html, cell), "the report has no cell %s", cell);
    }
    free(html);
    free(r);
}

Test(cli_report, seakeeping_polar_image, .init = setup, .fini = teardown, .timeout = 120)
{
    const char *ext[2] = {"png", "pdf"};
    for (int k = 0; k < 2; k++) {
        char a[512], path[128];
        snprintf(path, sizeof path, "%s/safety.%s", dir, ext[k]);
        snprintf(a, sizeof a,
                 "seakeeping --ship ships/bulker-185.ship --hs 5 --t1 8 --wave-from 0 --polar "
                 "--speeds 0:16:4 --headings 0:360:30 --image %s",
                 path);
        run *r = zm(a);
        cr_assert_eq(r->code, 0, "%s", r->err);
        cr_assert(strstr(r->out, "speed_kn,heading_deg"), "the CSV is still printed");
        free(r);
        if (k == 1) {
            cr_assert(zt_pdf_looks_valid(path), "%s is not a PDF", path);
            continue;
        }
        zt_png img;
        char why[256];
        cr_assert_eq(zt_png_read(path, &img, why, sizeof why), 0, "%s", why);
        cr_assert(img.width > 100 && img.height > 100, "%d x %d", img.width, img.height);
        zt_png_free(&img);
    }
    /* --image without --polar: usage */
    run *r = zm("seakeeping --ship ships/bulker-185.ship --hs 5 --t1 8 --wave-from 0 --heading 0 "
                "--speed 10 --image x.png");
    cr_assert_eq(r->code, 2, "%d: %s", r->code, r->err);
    free(r);
}

/* Base64 (RFC 4648 sec. 4) of the first frame's PNG in a report, decoded
 * to path: the report embeds each frame as a data: URI (report.h). */
static void first_frame_png(const char *html, const char *path)
{
    const char *p = strstr(html, "data-frame=\"0\"");
    cr_assert(p, "no first map frame");
    p = strstr(p, "base64,");
    cr_assert(p, "the first frame is not embedded");
    p += 7;
    FILE *f = fopen(path, "wb");
    cr_assert(f);
    unsigned acc = 0;
    int bits = 0;
    for (; *p && *p != '"'; p++) {
        const char *al = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        const char *c = strchr(al, *p);
        if (!c || *p == '=')
            continue;
        acc = (acc << 6) | (unsigned)(c - al);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            fputc((int)((acc >> bits) & 255u), f);
        }
    }
    cr_assert_eq(fclose(f), 0);
}

/* The router reads the forecast only in its corridor's cone (forecast.h,
 * zm_corridor): at the departure only about 150 km around it. The report's
 * maps read it again over the whole map: the first frame, at the
 * departure, shows the field at the destination's end too. */
Test(cli_report, first_frame_shows_the_field_far_from_the_departure, .init = setup,
     .fini = teardown, .timeout = 240)
{
    char a[1024], path[128], png[128];
    snprintf(a, sizeof a,
             "synth --scenario uniform-current --hs 2.5 --t1 8 --wave-from 270 --region "
             "38,46,-32,-18 --res 0.5 --hours 48 --out %s/waves.nc",
             dir);
    zm_ok(a);
    snprintf(path, sizeof path, "%s/voyage.html", dir);
    snprintf(a, sizeof a,
             "route --ship ships/bulker-185.ship --forecast %s/waves.nc --from 42,-28 --to 42,-22 "
             "--depart 2026-01-10T06:00Z --resolution 2 --no-land --quiet --report %s",
             dir, path);
    run *r = zm(a);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    char *html = read_text(path);
    cr_assert(html, "no report at %s", path);
    snprintf(png, sizeof png, "%s/frame0.png", dir);
    first_frame_png(html, png);
    free(html);
    zt_png img;
    char why[256];
    cr_assert_eq(zt_png_read(png, &img, why, sizeof why), 0, "%s", why);
    /* Hs 2.5 m everywhere: the scale's 2-3 m band, 0xb3d3ec (map_draw.c's
     * hs_band[2]); where the forecast is not held the map is 235 grey
     * (NO_DATA). The frame spans 78..(W - 150) px of a W px image
     * (map.c plan_layout, at 1000/1200 scale): at 75 % of the width lies
     * about 22.5 W, some 370 km from the departure (-28): outside the
     * cone's 150 km at the first steps. A 30 px disc around it holds about
     * 2800 pixels; arrows, the route and its labels cover a few hundred at
     * most; 4 per channel: a flat grdimage fill is exact. */
    unsigned band = 0xb3d3ec;
    int x = (int)(0.75 * img.width), y = img.height / 2;
    int n = zt_png_count_near(&img, x, y, 30, band, 4);
    int grey = zt_png_count_near(&img, x, y, 30, 0xebebeb, 4);
    cr_assert(n >= 1500, "%d pixels of the field's colour (%d grey) at (%d, %d) of the first frame",
              n, grey, x, y);
    /* and near the departure as well (25 % of the width) */
    n = zt_png_count_near(&img, (int)(0.25 * img.width), y, 30, band, 4);
    cr_assert(n >= 1000, "%d pixels of the field's colour near the departure", n);
    zt_png_free(&img);
}

/* The number of entries of dir whose names begin with prefix. */
static int count_prefixed(const char *d, const char *prefix)
{
    DIR *dd = opendir(d);
    cr_assert(dd, "cannot read %s", d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(dd)))
        n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
    closedir(dd);
    return n;
}

/* A compare --report killed by SIGTERM while GMT draws its maps leaves no
 * GMT directory (zermelo-draw-*, gmt_run.c), no picture directory
 * (zermelo-report-*, tmpdir.c) and no report nor its hidden temporary
 * (atomic_file.c): the fatal-signal handler (common.c) ends the children
 * first (zm_draw_abort_all). */
Test(cli_report, killed_while_drawing_leaves_nothing, .init = setup, .fini = teardown,
     .timeout = 240)
{
    char tmp[128], out[128];
    snprintf(tmp, sizeof tmp, "%s/tmp", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    cr_assert_eq(mkdir(tmp, 0700), 0);
    cr_assert_eq(mkdir(out, 0700), 0);
    char forecast[128], report[160], cache[1024];
    snprintf(forecast, sizeof forecast, "%s/calm.nc", dir);
    snprintf(report, sizeof report, "%s/voyage.html", out);
    const char *slash = strrchr(ZM_CLI_PATH, '/');
    snprintf(cache, sizeof cache, "%.*s/test-cache", (int)(slash - ZM_CLI_PATH), ZM_CLI_PATH);
    pid_t pid = fork();
    cr_assert(pid >= 0);
    if (pid == 0) {
        if (chdir(ZM_SOURCE_DIR) != 0)
            _exit(120);
        setenv("TMPDIR", tmp, 1);
        if (!getenv("ZERMELO_CACHE_DIR"))
            setenv("ZERMELO_CACHE_DIR", cache, 1);
        int null_fd = open("/dev/null", O_WRONLY);
        dup2(null_fd, 1);
        dup2(null_fd, 2);
        /* frames every hour (the smallest --report-step giving many):
         * 19 maps, drawing for several seconds */
        execl(ZM_CLI_PATH, ZM_CLI_PATH, "compare", "--ship", "ships/bulker-185.ship", "--forecast",
              forecast, "--from", "42,-28", "--to", "42,-22", "--depart", "2026-01-10T06:00Z",
              "--resolution", "2", "--no-land", "--quiet", "--report", report, "--report-step", "1",
              (char *)NULL);
        _exit(121);
    }
    /* wait until a GMT child draws (its directory appears), at most 200 s */
    int seen = 0;
    for (int k = 0; k < 20000 && !seen; k++) {
        seen = count_prefixed(tmp, "zermelo-draw-") > 0;
        if (!seen)
            usleep(10000);
        int st;
        cr_assert_eq(waitpid(pid, &st, WNOHANG), 0, "compare ended before drawing (%d)", st);
    }
    cr_assert(seen, "no GMT child seen drawing");
    usleep(200000); /* well inside the drawing: the children have begun */
    cr_assert_eq(kill(pid, SIGTERM), 0);
    int st = 0;
    cr_assert_eq(waitpid(pid, &st, 0), pid);
    /* it died of the signal (re-raised by the handler) */
    cr_assert(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM, "status %d", st);
    cr_assert_eq(count_prefixed(tmp, "zermelo-draw-"), 0, "a GMT directory was left in %s", tmp);
    cr_assert_eq(count_prefixed(tmp, "zermelo-report-"), 0, "a picture directory was left");
    cr_assert_eq(count_entries(out), 0, "a report (or its temporary) was left in %s", out);
}

/* compare --out FILE writes each route sailed to FILE with its name before
 * the extension, in every --out format, as route --out would (the route
 * read back has the --json duration); the paths are checked before the
 * search (a directory where a route's file would go). */
Test(cli_report, compare_out_writes_each_route, .init = setup, .fini = teardown, .timeout = 240)
{
    char a[1024];
    snprintf(a, sizeof a,
             "compare --ship ships/bulker-185.ship --forecast %s/calm.nc --from 42,-28 --to "
             "42,-22 --depart 2026-01-10T06:00Z --resolution 2 --no-land --json "
             "--out %s/voyage.geojson --out %s/voyage.csv",
             dir, dir, dir);
    run *r = zm(a);
    cr_assert_eq(r->code, 0, "%s", r->err);
    /* in calm water with no land every route is sailed (cmd_route.c
     * compare_routes: five) */
    const char *slug[] = {"minimum-time", "minimum-fuel", "great-circle",
                          "great-circle-same-arrival", "rhumb-line"};
    const char *ext[] = {"geojson", "csv"};
    char path[256];
    for (size_t k = 0; k < 5; k++)
        for (size_t e = 0; e < 2; e++) {
            snprintf(path, sizeof path, "%s/voyage-%s.%s", dir, slug[k], ext[e]);
            struct stat st;
            cr_assert_eq(stat(path, &st), 0, "no %s", path);
            cr_assert(strstr(r->err, path), "%s not listed on stderr:\n%s", path, r->err);
        }
    snprintf(path, sizeof path, "%s/voyage.geojson", dir);
    struct stat st;
    cr_assert_neq(stat(path, &st), 0, "the path itself was written");
    /* the minimum-time file is that route: its name and the --json
     * duration (3 decimals, cli_json_voyage: 5e-4 h) within that rounding
     * and the file's times to the second (2 x 2.8e-4 h) */
    snprintf(path, sizeof path, "%s/voyage-minimum-time.geojson", dir);
    zm_voyage v;
    zm_error err = {0};
    cr_assert_eq(zm_read_route(path, 0, &v, &err), 0, "%s", err.msg);
    cr_assert_str_eq(v.name, "minimum time");
    const char *mt = strstr(r->out, "\"name\": \"minimum time\"");
    cr_assert(mt, "%s", r->out);
    const char *d = strstr(mt, "\"duration_h\": ");
    cr_assert(d);
    double h = atof(d + 14);
    cr_assert_float_eq((v.t_arrive_s - v.t_depart_s) / 3600, h, 1.2e-3, "%g h against %g h",
                       (v.t_arrive_s - v.t_depart_s) / 3600, h);
    zm_voyage_free(&v);
    free(r);
    /* a directory where the rhumb line's file would go: refused before the
     * forecast (which does not exist) is opened */
    snprintf(path, sizeof path, "%s/new-rhumb-line.csv", dir);
    cr_assert_eq(mkdir(path, 0700), 0);
    snprintf(a, sizeof a,
             "compare --ship ships/bulker-185.ship --forecast %s/none.nc --from 42,-28 --to "
             "42,-22 --depart 2026-01-10T06:00Z --out %s/new.csv",
             dir, dir);
    r = zm(a);
    cr_assert_neq(r->code, 0);
    cr_assert(strstr(r->err, "new-rhumb-line.csv"), "%s", r->err);
    cr_assert_null(strstr(r->err, "none.nc"), "the forecast was opened first: %s", r->err);
    free(r);
}

/* plot --report from a route CSV and the run's --json document: the
 * summary table holds the run's numbers, as the document printed them, for
 * the route and for its baselines (which have no --route file), and the
 * document is embedded. */
Test(cli_report, plot_report_takes_the_runs_json, .init = setup, .fini = teardown, .timeout = 240)
{
    char more[256], a[1024], path[128], runjson[128];
    snprintf(more, sizeof more, "--json --out %s/a.csv", dir);
    run *r = route(more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    snprintf(runjson, sizeof runjson, "%s/run.json", dir);
    write_text(runjson, r->out);
    snprintf(path, sizeof path, "%s/r.html", dir);
    snprintf(a, sizeof a,
             "plot --route %s/a.csv --label 'minimum time' --json %s --report %s --quiet", dir,
             runjson, path);
    run *p = zm(a);
    cr_assert_eq(p->code, 0, "%s", p->err);
    free(p);
    char *html = read_text(path);
    cr_assert(html);
    /* the keys of a summary (cli_json_voyage) and their cells (the page's
     * data-json-key convention, src/report/report_html.c): the same text */
    const char *keys[] = {"distance_nm", "duration_h", "fuel_t",
                          "co2_t",       "max_hs_m",   "max_wind_mps"};
    const char *routes[][2] = {{"minimum time", "\"route\": {"},
                               {"great circle", "\"great_circle\": {"},
                               {"rhumb line", "\"rhumb_line\": {"}};
    for (size_t i = 0; i < 3; i++) {
        const char *obj = strstr(r->out, routes[i][1]);
        cr_assert(obj, "no %s in the run's JSON", routes[i][1]);
        for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
            char num[64], cell[200];
            json_text(obj, keys[k], num, sizeof num);
            snprintf(cell, sizeof cell, "data-route=\"%s\" data-json-key=\"%s\">%s<", routes[i][0],
                     keys[k], num);
            cr_assert(strstr(html, cell), "the report has no cell %s", cell);
        }
        char t[64], cell[200];
        json_text(obj, "arrival", t, sizeof t); /* "2026-...Z" with its quotes */
        snprintf(cell, sizeof cell, "data-json-key=\"arrival\"><time datetime=%s>", t);
        cr_assert(strstr(html, cell), "the report has no cell %s", cell);
    }
    /* the run's document embedded (report.h: verbatim), not plot's own */
    cr_assert(strstr(html, "\"great_circle\""), "the run's JSON is not embedded");
    free(html);
    free(r);
}

/* Every PDF is reproducible, not only the maps: GMT's child sets
 * SOURCE_DATE_EPOCH (gmt_run.c), by which Ghostscript dates a PDF
 * (reproducible-builds.org/specs); a plot drawn twice, a second apart
 * (the dates' resolution), gives the same bytes. */
Test(cli_report, plot_pdf_is_reproducible, .init = setup, .fini = teardown, .timeout = 240)
{
    char more[256], a[512], pdf[2][128];
    snprintf(more, sizeof more, "--out %s/a.csv", dir);
    run *r = route(more);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    for (int k = 0; k < 2; k++) {
        snprintf(pdf[k], sizeof pdf[k], "%s/speed-%d.pdf", dir, k);
        snprintf(a, sizeof a, "plot --route %s/a.csv --plot speed %s --quiet", dir, pdf[k]);
        zm_ok(a);
        if (k == 0)
            sleep(1);
    }
    cr_assert(zt_pdf_looks_valid(pdf[0]), "%s is not a PDF", pdf[0]);
    FILE *f[2] = {fopen(pdf[0], "rb"), fopen(pdf[1], "rb")};
    cr_assert(f[0] && f[1]);
    long at = 0;
    for (;; at++) { /* byte by byte: a PDF holds NUL bytes */
        int c0 = fgetc(f[0]), c1 = fgetc(f[1]);
        cr_assert_eq(c0, c1, "the same plot drawn twice differs at byte %ld", at);
        if (c0 == EOF)
            break;
    }
    fclose(f[0]);
    fclose(f[1]);
}
