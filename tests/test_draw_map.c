/* Tests of the maps (draw.h: zm_draw_map, zm_draw_map_frames,
 * zm_draw_route_colour): the images are valid PNG/PDF of the stated size,
 * the map frame lies where the layout says, a route's colour is found at
 * the pixels of its legs (placed by the test's own ellipsoidal Mercator)
 * and not where it does not go, the ship at its position at the frame's
 * time, the Hs field in its colour, across the antimeridian; frames, and
 * the errors that must leave no file.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "zermelo/draw.h"
#include "helpers.h"
#include "support/png_read.h"

/* 2026-01-02T00:00:00Z (Python calendar.timegm((2026, 1, 2, 0, 0, 0))):
 * inside test_field's time axis (2026-01-01T00Z + 10 days). */
#define T0 1767312000.0
#define HOUR 3600.0

/* The colours draw.h names (zm_draw_route_colour's contract). */
#define RED 0xd62728u  /* "minimum time" */
#define BLUE 0x1f77b4u /* "great circle" */

/* ------------------------------------------------------------ fixture */

/* A leg from (la0, lo0) to (la1, lo1) over [t0, t1]; the distance is not
 * needed by the map (it measures the leg itself when it is 0). */
static zm_leg leg(double la0, double lo0, double la1, double lo1, double t0, double t1)
{
    zm_leg g;
    memset(&g, 0, sizeof g);
    g.lat_start_deg = la0;
    g.lon_start_deg = lo0;
    g.lat_end_deg = la1;
    g.lon_end_deg = lo1;
    g.t_start_s = t0;
    g.t_end_s = t1;
    return g;
}

static zm_voyage voyage(const char *name, int n, const zm_leg *legs)
{
    zm_voyage v;
    memset(&v, 0, sizeof v);
    snprintf(v.name, sizeof v.name, "%s", name);
    v.nlegs = n;
    v.legs = malloc((size_t)n * sizeof *v.legs);
    cr_assert(v.legs);
    memcpy(v.legs, legs, (size_t)n * sizeof *legs);
    v.t_depart_s = legs[0].t_start_s;
    v.t_arrive_s = legs[n - 1].t_end_s;
    return v;
}

/* In the North Atlantic: "minimum time" up the meridian 40 W from W1 (30 N)
 * to W2 (50 N) in 48 h, waiting there 24 h, then to W3 (50 N, 10 W) in
 * 24 h; "great circle" from W1 to W3 in 96 h. A meridian is a geodesic,
 * so every point of the first leg is known without a geodesic solver. */
static zm_voyage atlantic_min_time(void)
{
    zm_leg g[2] = {leg(30, -40, 50, -40, T0, T0 + 48 * HOUR),
                   leg(50, -40, 50, -10, T0 + 72 * HOUR, T0 + 96 * HOUR)};
    g[1].wait_s = 24 * HOUR;
    return voyage("minimum time", 2, g);
}

static zm_voyage atlantic_great_circle(void)
{
    zm_leg g = leg(30, -40, 50, -10, T0, T0 + 96 * HOUR);
    return voyage("great circle", 1, &g);
}

/* A forecast of Hs 2.5 m west of 34 W and 8.5 m from 33 W eastwards (a
 * linear ramp between, on test_field's 1 deg grid), no current, and a
 * uniform wind of wind_east_mps blowing to the east where it is not 0. */
static zm_forecast *two_seas_forecast(double wind_east_mps)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    zm_field f = test_field(ZM_ROLE_HS);
    for (int t = 0; t < 2; t++)
        for (int i = 0; i < 46; i++)
            for (int j = 0; j < 91; j++)
                f.data[(t * 46 + i) * 91 + j] = -80 + j <= -34 ? 2.5f : 8.5f;
    cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    if (wind_east_mps != 0) {
        add_uniform_field(fc, ZM_ROLE_WIND_U, wind_east_mps);
        add_uniform_field(fc, ZM_ROLE_WIND_V, 0);
    }
    return fc;
}

/* Pixels within the map frame of colour rgb (per channel within tol). */
static int count_in_frame(const zt_png *png, const zm_map_layout *L, unsigned rgb, int tol)
{
    int n = 0;
    for (int y = (int)L->frame_top_px + 2; y < (int)(L->frame_top_px + L->frame_height_px) - 2; y++)
        for (int x = (int)L->frame_left_px + 2; x < (int)(L->frame_left_px + L->frame_width_px) - 2;
             x++)
            n += zt_png_count_near(png, x, y, 0, rgb, tol);
    return n;
}

/* ---------------------------------------------- the test's own Mercator */

/* Ellipsoidal Mercator, Snyder, J. P. (1987), Map Projections - A Working
 * Manual, USGS Professional Paper 1395, eq. (7-6) x = a lambda and (7-7)
 * y = a ln[tan(pi/4 + phi/2) ((1 - e sin phi)/(1 + e sin phi))^(e/2)] on
 * WGS-84 (f = 1/298.257223563, NIMA TR8350.2 Table 3.1): GMT's -JM on its
 * default ellipsoid (checked against `gmt mapproject -JM` to 1e-10 of the
 * map's height). Written here independently of the library's. */
static double merc_y(double lat_deg)
{
    double f = 1 / 298.257223563, e = sqrt(f * (2 - f)), phi = lat_deg * M_PI / 180;
    return log(tan(M_PI / 4 + phi / 2) * pow((1 - e * sin(phi)) / (1 + e * sin(phi)), e / 2));
}

/* The pixel of (lat, lon) on the layout: pixel (i, j) covers [i, i+1) x
 * [j, j+1) of the layout's coordinates. */
static void pixel_of(const zm_map_layout *L, double lat, double lon, int *x, int *y)
{
    double fx = (lon - L->lon_min_deg) / (L->lon_max_deg - L->lon_min_deg);
    double fy =
        (merc_y(L->lat_max_deg) - merc_y(lat)) / (merc_y(L->lat_max_deg) - merc_y(L->lat_min_deg));
    *x = (int)floor(L->frame_left_px + fx * L->frame_width_px);
    *y = (int)floor(L->frame_top_px + fy * L->frame_height_px);
}

/* Pixels of colour rgb (per channel within tol) in the square of
 * half-side r around (lat, lon). */
static int count_at(const zt_png *png, const zm_map_layout *L, double lat, double lon, int r,
                    unsigned rgb, int tol)
{
    int x, y;
    pixel_of(L, lat, lon, &x, &y);
    return zt_png_count_near(png, x, y, r, rgb, tol);
}

static void read_png(const char *path, zt_png *png)
{
    char why[256];
    cr_assert_eq(zt_png_read(path, png, why, (int)sizeof why), 0, "%s", why);
}

/* Tolerances of the colour checks. A route is a 2 pt line (4.2 px at
 * 150 dpi) over a 4 pt white casing; Ghostscript antialiases only its
 * edges, so the pixels at its centre have the exact colour: 3 of the 25
 * pixels within 2 px of a point on it, within 30 per channel, are asked
 * (GMT places it to a fraction of a pixel; the test's positions are exact).
 * The ship is a disc of 0.14 in (21 px across): the 13 x 13 pixels within
 * 6 px of its centre are all inside it, while a line through that square
 * covers at most 4.2 sqrt(2) x 13 < 80 of them. */
#define LINE_R 2
#define LINE_MIN 3
#define TOL 30
#define SHIP_R 6
#define SHIP_MIN 150
#define LINE_MAX_IN_SHIP_SQUARE 100

/* The ship marker of colour rgb is centred within 1 px of (lat, lon). */
static void assert_ship_at(const zt_png *png, const zm_map_layout *L, double lat, double lon,
                           unsigned rgb, const char *what)
{
    int n = count_at(png, L, lat, lon, SHIP_R, rgb, TOL);
    cr_assert_geq(n, SHIP_MIN, "%s: %d pixels of the ship's colour around (%g, %g)", what, n, lat,
                  lon);
}

/* ---------------------------------------------------------------- tests */

Test(draw_map, route_colours)
{
    /* draw.h: the named routes' colours, the same on every picture */
    cr_assert_eq(zm_draw_route_colour("minimum time", 0), RED);
    cr_assert_eq(zm_draw_route_colour("minimum time", 5), RED);
    cr_assert_eq(zm_draw_route_colour("minimum fuel", 1), 0x2ca02cu);
    cr_assert_eq(zm_draw_route_colour("great circle", 2), BLUE);
    cr_assert_eq(zm_draw_route_colour("sailed", 3), 0x000000u);
    unsigned seen[6] = {RED,
                        0x2ca02cu,
                        BLUE,
                        zm_draw_route_colour("great circle, same arrival", 0),
                        zm_draw_route_colour("rhumb line", 0),
                        0};
    /* any other name: the index-th of a fixed palette, distinct from the
     * named ones and from each other over its length */
    for (int i = 0; i < 8; i++) {
        unsigned c = zm_draw_route_colour("a route of mine", i);
        cr_assert_eq(c, zm_draw_route_colour(NULL, i), "the palette depends on the index only");
        for (int k = 0; k < 6; k++)
            cr_assert_neq(c, seen[k], "palette colour %d is a named route's", i);
        for (int j = 0; j < i; j++)
            cr_assert_neq(c, zm_draw_route_colour("x", j), "palette %d repeats %d", i, j);
    }
    cr_assert_eq(zm_draw_route_colour("x", 8), zm_draw_route_colour("x", 0), "it cycles");
}

/* One map of the Atlantic fixture at T0 + 24 h over the two-seas forecast,
 * as a PNG of 1200 px: size, region, frame, routes, ship, field. */
Test(draw_map, routes_ship_and_field_where_the_projection_puts_them)
{
    char dir[256], path[300];
    temp_dir_make(dir, sizeof dir, "map");
    snprintf(path, sizeof path, "%s/map.png", dir);
    zm_voyage gc = atlantic_great_circle(), mt = atlantic_min_time();
    /* the red route last: drawn on top where the two meet (at W1) */
    zm_draw_route routes[2] = {{&gc, NULL, 0}, {&mt, NULL, 0}};
    zm_map_point pts[3] = {{30, -40, ZM_MARK_DEPARTURE, "W1"},
                           {50, -40, ZM_MARK_WAYPOINT, "W2"},
                           {50, -10, ZM_MARK_DESTINATION, "W3"}};
    zm_forecast *fc = two_seas_forecast(0);
    zm_map_request rq = {0};
    rq.nroutes = 2;
    rq.routes = routes;
    rq.forecast = fc;
    rq.t_s = T0 + 24 * HOUR;
    rq.npoints = 3;
    rq.points = pts;
    rq.title = "Test voyage";
    zm_map_layout L;
    zm_error err = {0};
    cr_assert_eq(zm_draw_map(&rq, path, &L, &err), ZM_OK, "%s", err.msg);
    zt_png png;
    read_png(path, &png);
    /* the size: 1200 px by default (draw.h), the layout's height */
    cr_assert_eq(png.width, 1200);
    cr_assert_eq(L.width_px, 1200);
    cr_assert_eq(png.height, L.height_px);
    /* the region: the routes' extent with a margin of a tenth of it, at
     * least 2 deg (draw.h). Longitudes 40..10 W: 30 deg, so 3 deg. The
     * latitudes run from 30 N to the top of the geodesic along 50 N from
     * 40 to 10 W, about 50.97 N (Clairaut: tan(lat max) = tan 50 / cos 15
     * deg on the sphere), so the margin m is a tenth of 21 deg: the
     * extent's top is 30 + 10 m and lies within 0.1 deg of 50.97. (The map
     * is 0.93 as tall as wide: not widened.) */
    cr_assert_float_eq(L.lon_min_deg, -43.0, 1e-9);
    cr_assert_float_eq(L.lon_max_deg, -7.0, 1e-9);
    double m = 30 - L.lat_min_deg, top_lat = 30 + 10 * m;
    cr_assert(fabs(top_lat - 50.97) < 0.1, "the extent's top %g", top_lat);
    cr_assert_float_eq(L.lat_max_deg, top_lat + m, 1e-9);
    /* the frame's aspect is the projection's (Snyder eq. 7-6, 7-7), to a
     * pixel's rounding of the page */
    double aspect = (merc_y(L.lat_max_deg) - merc_y(L.lat_min_deg)) /
                    ((L.lon_max_deg - L.lon_min_deg) * M_PI / 180);
    cr_assert_float_eq(L.frame_height_px / L.frame_width_px, aspect, 1e-6);
    /* the frame's line (1 pt, 2 px, black) is on the layout's frame edge */
    int mid_y = (int)(L.frame_top_px + L.frame_height_px / 2);
    int left = (int)floor(L.frame_left_px), top = (int)floor(L.frame_top_px);
    cr_assert_geq(zt_png_count_near(&png, left, mid_y, 0, 0x000000, 80), 1, "left edge");
    cr_assert_eq(zt_png_count_near(&png, left + 5, mid_y, 0, 0x000000, 80), 0, "inside");
    cr_assert_eq(zt_png_count_near(&png, left - 5, mid_y, 0, 0x000000, 80), 0, "outside");
    int mid_x = (int)(L.frame_left_px + L.frame_width_px / 2);
    cr_assert_geq(zt_png_count_near(&png, mid_x, top, 0, 0x000000, 80), 1, "top edge");
    /* the red route on its meridian leg (every point of it on 40 W) */
    for (double lat = 33; lat <= 47.5; lat += 2.5) {
        if (fabs(lat - 40) < 2)
            continue; /* the ship is there */
        int n = count_at(&png, &L, lat, -40, LINE_R, RED, TOL);
        cr_assert_geq(n, LINE_MIN, "red at (%g N, 40 W): %d pixels", lat, n);
    }
    /* the blue route at the great circle's midpoint (40.9586 N, 27.2703 W:
     * spherical slerp of the endpoints; the ellipsoid's geodesic lies
     * within 0.1 deg, 3 px, of it, so the square is widened to 6 px) */
    cr_assert_geq(count_at(&png, &L, 40.9586, -27.2703, 6, BLUE, TOL), LINE_MIN);
    /* neither route where they do not go: 36 N 20 W is 20 deg east of the
     * meridian and 13 deg east of the great circle (at 33.6 W there) */
    cr_assert_eq(count_at(&png, &L, 36, -20, 8, RED, 60), 0);
    cr_assert_eq(count_at(&png, &L, 36, -20, 8, BLUE, 60), 0);
    /* the ships at T0 + 24 h: red half way up its first leg, i.e. at half
     * its meridian arc: 39.99 N (the arc's radius of curvature grows 0.44 %
     * from 30 to 50 N, moving the half-way point 0.011 deg, 0.6 px, south
     * of 40 N: within the disc's margin); blue a quarter along its leg at
     * about 35.65 N, 34.07 W (slerp), not at the red's place */
    assert_ship_at(&png, &L, 40.0, -40, RED, "red ship half way up the meridian leg");
    cr_assert_lt(count_at(&png, &L, 45, -40, SHIP_R, RED, TOL), LINE_MAX_IN_SHIP_SQUARE,
                 "no red disc elsewhere on the leg");
    cr_assert_geq(count_at(&png, &L, 35.6461, -34.0721, 3, BLUE, TOL), 40, "blue ship");
    /* the Hs field in the scale's colours (map_draw.c's fixed 1 m bands:
     * 2-3 m 0xb3d3ec, 8-9 m 0xf9a36c; a design choice, stated there), away
     * from routes and marks; tolerance 6 for Ghostscript's rounding */
    int west = count_at(&png, &L, 44, -38, 4, 0xb3d3ec, 6),
        east = count_at(&png, &L, 36, -25, 4, 0xf9a36c, 6);
    cr_assert_eq(west, 81, "Hs 2.5 m at 44 N 38 W: %d of 81 pixels", west);
    cr_assert_eq(east, 81, "Hs 8.5 m at 36 N 25 W: %d of 81 pixels", east);
    int nw = count_in_frame(&png, &L, 0x303030, 12);
    /* no wind, no arrows: only the antialiased edges of the black
     * outlines pass near their grey (115 pixels when this was written,
     * against some 5300 of arrows on the smaller frames below) */
    cr_assert_lt(nw, 500, "no wind, yet %d pixels of the arrows' grey", nw);
    zt_png_free(&png);
    zm_forecast_destroy(fc);
    zm_voyage_free(&gc);
    zm_voyage_free(&mt);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* The antimeridian: a route along the equator from 170 E to 170 W, then
 * north along 170 W; the region runs past 180 (to 192 E). No forecast, but
 * a time: the sea in one colour, the ship half way along the first leg. */
/* Many routes of one legend text (an ensemble's 51 member optima): one
 * entry, drawn thinner beneath a route of its own text (draw.h). The red
 * route and the first grouped one share the meridian 40 W from 30 to 50 N;
 * the grouped one comes later in the list, so that without the rule it
 * would be drawn over the red: at 40 N the red is on top: 7 of the 9
 * pixels within 1 px of the track red (its 4.2 px line covers them all, to
 * GMT's half-pixel placement; the 2.5 px slate line over it would leave at
 * most the 3 of one edge column). The grouped routes fan out
 * east to 30 W, each in the light slate; at 45 N on the last (30 W) the
 * slate is there (its 1.2 pt line is 2.5 px wide: 1 pixel within 2 px). */
Test(draw_map, grouped_routes_one_legend_entry_beneath)
{
    char dir[256], path[300];
    temp_dir_make(dir, sizeof dir, "map");
    snprintf(path, sizeof path, "%s/many.png", dir);
    enum { NM = 51 };
    const unsigned slate = 0x8e9fb3u;
    zm_voyage v[NM + 1];
    zm_draw_route routes[NM + 1];
    zm_leg g = leg(30, -40, 50, -40, T0, T0 + 48 * HOUR);
    v[0] = voyage("recommended", 1, &g);
    routes[0] = (zm_draw_route){&v[0], NULL, RED};
    for (int k = 0; k < NM; k++) {
        char name[32];
        snprintf(name, sizeof name, "member %d", k + 1);
        double lon = -40 + 10.0 * k / (NM - 1);
        g = leg(30, lon, 50, lon, T0, T0 + 48 * HOUR);
        v[k + 1] = voyage(name, 1, &g);
        routes[k + 1] = (zm_draw_route){&v[k + 1], "member optima (51)", slate};
    }
    zm_map_request rq = {0};
    rq.nroutes = NM + 1;
    rq.routes = routes;
    rq.t_s = NAN;
    zm_map_layout L;
    zm_error err = {0};
    cr_assert_eq(zm_draw_map(&rq, path, &L, &err), ZM_OK, "%s", err.msg);
    zt_png png;
    read_png(path, &png);
    cr_assert_geq(count_at(&png, &L, 40, -40, 1, RED, TOL), 7,
                  "the red route is not on top of the grouped one at 40 N 40 W");
    cr_assert_geq(count_at(&png, &L, 45, -30, LINE_R, slate, TOL), 1,
                  "the last grouped route is not drawn at 45 N 30 W");
    zt_png_free(&png);
    for (int k = 0; k <= NM; k++)
        zm_voyage_free(&v[k]);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

Test(draw_map, across_the_antimeridian)
{
    char dir[256], path[300];
    temp_dir_make(dir, sizeof dir, "map");
    snprintf(path, sizeof path, "%s/pacific.png", dir);
    zm_leg g[2] = {leg(0, 170, 0, -170, T0, T0 + 60 * HOUR),
                   leg(0, -170, 10, -170, T0 + 60 * HOUR, T0 + 90 * HOUR)};
    zm_voyage v = voyage("minimum time", 2, g);
    zm_draw_route r = {&v, "across 180", 0};
    zm_map_request rq = {0};
    rq.nroutes = 1;
    rq.routes = &r;
    rq.t_s = T0 + 30 * HOUR;
    rq.width_px = 800;
    zm_map_layout L;
    zm_error err = {0};
    cr_assert_eq(zm_draw_map(&rq, path, &L, &err), ZM_OK, "%s", err.msg);
    /* extent 0..10 N, 170..190 E; margins max(2, a tenth) = 2 deg */
    cr_assert_float_eq(L.lon_min_deg, 168.0, 1e-9);
    cr_assert_float_eq(L.lon_max_deg, 192.0, 1e-9);
    cr_assert_float_eq(L.lat_min_deg, -2.0, 1e-9);
    cr_assert_float_eq(L.lat_max_deg, 12.0, 1e-9);
    zt_png png;
    read_png(path, &png);
    cr_assert_eq(png.width, 800);
    cr_assert_eq(png.height, L.height_px);
    /* the equator is a geodesic: the route lies on it at 175 E and 175 W
     * (drawn at 185 E), and on the meridian 170 W (190 E) at 5 N; half way
     * in time along the first leg is half way in distance, at 180: the
     * ship there (a disc 14 px across at 800 px: the 7 x 7 pixels within
     * 3 px of its centre inside it) */
    const double lon[2] = {175, 185};
    for (int i = 0; i < 2; i++)
        cr_assert_geq(count_at(&png, &L, 0, lon[i], LINE_R, RED, TOL), LINE_MIN, "lon %g", lon[i]);
    cr_assert_eq(count_at(&png, &L, 0, 180, 3, RED, TOL), 49, "the ship at 0 N 180");
    cr_assert_geq(count_at(&png, &L, 5, 190, LINE_R, RED, TOL), LINE_MIN);
    cr_assert_eq(count_at(&png, &L, 8, 178, 8, RED, 60), 0, "not where it does not go");
    zt_png_free(&png);
    zm_voyage_free(&v);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* The bytes of a file (NUL-terminated for searching; the caller frees). */
static char *file_bytes(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    cr_assert(f, "%s", path);
    cr_assert_eq(fseek(f, 0, SEEK_END), 0);
    long len = ftell(f);
    cr_assert(len > 0, "%s is empty", path);
    rewind(f);
    char *b = malloc((size_t)len + 1);
    cr_assert(b);
    *n = fread(b, 1, (size_t)len, f);
    fclose(f);
    cr_assert_eq(*n, (size_t)len);
    b[*n] = 0;
    return b;
}

/* The two files hold the same bytes. */
static int same_bytes(const char *a, const char *b)
{
    size_t na, nb;
    char *x = file_bytes(a, &na), *y = file_bytes(b, &nb);
    int same = na == nb && memcmp(x, y, na) == 0;
    free(x);
    free(y);
    return same;
}

/* The page size of a PDF: "/MediaBox [0 0 W H]" [pt] (ISO 32000-1 sec.
 * 7.7.3.3), the first in the file (a single page). */
static void pdf_media_box(const char *path, double *w, double *h)
{
    size_t n;
    char *b = file_bytes(path, &n);
    const char *m = NULL;
    for (size_t i = 0; i + 9 <= n && !m; i++)
        if (memcmp(b + i, "/MediaBox", 9) == 0)
            m = b + i;
    cr_assert(m, "%s has no /MediaBox", path);
    double x0, y0;
    cr_assert_eq(sscanf(m, "/MediaBox [%lf %lf %lf %lf", &x0, &y0, w, h), 4);
    free(b);
}

/* A PDF: valid, of the PNG's size at 150 dpi (draw.h), and the same bytes
 * when drawn again (Ghostscript dated by SOURCE_DATE_EPOCH). Its route runs
 * up a meridian: the region, 4 deg wide, is widened to a map 5:4 tall. */
Test(draw_map, pdf_of_the_same_size_and_deterministic)
{
    char dir[256], a[300], b[300];
    temp_dir_make(dir, sizeof dir, "map");
    snprintf(a, sizeof a, "%s/a.pdf", dir);
    snprintf(b, sizeof b, "%s/b.PDF", dir);
    zm_leg g = leg(30, -40, 50, -40, T0, T0 + 48 * HOUR);
    zm_voyage mt = voyage("minimum time", 1, &g);
    zm_draw_route r = {&mt, NULL, 0};
    zm_map_request rq = {0};
    rq.nroutes = 1;
    rq.routes = &r;
    rq.t_s = NAN;
    rq.width_px = 900;
    zm_map_layout L;
    zm_error err = {0};
    cr_assert_eq(zm_draw_map(&rq, a, &L, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_draw_map(&rq, b, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert(zt_pdf_looks_valid(a));
    /* extent 30..50 N, 40 W; margins 2 deg; widened about 40 W until the
     * projection's height is 5:4 of its width (Snyder eq. 7-6, 7-7) */
    cr_assert_float_eq(L.lat_min_deg, 28.0, 1e-9);
    cr_assert_float_eq(L.lat_max_deg, 52.0, 1e-9);
    cr_assert_float_eq(0.5 * (L.lon_min_deg + L.lon_max_deg), -40.0, 1e-9);
    double aspect = (merc_y(52) - merc_y(28)) / ((L.lon_max_deg - L.lon_min_deg) * M_PI / 180);
    cr_assert_float_eq(aspect, 1.25, 1e-9);
    cr_assert_float_eq(L.frame_height_px / L.frame_width_px, 1.25, 1e-9);
    double w, h;
    pdf_media_box(a, &w, &h);
    /* 72 pt per inch at 150 px per inch; the page is whole pixels */
    cr_assert_float_eq(w, 900 * 72.0 / 150, 0.01);
    cr_assert_float_eq(h, L.height_px * 72.0 / 150, 0.01);
    cr_assert(same_bytes(a, b), "the same map drawn twice gives other bytes");
    zm_voyage_free(&mt);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

typedef struct progress_log {
    int calls;
    double last;
    int ordered;
} progress_log;

static void on_progress(void *user, const char *what, double fraction)
{
    progress_log *p = user;
    if (fraction <= p->last || !what)
        p->ordered = 0;
    p->last = fraction;
    p->calls++;
}

/* Three frames on two children: before the departure (the ship at W1),
 * waiting at W2, after the arrival (at W3); each a PNG of 600 px over one
 * region; the first the same bytes as zm_draw_map's at its time. */
Test(draw_map, frames)
{
    char dir[256], fmt[300], one[300], path[320];
    temp_dir_make(dir, sizeof dir, "map");
    snprintf(fmt, sizeof fmt, "%s/frame-%%02d.png", dir);
    snprintf(one, sizeof one, "%s/one.png", dir);
    zm_voyage gc = atlantic_great_circle(), mt = atlantic_min_time();
    zm_draw_route routes[2] = {{&gc, NULL, 0}, {&mt, NULL, 0}};
    zm_forecast *fc = two_seas_forecast(15);
    zm_map_request rq = {0};
    rq.nroutes = 2;
    rq.routes = routes;
    rq.forecast = fc;
    rq.width_px = 600;
    double t0 = T0 - 12 * HOUR, step = 72 * HOUR; /* T0 - 12 h, T0 + 60 h, T0 + 132 h */
    progress_log log = {0, 0, 1};
    zm_error err = {0};
    cr_assert_eq(zm_draw_map_frames(&rq, t0, step, 3, fmt, 2, on_progress, &log, &err), ZM_OK, "%s",
                 err.msg);
    cr_assert_eq(log.calls, 3);
    cr_assert(log.ordered, "progress increases");
    cr_assert_float_eq(log.last, 1.0, 1e-12);
    cr_assert_eq(count_entries(dir), 3, "three frames, nothing else");
    rq.t_s = t0;
    zm_map_layout L;
    cr_assert_eq(zm_draw_map(&rq, one, &L, &err), ZM_OK, "%s", err.msg);
    const double lat[3] = {30, 50, 50}, lon[3] = {-40, -40, -10};
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/frame-%02d.png", dir, i);
        zt_png png;
        read_png(path, &png);
        cr_assert_eq(png.width, 600);
        cr_assert_eq(png.height, L.height_px, "every frame over the one region");
        /* at 600 px the disc is 10.5 px across: the 5 x 5 pixels within 2
         * px of its centre are inside it */
        int n = count_at(&png, &L, lat[i], lon[i], 2, RED, TOL);
        cr_assert_eq(n, 25, "frame %d: the red ship at (%g, %g): %d of 25", i, lat[i], lon[i], n);
        /* the wind (15 m/s everywhere) as arrows in their dark grey
         * (map_draw.c's 0x303030) over the frame: at 600 px about 18 x 16
         * arrows, 13 px long and 0.7 pt wide with their heads, 5300 pixels
         * when this was written; asked: half of that */
        int nw = count_in_frame(&png, &L, 0x303030, 12);
        cr_assert_gt(nw, 2500, "frame %d: %d pixels of wind arrows", i, nw);
        zt_png_free(&png);
    }
    snprintf(path, sizeof path, "%s/frame-00.png", dir);
    cr_assert(same_bytes(path, one), "frame 0 is zm_draw_map's picture at t0");
    zm_forecast_destroy(fc);
    zm_voyage_free(&gc);
    zm_voyage_free(&mt);
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* Errors before anything is drawn, none leaving a file. */
Test(draw_map, errors_leave_no_file)
{
    char dir[256], path[400];
    temp_dir_make(dir, sizeof dir, "map");
    zm_voyage mt = atlantic_min_time();
    zm_draw_route r = {&mt, NULL, 0};
    zm_map_request rq = {0};
    rq.nroutes = 1;
    rq.routes = &r;
    rq.t_s = NAN;
    zm_error err = {0};
    snprintf(path, sizeof path, "%s/map.jpg", dir);
    cr_assert_eq(zm_draw_map(&rq, path, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "map.jpg"), "%s", err.msg);
    snprintf(path, sizeof path, "%s/no-such-dir/map.png", dir);
    cr_assert_eq(zm_draw_map(&rq, path, NULL, &err), ZM_EIO);
    cr_assert(strstr(err.msg, "no-such-dir"), "%s", err.msg);
    snprintf(path, sizeof path, "%s/frame-%%d.png", dir);
    cr_assert_eq(zm_draw_map_frames(&rq, T0, HOUR, 0, path, 1, NULL, NULL, &err), ZM_EINVAL);
    snprintf(path, sizeof path, "%s/frame.png", dir);
    cr_assert_eq(zm_draw_map_frames(&rq, T0, HOUR, 2, path, 1, NULL, NULL, &err), ZM_EINVAL,
                 "a format without %%d");
    snprintf(path, sizeof path, "%s/frame-%%d-%%s.png", dir);
    cr_assert_eq(zm_draw_map_frames(&rq, T0, HOUR, 2, path, 1, NULL, NULL, &err), ZM_EINVAL,
                 "a format with another conversion");
    snprintf(path, sizeof path, "%s/no-such-dir/frame-%%d.png", dir);
    cr_assert_eq(zm_draw_map_frames(&rq, T0, HOUR, 2, path, 1, NULL, NULL, &err), ZM_EIO);
    /* an empty request: no routes, no points, no region */
    zm_map_request empty = {0};
    empty.t_s = NAN;
    snprintf(path, sizeof path, "%s/empty.png", dir);
    cr_assert_eq(zm_draw_map(&empty, path, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "nothing to draw"), "%s", err.msg);
    /* a route without legs; a region that is not one; a mark that is not
     * one of draw.h's; a width out of range */
    zm_voyage none;
    memset(&none, 0, sizeof none);
    zm_draw_route rn = {&none, NULL, 0};
    zm_map_request bad = rq;
    bad.routes = &rn;
    cr_assert_eq(zm_draw_map(&bad, path, NULL, &err), ZM_EINVAL);
    bad = rq;
    bad.lat_min_deg = 50;
    bad.lat_max_deg = 40;
    bad.lon_min_deg = -40;
    bad.lon_max_deg = -20;
    cr_assert_eq(zm_draw_map(&bad, path, NULL, &err), ZM_EINVAL);
    zm_map_point odd = {45, -30, (zm_map_mark)9, "no such mark"};
    bad = rq;
    bad.npoints = 1;
    bad.points = &odd;
    cr_assert_eq(zm_draw_map(&bad, path, NULL, &err), ZM_EINVAL);
    bad = rq;
    bad.width_px = 50;
    cr_assert_eq(zm_draw_map(&bad, path, NULL, &err), ZM_EINVAL);
    cr_assert_eq(count_entries(dir), 0, "no file, partial or temporary, is left");
    zm_voyage_free(&mt);
    cr_assert_eq(temp_dir_remove(dir), 0);
}
