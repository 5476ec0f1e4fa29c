/* Ensemble routing (include/zermelo/ensemble_route.h): each member's (and
 * the control's) minimum-time route (or least fuel by a deadline) planned
 * in parallel over the members,
 * the candidates merged, every candidate replayed through every member,
 * their distributions, and the robust choice.
 * SPDX-License-Identifier: MIT */
#include "zermelo/ensemble_route.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "zermelo/ensemble.h"
#include "zermelo/types.h"
#include "ens_internal.h"

static double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---- the candidates ------------------------------------------------------ */

/* A planned route's track into k: its legs' starts and the last end, each
 * segment one leg (leg_m beyond any segment). */
static int track_of(const zm_voyage *v, zm_ens_candidate *k, zm_error *err)
{
    k->n = v->nlegs + 1;
    k->lat_deg = malloc((size_t)k->n * sizeof *k->lat_deg);
    k->lon_deg = malloc((size_t)k->n * sizeof *k->lon_deg);
    if (!k->lat_deg || !k->lon_deg)
        return zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
    for (int i = 0; i < v->nlegs; i++) {
        k->lat_deg[i] = v->legs[i].lat_start_deg;
        k->lon_deg[i] = v->legs[i].lon_start_deg;
    }
    k->lat_deg[v->nlegs] = v->legs[v->nlegs - 1].lat_end_deg;
    k->lon_deg[v->nlegs] = v->legs[v->nlegs - 1].lon_end_deg;
    k->leg_m = 1e12;
    return ZM_OK;
}

/* The same track (minimum fuel, `voyage`: the same legs' times and fuel
 * too, so the same settings: a track planned at other settings on another
 * member stays a candidate of its own). */
static int same_track(const zm_voyage *a, const zm_voyage *b, int voyage)
{
    if (a->nlegs != b->nlegs)
        return 0;
    for (int i = 0; i < a->nlegs; i++) {
        const zm_leg *p = &a->legs[i], *q = &b->legs[i];
        if (p->lat_start_deg != q->lat_start_deg || p->lon_start_deg != q->lon_start_deg ||
            p->lat_end_deg != q->lat_end_deg || p->lon_end_deg != q->lon_end_deg)
            return 0;
        if (voyage && (p->t_end_s != q->t_end_s || p->fuel_kg != q->fuel_kg))
            return 0;
    }
    return 1;
}

static zm_ens_candidate *new_candidate(zm_ens_result *r, int nmembers, zm_error *err)
{
    zm_ens_candidate *c = realloc(r->cand, (size_t)(r->ncandidates + 1) * sizeof *c);
    if (!c) {
        zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
        return NULL;
    }
    r->cand = c;
    c = &r->cand[r->ncandidates];
    memset(c, 0, sizeof *c);
    c->found_by = calloc((size_t)nmembers, sizeof *c->found_by);
    c->replay = calloc((size_t)nmembers, sizeof *c->replay);
    if (!c->found_by || !c->replay) {
        free(c->found_by);
        free(c->replay);
        zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
        return NULL;
    }
    r->ncandidates++;
    return c;
}

/* Candidate of the planned route of job j (the control's: j == nmembers
 * or the control member): a new one, or the identical one found before.
 * plan[j] is moved into a new candidate. */
static int add_planned(zm_ens_result *r, const zm_ens_request *q, zm_voyage *plan, int j,
                       int is_control, zm_error *err)
{
    int n = q->nmembers, fuel = q->objective == ZM_ENS_MIN_FUEL;
    for (int c = 0; c < r->ncandidates; c++) {
        zm_ens_candidate *k = &r->cand[c];
        if (k->kind == ZM_ENS_CAND_GREAT_CIRCLE || !same_track(&k->planned, plan, fuel))
            continue;
        if (j < n) {
            k->found_by[k->nfound++] = j;
            r->member_candidate[j] = c;
        }
        k->by_control |= is_control;
        zm_voyage_free(plan);
        return ZM_OK;
    }
    zm_ens_candidate *k = new_candidate(r, n, err);
    if (!k)
        return ZM_ENOMEM;
    k->kind = is_control ? ZM_ENS_CAND_CONTROL : ZM_ENS_CAND_MEMBER;
    k->by_control = is_control;
    if (is_control)
        snprintf(k->name, sizeof k->name, "control");
    else
        snprintf(k->name, sizeof k->name, "member %d", r->numbers[j]);
    if (j < n) {
        k->found_by[k->nfound++] = j;
        r->member_candidate[j] = r->ncandidates - 1;
    }
    if (is_control)
        r->control = r->ncandidates - 1;
    k->planned = *plan;
    memset(plan, 0, sizeof *plan);
    return track_of(&k->planned, k, err);
}

/* ZM_ENS_MIN_FUEL: the planned candidates' setting schedules, each
 * recovered on the evaluator that planned it (the control's for the
 * control's route), in parallel over the candidates (each may build an
 * evaluator for its fitted value). */
static int schedules(const zm_ens_request *q, const zm_leg_evaluator *const *use, int cj,
                     zm_ens_result *r, zm_error *err)
{
    int nc = r->ncandidates, rc = ZM_OK;
    int *rcs = calloc((size_t)nc, sizeof *rcs);
    zm_error *errs = calloc((size_t)nc, sizeof *errs);
    if (!rcs || !errs)
        rc = zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
#pragma omp parallel for schedule(dynamic, 1) num_threads(r->threads) if (!rc)
    for (int c = 0; c < nc; c++) {
        zm_ens_candidate *k = &r->cand[c];
        const zm_leg_evaluator *evp = k->by_control ? use[cj] : use[k->found_by[0]];
        rcs[c] = zm_ens_schedule_of(q->route.ev, evp, &k->planned, k, &errs[c]);
    }
    for (int c = 0; c < nc && !rc; c++)
        if ((rc = rcs[c]))
            zm_error_set(err, rc, "%s: %s", r->cand[c].name, errs[c].msg);
    free(rcs);
    free(errs);
    return rc;
}

/* ZM_ENS_MIN_FUEL: the great circle at the constant setting that makes the
 * deadline on the control (zm_route_baseline_by: the lowest of the
 * evaluator's settings on time, or the value between two that arrives
 * within 0.25 % of the duration before it), its track the legs of that
 * voyage. 0 with *done 0 when no constant setting makes it (then the
 * great circle at setting 0, as for minimum time). */
static int great_circle_by(zm_ens_result *r, const zm_ens_request *q, int *done, zm_error *err)
{
    zm_voyage v;
    zm_engine_setting used;
    int fitted = 0;
    zm_error e = {0};
    *done = 0;
    if (zm_route_baseline_by(&q->route, ZM_BASELINE_GREAT_CIRCLE, q->eta_s, 10 * ZM_NMILE_M, &v,
                             &used, &fitted, &e) != ZM_OK)
        return ZM_OK;
    zm_ens_candidate *k = new_candidate(r, q->nmembers, err);
    if (!k) {
        zm_voyage_free(&v);
        return ZM_ENOMEM;
    }
    *done = 1;
    k->kind = ZM_ENS_CAND_GREAT_CIRCLE;
    snprintf(k->name, sizeof k->name, "great circle");
    r->great_circle = r->ncandidates - 1;
    k->planned = v;
    int rc = track_of(&k->planned, k, err);
    if (!rc && !(k->setting = malloc((size_t)k->n * sizeof *k->setting)))
        rc = zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
    if (rc)
        return rc;
    int s = ZM_ENS_FITTED;
    const zm_leg_config *cfg = zm_leg_evaluator_config(q->route.ev);
    for (int i = 0; i < cfg->nsettings && !fitted; i++)
        if (cfg->settings[i].mode == used.mode && cfg->settings[i].value == used.value) {
            s = i;
            break;
        }
    if (s == ZM_ENS_FITTED && (rc = zm_ens_fitted_build(q->route.ev, &used, k, err)))
        return rc;
    for (int i = 0; i + 1 < k->n; i++)
        k->setting[i] = s;
    return ZM_OK;
}

/* The great circle's track (clear of land) as the router's baseline makes
 * it, in legs of 10 nm, planned on the control. */
static int add_great_circle(zm_ens_result *r, const zm_ens_request *q, zm_error *err)
{
    if (q->objective == ZM_ENS_MIN_FUEL) {
        int done, rc = great_circle_by(r, q, &done, err);
        if (rc || done)
            return rc;
    }
    zm_baseline_path p;
    zm_error e = {0};
    if (zm_route_baseline_path(&q->route, ZM_BASELINE_GREAT_CIRCLE, 10 * ZM_NMILE_M, &p, &e) !=
        ZM_OK)
        return ZM_OK; /* no track: no candidate (great_circle stays -1) */
    zm_ens_candidate *k = new_candidate(r, q->nmembers, err);
    if (!k) {
        zm_baseline_path_free(&p);
        return ZM_ENOMEM;
    }
    k->kind = ZM_ENS_CAND_GREAT_CIRCLE;
    snprintf(k->name, sizeof k->name, "great circle");
    k->n = p.n;
    k->lat_deg = p.lat_deg;
    k->lon_deg = p.lon_deg;
    k->leg_m = p.leg_m;
    p.lat_deg = p.lon_deg = NULL;
    zm_baseline_path_free(&p);
    r->great_circle = r->ncandidates - 1;
    /* as planned on the control (may be blocked: then no planned voyage) */
    zm_voyage v;
    if (zm_route_polyline(q->route.ev, k->lat_deg, k->lon_deg, k->n, q->route.t_depart_s, 0,
                          k->leg_m, q->route.max_wait_s, "great circle", &v, &e) == ZM_OK)
        k->planned = v;
    return ZM_OK;
}

/* ---- planning and replaying, parallel over the members ------------------ */

static int check_request(const zm_ens_request *q, zm_error *err)
{
    if (!q->route.ev)
        return zm_error_set(err, ZM_EINVAL, "ensemble route: no evaluator (route.ev)");
    if (q->nmembers < 1 || q->nmembers > ZM_MAX_MEMBERS || !q->members)
        return zm_error_set(err, ZM_EINVAL, "ensemble route: between 1 and %d members, got %d",
                            ZM_MAX_MEMBERS, q->nmembers);
    if (q->control_member < -1 || q->control_member >= q->nmembers)
        return zm_error_set(err, ZM_EINVAL, "ensemble route: control member %d out of range",
                            q->control_member);
    if (!(q->max_exceedance_probability >= 0 && q->max_exceedance_probability <= 1))
        return zm_error_set(err, ZM_EINVAL,
                            "ensemble route: the exceedance probability limit must lie in "
                            "[0, 1], got %g",
                            q->max_exceedance_probability);
    const zm_risk *k = &q->risk;
    if ((k->kind == ZM_RISK_PERCENTILE && !(k->level > 0 && k->level < 1)) ||
        (k->kind == ZM_RISK_CVAR && !(k->level >= 0 && k->level < 1)))
        return zm_error_set(err, ZM_EINVAL, "ensemble route: risk level %g out of range", k->level);
    if (q->objective == ZM_ENS_MIN_FUEL) {
        if (!(q->eta_s > q->route.t_depart_s))
            return zm_error_set(
                err, ZM_EINVAL,
                "ensemble route: the arrival deadline must lie after the departure");
        if (!(q->max_late_probability >= 0 && q->max_late_probability <= 1))
            return zm_error_set(err, ZM_EINVAL,
                                "ensemble route: the late probability limit must lie in [0, 1], "
                                "got %g",
                                q->max_late_probability);
        if (q->refine)
            return zm_error_set(err, ZM_EINVAL,
                                "ensemble route: the scenario refinement is for minimum time "
                                "(it sails the bent track at the engine setting)");
    }
    return ZM_OK;
}

/* Every member's optimum (jobs 0..n-1) and the control's (job n, when it
 * is not a member), each search on one thread. */
static void plan_all(const zm_ens_request *q, const zm_leg_evaluator *const *ev, int njobs,
                     zm_voyage *plan, int *rcs, zm_error *errs, int threads)
{
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int j = 0; j < njobs; j++) {
        zm_route_request rq = q->route;
        rq.ev = ev[j];
        rq.threads = 1;
        rq.progress = NULL;
        zm_route_stats st;
        memset(&errs[j], 0, sizeof errs[j]);
        rcs[j] = q->objective == ZM_ENS_MIN_FUEL
                     ? zm_route_min_fuel(&rq, q->eta_s, &plan[j], &st, &errs[j])
                     : zm_route_min_time(&rq, &plan[j], &st, &errs[j]);
    }
}

/* Every candidate through every member. */
static int replay_all(const zm_ens_request *q, const zm_leg_evaluator *const *ev, zm_ens_result *r,
                      int threads, zm_error *err)
{
    int n = q->nmembers, nc = r->ncandidates;
    int *rcs = calloc((size_t)n, sizeof *rcs);
    zm_error *errs = calloc((size_t)n, sizeof *errs);
    if (!rcs || !errs) {
        free(rcs);
        free(errs);
        return zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int k = 0; k < n; k++)
        for (int c = 0; c < nc && !rcs[k]; c++) {
            const zm_ens_candidate *cd = &r->cand[c];
            if (cd->setting) { /* at its planned settings */
                zm_leg_evaluator *fev = NULL;
                if (cd->fitted_ev)
                    rcs[k] = zm_leg_evaluator_share(
                        cd->fitted_ev, zm_leg_evaluator_config(ev[k])->forecast, &fev, &errs[k]);
                if (!rcs[k])
                    rcs[k] = zm_ens_sail_schedule(ev[k], fev, cd, q->route.t_depart_s,
                                                  q->route.max_wait_s, q->route.wait_step_s,
                                                  &r->cand[c].replay[k], NULL, &errs[k]);
                zm_leg_evaluator_destroy(fev);
                continue;
            }
            const zm_ens_track t = {cd->n, cd->lat_deg, cd->lon_deg, cd->leg_m};
            rcs[k] = zm_ens_sail(ev[k], &t, q->route.t_depart_s, q->route.max_wait_s,
                                 &r->cand[c].replay[k], NULL, &errs[k]);
        }
    int rc = ZM_OK;
    for (int k = 0; k < n && !rc; k++)
        if ((rc = rcs[k]))
            zm_error_set(err, rc, "member %d: %s", r->numbers[k], errs[k].msg);
    free(rcs);
    free(errs);
    return rc;
}

/* ---- distributions and the choice --------------------------------------- */

void zm_ens_summarise(const zm_ens_request *q, const zm_ens_result *r, zm_ens_candidate *c)
{
    int n = q->nmembers;
    double *x = malloc((size_t)n * 4 * sizeof *x);
    if (!x)
        return;
    double *d = x, *f = x + n, *h = x + 2 * n, *w = x + 3 * n;
    int warn = 0, avert = 0, blocked = 0, exceed = 0, late = 0, fail = 0;
    int deadline = q->objective == ZM_ENS_MIN_FUEL;
    for (int k = 0; k < n; k++) {
        const zm_ens_replay *p = &c->replay[k];
        /* late: arriving after the deadline, or never */
        int lt = deadline && (p->blocked || q->route.t_depart_s + p->duration_s > q->eta_s);
        late += lt;
        fail += lt || zm_ens_replay_exceeds(p);
        d[k] = p->duration_s;
        f[k] = p->fuel_kg;
        h[k] = p->max_hs_m;
        w[k] = p->max_wind_mps;
        warn += p->warning;
        avert += p->averted;
        blocked += p->blocked;
        exceed += zm_ens_replay_exceeds(p);
    }
    zm_ens_dist_of(d, n, &c->duration_s);
    zm_ens_dist_of(f, n, &c->fuel_kg);
    zm_ens_dist_of(h, n, &c->max_hs_m);
    zm_ens_dist_of(w, n, &c->max_wind_mps);
    c->p_warning = (double)warn / n;
    c->p_averted = (double)avert / n;
    c->p_blocked = (double)blocked / n;
    c->p_exceedance = (double)exceed / n;
    c->p_late = (double)late / n;
    c->p_late_or_exceedance = (double)fail / n;
    const double *obj = q->objective == ZM_ENS_ARRIVAL ? d : f;
    const zm_risk mean = {ZM_RISK_MEAN, 0};
    c->m_mean = zm_risk_value(&mean, obj, n);
    c->m_pct = zm_risk_quantile(obj, n, r->pct_level);
    c->m_cvar = zm_risk_cvar(obj, n, r->cvar_level);
    c->measure = zm_risk_value(&q->risk, obj, n);
    /* a feasibility judged on the count, not on a rounded share */
    c->feasible = exceed <= q->max_exceedance_probability * n + 1e-9 &&
                  (!deadline || late <= q->max_late_probability * n + 1e-9);
    free(x);
}

/* The recommended candidate: the least measure among the feasible ones (ties:
 * the earlier candidate: control, members in order, great circle); none
 * feasible: the least probability of an exceedance or of arriving late
 * (without a deadline: of an exceedance), then the least measure. */
int zm_ens_choose(const zm_ens_result *r, int *any_feasible)
{
    int best = -1;
    *any_feasible = 0;
    for (int c = 0; c < r->ncandidates; c++)
        if (r->cand[c].feasible) {
            *any_feasible = 1;
            if (best < 0 || r->cand[c].measure < r->cand[best].measure)
                best = c;
        }
    if (best >= 0)
        return best;
    for (int c = 0; c < r->ncandidates; c++) {
        const zm_ens_candidate *a = &r->cand[c], *b = best >= 0 ? &r->cand[best] : NULL;
        if (!b || a->p_late_or_exceedance < b->p_late_or_exceedance ||
            (a->p_late_or_exceedance == b->p_late_or_exceedance && a->measure < b->measure))
            best = c;
    }
    return best;
}

static void explain(const zm_ens_request *q, zm_ens_result *r)
{
    char m[32];
    zm_risk_name(&q->risk, m, sizeof m);
    const zm_ens_candidate *c = &r->cand[r->chosen];
    int fuel = q->objective != ZM_ENS_ARRIVAL, deadline = q->objective == ZM_ENS_MIN_FUEL;
    double scale = fuel ? 1000 : 3600;
    const char *unit = fuel ? "t" : "h", *what = fuel ? "fuel" : "duration";
    int nfeas = 0;
    for (int k = 0; k < r->ncandidates; k++)
        nfeas += r->cand[k].feasible;
    char late[160] = "";
    if (deadline)
        snprintf(late, sizeof late, " and of arriving after the deadline at most %.3f",
                 q->max_late_probability);
    char own[96];
    if (deadline)
        snprintf(own, sizeof own, "%.3f and %.3f", c->p_exceedance, c->p_late);
    else
        snprintf(own, sizeof own, "%.3f", c->p_exceedance);
    if (r->any_feasible)
        snprintf(r->why, sizeof r->why,
                 "%s has the least %s %s (%.2f %s) of the %d candidates whose probability of a "
                 "seakeeping exceedance is at most %.3f%s (its own: %s)",
                 c->name, m, what, c->measure / scale, unit, nfeas, q->max_exceedance_probability,
                 late, own);
    else if (deadline)
        snprintf(r->why, sizeof r->why,
                 "no candidate keeps the probability of a seakeeping exceedance at or below %.3f "
                 "and that of arriving late at or below %.3f: %s has the least probability of "
                 "either (%.3f; exceedance %.3f, late %.3f), its %s %s %.2f %s",
                 q->max_exceedance_probability, q->max_late_probability, c->name,
                 c->p_late_or_exceedance, c->p_exceedance, c->p_late, m, what, c->measure / scale,
                 unit);
    else
        snprintf(r->why, sizeof r->why,
                 "no candidate keeps the probability of a seakeeping exceedance at or below "
                 "%.3f: %s has the least (%.3f), its %s %s %.2f %s",
                 q->max_exceedance_probability, c->name, c->p_exceedance, m, what,
                 c->measure / scale, unit);
}

void zm_ens_result_choose(const zm_ens_request *q, zm_ens_result *r)
{
    r->pct_level = q->risk.kind == ZM_RISK_PERCENTILE ? q->risk.level : 0.9;
    r->cvar_level = q->risk.kind == ZM_RISK_CVAR ? q->risk.level : 0.9;
    for (int c = 0; c < r->ncandidates; c++)
        zm_ens_summarise(q, r, &r->cand[c]);
    r->chosen = zm_ens_choose(r, &r->any_feasible);
    explain(q, r);
}

/* ---- the whole ----------------------------------------------------------- */

/* The members' evaluators (shared with route.ev) and, the control not a
 * member, route.ev itself as job n. */
static int make_evaluators(const zm_ens_request *q, zm_leg_evaluator **ev, zm_error *err)
{
    for (int k = 0; k < q->nmembers; k++) {
        int rc = zm_leg_evaluator_share(q->route.ev, q->members[k], &ev[k], err);
        if (rc) {
            char m[ZM_ERROR_MSG_LEN];
            snprintf(m, sizeof m, "%s", err ? err->msg : "");
            return zm_error_set(err, rc, "member %d: %s", q->numbers ? q->numbers[k] : k, m);
        }
    }
    return ZM_OK;
}

static int collect_plans(const zm_ens_request *q, zm_ens_result *r,
                         const zm_leg_evaluator *const *use, zm_voyage *plan, const int *rcs,
                         const zm_error *errs, int njobs, zm_error *err)
{
    int n = q->nmembers, rc = ZM_OK;
    /* errors other than "no route" end it; the first in member order */
    for (int j = 0; j < njobs; j++)
        if (rcs[j] && rcs[j] != ZM_ENOTATTAINABLE)
            return zm_error_set(err, rcs[j], "%s %d: %s", j < n ? "member" : "control",
                                j < n ? r->numbers[j] : 0, errs[j].msg);
    /* the control first, then the members in order, then the great circle */
    int cj = q->control_member >= 0 ? q->control_member : n;
    if (!rcs[cj] && (rc = add_planned(r, q, &plan[cj], cj, 1, err)))
        return rc;
    for (int j = 0; j < n && !rc; j++) {
        if (rcs[j]) {
            snprintf(r->member_error[j], sizeof r->member_error[j], "%s", errs[j].msg);
            continue;
        }
        if (j != cj)
            rc = add_planned(r, q, &plan[j], j, 0, err);
    }
    if (rc)
        return rc;
    if (r->ncandidates == 0)
        return zm_error_set(err, ZM_ENOTATTAINABLE, "no member has a route%s: %s %d: %s",
                            q->objective == ZM_ENS_MIN_FUEL ? " arriving by the deadline" : "",
                            cj < n ? "member" : "control", cj < n ? r->numbers[cj] : 0,
                            errs[cj].msg);
    if (q->objective == ZM_ENS_MIN_FUEL && (rc = schedules(q, use, cj, r, err)))
        return rc;
    return add_great_circle(r, q, err);
}

static int init_result(const zm_ens_request *q, zm_ens_result *r, zm_error *err)
{
    int n = q->nmembers;
    memset(r, 0, sizeof *r);
    r->nmembers = n;
    r->control = r->great_circle = r->refined = r->chosen = -1;
    r->numbers = malloc((size_t)n * sizeof *r->numbers);
    r->member_candidate = malloc((size_t)n * sizeof *r->member_candidate);
    r->member_error = calloc((size_t)n, sizeof *r->member_error);
    if (!r->numbers || !r->member_candidate || !r->member_error)
        return zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
    for (int k = 0; k < n; k++) {
        r->numbers[k] = q->numbers ? q->numbers[k] : k;
        r->member_candidate[k] = -1;
    }
    r->pct_level = q->risk.kind == ZM_RISK_PERCENTILE ? q->risk.level : 0.9;
    r->cvar_level = q->risk.kind == ZM_RISK_CVAR ? q->risk.level : 0.9;
    r->threads = zm_route_threads(q->threads);
    r->eta_s = q->objective == ZM_ENS_MIN_FUEL ? q->eta_s : 0;
    return ZM_OK;
}

int zm_ensemble_route(const zm_ens_request *q, zm_ens_result *r, zm_error *err)
{
    int rc = check_request(q, err);
    if (rc)
        return rc;
    if ((rc = init_result(q, r, err)))
        return rc;
    int n = q->nmembers, njobs = n + (q->control_member < 0);
    zm_leg_evaluator **ev = calloc((size_t)njobs, sizeof *ev);
    const zm_leg_evaluator **use = calloc((size_t)njobs, sizeof *use);
    zm_voyage *plan = calloc((size_t)njobs, sizeof *plan);
    int *rcs = calloc((size_t)njobs, sizeof *rcs);
    zm_error *errs = calloc((size_t)njobs, sizeof *errs);
    if (!ev || !use || !plan || !rcs || !errs)
        rc = zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
    if (!rc)
        rc = make_evaluators(q, ev, err);
    if (!rc) {
        for (int k = 0; k < n; k++)
            use[k] = ev[k];
        if (njobs > n)
            use[n] = q->route.ev;
        double t0 = wall_now();
        plan_all(q, use, njobs, plan, rcs, errs, r->threads);
        r->plan_wall_s = wall_now() - t0;
        rc = collect_plans(q, r, use, plan, rcs, errs, njobs, err);
    }
    if (!rc) {
        double t0 = wall_now();
        rc = replay_all(q, use, r, r->threads, err);
        r->replay_wall_s = wall_now() - t0;
    }
    if (!rc) {
        zm_ens_result_choose(q, r);
        if (q->refine && !(rc = zm_ens_refine(q, use, r, err))) {
            zm_ens_result_choose(q, r);
            r->refine_after = r->cand[r->refined].measure;
        }
        explain(q, r);
    }
    for (int k = 0; ev && k < n; k++)
        zm_leg_evaluator_destroy(ev[k]);
    for (int j = 0; plan && j < njobs; j++)
        zm_voyage_free(&plan[j]);
    free(ev);
    free(use);
    free(plan);
    free(rcs);
    free(errs);
    if (rc)
        zm_ens_result_free(r);
    return rc;
}

void zm_ens_result_free(zm_ens_result *r)
{
    if (!r)
        return;
    for (int c = 0; c < r->ncandidates; c++) {
        zm_ens_candidate *k = &r->cand[c];
        free(k->found_by);
        free(k->lat_deg);
        free(k->lon_deg);
        free(k->replay);
        free(k->setting);
        zm_leg_evaluator_destroy(k->fitted_ev);
        zm_voyage_free(&k->planned);
    }
    free(r->cand);
    free(r->numbers);
    free(r->member_candidate);
    free(r->member_error);
    memset(r, 0, sizeof *r);
    r->control = r->great_circle = r->refined = r->chosen = -1;
}
