/* The speed core (PRESTAT, Szelangiewicz & Zelazny): the ship's attainable
 * speed where total resistance in wind, waves and current balances the
 * propeller's thrust, solved in surge, sway and yaw for speed, drift and rudder
 * angle under the engine's operating mode and load diagram.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SPEED_H
#define ZERMELO_SPEED_H

#include "zermelo/engine.h"
#include "zermelo/error.h"
#include "zermelo/seastate.h"
#include "zermelo/ship.h"
#include "zermelo/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum zm_speed_status {
    ZM_SPEED_OK = 0,           /* balance found within every limit */
    ZM_SPEED_ENGINE_LIMIT,     /* found, but an engine limit binds (result.limit says which) */
    ZM_SPEED_RUDDER_LIMIT,     /* the rudder angle needed exceeds the rudder's maximum */
    ZM_SPEED_NOT_ATTAINABLE,   /* constant-speed mode: the speed needs more than the engine
                                  allows; or the ship makes no headway */
    ZM_SPEED_NO_CONVERGENCE    /* the solver failed (never returned with NaN values) */
} zm_speed_status;

typedef struct zm_speed_request {
    const zm_ship *ship;
    int condition;             /* index into ship->cond */
    zm_sea_state sea;
    double heading_rad;        /* true heading; with solve_track: the course over ground wanted */
    int solve_track;           /* 1: find the heading that makes good heading_rad over ground */
    zm_engine_setting engine;
    int want_calm;             /* 1: also solve calm water at the same setting (calm_stw_mps) */
} zm_speed_request;

typedef struct zm_speed_result {
    zm_speed_status status;
    zm_engine_limit limit;     /* the engine limit that binds, if any */
    double stw_mps;            /* V_E, speed through the water */
    double calm_stw_mps;       /* speed in calm water at the same setting (if want_calm) */
    double sog_mps, cog_rad;   /* over ground */
    double heading_rad;
    double drift_rad;          /* course through water minus heading (+ = to starboard) */
    double rudder_rad;         /* + = helm to starboard */
    double prop_rev_s, engine_rev_s;
    double power_w;            /* brake power */
    double fuel_kg_s;
    double thrust_n, torque_nm, advance_ratio, kt, kq;
    double wake, thrust_deduction, eta_r;
    double resistance_calm_n;  /* R_T in calm water at stw */
    double rel_wind_speed_mps, rel_wind_angle_rad, rel_wave_angle_rad;
    zm_force wave, wind, water, rudder; /* water = hull: -R_calm + drift forces */
    int iterations;
    zm_warnings warnings;
} zm_speed_result;

/* Parses nothing, prints nothing: solves the balance for req. Returns ZM_OK
 * whenever a result was produced (including NOT_ATTAINABLE and RUDDER_LIMIT,
 * which are statuses of the result); ZM_EINVAL/ZM_ERANGE for bad requests
 * (sea state outside the model's range, condition index, setting); and
 * ZM_ENOCONV (result.status = NO_CONVERGENCE) when the solver fails. */
int zm_speed_solve(const zm_speed_request *req, zm_speed_result *res, zm_error *err);

/* The balance at a fixed speed through water, for building fast response
 * models: the engine runs at its setting (fuel and SFOC modes converted to
 * power; ZM_MODE_SPEED is not accepted) with the load-diagram limits applied
 * at this speed, in still air and calm water, with external lateral loads
 * ext->y_n, ext->mz_nm (ext->x_n is ignored) balanced by drift and rudder.
 * surge_n is the net surge force (1-t)T + hull + rudder + still-air wind
 * without any external surge load: the speed is attainable where
 * surge_n + external x_n = 0. */
typedef struct zm_speed_probe {
    double surge_n;
    double drift_rad, rudder_rad;
    double prop_rev_s, power_w, thrust_n;
    zm_engine_limit limit;
} zm_speed_probe;

int zm_speed_probe_at(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                      double stw_mps, const zm_force *ext, zm_speed_probe *out, zm_error *err);

/* The same with the engine at its setting regardless of the load diagram
 * (out->limit is ZM_LIMIT_NONE): the response model tabulates the free
 * engine and the engine on its limits as two smooth regimes and takes the
 * binding one, instead of interpolating across the kink where a limit sets
 * in. */
int zm_speed_probe_free(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                        double stw_mps, const zm_force *ext, zm_speed_probe *out, zm_error *err);

/* The ship file's default engine setting: service_power_frac of MCR. */
zm_engine_setting zm_speed_default_setting(const zm_ship *ship);

const char *zm_speed_status_name(zm_speed_status s);

#ifdef __cplusplus
}
#endif
#endif
