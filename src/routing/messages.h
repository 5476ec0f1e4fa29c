/* Internal to src/routing: positions and times as the routing layer's
 * messages write them ("50.37 N 41.33 W", "2026-01-14T11:00Z"); apart from
 * blocks.c and leg.c, which both use them, so that those two do not call
 * each other.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ROUTING_MESSAGES_H
#define ZERMELO_ROUTING_MESSAGES_H

#include <stddef.h>

/* "50.37 N 41.33 W" (longitude wrapped to [-180, 180)); returns buf. */
const char *zm_format_position(char *buf, size_t n, double lat_deg, double lon_deg);

/* UTC seconds as "2026-01-14T11:00Z" ("?" if out of range); returns buf. */
const char *zm_format_utc_minute(char *buf, size_t n, double t_s);

#endif
