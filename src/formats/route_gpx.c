/* Route as GPX 1.1 <rte> with OpenCPN's route extensions (planned speed and
 * departure; per point rte_properties with the leg's planned speed and ETD),
 * the names OpenCPN's nav_object_database.cpp reads.
 * SPDX-License-Identifier: MIT */

#include "atomic_file.h"
#include "zermelo/route_io.h"
#include "zermelo/types.h"
#include "zermelo/version.h"


static void put_elem(FILE *f, const char *indent, const char *tag, const char *text)
{
    fprintf(f, "%s<%s>", indent, tag);
    zm_fput_xml(f, text);
    fprintf(f, "</%s>\n", tag);
}

static void waypoint_name(char *buf, size_t n, int k, int last)
{
    if (k == 1)
        snprintf(buf, n, "Departure");
    else if (k == last)
        snprintf(buf, n, "Arrival");
    else
        snprintf(buf, n, "WP %d", k);
}

int zm_route_write_gpx(FILE *f, const zm_voyage *v, zm_error *err)
{
    int rc = zm_route_check(v, err);
    if (rc != ZM_OK)
        return rc;
    int n = v->nlegs;
    char dep[ZM_ROUTE_TIME_LEN], t[ZM_ROUTE_TIME_LEN], etd[ZM_ROUTE_TIME_LEN], name[32];
    if ((rc = zm_route_time_utc(v->t_depart_s, dep, err)) != ZM_OK)
        return zm_error_prefix(err, "departure: ");
    double dur_s = v->t_arrive_s - v->t_depart_s;
    /* OpenCPN's route speed: the mean over ground that gives the arrival. */
    double mean_kn = dur_s > 0 ? v->distance_m / dur_s / ZM_KNOT_MPS : 0;
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<gpx version=\"1.1\" creator=\"Zermelo " ZM_VERSION "\" "
          "xmlns=\"http://www.topografix.com/GPX/1/1\" "
          "xmlns:opencpn=\"http://www.opencpn.org\">\n"
          "  <rte>\n",
          f);
    put_elem(f, "    ", "name", v->name[0] ? v->name : "Zermelo route");
    if (v->ship[0])
        put_elem(f, "    ", "desc", v->ship);
    fprintf(f,
            "    <extensions>\n"
            "      <opencpn:planned_speed>%.2f</opencpn:planned_speed>\n"
            "      <opencpn:planned_departure>%s</opencpn:planned_departure>\n"
            "      <opencpn:time_display>UTC</opencpn:time_display>\n"
            "    </extensions>\n",
            mean_kn, dep);
    /* rteType: name, desc, extensions, then rtept (GPX 1.1 schema order);
     * wptType: time before name, extensions last. */
    for (int k = 1; k <= n + 1; k++) {
        const zm_leg *out = k <= n ? &v->legs[k - 1] : NULL; /* leaving waypoint k */
        const zm_leg *in = k > 1 ? &v->legs[k - 2] : NULL;
        double lat = out ? out->lat_start_deg : in->lat_end_deg;
        double lon = out ? out->lon_start_deg : in->lon_end_deg;
        /* <time>: when the ship is at the point (the requested departure,
         * an arrival); etd when it leaves, later where it waits */
        if ((rc = zm_route_time_utc(out ? zm_voyage_at_s(v, k - 1) : in->t_end_s, t, err)) !=
            ZM_OK)
            return zm_error_prefix(err, "waypoint %d: ", k);
        waypoint_name(name, sizeof name, k, n + 1);
        fprintf(f, "    <rtept lat=\"%.7f\" lon=\"%.7f\">\n      <time>%s</time>\n", lat,
                zm_route_lon_deg(lon, 7), t);
        put_elem(f, "      ", "name", name);
        fputs("      <extensions>\n        <opencpn:rte_properties", f);
        /* OpenCPN keeps on each point the speed of the leg arriving at it
         * (Route::UpdateSegmentDistance uses the second point's). */
        if (in)
            fprintf(f, " planned_speed=\"%.3f\"", in->sog_mps / ZM_KNOT_MPS);
        if (out) {
            if ((rc = zm_route_time_utc(out->t_start_s, etd, err)) != ZM_OK)
                return zm_error_prefix(err, "waypoint %d: ", k);
            fprintf(f, " etd=\"%s\"", etd);
        }
        fputs("/>\n      </extensions>\n    </rtept>\n", f);
    }
    fputs("  </rte>\n</gpx>\n", f);
    if (ferror(f))
        return zm_error_set(err, ZM_EIO, "write error");
    return ZM_OK;
}
