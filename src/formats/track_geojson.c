/* Sailed track from GeoJSON (RFC 7946). Accepted, in this order:
 * - zermelo's own route file (zm_route_write_geojson): its waypoint Points
 *   (a "waypoint" property), each with "time" (departure from it; the
 *   arrival for the last), "wait_h" and "wait_fuel_kg" where the ship waits
 *   there, and the leg leaving it (stw_kn, sog_kn, heading_deg, rpm,
 *   power_kw, fuel_kg), moved to the point the leg arrives at, as the
 *   route CSV is read;
 * - a LineString or MultiLineString Feature with the
 *   times of its positions in properties "coordTimes" (togeojson's
 *   convention; nested per line for a MultiLineString) or "times", a
 *   position repeated at a later time a stay;
 * - Point Features with a "time" property, in file order.
 * Times are ISO 8601; positions [lon, lat] (a third number, elevation, is
 * ignored). A small parser: objects, arrays, strings (escapes decoded,
 * non-ASCII kept as bytes), numbers, true, false, null; nesting limited.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


#include "track_internal.h"

#define MAX_DEPTH 64

typedef enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ } jtype;

typedef struct jv jv;
struct jv {
    jtype type;
    int line;
    double num;
    char *str;  /* J_STR */
    int n;      /* J_ARR, J_OBJ: members */
    char **key; /* J_OBJ */
    jv **item;
};

typedef struct jparser {
    const char *p;
    int line;
    char why[160];
} jparser;

static void jv_free(jv *v)
{
    if (!v)
        return;
    for (int k = 0; k < v->n; k++) {
        jv_free(v->item[k]);
        if (v->key)
            free(v->key[k]);
    }
    free(v->item);
    free(v->key);
    free(v->str);
    free(v);
}

static void skip_ws(jparser *j)
{
    while (*j->p == ' ' || *j->p == '\t' || *j->p == '\r' || *j->p == '\n')
        j->line += *j->p++ == '\n';
}

static int fail(jparser *j, const char *why)
{
    snprintf(j->why, sizeof j->why, "%s", why);
    return -1;
}

/* A string at j->p (the opening quote) into a new buffer. */
static char *parse_string(jparser *j)
{
    const char *s = ++j->p;
    size_t cap = 16, w = 0;
    char *out = malloc(cap);
    if (!out) {
        fail(j, "out of memory");
        return NULL;
    }
    for (;;) {
        char c = *s++;
        if (c == '\0' || c == '\n') {
            free(out);
            fail(j, "unterminated string");
            return NULL;
        }
        if (c == '"')
            break;
        if ((unsigned char)c < 0x20) {
            free(out);
            fail(j, "control character in a string");
            return NULL;
        }
        if (c == '\\') {
            char e = *s++;
            switch (e) {
            case '"': case '\\': case '/': c = e; break;
            case 'b': c = '\b'; break;
            case 'f': c = '\f'; break;
            case 'n': c = '\n'; break;
            case 'r': c = '\r'; break;
            case 't': c = '\t'; break;
            case 'u': {
                int cp = 0;
                for (int k = 0; k < 4; k++, s++) {
                    char h = *s;
                    int d = h >= '0' && h <= '9'   ? h - '0'
                            : h >= 'a' && h <= 'f' ? h - 'a' + 10
                            : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                   : -1;
                    if (d < 0) {
                        free(out);
                        fail(j, "bad \\u escape in a string");
                        return NULL;
                    }
                    cp = 16 * cp + d;
                }
                /* non-ASCII: never a number or a time we read */
                c = cp > 0 && cp < 0x80 ? (char)cp : '?';
                break;
            }
            default:
                free(out);
                fail(j, "bad escape in a string");
                return NULL;
            }
        }
        if (w + 1 >= cap) {
            char *n = realloc(out, cap *= 2);
            if (!n) {
                free(out);
                fail(j, "out of memory");
                return NULL;
            }
            out = n;
        }
        out[w++] = c;
    }
    out[w] = '\0';
    j->p = s;
    return out;
}

static jv *parse_value(jparser *j, int depth);

static int add_member(jparser *j, jv *v, char *key, jv *item)
{
    if ((v->n & (v->n - 1)) == 0 || v->n == 0) { /* grow at powers of two */
        size_t cap = v->n ? 2 * (size_t)v->n : 4;
        jv **ni = realloc(v->item, cap * sizeof *ni);
        if (!ni)
            return fail(j, "out of memory");
        v->item = ni;
        if (v->type == J_OBJ) {
            char **nk = realloc(v->key, cap * sizeof *nk);
            if (!nk)
                return fail(j, "out of memory");
            v->key = nk;
        }
    }
    v->item[v->n] = item;
    if (v->type == J_OBJ)
        v->key[v->n] = key;
    v->n++;
    return 0;
}

static jv *parse_value(jparser *j, int depth)
{
    skip_ws(j);
    if (depth > MAX_DEPTH) {
        fail(j, "nested more than 64 deep");
        return NULL;
    }
    jv *v = calloc(1, sizeof *v);
    if (!v) {
        fail(j, "out of memory");
        return NULL;
    }
    v->line = j->line;
    char c = *j->p;
    if (c == '{' || c == '[') {
        char close = c == '{' ? '}' : ']';
        v->type = c == '{' ? J_OBJ : J_ARR;
        j->p++;
        skip_ws(j);
        if (*j->p == close) {
            j->p++;
            return v;
        }
        for (;;) {
            char *key = NULL;
            skip_ws(j);
            if (v->type == J_OBJ) {
                if (*j->p != '"') {
                    fail(j, "expected a member name");
                    goto bad;
                }
                if (!(key = parse_string(j)))
                    goto bad;
                skip_ws(j);
                if (*j->p != ':') {
                    free(key);
                    fail(j, "expected ':'");
                    goto bad;
                }
                j->p++;
            }
            jv *item = parse_value(j, depth + 1);
            if (!item || add_member(j, v, key, item)) {
                free(key);
                jv_free(item);
                goto bad;
            }
            skip_ws(j);
            if (*j->p == ',') {
                j->p++;
                continue;
            }
            if (*j->p == close) {
                j->p++;
                return v;
            }
            fail(j, v->type == J_OBJ ? "expected ',' or '}'" : "expected ',' or ']'");
            goto bad;
        }
    }
    if (c == '"') {
        v->type = J_STR;
        if (!(v->str = parse_string(j)))
            goto bad;
        return v;
    }
    if (strncmp(j->p, "true", 4) == 0 || strncmp(j->p, "false", 5) == 0) {
        v->type = J_BOOL;
        v->num = c == 't';
        j->p += c == 't' ? 4 : 5;
        return v;
    }
    if (strncmp(j->p, "null", 4) == 0) {
        v->type = J_NULL;
        j->p += 4;
        return v;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
        char *end;
        errno = 0;
        v->type = J_NUM;
        v->num = strtod(j->p, &end);
        if (end == j->p || errno == ERANGE || !isfinite(v->num)) {
            fail(j, "bad number");
            goto bad;
        }
        j->p = end;
        return v;
    }
    fail(j, c ? "unexpected character" : "unexpected end of the file");
bad:
    jv_free(v);
    return NULL;
}

static const jv *get(const jv *o, const char *key)
{
    if (!o || o->type != J_OBJ)
        return NULL;
    for (int k = 0; k < o->n; k++)
        if (strcmp(o->key[k], key) == 0)
            return o->item[k];
    return NULL;
}

static int is_str(const jv *v, const char *s)
{
    return v && v->type == J_STR && strcmp(v->str, s) == 0;
}

/* A number property in SI (NaN where absent or null). -1 with a problem
 * noted/raised when it is there but not a number. */
static int num_prop(track_builder *b, const jv *props, const char *key, double to_si, double *out)
{
    const jv *v = get(props, key);
    *out = NAN;
    if (!v || v->type == J_NULL)
        return 0;
    if (v->type != J_NUM) {
        int rc = tb_problem(b, ZM_TRACK_SYNTAX, v->line, "property '%s' is not a number", key);
        return rc ? rc : 1;
    }
    *out = v->num * to_si;
    return 0;
}

/* [lon, lat] of a position; 0 if it is one. */
static int position(const jv *c, double *lat, double *lon)
{
    if (!c || c->type != J_ARR || c->n < 2 || c->item[0]->type != J_NUM ||
        c->item[1]->type != J_NUM)
        return -1;
    *lon = c->item[0]->num;
    *lat = c->item[1]->num;
    return 0;
}

static int time_of(track_builder *b, const jv *t, const char *what, double *out)
{
    char why[300];
    if (!t || t->type != J_STR)
        return tb_problem(b, ZM_TRACK_SYNTAX, t ? t->line : 0, "%s: no time (an ISO 8601 string)",
                          what);
    if (zm_iso_time_parse(t->str, out, why, sizeof why))
        return tb_problem(b, ZM_TRACK_SYNTAX, t->line, "%s: %s", what, why);
    return 0;
}

/* zermelo's route: its waypoint Points, with the leg leaving each moved to
 * the next (as the route CSV). */
static int read_route_points(track_builder *b, const jv *features)
{
    zm_track_point held;
    tb_point_init(&held, 0);
    for (int k = 0; k < features->n; k++) {
        const jv *f = features->item[k], *g = get(f, "geometry"), *pr = get(f, "properties");
        if (!is_str(get(g, "type"), "Point") || !get(pr, "waypoint"))
            continue;
        int line = f->line, rc;
        zm_track_point p;
        tb_point_init(&p, line);
        if (position(get(g, "coordinates"), &p.lat_deg, &p.lon_deg)) {
            if ((rc = tb_problem(b, ZM_TRACK_SYNTAX, line, "waypoint without [lon, lat]")))
                return rc;
            continue;
        }
        double t = NAN, wait_h, wait_fuel, v[6];
        if ((rc = time_of(b, get(pr, "time"), "waypoint", &t)))
            return rc;
        if (!isfinite(t)) {
            continue;
        }
        static const struct {
            const char *key;
            double to_si;
        } m[6] = {{"stw_kn", ZM_KNOT_MPS},     {"sog_kn", ZM_KNOT_MPS},     {"heading_deg", M_PI / 180},
                  {"rpm", 1.0 / 60},    {"power_kw", 1e3},    {"fuel_kg", 1}};
        int bad = 0;
        for (int i = 0; i < 6 && !bad; i++)
            if ((rc = num_prop(b, pr, m[i].key, m[i].to_si, &v[i])) < 0)
                return rc;
            else
                bad = rc;
        if (!bad && (rc = num_prop(b, pr, "wait_h", 3600, &wait_h)) != 0) {
            if (rc < 0)
                return rc;
            bad = 1;
        }
        if (!bad && (rc = num_prop(b, pr, "wait_fuel_kg", 1, &wait_fuel)) != 0) {
            if (rc < 0)
                return rc;
            bad = 1;
        }
        if (bad)
            continue;
        double wait_s = isnan(wait_h) ? 0 : wait_h;
        if (!(wait_s >= 0 && wait_s <= 1e4 * 3600)) {
            if ((rc = tb_problem(b, ZM_TRACK_OUT_OF_RANGE, line, "wait of %g h outside 0..10000 h",
                                 wait_s / 3600)))
                return rc;
            continue;
        }
        p.t_s = t - wait_s;
        p.stw_mps = held.stw_mps;
        p.sog_mps = held.sog_mps;
        p.heading_rad = held.heading_rad;
        p.prop_rev_s = held.prop_rev_s;
        p.power_w = held.power_w;
        p.fuel_kg = held.fuel_kg;
        held.stw_mps = v[0];
        held.sog_mps = v[1];
        held.heading_rad = v[2];
        held.prop_rev_s = v[3];
        held.power_w = v[4];
        held.fuel_kg = v[5];
        int np = b->t->npoints;
        if ((rc = tb_add(b, &p)))
            return rc;
        if (wait_s > 0 && b->t->npoints > np) {
            zm_track_point q;
            tb_point_init(&q, line);
            q.lat_deg = p.lat_deg;
            q.lon_deg = p.lon_deg;
            q.t_s = t;
            q.stw_mps = q.sog_mps = 0;
            q.fuel_kg = wait_fuel;
            if ((rc = tb_add_stay(b, &q)))
                return rc;
        }
    }
    return ZM_OK;
}

/* One line's positions with their times. A position repeating the last
 * one's time and latitude 360 deg away (the antimeridian split of RFC 7946
 * 3.1.9) is the same point: skipped; one repeating its position at a later
 * time is a stay. */
static int read_line(track_builder *b, const jv *coords, const jv *times, double *last_t,
                     double *last_lat)
{
    if (!coords || coords->type != J_ARR || !times || times->type != J_ARR)
        return tb_problem(b, ZM_TRACK_SYNTAX, coords ? coords->line : 0,
                          "coordinates and their times are not arrays");
    if (coords->n != times->n)
        return tb_problem(b, ZM_TRACK_SYNTAX, coords->line,
                          "%d positions but %d times (coordTimes must align with the "
                          "coordinates)",
                          coords->n, times->n);
    for (int k = 0; k < coords->n; k++) {
        zm_track_point p;
        int rc;
        tb_point_init(&p, coords->item[k]->line);
        if (position(coords->item[k], &p.lat_deg, &p.lon_deg)) {
            if ((rc = tb_problem(b, ZM_TRACK_SYNTAX, p.line, "position %d is not [lon, lat]",
                                 k + 1)))
                return rc;
            continue;
        }
        if ((rc = time_of(b, times->item[k], "coordTimes", &p.t_s)))
            return rc;
        if (!isfinite(p.t_s))
            continue;
        if (p.t_s == *last_t && p.lat_deg == *last_lat)
            continue;
        /* the same position again later: the ship stayed there (a wait in
         * zermelo's route track), not a gap in the reports */
        int np = b->t->npoints;
        const zm_track_point *q = np ? &b->t->points[np - 1] : NULL;
        int stay = q && q->lat_deg == p.lat_deg && q->lon_deg == p.lon_deg;
        if (stay)
            p.sog_mps = p.stw_mps = 0;
        if ((rc = stay ? tb_add_stay(b, &p) : tb_add(b, &p)))
            return rc;
        *last_t = p.t_s;
        *last_lat = p.lat_deg;
    }
    return ZM_OK;
}

static int read_linestring(track_builder *b, const jv *g, const jv *props)
{
    const jv *times = get(props, "coordTimes");
    if (!times)
        times = get(props, "times");
    if (!times)
        return tb_problem(b, ZM_TRACK_MISSING_COLUMN, g->line,
                          "a LineString without times (properties \"coordTimes\" or \"times\", "
                          "one ISO 8601 time per position)");
    const jv *c = get(g, "coordinates");
    double last_t = NAN, last_lat = NAN;
    if (is_str(get(g, "type"), "LineString"))
        return read_line(b, c, times, &last_t, &last_lat);
    if (!c || c->type != J_ARR || times->type != J_ARR || c->n != times->n)
        return tb_problem(b, ZM_TRACK_SYNTAX, g->line,
                          "MultiLineString: coordTimes must hold one array per line");
    for (int k = 0; k < c->n; k++) {
        int rc = read_line(b, c->item[k], times->item[k], &last_t, &last_lat);
        if (rc)
            return rc;
    }
    return ZM_OK;
}

int zm_track_read_geojson(const char *text, track_builder *b)
{
    jparser j = {text, 1, ""};
    jv *root = parse_value(&j, 0);
    if (root) {
        skip_ws(&j);
        if (*j.p) {
            fail(&j, "text after the JSON value");
            jv_free(root);
            root = NULL;
        }
    }
    if (!root)
        return tb_fatal(b, ZM_TRACK_SYNTAX, j.line, "JSON: %s", j.why);
    int rc = ZM_OK;
    const jv *type = get(root, "type");
    const jv *features = get(root, "features");
    if (is_str(type, "FeatureCollection") && features && features->type == J_ARR) {
        int route = 0, points = 0;
        const jv *line = NULL, *line_props = NULL;
        for (int k = 0; k < features->n; k++) {
            const jv *f = features->item[k], *g = get(f, "geometry"), *pr = get(f, "properties");
            const jv *gt = get(g, "type");
            if (is_str(gt, "Point") && get(pr, "waypoint"))
                route = 1;
            else if (is_str(gt, "Point") && get(pr, "time"))
                points = 1;
            else if (!line && (is_str(gt, "LineString") || is_str(gt, "MultiLineString"))) {
                line = g;
                line_props = pr;
            }
        }
        if (route)
            rc = read_route_points(b, features);
        else if (line)
            rc = read_linestring(b, line, line_props);
        else if (points) {
            for (int k = 0; k < features->n && !rc; k++) {
                const jv *f = features->item[k], *g = get(f, "geometry"), *pr = get(f, "properties");
                if (!is_str(get(g, "type"), "Point"))
                    continue;
                zm_track_point p;
                tb_point_init(&p, f->line);
                if (position(get(g, "coordinates"), &p.lat_deg, &p.lon_deg)) {
                    rc = tb_problem(b, ZM_TRACK_SYNTAX, f->line, "Point without [lon, lat]");
                    continue;
                }
                if ((rc = time_of(b, get(pr, "time"), "Point", &p.t_s)) || !isfinite(p.t_s))
                    continue;
                rc = tb_add(b, &p);
            }
        } else
            rc = tb_problem(b, ZM_TRACK_MISSING_COLUMN, root->line,
                            "no track in the FeatureCollection (a LineString with coordTimes, "
                            "or Points with a time)");
    } else if (is_str(type, "LineString") || is_str(type, "MultiLineString")) {
        rc = tb_problem(b, ZM_TRACK_MISSING_COLUMN, root->line,
                        "a bare %s has no times: use a Feature with properties "
                        "\"coordTimes\"",
                        type->str);
    } else if (is_str(type, "Feature")) {
        const jv *g = get(root, "geometry");
        if (is_str(get(g, "type"), "LineString") || is_str(get(g, "type"), "MultiLineString"))
            rc = read_linestring(b, g, get(root, "properties"));
        else
            rc = tb_problem(b, ZM_TRACK_MISSING_COLUMN, root->line,
                            "a Feature without a LineString or MultiLineString geometry");
    } else
        rc = tb_problem(b, ZM_TRACK_MISSING_COLUMN, root->line,
                        "not a GeoJSON FeatureCollection or Feature");
    jv_free(root);
    return rc;
}
