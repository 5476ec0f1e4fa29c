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
#include "route_ensemble.h"
#include "route_enswin.h"
#include "time_option.h"

/* The forecast's gaps accepted with --partial-forecast (set once the
 * voyage's surroundings are open; they live as long), stated in every
 * voyage's warnings beside T1 derived from Hs. */
static const zm_coverage *accepted_gaps;

static void voyage_warnings(const zm_forecast *fc, zm_voyage *v)
{
    cli_warn_t1_from_hs(fc, &v->warnings);
    cli_warn_coverage(accepted_gaps, &v->warnings);
    cli_warn_engine_limit(v);
}

typedef struct route_opts route_opts;
/* ---- options ------------------------------------------------------------- */

static const cli_opt route_options[] = {{"ship", 1, 0, 0, {0}, 0},
                                        {"condition", 1, 0, 0, {0}, 0},
                                        {"forecast", 1, 1, 0, {0}, 0},
                                        {"from", 1, 0, 0, {0}, 0},
                                        {"to", 1, 0, 0, {0}, 0},
                                        {"depart", 1, 0, 0, {0}, 0},
                                        {"engine", 1, 0, 0, {0}, 0},
                                        {"resolution", 1, 0, 0, {0}, 0},
                                        {"neighbourhood", 1, 0, 0, {0}, 0},
                                        {"max-hs", 1, 0, 0, {0}, 0},
                                        {"max-wind", 1, 0, 0, {0}, 0},
                                        {"coast-distance", 1, 0, 0, {0}, 0},
                                        {"out", 1, 1, 0, {0}, 0},
                                        {"json", 0, 0, 0, {0}, 0},
                                        {"quiet", 0, 0, 0, {0}, 0},
                                        {"objective", 1, 0, 0, {0}, 0},
                                        {"no-land", 0, 0, 0, {0}, 0},
                                        {"no-seakeeping", 0, 0, 0, {0}, 0},
                                        {"criteria", 1, 0, 0, {0}, 0},
                                        {"var", 1, 1, 0, {0}, 0},
                                        {"vars", 1, 0, 0, {0}, 0},
                                        {"stats", 0, 0, 0, {0}, 0},
                                        {"bathymetry", 1, 0, 0, {0}, 0},
                                        {"ukc", 1, 0, 0, {0}, 0},
                                        {"eta", 1, 0, 0, {0}, 0},
                                        {"threads", 1, 0, 0, {0}, 0},
                                        {"via", 1, 1, 0, {0}, 0},
                                        {"pareto-points", 1, 0, 0, {0}, 0},
                                        {"max-wait", 1, 0, 0, {0}, 0},
                                        {"method", 1, 0, 0, {0}, 0},
                                        {"refine", 0, 0, 0, {0}, 0},
                                        {"no-polish", 0, 0, 0, {0}, 0},
                                        {"no-cache", 0, 0, 0, {0}, 0},
                                        {"snap-limit", 1, 0, 0, {0}, 0},
                                        {"report", 1, 0, 0, {0}, 0},
                                        {"report-step", 1, 0, 0, {0}, 0},
                                        {"depart-window", 1, 0, 0, {0}, 0},
                                        {"depart-step", 1, 0, 0, {0}, 0},
                                        {"window-objective", 1, 0, 0, {0}, 0},
                                        CLI_PARTIAL_OPT,
                                        CLI_T1_FROM_HS_OPT,
                                        CLI_ENSEMBLE_OPTS};
enum { NROUTE_OPTS = (int)(sizeof route_options / sizeof route_options[0]) };

/* What route and compare were asked: the options as given, and read. */
struct route_opts {
    const char *cmd;
    int compare;
    cli_opt o[NROUTE_OPTS];
    int fuel_objective, pareto, isochrone;
    double npareto;
    double eta;         /* the deadline (fuel) or the common arrival (compare, --eta); 0: none */
    zm_route_request q; /* positions, waypoints and the search's settings (ev: later) */
    double max_hs, max_wind, coast_nm, snap_nm, ukc;
    cli_opt *out;
    cli_window win;     /* --depart-window (route_window.c) */
    const char *report; /* --report FILE.html, or NULL */
    double report_step_s;
    int condition, criteria_set; /* the ship's loading condition, the criteria (leg_setup) */
    int argc;                    /* the command line, for the report's footer */
    char **argv;
    /* the forecast files and --var names as opened (setup_voyage), kept
     * for the report's maps, which read the files again without the corridor */
    cli_files files;
    zm_var_override ov[16];
    int nov;
};

static cli_opt *opt(route_opts *ro, const char *name)
{
    return cli_get(ro->o, NROUTE_OPTS, name);
}
static int given(route_opts *ro, const char *name)
{
    return opt(ro, name)->count > 0;
}

/* The voyage report (--report), after the run: the routes drawn and
 * tabulated, the blocked ones with their reasons, the savings as facts and
 * the --json document (defined below, after the options). */
static int route_report(route_opts *ro, const zm_ship *ship, const zm_voyage *const *v, int nv,
                        const zm_report_blocked *blocked, int nblocked, const zm_report_fact *facts,
                        int nfacts, const char *json);
static const cli_report_opts *report_opts(route_opts *ro);

static int parse_pos(const char *cmd, const char *opt, const char *text, double *lat, double *lon)
{
    int rc = cli_pair(cmd, opt, text, lat, lon);
    if (rc)
        return rc;
    if (fabs(*lat) > 85 || fabs(*lon) > 360) {
        fprintf(stderr,
                "zermelo %s: --%s %s: latitude must lie within 85 S-85 N, longitude "
                "within -360..360\n",
                cmd, opt, text);
        return EXIT_RANGE;
    }
    return EXIT_OK;
}

static void print_voyage(const zm_voyage *v)
{
    char a[40], b[40];
    zm_iso_time_format(v->t_depart_s, a, sizeof a);
    zm_iso_time_format(v->t_arrive_s, b, sizeof b);
    printf("%-14s %8.1f nm %8.2f h  %s -> %s  fuel %7.2f t  CO2 %7.2f t  max Hs %5.2f m  "
           "max wind %5.1f m/s",
           v->name, v->distance_m / ZM_NMILE_M, (v->t_arrive_s - v->t_depart_s) / 3600, a, b,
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
        if (zm_route_baseline(q, kind, 0, 10 * ZM_NMILE_M, v, &e) == ZM_OK)
            return 1;
        snprintf(why, nwhy, "%s", e.msg);
        return 0;
    }
    zm_engine_setting at;
    int fitted;
    if (zm_route_baseline_by(q, kind, eta, 10 * ZM_NMILE_M, v, &at, &fitted, &e) != ZM_OK) {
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

/* The names of compare's routes, in its JSON order. */
#define COMPARE_NROUTES 5
static const char *const compare_names[COMPARE_NROUTES] = {
    "great circle", "minimum time", "minimum fuel", "great circle, same arrival", "rhumb line"};

/* compare's --out PATH for one route: the route's name in lower case, its
 * other characters as '-' (runs as one), before the extension:
 * voyage.geojson -> voyage-minimum-time.geojson. 0, or -1 if too long. */
static int compare_out_path(const char *path, const char *name, char *buf, size_t len)
{
    char slug[64];
    size_t n = 0;
    for (const char *c = name; *c && n + 1 < sizeof slug; c++) {
        if ((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9'))
            slug[n++] = *c;
        else if (*c >= 'A' && *c <= 'Z')
            slug[n++] = (char)(*c - 'A' + 'a');
        else if (n > 0 && slug[n - 1] != '-')
            slug[n++] = '-';
    }
    while (n > 0 && slug[n - 1] == '-')
        n--;
    slug[n] = 0;
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    if (!dot || (slash && dot < slash))
        dot = path + strlen(path);
    int w = snprintf(buf, len, "%.*s-%s%s", (int)(dot - path), path, slug, dot);
    return w < 0 || (size_t)w >= len ? -1 : 0;
}

/* compare --out: each route sailed to each --out path with its name
 * (compare_out_path), one route's files at a time, all or none of them
 * (zm_write_routes); the files written listed on stderr unless quiet. */
static int compare_write_routes(route_opts *ro, const zm_voyage *v, const int *have)
{
    const cli_opt *out = ro->out;
    char(*paths)[4200] = calloc(16, sizeof *paths);
    const char *pp[16];
    if (!paths) {
        fprintf(stderr, "zermelo %s: out of memory\n", ro->cmd);
        return EXIT_INTERNAL;
    }
    int code = EXIT_OK;
    for (int k = 0; k < COMPARE_NROUTES && !code; k++) {
        if (!have[k])
            continue;
        for (int i = 0; i < out->count; i++) {
            compare_out_path(out->values[i], compare_names[k], paths[i], sizeof paths[i]);
            pp[i] = paths[i];
        }
        zm_error err = {0};
        int rc = zm_write_routes(&v[k], pp, out->count, &err);
        if (rc) {
            code = cli_fail(ro->cmd, rc, &err);
            break;
        }
        for (int i = 0; !given(ro, "quiet") && i < out->count; i++)
            fprintf(stderr, "zermelo %s: %s written to %s\n", ro->cmd, compare_names[k], pp[i]);
    }
    free(paths);
    return code;
}

/* compare's --json document. */
static void json_compare(FILE *f, double eta, const zm_voyage *v, const int *have,
                         char (*why)[ZM_ERROR_MSG_LEN], const char *const *names)
{
    enum { NR = 5 };
    json_w j;
    json_begin(&j, f);
    json_obj(&j, NULL);
    char t[40];
    zm_iso_time_format(eta, t, sizeof t);
    json_str(&j, "common_arrival", t);
    json_arr(&j, "routes");
    for (int k = 0; k < NR; k++) {
        if (have[k]) {
            cli_json_voyage(&j, NULL, &v[k], 0);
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
        json_num(&j, "time_h_min_time_vs_great_circle", (v[0].t_arrive_s - v[1].t_arrive_s) / 3600,
                 3);
    if (have[4])
        json_num(&j, "time_h_min_time_vs_rhumb_line", (v[4].t_arrive_s - v[1].t_arrive_s) / 3600,
                 3);
    if (have[2] && have[3])
        json_num(&j, "fuel_t_min_fuel_vs_great_circle_same_arrival",
                 (v[3].fuel_kg - v[2].fuel_kg) / 1000, 3);
    if (have[1] && have[2])
        json_num(&j, "fuel_t_min_fuel_vs_min_time", (v[1].fuel_kg - v[2].fuel_kg) / 1000, 3);
    json_obj_end(&j);
    json_obj_end(&j);
    json_end(&j);
}

/* compare's text on stdout. */
static void print_compare(double eta, const zm_voyage *v, const int *have,
                          char (*why)[ZM_ERROR_MSG_LEN], const char *const *names)
{
    enum { NR = 5 };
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

/* compare's report: the routes sailed in the JSON's order, the blocked
 * ones, the savings under their JSON keys. */
static int compare_report(route_opts *ro, const zm_ship *ship, const zm_voyage *v, const int *have,
                          char (*why)[ZM_ERROR_MSG_LEN], const char *const *names, const char *json)
{
    enum { NR = 5 };
    const zm_voyage *vs[NR];
    zm_report_blocked bl[NR];
    zm_report_fact f[4];
    int nv = 0, nb = 0, nf = 0;
    for (int k = 0; k < NR; k++) {
        if (have[k])
            vs[nv++] = &v[k];
        else
            bl[nb++] = (zm_report_blocked){names[k], why[k]};
    }
    if (have[0])
        f[nf++] = (zm_report_fact){"minimum time saves against the great circle",
                                   (v[0].t_arrive_s - v[1].t_arrive_s) / 3600, "h", 3,
                                   "time_h_min_time_vs_great_circle"};
    if (have[4])
        f[nf++] = (zm_report_fact){"minimum time saves against the rhumb line",
                                   (v[4].t_arrive_s - v[1].t_arrive_s) / 3600, "h", 3,
                                   "time_h_min_time_vs_rhumb_line"};
    if (have[2] && have[3])
        f[nf++] = (zm_report_fact){"minimum fuel saves against the great circle arriving by the "
                                   "same time",
                                   (v[3].fuel_kg - v[2].fuel_kg) / 1000, "t", 3,
                                   "fuel_t_min_fuel_vs_great_circle_same_arrival"};
    if (have[1] && have[2])
        f[nf++] = (zm_report_fact){"minimum fuel saves against the minimum-time route",
                                   (v[1].fuel_kg - v[2].fuel_kg) / 1000, "t", 3,
                                   "fuel_t_min_fuel_vs_min_time"};
    for (int k = 0; k < nf; k++)
        f[k].value = cli_nz(f[k].value, f[k].decimals);
    return route_report(ro, ship, vs, nv, bl, nb, f, nf, json);
}

/* zermelo compare: great circle, minimum time and minimum fuel at the same
 * arrival time, side by side, with savings against the great circle. */
static int compare_routes(route_opts *ro, const zm_ship *ship)
{
    enum { NR = 5 };
    const char *cmd = ro->cmd;
    const zm_route_request *q = &ro->q;
    int have_eta = opt(ro, "eta")->value != NULL, json = given(ro, "json");
    double eta = ro->eta;
    zm_voyage v[NR];
    int have[NR] = {0, 0, 0, 0, 0};
    char why[NR][ZM_ERROR_MSG_LEN];
    memset(v, 0, sizeof v);
    memset(why, 0, sizeof why);
    zm_error err = {0};
    zm_route_stats st;
    /* 0: great circle at the setting; 4: rhumb line at the setting; 1: minimum time */
    have[0] = baseline_for(q, ship, ZM_BASELINE_GREAT_CIRCLE, 0, &v[0], why[0], sizeof why[0]);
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
    have[3] = baseline_for(q, ship, ZM_BASELINE_GREAT_CIRCLE, eta, &v[3], why[3], sizeof why[3]);
    snprintf(v[3].name, sizeof v[3].name, "great circle, same arrival");
    const char *const *names = compare_names;
    for (int k = 0; k < NR; k++)
        if (have[k])
            voyage_warnings(zm_leg_evaluator_config(q->ev)->forecast, &v[k]);
    /* the JSON document once, into memory: on stdout with --json, in the
     * report with --report */
    char *doc = NULL;
    size_t ndoc = 0;
    int code = ro->out->count ? compare_write_routes(ro, v, have) : EXIT_OK;
    if (!code && (json || ro->report)) {
        FILE *m = open_memstream(&doc, &ndoc);
        if (!m) {
            fprintf(stderr, "zermelo %s: out of memory\n", cmd);
            code = EXIT_INTERNAL;
        } else {
            json_compare(m, eta, v, have, why, names);
            fclose(m);
        }
    }
    if (!code && json)
        fputs(doc, stdout);
    else if (!code)
        print_compare(eta, v, have, why, names);
    if (!code && ro->report) {
        fflush(stdout);
        code = compare_report(ro, ship, v, have, why, names, doc);
    }
    free(doc);
    for (int k = 0; k < NR; k++)
        if (have[k])
            zm_voyage_free(&v[k]);
    return code;
}

/* The progress line on a terminal: rewritten in place, ended by
 * progress_end. */
static int progress_shown;

static void show_progress(void *user, const char *what, double fraction)
{
    fprintf(stderr, "\r\033[Kzermelo %s: searching a %s: %3.0f %% of the distance",
            (const char *)user, what, 100 * fraction);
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
        voyage_warnings(zm_leg_evaluator_config(q->ev)->forecast, &v[k]);
    if (stats)
        printf("search: %.2f deg grid %d x %d, %d searches, %ld nodes expanded, %ld edges "
               "evaluated, %.2f s wall\n",
               q->resolution_deg, st.nlat, st.nlon, st.searches, st.expansions, st.edges_evaluated,
               st.wall_s);
    if (json) {
        json_w j;
        json_begin(&j, stdout);
        json_obj(&j, NULL);
        json_arr(&j, "pareto");
        for (int k = 0; k < nv; k++)
            cli_json_voyage(&j, NULL, &v[k], 0);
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

static double seconds_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

/* Option NAME's number into *v where given. */
static int number(route_opts *ro, const char *name, double *v)
{
    const char *t = opt(ro, name)->value;
    return t ? cli_number(ro->cmd, name, t, v) : EXIT_OK;
}

static void print_help(int compare)
{
    if (compare) {
        printf(
            "usage: zermelo compare --ship FILE [--condition NAME] --forecast F [...]\n"
            "         --from LAT,LON --to LAT,LON --depart ISO-TIME [--eta ISO-TIME]\n"
            "         [the other options of zermelo route] [--json]\n"
            "The great circle at the engine setting, the minimum-time route, and the\n"
            "minimum-fuel route arriving by the same time as the great circle (or --eta),\n"
            "with the great circle at the constant setting that arrives by then as the\n"
            "fuel baseline, side by side with the savings. JSON key 'routes': a list of\n"
            "summaries, each with 'name'. --report FILE.html: the voyage report of the routes\n"
            "(zermelo route --help), the savings under their JSON keys.\n"
            "--out FILE.csv|.geojson|.gpx|.rtz (repeatable): each route sailed to its own file,\n"
            "its name before the extension (voyage.geojson -> voyage-minimum-time.geojson,\n"
            "voyage-minimum-fuel.geojson, voyage-great-circle.geojson,\n"
            "voyage-great-circle-same-arrival.geojson, voyage-rhumb-line.geojson; a blocked\n"
            "route none), each route's files all or none, listed on stderr; the paths are\n"
            "checked before the search. zermelo plot --route draws them.\n" CLI_FORECAST_FILES_HELP
                CLI_PARTIAL_HELP CLI_T1_FROM_HS_HELP);
        return;
    }
    printf("usage: zermelo route --ship FILE [--condition NAME] --forecast F [--forecast F2 ...]\n"
           "         --from LAT,LON --to LAT,LON --depart ISO-TIME [--engine SETTING]\n"
           "         [--objective time | --objective fuel --eta ISO-TIME |\n"
           "          --objective pareto [--pareto-points N]] [--via LAT,LON ...]\n"
           "         [--resolution DEG] [--neighbourhood 16|32]\n"
           "         [--max-hs M] [--max-wind MPS] [--coast-distance NM] [--no-land]\n"
           "         [--no-seakeeping] [--criteria merchant|naval|fast] [--var ROLE=NAME ...]\n"
           "         [--vars FILE] [--stats]\n"
           "         [--bathymetry FILE.nc [--ukc M]] [--method graph|isochrone] [--refine]\n"
           "         [--no-polish]\n"
           "         [--max-wait H] [--out FILE.csv|.geojson|.gpx|.rtz ...] [--json] [--quiet]\n"
           "         [--threads N] [--no-cache] [--snap-limit NM] [--t1-from-hs]\n"
           "         [--partial-forecast] [--report FILE.html [--report-step H]]\n"
           "         [--depart-window START/END [--depart-step 6h]\n"
           "          [--window-objective arrival|duration|fuel|risk]]\n"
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
           "--engine speed=Vkn: the ship holds V knots through the water (voluntary speed\n"
           "reduction at 80, 60, 45, 30 %% of it), where the engine allows; where V needs more\n"
           "than its maximum continuous power the leg is sailed at that power and says so.\n"
           "--depart-window START/END (in place of --depart): the route planned at each\n"
           "departure from START to END every --depart-step (default 6h; m, h, d), in parallel\n"
           "on --threads, with the arrival, duration, fuel, max Hs and wind, seakeeping warnings\n"
           "and reduced legs of each, and the departure recommended by --window-objective:\n"
           "arrival (default: the earliest), duration (the shortest passage), fuel (with\n"
           "--objective fuel: the least fuel arriving by --eta) or risk (the fewest legs with a\n"
           "seakeeping warning, then the lowest max Hs met, then the earliest arrival). JSON key\n"
           "'departures', and 'route' for the recommended one, which --out writes.\n"
           "With --ensemble, the ensemble plan at each departure: the departure whose chosen\n"
           "route has the least --risk measure of the arrival (risk, the default), of the\n"
           "duration (duration) or the earliest P50 arrival (arrival), among those within\n"
           "--max-exceedance-probability; --report draws the ensemble at each departure.\n"
           "Minimum-time route at the engine setting (default: the ship's service rating)\n"
           "through the forecast, avoiding land (GSHHG) with a safety distance (default\n"
           "2 nm), on a grid of RESOLUTION degrees (default 0.25) with 32 directions, and the\n"
           "great-circle baseline at the same setting. Legs where a seakeeping criterion of\n"
           "the ship's set (--criteria: a NORDFORSK set instead) would be beyond its limit are "
           "retried at 80, 60, 45 and 30 %% of\n"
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
           "'refinement').\n"
           "--no-polish: the route as the grid search or the isochrones found it, without\n"
           "the dynamic programme in a corridor around it that refines it (to study a "
           "search).\n"
           "--report FILE.html: one self-contained HTML file (no network needed to open it): the\n"
           "summary with the savings, maps of the routes over the forecast every --report-step\n"
           "hours (default 12, at most 40 frames) with a time control, plots along the routes\n"
           "(weather met, speeds, power and rpm, fuel, seakeeping), the legs, the warnings, the\n"
           "blocked baselines and the --json document. Its directory is checked before the\n"
           "search (exit 3 as for --out); written atomically. zermelo plot redraws from "
           "files.\n" CLI_ENSEMBLE_HELP CLI_FORECAST_FILES_HELP CLI_PARTIAL_HELP
               CLI_T1_FROM_HS_HELP);
}

/* --objective, --pareto-points, --method and --eta, which go together. */
static int parse_objective(route_opts *ro)
{
    const char *cmd = ro->cmd;
    cli_opt *obj = opt(ro, "objective");
    int rc, compare = ro->compare;
    ro->fuel_objective = obj->value && strcmp(obj->value, "fuel") == 0;
    ro->pareto = obj->value && strcmp(obj->value, "pareto") == 0;
    if (obj->value && !ro->fuel_objective && !ro->pareto && strcmp(obj->value, "time") != 0) {
        fprintf(stderr, "zermelo %s: --objective must be 'time', 'fuel' or 'pareto', got '%s'\n",
                cmd, obj->value);
        return EXIT_USAGE;
    }
    ro->npareto = 6;
    if ((rc = number(ro, "pareto-points", &ro->npareto)))
        return rc;
    if (!(ro->npareto >= 2 && ro->npareto <= 64 && ro->npareto == floor(ro->npareto))) {
        fprintf(stderr, "zermelo %s: --pareto-points must be a whole number 2-64\n", cmd);
        return EXIT_USAGE;
    }
    if (ro->pareto && (compare || given(ro, "out") || given(ro, "report"))) {
        fprintf(stderr,
                "zermelo %s: --objective pareto gives several routes: it takes neither "
                "--out, --report nor compare\n",
                cmd);
        return EXIT_USAGE;
    }
    const char *method = opt(ro, "method")->value;
    ro->isochrone = method && strcmp(method, "isochrone") == 0;
    if (method && !ro->isochrone && strcmp(method, "graph") != 0) {
        fprintf(stderr, "zermelo %s: --method must be 'graph' or 'isochrone', got '%s'\n", cmd,
                method);
        return EXIT_USAGE;
    }
    if (ro->isochrone && (ro->fuel_objective || ro->pareto || compare)) {
        fprintf(stderr,
                "zermelo %s: --method isochrone plans minimum time only (route "
                "--objective time); minimum fuel, the Pareto front and compare use the "
                "grid search\n",
                cmd);
        return EXIT_USAGE;
    }
    const char *eta = opt(ro, "eta")->value;
    if (!compare && ro->fuel_objective != (eta != NULL)) {
        fprintf(stderr, "zermelo %s: --objective fuel and --eta ISO-TIME go together\n", cmd);
        return EXIT_USAGE;
    }
    if ((ro->fuel_objective || compare) && eta && (rc = cli_time(cmd, "eta", eta, &ro->eta)))
        return rc;
    return EXIT_OK;
}

/* --from, --to, --depart and --via. */
static int parse_voyage(route_opts *ro)
{
    const char *cmd = ro->cmd, *need[] = {"forecast", "from", "to", "depart"};
    zm_route_request *q = &ro->q;
    int rc;
    if ((rc = cli_window_parse(cmd, opt(ro, "depart-window")->value, opt(ro, "depart-step")->value,
                               opt(ro, "window-objective")->value, ro->fuel_objective, &ro->win)))
        return rc;
    if (ro->win.on && (ro->compare || ro->pareto || ro->isochrone || given(ro, "depart"))) {
        fprintf(stderr,
                "zermelo %s: --depart-window plans route --objective time or fuel by the "
                "grid search, in place of --depart\n",
                cmd);
        return EXIT_USAGE;
    }
    for (int i = 0; i < (ro->win.on ? 3 : 4); i++)
        if (!opt(ro, need[i])->value) {
            fprintf(stderr, "zermelo %s: --%s is required\n", cmd, need[i]);
            return EXIT_USAGE;
        }
    if ((rc = parse_pos(cmd, "from", opt(ro, "from")->value, &q->lat_from_deg, &q->lon_from_deg)) ||
        (rc = parse_pos(cmd, "to", opt(ro, "to")->value, &q->lat_to_deg, &q->lon_to_deg)))
        return rc;
    if (ro->win.on)
        q->t_depart_s = ro->win.first_s;
    else if ((rc = cli_time(cmd, "depart", opt(ro, "depart")->value, &q->t_depart_s)))
        return rc;
    cli_opt *via = opt(ro, "via");
    if (via->count > ZM_ROUTE_MAX_VIA) {
        fprintf(stderr, "zermelo %s: at most %d --via waypoints, got %d\n", cmd, ZM_ROUTE_MAX_VIA,
                via->count);
        return EXIT_USAGE;
    }
    for (int k = 0; k < via->count; k++)
        if ((rc = parse_pos(cmd, "via", via->values[k], &q->via_lat_deg[k], &q->via_lon_deg[k])))
            return rc;
    q->nvia = via->count;
    return EXIT_OK;
}

/* The grid, the operator's limits and the coast distance. */
static int parse_grid_and_limits(route_opts *ro)
{
    const char *cmd = ro->cmd;
    zm_route_request *q = &ro->q;
    int rc;
    q->resolution_deg = 0.25;
    if ((rc = number(ro, "resolution", &q->resolution_deg)))
        return rc;
    double nb = 32;
    ro->coast_nm = 2;
    if ((rc = number(ro, "neighbourhood", &nb)) || (rc = number(ro, "max-hs", &ro->max_hs)) ||
        (rc = number(ro, "max-wind", &ro->max_wind)) ||
        (rc = number(ro, "coast-distance", &ro->coast_nm)))
        return rc;
    if (nb != 16 && nb != 32) {
        fprintf(stderr, "zermelo %s: --neighbourhood must be 16 or 32\n", cmd);
        return EXIT_USAGE;
    }
    /* Limits as given: no value means "no limit" (0 is not a way to say it),
     * so that a mistyped limit is never taken as none. */
    if (!(q->resolution_deg > 0.005 && q->resolution_deg <= 5)) {
        fprintf(stderr, "zermelo %s: option '--resolution': must lie in (0.005, 5] deg, got %g\n",
                cmd, q->resolution_deg);
        return EXIT_USAGE;
    }
    if (given(ro, "max-hs") && !(ro->max_hs > 0)) {
        fprintf(stderr,
                "zermelo %s: option '--max-hs': must be above 0 m, got %g (leave the option out "
                "for no limit)\n",
                cmd, ro->max_hs);
        return EXIT_USAGE;
    }
    if (given(ro, "max-wind") && !(ro->max_wind > 0)) {
        fprintf(stderr,
                "zermelo %s: option '--max-wind': must be above 0 m/s, got %g (leave the option "
                "out for no limit)\n",
                cmd, ro->max_wind);
        return EXIT_USAGE;
    }
    if (!(ro->coast_nm >= 0 && ro->coast_nm <= 100)) {
        fprintf(stderr, "zermelo %s: option '--coast-distance': must lie in 0-100 nm, got %g\n",
                cmd, ro->coast_nm);
        return EXIT_USAGE;
    }
    q->neighbourhood = (int)nb;
    return EXIT_OK;
}

/* --threads, --max-wait, --snap-limit, --ukc and the --out paths. */
static int parse_run(route_opts *ro)
{
    const char *cmd = ro->cmd;
    int rc;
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
    if ((rc = number(ro, "threads", &nthreads)))
        return rc;
    if (!(nthreads >= 1 && nthreads <= ZM_SEARCH_MAX_THREADS && nthreads == floor(nthreads))) {
        fprintf(stderr, "zermelo %s: --threads must be a whole number 1-%d\n", cmd,
                ZM_SEARCH_MAX_THREADS);
        return EXIT_USAGE;
    }
    ro->q.threads = (int)nthreads;
    /* --refine makes the settings of minimum fuel's legs continuous itself:
     * it needs the evaluator's discrete settings to start from */
    ro->q.discrete_settings = given(ro, "refine");
    ro->q.raw_search = given(ro, "no-polish");
    double max_wait_h = 24;
    if ((rc = number(ro, "max-wait", &max_wait_h)))
        return rc;
    if (!(max_wait_h >= 0 && max_wait_h <= 240)) {
        fprintf(stderr, "zermelo %s: --max-wait must lie in 0-240 h, got %g\n", cmd, max_wait_h);
        return EXIT_RANGE;
    }
    ro->q.max_wait_s = max_wait_h * 3600;
    /* how far a point on land, in a lake or too near the coast may be moved
     * to navigable water */
    ro->snap_nm = 5;
    if ((rc = number(ro, "snap-limit", &ro->snap_nm)))
        return rc;
    if (!(ro->snap_nm >= 0 && ro->snap_nm <= 500)) {
        fprintf(stderr, "zermelo %s: --snap-limit must lie in 0-500 nm, got %g\n", cmd,
                ro->snap_nm);
        return EXIT_RANGE;
    }
    if (given(ro, "bathymetry")) {
        ro->ukc = 2;
        if ((rc = number(ro, "ukc", &ro->ukc)))
            return rc;
        if (!(ro->ukc >= 0)) {
            fprintf(stderr, "zermelo %s: --ukc must be >= 0 m, got %g\n", cmd, ro->ukc);
            return EXIT_RANGE;
        }
    } else if (given(ro, "ukc")) {
        fprintf(stderr, "zermelo %s: --ukc needs --bathymetry FILE\n", cmd);
        return EXIT_USAGE;
    }
    /* Output paths (format, directory) are checked before any work is done. */
    ro->report = opt(ro, "report")->value;
    if (ro->report && (rc = cli_report_check(cmd, "report", ro->report)))
        return rc;
    if ((rc = cli_report_step(cmd, opt(ro, "report-step")->value, &ro->report_step_s)))
        return rc;
    ro->out = opt(ro, "out");
    for (int i = 0; i < ro->out->count; i++) {
        zm_error perr = {0};
        if ((rc = zm_route_check_path(ro->out->values[i], &perr))) {
            fprintf(stderr, "zermelo %s: --out %s\n", cmd, perr.msg);
            return rc == ZM_EINVAL ? EXIT_USAGE : EXIT_INPUT;
        }
        /* compare: each route's own file beside it (compare_out_path) */
        for (int k = 0; ro->compare && k < COMPARE_NROUTES; k++) {
            char p[4200];
            if (compare_out_path(ro->out->values[i], compare_names[k], p, sizeof p)) {
                fprintf(stderr, "zermelo %s: --out %.200s...: path too long\n", cmd,
                        ro->out->values[i]);
                return EXIT_USAGE;
            }
            if ((rc = zm_route_check_path(p, &perr))) {
                fprintf(stderr, "zermelo %s: --out %s\n", cmd, perr.msg);
                return rc == ZM_EINVAL ? EXIT_USAGE : EXIT_INPUT;
            }
        }
    }
    return EXIT_OK;
}

/* The options of route (compare) into ro; *help when --help was answered. */
static int parse_route_opts(int argc, char **argv, int compare, route_opts *ro, int *help)
{
    memset(ro, 0, sizeof *ro);
    ro->cmd = compare ? "compare" : "route";
    ro->argc = argc;
    ro->argv = argv;
    ro->compare = compare;
    memcpy(ro->o, route_options, sizeof ro->o);
    int rc = cli_parse(ro->cmd, argc, argv, ro->o, NROUTE_OPTS, help);
    if (rc)
        return rc;
    if (*help) {
        print_help(compare);
        return EXIT_OK;
    }
    if ((rc = parse_objective(ro)) || (rc = parse_voyage(ro)) || (rc = parse_grid_and_limits(ro)) ||
        (rc = parse_run(ro)))
        return rc;
    return EXIT_OK;
}

/* ---- set-up -------------------------------------------------------------- */

/* The ship and the leg evaluator's configuration: its settings (the
 * --engine setting and the voluntary speed reductions below it), limits
 * and seakeeping criteria. On failure *ship is NULL. */
static int leg_setup(route_opts *ro, zm_ship **ship, zm_leg_config *cfg)
{
    const char *cmd = ro->cmd, *engine = opt(ro, "engine")->value;
    int ci, rc;
    if ((rc = cli_load_ship(cmd, opt(ro, "ship")->value, opt(ro, "condition")->value, ship, &ci)))
        return rc;
    memset(cfg, 0, sizeof *cfg);
    cfg->ship = *ship;
    cfg->condition = ci;
    cfg->nsettings = 1;
    if (engine)
        rc = cli_engine_setting(cmd, engine, *ship, &cfg->settings[0]);
    else
        cfg->settings[0] = zm_speed_default_setting(*ship);
    if (!rc && engine) { /* the router keeps to the continuous range */
        char what[160];
        snprintf(what, sizeof what, "--engine '%s'", engine);
        rc = cli_check_setting(cmd, what, *ship, &cfg->settings[0]);
    }
    zm_criteria_set set;
    zm_error cerr = {0};
    if (!rc && opt(ro, "criteria")->value &&
        zm_criteria_set_parse(opt(ro, "criteria")->value, &set, &cerr)) {
        fprintf(stderr, "zermelo %s: --criteria: %s\n", cmd, cerr.msg);
        rc = EXIT_USAGE;
    }
    if (rc) {
        zm_ship_destroy(*ship);
        *ship = NULL;
        return rc;
    }
    /* Voluntary speed reduction: the same mode at lower values. */
    zm_engine_setting base = cfg->settings[0];
    cfg->nsettings = zm_leg_reduced_settings(&base, cfg->settings);
    cfg->seakeeping = !given(ro, "no-seakeeping");
    cfg->block_unsettled = 1; /* the planner's policy (leg.h); the audit leaves it 0 */
    if (opt(ro, "criteria")->value)
        cfg->criteria_set = 1 + (int)set;
    ro->condition = ci;
    ro->criteria_set = cfg->criteria_set;
    cfg->max_hs_m = ro->max_hs;
    cfg->max_wind_mps = ro->max_wind;
    cfg->coast_distance_m = ro->coast_nm * ZM_NMILE_M;
    cfg->substep_m = 10 * ZM_NMILE_M;
    cfg->ukc_m = ro->ukc;
    return EXIT_OK;
}

/* What zm_surroundings_open did, on stderr in the order it happened (the
 * forecast's warnings, the --t1-from-hs note, the land mask's warnings and
 * the points moved, the models' cache); then its failure, if any, worded
 * with the options. Returns the exit code. */
static int report_setup(route_opts *ro, const zm_surroundings *s, int rc, const zm_error *err)
{
    const char *cmd = ro->cmd;
    cli_print_warnings(cmd, &s->forecast_warnings);
    if (s->forecast)
        cli_t1_from_hs_note(cmd, s->forecast, given(ro, "t1-from-hs"));
    cli_print_warnings(cmd, &s->land_warnings);
    for (int k = 0; k < s->npoints; k++) {
        const zm_setup_point *p = &s->point[k];
        if (p->moved)
            fprintf(stderr, "zermelo %s: warning: %s %.4f,%.4f is %s; moved %.1f nm to %.4f,%.4f\n",
                    cmd, p->name, p->given_lat_deg, p->given_lon_deg, p->where,
                    p->moved_m / ZM_NMILE_M, p->lat_deg, p->lon_deg);
    }
    if (s->ev)
        cli_report_models(cmd, &s->models, given(ro, "stats"));
    if (!rc)
        return EXIT_OK;
    char a[40], cover[200];
    switch (s->fault) {
    case ZM_SETUP_NO_WAVE_PERIOD: return cli_need_wave_period(cmd, s->forecast);
    case ZM_SETUP_POINT_OUTSIDE:
        zm_surroundings_cover(s->forecast, 1, cover, sizeof cover);
        fprintf(stderr,
                "zermelo %s: %s %.4f,%.4f lies outside the forecast, which around the route "
                "covers %s\n",
                cmd,
                s->fault_point == 0                ? "departure"
                : s->fault_point == s->npoints - 1 ? "destination"
                                                   : "a --via waypoint",
                s->point[s->fault_point].given_lat_deg, s->point[s->fault_point].given_lon_deg,
                cover);
        return EXIT_RANGE;
    case ZM_SETUP_DEADLINE_AFTER_END:
        zm_iso_time_format(ro->eta, a, sizeof a);
        zm_surroundings_cover(s->forecast, 0, cover, sizeof cover);
        fprintf(stderr,
                "zermelo %s: --eta %s lies after the forecast's end (it runs %s); give an "
                "arrival within it\n",
                cmd, a, cover);
        return EXIT_RANGE;
    case ZM_SETUP_SNAP_TOO_FAR:
        fprintf(stderr, "zermelo %s: %s (--snap-limit NM moves it farther)\n", cmd, err->msg);
        return EXIT_RANGE;
    case ZM_SETUP_COVERAGE: return cli_coverage_refused(cmd, &s->coverage);
    default: return cli_fail(cmd, rc, err);
    }
}

/* The voyage's surroundings (zm_surroundings_open) for the parsed options;
 * the waypoints as moved to navigable water into ro->q. */
static int setup_voyage(route_opts *ro, const zm_leg_config *cfg, zm_surroundings *s)
{
    const char *cmd = ro->cmd;
    zm_route_request *q = &ro->q;
    zm_var_override *ov = ro->ov;
    int code;
    memset(s, 0, sizeof *s);
    if ((code = cli_var_overrides(cmd, opt(ro, "var"), opt(ro, "vars"), ov, 16, &ro->nov)))
        return code;
    /* the waypoints in order: departure, via points, destination */
    double lat[ZM_SETUP_MAX_POINTS], lon[ZM_SETUP_MAX_POINTS];
    int nw = 0;
    lat[nw] = q->lat_from_deg;
    lon[nw++] = q->lon_from_deg;
    for (int k = 0; k < q->nvia; k++) {
        lat[nw] = q->via_lat_deg[k];
        lon[nw++] = q->via_lon_deg[k];
    }
    lat[nw] = q->lat_to_deg;
    lon[nw++] = q->lon_to_deg;
    zm_surroundings_request rq;
    memset(&rq, 0, sizeof rq);
    rq.leg = *cfg;
    rq.npoints = nw;
    rq.lat_deg = lat;
    rq.lon_deg = lon;
    rq.t_depart_s = q->t_depart_s;
    rq.t_deadline_s = ro->eta;
    cli_opt *fco = opt(ro, "forecast");
    cli_files *files = &ro->files;
    if ((code = cli_forecast_files(cmd, fco->values, fco->count, files)))
        return code;
    rq.forecast_paths = (const char *const *)files->path;
    rq.nforecast = files->n;
    rq.overrides = ov;
    rq.noverrides = ro->nov;
    rq.t1_from_hs = given(ro, "t1-from-hs");
    rq.partial_forecast = given(ro, "partial-forecast");
    rq.land = !given(ro, "no-land");
    rq.resolution_deg = q->resolution_deg;
    rq.snap_limit_m = ro->snap_nm * ZM_NMILE_M;
    rq.bathymetry_path = opt(ro, "bathymetry")->value;
    char dir[1024];
    rq.cache_dir = cli_cache_dir(cmd, given(ro, "no-cache"), dir, sizeof dir);
    rq.evaluator = 1;
    rq.ensemble = given(ro, "ensemble"); /* every member read once (route_ensemble.c) */
    zm_error err = {0};
    int rc = zm_surroundings_open(&rq, s, &err);
    if (!ro->report) /* else kept for the report's maps */
        cli_files_free(files);
    if ((code = report_setup(ro, s, rc, &err)))
        return code;
    accepted_gaps = &s->coverage;
    q->lat_from_deg = s->point[0].lat_deg;
    q->lon_from_deg = s->point[0].lon_deg;
    for (int k = 0; k < q->nvia; k++) {
        q->via_lat_deg[k] = s->point[1 + k].lat_deg;
        q->via_lon_deg[k] = s->point[1 + k].lon_deg;
    }
    q->lat_to_deg = s->point[nw - 1].lat_deg;
    q->lon_to_deg = s->point[nw - 1].lon_deg;
    q->ev = s->ev;
    return EXIT_OK;
}

/* ---- planning ------------------------------------------------------------ */

/* A route and its baselines through the same waypoints. */
typedef struct route_result {
    zm_voyage best, gc, rl;
    int have_gc, have_rl;
    char gc_why[ZM_ERROR_MSG_LEN], rl_why[ZM_ERROR_MSG_LEN];
    int refined;
    zm_refine_stats rst;
} route_result;

/* The search's size and time: on stdout with --stats, else on stderr
 * unless quiet. */
static void print_search_stats(route_opts *ro, int isochrone, const zm_route_stats *st,
                               const zm_isochrone_opts *iso, double setup_s)
{
    const zm_route_request *q = &ro->q;
    struct rusage ru;
    long peak_kb = getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
    FILE *f = given(ro, "stats") ? stdout : stderr;
    if (isochrone)
        fprintf(f,
                "search: isochrones at %.2f deg: %d steps of %.2f h, %d sectors of %.2f deg, "
                "headings every %.2f deg over +-%.0f deg, %ld points expanded, %ld legs "
                "evaluated (%ld sub-steps by the full solver), %.2f s wall; peak memory "
                "%.0f MB\n",
                q->resolution_deg, st->nlat, iso->time_step_s / 3600, st->nlon,
                iso->sector_rad * DEG_PER_RAD, iso->heading_step_rad * DEG_PER_RAD,
                iso->heading_spread_rad * DEG_PER_RAD, st->expansions, st->edges_evaluated,
                st->solver_fallbacks, st->wall_s, (double)peak_kb / 1024.0);
    else
        fprintf(f,
                "search: %.2f deg grid %d x %d%s, %d searches, %ld nodes expanded, %ld edges "
                "evaluated (%ld sub-steps by the full solver; %ld more pruned by their bound, "
                "%ld given up part-way), %.2f s wall after %.2f s of set-up; peak memory "
                "%.0f MB\n",
                q->resolution_deg, st->nlat, st->nlon,
                st->corridor_nodes ? " (coarse pass, then a corridor)" : "", st->searches,
                st->expansions, st->edges_evaluated, st->solver_fallbacks, st->edges_pruned,
                st->edges_given_up, st->wall_s, setup_s, (double)peak_kb / 1024.0);
    if (st->polish_passes <= 0)
        return;
    char gain[64] = "";
    if (!ro->fuel_objective && !ro->pareto)
        snprintf(gain, sizeof gain, ": %.2f h earlier than the search's route",
                 st->polish_gain / 3600);
    fprintf(f, "polish: %d passes of the corridor's dynamic programme, %ld legs sailed, %.2f s%s\n",
            st->polish_passes, st->polish_edges, st->polish_wall_s, gain);
}

/* The route of the objective (refined with --refine) and its baselines:
 * for minimum time at the same setting; for minimum fuel at the constant
 * setting that arrives by the deadline (baseline_for). */
static int plan_route(route_opts *ro, const zm_ship *ship, const zm_forecast *fc, int quiet,
                      const struct timespec *t_start, route_result *r)
{
    const char *cmd = ro->cmd;
    const zm_route_request *q = &ro->q;
    int fuel = ro->fuel_objective;
    zm_route_stats st;
    zm_isochrone_opts iso;
    zm_error err = {0};
    double setup_s = seconds_since(t_start); /* forecast, coastline, response models */
    int rc = fuel            ? zm_route_min_fuel(q, ro->eta, &r->best, &st, &err)
             : ro->isochrone ? zm_route_isochrone(q, NULL, &iso, &r->best, &st, &err)
                             : zm_route_min_time(q, &r->best, &st, &err);
    progress_end();
    if (rc)
        return cli_fail(cmd, rc, &err);
    /* --refine: the grid route improved continuously, never made worse */
    r->refined = given(ro, "refine");
    if (r->refined) {
        zm_refine_opts ro_;
        zm_refine_opts_init(&ro_);
        ro_.objective = fuel ? ZM_REFINE_FUEL : ZM_REFINE_TIME;
        ro_.eta_s = ro->eta;
        if ((rc = zm_route_refine(q->ev, &ro_, &r->best, &r->rst, &err)))
            return cli_fail(cmd, rc, &err);
    }
    if (!quiet || given(ro, "stats"))
        print_search_stats(ro, ro->isochrone, &st, &iso, setup_s);
    r->have_gc = baseline_for(q, ship, ZM_BASELINE_GREAT_CIRCLE, fuel ? ro->eta : 0, &r->gc,
                              r->gc_why, sizeof r->gc_why);
    r->have_rl = baseline_for(q, ship, ZM_BASELINE_RHUMB, fuel ? ro->eta : 0, &r->rl, r->rl_why,
                              sizeof r->rl_why);
    snprintf(r->best.ship, sizeof r->best.ship, "%s", ship->name);
    voyage_warnings(fc, &r->best);
    if (r->have_gc)
        voyage_warnings(fc, &r->gc);
    if (r->have_rl)
        voyage_warnings(fc, &r->rl);
    return EXIT_OK;
}

/* ---- output -------------------------------------------------------------- */

static void json_route(FILE *f, route_opts *ro, const route_result *r)
{
    int fuel = ro->fuel_objective;
    const zm_refine_stats *rst = &r->rst;
    json_w j;
    json_begin(&j, f);
    json_obj(&j, NULL);
    cli_json_voyage(&j, "route", &r->best, 1);
    if (r->refined) {
        json_obj(&j, "refinement");
        json_str(&j, "objective", fuel ? "fuel_t" : "duration_h");
        json_num(&j, "before", fuel ? rst->before / 1000 : rst->before / 3600, 4);
        json_num(&j, "after", fuel ? rst->after / 1000 : rst->after / 3600, 4);
        json_bool(&j, "improved", rst->improved);
        json_int(&j, "turning_points", rst->turning_points);
        json_int(&j, "evaluations", rst->evaluations);
        json_num(&j, "wall_s", rst->wall_s, 3);
        json_obj_end(&j);
    }
    if (r->have_gc)
        cli_json_voyage(&j, "great_circle", &r->gc, 0);
    else
        json_str(&j, "great_circle_blocked", r->gc_why);
    if (r->have_rl)
        cli_json_voyage(&j, "rhumb_line", &r->rl, 0);
    else
        json_str(&j, "rhumb_line_blocked", r->rl_why);
    json_obj_end(&j);
    json_end(&j);
}

static void print_route(route_opts *ro, const route_result *r)
{
    int fuel = ro->fuel_objective;
    const zm_voyage *best = &r->best;
    print_voyage(best);
    for (int i = 0; i < best->warnings.count; i++)
        printf("  note: %s\n", best->warnings.text[i]);
    if (r->refined)
        printf("refinement: %s %.4f -> %.4f %s, %d evaluations, %.2f s\n",
               fuel ? "fuel" : "duration", fuel ? r->rst.before / 1000 : r->rst.before / 3600,
               fuel ? r->rst.after / 1000 : r->rst.after / 3600, fuel ? "t" : "h",
               r->rst.evaluations, r->rst.wall_s);
    const zm_voyage *bl[2] = {&r->gc, &r->rl};
    const int have_bl[2] = {r->have_gc, r->have_rl};
    const char *bl_why[2] = {r->gc_why, r->rl_why}, *bl_name[2] = {"great circle", "rhumb line"};
    for (int b = 0; b < 2; b++) {
        if (!have_bl[b]) {
            printf("%s: %s\n", bl_name[b], bl_why[b]);
            continue;
        }
        print_voyage(bl[b]);
        for (int i = 0; i < bl[b]->warnings.count; i++)
            printf("  note: %s\n", bl[b]->warnings.text[i]);
        if (fuel)
            printf("fuel saved against the %s: %.2f t (%.1f %%)\n", bl_name[b],
                   cli_nz((bl[b]->fuel_kg - best->fuel_kg) / 1000, 2),
                   cli_nz(100 * (bl[b]->fuel_kg - best->fuel_kg) / bl[b]->fuel_kg, 1));
        else
            printf("time saved against the %s: %.2f h\n", bl_name[b],
                   cli_nz((bl[b]->t_arrive_s - best->t_arrive_s) / 3600, 2));
    }
}

/* route's report: the route and its baselines (or why they are blocked),
 * the time or fuel saved against each. */
static int route_result_report(route_opts *ro, const zm_ship *ship, const route_result *r,
                               const char *json)
{
    const zm_voyage *vs[3] = {&r->best};
    zm_report_blocked bl[2];
    zm_report_fact f[2];
    int nv = 1, nb = 0, nf = 0, fuel = ro->fuel_objective;
    const zm_voyage *b[2] = {&r->gc, &r->rl};
    const int have[2] = {r->have_gc, r->have_rl};
    const char *why[2] = {r->gc_why, r->rl_why}, *name[2] = {"great circle", "rhumb line"};
    static const char *const label[2][2] = {
        {"time saved against the great circle", "time saved against the rhumb line"},
        {"fuel saved against the great circle", "fuel saved against the rhumb line"}};
    for (int k = 0; k < 2; k++) {
        if (!have[k]) {
            bl[nb++] = (zm_report_blocked){name[k], why[k]};
            continue;
        }
        vs[nv++] = b[k];
        double d = fuel ? (b[k]->fuel_kg - r->best.fuel_kg) / 1000
                        : (b[k]->t_arrive_s - r->best.t_arrive_s) / 3600;
        f[nf++] = (zm_report_fact){label[fuel][k], cli_nz(d, 2), fuel ? "t" : "h", 2, NULL};
    }
    return route_report(ro, ship, vs, nv, bl, nb, f, nf, json);
}

/* The route files (all or none), then the route on stdout (the JSON
 * document made once, in memory, for --json and the report alike), then
 * the report. */
static int write_route(route_opts *ro, const zm_ship *ship, const route_result *r)
{
    zm_error err = {0};
    int rc, code = EXIT_OK;
    if (ro->out->count && (rc = zm_write_routes(&r->best, (const char *const *)ro->out->values,
                                                ro->out->count, &err)))
        return cli_fail(ro->cmd, rc, &err);
    char *doc = NULL;
    size_t ndoc = 0;
    if (given(ro, "json") || ro->report) {
        FILE *m = open_memstream(&doc, &ndoc);
        if (!m) {
            fprintf(stderr, "zermelo %s: out of memory\n", ro->cmd);
            return EXIT_INTERNAL;
        }
        json_route(m, ro, r);
        fclose(m);
    }
    if (given(ro, "json"))
        fputs(doc, stdout);
    else
        print_route(ro, r);
    if (ro->report) {
        fflush(stdout);
        code = route_result_report(ro, ship, r, doc);
    }
    free(doc);
    return code;
}

/* After the set-up: compare, the Pareto front, or a route with its
 * baselines. */
static int plan_and_print(route_opts *ro, const zm_ship *ship, const zm_forecast *fc,
                          const struct timespec *t_start)
{
    const char *cmd = ro->cmd;
    int quiet = given(ro, "quiet") || !isatty(STDERR_FILENO), code;
    if (!quiet) {
        if (ro->isochrone)
            fprintf(stderr, "zermelo %s: searching by isochrones at %.2f deg...\n", cmd,
                    ro->q.resolution_deg);
        ro->q.progress = show_progress;
        ro->q.progress_user = (void *)(uintptr_t)cmd;
    }
    ro->win.report = report_opts(ro);
    if (ro->win.on)
        return cli_window_run(cmd, &ro->q, &ro->win, ro->fuel_objective ? ro->eta : 0,
                              given(ro, "json"), (const char *const *)ro->out->values,
                              ro->out->count, given(ro, "stats"),
                              &(cli_voyage_out){voyage_warnings, cli_json_voyage, print_voyage});
    if (ro->compare || ro->pareto) {
        code = ro->compare ? compare_routes(ro, ship)
                           : pareto_front(cmd, &ro->q, (int)ro->npareto, given(ro, "json"),
                                          given(ro, "stats"));
        progress_end();
        return code;
    }
    route_result r;
    memset(&r, 0, sizeof r);
    code = plan_route(ro, ship, fc, quiet, t_start, &r);
    if (!code)
        code = write_route(ro, ship, &r);
    zm_voyage_free(&r.best);
    zm_voyage_free(&r.gc);
    zm_voyage_free(&r.rl);
    return code;
}

/* ---- the report ---------------------------------------------------------- */

static int route_report(route_opts *ro, const zm_ship *ship, const zm_voyage *const *v, int nv,
                        const zm_report_blocked *blocked, int nblocked, const zm_report_fact *facts,
                        int nfacts, const char *json)
{
    const zm_route_request *q = &ro->q;
    /* the waypoints as moved to navigable water (setup_voyage) */
    zm_map_point pts[ZM_ROUTE_MAX_VIA + 2];
    char via[ZM_ROUTE_MAX_VIA][24];
    int np = 0;
    pts[np++] = (zm_map_point){q->lat_from_deg, q->lon_from_deg, ZM_MARK_DEPARTURE, "departure"};
    for (int k = 0; k < q->nvia; k++) {
        snprintf(via[k], sizeof via[k], "via %d", k + 1);
        pts[np++] = (zm_map_point){q->via_lat_deg[k], q->via_lon_deg[k], ZM_MARK_WAYPOINT, via[k]};
    }
    pts[np++] = (zm_map_point){q->lat_to_deg, q->lon_to_deg, ZM_MARK_DESTINATION, "destination"};
    char title[200], subtitle[300], dep[40], line[2048];
    snprintf(title, sizeof title, "%.2f%c %.2f%c to %.2f%c %.2f%c", fabs(q->lat_from_deg),
             q->lat_from_deg < 0 ? 'S' : 'N', fabs(q->lon_from_deg),
             q->lon_from_deg < 0 ? 'W' : 'E', fabs(q->lat_to_deg), q->lat_to_deg < 0 ? 'S' : 'N',
             fabs(q->lon_to_deg), q->lon_to_deg < 0 ? 'W' : 'E');
    zm_iso_time_format(q->t_depart_s, dep, sizeof dep);
    snprintf(subtitle, sizeof subtitle, "%s, %s; departure %s", ship->name,
             ship->cond[ro->condition].name, dep);
    cli_command_line(ro->cmd, ro->argc, ro->argv, line, sizeof line);
    cli_report rp;
    memset(&rp, 0, sizeof rp);
    rp.cmd = ro->cmd;
    rp.path = ro->report;
    rp.kind = ro->compare ? "compare" : "route";
    rp.title = title;
    rp.subtitle = subtitle;
    rp.nvoyages = nv;
    rp.voyages = v;
    rp.nblocked = nblocked;
    rp.blocked = blocked;
    rp.nfacts = nfacts;
    rp.facts = facts;
    rp.npoints = np;
    rp.points = pts;
    rp.forecast = zm_leg_evaluator_config(q->ev)->forecast;
    rp.redraw = (cli_forecast_src){(const char *const *)ro->files.path, ro->files.n, ro->ov,
                                   ro->nov, given(ro, "t1-from-hs")};
    rp.ship = ship;
    rp.condition = ro->condition;
    rp.criteria_set = ro->criteria_set;
    rp.step_s = ro->report_step_s;
    rp.json = json;
    rp.generated_by = line;
    rp.quiet = given(ro, "quiet");
    rp.progress = !rp.quiet && isatty(STDERR_FILENO);
    return cli_report_write(&rp);
}

/* --report of --ensemble and --depart-window (ensemble_report.c); NULL without. */
static const cli_report_opts *report_opts(route_opts *ro)
{
    static cli_report_opts o;
    o = (cli_report_opts){ro->report, ro->report_step_s, ro->condition, ro->criteria_set,
                          ro->argc,   ro->argv,          given(ro, "quiet")};
    return ro->report ? &o : NULL;
}

/* --ensemble (route_ensemble.c): minimum time, or least fuel by --eta, by
 * the grid search; its options checked before any work by
 * cli_ensemble_options. */
static int ensemble_hook(route_opts *ro, const zm_ship *ship, const zm_surroundings *s)
{
    const cli_ens_args a = {ro->cmd, &ro->q, s, ship, opt(ro, "risk")->value,
                            opt(ro, "max-exceedance-probability")->value, given(ro, "json"),
                            given(ro, "stats"), ro->out, given(ro, "refine"), report_opts(ro),
                            ro->fuel_objective, ro->eta, opt(ro, "max-late-probability")->value};
    if (ro->win.on) { /* the ensemble at each departure (route_enswin.c): least risk by default */
        cli_window w = ro->win;
        if (!given(ro, "window-objective"))
            w.objective = ZM_WINDOW_RISK;
        return cli_route_ensemble_window(&a, &w);
    }
    return cli_route_ensemble(&a);
}

static int route_main(int argc, char **argv, int compare)
{
    struct timespec t_start;
    clock_gettime(CLOCK_MONOTONIC, &t_start);
    route_opts ro;
    int help;
    int code = parse_route_opts(argc, argv, compare, &ro, &help);
    if (code || help)
        return code;
    if ((code = cli_ensemble_options(ro.cmd, given(&ro, "ensemble"),
                                     compare || ro.pareto || ro.isochrone, ro.fuel_objective,
                                     opt(&ro, "risk")->value,
                                     opt(&ro, "max-exceedance-probability")->value,
                                     opt(&ro, "max-late-probability")->value, &ro.win)))
        return code;
    if (given(&ro, "ensemble") && ro.fuel_objective && (given(&ro, "refine") || ro.win.on)) {
        fprintf(stderr, "zermelo %s: --ensemble --objective fuel takes neither --refine nor "
                        "--depart-window yet (each with --objective time)\n", ro.cmd);
        return EXIT_USAGE;
    }
    zm_ship *ship = NULL;
    zm_leg_config cfg;
    if ((code = leg_setup(&ro, &ship, &cfg)))
        return code;
    zm_surroundings s;
    code = setup_voyage(&ro, &cfg, &s);
    if (!code && given(&ro, "ensemble"))
        code = ensemble_hook(&ro, ship, &s);
    else if (!code)
        code = plan_and_print(&ro, ship, s.forecast, &t_start);
    zm_surroundings_close(&s);
    zm_ship_destroy(ship);
    cli_files_free(&ro.files);
    return code;
}

int cmd_route(int argc, char **argv)
{
    return route_main(argc, argv, 0);
}

int cmd_compare(int argc, char **argv)
{
    return route_main(argc, argv, 1);
}
