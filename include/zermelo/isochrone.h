/* Minimum-time routing by modified isochrones with sector pruning (Hagiwara
 * 1989; Hagiwara & Spaans 1987): the method with continuous headings, and the
 * cross-check of the grid search (route.h). Every leg is judged by the leg
 * evaluator, as in the grid search.
 * Layer: routing
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ISOCHRONE_H
#define ZERMELO_ISOCHRONE_H

#include "zermelo/error.h"
#include "zermelo/route.h"
#include "zermelo/voyage.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Parameters of the isochrone method. Zero (memset) asks for the default,
 * derived from the request's resolution_deg (r, as a distance
 * r_m = r x 60 nm) and the voyage's geodesic length S_m:
 *
 * time_step_s     the time between isochrones, dt = 2 r_m / v_ref, v_ref the
 *                 ship's contract service speed (the ship file's
 *                 service_speed_kn; when it is absent, the calm speed bound of
 *                 the evaluator): each step is about as long as a long grid
 *                 edge at the same resolution (a 16-direction knight move
 *                 is 2.2 cells).
 * sector_rad      the angular width of a sector seen from the departure,
 *                 r_m / S_m: at the destination a sector is r_m wide, as a
 *                 grid cell; clamped to [0.05, 5] deg.
 * cone_half_rad   sectors cover this much on either side of the geodesic's
 *                 initial azimuth; points beyond are dropped. Default 60 deg.
 *                 The departure fans out headings over the whole cone.
 * heading_spread_rad  every other front point fans out headings over this
 *                 much on either side of its own course (the azimuth it
 *                 arrived on), so that a route bent by weather or a coast may
 *                 keep turning; default 30 deg. The azimuth to the
 *                 destination is added when it lies outside the fan.
 * heading_step_rad    the increment between headings of the fan; default 2 deg.
 * max_steps       isochrones computed before the search gives up:
 *                 3 S_m / (v_ref dt) + 20.
 *
 * Defaults are filled into the struct passed to zm_route_isochrone when its
 * `used` pointer is not NULL. */
typedef struct zm_isochrone_opts {
    double time_step_s;
    double sector_rad;
    double cone_half_rad;
    double heading_spread_rad;
    double heading_step_rad;
    int max_steps;
} zm_isochrone_opts;

/* Minimum-time route at the evaluator's settings by modified isochrones.
 * From the departure at t_depart_s, every isochrone k (all front points at
 * about t_depart_s + k dt) fans out headings; each is sailed for dt along
 * the geodesic with the leg evaluator (forecast at the time the ship is
 * there; setting 0 first, lower settings where a higher one is blocked by a
 * setting-dependent reason: seakeeping, steering, too slow, no headway,
 * i.e. voluntary speed reduction; blocked legs are dropped). The new front is
 * pruned by sectors of bearing from the departure, keeping in each the point
 * farthest (geodesic distance) from the departure. A leg straight to the
 * destination is tried from every front point within reach, and the search
 * stops once an isochrone lies later than the best arrival found (so that
 * the arrival is the earliest over the isochrones computed). Each front
 * point keeps the exact time the evaluator gave it (the next leg's length is
 * chosen to reach the nominal isochrone time; pruning compares distances
 * extrapolated to it).
 *
 * req: the request as for zm_route_min_time; resolution_deg sets the
 * defaults above, neighbourhood, margin_deg and max_sog_mps are ignored.
 * With via points, one search per segment, each leaving when the previous
 * one arrives (as the grid search); stats are summed over them.
 * opts: NULL or zeros for the defaults; `used` (may be NULL) receives the
 * parameters actually used (of the first segment). v: the route by back-pointers, its legs
 * re-evaluated by the leg evaluator (totals from the legs); name "minimum
 * time (isochrones)". stats: expansions = front points expanded,
 * edges_evaluated = legs evaluated, nlat = isochrones computed, nlon =
 * sectors, searches = 1.
 * Errors: ZM_EINVAL / ZM_ERANGE for bad parameters or positions;
 * ZM_ENOTATTAINABLE when no front point is left (the message names the
 * commonest reason, the region and the first time) or no isochrone reaches
 * the destination within max_steps; errors of the leg evaluator. */
int zm_route_isochrone(const zm_route_request *req, const zm_isochrone_opts *opts,
                       zm_isochrone_opts *used, zm_voyage *v, zm_route_stats *stats,
                       zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
