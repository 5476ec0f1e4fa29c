/* libFuzzer harness: the ship-file parser (zm_ship_load).
 * SPDX-License-Identifier: MIT */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file(data, size, "ship");
    zm_ship *s = NULL;
    zm_warnings w = {0};
    zm_error err = {0};
    if (zm_ship_load(path, &s, &w, &err) == ZM_OK)
        zm_ship_destroy(s);
    return 0;
}
