/* The leg evaluator: a geodesic leg sailed in pieces through the forecast
 * with the response model (the full solver where the model says "outside"),
 * blocked by land, depth, missing or out-of-range weather, or no headway.
 * SPDX-License-Identifier: MIT */
#include "zermelo/leg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/model_cache.h"
#include "zermelo/speed.h"
#include "messages.h"
#include "route_speed.h"

struct zm_leg_evaluator {
    zm_leg_config cfg;
    zm_response *model[ZM_MAX_SETTINGS];
    double draught_m;
    double max_current_mps; /* zm_forecast_max_current */
    double idle_fuel_kg_s;  /* lowest setting in calm water: hove-to, waiting out weather */
    zm_seakeeping_config sk_cfg;
    zm_criteria criteria;
    zm_sk_table *sk;         /* NULL when seakeeping is off */
    zm_speed_ladder *ladder; /* settings at constant speed (ZM_MODE_SPEED): route_speed.c */
    int shared;              /* 1: model, sk and ladder belong to another evaluator
                                (zm_leg_evaluator_share) */
};

/* The calm-water speed of setting s [m/s]. */
static double setting_calm_speed(const zm_leg_evaluator *ev, int s)
{
    return ev->ladder ? zm_speed_ladder_calm(ev->ladder, ev->cfg.settings[s].value)
                      : zm_response_calm_speed(ev->model[s]);
}

const char *zm_block_name(zm_block b)
{
    switch (b) {
    case ZM_BLOCK_NONE: return "none";
    case ZM_BLOCK_LAND: return "land or coast";
    case ZM_BLOCK_DEPTH: return "shallow water";
    case ZM_BLOCK_OUTSIDE: return "outside the forecast";
    case ZM_BLOCK_NO_DATA: return "no forecast data";
    case ZM_BLOCK_HS: return "wave height beyond the limit";
    case ZM_BLOCK_WIND: return "wind beyond the limit";
    case ZM_BLOCK_NO_HEADWAY: return "no headway";
    case ZM_BLOCK_STEERING: return "drift or rudder beyond their limits";
    case ZM_BLOCK_SLOW: return "speed below a quarter of the calm-water speed";
    case ZM_BLOCK_MODEL: return "weather outside the response model's tables";
    case ZM_BLOCK_UNSETTLED: return "no steady course (drift and rudder at or near their limits)";
    case ZM_BLOCK_SEAKEEPING: return "seakeeping criterion beyond its limit";
    }
    return "unknown";
}

int zm_leg_reduced_settings(const zm_engine_setting *base, zm_engine_setting out[ZM_MAX_SETTINGS])
{
    static const double frac[] = {1.0, 0.8, 0.6, 0.45, 0.3};
    int n = base->mode == ZM_MODE_SFOC ? 1 : (int)(sizeof frac / sizeof frac[0]);
    for (int k = 0; k < n; k++) {
        out[k] = *base;
        out[k].value *= frac[k];
    }
    return n;
}

int zm_leg_evaluator_create(const zm_leg_config *cfg, zm_leg_evaluator **out, zm_error *err)
{
    *out = NULL;
    if (!cfg->ship || !cfg->forecast)
        return zm_error_set(err, ZM_EINVAL, "leg evaluator needs a ship and a forecast");
    if (cfg->nsettings < 0 || cfg->nsettings > ZM_MAX_SETTINGS)
        return zm_error_set(err, ZM_EINVAL, "between 1 and %d engine settings, got %d",
                            ZM_MAX_SETTINGS, cfg->nsettings);
    if (!(cfg->substep_m > 0))
        return zm_error_set(err, ZM_EINVAL, "leg sub-step must be positive, got %g m",
                            cfg->substep_m);
    const zm_field_role need[] = {ZM_ROLE_HS, ZM_ROLE_T1, ZM_ROLE_WAVE_FROM};
    for (size_t i = 0; i < sizeof need / sizeof need[0]; i++)
        if (!zm_forecast_field(cfg->forecast, need[i]))
            return zm_error_set(err, ZM_EINVAL,
                                "the forecast has no %s field, which routing needs (see "
                                "zermelo forecast info)",
                                zm_field_role_name(need[i]));
    zm_leg_evaluator *ev = calloc(1, sizeof *ev);
    if (!ev)
        return zm_error_set(err, ZM_ENOMEM, "leg evaluator: out of memory");
    ev->cfg = *cfg;
    const zm_hull *h = &cfg->ship->cond[cfg->condition].hull;
    ev->draught_m = fmax(h->draught_fore_m, h->draught_aft_m);
    ev->max_current_mps = zm_forecast_max_current(cfg->forecast);
    /* Settings at constant speed: all of them, read off one ladder of
     * constant-power models (route_speed.c). */
    int speed_mode = cfg->nsettings > 0 && cfg->settings[0].mode == ZM_MODE_SPEED;
    for (int s = 0; s < cfg->nsettings; s++)
        if ((cfg->settings[s].mode == ZM_MODE_SPEED) != speed_mode ||
            (speed_mode && !(cfg->settings[s].value > 0))) {
            zm_leg_evaluator_destroy(ev);
            return zm_error_set(err, ZM_EINVAL,
                                "engine settings at a constant speed (positive) go alone, not "
                                "mixed with other modes");
        }
    /* One response model per setting, sharing their wave table, built in
     * parallel (zm_response_build_set), or as the caller's builder does. */
    int rc = cfg->nsettings == 0 ? ZM_OK /* legs at a given speed only */
             : speed_mode        ? zm_speed_ladder_create(cfg, &ev->ladder, err)
             : cfg->models       ? zm_model_cache_build_set(cfg->models, cfg->ship, cfg->condition,
                                                            cfg->settings, cfg->nsettings, ev->model, err)
                                 : zm_response_build_set(cfg->ship, cfg->condition, cfg->settings,
                                                         cfg->nsettings, ev->model, err);
    if (rc) {
        zm_leg_evaluator_destroy(ev);
        return rc;
    }
    double vmax = 0;
    ev->idle_fuel_kg_s = INFINITY;
    for (int s = 0; s < cfg->nsettings; s++) {
        vmax = fmax(vmax, setting_calm_speed(ev, s));
        zm_sea_state calm;
        memset(&calm, 0, sizeof calm);
        zm_response_point p;
        if (ev->ladder) {
            zm_speed_piece how;
            rc = zm_speed_ladder_piece(ev->ladder, &calm, 0, cfg->settings[s].value, 0, &p, &how,
                                       err);
            if (rc) {
                zm_leg_evaluator_destroy(ev);
                return rc;
            }
        } else
            zm_response_eval(ev->model[s], &calm, 0, &p);
        if (isfinite(p.fuel_kg_s) && p.fuel_kg_s < ev->idle_fuel_kg_s)
            ev->idle_fuel_kg_s = p.fuel_kg_s;
    }
    if (!isfinite(ev->idle_fuel_kg_s))
        ev->idle_fuel_kg_s = 0;
    if (cfg->seakeeping) {
        /* the fast tables of seakeeping_response.c on the grid of
         * zm_leg_seakeeping_tables, up to the fastest calm speed */
        rc = zm_seakeeping_config_default(cfg->ship, cfg->condition, &ev->sk_cfg, err);
        if (!rc)
            rc = zm_criteria_for_ship(cfg->ship, cfg->condition,
                                      cfg->criteria_set > 0 ? cfg->criteria_set - 1 : -1,
                                      &ev->criteria, err);
        if (!rc)
            rc = zm_leg_seakeeping_tables(&ev->sk_cfg, vmax, &ev->sk, err);
        if (rc) {
            zm_leg_evaluator_destroy(ev);
            return rc;
        }
    }
    *out = ev;
    return ZM_OK;
}

int zm_leg_evaluator_share(const zm_leg_evaluator *base, const zm_forecast *forecast,
                           zm_leg_evaluator **out, zm_error *err)
{
    *out = NULL;
    const zm_field_role need[] = {ZM_ROLE_HS, ZM_ROLE_T1, ZM_ROLE_WAVE_FROM};
    for (size_t i = 0; i < sizeof need / sizeof need[0]; i++)
        if (!forecast || !zm_forecast_field(forecast, need[i]))
            return zm_error_set(err, ZM_EINVAL,
                                "the forecast has no %s field, which routing needs (see "
                                "zermelo forecast info)",
                                zm_field_role_name(need[i]));
    zm_leg_evaluator *ev = malloc(sizeof *ev);
    if (!ev)
        return zm_error_set(err, ZM_ENOMEM, "leg evaluator: out of memory");
    *ev = *base;
    ev->cfg.forecast = forecast;
    ev->max_current_mps = zm_forecast_max_current(forecast);
    ev->shared = 1;
    *out = ev;
    return ZM_OK;
}

void zm_leg_evaluator_destroy(zm_leg_evaluator *ev)
{
    if (!ev)
        return;
    if (ev->shared) {
        free(ev);
        return;
    }
    for (int s = 0; s < ZM_MAX_SETTINGS; s++)
        zm_response_destroy(ev->model[s]);
    zm_sk_table_destroy(ev->sk);
    zm_speed_ladder_destroy(ev->ladder);
    free(ev);
}

const zm_leg_config *zm_leg_evaluator_config(const zm_leg_evaluator *ev)
{
    return &ev->cfg;
}

int zm_leg_evaluator_nsettings(const zm_leg_evaluator *ev)
{
    return ev->cfg.nsettings;
}

double zm_leg_evaluator_idle_fuel_rate(const zm_leg_evaluator *ev)
{
    return ev->idle_fuel_kg_s;
}

const zm_ship *zm_leg_evaluator_ship(const zm_leg_evaluator *ev)
{
    return ev->cfg.ship;
}

const zm_landmask *zm_leg_evaluator_land(const zm_leg_evaluator *ev, double *coast_distance_m)
{
    if (coast_distance_m)
        *coast_distance_m = ev->cfg.coast_distance_m;
    return ev->cfg.land;
}

double zm_leg_evaluator_max_sog(const zm_leg_evaluator *ev)
{
    double v = 0;
    for (int s = 0; s < ev->cfg.nsettings; s++)
        v = fmax(v, setting_calm_speed(ev, s));
    /* Through the water: the response tables stop at 1.12 x the calm speed
     * and the full solver stays below 1.15 x in a following gale (measured:
     * docs/benchmarks-routing.md). Over the ground, plus the strongest
     * current anywhere in the forecast (the model accepts at most
     * ZM_CURRENT_MAX_MPS). The router checks every edge against this bound
     * and searches again without it if one ever exceeds it. */
    return 1.15 * v + fmin(ev->max_current_mps, ZM_CURRENT_MAX_MPS);
}

double zm_leg_evaluator_max_sog_in(const zm_leg_evaluator *ev, double lat_min, double lat_max,
                                   double lon_min, double lon_max)
{
    double v = 0;
    for (int s = 0; s < ev->cfg.nsettings; s++)
        v = fmax(v, setting_calm_speed(ev, s));
    double c = zm_forecast_max_current_in(ev->cfg.forecast, lat_min, lat_max, lon_min, lon_max);
    c = fmin(c, ev->max_current_mps); /* as zm_leg_evaluator_max_sog */
    return 1.15 * v + fmin(c, ZM_CURRENT_MAX_MPS);
}

static int blocked(zm_leg_result *res, zm_block why, double lat, double lon, double t)
{
    res->block = why;
    res->block_lat_deg = lat;
    res->block_lon_deg = lon;
    res->block_time_s = t;
    return ZM_OK;
}

static int crab_fixed_point(const zm_response *m, const zm_sea_state *sea, double track,
                            zm_response_point *p)
{
    zm_response_point q, best;
    double h = track, bestd = INFINITY;
    for (int it = 0; it < 8; it++) {
        zm_response_eval(m, sea, h, &q);
        if (q.status == ZM_RESPONSE_OUTSIDE || !(q.sog_mps > 0))
            return 0;
        double d = remainder(q.cog_rad - track, 2 * M_PI);
        if (fabs(d) < bestd) {
            bestd = fabs(d);
            best = q;
        }
        if (fabs(d) < 1e-4)
            break;
        h -= d;
    }
    if (!(bestd < 0.02))
        return 0;
    *p = best;
    p->sog_mps *= cos(bestd);
    p->cog_rad = track;
    return 1;
}

/* The full solver on one piece: the ship at setting e holding the course
 * `track` in sea. */
static int solve_piece(const zm_leg_evaluator *ev, const zm_sea_state *sea, double track,
                       const zm_engine_setting *e, zm_speed_result *r, zm_error *err)
{
    zm_speed_request q;
    memset(&q, 0, sizeof q);
    q.ship = ev->cfg.ship;
    q.condition = ev->cfg.condition;
    q.sea = *sea;
    q.heading_rad = track;
    q.solve_track = 1;
    q.engine = *e;
    return zm_speed_solve(&q, r, err);
}

/* The full solver's state r as a response point (no headway where the
 * setting is not attainable). */
static void point_from_solver(const zm_speed_result *r, zm_response_point *p)
{
    p->status = r->status == ZM_SPEED_ENGINE_LIMIT ? ZM_RESPONSE_ENGINE_LIMIT : ZM_RESPONSE_OK;
    p->limit = r->limit;
    p->stw_mps = r->status == ZM_SPEED_NOT_ATTAINABLE ? 0 : r->stw_mps;
    p->sog_mps = r->status == ZM_SPEED_NOT_ATTAINABLE ? 0 : r->sog_mps;
    p->cog_rad = r->cog_rad;
    p->heading_rad = r->heading_rad;
    p->drift_rad = r->drift_rad;
    p->rudder_rad = r->rudder_rad;
    p->prop_rev_s = r->prop_rev_s;
    p->power_w = r->power_w;
    p->fuel_kg_s = r->fuel_kg_s;
}

/* The ship on one piece: sea state there and then, and the attainable
 * state making good `track`. */
static int sail_piece(const zm_leg_evaluator *ev, int setting, const zm_sea_state *sea,
                      double track, int flags, const zm_response_point *hint, zm_response_point *p,
                      int *fallback, zm_block *why, zm_error *err)
{
    *why = ZM_BLOCK_NONE;
    if (ev->ladder) { /* at a constant speed (route_speed.c) */
        zm_speed_piece how;
        int rc = zm_speed_ladder_piece(ev->ladder, sea, track, ev->cfg.settings[setting].value,
                                       flags, p, &how, err);
        *fallback = how.fallback;
        *why = how.why;
        return rc;
    }
    /* from the leg's previous piece where the model settled it */
    zm_response_eval_track_from(ev->model[setting], sea, track, hint, p);
    *fallback = 0;
    if (p->status != ZM_RESPONSE_OUTSIDE)
        return ZM_OK;
    /* Beyond the lateral table the course needs more than the rudder's
     * maximum angle or a drift beyond the hull regressions' range (the
     * table spans 1.25 x both at every speed row, response.c): not a course
     * to plan (the full solver holds such pieces within both limits
     * hardly ever: docs/benchmarks-routing.md). */
    if (p->outside & ZM_OUTSIDE_LATERAL) {
        *why = ZM_BLOCK_STEERING;
        return ZM_OK;
    }
    /* The course did not settle (eval_track's secant search on the heading
     * jumps between solutions in heavy weather at low settings): a plain
     * fixed point on the crab angle with the model at fixed headings, kept
     * if it comes within 0.02 rad (1.1 deg) of the track. The piece is then
     * sailed at that heading, its speed over ground projected on the track;
     * the cross-track offset it leaves (at most 2 % of the piece, 370 m on
     * 10 nm) is made good by the next piece, which aims at its own course,
     * and time and fuel change by less than 2e-4. Without it the full
     * solver (milliseconds each) takes these, which are many in a storm. */
    if (p->outside == ZM_OUTSIDE_NOCONV && crab_fixed_point(ev->model[setting], sea, track, p)) {
        *fallback = 0;
        return ZM_OK;
    }
    if (p->outside & ZM_OUTSIDE_SLOW) {
        *why = ZM_BLOCK_SLOW;
        return ZM_OK;
    }
    /* The course did not settle and the model cannot settle the balance at
     * the track's own heading either. Such a piece is blocked: as steering
     * where the model's balance needs more rudder or drift than the tables
     * hold, else as unsettled. The full solver, milliseconds each, would
     * hold few of them within its rudder and drift limits, at several
     * times the search's cost, without changing the route
     * (docs/benchmarks-routing.md). The full solver still takes the pieces
     * the model answers at the track heading but not along the track, and
     * the other reasons (period, speed range). */
    if ((p->outside & ZM_OUTSIDE_NOCONV) &&
        !(p->outside & (ZM_OUTSIDE_PERIOD | ZM_OUTSIDE_SPEED))) {
        zm_response_point h;
        zm_response_eval(ev->model[setting], sea, track, &h);
        if (h.status == ZM_RESPONSE_OUTSIDE &&
            (h.outside & (ZM_OUTSIDE_NOCONV | ZM_OUTSIDE_LATERAL))) {
            *why = (h.outside & ZM_OUTSIDE_LATERAL) ? ZM_BLOCK_STEERING : ZM_BLOCK_UNSETTLED;
            return ZM_OK;
        }
        /* The model answers at the track's heading but settles no heading
         * that makes good the track: the crab angle such weather asks for
         * takes the balance off the tables. The full solver finds no usable
         * steady state for most such pieces, and blocking them all leaves
         * the routes unchanged and the searches faster
         * (docs/benchmarks-routing.md): the route planner's choice
         * (block_unsettled); the audit asks the solver. */
        if (ev->cfg.block_unsettled) {
            *why = ZM_BLOCK_UNSETTLED;
            return ZM_OK;
        }
    }
    if (flags & ZM_LEG_MODEL_ONLY) {
        *why = ZM_BLOCK_MODEL;
        return ZM_OK;
    }
    /* The tables do not cover this point: ask the full solver. */
    *fallback = 1;
    zm_speed_result r;
    int rc = solve_piece(ev, sea, track, &ev->cfg.settings[setting], &r, err);
    if (rc == ZM_ENOCONV) {
        zm_error_clear(err);
        p->stw_mps = p->sog_mps = 0; /* no steady state: treated as no headway */
        return ZM_OK;
    }
    if (rc)
        return rc;
    /* holding the course needs more rudder than the rudder has, or a drift
     * beyond the ~15 deg validity of the hull regressions (as the response
     * model's tables, DRIFT_MAX of response.c) */
    if (r.status == ZM_SPEED_RUDDER_LIMIT ||
        (r.status != ZM_SPEED_NOT_ATTAINABLE && fabs(r.drift_rad) > 15 * M_PI / 180)) {
        *why = ZM_BLOCK_STEERING;
        return ZM_OK;
    }
    point_from_solver(&r, p);
    return ZM_OK;
}

/* ev's coastline and bathymetry verdicts on g's leg (its ends set): 1 and
 * g's block when either blocks it (no pieces then), else 0. */
static int geometry_blocked(const zm_leg_evaluator *ev, zm_leg_geometry *g)
{
    const zm_leg_config *cfg = &ev->cfg;
    const double lat1 = g->lat1_deg, lon1 = g->lon1_deg, lat2 = g->lat2_deg, lon2 = g->lon2_deg;
    g->block = ZM_BLOCK_NONE;
    g->block_lat_deg = g->block_lon_deg = 0;
    g->npieces = g->nmid = 0;
    if (cfg->land) {
        double bl, bo;
        zm_geo_status s =
            zm_landmask_segment(cfg->land, lat1, lon1, lat2, lon2, cfg->coast_distance_m, &bl, &bo);
        if (s != ZM_GEO_WATER) {
            g->block = ZM_BLOCK_LAND;
            g->block_lat_deg = bl;
            g->block_lon_deg = bo;
            return 1;
        }
    }
    if (cfg->bathymetry) {
        double bl, bo;
        zm_geo_status s = zm_bathymetry_segment(cfg->bathymetry, lat1, lon1, lat2, lon2,
                                                ev->draught_m, cfg->ukc_m, &bl, &bo);
        /* beyond the user's bathymetry grid the depth is unknown, not shallow */
        if (s != ZM_GEO_WATER && s != ZM_GEO_OUTSIDE) {
            g->block = ZM_BLOCK_DEPTH;
            g->block_lat_deg = bl;
            g->block_lon_deg = bo;
            return 1;
        }
    }
    return 0;
}

static int leg_pieces(const zm_leg_evaluator *ev, double dist)
{
    int n = (int)ceil(dist / ev->cfg.substep_m);
    return n < 1 ? 1 : n;
}

int zm_leg_geometry_init(const zm_leg_evaluator *ev, double lat1, double lon1, double lat2,
                         double lon2, zm_leg_geometry *g, zm_error *err)
{
    g->lat1_deg = lat1;
    g->lon1_deg = lon1;
    g->lat2_deg = lat2;
    g->lon2_deg = lon2;
    g->block = ZM_BLOCK_NONE;
    g->block_lat_deg = g->block_lon_deg = 0;
    g->npieces = g->nmid = 0;
    double dist, azi1, azi2;
    int rc = zm_geo_inverse(lat1, lon1, lat2, lon2, &dist, &azi1, &azi2, err);
    if (rc)
        return rc;
    g->distance_m = dist;
    g->cog_rad = azi1;
    if (geometry_blocked(ev, g))
        return ZM_OK;
    int n = leg_pieces(ev, dist);
    g->npieces = n;
    g->piece_m = dist / n;
    if (n <= ZM_LEG_GEOMETRY_PIECES) {
        for (int k = 0; k < n; k++)
            if ((rc = zm_geo_direct(lat1, lon1, azi1, (k + 0.5) * g->piece_m, &g->mid_lat_deg[k],
                                    &g->mid_lon_deg[k], &g->mid_cog_rad[k], err)))
                return rc;
        g->nmid = n;
    }
    return ZM_OK;
}

int zm_leg_shape_init(const zm_leg_evaluator *ev, double lat1, double lat2, double dlon,
                      zm_leg_shape *s, zm_error *err)
{
    memset(s, 0, sizeof *s);
    s->lat1_deg = lat1;
    s->lat2_deg = lat2;
    s->dlon_deg = dlon;
    double azi2;
    int rc = zm_geo_inverse(lat1, 0, lat2, dlon, &s->distance_m, &s->cog_rad, &azi2, err);
    if (rc)
        return rc;
    int n = leg_pieces(ev, s->distance_m);
    s->npieces = n;
    s->piece_m = s->distance_m / n;
    if (n > ZM_LEG_GEOMETRY_PIECES)
        return ZM_OK;
    if (!(s->mid = malloc(3 * (size_t)n * sizeof *s->mid)))
        return zm_error_set(err, ZM_ENOMEM, "leg shape: out of memory");
    for (int k = 0; k < n; k++)
        if ((rc = zm_geo_direct(lat1, 0, s->cog_rad, (k + 0.5) * s->piece_m, &s->mid[3 * k],
                                &s->mid[3 * k + 1], &s->mid[3 * k + 2], err))) {
            zm_leg_shape_free(s);
            return rc;
        }
    s->nmid = n;
    return ZM_OK;
}

void zm_leg_shape_free(zm_leg_shape *s)
{
    if (!s)
        return;
    free(s->mid);
    s->mid = NULL;
    s->nmid = 0;
}

void zm_leg_geometry_from_shape(const zm_leg_evaluator *ev, const zm_leg_shape *s, double lon1,
                                double lon2, zm_leg_geometry *g)
{
    g->lat1_deg = s->lat1_deg;
    g->lon1_deg = lon1;
    g->lat2_deg = s->lat2_deg;
    g->lon2_deg = lon2;
    g->distance_m = s->distance_m;
    g->cog_rad = s->cog_rad;
    if (geometry_blocked(ev, g))
        return;
    g->npieces = s->npieces;
    g->piece_m = s->piece_m;
    for (int k = 0; k < s->nmid; k++) {
        g->mid_lat_deg[k] = s->mid[3 * k];
        /* as zm_geo_direct wraps its longitudes */
        double l = fmod(lon1 + s->mid[3 * k + 1] + 180.0, 360.0);
        g->mid_lon_deg[k] = (l < 0.0 ? l + 360.0 : l) - 180.0;
        g->mid_cog_rad[k] = s->mid[3 * k + 2];
    }
    g->nmid = s->nmid;
}

/* The engine setting as a user reads it: "setting 2 of 5 (power 6096 kW)";
 * setting < 0: the request's speed (speed_mps). */
static void describe_setting(const zm_leg_evaluator *ev, int setting, char *buf, size_t n)
{
    if (setting < 0) {
        snprintf(buf, n, "a given speed");
        return;
    }
    const zm_engine_setting *e = &ev->cfg.settings[setting];
    static const char *const name[] = {"revolutions", "power", "SFOC", "fuel rate", "speed"};
    static const char *const unit[] = {"rpm", "kW", "g/kWh", "t/h", "kn"};
    /* from the SI value to the unit above: rev/s, W, kg/J, kg/s, m/s */
    static const double scale[] = {60.0, 1e-3, 3.6e9, 3.6, 3600.0 / ZM_NMILE_M};
    int m = (int)e->mode;
    if (m < 0 || m > (int)ZM_MODE_SPEED)
        snprintf(buf, n, "setting %d of %d", setting + 1, ev->cfg.nsettings);
    else
        snprintf(buf, n, "setting %d of %d (%s %.4g %s)", setting + 1, ev->cfg.nsettings, name[m],
                 e->value * scale[m], unit[m]);
}

/* err (code rc) prefixed with the leg and, when piece_lat is finite, the
 * piece where it failed, so that the user sees where and when; returns rc. */
static int leg_failed(const zm_leg_evaluator *ev, const zm_leg_geometry *g, double t_depart_s,
                      int setting, double piece_lat, double piece_lon, double piece_t, int rc,
                      zm_error *err)
{
    if (!err)
        return rc;
    char a[40], b[40], when[32], set[96], piece[96] = "";
    describe_setting(ev, setting, set, sizeof set);
    if (isfinite(piece_lat)) {
        char pp[40], pt[32];
        snprintf(piece, sizeof piece, ", piece at %s at %s",
                 zm_format_position(pp, sizeof pp, piece_lat, piece_lon),
                 zm_format_utc_minute(pt, sizeof pt, piece_t));
    }
    err->code = rc;
    zm_error_prefix(err, "leg %s -> %s leaving %s at %s%s: ",
                    zm_format_position(a, sizeof a, g->lat1_deg, g->lon1_deg),
                    zm_format_position(b, sizeof b, g->lat2_deg, g->lon2_deg),
                    zm_format_utc_minute(when, sizeof when, t_depart_s), set, piece);
    return rc;
}

static int sail_leg(const zm_leg_evaluator *ev, const zm_leg_geometry *g, const zm_leg_request *q,
                    zm_leg_result *res, zm_error *err);

/* A constant-speed leg held short of v_asked [m/s] for short_s of its T
 * seconds, at short_stw / short_s on average: says so in reduced_because. */
static void note_shortfall(zm_leg *leg, double short_s, double short_stw, double v_asked, double T)
{
    if (short_s > 0)
        snprintf(leg->reduced_because, sizeof leg->reduced_because,
                 "engine limit: %.2f kn of %.2f kn through the water for %.0f %% of the leg",
                 short_stw / short_s * 3600 / ZM_NMILE_M, v_asked * 3600 / ZM_NMILE_M,
                 100 * short_s / T);
}

/* A setting number the evaluator does not have. */
static int bad_setting(const zm_leg_evaluator *ev, int setting, zm_error *err)
{
    if (ev->cfg.nsettings == 0)
        return zm_error_set(err, ZM_EINVAL,
                            "engine setting %d asked of a leg evaluator without settings (it "
                            "sails legs at a given speed only)",
                            setting);
    return zm_error_set(err, ZM_EINVAL, "engine setting %d out of range 0-%d", setting,
                        ev->cfg.nsettings - 1);
}

/* The ship on one piece at the request's speed: the full solver at that
 * speed holding the course `track`; over the ground, the speed through the
 * water corrected by the shortfall (at most 6 times, to 1 mm/s). A verdict
 * of the solver that ends the leg is a block in *why. */
static int sail_piece_at_speed(const zm_leg_evaluator *ev, const zm_leg_request *q,
                               const zm_sea_state *sea, double track, zm_response_point *p,
                               zm_block *why, zm_leg_result *res, zm_error *err)
{
    *why = ZM_BLOCK_NONE;
    zm_engine_setting e;
    memset(&e, 0, sizeof e);
    e.mode = ZM_MODE_SPEED;
    e.value = q->speed_mps;
    zm_speed_result r;
    for (int it = 0; it < (q->speed_over_ground ? 6 : 1); it++) {
        int rc = solve_piece(ev, sea, track, &e, &r, err);
        if (rc == ZM_ENOCONV || (rc == ZM_OK && r.status == ZM_SPEED_NO_CONVERGENCE)) {
            zm_error_clear(err);
            *why = ZM_BLOCK_UNSETTLED;
            return ZM_OK;
        }
        if (rc == ZM_ERANGE || rc == ZM_EINVAL) {
            snprintf(res->detail, sizeof res->detail, "%.120s", err ? err->msg : "");
            zm_error_clear(err);
            *why = ZM_BLOCK_MODEL;
            return ZM_OK;
        }
        if (rc)
            return rc;
        if (r.status == ZM_SPEED_NOT_ATTAINABLE) {
            *why = ZM_BLOCK_NO_HEADWAY;
            return ZM_OK;
        }
        if (!q->speed_over_ground || fabs(r.sog_mps - q->speed_mps) < 1e-3)
            break;
        e.value = fmax(0.3, e.value + (q->speed_mps - r.sog_mps));
    }
    memset(p, 0, sizeof *p);
    point_from_solver(&r, p);
    return ZM_OK;
}

int zm_leg_evaluate(const zm_leg_evaluator *ev, const zm_leg_request *q, zm_leg_result *res,
                    zm_error *err)
{
    const zm_leg_config *cfg = &ev->cfg;
    if (q->geometry)
        return sail_leg(ev, q->geometry, q, res, err);
    if (!(q->speed_mps > 0) && (q->setting < 0 || q->setting >= cfg->nsettings)) {
        memset(res, 0, sizeof *res);
        return bad_setting(ev, q->setting, err);
    }
    zm_leg_geometry g;
    int rc = zm_leg_geometry_init(ev, q->lat1_deg, q->lon1_deg, q->lat2_deg, q->lon2_deg, &g, err);
    if (rc) {
        memset(res, 0, sizeof *res);
        return leg_failed(ev, &g, q->t_depart_s, q->speed_mps > 0 ? -1 : q->setting, (double)NAN, 0,
                          0, rc, err);
    }
    return sail_leg(ev, &g, q, res, err);
}

/* The leg of q on geometry g (zm_leg_evaluate). */
static int sail_leg(const zm_leg_evaluator *ev, const zm_leg_geometry *g, const zm_leg_request *q,
                    zm_leg_result *res, zm_error *err)
{
    const double t_depart_s = q->t_depart_s;
    /* at a given speed: on the schedule of duration D (zm_leg_request) */
    const int at_speed = q->speed_mps > 0;
    const double D = q->t_arrive_s - t_depart_s;
    const int setting = at_speed ? -1 : q->setting, flags = q->flags;
    const zm_leg_bound *bound = q->bound;
    memset(res, 0, sizeof *res);
    const zm_leg_config *cfg = &ev->cfg;
    if (at_speed && !(D > 0))
        return zm_error_set(err, ZM_EINVAL,
                            "a leg at a given speed needs its arrival after its "
                            "departure");
    if (!at_speed && (setting < 0 || setting >= cfg->nsettings))
        return bad_setting(ev, setting, err);
    const double lat1 = g->lat1_deg, lon1 = g->lon1_deg;
    zm_leg *leg = &res->leg;
    leg->lat_start_deg = lat1;
    leg->lon_start_deg = lon1;
    leg->lat_end_deg = g->lat2_deg;
    leg->lon_end_deg = g->lon2_deg;
    leg->t_start_s = leg->t_end_s = t_depart_s;
    const double dist = g->distance_m, azi1 = g->cog_rad;
    leg->distance_m = dist;
    leg->cog_rad = azi1;
    if (g->block != ZM_BLOCK_NONE)
        return blocked(res, g->block, g->block_lat_deg, g->block_lon_deg, t_depart_s);
    int n = g->npieces, rc;
    double piece = g->piece_m, t = t_depart_s;
    double sog_guess = at_speed ? q->speed_mps : setting_calm_speed(ev, setting);
    /* a constant-speed setting held short of its speed by the engine's limit */
    const double v_asked = !at_speed && ev->ladder ? cfg->settings[setting].value : 0;
    double short_s = 0, short_stw = 0;
    double stw_time = 0, power_time = 0, rev_time = 0;
    double hx = 0, hy = 0, max_wind = -1;
    zm_response_point prev, *hint = NULL; /* the last piece the model settled */
    for (int k = 0; k < n; k++) {
        double latm, lonm, azim;
        if (k < g->nmid) {
            latm = g->mid_lat_deg[k];
            lonm = g->mid_lon_deg[k];
            azim = g->mid_cog_rad[k];
        } else if ((rc = zm_geo_direct(lat1, lon1, azi1, (k + 0.5) * piece, &latm, &lonm, &azim,
                                       err))) {
            return leg_failed(ev, g, t_depart_s, setting, (double)NAN, 0, 0, rc, err);
        }
        double tm =
            at_speed ? t_depart_s + (k + 0.5) / n * D : t + 0.5 * piece / fmax(sog_guess, 0.5);
        zm_sample smp;
        zm_forecast_sample(cfg->forecast, tm, latm, lonm, &smp);
        zm_sample_status worst = smp.waves;
        /* accepted gaps: wind and current outside their fields are calm
         * (zm_forecast_sample leaves their parts 0) */
        const int gap_ok = cfg->partial_forecast;
        if ((smp.wind == ZM_SAMPLE_OUTSIDE && !gap_ok) || smp.wind == ZM_SAMPLE_NO_DATA)
            worst = worst > smp.wind ? worst : smp.wind;
        if ((smp.current == ZM_SAMPLE_OUTSIDE && !gap_ok) || smp.current == ZM_SAMPLE_NO_DATA)
            worst = worst > smp.current ? worst : smp.current;
        if (worst == ZM_SAMPLE_OUTSIDE || worst == ZM_SAMPLE_ABSENT)
            return blocked(res, ZM_BLOCK_OUTSIDE, latm, lonm, tm);
        if (worst == ZM_SAMPLE_NO_DATA)
            return blocked(res, ZM_BLOCK_NO_DATA, latm, lonm, tm);
        const zm_sea_state *sea = &smp.sea;
        if (cfg->max_hs_m > 0 && sea->hs_m > cfg->max_hs_m)
            return blocked(res, ZM_BLOCK_HS, latm, lonm, tm);
        if (cfg->max_wind_mps > 0 && sea->wind_speed_mps > cfg->max_wind_mps)
            return blocked(res, ZM_BLOCK_WIND, latm, lonm, tm);
        zm_response_point p;
        int fb;
        zm_block why;
        if (at_speed) {
            fb = 1; /* every piece is the full solver's */
            rc = sail_piece_at_speed(ev, q, sea, azim, &p, &why, res, err);
        } else {
            rc = sail_piece(ev, setting, sea, azim, flags, hint, &p, &fb, &why, err);
        }
        if (rc)
            return leg_failed(ev, g, t_depart_s, setting, latm, lonm, tm, rc, err);
        if (why != ZM_BLOCK_NONE)
            return blocked(res, why, latm, lonm, tm);
        res->solver_fallbacks += fb;
        if (!at_speed && !(p.sog_mps > 0.05))
            return blocked(res, ZM_BLOCK_NO_HEADWAY, latm, lonm, tm);
        if (ev->sk && sea->hs_m > 0) {
            zm_seakeeping_values sv;
            zm_seakeeping_result sr;
            double rel = remainder(sea->wave_from_rad - p.heading_rad, 2 * M_PI);
            zm_sk_table_eval(ev->sk, p.stw_mps, sea->hs_m, sea->t1_s, rel, &sv);
            zm_criteria_apply(&ev->criteria, &sv, &sr);
            if (sr.worst == ZM_SK_DANGER) {
                snprintf(leg->safety_detail, sizeof leg->safety_detail, "%s beyond its limit",
                         zm_criteria_name(sr.worst_criterion));
                return blocked(res, ZM_BLOCK_SEAKEEPING, latm, lonm, tm);
            }
            if (sr.worst == ZM_SK_WARNING && leg->safety < ZM_LEG_WARNING) {
                leg->safety = ZM_LEG_WARNING;
                snprintf(leg->safety_detail, sizeof leg->safety_detail,
                         "%s above its warning level", zm_criteria_name(sr.worst_criterion));
            }
        }
        double dt = at_speed ? D / n : piece / p.sog_mps;
        sog_guess = p.sog_mps;
        prev = p, hint = fb ? NULL : &prev; /* the next piece's start, if settled */
        if (v_asked > 0 && p.stw_mps < v_asked * (1 - 1e-9)) /* held short by the engine */
            short_s += dt, short_stw += p.stw_mps * dt;
        t += dt;
        leg->fuel_kg += p.fuel_kg_s * dt;
        stw_time += p.stw_mps * dt;
        power_time += p.power_w * dt;
        rev_time += p.prop_rev_s * dt;
        hx += sin(p.heading_rad) * dt;
        hy += cos(p.heading_rad) * dt;
        if (sea->hs_m > leg->hs_m || k == 0) {
            leg->hs_m = sea->hs_m;
            leg->t1_s = sea->t1_s;
            leg->wave_from_rad = sea->wave_from_rad;
        }
        if (sea->wind_speed_mps > max_wind) {
            max_wind = sea->wind_speed_mps;
            leg->wind_speed_mps = sea->wind_speed_mps;
            leg->wind_from_rad = sea->wind_from_rad;
        }
        if (k == n / 2) {
            leg->current_east_mps = sea->current_east_mps;
            leg->current_north_mps = sea->current_north_mps;
        }
        if (bound && k + 1 < n) {
            double rest = bound->max_sog_mps > 0 ? (n - k - 1) * piece / bound->max_sog_mps : 0;
            double tb = t - t_depart_s + rest;
            double lb =
                bound->lambda_kg_per_s >= 0 ? leg->fuel_kg + bound->lambda_kg_per_s * tb : tb;
            if (lb >= bound->max_cost) {
                res->given_up = 1;
                leg->t_end_s = t;
                return ZM_OK;
            }
        }
    }
    double T = at_speed ? D : t - t_depart_s;
    leg->t_end_s = at_speed ? t_depart_s + D : t;
    leg->sog_mps = T > 0 ? dist / T : 0;
    leg->stw_mps = T > 0 ? stw_time / T : 0;
    leg->power_w = T > 0 ? power_time / T : 0;
    leg->prop_rev_s = T > 0 ? rev_time / T : 0;
    double hd = atan2(hx, hy);
    leg->heading_rad = hd < 0 ? hd + 2 * M_PI : hd;
    note_shortfall(leg, short_s, short_stw, v_asked, T);
    return ZM_OK;
}

int zm_leg_seakeeping_tables(const zm_seakeeping_config *cfg, double vmax_mps, zm_sk_table **out,
                             zm_error *err)
{
    double vtop = 1.2 * vmax_mps;
    return zm_sk_table_build(cfg, 1.0, 25.0, 97, vtop, (int)ceil(vtop / 0.5) + 1, out, err);
}
