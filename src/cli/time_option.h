/* Time options on the command line: ISO 8601 UTC times (zermelo/isotime.h:
 * UTC seconds since 1970-01-01 inside, "2023-07-20T10:00:00Z" outside).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_CLI_TIME_OPTION_H
#define ZERMELO_CLI_TIME_OPTION_H

#include "zermelo/isotime.h"

/* cli_number's sibling: parses option --OPT's text, printing
 * "zermelo CMD: option '--OPT': ..." and returning EXIT_USAGE on error. */
int cli_time(const char *cmd, const char *opt, const char *text, double *t_s);

#endif
