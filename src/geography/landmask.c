/* Raster land mask from GMT's binned GSHHG files (netCDF), with a distance-
 * to-coast field, point, segment and snapping queries. Our own reader of the
 * binned format of GSHHG (Wessel & Smith 1996) as GMT stores and reads it
 * (GMT's src/gmt_shore.c: levels per bin corner, shoreline segments in
 * 1/65535 of a bin): each bin is rasterised by a scanline.
 * SPDX-License-Identifier: MIT */
#include "zermelo/geography.h"

#include "landmask_internal.h"

#include <errno.h>
#include <geodesic.h>
#include <math.h>
#include <netcdf.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#define MEAN_EARTH_RADIUS_M 6371008.8 /* IUGG mean radius R1 (Moritz 2000) */
#define DEG_M (MEAN_EARTH_RADIUS_M * M_PI / 180.0)
#define SHORE 8u /* an ocean shoreline (level-1 boundary) crosses the cell */

struct zm_landmask {
    double lat0, lon0, d; /* south-west corner and cell size, degrees */
    int nrows, ncols;
    bool global;    /* ncols * d covers 360 degrees: columns wrap */
    uint8_t *level; /* GSHHG level at each cell centre (bits 0-2), SHORE bit;
                     * row 0 = south; navigable iff the byte is 0 */
    float *coast_m; /* estimated distance to the coast, 0 on land */
    double dy_m;    /* north-south cell size */
    double *dx_m;   /* east-west cell size per row */
    double piece_m; /* chord length of the segment walk */
    zm_landmask_info info;
};

const char *zm_geo_status_name(zm_geo_status s)
{
    switch (s) {
    case ZM_GEO_WATER: return "water";
    case ZM_GEO_LAND: return "land";
    case ZM_GEO_NEAR_COAST: return "near coast";
    case ZM_GEO_SHALLOW: return "shallow";
    case ZM_GEO_OUTSIDE: return "outside";
    }
    return "unknown";
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- GSHHG binned file ------------------------------------------------- */

typedef struct gshhg {
    int nx, ny, nbins;
    double bsize, scale; /* bin size in degrees; degrees per coordinate unit */
    short *node;         /* packed corner levels per bin */
    short *nseg;
    int *first_seg;
    int seg0, nsegs; /* segments [seg0, seg0+nsegs) are loaded */
    int *seg_info, *seg_start;
    signed char *seg_ant;
    int pt0, npts; /* points [pt0, pt0+npts) are loaded */
    short *px, *py;
} gshhg;

static void gshhg_free(gshhg *g)
{
    free(g->node);
    free(g->nseg);
    free(g->first_seg);
    free(g->seg_info);
    free(g->seg_start);
    free(g->seg_ant);
    free(g->px);
    free(g->py);
    memset(g, 0, sizeof *g);
}

static int nc_fail(zm_error *err, int code, const char *path, const char *what, int st)
{
    return zm_error_set(err, code, "%s: %s: %s", path, what, nc_strerror(st));
}

static int read_scalar(int nc, const char *path, const char *name, int *v, zm_error *err)
{
    int id, st;
    size_t z = 0;
    if ((st = nc_inq_varid(nc, name, &id)) != NC_NOERR)
        return nc_fail(err, ZM_EPARSE, path, name, st);
    if ((st = nc_get_var1_int(nc, id, &z, v)) != NC_NOERR)
        return nc_fail(err, ZM_EIO, path, name, st);
    return ZM_OK;
}

/* Reads count values of variable name from start into a new array. */
static int read_range(int nc, const char *path, const char *name, nc_type type, size_t start,
                      size_t count, void **out, zm_error *err)
{
    int id, st;
    *out = NULL;
    if ((st = nc_inq_varid(nc, name, &id)) != NC_NOERR)
        return nc_fail(err, ZM_EPARSE, path, name, st);
    size_t sz = type == NC_SHORT ? sizeof(short) : type == NC_INT ? sizeof(int) : 1;
    void *buf = malloc((count ? count : 1) * sz);
    if (!buf)
        return zm_error_set(err, ZM_ENOMEM, "%s: no memory for %zu values of %s", path, count,
                            name);
    if (count) {
        if (type == NC_SHORT)
            st = nc_get_vara_short(nc, id, &start, &count, buf);
        else if (type == NC_INT)
            st = nc_get_vara_int(nc, id, &start, &count, buf);
        else
            st = nc_get_vara_schar(nc, id, &start, &count, buf);
        if (st != NC_NOERR) {
            free(buf);
            return nc_fail(err, ZM_EIO, path, name, st);
        }
    }
    *out = buf;
    return ZM_OK;
}

static int bin_row_of_lat(const gshhg *g, double lat)
{
    int r = (int)floor((90.0 - lat) / g->bsize);
    return r < 0 ? 0 : r >= g->ny ? g->ny - 1 : r;
}

/* Opens path and loads the bin tables plus the segments and points of the
 * bin rows covering latitudes [lat_lo, lat_hi]. */
static int gshhg_load(gshhg *g, const char *path, double lat_lo, double lat_hi, zm_error *err)
{
    memset(g, 0, sizeof *g);
    int nc, st, rc;
    if ((st = nc_open(path, NC_NOWRITE, &nc)) != NC_NOERR)
        return nc_fail(err, ZM_EIO, path, "cannot open GSHHG file", st);
    int bin_min, nseg_file, npt_file;
    if ((rc = read_scalar(nc, path, "Bin_size_in_minutes", &bin_min, err)) ||
        (rc = read_scalar(nc, path, "N_bins_in_360_longitude_range", &g->nx, err)) ||
        (rc = read_scalar(nc, path, "N_bins_in_180_degree_latitude_range", &g->ny, err)) ||
        (rc = read_scalar(nc, path, "N_bins_in_file", &g->nbins, err)) ||
        (rc = read_scalar(nc, path, "N_segments_in_file", &nseg_file, err)) ||
        (rc = read_scalar(nc, path, "N_points_in_file", &npt_file, err)))
        goto fail;
    if (bin_min <= 0 || g->nx <= 0 || g->ny <= 0 || g->nbins != g->nx * g->ny ||
        g->nx * bin_min != 360 * 60 || g->ny * bin_min != 180 * 60 || nseg_file < 0 ||
        npt_file < 0) {
        rc = zm_error_set(err, ZM_EPARSE,
                          "%s: inconsistent GSHHG bin layout (bin %d', %d x %d bins, %d in file)",
                          path, bin_min, g->nx, g->ny, g->nbins);
        goto fail;
    }
    g->bsize = bin_min / 60.0;
    g->scale = g->bsize / 65535.0; /* GMT gmt_shore.c: 1/65535 of a bin side */
    size_t nb = (size_t)g->nbins;
    /* Node levels for the ice-front Antarctica (GMT's default; the _ANT
     * variant is for the grounding line). */
    if ((rc = read_range(nc, path, "Embedded_node_levels_in_a_bin", NC_SHORT, 0, nb,
                         (void **)&g->node, err)) ||
        (rc = read_range(nc, path, "N_segments_in_a_bin", NC_SHORT, 0, nb, (void **)&g->nseg,
                         err)) ||
        (rc = read_range(nc, path, "Id_of_first_segment_in_a_bin", NC_INT, 0, nb,
                         (void **)&g->first_seg, err)))
        goto fail;

    int r0 = bin_row_of_lat(g, lat_hi), r1 = bin_row_of_lat(g, lat_lo);
    long s_lo = nseg_file, s_hi = 0;
    for (int b = r0 * g->nx; b < (r1 + 1) * g->nx; b++) {
        if (g->nseg[b] <= 0)
            continue;
        if (g->first_seg[b] < 0 || (long)g->first_seg[b] + g->nseg[b] > nseg_file) {
            rc = zm_error_set(err, ZM_EPARSE, "%s: bin %d lists segments beyond the file", path, b);
            goto fail;
        }
        if (g->first_seg[b] < s_lo)
            s_lo = g->first_seg[b];
        if ((long)g->first_seg[b] + g->nseg[b] > s_hi)
            s_hi = (long)g->first_seg[b] + g->nseg[b];
    }
    if (s_hi <= s_lo)
        s_lo = s_hi = 0;
    g->seg0 = (int)s_lo;
    g->nsegs = (int)(s_hi - s_lo);
    if ((rc = read_range(nc, path, "Embedded_npts_levels_exit_entry_for_a_segment", NC_INT,
                         (size_t)g->seg0, (size_t)g->nsegs, (void **)&g->seg_info, err)) ||
        (rc = read_range(nc, path, "Id_of_first_point_in_a_segment", NC_INT, (size_t)g->seg0,
                         (size_t)g->nsegs, (void **)&g->seg_start, err)) ||
        (rc = read_range(nc, path, "Embedded_ANT_flag", NC_BYTE, (size_t)g->seg0, (size_t)g->nsegs,
                         (void **)&g->seg_ant, err)))
        goto fail;
    long p_lo = npt_file, p_hi = 0;
    for (int s = 0; s < g->nsegs; s++) {
        long n = (long)((unsigned)g->seg_info[s] >> 9), p = g->seg_start[s];
        if (p < 0 || n < 1 || p + n > npt_file) {
            rc = zm_error_set(err, ZM_EPARSE, "%s: segment %d has points beyond the file", path,
                              g->seg0 + s);
            goto fail;
        }
        if (p < p_lo)
            p_lo = p;
        if (p + n > p_hi)
            p_hi = p + n;
    }
    if (p_hi <= p_lo)
        p_lo = p_hi = 0;
    g->pt0 = (int)p_lo;
    g->npts = (int)(p_hi - p_lo);
    if ((rc = read_range(nc, path, "Relative_longitude_from_SW_corner_of_bin", NC_SHORT,
                         (size_t)g->pt0, (size_t)g->npts, (void **)&g->px, err)) ||
        (rc = read_range(nc, path, "Relative_latitude_from_SW_corner_of_bin", NC_SHORT,
                         (size_t)g->pt0, (size_t)g->npts, (void **)&g->py, err)))
        goto fail;
    nc_close(nc);
    return ZM_OK;
fail:
    nc_close(nc);
    gshhg_free(g);
    return rc;
}

/* Level a segment bounds for routing, or -1 to skip it. GSHHG 2.3 holds two
 * Antarcticas: segments flagged in Embedded_ANT_flag are the ice front (used
 * as land, as GMT does by default); unflagged level-6 segments are the
 * grounding line inside the ice shelf (skipped). Following gmt_shore.c. */
static int segment_level(const gshhg *g, int s)
{
    int lev = (g->seg_info[s] >> 6) & 7;
    if (g->seg_ant[s])
        return 1;
    if (lev == 6)
        return -1;
    if (lev > 4)
        return 1;
    return lev < 1 ? -1 : lev;
}

/* Crossing the boundary of a level-L polygon moves between its inside (L)
 * and its parent (L-1): GSHHG polygons nest without intersecting. */
static int toggle(int cur, int L)
{
    return cur >= L ? L - 1 : L;
}

typedef struct xing {
    float x; /* crossing abscissa in bin units */
    uint8_t level;
} xing;

typedef struct event {
    double y;
    int level;
} event;

static int cmp_xing(const void *a, const void *b)
{
    float u = ((const xing *)a)->x, v = ((const xing *)b)->x;
    return (u > v) - (u < v);
}

static int cmp_event(const void *a, const void *b)
{
    double u = ((const event *)a)->y, v = ((const event *)b)->y;
    return (u > v) - (u < v);
}

typedef struct work {
    xing *x;
    size_t nx, capx;
    int *row_n; /* crossings per row, then offsets */
    int caprow;
    event *ev;
    size_t cape;
} work;

static int grow(void **p, size_t *cap, size_t need, size_t sz)
{
    if (need <= *cap)
        return 0;
    size_t c = *cap ? *cap : 256;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, c * sz);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

/* Rasterises bin b over raster rows [i0,i1) and the columns cols[0..nc) whose
 * centres lie in the bin (u[k]: column centre in bin units, ascending).
 * Instead of assembling closed polygons per bin (GMT's way), each row's level
 * is found by a path from the south-west corner, whose level the file gives:
 * up the west edge, where the level toggles at each open segment ending on
 * that edge, then east along the row, toggling at each crossing of a segment
 * edge. Crossings use the half-open rule lo <= v < hi on both legs, so the
 * path is in effect taken an infinitesimal distance above the row.
 * Returns 1 if the bin's west-edge walk ended off its north-west corner level,
 * 0 if consistent, ZM_ENOMEM on allocation failure. */
static int raster_bin(zm_landmask *m, const gshhg *g, int b, int i0, int i1, const int *cols,
                      const double *u, int ncol, work *w)
{
    int br = b / g->nx;
    double lat_sw = 90.0 - (br + 1) * g->bsize;
    unsigned node = (unsigned short)g->node[b];
    int corner[4]; /* lower-left, lower-right, upper-right, upper-left */
    static const int shift[4] = {9, 6, 3, 0};
    for (int k = 0; k < 4; k++) {
        corner[k] = (int)((node >> shift[k]) & 7u);
        if (corner[k] > 4)
            corner[k] = 1;
    }
    int nr = i1 - i0;
    int first = g->first_seg[b] - g->seg0, ns = g->nseg[b];
    /* Row centres in bin units. */
    double v0 = (m->lat0 + (i0 + 0.5) * m->d - lat_sw) / g->scale, dv = m->d / g->scale;

    /* West-edge events and per-row crossing counts. */
    size_t nev = 0;
    if (grow((void **)&w->ev, &w->cape, (size_t)(2 * ns + 1), sizeof(event)))
        return ZM_ENOMEM;
    if (nr + 1 > w->caprow) {
        int *q = realloc(w->row_n, (size_t)(nr + 1) * sizeof(int));
        if (!q)
            return ZM_ENOMEM;
        w->row_n = q;
        w->caprow = nr + 1;
    }
    memset(w->row_n, 0, (size_t)(nr + 1) * sizeof(int));
    int used = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int s = first; s < first + ns; s++) {
            int L = segment_level(g, s);
            if (L < 0)
                continue;
            int n = (int)((unsigned)g->seg_info[s] >> 9);
            int entry = (g->seg_info[s] >> 3) & 7, exit_side = g->seg_info[s] & 7;
            const short *px = g->px + (g->seg_start[s] - g->pt0);
            const short *py = g->py + (g->seg_start[s] - g->pt0);
            if (pass == 0) {
                used++;
                if (entry == 3)
                    w->ev[nev++] = (event){(double)(unsigned short)py[0], L};
                if (exit_side == 3)
                    w->ev[nev++] = (event){(double)(unsigned short)py[n - 1], L};
            }
            for (int k = 0; k + 1 < n; k++) {
                double x0 = (unsigned short)px[k], y0 = (unsigned short)py[k];
                double x1 = (unsigned short)px[k + 1], y1 = (unsigned short)py[k + 1];
                if (y0 == y1)
                    continue;
                double lo = y0 < y1 ? y0 : y1, hi = y0 < y1 ? y1 : y0;
                /* rows whose centre v satisfies lo <= v < hi */
                int a = (int)ceil((lo - v0) / dv) - 1, z = (int)floor((hi - v0) / dv) + 1;
                if (a < 0)
                    a = 0;
                if (z > nr - 1)
                    z = nr - 1;
                for (int r = a; r <= z; r++) {
                    double v = v0 + r * dv;
                    if (v < lo || v >= hi)
                        continue;
                    if (pass == 0) {
                        w->row_n[r + 1]++;
                    } else {
                        int at = w->row_n[r]++;
                        w->x[at].x = (float)(x0 + (v - y0) * (x1 - x0) / (y1 - y0));
                        w->x[at].level = (uint8_t)L;
                    }
                }
            }
        }
        if (pass == 0) {
            for (int r = 0; r < nr; r++)
                w->row_n[r + 1] += w->row_n[r];
            if (grow((void **)&w->x, &w->capx, (size_t)w->row_n[nr] + 1, sizeof(xing)))
                return ZM_ENOMEM;
            /* row_n[r] becomes the fill cursor of row r; restored below */
        }
    }
    /* After the fill, row_n[r] is the end of row r = start of row r+1. */
    int inconsistent = 0;
    if (used == 0) {
        for (int r = 0; r < nr; r++)
            for (int k = 0; k < ncol; k++)
                m->level[(size_t)(i0 + r) * (size_t)m->ncols + (size_t)cols[k]] =
                    (uint8_t)corner[0];
        return corner[0] != corner[1] || corner[0] != corner[2] || corner[0] != corner[3];
    }
    qsort(w->ev, nev, sizeof(event), cmp_event);
    size_t e = 0;
    int west = corner[0];
    for (int r = 0; r < nr; r++) {
        double v = v0 + r * dv;
        /* events at or below v count: the scanline is taken at v + 0, the
         * same half-open rule as the crossings (lo <= v < hi) */
        while (e < nev && w->ev[e].y <= v)
            west = toggle(west, w->ev[e++].level);
        int start = r == 0 ? 0 : w->row_n[r - 1], end = w->row_n[r];
        xing *xs = w->x + start;
        int nxs = end - start;
        if (nxs > 1)
            qsort(xs, (size_t)nxs, sizeof(xing), cmp_xing);
        int lev = west, q = 0;
        uint8_t *row = m->level + (size_t)(i0 + r) * (size_t)m->ncols;
        for (int k = 0; k < ncol; k++) {
            while (q < nxs && (double)xs[q].x < u[k])
                lev = toggle(lev, xs[q++].level);
            row[cols[k]] = (uint8_t)(lev < 0 ? 0 : lev);
        }
    }
    while (e < nev)
        west = toggle(west, w->ev[e++].level);
    if (west != corner[3])
        inconsistent = 1;
    return inconsistent;
}

/* Marks every cell a straight edge in raster coordinates (X east, Y north,
 * in cells) passes through (Amanatides & Woo, "A fast voxel traversal
 * algorithm", Eurographics 1987). */
static void mark_edge(zm_landmask *m, double X0, double Y0, double X1, double Y1)
{
    int i = (int)floor(Y0), j = (int)floor(X0);
    int ie = (int)floor(Y1), je = (int)floor(X1);
    double dX = X1 - X0, dY = Y1 - Y0;
    int sx = dX > 0 ? 1 : -1, sy = dY > 0 ? 1 : -1;
    double tdx = dX != 0.0 ? fabs(1.0 / dX) : HUGE_VAL;
    double tdy = dY != 0.0 ? fabs(1.0 / dY) : HUGE_VAL;
    double tmx = dX != 0.0 ? ((sx > 0 ? (j + 1) - X0 : X0 - j) * tdx) : HUGE_VAL;
    double tmy = dY != 0.0 ? ((sy > 0 ? (i + 1) - Y0 : Y0 - i) * tdy) : HUGE_VAL;
    int steps = abs(ie - i) + abs(je - j) + 1;
    for (int k = 0; k < steps; k++) {
        int jj = j;
        if (m->global)
            jj = ((jj % m->ncols) + m->ncols) % m->ncols;
        if (i >= 0 && i < m->nrows && jj >= 0 && jj < m->ncols)
            m->level[(size_t)i * (size_t)m->ncols + (size_t)jj] |= SHORE;
        if (tmx < tmy) {
            tmx += tdx;
            j += sx;
        } else {
            tmy += tdy;
            i += sy;
        }
    }
}

/* Flags the cells that ocean shorelines (segments bounding level-1
 * polygons) cross, in every bin overlapping the raster, so that an island
 * or a spit narrower than a cell still blocks the cell it lies in. */
static void mark_shores(zm_landmask *m, const gshhg *g)
{
    double lat_hi = m->lat0 + m->nrows * m->d, lon_hi = m->lon0 + m->ncols * m->d;
    int r0 = bin_row_of_lat(g, lat_hi), r1 = bin_row_of_lat(g, m->lat0);
    int c0 = (int)floor(m->lon0 / g->bsize), c1 = (int)floor(lon_hi / g->bsize);
    if (c1 - c0 >= g->nx)
        c1 = c0 + g->nx - 1 + (m->global ? 0 : 1);
    for (int br = r0; br <= r1; br++) {
        double lat_sw = 90.0 - (br + 1) * g->bsize;
        for (int c = c0; c <= c1; c++) {
            int b = br * g->nx + ((c % g->nx) + g->nx) % g->nx;
            double lon_sw = c * g->bsize; /* unwrapped like the raster */
            int first = g->first_seg[b] - g->seg0;
            for (int s = first; s < first + g->nseg[b]; s++) {
                if (segment_level(g, s) != 1)
                    continue;
                int n = (int)((unsigned)g->seg_info[s] >> 9);
                const short *px = g->px + (g->seg_start[s] - g->pt0);
                const short *py = g->py + (g->seg_start[s] - g->pt0);
                double Xa = (lon_sw + (unsigned short)px[0] * g->scale - m->lon0) / m->d;
                double Ya = (lat_sw + (unsigned short)py[0] * g->scale - m->lat0) / m->d;
                for (int k = 1; k < n; k++) {
                    double Xb = (lon_sw + (unsigned short)px[k] * g->scale - m->lon0) / m->d;
                    double Yb = (lat_sw + (unsigned short)py[k] * g->scale - m->lat0) / m->d;
                    mark_edge(m, Xa, Ya, Xb, Yb);
                    Xa = Xb;
                    Ya = Yb;
                }
            }
        }
    }
}

static int rasterise(zm_landmask *m, const gshhg *g, bool shores, zm_error *err)
{
    work w = {0};
    int rc = ZM_OK;
    int *cols = malloc((size_t)m->ncols * sizeof(int));
    int *bcol = malloc((size_t)m->ncols * sizeof(int));
    double *lonn = malloc((size_t)m->ncols * sizeof(double));
    double *u = malloc((size_t)m->ncols * sizeof(double));
    if (!cols || !bcol || !lonn || !u) {
        rc = zm_error_set(err, ZM_ENOMEM, "land mask: no memory for %d columns", m->ncols);
        goto out;
    }
    for (int j = 0; j < m->ncols; j++) {
        double l = fmod(m->lon0 + (j + 0.5) * m->d, 360.0);
        if (l < 0.0)
            l += 360.0;
        lonn[j] = l;
        int c = (int)floor(l / g->bsize);
        bcol[j] = c >= g->nx ? g->nx - 1 : c;
    }
    int i = 0;
    while (i < m->nrows) {
        int br = bin_row_of_lat(g, m->lat0 + (i + 0.5) * m->d), i1 = i + 1;
        while (i1 < m->nrows && bin_row_of_lat(g, m->lat0 + (i1 + 0.5) * m->d) == br)
            i1++;
        int j = 0;
        while (j < m->ncols) {
            int bc = bcol[j], n = 0;
            while (j < m->ncols && bcol[j] == bc) {
                cols[n] = j;
                u[n] = (lonn[j] - bc * g->bsize) / g->scale;
                n++;
                j++;
            }
            int r = raster_bin(m, g, br * g->nx + bc, i, i1, cols, u, n, &w);
            if (r < 0) {
                rc = zm_error_set(err, ZM_ENOMEM, "land mask: no memory rasterising bin %d",
                                  br * g->nx + bc);
                goto out;
            }
            m->info.bins_used++;
            m->info.bins_inconsistent += r;
        }
        i = i1;
    }
    if (shores)
        mark_shores(m, g);
out:
    free(cols);
    free(bcol);
    free(lonn);
    free(u);
    free(w.x);
    free(w.row_n);
    free(w.ev);
    return rc;
}

/* ---- Distance to the coast --------------------------------------------- */

/* Exact Euclidean distance transform of the land cells (Felzenszwalb &
 * Huttenlocher, "Distance transforms of sampled functions", Theory of
 * Computing 8, 2012, sec. 2.1): a pass along each column (uniform spacing
 * dy), then the lower envelope of parabolas along each row with that row's
 * east-west spacing. Using one spacing per row is the local metric at the
 * query's latitude; over a few hundred km its error is a few per cent. */
static int coast_distance(zm_landmask *m, zm_error *err)
{
    size_t nr = (size_t)m->nrows, nc = (size_t)m->ncols;
    double *g = malloc(nr * nc * sizeof(double));
    double *f = malloc(nc * sizeof(double)), *z = malloc((nc + 1) * sizeof(double));
    int *v = malloc(nc * sizeof(int));
    if (!g || !f || !z || !v) {
        free(g);
        free(f);
        free(z);
        free(v);
        return zm_error_set(err, ZM_ENOMEM, "land mask: no memory for the distance transform");
    }
    for (size_t j = 0; j < nc; j++) {
        double last = HUGE_VAL;
        for (size_t i = 0; i < nr; i++) {
            if (m->level[i * nc + j] != 0)
                last = 0.0;
            else
                last += m->dy_m;
            g[i * nc + j] = last;
        }
        last = HUGE_VAL;
        for (size_t i = nr; i-- > 0;) {
            if (m->level[i * nc + j] != 0)
                last = 0.0;
            else
                last += m->dy_m;
            if (last < g[i * nc + j])
                g[i * nc + j] = last;
        }
    }
    for (size_t i = 0; i < nr; i++) {
        double fx = m->dx_m[i];
        double half = 0.5 * (fx < m->dy_m ? fx : m->dy_m);
        int k = -1;
        for (size_t q = 0; q < nc; q++) {
            double gq = g[i * nc + q];
            if (!isfinite(gq))
                continue;
            f[q] = gq * gq;
            double pq = (double)q * fx;
            double s = -HUGE_VAL;
            while (k >= 0) {
                double pv = (double)v[k] * fx;
                s = ((f[q] + pq * pq) - (f[v[k]] + pv * pv)) / (2.0 * (pq - pv));
                if (s <= z[k])
                    k--;
                else
                    break;
            }
            k++;
            v[k] = (int)q;
            z[k] = k == 0 ? -HUGE_VAL : s;
            z[k + 1] = HUGE_VAL;
        }
        float *out = m->coast_m + i * nc;
        if (k < 0) {
            for (size_t j = 0; j < nc; j++)
                out[j] = HUGE_VALF;
            continue;
        }
        int t = 0;
        for (size_t j = 0; j < nc; j++) {
            double p = (double)j * fx;
            while (z[t + 1] < p)
                t++;
            double dp = p - (double)v[t] * fx;
            double dist = sqrt(dp * dp + f[v[t]]);
            if (m->level[i * nc + j] != 0)
                out[j] = 0.0f;
            else
                out[j] = (float)(dist - half > 0.0 ? dist - half : 0.0);
        }
    }
    free(g);
    free(f);
    free(z);
    free(v);
    return ZM_OK;
}

/* ---- Cache file -------------------------------------------------------- */

typedef struct cache_head {
    char magic[8];
    double lat0, lon0, d;
    int32_t nrows, ncols;
    int64_t gshhg_size, gshhg_mtime;
    char res;
    char shores;
    char pad[6];
} cache_head;

static const char CACHE_MAGIC[8] = {'Z', 'M', 'L', 'M', 'A', 'S', 'K', '1'};

static bool cache_load(zm_landmask *m, const char *path, const cache_head *want)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return false;
    cache_head h;
    bool ok = fread(&h, sizeof h, 1, fp) == 1 && memcmp(h.magic, want->magic, 8) == 0 &&
              h.lat0 == want->lat0 && h.lon0 == want->lon0 && h.d == want->d &&
              h.nrows == want->nrows && h.ncols == want->ncols &&
              h.gshhg_size == want->gshhg_size && h.gshhg_mtime == want->gshhg_mtime &&
              h.res == want->res && h.shores == want->shores;
    size_t n = (size_t)m->nrows * (size_t)m->ncols;
    if (ok)
        ok = fread(m->level, 1, n, fp) == n;
    if (ok)
        for (size_t k = 0; k < n && ok; k++)
            ok = (m->level[k] & 7u) <= 4;
    fclose(fp);
    return ok;
}

static bool cache_save(const zm_landmask *m, const char *path, const cache_head *h)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return false;
    size_t n = (size_t)m->nrows * (size_t)m->ncols;
    bool ok = fwrite(h, sizeof *h, 1, fp) == 1 && fwrite(m->level, 1, n, fp) == n;
    if (fclose(fp) != 0)
        ok = false;
    if (!ok)
        remove(path);
    return ok;
}

/* ---- Construction ------------------------------------------------------ */

static const char RES_ORDER[] = "clihf";              /* coarse to fine */
static const double RES_KM[] = {25, 5, 1, 0.2, 0.04}; /* GSHHG nominal accuracy */

static const char *res_package(char r)
{
    return r == 'f' ? "gmt-gshhg-full" : r == 'h' ? "gmt-gshhg-high" : "gmt-gshhg-low";
}

static void gshhg_path(char *buf, size_t n, const char *dir, char r)
{
    snprintf(buf, n, "%s/binned_GSHHS_%c.nc", dir, r);
}

static bool readable(const char *p, struct stat *st)
{
    return stat(p, st) == 0;
}

/* The GSHHG file to read: the resolution asked for (o->resolution), or
 * for 0 the one that suits cells of d degrees among those installed (a
 * warning when it is not the best); its path and stat in path and st. */
static int choose_resolution(const zm_landmask_opts *o, const char *dir, double d, char *res_out,
                             char *path, size_t path_len, struct stat *st, zm_warnings *warn,
                             zm_error *err)
{
    char res = o->resolution;
    if (res) {
        if (!strchr(RES_ORDER, res))
            return zm_error_set(err, ZM_EINVAL,
                                "land mask: GSHHG resolution must be one of c, l, i, h, f or 0 "
                                "(auto), got '%c'",
                                res);
        gshhg_path(path, path_len, dir, res);
        if (!readable(path, st))
            return zm_error_set(err, ZM_EIO,
                                "land mask: GSHHG resolution '%c' not found at %s (Debian "
                                "package %s)",
                                res, path, res_package(res));
    } else {
        double half_km = 0.5 * d * DEG_M / 1000.0;
        int want = 3; /* 'h' unless something coarser is fine enough */
        for (int k = 0; k < 4; k++)
            if (RES_KM[k] <= half_km) {
                want = k;
                break;
            }
        if (RES_KM[3] > half_km)
            want = 4; /* would need 'f' */
        int got = -1;
        for (int k = want; k < 5 && got < 0; k++) { /* finer first, then coarser */
            gshhg_path(path, path_len, dir, RES_ORDER[k]);
            if (readable(path, st))
                got = k;
        }
        for (int k = want - 1; k >= 0 && got < 0; k--) {
            gshhg_path(path, path_len, dir, RES_ORDER[k]);
            if (readable(path, st))
                got = k;
        }
        if (got < 0)
            return zm_error_set(err, ZM_EIO,
                                "land mask: no GSHHG file binned_GSHHS_?.nc in %s (Debian "
                                "packages gmt-gshhg-low, gmt-gshhg-high)",
                                dir);
        if (got != want)
            zm_warn(warn,
                    "land mask: GSHHG resolution '%c' suits %.3g deg cells but is not installed "
                    "(%s); using '%c'",
                    RES_ORDER[want], d, res_package(RES_ORDER[want]), RES_ORDER[got]);
        res = RES_ORDER[got];
        gshhg_path(path, path_len, dir, res);
    }
    *res_out = res;
    return ZM_OK;
}

int zm_landmask_create(zm_landmask **out, const zm_landmask_opts *o, zm_warnings *warn,
                       zm_error *err)
{
    double t0 = now_s();
    if (!out || !o)
        return zm_error_set(err, ZM_EINVAL, "land mask: out and opts must not be NULL");
    *out = NULL;
    if (!(o->lat_min_deg >= -90.0 && o->lat_max_deg <= 90.0 && o->lat_min_deg < o->lat_max_deg))
        return zm_error_set(
            err, ZM_EINVAL,
            "land mask: latitude range must satisfy -90 <= lat_min < lat_max <= 90, "
            "got %g..%g",
            o->lat_min_deg, o->lat_max_deg);
    double span = o->lon_max_deg - o->lon_min_deg;
    if (!isfinite(o->lon_min_deg) || !isfinite(o->lon_max_deg) || !(span > 0.0 && span <= 360.0))
        return zm_error_set(err, ZM_EINVAL,
                            "land mask: longitude range must satisfy 0 < lon_max - lon_min <= 360, "
                            "got %g..%g",
                            o->lon_min_deg, o->lon_max_deg);
    if (!(o->cell_deg > 0.0 && o->cell_deg <= 10.0))
        return zm_error_set(err, ZM_EINVAL, "land mask: cell size must be in (0, 10] deg, got %g",
                            o->cell_deg);
    const char *dir = o->gshhg_dir ? o->gshhg_dir : ZM_GSHHG_DEFAULT_DIR;
    double d = o->cell_deg;
    double nrd = ceil((o->lat_max_deg - o->lat_min_deg) / d - 1e-9);
    double ncd = ceil(span / d - 1e-9);
    if (ncd * d > 360.0 + 1e-9)
        ncd = floor(360.0 / d + 1e-9);
    if (nrd * ncd > (double)ZM_LANDMASK_MAX_CELLS)
        return zm_error_set(err, ZM_ERANGE,
                            "land mask: %.0f x %.0f cells exceed the limit of %ld; use a coarser "
                            "cell or a smaller region",
                            nrd, ncd, ZM_LANDMASK_MAX_CELLS);
    char res = 0;
    char path[4096];
    struct stat st;
    int rc0 = choose_resolution(o, dir, d, &res, path, sizeof path, &st, warn, err);
    if (rc0 != ZM_OK)
        return rc0;

    zm_landmask *m = calloc(1, sizeof *m);
    if (!m)
        return zm_error_set(err, ZM_ENOMEM, "land mask: no memory");
    m->lat0 = o->lat_min_deg;
    m->lon0 = o->lon_min_deg;
    m->d = d;
    m->nrows = (int)nrd;
    m->ncols = (int)ncd;
    m->global = ncd * d >= 360.0 - 1e-9;
    m->dy_m = d * DEG_M;
    size_t n = (size_t)m->nrows * (size_t)m->ncols;
    m->level = malloc(n);
    m->coast_m = malloc(n * sizeof(float));
    m->dx_m = malloc((size_t)m->nrows * sizeof(double));
    if (!m->level || !m->coast_m || !m->dx_m) {
        zm_landmask_destroy(m);
        return zm_error_set(err, ZM_ENOMEM, "land mask: no memory for %zu cells", n);
    }
    for (int i = 0; i < m->nrows; i++) {
        double lat = m->lat0 + (i + 0.5) * d;
        m->dx_m[i] = d * DEG_M * cos(lat * M_PI / 180.0);
    }
    /* A straight chord of length L in latitude-longitude departs from the
     * geodesic by about L^2 tan(phi) / (8 R) (sagitta of a parallel's
     * curvature relative to the great circle): 0.218 d tan(phi) cells for
     * L = 10 cells of d degrees. Keep it under 0.1 cell at the raster's
     * highest latitude (capped at 85 deg). */
    double phimax = fmax(fabs(m->lat0), fabs(m->lat0 + m->nrows * d));
    double sag = 0.218 * d * tan(fmin(phimax, 85.0) * M_PI / 180.0);
    m->piece_m = 10.0 * m->dy_m * (sag > 0.1 ? sqrt(0.1 / sag) : 1.0);
    m->info.resolution = res;
    m->info.lat0_deg = m->lat0;
    m->info.lon0_deg = m->lon0;
    m->info.cell_deg = d;
    m->info.nrows = m->nrows;
    m->info.ncols = m->ncols;

    cache_head h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, CACHE_MAGIC, 8);
    h.lat0 = m->lat0;
    h.lon0 = m->lon0;
    h.d = d;
    h.nrows = m->nrows;
    h.ncols = m->ncols;
    h.gshhg_size = (int64_t)st.st_size;
    h.gshhg_mtime = (int64_t)st.st_mtime;
    h.res = res;
    h.shores = o->shore_cells_navigable ? 0 : 1;
    int rc;
    if (o->cache_path && cache_load(m, o->cache_path, &h)) {
        m->info.from_cache = true;
    } else {
        gshhg g;
        if ((rc = gshhg_load(&g, path, m->lat0, m->lat0 + m->nrows * d, err)) != ZM_OK) {
            zm_landmask_destroy(m);
            return rc;
        }
        rc = rasterise(m, &g, !o->shore_cells_navigable, err);
        gshhg_free(&g);
        if (rc != ZM_OK) {
            zm_landmask_destroy(m);
            return rc;
        }
        if (o->cache_path && !cache_save(m, o->cache_path, &h))
            zm_warn(warn, "land mask: could not write cache %s: %s", o->cache_path,
                    strerror(errno));
    }
    if ((rc = coast_distance(m, err)) != ZM_OK) {
        zm_landmask_destroy(m);
        return rc;
    }
    m->info.build_s = now_s() - t0;
    *out = m;
    return ZM_OK;
}

void zm_landmask_destroy(zm_landmask *m)
{
    if (!m)
        return;
    free(m->level);
    free(m->coast_m);
    free(m->dx_m);
    free(m);
}

void zm_landmask_get_info(const zm_landmask *m, zm_landmask_info *info)
{
    if (m && info)
        *info = m->info;
}

/* ---- Queries ----------------------------------------------------------- */

/* Cell of a point: 0 and (i, j), or -1 outside. */
static int cell_of(const zm_landmask *m, double lat, double lon, int *i, int *j)
{
    if (!isfinite(lat) || !isfinite(lon))
        return -1;
    double y = (lat - m->lat0) / m->d;
    double x = fmod(lon - m->lon0, 360.0);
    if (x < 0.0)
        x += 360.0;
    x /= m->d;
    if (y < 0.0 || y >= m->nrows)
        return -1;
    int jj = (int)x;
    if (jj >= m->ncols) {
        if (!m->global)
            return -1;
        jj = m->ncols - 1;
    }
    *i = (int)y;
    *j = jj;
    return 0;
}

static zm_geo_status cell_status(const zm_landmask *m, int i, int j, double safety_m)
{
    size_t k = (size_t)i * (size_t)m->ncols + (size_t)j;
    if (m->level[k] != 0)
        return ZM_GEO_LAND;
    if ((double)m->coast_m[k] < safety_m)
        return ZM_GEO_NEAR_COAST;
    return ZM_GEO_WATER;
}

zm_geo_status zm_landmask_classify(const zm_landmask *m, double lat_deg, double lon_deg,
                                   double safety_m)
{
    int i, j;
    if (!m || cell_of(m, lat_deg, lon_deg, &i, &j))
        return ZM_GEO_OUTSIDE;
    return cell_status(m, i, j, safety_m);
}

bool zm_landmask_is_water(const zm_landmask *m, double lat_deg, double lon_deg)
{
    return zm_landmask_classify(m, lat_deg, lon_deg, 0.0) == ZM_GEO_WATER;
}

int zm_landmask_level(const zm_landmask *m, double lat_deg, double lon_deg)
{
    int i, j;
    if (!m || cell_of(m, lat_deg, lon_deg, &i, &j))
        return ZM_ERANGE;
    return m->level[(size_t)i * (size_t)m->ncols + (size_t)j] & 7;
}

int zm_landmask_coast_distance(const zm_landmask *m, double lat_deg, double lon_deg, double *dist_m,
                               zm_error *err)
{
    int i, j;
    if (!m || !dist_m)
        return zm_error_set(err, ZM_EINVAL, "land mask: mask and dist_m must not be NULL");
    if (cell_of(m, lat_deg, lon_deg, &i, &j))
        return zm_error_set(err, ZM_ERANGE, "land mask: point (%g, %g) is outside the mask",
                            lat_deg, lon_deg);
    *dist_m = (double)m->coast_m[(size_t)i * (size_t)m->ncols + (size_t)j];
    return ZM_OK;
}

static const struct geod_geodesic *wgs84(void)
{
    static _Thread_local struct geod_geodesic g;
    static _Thread_local int ready = 0;
    if (!ready) {
        geod_init(&g, 6378137.0, 1.0 / 298.257223563); /* WGS84 */
        ready = 1;
    }
    return &g;
}

static void cell_centre(const zm_landmask *m, int i, int j, double *lat, double *lon)
{
    *lat = m->lat0 + (i + 0.5) * m->d;
    double l = fmod(m->lon0 + (j + 0.5) * m->d + 180.0, 360.0);
    if (l < 0.0)
        l += 360.0;
    *lon = l - 180.0;
}

/* Walks the raster cells a straight chord in (X, Y) = raster coordinates
 * touches (Amanatides & Woo, "A fast voxel traversal algorithm", 1987). */
static zm_geo_status walk_chord(const zm_landmask *m, double X0, double Y0, double X1, double Y1,
                                double safety_m, int *bi, int *bj)
{
    int i = (int)floor(Y0), j = (int)floor(X0);
    int ie = (int)floor(Y1), je = (int)floor(X1);
    double dX = X1 - X0, dY = Y1 - Y0;
    int sx = dX > 0 ? 1 : -1, sy = dY > 0 ? 1 : -1;
    double tdx = dX != 0.0 ? fabs(1.0 / dX) : HUGE_VAL;
    double tdy = dY != 0.0 ? fabs(1.0 / dY) : HUGE_VAL;
    double tmx = dX != 0.0 ? ((sx > 0 ? (j + 1) - X0 : X0 - j) * tdx) : HUGE_VAL;
    double tmy = dY != 0.0 ? ((sy > 0 ? (i + 1) - Y0 : Y0 - i) * tdy) : HUGE_VAL;
    int steps = abs(ie - i) + abs(je - j) + 1;
    for (int k = 0; k < steps; k++) {
        int jj = j;
        if (m->global) {
            jj %= m->ncols;
            if (jj < 0)
                jj += m->ncols;
        }
        zm_geo_status s;
        if (i < 0 || i >= m->nrows || jj < 0 || jj >= m->ncols)
            s = ZM_GEO_OUTSIDE;
        else
            s = cell_status(m, i, jj, safety_m);
        if (s != ZM_GEO_WATER) {
            *bi = i;
            *bj = jj;
            return s;
        }
        if (i == ie && j == je)
            break;
        if (tmx < tmy) {
            tmx += tdx;
            j += sx;
        } else {
            tmy += tdy;
            i += sy;
        }
    }
    return ZM_GEO_WATER;
}

/* Whether the segment from (lat1, lon1) in cell (i, j) to (lat2, lon2) is
 * water at safety_m by the coast distance D of its first cell alone, the
 * verdict the walk (zm_landmask_segment_walk) would give. The walk touches
 * only cells within R = the geodesic's length plus two cell diagonals of
 * the first point (its chords join points of the geodesic and stay within a
 * tenth of a cell of it). The distance transform (coast_distance) measures
 * from each cell in the metric of its own row (east-west cell size fx of
 * that row): for a cell Q within R, by the triangle inequality in the first
 * cell's metric, D + h <= r R + r (d(Q) + h) with r = the first row's fx
 * over the smallest fx of the rows within R (>= 1; 1.2 over 500 km at
 * 65 deg) and h half a cell. So D > r (safety_m + R + a cell) gives
 * d(Q) > safety_m at every cell the walk touches, none of them land: the
 * walk's verdict, water. The length is bounded by the great circle on the
 * mean sphere plus 1 % (the ellipsoid's geodesics differ by under 0.6 %),
 * and r by 2 % more (rounding, the float distances). Never across the
 * raster's edge or a global raster's seam (the transform does not look
 * across it), nor beyond 80 deg of latitude or 500 km. Most of a route
 * search's edges lie in open water. */
static bool far_from_land(const zm_landmask *m, int i, int j, double lat1, double lon1, double lat2,
                          double lon2, double safety_m)
{
    const double deg = M_PI / 180.0;
    if (!(fabs(lat1) <= 80.0 && fabs(lat2) <= 80.0 && safety_m >= 0.0))
        return false;
    double sl = sin(0.5 * (lat2 - lat1) * deg), so = sin(0.5 * (lon2 - lon1) * deg);
    double h = sl * sl + cos(lat1 * deg) * cos(lat2 * deg) * so * so;
    double L = 1.01 * 2.0 * 6371008.8 * asin(sqrt(h < 1.0 ? h : 1.0));
    if (!(L <= 500e3))
        return false;
    double cell = m->dy_m + m->dx_m[i];
    double R = L + 2.0 * cell;
    int di = (int)ceil(R / m->dy_m) + 1;
    if (i - di < 0 || i + di >= m->nrows)
        return false;
    /* fx is largest at the equator: its smallest over the rows is at an end */
    double dx = fmin(m->dx_m[i - di], m->dx_m[i + di]);
    int dj = (int)ceil(R / dx) + 1;
    if (j - dj < 0 || j + dj >= m->ncols)
        return false;
    double r = 1.02 * fmax(1.0, m->dx_m[i] / dx);
    double D = (double)m->coast_m[(size_t)i * (size_t)m->ncols + (size_t)j];
    return D > r * (safety_m + R + cell);
}

zm_geo_status zm_landmask_segment(const zm_landmask *m, double lat1_deg, double lon1_deg,
                                  double lat2_deg, double lon2_deg, double safety_m,
                                  double *block_lat_deg, double *block_lon_deg)
{
    int i, j;
    if (!m || !(fabs(lat1_deg) <= 90.0) || !(fabs(lat2_deg) <= 90.0) || !isfinite(lon1_deg) ||
        !isfinite(lon2_deg) || isnan(safety_m))
        return ZM_GEO_OUTSIDE;
    if (!cell_of(m, lat1_deg, lon1_deg, &i, &j) &&
        far_from_land(m, i, j, lat1_deg, lon1_deg, lat2_deg, lon2_deg, safety_m))
        return ZM_GEO_WATER;
    return zm_landmask_segment_walk(m, lat1_deg, lon1_deg, lat2_deg, lon2_deg, safety_m,
                                    block_lat_deg, block_lon_deg);
}

zm_geo_status zm_landmask_segment_walk(const zm_landmask *m, double lat1_deg, double lon1_deg,
                                       double lat2_deg, double lon2_deg, double safety_m,
                                       double *block_lat_deg, double *block_lon_deg)
{
    int i, j;
    if (!m || !(fabs(lat1_deg) <= 90.0) || !(fabs(lat2_deg) <= 90.0) || !isfinite(lon1_deg) ||
        !isfinite(lon2_deg) || isnan(safety_m))
        return ZM_GEO_OUTSIDE;
    if (cell_of(m, lat1_deg, lon1_deg, &i, &j)) {
        if (block_lat_deg)
            *block_lat_deg = lat1_deg;
        if (block_lon_deg)
            *block_lon_deg = lon1_deg;
        return ZM_GEO_OUTSIDE;
    }
    struct geod_geodesicline line;
    geod_inverseline(&line, wgs84(), lat1_deg, lon1_deg, lat2_deg, lon2_deg,
                     GEOD_LATITUDE | GEOD_LONGITUDE | GEOD_DISTANCE_IN | GEOD_LONG_UNROLL);
    double piece = m->piece_m;
    int n = (int)ceil(line.s13 / piece);
    if (n < 1)
        n = 1;
    /* Unroll longitudes from the first point, taken inside the raster. */
    double x1 = fmod(lon1_deg - m->lon0, 360.0);
    if (x1 < 0.0)
        x1 += 360.0;
    double off = (m->lon0 + x1) - lon1_deg;
    double Xa = (lon1_deg + off - m->lon0) / m->d, Ya = (lat1_deg - m->lat0) / m->d;
    for (int k = 1; k <= n; k++) {
        double la, lo;
        if (k == n) {
            la = lat2_deg;
            geod_genposition(&line, GEOD_LONG_UNROLL, line.s13, NULL, &lo, NULL, NULL, NULL, NULL,
                             NULL, NULL);
        } else {
            geod_genposition(&line, GEOD_LONG_UNROLL, line.s13 * k / n, &la, &lo, NULL, NULL, NULL,
                             NULL, NULL, NULL);
        }
        double Xb = (lo + off - m->lon0) / m->d, Yb = (la - m->lat0) / m->d;
        int bi, bj;
        zm_geo_status s = walk_chord(m, Xa, Ya, Xb, Yb, safety_m, &bi, &bj);
        if (s != ZM_GEO_WATER) {
            double bl, bo;
            if (s == ZM_GEO_OUTSIDE) {
                bl = m->lat0 + (bi + 0.5) * m->d;
                bo = m->lon0 + (bj + 0.5) * m->d;
            } else {
                cell_centre(m, bi, bj, &bl, &bo);
            }
            if (block_lat_deg)
                *block_lat_deg = bl;
            if (block_lon_deg)
                *block_lon_deg = bo;
            return s;
        }
        Xa = Xb;
        Ya = Yb;
    }
    return ZM_GEO_WATER;
}

int zm_landmask_nearest_water(const zm_landmask *m, double lat_deg, double lon_deg, double safety_m,
                              double max_dist_m, double *water_lat_deg, double *water_lon_deg,
                              double *dist_m, zm_error *err)
{
    if (!m || !water_lat_deg || !water_lon_deg || !dist_m)
        return zm_error_set(err, ZM_EINVAL, "nearest water: mask and outputs must not be NULL");
    if (!isfinite(lat_deg) || !isfinite(lon_deg))
        return zm_error_set(err, ZM_EINVAL, "nearest water: position must be finite, got (%g, %g)",
                            lat_deg, lon_deg);
    if (!(safety_m >= 0.0) || !(max_dist_m >= 0.0))
        return zm_error_set(err, ZM_EINVAL,
                            "nearest water: safety and search distances must be >= 0 m, got %g "
                            "and %g",
                            safety_m, max_dist_m);
    int i0, j0;
    if (cell_of(m, lat_deg, lon_deg, &i0, &j0))
        return zm_error_set(err, ZM_ERANGE, "nearest water: point (%g, %g) is outside the mask",
                            lat_deg, lon_deg);
    if (cell_status(m, i0, j0, safety_m) == ZM_GEO_WATER) {
        *water_lat_deg = lat_deg;
        *water_lon_deg = lon_deg;
        *dist_m = 0.0;
        return ZM_OK;
    }
    /* Expanding square rings; local-metric distances choose the cell, the
     * geodesic gives the reported distance. */
    double dxq = m->dx_m[i0], best = HUGE_VAL;
    int bi = -1, bj = -1;
    double step = m->dy_m < dxq ? m->dy_m : dxq;
    if (step <= 0.0)
        step = m->dy_m;
    int rmax = (int)ceil(max_dist_m / step) + 1;
    int rlim = m->nrows > m->ncols ? m->nrows : m->ncols;
    if (rmax > rlim)
        rmax = rlim;
    for (int r = 1; r <= rmax; r++) {
        if ((double)(r - 1) * step > best)
            break;
        for (int di = -r; di <= r; di++) {
            int i = i0 + di;
            if (i < 0 || i >= m->nrows)
                continue;
            int edge = (di == -r || di == r);
            for (int dj = -r; dj <= r; dj += edge ? 1 : 2 * r) {
                int j = j0 + dj;
                if (m->global)
                    j = ((j % m->ncols) + m->ncols) % m->ncols;
                else if (j < 0 || j >= m->ncols)
                    continue;
                if (cell_status(m, i, j, safety_m) != ZM_GEO_WATER)
                    continue;
                double a = di * m->dy_m, b = dj * 0.5 * (dxq + m->dx_m[i]);
                double dd = sqrt(a * a + b * b);
                if (dd < best) {
                    best = dd;
                    bi = i;
                    bj = j;
                }
            }
        }
    }
    if (bi < 0)
        return zm_error_set(err, ZM_ERANGE,
                            "nearest water: no water at least %g m from land within %g m of "
                            "(%g, %g)",
                            safety_m, max_dist_m, lat_deg, lon_deg);
    double la, lo, s;
    cell_centre(m, bi, bj, &la, &lo);
    geod_inverse(wgs84(), lat_deg, lon_deg, la, lo, &s, NULL, NULL);
    if (s > max_dist_m)
        return zm_error_set(err, ZM_ERANGE,
                            "nearest water: nearest water at least %g m from land is %.0f m from "
                            "(%g, %g), beyond %g m",
                            safety_m, s, lat_deg, lon_deg, max_dist_m);
    *water_lat_deg = la;
    *water_lon_deg = lo;
    *dist_m = s;
    return ZM_OK;
}

int zm_landmask_connected(const zm_landmask *m, double safety_m, int n, const double *lat_deg,
                          const double *lon_deg, bool *connected, zm_error *err)
{
    if (!m || n < 1 || !lat_deg || !lon_deg || !connected)
        return zm_error_set(err, ZM_EINVAL, "connected water: mask, points and output needed");
    if (!(safety_m >= 0.0))
        return zm_error_set(err, ZM_EINVAL,
                            "connected water: safety distance must be >= 0 m, got %g", safety_m);
    int i0, j0;
    if (cell_of(m, lat_deg[0], lon_deg[0], &i0, &j0))
        return zm_error_set(err, ZM_ERANGE, "connected water: point (%g, %g) is outside the mask",
                            lat_deg[0], lon_deg[0]);
    if (cell_status(m, i0, j0, safety_m) != ZM_GEO_WATER)
        return zm_error_set(err, ZM_ERANGE,
                            "connected water: point (%g, %g) is not water at least %g m from land",
                            lat_deg[0], lon_deg[0], safety_m);
    size_t nc = (size_t)m->ncols, ncell = (size_t)m->nrows * nc;
    /* the target cells, by index; -1 outside */
    long *target = malloc((size_t)n * sizeof *target);
    uint8_t *seen = calloc(ncell, 1);
    size_t cap = 4096, top = 0;
    uint32_t *stack = malloc(cap * sizeof *stack);
    if (!target || !seen || !stack) {
        free(target);
        free(seen);
        free(stack);
        return zm_error_set(err, ZM_ENOMEM, "connected water: out of memory");
    }
    int left = 0;
    for (int k = 0; k < n; k++) {
        int i, j;
        connected[k] = false;
        target[k] = -1;
        if (cell_of(m, lat_deg[k], lon_deg[k], &i, &j) == 0) {
            target[k] = (long)((size_t)i * nc + (size_t)j);
            left++;
        }
    }
    /* seen: 1 reached; 2 a target cell (marked before the fill) */
    for (int k = 0; k < n; k++)
        if (target[k] >= 0)
            seen[target[k]] |= 2;
    int rc = ZM_OK;
    size_t start = (size_t)i0 * nc + (size_t)j0;
    seen[start] |= 1;
    stack[top++] = (uint32_t)start;
    while (top > 0 && left > 0) {
        size_t c = stack[--top];
        if (seen[c] & 2) {
            for (int k = 0; k < n; k++)
                if (target[k] == (long)c && !connected[k]) {
                    connected[k] = true;
                    left--;
                }
        }
        int ci = (int)(c / nc), cj = (int)(c % nc);
        for (int di = -1; di <= 1; di++) {
            int i = ci + di;
            if (i < 0 || i >= m->nrows)
                continue;
            for (int dj = -1; dj <= 1; dj++) {
                int j = cj + dj;
                if (m->global)
                    j = (j + m->ncols) % m->ncols;
                else if (j < 0 || j >= m->ncols)
                    continue;
                size_t q = (size_t)i * nc + (size_t)j;
                if ((seen[q] & 1) || cell_status(m, i, j, safety_m) != ZM_GEO_WATER)
                    continue;
                seen[q] |= 1;
                if (top == cap) {
                    uint32_t *grown = realloc(stack, 2 * cap * sizeof *stack);
                    if (!grown) {
                        rc = zm_error_set(err, ZM_ENOMEM, "connected water: out of memory");
                        goto out;
                    }
                    stack = grown;
                    cap *= 2;
                }
                stack[top++] = (uint32_t)q;
            }
        }
    }
out:
    free(target);
    free(seen);
    free(stack);
    return rc;
}
