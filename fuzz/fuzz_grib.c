/* libFuzzer harness: the GRIB reader (structural check, then ecCodes via
 * zm_read_grib, unguarded: a crash inside ecCodes shows here as a finding;
 * in the program the guarded child turns it into "FILE is damaged").
 * SPDX-License-Identifier: MIT */
#include "fuzz_common.h"

#include "../src/weather/file_check.h"
#include "../src/weather/weather_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    zm_error err = {0};
    zm_check_grib_bytes("fuzz", data, size, &err);
    const char *path = fuzz_file(data, size, "grib");
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    if (zm_read_grib(path, NULL, &f, &n, &w, &err) == ZM_OK) {
        for (int k = 0; k < n; k++)
            zm_field_free(&f[k]);
        free(f);
    }
    return 0;
}
