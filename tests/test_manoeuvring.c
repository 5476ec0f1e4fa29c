/* Tests of the MMG straight-course hull, wake and rudder model against the
 * KVLCC2 data of Yasukawa & Yoshimura (2015), J. Mar. Sci.
 * Technol. 20, tables 1-4 [PUB].
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <malloc.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "zermelo/manoeuvring.h"

#define DEG (3.14159265358979323846 / 180.0)
#define RHO 1025.0
/* Transcription checks: expected values computed by hand (double precision,
 * another order of operations) from the same equations; 1e-9 relative
 * leaves room only for rounding. */
#define TRANSCRIPTION_TOL 1e-9

static int rel_close(double got, double want, double tol)
{
    return fabs(got - want) <= tol * fabs(want);
}

/* KVLCC2 full scale, Yasukawa & Yoshimura (2015) table 1 [PUB]. */
static zm_hull kvlcc2(void)
{
    zm_hull h;
    memset(&h, 0, sizeof h);
    h.lpp_m = 320.0;
    h.lwl_m = 325.5;
    h.beam_m = 58.0;
    h.draught_fore_m = h.draught_aft_m = 20.8;
    h.displacement_m3 = 312600.0;
    h.screws = 1;
    return h;
}

/* KVLCC2 L7 model (Yasukawa & Yoshimura 2015): L 7.00, B 1.27, d 0.46,
 * volume 3.27, D_P 0.216, H_R 0.345, A_R 0.0539 (as transcribed in the
 * ShipMMG.jl KVLCC2_L7 parameters; they scale the full-scale data of 5.2). */
static zm_hull kvlcc2_l7(void)
{
    zm_hull h;
    memset(&h, 0, sizeof h);
    h.lpp_m = h.lwl_m = 7.00;
    h.beam_m = 1.27;
    h.draught_fore_m = h.draught_aft_m = 0.46;
    h.displacement_m3 = 3.27;
    h.screws = 1;
    return h;
}

/* KVLCC2 interaction coefficients, Yasukawa & Yoshimura (2015) table 4 [PUB]; gamma_r set to one
 * value only where a test needs symmetry. */
static zm_rudder kvlcc2_l7_rudder(void)
{
    zm_rudder r = {
        .area_m2 = 0.0539, .span_m = 0.345, .x_m = -3.5, .max_angle_rad = 35 * DEG,
        .t_r = 0.387, .a_h = 0.312, .x_h_ratio = -0.464, .gamma_r = ZM_UNSET,
        .epsilon = 1.09, .kappa = 0.50, .l_r_ratio = -0.710,
    };
    return r;
}

static const zm_hull_derivatives KVLCC2_DER = {
    .xvv = -0.040, .xvvvv = 0.771, .yv = -0.315, .yvvv = -1.607, .nv = -0.137, .nvvv = -0.030,
};

#define U_FULL (15.5 * 1852.0 / 3600.0) /* KVLCC2 service speed 15.5 kn */

/* Hull forces with the published KVLCC2 derivatives, drifting to starboard at
 * 5, 10, 15 deg (v = U sin(theta), MMG beta = -theta). Expected values are
 * a hand evaluation of X_H, Y_H, N_H (r' = 0) of Yasukawa & Yoshimura 2015:
 * a transcription check, not an external measurement. */
Test(manoeuvring, hull_forces_kvlcc2_transcription)
{
    const zm_hull h = kvlcc2();
    const double deg[3] = {5, 10, 15};
    const double x[3] = {-5.625306e+04, -1.095574e+05, 1.692239e+05};
    const double y[3] = {-6.185376e+06, -1.368897e+07, -2.372593e+07};
    const double n[3] = {-8.301105e+08, -1.662059e+09, -2.497115e+09};
    for (int i = 0; i < 3; i++) {
        zm_force f;
        zm_hull_drift_forces(&h, &KVLCC2_DER, RHO, U_FULL * cos(deg[i] * DEG),
                             U_FULL * sin(deg[i] * DEG), &f);
        /* 1e-6: the expected values are printed to 7 digits. */
        cr_assert(rel_close(f.x_n, x[i], 1e-6), "x %g vs %g at %g deg", f.x_n, x[i], deg[i]);
        cr_assert(rel_close(f.y_n, y[i], 1e-6), "y %g vs %g at %g deg", f.y_n, y[i], deg[i]);
        cr_assert(rel_close(f.mz_nm, n[i], 1e-6), "mz %g vs %g at %g deg", f.mz_nm, n[i], deg[i]);
    }
}

/* Signs (types.h axes): drifting to starboard the hull feels a side force to
 * port and a destabilising (Munk) moment turning the bow further from the
 * flow, i.e. to port; the drift adds resistance at small angles. */
Test(manoeuvring, hull_force_signs_and_symmetry)
{
    const zm_hull h = kvlcc2();
    zm_force p, m;
    zm_hull_drift_forces(&h, &KVLCC2_DER, RHO, 7.3, 0.61, &p);
    zm_hull_drift_forces(&h, &KVLCC2_DER, RHO, 7.3, -0.61, &m);
    cr_assert(p.y_n < 0 && p.mz_nm < 0 && p.x_n < 0);
    /* v -> -v flips y and mz and keeps x; exact up to rounding. */
    cr_assert(rel_close(m.y_n, -p.y_n, 1e-14));
    cr_assert(rel_close(m.mz_nm, -p.mz_nm, 1e-14));
    cr_assert(rel_close(m.x_n, p.x_n, 1e-14));
    /* Zero drift, and no motion at all, give no drift force. */
    zm_hull_drift_forces(&h, &KVLCC2_DER, RHO, 7.3, 0, &p);
    cr_assert(p.x_n == 0 && p.y_n == 0 && p.mz_nm == 0);
    zm_hull_drift_forces(&h, &KVLCC2_DER, RHO, 0, 0, &p);
    cr_assert(p.x_n == 0 && p.y_n == 0 && p.mz_nm == 0);
}

/* Regressions for KVLCC2 main dimensions: first a transcription check of the
 * formulas (hand evaluation, C_B = 0.80974 on Lpp, k = 0.13, C_B B/L =
 * 0.146766), then a comparison with the measured derivatives. */
Test(manoeuvring, derivative_regressions_kvlcc2)
{
    const zm_hull h = kvlcc2();
    zm_hull_derivatives e;
    zm_hull_derivatives_estimate(&h, NULL, &e);
    cr_assert(rel_close(e.yv, -0.4096760284929519, TRANSCRIPTION_TOL), "yv %.12g", e.yv);
    cr_assert(rel_close(e.nv, -0.13, TRANSCRIPTION_TOL), "nv %.12g", e.nv);
    cr_assert(rel_close(e.yvvv, -0.5406896551724139, TRANSCRIPTION_TOL), "yvvv %.12g", e.yvvv);
    cr_assert(rel_close(e.nvvv, -0.1012767324270557, TRANSCRIPTION_TOL), "nvvv %.12g", e.nvvv);
    cr_assert(rel_close(e.xvv, -0.011219012920673066, TRANSCRIPTION_TOL), "xvv %.12g", e.xvv);
    cr_assert(rel_close(e.xvvvv, 0.11960261418269236, TRANSCRIPTION_TOL), "xvvvv %.12g",
              e.xvvvv);

    /* Against the published KVLCC2 set (Yasukawa & Yoshimura 2015 [PUB]). Linear terms:
     * within 35 %, the scatter of Kijima-type regressions about their data
     * (Y'v comes out 30 % high, N'v 5 % low). Nonlinear terms: regressions of
     * the curvature of a force curve scatter far more, and KVLCC2 (C_B 0.81)
     * lies at the full end of the data: same sign and within a factor 8
     * (X'vvvv is 6.5 times smaller than measured). */
    cr_assert(fabs(e.yv / KVLCC2_DER.yv - 1) < 0.35, "Y'v %g vs -0.315", e.yv);
    cr_assert(fabs(e.nv / KVLCC2_DER.nv - 1) < 0.35, "N'v %g vs -0.137", e.nv);
    const double est[4] = {e.yvvv, e.nvvv, e.xvv, e.xvvvv};
    const double pub[4] = {KVLCC2_DER.yvvv, KVLCC2_DER.nvvv, KVLCC2_DER.xvv, KVLCC2_DER.xvvvv};
    for (int i = 0; i < 4; i++) {
        double ratio = est[i] / pub[i];
        cr_assert(ratio > 1.0 / 8 && ratio < 8, "term %d: %g vs %g", i, est[i], pub[i]);
    }
}

Test(manoeuvring, derivative_estimate_keeps_given_fields)
{
    const zm_hull h = kvlcc2();
    zm_hull_derivatives all;
    zm_hull_derivatives_estimate(&h, NULL, &all);
    zm_hull_derivatives g = {ZM_UNSET, ZM_UNSET, -0.315, ZM_UNSET, ZM_UNSET, -0.030};
    zm_hull_derivatives_estimate(&h, &g, &g); /* given aliasing out */
    cr_assert(g.yv == -0.315 && g.nvvv == -0.030);
    cr_assert(g.xvv == all.xvv && g.xvvvv == all.xvvvv && g.yvvv == all.yvvv && g.nv == all.nv);
}

/* Wake in drift (Yasukawa & Yoshimura 2015; KVLCC2 C1 = 2.0, and C2 the
 * mean 1.35 of KVLCC2's 1.6 / 1.1, used for both signs: see manoeuvring.c).
 * Hand value with w_P0 = 0.40 at beta_P = +-10 deg: 1 - 0.6 [1 + (1 -
 * exp(-2 * 0.174533)) 0.35] = 0.338123. The bracket error of some
 * transcriptions of Yasukawa & Yoshimura (2015), (1 - exp(..)(C2 - 1)),
 * would give 0.548 instead. */
Test(manoeuvring, wake_in_drift)
{
    const double u = 7.0;
    cr_assert_eq(zm_wake_in_drift(0.40, u, 0), 0.40, "w_P0 at zero drift");
    double wp = zm_wake_in_drift(0.40, u, -u * tan(10 * DEG)); /* beta_P = +10 deg */
    double wm = zm_wake_in_drift(0.40, u, u * tan(10 * DEG));  /* beta_P = -10 deg */
    cr_assert(rel_close(wp, 0.3381228030898681, TRANSCRIPTION_TOL), "w %.12g", wp);
    cr_assert(rel_close(wm, 0.3381228030898681, TRANSCRIPTION_TOL), "w %.12g", wm);
    /* Drift only reduces the wake (C2 > 1) and never below zero here. */
    cr_assert(wp < 0.40 && wm < 0.40 && wp > 0);
    /* No forward motion: the model does not apply, w_P0 is kept. */
    cr_assert_eq(zm_wake_in_drift(0.40, 0, 1.0), 0.40);
    cr_assert_eq(zm_wake_in_drift(0.40, -1.0, 1.0), 0.40);
}

/* Fujii's f_alpha. The paper's f_alpha = 2.747 is what the formula gives at
 * Lambda = 1.827 (to 4 digits); span^2/area from the tabulated H_R and A_R
 * (15.80 m, 112.5 m^2) is 2.219 and gives 3.044, 10.8 % more -- the paper's
 * Lambda evidently is not H_R^2/A_R [VERIFY]. eta = D_P/H_R: the [PUB] 0.626
 * is the L7 model's 0.216/0.345 = 0.6261; the rounded full-scale dimensions
 * give 0.6241. */
Test(manoeuvring, fujii_and_eta_kvlcc2)
{
    cr_assert_float_eq(zm_rudder_fujii_falpha(1.827), 2.747, 5e-4); /* 3-digit print */
    const zm_hull h = kvlcc2();
    zm_rudder r = kvlcc2_l7_rudder();
    r.area_m2 = 112.5;
    r.span_m = 15.80;
    r.x_m = -160;
    zm_rudder_coeffs c;
    zm_rudder_coeffs_resolve(&r, &h, &c);
    cr_assert_float_eq(c.aspect, 15.8 * 15.8 / 112.5, 1e-12);
    cr_assert(c.f_alpha / 2.747 - 1 > 0.10 && c.f_alpha / 2.747 - 1 < 0.12, "f_alpha %g",
              c.f_alpha);
    cr_assert_float_eq(0.216 / 0.345, 0.626, 5e-4);  /* L7: rounding of the print */
    cr_assert_float_eq(9.86 / 15.80, 0.626, 3e-3);   /* full scale: rounded dimensions */
}

/* Rudder forces, KVLCC2 L7 at its test speed 1.179 m/s, n = 17.95 rps,
 * w_P0 = 0.40, K_T = 0.2931 - 0.2753 J - 0.1359 J^2 (Yasukawa & Yoshimura 2015):
 * J = 0.182451, K_T = 0.238347. Expected values are a hand evaluation of
 * the MMG rudder equations with the KVLCC2 coefficients and Fujii's
 * f_alpha = 3.0363 at Lambda = H_R^2/A_R (transcription check). The
 * published gamma_R pair is set explicitly per case (0.395 for v > 0,
 * 0.640 for v < 0), since Zermelo's default is their symmetric mean. */
Test(manoeuvring, rudder_forces_kvlcc2_l7_transcription)
{
    const zm_hull h = kvlcc2_l7();
    zm_rudder r = kvlcc2_l7_rudder();
    const double u = 1.179, n = 17.95, D = 0.216, w = 0.40;
    const double J = u * (1 - w) / (n * D);
    const double kt = 0.2931 - 0.2753 * J - 0.1359 * J * J;
    cr_assert(rel_close(J, 0.18245125348189417, TRANSCRIPTION_TOL));
    cr_assert(rel_close(kt, 0.23834726821641672, TRANSCRIPTION_TOL));
    struct {
        double delta_deg, v, x, y, n;
    } c[] = {
        {10, 0.0, -4.52915984, -54.975886, 189.12107},
        {10, 0.05, -4.8263762, -58.5835602, 201.531734},
        {-10, 0.0, -4.52915984, 54.975886, -189.12107},
        {0, 0.05, 0, -3.71605469, 12.7835},
        {0, -0.05, 0, 6.02160291, -20.7147546},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        zm_force f;
        r.gamma_r = c[i].v > 0 ? 0.395 : 0.640;
        zm_rudder_forces(&r, &h, RHO, u, c[i].v, D, w, kt, J, c[i].delta_deg * DEG, &f);
        /* 1e-7: expected values printed to 9 digits. */
        if (c[i].x == 0)
            cr_assert(fabs(f.x_n) < 1e-12, "case %zu x %g", i, f.x_n);
        else
            cr_assert(rel_close(f.x_n, c[i].x, 1e-7), "case %zu x %.9g", i, f.x_n);
        cr_assert(rel_close(f.y_n, c[i].y, 1e-7), "case %zu y %.9g", i, f.y_n);
        cr_assert(rel_close(f.mz_nm, c[i].n, 1e-7), "case %zu mz %.9g", i, f.mz_nm);
    }
}

/* Plausibility against the MMG KVLCC2 case: behind the loaded propeller the
 * rudder inflow is accelerated, (u_R/u)^2 between 1 and 4 (here 2.10); the
 * normal force with the paper's f_alpha = 2.747 at 10 deg is F'_N = F_N /
 * (1/2 rho L d U^2) = 0.0168, of the order of the hull's Y'v v' at 3 deg
 * (0.0165), as a straight-course balance needs. */
Test(manoeuvring, rudder_force_plausible)
{
    const zm_hull h = kvlcc2_l7();
    const zm_rudder r = kvlcc2_l7_rudder();
    zm_rudder_coeffs c;
    zm_rudder_coeffs_resolve(&r, &h, &c);
    const double u = 1.179, J = 0.18245125348189417, kt = 0.23834726821641672;
    const double delta = 10 * DEG;
    zm_force f;
    zm_rudder_forces(&r, &h, RHO, u, 0, 0.216, 0.40, kt, J, delta, &f);
    const double fn = -f.y_n / ((1 + c.a_h) * cos(delta));
    const double ur2_u2 = fn / (0.5 * RHO * r.area_m2 * c.f_alpha * u * u * sin(delta));
    cr_assert(ur2_u2 > 1 && ur2_u2 < 4, "(u_R/u)^2 = %g", ur2_u2);
    const double fn_paper = fn * 2.747 / c.f_alpha / (0.5 * RHO * 7.0 * 0.46 * u * u);
    cr_assert(fn_paper > 0.5 * 0.315 * sin(3 * DEG) && fn_paper < 2 * 0.315 * sin(3 * DEG),
              "F'_N %g", fn_paper);
}

/* Signs and symmetries: + rudder = force to port, bow to starboard, more
 * resistance; delta -> -delta flips y and mz; no angle and no drift, no
 * lateral force. With the default (symmetric) gamma_R, and with one gamma_R
 * set, (v, delta) -> (-v, -delta) is an exact mirror. */
Test(manoeuvring, rudder_signs_and_symmetry)
{
    const zm_hull h = kvlcc2_l7();
    zm_rudder r = kvlcc2_l7_rudder();
    const double u = 1.179, J = 0.18245, kt = 0.2383, D = 0.216, w = 0.40;
    zm_force p, m;
    zm_rudder_forces(&r, &h, RHO, u, 0, D, w, kt, J, 12 * DEG, &p);
    zm_rudder_forces(&r, &h, RHO, u, 0, D, w, kt, J, -12 * DEG, &m);
    cr_assert(p.y_n < 0 && p.mz_nm > 0 && p.x_n < 0);
    cr_assert(rel_close(m.y_n, -p.y_n, 1e-14) && rel_close(m.mz_nm, -p.mz_nm, 1e-14));
    cr_assert(rel_close(m.x_n, p.x_n, 1e-14));
    zm_rudder_forces(&r, &h, RHO, u, 0, D, w, kt, J, 0, &p);
    cr_assert(p.x_n == 0 && p.y_n == 0 && p.mz_nm == 0);

    /* Default gamma_R: drifting to starboard or to port mirror each other. */
    zm_rudder_forces(&r, &h, RHO, u, 0.05, D, w, kt, J, 0, &p);
    zm_rudder_forces(&r, &h, RHO, u, -0.05, D, w, kt, J, 0, &m);
    cr_assert(p.y_n < 0 && m.y_n > 0 && p.mz_nm > 0); /* the rudder stabilises drift */
    cr_assert(rel_close(-p.y_n / m.y_n, 1.0, 1e-12));

    r.gamma_r = 0.5;
    zm_rudder_forces(&r, &h, RHO, u, 0.05, D, w, kt, J, 7 * DEG, &p);
    zm_rudder_forces(&r, &h, RHO, u, -0.05, D, w, kt, J, -7 * DEG, &m);
    cr_assert(rel_close(m.y_n, -p.y_n, 1e-14) && rel_close(m.mz_nm, -p.mz_nm, 1e-14));
    cr_assert(rel_close(m.x_n, p.x_n, 1e-14));
}

/* Two screws: two rudders, each behind its propeller; a stopped propeller
 * (J <= 0) or a braking one (K_T < 0) leaves finite forces; J = 0 equals the
 * hull-wake inflow u_R = eps u (1 - w) (kappa term dropped). */
Test(manoeuvring, rudder_twin_screw_and_edge_cases)
{
    zm_hull h = kvlcc2_l7();
    const zm_rudder r = kvlcc2_l7_rudder();
    zm_force one, two;
    zm_rudder_forces(&r, &h, RHO, 1.179, 0.02, 0.216, 0.4, 0.2383, 0.18245, 8 * DEG, &one);
    h.screws = 2;
    zm_rudder_forces(&r, &h, RHO, 1.179, 0.02, 0.216, 0.4, 0.2383, 0.18245, 8 * DEG, &two);
    cr_assert(rel_close(two.y_n, 2 * one.y_n, 1e-14) && rel_close(two.mz_nm, 2 * one.mz_nm, 1e-14));
    h.screws = 1;

    zm_force f;
    zm_rudder_forces(&r, &h, RHO, 1.179, 0, 0.216, 0.4, 0.3, 0, 10 * DEG, &f);
    const double ur = 1.09 * 1.179 * 0.6;
    const double fa = zm_rudder_fujii_falpha(0.345 * 0.345 / 0.0539);
    const double fn = 0.5 * RHO * r.area_m2 * ur * ur * fa * sin(10 * DEG);
    cr_assert(rel_close(f.y_n, -(1 + 0.312) * fn * cos(10 * DEG), TRANSCRIPTION_TOL));
    zm_rudder_forces(&r, &h, RHO, 1.179, 0, 0.216, 0.4, -0.5, 0.9, 10 * DEG, &f);
    cr_assert(isfinite(f.x_n) && isfinite(f.y_n) && isfinite(f.mz_nm));
    zm_rudder_forces(&r, &h, RHO, 0, 0, 0.216, 0.4, 0.3, 0, 10 * DEG, &f);
    cr_assert(f.x_n == 0 && f.y_n == 0 && f.mz_nm == 0, "no motion, no force");
}

/* Defaults for unset coefficients (manoeuvring.c): hand values for KVLCC2
 * and their distance from the measured set (Yasukawa & Yoshimura 2015): 1 - t_R =
 * 0.28 C_B + 0.55 gives 0.223 (measured 0.387: the regression is loose);
 * a_H 0.355 (0.312), eps 0.974 (1.09), x'_H -0.45 (-0.464). */
Test(manoeuvring, coefficient_defaults)
{
    const zm_hull h = kvlcc2();
    zm_rudder r = {.area_m2 = 112.5, .span_m = 15.8, .x_m = ZM_UNSET, .max_angle_rad = 35 * DEG,
                   .t_r = ZM_UNSET, .a_h = ZM_UNSET, .x_h_ratio = ZM_UNSET, .gamma_r = ZM_UNSET,
                   .epsilon = ZM_UNSET, .kappa = ZM_UNSET, .l_r_ratio = ZM_UNSET};
    zm_rudder_coeffs c;
    zm_rudder_coeffs_resolve(&r, &h, &c);
    cr_assert(rel_close(c.t_r, 0.22327171750663127, TRANSCRIPTION_TOL), "t_R %.12g", c.t_r);
    cr_assert(rel_close(c.a_h, 0.3547094040119363, TRANSCRIPTION_TOL), "a_H %.12g", c.a_h);
    cr_assert(rel_close(c.epsilon, 0.9744147762250621, TRANSCRIPTION_TOL), "eps %.12g",
              c.epsilon);
    cr_assert(c.x_h_ratio == -0.45 && c.kappa == 0.50 && c.l_r_ratio == -0.710);
    cr_assert(c.gamma_r_minus == 0.5175 && c.gamma_r_plus == 0.5175);
    cr_assert(c.x_r_m == -160.0 && c.count == 1);
    /* a_H, eps, x'_H within 15 % of KVLCC2's measured values: regression
     * scatter; t_R is reported above, not bounded, as it differs by 42 %. */
    cr_assert(fabs(c.a_h / 0.312 - 1) < 0.15 && fabs(c.epsilon / 1.09 - 1) < 0.15);
    cr_assert(fabs(c.x_h_ratio / -0.464 - 1) < 0.15);
    r.gamma_r = 0.45;
    zm_rudder_coeffs_resolve(&r, &h, &c);
    cr_assert(c.gamma_r_minus == 0.45 && c.gamma_r_plus == 0.45);
}

Test(manoeuvring, check_hull_ranges_and_errors)
{
    zm_hull h = kvlcc2();
    zm_warnings w = {0};
    cr_assert_eq(zm_manoeuvring_check(&h, &w), ZM_OK);
    cr_assert_eq(w.count, 0, "KVLCC2 lies inside the ranges: %s", w.count ? w.text[0] : "");
    /* A slender container ship: L/B 8.2 and C_B B/L 0.076 are outside. */
    h.lpp_m = 366;
    h.beam_m = 44.6;
    h.draught_fore_m = h.draught_aft_m = 15.5;
    h.displacement_m3 = 0.62 * 366 * 44.6 * 15.5;
    cr_assert_eq(zm_manoeuvring_check(&h, &w), ZM_OK);
    cr_assert_eq(w.count, 2);
    cr_assert(strstr(w.text[0], "L/B") != NULL, "%s", w.text[0]);
    cr_assert(strstr(w.text[1], "C_B B/L") != NULL, "%s", w.text[1]);
    /* Ballast with trim: B/d and trim warnings. */
    zm_warnings_clear(&w);
    h = kvlcc2();
    h.draught_fore_m = 9.0;
    h.draught_aft_m = 12.0;
    h.displacement_m3 = 0.75 * 320 * 58 * 10.5;
    cr_assert_eq(zm_manoeuvring_check(&h, &w), ZM_OK);
    int bd = 0, trim = 0;
    for (int i = 0; i < w.count; i++) {
        bd |= strstr(w.text[i], "B/d") != NULL;
        trim |= strstr(w.text[i], "trim") != NULL;
    }
    cr_assert(bd && trim);
    /* Impossible hull: ZM_EINVAL naming the quantity. */
    zm_warnings_clear(&w);
    h = kvlcc2();
    h.lpp_m = -3;
    cr_assert_eq(zm_manoeuvring_check(&h, &w), ZM_EINVAL);
    cr_assert(w.count == 1 && strstr(w.text[0], "lpp_m") != NULL);
    h = kvlcc2();
    h.displacement_m3 = NAN;
    cr_assert_eq(zm_manoeuvring_check(&h, NULL), ZM_EINVAL);
}

Test(manoeuvring, rudder_check_errors)
{
    const zm_hull h = kvlcc2_l7();
    zm_rudder r = kvlcc2_l7_rudder();
    zm_error e;
    cr_assert_eq(zm_rudder_check(&r, &h, &e), ZM_OK);
    r.area_m2 = 0;
    cr_assert_eq(zm_rudder_check(&r, &h, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "area_m2") != NULL, "%s", e.msg);
    r = kvlcc2_l7_rudder();
    r.x_m = 1.0;
    cr_assert_eq(zm_rudder_check(&r, &h, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "x_m") != NULL, "%s", e.msg);
    r = kvlcc2_l7_rudder();
    r.max_angle_rad = 2.0;
    cr_assert_eq(zm_rudder_check(&r, &h, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "max_angle_rad") != NULL, "%s", e.msg);
    r = kvlcc2_l7_rudder();
    r.t_r = 1.5;
    cr_assert_eq(zm_rudder_check(&r, &h, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "t_r") != NULL, "%s", e.msg);
    r = kvlcc2_l7_rudder();
    r.epsilon = INFINITY;
    cr_assert_eq(zm_rudder_check(&r, &h, NULL), ZM_EINVAL);
    r = kvlcc2_l7_rudder();
    r.x_m = ZM_UNSET; /* unset position = -0.5 Lpp: accepted */
    cr_assert_eq(zm_rudder_check(&r, &h, &e), ZM_OK);
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#if defined(__SANITIZE_ADDRESS__)
#define SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define SANITIZED 1
#endif
#endif

/* Budget of the solver's inner loop: at most 200 ns per call of each
 * function (the project's performance budget), taken as the best of 5 runs of
 * 2e5 calls to keep other load on the machine out; 20 times more under the
 * sanitizers. No heap use: the allocator's in-use bytes do not change. */
Test(manoeuvring, performance_and_no_allocation)
{
    const zm_hull h = kvlcc2();
    const zm_rudder r = {.area_m2 = 112.5, .span_m = 15.8, .x_m = -160,
                         .max_angle_rad = 35 * DEG, .t_r = ZM_UNSET, .a_h = ZM_UNSET,
                         .x_h_ratio = ZM_UNSET, .gamma_r = ZM_UNSET, .epsilon = ZM_UNSET,
                         .kappa = ZM_UNSET, .l_r_ratio = ZM_UNSET};
#ifdef SANITIZED
    const double budget_s = 20 * 200e-9;
#else
    const double budget_s = 200e-9;
#endif
    const int calls = 200000;
    volatile double sink = 0;
    struct mallinfo2 before = mallinfo2();
    double best[3] = {1, 1, 1};
    for (int rep = 0; rep < 5; rep++) {
        double t0 = now_s();
        for (int i = 0; i < calls; i++)
            sink += zm_wake_in_drift(0.35, 7.9, 0.001 * (i % 200) - 0.1);
        double t1 = now_s();
        for (int i = 0; i < calls; i++) {
            zm_force f;
            zm_hull_drift_forces(&h, &KVLCC2_DER, RHO, 7.9, 0.001 * (i % 200) - 0.1, &f);
            sink += f.y_n;
        }
        double t2 = now_s();
        for (int i = 0; i < calls; i++) {
            zm_force f;
            zm_rudder_forces(&r, &h, RHO, 7.9, 0.001 * (i % 200) - 0.1, 9.86, 0.35, 0.2, 0.45,
                             0.001 * (i % 100), &f);
            sink += f.y_n;
        }
        double t3 = now_s();
        double dt[3] = {t1 - t0, t2 - t1, t3 - t2};
        for (int k = 0; k < 3; k++)
            if (dt[k] / calls < best[k])
                best[k] = dt[k] / calls;
    }
    struct mallinfo2 after = mallinfo2();
    cr_assert(isfinite(sink));
    cr_assert_eq(after.uordblks, before.uordblks, "heap use changed");
    const char *name[3] = {"zm_wake_in_drift", "zm_hull_drift_forces", "zm_rudder_forces"};
    for (int k = 0; k < 3; k++)
        cr_assert(best[k] <= budget_s, "%s: %.0f ns per call", name[k], best[k] * 1e9);
}
