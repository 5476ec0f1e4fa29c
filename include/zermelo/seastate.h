/* The sea state at one point and time: the single value type through which
 * everything the physics needs from the weather passes (docs/architecture.md).
 * Directions are true, clockwise from north, in rad: waves and wind "from",
 * current as east/north components of the velocity it flows "to".
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SEASTATE_H
#define ZERMELO_SEASTATE_H

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct zm_sea_state {
    double hs_m;              /* significant wave height */
    double t1_s;              /* mean wave period T1 = Tm01 */
    double wave_from_rad;     /* mean direction the waves come from */
    double wind_speed_mps;    /* true wind at 10 m, ground-referenced */
    double wind_from_rad;     /* direction the wind comes from */
    double current_east_mps;  /* surface current, eastward component */
    double current_north_mps; /* surface current, northward component */
} zm_sea_state;

/* Ranges of the speed model (PRESTAT's stated ranges, Szelangiewicz &
 * Zelazny): Hs 0-20 m, T1 0-30 s, wind 0-50 m/s, current 0-2 m/s. */
#define ZM_HS_MAX_M 20.0
#define ZM_T1_MAX_S 30.0
#define ZM_WIND_MAX_MPS 50.0
#define ZM_CURRENT_MAX_MPS 2.0

/* Checks a sea state: NaN, negative heights or speeds, a non-positive period
 * with waves present, Hs > 20 m, T1 > 30 s or wind > 50 m/s are errors
 * (ZM_EINVAL / ZM_ERANGE naming the quantity and its range); a current
 * above 2 m/s is a warning (its kinematics hold, but the model was not
 * stated for it). */
int zm_sea_state_check(const zm_sea_state *s, zm_warnings *warn, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
