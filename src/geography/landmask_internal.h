/* The land mask's segment walk without its open-water shortcut, for the
 * tests that check the shortcut gives the walk's verdict. Private to the
 * library.
 * SPDX-License-Identifier: MIT */
#ifndef ZM_LANDMASK_INTERNAL_H
#define ZM_LANDMASK_INTERNAL_H

#include "zermelo/geography.h"

/* zm_landmask_segment by walking every cell the segment touches */
zm_geo_status zm_landmask_segment_walk(const zm_landmask *m, double lat1_deg, double lon1_deg,
                                       double lat2_deg, double lon2_deg, double safety_m,
                                       double *block_lat_deg, double *block_lon_deg);

#endif
