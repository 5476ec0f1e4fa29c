/* Values that cannot be true (issue 14, section 3): forecast values outside
 * what the sea, wind and currents can be (a wrong unit such as Hs in
 * 'furlong'), fields with no value at all, operator limits of 0 or below,
 * engine settings beyond the engine. Library checks and the CLI's messages
 * and exit codes.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "helpers.h"

#define TMPD ZM_SOURCE_DIR "/build-test-tmp/"

static void make_tmpd(void) { (void)mkdir(TMPD, 0755); }

TestSuite(plausible, .init = make_tmpd);

/* ---- library ------------------------------------------------------------ */

static void field_free(zm_field *f)
{
    free(f->time_s);
    free(f->data);
}

/* A test_field (46 x 91 points from 20 N, 80 W, 2 times) of `value`, with
 * one point (time 1, lat 25 N, lon 70 W) set to `odd`. */
static zm_field field_with(zm_field_role role, double value, double odd)
{
    zm_field f = test_field(role);
    size_t n = 2 * 46 * 91;
    for (size_t k = 0; k < n; k++)
        f.data[k] = (float)value;
    f.data[(size_t)(1 * 46 + 5) * 91 + 10] = (float)odd;
    return f;
}

Test(plausible, field_check_counts_and_locates)
{
    zm_field f = field_with(ZM_ROLE_HS, 2.0, -3.0);
    zm_field_check c;
    zm_field_check_values(&f, &c);
    cr_assert_eq(c.n, 2 * 46 * 91);
    cr_assert_eq(c.nbad, 1);
    cr_assert_eq(c.nmissing, 0);
    cr_assert_float_eq(c.lo, 0, 0);
    cr_assert_float_eq(c.hi, 30, 0);
    cr_assert_float_eq(c.first_value, -3, 0);
    cr_assert_float_eq(c.first_lat_deg, 25, 1e-12);
    cr_assert_float_eq(c.first_lon_deg, -70, 1e-12);
    cr_assert_float_eq(c.first_time_s, f.time_s[1], 0);
    field_free(&f);
    /* the edges of every role's range are possible; beyond them not */
    const struct {
        zm_field_role r;
        double ok, bad;
    } cases[] = {
        {ZM_ROLE_HS, 0, 30.5},          {ZM_ROLE_HS, 30, -0.01},     {ZM_ROLE_T1, 40, 41},
        {ZM_ROLE_TP, 0, -1},            {ZM_ROLE_TM10, 25, 400},     {ZM_ROLE_TM02, 20, 1e4},
        {ZM_ROLE_WIND_U, -100, -101},   {ZM_ROLE_WIND_V, 100, 150},  {ZM_ROLE_CURRENT_U, 12, 13},
        {ZM_ROLE_CURRENT_V, -12, -50},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        zm_field g = field_with(cases[k].r, cases[k].ok, cases[k].ok);
        zm_field_check_values(&g, &c);
        cr_expect_eq(c.nbad, 0, "%s %g", zm_field_role_name(cases[k].r), cases[k].ok);
        field_free(&g);
        g = field_with(cases[k].r, cases[k].ok, cases[k].bad);
        zm_field_check_values(&g, &c);
        cr_expect_eq(c.nbad, 1, "%s %g", zm_field_role_name(cases[k].r), cases[k].bad);
        field_free(&g);
    }
    /* any finite direction is a direction */
    zm_field d = field_with(ZM_ROLE_WAVE_FROM, 1.0, 100.0);
    zm_field_check_values(&d, &c);
    cr_assert_eq(c.nbad, 0);
    field_free(&d);
}

/* zm_forecast_check_values: ZM_ERANGE naming file, variable, declared
 * units, count and place; ZM_EPARSE for a field with no value; calm and
 * real ranges pass. */
Test(plausible, forecast_check_values)
{
    zm_forecast *fc = uniform_forecast(0.5, 0.2); /* Hs 0 (calm), T1 6 s */
    zm_error err = {0};
    cr_assert_eq(zm_forecast_check_values(fc, &err), ZM_OK, "%s", err.msg);
    zm_forecast_destroy(fc);

    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    zm_field f = field_with(ZM_ROLE_HS, 402.3, 402.3);
    snprintf(f.file, sizeof f.file, "waves.nc");
    snprintf(f.variable, sizeof f.variable, "VHM0");
    snprintf(f.units, sizeof f.units, "furlong");
    cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_forecast_check_values(fc, &err), ZM_ERANGE);
    const char *want[] = {"waves.nc: variable 'VHM0' (hs, declared in 'furlong')",
                          "8372 of 8372 values are not physically possible",
                          "outside 0..30 m", "the first 402.3 m at 2026-01-01T00:00Z, 20.0000 N "
                                             "80.0000 W"};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++)
        cr_expect(strstr(err.msg, want[k]), "'%s' not in '%s'", want[k], err.msg);
    zm_forecast_destroy(fc);

    /* every value missing: no data, not "present" */
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    f = field_with(ZM_ROLE_HS, (double)NAN, (double)NAN);
    snprintf(f.variable, sizeof f.variable, "VHM0");
    cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_forecast_check_values(fc, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "variable 'VHM0' (hs) has no value: all 8372 values are missing"),
              "%s", err.msg);
    zm_forecast_destroy(fc);
}

/* ---- the command line ------------------------------------------------- */

/* A small waves file by ncgen: 2 times, 3 x 4 points (54-55 N, 13-14.5 E),
 * Hs in hs_units with the values hs_data, T1 and direction plausible. */
static void write_waves(const char *path, const char *hs_units, const char *hs_data)
{
    char cdl[512], cmd[1200];
    snprintf(cdl, sizeof cdl, "%s.cdl", path);
    FILE *f = fopen(cdl, "w");
    cr_assert_not_null(f);
    fprintf(f,
            "netcdf waves {\n"
            "dimensions: time = 2 ; latitude = 3 ; longitude = 4 ;\n"
            "variables:\n"
            "  double time(time) ; time:units = \"hours since 2023-07-20 10:00:00\" ;\n"
            "  float latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
            "  float longitude(longitude) ; longitude:units = \"degrees_east\" ;\n"
            "  float VHM0(time, latitude, longitude) ; VHM0:units = \"%s\" ;\n"
            "  VHM0:standard_name = \"sea_surface_wave_significant_height\" ;\n"
            "  float VTM01(time, latitude, longitude) ; VTM01:units = \"s\" ;\n"
            "  VTM01:standard_name = \"sea_surface_wave_mean_period_from_variance_spectral_"
            "density_first_frequency_moment\" ;\n"
            "  float VMDR(time, latitude, longitude) ; VMDR:units = \"degree\" ;\n"
            "  VMDR:standard_name = \"sea_surface_wave_from_direction\" ;\n"
            "data:\n"
            "  time = 0, 3 ;\n  latitude = 54, 54.5, 55 ;\n  longitude = 13, 13.5, 14, 14.5 ;\n"
            "  VHM0 = %s ;\n"
            "  VTM01 = 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6 ;\n"
            "  VMDR = 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, 90, "
            "90, 90, 90, 90, 90, 90 ;\n"
            "}\n",
            hs_units, hs_data);
    fclose(f);
    snprintf(cmd, sizeof cmd, "ncgen -k nc4 -o '%s' '%s'", path, cdl);
    cr_assert_eq(system(cmd), 0, "%s", cmd);
    unlink(cdl);
}

static const char *const HS_RAMP = "0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, "
                                   "1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.1, 2.2, 2.3, 2.4, 2.5, 2.6";

/* Hs in furlong (a valid udunits length: x 201.168 m), in km, or negative:
 * `forecast info` lists the field as not plausible and exits 4; `sample`
 * and `route` refuse before anything else, naming variable, unit, count
 * and place. */
Test(plausible, cli_forecast_values_that_cannot_be_true, .timeout = 60)
{
    const char *nc = TMPD "zm-plaus-waves.nc";
    const struct {
        const char *units, *data, *what;
    } cases[] = {
        {"furlong", NULL, "24 of 24 values are not physically possible"},
        {"km", NULL, "24 of 24 values"},
        {"m",
         "0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, "
         "1.5, 1.6, 1.7, 1.8, 1.9, -3, 2.1, 2.2, 2.3, 2.4, 2.5, 2.6",
         "1 of 24 values are not physically possible (outside 0..30 m"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        write_waves(nc, cases[k].units, cases[k].data ? cases[k].data : HS_RAMP);
        char unit[64];
        snprintf(unit, sizeof unit, "declared in '%s'", cases[k].units);
        run *r = zm("forecast info " TMPD "zm-plaus-waves.nc");
        cr_expect_eq(r->code, 4, "%s: info exit %d: %s", cases[k].units, r->code, r->err);
        cr_expect(strstr(r->out, "NOT PLAUSIBLE") && strstr(r->out, "routing: not possible"),
                  "%s: %s", cases[k].units, r->out);
        cr_expect(!strstr(r->out, "all needed fields present"), "%s", r->out);
        cr_expect(strstr(r->err, "'VHM0'") && strstr(r->err, unit) &&
                      strstr(r->err, cases[k].what),
                  "%s: %s", cases[k].units, r->err);
        free(r);
        r = zm("forecast info " TMPD "zm-plaus-waves.nc --json");
        cr_expect_eq(r->code, 4);
        cr_expect(strstr(r->out, "\"routing_possible\": false"), "%s", r->out);
        free(r);
        r = zm("forecast sample " TMPD "zm-plaus-waves.nc --at 2023-07-20T10Z --pos 54.2,13.2");
        cr_expect_eq(r->code, 4, "%s: sample exit %d: %s", cases[k].units, r->code, r->err);
        cr_expect(strstr(r->err, cases[k].what), "%s", r->err);
        cr_expect(!strstr(r->out, ": ok"), "%s", r->out);
        free(r);
        r = zm("route --ship ships/bulker-185.ship --forecast " TMPD "zm-plaus-waves.nc "
               "--from 54.2,13.2 --to 54.8,14.2 --depart 2023-07-20T10Z --quiet --no-land");
        cr_expect_eq(r->code, 4, "%s: route exit %d: %s", cases[k].units, r->code, r->err);
        cr_expect(strstr(r->err, "zermelo route:") && strstr(r->err, cases[k].what), "%s",
                  r->err);
        cr_expect(!strstr(r->err, "drift or rudder"), "%s", r->err);
        free(r);
    }
    /* the negative value's place: time 1 (13:00), 54.5 N 13.5 E */
    run *r = zm("forecast sample " TMPD "zm-plaus-waves.nc --at 2023-07-20T10Z --pos 54.2,13.2");
    cr_expect(strstr(r->err, "the first -3 m at 2023-07-20T13:00Z, 54.5000 N 13.5000 E"), "%s",
              r->err);
    free(r);
    /* metres: plausible, as before */
    write_waves(nc, "m", HS_RAMP);
    r = zm("forecast info " TMPD "zm-plaus-waves.nc");
    cr_expect_eq(r->code, 0, "%s", r->err);
    cr_expect(strstr(r->out, "routing: all needed fields present"), "%s", r->out);
    free(r);
    r = zm("forecast sample " TMPD "zm-plaus-waves.nc --at 2023-07-20T10Z --pos 54.2,13.2");
    cr_expect_eq(r->code, 0, "%s", r->err);
    free(r);
    remove(nc);
}

/* An Hs field of which every value is missing is not "present": info says
 * so (and not "all needed fields present"); a search refuses it (exit 3). */
Test(plausible, cli_all_missing_field_is_not_present, .timeout = 60)
{
    const char *nc = TMPD "zm-plaus-nan.nc";
    write_waves(nc, "m",
                "NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, "
                "NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN, NaN");
    run *r = zm("forecast info " TMPD "zm-plaus-nan.nc");
    cr_expect_eq(r->code, 0, "%s", r->err);
    cr_expect(strstr(r->out, "missing 100.0 %"), "%s", r->out);
    cr_expect(strstr(r->out,
                     "missing for routing: hs (significant wave height): every value is missing"),
              "%s", r->out);
    cr_expect(!strstr(r->out, "all needed fields present"), "%s", r->out);
    free(r);
    r = zm("forecast info " TMPD "zm-plaus-nan.nc --json");
    cr_expect(strstr(r->out, "\"routing_possible\": false"), "%s", r->out);
    free(r);
    r = zm("route --ship ships/bulker-185.ship --forecast " TMPD "zm-plaus-nan.nc "
           "--from 54.2,13.2 --to 54.8,14.2 --depart 2023-07-20T10Z --quiet --no-land");
    cr_expect_eq(r->code, 3, "route exit %d: %s", r->code, r->err);
    cr_expect(strstr(r->err, "variable 'VHM0' (hs) has no value: all 24 values are missing"),
              "%s", r->err);
    free(r);
    remove(nc);
}

/* Limits of 0 or below are not "no limit": a usage error naming the option,
 * before any file is read (the forecast named here does not exist). */
Test(plausible, cli_operator_limits_refused)
{
    const char *base = "--ship ships/bulker-185.ship --forecast " TMPD "no-such.nc "
                       "--from 50,-20 --to 51,-18 --depart 2026-01-12T00:00Z --quiet";
    const struct {
        const char *cmd, *opt, *what;
    } cases[] = {
        {"route", "--max-hs 0", "option '--max-hs': must be above 0 m, got 0"},
        {"route", "--max-hs -1", "option '--max-hs': must be above 0 m, got -1"},
        {"route", "--max-wind 0", "option '--max-wind': must be above 0 m/s, got 0"},
        {"compare", "--max-wind -3", "option '--max-wind': must be above 0 m/s, got -3"},
        {"route", "--coast-distance -5", "option '--coast-distance': must lie in 0-100 nm"},
        {"route", "--coast-distance 5000", "option '--coast-distance': must lie in 0-100 nm"},
        {"route", "--resolution 0", "option '--resolution': must lie in (0.005, 5] deg, got 0"},
        {"compare", "--resolution -1", "option '--resolution': must lie in (0.005, 5] deg"},
        {"route", "--max-hs 0x5", "option '--max-hs': '0x5' is not a number"},
        {"route", "--max-wind inf", "option '--max-wind': 'inf' is not a number"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char a[600];
        snprintf(a, sizeof a, "%s %s %s", cases[k].cmd, base, cases[k].opt);
        run *r = zm(a);
        cr_expect_eq(r->code, 2, "%s: exit %d: %s", cases[k].opt, r->code, r->err);
        cr_expect(strstr(r->err, cases[k].what), "%s: %s", cases[k].opt, r->err);
        free(r);
    }
    const char *audit = "audit --ship ships/bulker-185.ship --forecast " TMPD "no-such.nc "
                        "--track tests/fixtures/tracks/good.csv";
    const char *aopts[] = {"--max-gap 0", "--max-gap -2", "--coast-distance -5",
                           "--resolution 0"};
    for (size_t k = 0; k < sizeof aopts / sizeof aopts[0]; k++) {
        char a[600], opt[40];
        snprintf(a, sizeof a, "%s %s", audit, aopts[k]);
        snprintf(opt, sizeof opt, "option '%.*s'", (int)strcspn(aopts[k], " "), aopts[k]);
        run *r = zm(a);
        cr_expect_eq(r->code, 2, "%s: exit %d: %s", aopts[k], r->code, r->err);
        cr_expect(strstr(r->err, opt), "%s: %s", aopts[k], r->err);
        free(r);
    }
    /* table: magnitudes varied from below zero */
    const char *vary[] = {"hs=-1:2:1 --t1 8", "t1=-2:4:2", "wind=-10:0:5", "current=-1:0:1",
                          "power=0:50:25", "rpm=-10:50:20"};
    for (size_t k = 0; k < sizeof vary / sizeof vary[0]; k++) {
        char a[200];
        snprintf(a, sizeof a, "table --ship ships/bulker-185.ship --vary %s", vary[k]);
        run *r = zm(a);
        cr_expect_eq(r->code, 2, "%s: exit %d: %s", vary[k], r->code, r->err);
        cr_expect(strstr(r->err, "--vary '") && strstr(r->err, "got FROM"), "%s: %s", vary[k],
                  r->err);
        cr_expect_eq(r->out[0], '\0', "%s: no table: %s", vary[k], r->out);
        free(r);
    }
}

/* Engine settings beyond the engine: named with the ship's MCR, exit 6,
 * not a solver failure or a quiet clamp to the rpm limit. */
Test(plausible, cli_engine_settings_beyond_mcr)
{
    const char *sp = "speed --ship ships/bulker-185.ship --heading 0 --engine";
    const struct {
        const char *args, *what;
    } cases[] = {
        {"power=79000kW", "79000 kW is 1000 % of the ship's MCR (7900 kW), above even its "
                          "overload limit 110 % MCR (8690 kW)"},
        {"power=300%", "300 % of the ship's MCR (7900 kW), above even its overload limit"},
        {"power=200% --overload", "above even its overload limit 110 % MCR"},
        {"power=105%", "105.0 % of the ship's MCR (7900 kW), above the continuous range"},
        {"rpm=200", "200.0 rpm is 189 % of the ship's MCR speed (106.0 rpm), above its "
                    "overload limit"},
        {"fuel=1500kg/h", "more than the engine burns at MCR"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char a[300];
        snprintf(a, sizeof a, "%s %s", sp, cases[k].args);
        run *r = zm(a);
        cr_expect_eq(r->code, 6, "%s: exit %d: %s", cases[k].args, r->code, r->err);
        cr_expect(strstr(r->err, cases[k].what), "%s: %s", cases[k].args, r->err);
        free(r);
    }
    /* within the range: as before */
    const char *fine[] = {"power=100%", "power=105% --overload", "power=7000kW", "rpm=100"};
    for (size_t k = 0; k < sizeof fine / sizeof fine[0]; k++) {
        char a[300];
        snprintf(a, sizeof a, "%s %s", sp, fine[k]);
        run *r = zm(a);
        cr_expect_eq(r->code, 0, "%s: exit %d: %s", fine[k], r->code, r->err);
        free(r);
    }
    run *r = zm("table --ship ships/bulker-185.ship --vary power=50:200:50");
    cr_expect_eq(r->code, 6, "%s", r->err);
    cr_expect(strstr(r->err, "--vary power up to 200 %MCR"), "%s", r->err);
    free(r);
    r = zm("route --ship ships/bulker-185.ship --forecast forecasts/no-such.nc --from 50,-20 "
           "--to 51,-18 --depart 2026-01-12T00:00Z --engine power=150% --quiet");
    cr_expect_eq(r->code, 6, "%s", r->err);
    cr_expect(strstr(r->err, "the ship's MCR (7900 kW)"), "%s", r->err);
    free(r);
}

/* RAO tables take plain decimals: hexadecimal ('0x1'), 'nan' and 'inf',
 * which strtod would read, are refused naming file, line and column. */
Test(plausible, rao_table_plain_decimals)
{
    const char *head = "omega_rad_s,heading_deg,heave_m_m,heave_phase_deg,pitch_deg_m,"
                       "pitch_phase_deg,roll_deg_m\n0.4,0,1,0,1,90,0\n";
    const char *rows[] = {"0.5,0,0x1,0,1,90,0\n", "0.5,0,1,nan,1,90,0\n", "0.5,0,1,0,INF,90,0\n"};
    const char *cols[] = {"heave_m_m", "heave_phase_deg", "pitch_deg_m"};
    for (int k = 0; k < 3; k++) {
        char path[] = TMPD "zm-plaus-rao-XXXXXX";
        int fd = mkstemp(path);
        cr_assert(fd >= 0);
        FILE *f = fdopen(fd, "w");
        fprintf(f, "%s%s0.4,180,1,0,1,90,0\n0.5,180,1,0,1,90,0\n", head, rows[k]);
        fclose(f);
        zm_rao_table *t = NULL;
        zm_error err = {0};
        cr_expect_eq(zm_rao_table_load(path, &t, &err), ZM_EPARSE, "row %d: %s", k, err.msg);
        char where[160];
        snprintf(where, sizeof where, "%s:3: column '%s': not a number", path, cols[k]);
        cr_expect(strstr(err.msg, where), "row %d: '%s' not in '%s'", k, where, err.msg);
        cr_expect_null(t);
        zm_rao_table_destroy(t);
        remove(path);
    }
}
