/* The shortest path at sea clear of land (seapath.h) on the GSHHG coastline
 * that the land-mask tests use (Debian gmt-gshhg-low/-high): round Brittany,
 * through the Strait of Gibraltar, an enclosed Black Sea, bad endpoints, the
 * demo voyage round Newfoundland, and the great-circle baseline built on it.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "zermelo/zermelo.h"

#define NM 1852.0
#define SAFETY_M (2 * NM) /* the CLI's default --coast-distance */
#define GSHHG_I ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_i.nc"
#define GSHHG_L ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_l.nc"

/* NULL (and says so) when the GSHHG file of resolution res is absent. */
static zm_landmask *mask(double lat0, double lat1, double lon0, double lon1, double cell, char res)
{
    const char *need = res == 'i' ? GSHHG_I : GSHHG_L;
    if (access(need, R_OK) != 0) {
        cr_log_info("skipped: %s absent (Debian gmt-gshhg-low/-high)", need);
        return NULL;
    }
    zm_landmask_opts o = {.lat_min_deg = lat0,
                          .lat_max_deg = lat1,
                          .lon_min_deg = lon0,
                          .lon_max_deg = lon1,
                          .cell_deg = cell,
                          .resolution = res};
    zm_landmask *m = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_landmask_create(&m, &o, NULL, &err), ZM_OK, "%s", err.msg);
    return m;
}

static double geo_m(double la1, double lo1, double la2, double lo2)
{
    double s, a1, a2;
    cr_assert_eq(zm_geo_inverse(la1, lo1, la2, lo2, &s, &a1, &a2, NULL), ZM_OK);
    return s;
}

/* The properties every answer must have: endpoints as asked, every segment
 * water at the safety distance by zm_landmask_segment (the test the leg
 * evaluator applies), length the sum of its geodesics, and length <= the
 * string-pulled path <= the grid path (each step only shortens) and >= the
 * direct geodesic (nothing is shorter). */
static void check_path(const zm_landmask *m, const zm_seapath *p, double la1, double lo1,
                       double la2, double lo2)
{
    cr_assert_geq(p->n, 2);
    cr_assert_eq(p->lat_deg[0], la1);
    cr_assert_eq(p->lon_deg[0], lo1);
    cr_assert_float_eq(p->lat_deg[p->n - 1], la2, 1e-12);
    cr_assert_float_eq(remainder(p->lon_deg[p->n - 1] - lo2, 360.0), 0.0, 1e-9);
    double s = 0;
    for (int k = 0; k + 1 < p->n; k++) {
        double bl = 0, bo = 0;
        zm_geo_status g = zm_landmask_segment(m, p->lat_deg[k], p->lon_deg[k], p->lat_deg[k + 1],
                                              p->lon_deg[k + 1], SAFETY_M, &bl, &bo);
        cr_assert_eq(g, ZM_GEO_WATER, "segment %d (%.4f,%.4f)-(%.4f,%.4f): %s at %.3f,%.3f", k,
                     p->lat_deg[k], p->lon_deg[k], p->lat_deg[k + 1], p->lon_deg[k + 1],
                     zm_geo_status_name(g), bl, bo);
        s += geo_m(p->lat_deg[k], p->lon_deg[k], p->lat_deg[k + 1], p->lon_deg[k + 1]);
    }
    cr_assert_float_eq(p->length_m, s, 1e-6 * s);
    cr_assert_geq(p->length_m, p->geodesic_m * (1 - 1e-12));
    if (p->n > 2) {
        cr_assert_leq(p->length_m, p->pulled_m * (1 + 1e-12));
        cr_assert_leq(p->pulled_m, p->grid_m * (1 + 1e-12));
    }
}

/* A clear geodesic is the answer, with two points (Bay of Biscay off
 * Lorient, open water 15 km and more from the coast). */
Test(seapath, clear_geodesic_is_two_points)
{
    zm_landmask *m = mask(45, 51, -8, 0, 0.02, 'i');
    if (!m)
        return;
    zm_seapath_opts o = {.safety_m = SAFETY_M};
    zm_seapath p;
    zm_error err = {0};
    cr_assert_eq(zm_seapath_find(m, 47.3, -3.8, 47.0, -4.5, &o, &p, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(p.n, 2);
    cr_assert_float_eq(p.length_m, geo_m(47.3, -3.8, 47.0, -4.5), 1e-9 * p.length_m);
    cr_assert_eq(p.grid_m, 0.0);
    check_path(m, &p, 47.3, -3.8, 47.0, -4.5);
    zm_seapath_free(&p);
    zm_seapath_free(&p); /* twice: empty, nothing */
    zm_seapath_free(NULL);
    zm_landmask_destroy(m);
}

/* Lorient to the western Channel: round the Brittany peninsula, whose
 * westernmost mainland point, Pointe de Corsen, lies at 4.79 W (IGN
 * maps). Lower bound: any water path must cross the meridian 2 nm west of
 * it (4.84 W), so it is no shorter than the shortest two geodesics through
 * a point of that meridian. Near-optimality: the same search from a grid
 * of two mask cells (0.04 deg) is the best approximation of the true
 * shortest path the raster allows; the default grid (0.08 deg) must come
 * within 0.5 % (1.6 km) of it, about one grid spacing of detour at each
 * of the three capes (Penmarc'h, Raz, Ouessant), which the turning-point
 * moves take back to within a fraction of that. */
Test(seapath, round_the_brittany_peninsula, .timeout = 60)
{
    zm_landmask *m = mask(45, 51, -8, 0, 0.02, 'i');
    if (!m)
        return;
    const double la1 = 47.3, lo1 = -3.8, la2 = 49.2, lo2 = -3.5;
    cr_assert_neq(zm_landmask_segment(m, la1, lo1, la2, lo2, SAFETY_M, NULL, NULL), ZM_GEO_WATER);
    zm_seapath_opts o = {.safety_m = SAFETY_M};
    zm_seapath p, f;
    zm_error err = {0};
    cr_assert_eq(zm_seapath_find(m, la1, lo1, la2, lo2, &o, &p, &err), ZM_OK, "%s", err.msg);
    check_path(m, &p, la1, lo1, la2, lo2);
    cr_assert_gt(p.n, 2);
    double west = 0;
    for (int k = 0; k < p.n; k++)
        west = fmin(west, p.lon_deg[k]);
    cr_assert_lt(west, -4.84, "westernmost turning point %.3f", west);
    double lb = INFINITY;
    for (double la = la1; la <= la2; la += 0.001)
        lb = fmin(lb, geo_m(la1, lo1, la, -4.84) + geo_m(la, -4.84, la2, lo2));
    cr_assert_geq(p.length_m, lb);
    o.grid_deg = 0.04;
    cr_assert_eq(zm_seapath_find(m, la1, lo1, la2, lo2, &o, &f, &err), ZM_OK, "%s", err.msg);
    check_path(m, &f, la1, lo1, la2, lo2);
    cr_log_info("Brittany: %d points, %.1f km (fine grid %.1f km, grid path %.1f km, lower bound "
                "%.1f km, geodesic %.1f km), %.3f s",
                p.n, p.length_m / 1e3, f.length_m / 1e3, p.grid_m / 1e3, lb / 1e3,
                p.geodesic_m / 1e3, p.wall_s);
    cr_assert_float_eq(p.length_m, f.length_m, 0.005 * f.length_m, "%.1f vs %.1f km",
                       p.length_m / 1e3, f.length_m / 1e3);
    zm_seapath_free(&p);
    zm_seapath_free(&f);
    zm_landmask_destroy(m);
}

/* Gulf of Cadiz to the Alboran Sea inside 34-38 N, 8-2 W: the only water
 * between them is the Strait of Gibraltar, 14 km wide at its narrowest
 * (Punta Oliveros to Punta Cires, 5.5 W), a few cells once 2 nm are kept
 * from either shore. The geodesic grazes Tarifa, so the shortest path is
 * within 1 % of it. */
Test(seapath, through_the_strait_of_gibraltar, .timeout = 60)
{
    zm_landmask *m = mask(34, 38, -8, -2, 0.01, 'i');
    if (!m)
        return;
    const double la1 = 36.0, lo1 = -7.0, la2 = 36.2, lo2 = -3.0;
    cr_assert_neq(zm_landmask_segment(m, la1, lo1, la2, lo2, SAFETY_M, NULL, NULL), ZM_GEO_WATER);
    zm_seapath_opts o = {.safety_m = SAFETY_M,
                         .lat_min_deg = 34,
                         .lat_max_deg = 38,
                         .lon_min_deg = -8,
                         .lon_max_deg = -2};
    zm_seapath p;
    zm_error err = {0};
    cr_assert_eq(zm_seapath_find(m, la1, lo1, la2, lo2, &o, &p, &err), ZM_OK, "%s", err.msg);
    check_path(m, &p, la1, lo1, la2, lo2);
    /* where the path crosses 5.5 W it is between the two capes */
    int crossed = 0;
    for (int k = 0; k + 1 < p.n; k++) {
        double a = p.lon_deg[k], b = p.lon_deg[k + 1];
        if ((a + 5.5) * (b + 5.5) <= 0) {
            double t = (-5.5 - a) / (b - a);
            double la = p.lat_deg[k] + t * (p.lat_deg[k + 1] - p.lat_deg[k]);
            cr_assert(la > 35.9 && la < 36.05, "crosses 5.5 W at %.3f N", la);
            crossed = 1;
        }
    }
    cr_assert(crossed);
    cr_assert_leq(p.length_m, 1.01 * p.geodesic_m);
    cr_log_info("Gibraltar: %d points, %.1f km (geodesic %.1f km), %.3f s", p.n, p.length_m / 1e3,
                p.geodesic_m / 1e3, p.wall_s);
    zm_seapath_free(&p);
    zm_landmask_destroy(m);
}

/* The Black Sea seen from the Aegean: the Dardanelles (1.2 km at their
 * narrowest) and the Bosporus (0.7 km) are closed to a ship keeping 2 nm
 * from land, so the destination is enclosed. */
Test(seapath, enclosed_destination_is_an_error, .timeout = 60)
{
    zm_landmask *m = mask(36, 47, 22, 42, 0.05, 'l');
    if (!m)
        return;
    zm_seapath_opts o = {.safety_m = SAFETY_M};
    zm_seapath p;
    zm_error err = {0};
    cr_assert_eq(zm_seapath_find(m, 39.0, 25.0, 43.0, 34.0, &o, &p, &err), ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "enclosed") && strstr(err.msg, "43.000 N 34.000 E"), "%s", err.msg);
    cr_assert_eq(p.n, 0);
    cr_assert_null(p.lat_deg);
    /* within the Black Sea it is reachable (Odesa Gulf to off Sinop) */
    cr_assert_eq(zm_seapath_find(m, 46.0, 31.0, 42.3, 35.0, &o, &p, &err), ZM_OK, "%s", err.msg);
    check_path(m, &p, 46.0, 31.0, 42.3, 35.0);
    zm_seapath_free(&p);
    zm_landmask_destroy(m);
}

Test(seapath, bad_endpoints_and_arguments)
{
    zm_landmask *m = mask(45, 51, -8, 0, 0.02, 'i');
    if (!m)
        return;
    zm_seapath_opts o = {.safety_m = SAFETY_M};
    zm_seapath p;
    zm_error err = {0};
    /* Rennes: inland */
    cr_assert_eq(zm_seapath_find(m, 48.11, -1.68, 47.0, -4.5, &o, &p, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "departure 48.110 N 1.680 W is on land"), "%s", err.msg);
    cr_assert_eq(zm_seapath_find(m, 47.0, -4.5, 48.11, -1.68, &o, &p, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "destination 48.110 N 1.680 W is on land"), "%s", err.msg);
    /* 15 km off Lorient, but 50 km asked */
    zm_seapath_opts far = {.safety_m = 50e3};
    cr_assert_eq(zm_seapath_find(m, 47.3, -3.8, 47.0, -4.5, &far, &p, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "nearer than the safety distance 50000 m"), "%s", err.msg);
    cr_assert_eq(zm_seapath_find(m, 55.0, -3.8, 47.0, -4.5, &o, &p, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "outside"), "%s", err.msg);
    cr_assert_eq(zm_seapath_find(m, NAN, -3.8, 47.0, -4.5, &o, &p, &err), ZM_EINVAL);
    zm_seapath_opts neg = {.safety_m = -1};
    cr_assert_eq(zm_seapath_find(m, 47.3, -3.8, 47.0, -4.5, &neg, &p, &err), ZM_EINVAL);
    zm_seapath_opts reg = {.safety_m = 0, .lat_min_deg = 46, .lat_max_deg = 45};
    cr_assert_eq(zm_seapath_find(m, 47.3, -3.8, 47.0, -4.5, &reg, &p, &err), ZM_EINVAL);
    cr_assert_eq(zm_seapath_find(NULL, 47.3, -3.8, 47.0, -4.5, &o, &p, &err), ZM_EINVAL);
    zm_landmask_destroy(m);
}

/* The demo voyage (Makefile: Land's End to New York): its geodesic crosses
 * Newfoundland; the path clears it south of Cape Race (46.65 N 53.07 W,
 * Canadian Hydrographic Service charts) and is within 1 % of the
 * geodesic, the detour round the Avalon peninsula and Cape Cod being a few
 * tens of kilometres on 5300 km. The mask is the one the CLI builds at
 * --resolution 1 (cell 0.05 deg, GSHHG 'l'). */
Test(seapath, demo_voyage_clears_newfoundland, .timeout = 60)
{
    zm_landmask *m = mask(20, 65, -80, 10, 0.05, 'l');
    if (!m)
        return;
    const double la1 = 49.3, lo1 = -6.0, la2 = 40.45, lo2 = -73.8;
    double bl = 0, bo = 0;
    cr_assert_neq(zm_landmask_segment(m, la1, lo1, la2, lo2, SAFETY_M, &bl, &bo), ZM_GEO_WATER);
    cr_assert(bo > -60 && bo < -52 && bl > 46 && bl < 50, "first land at %.2f,%.2f", bl, bo);
    zm_seapath_opts o = {.safety_m = SAFETY_M};
    zm_seapath p;
    zm_error err = {0};
    cr_assert_eq(zm_seapath_find(m, la1, lo1, la2, lo2, &o, &p, &err), ZM_OK, "%s", err.msg);
    check_path(m, &p, la1, lo1, la2, lo2);
    /* where the path crosses Cape Race's meridian it is south of the cape */
    enum { NP = 2001 };
    static double la[NP], lo[NP];
    int crossed = 0;
    for (int k = 0; k + 1 < p.n; k++) {
        cr_assert_eq(zm_geo_points(p.lat_deg[k], p.lon_deg[k], p.lat_deg[k + 1], p.lon_deg[k + 1],
                                   NP, la, lo, NULL),
                     ZM_OK);
        for (int i = 0; i + 1 < NP; i++)
            if ((lo[i] + 53.07) * (lo[i + 1] + 53.07) <= 0) {
                cr_assert_lt(la[i], 46.6, "crosses 53.07 W at %.3f N", la[i]);
                crossed = 1;
            }
    }
    cr_assert(crossed);
    cr_assert_leq(p.length_m, 1.01 * p.geodesic_m);
    cr_log_info("demo voyage: %d points, %.1f nm against the geodesic's %.1f nm (+%.2f %%), "
                "grid %.2f deg, %ld expansions, %.3f s",
                p.n, p.length_m / NM, p.geodesic_m / NM, 100 * (p.length_m / p.geodesic_m - 1),
                p.grid_used_deg, p.expansions, p.wall_s);
    zm_seapath_free(&p);
    zm_landmask_destroy(m);
}

/* The baselines of a request whose evaluator has a land mask, in calm
 * water (tests/helpers.h): the great circle follows the sea path, says so
 * in its name, and every leg it sails is water at the coast distance; the
 * rhumb line across Brittany is blocked and says it is land. */
Test(seapath, great_circle_baseline_clears_land, .timeout = 120)
{
    zm_landmask *m = mask(20, 65, -80, 10, 0.05, 'l');
    if (!m)
        return;
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_config cfg = test_leg_config(s, fc);
    cfg.land = m;
    cfg.coast_distance_m = SAFETY_M;
    zm_leg_evaluator *ev = test_leg_evaluator(&cfg);
    zm_error err = {0};
    double c = 0;
    cr_assert_eq(zm_leg_evaluator_land(ev, &c), m);
    cr_assert_eq(c, SAFETY_M);
    zm_route_request q;
    memset(&q, 0, sizeof q);
    q.ev = ev;
    q.lat_from_deg = 49.3;
    q.lon_from_deg = -6.0;
    q.lat_to_deg = 40.45;
    q.lon_to_deg = -73.8;
    q.t_depart_s = 1767225600 + 6 * 3600;
    zm_voyage v;
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 0, 10 * NM, &v, &err), ZM_OK, "%s",
                 err.msg);
    cr_assert(strstr(v.name, "great circle (clear of land, "), "%s", v.name);
    for (int k = 0; k < v.nlegs; k++)
        cr_assert_eq(zm_landmask_segment(m, v.legs[k].lat_start_deg, v.legs[k].lon_start_deg,
                                         v.legs[k].lat_end_deg, v.legs[k].lon_end_deg, SAFETY_M,
                                         NULL, NULL),
                     ZM_GEO_WATER, "leg %d", k);
    zm_seapath_opts o = {.safety_m = SAFETY_M};
    zm_seapath p;
    cr_assert_eq(zm_seapath_find(m, 49.3, -6.0, 40.45, -73.8, &o, &p, &err), ZM_OK);
    cr_assert_float_eq(v.distance_m, p.length_m, 1.0, "%.1f vs %.1f m", v.distance_m, p.length_m);
    zm_seapath_free(&p);
    zm_voyage_free(&v);
    /* with a via point: one sea path per segment, joined */
    q.nvia = 1;
    q.via_lat_deg[0] = 43.0;
    q.via_lon_deg[0] = -50.0;
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 0, 10 * NM, &v, &err), ZM_OK, "%s",
                 err.msg);
    cr_assert_float_eq(v.legs[v.nlegs - 1].lat_end_deg, 40.45, 1e-9);
    zm_voyage_free(&v);
    /* round Brittany: the great circle goes round, the rhumb line is blocked */
    q.nvia = 0;
    q.lat_from_deg = 47.3;
    q.lon_from_deg = -3.8;
    q.lat_to_deg = 49.2;
    q.lon_to_deg = -3.5;
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 0, 10 * NM, &v, &err), ZM_OK, "%s",
                 err.msg);
    zm_voyage_free(&v);
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_RHUMB, 0, 10 * NM, &v, &err), ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "rhumb line") && strstr(err.msg, "land or coast"), "%s", err.msg);
    /* a destination the sea path cannot reach: the baseline says why */
    q.lat_to_deg = 43.0;
    q.lon_to_deg = 34.0;
    cr_assert_neq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 0, 10 * NM, &v, &err), ZM_OK);
    cr_assert(strstr(err.msg, "great circle: sea path:"), "%s", err.msg);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
    zm_landmask_destroy(m);
}
