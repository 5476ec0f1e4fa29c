/* The pictures and the voyage report of route, compare, audit and plot:
 * the report path checked before the work, the map frames and the plots
 * drawn into a private temporary directory (removed afterwards, also on an
 * error), the HTML report written from them (zermelo/draw.h, report.h),
 * and the progress line while drawing.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "zermelo/draw.h"
#include "zermelo/report.h"

#define MAX_FRAMES 40
#define MAX_EXTRA 8              /* cli_report.extra's pictures */
#define REPORT_MAP_WIDTH_PX 1000 /* frames in the report: 40 of them stay a few MB */

int cli_report_check(const char *cmd, const char *opt, const char *path)
{
    const char *dot = strrchr(path, '.');
    if (!dot || strchr(dot, '/') || (strcasecmp(dot, ".html") && strcasecmp(dot, ".htm"))) {
        fprintf(stderr, "zermelo %s: --%s %s: a report is an .html file\n", cmd, opt, path);
        return EXIT_USAGE;
    }
    zm_error err = {0};
    int rc = zm_report_check_path(path, &err);
    if (rc) {
        fprintf(stderr, "zermelo %s: --%s %s\n", cmd, opt, err.msg);
        return rc == ZM_EINVAL ? EXIT_USAGE : EXIT_INPUT;
    }
    return EXIT_OK;
}

int cli_image_check(const char *cmd, const char *opt, const char *path)
{
    zm_image_format fmt;
    zm_error err = {0};
    int rc = zm_image_format_parse(path, &fmt, &err);
    if (rc) {
        fprintf(stderr, "zermelo %s: --%s %s\n", cmd, opt, err.msg);
        return EXIT_USAGE;
    }
    if ((rc = zm_draw_check_path(path, &err))) {
        fprintf(stderr, "zermelo %s: --%s %s\n", cmd, opt, err.msg);
        return rc == ZM_EINVAL ? EXIT_USAGE : EXIT_INPUT;
    }
    return EXIT_OK;
}

/* ---- progress ------------------------------------------------------------ */

static int drawing_shown;

void cli_draw_progress(void *user, const char *what, double fraction)
{
    fprintf(stderr, "\r\033[Kzermelo %s: drawing %s: %3.0f %%", (const char *)user, what,
            100 * fraction);
    fflush(stderr);
    drawing_shown = 1;
}

static void draw_progress_end(void)
{
    if (drawing_shown)
        fputs("\r\033[K", stderr);
    drawing_shown = 0;
}

/* ---- the frames and plots ------------------------------------------------ */

void cli_frame_times(const zm_voyage *const *v, int n, double step_s, double *t0_s,
                     double *out_step_s, int *nframes)
{
    double a = INFINITY, b = -INFINITY;
    for (int k = 0; k < n; k++) {
        a = fmin(a, v[k]->t_depart_s);
        b = fmax(b, v[k]->t_arrive_s);
    }
    if (!(b > a)) {
        *t0_s = a;
        *out_step_s = step_s;
        *nframes = 1;
        return;
    }
    /* the last frame at or after the last arrival: every route arrived */
    int m = (int)ceil((b - a) / step_s - 1e-9) + 1;
    if (m > MAX_FRAMES) {
        step_s = (b - a) / (MAX_FRAMES - 1);
        m = MAX_FRAMES;
    }
    *t0_s = a;
    *out_step_s = step_s;
    *nframes = m;
}

int cli_map_forecast(const char *cmd, const cli_forecast_src *src, const zm_map_request *rq,
                     double t0_s, double t1_s, zm_forecast **out)
{
    *out = NULL;
    zm_map_layout L;
    zm_error err = {0};
    int rc = zm_map_layout_of(rq, &L, &err);
    if (rc)
        return cli_fail(cmd, rc, &err);
    zm_forecast_options fo;
    memset(&fo, 0, sizeof fo);
    /* the readers keep a bracketing row, column and step on each side
     * (read_netcdf.c, read_grib.c): the interpolation's corners are held */
    fo.region.lat_min_deg = L.lat_min_deg;
    fo.region.lat_max_deg = L.lat_max_deg;
    fo.region.lon_min_deg = L.lon_min_deg;
    fo.region.lon_max_deg = L.lon_max_deg;
    fo.region.t_start_s = t0_s;
    fo.region.t_end_s = t1_s > t0_s ? t1_s : t0_s + 1;
    fo.overrides = src->overrides;
    fo.noverrides = src->noverrides;
    fo.t1_from_hs = src->t1_from_hs;
    fo.drop_other_periods = 1; /* a map draws Hs, wind and current */
    zm_warnings warn = {0};    /* told when the files were first opened */
    rc = zm_forecast_open(src->paths, src->npaths, &fo, out, &warn, &err);
    if (rc == ZM_ERANGE) { /* the window outside the files' times: all of them */
        memset(&warn, 0, sizeof warn);
        err = (zm_error){0};
        fo.region.t_start_s = fo.region.t_end_s = 0;
        rc = zm_forecast_open(src->paths, src->npaths, &fo, out, &warn, &err);
    }
    if (rc) {
        *out = NULL;
        return cli_fail(cmd, rc, &err);
    }
    return EXIT_OK;
}

/* The map frames into dir/frame-NNN.png; frames[] (nframes) receive their
 * paths (in paths, nframes x 4352) and times. */
static int draw_frames(const cli_report *in, const zm_draw_route *routes, const char *dir,
                       zm_report_frame *frames, char (*paths)[4352], int *nframes)
{
    double t0, step;
    int m;
    cli_frame_times(in->voyages, in->nvoyages, in->step_s > 0 ? in->step_s : 12 * 3600.0, &t0,
                    &step, &m);
    zm_map_request rq;
    memset(&rq, 0, sizeof rq);
    rq.nroutes = in->nvoyages;
    rq.routes = routes;
    rq.forecast = in->forecast;
    rq.width_px = REPORT_MAP_WIDTH_PX;
    rq.npoints = in->npoints;
    rq.points = in->points;
    rq.title = in->title;
    rq.first_on_top = in->first_on_top;
    /* the field over the whole map (not the router's corridor), read for
     * the frames' window only */
    zm_forecast *own = NULL;
    if (in->redraw.npaths > 0) {
        if (cli_map_forecast(in->cmd, &in->redraw, &rq, t0, t0 + (m - 1) * step, &own) == EXIT_OK)
            rq.forecast = own;
        else
            fprintf(stderr,
                    "zermelo %s: warning: the maps show the forecast as the router read "
                    "it (around the routes only)\n",
                    in->cmd);
    }
    char fmt[4352];
    snprintf(fmt, sizeof fmt, "%s/frame-%%03d.png", dir);
    for (int k = 0; k < m; k++) {
        snprintf(paths[k], sizeof paths[k], "%s/frame-%03d.png", dir, k);
        cli_tmpdir_note(paths[k]);
    }
    zm_error err = {0};
    int rc = zm_draw_map_frames(&rq, t0, step, m, fmt, 2, in->progress ? cli_draw_progress : NULL,
                                (void *)(uintptr_t)in->cmd, &err);
    draw_progress_end();
    zm_forecast_destroy(own);
    if (rc)
        return cli_fail(in->cmd, rc, &err);
    for (int k = 0; k < m; k++) {
        frames[k].path = paths[k];
        frames[k].t_s = t0 + k * step;
    }
    *nframes = m;
    return EXIT_OK;
}

static const char *plot_caption(zm_plot_kind k)
{
    switch (k) {
    case ZM_PLOT_WEATHER: return "Significant wave height and wind speed met along the routes";
    case ZM_PLOT_SPEED: return "Speed through water and over ground";
    case ZM_PLOT_POWER: return "Brake power and propeller revolutions";
    case ZM_PLOT_FUEL: return "Cumulative fuel";
    case ZM_PLOT_SEAKEEPING: return "Seakeeping criteria as fractions of their limits";
    case ZM_PLOT_AUDIT_SPEED: return "Model against reported speed, leg by leg";
    case ZM_PLOT_AUDIT_FUEL: return "Model against reported fuel, cumulative";
    default: return NULL;
    }
}

int cli_draw_one_plot(const char *cmd, zm_plot_kind kind, const zm_draw_route *routes, int n,
                      const zm_route_seakeeping *sk, const zm_audit_report *audit, const char *path)
{
    zm_plot_request rq;
    memset(&rq, 0, sizeof rq);
    rq.kind = kind;
    rq.nroutes = n;
    rq.routes = routes;
    rq.seakeeping = sk;
    rq.audit = audit;
    zm_error err = {0};
    int rc = zm_draw_plot(&rq, path, &err);
    return rc ? cli_fail(cmd, rc, &err) : EXIT_OK;
}

int cli_route_seakeeping(const char *cmd, const zm_ship *ship, int condition, int criteria_set,
                         const zm_voyage *const *v, int n, zm_route_seakeeping *sk)
{
    memset(sk, 0, (size_t)n * sizeof *sk);
    for (int k = 0; k < n; k++) {
        zm_error err = {0};
        int rc = zm_route_seakeeping_compute(ship, condition, criteria_set, v[k], &sk[k], &err);
        if (rc) {
            for (int i = 0; i < k; i++)
                zm_route_seakeeping_free(&sk[i]);
            memset(sk, 0, (size_t)n * sizeof *sk);
            return cli_fail(cmd, rc, &err);
        }
    }
    return EXIT_OK;
}

/* Whether any leg of any route has a finite criterion fraction (a calm
 * voyage has none: no seakeeping plot then). */
static int any_finite(const zm_route_seakeeping *sk, int n)
{
    for (int k = 0; k < n; k++)
        for (int i = 0; i < sk[k].nlegs * ZM_CRIT_COUNT; i++)
            if (isfinite(sk[k].fraction[i]))
                return 1;
    return 0;
}

/* The plots of the report into dir/plot-KIND.png. */
static int draw_plots(const cli_report *in, const zm_draw_route *routes, const char *dir,
                      zm_report_image *plots, char (*paths)[4352], int *nplots)
{
    int n = 0, code = EXIT_OK, have_sk = 0;
    int nplotted = in->nplotted > 0 && in->nplotted < in->nvoyages ? in->nplotted : in->nvoyages;
    zm_route_seakeeping *sk = NULL;
    if (in->ship) {
        sk = calloc((size_t)in->nvoyages, sizeof *sk);
        if (!sk) {
            fprintf(stderr, "zermelo %s: out of memory\n", in->cmd);
            return EXIT_INTERNAL;
        }
        if ((code = cli_route_seakeeping(in->cmd, in->ship, in->condition, in->criteria_set,
                                         in->voyages, nplotted, sk))) {
            free(sk);
            return code;
        }
        have_sk = 1;
    }
    int plot_sk = have_sk && any_finite(sk, nplotted);
    for (int k = 0; k < ZM_PLOT_COUNT && !code; k++) {
        zm_plot_kind kind = (zm_plot_kind)k;
        if ((kind == ZM_PLOT_SEAKEEPING && !plot_sk) ||
            ((kind == ZM_PLOT_AUDIT_SPEED || kind == ZM_PLOT_AUDIT_FUEL) && !in->audit))
            continue;
        snprintf(paths[n], sizeof paths[n], "%s/plot-%s.png", dir, zm_plot_kind_name(kind));
        cli_tmpdir_note(paths[n]);
        if (in->progress)
            cli_draw_progress((void *)(uintptr_t)in->cmd, "the plots", (double)k / ZM_PLOT_COUNT);
        code = cli_draw_one_plot(in->cmd, kind, routes, nplotted, sk, in->audit, paths[n]);
        plots[n].path = paths[n];
        plots[n].caption = plot_caption(kind);
        n++;
    }
    draw_progress_end();
    for (int k = 0; have_sk && k < nplotted; k++)
        zm_route_seakeeping_free(&sk[k]);
    free(sk);
    *nplots = n;
    return code;
}

int cli_report_write(const cli_report *in)
{
    char dir[4096];
    int code = cli_tmpdir_make(in->cmd, dir, sizeof dir);
    if (code)
        return code;
    zm_draw_route *routes = calloc((size_t)(in->nvoyages ? in->nvoyages : 1), sizeof *routes);
    zm_report_frame frames[MAX_FRAMES];
    zm_report_image plots[ZM_PLOT_COUNT + MAX_EXTRA];
    char(*paths)[4352] = malloc((MAX_FRAMES + ZM_PLOT_COUNT + MAX_EXTRA) * sizeof *paths);
    int nframes = 0, nplots = 0, nextra = 0;
    if (!routes || !paths) {
        fprintf(stderr, "zermelo %s: out of memory\n", in->cmd);
        code = EXIT_INTERNAL;
        goto done;
    }
    for (int k = 0; k < in->nvoyages; k++)
        routes[k] = (zm_draw_route){in->voyages[k], in->labels ? in->labels[k] : NULL,
                                    in->rgb ? in->rgb[k] : 0};
    if ((code = draw_frames(in, routes, dir, frames, paths, &nframes)) ||
        (in->extra && (code = in->extra(in, dir, plots, paths + MAX_FRAMES, MAX_EXTRA, &nextra))) ||
        (code =
             draw_plots(in, routes, dir, plots + nextra, paths + MAX_FRAMES + MAX_EXTRA, &nplots)))
        goto done;
    nplots += nextra;
    zm_report r;
    memset(&r, 0, sizeof r);
    r.title = in->title;
    r.subtitle = in->subtitle;
    r.kind = in->kind;
    r.nvoyages = in->ntabled > 0 ? in->ntabled : in->nvoyages;
    r.voyages = in->ntabled > 0 ? in->tabled : in->voyages;
    r.nblocked = in->nblocked;
    r.blocked = in->blocked;
    r.nfacts = in->nfacts;
    r.facts = in->facts;
    r.ntables = in->ntables;
    r.tables = in->tables;
    r.nframes = nframes;
    r.frames = frames;
    r.nplots = nplots;
    r.plots = plots;
    r.json = in->json;
    r.generated_by = in->generated_by;
    zm_error err = {0};
    int rc = zm_report_write(&r, in->path, &err);
    if (rc)
        code = cli_fail(in->cmd, rc, &err);
    else if (!in->quiet)
        fprintf(stderr, "zermelo %s: report written to %s\n", in->cmd, in->path);
done:
    cli_tmpdir_remove(dir);
    free(routes);
    free(paths);
    return code;
}

void cli_command_line(const char *cmd, int argc, char **argv, char *buf, size_t len)
{
    size_t w = (size_t)snprintf(buf, len, "zermelo %s %s", ZM_VERSION, cmd);
    for (int i = 0; i < argc && w < len; i++)
        w += (size_t)snprintf(buf + w, len - w, " %s", argv[i]);
}

int cli_report_step(const char *cmd, const char *text, double *step_s)
{
    double h = 12;
    int rc;
    if (text && (rc = cli_number(cmd, "report-step", text, &h)))
        return rc;
    if (!(h > 0 && h <= 240)) {
        fprintf(stderr, "zermelo %s: --report-step must lie in (0, 240] h, got %g\n", cmd, h);
        return EXIT_USAGE;
    }
    *step_s = h * 3600;
    return EXIT_OK;
}
