/* libFuzzer harness: the track readers (CSV, GPX, RTZ, GeoJSON where the
 * build knows it): the first byte picks the format and the strict or
 * skip-bad mode, the rest is the file.
 * SPDX-License-Identifier: MIT */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    static const char *ext[] = {"csv", "gpx", "rtz", "geojson"};
    const char *path = fuzz_file(data + 1, size - 1, ext[data[0] % 4]);
    zm_track_options o = {0};
    o.skip_bad = (data[0] >> 2) & 1;
    zm_track t = {0};
    zm_track_problem p;
    zm_error err = {0};
    if (zm_track_read(path, &o, &t, &p, &err) == ZM_OK)
        zm_track_free(&t);
    return 0;
}
