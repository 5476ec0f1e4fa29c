/* zermelo route --ensemble (route_ensemble.c): what cmd_route.c hands over
 * once the voyage's surroundings are open.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_CLI_ROUTE_ENSEMBLE_H
#define ZERMELO_CLI_ROUTE_ENSEMBLE_H

#include "cli.h"
#include "zermelo/ensemble.h"
#include "zermelo/ensemble_route.h"

#define CLI_ENSEMBLE_OPTS                                                                          \
    {"ensemble", 0, 0, 0, {0}, 0}, {"risk", 1, 0, 0, {0}, 0},                                      \
        {"max-exceedance-probability", 1, 0, 0, {0}, 0},                                           \
    {                                                                                              \
        "max-late-probability", 1, 0, 0, {0}, 0                                                    \
    }

#define CLI_ENSEMBLE_HELP                                                                          \
    "--ensemble: the forecast files are an ensemble (ECMWF ENS, GEFS, NetCDF with a member\n"      \
    "dimension): the minimum-time route is planned on every member and the control, every\n"       \
    "candidate (each member's optimum, the control's, the great circle) is sailed through\n"       \
    "every member with the same leg evaluator, speed reduction and waiting, and the one\n"         \
    "minimising --risk (mean, pNN: a percentile, cvar:A: CVaR at level A, Rockafellar &\n"         \
    "Uryasev 2000; default mean) of the duration is recommended among those whose share of\n"      \
    "members with a seakeeping exceedance (a warning, or danger averted only by slowing or\n"      \
    "waiting, or no way through) is at most --max-exceedance-probability (default 0.05).\n"        \
    "With --refine, the recommended route is bent across its track (10 control points) to\n"       \
    "minimise the measure over all members at once (one more candidate, kept only if it\n"         \
    "wins). JSON key 'ensemble'; --out writes the recommended route.\n"                            \
    "--ensemble --objective fuel --eta T: least fuel by the deadline instead: the least-fuel\n"    \
    "route arriving by T planned on every member and the control, every candidate sailed\n"        \
    "through every member at its planned engine settings leg by leg (the great circle at the\n"    \
    "constant setting that makes T on the control), and the one minimising --risk of the fuel\n"   \
    "recommended among those within --max-exceedance-probability whose share of members\n"         \
    "arriving after T is at most --max-late-probability (default 0.1).\n"

typedef struct cli_ens_args {
    const char *cmd;
    const zm_route_request *q; /* the voyage (points in navigable water), ev on the control */
    const zm_surroundings *s;  /* opened with its request's `ensemble`: the members */
    const zm_ship *ship;
    const char *risk, *max_exceedance; /* option values, NULL when not given */
    int json, stats;
    const cli_opt *out;
    int refine;                    /* --refine: the scenario refinement (zm_ens_request.refine) */
    const cli_report_opts *report; /* --report (ensemble_report.c), NULL: none */
    int fuel;                      /* --objective fuel: least fuel by eta_s (ZM_ENS_MIN_FUEL) */
    double eta_s;
    const char *max_late; /* --max-late-probability, NULL when not given */
} cli_ens_args;

/* Before any work (nothing read yet): --risk and
 * --max-exceedance-probability only with --ensemble,
 * --max-late-probability only with --ensemble and fuel (the fuel
 * objective), and well formed; --ensemble not with compare, the Pareto
 * front or the isochrones (other_mode), nor with the window objective fuel
 * (w, as cli_window_parse made it; NULL: no window). The exit code. */
int cli_ensemble_options(const char *cmd, int ensemble, int other_mode, int fuel, const char *risk,
                         const char *max_exceedance, const char *max_late, const cli_window *w);
/* --risk and --max-exceedance-probability into q; the members' values
 * checked (a warning when deterministic files' fields go unused). Shared
 * with route_enswin.c. Exit codes. */
int cli_ens_parse_choice(const cli_ens_args *a, zm_ens_request *q);
int cli_ens_check_members(const cli_ens_args *a, const zm_ensemble *ens);

/* JSON object key: a distribution over the members (p10, p50, p90, mean,
 * worst) divided by scale (3600: h; 1000: t), 3 decimals. Shared with
 * route_enswin.c. */
void cli_ens_json_dist(json_w *j, const char *key, const zm_ens_dist *d, double scale);

/* Plans, replays, chooses and prints; the exit code. */
int cli_route_ensemble(const cli_ens_args *a);

#endif
