/* The shortest navigable path between two points at sea: geodesic segments
 * between turning points that keep a safety distance from the land of a
 * zm_landmask. What a voyage planner calls the great-circle route when the
 * great circle itself crosses land. Knows nothing of ships or weather.
 * Layer: geography
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SEAPATH_H
#define ZERMELO_SEAPATH_H

#include "zermelo/error.h"
#include "zermelo/geography.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Method (src/geography/seapath.c):
 * 1. Both endpoints must be water at least safety_m from the coast
 *    (zm_landmask_classify). If the direct geodesic passes
 *    (zm_landmask_segment), it is the answer: 2 points.
 * 2. Reachability: a 4-connected flood fill over the mask's cells that are
 *    water at safety_m, from the departure's cell, within the region. If it
 *    does not reach the destination's cell, the destination is enclosed
 *    (ZM_ENOTATTAINABLE), found in milliseconds without any search.
 * 3. A* by distance (heuristic: the geodesic to the destination, which no
 *    path can beat, so the grid path is the grid's shortest) on a
 *    latitude-longitude grid whose nodes include both endpoints, with 16
 *    directions; a node is usable when its mask cell was reached by the fill,
 *    an edge when zm_landmask_segment passes it (edges far from any coast,
 *    by the mask's coast-distance field, are passed without the walk; every
 *    edge of the path found is walked afterwards). The grid covers the
 *    geodesic's bounding box plus a margin, doubled while no path is found
 *    until it covers the region; then the spacing is halved, down to twice
 *    the mask's cell.
 * 4. String pulling: from each turning point, the furthest later grid node
 *    the geodesic reaches clear of land becomes the next turning point.
 * 5. Each turning point is moved (pattern search, steps from half the grid
 *    spacing down to a quarter of a mask cell) while that shortens the path
 *    and both its segments stay clear; a turning point whose neighbours see
 *    each other is dropped.
 * Steps 1, 4 and 5 ask more than safety_m away from the endpoints (within
 * 4 cell diagonals of them, safety_m only): safety_m plus 1.05 cell
 * diagonals, so that the shorter legs a route cuts a segment into, whose
 * raster walks may touch a neighbouring cell, pass at safety_m too.
 * Every segment of the result passes zm_landmask_segment at safety_m, and
 * length_m <= pulled_m <= grid_m.
 * Limits: the answer is a local optimum near the grid path: it is the
 * shortest path of the grid path's homotopy class (the same side of every
 * island) to within about a mask cell per turning point, but a passage the
 * grid cannot see (narrower than about two grid spacings where the coarse
 * grid found a path round) is not taken. The mask's resolution bounds
 * everything: a shore cell is land (zm_landmask_opts), so channels narrower
 * than a few cells plus twice the safety distance are closed. Cost: grows
 * with the area the A* explores, i.e. with the detour; the demo voyage
 * (Land's End to New York round Newfoundland, mask cell 0.05 deg) takes
 * about 0.07 s. */

typedef struct zm_seapath_opts {
    double safety_m; /* distance to keep from the coast (>= 0), as zm_landmask_segment */
    double grid_deg; /* first search grid spacing; 0: automatic, the larger of four mask
                      * cells and 1/200 of the geodesic's extent, at most 0.25 deg */
    /* optional region the path must stay in (lat_min < lat_max, lon_min < lon_max,
     * longitudes as the mask's); all four 0: the whole mask */
    double lat_min_deg, lat_max_deg, lon_min_deg, lon_max_deg;
} zm_seapath_opts;

typedef struct zm_seapath {
    int n;                     /* points, endpoints included (>= 2) */
    double *lat_deg, *lon_deg; /* owned (zm_seapath_free); longitudes unrolled from the
                                * departure, so consecutive points never jump by 360 */
    double length_m;           /* sum of the geodesic segments */
    double geodesic_m;         /* the direct geodesic between the endpoints */
    double grid_m;             /* the A* grid path (0 when the geodesic was clear) */
    double pulled_m;           /* after string pulling, before moving turning points */
    double grid_used_deg;      /* spacing of the grid that found the path (0: direct) */
    long expansions;           /* A* nodes expanded, over all grids tried */
    double wall_s;
} zm_seapath;

/* Finds the path from (lat1, lon1) to (lat2, lon2). *out is filled (free it
 * with zm_seapath_free, also on error: then it is empty). Errors:
 * ZM_EINVAL (NULL mask, NaN, negative safety, bad region), ZM_ERANGE (an
 * endpoint outside the mask or region, or on land or nearer the coast than
 * safety_m: the message names which and its position), ZM_ENOTATTAINABLE
 * (no water path at safety_m joins them in the region: enclosed; or, rarely,
 * the raster connects them only through passages narrower than the finest
 * grid), ZM_ENOMEM. */
int zm_seapath_find(const zm_landmask *m, double lat1_deg, double lon1_deg, double lat2_deg,
                    double lon2_deg, const zm_seapath_opts *opts, zm_seapath *out,
                    zm_error *err);
void zm_seapath_free(zm_seapath *p); /* NULL or empty: nothing */

#ifdef __cplusplus
}
#endif
#endif
