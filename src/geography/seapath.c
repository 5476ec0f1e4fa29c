/* The shortest path at sea clear of land: flood fill for reachability, A*
 * by distance on a latitude-longitude grid, string pulling and turning-point
 * moves (the method and its limits are in include/zermelo/seapath.h).
 * SPDX-License-Identifier: MIT */
#include "zermelo/seapath.h"

#include <geodesic.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/heap.h"

#define DEG_M (6371008.8 * M_PI / 180.0) /* mean Earth radius (IUGG), for margins only */
#define MAX_NODES 4000000L               /* ~70 MB of search state */

static const struct geod_geodesic *wgs84(void)
{
    static _Thread_local struct geod_geodesic g;
    static _Thread_local int ready = 0;
    if (!ready) {
        geod_init(&g, 6378137.0, 1.0 / 298.257223563);
        ready = 1;
    }
    return &g;
}

static double dist_m(double la1, double lo1, double la2, double lo2)
{
    double s;
    geod_inverse(wgs84(), la1, lo1, la2, lo2, &s, NULL, NULL);
    return s;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static const char *pos(char *buf, size_t n, double lat, double lon)
{
    lon = remainder(lon, 360.0);
    snprintf(buf, n, "%.3f %c %.3f %c", fabs(lat), lat < 0 ? 'S' : 'N', fabs(lon),
             lon < 0 ? 'W' : 'E');
    return buf;
}

/* Everything one search shares. Longitudes are in the mask's frame
 * [lon0, lon0 + 360). */
typedef struct ctx {
    const zm_landmask *m;
    double safety_m;
    zm_landmask_info mi;
    double rlat0, rlat1, rlon0, rlon1; /* region, frame longitudes */
    /* flood fill over mask cells rows fi0.., columns fj0.. (fni x fnj) */
    int fi0, fj0, fni, fnj;
    uint8_t *reach;
    double la1, lo1, la2, lo2; /* departure and destination */
} ctx;

static double frame_lon(const ctx *c, double lon)
{
    double x = fmod(lon - c->mi.lon0_deg, 360.0);
    if (x < 0)
        x += 360.0;
    return c->mi.lon0_deg + x;
}

static int clear(const ctx *c, double la1, double lo1, double la2, double lo2)
{
    return zm_landmask_segment(c->m, la1, lo1, la2, lo2, c->safety_m, NULL, NULL) ==
           ZM_GEO_WATER;
}

/* clear(), and with a margin: away from the departure and destination the
 * segment must pass at safety_m plus 1.05 cell diagonals. The route sails
 * each segment cut into legs, whose chords in the raster differ from the
 * segment's by up to a tenth of a cell and so may touch a neighbouring
 * cell; the coast-distance field changes by at most the distance between
 * cell centres, so with the margin every such neighbour passes at safety_m.
 * Within 4 cell diagonals of the endpoints, whose own cells may lie on the
 * edge of the safety distance, only safety_m is asked. */
static int clear_strict(const ctx *c, double la1, double lo1, double la2, double lo2)
{
    if (!clear(c, la1, lo1, la2, lo2))
        return 0;
    const double diag_m = c->mi.cell_deg * DEG_M * M_SQRT2, r = 4 * diag_m;
    int e1 = (la1 == c->la1 && lo1 == c->lo1) || (la1 == c->la2 && lo1 == c->lo2);
    int e2 = (la2 == c->la1 && lo2 == c->lo1) || (la2 == c->la2 && lo2 == c->lo2);
    struct geod_geodesicline line;
    geod_inverseline(&line, wgs84(), la1, lo1, la2, lo2, GEOD_LATITUDE | GEOD_LONGITUDE |
                                                             GEOD_DISTANCE_IN | GEOD_LONG_UNROLL);
    double s0 = e1 ? r : 0, s1 = e2 ? line.s13 - r : line.s13;
    if (!(s1 > s0))
        return 1;
    double a1, b1, a2, b2;
    geod_genposition(&line, GEOD_LONG_UNROLL, s0, &a1, &b1, NULL, NULL, NULL, NULL, NULL, NULL);
    geod_genposition(&line, GEOD_LONG_UNROLL, s1, &a2, &b2, NULL, NULL, NULL, NULL, NULL, NULL);
    return zm_landmask_segment(c->m, a1, b1, a2, b2, c->safety_m + 1.05 * diag_m, NULL, NULL) ==
           ZM_GEO_WATER;
}

/* Is the point's mask cell in the departure's component? */
static int reached(const ctx *c, double lat, double lon)
{
    if (lat < c->rlat0 || lat > c->rlat1 || lon < c->rlon0 || lon > c->rlon1)
        return 0;
    int i = (int)floor((lat - c->mi.lat0_deg) / c->mi.cell_deg) - c->fi0;
    int j = (int)floor((lon - c->mi.lon0_deg) / c->mi.cell_deg) - c->fj0;
    if (i < 0 || i >= c->fni || j < 0 || j >= c->fnj)
        return 0;
    return c->reach[(size_t)i * (size_t)c->fnj + (size_t)j];
}

/* 4-connected flood fill of the cells that are water at safety_m, from the
 * departure's cell: two such neighbours' centres are joined by a chord that
 * touches only those two cells, so the fill is the raster's own
 * connectivity at the safety distance. */
static int flood(ctx *c, double lat, double lon, zm_error *err)
{
    const double d = c->mi.cell_deg;
    c->fi0 = (int)floor((c->rlat0 - c->mi.lat0_deg) / d);
    c->fj0 = (int)floor((c->rlon0 - c->mi.lon0_deg) / d);
    int fi1 = (int)floor((c->rlat1 - c->mi.lat0_deg) / d);
    int fj1 = (int)floor((c->rlon1 - c->mi.lon0_deg) / d);
    if (c->fi0 < 0)
        c->fi0 = 0;
    if (c->fj0 < 0)
        c->fj0 = 0;
    if (fi1 >= c->mi.nrows)
        fi1 = c->mi.nrows - 1;
    if (fj1 >= c->mi.ncols)
        fj1 = c->mi.ncols - 1;
    c->fni = fi1 - c->fi0 + 1;
    c->fnj = fj1 - c->fj0 + 1;
    size_t nc = (size_t)c->fni * (size_t)c->fnj;
    c->reach = calloc(nc, 1);
    int *queue = malloc(nc * sizeof *queue);
    if (!c->reach || !queue) {
        free(queue);
        return zm_error_set(err, ZM_ENOMEM, "sea path: out of memory for a %d x %d flood fill",
                            c->fni, c->fnj);
    }
    /* 1: not yet looked at is 0; 1 reached; 2 looked at, not water */
    int i0 = (int)floor((lat - c->mi.lat0_deg) / d) - c->fi0;
    int j0 = (int)floor((lon - c->mi.lon0_deg) / d) - c->fj0;
    size_t head = 0, tail = 0;
    c->reach[(size_t)i0 * (size_t)c->fnj + (size_t)j0] = 1;
    queue[tail++] = i0 * c->fnj + j0;
    static const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    while (head < tail) {
        int k = queue[head++], i = k / c->fnj, j = k % c->fnj;
        for (int e = 0; e < 4; e++) {
            int ii = i + di[e], jj = j + dj[e];
            if (ii < 0 || ii >= c->fni || jj < 0 || jj >= c->fnj)
                continue;
            uint8_t *r = &c->reach[(size_t)ii * (size_t)c->fnj + (size_t)jj];
            if (*r)
                continue;
            double la = c->mi.lat0_deg + (c->fi0 + ii + 0.5) * d;
            double lo = c->mi.lon0_deg + (c->fj0 + jj + 0.5) * d;
            if (zm_landmask_classify(c->m, la, lo, c->safety_m) == ZM_GEO_WATER) {
                *r = 1;
                queue[tail++] = ii * c->fnj + jj;
            } else {
                *r = 2;
            }
        }
    }
    free(queue);
    for (size_t k = 0; k < nc; k++) /* keep 1 for reached, 0 otherwise */
        c->reach[k] = c->reach[k] == 1;
    return ZM_OK;
}

/* ---- A* on a grid ------------------------------------------------------- */

enum { NDIR = 16 };
static const int DI[NDIR] = {0, 1, 0, -1, 1, 1, -1, -1, 1, 2, -1, -2, 1, 2, -1, -2};
static const int DJ[NDIR] = {1, 0, -1, 0, 1, -1, 1, -1, 2, 1, 2, 1, -2, -1, -2, -1};

typedef struct grid {
    double lat0, lon0, dlat, dlon;
    int nlat, nlon;
} grid;

static double glat(const grid *g, int k) { return g->lat0 + (k / g->nlon) * g->dlat; }
static double glon(const grid *g, int k) { return g->lon0 + (k % g->nlon) * g->dlon; }

/* A* from node s to node t. Returns ZM_OK with the node path in *path (owned),
 * ZM_ENOTATTAINABLE when t is not reached, or ZM_ENOMEM. fast: edges far
 * from any coast pass without the walk. */
static int astar(const ctx *c, const grid *g, int s, int t, int fast, int **path, int *npath,
                 double *len_m, long *expansions, zm_error *err)
{
    size_t N = (size_t)g->nlat * (size_t)g->nlon;
    double *gc = malloc(N * sizeof *gc);
    int *par = malloc(N * sizeof *par);
    uint8_t *st = calloc(N, 1); /* 0 unseen, 1 open, 2 closed, 3 unusable */
    double *cost = malloc((size_t)g->nlat * NDIR * sizeof *cost);
    zm_heap h = {NULL, 0, 0};
    int rc = ZM_OK;
    if (!gc || !par || !st || !cost) {
        rc = zm_error_set(err, ZM_ENOMEM, "sea path: out of memory for a %d x %d grid", g->nlat,
                          g->nlon);
        goto out;
    }
    /* edge lengths depend only on the row and the direction */
    for (int r = 0; r < g->nlat; r++)
        for (int e = 0; e < NDIR; e++) {
            double la = g->lat0 + r * g->dlat, la2 = la + DI[e] * g->dlat;
            cost[r * NDIR + e] = fabs(la2) <= 90 ? dist_m(la, 0, la2, DJ[e] * g->dlon) : HUGE_VAL;
        }
    const double tl = glat(g, t), to = glon(g, t);
    const double cell_m = c->mi.cell_deg * DEG_M * M_SQRT2;
    gc[s] = 0;
    par[s] = -1;
    st[s] = 1;
    if (zm_heap_push(&h, dist_m(glat(g, s), glon(g, s), tl, to), s)) {
        rc = zm_error_set(err, ZM_ENOMEM, "sea path: out of memory");
        goto out;
    }
    int found = 0;
    while (h.n > 0) {
        zm_heap_item it = zm_heap_pop(&h);
        int u = it.node;
        if (st[u] == 2)
            continue;
        st[u] = 2;
        (*expansions)++;
        if (u == t) {
            found = 1;
            break;
        }
        int ui = u / g->nlon, uj = u % g->nlon;
        double ula = glat(g, u), ulo = glon(g, u), coast = 0;
        if (fast) {
            zm_error e2 = {0};
            if (zm_landmask_coast_distance(c->m, ula, ulo, &coast, &e2))
                coast = 0;
        }
        for (int e = 0; e < NDIR; e++) {
            int vi = ui + DI[e], vj = uj + DJ[e];
            if (vi < 0 || vi >= g->nlat || vj < 0 || vj >= g->nlon)
                continue;
            int v = vi * g->nlon + vj;
            if (st[v] >= 2)
                continue;
            double w = cost[ui * NDIR + e];
            if (st[v] == 1 && gc[u] + w >= gc[v])
                continue;
            double vla = glat(g, v), vlo = glon(g, v);
            if (st[v] == 0 && !reached(c, vla, vlo)) {
                st[v] = 3;
                continue;
            }
            /* Every cell the edge touches lies within w plus a cell diagonal
             * of u's cell, so its coast distance is at least u's less that
             * (the field is a distance transform); 1.5 x covers the local
             * metric's distortion over the edge. */
            int ok = fast && coast > c->safety_m + 1.5 * (w + 2 * cell_m) ? 1
                                                                            : clear(c, ula, ulo,
                                                                                    vla, vlo);
            if (!ok)
                continue;
            if (st[v] == 0)
                st[v] = 1;
            gc[v] = gc[u] + w;
            par[v] = u;
            if (zm_heap_push(&h, gc[v] + dist_m(vla, vlo, tl, to), v)) {
                rc = zm_error_set(err, ZM_ENOMEM, "sea path: out of memory");
                goto out;
            }
        }
    }
    if (!found) {
        rc = ZM_ENOTATTAINABLE;
        goto out;
    }
    int n = 0;
    for (int k = t; k >= 0; k = par[k])
        n++;
    int *p = malloc((size_t)n * sizeof *p);
    if (!p) {
        rc = zm_error_set(err, ZM_ENOMEM, "sea path: out of memory");
        goto out;
    }
    int i = n;
    for (int k = t; k >= 0; k = par[k])
        p[--i] = k;
    *path = p;
    *npath = n;
    *len_m = gc[t];
out:
    free(gc);
    free(par);
    free(st);
    free(cost);
    free(h.a);
    return rc;
}

/* ---- Polyline helpers --------------------------------------------------- */

static double poly_len(const double *la, const double *lo, int n)
{
    double s = 0;
    for (int k = 0; k + 1 < n; k++)
        s += dist_m(la[k], lo[k], la[k + 1], lo[k + 1]);
    return s;
}

static int in_region(const ctx *c, double la, double lo)
{
    return la >= c->rlat0 && la <= c->rlat1 && lo >= c->rlon0 && lo <= c->rlon1;
}

/* Step 5: pattern search on each turning point, then drop the turning
 * points whose neighbours see each other. */
static void shorten(const ctx *c, double *la, double *lo, int *np, double step0_deg)
{
    int n = *np;
    const double step_min = 0.25 * c->mi.cell_deg;
    static const int MI[8] = {1, -1, 0, 0, 1, 1, -1, -1}, MJ[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    for (double step = step0_deg; step >= step_min; step *= 0.5) {
        for (int sweep = 0, moved = 1; moved && sweep < 20; sweep++) {
            moved = 0;
            for (int k = 1; k + 1 < n; k++) {
                double here = dist_m(la[k - 1], lo[k - 1], la[k], lo[k]) +
                              dist_m(la[k], lo[k], la[k + 1], lo[k + 1]);
                for (int tries = 0; tries < 64; tries++) {
                    int best = -1;
                    double best_len = here;
                    double sl = step / fmax(cos(la[k] * M_PI / 180), 0.05);
                    for (int e = 0; e < 8; e++) {
                        double a = la[k] + MI[e] * step, b = lo[k] + MJ[e] * sl;
                        if (!in_region(c, a, b))
                            continue;
                        double l = dist_m(la[k - 1], lo[k - 1], a, b) +
                                   dist_m(a, b, la[k + 1], lo[k + 1]);
                        if (l < best_len - 1e-3 && clear_strict(c, la[k - 1], lo[k - 1], a, b) &&
                            clear_strict(c, a, b, la[k + 1], lo[k + 1])) {
                            best = e;
                            best_len = l;
                        }
                    }
                    if (best < 0)
                        break;
                    la[k] += MI[best] * step;
                    lo[k] += MJ[best] * sl;
                    here = best_len;
                    moved = 1;
                }
            }
            for (int k = 1; k + 1 < n;) {
                if (clear_strict(c, la[k - 1], lo[k - 1], la[k + 1], lo[k + 1])) {
                    memmove(la + k, la + k + 1, (size_t)(n - k - 1) * sizeof *la);
                    memmove(lo + k, lo + k + 1, (size_t)(n - k - 1) * sizeof *lo);
                    n--;
                    moved = 1;
                } else {
                    k++;
                }
            }
        }
    }
    *np = n;
}

/* ---- The search ---------------------------------------------------------- */

static int check_end(const ctx *c, const char *what, double lat, double lon, zm_error *err)
{
    char p[48];
    if (!in_region(c, lat, lon))
        return zm_error_set(err, ZM_ERANGE, "sea path: the %s %s is outside the %s", what,
                            pos(p, sizeof p, lat, lon), "land mask or region");
    zm_geo_status s = zm_landmask_classify(c->m, lat, lon, c->safety_m);
    if (s == ZM_GEO_LAND)
        return zm_error_set(err, ZM_ERANGE, "sea path: the %s %s is on land", what,
                            pos(p, sizeof p, lat, lon));
    if (s == ZM_GEO_NEAR_COAST) {
        double d = 0;
        zm_error e2 = {0};
        zm_landmask_coast_distance(c->m, lat, lon, &d, &e2);
        return zm_error_set(err, ZM_ERANGE,
                            "sea path: the %s %s is %.0f m from the coast, nearer than the "
                            "safety distance %.0f m",
                            what, pos(p, sizeof p, lat, lon), d, c->safety_m);
    }
    if (s != ZM_GEO_WATER)
        return zm_error_set(err, ZM_ERANGE, "sea path: the %s %s is outside the land mask", what,
                            pos(p, sizeof p, lat, lon));
    return ZM_OK;
}

void zm_seapath_free(zm_seapath *p)
{
    if (!p)
        return;
    free(p->lat_deg);
    free(p->lon_deg);
    memset(p, 0, sizeof *p);
}

static int set_points(zm_seapath *out, const double *la, const double *lo, int n, double shift)
{
    out->lat_deg = malloc((size_t)n * sizeof *out->lat_deg);
    out->lon_deg = malloc((size_t)n * sizeof *out->lon_deg);
    if (!out->lat_deg || !out->lon_deg)
        return -1;
    for (int k = 0; k < n; k++) {
        out->lat_deg[k] = la[k];
        out->lon_deg[k] = lo[k] + shift;
    }
    out->n = n;
    return 0;
}

/* One grid of spacing h over the box around the geodesic with margin mg
 * (degrees), clipped to the region; both endpoints are nodes. */
static int make_grid(const ctx *c, double la1, double lo1, double la2, double lo2,
                     const double box[4], double h, double mg, grid *g, int *s, int *t,
                     int *covers)
{
    double lat_lo = fmax(box[0] - mg, c->rlat0), lat_hi = fmin(box[1] + mg, c->rlat1);
    double lon_lo = fmax(box[2] - mg / fmax(cos(fmax(fabs(box[0]), fabs(box[1])) * M_PI / 180),
                                            0.1),
                         c->rlon0);
    double lon_hi = fmin(box[3] + mg / fmax(cos(fmax(fabs(box[0]), fabs(box[1])) * M_PI / 180),
                                            0.1),
                         c->rlon1);
    *covers = lat_lo <= c->rlat0 && lat_hi >= c->rlat1 && lon_lo <= c->rlon0 &&
              lon_hi >= c->rlon1;
    double dla = la2 - la1, dlo = lo2 - lo1;
    int cj = (int)lround(fabs(dla) / h), ci = (int)lround(fabs(dlo) / h);
    g->dlat = cj > 0 ? fabs(dla) / cj : h;
    g->dlon = ci > 0 ? fabs(dlo) / ci : h;
    int jn = (int)floor((la1 - lat_lo) / g->dlat + 1e-9);
    int in = (int)floor((lo1 - lon_lo) / g->dlon + 1e-9);
    g->lat0 = la1 - jn * g->dlat;
    g->lon0 = lo1 - in * g->dlon;
    g->nlat = (int)floor((lat_hi - g->lat0) / g->dlat + 1e-9) + 1;
    g->nlon = (int)floor((lon_hi - g->lon0) / g->dlon + 1e-9) + 1;
    int jg = jn + (dla >= 0 ? cj : -cj), ig = in + (dlo >= 0 ? ci : -ci);
    if ((long)g->nlat * g->nlon > MAX_NODES || jg < 0 || jg >= g->nlat || ig < 0 ||
        ig >= g->nlon)
        return -1;
    *s = jn * g->nlon + in;
    *t = jg * g->nlon + ig;
    return 0;
}

/* The arguments of zm_seapath_find other than the mask and the path. */
static int check_args(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg,
                      const zm_seapath_opts *o, zm_error *err)
{
    if (!(fabs(lat1_deg) <= 90) || !(fabs(lat2_deg) <= 90) || !isfinite(lon1_deg) ||
        !isfinite(lon2_deg))
        return zm_error_set(err, ZM_EINVAL,
                            "sea path: endpoints must be finite with |latitude| <= 90, got "
                            "(%g, %g) and (%g, %g)",
                            lat1_deg, lon1_deg, lat2_deg, lon2_deg);
    if (!(o->safety_m >= 0) || !isfinite(o->safety_m))
        return zm_error_set(err, ZM_EINVAL, "sea path: safety distance must be >= 0 m, got %g",
                            o->safety_m);
    if (!(o->grid_deg >= 0) || o->grid_deg > 10)
        return zm_error_set(err, ZM_EINVAL, "sea path: grid spacing must lie in [0, 10] deg, got %g",
                            o->grid_deg);
    return ZM_OK;
}

/* The options' region (all four 0: none) cut from the mask's. */
static int set_region(ctx *cp, const zm_seapath_opts *o, zm_error *err)
{
    ctx c = *cp;
    if (o->lat_min_deg != 0 || o->lat_max_deg != 0 || o->lon_min_deg != 0 ||
        o->lon_max_deg != 0) {
        if (!(o->lat_min_deg < o->lat_max_deg) || !(o->lon_min_deg < o->lon_max_deg) ||
            !(o->lon_max_deg - o->lon_min_deg <= 360))
            return zm_error_set(err, ZM_EINVAL,
                                "sea path: region needs lat_min < lat_max and lon_min < lon_max "
                                "(at most 360 deg apart), got %g..%g, %g..%g",
                                o->lat_min_deg, o->lat_max_deg, o->lon_min_deg, o->lon_max_deg);
        double a = frame_lon(&c, o->lon_min_deg), b = a + (o->lon_max_deg - o->lon_min_deg);
        c.rlat0 = fmax(c.rlat0, o->lat_min_deg);
        c.rlat1 = fmin(c.rlat1, o->lat_max_deg);
        c.rlon0 = fmax(c.rlon0, a);
        c.rlon1 = fmin(c.rlon1, b);
        if (!(c.rlat0 < c.rlat1) || !(c.rlon0 < c.rlon1))
            return zm_error_set(err, ZM_EINVAL, "sea path: the region does not overlap the mask");
    }
    *cp = c;
    return ZM_OK;
}

/* The box of the two ends, grown to hold the geodesic between them where
 * it stays in the frame: lat_min, lat_max, lon_min, lon_max. */
static void geodesic_box(double lat1_deg, double lo1, double lat2_deg, double lo2, double box[4])
{
    box[0] = fmin(lat1_deg, lat2_deg);
    box[1] = fmax(lat1_deg, lat2_deg);
    box[2] = fmin(lo1, lo2);
    box[3] = fmax(lo1, lo2);
    enum { NP = 65 };
    double la[NP], lo[NP];
    zm_error e2 = {0};
    if (zm_geo_points(lat1_deg, lo1, lat2_deg, lo2, NP, la, lo, &e2) == ZM_OK &&
        fabs(lo[NP - 1] - lo2) < 1e-6) /* the geodesic stays in the frame */
        for (int k = 0; k < NP; k++) {
            box[0] = fmin(box[0], la[k]);
            box[1] = fmax(box[1], la[k]);
            box[2] = fmin(box[2], lo[k]);
            box[3] = fmax(box[3], lo[k]);
        }
}

/* String pulling: from each point, the farthest later one in clear sight;
 * the points kept are moved to the front of la, lo; returns their number. */
static int pull_string(const ctx *c, double *la, double *lo, int npath)
{
    int n = 1;
    for (int cur = 0; cur < npath - 1;) {
        int j = npath - 1;
        while (j > cur + 1 && !clear_strict(c, la[cur], lo[cur], la[j], lo[j]))
            j--;
        la[n] = la[j]; /* n <= j: overwriting in place is safe */
        lo[n] = lo[j];
        n++;
        cur = j;
    }
    return n;
}

/* The path when the geodesic itself is clear: its two ends. */
static int geodesic_path(zm_seapath *out, double lat1_deg, double lo1, double lat2_deg,
                         double lo2, double lon2_deg, double shift, double t0, zm_error *err)
{
    double la[2] = {lat1_deg, lat2_deg}, lo[2] = {lo1, lo2};
    if (set_points(out, la, lo, 2, shift)) {
        zm_seapath_free(out);
        return zm_error_set(err, ZM_ENOMEM, "sea path: out of memory");
    }
    /* the geodesic may go the other way round than the frame: keep the
     * caller's destination longitude */
    out->lon_deg[1] = lon2_deg;
    out->length_m = out->geodesic_m;
    out->wall_s = now_s() - t0;
    return ZM_OK;
}

int zm_seapath_find(const zm_landmask *m, double lat1_deg, double lon1_deg, double lat2_deg,
                    double lon2_deg, const zm_seapath_opts *o, zm_seapath *out, zm_error *err)
{
    double t0 = now_s();
    memset(out, 0, sizeof *out);
    if (!m || !o)
        return zm_error_set(err, ZM_EINVAL, "sea path: the land mask and options must be given");
    int rc;
    if ((rc = check_args(lat1_deg, lon1_deg, lat2_deg, lon2_deg, o, err)))
        return rc;
    ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.safety_m = o->safety_m;
    zm_landmask_get_info(m, &c.mi);
    c.rlat0 = c.mi.lat0_deg;
    c.rlat1 = c.mi.lat0_deg + c.mi.nrows * c.mi.cell_deg;
    c.rlon0 = c.mi.lon0_deg;
    c.rlon1 = c.mi.lon0_deg + c.mi.ncols * c.mi.cell_deg;
    if ((rc = set_region(&c, o, err)))
        return rc;
    const double lo1 = frame_lon(&c, lon1_deg), lo2 = frame_lon(&c, lon2_deg);
    const double shift = lon1_deg - lo1; /* back to the caller's longitudes */
    if ((rc = check_end(&c, "departure", lat1_deg, lo1, err)) ||
        (rc = check_end(&c, "destination", lat2_deg, lo2, err)))
        return rc;
    out->geodesic_m = dist_m(lat1_deg, lo1, lat2_deg, lo2);
    /* 1. the geodesic itself */
    c.la1 = lat1_deg;
    c.lo1 = lo1;
    c.la2 = lat2_deg;
    c.lo2 = lo2;
    if (clear_strict(&c, lat1_deg, lo1, lat2_deg, lo2))
        return geodesic_path(out, lat1_deg, lo1, lat2_deg, lo2, lon2_deg, shift, t0, err);
    /* 2. reachability */
    if ((rc = flood(&c, lat1_deg, lo1, err)))
        goto fail;
    if (!reached(&c, lat2_deg, lo2)) {
        char p1[48], p2[48];
        rc = zm_error_set(err, ZM_ENOTATTAINABLE,
                          "sea path: the destination %s is enclosed: no water at least %.0f m "
                          "from land joins it to the departure %s within the land mask%s",
                          pos(p2, sizeof p2, lat2_deg, lo2), c.safety_m,
                          pos(p1, sizeof p1, lat1_deg, lo1),
                          o->lat_min_deg != o->lat_max_deg ? " and region" : "");
        goto fail;
    }
    /* 3. A* on grids: the box grows, then the spacing shrinks */
    double box[4];
    geodesic_box(lat1_deg, lo1, lat2_deg, lo2, box);
    double span = fmax(box[1] - box[0], box[3] - box[2]);
    double hmin = 2 * c.mi.cell_deg;
    double h = o->grid_deg > 0 ? fmax(o->grid_deg, c.mi.cell_deg)
                               : fmax(fmin(fmax(4 * c.mi.cell_deg, span / 200), 0.25), hmin);
    int *path = NULL, npath = 0;
    double glen = 0;
    grid g;
    int capped = 0;
    for (;;) {
        int found = 0;
        for (double mg = fmax(1.0, 0.1 * span);; mg *= 2) {
            int s, t, covers;
            if (make_grid(&c, lat1_deg, lo1, lat2_deg, lo2, box, h, mg, &g, &s, &t, &covers)) {
                capped = 1; /* over MAX_NODES: the box stops growing */
                break;
            }
            for (int fast = 1; fast >= 0; fast--) {
                rc = astar(&c, &g, s, t, fast, &path, &npath, &glen, &out->expansions, err);
                if (rc == ZM_ENOTATTAINABLE)
                    break;
                if (rc)
                    goto fail;
                /* every edge of the path walked; should the coast-distance
                 * shortcut have passed one that the walk does not, search
                 * again walking every edge */
                int ok = 1;
                for (int k = 0; k + 1 < npath && ok; k++)
                    ok = clear(&c, glat(&g, path[k]), glon(&g, path[k]), glat(&g, path[k + 1]),
                               glon(&g, path[k + 1]));
                if (ok) {
                    found = 1;
                    break;
                }
                free(path);
                path = NULL;
            }
            if (found || covers)
                break;
        }
        if (found)
            break;
        if (h <= hmin * 1.001 || (capped && path == NULL && out->expansions == 0)) {
            char p1[48], p2[48];
            rc = zm_error_set(err, ZM_ENOTATTAINABLE,
                              "sea path: no path of geodesic segments at least %.0f m from land "
                              "found from %s to %s on grids down to %.3f deg, though the land "
                              "mask's cells join them: %s",
                              c.safety_m, pos(p1, sizeof p1, lat1_deg, lo1),
                              pos(p2, sizeof p2, lat2_deg, lo2), h,
                              capped ? "the search grid reached its size limit"
                                     : "the passage is narrower than the grid");
            goto fail;
        }
        h = fmax(0.5 * h, hmin);
    }
    free(c.reach);
    c.reach = NULL;
    /* 4. string pulling */
    double *la = malloc((size_t)npath * sizeof *la), *lo = malloc((size_t)npath * sizeof *lo);
    if (!la || !lo) {
        free(la);
        free(lo);
        free(path);
        rc = zm_error_set(err, ZM_ENOMEM, "sea path: out of memory");
        goto fail;
    }
    for (int k = 0; k < npath; k++) {
        la[k] = glat(&g, path[k]);
        lo[k] = glon(&g, path[k]);
    }
    la[0] = lat1_deg;
    lo[0] = lo1;
    la[npath - 1] = lat2_deg;
    lo[npath - 1] = lo2;
    out->grid_m = glen;
    out->grid_used_deg = h;
    int n = pull_string(&c, la, lo, npath);
    free(path);
    out->pulled_m = poly_len(la, lo, n);
    /* 5. move the turning points */
    shorten(&c, la, lo, &n, 0.5 * h);
    out->length_m = poly_len(la, lo, n);
    int bad = set_points(out, la, lo, n, shift);
    free(la);
    free(lo);
    if (bad) {
        zm_seapath_free(out);
        return zm_error_set(err, ZM_ENOMEM, "sea path: out of memory");
    }
    out->wall_s = now_s() - t0;
    return ZM_OK;
fail:
    free(c.reach);
    zm_seapath_free(out);
    return rc;
}
