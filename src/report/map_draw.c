/* Maps: the drawing of one planned map by GMT in its child process (the
 * modules grdimage, coast, plot, text, legend, colorbar and basemap of
 * Wessel et al. 2019), layer by layer: the Hs field, wind and current
 * arrows, land, routes, marks, ships, frame, legend, scales and title.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/forecast.h"

#include "gmt_run.h"
#include "map_plan.h"

/* The Hs scale, 1 m bands from 0 to ZM_MAP_HS_MAX_M: pale blue for calm
 * seas through green and yellow to orange, red and mauve for the storm's.
 * A design choice of this map (no standard prescribes one), pale enough
 * that the routes' saturated colours stand out over it; fixed, so that
 * frames and voyages compare. */
static const unsigned hs_band[ZM_MAP_HS_MAX_M] = {0xe8f1fa, 0xcfe3f3, 0xb3d3ec, 0xa6dcd0,
                                                  0xc4e8a9, 0xe6f0a0, 0xfde58c, 0xfdc47a,
                                                  0xf9a36c, 0xf28672, 0xe2729a, 0xc46fb6};
#define HS_ABOVE 0xa05aa8 /* above the scale */
#define NO_DATA "235/235/235"
#define SEA "#e8f1fa" /* without a field: the calmest band */
#define LAND "#d9d0c1"
#define LAKE "#dbe7ef"
#define WIND_PEN "#303030"
#define CURRENT_PEN "#00796b"

/* Reference speeds of the arrows' scales and the speeds that fill a grid
 * cell of arrows (54 px at 1200 px: map_field.c). */
#define WIND_REF_MPS 20.0
#define WIND_FULL_MPS 25.0
#define CURRENT_REF_MPS 1.0
#define CURRENT_FULL_MPS 1.5

static void rgb_text(unsigned rgb, char *buf, size_t n)
{
    snprintf(buf, n, "%u/%u/%u", (rgb >> 16) & 255u, (rgb >> 8) & 255u, rgb & 255u);
}

static int write_cpt(const char *name, zm_error *err)
{
    FILE *f = fopen(name, "w");
    if (!f)
        return zm_error_set(err, ZM_EIO, "map: cannot write %s", name);
    char c[32];
    for (int k = 0; k < ZM_MAP_HS_MAX_M; k++) {
        rgb_text(hs_band[k], c, sizeof c);
        fprintf(f, "%d %s %d %s\n", k, c, k + 1, c);
    }
    rgb_text(hs_band[0], c, sizeof c);
    fprintf(f, "B %s\n", c);
    rgb_text(HS_ABOVE, c, sizeof c);
    fprintf(f, "F %s\nN %s\n", c, NO_DATA);
    return fclose(f) == 0 ? ZM_OK : zm_error_set(err, ZM_EIO, "map: cannot write %s", name);
}

/* Text for GMT's text and legend: '@' (GMT's escape) doubled, UTF-8 letters
 * of Latin-1 as GMT's octal codes (its ISOLatin1+ encoding), dashes as '-'
 * and single quotes as an apostrophe, other characters '?'. */
static void put_text(FILE *f, const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    for (; *u; u++) {
        if (*u == '@')
            fputs("@@", f);
        else if (*u < 0x80)
            fputc(*u >= 0x20 ? *u : ' ', f);
        else if ((*u == 0xc2 || *u == 0xc3) && (u[1] & 0xc0) == 0x80) {
            unsigned cp = ((*u & 0x1fu) << 6) | (u[1] & 0x3fu);
            if (cp >= 0xa0)
                fprintf(f, "\\%03o", cp);
            else
                fputc('?', f);
            u++;
        } else if (*u == 0xe2 && u[1] == 0x80 && u[2] >= 0x90 && u[2] <= 0x95) {
            fputc('-', f); /* U+2010..2015, hyphens and dashes */
            u += 2;
        } else if (*u == 0xe2 && u[1] == 0x80 && (u[2] == 0x98 || u[2] == 0x99)) {
            fputc('\'', f); /* U+2018, 2019, single quotes */
            u += 2;
        } else if ((*u & 0xc0) != 0x80)
            fputc('?', f);
    }
}

static int settings(void *api, const zm_map_plan *p, zm_error *err)
{
    const zm_map_layout *L = &p->lay;
    double s = p->scale;
    double bottom = L->height_px - L->frame_top_px - L->frame_height_px;
    return zm_gmt_call(
        api, err, "set",
        "PS_MEDIA %.6fix%.6fi PS_PAGE_ORIENTATION portrait PS_PAGE_COLOR white "
        "MAP_ORIGIN_X %.6fi MAP_ORIGIN_Y %.6fi MAP_FRAME_TYPE plain MAP_FRAME_PEN %.3fp,black "
        "FONT_ANNOT_PRIMARY %.2fp,Helvetica,black FONT_LABEL %.2fp,Helvetica,black "
        "PROJ_LENGTH_UNIT inch MAP_TICK_LENGTH_PRIMARY %.4fi "
        "MAP_TICK_PEN_PRIMARY %.3fp MAP_ANNOT_OFFSET_PRIMARY %.4fi MAP_LABEL_OFFSET %.4fi "
        "COLOR_NAN %s MAP_VECTOR_SHAPE 0.5",
        L->width_px / ZM_MAP_DPI, L->height_px / ZM_MAP_DPI, L->frame_left_px / ZM_MAP_DPI,
        bottom / ZM_MAP_DPI, 1.0 * s, 8.0 * s, 8.0 * s, 0.05 * s, 0.6 * s, 0.04 * s, 0.06 * s,
        NO_DATA);
}

/* -R and -J of the map. */
static void region_proj(const zm_map_plan *p, char *buf, size_t n)
{
    const zm_map_layout *L = &p->lay;
    snprintf(buf, n, "-R%.10g/%.10g/%.10g/%.10g -JM%.6fi", L->lon_min_deg, L->lon_max_deg,
             L->lat_min_deg, L->lat_max_deg, L->frame_width_px / ZM_MAP_DPI);
}

/* -R and -J of the frame in inches from its lower left corner, for what
 * lies around the map (scales, title). */
static void paper_proj(const zm_map_plan *p, char *buf, size_t n)
{
    double w = p->lay.frame_width_px / ZM_MAP_DPI, h = p->lay.frame_height_px / ZM_MAP_DPI;
    snprintf(buf, n, "-R0/%.6f/0/%.6f -JX%.6fi/%.6fi", w, h, w, h);
}

/* GSHHG features smaller than this [km^2] are left out: about a pixel of
 * a map of the resolution's region size (map.c). */
static int coast_area(const zm_map_plan *p)
{
    return p->coast_res == 'l' ? 500 : p->coast_res == 'i' ? 50 : 5;
}

static int draw_field(void *api, const zm_map_plan *p, const char *rj, int *field, zm_error *err)
{
    int rc = zm_map_write_hs_grid(api, p, "hs.nc", field, err);
    if (rc != ZM_OK)
        return rc;
    if (*field) {
        if ((rc = write_cpt("hs.cpt", err)) != ZM_OK)
            return rc;
        rc = zm_gmt_call(api, err, "grdimage", "hs.nc -Chs.cpt %s -nl -E%.0f", rj, ZM_MAP_DPI);
    } else /* the sea in one colour (not basemap's -B+g: in GMT 6.4 through
            * the API, its fill with a later plot -S hides the lines between) */
        rc = zm_gmt_call(api, err, "coast", "%s -D%c+f -A%d -S%s", rj, p->coast_res, coast_area(p),
                         SEA);
    return rc;
}

/* Land over the field and the arrows: GSHHG (Wessel, P. and Smith, W. H. F.
 * 1996, J. Geophys. Res. 101(B4), 8741-8743), features smaller than about
 * a pixel of the map left out. */
static int draw_land(void *api, const zm_map_plan *p, const char *rj, zm_error *err)
{
    return zm_gmt_call(api, err, "coast", "%s -D%c+f -A%d -G%s -C%s -W%.2fp,#707070", rj,
                       p->coast_res, coast_area(p), LAND, LAKE, 0.4 * p->scale);
}

/* Wind (and current, where the forecast has it) arrows; *nwind, *ncur how
 * many were drawn. */
static int draw_arrows(void *api, const zm_map_plan *p, const char *rj, int *nwind, int *ncur,
                       zm_error *err)
{
    double s = p->scale, cell = 54 * s / ZM_MAP_DPI;
    int rc = zm_map_write_arrows(p, ZM_ROLE_WIND_U, ZM_ROLE_WIND_V, 0.9 * cell / WIND_FULL_MPS, 0.5,
                                 0.0, "wind.txt", nwind, err);
    if (rc == ZM_OK && *nwind)
        rc = zm_gmt_call(api, err, "plot", "wind.txt %s -SV%.4fi+e+a40+n%.4fi -W%.2fp,%s -G%s", rj,
                         0.07 * s, 0.25 * s, 0.7 * s, WIND_PEN, WIND_PEN);
    if (rc == ZM_OK)
        rc =
            zm_map_write_arrows(p, ZM_ROLE_CURRENT_U, ZM_ROLE_CURRENT_V,
                                0.9 * cell / CURRENT_FULL_MPS, 0.05, 0.5, "current.txt", ncur, err);
    if (rc == ZM_OK && *ncur)
        rc = zm_gmt_call(api, err, "plot", "current.txt %s -SV%.4fi+e+a40+n%.4fi -W%.2fp,%s -G%s",
                         rj, 0.07 * s, 0.25 * s, 0.7 * s, CURRENT_PEN, CURRENT_PEN);
    return rc;
}

/* The layer line r is drawn in (routes and ships alike): 0 the grouped
 * lines (a label of many: an ensemble's member optima), 1 the others in
 * order, 2 the first with the request's first_on_top. */
static int line_layer(const zm_map_plan *p, int r)
{
    if (p->lines[r].grouped)
        return 0;
    return r == 0 && p->rq->first_on_top ? 2 : 1;
}

static int draw_routes(void *api, const zm_map_plan *p, const char *rj, zm_error *err)
{
    double s = p->scale;
    char name[32], c[32];
    /* by layer: the grouped lines thinner, beneath the others */
    for (int k = 0; k < 3 * p->nlines; k++) {
        int r = k % p->nlines, minor = p->lines[r].grouped;
        if (line_layer(p, r) != k / p->nlines)
            continue;
        const zm_map_line *ln = &p->lines[r];
        snprintf(name, sizeof name, "route%d.txt", r);
        double *xy = malloc((size_t)ln->n * 2 * sizeof *xy);
        if (!xy)
            return zm_error_set(err, ZM_ENOMEM, "map: out of memory");
        for (int i = 0; i < ln->n; i++) {
            xy[2 * i] = ln->lon_deg[i];
            xy[2 * i + 1] = ln->lat_deg[i];
        }
        int rc = zm_gmt_table(name, xy, ln->n, 2, err);
        free(xy);
        rgb_text(ln->rgb, c, sizeof c);
        /* a white casing under the line keeps it apart from the field */
        if (rc == ZM_OK)
            rc = zm_gmt_call(api, err, "plot", "%s %s -W%.2fp,white", name, rj,
                             (minor ? 2.6 : 4.0) * s);
        if (rc == ZM_OK)
            rc = zm_gmt_call(api, err, "plot", "%s %s -W%.2fp,%s", name, rj,
                             (minor ? 1.2 : 2.0) * s, c);
        if (rc != ZM_OK)
            return rc;
    }
    return ZM_OK;
}

/* The marks' symbols: departure square, waypoint circle, destination star,
 * warning yellow and danger red triangle, blocked cross. */
static int draw_points(void *api, const zm_map_plan *p, const char *rj, zm_error *err)
{
    static const char *const sym[6] = {"s0.12i", "c0.07i", "a0.17i", "t0.15i", "t0.15i", "x0.15i"};
    static const char *const fill[6] = {"white", "white", "white", "#ffd700", "#e00000", "-"};
    const zm_map_request *rq = p->rq;
    const zm_map_layout *L = &p->lay;
    double s = p->scale, c = 0.5 * (L->lon_min_deg + L->lon_max_deg);
    int nlab[2] = {0, 0}, rc = ZM_OK;
    /* labels right of their marks, but left of those in the map's east
     * (they would run off the frame into the colour bar) */
    FILE *lab[2] = {fopen("labels-r.txt", "w"), fopen("labels-l.txt", "w")};
    for (int k = 0; k < 6 && rc == ZM_OK && lab[0] && lab[1]; k++) {
        FILE *f = fopen("marks.txt", "w");
        int n = 0;
        if (!f)
            break;
        for (int i = 0; i < rq->npoints; i++) {
            const zm_map_point *pt = &rq->points[i];
            if ((int)pt->mark != k)
                continue;
            double lon = zm_map_lon_near(pt->lon_deg, c);
            fprintf(f, "%.6f %.6f\n", lon, pt->lat_deg);
            n++;
            if (pt->label && *pt->label) {
                int side = (lon - L->lon_min_deg) > 0.7 * (L->lon_max_deg - L->lon_min_deg);
                fprintf(lab[side], "%.6f %.6f ", lon, pt->lat_deg);
                put_text(lab[side], pt->label);
                fputc('\n', lab[side]);
                nlab[side]++;
            }
        }
        if (fclose(f) != 0)
            break;
        double size = atof(sym[k] + 1) * s;
        if (n)
            rc = zm_gmt_call(api, err, "plot", "marks.txt %s -S%c%.4fi -G%s -W%.2fp,black", rj,
                             sym[k][0], size, fill[k], (k == 5 ? 2.0 : 1.0) * s);
    }
    int bad = !lab[0] || !lab[1];
    for (int side = 0; side < 2; side++)
        if (lab[side] && fclose(lab[side]) != 0)
            bad = 1;
    if (rc == ZM_OK && bad)
        rc = zm_error_set(err, ZM_EIO, "map: cannot write the marks' files");
    for (int side = 0; side < 2 && rc == ZM_OK; side++)
        if (nlab[side])
            rc = zm_gmt_call(api, err, "text",
                             "labels-%c.txt %s -F+f%.2fp,Helvetica-Bold,black=~%.2fp,white+j%s "
                             "-D%.4fi/0 -N",
                             side ? 'l' : 'r', rj, 7.5 * s, 1.6 * s, side ? "RM" : "LM",
                             (side ? -0.11 : 0.11) * s);
    return rc;
}

static int draw_ships(void *api, const zm_map_plan *p, const char *rj, zm_error *err)
{
    char c[32];
    for (int k = 0; k < 3 * p->nlines; k++) { /* by layer, as the routes; grouped smaller */
        int r = k % p->nlines;
        const zm_map_line *ln = &p->lines[r];
        if (!ln->has_ship || line_layer(p, r) != k / p->nlines)
            continue;
        double xy[2] = {ln->ship_lon_deg, ln->ship_lat_deg};
        int rc = zm_gmt_table("ship.txt", xy, 1, 2, err);
        rgb_text(ln->rgb, c, sizeof c);
        if (rc == ZM_OK)
            rc = zm_gmt_call(api, err, "plot", "ship.txt %s -Sc%.4fi -G%s -W%.2fp,black", rj,
                             (ln->grouped ? 0.09 : 0.14) * p->scale, c,
                             (ln->grouped ? 0.5 : 0.8) * p->scale);
        if (rc != ZM_OK)
            return rc;
    }
    return ZM_OK;
}

static int draw_legend(void *api, const zm_map_plan *p, const char *rj, zm_error *err)
{
    if (p->nlines == 0)
        return ZM_OK;
    static const char *const corner[4] = {"TL", "TR", "BL", "BR"};
    double s = p->scale;
    FILE *f = fopen("legend.txt", "w");
    if (!f)
        return zm_error_set(err, ZM_EIO, "map: cannot write legend.txt");
    char c[32];
    for (int r = 0; r < p->nlines; r++) {
        if (p->lines[r].grouped && !p->lines[r].first_of_group)
            continue; /* the group's entry is its first line's */
        rgb_text(p->lines[r].rgb, c, sizeof c);
        fprintf(f, "S %.4fi - %.4fi - %.2fp,%s %.4fi ", 0.2 * s, 0.3 * s,
                (p->lines[r].grouped ? 1.5 : 2.5) * s, c, 0.45 * s);
        put_text(f, p->lines[r].label);
        fputc('\n', f);
    }
    if (p->lines[0].has_ship)
        fprintf(f, "S %.4fi c %.4fi 160/160/160 %.2fp,black %.4fi ship at the frame's time\n",
                0.2 * s, 0.14 * s, 0.8 * s, 0.45 * s);
    if (fclose(f) != 0)
        return zm_error_set(err, ZM_EIO, "map: cannot write legend.txt");
    return zm_gmt_call(api, err, "legend", "legend.txt %s -Dj%s+o%.4fi -F+p%.2fp,#606060+gwhite",
                       rj, corner[p->legend_corner], 0.08 * s, 0.6 * s);
}

/* The colour bar, the arrows' scales and the title around the frame. */
static int draw_around(void *api, const zm_map_plan *p, int field, int nwind, int ncur,
                       zm_error *err)
{
    double s = p->scale, fw = p->lay.frame_width_px / ZM_MAP_DPI,
           fh = p->lay.frame_height_px / ZM_MAP_DPI, x0 = fw + 0.14 * s;
    char pj[160];
    paper_proj(p, pj, sizeof pj);
    int rc = ZM_OK;
    if (field)
        rc = zm_gmt_call(api, err, "colorbar",
                         "-Chs.cpt -Dx%.4fi/%.4fi+w%.4fi/%.4fi+jTL+v -Bxa2f1 -By+l\"Hs [m]\"", x0,
                         fh, 0.58 * fh, 0.13 * s);
    FILE *t = fopen("around.txt", "w");
    if (!t)
        return zm_error_set(err, ZM_EIO, "map: cannot write around.txt");
    double cell = 54 * s / ZM_MAP_DPI, y = 0.3 * fh;
    static const char *const file[2] = {"scale-wind.txt", "scale-current.txt"};
    static const char *const pen[2] = {WIND_PEN, CURRENT_PEN};
    const double ref[2] = {WIND_REF_MPS, CURRENT_REF_MPS},
                 full[2] = {WIND_FULL_MPS, CURRENT_FULL_MPS};
    const int n[2] = {nwind, ncur};
    for (int k = 0; k < 2 && rc == ZM_OK; k++) {
        if (!n[k])
            continue;
        fprintf(t, "%.4f %.4f %s %.0f m/s\n", x0, y + 0.09 * s, k ? "current" : "wind", ref[k]);
        double row[4] = {x0, y - 0.04 * s, 0, 0.9 * cell * ref[k] / full[k]};
        rc = zm_gmt_table(file[k], row, 1, 4, err);
        if (rc == ZM_OK)
            rc = zm_gmt_call(api, err, "plot", "%s %s -N -Sv%.4fi+e+a40 -W%.2fp,%s -G%s", file[k],
                             pj, 0.07 * s, 0.7 * s, pen[k], pen[k]);
        y -= 0.32 * s;
    }
    if (fclose(t) != 0 && rc == ZM_OK)
        rc = zm_error_set(err, ZM_EIO, "map: cannot write around.txt");
    if (rc == ZM_OK && (nwind || ncur))
        rc = zm_gmt_call(api, err, "text", "around.txt %s -N -F+f%.2fp,Helvetica,black+jLM", pj,
                         7.5 * s);
    if (rc == ZM_OK && p->title[0]) {
        FILE *f = fopen("title.txt", "w");
        if (!f)
            return zm_error_set(err, ZM_EIO, "map: cannot write title.txt");
        fprintf(f, "%.4f %.4f ", 0.5 * fw, fh + 0.5 * p->lay.frame_top_px / ZM_MAP_DPI);
        put_text(f, p->title);
        fputc('\n', f);
        fclose(f);
        rc = zm_gmt_call(api, err, "text", "title.txt %s -N -F+f%.2fp,Helvetica-Bold,black+jCM", pj,
                         11.0 * s);
    }
    return rc;
}

/* The frame, annotated in degrees with N/S/E/W (set on the module: GMT 6.4
 * through the API does not take FORMAT_GEO_MAP from `set`). */
static int draw_frame(void *api, const zm_map_plan *p, const char *rj, zm_error *err)
{
    const zm_map_layout *L = &p->lay;
    double span = fmin(L->lat_max_deg - L->lat_min_deg, L->lon_max_deg - L->lon_min_deg);
    return zm_gmt_call(api, err, "basemap", "%s -BWSne -Bxaf -Byaf --FORMAT_GEO_MAP=%s", rj,
                       span < 6 ? "ddd:mmF" : "dddF");
}

int zm_map_draw(void *api, void *user, zm_error *err)
{
    const zm_map_plan *p = user;
    char rj[256];
    region_proj(p, rj, sizeof rj);
    int field = 0, nwind = 0, ncur = 0;
    int rc = settings(api, p, err);
    if (rc == ZM_OK)
        rc = draw_field(api, p, rj, &field, err);
    if (rc == ZM_OK)
        rc = draw_arrows(api, p, rj, &nwind, &ncur, err);
    if (rc == ZM_OK)
        rc = draw_land(api, p, rj, err);
    if (rc == ZM_OK)
        rc = draw_routes(api, p, rj, err);
    if (rc == ZM_OK)
        rc = draw_points(api, p, rj, err);
    if (rc == ZM_OK)
        rc = draw_ships(api, p, rj, err);
    if (rc == ZM_OK)
        rc = draw_frame(api, p, rj, err);
    if (rc == ZM_OK)
        rc = draw_legend(api, p, rj, err);
    if (rc == ZM_OK)
        rc = draw_around(api, p, field, nwind, ncur, err);
    return rc;
}
