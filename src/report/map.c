/* Maps of routes over the forecast (draw.h): the routes' colours, the plan
 * of a map made in the caller's process (region, page layout, the routes'
 * polylines and ship positions, the title), one map, and sequences of
 * frames drawn on several GMT children at once.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "zermelo/draw.h"
#include "zermelo/geography.h"

#include "gmt_run.h"
#include "map_plan.h"

/* ---- colours ------------------------------------------------------------ */

/* Well-separated colours, from matplotlib's tab10 and tab20b palettes and
 * ColorBrewer's Blues and Paired (Harrower, M. and Brewer, C. A. 2003,
 * The Cartographic Journal 40(1), 27-37): none is close to a colour of
 * the Hs scale (map_draw.c), so that a route stays visible over the field.
 * A design choice; any well-separated hues would do. */
static const unsigned palette[] = {0xff7f0e, 0x8c564b, 0xe377c2, 0x7f7f7f,
                                   0xbcbd22, 0x17becf, 0x393b79, 0x637939};

unsigned zm_draw_route_colour(const char *name, int index)
{
    static const struct {
        const char *name;
        unsigned rgb;
    } named[] = {{"minimum time", 0xd62728}, {"minimum fuel", 0x2ca02c},
                 {"great circle", 0x1f77b4}, {"great circle, same arrival", 0x6baed6},
                 {"rhumb line", 0x6a3d9a},   {"sailed", 0x000000}};
    if (name)
        for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
            if (!strcmp(name, named[i].name))
                return named[i].rgb;
    int n = (int)(sizeof palette / sizeof palette[0]);
    int k = index % n;
    return palette[k < 0 ? k + n : k];
}

/* ---- geometry ----------------------------------------------------------- */

double zm_map_lon_near(double lon_deg, double ref_deg)
{
    return lon_deg - 360.0 * floor((lon_deg - ref_deg + 180.0) / 360.0);
}

static void plan_free(zm_map_plan *p)
{
    for (int r = 0; r < p->nlines; r++) {
        free(p->lines[r].lat_deg);
        free(p->lines[r].lon_deg);
        free(p->lines[r].leg_first);
    }
    free(p->lines);
    p->lines = NULL;
    p->nlines = 0;
}

/* Points along one leg (geodesic or rhumb line), at most 25 km apart so
 * that a straight piece between them lies on the curve within a pixel. */
static int leg_points(const zm_voyage *v, const zm_leg *g, int *n, double **lat, double **lon,
                      zm_error *err)
{
    double s = g->distance_m;
    if (!(s > 0)) {
        double s12 = 0;
        int rc = zm_geo_inverse(g->lat_start_deg, g->lon_start_deg, g->lat_end_deg, g->lon_end_deg,
                                &s12, NULL, NULL, err);
        if (rc != ZM_OK)
            return rc;
        s = s12;
    }
    int k = 2 + (int)fmin(400.0, s / 25e3);
    *lat = malloc((size_t)k * sizeof **lat);
    *lon = malloc((size_t)k * sizeof **lon);
    if (!*lat || !*lon)
        return zm_error_set(err, ZM_ENOMEM, "map: out of memory");
    *n = k;
    return v->rhumb ? zm_rhumb_points(g->lat_start_deg, g->lon_start_deg, g->lat_end_deg,
                                      g->lon_end_deg, k, *lat, *lon, err)
                    : zm_geo_points(g->lat_start_deg, g->lon_start_deg, g->lat_end_deg,
                                    g->lon_end_deg, k, *lat, *lon, err);
}

/* A route's polyline: its legs' points one after another, longitudes
 * unrolled continuously from a first point near ref_deg. */
static int make_line(const zm_voyage *v, double ref_deg, zm_map_line *ln, zm_error *err)
{
    int cap = 0;
    ln->leg_first = malloc((size_t)(v->nlegs + 1) * sizeof *ln->leg_first);
    if (!ln->leg_first)
        return zm_error_set(err, ZM_ENOMEM, "map: out of memory");
    double prev = ref_deg;
    for (int w = 0; w < v->nlegs; w++) {
        int k = 0;
        double *la = NULL, *lo = NULL;
        int rc = leg_points(v, &v->legs[w], &k, &la, &lo, err);
        if (rc == ZM_OK && ln->n + k > cap) {
            cap = 2 * (ln->n + k);
            double *a = realloc(ln->lat_deg, (size_t)cap * sizeof *a);
            if (a)
                ln->lat_deg = a;
            double *b = realloc(ln->lon_deg, (size_t)cap * sizeof *b);
            if (b)
                ln->lon_deg = b;
            if (!a || !b)
                rc = zm_error_set(err, ZM_ENOMEM, "map: out of memory");
        }
        if (rc == ZM_OK) {
            double shift = zm_map_lon_near(lo[0], prev) - lo[0];
            ln->leg_first[w] = ln->n;
            for (int i = 0; i < k; i++) {
                ln->lat_deg[ln->n] = la[i];
                ln->lon_deg[ln->n++] = lo[i] + shift;
            }
            prev = ln->lon_deg[ln->n - 1];
        }
        free(la);
        free(lo);
        if (rc != ZM_OK) {
            zm_error_prefix(err, "map: route \"%s\", leg %d: ", v->name, w + 1);
            return rc;
        }
    }
    ln->leg_first[v->nlegs] = ln->n;
    return ZM_OK;
}

/* The ship's position at t_s along its legs (at the departure before it,
 * at a leg's start while waiting there, at the destination after the
 * arrival), moving at a constant speed over each leg's ground. */
static void ship_position(const zm_voyage *v, const zm_map_line *ln, double t_s, double *lat,
                          double *lon)
{
    int w = 0;
    while (w < v->nlegs && t_s > v->legs[w].t_end_s)
        w++;
    if (w == v->nlegs) {
        *lat = ln->lat_deg[ln->n - 1];
        *lon = ln->lon_deg[ln->n - 1];
        return;
    }
    const zm_leg *g = &v->legs[w];
    int i0 = ln->leg_first[w], k = ln->leg_first[w + 1] - i0;
    double f = g->t_end_s > g->t_start_s ? (t_s - g->t_start_s) / (g->t_end_s - g->t_start_s) : 1.0;
    f = fmin(1.0, fmax(0.0, f)); /* before the leg's start: waiting at it */
    double q = f * (k - 1);
    int i = (int)fmin(floor(q), k - 2);
    double u = q - i;
    *lat = ln->lat_deg[i0 + i] + u * (ln->lat_deg[i0 + i + 1] - ln->lat_deg[i0 + i]);
    *lon = ln->lon_deg[i0 + i] + u * (ln->lon_deg[i0 + i + 1] - ln->lon_deg[i0 + i]);
}

static int check_request(const zm_map_request *rq, zm_error *err)
{
    if (!rq)
        return zm_error_set(err, ZM_EINVAL, "map: no request");
    if (rq->nroutes < 0 || (rq->nroutes > 0 && !rq->routes))
        return zm_error_set(err, ZM_EINVAL, "map: %d routes but none given", rq->nroutes);
    if (rq->npoints < 0 || (rq->npoints > 0 && !rq->points))
        return zm_error_set(err, ZM_EINVAL, "map: %d points but none given", rq->npoints);
    for (int r = 0; r < rq->nroutes; r++) {
        const zm_voyage *v = rq->routes[r].voyage;
        if (!v || v->nlegs < 1 || !v->legs)
            return zm_error_set(err, ZM_EINVAL, "map: route %d (%s) has no legs", r + 1,
                                v ? v->name : "none");
    }
    for (int i = 0; i < rq->npoints; i++)
        if (!(fabs(rq->points[i].lat_deg) <= 90) || !isfinite(rq->points[i].lon_deg) ||
            (int)rq->points[i].mark < 0 || (int)rq->points[i].mark > (int)ZM_MARK_BLOCKED)
            return zm_error_set(
                err, ZM_EINVAL, "map: point %d (%g, %g, mark %d) is not a marked position", i + 1,
                rq->points[i].lat_deg, rq->points[i].lon_deg, (int)rq->points[i].mark);
    if (rq->width_px > 0 && (rq->width_px < 300 || rq->width_px > 8000))
        return zm_error_set(err, ZM_EINVAL, "map: width %d px is not within 300..8000",
                            rq->width_px);
    int given = rq->lat_min_deg != 0 || rq->lat_max_deg != 0 || rq->lon_min_deg != 0 ||
                rq->lon_max_deg != 0;
    if (given &&
        !(rq->lat_min_deg >= -85 && rq->lat_min_deg < rq->lat_max_deg && rq->lat_max_deg <= 85 &&
          rq->lon_min_deg < rq->lon_max_deg && rq->lon_max_deg - rq->lon_min_deg <= 360 &&
          rq->lon_min_deg >= -360 && rq->lon_max_deg <= 720))
        return zm_error_set(err, ZM_EINVAL,
                            "map: region %g..%g N, %g..%g E is not a region of a Mercator map "
                            "(latitudes within -85..85, increasing; longitudes increasing, at "
                            "most 360 deg apart)",
                            rq->lat_min_deg, rq->lat_max_deg, rq->lon_min_deg, rq->lon_max_deg);
    if (!given && rq->nroutes == 0 && rq->npoints == 0)
        return zm_error_set(err, ZM_EINVAL,
                            "map: nothing to draw (no routes, no points and "
                            "no region)");
    return ZM_OK;
}

/* The frame's height over its width: Mercator's y over x (x = a lambda,
 * y = a psi: Snyder 1987 eq. 7-6, 7-7). */
static double region_aspect(const zm_map_layout *L)
{
    return (zm_map_psi(L->lat_max_deg) - zm_map_psi(L->lat_min_deg)) /
           ((L->lon_max_deg - L->lon_min_deg) * M_PI / 180.0);
}

/* A region of the routes' extent that would make a map taller than 5:4 or
 * flatter than 1:4 is widened about its centre, in longitude or in
 * Mercator's y, to that ratio: the map fills the page. */
#define ASPECT_MAX 1.25
#define ASPECT_MIN 0.25
static void widen_to_aspect(zm_map_layout *L)
{
    double a = region_aspect(L), c = 0.5 * (L->lon_min_deg + L->lon_max_deg);
    if (a > ASPECT_MAX) {
        double half = fmin(180.0, 0.5 * (L->lon_max_deg - L->lon_min_deg) * a / ASPECT_MAX);
        L->lon_min_deg = c - half;
        L->lon_max_deg = c + half;
    } else if (a < ASPECT_MIN) {
        double p0 = zm_map_psi(L->lat_min_deg), p1 = zm_map_psi(L->lat_max_deg);
        double pc = 0.5 * (p0 + p1), half = 0.5 * (p1 - p0) * ASPECT_MIN / a;
        L->lat_min_deg = fmax(-85.0, zm_map_lat_of_psi(pc - half));
        L->lat_max_deg = fmin(85.0, zm_map_lat_of_psi(pc + half));
    }
}

/* The region: the request's, or the extent of the routes and points with a
 * margin of a tenth of it (at least 2 deg) on each side, widened to fill
 * the page (widen_to_aspect). */
static void plan_region(zm_map_plan *p)
{
    const zm_map_request *rq = p->rq;
    zm_map_layout *L = &p->lay;
    if (rq->lat_min_deg != 0 || rq->lat_max_deg != 0 || rq->lon_min_deg != 0 ||
        rq->lon_max_deg != 0) {
        L->lat_min_deg = rq->lat_min_deg;
        L->lat_max_deg = rq->lat_max_deg;
        L->lon_min_deg = rq->lon_min_deg;
        L->lon_max_deg = rq->lon_max_deg;
        return;
    }
    double la0 = INFINITY, la1 = -INFINITY, lo0 = INFINITY, lo1 = -INFINITY;
    for (int r = 0; r < p->nlines; r++)
        for (int i = 0; i < p->lines[r].n; i++) {
            la0 = fmin(la0, p->lines[r].lat_deg[i]);
            la1 = fmax(la1, p->lines[r].lat_deg[i]);
            lo0 = fmin(lo0, p->lines[r].lon_deg[i]);
            lo1 = fmax(lo1, p->lines[r].lon_deg[i]);
        }
    double ref = p->nlines ? 0.5 * (lo0 + lo1) : rq->points[0].lon_deg;
    for (int i = 0; i < rq->npoints; i++) {
        double lo = zm_map_lon_near(rq->points[i].lon_deg, ref);
        la0 = fmin(la0, rq->points[i].lat_deg);
        la1 = fmax(la1, rq->points[i].lat_deg);
        lo0 = fmin(lo0, lo);
        lo1 = fmax(lo1, lo);
    }
    double mla = fmax(2.0, 0.1 * (la1 - la0)), mlo = fmax(2.0, 0.1 * (lo1 - lo0));
    L->lat_min_deg = fmax(-85.0, la0 - mla);
    L->lat_max_deg = fmin(85.0, la1 + mla);
    L->lon_min_deg = lo0 - mlo;
    L->lon_max_deg = lo1 + mlo;
    if (L->lon_max_deg - L->lon_min_deg > 360) {
        double c = 0.5 * (L->lon_min_deg + L->lon_max_deg);
        L->lon_min_deg = c - 180;
        L->lon_max_deg = c + 180;
    }
    widen_to_aspect(L);
    if (L->lon_min_deg < -360) { /* keep GMT's longitudes within -360..720 */
        L->lon_min_deg += 360;
        L->lon_max_deg += 360;
    }
}

/* The page: a fixed frame origin and width, the height from the
 * projection's aspect (GMT -JM: x = a lambda, y = a psi; Snyder 1987 eq.
 * 7-6, 7-7), nothing cropped, so that every pixel's position is known. */
static void plan_layout(zm_map_plan *p)
{
    zm_map_layout *L = &p->lay;
    int W = p->rq->width_px > 0 ? p->rq->width_px : 1200;
    double s = W / 1200.0;
    p->scale = s;
    double left = round(78 * s), right = round(150 * s), top = round(48 * s),
           bottom = round(46 * s);
    double fw = W - left - right;
    double aspect = region_aspect(L);
    double fh = fw * aspect;
    if (fh > ASPECT_MAX * fw) { /* a tall region asked for: narrower, not taller */
        fh = ASPECT_MAX * fw;
        fw = fh / aspect;
    }
    L->width_px = W;
    L->height_px = (int)ceil(top + fh + bottom);
    L->frame_left_px = left;
    L->frame_top_px = top;
    L->frame_width_px = fw;
    L->frame_height_px = fh;
}

/* Pixel coordinates of a position on the plan's layout. */
static void plan_xy(const zm_map_plan *p, double lat, double lon, double *x, double *y)
{
    const zm_map_layout *L = &p->lay;
    double c = 0.5 * (L->lon_min_deg + L->lon_max_deg);
    *x = L->frame_left_px + (zm_map_lon_near(lon, c) - L->lon_min_deg) /
                                (L->lon_max_deg - L->lon_min_deg) * L->frame_width_px;
    double p1 = zm_map_psi(L->lat_max_deg), p0 = zm_map_psi(L->lat_min_deg);
    *y = L->frame_top_px + (p1 - zm_map_psi(lat)) / (p1 - p0) * L->frame_height_px;
}

/* The legend's corner: the one whose legend-sized box holds the fewest
 * points of the routes and marks (ties: top left, top right, bottom left,
 * bottom right). */
static void plan_legend_corner(zm_map_plan *p)
{
    const zm_map_layout *L = &p->lay;
    int entries = 0; /* the legend's: lines of one label have one */
    for (int r = 0; r < p->nlines; r++)
        entries += !p->lines[r].grouped || p->lines[r].first_of_group;
    double bw = 290 * p->scale, bh = (entries + 1) * 30 * p->scale + 20 * p->scale;
    int count[4] = {0, 0, 0, 0};
    for (int r = 0; r < p->nlines; r++)
        for (int i = 0; i < p->lines[r].n; i++) {
            double x, y;
            plan_xy(p, p->lines[r].lat_deg[i], p->lines[r].lon_deg[i], &x, &y);
            int l = x<L->frame_left_px + bw, rt = x> L->frame_left_px + L->frame_width_px - bw;
            int t = y<L->frame_top_px + bh, b = y> L->frame_top_px + L->frame_height_px - bh;
            count[0] += l && t;
            count[1] += rt && t;
            count[2] += l && b;
            count[3] += rt && b;
        }
    int best = 0;
    for (int k = 1; k < 4; k++)
        if (count[k] < count[best])
            best = k;
    p->legend_corner = best;
}

/* The frame's time as "2026-01-12 00:00 UTC" (to the nearest minute). */
static void format_time(double t_s, char *buf, size_t n)
{
    time_t t = (time_t)floor(t_s / 60.0 + 0.5) * 60;
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, n, "%Y-%m-%d %H:%M UTC", &tm);
}

/* The plan of a map at t_s (NaN: no field, no positions). */
static int plan_make(const zm_map_request *rq, double t_s, zm_map_plan *p, zm_error *err)
{
    memset(p, 0, sizeof *p);
    p->rq = rq;
    p->t_s = t_s;
    int rc = check_request(rq, err);
    if (rc != ZM_OK)
        return rc;
    if (rq->nroutes > 0) {
        p->lines = calloc((size_t)rq->nroutes, sizeof *p->lines);
        if (!p->lines)
            return zm_error_set(err, ZM_ENOMEM, "map: out of memory");
    }
    int given = rq->lat_min_deg != 0 || rq->lat_max_deg != 0 || rq->lon_min_deg != 0 ||
                rq->lon_max_deg != 0;
    double ref = given         ? 0.5 * (rq->lon_min_deg + rq->lon_max_deg)
                 : rq->nroutes ? zm_map_lon_near(rq->routes[0].voyage->legs[0].lon_start_deg, 0)
                               : 0;
    for (int r = 0; r < rq->nroutes; r++) {
        const zm_draw_route *dr = &rq->routes[r];
        zm_map_line *ln = &p->lines[r];
        p->nlines = r + 1;
        if ((rc = make_line(dr->voyage, ref, ln, err)) != ZM_OK) {
            plan_free(p);
            return rc;
        }
        ln->rgb = dr->rgb ? dr->rgb : zm_draw_route_colour(dr->voyage->name, r);
        snprintf(ln->label, sizeof ln->label, "%s", dr->label ? dr->label : dr->voyage->name);
    }
    for (int r = 0; r < p->nlines; r++) { /* lines of one label: one legend entry */
        int earlier = 0;
        for (int o = 0; o < p->nlines; o++)
            if (o != r && strcmp(p->lines[o].label, p->lines[r].label) == 0) {
                p->lines[r].grouped = 1;
                earlier |= o < r;
            }
        p->lines[r].first_of_group = p->lines[r].grouped && !earlier;
    }
    plan_region(p);
    plan_layout(p);
    double c = 0.5 * (p->lay.lon_min_deg + p->lay.lon_max_deg);
    for (int r = 0; r < p->nlines; r++) { /* each line onto the region's branch */
        zm_map_line *ln = &p->lines[r];
        double shift = zm_map_lon_near(ln->lon_deg[0], c) - ln->lon_deg[0];
        for (int i = 0; i < ln->n; i++)
            ln->lon_deg[i] += shift;
        if (isfinite(t_s)) {
            ln->has_ship = 1;
            ship_position(rq->routes[r].voyage, ln, t_s, &ln->ship_lat_deg, &ln->ship_lon_deg);
        }
    }
    double span_lon = (p->lay.lon_max_deg - p->lay.lon_min_deg) *
                      cos(0.5 * (p->lay.lat_min_deg + p->lay.lat_max_deg) * M_PI / 180);
    double span = fmax(p->lay.lat_max_deg - p->lay.lat_min_deg, span_lon);
    p->coast_res = span > 30 ? 'l' : span > 8 ? 'i' : 'h';
    plan_legend_corner(p);
    char when[64] = "";
    if (isfinite(t_s))
        format_time(t_s, when, sizeof when);
    if (rq->title && *rq->title)
        snprintf(p->title, sizeof p->title, "%s%s%s", rq->title, *when ? ", " : "", when);
    else
        snprintf(p->title, sizeof p->title, "%s", when);
    return ZM_OK;
}

int zm_map_layout_of(const zm_map_request *rq, zm_map_layout *layout, zm_error *err)
{
    zm_map_plan p;
    int rc = plan_make(rq, rq ? rq->t_s : (double)NAN, &p, err);
    if (rc != ZM_OK)
        return rc;
    if (layout)
        *layout = p.lay;
    plan_free(&p);
    return ZM_OK;
}

int zm_draw_map(const zm_map_request *rq, const char *path, zm_map_layout *layout, zm_error *err)
{
    zm_image_format fmt;
    int rc = zm_image_format_parse(path, &fmt, err);
    if (rc != ZM_OK)
        return rc;
    if ((rc = zm_draw_check_path(path, err)) != ZM_OK)
        return rc;
    zm_map_plan p;
    if ((rc = plan_make(rq, rq ? rq->t_s : (double)NAN, &p, err)) != ZM_OK)
        return rc;
    rc = zm_gmt_figure(path, "E150", zm_map_draw, &p, err);
    if (rc == ZM_OK && layout)
        *layout = p.lay;
    plan_free(&p);
    return rc;
}

/* ---- frames ------------------------------------------------------------- */

/* A frame path format: text, one "%d" (with an optional 0 flag and width),
 * text; "%%" for a percent sign. */
typedef struct frame_format {
    char prefix[4096], suffix[4096];
    int zero, width;
} frame_format;

static int parse_frame_format(const char *fmt, frame_format *f, zm_error *err)
{
    memset(f, 0, sizeof *f);
    if (!fmt)
        return zm_error_set(err, ZM_EINVAL, "map frames: no path");
    int seen = 0;
    size_t n = 0;
    char *out = f->prefix;
    for (const char *c = fmt; *c; c++) {
        if (n + 1 >= sizeof f->prefix)
            return zm_error_set(err, ZM_EINVAL, "map frames: path %.100s... too long", fmt);
        if (*c != '%') {
            out[n++] = *c;
            continue;
        }
        if (c[1] == '%') {
            out[n++] = '%';
            c++;
            continue;
        }
        const char *d = c + 1;
        int zero = 0, width = 0;
        if (*d == '0')
            zero = 1, d++;
        while (*d >= '0' && *d <= '9' && width < 100)
            width = 10 * width + (*d++ - '0');
        if (*d != 'd' || seen)
            return zm_error_set(err, ZM_EINVAL,
                                "map frames: path %s must hold one %%d (or %%03d) for the "
                                "frame's number, and no other %% but %%%%",
                                fmt);
        seen = 1;
        f->zero = zero;
        f->width = width;
        out[n] = 0;
        out = f->suffix;
        n = 0;
        c = d;
    }
    out[n] = 0;
    if (!seen)
        return zm_error_set(err, ZM_EINVAL, "map frames: path %s has no %%d for the frame's number",
                            fmt);
    return ZM_OK;
}

static void frame_path(const frame_format *f, int i, char *buf, size_t n)
{
    if (f->zero)
        snprintf(buf, n, "%s%0*d%s", f->prefix, f->width, i, f->suffix);
    else
        snprintf(buf, n, "%s%*d%s", f->prefix, f->width, i, f->suffix);
}

int zm_draw_map_frames(const zm_map_request *rq, double t0_s, double step_s, int nframes,
                       const char *path_format, int nthreads, zm_draw_progress progress, void *user,
                       zm_error *err)
{
    frame_format ff;
    int rc = parse_frame_format(path_format, &ff, err);
    if (rc != ZM_OK)
        return rc;
    if (nframes < 1 || !isfinite(t0_s) || !isfinite(step_s))
        return zm_error_set(err, ZM_EINVAL, "map frames: %d frames from %g s every %g s", nframes,
                            t0_s, step_s);
    char path[8200];
    for (int i = 0; i < nframes; i++) { /* every path before any drawing */
        zm_image_format fmt;
        frame_path(&ff, i, path, sizeof path);
        if ((rc = zm_image_format_parse(path, &fmt, err)) != ZM_OK ||
            (rc = zm_draw_check_path(path, err)) != ZM_OK)
            return rc;
    }
    /* one region for all: the first frame's */
    zm_map_plan p;
    if ((rc = plan_make(rq, t0_s, &p, err)) != ZM_OK)
        return rc;
    zm_map_request fixed = *rq;
    fixed.lat_min_deg = p.lay.lat_min_deg;
    fixed.lat_max_deg = p.lay.lat_max_deg;
    fixed.lon_min_deg = p.lay.lon_min_deg;
    fixed.lon_max_deg = p.lay.lon_max_deg;
    plan_free(&p);
    if (nthreads <= 0)
        nthreads = 2;
    if (nthreads > 16)
        nthreads = 16;
    zm_gmt_job jobs[16];
    int started = 0, done = 0;
    zm_error e1 = {0};
    rc = ZM_OK;
    while (done < nframes) {
        /* start while there is room and no error */
        while (rc == ZM_OK && started < nframes && started - done < nthreads) {
            frame_path(&ff, started, path, sizeof path);
            rc = plan_make(&fixed, t0_s + started * step_s, &p, &e1);
            if (rc == ZM_OK) {
                /* the child draws from its copy of the plan: freed here */
                rc = zm_gmt_start(&jobs[started % nthreads], path, "E150", zm_map_draw, &p, &e1);
                plan_free(&p);
            }
            if (rc == ZM_OK)
                started++;
        }
        if (done == started)
            break;
        zm_error e2 = {0};
        int r2 = zm_gmt_finish(&jobs[done % nthreads], &e2);
        done++;
        if (r2 != ZM_OK && rc == ZM_OK) {
            rc = r2;
            e1 = e2;
        }
        if (rc == ZM_OK && progress)
            progress(user, "maps", (double)done / nframes);
    }
    if (rc != ZM_OK && err)
        *err = e1;
    return rc;
}
