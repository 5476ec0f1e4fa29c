/* Route as RTZ 1.2 (IEC 61174 route exchange, namespace
 * http://www.cirm.org/RTZ/1/2): waypoints with Orthodrome legs and one
 * calculated schedule carrying the weather-routing attributes RTZ defines;
 * what RTZ has no attribute for (waves, seakeeping) goes in extensions.
 * SPDX-License-Identifier: MIT */
#include <math.h>

#include "atomic_file.h"
#include "zermelo/route_io.h"
#include "zermelo/types.h"
#include "zermelo/version.h"


static const char *const safety_name[] = {"safe", "warning", "danger"};

static void put_attr(FILE *f, const char *name, const char *value)
{
    fprintf(f, " %s=\"", name);
    zm_fput_xml(f, value);
    fputc('"', f);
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

/* The schedule element of waypoint k: times (eta the arrival, or at the
 * first waypoint the requested departure when the ship waits there; etd
 * the departure; stay the wait between them), and the leg arriving there
 * (as the leg on waypoint N describes the leg to N in RTZ), its fuel that
 * of the sailing (a wait's idle fuel is in the "stay" extension of the
 * waypoint waited at). */
static int put_schedule_element(FILE *f, const zm_voyage *v, int k, zm_error *err)
{
    int n = v->nlegs;
    const zm_leg *out = k <= n ? &v->legs[k - 1] : NULL;
    const zm_leg *in = k > 1 ? &v->legs[k - 2] : NULL;
    char t[ZM_ROUTE_TIME_LEN];
    int rc;
    double wait_s = out ? zm_voyage_wait_s(v, k - 1) : 0;
    fprintf(f, "        <scheduleElement waypointId=\"%d\"", k);
    if (in || wait_s > 0) {
        if ((rc = zm_route_time_utc(in ? in->t_end_s : v->t_depart_s, t, err)) != ZM_OK)
            return rc;
        fprintf(f, " eta=\"%s\"", t);
    }
    if (out) {
        if ((rc = zm_route_time_utc(out->t_start_s, t, err)) != ZM_OK)
            return rc;
        fprintf(f, " etd=\"%s\"", t);
        /* Waiting at a waypoint (a storm waited out): stay, whole seconds as
         * eta/etd are written. */
        double at = zm_voyage_at_s(v, k - 1);
        long long stay = (long long)(floor(out->t_start_s + 0.5) - floor(at + 0.5));
        if (stay > 0)
            fprintf(f, " stay=\"PT%lldS\"", stay);
    }
    const char *sd = in ? in->safety_detail : "", *rb = in ? in->reduced_because : "";
    if (in) {
        double cur_mps = hypot(in->current_east_mps, in->current_north_mps);
        /* Current direction is where it sets towards (oceanographic); wind
         * direction where it blows from (meteorological), as RTZ's "true
         * wind direction". */
        double cur_to_rad = atan2(in->current_east_mps, in->current_north_mps);
        fprintf(f,
                " speed=\"%.2f\" windSpeed=\"%.1f\" windDirection=\"%.1f\" currentSpeed=\"%.2f\" "
                "currentDirection=\"%.1f\" rpm=\"%.0f\" fuel=\"%.3f\"",
                in->sog_mps / ZM_KNOT_MPS, in->wind_speed_mps / ZM_KNOT_MPS,
                zm_route_dir_deg(in->wind_from_rad, 1), cur_mps / ZM_KNOT_MPS,
                zm_route_dir_deg(cur_to_rad, 1), floor(in->prop_rev_s * 60.0 + 0.5),
                (in->fuel_kg - in->wait_fuel_kg) / 1e3);
    }
    if (sd[0] || rb[0]) {
        char note[256];
        if (sd[0] && rb[0])
            snprintf(note, sizeof note, "%s: %s; speed reduced: %s", safety_name[in->safety], sd,
                     rb);
        else if (sd[0])
            snprintf(note, sizeof note, "%s: %s", safety_name[in->safety], sd);
        else
            snprintf(note, sizeof note, "speed reduced: %s", rb);
        put_attr(f, "Note", note);
    }
    if (!in && !(wait_s > 0)) {
        fputs("/>\n", f);
        return ZM_OK;
    }
    fputs(">\n          <extensions>\n", f);
    if (in) {
        fprintf(f,
                "            <extension manufacturer=\"Zermelo\" name=\"legWeather\" version=\"1\" "
                "hs_m=\"%.2f\" t1_s=\"%.2f\" wave_from_deg=\"%.1f\" heading_deg=\"%.1f\" "
                "cog_deg=\"%.1f\" stw_kn=\"%.2f\" power_kw=\"%.1f\" distance_nm=\"%.3f\" "
                "safety=\"%s\"",
                in->hs_m, in->t1_s, zm_route_dir_deg(in->wave_from_rad, 1),
                zm_route_dir_deg(in->heading_rad, 1), zm_route_dir_deg(in->cog_rad, 1),
                in->stw_mps / ZM_KNOT_MPS, in->power_w / 1e3, in->distance_m / ZM_NMILE_M,
                safety_name[in->safety]);
        put_attr(f, "safety_detail", in->safety_detail);
        put_attr(f, "reduced_because", in->reduced_because);
        fputs("/>\n", f);
    }
    if (wait_s > 0)
        fprintf(f,
                "            <extension manufacturer=\"Zermelo\" name=\"stay\" version=\"1\" "
                "wait_h=\"%.4f\" fuel_t=\"%.4f\"/>\n",
                wait_s / 3600, out->wait_fuel_kg / 1e3);
    fputs("          </extensions>\n        </scheduleElement>\n", f);
    return ZM_OK;
}

int zm_route_write_rtz(FILE *f, const zm_voyage *v, zm_error *err)
{
    int rc = zm_route_check(v, err);
    if (rc != ZM_OK)
        return rc;
    int n = v->nlegs;
    const char *name = v->name[0] ? v->name : "Zermelo route";
    char dep[ZM_ROUTE_TIME_LEN], arr[ZM_ROUTE_TIME_LEN], wpname[32];
    if ((rc = zm_route_time_utc(v->t_depart_s, dep, err)) != ZM_OK)
        return zm_error_prefix(err, "departure: ");
    if ((rc = zm_route_time_utc(v->t_arrive_s, arr, err)) != ZM_OK)
        return zm_error_prefix(err, "arrival: ");
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<route xmlns=\"http://www.cirm.org/RTZ/1/2\" version=\"1.2\">\n  <routeInfo",
          f);
    put_attr(f, "routeName", name);
    put_attr(f, "routeAuthor", "Zermelo " ZM_VERSION);
    if (v->ship[0])
        put_attr(f, "vesselName", v->ship);
    fprintf(f,
            ">\n    <extensions>\n      <extension manufacturer=\"Zermelo\" name=\"voyageTotals\" "
            "version=\"1\" departure=\"%s\" arrival=\"%s\" distance_nm=\"%.3f\" "
            "duration_h=\"%.4f\" fuel_t=\"%.4f\" co2_t=\"%.4f\" max_hs_m=\"%.2f\" "
            "max_wind_mps=\"%.2f\"/>\n    </extensions>\n  </routeInfo>\n  <waypoints>\n",
            dep, arr, v->distance_m / ZM_NMILE_M, (v->t_arrive_s - v->t_depart_s) / 3600.0,
            v->fuel_kg / 1e3, v->co2_kg / 1e3, v->max_hs_m, v->max_wind_mps);
    for (int k = 1; k <= n + 1; k++) {
        const zm_leg *out = k <= n ? &v->legs[k - 1] : NULL;
        const zm_leg *in = k > 1 ? &v->legs[k - 2] : NULL;
        double lat = out ? out->lat_start_deg : in->lat_end_deg;
        double lon = out ? out->lon_start_deg : in->lon_end_deg;
        waypoint_name(wpname, sizeof wpname, k, n + 1);
        fprintf(f, "    <waypoint id=\"%d\" revision=\"0\"", k);
        put_attr(f, "name", wpname);
        fprintf(f, ">\n      <position lat=\"%.7f\" lon=\"%.7f\"/>\n", lat,
                zm_route_lon_deg(lon, 7));
        /* The router follows geodesics (great-circle legs); a rhumb-line
         * baseline, loxodromes (RTZ 1.2 GeometryTypeType). */
        if (in)
            fprintf(f, "      <leg geometryType=\"%s\"/>\n",
                    v->rhumb ? "Loxodrome" : "Orthodrome");
        fputs("    </waypoint>\n", f);
    }
    fputs("  </waypoints>\n  <schedules>\n    <schedule id=\"1\"", f);
    put_attr(f, "name", name);
    fputs(">\n      <calculated>\n", f);
    for (int k = 1; k <= n + 1; k++) {
        if ((rc = put_schedule_element(f, v, k, err)) != ZM_OK)
            return zm_error_prefix(err, "waypoint %d: ", k);
    }
    fputs("      </calculated>\n    </schedule>\n  </schedules>\n</route>\n", f);
    if (ferror(f))
        return zm_error_set(err, ZM_EIO, "write error");
    return ZM_OK;
}
