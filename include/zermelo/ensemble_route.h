/* Routing under forecast uncertainty: the minimum-time route planned on
 * every member of an ensemble forecast (and the control), every candidate
 * route (each member's optimum, the control's, the great circle) sailed
 * through every member with the router's own leg evaluator, voluntary
 * speed reduction and waiting, the distributions of what each meets, and
 * the robust choice: the candidate minimising a risk measure of the
 * objective (mean, a percentile, CVaR) under a limit on the probability of
 * a seakeeping exceedance.
 * Layer: routing
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ENSEMBLE_ROUTE_H
#define ZERMELO_ENSEMBLE_ROUTE_H

#include <stddef.h>

#include "zermelo/depart_window.h"
#include "zermelo/error.h"
#include "zermelo/forecast.h"
#include "zermelo/leg.h"
#include "zermelo/route.h"
#include "zermelo/voyage.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- risk measures of equally likely members ----------------------------
 * x[0..n-1]: one value per member (a loss: arrival time, fuel), every
 * member weighing 1/n. +INFINITY (a route that cannot be sailed in that
 * member) is allowed and propagates: a measure that gives it weight is
 * +INFINITY. */

typedef enum zm_risk_kind {
    ZM_RISK_MEAN = 0,   /* the expected value */
    ZM_RISK_PERCENTILE, /* the level-th quantile (level 0.9: P90) */
    ZM_RISK_CVAR        /* conditional value-at-risk at the level */
} zm_risk_kind;

typedef struct zm_risk {
    zm_risk_kind kind;
    double level; /* percentile: in (0, 1); CVaR: in [0, 1) (0: the mean); mean: unused */
} zm_risk;

/* "mean", "pNN" (NN in 1..99: level NN/100), "cvar:A" (A in [0, 1)).
 * ZM_EINVAL with a message for anything else. */
int zm_risk_parse(const char *text, zm_risk *out, zm_error *err);

/* "mean", "P90", "CVaR(0.90)". */
void zm_risk_name(const zm_risk *r, char *buf, size_t len);

/* The sample quantile at p in [0, 1] by definition 7 of Hyndman & Fan
 * (1996, Sample quantiles in statistical packages, The American
 * Statistician 50(4):361-365; R's default): with x sorted, h = (n-1) p,
 * x[floor h] + (h - floor h)(x[floor h + 1] - x[floor h]). x is not
 * changed; n >= 1 (NaN for n < 1). */
double zm_risk_quantile(const double *x, int n, double p);

/* CVaR at level a in [0, 1): the mean of the worst (1 - a) fraction of the
 * members, the member at the boundary counted with its fractional weight.
 * That is min over c of c + (1/(n(1 - a))) sum_k [x_k - c]^+, the sample
 * form of Rockafellar & Uryasev's F_a (2000, Optimization of conditional
 * value-at-risk, J. Risk 2(3):21-41, Theorem 1 with their eq. 17), for
 * a discrete distribution of equally likely outcomes (Rockafellar &
 * Uryasev 2002, J. Banking & Finance 26:1443-1471, Proposition 8). a = 0:
 * the mean; a -> 1: the worst member. NaN for n < 1. */
double zm_risk_cvar(const double *x, int n, double a);

/* The measure r of x (the mean, zm_risk_quantile, zm_risk_cvar). */
double zm_risk_value(const zm_risk *r, const double *x, int n);

/* A distribution over the members. */
typedef struct zm_ens_dist {
    double p10, p50, p90; /* zm_risk_quantile */
    double mean, worst;   /* worst: the largest */
} zm_ens_dist;

void zm_ens_dist_of(const double *x, int n, zm_ens_dist *out);

/* ---- the request --------------------------------------------------------- */

/* What the robust choice minimises. */
typedef enum zm_ens_objective {
    ZM_ENS_ARRIVAL = 0, /* the voyage's duration (departure to arrival, waits included) */
    ZM_ENS_FUEL = 1,    /* the fuel burnt, of the same minimum-time candidates sailed at
                           the engine setting (not minimum-fuel routes to a deadline) */
    ZM_ENS_MIN_FUEL = 2 /* least fuel by a deadline (eta_s): each member's and the control's
                           zm_route_min_fuel route, each candidate replayed at its planned
                           settings leg by leg; the fuel's measure is minimised subject to
                           the exceedance limit and max_late_probability */
} zm_ens_objective;

/* A candidate's leg planned at a value between two of the evaluator's
 * settings (zm_ens_candidate.setting): the minimum-fuel route's setting
 * fitted to the deadline, or the great circle's constant setting by it. */
#define ZM_ENS_FITTED (-1)

typedef struct zm_ens_request {
    /* The voyage and the search, as for zm_route_min_time. route.ev is the
     * control's (deterministic forecast's) evaluator; each member's
     * evaluator shares its configuration, response models, land mask and
     * bathymetry (zm_leg_evaluator_share). route.threads is ignored: see
     * threads. */
    zm_route_request route;
    int nmembers; /* 1 .. ZM_MAX_MEMBERS */
    const zm_forecast *const *members;
    const int *numbers; /* the members' numbers (0: control); NULL: 0 .. nmembers-1 */
    /* The control: the index of the member that is the control forecast
     * (its optimum is then the control's route, planned once); -1: route.ev's
     * own forecast is the control, planned on as well and judged against
     * the members (not counted among them). */
    int control_member;
    zm_ens_objective objective;
    zm_risk risk;
    double max_exceedance_probability; /* in [0, 1] */
    /* Threads over the members (0: zm_route_threads(0)); each member's
     * search runs on one. The result does not depend on it: each member's
     * search and each replay are independent and stored by index. */
    int threads;
    /* 1: a scenario-based refinement: the chosen candidate's track bent
     * across itself (offsets at most 60 nm, linear between 10 control
     * points, the ends fixed; NLopt Subplex, Rowan 1990) to minimise the
     * measure over all members' replays at once, an exceedance beyond the
     * limit and a blocked member penalised; one more candidate "refined"
     * (zm_ens_result.refined), chosen only if it wins; 0: choice among
     * the candidates only. */
    int refine;
    int refine_max_evals; /* the refinement's evaluations (each: every member's replay);
                             0: 160 */
    /* ZM_ENS_MIN_FUEL: the deadline [Unix time, s] (after route.t_depart_s)
     * and the largest share of members in which the chosen candidate may
     * arrive after it (in [0, 1]; a blocked replay counts as late). refine
     * must be 0 (the refinement sails at setting 0). Other objectives:
     * eta_s 0 (no deadline: p_late 0) and the limit not read. */
    double eta_s;
    double max_late_probability;
} zm_ens_request;

/* ---- the result ---------------------------------------------------------- */

/* One candidate sailed through one member: zm_route_polyline along the
 * candidate's points (a planned route: each of its legs as one leg; the
 * great circle: its clear-of-land track in legs of about 10 nm) at the
 * engine's setting 0, the lower settings where a leg is blocked there
 * (voluntary speed reduction), waiting up to route.max_wait_s where
 * weather blocks every setting, as the router does. ZM_ENS_MIN_FUEL: each
 * leg from its planned setting (zm_ens_candidate.setting) instead of
 * setting 0, with the same reductions and waits. */
typedef struct zm_ens_replay {
    int blocked;       /* 1: a leg blocked at every setting even after waiting (the
                          values below are then +INFINITY, except wait_s 0) */
    double duration_s; /* arrival - departure (waits included) */
    double fuel_kg;
    double max_hs_m, max_wind_mps;
    double wait_s; /* waited, in all */
    int warning;   /* 1: some leg at a seakeeping warning level (ZM_LEG_WARNING) */
    int averted;   /* 1: some leg sailed slower or after a wait because at the
                      setting (the time) it would have had a seakeeping criterion
                      beyond its limit, or Hs or wind beyond the operator's limit
                      (zm_leg.reduced_because names that reason): in danger had
                      the ship not slowed or waited */
} zm_ens_replay;

/* Exceedance of a replay: warning, averted or blocked. */
int zm_ens_replay_exceeds(const zm_ens_replay *r);

typedef enum zm_ens_kind {
    ZM_ENS_CAND_CONTROL = 0, /* the control's optimum */
    ZM_ENS_CAND_MEMBER,      /* a member's optimum (not the control's) */
    ZM_ENS_CAND_GREAT_CIRCLE,
    ZM_ENS_CAND_REFINED /* zm_ens_request.refine's route */
} zm_ens_kind;

typedef struct zm_ens_candidate {
    zm_ens_kind kind;
    char name[96];  /* "control", "member 7", "great circle", "refined" */
    int nfound;     /* members whose optimum this route is (merged when identical) */
    int *found_by;  /* their indices (ascending) */
    int by_control; /* 1: also the control's optimum */
    int n;          /* the track: n points */
    double *lat_deg, *lon_deg;
    double leg_m;          /* sailed in legs of at most this */
    zm_voyage planned;     /* as planned (on the first member that found it, or the
                              control; the great circle: on the control) */
    zm_ens_replay *replay; /* nmembers */
    zm_ens_dist duration_s, fuel_kg, max_hs_m, max_wind_mps;
    double p_warning, p_averted, p_blocked, p_exceedance; /* shares of the members */
    /* the objective's measures: mean, P(level), CVaR(level) with the levels
     * of zm_ens_result, and the request's measure */
    double m_mean, m_pct, m_cvar, measure;
    int feasible; /* p_exceedance <= the limit (and, with a deadline, p_late <= its limit) */
    /* with a deadline (zm_ens_request.eta_s > 0): the share of members in
     * which it arrives after the deadline (or is blocked); 0 without. */
    double p_late;
    double p_late_or_exceedance; /* late or an exceedance, or both */
    /* ZM_ENS_MIN_FUEL: the planned engine settings, one per segment of the
     * track (n - 1; each segment one leg): an index into route.ev's
     * settings (the one the plan sailed it at; a leg the plan sailed
     * below a blocked setting: the setting just above the one sailed, the
     * least that explains the reduction, so that a member whose weather
     * allows it sails it there), or ZM_ENS_FITTED: the value `fitted`
     * (an evaluator built for it; blocked there: fitted_fallback and the
     * lower settings). NULL: every leg from setting 0 (the other
     * objectives). unmatched: legs of the plan that no setting (nor the
     * fitted value) reproduced on the member that planned it (sailed at the
     * fitted value, else the previous leg's setting); 0 expected. */
    int *setting;
    int has_fitted;
    zm_engine_setting fitted;
    int fitted_fallback;
    int unmatched;
    zm_leg_evaluator *fitted_ev; /* internal: the evaluator at `fitted` (NULL: none) */
} zm_ens_candidate;

typedef struct zm_ens_result {
    int nmembers;
    int *numbers;          /* nmembers */
    int *member_candidate; /* each member's optimum: its candidate index, -1: no route */
    char (*member_error)[ZM_ERROR_MSG_LEN]; /* why a member has no route, "" otherwise */
    int ncandidates;
    zm_ens_candidate *cand;
    int control;      /* the control's candidate, -1 without */
    int great_circle; /* -1 when its track could not be made */
    int refined;      /* the refined candidate, -1 without */
    int chosen;       /* the recommended candidate */
    int any_feasible; /* 0: none met the limit; chosen has the least exceedance probability */
    double pct_level, cvar_level; /* the levels of m_pct and m_cvar */
    double eta_s;                 /* the deadline (ZM_ENS_MIN_FUEL), 0: none */
    char why[512];                /* why chosen won, one sentence */
    double plan_wall_s, replay_wall_s, refine_wall_s;
    int threads;
    /* what the refinement did (refine): the measure before and after, and
     * the replays it sailed */
    double refine_before, refine_after;
    long refine_evaluations;
} zm_ens_result;

/* Plans, replays and chooses. Errors: ZM_EINVAL for a malformed request;
 * ZM_ENOTATTAINABLE when no member (nor the control) has a route (the
 * message gives the first member's reason); errors of the search or the
 * replays other than a blocked route. A member without a route is not an
 * error: member_error says why. */
int zm_ensemble_route(const zm_ens_request *q, zm_ens_result *out, zm_error *err);

/* The distributions, measures, feasibility and the choice of r again for
 * q's objective, risk and limit (the replays kept): another measure of
 * the same ensemble without planning again. */
void zm_ens_result_choose(const zm_ens_request *q, zm_ens_result *r);

void zm_ens_result_free(zm_ens_result *r); /* NULL or zeroed: nothing */

/* ---- the best departure under uncertainty ---------------------------------
 * The ensemble plan (zm_ensemble_route) at each departure of a window
 * (zermelo/depart_window.h's departures and its parallel pool; here one
 * departure at a time, each ensemble parallel over its members), and the
 * recommended departure. Every departure plans with the same members (read
 * once by the caller) and the same leg evaluator's configuration, response
 * models and land mask (zm_leg_evaluator_share). */

typedef struct zm_ens_window_request {
    /* The ensemble plan of every departure: members, control, risk,
     * exceedance limit, threads, refine; ens.route is the voyage and the
     * search (its t_depart_s is not used). The objective is the duration
     * (ZM_ENS_ARRIVAL) only. */
    zm_ens_request ens;
    double t_first_s, t_last_s, step_s; /* as zm_window_request's [Unix time, s] */
    /* ZM_WINDOW_RISK: the least risk measure (ens.risk) of the arrival
     * time, departure + the measure of the duration (mean, quantiles and
     * CVaR are translation equivariant: Artzner, Delbaen, Eber & Heath 1999,
     * Coherent measures of risk, Math. Finance 9(3):203-228, axiom T; the
     * quantile and CVaR, a tail's mean, shift with the sample);
     * ZM_WINDOW_DURATION: the least risk measure of the passage's duration;
     * ZM_WINDOW_ARRIVAL: the earliest P50 arrival. ZM_WINDOW_FUEL: ZM_EINVAL. */
    zm_window_objective objective;
} zm_ens_window_request;

/* One departure's ensemble figures: those of its chosen candidate. */
typedef struct zm_ens_departure {
    int planned;                             /* the ensemble ran (zm_window's dep[i].rc == ZM_OK) */
    int chosen;                              /* result.chosen */
    double measure_s;                        /* the risk measure of the duration [s] */
    double p50_arrival_s, measure_arrival_s; /* departure + P50, + measure [Unix time] */
    double p_exceedance;
    int feasible;         /* p_exceedance within ens.max_exceedance_probability */
    zm_ens_result result; /* the whole ensemble at this departure (planned); the chosen
                             candidate's planned voyage is moved to the window's
                             dep[i].voyage */
} zm_ens_departure;

typedef struct zm_ens_window {
    /* the departures in time order: dep[i].voyage the chosen candidate as
     * planned on the control, has_risk_value 1 and risk_value its measure of
     * the duration [s]; best and runner_up by the objective above (the
     * window's own recommendation replaced), why */
    zm_window window;
    zm_ens_departure *ens; /* window.n */
    int any_feasible;      /* 0: no departure's choice met the limit: best has the least
                              exceedance probability, then the objective */
} zm_ens_window;

/* Plans the ensemble at every departure and recommends one: the least of
 * the objective among departures whose chosen candidate keeps its
 * exceedance probability within the limit (ties, to 1 s, to the earlier
 * departure); none: the least exceedance probability, then the objective.
 * Errors as zm_depart_window's and zm_ensemble_route's; a departure with no
 * route on any member (or whose chosen route is blocked on the control) is
 * recorded, not an error. Free out with zm_ens_window_free. */
int zm_ens_depart_window(const zm_ens_window_request *q, zm_ens_window *out, zm_error *err);
void zm_ens_window_free(zm_ens_window *w); /* NULL or zeroed: nothing */

#ifdef __cplusplus
}
#endif
#endif
