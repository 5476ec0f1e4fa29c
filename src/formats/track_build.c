/* Sailed tracks: the builder every track reader hands its points to (the
 * checks every format shares: ranges, time order, gaps), with skip_bad
 * notes that name each line left out, and the removal of a point found bad
 * after reading. The entry point is track.c, the formats track_csv.c,
 * track_xml.c and track_geojson.c.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "track_internal.h"

const char *zm_track_problem_name(zm_track_problem p)
{
    switch (p) {
    case ZM_TRACK_OK: return "ok";
    case ZM_TRACK_SYNTAX: return "syntax";
    case ZM_TRACK_UNKNOWN_COLUMN: return "unknown column";
    case ZM_TRACK_MISSING_COLUMN: return "missing column";
    case ZM_TRACK_OUT_OF_RANGE: return "out of range";
    case ZM_TRACK_DUPLICATE_TIME: return "duplicate time";
    case ZM_TRACK_UNORDERED_TIME: return "unordered time";
    case ZM_TRACK_GAP: return "gap";
    case ZM_TRACK_ON_LAND: return "on land";
    case ZM_TRACK_OUTSIDE_HINDCAST: return "outside the hindcast";
    case ZM_TRACK_TOO_SHORT: return "too short";
    }
    return "unknown";
}

static int problem_code(zm_track_problem p)
{
    switch (p) {
    case ZM_TRACK_SYNTAX:
    case ZM_TRACK_UNKNOWN_COLUMN:
    case ZM_TRACK_MISSING_COLUMN: return ZM_EPARSE;
    case ZM_TRACK_TOO_SHORT: return ZM_EINVAL;
    default: return ZM_ERANGE;
    }
}

/* Copies s into out (size n), cut where it does not fit. */
static void copy_cut(char *out, size_t n, const char *s)
{
    size_t k = strlen(s);
    if (k >= n)
        k = n - 1;
    memcpy(out, s, k);
    out[k] = '\0';
}

static void add_note(zm_track *t, zm_track_problem p, int line, const char *text)
{
    if (t->nnotes >= ZM_TRACK_MAX_NOTES) {
        t->notes_dropped++;
        return;
    }
    zm_track_note *n = &t->notes[t->nnotes++];
    n->problem = p;
    n->line = line;
    copy_cut(n->text, sizeof n->text, text);
}

static int problem_v(track_builder *b, int fatal, zm_track_problem p, int line, const char *fmt,
                     va_list ap) __attribute__((format(printf, 5, 0)));

int tb_problem(track_builder *b, zm_track_problem p, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = problem_v(b, 0, p, line, fmt, ap);
    va_end(ap);
    return rc;
}

int tb_fatal(track_builder *b, zm_track_problem p, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = problem_v(b, 1, p, line, fmt, ap);
    va_end(ap);
    return rc;
}

static int problem_v(track_builder *b, int fatal, zm_track_problem p, int line, const char *fmt,
                     va_list ap)
{
    char msg[400];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (!fatal && b->o->skip_bad && p != ZM_TRACK_MISSING_COLUMN && p != ZM_TRACK_TOO_SHORT) {
        char note[720];
        if (line > 0)
            snprintf(note, sizeof note, "%s:%d: %s", b->t->path, line, msg);
        else
            snprintf(note, sizeof note, "%s: %s", b->t->path, msg);
        add_note(b->t, p, line, note);
        return ZM_OK;
    }
    if (b->problem)
        *b->problem = p;
    if (line > 0)
        return zm_error_set(b->err, problem_code(p), "%s:%d: %s", b->t->path, line, msg);
    return zm_error_set(b->err, problem_code(p), "%s: %s", b->t->path, msg);
}

void tb_point_init(zm_track_point *p, int line)
{
    memset(p, 0, sizeof *p);
    p->t_s = p->lat_deg = p->lon_deg = NAN;
    p->stw_mps = p->sog_mps = p->heading_rad = NAN;
    p->prop_rev_s = p->power_w = p->fuel_kg = NAN;
    p->line = line;
}

/* Measurements that cannot be negative; NaN is "not reported". */
static int bad_measure(double v) { return !isnan(v) && !(v >= 0 && isfinite(v)); }

int tb_add(track_builder *b, const zm_track_point *p0)
{
    zm_track *t = b->t;
    zm_track_point p = *p0;
    int line = p.line;
    if (!isfinite(p.t_s))
        return tb_problem(b, ZM_TRACK_SYNTAX, line, "no time");
    if (!(fabs(p.lat_deg) <= 90))
        return tb_problem(b, ZM_TRACK_OUT_OF_RANGE, line,
                          "latitude %g outside -90..90 degrees", p.lat_deg);
    if (!(p.lon_deg >= -180 && p.lon_deg <= 360))
        return tb_problem(b, ZM_TRACK_OUT_OF_RANGE, line,
                          "longitude %g outside -180..360 degrees", p.lon_deg);
    const struct {
        const char *name;
        double v;
    } m[] = {{"speed through water", p.stw_mps}, {"speed over ground", p.sog_mps},
             {"rpm", p.prop_rev_s},              {"power", p.power_w},
             {"fuel", p.fuel_kg}};
    for (size_t k = 0; k < sizeof m / sizeof m[0]; k++)
        if (bad_measure(m[k].v))
            return tb_problem(b, ZM_TRACK_OUT_OF_RANGE, line, "%s must be >= 0, got %g",
                              m[k].name, m[k].v);
    if (p.stw_mps > 40 || p.sog_mps > 40)
        return tb_problem(b, ZM_TRACK_OUT_OF_RANGE, line,
                          "speed above 40 m/s (78 kn) is not a ship's");
    if (t->npoints > 0) {
        const zm_track_point *q = &t->points[t->npoints - 1];
        if (p.t_s == q->t_s)
            return tb_problem(b, ZM_TRACK_DUPLICATE_TIME, line,
                              "the same time as line %d (duplicate point)", q->line);
        if (p.t_s < q->t_s)
            return tb_problem(b, ZM_TRACK_UNORDERED_TIME, line,
                              "time %.0f s before that of line %d (times must increase)",
                              q->t_s - p.t_s, q->line);
        int stay = b->stay && p.lat_deg == q->lat_deg && p.lon_deg == q->lon_deg;
        if (p.t_s - q->t_s > b->max_gap_s && !stay) {
            int rc = tb_problem(b, ZM_TRACK_GAP, line,
                                "%.1f h after line %d, more than the %.1f h allowed; the leg "
                                "between them is not audited",
                                (p.t_s - q->t_s) / 3600, q->line, b->max_gap_s / 3600);
            if (rc)
                return rc;
            p.gap_before = 1;
        }
    }
    /* fuel: a counter is differenced; per-leg fuel of dropped points is
     * carried to the next accepted one */
    if (b->fuel_cumulative) {
        double c = p.fuel_kg;
        if (!isnan(c) && !isnan(b->last_counter_kg) && c < b->last_counter_kg)
            return tb_problem(b, ZM_TRACK_OUT_OF_RANGE, line,
                              "cumulative fuel %.3f t below the previous %.3f t", c / 1e3,
                              b->last_counter_kg / 1e3);
        p.fuel_kg = isnan(c) || isnan(b->last_counter_kg) ? (double)NAN : c - b->last_counter_kg;
        if (!isnan(c))
            b->last_counter_kg = c;
    }
    if (t->npoints == 0)
        p.fuel_kg = NAN;
    if (t->npoints == b->cap) {
        int cap = b->cap ? 2 * b->cap : 64;
        zm_track_point *np = realloc(t->points, (size_t)cap * sizeof *np);
        if (!np)
            return zm_error_set(b->err, ZM_ENOMEM, "%s: out of memory", t->path);
        t->points = np;
        b->cap = cap;
    }
    t->points[t->npoints++] = p;
    return ZM_OK;
}

int tb_add_stay(track_builder *b, const zm_track_point *p)
{
    b->stay = 1;
    int rc = tb_add(b, p);
    b->stay = 0;
    return rc;
}

int zm_track_reject(zm_track *t, int i, zm_track_problem p, const char *why, int skip_bad,
                    double max_gap_s, zm_error *err)
{
    if (i < 0 || i >= t->npoints)
        return zm_error_set(err, ZM_EINVAL, "track point %d out of range", i);
    zm_track_point *pt = &t->points[i];
    if (!skip_bad)
        return zm_error_set(err, problem_code(p), "%s:%d: %s", t->path, pt->line, why);
    char note[720];
    snprintf(note, sizeof note, "%s:%d: %.400s; point left out", t->path, pt->line, why);
    add_note(t, p, pt->line, note);
    double fuel = pt->fuel_kg;
    int gap = pt->gap_before, rline = pt->line;
    memmove(pt, pt + 1, (size_t)(t->npoints - i - 1) * sizeof *pt);
    t->npoints--;
    if (i < t->npoints) {
        zm_track_point *next = &t->points[i];
        if (i == 0)
            next->fuel_kg = NAN;
        else if (!isnan(next->fuel_kg) && !isnan(fuel))
            next->fuel_kg += fuel;
        else
            next->fuel_kg = NAN; /* the joined leg's consumption is not known */
        next->gap_before |= gap;
        if (i > 0 && !next->gap_before && next->t_s - t->points[i - 1].t_s > max_gap_s) {
            next->gap_before = 1;
            char n2[720];
            snprintf(n2, sizeof n2,
                     "%s:%d: %.1f h after line %d once line %d is left out; the leg between "
                     "them is not audited",
                     t->path, next->line, (next->t_s - t->points[i - 1].t_s) / 3600,
                     t->points[i - 1].line, rline);
            add_note(t, ZM_TRACK_GAP, next->line, n2);
        }
    }
    if (t->npoints < 2)
        return zm_error_set(err, ZM_EINVAL, "%s: fewer than two valid points remain", t->path);
    return ZM_OK;
}

void zm_track_free(zm_track *t)
{
    if (!t)
        return;
    free(t->points);
    t->points = NULL;
    t->npoints = 0;
}
