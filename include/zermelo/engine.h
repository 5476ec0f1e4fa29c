/* Main engine: load diagram (MAN B&W two-stroke layout, project guides
 * "Engine load diagram"), operating modes and fuel consumption.
 * Power in W, revolutions in rev/s, specific fuel consumption in kg/J
 * (1 g/kWh = 2.7778e-10 kg/J).
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ENGINE_H
#define ZERMELO_ENGINE_H

#include "zermelo/error.h"
#include "zermelo/ship.h"
#include "zermelo/table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Which limit of the load diagram binds at an operating point. */
typedef enum zm_engine_limit {
    ZM_LIMIT_NONE = 0,
    ZM_LIMIT_POWER,      /* line 7 (continuous) or line 8 (overload) maximum power */
    ZM_LIMIT_TORQUE,     /* lines 4/5: torque / mean effective pressure */
    ZM_LIMIT_REVS,       /* line 3 (continuous) or 9 (overload) maximum speed */
    ZM_LIMIT_REVS_MIN    /* below the engine's minimum speed */
} zm_engine_limit;

/* An engine setting: the operating mode PRESTAT offers and its value. */
typedef enum zm_engine_mode {
    ZM_MODE_REVS = 0,  /* constant propeller revolutions, value in rev/s */
    ZM_MODE_POWER,     /* constant brake power, value in W */
    ZM_MODE_SFOC,      /* constant specific fuel consumption, value in kg/J */
    ZM_MODE_FUEL,      /* constant fuel rate, value in kg/s */
    ZM_MODE_SPEED      /* constant speed through water, value in m/s */
} zm_engine_mode;

typedef struct zm_engine_setting {
    zm_engine_mode mode;
    double value;
    int overload;      /* 1: the overload range (lines 4, 5, 7, 8) is allowed */
} zm_engine_setting;

/* Sets every field to its default (gear 1, eta_S 0.99, CSR 0.85 MCR, the
 * load-diagram defaults above, C_F 3.114, no SFOC table) with the given
 * SMCR point and SFOC_base [kg/J]. */
void zm_engine_init(zm_engine *e, double mcr_power_w, double mcr_rev_s, double sfoc_base_kg_j);

/* ZM_OK, or ZM_EINVAL with a message naming the first impossible field
 * (non-positive MCR power/speed/gear ratio/SFOC_base, eta_S outside (0, 1],
 * fractions out of order, SFOC table without two columns or with
 * non-positive values). The functions below expect a valid engine. */
int zm_engine_validate(const zm_engine *e, zm_error *err);

/* Propeller revolutions for engine revolutions (engine_rev_s / gear_ratio)
 * and back [rev/s]. */
double zm_engine_propeller_rev(const zm_engine *e, double engine_rev_s);
double zm_engine_engine_rev(const zm_engine *e, double propeller_rev_s);

/* Line 1, the propeller curve through A: P = P_A (n/n_A)^3 [W]. */
double zm_engine_propeller_law_power(const zm_engine *e, double engine_rev_s);

/* Load diagram used (x = n/n_A, p = P/P_A; MAN B&W project guides, section
 * 2.04 "Engine load diagram"):
 *   line 4  torque/speed limit   p = x^2 / x45  (x45 = torque_corner_rev_frac)
 *   line 5  mean eff. pressure   p = x          (through A = 100 %/100 %)
 *   line 7  continuous power     p = 1
 *   line 3  continuous speed     x <= max_rev_frac (1.05)
 *   line 8  overload             p = overload_mep_frac x, and p <= overload_power_frac
 *   line 9  overload speed       x <= overload_rev_frac (1.07)
 * Continuous range: p <= min(line 4, line 5, line 7). Overload range, the
 * area between lines 4, 5, 7 and 8: p <= min(line 4, line 8).
 *
 * Largest brake power [W] the load diagram allows at engine revolutions
 * engine_rev_s, in the continuous service range (overload 0) or the overload
 * range (1); *limit (may be NULL) tells which line bounds it there. Above
 * the maximum speed it returns 0 with ZM_LIMIT_REVS, below the minimum
 * speed (or n < 0) 0 with ZM_LIMIT_REVS_MIN. */
double zm_engine_max_power(const zm_engine *e, double engine_rev_s, int overload,
                           zm_engine_limit *limit);

/* Maximum engine revolutions [rev/s] (line 3, or the overload limit). */
double zm_engine_max_rev(const zm_engine *e, int overload);

/* ZM_LIMIT_NONE when (engine_rev_s, power_w) lies inside the range (its
 * boundary included, to a relative 1e-9), otherwise the first limit it breaks:
 * speed (REVS_MIN, REVS) before power (TORQUE or POWER, the line bounding
 * power at that speed). NaN revolutions count as ZM_LIMIT_REVS, NaN power as
 * ZM_LIMIT_POWER. */
zm_engine_limit zm_engine_check(const zm_engine *e, double engine_rev_s, double power_w,
                                int overload);

/* Short name of a limit ("none", "power", "torque", "rpm", "rpm-min"). */
const char *zm_engine_limit_name(zm_engine_limit limit);

/* Specific fuel oil consumption [kg/J] at brake power power_w: the ship's
 * SFOC table (linear in load, end values held) or the IMO GHG-3 curve
 * SFOC_base (0.455 L^2 - 0.710 L + 1.280), L = P/MCR (Jalkanen et al. 2012),
 * whose minimum 1.00302 SFOC_base lies at L = 0.7802. Negative power counts
 * as L = 0; NaN power gives NaN. */
double zm_engine_sfoc(const zm_engine *e, double power_w);

/* Fuel rate [kg/s] = SFOC(P) P; 0 for P <= 0. */
double zm_engine_fuel_rate(const zm_engine *e, double power_w);

/* Brake power with the given fuel rate [kg/s] (fuel rate rises monotonically
 * with power; the curve's cubic is solved in closed form, a table by
 * bisection): ZM_ERANGE if beyond the overload ceiling, ZM_EINVAL for a
 * negative or NaN rate or an invalid engine. */
int zm_engine_power_for_fuel_rate(const zm_engine *e, double fuel_kg_s, double *power_w,
                                  zm_error *err);

/* Brake power with the given SFOC [kg/J] on the high-load branch (load at or
 * above the SFOC minimum; closed-form root of the quadratic, or the table's
 * segments after its smallest value), ZM_ERANGE if no load up to the
 * overload ceiling has that SFOC, ZM_EINVAL for SFOC <= 0 / NaN. */
int zm_engine_power_for_sfoc(const zm_engine *e, double sfoc_kg_j, double *power_w,
                             zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
