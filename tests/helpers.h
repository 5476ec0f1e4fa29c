/* Helpers shared by the test files: running the zermelo program as a user
 * runs it, loading a bundled ship, reading and writing whole files, and
 * temporary folders; the router tests' in-memory forecasts. Header-only (static inline) because
 * the Makefile links every tests/test_*.c into one runner.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_TEST_HELPERS_H
#define ZERMELO_TEST_HELPERS_H

#include <criterion/criterion.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "zermelo/zermelo.h"

/* The RTZ 1.2 schema (IEC 61174:2015 route exchange format) in the
 * sibling reference folder, which tests read when it is present (they
 * skip the schema check when it is not). */
#define ZM_RTZ_XSD ZM_SOURCE_DIR "/../shared/reference/rtz/RTZ_Schema_version_1_2.xsd"

typedef struct run {
    int code;
    char out[65536];
    char err[8192];
} run;

/* Runs "zermelo ARGS" from the source directory, capturing stdout, stderr
 * and the exit code, with the response-model cache in the program's
 * directory (test-cache) unless ZERMELO_CACHE_DIR is set. The caller frees
 * the result. */
static inline run *zm(const char *args)
{
    run *r = calloc(1, sizeof *r);
    cr_assert(r);
    char errfile[] = "/tmp/zm-test-err-XXXXXX";
    int fd = mkstemp(errfile);
    cr_assert(fd >= 0);
    close(fd);
    /* the response-model cache (README: route) beside the program unless
     * the caller set one: tests never write to the user's home */
    const char *slash = strrchr(ZM_CLI_PATH, '/');
    int bin_len = slash ? (int)(slash - ZM_CLI_PATH) : 1;
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && ZERMELO_CACHE_DIR=\"${ZERMELO_CACHE_DIR:-%.*s/test-cache}\" '%s' %s "
             "2>'%s'",
             ZM_SOURCE_DIR, bin_len, slash ? ZM_CLI_PATH : ".", ZM_CLI_PATH, args, errfile);
    FILE *p = popen(cmd, "r");
    cr_assert(p);
    size_t n = fread(r->out, 1, sizeof r->out - 1, p);
    r->out[n] = '\0';
    int st = pclose(p);
    r->code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    FILE *e = fopen(errfile, "r");
    if (e) {
        n = fread(r->err, 1, sizeof r->err - 1, e);
        r->err[n] = '\0';
        fclose(e);
    }
    remove(errfile);
    return r;
}

/* Runs "zermelo ARGS" (as zm) and fails the test unless it exits 0. */
static inline void zm_ok(const char *args)
{
    run *r = zm(args);
    cr_assert_eq(r->code, 0, "zermelo %s: %s", args, r->err);
    free(r);
}

/* ---- files and temporary folders ---------------------------------------- */

/* The whole of file `path` as a NUL-terminated string (the caller frees
 * it); the test fails if the file cannot be read. */
static inline char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    cr_assert(f, "cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    cr_assert(s);
    cr_assert_eq(fread(s, 1, (size_t)n, f), (size_t)n);
    s[n] = '\0';
    fclose(f);
    return s;
}

/* Writes `text` as the whole of file `path` (created or replaced). */
static inline void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    cr_assert(f, "cannot write %s", path);
    fputs(text, f);
    fclose(f);
}

/* The number of entries of folder `dir`, "." and ".." not counted. */
static inline int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    cr_assert(d, "opendir %s", dir);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(d);
    return n;
}

/* A new empty folder /tmp/zm-TAG-XXXXXX of this test's own (safe when
 * several test runs share /tmp); its name in dir[len]. */
static inline void temp_dir_make(char *dir, size_t len, const char *tag)
{
    snprintf(dir, len, "/tmp/zm-%s-XXXXXX", tag);
    cr_assert(mkdtemp(dir), "mkdtemp %s", dir);
}

/* Removes folder `dir` and everything in it (as rm -rf); 0 on success, or
 * if it is already gone. */
static inline int temp_dir_remove(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return errno == ENOENT ? 0 : -1;
    int rc = 0;
    struct dirent *e;
    char p[1024];
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        int n = snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (n < 0 || (size_t)n >= sizeof p)
            rc = -1;
        else if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
            rc |= temp_dir_remove(p);
        else
            rc |= remove(p);
    }
    closedir(d);
    return rmdir(dir) | rc;
}

/* JSON text `json` holds every key of the NULL-terminated list (as
 * "key":) and no non-finite number ("nan", "inf"). */
static inline void has_keys(const char *json, const char *const *keys)
{
    for (; *keys; keys++) {
        char k[80];
        snprintf(k, sizeof k, "\"%s\":", *keys);
        cr_assert(strstr(json, k), "missing key %s in\n%s", *keys, json);
    }
    cr_assert(!strstr(json, "nan") && !strstr(json, "inf"), "non-finite number in\n%s", json);
}

/* ---- ships ----------------------------------------------------------------- */

/* A ship of ships/ by file name; the test fails if it does not load. */
static inline zm_ship *load_ship(const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/ships/%s", ZM_SOURCE_DIR, name);
    zm_ship *s = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_ship_load(path, &s, NULL, &err), ZM_OK, "loading %s: %s", path, err.msg);
    return s;
}

/* A field over 20-65 N, 80 W-10 E on a 1 deg grid (46 x 91) at nt times
 * from 2026-01-01T00Z, step_s apart, its data allocated and unset (index
 * (t * 46 + i) * 91 + j for 20 + i N, -80 + j E): the in-memory forecasts of
 * the router's tests. */
static inline zm_field test_field_times(zm_field_role role, int nt, double step_s)
{
    zm_field f;
    memset(&f, 0, sizeof f);
    f.role = role;
    snprintf(f.file, sizeof f.file, "memory");
    snprintf(f.variable, sizeof f.variable, "%s", zm_field_role_name(role));
    snprintf(f.units, sizeof f.units, "SI");
    f.nt = nt;
    f.nlat = 46;
    f.nlon = 91;
    f.lat0_deg = 20;
    f.dlat_deg = 1;
    f.lon0_deg = -80;
    f.dlon_deg = 1;
    f.time_s = malloc((size_t)nt * sizeof *f.time_s);
    f.data = malloc(sizeof *f.data * (size_t)nt * 46 * 91);
    cr_assert(f.time_s && f.data);
    for (int t = 0; t < nt; t++)
        f.time_s[t] = 1767225600.0 + step_s * t;
    return f;
}

/* test_field_times at 2026-01-01T00Z and ten days later. */
static inline zm_field test_field(zm_field_role role)
{
    return test_field_times(role, 2, 10 * 86400.0);
}

/* A uniform test_field of `value`, added to fc. */
static inline void add_uniform_field(zm_forecast *fc, zm_field_role role, double value)
{
    zm_field f = test_field(role);
    for (int k = 0; k < 2 * 46 * 91; k++)
        f.data[k] = (float)value;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
}

/* A forecast of uniform fields (add_uniform_field): calm sea (Hs 0, T1 6 s),
 * no wind, and a current of cur_e east, cur_n north [m/s]. */
static inline zm_forecast *uniform_forecast(double cur_e, double cur_n)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    add_uniform_field(fc, ZM_ROLE_HS, 0);
    add_uniform_field(fc, ZM_ROLE_T1, 6);
    add_uniform_field(fc, ZM_ROLE_WAVE_FROM, 0);
    add_uniform_field(fc, ZM_ROLE_WIND_U, 0);
    add_uniform_field(fc, ZM_ROLE_WIND_V, 0);
    add_uniform_field(fc, ZM_ROLE_CURRENT_U, cur_e);
    add_uniform_field(fc, ZM_ROLE_CURRENT_V, cur_n);
    return fc;
}

/* Waiting out weather. A band of 8 m seas across every latitude of the
 * forecast between 36 and 34 W (bilinear ramps to calm at 37 and 33 W)
 * lasts until T0 + 48 h and is gone at T0 + 54 h; the operator accepts at
 * most 4 m. Sailing east along 40 N from 40 W, the ship reaches the band
 * after about a day and cannot go round it: without waiting every route is
 * blocked; allowed to wait (48 h at most, 3 h steps) it waits at the band's
 * edge and crosses once the seas fall below 4 m (about T0 + 51 h, linear
 * interpolation in time between 48 and 54 h). No reported leg meets more
 * than 4 m, the waiting shows in the legs, and the idle fuel is counted. */
static inline zm_forecast *passing_band_forecast(void)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    const zm_field_role roles[] = {ZM_ROLE_HS,       ZM_ROLE_T1,     ZM_ROLE_WAVE_FROM,
                                   ZM_ROLE_WIND_U,   ZM_ROLE_WIND_V, ZM_ROLE_CURRENT_U,
                                   ZM_ROLE_CURRENT_V};
    for (int r = 0; r < 7; r++) {
        zm_field f = test_field_times(roles[r], 41, 6 * 3600.0);
        for (int t = 0; t < f.nt; t++) {
            for (int j = 0; j < 46; j++)
                for (int i = 0; i < 91; i++) {
                    double lon = -80 + i, v = 0;
                    if (roles[r] == ZM_ROLE_HS)
                        v = (t <= 8 && lon >= -36 && lon <= -34) ? 8 : 0;
                    else if (roles[r] == ZM_ROLE_T1)
                        v = 10;
                    f.data[((size_t)t * 46 + j) * 91 + i] = (float)v;
                }
        }
        cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    }
    return fc;
}

/* A route through the passing band, allowed to wait: no leg meets more
 * than the 4 m limit, each wait is the gap before its leg, the band is
 * crossed only after T0 + 48 h (when its seas fall), the totals are the
 * legs' and hold the idle fuel of the waits. Returns the time waited [s]. */
static inline double check_passing_band_waited(const zm_voyage *v, const zm_leg_evaluator *ev)
{
    double waited = 0, fuel = 0;
    int crossed = 0;
    for (int k = 0; k < v->nlegs; k++) {
        const zm_leg *l = &v->legs[k];
        cr_assert(l->hs_m <= 4, "leg %d meets %.2f m", k, l->hs_m);
        waited += l->wait_s;
        fuel += l->fuel_kg;
        if (k)
            cr_assert(fabs(l->t_start_s - l->wait_s - v->legs[k - 1].t_end_s) < 1e-6,
                      "leg %d: the wait is the gap between legs", k);
        if (l->lon_end_deg > -36.5 && l->lon_start_deg < -33.5)
            crossed |= l->t_start_s >= 1767225600 + 48 * 3600.0;
    }
    cr_assert(waited > 0, "no wait in the route");
    cr_assert(crossed, "crossed the band before the seas fell");
    cr_assert(fabs(fuel - v->fuel_kg) < 1e-6 * fuel);
    cr_assert(v->fuel_kg >= waited * zm_leg_evaluator_idle_fuel_rate(ev));
    return waited;
}

/* The tests' leg configuration: ship s on forecast fc at its service
 * rating (one setting), pieces of 10 nm; the caller adds what it tests. */
static inline zm_leg_config test_leg_config(const zm_ship *s, const zm_forecast *fc)
{
    zm_leg_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ship = s;
    cfg.forecast = fc;
    cfg.nsettings = 1;
    cfg.settings[0] = zm_speed_default_setting(s);
    cfg.substep_m = 10 * 1852.0;
    return cfg;
}

/* The evaluator of cfg, which must be valid. */
static inline zm_leg_evaluator *test_leg_evaluator(const zm_leg_config *cfg)
{
    zm_leg_evaluator *ev = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_leg_evaluator_create(cfg, &ev, &err), ZM_OK, "%s", err.msg);
    return ev;
}

/* The evaluator of the passing-band tests: the bulk carrier at its service
 * rating and 60 % of it, the operator's limit Hs 4 m. */
static inline zm_leg_evaluator *passing_band_evaluator(const zm_ship *s, const zm_forecast *fc)
{
    zm_leg_config cfg = test_leg_config(s, fc);
    cfg.nsettings = 2;
    cfg.settings[1] = cfg.settings[0];
    cfg.settings[1].value *= 0.6;
    cfg.max_hs_m = 4;
    return test_leg_evaluator(&cfg);
}

#endif
