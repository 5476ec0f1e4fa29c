/* Tests of the speed core: invariants of the PRESTAT balance and an external
 * yardstick (IMO MEPC.1/Circ.796 weather factor).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <math.h>
#include <string.h>

#include "zermelo/zermelo.h"

#define KN 0.514444444444444
#define DEG (M_PI / 180)


static zm_speed_request request(const zm_ship *s, const char *cond)
{
    zm_speed_request q;
    memset(&q, 0, sizeof q);
    q.ship = s;
    zm_error err = {0};
    cr_assert_eq(zm_ship_find_condition(s, cond, &q.condition, &err), ZM_OK, "%s", err.msg);
    q.engine = zm_speed_default_setting(s);
    return q;
}

static zm_speed_result solve(const zm_speed_request *q)
{
    zm_speed_result r;
    zm_error err = {0};
    int rc = zm_speed_solve(q, &r, &err);
    cr_assert_eq(rc, ZM_OK, "solve: %s", err.msg);
    cr_assert(isfinite(r.stw_mps) && isfinite(r.power_w) && isfinite(r.drift_rad) &&
              isfinite(r.rudder_rad));
    return r;
}

/* Calm water: the added forces vanish and the point is the self-propulsion
 * point, (1-t) T = R_T(V), P_B = service power (exact balance, solver
 * tolerances 1e-6 m/s on speed, so thrust and resistance agree to ~1e-5). */
Test(speed, calm_water_is_self_propulsion_point)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    zm_speed_result r = solve(&q);
    cr_assert_eq(r.status, ZM_SPEED_OK);
    cr_assert_float_eq(r.wave.x_n, 0.0, 1e-9);
    cr_assert_float_eq(r.wind.x_n, 0.0, 1e-6 * r.resistance_calm_n);
    cr_assert_float_eq(r.wind.y_n, 0.0, 1e-6 * r.resistance_calm_n);
    cr_assert_float_eq(fabs(r.drift_rad), 0.0, 1e-9);
    cr_assert_float_eq(fabs(r.rudder_rad), 0.0, 1e-9);
    double thrust_eff = (1 - r.thrust_deduction) * r.thrust_n;
    cr_assert_float_eq(thrust_eff, r.resistance_calm_n, 1e-4 * r.resistance_calm_n,
                       "(1-t)T %.1f vs R_T %.1f", thrust_eff, r.resistance_calm_n);
    cr_assert_float_eq(r.power_w, q.engine.value, 1e-6 * q.engine.value);
    /* A bulk carrier at its service rating in calm water: 12-17 kn (the paper
     * gives 14.6 kn service speed with sea margin, so calm speed is above it). */
    cr_assert(r.stw_mps / KN > 13.5 && r.stw_mps / KN < 17.5, "calm speed %.2f kn",
              r.stw_mps / KN);
    cr_assert_float_eq(r.sog_mps, r.stw_mps, 1e-12);
    zm_ship_destroy(s);
}

/* Mirror-symmetric weather gives mirrored drift and rudder angle and the same
 * speed (port/starboard symmetry of every model); tolerance: solver accuracy. */
Test(speed, mirrored_weather_mirrors_drift_and_rudder)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    q.sea.hs_m = 3.7;
    q.sea.t1_s = 7.3;
    q.sea.wind_speed_mps = 14.2;
    q.sea.wave_from_rad = 55 * DEG;
    q.sea.wind_from_rad = 70 * DEG;
    zm_speed_result a = solve(&q);
    q.sea.wave_from_rad = -55 * DEG;
    q.sea.wind_from_rad = -70 * DEG;
    zm_speed_result b = solve(&q);
    cr_assert_float_eq(a.stw_mps, b.stw_mps, 1e-5);
    cr_assert(fabs(a.drift_rad) > 1e-4, "beam-ish weather must cause drift");
    cr_assert_float_eq(a.drift_rad, -b.drift_rad, 1e-6);
    cr_assert_float_eq(a.rudder_rad, -b.rudder_rad, 1e-6);
    /* Wind and waves from starboard push the ship to port: drift to port. */
    cr_assert(a.drift_rad < 0, "drift %.3f deg", a.drift_rad / DEG);
    zm_ship_destroy(s);
}

/* In head seas the attainable speed falls monotonically with Hs, and falls
 * more in head than in following seas (physical expectation; PRESTAT Fig. 4). */
Test(speed, speed_falls_with_hs_and_more_in_head_seas)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    double prev = 1e9;
    for (int hs = 0; hs <= 8; hs++) {
        q.sea.hs_m = hs;
        q.sea.t1_s = hs ? 3.86 * sqrt((double)hs) : 0;
        q.sea.wave_from_rad = 0;
        zm_speed_result r = solve(&q);
        cr_assert(r.stw_mps < prev || hs == 0, "Hs %d m: %.3f kn not below %.3f kn", hs,
                  r.stw_mps / KN, prev / KN);
        prev = r.stw_mps;
        if (hs >= 2) {
            zm_speed_request f = q;
            f.sea.wave_from_rad = M_PI;
            zm_speed_result rf = solve(&f);
            cr_assert(rf.stw_mps > r.stw_mps, "Hs %d: following %.3f <= head %.3f kn", hs,
                      rf.stw_mps / KN, r.stw_mps / KN);
        }
    }
    zm_ship_destroy(s);
}

/* Constant-speed mode at the speed constant-power mode found gives back that
 * power and those revolutions (same balance solved two ways). */
Test(speed, constant_speed_and_constant_power_agree)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    q.sea.hs_m = 2.9;
    q.sea.t1_s = 6.6;
    q.sea.wave_from_rad = 20 * DEG;
    q.sea.wind_speed_mps = 11.3;
    q.sea.wind_from_rad = 35 * DEG;
    zm_speed_result p = solve(&q);
    zm_speed_request v = q;
    v.engine.mode = ZM_MODE_SPEED;
    v.engine.value = p.stw_mps;
    zm_speed_result r = solve(&v);
    cr_assert_float_eq(r.power_w, p.power_w, 1e-4 * p.power_w, "%.1f vs %.1f kW",
                       r.power_w / 1e3, p.power_w / 1e3);
    cr_assert_float_eq(r.prop_rev_s, p.prop_rev_s, 1e-5 * p.prop_rev_s);
    cr_assert_float_eq(r.drift_rad, p.drift_rad, 1e-6);
    /* and constant revolutions at those revolutions: the same speed */
    zm_speed_request n = q;
    n.engine.mode = ZM_MODE_REVS;
    n.engine.value = p.engine_rev_s;
    zm_speed_result rn = solve(&n);
    cr_assert_float_eq(rn.stw_mps, p.stw_mps, 1e-5);
    zm_ship_destroy(s);
}

/* An engine limit, once reached, binds: asking for more power than MCR gives
 * the power of the load-diagram limit, and raising the request further
 * changes nothing. */
Test(speed, engine_limit_binds)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    q.sea.hs_m = 5;
    q.sea.t1_s = 8.6;
    q.engine.mode = ZM_MODE_POWER;
    q.engine.value = 1.3 * s->engine.mcr_power_w;
    zm_speed_result a = solve(&q);
    cr_assert_eq(a.status, ZM_SPEED_ENGINE_LIMIT);
    cr_assert_neq(a.limit, ZM_LIMIT_NONE);
    cr_assert(a.power_w <= 1.0 * s->engine.mcr_power_w * (1 + 1e-6), "%.0f kW", a.power_w / 1e3);
    q.engine.value = 1.6 * s->engine.mcr_power_w;
    zm_speed_result b = solve(&q);
    cr_assert_float_eq(b.stw_mps, a.stw_mps, 1e-6);
    /* overload allows more, up to the overload ceiling */
    q.engine.overload = 1;
    zm_speed_result c = solve(&q);
    cr_assert(c.power_w > a.power_w && c.stw_mps > a.stw_mps);
    cr_assert(c.power_w <= s->engine.overload_power_frac * s->engine.mcr_power_w * (1 + 1e-6));
    /* constant speed beyond the engine: not attainable, never NaN */
    zm_speed_request v = q;
    v.engine.overload = 0;
    v.engine.mode = ZM_MODE_SPEED;
    v.engine.value = 19 * KN;
    zm_speed_result d = solve(&v);
    cr_assert_eq(d.status, ZM_SPEED_NOT_ATTAINABLE);
    zm_ship_destroy(s);
}

/* --track: the heading found makes good the wanted course over ground in a
 * cross current and beam wind; with a pure head current the ground speed is
 * the speed through water minus the current (vector triangle). */
Test(speed, track_mode_and_current_kinematics)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    q.sea.current_east_mps = 0.9; /* current to the east, ship wants to go north */
    q.sea.wind_speed_mps = 13;
    q.sea.wind_from_rad = 270 * DEG;
    q.heading_rad = 0;
    q.solve_track = 1;
    zm_speed_result r = solve(&q);
    double cog = fmod(r.cog_rad + M_PI, 2 * M_PI) - M_PI;
    cr_assert_float_eq(cog, 0.0, 1e-6, "cog %.6f deg", r.cog_rad / DEG);
    cr_assert(r.heading_rad > M_PI, "must head west of north, heading %.2f deg",
              r.heading_rad / DEG);
    zm_speed_request h = request(s, "loaded");
    h.sea.current_north_mps = -1.1;
    zm_speed_result rh = solve(&h);
    cr_assert_float_eq(rh.sog_mps, rh.stw_mps - 1.1, 1e-9);
    zm_ship_destroy(s);
}

/* External yardstick: IMO MEPC.1/Circ.796 (2012) defines the
 * EEDI weather factor f_w at Beaufort 6 in head wind and waves (wind
 * 12.6 m/s, Hs 3.0 m, T 6.7 s) and gives the standard f_w = a ln(DWT) + b
 * (bulk carrier a = 0.0429, b = 0.294), a conservative fleet average from
 * ship logs. The ship-specific speed ratio at constant power must lie between
 * that standard value and 1. */
Test(speed, imo_weather_factor_yardstick)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    q.engine.mode = ZM_MODE_POWER;
    q.engine.value = 0.75 * s->engine.mcr_power_w; /* EEDI reference: 75 % MCR */
    zm_speed_result calm = solve(&q);
    q.sea.hs_m = 3.0;
    q.sea.t1_s = 6.7; /* MEPC.1/Circ.796 uses T as the mean period of its spectrum */
    q.sea.wind_speed_mps = 12.6;
    zm_speed_result bf6 = solve(&q);
    double fw = bf6.stw_mps / calm.stw_mps;
    double fw_std = 0.0429 * log(s->deadweight_t) + 0.294;
    cr_log_info("f_w: ship %.4f, IMO standard %.4f (DWT %.0f t)", fw, fw_std, s->deadweight_t);
    cr_assert(fw > fw_std && fw < 1.0, "f_w %.4f outside (%.4f, 1)", fw, fw_std);
    zm_ship_destroy(s);
}

/* Bad requests are errors naming the quantity; no NaN escapes. */
Test(speed, bad_requests)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_speed_request q = request(s, "loaded");
    zm_speed_result r;
    zm_error err = {0};
    q.sea.hs_m = 21;
    q.sea.t1_s = 12;
    cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "Hs") && strstr(err.msg, "0-20"), "%s", err.msg);
    q.sea.hs_m = 2;
    q.sea.t1_s = 0;
    cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "T1"), "%s", err.msg);
    q.sea.t1_s = 7;
    q.sea.wind_speed_mps = -1;
    cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "wind"), "%s", err.msg);
    q.sea.wind_speed_mps = 0;
    q.condition = 99;
    cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_EINVAL);
    q.condition = 0;
    q.engine.value = -5;
    cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_EINVAL);
    /* strong current only warns */
    q.engine = zm_speed_default_setting(s);
    q.sea.current_north_mps = 2.4;
    cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_OK, "%s", err.msg);
    cr_assert(r.warnings.count >= 1 && strstr(r.warnings.text[0], "current"));
    zm_ship_destroy(s);
}

/* Correction factors (ship.h zm_corrections; [corrections] of the ship
 * file): the loader defaults them to 1; a calm-water factor k gives the
 * balance at k R_T (the solver's R_calm is k times the method's), so the
 * ship is slower; wave and wind factors above 1 slow it more in weather.
 * The response model built from the corrected ship agrees with the solver
 * within its tested tolerance (0.5 % speed). */
Test(speed, correction_factors_scale_the_loads)
{
    zm_ship *s = load_ship("bulker-185.ship");
    cr_assert_eq(s->corrections.calm_resistance, 1.0);
    cr_assert_eq(s->corrections.wind, 1.0);
    cr_assert_eq(s->corrections.waves, 1.0);
    zm_speed_request q = request(s, "loaded");
    zm_speed_result r0 = solve(&q);
    s->corrections.calm_resistance = 1.2;
    zm_speed_result r1 = solve(&q);
    cr_assert(r1.stw_mps < r0.stw_mps - 0.1, "fouled %.3f vs clean %.3f m/s", r1.stw_mps,
              r0.stw_mps);
    zm_resistance rc;
    zm_error err = {0};
    cr_assert_eq(zm_resistance_calm(&s->cond[q.condition].hull, s->resistance_method,
                                    s->resistance_curve, &s->water, r1.stw_mps, &rc, NULL, &err),
                 ZM_OK, "%s", err.msg);
    cr_assert_float_eq(r1.resistance_calm_n, 1.2 * rc.total_n, 1e-9 * rc.total_n);
    s->corrections.calm_resistance = 1.0;

    q.sea.hs_m = 4;
    q.sea.t1_s = 8;
    q.sea.wave_from_rad = 0.3;
    q.sea.wind_speed_mps = 15;
    q.sea.wind_from_rad = 0.2;
    zm_speed_result w1 = solve(&q);
    s->corrections.waves = 1.5;
    zm_speed_result w2 = solve(&q);
    s->corrections.wind = 1.5;
    zm_speed_result w3 = solve(&q);
    cr_assert(w2.stw_mps < w1.stw_mps && w3.stw_mps < w2.stw_mps, "%.3f %.3f %.3f", w1.stw_mps,
              w2.stw_mps, w3.stw_mps);

    zm_response *m;
    cr_assert_eq(zm_response_build(s, q.condition, &q.engine, &m, &err), ZM_OK, "%s", err.msg);
    zm_response_point p;
    zm_response_eval(m, &q.sea, 0, &p);
    cr_assert_eq(p.status, ZM_RESPONSE_OK);
    cr_assert(fabs(p.stw_mps - w3.stw_mps) < 0.005 * w3.stw_mps, "response %.4f vs solver %.4f",
              p.stw_mps, w3.stw_mps);
    zm_response_destroy(m);
    zm_ship_destroy(s);
}
