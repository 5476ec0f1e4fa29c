/* zermelo route --ensemble --depart-window: the ensemble plan (members'
 * optima, candidates replayed, the robust choice) at each departure of the
 * window (zm_ens_depart_window), its table against departure time as text
 * or JSON (key "departures"), and the recommended departure.
 * SPDX-License-Identifier: MIT */
#include "route_enswin.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

static double h(double s)
{
    return s / 3600;
}

static void print_text(const zm_ens_window_request *q, const zm_ens_window *w,
                       const zm_ensemble *ens, int stats)
{
    char a[40], b[40], members[128], risk[32];
    zm_ensemble_members_text(ens, members, sizeof members);
    zm_risk_name(&q->ens.risk, risk, sizeof risk);
    const zm_window *win = &w->window;
    zm_iso_time_format(q->t_first_s, a, sizeof a);
    zm_iso_time_format(q->t_last_s, b, sizeof b);
    printf("departures %s to %s every %.1f h: %d, the ensemble (%d members: %s) at each, its "
           "route chosen by the %s duration with P(exceedance) <= %.3f; departure chosen by %s\n",
           a, b, q->step_s / 3600, win->n, q->ens.nmembers, members, risk,
           q->ens.max_exceedance_probability, zm_window_objective_name(q->objective));
    printf("  %-20s  %-14s  %7s  %7s  %7s  %8s  %-20s  %7s  %7s  %6s\n", "departure", "chosen",
           "P10 h", "P50 h", "P90 h", "measure", "P50 arrival", "fuel P50", "fuel P90", "P(exc)");
    for (int i = 0; i < win->n; i++) {
        const zm_departure *d = &win->dep[i];
        const zm_ens_departure *e = &w->ens[i];
        zm_iso_time_format(d->t_depart_s, a, sizeof a);
        if (d->rc != ZM_OK) {
            printf("  %-20s  no route: %s\n", a, d->why);
            continue;
        }
        const zm_ens_candidate *c = &e->result.cand[e->chosen];
        zm_iso_time_format(e->p50_arrival_s, b, sizeof b);
        printf("%c %-20s  %-14.14s  %7.2f  %7.2f  %7.2f  %8.2f  %-20s  %8.2f  %8.2f  %6.3f%s\n",
               i == win->best ? '*' : ' ', a, c->name, h(c->duration_s.p10), h(c->duration_s.p50),
               h(c->duration_s.p90), h(e->measure_s), b, c->fuel_kg.p50 / 1000,
               c->fuel_kg.p90 / 1000, e->p_exceedance, e->feasible ? "" : "  over the limit");
    }
    printf("(measure: the %s duration in hours of the departure's chosen route over the "
           "members)\n",
           risk);
    if (win->best < 0) {
        printf("recommended: none: %s\n", win->why);
    } else {
        zm_iso_time_format(win->dep[win->best].t_depart_s, a, sizeof a);
        const zm_ens_departure *e = &w->ens[win->best];
        printf("recommended: departure %s on %s: %s\n", a, e->result.cand[e->chosen].name,
               win->why);
    }
    if (stats) {
        struct rusage ru;
        long peak_kb = getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
        printf("window: %d ensembles in %.2f s wall; peak memory %.0f MB\n", win->n, win->wall_s,
               (double)peak_kb / 1024.0);
    }
}

static void json_departure(json_w *j, const zm_ens_window *w, int i)
{
    const zm_departure *d = &w->window.dep[i];
    const zm_ens_departure *e = &w->ens[i];
    char t[40];
    json_obj(j, NULL);
    zm_iso_time_format(d->t_depart_s, t, sizeof t);
    json_str(j, "departure", t);
    json_bool(j, "recommended", i == w->window.best);
    json_bool(j, "planned", d->rc == ZM_OK);
    if (d->rc != ZM_OK) {
        json_str(j, "why", d->why);
        json_obj_end(j);
        return;
    }
    const zm_ens_result *r = &e->result;
    const zm_ens_candidate *c = &r->cand[e->chosen];
    json_obj(j, "ensemble");
    json_int(j, "candidates", r->ncandidates);
    json_str(j, "chosen", c->name);
    json_str(j, "why", r->why);
    cli_ens_json_dist(j, "duration_h", &c->duration_s, 3600);
    cli_ens_json_dist(j, "fuel_t", &c->fuel_kg, 1000);
    cli_ens_json_dist(j, "max_hs_m", &c->max_hs_m, 1);
    json_num(j, "measure_h", e->measure_s / 3600, 3);
    zm_iso_time_format(e->measure_arrival_s, t, sizeof t);
    json_str(j, "measure_arrival", t);
    zm_iso_time_format(e->p50_arrival_s, t, sizeof t);
    json_str(j, "p50_arrival", t);
    json_num(j, "p_warning", c->p_warning, 4);
    json_num(j, "p_averted", c->p_averted, 4);
    json_num(j, "p_blocked", c->p_blocked, 4);
    json_num(j, "p_exceedance", e->p_exceedance, 4);
    json_bool(j, "within_limit", e->feasible);
    json_obj_end(j);
    zm_iso_time_format(d->t_arrive_s, t, sizeof t);
    json_str(j, "planned_arrival", t); /* the chosen route on the control */
    json_num(j, "planned_duration_h", d->duration_s / 3600, 3);
    json_num(j, "planned_fuel_t", d->fuel_kg / 1000, 3);
    json_obj_end(j);
}

static void print_json(FILE *f, const zm_ens_window_request *q, const zm_ens_window *w)
{
    char a[40], risk[32];
    zm_risk_name(&q->ens.risk, risk, sizeof risk);
    const zm_window *win = &w->window;
    json_w j;
    json_begin(&j, f);
    json_obj(&j, NULL);
    json_obj(&j, "departures");
    zm_iso_time_format(q->t_first_s, a, sizeof a);
    json_str(&j, "window_start", a);
    zm_iso_time_format(q->t_last_s, a, sizeof a);
    json_str(&j, "window_end", a);
    json_num(&j, "step_h", q->step_s / 3600, 3);
    json_str(&j, "objective", zm_window_objective_name(q->objective));
    json_int(&j, "members", q->ens.nmembers);
    json_str(&j, "risk", risk);
    json_num(&j, "max_exceedance_probability", q->ens.max_exceedance_probability, 4);
    json_num(&j, "wall_s", win->wall_s, 2);
    json_arr(&j, "planned");
    for (int i = 0; i < win->n; i++)
        json_departure(&j, w, i);
    json_arr_end(&j);
    json_obj(&j, "recommended");
    if (win->best >= 0) {
        zm_iso_time_format(win->dep[win->best].t_depart_s, a, sizeof a);
        json_str(&j, "departure", a);
        json_int(&j, "index", win->best);
    }
    json_bool(&j, "within_limit", w->any_feasible);
    json_str(&j, "why", win->why);
    json_obj_end(&j);
    json_obj_end(&j);
    if (win->best >= 0)
        cli_json_voyage(&j, "route", &win->dep[win->best].voyage, 1);
    json_obj_end(&j);
    json_end(&j);
}

static int run(const cli_ens_args *a, zm_ens_window_request *q, const zm_ensemble *ens)
{
    zm_ens_window w;
    zm_error err = {0};
    int rc = zm_ens_depart_window(q, &w, &err), code = EXIT_OK;
    if (rc)
        return cli_fail(a->cmd, rc, &err);
    for (int i = 0; i < w.window.n; i++)
        snprintf(w.window.dep[i].voyage.ship, sizeof w.window.dep[i].voyage.ship, "%s",
                 a->ship->name);
    int best = w.window.best;
    if (best >= 0 && a->out->count &&
        (rc = zm_write_routes(&w.window.dep[best].voyage, (const char *const *)a->out->values,
                              a->out->count, &err)))
        code = cli_fail(a->cmd, rc, &err);
    if (!code) {
        if (a->json)
            print_json(stdout, q, &w);
        else
            print_text(q, &w, ens, a->stats);
        code = best >= 0 ? EXIT_OK : EXIT_UNATTAINABLE;
    }
    if (!code && a->report) { /* --report (ensemble_report.c): the JSON document embedded */
        char *doc = NULL;
        size_t ndoc = 0;
        FILE *m = open_memstream(&doc, &ndoc);
        if (m) {
            print_json(m, q, &w);
            fclose(m);
            fflush(stdout);
        }
        code = m ? cli_enswin_report(a->cmd, a->report, a->q, a->ship, q, &w, doc) : EXIT_INTERNAL;
        free(doc);
    }
    zm_ens_window_free(&w);
    return code;
}

int cli_route_ensemble_window(const cli_ens_args *a, const cli_window *cw)
{
    zm_ens_window_request q;
    memset(&q, 0, sizeof q);
    q.ens.route = *a->q;
    q.ens.route.progress = NULL;
    q.ens.threads = a->q->threads;
    q.ens.objective = ZM_ENS_ARRIVAL;
    q.ens.refine = a->refine;
    q.t_first_s = cw->first_s;
    q.t_last_s = cw->last_s;
    q.step_s = cw->step_s;
    q.objective = (zm_window_objective)cw->objective;
    int code = cli_ens_parse_choice(a, &q.ens);
    if (code)
        return code;
    const zm_ensemble *ens = a->s->ensemble;
    if (!ens) {
        fprintf(stderr, "zermelo %s: --ensemble: no ensemble was read\n", a->cmd);
        return EXIT_INTERNAL;
    }
    if ((code = cli_ens_check_members(a, ens)))
        return code;
    int n = zm_ensemble_count(ens);
    const zm_forecast **members = malloc((size_t)n * sizeof *members);
    int *numbers = malloc((size_t)n * sizeof *numbers);
    if (members && numbers) {
        for (int k = 0; k < n; k++) {
            members[k] = zm_ensemble_member(ens, k);
            numbers[k] = zm_ensemble_number(ens, k);
        }
        q.ens.nmembers = n;
        q.ens.members = members;
        q.ens.numbers = numbers;
        q.ens.control_member = zm_ensemble_find(ens, 0);
        code = run(a, &q, ens);
    } else {
        fprintf(stderr, "zermelo %s: out of memory\n", a->cmd);
        code = EXIT_INTERNAL;
    }
    free(members);
    free(numbers);
    return code;
}
