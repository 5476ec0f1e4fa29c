/* Validation of a sea state against the ranges of the speed model.
 * SPDX-License-Identifier: MIT */
#include "zermelo/seastate.h"

#include <math.h>
#include <stddef.h>

int zm_sea_state_check(const zm_sea_state *s, zm_warnings *warn, zm_error *err)
{
    const struct {
        const char *name;
        double value, max;
        const char *unit;
    } q[] = {
        {"significant wave height Hs", s->hs_m, ZM_HS_MAX_M, "m"},
        {"mean wave period T1", s->t1_s, ZM_T1_MAX_S, "s"},
        {"wind speed", s->wind_speed_mps, ZM_WIND_MAX_MPS, "m/s"},
    };
    for (size_t i = 0; i < sizeof q / sizeof q[0]; i++) {
        if (!isfinite(q[i].value) || q[i].value < 0)
            return zm_error_set(err, ZM_EINVAL, "%s must be a finite number >= 0, got %g %s",
                                q[i].name, q[i].value, q[i].unit);
        if (q[i].value > q[i].max)
            return zm_error_set(err, ZM_ERANGE, "%s %g %s is outside the model's range 0-%g %s",
                                q[i].name, q[i].value, q[i].unit, q[i].max, q[i].unit);
    }
    if (s->hs_m > 0 && !(s->t1_s > 0))
        return zm_error_set(err, ZM_EINVAL,
                            "mean wave period T1 must be > 0 s when Hs > 0 (Hs %g m, T1 %g s)",
                            s->hs_m, s->t1_s);
    const double dirs[] = {s->wave_from_rad, s->wind_from_rad};
    const char *dname[] = {"wave direction", "wind direction"};
    for (int i = 0; i < 2; i++)
        if (!isfinite(dirs[i]))
            return zm_error_set(err, ZM_EINVAL, "%s must be finite", dname[i]);
    if (!isfinite(s->current_east_mps) || !isfinite(s->current_north_mps))
        return zm_error_set(err, ZM_EINVAL, "current components must be finite");
    double c = hypot(s->current_east_mps, s->current_north_mps);
    if (c > ZM_CURRENT_MAX_MPS)
        zm_warn(warn, "current %.2f m/s exceeds the model's stated range 0-%g m/s", c,
                ZM_CURRENT_MAX_MPS);
    return ZM_OK;
}
