/* Sailed tracks: the points of a voyage as reported (noon reports, AIS with
 * engine logs, a GPX track, an RTZ route with its schedule), read into one
 * plain struct for the audit (zermelo/audit.h). Positions in degrees, the
 * rest SI; a quantity a file does not carry is NaN.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TRACK_H
#define ZERMELO_TRACK_H

#include <stddef.h>

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One reported point. Measurements on a point describe the leg arriving at
 * it, since the previous point (as noon reports and RTZ schedule elements
 * do); on the first point they are not used. */
typedef struct zm_track_point {
    double t_s;                 /* UTC seconds since 1970 */
    double lat_deg, lon_deg;    /* lon as given, [-180, 360] */
    double stw_mps, sog_mps;    /* mean speed through water / over ground */
    double heading_rad;         /* true heading, clockwise from north */
    double prop_rev_s;          /* propeller revolutions */
    double power_w;             /* brake power */
    double fuel_kg;             /* consumed on the leg arriving here (cumulative
                                   counters are differenced by the readers) */
    int line;                   /* line of the file the point came from (1-based) */
    int gap_before;             /* 1: the leg arriving here is not audited (a gap
                                   longer than the limit, kept in skip_bad mode) */
} zm_track_point;

/* What is wrong with a line; each has its own message and, in strict mode,
 * is the error returned. */
typedef enum zm_track_problem {
    ZM_TRACK_OK = 0,
    ZM_TRACK_SYNTAX,           /* malformed line, number, time or XML (ZM_EPARSE) */
    ZM_TRACK_UNKNOWN_COLUMN,   /* a CSV column name not in the accepted set (ZM_EPARSE) */
    ZM_TRACK_MISSING_COLUMN,   /* time, lat or lon absent (ZM_EPARSE) */
    ZM_TRACK_OUT_OF_RANGE,     /* latitude, longitude or a measurement impossible (ZM_ERANGE) */
    ZM_TRACK_DUPLICATE_TIME,   /* the same time as the previous point (ZM_ERANGE) */
    ZM_TRACK_UNORDERED_TIME,   /* earlier than the previous point (ZM_ERANGE) */
    ZM_TRACK_GAP,              /* longer than max_gap_s after the previous point (ZM_ERANGE) */
    ZM_TRACK_ON_LAND,          /* the position is on land (audit check, ZM_ERANGE) */
    ZM_TRACK_OUTSIDE_HINDCAST, /* time or position outside the weather files (ZM_ERANGE) */
    ZM_TRACK_TOO_SHORT         /* fewer than two valid points (ZM_EINVAL) */
} zm_track_problem;

const char *zm_track_problem_name(zm_track_problem p); /* "gap", "duplicate time", ... */

typedef enum zm_track_format {
    ZM_TRACK_UNKNOWN = -1,
    ZM_TRACK_CSV = 0,
    ZM_TRACK_GPX,
    ZM_TRACK_RTZ,
    ZM_TRACK_GEOJSON
} zm_track_format;

typedef struct zm_track_options {
    zm_track_format format;  /* ZM_TRACK_UNKNOWN: from the file's extension */
    double max_gap_s;        /* longest interval between points; <= 0: 6 h (RTZ: 48 h) */
    int skip_bad;            /* 1: bad lines become warnings (each naming its line) and are
                                left out; a gap leaves the leg across it unaudited */
    const char *columns;     /* CSV only: comma-separated column names for a file without
                                a header line (NULL: the first line is the header) */
} zm_track_options;

#define ZM_TRACK_MAX_NOTES 64
typedef struct zm_track_note {
    zm_track_problem problem;
    int line;
    char text[300];
} zm_track_note;

typedef struct zm_track {
    char path[256];
    int npoints;
    zm_track_point *points;   /* owned (zm_track_free) */
    /* what the file carries (1 if any point has it) */
    int has_stw, has_sog, has_heading, has_rpm, has_power, has_fuel;
    /* lines left out or legs left unaudited in skip_bad mode, in order */
    int nnotes, notes_dropped;
    zm_track_note notes[ZM_TRACK_MAX_NOTES];
} zm_track;

/* Reads a track file. CSV: a header line of column names (case-insensitive,
 * any order), '#' comment lines and blank lines ignored, RFC 4180 quoting;
 * accepted columns and units:
 *   time (ISO 8601, UTC or with an offset), lat, lon (degrees),
 *   stw_kn | stw_mps, sog_kn | sog_mps, heading_deg, rpm (propeller rev/min),
 *   power_kw | power_w | power_mw (brake power),
 *   fuel_kg | fuel_t (consumed since the previous row),
 *   fuel_total_kg | fuel_total_t (a cumulative counter; rows differenced),
 *   and columns to ignore named with a leading '_' or listed as "-".
 * An empty field is "not reported" (NaN). GPX 1.1: every <trkpt lat lon> of
 * every <trkseg> with its <time>, and <rtept> with <time> when the file has
 * no track. RTZ 1.2: the waypoints' positions and the first schedule's
 * <scheduleElement waypointId eta etd speed rpm fuel>, the time of a
 * waypoint being its eta (etd for the first); the Zermelo legWeather
 * extension's stw_kn and power_kw when present, and a stay (etd after eta)
 * as a second point at the waypoint. GeoJSON (RFC 7946): zermelo's route
 * file (its waypoint Points with their times, waits and the leg leaving
 * each), else a LineString or MultiLineString Feature with the times of its
 * positions in properties "coordTimes" (togeojson's convention) or
 * "times", else Point Features with a "time" property. zermelo's route CSV
 * (its own columns) is read as a track too: the leg on a row arrives at
 * the next row's point, and wait_h / wait_fuel_kg are a stay.
 * Errors (strict mode): the first problem, with its zm_track_problem in
 * *problem (may be NULL), as ZM_EIO / ZM_EPARSE / ZM_ERANGE / ZM_EINVAL and
 * a message "FILE:LINE: column 'x': ...". In skip_bad mode the bad lines are
 * notes in t->notes and the valid part is returned; fewer than two valid
 * points is still an error. t is filled on success (zm_track_free). */
int zm_track_read(const char *path, const zm_track_options *opts, zm_track *t,
                  zm_track_problem *problem, zm_error *err);

/* The format named by path's extension (.csv, .gpx, .rtz, .geojson or
 * .json, case-insensitive). */
zm_track_format zm_track_format_from_path(const char *path);

/* Records a problem of point i (its line) found after reading (the audit's
 * land and hindcast checks): in skip_bad mode the point is removed and a
 * note kept, and ZM_OK returned; else the error. Removing a point joins its
 * legs; a join longer than max_gap_s marks the next point gap_before. */
int zm_track_reject(zm_track *t, int i, zm_track_problem p, const char *why, int skip_bad,
                    double max_gap_s, zm_error *err);

void zm_track_free(zm_track *t); /* NULL-safe; leaves t empty */

/* ISO 8601 time ("2026-01-14T06:00:00Z", "2026-01-14 06:00", offsets
 * "+hh:mm", fractional seconds) to UTC seconds since 1970; -1 with the
 * reason in why (may be NULL) when the text is not such a time. */
int zm_iso_time_parse(const char *text, double *t_s, char *why, size_t why_len);

/* t_s rounded to the second as "2023-07-20T10:00:00Z" (buf of at least 21
 * bytes); "invalid" for a non-finite time or a year outside 0000-9999. */
void zm_iso_time_format(double t_s, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
