/* zermelo route: a minimum-time route through a forecast, with its legs,
 * totals, the great-circle baseline and route files.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "time_option.h"

#define NM_M ZM_NMILE_M

static int parse_pos(const char *cmd, const char *opt, const char *text, double *lat,
                     double *lon)
{
    int rc = cli_pair(cmd, opt, text, lat, lon);
    if (rc)
        return rc;
    if (fabs(*lat) > 85 || fabs(*lon) > 360) {
        fprintf(stderr, "zermelo %s: --%s %s: latitude must lie within 85 S-85 N, longitude "
                        "within -360..360\n",
                cmd, opt, text);
        return EXIT_RANGE;
    }
    return EXIT_OK;
}

static void json_voyage(json_w *j, const char *key, const zm_voyage *v, int with_legs)
{
    char a[40], b[40];
    zm_iso_time_format(v->t_depart_s, a, sizeof a);
    zm_iso_time_format(v->t_arrive_s, b, sizeof b);
    json_obj(j, key);
    json_str(j, "name", v->name);
    json_num(j, "distance_nm", v->distance_m / NM_M, 2);
    json_num(j, "duration_h", (v->t_arrive_s - v->t_depart_s) / 3600, 3);
    double wait_dep_s, wait_way_s, wait_fuel_kg;
    zm_voyage_waits(v, &wait_dep_s, &wait_way_s, &wait_fuel_kg);
    json_num(j, "wait_h", (wait_dep_s + wait_way_s) / 3600, 3);
    json_num(j, "wait_at_departure_h", wait_dep_s / 3600, 3);
    json_num(j, "wait_fuel_t", wait_fuel_kg / 1000, 3);
    json_str(j, "departure", a);
    json_str(j, "arrival", b);
    json_num(j, "fuel_t", v->fuel_kg / 1000, 3);
    json_num(j, "co2_t", v->co2_kg / 1000, 3);
    json_num(j, "max_hs_m", v->max_hs_m, 2);
    json_num(j, "max_wind_mps", v->max_wind_mps, 2);
    json_arr(j, "warnings");
    for (int i = 0; i < v->warnings.count; i++)
        json_str(j, NULL, v->warnings.text[i]);
    json_arr_end(j);
    if (with_legs) {
        json_arr(j, "legs");
        for (int i = 0; i < v->nlegs; i++) {
            const zm_leg *l = &v->legs[i];
            char t[40];
            zm_iso_time_format(l->t_start_s, t, sizeof t);
            json_obj(j, NULL);
            json_str(j, "time", t);
            json_num(j, "lat", l->lat_start_deg, 5);
            json_num(j, "lon", l->lon_start_deg, 5);
            json_num(j, "sog_kn", l->sog_mps * KN_PER_MPS, 3);
            json_num(j, "stw_kn", l->stw_mps * KN_PER_MPS, 3);
            json_num(j, "heading_deg", l->heading_rad * DEG_PER_RAD, 2);
            json_num(j, "power_kw", l->power_w / 1000, 1);
            json_num(j, "fuel_kg", l->fuel_kg, 2);
            json_num(j, "hs_m", l->hs_m, 2);
            json_num(j, "wait_h", l->wait_s / 3600, 2);
            json_str(j, "status", l->wait_s > 0 ? "waited" : l->reduced_because[0] ? "reduced" : "ok");
            json_obj_end(j);
        }
        json_arr_end(j);
    }
    json_obj_end(j);
}

static void print_voyage(const zm_voyage *v)
{
    char a[40], b[40];
    zm_iso_time_format(v->t_depart_s, a, sizeof a);
    zm_iso_time_format(v->t_arrive_s, b, sizeof b);
    printf("%-14s %8.1f nm %8.2f h  %s -> %s  fuel %7.2f t  CO2 %7.2f t  max Hs %5.2f m  "
           "max wind %5.1f m/s",
           v->name, v->distance_m / NM_M, (v->t_arrive_s - v->t_depart_s) / 3600, a, b,
           v->fuel_kg / 1000, v->co2_kg / 1000, v->max_hs_m, v->max_wind_mps);
    /* the duration counts the waits; say where they are */
    double wait_dep_s, wait_way_s;
    zm_voyage_waits(v, &wait_dep_s, &wait_way_s, NULL);
    if (wait_dep_s > 0)
        printf("  waits %.1f h at departure", wait_dep_s / 3600);
    if (wait_way_s > 0)
        printf("%s %.1f h on the way", wait_dep_s > 0 ? ", and" : "  waits", wait_way_s / 3600);
    putchar('\n');
}

/* A baseline through the waypoints: at the setting (eta <= 0), or at the
 * constant setting that arrives by eta (zm_route_baseline_by), which its
 * warning names. Returns 1 if there is one, else 0 with the reason in why. */
static int baseline_for(const zm_route_request *q, const zm_ship *ship, zm_baseline kind,
                        double eta, zm_voyage *v, char *why, size_t nwhy)
{
    zm_error e = {0};
    if (eta <= 0) {
        if (zm_route_baseline(q, kind, 0, 10 * NM_M, v, &e) == ZM_OK)
            return 1;
        snprintf(why, nwhy, "%s", e.msg);
        return 0;
    }
    zm_engine_setting at;
    int fitted;
    if (zm_route_baseline_by(q, kind, eta, 10 * NM_M, v, &at, &fitted, &e) != ZM_OK) {
        snprintf(why, nwhy, "%s", e.msg);
        return 0;
    }
    char set[160];
    cli_describe_setting(ship, &at, set, sizeof set);
    zm_warn(&v->warnings, "at %s, %s", set,
            fitted ? "the constant setting that arrives by then"
                   : "the lowest constant setting that arrives by then");
    return 1;
}

/* zermelo compare: great circle, minimum time and minimum fuel at the same
 * arrival time, side by side, with savings against the great circle. */
static int compare_routes(const char *cmd, const zm_route_request *q, const zm_ship *ship,
                          int have_eta, double eta, int json)
{
    enum { NR = 5 };
    zm_voyage v[NR];
    int have[NR] = {0, 0, 0, 0, 0};
    char why[NR][ZM_ERROR_MSG_LEN];
    memset(v, 0, sizeof v);
    memset(why, 0, sizeof why);
    zm_error err = {0};
    zm_route_stats st;
    /* 0: great circle at the setting; 4: rhumb line at the setting; 1: minimum time */
    have[0] = baseline_for(q, ship, ZM_BASELINE_GREAT_CIRCLE, 0, &v[0], why[0],
                           sizeof why[0]);
    have[4] = baseline_for(q, ship, ZM_BASELINE_RHUMB, 0, &v[4], why[4], sizeof why[4]);
    int rc = zm_route_min_time(q, &v[1], &st, &err);
    if (rc) {
        for (int k = 0; k < NR; k++)
            if (have[k])
                zm_voyage_free(&v[k]);
        return cli_fail(cmd, rc, &err);
    }
    have[1] = 1;
    /* the common arrival time: --eta, else the great circle's, else the fastest */
    if (!have_eta)
        eta = have[0] ? v[0].t_arrive_s : v[1].t_arrive_s;
    /* 2: minimum fuel arriving by then; 3: the great circle at the
     * constant setting that arrives by then (baseline_for) */
    have[2] = zm_route_min_fuel(q, eta, &v[2], &st, &err) == ZM_OK;
    if (!have[2])
        snprintf(why[2], sizeof why[2], "%s", err.msg);
    have[3] = baseline_for(q, ship, ZM_BASELINE_GREAT_CIRCLE, eta, &v[3], why[3],
                           sizeof why[3]);
    snprintf(v[3].name, sizeof v[3].name, "great circle, same arrival");
    const char *names[NR] = {"great circle", "minimum time", "minimum fuel",
                             "great circle, same arrival", "rhumb line"};
    for (int k = 0; k < NR; k++)
        if (have[k])
            cli_warn_t1_from_hs(zm_leg_evaluator_config(q->ev)->forecast, &v[k].warnings);
    if (json) {
        json_w j;
        json_begin(&j, stdout);
        json_obj(&j, NULL);
        char t[40];
        zm_iso_time_format(eta, t, sizeof t);
        json_str(&j, "common_arrival", t);
        json_arr(&j, "routes");
        for (int k = 0; k < NR; k++) {
            if (have[k]) {
                json_voyage(&j, NULL, &v[k], 0);
            } else {
                json_obj(&j, NULL);
                json_str(&j, "name", names[k]);
                json_str(&j, "blocked", why[k]);
                json_obj_end(&j);
            }
        }
        json_arr_end(&j);
        json_obj(&j, "savings");
        if (have[0])
            json_num(&j, "time_h_min_time_vs_great_circle",
                     (v[0].t_arrive_s - v[1].t_arrive_s) / 3600, 3);
        if (have[4])
            json_num(&j, "time_h_min_time_vs_rhumb_line",
                     (v[4].t_arrive_s - v[1].t_arrive_s) / 3600, 3);
        if (have[2] && have[3])
            json_num(&j, "fuel_t_min_fuel_vs_great_circle_same_arrival",
                     (v[3].fuel_kg - v[2].fuel_kg) / 1000, 3);
        if (have[1] && have[2])
            json_num(&j, "fuel_t_min_fuel_vs_min_time", (v[1].fuel_kg - v[2].fuel_kg) / 1000, 3);
        json_obj_end(&j);
        json_obj_end(&j);
        json_end(&j);
    } else {
        char t[40];
        zm_iso_time_format(eta, t, sizeof t);
        printf("common arrival for the fuel comparison: %s\n", t);
        for (int k = 0; k < NR; k++) {
            if (have[k])
                print_voyage(&v[k]);
            else
                printf("%-14s %s\n", names[k], why[k]);
        }
        if (have[0])
            printf("minimum time saves %.2f h against the great circle\n",
                   cli_nz((v[0].t_arrive_s - v[1].t_arrive_s) / 3600, 2));
        if (have[4])
            printf("minimum time saves %.2f h against the rhumb line\n",
                   cli_nz((v[4].t_arrive_s - v[1].t_arrive_s) / 3600, 2));
        if (have[1] && have[2])
            printf("minimum fuel saves %.2f t (%.1f %%) against the minimum-time route, arriving "
                   "%.2f h later\n",
                   cli_nz((v[1].fuel_kg - v[2].fuel_kg) / 1000, 2),
                   cli_nz(100 * (v[1].fuel_kg - v[2].fuel_kg) / v[1].fuel_kg, 1),
                   cli_nz((v[2].t_arrive_s - v[1].t_arrive_s) / 3600, 2));
        if (have[2] && have[3])
            printf("minimum fuel saves %.2f t (%.1f %%) against the great circle arriving by the "
                   "same time\n",
                   cli_nz((v[3].fuel_kg - v[2].fuel_kg) / 1000, 2),
                   cli_nz(100 * (v[3].fuel_kg - v[2].fuel_kg) / v[3].fuel_kg, 1));
    }
    for (int k = 0; k < NR; k++)
        if (have[k])
            zm_voyage_free(&v[k]);
    return EXIT_OK;
}

/* The progress line on a terminal: rewritten in place, ended by
 * progress_end. */
static int progress_shown;

static void show_progress(void *user, const char *what, double fraction)
{
    fprintf(stderr, "\r\033[Kzermelo %s: searching a %s: %3.0f %% of the distance", (const char *)user,
            what, 100 * fraction);
    fflush(stderr);
    progress_shown = 1;
}

static void progress_end(void)
{
    if (progress_shown)
        fputs("\r\033[K", stderr);
    progress_shown = 0;
}

/* --objective pareto: the time-fuel front, one line (or JSON summary) per
 * route, fastest first. */
static int pareto_front(const char *cmd, const zm_route_request *q, int npoints, int json,
                        int stats)
{
    zm_voyage *v;
    int nv;
    zm_route_stats st;
    zm_error err = {0};
    int rc = zm_route_pareto(q, npoints, &v, &nv, &st, &err);
    if (rc)
        return cli_fail(cmd, rc, &err);
    for (int k = 0; k < nv; k++)
        cli_warn_t1_from_hs(zm_leg_evaluator_config(q->ev)->forecast, &v[k].warnings);
    if (stats)
        printf("search: %.2f deg grid %d x %d, %d searches, %ld nodes expanded, %ld edges "
               "evaluated, %.2f s wall\n",
               q->resolution_deg, st.nlat, st.nlon, st.searches, st.expansions,
               st.edges_evaluated, st.wall_s);
    if (json) {
        json_w j;
        json_begin(&j, stdout);
        json_obj(&j, NULL);
        json_arr(&j, "pareto");
        for (int k = 0; k < nv; k++)
            json_voyage(&j, NULL, &v[k], 0);
        json_arr_end(&j);
        json_obj_end(&j);
        json_end(&j);
    } else {
        printf("time-fuel front (%d routes, fastest first; each minimises fuel + lambda time):\n",
               nv);
        for (int k = 0; k < nv; k++)
            print_voyage(&v[k]);
    }
    for (int k = 0; k < nv; k++)
        zm_voyage_free(&v[k]);
    free(v);
    return EXIT_OK;
}

/* What the forecast covers, for messages: with_box, the box common to its
 * wave (and wind, current) fields as read (around the route: where the file
 * reaches farther, the box ends at the route's margin), and its time span. */
static void forecast_cover(const zm_forecast *fc, int with_box, char *buf, size_t len)
{
    static const zm_field_role roles[] = {ZM_ROLE_HS,     ZM_ROLE_T1,        ZM_ROLE_WAVE_FROM,
                                          ZM_ROLE_WIND_U, ZM_ROLE_WIND_V,    ZM_ROLE_CURRENT_U,
                                          ZM_ROLE_CURRENT_V};
    double la = -90, lb = 90, oa = -INFINITY, ob = INFINITY;
    int all_lon = 1;
    for (size_t k = 0; k < sizeof roles / sizeof roles[0]; k++) {
        const zm_field *f = zm_forecast_field(fc, roles[k]);
        if (!f)
            continue;
        la = fmax(la, f->lat0_deg);
        lb = fmin(lb, f->lat0_deg + (f->nlat - 1) * f->dlat_deg);
        if (!f->periodic) {
            all_lon = 0;
            oa = fmax(oa, f->lon0_deg);
            ob = fmin(ob, f->lon0_deg + (f->nlon - 1) * f->dlon_deg);
        }
    }
    char lon[64];
    if (all_lon)
        snprintf(lon, sizeof lon, "all longitudes");
    else
        snprintf(lon, sizeof lon, "lon %.2f..%.2f", oa, ob);
    double ts, te;
    char a[40] = "?", b[40] = "?";
    if (zm_forecast_time_range(fc, &ts, &te) == ZM_OK) {
        zm_iso_time_format(ts, a, sizeof a);
        zm_iso_time_format(te, b, sizeof b);
    }
    if (with_box)
        snprintf(buf, len, "lat %.2f..%.2f, %s, from %s to %s", la, lb, lon, a, b);
    else
        snprintf(buf, len, "from %s to %s", a, b);
}

static double seconds_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

static int route_main(int argc, char **argv, int compare)
{
    const char *cmd = compare ? "compare" : "route";
    struct timespec t_start;
    clock_gettime(CLOCK_MONOTONIC, &t_start);
    cli_opt o[] = {{"ship", 1, 0, 0, {0}, 0},         {"condition", 1, 0, 0, {0}, 0},
                   {"forecast", 1, 1, 0, {0}, 0},     {"from", 1, 0, 0, {0}, 0},
                   {"to", 1, 0, 0, {0}, 0},           {"depart", 1, 0, 0, {0}, 0},
                   {"engine", 1, 0, 0, {0}, 0},       {"resolution", 1, 0, 0, {0}, 0},
                   {"neighbourhood", 1, 0, 0, {0}, 0}, {"max-hs", 1, 0, 0, {0}, 0},
                   {"max-wind", 1, 0, 0, {0}, 0},     {"coast-distance", 1, 0, 0, {0}, 0},
                   {"out", 1, 1, 0, {0}, 0},          {"json", 0, 0, 0, {0}, 0},
                   {"quiet", 0, 0, 0, {0}, 0},        {"objective", 1, 0, 0, {0}, 0},
                   {"no-land", 0, 0, 0, {0}, 0},      {"no-seakeeping", 0, 0, 0, {0}, 0},
                   {"criteria", 1, 0, 0, {0}, 0},
                   {"var", 1, 1, 0, {0}, 0},          {"vars", 1, 0, 0, {0}, 0},
                   {"stats", 0, 0, 0, {0}, 0},        {"bathymetry", 1, 0, 0, {0}, 0},
                   {"ukc", 1, 0, 0, {0}, 0},          {"eta", 1, 0, 0, {0}, 0},
                   {"threads", 1, 0, 0, {0}, 0},      {"via", 1, 1, 0, {0}, 0},
                   {"pareto-points", 1, 0, 0, {0}, 0}, {"max-wait", 1, 0, 0, {0}, 0},
                   {"method", 1, 0, 0, {0}, 0},       {"refine", 0, 0, 0, {0}, 0},
                   {"no-cache", 0, 0, 0, {0}, 0},     {"snap-limit", 1, 0, 0, {0}, 0},
                   CLI_T1_FROM_HS_OPT};
    int n = (int)(sizeof o / sizeof o[0]), help;
    int rc = cli_parse(cmd, argc, argv, o, n, &help);
    if (rc)
        return rc;
    if (help && compare) {
        printf("usage: zermelo compare --ship FILE [--condition NAME] --forecast F [...]\n"
               "         --from LAT,LON --to LAT,LON --depart ISO-TIME [--eta ISO-TIME]\n"
               "         [the other options of zermelo route] [--json]\n"
               "The great circle at the engine setting, the minimum-time route, and the\n"
               "minimum-fuel route arriving by the same time as the great circle (or --eta),\n"
               "with the great circle at the constant setting that arrives by then as the\n"
               "fuel baseline, side by side with the savings. JSON key 'routes': a list of\n"
               "summaries, each with 'name'.\n" CLI_T1_FROM_HS_HELP);
        return EXIT_OK;
    }
    if (help) {
        printf("usage: zermelo route --ship FILE [--condition NAME] --forecast F [--forecast F2 ...]\n"
               "         --from LAT,LON --to LAT,LON --depart ISO-TIME [--engine SETTING]\n"
               "         [--objective time | --objective fuel --eta ISO-TIME |\n"
               "          --objective pareto [--pareto-points N]] [--via LAT,LON ...]\n"
               "         [--resolution DEG] [--neighbourhood 16|32]\n"
               "         [--max-hs M] [--max-wind MPS] [--coast-distance NM] [--no-land]\n"
               "         [--no-seakeeping] [--criteria merchant|naval|fast] [--var ROLE=NAME ...]\n"
               "         [--vars FILE] [--stats]\n"
               "         [--bathymetry FILE.nc [--ukc M]] [--method graph|isochrone] [--refine]\n"
               "         [--max-wait H] [--out FILE.csv|.geojson|.gpx|.rtz ...] [--json] [--quiet]\n"
               "         [--threads N] [--no-cache] [--snap-limit NM] [--t1-from-hs]\n"
               "--objective time (default): the earliest arrival at the engine setting (default:\n"
               "the ship's service rating). --objective fuel: the least fuel arriving by --eta,\n"
               "the setting chosen leg by leg among 100, 80, 60, 45 and 30 %% of it (Lagrangian\n"
               "relaxation of the deadline, regula falsi on the weight of time). --objective pareto:\n"
               "the front of arrival time against fuel (N routes, default 6, each minimising\n"
               "fuel + lambda time). --via: waypoints to pass in order. Baselines: the great\n"
               "circle and the rhumb line through the same waypoints. --max-wait H (default 24):\n"
               "where weather blocks a leg at every setting, the ship may wait at its start (in\n"
               "3 h steps, hove-to at the lowest setting's fuel rate) up to H hours; 0: never.\n"
               "--snap-limit NM (default 5): a point on land, in a lake or too near the coast is\n"
               "moved to navigable water at most this far; every point must lie in the\n"
               "departure's sea.\n"
               "Minimum-time route at the engine setting (default: the ship's service rating)\n"
               "through the forecast, avoiding land (GSHHG) with a safety distance (default\n"
               "2 nm), on a grid of RESOLUTION degrees (default 0.25) with 32 directions, and the\n"
               "great-circle baseline at the same setting. Legs where a seakeeping criterion of\n"
               "the ship's set (--criteria: a NORDFORSK set instead) would be beyond its limit are retried at 80, 60, 45 and 30 %% of\n"
               "the setting (voluntary speed reduction) and pruned when none is safe. Positions\n"
               "in degrees (north, east positive); times ISO 8601 UTC. --bathymetry (ETOPO/GEBCO\n"
               "NetCDF, z positive up) avoids water shallower than the deepest draught plus the\n"
               "under-keel clearance --ukc (default 2 m). --stats prints the search's\n"
               "size, wall time and peak memory (make bench uses it). --threads N: threads\n"
               "evaluating the edges of each grid node (default: OMP_NUM_THREADS, else every\n"
               "processor online; the route does not depend on it). The response models of the\n"
               "settings are built in parallel as OpenMP allows. --method isochrone: minimum time by\n"
               "modified isochrones with sector pruning (Hagiwara 1989), continuous headings,\n"
               "steps and sectors derived from RESOLUTION; --method graph (default): the grid\n"
               "search.\n"
               "The response models are read from a file cache when built before for the same\n"
               "ship, condition, settings and program ($ZERMELO_CACHE_DIR, else\n"
               "$XDG_CACHE_HOME/zermelo, else ~/.cache/zermelo; --stats says which);\n"
               "--no-cache: build them.\n"
               "--refine: continuous refinement of the grid route (NLopt Subplex): turning points\n"
               "moved across the track and, for --objective fuel, a continuous setting per leg;\n"
               "kept only if every leg stays feasible and the objective improves (JSON key\n"
               "'refinement').\n" CLI_T1_FROM_HS_HELP);
        return EXIT_OK;
    }
    cli_opt *obj = cli_get(o, n, "objective");
    int fuel_objective = obj->value && strcmp(obj->value, "fuel") == 0;
    int pareto = obj->value && strcmp(obj->value, "pareto") == 0;
    if (obj->value && !fuel_objective && !pareto && strcmp(obj->value, "time") != 0) {
        fprintf(stderr, "zermelo %s: --objective must be 'time', 'fuel' or 'pareto', got '%s'\n",
                cmd, obj->value);
        return EXIT_USAGE;
    }
    double npareto = 6;
    if (cli_get(o, n, "pareto-points")->value &&
        (rc = cli_number(cmd, "pareto-points", cli_get(o, n, "pareto-points")->value, &npareto)))
        return rc;
    if (!(npareto >= 2 && npareto <= 64 && npareto == floor(npareto))) {
        fprintf(stderr, "zermelo %s: --pareto-points must be a whole number 2-64\n", cmd);
        return EXIT_USAGE;
    }
    if (pareto && (compare || cli_get(o, n, "out")->count)) {
        fprintf(stderr, "zermelo %s: --objective pareto gives several routes: it takes neither "
                        "--out nor compare\n",
                cmd);
        return EXIT_USAGE;
    }
    const char *method = cli_get(o, n, "method")->value;
    int isochrone = method && strcmp(method, "isochrone") == 0;
    if (method && !isochrone && strcmp(method, "graph") != 0) {
        fprintf(stderr, "zermelo %s: --method must be 'graph' or 'isochrone', got '%s'\n", cmd,
                method);
        return EXIT_USAGE;
    }
    if (isochrone && (fuel_objective || pareto || compare)) {
        fprintf(stderr, "zermelo %s: --method isochrone plans minimum time only (route "
                        "--objective time); minimum fuel, the Pareto front and compare use the "
                        "grid search\n",
                cmd);
        return EXIT_USAGE;
    }
    double eta = 0;
    if (!compare && fuel_objective != (cli_get(o, n, "eta")->value != NULL)) {
        fprintf(stderr, "zermelo %s: --objective fuel and --eta ISO-TIME go together\n", cmd);
        return EXIT_USAGE;
    }
    if ((fuel_objective || compare) && cli_get(o, n, "eta")->value &&
        (rc = cli_time(cmd, "eta", cli_get(o, n, "eta")->value, &eta)))
        return rc;
    const char *need[] = {"forecast", "from", "to", "depart"};
    for (int i = 0; i < 4; i++)
        if (!cli_get(o, n, need[i])->value) {
            fprintf(stderr, "zermelo %s: --%s is required\n", cmd, need[i]);
            return EXIT_USAGE;
        }
    zm_route_request q;
    memset(&q, 0, sizeof q);
    if ((rc = parse_pos(cmd, "from", cli_get(o, n, "from")->value, &q.lat_from_deg,
                        &q.lon_from_deg)) ||
        (rc = parse_pos(cmd, "to", cli_get(o, n, "to")->value, &q.lat_to_deg, &q.lon_to_deg)))
        return rc;
    if ((rc = cli_time(cmd, "depart", cli_get(o, n, "depart")->value, &q.t_depart_s)))
        return rc;
    cli_opt *via = cli_get(o, n, "via");
    if (via->count > ZM_ROUTE_MAX_VIA) {
        fprintf(stderr, "zermelo %s: at most %d --via waypoints, got %d\n", cmd, ZM_ROUTE_MAX_VIA,
                via->count);
        return EXIT_USAGE;
    }
    for (int k = 0; k < via->count; k++)
        if ((rc = parse_pos(cmd, "via", via->values[k], &q.via_lat_deg[k], &q.via_lon_deg[k])))
            return rc;
    q.nvia = via->count;
    q.resolution_deg = 0.25;
    if (cli_get(o, n, "resolution")->value &&
        (rc = cli_number(cmd, "resolution", cli_get(o, n, "resolution")->value,
                         &q.resolution_deg)))
        return rc;
    double nb = 32, max_hs = 0, max_wind = 0, coast_nm = 2;
    if ((cli_get(o, n, "neighbourhood")->value &&
         (rc = cli_number(cmd, "neighbourhood", cli_get(o, n, "neighbourhood")->value, &nb))) ||
        (cli_get(o, n, "max-hs")->value &&
         (rc = cli_number(cmd, "max-hs", cli_get(o, n, "max-hs")->value, &max_hs))) ||
        (cli_get(o, n, "max-wind")->value &&
         (rc = cli_number(cmd, "max-wind", cli_get(o, n, "max-wind")->value, &max_wind))) ||
        (cli_get(o, n, "coast-distance")->value &&
         (rc = cli_number(cmd, "coast-distance", cli_get(o, n, "coast-distance")->value,
                          &coast_nm))))
        return rc;
    if (nb != 16 && nb != 32) {
        fprintf(stderr, "zermelo %s: --neighbourhood must be 16 or 32\n", cmd);
        return EXIT_USAGE;
    }
    /* Limits as given: no value means "no limit" (0 is not a way to say it),
     * so that a mistyped limit is never taken as none. */
    if (!(q.resolution_deg > 0.005 && q.resolution_deg <= 5)) {
        fprintf(stderr, "zermelo %s: option '--resolution': must lie in (0.005, 5] deg, got %g\n",
                cmd, q.resolution_deg);
        return EXIT_USAGE;
    }
    if (cli_get(o, n, "max-hs")->value && !(max_hs > 0)) {
        fprintf(stderr,
                "zermelo %s: option '--max-hs': must be above 0 m, got %g (leave the option out "
                "for no limit)\n",
                cmd, max_hs);
        return EXIT_USAGE;
    }
    if (cli_get(o, n, "max-wind")->value && !(max_wind > 0)) {
        fprintf(stderr,
                "zermelo %s: option '--max-wind': must be above 0 m/s, got %g (leave the option "
                "out for no limit)\n",
                cmd, max_wind);
        return EXIT_USAGE;
    }
    if (!(coast_nm >= 0 && coast_nm <= 100)) {
        fprintf(stderr, "zermelo %s: option '--coast-distance': must lie in 0-100 nm, got %g\n",
                cmd, coast_nm);
        return EXIT_USAGE;
    }
    q.neighbourhood = (int)nb;
    /* default: OMP_NUM_THREADS where set (as for the response-model builds),
     * else every processor online */
    double nthreads = 1;
    const char *omp = getenv("OMP_NUM_THREADS");
    long online = sysconf(_SC_NPROCESSORS_ONLN);
    if (omp && atoi(omp) >= 1)
        nthreads = atoi(omp);
    else if (online >= 1)
        nthreads = (double)online;
    nthreads = fmin(nthreads, ZM_SEARCH_MAX_THREADS);
    if (cli_get(o, n, "threads")->value &&
        (rc = cli_number(cmd, "threads", cli_get(o, n, "threads")->value, &nthreads)))
        return rc;
    if (!(nthreads >= 1 && nthreads <= ZM_SEARCH_MAX_THREADS && nthreads == floor(nthreads))) {
        fprintf(stderr, "zermelo %s: --threads must be a whole number 1-%d\n", cmd,
                ZM_SEARCH_MAX_THREADS);
        return EXIT_USAGE;
    }
    q.threads = (int)nthreads;
    double max_wait_h = 24;
    if (cli_get(o, n, "max-wait")->value &&
        (rc = cli_number(cmd, "max-wait", cli_get(o, n, "max-wait")->value, &max_wait_h)))
        return rc;
    if (!(max_wait_h >= 0 && max_wait_h <= 240)) {
        fprintf(stderr, "zermelo %s: --max-wait must lie in 0-240 h, got %g\n", cmd, max_wait_h);
        return EXIT_RANGE;
    }
    q.max_wait_s = max_wait_h * 3600;
    /* how far a point on land, in a lake or too near the coast may be moved
     * to navigable water */
    double snap_nm = 5;
    if (cli_get(o, n, "snap-limit")->value &&
        (rc = cli_number(cmd, "snap-limit", cli_get(o, n, "snap-limit")->value, &snap_nm)))
        return rc;
    if (!(snap_nm >= 0 && snap_nm <= 500)) {
        fprintf(stderr, "zermelo %s: --snap-limit must lie in 0-500 nm, got %g\n", cmd, snap_nm);
        return EXIT_RANGE;
    }
    /* Output paths (format, directory) are checked before any work is done. */
    cli_opt *out = cli_get(o, n, "out");
    for (int i = 0; i < out->count; i++) {
        zm_error perr = {0};
        if ((rc = zm_route_check_path(out->values[i], &perr))) {
            fprintf(stderr, "zermelo %s: --out %s\n", cmd, perr.msg);
            return rc == ZM_EINVAL ? EXIT_USAGE : EXIT_INPUT;
        }
    }

    zm_ship *ship = NULL;
    int ci;
    if ((rc = cli_load_ship(cmd, cli_get(o, n, "ship")->value, cli_get(o, n, "condition")->value,
                            &ship, &ci)))
        return rc;
    zm_leg_config cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.ship = ship;
    cfg.condition = ci;
    cfg.nsettings = 1;
    if ((rc = cli_get(o, n, "engine")->value
                  ? cli_engine_setting(cmd, cli_get(o, n, "engine")->value, ship, &cfg.settings[0])
                  : (cfg.settings[0] = zm_speed_default_setting(ship), EXIT_OK))) {
        zm_ship_destroy(ship);
        return rc;
    }
    if (cli_get(o, n, "engine")->value) { /* the router keeps to the continuous range */
        char what[160];
        snprintf(what, sizeof what, "--engine '%s'", cli_get(o, n, "engine")->value);
        if ((rc = cli_check_setting(cmd, what, ship, &cfg.settings[0]))) {
            zm_ship_destroy(ship);
            return rc;
        }
    }
    if (cfg.settings[0].mode == ZM_MODE_SPEED) {
        fprintf(stderr, "zermelo %s: a constant-speed setting is not supported by the router yet; "
                        "use power, rpm, sfoc or fuel\n",
                cmd);
        zm_ship_destroy(ship);
        return EXIT_USAGE;
    }
    /* Voluntary speed reduction: the same mode at lower values. */
    {
        zm_engine_setting base = cfg.settings[0];
        cfg.nsettings = zm_leg_reduced_settings(&base, cfg.settings);
    }
    cfg.seakeeping = !cli_get(o, n, "no-seakeeping")->count;
    cfg.block_unsettled = 1; /* the planner's policy (leg.h); the audit leaves it 0 */
    if (cli_get(o, n, "criteria")->value) {
        zm_criteria_set set;
        zm_error cerr = {0};
        if (zm_criteria_set_parse(cli_get(o, n, "criteria")->value, &set, &cerr)) {
            fprintf(stderr, "zermelo %s: --criteria: %s\n", cmd, cerr.msg);
            zm_ship_destroy(ship);
            return EXIT_USAGE;
        }
        cfg.criteria_set = 1 + (int)set;
    }
    cfg.max_hs_m = max_hs;
    cfg.max_wind_mps = max_wind;
    cfg.coast_distance_m = coast_nm * NM_M;
    cfg.substep_m = 10 * NM_M;

    /* Region: the geodesic's box with the router's margin and 1 degree more. */
    double la[65], lo[65];
    zm_error err = {0};
    zm_warnings warn = {0};
    zm_forecast *fc = NULL;
    zm_landmask *land = NULL;
    zm_bathymetry *bathy = NULL;
    zm_leg_evaluator *ev = NULL;
    zm_voyage best, gc, rl;
    memset(&best, 0, sizeof best);
    memset(&gc, 0, sizeof gc);
    memset(&rl, 0, sizeof rl);
    int code = EXIT_OK;
    /* the waypoints in order: departure, via points, destination */
    double *wlat[ZM_ROUTE_MAX_VIA + 2], *wlon[ZM_ROUTE_MAX_VIA + 2];
    int nw = 0;
    wlat[nw] = &q.lat_from_deg;
    wlon[nw++] = &q.lon_from_deg;
    for (int k = 0; k < q.nvia; k++) {
        wlat[nw] = &q.via_lat_deg[k];
        wlon[nw++] = &q.via_lon_deg[k];
    }
    wlat[nw] = &q.lat_to_deg;
    wlon[nw++] = &q.lon_to_deg;
    double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (int w = 0; w + 1 < nw; w++) {
        rc = zm_geo_points(*wlat[w], *wlon[w], *wlat[w + 1], *wlon[w + 1], 65, la, lo, &err);
        if (rc) {
            code = cli_fail(cmd, rc, &err);
            goto done;
        }
        /* longitudes unrolled from the departure */
        double shift = w ? lo[0] - remainder(lo[0] - q.lon_from_deg, 360.0) - q.lon_from_deg : 0;
        for (int k = 0; k < 65; k++) {
            box[0] = fmin(box[0], la[k]);
            box[1] = fmax(box[1], la[k]);
            box[2] = fmin(box[2], lo[k] - shift);
            box[3] = fmax(box[3], lo[k] - shift);
        }
    }
    zm_forecast_options fo;
    memset(&fo, 0, sizeof fo);
    zm_var_override ov[16];
    int nov = 0;
    if ((code = cli_var_overrides(cmd, cli_get(o, n, "var"), cli_get(o, n, "vars"), ov, 16,
                                  &nov)))
        goto done;
    fo.overrides = ov;
    fo.noverrides = nov;
    fo.t1_from_hs = cli_get(o, n, "t1-from-hs")->count > 0;
    {
        double a = box[0], b = box[1], c = box[2], d = box[3];
        double m = fmax(2.0, 0.15 * fmax(b - a, d - c)) + 1;
        fo.region.lat_min_deg = fmax(a - m, -89);
        fo.region.lat_max_deg = fmin(b + m, 89);
        fo.region.lon_min_deg = c - m;
        fo.region.lon_max_deg = d + m;
    }
    cli_opt *fco = cli_get(o, n, "forecast");
    rc = zm_forecast_open(fco->values, fco->count, &fo, &fc, &warn, &err);
    cli_print_warnings(cmd, &warn);
    if (rc) {
        code = cli_fail(cmd, rc, &err);
        goto done;
    }
    cli_t1_from_hs_note(cmd, fc, fo.t1_from_hs);
    if ((code = cli_check_forecast(cmd, fc)) || (code = cli_need_wave_period(cmd, fc)))
        goto done;
    double ts, te;
    if (zm_forecast_time_range(fc, &ts, &te) == ZM_OK &&
        (q.t_depart_s < ts || q.t_depart_s >= te)) {
        char a[40], b[40], c[40];
        zm_iso_time_format(q.t_depart_s, a, sizeof a);
        zm_iso_time_format(ts, b, sizeof b);
        zm_iso_time_format(te, c, sizeof c);
        fprintf(stderr, "zermelo %s: departure %s lies outside the forecast (%s to %s)\n", cmd, a,
                b, c);
        code = EXIT_RANGE;
        goto done;
    }
    /* Every point inside the forecast (it is read over the route's box with
     * a margin of at least 3 degrees, so a point outside it is outside the
     * file): at the departure time, no part of the sea state may be outside. */
    for (int k = 0; k < nw; k++) {
        zm_sample smp;
        zm_forecast_sample(fc, q.t_depart_s, *wlat[k], *wlon[k], &smp);
        if (smp.waves == ZM_SAMPLE_OUTSIDE || smp.wind == ZM_SAMPLE_OUTSIDE ||
            smp.current == ZM_SAMPLE_OUTSIDE) {
            char cover[200];
            forecast_cover(fc, 1, cover, sizeof cover);
            fprintf(stderr,
                    "zermelo %s: %s %.4f,%.4f lies outside the forecast, which around the route "
                    "covers %s\n",
                    cmd,
                    k == 0        ? "departure"
                    : k == nw - 1 ? "destination"
                                  : "a --via waypoint",
                    *wlat[k], *wlon[k], cover);
            code = EXIT_RANGE;
            goto done;
        }
    }
    /* A deadline must lie within the forecast: no route is planned past it. */
    if (eta > 0 && zm_forecast_time_range(fc, &ts, &te) == ZM_OK && eta > te) {
        char a[40], cover[200];
        zm_iso_time_format(eta, a, sizeof a);
        forecast_cover(fc, 0, cover, sizeof cover);
        fprintf(stderr,
                "zermelo %s: --eta %s lies after the forecast's end (it runs %s); give an "
                "arrival within it\n",
                cmd, a, cover);
        code = EXIT_RANGE;
        goto done;
    }
    if (!cli_get(o, n, "no-land")->count) {
        zm_landmask_opts lm;
        memset(&lm, 0, sizeof lm);
        lm.lat_min_deg = fo.region.lat_min_deg;
        lm.lat_max_deg = fo.region.lat_max_deg;
        lm.lon_min_deg = fo.region.lon_min_deg;
        lm.lon_max_deg = fo.region.lon_max_deg;
        lm.cell_deg = fmin(0.05, q.resolution_deg / 4);
        zm_warnings_clear(&warn);
        rc = zm_landmask_create(&land, &lm, &warn, &err);
        cli_print_warnings(cmd, &warn);
        if (rc) {
            code = cli_fail(cmd, rc, &err);
            goto done;
        }
        cfg.land = land;
        /* A departure, waypoint or destination on land, in a lake or too
         * near the coast is moved to the nearest navigable water up to
         * --snap-limit away; then every one must lie in the departure's sea. */
        double safety_m = cfg.coast_distance_m, snap_m = snap_nm * NM_M;
        double plat[ZM_ROUTE_MAX_VIA + 2], plon[ZM_ROUTE_MAX_VIA + 2];
        char what[ZM_ROUTE_MAX_VIA + 2][32];
        for (int k = 0; k < nw; k++) {
            snprintf(what[k], sizeof what[k], k == 0 ? "departure" : k == nw - 1 ? "destination"
                                                                                : "waypoint %d",
                     k);
            zm_geo_status gs = zm_landmask_classify(land, *wlat[k], *wlon[k], safety_m);
            if (gs != ZM_GEO_WATER) {
                static const char *const where[] = {"too near the coast", "on land", "in a lake",
                                                    "on an island in a lake",
                                                    "in a pond on such an island"};
                int lv = zm_landmask_level(land, *wlat[k], *wlon[k]);
                const char *is = gs == ZM_GEO_OUTSIDE ? "outside the land mask"
                                 : lv >= 1 && lv <= 4 ? where[lv]
                                 : gs == ZM_GEO_LAND  ? "on a coastline cell"
                                                      : where[0];
                double wl, wo, dm, search_m = fmax(snap_m, 200e3);
                rc = zm_landmask_nearest_water(land, *wlat[k], *wlon[k], safety_m, search_m, &wl,
                                               &wo, &dm, &err);
                if (rc == ZM_ERANGE) {
                    fprintf(stderr,
                            "zermelo %s: %s %.4f,%.4f is %s, with no navigable water (at least "
                            "%.1f nm from the coast) within %.0f nm\n",
                            cmd, what[k], *wlat[k], *wlon[k], is, safety_m / NM_M,
                            search_m / NM_M);
                    code = EXIT_RANGE;
                    goto done;
                }
                if (rc) {
                    code = cli_fail(cmd, rc, &err);
                    goto done;
                }
                if (dm > snap_m) {
                    fprintf(stderr,
                            "zermelo %s: %s %.4f,%.4f is %s: the nearest navigable water (at "
                            "least %.1f nm from the coast) is %.1f nm away at %.4f,%.4f, beyond "
                            "the snap limit of %.1f nm (--snap-limit NM moves it farther)\n",
                            cmd, what[k], *wlat[k], *wlon[k], is, safety_m / NM_M, dm / NM_M, wl,
                            wo, snap_nm);
                    code = EXIT_RANGE;
                    goto done;
                }
                fprintf(stderr,
                        "zermelo %s: warning: %s %.4f,%.4f is %s; moved %.1f nm to %.4f,%.4f\n",
                        cmd, what[k], *wlat[k], *wlon[k], is, dm / NM_M, wl, wo);
                *wlat[k] = wl;
                *wlon[k] = wo;
            }
            plat[k] = *wlat[k];
            plon[k] = *wlon[k];
        }
        bool joined[ZM_ROUTE_MAX_VIA + 2];
        if ((rc = zm_landmask_connected(land, safety_m, nw, plat, plon, joined, &err))) {
            code = cli_fail(cmd, rc, &err);
            goto done;
        }
        for (int k = 1; k < nw; k++)
            if (!joined[k]) {
                fprintf(stderr,
                        "zermelo %s: %s %.4f,%.4f lies in water not connected to the "
                        "departure's sea: no passage at least %.1f nm from the coast joins them "
                        "within %.1f..%.1f N, %.1f..%.1f E\n",
                        cmd, what[k], plat[k], plon[k], safety_m / NM_M, lm.lat_min_deg,
                        lm.lat_max_deg, lm.lon_min_deg, lm.lon_max_deg);
                code = EXIT_RANGE;
                goto done;
            }
    }
    if (cli_get(o, n, "bathymetry")->value) {
        double ukc = 2;
        if (cli_get(o, n, "ukc")->value &&
            (code = cli_number(cmd, "ukc", cli_get(o, n, "ukc")->value, &ukc)))
            goto done;
        if (!(ukc >= 0)) {
            fprintf(stderr, "zermelo %s: --ukc must be >= 0 m, got %g\n", cmd, ukc);
            code = EXIT_RANGE;
            goto done;
        }
        rc = zm_bathymetry_open(&bathy, cli_get(o, n, "bathymetry")->value, NULL,
                                fo.region.lat_min_deg, fo.region.lat_max_deg,
                                fo.region.lon_min_deg, fo.region.lon_max_deg, &err);
        if (rc) {
            code = cli_fail(cmd, rc, &err);
            goto done;
        }
        cfg.bathymetry = bathy;
        cfg.ukc_m = ukc;
    } else if (cli_get(o, n, "ukc")->value) {
        fprintf(stderr, "zermelo %s: --ukc needs --bathymetry FILE\n", cmd);
        code = EXIT_USAGE;
        goto done;
    }
    cfg.forecast = fc;
    cli_models models;
    cli_models_init(&models, cmd, cli_get(o, n, "no-cache")->count);
    cfg.build_models = cli_build_models;
    cfg.build_models_user = &models;
    if ((rc = zm_leg_evaluator_create(&cfg, &ev, &err))) {
        code = cli_fail(cmd, rc, &err);
        goto done;
    }
    cli_report_models(cmd, &models, cli_get(o, n, "stats")->count > 0);
    q.ev = ev;
    /* The earliest possible arrival: the shortest way through the waypoints
     * (geodesics) at the greatest speed over ground the evaluator allows
     * (zm_leg_evaluator_max_sog: 1.15 x the calm speed plus the strongest
     * current). If even that ends after the forecast, no route can arrive. */
    if (zm_forecast_time_range(fc, &ts, &te) == ZM_OK) {
        double dist_m = 0, vmax = zm_leg_evaluator_max_sog(ev);
        for (int w = 0; w + 1 < nw; w++) {
            double s12;
            if (zm_geo_inverse(*wlat[w], *wlon[w], *wlat[w + 1], *wlon[w + 1], &s12, NULL, NULL,
                               NULL) == ZM_OK)
                dist_m += s12;
        }
        if (vmax > 0 && q.t_depart_s + dist_m / vmax > te) {
            char a[40], cover[200];
            zm_iso_time_format(q.t_depart_s + dist_m / vmax, a, sizeof a);
            forecast_cover(fc, 0, cover, sizeof cover);
            fprintf(stderr,
                    "zermelo %s: no route can arrive within the forecast: the shortest way "
                    "through the waypoints, %.1f nm, at the greatest possible speed over ground "
                    "(%.1f kn) arrives at %s, after the forecast's end (it runs %s)\n",
                    cmd, dist_m / NM_M, vmax * KN_PER_MPS, a, cover);
            code = EXIT_RANGE;
            goto done;
        }
    }
    int quiet = cli_get(o, n, "quiet")->count || !isatty(STDERR_FILENO);
    if (!quiet) {
        if (isochrone)
            fprintf(stderr, "zermelo %s: searching by isochrones at %.2f deg...\n", cmd,
                    q.resolution_deg);
        q.progress = show_progress;
        q.progress_user = (void *)(uintptr_t)cmd;
    }
    if (compare) {
        code = compare_routes(cmd, &q, ship, cli_get(o, n, "eta")->value != NULL, eta,
                              cli_get(o, n, "json")->count > 0);
        progress_end();
        goto done;
    }
    zm_route_stats st;
    if (pareto) {
        code = pareto_front(cmd, &q, (int)npareto, cli_get(o, n, "json")->count > 0,
                            cli_get(o, n, "stats")->count > 0);
        progress_end();
        goto done;
    }
    zm_isochrone_opts iso;
    double setup_s = seconds_since(&t_start); /* forecast, coastline, response models */
    rc = fuel_objective ? zm_route_min_fuel(&q, eta, &best, &st, &err)
         : isochrone    ? zm_route_isochrone(&q, NULL, &iso, &best, &st, &err)
                        : zm_route_min_time(&q, &best, &st, &err);
    progress_end();
    if (rc) {
        code = cli_fail(cmd, rc, &err);
        goto done;
    }
    /* --refine: the grid route improved continuously, never made worse */
    zm_refine_stats rst;
    int refined = cli_get(o, n, "refine")->count > 0;
    if (refined) {
        zm_refine_opts ro;
        zm_refine_opts_init(&ro);
        ro.objective = fuel_objective ? ZM_REFINE_FUEL : ZM_REFINE_TIME;
        ro.eta_s = eta;
        if ((rc = zm_route_refine(ev, &ro, &best, &rst, &err))) {
            code = cli_fail(cmd, rc, &err);
            goto done;
        }
    }
    if (!quiet || cli_get(o, n, "stats")->count) {
        struct rusage ru;
        long peak_kb = getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
        if (isochrone)
            fprintf(cli_get(o, n, "stats")->count ? stdout : stderr,
                    "search: isochrones at %.2f deg: %d steps of %.2f h, %d sectors of %.2f deg, "
                    "headings every %.2f deg over +-%.0f deg, %ld points expanded, %ld legs "
                    "evaluated (%ld sub-steps by the full solver), %.2f s wall; peak memory "
                    "%.0f MB\n",
                    q.resolution_deg, st.nlat, iso.time_step_s / 3600, st.nlon,
                    iso.sector_rad * DEG_PER_RAD, iso.heading_step_rad * DEG_PER_RAD,
                    iso.heading_spread_rad * DEG_PER_RAD, st.expansions, st.edges_evaluated,
                    st.solver_fallbacks, st.wall_s, (double)peak_kb / 1024.0);
        else
        fprintf(cli_get(o, n, "stats")->count ? stdout : stderr,
                "search: %.2f deg grid %d x %d%s, %d searches, %ld nodes expanded, %ld edges "
                "evaluated (%ld sub-steps by the full solver; %ld more pruned by their bound, "
                "%ld given up part-way), %.2f s wall after %.2f s of set-up; peak memory "
                "%.0f MB\n",
                q.resolution_deg, st.nlat, st.nlon,
                st.corridor_nodes ? " (coarse pass, then a corridor)" : "", st.searches,
                st.expansions, st.edges_evaluated, st.solver_fallbacks, st.edges_pruned,
                st.edges_given_up, st.wall_s, setup_s, (double)peak_kb / 1024.0);
    }
    /* Baselines through the same waypoints: for minimum time at the same
     * setting; for minimum fuel at the constant setting that arrives by the
     * deadline (baseline_for). */
    char gc_why[ZM_ERROR_MSG_LEN], rl_why[ZM_ERROR_MSG_LEN];
    int have_gc = baseline_for(&q, ship, ZM_BASELINE_GREAT_CIRCLE,
                               fuel_objective ? eta : 0, &gc, gc_why, sizeof gc_why);
    int have_rl = baseline_for(&q, ship, ZM_BASELINE_RHUMB, fuel_objective ? eta : 0, &rl,
                               rl_why, sizeof rl_why);
    snprintf(best.ship, sizeof best.ship, "%s", ship->name);
    cli_warn_t1_from_hs(fc, &best.warnings);
    if (have_gc)
        cli_warn_t1_from_hs(fc, &gc.warnings);
    if (have_rl)
        cli_warn_t1_from_hs(fc, &rl.warnings);
    /* all the route files or none */
    if (out->count &&
        (rc = zm_write_routes(&best, (const char *const *)out->values, out->count, &err))) {
        code = cli_fail(cmd, rc, &err);
        goto done;
    }
    if (cli_get(o, n, "json")->count) {
        json_w j;
        json_begin(&j, stdout);
        json_obj(&j, NULL);
        json_voyage(&j, "route", &best, 1);
        if (refined) {
            json_obj(&j, "refinement");
            json_str(&j, "objective", fuel_objective ? "fuel_t" : "duration_h");
            json_num(&j, "before", fuel_objective ? rst.before / 1000 : rst.before / 3600, 4);
            json_num(&j, "after", fuel_objective ? rst.after / 1000 : rst.after / 3600, 4);
            json_bool(&j, "improved", rst.improved);
            json_int(&j, "turning_points", rst.turning_points);
            json_int(&j, "evaluations", rst.evaluations);
            json_num(&j, "wall_s", rst.wall_s, 3);
            json_obj_end(&j);
        }
        if (have_gc)
            json_voyage(&j, "great_circle", &gc, 0);
        else
            json_str(&j, "great_circle_blocked", gc_why);
        if (have_rl)
            json_voyage(&j, "rhumb_line", &rl, 0);
        else
            json_str(&j, "rhumb_line_blocked", rl_why);
        json_obj_end(&j);
        json_end(&j);
    } else {
        print_voyage(&best);
        for (int i = 0; i < best.warnings.count; i++)
            printf("  note: %s\n", best.warnings.text[i]);
        if (refined)
            printf("refinement: %s %.4f -> %.4f %s, %d evaluations, %.2f s\n",
                   fuel_objective ? "fuel" : "duration",
                   fuel_objective ? rst.before / 1000 : rst.before / 3600,
                   fuel_objective ? rst.after / 1000 : rst.after / 3600,
                   fuel_objective ? "t" : "h", rst.evaluations, rst.wall_s);
        const zm_voyage *bl[2] = {&gc, &rl};
        const int have_bl[2] = {have_gc, have_rl};
        const char *bl_why[2] = {gc_why, rl_why}, *bl_name[2] = {"great circle", "rhumb line"};
        for (int b = 0; b < 2; b++) {
            if (!have_bl[b]) {
                printf("%s: %s\n", bl_name[b], bl_why[b]);
                continue;
            }
            print_voyage(bl[b]);
            for (int i = 0; i < bl[b]->warnings.count; i++)
                printf("  note: %s\n", bl[b]->warnings.text[i]);
            if (fuel_objective)
                printf("fuel saved against the %s: %.2f t (%.1f %%)\n", bl_name[b],
                       cli_nz((bl[b]->fuel_kg - best.fuel_kg) / 1000, 2),
                       cli_nz(100 * (bl[b]->fuel_kg - best.fuel_kg) / bl[b]->fuel_kg, 1));
            else
                printf("time saved against the %s: %.2f h\n", bl_name[b],
                       cli_nz((bl[b]->t_arrive_s - best.t_arrive_s) / 3600, 2));
        }
    }
done:
    zm_voyage_free(&best);
    zm_voyage_free(&gc);
    zm_voyage_free(&rl);
    zm_leg_evaluator_destroy(ev);
    zm_landmask_destroy(land);
    zm_bathymetry_destroy(bathy);
    zm_forecast_destroy(fc);
    zm_ship_destroy(ship);
    return code;
}

int cmd_route(int argc, char **argv) { return route_main(argc, argv, 0); }

int cmd_compare(int argc, char **argv) { return route_main(argc, argv, 1); }
