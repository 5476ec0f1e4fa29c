/* udunits2 wrapper: file unit strings to the SI unit of a field role, as a
 * linear map so that readers convert whole arrays without per-value calls.
 * SPDX-License-Identifier: MIT */
#include "units.h"

#include <ctype.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <udunits2.h>

static pthread_once_t ut_once = PTHREAD_ONCE_INIT;
static ut_system *ut_sys;
static ut_unit *ut_target[5];

/* One unit system for the process: loaded on first use under pthread_once
 * (concurrent first calls wait for the one loader); kept until exit because
 * units parsed from it may be in use anywhere. */
static void ut_init(void)
{
    static const char *const si[5] = {"m", "s", "radian", "m/s", "1/s"};
    ut_set_error_message_handler(ut_ignore);
    ut_sys = ut_read_xml(NULL);
    if (!ut_sys)
        return;
    for (int k = 0; k < 5; k++)
        ut_target[k] = ut_parse(ut_sys, si[k], UT_ASCII);
}

/* Spellings found in forecast files that udunits2 does not parse: GRIB's
 * "Degree true" (the unit of mwd, 140230, in the ECMWF parameter database,
 * which cfgrib copies into netCDF), "degrees true", "deg". */
static void normalise(const char *in, char *out, size_t n)
{
    size_t k = 0;
    while (isspace((unsigned char)*in))
        in++;
    for (; *in && k + 1 < n; in++)
        out[k++] = *in;
    while (k > 0 && isspace((unsigned char)out[k - 1]))
        k--;
    out[k] = '\0';
    char low[64];
    size_t m = 0;
    for (; m + 1 < sizeof low && out[m]; m++)
        low[m] = (char)tolower((unsigned char)out[m]);
    low[m] = '\0';
    static const char *const deg[] = {"degree true", "degrees true", "deg true", "deg",
                                      "degree_true", "degrees_true", "degrees true north",
                                      "degree (true)", "degrees (true)", NULL};
    for (int i = 0; deg[i]; i++)
        if (strcmp(low, deg[i]) == 0) {
            snprintf(out, n, "degree");
            return;
        }
}

static ut_unit *parse(const char *units)
{
    char buf[128];
    pthread_once(&ut_once, ut_init);
    if (!ut_sys || !units)
        return NULL;
    normalise(units, buf, sizeof buf);
    if (!buf[0])
        return NULL;
    return ut_parse(ut_sys, buf, UT_ASCII);
}

/* udunits2 also "converts" reciprocal units (s <-> 1/s) by 1/x: only an
 * affine map, checked at three points, is a conversion here. */
static int linear_map(ut_unit *u, ut_unit *to, double *scale, double *offset)
{
    if (!ut_are_convertible(u, to))
        return 0;
    cv_converter *cv = ut_get_converter(u, to);
    if (!cv)
        return 0;
    double v0 = cv_convert_double(cv, 0.0), v1 = cv_convert_double(cv, 1.0);
    double v2 = cv_convert_double(cv, 2.0);
    cv_free(cv);
    if (!isfinite(v0) || !isfinite(v1) || !isfinite(v2) ||
        fabs(v2 - v0 - 2.0 * (v1 - v0)) > 1e-9 * (fabs(v1 - v0) + fabs(v0)))
        return 0;
    *scale = v1 - v0;
    *offset = v0;
    return 1;
}

int zm_units_convertible(const char *units, zm_unit_kind kind)
{
    ut_unit *u = parse(units);
    if (!u)
        return 0;
    double a, b;
    int ok = ut_target[kind] && linear_map(u, ut_target[kind], &a, &b);
    ut_free(u);
    return ok;
}

int zm_units_linear(const char *units, zm_unit_kind kind, const char *what, double *scale,
                    double *offset, zm_error *err)
{
    static const char *const name[5] = {"m", "s", "rad", "m/s", "1/s"};
    if ((int)kind < 0 || (int)kind > 4)
        return zm_error_set(err, ZM_EINVAL, "%s: bad unit kind %d", what, (int)kind);
    pthread_once(&ut_once, ut_init);
    if (!ut_sys || !ut_target[kind])
        return zm_error_set(err, ZM_EIO, "%s: cannot load the udunits2 unit database", what);
    if (!units || !units[0])
        return zm_error_set(err, ZM_EPARSE, "%s: no 'units' attribute (need a unit of %s)", what,
                            name[kind]);
    ut_unit *u = parse(units);
    if (!u)
        return zm_error_set(err, ZM_EPARSE, "%s: unknown unit '%s' (udunits2 cannot parse it)",
                            what, units);
    int ok = linear_map(u, ut_target[kind], scale, offset);
    ut_free(u);
    if (!ok)
        return zm_error_set(err, ZM_EPARSE, "%s: unit '%s' does not convert to %s", what, units,
                            name[kind]);
    return ZM_OK;
}
