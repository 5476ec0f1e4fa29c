/* Range warnings of Fujiwara's wind regression (wind.c): a ship outside the
 * merchant-ship proportions it was fitted to, or with inconsistent areas,
 * is warned about; the ISO example ship and a coefficient table are not.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <string.h>

/* The ISO 15016 Fujiwara class's example ship (test_wind.c; Fujiwara et al. 2005). */
static zm_windage iso_ship(void)
{
    zm_windage w = {.loa_m = 180.0, .beam_m = 28.0, .frontal_area_m2 = 1200.0,
                    .lateral_area_m2 = 2800.0, .superstructure_lateral_area_m2 = 850.0,
                    .lateral_centroid_x_m = 5.0, .lateral_centroid_height_m = 15.0,
                    .bridge_height_m = 45.0, .blendermann_type = 2, .wind_height_m = 10.0};
    return w;
}

static int has(const zm_warnings *w, const char *s)
{
    for (int i = 0; i < w->count; i++)
        if (strstr(w->text[i], s))
            return 1;
    return 0;
}

Test(wind_range, fujiwara_range_warnings)
{
    zm_windage w = iso_ship();
    zm_warnings warn = {0};
    zm_windage_range_warnings(&w, "example", &warn);
    cr_assert_eq(warn.count, 0, "%s", warn.count ? warn.text[0] : "");
    /* B/L 0.3 (the case) and 0.08: outside. */
    const double beams[] = {54.0, 14.4};
    for (int i = 0; i < 2; i++) {
        w = iso_ship();
        w.beam_m = beams[i];
        zm_warnings_clear(&warn);
        zm_windage_range_warnings(&w, "cond x", &warn);
        cr_assert_eq(warn.count, 1);
        cr_assert(has(&warn, "cond x: B/L_OA =") && has(&warn, "Fujiwara"), "%s", warn.text[0]);
    }
    /* Inconsistent areas and heights. */
    w = iso_ship();
    w.superstructure_lateral_area_m2 = 3000;
    w.lateral_centroid_height_m = 50;
    zm_warnings_clear(&warn);
    zm_windage_range_warnings(&w, "c", &warn);
    cr_assert_eq(warn.count, 2);
    cr_assert(has(&warn, "A_OD") && has(&warn, "H_C"));
    /* A coefficient table replaces the regression: no warning. */
    w = iso_ship();
    w.beam_m = 54.0;
    zm_table t;
    memset(&t, 0, sizeof t);
    w.coefficients = &t;
    zm_warnings_clear(&warn);
    zm_windage_range_warnings(&w, "c", &warn);
    cr_assert_eq(warn.count, 0);
}
