/* Route as CSV: a header line, one row per leg (when the ship is at its
 * start and how long it waits there, the position, the ship's state and
 * the weather met), in knots and degrees, and a last row for the arrival
 * (time and position only, safety "arrival").
 * SPDX-License-Identifier: MIT */
#include <string.h>

#include "zermelo/route_io.h"
#include "zermelo/types.h"


static const char *safety_name(zm_leg_safety s)
{
    return s == ZM_LEG_DANGER ? "danger" : s == ZM_LEG_WARNING ? "warning" : "safe";
}

/* RFC 4180: a field with a comma, quote or line break is quoted, quotes
 * doubled. */
static void put_field(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

int zm_route_write_csv(FILE *f, const zm_voyage *v, zm_error *err)
{
    int rc = zm_route_check(v, err);
    if (rc != ZM_OK)
        return rc;
    fputs("time,wait_h,lat,lon,heading_deg,cog_deg,stw_kn,sog_kn,rpm,power_kw,fuel_kg,"
          "wait_fuel_kg,hs_m,t1_s,"
          "wave_from_deg,wind_mps,wind_from_deg,current_east_mps,current_north_mps,safety,"
          "safety_detail,reduced_because\n",
          f);
    for (int i = 0; i < v->nlegs; i++) {
        const zm_leg *l = &v->legs[i];
        char t[ZM_ROUTE_TIME_LEN];
        /* time: when the ship is at the leg's start (the requested
         * departure, or the arrival at a waypoint); the leg leaves wait_h
         * later. fuel_kg the leg's sailing, wait_fuel_kg the wait's. */
        double at = zm_voyage_at_s(v, i), wait_h = (l->t_start_s - at) / 3600;
        if ((rc = zm_route_time_utc(at, t, err)) != ZM_OK)
            return zm_error_prefix(err, "leg %d of %d: ", i + 1, v->nlegs);
        fprintf(f,
                "%s,%.4f,%.7f,%.7f,%.1f,%.1f,%.3f,%.3f,%.1f,%.1f,%.3f,%.3f,%.2f,%.2f,%.1f,%.2f,"
                "%.1f,%.3f,%.3f,%s,",
                t, wait_h, l->lat_start_deg, zm_route_lon_deg(l->lon_start_deg, 7),
                zm_route_dir_deg(l->heading_rad, 1), zm_route_dir_deg(l->cog_rad, 1),
                l->stw_mps / ZM_KNOT_MPS, l->sog_mps / ZM_KNOT_MPS, l->prop_rev_s * 60.0, l->power_w / 1e3,
                l->fuel_kg - l->wait_fuel_kg, l->wait_fuel_kg, l->hs_m, l->t1_s, zm_route_dir_deg(l->wave_from_rad, 1),
                l->wind_speed_mps, zm_route_dir_deg(l->wind_from_rad, 1), l->current_east_mps,
                l->current_north_mps, safety_name(l->safety));
        put_field(f, l->safety_detail);
        fputc(',', f);
        put_field(f, l->reduced_because);
        fputc('\n', f);
    }
    /* the arrival: time and position, no leg leaving it (so that the file
     * read as a track, zm_track_read, has every leg) */
    const zm_leg *last = &v->legs[v->nlegs - 1];
    char t[ZM_ROUTE_TIME_LEN];
    if ((rc = zm_route_time_utc(last->t_end_s, t, err)) != ZM_OK)
        return zm_error_prefix(err, "arrival: ");
    fprintf(f, "%s,,%.7f,%.7f,,,,,,,,,,,,,,,,arrival,,\n", t, last->lat_end_deg,
            zm_route_lon_deg(last->lon_end_deg, 7));
    if (ferror(f))
        return zm_error_set(err, ZM_EIO, "write error");
    return ZM_OK;
}
