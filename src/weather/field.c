/* The memory of a forecast field (zm_field, weather_internal.h): its value
 * block, on huge pages when large, its rows (the part of each row a
 * voyage's corridor keeps, forecast.h zm_corridor) and their filling, and
 * its release. Apart from forecast.c so that the readers and the guarded
 * reader, which fill fields, and the container, which calls them, do not
 * call each other for it.
 * SPDX-License-Identifier: MIT */
#include <gsl/gsl_math.h> /* M_PI */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "weather_internal.h"

/* Asks for transparent huge pages in the 2 MB-aligned interior of a block
 * of 8 MB or more (weather_internal.h, zm_field_data_alloc). */
void zm_field_advise_huge(void *p, size_t bytes)
{
#ifdef MADV_HUGEPAGE
    const size_t huge = (size_t)2 << 20;
    if (p && bytes >= 4 * huge) {
        uintptr_t a = ((uintptr_t)p + huge - 1) & ~(uintptr_t)(huge - 1);
        uintptr_t z = ((uintptr_t)p + bytes) & ~(uintptr_t)(huge - 1);
        if (z > a)
            madvise((void *)a, z - a, MADV_HUGEPAGE);
    }
#else
    (void)p, (void)bytes;
#endif
}

void *zm_field_data_alloc(size_t bytes)
{
#ifdef MADV_HUGEPAGE
    /* a big block on whole huge pages: no 4 kB pages at its ends (up to
     * 2 MB of the last huge page unused) */
    const size_t huge = (size_t)2 << 20;
    if (bytes >= 4 * huge && bytes <= SIZE_MAX - huge) {
        size_t whole = (bytes + huge - 1) / huge * huge;
        void *p = NULL;
        if (posix_memalign(&p, huge, whole) == 0) {
            madvise(p, whole, MADV_HUGEPAGE);
            return p;
        }
        return NULL;
    }
#endif
    void *p = malloc(bytes);
    zm_field_advise_huge(p, bytes);
    return p;
}

void zm_field_free(zm_field *f)
{
    if (!f)
        return;
    free(f->time_s);
    free(f->data);
    free(f->rows);
    f->time_s = NULL;
    f->data = NULL;
    f->rows = NULL;
}

/* ---- rows: where a field's values are (forecast.h, zm_field_row) -------- */

/* 12 h: files of one forecast step each (GFS, ECMWF open data, GEFS step
 * 3 or 6 h) are joined in time after reading; a file's last step is kept
 * where the cone reaches this much later. */
#define STEP_SLACK_S 43200.0
/* widening of every spherical bound (forecast.h, zm_corridor: geodesic
 * distances on WGS 84 and on the sphere differ by less than 0.6 %) */
#define BOUND_WIDEN 1.01
/* cells added at each end of a row's interval: the nodes are tested with
 * bounds widened by a cell's diagonal, which already holds every corner of
 * a point inside; these are against round-off only */
#define ROW_PAD 2

typedef struct uvec {
    double x, y, z;
} uvec;

static uvec unit_vector(double lat_deg, double lon_deg)
{
    double la = lat_deg * (M_PI / 180), lo = lon_deg * (M_PI / 180);
    uvec u = {cos(la) * cos(lo), cos(la) * sin(lo), sin(la)};
    return u;
}

/* Great-circle angle [rad] between unit vectors (acos of the dot product,
 * clamped against round-off). */
static double angle(uvec a, uvec b)
{
    double d = a.x * b.x + a.y * b.y + a.z * b.z;
    return acos(d > 1 ? 1 : d < -1 ? -1 : d);
}

/* The shortest run of columns holding every member of a row: [*lo, *hi]
 * (hi may pass nlon - 1 on a periodic row, meaning modulo nlon); 0 if the
 * row has none. Non-periodic: the first and the last member. Periodic: the
 * complement of the longest run of non-members round the circle. */
static int row_hull(const unsigned char *in, int nlon, int periodic, int *lo, int *hi)
{
    int first = -1, last = -1;
    for (int i = 0; i < nlon; i++)
        if (in[i]) {
            if (first < 0)
                first = i;
            last = i;
        }
    if (first < 0)
        return 0;
    *lo = first;
    *hi = last;
    if (!periodic)
        return 1;
    /* the longest gap, the one across the seam included */
    int gap = nlon - 1 - last + first, gap_end = first, run = 0;
    for (int i = first; i <= last; i++) {
        if (!in[i]) {
            run++;
            continue;
        }
        if (run > gap) {
            gap = run;
            gap_end = i;
        }
        run = 0;
    }
    if (gap_end != first) { /* the longest gap lies inside: the hull wraps */
        *lo = gap_end;
        *hi = gap_end - gap - 1 + nlon;
    }
    return 1;
}

/* Angular radius of the cone at time t [rad], widened (zm_corridor). */
static double cone_radius(const zm_corridor *c, double t_s, double diag)
{
    double d = c->max_sog_mps * fmax(0.0, t_s - c->t_depart_s) + c->start_radius_m;
    return d / ZM_CORRIDOR_EARTH_RADIUS_M * BOUND_WIDEN + diag;
}

/* The columns of row j inside the ellipses, as a hull [lo, hi]; dA[i] the
 * angle from the departure to each node. 0: none. */
static int ellipse_row(const zm_field *f, const zm_corridor *c, const uvec *P, const double *D,
                       int j, unsigned char *in, double *dA, int *lo, int *hi)
{
    double lat = f->lat0_deg + j * f->dlat_deg;
    for (int i = 0; i < f->nlon; i++) {
        uvec p = unit_vector(lat, f->lon0_deg + i * f->dlon_deg);
        dA[i] = angle(P[0], p);
        double prev = dA[i];
        in[i] = 0;
        for (int w = 0; w + 1 < c->npoints && !in[i]; w++) {
            double next = angle(P[w + 1], p);
            in[i] = prev + next <= D[w];
            prev = next;
        }
    }
    return row_hull(in, f->nlon, f->periodic, lo, hi);
}

/* The part of [lo, hi] (no wrap) within the cone's radius rho: dA is
 * smallest at column m and grows away from it on both sides (a parallel's
 * distance to a point grows with the longitude difference up to 180 deg). */
static int cone_cut(const double *dA, int lo, int hi, int m, double rho, int *a, int *b)
{
    if (!(dA[m] <= rho))
        return 0;
    int l = lo, h = m; /* first column in [lo, m] with dA <= rho */
    while (l < h) {
        int mid = (l + h) / 2;
        if (dA[mid] <= rho)
            h = mid;
        else
            l = mid + 1;
    }
    *a = l;
    l = m, h = hi; /* last column in [m, hi] with dA <= rho */
    while (l < h) {
        int mid = (l + h + 1) / 2;
        if (dA[mid] <= rho)
            l = mid;
        else
            h = mid - 1;
    }
    *b = l;
    return 1;
}

/* Row [lo, hi] (hi may pass nlon - 1 when periodic) padded and stored. */
static void set_row(const zm_field *f, int lo, int hi, zm_field_row *r)
{
    lo -= ROW_PAD;
    hi += ROW_PAD;
    if (f->periodic) {
        if (hi - lo + 1 >= f->nlon) {
            r->i0 = 0;
            r->n = f->nlon;
        } else {
            r->i0 = ((lo % f->nlon) + f->nlon) % f->nlon;
            r->n = hi - lo + 1;
        }
        return;
    }
    lo = lo < 0 ? 0 : lo;
    hi = hi > f->nlon - 1 ? f->nlon - 1 : hi;
    r->i0 = lo;
    r->n = hi - lo + 1;
}

/* The part of the rows that depends on the grid and the corridor only, not
 * on the time axis: for each row j whether the ellipses hold any of it,
 * its hull [lo, hi], the column m nearest the departure and the angles dA
 * from the departure (with the cone). Every field of a file, and of the
 * files of one product, lies on one grid under one corridor, so the last
 * one computed is kept (the nodes' acos and sincos were most of a reader
 * child's time: 19 s of CPU over the 19,890 fields of the 51-member bench,
 * tests/bench_ensemble.c). Kept for the process (reachable; freed when the
 * key changes), behind a lock for readers running in threads. */
typedef struct ellipse_cache {
    int valid;
    /* the key: the grid and the corridor */
    int nlat, nlon, periodic;
    double lat0, dlat, lon0, dlon;
    zm_corridor c;
    /* the value */
    int cone;
    double diag;
    unsigned char *any;
    int *lo, *hi, *m;
    double *dA; /* nlat x nlon with the cone, else NULL */
} ellipse_cache;

static ellipse_cache cache;
static pthread_mutex_t cache_lock = PTHREAD_MUTEX_INITIALIZER;

/* The corridor's fields that the rows depend on (the caller's struct may
 * hold anything past npoints). */
static void corridor_key(const zm_corridor *c, zm_corridor *k)
{
    memset(k, 0, sizeof *k);
    k->npoints = c->npoints;
    for (int w = 0; w < c->npoints; w++) {
        k->lat_deg[w] = c->lat_deg[w];
        k->lon_deg[w] = c->lon_deg[w];
    }
    k->half_width_m = c->half_width_m;
    k->t_depart_s = c->t_depart_s;
    k->max_sog_mps = c->max_sog_mps;
    k->start_radius_m = c->start_radius_m;
    k->step_slack_s = c->step_slack_s;
}

static int cache_hit(const zm_field *f, const zm_corridor *k)
{
    return cache.valid && cache.nlat == f->nlat && cache.nlon == f->nlon &&
           cache.periodic == f->periodic && cache.lat0 == f->lat0_deg &&
           cache.dlat == f->dlat_deg && cache.lon0 == f->lon0_deg && cache.dlon == f->dlon_deg &&
           memcmp(&cache.c, k, sizeof *k) == 0;
}

static void cache_clear(void)
{
    free(cache.any), free(cache.lo), free(cache.hi), free(cache.m), free(cache.dA);
    memset(&cache, 0, sizeof cache);
}

/* Fills the cache for f's grid and corridor c (key k): ZM_OK or ZM_ENOMEM. */
static int cache_fill(const zm_field *f, const zm_corridor *c, const zm_corridor *k)
{
    cache_clear();
    const double R = ZM_CORRIDOR_EARTH_RADIUS_M, rad = M_PI / 180;
    /* a cell's diagonal bounds the distance of any point of it to its
     * corners (cos(lat) <= 1 shortens only the longitude side) */
    double diag = hypot(f->dlat_deg, f->dlon_deg) * rad;
    uvec P[ZM_CORRIDOR_MAX_POINTS];
    double D[ZM_CORRIDOR_MAX_POINTS], h = c->half_width_m / R;
    for (int w = 0; w < c->npoints; w++)
        P[w] = unit_vector(c->lat_deg[w], c->lon_deg[w]);
    for (int w = 0; w + 1 < c->npoints; w++) {
        /* spherical Pythagoras: the mid-leg point at h off the leg is at
         * acos(cos(half) cos h) from either end (forecast.h, zm_corridor) */
        double half = angle(P[w], P[w + 1]) / 2;
        D[w] = 2 * acos(cos(half) * cos(h)) * BOUND_WIDEN + 2 * diag;
    }
    /* the cone where a row's distance to the departure is unimodal: not on
     * a periodic grid nor a box wider than 180 deg (there: space only) */
    int cone = c->max_sog_mps > 0 && !f->periodic && f->nlon * f->dlon_deg <= 180;
    size_t nlat = (size_t)f->nlat, nlon = (size_t)f->nlon;
    cache.any = malloc(nlat);
    cache.lo = malloc(nlat * sizeof *cache.lo);
    cache.hi = malloc(nlat * sizeof *cache.hi);
    cache.m = malloc(nlat * sizeof *cache.m);
    cache.dA = malloc((cone ? nlat * nlon : nlon) * sizeof *cache.dA);
    unsigned char *in = malloc(nlon);
    if (!cache.any || !cache.lo || !cache.hi || !cache.m || !cache.dA || !in) {
        free(in);
        cache_clear();
        return ZM_ENOMEM;
    }
    for (int j = 0; j < f->nlat; j++) {
        double *dA = cache.dA + (cone ? (size_t)j * nlon : 0);
        int lo = 0, hi = -1;
        int any = ellipse_row(f, c, P, D, j, in, dA, &lo, &hi);
        int m = lo;
        for (int i = lo; any && cone && i <= hi; i++)
            if (dA[i] < dA[m])
                m = i;
        cache.any[j] = (unsigned char)any;
        cache.lo[j] = lo;
        cache.hi[j] = hi;
        cache.m[j] = m;
    }
    free(in);
    if (!cone) {
        free(cache.dA);
        cache.dA = NULL;
    }
    cache.nlat = f->nlat;
    cache.nlon = f->nlon;
    cache.periodic = f->periodic;
    cache.lat0 = f->lat0_deg;
    cache.dlat = f->dlat_deg;
    cache.lon0 = f->lon0_deg;
    cache.dlon = f->dlon_deg;
    cache.c = *k;
    cache.cone = cone;
    cache.diag = diag;
    cache.valid = 1;
    return ZM_OK;
}

/* The rows of f from the cache (its grid's and corridor's): each time
 * step's cut of the cone. */
static void rows_from_cache(const zm_field *f, const zm_corridor *c, zm_field_row *rows)
{
    double slack = c->step_slack_s > 0 ? c->step_slack_s : STEP_SLACK_S;
    for (int j = 0; j < f->nlat; j++) {
        int any = cache.any[j], lo = cache.lo[j], hi = cache.hi[j], m = cache.m[j];
        const double *dA = cache.cone ? cache.dA + (size_t)j * (size_t)f->nlon : NULL;
        for (int k = 0; k < f->nt; k++) {
            zm_field_row *r = &rows[(size_t)k * f->nlat + j];
            r->i0 = r->n = 0;
            int a = lo, b = hi;
            if (any && cache.cone) {
                double t_next = k + 1 < f->nt ? f->time_s[k + 1] : f->time_s[k] + slack;
                if (!cone_cut(dA, lo, hi, m, cone_radius(c, t_next, cache.diag), &a, &b))
                    continue;
            }
            if (any)
                set_row(f, a, b, r);
        }
    }
}

int zm_field_rows_init(zm_field *f, const zm_corridor *c, zm_error *err)
{
    f->rows = NULL;
    f->nvalues = (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon;
    if (!c || c->npoints < 2)
        return ZM_OK;
    if (c->npoints > ZM_CORRIDOR_MAX_POINTS || !(c->half_width_m > 0) || f->nt < 1 || f->nlat < 1 ||
        f->nlon < 1 || !f->time_s)
        return zm_error_set(err, ZM_EINVAL, "%s: '%s': an invalid corridor or grid", f->file,
                            f->variable);
    size_t nrows = (size_t)f->nt * (size_t)f->nlat;
    zm_field_row *rows = malloc(nrows * sizeof *rows);
    if (!rows)
        return zm_error_set(err, ZM_ENOMEM, "%s: '%s': out of memory for its rows", f->file,
                            f->variable);
    zm_corridor key;
    corridor_key(c, &key);
    pthread_mutex_lock(&cache_lock);
    int rc = cache_hit(f, &key) ? ZM_OK : cache_fill(f, c, &key);
    if (rc == ZM_OK)
        rows_from_cache(f, c, rows);
    pthread_mutex_unlock(&cache_lock);
    if (rc != ZM_OK) {
        free(rows);
        return zm_error_set(err, ZM_ENOMEM, "%s: '%s': out of memory for its rows", f->file,
                            f->variable);
    }
    size_t off = 0;
    for (size_t q = 0; q < nrows; q++) {
        rows[q].off = off;
        off += (size_t)rows[q].n;
    }
    f->rows = rows;
    f->nvalues = off;
    return ZM_OK;
}

size_t zm_field_store_plane(zm_field *f, int k, const float *plane)
{
    const size_t nlon = (size_t)f->nlon;
    size_t nmiss = 0;
    if (!f->rows) {
        size_t n = (size_t)f->nlat * nlon;
        float *dst = f->data + (size_t)k * n;
        memcpy(dst, plane, n * sizeof *dst);
        for (size_t q = 0; q < n; q++)
            nmiss += isnan(dst[q]) != 0;
        return nmiss;
    }
    for (int j = 0; j < f->nlat; j++) {
        const zm_field_row *r = &f->rows[(size_t)k * f->nlat + j];
        const float *src = plane + (size_t)j * nlon;
        float *dst = f->data + r->off;
        size_t n = (size_t)r->n, i0 = (size_t)r->i0, a = n < nlon - i0 ? n : nlon - i0;
        memcpy(dst, src + i0, a * sizeof *dst);
        memcpy(dst + a, src, (n - a) * sizeof *dst); /* across the seam (periodic) */
        for (size_t q = 0; q < n; q++)
            nmiss += isnan(dst[q]) != 0;
    }
    return nmiss;
}

int zm_field_apply_corridor(zm_field *f, const zm_corridor *c, zm_error *err)
{
    if (!f || f->rows || !f->data || f->nt < 1 || f->nlat < 1 || f->nlon < 1 || !f->time_s)
        return zm_error_set(err, ZM_EINVAL, "corridor: a dense field with values is needed");
    if (!c || c->npoints < 2)
        return ZM_OK;
    if (fabs(f->nlon * f->dlon_deg - 360) <= 1e-6 * f->dlon_deg)
        f->periodic = 1; /* as zm_forecast_add_field will say */
    float *dense = f->data;
    int rc = zm_field_rows_init(f, c, err);
    if (rc)
        return rc;
    f->data = zm_field_data_alloc((f->nvalues ? f->nvalues : 1) * sizeof *f->data);
    if (!f->data) {
        f->data = dense;
        free(f->rows);
        f->rows = NULL;
        f->nvalues = 0;
        return zm_error_set(err, ZM_ENOMEM, "corridor: out of memory");
    }
    size_t plane = (size_t)f->nlat * (size_t)f->nlon;
    for (int k = 0; k < f->nt; k++)
        zm_field_store_plane(f, k, dense + (size_t)k * plane);
    free(dense);
    return ZM_OK;
}
