/* Router correctness on synthetic forecasts built in memory: calm sea
 * follows the geodesic (Karney, PROJ), uniform current matches the vector
 * triangle, the totals equal a re-evaluation of the legs, and the search is
 * deterministic.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include "support/route_fixtures.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/zermelo.h"

#define NM 1852.0

static zm_leg_evaluator *evaluator(const zm_ship *s, const zm_forecast *fc)
{
    zm_leg_config cfg = test_leg_config(s, fc);
    return test_leg_evaluator(&cfg);
}

static zm_route_request request(const zm_leg_evaluator *ev, double la1, double lo1, double la2,
                                double lo2, int nb)
{
    return zt_route_request(ev, la1, lo1, la2, lo2, 0.25, nb);
}

/* The service rating and 80/60/45/30 % of it, as `zermelo route` uses
 * them (zm_leg_reduced_settings; their number in *nsettings), pieces of
 * 10 nm. */
static zm_leg_evaluator *reduced_evaluator(const zm_ship *s, const zm_forecast *fc, int *nsettings)
{
    zm_leg_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ship = s;
    cfg.forecast = fc;
    cfg.substep_m = 10 * NM;
    zm_engine_setting base = zm_speed_default_setting(s);
    cfg.nsettings = zm_leg_reduced_settings(&base, cfg.settings);
    zm_leg_evaluator *ev = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_leg_evaluator_create(&cfg, &ev, &err), ZM_OK, "%s", err.msg);
    *nsettings = cfg.nsettings;
    return ev;
}

/* Calm sea: the fastest route is the geodesic. Along a meridian the grid
 * holds the geodesic exactly (length to 1e-6); on a diagonal the grid path's
 * excess length is bounded by the angular resolution of the neighbourhood:
 * with 32 directions the worst case between two directions is 0.5 %
 * (1/cos of half the largest gap, 11.3 deg: (2 sin 5.65 / sin 11.3) - 1). */
Test(route, calm_sea_follows_the_geodesic, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc);
    zm_error err = {0};
    zm_voyage v;
    zm_route_stats st;
    zm_route_request q = request(ev, 40, -40, 45, -40, 16);
    cr_assert_eq(zm_route_min_time(&q, &v, &st, &err), ZM_OK, "%s", err.msg);
    double geo, a1, a2;
    zm_geo_inverse(40, -40, 45, -40, &geo, &a1, &a2, NULL);
    cr_assert_float_eq(v.distance_m, geo, 1e-6 * geo, "%.1f vs %.1f m", v.distance_m, geo);
    zm_voyage_free(&v);

    q = request(ev, 40, -40, 43.3, -33.1, 32);
    cr_assert_eq(zm_route_min_time(&q, &v, &st, &err), ZM_OK, "%s", err.msg);
    zm_geo_inverse(40, -40, 43.3, -33.1, &geo, &a1, &a2, NULL);
    cr_log_info("diagonal: route %.2f nm, geodesic %.2f nm (+%.3f %%), %ld expansions",
                v.distance_m / NM, geo / NM, 100 * (v.distance_m / geo - 1), st.expansions);
    cr_assert(v.distance_m >= geo * (1 - 1e-9) && v.distance_m <= 1.005 * geo);
    /* Totals equal the sum over the legs (re-evaluated by the leg evaluator). */
    double fuel = 0, dist = 0;
    for (int k = 0; k < v.nlegs; k++) {
        fuel += v.legs[k].fuel_kg;
        dist += v.legs[k].distance_m;
        if (k)
            cr_assert_float_eq(v.legs[k].t_start_s, v.legs[k - 1].t_end_s, 1e-6);
    }
    cr_assert_float_eq(v.fuel_kg, fuel, 1e-9 * fuel);
    cr_assert_float_eq(v.distance_m, dist, 1e-9 * dist);
    /* Deterministic: the same inputs give the same route bit for bit. */
    zm_voyage w;
    cr_assert_eq(zm_route_min_time(&q, &w, &st, &err), ZM_OK);
    cr_assert_eq(w.nlegs, v.nlegs);
    for (int k = 0; k < v.nlegs; k++)
        cr_assert(memcmp(&w.legs[k], &v.legs[k], sizeof w.legs[k]) == 0);
    zm_voyage_free(&w);
    /* ... and the grid path itself is the same with one and with three
     * threads evaluating the edges */
    zm_voyage g1, g3;
    zm_route_request q1 = q, q3 = q;
    q1.grid_path_only = q3.grid_path_only = 1;
    q3.threads = 3;
    cr_assert_eq(zm_route_min_time(&q1, &g1, &st, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_route_min_time(&q3, &g3, &st, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(g1.nlegs, g3.nlegs);
    for (int k = 0; k < g1.nlegs; k++)
        cr_assert(memcmp(&g1.legs[k], &g3.legs[k], sizeof g1.legs[k]) == 0, "leg %d differs", k);
    zm_voyage_free(&g1);
    zm_voyage_free(&g3);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Uniform current: the route stays straight, and its duration is the
 * distance over the ground speed of the vector triangle, with the speed
 * through water from the full solver on that track (the relative wind in a
 * current differs from calm water, so the solver, not the calm speed, gives
 * it). Tolerance 0.5 % (issue 5): the response model's error bound. */
Test(route, uniform_current_matches_vector_triangle, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    const double cur[2][2] = {{0.0, 0.8}, {0.6, -0.7}}; /* east, north: along; cross and against */
    for (int c = 0; c < 2; c++) {
        zm_forecast *fc = uniform_forecast(cur[c][0], cur[c][1]);
        zm_leg_evaluator *ev = evaluator(s, fc);
        zm_error err = {0};
        zm_voyage v;
        zm_route_stats st;
        zm_route_request q = request(ev, 40, -40, 45, -40, 16);
        cr_assert_eq(zm_route_min_time(&q, &v, &st, &err), ZM_OK, "%s", err.msg);
        /* vector triangle: ground speed along the track */
        double ce = cur[c][0], cn = cur[c][1];
        double t_expect = zt_vector_triangle_s(s, ce, cn, 40, 45, -40);
        double t = v.t_arrive_s - v.t_depart_s;
        cr_log_info("current %.1f/%.1f: %.4f h vs %.4f h", ce, cn, t / 3600, t_expect / 3600);
        cr_assert_float_eq(t, t_expect, 0.005 * t_expect, "%.1f s vs %.1f s", t, t_expect);
        zm_voyage_free(&v);
        zm_leg_evaluator_destroy(ev);
        zm_forecast_destroy(fc);
    }
    zm_ship_destroy(s);
}

/* A destination outside the forecast blocks every route, with a message
 * that says why and where. */
Test(route, outside_forecast_is_blocked_with_reason, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc);
    zm_error err = {0};
    zm_voyage v;
    zm_route_stats st;
    zm_route_request q = request(ev, 62, -40, 68, -40, 16); /* beyond 65 N */
    cr_assert_eq(zm_route_min_time(&q, &v, &st, &err), ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "outside the forecast"), "%s", err.msg);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Minimum fuel at a deadline (Lagrangian relaxation): arrives by the
 * deadline, burns less than the minimum-time route, and says when the
 * deadline is impossible. Settings: the service rating and 80/60/45/30 % of
 * it, as `zermelo route` uses them. Calm sea along a meridian, where the
 * grid holds the geodesic exactly. */
Test(route, minimum_fuel_meets_the_deadline, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    int nsettings;
    zm_leg_evaluator *ev = reduced_evaluator(s, fc, &nsettings);
    zm_error err = {0};
    zm_route_request q = request(ev, 40, -40, 43, -40, 16);
    q.resolution_deg = 0.5;
    zm_voyage fast, eco;
    zm_route_stats st;
    cr_assert_eq(zm_route_min_time(&q, &fast, &st, &err), ZM_OK, "%s", err.msg);
    double T = fast.t_arrive_s - fast.t_depart_s;
    double eta = fast.t_depart_s + 1.25 * T;
    cr_assert_eq(zm_route_min_fuel(&q, eta, &eco, &st, &err), ZM_OK, "%s", err.msg);
    cr_log_info("min time %.2f h %.2f t; min fuel %.2f h %.2f t (deadline %.2f h), %d searches",
                T / 3600, fast.fuel_kg / 1000, (eco.t_arrive_s - eco.t_depart_s) / 3600,
                eco.fuel_kg / 1000, 1.25 * T / 3600, st.searches);
    cr_assert(eco.t_arrive_s <= eta, "arrives after the deadline");
    /* the weight search's stopping rule (route_fuel.c: 0.25 % of the duration,
     * or a bracket within 1 % of lambda, where five discrete settings leave
     * steps in the arrival): within 2 % of the deadline */
    cr_assert(eta - eco.t_arrive_s < 0.02 * 1.25 * T, "arrives %.2f h early",
              (eta - eco.t_arrive_s) / 3600);
    cr_assert(eco.fuel_kg < 0.9 * fast.fuel_kg, "%.1f vs %.1f kg", eco.fuel_kg, fast.fuel_kg);
    cr_assert(eco.warnings.count >= 1 && strstr(eco.warnings.text[0], "Lagrangian"));
    zm_voyage none;
    cr_assert_eq(zm_route_min_fuel(&q, fast.t_depart_s + 0.8 * T, &none, &st, &err),
                 ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "deadline cannot be met"), "%s", err.msg);
    /* A grid finer than 0.25 deg: the weight placed on 1 deg, then 0.25 deg,
     * then the grid (route_fuel.c); the same rules hold. */
    zm_route_request q2 = q;
    q2.resolution_deg = 0.2;
    zm_voyage fast2, eco2;
    cr_assert_eq(zm_route_min_time(&q2, &fast2, &st, &err), ZM_OK, "%s", err.msg);
    double T2 = fast2.t_arrive_s - fast2.t_depart_s, eta2 = fast2.t_depart_s + 1.25 * T2;
    cr_assert_eq(zm_route_min_fuel(&q2, eta2, &eco2, &st, &err), ZM_OK, "%s", err.msg);
    cr_log_info("0.2 deg: min time %.2f h; min fuel %.2f h %.2f t, %d searches", T2 / 3600,
                (eco2.t_arrive_s - eco2.t_depart_s) / 3600, eco2.fuel_kg / 1000, st.searches);
    cr_assert(eco2.t_arrive_s <= eta2 && eta2 - eco2.t_arrive_s < 0.02 * 1.25 * T2,
              "arrives %.2f h early", (eta2 - eco2.t_arrive_s) / 3600);
    cr_assert(eco2.fuel_kg < 0.9 * fast2.fuel_kg);
    /* A deadline so loose that the least fuel at any speed (lambda 0: the
     * lowest setting all the way) meets it: that route. */
    zm_voyage slow, loose;
    cr_assert_eq(
        zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, nsettings - 1, 10 * NM, &slow, &err), ZM_OK,
        "%s", err.msg);
    double eta3 = slow.t_arrive_s + 0.5 * T;
    cr_assert_eq(zm_route_min_fuel(&q, eta3, &loose, &st, &err), ZM_OK, "%s", err.msg);
    cr_log_info("loose deadline: %.2f h %.2f t; the great circle at the lowest setting %.2f h "
                "%.2f t",
                (loose.t_arrive_s - loose.t_depart_s) / 3600, loose.fuel_kg / 1000,
                (slow.t_arrive_s - slow.t_depart_s) / 3600, slow.fuel_kg / 1000);
    cr_assert(loose.t_arrive_s <= eta3);
    cr_assert(loose.fuel_kg <= slow.fuel_kg * (1 + 1e-9), "%.1f vs %.1f kg", loose.fuel_kg,
              slow.fuel_kg);
    zm_voyage_free(&slow);
    zm_voyage_free(&loose);
    zm_voyage_free(&fast2);
    zm_voyage_free(&eco2);
    zm_voyage_free(&fast);
    zm_voyage_free(&eco);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* --via: in a calm sea the route through a waypoint is the two geodesics
 * (their sum within the grid's 0.5 % angular bound of test
 * calm_sea_follows_the_geodesic), it passes the waypoint exactly (a grid
 * node), and the baselines go through it too. The rhumb line along a
 * parallel is longer than the great circle by the known amount (RhumbSolve
 * vs GeodSolve, tests/test_geography.c); sailed in calm water at the same
 * setting it takes longer in proportion. */
Test(route, via_waypoint_and_baselines, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc);
    zm_route_request q = request(ev, 40, -40, 40, -30, 32);
    q.resolution_deg = 0.5;
    q.nvia = 1;
    q.via_lat_deg[0] = 42;
    q.via_lon_deg[0] = -35;
    zm_voyage v, gc, rl;
    zm_route_stats st;
    zm_error err = {0};
    cr_assert_eq(zm_route_min_time(&q, &v, &st, &err), ZM_OK, "%s", err.msg);
    double s1, s2;
    cr_assert_eq(zm_geo_inverse(40, -40, 42, -35, &s1, NULL, NULL, &err), ZM_OK);
    cr_assert_eq(zm_geo_inverse(42, -35, 40, -30, &s2, NULL, NULL, &err), ZM_OK);
    cr_assert(v.distance_m >= s1 + s2 - 1 && v.distance_m <= 1.005 * (s1 + s2),
              "via route %.1f m vs geodesics %.1f m", v.distance_m, s1 + s2);
    int passes = 0;
    for (int k = 0; k < v.nlegs; k++)
        passes |=
            fabs(v.legs[k].lat_end_deg - 42) < 1e-9 && fabs(v.legs[k].lon_end_deg + 35) < 1e-9;
    cr_assert(passes, "the route does not pass the waypoint");
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 0, 10 * NM, &gc, &err), ZM_OK,
                 "%s", err.msg);
    cr_assert(fabs(gc.distance_m - (s1 + s2)) < 1e-3 * (s1 + s2), "%.1f vs %.1f", gc.distance_m,
              s1 + s2);
    cr_assert(v.t_arrive_s <= gc.t_arrive_s + 0.005 * (gc.t_arrive_s - gc.t_depart_s));
    zm_voyage_free(&gc);
    zm_voyage_free(&v);

    q.nvia = 0;
    q.lat_to_deg = 45;
    q.lat_from_deg = 45;
    q.lon_from_deg = 0 - 40;
    q.lon_to_deg = -10;
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 0, 10 * NM, &gc, &err), ZM_OK);
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_RHUMB, 0, 10 * NM, &rl, &err), ZM_OK, "%s",
                 err.msg);
    double sr, sg;
    cr_assert_eq(zm_rhumb_inverse(45, -40, 45, -10, &sr, NULL, &err), ZM_OK);
    cr_assert_eq(zm_geo_inverse(45, -40, 45, -10, &sg, NULL, NULL, &err), ZM_OK);
    /* the sailed rhumb line is chords of the loxodrome: a hair shorter */
    cr_assert(rl.distance_m <= sr + 1 && rl.distance_m > sr - 1e-4 * sr, "%.1f vs %.1f",
              rl.distance_m, sr);
    cr_assert(fabs(gc.distance_m - sg) < 1, "%.1f vs %.1f", gc.distance_m, sg);
    double ratio = (rl.t_arrive_s - rl.t_depart_s) / (gc.t_arrive_s - gc.t_depart_s);
    cr_assert(fabs(ratio - rl.distance_m / gc.distance_m) < 1e-3, "time ratio %.5f, length %.5f",
              ratio, rl.distance_m / gc.distance_m);
    for (int k = 1; k < rl.nlegs; k++)
        cr_assert(fabs(rl.legs[k].cog_rad - rl.legs[0].cog_rad) < 2e-3,
                  "rhumb line course changes: leg %d", k);
    zm_voyage_free(&gc);
    zm_voyage_free(&rl);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Pareto front in calm water with five settings: the fastest point is the
 * minimum-time route, every later point arrives later and burns strictly
 * less (non-dominated, sorted), and the slowest is at the lowest setting
 * (in calm water fuel per mile falls with speed, so lambda = 0 picks it). */
Test(route, pareto_front_is_non_dominated, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    int nsettings;
    zm_leg_evaluator *ev = reduced_evaluator(s, fc, &nsettings);
    zm_error err = {0};
    zm_route_request q = request(ev, 40, -40, 42, -38, 16);
    q.resolution_deg = 0.5;
    zm_voyage *p, fast;
    int np;
    zm_route_stats st;
    cr_assert_eq(zm_route_min_time(&q, &fast, &st, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_route_pareto(&q, 6, &p, &np, &st, &err), ZM_OK, "%s", err.msg);
    cr_assert(np >= 3, "only %d points", np);
    cr_assert(fabs(p[0].t_arrive_s - fast.t_arrive_s) < 1e-6 &&
              fabs(p[0].fuel_kg - fast.fuel_kg) < 1e-6);
    for (int k = 1; k < np; k++)
        cr_assert(p[k].t_arrive_s > p[k - 1].t_arrive_s && p[k].fuel_kg < p[k - 1].fuel_kg,
                  "point %d: %.0f s %.1f kg after %.0f s %.1f kg", k, p[k].t_arrive_s, p[k].fuel_kg,
                  p[k - 1].t_arrive_s, p[k - 1].fuel_kg);
    zm_voyage slow;
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 4, 10 * NM, &slow, &err), ZM_OK);
    cr_assert(p[np - 1].fuel_kg <= 1.005 * slow.fuel_kg, "slowest %.1f kg vs 30 %% GC %.1f kg",
              p[np - 1].fuel_kg, slow.fuel_kg);
    for (int k = 0; k < np; k++)
        zm_voyage_free(&p[k]);
    free(p);
    zm_voyage_free(&slow);
    zm_voyage_free(&fast);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

Test(route, storm_band_is_waited_out, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = passing_band_forecast();
    zm_leg_evaluator *ev = passing_band_evaluator(s, fc);
    zm_error err = {0};
    zm_route_request q = request(ev, 40, -40, 40, -30, 16);
    q.t_depart_s = 1767225600;
    q.resolution_deg = 0.5;
    zm_voyage v;
    zm_route_stats st;
    cr_assert_eq(zm_route_min_time(&q, &v, &st, &err), ZM_ENOTATTAINABLE);
    cr_assert(strstr(err.msg, "wave height beyond the limit"), "%s", err.msg);
    q.max_wait_s = 48 * 3600.0;
    cr_assert_eq(zm_route_min_time(&q, &v, &st, &err), ZM_OK, "%s", err.msg);
    double waited = check_passing_band_waited(&v, ev);
    cr_log_info("waited %.1f h, arrival T0 + %.1f h", waited / 3600,
                (v.t_arrive_s - 1767225600) / 3600);
    /* the great circle waits too */
    zm_voyage gc;
    cr_assert_eq(zm_route_baseline(&q, ZM_BASELINE_GREAT_CIRCLE, 0, 10 * NM, &gc, &err), ZM_OK,
                 "%s", err.msg);
    cr_assert(gc.t_arrive_s >= v.t_arrive_s - 1,
              "the route (T0 + %.2f h) is worse than its baseline (T0 + %.2f h)",
              (v.t_arrive_s - 1767225600) / 3600, (gc.t_arrive_s - 1767225600) / 3600);
    zm_voyage_free(&gc);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* A forecast of 1 m seas of 10 s period but for one grid point of 60 s (a
 * swell beyond the speed model's range of T1, 30 s, seastate.h) at 42 N 40
 * W: a leg there is outside the response model's tables (ZM_OUTSIDE_PERIOD)
 * and the full solver refuses the sea state: an error, not a block, which
 * stops the search. */
static zm_forecast *one_bad_point_forecast(void)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    zm_field t1 = test_field(ZM_ROLE_T1);
    for (int t = 0; t < t1.nt; t++)
        for (int k = 0; k < 46 * 91; k++)
            t1.data[(size_t)t * 46 * 91 + k] = k == (42 - 20) * 91 + (-40 + 80) ? 60.0f : 10.0f;
    cr_assert_eq(zm_forecast_add_field(fc, &t1, &err), ZM_OK, "%s", err.msg);
    add_uniform_field(fc, ZM_ROLE_HS, 1);
    add_uniform_field(fc, ZM_ROLE_WAVE_FROM, 0);
    add_uniform_field(fc, ZM_ROLE_WIND_U, 0);
    add_uniform_field(fc, ZM_ROLE_WIND_V, 0);
    add_uniform_field(fc, ZM_ROLE_CURRENT_U, 0);
    add_uniform_field(fc, ZM_ROLE_CURRENT_V, 0);
    return fc;
}

/* An edge that fails (the solver's error, not a block) reaches the user
 * with its cause, the leg (where, when, at which setting) and the piece
 * where it failed; the same message with 1 and 4 search threads, and from
 * the isochrone method. Before, the search dropped the edge's message and
 * the user read "value out of range". */
Test(route, failing_edge_message_reaches_the_user, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = one_bad_point_forecast();
    zm_leg_evaluator *ev = evaluator(s, fc);
    zm_voyage v;
    zm_route_stats st;
    zm_route_request q = request(ev, 40, -40, 45, -40, 16);
    char first[ZM_ERROR_MSG_LEN] = "";
    for (int threads = 1; threads <= 4; threads += 3) {
        zm_error err = {0};
        q.threads = threads;
        int rc = zm_route_min_time(&q, &v, &st, &err);
        cr_assert_eq(rc, ZM_ERANGE, "rc %d: %s", rc, err.msg);
        cr_assert_eq(err.code, ZM_ERANGE);
        cr_log_info("%d thread(s): %s", threads, err.msg);
        cr_assert(strstr(err.msg, "route search: leg ") == err.msg, "%s", err.msg);
        cr_assert(strstr(err.msg, "leaving 2026-01-01T"), "%s", err.msg);
        cr_assert(strstr(err.msg, "at setting 1 of 1 (power "), "%s", err.msg);
        cr_assert(strstr(err.msg, ", piece at 4"), "%s", err.msg);
        cr_assert(strstr(err.msg, "40.00 W at 2026-01-01T"), "%s", err.msg);
        cr_assert(strstr(err.msg, ": mean wave period T1 "), "%s", err.msg);
        cr_assert(strstr(err.msg, "is outside the model's range 0-30 s"), "%s", err.msg);
        if (threads == 1)
            snprintf(first, sizeof first, "%s", err.msg);
        else
            cr_assert_str_eq(err.msg, first);
    }
    zm_error err = {0};
    q.threads = 0;
    cr_assert_eq(zm_route_isochrone(&q, NULL, NULL, &v, &st, &err), ZM_ERANGE, "%s", err.msg);
    cr_log_info("isochrones: %s", err.msg);
    cr_assert(strstr(err.msg, "isochrones: leg ") == err.msg, "%s", err.msg);
    cr_assert(strstr(err.msg, "is outside the model's range 0-30 s"), "%s", err.msg);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}
