/* Command-line layer: the only code that prints, exits, and converts
 * between SI and the units users read (knots, degrees, kW, rpm).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_CLI_H
#define ZERMELO_CLI_H

#include <stdio.h>

#include "zermelo/zermelo.h"

/* Exit codes (documented in README.md and `zermelo --help`). */
enum {
    EXIT_OK = 0,
    EXIT_INTERNAL = 1,     /* out of memory, unexpected failure */
    EXIT_USAGE = 2,        /* unknown option, missing or malformed argument */
    EXIT_INPUT = 3,        /* a ship or table file could not be read or is wrong */
    EXIT_RANGE = 4,        /* a value is impossible or outside the model's range */
    EXIT_NOCONV = 5,       /* the solver did not converge */
    EXIT_UNATTAINABLE = 6, /* the requested operating point is beyond the engine */
    EXIT_DAMAGED = 7       /* a forecast or track file is damaged: its reader crashed or hung */
};

#define DEG_PER_RAD (180.0 / M_PI)

/* Options: "--name value" pairs and flags, parsed once per subcommand. */
typedef struct cli_opt {
    const char *name; /* without leading dashes */
    int takes_value;
    int repeatable;
    const char *value; /* last value given */
    const char *values[16];
    int count;
} cli_opt;

/* Parses argv against opts; prints a message naming the option and returns
 * EXIT_USAGE on error, or EXIT_OK. "--help" is always accepted and sets *help. */
int cli_parse(const char *cmd, int argc, char **argv, cli_opt *opts, int nopts, int *help);
cli_opt *cli_get(cli_opt *opts, int nopts, const char *name);
int cli_number(const char *cmd, const char *opt, const char *text, double *out);
int cli_pair(const char *cmd, const char *opt, const char *text, double *a, double *b);

/* Maps a library status code to an exit code. */
int cli_exit_code(int zm_status);
/* Prints "zermelo CMD: message" for a library error and returns the exit code. */
int cli_fail(const char *cmd, int rc, const zm_error *err);
void cli_print_warnings(const char *cmd, const zm_warnings *w);
/* Handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries being
 * written (zermelo/tempfiles.h) and re-raise the signal. */
void cli_install_signal_cleanup(void);

/* The forecast's values against what is physically possible
 * (zm_forecast_check_values): prints the problem and returns EXIT_RANGE
 * (values that cannot be true: a wrong unit or variable) or EXIT_INPUT (a
 * field with no value at all), else EXIT_OK. Before sampling or a search. */
int cli_check_forecast(const char *cmd, const zm_forecast *fc);

/* --t1-from-hs: T1 derived from Hs where the files have no wave period
 * (zm_forecast_options.t1_from_hs); route, compare, audit, forecast info
 * and forecast sample take it. */
#define CLI_T1_FROM_HS_OPT                                                                         \
    {                                                                                              \
        "t1-from-hs", 0, 0, 0, {0}, 0                                                              \
    }
#define CLI_T1_FROM_HS_HELP                                                                        \
    "--t1-from-hs: where the files have Hs but no wave period (GFS-Wave's HTSGW, a met.no\n"       \
    "WAM file), derive T1 = 3.86 sqrt(Hs) (IMO MEPC.1/Circ.796: fully developed wind waves,\n"     \
    "not swell), stated in the output; a period in the files is used instead.\n"
/* Routing needs a wave period: a forecast with Hs but no T1 (nor a period
 * to derive it from) is refused before the search with a message naming
 * the file and --t1-from-hs; returns EXIT_INPUT, else EXIT_OK. */
int cli_need_wave_period(const char *cmd, const zm_forecast *fc);
/* After opening with --t1-from-hs (asked): a note on stderr where it was
 * not needed (the files have a period, which is used). */
void cli_t1_from_hs_note(const char *cmd, const zm_forecast *fc, int asked);
/* Where T1 was derived from Hs, says so in w (a voyage's or an audit's
 * warnings, which the text and JSON outputs list). */
void cli_warn_t1_from_hs(const zm_forecast *fc, zm_warnings *w);

/* The forecast files of --forecast (route, compare, audit) and of forecast
 * info/sample: each argument a file (passed on as it is), a directory
 * (every file in it that is GRIB or NetCDF by content, sorted by name; the
 * others skipped with a note on stderr; none is an error naming it) or a
 * glob pattern, quoted from the shell (glob(3), sorted by name; files that
 * are neither GRIB nor NetCDF, like GFS's .idx, skipped with a note; no
 * match is an error naming the pattern). Order matters where two files give
 * the same step: the first named wins. Returns EXIT_OK with out filled
 * (free with cli_files_free), or prints and returns EXIT_INPUT /
 * EXIT_INTERNAL. */
#define CLI_FORECAST_FILES_HELP                                                                    \
    "Forecast files: each a file, a directory (its GRIB and NetCDF files by name) or a\n"          \
    "quoted glob pattern ('gfs.t00z.pgrb2.0p25.f*'); other files are skipped with a note.\n"
typedef struct cli_files {
    char **path;
    int n, cap;
} cli_files;
int cli_forecast_files(const char *cmd, const char *const *args, int nargs, cli_files *out);
void cli_files_free(cli_files *f);

/* --partial-forecast (route, compare, audit): accept a forecast that lacks
 * part of the voyage (zermelo/coverage.h): the search runs, wind and
 * current taken as calm where they are missing, and the gaps are stated
 * in the warnings. Without it, a gap is refused before the search. */
#define CLI_PARTIAL_OPT                                                                            \
    {                                                                                              \
        "partial-forecast", 0, 0, 0, {0}, 0                                                        \
    }
#define CLI_PARTIAL_HELP                                                                           \
    "Before the search, each field (waves, wind, current, whichever file it came from) is\n"       \
    "checked against the voyage's window (the departure to --eta, a track's end, or for\n"         \
    "minimum time the end of the wave fields) and its way (the great circle through the\n"         \
    "waypoints, or the track): a field that starts late, ends early or that the way leaves\n"      \
    "is refused with the time and the place (exit 3). --partial-forecast: accept it; the\n"        \
    "search runs, wind and current taken as calm where they are missing (waves missing\n"          \
    "still block), and the gaps are stated in the warnings (text and JSON).\n"
/* A refusal of zm_surroundings_open for ZM_SETUP_COVERAGE: every gap on
 * stderr and the way out; returns EXIT_INPUT. */
int cli_coverage_refused(const char *cmd, const zm_coverage *c);
/* Accepted gaps (--partial-forecast) as warnings of a voyage or an audit. */
void cli_warn_coverage(const zm_coverage *c, zm_warnings *w);

/* A constant-speed route (--engine speed=) whose legs the engine's limit
 * held short of the speed (leg.c: "engine limit: ..." in reduced_because):
 * a warning of the voyage saying on how many legs, how far and how long
 * (route_window.c). */
void cli_warn_engine_limit(zm_voyage *v);


/* Loads the ship file and the condition (NULL = default). */
int cli_load_ship(const char *cmd, const char *path, const char *condition, zm_ship **ship,
                  int *cond_index);
/* The same for a command that needs only some of the sections: parts are
 * the ZM_SHIP_NO_* bits it needs (0 for calm-water resistance). */
int cli_load_ship_parts(const char *cmd, const char *path, const char *condition, unsigned parts,
                        zm_ship **ship, int *cond_index);

/* The response models' file cache of route, compare and audit:
 * $ZERMELO_CACHE_DIR, else $XDG_CACHE_HOME/zermelo, else
 * $HOME/.cache/zermelo, created (mkdir -p, mode 0700) when missing, its name
 * in buf. NULL when off (--no-cache), or, after a warning, when it cannot be
 * created or written: the models are then built as without a cache. */
const char *cli_cache_dir(const char *cmd, int off, char *buf, size_t cap);

/* The response models' cache (zermelo/model_cache.h) in cli_cache_dir's
 * directory (off: none), empty. */
void cli_models_init(zm_model_cache *m, const char *cmd, int off);

/* After the models were built: the cache's trouble (a file not used or not
 * saved) as a warning on stderr; with stats, where the last set came from,
 * on stdout ("models: ..."). */
void cli_report_models(const char *cmd, const zm_model_cache *m, int stats);

/* Parses an engine setting "rpm=N", "power=P%", "power=PkW", "sfoc=G",
 * "fuel=Fkg/h", "speed=Vkn". */
int cli_engine_setting(const char *cmd, const char *text, const zm_ship *ship,
                       zm_engine_setting *out);
/* A setting the engine can hold: power, rpm or fuel rate above the
 * continuous range (MCR; the overload limit with s->overload) is refused
 * with a message naming `what` (e.g. "--engine 'power=120%'") and the ship's
 * MCR; returns EXIT_UNATTAINABLE, else EXIT_OK. */
int cli_check_setting(const char *cmd, const char *what, const zm_ship *ship,
                      const zm_engine_setting *s);
/* Human description of a setting ("power 85.0 % MCR"). */
void cli_describe_setting(const zm_ship *ship, const zm_engine_setting *s, char *buf, size_t len);

/* Minimal JSON writer: keys and values, commas handled. */
typedef struct json_w {
    FILE *f;
    int depth;
    int need_comma[32];
} json_w;
void json_begin(json_w *j, FILE *f);
void json_obj(json_w *j, const char *key); /* key NULL inside arrays / at top */
void json_obj_end(json_w *j);
void json_arr(json_w *j, const char *key);
void json_arr_end(json_w *j);
void json_num(json_w *j, const char *key, double v, int decimals); /* non-finite -> null */
/* v, or +0 where printing it with this many decimals would show a negative
 * zero ("-0.00"): for every printed quantity that can be a rounding away
 * from zero on either side (savings, side forces, drift). */
double cli_nz(double v, int decimals);

/* How a seakeeping criterion (ZM_CRIT_*) is shown: its SI value times
 * *factor in the returned unit ("g" for accelerations, "deg" for roll, ""
 * for probabilities), the same in seakeeping and audit. */
const char *cli_criterion_unit(int criterion, double *factor);
void json_int(json_w *j, const char *key, long v);
void json_str(json_w *j, const char *key, const char *s);
void json_bool(json_w *j, const char *key, int v);
void json_end(json_w *j);
/* A voyage's summary object under key (NULL in an array): name, distance_nm,
 * duration_h, waits, departure, arrival, fuel_t, co2_t, max_hs_m,
 * max_wind_mps, warnings, and with_legs its legs (route, compare, plot). */
void cli_json_voyage(json_w *j, const char *key, const zm_voyage *v, int with_legs);

/* Variable names from "--var ROLE=NAME" (repeatable) and "--vars FILE"
 * (lines "ROLE = NAME", '#' comments); errors name the option or file:line. */
int cli_var_overrides(const char *cmd, const cli_opt *var, const cli_opt *vars_file,
                      zm_var_override *ov, int max, int *nov);

/* ---- pictures and the voyage report (report_cli.c) ---------------------- */

/* --report FILE.html before any work: an .html path (EXIT_USAGE) in a
 * directory that exists and can be written (EXIT_INPUT, as a bad --out);
 * prints the problem naming --OPT. */
int cli_report_check(const char *cmd, const char *opt, const char *path);
/* An image path (.png or .pdf, EXIT_USAGE) that can be written (EXIT_INPUT). */
int cli_image_check(const char *cmd, const char *opt, const char *path);
/* The progress line while drawing (user: the command's name). */
void cli_draw_progress(void *user, const char *what, double fraction);
/* A private temporary directory (mkdtemp in $TMPDIR, else /tmp), and its
 * removal with the files in it. */
int cli_tmpdir_make(const char *cmd, char *dir, size_t len);
void cli_tmpdir_remove(const char *dir);
/* From the fatal-signal handler: unlinks the files of the directory being
 * drawn into (their names noted before drawing) and removes it (only
 * unlink and rmdir: async-signal-safe). */
void cli_tmpdir_remove_on_signal(void);
/* Notes a file about to be made in that directory (at most 64 kept). */
void cli_tmpdir_note(const char *path);
/* The map frames over the voyages' window: from the first departure every
 * step_s, the last at or after the last arrival, at most 40 (the step
 * widened to fit). */
void cli_frame_times(const zm_voyage *const *v, int n, double step_s, double *t0_s,
                     double *out_step_s, int *nframes);
/* One plot to path; prints the error and returns the exit code. */
int cli_draw_one_plot(const char *cmd, zm_plot_kind kind, const zm_draw_route *routes, int n,
                      const zm_route_seakeeping *sk, const zm_audit_report *audit,
                      const char *path);
/* Each voyage's seakeeping fractions (zm_route_seakeeping_compute) into
 * sk[0..n-1]; on failure none is kept (prints, exit code). */
int cli_route_seakeeping(const char *cmd, const zm_ship *ship, int condition, int criteria_set,
                         const zm_voyage *const *v, int n, zm_route_seakeeping *sk);

/* The forecast files as the command opened them, for opening them again to
 * draw: the router reads only its corridor (forecast.h, zm_corridor), in
 * which a map at the departure has values only near the departure. */
typedef struct cli_forecast_src {
    const char *const *paths;
    int npaths;
    const zm_var_override *overrides;
    int noverrides;
    int t1_from_hs;
} cli_forecast_src;
/* The forecast of src over the region of the map rq would draw
 * (zm_map_layout_of) for the times t0_s..t1_s, without a corridor (wave
 * periods other than T1 not kept); where the window lies outside the
 * files' times, over the region at all times. Prints what failed; returns
 * the exit code. */
int cli_map_forecast(const char *cmd, const cli_forecast_src *src, const zm_map_request *rq,
                     double t0_s, double t1_s, zm_forecast **out);

/* What a voyage report holds (zm_report) and how its pictures are drawn. */
typedef struct cli_report cli_report;
struct cli_report {
    const char *cmd, *path, *kind, *title, *subtitle;
    int nvoyages;
    const zm_voyage *const *voyages; /* drawn on the maps and plots, tabulated */
    int ntabled;                     /* > 0: the summary's and legs' routes instead (plot --json) */
    const zm_voyage *const *tabled;
    int nblocked;
    const zm_report_blocked *blocked;
    int nfacts;
    const zm_report_fact *facts;
    int npoints;
    const zm_map_point *points;
    const zm_forecast *forecast; /* the maps' field; NULL: none */
    /* where given (npaths > 0), the maps' field read again from these files
     * over the maps' region and frames' window (cli_map_forecast); forecast
     * is then the fall-back should that fail */
    cli_forecast_src redraw;
    const zm_ship *ship; /* the seakeeping plot; NULL: none */
    int condition, criteria_set;
    const zm_audit_report *audit; /* the audit's plots; NULL: none */
    double step_s;                /* between map frames (<= 0: 12 h) */
    const char *json, *generated_by;
    int progress, quiet; /* the progress line; no "report written" note */
    /* ensemble_report.c: each route's colour (NULL: by name), the routes in
     * the plots along a route (the first nplotted; 0: all), and pictures of
     * its own drawn into the report's directory before those plots (up to
     * max into out[] with their paths in paths[]; *n of them; exit code). */
    const unsigned *rgb;
    const char *const *labels; /* each route's legend text on the maps (NULL: by name) */
    int first_on_top;          /* the first route drawn over the others (zm_map_request) */
    int nplotted;
    int (*extra)(const struct cli_report *in, const char *dir, zm_report_image *out,
                 char (*paths)[4352], int max, int *n);
    const void *extra_user;
    int ntables; /* the summary's tables of the report's own (zm_report_table) */
    const zm_report_table *tables;
};
/* Draws the frames and plots into a private temporary directory, writes
 * the report atomically, removes the directory (also on an error). Prints
 * what failed; returns the exit code. */
int cli_report_write(const cli_report *r);
/* plot --json (plot_json.c): a route or compare --json document read back
 * for the report: its routes' summaries as voyages without legs (the
 * numbers as the document printed them; plot gives them the legs of the
 * --route file of the same name), the blocked routes and the savings. */
#define CLI_RUN_JSON_MAX 8
typedef struct cli_run_json {
    char *text;       /* the document, embedded in the report */
    const char *kind; /* "route" or "compare" */
    int nroutes;
    zm_voyage route[CLI_RUN_JSON_MAX];
    int nblocked;
    zm_report_blocked blocked[CLI_RUN_JSON_MAX];
    char blocked_name[CLI_RUN_JSON_MAX][96], blocked_why[CLI_RUN_JSON_MAX][ZM_ERROR_MSG_LEN];
    int nfacts;
    zm_report_fact facts[CLI_RUN_JSON_MAX];
    char fact_label[CLI_RUN_JSON_MAX][128], fact_key[CLI_RUN_JSON_MAX][96];
} cli_run_json;
/* Prints the problem (naming --json PATH) and returns EXIT_INPUT, or
 * EXIT_OK with r filled (free with cli_run_json_free). */
int cli_read_run_json(const char *cmd, const char *path, cli_run_json *r);
void cli_run_json_free(cli_run_json *r);

/* "zermelo VERSION CMD ARGS..." for the report's footer. */
void cli_command_line(const char *cmd, int argc, char **argv, char *buf, size_t len);
/* audit --report (audit_report.c): the sailed track, the hindsight routes,
 * the exceedances on the map, the model-against-reported plots. */
typedef struct cli_audit_report_in {
    const char *cmd, *path;
    const zm_ship *ship;
    int condition;
    const zm_track *track;
    const zm_audit_report *rep;
    const zm_forecast *forecast;
    double step_s;
    const char *json;
    int argc;
    char **argv;
} cli_audit_report_in;
int cli_audit_report(const cli_audit_report_in *in);
/* --report-step H: hours between map frames (default 12), into *step_s. */
int cli_report_step(const char *cmd, const char *text, double *step_s);

int cmd_resistance(int argc, char **argv);
int cmd_speed(int argc, char **argv);
int cmd_table(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_seakeeping(int argc, char **argv);
int cmd_forecast(int argc, char **argv);
int cmd_synth(int argc, char **argv);
int cmd_route(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_audit(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int bench_forecast(double seconds);

/* zermelo route --depart-window START/END [--depart-step DUR]
 * [--window-objective arrival|duration|fuel|risk] (route_window.c): the
 * window as parsed (on 0: not asked; objective a zm_window_objective,
 * default fuel with --objective fuel, else arrival). Prints and returns
 * EXIT_USAGE on a bad option. */
typedef struct cli_window {
    int on;
    double first_s, last_s, step_s;
    int objective;
    const struct cli_report_opts *report; /* --report (ensemble_report.c), NULL: none */
} cli_window;
int cli_window_parse(const char *cmd, const char *window, const char *step, const char *objective,
                     int fuel, cli_window *w);
/* How route writes a voyage (cmd_route.c): its notes, a JSON object under
 * key (with its legs), a line of text. */
typedef struct cli_voyage_out {
    void (*warnings)(const zm_forecast *fc, zm_voyage *v);
    void (*json)(json_w *j, const char *key, const zm_voyage *v, int with_legs);
    void (*text)(const zm_voyage *v);
} cli_voyage_out;
/* Plans every departure of the window with q (q->ev shared; q->threads
 * departures at once, each search on one thread), minimum fuel by eta where
 * eta > 0; writes the recommended departure's route to out[0..nout-1];
 * prints the table (or JSON key "departures" and the recommended "route")
 * and, with stats, the wall time and peak memory. Returns the exit code. */
int cli_window_run(const char *cmd, const zm_route_request *q, const cli_window *w, double eta,
                   int json, const char *const *out, int nout, int stats,
                   const cli_voyage_out *vo);

/* ---- the ensemble's and the window's reports (ensemble_report.c) ------- */

/* What route's options say of a report (cmd_route.c fills it). */
typedef struct cli_report_opts cli_report_opts;
struct cli_report_opts {
    const char *path; /* --report FILE.html */
    double step_s;    /* --report-step */
    int condition, criteria_set;
    int argc;
    char **argv;
    int quiet;
};

struct zm_ens_result;
struct zm_window;
/* The ensemble's "routes" (JSON key): each candidate's planned voyage under
 * its name, the recommended first (the report's order). */
void cli_ensemble_routes_json(json_w *j, const struct zm_ens_result *r);
/* route --ensemble --report: every candidate on the control's map frames,
 * the distributions of duration and fuel over the members, the facts of
 * the choice (the JSON's against_control and against_great_circle), the
 * recommended route's plots, the JSON document embedded. fuel: the
 * objective is fuel (the facts in t, else h). */
int cli_ensemble_report(const char *cmd, const cli_report_opts *o, const zm_route_request *q,
                        const zm_ship *ship, const struct zm_ens_result *r, int fuel,
                        const char *json);
/* route --depart-window --report: duration, fuel and warning legs against
 * the departure with the recommended one marked, its route's maps and
 * plots, the JSON document embedded. */
int cli_window_report(const char *cmd, const cli_report_opts *o, const zm_route_request *q,
                      const zm_ship *ship, const struct zm_window *w, const char *json);
struct zm_ens_window;
struct zm_ens_window_request;
/* route --ensemble --depart-window --report: the chosen route's duration
 * and fuel over the members (boxes) and the exceedance probability against
 * its limit, each against the departure with the recommended one circled;
 * the table of departures (each cell keyed to the JSON's
 * departures.planned[i]); the recommended departure's chosen route on the
 * maps with its plots; the JSON document embedded. */
int cli_enswin_report(const char *cmd, const cli_report_opts *o, const zm_route_request *q,
                      const zm_ship *ship, const struct zm_ens_window_request *wq,
                      const struct zm_ens_window *w, const char *json);

#endif
