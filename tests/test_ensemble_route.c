/* Ensemble routing (include/zermelo/ensemble_route.h) on a synthetic
 * ensemble built in memory: a storm of head seas on the track whose
 * centre each member shifts north or south by a known amount. The
 * members' optima pass it on the expected side, the replays are
 * consistent with the searches, the robust choice is the one the replay
 * table gives, a degenerate ensemble gives the deterministic answer, and
 * the risk measures match their definitions.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"
#include "support/cli_fixtures.h"
#include "support/ens_files.h"
#include "support/storm_fixture.h"
#include "zermelo/ensemble_route.h"
#include "../src/routing/ens_internal.h"
#include "zermelo/zermelo.h"

#define T0 1767225600.0 /* 2026-01-01T00Z, the helpers' fields' start */
#define NMEM 7

/* ---- the risk measures --------------------------------------------------- */

/* Hyndman & Fan (1996) definition 7 is R's quantile() default: quantile(1:10,
 * c(0.1, 0.5, 0.9)) gives 1.9, 5.5 and 9.1 (h = 9 p, x[h] + frac (x[h+1] -
 * x[h])). Exact in binary to rounding: 1e-12. */
Test(ensemble_route, quantile_is_hyndman_fan_7)
{
    double x[10] = {7, 3, 10, 1, 5, 2, 9, 4, 8, 6};
    cr_assert_float_eq(zm_risk_quantile(x, 10, 0.1), 1.9, 1e-12);
    cr_assert_float_eq(zm_risk_quantile(x, 10, 0.5), 5.5, 1e-12);
    cr_assert_float_eq(zm_risk_quantile(x, 10, 0.9), 9.1, 1e-12);
    cr_assert_float_eq(zm_risk_quantile(x, 1, 0.9), 7, 0);
}

/* CVaR by its definition worked by hand: of 1..10, the worst 15 % are
 * member 10 (weight 0.10) and half of member 9 (0.05): (10 x 0.1 + 9 x
 * 0.05) / 0.15 = 9.6667. And against Rockafellar & Uryasev's (2000)
 * F_a(c) = c + (1/(n(1 - a))) sum [x_k - c]^+ minimised over c (convex and
 * piecewise linear: its minimum lies at a sample point), for several
 * levels on an uneven sample. Tolerance 1e-9: sums of ten terms. */
static double ru_min(const double *x, int n, double a)
{
    double best = INFINITY;
    for (int i = 0; i < n; i++) {
        double c = x[i], s = 0;
        for (int k = 0; k < n; k++)
            s += fmax(x[k] - c, 0);
        best = fmin(best, c + s / (n * (1 - a)));
    }
    return best;
}

Test(ensemble_route, cvar_is_rockafellar_uryasev)
{
    double x[10] = {7, 3, 10, 1, 5, 2, 9, 4, 8, 6};
    cr_assert_float_eq(zm_risk_cvar(x, 10, 0.85), (10 * 0.1 + 9 * 0.05) / 0.15, 1e-9);
    double y[7] = {212.5, 230.1, 208.0, 260.7, 215.2, 209.9, 241.3};
    const double levels[] = {0, 0.3, 0.5, 0.8, 0.9, 0.95};
    for (size_t i = 0; i < sizeof levels / sizeof levels[0]; i++)
        cr_assert_float_eq(zm_risk_cvar(y, 7, levels[i]), ru_min(y, 7, levels[i]), 1e-9,
                           "level %.2f", levels[i]);
    cr_assert_float_eq(zm_risk_cvar(y, 7, 0),
                       (212.5 + 230.1 + 208.0 + 260.7 + 215.2 + 209.9 + 241.3) / 7, 1e-9);
    zm_risk r;
    zm_error err = {0};
    cr_assert_eq(zm_risk_parse("cvar:0.9", &r, &err), ZM_OK);
    cr_assert(r.kind == ZM_RISK_CVAR && r.level == 0.9);
    cr_assert_eq(zm_risk_parse("p90", &r, &err), ZM_OK);
    cr_assert(r.kind == ZM_RISK_PERCENTILE && fabs(r.level - 0.9) < 1e-15);
    cr_assert_eq(zm_risk_parse("cvar:1", &r, &err), ZM_EINVAL);
    cr_assert_eq(zm_risk_parse("p100", &r, &err), ZM_EINVAL);
}

/* ---- what a replay met ----------------------------------------------------- */

/* The replay's flags from a voyage's legs (ensemble_route.h): a warning is
 * a leg at ZM_LEG_WARNING; danger averted is a leg slowed or waited for a
 * seakeeping criterion, Hs or wind beyond the limits, in the two forms of
 * reduced_because that route_legs.c writes ("WHY at the higher setting",
 * "waited N h: WHY", WHY a criterion's detail or a block's name); slowed
 * for another reason (no headway) is not danger. */
Test(ensemble_route, replay_flags_from_the_legs)
{
    zm_leg legs[2];
    zm_voyage v;
    memset(&v, 0, sizeof v);
    v.legs = legs;
    v.nlegs = 2;
    v.t_depart_s = 0;
    v.t_arrive_s = 7200;
    struct {
        const char *why;
        zm_leg_safety safety;
        int warning, averted;
    } cases[] = {
        {"", ZM_LEG_SAFE, 0, 0},
        {"", ZM_LEG_WARNING, 1, 0},
        {"acc_lat_bridge 0.31 g above 0.25 at the higher setting", ZM_LEG_SAFE, 0, 1},
        {"wave height beyond the limit at the higher setting", ZM_LEG_SAFE, 0, 1},
        {"waited 6 h: wind beyond the limit", ZM_LEG_SAFE, 0, 1},
        {"waited 3 h: seakeeping criterion beyond its limit", ZM_LEG_WARNING, 1, 1},
        {"no headway at the higher setting", ZM_LEG_SAFE, 0, 0},
        {"waited 3 h: no steady course (drift and rudder at or near their limits)", ZM_LEG_SAFE, 0,
         0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memset(legs, 0, sizeof legs);
        snprintf(legs[1].reduced_because, sizeof legs[1].reduced_because, "%s", cases[i].why);
        legs[1].safety = cases[i].safety;
        zm_ens_replay r;
        zm_ens_replay_of(&v, &r);
        cr_assert_eq(r.warning, cases[i].warning, "case %zu", i);
        cr_assert_eq(r.averted, cases[i].averted, "case %zu (%s)", i, cases[i].why);
        cr_assert_eq(zm_ens_replay_exceeds(&r), cases[i].warning || cases[i].averted);
        cr_assert_float_eq(r.duration_s, 7200, 0);
    }
}

/* ---- the synthetic storm ------------------------------------------------- */

/* The members' offsets [deg], member 0 the control (numbers 0..6), of
 * support/storm_fixture.h's storm (zt_storm_member: Hs 1 + 6 exp(-r^2 /
 * (2 sigma^2)) m, sigma 1.2 deg, centred at 40 + d N, moving east from
 * 35 W at 0.05 deg/h, head seas for the eastbound ship). */
static const double offset_deg[NMEM] = {0.3, -1.5, -1.0, -0.5, 0.6, 1.0, 1.5};

typedef zt_storm_fixture fixture;

/* The bulk carrier at its service rating and the reduced settings (80 ..
 * 30 %, as `zermelo route`), models through the tests' cache
 * (zt_storm_open). */
static void fixture_open(fixture *fx, int degenerate)
{
    zt_storm_open(fx, offset_deg, NMEM, degenerate, 0, 0, 0);
}

static void fixture_close(fixture *fx)
{
    zt_storm_close(fx);
}

/* 40 N 42 W to 40 N 28 W (about 640 nm, 46 h at 14 kn): the ship meets the
 * storm near 34 W after about a day. 0.5 deg grid, 16 directions. */
static zm_ens_request request(const fixture *fx, int threads)
{
    return zt_storm_request(fx, 0.5, T0, threads);
}

/* The route's farthest point from 40 N [deg, signed]. */
static double farthest_offset(const zm_voyage *v)
{
    double best = 0;
    for (int i = 0; i < v->nlegs; i++)
        if (fabs(v->legs[i].lat_end_deg - 40) > fabs(best))
            best = v->legs[i].lat_end_deg - 40;
    return best;
}

/* The choice recomputed from the replay table alone: each candidate's
 * durations, the measure by its definition (the mean; R's quantile type 7;
 * CVaR as Rockafellar & Uryasev's minimum, ru_min) and its share of
 * exceeding members; the least measure among those within the limit (the
 * first on a tie); none within: the least share, then the least measure. */
static int independent_choice(const zm_ens_result *r, const zm_risk *risk, double limit)
{
    int n = r->nmembers, nc = r->ncandidates;
    double m[64], p[64];
    cr_assert(nc <= 64);
    for (int c = 0; c < nc; c++) {
        double x[NMEM], s[NMEM], sum = 0;
        int exceed = 0;
        for (int k = 0; k < n; k++) {
            const zm_ens_replay *e = &r->cand[c].replay[k];
            x[k] = s[k] = e->duration_s;
            sum += x[k];
            exceed += e->blocked || e->warning || e->averted;
        }
        for (int i = 1; i < n; i++) /* insertion sort */
            for (int j = i; j > 0 && s[j - 1] > s[j]; j--) {
                double t = s[j];
                s[j] = s[j - 1];
                s[j - 1] = t;
            }
        m[c] = sum / n;
        if (risk->kind == ZM_RISK_PERCENTILE) {
            double h = (n - 1) * risk->level;
            int lo = (int)floor(h);
            m[c] = lo + 1 < n ? s[lo] + (h - lo) * (s[lo + 1] - s[lo]) : s[n - 1];
        } else if (risk->kind == ZM_RISK_CVAR) {
            m[c] = ru_min(x, n, risk->level);
        }
        p[c] = (double)exceed / n;
    }
    int best = -1;
    for (int c = 0; c < nc; c++) /* within the limit */
        if (p[c] <= limit + 1e-12 && (best < 0 || m[c] < m[best] - 1e-9))
            best = c;
    if (best >= 0)
        return best;
    for (int c = 0; c < nc; c++) /* none: the least share, then the least measure */
        if (best < 0 || p[c] < p[best] || (p[c] == p[best] && m[c] < m[best] - 1e-9))
            best = c;
    return best;
}

/* The storm's members: each optimum detours on the side away from the
 * storm's centre (offset north: passes south, offset south: passes north);
 * each member's optimum replayed on its own member is its planned route
 * (the same leg evaluator and rules: to 1e-6 s); no candidate beats a
 * member's optimum on that member by more than 0.2 % of the duration (the
 * grid search with its polish lies within 0.1 % of the optimum, README
 * Optimality; twice that for a second route's own discretisation); the
 * result does not depend on the thread count (bit for bit); the robust
 * choice under mean, P90 and CVaR(0.9), with and without an exceedance
 * limit, is the one the replay table gives. */
Test(ensemble_route, storm_members_go_round_on_their_side, .timeout = 240)
{
    fixture fx;
    fixture_open(&fx, 0);
    zm_ens_request q = request(&fx, 2);
    zm_ens_result r;
    zm_error err = {0};
    cr_assert_eq(zm_ensemble_route(&q, &r, &err), ZM_OK, "%s", err.msg);
    cr_log_info("%d candidates, plan %.2f s, replay %.2f s on %d threads", r.ncandidates,
                r.plan_wall_s, r.replay_wall_s, r.threads);
    cr_assert(r.control >= 0 && r.great_circle >= 0);
    for (int k = 0; k < NMEM; k++) {
        int c = r.member_candidate[k];
        cr_assert(c >= 0, "member %d has no route: %s", k, r.member_error[k]);
        const zm_ens_candidate *cd = &r.cand[c];
        double side = farthest_offset(&cd->planned);
        cr_log_info("member %d (storm %+.1f deg): farthest %+.2f deg, %.2f h", k, offset_deg[k],
                    side, cd->planned.t_arrive_s / 3600 - T0 / 3600);
        cr_assert(side * offset_deg[k] < 0, "member %d (storm %+.1f deg) passes at %+.2f deg", k,
                  offset_deg[k], side);
        double own = cd->planned.t_arrive_s - cd->planned.t_depart_s;
        cr_assert(fabs(cd->replay[k].duration_s - own) < 1e-6, "member %d: replay %.6f vs %.6f", k,
                  cd->replay[k].duration_s, own);
        for (int o = 0; o < r.ncandidates; o++)
            cr_assert(r.cand[o].replay[k].duration_s >= own * (1 - 0.002),
                      "%s beats member %d's optimum on it: %.3f h vs %.3f h", r.cand[o].name, k,
                      r.cand[o].replay[k].duration_s / 3600, own / 3600);
    }
    /* the same with one thread */
    zm_ens_request q1 = request(&fx, 1);
    zm_ens_result r1;
    cr_assert_eq(zm_ensemble_route(&q1, &r1, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(r1.ncandidates, r.ncandidates);
    for (int c = 0; c < r.ncandidates; c++)
        for (int k = 0; k < NMEM; k++)
            cr_assert(memcmp(&r.cand[c].replay[k], &r1.cand[c].replay[k],
                             sizeof r.cand[c].replay[k]) == 0,
                      "candidate %d member %d differs between 1 and 2 threads", c, k);
    zm_ens_result_free(&r1);
    /* the choice under each measure and limit */
    const char *risks[] = {"mean", "p90", "cvar:0.9"};
    const double limits[] = {1, 0.5, 0};
    for (int i = 0; i < 3; i++)
        for (int l = 0; l < 3; l++) {
            cr_assert_eq(zm_risk_parse(risks[i], &q.risk, &err), ZM_OK);
            q.max_exceedance_probability = limits[l];
            zm_ens_result_choose(&q, &r);
            int want = independent_choice(&r, &q.risk, limits[l]);
            cr_log_info("%s, limit %.1f: %s (%s)", risks[i], limits[l], r.cand[r.chosen].name,
                        r.why);
            cr_assert_eq(r.chosen, want, "%s limit %.1f: chose %s, the table says %s", risks[i],
                         limits[l], r.cand[r.chosen].name, r.cand[want].name);
        }
    zm_ens_result_free(&r);
    fixture_close(&fx);
}

/* All members equal: one candidate found by every member, whose planned
 * route is zm_route_min_time's on that forecast (bit for bit: the same
 * search), with zero spread (P10 = P90 = worst = mean, to rounding 1e-6 s),
 * and chosen. */
Test(ensemble_route, degenerate_ensemble_is_deterministic, .timeout = 120)
{
    fixture fx;
    fixture_open(&fx, 1);
    zm_ens_request q = request(&fx, 2);
    zm_ens_result r;
    zm_error err = {0};
    cr_assert_eq(zm_ensemble_route(&q, &r, &err), ZM_OK, "%s", err.msg);
    zm_voyage det;
    zm_route_stats st;
    zm_route_request rq = q.route;
    rq.threads = 1;
    cr_assert_eq(zm_route_min_time(&rq, &det, &st, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(r.control, 0);
    const zm_ens_candidate *c = &r.cand[0];
    cr_assert_eq(c->nfound, NMEM);
    for (int k = 0; k < NMEM; k++)
        cr_assert_eq(r.member_candidate[k], 0);
    cr_assert_eq(c->planned.nlegs, det.nlegs);
    cr_assert(c->planned.t_arrive_s == det.t_arrive_s && c->planned.fuel_kg == det.fuel_kg);
    double d = det.t_arrive_s - det.t_depart_s;
    const zm_ens_dist *x = &c->duration_s;
    cr_assert(fabs(x->p10 - d) < 1e-6 && fabs(x->p90 - d) < 1e-6 && fabs(x->worst - d) < 1e-6 &&
                  fabs(x->mean - d) < 1e-6,
              "spread: %.6f %.6f %.6f vs %.6f", x->p10, x->p90, x->worst, d);
    cr_assert(fabs(c->fuel_kg.p90 - c->fuel_kg.p10) < 1e-6);
    cr_assert_eq(r.chosen, 0, "chose %s", r.cand[r.chosen].name);
    zm_voyage_free(&det);
    zm_ens_result_free(&r);
    fixture_close(&fx);
}

/* The scenario refinement (zm_ens_request.refine): one more candidate,
 * "refined", whose replays are its track sailed through each member (its
 * measure recomputed here from them: the mean, to 1e-6 s); the recommended
 * route's measure never grows (the choice is among the candidates and the
 * refined one; its own measure may be worse, the refinement starting from a
 * track cut to 8 turning points). The gain is logged: what it gains over
 * choosing among the candidates. */
Test(ensemble_route, refinement_is_one_more_candidate, .timeout = 240)
{
    fixture fx;
    fixture_open(&fx, 0);
    zm_ens_request q = request(&fx, 2);
    q.refine = 1;
    q.refine_max_evals = 60; /* a few seconds; the default 160 in the bench and the CLI */
    zm_ens_result r;
    zm_error err = {0};
    cr_assert_eq(zm_ensemble_route(&q, &r, &err), ZM_OK, "%s", err.msg);
    cr_assert(r.refined >= 0);
    const zm_ens_candidate *c = &r.cand[r.refined];
    double sum = 0;
    for (int k = 0; k < NMEM; k++)
        sum += c->replay[k].duration_s;
    cr_assert(fabs(sum / NMEM - c->measure) < 1e-6, "%.6f vs %.6f", sum / NMEM, c->measure);
    cr_assert(fabs(r.refine_after - c->measure) < 1e-9);
    cr_assert(r.cand[r.chosen].measure <= r.refine_before + 1e-9,
              "recommended %.4f h after, %.4f h before", r.cand[r.chosen].measure / 3600,
              r.refine_before / 3600);
    cr_log_info("refinement: mean %.4f h -> %.4f h (%+.4f h), %ld evaluations, %.2f s; "
                "recommended %s",
                r.refine_before / 3600, r.refine_after / 3600,
                (r.refine_after - r.refine_before) / 3600, r.refine_evaluations, r.refine_wall_s,
                r.cand[r.chosen].name);
    zm_ens_result_free(&r);
    fixture_close(&fx);
}

/* ---- least fuel by a deadline ------------------------------------------- */

/* The fuel voyage: the storm's voyage (about 46 h at the service rating)
 * on the 1 deg grid (minimum fuel's weight search on one level), the
 * deadline 52 h after the departure (about 12 % of slack: the reduced
 * settings pay), the first nmem members (each minimum-fuel plan builds up
 * to two response models for its fitted setting, about a second each: the
 * test keeps to a few members). */
#define FUEL_ETA (T0 + 52 * 3600.0)

static zm_ens_request fuel_request(const fixture *fx, int nmem)
{
    zm_ens_request q = request(fx, 2);
    q.nmembers = nmem;
    q.route.resolution_deg = 1.0;
    q.objective = ZM_ENS_MIN_FUEL;
    q.eta_s = FUEL_ETA;
    q.max_late_probability = 1;
    return q;
}

/* The choice recomputed from the replay table alone for the fuel by the
 * deadline: each candidate's fuel per member, the measure by its
 * definition (as independent_choice), the shares of members exceeding and
 * of members late (arriving after the deadline, or blocked) counted here;
 * the least measure among those within both limits; none: the least share
 * late or exceeding, then the least measure. */
static int independent_fuel_choice(const zm_ens_result *r, const zm_risk *risk, double lim_exc,
                                   double lim_late, double *p_late)
{
    int n = r->nmembers, nc = r->ncandidates;
    double m[64], pe[64], pl[64], pf[64];
    cr_assert(nc <= 64);
    for (int c = 0; c < nc; c++) {
        double x[NMEM], s[NMEM], sum = 0;
        int exceed = 0, late = 0, fail = 0;
        for (int k = 0; k < n; k++) {
            const zm_ens_replay *e = &r->cand[c].replay[k];
            x[k] = s[k] = e->fuel_kg;
            sum += x[k];
            int ex = e->blocked || e->warning || e->averted;
            int lt = e->blocked || T0 + e->duration_s > FUEL_ETA;
            exceed += ex;
            late += lt;
            fail += ex || lt;
        }
        for (int i = 1; i < n; i++)
            for (int j = i; j > 0 && s[j - 1] > s[j]; j--) {
                double t = s[j];
                s[j] = s[j - 1];
                s[j - 1] = t;
            }
        m[c] = sum / n;
        if (risk->kind == ZM_RISK_PERCENTILE) {
            double h = (n - 1) * risk->level;
            int lo = (int)floor(h);
            m[c] = lo + 1 < n ? s[lo] + (h - lo) * (s[lo + 1] - s[lo]) : s[n - 1];
        } else if (risk->kind == ZM_RISK_CVAR) {
            m[c] = ru_min(x, n, risk->level);
        }
        pe[c] = (double)exceed / n;
        pl[c] = p_late[c] = (double)late / n;
        pf[c] = (double)fail / n;
    }
    int best = -1;
    for (int c = 0; c < nc; c++)
        if (pe[c] <= lim_exc + 1e-12 && pl[c] <= lim_late + 1e-12 &&
            (best < 0 || m[c] < m[best] - 1e-9))
            best = c;
    if (best >= 0)
        return best;
    for (int c = 0; c < nc; c++)
        if (best < 0 || pf[c] < pf[best] || (pf[c] == pf[best] && m[c] < m[best] - 1e-9))
            best = c;
    return best;
}

/* Least fuel by a deadline on the storm's members: each member's optimum,
 * replayed at its planned settings on its own member, is its plan (to 1e-9
 * of the duration and the fuel: the same legs at the same settings, the
 * fitted value recovered from the legs' time-weighted mean power to its
 * rounding, about 1e-15, and its response model built again: measured
 * 2e-11 off; every leg's setting recovered, unmatched 0) and so arrives by
 * the deadline; no candidate
 * arriving by the deadline on that member burns less than 1 % below it
 * (the weight search stops once the route is within 0.25 % of the
 * duration before the deadline, at the cubic law about 0.5 % of fuel still
 * to save, route_fuel.c; the grid's own discretisation 0.2 % as for time
 * above: 1 % bounds both); P(late) is the share of late replays counted
 * here; the choice under mean, P90 and CVaR(0.9) and three limits on
 * P(late) is the one the replay table gives. */
Test(ensemble_route, min_fuel_by_a_deadline, .timeout = 240)
{
    fixture fx;
    fixture_open(&fx, 0);
    zm_ens_request q = fuel_request(&fx, 4);
    zm_ens_result r;
    zm_error err = {0};
    cr_assert_eq(zm_ensemble_route(&q, &r, &err), ZM_OK, "%s", err.msg);
    cr_log_info("%d candidates, plan %.2f s, replay %.2f s on %d threads", r.ncandidates,
                r.plan_wall_s, r.replay_wall_s, r.threads);
    cr_assert(r.control >= 0 && r.great_circle >= 0);
    cr_log_info("the great circle: %s", r.cand[r.great_circle].setting
                                            ? "at the constant setting that makes the deadline"
                                            : "no constant setting makes the deadline: setting 0");
    for (int k = 0; k < r.nmembers; k++) {
        int c = r.member_candidate[k];
        cr_assert(c >= 0, "member %d has no route: %s", k, r.member_error[k]);
        const zm_ens_candidate *cd = &r.cand[c];
        const zm_ens_replay *own = &cd->replay[k];
        cr_assert_eq(cd->unmatched, 0, "member %d: %d legs without a setting", k, cd->unmatched);
        double planned_s = cd->planned.t_arrive_s - cd->planned.t_depart_s;
        cr_assert(fabs(own->duration_s - planned_s) < 1e-9 * planned_s &&
                      fabs(own->fuel_kg - cd->planned.fuel_kg) < 1e-9 * cd->planned.fuel_kg,
                  "member %d: replay %.9f s %.9f kg off its plan", k,
                  own->duration_s - (cd->planned.t_arrive_s - cd->planned.t_depart_s),
                  own->fuel_kg - cd->planned.fuel_kg);
        cr_assert(T0 + own->duration_s <= FUEL_ETA, "member %d late on its own member", k);
        cr_log_info("member %d: %s, %.3f t, %.2f h before the deadline%s", k, cd->name,
                    own->fuel_kg / 1000, (FUEL_ETA - T0 - own->duration_s) / 3600,
                    cd->has_fitted ? " (a fitted setting)" : "");
        double least = INFINITY;
        for (int o = 0; o < r.ncandidates; o++) {
            const zm_ens_replay *e = &r.cand[o].replay[k];
            if (!e->blocked && T0 + e->duration_s <= FUEL_ETA)
                least = fmin(least, e->fuel_kg);
        }
        cr_assert(least >= own->fuel_kg * (1 - 0.01),
                  "member %d: an on-time candidate burns %.3f t, its optimum %.3f t", k,
                  least / 1000, own->fuel_kg / 1000);
        cr_log_info("member %d: least on-time fuel of any candidate %+.3f %% of its optimum", k,
                    100 * (least / own->fuel_kg - 1));
    }
    const char *risks[] = {"mean", "p90", "cvar:0.9"};
    const double limits[] = {1, 0.5, 0};
    for (int i = 0; i < 3; i++)
        for (int l = 0; l < 3; l++) {
            cr_assert_eq(zm_risk_parse(risks[i], &q.risk, &err), ZM_OK);
            q.max_late_probability = limits[l];
            zm_ens_result_choose(&q, &r);
            double pl[64];
            int want = independent_fuel_choice(&r, &q.risk, 1, limits[l], pl);
            for (int c = 0; c < r.ncandidates; c++)
                cr_assert(r.cand[c].p_late == pl[c], "%s: P(late) %.4f, the table %.4f",
                          r.cand[c].name, r.cand[c].p_late, pl[c]);
            cr_log_info("%s, P(late) <= %.1f: %s (%s)", risks[i], limits[l], r.cand[r.chosen].name,
                        r.why);
            cr_assert_eq(r.chosen, want, "%s late limit %.1f: chose %s, the table says %s",
                         risks[i], limits[l], r.cand[r.chosen].name, r.cand[want].name);
        }
    zm_ens_result_free(&r);
    /* a deadline nobody makes: 30 h for a passage of about 46 h */
    q.eta_s = T0 + 30 * 3600.0;
    int rc = zm_ensemble_route(&q, &r, &err);
    cr_assert_eq(rc, ZM_ENOTATTAINABLE, "rc %d: %s", rc, err.msg);
    cr_assert(strstr(err.msg, "deadline"), "%s", err.msg);
    cr_log_info("unattainable: %s", err.msg);
    fixture_close(&fx);
}

/* All members equal (two), least fuel by the deadline: one candidate
 * found by every member, the control's, whose planned route is
 * zm_route_min_fuel's on that forecast (bit for bit: the same searches),
 * replayed at its settings in every member with zero spread (P10 = P90 =
 * worst of the fuel and the duration: the same replay, bit for bit), equal
 * to the plan to 1e-9 of the fuel (the fitted value recovered from the
 * legs, as above), and P(late) 0. */
Test(ensemble_route, degenerate_min_fuel_is_deterministic, .timeout = 120)
{
    fixture fx;
    fixture_open(&fx, 1);
    zm_ens_request q = fuel_request(&fx, 2);
    zm_ens_result r;
    zm_error err = {0};
    cr_assert_eq(zm_ensemble_route(&q, &r, &err), ZM_OK, "%s", err.msg);
    zm_voyage det;
    zm_route_stats st;
    zm_route_request rq = q.route;
    rq.threads = 1;
    cr_assert_eq(zm_route_min_fuel(&rq, FUEL_ETA, &det, &st, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(r.control, 0);
    const zm_ens_candidate *c = &r.cand[0];
    cr_assert_eq(c->nfound, 2);
    cr_assert(c->planned.t_arrive_s == det.t_arrive_s && c->planned.fuel_kg == det.fuel_kg);
    const zm_ens_dist *x = &c->fuel_kg, *d = &c->duration_s;
    cr_assert(x->p10 == x->p90 && x->worst == x->p10 && d->p10 == d->p90 && d->worst == d->p10,
              "spread: fuel %.6f-%.6f, duration %.6f-%.6f", x->p10, x->worst, d->p10, d->worst);
    cr_assert(fabs(x->mean - det.fuel_kg) < 1e-9 * det.fuel_kg, "fuel %.6f vs %.6f", x->mean,
              det.fuel_kg);
    cr_assert(c->p_late == 0);
    cr_log_info("deterministic: %.3f t; chosen %s (%s)", det.fuel_kg / 1000, r.cand[r.chosen].name,
                r.why);
    /* the choice: the least fuel on time, the control's unless the great
     * circle at its constant setting burns less */
    cr_assert(r.chosen == 0 || r.cand[r.chosen].fuel_kg.mean < c->fuel_kg.mean);
    zm_voyage_free(&det);
    zm_ens_result_free(&r);
    fixture_close(&fx);
}

/* ---- the command line ------------------------------------------------------ */

/* zermelo route --ensemble on a NetCDF ensemble of 5 members (number
 * dimension; tests/support/ens_files.h's analytic fields, which differ by
 * member) on a 1 deg grid: JSON key "ensemble" with the members, the
 * candidates (each with its distributions) and the choice; --out writes
 * the recommended route; the text table names it. A deterministic file
 * (no member dimension) is refused with a message naming it (zm_ensemble_open's
 * "no ensemble members in FILE", exit 3: EXIT_INPUT for ZM_EPARSE). */
Test(ensemble_route, cli_json_and_text, .timeout = 240)
{
    char dir[256], path[512], det[512], out[512], args[2048];
    temp_dir_make(dir, sizeof dir, "ensroute");
    snprintf(path, sizeof path, "%s/ens.nc", dir);
    snprintf(det, sizeof det, "%s/det.nc", dir);
    snprintf(out, sizeof out, "%s/best.geojson", dir);
    zt_ens_cli_file(path, T0);
    const char *common = "route --ship ships/bulker-185.ship --from 40,-42 --to 40,-28 "
                         "--depart 2026-01-01T00:00Z --resolution 0.5 --neighbourhood 16 "
                         "--no-land --threads 2 --ensemble";
    snprintf(args, sizeof args, "%s --forecast %s --risk p90 --json --out %s", common, path, out);
    run *r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    const char *keys[] = {"ensemble",
                          "members",
                          "candidates",
                          "duration_h",
                          "p90",
                          "chosen",
                          "why",
                          "against_control",
                          "p_exceedance",
                          "found_by",
                          "against_great_circle",
                          NULL};
    has_keys(r->out, keys);
    cr_assert(strstr(r->out, "\"risk\": \"P90\"") || strstr(r->out, "\"risk\":\"P90\""), "%s",
              r->out);
    char *geo = read_text(out);
    cr_assert(geo && strstr(geo, "LineString"), "no route written");
    free(geo);
    free(r);
    snprintf(args, sizeof args, "%s --forecast %s --risk cvar:0.8", common, path);
    r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "recommended: ") && strstr(r->out, "CVaR(0.80)"), "%s", r->out);
    free(r);
    /* the options checked before any work (exit 2, EXIT_USAGE) */
    snprintf(args, sizeof args, "%s --forecast %s --risk p100", common, path);
    r = zm(args);
    cr_assert(r->code == 2 && strstr(r->err, "--risk"), "exit %d: %s", r->code, r->err);
    free(r);
    snprintf(args, sizeof args,
             "route --ship ships/bulker-185.ship --from 40,-42 --to 40,-28 --depart "
             "2026-01-01T00:00Z --forecast %s --risk p90",
             path);
    r = zm(args);
    cr_assert(r->code == 2 && strstr(r->err, "goes with --ensemble"), "exit %d: %s", r->code,
              r->err);
    free(r);
    /* a deterministic file: the control of a one-member ensemble written
     * without its member dimension is not available, so use the synthetic
     * calm scenario */
    zm_synth_params sp;
    zm_synth_defaults(&sp, ZM_SYNTH_CALM);
    sp.lat_min_deg = 33;
    sp.lat_max_deg = 46;
    sp.lon_min_deg = -46;
    sp.lon_max_deg = -24;
    sp.res_deg = 1;
    sp.t_start_s = T0;
    sp.duration_s = 72 * 3600.0;
    sp.step_s = 6 * 3600.0;
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&sp, det, &err), ZM_OK, "%s", err.msg);
    snprintf(args, sizeof args, "%s --forecast %s", common, det);
    r = zm(args);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "no ensemble members") && strstr(r->err, det), "%s", r->err);
    free(r);
    temp_dir_remove(dir);
}

/* zermelo route --ensemble --objective fuel --eta on a NetCDF ensemble of 2
 * members (the control and one: each plan builds response models for its
 * fitted setting, the great circle up to four for its constant one;
 * tests/support/ens_files.h's analytic fields, 1 deg grid; the deadline 56
 * h, which both members' fastest routes make): JSON key "ensemble" with the
 * deadline, the late limit (0.1 by default) and each candidate's p_late;
 * the text states the deadline and the limit; the --report page holds the
 * margin in P(late) and the fuel's distributions; --max-late-probability
 * without the fuel objective and --refine with it are refused before any
 * work (exit 2, EXIT_USAGE). */
Test(ensemble_route, cli_min_fuel_by_a_deadline, .timeout = 360)
{
    char dir[256], path[512], args[2048];
    temp_dir_make(dir, sizeof dir, "ensfuel");
    snprintf(path, sizeof path, "%s/ens.nc", dir);
    const zt_ens_grid g = {46.0, -46.0, 1.0, 13, 23};
    const int numbers[2] = {0, 1};
    cr_assert_eq(zt_ens_write_netcdf(path, &g, "number", numbers, 2, 1, T0, 6, 13), 0, "%s",
                 zt_ens_error);
    const char *common = "route --ship ships/bulker-185.ship --from 40,-42 --to 40,-28 "
                         "--depart 2026-01-01T00:00Z --resolution 1 --neighbourhood 16 "
                         "--no-land --threads 2 --ensemble --objective fuel "
                         "--eta 2026-01-03T08:00Z";
    char rep[600];
    snprintf(rep, sizeof rep, "%s/fuel.html", dir);
    snprintf(args, sizeof args, "%s --forecast %s --json --quiet --report %s --report-step 24",
             common, path, rep);
    run *r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    /* the report page: the fuel's facts with the probability of arriving late */
    char *page = read_text(rep);
    cr_assert(page && strstr(page, "probability of arriving late") &&
                  strstr(page, "Fuel of each candidate route sailed through every member"),
              "the report lacks the fuel's facts");
    free(page);
    const char *keys[] = {
        "ensemble", "deadline", "max_late_probability", "p_late", "p_late_or_exceedance",
        "fuel_t",   "chosen",   "against_control",      NULL};
    has_keys(r->out, keys);
    cr_assert(strstr(r->out, "2026-01-03T08:00") && strstr(r->out, "least fuel by the deadline") &&
                  !strstr(r->out, "\"blocked\""),
              "%s", r->out);
    cr_assert(strstr(r->out, "\"max_late_probability\": 0.1") ||
                  strstr(r->out, "\"max_late_probability\":0.1"),
              "%s", r->out);
    free(r);
    snprintf(args, sizeof args, "%s --forecast %s --max-late-probability 0.5", common, path);
    r = zm(args);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "least fuel by 2026-01-03T08:00") &&
                  strstr(r->out, "P(late) <= 0.500") && strstr(r->out, "recommended: "),
              "%s", r->out);
    cr_log_info("%s", r->out);
    free(r);
    snprintf(args, sizeof args, "%s --forecast %s --refine", common, path);
    r = zm(args);
    cr_assert(r->code == 2 && strstr(r->err, "--refine"), "exit %d: %s", r->code, r->err);
    free(r);
    snprintf(args, sizeof args,
             "route --ship ships/bulker-185.ship --from 40,-42 --to 40,-28 --depart "
             "2026-01-01T00:00Z --forecast %s --ensemble --max-late-probability 0.2",
             path);
    r = zm(args);
    cr_assert(r->code == 2 && strstr(r->err, "--objective fuel"), "exit %d: %s", r->code, r->err);
    free(r);
    temp_dir_remove(dir);
}
