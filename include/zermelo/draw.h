/* Pictures of voyages, drawn with GMT (the Generic Mapping Tools, Wessel et
 * al. 2019, Geochem. Geophys. Geosyst. 20:5556) through its C API: maps of
 * routes over the forecast the ship meets, plots along a route, and
 * PRESTAT's own figures (the safety diagram over speed and heading, the
 * speed-loss curves; Szelangiewicz & Zelazny). Each picture is drawn by GMT
 * in a child process, so that a failure or crash in GMT or Ghostscript is an
 * error of the call, never the caller's end, and written atomically: PNG or
 * PDF by the path's extension. Nothing is fetched at run time: the
 * coastlines are GSHHG's, installed with GMT.
 * Layer: report
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_DRAW_H
#define ZERMELO_DRAW_H

#include "zermelo/audit.h"
#include "zermelo/error.h"
#include "zermelo/forecast.h"
#include "zermelo/seakeeping.h"
#include "zermelo/ship.h"
#include "zermelo/voyage.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum zm_image_format { ZM_IMAGE_PNG = 0, ZM_IMAGE_PDF } zm_image_format;

/* The format of an image path by its extension (.png, .pdf; any case);
 * another is ZM_EINVAL naming the path. */
int zm_image_format_parse(const char *path, zm_image_format *out, zm_error *err);

/* Before anything is computed: the image (or report) path's directory
 * exists and can be written (ZM_EIO naming it otherwise), so that a long
 * search is not lost to a typing error. */
int zm_draw_check_path(const char *path, zm_error *err);

/* From a fatal-signal handler (the caller ended by SIGINT, SIGTERM or
 * SIGHUP while drawing): ends every child drawing a picture, with its
 * Ghostscript (SIGKILL to its process group), reaps it and removes its
 * temporary directory ($TMPDIR/zermelo-draw-*), so that a killed program
 * leaves none. Only async-signal-safe calls (kill, waitpid, open,
 * getdents64, unlinkat, rmdir, close). */
void zm_draw_abort_all(void);

/* Progress of a drawing of many pictures (frames): what, and the fraction
 * done (0..1); called from the calling thread. NULL: none. */
typedef void (*zm_draw_progress)(void *user, const char *what, double fraction);

/* A route on a map or a plot. */
typedef struct zm_draw_route {
    const zm_voyage *voyage;
    /* the legend's text; NULL: voyage->name. Routes of one text share one
     * entry (the first's colour) and are drawn thinner, beneath the routes
     * of a text of their own (an ensemble's many member optima). */
    const char *label;
    unsigned rgb; /* 0xRRGGBB; 0: zm_draw_route_colour(voyage->name, index) */
} zm_draw_route;

/* The colour of a route by its name, the same on every picture: "minimum
 * time" red, "minimum fuel" green, "great circle" blue, "great circle, same
 * arrival" light blue, "rhumb line" purple, "sailed" black; any other name
 * the index-th of a fixed palette. */
unsigned zm_draw_route_colour(const char *name, int index);

/* A marked point on a map. */
typedef enum zm_map_mark {
    ZM_MARK_DEPARTURE = 0,
    ZM_MARK_WAYPOINT,
    ZM_MARK_DESTINATION,
    ZM_MARK_WARNING, /* a seakeeping warning (an audit's exceedance) */
    ZM_MARK_DANGER,  /* a seakeeping limit exceeded */
    ZM_MARK_BLOCKED  /* where a baseline is blocked */
} zm_map_mark;

typedef struct zm_map_point {
    double lat_deg, lon_deg;
    zm_map_mark mark;
    const char *label; /* NULL: none */
} zm_map_point;

typedef struct zm_map_request {
    int nroutes;
    const zm_draw_route *routes;
    /* The field the ship meets: Hs as colour, wind (and current, where the
     * forecast has it) as arrows, at t_s. NULL: routes and coast only. */
    const zm_forecast *forecast;
    /* The frame's time [s since 1970 UTC]: the field at t_s and each route's
     * ship position at t_s (interpolated along its legs; before the
     * departure at the departure, after the arrival at the destination).
     * NaN: no field and no positions (the routes alone). */
    double t_s;
    /* The region [deg]; all four 0: the routes' extent with a margin of a
     * tenth of it (at least 2 deg), widened about its centre where the map
     * would be taller than 5:4 or flatter than 1:4 (zm_map_layout has the
     * region drawn). Longitudes may run past 180 (a route across the
     * antimeridian). */
    double lat_min_deg, lat_max_deg, lon_min_deg, lon_max_deg;
    int width_px; /* PNG width (<= 0: 1200); a PDF has the same size at 150 dpi */
    int npoints;
    const zm_map_point *points;
    const char *title; /* NULL: none; the frame's time is added when t_s is given */
    /* 1: the first route drawn over all the others (an ensemble's
     * recommended one); 0: each route over those before it. Routes that
     * share a legend text (zm_draw_route.label) are drawn beneath either
     * way. */
    int first_on_top;
} zm_map_request;

/* Where the map lies in a PNG: for the report's overlays and for tests
 * that find a route's colour at a known position. The map is Mercator on
 * the WGS-84 ellipsoid (GMT -JM); x to the east, y down from the image's
 * top; pixel (i, j) covers [i, i+1) x [j, j+1). */
typedef struct zm_map_layout {
    double lat_min_deg, lat_max_deg, lon_min_deg, lon_max_deg; /* the region drawn */
    int width_px, height_px;                                   /* the whole image */
    double frame_left_px, frame_top_px;                        /* the map frame's top-left */
    double frame_width_px, frame_height_px;
} zm_map_layout;

/* The layout a map of rq would have (its region and page), without
 * drawing: so that a caller reads the forecast over the map's region
 * before drawing it. ZM_EINVAL for a request zm_draw_map refuses. */
int zm_map_layout_of(const zm_map_request *rq, zm_map_layout *layout, zm_error *err);

/* Draws one map to path (PNG or PDF). layout, if non-NULL, receives where
 * the map lies (for a PDF: in pixels at 150 dpi). */
int zm_draw_map(const zm_map_request *rq, const char *path, zm_map_layout *layout, zm_error *err);

/* Draws nframes maps at t0_s, t0_s + step_s, ... (rq->t_s is ignored) to
 * paths made from path_format with the frame's index (printf "%d",
 * e.g. "dir/frame-%03d.png"), on up to nthreads child processes at once
 * (<= 0: 2), every frame over the same region. Progress after each frame. */
int zm_draw_map_frames(const zm_map_request *rq, double t0_s, double step_s, int nframes,
                       const char *path_format, int nthreads, zm_draw_progress progress, void *user,
                       zm_error *err);

/* ---- Plots along a route ----------------------------------------------- */

/* Each criterion of a route's legs as a fraction of its limit (value /
 * limit), at each leg's speed through water and heading in the sea it met
 * (zm_seakeeping_evaluate), on the ship's criteria set. */
typedef struct zm_route_seakeeping {
    int nlegs;
    int enabled[ZM_CRIT_COUNT];
    double warning_fraction[ZM_CRIT_COUNT]; /* warning / limit */
    double *fraction;                       /* nlegs x ZM_CRIT_COUNT, row per leg; NaN where
                                               the leg met no waves or the criterion is off */
} zm_route_seakeeping;

/* criteria_set: as zm_leg_config.criteria_set (0: the ship file's). */
int zm_route_seakeeping_compute(const zm_ship *ship, int condition, int criteria_set,
                                const zm_voyage *v, zm_route_seakeeping *out, zm_error *err);
void zm_route_seakeeping_free(zm_route_seakeeping *s); /* NULL-safe */

typedef enum zm_plot_kind {
    ZM_PLOT_WEATHER = 0, /* Hs [m] and wind speed [m/s] met, against time */
    ZM_PLOT_SPEED,       /* speed through water and over ground [kn] */
    ZM_PLOT_POWER,       /* brake power [kW] and propeller revolutions [rpm] */
    ZM_PLOT_FUEL,        /* cumulative fuel [t] */
    ZM_PLOT_SEAKEEPING,  /* each criterion / its limit, with the warning and limit lines */
    ZM_PLOT_AUDIT_SPEED, /* an audit: model against reported speed, leg by leg */
    ZM_PLOT_AUDIT_FUEL,  /* an audit: model against reported fuel, cumulative */
    ZM_PLOT_COUNT
} zm_plot_kind;

const char *zm_plot_kind_name(zm_plot_kind k); /* "weather", "speed", ... */
int zm_plot_kind_parse(const char *name, zm_plot_kind *out, zm_error *err);

typedef struct zm_plot_request {
    zm_plot_kind kind;
    int nroutes; /* the routes, on one set of axes (a comparison) */
    const zm_draw_route *routes;
    const zm_route_seakeeping *seakeeping; /* ZM_PLOT_SEAKEEPING: one per route */
    const zm_audit_report *audit;          /* ZM_PLOT_AUDIT_*: the audit */
    int width_px, height_px;               /* <= 0: 1200 x 500 */
    const char *title;                     /* NULL: the kind's own */
} zm_plot_request;

int zm_draw_plot(const zm_plot_request *rq, const char *path, zm_error *err);

/* ---- PRESTAT's figures ------------------------------------------------- */

/* The safety diagram (PRESTAT's Fig. 1): the seakeeping status over speed
 * (radius) and heading (angle, clockwise from north as the ship steers,
 * the waves' direction marked) in one sea state, in polar form. */
typedef struct zm_safety_diagram {
    int nspeed, nheading;
    const double *speed_mps;    /* nspeed, ascending */
    const double *heading_rad;  /* nheading, ascending in [0, 2 pi] */
    const zm_sk_status *status; /* nspeed x nheading, row per speed */
    double wave_from_rad, hs_m, t1_s;
    const char *title; /* a line under the legend's head "Safety diagram" (the ship,
                          the case); NULL: none. Hs and T1 follow it */
} zm_safety_diagram;

int zm_draw_safety_diagram(const zm_safety_diagram *d, const char *path, zm_error *err);

/* Curves of one quantity against another (PRESTAT's Fig. 4, the speed-loss
 * curves: attainable speed against Hs, a curve per wave direction). */
typedef struct zm_curves {
    int nx;
    const double *x; /* nx, ascending */
    int ncurves;
    const double *y; /* ncurves x nx, row per curve; NaN where there is no value */
    const char *const *curve_labels;
    const char *x_label, *y_label, *title;
} zm_curves;

int zm_draw_curves(const zm_curves *c, const char *path, zm_error *err);

/* ---- Distributions over an ensemble, series over departures -------------- */

/* One row of a distribution plot: a candidate route's values over the
 * members (e.g. duration [h]): a box from P10 to P90, P50 as a thick line
 * in the row's colour, the mean as a black-edged white circle, a whisker
 * from P90 to the worst member, which is marked with a cross. */
typedef struct zm_dist_row {
    const char *label;
    unsigned rgb; /* 0xRRGGBB */
    double p10, p50, p90, mean, worst;
    int highlight; /* 1: drawn bold (the recommended row) */
} zm_dist_row;

typedef struct zm_dist_plot {
    int nrows; /* 1 .. 64, drawn top to bottom (56 px a row; 28 beyond 12 rows) */
    const zm_dist_row *rows;
    const char *x_label, *title;
} zm_dist_plot;

/* Where the plot lies in its PNG: a fixed page of width_px x height_px
 * (150 dpi, no cropping); the frame's box in pixels from the top-left;
 * x_min..x_max the data range across the frame; row k's centre at
 * row_centre_px(k) = frame_top_px + (k + 0.5) frame_height_px / nrows. */
typedef struct zm_dist_layout {
    int width_px, height_px;
    double frame_left_px, frame_top_px, frame_width_px, frame_height_px;
    double x_min, x_max;
} zm_dist_layout;

int zm_dist_plot_layout(const zm_dist_plot *p, zm_dist_layout *out, zm_error *err);
int zm_draw_distribution(const zm_dist_plot *p, const char *path, zm_error *err);

/* A quantity against departure time (a departure window): points joined by
 * a line in rgb, NaN a gap; the marked point (the recommended departure,
 * -1: none) circled in red with a vertical line. The same fixed page as
 * the plots (1200 x 400 px); the layout's x in s since 1970 UTC.
 * Where box is given, each point also has a distribution over an ensemble
 * drawn upright at its time as zm_dist_row's are across (a P10-P90 box in
 * the tint of rgb, P50 bar, mean circle, whisker to the worst member's
 * cross; the marked one bold; box[i].label, rgb and highlight unused; a
 * point whose P10, P50, P90 or mean is not finite has no box), each box
 * 0.6 of the least spacing of the times wide (6 h for a single point); the
 * layout's y range holds the boxes. has_limit: a dashed line at y_limit
 * in the limit red (e.g. the largest exceedance probability allowed). */
typedef struct zm_series_plot {
    int n; /* >= 1 */
    const double *t_s, *y;
    int marked;
    unsigned rgb;
    const char *y_label, *title;
    const zm_dist_row *box; /* NULL: none; else n rows */
    int has_limit;
    double y_limit;
} zm_series_plot;

int zm_series_plot_layout(const zm_series_plot *p, zm_dist_layout *out, double *y_min,
                          double *y_max, zm_error *err);
int zm_draw_series(const zm_series_plot *p, const char *path, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
