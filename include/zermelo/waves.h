/* Waves: sea spectra in Hs and the mean period T1, directional spreading,
 * mean added resistance in regular waves (Liu & Papanikolaou 2020 "SNNM",
 * any heading; STAWAVE-2, head seas) and in irregular short-crested seas,
 * with the mean wave drift side force and yaw moment.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_WAVES_H
#define ZERMELO_WAVES_H

#include "zermelo/error.h"
#include "zermelo/ship.h"
#include "zermelo/hull.h"
#include "zermelo/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Wave spectrum S(omega) [m^2 s] for significant height hs_m and mean
 * period t1_s = 2 pi m0/m1 at angular frequency omega [rad/s]. */
double zm_spectrum(zm_spectrum_kind kind, double hs_m, double t1_s, double omega);

/* Directional spreading D(dtheta) [1/rad], integrating to 1 over dtheta
 * (dtheta = component direction - mean direction, any real, wrapped).
 * ZM_SPREADING_NONE is a Dirac delta, which no function value can carry:
 * it returns the weight of the single direction of a discrete sum, 1 at
 * dtheta = 0 (mod 2 pi) and 0 elsewhere. */
double zm_spreading(zm_spreading_kind kind, double dtheta_rad);

/* Mean added resistance in regular waves per squared amplitude,
 * R_AW/zeta_a^2 [N/m^2], at wave frequency omega, ship speed through water
 * speed_mps and wave direction rel_angle_rad relative to the bow
 * (0 = head seas, pi = following: this project's convention, converted to
 * Liu & Papanikolaou's alpha = pi - angle inside). rho from water. */
double zm_raw_snnm(const zm_hull *h, const zm_water *water, double speed_mps, double omega,
                   double rel_angle_rad);
double zm_raw_stawave2(const zm_hull *h, const zm_water *water, double speed_mps, double omega);

/* Mean wave drift force and yaw moment in regular waves per squared
 * amplitude [N/m^2, N m/m^2] in ship axes (x: -added resistance is NOT
 * included here; y and mz only; x_n is set to 0). Moment about midship
 * (Lpp/2). Waves from starboard push the ship to port (y_n < 0). */
void zm_drift_regular(const zm_hull *h, const zm_water *water, double speed_mps, double omega,
                      double rel_angle_rad, zm_force *per_amp2);

/* Mean wave loads in an irregular short-crested sea (Hs, T1, mean direction
 * rel_from_rad relative to the bow, 0 = head): x_n = -mean added resistance
 * (2 int int R_AW/zeta^2 S D domega dtheta), y_n, mz_nm the mean drift side
 * force and yaw moment. hs_m = 0 gives exactly zero. Ranges: Hs 0-20 m,
 * T1 0-30 s (ZM_ERANGE outside). */
int zm_wave_loads(const zm_hull *h, const zm_water *water, const zm_wave_options *opt,
                  double speed_mps, double hs_m, double t1_s, double rel_from_rad, zm_force *out,
                  zm_warnings *warn, zm_error *err);

/* --- Helpers shared by the wave methods ----------------------------------
 * Entrance and run lengths L_E, L_R [m] of the waterline (bow to the start
 * of the parallel middle body, its end to the stern): the hull's values when
 * set, else estimated from C_P and lcb (Holtrop & Mennen 1982 run length,
 * mirrored for the entrance), and scaled down together if they exceed Lpp.
 * ZM_EINVAL (naming the field) when they can be neither read nor estimated. */
int zm_wave_entrance_run(const zm_hull *h, double *le_m, double *lr_m, zm_error *err);

/* Checks the hull fields the wave methods read (Lpp, B, draughts,
 * displacement, k_yy, and L_E/L_R or C_M for their estimate): ZM_OK or
 * ZM_EINVAL naming the field. With an invalid hull the regular-wave
 * functions above return NaN; zm_wave_loads checks first. */
int zm_wave_hull_check(const zm_hull *h, zm_error *err);

/* The same values as zm_raw_snnm / zm_drift_regular on the tensor grid
 * omega[i] x rel_angle_rad[j], stored at out[j * n_omega + i] (and
 * zm_raw_stawave2 at out[i]); the per-ship, per-frequency and per-direction
 * factors are computed once, which makes a grid several times cheaper than
 * pointwise calls. NaN entries for an invalid hull, speed or NaN inputs. */
void zm_raw_snnm_grid(const zm_hull *h, const zm_water *water, double speed_mps,
                      const double *omega, int n_omega, const double *rel_angle_rad, int n_angle,
                      double *out);
void zm_raw_stawave2_grid(const zm_hull *h, const zm_water *water, double speed_mps,
                          const double *omega, int n_omega, double *out);
void zm_drift_regular_grid(const zm_hull *h, const zm_water *water, double speed_mps,
                           const double *omega, int n_omega, const double *rel_angle_rad,
                           int n_angle, double *y_out, double *mz_out);

#ifdef __cplusplus
}
#endif
#endif
