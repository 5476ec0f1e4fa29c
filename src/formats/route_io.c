/* Route files' common part: the checks every route file needs before it is
 * written (finite numbers, ranges, contiguous legs), the pieces of
 * formatting all writers share, and the dispatch to the writers.
 * SPDX-License-Identifier: MIT */
#include "zermelo/route_io.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "zermelo/voyage.h"

/* ------------------------------------------------------------ checks */

/* Numeric leg fields: member, name, 1 if it may not be negative. */
#define LEG_FIELDS(X)                                                                              \
    X(t_start_s, 0)                                                                                \
    X(t_end_s, 0)                                                                                  \
    X(lat_start_deg, 0)                                                                            \
    X(lon_start_deg, 0)                                                                            \
    X(lat_end_deg, 0)                                                                              \
    X(lon_end_deg, 0)                                                                              \
    X(distance_m, 1)                                                                               \
    X(heading_rad, 0)                                                                              \
    X(cog_rad, 0)                                                                                  \
    X(stw_mps, 1)                                                                                  \
    X(sog_mps, 1)                                                                                  \
    X(prop_rev_s, 1)                                                                               \
    X(power_w, 1)                                                                                  \
    X(fuel_kg, 1)                                                                                  \
    X(wait_s, 1)                                                                                   \
    X(wait_fuel_kg, 1)                                                                             \
    X(hs_m, 1)                                                                                     \
    X(t1_s, 1)                                                                                     \
    X(wave_from_rad, 0)                                                                            \
    X(wind_speed_mps, 1)                                                                           \
    X(wind_from_rad, 0)                                                                            \
    X(current_east_mps, 0)                                                                         \
    X(current_north_mps, 0)

#define TOTAL_FIELDS(X)                                                                            \
    X(t_depart_s, 0)                                                                               \
    X(t_arrive_s, 0)                                                                               \
    X(distance_m, 1)                                                                               \
    X(fuel_kg, 1)                                                                                  \
    X(co2_kg, 1)                                                                                   \
    X(max_hs_m, 1)                                                                                 \
    X(max_wind_mps, 1)

/* Positions of consecutive legs must agree to 1e-7 deg (about 1 cm): the
 * router copies them, this only absorbs a round trip through degrees. */
#define JOIN_TOL_DEG 1e-7
/* Times: a leg may start after the previous ended (waiting), not before;
 * 1 ms absorbs rounding in sums of sub-steps. */
#define JOIN_TOL_S 1e-3

/* 0000-01-01T00:00:00Z and 9999-12-31T23:59:59Z in seconds since 1970:
 * what ISO 8601's four-digit years can write. */
#define T_MIN_S (-62167219200.0)
#define T_MAX_S 253402300799.0

static int terminated(const char *s, size_t n)
{
    return memchr(s, '\0', n) != NULL;
}

/* Longitude difference b - a reduced to [-180, 180). */
static double dlon(double a, double b)
{
    double d = fmod(b - a, 360.0);
    if (d >= 180)
        d -= 360;
    else if (d < -180)
        d += 360;
    return d;
}

int zm_route_check(const zm_voyage *v, zm_error *err)
{
    if (!v)
        return zm_error_set(err, ZM_EINVAL, "voyage is NULL");
    if (v->nlegs < 1 || !v->legs)
        return zm_error_set(err, ZM_EINVAL, "voyage has no legs (nlegs = %d)", v->nlegs);
    if (!terminated(v->name, sizeof v->name) || !terminated(v->ship, sizeof v->ship))
        return zm_error_set(err, ZM_EINVAL, "voyage name or ship is not a terminated string");
#define CHECK_TOTAL(m, nonneg)                                                                     \
    if (!isfinite(v->m))                                                                           \
        return zm_error_set(err, ZM_EINVAL, "voyage total %s is not finite (%g)", #m, v->m);     \
    if ((nonneg) && v->m < 0)                                                                      \
        return zm_error_set(err, ZM_ERANGE, "voyage total %s must not be negative, got %g", #m,  \
                            v->m);
    TOTAL_FIELDS(CHECK_TOTAL)
#undef CHECK_TOTAL
    int n = v->nlegs;
    for (int i = 0; i < n; i++) {
        const zm_leg *l = &v->legs[i];
        int k = i + 1;
#define CHECK_LEG(m, nonneg)                                                                       \
    if (!isfinite(l->m))                                                                           \
        return zm_error_set(err, ZM_EINVAL, "leg %d of %d: %s is not finite (%g)", k, n, #m,     \
                            l->m);                                                                 \
    if ((nonneg) && l->m < 0)                                                                      \
        return zm_error_set(err, ZM_ERANGE, "leg %d of %d: %s must not be negative, got %g", k,  \
                            n, #m, l->m);
        LEG_FIELDS(CHECK_LEG)
#undef CHECK_LEG
        if (fabs(l->lat_start_deg) > 90 || fabs(l->lat_end_deg) > 90)
            return zm_error_set(err, ZM_ERANGE, "leg %d of %d: latitude %g outside [-90, 90]", k,
                                n, fabs(l->lat_start_deg) > 90 ? l->lat_start_deg : l->lat_end_deg);
        if (l->t_start_s < T_MIN_S || l->t_end_s > T_MAX_S)
            return zm_error_set(err, ZM_ERANGE,
                                "leg %d of %d: time %.0f s since 1970 outside the years 0000-9999",
                                k, n, l->t_start_s < T_MIN_S ? l->t_start_s : l->t_end_s);
        if (l->t_end_s < l->t_start_s)
            return zm_error_set(err, ZM_ERANGE,
                                "leg %d of %d: t_end_s %.3f is before t_start_s %.3f", k, n,
                                l->t_end_s, l->t_start_s);
        if (l->wait_fuel_kg > l->fuel_kg)
            return zm_error_set(err, ZM_ERANGE,
                                "leg %d of %d: wait_fuel_kg %g is more than the leg's fuel_kg %g",
                                k, n, l->wait_fuel_kg, l->fuel_kg);
        if (l->safety != ZM_LEG_SAFE && l->safety != ZM_LEG_WARNING && l->safety != ZM_LEG_DANGER)
            return zm_error_set(err, ZM_EINVAL, "leg %d of %d: safety %d is not a zm_leg_safety",
                                k, n, (int)l->safety);
        if (!terminated(l->safety_detail, sizeof l->safety_detail) ||
            !terminated(l->reduced_because, sizeof l->reduced_because))
            return zm_error_set(err, ZM_EINVAL, "leg %d of %d: a text field is not terminated", k,
                                n);
        if (i > 0) {
            const zm_leg *p = &v->legs[i - 1];
            if (fabs(l->lat_start_deg - p->lat_end_deg) > JOIN_TOL_DEG ||
                fabs(dlon(p->lon_end_deg, l->lon_start_deg)) > JOIN_TOL_DEG)
                return zm_error_set(err, ZM_EINVAL,
                                    "leg %d of %d starts at %.7f, %.7f but leg %d ended at "
                                    "%.7f, %.7f",
                                    k, n, l->lat_start_deg, l->lon_start_deg, i, p->lat_end_deg,
                                    p->lon_end_deg);
            if (l->t_start_s < p->t_end_s - JOIN_TOL_S)
                return zm_error_set(err, ZM_ERANGE,
                                    "leg %d of %d starts at t = %.3f s, before leg %d ended "
                                    "(%.3f s)",
                                    k, n, l->t_start_s, i, p->t_end_s);
        }
    }
    return ZM_OK;
}

/* ------------------------------------------------------------ formatting */

int zm_route_time_utc(double t_s, char *out, zm_error *err)
{
    double r = floor(t_s + 0.5);
    if (!isfinite(t_s) || r < T_MIN_S || r > T_MAX_S) {
        out[0] = '\0';
        return zm_error_set(err, ZM_ERANGE, "time %g s since 1970 outside the years 0000-9999",
                            t_s);
    }
    time_t tt = (time_t)(int64_t)r;
    struct tm tm;
    if (!gmtime_r(&tt, &tm)) {
        out[0] = '\0';
        return zm_error_set(err, ZM_ERANGE, "time %g s since 1970 cannot be converted", t_s);
    }
    /* Wide buffer: the compiler cannot see that gmtime keeps fields in range. */
    char buf[96];
    snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", tm.tm_year + 1900, tm.tm_mon + 1,
             tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
    size_t len = strlen(buf);
    if (len > ZM_ROUTE_TIME_LEN - 1)
        len = ZM_ROUTE_TIME_LEN - 1;
    memcpy(out, buf, len);
    out[len] = '\0';
    return ZM_OK;
}

static double round_to(double x, int decimals)
{
    double s = pow(10.0, (double)decimals);
    return round(x * s) / s;
}

double zm_route_lon_deg(double lon_deg, int decimals)
{
    double l = fmod(lon_deg, 360.0); /* (-360, 360) */
    if (l >= 180)
        l -= 360;
    else if (l < -180)
        l += 360;
    /* Round first: 179.99999999 must print as -180.0000000, not 180. */
    l = round_to(l, decimals);
    if (l >= 180)
        l -= 360;
    return l + 0.0; /* no "-0.0000000" */
}

double zm_route_dir_deg(double dir_rad, int decimals)
{
    double d = fmod(dir_rad * (180.0 / M_PI), 360.0);
    if (d < 0)
        d += 360;
    d = round_to(d, decimals);
    if (d >= 360)
        d -= 360;
    return d + 0.0;
}

/* ------------------------------------------------------------ dispatch */

static const char *extension_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    return dot && dot != base ? dot : NULL;
}

int zm_route_format_parse(const char *path, zm_route_format *fmt, zm_error *err)
{
    *fmt = ZM_ROUTE_UNKNOWN;
    if (!path)
        return zm_error_set(err, ZM_EINVAL, "route file path is NULL");
    const char *ext = extension_of(path);
    if (!ext)
        return zm_error_set(err, ZM_EINVAL,
                            "%s: no file extension: cannot tell the route format (use .csv, "
                            ".geojson, .json, .gpx or .rtz)",
                            path);
    if (strcasecmp(ext, ".csv") == 0)
        *fmt = ZM_ROUTE_CSV;
    else if (strcasecmp(ext, ".geojson") == 0 || strcasecmp(ext, ".json") == 0)
        *fmt = ZM_ROUTE_GEOJSON;
    else if (strcasecmp(ext, ".gpx") == 0)
        *fmt = ZM_ROUTE_GPX;
    else if (strcasecmp(ext, ".rtz") == 0)
        *fmt = ZM_ROUTE_RTZ;
    else
        return zm_error_set(err, ZM_EINVAL,
                            "%s: unknown route file extension '%s' (use .csv, .geojson, .json, "
                            ".gpx or .rtz)",
                            path, ext);
    return ZM_OK;
}

zm_route_format zm_route_format_from_path(const char *path)
{
    zm_route_format f;
    zm_route_format_parse(path, &f, NULL);
    return f;
}

typedef int (*route_writer)(FILE *, const zm_voyage *, zm_error *);

static int writer_of(const char *path, zm_route_format *fmt, route_writer *write, zm_error *err)
{
    int rc;
    if (!path)
        return zm_error_set(err, ZM_EINVAL, "route file path is NULL");
    if (*fmt == ZM_ROUTE_UNKNOWN && (rc = zm_route_format_parse(path, fmt, err)) != ZM_OK)
        return rc;
    switch (*fmt) {
    case ZM_ROUTE_CSV: *write = zm_route_write_csv; break;
    case ZM_ROUTE_GEOJSON: *write = zm_route_write_geojson; break;
    case ZM_ROUTE_GPX: *write = zm_route_write_gpx; break;
    case ZM_ROUTE_RTZ: *write = zm_route_write_rtz; break;
    case ZM_ROUTE_UNKNOWN:
    default: return zm_error_set(err, ZM_EINVAL, "%s: unknown route format %d", path, (int)*fmt);
    }
    return ZM_OK;
}

int zm_write_route(const zm_voyage *v, const char *path, zm_route_format fmt, zm_error *err)
{
    int rc;
    route_writer write;
    if ((rc = writer_of(path, &fmt, &write, err)) != ZM_OK)
        return rc;
    /* Check before creating anything, so that a bad voyage leaves no trace. */
    if ((rc = zm_route_check(v, err)) != ZM_OK)
        return zm_error_prefix(err, "%s: ", path);
    zm_atomic_file af;
    if ((rc = zm_atomic_open(&af, path, err)) != ZM_OK)
        return rc;
    if ((rc = write(af.f, v, err)) != ZM_OK) {
        zm_atomic_abort(&af);
        return zm_error_prefix(err, "%s: ", path);
    }
    return zm_atomic_commit(&af, err);
}

int zm_route_check_path(const char *path, zm_error *err)
{
    zm_route_format fmt = ZM_ROUTE_UNKNOWN;
    route_writer write;
    int rc = writer_of(path, &fmt, &write, err);
    if (rc != ZM_OK)
        return rc;
    return zm_atomic_check_path(path, err);
}

/* Appends to err's message. */
static void suffix(zm_error *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void suffix(zm_error *err, const char *fmt, ...)
{
    if (!err)
        return;
    size_t len = strlen(err->msg);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg + len, sizeof err->msg - len, fmt, ap);
    va_end(ap);
}

int zm_write_routes(const zm_voyage *v, const char *const *paths, int n, zm_error *err)
{
    if (n <= 0)
        return ZM_OK;
    if (!paths)
        return zm_error_set(err, ZM_EINVAL, "route file paths are NULL");
    int rc;
    route_writer *write = calloc((size_t)n, sizeof *write);
    zm_atomic_file *af = calloc((size_t)n, sizeof *af);
    if (!write || !af) {
        free(write);
        free(af);
        return zm_error_set(err, ZM_ENOMEM, "route files: out of memory");
    }
    for (int i = 0; i < n; i++) {
        zm_route_format fmt = ZM_ROUTE_UNKNOWN;
        if ((rc = writer_of(paths[i], &fmt, &write[i], err)) != ZM_OK)
            goto out;
    }
    if ((rc = zm_route_check(v, err)) != ZM_OK) {
        zm_error_prefix(err, "%s: ", paths[0]);
        goto out;
    }
    /* every temporary written, synced and closed; then every one renamed */
    int done = 0;
    for (; done < n; done++) {
        if ((rc = zm_atomic_open(&af[done], paths[done], err)) != ZM_OK)
            break;
        if ((rc = write[done](af[done].f, v, err)) != ZM_OK) {
            zm_atomic_abort(&af[done]);
            zm_error_prefix(err, "%s: ", paths[done]);
            break;
        }
        if ((rc = zm_atomic_finish(&af[done], err)) != ZM_OK)
            break;
    }
    if (rc != ZM_OK) {
        for (int i = 0; i < done; i++)
            zm_atomic_abort(&af[i]);
        suffix(err, "; none of the %d route files was written", n);
        goto out;
    }
    for (int i = 0; i < n; i++) {
        if (rc != ZM_OK) {
            zm_atomic_abort(&af[i]);
            continue;
        }
        if ((rc = zm_atomic_rename(&af[i], err)) != ZM_OK && i > 0)
            suffix(err, " (%d of the %d route files were written before it)", i, n);
    }
out:
    free(write);
    free(af);
    return rc;
}
