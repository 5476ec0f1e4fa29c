/* The demo forecast (`zermelo synth --scenario north-atlantic-storm`, the
 * file `make demo` plans through): minimum fuel at a deadline arrives by it
 * and burns less than the great circle sailed at the constant setting that
 * arrives by the same time (within 0.25 % of the voyage before it). The demo's own voyage (English
 * Channel to New York) cannot show it: its great circle is blocked at every setting by the storm
 * (README, Known weaknesses); this voyage on the same forecast, Lisbon to Bermuda, meets the
 * storm's southern swell on the great circle only. SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char dir[64];

static void setup(void)
{
    temp_dir_make(dir, sizeof dir, "demo");
}

static void teardown(void)
{
    cr_assert_eq(temp_dir_remove(dir), 0);
}

/* The number after "key": in the route object named `name` of compare's
 * JSON; NAN where either is missing. */
static double route_value(const char *json, const char *name, const char *key)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"name\": \"%s\"", name);
    const char *p = strstr(json, pat);
    if (!p)
        return NAN;
    const char *end = strchr(p, '}');
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *v = strstr(p, pat);
    if (!v || (end && v > end))
        return NAN;
    return strtod(v + strlen(pat), NULL);
}

/* The string after "key": in the route object named `name`, copied to out. */
static int route_string(const char *json, const char *name, const char *key, char *out, size_t n)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"name\": \"%s\"", name);
    const char *p = name[0] ? strstr(json, pat) : json;
    if (!p)
        return 0;
    snprintf(pat, sizeof pat, "\"%s\": \"", key);
    const char *v = strstr(p, pat);
    if (!v)
        return 0;
    v += strlen(pat);
    const char *q = strchr(v, '"');
    if (!q || (size_t)(q - v) >= n)
        return 0;
    memcpy(out, v, (size_t)(q - v));
    out[q - v] = 0;
    return 1;
}

Test(demo, minimum_fuel_beats_the_great_circle_at_the_same_arrival, .init = setup, .fini = teardown,
     .timeout = 600)
{
    char a[512];
    snprintf(a, sizeof a, "synth --scenario north-atlantic-storm --out %s/storm.nc", dir);
    zm_ok(a);
    snprintf(a, sizeof a,
             "compare --ship ships/bulker-185.ship --forecast %s/storm.nc --from 38.6,-9.6 "
             "--to 32.4,-64.5 --depart 2026-01-10T12:00Z --eta 2026-01-19T00:00Z "
             "--resolution 2 --json --quiet",
             dir);
    run *r = zm(a);
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    double fuel = route_value(r->out, "minimum fuel", "fuel_t");
    double gc = route_value(r->out, "great circle, same arrival", "fuel_t");
    char arrive[32], eta[32];
    cr_assert(route_string(r->out, "minimum fuel", "arrival", arrive, sizeof arrive), "%s", r->out);
    cr_assert(route_string(r->out, "", "common_arrival", eta, sizeof eta), "%s", r->out);
    cr_log_info("minimum fuel %.2f t arriving %s, the great circle at the same arrival %.2f t "
                "(deadline %s)",
                fuel, arrive, gc, eta);
    cr_assert(fuel == fuel && gc == gc, "%s", r->out);
    /* ISO times in the same format compare as strings */
    cr_assert_leq(strcmp(arrive, eta), 0, "arrives %s after the deadline %s", arrive, eta);
    cr_assert_lt(fuel, gc, "minimum fuel %.2f t against the great circle's %.2f t", fuel, gc);
    /* the great circle fitted to the deadline: arriving within 0.25 % of the
     * voyage (the fit's tolerance) before it, at a setting between two of
     * the five */
    char gc_arrive[32];
    cr_assert(
        route_string(r->out, "great circle, same arrival", "arrival", gc_arrive, sizeof gc_arrive),
        "%s", r->out);
    double gc_h = route_value(r->out, "great circle, same arrival", "duration_h");
    double dur_h = 8.5 * 24; /* 2026-01-10T12Z to 2026-01-19T00Z */
    cr_assert_leq(strcmp(gc_arrive, eta), 0, "%s", gc_arrive);
    cr_assert_geq(gc_h, dur_h * (1 - 2.5e-3), "the great circle arrives %.2f h early",
                  dur_h - gc_h);
    cr_assert(strstr(r->out, "the constant setting that arrives by then"), "%s", r->out);
    free(r);
}
