/* The grid search against brute force on tiny grids (SQLite-style oracle
 * test), with time-dependent (FIFO) edge costs, blocked edges and engine
 * settings.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/geography.h"
#include "zermelo/route_search.h"

/* Deterministic edge costs: a base time per (from, to) pair, made time
 * dependent by a factor that keeps arrival times FIFO (d t_arrive/d t > 0:
 * the factor's slope 0.3/4000 times a base time below 2000 s stays < 1). */
typedef struct toy {
    int n;
    double base[64][64];
    int blocked[64];
    int time_dependent;
} toy;

static double arrive(const toy *t, int from, int to, double t_dep, int setting)
{
    double c = t->base[from][to] * (setting ? 1.6 : 1.0);
    if (t->time_dependent)
        c *= 1 + 0.3 * sin(t_dep / 4000.0);
    return t_dep + c;
}

static int toy_edge(void *ctx, int thread, int from, int to, double t_dep, int setting, zm_edge *e)
{
    const toy *t = ctx;
    (void)thread;
    e->blocked = t->blocked[to] || t->blocked[from];
    e->t_arrive_s = arrive(t, from, to, t_dep, setting);
    /* the slow setting (1) burns less: fuel ~ time * speed^2 */
    e->fuel_kg = (e->t_arrive_s - t_dep) * (setting ? 0.4 : 1.0);
    return ZM_OK;
}

static int neighbours(const zm_grid *g, int nb, int u, int *out)
{
    const int(*off)[2];
    int n = zm_search_offsets(nb, &off), k = 0;
    for (int m = 0; m < n; m++) {
        int j = u / g->nlon + off[m][0], i = u % g->nlon + off[m][1];
        if (j >= 0 && j < g->nlat && i >= 0 && i < g->nlon)
            out[k++] = j * g->nlon + i;
    }
    return k;
}

/* Exhaustive search over all simple paths (FIFO costs: a simple path is
 * optimal among all walks). */
static void brute(const zm_grid *g, const toy *t, int nb, int u, int goal, double time,
                  unsigned long long visited, double *best)
{
    if (time >= *best)
        return;
    if (u == goal) {
        *best = time;
        return;
    }
    int nbr[32];
    int n = neighbours(g, nb, u, nbr);
    for (int k = 0; k < n; k++) {
        int v = nbr[k];
        if (visited & (1ULL << v) || t->blocked[v])
            continue;
        brute(g, t, nb, v, goal, arrive(t, u, v, time, 0), visited | (1ULL << v), best);
    }
}

static unsigned long long seed = 2385;
static double rnd(void)
{
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(seed >> 11) / 9007199254740992.0;
}

static void fill(toy *t, int n)
{
    t->n = n;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            t->base[a][b] = 300 + 1500 * rnd();
    for (int a = 0; a < n; a++)
        t->blocked[a] = 0;
}

Test(route_search, agrees_with_brute_force_time_dependent)
{
    zm_grid g = {50, -20, 0.5, 0.5, 3, 4};
    for (int trial = 0; trial < 20; trial++) {
        toy t = {0};
        fill(&t, 12);
        t.time_dependent = trial % 2;
        int nb = trial % 4 < 2 ? 8 : 16;
        zm_search_opts o = {nb,   1,    -1,   0,   0, 0, 1 + trial % 3,
                            NULL, NULL, NULL, NULL}; /* 1-3 threads: the same answer */
        zm_search_result r;
        zm_error err = {0};
        cr_assert_eq(zm_search_run(&g, 0, 11, 1000, &o, toy_edge, &t, &r, &err), ZM_OK, "%s",
                     err.msg);
        double best = INFINITY;
        brute(&g, &t, nb, 0, 11, 1000, 1ULL, &best);
        /* exact: same arithmetic on the same path */
        cr_assert_float_eq(r.times_s[r.nnodes - 1], best, 1e-9 * best, "trial %d: %.6f vs %.6f",
                           trial, r.times_s[r.nnodes - 1], best);
        cr_assert_eq(r.nodes[0], 0);
        cr_assert_eq(r.nodes[r.nnodes - 1], 11);
        zm_search_result_free(&r);
    }
}

/* A* with an admissible bound gives the same optimum as Dijkstra and
 * expands no more nodes. Edge times are the geodesic distance at 7 m/s, so
 * 7 m/s bounds the speed. */
static int geodesic_edge(void *ctx, int thread, int from, int to, double t_dep, int setting,
                         zm_edge *e)
{
    const zm_grid *g = ctx;
    (void)setting;
    (void)thread;
    double dlat = (zm_grid_lat(g, to) - zm_grid_lat(g, from)) * 111195.0;
    double dlon = (zm_grid_lon(g, to) - zm_grid_lon(g, from)) * 111195.0 *
                  cos(0.5 * (zm_grid_lat(g, to) + zm_grid_lat(g, from)) * M_PI / 180);
    /* 1.01 x the flat-earth length: above the geodesic, so the bound holds */
    e->blocked = 0;
    e->t_arrive_s = t_dep + 1.01 * hypot(dlat, dlon) / 7.0;
    e->fuel_kg = 0;
    return ZM_OK;
}

Test(route_search, astar_matches_dijkstra)
{
    zm_grid g = {40, -30, 0.25, 0.25, 30, 40};
    zm_search_opts d = {16, 1, -1, 0, 0, 0, 1, NULL, NULL, NULL, NULL},
                   a = {16, 1, -1, 7.0, 0, 0, 2, NULL, NULL, NULL, NULL};
    zm_search_result rd, ra;
    zm_error err = {0};
    int goal = zm_grid_id(&g, 25, 37);
    cr_assert_eq(zm_search_run(&g, 0, goal, 0, &d, geodesic_edge, &g, &rd, &err), ZM_OK);
    cr_assert_eq(zm_search_run(&g, 0, goal, 0, &a, geodesic_edge, &g, &ra, &err), ZM_OK);
    cr_assert_float_eq(ra.cost, rd.cost, 1e-9 * rd.cost);
    cr_assert(ra.expansions <= rd.expansions, "%ld vs %ld", ra.expansions, rd.expansions);
    zm_search_result_free(&rd);
    zm_search_result_free(&ra);
}

Test(route_search, blocked_wall_with_gap_and_no_way)
{
    zm_grid g = {0, 0, 1, 1, 5, 5};
    toy t = {0};
    fill(&t, 25);
    for (int j = 0; j < 5; j++)
        t.blocked[j * 5 + 2] = j != 4; /* wall in column 2, gap at the top row */
    zm_search_opts o = {8, 1, -1, 0, 0, 0, 1, NULL, NULL, NULL, NULL};
    zm_search_result r;
    zm_error err = {0};
    cr_assert_eq(zm_search_run(&g, 0, 4, 0, &o, toy_edge, &t, &r, &err), ZM_OK, "%s", err.msg);
    int through_gap = 0;
    for (int k = 0; k < r.nnodes; k++) {
        cr_assert(!t.blocked[r.nodes[k]]);
        through_gap |= r.nodes[k] == 22;
    }
    cr_assert(through_gap);
    zm_search_result_free(&r);
    t.blocked[22] = 1;
    cr_assert_eq(zm_search_run(&g, 0, 4, 0, &o, toy_edge, &t, &r, &err), ZM_ENOTATTAINABLE);
    cr_assert(r.nodes == NULL);
}

/* Engine settings and the Lagrangian weight: lambda = 0 minimises fuel
 * (the slow setting everywhere), a large lambda minimises time (fast). */
Test(route_search, settings_follow_lambda)
{
    zm_grid g = {0, 0, 1, 1, 3, 3};
    toy t = {0};
    fill(&t, 9);
    zm_search_opts slow = {8, 2, 0.0, 0, 0, 0, 1, NULL, NULL, NULL, NULL},
                   fast = {8, 2, 100.0, 0, 0, 0, 2, NULL, NULL, NULL, NULL};
    zm_search_result a, b;
    zm_error err = {0};
    cr_assert_eq(zm_search_run(&g, 0, 8, 0, &slow, toy_edge, &t, &a, &err), ZM_OK);
    cr_assert_eq(zm_search_run(&g, 0, 8, 0, &fast, toy_edge, &t, &b, &err), ZM_OK);
    for (int k = 0; k + 1 < a.nnodes; k++)
        cr_assert_eq(a.settings[k], 1);
    for (int k = 0; k + 1 < b.nnodes; k++)
        cr_assert_eq(b.settings[k], 0);
    cr_assert(a.fuel_kg < b.fuel_kg && a.times_s[a.nnodes - 1] > b.times_s[b.nnodes - 1]);
    zm_search_result_free(&a);
    zm_search_result_free(&b);
}

Test(route_search, bad_arguments)
{
    zm_grid g = {0, 0, 1, 1, 3, 3};
    toy t = {0};
    fill(&t, 9);
    zm_search_result r;
    zm_error err = {0};
    zm_search_opts o = {12, 1, -1, 0, 0, 0, 1, NULL, NULL, NULL, NULL};
    cr_assert_eq(zm_search_run(&g, 0, 8, 0, &o, toy_edge, &t, &r, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "neighbourhood"));
    o.neighbourhood = 8;
    cr_assert_eq(zm_search_run(&g, 0, 9, 0, &o, toy_edge, &t, &r, &err), ZM_EINVAL);
    o.nsettings = 0;
    cr_assert_eq(zm_search_run(&g, 0, 8, 0, &o, toy_edge, &t, &r, &err), ZM_EINVAL);
}

/* An edge that fails stops the search, and the caller reads the edge's own
 * message (zm_edge.err), the same with any thread count: of the edges
 * failing in one expansion, the first in relaxation order. An edge that
 * writes no message is named by its nodes. */
static int failing_edge(void *ctx, int thread, int from, int to, double t_dep, int setting,
                        zm_edge *e)
{
    const int *with_message = ctx;
    (void)thread;
    (void)setting;
    if (to >= 12 && to <= 14) { /* several neighbours of node 7 (grid 5 wide) fail */
        if (*with_message)
            return zm_error_set(e->err, ZM_ERANGE, "edge %d -> %d: made to fail", from, to);
        return ZM_ERANGE;
    }
    e->blocked = 0;
    e->t_arrive_s = t_dep + 100;
    e->fuel_kg = 1;
    return ZM_OK;
}

Test(route_search, failing_edge_message_is_handed_on)
{
    zm_grid g = {0, 0, 1, 1, 5, 5};
    char first[ZM_ERROR_MSG_LEN] = "";
    for (int with_message = 0; with_message <= 1; with_message++)
        for (int th = 1; th <= 3; th += 2) {
            zm_search_opts o;
            memset(&o, 0, sizeof o);
            o.neighbourhood = 8;
            o.nsettings = 1;
            o.lambda_kg_per_s = -1;
            o.threads = th;
            zm_search_result r;
            zm_error err = {0};
            int rc = zm_search_run(&g, 0, 24, 0, &o, failing_edge, &with_message, &r, &err);
            cr_assert_eq(rc, ZM_ERANGE);
            cr_assert_eq(err.code, ZM_ERANGE);
            if (with_message)
                cr_assert(strstr(err.msg, ": made to fail"), "%s", err.msg);
            else
                cr_assert(strstr(err.msg, " failed: value out of range"), "%s", err.msg);
            if (th == 1)
                snprintf(first, sizeof first, "%s", err.msg);
            else
                cr_assert_str_eq(err.msg, first);
        }
}

/* Local speed bounds (zm_search_opts.node_max_sog_mps): edges at 5 m/s,
 * except within a band of columns (a current) at 9 m/s. The bound of each
 * node is 9 m/s within 3 columns of the band (the reach of a move: every
 * edge touching the band has an end there), 5.05 m/s elsewhere. The
 * optimum equals Dijkstra's (to the rounding of the summed edge times,
 * 1e-9), no edge beats its bound, and the tighter heuristic settles no
 * more nodes than the one bound everywhere, which settles no more than
 * Dijkstra. */
typedef struct band {
    zm_grid g;
    int i0, i1; /* the band's columns */
    double slow, fast;
} band;

static double band_speed(const band *b, int from, int to)
{
    int a = from % b->g.nlon, c = to % b->g.nlon;
    int in = (a >= b->i0 && a <= b->i1) || (c >= b->i0 && c <= b->i1);
    return in ? b->fast : b->slow;
}

static int band_edge(void *ctx, int thread, int from, int to, double t_dep, int setting, zm_edge *e)
{
    const band *b = ctx;
    const zm_grid *g = &b->g;
    (void)thread;
    (void)setting;
    double s, a1, a2;
    zm_geo_inverse(zm_grid_lat(g, from), zm_grid_lon(g, from), zm_grid_lat(g, to),
                   zm_grid_lon(g, to), &s, &a1, &a2, NULL);
    e->blocked = 0;
    e->t_arrive_s = t_dep + s / band_speed(b, from, to);
    e->fuel_kg = 0;
    return ZM_OK;
}

static double *band_bounds(const band *b, double slow_bound)
{
    const zm_grid *g = &b->g;
    double *nb = malloc((size_t)g->nlat * (size_t)g->nlon * sizeof *nb);
    for (int j = 0; j < g->nlat; j++)
        for (int i = 0; i < g->nlon; i++)
            nb[zm_grid_id(g, j, i)] = i >= b->i0 - 3 && i <= b->i1 + 3 ? b->fast : slow_bound;
    return nb;
}

Test(route_search, local_bounds_keep_the_optimum_and_settle_fewer)
{
    band b = {{40, -30, 0.25, 0.25, 30, 40}, 18, 20, 5.0, 9.0};
    double *nb = band_bounds(&b, 5.05);
    zm_search_opts d = {16, 1, -1, 0, 0, 0, 1, NULL, NULL, NULL, NULL};
    zm_search_opts a = d, l = d;
    a.max_sog_mps = l.max_sog_mps = 9.0;
    l.node_max_sog_mps = nb;
    l.threads = 2;
    zm_search_result rd, ra, rl;
    zm_error err = {0};
    int goal = zm_grid_id(&b.g, 25, 37);
    cr_assert_eq(zm_search_run(&b.g, 0, goal, 0, &d, band_edge, &b, &rd, &err), ZM_OK);
    cr_assert_eq(zm_search_run(&b.g, 0, goal, 0, &a, band_edge, &b, &ra, &err), ZM_OK);
    cr_assert_eq(zm_search_run(&b.g, 0, goal, 0, &l, band_edge, &b, &rl, &err), ZM_OK);
    cr_assert_float_eq(ra.cost, rd.cost, 1e-9 * rd.cost);
    cr_assert_float_eq(rl.cost, rd.cost, 1e-9 * rd.cost);
    cr_assert_eq(ra.bound_violations, 0);
    cr_assert_eq(rl.bound_violations, 0);
    cr_assert(ra.expansions <= rd.expansions, "%ld vs %ld", ra.expansions, rd.expansions);
    cr_assert(rl.expansions < ra.expansions, "%ld vs %ld", rl.expansions, ra.expansions);
    cr_log_info("settled: Dijkstra %ld, one bound %ld, local bounds %ld", rd.expansions,
                ra.expansions, rl.expansions);
    zm_search_result_free(&rd);
    zm_search_result_free(&ra);
    zm_search_result_free(&rl);
    free(nb);
}

/* A bound below the edges' speed (4 m/s where they sail at 5) is not a
 * bound: the search counts the edges that beat it, so that its caller
 * searches again without (route_graph.c). */
Test(route_search, a_wrong_bound_is_counted)
{
    band b = {{40, -30, 0.25, 0.25, 12, 16}, 7, 8, 5.0, 9.0};
    double *nb = band_bounds(&b, 4.0);
    zm_search_opts l = {16, 1, -1, 9.0, 0, 0, 1, NULL, NULL, NULL, nb};
    zm_search_result r;
    zm_error err = {0};
    cr_assert_eq(zm_search_run(&b.g, 0, zm_grid_id(&b.g, 10, 3), 0, &l, band_edge, &b, &r, &err),
                 ZM_OK);
    cr_assert_gt(r.bound_violations, 0);
    zm_search_result_free(&r);
    free(nb);
}
