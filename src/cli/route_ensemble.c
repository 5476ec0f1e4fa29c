/* zermelo route --ensemble: every member of the forecast files read
 * (zm_ensemble_open) over the voyage's region and corridor, the ensemble
 * router (zermelo/ensemble_route.h), and its table of candidates against
 * the risk measures, as text or JSON (key "ensemble").
 * SPDX-License-Identifier: MIT */
#include "route_ensemble.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "zermelo/ensemble.h"
#include "zermelo/ensemble_route.h"

/* The members zm_surroundings_open read (its request's `ensemble`), their
 * values checked as the control's were. */
int cli_ens_check_members(const cli_ens_args *a, const zm_ensemble *ens)
{
    zm_error err = {0};
    for (int k = 0; k < zm_ensemble_count(ens); k++) {
        int rc = zm_forecast_check_values(zm_ensemble_member(ens, k), &err);
        if (rc)
            return cli_fail(a->cmd, rc, &err);
    }
    if (zm_ensemble_shared(ens))
        fprintf(stderr,
                "zermelo %s: warning: --ensemble: the fields of the deterministic files beside "
                "the members are not used: each member, the control too, is sailed through its "
                "own fields\n",
                a->cmd);
    return EXIT_OK;
}

/* ---- text ---------------------------------------------------------------- */

static void found_by_text(const zm_ens_result *r, const zm_ens_candidate *c, char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = '\0';
    if (c->kind == ZM_ENS_CAND_GREAT_CIRCLE || c->kind == ZM_ENS_CAND_REFINED) {
        snprintf(buf, len, "-");
        return;
    }
    for (int i = 0; i < c->nfound && at + 8 < len; i++)
        at +=
            (size_t)snprintf(buf + at, len - at, "%s%d", i ? "," : "", r->numbers[c->found_by[i]]);
    if (c->nfound == 0)
        snprintf(buf, len, "control");
}

static double h(double s)
{
    return s / 3600;
}

static void print_against(const zm_ens_result *r, int other, const char *what, double scale,
                          const char *unit)
{
    const zm_ens_candidate *c = &r->cand[r->chosen], *o = &r->cand[other];
    if (other == r->chosen) {
        printf("  the recommended route is %s\n", what);
        return;
    }
    char late[48] = "";
    if (r->eta_s > 0)
        snprintf(late, sizeof late, ", P(late) %+.3f", cli_nz(c->p_late - o->p_late, 3));
    printf("  against %s (%s): mean %+.2f %s, P%.0f %+.2f %s, CVaR(%.2f) %+.2f %s, P(exceedance) "
           "%+.3f%s\n",
           what, o->name, cli_nz((c->m_mean - o->m_mean) / scale, 2), unit, 100 * r->pct_level,
           cli_nz((c->m_pct - o->m_pct) / scale, 2), unit, r->cvar_level,
           cli_nz((c->m_cvar - o->m_cvar) / scale, 2), unit,
           cli_nz(c->p_exceedance - o->p_exceedance, 3), late);
}

/* --objective fuel: the header and the table of the fuel by the deadline. */
static void print_fuel_table(const zm_ens_request *q, const zm_ens_result *r, const char *members,
                             const char *risk)
{
    char eta[40];
    zm_iso_time_format(q->eta_s, eta, sizeof eta);
    printf("ensemble: %d members (%s), %d candidates, least fuel by %s; recommended by the %s "
           "fuel among those with P(exceedance) <= %.3f and P(late) <= %.3f\n",
           r->nmembers, members, r->ncandidates, eta, risk, q->max_exceedance_probability,
           q->max_late_probability);
    printf("%-16s %-12s %8s %8s %8s %8s %8s %8s %8s %7s %6s %6s %6s %6s %6s\n", "candidate",
           "found by", "P10 t", "P50 t", "P90 t", "mean t", "worst t", "CVaR t", "P90 h", "Hs P90",
           "P(wrn)", "P(avt)", "P(blk)", "P(exc)", "P(lat)");
    for (int c = 0; c < r->ncandidates; c++) {
        const zm_ens_candidate *k = &r->cand[c];
        char by[64];
        found_by_text(r, k, by, sizeof by);
        const zm_ens_dist *f = &k->fuel_kg;
        printf("%-16.16s %-12.12s %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %7.2f %6.3f %6.3f "
               "%6.3f %6.3f %6.3f%s\n",
               k->name, by, f->p10 / 1000, f->p50 / 1000, f->p90 / 1000, f->mean / 1000,
               f->worst / 1000, k->m_cvar / 1000, h(k->duration_s.p90), k->max_hs_m.p90,
               k->p_warning, k->p_averted, k->p_blocked, k->p_exceedance, k->p_late,
               c == r->chosen ? "  <- recommended" : "");
    }
    int gc_by = r->great_circle >= 0 && r->cand[r->great_circle].setting;
    printf("(each candidate sailed at its planned engine settings leg by leg; the great circle %s; "
           "P(lat): arriving after the deadline or not at all)\n",
           gc_by ? "at the constant setting that makes the deadline on the control"
                 : "at the engine setting (no constant setting makes the deadline on the control)");
}

static void print_text(const cli_ens_args *a, const zm_ens_request *q, const zm_ens_result *r,
                       const zm_ensemble *ens)
{
    char members[128], risk[32];
    zm_ensemble_members_text(ens, members, sizeof members);
    zm_risk_name(&q->risk, risk, sizeof risk);
    int fuel = q->objective != ZM_ENS_ARRIVAL;
    double scale = fuel ? 1000 : 3600;
    const char *unit = fuel ? "t" : "h";
    if (q->objective == ZM_ENS_MIN_FUEL)
        print_fuel_table(q, r, members, risk);
    else {
        printf(
            "ensemble: %d members (%s), %d candidates; recommended by the %s %s among those with "
            "P(exceedance) <= %.3f\n",
            r->nmembers, members, r->ncandidates, risk, fuel ? "fuel" : "duration",
            q->max_exceedance_probability);
        printf("%-16s %-12s %8s %8s %8s %8s %8s %10s %8s %7s %6s %6s %6s %6s\n", "candidate",
               "found by", "P10 h", "P50 h", "P90 h", "mean h", "worst h",
               fuel ? "CVaR t" : "CVaR h", "fuel t", "Hs P90", "P(wrn)", "P(avt)", "P(blk)",
               "P(exc)");
        for (int c = 0; c < r->ncandidates; c++) {
            const zm_ens_candidate *k = &r->cand[c];
            char by[64];
            found_by_text(r, k, by, sizeof by);
            const zm_ens_dist *d = &k->duration_s;
            printf("%-16.16s %-12.12s %8.2f %8.2f %8.2f %8.2f %8.2f %10.2f %8.2f %7.2f %6.3f %6.3f "
                   "%6.3f %6.3f%s\n",
                   k->name, by, h(d->p10), h(d->p50), h(d->p90), h(d->mean), h(d->worst),
                   k->m_cvar / scale, k->fuel_kg.mean / 1000, k->max_hs_m.p90, k->p_warning,
                   k->p_averted, k->p_blocked, k->p_exceedance,
                   c == r->chosen ? "  <- recommended" : "");
        }
    }
    printf("(CVaR at %.2f; P(wrn): a leg at a seakeeping warning; P(avt): danger averted only by "
           "slowing or waiting; P(blk): no way through; P(exc): any of them)\n",
           r->cvar_level);
    if (r->refined >= 0)
        printf("refinement over all members at once: %s %.3f %s before (the best candidate), "
               "%.3f %s after (%+.3f %s), %ld evaluations, %.2f s\n",
               risk, r->refine_before / scale, unit, r->refine_after / scale, unit,
               cli_nz((r->refine_after - r->refine_before) / scale, 3), unit, r->refine_evaluations,
               r->refine_wall_s);
    printf("recommended: %s: %s\n", r->cand[r->chosen].name, r->why);
    if (r->control >= 0)
        print_against(r, r->control, "the control's route", scale, unit);
    if (r->great_circle >= 0)
        print_against(r, r->great_circle, "the great circle", scale, unit);
    for (int k = 0; k < r->nmembers; k++)
        if (r->member_candidate[k] < 0)
            printf("  member %d has no route: %s\n", r->numbers[k], r->member_error[k]);
    if (a->stats) {
        struct rusage ru;
        long peak_kb = getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
        printf("ensemble: plans %.2f s, replays %.2f s wall on %d threads; peak memory %.0f MB\n",
               r->plan_wall_s, r->replay_wall_s, r->threads, (double)peak_kb / 1024.0);
    }
}

/* ---- JSON ---------------------------------------------------------------- */

void cli_ens_json_dist(json_w *j, const char *key, const zm_ens_dist *d, double scale)
{
    json_obj(j, key);
    json_num(j, "p10", d->p10 / scale, 3);
    json_num(j, "p50", d->p50 / scale, 3);
    json_num(j, "p90", d->p90 / scale, 3);
    json_num(j, "mean", d->mean / scale, 3);
    json_num(j, "worst", d->worst / scale, 3);
    json_obj_end(j);
}

static void json_measures(json_w *j, const char *key, const zm_ens_result *r,
                          const zm_ens_candidate *c, const zm_ens_candidate *o, double scale)
{
    char p[16], cv[24];
    snprintf(p, sizeof p, "p%.0f", 100 * r->pct_level);
    snprintf(cv, sizeof cv, "cvar_%.2f", r->cvar_level);
    json_obj(j, key);
    json_num(j, "mean", (c->m_mean - (o ? o->m_mean : 0)) / scale, 3);
    json_num(j, p, (c->m_pct - (o ? o->m_pct : 0)) / scale, 3);
    json_num(j, cv, (c->m_cvar - (o ? o->m_cvar : 0)) / scale, 3);
    json_num(j, "p_exceedance", c->p_exceedance - (o ? o->p_exceedance : 0), 4);
    if (r->eta_s > 0)
        json_num(j, "p_late", c->p_late - (o ? o->p_late : 0), 4);
    json_obj_end(j);
}

static void json_candidate(json_w *j, const zm_ens_request *q, const zm_ens_result *r,
                           const zm_ens_candidate *c, double scale)
{
    static const char *kinds[] = {"control", "member", "great_circle", "refined"};
    json_obj(j, NULL);
    json_str(j, "name", c->name);
    json_str(j, "kind", kinds[c->kind]);
    json_arr(j, "found_by");
    for (int i = 0; i < c->nfound; i++)
        json_int(j, NULL, r->numbers[c->found_by[i]]);
    json_arr_end(j);
    json_bool(j, "by_control", c->by_control);
    json_num(j, "planned_distance_nm",
             c->planned.nlegs ? c->planned.distance_m / ZM_NMILE_M : (double)NAN, 2);
    cli_ens_json_dist(j, "duration_h", &c->duration_s, 3600);
    cli_ens_json_dist(j, "fuel_t", &c->fuel_kg, 1000);
    cli_ens_json_dist(j, "max_hs_m", &c->max_hs_m, 1);
    cli_ens_json_dist(j, "max_wind_mps", &c->max_wind_mps, 1);
    json_num(j, "p_warning", c->p_warning, 4);
    json_num(j, "p_averted", c->p_averted, 4);
    json_num(j, "p_blocked", c->p_blocked, 4);
    json_num(j, "p_exceedance", c->p_exceedance, 4);
    if (r->eta_s > 0) {
        json_num(j, "p_late", c->p_late, 4);
        json_num(j, "p_late_or_exceedance", c->p_late_or_exceedance, 4);
        if (c->has_fitted)
            json_num(j, "fitted_setting_fraction",
                     c->fitted.value / zm_leg_evaluator_config(q->route.ev)->settings[0].value, 4);
    }
    json_measures(j, "measures", r, c, NULL, scale);
    json_num(j, "measure", c->measure / scale, 3);
    json_bool(j, "feasible", c->feasible);
    json_obj_end(j);
}

static void print_json(FILE *f, const zm_ens_request *q, const zm_ens_result *r,
                       const zm_ensemble *ens)
{
    int fuel = q->objective != ZM_ENS_ARRIVAL;
    double scale = fuel ? 1000 : 3600;
    char risk[32];
    zm_risk_name(&q->risk, risk, sizeof risk);
    json_w j;
    json_begin(&j, f);
    json_obj(&j, NULL);
    json_obj(&j, "ensemble");
    json_str(&j, "objective", fuel ? "fuel_t" : "duration_h");
    json_str(&j, "risk", risk);
    json_num(&j, "max_exceedance_probability", q->max_exceedance_probability, 4);
    if (q->objective == ZM_ENS_MIN_FUEL) { /* least fuel by the deadline */
        char t[40];
        zm_iso_time_format(q->eta_s, t, sizeof t);
        json_str(&j, "deadline", t);
        json_num(&j, "max_late_probability", q->max_late_probability, 4);
    } else
        json_num(&j, "deadline", (double)NAN, 0); /* null: no deadline */
    json_str(&j, "plan",
             q->objective == ZM_ENS_MIN_FUEL ? "least fuel by the deadline" : "minimum time");
    /* the report's routes (ensemble_report.c), before the candidates: a name's
     * voyage figures are found first */
    cli_ensemble_routes_json(&j, r);
    json_arr(&j, "members");
    for (int k = 0; k < r->nmembers; k++) {
        json_obj(&j, NULL);
        json_int(&j, "number", r->numbers[k]);
        json_str(&j, "kind", zm_ensemble_kind(r->numbers[k]));
        int c = r->member_candidate[k];
        if (c >= 0) {
            json_str(&j, "optimum", r->cand[c].name);
            json_num(&j, "planned_duration_h", (r->cand[c].replay[k].duration_s) / 3600, 3);
        } else {
            json_str(&j, "blocked", r->member_error[k]);
        }
        json_obj_end(&j);
    }
    json_arr_end(&j);
    json_int(&j, "stated_size", zm_ensemble_stated_size(ens));
    json_arr(&j, "candidates");
    for (int c = 0; c < r->ncandidates; c++)
        json_candidate(&j, q, r, &r->cand[c], scale);
    json_arr_end(&j);
    const zm_ens_candidate *ch = &r->cand[r->chosen];
    json_obj(&j, "chosen");
    json_str(&j, "name", ch->name);
    json_int(&j, "candidate", r->chosen);
    json_str(&j, "why", r->why);
    json_bool(&j, "within_limit", r->any_feasible);
    if (ch->planned.nlegs) { /* the route --out writes, as planned */
        char t[40];
        zm_iso_time_format(ch->planned.t_arrive_s, t, sizeof t);
        json_str(&j, "planned_arrival", t);
        json_num(&j, "planned_duration_h", (ch->planned.t_arrive_s - ch->planned.t_depart_s) / 3600,
                 3);
        json_num(&j, "planned_fuel_t", ch->planned.fuel_kg / 1000, 3);
        json_num(&j, "planned_distance_nm", ch->planned.distance_m / ZM_NMILE_M, 2);
    }
    if (r->control >= 0)
        json_measures(&j, "against_control", r, ch, &r->cand[r->control], scale);
    if (r->great_circle >= 0)
        json_measures(&j, "against_great_circle", r, ch, &r->cand[r->great_circle], scale);
    json_obj_end(&j);
    if (r->refined >= 0) {
        json_obj(&j, "refinement");
        json_num(&j, "before", r->refine_before / scale, 4);
        json_num(&j, "after", r->refine_after / scale, 4);
        json_int(&j, "evaluations", r->refine_evaluations);
        json_num(&j, "wall_s", r->refine_wall_s, 3);
        json_obj_end(&j);
    }
    json_obj(&j, "timing");
    json_num(&j, "plan_wall_s", r->plan_wall_s, 3);
    json_num(&j, "replay_wall_s", r->replay_wall_s, 3);
    json_int(&j, "threads", r->threads);
    json_obj_end(&j);
    json_obj_end(&j);
    json_obj_end(&j);
    json_end(&j);
}

/* ---- the command --------------------------------------------------------- */

/* --risk and --max-exceedance-probability into q. */
static int parse_choice(const char *cmd, const char *risk, const char *max_exceedance,
                        zm_ens_request *q)
{
    zm_error err = {0};
    if (zm_risk_parse(risk ? risk : "mean", &q->risk, &err)) {
        fprintf(stderr, "zermelo %s: --risk: %s\n", cmd, err.msg);
        return EXIT_USAGE;
    }
    q->max_exceedance_probability = 0.05;
    if (max_exceedance) {
        int rc = cli_number(cmd, "max-exceedance-probability", max_exceedance,
                            &q->max_exceedance_probability);
        if (rc)
            return rc;
        if (!(q->max_exceedance_probability >= 0 && q->max_exceedance_probability <= 1)) {
            fprintf(stderr, "zermelo %s: --max-exceedance-probability must lie in 0-1, got %s\n",
                    cmd, max_exceedance);
            return EXIT_USAGE;
        }
    }
    return EXIT_OK;
}

int cli_ens_parse_choice(const cli_ens_args *a, zm_ens_request *q)
{
    return parse_choice(a->cmd, a->risk, a->max_exceedance, q);
}

/* --max-late-probability into q (default 0.1). */
static int parse_late(const char *cmd, const char *max_late, zm_ens_request *q)
{
    q->max_late_probability = 0.1;
    if (!max_late)
        return EXIT_OK;
    int rc = cli_number(cmd, "max-late-probability", max_late, &q->max_late_probability);
    if (rc)
        return rc;
    if (!(q->max_late_probability >= 0 && q->max_late_probability <= 1)) {
        fprintf(stderr, "zermelo %s: --max-late-probability must lie in 0-1, got %s\n", cmd,
                max_late);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

int cli_ensemble_options(const char *cmd, int ensemble, int other_mode, int fuel, const char *risk,
                         const char *max_exceedance, const char *max_late, const cli_window *w)
{
    if (!ensemble && (risk || max_exceedance || max_late)) {
        fprintf(stderr, "zermelo %s: --%s goes with --ensemble\n", cmd,
                risk             ? "risk"
                : max_exceedance ? "max-exceedance-probability"
                                 : "max-late-probability");
        return EXIT_USAGE;
    }
    if (ensemble && other_mode) {
        fprintf(stderr,
                "zermelo %s: --ensemble plans minimum time or least fuel by a deadline by the "
                "grid search (route --objective time|fuel --method graph)\n",
                cmd);
        return EXIT_USAGE;
    }
    if (max_late && !fuel) {
        fprintf(stderr,
                "zermelo %s: --max-late-probability goes with --ensemble --objective fuel "
                "--eta T (the deadline it is late for)\n",
                cmd);
        return EXIT_USAGE;
    }
    if (ensemble && w && w->on && w->objective == ZM_WINDOW_FUEL) {
        fprintf(stderr,
                "zermelo %s: --ensemble --depart-window: the window objective is arrival, "
                "duration or risk (the ensemble plans minimum time)\n",
                cmd);
        return EXIT_USAGE;
    }
    zm_ens_request q;
    int code = ensemble ? parse_choice(cmd, risk, max_exceedance, &q) : EXIT_OK;
    return code ? code : parse_late(cmd, max_late, &q);
}

static int run_ensemble(const cli_ens_args *a, zm_ens_request *q, const zm_ensemble *ens)
{
    int n = zm_ensemble_count(ens);
    const zm_forecast **members = malloc((size_t)n * sizeof *members);
    int *numbers = malloc((size_t)n * sizeof *numbers);
    if (!members || !numbers) {
        free(members);
        free(numbers);
        fprintf(stderr, "zermelo %s: out of memory\n", a->cmd);
        return EXIT_INTERNAL;
    }
    for (int k = 0; k < n; k++) {
        members[k] = zm_ensemble_member(ens, k);
        numbers[k] = zm_ensemble_number(ens, k);
    }
    q->nmembers = n;
    q->members = members;
    q->numbers = numbers;
    q->control_member = zm_ensemble_find(ens, 0);
    zm_ens_result r;
    zm_error err = {0};
    int rc = zm_ensemble_route(q, &r, &err), code = EXIT_OK;
    free(members);
    free(numbers);
    if (rc)
        return cli_fail(a->cmd, rc, &err);
    const zm_voyage *best = &r.cand[r.chosen].planned;
    if (a->out->count && best->nlegs == 0) {
        fprintf(stderr,
                "zermelo %s: --out: the recommended route (%s) is blocked on the control "
                "forecast: no voyage to write\n",
                a->cmd, r.cand[r.chosen].name);
        code = EXIT_UNATTAINABLE;
    } else if (a->out->count) {
        zm_voyage v = *best;
        snprintf(v.ship, sizeof v.ship, "%s", a->ship->name);
        if ((rc = zm_write_routes(&v, (const char *const *)a->out->values, a->out->count, &err)))
            code = cli_fail(a->cmd, rc, &err);
    }
    if (!code) {
        if (a->json)
            print_json(stdout, q, &r, ens);
        else
            print_text(a, q, &r, ens);
    }
    if (!code && a->report) { /* --report: the JSON document embedded */
        char *doc = NULL;
        size_t ndoc = 0;
        FILE *m = open_memstream(&doc, &ndoc);
        if (m) {
            print_json(m, q, &r, ens);
            fclose(m);
            fflush(stdout);
        }
        code = m ? cli_ensemble_report(a->cmd, a->report, a->q, a->ship, &r,
                                       q->objective != ZM_ENS_ARRIVAL, doc)
                 : EXIT_INTERNAL;
        free(doc);
    }
    zm_ens_result_free(&r);
    return code;
}

int cli_route_ensemble(const cli_ens_args *a)
{
    zm_ens_request q;
    memset(&q, 0, sizeof q);
    q.route = *a->q;
    q.route.progress = NULL;
    q.threads = a->q->threads;
    q.objective = a->fuel ? ZM_ENS_MIN_FUEL : ZM_ENS_ARRIVAL;
    q.eta_s = a->fuel ? a->eta_s : 0;
    q.refine = a->refine;
    int code = parse_choice(a->cmd, a->risk, a->max_exceedance, &q);
    if (!code)
        code = parse_late(a->cmd, a->max_late, &q);
    if (code)
        return code;
    const zm_ensemble *ens = a->s->ensemble;
    if (!ens) {
        fprintf(stderr, "zermelo %s: --ensemble: no ensemble was read\n", a->cmd);
        return EXIT_INTERNAL;
    }
    if ((code = cli_ens_check_members(a, ens)))
        return code;
    return run_ensemble(a, &q, ens);
}
