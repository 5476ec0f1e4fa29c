/* Seakeeping: wave-induced heave, pitch and roll from main dimensions
 * (Jensen, Mansour & Olsen 2004 closed forms, with the phases relative motion
 * needs), their statistics in a short-crested sea, the NORDFORSK (1987)
 * operability criteria, voluntary speed reduction and a fast response table.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SEAKEEPING_H
#define ZERMELO_SEAKEEPING_H

#include <complex.h>

#include "zermelo/engine.h"
#include "zermelo/error.h"
#include "zermelo/seastate.h"
#include "zermelo/ship.h"
#include "zermelo/waves.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Transfer functions (rao.c) -----------------------------------------
 * Motion conventions of this module: heave eta3 positive UP, pitch eta5
 * positive BOW UP, both about midship (Lpp/2), so the vertical motion at x
 * (forward of midship positive) is z(x) = eta3 + x eta5. Complex amplitudes
 * per unit wave amplitude, in the time convention exp(i omega_e t) with the
 * signed encounter frequency, relative to the wave elevation at midship;
 * the wave elevation at x is exp(i k x cos(rel)). Roll is an amplitude only
 * (no criterion here needs its phase). */
typedef struct zm_rao_model {
    double L, B, T, cb;      /* Lpp, beam, mean draught, C_B (on Lpp) */
    double cwp;              /* waterplane coefficient */
    double gm_m;             /* GM_T */
    double roll_period_s;    /* T_N (from GM by the IMO formula unless given) */
    double kappa_r;          /* JMO roll-model aft-beam length ratio, 0 < kappa_r <= C_WP */
    double mu_visc;          /* viscous roll damping as a fraction of critical */
    double rho_kg_m3;
    /* derived once by zm_rao_model_init */
    double delta, gamma, B1, Troll, c44, b44_crit, a0, a1;
    double aBT0, bBT0, dBT0, aBT1, bBT1, dBT1;
} zm_rao_model;

typedef struct zm_rao_value {
    double complex heave;   /* m/m */
    double complex pitch;   /* rad/m */
    double roll;            /* rad/m, amplitude */
    double omega_e;         /* signed encounter frequency [rad/s] */
} zm_rao_value;

/* Fills m from the hull of a condition. roll_period_s <= 0 or NaN: IMO
 * formula T_N = 2 f B / sqrt(GM), f = 0.373 + 0.023 B/T - 0.043 L_wl/100
 * (2008 IS Code Part A 2.3.4, Res. A.749(18) 3.2.2.3; as NetSSE rollCF);
 * mu_visc NaN: 0.05; kappa_r NaN: C_WP/2. ZM_EINVAL naming
 * the quantity for Lpp, B, T, displacement <= 0, GM <= 0, C_WP outside (0,1]. */
int zm_rao_model_init(zm_rao_model *m, const zm_hull *h, const zm_water *water,
                      double roll_period_s, double mu_visc, double kappa_r, zm_error *err);

/* Transfer functions at wave frequency omega [rad/s] > 0, speed through the
 * water speed_mps >= 0 and relative wave direction rel_rad (0 = head seas,
 * pi = following). No allocation; never fails for a valid model. */
void zm_rao_eval(const zm_rao_model *m, double speed_mps, double omega, double rel_rad,
                 zm_rao_value *out);

/* Signed encounter frequency omega - k U cos(beta) with beta = pi - rel. */
double zm_encounter_frequency(double omega, double speed_mps, double rel_rad);

/* Wave frequencies omega_j that meet at encounter frequency |omega_e| =
 * omega_e_abs (up to three in following seas), with the Jacobian
 * |d omega_e / d omega| at each; returns their number. The encounter spectrum
 * is S_e(omega_e) = sum_j S(omega_j) / jac_j (frequency folding). */
int zm_encounter_branches(double omega_e_abs, double speed_mps, double rel_rad, double omega[3],
                          double jac[3]);

/* Transfer functions from a table (strip theory, panel codes), in the
 * conventions above (phases relative to the wave at midship, exp(i omega_e
 * t), heave up, pitch bow up); the file is read by zermelo/rao_file.h, and
 * zm_rao_table_load (zermelo/rao_load.h) does both. */
typedef struct zm_rao_table zm_rao_table;
/* The table from plain arrays in SI (what zm_rao_file_read, in
 * src/formats/rao_table.c, reads from its file): nfreq >= 2 increasing
 * positive frequencies omega [rad/s], nhead >= 2 increasing headings [rad]
 * from 0 (head) to pi (following), and per point r = ih nfreq + i the heave
 * amplitude [m/m] and phase [rad], pitch amplitude [rad/m] and phase [rad],
 * roll amplitude [rad/m]. ZM_EINVAL naming the point or axis that breaks
 * these, ZM_ENOMEM. */
int zm_rao_table_create(int nfreq, int nhead, const double *omega, const double *heading_rad,
                        const double *heave_m_m, const double *heave_phase_rad,
                        const double *pitch_rad_m, const double *pitch_phase_rad,
                        const double *roll_rad_m, zm_rao_table **out, zm_error *err);
void zm_rao_table_destroy(zm_rao_table *t);
void zm_rao_table_range(const zm_rao_table *t, double *omega_min, double *omega_max);
/* Bilinear in frequency and |heading| (complex parts interpolated); outside
 * the frequency range the end values are used (callers warn, see
 * zm_seakeeping_result.extrapolated). The table is used at every speed; the
 * speed only maps omega to omega_e. */
void zm_rao_table_eval(const zm_rao_table *t, double speed_mps, double omega, double rel_rad,
                       zm_rao_value *out);

/* ---- Spectral analysis (seakeeping.c) ---------------------------------- */
typedef struct zm_seakeeping_config {
    zm_rao_model rao;
    zm_spectrum_kind spectrum;
    zm_spreading_kind spreading;
    double x_fp_m;           /* FP from midship (+Lpp/2) */
    double freeboard_fp_m;   /* freeboard at the FP (deck wetness) */
    double x_slam_m;         /* slamming station from midship (FP - 0.1 Lpp, Ochi 1964) */
    double draught_slam_m;   /* draught there */
    double x_bridge_m;       /* bridge from midship */
    double h_bridge_m;       /* bridge above the roll axis (taken at the waterline) */
    double x_prop_m;         /* propeller from midship */
    double prop_immersion_m; /* propeller tip immersion at rest */
    const zm_rao_table *table; /* NULL: closed form; else used instead (caller owns it) */
} zm_seakeeping_config;

/* cfg->table is NULL: a caller that wants the ship's RAO table loads
 * ship->seakeeping.rao_table_path with zm_rao_table_load (rao_load.h) and sets it.
 * From the ship file, [seakeeping] values where given, else: FP and
 * freeboard of the condition; slamming station 0.1 Lpp aft of the FP; bridge
 * at 0.4 Lpp aft of midship (assumed, aft-bridge ship) and the windage
 * bridge_height_m above the waterline (else 15 m); propeller at its x_m (else 0.48 Lpp aft of midship) with tip
 * immersion T_aft - shaft_height - D/2 (shaft height unset: D/2 + 0.1 T_aft
 * above keel, assumed). ZM_EINVAL as zm_rao_model_init, or for a
 * non-positive freeboard or propeller immersion. */
int zm_seakeeping_config_default(const zm_ship *ship, int condition, zm_seakeeping_config *cfg,
                                 zm_error *err);

/* Spectral moments per unit significant wave height (Hs = 1 m): the
 * variances scale with Hs^2 exactly (linear theory). */
enum {
    ZM_SKM_ROLL0 = 0,   /* m0 of roll [rad^2] */
    ZM_SKM_PITCH0,      /* m0 of pitch [rad^2] */
    ZM_SKM_HEAVE0,      /* m0 of heave [m^2] */
    ZM_SKM_AFP4,        /* m4 of vertical motion at FP = variance of acceleration */
    ZM_SKM_ABR4,        /* the same at the bridge */
    ZM_SKM_ALAT0,       /* variance of lateral specific force at the bridge */
    ZM_SKM_RFP0, ZM_SKM_RFP2,     /* relative motion at FP: m0, m2 */
    ZM_SKM_RSL0, ZM_SKM_RSL2,     /* at the slamming station */
    ZM_SKM_RPR0, ZM_SKM_RPR2,     /* at the propeller */
    ZM_SKM_COUNT
};

/* Fixed integration grids (shared by the full computation and the table,
 * so that the table reproduces it at its nodes): wave frequencies
 * log-spaced over [0.1, 4] rad/s (trapezoid), component directions fixed in
 * ship axes every 5 deg, weighted by the cos^2 spreading about the mean
 * direction and normalised. The frequency cut-off at 4 rad/s also bounds m2
 * of relative motion, which grows logarithmically with it for an ITTC tail. */
#define ZM_SK_NOMEGA 160
#define ZM_SK_DDIR_DEG 5.0

/* Unit-Hs moments for mean relative wave direction rel_rad (0 = head) at
 * speed speed_mps and mean period t1_s. */
int zm_seakeeping_moments(const zm_seakeeping_config *cfg, double speed_mps, double t1_s,
                          double rel_rad, double m[ZM_SKM_COUNT], zm_error *err);

typedef struct zm_seakeeping_values {
    double roll_sig_rad, pitch_sig_rad, heave_sig_m;        /* 2 sqrt(m0) */
    double acc_vert_fp_rms_mps2, acc_vert_bridge_rms_mps2, acc_lat_bridge_rms_mps2;
    double deck_wetness_prob, deck_wetness_per_h;
    double slamming_prob, slamming_per_h;
    double propeller_emergence_prob, propeller_emergence_per_h;
} zm_seakeeping_values;

/* Statistics for significant height hs_m from unit-Hs moments (closed form:
 * Rayleigh exceedance, Ochi 1964 slamming, zero-crossing rates). */
void zm_seakeeping_from_moments(const zm_seakeeping_config *cfg, double L, double hs_m,
                                const double m[ZM_SKM_COUNT], zm_seakeeping_values *out);

/* Internal, for seakeeping_response.c: the long-crested densities at one
 * direction on the omega grid (dens[i * ZM_SKM_COUNT + q]), and the grid
 * node i with its quadrature weight. */
void zm_sk_internal_densities(const zm_seakeeping_config *cfg, double speed_mps, double dir_rad,
                              double *dens);
void zm_sk_internal_omega(int i, double *omega, double *w);

/* ---- Criteria (criteria.c) ---------------------------------------------- */
typedef enum zm_criteria_set {
    ZM_CRITERIA_MERCHANT = 0,
    ZM_CRITERIA_NAVAL,
    ZM_CRITERIA_FAST
} zm_criteria_set;

enum {
    ZM_CRIT_ACC_FP = 0,     /* RMS vertical acceleration at FP [m/s^2] */
    ZM_CRIT_ACC_BRIDGE,     /* RMS vertical acceleration at bridge */
    ZM_CRIT_ACC_LAT,        /* RMS lateral acceleration at bridge */
    ZM_CRIT_ROLL,           /* RMS roll [rad] */
    ZM_CRIT_SLAMMING,       /* probability per wave */
    ZM_CRIT_WETNESS,        /* probability per wave */
    ZM_CRIT_PROPELLER,      /* probability per wave (not in NORDFORSK; off by default) */
    ZM_CRIT_COUNT
};

typedef enum zm_sk_status { ZM_SK_SAFE = 0, ZM_SK_WARNING = 1, ZM_SK_DANGER = 2 } zm_sk_status;

typedef struct zm_criteria {
    int enabled[ZM_CRIT_COUNT];
    double warning[ZM_CRIT_COUNT]; /* SI (m/s^2, rad, probability) */
    double limit[ZM_CRIT_COUNT];
} zm_criteria;

/* Fraction of the significant wave height at which the warning line lies
 * (the warning level of each criterion is its value at 0.8 Hs_limit). */
#define ZM_SK_WARNING_HS_FRACTION 0.8

/* NORDFORSK (1987) set for a ship of length lpp_m (merchant limits depend on
 * it). ZM_EINVAL for an unknown set or a non-positive length. */
int zm_criteria_init(zm_criteria *c, zm_criteria_set set, double lpp_m, zm_error *err);
/* The ship's criteria: the set of its [seakeeping] section (set_override >= 0:
 * that set instead) for its Lpp, with the file's levels applied. */
int zm_criteria_for_ship(const zm_ship *ship, int condition, int set_override, zm_criteria *c,
                         zm_error *err);
const char *zm_criteria_name(int criterion);      /* "acc_vert_fp", ... */
const char *zm_criteria_set_name(zm_criteria_set s);
int zm_criteria_set_parse(const char *name, zm_criteria_set *out, zm_error *err);
const char *zm_sk_status_name(zm_sk_status s);   /* "safe" | "warning" | "danger" */
_Static_assert(ZM_CRIT_COUNT == ZM_SK_NCRIT, "ship.h zm_seakeeping_data follows ZM_CRIT_*");

/* Sets a criterion's levels (enables it); warning NaN = the derived level of
 * that limit (ZM_SK_WARNING_HS_FRACTION). ZM_EINVAL unless 0 < warning <= limit. */
int zm_criteria_override(zm_criteria *c, int criterion, double warning, double limit,
                         zm_error *err);
/* Status of value against warning and limit: < warning safe, < limit warning, else danger. */
zm_sk_status zm_criteria_status(double value, double warning, double limit);

typedef struct zm_seakeeping_result {
    zm_seakeeping_values v;
    double value[ZM_CRIT_COUNT];   /* the criterion quantities (SI) */
    zm_sk_status status[ZM_CRIT_COUNT];
    zm_sk_status worst;
    int worst_criterion;           /* -1 when every criterion is safe */
    int extrapolated;              /* 1: the sea reaches beyond the RAO table's frequencies */
} zm_seakeeping_result;

/* Applies c to v. */
void zm_criteria_apply(const zm_criteria *c, const zm_seakeeping_values *v,
                       zm_seakeeping_result *out);

/* Full evaluation for the lead's `zermelo speed`: the ship at speed_mps,
 * true heading heading_rad in sea (only hs_m, t1_s, wave_from_rad are read),
 * against criteria c. ZM_EINVAL/ZM_ERANGE naming the quantity for T1 <= 0,
 * Hs < 0, Hs > 20 m, speeds outside [0, 40] m/s, non-finite headings. */
int zm_seakeeping_evaluate(const zm_seakeeping_config *cfg, double speed_mps, double heading_rad,
                           const zm_sea_state *sea, const zm_criteria *c,
                           zm_seakeeping_result *out, zm_error *err);

/* Voluntary speed reduction: engine settings from max_setting down to 0 in
 * nsteps equal steps of its value (ZM_MODE_SPEED: speeds), the attainable
 * speed at each from zm_speed_solve, the first whose every criterion is
 * below its limit. found = 0: no safe speed on this heading. */
typedef struct zm_speed_reduction {
    int found;
    zm_engine_setting setting;
    double stw_mps;
    zm_seakeeping_result result;  /* at the setting found, or at the lowest tried */
} zm_speed_reduction;

int zm_seakeeping_speed_reduction(const zm_ship *ship, int condition,
                                  const zm_seakeeping_config *cfg, const zm_sea_state *sea,
                                  double heading_rad, const zm_engine_setting *max_setting,
                                  int nsteps, const zm_criteria *c, zm_speed_reduction *out,
                                  zm_error *err);

/* ---- Fast path (seakeeping_response.c) ----------------------------------
 * Unit-Hs moments tabulated over T1, |relative heading| in [0, pi] and speed;
 * evaluation interpolates them linearly and applies the closed forms. */
typedef struct zm_sk_table zm_sk_table;

/* Grid: t1 from t1_min_s to t1_max_s in n_t1 points, |relative heading| at
 * 2 deg over [0, 180], speeds 0..speed_max_mps in n_speed points; moments
 * stored as logarithms and interpolated trilinearly in them. Memory
 * n_t1 x 91 x n_speed x 96 bytes (T1 2-20 s at 0.2 s and 0-13 m/s at
 * 0.5 m/s: 21.5 MB, built in 0.2 s). Uses cfg->table if set (not copied: it
 * must outlive the build only). ZM_EINVAL naming the bad argument; ZM_ENOMEM. */
int zm_sk_table_build(const zm_seakeeping_config *cfg, double t1_min_s, double t1_max_s,
                      int n_t1, double speed_max_mps, int n_speed, zm_sk_table **out,
                      zm_error *err);
void zm_sk_table_destroy(zm_sk_table *t);

/* Interpolated unit-Hs moments and statistics; speed and T1 are clamped to
 * the grid (the caller checks ranges). No allocation, no error path. */
void zm_sk_table_moments(const zm_sk_table *t, double speed_mps, double t1_s, double rel_rad,
                         double m[ZM_SKM_COUNT]);
void zm_sk_table_eval(const zm_sk_table *t, double speed_mps, double hs_m, double t1_s,
                      double rel_rad, zm_seakeeping_values *out);

#ifdef __cplusplus
}
#endif
#endif
