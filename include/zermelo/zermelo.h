/* Zermelo: ship weather-routing optimiser — umbrella header.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_H
#define ZERMELO_H

#include "zermelo/audit.h"
#include "zermelo/engine.h"
#include "zermelo/error.h"
#include "zermelo/forecast.h"
#include "zermelo/geography.h"
#include "zermelo/hull.h"
#include "zermelo/isochrone.h"
#include "zermelo/leg.h"
#include "zermelo/manoeuvring.h"
#include "zermelo/model_cache.h"
#include "zermelo/propeller.h"
#include "zermelo/refine.h"
#include "zermelo/resistance.h"
#include "zermelo/response.h"
#include "zermelo/response_cache.h"
#include "zermelo/route.h"
#include "zermelo/route_io.h"
#include "zermelo/route_search.h"
#include "zermelo/seakeeping.h"
#include "zermelo/seapath.h"
#include "zermelo/seastate.h"
#include "zermelo/speed.h"
#include "zermelo/surroundings.h"
#include "zermelo/ship.h"
#include "zermelo/synth.h"
#include "zermelo/table.h"
#include "zermelo/tempfiles.h"
#include "zermelo/track.h"
#include "zermelo/types.h"
#include "zermelo/waves.h"
#include "zermelo/voyage.h"
#include "zermelo/wind.h"

#define ZM_VERSION "0.1.0"

#endif
