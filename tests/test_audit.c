/* Voyage audit: a planned route replayed gives the route's totals; the
 * calibration recovers known correction factors from a synthetic track;
 * bad tracks are named by line and --skip-bad audits the rest. Weather from
 * `zermelo synth` (deterministic), coarse grids to stay fast.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "helpers.h"

#define DIR "/tmp/zm-test-audit"
#define STORM DIR "/storm.nc"
#define SHIP "ships/bulker-185.ship"

static void make_storm(void)
{
    mkdir(DIR, 0777);
    struct stat st;
    if (stat(STORM, &st) == 0)
        return;
    /* 1 deg, 6-hourly: the routes below stay on 1 deg grids. Tests run in
     * parallel: each writes its own copy and renames it into place. */
    char args[512], tmp[128];
    snprintf(tmp, sizeof tmp, STORM ".%d", (int)getpid());
    snprintf(args, sizeof args,
             "synth --scenario north-atlantic-storm --out %s --res 1 --step-hours 6 "
             "--region 35,60,-60,0",
             tmp);
    zm_ok(args);
    cr_assert_eq(rename(tmp, STORM), 0);
}

/* The number after "key": at or after `from` in json (NAN if absent). */
static double num_after(const char *from, const char *key)
{
    char pat[80];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(from, pat);
    if (!p)
        return NAN;
    p += strlen(pat);
    if (strncmp(p, "null", 4) == 0)
        return NAN;
    return strtod(p, NULL);
}

static const char *section(const char *json, const char *key)
{
    char pat[80];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(json, pat);
    cr_assert(p, "no key %s", key);
    return p;
}

/* Issue 6, test 1: a route planned by `zermelo route` (RTZ) and replayed by
 * `zermelo audit` on the same forecast gives the same totals within 0.5 %
 * and no exceedance the route did not report. Both sail through the one leg
 * evaluator at the route's settings (power from the RTZ Zermelo extension),
 * so agreement is expected to the rounding of the file (times to 1 s, power
 * to 0.1 kW); 0.5 % is the bound. The route meets two legs with a
 * seakeeping warning (lateral acceleration at the bridge). */
Test(audit, replay_of_a_planned_route, .timeout = 300)
{
    make_storm();
    run *r = zm("route --ship " SHIP " --forecast " STORM " --from 45,-45 --to 50,-15 "
                "--depart 2026-01-12T00:00Z --resolution 1 --no-land --quiet --out " DIR
                "/route.rtz --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    const char *rt = section(r->out, "route");
    double dist = num_after(rt, "distance_nm"), dur = num_after(rt, "duration_h"),
           fuel = num_after(rt, "fuel_t");
    free(r);
    r = zm("audit --ship " SHIP " --forecast " STORM " --track " DIR "/route.rtz --no-land "
           "--no-hindsight --out " DIR "/audit.json --out " DIR "/audit.csv");
    cr_assert_eq(r->code, 0, "%s\n%s", r->out, r->err);
    /* exceedances in the units of zermelo seakeeping: accelerations in g */
    int nacc = 0;
    for (const char *p = strstr(r->out, "\nexceedances: "); p && (p = strstr(p, "\n  leg ")); p++) {
        const char *eol = strchr(p + 1, '\n');
        int len = eol ? (int)(eol - p) : (int)strlen(p);
        const char *acc = strstr(p, ": acc_"); /* acc_vert_fp, acc_lat_bridge, ... */
        if (acc && acc < p + len) {
            const char *g = strstr(p, " g; warning ");
            cr_assert(g && g < p + len, "no unit: %.*s", len, p + 1);
            nacc++;
        }
    }
    free(r);
    char *a = read_text(DIR "/audit.json");
    for (const char *p = strstr(a, "\"exceedances\": "); (p = strstr(p, "\"criterion\": ")); p++) {
        const char *u = strstr(p, "\"unit\": ");
        cr_assert(u && u < strstr(p, "\"limit\": "), "exceedance without its unit");
        if (strncmp(p + 13, "\"acc_", 5) == 0) {
            cr_assert(strncmp(u + 8, "\"g\"", 3) == 0, "%.80s", u);
            cr_assert(num_after(p, "limit") < 2.0, "a limit in g is below 2: %.120s", p);
        }
    }
    cr_log_info("replay: %d acceleration exceedances printed in g", nacc);
    cr_assert(nacc > 0, "the storm route has lateral-acceleration warnings to print");
    const char *tot = section(a, "totals");
    double a_dist = num_after(tot, "distance_nm"), a_dur = num_after(tot, "duration_h"),
           a_dur_model = num_after(tot, "duration_h_model"),
           a_fuel = num_after(tot, "fuel_t_predicted"),
           a_fuel_rep = num_after(tot, "fuel_t_reported");
    cr_log_info("replay: distance %.2f / %.2f nm, duration %.3f / %.3f h (model %.3f h), fuel "
                "%.3f / %.3f t (reported in the RTZ %.3f t)",
                a_dist, dist, a_dur, dur, a_dur_model, a_fuel, fuel, a_fuel_rep);
    cr_assert(fabs(a_dist - dist) <= 0.005 * dist, "distance %g vs %g", a_dist, dist);
    cr_assert(fabs(a_dur - dur) <= 0.005 * dur, "duration %g vs %g", a_dur, dur);
    cr_assert(fabs(a_dur_model - dur) <= 0.005 * dur, "model duration %g vs %g", a_dur_model, dur);
    cr_assert(fabs(a_fuel - fuel) <= 0.005 * fuel, "fuel %g vs %g", a_fuel, fuel);
    cr_assert(fabs(a_fuel_rep - fuel) <= 0.005 * fuel, "reported fuel %g vs %g", a_fuel_rep, fuel);
    cr_assert_eq((int)num_after(tot, "legs_audited"), (int)num_after(tot, "legs"));
    /* every exceedance lies on a leg the route marked (RTZ safety) */
    char *rtz = read_text(DIR "/route.rtz");
    int nexc = 0;
    for (const char *p = strstr(a, "\"exceedances\": "); (p = strstr(p, "\"criterion\": ")); p++) {
        /* the leg number precedes the criterion in the same object */
        const char *obj = p;
        while (obj > a && strncmp(obj, "\"leg\": ", 7) != 0)
            obj--;
        int leg = atoi(obj + 7);
        char pat[64];
        snprintf(pat, sizeof pat, "waypointId=\"%d\"", leg + 1);
        const char *se = strstr(rtz, pat);
        cr_assert(se, "no schedule element for leg %d", leg);
        const char *saf = strstr(se, "safety=\"");
        cr_assert(saf);
        cr_assert(strncmp(saf + 8, "safe\"", 5) != 0,
                  "leg %d: the audit finds an exceedance the route did not report", leg);
        nexc++;
    }
    cr_log_info("replay: %d exceedances, all on legs the route marked", nexc);
    cr_assert(!strstr(a, "nan") && !strstr(a, "inf"));
    int nlegs = (int)num_after(tot, "legs");
    free(rtz);
    free(a);
    /* the CSV report has a header and one row per leg */
    char *csv = read_text(DIR "/audit.csv");
    int rows = 0;
    for (const char *p = csv; (p = strchr(p, '\n')); p++)
        rows++;
    cr_assert(strncmp(csv, "line,time,lat,lon", 17) == 0);
    cr_assert_eq(rows - 1, nlegs, "rows %d", rows);
    free(csv);
}

/* The storm forecast, made if absent, opened whole. */
static zm_forecast *open_storm(void)
{
    make_storm();
    const char *paths[1] = {STORM};
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_open(paths, 1, NULL, &fc, NULL, &err), ZM_OK, "%s", err.msg);
    return fc;
}

/* A short voyage planned at 1 deg in the storm (45 N 45 W to 47 N 37 W,
 * without land), written to out; the route command's run (JSON on its
 * standard output), which succeeded. */
static run *plan_short_voyage(const char *out)
{
    make_storm();
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "route --ship " SHIP " --forecast " STORM " --from 45,-45 --to 47,-37 "
             "--depart 2026-01-12T00:00Z --resolution 1 --no-land --quiet --out %s --json",
             out);
    run *r = zm(cmd);
    cr_assert_eq(r->code, 0, "%s", r->err);
    return r;
}

/* Hindsight: replaying a minimum-time route, the minimum-time route at the
 * same setting on the same grid is that route: it saves nothing (within
 * 0.5 %, the replay tolerance), and the minimum-fuel route arriving as late
 * burns no more than the sailed track. */
Test(audit, hindsight_of_a_planned_route, .timeout = 300)
{
    run *r = plan_short_voyage(DIR "/short.rtz");
    double dur = num_after(section(r->out, "route"), "duration_h");
    free(r);
    r = zm("audit --ship " SHIP " --forecast " STORM " --track " DIR "/short.rtz --no-land "
           "--resolution 1 --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    double fuel = num_after(section(r->out, "totals"), "fuel_t_predicted");
    const char *h = section(r->out, "hindsight");
    double h_dur = num_after(section(h, "min_time"), "duration_h");
    cr_assert(fabs(h_dur - dur) <= 0.005 * dur, "hindsight min time %g h vs the route's %g h",
              h_dur, dur);
    const char *mf = strstr(h, "\"min_fuel\": ");
    cr_assert(mf, "no minimum-fuel route: %s", h);
    double h_fuel = num_after(mf, "fuel_t");
    cr_assert(h_fuel <= fuel * 1.005, "min fuel %g t vs sailed %g t", h_fuel, fuel);
    cr_assert(num_after(mf, "duration_h") <= dur + 1.0 / 60);
    const char *sav = section(h, "savings");
    cr_assert(fabs(num_after(sav, "time_h_min_time_vs_sailed")) <= 0.005 * dur);
    cr_assert(isfinite(num_after(sav, "fuel_t_min_fuel_vs_sailed_predicted")));
    cr_log_info("hindsight: min time %.3f h (route %.3f h), min fuel %.3f t (sailed %.3f t)", h_dur,
                dur, h_fuel, fuel);
    free(r);
}

/* Plan and replay agree from positions and times alone: a route planned at
 * a setting (CSV), stripped to time, lat and lon, is audited at the speed
 * made good on each leg and its schedule, through the leg evaluator's
 * given-speed legs (the full solver at that speed on the same pieces and
 * the same weather). The power those speeds need gives back the route's
 * fuel: an independent check of the evaluator's two directions (setting
 * to speed when planning, speed to power when replaying), within the
 * replay bound of 0.5 % (the CSV rounds times to 1 s and positions to
 * 1e-7 deg); and the model keeps the track's schedule. */
Test(audit, replay_at_the_speed_made_good, .timeout = 300)
{
    run *r = plan_short_voyage(DIR "/sog-route.csv");
    const char *rt = section(r->out, "route");
    double dur = num_after(rt, "duration_h"), fuel = num_after(rt, "fuel_t");
    free(r);
    /* time, lat, lon: the first, third and fourth columns of the route CSV */
    char *csv = read_text(DIR "/sog-route.csv");
    FILE *f = fopen(DIR "/sog-track.csv", "w");
    cr_assert(f);
    fprintf(f, "time,lat,lon\n");
    int rows = 0;
    for (char *line = strchr(csv, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        /* the arrival row leaves wait_h empty */
        const char *c1 = strchr(line + 1, ','), *c2 = c1 ? strchr(c1 + 1, ',') : NULL;
        double lat, lon;
        if (c2 && sscanf(c2 + 1, "%lf,%lf", &lat, &lon) == 2) {
            fprintf(f, "%.*s,%.7f,%.7f\n", (int)(c1 - line - 1), line + 1, lat, lon);
            rows++;
        }
    }
    fclose(f);
    free(csv);
    cr_assert(rows >= 3, "%d rows", rows);
    r = zm("audit --ship " SHIP " --forecast " STORM " --track " DIR "/sog-track.csv --no-land "
           "--no-hindsight --no-seakeeping --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"basis\": \"speed over ground made good\""), "%s", r->out);
    cr_assert(!strstr(r->out, "\"basis\": \"not audited\""), "%s", r->out);
    const char *tot = section(r->out, "totals");
    double a_fuel = num_after(tot, "fuel_t_predicted"), a_dur = num_after(tot, "duration_h_model");
    cr_log_info("replay at the speed made good: fuel %.3f t (route %.3f t), duration %.3f h "
                "(route %.3f h), %d legs",
                a_fuel, fuel, a_dur, dur, (int)num_after(tot, "legs"));
    cr_assert_eq((int)num_after(tot, "legs_audited"), rows - 1);
    cr_assert(fabs(a_dur - dur) <= 0.005 * dur, "model duration %g vs %g h", a_dur, dur);
    cr_assert(fabs(a_fuel - fuel) <= 0.005 * fuel, "fuel %g vs the route's %g t", a_fuel, fuel);
    free(r);
}

/* The leg evaluator's legs at a given speed, as the audit sails a track
 * that reports only its speed: an evaluator without settings sails them
 * (and refuses a setting), each keeps the given schedule to the second
 * (the duration is the schedule's, not the ship's), a speed through the
 * water is held on every piece (so the leg's time-weighted STW is that
 * speed to the solver's tolerance), a speed over the ground is made good
 * (distance over duration), and a schedule that ends before it begins is
 * refused. */
Test(audit, legs_at_a_given_speed, .timeout = 300)
{
    zm_ship *ship = load_ship("bulker-185.ship");
    zm_forecast *fc = open_storm();
    zm_error err = {0};
    zm_leg_config lc;
    memset(&lc, 0, sizeof lc);
    lc.ship = ship;
    lc.forecast = fc;
    lc.substep_m = 10 * 1852.0;
    zm_leg_evaluator *ev = NULL;
    cr_assert_eq(zm_leg_evaluator_create(&lc, &ev, &err), ZM_OK, "%s", err.msg);
    double t0 = 20465.0 * 86400 + 12 * 3600; /* 2026-01-12T12:00Z */
    /* 30 nm east-north-east in 2.5 h: three pieces */
    zm_leg_request q = {.lat1_deg = 45,
                        .lon1_deg = -30,
                        .lat2_deg = 45.2,
                        .lon2_deg = -29.3,
                        .t_depart_s = t0,
                        .speed_mps = 6.0,
                        .t_arrive_s = t0 + 9000};
    zm_leg_result res;
    cr_assert_eq(zm_leg_evaluate(ev, &q, &res, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(res.block, ZM_BLOCK_NONE, "%s", zm_block_name(res.block));
    cr_assert_eq(res.leg.t_end_s, t0 + 9000);
    cr_assert_float_eq(res.leg.stw_mps, 6.0, 1e-3, "STW %g", res.leg.stw_mps);
    cr_assert(res.leg.power_w > 0 && res.leg.fuel_kg > 0);
    cr_assert_eq(res.solver_fallbacks, (int)ceil(res.leg.distance_m / lc.substep_m));
    q.speed_over_ground = 1;
    q.speed_mps = res.leg.distance_m / 9000;
    cr_assert_eq(zm_leg_evaluate(ev, &q, &res, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(res.block, ZM_BLOCK_NONE, "%s", zm_block_name(res.block));
    cr_assert_float_eq(res.leg.sog_mps, q.speed_mps, 1e-12);
    /* the storm has no current: the speed through the water the pieces
     * settled on is the ground speed asked for (the iteration's 1 mm/s) */
    cr_assert_float_eq(res.leg.stw_mps, q.speed_mps, 2e-3, "STW %g", res.leg.stw_mps);
    cr_log_info("30 nm at %.3f m/s over the ground: STW %.3f m/s, %.0f kW, %.3f t", q.speed_mps,
                res.leg.stw_mps, res.leg.power_w / 1000, res.leg.fuel_kg / 1000);
    q.t_arrive_s = t0;
    cr_assert_eq(zm_leg_evaluate(ev, &q, &res, &err), ZM_EINVAL);
    q.speed_mps = 0; /* a setting, which this evaluator has not */
    cr_assert_eq(zm_leg_evaluate(ev, &q, &res, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "without settings"), "%s", err.msg);
    zm_leg_evaluator_destroy(ev);
    zm_forecast_destroy(fc);
    zm_ship_destroy(ship);
}

/* Issue 6, test 3: tracks with a gap, duplicate or unordered times, a
 * position on land, a time outside the hindcast and an unknown column: a
 * message naming the line and a distinct exit code; with --skip-bad the
 * valid part is audited and each left-out line is named. */
Test(audit, bad_tracks_named_and_skipped, .timeout = 300)
{
    make_storm();
    const struct {
        const char *file;
        int code;
        const char *msg;
        int legs_skip; /* legs in the report with --skip-bad */
    } cases[] = {
        {"gap.csv", 4, "gap.csv:5: 8.0 h after line 4", 5},
        {"duplicate.csv", 4, "duplicate.csv:5: the same time as line 4", 4},
        {"unordered.csv", 4, "unordered.csv:5: time 1800 s before that of line 4", 4},
        {"land.csv", 4, "land.csv:4: position 53.4000, -7.5000 is on land", 3},
        {"outside.csv", 4, "outside.csv:2: time lies outside the weather files (1.0 h before", 4},
        {"unknown-column.csv", 3, "unknown-column.csv:1: column 4 'speed' is not a track column",
         3},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char args[1024];
        snprintf(args, sizeof args,
                 "audit --ship " SHIP " --forecast " STORM " --track tests/fixtures/tracks/%s "
                 "--no-hindsight --no-seakeeping%s",
                 cases[k].file, strcmp(cases[k].file, "land.csv") ? " --no-land" : "");
        run *r = zm(args);
        cr_assert_eq(r->code, cases[k].code, "%s: exit %d: %s", cases[k].file, r->code, r->err);
        cr_assert(strstr(r->err, cases[k].msg), "%s: stderr '%s'", cases[k].file, r->err);
        free(r);
        strcat(args, " --skip-bad --out " DIR "/skip.json");
        r = zm(args);
        cr_assert_eq(r->code, 0, "%s --skip-bad: %s", cases[k].file, r->err);
        cr_assert(strstr(r->err, "warning") && strstr(r->err, cases[k].file), "%s: '%s'",
                  cases[k].file, r->err);
        free(r);
        char *j = read_text(DIR "/skip.json");
        const char *tot = section(j, "totals");
        cr_assert_eq((int)num_after(tot, "legs"), cases[k].legs_skip, "%s: %g legs", cases[k].file,
                     num_after(tot, "legs"));
        cr_assert(num_after(tot, "fuel_t_predicted") > 0);
        const char *lo = section(j, "left_out");
        cr_assert(strstr(lo, "\"line\": "), "%s: no line left out named", cases[k].file);
        cr_assert(!strstr(j, "nan") && !strstr(j, "inf"));
        free(j);
    }
    /* usage errors */
    run *r = zm("audit --ship " SHIP " --forecast " STORM);
    cr_assert_eq(r->code, 2);
    cr_assert(strstr(r->err, "--track"), "%s", r->err);
    free(r);
    r = zm("audit --ship " SHIP " --forecast " STORM " --track tests/fixtures/tracks/good.csv "
           "--out x.txt");
    cr_assert_eq(r->code, 2);
    free(r);
}

/* A sailed track audited at reported power with STW and fuel: the model
 * against reported statistics exist, split calm/heavy, and the GPX track
 * (positions only) is audited at the speed made good. */
Test(audit, model_vs_reported_and_gpx, .timeout = 300)
{
    make_storm();
    run *r = zm("audit --ship " SHIP " --forecast " STORM " --track tests/fixtures/tracks/good.csv "
                "--no-hindsight --no-land --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    const char *m = section(r->out, "model_vs_reported");
    const char *stw = section(m, "stw_kn");
    cr_assert_eq((int)num_after(stw, "n"), 5);
    cr_assert(isfinite(num_after(stw, "rms")));
    cr_assert(strstr(m, "\"fuel_t_per_leg\": "));
    cr_assert(strstr(r->out, "\"basis\": \"reported power\""));
    free(r);
    r = zm("audit --ship " SHIP " --forecast " STORM " --track tests/fixtures/tracks/track.gpx "
           "--no-hindsight --no-land --json");
    cr_assert_eq(r->code, 0, "%s", r->err);
    cr_assert(strstr(r->out, "\"basis\": \"speed over ground made good\""), "%s", r->out);
    const char *tot = section(r->out, "totals");
    cr_assert_eq((int)num_after(tot, "legs_audited"), 3);
    /* the model's SOG is the SOG made good */
    const char *leg = section(r->out, "legs");
    const char *rep = section(leg, "reported"), *mod = section(leg, "model");
    cr_assert_float_eq(num_after(rep, "sog_kn"), num_after(mod, "sog_kn"), 0.01);
    free(r);
}

/* ---- calibration ---------------------------------------------------------- */

/* Deterministic normal deviates: a 64-bit LCG (Knuth's MMIX constants) and
 * Box-Muller. */
static double normal(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    double u1 = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    double u2 = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
    return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

/* Issue 6, test 2: a synthetic track whose reported speeds come from the
 * model with known correction factors (calm resistance 1.15, wind 1.4,
 * waves 0.8) and Gaussian noise (0.05 m/s, a typical log's scatter) returns
 * those factors within their reported uncertainty (3 sigma: the test fails
 * with about 0.3 % chance per factor for an honest sigma). The track loops
 * through the storm with courses on all four quarters and three powers, so
 * that the three loads are separable. Legs of 40 min (8 nm) are one piece
 * of the leg evaluator, sampled at their midpoints as the generator does. */
Test(audit, calibration_recovers_known_factors, .timeout = 300)
{
    zm_ship *ship = load_ship("bulker-185.ship");
    zm_forecast *fc = open_storm();
    zm_error err = {0};
    zm_ship truth = *ship; /* shallow copy: only the corrections differ */
    truth.corrections.calm_resistance = 1.15;
    truth.corrections.wind = 1.4;
    truth.corrections.waves = 0.8;
    const char *track = DIR "/cal.csv";
    FILE *f = fopen(track, "w");
    cr_assert(f);
    fprintf(f, "time,lat,lon,stw_mps,power_w\n");
    double t = 20465.0 * 86400 + 12 * 3600; /* 2026-01-12T12:00Z */
    double lat = 42, lon = -30, T = 2400;
    const double powers[3] = {0.6, 0.75, 0.9};
    unsigned long long seed = 2385;
    char ts[40];
    cr_assert_eq(zm_route_time_utc(t, ts, &err), ZM_OK);
    fprintf(f, "%s,%.7f,%.7f,,\n", ts, lat, lon);
    int nlegs = 48;
    double noise_ss = 0, hs_max = 0, wind_max = 0, stw_min = 1e9, last_hs = 0, last_wind = 0;
    for (int k = 0; k < nlegs; k++) {
        double az = (double)((k / 6) % 4) * M_PI / 2 + M_PI / 4; /* NE, SE, SW, NW */
        double P = powers[(k / 3) % 3] * ship->engine.mcr_power_w;
        double sog = 6, la = lat, lo = lon, a2;
        zm_speed_result res;
        for (int it = 0; it < 3; it++) {
            cr_assert_eq(zm_geo_direct(lat, lon, az, 0.5 * sog * T, &la, &lo, &a2, &err), ZM_OK);
            zm_sample smp;
            zm_forecast_sample(fc, t + 0.5 * T, la, lo, &smp);
            cr_assert_eq(smp.waves, ZM_SAMPLE_OK);
            last_hs = smp.sea.hs_m;
            last_wind = smp.sea.wind_speed_mps;
            zm_speed_request q;
            memset(&q, 0, sizeof q);
            q.ship = &truth;
            q.condition = ship->default_condition;
            q.sea = smp.sea;
            q.heading_rad = a2;
            q.solve_track = 1;
            q.engine.mode = ZM_MODE_POWER;
            q.engine.value = P;
            cr_assert_eq(zm_speed_solve(&q, &res, &err), ZM_OK, "%s", err.msg);
            sog = res.sog_mps;
        }
        double la2, lo2;
        cr_assert_eq(zm_geo_direct(lat, lon, az, sog * T, &la2, &lo2, &a2, &err), ZM_OK);
        t += T;
        lat = la2;
        lon = lo2;
        cr_assert_eq(zm_route_time_utc(t, ts, &err), ZM_OK);
        double noise = 0.05 * normal(&seed);
        noise_ss += noise * noise;
        fprintf(f, "%s,%.7f,%.7f,%.4f,%.1f\n", ts, lat, lon, res.stw_mps + noise, P);
        hs_max = fmax(hs_max, last_hs);
        wind_max = fmax(wind_max, last_wind);
        stw_min = fmin(stw_min, res.stw_mps);
    }
    fclose(f);
    cr_log_info("calibration track: Hs up to %.2f m, wind up to %.1f m/s, STW down to %.2f m/s",
                hs_max, wind_max, stw_min);
    zm_forecast_destroy(fc);
    zm_ship_destroy(ship);
    run *r = zm("audit --ship " SHIP " --forecast " STORM " --track " DIR "/cal.csv --no-land "
                "--no-hindsight --no-seakeeping --calibrate --calibrated-ship " DIR
                "/cal.ship --out " DIR "/cal.json");
    cr_assert_eq(r->code, 0, "%s\n%s", r->out, r->err);
    cr_log_info("%s", strstr(r->out, "calibration"));
    free(r);
    char *j = read_text(DIR "/cal.json");
    const char *c = section(j, "calibration");
    const char *names[3] = {"calm_resistance_factor", "wind_factor", "wave_factor"};
    const double want[3] = {1.15, 1.4, 0.8};
    double got[3];
    for (int k = 0; k < 3; k++) {
        const char *s = section(c, names[k]);
        got[k] = num_after(s, "value");
        double sig = num_after(s, "sigma");
        cr_log_info("%s: %.4f +- %.4f (true %.2f, %.1f sigma)", names[k], got[k], sig, want[k],
                    fabs(got[k] - want[k]) / sig);
        cr_assert(isfinite(sig) && sig > 0 && sig < 0.3, "%s: sigma %g", names[k], sig);
        cr_assert(fabs(got[k] - want[k]) <= 3 * sig, "%s: %.4f +- %.4f, true %.2f", names[k],
                  got[k], sig, want[k]);
    }
    double before = num_after(c, "rms_before_kn"), after = num_after(c, "rms_after_kn");
    cr_assert(after < before, "RMS %g -> %g", before, after);
    /* the residual scatter is the noise drawn (RMS over these legs), plus the
     * small difference between the generator's weather sample and the leg
     * evaluator's (its midpoint time is reckoned at the calm speed):
     * within 20 % */
    double noise_kn = sqrt(noise_ss / nlegs) / 0.514444;
    cr_log_info("RMS %.4f kn before, %.4f kn after; noise drawn %.4f kn", before, after, noise_kn);
    cr_assert(after < 1.2 * noise_kn && after > 0.8 * noise_kn, "RMS after %g kn, noise %g kn",
              after, noise_kn);
    free(j);
    /* the calibrated copy loads with the fitted factors (4 decimals) */
    zm_ship *cal = NULL;
    cr_assert_eq(zm_ship_load(DIR "/cal.ship", &cal, NULL, &err), ZM_OK, "%s", err.msg);
    cr_assert_float_eq(cal->corrections.calm_resistance, got[0], 1e-4);
    cr_assert_float_eq(cal->corrections.wind, got[1], 1e-4);
    cr_assert_float_eq(cal->corrections.waves, got[2], 1e-4);
    zm_ship_destroy(cal);
    /* never over the original */
    r = zm("audit --ship " SHIP " --forecast " STORM " --track " DIR "/cal.csv --no-land "
           "--no-hindsight --no-seakeeping --calibrate --calibrated-ship " SHIP);
    cr_assert_eq(r->code, 4, "%s", r->err);
    cr_assert(strstr(r->err, "must not overwrite the original"), "%s", r->err);
    free(r);
}
