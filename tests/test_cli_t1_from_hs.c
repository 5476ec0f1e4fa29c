/* --t1-from-hs at the command line (issue 14, 6): a forecast with Hs but no
 * wave period (GFS-Wave's HTSGW, a met.no WAM file) is sampled with Hs and
 * status "no period"; route, compare and audit refuse it before the search
 * naming the file and the option; with --t1-from-hs, T1 = 3.86 sqrt(Hs)
 * (IMO MEPC.1/Circ.796) is derived and stated in every output; where the
 * files have a period the option changes nothing and a note says so.
 * Forecasts are made with ncgen in a directory of this test's own.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char dir[64];

static void setup(void)
{
    temp_dir_make(dir, sizeof dir, "t1hs");
}

static void teardown(void)
{
    cr_assert_eq(temp_dir_remove(dir), 0);
}

TestSuite(cli_t1_from_hs, .init = setup, .fini = teardown);

static run *zmf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static run *zmf(const char *fmt, ...)
{
    char args[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    return zm(args);
}

/* The number after "KEY": in JSON text (the first); NAN if absent or null. */
static double json_number(const char *text, const char *key)
{
    char k[64];
    snprintf(k, sizeof k, "\"%s\": ", key);
    const char *p = strstr(text, k);
    double v;
    if (!p || sscanf(p + strlen(k), "%lf", &v) != 1)
        return NAN;
    return v;
}

/* hs_no_period.cdl (Hs 2.5 m, waves from 90 deg, no period) as dir/hs.nc */
static void fixture_nc(void)
{
    char c[1024];
    snprintf(c, sizeof c,
             "ncgen -k nc4 -o '%s/hs.nc' '" ZM_SOURCE_DIR "/tests/fixtures/cdl/hs_no_period.cdl'",
             dir);
    cr_assert_eq(system(c), 0, "%s", c);
}

Test(cli_t1_from_hs, sample_and_info_with_and_without_the_option)
{
    fixture_nc();
    const double t1 = 3.86 * sqrt(2.5); /* 6.1032 s */
    /* without: Hs shown, no period, T1 null, the note names the option */
    run *r = zmf("forecast sample %s/hs.nc --pos 41,-29 --at 2026-01-10T03:00Z --json", dir);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"status\": \"no period\"") && strstr(r->out, "\"t1_s\": null") &&
                  strstr(r->out, "\"t1_source\": null") && strstr(r->out, "--t1-from-hs"),
              "%s", r->out);
    cr_assert_float_eq(json_number(r->out, "hs_m"), 2.5, 1e-4);
    free(r);
    /* with: T1 = 3.86 sqrt(Hs), stated in the JSON and on stderr */
    r = zmf("forecast sample %s/hs.nc --pos 41,-29 --at 2026-01-10T03:00Z --json --t1-from-hs",
            dir);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"status\": \"ok\"") &&
                  strstr(r->out, "\"t1_source\": \"derived from Hs (T1 = 3.86 sqrt(Hs), IMO "
                                 "MEPC.1/Circ.796)\""),
              "%s", r->out);
    double hs = json_number(r->out, "hs_m");
    cr_assert_float_eq(hs, 2.5, 1e-4);
    cr_assert_float_eq(json_number(r->out, "t1_s"), 3.86 * sqrt(hs), 1e-4, "%s", r->out);
    cr_assert_float_eq(json_number(r->out, "t1_s"), t1, 1e-4);
    cr_assert(strstr(r->err, "T1 derived from Hs 'VHM0'") && strstr(r->err, "MEPC.1/Circ.796"),
              "%s", r->err);
    free(r);
    r = zmf("forecast sample %s/hs.nc --pos 41,-29 --at 2026-01-10T03:00Z --t1-from-hs", dir);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, ": ok\n") && strstr(r->out, "Hs 2.50 m, T1 6.10 s (derived from Hs"),
              "%s", r->out);
    free(r);
    /* info: what routing lacks names the option; with it, routing is possible and says how */
    r = zmf("forecast info %s/hs.nc", dir);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "missing for routing: t1") && strstr(r->out, "--t1-from-hs"), "%s",
              r->out);
    free(r);
    r = zmf("forecast info %s/hs.nc --t1-from-hs", dir);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "routing: all needed fields present, T1 derived from Hs") &&
                  !strstr(r->out, "missing for routing"),
              "%s", r->out);
    free(r);
    r = zmf("forecast info %s/hs.nc --t1-from-hs --json", dir);
    cr_assert(strstr(r->out, "\"routing_possible\": true") &&
                  strstr(r->out, "\"t1_derived_from_hs\": true"),
              "%s", r->out);
    free(r);
}

/* A file with a period: the option is not needed, the file's T1 is kept
 * and a note says so. */
Test(cli_t1_from_hs, a_period_in_the_file_is_kept)
{
    run *s = zmf("synth --scenario calm --region 40,42,-30,-28 --res 1 --hours 6 --out "
                 "%s/calm.nc",
                 dir);
    cr_assert_eq(s->code, 0, "%s", s->err);
    free(s);
    run *a = zmf("forecast sample %s/calm.nc --pos 41,-29 --at 2026-01-10T03:00Z --json", dir);
    run *b = zmf("forecast sample %s/calm.nc --pos 41,-29 --at 2026-01-10T03:00Z --json "
                 "--t1-from-hs",
                 dir);
    cr_assert(a->code == 0 && b->code == 0, "%s%s", a->err, b->err);
    double ta = json_number(a->out, "t1_s"), tb = json_number(b->out, "t1_s");
    cr_assert(isfinite(ta) && ta == tb, "T1 %g without, %g with the option", ta, tb);
    cr_assert(strstr(b->out, "\"t1_source\": \"file\""), "%s", b->out);
    cr_assert(strstr(b->err, "--t1-from-hs was not needed") && strstr(b->err, "VTM01"), "%s",
              b->err);
    cr_assert(!strstr(a->err, "--t1-from-hs"), "%s", a->err);
    free(a);
    free(b);
}

/* A small forecast without a period around 42 N, 30-20 W, 48 h: Hs 2.5 m,
 * waves from the west. */
static void route_forecast(void)
{
    char path[128];
    snprintf(path, sizeof path, "%s/r.cdl", dir);
    FILE *f = fopen(path, "w");
    cr_assert(f);
    const int nt = 9, nlat = 5, nlon = 11;
    fprintf(f,
            "netcdf r {\ndimensions: time = %d ; latitude = %d ; longitude = %d ;\n"
            "variables:\n"
            " double time(time) ; time:units = \"hours since 2026-01-10 00:00:00\" ;\n"
            "  time:standard_name = \"time\" ;\n"
            " double latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
            " double longitude(longitude) ; longitude:units = \"degrees_east\" ;\n"
            " float VHM0(time, latitude, longitude) ; VHM0:units = \"m\" ;\n"
            "  VHM0:standard_name = \"sea_surface_wave_significant_height\" ;\n"
            " float VMDR(time, latitude, longitude) ; VMDR:units = \"degree\" ;\n"
            "  VMDR:standard_name = \"sea_surface_wave_from_direction\" ;\n"
            "data:\n time = ",
            nt, nlat, nlon);
    for (int k = 0; k < nt; k++)
        fprintf(f, "%s%d", k ? ", " : "", 6 * k);
    fprintf(f, " ;\n latitude = ");
    for (int j = 0; j < nlat; j++)
        fprintf(f, "%s%d", j ? ", " : "", 40 + j);
    fprintf(f, " ;\n longitude = ");
    for (int i = 0; i < nlon; i++)
        fprintf(f, "%s%d", i ? ", " : "", -30 + i);
    const char *var[2] = {"VHM0", "VMDR"}, *val[2] = {"2.5", "270"};
    for (int v = 0; v < 2; v++) {
        fprintf(f, " ;\n %s = ", var[v]);
        for (int k = 0; k < nt * nlat * nlon; k++)
            fprintf(f, "%s%s", k ? ", " : "", val[v]);
    }
    fprintf(f, " ;\n}\n");
    fclose(f);
    char c[512];
    snprintf(c, sizeof c, "ncgen -k nc4 -o '%s/r.nc' '%s/r.cdl'", dir, dir);
    cr_assert_eq(system(c), 0, "%s", c);
}

#define ROUTE                                                                                      \
    "route --ship ships/bulker-185.ship --forecast %s/r.nc --from 42,-28 --to 42,-22 "             \
    "--depart 2026-01-10T06:00Z --resolution 0.5 --no-land --quiet"

Test(cli_t1_from_hs, route_compare_audit_refused_without_planned_with, .timeout = 240)
{
    route_forecast();
    /* without the option: refused before the search, naming the file and the option */
    run *r = zmf(ROUTE, dir);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "r.nc: the forecast has Hs ('VHM0') but no wave period") &&
                  strstr(r->err, "--t1-from-hs"),
              "%s", r->err);
    cr_assert(!strstr(r->err, "search"), "%s", r->err);
    free(r);
    r = zmf("compare --ship ships/bulker-185.ship --forecast %s/r.nc --from 42,-28 --to 42,-22 "
            "--depart 2026-01-10T06:00Z --resolution 0.5 --no-land --quiet",
            dir);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "no wave period") && strstr(r->err, "--t1-from-hs"), "%s", r->err);
    free(r);
    /* with it: a route, whose JSON warnings and text notes state the derivation */
    r = zmf(ROUTE " --t1-from-hs --json --out %s/r.csv", dir, dir);
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    const char *w = "wave period derived from Hs by T1 = 3.86 sqrt(Hs), IMO MEPC.1/Circ.796";
    const char *route = strstr(r->out, "\"route\":");
    cr_assert(route && strstr(route, w), "%s", r->out);
    cr_assert(strstr(r->err, "T1 derived from Hs 'VHM0'"), "%s", r->err);
    free(r);
    /* the legs met T1 = 3.86 sqrt(2.5 m) = 6.10 s (the CSV's column t1_s) */
    char path[128], line[512];
    snprintf(path, sizeof path, "%s/r.csv", dir);
    FILE *csv = fopen(path, "r");
    cr_assert(csv && fgets(line, sizeof line, csv) && strstr(line, ",hs_m,t1_s,"), "%s", line);
    int col = 0; /* t1_s's column, counted from 0, found by its name in the header */
    for (const char *h = line; h < strstr(line, ",t1_s,"); h++)
        col += *h == ',';
    col++;
    int rows = 0;
    while (fgets(line, sizeof line, csv)) {
        const char *p = line;
        for (int c = 0; c < col && p; c++)
            p = (p = strchr(p, ',')) ? p + 1 : NULL;
        cr_assert(p, "%s", line);
        if (*p == ',') /* the arrival row has no weather */
            continue;
        cr_assert_float_eq(strtod(p, NULL), 3.86 * sqrt(2.5), 0.006, "%s", line);
        rows++;
    }
    fclose(csv);
    cr_assert(rows > 0);
    r = zmf(ROUTE " --t1-from-hs", dir);
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "  note: wave period derived from Hs"), "%s", r->out);
    free(r);
    /* audit of the route's CSV: refused without, stated with */
    r = zmf("audit --ship ships/bulker-185.ship --forecast %s/r.nc --track %s/r.csv --no-land "
            "--no-hindsight",
            dir, dir);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "no wave period") && strstr(r->err, "--t1-from-hs"), "%s", r->err);
    free(r);
    r = zmf("audit --ship ships/bulker-185.ship --forecast %s/r.nc --track %s/r.csv --no-land "
            "--no-hindsight --json --t1-from-hs",
            dir, dir);
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    const char *ws = strstr(r->out, "\"warnings\":");
    cr_assert(ws && strstr(ws, w), "%s", r->out);
    free(r);
}
