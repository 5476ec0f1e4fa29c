/* Wind loads on the ship above water: relative wind, Fujiwara et al. (2005)
 * longitudinal coefficient as adopted by ISO 15016:2015, Blendermann (1994)
 * side force and yaw moment, or tabulated coefficients.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_WIND_H
#define ZERMELO_WIND_H

#include "zermelo/error.h"
#include "zermelo/ship.h"
#include "zermelo/table.h"
#include "zermelo/types.h"
#include "zermelo/wind_profile.h" /* zm_wind_height_factor */

#ifdef __cplusplus
extern "C" {
#endif

/* The coefficient table (w->coefficients), when set, has at least 4 columns
 * in this order (as loaded with want = {"angle_deg","cx","cy","cn"}):
 * relative angle in degrees covering 0..180 (0 = from ahead, + = from
 * starboard), cx (+ forward, on A_XV), cy (+ to starboard, on A_YV) and cn
 * (+ bow to starboard, on A_YV L_OA). Negative angles are mirrored: cx is
 * even, cy and cn change sign. */
enum { ZM_WIND_COL_ANGLE = 0, ZM_WIND_COL_CX = 1, ZM_WIND_COL_CY = 2, ZM_WIND_COL_CN = 3 };

/* Checks a windage: every length and area finite and positive (A_OD, H_C
 * >= 0; |C_MC| < L_OA/2), wind_height_m > 0, and either a coefficient table
 * of the shape above or blendermann_type in 1..17. ZM_OK or ZM_EINVAL with
 * a message naming the field. zm_wind_loads runs the same checks (except
 * wind_height_m, which it does not use) on every call. */
int zm_windage_check(const zm_windage *w, zm_error *err);

/* Warns (one line each, prefixed by label, e.g. the condition's name) where
 * the geometry lies outside what Fujiwara's regression was fitted to: B/L_OA
 * outside 0.10-0.25 (L_OA/B 4-10), or inconsistent as a projection (A_OD >
 * A_LV, H_C >= H_BR). Nothing for a ship with
 * a coefficient table (w->coefficients), which replaces the regression. w
 * must pass zm_windage_check. */
void zm_windage_range_warnings(const zm_windage *w, const char *label, zm_warnings *warn);

/* Longitudinal wind resistance coefficient C_AA (positive = resistance) of
 * Fujiwara et al. (2005) as in ISO 15016:2015 Annex C, at relative wind
 * angle rel_angle_rad (0 = from ahead; symmetric: only |angle| matters; any
 * angle is wrapped to [-pi, pi]). Linear between 80 and 100 deg (mu = 10).
 * w must pass zm_windage_check's geometry checks; NaN for a NULL w or a
 * non-finite angle. */
double zm_fujiwara_caa(const zm_windage *w, double rel_angle_rad);

/* Blendermann (1994) coefficients in this project's axes for ship type
 * w->blendermann_type at relative angle (0 = from ahead, + = from
 * starboard): cx (+ forward), cy (+ to starboard), cn (+ bow to starboard,
 * about the midship section), normalised with A_F (cx), A_L (cy) and
 * A_L L_OA (cn). Uses loa_m, frontal/lateral areas, lateral_centroid_x_m.
 * ZM_OK, or ZM_EINVAL (bad type, geometry or angle; outputs untouched). */
int zm_blendermann(const zm_windage *w, double rel_angle_rad, double *cx, double *cy, double *cn,
                   zm_error *err);

/* Wind loads in ship axes for a relative wind of rel_speed_mps from
 * rel_angle_rad, the ship moving at ship_speed_mps through still air:
 * x_n = -(R_AA) with only the difference to still-air drag
 *   (1/2 rho_a A_XV [C_AA(psi) V_WR^2 - C_AA(0) V^2]; ISO 15016 eq. for R_AA,
 *   because Holtrop's correlation allowance contains still-air drag),
 * y_n and mz_nm from Blendermann (or the ship's coefficient table).
 * With a table, x_n = 1/2 rho_a A_XV [cx(psi) V_WR^2 - cx(0) V^2].
 * No true wind (V_WR = V from ahead) gives exactly zero; V_WR = 0 gives the
 * forward still-air term alone. Speeds must be finite and >= 0 and the angle
 * finite: else ZM_EINVAL naming the quantity (*out untouched). rho_a =
 * ZM_RHO_AIR. No allocation. */
int zm_wind_loads(const zm_windage *w, double rel_speed_mps, double rel_angle_rad,
                  double ship_speed_mps, zm_force *out, zm_error *err);

/* Relative (apparent) wind from a true, ground-referenced wind of
 * true_speed_mps coming from true_from_rel_rad relative to the bow (0 = from
 * ahead, + = from starboard) on a ship whose ground velocity has components
 * ship_u_mps (forward) and ship_v_mps (to starboard): speed and the angle it
 * comes from, in (-pi, pi] (ISO 15016:2015 / ITTC 7.5-04-01-01.1 relative
 * wind, extended by the sway component). The angle is 0 when the relative
 * speed is 0. Inputs are expected finite. */
void zm_wind_relative(double true_speed_mps, double true_from_rel_rad, double ship_u_mps,
                      double ship_v_mps, double *rel_speed_mps, double *rel_from_rel_rad);

#ifdef __cplusplus
}
#endif
#endif
