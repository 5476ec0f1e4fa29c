/* Leg evaluator: the route planner's policy for pieces whose course the
 * response model cannot settle (zm_leg_config.block_unsettled, leg.c).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/zermelo.h"

#define NM 1852.0
#define DEG (M_PI / 180)

/* A storm over 40-60 N: Hs 5 m at 40 N rising to 9 m at 60 N, T1 from
 * 9 to 12 s, waves and wind (2.4 m/s per metre of Hs) from a direction that
 * turns with longitude, 4 deg per deg from north at 80 W: every heavy
 * quartering and beam sea at some point. Linear in each cell, so the
 * weather at a point is what these formulas give there. */
static double f_hs(double lat)
{
    return 5 + 0.2 * (lat - 40);
}
static double f_dir_deg(double lon)
{
    return 4 * (lon + 80);
}

static void add_field(zm_forecast *fc, zm_field_role role)
{
    zm_field f = test_field(role);
    for (int t = 0; t < 2; t++)
        for (int i = 0; i < 46; i++)
            for (int j = 0; j < 91; j++) {
                double lat = 20 + i, lon = -80 + j, hs = lat < 40 ? 5 : f_hs(lat);
                double dir = f_dir_deg(lon) * DEG, wind = 2.4 * hs, v = 0;
                switch (role) {
                case ZM_ROLE_HS: v = hs; break;
                case ZM_ROLE_T1: v = 9 + 0.75 * (hs - 5); break;
                case ZM_ROLE_WAVE_FROM: v = dir; break;           /* rad */
                case ZM_ROLE_WIND_U: v = -wind * sin(dir); break; /* blowing towards */
                case ZM_ROLE_WIND_V: v = -wind * cos(dir); break;
                default: v = 0; break;
                }
                f.data[((size_t)t * 46 + i) * 91 + j] = (float)v;
            }
    zm_error err = {0};
    cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
}

static zm_forecast *storm(void)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    zm_field_role roles[] = {ZM_ROLE_HS,     ZM_ROLE_T1,        ZM_ROLE_WAVE_FROM, ZM_ROLE_WIND_U,
                             ZM_ROLE_WIND_V, ZM_ROLE_CURRENT_U, ZM_ROLE_CURRENT_V};
    for (int k = 0; k < 7; k++)
        add_field(fc, roles[k]);
    return fc;
}

/* With block_unsettled the planner's evaluator blocks a piece the model
 * cannot settle (ZM_BLOCK_UNSETTLED) without asking the full solver; the
 * default evaluator (the audit's) asks it. Pieces the model does settle are
 * the same under both. At least half of the sample must be unsettled, or the
 * test no longer tests the policy (the model may have learnt to settle
 * them: then the evidence in leg.c must be measured again). */
Test(leg, unsettled_pieces_blocked_only_by_the_planner, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = storm();
    zm_leg_evaluator *ev[2];
    for (int b = 0; b < 2; b++) {
        zm_leg_config cfg = test_leg_config(s, fc);
        cfg.settings[0].value *= 0.45; /* the voluntary reduction's fourth setting */
        cfg.block_unsettled = b;
        ev[b] = test_leg_evaluator(&cfg);
    }
    int n = 0, unsettled = 0, held = 0, both = 0;
    for (double lat = 41.5; lat < 60; lat += 2)
        for (double lon = -78.5; lon < 10; lon += 2.5)
            for (int off = 45; off <= 135; off += 15) /* track off the wave direction */
                for (int side = -1; side <= 1; side += 2) {
                    double track = (f_dir_deg(lon) + 180 + side * off) * DEG, lat2, lon2;
                    cr_assert_eq(zm_geo_direct(lat, lon, track, 8 * NM, &lat2, &lon2, NULL, NULL),
                                 ZM_OK);
                    zm_leg_result r[2];
                    for (int b = 0; b < 2; b++) {
                        zm_error err = {0};
                        const zm_leg_request lq = {.lat1_deg = lat,
                                                   .lon1_deg = lon,
                                                   .lat2_deg = lat2,
                                                   .lon2_deg = lon2,
                                                   .t_depart_s = 1767225600.0 + 6 * 3600};
                        cr_assert_eq(zm_leg_evaluate(ev[b], &lq, &r[b], &err), ZM_OK, "%s",
                                     err.msg);
                    }
                    n++;
                    cr_assert_eq(r[1].solver_fallbacks, 0,
                                 "%.1f N %.1f E: the planner asked the full solver", lat, lon);
                    if (r[1].block == ZM_BLOCK_UNSETTLED && r[0].block == ZM_BLOCK_UNSETTLED) {
                        /* not settled at the track's own heading either:
                         * blocked by both (leg.c) */
                        cr_assert_eq(r[0].solver_fallbacks, 0, "%.1f N %.1f E", lat, lon);
                        both++;
                    } else if (r[1].block == ZM_BLOCK_UNSETTLED) {
                        unsettled++;
                        held += r[0].block == ZM_BLOCK_NONE;
                        cr_assert_geq(r[0].solver_fallbacks, 1,
                                      "%.1f N %.1f E: the audit's evaluator did not ask the full "
                                      "solver",
                                      lat, lon);
                    } else {
                        cr_assert_eq(r[0].solver_fallbacks, 0, "%.1f N %.1f E", lat, lon);
                        cr_assert_eq(r[0].block, r[1].block, "%.1f N %.1f E", lat, lon);
                        cr_assert_eq(r[0].leg.t_end_s, r[1].leg.t_end_s, "%.1f N %.1f E", lat, lon);
                        cr_assert_eq(r[0].leg.fuel_kg, r[1].leg.fuel_kg, "%.1f N %.1f E", lat, lon);
                    }
                }
    cr_log_info("%d storm pieces: %d unsettled along the track (the full solver held %d of "
                "them), %d at the track's heading too",
                n, unsettled, held, both);
    cr_assert_geq(unsettled, 5, "only %d of %d storm pieces unsettled", unsettled, n);
    for (int b = 0; b < 2; b++)
        zm_leg_evaluator_destroy(ev[b]);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* A leg's geometry computed once (zm_leg_geometry_init) and sailed at
 * several settings and departure times, as the router does, gives the
 * results of the leg from its end points bit for bit: legs of 1 to 90 pieces
 * (beyond ZM_LEG_GEOMETRY_PIECES the midpoints are computed as sailed),
 * with and without a bound that gives some of them up part-way. */
Test(leg, geometry_sails_like_the_leg, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = storm();
    zm_leg_config cfg = test_leg_config(s, fc);
    cfg.nsettings = 2;
    cfg.settings[1] = cfg.settings[0];
    cfg.settings[1].value *= 0.7;
    cfg.block_unsettled = 1;
    zm_leg_evaluator *ev = test_leg_evaluator(&cfg);
    zm_error err = {0};
    const double lengths_nm[] = {3, 8, 45, 300, 645, 900};
    int n = 0, blocked = 0, given_up = 0, long_legs = 0;
    for (int li = 0; li < 6; li++)
        for (double lon = -70; lon < 0; lon += 17.5)
            for (int az = 0; az < 360; az += 45) {
                double lat = 48, lat2, lon2;
                cr_assert_eq(zm_geo_direct(lat, lon, az * DEG, lengths_nm[li] * NM, &lat2, &lon2,
                                           NULL, NULL),
                             ZM_OK);
                zm_leg_geometry g;
                cr_assert_eq(zm_leg_geometry_init(ev, lat, lon, lat2, lon2, &g, &err), ZM_OK, "%s",
                             err.msg);
                long_legs += g.npieces > ZM_LEG_GEOMETRY_PIECES;
                for (int set = 0; set < 2; set++)
                    for (int dt = 0; dt < 2; dt++)
                        for (int b = 0; b < 2; b++) {
                            double t = 1767225600.0 + dt * 9 * 3600;
                            /* a bound at about the calm-water fuel of a third of the leg */
                            zm_leg_bound bound = {0.05, 0.4 * lengths_nm[li] * NM / 7.0, 8.0};
                            zm_leg_result r1, r2;
                            zm_leg_request lq = {.lat1_deg = lat,
                                                 .lon1_deg = lon,
                                                 .lat2_deg = lat2,
                                                 .lon2_deg = lon2,
                                                 .t_depart_s = t,
                                                 .setting = set,
                                                 .bound = b ? &bound : NULL};
                            cr_assert_eq(zm_leg_evaluate(ev, &lq, &r1, &err), ZM_OK, "%s", err.msg);
                            lq.geometry = &g; /* the same leg from its geometry */
                            cr_assert_eq(zm_leg_evaluate(ev, &lq, &r2, &err), ZM_OK, "%s", err.msg);
                            n++;
                            blocked += r1.block != ZM_BLOCK_NONE;
                            given_up += r1.given_up;
                            cr_assert_eq(r1.block, r2.block);
                            cr_assert_eq(r1.given_up, r2.given_up);
                            cr_assert_eq(r1.solver_fallbacks, r2.solver_fallbacks);
                            cr_assert_eq(r1.block_time_s, r2.block_time_s);
                            cr_assert_eq(r1.block_lat_deg, r2.block_lat_deg);
                            cr_assert_eq(r1.block_lon_deg, r2.block_lon_deg);
                            const zm_leg *a = &r1.leg, *c = &r2.leg;
                            cr_assert_eq(a->t_end_s, c->t_end_s, "%g nm from %g E", lengths_nm[li],
                                         lon);
                            cr_assert_eq(a->fuel_kg, c->fuel_kg);
                            cr_assert_eq(a->distance_m, c->distance_m);
                            cr_assert_eq(a->cog_rad, c->cog_rad);
                            cr_assert_eq(a->stw_mps, c->stw_mps);
                            cr_assert_eq(a->power_w, c->power_w);
                            cr_assert_eq(a->heading_rad, c->heading_rad);
                            cr_assert_eq(a->hs_m, c->hs_m);
                            cr_assert_eq(a->wind_speed_mps, c->wind_speed_mps);
                            cr_assert_str_eq(a->safety_detail, c->safety_detail);
                        }
            }
    cr_log_info("%d legs sailed both ways (%d blocked, %d given up at their bound, %d geometries "
                "beyond %d pieces)",
                n, blocked, given_up, long_legs, ZM_LEG_GEOMETRY_PIECES);
    cr_assert_gt(long_legs, 0);
    cr_assert_gt(given_up, 0);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

/* A leg's shape (zm_leg_shape_init at longitude 0) moved east to a leg's
 * start (zm_leg_geometry_from_shape) gives that leg's geometry: the grid
 * search's edges take it so. The geodesic's length, course and midpoints
 * agree with zm_leg_geometry_init's to rounding: the same geodesic solved
 * at another longitude, its end lon1 + dlon rounded in double (at 360 deg
 * 6e-14 deg, 7e-9 m): 1e-7 m, 1e-10 rad and 1e-11 deg are some ten times
 * that, and a millionth of what a leg's sailing resolves; also across the
 * antimeridian; pieces and blocking are the same. */
Test(leg, shape_moved_east_is_the_leg_there, .timeout = 60)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = storm();
    zm_leg_config cfg = test_leg_config(s, fc);
    zm_leg_evaluator *ev = test_leg_evaluator(&cfg);
    zm_error err = {0};
    /* not whole numbers of pieces, where the rounding could add one */
    const double lengths_nm[] = {8.3, 45.7, 300.1, 900.3};
    const double lats[] = {-60, 10, 48, 70};
    const double lons[] = {-70, -12.5, 0, 179.9, 359.5};
    for (int li = 0; li < 4; li++)
        for (int la = 0; la < 4; la++)
            for (int az = 5; az < 360; az += 40) {
                double lat2, dlon;
                cr_assert_eq(zm_geo_direct(lats[la], 0, az * DEG, lengths_nm[li] * NM, &lat2, &dlon,
                                           NULL, NULL),
                             ZM_OK);
                zm_leg_shape sh;
                cr_assert_eq(zm_leg_shape_init(ev, lats[la], lat2, dlon, &sh, &err), ZM_OK, "%s",
                             err.msg);
                for (int lo = 0; lo < 5; lo++) {
                    double lon1 = lons[lo], lon2 = lon1 + dlon;
                    zm_leg_geometry a, b;
                    cr_assert_eq(zm_leg_geometry_init(ev, lats[la], lon1, lat2, lon2, &a, &err),
                                 ZM_OK, "%s", err.msg);
                    zm_leg_geometry_from_shape(ev, &sh, lon1, lon2, &b);
                    cr_assert_float_eq(b.distance_m, a.distance_m, 1e-7,
                                       "%.17g vs %.17g, %g nm at %g N %g E az %d", b.distance_m,
                                       a.distance_m, lengths_nm[li], lats[la], lon1, az);
                    cr_assert_float_eq(b.cog_rad, a.cog_rad, 1e-10);
                    cr_assert_eq(b.npieces, a.npieces);
                    cr_assert_eq(b.nmid, a.nmid);
                    cr_assert_eq(b.block, a.block);
                    cr_assert_eq(b.lon1_deg, lon1);
                    cr_assert_eq(b.lon2_deg, lon2);
                    for (int k = 0; k < a.nmid; k++) {
                        cr_assert_float_eq(b.mid_lat_deg[k], a.mid_lat_deg[k], 1e-11);
                        cr_assert_float_eq(remainder(b.mid_lon_deg[k] - a.mid_lon_deg[k], 360.0),
                                           0.0, 1e-11);
                        cr_assert(b.mid_lon_deg[k] >= -180 && b.mid_lon_deg[k] < 180);
                        cr_assert_float_eq(b.mid_cog_rad[k], a.mid_cog_rad[k], 1e-10);
                    }
                }
                zm_leg_shape_free(&sh);
            }
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}
