/* Positions and times in the routing layer's messages (messages.h).
 * SPDX-License-Identifier: MIT */
#include "messages.h"

#include <math.h>
#include <stdio.h>
#include <time.h>

const char *zm_format_position(char *buf, size_t n, double lat, double lon)
{
    lon = remainder(lon, 360.0);
    snprintf(buf, n, "%.2f %c %.2f %c", fabs(lat), lat < 0 ? 'S' : 'N', fabs(lon),
             lon < 0 ? 'W' : 'E');
    return buf;
}

const char *zm_format_utc_minute(char *buf, size_t n, double t_s)
{
    time_t t = (time_t)t_s;
    struct tm tm;
    snprintf(buf, n, "?");
    if (isfinite(t_s) && gmtime_r(&t, &tm))
        strftime(buf, n, "%Y-%m-%dT%H:%MZ", &tm);
    return buf;
}
