/* Time options of every subcommand (--depart, --eta, --at): ISO 8601 UTC
 * times parsed by the library (zermelo/isotime.h), errors printed with the
 * option's name.
 * SPDX-License-Identifier: MIT */
#include "time_option.h"

#include <stdio.h>

#include "cli.h"
#include "zermelo/isotime.h"

int cli_time(const char *cmd, const char *opt, const char *text, double *t_s)
{
    char why[300];
    if (zm_iso_time_parse(text, t_s, why, sizeof why) == 0)
        return EXIT_OK;
    fprintf(stderr, "zermelo %s: option '--%s': %s\n", cmd, opt, why);
    return EXIT_USAGE;
}
