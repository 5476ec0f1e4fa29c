/* Tests of the Wageningen B-series polynomials, their Reynolds correction,
 * the blade Reynolds number and the K_T/K_Q table path.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "zermelo/propeller.h"

static zm_open_water bs(int Z, double A, double PD, double J)
{
    zm_open_water ow = {0};
    zm_error e = {0};
    int rc = zm_bseries(Z, A, PD, J, 0, &ow, NULL, &e);
    cr_assert_eq(rc, ZM_OK, "%s", e.msg);
    return ow;
}

static int has_warning(const zm_warnings *w, const char *needle)
{
    for (int i = 0; i < w->count; i++)
        if (strstr(w->text[i], needle))
            return 1;
    return 0;
}

/* Kuiper's (1992) printed K_T and 10 K_Q tables (B2-30, B3-40) [PUB] and
 * the B4-70 [CALC] values are data: tests/cases/bseries.case, read by
 * test_cases.c. */

/* eta0 = J K_T / (2 pi K_Q) at every J (B4-70, P/D 1.0). */
Test(propeller, eta0_is_j_kt_over_2pi_kq)
{
    for (int i = 0; i < 6; i++) {
        double J = 0.2 * i;
        zm_open_water ow = bs(4, 0.70, 1.0, J);
        cr_assert(fabs(ow.eta0 - J * ow.kt / (2 * M_PI * ow.kq)) < 1e-15);
    }
}

/* Oosterveld & van Oossanen (1975) Reynolds correction, convention check
 * [CALC]: with x = log10(Rn) - 0.301 of the
 * real Rn, dK_T = -1.3e-5 and dK_Q = -2.5e-6 at Rn = 2e6 (J 0.6, P/D 1,
 * A 0.6, Z 4), given to 2 digits (tolerance half a unit of the second). The
 * wrong log10(Rn/1e6) convention would give dK_T = -2.1e-3 there. */
Test(propeller, reynolds_correction_vanishes_at_2e6)
{
    zm_open_water base = bs(4, 0.6, 1.0, 0.6), just = {0}, at = {0};
    cr_assert_eq(zm_bseries(4, 0.6, 1.0, 0.6, 2e6 * (1 + 1e-12), &just, NULL, NULL), ZM_OK);
    double dkt = just.kt - base.kt, dkq = just.kq - base.kq;
    cr_assert(fabs(dkt - (-1.3e-5)) < 5e-7, "dK_T %.3g", dkt);
    cr_assert(fabs(dkq - (-2.5e-6)) < 5e-8, "dK_Q %.3g", dkq);
    /* applied only above 2e6: exactly 2e6 is the uncorrected polynomial */
    cr_assert_eq(zm_bseries(4, 0.6, 1.0, 0.6, 2e6, &at, NULL, NULL), ZM_OK);
    cr_assert_eq(at.kt, base.kt);
    cr_assert_eq(at.kq, base.kq);
}

/* Full scale, Rn = 1e8, same point: regression against an independent Python
 * transcription of the correction made for this module (same formula, so
 * only double rounding separates them: 1e-12). Invariant: lower friction
 * at higher Rn raises K_T a little, lowers K_Q and raises eta0. */
Test(propeller, reynolds_correction_full_scale)
{
    zm_open_water base = bs(4, 0.6, 1.0, 0.6), ow = {0};
    cr_assert_eq(zm_bseries(4, 0.6, 1.0, 0.6, 1e8, &ow, NULL, NULL), ZM_OK);
    cr_assert(fabs((ow.kt - base.kt) - 0.0009388299305218246) < 1e-12);
    cr_assert(fabs((ow.kq - base.kq) - (-0.0014227597099054617)) < 1e-12);
    cr_assert_gt(ow.kt, base.kt);
    cr_assert_lt(ow.kq, base.kq);
    cr_assert_gt(ow.eta0, base.eta0);
}

/* Rn = c_0.75 sqrt(V_A^2 + (0.75 pi n D)^2)/nu, c_0.75 = 2.073 (A_E/A_0) D/Z
 * (Oosterveld & van Oossanen 1975), evaluated by hand for D 6.5 m, A 0.55,
 * Z 4, V_A 6 m/s, n 1.6 rev/s, nu 1.18831e-6 (ITTC sea water 15 C): 3.93345e7. */
Test(propeller, reynolds_number_formula)
{
    zm_propeller p = {.diameter_m = 6.5, .pitch_ratio = 0.8, .area_ratio = 0.55, .blades = 4};
    double Rn = zm_propeller_reynolds(&p, 6.0, 1.6, 1.18831e-6);
    cr_assert(fabs(Rn / 39334484.149360955 - 1) < 1e-12, "Rn %.9g", Rn);
    /* invalid inputs give NaN, not a number that looks right */
    cr_assert(isnan(zm_propeller_reynolds(&p, 6.0, 1.6, 0)));
    cr_assert(isnan(zm_propeller_reynolds(NULL, 6.0, 1.6, 1e-6)));
    p.diameter_m = 0;
    cr_assert(isnan(zm_propeller_reynolds(&p, 6.0, 1.6, 1e-6)));
}

/* zm_propeller_open_water without a table = B-series at the Rn of the point. */
Test(propeller, open_water_uses_reynolds)
{
    zm_propeller p = {.diameter_m = 6.5, .pitch_ratio = 0.8, .area_ratio = 0.55, .blades = 4};
    double n = 1.6, va = 6.0, nu = 1.18831e-6, J = va / (n * p.diameter_m);
    zm_open_water a = {0}, b = {0};
    zm_warnings w = {0};
    cr_assert_eq(zm_propeller_open_water(&p, J, va, n, nu, &a, &w, NULL), ZM_OK);
    cr_assert_eq(zm_bseries(4, 0.55, 0.8, J, zm_propeller_reynolds(&p, va, n, nu), &b, NULL, NULL),
                 ZM_OK);
    cr_assert_eq(a.kt, b.kt);
    cr_assert_eq(a.kq, b.kq);
    cr_assert_eq(w.count, 0, "in-range propeller warned: %s", w.text[0]);
    zm_open_water c = bs(4, 0.55, 0.8, J);
    cr_assert_neq(a.kq, c.kq); /* the correction is really applied */
}

/* Table path: linear in J between rows (columns J, KT, KQ), end values held
 * with a warning outside. Values are arbitrary round numbers. */
Test(propeller, table_path)
{
    const double d[] = {0.0, 0.40, 0.050, 0.5, 0.25, 0.035, 1.0, 0.05, 0.012};
    zm_table *t = NULL;
    zm_error e = {0};
    cr_assert_eq(zm_table_create(3, 3, d, &t, &e), ZM_OK, "%s", e.msg);
    zm_propeller p = {.diameter_m = 5, .pitch_ratio = 0.8, .area_ratio = 0.55, .blades = 4,
                      .kt_kq = t};
    zm_open_water ow = {0};
    zm_warnings w = {0};
    cr_assert_eq(zm_propeller_open_water(&p, 0.75, 5, 1.5, 1.18831e-6, &ow, &w, &e), ZM_OK);
    cr_assert(fabs(ow.kt - 0.15) < 1e-15);
    cr_assert(fabs(ow.kq - 0.0235) < 1e-15);
    cr_assert(fabs(ow.eta0 - 0.75 * 0.15 / (2 * M_PI * 0.0235)) < 1e-14);
    cr_assert_eq(w.count, 0);
    cr_assert_eq(zm_propeller_open_water(&p, 1.3, 5, 1.5, 1.18831e-6, &ow, &w, &e), ZM_OK);
    cr_assert_eq(ow.kt, 0.05);
    cr_assert_eq(ow.kq, 0.012);
    cr_assert(has_warning(&w, "outside the K_T/K_Q table"));
    /* the table is used whatever the geometry (no B-series checks) */
    p.diameter_m = 0;
    cr_assert_eq(zm_propeller_open_water(&p, 0.5, 5, 1.5, 0, &ow, NULL, &e), ZM_OK);
    cr_assert(fabs(ow.kt - 0.25) < 1e-15);
    zm_table_destroy(t);

    /* a table without a K_Q column is refused */
    const double d2[] = {0.0, 0.4, 1.0, 0.05};
    cr_assert_eq(zm_table_create(2, 2, d2, &t, &e), ZM_OK);
    p.kt_kq = t;
    cr_assert_eq(zm_propeller_open_water(&p, 0.5, 5, 1.5, 1e-6, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "KQ"), "%s", e.msg);
    zm_table_destroy(t);
}

/* Range of the series (Oosterveld & van Oossanen 1975): warnings, not errors. */
Test(propeller, range_warnings)
{
    zm_open_water ow = {0};
    zm_warnings w = {0};
    cr_assert_eq(zm_bseries(4, 0.70, 1.0, 0.6, 0, &ow, &w, NULL), ZM_OK);
    cr_assert_eq(w.count, 0);
    cr_assert_eq(zm_bseries(8, 0.70, 1.0, 0.6, 0, &ow, &w, NULL), ZM_OK);
    cr_assert(has_warning(&w, "Z = 8"));
    cr_assert_eq(zm_bseries(4, 0.20, 1.0, 0.6, 0, &ow, &w, NULL), ZM_OK);
    cr_assert(has_warning(&w, "A_E/A_0 = 0.200"));
    cr_assert_eq(zm_bseries(4, 0.70, 1.6, 0.6, 0, &ow, &w, NULL), ZM_OK);
    cr_assert(has_warning(&w, "P/D = 1.600"));
    cr_assert_eq(zm_bseries(4, 0.70, 1.0, -0.1, 0, &ow, &w, NULL), ZM_OK);
    cr_assert(has_warning(&w, "negative advance ratio"));
    /* B4-70 P/D 1.0 passes zero thrust between J = 1.0 and 1.1 */
    zm_warnings w2 = {0};
    cr_assert_eq(zm_bseries(4, 0.70, 1.0, 1.1, 0, &ow, &w2, NULL), ZM_OK);
    cr_assert_lt(ow.kt, 0);
    cr_assert(has_warning(&w2, "K_T < 0"));
    /* the J warnings carry no value, so a sweep stores each once */
    for (int i = 0; i < 50; i++)
        zm_bseries(4, 0.70, 1.0, 1.1 + 0.01 * i, 0, &ow, &w2, NULL);
    cr_assert_eq(w2.count, 1);
    cr_assert_eq(w2.dropped, 0);
}

Test(propeller, bad_input)
{
    zm_open_water ow = {0};
    zm_error e = {0};
    cr_assert_eq(zm_bseries(4, 0.7, 1.0, NAN, 0, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "J"), "%s", e.msg);
    cr_assert_eq(zm_bseries(0, 0.7, 1.0, 0.5, 0, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "blades Z"), "%s", e.msg);
    cr_assert_eq(zm_bseries(4, 0.0, 1.0, 0.5, 0, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "A_E/A_0"), "%s", e.msg);
    cr_assert_eq(zm_bseries(4, 0.7, -1.0, 0.5, 0, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "P/D"), "%s", e.msg);
    cr_assert_eq(zm_bseries(4, 0.7, 1.0, 0.5, -5, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "Reynolds"), "%s", e.msg);
    cr_assert_eq(zm_bseries(4, 0.7, 1.0, 0.5, 0, NULL, NULL, &e), ZM_EINVAL);

    zm_propeller p = {.diameter_m = 0, .pitch_ratio = 0.8, .area_ratio = 0.55, .blades = 4};
    cr_assert_eq(zm_propeller_open_water(&p, 0.5, 5, 1.5, 1e-6, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "diameter"), "%s", e.msg);
    p.diameter_m = -2;
    cr_assert_eq(zm_propeller_open_water(&p, 0.5, 5, 1.5, 1e-6, &ow, NULL, &e), ZM_EINVAL);
    p.diameter_m = 5;
    p.blades = 0;
    cr_assert_eq(zm_propeller_open_water(&p, 0.5, 5, 1.5, 1e-6, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "blades"), "%s", e.msg);
    p.blades = 4;
    cr_assert_eq(zm_propeller_open_water(&p, NAN, 5, 1.5, 1e-6, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "J"), "%s", e.msg);
    cr_assert_eq(zm_propeller_open_water(&p, 0.5, 5, 1.5, 0, &ow, NULL, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "viscosity"), "%s", e.msg);
    cr_assert_eq(zm_propeller_open_water(NULL, 0.5, 5, 1.5, 1e-6, &ow, NULL, &e), ZM_EINVAL);
}

/* Bollard pull (J = 0): eta0 is 0, not NaN. Zero revolutions and speed give
 * Rn = 0, i.e. no correction. */
Test(propeller, bollard_and_standstill)
{
    zm_open_water ow = bs(4, 0.7, 1.0, 0.0);
    cr_assert_eq(ow.eta0, 0);
    zm_propeller p = {.diameter_m = 6, .pitch_ratio = 1.0, .area_ratio = 0.7, .blades = 4};
    zm_open_water st = {0};
    cr_assert_eq(zm_propeller_open_water(&p, 0, 0, 0, 1.18831e-6, &st, NULL, NULL), ZM_OK);
    cr_assert_eq(st.kt, ow.kt);
    cr_assert_eq(st.eta0, 0);
}
