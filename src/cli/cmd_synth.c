/* zermelo synth: writes a deterministic synthetic forecast (CF NetCDF-4,
 * CMEMS-style names) for the demo and tests.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "cli.h"
#include "zermelo/synth.h"

/* Also declared in cli.h once the dispatch is added there. */
int cmd_synth(int argc, char **argv);

/* "YYYY-MM-DD[THH[:MM[:SS]]][Z]" (also a space for T) as UTC seconds since 1970. */
static int parse_iso(const char *cmd, const char *text, double *out)
{
    int y, mo, d, h = 0, mi = 0, s = 0, n = 0, len = (int)strlen(text);
    if (sscanf(text, "%4d-%2d-%2d%n", &y, &mo, &d, &n) != 3)
        goto bad;
    if (n < len && (text[n] == 'T' || text[n] == ' ')) {
        int m = 0;
        if (sscanf(text + n + 1, "%2d%n", &h, &m) != 1)
            goto bad;
        n += 1 + m;
        if (n < len && text[n] == ':') {
            if (sscanf(text + n + 1, "%2d%n", &mi, &m) != 1)
                goto bad;
            n += 1 + m;
            if (n < len && text[n] == ':') {
                if (sscanf(text + n + 1, "%2d%n", &s, &m) != 1)
                    goto bad;
                n += 1 + m;
            }
        }
    }
    if (n < len && text[n] == 'Z')
        n++;
    if (n != len || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s > 60 || h < 0 ||
        mi < 0 || s < 0)
        goto bad;
    struct tm tm = {0};
    tm.tm_year = y - 1900;
    tm.tm_mon = mo - 1;
    tm.tm_mday = d;
    tm.tm_hour = h;
    tm.tm_min = mi;
    tm.tm_sec = s;
    *out = (double)timegm(&tm);
    return EXIT_OK;
bad:
    fprintf(stderr, "zermelo %s: option '--start': '%s' is not a UTC time YYYY-MM-DDTHH:MMZ\n", cmd,
            text);
    return EXIT_USAGE;
}

static void iso(double t_s, char *buf, size_t len)
{
    time_t t = (time_t)t_s;
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

static int region(const char *cmd, const char *text, zm_synth_params *p)
{
    double v[4];
    char tail;
    if (sscanf(text, "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4) {
        fprintf(stderr,
                "zermelo %s: option '--region': expected LAT0,LAT1,LON0,LON1 in degrees, got "
                "'%s'\n",
                cmd, text);
        return EXIT_USAGE;
    }
    p->lat_min_deg = v[0];
    p->lat_max_deg = v[1];
    p->lon_min_deg = v[2];
    p->lon_max_deg = v[3];
    return EXIT_OK;
}

/* The uniform-current scenario's fields: magnitude and direction go
 * together. */
static int uniform_fields(const char *cmd, cli_opt *o, int n, int scenario, zm_synth_params *p)
{
    int rc;
    static const char *const uni[][2] = {
        {"current", "current-to"}, {"hs", "wave-from"}, {"wind", "wind-from"}, {"t1", NULL}};
    double *mag[] = {&p->current_mps, &p->hs_m, &p->wind_mps, &p->t1_s};
    double *dir[] = {&p->current_to_rad, &p->wave_from_rad, &p->wind_from_rad, NULL};
    for (int i = 0; i < 4; i++) {
        cli_opt *m = cli_get(o, n, uni[i][0]), *d = uni[i][1] ? cli_get(o, n, uni[i][1]) : NULL;
        if ((m->value || (d && d->value)) && scenario != ZM_SYNTH_UNIFORM_CURRENT) {
            fprintf(stderr, "zermelo %s: option '--%s' is only for --scenario uniform-current\n",
                    cmd, m->value ? uni[i][0] : uni[i][1]);
            return EXIT_USAGE;
        }
        /* A magnitude not given is zero (the help); a direction is never
         * assumed, so a magnitude needs its direction. */
        if (d && m->value && !d->value) {
            fprintf(stderr, "zermelo %s: --%s needs --%s DEG (no direction is assumed)\n", cmd,
                    uni[i][0], uni[i][1]);
            return EXIT_USAGE;
        }
        if (m->value && (rc = cli_number(cmd, uni[i][0], m->value, mag[i])))
            return rc;
        if (d && d->value) {
            double deg;
            if ((rc = cli_number(cmd, uni[i][1], d->value, &deg)))
                return rc;
            *dir[i] = deg / DEG_PER_RAD;
        }
    }
    return EXIT_OK;
}

/* --region, --res, --start, --hours, --step-hours and --deflate. */
static int grid_options(const char *cmd, cli_opt *o, int n, zm_synth_params *p)
{
    int rc;
    const char *v;
    double x;
    if ((v = cli_get(o, n, "region")->value) && (rc = region(cmd, v, p)))
        return rc;
    if ((v = cli_get(o, n, "res")->value) && (rc = cli_number(cmd, "res", v, &p->res_deg)))
        return rc;
    if ((v = cli_get(o, n, "start")->value) && (rc = parse_iso(cmd, v, &p->t_start_s)))
        return rc;
    if ((v = cli_get(o, n, "hours")->value)) {
        if ((rc = cli_number(cmd, "hours", v, &x)))
            return rc;
        p->duration_s = x * 3600;
    }
    if ((v = cli_get(o, n, "step-hours")->value)) {
        if ((rc = cli_number(cmd, "step-hours", v, &x)))
            return rc;
        p->step_s = x * 3600;
    }
    if ((v = cli_get(o, n, "deflate")->value)) {
        if ((rc = cli_number(cmd, "deflate", v, &x)))
            return rc;
        if (x != floor(x) || x < 0 || x > 9) {
            fprintf(stderr, "zermelo %s: option '--deflate': expected 0..9, got '%s'\n", cmd, v);
            return EXIT_USAGE;
        }
        p->deflate_level = (int)x;
    }
    return EXIT_OK;
}

/* What was written: the file, its times, grid and size. */
static void print_written(const char *out, const zm_synth_params *p, int nt, int nlat, int nlon,
                          double bytes, double secs, int json)
{
    double t_end = p->t_start_s + (nt - 1) * p->step_s;
    double lat1 = p->lat_min_deg + (nlat - 1) * p->res_deg;
    double lon1 = p->lon_min_deg + (nlon - 1) * p->res_deg;
    char ts[32], te[32];
    iso(p->t_start_s, ts, sizeof ts);
    iso(t_end, te, sizeof te);
    static const char *const names[] = {"VHM0", "VTM01", "VTM02",         "VMDR",
                                        "uo",   "vo",    "eastward_wind", "northward_wind"};
    if (json) {
        json_w j;
        json_begin(&j, stdout);
        json_obj(&j, NULL);
        json_str(&j, "file", out);
        json_str(&j, "scenario", zm_synth_scenario_name(p->scenario));
        json_str(&j, "time_start", ts);
        json_str(&j, "time_end", te);
        json_num(&j, "step_hours", p->step_s / 3600, 4);
        json_int(&j, "nt", nt);
        json_int(&j, "nlat", nlat);
        json_int(&j, "nlon", nlon);
        json_num(&j, "lat_min", p->lat_min_deg, 6);
        json_num(&j, "lat_max", lat1, 6);
        json_num(&j, "lon_min", p->lon_min_deg, 6);
        json_num(&j, "lon_max", lon1, 6);
        json_num(&j, "res_deg", p->res_deg, 6);
        json_arr(&j, "variables");
        for (int i = 0; i < 8; i++)
            json_str(&j, NULL, names[i]);
        json_arr_end(&j);
        json_num(&j, "bytes", bytes, 0);
        json_num(&j, "seconds", secs, 3);
        json_obj_end(&j);
        json_end(&j);
    } else {
        printf("wrote %s: scenario %s\n", out, zm_synth_scenario_name(p->scenario));
        printf("  time   %s .. %s, %d steps of %g h\n", ts, te, nt, p->step_s / 3600);
        printf("  grid   %d x %d, lat %g..%g, lon %g..%g, every %g deg\n", nlat, nlon,
               p->lat_min_deg, lat1, p->lon_min_deg, lon1, p->res_deg);
        printf("  fields VHM0 VTM01 VTM02 VMDR uo vo eastward_wind northward_wind\n");
        printf("  size   %.1f MB, written in %.2f s\n", bytes / 1e6, secs);
    }
}

int cmd_synth(int argc, char **argv)
{
    const char *cmd = "synth";
    cli_opt o[] = {{"scenario", 1, 0, 0, {0}, 0},  {"out", 1, 0, 0, {0}, 0},
                   {"current", 1, 0, 0, {0}, 0},   {"current-to", 1, 0, 0, {0}, 0},
                   {"hs", 1, 0, 0, {0}, 0},        {"t1", 1, 0, 0, {0}, 0},
                   {"wave-from", 1, 0, 0, {0}, 0}, {"wind", 1, 0, 0, {0}, 0},
                   {"wind-from", 1, 0, 0, {0}, 0}, {"region", 1, 0, 0, {0}, 0},
                   {"res", 1, 0, 0, {0}, 0},       {"start", 1, 0, 0, {0}, 0},
                   {"hours", 1, 0, 0, {0}, 0},     {"step-hours", 1, 0, 0, {0}, 0},
                   {"deflate", 1, 0, 0, {0}, 0},   {"json", 0, 0, 0, {0}, 0}};
    int n = (int)(sizeof o / sizeof o[0]), help;
    int rc = cli_parse(cmd, argc, argv, o, n, &help);
    if (rc)
        return rc;
    if (help) {
        printf("usage: zermelo synth --scenario calm|uniform-current|north-atlantic-storm --out "
               "FILE.nc\n"
               "         [--current MPS --current-to DEG] [--hs M --t1 S --wave-from DEG]\n"
               "         [--wind MPS --wind-from DEG]          (uniform-current only)\n"
               "         [--region LAT0,LAT1,LON0,LON1] [--res DEG] [--start ISO-TIME]\n"
               "         [--hours H] [--step-hours H] [--deflate 0-9] [--json]\n"
               "Writes a deterministic synthetic forecast as CF-1.8 NetCDF-4 with CMEMS-style\n"
               "names (VHM0, VTM01, VTM02, VMDR, uo, vo, eastward_wind, northward_wind), for\n"
               "demos and tests; the file is written to a temporary name and renamed into place.\n"
               "Scenarios: calm (no waves, wind or current); uniform-current (the given fields\n"
               "everywhere, zero unless given, a magnitude with its direction; directions true,\n"
               "waves and wind 'from', current 'to'); north-atlantic-storm (a winter low from 40N "
               "60W to 58N 10W over 10 days,\n"
               "waves grown from its wind, swell ahead, a Gulf-Stream-like current).\n"
               "Default grid: 0.25 deg over 20..65 N, -80..10 E, 3-hourly for 240 h from\n"
               "2026-01-10T00:00Z. See forecasts/README.md.\n");
        return EXIT_OK;
    }
    const char *sc = cli_get(o, n, "scenario")->value, *out = cli_get(o, n, "out")->value;
    if (!sc || !out) {
        fprintf(stderr, "zermelo %s: --scenario NAME and --out FILE.nc are required\n", cmd);
        return EXIT_USAGE;
    }
    int scenario = zm_synth_scenario_parse(sc);
    if (scenario < 0) {
        fprintf(stderr,
                "zermelo %s: unknown scenario '%s' (calm, uniform-current, "
                "north-atlantic-storm)\n",
                cmd, sc);
        return EXIT_USAGE;
    }
    zm_synth_params p;
    zm_synth_defaults(&p, (zm_synth_scenario)scenario);

    if ((rc = uniform_fields(cmd, o, n, scenario, &p)) || (rc = grid_options(cmd, o, n, &p)))
        return rc;

    zm_error err = {0};
    int nt, nlat, nlon;
    if ((rc = zm_synth_grid(&p, &nt, &nlat, &nlon, &err)))
        return cli_fail(cmd, rc, &err);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if ((rc = zm_synth_write(&p, out, &err)))
        return cli_fail(cmd, rc, &err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    struct stat stt;
    double bytes = stat(out, &stt) == 0 ? (double)stt.st_size : (double)NAN;
    print_written(out, &p, nt, nlat, nlon, bytes, secs, cli_get(o, n, "json")->count > 0);
    return EXIT_OK;
}
