/* Command-line tests of issue 14's smaller items: options that do what their
 * help says, messages that say why, units that are printed.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Files of these tests live in a directory of this checkout's own. */
#define TMPD ZM_SOURCE_DIR "/build-test-tmp/"

static void make_tmpd(void) { (void)mkdir(TMPD, 0755); }

TestSuite(cli_small, .init = make_tmpd);

/* --wind-with-waves takes the wind's direction from the waves (README's
 * table example): no --wind-from needed, and the same table as giving the
 * waves' direction as --wind-from. */
Test(cli_small, table_wind_with_waves)
{
    run *r = zm("table --ship ships/bulker-185.ship --vary hs=0:8:4 --t1-from-hs --wind 12 "
                "--wind-with-waves --overload --csv");
    cr_assert_eq(r->code, 0, "exit %d, stderr: %s", r->code, r->err);
    free(r);
    run *a = zm("table --ship ships/bulker-185.ship --vary wave-rel=0:180:90 --hs 3 --t1 7 "
                "--wind 15 --wind-with-waves --csv");
    cr_assert_eq(a->code, 0, "stderr: %s", a->err);
    /* Row by row the same as the wind from the waves' direction given. */
    const char *rel[] = {"0", "90", "180"};
    const char *line = strchr(a->out, '\n') + 1;
    for (int i = 0; i < 3; i++) {
        char cmd[512];
        snprintf(cmd, sizeof cmd,
                 "table --ship ships/bulker-185.ship --vary wave-rel=%s:%s:1 --hs 3 --t1 7 "
                 "--wind 15 --wind-from %s --csv",
                 rel[i], rel[i], rel[i]);
        run *b = zm(cmd);
        cr_assert_eq(b->code, 0, "stderr: %s", b->err);
        const char *bl = strchr(b->out, '\n') + 1;
        const char *end = strchr(line, '\n');
        cr_assert(end);
        cr_assert(strncmp(line, bl, (size_t)(end - line)) == 0, "with waves: %.*s\ngiven: %s",
                  (int)(end - line), line, bl);
        line = end + 1;
        free(b);
    }
    /* Following wind differs from head wind: the direction is used. */
    cr_assert(strstr(a->out, "\n0,") && strstr(a->out, "\n180,"));
    free(a);
    /* Both a direction and --wind-with-waves: refused. */
    run *c = zm("table --ship ships/bulker-185.ship --vary hs=0:4:2 --t1-from-hs --wind 12 "
                "--wind-from 90 --wind-with-waves");
    cr_assert_eq(c->code, 2, "exit %d, stderr: %s", c->code, c->err);
    cr_assert(strstr(c->err, "--wind-with-waves"), "%s", c->err);
    free(c);
}

/* No negative zero in what is printed: wind from dead astern gives side
 * forces of -0 (and savings can round to -0.00 h); JSON and text print 0. */
static int has_negative_zero(const char *s)
{
    for (const char *p = s; (p = strstr(p, "-0")); p++) {
        const char *q = p + 2;
        if (*q == '.')
            for (q++; *q == '0'; q++)
                ;
        if (!(*q >= '0' && *q <= '9') && !(p[2] == '.' && q == p + 3))
            return 1;
    }
    return 0;
}

Test(cli_small, no_negative_zero)
{
    run *r = zm("speed --ship ships/bulker-185.ship --heading 0 --wind 12 --wind-from 180 --json");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    cr_assert(!has_negative_zero(r->out), "negative zero in\n%s", r->out);
    free(r);
    r = zm("speed --ship ships/bulker-185.ship --heading 0 --wind 12 --wind-from 180");
    cr_assert_eq(r->code, 0, "stderr: %s", r->err);
    cr_assert(!has_negative_zero(r->out), "negative zero in\n%s", r->out);
    free(r);
    r = zm("table --ship ships/bulker-185.ship --vary wind-rel=0:180:90 --wind 15 --wind-from 0 --csv");
    cr_assert(!has_negative_zero(r->out), "negative zero in\n%s", r->out);
    free(r);
}

/* A file that cannot be opened: the message says why (strerror), for the
 * forecast readers (netCDF, GRIB), the vars file and the ship's RAO table. */
Test(cli_small, cannot_open_says_why)
{
    const char *cmds[] = {"forecast info build-test-tmp/absent.nc",
                          "forecast info build-test-tmp/absent.grib2",
                          "forecast info --vars build-test-tmp/absent.vars ships/bulker-185.ship"};
    for (int i = 0; i < 3; i++) {
        run *r = zm(cmds[i]);
        cr_assert_eq(r->code, 3, "%s: exit %d, %s", cmds[i], r->code, r->err);
        cr_assert(strstr(r->err, "cannot open") && strstr(r->err, "No such file or directory"),
                  "%s: %s", cmds[i], r->err);
        free(r);
    }
    /* The RAO table named by a ship file. */
    FILE *in = fopen(ZM_SOURCE_DIR "/ships/bulker-185.ship", "r");
    cr_assert(in);
    char text[65536];
    size_t n = fread(text, 1, sizeof text - 1, in);
    fclose(in);
    text[n] = '\0';
    char *sk = strstr(text, "[seakeeping]");
    FILE *out = fopen(TMPD "rao-absent.ship", "w");
    cr_assert(out);
    if (sk) {
        fwrite(text, 1, (size_t)(sk - text) + strlen("[seakeeping]"), out);
        fprintf(out, "\nrao_table = absent-rao.csv%s", sk + strlen("[seakeeping]"));
    } else {
        fprintf(out, "%s\n[seakeeping]\nrao_table = absent-rao.csv\n", text);
    }
    fclose(out);
    run *r = zm("resistance --ship build-test-tmp/rao-absent.ship --speed 12");
    cr_assert_neq(r->code, 0);
    cr_assert(strstr(r->err, "No such file or directory"), "%s", r->err);
    free(r);
}

/* A vars file saved with a UTF-8 byte-order mark: its first role is read as
 * "hs", not "\xEF\xBB\xBFhs". */
Test(cli_small, vars_file_with_bom)
{
    write_text(TMPD "bom.vars", "\xEF\xBB\xBFhs = VHM0\nt1 = VTM01\n");
    run *s = zm("synth --scenario calm --region 40,42,-30,-28 --res 1 --hours 6 --out "
                "build-test-tmp/bom.nc");
    cr_assert_eq(s->code, 0, "%s", s->err);
    free(s);
    run *r = zm("forecast info --vars build-test-tmp/bom.vars build-test-tmp/bom.nc");
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    cr_assert(!strstr(r->err, "unknown role"), "%s", r->err);
    free(r);
}

/* synth uniform-current: values not given are zero (its help), so a period
 * and wave direction without --hs is calm water with them; a magnitude
 * without its direction is still refused. */
Test(cli_small, synth_missing_values_are_zero)
{
    run *r = zm("synth --scenario uniform-current --t1 8 --wave-from 0 --region 40,42,-30,-28 "
                "--res 1 --hours 6 --out build-test-tmp/t1only.nc");
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    free(r);
    r = zm("forecast sample build-test-tmp/t1only.nc --pos 41,-29 --at 2026-01-10T03:00Z --json");
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->out, "\"hs_m\": 0.0000,") && strstr(r->out, "\"t1_s\": 8.0000,"), "%s", r->out);
    free(r);
    r = zm("synth --scenario uniform-current --hs 2 --t1 8 --region 40,42,-30,-28 --res 1 "
           "--hours 6 --out build-test-tmp/nodir.nc");
    cr_assert_eq(r->code, 2, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "--wave-from"), "%s", r->err);
    free(r);
}

/* A ship file for calm-water resistance alone needs no [propeller], [rudder]
 * or [engine]; a command that needs them names what is missing (exit 3). */
Test(cli_small, resistance_only_ship_file)
{
    FILE *in = fopen(ZM_SOURCE_DIR "/ships/holtrop-mennen-1982.ship", "r");
    cr_assert(in);
    static char text[65536];
    size_t n = fread(text, 1, sizeof text - 1, in);
    fclose(in);
    text[n] = '\0';
    char *cut = strstr(text, "\n[propeller]");
    char *keep = strstr(text, "\n[seakeeping]");
    cr_assert(cut && keep && keep > cut);
    memmove(cut, keep, strlen(keep) + 1);
    write_text(TMPD "resistance-only.ship", text);
    run *r = zm("resistance --ship build-test-tmp/resistance-only.ship --speed 25 --json");
    cr_assert_eq(r->code, 0, "exit %d: %s", r->code, r->err);
    run *full = zm("resistance --ship ships/holtrop-mennen-1982.ship --speed 25 --json");
    cr_assert_eq(full->code, 0, "%s", full->err);
    cr_assert_str_eq(r->out, full->out, "the same hull gives the same resistance");
    free(r);
    free(full);
    r = zm("speed --ship build-test-tmp/resistance-only.ship --heading 0");
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "[propeller], [rudder], [engine]") &&
                  strstr(r->err, "resistance-only.ship") && strstr(r->err, "zermelo speed"),
              "%s", r->err);
    free(r);
}

/* A ship outside Fujiwara's range (B/L_OA 0.30) is warned about by the
 * commands that use the wind loads, naming the file and condition. */
Test(cli_small, fujiwara_range_warning)
{
    FILE *in = fopen(ZM_SOURCE_DIR "/ships/holtrop-mennen-1982.ship", "r");
    cr_assert(in);
    static char text[65536];
    size_t n = fread(text, 1, sizeof text - 1, in);
    fclose(in);
    text[n] = '\0';
    /* L_OA 210 m with a beam of 63 m (the windage takes the hull's beam). */
    char *b = strstr(text, "beam_m = 32.0");
    cr_assert(b);
    memcpy(b, "beam_m = 63.0", 13);
    write_text(TMPD "wide.ship", text);
    run *r = zm("speed --ship build-test-tmp/wide.ship --heading 0");
    cr_assert(strstr(r->err, "wide.ship: condition design: B/L_OA = 0.300") &&
                  strstr(r->err, "Fujiwara"),
              "exit %d: %s", r->code, r->err);
    free(r);
    r = zm("speed --ship ships/holtrop-mennen-1982.ship --heading 0");
    cr_assert(!strstr(r->err, "Fujiwara"), "%s", r->err);
    free(r);
}

/* forecast info shows GRIB names as shortName/paramId; --var takes them
 * back (on the real GFS file of ../shared/data when present; the local-table
 * names paramN/tableT are tested in test_read_grib.c). */
Test(cli_small, grib_names_info_shows_var_accepts)
{
    const char *path = ZM_SOURCE_DIR "/../shared/data/gfs-global-2p5deg_2011-01-10.grib2";
    if (access(path, R_OK) != 0)
        cr_skip_test("%s absent (../shared/data not available)", path);
    run *r = zm("forecast info ../shared/data/gfs-global-2p5deg_2011-01-10.grib2");
    cr_assert(strstr(r->out, "'10u/165'"), "%s", r->out);
    free(r);
    r = zm("forecast info --var wind_u=10u/165 --var wind_v=10v/166 "
           "../shared/data/gfs-global-2p5deg_2011-01-10.grib2");
    cr_assert(strstr(r->out, "wind_u") && strstr(r->out, "'10u/165'") &&
                  strstr(r->out, "wind_v"),
              "exit %d\n%s\n%s", r->code, r->out, r->err);
    free(r);
}

/* A file with Hs but no period: sample shows Hs and says a period is needed
 * (was: Hs null, status "ok"). */
Test(cli_small, sample_hs_without_period)
{
    cr_assert_eq(system("ncgen -k nc4 -o '" TMPD "hs_no_period.nc' '" ZM_SOURCE_DIR
                        "/tests/fixtures/cdl/hs_no_period.cdl'"),
                 0);
    run *r = zm("forecast sample build-test-tmp/hs_no_period.nc --pos 41,-29 "
                "--at 2026-01-10T03:00Z --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"status\": \"no period\"") && strstr(r->out, "\"hs_m\": 2.5000") &&
                  strstr(r->out, "no wave period"),
              "%s", r->out);
    free(r);
    r = zm("forecast sample build-test-tmp/hs_no_period.nc --pos 41,-29 --at 2026-01-10T03:00Z");
    cr_assert(strstr(r->out, "Hs 2.50 m, no period"), "%s", r->out);
    free(r);
}
