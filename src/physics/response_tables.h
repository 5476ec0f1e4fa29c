/* The response model's tables: their sizes and layout, shared by the
 * model's build (response.c), evaluation (response_eval.c) and encoding
 * into the bytes the file cache keeps (response_io.c). Private to the
 * physics layer.
 * SPDX-License-Identifier: MIT */
#ifndef ZM_RESPONSE_TABLES_H
#define ZM_RESPONSE_TABLES_H

#include "zermelo/response.h"
#include "zermelo/engine.h"
#include "zermelo/ship.h"

/* Table sizes, chosen so that the error against the full solver stays
 * within the bounds asserted in tests/test_response.c. */
#define NA 161     /* calm surge table A(U) */
#define NT 59      /* T1 from 1 to 30 s, 0.5 s */
#define NM 37      /* relative wave direction 0..180 deg, 5 deg */
#define NU 14      /* speed for wave loads */
#define NP 181     /* relative wind angle 0..180 deg, 1 deg */
#define NIU 40     /* speed for the lateral table (linear in U: fine steps) */
#define NY 17      /* lateral coordinate a (drift) from 0 to LAT_AMAX */
#define NN 41      /* lateral coordinate b (rudder) from -LAT_BMAX to LAT_BMAX, 0.0625 of the
                    * rudder's maximum apart: at 0.125 (21 nodes) the surge cost of rudder
                    * angles beyond ~26 deg, where the rudder nears stall, was interpolated
                    * up to 1.85 x the speed bound off on the demo voyage's storm pieces
                    * (tests/test_response.c: large_rudder_angles); 41 nodes add about 0.4 s
                    * to the build */
/* The lateral table's coordinates per speed row: a and b are the drift and
 * rudder angle that the linearised lateral balance at that speed gives for
 * (Y', N'), in units of DRIFT_MAX and the rudder's maximum angle. The
 * balance is nearly linear in the loads, so the table covers both limits
 * at every speed (a table in Y', N' sized at one speed does not: the
 * rudder's effect per dynamic pressure grows as the ship slows at constant
 * power); the margin of 25 % takes the balance's nonlinearity (nodes
 * beyond what the rudder can hold are marked unusable). */
#define LAT_EXTRAP 0.25 /* node steps a shifted stencil may extrapolate */
#define LAT_AMAX 1.25
#define LAT_BMAX 1.25
#define T1_MIN 1.0
#define T1_MAX 30.0
#define LATV 6     /* values per lateral node: dx, beta, delta, dpower, drev, limit */
#define NREG 2     /* engine regimes: 0 free at the setting, 1 on the load diagram's limits */
#define LAT_PLANE ((size_t)NIU * NY * NN) /* one value over all nodes (value-major layout) */
/* value k of regime r */
#define LAT_VAL(r, k) (((size_t)(r) * LATV + (k)) * LAT_PLANE)
/* speed innermost: the two speed rows of a stencil node are neighbours,
 * which the compiler pairs into one vector operation */
#define LAT_NODE(u, y, n) ((((size_t)(y)) * NN + (n)) * NIU + (u))
#define LAT_SY ((size_t)NN * NIU) /* step in a */
#define LAT_SN ((size_t)NIU)      /* step in b */
#define DRIFT_MAX (15 * M_PI / 180) /* validity of the hull regressions */
#define U_LO_FRAC 0.25
#define U_HI_FRAC 1.12

struct zm_response {
    const zm_ship *ship;
    int cond;
    zm_engine_setting set;
    double u_calm, u_lo, u_hi;
    double a_slope_calm; /* dA/dU at the calm speed [N s/m], negative */
    double q_coef; /* 1/2 rho Lpp d: q = q_coef U^2 */
    double lpp;
    double rudder_max; /* [rad] */
    double wind_factor; /* height correction of the 10 m wind */
    /* A(U) per engine regime: 0 the engine at its setting without the load
     * diagram (extended beyond the onset of a limit), 1 the engine on the
     * load diagram's boundary (revolutions capped, or power on the torque or
     * power line). Each is smooth in U; the physical net surge is the lower
     * of the two (the engine runs at the lowest revolutions any constraint
     * allows, and thrust rises with revolutions), a minimum of two smooth
     * functions, which Newton's method follows across the onset. */
    double a_du;
    double a_surge[NREG][NA], a_power[NREG][NA], a_rev[NREG][NA];
    zm_engine_limit a_limit[NREG][NA];
    /* wave loads per Hs^2 [N/m^2]: index ((t*NM)+m)*w_nu+u, 3 components,
     * over w_nu speeds from w_u0 every w_du; shared by the models of
     * zm_response_build_set (wave_refs counts them) */
    double w_u0, w_du;
    int w_nu;
    double *wave;
    int *wave_refs;
    /* wind loads per V_R^2 */
    double wind[NP][3];
    /* lateral: value k of regime r at node (u, y, n) at LAT_VAL(r, k) +
     * LAT_NODE(u, y, n), the values dx, beta, delta, dpower, drev, limit
     * (one value's nodes together: the solver's iterations read only dx
     * and beta), over a in [0, LAT_AMAX] and b in [-LAT_BMAX, LAT_BMAX];
     * lmap[u] maps (Y', N') to (a, b) at speed row u */
    double l_du;
    double lmap[NIU][4];
    double *lat;
    /* per stencil base (u, y, n): the regimes to evaluate (bits 0, 1) or
     * the reason the stencil is unusable (ZM_OUTSIDE_LATERAL: a node not
     * balanced; ZM_OUTSIDE_LIMIT_ONSET: the limit regime changes its
     * binding line inside) */
    unsigned char *lat_code;
    /* per stencil base with an unbalanced node: a neighbouring base (shift
     * by -1..1 in a and in b, coded (da + 1) 3 + db + 1) whose stencil is
     * usable, 4 if none: next to where the rudder can no longer hold the
     * course the point is read from the shifted stencil (extrapolating by
     * at most LAT_EXTRAP node steps) */
    unsigned char *lat_alt;
    /* inverse grid steps */
    double inv_a, inv_w, inv_l, inv_y, inv_n, inv_t, inv_m, inv_p, inv_q_coef, inv_q_lpp;
};

#endif
