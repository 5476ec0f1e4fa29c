/* Internal to src/routing: what the ensemble router (ensemble_route.c) and
 * its scenario refinement (ens_refine.c) share.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ROUTING_ENS_INTERNAL_H
#define ZERMELO_ROUTING_ENS_INTERNAL_H

#include "zermelo/ensemble_route.h"

/* A track to sail: n points, each segment cut into legs of at most leg_m. */
typedef struct zm_ens_track {
    int n;
    const double *lat_deg, *lon_deg;
    double leg_m;
} zm_ens_track;

/* The replay's summary of a sailed voyage, and of a blocked one. */
void zm_ens_replay_of(const zm_voyage *v, zm_ens_replay *r);
void zm_ens_replay_blocked(zm_ens_replay *r);

/* Sails t through ev (zm_route_polyline at setting 0 with its reductions
 * and waits) into r; blocked is not an error. keep (may be NULL): the
 * voyage, when not blocked (the caller frees it). */
int zm_ens_sail(const zm_leg_evaluator *ev, const zm_ens_track *t, double t_depart_s,
                double max_wait_s, zm_ens_replay *r, zm_voyage *keep, zm_error *err);

/* ZM_ENS_MIN_FUEL (ens_fuel.c). The evaluator at setting `at` alone
 * (base's configuration, built, not cached) into k->fitted_ev, with
 * has_fitted, fitted and fitted_fallback (the first of base's settings
 * below it). */
int zm_ens_fitted_build(const zm_leg_evaluator *base, const zm_engine_setting *at,
                        zm_ens_candidate *k, zm_error *err);
/* k->setting from the planned voyage v (planned by evp, which shares
 * base's configuration): each leg's setting (zm_route_leg_setting), the
 * legs none reproduces at the value they show (zm_ens_fitted_build),
 * k->unmatched those neither reproduces; a leg reduced in the plan one rung
 * up (ensemble_route.h). */
int zm_ens_schedule_of(const zm_leg_evaluator *base, const zm_leg_evaluator *evp,
                       const zm_voyage *v, zm_ens_candidate *k, zm_error *err);
/* Sails k's track (one leg per segment) through ev at k->setting, fev
 * (k->fitted_ev shared on ev's forecast; NULL without) for the fitted
 * legs, with reductions and waits (max_wait_s, in steps of wait_step_s, 0:
 * 3 h) as zm_ens_sail; blocked is not an error. */
int zm_ens_sail_schedule(const zm_leg_evaluator *ev, const zm_leg_evaluator *fev,
                         const zm_ens_candidate *k, double t_depart_s, double max_wait_s,
                         double wait_step_s, zm_ens_replay *r, zm_voyage *keep, zm_error *err);

/* Fills c's distributions, shares, measures and feasibility from its
 * replays (q's objective, risk and limit; r's levels). */
void zm_ens_summarise(const zm_ens_request *q, const zm_ens_result *r, zm_ens_candidate *c);

/* The recommended candidate of r (ensemble_route.h); *any_feasible. */
int zm_ens_choose(const zm_ens_result *r, int *any_feasible);

/* zm_ens_request.refine: ens_refine.c. ev: the members' evaluators. */
int zm_ens_refine(const zm_ens_request *q, const zm_leg_evaluator *const *ev, zm_ens_result *r,
                  zm_error *err);

#endif
