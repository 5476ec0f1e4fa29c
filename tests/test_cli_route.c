/* zermelo route's planning options at the command line: --via, the rhumb
 * line in the JSON, --objective pareto, --max-wait and their bad values, on
 * a small synthetic calm forecast in a directory of this test's own (safe
 * when several test runs share /tmp).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include "support/cli_fixtures.h"
#include <stdio.h>
#include <string.h>

static char dir[64];

static void setup(void)
{
    zt_calm_forecast(dir, sizeof dir, "cliroute", 96);
}

static void teardown(void)
{
    cr_assert_eq(temp_dir_remove(dir), 0);
}

static run *route(const char *more)
{
    return zt_calm_route(dir, "0.5", more);
}

Test(cli_route, via_rhumb_pareto_and_bad_values, .init = setup, .fini = teardown, .timeout = 240)
{
    /* the route passes the waypoint: a leg ends there */
    run *r = route("--via 43.5,-25 --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"rhumb_line\":") && strstr(r->out, "\"great_circle\":"), "%s",
              r->out);
    cr_assert(strstr(r->out, "\"lat\": 43.50000") && strstr(r->out, "\"lon\": -25.00000"),
              "no leg starts at the waypoint:\n%s", r->out);
    cr_assert(strstr(r->out, "\"wait_h\":"), "%s", r->out);
    free(r);
    /* another NORDFORSK set than the ship's: in calm water the same route */
    r = route("--criteria naval --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"duration_h\": "), "%s", r->out);
    free(r);
    /* the front: fastest first, later ones burn less */
    r = route("--objective pareto --pareto-points 4 --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"pareto\":"), "%s", r->out);
    double prev_t = 0, prev_f = 1e300, h, f;
    int n = 0;
    for (const char *p = r->out; (p = strstr(p, "\"duration_h\": ")); p++) {
        cr_assert_eq(sscanf(p, "\"duration_h\": %lf", &h), 1);
        const char *q = strstr(p, "\"fuel_t\": ");
        cr_assert(q && sscanf(q, "\"fuel_t\": %lf", &f) == 1);
        cr_assert(h > prev_t && f < prev_f, "point %d: %.3f h %.3f t after %.3f h %.3f t", n, h,
                  f, prev_t, prev_f);
        prev_t = h;
        prev_f = f;
        n++;
    }
    cr_assert(n >= 2, "%d points:\n%s", n, r->out);
    free(r);
    /* bad values: usage (2) or range (4), naming the option */
    const struct {
        const char *args, *what;
        int code;
    } bad[] = {{"--via 95,-25", "--via", 4},
               {"--via 43", "--via", 2},
               {"--objective pareto --out x.csv", "pareto", 2},
               {"--objective pareto --pareto-points 1", "--pareto-points", 2},
               {"--max-wait -3", "--max-wait", 4},
               {"--threads 0", "--threads", 2},
               {"--criteria sailing", "--criteria", 2},
               {"--method isochrone --objective fuel --eta 2026-01-12T00:00Z", "isochrone", 2},
               {"--objective best", "--objective", 2}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        r = route(bad[k].args);
        cr_expect_eq(r->code, bad[k].code, "%s: exit %d: %s", bad[k].args, r->code, r->err);
        cr_expect(strstr(r->err, bad[k].what), "%s: %s", bad[k].args, r->err);
        free(r);
    }
}

/* A voyage that the forecast's end stops (16 h left, 17.5 h needed at the
 * service rating in calm water, though the bound of the speed over ground
 * would arrive in time: the search runs and every route is blocked) says so,
 * and names the end; it said "mostly by outside the forecast" before (and
 * "mostly by land or coast" where the grid meets a coast). */
Test(cli_route, forecast_end_is_named, .init = setup, .fini = teardown, .timeout = 120)
{
    char a[1024];
    snprintf(a, sizeof a,
             "route --ship ships/bulker-185.ship --forecast %s/calm.nc --from 42,-28 --to 42,-22 "
             "--depart 2026-01-13T08:00Z --resolution 0.5 --no-land --quiet",
             dir);
    run *r = zm(a);
    cr_assert_eq(r->code, 6, "%s", r->err);
    cr_assert(strstr(r->err, "every route is blocked by the end of the forecast at "
                             "2026-01-14T00:00Z: the ship does not arrive before it"),
              "%s", r->err);
    free(r);
}

/* A sea state the speed model refuses (a 35 s swell everywhere, beyond its
 * 30 s range of T1): the first edge's error, with the leg (where, when, at
 * which setting) and the piece where it failed, reaches the user. Before,
 * the search dropped the edge's message: "zermelo route: value out of
 * range". */
Test(cli_route, failing_edge_message_is_printed, .init = setup, .fini = teardown, .timeout = 120)
{
    char a[1024];
    snprintf(a, sizeof a,
             "synth --scenario uniform-current --hs 1 --t1 35 --wave-from 0 --region "
             "38,46,-32,-18 --res 0.5 --hours 96 --out %s/swell.nc",
             dir);
    run *r = zm(a);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    snprintf(a, sizeof a,
             "route --ship ships/bulker-185.ship --forecast %s/swell.nc --from 42,-28 --to 42,-22 "
             "--depart 2026-01-10T06:00Z --resolution 0.5 --no-land --quiet",
             dir);
    r = zm(a);
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "zermelo route: route search: leg 42.00 N 28.00 W -> ") == r->err,
              "%s", r->err);
    cr_assert(strstr(r->err, " leaving 2026-01-10T06:00Z at setting 1 of 5 (power "), "%s",
              r->err);
    cr_assert(strstr(r->err, "kW), piece at 42.00 N "), "%s", r->err);
    cr_assert(strstr(r->err, ": mean wave period T1 35 s is outside the model's range 0-30 s"),
              "%s", r->err);
    free(r);
}
