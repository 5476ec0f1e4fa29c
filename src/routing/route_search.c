/* Time-dependent Dijkstra / A* on a latitude-longitude grid with 8, 16 or
 * 32 neighbour directions; edges evaluated at the departure time.
 * SPDX-License-Identifier: MIT */
#include "zermelo/route_search.h"

#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/geography.h"

#include "../core/heap.h"

/* Neighbour offsets (dj, di): 8 king moves, 8 knight moves, 16 (1,3)/(2,3)
 * moves. Longer moves reduce the angular error of a grid path (the 16
 * directions keep it below 13.3 deg, 32 below 7.1 deg). */
static const int OFFSETS[32][2] = {{0, 1},   {1, 0},   {0, -1},  {-1, 0}, {1, 1},  {1, -1}, {-1, 1},
                                   {-1, -1}, {1, 2},   {2, 1},   {-1, 2}, {-2, 1}, {1, -2}, {2, -1},
                                   {-1, -2}, {-2, -1}, {1, 3},   {3, 1},  {-1, 3}, {-3, 1}, {1, -3},
                                   {3, -1},  {-1, -3}, {-3, -1}, {2, 3},  {3, 2},  {-2, 3}, {-3, 2},
                                   {2, -3},  {3, -2},  {-2, -3}, {-3, -2}};

int zm_search_offsets(int neighbourhood, const int (**offsets)[2])
{
    *offsets = OFFSETS;
    return neighbourhood == 8 || neighbourhood == 16 || neighbourhood == 32 ? neighbourhood : 0;
}

typedef struct label {
    double cost, time_s, fuel_kg;
    int pred, setting;
    unsigned char done;
} label;

/* The edges of one expansion: each neighbour's settings evaluated in turn
 * (stopping at the first feasible one when asked), possibly in parallel. */
typedef struct cand {
    int v;
    int k; /* the direction from the expanded node */
    double budget;
    int rc;
    int nev; /* settings evaluated */
    zm_edge e[ZM_SEARCH_MAX_SETTINGS];
    zm_error err; /* the failing setting's message (rc != ZM_OK) */
} cand;

/* budget: the cost of the edge at or beyond which it cannot improve its
 * end node (INFINITY when that has no label). Minimum fuel tries every
 * setting: a lower one may stop as soon as it cannot beat the best setting
 * already found on the edge (nor the budget). */
static void eval_cand(cand *c, int thread, int u, double t_u, double budget,
                      const zm_search_opts *o, zm_edge_fn edge, void *ctx)
{
    c->rc = ZM_OK;
    c->nev = 0;
    zm_error_clear(&c->err);
    double best = INFINITY;
    for (int s = 0; s < o->nsettings; s++) {
        zm_edge *e = &c->e[s];
        c->nev++;
        e->max_cost = isfinite(best) ? fmin(best, budget) : (double)INFINITY;
        e->budget = budget;
        e->err = &c->err;
        if ((c->rc = edge(ctx, thread, u, c->v, t_u, s, e))) {
            if (!c->err.msg[0])
                zm_error_set(&c->err, c->rc, "edge %d -> %d failed: %s", u, c->v,
                             zm_strerror(c->rc));
            return;
        }
        if (e->blocked)
            continue;
        if (o->first_feasible)
            return;
        double dt = e->t_arrive_s - t_u;
        double cost = o->lambda_kg_per_s >= 0 ? e->fuel_kg + o->lambda_kg_per_s * dt : dt;
        if (cost < best)
            best = cost;
    }
}

/* Helpers for the edges of one expansion. The searching thread publishes a
 * batch (a new generation), then it and the helpers claim candidates one
 * at a time until none is left; the searcher waits only for candidates a
 * helper has claimed and not finished. Unlike a fork-join barrier, a
 * helper that the machine's other work keeps off a core costs nothing:
 * the searcher takes its share. Helpers spin between batches (yielding the
 * core), the gap being the few microseconds of one node's relaxation. */
typedef struct pool {
    pthread_t th[ZM_SEARCH_MAX_THREADS];
    int nhelpers;
    /* slot: the batch's generation (bits 16-63), its size (8-15) and its
     * next unclaimed candidate (0-7): a claim is a compare-and-swap within
     * one generation, so a helper late from the previous batch can neither
     * take nor skip a candidate of the next, and reads nothing else of the
     * batch until its claim has succeeded */
    _Atomic unsigned long long slot;
    atomic_int done, quit;
    /* the batch */
    cand *cands;
    int nc, u;
    double t_u;
    const zm_search_opts *o;
    zm_edge_fn edge;
    void *ctx;
} pool;

typedef struct helper_arg {
    pool *p;
    int thread;
} helper_arg;

static void pool_work(pool *p, unsigned long long gen, int thread)
{
    unsigned long long c = atomic_load_explicit(&p->slot, memory_order_acquire);
    for (;;) {
        if ((c >> 16) != gen || (c & 0xffULL) >= ((c >> 8) & 0xffULL))
            return;
        if (!atomic_compare_exchange_weak_explicit(&p->slot, &c, c + 1, memory_order_acq_rel,
                                                   memory_order_acquire))
            continue; /* c now holds the slot's value */
        int k = (int)(c & 0xffULL);
        eval_cand(&p->cands[k], thread, p->u, p->t_u, p->cands[k].budget, p->o, p->edge, p->ctx);
        atomic_fetch_add_explicit(&p->done, 1, memory_order_acq_rel);
        c = atomic_load_explicit(&p->slot, memory_order_acquire);
    }
}

static void *pool_helper(void *arg)
{
    helper_arg *a = arg;
    pool *p = a->p;
    unsigned long long seen = 0;
    for (;;) {
        unsigned long long g;
        while ((g = atomic_load_explicit(&p->slot, memory_order_acquire) >> 16) == seen) {
            if (atomic_load_explicit(&p->quit, memory_order_acquire))
                return NULL;
            sched_yield();
        }
        seen = g;
        pool_work(p, g, a->thread);
    }
}

static void pool_run(pool *p, cand *cands, int nc, int u, double t_u, const zm_search_opts *o,
                     zm_edge_fn edge, void *ctx)
{
    p->cands = cands;
    p->nc = nc;
    p->u = u;
    p->t_u = t_u;
    p->o = o;
    p->edge = edge;
    p->ctx = ctx;
    atomic_store_explicit(&p->done, 0, memory_order_relaxed);
    unsigned long long gen = (atomic_load_explicit(&p->slot, memory_order_relaxed) >> 16) + 1;
    atomic_store_explicit(&p->slot, gen << 16 | (unsigned long long)nc << 8,
                          memory_order_release); /* publishes the batch */
    pool_work(p, gen, 0);
    while (atomic_load_explicit(&p->done, memory_order_acquire) < nc)
        sched_yield();
}

static int pool_start(pool *p, int nthreads, helper_arg *args)
{
    memset(p, 0, sizeof *p);
    atomic_init(&p->slot, 0);
    atomic_init(&p->done, 0);
    atomic_init(&p->quit, 0);
    for (int k = 1; k < nthreads; k++) {
        args[k].p = p;
        args[k].thread = k;
        if (pthread_create(&p->th[k - 1], NULL, pool_helper, &args[k]))
            break;
        p->nhelpers++;
    }
    return p->nhelpers;
}

static void pool_stop(pool *p)
{
    atomic_store_explicit(&p->quit, 1, memory_order_release);
    for (int k = 0; k < p->nhelpers; k++)
        pthread_join(p->th[k], NULL);
}

/* The arguments of a search: ZM_OK, or ZM_EINVAL naming the first that is
 * impossible. */
static int check_search(const zm_grid *g, int start, int goal, const zm_search_opts *o, int noff,
                        zm_error *err)
{
    if (!noff)
        return zm_error_set(err, ZM_EINVAL, "neighbourhood must be 8, 16 or 32, got %d",
                            o->neighbourhood);
    if (g->nlat < 1 || g->nlon < 1 || (long)g->nlat * g->nlon > 50000000L)
        return zm_error_set(err, ZM_EINVAL, "grid of %d x %d nodes out of range", g->nlat, g->nlon);
    long nn = (long)g->nlat * g->nlon;
    if (start < 0 || start >= nn || goal < 0 || goal >= nn)
        return zm_error_set(err, ZM_EINVAL, "start %d or goal %d outside the grid", start, goal);
    if (o->nsettings < 1 || o->nsettings > ZM_SEARCH_MAX_SETTINGS)
        return zm_error_set(err, ZM_EINVAL, "between 1 and %d engine settings, got %d",
                            ZM_SEARCH_MAX_SETTINGS, o->nsettings);
    if (o->threads < 0 || o->threads > ZM_SEARCH_MAX_THREADS)
        return zm_error_set(err, ZM_EINVAL, "between 0 and %d threads, got %d",
                            ZM_SEARCH_MAX_THREADS, o->threads);
    if (o->allowed && (!o->allowed[start] || !o->allowed[goal]))
        return zm_error_set(err, ZM_EINVAL,
                            "route search: start or goal outside the allowed nodes");
    return ZM_OK;
}

/* The state of one search. */
typedef struct search {
    const zm_grid *g;
    const zm_search_opts *o;
    int goal;
    const int (*off)[2];
    int noff;
    label *L;
    double *hd;  /* the heuristic: each node's lower bound of the cost to the goal
                    (backward_bounds; 0 everywhere without a speed bound, INFINITY
                    where no allowed path leads to the goal) */
    double *len; /* each edge's geodesic length by grid row and direction [m] (0: none) */
    double w;    /* the cost of a second [s or kg]: 1, or lambda */
    int opp[32]; /* the direction opposite each */
    zm_heap h;
    cand cands[32];
    pool pl;
    int helpers;
    zm_edge_fn edge;
    void *ctx;
} search;

/* The length of each edge by grid row and direction (the geodesic between
 * two nodes depends only on their latitudes and longitude difference), for
 * the edges' lower bounds: length over the speed bound; the fuel counts as
 * 0. An edge whose bound cannot improve its end node's label is not
 * evaluated (0: no bound). */
static void edge_lengths(search *S)
{
    const zm_grid *g = S->g;
    const zm_search_opts *o = S->o;
    S->w = o->lambda_kg_per_s >= 0 ? o->lambda_kg_per_s : 1;
    for (int k = 0; k < S->noff; k++)
        for (int q = 0; q < S->noff; q++)
            if (S->off[q][0] == -S->off[k][0] && S->off[q][1] == -S->off[k][1])
                S->opp[k] = q;
    if (!(o->max_sog_mps > 0))
        return;
    for (int j = 0; j < g->nlat; j++)
        for (int k = 0; k < S->noff; k++) {
            int jv = j + S->off[k][0];
            double s, a1, a2;
            if (jv < 0 || jv >= g->nlat ||
                zm_geo_inverse(g->lat0_deg + j * g->dlat_deg, 0, g->lat0_deg + jv * g->dlat_deg,
                               S->off[k][1] * g->dlon_deg, &s, &a1, &a2, NULL))
                continue;
            S->len[(size_t)j * S->noff + k] = s;
        }
}

/* The lower bound of the cost of the edge u -> v (direction k from row ju). */
static inline double edge_lb(const search *S, int u, int v, int ju, int k)
{
    const zm_search_opts *o = S->o;
    if (!(o->max_sog_mps > 0))
        return 0;
    double vmax = o->max_sog_mps;
    if (o->node_max_sog_mps)
        vmax = fmax(o->node_max_sog_mps[u], o->node_max_sog_mps[v]);
    return vmax > 0 ? S->w * S->len[(size_t)ju * S->noff + k] / vmax : 0;
}

/* The heuristic: a Dijkstra search back from the goal through the allowed
 * nodes with each edge at its lower bound, so that hd[x] is the cheapest
 * such path from x (a lower bound of any path's cost: every edge of it
 * costs at least its bound; and consistent, hd[u] <= lb(u, v) + hd[v]).
 * Edges are not sailed here: no land check, no weather. */
static int backward_bounds(search *S)
{
    const zm_grid *g = S->g;
    const zm_search_opts *o = S->o;
    long nn = (long)g->nlat * g->nlon;
    if (!(o->max_sog_mps > 0)) {
        for (long k = 0; k < nn; k++)
            S->hd[k] = 0;
        return 0;
    }
    for (long k = 0; k < nn; k++)
        S->hd[k] = INFINITY;
    unsigned char *done = calloc((size_t)nn, 1);
    zm_heap h = {NULL, 0, 0};
    int rc = done ? 0 : -1;
    S->hd[S->goal] = 0;
    if (!rc)
        rc = zm_heap_push(&h, 0, S->goal);
    while (!rc && h.n > 0) {
        zm_heap_item it = zm_heap_pop(&h);
        int x = it.node;
        if (done[x])
            continue;
        done[x] = 1;
        int jx = x / g->nlon, ix = x % g->nlon;
        for (int k = 0; k < S->noff && !rc; k++) {
            int jy = jx + S->off[k][0], iy = ix + S->off[k][1];
            if (jy < 0 || jy >= g->nlat || iy < 0 || iy >= g->nlon)
                continue;
            int y = zm_grid_id(g, jy, iy);
            if (done[y] || (o->allowed && !o->allowed[y]))
                continue;
            /* the edge y -> x: from row jy in the opposite direction */
            double c = S->hd[x] + edge_lb(S, y, x, jy, S->opp[k]);
            if (c < S->hd[y]) {
                S->hd[y] = c;
                rc = zm_heap_push(&h, c, y);
            }
        }
    }
    free(h.a);
    free(done);
    return rc;
}

/* The edges leaving the settled node u: the neighbours that may improve,
 * evaluated (in parallel where there are helpers), then relaxed in
 * neighbour order, so that the result does not depend on the thread count.
 * An edge's error stops the search with its message (the first in that
 * order). */
static int expand(search *S, int u, zm_search_result *out, zm_error *err)
{
    const zm_grid *g = S->g;
    const zm_search_opts *o = S->o;
    label *L = S->L;
    cand *cands = S->cands;
    int ju = u / g->nlon, iu = u % g->nlon, nc = 0;
    for (int k = 0; k < S->noff; k++) {
        int jv = ju + S->off[k][0], iv = iu + S->off[k][1];
        if (jv < 0 || jv >= g->nlat || iv < 0 || iv >= g->nlon)
            continue;
        int v = zm_grid_id(g, jv, iv);
        if (L[v].done || (o->allowed && !o->allowed[v]))
            continue;
        if (L[u].cost + edge_lb(S, u, v, ju, k) >= L[v].cost || !(S->hd[v] < (double)INFINITY)) {
            out->edges_pruned++;
            continue;
        }
        cands[nc].k = k;
        cands[nc].budget = L[v].cost - L[u].cost; /* INFINITY when unlabelled */
        cands[nc++].v = v;
    }
    double t_u = L[u].time_s;
    if (S->helpers > 0 && nc > 1) {
        pool_run(&S->pl, cands, nc, u, t_u, o, S->edge, S->ctx);
    } else {
        for (int k = 0; k < nc; k++)
            eval_cand(&cands[k], 0, u, t_u, cands[k].budget, o, S->edge, S->ctx);
    }
    for (int k = 0; k < nc; k++) {
        cand *cd = &cands[k];
        out->edges_evaluated += cd->nev;
        if (cd->rc) {
            if (err) {
                *err = cd->err;
                err->code = cd->rc;
            }
            return cd->rc;
        }
        int v = cd->v;
        double lbe = edge_lb(S, u, v, ju, cd->k);
        for (int s = 0; s < cd->nev; s++) {
            const zm_edge *e = &cd->e[s];
            if (e->blocked)
                continue;
            double dt = e->t_arrive_s - t_u;
            if (!(dt >= 0) || !isfinite(e->fuel_kg))
                return zm_error_set(err, ZM_EINVAL,
                                    "edge %d -> %d: arrival before departure or fuel not finite", u,
                                    v);
            double ce = o->lambda_kg_per_s >= 0 ? e->fuel_kg + o->lambda_kg_per_s * dt : dt;
            if (ce < lbe * (1 - 1e-9))
                out->bound_violations++;
            double c = L[u].cost + ce;
            if (c < L[v].cost) {
                L[v].cost = c;
                L[v].time_s = e->t_arrive_s;
                L[v].fuel_kg = L[u].fuel_kg + e->fuel_kg;
                L[v].pred = u;
                L[v].setting = s;
                if (zm_heap_push(&S->h, c + S->hd[v], v))
                    return zm_error_set(err, ZM_ENOMEM, "route search: out of memory");
            }
        }
    }
    return ZM_OK;
}

/* The path from start to the settled goal, by the predecessors. */
static int trace_path(const label *L, int start, int goal, zm_search_result *out, zm_error *err)
{
    int n = 1;
    for (int v = goal; v != start; v = L[v].pred)
        n++;
    out->nnodes = n;
    out->nodes = malloc((size_t)n * sizeof *out->nodes);
    out->settings = malloc((size_t)n * sizeof *out->settings);
    out->times_s = malloc((size_t)n * sizeof *out->times_s);
    if (!out->nodes || !out->settings || !out->times_s) {
        zm_search_result_free(out);
        return zm_error_set(err, ZM_ENOMEM, "route search: out of memory");
    }
    int k = n - 1;
    for (int v = goal;; v = L[v].pred, k--) {
        out->nodes[k] = v;
        out->times_s[k] = L[v].time_s;
        if (k > 0)
            out->settings[k - 1] = L[v].setting;
        if (v == start)
            break;
    }
    out->settings[n - 1] = -1;
    out->fuel_kg = L[goal].fuel_kg;
    out->cost = L[goal].cost;
    return ZM_OK;
}

int zm_search_run(const zm_grid *g, int start, int goal, double t0_s, const zm_search_opts *o,
                  zm_edge_fn edge, void *ctx, zm_search_result *out, zm_error *err)
{
    memset(out, 0, sizeof *out);
    search S;
    S.g = g;
    S.o = o;
    S.goal = goal;
    S.edge = edge;
    S.ctx = ctx;
    S.noff = zm_search_offsets(o->neighbourhood, &S.off);
    int rc = check_search(g, start, goal, o, S.noff, err);
    if (rc)
        return rc;
    long nn = (long)g->nlat * g->nlon;
    int nthreads = o->threads > 1 ? o->threads : 1;
    S.L = malloc((size_t)nn * sizeof *S.L);
    S.hd = malloc((size_t)nn * sizeof *S.hd);
    S.len = calloc((size_t)g->nlat * (size_t)S.noff, sizeof *S.len);
    S.h = (zm_heap){NULL, 0, 0};
    label *L = S.L;
    if (L && S.hd && S.len) {
        edge_lengths(&S);
        if (backward_bounds(&S)) {
            free(L);
            L = NULL;
        }
    }
    if (!L || !S.hd || !S.len) {
        free(L);
        free(S.hd);
        free(S.len);
        return zm_error_set(err, ZM_ENOMEM, "route search: out of memory for %ld nodes", nn);
    }
    S.L = L;
    for (long k = 0; k < nn; k++) {
        L[k].cost = INFINITY;
        L[k].pred = -1;
        L[k].done = 0;
    }
    L[start].cost = 0;
    L[start].time_s = t0_s;
    L[start].fuel_kg = 0;
    L[start].setting = 0;
    long max_exp = o->max_expansions > 0 ? o->max_expansions : 4 * nn;
    helper_arg hargs[ZM_SEARCH_MAX_THREADS];
    S.helpers = nthreads > 1 ? pool_start(&S.pl, nthreads, hargs) : 0;
    if (zm_heap_push(&S.h, S.hd[start], start)) {
        rc = zm_error_set(err, ZM_ENOMEM, "route search: out of memory");
        goto done;
    }
    while (S.h.n > 0) {
        zm_heap_item it = zm_heap_pop(&S.h);
        int u = it.node;
        if (L[u].done)
            continue;
        L[u].done = 1;
        if (u == goal)
            break;
        if (o->progress && (out->expansions & 4095) == 4095) {
            double d0 = S.hd[start], du = S.hd[u];
            o->progress(o->progress_ctx, out->expansions,
                        !(d0 > 0 && d0 < (double)INFINITY) ? 0 : fmin(fmax(1 - du / d0, 0), 1));
        }
        if (++out->expansions > max_exp) {
            rc = zm_error_set(err, ZM_ENOCONV, "route search: more than %ld expansions", max_exp);
            goto done;
        }
        if ((rc = expand(&S, u, out, err)))
            goto done;
    }
    if (!L[goal].done || !isfinite(L[goal].cost))
        rc =
            zm_error_set(err, ZM_ENOTATTAINABLE, "no path reaches the goal: every path is blocked");
    else
        rc = trace_path(L, start, goal, out, err);
done:
    if (S.helpers > 0)
        pool_stop(&S.pl);
    free(S.h.a);
    free(L);
    free(S.hd);
    free(S.len);
    return rc;
}

void zm_search_result_free(zm_search_result *r)
{
    if (!r)
        return;
    free(r->nodes);
    free(r->settings);
    free(r->times_s);
    r->nodes = r->settings = NULL;
    r->times_s = NULL;
    r->nnodes = 0;
}
