/* Track readers: CSV columns and units, GPX and RTZ, and every kind of bad
 * line with its message naming the file line, strict and skip_bad
 * (fixtures in tests/fixtures/tracks, README.md there).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "helpers.h"

#define KNOT 0.514444444444444
#define FIX ZM_SOURCE_DIR "/tests/fixtures/tracks/"

static int read_track(const char *name, int skip_bad, zm_track *t, zm_track_problem *p,
                      zm_error *err)
{
    zm_track_options o;
    memset(&o, 0, sizeof o);
    o.format = ZM_TRACK_UNKNOWN;
    o.skip_bad = skip_bad;
    return zm_track_read(name, &o, t, p, err);
}

Test(track, csv_columns_and_units)
{
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(read_track(FIX "good.csv", 0, &t, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 6);
    cr_assert(t.has_stw && t.has_power && t.has_fuel && !t.has_sog && !t.has_rpm);
    /* 2026-01-12T00:00Z = 20465 days after 1970-01-01 */
    cr_assert_float_eq(t.points[0].t_s, 20465.0 * 86400, 1e-6);
    cr_assert_float_eq(t.points[1].t_s - t.points[0].t_s, 3600, 1e-9);
    cr_assert_float_eq(t.points[1].stw_mps, 12.5 * KNOT, 1e-9);
    cr_assert_float_eq(t.points[1].power_w, 6.5e6, 1e-6);
    cr_assert_float_eq(t.points[1].fuel_kg, 1050, 1e-9);
    cr_assert(isnan(t.points[0].fuel_kg) && isnan(t.points[0].stw_mps));
    cr_assert_eq(t.points[0].line, 3, "comment and header lines are counted");
    zm_track_free(&t);
}

/* A cumulative counter is differenced; quoted fields, '_' columns, space
 * and offset times are read. */
Test(track, csv_cumulative_fuel_and_quoting)
{
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(read_track(FIX "cumulative.csv", 0, &t, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 4);
    cr_assert(isnan(t.points[0].fuel_kg));
    for (int i = 1; i < 4; i++)
        cr_assert_float_eq(t.points[i].fuel_kg, 1050, 1e-6, "leg %d: %g", i, t.points[i].fuel_kg);
    cr_assert_float_eq(t.points[2].t_s - t.points[0].t_s, 7200, 1e-9);
    cr_assert_float_eq(t.points[3].t_s - t.points[0].t_s, 10800, 1e-9);
    cr_assert_float_eq(t.points[1].sog_mps, 12.5 * KNOT, 1e-9);
    zm_track_free(&t);
}

Test(track, columns_given_on_the_command_line)
{
    const char *path = "/tmp/zm-track-noheader.csv";
    FILE *f = fopen(path, "w");
    cr_assert(f);
    fputs("2026-01-12T00:00:00Z,53.0,-20.0,\n2026-01-12T01:00:00Z,53.0,-19.65,90\n", f);
    fclose(f);
    zm_track_options o;
    memset(&o, 0, sizeof o);
    o.format = ZM_TRACK_UNKNOWN;
    o.columns = "time,lat,lon,rpm";
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(zm_track_read(path, &o, &t, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 2);
    cr_assert_float_eq(t.points[1].prop_rev_s, 1.5, 1e-12);
    zm_track_free(&t);
    o.columns = "time,lat,longitude,rpm";
    cr_assert_eq(zm_track_read(path, &o, &t, NULL, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "--columns") && strstr(err.msg, "longitude"), "%s", err.msg);
    remove(path);
}

Test(track, gpx_track_points)
{
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(read_track(FIX "track.gpx", 0, &t, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 4, "points of both segments");
    cr_assert_float_eq(t.points[2].lon_deg, -19.30, 1e-12);
    cr_assert_float_eq(t.points[3].t_s - t.points[0].t_s, 3 * 3600, 1e-9);
    cr_assert_eq(t.points[0].line, 5);
    cr_assert(!t.has_power && !t.has_stw);
    zm_track_free(&t);
}

/* RTZ: waypoint times are eta (etd for the first); a stay adds the
 * departure as a second point; schedule and extension values are read. */
Test(track, rtz_schedule)
{
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(read_track(FIX "route.rtz", 0, &t, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 4, "3 waypoints, one with a 1 h stay");
    cr_assert_float_eq(t.points[1].t_s - t.points[0].t_s, 7200, 1e-9);
    cr_assert_float_eq(t.points[2].t_s - t.points[1].t_s, 3600, 1e-9);
    cr_assert_float_eq(t.points[2].lon_deg, t.points[1].lon_deg, 0);
    cr_assert_float_eq(t.points[1].power_w, 6.5e6, 1e-6);
    cr_assert_float_eq(t.points[1].stw_mps, 12.4 * KNOT, 1e-9);
    cr_assert_float_eq(t.points[1].prop_rev_s, 1.5, 1e-12);
    cr_assert_float_eq(t.points[1].fuel_kg, 2100, 1e-6);
    cr_assert(isnan(t.points[0].fuel_kg));
    cr_assert_float_eq(t.points[3].fuel_kg, 2100, 1e-6);
    zm_track_free(&t);
}

/* Every bad file: strict mode names the line (and column), with its own
 * problem kind; skip_bad returns the rest with a note naming the line. */
Test(track, bad_lines_named_strict_and_skipped)
{
    const struct {
        const char *file;
        zm_track_problem p;
        int code;
        const char *where, *what;
        int valid; /* points kept with skip_bad */
    } cases[] = {
        {"gap.csv", ZM_TRACK_GAP, ZM_ERANGE, "gap.csv:5:", "8.0 h after line 4", 6},
        {"duplicate.csv", ZM_TRACK_DUPLICATE_TIME, ZM_ERANGE, "duplicate.csv:5:",
         "same time as line 4", 5},
        {"unordered.csv", ZM_TRACK_UNORDERED_TIME, ZM_ERANGE, "unordered.csv:5:",
         "before that of line 4", 5},
        {"unknown-column.csv", ZM_TRACK_UNKNOWN_COLUMN, ZM_EPARSE, "unknown-column.csv:1:",
         "column 4 'speed'", 4},
        {"bad-number.csv", ZM_TRACK_SYNTAX, ZM_EPARSE, "bad-number.csv:4:",
         "column 5 'power_kw': 'fast' is not a number", 4},
        {"range.csv", ZM_TRACK_OUT_OF_RANGE, ZM_ERANGE, "range.csv:3:", "latitude 95", 3},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char path[512];
        snprintf(path, sizeof path, FIX "%s", cases[k].file);
        zm_track t;
        zm_error err = {0};
        zm_track_problem p = ZM_TRACK_OK;
        int rc = read_track(path, 0, &t, &p, &err);
        cr_assert_eq(rc, cases[k].code, "%s: rc %d (%s)", cases[k].file, rc, err.msg);
        cr_assert_eq(p, cases[k].p, "%s: problem %s", cases[k].file, zm_track_problem_name(p));
        cr_assert(strstr(err.msg, cases[k].where) && strstr(err.msg, cases[k].what),
                  "%s: message '%s'", cases[k].file, err.msg);
        cr_assert_eq(t.npoints, 0);
        /* skip_bad: the valid part and one note naming the line */
        cr_assert_eq(read_track(path, 1, &t, &p, &err), ZM_OK, "%s: %s", cases[k].file, err.msg);
        cr_assert_eq(t.npoints, cases[k].valid, "%s: %d points", cases[k].file, t.npoints);
        cr_assert_eq(t.nnotes, 1, "%s: %d notes", cases[k].file, t.nnotes);
        cr_assert(strstr(t.notes[0].text, cases[k].where), "%s: note '%s'", cases[k].file,
                  t.notes[0].text);
        cr_assert_eq(t.notes[0].problem, cases[k].p);
        zm_track_free(&t);
    }
}

/* The gap is kept in skip_bad mode, but the leg across it is marked. */
Test(track, gap_marks_the_leg)
{
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(read_track(FIX "gap.csv", 1, &t, NULL, &err), ZM_OK);
    for (int i = 0; i < t.npoints; i++)
        cr_assert_eq(t.points[i].gap_before, i == 3, "point %d", i);
    zm_track_free(&t);
}

/* Rejecting a point afterwards (the audit's land check): per-leg fuel of
 * the dropped leg moves to the joined leg; a join beyond the gap limit is
 * marked and noted; strict mode is an error naming the line. */
Test(track, reject_joins_legs)
{
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(read_track(FIX "good.csv", 0, &t, NULL, &err), ZM_OK);
    cr_assert_eq(zm_track_reject(&t, 2, ZM_TRACK_ON_LAND, "on land", 0, 6 * 3600.0, &err),
                 ZM_ERANGE);
    cr_assert(strstr(err.msg, "good.csv:5: on land"), "%s", err.msg);
    cr_assert_eq(zm_track_reject(&t, 2, ZM_TRACK_ON_LAND, "on land", 1, 6 * 3600.0, &err),
                 ZM_OK);
    cr_assert_eq(t.npoints, 5);
    cr_assert_float_eq(t.points[2].fuel_kg, 2100, 1e-6);
    cr_assert_eq(t.points[2].gap_before, 0);
    cr_assert_eq(zm_track_reject(&t, 2, ZM_TRACK_ON_LAND, "on land", 1, 1.5 * 3600, &err),
                 ZM_OK);
    cr_assert_eq(t.points[2].gap_before, 1, "a 3 h join beyond 1.5 h is a gap");
    cr_assert_eq(t.nnotes, 3);
    zm_track_free(&t);
}

/* GeoJSON: zermelo's route file (the wait a stay at the departure, the
 * leg leaving each waypoint moved to the next), a MultiLineString with
 * coordTimes (the antimeridian split joined, a held position a stay
 * beyond the 6 h gap limit), and what is refused, naming the line. */
Test(track, geojson_route_and_line)
{
    zm_track t;
    zm_error err = {0};
    zm_track_problem p;
    cr_assert_eq(read_track(FIX "route.geojson", 0, &t, &p, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 4);
    /* at the departure at 00:00 (its time 03:00 less the 3 h wait: the
     * requested departure), leaving at 03:00, then 07:00 and 12:00 */
    const double t0 = 1768176000; /* 2026-01-12T00:00:00Z */
    cr_assert_eq(t.points[0].t_s, t0);
    cr_assert_eq(t.points[1].t_s, t0 + 3 * 3600);
    cr_assert(t.points[1].lat_deg == 53 && t.points[1].lon_deg == -20);
    cr_assert_eq(t.points[1].sog_mps, 0);
    cr_assert_float_eq(t.points[1].fuel_kg, 1140, 1e-9);
    cr_assert_float_eq(t.points[2].stw_mps, 10 * KNOT, 1e-9);
    cr_assert_float_eq(t.points[2].power_w, 5e6, 1e-6);
    cr_assert_float_eq(t.points[2].fuel_kg, 4000, 1e-9);
    cr_assert_float_eq(t.points[2].prop_rev_s, 80.0 / 60, 1e-12);
    cr_assert_float_eq(t.points[3].fuel_kg, 5500.5, 1e-9);
    cr_assert(t.has_power && t.has_fuel && t.has_stw);
    zm_track_free(&t);
    cr_assert_eq(read_track(FIX "line.geojson", 0, &t, &p, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 4, "the crossing once: %d points", t.npoints);
    cr_assert_eq(t.points[1].t_s - t.points[0].t_s, 8 * 3600.0);
    cr_assert(!t.points[1].gap_before);
    cr_assert_eq(t.points[2].lon_deg, 180.0);
    cr_assert_eq(t.points[3].lon_deg, -179.0);
    zm_track_free(&t);
    const struct {
        const char *text, *want;
    } bad[] = {
        {"{\"type\": \"Feature\", \"geometry\": {\"type\": \"LineString\",\n"
         "\"coordinates\": [[1, 2], [1, 3]]}, \"properties\": {}}",
         "without times"},
        {"{\"type\": \"Feature\", \"geometry\": {\"type\": \"LineString\",\n"
         "\"coordinates\": [[1, 2], [1, 3]]}, \"properties\": {\"coordTimes\": "
         "[\"2026-01-12T00:00Z\"]}}",
         "2 positions but 1 times"},
        {"{\"type\": \"FeatureCollection\",\n\"features\": [1, }", ":2: JSON: "},
        {"{\"type\": \"FeatureCollection\", \"features\": []}", "no track"},
        {"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[", "nested"},
        {"{\"type\": \"Topology\"}", "not a GeoJSON"},
    };
    const char *path = "/tmp/zm-track-bad.geojson";
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        FILE *f = fopen(path, "w");
        cr_assert(f);
        fputs(bad[k].text, f);
        fclose(f);
        cr_assert_lt(read_track(path, 0, &t, &p, &err), 0, "case %zu", k);
        cr_assert(strstr(err.msg, bad[k].want) && strstr(err.msg, "zm-track-bad.geojson"),
                  "case %zu: %s", k, err.msg);
    }
    remove(path);
}

Test(track, file_errors)
{
    zm_track t;
    zm_error err = {0};
    zm_track_problem p;
    cr_assert_eq(read_track("/nonexistent/x.csv", 0, &t, &p, &err), ZM_EIO);
    cr_assert(strstr(err.msg, "/nonexistent/x.csv"), "%s", err.msg);
    cr_assert_eq(read_track(FIX "README.md", 0, &t, &p, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "unknown track format"), "%s", err.msg);
    /* a GPX file that is not GPX, an RTZ route without a schedule */
    const char *path = "/tmp/zm-track-bad.rtz";
    FILE *f = fopen(path, "w");
    cr_assert(f);
    fputs("<route><waypoints><waypoint id=\"1\"><position lat=\"1\" lon=\"2\"/></waypoint>"
          "</waypoints></route>",
          f);
    fclose(f);
    cr_assert_eq(read_track(path, 0, &t, &p, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "schedule"), "%s", err.msg);
    f = fopen(path, "w");
    fputs("<route><waypoints><waypoint id=\"1\"><position lat=\"1\" lon=\"2\"/>\n"
          "<broken attr=1/></waypoint></waypoints></route>",
          f);
    fclose(f);
    cr_assert_eq(read_track(path, 0, &t, &p, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "zm-track-bad.rtz:2:") && strstr(err.msg, "attribute"), "%s",
              err.msg);
    remove(path);
    /* a quantity twice: an error naming the column; skip_bad keeps the first */
    path = "/tmp/zm-track-twice.csv";
    f = fopen(path, "w");
    fputs("time,lat,lon,stw_kn,stw_mps\n2026-01-12T00:00Z,53,-20,,\n"
          "2026-01-12T01:00Z,53,-19.6,12,99\n",
          f);
    fclose(f);
    cr_assert_eq(read_track(path, 0, &t, &p, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "zm-track-twice.csv:1: column 5 'stw_mps'"), "%s", err.msg);
    cr_assert_eq(read_track(path, 1, &t, &p, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.nnotes, 1);
    cr_assert_float_eq(t.points[1].stw_mps, 12 * KNOT, 1e-9);
    zm_track_free(&t);
    remove(path);
    /* one valid point is not a track */
    path = "/tmp/zm-track-short.csv";
    f = fopen(path, "w");
    fputs("time,lat,lon\n2026-01-12T00:00Z,53,-20\n2026-01-12T00:00Z,53,-20\n", f);
    fclose(f);
    cr_assert_eq(read_track(path, 1, &t, &p, &err), ZM_EINVAL);
    cr_assert_eq(p, ZM_TRACK_TOO_SHORT);
    cr_assert(strstr(err.msg, "1 valid point"), "%s", err.msg);
    remove(path);
}

/* Mutated files never crash the readers (run under ASan by make check):
 * bytes replaced, deleted or duplicated at random (a fixed-seed LCG), each
 * read strict and with skip_bad; a success has finite times and positions
 * in increasing order. */
Test(track, mutated_files_never_crash, .timeout = 60)
{
    const char *files[] = {"good.csv",  "cumulative.csv", "track.gpx",
                           "route.rtz", "route.geojson",  "line.geojson"};
    const char alphabet[] = "0123456789.,-:TZ<>/=\"' \n#_etaxlon";
    unsigned long long s = 2385;
    for (size_t fi = 0; fi < sizeof files / sizeof files[0]; fi++) {
        char src[512];
        snprintf(src, sizeof src, FIX "%s", files[fi]);
        FILE *f = fopen(src, "rb");
        cr_assert(f);
        char orig[8192];
        size_t n = fread(orig, 1, sizeof orig, f);
        fclose(f);
        const char *ext = strrchr(files[fi], '.');
        char dst[64];
        snprintf(dst, sizeof dst, "/tmp/zm-track-fuzz%s", ext);
        for (int k = 0; k < 150; k++) {
            char buf[8400];
            memcpy(buf, orig, n);
            size_t m = n;
            int edits = 1 + k % 4;
            for (int e = 0; e < edits; e++) {
                s = s * 6364136223846793005ULL + 1442695040888963407ULL;
                size_t at = (size_t)(s >> 33) % m;
                int op = (int)((s >> 20) % 3);
                char c = alphabet[(s >> 8) % (sizeof alphabet - 1)];
                if (op == 0)
                    buf[at] = c;
                else if (op == 1 && m > 1) {
                    memmove(buf + at, buf + at + 1, m - at - 1);
                    m--;
                } else if (m < sizeof buf - 1) {
                    memmove(buf + at + 1, buf + at, m - at);
                    buf[at] = c;
                    m++;
                }
            }
            f = fopen(dst, "wb");
            cr_assert(f);
            fwrite(buf, 1, m, f);
            fclose(f);
            for (int skip = 0; skip < 2; skip++) {
                zm_track t;
                zm_error err = {0};
                int rc = read_track(dst, skip, &t, NULL, &err);
                cr_assert(rc <= 0);
                if (rc) {
                    cr_assert(err.msg[0], "error without a message");
                    continue;
                }
                for (int i = 0; i < t.npoints; i++) {
                    cr_assert(isfinite(t.points[i].t_s) && fabs(t.points[i].lat_deg) <= 90);
                    if (i)
                        cr_assert(t.points[i].t_s > t.points[i - 1].t_s);
                }
                zm_track_free(&t);
            }
        }
        remove(dst);
    }
}

/* A track written to a temporary file (name in path). */
static void write_tmp(char *path, const char *suffix, const char *text)
{
    snprintf(path, 64, "/tmp/zm-track-XXXXXX%s", suffix);
    int fd = mkstemps(path, (int)strlen(suffix));
    cr_assert(fd >= 0);
    FILE *f = fdopen(fd, "w");
    cr_assert(f);
    fputs(text, f);
    fclose(f);
}

/* Issue 14: a truncated GPX (a download cut short) or one closing the
 * wrong element is a syntax error naming the file and line, not a short
 * track; with skip_bad, a note says so. */
Test(track, truncated_or_misnested_xml_is_refused)
{
    const char *head = "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\">\n<trk><trkseg>\n"
                       "<trkpt lat=\"53\" lon=\"-20\"><time>2026-01-12T00:00:00Z</time></trkpt>\n"
                       "<trkpt lat=\"53\" lon=\"-19.6\"><time>2026-01-12T01:00:00Z</time></trkpt>\n";
    const struct {
        const char *tail, *what;
        int line;
    } cases[] = {
        {"<trkpt lat=\"53\" lon=\"-19.2\"><time>2026-01-12T02:0", "ends inside <time>", 6},
        {"<trkpt lat=\"53\" lon=\"-19.2\"><time>2026-01-12T02:00:00Z</time></trkpt>\n",
         "ends inside <trkseg> (opened on line 3)", 7},
        {"</trk></trkseg></gpx>\n", "end tag </trk> where <trkseg> of line 3 is open", 6},
        {"</trkseg></trk></gpx>\n</gpx>\n", "end tag </gpx> without its start tag", 7},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char text[1024], path[64], where[96];
        snprintf(text, sizeof text, "%s%s", head, cases[k].tail);
        write_tmp(path, ".gpx", text);
        snprintf(where, sizeof where, "%s:%d: ", path, cases[k].line);
        zm_track t;
        zm_error err = {0};
        zm_track_problem p = ZM_TRACK_OK;
        int rc = read_track(path, 0, &t, &p, &err);
        cr_expect_eq(rc, ZM_EPARSE, "case %zu: rc %d (%s)", k, rc, err.msg);
        cr_expect_eq(p, ZM_TRACK_SYNTAX, "case %zu", k);
        cr_expect(strstr(err.msg, where) && strstr(err.msg, cases[k].what), "case %zu: '%s'", k,
                  err.msg);
        cr_assert_eq(read_track(path, 1, &t, &p, &err), ZM_OK, "case %zu: %s", k, err.msg);
        cr_expect_eq(t.nnotes, 1, "case %zu: %d notes", k, t.nnotes);
        if (t.nnotes)
            cr_expect(strstr(t.notes[0].text, cases[k].what), "case %zu: note '%s'", k,
                      t.notes[0].text);
        zm_track_free(&t);
        remove(path);
    }
    /* the complete file reads */
    char text[1024], path[64];
    snprintf(text, sizeof text, "%s</trkseg></trk></gpx>\n", head);
    write_tmp(path, ".gpx", text);
    zm_track t;
    zm_error err = {0};
    cr_assert_eq(read_track(path, 0, &t, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t.npoints, 2);
    zm_track_free(&t);
    remove(path);
}

/* Issue 14: an RTZ waypoint left (etd) before it was reached (eta). */
Test(track, rtz_etd_before_eta_is_refused)
{
    const char *text =
        "<?xml version=\"1.0\"?>\n<route version=\"1.2\"><waypoints>\n"
        "<waypoint id=\"1\"><position lat=\"53\" lon=\"-20\"/></waypoint>\n"
        "<waypoint id=\"7\"><position lat=\"53\" lon=\"-19.3\"/></waypoint>\n"
        "<waypoint id=\"3\"><position lat=\"53\" lon=\"-18.6\"/></waypoint>\n"
        "</waypoints><schedules><schedule id=\"1\"><calculated>\n"
        "<scheduleElement waypointId=\"1\" etd=\"2026-01-12T00:00:00Z\"/>\n"
        "<scheduleElement waypointId=\"7\" eta=\"2026-01-12T03:00:00Z\" "
        "etd=\"2026-01-12T02:00:00Z\"/>\n"
        "<scheduleElement waypointId=\"3\" eta=\"2026-01-12T05:00:00Z\"/>\n"
        "</calculated></schedule></schedules></route>\n";
    char path[64], where[96];
    write_tmp(path, ".rtz", text);
    snprintf(where, sizeof where, "%s:8: ", path);
    zm_track t;
    zm_error err = {0};
    zm_track_problem p = ZM_TRACK_OK;
    cr_assert_eq(read_track(path, 0, &t, &p, &err), ZM_ERANGE, "%s", err.msg);
    cr_assert_eq(p, ZM_TRACK_UNORDERED_TIME);
    cr_assert(strstr(err.msg, where) &&
                  strstr(err.msg, "waypoint 7: etd 2026-01-12T02:00:00Z is before its eta "
                                  "2026-01-12T03:00:00Z (1.00 h)"),
              "%s", err.msg);
    remove(path);
}

/* Issue 14: numbers are plain decimals in every track format: no
 * hexadecimal, inf or nan where a position or power is read. */
Test(track, numbers_are_plain_decimals)
{
    const struct {
        const char *suffix, *text, *what;
    } cases[] = {
        {".csv", "time,lat,lon\n2026-01-12T00:00Z,53,-20\n2026-01-12T01:00Z,0x35,-19.6\n",
         "column 2 'lat': '0x35' is not a number"},
        {".csv", "time,lat,lon\n2026-01-12T00:00Z,53,-20\n2026-01-12T01:00Z,53,nan\n",
         "column 3 'lon': 'nan' is not a number"},
        {".gpx",
         "<gpx><trk><trkseg>\n<trkpt lat=\"53\" lon=\"-20\"><time>2026-01-12T00:00:00Z</time>"
         "</trkpt>\n<trkpt lat=\"0x35\" lon=\"-19\"><time>2026-01-12T01:00:00Z</time></trkpt>\n"
         "</trkseg></trk></gpx>\n",
         "<trkpt> lat '0x35' is not a number"},
        {".gpx",
         "<gpx><trk><trkseg>\n<trkpt lat=\"53\" lon=\"-20\"><time>2026-01-12T00:00:00Z</time>"
         "</trkpt>\n<trkpt lat=\"53\" lon=\"INF\"><time>2026-01-12T01:00:00Z</time></trkpt>\n"
         "</trkseg></trk></gpx>\n",
         "<trkpt> lon 'INF' is not a number"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char path[64];
        write_tmp(path, cases[k].suffix, cases[k].text);
        zm_track t;
        zm_error err = {0};
        int rc = read_track(path, 0, &t, NULL, &err);
        cr_expect_eq(rc, ZM_EPARSE, "case %zu: rc %d (%s)", k, rc, err.msg);
        cr_expect(strstr(err.msg, cases[k].what), "case %zu: '%s'", k, err.msg);
        remove(path);
    }
}
