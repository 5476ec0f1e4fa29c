/* The best departure (zermelo/depart_window.h): on a storm band that
 * passes the best passage departs after it, on one that comes later the
 * best departs before it (outrunning it); each departure's figures are an
 * independent single route's at that departure, whatever the thread count;
 * the risk objective and a plugged-in planner choose as defined.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "support/cli_fixtures.h"
#include "zermelo/depart_window.h"
#include "zermelo/zermelo.h"

#define T0 1767225600.0 /* 2026-01-01T00Z, the test fields' first time */
#define H 3600.0

/* A band of 8 m seas (T1 10 s) across every latitude between 36 and 34 W,
 * bilinear ramps to calm at 37 and 33 W, at the 6-hourly times of
 * [from_h, to_h] (calm at the other times, linear in time between): the
 * passing band of helpers.h made to come and go when asked. */
static zm_forecast *band_forecast(double from_h, double to_h)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    const zm_field_role roles[] = {ZM_ROLE_HS,       ZM_ROLE_T1,     ZM_ROLE_WAVE_FROM,
                                   ZM_ROLE_WIND_U,   ZM_ROLE_WIND_V, ZM_ROLE_CURRENT_U,
                                   ZM_ROLE_CURRENT_V};
    for (int r = 0; r < 7; r++) {
        zm_field f = test_field_times(roles[r], 41, 6 * H);
        for (int t = 0; t < f.nt; t++)
            for (int j = 0; j < 46; j++)
                for (int i = 0; i < 91; i++) {
                    double lon = -80 + i, v = 0, th = 6.0 * t;
                    if (roles[r] == ZM_ROLE_HS)
                        v = (th >= from_h && th <= to_h && lon >= -36 && lon <= -34) ? 8 : 0;
                    else if (roles[r] == ZM_ROLE_T1)
                        v = 10;
                    f.data[((size_t)t * 46 + j) * 91 + i] = (float)v;
                }
        cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    }
    return fc;
}

/* The bulk carrier at its service rating and 60 % of it, the operator's
 * limit Hs 4 m (passing_band_evaluator), models through the tests' cache. */
static zm_leg_evaluator *band_evaluator(const zm_ship *s, const zm_forecast *fc, zm_model_cache *mc)
{
    zm_error err = {0};
    cr_assert_eq(zm_model_cache_init(mc, getenv("ZERMELO_CACHE_DIR"), &err), ZM_OK, "%s", err.msg);
    zm_leg_config cfg = test_leg_config(s, fc);
    cfg.nsettings = 2;
    cfg.settings[1] = cfg.settings[0];
    cfg.settings[1].value *= 0.6;
    cfg.max_hs_m = 4;
    cfg.models = mc;
    return test_leg_evaluator(&cfg);
}

/* East along 40 N from 40 W to 30 W (about 460 nm, 32 h) at 1 deg, waits
 * allowed up to 48 h; departures every 6 h from T0 to T0 + last_h. */
static zm_window_request band_window(const zm_leg_evaluator *ev, double last_h,
                                     zm_window_objective o, int threads)
{
    zm_window_request q;
    memset(&q, 0, sizeof q);
    q.route.ev = ev;
    q.route.lat_from_deg = 40;
    q.route.lon_from_deg = -40;
    q.route.lat_to_deg = 40;
    q.route.lon_to_deg = -30;
    q.route.resolution_deg = 1;
    q.route.neighbourhood = 16;
    q.route.max_wait_s = 48 * H;
    q.t_first_s = T0;
    q.t_last_s = T0 + last_h * H;
    q.step_s = 6 * H;
    q.objective = o;
    q.threads = threads;
    return q;
}

/* Each planned departure against an independent zm_route_min_time at its
 * departure with the same evaluator and request: the same numbers (the
 * window plans exactly that; the search does not depend on threads). */
static void check_single_runs(const zm_window_request *q, const zm_window *w)
{
    for (int i = 0; i < w->n; i++) {
        const zm_departure *d = &w->dep[i];
        zm_route_request rq = q->route;
        rq.t_depart_s = d->t_depart_s;
        zm_voyage v;
        zm_route_stats st;
        zm_error err = {0};
        int rc = zm_route_min_time(&rq, &v, &st, &err);
        cr_assert_eq(rc, d->rc, "departure %d: single run %d, window %d", i, rc, d->rc);
        if (rc)
            continue;
        cr_assert(v.t_arrive_s == d->t_arrive_s && v.fuel_kg == d->fuel_kg &&
                      v.max_hs_m == d->max_hs_m && v.nlegs == d->voyage.nlegs,
                  "departure %d: single run T0 + %.4f h %.4f t, window T0 + %.4f h %.4f t", i,
                  (v.t_arrive_s - T0) / H, v.fuel_kg / 1e3, (d->t_arrive_s - T0) / H,
                  d->fuel_kg / 1e3);
        zm_voyage_free(&v);
    }
}

/* A band that lasts to T0 + 48 h and is gone at T0 + 54 h. Departing
 * before it, the ship waits at its edge (or crosses the falling seas
 * slower); the shortest passage is the first departure that meets calm
 * water all the way, whose duration is the calm passage's: that of the
 * window's last departure, T0 + 72 h, long after the band (tie within 1 s
 * to the earlier departure, zm_window_objective). Expected values: that
 * departure found by scanning the table in the test; every earlier
 * departure is slower by more than the 1 s of a tie. With 1 and 2 threads
 * the same table, bit for bit (zm_window_request.threads). */
Test(depart_window, passing_storm_best_departs_after_it, .timeout = 240)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = band_forecast(0, 48);
    zm_model_cache mc;
    zm_leg_evaluator *ev = band_evaluator(s, fc, &mc);
    zm_window_request q = band_window(ev, 72, ZM_WINDOW_DURATION, 2);
    zm_window w, w1;
    zm_error err = {0};
    cr_assert_eq(zm_depart_window(&q, &w, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(w.n, 13);
    const zm_departure *last = &w.dep[w.n - 1];
    cr_assert_eq(last->rc, ZM_OK, "%s", last->why);
    cr_assert(last->max_hs_m == 0 && last->wait_s == 0, "the last departure meets weather");
    int expect = -1;
    for (int i = 0; i < w.n && expect < 0; i++)
        if (w.dep[i].rc == ZM_OK && fabs(w.dep[i].duration_s - last->duration_s) <= 1)
            expect = i;
    cr_assert_eq(w.best, expect, "recommended %d, the first calm passage %d", w.best, expect);
    const zm_departure *b = &w.dep[w.best];
    /* after the band: no wait, no waves met, and it left after the band's
     * first departures, which had to wait or slow down */
    cr_assert(b->wait_s == 0 && b->max_hs_m == 0);
    cr_assert(b->t_depart_s > T0 + 24 * H, "departs T0 + %.0f h", (b->t_depart_s - T0) / H);
    for (int i = 0; i < w.best; i++)
        cr_assert(w.dep[i].rc != ZM_OK || w.dep[i].duration_s > b->duration_s + 1,
                  "departure %d as short", i);
    cr_assert(w.dep[0].wait_s > 0 || w.dep[0].max_hs_m > 0, "the first departure meets nothing");
    check_single_runs(&q, &w);
    q.threads = 1;
    cr_assert_eq(zm_depart_window(&q, &w1, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(w1.best, w.best);
    for (int i = 0; i < w.n; i++)
        cr_assert(w1.dep[i].rc == w.dep[i].rc && w1.dep[i].t_arrive_s == w.dep[i].t_arrive_s &&
                      w1.dep[i].fuel_kg == w.dep[i].fuel_kg,
                  "departure %d differs with one thread", i);
    cr_log_info("passing band: best departure T0 + %.0f h, %.2f h passage (first departure "
                "%.2f h, waits %.1f h)",
                (b->t_depart_s - T0) / H, b->duration_s / H, w.dep[0].duration_s / H,
                w.dep[0].wait_s / H);
    zm_window_free(&w);
    zm_window_free(&w1);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* A band that comes at T0 + 30 h (calm at T0 + 24 h) and stays to the
 * forecast's end: only departures that reach 37 W before it builds can
 * pass; later ones wait 48 h at most in vain (no route). The best departure
 * (earliest arrival) is before the band, outrunning it; its arrival the
 * calm passage's. Expected: the first departure, T0, whose passage
 * (~32 h) crosses the band's longitudes by about T0 + 12 h. */
Test(depart_window, coming_storm_best_departs_before_it, .timeout = 240)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = band_forecast(30, 240);
    zm_model_cache mc;
    zm_leg_evaluator *ev = band_evaluator(s, fc, &mc);
    zm_window_request q = band_window(ev, 36, ZM_WINDOW_ARRIVAL, 2);
    zm_window w;
    zm_error err = {0};
    cr_assert_eq(zm_depart_window(&q, &w, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(w.best, 0, "recommended %d", w.best);
    cr_assert(w.dep[0].max_hs_m == 0 && w.dep[0].wait_s == 0);
    const zm_departure *late = &w.dep[w.n - 1];
    cr_assert_eq(late->rc, ZM_ENOTATTAINABLE, "the last departure passes the band");
    cr_assert(strstr(late->why, "wave height beyond the limit"), "%s", late->why);
    check_single_runs(&q, &w);
    cr_log_info("coming band: best T0, arrival T0 + %.2f h; %s", (w.dep[0].t_arrive_s - T0) / H,
                w.why);
    zm_window_free(&w);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* A planner plugged in (zm_window_planner): minimum time, with its own
 * risk value, here the negative departure time (the later the safer, an
 * assumption of the test). The risk objective then recommends the last
 * departure with a route, whatever the figures; without a risk value it
 * compares the legs' warnings, then max Hs (to 0.05 m), then arrival,
 * which the test recomputes from the table. */
static int later_is_safer(void *user, const zm_route_request *q, double eta_s, zm_departure *d,
                          zm_error *err)
{
    (void)eta_s;
    int *calls = user;
    __atomic_add_fetch(calls, 1, __ATOMIC_RELAXED);
    zm_route_stats st;
    int rc = zm_route_min_time(q, &d->voyage, &st, err);
    d->has_risk_value = 1;
    d->risk_value = -q->t_depart_s;
    return rc;
}

Test(depart_window, risk_and_a_plugged_planner, .timeout = 240)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = band_forecast(0, 48);
    zm_model_cache mc;
    zm_leg_evaluator *ev = band_evaluator(s, fc, &mc);
    zm_window_request q = band_window(ev, 60, ZM_WINDOW_RISK, 2);
    zm_window w;
    zm_error err = {0};
    cr_assert_eq(zm_depart_window(&q, &w, &err), ZM_OK, "%s", err.msg);
    int expect = -1;
    for (int i = 0; i < w.n; i++) {
        const zm_departure *d = &w.dep[i], *e = expect >= 0 ? &w.dep[expect] : NULL;
        if (d->rc != ZM_OK)
            continue;
        if (!e || d->warning_legs < e->warning_legs ||
            (d->warning_legs == e->warning_legs &&
             (d->max_hs_m < e->max_hs_m - 0.05 ||
              (fabs(d->max_hs_m - e->max_hs_m) <= 0.05 && d->t_arrive_s < e->t_arrive_s - 1))))
            expect = i;
    }
    cr_assert_eq(w.best, expect, "risk: recommended %d, expected %d", w.best, expect);
    zm_window_free(&w);
    int calls = 0;
    q.plan = later_is_safer;
    q.plan_user = &calls;
    cr_assert_eq(zm_depart_window(&q, &w, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(calls, w.n);
    int last = -1;
    for (int i = 0; i < w.n; i++)
        if (w.dep[i].rc == ZM_OK)
            last = i;
    cr_assert_eq(w.best, last, "plugged planner: recommended %d, expected %d", w.best, last);
    zm_window_free(&w);
    /* a bad window is refused */
    q.step_s = 0;
    cr_assert_eq(zm_depart_window(&q, &w, &err), ZM_EINVAL);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* The command line: `zermelo route --depart-window` on the demo's storm
 * scenario (1 deg, 6-hourly, 120 h, written here), three departures 12 h apart,
 * against `zermelo route --depart` at each: the same duration and fuel as
 * printed (3 and 3 decimals: the same route, the same numbers). The JSON
 * has its keys; --out writes the recommended departure's route. */
Test(depart_window, cli_window_matches_single_routes, .timeout = 300)
{
    char dir[256], fc[300], out[300], args[1400];
    temp_dir_make(dir, sizeof dir, "window");
    snprintf(fc, sizeof fc, "%s/storm.nc", dir);
    snprintf(out, sizeof out, "%s/best.csv", dir);
    snprintf(args, sizeof args,
             "synth --scenario north-atlantic-storm --out %s --res 1 --step-hours 6 "
             "--region 40,56,-40,-10 --hours 120",
             fc);
    zm_ok(args);
    const char *voyage = "--ship ships/bulker-185.ship --from 50,-15 --to 46,-33 --resolution 2 "
                         "--no-land --quiet --json";
    snprintf(args, sizeof args,
             "route --forecast %s %s --depart-window 2026-01-10T00:00Z/2026-01-11T00:00Z "
             "--depart-step 12h --out %s",
             fc, voyage, out);
    run *w = zm(args);
    cr_assert_eq(w->code, 0, "%s", w->err);
    const char *keys[] = {"departures", "planned", "recommended", "why", "route", "legs", NULL};
    has_keys(w->out, keys);
    const char *when[3] = {"2026-01-10T00:00:00Z", "2026-01-10T12:00:00Z", "2026-01-11T00:00:00Z"};
    for (int i = 0; i < 3; i++) {
        char pat[64];
        snprintf(pat, sizeof pat, "\"departure\": \"%s\"", when[i]);
        const char *d = strstr(w->out, pat);
        cr_assert(d, "departure %s missing", when[i]);
        snprintf(args, sizeof args, "route --forecast %s %s --depart %s", fc, voyage, when[i]);
        run *one = zm(args);
        cr_assert_eq(one->code, 0, "%s", one->err);
        const char *r = strstr(one->out, "\"route\"");
        cr_assert_eq(zt_num_after(d, "duration_h"), zt_num_after(r, "duration_h"), "%s: duration",
                     when[i]);
        cr_assert_eq(zt_num_after(d, "fuel_t"), zt_num_after(r, "fuel_t"), "%s: fuel", when[i]);
        free(one);
    }
    struct stat st;
    cr_assert(stat(out, &st) == 0 && st.st_size > 0, "--out wrote nothing");
    free(w);
    cr_assert_eq(temp_dir_remove(dir), 0);
}
