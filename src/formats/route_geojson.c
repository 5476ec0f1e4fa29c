/* Route as GeoJSON (RFC 7946): the track as a LineString, split into a
 * MultiLineString at the antimeridian (RFC 7946 3.1.9), with the voyage
 * totals, then one Point per waypoint with the leg leaving it.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>

#include "zermelo/route_io.h"
#include "zermelo/types.h"

#define LON_DEC 7                        /* 1e-7 deg: about 1 cm */

typedef struct tpoint {
    double lon, lat, t;
    int part;
} tpoint;

typedef struct track {
    tpoint *p;
    int n, nparts;
    int part_start; /* index of the current part's first point */
} track;

static void put_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

static void add(track *tr, double lon, double lat, double t)
{
    tr->p[tr->n++] = (tpoint){lon, lat, t, tr->nparts};
}

/* Ends the current part at the boundary lon_edge (+-180) and starts the next
 * one on the other side, at the crossing (lat, t). A part that would keep a
 * single point (the track started on the boundary and left it outwards) is
 * dropped: a LineString needs two positions. */
static void cross(track *tr, double lon_edge, double lat, double t)
{
    const tpoint *last = &tr->p[tr->n - 1];
    if (!(last->lon == lon_edge && last->lat == lat))
        add(tr, lon_edge, lat, t);
    if (tr->n - tr->part_start < 2)
        tr->n = tr->part_start;
    else
        tr->nparts++;
    tr->part_start = tr->n;
    add(tr, -lon_edge, lat, t);
}

/* The track in "sheets" of 360 deg: longitudes are unrolled along the route
 * and every time they pass 180 + 360 s the line is cut there. The crossing is
 * interpolated linearly in longitude and latitude, which is where the
 * straight GeoJSON segment (RFC 7946 draws lines straight in lon/lat) meets
 * the meridian, so the split line draws exactly as the unsplit one. */
static int build_track(const zm_voyage *v, track *tr, zm_error *err)
{
    int n = v->nlegs;
    /* per leg at most: a wait's second point, two at each crossing, the end */
    tr->p = malloc(sizeof *tr->p * (size_t)(4 * (n + 1)));
    if (!tr->p)
        return zm_error_set(err, ZM_ENOMEM, "out of memory for the GeoJSON track");
    tr->n = tr->nparts = tr->part_start = 0;
    double u = zm_route_lon_deg(v->legs[0].lon_start_deg, LON_DEC); /* unrolled */
    int s = 0;                                                       /* sheet */
    add(tr, u, v->legs[0].lat_start_deg, zm_voyage_at_s(v, 0));
    for (int i = 0; i < n; i++) {
        const zm_leg *l = &v->legs[i];
        /* a wait: the same position again, when the ship leaves */
        if (zm_voyage_wait_s(v, i) > 0)
            add(tr, tr->p[tr->n - 1].lon, tr->p[tr->n - 1].lat, l->t_start_s);
        double a = u, lat_a = tr->p[tr->n - 1].lat;
        double d = zm_route_lon_deg(l->lon_end_deg, LON_DEC) - zm_route_lon_deg(a, LON_DEC);
        if (d >= 180)
            d -= 360;
        else if (d < -180)
            d += 360;
        double b = a + d, lat_b = l->lat_end_deg;
        double t_a = l->t_start_s, t_b = l->t_end_s;
        while (b > 180.0 + 360.0 * s || b < -180.0 + 360.0 * s) {
            double edge = b > 180.0 + 360.0 * s ? 180.0 : -180.0;
            double B = edge + 360.0 * s;
            double f = (B - a) / (b - a);
            cross(tr, edge, lat_a + f * (lat_b - lat_a), t_a + f * (t_b - t_a));
            s += edge > 0 ? 1 : -1;
        }
        add(tr, b - 360.0 * s, lat_b, t_b);
        u = b;
    }
    tr->nparts++;
    return ZM_OK;
}

static int put_time(FILE *f, double t_s, zm_error *err)
{
    char buf[ZM_ROUTE_TIME_LEN];
    int rc = zm_route_time_utc(t_s, buf, err);
    if (rc == ZM_OK)
        put_str(f, buf);
    return rc;
}

static void put_geometry(FILE *f, const track *tr)
{
    int multi = tr->nparts > 1;
    fprintf(f, "{\"type\": \"%s\", \"coordinates\": [", multi ? "MultiLineString" : "LineString");
    for (int k = 0; k < tr->n; k++) {
        const tpoint *p = &tr->p[k];
        int first = k == 0 || tr->p[k - 1].part != p->part;
        int last = k == tr->n - 1 || tr->p[k + 1].part != p->part;
        if (multi && first)
            fputs(k ? ", [" : "[", f);
        else if (k)
            fputs(", ", f);
        fprintf(f, "[%.7f, %.7f]", p->lon, p->lat);
        if (multi && last)
            fputc(']', f);
    }
    fputs("]}", f);
}

static int put_times(FILE *f, const track *tr, zm_error *err)
{
    int multi = tr->nparts > 1;
    fputc('[', f);
    for (int k = 0; k < tr->n; k++) {
        const tpoint *p = &tr->p[k];
        int first = k == 0 || tr->p[k - 1].part != p->part;
        int last = k == tr->n - 1 || tr->p[k + 1].part != p->part;
        if (multi && first)
            fputs(k ? ", [" : "[", f);
        else if (k)
            fputs(", ", f);
        int rc = put_time(f, p->t, err);
        if (rc != ZM_OK)
            return rc;
        if (multi && last)
            fputc(']', f);
    }
    fputc(']', f);
    return ZM_OK;
}

static void put_leg(FILE *f, const zm_leg *l)
{
    static const char *const safety[] = {"safe", "warning", "danger"};
    fprintf(f,
            ", \"heading_deg\": %.1f, \"cog_deg\": %.1f, \"stw_kn\": %.3f, \"sog_kn\": %.3f, "
            "\"rpm\": %.1f, \"power_kw\": %.1f, \"fuel_kg\": %.3f, \"hs_m\": %.2f, \"t1_s\": %.2f, "
            "\"wave_from_deg\": %.1f, \"wind_mps\": %.2f, \"wind_from_deg\": %.1f, "
            "\"current_east_mps\": %.3f, \"current_north_mps\": %.3f, \"safety\": \"%s\", "
            "\"safety_detail\": ",
            zm_route_dir_deg(l->heading_rad, 1), zm_route_dir_deg(l->cog_rad, 1), l->stw_mps / ZM_KNOT_MPS,
            l->sog_mps / ZM_KNOT_MPS, l->prop_rev_s * 60.0, l->power_w / 1e3, l->fuel_kg - l->wait_fuel_kg,
            l->hs_m, l->t1_s,
            zm_route_dir_deg(l->wave_from_rad, 1), l->wind_speed_mps,
            zm_route_dir_deg(l->wind_from_rad, 1), l->current_east_mps, l->current_north_mps,
            safety[l->safety]);
    put_str(f, l->safety_detail);
    fputs(", \"reduced_because\": ", f);
    put_str(f, l->reduced_because);
}

static int write_all(FILE *f, const zm_voyage *v, const track *tr, zm_error *err)
{
    int rc, n = v->nlegs;
    fputs("{\"type\": \"FeatureCollection\", \"features\": [\n"
          "{\"type\": \"Feature\", \"geometry\": ",
          f);
    put_geometry(f, tr);
    fputs(", \"properties\": {\"name\": ", f);
    put_str(f, v->name);
    fputs(", \"ship\": ", f);
    put_str(f, v->ship);
    fputs(", \"departure\": ", f);
    if ((rc = put_time(f, v->t_depart_s, err)) != ZM_OK)
        return zm_error_prefix(err, "departure: ");
    fputs(", \"arrival\": ", f);
    if ((rc = put_time(f, v->t_arrive_s, err)) != ZM_OK)
        return zm_error_prefix(err, "arrival: ");
    double wait_dep_s, wait_way_s, wait_fuel_kg;
    zm_voyage_waits(v, &wait_dep_s, &wait_way_s, &wait_fuel_kg);
    fprintf(f,
            ", \"distance_nm\": %.3f, \"duration_h\": %.4f, \"wait_h\": %.4f, "
            "\"wait_at_departure_h\": %.4f, \"fuel_t\": %.4f, \"wait_fuel_t\": %.4f, "
            "\"co2_t\": %.4f, \"max_hs_m\": %.2f, \"max_wind_mps\": %.2f, \"warnings\": [",
            v->distance_m / ZM_NMILE_M, (v->t_arrive_s - v->t_depart_s) / 3600.0,
            (wait_dep_s + wait_way_s) / 3600, wait_dep_s / 3600, v->fuel_kg / 1e3,
            wait_fuel_kg / 1e3, v->co2_kg / 1e3, v->max_hs_m, v->max_wind_mps);
    int nw = v->warnings.count < ZM_MAX_WARNINGS ? v->warnings.count : ZM_MAX_WARNINGS;
    for (int w = 0; w < nw; w++) {
        if (w)
            fputs(", ", f);
        put_str(f, v->warnings.text[w]);
    }
    fputs("], \"coordTimes\": ", f);
    if ((rc = put_times(f, tr, err)) != ZM_OK)
        return rc;
    fputs("}}", f);
    for (int k = 0; k <= n; k++) {
        const zm_leg *out = k < n ? &v->legs[k] : NULL; /* leaving waypoint k+1 */
        const zm_leg *in = k > 0 ? &v->legs[k - 1] : NULL;
        double lat = out ? out->lat_start_deg : in->lat_end_deg;
        double lon = out ? out->lon_start_deg : in->lon_end_deg;
        fprintf(f,
                ",\n{\"type\": \"Feature\", \"geometry\": {\"type\": \"Point\", \"coordinates\": "
                "[%.7f, %.7f]}, \"properties\": {\"waypoint\": %d, \"time\": ",
                zm_route_lon_deg(lon, LON_DEC), lat, k + 1);
        if ((rc = put_time(f, out ? out->t_start_s : in->t_end_s, err)) != ZM_OK)
            return zm_error_prefix(err, "waypoint %d: ", k + 1);
        if (in) {
            fputs(", \"eta\": ", f);
            if ((rc = put_time(f, in->t_end_s, err)) != ZM_OK)
                return zm_error_prefix(err, "waypoint %d: ", k + 1);
        }
        double wait_s = out ? zm_voyage_wait_s(v, k) : 0;
        if (wait_s > 0)
            fprintf(f, ", \"wait_h\": %.4f, \"wait_fuel_kg\": %.3f", wait_s / 3600,
                    out->wait_fuel_kg);
        if (out)
            put_leg(f, out);
        fputs("}}", f);
    }
    fputs("\n]}\n", f);
    return ZM_OK;
}

int zm_route_write_geojson(FILE *f, const zm_voyage *v, zm_error *err)
{
    int rc = zm_route_check(v, err);
    if (rc != ZM_OK)
        return rc;
    track tr = {NULL, 0, 0, 0};
    if ((rc = build_track(v, &tr, err)) != ZM_OK)
        return rc;
    rc = write_all(f, v, &tr, err);
    free(tr.p);
    if (rc == ZM_OK && ferror(f))
        rc = zm_error_set(err, ZM_EIO, "write error");
    return rc;
}
