/* libFuzzer harness: ISO 8601 times (zm_iso_time_parse, as --depart and
 * tracks read them) and CF time units (zm_cftime_parse, as the netCDF
 * reader reads `units` and `calendar`): the input up to the first NUL is
 * the text, the rest the calendar.
 * SPDX-License-Identifier: MIT */
#include "fuzz_common.h"

#include <string.h>

#include "../src/weather/cftime.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 2);
    if (!s)
        return 0;
    memcpy(s, data, size);
    s[size] = s[size + 1] = '\0';
    const char *cal = s + strlen(s) + 1;
    double t;
    char why[128];
    zm_iso_time_parse(s, &t, why, sizeof why);
    zm_cftime cf;
    zm_error err = {0};
    zm_cftime_parse(s, cal, "fuzz", &cf, &err);
    free(s);
    return 0;
}
