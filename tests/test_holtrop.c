/* Tests of the Holtrop & Mennen (1982) / Holtrop (1984) calm-water resistance,
 * the hull-propeller interaction factors and the measured resistance curve.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <gsl/gsl_const_mksa.h>
#include <math.h>
#include <string.h>

#include "zermelo/resistance.h"

#define KN GSL_CONST_MKSA_KNOT

/* Holtrop & Mennen (1982) numerical example (ISP 29, sec. 5) [PUB]. */
static zm_hull hm82_ship(void)
{
    zm_hull h = {
        .lpp_m = 200.0,
        .lwl_m = 205.0,
        .loa_m = 210.0,
        .beam_m = 32.0,
        .draught_fore_m = 10.0,
        .draught_aft_m = 10.0,
        .displacement_m3 = 37500.0,
        .lcb_pct = -0.75,
        .cm = 0.98,
        .cwp = 0.75,
        .bulb_area_m2 = 20.0,
        .bulb_centre_m = 4.0,
        .transom_area_m2 = 16.0,
        .wetted_surface_m2 = ZM_UNSET,
        .half_entrance_rad = ZM_UNSET,
        .stern_coefficient = 10.0,
        .appendage_area_m2 = 50.0,
        .appendage_k2 = 1.5,
        .roughness_m = ZM_UNSET,
        .entrance_length_m = ZM_UNSET,
        .run_length_m = ZM_UNSET,
        .kyy = 0.25,
        .kxx = 0.38,
        .gm_m = 2.0,
        .screws = 1,
    };
    return h;
}

/* Holtrop (1984) high-speed example: inputs as transcribed in the xdyn test
 * HoltropMennenForceModelTest.cpp (naval-group/LOTUSim-Xdyn), which quotes
 * the 1984 paper's table. S and i_E are given (25 deg). */
static zm_hull h84_ship(void)
{
    zm_hull h = hm82_ship();
    h.lpp_m = 50.0, h.lwl_m = 50.0, h.loa_m = 52.0, h.beam_m = 12.0;
    h.draught_fore_m = 3.1, h.draught_aft_m = 3.3, h.displacement_m3 = 900.0;
    h.lcb_pct = -4.5, h.cm = 0.78, h.cwp = 0.80;
    h.bulb_area_m2 = 0.0, h.bulb_centre_m = 2.5, h.transom_area_m2 = 10.0;
    h.wetted_surface_m2 = 584.9, h.half_entrance_rad = 25.0 / 57.295779513082321;
    h.stern_coefficient = 0.0, h.appendage_area_m2 = 50.0, h.appendage_k2 = 3.0;
    h.screws = 2;
    return h;
}

/* Sea water 15 C (ITTC 7.5-02-01-03): nu 1.18831e-6 reproduces the
 * example's C_F = 0.001390. */
static const zm_water SEA = {1025.0, 1.18831e-6};

static void near(const char *what, double got, double want, double tol)
{
    cr_assert(fabs(got - want) <= tol, "%s = %.8g, expected %.8g +- %.3g", what, got, want, tol);
}

static zm_resistance run(const zm_hull *h, zm_resistance_method m, double speed_mps)
{
    zm_resistance r;
    zm_error err = {0};
    zm_warnings w = {0};
    int rc = zm_holtrop_resistance(h, m, &SEA, speed_mps, &r, &w, &err);
    cr_assert_eq(rc, ZM_OK, "zm_holtrop_resistance failed: %s", err.msg);
    return r;
}

/* ------------------------------------------------------------ 1982 example */

/* Every speed-independent intermediate printed in Holtrop & Mennen (1982)
 * sec. 5, and those of the 25 kn speed [PUB]: the data-only case
 * hm1982-example-25kn of tests/cases/holtrop.case (test_cases.c). */

/* Forces at 25 kn against the paper [PUB]. The paper's sums use its rounded
 * 1+k1 = 1.156 (R_F(1+k1) 0.40 kN below ours) and an R_W 0.27 kN (0.05 %)
 * above the formulas evaluated unrounded (its rounded c1..lambda give
 * 557.00). Its R_A = 221.98 kN is 1/2 rho V^2 (S + S_APP) C_A: 1.41 kN above
 * the same with S alone (an inconsistency of the printed example), 0.09 kN
 * from ours with the unrounded C_A. */
Test(holtrop, hm1982_forces_25kn)
{
    zm_hull h = hm82_ship();
    zm_resistance r = run(&h, ZM_RES_HOLTROP1982, 25.0 * KN);
    near("R_F [kN]", r.friction_n / 1e3, 869.63, 0.05);    /* 869.64: digits of V, S */
    near("R_APP [kN]", r.appendages_n / 1e3, 8.83, 0.01);  /* 8.836 */
    near("R_W [kN]", r.wave_n / 1e3, 557.11, 0.5);         /* 556.84, see above */
    near("R_B [kN]", r.bulb_n / 1e3, 0.049, 5e-4);         /* 0.0492 */
    near("R_TR [kN]", r.transom_n / 1e3, 0.0, 0.0);        /* Fn_T > 5: dry transom */
    /* 0.32 kN = q (S + S_APP) times half a unit in the last printed digit of
     * C_A = 0.000352 (5e-7); with S alone R_A is 220.57 kN and fails. */
    near("R_A [kN]", r.correlation_n / 1e3, 221.98, 0.32);
    double q = 0.5 * SEA.rho_kg_m3 * r.speed_mps * r.speed_mps;
    near("R_A = q (S + S_APP) C_A [N]", r.correlation_n, q * (r.wetted_surface_m2 + 50.0) * r.ca,
         1e-9 * r.correlation_n);
    /* R_T and P_E: the paper's figures within the 0.76 kN its rounded 1+k1,
     * R_W and C_A explain (0.40 + 0.27 + 0.09 kN, above): 0.8 kN, 10 kW. */
    near("R_T [kN]", r.total_n / 1e3, 1793.26, 0.8);
    near("P_E [kW]", r.effective_power_w / 1e3, 23063.0, 10.0);
    /* [CALC] values (an independent transcription of the 1982 formulas, not
     * this code): unrounded sums (that transcription's 1791.98 kN and 23047 kW
     * had R_A on S alone; + 1.50 kN with S + S_APP). */
    near("R_T [kN] (CALC)", r.total_n / 1e3, 1793.48, 0.05);
    near("P_E [kW] (CALC)", r.effective_power_w / 1e3, 23066.0, 1.0);
    double sum = r.form_factor * r.friction_n + r.appendages_n + r.wave_n + r.bulb_n +
                 r.transom_n + r.correlation_n;
    near("R_T = sum of components [N]", r.total_n, sum, 1e-6 * sum);
}

/* Other speeds, 1982 formulas [CALC: 514.1 and 948.7 kN in an independent
 * transcription with R_A on S alone; here on S + S_APP]; 0.05 kN =
 * rounding. */
Test(holtrop, hm1982_other_speeds)
{
    zm_hull h = hm82_ship();
    near("R_T(15 kn) [kN]", run(&h, ZM_RES_HOLTROP1982, 15.0 * KN).total_n / 1e3, 514.6, 0.05);
    near("R_T(20 kn) [kN]", run(&h, ZM_RES_HOLTROP1982, 20.0 * KN).total_n / 1e3, 949.6, 0.05);
}

/* The 1982 ship with the 1984 formulas [CALC: 1813.8 kN and
 * 23 328 kW in an independent transcription with R_A on S alone, + 1.50 kN with S + S_APP]. */
Test(holtrop, h1984_on_hm1982_ship)
{
    zm_hull h = hm82_ship();
    zm_resistance r = run(&h, ZM_RES_HOLTROP1984, 25.0 * KN);
    near("1+k1", r.form_factor, 1.1851, 5e-5);
    near("c14", r.c14, 1.11, 1e-12);
    near("R_W [kN]", r.wave_n / 1e3, 553.79, 0.01);
    near("R_T [kN]", r.total_n / 1e3, 1815.3, 0.05);
    near("P_E [kW]", r.effective_power_w / 1e3, 23347.0, 1.0);
    /* Fn 0.287 < 0.40: branch A only, m4 = 0.4 c15 exp(-0.034 Fn^-3.29). */
    near("m4", r.m4, 0.4 * -1.69385 * exp(-0.034 * pow(r.froude, -3.29)), 1e-12);
    cr_assert_eq(r.c12, 0.0, "c12 is not a 1984 quantity");
}

/* ------------------------------------------------------------ 1984 example */

/* Holtrop (1984) high-speed example at 25-35 kn (Fn 0.58-0.81: the R_W-B
 * branch with c17, m3) [PUB, printed in kN in the paper, as transcribed in
 * xdyn's test HoltropMennenForceModelTest.cpp]. Our R_W is within 0.54 kN of
 * every printed (1-kN) value: inside the rounding except 618.54 vs 618 at 35
 * kn. R_T: the printed totals include R_A = 1/2 rho V^2 (S + S_APP) C_A, the
 * allowance on the whole wetted surface (holtrop.c, R_A); with S alone they
 * came out 0.40-0.53 % low at every speed. */
Test(holtrop, h1984_high_speed_example)
{
    zm_hull h = h84_ship();
    const double kn[] = {25, 27, 29, 31, 33, 35};
    const double rw[] = {475, 512, 539, 564, 590, 618};
    const double rapp[] = {21, 24, 28, 31, 35, 39};
    const double rtr[] = {25, 16, 2, 0, 0, 0};
    const double rt[] = {662, 715, 756, 807, 864, 925};
    for (int i = 0; i < 6; i++) {
        zm_resistance r = run(&h, ZM_RES_HOLTROP1984, kn[i] * KN);
        cr_assert(r.froude > 0.55, "branch B expected at %g kn", kn[i]);
        near("1+k1", r.form_factor, 1.297, 5e-4);
        near("S", r.wetted_surface_m2, 584.9, 1e-9);
        near("i_E [deg]", r.ie_deg, 25.0, 1e-9);
        /* 0.5 kN printed rounding + 0.05 kN (the 35-kn value, see above). */
        near("R_W [kN]", r.wave_n / 1e3, rw[i], 0.55);
        /* R_APP and R_TR depend on nu (not printed): 1 kN. */
        near("R_APP [kN]", r.appendages_n / 1e3, rapp[i], 1.0);
        near("R_TR [kN]", r.transom_n / 1e3, rtr[i], 1.0);
        double q = 0.5 * SEA.rho_kg_m3 * r.speed_mps * r.speed_mps;
        near("R_A = q (S + S_APP) C_A [N]", r.correlation_n, q * (584.9 + 50.0) * r.ca,
             1e-9 * r.correlation_n);
        /* The printed totals are whole kN [PUB, Holtrop 1984's table, as
         * transcribed in xdyn's test]: 0.5 kN is their rounding, 0.1 kN more
         * the R_W difference above (0.54 kN at 35 kn; at 31 kn our total is
         * 0.55 kN above): 0.6 kN. With the allowance on S alone R_T is
         * 2.7-4.7 kN low (0.40-0.53 %) and fails it. */
        near("R_T [kN]", r.total_n / 1e3, rt[i], 0.6);
    }
}

/* R_W is continuous where the 1984 branches meet, and linear in Fn between
 * R_W-A(0.40) and R_W-B(0.55) (H84 interpolation formula). */
Test(holtrop, h1984_wave_branches_join)
{
    zm_hull h = h84_ship();
    const double vfn = sqrt(ZM_G * h.lwl_m);
    const double ends[] = {0.40, 0.55};
    for (int i = 0; i < 2; i++) {
        double a = run(&h, ZM_RES_HOLTROP1984, (ends[i] - 1e-9) * vfn).wave_n;
        double b = run(&h, ZM_RES_HOLTROP1984, (ends[i] + 1e-9) * vfn).wave_n;
        near("R_W jump at the branch end [relative]", (b - a) / a, 0.0, 1e-6);
    }
    double r40 = run(&h, ZM_RES_HOLTROP1984, 0.40 * vfn).wave_n;
    double r55 = run(&h, ZM_RES_HOLTROP1984, 0.55 * vfn).wave_n;
    double r475 = run(&h, ZM_RES_HOLTROP1984, 0.475 * vfn).wave_n;
    near("R_W(0.475) = mean of the ends [N]", r475, 0.5 * (r40 + r55), 1e-9 * r55);
}

/* US EPA ShipPowerModel calcHMFormFactor examples (1984 formula, lcb = 0,
 * C_stern = 0) [PUB, ShipPowerModel R package documentation, 2022]; printed to 7 digits. */
Test(holtrop, epa_form_factors)
{
    double k;
    zm_error err = {0};
    cr_assert_eq(zm_holtrop_form_factor(ZM_RES_HOLTROP1984, 218.75, 32.25, 13.57, 80097.0, 0.81,
                                        0.0, 0.0, &k, &err),
                 ZM_OK, "%s", err.msg);
    near("1+k1 (EPA 1)", k, 1.275601, 5e-7);
    cr_assert_eq(zm_holtrop_form_factor(ZM_RES_HOLTROP1984, 209.25, 32.20, 11.49, 52382.04, 0.67,
                                        0.0, 0.0, &k, &err),
                 ZM_OK, "%s", err.msg);
    near("1+k1 (EPA 2)", k, 1.184795, 5e-7);
    /* The stand-alone function is the one the resistance uses. */
    zm_hull h = hm82_ship();
    for (int m = ZM_RES_HOLTROP1984; m <= ZM_RES_HOLTROP1982; m++) {
        zm_holtrop_hull p;
        cr_assert_eq(zm_holtrop_prepare(&h, (zm_resistance_method)m, &p, NULL, &err), ZM_OK);
        cr_assert_eq(zm_holtrop_form_factor((zm_resistance_method)m, 205.0, 32.0, 10.0, 37500.0,
                                            p.cp, -0.75, 10.0, &k, &err),
                     ZM_OK);
        near("form factor, stand-alone vs prepared", k, p.form_factor, 1e-15);
    }
    cr_assert_eq(zm_holtrop_form_factor(ZM_RES_HOLTROP1984, 200, 30, 10, 40000, 1.02, 0, 0, &k,
                                        &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "cp"), "message names cp: %s", err.msg);
}

/* ------------------------------------------------------------ invariants */

Test(holtrop, total_increases_with_speed)
{
    zm_hull ships[2] = {hm82_ship(), h84_ship()};
    for (int s = 0; s < 2; s++)
        for (int m = ZM_RES_HOLTROP1984; m <= ZM_RES_HOLTROP1982; m++) {
            double prev = 0.0;
            for (double v = 0.1; v <= 35.0; v += 0.1) {
                double rt = run(&ships[s], (zm_resistance_method)m, v * KN).total_n;
                cr_assert(rt > prev, "ship %d method %d: R_T(%.1f kn) = %g <= %g", s, m, v, rt,
                          prev);
                prev = rt;
            }
        }
}

Test(holtrop, zero_and_tiny_speed)
{
    zm_hull h = hm82_ship();
    for (int m = ZM_RES_HOLTROP1984; m <= ZM_RES_HOLTROP1982; m++) {
        zm_resistance r = run(&h, (zm_resistance_method)m, 0.0);
        cr_assert_eq(r.total_n, 0.0);
        cr_assert_eq(r.effective_power_w, 0.0);
        cr_assert_eq(r.friction_n + r.wave_n + r.bulb_n + r.transom_n + r.correlation_n, 0.0);
        cr_assert_eq(r.froude, 0.0);
        cr_assert_eq(r.cf, 0.0);
        near("S still reported at V = 0", r.wetted_surface_m2, 7381.45, 5e-3);
        /* Near 0 the result is finite, positive and shrinks like V^2. */
        double prev = 0.0;
        for (double v = 1e-9; v < 1.0; v *= 10.0) {
            zm_resistance t = run(&h, (zm_resistance_method)m, v);
            cr_assert(isfinite(t.total_n) && t.total_n > prev, "R_T(%g m/s) = %g", v, t.total_n);
            /* bound: 1/2 rho [S (1+k1) + S_APP (1+k2)] C_F(Rn = 1e5) + S C_A + 0.2 A_T */
            cr_assert(t.total_n < 5e4 * v * v, "R_T(%g m/s) = %g not O(V^2)", v, t.total_n);
            prev = t.total_n;
        }
    }
}

Test(holtrop, prepared_equals_direct)
{
    zm_hull h = h84_ship();
    h.screws = 1;
    zm_holtrop_hull p;
    cr_assert_eq(zm_holtrop_prepare(&h, ZM_RES_HOLTROP1984, &p, NULL, NULL), ZM_OK);
    const double speeds[] = {0.0, 0.37, 3.14159, 8.0, 9.7, 13.2};
    for (size_t i = 0; i < sizeof speeds / sizeof speeds[0]; i++) {
        zm_resistance a, b = run(&h, ZM_RES_HOLTROP1984, speeds[i]);
        cr_assert_eq(zm_holtrop_eval(&p, &SEA, speeds[i], &a, NULL, NULL), ZM_OK);
        cr_assert(memcmp(&a, &b, sizeof a) == 0, "prepared and direct differ at %g m/s",
                  speeds[i]);
    }
}

/* Roughness allowance (0.105 k_s^(1/3) - 0.005579)/L^(1/3) above 150 um. */
Test(holtrop, roughness_allowance)
{
    zm_hull h = hm82_ship();
    zm_resistance base = run(&h, ZM_RES_HOLTROP1984, 14.2 * KN);
    h.roughness_m = 150e-6;
    zm_resistance r150 = run(&h, ZM_RES_HOLTROP1984, 14.2 * KN);
    near("dC_A at 150 um (threshold)", r150.ca_roughness, 0.0, 0.0);
    near("C_A at 150 um", r150.ca, base.ca, 0.0);
    h.roughness_m = 137e-6;
    near("dC_A below 150 um", run(&h, ZM_RES_HOLTROP1984, 14.2 * KN).ca_roughness, 0.0, 0.0);
    h.roughness_m = 333e-6;
    zm_resistance r = run(&h, ZM_RES_HOLTROP1984, 14.2 * KN);
    double dca = (0.105 * cbrt(333e-6) - 0.005579) / cbrt(205.0);
    near("dC_A at 333 um", r.ca_roughness, dca, 1e-15);
    cr_assert(dca > 1e-4 && dca < 4e-4, "dC_A %g of the expected size", dca);
    near("C_A includes dC_A", r.ca, base.ca + dca, 1e-15);
    double q = 0.5 * SEA.rho_kg_m3 * r.speed_mps * r.speed_mps;
    near("R_A grows by q (S + S_APP) dC_A [N]", r.correlation_n - base.correlation_n,
         q * (r.wetted_surface_m2 + h.appendage_area_m2) * dca, 1e-6);
    /* Below 150 um by bits: continuous start of the allowance. */
    h.roughness_m = 150.0001e-6;
    cr_assert(run(&h, ZM_RES_HOLTROP1984, 14.2 * KN).ca_roughness < 1e-9);
}

/* Given S and i_E replace the estimates. */
Test(holtrop, given_surface_and_entrance_angle)
{
    zm_hull h = hm82_ship();
    h.wetted_surface_m2 = 7400.0;
    h.half_entrance_rad = 0.2;
    zm_resistance r = run(&h, ZM_RES_HOLTROP1982, 21.0 * KN);
    near("S", r.wetted_surface_m2, 7400.0, 0.0);
    near("i_E [deg]", r.ie_deg, 0.2 * 57.295779513082321, 1e-12);
}

Test(holtrop, regression_range_warnings)
{
    zm_hull h = hm82_ship();
    zm_resistance r;
    zm_warnings w = {0};
    /* The example ship lies inside the envelope at 25 kn. */
    cr_assert_eq(zm_holtrop_resistance(&h, ZM_RES_HOLTROP1982, &SEA, 25 * KN, &r, &w, NULL), 0);
    cr_assert_eq(w.count, 0, "unexpected warning: %s", w.count ? w.text[0] : "");
    /* Fn 0.52 > 0.45 for the 1982 method; 1984 accepts it (upper bound 1.0). */
    cr_assert_eq(zm_holtrop_resistance(&h, ZM_RES_HOLTROP1982, &SEA, 0.52 * sqrt(ZM_G * 205.0), &r,
                                       &w, NULL),
                 0);
    cr_assert_eq(w.count, 1);
    cr_assert(strstr(w.text[0], "Froude number 0.52") && strstr(w.text[0], "0.45"), "%s",
              w.text[0]);
    zm_warnings_clear(&w);
    cr_assert_eq(zm_holtrop_resistance(&h, ZM_RES_HOLTROP1984, &SEA, 0.52 * sqrt(ZM_G * 205.0), &r,
                                       &w, NULL),
                 0);
    cr_assert_eq(w.count, 0, "%s", w.count ? w.text[0] : "");
    /* Slender, shallow, full: L/B 10.25, B/T 4.44, C_P 0.87. */
    h.beam_m = 20.0, h.draught_fore_m = h.draught_aft_m = 4.5, h.bulb_centre_m = 1.8;
    h.displacement_m3 = 0.855 * 205.0 * 20.0 * 4.5;
    zm_warnings_clear(&w);
    cr_assert_eq(zm_holtrop_resistance(&h, ZM_RES_HOLTROP1984, &SEA, 6.1, &r, &w, NULL), 0);
    cr_assert_eq(w.count, 3);
    cr_assert(strstr(w.text[0], "C_P 0.872") && strstr(w.text[0], "0.55-0.85"), "%s", w.text[0]);
    cr_assert(strstr(w.text[1], "L/B 10.250") && strstr(w.text[1], "3.90-9.50"), "%s", w.text[1]);
    cr_assert(strstr(w.text[2], "B/T 4.444") && strstr(w.text[2], "2.10-4.00"), "%s", w.text[2]);
}

/* ------------------------------------------------------------ error paths */

static void expect_error(const zm_hull *h, zm_resistance_method m, double v, int code,
                         const char *word)
{
    zm_resistance r;
    zm_error err = {0};
    int rc = zm_holtrop_resistance(h, m, &SEA, v, &r, NULL, &err);
    cr_assert_eq(rc, code, "expected %d, got %d (%s)", code, rc, err.msg);
    cr_assert_eq(err.code, code);
    cr_assert(strstr(err.msg, word), "message '%s' does not name '%s'", err.msg, word);
}

Test(holtrop, impossible_hulls)
{
    zm_hull h;
    h = hm82_ship(), h.lwl_m = 0.0;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "lwl_m");
    h = hm82_ship(), h.beam_m = NAN;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "beam_m");
    h = hm82_ship(), h.draught_fore_m = -3.0;
    expect_error(&h, ZM_RES_HOLTROP1982, 5.0, ZM_EINVAL, "draught_fore_m");
    h = hm82_ship(), h.draught_aft_m = INFINITY;
    expect_error(&h, ZM_RES_HOLTROP1982, 5.0, ZM_EINVAL, "draught_aft_m");
    h = hm82_ship(), h.displacement_m3 = -1.0;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "displacement_m3");
    h = hm82_ship(), h.displacement_m3 = 205.0 * 32.0 * 10.0 * 1.003;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "block coefficient");
    h = hm82_ship(), h.cm = 0.55;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "prismatic coefficient");
    h = hm82_ship(), h.cm = 1.07;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "cm");
    h = hm82_ship(), h.cwp = 0.0;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "cwp");
    h = hm82_ship(), h.lcb_pct = NAN;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "lcb_pct");
    h = hm82_ship(), h.bulb_centre_m = 10.5;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "bulb_centre_m");
    h = hm82_ship(), h.transom_area_m2 = -2.0;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "transom_area_m2");
    h = hm82_ship(), h.appendage_k2 = NAN;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "appendage_k2");
    h = hm82_ship(), h.wetted_surface_m2 = -7000.0;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "wetted_surface_m2");
    h = hm82_ship(), h.half_entrance_rad = 1.8;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "half_entrance_rad");
    h = hm82_ship(), h.roughness_m = -1e-4;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "roughness_m");
    h = hm82_ship();
    expect_error(&h, ZM_RES_HOLTROP1984, -0.3, ZM_EINVAL, "speed_mps");
    expect_error(&h, ZM_RES_HOLTROP1982, NAN, ZM_EINVAL, "speed_mps");
    expect_error(&h, ZM_RES_TABLE, 5.0, ZM_EINVAL, "not a Holtrop method");
    expect_error(NULL, ZM_RES_HOLTROP1984, 5.0, ZM_EINVAL, "no hull");
    zm_resistance r;
    zm_error err = {0};
    zm_water bad = {0.0, 1.19e-6};
    cr_assert_eq(zm_holtrop_resistance(&h, ZM_RES_HOLTROP1984, &bad, 5.0, &r, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "rho_kg_m3"), "%s", err.msg);
    bad = (zm_water){1025.0, NAN};
    cr_assert_eq(zm_holtrop_resistance(&h, ZM_RES_HOLTROP1984, &bad, 5.0, &r, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "nu_m2_s"), "%s", err.msg);
}

/* Possible hulls on which a formula is undefined: ZM_ERANGE naming it. */
Test(holtrop, formula_domain_errors)
{
    zm_hull h = hm82_ship();
    h.displacement_m3 = 0.94 * 205.0 * 32.0 * 10.0; /* C_P 0.959 */
    expect_error(&h, ZM_RES_HOLTROP1982, 5.0, ZM_ERANGE, "C_P");
    h = hm82_ship(), h.transom_area_m2 = 1.25 * 32.0 * 10.0 * 0.98 + 1.0; /* c5 < 0 */
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_ERANGE, "c5");
    h = hm82_ship(), h.beam_m = 105.0, h.displacement_m3 = 0.5 * 205 * 105 * 10;
    expect_error(&h, ZM_RES_HOLTROP1984, 5.0, ZM_ERANGE, "L/B");
}

/* ------------------------------------------------------------ interaction */

static zm_interaction interaction(const zm_hull *h, zm_resistance_method m,
                                  const zm_resistance_prop *prop, double v)
{
    zm_interaction ia;
    zm_error err = {0};
    int rc = zm_holtrop_interaction(h, m, &SEA, prop, v, &ia, NULL, &err);
    cr_assert_eq(rc, ZM_OK, "%s", err.msg);
    return ia;
}

/* The 1982 ship at 25 kn, D = 8 m, A_E/A_0 = 0.7 [CALC: an independent
 * transcription of Holtrop & Mennen 1982 sec. 3 and Holtrop 1984; the 1982
 * paper's own printed w, t, eta_R were not found]. The [CALC] w =
 * 0.2580 matches C_V with the bare-hull 1+k1; with the appendage-weighted
 * 1+k of HM82 (used here) w = 0.25814, hence 2e-4. */
Test(holtrop, interaction_single_screw)
{
    zm_hull h = hm82_ship();
    zm_resistance_prop prop = {8.0, 0.7, 1.0};
    zm_interaction a = interaction(&h, ZM_RES_HOLTROP1982, &prop, 25 * KN);
    near("w (1982)", a.wake, 0.2580, 2e-4);
    near("t (1982)", a.thrust_deduction, 0.1747, 5e-5);
    near("eta_R (1982)", a.eta_r, 0.9954, 5e-5);
    zm_interaction b = interaction(&h, ZM_RES_HOLTROP1984, &prop, 25 * KN);
    near("w (1984)", b.wake, 0.2749, 1e-4);
    near("t (1984)", b.thrust_deduction, 0.1984, 5e-5);
    near("eta_R (1984)", b.eta_r, 0.9954, 5e-5);
    /* A measured curve takes the 1984 factors. */
    zm_interaction c = interaction(&h, ZM_RES_TABLE, &prop, 25 * KN);
    cr_assert(memcmp(&b, &c, sizeof b) == 0);
    /* w contains C_F(Rn): it rises as the ship slows; finite down to 0. */
    double w5 = interaction(&h, ZM_RES_HOLTROP1984, &prop, 5 * KN).wake;
    double w0 = interaction(&h, ZM_RES_HOLTROP1984, &prop, 0.0).wake;
    cr_assert(b.wake < w5 && w5 < w0 && w0 < 1.0, "w(25 kn) %g, w(5 kn) %g, w(0) %g", b.wake,
              w5, w0);
}

/* Twin screw (HM82 formulas, kept by H84): the 1984 example ship at 30 kn,
 * D = 1.9 m, P/D 1.15. Expected values evaluated by hand from the printed
 * formulas with this module's C_F and 1+k [CALC]. */
Test(holtrop, interaction_twin_screw)
{
    zm_hull h = h84_ship();
    zm_resistance_prop prop = {1.9, 0.85, 1.15};
    zm_resistance r = run(&h, ZM_RES_HOLTROP1984, 30 * KN);
    double S = 584.9, k = r.form_factor + (3.0 - r.form_factor) * 50.0 / (S + 50.0);
    double cv = k * r.cf + r.ca, cb = 900.0 / (50.0 * 12.0 * 3.2), d = 1.9 / sqrt(12.0 * 3.2);
    double cp = cb / 0.78;
    zm_interaction a = interaction(&h, ZM_RES_HOLTROP1984, &prop, 30 * KN);
    near("w", a.wake, 0.3095 * cb + 10 * cv * cb - 0.23 * d, 1e-12);
    near("t", a.thrust_deduction, 0.325 * cb - 0.1885 * d, 1e-12);
    near("eta_R", a.eta_r, 0.9737 + 0.111 * (cp + 0.0225 * 4.5) - 0.06325 * 1.15, 1e-12);
    cr_assert(a.wake > 0.0 && a.wake < 0.2 && a.thrust_deduction > 0.0 &&
                  a.thrust_deduction < 0.2,
              "plausible twin-screw factors: w %g t %g", a.wake, a.thrust_deduction);
    zm_interaction b = interaction(&h, ZM_RES_HOLTROP1982, &prop, 30 * KN);
    near("twin-screw w, 1982 vs 1984 (only 1+k1 differs)", b.wake, a.wake, 0.01);
}

Test(holtrop, interaction_errors)
{
    zm_hull h = hm82_ship();
    zm_resistance_prop prop = {8.0, 0.7, 1.0};
    zm_interaction ia;
    zm_error err = {0};
    h.screws = 3;
    cr_assert_eq(zm_holtrop_interaction(&h, ZM_RES_HOLTROP1984, &SEA, &prop, 7, &ia, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "screws"), "%s", err.msg);
    h.screws = 1;
    prop.diameter_m = 0.0;
    cr_assert_eq(zm_holtrop_interaction(&h, ZM_RES_HOLTROP1984, &SEA, &prop, 7, &ia, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "diameter_m"), "%s", err.msg);
    prop.diameter_m = 8.0, prop.area_ratio = NAN;
    cr_assert_eq(zm_holtrop_interaction(&h, ZM_RES_HOLTROP1982, &SEA, &prop, 7, &ia, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "area_ratio"), "%s", err.msg);
    h.screws = 2, prop.pitch_ratio = -1.0;
    cr_assert_eq(zm_holtrop_interaction(&h, ZM_RES_HOLTROP1982, &SEA, &prop, 7, &ia, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "pitch_ratio"), "%s", err.msg);
    cr_assert_eq(zm_holtrop_interaction(&h, ZM_RES_HOLTROP1982, &SEA, NULL, 7, &ia, NULL, &err),
                 ZM_EINVAL);
}

/* ------------------------------------------------------------ measured curve */

static zm_table curve3(double *data)
{
    zm_table t;
    memset(&t, 0, sizeof t);
    t.rows = 3, t.cols = 2, t.data = data;
    strcpy(t.source, "trial.csv");
    return t;
}

Test(holtrop, table_interpolates_and_warns_outside)
{
    double d[] = {4.0, 150e3, 6.0, 330e3, 8.5, 610e3};
    zm_table t = curve3(d);
    zm_hull h = hm82_ship();
    zm_resistance r;
    zm_warnings w = {0};
    zm_error err = {0};
    /* Nodes and linear interpolation (exact: the curve is given). */
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, 6.0, &r, &w, &err), ZM_OK, "%s", err.msg);
    near("R_T at a node", r.total_n, 330e3, 1e-9);
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, 7.3, &r, &w, &err), ZM_OK);
    near("R_T between nodes", r.total_n, 330e3 + 280e3 * 1.3 / 2.5, 1e-6);
    near("P_E", r.effective_power_w, r.total_n * 7.3, 1e-6);
    cr_assert_eq(w.count, 0);
    /* Components come from Holtrop 1984 for information. */
    zm_resistance hr = run(&h, ZM_RES_HOLTROP1984, 7.3);
    near("friction from Holtrop 1984", r.friction_n, hr.friction_n, 0.0);
    near("form factor from Holtrop 1984", r.form_factor, hr.form_factor, 0.0);
    /* Outside: V^2 from the nearest end, with a warning naming the file. */
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, 9.37, &r, &w, &err), ZM_OK);
    near("R_T above the table", r.total_n, 610e3 * (9.37 / 8.5) * (9.37 / 8.5), 1e-6);
    cr_assert_eq(w.count, 1);
    cr_assert(strstr(w.text[0], "trial.csv") && strstr(w.text[0], "9.4") &&
                  strstr(w.text[0], "4.00-8.50"),
              "%s", w.text[0]);
    cr_assert_eq(zm_resistance_from_table(&t, NULL, &SEA, 2.2, &r, &w, &err), ZM_OK);
    near("R_T below the table", r.total_n, 150e3 * (2.2 / 4.0) * (2.2 / 4.0), 1e-6);
    cr_assert_eq(r.friction_n, 0.0, "no hull: no components");
    cr_assert_eq(w.count, 2);
    zm_warnings_clear(&w);
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, 0.0, &r, &w, &err), ZM_OK);
    cr_assert_eq(r.total_n, 0.0);
    cr_assert_eq(w.count, 0, "R(0) = 0 is certain: no warning");
    /* Dispatch. */
    zm_resistance c;
    cr_assert_eq(zm_resistance_calm(&h, ZM_RES_TABLE, &t, &SEA, 7.3, &c, NULL, NULL), ZM_OK);
    near("calm(TABLE)", c.total_n, 330e3 + 280e3 * 1.3 / 2.5, 1e-6);
    cr_assert_eq(zm_resistance_calm(&h, ZM_RES_HOLTROP1982, &t, &SEA, 7.3, &c, NULL, NULL), 0);
    near("calm(1982)", c.total_n, run(&h, ZM_RES_HOLTROP1982, 7.3).total_n, 0.0);
}

Test(holtrop, table_errors)
{
    double d[] = {4.0, 150e3, 6.0, 330e3, 5.5, 610e3};
    zm_table t = curve3(d);
    zm_hull h = hm82_ship();
    zm_resistance r;
    zm_error err = {0};
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, 5.0, &r, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "trial.csv") && strstr(err.msg, "row 3"), "%s", err.msg);
    t.rows = 1;
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, 5.0, &r, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "2 rows"), "%s", err.msg);
    t.rows = 2;
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, -1.0, &r, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "speed_mps"), "%s", err.msg);
    cr_assert_eq(zm_resistance_calm(&h, ZM_RES_TABLE, NULL, &SEA, 5.0, &r, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "curve"), "%s", err.msg);
    cr_assert_eq(zm_resistance_calm(&h, (zm_resistance_method)7, &t, &SEA, 5.0, &r, NULL, &err),
                 ZM_EINVAL);
    cr_assert(strstr(err.msg, "method"), "%s", err.msg);
    /* An impossible hull is still an error with a curve. */
    h.beam_m = -32.0;
    cr_assert_eq(zm_resistance_from_table(&t, &h, &SEA, 5.0, &r, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "beam_m"), "%s", err.msg);
}
