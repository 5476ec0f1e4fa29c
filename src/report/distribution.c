/* Distributions over an ensemble (a box per candidate route: P10-P90, P50,
 * the mean and the worst member; Tukey's box plot, Exploratory Data
 * Analysis, Addison-Wesley 1977, ch. 2, pp. 39-41; here with percentile
 * hinges: P10 and P90 in place of the quartiles) and a quantity against
 * departure time with the recommended departure marked, drawn with GMT
 * (Wessel et al. 2019) on the fixed page of plot_internal.h.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/draw.h"

#include "gmt_run.h"
#include "plot_internal.h"

#define D_WIDTH_PX 1200
#define D_ROW_PX 56   /* a row's height; half that beyond 12 rows (a large ensemble) */
#define D_LEFT_CM 4.2 /* the rows' labels */
#define D_RIGHT_CM 0.6
#define D_TOP_CM 1.1
#define D_BOTTOM_CM 1.5
#define S_HEIGHT_PX 400
#define S_BOTTOM_CM 1.9 /* two lines of time annotations and the label */
#define S_LEFT_CM 2.0

static void rgb_text(char *dst, size_t n, unsigned rgb)
{
    snprintf(dst, n, "%u/%u/%u", (rgb >> 16) & 255u, (rgb >> 8) & 255u, rgb & 255u);
}

static int row_px(int nrows)
{
    return nrows > 12 ? D_ROW_PX / 2 : D_ROW_PX;
}

static int check_dist(const zm_dist_plot *p, zm_error *err)
{
    if (!p || p->nrows < 1 || p->nrows > 64 || !p->rows)
        return zm_error_set(err, ZM_EINVAL, "distribution: 1 to 64 rows");
    for (int k = 0; k < p->nrows; k++) {
        const zm_dist_row *r = &p->rows[k];
        if (!isfinite(r->p10) || !isfinite(r->p50) || !isfinite(r->p90) || !isfinite(r->mean) ||
            !(r->p10 <= r->p50 && r->p50 <= r->p90))
            return zm_error_set(err, ZM_EINVAL,
                                "distribution: row %d: P10 <= P50 <= P90 and the mean must be "
                                "finite",
                                k + 1);
    }
    return ZM_OK;
}

int zm_dist_plot_layout(const zm_dist_plot *p, zm_dist_layout *out, zm_error *err)
{
    int rc = check_dist(p, err);
    if (rc)
        return rc;
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < p->nrows; k++) {
        const zm_dist_row *r = &p->rows[k];
        lo = fmin(lo, fmin(r->p10, r->mean));
        hi = fmax(hi, fmax(r->p90, r->mean));
        if (isfinite(r->worst)) /* an infinite worst (blocked): drawn to the edge */
            hi = fmax(hi, r->worst);
    }
    double pad = hi > lo ? 0.06 * (hi - lo) : fmax(1, 0.02 * fabs(lo));
    out->width_px = D_WIDTH_PX;
    out->height_px =
        (int)lround((D_TOP_CM + D_BOTTOM_CM) / ZM_PLOT_CM_PER_PX) + row_px(p->nrows) * p->nrows;
    out->frame_left_px = D_LEFT_CM / ZM_PLOT_CM_PER_PX;
    out->frame_top_px = D_TOP_CM / ZM_PLOT_CM_PER_PX;
    out->frame_width_px = D_WIDTH_PX - (D_LEFT_CM + D_RIGHT_CM) / ZM_PLOT_CM_PER_PX;
    out->frame_height_px = out->height_px - (D_TOP_CM + D_BOTTOM_CM) / ZM_PLOT_CM_PER_PX;
    out->x_min = lo - pad;
    out->x_max = hi + pad;
    return ZM_OK;
}

/* One row's shapes: rows from the top (y = nrows - k - 0.5 in the frame's
 * 0..nrows). */
static int dist_row(void *api, const zm_dist_plot *p, const zm_dist_layout *L, int k, zm_error *err)
{
    const zm_dist_row *r = &p->rows[k];
    double y = p->nrows - k - 0.5, hb = r->highlight ? 0.32 : 0.24;
    double worst = isfinite(r->worst) ? r->worst : L->x_max;
    char col[32], tint[32];
    rgb_text(col, sizeof col, r->rgb);
    /* the box's fill: the colour mixed 3:1 with white, so that the P50 bar
     * in the full colour stands out of it */
    unsigned t = 0;
    for (int sh = 0; sh <= 16; sh += 8)
        t |= ((((r->rgb >> sh) & 255u) + 3u * 255u) / 4u) << sh;
    rgb_text(tint, sizeof tint, t);
    FILE *f = fopen("box.txt", "w");
    if (!f)
        return zm_error_set(err, ZM_EIO, "distribution: cannot write a table");
    fprintf(f, "%.10g %.10g\n%.10g %.10g\n%.10g %.10g\n%.10g %.10g\n%.10g %.10g\n", r->p10, y - hb,
            r->p90, y - hb, r->p90, y + hb, r->p10, y + hb, r->p10, y - hb);
    fclose(f);
    double wh[4] = {r->p90, y, worst, y}, med[4] = {r->p50, y - hb, r->p50, y + hb};
    double mean[2] = {r->mean, y}, wp[2] = {worst, y};
    int rc = zm_gmt_table("whisker.txt", wh, 2, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot", "whisker.txt -W1.2p,%s " ZM_PLOT_PARS, col);
    if (!rc) /* the box: the tint, edged in the colour */
        rc = zm_gmt_call(api, err, "plot", "box.txt -G%s -W%.1fp,%s " ZM_PLOT_PARS, tint,
                         r->highlight ? 2.5 : 1.2, col);
    if (!rc)
        rc = zm_gmt_table("worst.txt", wp, 1, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot", "worst.txt -Sx0.3c -W1.5p,%s " ZM_PLOT_PARS, col);
    if (!rc)
        rc = zm_gmt_table("mean.txt", mean, 1, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot", "mean.txt -Sc0.22c -Gwhite -W1p,black " ZM_PLOT_PARS);
    if (!rc) /* P50 last: on top of the mean where they coincide */
        rc = zm_gmt_table("median.txt", med, 2, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot", "median.txt -W%.1fp,%s " ZM_PLOT_PARS,
                         r->highlight ? 5.0 : 4.0, col);
    return rc;
}

static int dist_fn(void *api, void *user, zm_error *err)
{
    const zm_dist_plot *p = user;
    zm_dist_layout L;
    int rc = zm_dist_plot_layout(p, &L, err);
    if (!rc)
        rc = zm_plot_page(api, err, L.width_px, L.height_px);
    char xl[100], t[300];
    zm_plot_text(xl, sizeof xl, p->x_label ? p->x_label : "");
    zm_plot_text(t, sizeof t, p->title ? p->title : "");
    if (!rc)
        rc = zm_gmt_call(api, err, "basemap",
                         "-R%.10g/%.10g/0/%d -JX%.4fc/%.4fc -X%.2fc -Y%.2fc -Bxafg+l\"%s\" "
                         "-By0 -BWSen%s%s%s " ZM_PLOT_PARS,
                         L.x_min, L.x_max, p->nrows, L.frame_width_px * ZM_PLOT_CM_PER_PX,
                         L.frame_height_px * ZM_PLOT_CM_PER_PX, D_LEFT_CM, D_BOTTOM_CM, xl,
                         t[0] ? "+t\"" : "", t, t[0] ? "\"" : "");
    for (int k = 0; k < p->nrows && !rc; k++)
        rc = dist_row(api, p, &L, k, err);
    FILE *f = rc ? NULL : fopen("labels.txt", "w");
    if (!rc && !f)
        return zm_error_set(err, ZM_EIO, "distribution: cannot write the labels");
    for (int k = 0; f && k < p->nrows; k++) {
        char lab[120];
        zm_plot_text(lab, sizeof lab, p->rows[k].label ? p->rows[k].label : "");
        fprintf(f, "%.10g %.10g %s\n", L.x_min, p->nrows - k - 0.5, lab);
    }
    if (f && fclose(f) != 0)
        return zm_error_set(err, ZM_EIO, "distribution: cannot write the labels");
    if (!rc)
        rc = zm_gmt_call(api, err, "text", "labels.txt -F+f9p+jRM -D-0.2c/0c -N " ZM_PLOT_PARS);
    return rc;
}

int zm_draw_distribution(const zm_dist_plot *p, const char *path, zm_error *err)
{
    zm_image_format fmt;
    int rc = zm_image_format_parse(path, &fmt, err);
    if (!rc)
        rc = check_dist(p, err);
    zm_dist_plot copy = rc ? (zm_dist_plot){0} : *p;
    if (!rc)
        rc = zm_gmt_figure(path, ZM_PLOT_CONVERT, dist_fn, &copy, err);
    return rc;
}

/* ---- a quantity against departure time ---------------------------------- */

/* Point i's box is drawn (zm_series_plot.box): its P10, P50, P90 and mean
 * finite. */
static int box_drawn(const zm_series_plot *p, int i)
{
    const zm_dist_row *b = p->box ? &p->box[i] : NULL;
    return b && isfinite(b->p10) && isfinite(b->p50) && isfinite(b->p90) && isfinite(b->mean);
}

/* Half a box's width [s]: 0.3 of the least spacing of the times, 3 h for
 * one point. */
static double box_half_s(const zm_series_plot *p)
{
    double g = INFINITY;
    for (int i = 1; i < p->n; i++)
        g = fmin(g, p->t_s[i] - p->t_s[i - 1]);
    return isfinite(g) ? 0.3 * g : 3 * 3600.0;
}

int zm_series_plot_layout(const zm_series_plot *p, zm_dist_layout *out, double *y_min,
                          double *y_max, zm_error *err)
{
    if (!p || p->n < 1 || !p->t_s || !p->y || p->marked >= p->n)
        return zm_error_set(err, ZM_EINVAL, "series: at least one point (marked: an index)");
    double lo = INFINITY, hi = -INFINITY, t0 = p->t_s[0], t1 = p->t_s[p->n - 1];
    for (int i = 0; i < p->n; i++) {
        if (!isfinite(p->t_s[i]) || (i > 0 && !(p->t_s[i] > p->t_s[i - 1])))
            return zm_error_set(err, ZM_EINVAL, "series: times finite and ascending (point %d)",
                                i + 1);
        if (isfinite(p->y[i])) {
            lo = fmin(lo, p->y[i]);
            hi = fmax(hi, p->y[i]);
        }
        if (!box_drawn(p, i))
            continue;
        const zm_dist_row *b = &p->box[i];
        if (!(b->p10 <= b->p50 && b->p50 <= b->p90))
            return zm_error_set(err, ZM_EINVAL, "series: point %d: P10 <= P50 <= P90", i + 1);
        lo = fmin(lo, fmin(b->p10, b->mean));
        hi = fmax(hi, fmax(b->p90, b->mean));
        if (isfinite(b->worst))
            hi = fmax(hi, b->worst);
    }
    if (!(hi >= lo))
        return zm_error_set(err, ZM_EINVAL, "series: no finite values to plot");
    if (p->has_limit && isfinite(p->y_limit)) {
        lo = fmin(lo, p->y_limit);
        hi = fmax(hi, p->y_limit);
    }
    double pad = hi > lo ? 0.08 * (hi - lo) : fmax(1, 0.05 * fabs(lo));
    double tpad = t1 > t0 ? 0.03 * (t1 - t0) : 3 * 3600.0;
    if (p->box) /* room for the first and last boxes */
        tpad = fmax(tpad, 1.5 * box_half_s(p));
    out->width_px = D_WIDTH_PX;
    out->height_px = S_HEIGHT_PX;
    out->frame_left_px = S_LEFT_CM / ZM_PLOT_CM_PER_PX;
    out->frame_top_px = D_TOP_CM / ZM_PLOT_CM_PER_PX;
    out->frame_width_px = D_WIDTH_PX - (S_LEFT_CM + D_RIGHT_CM) / ZM_PLOT_CM_PER_PX;
    out->frame_height_px = S_HEIGHT_PX - (D_TOP_CM + S_BOTTOM_CM) / ZM_PLOT_CM_PER_PX;
    out->x_min = round(t0 - tpad); /* whole seconds, as -R has them */
    out->x_max = round(t1 + tpad);
    *y_min = lo - pad;
    *y_max = hi + pad;
    return ZM_OK;
}

/* Point i's box upright at its time (x in s, -f0t), as dist_row draws a
 * row's across: whisker, tinted box edged in the colour, worst cross, mean
 * circle, P50 bar last. */
static int series_box(void *api, const zm_series_plot *p, int i, double hw, zm_error *err)
{
    const zm_dist_row *b = &p->box[i];
    int bold = i == p->marked;
    double t = p->t_s[i], worst = isfinite(b->worst) ? b->worst : b->p90;
    char col[32], tint[32];
    rgb_text(col, sizeof col, p->rgb);
    unsigned tn = 0; /* the colour mixed 3:1 with white, as dist_row's */
    for (int sh = 0; sh <= 16; sh += 8)
        tn |= ((((p->rgb >> sh) & 255u) + 3u * 255u) / 4u) << sh;
    rgb_text(tint, sizeof tint, tn);
    double box[10] = {t - hw, b->p10, t + hw, b->p10, t + hw,
                      b->p90, t - hw, b->p90, t - hw, b->p10};
    double wh[4] = {t, b->p90, t, worst}, med[4] = {t - hw, b->p50, t + hw, b->p50};
    double mean[2] = {t, b->mean}, wp[2] = {t, worst};
    int rc = zm_gmt_table("whisker.txt", wh, 2, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot", "whisker.txt -f0t -W1.2p,%s " ZM_PLOT_PARS, col);
    if (!rc)
        rc = zm_gmt_table("box.txt", box, 5, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot", "box.txt -f0t -G%s -W%.1fp,%s " ZM_PLOT_PARS, tint,
                         bold ? 2.5 : 1.2, col);
    if (!rc && isfinite(b->worst) && !(rc = zm_gmt_table("worst.txt", wp, 1, 2, err)))
        rc = zm_gmt_call(api, err, "plot", "worst.txt -f0t -Sx0.3c -W1.5p,%s " ZM_PLOT_PARS, col);
    if (!rc)
        rc = zm_gmt_table("mean.txt", mean, 1, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot",
                         "mean.txt -f0t -Sc0.22c -Gwhite -W1p,black " ZM_PLOT_PARS);
    if (!rc)
        rc = zm_gmt_table("median.txt", med, 2, 2, err);
    if (!rc)
        rc = zm_gmt_call(api, err, "plot", "median.txt -f0t -W%.1fp,%s " ZM_PLOT_PARS,
                         bold ? 5.0 : 4.0, col);
    return rc;
}

static int series_fn(void *api, void *user, zm_error *err)
{
    const zm_series_plot *p = user;
    zm_dist_layout L;
    double y0, y1;
    int rc = zm_series_plot_layout(p, &L, &y0, &y1, err);
    if (!rc)
        rc = zm_plot_page(api, err, L.width_px, L.height_px);
    char yl[100], t[300], col[32];
    zm_plot_text(yl, sizeof yl, p->y_label ? p->y_label : "");
    zm_plot_text(t, sizeof t, p->title ? p->title : "");
    rgb_text(col, sizeof col, p->rgb);
    /* the time axis as plot.c's: an annotation every h hours, dates below */
    static const int hours[] = {1, 2, 3, 6, 12, 24, 48, 96, 168, 336};
    double fw_cm = L.frame_width_px * ZM_PLOT_CM_PER_PX, span_h = (L.x_max - L.x_min) / 3600;
    int h = 336;
    for (size_t i = 0; i < sizeof hours / sizeof hours[0]; i++)
        if (span_h / hours[i] <= fw_cm / 1.6) {
            h = hours[i];
            break;
        }
    char xb[160];
    if (h < 24)
        snprintf(xb, sizeof xb, "-Bpxa%dHf%dh+l\"departure [UTC]\" -Bsxa1D", h, h >= 6 ? h / 6 : 1);
    else
        snprintf(xb, sizeof xb, "-Bpxa%dDf%dh+l\"departure [UTC]\"", h / 24, h >= 96 ? 24 : 6);
    if (!rc)
        rc = zm_gmt_call(api, err, "basemap",
                         "-R%.0ft/%.0ft/%.10g/%.10g -JX%.4fc/%.4fc -X%.2fc -Y%.2fc %s "
                         "-Byafg+l\"%s\" -BWSen%s%s%s " ZM_PLOT_PARS,
                         L.x_min, L.x_max, y0, y1, L.frame_width_px * ZM_PLOT_CM_PER_PX,
                         L.frame_height_px * ZM_PLOT_CM_PER_PX, S_LEFT_CM, S_BOTTOM_CM, xb, yl,
                         t[0] ? "+t\"" : "", t, t[0] ? "\"" : "");
    double *xy = rc ? NULL : malloc((size_t)p->n * 2 * sizeof *xy);
    if (!rc && !xy)
        return zm_error_set(err, ZM_ENOMEM, "series: out of memory");
    for (int i = 0; xy && i < p->n; i++) {
        xy[2 * i] = p->t_s[i];
        xy[2 * i + 1] = p->y[i];
    }
    if (!rc && p->marked >= 0 && isfinite(p->y[p->marked])) {
        double v[4] = {p->t_s[p->marked], y0, p->t_s[p->marked], y1};
        if (!(rc = zm_gmt_table("mark.txt", v, 2, 2, err)))
            rc = zm_gmt_call(api, err, "plot", "mark.txt -f0t -W1p,%u/%u/%u,- " ZM_PLOT_PARS,
                             (ZM_PLOT_LIMIT_RGB >> 16), (ZM_PLOT_LIMIT_RGB >> 8) & 255u,
                             ZM_PLOT_LIMIT_RGB & 255u);
    }
    if (!rc && p->has_limit && isfinite(p->y_limit)) {
        double v[4] = {L.x_min, p->y_limit, L.x_max, p->y_limit};
        if (!(rc = zm_gmt_table("limit.txt", v, 2, 2, err)))
            rc = zm_gmt_call(api, err, "plot", "limit.txt -f0t -W1.2p,%u/%u/%u,- " ZM_PLOT_PARS,
                             (ZM_PLOT_LIMIT_RGB >> 16), (ZM_PLOT_LIMIT_RGB >> 8) & 255u,
                             ZM_PLOT_LIMIT_RGB & 255u);
    }
    double hw = p->box ? box_half_s(p) : 0;
    for (int i = 0; !rc && p->box && i < p->n; i++)
        if (box_drawn(p, i))
            rc = series_box(api, p, i, hw, err);
    if (!rc && !(rc = zm_gmt_table("series.txt", xy, p->n, 2, err)))
        rc = zm_gmt_call(api, err, "plot", "series.txt -f0t -W%s,%s " ZM_PLOT_PARS,
                         p->box ? "0.8p" : "1.5p", col);
    if (!rc && !p->box) /* with boxes, the line alone: the mean circles stay white */
        rc = zm_gmt_call(api, err, "plot", "series.txt -f0t -Sc0.2c -G%s " ZM_PLOT_PARS, col);
    if (!rc && p->marked >= 0 && isfinite(p->y[p->marked])) {
        double v[2] = {p->t_s[p->marked], p->y[p->marked]};
        if (!(rc = zm_gmt_table("best.txt", v, 1, 2, err)))
            rc = zm_gmt_call(api, err, "plot", "best.txt -f0t -Sc0.45c -W2p,%u/%u/%u " ZM_PLOT_PARS,
                             (ZM_PLOT_LIMIT_RGB >> 16), (ZM_PLOT_LIMIT_RGB >> 8) & 255u,
                             ZM_PLOT_LIMIT_RGB & 255u);
    }
    free(xy);
    return rc;
}

int zm_draw_series(const zm_series_plot *p, const char *path, zm_error *err)
{
    zm_image_format fmt;
    zm_dist_layout L;
    double a, b;
    int rc = zm_image_format_parse(path, &fmt, err);
    if (!rc)
        rc = zm_series_plot_layout(p, &L, &a, &b, err);
    zm_series_plot copy = rc ? (zm_series_plot){0} : *p;
    if (!rc)
        rc = zm_gmt_figure(path, ZM_PLOT_CONVERT, series_fn, &copy, err);
    return rc;
}
