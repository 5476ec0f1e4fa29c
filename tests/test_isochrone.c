/* The isochrone router (modified isochrones, Hagiwara 1989) against
 * references: the geodesic in a calm sea (Karney, PROJ), the vector
 * triangle in a uniform current, the grid search in a moving storm, the
 * GSHHG coastline round a peninsula and through a strait; and determinism.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include "support/route_fixtures.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "zermelo/zermelo.h"

#define NM 1852.0
#define T0 1767225600.0 /* 2026-01-01T00Z */

static zm_leg_evaluator *evaluator(const zm_ship *s, const zm_forecast *fc, const zm_landmask *land)
{
    zm_leg_config cfg = test_leg_config(s, fc);
    cfg.land = land;
    cfg.coast_distance_m = land ? 1 * NM : 0;
    return test_leg_evaluator(&cfg);
}

static zm_route_request request(const zm_leg_evaluator *ev, double la1, double lo1, double la2,
                                double lo2, double res)
{
    return zt_route_request(ev, la1, lo1, la2, lo2, res, 32);
}

/* Totals equal the sum of the legs, which join up in space and time. */
static void check_consistent(const zm_voyage *v, const zm_route_request *q)
{
    cr_assert(v->nlegs >= 1);
    double fuel = 0, dist = 0;
    for (int k = 0; k < v->nlegs; k++) {
        fuel += v->legs[k].fuel_kg;
        dist += v->legs[k].distance_m;
        if (k) {
            cr_assert_float_eq(v->legs[k].t_start_s, v->legs[k - 1].t_end_s, 1e-6);
            cr_assert_float_eq(v->legs[k].lat_start_deg, v->legs[k - 1].lat_end_deg, 1e-12);
            cr_assert_float_eq(v->legs[k].lon_start_deg, v->legs[k - 1].lon_end_deg, 1e-12);
        }
    }
    cr_assert_float_eq(v->fuel_kg, fuel, 1e-9 * fuel);
    cr_assert_float_eq(v->distance_m, dist, 1e-9 * dist);
    cr_assert_float_eq(v->t_depart_s, q->t_depart_s, 1e-6);
    cr_assert_float_eq(v->legs[0].lat_start_deg, q->lat_from_deg, 1e-12);
    cr_assert_float_eq(v->legs[v->nlegs - 1].lat_end_deg, q->lat_to_deg, 1e-12);
    cr_assert_float_eq(v->legs[v->nlegs - 1].lon_end_deg, q->lon_to_deg, 1e-12);
}

/* Calm sea: the fastest route is the geodesic (Karney's, PROJ). The azimuth
 * to the destination is always one of the fan's headings, so the front point
 * on the geodesic stays on it: on a diagonal, where the 32-direction grid is
 * 0.14 % long at 0.25 deg, the isochrone route is within 0.01 % of the
 * geodesic (the tolerance allows for the geodesic pieces not being exactly
 * collinear after rounding of the direct problem). Deterministic: the same
 * inputs give the same route bit for bit. */
Test(isochrone, calm_sea_follows_the_geodesic, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, NULL);
    zm_error err = {0};
    zm_voyage v, w;
    zm_route_stats st;
    zm_route_request q = request(ev, 40, -40, 43.3, -33.1, 0.25);
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_OK, "%s", err.msg);
    double geo, a1, a2;
    zm_geo_inverse(40, -40, 43.3, -33.1, &geo, &a1, &a2, NULL);
    cr_log_info("calm diagonal: isochrones %.3f nm, geodesic %.3f nm (+%.5f %%), %d steps, "
                "%ld legs",
                v.distance_m / NM, geo / NM, 100 * (v.distance_m / geo - 1), st.nlat,
                st.edges_evaluated);
    cr_assert(v.distance_m >= geo * (1 - 1e-9) && v.distance_m <= 1.0001 * geo, "%.1f vs %.1f m",
              v.distance_m, geo);
    /* every waypoint lies on the geodesic: cross-track below 100 m */
    for (int k = 0; k < v.nlegs; k++) {
        double d1, d2, az1, az2;
        zm_geo_inverse(40, -40, v.legs[k].lat_end_deg, v.legs[k].lon_end_deg, &d1, &az1, NULL,
                       NULL);
        zm_geo_inverse(40, -40, 43.3, -33.1, &d2, &az2, NULL, NULL);
        cr_assert(fabs(d1 * sin(az1 - az2)) < 100, "leg %d: %.1f m off the geodesic", k,
                  d1 * sin(az1 - az2));
    }
    check_consistent(&v, &q);
    cr_assert_str_eq(v.name, "minimum time (isochrones)");
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &w, &st, &err), ZM_OK);
    cr_assert_eq(w.nlegs, v.nlegs);
    for (int k = 0; k < v.nlegs; k++)
        cr_assert(memcmp(&w.legs[k], &v.legs[k], sizeof w.legs[k]) == 0, "leg %d differs", k);
    zm_voyage_free(&w);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Uniform current: the route stays on the meridian and its duration is the
 * distance over the ground speed of the vector triangle, with the speed
 * through water from the full solver on that track (as in test_route.c).
 * Tolerance 0.5 % (issue 5): the response model's error bound. */
Test(isochrone, uniform_current_matches_vector_triangle, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    const double cur[2][2] = {{0.0, 0.8}, {0.6, -0.7}}; /* east, north: along; cross and against */
    for (int c = 0; c < 2; c++) {
        zm_forecast *fc = uniform_forecast(cur[c][0], cur[c][1]);
        zm_leg_evaluator *ev = evaluator(s, fc, NULL);
        zm_error err = {0};
        zm_voyage v;
        zm_route_stats st;
        zm_route_request q = request(ev, 40, -40, 45, -40, 0.25);
        cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_OK, "%s", err.msg);
        double ce = cur[c][0], cn = cur[c][1];
        double t_expect = zt_vector_triangle_s(s, ce, cn, 40, 45, -40);
        double t = v.t_arrive_s - v.t_depart_s;
        cr_log_info("isochrones, current %.1f/%.1f: %.4f h vs %.4f h (%+.4f %%)", ce, cn, t / 3600,
                    t_expect / 3600, 100 * (t / t_expect - 1));
        cr_assert_float_eq(t, t_expect, 0.005 * t_expect, "%.1f s vs %.1f s", t, t_expect);
        check_consistent(&v, &q);
        zm_voyage_free(&v);
        zm_leg_evaluator_destroy(ev);
        zm_forecast_destroy(fc);
    }
    zm_ship_destroy(s);
}

/* Outside the forecast: a departure before its first time, and a voyage
 * beyond its northern edge, are ZM_ENOTATTAINABLE with the reason. */
Test(isochrone, outside_forecast_is_blocked_with_reason, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, NULL);
    zm_error err = {0};
    zm_voyage v;
    zm_route_stats st;
    zm_route_request q = request(ev, 40, -40, 43, -40, 0.5);
    q.t_depart_s = T0 - 86400;
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "outside the forecast"), "%s", err.msg);
    cr_assert(strstr(err.msg, "2025-12-31"), "%s", err.msg);
    q = request(ev, 62, -40, 68, -40, 0.5);
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "outside the forecast"), "%s", err.msg);
    q = request(ev, 40, -40, 40, -40, 0.5);
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_EINVAL);
    q = request(ev, 40, -40, 43, -40, 0);
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_EINVAL);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* The synthetic North Atlantic storm (src/weather/synth.c) written to a
 * temporary file over 30-55 N, 75-40 W at 0.5 deg, 3-hourly for 4 days. */
static zm_forecast *storm_forecast(void)
{
    zm_synth_params p;
    zm_synth_defaults(&p, ZM_SYNTH_NORTH_ATLANTIC_STORM);
    p.lat_min_deg = 30;
    p.lat_max_deg = 55;
    p.lon_min_deg = -75;
    p.lon_max_deg = -40;
    p.res_deg = 0.5;
    p.duration_s = 96 * 3600;
    p.deflate_level = 0;
    char path[] = "/tmp/zm-iso-storm-XXXXXX";
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    close(fd);
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    zm_forecast_options fo;
    memset(&fo, 0, sizeof fo);
    fo.region.lat_min_deg = 30;
    fo.region.lat_max_deg = 55;
    fo.region.lon_min_deg = -75;
    fo.region.lon_max_deg = -40;
    zm_forecast *fc = NULL;
    const char *paths[1] = {path};
    cr_assert_eq(zm_forecast_open(paths, 1, &fo, &fc, NULL, &err), ZM_OK, "%s", err.msg);
    remove(path);
    return fc;
}

/* Graph search against isochrones in a moving storm (time-dependent
 * weather, seakeeping pruning): two routes round the storm, one west along
 * 37 N in the lower seas south of it before turning north-west (931 nm),
 * one north first and then west behind it (877 nm, 0.17 % faster once
 * polished). Both methods minimise the same arrival time through the same
 * leg evaluator and end in the same polish (src/routing/polish.c); the grid
 * search also polishes its best route away from the first (another basin).
 * Expected: the same optimum. Tolerance 0.1 % (the bound of either
 * method against the true optimum). Measured 2026-12-25: +0.008 % at 1 deg,
 * +0.006 % at 0.5 deg, -0.001 % at 0.25 deg (before the polish: +0.85,
 * +0.17, +0.14 %). */
Test(isochrone, agrees_with_the_grid_search_in_a_storm, .timeout = 300)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = storm_forecast();
    zm_leg_config cfg = test_leg_config(s, fc);
    cfg.seakeeping = 1;
    zm_leg_evaluator *ev = test_leg_evaluator(&cfg);
    zm_error err = {0};
    const double res[] = {1.0, 0.5, 0.25};
    double diff[3];
    for (int k = 0; k < 3; k++) {
        zm_route_request q = request(ev, 37, -50, 45, -64, res[k]);
        q.t_depart_s = 1768003200 + 12 * 3600; /* 2026-01-10T12Z */
        zm_voyage g, v;
        zm_route_stats gs, is;
        cr_assert_eq(zm_route_min_time(&q, &g, &gs, &err), ZM_OK, "%s", err.msg);
        cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &is, &err), ZM_OK, "%s", err.msg);
        double tg = (g.t_arrive_s - g.t_depart_s) / 3600, ti = (v.t_arrive_s - v.t_depart_s) / 3600;
        cr_log_info("storm at %.2f deg: graph %.3f h %.1f nm (%ld edges, %.2f s), isochrones "
                    "%.3f h %.1f nm (%ld legs, %.2f s), difference %+.3f %%",
                    res[k], tg, g.distance_m / NM, gs.edges_evaluated, gs.wall_s, ti,
                    v.distance_m / NM, is.edges_evaluated, is.wall_s, 100 * (ti / tg - 1));
        check_consistent(&v, &q);
        diff[k] = ti / tg - 1;
        cr_assert(fabs(diff[k]) < 0.001, "at %.2f deg: %.3f h vs %.3f h", res[k], ti, tg);
        /* no reported leg breaks a limit */
        for (int l = 0; l < v.nlegs; l++)
            cr_assert_neq(v.legs[l].safety, ZM_LEG_DANGER);
        zm_voyage_free(&g);
        zm_voyage_free(&v);
    }
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Land (GSHHG, 'l' coastline): from the Bay of Biscay to the western
 * Channel the geodesic crosses Brittany; the isochrone route goes round
 * the peninsula, and every leg, sampled every 500 m, stays in water. */
Test(isochrone, goes_round_brittany_never_over_land, .timeout = 120)
{
    if (access(ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_l.nc", R_OK) != 0) {
        cr_log_info("GSHHG not installed: skipped");
        return;
    }
    zm_landmask_opts lm;
    memset(&lm, 0, sizeof lm);
    lm.lat_min_deg = 45;
    lm.lat_max_deg = 51;
    lm.lon_min_deg = -8;
    lm.lon_max_deg = 0;
    lm.cell_deg = 0.02;
    lm.resolution = 'l';
    zm_landmask *land = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_landmask_create(&land, &lm, NULL, &err), ZM_OK, "%s", err.msg);
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, land);
    zm_route_request q = request(ev, 47.0, -4.5, 49.6, -3.5, 0.25);
    cr_assert_neq(zm_landmask_segment(land, 47.0, -4.5, 49.6, -3.5, 0, NULL, NULL), ZM_GEO_WATER,
                  "the geodesic should cross Brittany");
    zm_voyage v;
    zm_route_stats st;
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_OK, "%s", err.msg);
    double geo;
    zm_geo_inverse(47.0, -4.5, 49.6, -3.5, &geo, NULL, NULL, NULL);
    cr_log_info("round Brittany: %.1f nm (geodesic %.1f nm), %d legs, %ld legs evaluated",
                v.distance_m / NM, geo / NM, v.nlegs, st.edges_evaluated);
    double west = 0;
    for (int k = 0; k < v.nlegs; k++) {
        const zm_leg *l = &v.legs[k];
        west = fmin(west, l->lon_end_deg);
        int n = (int)ceil(l->distance_m / 500) + 1;
        double la[2048], lo[2048];
        cr_assert(n <= 2048);
        cr_assert_eq(zm_geo_points(l->lat_start_deg, l->lon_start_deg, l->lat_end_deg,
                                   l->lon_end_deg, n < 2 ? 2 : n, la, lo, &err),
                     ZM_OK);
        for (int i = 0; i < (n < 2 ? 2 : n); i++)
            cr_assert(zm_landmask_is_water(land, la[i], lo[i]), "leg %d: land at %.3f, %.3f", k,
                      la[i], lo[i]);
    }
    /* round the peninsula: west of its westernmost point, Pointe de Corsen
     * (4.79 W; the route may take the channel inside Ouessant) */
    cr_assert(west < -4.8, "westernmost %.2f E", west);
    check_consistent(&v, &q);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
    zm_landmask_destroy(land);
}

/* zermelo route --method isochrone: the route and its JSON; an unknown
 * method and isochrones with the fuel objective are usage errors (exit 2). */
Test(isochrone, cli_method_option, .timeout = 120)
{
    run *r = zm("synth --scenario uniform-current --current 0.5 --current-to 90 "
                "--region 40,46,-30,-20 --res 0.5 --hours 48 --out /tmp/zm-iso-cli.nc");
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    r = zm("route --ship ships/bulker-185.ship --forecast /tmp/zm-iso-cli.nc --from 42,-28 "
           "--to 44,-23 --depart 2026-01-10T06:00Z --resolution 0.5 --json --quiet "
           "--method isochrone --out /tmp/zm-iso-cli.csv");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    cr_assert(strstr(r->out, "\"minimum time (isochrones)\""), "%s", r->out);
    cr_assert(strstr(r->out, "\"legs\"") && strstr(r->out, "\"great_circle\""), "%s", r->out);
    free(r);
    cr_assert(access("/tmp/zm-iso-cli.csv", R_OK) == 0, "CSV written");
    r = zm("route --ship ships/bulker-185.ship --forecast /tmp/zm-iso-cli.nc --from 42,-28 "
           "--to 44,-23 --depart 2026-01-10T06:00Z --method dijkstra");
    cr_assert_eq(r->code, 2, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "--method"), "%s", r->err);
    free(r);
    r = zm("route --ship ships/bulker-185.ship --forecast /tmp/zm-iso-cli.nc --from 42,-28 "
           "--to 44,-23 --depart 2026-01-10T06:00Z --method isochrone --objective fuel "
           "--eta 2026-01-11T06:00Z");
    cr_assert_eq(r->code, 2, "exit %d: %s", r->code, r->err);
    free(r);
    remove("/tmp/zm-iso-cli.nc");
    remove("/tmp/zm-iso-cli.csv");
}

/* Waiting (helpers.h, passing_band_forecast): an 8 m band across the only
 * way for about two days; the isochrones, like the grid search
 * (test_route.c, storm_band_is_waited_out), are blocked without waiting and
 * wait at the band's edge when allowed, crossing after the seas fall below
 * the operator's 4 m (T0 + 48 h). The isochrones wait in steps of their time
 * step (two 0.5 deg cells at the service speed, about 4.1 h) where the grid
 * search waits in 3 h steps: their arrivals agree within one isochrone step
 * and 1 %. */
Test(isochrone, storm_band_is_waited_out, .timeout = 180)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = passing_band_forecast();
    zm_leg_evaluator *ev = passing_band_evaluator(s, fc);
    zm_error err = {0};
    zm_route_request q = request(ev, 40, -40, 40, -30, 0.5);
    q.t_depart_s = T0;
    zm_voyage v, g;
    zm_route_stats st;
    zm_isochrone_opts used;
    cr_assert_eq(zm_route_isochrone(&q, NULL, &used, &v, &st, &err), ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "wave height beyond the limit"), "%s", err.msg);
    q.max_wait_s = 48 * 3600.0;
    cr_assert_eq(zm_route_isochrone(&q, NULL, &used, &v, &st, &err), ZM_OK, "%s", err.msg);
    double waited = check_passing_band_waited(&v, ev);
    cr_assert_eq(zm_route_min_time(&q, &g, &st, &err), ZM_OK, "%s", err.msg);
    double ti = (v.t_arrive_s - T0) / 3600, tg = (g.t_arrive_s - T0) / 3600;
    cr_log_info("isochrones waited %.1f h, arrival T0 + %.2f h; grid search T0 + %.2f h "
                "(isochrone step %.2f h)",
                waited / 3600, ti, tg, used.time_step_s / 3600);
    cr_assert(fabs(ti - tg) <= used.time_step_s / 3600 + 0.01 * tg,
              "isochrones T0 + %.2f h, "
              "grid T0 + %.2f h",
              ti, tg);
    zm_voyage_free(&g);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Waypoints: one isochrone search per segment, each leaving on arrival at
 * the last waypoint. The route is the two segments planned alone, leg for
 * leg; it passes the waypoint exactly, and in a calm sea its length is the
 * two geodesics' within the 0.01 % of calm_sea_follows_the_geodesic (the
 * fronts of a calm sea are circles, every point of a sector as far from the
 * departure: the tie goes to the point nearer the destination; before it
 * did, the second segment was 0.35 % long). */
Test(isochrone, via_waypoint_segments, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, NULL);
    zm_route_request q = request(ev, 40, -40, 41, -35, 0.25);
    q.nvia = 1;
    q.via_lat_deg[0] = 42;
    q.via_lon_deg[0] = -38;
    zm_voyage v, seg[2];
    zm_route_stats st;
    zm_error err = {0};
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_OK, "%s", err.msg);
    check_consistent(&v, &q);
    cr_assert_eq(st.searches, 2);
    zm_route_request q0 = request(ev, 40, -40, 42, -38, 0.25);
    cr_assert_eq(zm_route_isochrone(&q0, NULL, NULL, &seg[0], &st, &err), ZM_OK, "%s", err.msg);
    zm_route_request q1 = request(ev, 42, -38, 41, -35, 0.25);
    q1.t_depart_s = seg[0].t_arrive_s;
    cr_assert_eq(zm_route_isochrone(&q1, NULL, NULL, &seg[1], &st, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(v.nlegs, seg[0].nlegs + seg[1].nlegs);
    for (int k = 0; k < v.nlegs; k++) {
        const zm_leg *l = k < seg[0].nlegs ? &seg[0].legs[k] : &seg[1].legs[k - seg[0].nlegs];
        cr_assert(v.legs[k].lat_end_deg == l->lat_end_deg &&
                      v.legs[k].lon_end_deg == l->lon_end_deg && v.legs[k].t_end_s == l->t_end_s &&
                      v.legs[k].fuel_kg == l->fuel_kg,
                  "leg %d differs from the segment's", k);
    }
    cr_assert(v.legs[seg[0].nlegs - 1].lat_end_deg == 42 &&
              v.legs[seg[0].nlegs - 1].lon_end_deg == -38);
    double a, b;
    cr_assert_eq(zm_geo_inverse(40, -40, 42, -38, &a, NULL, NULL, &err), ZM_OK);
    cr_assert_eq(zm_geo_inverse(42, -38, 41, -35, &b, NULL, NULL, &err), ZM_OK);
    cr_log_info("through the waypoint: %.4f nm against the geodesics' %.4f nm (segments %.4f and "
                "%.4f nm against %.4f and %.4f)",
                v.distance_m / NM, (a + b) / NM, seg[0].distance_m / NM, seg[1].distance_m / NM,
                a / NM, b / NM);
    cr_assert(v.distance_m >= (a + b) * (1 - 1e-9) && v.distance_m <= (a + b) * 1.0001,
              "%.4f nm against %.4f nm", v.distance_m / NM, (a + b) / NM);
    /* a waypoint on the departure: an error naming the segment */
    q.via_lat_deg[0] = 40;
    q.via_lon_deg[0] = -40;
    zm_voyage w;
    cr_assert_neq(zm_route_isochrone(&q, NULL, NULL, &w, &st, &err), ZM_OK);
    cr_assert(strstr(err.msg, "segment 1 of 2"), "%s", err.msg);
    zm_voyage_free(&seg[0]);
    zm_voyage_free(&seg[1]);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}
