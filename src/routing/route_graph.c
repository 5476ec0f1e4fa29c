/* The grid search's side of the router: the graph adapter (each edge
 * sailed through the leg evaluator, waiting out weather where every
 * setting is blocked), the corridor of a fine search, the legs of the path
 * found, and minimum time through the waypoints.
 * SPDX-License-Identifier: MIT */
#include "route_plan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "zermelo/route_search.h"
#include "zermelo/surroundings.h"
#include "blocks.h"
#include "polish.h"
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

typedef struct edge_ctx {
    const zm_leg_evaluator *ev;
    const zm_grid *grid;
    int first_feasible, nsettings;
    double lambda;         /* the search's weight (< 0: minimum time) */
    double max_sog_mps;    /* the search's speed bound (0: none) */
    double forecast_end_s; /* the end of the forecast's time range */
    zm_wait_policy wait;
    /* the shapes of the grid's edges (edge_shapes): by the start's row and
     * the direction, dir[dj + 3][di + 3] (-1: none); NULL: none */
    zm_leg_shape *shapes;
    int noff;
    signed char dir[7][7];
    edge_tls tls[ZM_SEARCH_MAX_THREADS];
} edge_ctx;

/* The shapes of the edges of g (zermelo/leg.h): one per row and direction
 * of the search's neighbourhood, computed before the search (a grid edge's
 * geodesic then costs a copy, not an inverse and a direct problem per
 * piece: a quarter of a search's work). A shape whose geodesic fails is
 * left empty (distance NaN): its edges are computed one by one. */
static int edge_shapes(edge_ctx *c, const zm_grid *g, int neighbourhood, zm_error *err)
{
    const int(*off)[2];
    c->noff = zm_search_offsets(neighbourhood, &off);
    memset(c->dir, -1, sizeof c->dir);
    c->shapes = calloc((size_t)g->nlat * (size_t)c->noff, sizeof *c->shapes);
    if (!c->shapes)
        return zm_error_set(err, ZM_ENOMEM, "route search: out of memory for the edges' shapes");
    for (int k = 0; k < c->noff; k++)
        c->dir[off[k][0] + 3][off[k][1] + 3] = (signed char)k;
    for (int j = 0; j < g->nlat; j++)
        for (int k = 0; k < c->noff; k++) {
            zm_leg_shape *sh = &c->shapes[(size_t)j * (size_t)c->noff + (size_t)k];
            sh->distance_m = NAN;
            int jv = j + off[k][0];
            if (jv < 0 || jv >= g->nlat)
                continue;
            zm_error e2;
            zm_error_clear(&e2);
            int rc = zm_leg_shape_init(c->ev, zm_grid_lat(g, zm_grid_id(g, j, 0)),
                                       zm_grid_lat(g, zm_grid_id(g, jv, 0)),
                                       off[k][1] * g->dlon_deg, sh, &e2);
            if (rc == ZM_ENOMEM) {
                *err = e2;
                return rc;
            }
            if (rc)
                sh->distance_m = NAN;
        }
    return ZM_OK;
}

static void edge_shapes_free(edge_ctx *c, const zm_grid *g)
{
    for (size_t k = 0; c->shapes && k < (size_t)g->nlat * (size_t)c->noff; k++)
        zm_leg_shape_free(&c->shapes[k]);
    free(c->shapes);
    c->shapes = NULL;
}

/* The speed bound of the edges at each node of g (zm_search_opts'
 * node_max_sog_mps): the evaluator's bound with the strongest current
 * near the node, within the reach of its edges (3 cells, the longest
 * moves) and one cell more (a long edge's geodesic bows away from the box
 * of its ends; the forecast's cells around are taken by
 * zm_forecast_max_current_in). NULL when out of memory (the search then
 * takes the one bound everywhere). */
static double *node_speed_bounds(const zm_leg_evaluator *ev, const zm_grid *g)
{
    double *b = malloc((size_t)g->nlat * (size_t)g->nlon * sizeof *b);
    if (!b)
        return NULL;
    const double rl = 4 * g->dlat_deg, ro = 4 * g->dlon_deg;
    for (int j = 0; j < g->nlat; j++)
        for (int i = 0; i < g->nlon; i++) {
            int id = zm_grid_id(g, j, i);
            double la = zm_grid_lat(g, id), lo = zm_grid_lon(g, id);
            b[id] = zm_leg_evaluator_max_sog_in(ev, la - rl, la + rl, lo - ro, lo + ro);
        }
    return b;
}

/* The geometry of the edge from -> to: from its shape where it has one. */
static int edge_geometry(const edge_ctx *c, int from, int to, double la1, double lo1, double la2,
                         double lo2, zm_leg_geometry *geo, zm_error *err)
{
    const zm_grid *g = c->grid;
    int j1 = from / g->nlon, dj = to / g->nlon - j1, di = to % g->nlon - from % g->nlon;
    int k = c->shapes && dj >= -3 && dj <= 3 && di >= -3 && di <= 3 ? c->dir[dj + 3][di + 3] : -1;
    const zm_leg_shape *sh = k >= 0 ? &c->shapes[(size_t)j1 * (size_t)c->noff + (size_t)k] : NULL;
    if (sh && sh->distance_m == sh->distance_m) {
        zm_leg_geometry_from_shape(c->ev, sh, lo1, lo2, geo);
        return ZM_OK;
    }
    return zm_leg_geometry_init(c->ev, la1, lo1, la2, lo2, geo, err);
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
     * the wait (zm_route_judge_leg) tries them all again, fastest first, at later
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
        int rc = edge_geometry(c, from, to, la1, lo1, la2, lo2, geo, err);
        if (rc) {
            zm_error_prefix(err, "route search: ");
            return rc;
        }
        tl->have_geo = 1;
    }
    zm_route_leg_question lq = {.ev = c->ev,
                                .wait = NULL,
                                .geo = geo,
                                .t_s = t_dep,
                                .s_first = setting,
                                .s_lo = setting,
                                .s_hi = setting,
                                .flags = zm_route_setting_flags(c->first_feasible, setting),
                                .bound = isfinite(out->max_cost) ? &bound : NULL,
                                .wait_bound = NULL};
    zm_route_leg_verdict lv;
    const zm_leg_result *r = &lv.r;
    int rc = zm_route_judge_leg(&lq, &lv, &tl->fallbacks, err);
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
        rc = zm_route_judge_leg(&lq, &lv, &tl->fallbacks, err);
    }
    if (rc) {
        zm_error_prefix(err, "route search: ");
        return rc;
    }
    tl->higher_weather_blocked &= r->block != ZM_BLOCK_NONE && zm_block_is_weather(r->block);
    out->blocked = r->block != ZM_BLOCK_NONE;
    if (out->blocked)
        zm_block_stats_note(&tl->bs, r, c->forecast_end_s);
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

static int grid_segment(const zm_route_request *q, double lambda, const zm_voyage *coarse,
                        const zm_voyage *avoid, zm_voyage *v, zm_route_stats *stats, zm_error *err);

/* One segment of the voyage between consecutive waypoints (q's from and
 * to, leaving at q->t_depart_s) on its own grid, searched coarse first and
 * then in a corridor where the grid is fine: appends its legs to v. */
static int plan_segment(const zm_route_request *q, double lambda, zm_voyage *v,
                        zm_route_stats *stats, zm_error *err)
{
    if (q->corridor_route && q->corridor_route->nlegs > 0) {
        zm_route_request fq = *q;
        fq.corridor_deg = q->corridor_deg > 0 ? q->corridor_deg : 2.0;
        int before = v->nlegs;
        int rc = grid_segment(&fq, lambda, q->corridor_route, NULL, v, stats, err);
        /* A weight of minimum fuel whose route the corridor blocks counts
         * as late (lambda_search moves up): a slow route blocked there
         * (weather it cannot take, the forecast's end) is blocked on the
         * whole grid too, at several times the cost of the corridor
         * (docs/benchmarks-routing.md). */
        if (rc == ZM_ENOTATTAINABLE && lambda < 0) {
            zm_error_clear(err);
            v->nlegs = before;
            stats->corridor_fallbacks++;
            fq.corridor_route = NULL;
            rc = plan_segment(&fq, lambda, v, stats, err);
        }
        return rc;
    }
    int use = q->corridor_deg >= 0 && q->resolution_deg < ZM_CORRIDOR_BELOW_DEG;
    if (!use)
        return grid_segment(q, lambda, NULL, NULL, v, stats, err);
    zm_route_request cq = *q;
    cq.resolution_deg = fmin(4 * q->resolution_deg, 0.5);
    zm_voyage coarse;
    memset(&coarse, 0, sizeof coarse);
    int rc = grid_segment(&cq, lambda, NULL, NULL, &coarse, stats, err);
    if (rc == ZM_OK) {
        zm_route_request fq = *q;
        fq.corridor_deg = q->corridor_deg > 0 ? q->corridor_deg : fmax(1.0, 2 * cq.resolution_deg);
        int before = v->nlegs;
        rc = grid_segment(&fq, lambda, &coarse, NULL, v, stats, err);
        if (rc == ZM_ENOTATTAINABLE) {
            /* the corridor may miss a narrow passage the coarse grid cannot see */
            zm_error_clear(err);
            v->nlegs = before;
            stats->corridor_fallbacks++;
            rc = grid_segment(q, lambda, NULL, NULL, v, stats, err);
        }
    } else if (rc == ZM_ENOTATTAINABLE) {
        zm_error_clear(err);
        stats->corridor_fallbacks++;
        rc = grid_segment(q, lambda, NULL, NULL, v, stats, err);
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

/* The nodes a search may use (NULL: all): within q->corridor_deg of the
 * coarse route; or, to find another basin, every node but those within
 * corridor_deg of the route to avoid, except within 1.5 x that of the two
 * ends, which every route shares. Adds the corridor's nodes to *nodes. */
static int search_mask(const zm_grid *g, const zm_route_request *q, const zm_voyage *coarse,
                       const zm_voyage *avoid, int start, int goal, unsigned char **out,
                       long *nodes, zm_error *err)
{
    size_t n = (size_t)g->nlat * (size_t)g->nlon;
    unsigned char *mask = calloc(n, 1);
    *out = NULL;
    if (!mask)
        return zm_error_set(err, ZM_ENOMEM, "route: out of memory for the corridor");
    if (coarse) {
        corridor_mask(g, coarse->legs, coarse->nlegs, q->corridor_deg, mask);
        mask[start] = mask[goal] = 1;
        for (size_t k = 0; k < n; k++)
            *nodes += mask[k];
        *out = mask;
        return ZM_OK;
    }
    unsigned char *ends = calloc(n, 1);
    if (!ends) {
        free(mask);
        return zm_error_set(err, ZM_ENOMEM, "route: out of memory for the other basin");
    }
    corridor_mask(g, avoid->legs, avoid->nlegs, q->corridor_deg, mask);
    zm_leg at[2];
    memset(at, 0, sizeof at);
    at[0].lat_start_deg = at[0].lat_end_deg = zm_grid_lat(g, start);
    at[0].lon_start_deg = at[0].lon_end_deg = zm_grid_lon(g, start);
    at[1].lat_start_deg = at[1].lat_end_deg = zm_grid_lat(g, goal);
    at[1].lon_start_deg = at[1].lon_end_deg = zm_grid_lon(g, goal);
    corridor_mask(g, at, 2, 1.5 * q->corridor_deg, ends);
    for (size_t k = 0; k < n; k++)
        mask[k] = !mask[k] || ends[k];
    free(ends);
    *out = mask;
    return ZM_OK;
}

static int grid_segment(const zm_route_request *q, double lambda, const zm_voyage *coarse,
                        const zm_voyage *avoid, zm_voyage *v, zm_route_stats *stats, zm_error *err)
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
    ec.forecast_end_s = zm_block_forecast_end(q->ev);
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
    if ((coarse || avoid) &&
        (rc = search_mask(&g, q, coarse, avoid, start, goal, &mask, &stats->corridor_nodes, err)))
        return rc;
    o.allowed = mask;
    if ((rc = edge_shapes(&ec, &g, o.neighbourhood, err))) {
        edge_shapes_free(&ec, &g);
        free(mask);
        return rc;
    }
    /* at most max_sog_mps (a bound given by the request stands) */
    double *nodeb = o.max_sog_mps > 0 ? node_speed_bounds(q->ev, &g) : NULL;
    for (size_t k = 0; nodeb && k < (size_t)g.nlat * (size_t)g.nlon; k++)
        if (!(nodeb[k] <= o.max_sog_mps))
            nodeb[k] = o.max_sog_mps;
    o.node_max_sog_mps = nodeb;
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
         * be (never seen: zm_leg_evaluator_max_sog), search again as Dijkstra. */
        if (!(o.max_sog_mps > 0 && (fastest > o.max_sog_mps || sr.bound_violations > 0)))
            break;
        stats->bound_reruns++;
        if (rc == ZM_OK)
            zm_search_result_free(&sr);
        zm_error_clear(err);
        memset(ec.tls, 0, sizeof ec.tls);
        o.max_sog_mps = ec.max_sog_mps = 0;
        o.node_max_sog_mps = NULL;
    }
    free(nodeb);
    free(mask);
    edge_shapes_free(&ec, &g);
    if (rc == ZM_ENOTATTAINABLE)
        return zm_block_stats_message(&bs, "",
                                      "no route reaches the destination within the search grid",
                                      ec.forecast_end_s, err);
    if (rc)
        return rc;
    for (int k = 0; k + 1 < sr.nnodes && !rc; k++) {
        const zm_leg_request leg = {.lat1_deg = zm_grid_lat(&g, sr.nodes[k]),
                                    .lon1_deg = zm_grid_lon(&g, sr.nodes[k]),
                                    .lat2_deg = zm_grid_lat(&g, sr.nodes[k + 1]),
                                    .lon2_deg = zm_grid_lon(&g, sr.nodes[k + 1]),
                                    .t_depart_s = k ? v->legs[v->nlegs - 1].t_end_s : q->t_depart_s,
                                    .setting = 0};
        rc = zm_route_append_leg(q->ev, &ec.wait, o.first_feasible, &leg, sr.settings[k], v, err);
    }
    zm_search_result_free(&sr);
    return rc;
}

/* The grid search's segment planner (segments.h): one segment of the
 * voyage at the weight ctx points to. */
typedef struct plan_ctx {
    double lambda;
    zm_route_stats *stats;
} plan_ctx;

/* Another basin (minimum time): the grid's directions may rank two
 * basins wrongly (a route around either side of a storm or an eddy whose
 * polished times differ by less than the grid's error), so the best grid
 * route that keeps more than max(0.5 deg, 2 of its cells) away from the
 * route found, on a grid of at least 0.5 deg, is polished too and replaces
 * the segment's legs v->legs[first..] when it is faster. None is not an
 * error. */
static int other_basin(const zm_route_request *q, zm_voyage *v, int first, zm_route_stats *stats,
                       zm_error *err)
{
    zm_route_request aq = *q;
    aq.resolution_deg = 0.5;
    aq.corridor_deg = 1.0;
    aq.corridor_route = NULL;
    aq.progress = NULL;
    zm_voyage avoid = {.legs = v->legs + first, .nlegs = v->nlegs - first};
    zm_voyage alt;
    memset(&alt, 0, sizeof alt);
    int nlat = stats->nlat, nlon = stats->nlon; /* the grid reported is the segment's own */
    int rc = grid_segment(&aq, -1, NULL, &avoid, &alt, stats, err);
    stats->nlat = nlat;
    stats->nlon = nlon;
    if (rc == ZM_ENOTATTAINABLE) {
        zm_error_clear(err);
        zm_voyage_free(&alt);
        return ZM_OK;
    }
    /* On grids finer than 0.5 deg the other basin is polished at 0.5 deg
     * first, and again at the grid's own resolution only if it comes
     * within 0.5 % of the route found (the polish gains some tenths of a
     * percent between those resolutions, not more: docs/methods-routing.md) */
    double found = zm_route_segment_cost(v->legs + first, v->nlegs - first, q->t_depart_s, -1);
    if (!rc && q->resolution_deg < 0.5) {
        zm_route_request sq = *q;
        sq.resolution_deg = 0.5;
        rc = zm_route_polish_other(&sq, -1, aq.resolution_deg, &alt, 0, stats, err);
        double screened = zm_route_segment_cost(alt.legs, alt.nlegs, q->t_depart_s, -1);
        if (!rc && !(screened - q->t_depart_s < 1.005 * (found - q->t_depart_s)))
            alt.nlegs = 0; /* not a contender */
    }
    if (!rc && alt.nlegs > 0)
        rc = zm_route_polish_other(q, -1, aq.resolution_deg, &alt, 0, stats, err);
    if (!rc && alt.nlegs > 0 &&
        zm_route_segment_cost(alt.legs, alt.nlegs, q->t_depart_s, -1) < found) {
        zm_leg *legs = realloc(v->legs, ((size_t)first + (size_t)alt.nlegs) * sizeof *legs);
        if (!legs)
            rc = zm_error_set(err, ZM_ENOMEM, "route: out of memory");
        else {
            memcpy(legs + first, alt.legs, (size_t)alt.nlegs * sizeof *legs);
            v->legs = legs;
            v->nlegs = first + alt.nlegs;
            stats->polish_other_basin++;
        }
    }
    zm_voyage_free(&alt);
    return rc;
}

static int plan_one(void *ctx, int k, const zm_route_request *segment, zm_voyage *v, zm_error *err)
{
    const plan_ctx *p = ctx;
    (void)k;
    int first = v->nlegs;
    int rc = plan_segment(segment, p->lambda, v, p->stats, err);
    if (rc || segment->raw_search)
        return rc;
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    double before =
        zm_route_segment_cost(v->legs + first, v->nlegs - first, segment->t_depart_s, p->lambda);
    rc = zm_route_polish_segment(segment, p->lambda, v, first, p->stats, err);
    if (!rc && p->lambda < 0) {
        rc = other_basin(segment, v, first, p->stats, err);
        p->stats->polish_gain += before - zm_route_segment_cost(v->legs + first, v->nlegs - first,
                                                                segment->t_depart_s, -1);
    }
    p->stats->polish_wall_s += zm_route_since(&t0);
    return rc;
}

/* One search per segment between the waypoints (departure, the --via
 * points, destination), each leaving when the previous arrives, all with
 * the same cost (time, or fuel + lambda time). Adds its counts to stats. */
int zm_route_plan(const zm_route_request *q, double lambda, const char *name, zm_voyage *v,
                  zm_route_stats *stats, zm_error *err)
{
    plan_ctx p = {lambda, stats};
    return zm_route_segments(q, name, plan_one, &p, v, err);
}

double zm_route_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

int zm_route_min_time(const zm_route_request *q, zm_voyage *v, zm_route_stats *stats, zm_error *err)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    memset(stats, 0, sizeof *stats);
    int rc = zm_route_plan(q, -1, "minimum time", v, stats, err);
    if (!rc)
        zm_route_keep_best_baseline(q, 0, v);
    stats->wall_s = zm_route_since(&t0);
    return rc;
}
