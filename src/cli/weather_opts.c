/* Weather and engine options shared by `speed` and `table`.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <string.h>

#include "weather_opts.h"

/* Reads "--NAME" as a number into *v if given; *given says whether it was. */
static int opt_num(const char *cmd, cli_opt *o, int n, const char *name, double *v, int *given)
{
    cli_opt *x = cli_get(o, n, name);
    *given = x && x->value;
    return *given ? cli_number(cmd, name, x->value, v) : EXIT_OK;
}

/* A quantity and the direction that must come with it. */
static int pair(const char *cmd, cli_opt *o, int n, const char *qty, const char *dir, double *q,
                double *d_rad)
{
    int gq, gd, rc;
    double d = 0;
    if ((rc = opt_num(cmd, o, n, qty, q, &gq)) || (rc = opt_num(cmd, o, n, dir, &d, &gd)))
        return rc;
    if (!gq)
        *q = 0;
    if (gq && *q > 0 && !gd) {
        fprintf(stderr, "zermelo %s: --%s needs --%s DEG (no direction is assumed)\n", cmd, qty,
                dir);
        return EXIT_USAGE;
    }
    *d_rad = d / DEG_PER_RAD;
    return EXIT_OK;
}

int weather_from_opts(const char *cmd, cli_opt *o, int n, zm_sea_state *sea)
{
    memset(sea, 0, sizeof *sea);
    int rc, g;
    double cur = 0, cur_to = 0;
    if ((rc = pair(cmd, o, n, "hs", "wave-from", &sea->hs_m, &sea->wave_from_rad)))
        return rc;
    if ((rc = opt_num(cmd, o, n, "t1", &sea->t1_s, &g)))
        return rc;
    if (sea->hs_m > 0 && !g) {
        fprintf(stderr, "zermelo %s: --hs needs --t1 S, the mean wave period (no period is "
                        "assumed)\n",
                cmd);
        return EXIT_USAGE;
    }
    if ((rc = pair(cmd, o, n, "wind", "wind-from", &sea->wind_speed_mps, &sea->wind_from_rad)))
        return rc;
    if ((rc = pair(cmd, o, n, "current", "current-to", &cur, &cur_to)))
        return rc;
    if (cur < 0) {
        fprintf(stderr, "zermelo %s: --current must be >= 0 m/s, got %g\n", cmd, cur);
        return EXIT_RANGE;
    }
    sea->current_east_mps = cur * sin(cur_to);
    sea->current_north_mps = cur * cos(cur_to);
    return EXIT_OK;
}

int engine_from_opts(const char *cmd, cli_opt *o, int n, const zm_ship *ship,
                     zm_engine_setting *set)
{
    cli_opt *e = cli_get(o, n, "engine");
    int rc = EXIT_OK;
    if (e && e->value)
        rc = cli_engine_setting(cmd, e->value, ship, set);
    else
        *set = zm_speed_default_setting(ship);
    cli_opt *ov = cli_get(o, n, "overload");
    set->overload = ov && ov->count > 0;
    if (!rc && e && e->value) {
        char what[160];
        snprintf(what, sizeof what, "--engine '%s'", e->value);
        rc = cli_check_setting(cmd, what, ship, set);
    }
    return rc;
}
