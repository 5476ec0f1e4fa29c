/* Tests of seakeeping: Jensen-Mansour-Olsen transfer functions, encounter
 * frequency and folding, response statistics, NORDFORSK criteria, the fast
 * response table against the full computation, and the PRESTAT example sea.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "zermelo/seakeeping.h"
#include "zermelo/zermelo.h"

#define KN 0.514444444444444
#define DEG (M_PI / 180)

/* The test ship of the closed-form checks (Jensen, Mansour & Olsen 2004):
 * L 150 m, B 25 m, T 8 m, C_B 0.65 (box-like). */
static zm_hull ship150(void)
{
    zm_hull h;
    memset(&h, 0, sizeof h);
    h.lpp_m = h.lwl_m = 150;
    h.beam_m = 25;
    h.draught_fore_m = h.draught_aft_m = 8;
    h.displacement_m3 = 0.65 * 150 * 25 * 8;
    h.cwp = 0.75;
    h.gm_m = 1.5;
    return h;
}

static zm_rao_model model150(void)
{
    zm_hull h = ship150();
    zm_water w = {1025, 1.18831e-6};
    zm_rao_model m;
    zm_error err = {0};
    cr_assert_eq(zm_rao_model_init(&m, &h, &w, 0, (double)NAN, (double)NAN, &err), ZM_OK, "%s",
                 err.msg);
    return m;
}

/* Long-crested config of the test ship with stations at the FP, 0.1 L aft of
 * it, bridge 0.4 L aft of midship, propeller 0.48 L aft. */
static zm_seakeeping_config config150(void)
{
    zm_seakeeping_config c;
    memset(&c, 0, sizeof c);
    c.rao = model150();
    c.spectrum = ZM_SPECTRUM_ITTC;
    c.spreading = ZM_SPREADING_NONE;
    c.x_fp_m = 75;
    c.freeboard_fp_m = 5.5;
    c.x_slam_m = 60;
    c.draught_slam_m = 8;
    c.x_bridge_m = -60;
    c.h_bridge_m = 15;
    c.x_prop_m = -72;
    c.prop_immersion_m = 3.1;
    return c;
}

/* [CALC: an independent transcription of Jensen, Mansour & Olsen (2004)
 * sec. 2, checked against NetSSE heaveCF/pitchCF],
 * 15 kn head seas. Tolerance 6e-4 relative + 1e-4 absolute: the table
 * prints four decimals. */
Test(seakeeping, jmo_table_head_seas)
{
    static const double tab[][4] = {{0.30, 0.3708, 1.0100, 0.5484}, {0.40, 0.5259, 0.9764, 1.0187},
                                    {0.50, 0.6967, 0.8318, 1.6729}, {0.60, 0.8832, 0.1825, 1.1713},
                                    {0.70, 1.0854, 0.0663, 0.1793}, {0.80, 1.3034, 0.0324, 0.0287},
                                    {1.00, 1.7866, 0.0025, 0.0005}};
    zm_rao_model m = model150();
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
        zm_rao_value r;
        zm_rao_eval(&m, 15 * KN, tab[i][0], 0.0, &r);
        cr_assert(fabs(r.omega_e - tab[i][1]) < 1e-4 + 6e-4 * tab[i][1], "omega_e %g", r.omega_e);
        double hv = cabs(r.heave), pt = cabs(r.pitch) / DEG;
        cr_assert(fabs(hv - tab[i][2]) < 1e-4 + 6e-4 * tab[i][2], "w %g heave %.5f want %.4f",
                  tab[i][0], hv, tab[i][2]);
        cr_assert(fabs(pt - tab[i][3]) < 1e-4 + 6e-4 * tab[i][3], "w %g pitch %.5f want %.4f",
                  tab[i][0], pt, tab[i][3]);
    }
}

/* Statistics [CALC, the same transcription]: ITTC Hs 4 m, T1 8 s, head seas, 15 kn:
 * significant heave 0.694 m, pitch 1.78 deg, RMS acceleration at FP
 * 0.760 m/s^2 (there assuming heave and pitch in quadrature; our phase of the
 * closed form puts them exactly in quadrature for the uniform box, so the
 * value is reproduced rather than assumed). Tolerance 0.5 %: 3-digit values,
 * and the integration grid differs ([0.05, 5] uniform there, [0.1, 4] log here). */
Test(seakeeping, jmo_statistics_hs4_t1_8)
{
    zm_seakeeping_config c = config150();
    double m[ZM_SKM_COUNT];
    zm_error err = {0};
    cr_assert_eq(zm_seakeeping_moments(&c, 15 * KN, 8.0, 0.0, m, &err), ZM_OK, "%s", err.msg);
    zm_seakeeping_values v;
    zm_seakeeping_from_moments(&c, 150, 4.0, m, &v);
    cr_assert(fabs(v.heave_sig_m / 0.694 - 1) < 5e-3, "heave %g", v.heave_sig_m);
    cr_assert(fabs(v.pitch_sig_rad / DEG / 1.78 - 1) < 5e-3, "pitch %g", v.pitch_sig_rad / DEG);
    cr_assert(fabs(v.acc_vert_fp_rms_mps2 / 0.760 - 1) < 5e-3, "acc %g", v.acc_vert_fp_rms_mps2);
    /* heave and pitch in quadrature: |z_fp|^2 = |heave|^2 + x^2 |pitch|^2 */
    zm_rao_value r;
    zm_rao_eval(&c.rao, 15 * KN, 0.55, 0.0, &r);
    double complex z = r.heave + 75 * r.pitch;
    double q = cabs(r.heave) * cabs(r.heave) + 75 * 75 * cabs(r.pitch) * cabs(r.pitch);
    cr_assert(fabs(cabs(z) * cabs(z) / q - 1) < 1e-12);
}

/* Limits of the closed form (issue 3 validation list; JMO 2004 sec. 2). */
Test(seakeeping, rao_limits)
{
    zm_rao_model m = model150();
    zm_rao_value r;
    /* long waves (lambda = 154 km): heave -> 1, pitch -> wave slope k */
    double om = 0.02, k = om * om / ZM_G;
    zm_rao_eval(&m, 7.3, om, 0.0, &r);
    cr_assert(fabs(cabs(r.heave) - 1) < 1e-3, "heave %g", cabs(r.heave)); /* O(kT) = 3e-4 */
    cr_assert(fabs(cabs(r.pitch) / k - 1) < 1e-3, "pitch/k %g", cabs(r.pitch) / k);
    /* short waves (lambda 6.8 m = L/22): both below 1e-4 of their long-wave values */
    zm_rao_eval(&m, 7.3, 3.0, 0.3, &r);
    cr_assert(cabs(r.heave) < 1e-4 && cabs(r.pitch) * 150 < 1e-4, "heave %g pitch %g",
              cabs(r.heave), cabs(r.pitch));
    cr_assert(r.roll < 1e-4, "roll %g", r.roll);
    /* beam seas: no pitch (cos(pi/2) = 6e-17, hence 1e-12 not 0) */
    zm_rao_eval(&m, 5.0, 0.7, M_PI / 2, &r);
    cr_assert(cabs(r.pitch) < 1e-12 && cabs(r.heave) > 0.1);
    /* head and following seas: no roll (symmetric ship) */
    zm_rao_eval(&m, 5.0, 0.5, 0.0, &r);
    cr_assert(r.roll < 1e-12);
    zm_rao_eval(&m, 5.0, 0.5, M_PI, &r);
    cr_assert(r.roll < 1e-12);
    /* roll peaks at the natural frequency (beam seas, zero speed): the
     * peak of a lightly damped oscillator lies within 2 % of omega_n */
    double wn = 2 * M_PI / m.roll_period_s, best = 0, at = 0;
    for (double w = 0.1; w < 1.5; w += 0.0005) {
        zm_rao_eval(&m, 0, w, M_PI / 2, &r);
        if (r.roll > best) {
            best = r.roll;
            at = w;
        }
    }
    cr_assert(fabs(at / wn - 1) < 0.02, "peak %g, omega_n %g", at, wn);
    /* IMO A.749(18) roll period: f = 0.373 + 0.023*25/8 - 0.043*1.5 = 0.380375,
     * T_N = 2 f B / sqrt(GM) = 2*0.380375*25/sqrt(1.5) = 15.5287 s [by hand] */
    cr_assert(fabs(m.roll_period_s - 15.5287) < 1e-4, "T_N %g", m.roll_period_s);
}

/* Roll of that test ship (GM 1.5 m, C_WP 0.75, kappa_r =
 * C_WP/2, 5 % viscous, T_N 15.5287 s by the IMO formula) [CALC: an
 * independent Python transcription of JMO (2004) sec. 4 with the damping fit
 * in w^ = w sqrt(B/2g), written for this test from the equations in rao.c's
 * comments, g 9.81]. No published roll values were found; a roll
 * transcription from NetSSE rollCF puts the dimensional encounter
 * frequency into the fit, which gave e.g. 0.2213 deg/m at 0.30 rad/s and
 * 3.9168 at 0.50 rad/s beam-on at rest (7.53 at omega_n): this test follows
 * the dimensionally consistent reading, see b44_section in rao.c.
 * Tolerance 1e-4 relative: the reference prints five significant digits. */
Test(seakeeping, jmo_roll_values)
{
    static const double beam0[][2] = {{0.30, 0.54092}, {0.35, 2.28153}, {0.40, 10.93107},
                                      {0.45, 6.85847}, {0.50, 4.78853}, {0.60, 3.61593},
                                      {0.80, 2.64777}, {1.00, 1.90837}};
    static const double obl15[][2] = {
        {0.30, 1.28935}, {0.40, 5.13862}, {0.50, 2.88102}, {0.60, 1.97053}};
    zm_rao_model m = model150();
    zm_rao_value r;
    for (size_t i = 0; i < sizeof beam0 / sizeof beam0[0]; i++) {
        zm_rao_eval(&m, 0.0, beam0[i][0], M_PI / 2, &r);
        cr_assert(fabs(r.roll / DEG / beam0[i][1] - 1) < 1e-4, "beam w %g roll %.6f want %.5f",
                  beam0[i][0], r.roll / DEG, beam0[i][1]);
    }
    /* waves 60 deg off the bow at 15 kn */
    for (size_t i = 0; i < sizeof obl15 / sizeof obl15[0]; i++) {
        zm_rao_eval(&m, 15 * KN, obl15[i][0], 60 * DEG, &r);
        cr_assert(fabs(r.roll / DEG / obl15[i][1] - 1) < 1e-4, "60 deg w %g roll %.6f want %.5f",
                  obl15[i][0], r.roll / DEG, obl15[i][1]);
    }
}

/* Froude similarity: a ship scaled by s (lengths x s, GM x s, T_N x sqrt s,
 * same viscous fraction) at frequency omega/sqrt(s) and speed U sqrt(s) has
 * the same heave, s^-1 times the pitch and roll per metre of wave. Exact
 * for a dimensionally consistent closed form (to rounding); the NetSSE form
 * of the roll damping fit breaks it (at s = 4, 30 deg, 0.3 rad/s by a factor
 * of 900). */
Test(seakeeping, froude_scaling)
{
    const double s = 4.0;
    zm_hull h = ship150(), hs = h;
    hs.lpp_m *= s;
    hs.lwl_m *= s;
    hs.beam_m *= s;
    hs.draught_fore_m *= s;
    hs.draught_aft_m *= s;
    hs.displacement_m3 *= s * s * s;
    hs.gm_m *= s;
    zm_water w = {1025, 1.18831e-6};
    zm_rao_model a, b;
    zm_error err = {0};
    cr_assert_eq(zm_rao_model_init(&a, &h, &w, 14.0, 0.05, (double)NAN, &err), ZM_OK);
    cr_assert_eq(zm_rao_model_init(&b, &hs, &w, 14.0 * sqrt(s), 0.05, (double)NAN, &err), ZM_OK);
    const double rel[] = {30 * DEG, 60 * DEG, 90 * DEG, 135 * DEG};
    for (int j = 0; j < 4; j++)
        for (double om = 0.3; om < 1.2; om += 0.1) {
            zm_rao_value ra, rb;
            zm_rao_eval(&a, 5.0, om, rel[j], &ra);
            zm_rao_eval(&b, 5.0 * sqrt(s), om / sqrt(s), rel[j], &rb);
            cr_assert(fabs(cabs(rb.heave) / cabs(ra.heave) - 1) < 1e-9);
            cr_assert(fabs(s * cabs(rb.pitch) / cabs(ra.pitch) - 1) < 1e-9);
            cr_assert(fabs(s * rb.roll / ra.roll - 1) < 1e-9, "rel %g w %g roll %g scaled %g",
                      rel[j] / DEG, om, ra.roll, s * rb.roll);
        }
}

/* Encounter frequency and the folding of following seas [by hand]:
 * omega_e = omega - omega^2 U cos(beta)/g. 15 kn head, omega 0.5:
 * 0.5 + 0.25*7.7167/9.81 = 0.69666. Following, U = 5 m/s, |omega_e| = 0.3,
 * c = 2U/g = 1.0193680, 2 c |omega_e| = 0.6116208: roots
 * 2*0.3/(1 + sqrt(0.3883792)) = 0.369640, (1 + 0.6232008)/c = 1.592360, and
 * the overtaking branch (1 + sqrt(1.6116208))/c = 2.226376. */
Test(seakeeping, encounter_branches)
{
    cr_assert(fabs(zm_encounter_frequency(0.5, 15 * KN, 0.0) - 0.69666) < 1e-5);
    cr_assert(fabs(zm_encounter_frequency(0.5, 15 * KN, M_PI / 2) - 0.5) < 1e-12);
    double om[3], jac[3];
    int n = zm_encounter_branches(0.3, 5.0, M_PI, om, jac);
    cr_assert_eq(n, 3);
    cr_assert(fabs(om[0] - 0.369640) < 2e-6 && fabs(om[1] - 1.592360) < 2e-6 &&
                  fabs(om[2] - 2.226376) < 2e-6,
              "%g %g %g", om[0], om[1], om[2]);
    for (int j = 0; j < 3; j++) {
        cr_assert(fabs(fabs(zm_encounter_frequency(om[j], 5.0, M_PI)) - 0.3) < 1e-12);
        cr_assert(fabs(jac[j] - fabs(1 - 2 * om[j] * 5.0 / ZM_G)) < 1e-12);
    }
    /* head seas: one branch */
    cr_assert_eq(zm_encounter_branches(0.69666, 15 * KN, 0.0, om, jac), 1);
    cr_assert(fabs(om[0] - 0.5) < 1e-5, "%g", om[0]); /* 0.69666 is rounded */
    cr_assert(fabs(zm_encounter_frequency(om[0], 15 * KN, 0.0) - 0.69666) < 1e-12);
    /* above g/(4a) = 0.4905 only the overtaking branch remains */
    cr_assert_eq(zm_encounter_branches(0.6, 5.0, M_PI, om, jac), 1);
}

/* The folded encounter spectrum keeps the wave variance: integral of
 * S_e(omega_e) over omega_e > 0 equals m0 = A/(4B) of the ITTC spectrum
 * S = A w^-5 exp(-B w^-4) (A = 173 Hs^2/T1^4, B = 691/T1^4: analytic).
 * U = 6 m/s following seas, Hs 3.1 m, T1 7.3 s. The square-root
 * singularity at omega_e = g/(4a) is removed by omega_e = c (1 - u^2).
 * Tolerance 2e-3: quadrature. */
Test(seakeeping, following_sea_folding_keeps_variance)
{
    double hs = 3.1, t1 = 7.3, U = 6.0, c = ZM_G / (4 * U);
    double m0 = 173 * hs * hs / (4 * 691);
    double sum = 0, om[3], jac[3];
    int N = 20000;
    for (int i = 0; i < N; i++) { /* branches 1, 2 on (0, c) */
        double u = (i + 0.5) / N, we = c * (1 - u * u), dwe = 2 * c * u / N;
        int n = zm_encounter_branches(we, U, M_PI, om, jac);
        for (int j = 0; j < n - 1; j++)
            sum += zm_spectrum(ZM_SPECTRUM_ITTC, hs, t1, om[j]) / jac[j] * dwe;
    }
    for (int i = 0; i < N; i++) { /* overtaking branch, omega_e in (0, 400) log-spaced */
        double a = log(1e-6), b = log(400.0), x = a + (b - a) * (i + 0.5) / N;
        double we = exp(x), dwe = we * (b - a) / N;
        int n = zm_encounter_branches(we, U, M_PI, om, jac);
        sum += zm_spectrum(ZM_SPECTRUM_ITTC, hs, t1, om[n - 1]) / jac[n - 1] * dwe;
    }
    cr_assert(fabs(sum / m0 - 1) < 2e-3, "folded m0 %g, analytic %g", sum, m0);
}

/* Moments scale with Hs^2 exactly; probabilities follow Rayleigh [by hand]. */
Test(seakeeping, statistics_closed_form)
{
    zm_seakeeping_config c = config150();
    double m[ZM_SKM_COUNT];
    zm_error err = {0};
    cr_assert_eq(zm_seakeeping_moments(&c, 6.1, 9.3, 20 * DEG, m, &err), ZM_OK);
    zm_seakeeping_values a, b;
    zm_seakeeping_from_moments(&c, 150, 2.0, m, &a);
    zm_seakeeping_from_moments(&c, 150, 6.0, m, &b);
    cr_assert(fabs(b.heave_sig_m / a.heave_sig_m - 3) < 1e-12);
    cr_assert(fabs(b.acc_vert_fp_rms_mps2 / a.acc_vert_fp_rms_mps2 - 3) < 1e-12);
    /* P_wet = exp(-F^2/(2 Hs^2 m0)); rate = 3600/(2 pi) sqrt(m2/m0) P */
    double m0 = 36 * m[ZM_SKM_RFP0], m2 = 36 * m[ZM_SKM_RFP2];
    double p = exp(-5.5 * 5.5 / (2 * m0));
    cr_assert(fabs(b.deck_wetness_prob / p - 1) < 1e-12);
    cr_assert(fabs(b.deck_wetness_per_h / (3600 / (2 * M_PI) * sqrt(m2 / m0) * p) - 1) < 1e-12);
    /* Ochi (1964) slamming with v_cr = 0.093 sqrt(g L) */
    double s0 = 36 * m[ZM_SKM_RSL0], s2 = 36 * m[ZM_SKM_RSL2], v = 0.093 * sqrt(ZM_G * 150);
    cr_assert(fabs(b.slamming_prob / exp(-64 / (2 * s0) - v * v / (2 * s2)) - 1) < 1e-12);
    /* zero waves: zero everything, no NaN */
    zm_seakeeping_from_moments(&c, 150, 0.0, m, &a);
    cr_assert(a.deck_wetness_prob == 0 && a.slamming_per_h == 0 && a.roll_sig_rad == 0);
}

/* NORDFORSK (1987) criteria [PUB], as reproduced by Tello, Ribeiro e
 * Silva & Guedes Soares (2011). Merchant at L = 150 m:
 * acc FP 0.275 - 0.225*50/230 = 0.226087 g, slamming 0.03 - 0.02*50/200 = 0.025. */
Test(seakeeping, nordforsk_levels)
{
    zm_criteria c;
    zm_error err = {0};
    const double g = ZM_G;
    cr_assert_eq(zm_criteria_init(&c, ZM_CRITERIA_MERCHANT, 150, &err), ZM_OK);
    cr_assert(fabs(c.limit[ZM_CRIT_ACC_FP] - 0.2260869565 * g) < 1e-9);
    cr_assert(fabs(c.limit[ZM_CRIT_SLAMMING] - 0.025) < 1e-12);
    cr_assert(fabs(c.limit[ZM_CRIT_ACC_BRIDGE] - 0.15 * g) < 1e-12);
    cr_assert(fabs(c.limit[ZM_CRIT_ACC_LAT] - 0.12 * g) < 1e-12);
    cr_assert(fabs(c.limit[ZM_CRIT_ROLL] - 6 * DEG) < 1e-12);
    cr_assert(fabs(c.limit[ZM_CRIT_WETNESS] - 0.05) < 1e-12);
    cr_assert(!c.enabled[ZM_CRIT_PROPELLER]);
    /* warning at 0.8 Hs_limit: 0.8 x RMS limits, P_lim^(1/0.64) */
    cr_assert(fabs(c.warning[ZM_CRIT_ROLL] - 4.8 * DEG) < 1e-12);
    cr_assert(fabs(c.warning[ZM_CRIT_WETNESS] - pow(0.05, 1.5625)) < 1e-15);
    cr_assert_eq(zm_criteria_init(&c, ZM_CRITERIA_MERCHANT, 80, &err), ZM_OK);
    cr_assert(fabs(c.limit[ZM_CRIT_ACC_FP] - 0.275 * g) < 1e-12);
    cr_assert(fabs(c.limit[ZM_CRIT_SLAMMING] - 0.03) < 1e-12);
    cr_assert_eq(zm_criteria_init(&c, ZM_CRITERIA_MERCHANT, 400, &err), ZM_OK);
    cr_assert(fabs(c.limit[ZM_CRIT_ACC_FP] - 0.05 * g) < 1e-12);
    cr_assert(fabs(c.limit[ZM_CRIT_SLAMMING] - 0.01) < 1e-12);
    cr_assert_eq(zm_criteria_init(&c, ZM_CRITERIA_NAVAL, 120, &err), ZM_OK);
    cr_assert(fabs(c.limit[ZM_CRIT_ACC_FP] - 0.275 * g) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_ACC_BRIDGE] - 0.20 * g) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_ACC_LAT] - 0.10 * g) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_ROLL] - 4 * DEG) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_SLAMMING] - 0.03) < 1e-12);
    cr_assert_eq(zm_criteria_init(&c, ZM_CRITERIA_FAST, 40, &err), ZM_OK);
    cr_assert(fabs(c.limit[ZM_CRIT_ACC_FP] - 0.65 * g) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_ACC_BRIDGE] - 0.275 * g) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_ACC_LAT] - 0.10 * g) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_ROLL] - 4 * DEG) < 1e-12 &&
              fabs(c.limit[ZM_CRIT_WETNESS] - 0.05) < 1e-12);
    zm_criteria_set s;
    cr_assert_eq(zm_criteria_set_parse("naval", &s, &err), ZM_OK);
    cr_assert_eq(s, ZM_CRITERIA_NAVAL);
    cr_assert_eq(zm_criteria_set_parse("pleasure", &s, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "pleasure") != NULL);
}

Test(seakeeping, status_switches_at_levels)
{
    cr_assert_eq(zm_criteria_status(0.0999, 0.1, 0.2), ZM_SK_SAFE);
    cr_assert_eq(zm_criteria_status(0.1, 0.1, 0.2), ZM_SK_WARNING);
    cr_assert_eq(zm_criteria_status(nextafter(0.2, 0), 0.1, 0.2), ZM_SK_WARNING);
    cr_assert_eq(zm_criteria_status(0.2, 0.1, 0.2), ZM_SK_DANGER);
    cr_assert_eq(zm_criteria_status((double)NAN, 0.1, 0.2), ZM_SK_DANGER);
    zm_criteria c;
    zm_error err = {0};
    zm_criteria_init(&c, ZM_CRITERIA_MERCHANT, 150, &err);
    zm_seakeeping_values v;
    memset(&v, 0, sizeof v);
    zm_seakeeping_result r;
    zm_criteria_apply(&c, &v, &r);
    cr_assert_eq(r.worst, ZM_SK_SAFE);
    cr_assert_eq(r.worst_criterion, -1);
    v.roll_sig_rad = 2 * c.warning[ZM_CRIT_ROLL]; /* RMS exactly at the warning */
    v.deck_wetness_prob = c.limit[ZM_CRIT_WETNESS];
    zm_criteria_apply(&c, &v, &r);
    cr_assert_eq(r.status[ZM_CRIT_ROLL], ZM_SK_WARNING);
    cr_assert_eq(r.status[ZM_CRIT_WETNESS], ZM_SK_DANGER);
    cr_assert_eq(r.worst, ZM_SK_DANGER);
    cr_assert_eq(r.worst_criterion, ZM_CRIT_WETNESS);
    /* overrides: propeller emergence added, a level changed, bad levels refused */
    cr_assert_eq(zm_criteria_override(&c, ZM_CRIT_PROPELLER, 0.05, 0.1, &err), ZM_OK);
    cr_assert(c.enabled[ZM_CRIT_PROPELLER]);
    cr_assert_eq(zm_criteria_override(&c, ZM_CRIT_ROLL, 0.2, 0.1, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "roll_rms") != NULL, "%s", err.msg);
}

/* Fast path against the full computation (SQLite-style oracle): a table
 * over T1 6-14 s (0.2 s steps) and 0-10 m/s (1 m/s) of the KCS with cos^2
 * spreading, probed off the grid. Issue 3: significant values within 1 %,
 * event rates within 5 % where above 1 per hour. */
Test(seakeeping, response_table_matches_full)
{
    zm_ship *s = load_ship("kcs.ship");
    zm_seakeeping_config c;
    zm_error err = {0};
    cr_assert_eq(zm_seakeeping_config_default(s, s->default_condition, &c, &err), ZM_OK, "%s",
                 err.msg);
    zm_sk_table *t = NULL;
    cr_assert_eq(zm_sk_table_build(&c, 6, 14, 41, 10, 11, &t, &err), ZM_OK, "%s", err.msg);
    double worst_sig = 0, worst_rate = 0;
    for (int i = 0; i < 40; i++) {
        double v = fmod(0.37 + 2.71 * i, 10.0), t1 = 6.05 + fmod(3.77 * i, 7.9);
        double rel = (7.3 + 37.1 * i) * DEG, hs = 2.5 + fmod(1.3 * i, 9.0);
        double m[ZM_SKM_COUNT];
        cr_assert_eq(zm_seakeeping_moments(&c, v, t1, rel, m, &err), ZM_OK);
        zm_seakeeping_values a, b;
        zm_seakeeping_from_moments(&c, c.rao.L, hs, m, &a);
        zm_sk_table_eval(t, v, hs, t1, rel, &b);
        const double sa[] = {a.roll_sig_rad,
                             a.pitch_sig_rad,
                             a.heave_sig_m,
                             a.acc_vert_fp_rms_mps2,
                             a.acc_vert_bridge_rms_mps2,
                             a.acc_lat_bridge_rms_mps2};
        const double sb[] = {b.roll_sig_rad,
                             b.pitch_sig_rad,
                             b.heave_sig_m,
                             b.acc_vert_fp_rms_mps2,
                             b.acc_vert_bridge_rms_mps2,
                             b.acc_lat_bridge_rms_mps2};
        for (int q = 0; q < 6; q++)
            worst_sig = fmax(worst_sig, fabs(sb[q] / sa[q] - 1));
        const double ra[] = {a.deck_wetness_per_h, a.slamming_per_h, a.propeller_emergence_per_h};
        const double rb[] = {b.deck_wetness_per_h, b.slamming_per_h, b.propeller_emergence_per_h};
        for (int q = 0; q < 3; q++)
            if (ra[q] > 1)
                worst_rate = fmax(worst_rate, fabs(rb[q] / ra[q] - 1));
    }
    cr_log_info("response table: worst significant %.4f, worst rate %.4f", worst_sig, worst_rate);
    cr_assert(worst_sig < 0.01, "significant values off by %g", worst_sig);
    cr_assert(worst_rate < 0.05, "rates off by %g", worst_rate);
    zm_sk_table_destroy(t);
    zm_sk_table_destroy(NULL);
    zm_ship_destroy(s);
}

/* Issue 3's sanity test, the PRESTAT example sea (Szelangiewicz & Zelazny:
 * Hs 8.5 m, T1 10.1 s, waves from the north), for a container ship of
 * 150-180 m: ships/s175.ship (ITTC S-175, 175 m; the ship of the paper's
 * safety diagram could not be identified, see that file), merchant criteria
 * for L 175 m, speeds fixed (as the diagram's speed axis). Heading 0 = into
 * the waves. The statuses are the test; the numbers below are a regression
 * guard (values of this code at commit 1520fa6, no independent source),
 * to show the margins the statuses rest on:
 * - Danger, head seas at 20 kn: deck wetness P = 0.18 per wave against its
 *   0.05 limit (the freeboard of 8.4 m at the FP is exceeded by the relative
 *   bow motion in the 150-180 m waves of a 13 s peak period, lambda ~ L) and
 *   slamming P = 0.025 against 0.0225 (bow emergence with re-entry faster
 *   than 0.093 sqrt(g L)); acceleration at FP 0.196 of 0.202 g is a warning.
 *   Already at 8 kn head seas deck wetness (0.08) is a danger.
 * - Safe, following seas (heading 180) at 10 kn: low encounter frequency,
 *   acceleration at FP 0.034 g, wetness 1e-4.
 * - Safe, beam seas (heading 90) at 16 kn: RMS roll 2.1 deg against the
 *   6 deg limit (warning 4.8 deg) and lateral acceleration 0.076 g against
 *   the 0.096 g warning. The roll period from GM 0.98 m is 18.3 s, above the
 *   sea's 13 s peak, so roll stays well inside its limit even with the
 *   corrected JMO damping: it is not the beam sea that limits this ship.
 * Voluntary speed reduction on the head-sea course, from 22 kn in 2 kn
 * steps: the first speed without danger is 4 kn (deck wetness 0.035, a
 * warning; at 6 kn it is 0.057, a danger); on the beam-sea course the top
 * speed is already safe. */
Test(seakeeping, prestat_example_sea_s175)
{
    zm_ship *s = load_ship("s175.ship");
    zm_seakeeping_config c;
    zm_criteria cr;
    zm_error err = {0};
    cr_assert_eq(zm_seakeeping_config_default(s, s->default_condition, &c, &err), ZM_OK, "%s",
                 err.msg);
    cr_assert_eq(zm_criteria_for_ship(s, s->default_condition, -1, &cr, &err), ZM_OK, "%s",
                 err.msg);
    zm_sea_state sea = {8.5, 10.1, 0, 0, 0, 0, 0};
    zm_seakeeping_result r;
    cr_assert_eq(zm_seakeeping_evaluate(&c, 20 * KN, 0, &sea, &cr, &r, &err), ZM_OK);
    cr_assert_eq(r.worst, ZM_SK_DANGER);
    cr_assert_eq(r.status[ZM_CRIT_WETNESS], ZM_SK_DANGER);
    cr_assert_eq(r.status[ZM_CRIT_SLAMMING], ZM_SK_DANGER);
    cr_assert_eq(r.status[ZM_CRIT_ACC_FP], ZM_SK_WARNING);
    cr_assert_eq(r.status[ZM_CRIT_ROLL], ZM_SK_SAFE);
    cr_assert_eq(zm_seakeeping_evaluate(&c, 8 * KN, 0, &sea, &cr, &r, &err), ZM_OK);
    cr_assert_eq(r.status[ZM_CRIT_WETNESS], ZM_SK_DANGER);
    cr_assert_eq(zm_seakeeping_evaluate(&c, 10 * KN, M_PI, &sea, &cr, &r, &err), ZM_OK);
    cr_assert_eq(r.worst, ZM_SK_SAFE, "following seas: worst criterion %d", r.worst_criterion);
    cr_assert_eq(zm_seakeeping_evaluate(&c, 16 * KN, M_PI / 2, &sea, &cr, &r, &err), ZM_OK);
    cr_assert_eq(r.worst, ZM_SK_SAFE, "beam seas: worst criterion %d", r.worst_criterion);
    /* RMS roll (half the significant amplitude) is a real response of ~2 deg,
     * not the near-zero of the old transcription, yet below the warning */
    double roll_rms = 0.5 * r.v.roll_sig_rad;
    cr_assert(roll_rms > 1.5 * DEG && roll_rms < cr.warning[ZM_CRIT_ROLL], "RMS roll %g deg",
              roll_rms / DEG);
    /* head seas: from 22 kn down in 2 kn steps, 4 kn is the first without danger */
    zm_engine_setting top = {ZM_MODE_SPEED, 22 * KN, 0};
    zm_speed_reduction red;
    cr_assert_eq(zm_seakeeping_speed_reduction(s, s->default_condition, &c, &sea, 0, &top, 11, &cr,
                                               &red, &err),
                 ZM_OK, "%s", err.msg);
    cr_assert(red.found && fabs(red.stw_mps - 4 * KN) < 1e-9, "found %d at %g kn", red.found,
              red.stw_mps / KN);
    cr_assert_eq(red.result.worst, ZM_SK_WARNING);
    cr_assert_eq(red.result.worst_criterion, ZM_CRIT_WETNESS);
    /* the same on the beam-sea course: the top speed is already safe */
    cr_assert_eq(zm_seakeeping_speed_reduction(s, s->default_condition, &c, &sea, M_PI / 2, &top,
                                               11, &cr, &red, &err),
                 ZM_OK, "%s", err.msg);
    cr_assert(red.found && fabs(red.stw_mps - 22 * KN) < 1e-9);
    zm_ship_destroy(s);
}

/* The KCS (230 m) in the same sea, a regression guard of a larger ship
 * (statuses of this code at commit 1520fa6, no independent source):
 * - Following seas (heading 180 deg) at 10 kn: safe.
 * - Head seas at 20 kn: warning, from the vertical acceleration at the FP
 *   (above 0.8 of its 0.148 g limit) and deck wetness.
 * - Head seas at 24 kn, Hs 9.5 m: danger, from deck wetness (the worst) and
 *   the acceleration at FP. In Hs 8.5 m the 230 m ship stays just below the
 *   limits (acceleration at FP 0.97 of it at 24 kn); its roll period of
 *   28 s (GM 0.60 m) lies far above the sea's, so roll stays small. */
Test(seakeeping, prestat_example_sea_kcs)
{
    zm_ship *s = load_ship("kcs.ship");
    zm_seakeeping_config c;
    zm_criteria cr;
    zm_error err = {0};
    cr_assert_eq(zm_seakeeping_config_default(s, s->default_condition, &c, &err), ZM_OK);
    cr_assert_eq(zm_criteria_init(&cr, ZM_CRITERIA_MERCHANT, 230, &err), ZM_OK);
    zm_sea_state sea = {8.5, 10.1, 0, 0, 0, 0, 0};
    zm_seakeeping_result r;
    cr_assert_eq(zm_seakeeping_evaluate(&c, 10 * KN, M_PI, &sea, &cr, &r, &err), ZM_OK);
    cr_assert_eq(r.worst, ZM_SK_SAFE);
    cr_assert_eq(zm_seakeeping_evaluate(&c, 20 * KN, 0, &sea, &cr, &r, &err), ZM_OK);
    cr_assert_eq(r.worst, ZM_SK_WARNING);
    cr_assert_eq(r.status[ZM_CRIT_ACC_FP], ZM_SK_WARNING);
    sea.hs_m = 9.5;
    cr_assert_eq(zm_seakeeping_evaluate(&c, 24 * KN, 0, &sea, &cr, &r, &err), ZM_OK);
    cr_assert_eq(r.worst, ZM_SK_DANGER);
    cr_assert_eq(r.status[ZM_CRIT_ACC_FP], ZM_SK_DANGER);
    cr_assert_eq(r.worst_criterion, ZM_CRIT_WETNESS);
    /* voluntary speed reduction at fixed speeds (ZM_MODE_SPEED, no engine):
     * from 24 kn in 12 steps the first safe one lies below 24 kn */
    zm_engine_setting top = {ZM_MODE_SPEED, 24 * KN, 0};
    zm_speed_reduction red;
    cr_assert_eq(zm_seakeeping_speed_reduction(s, s->default_condition, &c, &sea, 0, &top, 12, &cr,
                                               &red, &err),
                 ZM_OK, "%s", err.msg);
    cr_assert(red.found);
    cr_assert(red.stw_mps < 24 * KN - 1e-9 && red.result.worst != ZM_SK_DANGER);
    zm_ship_destroy(s);
}

/* The ship file's [seakeeping] section reaches the configuration and the
 * criteria (ships/kcs.ship: wheelhouse 80 m aft, 30 m up, viscous 0.05). */
Test(seakeeping, ship_file_section_used)
{
    zm_ship *s = load_ship("kcs.ship");
    zm_seakeeping_config c;
    zm_criteria cr;
    zm_error err = {0};
    cr_assert_eq(zm_seakeeping_config_default(s, 0, &c, &err), ZM_OK, "%s", err.msg);
    cr_assert(c.x_bridge_m == -80 && c.h_bridge_m == 30 && c.rao.mu_visc == 0.05);
    s->seakeeping.limit[ZM_CRIT_PROPELLER] = 0.1; /* as propeller_emergence_limit = 0.1 */
    s->seakeeping.limit[ZM_CRIT_ROLL] = 5 * DEG;
    s->seakeeping.warning[ZM_CRIT_ROLL] = 2 * DEG;
    cr_assert_eq(zm_criteria_for_ship(s, 0, -1, &cr, &err), ZM_OK, "%s", err.msg);
    cr_assert(cr.enabled[ZM_CRIT_PROPELLER]);
    cr_assert(fabs(cr.warning[ZM_CRIT_PROPELLER] - pow(0.1, 1.5625)) < 1e-15);
    cr_assert(fabs(cr.limit[ZM_CRIT_ROLL] - 5 * DEG) < 1e-15 &&
              fabs(cr.warning[ZM_CRIT_ROLL] - 2 * DEG) < 1e-15);
    /* another set by name keeps the file's levels */
    cr_assert_eq(zm_criteria_for_ship(s, 0, ZM_CRITERIA_NAVAL, &cr, &err), ZM_OK);
    cr_assert(fabs(cr.limit[ZM_CRIT_ACC_BRIDGE] - 0.20 * ZM_G) < 1e-12);
    cr_assert(fabs(cr.limit[ZM_CRIT_ROLL] - 5 * DEG) < 1e-15);
    zm_ship_destroy(s);
}

/* Writes the closed form of the test ship at speed U as an RAO table:
 * omega from w0 in steps dw (nw values), headings 0..180 at 5 deg
 * (nh = 37) or only up to head_max_deg. */
static void write_rao_csv(const char *path, double U, double w0, double dw, int nw,
                          double head_max_deg)
{
    zm_rao_model m = model150();
    FILE *f = fopen(path, "w");
    cr_assert(f);
    fprintf(f, "# closed form of the JMO (2004) test ship at %g m/s\n", U);
    fprintf(f, "heading_deg,omega_rad_s,heave_m_m,heave_phase_deg,pitch_deg_m,pitch_phase_deg,"
               "roll_deg_m\n");
    for (double h = 0; h <= head_max_deg + 1e-9; h += 5)
        for (int i = 0; i < nw; i++) {
            zm_rao_value r;
            double w = w0 + i * dw;
            zm_rao_eval(&m, U, w, h * DEG, &r);
            fprintf(f, "%g,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g\n", h, w, cabs(r.heave),
                    carg(r.heave) / DEG, cabs(r.pitch) / DEG, carg(r.pitch) / DEG, r.roll / DEG);
        }
    fclose(f);
}

/* An RAO table written from the closed form reproduces the closed-form
 * statistics (oracle; 1 % for linear interpolation over 0.02 rad/s), flags
 * a sea beyond its frequencies, and bad tables are refused naming the item. */
Test(seakeeping, rao_table_csv)
{
    char dir[64], path[128];
    temp_dir_make(dir, sizeof dir, "rao");
    snprintf(path, sizeof path, "%s/full.csv", dir);
    write_rao_csv(path, 6.0, 0.1, 0.02, 196, 180);
    zm_rao_table *t = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_rao_table_load(path, &t, &err), ZM_OK, "%s", err.msg);
    zm_seakeeping_config a = config150(), b = config150();
    a.spreading = b.spreading = ZM_SPREADING_COS2;
    b.table = t;
    zm_criteria cr;
    zm_criteria_init(&cr, ZM_CRITERIA_MERCHANT, 150, &err);
    const double heads[] = {0, 35, 90, 150};
    for (int k = 0; k < 4; k++) {
        zm_sea_state sea = {4.0, 8.3, heads[k] * DEG, 0, 0, 0, 0};
        zm_seakeeping_result ra, rb;
        cr_assert_eq(zm_seakeeping_evaluate(&a, 6.0, 0, &sea, &cr, &ra, &err), ZM_OK);
        cr_assert_eq(zm_seakeeping_evaluate(&b, 6.0, 0, &sea, &cr, &rb, &err), ZM_OK);
        cr_assert(!rb.extrapolated);
        cr_assert(fabs(rb.v.heave_sig_m / ra.v.heave_sig_m - 1) < 0.01, "heave %g %g",
                  rb.v.heave_sig_m, ra.v.heave_sig_m);
        cr_assert(fabs(rb.v.pitch_sig_rad / ra.v.pitch_sig_rad - 1) < 0.01);
        cr_assert(fabs(rb.v.roll_sig_rad / ra.v.roll_sig_rad - 1) < 0.01, "roll %g %g",
                  rb.v.roll_sig_rad, ra.v.roll_sig_rad);
        cr_assert(fabs(rb.v.acc_vert_fp_rms_mps2 / ra.v.acc_vert_fp_rms_mps2 - 1) < 0.01);
    }
    zm_rao_table_destroy(t);
    /* 0.3..1.2 rad/s only: an 8 s sea has energy outside -> flagged */
    snprintf(path, sizeof path, "%s/narrow.csv", dir);
    write_rao_csv(path, 6.0, 0.3, 0.05, 19, 180);
    cr_assert_eq(zm_rao_table_load(path, &t, &err), ZM_OK, "%s", err.msg);
    b.table = t;
    zm_sea_state sea = {4.0, 8.0, 0, 0, 0, 0, 0};
    zm_seakeeping_result rb;
    cr_assert_eq(zm_seakeeping_evaluate(&b, 6.0, 0, &sea, &cr, &rb, &err), ZM_OK);
    cr_assert(rb.extrapolated);
    zm_rao_table_destroy(t);
    /* a heading missing: 0..170 */
    snprintf(path, sizeof path, "%s/nohead.csv", dir);
    write_rao_csv(path, 6.0, 0.3, 0.05, 10, 170);
    cr_assert_eq(zm_rao_table_load(path, &t, &err), ZM_EPARSE);
    cr_assert(t == NULL && strstr(err.msg, "180") && strstr(err.msg, "nohead.csv"), "%s", err.msg);
    /* frequencies out of order */
    snprintf(path, sizeof path, "%s/order.csv", dir);
    FILE *f = fopen(path, "w");
    fprintf(f, "omega_rad_s,heading_deg,heave_m_m,heave_phase_deg,pitch_deg_m,pitch_phase_deg,"
               "roll_deg_m\n0.5,0,1,0,1,90,0\n0.4,0,1,0,1,90,0\n0.5,180,1,0,1,90,0\n"
               "0.4,180,1,0,1,90,0\n");
    fclose(f);
    cr_assert_eq(zm_rao_table_load(path, &t, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "order.csv:3") && strstr(err.msg, "omega_rad_s"), "%s", err.msg);
    /* a column missing */
    snprintf(path, sizeof path, "%s/col.csv", dir);
    f = fopen(path, "w");
    fprintf(f, "omega_rad_s,heading_deg,heave_m_m\n0.5,0,1\n");
    fclose(f);
    cr_assert_eq(zm_rao_table_load(path, &t, &err), ZM_EPARSE);
    cr_assert(strstr(err.msg, "heave_phase_deg"), "%s", err.msg);
    cr_assert_eq(zm_rao_table_load("/nonexistent/rao.csv", &t, &err), ZM_EIO);
    zm_rao_table_destroy(NULL);
    const char *names[] = {"full.csv", "narrow.csv", "nohead.csv", "order.csv", "col.csv"};
    for (int i = 0; i < 5; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        unlink(path);
    }
    rmdir(dir);
}

/* The table from arrays (what the CSV reader hands the physics) evaluates
 * as the same table read from its file, and refuses arrays it cannot take,
 * naming the axis or point. */
Test(seakeeping, rao_table_from_arrays)
{
    char dir[64], path[128];
    temp_dir_make(dir, sizeof dir, "rao");
    snprintf(path, sizeof path, "%s/small.csv", dir);
    FILE *f = fopen(path, "w");
    cr_assert(f);
    fprintf(f, "omega_rad_s,heading_deg,heave_m_m,heave_phase_deg,pitch_deg_m,pitch_phase_deg,"
               "roll_deg_m\n0.4,0,0.9,-10,1.1,80,0.2\n0.8,0,0.5,-30,0.7,70,0.1\n"
               "0.4,180,1.0,5,0.9,95,0.3\n0.8,180,0.6,15,0.4,100,0.05\n");
    fclose(f);
    zm_rao_table *a = NULL, *b = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_rao_table_load(path, &a, &err), ZM_OK, "%s", err.msg);
    const double deg = M_PI / 180.0;
    double om[2] = {0.4, 0.8}, hd[2] = {0, 180 * deg};
    double hv[4] = {0.9, 0.5, 1.0, 0.6}, hp[4] = {-10 * deg, -30 * deg, 5 * deg, 15 * deg};
    double pv[4] = {1.1 * deg, 0.7 * deg, 0.9 * deg, 0.4 * deg};
    double pp[4] = {80 * deg, 70 * deg, 95 * deg, 100 * deg};
    double rv[4] = {0.2 * deg, 0.1 * deg, 0.3 * deg, 0.05 * deg};
    cr_assert_eq(zm_rao_table_create(2, 2, om, hd, hv, hp, pv, pp, rv, &b, &err), ZM_OK, "%s",
                 err.msg);
    for (int k = 0; k < 50; k++) {
        zm_rao_value va, vb;
        double w = 0.3 + 0.011 * k, rel = 0.07 * k - 1.5;
        zm_rao_table_eval(a, 5.0, w, rel, &va);
        zm_rao_table_eval(b, 5.0, w, rel, &vb);
        cr_assert(va.heave == vb.heave && va.pitch == vb.pitch && va.roll == vb.roll &&
                      va.omega_e == vb.omega_e,
                  "point %d differs", k);
    }
    zm_rao_table_destroy(a);
    zm_rao_table_destroy(b);
    b = NULL;
    double om_bad[2] = {0.8, 0.4};
    cr_assert_eq(zm_rao_table_create(2, 2, om_bad, hd, hv, hp, pv, pp, rv, &b, &err), ZM_EINVAL);
    cr_assert(b == NULL && strstr(err.msg, "frequency 1"), "%s", err.msg);
    double hd_bad[2] = {0, 170 * deg};
    cr_assert_eq(zm_rao_table_create(2, 2, om, hd_bad, hv, hp, pv, pp, rv, &b, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "headings must run from 0"), "%s", err.msg);
    double hv_bad[4] = {0.9, -0.5, 1.0, 0.6};
    cr_assert_eq(zm_rao_table_create(2, 2, om, hd, hv_bad, hp, pv, pp, rv, &b, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "point 1"), "%s", err.msg);
    cr_assert_eq(zm_rao_table_create(1, 2, om, hd, hv, hp, pv, pp, rv, &b, &err), ZM_EINVAL);
    /* an amplitude the file gives as negative: refused with the file's line */
    f = fopen(path, "w");
    fprintf(f, "omega_rad_s,heading_deg,heave_m_m,heave_phase_deg,pitch_deg_m,pitch_phase_deg,"
               "roll_deg_m\n0.4,0,0.9,-10,1.1,80,0.2\n0.8,0,0.5,-30,-0.7,70,0.1\n"
               "0.4,180,1.0,5,0.9,95,0.3\n0.8,180,0.6,15,0.4,100,0.05\n");
    fclose(f);
    cr_assert_eq(zm_rao_table_load(path, &a, &err), ZM_EPARSE);
    cr_assert(a == NULL && strstr(err.msg, "small.csv:3"), "%s", err.msg);
    unlink(path);
    rmdir(dir);
}

/* Bad input names the quantity. */
Test(seakeeping, bad_input)
{
    zm_hull h = ship150();
    zm_water w = {1025, 1.18831e-6};
    zm_rao_model m;
    zm_error err = {0};
    h.gm_m = 0;
    cr_assert_eq(zm_rao_model_init(&m, &h, &w, 0, (double)NAN, (double)NAN, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "GM") != NULL, "%s", err.msg);
    h = ship150();
    h.beam_m = -3;
    cr_assert_eq(zm_rao_model_init(&m, &h, &w, 0, (double)NAN, (double)NAN, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "beam") != NULL, "%s", err.msg);
    zm_seakeeping_config c = config150();
    double mm[ZM_SKM_COUNT];
    cr_assert_eq(zm_seakeeping_moments(&c, 5, 0.0, 0, mm, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "T1") != NULL, "%s", err.msg);
    cr_assert_eq(zm_seakeeping_moments(&c, 5, -2.0, 0, mm, &err), ZM_EINVAL);
    cr_assert_eq(zm_seakeeping_moments(&c, 5, 31.0, 0, mm, &err), ZM_ERANGE);
    cr_assert_eq(zm_seakeeping_moments(&c, -1, 8, 0, mm, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "speed") != NULL, "%s", err.msg);
    cr_assert_eq(zm_seakeeping_moments(&c, 41, 8, 0, mm, &err), ZM_ERANGE);
    cr_assert_eq(zm_seakeeping_moments(&c, 5, 8, (double)NAN, mm, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "heading") != NULL, "%s", err.msg);
    zm_criteria cr;
    zm_criteria_init(&cr, ZM_CRITERIA_MERCHANT, 150, &err);
    zm_sea_state sea = {21, 8, 0, 0, 0, 0, 0};
    zm_seakeeping_result r;
    cr_assert_eq(zm_seakeeping_evaluate(&c, 5, 0, &sea, &cr, &r, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "Hs") != NULL, "%s", err.msg);
    sea.hs_m = 3;
    cr_assert_eq(zm_seakeeping_evaluate(&c, 5, (double)INFINITY, &sea, &cr, &r, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "heading") != NULL, "%s", err.msg);
    zm_sk_table *t;
    cr_assert_eq(zm_sk_table_build(&c, 8, 6, 10, 10, 5, &t, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "T1") != NULL, "%s", err.msg);
    cr_assert(t == NULL);
    cr_assert_eq(zm_criteria_init(&cr, ZM_CRITERIA_MERCHANT, 0, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "length") != NULL, "%s", err.msg);
}

/* The ships of the repository all give a seakeeping configuration. */
Test(seakeeping, ship_files_configure)
{
    const char *names[] = {"kcs.ship", "kvlcc2.ship", "bulker-185.ship", "holtrop-mennen-1982.ship",
                           "s175.ship"};
    for (int i = 0; i < 5; i++) {
        zm_ship *s = load_ship(names[i]);
        for (int k = 0; k < s->ncond; k++) {
            zm_seakeeping_config c;
            zm_error err = {0};
            cr_assert_eq(zm_seakeeping_config_default(s, k, &c, &err), ZM_OK, "%s: %s", names[i],
                         err.msg);
            cr_assert(c.rao.roll_period_s > 3 && c.prop_immersion_m > 0);
        }
        zm_ship_destroy(s);
    }
}
