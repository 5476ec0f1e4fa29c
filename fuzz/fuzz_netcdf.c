/* libFuzzer harness: the netCDF forecast reader (classic header check, then
 * netCDF-C/HDF5 and the direct chunk reader via zm_read_netcdf, unguarded).
 * SPDX-License-Identifier: MIT */
#include "fuzz_common.h"

#include "../src/weather/file_check.h"
#include "../src/weather/weather_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    zm_error err = {0};
    zm_check_netcdf_classic_bytes("fuzz", data, size, size, &err);
    const char *path = fuzz_file(data, size, "nc");
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    if (zm_read_netcdf(path, NULL, &f, &n, &w, &err) == ZM_OK) {
        for (int k = 0; k < n; k++)
            zm_field_free(&f[k]);
        free(f);
    }
    return 0;
}
