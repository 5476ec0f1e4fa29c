/* The forecast container: fields of several files merged by role, T1
 * derived once from the period the files have, and the sampler (bilinear in
 * space, linear in time, NaN-aware, explicit "outside").
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <gsl/gsl_math.h> /* M_PI, M_SQRT2 */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include "file_guard.h"
#include "weather_internal.h"
#include "zermelo/forecast.h"

/* Positions within this many cells of a grid edge count as on it: lat0 +
 * (n-1) dlat computed in double lands within round-off of the file's last
 * coordinate (1e-6 of a 1/12 deg cell is 1 cm). */
#define EDGE_TOL 1e-6

/* Where a field's grid and time axis are, with inverses precomputed so that
 * locating a point divides nowhere. Fields with identical axes share one. */
typedef struct grid {
    int nt, nlat, nlon, periodic;
    const double *time_s; /* the first field's axis (lives as long as fc) */
    double t_first_s, t_last_s;
    int uniform;      /* equal steps: index = (t - t0) * inv_dt */
    double inv_dt;    /* 1/step [1/s] when uniform */
    double *inv_step; /* nt-1 inverse steps when not uniform (owned) */
    double lat0_deg, inv_dlat, lon0_deg, inv_dlon;
    double lon_period;     /* 360/dlon: one turn in cells */
    double inv_lon_period; /* dlon/360 */
    ptrdiff_t plane;       /* nlat*nlon */
    /* for the locator: last cell positions, last cell indices, strides */
    double y_last, x_last; /* nlat-1; nlon-1 (regional) or nlon (periodic) */
    int kmax, jmax, imax;
    ptrdiff_t dj, dt, di_last; /* di_last: step from the last column */
    /* where the values are (forecast.h, zm_field_row): NULL dense; else
     * owned here, and the fields on this grid point to it */
    zm_field_row *rows;
    size_t nvalues;
} grid;

typedef struct entry {
    int present;
    zm_field f;
    int g;         /* index into zm_forecast.grid */
    float abs_max; /* largest |value| (for zm_forecast_max_current) */
    zm_current_tiles tiles; /* currents: where (zm_forecast_max_current_in); amax NULL else */
} entry;

/* The sampled quantities; the wave direction enters as its components. */
enum { Q_HS, Q_T1, Q_COS, Q_SIN, Q_WU, Q_WV, Q_CU, Q_CV, NQ };

/* Two or four quantities on one grid, interleaved point by point: the
 * corners of a cell give all of them in one 8- or 16-byte load each (a
 * fraction of the cache lines that separate arrays would touch),
 * interpolated together. GCC/Clang vector extension; unused lanes hold 0.
 * The packs are the one copy of the sampled values (the fields' data are
 * freed once packed): the waves' four quantities in 4 lanes (16 bytes per
 * value held), a pair (wind, current) alone on its grid in 2 (8 bytes); a
 * second pair on a grid widens the first pack to 4 lanes. */
typedef float v4f __attribute__((vector_size(16)));
typedef int v4i __attribute__((vector_size(16)));
typedef float v2f __attribute__((vector_size(8)));
typedef int v2i __attribute__((vector_size(8)));

typedef struct pack {
    int g;     /* grid */
    int width; /* lanes: 2 or 4 */
    int nlanes;
    signed char q[4]; /* quantity in each lane */
    float *data;      /* value v (the grid's storage index) at data[v*width + lane] */
} pack;

struct zm_forecast {
    entry e[ZM_ROLE_COUNT];
    int t1_from_hs; /* T1 derived from Hs (zm_forecast_derive_t1_from_hs) */
    grid grid[ZM_ROLE_COUNT];
    int ngrid;
    pack pack[NQ];
    int npack;
    signed char q_pack[NQ], q_lane[NQ]; /* where each quantity is (-1: absent) */
};

const char *zm_sample_status_name(zm_sample_status s)
{
    switch (s) {
    case ZM_SAMPLE_OK: return "ok";
    case ZM_SAMPLE_NO_DATA: return "no data";
    case ZM_SAMPLE_OUTSIDE: return "outside";
    case ZM_SAMPLE_ABSENT: return "absent";
    default: return "unknown";
    }
}

int zm_forecast_create(zm_forecast **out, zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "forecast: no place for the result");
    *out = calloc(1, sizeof **out);
    if (!*out)
        return zm_error_set(err, ZM_ENOMEM, "forecast: out of memory");
    for (int q = 0; q < NQ; q++)
        (*out)->q_pack[q] = (*out)->q_lane[q] = -1;
    return ZM_OK;
}

void zm_forecast_destroy(zm_forecast *fc)
{
    if (!fc)
        return;
    for (int r = 0; r < ZM_ROLE_COUNT; r++) {
        fc->e[r].f.rows = NULL; /* the grid's */
        zm_field_free(&fc->e[r].f);
        free(fc->e[r].tiles.amax);
    }
    for (int p = 0; p < fc->npack; p++)
        free(fc->pack[p].data);
    for (int g = 0; g < fc->ngrid; g++) {
        free(fc->grid[g].inv_step);
        free(fc->grid[g].rows);
    }
    free(fc);
}

const zm_field *zm_forecast_field(const zm_forecast *fc, zm_field_role role)
{
    if (!fc || (int)role < 0 || role >= ZM_ROLE_COUNT || !fc->e[role].present)
        return NULL;
    return &fc->e[role].f;
}

/* Checks the layout promised in forecast.h; the message names the field. */
static int check_field(const zm_field *f, size_t *npoints, zm_error *err)
{
    const char *who = f->variable[0] ? f->variable : zm_field_role_name(f->role);
    if (f->nt < 1 || f->nlat < 1 || f->nlon < 1)
        return zm_error_set(err, ZM_EINVAL, "%s: field '%s' has an empty grid (%d x %d x %d)",
                            f->file, who, f->nt, f->nlat, f->nlon);
    if (!f->time_s || (!f->data && !(f->rows && f->nvalues == 0)))
        return zm_error_set(err, ZM_EINVAL, "%s: field '%s' has no %s array", f->file, who,
                            f->time_s ? "data" : "time");
    if ((size_t)f->nlat * (size_t)f->nlon > (size_t)PTRDIFF_MAX / 16 / (size_t)f->nt)
        return zm_error_set(err, ZM_ERANGE, "%s: field '%s' is too large", f->file, who);
    *npoints = (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon;
    if (f->rows) {
        /* the ragged layout of forecast.h: rows in order, within the grid */
        size_t off = 0, nrows = (size_t)f->nt * (size_t)f->nlat;
        for (size_t q = 0; q < nrows; q++) {
            const zm_field_row *r = &f->rows[q];
            if (r->off != off || r->n < 0 || r->n > f->nlon || r->i0 < 0 || r->i0 >= f->nlon ||
                (r->n == f->nlon && r->i0 != 0) || (!f->periodic && r->i0 + r->n > f->nlon))
                return zm_error_set(err, ZM_EINVAL,
                                    "%s: field '%s': row %zu (columns %d + %d at %zu) breaks the "
                                    "layout",
                                    f->file, who, q, r->i0, r->n, r->off);
            off += (size_t)r->n;
        }
        if (off != f->nvalues)
            return zm_error_set(err, ZM_EINVAL, "%s: field '%s': rows hold %zu values, not %zu",
                                f->file, who, off, f->nvalues);
        *npoints = off;
    }
    for (int k = 0; k < f->nt; k++) {
        if (!isfinite(f->time_s[k]))
            return zm_error_set(err, ZM_EINVAL, "%s: field '%s': time %d is not finite", f->file,
                                who, k);
        if (k > 0 && !(f->time_s[k] > f->time_s[k - 1]))
            return zm_error_set(err, ZM_EINVAL,
                                "%s: field '%s': time axis is not strictly increasing at step %d",
                                f->file, who, k);
    }
    if (!(f->dlat_deg > 0) || !isfinite(f->dlat_deg) || !(f->dlon_deg > 0) ||
        !isfinite(f->dlon_deg))
        return zm_error_set(err, ZM_EINVAL,
                            "%s: field '%s': grid steps dlat %g, dlon %g deg must be positive",
                            f->file, who, f->dlat_deg, f->dlon_deg);
    double lat_last = f->lat0_deg + (f->nlat - 1) * f->dlat_deg;
    double tol = EDGE_TOL * f->dlat_deg;
    if (!isfinite(f->lat0_deg) || f->lat0_deg < -90 - tol || lat_last > 90 + tol)
        return zm_error_set(err, ZM_ERANGE, "%s: field '%s': latitudes %g..%g deg leave -90..90",
                            f->file, who, f->lat0_deg, lat_last);
    double span = f->nlon * f->dlon_deg;
    if (!isfinite(f->lon0_deg) || span > 360 + EDGE_TOL * f->dlon_deg)
        return zm_error_set(err, ZM_ERANGE,
                            "%s: field '%s': %d longitudes of %g deg span more than 360 deg "
                            "(a repeated seam column?)",
                            f->file, who, f->nlon, f->dlon_deg);
    if (f->periodic && fabs(span - 360) > EDGE_TOL * f->dlon_deg)
        return zm_error_set(err, ZM_EINVAL,
                            "%s: field '%s' is marked periodic but %d x %g deg is not 360 deg",
                            f->file, who, f->nlon, f->dlon_deg);
    return ZM_OK;
}

static int same_axes(const grid *g, const zm_field *f)
{
    if (g->nt != f->nt || g->nlat != f->nlat || g->nlon != f->nlon)
        return 0;
    if (!g->rows != !f->rows ||
        (f->rows && (g->nvalues != f->nvalues ||
                     memcmp(g->rows, f->rows, (size_t)f->nt * (size_t)f->nlat * sizeof *f->rows))))
        return 0;
    if (g->lat0_deg != f->lat0_deg || g->inv_dlat != 1.0 / f->dlat_deg ||
        g->lon0_deg != f->lon0_deg || g->inv_dlon != 1.0 / f->dlon_deg)
        return 0;
    for (int k = 0; k < f->nt; k++)
        if (g->time_s[k] != f->time_s[k])
            return 0;
    return 1;
}

/* Index of a grid with f's axes and rows, made if new; -1 if out of
 * memory. The grid owns the rows: f->rows is the grid's afterwards. */
static int grid_for(zm_forecast *fc, zm_field *f)
{
    for (int g = 0; g < fc->ngrid; g++)
        if (same_axes(&fc->grid[g], f)) {
            if (f->rows != fc->grid[g].rows) {
                free(f->rows);
                f->rows = fc->grid[g].rows;
            }
            return g;
        }
    grid *g = &fc->grid[fc->ngrid];
    memset(g, 0, sizeof *g);
    g->nt = f->nt;
    g->nlat = f->nlat;
    g->nlon = f->nlon;
    g->periodic = f->periodic;
    g->time_s = f->time_s;
    g->t_first_s = f->time_s[0];
    g->t_last_s = f->time_s[f->nt - 1];
    g->lat0_deg = f->lat0_deg;
    g->inv_dlat = 1.0 / f->dlat_deg;
    g->lon0_deg = f->lon0_deg;
    g->inv_dlon = 1.0 / f->dlon_deg;
    g->lon_period = g->periodic ? (double)f->nlon : 360.0 / f->dlon_deg;
    g->inv_lon_period = 1.0 / g->lon_period;
    g->plane = (ptrdiff_t)f->nlat * f->nlon;
    g->y_last = f->nlat - 1;
    g->x_last = g->periodic ? f->nlon : f->nlon - 1;
    g->kmax = f->nt > 1 ? f->nt - 2 : 0;
    g->jmax = f->nlat > 1 ? f->nlat - 2 : 0;
    g->imax = g->periodic ? f->nlon - 1 : f->nlon > 1 ? f->nlon - 2 : 0;
    g->dj = f->nlat > 1 ? f->nlon : 0;
    g->dt = f->nt > 1 ? g->plane : 0;
    /* from the last column: to the first across the seam, or nowhere */
    g->di_last = g->periodic ? -(ptrdiff_t)(f->nlon - 1) : 0;
    g->uniform = 1;
    if (f->nt > 1) {
        double dt = (g->t_last_s - g->t_first_s) / (f->nt - 1);
        g->inv_dt = 1.0 / dt;
        for (int k = 1; k < f->nt; k++)
            if (fabs(f->time_s[k] - f->time_s[k - 1] - dt) > 1e-9 * dt)
                g->uniform = 0;
        if (!g->uniform) {
            g->inv_step = malloc((size_t)(f->nt - 1) * sizeof *g->inv_step);
            if (!g->inv_step)
                return -1;
            for (int k = 0; k + 1 < f->nt; k++)
                g->inv_step[k] = 1.0 / (f->time_s[k + 1] - f->time_s[k]);
        }
    }
    g->rows = f->rows;
    g->nvalues = f->rows ? f->nvalues : (size_t)f->nt * (size_t)g->plane;
    return fc->ngrid++;
}

/* A new pack of width lanes on grid g for n values, zeroed; -1 if out of
 * memory. */
static int new_pack(zm_forecast *fc, int g, int width, size_t n)
{
    pack *pk = &fc->pack[fc->npack];
    size_t count = (n ? n : 1) * (size_t)width, bytes = count * sizeof(float);
    bytes = (bytes + sizeof(v4f) - 1) / sizeof(v4f) * sizeof(v4f);
    pk->data = aligned_alloc(sizeof(v4f), bytes);
    if (!pk->data)
        return -1;
    zm_field_advise_huge(pk->data, bytes);
    float *pd = pk->data;
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < count; k++)
        pd[k] = 0;
    pk->g = g;
    pk->width = width;
    pk->nlanes = 0;
    return fc->npack++;
}

/* Pack p, full at 2 lanes, made 4 wide (its lanes 0-1 kept): grown by
 * realloc and spread in place from the end (value k from 2k to 4k: never
 * over a value not yet moved), so that the old and the new block are not
 * both held; -1 if out of memory (p unchanged). */
static int widen_pack(zm_forecast *fc, int p, size_t n)
{
    pack *pk = &fc->pack[p];
    size_t bytes = (n * 4 * sizeof(float) + sizeof(v4f) - 1) / sizeof(v4f) * sizeof(v4f);
    float *d = realloc(pk->data, bytes);
    if (!d)
        return -1;
    pk->data = d;
    if ((uintptr_t)d % sizeof(v4f) != 0) { /* (not on x86-64: malloc aligns to 16 bytes) */
        float *a = aligned_alloc(sizeof(v4f), bytes);
        if (!a)
            return -1;
        memcpy(a, d, n * 2 * sizeof(float));
        free(d);
        pk->data = d = a;
    }
    zm_field_advise_huge(d, bytes); /* before the writes (pack_in_place) */
    for (size_t k = n; k-- > 0;) {
        float u = d[2 * k], v = d[2 * k + 1];
        d[4 * k] = u;
        d[4 * k + 1] = v;
        d[4 * k + 2] = d[4 * k + 3] = 0;
    }
    pk->width = 4;
    return p;
}

/* A lane for quantity q in a pack on grid g: a free lane of a pack there;
 * else the grid's full 2-lane pack widened to 4; else a new pack, 4 lanes
 * for the waves' quantities, 2 for a pair. -1 if out of memory. */
static int lane_for(zm_forecast *fc, int q, int g, size_t n)
{
    int p = 0;
    while (p < fc->npack && !(fc->pack[p].g == g && fc->pack[p].nlanes < fc->pack[p].width))
        p++;
    if (p == fc->npack) {
        int w = 0;
        while (w < fc->npack && !(fc->pack[w].g == g && fc->pack[w].width == 2))
            w++;
        if (w < fc->npack)
            p = widen_pack(fc, w, n);
        else
            p = new_pack(fc, g, q <= Q_SIN ? 4 : 2, n);
        if (p < 0)
            return -1;
    }
    pack *pk = &fc->pack[p];
    int lane = pk->nlanes++;
    pk->q[lane] = (signed char)q;
    fc->q_pack[q] = (signed char)p;
    fc->q_lane[q] = (signed char)lane;
    return lane;
}

/* Where quantity q (not the direction's pair) starts a new pack on grid
 * g (no pack there with a free lane or 2 lanes to widen): the pack made
 * out of f's own array, grown by realloc (glibc moves a large block by
 * remapping its pages, without a copy) and spread in place from the end
 * (value k to k * width: never over a value not yet moved), so that the
 * field's floats and its pack are not both held (a lower peak while a
 * forecast is opened). 1 if done (f->data is the pack's now, NULL in f);
 * 0 where not applicable or realloc fails (f unchanged). */
static int pack_in_place(zm_forecast *fc, zm_field *f, int q, int g, size_t n)
{
    for (int p = 0; p < fc->npack; p++)
        if (fc->pack[p].g == g &&
            (fc->pack[p].nlanes < fc->pack[p].width || fc->pack[p].width == 2))
            return 0;
    if (q == Q_COS || n == 0 || !f->data)
        return 0;
    const size_t width = q <= Q_SIN ? 4 : 2;
    size_t bytes = (n * width * sizeof(float) + sizeof(v4f) - 1) / sizeof(v4f) * sizeof(v4f);
    float *d = realloc(f->data, bytes);
    if (!d)
        return 0;
    f->data = d;
    if ((uintptr_t)d % sizeof(v4f) != 0)
        return 0; /* (malloc aligns to 16 bytes on x86-64: not reached there) */
    /* before the spreading writes: the block's grown part, not touched yet,
     * then faults in on huge pages */
    zm_field_advise_huge(d, bytes);
    for (size_t k = n; k-- > 0;) {
        float v = d[k], *o = d + k * width;
        o[0] = v;
        for (size_t l = 1; l < width; l++)
            o[l] = 0;
    }
    pack *pk = &fc->pack[fc->npack];
    pk->g = g;
    pk->width = (int)width;
    pk->nlanes = 1;
    pk->q[0] = (signed char)q;
    pk->data = d;
    fc->q_pack[q] = (signed char)fc->npack++;
    fc->q_lane[q] = 0;
    f->data = NULL;
    return 1;
}

static const signed char q_of_role[ZM_ROLE_COUNT] = {
    [ZM_ROLE_HS] = Q_HS,       [ZM_ROLE_T1] = Q_T1,     [ZM_ROLE_TM10] = -1,
    [ZM_ROLE_TM02] = -1,       [ZM_ROLE_TP] = -1,       [ZM_ROLE_WAVE_FROM] = Q_COS,
    [ZM_ROLE_WIND_U] = Q_WU,   [ZM_ROLE_WIND_V] = Q_WV, [ZM_ROLE_CURRENT_U] = Q_CU,
    [ZM_ROLE_CURRENT_V] = Q_CV};

/* Copies a sampled role into its pack lane(s); 1 if packed (the field's
 * data may then go), 0 if the role is not sampled from a pack, -1 if out
 * of memory. Directions are averaged as unit vectors (the circular mean:
 * Mardia and Jupp 2000, Directional Statistics, section 2.2.1), stored as
 * cos and sin so that sampling needs no trigonometry per corner. */
static int pack_field(zm_forecast *fc, zm_field *f, int g, size_t n)
{
    int q = q_of_role[f->role];
    if (q < 0)
        return 0;
    if (pack_in_place(fc, f, q, g, n))
        return 1;
    int lane = lane_for(fc, q, g, n);
    if (lane < 0)
        return -1;
    const float *src = f->data;
    if (q != Q_COS) {
        const pack *pk = &fc->pack[fc->q_pack[q]];
        float *d = pk->data + lane;
        const size_t w = (size_t)pk->width;
#pragma omp parallel for schedule(static)
        for (size_t k = 0; k < n; k++)
            d[k * w] = src[k];
        return 1;
    }
    int lane_s = lane_for(fc, Q_SIN, g, n);
    if (lane_s < 0) {
        fc->q_pack[Q_COS] = fc->q_lane[Q_COS] = -1; /* the lane stays, unused */
        return -1;
    }
    /* (lane_for may have moved the cosine's pack: look both up now) */
    const pack *pc = &fc->pack[fc->q_pack[Q_COS]], *ps = &fc->pack[fc->q_pack[Q_SIN]];
    float *d = pc->data + fc->q_lane[Q_COS], *ds = ps->data + lane_s;
    const size_t wc = (size_t)pc->width, ws = (size_t)ps->width;
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < n; k++) { /* one loop: the compiler calls sincos */
        double a = (double)src[k];
        d[k * wc] = (float)cos(a);
        ds[k * ws] = (float)sin(a);
    }
    return 1;
}

/* The storage index of (k, j, i) on grid g, or -1 where it holds nothing. */
static ptrdiff_t value_index(const grid *g, int k, int j, int i)
{
    if (k < 0 || k >= g->nt || j < 0 || j >= g->nlat || i < 0 || i >= g->nlon)
        return -1;
    size_t row = (size_t)k * (size_t)g->nlat + (size_t)j;
    if (!g->rows)
        return (ptrdiff_t)(row * (size_t)g->nlon + (size_t)i);
    const zm_field_row *r = &g->rows[row];
    int m = i - r->i0;
    if (m < 0 && g->periodic)
        m += g->nlon;
    return m >= 0 && m < r->n ? (ptrdiff_t)(r->off + (size_t)m) : -1;
}

/* zm_field_check_values' counting over a field's values, into c (as
 * forecast.h describes). */
static void check_data(const zm_field *f, const float *data, size_t n, zm_field_check *out);

int zm_forecast_add_field(zm_forecast *fc, zm_field *f, zm_error *err)
{
    if (!f)
        return zm_error_set(err, ZM_EINVAL, "forecast: no field given");
    zm_field in = *f;
    /* Ownership passes on every return, so callers never free twice. */
    f->time_s = NULL;
    f->data = NULL;
    f->rows = NULL;
    int rc = ZM_OK;
    size_t n = 0;
    in.file[sizeof in.file - 1] = in.variable[sizeof in.variable - 1] = '\0';
    in.units[sizeof in.units - 1] = in.conversion[sizeof in.conversion - 1] = '\0';
    if (!fc)
        rc =
            zm_error_set(err, ZM_EINVAL, "forecast: no forecast to add field '%s' to", in.variable);
    else if ((int)in.role < 0 || in.role >= ZM_ROLE_COUNT)
        rc = zm_error_set(err, ZM_EINVAL, "%s: field '%s' has no valid role (%d)", in.file,
                          in.variable, (int)in.role);
    else if (fc->e[in.role].present)
        rc = zm_error_set(err, ZM_EINVAL,
                          "%s: field '%s': the forecast already has %s from %s (variable '%s')",
                          in.file, in.variable, zm_field_role_name(in.role), fc->e[in.role].f.file,
                          fc->e[in.role].f.variable);
    else {
        if (fabs(in.nlon * in.dlon_deg - 360) <= EDGE_TOL * in.dlon_deg)
            in.periodic = 1;
        rc = check_field(&in, &n, err);
    }
    if (rc) {
        zm_field_free(&in);
        return rc;
    }
    in.nvalues = n;
    entry *e = &fc->e[in.role];
    size_t nan = 0;
    int inf = 0;
    float amax = 0;
    const float *d = in.data;
#pragma omp parallel for schedule(static) reduction(+ : nan) reduction(| : inf) \
    reduction(max : amax)
    for (size_t k = 0; k < n; k++) {
        nan += isnan(d[k]) != 0;
        inf |= isinf(d[k]) != 0;
        float a = fabsf(d[k]);
        if (a > amax) /* NaN compares false: skipped */
            amax = a;
    }
    if (inf) {
        zm_field_free(&in);
        return zm_error_set(err, ZM_ERANGE, "%s: field '%s' holds an infinite value", in.file,
                            in.variable);
    }
    in.missing_share = n ? (double)nan / (double)n : 1.0;
    check_data(&in, in.data, n, &in.check);
    zm_current_tiles tiles = {NULL, 0, 0};
    if ((in.role == ZM_ROLE_CURRENT_U || in.role == ZM_ROLE_CURRENT_V) &&
        zm_current_tiles_build(&in, &tiles) != ZM_OK) {
        zm_field_free(&in);
        return zm_error_set(err, ZM_ENOMEM, "forecast: out of memory for '%s'", in.variable);
    }
    int g = grid_for(fc, &in);
    int packed = g < 0 ? -1 : pack_field(fc, &in, g, n);
    if (packed < 0) {
        if (g >= 0 && in.rows == fc->grid[g].rows)
            in.rows = NULL; /* the grid's */
        zm_field_free(&in);
        free(tiles.amax);
        return zm_error_set(err, ZM_ENOMEM, "forecast: out of memory for '%s'", in.variable);
    }
    if (packed) { /* one copy: the pack's */
        free(in.data);
        in.data = NULL;
    }
    e->f = in;
    e->g = g;
    e->abs_max = amax;
    e->tiles = tiles;
    e->present = 1;
    return ZM_OK;
}

/* T1 from the other periods through the ITTC two-parameter spectrum
 * S = A w^-5 exp(-B w^-4), in T1: A = 173 Hs^2 T1^-4, B = 691 T1^-4 (ITTC
 * 1978, Report of the Seakeeping Committee, Proc. 15th ITTC; the
 * Bretschneider / modified Pierson-Moskowitz form), whose moments are
 * m_n = (A/4) B^((n-4)/4) Gamma(1 - n/4):
 *   Tm-1,0 / T1 = Gamma(5/4) Gamma(3/4) = pi/(2 sqrt 2) = 1.1107 (exact for
 *     this shape; GSL integration of the spectrum gives 1.11072,
 *     tests/test_forecast.c);
 *   Tz = Tm02 = 0.921 T1 and Tp = 1.296 T1 as the ITTC states them (also
 *     Journee and Massie 2001, Offshore Hydromechanics, ch. 5: T1 = 1.086
 *     T2 = 0.772 Tp; exact for the shape: 0.92044, 1.29572).
 * docs/methods-weather.md ("Mean period T1") derives these.
 * Priority T1 > Tm-1,0 > Tm02 > Tp, by how little the ratio depends on a
 * spectral shape the file does not give. Between the ITTC shape and JONSWAP
 * (gamma 3.3) the ratios move by 2.5 % (Tm-1,0), 1.2 % (Tm02) and 8 % (Tp);
 * cutting the tail at 3 w_p moves them by 2.2 % and 3.5 %: Tm02 weights the
 * high-frequency tail (w^2) where model spectra differ most (diagnostic
 * tail, cut-off), Tm-1,0 weights the energetic part. Tp is a single spectral
 * point, sensitive to peakedness and jumping between wind sea and swell. */
static const struct {
    zm_field_role role;
    double t1_per_t; /* T1 = t1_per_t * T */
    const char *text;
} t1_from[] = {
    {ZM_ROLE_TM10, 2.0 * M_SQRT2 / M_PI, "Tm-1,0 -> T1 (ITTC 1978 spectrum: T1 = Tm-1,0/1.1107)"},
    {ZM_ROLE_TM02, 1.0 / 0.921, "Tm02 -> T1 (ITTC 1978 spectrum: T1 = Tz/0.921 = 1.086 Tz)"},
    {ZM_ROLE_TP, 1.0 / 1.296, "Tp -> T1 (ITTC 1978 spectrum: T1 = Tp/1.296)"},
};

/* A T1 field on the grid and times of s (description copied, role T1),
 * its values not yet written; oom names what failed in the message. */
static int derived_t1_field(const zm_field *s, const char *oom, zm_field *t, zm_error *err)
{
    *t = *s;
    t->role = ZM_ROLE_T1;
    size_t n = s->nvalues, nrows = (size_t)s->nt * (size_t)s->nlat;
    t->time_s = malloc((size_t)s->nt * sizeof *t->time_s);
    t->data = zm_field_data_alloc((n ? n : 1) * sizeof *t->data);
    t->rows = s->rows ? malloc(nrows * sizeof *t->rows) : NULL;
    if (!t->time_s || !t->data || (s->rows && !t->rows)) {
        zm_field_free(t);
        return zm_error_set(err, ZM_ENOMEM, "forecast: out of memory %s", oom);
    }
    memcpy(t->time_s, s->time_s, (size_t)s->nt * sizeof *t->time_s);
    if (s->rows)
        memcpy(t->rows, s->rows, nrows * sizeof *t->rows);
    return ZM_OK;
}

int zm_forecast_derive_t1(zm_forecast *fc, zm_warnings *warn, zm_error *err)
{
    if (!fc)
        return zm_error_set(err, ZM_EINVAL, "forecast: no forecast to derive T1 in");
    if (fc->e[ZM_ROLE_T1].present)
        return ZM_OK;
    for (size_t k = 0; k < sizeof t1_from / sizeof t1_from[0]; k++) {
        if (!fc->e[t1_from[k].role].present)
            continue;
        const zm_field *s = &fc->e[t1_from[k].role].f;
        if (!s->data)
            continue; /* its values dropped (drop_other_periods) */
        zm_field t;
        int rc = derived_t1_field(s, "deriving T1", &t, err);
        if (rc != ZM_OK)
            return rc;
        size_t n = s->nvalues;
        double c = t1_from[k].t1_per_t;
        for (size_t i = 0; i < n; i++)
            t.data[i] = (float)(c * (double)s->data[i]);
        if (s->conversion[0])
            snprintf(t.conversion, sizeof t.conversion, "%.70s; %s", s->conversion,
                     t1_from[k].text);
        else
            snprintf(t.conversion, sizeof t.conversion, "%s", t1_from[k].text);
        zm_warn(warn, "%s: no mean period T1 in the files; %s from '%s'", s->file, t1_from[k].text,
                s->variable);
        return zm_forecast_add_field(fc, &t, err);
    }
    return ZM_OK;
}

/* T1 from Hs where the files have no period: T = 3.86 sqrt(H), H the
 * significant wave height [m] and T the mean wave period [s] of the
 * frequency spectrum for fully developed wind waves (IMO MEPC.1/Circ.796,
 * Interim guidelines for the calculation of the coefficient f_w, 2012,
 * Part 1, paragraph 2.3.3; its Table 2.1, Beaufort 6: H 3.0 m, T 6.7 s).
 * Its spectrum (2.3.4), 172.8 H^2 T^-4 w^-5 exp(-691 T^-4 w^-4), is the
 * ITTC (1978) two-parameter spectrum written in the mean period T1, so T is
 * T1. 3.86 sqrt(3.0) = 6.69 s. */
#define T1_PER_SQRT_HS 3.86 /* s m^-1/2 */

int zm_forecast_derive_t1_from_hs(zm_forecast *fc, zm_warnings *warn, zm_error *err)
{
    if (!fc)
        return zm_error_set(err, ZM_EINVAL, "forecast: no forecast to derive T1 in");
    if (fc->e[ZM_ROLE_T1].present || !fc->e[ZM_ROLE_HS].present)
        return ZM_OK;
    const zm_field *s = &fc->e[ZM_ROLE_HS].f;
    zm_field t;
    int rc = derived_t1_field(s, "deriving T1 from Hs", &t, err);
    if (rc != ZM_OK)
        return rc;
    size_t n = s->nvalues;
    /* Hs from its pack lane. NaN (no data) stays NaN; a negative Hs gives
     * NaN here and is refused as Hs by zm_forecast_check_values */
    const pack *pk = &fc->pack[fc->q_pack[Q_HS]];
    const float *h = pk->data + fc->q_lane[Q_HS];
    const size_t w = (size_t)pk->width;
    for (size_t i = 0; i < n; i++)
        t.data[i] = (float)(T1_PER_SQRT_HS * sqrt((double)h[i * w]));
    snprintf(t.conversion, sizeof t.conversion, "%.90s%sHs -> T1 (%s)", s->conversion,
             s->conversion[0] ? "; " : "", ZM_T1_FROM_HS_RELATION);
    rc = zm_forecast_add_field(fc, &t, err);
    if (rc)
        return rc;
    fc->t1_from_hs = 1;
    zm_warn(warn,
            "%s: no wave period in the files; T1 derived from Hs '%s' by %s, as asked (true of "
            "fully developed wind waves, not of swell)",
            s->file, s->variable, ZM_T1_FROM_HS_RELATION);
    return ZM_OK;
}

int zm_forecast_t1_from_hs(const zm_forecast *fc)
{
    return fc && fc->t1_from_hs;
}

int zm_forecast_time_range(const zm_forecast *fc, double *t_start_s, double *t_end_s)
{
    if (!fc || !t_start_s || !t_end_s)
        return ZM_EINVAL;
    static const zm_field_role need[] = {ZM_ROLE_HS, ZM_ROLE_T1, ZM_ROLE_WAVE_FROM};
    static const zm_field_role opt[] = {ZM_ROLE_WIND_U, ZM_ROLE_WIND_V, ZM_ROLE_CURRENT_U,
                                        ZM_ROLE_CURRENT_V};
    double a = -INFINITY, b = INFINITY;
    for (size_t k = 0; k < 3; k++) {
        if (!fc->e[need[k]].present)
            return ZM_EINVAL;
        const grid *g = &fc->grid[fc->e[need[k]].g];
        a = fmax(a, g->t_first_s);
        b = fmin(b, g->t_last_s);
    }
    for (size_t k = 0; k < 4; k++)
        if (fc->e[opt[k]].present) {
            const grid *g = &fc->grid[fc->e[opt[k]].g];
            a = fmax(a, g->t_first_s);
            b = fmin(b, g->t_last_s);
        }
    if (a > b)
        return ZM_ERANGE;
    *t_start_s = a;
    *t_end_s = b;
    return ZM_OK;
}

/* ---- sampling ---------------------------------------------------------- */

/* Eight corners (two times x four cell corners: (k, j, i), (k, j, i+1),
 * (k, j+1, i), (k, j+1, i+1), then the same at k+1) as storage indices,
 * and their weights. */
typedef struct loc {
    int status;
    ptrdiff_t o[8];
    float wf[8];
} loc;

/* Storage indices of columns i and i1 of row (k, j) on a ragged grid into
 * o[0], o[1]; 0 if either is not held. */
static inline int ragged_pair(const grid *g, int k, int j, int i, int i1, ptrdiff_t *o)
{
    const zm_field_row *r = &g->rows[(size_t)k * (size_t)g->nlat + (size_t)j];
    int m0 = i - r->i0, m1 = i1 - r->i0;
    if (g->periodic) {
        m0 += m0 < 0 ? g->nlon : 0;
        m1 += m1 < 0 ? g->nlon : 0;
    }
    if ((unsigned)m0 >= (unsigned)r->n || (unsigned)m1 >= (unsigned)r->n)
        return 0;
    o[0] = (ptrdiff_t)r->off + m0;
    o[1] = (ptrdiff_t)r->off + m1;
    return 1;
}

static inline double floor_fast(double x)
{
    double k = (double)(int64_t)x;
    return k > x ? k - 1.0 : k;
}

/* Locates (t, lat, lon) on g. Bilinear weights (1-x)(1-y), x(1-y), (1-x)y,
 * xy per time level (Press et al., Numerical Recipes in C, 2nd ed., 3.6,
 * eq. 3.6.5), times (1-s) and s for the two times (linear in time). */
static void locate(const grid *g, double t, double lat, double lon, loc *L)
{
    L->status = ZM_SAMPLE_OUTSIDE;
    /* time: never beyond the axis (no stale values) */
    if (!(t >= g->t_first_s && t <= g->t_last_s))
        return;
    int k;
    double s;
    if (g->uniform) { /* also nt = 1: inv_dt = 0 */
        double ft = (t - g->t_first_s) * g->inv_dt;
        k = (int)ft;
        if (k > g->kmax)
            k = g->kmax;
        s = ft - k;
    } else {
        int lo = 0, hi = g->nt - 1; /* time_s[lo] <= t <= time_s[hi] */
        while (hi - lo > 1) {
            int mid = (lo + hi) >> 1;
            if (g->time_s[mid] <= t)
                lo = mid;
            else
                hi = mid;
        }
        k = lo;
        s = (t - g->time_s[k]) * g->inv_step[k];
    }
    if (s > 1)
        s = 1;
    /* latitude */
    double fy = (lat - g->lat0_deg) * g->inv_dlat;
    if (!(fy >= -EDGE_TOL && fy <= g->y_last + EDGE_TOL))
        return;
    fy = fy < 0 ? 0 : fy > g->y_last ? g->y_last : fy;
    int j = (int)fy;
    if (j > g->jmax)
        j = g->jmax;
    double y = fy - j;
    /* longitude: any input, brought into [lon0, lon0 + 360) in cells */
    double fx = (lon - g->lon0_deg) * g->inv_dlon;
    if (!(fx >= 0 && fx < g->lon_period)) {
        if (!(fabs(fx) < 1e15)) /* NaN, inf, or beyond any meaning of a turn count */
            return;
        fx -= g->lon_period * floor_fast((fx + EDGE_TOL) * g->inv_lon_period);
        if (fx < 0)
            fx = 0;
    }
    if (fx > g->x_last + EDGE_TOL) /* only a regional grid ends */
        return;
    if (fx > g->x_last)
        fx = g->x_last;
    int i = (int)fx;
    if (i > g->imax)
        i = g->imax;
    double x = fx - i;
    ptrdiff_t di = i == g->nlon - 1 ? g->di_last : 1;
    if (!g->rows) {
        /* from locals, not read back (a load spanning two fresh stores
         * stalls store forwarding) */
        ptrdiff_t b0 = ((ptrdiff_t)k * g->nlat + j) * g->nlon + i, b1 = b0 + g->dj;
        ptrdiff_t b2 = b0 + g->dt, b3 = b1 + g->dt;
        L->o[0] = b0;
        L->o[1] = b0 + di;
        L->o[2] = b1;
        L->o[3] = b1 + di;
        L->o[4] = b2;
        L->o[5] = b2 + di;
        L->o[6] = b3;
        L->o[7] = b3 + di;
    } else {
        int i1 = i + (int)di, j1 = j + (g->dj != 0), k1 = k + (g->dt != 0);
        /* exactly at a step, the other step (weight 0) need not be held:
         * its corners are the step's own */
        int ka = s >= 1 ? k1 : k, kb = s <= 0 ? k : k1;
        if (!ragged_pair(g, ka, j, i, i1, L->o) || !ragged_pair(g, ka, j1, i, i1, L->o + 2) ||
            !ragged_pair(g, kb, j, i, i1, L->o + 4) || !ragged_pair(g, kb, j1, i, i1, L->o + 6))
            return; /* outside the corridor the field was read in */
    }
    L->status = ZM_SAMPLE_OK;
    float xf = (float)x, yf = (float)y, sf = (float)s;
    float a = (1 - xf) * (1 - yf), b = xf * (1 - yf), c = (1 - xf) * yf, d = xf * yf;
    L->wf[0] = a * (1 - sf);
    L->wf[1] = b * (1 - sf);
    L->wf[2] = c * (1 - sf);
    L->wf[3] = d * (1 - sf);
    L->wf[4] = a * sf;
    L->wf[5] = b * sf;
    L->wf[6] = c * sf;
    L->wf[7] = d * sf;
}

/* Near coasts (NaN corners) the valid corners are reweighted; no valid
 * corner with weight gives NO_DATA. Off the hot path: it divides. */
static int interp_coast(const float *p, const loc *L, double *v)
{
    double sum = 0, wsum = 0;
    for (int k = 0; k < 8; k++) {
        double c = (double)p[L->o[k]];
        if (L->wf[k] > 0 && !isnan(c)) {
            sum += (double)L->wf[k] * c;
            wsum += (double)L->wf[k];
        }
    }
    if (!(wsum > 0)) {
        *v = 0;
        return ZM_SAMPLE_NO_DATA;
    }
    *v = sum / wsum;
    return ZM_SAMPLE_OK;
}

static inline int interp(const float *p, const loc *L, double *v)
{
    const ptrdiff_t *o = L->o;
    const float *w = L->wf;
    double r = (double)(w[0] * p[o[0]] + w[1] * p[o[1]] + w[2] * p[o[2]] + w[3] * p[o[3]] +
                        w[4] * p[o[4]] + w[5] * p[o[5]] + w[6] * p[o[6]] + w[7] * p[o[7]]);
    if (r == r) { /* no NaN corner: the common case */
        *v = r;
        return ZM_SAMPLE_OK;
    }
    return interp_coast(p, L, v);
}

/* Lane l of a pack of width w where its corners' sum came out NaN: the
 * valid corners reweighted (the coast path); NO_DATA with none. */
static float coast_lane(const float *p, int w, int l, const loc *L, int *st)
{
    double sum = 0, wsum = 0;
    for (int k = 0; k < 8; k++) {
        double c = (double)p[L->o[k] * w + l];
        if (L->wf[k] > 0 && !isnan(c)) {
            sum += (double)L->wf[k] * c;
            wsum += (double)L->wf[k];
        }
    }
    if (wsum > 0)
        return (float)(sum / wsum);
    *st = ZM_SAMPLE_NO_DATA;
    return 0;
}

/* Four lanes at once; a NaN in any lane sends that lane to the coast path. */
static inline v4f interp4(const float *data, const loc *L, int st[4])
{
    const v4f *p = (const v4f *)(const void *)data;
    const ptrdiff_t *o = L->o;
    const float *w = L->wf;
    /* summed as a tree: four independent chains instead of one of seven adds */
    v4f r = ((p[o[0]] * w[0] + p[o[1]] * w[1]) + (p[o[2]] * w[2] + p[o[3]] * w[3])) +
            ((p[o[4]] * w[4] + p[o[5]] * w[5]) + (p[o[6]] * w[6] + p[o[7]] * w[7]));
    v4i nan = r != r;
    st[0] = st[1] = st[2] = st[3] = ZM_SAMPLE_OK;
    if (nan[0] | nan[1] | nan[2] | nan[3])
        for (int l = 0; l < 4; l++)
            if (nan[l])
                r[l] = coast_lane(data, 4, l, L, &st[l]);
    return r;
}

/* Two lanes at once (a pair alone on its grid), as interp4. */
static inline v2f interp2(const float *data, const loc *L, int st[2])
{
    const v2f *p = (const v2f *)(const void *)data;
    const ptrdiff_t *o = L->o;
    const float *w = L->wf;
    v2f r = ((p[o[0]] * w[0] + p[o[1]] * w[1]) + (p[o[2]] * w[2] + p[o[3]] * w[3])) +
            ((p[o[4]] * w[4] + p[o[5]] * w[5]) + (p[o[6]] * w[6] + p[o[7]] * w[7]));
    v2i nan = r != r;
    st[0] = st[1] = ZM_SAMPLE_OK;
    if (nan[0] | nan[1])
        for (int l = 0; l < 2; l++)
            if (nan[l])
                r[l] = coast_lane(data, 2, l, L, &st[l]);
    return r;
}

static inline double angle_2pi(double a)
{
    return a < 0 ? a + 2 * M_PI : a;
}

/* atan2 without the library call (a quarter of the sampling time): the
 * ratio r = min/max in [0, 1] is reduced to |r'| <= tan(pi/12) by
 * atan r = pi/6 + atan((sqrt3 r - 1)/(r + sqrt3)) (the tangent subtraction
 * formula), written with one division, then the Taylor series of atan to
 * x^15, whose remainder is below 0.268^17/17 = 1.1e-11 rad. Checked against
 * libm's atan2 in tests/test_forecast.c. */
static inline double atan2_fast(double y, double x)
{
    const double sqrt3 = 1.7320508075688772, tan15 = 0.2679491924311227; /* 2 - sqrt3 */
    double ax = fabs(x), ay = fabs(y);
    double mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    if (!(mx > 0))
        return 0;
    double r, base = 0;
    if (mn > tan15 * mx) {
        r = (sqrt3 * mn - mx) / (mn + sqrt3 * mx);
        base = M_PI / 6;
    } else
        r = mn / mx;
    double z = r * r;
    double p = 1.0 / 15;
    p = 1.0 / 13 - z * p;
    p = 1.0 / 11 - z * p;
    p = 1.0 / 9 - z * p;
    p = 1.0 / 7 - z * p;
    p = 1.0 / 5 - z * p;
    p = 1.0 / 3 - z * p;
    p = 1.0 - z * p;
    double a = base + r * p;
    if (ay > ax)
        a = M_PI_2 - a;
    if (x < 0)
        a = M_PI - a;
    return y < 0 ? -a : a;
}

/* All sampled quantities at a point: each pack is located on its grid (once
 * per distinct grid) and interpolated; st[q] is ABSENT for what the
 * forecast lacks. */
static void sample_all(const zm_forecast *fc, double t, double lat, double lon, double v[NQ],
                       int st[NQ])
{
    loc L[ZM_ROLE_COUNT];
    unsigned done = 0;
    for (int q = 0; q < NQ; q++) {
        v[q] = 0;
        st[q] = ZM_SAMPLE_ABSENT;
    }
    for (int p = 0; p < fc->npack; p++) {
        const pack *pk = &fc->pack[p];
        loc *l = &L[pk->g];
        if (!(done & (1u << pk->g))) {
            locate(&fc->grid[pk->g], t, lat, lon, l);
            done |= 1u << pk->g;
        }
        if (l->status != ZM_SAMPLE_OK) {
            for (int k = 0; k < pk->nlanes; k++)
                st[pk->q[k]] = l->status;
            continue;
        }
        int s4[4];
        if (pk->width == 4) {
            v4f r = interp4(pk->data, l, s4);
            for (int k = 0; k < pk->nlanes; k++) {
                v[pk->q[k]] = (double)r[k];
                st[pk->q[k]] = s4[k];
            }
        } else {
            v2f r = interp2(pk->data, l, s4);
            for (int k = 0; k < pk->nlanes; k++) {
                v[pk->q[k]] = (double)r[k];
                st[pk->q[k]] = s4[k];
            }
        }
    }
}

static inline int max_status(int a, int b)
{
    return a > b ? a : b;
}

zm_sample_status zm_forecast_sample_role(const zm_forecast *fc, zm_field_role role, double time_s,
                                         double lat_deg, double lon_deg, double *value)
{
    double dummy;
    if (!value)
        value = &dummy;
    *value = 0;
    if (!fc || (int)role < 0 || role >= ZM_ROLE_COUNT || !fc->e[role].present)
        return ZM_SAMPLE_ABSENT;
    double v[NQ];
    int st[NQ];
    int q = -1;
    switch (role) {
    case ZM_ROLE_HS: q = Q_HS; break;
    case ZM_ROLE_T1: q = Q_T1; break;
    case ZM_ROLE_WIND_U: q = Q_WU; break;
    case ZM_ROLE_WIND_V: q = Q_WV; break;
    case ZM_ROLE_CURRENT_U: q = Q_CU; break;
    case ZM_ROLE_CURRENT_V: q = Q_CV; break;
    case ZM_ROLE_WAVE_FROM: q = Q_COS; break;
    default: break;
    }
    if (q < 0) { /* the other periods: not packed, sampled from their own data */
        loc l;
        locate(&fc->grid[fc->e[role].g], time_s, lat_deg, lon_deg, &l);
        if (!fc->e[role].f.data) /* values dropped (drop_other_periods) */
            return ZM_SAMPLE_OUTSIDE;
        if (l.status != ZM_SAMPLE_OK)
            return (zm_sample_status)l.status;
        return (zm_sample_status)interp(fc->e[role].f.data, &l, value);
    }
    sample_all(fc, time_s, lat_deg, lon_deg, v, st);
    if (q == Q_COS) {
        int s = max_status(st[Q_COS], st[Q_SIN]);
        if (s == ZM_SAMPLE_OK)
            *value = angle_2pi(atan2_fast(v[Q_SIN], v[Q_COS]));
        return (zm_sample_status)s;
    }
    if (st[q] == ZM_SAMPLE_OK)
        *value = v[q];
    return (zm_sample_status)st[q];
}

void zm_forecast_sample(const zm_forecast *fc, double time_s, double lat_deg, double lon_deg,
                        zm_sample *out)
{
    memset(&out->sea, 0, sizeof out->sea);
    if (!fc) {
        out->waves = out->wind = out->current = ZM_SAMPLE_ABSENT;
        return;
    }
    double v[NQ];
    int st[NQ];
    sample_all(fc, time_s, lat_deg, lon_deg, v, st);

    int s = max_status(max_status(st[Q_HS], st[Q_T1]), max_status(st[Q_COS], st[Q_SIN]));
    out->waves = (zm_sample_status)s;
    if (s == ZM_SAMPLE_OK) {
        out->sea.hs_m = v[Q_HS];
        out->sea.t1_s = v[Q_T1];
        out->sea.wave_from_rad = angle_2pi(atan2_fast(v[Q_SIN], v[Q_COS]));
    }
    s = max_status(st[Q_WU], st[Q_WV]);
    out->wind = (zm_sample_status)s;
    if (s == ZM_SAMPLE_OK) {
        double u = v[Q_WU], w = v[Q_WV];
        out->sea.wind_speed_mps = sqrt(u * u + w * w);
        /* meteorological "from" (CF standard name wind_from_direction: the
         * direction the wind comes from, clockwise from north): the bearing
         * opposite to the one the vector (u, v) points to */
        out->sea.wind_from_rad = angle_2pi(atan2_fast(-u, -w));
    }
    s = max_status(st[Q_CU], st[Q_CV]);
    out->current = (zm_sample_status)s;
    if (s == ZM_SAMPLE_OK) {
        out->sea.current_east_mps = v[Q_CU];
        out->sea.current_north_mps = v[Q_CV];
    }
}

/* ---- files ------------------------------------------------------------- */

int zm_forecast_sniff(const char *path, zm_error *err)
{
    if (!path) {
        zm_error_set(err, ZM_EINVAL, "forecast: no file name");
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        zm_error_set(err, ZM_EIO, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    unsigned char b[4096];
    size_t n = fread(b, 1, sizeof b, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        zm_error_set(err, ZM_EIO, "%s: cannot read", path);
        return -1;
    }
    if (n == 0) {
        zm_error_set(err, ZM_EPARSE, "%s: the file is empty", path);
        return -1;
    }
    /* netCDF classic/64-bit offset/CDF-5 at 0; HDF5 superblock at 0 or at a
     * power-of-two user-block offset (HDF5 file format spec, "superblock"). */
    if (n >= 4 && memcmp(b, "CDF", 3) == 0 && (b[3] == 1 || b[3] == 2 || b[3] == 5))
        return 0;
    static const unsigned char hdf[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    for (size_t off = 0; off + 8 <= n; off = off ? 2 * off : 512)
        if (memcmp(b + off, hdf, 8) == 0)
            return 0;
    /* GRIB may follow a bulletin header (WMO abbreviated heading). */
    for (size_t k = 0; k + 4 <= n; k++)
        if (b[k] == 'G' && memcmp(b + k, "GRIB", 4) == 0)
            return 1;
    zm_error_set(err, ZM_EPARSE,
                 "%s: neither NetCDF nor GRIB (no 'CDF', HDF5 or 'GRIB' "
                 "signature in the first %zu bytes)",
                 path, n);
    return -1;
}

/* Same grid: sizes, origin and steps (longitudes compared modulo 360). */
static int same_grid(const zm_field *a, const zm_field *b)
{
    if (a->nlat != b->nlat || a->nlon != b->nlon)
        return 0;
    double dl = fmod(fabs(a->lon0_deg - b->lon0_deg), 360.0);
    return fabs(a->lat0_deg - b->lat0_deg) < 1e-9 && fabs(a->dlat_deg - b->dlat_deg) < 1e-12 &&
           fabs(a->dlon_deg - b->dlon_deg) < 1e-12 && (dl < 1e-9 || fabs(dl - 360) < 1e-9);
}

/* 1 if b has a time step that a lacks (both time axes increase). */
static int adds_times(const zm_field *a, const zm_field *b)
{
    int i = 0;
    for (int j = 0; j < b->nt; j++) {
        while (i < a->nt && a->time_s[i] < b->time_s[j])
            i++;
        if (i >= a->nt || a->time_s[i] != b->time_s[j])
            return 1;
    }
    return 0;
}

/* Values of time step k of f: where they start and how many. */
static void step_span(const zm_field *f, int k, size_t *start, size_t *count)
{
    size_t nlat = (size_t)f->nlat;
    if (!f->rows) {
        *count = nlat * (size_t)f->nlon;
        *start = (size_t)k * *count;
        return;
    }
    const zm_field_row *r = &f->rows[(size_t)k * nlat];
    *start = r[0].off;
    *count = r[nlat - 1].off + (size_t)r[nlat - 1].n - r[0].off;
}

/* Joins b's time steps into a (same grid), in time order; steps present in
 * both are taken from the file named first, with a warning. b is freed.
 * Ragged fields keep each step's rows (the corridor's cone of that step). */
static int join_in_time(zm_field *a, zm_field *b, zm_warnings *warn, zm_error *err)
{
    const size_t nlat = (size_t)a->nlat;
    const int ragged = a->rows || b->rows;
    if (ragged && !(a->rows && b->rows)) {
        zm_field_free(b);
        return zm_error_set(err, ZM_EINVAL, "forecast: %s: dense and ragged parts to join",
                            a->variable);
    }
    int n = a->nt + b->nt, m = 0, ia = 0, ib = 0, dup = 0;
    size_t nv = (a->rows ? a->nvalues : (size_t)a->nt * nlat * (size_t)a->nlon) +
                (b->rows ? b->nvalues : (size_t)b->nt * nlat * (size_t)b->nlon);
    double *t = malloc((size_t)n * sizeof *t);
    float *d = zm_field_data_alloc((nv ? nv : 1) * sizeof *d);
    zm_field_row *rows = ragged ? malloc((size_t)n * nlat * sizeof *rows) : NULL;
    if (!t || !d || (ragged && !rows)) {
        free(t);
        free(d);
        free(rows);
        zm_field_free(b);
        return zm_error_set(err, ZM_ENOMEM, "forecast: out of memory joining %s in time",
                            a->variable);
    }
    size_t off = 0;
    while (ia < a->nt || ib < b->nt) {
        int take_a = ib >= b->nt || (ia < a->nt && a->time_s[ia] <= b->time_s[ib]);
        if (ia < a->nt && ib < b->nt && a->time_s[ia] == b->time_s[ib]) {
            dup++;
            ib++; /* the first file's step wins */
        }
        const zm_field *src = take_a ? a : b;
        int i = take_a ? ia++ : ib++;
        t[m] = src->time_s[i];
        size_t start, count;
        step_span(src, i, &start, &count);
        memcpy(d + off, src->data + start, count * sizeof *d);
        if (ragged)
            for (size_t j = 0; j < nlat; j++) {
                zm_field_row r = src->rows[(size_t)i * nlat + j];
                r.off = r.off - start + off;
                rows[(size_t)m * nlat + j] = r;
            }
        off += count;
        m++;
    }
    if (dup)
        zm_warn(warn, "%s: %d time steps are in both %s and %s: using the first", a->variable, dup,
                a->file, b->file);
    if (strstr(a->file, " and ") == NULL) {
        size_t len = strlen(a->file);
        snprintf(a->file + len, sizeof a->file - len, " and more files");
    }
    free(a->time_s);
    free(a->data);
    free(a->rows);
    a->time_s = t;
    a->data = d;
    a->rows = rows;
    a->nvalues = off;
    a->nt = m;
    zm_field_free(b);
    return ZM_OK;
}

/* With drop_other_periods: the values of the periods T1 will not be
 * derived from, freed before any field is packed (a lower peak): all of
 * them where a file gives T1, else all but the first of Tm-1,0, Tm02, Tp
 * (zm_forecast_derive_t1's order). Their fields stay, without values. */
static void drop_unneeded_periods(zm_field *all, int nall)
{
    int keep = -1;
    for (int k = 0; k < nall; k++)
        if (all[k].role == ZM_ROLE_T1 && all[k].data)
            keep = ZM_ROLE_T1;
    for (size_t q = 0; keep < 0 && q < sizeof t1_from / sizeof t1_from[0]; q++)
        for (int k = 0; k < nall; k++)
            if (all[k].role == t1_from[q].role && all[k].data)
                keep = t1_from[q].role;
    for (int k = 0; k < nall; k++)
        if ((all[k].role == ZM_ROLE_TM10 || all[k].role == ZM_ROLE_TM02 ||
             all[k].role == ZM_ROLE_TP) &&
            (int)all[k].role != keep) {
            free(all[k].data);
            all[k].data = NULL;
        }
}

/* Appends a file's fields (consumed) to *all / *fidx (file index p); on
 * failure frees them: ZM_OK or ZM_ENOMEM. */
static int append_fields(zm_field *fields, int nf, int p, zm_field **all, int **fidx, int *nall,
                         zm_error *err)
{
    int rc = ZM_OK;
    /* realloc(p, 0) would free p: not for a file of no fields */
    zm_field *grown = nf > 0 ? realloc(*all, (size_t)(*nall + nf) * sizeof **all) : NULL;
    if (grown)
        *all = grown;
    int *gi = fidx && nf > 0 ? realloc(*fidx, (size_t)(*nall + nf) * sizeof **fidx) : NULL;
    if (gi)
        *fidx = gi;
    if (nf > 0 && (!grown || (fidx && !gi)))
        rc = zm_error_set(err, ZM_ENOMEM, "forecast: out of memory");
    for (int k = 0; k < nf && fields; k++) {
        if (rc == ZM_OK) {
            if (fidx)
                (*fidx)[*nall] = p;
            (*all)[(*nall)++] = fields[k];
        } else
            zm_field_free(&fields[k]);
    }
    free(fields);
    return rc;
}

/* One file's reading on a pool of reader children (read_parallel). */
typedef struct file_read {
    int kind; /* zm_forecast_sniff's answer */
    int started, rc, nf;
    zm_field *fields;
    zm_warnings warn;
    zm_error err;
} file_read;

typedef struct read_pool {
    const char *const *paths;
    int npaths;
    const zm_forecast_options *opt;
    file_read *r;
    pthread_mutex_t lock;
    int next; /* the next file to start */
    int stop; /* the first file that failed so far (npaths: none) */
} read_pool;

/* A reader thread: takes the next file in order and reads it in a guarded
 * child, until every file is taken or one before the next has failed. */
static void *pool_worker(void *arg)
{
    read_pool *q = arg;
    for (;;) {
        pthread_mutex_lock(&q->lock);
        int p = q->next;
        if (p >= q->npaths || p > q->stop) {
            pthread_mutex_unlock(&q->lock);
            return NULL;
        }
        q->next++;
        pthread_mutex_unlock(&q->lock);
        file_read *f = &q->r[p];
        f->started = 1;
        if (f->kind >= 0)
            f->rc = zm_read_guarded(f->kind ? zm_read_grib : zm_read_netcdf, !f->kind, q->paths[p],
                                    q->opt, &f->fields, &f->nf, &f->warn, &f->err);
        if (f->rc != ZM_OK) {
            pthread_mutex_lock(&q->lock);
            if (p < q->stop)
                q->stop = p;
            pthread_mutex_unlock(&q->lock);
        }
    }
}

/* zm_read_files on nchild guarded children at once (threads of this
 * process wait for them): the files taken in order, their fields,
 * warnings and errors gathered in argument order afterwards, so that the
 * result is the one-at-a-time reading's: the same fields in the same
 * order, the same warnings, and the error of the first file that fails
 * (files after it are not started; those already started are dropped).
 * The files are sniffed first, here, so that ecCodes' definitions are
 * loaded before any child is forked (zm_grib_warm_up). */
static int read_parallel(const char *const *paths, int npaths, const zm_forecast_options *opt,
                         int nchild, zm_field **all, int **fidx, int *nall, zm_warnings *warn,
                         zm_error *err)
{
    read_pool q = {.paths = paths,
                   .npaths = npaths,
                   .opt = opt,
                   .r = calloc((size_t)npaths, sizeof *q.r),
                   .lock = PTHREAD_MUTEX_INITIALIZER,
                   .next = 0,
                   .stop = npaths};
    if (!q.r)
        return zm_error_set(err, ZM_ENOMEM, "forecast: out of memory");
    int grib = 0;
    for (int p = 0; p < npaths; p++) {
        file_read *f = &q.r[p];
        f->kind = zm_forecast_sniff(paths[p], &f->err);
        /* as the one-at-a-time loop: a file that cannot be sniffed fails
         * with its error's code (ZM_EPARSE without an error to fill) */
        f->rc = f->kind < 0 ? (err ? f->err.code : ZM_EPARSE) : ZM_OK;
        if (f->kind < 0 && p < q.stop)
            q.stop = p;
        grib |= f->kind > 0;
    }
    if (grib) /* once: the guard's reader children inherit ecCodes' definitions */
        zm_grib_warm_up();
    pthread_t th[ZM_GUARD_MAX_CHILDREN];
    int nth = 0;
    for (int k = 1; k < nchild && k < ZM_GUARD_MAX_CHILDREN; k++)
        if (pthread_create(&th[nth], NULL, pool_worker, &q) == 0)
            nth++;
    pool_worker(&q); /* this thread is a reader too */
    for (int k = 0; k < nth; k++)
        pthread_join(th[k], NULL);
    pthread_mutex_destroy(&q.lock);
    int rc = ZM_OK;
    for (int p = 0; p < npaths; p++) {
        file_read *f = &q.r[p];
        if (rc == ZM_OK && (f->started || f->kind < 0)) {
            /* the file's warnings, then its error, as if read here */
            for (int k = 0; k < f->warn.count; k++)
                zm_warn(warn, "%s", f->warn.text[k]);
            if (warn)
                warn->dropped += f->warn.dropped;
            if (f->rc != ZM_OK) {
                rc = f->rc;
                if (err)
                    *err = f->err;
            }
            if (rc == ZM_OK) {
                rc = append_fields(f->fields, f->nf, p, all, fidx, nall, err);
                f->fields = NULL;
                f->nf = 0;
            }
        }
        for (int k = 0; k < f->nf; k++) /* after the first failure: dropped */
            zm_field_free(&f->fields[k]);
        free(f->fields);
    }
    free(q.r);
    return rc;
}

int zm_read_files(const char *const *paths, int npaths, const zm_forecast_options *opt,
                  zm_field **all, int **fidx, int *nall, zm_warnings *warn, zm_error *err)
{
    int rc = ZM_OK;
    *all = NULL;
    if (fidx)
        *fidx = NULL;
    *nall = 0;
    int nchild = zm_guard_children(npaths);
    /* GRIB files only (the ensembles' files per step): a NetCDF reader
     * child forked beside another was seen to hang waiting for its command
     * (tests/test_forecast_merge.c run alone), cause not found; NetCDF
     * files are read one after another, as before. */
    for (int p = 0; p < npaths && nchild > 1; p++) {
        zm_error e2;
        zm_error_clear(&e2);
        if (zm_forecast_sniff(paths[p], &e2) <= 0)
            nchild = 1;
    }
    if (nchild > 1)
        return read_parallel(paths, npaths, opt, nchild, all, fidx, nall, warn, err);
    for (int p = 0; p < npaths && rc == ZM_OK; p++) {
        int kind = zm_forecast_sniff(paths[p], err);
        if (kind < 0)
            return err ? err->code : ZM_EPARSE;
        zm_field *fields = NULL;
        int nf = 0;
        if (kind) /* once: the guard's reader children inherit ecCodes' definitions */
            zm_grib_warm_up();
        rc = zm_read_guarded(kind ? zm_read_grib : zm_read_netcdf, !kind, paths[p], opt, &fields,
                             &nf, warn, err);
        if (rc == ZM_OK)
            rc = append_fields(fields, nf, p, all, fidx, nall, err);
        else {
            for (int k = 0; k < nf && fields; k++)
                zm_field_free(&fields[k]);
            free(fields);
        }
    }
    return rc;
}

int zm_forecast_open(const char *const *paths, int npaths, const zm_forecast_options *opt,
                     zm_forecast **out, zm_warnings *warn, zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "forecast: no place for the result");
    *out = NULL;
    if (!paths || npaths < 1)
        return zm_error_set(err, ZM_EINVAL, "forecast: no files given");
    static const zm_forecast_options none;
    if (!opt)
        opt = &none;
    for (int k = 0; k < opt->noverrides; k++)
        if (zm_field_role_name(opt->overrides[k].role) == NULL)
            return zm_error_set(err, ZM_EINVAL, "forecast: variable '%s' given for no valid role",
                                opt->overrides[k].name);
    int rc = ZM_OK;
    /* Read every file first: a role may come in several files on one grid
     * (products with one file per forecast step), which are joined in time. */
    zm_field *all = NULL;
    int nall = 0;
    rc = zm_read_files(paths, npaths, opt, &all, NULL, &nall, warn, err);
    if (rc == ZM_OK)
        rc = zm_ensemble_pick_default(all, &nall, opt, warn, err);
    if (rc) {
        for (int k = 0; k < nall; k++)
            zm_field_free(&all[k]);
        free(all);
        return rc;
    }
    char what[320];
    snprintf(what, sizeof what, "%s%s", paths[0], npaths > 1 ? " and the other files" : "");
    return zm_forecast_from_fields(all, nall, opt, what, out, warn, err);
}

int zm_forecast_from_fields(zm_field *all, int nall, const zm_forecast_options *opt,
                            const char *what, zm_forecast **out, zm_warnings *warn, zm_error *err)
{
    static const zm_forecast_options none;
    if (!opt)
        opt = &none;
    *out = NULL;
    zm_forecast *fc;
    int rc = zm_forecast_create(&fc, err);
    if (rc == ZM_OK && opt->drop_other_periods)
        drop_unneeded_periods(all, nall);
    for (int r = 0; r < ZM_ROLE_COUNT && rc == ZM_OK; r++) {
        int first = -1;
        for (int k = 0; k < nall; k++)
            if ((int)all[k].role == r && all[k].data) {
                if (first < 0)
                    first = k;
                else if (same_grid(&all[first], &all[k]) &&
                         strcmp(all[first].variable, all[k].variable) == 0 &&
                         adds_times(&all[first], &all[k]))
                    rc = join_in_time(&all[first], &all[k], warn, err);
                else {
                    /* several files give this role on different grids: the
                     * first named wins */
                    zm_warn(warn, "%s is in %s ('%s') and in %s ('%s'): using the first",
                            zm_field_role_name(r), all[first].file, all[first].variable,
                            all[k].file, all[k].variable);
                    zm_field_free(&all[k]);
                }
                if (rc)
                    break;
            }
        if (first >= 0 && rc == ZM_OK)
            rc = zm_forecast_add_field(fc, &all[first], err);
    }
    for (int k = 0; k < nall; k++)
        zm_field_free(&all[k]);
    free(all);
    if (rc) {
        zm_forecast_destroy(fc);
        return rc;
    }
    int any = 0;
    for (int r = 0; r < ZM_ROLE_COUNT; r++)
        any |= fc->e[r].present;
    if (!any) {
        zm_forecast_destroy(fc);
        return zm_error_set(err, ZM_EPARSE,
                            "%s: no wave, wind or current variable found (name them with "
                            "--var ROLE=NAME)",
                            what);
    }
    /* A reader skips a role whose named variable its file lacks; none of
     * the files having it is the user's error. */
    for (int k = 0; k < opt->noverrides; k++) {
        const zm_var_override *o = &opt->overrides[k];
        if (!fc->e[o->role].present) {
            zm_forecast_destroy(fc);
            return zm_error_set(err, ZM_EPARSE,
                                "variable '%s' named for %s is in none of the files", o->name,
                                zm_field_role_name(o->role));
        }
    }
    if ((rc = zm_forecast_derive_t1(fc, warn, err)) ||
        (opt->t1_from_hs && (rc = zm_forecast_derive_t1_from_hs(fc, warn, err)))) {
        zm_forecast_destroy(fc);
        return rc;
    }
    if (opt->drop_other_periods && fc->e[ZM_ROLE_T1].present) {
        static const zm_field_role other[] = {ZM_ROLE_TM10, ZM_ROLE_TM02, ZM_ROLE_TP};
        for (int k = 0; k < 3; k++) {
            zm_field *f = &fc->e[other[k]].f;
            free(f->data);
            f->data = NULL;
        }
    }
    *out = fc;
    return ZM_OK;
}

double zm_forecast_max_current(const zm_forecast *fc)
{
    if (!fc)
        return 0;
    double m2 = 0;
    static const zm_field_role c[2] = {ZM_ROLE_CURRENT_U, ZM_ROLE_CURRENT_V};
    for (int k = 0; k < 2; k++)
        if (fc->e[c[k]].present) /* the largest |value| held, found when added */
            m2 += (double)fc->e[c[k]].abs_max * (double)fc->e[c[k]].abs_max;
    return sqrt(m2);
}

double zm_forecast_max_current_in(const zm_forecast *fc, double lat_min_deg, double lat_max_deg,
                                  double lon_min_deg, double lon_max_deg)
{
    if (!fc)
        return 0;
    double m2 = 0;
    static const zm_field_role c[2] = {ZM_ROLE_CURRENT_U, ZM_ROLE_CURRENT_V};
    for (int k = 0; k < 2; k++) {
        const entry *e = &fc->e[c[k]];
        if (!e->present)
            continue;
        double a = e->tiles.amax ? (double)zm_current_tiles_max(&e->tiles, &e->f, lat_min_deg,
                                                                lat_max_deg, lon_min_deg,
                                                                lon_max_deg)
                                 : (double)e->abs_max;
        m2 += a * a;
    }
    return sqrt(m2);
}

double zm_forecast_value(const zm_forecast *fc, zm_field_role role, int k, int j, int i)
{
    if (!fc || (int)role < 0 || role >= ZM_ROLE_COUNT || !fc->e[role].present)
        return NAN;
    const entry *e = &fc->e[role];
    ptrdiff_t v = value_index(&fc->grid[e->g], k, j, i);
    if (v < 0)
        return NAN;
    int q = q_of_role[role];
    if (q < 0)
        return e->f.data ? (double)e->f.data[v] : (double)NAN;
    const pack *pk = &fc->pack[fc->q_pack[q]];
    double x = (double)pk->data[(size_t)v * (size_t)pk->width + (size_t)fc->q_lane[q]];
    if (q != Q_COS)
        return x;
    const pack *ps = &fc->pack[fc->q_pack[Q_SIN]];
    double y = (double)ps->data[(size_t)v * (size_t)ps->width + (size_t)fc->q_lane[Q_SIN]];
    return isnan(x) || isnan(y) ? (double)NAN : angle_2pi(atan2(y, x));
}

size_t zm_forecast_bytes(const zm_forecast *fc)
{
    if (!fc)
        return 0;
    size_t b = sizeof *fc;
    for (int p = 0; p < fc->npack; p++)
        b += fc->grid[fc->pack[p].g].nvalues * (size_t)fc->pack[p].width * sizeof(float);
    for (int g = 0; g < fc->ngrid; g++) {
        const grid *gr = &fc->grid[g];
        if (gr->rows)
            b += (size_t)gr->nt * (size_t)gr->nlat * sizeof *gr->rows;
        if (gr->inv_step)
            b += (size_t)(gr->nt - 1) * sizeof *gr->inv_step;
    }
    for (int r = 0; r < ZM_ROLE_COUNT; r++) {
        const zm_field *f = &fc->e[r].f;
        if (!fc->e[r].present)
            continue;
        b += (size_t)f->nt * sizeof *f->time_s;
        if (f->data)
            b += f->nvalues * sizeof *f->data;
    }
    return b;
}

/* ---- plausibility ------------------------------------------------------ */

int zm_field_role_range(zm_field_role role, double *lo, double *hi, const char **why)
{
    static const struct {
        double lo, hi;
        const char *why;
    } r[ZM_ROLE_COUNT] = {
        [ZM_ROLE_HS] = {0, 30,
                        "significant wave height is never negative; the highest measured is "
                        "19 m, the highest single waves about 30 m"},
        [ZM_ROLE_T1] = {0, 40, "wind sea and swell periods lie within 2-30 s"},
        [ZM_ROLE_TM10] = {0, 40, "wind sea and swell periods lie within 2-30 s"},
        [ZM_ROLE_TM02] = {0, 40, "wind sea and swell periods lie within 2-30 s"},
        [ZM_ROLE_TP] = {0, 40, "wind sea and swell periods lie within 2-30 s"},
        [ZM_ROLE_WAVE_FROM] = {-HUGE_VAL, HUGE_VAL, "any finite angle is a direction"},
        [ZM_ROLE_WIND_U] = {-100, 100, "the strongest 10 m wind measured was 96 m/s"},
        [ZM_ROLE_WIND_V] = {-100, 100, "the strongest 10 m wind measured was 96 m/s"},
        [ZM_ROLE_CURRENT_U] = {-12, 12, "the strongest tidal currents reach about 10 m/s"},
        [ZM_ROLE_CURRENT_V] = {-12, 12, "the strongest tidal currents reach about 10 m/s"},
    };
    if ((int)role < 0 || role >= ZM_ROLE_COUNT)
        return ZM_EINVAL;
    if (lo)
        *lo = r[role].lo;
    if (hi)
        *hi = r[role].hi;
    if (why)
        *why = r[role].why;
    return ZM_OK;
}

/* Time step, latitude and longitude index of storage index v of f. */
static void index_place(const zm_field *f, size_t v, size_t *k, size_t *j, size_t *i)
{
    if (!f->rows) {
        size_t plane = (size_t)f->nlat * (size_t)f->nlon;
        *k = v / plane;
        *j = v % plane / (size_t)f->nlon;
        *i = v % (size_t)f->nlon;
        return;
    }
    size_t lo = 0, hi = (size_t)f->nt * (size_t)f->nlat - 1; /* last row with off <= v */
    while (lo < hi) {
        size_t mid = (lo + hi + 1) / 2;
        if (f->rows[mid].off <= v)
            lo = mid;
        else
            hi = mid - 1;
    }
    while (lo > 0 && f->rows[lo].n == 0) /* an empty row shares its successor's off */
        lo--;
    *k = lo / (size_t)f->nlat;
    *j = lo % (size_t)f->nlat;
    *i = ((size_t)f->rows[lo].i0 + (v - f->rows[lo].off)) % (size_t)f->nlon;
}

static void check_data(const zm_field *f, const float *data, size_t n, zm_field_check *out)
{
    memset(out, 0, sizeof *out);
    out->bad_min = out->bad_max = out->first_value = NAN;
    out->first_time_s = out->first_lat_deg = out->first_lon_deg = NAN;
    if (zm_field_role_range(f->role, &out->lo, &out->hi, NULL) != ZM_OK || !data || f->nt < 1 ||
        f->nlat < 1 || f->nlon < 1)
        return;
    const float lo = (float)out->lo, hi = (float)out->hi;
    size_t nmiss = 0, nbad = 0, first = n;
    float bmin = INFINITY, bmax = -INFINITY;
    for (size_t k = 0; k < n; k++) {
        float v = data[k];
        if (isnan(v)) {
            nmiss++;
        } else if (v < lo || v > hi) {
            if (nbad++ == 0)
                first = k;
            bmin = fminf(bmin, v);
            bmax = fmaxf(bmax, v);
        }
    }
    out->n = n;
    out->nmissing = nmiss;
    out->nbad = nbad;
    if (nbad == 0)
        return;
    out->bad_min = (double)bmin;
    out->bad_max = (double)bmax;
    out->first = first;
    out->first_value = (double)data[first];
    size_t k, j, i;
    index_place(f, first, &k, &j, &i);
    out->first_time_s = f->time_s ? f->time_s[k] : (double)NAN;
    out->first_lat_deg = f->lat0_deg + (double)j * f->dlat_deg;
    double lon = remainder(f->lon0_deg + (double)i * f->dlon_deg, 360.0);
    out->first_lon_deg = lon == 180 ? -180 : lon;
}

void zm_field_check_values(const zm_field *f, zm_field_check *out)
{
    if (!f->data && (f->check.n > 0 || f->check.hi > f->check.lo)) { /* held by a forecast */
        *out = f->check;
        return;
    }
    size_t n = f->rows ? f->nvalues : (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon;
    check_data(f, f->data, n, out);
}

/* "2023-07-20T06:00Z" */
static void utc_text(double t_s, char *buf, size_t len)
{
    time_t t = (time_t)floor(t_s);
    struct tm tm;
    if (!isfinite(t_s) || !gmtime_r(&t, &tm) || !strftime(buf, len, "%Y-%m-%dT%H:%MZ", &tm))
        snprintf(buf, len, "t = %.0f s", t_s);
}

/* SI unit of a role, for messages. */
static const char *role_unit(zm_field_role r)
{
    switch (r) {
    case ZM_ROLE_HS: return "m";
    case ZM_ROLE_T1:
    case ZM_ROLE_TM10:
    case ZM_ROLE_TM02:
    case ZM_ROLE_TP: return "s";
    case ZM_ROLE_WAVE_FROM: return "rad";
    default: return "m/s";
    }
}

int zm_forecast_check_values(const zm_forecast *fc, zm_error *err)
{
    if (!fc)
        return zm_error_set(err, ZM_EINVAL, "forecast: no forecast to check");
    for (int r = 0; r < ZM_ROLE_COUNT; r++) {
        const zm_field *f = zm_forecast_field(fc, (zm_field_role)r);
        if (!f)
            continue;
        zm_field_check c;
        zm_field_check_values(f, &c);
        const char *why = "";
        zm_field_role_range(f->role, NULL, NULL, &why);
        const char *u = role_unit(f->role);
        char units[96];
        snprintf(units, sizeof units, "%s%s%s",
                 f->units[0] ? "declared in '" : "declared in no unit", f->units,
                 f->units[0] ? "'" : "");
        if (c.nbad > 0) {
            char when[40];
            utc_text(c.first_time_s, when, sizeof when);
            char conv[200] = "";
            if (f->conversion[0])
                snprintf(conv, sizeof conv, "; %s", f->conversion);
            return zm_error_set(
                err, ZM_ERANGE,
                "%s: variable '%s' (%s, %s%s): %zu of %zu values are not physically possible "
                "(outside %g..%g %s: %s); they span %.4g..%.4g %s, the first %.4g %s at %s, "
                "%.4f %s %.4f %s. A wrong unit in the file, or the wrong variable?",
                f->file, f->variable, zm_field_role_name(r), units, conv, c.nbad, c.n, c.lo, c.hi,
                u, why, c.bad_min, c.bad_max, u, c.first_value, u, when, fabs(c.first_lat_deg),
                c.first_lat_deg < 0 ? "S" : "N", fabs(c.first_lon_deg),
                c.first_lon_deg < 0 ? "W" : "E");
        }
        if (c.n > 0 && c.nmissing == c.n)
            return zm_error_set(err, ZM_EPARSE,
                                "%s: variable '%s' (%s) has no value: all %zu values are missing "
                                "in the region and times read",
                                f->file, f->variable, zm_field_role_name(r), c.n);
    }
    return ZM_OK;
}
