/* Tests of the wind module: Fujiwara C_AA, Blendermann coefficients in
 * project axes, wind loads (methods and table), relative wind, height law.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "zermelo/wind.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* Example ship of the ISO 15016 Fujiwara class (Fujiwara et al. 2005) for
 * the [CALC] check values: L_OA 180, B 28, A_OD 850, A_XV 1200, A_LV 2800, C_MC 5,
 * H_BR 45, H_C 15 (mu = 10 deg is fixed in the code). */
static zm_windage example_ship(void)
{
    zm_windage w = {
        .loa_m = 180.0,
        .beam_m = 28.0,
        .frontal_area_m2 = 1200.0,
        .lateral_area_m2 = 2800.0,
        .superstructure_lateral_area_m2 = 850.0,
        .lateral_centroid_x_m = 5.0,
        .lateral_centroid_height_m = 15.0,
        .bridge_height_m = 45.0,
        .blendermann_type = 2,
        .wind_height_m = 10.0,
        .coefficients = NULL,
    };
    return w;
}

/* MSS exWindForce.m CASE 1, vessel 13 (research vessel): A_F 160.7, A_L 434.8,
 * s_H 5.1, s_L 1.48, L_OA 55 (Blendermann 1994 [3P]). */
static zm_windage mss_vessel13(void)
{
    zm_windage w = example_ship();
    w.loa_m = 55.0;
    w.beam_m = 10.0;
    w.frontal_area_m2 = 160.7;
    w.lateral_area_m2 = 434.8;
    w.superstructure_lateral_area_m2 = 100.0;
    w.lateral_centroid_x_m = 1.48;
    w.lateral_centroid_height_m = 5.1;
    w.bridge_height_m = 15.0;
    w.blendermann_type = 13;
    return w;
}

Test(wind, fujiwara_example_ship_table)
{
    /* [CALC: an independent transcription of Fujiwara et al. 2005 / ISO
     * 15016:2015 Annex C]; printed to 4 decimals, so agreement within the
     * 5e-5 rounding plus margin: 1e-4. */
    const double deg[] = {0, 30, 60, 80, 90, 100, 120, 150, 180};
    const double caa[] = {0.6081, 0.7266, 0.5471, 0.2108, 0.1811, 0.1514, 0.1556, -0.4559, -0.5109};
    zm_windage w = example_ship();
    for (size_t i = 0; i < sizeof deg / sizeof deg[0]; i++) {
        double c = zm_fujiwara_caa(&w, deg[i] * DEG);
        cr_assert(fabs(c - caa[i]) < 1e-4, "C_AA(%g deg) = %.6f, expected %.4f", deg[i], c,
                  caa[i]);
    }
}

Test(wind, fujiwara_symmetric_and_wrapped)
{
    /* C_AA depends on |angle| only (ISO 15016): the code takes |remainder|,
     * which is exact, so +-angle agree bit for bit; a 2 pi shift rounds in the
     * last bits of the angle only (1e-12). */
    zm_windage w = example_ship();
    for (double a = 0.0; a <= PI; a += 0.137) {
        cr_assert_eq(zm_fujiwara_caa(&w, a), zm_fujiwara_caa(&w, -a));
        cr_assert(fabs(zm_fujiwara_caa(&w, a + 2.0 * PI) - zm_fujiwara_caa(&w, a)) < 1e-12);
    }
    cr_assert(isnan(zm_fujiwara_caa(&w, NAN)));
    cr_assert(isnan(zm_fujiwara_caa(NULL, 0.3)));
}

Test(wind, fujiwara_linear_between_80_and_100)
{
    /* ISO 15016:2015 Annex C: linear interpolation over 90 +- mu, mu = 10 deg.
     * Tolerance 1e-12: pure arithmetic on the same two end values. */
    zm_windage w = example_ship();
    double c80 = zm_fujiwara_caa(&w, 80 * DEG), c100 = zm_fujiwara_caa(&w, 100 * DEG);
    cr_assert(fabs(zm_fujiwara_caa(&w, 85 * DEG) - (0.75 * c80 + 0.25 * c100)) < 1e-12);
    cr_assert(fabs(zm_fujiwara_caa(&w, 90 * DEG) - 0.5 * (c80 + c100)) < 1e-12);
    cr_assert(fabs(zm_fujiwara_caa(&w, 97.3 * DEG) - (c80 + (c100 - c80) * 17.3 / 20.0)) < 1e-12);
    /* Continuous at the band edges (regression value = interpolation end):
     * a 1e-9 rad step moves C_AA by less than 1e-8. */
    cr_assert(fabs(zm_fujiwara_caa(&w, 80 * DEG - 1e-9) - c80) < 1e-8);
    cr_assert(fabs(zm_fujiwara_caa(&w, 100 * DEG + 1e-9) - c100) < 1e-8);
}

Test(wind, blendermann_mss_vessel13_converted)
{
    /* Blendermann (1994) [3P] (MSS blendermann94.m in Octave), gamma > 0 = wind
     * from port in MSS. Here theta = -gamma: cx is even, cy and cn change sign.
     * Printed to 4 decimals: tolerance 1e-4. */
    const double deg[] = {0, 30, 60, 90, 120, 150, 180};
    const double CX[] = {-0.5500, -0.5747, -0.3318, 0.0000, 0.3876, 0.6713, 0.6500};
    const double CY[] = {0, 0.5128, 0.8882, 0.8500, 0.8778, 0.5068, 0};
    const double CN[] = {0, 0.1105, 0.1076, 0.0229, -0.0591, -0.0819, 0};
    zm_windage w = mss_vessel13();
    for (size_t i = 0; i < sizeof deg / sizeof deg[0]; i++) {
        double cx, cy, cn;
        /* From port (theta = -gamma < 0): same signs as MSS. */
        cr_assert_eq(zm_blendermann(&w, -deg[i] * DEG, &cx, &cy, &cn, NULL), ZM_OK);
        cr_assert(fabs(cx - CX[i]) < 1e-4, "cx(%g) = %.5f", -deg[i], cx);
        cr_assert(fabs(cy - CY[i]) < 1e-4, "cy(%g) = %.5f", -deg[i], cy);
        cr_assert(fabs(cn - CN[i]) < 1e-4, "cn(%g) = %.5f", -deg[i], cn);
        /* From starboard: cy, cn flip. */
        cr_assert_eq(zm_blendermann(&w, deg[i] * DEG, &cx, &cy, &cn, NULL), ZM_OK);
        cr_assert(fabs(cx - CX[i]) < 1e-4, "cx(%g) = %.5f", deg[i], cx);
        cr_assert(fabs(cy + CY[i]) < 1e-4, "cy(%g) = %.5f", deg[i], cy);
        cr_assert(fabs(cn + CN[i]) < 1e-4, "cn(%g) = %.5f", deg[i], cn);
    }
}

Test(wind, blendermann_signs_are_physical)
{
    /* Beam wind from starboard pushes to port; with the centroid of A_L
     * forward of midship the bow turns to port (downwind), with it aft the
     * bow turns to starboard (the stern goes downwind). */
    zm_windage w = mss_vessel13();
    double cx, cy, cn;
    cr_assert_eq(zm_blendermann(&w, 90 * DEG, &cx, &cy, &cn, NULL), ZM_OK);
    cr_assert(cy < 0 && cn < 0);
    w.lateral_centroid_x_m = -4.2;
    cr_assert_eq(zm_blendermann(&w, 90 * DEG, &cx, &cy, &cn, NULL), ZM_OK);
    cr_assert(cy < 0 && cn > 0);
    /* Wind on the starboard bow turns the bow to port even with the centroid
     * aft (the centre of pressure moves to windward end), head wind pushes
     * aft, following wind forward. */
    cr_assert_eq(zm_blendermann(&w, 30 * DEG, &cx, &cy, &cn, NULL), ZM_OK);
    cr_assert(cx < 0 && cy < 0 && cn < 0);
    cr_assert_eq(zm_blendermann(&w, 180 * DEG, &cx, &cy, &cn, NULL), ZM_OK);
    cr_assert(cx > 0);
}

Test(wind, blendermann_rejects_bad_type)
{
    zm_windage w = mss_vessel13();
    double cx = 7.0, cy = 7.0, cn = 7.0;
    zm_error e;
    const int bad[] = {0, 18, -3};
    for (size_t i = 0; i < 3; i++) {
        w.blendermann_type = bad[i];
        cr_assert_eq(zm_blendermann(&w, 0.4, &cx, &cy, &cn, &e), ZM_EINVAL);
        cr_assert(strstr(e.msg, "blendermann_type"), "%s", e.msg);
        zm_force f = {1, 2, 3};
        cr_assert_eq(zm_wind_loads(&w, 10.0, 0.4, 5.0, &f, &e), ZM_EINVAL);
        cr_assert(strstr(e.msg, "blendermann_type"), "%s", e.msg);
        cr_assert(f.x_n == 1 && f.y_n == 2 && f.mz_nm == 3, "output touched on error");
    }
    cr_assert(cx == 7.0 && cy == 7.0 && cn == 7.0, "outputs touched on error");
    w.blendermann_type = 1;
    cr_assert_eq(zm_blendermann(&w, 0.4, &cx, &cy, &cn, NULL), ZM_OK);
    w.blendermann_type = 17;
    cr_assert_eq(zm_blendermann(&w, 0.4, &cx, &cy, &cn, NULL), ZM_OK);
    cr_assert_eq(zm_blendermann(&w, NAN, &cx, &cy, &cn, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "angle"), "%s", e.msg);
}

Test(wind, loads_zero_true_wind_is_zero)
{
    /* No true wind: the relative wind is the ship's own speed from ahead, all
     * of it still-air drag already in Holtrop's R_A (ISO 15016 R_AA): x = 0
     * exactly, and no side force or moment. */
    zm_windage w = example_ship();
    double vr, ar;
    zm_wind_relative(0.0, 1.234, 7.3, 0.0, &vr, &ar);
    zm_force f;
    cr_assert_eq(zm_wind_loads(&w, vr, ar, 7.3, &f, NULL), ZM_OK);
    cr_assert_eq(f.x_n, 0.0);
    cr_assert_eq(f.y_n, 0.0);
    cr_assert_eq(f.mz_nm, 0.0);
}

Test(wind, loads_head_wind_value)
{
    /* Head wind 12.6 m/s (Beaufort 6 of MEPC.1/Circ.796) on the example ship
     * at 7.716 m/s: x = -1/2 rho A_XV C_AA(0) (V_WR^2 - V^2) = -157853.868 N
     * (ISO 15016:2015 Annex C formula evaluated by hand with C_AA(0) =
     * 0.608056 of the Fujiwara regression). Tolerance 1e-6 relative: same
     * arithmetic, different order. */
    zm_windage w = example_ship();
    double vr, ar;
    zm_wind_relative(12.6, 0.0, 7.716, 0.0, &vr, &ar);
    cr_assert(fabs(vr - 20.316) < 1e-12 && ar == 0.0);
    zm_force f;
    cr_assert_eq(zm_wind_loads(&w, vr, ar, 7.716, &f, NULL), ZM_OK);
    cr_assert(fabs(f.x_n + 157853.86848) < 157853.87 * 1e-6, "x = %.5f", f.x_n);
    cr_assert(fabs(f.y_n) < 1e-9 && fabs(f.mz_nm) < 1e-9);
}

Test(wind, loads_zero_relative_wind_is_still_air_term)
{
    /* A tail wind equal to the ship speed: V_WR = 0, only the still-air term
     * remains, a forward (thrust-like) force +1/2 rho C_AA(0) A_XV V^2 =
     * 26608.1719 N (ISO 15016 Annex C by hand, C_AA(0) from Fujiwara); 1e-6 relative. */
    zm_windage w = example_ship();
    zm_force f;
    cr_assert_eq(zm_wind_loads(&w, 0.0, 2.2, 7.716, &f, NULL), ZM_OK);
    cr_assert(fabs(f.x_n - 26608.1719134) < 26608.17 * 1e-6, "x = %.5f", f.x_n);
    cr_assert_eq(f.y_n, 0.0);
    cr_assert_eq(f.mz_nm, 0.0);
}

Test(wind, loads_side_and_yaw_from_blendermann)
{
    /* y = q C_Y A_YV and N = q C_N A_YV L_OA with q = 1/2 rho V_WR^2
     * (Blendermann 1994); same arithmetic: 1e-12 relative. */
    zm_windage w = example_ship();
    const double vr = 17.85, a = 62.5 * DEG;
    double cx, cy, cn;
    cr_assert_eq(zm_blendermann(&w, a, &cx, &cy, &cn, NULL), ZM_OK);
    zm_force f;
    cr_assert_eq(zm_wind_loads(&w, vr, a, 6.4, &f, NULL), ZM_OK);
    const double q = 0.5 * ZM_RHO_AIR * vr * vr;
    cr_assert(fabs(f.y_n - q * cy * 2800.0) < 1e-12 * fabs(f.y_n));
    cr_assert(fabs(f.mz_nm - q * cn * 2800.0 * 180.0) < 1e-12 * fabs(f.mz_nm));
    cr_assert(f.y_n < 0, "wind from starboard must push to port");
    const double x_expect =
        -0.5 * ZM_RHO_AIR * 1200.0 * (zm_fujiwara_caa(&w, a) * vr * vr - 0.6080556 * 6.4 * 6.4);
    cr_assert(fabs(f.x_n - x_expect) < 1e-6 * fabs(x_expect), "x = %g vs %g", f.x_n, x_expect);
}

Test(wind, loads_mirror_symmetry)
{
    /* Port/starboard mirror: x even, y and N odd in the angle (exact: the code
     * evaluates |angle| and multiplies by the side sign). */
    zm_windage w = example_ship();
    for (double a = 0.05; a < PI; a += 0.31) {
        zm_force p, m;
        cr_assert_eq(zm_wind_loads(&w, 14.2, a, 6.0, &p, NULL), ZM_OK);
        cr_assert_eq(zm_wind_loads(&w, 14.2, -a, 6.0, &m, NULL), ZM_OK);
        cr_assert_eq(p.x_n, m.x_n);
        cr_assert_eq(p.y_n, -m.y_n);
        cr_assert_eq(p.mz_nm, -m.mz_nm);
    }
}

/* A coefficient table at 0, 90, 180 deg in project axes (not a real ship:
 * round numbers chosen to make the interpolation visible). */
static double tab_data[] = {
    0.0,   -0.80, 0.00,  0.000, /* head: drag */
    90.0,  0.00,  -0.90, -0.050, /* beam from starboard: to port, bow to port */
    180.0, 0.60,  0.00,  0.000, /* stern: pushed forward */
};

static zm_table make_table(void)
{
    zm_table t;
    memset(&t, 0, sizeof t);
    t.rows = 3;
    t.cols = 4;
    t.data = tab_data;
    strcpy(t.names[0], "angle_deg");
    strcpy(t.names[1], "cx");
    strcpy(t.names[2], "cy");
    strcpy(t.names[3], "cn");
    strcpy(t.source, "test table");
    return t;
}

Test(wind, loads_from_table)
{
    /* Linear interpolation of the table (zm_table_eval) and the header's
     * formulas; values by hand at 45 deg: cx -0.4, cy -0.45, cn -0.025.
     * 1e-9 relative: arithmetic only. */
    zm_table t = make_table();
    zm_windage w = example_ship();
    w.coefficients = &t;
    w.blendermann_type = 0; /* not used with a table */
    const double vr = 15.0, v = 6.0;
    const double q = 0.5 * ZM_RHO_AIR * vr * vr, q0 = 0.5 * ZM_RHO_AIR * v * v;
    zm_force f;
    cr_assert_eq(zm_wind_loads(&w, vr, 45 * DEG, v, &f, NULL), ZM_OK);
    double x = (-0.4 * q + 0.8 * q0) * 1200.0, y = -0.45 * q * 2800.0;
    double n = -0.025 * q * 2800.0 * 180.0;
    cr_assert(fabs(f.x_n - x) < 1e-9 * fabs(x), "x %g vs %g", f.x_n, x);
    cr_assert(fabs(f.y_n - y) < 1e-9 * fabs(y), "y %g vs %g", f.y_n, y);
    cr_assert(fabs(f.mz_nm - n) < 1e-9 * fabs(n), "n %g vs %g", f.mz_nm, n);
    /* Mirrored for wind from port. */
    zm_force m;
    cr_assert_eq(zm_wind_loads(&w, vr, -45 * DEG, v, &m, NULL), ZM_OK);
    cr_assert(m.x_n == f.x_n && m.y_n == -f.y_n && m.mz_nm == -f.mz_nm);
    /* No true wind -> zero, with the table's cx(0) as still-air term. */
    cr_assert_eq(zm_wind_loads(&w, v, 0.0, v, &f, NULL), ZM_OK);
    cr_assert(f.x_n == 0.0 && f.y_n == 0.0 && f.mz_nm == 0.0);
    cr_assert_eq(zm_windage_check(&w, NULL), ZM_OK);
}

Test(wind, table_shape_is_checked)
{
    zm_table t = make_table();
    zm_windage w = example_ship();
    w.coefficients = &t;
    zm_force f;
    zm_error e;
    t.cols = 3;
    cr_assert_eq(zm_wind_loads(&w, 10.0, 0.3, 5.0, &f, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "test table") && strstr(e.msg, "cn"), "%s", e.msg);
    t.cols = 4;
    t.rows = 2; /* 0..90 deg only */
    cr_assert_eq(zm_wind_loads(&w, 10.0, 0.3, 5.0, &f, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "angle_deg") && strstr(e.msg, "0..180"), "%s", e.msg);
}

Test(wind, loads_reject_bad_input)
{
    zm_windage w = example_ship();
    zm_force f = {1, 2, 3};
    zm_error e;
    cr_assert_eq(zm_wind_loads(&w, -0.1, 0.3, 5.0, &f, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "relative wind speed"), "%s", e.msg);
    cr_assert_eq(zm_wind_loads(&w, NAN, 0.3, 5.0, &f, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "relative wind speed"), "%s", e.msg);
    cr_assert_eq(zm_wind_loads(&w, 10.0, NAN, 5.0, &f, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "relative wind angle"), "%s", e.msg);
    cr_assert_eq(zm_wind_loads(&w, 10.0, INFINITY, 5.0, &f, &e), ZM_EINVAL);
    cr_assert_eq(zm_wind_loads(&w, 10.0, 0.3, -2.0, &f, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "ship speed"), "%s", e.msg);
    cr_assert_eq(zm_wind_loads(&w, 10.0, 0.3, NAN, &f, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "ship speed"), "%s", e.msg);
    cr_assert(f.x_n == 1 && f.y_n == 2 && f.mz_nm == 3, "output touched on error");
    cr_assert_eq(zm_wind_loads(&w, 10.0, 0.3, 5.0, NULL, &e), ZM_EINVAL);
    cr_assert_eq(zm_wind_loads(NULL, 10.0, 0.3, 5.0, &f, &e), ZM_EINVAL);

    /* Geometry: each bad field is named. */
    struct {
        double *field;
        double bad;
        const char *name;
    } g[] = {
        {&w.loa_m, -180.0, "loa_m"},
        {&w.beam_m, NAN, "beam_m"},
        {&w.frontal_area_m2, 0.0, "frontal_area_m2"},
        {&w.lateral_area_m2, -1.0, "lateral_area_m2"},
        {&w.superstructure_lateral_area_m2, -5.0, "superstructure_lateral_area_m2"},
        {&w.lateral_centroid_height_m, NAN, "lateral_centroid_height_m"},
        {&w.bridge_height_m, 0.0, "bridge_height_m"},
        {&w.lateral_centroid_x_m, 95.0, "lateral_centroid_x_m"},
    };
    for (size_t i = 0; i < sizeof g / sizeof g[0]; i++) {
        double keep = *g[i].field;
        *g[i].field = g[i].bad;
        cr_assert_eq(zm_wind_loads(&w, 10.0, 0.3, 5.0, &f, &e), ZM_EINVAL, "%s", g[i].name);
        cr_assert(strstr(e.msg, g[i].name), "%s: %s", g[i].name, e.msg);
        cr_assert_eq(zm_windage_check(&w, NULL), ZM_EINVAL);
        *g[i].field = keep;
    }
    cr_assert_eq(zm_windage_check(&w, &e), ZM_OK);
    w.wind_height_m = 0.0; /* not needed by the loads, but by the ship check */
    cr_assert_eq(zm_wind_loads(&w, 10.0, 0.3, 5.0, &f, &e), ZM_OK);
    cr_assert_eq(zm_windage_check(&w, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "wind_height_m"), "%s", e.msg);
}

Test(wind, height_factor_one_seventh)
{
    /* ISO 15016:2015: (z / z_a)^(1/7); (10/2.385)^(1/7) = 1.2272420599 by
     * hand; 1e-9: pow() rounding only. */
    cr_assert(fabs(zm_wind_height_factor(2.385, 10.0) - 1.2272420599) < 1e-9);
    cr_assert(fabs(zm_wind_height_factor(10.0, 10.0) - 1.0) < 1e-15);
    cr_assert(fabs(zm_wind_height_factor(10.0, 2.385) * zm_wind_height_factor(2.385, 10.0) - 1.0) <
              1e-14);
    cr_assert(isnan(zm_wind_height_factor(0.0, 10.0)));
    cr_assert(isnan(zm_wind_height_factor(10.0, -1.0)));
    cr_assert(isnan(zm_wind_height_factor(NAN, 10.0)));
}

Test(wind, relative_wind_cases)
{
    double vr, ar;
    /* Head wind adds. */
    zm_wind_relative(10.0, 0.0, 7.5, 0.0, &vr, &ar);
    cr_assert(fabs(vr - 17.5) < 1e-12 && fabs(ar) < 1e-15);
    /* Following wind subtracts: faster than the ship -> from astern (+pi);
     * slower -> from ahead. */
    zm_wind_relative(10.0, PI, 7.5, 0.0, &vr, &ar);
    cr_assert(fabs(vr - 2.5) < 1e-12 && fabs(ar - PI) < 1e-12, "%g %g", vr, ar);
    zm_wind_relative(5.0, -PI, 7.5, 0.0, &vr, &ar);
    cr_assert(fabs(vr - 2.5) < 1e-12 && fabs(ar) < 1e-12, "%g %g", vr, ar);
    /* Beam wind from starboard: 6 across 8 -> 10 m/s from atan(6/8) to
     * starboard of the bow. */
    zm_wind_relative(6.0, PI / 2, 8.0, 0.0, &vr, &ar);
    cr_assert(fabs(vr - 10.0) < 1e-12 && fabs(ar - atan(6.0 / 8.0)) < 1e-12);
    zm_wind_relative(6.0, -PI / 2, 8.0, 0.0, &vr, &ar);
    cr_assert(fabs(ar + atan(6.0 / 8.0)) < 1e-12);
    /* Moving to starboard in still air: wind from starboard beam. */
    zm_wind_relative(0.0, 0.0, 0.0, 2.0, &vr, &ar);
    cr_assert(fabs(vr - 2.0) < 1e-15 && fabs(ar - PI / 2) < 1e-15);
    /* Calm and stopped: zero speed, angle 0. */
    zm_wind_relative(0.0, 1.0, 0.0, 0.0, &vr, &ar);
    cr_assert(vr == 0.0 && ar == 0.0);
    /* General case against ISO 15016:2015 Annex C: V_WT 9.35 from
     * 2.385 rad, V 6.27 -> 6.44005954 m/s from 1.65305063 rad (by hand);
     * 1e-8. */
    zm_wind_relative(9.35, 2.385, 6.27, 0.0, &vr, &ar);
    cr_assert(fabs(vr - 6.440059538) < 1e-8 && fabs(ar - 1.653050625) < 1e-8, "%.10f %.10f", vr,
              ar);
}

Test(wind, loads_are_fast)
{
    /* Budget: a few hundred ns per call in an optimised build. The bound here
     * (5 us mean) is loose so that it holds under ASan/UBSan and on a busy CI
     * machine; it catches only gross regressions (allocation, tables rebuilt
     * per call). */
    zm_windage w = example_ship();
    struct timespec t0, t1;
    const int n = 200000;
    double sink = 0.0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (int i = 0; i < n; i++) {
        zm_force f;
        zm_wind_loads(&w, 12.0 + 1e-5 * i, -3.0 + 3e-5 * i, 7.0, &f, NULL);
        sink += f.x_n + f.y_n + f.mz_nm;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ns = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / n;
    cr_assert(isfinite(sink));
    cr_assert(ns < 5000.0, "%.0f ns per call", ns);
}
