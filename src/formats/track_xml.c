/* Sailed track from XML: GPX 1.1 track points and RTZ 1.2 waypoints with
 * their schedule. A small scanner (elements, attributes, text, the five
 * predefined entities and character references; comments, processing
 * instructions and declarations skipped) that keeps line numbers for the
 * messages; namespace prefixes are ignored. Every element must be closed by
 * its own end tag: a file that ends inside an element (a truncated
 * download) or closes the wrong one is a syntax error naming the line.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>


#include "../core/parse.h"
#include "track_internal.h"

#define MAX_ATTR 32
#define MAX_NAME 64
#define MAX_VALUE 256
#define MAX_DEPTH 64 /* GPX and RTZ nest 5-6 deep */

typedef struct xml_attrs {
    int n;
    char name[MAX_ATTR][MAX_NAME];
    char value[MAX_ATTR][MAX_VALUE];
} xml_attrs;

typedef struct xml_handler {
    void *ctx;
    int (*start)(void *ctx, const char *name, const xml_attrs *a, int line);
    int (*end)(void *ctx, const char *name, const char *text, int line);
} xml_handler;

static const char *attr(const xml_attrs *a, const char *name)
{
    for (int k = 0; k < a->n; k++)
        if (strcmp(a->name[k], name) == 0)
            return a->value[k];
    return NULL;
}

/* Decodes entities of s[0..n) into out (size cap). -1 on a bad reference. */
static int decode(const char *s, size_t n, char *out, size_t cap)
{
    size_t w = 0;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        if (c == '&') {
            const char *semi = memchr(s + i, ';', n - i);
            if (!semi)
                return -1;
            size_t len = (size_t)(semi - (s + i));
            const char *e = s + i + 1;
            long cp = -1;
            if (len == 3 && strncmp(e, "lt", 2) == 0)
                cp = '<';
            else if (len == 3 && strncmp(e, "gt", 2) == 0)
                cp = '>';
            else if (len == 4 && strncmp(e, "amp", 3) == 0)
                cp = '&';
            else if (len == 5 && strncmp(e, "quot", 4) == 0)
                cp = '"';
            else if (len == 5 && strncmp(e, "apos", 4) == 0)
                cp = '\'';
            else if (len >= 3 && e[0] == '#') {
                char *end;
                cp = e[1] == 'x' ? strtol(e + 2, &end, 16) : strtol(e + 1, &end, 10);
                if (end != semi)
                    return -1;
            }
            if (cp < 0)
                return -1;
            c = cp < 128 ? (char)cp : '?'; /* non-ASCII text is never a number we read */
            i += len;
        }
        if (w + 1 < cap)
            out[w++] = c;
    }
    out[w] = '\0';
    return 0;
}

static int is_name_char(char c)
{
    return c && !strchr(" \t\r\n/>=\"'<", c);
}

static int lines_in(const char *a, const char *b)
{
    int n = 0;
    for (; a < b; a++)
        n += *a == '\n';
    return n;
}

/* Copies the local name (after any prefix) of [s, e) into out. */
static void local_name(const char *s, const char *e, char *out)
{
    const char *colon = memchr(s, ':', (size_t)(e - s));
    if (colon)
        s = colon + 1;
    size_t n = (size_t)(e - s);
    if (n >= MAX_NAME)
        n = MAX_NAME - 1;
    memcpy(out, s, n);
    out[n] = '\0';
}

/* Reads the attributes of a start tag at *pp (after its name) up to and
 * including its '>' or '/>' (*self = 1) into a, counting lines. ZM_OK, or
 * the problem (a note in skip_bad mode: the caller stops either way). */
static int read_attrs(const char **pp, int *line, const char *name, xml_attrs *a, int *self,
                      track_builder *b)
{
    const char *p = *pp;
    int ln = *line, rc = ZM_OK;
    a->n = 0;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
            ln += *p++ == '\n';
        if (*p == '>') {
            p++;
            break;
        }
        if (p[0] == '/' && p[1] == '>') {
            p += 2;
            *self = 1;
            break;
        }
        const char *an = p;
        while (is_name_char(*p))
            p++;
        if (p == an || *p != '=' || (p[1] != '"' && p[1] != '\'')) {
            rc = tb_problem(b, ZM_TRACK_SYNTAX, ln, "malformed attribute in <%s>", name);
            break;
        }
        char q = p[1];
        const char *vs = p + 2, *ve = strchr(vs, q);
        if (!ve) {
            rc = tb_problem(b, ZM_TRACK_SYNTAX, ln, "unterminated attribute in <%s>", name);
            break;
        }
        if (a->n < MAX_ATTR) {
            local_name(an, p, a->name[a->n]);
            if (decode(vs, (size_t)(ve - vs), a->value[a->n], MAX_VALUE)) {
                rc = tb_problem(b, ZM_TRACK_SYNTAX, ln, "bad entity in an attribute of <%s>",
                                name);
                break;
            }
            a->n++;
        }
        ln += lines_in(vs, ve);
        p = ve + 1;
    }
    *pp = p;
    *line = ln;
    return rc;
}

static int xml_scan(const char *text, const xml_handler *h, track_builder *b)
{
    const char *p = text;
    int line = 1, rc;
    char textbuf[MAX_VALUE];
    const char *text_start = p;
    xml_attrs *a = malloc(sizeof *a);
    if (!a)
        return zm_error_set(b->err, ZM_ENOMEM, "%s: out of memory", b->t->path);
    /* the open elements, innermost last */
    struct {
        char name[MAX_NAME];
        int line;
    } open_el[MAX_DEPTH];
    int depth = 0, complete = 0; /* complete: the scan reached the end of the text */
    rc = ZM_OK;
    while (!rc) {
        if (!*p) {
            complete = 1;
            break;
        }
        if (*p != '<') {
            line += *p == '\n';
            p++;
            continue;
        }
        const char *lt = p;
        if (strncmp(p, "<!--", 4) == 0) {
            const char *e = strstr(p + 4, "-->");
            if (!e) {
                rc = tb_problem(b, ZM_TRACK_SYNTAX, line, "unterminated comment");
                break;
            }
            line += lines_in(p, e);
            p = e + 3;
            continue;
        }
        if (strncmp(p, "<?", 2) == 0 || strncmp(p, "<!", 2) == 0) {
            const char *e = strchr(p, '>');
            if (!e) {
                rc = tb_problem(b, ZM_TRACK_SYNTAX, line, "unterminated declaration");
                break;
            }
            line += lines_in(p, e);
            p = e + 1;
            continue;
        }
        int closing = p[1] == '/';
        p += closing ? 2 : 1;
        const char *ns = p;
        while (is_name_char(*p))
            p++;
        if (p == ns) {
            rc = tb_problem(b, ZM_TRACK_SYNTAX, line, "'<' without an element name");
            break;
        }
        char name[MAX_NAME];
        local_name(ns, p, name);
        int tag_line = line;
        if (closing) {
            while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
                line += *p++ == '\n';
            if (*p != '>') {
                rc = tb_problem(b, ZM_TRACK_SYNTAX, line, "malformed end tag </%s", name);
                break;
            }
            p++;
            if (depth == 0 || strcmp(open_el[depth - 1].name, name) != 0) {
                if (depth == 0)
                    rc = tb_problem(b, ZM_TRACK_SYNTAX, tag_line,
                                    "end tag </%s> without its start tag", name);
                else
                    rc = tb_problem(b, ZM_TRACK_SYNTAX, tag_line,
                                    "end tag </%s> where <%s> of line %d is open", name,
                                    open_el[depth - 1].name, open_el[depth - 1].line);
                break;
            }
            depth--;
            if (decode(text_start, (size_t)(lt - text_start), textbuf, sizeof textbuf)) {
                rc = tb_problem(b, ZM_TRACK_SYNTAX, tag_line, "bad entity in <%s>", name);
                break;
            }
            if (h->end)
                rc = h->end(h->ctx, name, textbuf, tag_line);
            text_start = p;
            continue;
        }
        int self = 0;
        rc = read_attrs(&p, &line, name, a, &self, b);
        if (rc)
            break;
        if (!self) {
            if (depth == MAX_DEPTH) {
                rc = tb_problem(b, ZM_TRACK_SYNTAX, tag_line,
                                "<%s>: elements nested deeper than %d", name, MAX_DEPTH);
                break;
            }
            snprintf(open_el[depth].name, sizeof open_el[depth].name, "%s", name);
            open_el[depth++].line = tag_line;
        }
        if (h->start && (rc = h->start(h->ctx, name, a, tag_line)))
            break;
        if (self && h->end)
            rc = h->end(h->ctx, name, "", tag_line);
        text_start = p;
    }
    free(a);
    /* the file ended inside an element: truncated (a syntax error above
     * already said where the document went wrong) */
    if (!rc && complete && depth > 0)
        rc = tb_problem(b, ZM_TRACK_SYNTAX, line,
                        "the file ends inside <%s> (opened on line %d): truncated?",
                        open_el[depth - 1].name, open_el[depth - 1].line);
    /* in skip_bad mode a syntax error is a note, but the rest of the
     * document cannot be trusted: stop there */
    return rc;
}

static int number(track_builder *b, int line, const char *elem, const char *name,
                  const char *text, double *out)
{
    const char *end = text;
    double v = 0;
    int bad = zm_parse_decimal(text, &v, &end) != 0;
    while (*end == ' ')
        end++;
    if (bad || *end)
        return tb_problem(b, ZM_TRACK_SYNTAX, line, "<%s> %s '%s' is not a number", elem, name,
                          text);
    *out = v;
    return 1;
}

static int timeval(track_builder *b, int line, const char *elem, const char *text, double *out)
{
    char why[300];
    if (zm_iso_time_parse(text, out, why, sizeof why))
        return tb_problem(b, ZM_TRACK_SYNTAX, line, "<%s>: %s", elem, why);
    return 1;
}

/* ---- GPX ----------------------------------------------------------------- */

typedef struct gpx_ctx {
    track_builder *b;
    const char *point_elem; /* "trkpt" or "rtept" */
    int in_point, point_bad;
    zm_track_point p;
    double etd; /* <rtept>: OpenCPN's rte_properties etd (NaN: none) */
} gpx_ctx;

static int gpx_start(void *ctx, const char *name, const xml_attrs *a, int line)
{
    gpx_ctx *c = ctx;
    if (c->in_point && !c->point_bad && strcmp(name, "rte_properties") == 0 && attr(a, "etd")) {
        int r = timeval(c->b, line, "rte_properties etd", attr(a, "etd"), &c->etd);
        if (r <= 0)
            c->point_bad = 1;
        return r < 0 ? r : ZM_OK;
    }
    if (strcmp(name, c->point_elem) != 0)
        return ZM_OK;
    c->in_point = 1;
    c->point_bad = 0;
    c->etd = NAN;
    tb_point_init(&c->p, line);
    const char *la = attr(a, "lat"), *lo = attr(a, "lon");
    if (!la || !lo) {
        c->point_bad = 1;
        return tb_problem(c->b, ZM_TRACK_SYNTAX, line, "<%s> without lat and lon", name);
    }
    int r1 = number(c->b, line, name, "lat", la, &c->p.lat_deg);
    if (r1 <= 0) {
        c->point_bad = 1;
        return r1;
    }
    int r2 = number(c->b, line, name, "lon", lo, &c->p.lon_deg);
    if (r2 <= 0)
        c->point_bad = 1;
    return r2 < 0 ? r2 : ZM_OK;
}

static int gpx_end(void *ctx, const char *name, const char *text, int line)
{
    gpx_ctx *c = ctx;
    if (!c->in_point)
        return ZM_OK;
    if (strcmp(name, "time") == 0 && !c->point_bad) {
        int r = timeval(c->b, line, "time", text, &c->p.t_s);
        if (r <= 0)
            c->point_bad = 1;
        return r < 0 ? r : ZM_OK;
    }
    if (strcmp(name, c->point_elem) == 0) {
        c->in_point = 0;
        if (c->point_bad)
            return ZM_OK;
        if (!isfinite(c->p.t_s))
            return tb_problem(c->b, ZM_TRACK_SYNTAX, c->p.line, "<%s> without <time>", name);
        int np = c->b->t->npoints, rc = tb_add(c->b, &c->p);
        /* a route point left later than the ship was there (zermelo's
         * route GPX: a wait): the stay, a leg at rest */
        if (rc || !(c->etd > c->p.t_s) || c->b->t->npoints == np)
            return rc;
        zm_track_point q;
        tb_point_init(&q, c->p.line);
        q.lat_deg = c->p.lat_deg;
        q.lon_deg = c->p.lon_deg;
        q.t_s = c->etd;
        q.sog_mps = q.stw_mps = 0;
        return tb_add_stay(c->b, &q);
    }
    return ZM_OK;
}

int zm_track_read_gpx(const char *text, track_builder *b)
{
    if (!strstr(text, "<gpx") && !strstr(text, ":gpx"))
        return tb_problem(b, ZM_TRACK_MISSING_COLUMN, 0, "not a GPX file (no <gpx> element)");
    gpx_ctx c;
    memset(&c, 0, sizeof c);
    c.b = b;
    c.point_elem = strstr(text, "trkpt") ? "trkpt" : "rtept";
    xml_handler h = {&c, gpx_start, gpx_end};
    return xml_scan(text, &h, b);
}

/* ---- RTZ ----------------------------------------------------------------- */

typedef struct rtz_wp {
    char id[32];
    double lat, lon;
    int line;
} rtz_wp;

typedef struct rtz_sched {
    char id[32];
    double eta, etd, speed_kn, rpm, fuel_t, stw_kn, power_kw;
    char eta_text[40], etd_text[40]; /* as written, for messages */
    double stay_fuel_t; /* Zermelo's "stay" extension: the idle fuel of the wait */
    int line;
} rtz_sched;

typedef struct rtz_ctx {
    track_builder *b;
    rtz_wp *wp;
    int nwp, capwp;
    rtz_sched *se;
    int nse, capse;
    int in_wp, wp_bad, nschedule, in_first_schedule, in_se;
} rtz_ctx;

static int rtz_start(void *ctx, const char *name, const xml_attrs *a, int line)
{
    rtz_ctx *c = ctx;
    track_builder *b = c->b;
    int r;
    if (strcmp(name, "waypoint") == 0) {
        if (c->nwp == c->capwp) {
            c->capwp = c->capwp ? 2 * c->capwp : 64;
            rtz_wp *n = realloc(c->wp, (size_t)c->capwp * sizeof *n);
            if (!n)
                return zm_error_set(b->err, ZM_ENOMEM, "%s: out of memory", b->t->path);
            c->wp = n;
        }
        rtz_wp *w = &c->wp[c->nwp];
        memset(w, 0, sizeof *w);
        w->lat = w->lon = NAN;
        w->line = line;
        const char *id = attr(a, "id");
        if (!id)
            return tb_problem(b, ZM_TRACK_SYNTAX, line, "<waypoint> without id");
        snprintf(w->id, sizeof w->id, "%s", id);
        c->in_wp = 1;
        c->nwp++;
        return ZM_OK;
    }
    if (strcmp(name, "position") == 0 && c->in_wp) {
        rtz_wp *w = &c->wp[c->nwp - 1];
        const char *la = attr(a, "lat"), *lo = attr(a, "lon");
        if (!la || !lo)
            return tb_problem(b, ZM_TRACK_SYNTAX, line, "<position> without lat and lon");
        if ((r = number(b, line, name, "lat", la, &w->lat)) <= 0 ||
            (r = number(b, line, name, "lon", lo, &w->lon)) <= 0) {
            w->lat = NAN;
            return r;
        }
        return ZM_OK;
    }
    if (strcmp(name, "schedule") == 0) {
        c->in_first_schedule = c->nschedule++ == 0;
        return ZM_OK;
    }
    if (strcmp(name, "scheduleElement") == 0 && c->in_first_schedule) {
        if (c->nse == c->capse) {
            c->capse = c->capse ? 2 * c->capse : 64;
            rtz_sched *n = realloc(c->se, (size_t)c->capse * sizeof *n);
            if (!n)
                return zm_error_set(b->err, ZM_ENOMEM, "%s: out of memory", b->t->path);
            c->se = n;
        }
        rtz_sched *s = &c->se[c->nse];
        s->eta = s->etd = s->speed_kn = s->rpm = s->fuel_t = s->stw_kn = s->power_kw = NAN;
        s->stay_fuel_t = NAN;
        s->line = line;
        const char *id = attr(a, "waypointId");
        if (!id)
            return tb_problem(b, ZM_TRACK_SYNTAX, line, "<scheduleElement> without waypointId");
        snprintf(s->id, sizeof s->id, "%s", id);
        const char *v;
        if ((v = attr(a, "eta")) && (r = timeval(b, line, "scheduleElement eta", v, &s->eta)) <= 0)
            return r;
        snprintf(s->eta_text, sizeof s->eta_text, "%s", v ? v : "");
        if ((v = attr(a, "etd")) && (r = timeval(b, line, "scheduleElement etd", v, &s->etd)) <= 0)
            return r;
        snprintf(s->etd_text, sizeof s->etd_text, "%s", v ? v : "");
        const struct {
            const char *n;
            double *dst;
        } num[] = {{"speed", &s->speed_kn}, {"rpm", &s->rpm}, {"fuel", &s->fuel_t}};
        for (int k = 0; k < 3; k++)
            if ((v = attr(a, num[k].n)) && (r = number(b, line, name, num[k].n, v, num[k].dst)) <= 0)
                return r;
        c->nse++;
        c->in_se = 1;
        return ZM_OK;
    }
    if (strcmp(name, "extension") == 0 && c->in_se) {
        const char *m = attr(a, "manufacturer"), *n = attr(a, "name"), *v;
        if (m && n && strcmp(m, "Zermelo") == 0 && strcmp(n, "legWeather") == 0) {
            rtz_sched *s = &c->se[c->nse - 1];
            if ((v = attr(a, "stw_kn")) && (r = number(b, line, name, "stw_kn", v, &s->stw_kn)) <= 0)
                return r;
            if ((v = attr(a, "power_kw")) &&
                (r = number(b, line, name, "power_kw", v, &s->power_kw)) <= 0)
                return r;
        }
        if (m && n && strcmp(m, "Zermelo") == 0 && strcmp(n, "stay") == 0 &&
            (v = attr(a, "fuel_t")) &&
            (r = number(b, line, name, "fuel_t", v, &c->se[c->nse - 1].stay_fuel_t)) <= 0)
            return r;
    }
    return ZM_OK;
}

static int rtz_end(void *ctx, const char *name, const char *text, int line)
{
    (void)text;
    (void)line;
    rtz_ctx *c = ctx;
    if (strcmp(name, "waypoint") == 0)
        c->in_wp = 0;
    else if (strcmp(name, "schedule") == 0)
        c->in_first_schedule = 0;
    else if (strcmp(name, "scheduleElement") == 0)
        c->in_se = 0;
    return ZM_OK;
}

static int rtz_emit(rtz_ctx *c)
{
    track_builder *b = c->b;
    int rc;
    if (c->nwp == 0)
        return tb_problem(b, ZM_TRACK_MISSING_COLUMN, 0, "no <waypoint> elements");
    if (c->nse == 0)
        return tb_problem(b, ZM_TRACK_MISSING_COLUMN, 0,
                          "no <schedule> with <scheduleElement> times: an RTZ route without a "
                          "schedule has no times to audit");
    for (int i = 0; i < c->nwp; i++) {
        const rtz_wp *w = &c->wp[i];
        const rtz_sched *s = NULL;
        for (int k = 0; k < c->nse && !s; k++)
            if (strcmp(c->se[k].id, w->id) == 0)
                s = &c->se[k];
        if (!isfinite(w->lat)) {
            if ((rc = tb_problem(b, ZM_TRACK_SYNTAX, w->line, "waypoint %s has no position",
                                 w->id)))
                return rc;
            continue;
        }
        if (!s || (isnan(s->eta) && isnan(s->etd))) {
            if ((rc = tb_problem(b, ZM_TRACK_SYNTAX, s ? s->line : w->line,
                                 "waypoint %s has no eta or etd in the schedule", w->id)))
                return rc;
            continue;
        }
        if (!isnan(s->eta) && !isnan(s->etd) && s->etd < s->eta) {
            /* a ship cannot leave a waypoint before it arrives */
            if ((rc = tb_problem(b, ZM_TRACK_UNORDERED_TIME, s->line,
                                 "waypoint %s: etd %s is before its eta %s (%.2f h)", w->id,
                                 s->etd_text, s->eta_text, (s->eta - s->etd) / 3600)))
                return rc;
            continue;
        }
        zm_track_point p;
        tb_point_init(&p, s->line);
        p.lat_deg = w->lat;
        p.lon_deg = w->lon;
        p.t_s = !isnan(s->eta) ? s->eta : s->etd;
        p.sog_mps = s->speed_kn * ZM_KNOT_MPS;
        p.stw_mps = s->stw_kn * ZM_KNOT_MPS;
        p.prop_rev_s = s->rpm / 60;
        p.power_w = s->power_kw * 1e3;
        p.fuel_kg = s->fuel_t * 1e3;
        if (b->t->npoints == 0) /* the first waypoint: nothing arrives there */
            p.sog_mps = p.stw_mps = p.prop_rev_s = p.power_w = p.fuel_kg = NAN;
        if ((rc = tb_add(b, &p)))
            return rc;
        /* a stay: the ship leaves later than it arrived */
        if (!isnan(s->eta) && !isnan(s->etd) && s->etd > s->eta) {
            zm_track_point q;
            tb_point_init(&q, s->line);
            q.lat_deg = w->lat;
            q.lon_deg = w->lon;
            q.t_s = s->etd;
            q.sog_mps = q.stw_mps = 0;
            q.fuel_kg = s->stay_fuel_t * 1e3;
            if ((rc = tb_add_stay(b, &q)))
                return rc;
        }
    }
    return ZM_OK;
}

int zm_track_read_rtz(const char *text, track_builder *b)
{
    if (!strstr(text, "<route") && !strstr(text, ":route"))
        return tb_problem(b, ZM_TRACK_MISSING_COLUMN, 0, "not an RTZ file (no <route> element)");
    rtz_ctx c;
    memset(&c, 0, sizeof c);
    c.b = b;
    xml_handler h = {&c, rtz_start, rtz_end};
    int rc = xml_scan(text, &h, b);
    if (!rc)
        rc = rtz_emit(&c);
    free(c.wp);
    free(c.se);
    return rc;
}
