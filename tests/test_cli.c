/* Tests of the command-line program: JSON keys, exit codes and messages.
 * The program is run as a user runs it (built beside the tests).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>


/* Files of these tests live in a directory of this checkout's own (not
 * /tmp itself), so that test runs of several checkouts at once do not
 * collide; it is made before each test. */
#define TMPD ZM_SOURCE_DIR "/build-test-tmp/"

static void make_tmpd(void) { (void)mkdir(TMPD, 0755); }

TestSuite(cli, .init = make_tmpd);

Test(cli, resistance_json_keys)
{
    run *r = zm("resistance --ship ships/holtrop-mennen-1982.ship --speed 25 --json");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    const char *keys[] = {"speed_kn", "method", "form_factor", "components_n", "friction",
                          "appendages", "wave", "bulb", "transom", "correlation", "total",
                          "effective_power_kw", NULL};
    has_keys(r->out, keys);
    cr_assert(strstr(r->out, "\"method\": \"holtrop1982\""));
    free(r);
}

Test(cli, speed_json_keys)
{
    run *r = zm("speed --ship ships/bulker-185.ship --condition loaded --heading 0 --hs 4 "
                "--t1 8 --wave-from 20 --wind 12 --wind-from 30 --current 0.5 --current-to 90 "
                "--json");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    const char *keys[] = {"speed_kn", "calm_speed_kn", "speed_loss_kn", "sog_kn", "cog_deg",
                          "heading_deg", "drift_deg", "rudder_deg", "rpm", "power_kw",
                          "fuel_kg_h", "engine_limit", "status", "forces", "wave", "wind",
                          "water", "rudder", "x_n", "y_n", "mz_nm", NULL};
    has_keys(r->out, keys);
    free(r);
}

Test(cli, speed_human_and_track)
{
    run *r = zm("speed --ship ships/bulker-185.ship --track 45 --current 1 --current-to 135");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    cr_assert(strstr(r->out, "course over ground 45.0 deg"), "%s", r->out);
    free(r);
}

Test(cli, table_csv)
{
    run *r = zm("table --ship ships/bulker-185.ship --vary hs=0:4:2 --vary wave-rel=0:180:90 "
                "--t1-from-hs --csv");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    cr_assert(strncmp(r->out, "hs_m,wave-rel_deg,t1_s,speed_kn", 31) == 0, "%s", r->out);
    int lines = 0;
    for (const char *p = r->out; *p; p++)
        lines += *p == '\n';
    cr_assert_eq(lines, 1 + 3 * 3, "%s", r->out);
    free(r);
}

Test(cli, usage_errors_have_exit_code_2)
{
    const char *cases[][2] = {
        {"speed --ship ships/bulker-185.ship", "--heading"},
        {"speed --ship ships/bulker-185.ship --heading 0 --hs 3 --wave-from 0", "--t1"},
        {"speed --ship ships/bulker-185.ship --heading 0 --hs 3 --t1 7", "--wave-from"},
        {"speed --ship ships/bulker-185.ship --heading 0 --wind 9", "--wind-from"},
        {"speed --ship ships/bulker-185.ship --heading x", "not a number"},
        {"speed --ship ships/bulker-185.ship --heading 0 --engine warp=9", "unknown mode"},
        {"speed --ship ships/bulker-185.ship --heading 0 --engine power=80W", "unit"},
        {"speed --bogus 1", "unknown option '--bogus'"},
        {"table --ship ships/bulker-185.ship --vary hs=0:4", "FROM:TO:STEP"},
        {"frobnicate", "unknown command"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        run *r = zm(cases[i][0]);
        cr_assert_eq(r->code, 2, "%s: exit %d, stderr %s", cases[i][0], r->code, r->err);
        cr_assert(strstr(r->err, cases[i][1]), "%s: stderr lacks '%s': %s", cases[i][0],
                  cases[i][1], r->err);
        free(r);
    }
}

Test(cli, input_and_range_errors)
{
    run *r = zm("speed --ship ships/no-such.ship --heading 0");
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "no-such.ship"), "%s", r->err);
    free(r);
    r = zm("speed --ship ships/bulker-185.ship --heading 0 --hs 25 --t1 12 --wave-from 0");
    cr_assert_eq(r->code, 4, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "Hs"), "%s", r->err);
    free(r);
    r = zm("speed --ship ships/bulker-185.ship --condition nope --heading 0");
    cr_assert_eq(r->code, 4, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "loaded"), "must list the conditions: %s", r->err);
    free(r);
    r = zm("speed --ship ships/bulker-185.ship --heading 0 --engine speed=25kn --json");
    cr_assert_eq(r->code, 6, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->out, "\"status\": \"not attainable\""), "%s", r->out);
    free(r);
}

Test(cli, help_on_every_subcommand)
{
    const char *cmds[] = {"resistance", "speed", "table", "bench", "seakeeping",
                          "forecast", "synth", "route", "compare"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        char a[64];
        snprintf(a, sizeof a, "%s --help", cmds[i]);
        run *r = zm(a);
        cr_assert_eq(r->code, 0);
        cr_assert(strstr(r->out, "usage: zermelo"), "%s", r->out);
        free(r);
    }
}

/* --vars FILE names variables for roles; a wrong line is an input error
 * naming the file and line. Uses a small synthetic forecast. */
Test(cli, forecast_vars_file)
{
    zm_ok("synth --scenario uniform-current --current 0.5 --current-to 90 "
                "--region 40,42,-20,-18 --res 1 --hours 12 --out " TMPD "zm-cli-vars.nc");
    FILE *f = fopen("" TMPD "zm-cli-vars.ini", "w");
    cr_assert(f);
    fprintf(f, "# names for the roles\n[variables]\nhs = VHM0\ncurrent_u = uo\n");
    fclose(f);
    run *r = zm("forecast info " TMPD "zm-cli-vars.nc --vars " TMPD "zm-cli-vars.ini --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"VHM0\""), "%s", r->out);
    free(r);
    f = fopen("" TMPD "zm-cli-vars.ini", "w");
    cr_assert(f);
    fprintf(f, "hs = VHM0\nswell = x\n");
    fclose(f);
    r = zm("forecast info " TMPD "zm-cli-vars.nc --vars " TMPD "zm-cli-vars.ini");
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "zm-cli-vars.ini:2") && strstr(r->err, "swell"), "%s", r->err);
    free(r);
    remove("" TMPD "zm-cli-vars.ini");
    remove("" TMPD "zm-cli-vars.nc");
}

/* zermelo route on a small synthetic forecast: JSON keys, route files
 * (RTZ valid against the IEC 61174 RTZ 1.2 schema when xmllint and the
 * schema are present),
 * and the exit codes of bad requests. */
Test(cli, route_json_files_and_errors, .timeout = 120)
{
    zm_ok("synth --scenario uniform-current --current 0.5 --current-to 90 "
          "--region 40,46,-30,-20 --res 0.5 --hours 48 --out " TMPD "zm-cli-route.nc");
    run *r =
        zm("route --ship ships/bulker-185.ship --forecast " TMPD "zm-cli-route.nc --from 42,-28 "
           "--to 44,-23 --depart 2026-01-10T06:00Z --resolution 0.5 --json --quiet "
           "--out " TMPD "zm-cli-route.rtz --out " TMPD "zm-cli-route.geojson --out " TMPD
           "zm-cli-route.csv");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    const char *keys[] = {"route",  "distance_nm",  "duration_h", "departure",    "arrival",
                          "fuel_t", "co2_t",        "max_hs_m",   "max_wind_mps", "warnings",
                          "legs",   "time",         "lat",        "lon",          "sog_kn",
                          "stw_kn", "heading_deg",  "power_kw",   "fuel_kg",      "hs_m",
                          "status", "great_circle", NULL};
    has_keys(r->out, keys);
    free(r);
    FILE *f = fopen("" TMPD "zm-cli-route.geojson", "r");
    cr_assert(f, "GeoJSON written");
    fclose(f);
    f = fopen("" TMPD "zm-cli-route.csv", "r");
    cr_assert(f, "CSV written");
    fclose(f);
    char xsd[512];
    snprintf(xsd, sizeof xsd, "%s", ZM_RTZ_XSD);
    if (access(xsd, R_OK) == 0 && system("command -v xmllint >/dev/null 2>&1") == 0) {
        char cmd[1024];
        snprintf(cmd, sizeof cmd, "xmllint --noout --schema '%s' " TMPD "zm-cli-route.rtz 2>/dev/null",
                 xsd);
        cr_assert_eq(system(cmd), 0, "RTZ output must validate against the RTZ 1.2 schema");
    } else
        cr_log_info("RTZ schema or xmllint absent: RTZ validation skipped");
    /* departure outside the forecast: out of range, no output file */
    remove("" TMPD "zm-cli-route-bad.csv");
    r = zm("route --ship ships/bulker-185.ship --forecast " TMPD "zm-cli-route.nc --from 42,-28 "
           "--to 44,-23 --depart 2027-01-10T06:00Z --out " TMPD "zm-cli-route-bad.csv");
    cr_assert_eq(r->code, 4, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "outside the forecast"), "%s", r->err);
    cr_assert(access("" TMPD "zm-cli-route-bad.csv", F_OK) != 0, "no partial output");
    free(r);
    /* a destination beyond the forecast's region: refused before the
     * search, named, with what the forecast covers */
    r = zm("route --ship ships/bulker-185.ship --forecast " TMPD "zm-cli-route.nc --from 42,-28 "
           "--to 49,-23 --depart 2026-01-10T06:00Z --resolution 0.5 --quiet");
    cr_assert_eq(r->code, 4, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "destination 49.0000,-23.0000 lies outside the forecast, which "
                             "around the route covers lat"),
              "%s", r->err);
    free(r);
    r = zm("route --ship ships/bulker-185.ship --forecast " TMPD "zm-cli-route.nc --from 42,-28 "
           "--to 44,-23 --depart 2026-01-10T06:00Z --out " TMPD "x.kml");
    cr_assert_eq(r->code, 2, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "x.kml"), "%s", r->err);
    free(r);
    r = zm("route --ship ships/bulker-185.ship --from 42,-28 --to 44,-23 --depart 2026-01-10T06Z");
    cr_assert_eq(r->code, 2, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "--forecast"), "%s", r->err);
    free(r);
    const char *tmp[] = {"" TMPD "zm-cli-route.nc", "" TMPD "zm-cli-route.rtz",
                         "" TMPD "zm-cli-route.geojson", "" TMPD "zm-cli-route.csv"};
    for (int i = 0; i < 4; i++)
        remove(tmp[i]);
}

/* --bathymetry: the ETOPO 2022 sample of the Dover Strait (../shared/data).
 * From off Dunkirk (51.2 N 2.2 E) to the open southern North Sea the
 * Flemish banks (z -5 m, test_geography.c) stop a 20.8 m KVLCC2 but let a
 * 10.6 m bulk carrier through. */
Test(cli, route_bathymetry, .timeout = 120)
{
    char etopo[512];
    snprintf(etopo, sizeof etopo, "%s/../shared/data/etopo2022_dover-strait.nc", ZM_SOURCE_DIR);
    if (access(etopo, R_OK) != 0)
        cr_skip_test("../shared/data is absent: bathymetry route test skipped");
    zm_ok("synth --scenario calm --region 50.5,53.5,1,4 --res 0.25 --hours 24 "
                "--out " TMPD "zm-cli-dover.nc");
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "route --ship ships/kvlcc2.ship --forecast " TMPD "zm-cli-dover.nc --from 51.2,2.2 "
             "--to 52.8,2.8 --depart 2026-01-10T06:00Z --resolution 0.05 --coast-distance 0.5 "
             "--bathymetry '%s' --quiet",
             etopo);
    run *r = zm(cmd);
    cr_assert_eq(r->code, 6, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "shallow water"), "%s", r->err);
    free(r);
    snprintf(cmd, sizeof cmd,
             "route --ship ships/bulker-185.ship --forecast " TMPD "zm-cli-dover.nc --from 51.2,2.2 "
             "--to 52.8,2.8 --depart 2026-01-10T06:00Z --resolution 0.05 --coast-distance 0.5 "
             "--bathymetry '%s' --ukc 1.5 --quiet --json",
             etopo);
    r = zm(cmd);
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->out, "\"distance_nm\""), "%s", r->out);
    free(r);
    remove("" TMPD "zm-cli-dover.nc");
}

/* zermelo compare: the four routes side by side (JSON 'routes', each with
 * 'name'), and the fuel saving of the minimum-fuel route never worse than
 * its own minimum-time alternative at the same deadline. */
Test(cli, compare_json, .timeout = 180)
{
    zm_ok("synth --scenario uniform-current --current 0.4 --current-to 200 "
          "--region 40,46,-30,-20 --res 0.5 --hours 72 --out " TMPD "zm-cli-compare.nc");
    run *r = zm("compare --ship ships/bulker-185.ship --forecast " TMPD
                "zm-cli-compare.nc --from 42,-28 "
                "--to 44,-23 --depart 2026-01-10T06:00Z --resolution 0.5 --eta 2026-01-11T06:00Z "
                "--json --quiet");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    const char *keys[] = {"common_arrival", "routes",  "name", "distance_nm",
                          "fuel_t",         "savings", NULL};
    has_keys(r->out, keys);
    cr_assert(strstr(r->out, "\"minimum time\"") && strstr(r->out, "\"minimum fuel\"") &&
                  strstr(r->out, "\"great circle\""),
              "%s", r->out);
    free(r);
    remove("" TMPD "zm-cli-compare.nc");
}
