/* The voyage report of route --ensemble (every candidate on the control's
 * map frames, the distributions of duration and fuel over the members, the
 * facts of the robust choice) and of route --depart-window (duration, fuel
 * and warnings against the departure, the recommended route's maps and
 * plots) and of the two together (the ensemble at each departure: its
 * distributions, exceedance and table against the departure), through
 * cli_report_write (report_cli.c).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "zermelo/depart_window.h"
#include "zermelo/ensemble_route.h"

#define REC_RGB 0xd62728u    /* the recommended route: the minimum-time red */
#define MEMBER_RGB 0x8e9fb3u /* the member optima other than the recommended: a light slate */

/* The voyage's marks, title and subtitle, as route's own report has them. */
typedef struct report_frame_text {
    zm_map_point pts[ZM_ROUTE_MAX_VIA + 2];
    char via[ZM_ROUTE_MAX_VIA][24];
    char title[200], subtitle[900], line[2048];
} report_frame_text;

static void report_common(cli_report *rp, report_frame_text *b, const char *cmd,
                          const cli_report_opts *o, const zm_route_request *q, const zm_ship *ship,
                          const char *what)
{
    int np = 0;
    b->pts[np++] = (zm_map_point){q->lat_from_deg, q->lon_from_deg, ZM_MARK_DEPARTURE, "departure"};
    for (int k = 0; k < q->nvia; k++) {
        snprintf(b->via[k], sizeof b->via[k], "via %d", k + 1);
        b->pts[np++] =
            (zm_map_point){q->via_lat_deg[k], q->via_lon_deg[k], ZM_MARK_WAYPOINT, b->via[k]};
    }
    b->pts[np++] = (zm_map_point){q->lat_to_deg, q->lon_to_deg, ZM_MARK_DESTINATION, "destination"};
    snprintf(b->title, sizeof b->title, "%.2f%c %.2f%c to %.2f%c %.2f%c", fabs(q->lat_from_deg),
             q->lat_from_deg < 0 ? 'S' : 'N', fabs(q->lon_from_deg),
             q->lon_from_deg < 0 ? 'W' : 'E', fabs(q->lat_to_deg), q->lat_to_deg < 0 ? 'S' : 'N',
             fabs(q->lon_to_deg), q->lon_to_deg < 0 ? 'W' : 'E');
    snprintf(b->subtitle, sizeof b->subtitle, "%s, %s; %s", ship->name,
             ship->cond[o->condition].name, what);
    cli_command_line(cmd, o->argc, o->argv, b->line, sizeof b->line);
    memset(rp, 0, sizeof *rp);
    rp->cmd = cmd;
    rp->path = o->path;
    rp->kind = "route";
    rp->title = b->title;
    rp->subtitle = b->subtitle;
    rp->npoints = np;
    rp->points = b->pts;
    rp->forecast = zm_leg_evaluator_config(q->ev)->forecast;
    rp->ship = ship;
    rp->condition = o->condition;
    rp->criteria_set = o->criteria_set;
    rp->step_s = o->step_s;
    rp->generated_by = b->line;
    rp->quiet = o->quiet;
    rp->progress = !o->quiet && isatty(STDERR_FILENO);
}

/* ---- the ensemble -------------------------------------------------------- */

/* The candidates with a planned route, the recommended first: their
 * indices into order[]; the count. */
static int route_order(const zm_ens_result *r, int *order)
{
    int n = 0;
    if (r->cand[r->chosen].planned.nlegs)
        order[n++] = r->chosen;
    for (int c = 0; c < r->ncandidates; c++)
        if (c != r->chosen && r->cand[c].planned.nlegs)
            order[n++] = c;
    return n;
}

/* A candidate's planned voyage under the candidate's name (a shallow copy). */
static zm_voyage named(const zm_ens_candidate *c)
{
    zm_voyage v = c->planned;
    snprintf(v.name, sizeof v.name, "%s", c->name);
    return v;
}

void cli_ensemble_routes_json(json_w *j, const zm_ens_result *r)
{
    int *order = malloc((size_t)(r->ncandidates > 0 ? r->ncandidates : 1) * sizeof *order);
    if (!order)
        return;
    int n = route_order(r, order);
    json_arr(j, "routes");
    for (int i = 0; i < n; i++) {
        zm_voyage v = named(&r->cand[order[i]]);
        cli_json_voyage(j, NULL, &v, 0);
    }
    json_arr_end(j);
    free(order);
}

typedef struct ens_pictures {
    const zm_ens_result *r;
    const int *order;
    const unsigned *rgb;
    int n;
} ens_pictures;

/* One distribution plot (duration or fuel) of the candidates in the
 * report's order; none where no candidate's P10-P90 is finite. */
static int dist_picture(const cli_report *in, const ens_pictures *e, int fuel, const char *path,
                        int *drawn)
{
    zm_dist_row *rows = calloc((size_t)e->n, sizeof *rows);
    if (!rows) {
        fprintf(stderr, "zermelo %s: out of memory\n", in->cmd);
        return EXIT_INTERNAL;
    }
    int m = 0;
    double scale = fuel ? 1000 : 3600;
    char rec[112];
    snprintf(rec, sizeof rec, "%s (recommended)", e->r->cand[e->r->chosen].name);
    for (int i = 0; i < e->n && m < 64; i++) { /* 64: zm_dist_plot's most (the first 64) */
        const zm_ens_candidate *c = &e->r->cand[e->order[i]];
        const zm_ens_dist *d = fuel ? &c->fuel_kg : &c->duration_s;
        if (!isfinite(d->p10) || !isfinite(d->p90) || !isfinite(d->mean))
            continue; /* blocked in some members: no box (the table says so) */
        int chosen = e->order[i] == e->r->chosen;
        rows[m++] =
            (zm_dist_row){chosen ? rec : c->name, e->rgb[i],       d->p10 / scale,   d->p50 / scale,
                          d->p90 / scale,         d->mean / scale, d->worst / scale, chosen};
    }
    *drawn = 0;
    int code = EXIT_OK;
    if (m > 0) {
        zm_dist_plot p = {m, rows,
                          fuel ? "fuel over the members [t]" : "duration over the members [h]",
                          fuel ? "Fuel: P10-P90 box, P50 bar, mean circle, worst cross"
                               : "Duration: P10-P90 box, P50 bar, mean circle, worst cross"};
        zm_error err = {0};
        int rc = zm_draw_distribution(&p, path, &err);
        if (rc)
            code = cli_fail(in->cmd, rc, &err);
        else
            *drawn = 1;
    }
    free(rows);
    return code;
}

static int ens_extra(const cli_report *in, const char *dir, zm_report_image *out,
                     char (*paths)[4352], int max, int *n)
{
    const ens_pictures *e = in->extra_user;
    static const char *const cap[2] = {
        "Duration of each candidate route sailed through every member (P10 to P90, P50, mean, "
        "worst member)",
        "Fuel of each candidate route sailed through every member (P10 to P90, P50, mean, worst "
        "member)"};
    *n = 0;
    for (int k = 0; k < 2 && *n < max; k++) {
        snprintf(paths[*n], sizeof paths[*n], "%s/distribution-%s.png", dir,
                 k ? "fuel" : "duration");
        cli_tmpdir_note(paths[*n]);
        int drawn, code = dist_picture(in, e, k, paths[*n], &drawn);
        if (code)
            return code;
        if (drawn) {
            out[*n] = (zm_report_image){paths[*n], cap[k]};
            (*n)++;
        }
    }
    return EXIT_OK;
}

/* The facts: the recommended route against the control's and the great
 * circle in each measure, as the JSON's against_control and
 * against_great_circle have them (the same rounding: 3 decimals, 4 for the
 * probability). */
static int ens_facts(const zm_ens_result *r, int fuel, zm_report_fact *f, char (*lab)[256],
                     char (*key)[80])
{
    int nf = 0;
    double scale = fuel ? 1000 : 3600;
    const char *unit = fuel ? "t" : "h";
    const zm_ens_candidate *c = &r->cand[r->chosen];
    for (int w = 0; w < 2; w++) {
        int o = w ? r->great_circle : r->control;
        if (o < 0)
            continue;
        const zm_ens_candidate *x = &r->cand[o];
        const char *obj = w ? "against_great_circle" : "against_control";
        const char *who = w ? "the great circle" : "the control's route";
        char p[16], cv[24];
        snprintf(p, sizeof p, "p%.0f", 100 * r->pct_level);
        snprintf(cv, sizeof cv, "cvar_%.2f", r->cvar_level);
        const char *names[5] = {"mean", p, cv, "p_exceedance", "p_late"};
        double d[5] = {(c->m_mean - x->m_mean) / scale, (c->m_pct - x->m_pct) / scale,
                       (c->m_cvar - x->m_cvar) / scale, c->p_exceedance - x->p_exceedance,
                       c->p_late - x->p_late};
        /* with a deadline (least fuel by it) the probability of arriving late too */
        for (int i = 0; i < (r->eta_s > 0 ? 5 : 4); i++) {
            snprintf(lab[nf], 256, "%s (%s) against %s: %s", c->name,
                     i == 3   ? "probability of an exceedance"
                     : i == 4 ? "probability of arriving late"
                              : names[i],
                     who, x->name);
            /* the JSON path (html-status: a dotted path from the top); CVaR's
             * key has a dot of its own ("cvar_0.90"): no path, no key */
            snprintf(key[nf], 80, "ensemble.chosen.%s.%s", obj, names[i]);
            f[nf] = (zm_report_fact){lab[nf], cli_nz(d[i], i >= 3 ? 4 : 3), i >= 3 ? "" : unit,
                                     i >= 3 ? 4 : 3, i == 2 ? NULL : key[nf]};
            nf++;
        }
    }
    return nf;
}

int cli_ensemble_report(const char *cmd, const cli_report_opts *o, const zm_route_request *q,
                        const zm_ship *ship, const zm_ens_result *r, int fuel, const char *json)
{
    int nc = r->ncandidates > 0 ? r->ncandidates : 1;
    int *order = malloc((size_t)nc * sizeof *order);
    unsigned *rgb = malloc((size_t)nc * sizeof *rgb);
    zm_voyage *vs = malloc((size_t)nc * sizeof *vs);
    const zm_voyage **vp = malloc((size_t)nc * sizeof *vp);
    const char **labels = malloc((size_t)nc * sizeof *labels);
    report_frame_text *b = malloc(sizeof *b);
    int code = EXIT_OK;
    if (!order || !rgb || !vs || !vp || !labels || !b) {
        fprintf(stderr, "zermelo %s: out of memory\n", cmd);
        code = EXIT_INTERNAL;
        goto done;
    }
    int n = route_order(r, order), nmember = 0;
    for (int i = 0; i < n; i++)
        nmember += order[i] != r->chosen && r->cand[order[i]].kind == ZM_ENS_CAND_MEMBER;
    /* the legend fits however many members found their own optimum: the
     * recommended, the control's, the great circle and the refined routes
     * named, the other member optima one entry in a lighter colour */
    char group[48];
    snprintf(group, sizeof group, "member optima (%d)", nmember);
    for (int i = 0; i < n; i++) {
        vs[i] = named(&r->cand[order[i]]);
        vp[i] = &vs[i];
        int member = order[i] != r->chosen && r->cand[order[i]].kind == ZM_ENS_CAND_MEMBER;
        labels[i] = member && nmember > 1 ? group : NULL;
        rgb[i] = order[i] == r->chosen ? REC_RGB
                 : labels[i]           ? MEMBER_RGB
                                       : zm_draw_route_colour(vs[i].name, i);
        if (i > 0 && rgb[i] == REC_RGB) /* the red is the recommended one's alone */
            rgb[i] = zm_draw_route_colour("", i + 1);
    }
    char what[700];
    snprintf(what, sizeof what, "ensemble of %d members; recommended: %s: %s", r->nmembers,
             r->cand[r->chosen].name, r->why);
    cli_report rp;
    report_common(&rp, b, cmd, o, q, ship, what);
    zm_report_blocked bl[1];
    if (!r->cand[r->chosen].planned.nlegs)
        bl[0] = (zm_report_blocked){r->cand[r->chosen].name, "blocked on the control forecast"};
    zm_report_fact f[10];
    char lab[10][256], key[10][80];
    ens_pictures e = {r, order, rgb, n};
    rp.nvoyages = n;
    rp.voyages = vp;
    rp.rgb = rgb;
    rp.labels = labels;
    /* the recommended route (the first, where it has a route on the control)
     * over the candidates near it */
    rp.first_on_top = r->cand[r->chosen].planned.nlegs > 0;
    rp.nplotted = 1; /* the recommended route's plots */
    rp.nblocked = r->cand[r->chosen].planned.nlegs ? 0 : 1;
    rp.blocked = bl;
    rp.nfacts = ens_facts(r, fuel, f, lab, key);
    rp.facts = f;
    rp.json = json;
    rp.extra = ens_extra;
    rp.extra_user = &e;
    code = cli_report_write(&rp);
done:
    free(order);
    free(rgb);
    free(vs);
    free(vp);
    free(labels);
    free(b);
    return code;
}

/* ---- the departure window ------------------------------------------------ */

/* The colours of the three series against the departure (duration, fuel,
 * warnings or exceedance). */
static const unsigned SERIES_RGB[3] = {0x1f77b4, 0x2ca02c, 0xff7f0e};

/* The three series plots p[] against the departure into
 * DIR/PREFIX-what[k].png with their captions; a plot with no finite value
 * is left out. */
static int draw_series_set(const cli_report *in, const char *dir, const char *prefix,
                           const zm_series_plot *p, const char *const *what, const char *const *cap,
                           zm_report_image *out, char (*paths)[4352], int max, int *n)
{
    int code = EXIT_OK;
    *n = 0;
    for (int k = 0; k < 3 && *n < max && !code; k++) {
        snprintf(paths[*n], sizeof paths[*n], "%s/%s-%s.png", dir, prefix, what[k]);
        cli_tmpdir_note(paths[*n]);
        zm_error err = {0};
        int rc = zm_draw_series(&p[k], paths[*n], &err);
        if (rc && !(rc == ZM_EINVAL && strstr(err.msg, "no finite")))
            code = cli_fail(in->cmd, rc, &err);
        else if (!rc) {
            out[*n] = (zm_report_image){paths[*n], cap[k]};
            (*n)++;
        }
    }
    return code;
}

static int win_extra(const cli_report *in, const char *dir, zm_report_image *out,
                     char (*paths)[4352], int max, int *n)
{
    const zm_window *w = in->extra_user;
    double *t = malloc((size_t)w->n * 4 * sizeof *t);
    if (!t) {
        fprintf(stderr, "zermelo %s: out of memory\n", in->cmd);
        return EXIT_INTERNAL;
    }
    double *y[3] = {t + w->n, t + 2 * w->n, t + 3 * w->n};
    for (int i = 0; i < w->n; i++) {
        const zm_departure *d = &w->dep[i];
        int ok = d->rc == ZM_OK;
        t[i] = d->t_depart_s;
        y[0][i] = ok ? d->duration_s / 3600 : (double)NAN;
        y[1][i] = ok ? d->fuel_kg / 1000 : (double)NAN;
        y[2][i] = ok ? (double)d->warning_legs : (double)NAN;
    }
    static const char *const what[3] = {"duration", "fuel", "warnings"};
    static const char *const ylab[3] = {"passage [h]", "fuel [t]", "legs"};
    static const char *const cap[3] = {
        "Passage time (departure to arrival, waits counted) against the departure; the "
        "recommended departure circled",
        "Fuel against the departure; the recommended departure circled",
        "Legs at a seakeeping warning against the departure; the recommended departure "
        "circled"};
    zm_series_plot p[3];
    for (int k = 0; k < 3; k++)
        p[k] = (zm_series_plot){.n = w->n,
                                .t_s = t,
                                .y = y[k],
                                .marked = w->best,
                                .rgb = SERIES_RGB[k],
                                .y_label = ylab[k]};
    int code = draw_series_set(in, dir, "window", p, what, cap, out, paths, max, n);
    free(t);
    return code;
}

int cli_window_report(const char *cmd, const cli_report_opts *o, const zm_route_request *q,
                      const zm_ship *ship, const zm_window *w, const char *json)
{
    if (w->best < 0) {
        fprintf(stderr, "zermelo %s: --report: no report: no departure was planned (%s)\n", cmd,
                w->why);
        return EXIT_UNATTAINABLE;
    }
    report_frame_text *b = malloc(sizeof *b);
    if (!b) {
        fprintf(stderr, "zermelo %s: out of memory\n", cmd);
        return EXIT_INTERNAL;
    }
    char what[600], a[40], z[40];
    zm_iso_time_format(w->n ? w->dep[0].t_depart_s : 0, a, sizeof a);
    zm_iso_time_format(w->n ? w->dep[w->n - 1].t_depart_s : 0, z, sizeof z);
    snprintf(what, sizeof what, "%d departures %s to %s; %s", w->n, a, z, w->why);
    cli_report rp;
    report_common(&rp, b, cmd, o, q, ship, what);
    const zm_voyage *v[1] = {&w->dep[w->best].voyage};
    rp.nvoyages = 1;
    rp.voyages = v;
    rp.json = json;
    rp.extra = win_extra;
    rp.extra_user = w;
    int code = cli_report_write(&rp);
    free(b);
    return code;
}

/* ---- the ensemble at each departure -------------------------------------- */

typedef struct enswin_pictures {
    const zm_ens_window_request *q;
    const zm_ens_window *w;
    char cap[3][400]; /* the captions (enswin_captions), alive as long as the report */
} enswin_pictures;

static void enswin_captions(enswin_pictures *e)
{
    char risk[32];
    zm_risk_name(&e->q->ens.risk, risk, sizeof risk);
    snprintf(e->cap[0], sizeof e->cap[0],
             "Duration of each departure's chosen route over the members (P10 to P90 box, P50 "
             "bar, mean circle, worst cross); the line joins the %s durations; the recommended "
             "departure circled",
             risk);
    snprintf(e->cap[1], sizeof e->cap[1],
             "Fuel of each departure's chosen route over the members (P10 to P90 box, P50 bar, "
             "mean circle, worst cross); the line joins the means; the recommended departure "
             "circled");
    snprintf(e->cap[2], sizeof e->cap[2],
             "Share of the members with a seakeeping exceedance on each departure's chosen route "
             "(a warning, danger averted only by slowing or waiting, or no way through); the "
             "dashed line the limit (%.3f); the recommended departure circled",
             e->q->ens.max_exceedance_probability);
}

/* Departure i's chosen candidate, NULL where it was not planned. */
static const zm_ens_candidate *enswin_chosen(const zm_ens_window *w, int i)
{
    const zm_ens_departure *e = &w->ens[i];
    if (w->window.dep[i].rc != ZM_OK || e->chosen < 0 || e->chosen >= e->result.ncandidates)
        return NULL;
    return &e->result.cand[e->chosen];
}

static double finite_or_nan(double v)
{
    return isfinite(v) ? v : (double)NAN;
}

/* The duration's and the fuel's boxes against the departure (the line: the
 * risk measure of the duration, the mean fuel) and the exceedance
 * probability against its limit, the recommended departure circled. */
static int enswin_extra(const cli_report *in, const char *dir, zm_report_image *out,
                        char (*paths)[4352], int max, int *n)
{
    const enswin_pictures *e = in->extra_user;
    const zm_window *win = &e->w->window;
    int nd = win->n;
    double *t = malloc((size_t)nd * 4 * sizeof *t);
    zm_dist_row *box = calloc((size_t)nd * 2, sizeof *box);
    if (!t || !box) {
        free(t);
        free(box);
        fprintf(stderr, "zermelo %s: out of memory\n", in->cmd);
        return EXIT_INTERNAL;
    }
    double *y[3] = {t + nd, t + 2 * nd, t + 3 * nd};
    for (int i = 0; i < nd; i++) {
        const zm_ens_candidate *c = enswin_chosen(e->w, i);
        t[i] = win->dep[i].t_depart_s;
        y[0][i] = c ? finite_or_nan(e->w->ens[i].measure_s / 3600) : (double)NAN;
        y[1][i] = c ? finite_or_nan(c->fuel_kg.mean / 1000) : (double)NAN;
        y[2][i] = c ? e->w->ens[i].p_exceedance : (double)NAN;
        const zm_ens_dist *d[2] = {c ? &c->duration_s : NULL, c ? &c->fuel_kg : NULL};
        for (int k = 0; k < 2; k++) {
            double s = k ? 1000 : 3600;
            box[k * nd + i] = d[k] ? (zm_dist_row){NULL,
                                                   0,
                                                   d[k]->p10 / s,
                                                   d[k]->p50 / s,
                                                   d[k]->p90 / s,
                                                   d[k]->mean / s,
                                                   d[k]->worst / s,
                                                   0}
                                   : (zm_dist_row){NULL, 0, NAN, NAN, NAN, NAN, NAN, 0};
        }
    }
    static const char *const what[3] = {"duration", "fuel", "exceedance"};
    static const char *const ylab[3] = {"passage [h]", "fuel [t]", "P(exceedance)"};
    const char *const cap[3] = {e->cap[0], e->cap[1], e->cap[2]};
    zm_series_plot p[3];
    for (int k = 0; k < 3; k++) {
        p[k] = (zm_series_plot){.n = nd,
                                .t_s = t,
                                .y = y[k],
                                .marked = win->best,
                                .rgb = SERIES_RGB[k],
                                .y_label = ylab[k],
                                .box = k < 2 ? box + k * nd : NULL,
                                .has_limit = k == 2,
                                .y_limit = e->q->ens.max_exceedance_probability};
    }
    int code = draw_series_set(in, dir, "enswin", p, what, cap, out, paths, max, n);
    free(t);
    free(box);
    return code;
}

#define ENSWIN_COLS 11

/* The table of departures: each cell's text and JSON key (the --json
 * document's departures.planned[i], its rounding). */
typedef struct enswin_table {
    zm_report_cell cell[ZM_WINDOW_MAX_DEPARTURES][ENSWIN_COLS];
    char key[ZM_WINDOW_MAX_DEPARTURES][ENSWIN_COLS][96];
    char text[ZM_WINDOW_MAX_DEPARTURES][4][ZM_ERROR_MSG_LEN + 16];
} enswin_table;

static void enswin_row(enswin_table *tb, const zm_ens_window *w, int i)
{
    const zm_ens_candidate *c = enswin_chosen(w, i);
    const zm_ens_departure *e = &w->ens[i];
    static const char *const keys[ENSWIN_COLS] = {"departure",
                                                  "ensemble.chosen",
                                                  "ensemble.duration_h.p10",
                                                  "ensemble.duration_h.p50",
                                                  "ensemble.duration_h.p90",
                                                  "ensemble.measure_h",
                                                  "ensemble.p50_arrival",
                                                  "ensemble.fuel_t.p50",
                                                  "ensemble.fuel_t.p90",
                                                  "ensemble.p_exceedance",
                                                  "ensemble.within_limit"};
    for (int k = 0; k < ENSWIN_COLS; k++)
        snprintf(tb->key[i][k], sizeof tb->key[i][k], "departures.planned.%d.%s", i, keys[k]);
    zm_iso_time_format(w->window.dep[i].t_depart_s, tb->text[i][0], sizeof tb->text[i][0]);
    tb->cell[i][0] = (zm_report_cell){tb->text[i][0], 0, 0, tb->key[i][0]};
    if (!c) {
        snprintf(tb->text[i][1], sizeof tb->text[i][1], "no route: %s", w->window.dep[i].why);
        tb->cell[i][1] = (zm_report_cell){tb->text[i][1], 0, 0, NULL};
        for (int k = 2; k < ENSWIN_COLS; k++)
            tb->cell[i][k] = (zm_report_cell){NULL, NAN, 0, NULL};
        return;
    }
    snprintf(tb->text[i][1], sizeof tb->text[i][1], "%s", c->name);
    zm_iso_time_format(e->p50_arrival_s, tb->text[i][2], sizeof tb->text[i][2]);
    snprintf(tb->text[i][3], sizeof tb->text[i][3], "%s", e->feasible ? "true" : "false");
    const double v[ENSWIN_COLS] = {0,
                                   0,
                                   c->duration_s.p10 / 3600,
                                   c->duration_s.p50 / 3600,
                                   c->duration_s.p90 / 3600,
                                   e->measure_s / 3600,
                                   0,
                                   c->fuel_kg.p50 / 1000,
                                   c->fuel_kg.p90 / 1000,
                                   e->p_exceedance,
                                   0};
    for (int k = 1; k < ENSWIN_COLS; k++) {
        const char *txt = k == 1    ? tb->text[i][1]
                          : k == 6  ? tb->text[i][2]
                          : k == 10 ? tb->text[i][3]
                                    : NULL;
        /* the JSON's null (a value that is not finite) is not compared */
        int finite = txt || isfinite(v[k]);
        tb->cell[i][k] = (zm_report_cell){txt, v[k], k == 9 ? 4 : 3, finite ? tb->key[i][k] : NULL};
    }
}

int cli_enswin_report(const char *cmd, const cli_report_opts *o, const zm_route_request *q,
                      const zm_ship *ship, const zm_ens_window_request *wq, const zm_ens_window *w,
                      const char *json)
{
    const zm_window *win = &w->window;
    if (win->best < 0) {
        fprintf(stderr, "zermelo %s: --report: no report: no departure was planned (%s)\n", cmd,
                win->why);
        return EXIT_UNATTAINABLE;
    }
    report_frame_text *b = malloc(sizeof *b);
    enswin_table *tb = malloc(sizeof *tb);
    if (!b || !tb) {
        free(b);
        free(tb);
        fprintf(stderr, "zermelo %s: out of memory\n", cmd);
        return EXIT_INTERNAL;
    }
    char what[700], a[40], z[40], risk[32];
    zm_iso_time_format(win->n ? win->dep[0].t_depart_s : 0, a, sizeof a);
    zm_iso_time_format(win->n ? win->dep[win->n - 1].t_depart_s : 0, z, sizeof z);
    zm_risk_name(&wq->ens.risk, risk, sizeof risk);
    snprintf(what, sizeof what, "%d departures %s to %s, the ensemble of %d members at each; %s",
             win->n, a, z, wq->ens.nmembers, win->why);
    cli_report rp;
    report_common(&rp, b, cmd, o, q, ship, what);
    for (int i = 0; i < win->n; i++)
        enswin_row(tb, w, i);
    char measure[48];
    snprintf(measure, sizeof measure, "%s [h]", risk);
    const char *const heads[ENSWIN_COLS] = {"Departure (UTC)",   "Chosen route", "P10 [h]",
                                            "P50 [h]",           "P90 [h]",      measure,
                                            "P50 arrival (UTC)", "Fuel P50 [t]", "Fuel P90 [t]",
                                            "P(exceedance)",     "Within limit"};
    char title[160];
    snprintf(title, sizeof title,
             "Departures: the chosen route's duration over the members, the measure the %s", risk);
    zm_report_table t = {title, ENSWIN_COLS, win->n, heads, &tb->cell[0][0], win->best};
    /* the recommended departure's figures, as its row of the JSON has them */
    char lab[3][256], key[3][96];
    static const char *const fk[3] = {"measure_h", "duration_h.p50", "p_exceedance"};
    const zm_ens_candidate *c = enswin_chosen(w, win->best);
    double fv[3] = {w->ens[win->best].measure_s / 3600, c ? c->duration_s.p50 / 3600 : (double)NAN,
                    w->ens[win->best].p_exceedance};
    zm_report_fact f[3];
    for (int k = 0; k < 3; k++) {
        snprintf(lab[k], sizeof lab[k], "recommended departure %s (%s): %s%s",
                 tb->text[win->best][0], c ? c->name : "-",
                 k == 0   ? risk
                 : k == 1 ? "P50"
                          : "probability of an exceedance",
                 k < 2 ? " duration" : "");
        snprintf(key[k], sizeof key[k], "departures.planned.%d.ensemble.%s", win->best, fk[k]);
        f[k] = (zm_report_fact){lab[k], cli_nz(fv[k], k == 2 ? 4 : 3), k == 2 ? "" : "h",
                                k == 2 ? 4 : 3, key[k]};
    }
    const zm_voyage *v[1] = {&win->dep[win->best].voyage};
    static const unsigned rgb[1] = {REC_RGB};
    enswin_pictures e = {.q = wq, .w = w};
    enswin_captions(&e);
    rp.nvoyages = 1;
    rp.voyages = v;
    rp.rgb = rgb;
    rp.nfacts = 3;
    rp.facts = f;
    rp.ntables = 1;
    rp.tables = &t;
    rp.json = json;
    rp.extra = enswin_extra;
    rp.extra_user = &e;
    int code = cli_report_write(&rp);
    free(b);
    free(tb);
    return code;
}
