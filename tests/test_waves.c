/* Tests of the waves module: spectra and spreading, STAWAVE-2 and SNNM in
 * regular waves against published and third-party values, drift side force and yaw moment,
 * and the fast irregular-sea quadrature against adaptive integration.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <gsl/gsl_const_mksa.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_gamma.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "zermelo/waves.h"

#define DEG (M_PI / 180.0)
#define KN GSL_CONST_MKSA_KNOT

/* The S175-like ship of the STAWAVE-2 / SNNM check values: L_PP 175, B 25.4, T 9.5,
 * C_B 0.572 (on L_PP = L_WL), k_yy 0.24, L_E 45, L_R 50; C_M and lcb only
 * for the entrance/run estimate test. */
static zm_hull s175(void)
{
    zm_hull h;
    memset(&h, 0, sizeof h);
    h.lpp_m = 175.0;
    h.lwl_m = 175.0;
    h.loa_m = 183.0;
    h.beam_m = 25.4;
    h.draught_fore_m = 9.5;
    h.draught_aft_m = 9.5;
    h.displacement_m3 = 0.572 * 175.0 * 25.4 * 9.5;
    h.lcb_pct = -1.42;
    h.cm = 0.98;
    h.cwp = 0.70;
    h.wetted_surface_m2 = ZM_UNSET;
    h.half_entrance_rad = ZM_UNSET;
    h.entrance_length_m = 45.0;
    h.run_length_m = 50.0;
    h.kyy = 0.24;
    h.kxx = 0.35;
    h.gm_m = 1.0;
    h.screws = 1;
    return h;
}

static const zm_water SEA = {1025.0, 1.18831e-6};
static const double V15 = 15.0 * KN;

static double omega_of(double lambda_over_l)
{
    return sqrt(2.0 * M_PI * ZM_G / (lambda_over_l * 175.0));
}

/* Normalisation of the [3P] tables: 4 rho g zeta^2 B^2 / L (sta.js). */
static double norm4(void)
{
    return 4.0 * SEA.rho_kg_m3 * ZM_G * 25.4 * 25.4 / 175.0;
}

/* ------------------------------------------------------------ spectra --- */

typedef struct {
    zm_spectrum_kind k;
    double hs, t1;
    int n; /* moment order */
} mom_p;

static double mom_f(double w, void *v)
{
    const mom_p *p = v;
    return pow(w, p->n) * zm_spectrum(p->k, p->hs, p->t1, w);
}

static double moment(zm_spectrum_kind k, double hs, double t1, int n, double a, double b)
{
    mom_p p = {k, hs, t1, n};
    gsl_function F = {mom_f, &p};
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
    double r, e;
    gsl_integration_qag(&F, a, b, 0, 1e-11, 1000, GSL_INTEG_GAUSS61, ws, &r, &e);
    gsl_integration_workspace_free(ws);
    return r;
}

/* Peak frequency by golden-section search on [a, b]. */
static double peak(zm_spectrum_kind k, double hs, double t1, double a, double b)
{
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    for (int i = 0; i < 200; i++) {
        double c = b - g * (b - a), d = a + g * (b - a);
        if (zm_spectrum(k, hs, t1, c) > zm_spectrum(k, hs, t1, d))
            b = d;
        else
            a = c;
    }
    return 0.5 * (a + b);
}

Test(waves, spectrum_check_values)
{
    gsl_set_error_handler_off();
    /* [CALC: an independent integration of the ITTC (1978) spectrum], Hs 4 m,
     * T1 8 s, integrated on [0.05, 5] rad/s;
     * printed to 4-5 digits: tolerances half a unit of the last digit. */
    double m0 = moment(ZM_SPECTRUM_ITTC, 4, 8, 0, 0.05, 5);
    double m1 = moment(ZM_SPECTRUM_ITTC, 4, 8, 1, 0.05, 5);
    double m2 = moment(ZM_SPECTRUM_ITTC, 4, 8, 2, 0.05, 5);
    cr_expect(fabs(m0 - 1.0012) < 5e-5, "ITTC m0 %.5f", m0);
    cr_expect(fabs(2 * M_PI * m0 / m1 - 8.017) < 5e-4, "ITTC T1 %.4f", 2 * M_PI * m0 / m1);
    cr_expect(fabs(2 * M_PI * sqrt(m0 / m2) - 7.43) < 5e-3, "ITTC Tz %.4f",
              2 * M_PI * sqrt(m0 / m2));
    double tp = 2 * M_PI / peak(ZM_SPECTRUM_ITTC, 4, 8, 0.2, 2);
    cr_expect(fabs(tp - 10.37) < 5e-3, "ITTC Tp %.4f", tp);
    m0 = moment(ZM_SPECTRUM_JONSWAP, 4, 8, 0, 0.05, 5);
    m1 = moment(ZM_SPECTRUM_JONSWAP, 4, 8, 1, 0.05, 5);
    cr_expect(fabs(m0 - 1.0009) < 5e-5, "JONSWAP m0 %.5f", m0);
    cr_expect(fabs(2 * M_PI * m0 / m1 - 8.017) < 5e-4, "JONSWAP T1 %.4f", 2 * M_PI * m0 / m1);
    tp = 2 * M_PI / peak(ZM_SPECTRUM_JONSWAP, 4, 8, 0.2, 2);
    cr_expect(fabs(tp - 9.60) < 5e-3, "JONSWAP Tp %.4f", tp);
}

Test(waves, spectrum_moments_full_range)
{
    gsl_set_error_handler_off();
    /* High-entropy sea state; [1e-3, 500] rad/s holds all but 1e-9 of m1. */
    double hs = 3.271, t1 = 9.43;
    for (int k = 0; k < 2; k++) {
        zm_spectrum_kind kind = k ? ZM_SPECTRUM_JONSWAP : ZM_SPECTRUM_ITTC;
        double m0 = moment(kind, hs, t1, 0, 1e-3, 500);
        double m1 = moment(kind, hs, t1, 1, 1e-3, 500);
        double m2 = moment(kind, hs, t1, 2, 1e-3, 500);
        /* m0 = Hs^2/16: the ITTC coefficients 173/691 give Hs^2/15.98
         * (+0.145 %), JONSWAP's 155/944 with gamma = 3.3 a similar rounding:
         * within 0.2 %. */
        cr_expect(fabs(m0 / (hs * hs / 16) - 1) < 2e-3, "kind %d m0 %.5f vs %.5f", k, m0,
                  hs * hs / 16);
        /* T1 = 2 pi m0/m1 recovered: ITTC exactly 2 pi / (691^(1/4) Gamma(3/4))
         * = 1.00006 T1; JONSWAP's coefficients are rounded alike: 0.1 %. */
        cr_expect(fabs(2 * M_PI * m0 / m1 / t1 - 1) < 1e-3, "kind %d T1 %.4f", k,
                  2 * M_PI * m0 / m1);
        if (k == 0) {
            double exact = 2 * M_PI / (pow(691.0, 0.25) * gsl_sf_gamma(0.75));
            cr_expect(fabs(2 * M_PI * m0 / m1 / t1 - exact) < 1e-7);
            /* Tz = 0.921 T1 and Tp = 1.296 T1 (ITTC 1978, 3 digits); in
             * closed form Tz/T1 = 2 pi/(691 pi)^(1/4) = 0.92052, which the
             * moments give to 1e-5 and the 3-digit value rounds up: 1e-3. */
            double tz = 2 * M_PI * sqrt(m0 / m2) / t1;
            cr_expect(fabs(tz - 2 * M_PI / pow(691.0 * M_PI, 0.25)) < 1e-5, "Tz/T1 %.5f", tz);
            cr_expect(fabs(tz - 0.921) < 1e-3, "Tz/T1 %.4f", tz);
            double tp = 2 * M_PI / peak(kind, hs, t1, 0.1, 2);
            cr_expect(fabs(tp / t1 - 1.296) < 5e-4, "Tp/T1 %.4f", tp / t1);
        } else {
            /* JONSWAP Tp ~ 1.199 T1 (ITTC JONSWAP form, "approximately"): the
             * peak sits where 0.191 omega T1 = 1, i.e. Tp/T1 = 1.2001. */
            double tp = 2 * M_PI / peak(kind, hs, t1, 0.1, 2);
            cr_expect(fabs(tp / t1 - 1.199) < 2e-3, "JONSWAP Tp/T1 %.4f", tp / t1);
        }
    }
    /* no energy at or below zero frequency, or without waves */
    cr_expect(zm_spectrum(ZM_SPECTRUM_ITTC, 3, 8, 0) == 0);
    cr_expect(zm_spectrum(ZM_SPECTRUM_ITTC, 3, 8, -1) == 0);
    cr_expect(zm_spectrum(ZM_SPECTRUM_JONSWAP, 0, 8, 0.7) == 0);
}

static double spread_f(double t, void *v)
{
    (void)v;
    return zm_spreading(ZM_SPREADING_COS2, t);
}

Test(waves, spreading)
{
    gsl_set_error_handler_off();
    gsl_function F = {spread_f, NULL};
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(100);
    double r, e, pts[] = {-M_PI, -M_PI_2, M_PI_2, M_PI};
    gsl_integration_qagp(&F, pts, 4, 0, 1e-12, 100, ws, &r, &e);
    gsl_integration_workspace_free(ws);
    cr_expect(fabs(r - 1) < 1e-10, "cos^2 integrates to %.12f", r); /* exact: 1 */
    cr_expect(fabs(zm_spreading(ZM_SPREADING_COS2, 0) - 2 / M_PI) < 1e-15);
    cr_expect(zm_spreading(ZM_SPREADING_COS2, 1.7) == 0); /* beyond pi/2 */
    cr_expect(fabs(zm_spreading(ZM_SPREADING_COS2, 0.4) - zm_spreading(ZM_SPREADING_COS2, -0.4)) <
              1e-15);
    cr_expect(fabs(zm_spreading(ZM_SPREADING_COS2, 0.4 + 2 * M_PI) -
                   zm_spreading(ZM_SPREADING_COS2, 0.4)) < 1e-14); /* wrapped */
    cr_expect(zm_spreading(ZM_SPREADING_NONE, 0) == 1);
    cr_expect(zm_spreading(ZM_SPREADING_NONE, 0.1) == 0);
}

/* ------------------------------------------------------ regular waves --- */

Test(waves, stawave2_table)
{
    /* STAWAVE-2 (ITTC 7.5-04-01-01.1, 2017) [3P] (Johann426/sta.js, g = 9.80665), normalised by
     * 4 rho g zeta^2 B^2/L, printed to 4 decimals. Tolerance: 5e-5 for the
     * print plus 0.04 % of the value for this project's g = 9.81 (which
     * enters through Fr; its measured effect is <= 0.03 %). */
    const double lr[] = {0.30, 0.50, 0.70, 0.90, 1.00, 1.10, 1.20, 1.50, 2.00};
    const double ref[] = {0.5785, 0.7583, 1.0040, 1.2188, 1.2737, 1.2725, 1.1052, 0.4497, 0.1014};
    zm_hull h = s175();
    for (int i = 0; i < 9; i++) {
        double r = zm_raw_stawave2(&h, &SEA, V15, omega_of(lr[i])) / norm4();
        cr_expect(fabs(r - ref[i]) < 5e-5 + 4e-4 * ref[i], "lambda/L %.2f: %.5f vs %.4f", lr[i], r,
                  ref[i]);
    }
}

Test(waves, snnm_table)
{
    /* Liu & Papanikolaou (2020) SNNM [3P] (sta.js and a public Python transcription agree),
     * L&P heading 180 deg (head) and 150 deg, i.e. project angles 0 and 30
     * deg; printed to 3 decimals: 5e-4 plus 0.04 % for g as above. */
    const double lr[] = {0.3, 0.5, 0.7, 1.0, 1.2, 1.5, 2.0};
    const double head[] = {1.046, 0.821, 1.046, 2.053, 1.659, 0.669, 0.165};
    const double b150[] = {0.758, 0.699, 1.123, 1.695, 0.935, 0.352, 0.091};
    zm_hull h = s175();
    for (int i = 0; i < 7; i++) {
        double w = omega_of(lr[i]);
        double r0 = zm_raw_snnm(&h, &SEA, V15, w, 0.0) / norm4();
        double r30 = zm_raw_snnm(&h, &SEA, V15, w, 30 * DEG) / norm4();
        cr_expect(fabs(r0 - head[i]) < 5e-4 + 4e-4 * head[i], "head %.1f: %.4f vs %.3f", lr[i], r0,
                  head[i]);
        cr_expect(fabs(r30 - b150[i]) < 5e-4 + 4e-4 * b150[i], "150 deg %.1f: %.4f vs %.3f", lr[i],
                  r30, b150[i]);
    }
}

Test(waves, grid_equals_pointwise)
{
    /* The grid functions must give the pointwise values (same arithmetic,
     * factors computed once): relative 1e-12. */
    zm_hull h = s175();
    double om[5] = {0.31, 0.577, 0.93, 1.41, 2.7};
    double th[4] = {-2.9, -0.2, 1.1, 2.5};
    double r[20], y[20], n[20], s2[5];
    zm_raw_snnm_grid(&h, &SEA, 6.3, om, 5, th, 4, r);
    zm_drift_regular_grid(&h, &SEA, 6.3, om, 5, th, 4, y, n);
    zm_raw_stawave2_grid(&h, &SEA, 6.3, om, 5, s2);
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 5; i++) {
            double p = zm_raw_snnm(&h, &SEA, 6.3, om[i], th[j]);
            zm_force f;
            zm_drift_regular(&h, &SEA, 6.3, om[i], th[j], &f);
            cr_expect(fabs(r[j * 5 + i] - p) <= 1e-12 * fabs(p));
            cr_expect(fabs(y[j * 5 + i] - f.y_n) <= 1e-12 * fabs(f.y_n));
            cr_expect(fabs(n[j * 5 + i] - f.mz_nm) <= 1e-12 * fabs(f.mz_nm));
            cr_expect(f.x_n == 0);
        }
    for (int i = 0; i < 5; i++)
        cr_expect(fabs(s2[i] - zm_raw_stawave2(&h, &SEA, 6.3, om[i])) <= 1e-12 * s2[i]);
}

Test(waves, regular_symmetry_and_sign)
{
    zm_hull h = s175();
    for (double t = 5 * DEG; t < M_PI; t += 17 * DEG)
        for (double lr = 0.35; lr < 2.5; lr += 0.4) {
            double w = omega_of(lr);
            double a = zm_raw_snnm(&h, &SEA, V15, w, t), b = zm_raw_snnm(&h, &SEA, V15, w, -t);
            cr_expect(fabs(a - b) <= 1e-12 * fabs(a), "R_AW even in heading");
            zm_force p, m;
            zm_drift_regular(&h, &SEA, V15, w, t, &p);
            zm_drift_regular(&h, &SEA, V15, w, -t, &m);
            cr_expect(fabs(p.y_n + m.y_n) <= 1e-9 * fabs(p.y_n) + 1e-9, "Y odd");
            cr_expect(fabs(p.mz_nm + m.mz_nm) <= 1e-9 * fabs(p.mz_nm) + 1e-6, "N odd");
            /* waves from starboard push the ship to port */
            cr_expect(p.y_n <= 0, "Y %g at %.0f deg", p.y_n, t / DEG);
        }
    /* waves from the starboard bow turn the bow to port (mz < 0) */
    zm_force f;
    zm_drift_regular(&h, &SEA, V15, omega_of(0.3), 20 * DEG, &f);
    cr_expect(f.mz_nm < 0 && f.y_n < 0);
    /* and from the starboard quarter the stern: bow to starboard (mz > 0) */
    zm_drift_regular(&h, &SEA, V15, omega_of(0.3), 160 * DEG, &f);
    cr_expect(f.mz_nm > 0 && f.y_n < 0);
}

Test(waves, head_exceeds_following)
{
    zm_hull h = s175();
    for (double lr = 0.3; lr < 2.2; lr += 0.1) {
        double w = omega_of(lr);
        double hd = zm_raw_snnm(&h, &SEA, V15, w, 0), fl = zm_raw_snnm(&h, &SEA, V15, w, M_PI);
        cr_expect(hd > fl, "lambda/L %.1f head %g following %g", lr, hd, fl);
    }
    zm_wave_options o = {ZM_SPECTRUM_ITTC, ZM_SPREADING_COS2, ZM_RAW_SNNM};
    zm_force a, b;
    cr_assert(zm_wave_loads(&h, &SEA, &o, V15, 3, 7, 0, &a, NULL, NULL) == ZM_OK);
    cr_assert(zm_wave_loads(&h, &SEA, &o, V15, 3, 7, M_PI, &b, NULL, NULL) == ZM_OK);
    cr_expect(-a.x_n > -b.x_n && a.x_n < 0);
}

Test(waves, short_and_long_wave_limits)
{
    zm_hull h = s175();
    double E1 = atan(0.495 * 25.4 / 45.0);
    double cb = 0.572, w = omega_of(0.005); /* lambda = 0.9 m */
    /* Short head waves at zero speed: only the entrance reflects, with
     * alpha_T -> 1 and no motion: R/zeta^2 = rho g (2.25/2) B sin^2 E1
     * (0.87/C_B)^1 (L&P 2020, R1 + R2 at alpha = pi, Fn = 0). alpha_T = 1
     * to rounding here, the motion part is 2e-9 of the total: 1e-8. */
    double lim = SEA.rho_kg_m3 * ZM_G * 2.25 / 2.0 * 25.4 * pow(sin(E1), 2) * (0.87 / cb);
    double r = zm_raw_snnm(&h, &SEA, 0.0, w, 0.0);
    cr_expect(fabs(r / lim - 1) < 1e-8, "short-wave SNNM %g vs %g", r, lim);
    /* STAWAVE-2: alpha_1 -> f1 = 0.692 (V/sqrt(gT))^0.769 + 1.81 C_B^6.95 */
    double f1 = 0.692 * pow(V15 / sqrt(9.5 * ZM_G), 0.769) + 1.81 * pow(cb, 6.95);
    double s = zm_raw_stawave2(&h, &SEA, V15, w);
    cr_expect(fabs(s / (0.5 * SEA.rho_kg_m3 * ZM_G * 25.4 * f1) - 1) < 1e-6, "short-wave STA2");
    /* Beam seas, zero speed, short waves: full reflection on the weather
     * side, Y = -1/2 rho g sum l sin^2(g) n_y over its segments. */
    double b = 0.495 * 25.4, le = 45, lr = 50;
    double e1 = atan2(b, le), e2 = atan2(b, lr);
    double ysum = hypot(le, b) * pow(cos(e1), 3) + (175 - le - lr) + hypot(lr, b) * pow(cos(e2), 3);
    zm_force f;
    zm_drift_regular(&h, &SEA, 0.0, w, M_PI_2, &f);
    cr_expect(fabs(f.y_n / (-0.5 * SEA.rho_kg_m3 * ZM_G * ysum) - 1) < 1e-9, "beam Y %g", f.y_n);
    /* Long waves: drift exactly zero beyond lambda = 2.5 L (alpha_T cut-off),
     * SNNM and STAWAVE-2 below 1e-3 of their peak values. */
    double wl = omega_of(6.0);
    zm_drift_regular(&h, &SEA, V15, wl, 1.0, &f);
    cr_expect(f.y_n == 0 && f.mz_nm == 0);
    cr_expect(fabs(zm_raw_snnm(&h, &SEA, V15, wl, 0)) < 1e-3 * 2.05 * norm4());
    cr_expect(fabs(zm_raw_stawave2(&h, &SEA, V15, wl)) < 1e-3 * 1.27 * norm4());
    cr_expect(zm_raw_snnm(&h, &SEA, V15, 0.0, 0) == 0);
}

Test(waves, following_sea_branch)
{
    /* L&P (2020) alpha = 0: a2 = 0.0072 (2V/V_g - 1) below V = V_g, so at
     * zero speed the following-sea motion part pushes the ship ahead, and
     * with the run's reflection R_AW < 0. */
    zm_hull h = s175();
    for (double lr = 0.4; lr < 2.0; lr += 0.3)
        cr_expect(zm_raw_snnm(&h, &SEA, 0.0, omega_of(lr), M_PI) < 0, "lambda/L %.1f", lr);
    /* Continuity of the piecewise definition: across V = V_g and across
     * Fr_rel = 0.12 (a2 continuous, a1 jumps there by (0.87/C_B)^0.12:
     * allow that jump), and across beam seas (alpha = pi/2) in heading. */
    double w = 0.9, vg = ZM_G / (2 * w);
    double below = zm_raw_snnm(&h, &SEA, vg * (1 - 1e-9), w, M_PI);
    double above = zm_raw_snnm(&h, &SEA, vg * (1 + 1e-9), w, M_PI);
    cr_expect(fabs(below - above) < 1e-6 * fabs(below) + 1e-3, "at V_g: %g %g", below, above);
    double b1 = zm_raw_snnm(&h, &SEA, V15, 0.8, M_PI_2 - 1e-9);
    double b2 = zm_raw_snnm(&h, &SEA, V15, 0.8, M_PI_2 + 1e-9);
    cr_expect(fabs(b1 - b2) < 1e-6 * fabs(b1), "at beam: %g %g", b1, b2);
}

/* ---------------------------------------------------- irregular seas --- */

Test(waves, irregular_calc_values)
{
    /* STAWAVE-2 / SNNM [CALC: an independent transcription], head seas, ITTC spectrum, V = 15 kn.
     * Those values integrate omega over [0.05, 3] rad/s with g = 9.80665:
     * a transcription of that (reference integrator below, truncated)
     * reproduces the long-crested values to 0.1 % (the g difference is
     * <= 0.05 %). zm_wave_loads integrates all frequencies: the short-wave
     * tail above 3 rad/s adds 0.35/0.15 % (STAWAVE-2) and 1.2/0.55 %
     * (SNNM, whose reflection grows with omega V); with cos^2 spreading the
     * [CALC] values are a further ~0.7 % lower than our integration (their
     * direction discretisation is unknown): tolerances 0.5 %, 1.5 %, 2.2 %. */
    zm_hull h = s175();
    zm_wave_options sta = {ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_STAWAVE2};
    zm_wave_options sl = {ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_SNNM};
    zm_wave_options sc = {ZM_SPECTRUM_ITTC, ZM_SPREADING_COS2, ZM_RAW_SNNM};
    const double hs[2] = {3, 4}, t1[2] = {6.7, 8};
    const double r_sta[2] = {134.7e3, 261.0e3}, r_sl[2] = {192.9e3, 366.4e3},
                 r_sc[2] = {176.1e3, 318.7e3};
    for (int c = 0; c < 2; c++) {
        zm_force f;
        zm_warnings wn;
        zm_warnings_clear(&wn);
        cr_assert(zm_wave_loads(&h, &SEA, &sta, V15, hs[c], t1[c], 0, &f, &wn, NULL) == ZM_OK);
        cr_expect(fabs(-f.x_n / r_sta[c] - 1) < 5e-3, "STA2 %g", -f.x_n);
        cr_expect(wn.count == 0, "the S175 lies inside STAWAVE-2's range");
        cr_assert(zm_wave_loads(&h, &SEA, &sl, V15, hs[c], t1[c], 0, &f, NULL, NULL) == ZM_OK);
        cr_expect(fabs(-f.x_n / r_sl[c] - 1) < 1.5e-2, "SNNM long-crested %g", -f.x_n);
        cr_assert(zm_wave_loads(&h, &SEA, &sc, V15, hs[c], t1[c], 0, &f, NULL, NULL) == ZM_OK);
        cr_expect(fabs(-f.x_n / r_sc[c] - 1) < 2.2e-2, "SNNM cos^2 %g", -f.x_n);
    }
}

/* Reference: nested adaptive GSL quadrature of the pointwise functions. */
typedef struct {
    const zm_hull *h;
    const zm_wave_options *o;
    double V, hs, t1, mean, th, wlo, whi;
    int comp; /* 0 X, 1 Y, 2 N */
    gsl_integration_workspace *wi;
} ref_p;

static double ref_fw(double w, void *v)
{
    ref_p *p = v;
    double r;
    if (p->comp == 0) {
        if (p->o->method == ZM_RAW_SNNM)
            r = -zm_raw_snnm(p->h, &SEA, p->V, w, p->th);
        else
            r = fabs(remainder(p->th, 2 * M_PI)) <= M_PI / 4 ? -zm_raw_stawave2(p->h, &SEA, p->V, w)
                                                             : 0.0;
    } else {
        zm_force f;
        zm_drift_regular(p->h, &SEA, p->V, w, p->th, &f);
        r = p->comp == 1 ? f.y_n : f.mz_nm;
    }
    return 2 * r * zm_spectrum(p->o->spectrum, p->hs, p->t1, w);
}

static double ref_inner(ref_p *p, double epsrel)
{
    gsl_function F = {ref_fw, p};
    /* break at the kinks: lambda = 2.5 L, V = V_g, Fr_rel = 0.12 */
    double k[3] = {sqrt(2 * M_PI * ZM_G / (2.5 * 175)), ZM_G / (2 * p->V),
                   ZM_G / (2 * (p->V - 0.12 * sqrt(ZM_G * 175)))};
    double pts[5];
    int n = 0;
    pts[n++] = p->wlo;
    for (int i = 0; i < 3; i++)
        if (k[i] > p->wlo && k[i] < p->whi && isfinite(k[i]))
            pts[n++] = k[i];
    pts[n++] = p->whi;
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && pts[j] < pts[j - 1]; j--) {
            double t = pts[j];
            pts[j] = pts[j - 1];
            pts[j - 1] = t;
        }
    double r, e;
    gsl_integration_qagp(&F, pts, (size_t)n, 0, epsrel, 1000, p->wi, &r, &e);
    return r;
}

static double ref_ft(double th, void *v)
{
    ref_p *p = v;
    p->th = th;
    return zm_spreading(ZM_SPREADING_COS2, th - p->mean) * ref_inner(p, 1e-7);
}

static double ref_load(const zm_hull *h, const zm_wave_options *o, double V, double hs, double t1,
                       double mean, int comp, double wlo, double whi)
{
    gsl_set_error_handler_off();
    ref_p p = {h, o, V, hs, t1, mean, mean, wlo, whi, comp, gsl_integration_workspace_alloc(1000)};
    double res, e;
    if (o->spreading == ZM_SPREADING_NONE) {
        res = ref_inner(&p, 1e-9);
    } else {
        /* break at the headings where SNNM's segments switch, at beam, at
         * following seas and at STAWAVE-2's +-45 deg */
        double le = 45, lr = 50, e1 = atan(0.495 * 25.4 / le), e2 = atan(0.495 * 25.4 / lr);
        double base[7] = {e1, M_PI - e1, e2, M_PI - e2, M_PI_2, M_PI, M_PI / 4};
        double lo = mean - M_PI_2, hi = mean + M_PI_2, pts[20];
        int n = 0;
        pts[n++] = lo;
        for (int b = 0; b < 7; b++)
            for (int s = -1; s <= 1; s += 2) {
                double c = s * base[b], v = c + 2 * M_PI * ceil((lo - c) / (2 * M_PI));
                if (v > lo && v < hi)
                    pts[n++] = v;
            }
        pts[n++] = hi;
        for (int i = 1; i < n; i++)
            for (int j = i; j > 0 && pts[j] < pts[j - 1]; j--) {
                double t = pts[j];
                pts[j] = pts[j - 1];
                pts[j - 1] = t;
            }
        gsl_integration_workspace *wo = gsl_integration_workspace_alloc(1000);
        gsl_function F = {ref_ft, &p};
        gsl_integration_qagp(&F, pts, (size_t)n, 0, 1e-6, 1000, wo, &res, &e);
        gsl_integration_workspace_free(wo);
    }
    gsl_integration_workspace_free(p.wi);
    return res;
}

Test(waves, irregular_calc_values_truncated)
{
    /* The [CALC] long-crested values reproduced with their frequency range
     * [0.05, 3] rad/s: 0.1 % (g = 9.81 here against their 9.80665). */
    zm_hull h = s175();
    zm_wave_options sta = {ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_STAWAVE2};
    zm_wave_options sl = {ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_SNNM};
    const double hs[2] = {3, 4}, t1[2] = {6.7, 8};
    const double r_sta[2] = {134.7e3, 261.0e3}, r_sl[2] = {192.9e3, 366.4e3};
    for (int c = 0; c < 2; c++) {
        double a = -ref_load(&h, &sta, V15, hs[c], t1[c], 0, 0, 0.05, 3.0);
        double b = -ref_load(&h, &sl, V15, hs[c], t1[c], 0, 0, 0.05, 3.0);
        cr_expect(fabs(a / r_sta[c] - 1) < 1e-3, "STA2 truncated %g", a);
        cr_expect(fabs(b / r_sl[c] - 1) < 1e-3, "SNNM truncated %g", b);
    }
}

Test(waves, fast_quadrature_against_adaptive)
{
    /* zm_wave_loads' fixed Gauss-Legendre rules against adaptive quadrature
     * of the pointwise functions over [0.02, 40] omega_m (the spectrum
     * outside holds < 1e-9 of m0): within 0.1 % of each component. Cases
     * cover both spectra, both spreadings, both methods, oblique, beam and
     * following seas, zero and high speed. */
    zm_hull h = s175();
    struct {
        zm_wave_options o;
        double hs, t1, mean, v_kn;
        int lateral; /* also compare Y and N */
    } c[] = {
        {{ZM_SPECTRUM_ITTC, ZM_SPREADING_COS2, ZM_RAW_SNNM}, 2.385, 5.3, 0.7, 12, 1},
        {{ZM_SPECTRUM_JONSWAP, ZM_SPREADING_COS2, ZM_RAW_SNNM}, 6.1, 11.2, 2.2, 8, 1},
        {{ZM_SPECTRUM_ITTC, ZM_SPREADING_COS2, ZM_RAW_STAWAVE2}, 4.4, 8.3, 0.5, 17, 0},
        {{ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_SNNM}, 3.3, 7.9, 1.9, 0, 1},
        {{ZM_SPECTRUM_JONSWAP, ZM_SPREADING_NONE, ZM_RAW_SNNM}, 5.0, 9.0, M_PI, 14, 0},
    };
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        double V = c[k].v_kn * KN, wm = 2 * M_PI / c[k].t1;
        zm_force f;
        cr_assert(zm_wave_loads(&h, &SEA, &c[k].o, V, c[k].hs, c[k].t1, c[k].mean, &f, NULL,
                                NULL) == ZM_OK);
        double rx = ref_load(&h, &c[k].o, V, c[k].hs, c[k].t1, c[k].mean, 0, 0.02 * wm, 40 * wm);
        cr_expect(fabs(f.x_n / rx - 1) < 1e-3, "case %zu X %g ref %g", k, f.x_n, rx);
        if (c[k].lateral) {
            double ry =
                ref_load(&h, &c[k].o, V, c[k].hs, c[k].t1, c[k].mean, 1, 0.02 * wm, 40 * wm);
            double rn =
                ref_load(&h, &c[k].o, V, c[k].hs, c[k].t1, c[k].mean, 2, 0.02 * wm, 40 * wm);
            cr_expect(fabs(f.y_n / ry - 1) < 1e-3, "case %zu Y %g ref %g", k, f.y_n, ry);
            cr_expect(fabs(f.mz_nm / rn - 1) < 1e-3, "case %zu N %g ref %g", k, f.mz_nm, rn);
        }
    }
    /* Following quartering seas nearly cancel X (motion part against the
     * run's forward push): there 0.1 % of the head-sea value. */
    zm_wave_options o = {ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_SNNM};
    double V = 8 * KN, wm = 2 * M_PI / 11.2;
    zm_force f, fh;
    cr_assert(zm_wave_loads(&h, &SEA, &o, V, 6.1, 11.2, 2.2, &f, NULL, NULL) == ZM_OK);
    cr_assert(zm_wave_loads(&h, &SEA, &o, V, 6.1, 11.2, 0.0, &fh, NULL, NULL) == ZM_OK);
    double rx = ref_load(&h, &o, V, 6.1, 11.2, 2.2, 0, 0.02 * wm, 40 * wm);
    cr_expect(fabs(f.x_n - rx) < 1e-3 * fabs(fh.x_n), "X %g ref %g head %g", f.x_n, rx, fh.x_n);
}

Test(waves, irregular_symmetry)
{
    /* x even, y and mz odd in the mean heading; head seas: no side force. */
    zm_hull h = s175();
    zm_wave_options o = {ZM_SPECTRUM_JONSWAP, ZM_SPREADING_COS2, ZM_RAW_SNNM};
    for (double t = 0.31; t < M_PI; t += 0.7) {
        zm_force a, b;
        cr_assert(zm_wave_loads(&h, &SEA, &o, 6.1, 3.7, 8.6, t, &a, NULL, NULL) == ZM_OK);
        cr_assert(zm_wave_loads(&h, &SEA, &o, 6.1, 3.7, 8.6, -t, &b, NULL, NULL) == ZM_OK);
        /* mirrored node sets: agreement to rounding (1e-9 of the scale) */
        cr_expect(fabs(a.x_n - b.x_n) < 1e-9 * fabs(a.x_n) + 1e-6);
        cr_expect(fabs(a.y_n + b.y_n) < 1e-9 * fabs(a.y_n) + 1e-6);
        cr_expect(fabs(a.mz_nm + b.mz_nm) < 1e-9 * fabs(a.mz_nm) + 1e-3);
        cr_expect(a.y_n < 0, "waves from starboard push to port");
    }
    zm_force f;
    cr_assert(zm_wave_loads(&h, &SEA, &o, 6.1, 3.7, 8.6, 0, &f, NULL, NULL) == ZM_OK);
    cr_expect(fabs(f.y_n) < 1e-9 * fabs(f.x_n) && fabs(f.mz_nm) < 1e-6 * fabs(f.x_n));
    /* loads scale with Hs^2 */
    zm_force g2;
    cr_assert(zm_wave_loads(&h, &SEA, &o, 6.1, 7.4, 8.6, 0.9, &g2, NULL, NULL) == ZM_OK);
    cr_assert(zm_wave_loads(&h, &SEA, &o, 6.1, 3.7, 8.6, 0.9, &f, NULL, NULL) == ZM_OK);
    cr_expect(fabs(g2.x_n / f.x_n - 4) < 1e-12 && fabs(g2.y_n / f.y_n - 4) < 1e-12);
}

Test(waves, stawave2_sector)
{
    /* STAWAVE-2 corrects waves within +-45 deg of the bow as head waves and
     * the others not at all; Y and N still come from the drift integral. */
    zm_hull h = s175();
    zm_wave_options o = {ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_STAWAVE2};
    zm_force a, b, c;
    cr_assert(zm_wave_loads(&h, &SEA, &o, V15, 3, 7, 0, &a, NULL, NULL) == ZM_OK);
    cr_assert(zm_wave_loads(&h, &SEA, &o, V15, 3, 7, 44 * DEG, &b, NULL, NULL) == ZM_OK);
    cr_assert(zm_wave_loads(&h, &SEA, &o, V15, 3, 7, 46 * DEG, &c, NULL, NULL) == ZM_OK);
    cr_expect(a.x_n == b.x_n && a.x_n < 0 && c.x_n == 0);
    cr_expect(c.y_n < 0);
    /* cos^2 spreading about beam seas: the share of the spreading within
     * 45 deg of the bow is int_0^(pi/4) (2/pi) sin^2 = (pi/4 - 1/2)/pi. */
    o.spreading = ZM_SPREADING_COS2;
    cr_assert(zm_wave_loads(&h, &SEA, &o, V15, 3, 7, M_PI_2, &b, NULL, NULL) == ZM_OK);
    cr_expect(fabs(b.x_n / a.x_n - (M_PI / 4 - 0.5) / M_PI) < 1e-12, "share %g", b.x_n / a.x_n);
}

/* ------------------------------------------------------- errors, misc --- */

Test(waves, errors_and_zero)
{
    zm_hull h = s175();
    zm_wave_options o = {ZM_SPECTRUM_ITTC, ZM_SPREADING_COS2, ZM_RAW_SNNM};
    zm_force f = {1, 1, 1};
    zm_error e;
    /* Hs = 0 gives exactly zero, also with T1 = 0 (calm) */
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, 0, 0, 0.3, &f, NULL, &e) == ZM_OK);
    cr_expect(f.x_n == 0 && f.y_n == 0 && f.mz_nm == 0);
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, 25, 8, 0, &f, NULL, &e) == ZM_ERANGE);
    cr_expect(strstr(e.msg, "Hs") && strstr(e.msg, "0-20"), "%s", e.msg);
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, -0.1, 8, 0, &f, NULL, &e) == ZM_ERANGE);
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, 2, 31, 0, &f, NULL, &e) == ZM_ERANGE);
    cr_expect(strstr(e.msg, "T1") && strstr(e.msg, "0-30"), "%s", e.msg);
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, 2, -1, 0, &f, NULL, &e) == ZM_ERANGE);
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, 2, 0, 0, &f, NULL, &e) == ZM_EINVAL);
    cr_expect(strstr(e.msg, "T1") != NULL, "%s", e.msg);
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, NAN, 8, 0, &f, NULL, &e) == ZM_EINVAL);
    cr_expect(zm_wave_loads(&h, &SEA, &o, -1, 2, 8, 0, &f, NULL, &e) == ZM_EINVAL);
    cr_expect(strstr(e.msg, "speed") != NULL, "%s", e.msg);
    cr_expect(zm_wave_loads(&h, &SEA, &o, V15, 2, 8, NAN, &f, NULL, &e) == ZM_EINVAL);
    /* hull fields named */
    zm_hull b = h;
    b.kyy = 0;
    cr_expect(zm_wave_loads(&b, &SEA, &o, V15, 2, 8, 0, &f, NULL, &e) == ZM_EINVAL);
    cr_expect(strstr(e.msg, "kyy") != NULL, "%s", e.msg);
    cr_expect(isnan(zm_raw_snnm(&b, &SEA, V15, 0.6, 0)), "invalid hull: NaN, documented");
    b = h;
    b.entrance_length_m = ZM_UNSET;
    b.cm = ZM_UNSET;
    cr_expect(zm_wave_loads(&b, &SEA, &o, V15, 2, 8, 0, &f, NULL, &e) == ZM_EINVAL);
    cr_expect(strstr(e.msg, "cm") != NULL, "%s", e.msg);
    b = h;
    b.draught_aft_m = 30;
    cr_expect(zm_wave_loads(&b, &SEA, &o, V15, 2, 8, 0, &f, NULL, &e) == ZM_EINVAL);
    cr_expect(strstr(e.msg, "beam_m") != NULL, "%s", e.msg);
    b = h;
    b.run_length_m = -3;
    cr_expect(zm_wave_loads(&b, &SEA, &o, V15, 2, 8, 0, &f, NULL, &e) == ZM_EINVAL);
    cr_expect(strstr(e.msg, "run_length_m") != NULL, "%s", e.msg);
    /* STAWAVE-2 outside its stated range warns but computes */
    zm_wave_options s = {ZM_SPECTRUM_ITTC, ZM_SPREADING_NONE, ZM_RAW_STAWAVE2};
    zm_warnings w;
    zm_warnings_clear(&w);
    cr_expect(zm_wave_loads(&h, &SEA, &s, 0.5, 2, 8, 0, &f, &w, &e) == ZM_OK);
    cr_expect(w.count == 1 && strstr(w.text[0], "Froude") != NULL);
}

Test(waves, entrance_run_estimate)
{
    /* Holtrop & Mennen (1982) L_R = L (1 - C_P + 0.06 C_P lcb/(4 C_P - 1)),
     * mirrored for L_E; S175: C_P = 0.572/0.98, lcb = -1.42 % (exact). */
    zm_hull h = s175();
    h.entrance_length_m = ZM_UNSET;
    h.run_length_m = ZM_UNSET;
    double le, lr, cp = 0.572 / 0.98, c = 0.06 * cp * -1.42 / (4 * cp - 1);
    cr_assert(zm_wave_entrance_run(&h, &le, &lr, NULL) == ZM_OK);
    cr_expect(fabs(lr - 175 * (1 - cp + c)) < 1e-9 && fabs(le - 175 * (1 - cp - c)) < 1e-9,
              "L_E %g L_R %g", le, lr);
    cr_expect(le > lr, "lcb aft of midship: finer, longer entrance");
    /* a fine hull without parallel body: scaled to fill L_pp */
    h.displacement_m3 *= 0.8;
    cr_assert(zm_wave_entrance_run(&h, &le, &lr, NULL) == ZM_OK);
    cr_expect(fabs(le + lr - 175) < 1e-9);
}

#if defined(__SANITIZE_ADDRESS__)
#define ZM_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ZM_SANITIZED 1
#endif
#endif

Test(waves, speed_of_wave_loads)
{
#ifdef ZM_SANITIZED
    cr_skip_test("timing is meaningless under sanitizers");
#else
    /* Target 30 us per call (the speed solver calls it ~8 times per solve
     * at >= 2000 solves/s); measured about 21 us on the project machine.
     * Asserted with a 4x margin against a loaded CI machine: 120 us; the
     * best of 5 batches is reported. */
    zm_hull h = s175();
    zm_wave_options o = {ZM_SPECTRUM_ITTC, ZM_SPREADING_COS2, ZM_RAW_SNNM};
    double best = 1e9;
    for (int r = 0; r < 5; r++) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        double s = 0;
        for (int i = 0; i < 400; i++) {
            zm_force f;
            zm_wave_loads(&h, &SEA, &o, 5 + 0.01 * i, 3 + 0.003 * i, 6 + 0.01 * i, 0.017 * i, &f,
                          NULL, NULL);
            s += f.x_n;
        }
        clock_gettime(CLOCK_MONOTONIC, &b);
        double us = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / 400e3;
        if (us < best)
            best = us;
        cr_expect(s < 0);
    }
    cr_log_info("zm_wave_loads (SNNM, cos^2): %.1f us per call", best);
    cr_expect(best < 120, "%.1f us per call", best);
#endif
}
