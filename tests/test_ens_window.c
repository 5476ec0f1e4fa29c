/* The best departure under uncertainty (zm_ens_depart_window,
 * ensemble_route.h): the ensemble plan at each departure of a window. Each
 * departure's figures are those of an independent zm_ensemble_route at that
 * departure, the recommended departure is the one its measure gives from
 * the table, a degenerate ensemble gives the deterministic window's answer,
 * and constant speed (--engine speed=) works in both modes.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"
#include "support/cli_fixtures.h"
#include "support/ens_files.h"
#include "support/storm_fixture.h"
#include "zermelo/ensemble_route.h"
#include "zermelo/zermelo.h"

#define T0 1767225600.0 /* 2026-01-01T00Z, the helpers' fields' start */
#define NMEM 4
#define KN (1852.0 / 3600)

/* The members' storm offsets [deg] (support/storm_fixture.h's storm, as
 * tests/test_ensemble_route.c's: Hs 1 m + A exp(-r^2 / (2 sigma^2)), A 6 m,
 * sigma 1.2 deg, centred at 40 + d N, moving east from 35 W at 0.05 deg/h;
 * passing: dying away from 24 to 36 h). */
static const double offset_deg[NMEM] = {0.3, -1.0, 1.0, 0.6}; /* member 0: the control */

typedef zt_storm_fixture fixture;

/* The bulk carrier at its service rating (or at speed_mps > 0 through the
 * water) with the reduced settings as `zermelo route` sets them, seakeeping
 * on; members of the storm (calm: uniform calm seas). */
static void fixture_open(fixture *fx, int degenerate, int calm, double speed_mps, int passing)
{
    zt_storm_open(fx, offset_deg, NMEM, degenerate, calm, speed_mps, passing);
}

static void fixture_close(fixture *fx)
{
    zt_storm_close(fx);
}

/* 40 N 42 W to 40 N 28 W (about 640 nm, 46 h at 14 kn) on a 1 deg grid, 16
 * directions; departures 00, 06 and 12 Z of 1 January (the storm crosses
 * the track at about 34 W a day after the first). */
static zm_ens_window_request window_request(const fixture *fx)
{
    zm_ens_window_request q;
    memset(&q, 0, sizeof q);
    q.ens = zt_storm_request(fx, 1, 0, 2);
    q.t_first_s = T0;
    q.t_last_s = T0 + 12 * 3600.0;
    q.step_s = 6 * 3600.0;
    q.objective = ZM_WINDOW_RISK;
    return q;
}

/* The deterministic window of q's voyage and departures on its control
 * (zm_depart_window's default planner, minimum time: the earliest
 * arrival), each departure's search on one thread, two at once. */
static zm_window_request deterministic_window(const zm_ens_window_request *q)
{
    zm_window_request dq;
    memset(&dq, 0, sizeof dq);
    dq.route = q->ens.route;
    dq.route.threads = 1;
    dq.t_first_s = q->t_first_s;
    dq.t_last_s = q->t_last_s;
    dq.step_s = q->step_s;
    dq.objective = ZM_WINDOW_ARRIVAL;
    dq.threads = 2;
    return dq;
}

static void same_dist(const zm_ens_dist *a, const zm_ens_dist *b, const char *what, int i)
{
    cr_assert(a->p10 == b->p10 && a->p50 == b->p50 && a->p90 == b->p90 && a->mean == b->mean &&
                  a->worst == b->worst,
              "departure %d: %s differs", i, what);
}

/* Each departure's figures are an independent zm_ensemble_route's at that
 * departure: the same searches and replays (deterministic, independent of
 * the thread count, ensemble_route.h), so bit for bit. The recommended
 * departure is recomputed from the independent runs' replay tables: the
 * chosen candidate's mean duration by its definition (sum / n), plus the
 * departure for the risk objective (the mean arrival), the least among those
 * within the limit, ties (1 s) to the earlier; none within: the least
 * share of exceeding members first. On the passing storm (the later
 * departures meet less of it): the mean arrival with the limit 1 (all
 * within) and 0 (no exceeding member), the mean duration with the limit 0. */
Test(ens_window, departures_are_independent_ensembles, .timeout = 300)
{
    fixture fx;
    fixture_open(&fx, 0, 0, 0, 1);
    const double limits[3] = {1, 0, 0};
    const zm_window_objective objs[3] = {ZM_WINDOW_RISK, ZM_WINDOW_RISK, ZM_WINDOW_DURATION};
    /* the independent ensembles, once; their choice again for each limit
     * (zm_ens_result_choose: the same replays, the limit changed) */
    zm_ens_result ind[3];
    zm_error err = {0};
    zm_ens_window_request q0 = window_request(&fx);
    for (int i = 0; i < 3; i++) {
        zm_ens_request e = q0.ens;
        e.route.t_depart_s = T0 + 6 * 3600.0 * i;
        cr_assert_eq(zm_ensemble_route(&e, &ind[i], &err), ZM_OK, "%s", err.msg);
    }
    int bests[3];
    for (int l = 0; l < 3; l++) {
        zm_ens_window_request q = window_request(&fx);
        q.ens.max_exceedance_probability = limits[l];
        q.objective = objs[l];
        zm_ens_window w;
        cr_assert_eq(zm_ens_depart_window(&q, &w, &err), ZM_OK, "%s", err.msg);
        cr_assert_eq(w.window.n, 3);
        double key[3], p_exc[3];
        int within[3], any = 0;
        for (int i = 0; i < 3; i++) {
            zm_ens_result *r = &ind[i];
            zm_ens_result_choose(&q.ens, r);
            const zm_ens_departure *d = &w.ens[i];
            cr_assert_eq(w.window.dep[i].rc, ZM_OK, "%s", w.window.dep[i].why);
            cr_assert_eq(d->result.ncandidates, r->ncandidates, "departure %d", i);
            cr_assert_eq(d->chosen, r->chosen, "departure %d", i);
            const zm_ens_candidate *a = &d->result.cand[d->chosen], *b = &r->cand[r->chosen];
            cr_assert_str_eq(a->name, b->name);
            same_dist(&a->duration_s, &b->duration_s, "duration", i);
            same_dist(&a->fuel_kg, &b->fuel_kg, "fuel", i);
            cr_assert(a->p_exceedance == b->p_exceedance && d->measure_s == b->measure);
            /* the departure's voyage: the chosen route as planned on the control */
            cr_assert(w.window.dep[i].t_arrive_s == b->planned.t_arrive_s);
            double sum = 0;
            int exceed = 0;
            for (int k = 0; k < NMEM; k++) {
                sum += b->replay[k].duration_s;
                exceed += b->replay[k].blocked || b->replay[k].warning || b->replay[k].averted;
            }
            key[i] = (objs[l] == ZM_WINDOW_RISK ? T0 + 6 * 3600.0 * i : 0) + sum / NMEM;
            p_exc[i] = (double)exceed / NMEM;
            within[i] = p_exc[i] <= limits[l] + 1e-12;
            any |= within[i];
            cr_log_info("limit %.2f, departure +%2d h: %s, mean %.3f h, P(exc) %.2f", limits[l],
                        6 * i, b->name, sum / NMEM / 3600, p_exc[i]);
        }
        int best = -1;
        for (int i = 0; i < 3; i++) {
            if (best < 0) {
                best = i;
                continue;
            }
            int better =
                any ? (within[i] && !within[best]) ||
                          (within[i] == within[best] && key[i] < key[best] - 1)
                    : p_exc[i] < p_exc[best] || (p_exc[i] == p_exc[best] && key[i] < key[best] - 1);
            if (better)
                best = i;
        }
        cr_assert_eq(w.window.best, best, "limit %.2f: recommended %d, the table says %d (%s)",
                     limits[l], w.window.best, best, w.window.why);
        cr_log_info("limit %.2f, %s: departure %d (%s)", limits[l],
                    zm_window_objective_name(objs[l]), best, w.window.why);
        cr_assert_eq(w.any_feasible, any);
        bests[l] = best;
        zm_ens_window_free(&w);
    }
    /* the scenario discriminates: the limit moves the recommendation off
     * the earliest departure (it meets the storm at its height), and the
     * shortest passage is the last departure's (the storm has died away) */
    cr_assert(bests[0] != bests[1] && bests[2] == 2, "recommended %d, %d, %d", bests[0], bests[1],
              bests[2]);
    for (int i = 0; i < 3; i++)
        zm_ens_result_free(&ind[i]);
    fixture_close(&fx);
}

/* A degenerate ensemble (every member the control) gives the deterministic
 * window's answer (zm_depart_window's default planner, minimum time): the
 * same recommended departure by the earliest (P50) arrival, each
 * departure's chosen route the deterministic one (the same arrival, bit for
 * bit: the same search on the same fields) with zero spread (every member
 * sails the same weather: P10 = P90 exactly). */
Test(ens_window, degenerate_ensemble_is_the_deterministic_window, .timeout = 300)
{
    fixture fx;
    fixture_open(&fx, 1, 0, 0, 0);
    zm_ens_window_request q = window_request(&fx);
    q.objective = ZM_WINDOW_ARRIVAL;
    zm_ens_window w;
    zm_error err = {0};
    cr_assert_eq(zm_ens_depart_window(&q, &w, &err), ZM_OK, "%s", err.msg);
    zm_window_request dq = deterministic_window(&q);
    zm_window d;
    cr_assert_eq(zm_depart_window(&dq, &d, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(w.window.n, d.n);
    for (int i = 0; i < d.n; i++) {
        const zm_ens_departure *e = &w.ens[i];
        const zm_ens_candidate *c = &e->result.cand[e->chosen];
        cr_assert_eq(w.window.dep[i].rc, ZM_OK);
        cr_assert_eq(c->kind, ZM_ENS_CAND_CONTROL, "departure %d chose %s", i, c->name);
        cr_assert(w.window.dep[i].t_arrive_s == d.dep[i].t_arrive_s, "departure %d", i);
        cr_assert(c->duration_s.p10 == c->duration_s.p90 &&
                      fabs(c->duration_s.p50 - d.dep[i].duration_s) < 1e-6,
                  "departure %d: spread %.6f..%.6f h, deterministic %.6f h", i,
                  c->duration_s.p10 / 3600, c->duration_s.p90 / 3600, d.dep[i].duration_s / 3600);
    }
    cr_assert_eq(w.window.best, d.best, "ensemble %d (%s), deterministic %d (%s)", w.window.best,
                 w.window.why, d.best, d.why);
    cr_log_info("degenerate: departure %d recommended by both (%s)", d.best, w.window.why);
    zm_window_free(&d);
    zm_ens_window_free(&w);
    fixture_close(&fx);
}

/* Constant speed (ZM_MODE_SPEED, --engine speed=12kn). A calm ensemble:
 * every candidate sailed through every member takes its distance / speed
 * (the definition of a constant speed with no current; 1e-9 relative, the
 * rounding of summed leg times, as tests/test_route_speed.c's calm test).
 * A window at constant speed on the storm's control: each departure equals
 * an independent zm_route_min_time at it (bit for bit: the same search). */
Test(ens_window, constant_speed_in_ensemble_and_window, .timeout = 300)
{
    const double V = 12 * KN;
    fixture fx;
    fixture_open(&fx, 0, 1, V, 0);
    zm_ens_window_request q = window_request(&fx);
    q.ens.route.t_depart_s = T0 + 3600;
    zm_ens_result r;
    zm_error err = {0};
    cr_assert_eq(zm_ensemble_route(&q.ens, &r, &err), ZM_OK, "%s", err.msg);
    for (int c = 0; c < r.ncandidates; c++) {
        const zm_ens_candidate *k = &r.cand[c];
        cr_assert(k->planned.nlegs > 0, "%s", k->name);
        double T = k->planned.distance_m / V;
        for (int m = 0; m < NMEM; m++)
            cr_assert(fabs(k->replay[m].duration_s - T) <= 1e-9 * T,
                      "%s on member %d: %.6f h, distance / speed %.6f h", k->name, m,
                      k->replay[m].duration_s / 3600, T / 3600);
    }
    cr_log_info("calm ensemble at 12 kn: %d candidates, chosen %s %.3f h", r.ncandidates,
                r.cand[r.chosen].name, r.cand[r.chosen].duration_s.p50 / 3600);
    zm_ens_result_free(&r);
    /* the calm ensemble's window at that speed: every departure's P50
     * duration its chosen route's distance / speed; all equal, so the least
     * duration ties (to 1 s) and goes to the first departure */
    zm_ens_window w;
    q.objective = ZM_WINDOW_DURATION;
    cr_assert_eq(zm_ens_depart_window(&q, &w, &err), ZM_OK, "%s", err.msg);
    for (int i = 0; i < w.window.n; i++) {
        cr_assert_eq(w.window.dep[i].rc, ZM_OK, "%s", w.window.dep[i].why);
        double T = w.window.dep[i].voyage.distance_m / V;
        const zm_ens_departure *e = &w.ens[i];
        cr_assert(fabs(e->result.cand[e->chosen].duration_s.p50 - T) <= 1e-9 * T, "departure %d",
                  i);
    }
    cr_assert_eq(w.window.best, 0, "%s", w.window.why);
    zm_ens_window_free(&w);
    fixture_close(&fx);

    fixture_open(&fx, 0, 0, V, 0);
    q = window_request(&fx);
    zm_window_request dq = deterministic_window(&q);
    zm_window d;
    cr_assert_eq(zm_depart_window(&dq, &d, &err), ZM_OK, "%s", err.msg);
    for (int i = 0; i < d.n; i++) {
        zm_route_request rq = dq.route;
        rq.t_depart_s = d.dep[i].t_depart_s;
        zm_voyage v;
        zm_route_stats st;
        cr_assert_eq(zm_route_min_time(&rq, &v, &st, &err), ZM_OK, "%s", err.msg);
        cr_assert_eq(d.dep[i].rc, ZM_OK, "%s", d.dep[i].why);
        cr_assert(d.dep[i].t_arrive_s == v.t_arrive_s && d.dep[i].fuel_kg == v.fuel_kg,
                  "departure %d: window %.6f h, single %.6f h", i, d.dep[i].duration_s / 3600,
                  (v.t_arrive_s - v.t_depart_s) / 3600);
        zm_voyage_free(&v);
    }
    zm_window_free(&d);
    fixture_close(&fx);
}

/* The command line: `zermelo route --ensemble --depart-window` on a
 * generated NetCDF ensemble (5 members, tests/support/ens_files.h), two
 * departures 6 h apart, against `zermelo route --ensemble --depart` at each:
 * the same chosen candidate, its P50 and P90 duration and its exceedance
 * probability as printed (3 and 4 decimals: the same ensemble, the same
 * numbers). The JSON has its keys; --out writes the recommended route. */
Test(ens_window, cli_window_matches_single_ensembles, .timeout = 300)
{
    char dir[256], path[512], out[512], args[2048];
    temp_dir_make(dir, sizeof dir, "enswin");
    snprintf(path, sizeof path, "%s/ens.nc", dir);
    snprintf(out, sizeof out, "%s/best.geojson", dir);
    zt_ens_cli_file(path, T0);
    char common[1024];
    snprintf(common, sizeof common,
             "route --ship ships/bulker-185.ship --forecast %s --from 40,-42 --to 40,-28 "
             "--resolution 1 --neighbourhood 16 --no-land --threads 2 --ensemble --risk p90 "
             "--json --quiet",
             path);
    snprintf(args, sizeof args,
             "%s --depart-window 2026-01-01T00:00Z/2026-01-01T06:00Z --depart-step 6h --out %s",
             common, out);
    run *w = zm(args);
    cr_assert_eq(w->code, 0, "%s", w->err);
    const char *keys[] = {"departures", "planned",      "ensemble",  "chosen",      "duration_h",
                          "fuel_t",     "p_exceedance", "measure_h", "recommended", "route",
                          NULL};
    has_keys(w->out, keys);
    const char *when[2] = {"2026-01-01T00:00:00Z", "2026-01-01T06:00:00Z"};
    for (int i = 0; i < 2; i++) {
        char pat[160];
        snprintf(pat, sizeof pat, "\"departure\": \"%s\"", when[i]);
        const char *d = strstr(w->out, pat);
        cr_assert(d, "departure %s missing", when[i]);
        const char *dc = strstr(d, "\"chosen\": \"");
        cr_assert(dc);
        char name[96] = "";
        sscanf(dc + strlen("\"chosen\": \""), "%95[^\"]", name);
        snprintf(args, sizeof args, "%s --depart %s", common, when[i]);
        run *one = zm(args);
        cr_assert_eq(one->code, 0, "%s", one->err);
        snprintf(pat, sizeof pat, "\"chosen\": {\n");
        const char *ch = strstr(one->out, "\"chosen\": {");
        cr_assert(ch);
        snprintf(pat, sizeof pat, "\"name\": \"%s\"", name);
        cr_assert(strstr(ch, pat), "departure %s: the window chose %s; the single run: %.80s",
                  when[i], name, ch);
        /* the candidate in "candidates" (the planned voyages of
         * "ensemble.routes" come before it, with plain durations) */
        const char *cands = strstr(one->out, "\"candidates\"");
        cr_assert(cands);
        const char *c = strstr(cands, pat);
        cr_assert(c && c < ch);
        const char *dd = strstr(dc, "\"duration_h\""), *cd = strstr(c, "\"duration_h\"");
        cr_assert_eq(zt_num_after(dd, "p50"), zt_num_after(cd, "p50"), "%s: P50", when[i]);
        cr_assert_eq(zt_num_after(dd, "p90"), zt_num_after(cd, "p90"), "%s: P90", when[i]);
        cr_assert_eq(zt_num_after(dc, "p_exceedance"), zt_num_after(c, "p_exceedance"), "%s",
                     when[i]);
        cr_log_info("%s: %s, P50 %.3f h", when[i], name, zt_num_after(cd, "p50"));
        free(one);
    }
    char *geo = read_text(out);
    cr_assert(geo && strstr(geo, "LineString"), "no route written");
    free(geo);
    free(w);
    cr_assert_eq(temp_dir_remove(dir), 0);
}
