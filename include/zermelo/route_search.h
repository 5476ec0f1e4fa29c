/* Time-dependent shortest-path search on a latitude-longitude grid: the
 * discrete core of the router. It knows nothing of ships or weather: edges
 * are evaluated through a callback at the time the ship would leave the
 * node, so the same search serves minimum time (cost = time) and minimum
 * fuel + lambda * time (Lagrangian relaxation of an arrival deadline).
 * Layer: routing
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ROUTE_SEARCH_H
#define ZERMELO_ROUTE_SEARCH_H

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Regular grid: node (j, i) at lat0 + j dlat, lon0 + i dlon; id = j*nlon + i. */
typedef struct zm_grid {
    double lat0_deg, lon0_deg;
    double dlat_deg, dlon_deg;
    int nlat, nlon;
} zm_grid;

static inline int zm_grid_id(const zm_grid *g, int j, int i)
{
    return j * g->nlon + i;
}
static inline double zm_grid_lat(const zm_grid *g, int id)
{
    return g->lat0_deg + (id / g->nlon) * g->dlat_deg;
}
static inline double zm_grid_lon(const zm_grid *g, int id)
{
    return g->lon0_deg + (id % g->nlon) * g->dlon_deg;
}

/* What an edge costs when the ship leaves `from` at t_depart_s with engine
 * setting number `setting` (0 .. nsettings-1, 0 the highest). */
typedef struct zm_edge {
    int blocked;       /* 1: impossible (land, depth, seakeeping, outside the forecast), or
                          given up as unable to help (max_cost) */
    double t_arrive_s; /* arrival at `to` */
    double fuel_kg;    /* fuel burnt on the edge */
    double max_cost;   /* in: the search's cost (time, or fuel + lambda time) at or beyond
                          which the edge cannot help; the evaluator may stop as soon as a
                          lower bound of the edge's cost reaches it and report blocked.
                          INFINITY: no such bound. Set only for a lower setting of an edge
                          whose higher setting was feasible, so that giving up cannot hide
                          a wait (route_graph.c waits only where every setting is blocked). */
    double budget;     /* in: the cost at or beyond which the edge cannot improve the label
                          of its end node (INFINITY when that has none), for every setting:
                          the evaluator may skip a wait that cannot help */
    zm_error *err;     /* in: where the evaluator writes the message of its failure (never
                          NULL; cleared before the call), which the search hands on */
} zm_edge;

/* Edge evaluator: returns ZM_OK (blocked edges are ZM_OK with blocked = 1),
 * or an error that stops the search, its message in out->err. With
 * opts.threads > 1 it is called concurrently from several threads; `thread`
 * (0 .. threads-1) says which, so that the callback can keep per-thread
 * scratch and counters in ctx. */
typedef int (*zm_edge_fn)(void *ctx, int thread, int from, int to, double t_depart_s, int setting,
                          zm_edge *out);

#define ZM_SEARCH_MAX_THREADS 16
#define ZM_SEARCH_MAX_SETTINGS 8 /* as ZM_MAX_SETTINGS of leg.h */

typedef struct zm_search_opts {
    int neighbourhood;      /* 8, 16 (knight moves) or 32 directions */
    int nsettings;          /* engine settings tried per edge (1 .. ZM_SEARCH_MAX_SETTINGS) */
    double lambda_kg_per_s; /* cost = fuel + lambda * time; < 0: cost = time only */
    double max_sog_mps;     /* upper bound of speed over ground for the A* heuristic (0: none) */
    long max_expansions;    /* safety limit (0: nlat*nlon*4) */
    int first_feasible;     /* 1: per edge, only the first setting that is not blocked (settings
                               ordered fastest first; right for minimum time) */
    int threads;            /* edges of one node evaluated by this many threads (0, 1: the
                               calling thread only; at most ZM_SEARCH_MAX_THREADS), started
                               for the run and claiming edges one at a time. The result does
                               not depend on it: edges are relaxed in a fixed order. */
    const unsigned char *allowed; /* nlat*nlon flags: 0 = node not in the search (a corridor);
                                     NULL: every node. Start and goal must be allowed. */
    /* Called every 4096 expansions (may be NULL) with the share of the
     * start-goal distance the search front has covered (0..1), for a
     * progress line; the search does not depend on it. */
    void (*progress)(void *progress_ctx, long expansions, double fraction);
    void *progress_ctx;
    /* NULL: max_sog_mps bounds every edge. Else nlat*nlon bounds [m/s] by
     * node, each at most max_sog_mps: an edge's speed over ground is at
     * most the larger of its two ends' (a bound of the weather near them:
     * the local current). Used only with max_sog_mps > 0. */
    const double *node_max_sog_mps;
} zm_search_opts;

typedef struct zm_search_result {
    int nnodes;      /* path length in nodes (start .. goal) */
    int *nodes;      /* owned: zm_search_result_free */
    int *settings;   /* setting used on the edge leaving nodes[k] (nnodes-1 values) */
    double *times_s; /* time at each node */
    double fuel_kg;  /* total fuel */
    double cost;     /* objective value */
    long expansions, edges_evaluated;
    long edges_pruned; /* edges not evaluated: their lower bound could not improve the
                          end node's label */
    long bound_violations; /* edges found cheaper than their lower bound (the speed bound
                              was wrong there: the caller searches again without it) */
} zm_search_result;

/* Searches from node start at t0_s to node goal. Labels are settled in
 * order of cost (Dijkstra; with max_sog_mps > 0, A* whose heuristic is the
 * cost of the cheapest grid path to the goal through the allowed nodes
 * when every edge is sailed at its bound: each edge's length over its
 * speed bound, found by a Dijkstra search back from the goal before the
 * search; admissible and consistent while no edge is faster than its
 * bound, which out->bound_violations counts). For minimum time the FIFO property of arrival times
 * (leaving later never arrives earlier) makes the result exact; for fuel +
 * lambda time it is the best path under one label per node. Returns
 * ZM_ENOTATTAINABLE when the goal cannot be reached (every path blocked).
 * An edge that fails stops the search: its code is returned and its message
 * (out->err of the callback; "edge <from> -> <to> failed: <code's text>"
 * when it wrote none) is put in err. Of several edges failing in one
 * expansion, the first in the fixed order of relaxation is reported, so the
 * message does not depend on the thread count either. */
int zm_search_run(const zm_grid *grid, int start, int goal, double t0_s, const zm_search_opts *opts,
                  zm_edge_fn edge, void *ctx, zm_search_result *out, zm_error *err);

void zm_search_result_free(zm_search_result *r);

/* The neighbour offsets of a neighbourhood (dj, di pairs), for callers that
 * need them; returns the count (0 for an unsupported size). */
int zm_search_offsets(int neighbourhood, const int (**offsets)[2]);

#ifdef __cplusplus
}
#endif
#endif
