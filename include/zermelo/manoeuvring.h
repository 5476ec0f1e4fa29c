/* Hull forces in steady drift and rudder forces behind the propeller, in the
 * structure of the MMG standard method (Yasukawa & Yoshimura 2015), with
 * hull derivatives from Kijima et al. (1990) and Yoshimura & Masumoto (2012)
 * regressions unless given.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_MANOEUVRING_H
#define ZERMELO_MANOEUVRING_H

#include "zermelo/error.h"
#include "zermelo/ship.h"
#include "zermelo/hull.h"
#include "zermelo/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Hull derivatives from Kijima et al. (1990) / Yoshimura & Masumoto (2012)
 * regressions of main dimensions (L = Lpp, d = mean draught, C_B on Lpp);
 * fields of `given` that are set (not ZM_UNSET) are kept as given. given
 * may be NULL (all estimated) and may alias out. h should pass
 * zm_manoeuvring_check(); a hull without positive dimensions gives NaN
 * estimates. */
void zm_hull_derivatives_estimate(const zm_hull *h, const zm_hull_derivatives *given,
                                  zm_hull_derivatives *out);

/* Hull forces in steady straight drift (r = 0) at surge u_mps and sway
 * v_mps through the water (v > 0: moving to starboard), beyond calm-water
 * resistance: x_n the drift-induced resistance change
 * (1/2 rho L d U^2 (X'vv v'^2 + X'vvvv v'^4)), y_n, mz_nm (MMG, Yasukawa &
 * Yoshimura 2015 eqs. for X_H, Y_H, N_H with r' = 0), U^2 = u^2 + v^2,
 * v' = v/U. The moment is about midship (Lpp/2), as in the MMG method.
 * Zero at U = 0. */
void zm_hull_drift_forces(const zm_hull *h, const zm_hull_derivatives *d, double rho_kg_m3,
                          double u_mps, double v_mps, zm_force *out);

/* Effective propeller wake fraction in drift, MMG: (1-w_P)/(1-w_P0) =
 * 1 + [1 - exp(-C1 |beta_P|)](C2 - 1), beta_P = drift angle at the propeller
 * (= beta = atan(-v/u) on a straight course). C1 = 2.0, C2 = 1.6 for
 * beta_P > 0 (v < 0) and 1.1 for beta_P < 0 (v > 0): KVLCC2 values of
 * Yasukawa & Yoshimura (2015), taken as typical. Returns wake0 at v = 0 and
 * for u_mps <= 0 (no forward motion: the model does not apply). */
double zm_wake_in_drift(double wake0, double u_mps, double v_mps);

/* Rudder forces (Fujii normal-force coefficient; MMG inflow model with the
 * propeller slipstream) at rudder angle rudder_rad (+ = helm to starboard,
 * turning the bow to starboard), for a propeller of diameter prop_d_m
 * working at advance ratio J with thrust coefficient kt and wake wake_p,
 * ship surge u_mps and sway v_mps. Includes X_R = -(1 - t_R) F_N sin(delta).
 * Moment about midship. Meant for u_mps > 0; with J <= 0 (propeller not
 * turning) the slipstream term is left out. The angle is not limited to
 * r->max_angle_rad: the caller keeps it within. r should pass
 * zm_rudder_check(). */
void zm_rudder_forces(const zm_rudder *r, const zm_hull *h, double rho_kg_m3, double u_mps,
                      double v_mps, double prop_d_m, double wake_p, double kt, double J,
                      double rudder_rad, zm_force *out);

/* Interaction coefficients as used: the zm_rudder fields where set, else
 * the defaults documented in manoeuvring.c (Kijima et al. 1990, Quadvlieg
 * 2013, Aoki et al. 2006, and the KVLCC2 values of Yasukawa & Yoshimura 2015
 * as typical). gamma_r_minus applies for beta_R < 0 (v > 0, drifting to
 * starboard), gamma_r_plus for beta_R > 0; a set gamma_r serves both. */
typedef struct zm_rudder_coeffs {
    double t_r, a_h, x_h_ratio;
    double gamma_r_minus, gamma_r_plus;
    double epsilon, kappa, l_r_ratio;
    double x_r_m;       /* rudder position used [m] */
    double aspect;      /* Lambda = span^2 / area */
    double f_alpha;     /* Fujii normal-force gradient at aspect */
    int count;          /* rudders (1, or h->screws when that is 2 or more) */
} zm_rudder_coeffs;

void zm_rudder_coeffs_resolve(const zm_rudder *r, const zm_hull *h, zm_rudder_coeffs *out);

/* Fujii's rudder normal-force gradient f_alpha = 6.13 L/(L + 2.25) for
 * aspect ratio L (Fujii & Tsuda 1961, as used by Yasukawa & Yoshimura 2015). */
double zm_rudder_fujii_falpha(double aspect_ratio);

/* Checks that h has the positive, finite main dimensions the hull-force
 * regressions need (ZM_EINVAL otherwise, with a warning naming the
 * quantity) and warns when L/B, B/d, C_B or C_B B/L lie outside the range of
 * the regression data, when the trim is large, or when the hull has more
 * than two screws. Returns ZM_OK or ZM_EINVAL; w may be NULL. */
int zm_manoeuvring_check(const zm_hull *h, zm_warnings *w);

/* Checks a rudder for zm_rudder_forces: positive finite area and span, a
 * position abaft midship within the hull, a mechanical limit in (0, pi/2)
 * and set coefficients within physical bounds. ZM_OK or ZM_EINVAL with a
 * message naming the field. */
int zm_rudder_check(const zm_rudder *r, const zm_hull *h, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
