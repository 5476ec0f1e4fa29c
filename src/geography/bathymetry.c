/* Bathymetry from a user's ETOPO/GEBCO-style NetCDF grid: read a region by
 * hyperslab, then elevation (bilinear), depth checks for draught plus
 * under-keel clearance, at a point and along a geodesic.
 * SPDX-License-Identifier: MIT */
#include "zermelo/geography.h"

#include "../core/nc4_direct.h"

#include <ctype.h>
#include <geodesic.h>
#include <math.h>
#include <netcdf.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define DEG_M (6371008.8 * M_PI / 180.0) /* metres per degree on the mean sphere */

struct zm_bathymetry {
    double lat0, dlat; /* first row centre and spacing (ascending) */
    double lon0, dlon; /* first column centre and spacing (ascending) */
    int nlat, nlon;
    double lon_period_lo; /* longitudes are reduced to [lon_period_lo, +360) */
    float *z;             /* elevation, m, positive up; NaN = no data */
};

static int nc_fail(zm_error *err, int code, const char *path, const char *what, int st)
{
    return zm_error_set(err, code, "%s: %s: %s", path, what, nc_strerror(st));
}

/* Text attribute of a variable into buf ("" when absent). */
static void att_text(int nc, int var, const char *name, char *buf, size_t n)
{
    size_t len = 0;
    buf[0] = '\0';
    nc_type t;
    if (nc_inq_att(nc, var, name, &t, &len) != NC_NOERR || t != NC_CHAR || len + 1 > n)
        return;
    if (nc_get_att_text(nc, var, name, buf) != NC_NOERR)
        len = 0;
    buf[len] = '\0';
}

static double att_double(int nc, int var, const char *name, double dflt, bool *found)
{
    double v;
    size_t len;
    if (nc_inq_attlen(nc, var, name, &len) != NC_NOERR || len != 1 ||
        nc_get_att_double(nc, var, name, &v) != NC_NOERR) {
        if (found)
            *found = false;
        return dflt;
    }
    if (found)
        *found = true;
    return v;
}

/* 1 latitude, 2 longitude, 0 neither: the CF ways (units, standard_name,
 * axis) and the usual names. */
static int coord_kind(int nc, int var, const char *name)
{
    char u[64], sn[64], ax[8];
    att_text(nc, var, "units", u, sizeof u);
    att_text(nc, var, "standard_name", sn, sizeof sn);
    att_text(nc, var, "axis", ax, sizeof ax);
    if (!strcmp(sn, "latitude") || !strncasecmp(u, "degrees_north", 13) || !strcmp(ax, "Y") ||
        !strcasecmp(name, "lat") || !strcasecmp(name, "latitude"))
        return 1;
    if (!strcmp(sn, "longitude") || !strncasecmp(u, "degrees_east", 12) || !strcmp(ax, "X") ||
        !strcasecmp(name, "lon") || !strcasecmp(name, "longitude"))
        return 2;
    return 0;
}

/* Reads a 1-D coordinate and checks it is uniformly spaced. */
static int read_axis(int nc, int dim, const char *path, double **out, size_t *n, int *kind,
                     zm_error *err)
{
    char name[NC_MAX_NAME + 1];
    int st, var;
    if ((st = nc_inq_dim(nc, dim, name, n)) != NC_NOERR)
        return nc_fail(err, ZM_EPARSE, path, "dimension", st);
    if (nc_inq_varid(nc, name, &var) != NC_NOERR)
        return zm_error_set(err, ZM_EPARSE, "%s: dimension '%s' has no coordinate variable",
                            path, name);
    *kind = coord_kind(nc, var, name);
    double *a = malloc((*n ? *n : 1) * sizeof(double));
    if (!a)
        return zm_error_set(err, ZM_ENOMEM, "%s: no memory for coordinate '%s'", path, name);
    if ((st = nc_get_var_double(nc, var, a)) != NC_NOERR) {
        free(a);
        return nc_fail(err, ZM_EIO, path, name, st);
    }
    if (*n >= 2) {
        double d = (a[*n - 1] - a[0]) / (double)(*n - 1);
        for (size_t k = 1; k < *n; k++)
            if (!(fabs((a[k] - a[k - 1]) - d) <= 1e-6 * fabs(d) + 1e-9)) {
                free(a);
                return zm_error_set(err, ZM_EPARSE,
                                    "%s: coordinate '%s' is not uniformly spaced (step %zu)",
                                    path, name, k);
            }
    }
    *out = a;
    return ZM_OK;
}

static const char *const ZVARS[] = {"z",      "elevation", "Band1", "topo",
                                    "height", "depth",     "ROSE",  NULL};

static bool metres(const char *u)
{
    static const char *const ok[] = {"m", "meter", "meters", "metre", "metres", NULL};
    for (int k = 0; ok[k]; k++)
        if (!strcasecmp(u, ok[k]))
            return true;
    return false;
}

/* Index range [a, b] of the nodes covering [lo, hi] plus one node, for an
 * ascending axis x0 + k*dx, k in [0, n). False when they do not overlap. */
static bool node_range(double x0, double dx, size_t n, double lo, double hi, size_t *a, size_t *b)
{
    double fa = floor((lo - x0) / dx) - 1.0, fb = ceil((hi - x0) / dx) + 1.0;
    if (fb < 0.0 || fa > (double)(n - 1))
        return false;
    *a = fa < 0.0 ? 0 : (size_t)fa;
    *b = fb > (double)(n - 1) ? n - 1 : (size_t)fb;
    return true;
}

/* The elevation variable: var_name, or the first 2-D one of ZVARS. */
static int find_var(int nc, const char *path, const char *var_name, int *var, zm_error *err)
{
    *var = -1;
    int ndims = 0;
    if (var_name) {
        if (nc_inq_varid(nc, var_name, var) != NC_NOERR)
            return zm_error_set(err, ZM_EPARSE, "%s: no variable '%s'", path, var_name);
        return ZM_OK;
    }
    for (int k = 0; ZVARS[k] && *var < 0; k++) {
        int v;
        if (nc_inq_varid(nc, ZVARS[k], &v) == NC_NOERR &&
            nc_inq_varndims(nc, v, &ndims) == NC_NOERR && ndims == 2)
            *var = v;
    }
    if (*var < 0)
        return zm_error_set(err, ZM_EPARSE,
                            "%s: no 2-D elevation variable (z, elevation, Band1, topo, height, "
                            "depth, ROSE); name it explicitly",
                            path);
    return ZM_OK;
}

/* The box's longitudes lon_min..lon_max in the grid's own range: on a
 * global grid from its western edge lon_lo; on a regional one as given, or
 * shifted by a turn, whichever overlaps the grid (a box larger than the
 * grid is cut to it). */
static void box_lons(bool global, double lon_lo, double dlon, size_t nlo, double lon_min_deg,
                     double lon_max_deg, double *qlo_out, double *qhi_out)
{
    double qlo, qhi;
    if (global) {
        qlo = fmod(lon_min_deg - lon_lo, 360.0);
        if (qlo < 0.0)
            qlo += 360.0;
        qlo += lon_lo;
        qhi = qlo + (lon_max_deg - lon_min_deg);
    } else {
        double g0 = lon_lo, g1 = lon_lo + (double)nlo * dlon;
        qlo = lon_min_deg;
        qhi = lon_max_deg;
        for (int k = -1; k <= 1; k++) {
            double a = lon_min_deg + 360.0 * k, e = lon_max_deg + 360.0 * k;
            if (e > g0 && a < g1) {
                qlo = a;
                qhi = e;
                break;
            }
        }
    }
    *qlo_out = qlo;
    *qhi_out = qhi;
}

int zm_bathymetry_open(zm_bathymetry **out, const char *path, const char *var_name,
                       double lat_min_deg, double lat_max_deg, double lon_min_deg,
                       double lon_max_deg, zm_error *err)
{
    if (!out || !path)
        return zm_error_set(err, ZM_EINVAL, "bathymetry: out and path must not be NULL");
    *out = NULL;
    if (!(lat_min_deg >= -90.0 && lat_max_deg <= 90.0 && lat_min_deg <= lat_max_deg))
        return zm_error_set(err, ZM_EINVAL,
                            "bathymetry: latitude box must satisfy -90 <= lat_min <= lat_max <= "
                            "90, got %g..%g",
                            lat_min_deg, lat_max_deg);
    if (!isfinite(lon_min_deg) || !isfinite(lon_max_deg) || !(lon_max_deg >= lon_min_deg) ||
        lon_max_deg - lon_min_deg > 360.0)
        return zm_error_set(err, ZM_EINVAL,
                            "bathymetry: longitude box must satisfy 0 <= lon_max - lon_min <= 360, "
                            "got %g..%g",
                            lon_min_deg, lon_max_deg);
    int nc, st, rc = ZM_OK, var = -1;
    if ((st = nc_open(path, NC_NOWRITE, &nc)) != NC_NOERR)
        return nc_fail(err, ZM_EIO, path, "cannot open bathymetry file", st);
    int ndims = 0;
    if ((rc = find_var(nc, path, var_name, &var, err)) != ZM_OK) {
        nc_close(nc);
        return rc;
    }
    char vname[NC_MAX_NAME + 1];
    nc_inq_varname(nc, var, vname);
    int dims[NC_MAX_VAR_DIMS];
    nc_inq_varndims(nc, var, &ndims);
    if (ndims != 2) {
        nc_close(nc);
        return zm_error_set(err, ZM_EPARSE, "%s: variable '%s' has %d dimensions, expected 2", path,
                            vname, ndims);
    }
    nc_inq_vardimid(nc, var, dims);
    double *ax[2] = {NULL, NULL};
    size_t n[2];
    int kind[2];
    zm_bathymetry *b = NULL;
    double *buf = NULL;
    for (int k = 0; k < 2; k++)
        if ((rc = read_axis(nc, dims[k], path, &ax[k], &n[k], &kind[k], err)) != ZM_OK)
            goto done;
    int ilat = kind[0] == 1 ? 0 : kind[1] == 1 ? 1 : -1;
    int ilon = kind[0] == 2 ? 0 : kind[1] == 2 ? 1 : -1;
    if (ilat < 0 || ilon < 0 || ilat == ilon || n[0] < 1 || n[1] < 1) {
        rc = zm_error_set(err, ZM_EPARSE,
                          "%s: variable '%s' is not on a latitude-longitude grid", path, vname);
        goto done;
    }
    char units[64], positive[16];
    att_text(nc, var, "units", units, sizeof units);
    att_text(nc, var, "positive", positive, sizeof positive);
    if (!metres(units)) {
        rc = zm_error_set(err, ZM_EPARSE, "%s: variable '%s' has units '%s', expected metres",
                          path, vname, units);
        goto done;
    }
    double sign = !strcasecmp(positive, "down") ? -1.0 : 1.0;
    double scale = att_double(nc, var, "scale_factor", 1.0, NULL);
    double offset = att_double(nc, var, "add_offset", 0.0, NULL);
    bool has_fill, has_miss;
    double fill = att_double(nc, var, "_FillValue", 0.0, &has_fill);
    double miss = att_double(nc, var, "missing_value", 0.0, &has_miss);

    /* Axes as ascending x0 + k*dx; a descending one is flipped on read. */
    double *la = ax[ilat], *lo = ax[ilon];
    size_t nla = n[ilat], nlo = n[ilon];
    bool lat_desc = nla > 1 && la[1] < la[0], lon_desc = nlo > 1 && lo[1] < lo[0];
    double lat0 = lat_desc ? la[nla - 1] : la[0];
    double dlat = nla > 1 ? fabs(la[1] - la[0]) : 1.0;
    double lon0 = lon_desc ? lo[nlo - 1] : lo[0];
    double dlon = nlo > 1 ? fabs(lo[1] - lo[0]) : 1.0;
    double lon_lo = lon0 - 0.5 * dlon; /* grid's western edge */
    bool global = (double)nlo * dlon >= 360.0 - 1e-6;
    double qlo, qhi;
    box_lons(global, lon_lo, dlon, nlo, lon_min_deg, lon_max_deg, &qlo, &qhi);
    if (global && qhi > lon_lo + (double)nlo * dlon) {
        rc = zm_error_set(err, ZM_ERANGE,
                          "%s: box %g..%g crosses the grid's longitude seam at %g, not supported",
                          path, lon_min_deg, lon_max_deg, lon_lo);
        goto done;
    }
    size_t ia, ib, ja, jb;
    if (!node_range(lat0, dlat, nla, lat_min_deg, lat_max_deg, &ia, &ib) ||
        !node_range(lon0, dlon, nlo, qlo, qhi, &ja, &jb)) {
        rc = zm_error_set(err, ZM_ERANGE,
                          "%s: box %g..%g N, %g..%g E does not overlap the grid (%g..%g N, %g..%g "
                          "E)",
                          path, lat_min_deg, lat_max_deg, lon_min_deg, lon_max_deg, lat0,
                          lat0 + (double)(nla - 1) * dlat, lon0, lon0 + (double)(nlo - 1) * dlon);
        goto done;
    }
    size_t mla = ib - ia + 1, mlo = jb - ja + 1;
    b = calloc(1, sizeof *b);
    buf = malloc(mla * mlo * sizeof(double));
    if (b)
        b->z = malloc(mla * mlo * sizeof(float));
    if (!b || !buf || !b->z) {
        rc = zm_error_set(err, ZM_ENOMEM, "%s: no memory for %zu x %zu grid", path, mla, mlo);
        goto done;
    }
    /* File indices of the ascending window. */
    size_t fla = lat_desc ? nla - 1 - ib : ia, flo = lon_desc ? nlo - 1 - jb : ja;
    size_t start[2], count[2];
    start[ilat] = fla;
    count[ilat] = mla;
    start[ilon] = flo;
    count[ilon] = mlo;
    /* netCDF-4 tiles (ETOPO 2022, GEBCO) are chunked and deflated: their
     * chunks inflated on all cores where the layout allows, the same values
     * as netCDF's reading (nc4_direct.h) */
    int fmt = 0, direct_ok = 0;
    nc_inq_format(nc, &fmt);
    if (fmt == NC_FORMAT_NETCDF4 || fmt == NC_FORMAT_NETCDF4_CLASSIC) {
        zm_nc4_direct *d = zm_nc4_direct_open(path);
        direct_ok = zm_nc4_direct_read_double(d, vname, 2, n, start, count, buf);
        zm_nc4_direct_close(d);
    }
    if (!direct_ok && (st = nc_get_vara_double(nc, var, start, count, buf)) != NC_NOERR) {
        rc = nc_fail(err, ZM_EIO, path, vname, st);
        goto done;
    }
    for (size_t i = 0; i < mla; i++)
        for (size_t j = 0; j < mlo; j++) {
            size_t fi = lat_desc ? mla - 1 - i : i, fj = lon_desc ? mlo - 1 - j : j;
            size_t k = ilat == 0 ? fi * mlo + fj : fj * mla + fi;
            double raw = buf[k];
            double zv = (isnan(raw) || (has_fill && raw == fill) || (has_miss && raw == miss))
                            ? (double)NAN
                            : sign * (raw * scale + offset);
            b->z[i * mlo + j] = (float)zv;
        }
    b->lat0 = lat0 + (double)ia * dlat;
    b->dlat = dlat;
    b->lon0 = lon0 + (double)ja * dlon;
    b->dlon = dlon;
    b->nlat = (int)mla;
    b->nlon = (int)mlo;
    b->lon_period_lo = lon_lo;
done:
    free(buf);
    free(ax[0]);
    free(ax[1]);
    nc_close(nc);
    if (rc != ZM_OK) {
        zm_bathymetry_destroy(b);
        return rc;
    }
    *out = b;
    return ZM_OK;
}

void zm_bathymetry_destroy(zm_bathymetry *b)
{
    if (!b)
        return;
    free(b->z);
    free(b);
}

/* Position along one axis: lower node index and weight; false outside
 * [first - half, last + half] (edges take the nearest node's value). */
static bool axis_pos(double x, double x0, double dx, int n, int *i, double *t)
{
    double f = (x - x0) / dx;
    if (!(f >= -0.5 && f <= (double)n - 0.5))
        return false;
    if (n == 1) {
        *i = 0;
        *t = 0.0;
        return true;
    }
    if (f < 0.0)
        f = 0.0;
    if (f > (double)(n - 1))
        f = (double)(n - 1);
    int k = (int)floor(f);
    if (k > n - 2)
        k = n - 2;
    *i = k;
    *t = f - k;
    return true;
}

/* 0 with z, -1 outside, -2 missing data. */
static int elevation(const zm_bathymetry *b, double lat, double lon, double *z)
{
    if (!isfinite(lat) || !isfinite(lon))
        return -1;
    double l = fmod(lon - b->lon_period_lo, 360.0);
    if (l < 0.0)
        l += 360.0;
    l += b->lon_period_lo;
    int i, j;
    double t, u;
    if (!axis_pos(lat, b->lat0, b->dlat, b->nlat, &i, &t) ||
        !axis_pos(l, b->lon0, b->dlon, b->nlon, &j, &u))
        return -1;
    int i1 = b->nlat > 1 ? i + 1 : i, j1 = b->nlon > 1 ? j + 1 : j;
    size_t w = (size_t)b->nlon;
    double z00 = (double)b->z[(size_t)i * w + (size_t)j], z01 = (double)b->z[(size_t)i * w + (size_t)j1];
    double z10 = (double)b->z[(size_t)i1 * w + (size_t)j], z11 = (double)b->z[(size_t)i1 * w + (size_t)j1];
    /* bilinear interpolation on the cell of four nodes */
    double zz = (1 - t) * ((1 - u) * z00 + u * z01) + t * ((1 - u) * z10 + u * z11);
    if (isnan(zz))
        return -2;
    *z = zz;
    return 0;
}

int zm_bathymetry_elevation(const zm_bathymetry *b, double lat_deg, double lon_deg, double *z_m,
                            zm_error *err)
{
    if (!b || !z_m)
        return zm_error_set(err, ZM_EINVAL, "bathymetry: grid and z_m must not be NULL");
    int r = elevation(b, lat_deg, lon_deg, z_m);
    if (r == -1)
        return zm_error_set(err, ZM_ERANGE, "bathymetry: point (%g, %g) is outside the grid read",
                            lat_deg, lon_deg);
    if (r == -2)
        return zm_error_set(err, ZM_ERANGE, "bathymetry: no data at (%g, %g)", lat_deg, lon_deg);
    return ZM_OK;
}

zm_geo_status zm_bathymetry_check(const zm_bathymetry *b, double lat_deg, double lon_deg,
                                  double draught_m, double ukc_m)
{
    double z;
    if (!b || !(draught_m >= 0.0) || !(ukc_m >= 0.0) || elevation(b, lat_deg, lon_deg, &z))
        return ZM_GEO_OUTSIDE;
    return -z >= draught_m + ukc_m ? ZM_GEO_WATER : ZM_GEO_SHALLOW;
}

zm_geo_status zm_bathymetry_segment(const zm_bathymetry *b, double lat1_deg, double lon1_deg,
                                    double lat2_deg, double lon2_deg, double draught_m,
                                    double ukc_m, double *block_lat_deg, double *block_lon_deg)
{
    if (!b || !(fabs(lat1_deg) <= 90.0) || !(fabs(lat2_deg) <= 90.0) || !isfinite(lon1_deg) ||
        !isfinite(lon2_deg))
        return ZM_GEO_OUTSIDE;
    struct geod_geodesic g;
    geod_init(&g, 6378137.0, 1.0 / 298.257223563); /* WGS84 */
    struct geod_geodesicline line;
    geod_inverseline(&line, &g, lat1_deg, lon1_deg, lat2_deg, lon2_deg,
                     GEOD_LATITUDE | GEOD_LONGITUDE | GEOD_DISTANCE_IN);
    double maxlat = fabs(b->lat0) > fabs(b->lat0 + (b->nlat - 1) * b->dlat)
                        ? fabs(b->lat0)
                        : fabs(b->lat0 + (b->nlat - 1) * b->dlat);
    double ew = b->dlon * cos(fmin(maxlat, 89.0) * M_PI / 180.0);
    double step = 0.5 * DEG_M * (b->dlat < ew ? b->dlat : ew);
    int n = (int)ceil(line.s13 / step);
    if (n < 1)
        n = 1;
    for (int k = 0; k <= n; k++) {
        double la, lo;
        geod_position(&line, line.s13 * k / n, &la, &lo, NULL);
        zm_geo_status s = zm_bathymetry_check(b, la, lo, draught_m, ukc_m);
        if (s != ZM_GEO_WATER) {
            if (block_lat_deg)
                *block_lat_deg = la;
            if (block_lon_deg)
                *block_lon_deg = lo;
            return s;
        }
    }
    return ZM_GEO_WATER;
}
