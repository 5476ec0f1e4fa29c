/* zermelo route --ensemble --depart-window (route_enswin.c): the ensemble
 * plan at each departure of the window and the recommended departure.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_CLI_ROUTE_ENSWIN_H
#define ZERMELO_CLI_ROUTE_ENSWIN_H

#include "route_ensemble.h"

/* The ensemble (a's members, risk, limit) at each departure of w
 * (objective: arrival, duration or risk; fuel is refused before any work
 * by cli_ensemble_options); prints the table (or JSON keys "departures"
 * and "route"), writes the recommended departure's chosen route to --out
 * and, with a->report, the report (cli_enswin_report). Returns the exit
 * code. */
int cli_route_ensemble_window(const cli_ens_args *a, const cli_window *w);

#endif
