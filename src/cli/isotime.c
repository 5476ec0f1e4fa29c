/* ISO 8601 UTC times for every subcommand: parsing with messages that name
 * the text, and formatting.
 * SPDX-License-Identifier: MIT */
#include "isotime.h"

#include <stdio.h>

#include "cli.h"
#include "zermelo/track.h"

int iso_time_parse(const char *text, double *t_s, char *why, size_t why_len)
{
    return zm_iso_time_parse(text, t_s, why, why_len);
}

void iso_time_format(double t_s, char *buf, size_t len)
{
    zm_iso_time_format(t_s, buf, len);
}

int cli_time(const char *cmd, const char *opt, const char *text, double *t_s)
{
    char why[300];
    if (iso_time_parse(text, t_s, why, sizeof why) == 0)
        return EXIT_OK;
    fprintf(stderr, "zermelo %s: option '--%s': %s\n", cmd, opt, why);
    return EXIT_USAGE;
}
