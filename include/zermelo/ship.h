/* A ship: hull and loading conditions, superstructure, rudder, propeller,
 * engine and method choices — the plain description every layer shares
 * (read from a ship file by zermelo/ship_file.h, used by the physics).
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SHIP_H
#define ZERMELO_SHIP_H

#include "zermelo/error.h"
#include "zermelo/hull.h"
#include "zermelo/table.h"
#include "zermelo/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ZM_MAX_CONDITIONS 8
#define ZM_NAME_LEN 64

/* The parts of a ship the physics modules take as input (their functions:
 * resistance.h, propeller.h, manoeuvring.h, engine.h, waves.h, wind.h). */

typedef enum zm_resistance_method {
    ZM_RES_HOLTROP1984 = 0, /* Holtrop, ISP 31 (1984) — default */
    ZM_RES_HOLTROP1982 = 1, /* Holtrop & Mennen, ISP 29 (1982) */
    ZM_RES_TABLE = 2        /* measured R_T(V) curve, Holtrop factors for w, t, eta_R */
} zm_resistance_method;

/* Hull-propeller interaction: effective wake fraction w, thrust deduction t,
 * relative rotative efficiency eta_R. */
typedef struct zm_interaction {
    double wake;
    double thrust_deduction;
    double eta_r;
} zm_interaction;

/* Above-water geometry in one loading condition (ISO 15016 notation). */
typedef struct zm_windage {
    double loa_m;
    double beam_m;
    double frontal_area_m2;                /* A_XV, projected on a transverse plane */
    double lateral_area_m2;                /* A_YV (= A_LV), projected on the centreplane */
    double superstructure_lateral_area_m2; /* A_OD, superstructure above the upper deck */
    double lateral_centroid_x_m;           /* C_MC, midship -> centroid of A_YV, forward + */
    double lateral_centroid_height_m;      /* H_C, centroid of A_YV above the waterline */
    double bridge_height_m;                /* H_BR, top of the superstructure above the WL */
    int blendermann_type;                  /* row of Blendermann's table, 1..17 */
    double wind_height_m;                  /* height the true wind refers to (10 m) */
    const zm_table *coefficients;          /* optional: angle_deg -> CX, CY, CN; NULL = methods */
} zm_windage;

/* Number of ship types in Blendermann's (1994) table (blendermann_type 1..17:
 * 1 car carrier, 2 cargo loaded, 3 cargo with containers on deck, 4 container
 * ship loaded, 5 destroyer, 6 diving support, 7 drilling vessel, 8 ferry,
 * 9 fishing vessel, 10 LNG tanker, 11 offshore supply, 12 passenger liner,
 * 13 research vessel, 14 speed boat, 15 tanker loaded, 16 tanker in ballast,
 * 17 tender). */
#define ZM_BLENDERMANN_TYPES 17

/* The propeller (propeller.h); its position and emergence for the wave loads. */
typedef struct zm_propeller {
    double diameter_m;   /* D */
    double pitch_ratio;  /* P/D at 0.7 R */
    double area_ratio;   /* expanded blade area ratio A_E/A_0 */
    int blades;          /* Z */
    double x_m;          /* longitudinal position from midship (aft negative) */
    double shaft_height_m; /* shaft centre above keel (propeller emergence) */
    const zm_table *kt_kq; /* optional table J -> K_T, K_Q (columns J, KT, KQ); NULL = B-series */
} zm_propeller;

/* Non-dimensional hull derivatives needed on a straight course (r' = 0):
 * X' = X/(1/2 rho L d U^2), N' = N/(1/2 rho L^2 d U^2), v' = -sin(beta). */
typedef struct zm_hull_derivatives {
    double xvv, xvvvv;
    double yv, yvvv;
    double nv, nvvv;
} zm_hull_derivatives;

/* One rudder behind one propeller. A ship with h->screws = 2 is taken to
 * have two such rudders, each in the slipstream of its own propeller (the
 * forces below are summed over them): give the area and span of ONE rudder. */
typedef struct zm_rudder {
    double area_m2;         /* A_R, movable area of one rudder */
    double span_m;          /* H_R, rudder height */
    double x_m;             /* position from midship, aft negative (about -0.5 Lpp);
                               ZM_UNSET = -0.5 Lpp (MMG standard x'_R) */
    double max_angle_rad;   /* mechanical limit (typ. 35 deg) */
    /* MMG interaction coefficients; ZM_UNSET = regression/typical value */
    double t_r;             /* steering resistance deduction */
    double a_h;             /* rudder force increase factor */
    double x_h_ratio;       /* x_H / L */
    double gamma_r;         /* flow-straightening coefficient, both signs of beta_R
                               (ZM_UNSET = KVLCC2's 0.395 / 0.640 pair) */
    double epsilon;         /* wake ratio rudder/propeller (1-w_R)/(1-w_P) */
    double kappa;           /* propeller slipstream coefficient */
    double l_r_ratio;       /* l'_R effective longitudinal position (enters only
                               with r' != 0: unused on a straight course) */
} zm_rudder;

/* The main engine and its load diagram (engine.h). */
typedef struct zm_engine {
    double mcr_power_w;        /* specified MCR power (point A = M) */
    double mcr_rev_s;          /* engine revolutions at SMCR */
    double gear_ratio;         /* engine rev / propeller rev (1 for direct drive) */
    double shaft_efficiency;   /* eta_S, engine to propeller */
    double service_power_frac; /* default setting: continuous service rating / MCR */
    double max_rev_frac;       /* line 3: max. continuous engine speed / SMCR speed (1.05) */
    double overload_rev_frac;  /* line 9 / overload speed limit (1.07) */
    double overload_power_frac;/* line 8: overload power ceiling / MCR (1.10) */
    double sfoc_base_kg_j;     /* SFOC_base of the IMO GHG-3 load curve */
    const zm_table *sfoc;      /* optional table, columns load_frac, sfoc_kg_j (the ship
                                  reader converts % and g/kWh); NULL = curve */
    double co2_per_fuel;       /* C_F, t CO2 per t fuel (3.114 HFO, IMO) */
    /* Load-diagram shape. MAN B&W project guides draw these lines without
     * printing their break points, so the defaults are this project's
     * assumption [VERIFY against the engine's own project guide]. A field
     * left 0 takes the default in brackets (also for the *_frac fields above:
     * max_rev_frac [1.05], overload_rev_frac [1.07], overload_power_frac [1.10]). */
    double torque_corner_rev_frac; /* speed / SMCR speed where line 4 (P ~ n^2) meets
                                      line 5 (P ~ n through A) [0.95] */
    double overload_mep_frac;      /* line 8, constant-mep part: mep / mep at A
                                      [= overload_power_frac] */
    double min_rev_frac;           /* minimum engine speed / SMCR speed [0 = none] */
} zm_engine;

/* The wave model choices of waves.h. */
typedef enum zm_spectrum_kind {
    ZM_SPECTRUM_ITTC = 0,   /* two-parameter ITTC (Bretschneider) in Hs, T1 */
    ZM_SPECTRUM_JONSWAP = 1 /* JONSWAP, gamma = 3.3, ITTC form in T1 */
} zm_spectrum_kind;

typedef enum zm_spreading_kind {
    ZM_SPREADING_COS2 = 0,     /* (2/pi) cos^2, |theta| <= pi/2 */
    ZM_SPREADING_NONE = 1      /* long-crested */
} zm_spreading_kind;

typedef enum zm_raw_method {
    ZM_RAW_SNNM = 0,      /* Liu & Papanikolaou (2020), all headings */
    ZM_RAW_STAWAVE2 = 1   /* ITTC 7.5-04-01-01.1 / ISO 15016:2015, head seas +-45 deg */
} zm_raw_method;

/* Wave model options of a ship (from its ship file). */
typedef struct zm_wave_options {
    zm_spectrum_kind spectrum;
    zm_spreading_kind spreading;
    zm_raw_method method;
} zm_wave_options;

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

/* Frees a ship (from zm_ship_load) and the tables it owns; NULL-safe. */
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
