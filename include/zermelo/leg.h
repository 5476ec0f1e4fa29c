/* The leg evaluator: the one place that judges a leg from a point and time
 * along a geodesic with an engine setting — ship's heading, speed through
 * water and over ground, revolutions, power, fuel, the weather met, or
 * "blocked: why". The route search, the baselines and the audit all use it,
 * so that a planned route and its replay agree by construction.
 * Layer: routing
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_LEG_H
#define ZERMELO_LEG_H

#include "zermelo/engine.h"
#include "zermelo/error.h"
#include "zermelo/forecast.h"
#include "zermelo/geography.h"
#include "zermelo/response.h"
#include "zermelo/seakeeping.h"
#include "zermelo/ship.h"
#include "zermelo/voyage.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ZM_MAX_SETTINGS 8

/* Why a leg is blocked. */
typedef enum zm_block {
    ZM_BLOCK_NONE = 0,
    ZM_BLOCK_LAND,       /* the geodesic touches land or comes too near the coast */
    ZM_BLOCK_DEPTH,      /* shallower than draught + under-keel clearance */
    ZM_BLOCK_OUTSIDE,    /* outside the forecast in time or space */
    ZM_BLOCK_NO_DATA,    /* the forecast has no data there (ice, coast) */
    ZM_BLOCK_HS,         /* Hs above the operator's limit */
    ZM_BLOCK_WIND,       /* wind above the operator's limit */
    ZM_BLOCK_NO_HEADWAY, /* the ship cannot make way on this course (at a given speed:
                            the speed needs more than the engine gives) */
    ZM_BLOCK_STEERING,   /* holding the course needs drift or rudder beyond their limits */
    ZM_BLOCK_SLOW,       /* the ship would make less than a quarter of its calm-water speed
                            at this setting: hove-to weather, not a leg to plan */
    ZM_BLOCK_MODEL,      /* outside the response model's tables, and the full solver was
                            not to be asked (zm_leg_request.flags, ZM_LEG_MODEL_ONLY); at a
                            given speed: outside the ship model's range (the solver's
                            message in zm_leg_result.detail) */
    ZM_BLOCK_UNSETTLED,  /* no settled balance for the course on the response model's
                            tables, at the track's heading or along it (see
                            zm_leg_config.block_unsettled): a course the ship can barely
                            hold, if at all; at a given speed: the full solver found no
                            balance */
    ZM_BLOCK_SEAKEEPING  /* a seakeeping criterion beyond its limit (kept last) */
} zm_block;

const char *zm_block_name(zm_block b);

typedef struct zm_leg_config {
    const zm_ship *ship;
    int condition;
    const zm_forecast *forecast;
    const zm_landmask *land;         /* NULL: no land check */
    double coast_distance_m;         /* safety distance from the coast */
    const zm_bathymetry *bathymetry; /* NULL: no depth check */
    double ukc_m;                    /* under-keel clearance */
    int nsettings;                   /* engine settings, highest first; 0: an evaluator
                                        of legs at a given speed only
                                        (zm_leg_request.speed_mps) */
    zm_engine_setting settings[ZM_MAX_SETTINGS];
    double max_hs_m; /* operator limits; <= 0: none */
    double max_wind_mps;
    double substep_m;    /* longest piece evaluated with one weather sample (> 0) */
    int seakeeping;      /* 1: block pieces where a criterion of the ship's set is
                            beyond its limit, mark warnings (fast seakeeping tables) */
    int criteria_set;    /* 0: the set of the ship file's [seakeeping] section;
                            1 + a zm_criteria_set: that set instead (the ship's
                            own levels still applied) */
    int block_unsettled; /* 1: a piece whose course the response model cannot
                            settle is blocked (ZM_BLOCK_UNSETTLED) instead of
                            asked of the full solver (milliseconds each), which
                            finds no usable steady state for most of them
                            (docs/benchmarks-routing.md): what the route
                            planner uses. 0: the full solver decides (the
                            audit, which must sail the legs it is given) */
    /* 1: wind and current outside their fields' grids or time axes (a
     * forecast accepted with gaps, zermelo/coverage.h) are taken as calm
     * instead of blocking the piece; waves outside still block. */
    int partial_forecast;
    /* Where the settings' response models come from: through this cache
     * (zermelo/model_cache.h: read back or built and saved), or, NULL,
     * built (zm_response_build_set). */
    struct zm_model_cache *models;
} zm_leg_config;

/* The settings of voluntary speed reduction, fastest first: base and the
 * same mode at 80, 60, 45 and 30 % of its value (what `zermelo route` and
 * the audit offer the leg evaluator); a constant-SFOC setting alone (a lower
 * SFOC value is no lower power). Writes them to out, returns their count. */
int zm_leg_reduced_settings(const zm_engine_setting *base, zm_engine_setting out[ZM_MAX_SETTINGS]);

typedef struct zm_leg_evaluator zm_leg_evaluator;

/* Builds the response models of every setting (about a second each; or
 * reads them through cfg->models).
 * The config's pointers must outlive the evaluator. */
int zm_leg_evaluator_create(const zm_leg_config *cfg, zm_leg_evaluator **out, zm_error *err);
void zm_leg_evaluator_destroy(zm_leg_evaluator *ev);

/* An evaluator like base (its configuration, response models and
 * seakeeping tables, shared, not copied) judging legs through `forecast`
 * instead (an ensemble member): what zm_leg_evaluator_create would build
 * with base's configuration and that forecast, without building anything.
 * base and forecast must outlive it; zm_leg_evaluator_destroy frees only
 * what this made. ZM_EINVAL when the forecast lacks Hs, T1 or the wave
 * direction; ZM_ENOMEM. */
int zm_leg_evaluator_share(const zm_leg_evaluator *base, const zm_forecast *forecast,
                           zm_leg_evaluator **out, zm_error *err);

/* Accessors: the number of settings, the ship, and an upper bound of the
 * speed over ground any leg can reach (1.15 x the fastest setting's calm
 * speed plus the strongest current of the forecast, at most
 * ZM_CURRENT_MAX_MPS; docs/benchmarks-routing.md for the evidence behind 1.15). */
int zm_leg_evaluator_nsettings(const zm_leg_evaluator *ev);
const zm_leg_config *zm_leg_evaluator_config(const zm_leg_evaluator *ev); /* as created */
const zm_ship *zm_leg_evaluator_ship(const zm_leg_evaluator *ev);
double zm_leg_evaluator_max_sog(const zm_leg_evaluator *ev);

/* The same bound for the legs whose every point lies in the box
 * lat_min..lat_max, lon_min..lon_max [deg]: with the strongest current
 * sampling can give there (zm_forecast_max_current_in) instead of the
 * strongest anywhere; at most zm_leg_evaluator_max_sog. */
double zm_leg_evaluator_max_sog_in(const zm_leg_evaluator *ev, double lat_min_deg,
                                   double lat_max_deg, double lon_min_deg, double lon_max_deg);

/* The land mask the evaluator checks legs against (NULL: none) and its
 * safety distance from the coast (m), when coast_distance_m is non-NULL. */
const zm_landmask *zm_leg_evaluator_land(const zm_leg_evaluator *ev, double *coast_distance_m);

/* Fuel rate of a ship waiting out weather [kg/s]: hove-to, head to sea at
 * the lowest setting; taken as that setting's rate in calm water (an
 * assumption: in a seaway the governor holds the setting's power, so the
 * rate is close to it). */
double zm_leg_evaluator_idle_fuel_rate(const zm_leg_evaluator *ev);

/* Result of one leg. When blocked, `leg` holds what was known up to the
 * blocking point and block_lat/lon, block_time say where and when. */
typedef struct zm_leg_result {
    zm_block block;
    double block_lat_deg, block_lon_deg, block_time_s;
    zm_leg leg;
    int solver_fallbacks; /* pieces where the response model sent us to the full solver */
    int given_up;         /* zm_leg_evaluate stopped at the request's bound: block is NONE but
                             the leg is incomplete (only the pieces sailed are summed) */
    char detail[128];     /* ZM_BLOCK_MODEL at a given speed: the ship model's message */
} zm_leg_result;

/* Flags of a leg request. ZM_LEG_MODEL_ONLY: where the response model is
 * outside its tables the piece is blocked (ZM_BLOCK_MODEL) instead of
 * asking the full solver: the router's retries when it waits out weather,
 * where heavy weather would send thousands of pieces to the solver. */
enum { ZM_LEG_MODEL_ONLY = 1 };

/* A bound on what a leg may cost the caller: fuel + lambda x time
 * (lambda_kg_per_s < 0: time alone) [kg, or s]. */
typedef struct zm_leg_bound {
    double lambda_kg_per_s;
    double max_cost;    /* the leg is given up once a lower bound of its cost reaches this */
    double max_sog_mps; /* bound of the speed over ground on the rest of the leg (<= 0: none;
                           then the rest counts as free) */
} zm_leg_bound;

/* The geometry of a leg, the same at every setting and departure time: its
 * geodesic, the coastline's and bathymetry's verdicts on it, and the
 * midpoints and courses of its pieces (those of zm_leg_evaluate). A search
 * that sails one edge at several settings, or again after waiting, computes
 * it once (geodesics and the land check cost as much as the ship's
 * response there). */
#define ZM_LEG_GEOMETRY_PIECES 64
typedef struct zm_leg_geometry {
    double lat1_deg, lon1_deg, lat2_deg, lon2_deg;
    double distance_m, cog_rad; /* the geodesic's length and initial course */
    int npieces;
    double piece_m;
    zm_block block; /* ZM_BLOCK_LAND, ZM_BLOCK_DEPTH or ZM_BLOCK_NONE */
    double block_lat_deg, block_lon_deg;
    int nmid; /* midpoints held below: npieces, or 0 beyond ZM_LEG_GEOMETRY_PIECES (then
                 computed as the leg is sailed) */
    double mid_lat_deg[ZM_LEG_GEOMETRY_PIECES], mid_lon_deg[ZM_LEG_GEOMETRY_PIECES],
        mid_cog_rad[ZM_LEG_GEOMETRY_PIECES];
} zm_leg_geometry;

/* Fills g for the leg from (lat1, lon1) to (lat2, lon2) with ev's coastline,
 * bathymetry and piece length. Returns ZM_OK or a geodesic's error. */
int zm_leg_geometry_init(const zm_leg_evaluator *ev, double lat1_deg, double lon1_deg,
                         double lat2_deg, double lon2_deg, zm_leg_geometry *g, zm_error *err);

/* The shape of a leg: its geodesic apart from where it lies east-west (a
 * geodesic on the ellipsoid of revolution moved east by any longitude is
 * again a geodesic, of the same length and courses: the grid search's
 * edges of one row and direction share one shape). The midpoints hold
 * their longitude east of the leg's start. */
typedef struct zm_leg_shape {
    double lat1_deg, lat2_deg, dlon_deg; /* the ends: latitudes, lon2 - lon1 */
    double distance_m, cog_rad;
    int npieces;
    double piece_m;
    int nmid;     /* as zm_leg_geometry's nmid */
    double *mid;  /* 3 x nmid: latitude [deg], longitude east of the start [deg], course [rad] */
} zm_leg_shape;

/* The shape of the leg from (lat1, 0) to (lat2, dlon) with ev's piece
 * length; zm_leg_shape_free releases it. ZM_OK, a geodesic's error, or
 * ZM_ENOMEM. */
int zm_leg_shape_init(const zm_leg_evaluator *ev, double lat1_deg, double lat2_deg,
                      double dlon_deg, zm_leg_shape *s, zm_error *err);
void zm_leg_shape_free(zm_leg_shape *s);

/* g for the leg from (s's lat1, lon1) to (s's lat2, lon2) (lon2 - lon1 =
 * s's dlon up to rounding): s moved east by lon1 (midpoint longitudes
 * wrapped into [-180, 180) as zm_geo_direct gives them), then ev's
 * coastline and bathymetry checks at that place, as zm_leg_geometry_init
 * does them. The result is zm_leg_geometry_init's to rounding (the
 * geodesic computed at longitude 0 instead of lon1). */
void zm_leg_geometry_from_shape(const zm_leg_evaluator *ev, const zm_leg_shape *s,
                                double lon1_deg, double lon2_deg, zm_leg_geometry *g);

/* What to sail: one leg along the geodesic between two points, leaving at a
 * time with one engine setting. Fill it with a designated initializer; the
 * fields left out are 0 / NULL, which is the plain leg. */
typedef struct zm_leg_request {
    double lat1_deg, lon1_deg; /* start [deg N, deg E] */
    double lat2_deg, lon2_deg; /* end [deg N, deg E] (longitudes may be unrolled) */
    double t_depart_s;         /* departure from the start [s, Unix time, UTC] */
    int setting;               /* engine setting number, 0 .. nsettings-1 (0: the highest) */
    int flags;                 /* 0 or ZM_LEG_MODEL_ONLY */
    /* NULL: none. Else after each piece, if the fuel so far plus lambda
     * times (the time so far plus the rest of the leg at max_sog_mps)
     * reaches max_cost, the leg stops with res->given_up = 1: for a search
     * that only wants legs cheaper than a bound. */
    const zm_leg_bound *bound;
    /* NULL: computed here from the four end coordinates. Else a geometry from
     * zm_leg_geometry_init with the same evaluator, whose end points are the
     * leg's (the four coordinates above are then not read): the same
     * result, bit for bit, without the geodesic and land checks again. */
    const zm_leg_geometry *geometry;
    /* > 0: the leg is sailed at this speed [m/s] instead of a setting
     * (`setting` is not read), on the schedule of a leg whose time is known
     * (the audit's replay of a track that reports its speed): each piece
     * meets the weather at its share of the way from t_depart_s to
     * t_arrive_s and takes that share of the time; the ship's state there
     * is the full solver's at the speed, holding the piece's course. The
     * ship made that speed, so neither headway nor steering limits block
     * the leg; the solver's verdicts do (no balance: ZM_BLOCK_UNSETTLED;
     * beyond the engine: ZM_BLOCK_NO_HEADWAY; outside the ship model:
     * ZM_BLOCK_MODEL). Power, revolutions and fuel are then what the speed
     * needs. */
    double speed_mps;
    int speed_over_ground; /* 1: speed_mps is over the ground (the speed through the
                              water iterated on each piece until it makes it good) */
    double t_arrive_s;     /* the schedule's arrival [s, Unix time] (> t_depart_s) */
} zm_leg_request;

/* Sails the leg q asks for: the geodesic is cut into pieces no longer than
 * substep_m; each piece is sailed with the weather sampled at its midpoint
 * at the time the ship is there, making good the piece's course (heading
 * with crab angle), and its time and fuel are summed. Returns ZM_OK (also
 * when blocked: see res->block, and res->given_up for the bound) or an error
 * of the underlying solver, whose message then names the leg (end points,
 * departure, setting) and the piece (position, time) where it failed.
 * Thread-safe for distinct results. */
int zm_leg_evaluate(const zm_leg_evaluator *ev, const zm_leg_request *q, zm_leg_result *res,
                    zm_error *err);

/* The seakeeping tables the leg evaluator (and so the router and the
 * audit) interpolates: T1 from 1 to 25 s every 0.25 s (97 rows), speeds
 * from 0 to 1.2 x vmax_mps every 0.5 m/s (vmax_mps: the fastest calm-water
 * speed of the settings). Errors of zm_sk_table_build. */
int zm_leg_seakeeping_tables(const zm_seakeeping_config *cfg, double vmax_mps, zm_sk_table **out,
                             zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
