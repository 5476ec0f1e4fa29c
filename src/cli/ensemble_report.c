/* The voyage report of route --ensemble (every candidate on the control's
 * map frames, the distributions of duration and fuel over the members, the
 * facts of the robust choice) and of route --depart-window (duration, fuel
 * and warnings against the departure, the recommended route's maps and
 * plots), through cli_report_write (report_cli.c).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "zermelo/depart_window.h"
#include "zermelo/ensemble_route.h"

#define REC_RGB 0xd62728u /* the recommended route: the minimum-time red */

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
    report_frame_text *b = malloc(sizeof *b);
    int code = EXIT_OK;
    if (!order || !rgb || !vs || !vp || !b) {
        fprintf(stderr, "zermelo %s: out of memory\n", cmd);
        code = EXIT_INTERNAL;
        goto done;
    }
    int n = route_order(r, order);
    for (int i = 0; i < n; i++) {
        vs[i] = named(&r->cand[order[i]]);
        vp[i] = &vs[i];
        rgb[i] = order[i] == r->chosen ? REC_RGB : zm_draw_route_colour(vs[i].name, i);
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
    free(b);
    return code;
}

/* ---- the departure window ------------------------------------------------ */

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
    static const unsigned col[3] = {0x1f77b4, 0x2ca02c, 0xff7f0e};
    int code = EXIT_OK;
    *n = 0;
    for (int k = 0; k < 3 && *n < max && !code; k++) {
        snprintf(paths[*n], sizeof paths[*n], "%s/window-%s.png", dir, what[k]);
        cli_tmpdir_note(paths[*n]);
        zm_series_plot p = {w->n, t, y[k], w->best, col[k], ylab[k], cap[k]};
        p.title = NULL;
        zm_error err = {0};
        int rc = zm_draw_series(&p, paths[*n], &err);
        if (rc == ZM_EINVAL && !strstr(err.msg, "no finite"))
            code = cli_fail(in->cmd, rc, &err);
        else if (rc && rc != ZM_EINVAL)
            code = cli_fail(in->cmd, rc, &err);
        else if (!rc) {
            out[*n] = (zm_report_image){paths[*n], cap[k]};
            (*n)++;
        }
    }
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
