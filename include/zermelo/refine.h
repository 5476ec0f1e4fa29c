/* Continuous refinement of a planned route with NLopt: the turning points
 * of a grid route moved across the track and, for minimum fuel, the engine
 * setting of each leg made continuous, every candidate judged by the leg
 * evaluator (land, depth, seakeeping, forecast coverage, deadline); the
 * result replaces the route only when it is feasible and better.
 * Layer: routing
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_REFINE_H
#define ZERMELO_REFINE_H

#include "zermelo/error.h"
#include "zermelo/leg.h"
#include "zermelo/voyage.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum zm_refine_objective {
    ZM_REFINE_TIME = 0, /* earliest arrival, each leg at its own setting */
    ZM_REFINE_FUEL      /* fuel + lambda * duration, arriving by eta_s */
} zm_refine_objective;

typedef struct zm_refine_opts {
    zm_refine_objective objective;
    double eta_s;           /* ZM_REFINE_FUEL: arrival deadline (UTC s); <= 0: none */
    double lambda_kg_per_s; /* ZM_REFINE_FUEL: weight of time, >= 0 (0: fuel alone) */
    double radius_m;        /* largest move of a turning point across the track
                               (0: the median leg length of the voyage, about a cell) */
    double simplify_m;      /* grid nodes within this of the chord between turning
                               points are merged away (0: half the median leg length) */
    double max_leg_m;       /* refined legs are cut into pieces no longer than this
                               (0: the longest leg of the voyage) */
    int max_evals;          /* route evaluations (0: 40 per variable, at most 1500) */
    double max_time_s;      /* wall-time budget (0: none; a budget makes the result
                               depend on the machine's speed, so it is off by default) */
    int fixed_settings;     /* ZM_REFINE_FUEL: 1 keeps every leg at its setting
                               (positions only); 0 (default): continuous settings */
} zm_refine_opts;

/* What the refinement did. before/after are the objective (s for time, kg
 * for fuel + lambda * time); after == before when the route was kept. */
typedef struct zm_refine_stats {
    double before, after;
    double duration_before_s, duration_after_s;
    double fuel_before_kg, fuel_after_kg;
    int legs_before, legs_after;
    int turning_points;     /* interior waypoints the optimiser moved */
    int variables;
    int evaluations;        /* candidate routes judged by the optimiser */
    int legs_evaluated;     /* leg-evaluator calls (a candidate re-sails only from its
                               first changed piece on) */
    int nlopt_result;       /* nlopt_result of the run */
    int improved;           /* 1: the voyage was replaced */
    double wall_s;
} zm_refine_stats;

/* Sets the defaults (objective time, everything automatic). */
void zm_refine_opts_init(zm_refine_opts *o);

/* Refines voyage v, planned with evaluator ev (its legs contiguous in time,
 * each sailed at one of ev's settings — the setting of every leg is found
 * by re-evaluating it, and a leg that matches none is ZM_EINVAL).
 *
 * Turning points: consecutive legs at the same setting whose nodes lie
 * within simplify_m of the chord are merged (Douglas-Peucker); a merged leg
 * that the evaluator blocks is split back into its nodes. Variables: each
 * interior turning point moves along the geodesic perpendicular to the
 * route there, by at most radius_m either side; for ZM_REFINE_FUEL each
 * leg also gets a continuous setting u in [0, nsettings - 1]: the leg is
 * sailed at setting floor(u) for the first 1 - frac(u) of its length and at
 * the next lower setting for the rest (a change of setting at a point of
 * the leg, so that a fraction of a step is sailed exactly by the evaluator,
 * which knows only its discrete settings). ZM_REFINE_TIME keeps each leg's
 * setting (the higher ones are blocked there or it would not have been
 * reduced).
 *
 * Method: NLopt's Subplex (NLOPT_LN_SBPLX; Rowan 1990), derivative-free
 * and driven only by comparisons of the objective, so that a blocked
 * candidate is given a value worse than any feasible one (by how many legs
 * are blocked, and by how late it arrives) rather than a smooth constraint
 * the evaluator cannot provide. Deterministic for a given voyage and
 * options (no time budget).
 *
 * Never worse: the best candidate is sailed again leg by leg and replaces v
 * only if no leg is blocked, it arrives by eta_s (fuel) and its objective is
 * lower than v's; otherwise v is left as it was. Either way a note in
 * v->warnings states the result. st may be NULL. Errors: ZM_EINVAL (bad
 * options, a leg that matches no setting), ZM_ENOMEM, NLopt failures, and
 * the evaluator's own errors; v is unchanged on error. */
int zm_route_refine(const zm_leg_evaluator *ev, const zm_refine_opts *opts, zm_voyage *v,
                    zm_refine_stats *st, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
