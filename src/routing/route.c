/* Minimum-time routing on a grid generated for the voyage, and the
 * great-circle baseline; both sail every leg through the leg evaluator.
 * SPDX-License-Identifier: MIT */
#include "zermelo/route.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "zermelo/route_search.h"
#include "zermelo/seapath.h"
#include "zermelo/surroundings.h"
#include "blocks.h"
#include "segments.h"

/* Per-thread counters of the edge callback (merged after the search; the
 * merge is order-independent, so the message does not depend on threads). */
typedef struct edge_tls {
    zm_block_stats bs; /* what blocked its edges */
    long fallbacks;
    double max_sog_mps;         /* fastest edge seen (A* bound check) */
    int higher_weather_blocked; /* the edge's higher settings were all blocked by weather */
    long given_up;              /* lower settings stopped at the edge's bound (max_cost) */
    /* the last edge's geometry: the search asks for each edge's settings
     * one after another in one thread (route_search.c eval_cand) */
    int have_geo;
    zm_leg_geometry geo;
    char pad[64];
} edge_tls;

typedef struct wait_policy wait_policy;
struct wait_policy {
    double step_s, max_s;
};

typedef struct edge_ctx {
    const zm_leg_evaluator *ev;
    const zm_grid *grid;
    int first_feasible, nsettings;
    double lambda;      /* the search's weight (< 0: minimum time) */
    double max_sog_mps; /* the search's speed bound (0: none) */
    wait_policy wait;
    edge_tls tls[ZM_SEARCH_MAX_THREADS];
} edge_ctx;

/* A question to judge_leg: one leg (its geometry) from a departure time,
 * the settings to try, the bounds and the waiting allowed. */
typedef struct leg_question {
    const zm_leg_evaluator *ev;
    const wait_policy *wait;        /* NULL or max_s 0: no waiting */
    const zm_leg_geometry *geo;     /* the leg (zm_leg_geometry_init) */
    double t_s;                     /* departure before any wait [s, Unix time] */
    int s_first;                    /* without delay: settings s_first..s_hi, fastest first */
    int s_lo, s_hi;                 /* after a wait: settings s_lo..s_hi */
    int flags;                      /* the leg evaluator's flags without delay */
    const zm_leg_bound *bound;      /* the bound without delay (NULL: none) */
    const zm_leg_bound *wait_bound; /* the search's budget for a wait (NULL: none) */
} leg_question;

/* judge_leg's answer: the leg sailed (r.leg.t_start_s after the wait), at
 * which setting, after how long a wait [s]. */
typedef struct leg_verdict {
    zm_leg_result r;
    int setting;
    double wait_s;
} leg_verdict;

/* Waiting out weather: where a leg is blocked by weather at every setting
 * it may take, the ship waits at the leg's start (hove-to, burning the
 * evaluator's idle fuel rate) in steps of wait->step_s, up to wait->max_s,
 * and leaves at the first time a setting gets through. Settings tried at
 * each time: s_lo..s_hi, fastest first; when nothing gets through the
 * verdict is the blocked leg at the first time. Without delay only
 * s_first..s_hi are tried (the caller knows the others are blocked then),
 * with flags. One function for the search and for the legs it reports, so
 * that the two agree. Adds the solver fallbacks to *fallbacks. */
static int judge_leg(const leg_question *lq, leg_verdict *out, long *fallbacks, zm_error *err)
{
    const zm_leg_evaluator *ev = lq->ev;
    const wait_policy *w = lq->wait;
    const zm_leg_bound *wait_bound = lq->wait_bound;
    zm_leg_result first, *r = &out->r;
    out->wait_s = 0;
    int nwait = w && w->step_s > 0 ? (int)floor(w->max_s / w->step_s + 1e-9) : 0;
    double travel_s = -1; /* a lower bound of the leg's time after a wait (-1: not yet) */
    for (int k = 0; k <= nwait; k++) {
        double d = k > 0 ? k * w->step_s : 0;
        /* A wait whose lower bound of cost (the wait at the idle fuel rate,
         * the leg at the bound of the speed over ground, no fuel) reaches
         * the search's budget cannot improve the end node; longer ones
         * neither (exact). */
        if (k > 0 && wait_bound && isfinite(wait_bound->max_cost) && wait_bound->max_sog_mps > 0) {
            if (travel_s < 0)
                travel_s = lq->geo->distance_m / wait_bound->max_sog_mps;
            double lam = wait_bound->lambda_kg_per_s;
            double lb = lam >= 0 ? zm_leg_evaluator_idle_fuel_rate(ev) * d + lam * (d + travel_s)
                                 : d + travel_s;
            if (lb >= wait_bound->max_cost)
                break;
        }
        int weather = 1;
        for (int s = k ? lq->s_lo : lq->s_first; s <= lq->s_hi; s++) {
            /* the retries after a wait use the response model only: in the
             * heavy weather that made the ship wait the full solver would be
             * asked for thousands of pieces; where the model's tables end
             * the ship keeps waiting (conservative) */
            const zm_leg_request req = {.t_depart_s = lq->t_s + d,
                                        .setting = s,
                                        .flags = k ? ZM_LEG_MODEL_ONLY : lq->flags,
                                        .bound = k ? NULL : lq->bound,
                                        .geometry = lq->geo};
            int rc = zm_leg_evaluate(ev, &req, r, err);
            if (rc)
                return rc;
            *fallbacks += r->solver_fallbacks;
            if (r->given_up) { /* the caller's bound: neither blocked nor a leg */
                out->setting = s;
                return ZM_OK;
            }
            if (k == 0 && s == lq->s_first)
                first = *r;
            if (r->block == ZM_BLOCK_NONE) {
                out->setting = s;
                out->wait_s = d;
                if (d > 0) {
                    r->leg.wait_fuel_kg = d * zm_leg_evaluator_idle_fuel_rate(ev);
                    r->leg.fuel_kg += r->leg.wait_fuel_kg;
                }
                return ZM_OK;
            }
            weather &= zm_block_is_weather(r->block);
        }
        if (!weather)
            break;
    }
    *r = first;
    out->setting = lq->s_first;
    return ZM_OK;
}

/* Minimum fuel offers the lower settings only where the response model
 * answers: a setting the model cannot judge on an edge (heavy weather, low
 * power: the full solver would take milliseconds for each of thousands of
 * pieces) is left out there, which can only cost optimality, never a
 * deadline or a limit. The highest setting, and minimum time, use the
 * full solver where the model is outside. */
static int setting_flags(int first_feasible, int setting)
{
    return !first_feasible && setting > 0 ? ZM_LEG_MODEL_ONLY : 0;
}

static int grid_edge(void *ctx, int thread, int from, int to, double t_dep, int setting,
                     zm_edge *out)
{
    edge_ctx *c = ctx;
    edge_tls *tl = &c->tls[thread];
    zm_error *err = out->err;
    /* Settings come fastest first, each edge's in one thread (route_search.c
     * eval_cand). Every setting is sailed when the ship leaves the node;
     * when the lowest one is blocked by weather as every higher one was,
     * the wait (judge_leg) tries them all again, fastest first, at later
     * times. Minimum time stops at the first feasible setting, so reaching
     * the lowest means the higher ones were blocked; minimum fuel tries them
     * all and the flag says whether all were blocked by weather. */
    int last = setting == c->nsettings - 1;
    if (setting == 0)
        tl->higher_weather_blocked = 1;
    const double la1 = zm_grid_lat(c->grid, from), lo1 = zm_grid_lon(c->grid, from);
    const double la2 = zm_grid_lat(c->grid, to), lo2 = zm_grid_lon(c->grid, to);
    /* a lower setting of minimum fuel may stop once it cannot beat the best
     * setting found on the edge (route_search.c sets max_cost) */
    zm_leg_bound bound = {c->lambda, out->max_cost, c->max_sog_mps};
    zm_leg_bound wait_bound = {c->lambda, out->budget, c->max_sog_mps};
    zm_leg_geometry *geo = &tl->geo;
    if (!(tl->have_geo && geo->lat1_deg == la1 && geo->lon1_deg == lo1 && geo->lat2_deg == la2 &&
          geo->lon2_deg == lo2)) {
        tl->have_geo = 0;
        int rc = zm_leg_geometry_init(c->ev, la1, lo1, la2, lo2, geo, err);
        if (rc) {
            zm_error_prefix(err, "route search: ");
            return rc;
        }
        tl->have_geo = 1;
    }
    leg_question lq = {.ev = c->ev,
                       .wait = NULL,
                       .geo = geo,
                       .t_s = t_dep,
                       .s_first = setting,
                       .s_lo = setting,
                       .s_hi = setting,
                       .flags = setting_flags(c->first_feasible, setting),
                       .bound = isfinite(out->max_cost) ? &bound : NULL,
                       .wait_bound = NULL};
    leg_verdict lv;
    const zm_leg_result *r = &lv.r;
    int rc = judge_leg(&lq, &lv, &tl->fallbacks, err);
    if (!rc && r->given_up) {
        tl->higher_weather_blocked = 0;
        tl->given_up++;
        out->blocked = 1;
        out->t_arrive_s = r->leg.t_end_s;
        out->fuel_kg = r->leg.fuel_kg;
        return ZM_OK;
    }
    if (!rc && last && tl->higher_weather_blocked && r->block != ZM_BLOCK_NONE &&
        zm_block_is_weather(r->block) && c->wait.max_s > 0) {
        lq.wait = &c->wait;
        lq.s_lo = 0;
        lq.bound = NULL;
        lq.wait_bound = &wait_bound;
        rc = judge_leg(&lq, &lv, &tl->fallbacks, err);
    }
    if (rc) {
        zm_error_prefix(err, "route search: ");
        return rc;
    }
    tl->higher_weather_blocked &= r->block != ZM_BLOCK_NONE && zm_block_is_weather(r->block);
    out->blocked = r->block != ZM_BLOCK_NONE;
    if (out->blocked)
        zm_block_stats_note(&tl->bs, r);
    out->t_arrive_s = r->leg.t_end_s;
    out->fuel_kg = r->leg.fuel_kg;
    if (!out->blocked && r->leg.t_end_s > r->leg.t_start_s)
        tl->max_sog_mps =
            fmax(tl->max_sog_mps, r->leg.distance_m / (r->leg.t_end_s - r->leg.t_start_s));
    return ZM_OK;
}

int zm_route_threads(int requested)
{
    if (requested > 0)
        return requested < ZM_SEARCH_MAX_THREADS ? requested : ZM_SEARCH_MAX_THREADS;
    return 1;
}

/* Appends the leg judged as the search judged it (judge_leg): in cascade
 * mode at first_setting or, where blocked, the lower settings, and after a
 * wait all settings from `nominal` down; otherwise at first_setting alone.
 * When the leg is sailed below `nominal` or after a wait, the leg says why. */
static int append_leg(const zm_leg_evaluator *ev, const wait_policy *w, int cascade, double lat1,
                      double lon1, double lat2, double lon2, double t, int nominal,
                      int first_setting, zm_voyage *v, zm_error *err)
{
    int ns = zm_leg_evaluator_nsettings(ev), rc;
    zm_leg_result top;
    long fb = 0;
    int s0 = first_setting > nominal ? first_setting : nominal;
    zm_leg_geometry g;
    if ((rc = zm_leg_geometry_init(ev, lat1, lon1, lat2, lon2, &g, err)))
        return rc;
    const zm_leg_request tq = {.t_depart_s = t, .setting = nominal, .geometry = &g};
    if ((rc = zm_leg_evaluate(ev, &tq, &top, err)))
        return rc;
    /* without waiting first */
    leg_question lq = {.ev = ev,
                       .wait = NULL,
                       .geo = &g,
                       .t_s = t,
                       .s_first = s0,
                       .s_lo = s0,
                       .s_hi = cascade ? ns - 1 : s0,
                       .flags = setting_flags(cascade, s0)};
    leg_verdict lv;
    rc = judge_leg(&lq, &lv, &fb, err);
    /* the search waits only where its lowest setting is blocked by weather
     * (after every higher one was): then all settings again, fastest first */
    if (!rc && lv.r.block != ZM_BLOCK_NONE && zm_block_is_weather(lv.r.block) && w &&
        w->max_s > 0 && (cascade || s0 == ns - 1)) {
        lq.wait = w;
        lq.s_first = ns - 1;
        lq.s_lo = nominal;
        lq.s_hi = ns - 1;
        lq.flags = setting_flags(cascade, ns - 1);
        rc = judge_leg(&lq, &lv, &fb, err);
    }
    if (rc)
        return rc;
    zm_leg_result r = lv.r;
    int used = lv.setting;
    double wait = lv.wait_s;
    if (r.block != ZM_BLOCK_NONE) {
        /* the reason at the nominal setting, where the ship would sail:
         * the lower settings (slower, with less rudder flow) often block
         * earlier on the leg and for reasons of their own */
        if (top.block != ZM_BLOCK_NONE)
            r = top;
        char p0[40], when[32];
        zm_format_utc_minute(when, sizeof when, r.block_time_s);
        return zm_error_set(
            err, ZM_ENOTATTAINABLE, "%s%s%s at %s at %s%s", zm_block_name(r.block),
            r.block == ZM_BLOCK_SEAKEEPING && r.leg.safety_detail[0] ? ": " : "",
            r.block == ZM_BLOCK_SEAKEEPING ? r.leg.safety_detail : "",
            zm_format_position(p0, sizeof p0, r.block_lat_deg, r.block_lon_deg), when,
            w && w->max_s > 0 && zm_block_is_weather(r.block) ? ", and waiting does not help" : "");
    }
    zm_leg *legs = realloc(v->legs, (size_t)(v->nlegs + 1) * sizeof *legs);
    if (!legs)
        return zm_error_set(err, ZM_ENOMEM, "route: out of memory");
    v->legs = legs;
    zm_leg *leg = &v->legs[v->nlegs++];
    *leg = r.leg;
    leg->wait_s = wait;
    const char *why = top.block == ZM_BLOCK_SEAKEEPING && top.leg.safety_detail[0]
                          ? top.leg.safety_detail
                          : zm_block_name(top.block);
    if (wait > 0)
        snprintf(leg->reduced_because, sizeof leg->reduced_because, "waited %.0f h: %.60s",
                 wait / 3600, why);
    else if (used > nominal && top.block != ZM_BLOCK_NONE)
        snprintf(leg->reduced_because, sizeof leg->reduced_because, "%.70s at the higher setting",
                 why);
    return ZM_OK;
}

/* One leg of the voyage between consecutive waypoints (q's from and to,
 * leaving at q->t_depart_s) on its own grid: appends its legs to v. */
/* Marks the nodes of g within half_deg (of latitude; longitude scaled by
 * 1/cos) of the polyline through the coarse legs[0..n-1]. */
static void corridor_mask(const zm_grid *g, const zm_leg *legs, int n, double half_deg,
                          unsigned char *mask)
{
    double step = 0.5 * fmin(g->dlat_deg, g->dlon_deg);
    for (int k = 0; k < n; k++) {
        double la1 = legs[k].lat_start_deg, lo1 = legs[k].lon_start_deg;
        double la2 = legs[k].lat_end_deg, lo2 = legs[k].lon_end_deg;
        int m = (int)ceil(fmax(fabs(la2 - la1), fabs(lo2 - lo1)) / step) + 1;
        for (int i = 0; i <= m; i++) {
            double f = (double)i / m, la = la1 + f * (la2 - la1), lo = lo1 + f * (lo2 - lo1);
            double hw = half_deg / fmax(cos(la * M_PI / 180), 0.1);
            int j0 = (int)floor((la - half_deg - g->lat0_deg) / g->dlat_deg);
            int j1 = (int)ceil((la + half_deg - g->lat0_deg) / g->dlat_deg);
            int i0 = (int)floor((lo - hw - g->lon0_deg) / g->dlon_deg);
            int i1 = (int)ceil((lo + hw - g->lon0_deg) / g->dlon_deg);
            for (int j = j0 < 0 ? 0 : j0; j <= j1 && j < g->nlat; j++)
                for (int ii = i0 < 0 ? 0 : i0; ii <= i1 && ii < g->nlon; ii++)
                    mask[zm_grid_id(g, j, ii)] = 1;
        }
    }
}

/* The resolution of the coarse pass of a fine search, and the corridor's
 * half-width around the coarse route: a fine grid (finer than 0.25 deg) is
 * first searched at 4 x its spacing (at most 0.5 deg), then only within
 * max(1 deg, 2 coarse cells) of that route. */
#define CORRIDOR_BELOW_DEG 0.25

static int grid_segment(const zm_route_request *q, double lambda, const zm_voyage *coarse,
                        zm_voyage *v, zm_route_stats *stats, zm_error *err);

static int plan_segment(const zm_route_request *q, double lambda, zm_voyage *v,
                        zm_route_stats *stats, zm_error *err)
{
    if (q->corridor_route && q->corridor_route->nlegs > 0) {
        zm_route_request fq = *q;
        fq.corridor_deg = q->corridor_deg > 0 ? q->corridor_deg : 2.0;
        int before = v->nlegs;
        int rc = grid_segment(&fq, lambda, q->corridor_route, v, stats, err);
        /* A weight of minimum fuel whose route the corridor blocks counts
         * as late (lambda_search moves up): a slow route blocked there
         * (weather it cannot take, the forecast's end) is blocked on the
         * whole grid too, at several times the cost (45 s of a 0.1 deg
         * search on the demo voyage). */
        if (rc == ZM_ENOTATTAINABLE && lambda < 0) {
            zm_error_clear(err);
            v->nlegs = before;
            stats->corridor_fallbacks++;
            fq.corridor_route = NULL;
            rc = plan_segment(&fq, lambda, v, stats, err);
        }
        return rc;
    }
    int use = q->corridor_deg >= 0 && q->resolution_deg < CORRIDOR_BELOW_DEG;
    if (!use)
        return grid_segment(q, lambda, NULL, v, stats, err);
    zm_route_request cq = *q;
    cq.resolution_deg = fmin(4 * q->resolution_deg, 0.5);
    zm_voyage coarse;
    memset(&coarse, 0, sizeof coarse);
    int rc = grid_segment(&cq, lambda, NULL, &coarse, stats, err);
    if (rc == ZM_OK) {
        zm_route_request fq = *q;
        fq.corridor_deg = q->corridor_deg > 0 ? q->corridor_deg : fmax(1.0, 2 * cq.resolution_deg);
        int before = v->nlegs;
        rc = grid_segment(&fq, lambda, &coarse, v, stats, err);
        if (rc == ZM_ENOTATTAINABLE) {
            /* the corridor may miss a narrow passage the coarse grid cannot see */
            zm_error_clear(err);
            v->nlegs = before;
            stats->corridor_fallbacks++;
            rc = grid_segment(q, lambda, NULL, v, stats, err);
        }
    } else if (rc == ZM_ENOTATTAINABLE) {
        zm_error_clear(err);
        stats->corridor_fallbacks++;
        rc = grid_segment(q, lambda, NULL, v, stats, err);
    }
    zm_voyage_free(&coarse);
    return rc;
}

typedef struct progress_relay {
    const zm_route_request *q;
    char what[48];
} progress_relay;

static void relay_progress(void *ctx, long expansions, double fraction)
{
    const progress_relay *p = ctx;
    (void)expansions;
    p->q->progress(p->q->progress_user, p->what, fraction);
}

static int grid_segment(const zm_route_request *q, double lambda, const zm_voyage *coarse,
                        zm_voyage *v, zm_route_stats *stats, zm_error *err)
{
    if (!(q->resolution_deg > 0.005 && q->resolution_deg <= 5))
        return zm_error_set(err, ZM_EINVAL, "grid resolution must lie in (0.005, 5] deg, got %g",
                            q->resolution_deg);
    if (fabs(q->lat_from_deg) > 85 || fabs(q->lat_to_deg) > 85)
        return zm_error_set(err, ZM_ERANGE, "positions must lie within 85 S-85 N");
    /* Bounding box of the geodesic, longitudes unrolled from the start. */
    enum { NP = 65 };
    double la[NP], lo[NP];
    int rc = zm_geo_points(q->lat_from_deg, q->lon_from_deg, q->lat_to_deg, q->lon_to_deg, NP, la,
                           lo, err);
    if (rc)
        return rc;
    double la0 = la[0], la1 = la[0], lo0 = lo[0], lo1 = lo[0];
    for (int k = 1; k < NP; k++) {
        la0 = fmin(la0, la[k]);
        la1 = fmax(la1, la[k]);
        lo0 = fmin(lo0, lo[k]);
        lo1 = fmax(lo1, lo[k]);
    }
    double span = fmax(la1 - la0, lo1 - lo0);
    double margin = q->margin_deg > 0 ? q->margin_deg : zm_route_margin_deg(span);
    double res = q->resolution_deg;
    /* Both the departure and the destination are nodes: the spacing is the
     * requested resolution adjusted (by less than half a cell over the
     * span) to divide the span between them into whole cells. */
    double lon_to = lo[NP - 1];
    double dla = q->lat_to_deg - q->lat_from_deg, dlo = lon_to - q->lon_from_deg;
    int cj = (int)lround(fabs(dla) / res), cii = (int)lround(fabs(dlo) / res);
    zm_grid g;
    g.dlat_deg = cj > 0 ? fabs(dla) / cj : res;
    g.dlon_deg = cii > 0 ? fabs(dlo) / cii : res;
    double lat_lo = fmax(la0 - margin, -85), lat_hi = fmin(la1 + margin, 85);
    double lon_lo = lo0 - margin, lon_hi = lo1 + margin;
    int jn = (int)ceil((q->lat_from_deg - lat_lo) / g.dlat_deg);
    int in = (int)ceil((q->lon_from_deg - lon_lo) / g.dlon_deg);
    g.lat0_deg = q->lat_from_deg - jn * g.dlat_deg;
    g.lon0_deg = q->lon_from_deg - in * g.dlon_deg;
    g.nlat = (int)ceil((lat_hi - g.lat0_deg) / g.dlat_deg) + 1;
    g.nlon = (int)ceil((lon_hi - g.lon0_deg) / g.dlon_deg) + 1;
    stats->nlat = g.nlat;
    stats->nlon = g.nlon;
    stats->searches++;
    int start = zm_grid_id(&g, jn, in);
    int jg = jn + (dla >= 0 ? cj : -cj), ig = in + (dlo >= 0 ? cii : -cii);
    if (jg < 0 || jg >= g.nlat || ig < 0 || ig >= g.nlon)
        return zm_error_set(err, ZM_EINVAL, "destination outside the generated grid");
    int goal = zm_grid_id(&g, jg, ig);

    edge_ctx ec;
    memset(&ec, 0, sizeof ec);
    ec.ev = q->ev;
    ec.grid = &g;
    zm_search_opts o;
    memset(&o, 0, sizeof o);
    o.neighbourhood = q->neighbourhood ? q->neighbourhood : 16;
    o.nsettings = zm_leg_evaluator_nsettings(q->ev);
    o.lambda_kg_per_s = lambda;
    /* minimum time: a lower setting only where a higher one is blocked */
    o.first_feasible = lambda < 0;
    ec.first_feasible = o.first_feasible;
    ec.nsettings = o.nsettings;
    ec.wait.step_s = q->wait_step_s > 0 ? q->wait_step_s : 3 * 3600.0;
    ec.wait.max_s = q->max_wait_s;
    o.max_sog_mps = q->max_sog_mps > 0 ? q->max_sog_mps : zm_leg_evaluator_max_sog(q->ev);
    ec.lambda = lambda;
    ec.max_sog_mps = o.max_sog_mps;
    o.threads = zm_route_threads(q->threads);
    progress_relay pr;
    if (q->progress) {
        pr.q = q;
        snprintf(pr.what, sizeof pr.what, "%.2f deg grid%s", q->resolution_deg,
                 coarse ? " (corridor)" : "");
        o.progress = relay_progress;
        o.progress_ctx = &pr;
        q->progress(q->progress_user, pr.what, 0);
    }
    unsigned char *mask = NULL;
    if (coarse) {
        mask = calloc((size_t)g.nlat * (size_t)g.nlon, 1);
        if (!mask)
            return zm_error_set(err, ZM_ENOMEM, "route: out of memory for the corridor");
        corridor_mask(&g, coarse->legs, coarse->nlegs, q->corridor_deg, mask);
        mask[start] = mask[goal] = 1;
        long nm = 0;
        for (long k = 0; k < (long)g.nlat * g.nlon; k++)
            nm += mask[k];
        stats->corridor_nodes += nm;
        o.allowed = mask;
    }
    zm_search_result sr;
    zm_block_stats bs;
    for (;;) {
        rc = zm_search_run(&g, start, goal, q->t_depart_s, &o, grid_edge, &ec, &sr, err);
        memset(&bs, 0, sizeof bs);
        double fastest = 0;
        for (int k = 0; k < ZM_SEARCH_MAX_THREADS; k++) {
            zm_block_stats_merge(&bs, &ec.tls[k].bs);
            stats->solver_fallbacks += ec.tls[k].fallbacks;
            stats->edges_given_up += ec.tls[k].given_up;
            fastest = fmax(fastest, ec.tls[k].max_sog_mps);
        }
        stats->expansions += sr.expansions;
        stats->edges_evaluated += sr.edges_evaluated;
        stats->edges_pruned += sr.edges_pruned;
        /* A* is exact only if no edge is faster than its bound: should one
         * be (never seen; leg.c says why), search again as Dijkstra. */
        if (!(o.max_sog_mps > 0 && fastest > o.max_sog_mps))
            break;
        stats->bound_reruns++;
        if (rc == ZM_OK)
            zm_search_result_free(&sr);
        zm_error_clear(err);
        memset(ec.tls, 0, sizeof ec.tls);
        o.max_sog_mps = ec.max_sog_mps = 0;
    }
    free(mask);
    if (rc == ZM_ENOTATTAINABLE)
        return zm_block_stats_message(
            &bs, "", "no route reaches the destination within the search grid", err);
    if (rc)
        return rc;
    for (int k = 0; k + 1 < sr.nnodes && !rc; k++)
        rc = append_leg(q->ev, &ec.wait, o.first_feasible, zm_grid_lat(&g, sr.nodes[k]),
                        zm_grid_lon(&g, sr.nodes[k]), zm_grid_lat(&g, sr.nodes[k + 1]),
                        zm_grid_lon(&g, sr.nodes[k + 1]),
                        k ? v->legs[v->nlegs - 1].t_end_s : q->t_depart_s, 0, sr.settings[k], v,
                        err);
    zm_search_result_free(&sr);
    return rc;
}

/* One search per segment between the waypoints (departure, the --via
 * points, destination), each leaving when the previous arrives, all with
 * the same cost (time, or fuel + lambda time). Adds its counts to stats. */
static int plan(const zm_route_request *q, double lambda, const char *name, zm_voyage *v,
                zm_route_stats *stats, zm_error *err)
{
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", name);
    if (q->nvia < 0 || q->nvia > ZM_ROUTE_MAX_VIA)
        return zm_error_set(err, ZM_EINVAL, "between 0 and %d intermediate waypoints, got %d",
                            ZM_ROUTE_MAX_VIA, q->nvia);
    int rc = ZM_OK;
    double plat = q->lat_from_deg, plon = q->lon_from_deg;
    for (int k = 0; k <= q->nvia && !rc; k++) {
        zm_route_request sq = zm_segment_request(
            q, k, plat, plon, v->nlegs ? v->legs[v->nlegs - 1].t_end_s : q->t_depart_s);
        int before = v->nlegs;
        rc = plan_segment(&sq, lambda, v, stats, err);
        if (rc)
            zm_segment_error(q, k, &sq, rc, err);
        if (!rc && v->nlegs == before)
            rc = zm_error_set(err, ZM_EINVAL, "segment %d: waypoint repeats the previous one",
                              k + 1);
        plat = sq.lat_to_deg;
        plon = sq.lon_to_deg;
    }
    if (rc) {
        zm_voyage_free(v);
        return rc;
    }
    zm_voyage_totals(v, zm_leg_evaluator_ship(q->ev)->engine.co2_per_fuel);
    return ZM_OK;
}

static double since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

/* The optimum is never worse than its baselines: a grid path is a few
 * tenths of a percent longer than the geodesic it approximates, so in
 * gentle weather the great circle or rhumb line (through the same
 * waypoints, with the same voluntary speed reduction and waiting) can beat
 * it. Minimum time (eta_s <= 0): the baselines at the highest setting;
 * minimum fuel: at each setting that arrives by eta_s. A better baseline
 * replaces the route, and the route says so. */
static void keep_best_baseline(const zm_route_request *q, double eta_s, zm_voyage *v)
{
    if (q->grid_path_only)
        return;
    int ns = eta_s > 0 ? zm_leg_evaluator_nsettings(q->ev) : 1;
    for (int kind = 0; kind < 2; kind++) {
        zm_baseline_path path; /* the same at every setting: found once */
        zm_error pe = {0};
        if (zm_route_baseline_path(q, (zm_baseline)kind, 10 * 1852.0, &path, &pe) != ZM_OK)
            continue;
        for (int s = 0; s < ns; s++) {
            zm_voyage b;
            zm_error e = {0};
            if (zm_route_baseline_sail(q, &path, s, &b, &e) != ZM_OK)
                continue;
            int better = eta_s > 0 ? b.t_arrive_s <= eta_s && b.fuel_kg < v->fuel_kg
                                   : b.t_arrive_s < v->t_arrive_s;
            if (!better) {
                zm_voyage_free(&b);
                continue;
            }
            char name[96];
            snprintf(name, sizeof name, "%s", v->name);
            double dt = v->t_arrive_s - b.t_arrive_s, df = v->fuel_kg - b.fuel_kg;
            zm_warnings w = v->warnings;
            zm_voyage_free(v);
            *v = b;
            v->warnings = w;
            zm_warn(&v->warnings,
                    "the %s beats the best grid path (by %.2f h, %.3f t): the route follows it",
                    kind ? "rhumb line" : "great circle", dt / 3600, df / 1000);
            snprintf(v->name, sizeof v->name, "%s", name);
        }
        zm_baseline_path_free(&path);
    }
}

int zm_route_min_time(const zm_route_request *q, zm_voyage *v, zm_route_stats *stats, zm_error *err)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    memset(stats, 0, sizeof *stats);
    int rc = plan(q, -1, "minimum time", v, stats, err);
    if (!rc)
        keep_best_baseline(q, 0, v);
    stats->wall_s = since(&t0);
    return rc;
}

/* The weight search of minimum fuel stops once the best route meeting the
 * deadline arrives within this fraction of the voyage's duration of it
 * (0.25 %: 0.55 h on the 220 h demo voyage; at the cubic power law the
 * fuel it could still save is about twice that fraction), once the
 * bracket is within 1 % of the weight (the arrival is a step function of
 * lambda: the routes change little below that), or after FUEL_MAX_ITER
 * weights. */
#define FUEL_SLACK_FRAC 2.5e-3
/* The half-width [deg] of minimum fuel's corridor on grids finer than 0.25
 * deg, around the 0.25 deg grid's route and the fine minimum-time route
 * (1.6 cells of the 0.25 deg grid; 2 deg around the 1 deg grid's, see
 * zm_route_min_fuel). On the 0.1 deg demo voyage 0.3, 0.4 and 0.5 deg give
 * the same route, in 7.9, 8.4 and 10.5 s. */
#define FUEL_CORRIDOR_FINE_DEG 0.4
#define FUEL_MAX_ITER 10

/* One weight: plans fuel + lambda time. *late is 1 when the route misses
 * the deadline or no route exists (a slow route may run out of the
 * forecast, or into weather it cannot take); a route meeting it replaces
 * *best when it burns less. */
static int try_lambda(const zm_route_request *q, double lambda, double eta_s, zm_voyage *best,
                      double *arrive_s, int *late, zm_route_stats *stats, zm_error *err)
{
    zm_voyage c;
    int rc = plan(q, lambda, "minimum fuel", &c, stats, err);
    *late = 1;
    *arrive_s = INFINITY;
    if (rc == ZM_ENOTATTAINABLE) {
        zm_error_clear(err);
        return ZM_OK;
    }
    if (rc)
        return rc;
    *arrive_s = c.t_arrive_s;
    *late = c.t_arrive_s > eta_s;
    if (!*late && c.fuel_kg < best->fuel_kg) {
        zm_voyage_free(best);
        *best = c;
    } else
        zm_voyage_free(&c);
    return ZM_OK;
}

/* A bracket of the weight: lo's route is late (arriving t_lo; INFINITY
 * when there is none, NAN when unknown), hi's meets the deadline (t_hi,
 * NAN when unknown). */
typedef struct lambda_bracket {
    double lo, hi, t_lo, t_hi;
} lambda_bracket;

/* Doubles br->hi (at most max_tries searches) until its route meets the
 * deadline; *met says whether one did. */
static int lambda_upper(const zm_route_request *q, double eta_s, zm_voyage *best,
                        lambda_bracket *br, int max_tries, int *met, zm_route_stats *stats,
                        zm_error *err)
{
    *met = 0;
    for (int k = 0; k < max_tries; k++) {
        double t;
        int late, rc = try_lambda(q, br->hi, eta_s, best, &t, &late, stats, err);
        if (rc)
            return rc;
        if (!late) {
            br->t_hi = t;
            *met = 1;
            return ZM_OK;
        }
        br->lo = br->hi;
        br->t_lo = t;
        br->hi *= 2;
    }
    return ZM_OK;
}

/* Narrows the bracket towards the smallest weight that meets the deadline,
 * aiming at the middle of the accepted window before it: regula falsi on
 * the arrival time with the Illinois modification (an end kept twice has
 * its excess halved) where both ends' arrivals are known, bisection where a
 * step lands within 5 % of an end (the arrival is a step function of
 * lambda), steps down from the upper end where only its arrival is known.
 * Stops when the best route arrives within FUEL_SLACK_FRAC of duration_s
 * before the deadline, when the bracket is within 1 % of its upper end, or
 * after max_iter searches. */
static int lambda_refine(const zm_route_request *q, double eta_s, double duration_s,
                         zm_voyage *best, lambda_bracket *br, int max_iter, zm_route_stats *stats,
                         zm_error *err)
{
    /* aimed at the middle of the accepted window before the deadline */
    double aim_s = eta_s - 0.5 * FUEL_SLACK_FRAC * duration_s;
    double f_lo = isfinite(br->t_lo) ? br->t_lo - aim_s : (double)NAN;
    double f_hi = br->t_hi == br->t_hi ? br->t_hi - aim_s : (double)NAN;
    double prev = NAN, t_prev = NAN; /* the upper end before the last, while lo is unknown */
    double step = 0.01;              /* relative step down from hi on a plateau */
    int kept = 0;                    /* +1: lo kept at the last step, -1: hi */
    for (int k = 0; k < max_iter; k++) {
        if (eta_s - best->t_arrive_s <= FUEL_SLACK_FRAC * duration_s ||
            br->hi - br->lo <= 1e-2 * br->hi)
            break;
        double lo = br->lo, hi = br->hi, x = 0.5 * (lo + hi);
        if (f_lo == f_lo && f_hi == f_hi && f_lo > f_hi) {
            double y = hi - f_hi * (hi - lo) / (f_hi - f_lo);
            if (y > lo + 0.05 * (hi - lo) && y < hi - 0.05 * (hi - lo))
                x = y;
        } else if (f_hi == f_hi && br->t_hi > q->t_depart_s) {
            /* Only the upper end's arrival known: the secant through the
             * last two upper ends where their arrivals differ, else the
             * cubic law's weight for the aim (lambda_estimate) scaled from
             * hi; at least `step` below hi (1 %, the bracket's stopping
             * width, doubled on each plateau of the arrival), at most half. */
            double y;
            if (prev == prev && t_prev != br->t_hi) {
                y = hi + (aim_s - br->t_hi) * (hi - prev) / (br->t_hi - t_prev);
                if (y < 0.9 * hi) /* a nearly flat secant: a late or blocked route far off */
                    y = 0.9 * hi;
            } else {
                double r = (br->t_hi - q->t_depart_s) / (aim_s - q->t_depart_s);
                y = hi * r * r * r;
            }
            if (!(y <= hi * (1 - step)))
                y = hi * (1 - step);
            if (y < 0.5 * hi)
                y = 0.5 * hi;
            if (y > lo + 0.05 * (hi - lo))
                x = y;
        }
        double t;
        int late, rc = try_lambda(q, x, eta_s, best, &t, &late, stats, err);
        if (rc)
            return rc;
        double f = isfinite(t) ? t - aim_s : (double)NAN;
        if (late) {
            br->lo = x;
            br->t_lo = t;
            f_lo = f;
            if (kept == -1 && f_hi == f_hi)
                f_hi *= 0.5;
            kept = -1;
        } else {
            if (t == br->t_hi)
                step *= 2;
            prev = br->hi;
            t_prev = br->t_hi;
            br->hi = x;
            br->t_hi = t;
            f_hi = f;
            if (kept == 1 && f_lo == f_lo)
                f_lo *= 0.5;
            kept = 1;
        }
    }
    return ZM_OK;
}

/* The weight at which a route of the fastest one's fuel F and duration T
 * would arrive at the deadline, duration D, if fuel per distance went with
 * the square of the speed (power with its cube, the propeller law): fuel
 * F (T/D)^2 over D, whose slope -dF/dD = 2 F T^2 / D^3 is the weight
 * (Lagrange's multiplier of the deadline). Weather and the discrete
 * settings bend the law; it places the first search (on the demo voyage
 * 0.51 kg/s against the 0.48-0.49 found), and lambda_refine scales by the
 * same law while only the upper end's arrival is known. */
static double lambda_estimate(double fuel_kg, double t_s, double duration_s)
{
    double r = t_s / duration_s;
    return t_s > 0 && duration_s > 0 ? 2 * fuel_kg * r * r / duration_s : 1.0;
}

/* The whole weight search on q's grid from lam_est: if its route is late,
 * a bracket upwards; if it meets the deadline, downwards (towards 0, the
 * least fuel at any speed, tried where the weights met fall below a
 * quarter of lam_est); then refined. */
static int lambda_search(const zm_route_request *q, double eta_s, double duration_s, double lam_est,
                         zm_voyage *best, lambda_bracket *br, int max_iter, zm_route_stats *stats,
                         zm_error *err)
{
    double t;
    int late, met, rc = try_lambda(q, lam_est, eta_s, best, &t, &late, stats, err);
    if (rc)
        return rc;
    if (late) {
        br->lo = lam_est;
        br->t_lo = t;
        br->hi = 2 * lam_est;
        br->t_hi = NAN;
        if ((rc = lambda_upper(q, eta_s, best, br, 16, &met, stats, err)) || !met)
            return rc; /* not met: only the fastest route meets the deadline */
        return lambda_refine(q, eta_s, duration_s, best, br, max_iter, stats, err);
    }
    br->lo = 0;
    br->t_lo = NAN; /* unknown */
    br->hi = lam_est;
    br->t_hi = t;
    if ((rc = lambda_refine(q, eta_s, duration_s, best, br, max_iter, stats, err)))
        return rc;
    if (br->lo == 0 && br->hi < 0.25 * lam_est) { /* a loose deadline: the least fuel */
        if ((rc = try_lambda(q, 0, eta_s, best, &t, &late, stats, err)))
            return rc;
        if (!late) {
            br->hi = 0;
            br->t_hi = t;
        } else
            br->t_lo = t;
    }
    return ZM_OK;
}

/* Least fuel arriving by eta_s: Lagrangian relaxation of the deadline. The
 * search minimises fuel + lambda * time over the engine settings leg by leg;
 * lambda = 0 is the least fuel regardless of time, a large lambda the
 * fastest route. The smallest weight whose route still arrives by the
 * deadline is found by lambda_search (arrival time falls as lambda grows).
 * The first weight is lambda_estimate's. On a grid finer than 1 deg the
 * weight is first sought on the 1 deg grid (each of its searches costs a
 * fraction of a fine one), then on each finer level (0.25 deg where the
 * grid is finer than that, then the grid asked for) from the last level's
 * upper end with at most six more searches (three to bracket, three to
 * refine), within a corridor of the last level's route. */
int zm_route_min_fuel(const zm_route_request *q, double eta_s, zm_voyage *v, zm_route_stats *stats,
                      zm_error *err)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    memset(stats, 0, sizeof *stats);
    memset(v, 0, sizeof *v);
    if (!(eta_s > q->t_depart_s))
        return zm_error_set(err, ZM_EINVAL, "the arrival deadline must lie after the departure");
    zm_voyage fast;
    int rc = plan(q, -1, "minimum time", &fast, stats, err);
    if (rc)
        return rc;
    keep_best_baseline(q, 0, &fast); /* the fastest route, as zm_route_min_time gives it */
    if (fast.t_arrive_s > eta_s) {
        double late = fast.t_arrive_s - eta_s;
        zm_voyage_free(&fast);
        return zm_error_set(err, ZM_ENOTATTAINABLE,
                            "the deadline cannot be met: the fastest route arrives %.1f h late",
                            late / 3600);
    }
    double T = fast.t_arrive_s - fast.t_depart_s, duration = eta_s - q->t_depart_s;
    double lam0 = lambda_estimate(fast.fuel_kg, T, duration);
    zm_voyage best = fast; /* meets the deadline, whatever happens below */
    lambda_bracket br;
    /* The grids of the weight search, coarse to fine: 1 deg, then 0.25 deg
     * on grids finer than that, then the grid asked for. */
    double level[3];
    int nlev = 0;
    if (q->resolution_deg < 1.0 && q->corridor_deg >= 0) {
        level[nlev++] = 1.0;
        if (q->resolution_deg < CORRIDOR_BELOW_DEG - 1e-9)
            level[nlev++] = CORRIDOR_BELOW_DEG;
    }
    level[nlev++] = q->resolution_deg;
    if (nlev == 1) {
        rc = lambda_search(q, eta_s, duration, lam0, &best, &br, FUEL_MAX_ITER, stats, err);
    } else {
        /* the coarse levels' routes only place the bracket and the next
         * level's corridor: prev, the best of the last level */
        zm_voyage prev;
        memset(&prev, 0, sizeof prev);
        prev.fuel_kg = prev.t_arrive_s = INFINITY;
        /* the fastest route's legs (best owns them until a level replaces it) */
        int fast_nlegs = fast.nlegs;
        zm_leg *fast_legs = malloc(((size_t)fast_nlegs + 1) * sizeof *fast_legs);
        if (fast_legs)
            memcpy(fast_legs, fast.legs, (size_t)fast_nlegs * sizeof *fast_legs);
        zm_route_request cq = *q;
        cq.resolution_deg = level[0];
        rc = lambda_search(&cq, eta_s, duration, lam0, &prev, &br, FUEL_MAX_ITER, stats, err);
        for (int k = 1; k < nlev && !rc; k++) {
            int final = k == nlev - 1;
            zm_voyage here; /* this level's best (the final level's is best) */
            memset(&here, 0, sizeof here);
            here.fuel_kg = here.t_arrive_s = INFINITY;
            zm_voyage *dst = final ? &best : &here;
            /* The searches keep within the corridor of the last level's
             * route and of the fine minimum-time route: 2 deg from the 1 deg
             * grid's (which alone may pass the storm on a worse side: on the
             * demo voyage its corridor costs 3.5 % more fuel at 0.25 deg
             * than the whole grid; with the fastest route's corridor as
             * well, the same route), FUEL_CORRIDOR_FINE_DEG from the 0.25
             * deg grid's. Out of memory for the union: the whole grid. */
            zm_route_request fqq = *q;
            fqq.resolution_deg = level[k];
            zm_voyage both;
            memset(&both, 0, sizeof both);
            both.legs = malloc(((size_t)prev.nlegs + (size_t)fast_nlegs + 1) * sizeof *both.legs);
            if (both.legs && fast_legs) {
                if (prev.nlegs)
                    memcpy(both.legs, prev.legs, (size_t)prev.nlegs * sizeof *both.legs);
                memcpy(both.legs + prev.nlegs, fast_legs, (size_t)fast_nlegs * sizeof *both.legs);
                both.nlegs = prev.nlegs + fast_nlegs;
            }
            fqq.corridor_route = both.nlegs > 0 ? &both : NULL;
            if (!(fqq.corridor_deg > 0))
                fqq.corridor_deg = level[k - 1] >= 1.0 ? 2.0 : FUEL_CORRIDOR_FINE_DEG;
            /* the finer grid's routes are a little shorter: the coarser
             * upper end first, a bracket's lower end that then meets the
             * deadline as well moves down */
            lambda_bracket fb = {br.lo, br.hi, (double)NAN, (double)NAN};
            int met = 0;
            if (br.hi == 0) { /* lambda 0 met the deadline on the coarser grid */
                double t;
                int late;
                rc = try_lambda(&fqq, 0, eta_s, dst, &t, &late, stats, err);
                met = !late;
                if (late) {
                    fb.hi = lam0;
                    fb.t_lo = t;
                }
            }
            if (!rc && !met)
                rc = lambda_upper(&fqq, eta_s, dst, &fb, 3, &met, stats, err);
            if (!rc && met && fb.hi > 0)
                rc = lambda_refine(&fqq, eta_s, duration, dst, &fb, 3, stats, err);
            br = fb;
            zm_voyage_free(&both);
            if (!final) {
                if (here.nlegs > 0) { /* else the corridor of the last level's route */
                    zm_voyage_free(&prev);
                    prev = here;
                } else
                    zm_voyage_free(&here);
            }
        }
        zm_voyage_free(&prev);
        free(fast_legs);
    }
    if (rc) {
        zm_voyage_free(&best);
        return rc;
    }
    snprintf(best.name, sizeof best.name, "minimum fuel");
    zm_warn(&best.warnings,
            "deadline met by Lagrangian relaxation (fuel + lambda time, lambda %.4g kg/s): "
            "arrives %.2f h before the deadline",
            br.hi, (eta_s - best.t_arrive_s) / 3600);
    keep_best_baseline(q, eta_s, &best);
    *v = best;
    stats->wall_s = since(&t0);
    return ZM_OK;
}

static void keep_best_baseline(const zm_route_request *q, double eta_s, zm_voyage *v);

/* The front of arrival time against fuel by the same relaxation as
 * minimum fuel: each weight lambda on time gives the route minimising
 * fuel + lambda time, a point of the front's convex hull (points inside
 * the hull's dents are not found this way: said in route.h). The weights
 * run geometrically from one where time dominates (8 x the fastest route's
 * mean fuel rate) down to zero (least fuel at any arrival the forecast
 * covers). */
int zm_route_pareto(const zm_route_request *q, int npoints, zm_voyage **out, int *nout,
                    zm_route_stats *stats, zm_error *err)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    memset(stats, 0, sizeof *stats);
    *out = NULL;
    *nout = 0;
    if (npoints < 2 || npoints > 64)
        return zm_error_set(err, ZM_EINVAL, "the Pareto front takes 2-64 points, got %d", npoints);
    zm_voyage *v = calloc((size_t)npoints + 1, sizeof *v);
    if (!v)
        return zm_error_set(err, ZM_ENOMEM, "Pareto front: out of memory");
    int n = 0, rc = plan(q, -1, "minimum time", &v[0], stats, err);
    if (rc) {
        free(v);
        return rc;
    }
    keep_best_baseline(q, 0, &v[0]);
    n = 1;
    double T = v[0].t_arrive_s - v[0].t_depart_s;
    double lam_top = 8 * (T > 0 ? v[0].fuel_kg / T : 1.0);
    for (int k = 0; k < npoints - 1 && !rc; k++) {
        /* the last weight is 0; the others lam_top / 4^k */
        double lam = k == npoints - 2 ? 0 : lam_top * pow(0.25, k);
        zm_voyage c;
        rc = plan(q, lam, "Pareto", &c, stats, err);
        if (rc == ZM_ENOTATTAINABLE) { /* too slow for the forecast: the front ends */
            zm_error_clear(err);
            rc = ZM_OK;
            continue;
        }
        if (rc)
            break;
        snprintf(c.name, sizeof c.name, "lambda %.4g kg/s", lam);
        v[n++] = c;
    }
    if (rc) {
        for (int k = 0; k < n; k++)
            zm_voyage_free(&v[k]);
        free(v);
        return rc;
    }
    /* keep the non-dominated points, by arrival; drop repeats */
    int m = 0;
    for (int a = 0; a < n; a++) {
        int dominated = 0;
        for (int b = 0; b < n && !dominated; b++) {
            if (a == b)
                continue;
            int le = v[b].t_arrive_s <= v[a].t_arrive_s && v[b].fuel_kg <= v[a].fuel_kg;
            int lt = v[b].t_arrive_s < v[a].t_arrive_s || v[b].fuel_kg < v[a].fuel_kg;
            /* equal points: keep the first */
            dominated = le && (lt || b < a);
        }
        if (dominated)
            zm_voyage_free(&v[a]);
        else
            v[m++] = v[a];
    }
    for (int a = 1; a < m; a++) /* insertion sort by arrival */
        for (int b = a; b > 0 && v[b].t_arrive_s < v[b - 1].t_arrive_s; b--) {
            zm_voyage t = v[b];
            v[b] = v[b - 1];
            v[b - 1] = t;
        }
    *out = v;
    *nout = m;
    stats->wall_s = since(&t0);
    return ZM_OK;
}

int zm_route_polyline(const zm_leg_evaluator *ev, const double *lat, const double *lon, int n,
                      double t_depart_s, int setting, double leg_m, double max_wait_s,
                      const char *name, zm_voyage *v, zm_error *err)
{
    const wait_policy w = {3 * 3600.0, max_wait_s > 0 ? max_wait_s : 0};
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", name);
    if (!(leg_m > 0))
        return zm_error_set(err, ZM_EINVAL, "%s: leg length must be positive", name);
    if (n < 2)
        return zm_error_set(err, ZM_EINVAL, "%s: needs at least 2 points, got %d", name, n);
    int ns = zm_leg_evaluator_nsettings(ev);
    if (setting < 0 || setting >= ns)
        return zm_error_set(err, ZM_EINVAL, "%s: setting %d out of range 0-%d", name, setting,
                            ns - 1);
    int rc = ZM_OK;
    double t = t_depart_s;
    for (int k = 0; k + 1 < n && !rc; k++) {
        double s, a1, a2;
        if ((rc = zm_geo_inverse(lat[k], lon[k], lat[k + 1], lon[k + 1], &s, &a1, &a2, err)))
            break;
        int m = (int)ceil(s / leg_m);
        if (m < 1)
            m = 1;
        double plat = lat[k], plon = lon[k];
        for (int j = 1; j <= m && !rc; j++) {
            double qlat = lat[k + 1], qlon = lon[k + 1], az;
            if (j < m &&
                (rc = zm_geo_direct(lat[k], lon[k], a1, s * j / m, &qlat, &qlon, &az, err)))
                break;
            rc = append_leg(ev, &w, 1, plat, plon, qlat, qlon, t, setting, setting, v, err);
            if (rc == ZM_ENOTATTAINABLE) {
                char why[ZM_ERROR_MSG_LEN];
                snprintf(why, sizeof why, "%s", err->msg);
                rc = zm_error_set(err, ZM_ENOTATTAINABLE, "the %s is blocked at every setting: %s",
                                  name, why);
            }
            if (!rc) {
                t = v->legs[v->nlegs - 1].t_end_s;
                plat = qlat;
                plon = qlon;
            }
        }
    }
    if (rc) {
        zm_voyage_free(v);
        return rc;
    }
    zm_voyage_totals(v, zm_leg_evaluator_ship(ev)->engine.co2_per_fuel);
    return ZM_OK;
}

int zm_route_great_circle(const zm_leg_evaluator *ev, double lat1, double lon1, double lat2,
                          double lon2, double t_depart_s, int setting, double leg_m, zm_voyage *v,
                          zm_error *err)
{
    const double lat[2] = {lat1, lat2}, lon[2] = {lon1, lon2};
    return zm_route_polyline(ev, lat, lon, 2, t_depart_s, setting, leg_m, 0, "great circle", v,
                             err);
}

/* The great-circle baseline where the evaluator has a land mask: each
 * segment between waypoints is the shortest path clear of land at the
 * evaluator's coast distance (zm_seapath_find: the geodesic itself where it
 * is clear), as a planner draws a great-circle route round a cape. */
static int sea_path(const zm_landmask *land, double coast_m, const double *wl, const double *wo,
                    int nw, zm_baseline_path *out, zm_error *err)
{
    int np = 0, rc = ZM_OK;
    double *lat = NULL, *lon = NULL;
    zm_seapath_opts so;
    memset(&so, 0, sizeof so);
    so.safety_m = coast_m;
    for (int k = 0; k + 1 < nw && !rc; k++) {
        zm_seapath p;
        if ((rc = zm_seapath_find(land, wl[k], wo[k], wl[k + 1], wo[k + 1], &so, &p, err))) {
            char why[ZM_ERROR_MSG_LEN];
            snprintf(why, sizeof why, "%s", err->msg);
            if (nw > 2)
                zm_error_set(err, rc, "great circle, segment %d of %d: %s", k + 1, nw - 1, why);
            else
                zm_error_set(err, rc, "great circle: %s", why);
            break;
        }
        double *a = realloc(lat, (size_t)(np + p.n) * sizeof *a), *b;
        if (a)
            lat = a;
        b = realloc(lon, (size_t)(np + p.n) * sizeof *b);
        if (b)
            lon = b;
        if (!a || !b) {
            zm_seapath_free(&p);
            rc = zm_error_set(err, ZM_ENOMEM, "great circle: out of memory");
            break;
        }
        int skip = np > 0; /* the joint is the previous segment's last point */
        double shift = skip ? lon[np - 1] - p.lon_deg[0] : 0;
        for (int i = skip; i < p.n; i++) {
            lat[np] = p.lat_deg[i];
            lon[np++] = p.lon_deg[i] + shift;
        }
        zm_seapath_free(&p);
    }
    if (!rc) {
        int turns = np - nw;
        char name[96];
        if (turns > 0)
            snprintf(name, sizeof name, "great circle (clear of land, %d turning point%s)", turns,
                     turns == 1 ? "" : "s");
        else
            snprintf(name, sizeof name, "great circle");
        snprintf(out->name, sizeof out->name, "%s", name);
        out->lat_deg = lat;
        out->lon_deg = lon;
        out->n = np;
        return ZM_OK;
    }
    free(lat);
    free(lon);
    return rc;
}

int zm_route_baseline_path(const zm_route_request *q, zm_baseline kind, double leg_m,
                           zm_baseline_path *out, zm_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(leg_m > 0))
        return zm_error_set(err, ZM_EINVAL, "baseline: leg length must be positive");
    if (q->nvia < 0 || q->nvia > ZM_ROUTE_MAX_VIA)
        return zm_error_set(err, ZM_EINVAL, "between 0 and %d intermediate waypoints, got %d",
                            ZM_ROUTE_MAX_VIA, q->nvia);
    double wl[ZM_ROUTE_MAX_VIA + 2], wo[ZM_ROUTE_MAX_VIA + 2];
    int nw = 0;
    wl[nw] = q->lat_from_deg;
    wo[nw++] = q->lon_from_deg;
    for (int k = 0; k < q->nvia; k++) {
        wl[nw] = q->via_lat_deg[k];
        wo[nw++] = q->via_lon_deg[k];
    }
    wl[nw] = q->lat_to_deg;
    wo[nw++] = q->lon_to_deg;
    const char *name = kind == ZM_BASELINE_RHUMB ? "rhumb line" : "great circle";
    double coast_m = 0;
    const zm_landmask *land = zm_leg_evaluator_land(q->ev, &coast_m);
    out->leg_m = leg_m;
    if (kind == ZM_BASELINE_GREAT_CIRCLE && land)
        return sea_path(land, coast_m, wl, wo, nw, out, err);
    if (kind == ZM_BASELINE_GREAT_CIRCLE) {
        out->lat_deg = malloc((size_t)nw * sizeof *out->lat_deg);
        out->lon_deg = malloc((size_t)nw * sizeof *out->lon_deg);
        if (!out->lat_deg || !out->lon_deg) {
            zm_baseline_path_free(out);
            return zm_error_set(err, ZM_ENOMEM, "great circle: out of memory");
        }
        memcpy(out->lat_deg, wl, (size_t)nw * sizeof *wl);
        memcpy(out->lon_deg, wo, (size_t)nw * sizeof *wo);
        out->n = nw;
        snprintf(out->name, sizeof out->name, "%s", name);
        return ZM_OK;
    }
    /* rhumb line: each segment's own points, leg_m apart; a geodesic chord
     * of 10 nm departs from the loxodrome by metres only */
    int cap = 0, np = 0, rc = ZM_OK;
    double *lat = NULL, *lon = NULL;
    for (int k = 0; k + 1 < nw && !rc; k++) {
        double s;
        if ((rc = zm_rhumb_inverse(wl[k], wo[k], wl[k + 1], wo[k + 1], &s, NULL, err)))
            break;
        int m = (int)ceil(s / leg_m) + 1;
        if (m < 2)
            m = 2;
        if (np + m > cap) {
            cap = 2 * (np + m);
            double *a = realloc(lat, (size_t)cap * sizeof *a), *b;
            if (a)
                lat = a;
            b = realloc(lon, (size_t)cap * sizeof *b);
            if (b)
                lon = b;
            if (!a || !b) {
                rc = zm_error_set(err, ZM_ENOMEM, "rhumb line: out of memory");
                break;
            }
        }
        /* the segment's first point is the previous segment's last */
        int skip = np > 0;
        double *tl = lat + np - skip, *to = lon + np - skip;
        double keep_l = skip ? tl[0] : 0, keep_o = skip ? to[0] : 0;
        if ((rc = zm_rhumb_points(wl[k], wo[k], wl[k + 1], wo[k + 1], m, tl, to, err)))
            break;
        if (skip) { /* keep the unrolled longitude of the joint */
            double shift = keep_o - to[0];
            for (int i = 0; i < m; i++)
                to[i] += shift;
            tl[0] = keep_l;
        }
        np += m - skip;
    }
    if (rc) {
        free(lat);
        free(lon);
        return rc;
    }
    out->lat_deg = lat;
    out->lon_deg = lon;
    out->n = np;
    out->leg_m = 2 * leg_m; /* the points are leg_m apart already */
    out->rhumb = 1;
    snprintf(out->name, sizeof out->name, "%s", name);
    return ZM_OK;
}

int zm_route_baseline_sail(const zm_route_request *q, const zm_baseline_path *p, int setting,
                           zm_voyage *v, zm_error *err)
{
    memset(v, 0, sizeof *v);
    int rc = zm_route_polyline(q->ev, p->lat_deg, p->lon_deg, p->n, q->t_depart_s, setting,
                               p->leg_m, q->max_wait_s, p->name, v, err);
    v->rhumb = p->rhumb;
    return rc;
}

void zm_baseline_path_free(zm_baseline_path *p)
{
    if (!p)
        return;
    free(p->lat_deg);
    free(p->lon_deg);
    p->lat_deg = p->lon_deg = NULL;
    p->n = 0;
}

int zm_route_baseline(const zm_route_request *q, zm_baseline kind, int setting, double leg_m,
                      zm_voyage *v, zm_error *err)
{
    zm_baseline_path p;
    memset(v, 0, sizeof *v);
    int rc = zm_route_baseline_path(q, kind, leg_m, &p, err);
    if (rc)
        return rc;
    rc = zm_route_baseline_sail(q, &p, setting, v, err);
    zm_baseline_path_free(&p);
    return rc;
}

/* Between two settings of the same mode, the one that brings the baseline
 * in at eta: secant steps on the setting's value against the arrival (the
 * arrival falls with the value), each a voyage with a response model built
 * for that value alone (no cache: the values are the deadline's own), at
 * most FIT_TRIES of them, stopping within FIT_SLACK of the duration before
 * eta. *v holds the voyage at hi (arriving by eta) and is replaced by a
 * better one that still arrives by eta; *value says at which value. A trial
 * that is blocked (this one setting has no voluntary speed reduction) or
 * late moves the lower end up. Errors only narrow nothing. */
#define FIT_TRIES 4
#define FIT_SLACK 2.5e-3
static void fit_setting(const zm_route_request *q, const zm_leg_config *cfg,
                        const zm_baseline_path *path, double eta, zm_engine_setting hi,
                        zm_engine_setting lo, double t_lo, zm_voyage *v, double *value)
{
    double duration = eta - q->t_depart_s, t_hi = v->t_arrive_s;
    double vlo = lo.value, vhi = hi.value;
    *value = vhi;
    for (int k = 0; k < FIT_TRIES && eta - t_hi > FIT_SLACK * duration; k++) {
        /* aim at the middle of the accepted window */
        double aim = eta - 0.5 * FIT_SLACK * duration, x = 0.5 * (vlo + vhi);
        if (isfinite(t_lo) && t_lo > t_hi) {
            double y = vhi - (vhi - vlo) * (aim - t_hi) / (t_lo - t_hi);
            if (y > vlo + 0.05 * (vhi - vlo) && y < vhi - 0.05 * (vhi - vlo))
                x = y;
        }
        zm_leg_config c1 = *cfg;
        c1.nsettings = 1;
        c1.settings[0] = hi;
        c1.settings[0].value = x;
        c1.models = NULL; /* not cached: the values are the deadline's own */
        zm_leg_evaluator *ev = NULL;
        zm_error e = {0};
        if (zm_leg_evaluator_create(&c1, &ev, &e) != ZM_OK)
            return;
        zm_route_request q1 = *q;
        q1.ev = ev;
        zm_voyage b;
        int rc = zm_route_baseline_sail(&q1, path, 0, &b, &e);
        zm_leg_evaluator_destroy(ev);
        if (rc == ZM_OK && b.t_arrive_s <= eta) {
            vhi = x;
            t_hi = b.t_arrive_s;
            if (b.fuel_kg < v->fuel_kg) {
                zm_voyage_free(v);
                *v = b;
                *value = x;
            } else
                zm_voyage_free(&b);
        } else {
            if (rc == ZM_OK) {
                t_lo = b.t_arrive_s;
                zm_voyage_free(&b);
            } else
                t_lo = INFINITY;
            vlo = x;
        }
    }
}

int zm_route_baseline_by(const zm_route_request *q, zm_baseline kind, double eta_s, double leg_m,
                         zm_voyage *v, zm_engine_setting *used, int *fitted, zm_error *err)
{
    memset(v, 0, sizeof *v);
    *fitted = 0;
    const zm_leg_config *cfg = zm_leg_evaluator_config(q->ev);
    const char *name = kind == ZM_BASELINE_RHUMB ? "rhumb line" : "great circle";
    zm_baseline_path path; /* the same track at every setting */
    int rc = zm_route_baseline_path(q, kind, leg_m, &path, err);
    if (rc)
        return rc;
    char why[ZM_ERROR_MSG_LEN];
    snprintf(why, sizeof why, "no constant setting on the %s arrives by then", name);
    double t_below = (double)NAN; /* the arrival at the next lower setting (INFINITY: blocked) */
    for (int k = cfg->nsettings - 1; k >= 0; k--) {
        zm_error e = {0};
        if (zm_route_baseline_sail(q, &path, k, v, &e) != ZM_OK) {
            snprintf(why, sizeof why, "%s", e.msg);
            t_below = INFINITY;
            continue;
        }
        if (v->t_arrive_s <= eta_s) {
            *used = cfg->settings[k];
            if (k + 1 < cfg->nsettings && t_below == t_below) {
                double value;
                fit_setting(q, cfg, &path, eta_s, cfg->settings[k], cfg->settings[k + 1], t_below,
                            v, &value);
                *fitted = value != used->value;
                used->value = value;
            }
            zm_baseline_path_free(&path);
            return ZM_OK;
        }
        t_below = v->t_arrive_s;
        zm_voyage_free(v);
        snprintf(why, sizeof why, "no constant setting on the %s arrives by then", name);
    }
    zm_baseline_path_free(&path);
    return zm_error_set(err, ZM_ENOTATTAINABLE, "%s", why);
}
