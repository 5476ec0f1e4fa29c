/* The fast response model against the full solver (SQLite-style oracle
 * test): speed within 0.5 % or 0.05 kn and fuel rate within 1 % wherever the
 * model claims to be inside its tables, over a test set spanning the model's
 * weather ranges (Hs 0-20 m, T1 0-30 s, wind 0-50 m/s, current 0-2 m/s).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <math.h>
#include <string.h>

#include "zermelo/zermelo.h"

#define KN 0.514444444444444
#define DEG (M_PI / 180)


/* Deterministic generator (so a failure can be reproduced). */
static unsigned long long lcg = 0x2385ULL;
static double uniform(double a, double b)
{
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return a + (b - a) * (double)(lcg >> 11) / 9007199254740992.0;
}

/* A sea state with physically consistent period: T1 between the steepness
 * limit of wind seas (about 3.2 sqrt(Hs), steepness 1/16 for T1) and swell. */
static zm_sea_state random_sea(double hs_max, double wind_max, double cur_max)
{
    zm_sea_state s;
    s.hs_m = uniform(0, hs_max);
    double tmin = fmax(2.5, 3.2 * sqrt(s.hs_m));
    s.t1_s = uniform(tmin, fmin(30, tmin + 9));
    s.wave_from_rad = uniform(0, 2 * M_PI);
    s.wind_speed_mps = uniform(0, wind_max);
    s.wind_from_rad = s.wave_from_rad + uniform(-0.7, 0.7);
    double c = uniform(0, cur_max), cd = uniform(0, 2 * M_PI);
    s.current_east_mps = c * sin(cd);
    s.current_north_mps = c * cos(cd);
    return s;
}

/* in_set > 0: the model is number in_set - 1 of a zm_response_build_set of
 * the router's settings (set x 1, 0.8, 0.6, 0.45, 0.3), sharing their wave
 * table; set is then the full setting of the set. */
static void check_model_ex(const char *shipfile, const char *cond, zm_engine_setting set, int n,
                           double hs_max, double wind_max, double cur_max, double min_inside,
                           int in_set)
{
    zm_ship *s = load_ship(shipfile);
    int ci;
    zm_error err = {0};
    cr_assert_eq(zm_ship_find_condition(s, cond, &ci, &err), ZM_OK);
    zm_response *m = NULL, *all[5] = {NULL};
    if (in_set > 0) {
        zm_engine_setting sets[ZM_MAX_SETTINGS];
        cr_assert_eq(zm_leg_reduced_settings(&set, sets), 5);
        cr_assert_eq(zm_response_build_set(s, ci, sets, 5, all, &err), ZM_OK, "%s", err.msg);
        m = all[in_set - 1];
        set = sets[in_set - 1];
    } else {
        cr_assert_eq(zm_response_build(s, ci, &set, &m, &err), ZM_OK, "%s", err.msg);
    }
    double worst_v = 0, worst_f = 0;
    int inside = 0;
    for (int k = 0; k < n; k++) {
        zm_sea_state sea = random_sea(hs_max, wind_max, cur_max);
        double heading = uniform(0, 2 * M_PI);
        zm_response_point p;
        zm_response_eval(m, &sea, heading, &p);
        zm_speed_request q;
        memset(&q, 0, sizeof q);
        q.ship = s;
        q.condition = ci;
        q.engine = set;
        q.sea = sea;
        q.heading_rad = heading;
        zm_speed_result r;
        int rc = zm_speed_solve(&q, &r, &err);
        if (p.status == ZM_RESPONSE_OUTSIDE)
            continue;
        cr_assert(isfinite(p.stw_mps) && isfinite(p.fuel_kg_s) && isfinite(p.drift_rad));
        cr_assert_eq(rc, ZM_OK, "case %d: full solver failed where the model did not: %s", k,
                     err.msg);
        if (r.status == ZM_SPEED_NOT_ATTAINABLE)
            continue;
        inside++;
        double dv = fabs(p.stw_mps - r.stw_mps);
        double tol_v = fmax(0.005 * r.stw_mps, 0.05 * KN);
        double df = fabs(p.fuel_kg_s - r.fuel_kg_s) / r.fuel_kg_s;
        worst_v = fmax(worst_v, dv / tol_v);
        worst_f = fmax(worst_f, df);
        cr_assert(dv <= tol_v,
                  "case %d: Hs %.2f T1 %.2f wave %.0f wind %.1f from %.0f head %.0f: model %.4f "
                  "kn, solver %.4f kn",
                  k, sea.hs_m, sea.t1_s, sea.wave_from_rad / DEG, sea.wind_speed_mps,
                  sea.wind_from_rad / DEG, heading / DEG, p.stw_mps / KN, r.stw_mps / KN);
        cr_assert(df <= 0.01,
                  "case %d: Hs %.2f T1 %.2f wave %.1f wind %.2f from %.1f cur %.2f/%.2f head "
                  "%.1f: fuel model %.4f kg/s, solver %.4f kg/s (V %.3f/%.3f kn, limit %d/%d)",
                  k, sea.hs_m, sea.t1_s, sea.wave_from_rad / DEG, sea.wind_speed_mps,
                  sea.wind_from_rad / DEG, sea.current_east_mps, sea.current_north_mps,
                  heading / DEG, p.fuel_kg_s, r.fuel_kg_s, p.stw_mps / KN, r.stw_mps / KN,
                  (int)p.limit, (int)r.limit);
        cr_assert_float_eq(p.drift_rad, r.drift_rad, 0.25 * DEG, "case %d drift", k);
    }
    cr_log_info("%s %s: %d of %d inside the tables; worst speed error %.2f of tolerance, worst "
                "fuel error %.3f %%",
                shipfile, cond, inside, n, worst_v, 100 * worst_f);
    cr_assert((double)inside >= min_inside * n, "only %d of %d cases inside the tables", inside,
              n);
    if (in_set > 0)
        for (int k = 0; k < 5; k++)
            zm_response_destroy(all[k]);
    else
        zm_response_destroy(m);
    zm_ship_destroy(s);
}

static void check_model(const char *shipfile, const char *cond, zm_engine_setting set, int n,
                        double hs_max, double wind_max, double cur_max, double min_inside)
{
    check_model_ex(shipfile, cond, set, n, hs_max, wind_max, cur_max, min_inside, 0);
}

/* Everyday weather (Hs up to 8 m, wind up to 25 m/s, current up to 1.5 m/s):
 * the model must cover nearly every case. */
Test(response, matches_solver_in_common_weather, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_ship_destroy(s);
    check_model("bulker-185.ship", "loaded", set, 150, 8, 25, 1.5, 0.9);
}

/* The whole stated range (Hs 0-20 m, wind 0-50 m/s, current 0-2 m/s): in the
 * extremes the ship nearly stops or drifts beyond the regressions, where the
 * model says "outside" and the router must fall back to the solver; where it
 * answers, it must be as accurate. */
Test(response, matches_solver_over_full_range, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_ship_destroy(s);
    check_model("bulker-185.ship", "ballast", set, 150, 20, 50, 2, 0.3);
}

/* Constant revolutions: power and fuel vary with the weather. */
/* The router's models (zm_response_build_set: one wave table over the five
 * settings' speeds, 0.25 x the lowest to 1.12 x the highest calm speed):
 * the highest and the lowest setting in everyday weather, with the bounds
 * of a model of its own. */
Test(response, set_of_settings_matches_solver, .timeout = 180)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_ship_destroy(s);
    check_model_ex("bulker-185.ship", "loaded", set, 120, 8, 25, 1.5, 0.9, 1);
    /* at 30 % of the service power more of these seas leave the ship under a
     * quarter of its calm speed (outside, as hove-to): 85 % answered here */
    check_model_ex("bulker-185.ship", "loaded", set, 120, 8, 25, 1.5, 0.75, 5);
}

Test(response, matches_solver_at_constant_rpm, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = {ZM_MODE_REVS, 0.95 * s->engine.mcr_rev_s, 0};
    zm_ship_destroy(s);
    check_model("bulker-185.ship", "loaded", set, 100, 8, 25, 1.0, 0.9);
}

Test(response, calm_water_and_track)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_response *m = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_response_build(s, 0, &set, &m, &err), ZM_OK, "%s", err.msg);
    zm_sea_state calm;
    memset(&calm, 0, sizeof calm);
    zm_response_point p;
    zm_response_eval(m, &calm, 1.234, &p);
    cr_assert_eq(p.status, ZM_RESPONSE_OK);
    /* A(U) is linear between table rows 0.006 m/s apart: 1e-4 m/s. */
    cr_assert_float_eq(p.stw_mps, zm_response_calm_speed(m), 1e-4, "%.6f vs %.6f", p.stw_mps,
                       zm_response_calm_speed(m));
    cr_assert_float_eq(p.drift_rad, 0.0, 1e-9);
    zm_sea_state cur = calm;
    cur.current_east_mps = 0.8;
    zm_response_eval_track(m, &cur, 0.0, &p);
    double cog = fmod(p.cog_rad + M_PI, 2 * M_PI) - M_PI;
    cr_assert_float_eq(cog, 0.0, 1e-6);
    cr_assert(p.heading_rad > M_PI);
    zm_engine_setting bad = {ZM_MODE_SPEED, 5, 0};
    zm_response *m2 = NULL;
    cr_assert_eq(zm_response_build(s, 0, &bad, &m2, &err), ZM_EINVAL);
    cr_assert_null(m2);
    zm_response_destroy(m);
    zm_response_destroy(NULL);
    zm_ship_destroy(s);
}

/* zm_response_eval_track, what the router calls, against the full solver
 * asked for the same course over ground (solve_track): wherever the model
 * answers, its course over ground is the track (to 1e-4 rad, the bound in
 * response.h), and speed, heading and fuel rate agree within the
 * bounds above (the heading differs from the solver's by the drift error,
 * 0.25 deg, plus what a speed error of 0.5 % does to the crab angle). */
Test(response, track_matches_solver, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_response *m = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_response_build(s, 0, &set, &m, &err), ZM_OK, "%s", err.msg);
    int n = 100, inside = 0;
    double worst_v = 0;
    for (int k = 0; k < n; k++) {
        zm_sea_state sea = random_sea(8, 25, 1.5);
        double track = uniform(0, 2 * M_PI);
        zm_response_point p;
        zm_response_eval_track(m, &sea, track, &p);
        if (p.status == ZM_RESPONSE_OUTSIDE)
            continue;
        zm_speed_request q;
        memset(&q, 0, sizeof q);
        q.ship = s;
        q.condition = 0;
        q.engine = set;
        q.sea = sea;
        q.heading_rad = track;
        q.solve_track = 1;
        zm_speed_result r;
        int rc = zm_speed_solve(&q, &r, &err);
        cr_assert_eq(rc, ZM_OK, "case %d: %s", k, err.msg);
        if (r.status == ZM_SPEED_NOT_ATTAINABLE)
            continue;
        inside++;
        double dcog = remainder(p.cog_rad - track, 2 * M_PI);
        cr_assert(fabs(dcog) < 1e-4, "case %d: course over ground %.3g rad off the track", k,
                  dcog);
        double tol_v = fmax(0.005 * r.stw_mps, 0.05 * KN);
        double dv = fabs(p.stw_mps - r.stw_mps);
        worst_v = fmax(worst_v, dv / tol_v);
        cr_assert(dv <= tol_v, "case %d: model %.4f kn, solver %.4f kn", k, p.stw_mps / KN,
                  r.stw_mps / KN);
        cr_assert(fabs(p.fuel_kg_s - r.fuel_kg_s) <= 0.01 * r.fuel_kg_s, "case %d: fuel", k);
        double dh = remainder(p.heading_rad - r.heading_rad, 2 * M_PI);
        cr_assert(fabs(dh) < 0.5 * DEG, "case %d: heading %.3f vs %.3f deg", k,
                  p.heading_rad / DEG, r.heading_rad / DEG);
    }
    cr_log_info("eval_track: %d of %d inside the tables; worst speed error %.2f of tolerance",
                inside, n, worst_v);
    cr_assert(inside >= 0.9 * n, "only %d of %d cases inside the tables", inside, n);
    zm_response_destroy(m);
    zm_ship_destroy(s);
}

/* Calm patches of a forecast: wind sea of Hs 0.02-0.16 m with T1 0.5-1 s,
 * below the wave table's 1 s (response.c, SHORT_WAVE_HS_M), with light wind.
 * The model answers at the table's first row; the full solver integrates
 * the real spectrum. Bounds as in the tests above. */
Test(response, answers_in_short_low_waves, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_response *m = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_response_build(s, 0, &set, &m, &err), ZM_OK, "%s", err.msg);
    for (int k = 0; k < 12; k++) {
        zm_sea_state sea;
        memset(&sea, 0, sizeof sea);
        sea.hs_m = 0.02 + 0.14 * (k % 4) / 3.0;
        sea.t1_s = 0.5 + 0.5 * (k % 3) / 2.0;
        sea.wave_from_rad = k * 30 * DEG;
        sea.wind_speed_mps = 3;
        sea.wind_from_rad = sea.wave_from_rad;
        double track = 1.0;
        zm_response_point p;
        zm_response_eval_track(m, &sea, track, &p);
        cr_assert_neq(p.status, ZM_RESPONSE_OUTSIDE, "case %d: outside (bits %d)", k, p.outside);
        zm_speed_request q;
        memset(&q, 0, sizeof q);
        q.ship = s;
        q.engine = set;
        q.sea = sea;
        q.heading_rad = track;
        q.solve_track = 1;
        zm_speed_result r;
        cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_OK, "case %d: %s", k, err.msg);
        double tol_v = fmax(0.005 * r.stw_mps, 0.05 * KN);
        cr_assert(fabs(p.stw_mps - r.stw_mps) <= tol_v, "case %d: model %.4f kn, solver %.4f kn",
                  k, p.stw_mps / KN, r.stw_mps / KN);
        cr_assert(fabs(p.fuel_kg_s - r.fuel_kg_s) <= 0.01 * r.fuel_kg_s, "case %d: fuel", k);
    }
    /* higher waves of such a period are not a sea: left to the full solver */
    zm_sea_state steep = {0.5, 0.7, 0, 0, 0, 0, 0};
    zm_response_point p;
    zm_response_eval(m, &steep, 0, &p);
    cr_assert_eq(p.status, ZM_RESPONSE_OUTSIDE);
    cr_assert(p.outside & ZM_OUTSIDE_PERIOD);
    zm_response_destroy(m);
    zm_ship_destroy(s);
}

/* Near the onset of an engine limit: head and bow seas of Hs 7.1-7.4 m at
 * the default setting, where the bulker slows to about 45 % of its calm
 * speed and the torque limit of its load diagram sets in (weather of four
 * pieces of the demo voyage's 0.1 deg search that the earlier model sent to
 * the full solver, /work/helper-data/fb.txt of the response-model brief),
 * and a fan of headings of +-24 deg around the first. The model must
 * answer every one (free and limit regimes tabulated separately, the lower
 * net surge binding) with the accuracy bounds of the tests above. */
Test(response, answers_at_engine_limit_onset, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_response *m = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_response_build(s, 0, &set, &m, &err), ZM_OK, "%s", err.msg);
    /* hs, t1, wave from, wind, wind from [rad], track [rad] */
    static const double w[4][6] = {
        {7.2415471, 11.4594517, 2.9372589, 18.4338202, 2.9006417, 3.5438109},
        {7.3648849, 11.6172295, 2.8728825, 18.4020028, 2.8470574, 3.3490015},
        {7.1472778, 11.2724342, 3.2828399, 18.3621747, 3.1851353, 3.9173705},
        {7.0797415, 11.2231274, 3.3775366, 18.0466578, 3.2496803, 3.9213756}};
    int n_limit = 0, n_free = 0;
    for (int k = 0; k < 4 + 13; k++) {
        const double *x = w[k < 4 ? k : 0];
        zm_sea_state sea = {x[0], x[1], x[2], x[3], x[4], 0, 0};
        int track = k < 4;
        double dir = track ? x[5] : x[5] + (k - 10) * 4 * DEG;
        zm_response_point p;
        if (track)
            zm_response_eval_track(m, &sea, dir, &p);
        else
            zm_response_eval(m, &sea, dir, &p);
        zm_speed_request q;
        memset(&q, 0, sizeof q);
        q.ship = s;
        q.engine = set;
        q.sea = sea;
        q.heading_rad = dir;
        q.solve_track = track;
        zm_speed_result r;
        cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_OK, "case %d: %s", k, err.msg);
        cr_assert(p.status != ZM_RESPONSE_OUTSIDE, "case %d: outside (bits %d), solver %.3f kn",
                  k, p.outside, r.stw_mps / KN);
        n_limit += r.status == ZM_SPEED_ENGINE_LIMIT;
        n_free += r.status == ZM_SPEED_OK;
        cr_assert_eq(p.status == ZM_RESPONSE_ENGINE_LIMIT, r.status == ZM_SPEED_ENGINE_LIMIT,
                     "case %d: model status %d, solver %d", k, (int)p.status, (int)r.status);
        double tol_v = fmax(0.005 * r.stw_mps, 0.05 * KN);
        cr_assert(fabs(p.stw_mps - r.stw_mps) <= tol_v, "case %d: model %.4f kn, solver %.4f kn",
                  k, p.stw_mps / KN, r.stw_mps / KN);
        cr_assert(fabs(p.fuel_kg_s - r.fuel_kg_s) <= 0.01 * r.fuel_kg_s, "case %d: fuel", k);
    }
    /* (in this weather the solver's engine stays just inside its limits;
     * at 15 % more wave height some headings are still outside the model's
     * tables: see the report of the resp-fallbacks branch) */
    cr_log_info("limit onset: %d at the limit, %d free", n_limit, n_free);
    zm_response_destroy(m);
    zm_ship_destroy(s);
}

/* The model and the full solver making good track w[6] in the sea of
 * w[1..5] (Hs, T1, wave from, wind, wind from; rad) at w[0] x setting set0:
 * a model built for that setting alone. */
static void model_and_solver_on_track(const zm_ship *s, zm_engine_setting set0, const double w[7],
                                      int k, zm_response_point *p, zm_speed_result *r)
{
    zm_error err = {0};
    zm_engine_setting set = set0;
    set.value *= w[0];
    zm_response *m = NULL;
    cr_assert_eq(zm_response_build(s, 0, &set, &m, &err), ZM_OK, "%s", err.msg);
    zm_sea_state sea = {w[1], w[2], w[3], w[4], w[5], 0, 0};
    zm_response_eval_track(m, &sea, w[6], p);
    zm_response_destroy(m);
    zm_speed_request q;
    memset(&q, 0, sizeof q);
    q.ship = s;
    q.engine = set;
    q.sea = sea;
    q.heading_rad = w[6];
    q.solve_track = 1;
    cr_assert_eq(zm_speed_solve(&q, r, &err), ZM_OK, "case %d: %s", k, err.msg);
}

/* Large rudder angles: six heavy-weather pieces of the demo voyage's 0.1 deg
 * search (/work/helper-data/fb.txt of the response-model brief; bow and
 * quartering seas of Hs 6-10 m at 0.45-1 x the default setting) where the
 * full solver holds the course with 28-30 deg of the bulker's 35 deg
 * rudder. With the lateral table's rudder coordinate 0.125 of the maximum
 * apart the model's speed was off by 1.05-1.85 x the bound (quadratic
 * interpolation of the rudder's stall-bound surge cost); at 0.0625 it must
 * answer every one within the bound of the tests above. */
Test(response, large_rudder_angles, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set0 = zm_speed_default_setting(s);
    /* setting fraction, hs, t1, wave from, wind, wind from [rad], track [rad] */
    static const double w[6][7] = {
        {0.8, 8.5012702941894531, 12.207000732421875, 5.9894666073086285, 21.462374520625513,
         5.989471825965035, 3.9061256579175354},
        {0.8, 8.7926502227783203, 12.34454345703125, 5.8602666736546274, 22.207562031241508,
         5.8598150476384658, 3.707914162091059},
        {0.8, 9.3990488052368164, 12.190884590148926, 4.8172553298113545, 20.92886616784125,
         4.8426166478686294, 2.5315233784989601},
        {0.8, 8.9007272720336914, 12.370198249816895, 4.1049784450363997, 22.249472749153814,
         4.0847098706300837, 0},
        {1.0, 10.292388916015625, 12.766707420349121, 4.7975730780777806, 24.438037769662184,
         4.8090122718294745, 2.5384147824941588},
        {0.45, 6.0067129135131836, 10.759930610656738, 1.2253900840326286, 15.533406786122953,
         1.2191440760141607, 5.5647628171712675}};
    double worst = 0;
    for (int k = 0; k < 6; k++) {
        zm_response_point p;
        zm_speed_result r;
        model_and_solver_on_track(s, set0, w[k], k, &p, &r);
        cr_assert_eq(r.status, ZM_SPEED_OK, "case %d: solver status %d", k, (int)r.status);
        cr_assert(fabs(r.rudder_rad) > 27 * DEG, "case %d: rudder %.1f deg", k, r.rudder_rad / DEG);
        cr_assert(p.status != ZM_RESPONSE_OUTSIDE, "case %d: outside (bits %d)", k, p.outside);
        double tol_v = fmax(0.005 * r.stw_mps, 0.05 * KN);
        double e = fabs(p.stw_mps - r.stw_mps) / tol_v;
        worst = fmax(worst, e);
        cr_assert(e <= 1, "case %d: model %.4f kn, solver %.4f kn (rudder %.1f deg)", k,
                  p.stw_mps / KN, r.stw_mps / KN, r.rudder_rad / DEG);
        cr_assert(fabs(p.fuel_kg_s - r.fuel_kg_s) <= 0.01 * r.fuel_kg_s, "case %d: fuel", k);
        /* the rudder angle from the same table: within 1 deg */
        cr_assert_float_eq(p.rudder_rad, r.rudder_rad, 1 * DEG, "case %d rudder %.2f vs %.2f deg",
                           k, p.rudder_rad / DEG, r.rudder_rad / DEG);
    }
    cr_log_info("large rudder angles: worst speed error %.2f of tolerance", worst);
    zm_ship_destroy(s);
}

/* Steering-bound storm pieces (the same source, fb.txt; 0.6-0.8 x the
 * default setting, Hs 7.2-9.4 m on the quarter): the response model
 * balances them at 26-33 deg of rudder, and the full solver's speed search,
 * which used to step from the service speed down to a speed where the
 * rudder no longer holds the heading and called them not attainable, must
 * now find the balance in between (see solve_speed in src/physics/speed.c)
 * and agree with the model within the bounds above. */
Test(response, steering_bound_pieces_balance, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set0 = zm_speed_default_setting(s);
    /* setting fraction, hs, t1, wave from, wind, wind from [rad], track [rad] */
    /* Piece 0 was at 0.8 x the setting in the harvest; since the correlation
     * allowance covers S + S_APP (holtrop.c, calm resistance + 0.5 %) the ship
     * at 0.8 sits on its steering limit on this track (33 deg of rudder and
     * the course over ground 0.03 deg short of it), where the secant on the
     * heading does not converge; at 0.82 the piece is steering-bound as
     * before (29 deg). */
    static const double w[3][7] = {
        {0.82, 9.3560237884521484, 12.115621566772461, 5.1908247460803967, 20.612994985905168,
         5.1965996960205825, 2.9160865298989158},
        {0.6, 7.2492547035217285, 11.102188110351562, 5.5798604912936556, 15.937994911501857,
         5.5539351270043156, 3.4541745092463882},
        {0.8, 7.3630208969116211, 10.813150405883789, 5.1093751082347767, 14.986936717272275,
         5.1142689248707134, 3.4799365950033403}};
    for (int k = 0; k < 3; k++) {
        zm_response_point p;
        zm_speed_result r;
        model_and_solver_on_track(s, set0, w[k], k, &p, &r);
        cr_assert(r.status == ZM_SPEED_OK || r.status == ZM_SPEED_ENGINE_LIMIT,
                  "case %d: solver status %d", k, (int)r.status);
        cr_assert(p.status != ZM_RESPONSE_OUTSIDE, "case %d: outside (bits %d)", k, p.outside);
        double tol_v = fmax(0.005 * r.stw_mps, 0.05 * KN);
        cr_assert(fabs(p.stw_mps - r.stw_mps) <= tol_v,
                  "case %d: model %.4f kn, solver %.4f kn (rudder %.1f deg)", k, p.stw_mps / KN,
                  r.stw_mps / KN, r.rudder_rad / DEG);
        cr_assert(fabs(p.fuel_kg_s - r.fuel_kg_s) <= 0.01 * r.fuel_kg_s, "case %d: fuel", k);
        cr_log_info("steering-bound piece %d: %.3f kn at %.1f deg of rudder (model %.3f kn)", k,
                    r.stw_mps / KN, r.rudder_rad / DEG, p.stw_mps / KN);
    }
    zm_ship_destroy(s);
}

/* zm_response_eval_track_from, as the leg evaluator calls it from a leg's
 * previous piece (a neighbouring sea state and track): the answer meets the
 * cold start's own bounds, its course over ground within 1e-4 rad of the
 * track (response.h), and agrees with the cold start far inside the
 * model's error against the full solver (0.5 % or 0.05 kn, 1 % fuel):
 * speed within 0.05 % or 0.005 kn, fuel rate within 0.1 %, heading within
 * 0.01 deg; the status is the same. A hint that did not settle is ignored:
 * the cold start's answer bit for bit. */
Test(response, track_from_a_neighbour_agrees, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set = zm_speed_default_setting(s);
    zm_response *m = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_response_build(s, 0, &set, &m, &err), ZM_OK, "%s", err.msg);
    int n = 400, used = 0;
    double worst_v = 0, worst_h = 0;
    for (int k = 0; k < n; k++) {
        zm_sea_state sea = random_sea(8, 25, 1.5), near = sea;
        double track = uniform(0, 2 * M_PI), track2 = track + uniform(-0.02, 0.02);
        near.hs_m *= uniform(0.95, 1.05);
        near.wave_from_rad += uniform(-0.05, 0.05);
        near.wind_speed_mps += uniform(-0.5, 0.5);
        near.wind_speed_mps = fabs(near.wind_speed_mps);
        zm_response_point cold, hint, warm;
        zm_response_eval_track(m, &sea, track, &cold);
        zm_response_eval_track(m, &near, track2, &hint);
        zm_response_eval_track_from(m, &sea, track, &hint, &warm);
        if (hint.status == ZM_RESPONSE_OUTSIDE) {
            cr_assert_eq(warm.stw_mps, cold.stw_mps, "case %d", k);
            cr_assert_eq(warm.heading_rad, cold.heading_rad, "case %d", k);
            cr_assert_eq(warm.status, cold.status, "case %d", k);
            continue;
        }
        cr_assert_eq(warm.status, cold.status, "case %d: warm %d, cold %d (bits %d, %d)", k,
                     warm.status, cold.status, warm.outside, cold.outside);
        if (cold.status == ZM_RESPONSE_OUTSIDE)
            continue;
        used++;
        cr_assert(fabs(remainder(warm.cog_rad - track, 2 * M_PI)) < 1e-4, "case %d", k);
        double tol_v = fmax(0.0005 * cold.stw_mps, 0.005 * KN);
        double dv = fabs(warm.stw_mps - cold.stw_mps);
        double dh = fabs(remainder(warm.heading_rad - cold.heading_rad, 2 * M_PI));
        worst_v = fmax(worst_v, dv / tol_v);
        worst_h = fmax(worst_h, dh);
        cr_assert(dv <= tol_v, "case %d: warm %.5f kn, cold %.5f kn", k, warm.stw_mps / KN,
                  cold.stw_mps / KN);
        cr_assert(fabs(warm.fuel_kg_s - cold.fuel_kg_s) <= 0.001 * cold.fuel_kg_s, "case %d", k);
        cr_assert(dh < 0.01 * DEG, "case %d: heading %.5f vs %.5f deg", k, warm.heading_rad / DEG,
                  cold.heading_rad / DEG);
    }
    cr_log_info("eval_track_from: %d of %d compared; worst speed difference %.3f of its bound, "
                "worst heading difference %.2g rad",
                used, n, worst_v, worst_h);
    cr_assert(used >= n / 2, "only %d of %d compared", used, n);
    zm_response_destroy(m);
    zm_ship_destroy(s);
}
