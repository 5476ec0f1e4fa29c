/* The voyage report (zermelo/report.h): one self-contained HTML5 file, its
 * pictures as data: URIs, its style and script inline, a Content Security
 * Policy that forbids every load but those, written atomically through
 * large buffered writes.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/isotime.h"
#include "zermelo/report.h"
#include "zermelo/types.h"

#include "../formats/atomic_file.h"
#include "html_internal.h"

/* The policy (W3C Content Security Policy Level 3, the fetch directives
 * default-src, img-src, style-src and script-src): nothing may be
 * fetched, images only from data: URIs, style and script only inline; a
 * page that tried to load from the network would be refused and say so
 * on the console. */
#define REPORT_CSP                                                                                 \
    "default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'; "   \
    "base-uri 'none'; form-action 'none'"

/* The output stream's buffer: the pictures' base64 goes out in large
 * writes. */
#define REPORT_BUFFER (1u << 20)

static void put(FILE *f, const char *s)
{
    fputs(s, f);
}

/* <tag class="num" data-route="NAME" data-json-key="KEY">value</tag>: a
 * number of the summary the tests compare with the --json document. */
/* ` name="value"` (value escaped); nothing where value is NULL. */
static void attr(FILE *f, const char *name, const char *value)
{
    if (!value)
        return;
    fprintf(f, " %s=\"", name);
    zm_html_put(f, value);
    put(f, "\"");
}

static void num_cell(FILE *f, const char *route, const char *key, double v, int decimals)
{
    put(f, "<td class=\"num\"");
    attr(f, "data-route", route);
    attr(f, "data-json-key", key);
    put(f, ">");
    zm_html_put_num(f, v, decimals);
    put(f, "</td>");
}

static void time_cell(FILE *f, const char *route, const char *key, double t_s)
{
    char t[40];
    zm_iso_time_format(t_s, t, sizeof t);
    put(f, "<td data-route=\"");
    zm_html_put(f, route);
    fprintf(f, "\" data-json-key=\"%s\"><time datetime=\"%s\">%s</time></td>", key, t, t);
}

static void write_head(FILE *f, const zm_report *r)
{
    put(f, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
           "<meta http-equiv=\"Content-Security-Policy\" content=\"" REPORT_CSP "\">\n"
           "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
           "<meta name=\"generator\" content=\"Zermelo\">\n"
           "<link rel=\"icon\" href=\"data:,\">\n<title>");
    zm_html_put(f, r->title ? r->title : "Voyage report");
    put(f, "</title>\n<style>\n");
    put(f, zm_html_css);
    put(f, "</style>\n</head>\n<body data-kind=\"");
    zm_html_put(f, r->kind ? r->kind : "");
    put(f, "\">\n<header>\n");
    if (r->kind && r->kind[0]) {
        put(f, "<span class=\"zm-kind\">");
        zm_html_put(f, r->kind);
        put(f, " report</span>\n");
    }
    put(f, "<h1 id=\"zm-title\">");
    zm_html_put(f, r->title ? r->title : "Voyage report");
    put(f, "</h1>\n");
    if (r->subtitle) {
        put(f, "<p class=\"zm-subtitle\">");
        zm_html_put(f, r->subtitle);
        put(f, "</p>\n");
    }
    put(f, "</header>\n");
}

/* The summary: a row per route, the numbers as the --json output rounds
 * them (distance 2, duration 3, fuel and CO2 3, Hs and wind 2). */
static void write_summary(FILE *f, const zm_report *r)
{
    put(f, "<section id=\"zm-summary\">\n<h2>Summary</h2>\n<div class=\"zm-scroll\">"
           "<table id=\"zm-summary-table\">\n<thead><tr><th>Route</th>"
           "<th class=\"num\">Distance [nm]</th><th class=\"num\">Duration [h]</th>"
           "<th>Departure (UTC)</th><th>Arrival (UTC)</th><th class=\"num\">Fuel [t]</th>"
           "<th class=\"num\">CO<sub>2</sub> [t]</th><th class=\"num\">Max H<sub>s</sub> [m]</th>"
           "<th class=\"num\">Max wind [m/s]</th></tr></thead>\n<tbody>\n");
    for (int i = 0; i < r->nvoyages; i++) {
        const zm_voyage *v = r->voyages[i];
        put(f, "<tr data-route=\"");
        zm_html_put(f, v->name);
        put(f, "\"><th scope=\"row\">");
        zm_html_put(f, v->name);
        put(f, "</th>");
        num_cell(f, v->name, "distance_nm", v->distance_m / ZM_NMILE_M, 2);
        num_cell(f, v->name, "duration_h", (v->t_arrive_s - v->t_depart_s) / 3600, 3);
        time_cell(f, v->name, "departure", v->t_depart_s);
        time_cell(f, v->name, "arrival", v->t_arrive_s);
        num_cell(f, v->name, "fuel_t", v->fuel_kg / 1000, 3);
        num_cell(f, v->name, "co2_t", v->co2_kg / 1000, 3);
        num_cell(f, v->name, "max_hs_m", v->max_hs_m, 2);
        num_cell(f, v->name, "max_wind_mps", v->max_wind_mps, 2);
        put(f, "</tr>\n");
    }
    put(f, "</tbody>\n</table></div>\n");
}

/* A table of the report's own (zm_report_table): its cells as text or as
 * numbers with the --json document's rounding, data-json-key where given. */
static void write_table(FILE *f, const zm_report_table *t, int index)
{
    if (t->title)
        fprintf(f, "<h3 id=\"zm-table-%d-title\">", index);
    zm_html_put(f, t->title);
    put(f, t->title ? "</h3>\n" : "");
    fprintf(f,
            "<div class=\"zm-scroll\"><table class=\"zm-table\" id=\"zm-table-%d\">\n<thead><tr>",
            index);
    for (int c = 0; c < t->ncols; c++) {
        put(f, "<th>");
        zm_html_put(f, t->headers[c]);
        put(f, "</th>");
    }
    put(f, "</tr></thead>\n<tbody>\n");
    for (int r = 0; r < t->nrows; r++) {
        put(f, r == t->highlight ? "<tr class=\"zm-highlight\">" : "<tr>");
        for (int c = 0; c < t->ncols; c++) {
            const zm_report_cell *x = &t->cells[(size_t)r * (size_t)t->ncols + (size_t)c];
            if (!x->text) {
                num_cell(f, NULL, x->json_key, x->value, x->decimals);
                continue;
            }
            put(f, "<td");
            attr(f, "data-json-key", x->json_key);
            put(f, ">");
            zm_html_put(f, x->text);
            put(f, "</td>");
        }
        put(f, "</tr>\n");
    }
    put(f, "</tbody>\n</table></div>\n");
}

/* The facts (savings, an audit's statistics), the blocked routes with
 * their reasons and each route's warnings; closes the summary section. */
static void write_facts_blocked_warnings(FILE *f, const zm_report *r)
{
    if (r->nfacts > 0) {
        put(f, "<table id=\"zm-facts\">\n<tbody>\n");
        for (int i = 0; i < r->nfacts; i++) {
            const zm_report_fact *x = &r->facts[i];
            put(f, "<tr><th scope=\"row\">");
            zm_html_put(f, x->label);
            put(f, "</th>");
            num_cell(f, NULL, x->json_key, x->value, x->decimals);
            put(f, "<td>");
            zm_html_put(f, x->unit);
            put(f, "</td></tr>\n");
        }
        put(f, "</tbody>\n</table>\n");
    }
    for (int i = 0; i < r->ntables; i++)
        write_table(f, &r->tables[i], i);
    if (r->nblocked > 0) {
        put(f, "<div class=\"zm-blocked\" id=\"zm-blocked\">\n<h3>Not sailed</h3>\n<ul>\n");
        for (int i = 0; i < r->nblocked; i++) {
            put(f, "<li data-route=\"");
            zm_html_put(f, r->blocked[i].name);
            put(f, "\"><strong>");
            zm_html_put(f, r->blocked[i].name);
            put(f, "</strong>: ");
            zm_html_put(f, r->blocked[i].why);
            put(f, "</li>\n");
        }
        put(f, "</ul>\n</div>\n");
    }
    int any = 0;
    for (int i = 0; i < r->nvoyages; i++)
        any |= r->voyages[i]->warnings.count > 0 || r->voyages[i]->warnings.dropped > 0;
    if (any) {
        put(f, "<div class=\"zm-warnings\" id=\"zm-warnings\">\n<h3>Warnings</h3>\n<ul>\n");
        for (int i = 0; i < r->nvoyages; i++) {
            const zm_voyage *v = r->voyages[i];
            for (int k = 0; k <= v->warnings.count; k++) {
                if (k == v->warnings.count && v->warnings.dropped == 0)
                    break;
                put(f, "<li class=\"zm-warn\" data-route=\"");
                zm_html_put(f, v->name);
                put(f, "\"><strong>");
                zm_html_put(f, v->name);
                put(f, "</strong>: ");
                if (k < v->warnings.count)
                    zm_html_put(f, v->warnings.text[k]);
                else
                    fprintf(f, "and %d more", v->warnings.dropped);
                put(f, "</li>\n");
            }
        }
        put(f, "</ul>\n");
        put(f, "</div>\n");
    }
    put(f, "</section>\n");
}

/* <img> with the PNG at path as a data: URI; alt text escaped. */
static int write_image(FILE *f, const char *path, const char *alt, zm_error *err)
{
    if (!path)
        return zm_error_set(err, ZM_EINVAL, "an image of the report has no path");
    put(f, "<img alt=\"");
    zm_html_put(f, alt ? alt : "");
    put(f, "\" src=\"data:image/png;base64,");
    int rc = zm_base64_file(f, path, 1, err);
    put(f, "\">");
    return rc;
}

/* The map frames and their time control: only the first shown until the
 * script moves it (the others hidden; all of them when printed). */
static int write_maps(FILE *f, const zm_report *r, zm_error *err)
{
    if (r->nframes <= 0)
        return ZM_OK;
    char t[40];
    zm_iso_time_format(r->frames[0].t_s, t, sizeof t);
    put(f, "<section id=\"zm-maps\">\n<h2>Maps</h2>\n"
           "<div class=\"zm-controls\" role=\"group\" aria-label=\"time control\">"
           "<button type=\"button\" id=\"zm-prev\" aria-label=\"previous frame\">&#9664; "
           "Previous</button><button type=\"button\" id=\"zm-play\" aria-pressed=\"false\">Play"
           "</button><button type=\"button\" id=\"zm-next\" aria-label=\"next frame\">Next "
           "&#9654;</button>");
    fprintf(f,
            "<input type=\"range\" id=\"zm-slider\" min=\"0\" max=\"%d\" step=\"1\" value=\"0\" "
            "aria-label=\"frame\"><output id=\"zm-time\" class=\"zm-time\" for=\"zm-slider\">%s"
            "</output><span id=\"zm-count\">frame 1 of %d</span></div>\n"
            "<div id=\"zm-frames\" data-current=\"0\">\n",
            r->nframes - 1, t, r->nframes);
    for (int i = 0; i < r->nframes; i++) {
        zm_iso_time_format(r->frames[i].t_s, t, sizeof t);
        fprintf(f, "<figure class=\"zm-frame\" data-frame=\"%d\" data-time=\"%s\"%s>", i, t,
                i ? " hidden" : "");
        char alt[64];
        snprintf(alt, sizeof alt, "map at %s", t);
        int rc = write_image(f, r->frames[i].path, alt, err);
        if (rc)
            return rc;
        fprintf(f, "<figcaption>%s</figcaption></figure>\n", t);
    }
    put(f, "</div>\n</section>\n");
    return ZM_OK;
}

static int write_plots(FILE *f, const zm_report *r, zm_error *err)
{
    if (r->nplots <= 0)
        return ZM_OK;
    put(f, "<section id=\"zm-plots\">\n<h2>Along the route</h2>\n");
    for (int i = 0; i < r->nplots; i++) {
        const zm_report_image *p = &r->plots[i];
        put(f, "<figure class=\"zm-plot\">");
        int rc = write_image(f, p->path, p->caption ? p->caption : "plot", err);
        if (rc)
            return rc;
        if (p->caption) {
            put(f, "<figcaption>");
            zm_html_put(f, p->caption);
            put(f, "</figcaption>");
        }
        put(f, "</figure>\n");
    }
    put(f, "</section>\n");
    return ZM_OK;
}

static const char *safety_name(zm_leg_safety s)
{
    return s == ZM_LEG_DANGER ? "danger" : s == ZM_LEG_WARNING ? "warning" : "safe";
}

static void write_leg_row(FILE *f, const zm_leg *l)
{
    char t[40];
    zm_iso_time_format(l->t_start_s, t, sizeof t);
    double heading_deg = fmod(l->heading_rad * 180.0 / M_PI + 360.0, 360.0);
    fprintf(f, "<tr><td><time datetime=\"%s\">%s</time></td>", t, t);
    const double nums[] = {
        l->lat_start_deg,           l->lon_start_deg,  heading_deg, l->stw_mps * ZM_KN_PER_MPS,
        l->sog_mps * ZM_KN_PER_MPS, l->power_w / 1000, l->fuel_kg,  l->hs_m,
        l->wind_speed_mps};
    static const int decimals[] = {4, 4, 1, 2, 2, 0, 1, 2, 1};
    for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++)
        num_cell(f, NULL, NULL, nums[k], decimals[k]);
    const char *cls = l->safety == ZM_LEG_DANGER    ? " class=\"zm-danger\""
                      : l->safety == ZM_LEG_WARNING ? " class=\"zm-warn\""
                                                    : "";
    fprintf(f, "<td%s>%s", cls, safety_name(l->safety));
    if (l->safety_detail[0]) {
        put(f, ": ");
        zm_html_put(f, l->safety_detail);
    }
    put(f, "</td><td>");
    if (l->wait_s > 0) {
        fputs("waited ", f);
        zm_html_put_num(f, l->wait_s / 3600, 1);
        fputs(" h", f);
        if (l->reduced_because[0])
            fputs("; ", f);
    }
    zm_html_put(f, l->reduced_because);
    put(f, "</td></tr>\n");
}

/* Each route's legs, in a <details> (closed; opened for printing). */
static void write_legs(FILE *f, const zm_report *r)
{
    if (r->nvoyages <= 0)
        return;
    put(f, "<section id=\"zm-legs\">\n<h2>Legs</h2>\n");
    for (int i = 0; i < r->nvoyages; i++) {
        const zm_voyage *v = r->voyages[i];
        put(f, "<details data-route=\"");
        zm_html_put(f, v->name);
        put(f, "\"><summary>");
        zm_html_put(f, v->name);
        fprintf(f, " &#8212; %d leg%s</summary>\n", v->nlegs, v->nlegs == 1 ? "" : "s");
        put(f, "<div class=\"zm-scroll\"><table class=\"zm-legs\">\n<thead><tr><th>Start (UTC)"
               "</th><th class=\"num\">Lat [&#176;]</th><th class=\"num\">Lon [&#176;]</th>"
               "<th class=\"num\">Heading [&#176;]</th><th class=\"num\">STW [kn]</th>"
               "<th class=\"num\">SOG [kn]</th><th class=\"num\">Power [kW]</th>"
               "<th class=\"num\">Fuel [kg]</th><th class=\"num\">H<sub>s</sub> [m]</th>"
               "<th class=\"num\">Wind [m/s]</th><th>Safety</th><th>Reduced because"
               "</th></tr></thead>\n<tbody>\n");
        for (int k = 0; k < v->nlegs; k++)
            write_leg_row(f, &v->legs[k]);
        put(f, "</tbody>\n</table></div>\n</details>\n");
    }
    put(f, "</section>\n");
}

static void write_tail(FILE *f, const zm_report *r)
{
    if (r->json) {
        put(f, "<script type=\"application/json\" id=\"zermelo-json\">");
        zm_html_put_json(f, r->json);
        put(f, "</script>\n");
    }
    put(f, "<footer>");
    if (r->generated_by) {
        put(f, "Generated by <span id=\"zm-generated-by\">");
        zm_html_put(f, r->generated_by);
        put(f, "</span>. ");
    }
    put(f, "Times are UTC. This file is self-contained: it needs no network.</footer>\n<script>\n");
    put(f, zm_html_js);
    put(f, "</script>\n</body>\n</html>\n");
}

static int check_report(const zm_report *r, zm_error *err)
{
    if (!r)
        return zm_error_set(err, ZM_EINVAL, "no report to write");
    if (r->nvoyages < 0 || r->nblocked < 0 || r->nfacts < 0 || r->nframes < 0 || r->nplots < 0 ||
        r->ntables < 0)
        return zm_error_set(err, ZM_EINVAL, "report: a negative count");
    if (r->ntables && !r->tables)
        return zm_error_set(err, ZM_EINVAL, "report: a count without its array");
    for (int i = 0; i < r->ntables; i++) {
        const zm_report_table *t = &r->tables[i];
        if (t->ncols < 1 || t->nrows < 0 || !t->headers || (t->nrows && !t->cells))
            return zm_error_set(err, ZM_EINVAL, "report: table %d: no columns or cells", i + 1);
    }
    if ((r->nvoyages && !r->voyages) || (r->nblocked && !r->blocked) || (r->nfacts && !r->facts) ||
        (r->nframes && !r->frames) || (r->nplots && !r->plots))
        return zm_error_set(err, ZM_EINVAL, "report: a count without its array");
    for (int i = 0; i < r->nvoyages; i++)
        if (!r->voyages[i] || (r->voyages[i]->nlegs > 0 && !r->voyages[i]->legs))
            return zm_error_set(err, ZM_EINVAL, "report: route %d has no legs array", i);
    return ZM_OK;
}

int zm_report_write(const zm_report *r, const char *path, zm_error *err)
{
    int rc = check_report(r, err);
    if (rc)
        return rc;
    zm_atomic_file af;
    if ((rc = zm_atomic_open(&af, path, err)) != ZM_OK)
        return rc;
    char *buf = malloc(REPORT_BUFFER);
    if (buf)
        setvbuf(af.f, buf, _IOFBF, REPORT_BUFFER);
    FILE *f = af.f;
    write_head(f, r);
    write_summary(f, r);
    write_facts_blocked_warnings(f, r);
    rc = write_maps(f, r, err);
    if (rc == ZM_OK)
        rc = write_plots(f, r, err);
    if (rc == ZM_OK) {
        write_legs(f, r);
        write_tail(f, r);
        rc = zm_atomic_commit(&af, err);
    } else {
        zm_atomic_abort(&af);
        zm_error_prefix(err, "%s: ", path);
    }
    free(buf); /* after the stream that used it is closed */
    return rc;
}
