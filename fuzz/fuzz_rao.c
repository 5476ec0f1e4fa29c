/* libFuzzer harness: the RAO table CSV (zm_rao_table_load).
 * SPDX-License-Identifier: MIT */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file(data, size, "csv");
    zm_rao_table *t = NULL;
    zm_error err = {0};
    if (zm_rao_table_load(path, &t, &err) == ZM_OK)
        zm_rao_table_destroy(t);
    return 0;
}
