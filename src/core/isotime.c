/* ISO 8601 UTC times for the library's readers (track files) and
 * messages: parsing with messages that name the text, and formatting. The
 * command line formats and parses through the same code (src/cli/isotime.c).
 * SPDX-License-Identifier: MIT */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "zermelo/track.h"

/* Days from 1970-01-01 to a proleptic Gregorian date: years counted from
 * March so that the leap day ends the year, eras of 400 years = 146097 days
 * (the "days_from_civil" construction of H. Hinnant, "chrono-Compatible
 * Low-Level Date Algorithms"). */
static int64_t days_from_civil(int64_t y, int m, int d)
{
    y -= m <= 2;
    int64_t era = (y >= 0 ? y : y - 399) / 400;
    int64_t yoe = y - era * 400;                                 /* [0, 399] */
    int64_t doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1; /* [0, 365] */
    int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;         /* [0, 146096] */
    return era * 146097 + doe - 719468;
}

static int days_in_month(int64_t y, int m)
{
    static const int n[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    int leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    return m == 2 ? 28 + leap : n[m - 1];
}

/* Reads exactly `digits` decimal digits at *p. */
static int digits_at(const char **p, int digits, int *v)
{
    int x = 0;
    for (int k = 0; k < digits; k++) {
        if (!isdigit((unsigned char)(*p)[k]))
            return -1;
        x = 10 * x + ((*p)[k] - '0');
    }
    *p += digits;
    *v = x;
    return 0;
}

static int fail(const char *text, char *why, size_t len, const char *what)
{
    if (why)
        snprintf(why, len,
                 "'%s' is not an ISO 8601 UTC time (%s; expected e.g. 2026-01-14T06:00:00Z)",
                 text, what);
    return -1;
}

int zm_iso_time_parse(const char *text, double *t_s, char *why, size_t why_len)
{
    if (!text)
        return fail("", why, why_len, "no text");
    const char *p = text;
    while (*p == ' ')
        p++;
    int y, mo, d, h = 0, mi = 0, s = 0;
    double frac = 0;
    if (digits_at(&p, 4, &y) || *p++ != '-' || digits_at(&p, 2, &mo) || *p++ != '-' ||
        digits_at(&p, 2, &d))
        return fail(text, why, why_len, "the date must be YYYY-MM-DD");
    if (mo < 1 || mo > 12)
        return fail(text, why, why_len, "month out of 01-12");
    if (d < 1 || d > days_in_month(y, mo))
        return fail(text, why, why_len, "no such day in that month");
    if (*p == 'T' || *p == 't' || (*p == ' ' && isdigit((unsigned char)p[1]))) {
        p++;
        if (digits_at(&p, 2, &h))
            return fail(text, why, why_len, "the hour must have two digits");
        if (*p == ':') {
            p++;
            if (digits_at(&p, 2, &mi))
                return fail(text, why, why_len, "the minutes must have two digits");
            if (*p == ':') {
                p++;
                if (digits_at(&p, 2, &s))
                    return fail(text, why, why_len, "the seconds must have two digits");
                if (*p == '.' || *p == ',') {
                    double scale = 0.1;
                    p++;
                    if (!isdigit((unsigned char)*p))
                        return fail(text, why, why_len, "no digits after the decimal point");
                    for (; isdigit((unsigned char)*p); p++, scale *= 0.1)
                        frac += scale * (*p - '0');
                }
            }
        }
        if (h > 23)
            return fail(text, why, why_len, "hour out of 00-23");
        if (mi > 59)
            return fail(text, why, why_len, "minutes out of 00-59");
        if (s > 59)
            return fail(text, why, why_len, "seconds out of 00-59 (leap seconds do not exist "
                                             "in seconds since 1970)");
    }
    int zone_min = 0;
    if (*p == 'Z' || *p == 'z')
        p++;
    else if (*p == '+' || *p == '-') {
        int sign = *p++ == '-' ? -1 : 1, zh, zm = 0;
        if (digits_at(&p, 2, &zh))
            return fail(text, why, why_len, "the zone offset must be +hh[:mm]");
        if (*p == ':')
            p++;
        if (isdigit((unsigned char)*p) && digits_at(&p, 2, &zm))
            return fail(text, why, why_len, "the zone offset must be +hh[:mm]");
        if (zh > 14 || zm > 59)
            return fail(text, why, why_len, "zone offset out of range");
        zone_min = sign * (60 * zh + zm);
    }
    while (*p == ' ')
        p++;
    if (*p)
        return fail(text, why, why_len, "unexpected text after the time");
    int64_t days = days_from_civil(y, mo, d);
    *t_s = (double)(days * 86400 + h * 3600 + mi * 60 + s - 60 * zone_min) + frac;
    return 0;
}

/* Civil date from days since 1970-01-01: the inverse of "days_from_civil"
 * (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms"). */
static void civil_from_days(int64_t z, int64_t *y, int *m, int *d)
{
    z += 719468;
    int64_t era = (z >= 0 ? z : z - 146096) / 146097;
    int64_t doe = z - era * 146097;
    int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    int64_t mp = (5 * doy + 2) / 153;
    *d = (int)(doy - (153 * mp + 2) / 5 + 1);
    *m = (int)(mp < 10 ? mp + 3 : mp - 9);
    *y = yoe + era * 400 + (*m <= 2);
}

void zm_iso_time_format(double t_s, char *buf, size_t len)
{
    /* years 0000-9999: -62167219200 s .. 253402300799 s */
    if (!isfinite(t_s) || t_s < -62167219200.0 || t_s >= 253402300799.5) {
        snprintf(buf, len, "invalid");
        return;
    }
    int64_t t = (int64_t)floor(t_s + 0.5);
    int64_t days = t >= 0 ? t / 86400 : -((-t + 86399) / 86400);
    int64_t sod = t - days * 86400;
    int64_t y;
    int m, d;
    civil_from_days(days, &y, &m, &d);
    snprintf(buf, len, "%04d-%02d-%02dT%02d:%02d:%02dZ", (int)y, m, d, (int)(sod / 3600),
             (int)(sod / 60 % 60), (int)(sod % 60));
}
