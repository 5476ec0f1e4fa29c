/* Small value types and the physical constants and units every layer shares.
 * Axes (ship-fixed): x forward, y to starboard, z down; yaw moment mz
 * positive when it turns the bow to starboard. Relative angles of wind and
 * waves: 0 = coming from dead ahead, +pi/2 = from starboard beam, pi = from astern.
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TYPES_H
#define ZERMELO_TYPES_H

#include <gsl/gsl_const_mksa.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Physical constants and units: the one definition of each (SI). GSL's
 * constants where GSL has them (gsl_const_mksa.h). */
/* Gravity of the physics [m/s^2]: 9.81, the value Holtrop & Mennen (1982)
 * and the wave-load methods' papers compute with (the difference to the
 * standard 9.80665 is below 0.02 % in every result); the accelerations of
 * ship files' seakeeping limits given in g convert with it too. */
#define ZM_G 9.81
/* Standard gravity [m/s^2] (3rd CGPM 1901; GSL_CONST_MKSA_GRAV_ACCEL): the
 * synthetic forecasts' fetch laws and `zermelo speed`'s accelerations in g. */
#define ZM_G_STANDARD GSL_CONST_MKSA_GRAV_ACCEL
/* Air density at 15 degC, 1013 hPa [kg/m^3] (ISO 15016:2015). */
#define ZM_RHO_AIR 1.225
/* Sea water density [kg/m^3] when a ship file gives none: sea water at
 * 15 degC, as in Holtrop & Mennen's (1982) example (zm_water below). */
#define ZM_RHO_SEA_WATER 1025.0
/* The international nautical mile [m] (1852 m exactly). */
#define ZM_NMILE_M GSL_CONST_MKSA_NAUTICAL_MILE
/* One knot [m/s]: a nautical mile per hour (GSL's value, 5.14444444444e-1). */
#define ZM_KNOT_MPS GSL_CONST_MKSA_KNOT
/* Knots per m/s, for figures printed in knots: 1/0.514444444444444, 15
 * digits of 3600/1852 where GSL's knot has 12 (the two differ by 9e-13
 * relative); kept so that printed figures stay bit for bit as before. */
#define ZM_KN_PER_MPS (1.0 / 0.514444444444444)

/* A force and moment in ship axes. */
typedef struct zm_force {
    double x_n;   /* surge force, + forward [N] */
    double y_n;   /* sway force, + to starboard [N] */
    double mz_nm; /* yaw moment, + bow to starboard [N m] */
} zm_force;

/* Multiplies every component of f by k. */
static inline void zm_force_scale(zm_force *f, double k)
{
    f->x_n *= k;
    f->y_n *= k;
    f->mz_nm *= k;
}

/* Water properties. Defaults: sea water at 15 degC (ITTC 7.5-02-01-03):
 * rho 1025 kg/m^3 as in Holtrop & Mennen's example, nu 1.18831e-6 m^2/s. */
typedef struct zm_water {
    double rho_kg_m3;
    double nu_m2_s;
} zm_water;

#ifdef __cplusplus
}
#endif
#endif
