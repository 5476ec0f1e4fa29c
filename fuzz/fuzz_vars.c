/* libFuzzer harness: the vars file of --vars (cli_var_overrides; its
 * messages go to stderr, closed here).
 * SPDX-License-Identifier: MIT */
#include "fuzz_common.h"

#include "../src/cli/cli.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int quiet;
    if (!quiet && getenv("FUZZ_VERBOSE") == NULL) {
        quiet = 1;
        if (!freopen("/dev/null", "w", stderr))
            abort();
    }
    const char *path = fuzz_file(data, size, "vars");
    cli_opt file = {0};
    file.name = "vars";
    file.takes_value = 1;
    file.value = path;
    file.count = 1;
    zm_var_override ov[ZM_ROLE_COUNT * 2];
    int nov = 0;
    cli_var_overrides("fuzz", NULL, &file, ov, (int)(sizeof ov / sizeof ov[0]), &nov);
    return 0;
}
