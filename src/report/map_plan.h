/* Maps (internal to the report layer): the plan of one map, made in the
 * caller's process (region, page layout, route polylines, ship positions,
 * title) and drawn by GMT in the child (map_draw.c); the Mercator helpers
 * and the field's sampling (map_field.c).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_MAP_PLAN_H
#define ZERMELO_MAP_PLAN_H

#include "zermelo/draw.h"

/* Images are laid out at this resolution (a PDF is the same page). */
#define ZM_MAP_DPI 150.0

/* The Hs colour scale: fixed, so that frames compare (0..ZM_MAP_HS_MAX_M in
 * bands of 1 m; above it the last colour). */
#define ZM_MAP_HS_MAX_M 12

/* One route as drawn: its polyline (legs densified, longitudes unrolled
 * onto the map's branch) and the ship's position at the frame's time. */
typedef struct zm_map_line {
    int n;
    double *lat_deg, *lon_deg; /* n points */
    int *leg_first;            /* nlegs + 1: leg w's points are leg_first[w] .. leg_first[w+1] */
    unsigned rgb;
    char label[128];
    int has_ship;
    double ship_lat_deg, ship_lon_deg;
    /* its label shared with another line (zm_draw_route.label): one legend
     * entry for them all (the first's colour), drawn thinner and beneath
     * the lines of their own label; first_of_group: this line has it */
    int grouped, first_of_group;
} zm_map_line;

typedef struct zm_map_plan {
    const zm_map_request *rq;
    double t_s; /* the frame's time (NaN: none) */
    zm_map_layout lay;
    double scale; /* sizes relative to a 1200 px image */
    int nlines;
    zm_map_line *lines;
    char title[512];
    char coast_res;    /* GSHHG resolution: 'l', 'i' or 'h' */
    int legend_corner; /* 0 TL, 1 TR, 2 BL, 3 BR */
} zm_map_plan;

/* ---- map.c -------------------------------------------------------------- */

/* A longitude moved by whole turns to lie within 180 deg of ref. */
double zm_map_lon_near(double lon_deg, double ref_deg);

/* ---- map_field.c -------------------------------------------------------- */

/* The isometric latitude psi (rad) of geodetic latitude lat_deg on the
 * WGS-84 ellipsoid: Mercator's y = a psi (Snyder 1987 eq. 7-7). */
double zm_map_psi(double lat_deg);
/* Its inverse: the latitude [deg] of isometric latitude psi (Snyder 1987
 * eq. 7-9, iterated). */
double zm_map_lat_of_psi(double psi);

/* In the child: the Hs grid of the frame (sampled from the forecast over
 * the region) written to GMT grid file `name`; *drawn 0 when the forecast
 * has no Hs. */
int zm_map_write_hs_grid(void *api, const zm_map_plan *p, const char *name, int *drawn,
                         zm_error *err);

/* In the child: arrows of role_u/role_v (wind or current) on a decimated
 * grid of the map as rows lon, lat, azimuth [deg], length [inch] in text
 * file `name`, lengths `inch_per_mps` times the speed; speeds below
 * min_mps are left out. *n the number of arrows. */
int zm_map_write_arrows(const zm_map_plan *p, int role_u, int role_v, double inch_per_mps,
                        double min_mps, double offset, const char *name, int *n, zm_error *err);

/* ---- map_draw.c --------------------------------------------------------- */

/* The child's drawing function (zm_gmt_draw_fn) of a zm_map_plan. */
int zm_map_draw(void *api, void *user, zm_error *err);

#endif
