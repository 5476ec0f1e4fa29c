/* A voyage's surroundings in one call (zm_surroundings_open): the region
 * is the router's margin around the geodesic's box and one degree more
 * (computed here by hand); the waypoints are moved to navigable water or
 * refused with the fault the command line words; the response models are
 * built and saved on a first call and read from the cache on a second,
 * giving the same evaluator bit for bit.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <string.h>

#include "zermelo/zermelo.h"

static char dir[64], storm[128];

/* A small storm forecast: 40-60 N, 30 W-5 E, 1 deg, 96 h from 2026-01-10. */
static void setup(void)
{
    snprintf(dir, sizeof dir, "/tmp/zm-surr-XXXXXX");
    cr_assert(mkdtemp(dir));
    snprintf(storm, sizeof storm, "%s/storm.nc", dir);
    zm_synth_params p;
    zm_synth_defaults(&p, ZM_SYNTH_NORTH_ATLANTIC_STORM);
    p.lat_min_deg = 40;
    p.lat_max_deg = 60;
    p.lon_min_deg = -30;
    p.lon_max_deg = 5;
    p.res_deg = 1;
    p.duration_s = 96 * 3600.0;
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&p, storm, &err), ZM_OK, "%s", err.msg);
}

static void teardown(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    cr_assert_eq(system(cmd), 0);
}

/* A request from (lat0, lon0) to (lat1, lon1) departing at t_s, land off,
 * no evaluator: the caller changes what it tests. */
static zm_surroundings_request request(const zm_ship *s, double *lat, double *lon, double t_s)
{
    zm_surroundings_request rq;
    memset(&rq, 0, sizeof rq);
    rq.leg.ship = s;
    rq.leg.condition = s->default_condition;
    rq.leg.nsettings = 1;
    rq.leg.settings[0] = zm_speed_default_setting(s);
    rq.leg.substep_m = 10 * 1852.0;
    rq.leg.coast_distance_m = 2 * 1852.0;
    rq.npoints = 2;
    rq.lat_deg = lat;
    rq.lon_deg = lon;
    rq.t_depart_s = t_s;
    static const char *paths[1];
    paths[0] = storm;
    rq.forecast_paths = paths;
    rq.nforecast = 1;
    rq.resolution_deg = 1;
    rq.snap_limit_m = 5 * 1852.0;
    return rq;
}

#define T0 1768046400.0 /* 2026-01-10T12:00Z */

Test(surroundings, margin_and_region_by_hand) /* oracle: the rule written out */
{
    cr_assert_eq(zm_route_margin_deg(5), 2.0); /* 15 % of 5 is less than 2 */
    cr_assert_eq(zm_route_margin_deg(40), 0.15 * 40);
    /* from 45 N 25 W to 45 N 5 W: longitudes -25..-5 (span 20, margin 3, + 1) */
    double lat[2] = {45, 45}, lon[2] = {-25, -5}, box[4];
    zm_error err = {0};
    cr_assert_eq(zm_geodesic_box(2, lat, lon, box, &err), ZM_OK);
    cr_assert_float_eq(box[2], -25, 1e-12);
    cr_assert_float_eq(box[3], -5, 1e-12);
    cr_assert_float_eq(box[0], 45, 1e-12); /* the geodesic arcs north of the parallel */
    cr_assert(box[1] > 45.3 && box[1] < 45.6, "%.4f", box[1]); /* about 45.43 on the sphere */
    zm_region r;
    zm_voyage_region(box, &r);
    double m = fmax(2.0, 0.15 * (box[3] - box[2])) + 1;
    cr_assert_float_eq(m, 4, 1e-12);
    cr_assert_float_eq(r.lon_min_deg, -29, 1e-12);
    cr_assert_float_eq(r.lon_max_deg, -1, 1e-12);
    cr_assert_float_eq(r.lat_min_deg, 41, 1e-12);
    cr_assert_float_eq(r.lat_max_deg, box[1] + 4, 1e-12);
    /* near the pole the region stops at 89 N */
    double polar[4] = {80, 88, 0, 10};
    zm_voyage_region(polar, &r);
    cr_assert_eq(r.lat_max_deg, 89);
}

Test(surroundings, region_read_and_faults, .init = setup, .fini = teardown, .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    double lat[2] = {45, 45}, lon[2] = {-25, -5};
    zm_surroundings_request rq = request(s, lat, lon, T0);
    zm_surroundings su;
    zm_error err = {0};
    cr_assert_eq(zm_surroundings_open(&rq, &su, &err), ZM_OK, "%s", err.msg);
    cr_assert_float_eq(su.region.lon_min_deg, -29, 1e-12); /* as worked out above */
    cr_assert_float_eq(su.region.lon_max_deg, -1, 1e-12);
    cr_assert(su.forecast && !su.land && !su.ev);
    cr_assert_eq(su.leg.forecast, su.forecast);
    zm_surroundings_close(&su);
    /* a departure after the forecast's 96 h */
    rq.t_depart_s = T0 + 200 * 3600;
    cr_assert_eq(zm_surroundings_open(&rq, &su, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "departure 2026-01-18T20:00:00Z lies outside the forecast "
                              "(2026-01-10T00:00:00Z to 2026-01-14T00:00:00Z)"),
              "%s", err.msg);
    zm_surroundings_close(&su);
    /* a deadline after its end: the fault, for the command line's --eta */
    rq.t_depart_s = T0;
    rq.t_deadline_s = T0 + 200 * 3600;
    cr_assert_eq(zm_surroundings_open(&rq, &su, &err), ZM_ERANGE);
    cr_assert_eq(su.fault, ZM_SETUP_DEADLINE_AFTER_END);
    zm_surroundings_close(&su);
    /* a destination outside the file */
    rq.t_deadline_s = 0;
    lon[1] = 20;
    cr_assert_eq(zm_surroundings_open(&rq, &su, &err), ZM_ERANGE);
    cr_assert_eq(su.fault, ZM_SETUP_POINT_OUTSIDE);
    cr_assert_eq(su.fault_point, 1);
    cr_assert(strstr(err.msg, "destination 45.0000,20.0000 lies outside the forecast"), "%s",
              err.msg);
    zm_surroundings_close(&su);
    zm_ship_destroy(s);
}

Test(surroundings, waypoint_on_land_moved_or_refused, .init = setup, .fini = teardown,
     .timeout = 120)
{
    zm_ship *s = load_ship("bulker-185.ship");
    double lat[2] = {49.3, 47}, lon[2] = {-1.0, -20}; /* inland of the Baie de Seine */
    zm_surroundings_request rq = request(s, lat, lon, T0);
    rq.land = 1;
    rq.snap_limit_m = 100 * 1852.0;
    zm_surroundings su;
    zm_error err = {0};
    cr_assert_eq(zm_surroundings_open(&rq, &su, &err), ZM_OK, "%s", err.msg);
    const zm_setup_point *p = &su.point[0];
    cr_assert(p->moved && p->moved_m > 1852 && p->where, "moved %g m", p->moved_m);
    cr_assert_str_eq(p->where, "on land");
    cr_assert_eq(p->given_lat_deg, 49.3);
    cr_assert_eq(zm_landmask_classify(su.land, p->lat_deg, p->lon_deg, 2 * 1852.0), ZM_GEO_WATER);
    cr_assert(!su.point[1].moved);
    double moved_m = p->moved_m;
    zm_surroundings_close(&su);
    /* a snap limit shorter than the way to water: refused, naming the distance */
    rq.snap_limit_m = 0.5 * moved_m;
    cr_assert_eq(zm_surroundings_open(&rq, &su, &err), ZM_ERANGE);
    cr_assert_eq(su.fault, ZM_SETUP_SNAP_TOO_FAR);
    cr_assert_eq(su.fault_point, 0);
    char want[64];
    snprintf(want, sizeof want, "is %.1f nm away", moved_m / 1852.0);
    cr_assert(strstr(err.msg, "departure 49.3000,-1.0000 is on land") && strstr(err.msg, want),
              "%s", err.msg);
    zm_surroundings_close(&su);
    zm_ship_destroy(s);
}

Test(surroundings, models_from_the_cache_on_a_second_call, .init = setup, .fini = teardown,
     .timeout = 300)
{
    zm_ship *s = load_ship("bulker-185.ship");
    double lat[2] = {45, 47}, lon[2] = {-25, -10};
    zm_surroundings_request rq = request(s, lat, lon, T0);
    rq.evaluator = 1;
    rq.leg.seakeeping = 1;
    rq.cache_dir = dir;
    zm_surroundings a, b;
    zm_error err = {0};
    cr_assert_eq(zm_surroundings_open(&rq, &a, &err), ZM_OK, "%s", err.msg);
    cr_assert(a.ev);
    cr_assert(!a.models.last.from_cache && a.models.last.saved, "%s", a.models.notes);
    cr_assert_eq(a.models.sets, 1);
    cr_assert_eq(zm_surroundings_open(&rq, &b, &err), ZM_OK, "%s", err.msg);
    cr_assert(b.models.last.from_cache, "%s", b.models.notes);
    cr_assert_str_eq(a.models.last.path, b.models.last.path);
    cr_assert_str_empty(b.models.notes);
    cr_assert_eq(zm_leg_evaluator_max_sog(a.ev), zm_leg_evaluator_max_sog(b.ev));
    zm_leg_result ra, rb;
    const zm_leg_request lq = {
        .lat1_deg = 45, .lon1_deg = -25, .lat2_deg = 46, .lon2_deg = -20, .t_depart_s = T0};
    cr_assert_eq(zm_leg_evaluate(a.ev, &lq, &ra, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_leg_evaluate(b.ev, &lq, &rb, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(ra.block, rb.block);
    cr_assert_eq(ra.leg.fuel_kg, rb.leg.fuel_kg);
    cr_assert_eq(ra.leg.t_end_s, rb.leg.t_end_s);
    zm_surroundings_close(&a);
    zm_surroundings_close(&b);
    /* without a cache directory: built, nothing saved */
    rq.cache_dir = NULL;
    cr_assert_eq(zm_surroundings_open(&rq, &a, &err), ZM_OK, "%s", err.msg);
    cr_assert(!a.models.last.from_cache && !a.models.last.saved);
    cr_assert_str_empty(a.models.last.path);
    zm_surroundings_close(&a);
    zm_ship_destroy(s);
}
