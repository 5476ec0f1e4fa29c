/* The wind's change of speed with height above the sea: the conversion of
 * a wind measured or forecast at one height to another, shared by the
 * weather readers (winds not at 10 m) and the physics (the wind at the
 * ship's reference height).
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_WIND_PROFILE_H
#define ZERMELO_WIND_PROFILE_H

#ifdef __cplusplus
extern "C" {
#endif

/* Factor converting a wind speed at height from_m to height to_m by the 1/7
 * power law of ISO 15016:2015: (to_m/from_m)^(1/7). NaN unless both heights
 * are finite and positive. */
double zm_wind_height_factor(double from_m, double to_m);

#ifdef __cplusplus
}
#endif
#endif
