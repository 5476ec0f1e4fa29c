/* Tests of the error path and warning list.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <string.h>

#include "zermelo/error.h"

Test(error, set_returns_code_and_formats)
{
    zm_error e;
    int rc = zm_error_set(&e, ZM_ERANGE, "key '%s' must be positive, got %g", "beam_m", -3.5);
    cr_assert_eq(rc, ZM_ERANGE);
    cr_assert_eq(e.code, ZM_ERANGE);
    cr_assert_str_eq(e.msg, "key 'beam_m' must be positive, got -3.5");
    zm_error_prefix(&e, "%s:%d: ", "a.ship", 14);
    cr_assert_str_eq(e.msg, "a.ship:14: key 'beam_m' must be positive, got -3.5");
    cr_assert_eq(zm_error_set(NULL, ZM_EIO, "x"), ZM_EIO);
}

Test(error, strerror_knows_every_code)
{
    const int codes[] = {ZM_OK, ZM_EINVAL, ZM_ERANGE, ZM_EIO, ZM_EPARSE, ZM_ENOMEM, ZM_ENOCONV,
                         ZM_ENOTATTAINABLE, ZM_EDAMAGED};
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++)
        cr_assert_str_neq(zm_strerror(codes[i]), "unknown error");
    cr_assert_str_eq(zm_strerror(-999), "unknown error");
}

Test(error, warnings_deduplicate_and_count_overflow)
{
    zm_warnings w = {0};
    zm_warn(&w, "Fn %.2f beyond %.2f", 0.45, 0.40);
    zm_warn(&w, "Fn %.2f beyond %.2f", 0.45, 0.40);
    cr_assert_eq(w.count, 1);
    for (int i = 0; i < ZM_MAX_WARNINGS + 3; i++)
        zm_warn(&w, "w%d", i);
    cr_assert_eq(w.count, ZM_MAX_WARNINGS);
    cr_assert_eq(w.dropped, 4);
    zm_warn(NULL, "ignored");
}
