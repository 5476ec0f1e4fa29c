/* Internal to src/routing: what the grid search and its waiting
 * (route_graph.c), the weight searches of minimum fuel and the Pareto front
 * (route_fuel.c) and the baselines (route_baseline.c) share.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ROUTING_ROUTE_PLAN_H
#define ZERMELO_ROUTING_ROUTE_PLAN_H

#include <time.h>

#include "zermelo/leg.h"
#include "zermelo/route.h"

/* Waiting out weather at a leg's start: in steps of step_s, up to max_s
 * [s] (max_s 0: no waiting). */
typedef struct zm_wait_policy {
    double step_s, max_s;
} zm_wait_policy;

/* Grids finer than this [deg] are first searched coarser, then within a
 * corridor of the coarse route (route_graph.c); minimum fuel's weight
 * search has a level at it (route_fuel.c). */
#define ZM_CORRIDOR_BELOW_DEG 0.25

/* The grid search through q's waypoints with the cost time (lambda < 0)
 * or fuel + lambda time [kg/s], the voyage named `name`; adds its counts
 * to stats. */
int zm_route_plan(const zm_route_request *q, double lambda, const char *name, zm_voyage *v,
                  zm_route_stats *stats, zm_error *err);

/* Appends to v the leg `leg` (its end points, departure and nominal
 * setting) judged as the search judged it: in cascade mode at first_setting
 * or, where blocked, the lower settings, and after a wait (w) all settings
 * from the nominal one down; otherwise at first_setting alone. When the
 * leg is sailed below the nominal setting or after a wait, the leg says
 * why; a leg blocked at every setting is ZM_ENOTATTAINABLE, its message
 * saying by what, where and when. */
int zm_route_append_leg(const zm_leg_evaluator *ev, const zm_wait_policy *w, int cascade,
                        const zm_leg_request *leg, int first_setting, zm_voyage *v, zm_error *err);

/* Replaces v by a baseline (great circle, rhumb line) through the same
 * waypoints that beats it: minimum time (eta_s <= 0) at the highest
 * setting; minimum fuel at each setting that arrives by eta_s. */
void zm_route_keep_best_baseline(const zm_route_request *q, double eta_s, zm_voyage *v);

/* Seconds since t0 (CLOCK_MONOTONIC). */
double zm_route_since(const struct timespec *t0);

#endif
