/* Internal to src/routing: the --via loop, shared by the grid search
 * (route_graph.c) and the isochrones (isochrone.c): the segments between a
 * request's waypoints (departure, via points, destination) planned one
 * after the other, each method plugged in as a segment planner.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ROUTING_SEGMENTS_H
#define ZERMELO_ROUTING_SEGMENTS_H

#include "zermelo/route.h"

/* Plans segment k (0 .. nvia of the whole request): a request without via
 * points, from the previous waypoint to the next (or the destination),
 * leaving when the previous segment arrived; appends its legs to v (at
 * least one). ctx is the planner's own. */
typedef int (*zm_segment_planner)(void *ctx, int k, const zm_route_request *segment, zm_voyage *v,
                                  zm_error *err);

/* The voyage through q's waypoints, named `name`: its segments planned in
 * turn by plan_one into v, each leaving where and when the last leg so far
 * arrives, then the totals summed (zm_voyage_totals). An error of a
 * segment, where q has via points, is prefixed with the segment ("segment
 * 2 of 3 (to waypoint 44.000,-30.000): ..."); a segment that adds no leg
 * (its waypoint repeats the previous one) is ZM_EINVAL. On error v is
 * freed. */
int zm_route_segments(const zm_route_request *q, const char *name, zm_segment_planner plan_one,
                      void *ctx, zm_voyage *v, zm_error *err);

#endif
