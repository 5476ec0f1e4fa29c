/* Route refinement (NLopt Subplex): on a calm sea it takes a grid route
 * towards the geodesic, around land it keeps every leg in water with the
 * safety distance, at a deadline it saves fuel and still arrives in time,
 * it is never worse than the route it was given, and it is deterministic.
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
#define T0 1767225600.0 /* 2026-01-01T00Z */


/* nsettings: 1 (the service rating) or 5 (100/80/60/45/30 % of it, as
 * `zermelo route` uses them). */
static zm_leg_evaluator *evaluator(const zm_ship *s, const zm_forecast *fc, int nsettings,
                                   const zm_landmask *land)
{
    zm_leg_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ship = s;
    cfg.forecast = fc;
    cfg.land = land;
    cfg.coast_distance_m = 2 * NM;
    cfg.substep_m = 10 * NM;
    zm_engine_setting base = zm_speed_default_setting(s);
    zm_leg_reduced_settings(&base, cfg.settings); /* the first nsettings of them */
    cfg.nsettings = nsettings;
    zm_leg_evaluator *ev = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_leg_evaluator_create(&cfg, &ev, &err), ZM_OK, "%s", err.msg);
    return ev;
}

static zm_route_request request(const zm_leg_evaluator *ev, double la1, double lo1, double la2,
                                double lo2, double res)
{
    zm_route_request q = zt_route_request(ev, la1, lo1, la2, lo2, res, 32);
    q.grid_path_only = 1; /* the grid path, not a baseline that beats it: what refinement improves */
    return q;
}

static zm_voyage copy_voyage(const zm_voyage *v)
{
    zm_voyage w = *v;
    w.legs = malloc((size_t)v->nlegs * sizeof *w.legs);
    cr_assert(w.legs);
    memcpy(w.legs, v->legs, (size_t)v->nlegs * sizeof *w.legs);
    return w;
}

/* Every leg starts where and when the previous one ends, and the totals are
 * the sums of the legs. */
static void check_contiguous(const zm_voyage *v)
{
    double fuel = 0, dist = 0;
    for (int k = 0; k < v->nlegs; k++) {
        fuel += v->legs[k].fuel_kg;
        dist += v->legs[k].distance_m;
        if (k) {
            cr_assert_eq(v->legs[k].t_start_s, v->legs[k - 1].t_end_s);
            cr_assert_eq(v->legs[k].lat_start_deg, v->legs[k - 1].lat_end_deg);
            cr_assert_eq(v->legs[k].lon_start_deg, v->legs[k - 1].lon_end_deg);
        }
    }
    cr_assert_float_eq(v->fuel_kg, fuel, 1e-9 * fuel);
    cr_assert_float_eq(v->distance_m, dist, 1e-9 * dist);
    cr_assert_eq(v->t_arrive_s, v->legs[v->nlegs - 1].t_end_s);
}

/* Calm sea, a diagonal: the 32-direction grid path is longer than the
 * geodesic (Karney, via PROJ) by a fraction of a percent, and the fastest
 * route in calm water is the geodesic, so the geodesic's time (the great
 * circle at the same setting) is the lower bound. Refinement must shorten
 * the route, remove at least half of the excess time (moving turning
 * points across the track straightens the zigzag of grid directions), and
 * never go below the bound by more than the evaluator's rounding (1e-6). It
 * is deterministic: the same voyage and options give the same legs bit for
 * bit. */
Test(refine, calm_diagonal_approaches_the_geodesic, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, 1, NULL);
    zm_error err = {0};
    zm_voyage v, gc;
    zm_route_stats rs;
    zm_route_request q = request(ev, 40, -40, 43.3, -33.1, 0.25);
    q.raw_search = 1; /* the grid's own path: what the refinement is tested on (the polish
                         would leave it nothing to do) */
    cr_assert_eq(zm_route_min_time(&q, &v, &rs, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_route_great_circle(ev, 40, -40, 43.3, -33.1, q.t_depart_s, 0, 10 * NM, &gc,
                                       &err),
                 ZM_OK, "%s", err.msg);
    double t_gc = gc.t_arrive_s - gc.t_depart_s, t_grid = v.t_arrive_s - v.t_depart_s;
    zm_voyage w = copy_voyage(&v), u = copy_voyage(&v);
    /* Default: the grid nodes near the chord are merged away (here all of
     * them: the path never strays half a leg from the geodesic). */
    zm_refine_opts o;
    zm_refine_opts_init(&o);
    zm_refine_stats st;
    cr_assert_eq(zm_route_refine(ev, &o, &u, &st, &err), ZM_OK, "%s", err.msg);
    double t_ref = u.t_arrive_s - u.t_depart_s;
    cr_log_info("calm diagonal, merged: grid %.4f h (+%.3f %%), refined %.4f h (+%.4f %%), "
                "geodesic %.4f h; %d -> %d legs, %d turning points, %d evaluations",
                t_grid / 3600, 100 * (t_grid / t_gc - 1), t_ref / 3600,
                100 * (t_ref / t_gc - 1), t_gc / 3600, st.legs_before, st.legs_after,
                st.turning_points, st.evaluations);
    cr_assert(t_grid > t_gc * 1.001, "the grid path is not longer than the geodesic");
    cr_assert(st.improved && t_ref - t_gc < 0.5 * (t_grid - t_gc));
    cr_assert(t_ref > t_gc * (1 - 1e-6));
    check_contiguous(&u);
    zm_voyage_free(&u);
    /* Every grid node a turning point (merge tolerance 1 m): the optimiser
     * itself must straighten the zigzag of grid directions. */
    o.simplify_m = 1;
    cr_assert_eq(zm_route_refine(ev, &o, &v, &st, &err), ZM_OK, "%s", err.msg);
    t_ref = v.t_arrive_s - v.t_depart_s;
    cr_log_info("calm diagonal, every node: refined %.4f h (+%.4f %%); %d turning points, %d "
                "evaluations, %d leg evaluations, %.2f s",
                t_ref / 3600, 100 * (t_ref / t_gc - 1), st.turning_points, st.evaluations,
                st.legs_evaluated, st.wall_s);
    cr_assert(st.turning_points >= 5, "%d turning points", st.turning_points);
    cr_assert(st.improved);
    cr_assert(t_ref < t_grid);
    cr_assert(t_ref - t_gc < 0.5 * (t_grid - t_gc), "excess %.1f s of %.1f s", t_ref - t_gc,
              t_grid - t_gc);
    cr_assert(t_ref > t_gc * (1 - 1e-6));
    cr_assert(v.distance_m < w.distance_m);
    cr_assert_float_eq(st.duration_before_s, t_grid, 1e-9);
    cr_assert_float_eq(st.duration_after_s, t_ref, 1e-9);
    cr_assert(v.warnings.count >= 1 && strstr(v.warnings.text[v.warnings.count - 1], "refined"));
    check_contiguous(&v);
    /* determinism */
    zm_refine_stats st2;
    cr_assert_eq(zm_route_refine(ev, &o, &w, &st2, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(w.nlegs, v.nlegs);
    for (int k = 0; k < v.nlegs; k++)
        cr_assert(memcmp(&w.legs[k], &v.legs[k], sizeof w.legs[k]) == 0);
    cr_assert_eq(st2.evaluations, st.evaluations);
    /* Refining the refined route again cannot make it worse. */
    cr_assert_eq(zm_route_refine(ev, &o, &w, &st2, &err), ZM_OK, "%s", err.msg);
    cr_assert(w.t_arrive_s <= v.t_arrive_s);
    zm_voyage_free(&w);
    zm_voyage_free(&gc);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* A straight route along a meridian (the grid holds the geodesic exactly)
 * cannot be improved: the route is kept as it was, with a note. */
Test(refine, geodesic_route_is_kept, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, 1, NULL);
    zm_error err = {0};
    zm_voyage v;
    zm_route_stats rs;
    zm_route_request q = request(ev, 40, -40, 42, -40, 0.25);
    cr_assert_eq(zm_route_min_time(&q, &v, &rs, &err), ZM_OK, "%s", err.msg);
    zm_voyage w = copy_voyage(&v);
    zm_refine_opts o;
    zm_refine_opts_init(&o);
    zm_refine_stats st;
    cr_assert_eq(zm_route_refine(ev, &o, &v, &st, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(st.improved, 0);
    cr_assert_eq(v.nlegs, w.nlegs);
    for (int k = 0; k < v.nlegs; k++)
        cr_assert(memcmp(&w.legs[k], &v.legs[k], sizeof w.legs[k]) == 0);
    cr_assert(v.warnings.count >= 1, "no note");
    zm_voyage_free(&w);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Around Brittany (GSHHG, 2 nm from the coast): from the Bay of Biscay to
 * the western Channel the geodesic crosses land, the grid route goes round
 * Ushant. Refinement pulls the turning points towards the coast, but every
 * refined leg must still be water with the safety distance — checked here
 * directly against the land mask, not through the evaluator — and the
 * route must not be slower. Skipped when GSHHG is absent. */
Test(refine, around_land_stays_in_water, .timeout = 180)
{
    FILE *g = fopen(ZM_GSHHG_DEFAULT_DIR "/binned_GSHHS_l.nc", "r");
    if (!g) {
        cr_log_info("GSHHG not installed: land case skipped");
        return;
    }
    fclose(g);
    zm_landmask_opts lo;
    memset(&lo, 0, sizeof lo);
    lo.lat_min_deg = 44;
    lo.lat_max_deg = 53;
    lo.lon_min_deg = -10;
    lo.lon_max_deg = 1;
    lo.cell_deg = 0.05;
    zm_landmask *land = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_landmask_create(&land, &lo, NULL, &err), ZM_OK, "%s", err.msg);
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, 1, land);
    cr_assert_neq(zm_landmask_segment(land, 47.0, -4.5, 49.6, -3.0, 2 * NM, NULL, NULL),
                  ZM_GEO_WATER, "the geodesic should cross Brittany");
    zm_voyage v;
    zm_route_stats rs;
    zm_route_request q = request(ev, 47.0, -4.5, 49.6, -3.0, 0.25);
    q.margin_deg = 2;
    cr_assert_eq(zm_route_min_time(&q, &v, &rs, &err), ZM_OK, "%s", err.msg);
    double t_grid = v.t_arrive_s - v.t_depart_s;
    zm_refine_opts o;
    zm_refine_opts_init(&o);
    zm_refine_stats st;
    cr_assert_eq(zm_route_refine(ev, &o, &v, &st, &err), ZM_OK, "%s", err.msg);
    double t_ref = v.t_arrive_s - v.t_depart_s;
    cr_log_info("around Brittany: grid %.3f h, refined %.3f h (%d turning points, %d "
                "evaluations, improved %d)",
                t_grid / 3600, t_ref / 3600, st.turning_points, st.evaluations, st.improved);
    cr_assert(t_ref <= t_grid);
    for (int k = 0; k < v.nlegs; k++) {
        const zm_leg *l = &v.legs[k];
        cr_assert_eq(zm_landmask_segment(land, l->lat_start_deg, l->lon_start_deg,
                                         l->lat_end_deg, l->lon_end_deg, 2 * NM, NULL, NULL),
                     ZM_GEO_WATER, "leg %d %.3f,%.3f -> %.3f,%.3f touches land", k,
                     l->lat_start_deg, l->lon_start_deg, l->lat_end_deg, l->lon_end_deg);
    }
    check_contiguous(&v);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
    zm_landmask_destroy(land);
}

/* Waves beyond the operator's limit (max Hs 3 m) over 41-43 N, 37-35 W,
 * calm elsewhere: the grid route goes round, refinement pulls it closer but
 * every leg must stay below the limit (the evaluator's Hs at every 10 nm
 * piece, reported as the leg's maximum). */
Test(refine, storm_limit_is_kept, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    add_uniform_field(fc, ZM_ROLE_T1, 8);
    add_uniform_field(fc, ZM_ROLE_WAVE_FROM, 0);
    add_uniform_field(fc, ZM_ROLE_WIND_U, 0);
    add_uniform_field(fc, ZM_ROLE_WIND_V, 0);
    add_uniform_field(fc, ZM_ROLE_CURRENT_U, 0);
    add_uniform_field(fc, ZM_ROLE_CURRENT_V, 0);
    zm_field f;
    memset(&f, 0, sizeof f);
    f.role = ZM_ROLE_HS;
    snprintf(f.file, sizeof f.file, "memory");
    snprintf(f.variable, sizeof f.variable, "hs");
    snprintf(f.units, sizeof f.units, "m");
    f.nt = 2;
    f.nlat = 46;
    f.nlon = 91;
    f.lat0_deg = 20;
    f.dlat_deg = 1;
    f.lon0_deg = -80;
    f.dlon_deg = 1;
    f.time_s = malloc(2 * sizeof *f.time_s);
    f.data = malloc(sizeof *f.data * 2 * 46 * 91);
    cr_assert(f.time_s && f.data);
    f.time_s[0] = T0;
    f.time_s[1] = T0 + 10 * 86400;
    for (int t = 0; t < 2; t++)
        for (int j = 0; j < 46; j++)
            for (int i = 0; i < 91; i++) {
                double la = 20 + j, lo = -80 + i;
                f.data[(t * 46 + j) * 91 + i] = la >= 41 && la <= 43 && lo >= -37 && lo <= -35
                                                    ? 6.0f
                                                    : 0.0f;
            }
    cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    zm_leg_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ship = s;
    cfg.forecast = fc;
    cfg.substep_m = 10 * NM;
    cfg.nsettings = 1;
    cfg.settings[0] = zm_speed_default_setting(s);
    cfg.max_hs_m = 3;
    zm_leg_evaluator *ev = NULL;
    cr_assert_eq(zm_leg_evaluator_create(&cfg, &ev, &err), ZM_OK, "%s", err.msg);
    zm_voyage v;
    zm_route_stats rs;
    zm_route_request q = request(ev, 42, -40, 42, -32, 0.25);
    cr_assert_eq(zm_route_min_time(&q, &v, &rs, &err), ZM_OK, "%s", err.msg);
    double t_grid = v.t_arrive_s - v.t_depart_s;
    zm_refine_opts o;
    zm_refine_opts_init(&o);
    zm_refine_stats st;
    cr_assert_eq(zm_route_refine(ev, &o, &v, &st, &err), ZM_OK, "%s", err.msg);
    double t_ref = v.t_arrive_s - v.t_depart_s;
    cr_log_info("storm: grid %.3f h, refined %.3f h, max Hs %.2f m (%d turning points, %d "
                "evaluations)",
                t_grid / 3600, t_ref / 3600, v.max_hs_m, st.turning_points, st.evaluations);
    cr_assert(t_ref <= t_grid);
    cr_assert(v.max_hs_m <= 3.0, "max Hs %.2f m", v.max_hs_m);
    for (int k = 0; k < v.nlegs; k++) {
        zm_leg_result r;
        const zm_leg *l = &v.legs[k];
        const zm_leg_request lq = {.lat1_deg = l->lat_start_deg,
                                   .lon1_deg = l->lon_start_deg,
                                   .lat2_deg = l->lat_end_deg,
                                   .lon2_deg = l->lon_end_deg,
                                   .t_depart_s = l->t_start_s};
        cr_assert_eq(zm_leg_evaluate(ev, &lq, &r, &err), ZM_OK);
        cr_assert_eq(r.block, ZM_BLOCK_NONE, "leg %d: %s", k, zm_block_name(r.block));
    }
    check_contiguous(&v);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Minimum fuel at a deadline: the Lagrangian search picks one of five
 * discrete settings per leg and arrives early; continuous settings (a
 * change of setting inside a leg) and moved turning points use the slack.
 * The refined route must arrive by the deadline and burn no more fuel; in
 * calm water fuel falls with speed (propeller law, P ~ V^3), so any slack
 * left gives a saving and the test asks for one. */
Test(refine, minimum_fuel_keeps_the_deadline, .timeout = 180)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, 5, NULL);
    zm_error err = {0};
    zm_voyage fast, eco;
    zm_route_stats rs;
    zm_route_request q = request(ev, 40, -40, 42.2, -36.3, 0.5);
    q.discrete_settings = 1; /* the evaluator's settings, for the refinement to start from */
    cr_assert_eq(zm_route_min_time(&q, &fast, &rs, &err), ZM_OK, "%s", err.msg);
    double T = fast.t_arrive_s - fast.t_depart_s;
    double eta = fast.t_depart_s + 1.3 * T;
    cr_assert_eq(zm_route_min_fuel(&q, eta, &eco, &rs, &err), ZM_OK, "%s", err.msg);
    double fuel0 = eco.fuel_kg, slack0 = eta - eco.t_arrive_s;
    zm_refine_opts o;
    zm_refine_opts_init(&o);
    o.objective = ZM_REFINE_FUEL;
    o.eta_s = eta;
    zm_refine_stats st;
    cr_assert_eq(zm_route_refine(ev, &o, &eco, &st, &err), ZM_OK, "%s", err.msg);
    cr_log_info("minimum fuel: %.3f t, %.2f h early -> %.3f t, %.2f h early (%d variables, %d "
                "evaluations, %.2f s)",
                fuel0 / 1000, slack0 / 3600, eco.fuel_kg / 1000,
                (eta - eco.t_arrive_s) / 3600, st.variables, st.evaluations, st.wall_s);
    cr_assert(eco.t_arrive_s <= eta, "arrives %.1f s late", eco.t_arrive_s - eta);
    cr_assert(eco.fuel_kg <= fuel0);
    cr_assert(st.improved && eco.fuel_kg < fuel0);
    cr_assert_float_eq(st.fuel_after_kg, eco.fuel_kg, 1e-9 * eco.fuel_kg);
    check_contiguous(&eco);
    /* Every grid node a turning point: positions and settings together. */
    zm_voyage_free(&eco);
    cr_assert_eq(zm_route_min_fuel(&q, eta, &eco, &rs, &err), ZM_OK, "%s", err.msg);
    o.simplify_m = 1;
    cr_assert_eq(zm_route_refine(ev, &o, &eco, &st, &err), ZM_OK, "%s", err.msg);
    cr_log_info("minimum fuel, every node: %.3f t -> %.3f t, %.2f h early (%d variables, %d "
                "evaluations, %.2f s)",
                fuel0 / 1000, eco.fuel_kg / 1000, (eta - eco.t_arrive_s) / 3600, st.variables,
                st.evaluations, st.wall_s);
    cr_assert(st.variables > 3);
    cr_assert(eco.t_arrive_s <= eta, "arrives %.1f s late", eco.t_arrive_s - eta);
    cr_assert(st.improved && eco.fuel_kg < fuel0);
    check_contiguous(&eco);
    zm_voyage_free(&fast);
    zm_voyage_free(&eco);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* Bad input: negative options, and a voyage that the evaluator does not
 * reproduce (a leg whose fuel was tampered with). */
Test(refine, bad_input_is_refused, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = uniform_forecast(0, 0);
    zm_leg_evaluator *ev = evaluator(s, fc, 1, NULL);
    zm_error err = {0};
    zm_voyage v;
    zm_route_stats rs;
    zm_route_request q = request(ev, 40, -40, 41, -39, 0.25);
    cr_assert_eq(zm_route_min_time(&q, &v, &rs, &err), ZM_OK, "%s", err.msg);
    zm_refine_opts o;
    zm_refine_opts_init(&o);
    o.radius_m = -1;
    cr_assert_eq(zm_route_refine(ev, &o, &v, NULL, &err), ZM_EINVAL);
    zm_refine_opts_init(&o);
    v.legs[0].fuel_kg *= 1.01;
    cr_assert_eq(zm_route_refine(ev, &o, &v, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "leg 1"), "%s", err.msg);
    zm_voyage_free(&v);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* zermelo route --refine: the JSON key 'refinement', never worse than the
 * grid route (its 'before'), and the route's duration is the 'after'. */
Test(refine, cli_route_refine_json, .timeout = 180)
{
    run *r = zm("synth --scenario uniform-current --current 0.5 --current-to 90 "
                "--region 40,46,-30,-20 --res 0.5 --hours 48 --out /tmp/zm-refine-cli.nc");
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    r = zm("route --ship ships/bulker-185.ship --forecast /tmp/zm-refine-cli.nc --from 42,-28 "
           "--to 44.3,-23.2 --depart 2026-01-10T06:00Z --resolution 0.5 --json --quiet "
           "--no-land --refine");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    const char *k = strstr(r->out, "\"refinement\"");
    cr_assert(k, "%s", r->out);
    double before = 0, after = 0, dur = 0;
    const char *b = strstr(k, "\"before\":"), *a = strstr(k, "\"after\":");
    const char *d = strstr(r->out, "\"duration_h\":");
    cr_assert(b && a && d);
    before = strtod(b + 9, NULL);
    after = strtod(a + 8, NULL);
    dur = strtod(d + 13, NULL);
    cr_log_info("cli: before %.4f h, after %.4f h", before, after);
    cr_assert(after <= before && after > 0.9 * before);
    cr_assert_float_eq(dur, after, 1e-3);
    free(r);
    remove("/tmp/zm-refine-cli.nc");
}
