/* A ship: hull and loading conditions, superstructure, rudder, propeller,
 * engine and method choices, as read from a ship description file (INI).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SHIP_H
#define ZERMELO_SHIP_H

#include "zermelo/engine.h"
#include "zermelo/error.h"
#include "zermelo/hull.h"
#include "zermelo/manoeuvring.h"
#include "zermelo/propeller.h"
#include "zermelo/resistance.h"
#include "zermelo/table.h"
#include "zermelo/waves.h"
#include "zermelo/wind.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ZM_MAX_CONDITIONS 8
#define ZM_NAME_LEN 64

/* One loading condition: what changes with draught. */
typedef struct zm_condition {
    char name[ZM_NAME_LEN];
    zm_hull hull;
    zm_windage windage;
    double freeboard_fp_m;  /* freeboard at the FP (deck wetness) */
} zm_condition;

/* Inputs of the [seakeeping] section (seakeeping.h); ZM_UNSET = the
 * module's default. Criterion levels are indexed by ZM_CRIT_* of
 * seakeeping.h, in SI (m/s^2, rad RMS, probability per wave); a limit without
 * its warning gets the module's derived warning level. */
#define ZM_SK_NCRIT 7
typedef struct zm_seakeeping_data {
    double wheelhouse_x_m;       /* bridge (wheelhouse) from midship, + forward */
    double wheelhouse_height_m;  /* bridge above the waterline */
    double slamming_x_m;         /* slamming station from midship */
    double roll_period_s;        /* natural roll period */
    double roll_damping_viscous; /* viscous roll damping as a fraction of critical */
    int criteria_set;            /* zm_criteria_set: 0 merchant, 1 naval, 2 fast */
    double warning[ZM_SK_NCRIT];
    double limit[ZM_SK_NCRIT];
    char rao_table_path[512];    /* RAO table (resolved path, checked on reading); "" = none */
} zm_seakeeping_data;

/* Ship-specific correction factors on the model's loads, fitted to reported
 * data by `zermelo audit --calibrate` (1 = the methods as published):
 * calm_resistance multiplies the calm-water resistance (hull fouling, a
 * resistance method's bias), wind the wind loads, waves the wave loads
 * (added resistance and drift forces). Applied by the speed solver and the
 * response model alike. */
typedef struct zm_corrections {
    double calm_resistance;
    double wind;
    double waves;
} zm_corrections;

/* Sections a ship file may leave out when it is used only for calm-water
 * resistance (zm_ship.missing; 0 = the ship is complete, as a ship built in
 * memory is). */
enum {
    ZM_SHIP_NO_PROPELLER = 1,
    ZM_SHIP_NO_RUDDER = 2,
    ZM_SHIP_NO_ENGINE = 4,
    ZM_SHIP_PROPULSION = ZM_SHIP_NO_PROPELLER | ZM_SHIP_NO_RUDDER | ZM_SHIP_NO_ENGINE
};

typedef struct zm_ship {
    char name[ZM_NAME_LEN];
    char type[ZM_NAME_LEN];       /* "bulk carrier", "container ship", "tanker", ... */
    char path[256];               /* file it was read from */
    double deadweight_t;          /* design deadweight [t] (IMO f_w) */
    double service_speed_mps;     /* contract service speed (documentation) */
    int ncond;
    zm_condition cond[ZM_MAX_CONDITIONS];
    int default_condition;        /* index into cond */
    zm_resistance_method resistance_method;
    zm_table *resistance_curve;   /* speed_mps -> total_n (if resistance_method == TABLE) */
    zm_interaction interaction;   /* given w, t, eta_R; fields ZM_UNSET = Holtrop */
    zm_water water;
    zm_propeller propeller;
    zm_rudder rudder;
    zm_hull_derivatives derivatives; /* fields ZM_UNSET = Kijima regression */
    zm_engine engine;
    zm_wave_options waves;
    zm_seakeeping_data seakeeping;
    zm_corrections corrections;
    unsigned missing;             /* ZM_SHIP_NO_* of the sections the file did not have */
    zm_table *owned_tables[ZM_MAX_CONDITIONS + 4]; /* tables this ship owns (freed by destroy) */
} zm_ship;

/* Reads a ship file. On error returns ZM_EIO/ZM_EPARSE/ZM_ERANGE with a
 * message naming the file, line and key; implausible but possible values
 * produce warnings. *out is owned by the caller (zm_ship_destroy). */
int zm_ship_load(const char *path, zm_ship **out, zm_warnings *warn, zm_error *err);

void zm_ship_destroy(zm_ship *ship);

/* ZM_OK if the ship has every section of parts (ZM_SHIP_NO_* bits, e.g.
 * ZM_SHIP_PROPULSION), else ZM_EINVAL with a message naming the file, the
 * missing sections and, if given, what needs them ("speed", ...). */
int zm_ship_require(const zm_ship *ship, unsigned parts, const char *what, zm_error *err);

/* Index of the condition called name (NULL = default), or ZM_EINVAL with a
 * message listing the conditions that exist. */
int zm_ship_find_condition(const zm_ship *ship, const char *name, int *index, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
