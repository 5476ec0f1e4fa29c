/* Calm-water resistance and hull-propeller interaction factors:
 * Holtrop (1984), Holtrop & Mennen (1982), or a measured curve.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_RESISTANCE_H
#define ZERMELO_RESISTANCE_H

#include "zermelo/error.h"
#include "zermelo/ship.h"
#include "zermelo/hull.h"
#include "zermelo/table.h"
#include "zermelo/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Propeller geometry the interaction formulas need. */
typedef struct zm_resistance_prop {
    double diameter_m;
    double area_ratio; /* A_E/A_0 */
    double pitch_ratio; /* P/D (twin-screw eta_R, 1982) */
} zm_resistance_prop;

/* Breakdown of calm-water resistance at one speed, with the intermediate
 * quantities of the method (for validation against the papers).
 * friction_n is R_F of the ITTC-1957 line WITHOUT the form factor, as in the
 * papers: total_n = form_factor*friction_n + appendages_n + wave_n + bulb_n
 * + transom_n + correlation_n. Intermediates a method does not use are 0
 * (c12, c13, m2 for 1984; c14, c17, m3, m4 for 1982); at speed 0 every
 * force and the speed-dependent numbers (froude, reynolds, cf, m2, m4, fni,
 * fnt) are 0. fnt is 0 without a transom (A_T = 0), pb and fni without a
 * bulb (A_BT = 0); pb is +inf when T_F <= 1.5 h_B (bulb emerging). */
typedef struct zm_resistance {
    double speed_mps;
    double froude, reynolds;
    double form_factor; /* 1+k1 */
    double cf, ca;      /* ca includes ca_roughness */
    double friction_n, appendages_n, wave_n, bulb_n, transom_n, correlation_n, total_n;
    double effective_power_w;
    /* intermediates (Holtrop notation) */
    double wetted_surface_m2, lr_m, ie_deg;
    double c1, c2, c3, c5, c7, c12, c15, c16, m1, m2, lambda;
    double pb, fni, fnt;
    double c13, c14, c17, m3, m4; /* 1982 stern factor c13; 1984 c14, c17, m3, m4 */
    double ca_roughness;          /* roughness dC_A for k_s > 150 um (0 below) */
} zm_resistance;

/* Speed-independent part of the Holtrop formulas for one hull, filled by
 * zm_holtrop_prepare (read-only for callers; Holtrop's notation, SI units,
 * i_E in degrees). Lets a solver that calls the resistance at many speeds
 * skip the ~40 powers that depend on the hull alone. */
typedef struct zm_holtrop_hull {
    zm_resistance_method method; /* ZM_RES_HOLTROP1982 or ZM_RES_HOLTROP1984 */
    int screws;
    double L, B, T, TF, TA, V;   /* Lwl, breadth, mean/fore/aft draught [m], volume [m^3] */
    double lcb, cb, cp, cm, cwp, cstern;
    double abt, hb, at, sapp, k2; /* A_BT, h_B, A_T, S_APP, (1+k2)_eq */
    double S, lr, ie_deg, form_factor;
    double c1, c2, c3, c5, c7, c12, c13, c14, c15, c16, c17, m1, m3, lambda;
    double pb, bulb_depth; /* P_B; T_F - h_B - 0.25 sqrt(A_BT) (clamped at 0) */
    double bulb_coef;      /* 0.11 exp(-3 P_B^-2) A_BT^1.5 g  [m^4/s^2] */
    double transom_g;      /* 2 g A_T / (B + B C_WP)  [m^2/s^2] */
    double ca, ca_roughness;
} zm_holtrop_hull;

/* Checks h and computes the speed-independent terms for method
 * ZM_RES_HOLTROP1982 or ZM_RES_HOLTROP1984 (any other method: ZM_EINVAL).
 * Impossible hull: ZM_EINVAL naming the field; hull on which a formula is
 * undefined (e.g. C_P >= 0.95 for the 1982 form factor, L/B <= 2 for the 1984
 * c17): ZM_ERANGE naming the quantity; outside the regression envelope of
 * Holtrop's per-ship-type table (C_P 0.55-0.85, L/B 3.9-9.5, B/T 2.1-4.0):
 * warnings. */
int zm_holtrop_prepare(const zm_hull *h, zm_resistance_method method, zm_holtrop_hull *out,
                       zm_warnings *warn, zm_error *err);

/* zm_holtrop_resistance on a prepared hull (speed_mps >= 0). */
int zm_holtrop_eval(const zm_holtrop_hull *p, const zm_water *water, double speed_mps,
                    zm_resistance *out, zm_warnings *warn, zm_error *err);

/* zm_holtrop_interaction on a prepared hull. */
int zm_holtrop_interaction_eval(const zm_holtrop_hull *p, const zm_water *water,
                                const zm_resistance_prop *prop, double speed_mps,
                                zm_interaction *out, zm_warnings *warn, zm_error *err);

/* Form factor 1+k1 of the bare hull alone (method 1982 or 1984) from
 * L = Lwl, B, mean draught T [m], volume [m^3], C_P, lcb [% L fwd of L/2]
 * and C_stern. ZM_EINVAL for non-positive or NaN input, ZM_ERANGE where the
 * formula is undefined. */
int zm_holtrop_form_factor(zm_resistance_method method, double lwl_m, double beam_m,
                           double draught_m, double displacement_m3, double cp, double lcb_pct,
                           double stern_coefficient, double *one_plus_k1, zm_error *err);

/* Calm-water resistance by Holtrop & Mennen (1982) or Holtrop (1984)
 * (method ZM_RES_HOLTROP1982 / ZM_RES_HOLTROP1984) at speed_mps >= 0 through
 * the water (0 gives zero forces). Fills every field of out. Hull outside
 * the regression range of the method (see zm_holtrop_prepare; Fn above 0.45
 * for 1982, above 1.0 for 1984): warnings (never an error); impossible hull
 * (non-positive dimensions, C_B >= 1, ...): ZM_EINVAL naming the quantity;
 * formula undefined for the hull: ZM_ERANGE. */
int zm_holtrop_resistance(const zm_hull *h, zm_resistance_method method, const zm_water *water,
                          double speed_mps, zm_resistance *out, zm_warnings *warn, zm_error *err);

/* Effective wake fraction, thrust deduction and relative rotative efficiency
 * by the same method (single or twin screw per h->screws) at speed_mps >= 0.
 * ZM_RES_TABLE gives the 1984 factors; twin screw uses the 1982 formulas for
 * both methods (Holtrop 1984 revised only the single-screw ones). C_F in C_V
 * is taken at max(Rn, 1e5). Needs prop->diameter_m, and area_ratio (single
 * screw) or pitch_ratio (twin): ZM_EINVAL naming the field otherwise;
 * w >= 1, t >= 1 or eta_R <= 0: ZM_ERANGE. */
int zm_holtrop_interaction(const zm_hull *h, zm_resistance_method method, const zm_water *water,
                           const zm_resistance_prop *prop, double speed_mps, zm_interaction *out,
                           zm_warnings *warn, zm_error *err);

/* Calm-water resistance from a measured curve (columns speed_mps, total_n;
 * at least 2 rows, speeds >= 0 strictly increasing: else ZM_EINVAL). Linear
 * interpolation inside; outside the table R_T is scaled with V^2 from the
 * nearest end row, with a warning (so R_T(0) = 0 without one). Components
 * other than total_n, and the Holtrop intermediates, are filled from Holtrop
 * 1984 for information only (friction_n etc.; all 0 if h is NULL or, with a
 * warning, if a Holtrop formula is undefined for h); total_n is the curve's
 * value. An impossible hull is still ZM_EINVAL. */
int zm_resistance_from_table(const zm_table *curve, const zm_hull *h, const zm_water *water,
                             double speed_mps, zm_resistance *out, zm_warnings *warn, zm_error *err);

/* Dispatch on method: Holtrop (1982|1984) or the curve (ZM_RES_TABLE). */
int zm_resistance_calm(const zm_hull *h, zm_resistance_method method, const zm_table *curve,
                       const zm_water *water, double speed_mps, zm_resistance *out,
                       zm_warnings *warn, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
