/* The wind speed profile over the sea (zermelo/wind_profile.h): one height
 * to another by the power law of the speed-trial standard.
 * SPDX-License-Identifier: MIT */
#include "zermelo/wind_profile.h"

#include <math.h>

double zm_wind_height_factor(double from_m, double to_m)
{
    if (!(isfinite(from_m) && from_m > 0 && isfinite(to_m) && to_m > 0))
        return NAN;
    /* ISO 15016:2015 (speed-trial analysis, correction of the true wind to
     * the reference height): V(z) = V(z_a) (z / z_a)^(1/7). ITTC
     * 7.5-04-01-01.1 (2017 and later) uses the exponent 1/9 instead; the
     * program follows ISO 15016:2015 throughout its wind loads. */
    return pow(to_m / from_m, 1.0 / 7.0);
}
