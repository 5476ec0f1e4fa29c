/* Geography: geodesics on WGS84 (Karney's algorithms, PROJ's geodesic.h),
 * a raster land mask built from GSHHG, and a bathymetry grid. Knows nothing
 * of ships or forecasts. Latitude/longitude in degrees (as PROJ), distances
 * in metres, azimuths in radians clockwise from true north.
 * Layer: geography
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_GEOGRAPHY_H
#define ZERMELO_GEOGRAPHY_H

#include <stdbool.h>
#include <stddef.h>

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Geodesics (WGS84: a = 6378137 m, f = 1/298.257223563) -------------
 * All three accept any longitude (they are reduced internally) and latitudes
 * in [-90, 90]; NaN, infinite or out-of-range arguments give ZM_EINVAL with a
 * message naming the argument. Output pointers may be NULL when not wanted.
 * Azimuths are returned in [0, 2*pi); longitudes in [-180, 180). */

/* Inverse problem: the shortest geodesic from point 1 to point 2. Its length
 * s12_m (m), forward azimuth azi1_rad at point 1 and forward azimuth azi2_rad
 * at point 2 (the direction of travel on arrival). */
int zm_geo_inverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg,
                   double *s12_m, double *azi1_rad, double *azi2_rad, zm_error *err);

/* Direct problem: the point reached after s12_m metres (may be negative: the
 * other way) along the geodesic leaving point 1 at azimuth azi1_rad, and the
 * forward azimuth there. */
int zm_geo_direct(double lat1_deg, double lon1_deg, double azi1_rad, double s12_m,
                  double *lat2_deg, double *lon2_deg, double *azi2_rad, zm_error *err);

/* n >= 2 points equally spaced in distance along the shortest geodesic from
 * point 1 to point 2, endpoints included (lat_deg[0] = lat1, lat_deg[n-1] =
 * lat2). Caller-owned arrays of n doubles. Longitudes are unrolled so that
 * consecutive points never jump by 360 (they may leave [-180, 180)). */
int zm_geo_points(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg, int n,
                  double *lat_deg, double *lon_deg, zm_error *err);

/* Rhumb lines (loxodromes) on WGS84: the path of constant true course.
 * Inverse: the course azi12_rad in [0, 2*pi) and length s12_m from point 1
 * to point 2, the shorter way round in longitude. Points: n >= 2 points
 * equally spaced along it, endpoints included, longitudes unrolled as for
 * zm_geo_points. Points within 1e-9 deg of a pole are rejected (ZM_EINVAL:
 * the course is undefined there). */
int zm_rhumb_inverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg,
                     double *s12_m, double *azi12_rad, zm_error *err);
int zm_rhumb_points(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg, int n,
                    double *lat_deg, double *lon_deg, zm_error *err);

/* ---- Land mask ----------------------------------------------------------
 * A raster of the GSHHG coastline over a latitude-longitude box. Each cell
 * holds the GSHHG level at its centre: only level 0 (ocean) is navigable;
 * land (1), lakes (2), islands in lakes (3) and ponds (4) are all land for
 * routing. By default a cell that an ocean shoreline crosses is not navigable
 * either (see shore_cells_navigable). Antarctica uses GSHHG's ice front
 * (GMT's default); the full resolution 'f' needs gmt-gshhg-full, which the
 * project does not install.
 * Beside each water cell the mask keeps an estimate of its distance to the
 * coast (Euclidean distance transform on the local metric; see
 * zm_landmask_coast_distance). */

typedef struct zm_landmask zm_landmask;

/* Outcome of a point or segment query. */
typedef enum zm_geo_status {
    ZM_GEO_WATER = 0,      /* navigable sea, at least the asked distance from land */
    ZM_GEO_LAND = 1,       /* land, lake or anything else GSHHG puts above the sea */
    ZM_GEO_NEAR_COAST = 2, /* sea, but closer to land than the safety distance */
    ZM_GEO_SHALLOW = 3,    /* sea, but shallower than asked (bathymetry queries) */
    ZM_GEO_OUTSIDE = 4     /* outside the region the mask or grid covers: unknown */
} zm_geo_status;

/* Text of a status ("water", "land", "near coast", "shallow", "outside"). */
const char *zm_geo_status_name(zm_geo_status s);

typedef struct zm_landmask_opts {
    /* Region: lat_min < lat_max in [-90, 90]; lon_min < lon_max, any
     * longitudes with 0 < lon_max - lon_min <= 360 (e.g. 170..190 crosses the
     * antimeridian). The raster covers lat_min .. lat_min + nrows*cell and
     * lon_min .. lon_min + ncols*cell, whole cells rounded up. */
    double lat_min_deg, lat_max_deg, lon_min_deg, lon_max_deg;
    double cell_deg; /* raster cell size, (0, 10] degrees */
    /* GSHHG resolution 'c', 'l', 'i', 'h' or 'f' (if gmt-gshhg-full is
     * installed), or 0 for automatic: the coarsest whose nominal accuracy
     * (c 25 km, l 5 km, i 1 km, h 0.2 km) is at most half the cell's
     * north-south size, falling back to coarser files that are installed. */
    char resolution;
    /* false (default): a cell crossed by an ocean shoreline is not
     * navigable even when its centre is at sea, so that islands, spits and
     * channels narrower than a cell err on the side of land. true: cells are
     * classified by their centre only (as GMT's grdlandmask does). */
    bool shore_cells_navigable;
    const char *gshhg_dir;  /* NULL: ZM_GSHHG_DEFAULT_DIR */
    const char *cache_path; /* NULL, or a file: reused when it matches the
                             * options and the GSHHG file, else (re)written */
} zm_landmask_opts;

#define ZM_GSHHG_DEFAULT_DIR "/usr/share/gmt-gshhg"

/* Builds (or loads from opts->cache_path) the mask. *out is owned by the
 * caller (zm_landmask_destroy). Warnings (resolution fallback, cache not
 * written) go to warn, which may be NULL. Errors: ZM_EINVAL (bad region,
 * cell or resolution letter), ZM_ERANGE (raster over ZM_LANDMASK_MAX_CELLS),
 * ZM_EIO (GSHHG file missing or unreadable), ZM_EPARSE (not a GSHHG binned
 * file), ZM_ENOMEM. */
#define ZM_LANDMASK_MAX_CELLS 50000000L /* ~5 bytes a cell kept, 8 more while building */
int zm_landmask_create(zm_landmask **out, const zm_landmask_opts *opts, zm_warnings *warn,
                       zm_error *err);
void zm_landmask_destroy(zm_landmask *m); /* NULL: nothing */

/* Facts about a built mask. */
typedef struct zm_landmask_info {
    char resolution;         /* GSHHG resolution used */
    double lat0_deg, lon0_deg; /* south-west corner of the raster */
    double cell_deg;
    int nrows, ncols;
    int bins_used;           /* GSHHG bins rasterised */
    int bins_inconsistent;   /* bins whose west-edge walk did not end on the
                              * north-west corner's level (decoder self-check) */
    double build_s;          /* wall time to build (or load) the mask */
    bool from_cache;
} zm_landmask_info;
void zm_landmask_get_info(const zm_landmask *m, zm_landmask_info *info);

/* Point queries, O(1). classify: ZM_GEO_OUTSIDE outside the raster (or NaN
 * input), ZM_GEO_LAND, ZM_GEO_NEAR_COAST when the cell's coast distance is
 * below safety_m, else ZM_GEO_WATER. is_water is classify(...,0) == WATER:
 * a point outside the mask is not known to be water. */
zm_geo_status zm_landmask_classify(const zm_landmask *m, double lat_deg, double lon_deg,
                                   double safety_m);
bool zm_landmask_is_water(const zm_landmask *m, double lat_deg, double lon_deg);

/* GSHHG level at the centre of the point's cell: 0 ocean, 1 land, 2 lake,
 * 3 island in a lake, 4 pond on such an island (a level-0 cell may still be
 * non-navigable as a shore cell); ZM_ERANGE outside the mask or for NaN. */
int zm_landmask_level(const zm_landmask *m, double lat_deg, double lon_deg);

/* Estimated distance (m) from the point's cell to the coast: the geodesic-
 * free local-metric distance from the cell centre to the centre of the
 * nearest land cell, less half the smaller cell side, floored at 0; its error
 * is about one cell. 0 on land, INFINITY when the raster holds no land at
 * all. ZM_ERANGE outside the mask. */
int zm_landmask_coast_distance(const zm_landmask *m, double lat_deg, double lon_deg,
                               double *dist_m, zm_error *err);

/* Does the shortest geodesic from point 1 to point 2 stay in water at least
 * safety_m (>= 0) from the coast? The geodesic is cut into chords short enough
 * that the chord in latitude-longitude lies within a tenth of a cell of it,
 * and every raster cell each chord touches is checked (a supercover walk).
 * The walk costs a few microseconds per 100 cells crossed; a segment whose
 * first cell lies farther from the coast than the segment can reach (with
 * margins for the distance field's metric) is water without it, the walk's
 * verdict.
 * Returns ZM_GEO_WATER, or the status of the first offending cell from point
 * 1 (LAND, NEAR_COAST or OUTSIDE), whose centre is put in *block_lat_deg,
 * *block_lon_deg when those are non-NULL. NaN input gives ZM_GEO_OUTSIDE. */
zm_geo_status zm_landmask_segment(const zm_landmask *m, double lat1_deg, double lon1_deg,
                                  double lat2_deg, double lon2_deg, double safety_m,
                                  double *block_lat_deg, double *block_lon_deg);

/* Nearest navigable point, for snapping a port or destination on land to the
 * sea: the centre of the nearest water cell whose coast distance is at least
 * safety_m, searched within max_dist_m. A point already satisfying that is
 * returned unchanged with *dist_m = 0. *dist_m is the geodesic distance to
 * the returned point. Errors: ZM_EINVAL (NaN, negative distances), ZM_ERANGE
 * (point outside the mask, or no such cell within max_dist_m). */
int zm_landmask_nearest_water(const zm_landmask *m, double lat_deg, double lon_deg,
                              double safety_m, double max_dist_m, double *water_lat_deg,
                              double *water_lon_deg, double *dist_m, zm_error *err);

/* Which of n points lie in the same body of navigable water as point 0: a
 * flood fill (8-connected, so that no diagonal passage the router might take
 * is cut) over the cells whose status is ZM_GEO_WATER at safety_m, from
 * point 0's cell, stopping once every point's cell is reached. connected[k]
 * (caller-owned, n entries) is true when point k's cell was reached;
 * connected[0] is true. The test is necessary, not sufficient, for a route
 * at a coarser grid: water joined only by a channel narrower than the
 * router's edges is "connected" here. Cost: one byte and up to four more
 * per water cell reached, a few ms per million cells. Errors: ZM_EINVAL
 * (NULL, n < 1, negative safety), ZM_ERANGE (point 0 outside the mask or
 * not navigable), ZM_ENOMEM. A point outside the mask is not connected. */
int zm_landmask_connected(const zm_landmask *m, double safety_m, int n, const double *lat_deg,
                          const double *lon_deg, bool *connected, zm_error *err);

/* ---- Bathymetry ---------------------------------------------------------
 * A 2-D elevation grid from a CF NetCDF file (ETOPO 2022 `z`, GEBCO
 * `elevation`, ...): z positive up in metres (a variable with positive="down"
 * is negated), read only over the requested region (plus one cell). */

typedef struct zm_bathymetry zm_bathymetry;

/* Opens path and reads variable var (NULL: the first of z, elevation, Band1,
 * topo, height, depth, ROSE found with 2 dimensions) over the part of the box
 * the grid covers, plus one node each side. Longitudes are shifted by 360 to
 * match the grid; a box across a global grid's longitude seam is refused.
 * Latitude and longitude may be stored in either order and direction; the
 * axes must be uniformly spaced; units must be metres; scale_factor,
 * add_offset, _FillValue and missing_value are honoured.
 * Errors: ZM_EIO, ZM_EPARSE (no such variable, not lat-lon, non-uniform
 * axis, units not metres), ZM_ERANGE (box and grid do not overlap, or box
 * across the seam), ZM_EINVAL, ZM_ENOMEM. */
int zm_bathymetry_open(zm_bathymetry **out, const char *path, const char *var,
                       double lat_min_deg, double lat_max_deg, double lon_min_deg,
                       double lon_max_deg, zm_error *err);
void zm_bathymetry_destroy(zm_bathymetry *b); /* NULL: nothing */

/* Elevation z (m, positive up; negative = below sea level) bilinear between
 * the four surrounding grid nodes. Between the outermost node centres and
 * the box edge the nearest edge value is used. ZM_ERANGE outside the read
 * region or when a surrounding node is missing (_FillValue). */
int zm_bathymetry_elevation(const zm_bathymetry *b, double lat_deg, double lon_deg, double *z_m,
                            zm_error *err);

/* Is the water deep enough for a ship of draught_m with ukc_m under-keel
 * clearance: depth = -z >= draught_m + ukc_m? ZM_GEO_WATER if so,
 * ZM_GEO_SHALLOW if not (including z >= 0: dry in the grid), ZM_GEO_OUTSIDE
 * outside the grid, at missing data, or for NaN/negative input. */
zm_geo_status zm_bathymetry_check(const zm_bathymetry *b, double lat_deg, double lon_deg,
                                  double draught_m, double ukc_m);

/* The same along the shortest geodesic between two points, sampled at most
 * half a grid spacing apart; the first offending sample's position goes to
 * *block_lat_deg, *block_lon_deg when non-NULL. */
zm_geo_status zm_bathymetry_segment(const zm_bathymetry *b, double lat1_deg, double lon1_deg,
                                    double lat2_deg, double lon2_deg, double draught_m,
                                    double ukc_m, double *block_lat_deg, double *block_lon_deg);

#ifdef __cplusplus
}
#endif
#endif
