/* The synthetic storm ensemble of the ensemble-routing tests
 * (test_ensemble_route.c, test_ens_window.c): members whose storm of head
 * seas is shifted north or south by a known amount, the bulk carrier's
 * evaluator on the control, and the voyage through the storm. Header-only
 * (static inline, Criterion), as helpers.h: the benchmarks link the
 * support objects without Criterion.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TESTS_STORM_FIXTURE_H
#define ZERMELO_TESTS_STORM_FIXTURE_H

#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../helpers.h"
#include "zermelo/ensemble_route.h"
#include "zermelo/zermelo.h"

/* Member with storm offset d_deg: Hs = 1 + A exp(-r^2 / (2 sigma^2)) m,
 * A 6 m, sigma 1.2 deg, r the distance in degrees (longitude scaled by
 * cos 40 deg) from the centre at 40 + d N, moving east from 35 W at
 * 0.05 deg/h; T1 10 s, waves from the east (head seas for the eastbound
 * ship), no wind, no current; 1 deg grid, 6-hourly for 72 h (helpers.h's
 * test_field_times). passing: the storm dies away, A 6 m to 24 h, then
 * falling linearly to 0 at 36 h (a ship departing later meets less of it). */
static inline zm_forecast *zt_storm_member(double d_deg, int passing)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    const zm_field_role roles[] = {ZM_ROLE_HS,       ZM_ROLE_T1,     ZM_ROLE_WAVE_FROM,
                                   ZM_ROLE_WIND_U,   ZM_ROLE_WIND_V, ZM_ROLE_CURRENT_U,
                                   ZM_ROLE_CURRENT_V};
    const double sigma = 1.2, c40 = cos(40 * M_PI / 180);
    for (int r = 0; r < 7; r++) {
        zm_field f = test_field_times(roles[r], 13, 6 * 3600.0);
        for (int t = 0; t < f.nt; t++) {
            double lon_c = -35 + 0.05 * 6 * t, lat_c = 40 + d_deg;
            double amp = passing ? 6 * fmin(1, fmax(0, (36 - 6.0 * t) / 12)) : 6;
            for (int j = 0; j < 46; j++)
                for (int i = 0; i < 91; i++) {
                    double lat = 20 + j, lon = -80 + i, v = 0;
                    double dy = lat - lat_c, dx = (lon - lon_c) * c40;
                    if (roles[r] == ZM_ROLE_HS)
                        v = 1 + amp * exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
                    else if (roles[r] == ZM_ROLE_T1)
                        v = 10;
                    else if (roles[r] == ZM_ROLE_WAVE_FROM)
                        v = M_PI / 2;
                    f.data[((size_t)t * 46 + j) * 91 + i] = (float)v;
                }
        }
        cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    }
    return fc;
}

#define ZT_STORM_MAX_MEMBERS 16

typedef struct zt_storm_fixture {
    zm_ship *ship;
    zm_model_cache models;
    zm_forecast *fc[ZT_STORM_MAX_MEMBERS];
    int nmembers;
    zm_leg_evaluator *ev; /* on the control (member 0) */
} zt_storm_fixture;

/* nmembers members of the storm at offset_deg[k] (member 0 the control;
 * degenerate: every member the control's; calm: uniform calm seas,
 * helpers.h's uniform_forecast, instead; passing: zt_storm_member's). The
 * bulk carrier at its service rating (or at speed_mps > 0 through the
 * water) with the reduced settings (80 .. 30 %) as `zermelo route` sets
 * them, seakeeping on, models through the tests' cache. */
static inline void zt_storm_open(zt_storm_fixture *fx, const double *offset_deg, int nmembers,
                                 int degenerate, int calm, double speed_mps, int passing)
{
    memset(fx, 0, sizeof *fx);
    if (nmembers < 1 || nmembers > ZT_STORM_MAX_MEMBERS) /* not counted when it holds */
        cr_assert_fail("%d members: 1 to %d", nmembers, ZT_STORM_MAX_MEMBERS);
    fx->nmembers = nmembers;
    fx->ship = load_ship("bulker-185.ship");
    zm_error err = {0};
    cr_assert_eq(zm_model_cache_init(&fx->models, getenv("ZERMELO_CACHE_DIR"), &err), ZM_OK);
    for (int k = 0; k < nmembers; k++)
        fx->fc[k] = calm ? uniform_forecast(0, 0)
                         : zt_storm_member(degenerate ? offset_deg[0] : offset_deg[k], passing);
    zm_leg_config cfg = test_leg_config(fx->ship, fx->fc[0]);
    zm_engine_setting base = cfg.settings[0];
    if (speed_mps > 0)
        base = (zm_engine_setting){.mode = ZM_MODE_SPEED, .value = speed_mps, .overload = 0};
    cfg.nsettings = zm_leg_reduced_settings(&base, cfg.settings);
    cfg.models = &fx->models;
    cfg.block_unsettled = 1;
    cfg.seakeeping = 1;
    cr_assert_eq(zm_leg_evaluator_create(&cfg, &fx->ev, &err), ZM_OK, "%s", err.msg);
}

static inline void zt_storm_close(zt_storm_fixture *fx)
{
    zm_leg_evaluator_destroy(fx->ev);
    for (int k = 0; k < fx->nmembers; k++)
        zm_forecast_destroy(fx->fc[k]);
    zm_ship_destroy(fx->ship);
}

/* The ensemble plan through the storm: 40 N 42 W to 40 N 28 W (about
 * 640 nm, 46 h at 14 kn; the storm crosses the track near 34 W about a day
 * after 2026-01-01T00Z) on a resolution_deg grid, 16 directions, departing
 * at t_depart_s; every member, the mean duration, no limit on the share of
 * exceeding members, on `threads` threads. */
static inline zm_ens_request zt_storm_request(const zt_storm_fixture *fx, double resolution_deg,
                                              double t_depart_s, int threads)
{
    zm_ens_request q;
    memset(&q, 0, sizeof q);
    q.route.ev = fx->ev;
    q.route.lat_from_deg = 40;
    q.route.lon_from_deg = -42;
    q.route.lat_to_deg = 40;
    q.route.lon_to_deg = -28;
    q.route.t_depart_s = t_depart_s;
    q.route.resolution_deg = resolution_deg;
    q.route.neighbourhood = 16;
    q.nmembers = fx->nmembers;
    q.members = (const zm_forecast *const *)fx->fc;
    q.control_member = 0;
    q.risk.kind = ZM_RISK_MEAN;
    q.max_exceedance_probability = 1;
    q.threads = threads;
    return q;
}

#endif
