/* Tests of the geography layer: geodesics against Karney's published
 * examples, the GSHHG land mask on places whose geography is not in doubt,
 * segment and snapping queries against brute force, and ETOPO 2022 depths
 * against values read by hand with ncdump.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "zermelo/geography.h"

#include "../src/geography/landmask_internal.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define DATA ZM_SOURCE_DIR "/../shared/data/"
#define GSHHG_L ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_l.nc"
#define GSHHG_H ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_h.nc"

/* ---- Geodesics ---------------------------------------------------------- */

/* Karney, "Algorithms for geodesics", J. Geodesy 87 (2013), Table 2: WGS84
 * direct problem phi1 = 40, alpha1 = 30 deg, s12 = 10 000 km gives
 * phi2 = 41.79331020506, lambda12 = 137.84490004377, alpha2 = 149.09016931807
 * deg. The table prints 11 decimals; geodesic.h is accurate to ~15 nm, so
 * 1e-10 deg (~10 um) is the table's own rounding. */
Test(geo_geodesic, karney_table2_direct)
{
    double lat2, lon2, azi2;
    cr_assert_eq(zm_geo_direct(40.0, 0.0, 30.0 * DEG, 10e6, &lat2, &lon2, &azi2, NULL), ZM_OK);
    cr_assert(fabs(lat2 - 41.79331020506) < 1e-10, "lat2 %.12f", lat2);
    cr_assert(fabs(lon2 - 137.84490004377) < 1e-10, "lon2 %.12f", lon2);
    cr_assert(fabs(azi2 / DEG - 149.09016931807) < 1e-10, "azi2 %.12f", azi2 / DEG);
}

/* Karney (2013) Table 5, nearly antipodal inverse problem: phi1 = -30,
 * phi2 = 29.9, lambda12 = 179.8 deg gives alpha1 = 161.890524 deg (6 decimals
 * as quoted) and s12 = 19 989 832.827610 m (to the micrometre). */
Test(geo_geodesic, karney_table5_inverse)
{
    double s, a1, a2;
    cr_assert_eq(zm_geo_inverse(-30.0, 0.0, 29.9, 179.8, &s, &a1, &a2, NULL), ZM_OK);
    cr_assert(fabs(s - 19989832.827610) < 1e-5, "s12 %.6f", s); /* table to 1e-6 m */
    cr_assert(fabs(a1 / DEG - 161.890524) < 1e-6, "azi1 %.9f", a1 / DEG);
    cr_assert(a1 >= 0.0 && a1 < 2.0 * PI && a2 >= 0.0 && a2 < 2.0 * PI);
}

/* Direct(inverse(p1, p2)) returns p2, and the reverse geodesic has the same
 * length, for short, long, antimeridian and near-polar pairs. Tolerances:
 * geodesic.h round trips to ~1e-9 deg / 1e-6 m (Karney 2013, sec. 9). */
Test(geo_geodesic, round_trip)
{
    const double p[][4] = {{51.0, 1.5, 50.95, 1.85},    {40.6, -73.8, 51.6, -0.5},
                           {10.0, 170.0, 12.0, -170.0}, {-33.9, 18.4, 35.9, -5.6},
                           {89.5, 0.0, 88.0, 120.0},    {0.0, 0.0, 0.0, 90.0}};
    for (size_t k = 0; k < sizeof p / sizeof p[0]; k++) {
        double s, a1, a2, la, lo, az, sb;
        cr_assert_eq(zm_geo_inverse(p[k][0], p[k][1], p[k][2], p[k][3], &s, &a1, &a2, NULL), ZM_OK);
        cr_assert_eq(zm_geo_direct(p[k][0], p[k][1], a1, s, &la, &lo, &az, NULL), ZM_OK);
        double dlon = fmod(lo - p[k][3] + 540.0, 360.0) - 180.0;
        cr_assert(fabs(la - p[k][2]) < 1e-9 && fabs(dlon) < 1e-9, "pair %zu: %.12f %.12f", k, la,
                  lo);
        cr_assert(fabs(remainder(az - a2, 2.0 * PI)) < 1e-9, "pair %zu azi2", k);
        cr_assert(lo >= -180.0 && lo < 180.0);
        cr_assert_eq(zm_geo_inverse(p[k][2], p[k][3], p[k][0], p[k][1], &sb, NULL, NULL, NULL),
                     ZM_OK);
        cr_assert(fabs(s - sb) < 1e-6, "pair %zu: %.9f vs %.9f", k, s, sb);
    }
}

/* Points along a geodesic: endpoints exact, equal spacing (each step's own
 * inverse distance equals s12/(n-1) to 1e-6 m), and longitudes unrolled
 * across the antimeridian (monotone, no 360 jump). */
Test(geo_geodesic, points_along)
{
    enum { N = 9 };
    double la[N], lo[N], s;
    cr_assert_eq(zm_geo_points(10.0, 170.0, 12.0, -170.0, N, la, lo, NULL), ZM_OK);
    cr_assert_eq(zm_geo_inverse(10.0, 170.0, 12.0, -170.0, &s, NULL, NULL, NULL), ZM_OK);
    cr_assert(la[0] == 10.0 && lo[0] == 170.0 && la[N - 1] == 12.0);
    cr_assert(fabs(lo[N - 1] - 190.0) < 1e-9, "unrolled lon2 %.12f", lo[N - 1]);
    for (int k = 1; k < N; k++) {
        double d;
        cr_assert(lo[k] > lo[k - 1]);
        cr_assert_eq(zm_geo_inverse(la[k - 1], lo[k - 1], la[k], lo[k], &d, NULL, NULL, NULL),
                     ZM_OK);
        cr_assert(fabs(d - s / (N - 1)) < 1e-6, "step %d: %.9f vs %.9f", k, d, s / (N - 1));
    }
}

Test(geo_geodesic, bad_input)
{
    zm_error err = {0};
    double s;
    cr_assert_eq(zm_geo_inverse(91.0, 0.0, 0.0, 0.0, &s, NULL, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "lat1") != NULL, "%s", err.msg);
    cr_assert_eq(zm_geo_inverse(0.0, 0.0, 0.0, NAN, &s, NULL, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "lon2") != NULL, "%s", err.msg);
    cr_assert_eq(zm_geo_direct(0.0, 0.0, 0.0, INFINITY, NULL, NULL, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "s12") != NULL, "%s", err.msg);
    double a[1], b[1];
    cr_assert_eq(zm_geo_points(0.0, 0.0, 1.0, 1.0, 1, a, b, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "number of points") != NULL, "%s", err.msg);
}

/* ---- Land mask ---------------------------------------------------------- */

static zm_landmask *mask(double lat0, double lat1, double lon0, double lon1, double cell, char res)
{
    if (access(GSHHG_L, R_OK) != 0 || (res == 'h' && access(GSHHG_H, R_OK) != 0))
        cr_skip_test("GSHHG not installed in %s (Debian gmt-gshhg-low/-high)",
                     ZM_GSHHG_DEFAULT_DIR);
    zm_landmask_opts o = {.lat_min_deg = lat0,
                          .lat_max_deg = lat1,
                          .lon_min_deg = lon0,
                          .lon_max_deg = lon1,
                          .cell_deg = cell,
                          .resolution = res};
    zm_landmask *m = NULL;
    zm_error err = {0};
    int rc = zm_landmask_create(&m, &o, NULL, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    zm_landmask_info in;
    zm_landmask_get_info(m, &in);
    /* Decoder self-check: walking each bin's west edge from its south-west
     * corner must end on the north-west corner's level. */
    cr_assert_eq(in.bins_inconsistent, 0, "%d of %d bins inconsistent", in.bins_inconsistent,
                 in.bins_used);
    return m;
}

typedef struct place {
    const char *name;
    double lat, lon;
    int level; /* GSHHG level expected */
} place;

/* Places chosen by hand from charts and maps, each at least ~2 km from any
 * shore of the feature so that the 0.005 deg raster and GSHHG 'h' (0.2 km)
 * cannot disagree about them. */
static void check_places(const zm_landmask *m, const place *p, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        int lev = zm_landmask_level(m, p[k].lat, p[k].lon);
        cr_assert_eq(lev, p[k].level, "%s (%g, %g): level %d, expected %d", p[k].name, p[k].lat,
                     p[k].lon, lev, p[k].level);
        cr_assert_eq(zm_landmask_is_water(m, p[k].lat, p[k].lon), p[k].level == 0, "%s", p[k].name);
    }
}

Test(geo_landmask, dover_strait_points)
{
    zm_landmask *m = mask(50.5, 51.5, 0.5, 2.5, 0.005, 'h');
    const place p[] = {
        {"Strait of Dover, mid-channel", 51.0, 1.5, 0}, {"Dover town", 51.13, 1.31, 1},
        {"Calais, inland of the port", 50.93, 1.87, 1}, {"Canterbury", 51.28, 1.08, 1},
        {"Boulogne hinterland", 50.70, 1.75, 1},        {"Channel off Dungeness", 50.80, 1.10, 0},
    };
    check_places(m, p, sizeof p / sizeof p[0]);
    zm_landmask_destroy(m);
}

Test(geo_landmask, gibraltar_brittany_ocean_interior)
{
    zm_landmask *m = mask(35.5, 50.5, -12.0, 12.0, 0.01, 'h');
    const place p[] = {
        {"Strait of Gibraltar", 35.97, -5.6, 0},
        {"Rock of Gibraltar", 36.135, -5.347, 1},
        {"Tangier hinterland (Morocco)", 35.70, -5.80, 1},
        {"Finistere inland (Brittany)", 48.40, -4.00, 1},
        {"Iroise Sea west of Ouessant", 48.40, -5.50, 0},
        {"Bay of Biscay", 46.00, -5.00, 0},
        {"Ouessant (island)", 48.458, -5.08, 1},
        {"Corsica (island)", 42.15, 9.10, 1},
        {"Mallorca (island)", 39.60, 2.95, 1},
        {"Massif Central (interior)", 45.00, 3.00, 1},
        {"Western Mediterranean", 40.00, 5.00, 0},
        {"Lake Geneva (lake)", 46.45, 6.50, 2},
        {"Lake Constance (lake)", 47.60, 9.40, 2},
    };
    check_places(m, p, sizeof p / sizeof p[0]);
    zm_landmask_destroy(m);
}

/* Lakes, islands in lakes and an inland sea: none of it is sea for routing. */
Test(geo_landmask, lakes_are_land_for_routing)
{
    zm_landmask *m = mask(35.0, 50.0, -90.0, 55.0, 0.05, 'l');
    const place p[] = {
        {"Lake Huron", 44.80, -82.30, 2},
        {"Manitoulin Island (island in Lake Huron)", 45.75, -82.10, 3},
        {"Caspian Sea (a lake in GSHHG)", 42.00, 50.50, 2},
        {"Black Sea (connected to the ocean)", 43.00, 34.00, 0},
        {"North Atlantic", 40.00, -40.00, 0},
    };
    check_places(m, p, sizeof p / sizeof p[0]);
    cr_assert_eq(zm_landmask_classify(m, 42.0, 50.5, 0.0), ZM_GEO_LAND);
    cr_assert_eq(zm_landmask_classify(m, 60.0, 0.0, 0.0), ZM_GEO_OUTSIDE);
    cr_assert_eq(zm_landmask_classify(m, NAN, 0.0, 0.0), ZM_GEO_OUTSIDE);
    cr_assert_eq(zm_landmask_level(m, 60.0, 0.0), ZM_ERANGE);
    zm_landmask_destroy(m);
}

/* The same place through longitudes shifted by 360 and masks built on
 * either side of the antimeridian agree cell for cell (Fiji: Viti Levu's
 * interior, 17.8 S 178.0 E, is land). */
Test(geo_landmask, antimeridian)
{
    zm_landmask *a = mask(-20.0, -15.0, 175.0, 185.0, 0.02, 'i');
    zm_landmask *b = mask(-20.0, -15.0, -185.0, -175.0, 0.02, 'i');
    cr_assert_eq(zm_landmask_level(a, -17.8, 178.0), 1);
    cr_assert_eq(zm_landmask_level(a, -17.8, 178.0 - 360.0), 1);
    int n = 0;
    for (double la = -19.99; la < -15.0; la += 0.037)
        for (double lo = 175.01; lo < 185.0; lo += 0.041) {
            int x = zm_landmask_level(a, la, lo), y = zm_landmask_level(b, la, lo - 360.0);
            cr_assert_eq(x, y, "(%g, %g): %d vs %d", la, lo, x, y);
            n += x != 0;
        }
    cr_assert(n > 100, "only %d land samples", n); /* Fiji's islands are in the box */
    zm_landmask_destroy(a);
    zm_landmask_destroy(b);
}

/* Segments in the Strait of Dover (33.3 km wide between South Foreland and
 * Cap Gris-Nez, the commonly quoted figure, e.g. Wikipedia "Strait of
 * Dover"): along the strait from off Dungeness to off Calais stays
 * in water and keeps more than 5 km from both coasts, but not 20 km. Across
 * Finistere it meets land. */
Test(geo_landmask, segments)
{
    zm_landmask *m = mask(47.0, 52.0, -7.0, 3.0, 0.005, 'h');
    double bl, bo;
    cr_assert_eq(zm_landmask_segment(m, 50.85, 1.25, 51.15, 1.75, 0.0, NULL, NULL), ZM_GEO_WATER);
    cr_assert_eq(zm_landmask_segment(m, 51.15, 1.75, 50.85, 1.25, 5000.0, NULL, NULL),
                 ZM_GEO_WATER);
    cr_assert_eq(zm_landmask_segment(m, 50.85, 1.25, 51.15, 1.75, 20000.0, &bl, &bo),
                 ZM_GEO_NEAR_COAST);
    cr_assert(zm_landmask_classify(m, bl, bo, 20000.0) == ZM_GEO_NEAR_COAST);
    /* Dover to Calais, quay to quay: starts on land. */
    cr_assert_eq(zm_landmask_segment(m, 51.13, 1.31, 50.93, 1.87, 0.0, NULL, NULL), ZM_GEO_LAND);
    /* Across the Brittany peninsula from the Iroise Sea to off Roscoff. */
    cr_assert_eq(zm_landmask_segment(m, 48.0, -5.0, 49.0, -3.5, 0.0, &bl, &bo), ZM_GEO_LAND);
    cr_assert(bl > 48.0 && bl < 49.0 && bo > -5.0 && bo < -3.5, "blocked at (%g, %g)", bl, bo);
    cr_assert_eq(zm_landmask_classify(m, bl, bo, 0.0), ZM_GEO_LAND);
    /* Around it, by sea: Iroise Sea to west of Ouessant to off Roscoff. */
    cr_assert_eq(zm_landmask_segment(m, 48.0, -5.0, 48.6, -5.6, 0.0, NULL, NULL), ZM_GEO_WATER);
    cr_assert_eq(zm_landmask_segment(m, 48.6, -5.6, 49.0, -3.5, 0.0, NULL, NULL), ZM_GEO_WATER);
    cr_assert_eq(zm_landmask_segment(m, 51.0, 1.5, 53.0, 2.5, 0.0, NULL, NULL), ZM_GEO_OUTSIDE);
    zm_landmask_destroy(m);
}

/* Oracle: the raster walk against dense sampling of the same geodesic (every
 * 1/20 cell). Whenever a sample falls on land the walk must not report
 * water; a walk reporting water means every sample is water. */
Test(geo_landmask, segment_walk_vs_dense_sampling)
{
    zm_landmask *m = mask(50.5, 51.5, 0.5, 2.5, 0.005, 'h');
    unsigned seed = 12345u;
    int blocked = 0;
    for (int k = 0; k < 150; k++) {
        double r[4];
        for (int q = 0; q < 4; q++) {
            seed = seed * 1103515245u + 12345u;
            r[q] = (double)((seed >> 8) & 0xffff) / 65536.0;
        }
        double la1 = 50.55 + 0.9 * r[0], lo1 = 0.55 + 1.9 * r[1];
        double la2 = 50.55 + 0.9 * r[2], lo2 = 0.55 + 1.9 * r[3];
        enum { N = 4000 };
        static double la[N], lo[N];
        cr_assert_eq(zm_geo_points(la1, lo1, la2, lo2, N, la, lo, NULL), ZM_OK);
        bool dense_water = true;
        for (int i = 0; i < N && dense_water; i++)
            dense_water = zm_landmask_is_water(m, la[i], lo[i]);
        zm_geo_status s = zm_landmask_segment(m, la1, lo1, la2, lo2, 0.0, NULL, NULL);
        cr_assert_eq(s == ZM_GEO_WATER, dense_water, "segment %d: walk %s, dense %s", k,
                     zm_geo_status_name(s), dense_water ? "water" : "land");
        blocked += !dense_water;
    }
    cr_assert(blocked > 20 && blocked < 140, "%d blocked: test segments not mixed", blocked);
    zm_landmask_destroy(m);
}

/* The segment query's open-water shortcut (a verdict from the first cell's
 * coast distance, landmask.c far_from_land) gives the full walk's verdict
 * and blocking cell on 6 000 random segments of 1 to 450 km over the North
 * Atlantic and its coasts (0.1 deg cells, GSHHG 'l'), at safety distances
 * of 0, 5 and 20 km; most are in open water, and some must be far enough
 * from land for the shortcut to answer (at least a tenth of those, or the
 * shortcut is not tested). */
Test(geo_landmask, open_water_shortcut_gives_the_walks_verdict, .timeout = 120)
{
    zm_landmask *m = mask(30.0, 65.0, -82.0, 12.0, 0.1, 'l');
    unsigned seed = 777u;
    int water = 0, far = 0, n = 0;
    const double safety[3] = {0.0, 5000.0, 20000.0};
    for (int k = 0; k < 2000; k++) {
        double r[4];
        for (int q = 0; q < 4; q++) {
            seed = seed * 1103515245u + 12345u;
            r[q] = (double)((seed >> 8) & 0xffff) / 65536.0;
        }
        double la1 = 31.0 + 33.0 * r[0], lo1 = -81.0 + 92.0 * r[1], la2, lo2;
        double len = 1000.0 + 449000.0 * r[2] * r[2];
        cr_assert_eq(zm_geo_direct(la1, lo1, 360.0 * r[3], len, &la2, &lo2, NULL, NULL), ZM_OK);
        for (int sk = 0; sk < 3; sk++) {
            double b1 = 0, o1 = 0, b2 = 0, o2 = 0, d;
            zm_geo_status a = zm_landmask_segment(m, la1, lo1, la2, lo2, safety[sk], &b1, &o1);
            zm_geo_status w = zm_landmask_segment_walk(m, la1, lo1, la2, lo2, safety[sk], &b2, &o2);
            cr_assert_eq(a, w, "(%g, %g) to (%g, %g) at %g m: %s, the walk %s", la1, lo1, la2, lo2,
                         safety[sk], zm_geo_status_name(a), zm_geo_status_name(w));
            if (a != ZM_GEO_WATER) {
                cr_assert_eq(b1, b2);
                cr_assert_eq(o1, o2);
            }
            n++;
            water += a == ZM_GEO_WATER;
            if (a == ZM_GEO_WATER && zm_landmask_coast_distance(m, la1, lo1, &d, NULL) == ZM_OK &&
                d > 1.1 * safety[sk] + 1.3 * len + 40000.0)
                far++;
        }
    }
    cr_log_info("%d segments: %d water, %d of them far from land", n, water, far);
    cr_assert_gt(far, water / 10, "only %d of %d water segments far from land", far, water);
    zm_landmask_destroy(m);
}

/* Coast distance at the narrows: half the 33.3 km South Foreland - Cap
 * Gris-Nez width is 16.65 km; the midpoint must lie between 12 km (the
 * coasts converge nowhere closer) and 16.65 km plus one 0.45 km cell. */
Test(geo_landmask, coast_distance)
{
    zm_landmask *m = mask(50.5, 51.5, 0.5, 2.5, 0.005, 'h');
    double d;
    cr_assert_eq(zm_landmask_coast_distance(m, 51.005, 1.475, &d, NULL), ZM_OK);
    cr_assert(d > 12000.0 && d < 17100.0, "coast distance %.0f m", d);
    cr_assert_eq(zm_landmask_coast_distance(m, 51.13, 1.31, &d, NULL), ZM_OK);
    cr_assert(d == 0.0);
    zm_error err = {0};
    cr_assert_eq(zm_landmask_coast_distance(m, 10.0, 1.0, &d, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "outside") != NULL, "%s", err.msg);
    zm_landmask_destroy(m);
}

/* Snapping a point on land near Calais (Coquelles, ~4 km inland) to the
 * nearest water, against a brute-force oracle: the geodesic distance from
 * the point to every water cell centre within 20 km. */
Test(geo_landmask, nearest_water)
{
    zm_landmask *m = mask(50.5, 51.5, 0.5, 2.5, 0.005, 'h');
    double la, lo, d;
    zm_error err = {0};
    const double p_lat = 50.92, p_lon = 1.80;
    cr_assert_eq(zm_landmask_level(m, p_lat, p_lon), 1);
    cr_assert_eq(zm_landmask_nearest_water(m, p_lat, p_lon, 0.0, 50000.0, &la, &lo, &d, &err),
                 ZM_OK, "%s", err.msg);
    cr_assert(zm_landmask_is_water(m, la, lo));
    double check;
    cr_assert_eq(zm_geo_inverse(p_lat, p_lon, la, lo, &check, NULL, NULL, NULL), ZM_OK);
    cr_assert(fabs(check - d) < 1e-3);
    double best = INFINITY;
    for (double y = p_lat - 0.2 + 0.0025; y < p_lat + 0.2; y += 0.005)
        for (double x = 0.5025; x < 2.5; x += 0.005) {
            if (!zm_landmask_is_water(m, y, x))
                continue;
            double s;
            zm_geo_inverse(p_lat, p_lon, y, x, &s, NULL, NULL, NULL);
            if (s < best)
                best = s;
        }
    /* the local metric picks the cell; allow one cell diagonal (~0.68 km) */
    cr_assert(d >= best - 1e-6 && d <= best + 680.0, "snap %.0f m, brute force %.0f m", d, best);
    cr_assert(d > 500.0 && d < 10000.0, "snap distance %.0f m", d);
    /* With a 3 km safety distance the snapped point keeps it. */
    cr_assert_eq(zm_landmask_nearest_water(m, p_lat, p_lon, 3000.0, 50000.0, &la, &lo, &d, NULL),
                 ZM_OK);
    cr_assert_eq(zm_landmask_classify(m, la, lo, 3000.0), ZM_GEO_WATER);
    /* Already at sea: unchanged. */
    cr_assert_eq(zm_landmask_nearest_water(m, 51.0, 1.5, 0.0, 1000.0, &la, &lo, &d, NULL), ZM_OK);
    cr_assert(la == 51.0 && lo == 1.5 && d == 0.0);
    /* Nothing within 100 m of an inland town. */
    cr_assert_eq(zm_landmask_nearest_water(m, 51.28, 1.08, 0.0, 100.0, &la, &lo, &d, &err),
                 ZM_ERANGE);
    cr_assert(strstr(err.msg, "no water") != NULL || strstr(err.msg, "beyond") != NULL, "%s",
              err.msg);
    cr_assert_eq(zm_landmask_nearest_water(m, 51.0, 1.5, -1.0, 100.0, &la, &lo, &d, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "safety") != NULL, "%s", err.msg);
    zm_landmask_destroy(m);
}

/* File cache: a second build reads the file and gives the same raster; a
 * different cell size does not reuse it. */
Test(geo_landmask, cache_file)
{
    if (access(GSHHG_L, R_OK) != 0)
        cr_skip_test("GSHHG not installed in %s", ZM_GSHHG_DEFAULT_DIR);
    char path[] = "/tmp/zm-landmask-XXXXXX";
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    close(fd);
    zm_landmask_opts o = {.lat_min_deg = 45.0,
                          .lat_max_deg = 52.0,
                          .lon_min_deg = -8.0,
                          .lon_max_deg = 3.0,
                          .cell_deg = 0.02,
                          .resolution = 'i',
                          .cache_path = path};
    zm_landmask *a = NULL, *b = NULL, *c = NULL;
    zm_warnings w = {0};
    cr_assert_eq(zm_landmask_create(&a, &o, &w, NULL), ZM_OK);
    cr_assert_eq(w.count, 0, "%s", w.text[0]);
    cr_assert_eq(zm_landmask_create(&b, &o, &w, NULL), ZM_OK);
    zm_landmask_info ia, ib, ic;
    zm_landmask_get_info(a, &ia);
    zm_landmask_get_info(b, &ib);
    cr_assert(!ia.from_cache && ib.from_cache);
    for (double la = 45.01; la < 52.0; la += 0.013)
        for (double lo = -7.99; lo < 3.0; lo += 0.017)
            cr_assert_eq(zm_landmask_level(a, la, lo), zm_landmask_level(b, la, lo));
    o.cell_deg = 0.025;
    cr_assert_eq(zm_landmask_create(&c, &o, &w, NULL), ZM_OK);
    zm_landmask_get_info(c, &ic);
    cr_assert(!ic.from_cache);
    zm_landmask_destroy(a);
    zm_landmask_destroy(b);
    zm_landmask_destroy(c);
    remove(path);
}

Test(geo_landmask, bad_options)
{
    zm_landmask *m = NULL;
    zm_error err = {0};
    zm_landmask_opts o = {.lat_min_deg = 50.0,
                          .lat_max_deg = 40.0,
                          .lon_min_deg = 0.0,
                          .lon_max_deg = 10.0,
                          .cell_deg = 0.1};
    cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "latitude") != NULL, "%s", err.msg);
    o.lat_max_deg = 55.0;
    o.cell_deg = 0.0;
    cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "cell size") != NULL, "%s", err.msg);
    o.cell_deg = 0.1;
    o.lon_max_deg = 400.0;
    cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "longitude") != NULL, "%s", err.msg);
    o.lon_max_deg = 10.0;
    o.resolution = 'x';
    cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "resolution") != NULL, "%s", err.msg);
    o.resolution = 0;
    o.gshhg_dir = "/nonexistent";
    cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_EIO);
    cr_assert(strstr(err.msg, "/nonexistent") != NULL, "%s", err.msg);
    o.gshhg_dir = NULL;
    o.resolution = 'f';
    if (access(ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_f.nc", R_OK) != 0) {
        cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_EIO);
        cr_assert(strstr(err.msg, "gmt-gshhg-full") != NULL, "%s", err.msg);
    }
    o.resolution = 0;
    o.lat_min_deg = -90.0;
    o.lat_max_deg = 90.0;
    o.lon_min_deg = -180.0;
    o.lon_max_deg = 180.0;
    o.cell_deg = 0.001;
    cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_ERANGE);
    cr_assert(m == NULL);
    zm_landmask_destroy(NULL);
}

/* Automatic resolution: 0.25 deg cells (27.8 km) take 'l' (5 km <= 13.9
 * km), 0.05 deg (5.6 km) take 'i', 0.01 deg (1.1 km) take 'h'; 0.002 deg
 * (0.22 km) would need 'f', which Debian's gmt-gshhg-full provides and
 * this machine may lack: then 'h' with a warning. */
Test(geo_landmask, auto_resolution)
{
    const double cell[] = {0.25, 0.05, 0.01};
    const char want[] = {'l', 'i', 'h'};
    for (int k = 0; k < 3; k++) {
        zm_landmask *m = mask(50.0, 51.0, 1.0, 2.0, cell[k], 0);
        zm_landmask_info in;
        zm_landmask_get_info(m, &in);
        cr_assert_eq(in.resolution, want[k], "cell %g: '%c'", cell[k], in.resolution);
        zm_landmask_destroy(m);
    }
    if (access(ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_f.nc", R_OK) != 0 &&
        access(GSHHG_H, R_OK) == 0) {
        zm_landmask_opts o = {.lat_min_deg = 50.9,
                              .lat_max_deg = 51.1,
                              .lon_min_deg = 1.3,
                              .lon_max_deg = 1.5,
                              .cell_deg = 0.002};
        zm_landmask *m = NULL;
        zm_warnings w = {0};
        cr_assert_eq(zm_landmask_create(&m, &o, &w, NULL), ZM_OK);
        zm_landmask_info in;
        zm_landmask_get_info(m, &in);
        cr_assert_eq(in.resolution, 'h');
        cr_assert(w.count == 1 && strstr(w.text[0], "gmt-gshhg-full") != NULL);
        zm_landmask_destroy(m);
    }
}

/* Performance target of the brief: a 90 x 45 deg region at 0.05 deg (1.6 M
 * cells) in well under a second; the whole globe at 0.1 deg with 'h' too. */
Test(geo_landmask, build_time)
{
    zm_landmask *m = mask(20.0, 65.0, -80.0, 10.0, 0.05, 0);
    zm_landmask_info in;
    zm_landmask_get_info(m, &in);
    cr_log_info("90x45 deg at 0.05 deg, GSHHG '%c': %.3f s", in.resolution, in.build_s);
    cr_assert(in.build_s < 1.0, "%.3f s", in.build_s);
    zm_landmask_destroy(m);
}

/* ---- Bathymetry --------------------------------------------------------- */

#define ETOPO DATA "etopo2022_dover-strait.nc"

static zm_bathymetry *etopo(void)
{
    if (access(ETOPO, R_OK) != 0)
        cr_skip_test("%s absent (../shared/data not available)", ETOPO);
    zm_bathymetry *b = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_bathymetry_open(&b, ETOPO, NULL, 51.0, 53.0, 2.0, 3.0, &err), ZM_OK, "%s",
                 err.msg);
    return b;
}

/* Node values read by hand with `ncdump -f c -v z etopo2022_dover-strait.nc`
 * (latitude[i] = 51.0041667 + i/120, longitude[j] = 2.0041667 + j/120):
 * z(30,60) = -23.76314, z(0,119) = 11.42287, z(239,0) = -31.69539,
 * z(17,35) = -20.82675, z(17,36) = -20.01027, z(18,35) = -19.35754,
 * z(18,36) = -18.68221. At a node bilinear gives the node (float storage:
 * 1e-4 m); at the centre of four nodes their mean -19.7191925; a quarter of
 * the way along a row -20.82675 + 0.25 * 0.81648 = -20.62263. */
Test(geo_bathy, etopo_spot_values)
{
    zm_bathymetry *b = etopo();
    double z;
    const double lat_i[] = {51.0041666666667 + 30 / 120.0, 51.0041666666667,
                            51.0041666666667 + 239 / 120.0};
    const double lon_j[] = {2.0041666666667 + 60 / 120.0, 2.0041666666667 + 119 / 120.0,
                            2.0041666666667};
    const double want[] = {-23.76314, 11.42287, -31.69539};
    for (int k = 0; k < 3; k++) {
        cr_assert_eq(zm_bathymetry_elevation(b, lat_i[k], lon_j[k], &z, NULL), ZM_OK);
        cr_assert(fabs(z - want[k]) < 1e-4, "node %d: %.5f vs %.5f", k, z, want[k]);
    }
    double la17 = 51.0041666666667 + 17 / 120.0, lo35 = 2.0041666666667 + 35 / 120.0;
    cr_assert_eq(zm_bathymetry_elevation(b, la17 + 0.5 / 120.0, lo35 + 0.5 / 120.0, &z, NULL),
                 ZM_OK);
    cr_assert(fabs(z - -19.7191925) < 1e-4, "centre %.6f", z);
    cr_assert_eq(zm_bathymetry_elevation(b, la17, lo35 + 0.25 / 120.0, &z, NULL), ZM_OK);
    cr_assert(fabs(z - -20.62263) < 1e-4, "quarter %.6f", z);
    zm_error err = {0};
    cr_assert_eq(zm_bathymetry_elevation(b, 50.0, 2.5, &z, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "outside") != NULL, "%s", err.msg);
    zm_bathymetry_destroy(b);
}

/* A Flemish bank off Dunkirk: z(30,63..64) = -5.877167, -5.464213 at
 * 51.254 N 2.529-2.538 E, between deeps of z(30,58) = -25.4136 and
 * z(30,19) = -38.33423 (ncdump, as above). A 20 m draught with 2 m under-keel
 * clearance needs 22 m: the bank is shallow, the deeps are not; a 4 m
 * draught with 1 m clearance passes over the bank. */
Test(geo_bathy, shallow_bank)
{
    zm_bathymetry *b = etopo();
    double la = 51.0041666666667 + 30 / 120.0;
    double bank = 2.0041666666667 + 64 / 120.0, deep = 2.0041666666667 + 58 / 120.0;
    double deeper = 2.0041666666667 + 19 / 120.0;
    cr_assert_eq(zm_bathymetry_check(b, la, bank, 20.0, 2.0), ZM_GEO_SHALLOW);
    cr_assert_eq(zm_bathymetry_check(b, la, deep, 20.0, 2.0), ZM_GEO_WATER);
    cr_assert_eq(zm_bathymetry_check(b, la, deeper, 20.0, 2.0), ZM_GEO_WATER);
    cr_assert_eq(zm_bathymetry_check(b, la, bank, 4.0, 1.0), ZM_GEO_WATER);
    cr_assert_eq(zm_bathymetry_check(b, 51.0041666666667, 2.0041666666667 + 119 / 120.0, 1.0, 0.0),
                 ZM_GEO_SHALLOW); /* z = +11.4 m: dry */
    cr_assert_eq(zm_bathymetry_check(b, 40.0, 2.5, 1.0, 0.0), ZM_GEO_OUTSIDE);
    cr_assert_eq(zm_bathymetry_check(b, la, bank, -1.0, 0.0), ZM_GEO_OUTSIDE);
    /* Along the row: crossing the bank stops a 22 m ship at the bank. */
    double bl, bo;
    cr_assert_eq(zm_bathymetry_segment(b, la, deeper, la, deep, 20.0, 2.0, &bl, &bo),
                 ZM_GEO_SHALLOW); /* 2.16..2.49 E crosses the j = 36..37 shoal (-14 m) */
    cr_assert(bo > deeper && bo < deep, "blocked at %g", bo);
    cr_assert_eq(zm_bathymetry_segment(b, la, deeper, la, deep, 4.0, 1.0, NULL, NULL),
                 ZM_GEO_WATER);
    zm_bathymetry_destroy(b);
}

/* Region-restricted read: a small box reads only around it, and gives the
 * same values there as the full read. */
Test(geo_bathy, region_read)
{
    if (access(ETOPO, R_OK) != 0)
        cr_skip_test("%s absent (../shared/data not available)", ETOPO);
    zm_bathymetry *small = NULL, *full = etopo();
    cr_assert_eq(zm_bathymetry_open(&small, ETOPO, "z", 51.2, 51.3, 2.4, 2.6, NULL), ZM_OK);
    double z1, z2;
    cr_assert_eq(zm_bathymetry_elevation(small, 51.25, 2.5, &z1, NULL), ZM_OK);
    cr_assert_eq(zm_bathymetry_elevation(full, 51.25, 2.5, &z2, NULL), ZM_OK);
    cr_assert(z1 == z2);
    cr_assert_eq(zm_bathymetry_elevation(small, 52.5, 2.5, &z1, NULL), ZM_ERANGE);
    /* The same box in 0..360 longitudes. */
    zm_bathymetry_destroy(small);
    cr_assert_eq(zm_bathymetry_open(&small, ETOPO, NULL, 51.2, 51.3, 362.4, 362.6, NULL), ZM_OK);
    cr_assert_eq(zm_bathymetry_elevation(small, 51.25, 362.5, &z1, NULL), ZM_OK);
    cr_assert(z1 == z2);
    zm_bathymetry_destroy(small);
    zm_bathymetry_destroy(full);
}

Test(geo_bathy, bad_input)
{
    zm_bathymetry *b = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_bathymetry_open(&b, "/nonexistent.nc", NULL, 0, 1, 0, 1, &err), ZM_EIO);
    cr_assert(strstr(err.msg, "/nonexistent.nc") != NULL, "%s", err.msg);
    if (access(ETOPO, R_OK) != 0)
        cr_skip_test("%s absent (../shared/data not available)", ETOPO);
    cr_assert_eq(zm_bathymetry_open(&b, ETOPO, "nosuch", 51, 52, 2, 3, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "nosuch") != NULL, "%s", err.msg);
    cr_assert_eq(zm_bathymetry_open(&b, ETOPO, "latitude", 51, 52, 2, 3, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "dimensions") != NULL, "%s", err.msg);
    cr_assert_eq(zm_bathymetry_open(&b, ETOPO, NULL, 10, 20, 2, 3, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "does not overlap") != NULL, "%s", err.msg);
    cr_assert_eq(zm_bathymetry_open(&b, ETOPO, NULL, 52, 51, 2, 3, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "latitude") != NULL, "%s", err.msg);
    cr_assert(b == NULL);
    zm_bathymetry_destroy(NULL);
}

/* Independent resolutions of GSHHG must agree away from the coast: every
 * cell more than 30 km (six times 'l''s 5 km accuracy) from the 'h' coast
 * has the same water/land class in 'l' and 'i' rasters, decoded from other
 * files with other bin sizes (10 and 5 deg against 2 deg). Sea cells are
 * taken from the default 'h' mask's coast distance; land cells are those
 * with no sea-centred cell of a centre-only 'h' mask within 30 km. */
Test(geo_landmask, resolutions_agree_offshore)
{
    zm_landmask *h = mask(30.0, 60.0, -20.0, 30.0, 0.05, 'h');
    zm_landmask *l = mask(30.0, 60.0, -20.0, 30.0, 0.05, 'l');
    zm_landmask *i = mask(30.0, 60.0, -20.0, 30.0, 0.05, 'i');
    zm_landmask_opts o = {.lat_min_deg = 30.0,
                          .lat_max_deg = 60.0,
                          .lon_min_deg = -20.0,
                          .lon_max_deg = 30.0,
                          .cell_deg = 0.05,
                          .resolution = 'h',
                          .shore_cells_navigable = true};
    zm_landmask *hc = NULL;
    cr_assert_eq(zm_landmask_create(&hc, &o, NULL, NULL), ZM_OK);
    int n = 0, land = 0;
    for (double la = 30.025; la < 60.0; la += 0.1)
        for (double lo = -19.975; lo < 30.0; lo += 0.1) {
            double d, wl, wo, s;
            cr_assert_eq(zm_landmask_coast_distance(h, la, lo, &d, NULL), ZM_OK);
            bool wh = zm_landmask_level(h, la, lo) == 0;
            if (wh && d < 30000.0)
                continue;
            if (!wh) {
                if (zm_landmask_nearest_water(hc, la, lo, 0.0, 30000.0, &wl, &wo, &s, NULL) ==
                    ZM_OK)
                    continue;
                land++;
            }
            cr_assert_eq(zm_landmask_is_water(l, la, lo), wh, "'l' at (%g, %g)", la, lo);
            cr_assert_eq(zm_landmask_is_water(i, la, lo), wh, "'i' at (%g, %g)", la, lo);
            n++;
        }
    cr_assert(n > 50000 && land > 10000, "%d cells compared, %d on land", n, land);
    zm_landmask_destroy(h);
    zm_landmask_destroy(hc);
    zm_landmask_destroy(l);
    zm_landmask_destroy(i);
}

/* The Ilhas Desertas off Madeira (Bugio, 32.42 N 16.47 W: ~7 km long, a few
 * hundred metres wide) fall between the centres of 0.05 deg cells: a centre-
 * only mask misses them and lets a segment sail through, the default mask
 * blocks the cells their shore crosses. Invariant: every cell that is land
 * at its centre is non-navigable in the default mask too. */
Test(geo_landmask, sub_cell_islands_block)
{
    zm_landmask *m = mask(32.0, 33.5, -17.5, -16.0, 0.05, 'h');
    zm_landmask_opts o = {.lat_min_deg = 32.0,
                          .lat_max_deg = 33.5,
                          .lon_min_deg = -17.5,
                          .lon_max_deg = -16.0,
                          .cell_deg = 0.05,
                          .resolution = 'h',
                          .shore_cells_navigable = true};
    zm_landmask *c = NULL;
    cr_assert_eq(zm_landmask_create(&c, &o, NULL, NULL), ZM_OK);
    double bl, bo;
    cr_assert_eq(zm_landmask_segment(c, 32.30, -16.52, 32.55, -16.45, 0.0, NULL, NULL),
                 ZM_GEO_WATER);
    cr_assert_eq(zm_landmask_segment(m, 32.30, -16.52, 32.55, -16.45, 0.0, &bl, &bo), ZM_GEO_LAND);
    cr_assert(fabs(bl - 32.42) < 0.1 && fabs(bo - -16.47) < 0.1, "blocked at (%g, %g)", bl, bo);
    int more = 0;
    for (double la = 32.025; la < 33.5; la += 0.05)
        for (double lo = -17.475; lo < -16.0; lo += 0.05) {
            cr_assert(zm_landmask_is_water(c, la, lo) || !zm_landmask_is_water(m, la, lo));
            more += zm_landmask_is_water(c, la, lo) && !zm_landmask_is_water(m, la, lo);
        }
    cr_assert(more > 20, "%d shore cells", more);
    zm_landmask_destroy(m);
    zm_landmask_destroy(c);
}

/* Rhumb lines against GeographicLib's RhumbSolve 2.1.2 (Debian
 * geographiclib-tools; Karney's exact rhumb-line algorithms on WGS84), e.g.
 * `echo 40.6 -73.8 51.6 -0.5 | RhumbSolve -i -p 6` -> 77.76838971026
 * 5771083.383328. Helmert's series keeps the length within a micrometre, so
 * 1 mm and 1e-8 deg are loose tolerances; the points against
 * `RhumbSolve -p 9` at a quarter of the distance. */
Test(geography, rhumb_line_matches_rhumbsolve)
{
    const double c[][6] = {{40.6, -73.8, 51.6, -0.5, 77.76838971026, 5771083.383328},
                           {49.3, -6.0, 40.45, -73.8, -100.43278150859, 5431216.880314},
                           {10, 170, -20, -170, 146.54847100984, 3977001.667821},
                           {45, 0, 45, 30, 90.0, 2365405.052819},
                           {-60, 20, 70, 25, 1.64414327619, 14428993.873658}};
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        double s, a;
        zm_error e = {0};
        cr_assert_eq(zm_rhumb_inverse(c[k][0], c[k][1], c[k][2], c[k][3], &s, &a, &e), ZM_OK, "%s",
                     e.msg);
        double want = c[k][4] < 0 ? c[k][4] + 360 : c[k][4];
        cr_expect(fabs(a * 180 / M_PI - want) < 1e-8, "case %zu: azimuth %.10f, want %.10f", k,
                  a * 180 / M_PI, want);
        cr_expect(fabs(s - c[k][5]) < 1e-3, "case %zu: length %.6f, want %.6f", k, s, c[k][5]);
        double g;
        cr_assert_eq(zm_geo_inverse(c[k][0], c[k][1], c[k][2], c[k][3], &g, NULL, NULL, &e), ZM_OK);
        cr_expect(s >= g - 1e-6, "the rhumb line is never shorter than the geodesic");
    }
    double la[5], lo[5];
    zm_error e = {0};
    cr_assert_eq(zm_rhumb_points(40.6, -73.8, 51.6, -0.5, 5, la, lo, &e), ZM_OK);
    /* RhumbSolve -p 9: 40.6 -73.8 77.76838971026 1442770.845832 */
    cr_expect(fabs(la[1] - 43.35198877607) < 1e-8 && fabs(lo[1] + 56.78331158299) < 1e-8,
              "%.11f %.11f", la[1], lo[1]);
    cr_expect(la[4] == 51.6 && fabs(lo[4] + 0.5) < 1e-12);
    /* across the antimeridian the longitudes are unrolled */
    cr_assert_eq(zm_rhumb_points(10, 170, -20, -170, 5, la, lo, &e), ZM_OK);
    for (int k = 1; k < 5; k++)
        cr_expect(lo[k] > lo[k - 1] && lo[k] - lo[k - 1] < 10, "%g -> %g", lo[k - 1], lo[k]);
    cr_expect_eq(zm_rhumb_inverse(90, 0, 10, 10, &la[0], &lo[0], &e), ZM_EINVAL);
    cr_expect(strstr(e.msg, "between the poles"), "%s", e.msg);
}
