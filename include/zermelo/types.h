/* Small value types and physical constants shared by the physics modules.
 * Axes (ship-fixed): x forward, y to starboard, z down; yaw moment mz
 * positive when it turns the bow to starboard. Relative angles of wind and
 * waves: 0 = coming from dead ahead, +pi/2 = from starboard beam, pi = from astern.
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TYPES_H
#define ZERMELO_TYPES_H

#ifdef __cplusplus
extern "C" {
#endif

/* Standard gravity used throughout [m/s^2] (Holtrop & Mennen 1982 use 9.81;
 * the difference to 9.80665 is below 0.02 % in every result). */
#define ZM_G 9.81
/* Air density at 15 degC, 1013 hPa [kg/m^3] (ISO 15016:2015). */
#define ZM_RHO_AIR 1.225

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
