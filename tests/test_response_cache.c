/* The response models' file cache (src/routing/model_cache.c over the
 * byte store of src/formats/response_cache.c): a set
 * read back evaluates bit for bit as built; the key changes with the ship,
 * condition and settings; bad files (truncated, a flipped byte, another
 * version, another key, bad magic) are rejected naming the file and rebuilt
 * by the leg evaluator; a failed write leaves no partial file; a route run
 * twice at the command line gives the same output, built then read.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>

#include "zermelo/zermelo.h"

static char dir[64];

static void setup(void)
{
    snprintf(dir, sizeof dir, "/tmp/zm-rcache-XXXXXX");
    cr_assert(mkdtemp(dir));
}

static void teardown(void)
{
    char c[128];
    snprintf(c, sizeof c, "rm -rf '%s'", dir);
    cr_assert_eq(system(c), 0);
}

/* Deterministic generator (so a failure can be reproduced). */
static unsigned long long lcg = 0x2385ULL;
static double uniform(double a, double b)
{
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return a + (b - a) * (double)(lcg >> 11) / 9007199254740992.0;
}

/* Sea states over the tables' ranges and beyond them (Hs to 14 m, T1 to
 * 32 s, wind to 40 m/s, current to 2 m/s), so that points inside, at
 * engine limits and outside the tables are all compared. */
static zm_sea_state random_sea(void)
{
    zm_sea_state s;
    s.hs_m = uniform(0, 14);
    s.t1_s = uniform(0.5, 32);
    s.wave_from_rad = uniform(0, 2 * M_PI);
    s.wind_speed_mps = uniform(0, 40);
    s.wind_from_rad = s.wave_from_rad + uniform(-1, 1);
    double c = uniform(0, 2), cd = uniform(0, 2 * M_PI);
    s.current_east_mps = c * sin(cd);
    s.current_north_mps = c * cos(cd);
    return s;
}

static int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static int same_point(const zm_response_point *a, const zm_response_point *b)
{
    return a->status == b->status && a->outside == b->outside && a->limit == b->limit &&
           same_double(a->stw_mps, b->stw_mps) && same_double(a->sog_mps, b->sog_mps) &&
           same_double(a->cog_rad, b->cog_rad) && same_double(a->heading_rad, b->heading_rad) &&
           same_double(a->drift_rad, b->drift_rad) && same_double(a->rudder_rad, b->rudder_rad) &&
           same_double(a->prop_rev_s, b->prop_rev_s) && same_double(a->power_w, b->power_w) &&
           same_double(a->fuel_kg_s, b->fuel_kg_s);
}

/* The service setting and 60 % of it: a set of two sharing a wave table. */
static void two_settings(const zm_ship *s, zm_engine_setting set[2])
{
    set[0] = zm_speed_default_setting(s);
    set[1] = set[0];
    set[1].value *= 0.6;
}

static int count_files(const char *d)
{
    DIR *dp = opendir(d);
    cr_assert(dp);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(dp)))
        n += e->d_name[0] != '.' || (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."));
    closedir(dp);
    return n;
}

static long file_size(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

static void copy_file(const char *from, const char *to, long len)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    cr_assert(a && b);
    char chunk[65536];
    size_t n;
    long left = len < 0 ? -1 : len;
    while ((n = fread(chunk, 1,
                      left >= 0 && left < (long)sizeof chunk ? (size_t)left : sizeof chunk, a)) >
           0) {
        cr_assert_eq(fwrite(chunk, 1, n, b), n);
        if (left >= 0 && (left -= (long)n) == 0)
            break;
    }
    fclose(a);
    fclose(b);
}

/* XORs the byte at offset of path with mask. */
static void flip(const char *path, long offset, unsigned char mask)
{
    FILE *f = fopen(path, "r+b");
    cr_assert(f);
    cr_assert_eq(fseek(f, offset, SEEK_SET), 0);
    int c = fgetc(f);
    cr_assert(c != EOF);
    cr_assert_eq(fseek(f, offset, SEEK_SET), 0);
    fputc(c ^ mask, f);
    fclose(f);
}

/* A set saved and read back: every evaluation (heading and track, over
 * sea states inside and outside the tables) is bit for bit the built
 * one's, as the router's results must not depend on the cache. */
Test(response_cache, read_back_evaluates_bit_for_bit, .init = setup, .fini = teardown,
     .timeout = 240)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set[2];
    two_settings(s, set);
    zm_response *built[2], *read[2];
    zm_response_cache_info info;
    zm_error err = {0};
    cr_assert_eq(
        zm_response_build_set_cached(s, s->default_condition, set, 2, dir, built, &info, &err),
        ZM_OK, "%s", err.msg);
    cr_assert(!info.from_cache && info.saved, "%s", info.note);
    cr_assert_str_empty(info.note);
    cr_assert_eq(count_files(dir), 1, "one file, no temporary left");
    cr_assert(strstr(info.path, dir) && strstr(info.path, "/response-") &&
              strstr(info.path, ".zmr"));
    cr_assert_eq(
        zm_response_build_set_cached(s, s->default_condition, set, 2, dir, read, &info, &err),
        ZM_OK, "%s", err.msg);
    cr_assert(info.from_cache && !info.saved, "%s", info.note);
    cr_log_info("response cache: %ld bytes read in %.3f s", file_size(info.path), info.wall_s);
    for (int k = 0; k < 2; k++) {
        cr_assert(same_double(zm_response_calm_speed(built[k]), zm_response_calm_speed(read[k])));
        int inside = 0;
        for (int i = 0; i < 1500; i++) {
            zm_sea_state sea = random_sea();
            if (i % 5 == 0)
                sea.hs_m = sea.wind_speed_mps = 0; /* calm water, current only */
            double h = uniform(0, 2 * M_PI);
            zm_response_point a, b;
            zm_response_eval(built[k], &sea, h, &a);
            zm_response_eval(read[k], &sea, h, &b);
            cr_assert(same_point(&a, &b), "setting %d, sea %d: eval differs (%.17g vs %.17g m/s)",
                      k, i, a.stw_mps, b.stw_mps);
            inside += a.status != ZM_RESPONSE_OUTSIDE;
            zm_response_eval_track(built[k], &sea, h, &a);
            zm_response_eval_track(read[k], &sea, h, &b);
            cr_assert(same_point(&a, &b),
                      "setting %d, sea %d: eval_track differs (%.17g vs %.17g rad)", k, i,
                      a.heading_rad, b.heading_rad);
        }
        /* the comparison covers the tables, not only points outside them */
        cr_assert(inside > 500, "setting %d: only %d of 1500 points inside the tables", k, inside);
    }
    /* models not of one set (no shared wave table) are refused */
    zm_response *mixed[2] = {built[0], read[1]};
    char path[1024];
    snprintf(path, sizeof path, "%s/mixed.zmr", dir);
    cr_assert_eq(zm_response_cache_save(path, s, s->default_condition, set, 2, mixed, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, path), "%s", err.msg);
    cr_assert_eq(file_size(path), -1);
    for (int k = 0; k < 2; k++) {
        zm_response_destroy(built[k]);
        zm_response_destroy(read[k]);
    }
    zm_ship_destroy(s);
}

/* The key follows every input of the tables, and only those. */
Test(response_cache, key_changes_with_ship_condition_and_setting)
{
    zm_ship *a = load_ship("bulker-185.ship"), *b = load_ship("bulker-185.ship");
    zm_engine_setting set[2];
    two_settings(a, set);
    int c = a->default_condition;
    char k0[ZM_RESPONSE_CACHE_KEY_LEN], k[ZM_RESPONSE_CACHE_KEY_LEN];
    zm_error err = {0};
    cr_assert_eq(zm_response_cache_key(a, c, set, 2, k0, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(strlen(k0), 16);
    /* the same ship read twice (other addresses, other tables): the same key */
    cr_assert_eq(zm_response_cache_key(b, c, set, 2, k, &err), ZM_OK);
    cr_assert_str_eq(k, k0);
    /* names and the file's path are not physics */
    snprintf(b->name, sizeof b->name, "renamed");
    snprintf(b->path, sizeof b->path, "/elsewhere/b.ship");
    snprintf(b->cond[c].name, sizeof b->cond[c].name, "other");
    cr_assert_eq(zm_response_cache_key(b, c, set, 2, k, &err), ZM_OK);
    cr_assert_str_eq(k, k0);
#define CHANGED(stmt, what)                                                                        \
    do {                                                                                           \
        zm_ship *t = load_ship("bulker-185.ship");                                                 \
        zm_engine_setting ts[2] = {set[0], set[1]};                                                \
        int tc = c, tn = 2;                                                                        \
        stmt;                                                                                      \
        (void)ts;                                                                                  \
        cr_assert_eq(zm_response_cache_key(t, tc, ts, tn, k, &err), ZM_OK, "%s", err.msg);         \
        cr_assert_str_neq(k, k0, "%s: the key did not change", what);                              \
        zm_ship_destroy(t);                                                                        \
    } while (0)
    CHANGED(t->cond[c].hull.lpp_m *= 1.0001, "hull Lpp");
    CHANGED(t->cond[c].hull.screws = 2, "hull screws");
    CHANGED(t->cond[c].windage.frontal_area_m2 += 1, "frontal area");
    CHANGED(t->corrections.waves = 1.07, "wave correction");
    CHANGED(t->engine.mcr_power_w += 1, "MCR power");
    CHANGED(t->propeller.pitch_ratio += 1e-6, "pitch ratio");
    CHANGED(t->water.rho_kg_m3 = 1020, "water density");
    CHANGED(t->waves.spectrum = (zm_spectrum_kind)((int)t->waves.spectrum + 1), "spectrum");
    CHANGED(t->rudder.max_angle_rad *= 0.9, "rudder angle");
    CHANGED(t->seakeeping.roll_period_s = 17.31, "roll period");
    CHANGED(ts[1].value *= 1.0000001, "setting value");
    CHANGED(ts[0].overload = !ts[0].overload, "overload flag");
    CHANGED(ts[1].mode = ZM_MODE_REVS, "setting mode");
    CHANGED((ts[0] = set[1], ts[1] = set[0]), "settings' order");
    CHANGED(tn = 1, "number of settings");
    if (a->ncond > 1)
        CHANGED(tc = (c + 1) % t->ncond, "condition");
    /* a table's contents count, not its address */
    double sfoc[] = {0.5, 1.85e-7, 0.75, 1.75e-7, 1.0, 1.8e-7};
    zm_table *t1 = NULL, *t2 = NULL;
    cr_assert_eq(zm_table_create(3, 2, sfoc, &t1, &err), ZM_OK);
    cr_assert_eq(zm_table_create(3, 2, sfoc, &t2, &err), ZM_OK);
    char kt1[ZM_RESPONSE_CACHE_KEY_LEN], kt2[ZM_RESPONSE_CACHE_KEY_LEN];
    a->engine.sfoc = t1;
    cr_assert_eq(zm_response_cache_key(a, c, set, 2, kt1, &err), ZM_OK);
    cr_assert_str_neq(kt1, k0, "an SFOC table did not change the key");
    a->engine.sfoc = t2;
    cr_assert_eq(zm_response_cache_key(a, c, set, 2, kt2, &err), ZM_OK);
    cr_assert_str_eq(kt2, kt1, "the same table elsewhere changed the key");
    t2->data[3] *= 1.01;
    cr_assert_eq(zm_response_cache_key(a, c, set, 2, kt2, &err), ZM_OK);
    cr_assert_str_neq(kt2, kt1, "a table value did not change the key");
    a->engine.sfoc = NULL;
    zm_table_destroy(t1);
    zm_table_destroy(t2);
    /* bad arguments */
    cr_assert_eq(zm_response_cache_key(a, a->ncond, set, 2, k, &err), ZM_EINVAL);
    cr_assert_eq(zm_response_cache_key(a, c, set, 0, k, &err), ZM_EINVAL);
    zm_ship_destroy(a);
    zm_ship_destroy(b);
}

/* Loads path expecting rejection with a message naming path and what. */
static void rejected(const char *path, const zm_ship *s, int c, const zm_engine_setting *set, int n,
                     const char *what)
{
    zm_response *m[2] = {(zm_response *)1, (zm_response *)1};
    zm_error err = {0};
    int rc = zm_response_cache_load(path, s, c, set, n, m, &err);
    cr_assert_eq(rc, ZM_EPARSE, "%s: rc %d (%s)", what, rc, err.msg);
    cr_assert(strstr(err.msg, path) && strstr(err.msg, what), "wanted '%s': %s", what, err.msg);
    for (int k = 0; k < n; k++)
        cr_assert_null(m[k]);
}

Test(response_cache, bad_files_are_rejected_naming_the_file, .init = setup, .fini = teardown,
     .timeout = 240)
{
    zm_ship *s = load_ship("bulker-185.ship");
    int c = s->default_condition;
    zm_engine_setting set = zm_speed_default_setting(s), other = set;
    other.value *= 0.8;
    zm_response *m = NULL, *r = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_response_build(s, c, &set, &m, &err), ZM_OK, "%s", err.msg);
    char good[1024], path[1100];
    cr_assert_eq(zm_response_cache_path(dir, s, c, &set, 1, good, sizeof good, &err), ZM_OK);
    cr_assert_eq(zm_response_cache_save(good, s, c, &set, 1, &m, &err), ZM_OK, "%s", err.msg);
    long len = file_size(good);
    cr_assert(len > 1000000, "%ld bytes", len);
    cr_assert_eq(zm_response_cache_load(good, s, c, &set, 1, &r, &err), ZM_OK, "%s", err.msg);
    zm_response_destroy(r);
    /* absent: not an error */
    snprintf(path, sizeof path, "%s/none.zmr", dir);
    cr_assert_eq(zm_response_cache_load(path, s, c, &set, 1, &r, &err), ZM_RESPONSE_CACHE_ABSENT);
    cr_assert_null(r);
    /* truncated: by a byte, and within the header */
    snprintf(path, sizeof path, "%s/short.zmr", dir);
    copy_file(good, path, len - 1);
    rejected(path, s, c, &set, 1, "truncated");
    copy_file(good, path, 20);
    rejected(path, s, c, &set, 1, "truncated");
    /* longer than declared */
    copy_file(good, path, -1);
    FILE *f = fopen(path, "ab");
    cr_assert(f);
    fputc(0, f);
    fclose(f);
    rejected(path, s, c, &set, 1, "longer");
    /* one flipped bit in the payload (a table value), and in the checksum */
    snprintf(path, sizeof path, "%s/flipped.zmr", dir);
    copy_file(good, path, -1);
    flip(path, len / 2, 0x10);
    rejected(path, s, c, &set, 1, "checksum mismatch");
    copy_file(good, path, -1);
    flip(path, len - 3, 0x01);
    rejected(path, s, c, &set, 1, "checksum mismatch");
    /* another format version (the u32 after the 8 bytes of magic) */
    snprintf(path, sizeof path, "%s/version.zmr", dir);
    copy_file(good, path, -1);
    flip(path, 8, 0x02);
    rejected(path, s, c, &set, 1, "version");
    /* not a cache file */
    copy_file(good, path, -1);
    flip(path, 0, 0x20);
    rejected(path, s, c, &set, 1, "bad magic");
    /* another key: the file read for another setting, or another ship */
    rejected(good, s, c, &other, 1, "wrong key");
    zm_ship *t = load_ship("bulker-185.ship");
    t->corrections.wind = 1.1;
    rejected(good, t, c, &set, 1, "wrong key");
    zm_ship_destroy(t);
    /* a byte of the stored key changed: the key no longer matches */
    copy_file(good, path, -1);
    flip(path, 40, 0x04);
    rejected(path, s, c, &set, 1, "wrong key");

    /* Atomic write: a write that fails part-way (the file-size limit at
     * 1 MB of a ~3 MB file) leaves the file that was there intact and no
     * temporary beside it. */
    snprintf(path, sizeof path, "%s/atomic", dir);
    cr_assert_eq(mkdir(path, 0700), 0);
    char target[1200];
    snprintf(target, sizeof target, "%s/model.zmr", path);
    cr_assert_eq(zm_response_cache_save(target, s, c, &set, 1, &m, &err), ZM_OK, "%s", err.msg);
    signal(SIGXFSZ, SIG_IGN);
    struct rlimit old, lim;
    cr_assert_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 1 << 20;
    cr_assert_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
    int rc = zm_response_cache_save(target, s, c, &set, 1, &m, &err);
    cr_assert_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
    cr_assert_eq(rc, ZM_EIO, "a write past the limit succeeded");
    cr_assert(strstr(err.msg, target), "%s", err.msg);
    cr_assert_eq(count_files(path), 1, "a temporary was left behind");
    cr_assert_eq(file_size(target), len);
    cr_assert_eq(zm_response_cache_load(target, s, c, &set, 1, &r, &err), ZM_OK, "%s", err.msg);
    zm_response_destroy(r);
    /* a directory that does not exist: an error naming it, nothing made */
    snprintf(target, sizeof target, "%s/missing/model.zmr", dir);
    cr_assert_eq(zm_response_cache_save(target, s, c, &set, 1, &m, &err), ZM_EIO);
    cr_assert(strstr(err.msg, target), "%s", err.msg);
    zm_response_destroy(m);
    zm_ship_destroy(s);
}

/* A forecast of uniform weather (helpers.h): Hs 3.7 m, T1 8.3 s from
 * 40 deg, wind 14.5 m/s from 25 deg, current 0.4 m/s east. */
static zm_forecast *weather(void)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    add_uniform_field(fc, ZM_ROLE_HS, 3.7);
    add_uniform_field(fc, ZM_ROLE_T1, 8.3);
    add_uniform_field(fc, ZM_ROLE_WAVE_FROM, 40 * M_PI / 180);
    add_uniform_field(fc, ZM_ROLE_WIND_U, -14.5 * sin(25 * M_PI / 180));
    add_uniform_field(fc, ZM_ROLE_WIND_V, -14.5 * cos(25 * M_PI / 180));
    add_uniform_field(fc, ZM_ROLE_CURRENT_U, 0.4);
    add_uniform_field(fc, ZM_ROLE_CURRENT_V, 0);
    return fc;
}

/* The leg evaluator with a cache directory: a stale file is reported
 * (naming it) and the models rebuilt and saved; the next evaluator reads
 * them, and its legs are the built evaluator's bit for bit. */
Test(response_cache, leg_evaluator_rebuilds_a_bad_file, .init = setup, .fini = teardown,
     .timeout = 240)
{
    zm_ship *s = load_ship("bulker-185.ship");
    zm_forecast *fc = weather();
    zm_leg_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ship = s;
    cfg.condition = s->default_condition;
    cfg.forecast = fc;
    cfg.substep_m = 10 * 1852.0;
    cfg.nsettings = 1;
    cfg.settings[0] = zm_speed_default_setting(s);
    zm_model_cache mc;
    cr_assert_eq(zm_model_cache_init(&mc, dir, NULL), ZM_OK);
    cfg.models = &mc;
    char path[1024];
    zm_error err = {0};
    cr_assert_eq(
        zm_response_cache_path(dir, s, cfg.condition, cfg.settings, 1, path, sizeof path, &err),
        ZM_OK);
    /* a file of another version where the models' file belongs */
    unsigned char header[32] = {'Z', 'M', 'R', 'E', 'S', 'P', '\r', '\n', 99};
    FILE *f = fopen(path, "wb");
    cr_assert(f);
    cr_assert_eq(fwrite(header, 1, sizeof header, f), sizeof header);
    fclose(f);
    zm_leg_evaluator *e1 = NULL, *e2 = NULL;
    cr_assert_eq(zm_leg_evaluator_create(&cfg, &e1, &err), ZM_OK, "%s", err.msg);
    zm_response_cache_info info1 = mc.last;
    const zm_response_cache_info *i1 = &info1;
    cr_assert(!i1->from_cache && i1->saved);
    cr_assert(strstr(i1->note, path) && strstr(i1->note, "version") && strstr(i1->note, "rebuilt"),
              "%s", i1->note);
    cr_assert_eq(zm_leg_evaluator_create(&cfg, &e2, &err), ZM_OK, "%s", err.msg);
    const zm_response_cache_info *i2 = &mc.last;
    cr_assert(i2->from_cache, "%s", i2->note);
    cr_assert_str_empty(i2->note);
    cr_assert(same_double(zm_leg_evaluator_max_sog(e1), zm_leg_evaluator_max_sog(e2)));
    cr_assert(
        same_double(zm_leg_evaluator_idle_fuel_rate(e1), zm_leg_evaluator_idle_fuel_rate(e2)));
    /* legs in eight directions through the weather */
    for (int d = 0; d < 8; d++) {
        double lat2 = 45 + 1.5 * cos(d * M_PI / 4), lon2 = -40 + 2.0 * sin(d * M_PI / 4);
        zm_leg_result a, b;
        const zm_leg_request lq = {.lat1_deg = 45,
                                   .lon1_deg = -40,
                                   .lat2_deg = lat2,
                                   .lon2_deg = lon2,
                                   .t_depart_s = 1767225600.0 + 3600};
        cr_assert_eq(zm_leg_evaluate(e1, &lq, &a, &err), ZM_OK, "%s", err.msg);
        cr_assert_eq(zm_leg_evaluate(e2, &lq, &b, &err), ZM_OK, "%s", err.msg);
        cr_assert_eq(a.block, b.block);
        cr_assert_eq(a.solver_fallbacks, b.solver_fallbacks);
        cr_assert(same_double(a.leg.t_end_s, b.leg.t_end_s) &&
                      same_double(a.leg.fuel_kg, b.leg.fuel_kg) &&
                      same_double(a.leg.stw_mps, b.leg.stw_mps) &&
                      same_double(a.leg.heading_rad, b.leg.heading_rad) &&
                      same_double(a.leg.power_w, b.leg.power_w),
                  "direction %d: %.17g vs %.17g s", d, a.leg.t_end_s, b.leg.t_end_s);
    }
    zm_leg_evaluator_destroy(e1);
    zm_leg_evaluator_destroy(e2);
    zm_forecast_destroy(fc);
    zm_ship_destroy(s);
}

#define ROUTE                                                                                      \
    "route --ship ships/bulker-185.ship --forecast %s/storm.nc --from 45,-28 --to 44,-17 "         \
    "--depart 2026-01-10T06:00Z --resolution 0.5 --no-land --quiet --stats --json %s"

/* The JSON part of a run's output (after the --stats lines). */
static const char *json_of(const char *out)
{
    const char *j = strchr(out, '{');
    cr_assert(j, "no JSON in: %s", out);
    return j;
}

/* At the command line: the same route built into a fresh cache, read from
 * it, built with --no-cache beside it, and built with a cache directory
 * that cannot be made (a warning, the route all the same): the same JSON
 * every time. */
Test(response_cache, cli_route_same_from_the_cache, .init = setup, .fini = teardown, .timeout = 300)
{
    char a[1024], cache[128], blocked[128];
    snprintf(a, sizeof a,
             "synth --scenario north-atlantic-storm --region 40,50,-30,-14 --res 0.5 --hours 96 "
             "--out %s/storm.nc",
             dir);
    run *r = zm(a);
    cr_assert_eq(r->code, 0, "%s", r->err);
    free(r);
    snprintf(cache, sizeof cache, "%s/cache", dir);
    snprintf(blocked, sizeof blocked, "%s/storm.nc/cache", dir); /* under a file */
    static char first[65536];
    const char *more[4] = {"", "", "--no-cache", ""};
    const char *env[4] = {cache, cache, cache, blocked};
    const char *models[4] = {"models: built 5 response models in",
                             "models: 5 response models "
                             "from the cache in",
                             "models: built 5 response models in",
                             "models: built 5 response models in"};
    for (int k = 0; k < 4; k++) {
        setenv("ZERMELO_CACHE_DIR", env[k], 1);
        snprintf(a, sizeof a, ROUTE, dir, more[k]);
        r = zm(a);
        cr_assert_eq(r->code, 0, "run %d: %s", k, r->err);
        cr_assert(strstr(r->out, models[k]), "run %d: %s", k, r->out);
        if (k == 0)
            cr_assert(strstr(r->out, "saved to") && strstr(r->out, cache), "%s", r->out);
        if (k == 2)
            cr_assert(strstr(r->out, "(no cache)"), "%s", r->out);
        if (k == 3)
            cr_assert(strstr(r->err, "warning: cache directory") && strstr(r->err, blocked) &&
                          strstr(r->err, "going on without the cache"),
                      "%s", r->err);
        else
            cr_assert(!strstr(r->err, "warning"), "run %d: %s", k, r->err);
        cr_assert(strstr(r->out, "\"route\":"), "run %d: %s", k, r->out);
        if (k == 0)
            snprintf(first, sizeof first, "%s", json_of(r->out));
        else
            cr_assert_str_eq(json_of(r->out), first, "run %d's route differs from the first", k);
        free(r);
        cr_assert_eq(count_files(cache), 1);
    }
}

/* A sparse file of `bytes` at path, last modified `age_s` ago. */
static void old_file(const char *path, long long bytes, double age_s)
{
    FILE *f = fopen(path, "wb");
    cr_assert(f, "cannot create %s", path);
    cr_assert_eq(fseeko(f, (off_t)bytes - 1, SEEK_SET), 0);
    cr_assert_eq(fputc(0, f), 0);
    cr_assert_eq(fclose(f), 0);
    struct timespec t[2];
    clock_gettime(CLOCK_REALTIME, &t[0]);
    t[0].tv_sec -= (time_t)age_s;
    t[1] = t[0];
    cr_assert_eq(utimensat(AT_FDCWD, path, t, 0), 0);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* After a save the directory's cache files are cut to
 * ZM_RESPONSE_CACHE_MAX_BYTES, the least recently used first, never the new
 * file nor a file of another name; a file read back becomes the most recent. */
Test(response_cache, prunes_least_recently_used, .init = setup, .fini = teardown, .timeout = 120)
{
    const long long mb = 1 << 20;
    char a[128], b[128], c[128], other[128];
    snprintf(a, sizeof a, "%s/response-0000000000000001.zmr", dir);
    snprintf(b, sizeof b, "%s/response-0000000000000002.zmr", dir);
    snprintf(c, sizeof c, "%s/response-0000000000000003.zmr", dir);
    snprintf(other, sizeof other, "%s/notes.zmr.txt", dir);
    old_file(a, 300 * mb, 3000); /* oldest */
    old_file(b, 300 * mb, 2000);
    old_file(c, 300 * mb, 1000);
    old_file(other, 900 * mb, 4000);
    zm_ship *s = load_ship("bulker-185.ship");
    zm_engine_setting set[2];
    two_settings(s, set);
    zm_response *m[1] = {NULL};
    zm_response_cache_info info;
    zm_error err = {0};
    cr_assert_eq(zm_response_build_set_cached(s, 0, set, 1, dir, m, &info, &err), ZM_OK, "%s",
                 err.msg);
    cr_assert(info.saved && exists(info.path), "%s", info.note);
    /* 900 MB of old files + the new one over 512 MB: the two oldest go */
    cr_assert_eq(info.pruned, 2, "%d removed", info.pruned);
    cr_assert(!exists(a) && !exists(b) && exists(c) && exists(other));
    zm_response_destroy(m[0]);
    /* made older than c, then read back: touched, so newer than c */
    struct stat after, sc;
    struct timespec t[2];
    clock_gettime(CLOCK_REALTIME, &t[0]);
    t[0].tv_sec -= 5000;
    t[1] = t[0];
    cr_assert_eq(utimensat(AT_FDCWD, info.path, t, 0), 0);
    cr_assert_eq(zm_response_build_set_cached(s, 0, set, 1, dir, m, &info, &err), ZM_OK);
    cr_assert(info.from_cache, "%s", info.note);
    zm_response_destroy(m[0]);
    cr_assert_eq(stat(info.path, &after), 0);
    cr_assert_eq(stat(c, &sc), 0);
    cr_assert_gt(after.st_mtim.tv_sec, sc.st_mtim.tv_sec, "a file read back was not touched");
    zm_ship_destroy(s);
}
