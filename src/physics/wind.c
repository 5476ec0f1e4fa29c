/* Wind loads on the ship above water: Fujiwara et al. (2005) C_AA as adopted
 * by ISO 15016:2015 for surge, Blendermann (1994) for sway and yaw, or a
 * tabulated coefficient set; relative wind and the 1/7 height law.
 * SPDX-License-Identifier: MIT */
#include "zermelo/wind.h"

#include <math.h>
#include <stddef.h>

#define PI 3.14159265358979323846

/* ISO 15016:2015 Annex C / ITTC 7.5-04-01-01.1 (2014, 2017) smoothing range
 * mu = 10 deg: C_AA is linear between 90 - mu and 90 + mu. */
#define FUJIWARA_MU_RAD (10.0 * PI / 180.0)

/* Fujiwara, Ueno & Ikeda (2005) regression parameters as tabulated in ISO
 * 15016:2015 (Table C.1) for 0 <= psi < 90 deg (index 1) and 90 < psi <= 180
 * deg (index 2). Transcribed from that table; cross-checked
 * against the public Python class WindResistanceCoefficientCalculator (the
 * same numbers) and its example ship, which reproduces the [CALC] table.
 * No copy of the ISO/ITTC text itself was reachable to compare against. */
static const double beta1[3] = {0.922, -0.507, -1.162};
static const double beta2[5] = {-0.018, 5.091, -10.367, 3.011, 0.341};
static const double delta1[3] = {-0.458, -3.245, 2.313};
static const double delta2[5] = {1.901, -12.727, -24.407, 40.310, 5.481};
static const double eps1[3] = {0.585, 0.906, -3.239};
static const double eps2[2] = {0.314, 1.117};

/* Blendermann (1994) Table: C_Dt, C_Dl,AF(bow), C_Dl,AF(stern), delta,
 * kappa for ship types 1..17, as in MSS LIBRARY/environment/blendermann94.m
 * (after Fossen 2021 sec. 10.1.2). Cross-checked against the independent
 * table in mika-s/pyMarineCybernetics (util, blendermann()): identical except
 * the drilling vessel's stern value (0.92 there, 0.925 in MSS: the mid-point
 * of Blendermann's range 0.75-1.10, as its bow 0.85 is of 0.70-1.00). */
static const struct {
    double cdt, cdl_bow, cdl_stern, delta, kappa;
} blendermann_tab[ZM_BLENDERMANN_TYPES] = {
    {0.95, 0.55, 0.60, 0.80, 1.2},   /* 1 car carrier */
    {0.85, 0.65, 0.55, 0.40, 1.7},   /* 2 cargo vessel, loaded */
    {0.85, 0.55, 0.50, 0.40, 1.4},   /* 3 cargo vessel, container on deck */
    {0.90, 0.55, 0.55, 0.40, 1.4},   /* 4 container ship, loaded */
    {0.85, 0.60, 0.65, 0.65, 1.1},   /* 5 destroyer */
    {0.90, 0.60, 0.80, 0.55, 1.7},   /* 6 diving support vessel */
    {1.00, 0.85, 0.925, 0.10, 1.7},  /* 7 drilling vessel */
    {0.90, 0.45, 0.50, 0.80, 1.1},   /* 8 ferry */
    {0.95, 0.70, 0.70, 0.40, 1.1},   /* 9 fishing vessel */
    {0.70, 0.60, 0.65, 0.50, 1.1},   /* 10 LNG tanker */
    {0.90, 0.55, 0.80, 0.55, 1.2},   /* 11 offshore supply vessel */
    {0.90, 0.40, 0.40, 0.80, 1.2},   /* 12 passenger liner */
    {0.85, 0.55, 0.65, 0.60, 1.4},   /* 13 research vessel */
    {0.90, 0.55, 0.60, 0.60, 1.1},   /* 14 speed boat */
    {0.70, 0.90, 0.55, 0.40, 3.1},   /* 15 tanker, loaded */
    {0.70, 0.75, 0.55, 0.40, 2.2},   /* 16 tanker, in ballast */
    {0.85, 0.55, 0.55, 0.65, 1.1},   /* 17 tender */
};

/* Angle wrapped to [-pi, pi]; remainder() is exact, so wrap(-a) == -wrap(a). */
static double wrap_pi(double a)
{
    return remainder(a, 2.0 * PI);
}

static int need_positive(double v, const char *name, zm_error *err)
{
    if (!(isfinite(v) && v > 0))
        return zm_error_set(err, ZM_EINVAL, "windage: %s must be finite and > 0, got %g", name, v);
    return ZM_OK;
}

static int need_nonnegative(double v, const char *name, zm_error *err)
{
    if (!(isfinite(v) && v >= 0))
        return zm_error_set(err, ZM_EINVAL, "windage: %s must be finite and >= 0, got %g", name,
                            v);
    return ZM_OK;
}

static int check_table(const zm_table *t, zm_error *err)
{
    const char *src = t->source[0] ? t->source : "(in memory)";
    if (t->cols < 4 || t->rows < 2 || !t->data)
        return zm_error_set(err, ZM_EINVAL,
                            "windage: wind coefficient table %s needs >= 2 rows of angle_deg, cx, "
                            "cy, cn; got %d rows x %d columns",
                            src, t->rows, t->cols);
    double a0 = zm_table_at(t, 0, ZM_WIND_COL_ANGLE);
    double a1 = zm_table_at(t, t->rows - 1, ZM_WIND_COL_ANGLE);
    if (!(a0 <= 0.0 && a1 >= 180.0))
        return zm_error_set(err, ZM_EINVAL,
                            "windage: wind coefficient table %s: angle_deg must span 0..180, "
                            "got %g..%g",
                            src, a0, a1);
    return ZM_OK;
}

/* What zm_wind_loads needs: the shared areas, then either the table or the
 * Fujiwara + Blendermann inputs. */
static int check_for_loads(const zm_windage *w, zm_error *err)
{
    int rc;
    if (!w)
        return zm_error_set(err, ZM_EINVAL, "windage: NULL");
    if ((rc = need_positive(w->loa_m, "loa_m", err)) ||
        (rc = need_positive(w->frontal_area_m2, "frontal_area_m2 (A_XV)", err)) ||
        (rc = need_positive(w->lateral_area_m2, "lateral_area_m2 (A_YV)", err)))
        return rc;
    if (w->coefficients)
        return check_table(w->coefficients, err);
    if ((rc = need_positive(w->beam_m, "beam_m", err)) ||
        (rc = need_positive(w->bridge_height_m, "bridge_height_m (H_BR)", err)) ||
        (rc = need_nonnegative(w->superstructure_lateral_area_m2,
                               "superstructure_lateral_area_m2 (A_OD)", err)) ||
        (rc = need_nonnegative(w->lateral_centroid_height_m, "lateral_centroid_height_m (H_C)",
                               err)))
        return rc;
    if (!(isfinite(w->lateral_centroid_x_m) && fabs(w->lateral_centroid_x_m) < 0.5 * w->loa_m))
        return zm_error_set(err, ZM_EINVAL,
                            "windage: lateral_centroid_x_m (C_MC) must lie within +-L_OA/2 = "
                            "+-%g m of midship, got %g",
                            0.5 * w->loa_m, w->lateral_centroid_x_m);
    if (w->blendermann_type < 1 || w->blendermann_type > ZM_BLENDERMANN_TYPES)
        return zm_error_set(err, ZM_EINVAL, "windage: blendermann_type must be 1..%d, got %d",
                            ZM_BLENDERMANN_TYPES, w->blendermann_type);
    return ZM_OK;
}

int zm_windage_check(const zm_windage *w, zm_error *err)
{
    int rc = check_for_loads(w, err);
    if (rc)
        return rc;
    return need_positive(w->wind_height_m, "wind_height_m", err);
}

/* Range of the regression. Fujiwara, Ueno & Ikeda (2005) fitted their
 * component model to wind-tunnel data of conventional merchant ships (car
 * carriers, container ships, tankers, bulk carriers, LNG carriers, ferries,
 * passenger ships); ISO 15016:2015 Annex C gives no range of its own. The
 * bounds below are the L_OA/B span of such hulls, 4-10, not a table of the
 * paper (whose stated parameter ranges could not be consulted for this
 * implementation): outside them the coefficients C_LF, C_ALF, which are linear
 * in B/L_OA, are extrapolated. The other checks are geometric: A_OD is a
 * part of A_LV, and the centroid of A_LV lies below its top. (A_XV and A_LV
 * are not bounded by B H_BR and L_OA H_BR: funnels and masts rise above the
 * bridge.) */
#define FUJIWARA_BL_MIN 0.10
#define FUJIWARA_BL_MAX 0.25

void zm_windage_range_warnings(const zm_windage *w, const char *label, zm_warnings *warn)
{
    if (!w || w->coefficients || !(w->loa_m > 0) || !(w->beam_m > 0))
        return;
    const char *l = label ? label : "windage";
    const double bl = w->beam_m / w->loa_m;
    if (!(bl >= FUJIWARA_BL_MIN && bl <= FUJIWARA_BL_MAX))
        zm_warn(warn,
                "%s: B/L_OA = %.3f outside %.2f-%.2f (L_OA/B 4-10) of the merchant ships "
                "Fujiwara's wind regression was fitted to: C_AA extrapolated",
                l, bl, FUJIWARA_BL_MIN, FUJIWARA_BL_MAX);
    if (w->superstructure_lateral_area_m2 > w->lateral_area_m2)
        zm_warn(warn, "%s: superstructure_lateral_area_m2 (A_OD) %.0f m2 exceeds lateral_area_m2 "
                      "(A_LV) %.0f m2, of which it is a part",
                l, w->superstructure_lateral_area_m2, w->lateral_area_m2);
    if (w->bridge_height_m > 0 && w->lateral_centroid_height_m >= w->bridge_height_m)
        zm_warn(warn,
                "%s: lateral_centroid_height_m (H_C) %.1f m not below bridge_height_m (H_BR) "
                "%.1f m",
                l, w->lateral_centroid_height_m, w->bridge_height_m);
}

/* ISO 15016:2015 eq. (C.1), Fujiwara et al. (2005):
 * C_AA = C_LF cos psi + C_XLI (sin psi - 1/2 sin psi cos^2 psi) sin psi cos psi
 *        + C_ALF sin psi cos^3 psi,
 * with C_LF, C_XLI, C_ALF from eqs. (C.2)-(C.4) of the fore (aft = 0) or aft
 * (aft = 1) sector. */
static double fujiwara_sector(const zm_windage *w, double psi, int aft)
{
    const double L = w->loa_m, B = w->beam_m, AXV = w->frontal_area_m2;
    const double ALV = w->lateral_area_m2, AOD = w->superstructure_lateral_area_m2;
    const double CMC = w->lateral_centroid_x_m, HBR = w->bridge_height_m;
    const double HC = w->lateral_centroid_height_m;
    double clf, cxli, calf;
    if (!aft) {
        clf = beta1[0] + beta1[1] * ALV / (L * B) + beta1[2] * CMC / L;
        cxli = delta1[0] + delta1[1] * ALV / (L * HBR) + delta1[2] * AXV / (B * HBR);
        calf = eps1[0] + eps1[1] * AOD / ALV + eps1[2] * B / L;
    } else {
        clf = beta2[0] + beta2[1] * B / L + beta2[2] * HC / L + beta2[3] * AOD / (L * L) +
              beta2[4] * AXV / (B * B);
        cxli = delta2[0] + delta2[1] * ALV / (L * HBR) + delta2[2] * AXV / ALV +
               delta2[3] * B / L + delta2[4] * AXV / (B * HBR);
        calf = eps2[0] + eps2[1] * AOD / ALV;
    }
    const double s = sin(psi), c = cos(psi);
    return clf * c + cxli * (s - 0.5 * s * c * c) * s * c + calf * s * c * c * c;
}

double zm_fujiwara_caa(const zm_windage *w, double rel_angle_rad)
{
    if (!w || !isfinite(rel_angle_rad))
        return NAN;
    const double psi = fabs(wrap_pi(rel_angle_rad));
    const double lo = 0.5 * PI - FUJIWARA_MU_RAD, hi = 0.5 * PI + FUJIWARA_MU_RAD;
    if (psi < lo)
        return fujiwara_sector(w, psi, 0);
    if (psi > hi)
        return fujiwara_sector(w, psi, 1);
    /* ISO 15016:2015 Annex C: linear between C_AA(90 - mu) and C_AA(90 + mu),
     * bridging the jump between the two regressions at 90 deg. */
    const double c_lo = fujiwara_sector(w, lo, 0), c_hi = fujiwara_sector(w, hi, 1);
    return c_lo + (c_hi - c_lo) * (psi - lo) / (hi - lo);
}

/* Blendermann (1994) in this project's axes, w already checked. The MSS
 * transcription (blendermann94.m) measures gamma positive for wind from port
 * (it forms gamma_rw = -atan2(v_rw, u_rw), and its C_Y = C_Dt sin gamma > 0
 * pushes to starboard), i.e. gamma = -theta here. We evaluate the formulas at
 * g = |theta| in [0, pi], where they hold, and give cy, cn the sign of theta
 * negated: wind from starboard (theta > 0) pushes to port (cy < 0), and with
 * the centroid forward of midship turns the bow to port (cn < 0). */
static void blendermann_core(const zm_windage *w, double theta, double *cx, double *cy,
                             double *cn)
{
    const double t = wrap_pi(theta);
    const double g = fabs(t), side = (t < 0) ? 1.0 : -1.0;
    const int k = w->blendermann_type - 1;
    const double cdt = blendermann_tab[k].cdt, dl = blendermann_tab[k].delta;
    /* C_Dl,AF: bow value for |gamma| <= 90 deg, stern value beyond. */
    const double cdl_af = (g <= 0.5 * PI) ? blendermann_tab[k].cdl_bow : blendermann_tab[k].cdl_stern;
    /* Blendermann (1994): C_Dl = C_Dl,AF A_F / A_L;
     * den = 1 - delta/2 (1 - C_Dl/C_Dt) sin^2(2 gamma). */
    const double cdl = cdl_af * w->frontal_area_m2 / w->lateral_area_m2;
    const double s2 = sin(2.0 * g);
    const double den = 1.0 - 0.5 * dl * (1.0 - cdl / cdt) * s2 * s2;
    /* C_X = -C_Dl,AF cos gamma / den; C_Y = C_Dt sin gamma / den;
     * C_N = [s_L/L_OA - 0.18 (gamma - pi/2)] C_Y (s_L = C_MC, forward +). */
    const double cy_g = cdt * sin(g) / den;
    *cx = -cdl_af * cos(g) / den;
    *cy = side * cy_g;
    *cn = side * (w->lateral_centroid_x_m / w->loa_m - 0.18 * (g - 0.5 * PI)) * cy_g;
}

int zm_blendermann(const zm_windage *w, double rel_angle_rad, double *cx, double *cy, double *cn,
                   zm_error *err)
{
    int rc;
    if (!w)
        return zm_error_set(err, ZM_EINVAL, "windage: NULL");
    if (!cx || !cy || !cn)
        return zm_error_set(err, ZM_EINVAL, "Blendermann coefficients: NULL output pointer");
    if (!isfinite(rel_angle_rad))
        return zm_error_set(err, ZM_EINVAL, "relative wind angle must be finite, got %g",
                            rel_angle_rad);
    if ((rc = need_positive(w->loa_m, "loa_m", err)) ||
        (rc = need_positive(w->frontal_area_m2, "frontal_area_m2 (A_XV)", err)) ||
        (rc = need_positive(w->lateral_area_m2, "lateral_area_m2 (A_YV)", err)))
        return rc;
    if (!isfinite(w->lateral_centroid_x_m))
        return zm_error_set(err, ZM_EINVAL, "windage: lateral_centroid_x_m (C_MC) must be finite");
    if (w->blendermann_type < 1 || w->blendermann_type > ZM_BLENDERMANN_TYPES)
        return zm_error_set(err, ZM_EINVAL, "windage: blendermann_type must be 1..%d, got %d",
                            ZM_BLENDERMANN_TYPES, w->blendermann_type);
    blendermann_core(w, rel_angle_rad, cx, cy, cn);
    return ZM_OK;
}

int zm_wind_loads(const zm_windage *w, double rel_speed_mps, double rel_angle_rad,
                  double ship_speed_mps, zm_force *out, zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "wind loads: NULL output pointer");
    if (!(isfinite(rel_speed_mps) && rel_speed_mps >= 0))
        return zm_error_set(err, ZM_EINVAL,
                            "relative wind speed must be finite and >= 0, got %g m/s",
                            rel_speed_mps);
    if (!isfinite(rel_angle_rad))
        return zm_error_set(err, ZM_EINVAL, "relative wind angle must be finite, got %g",
                            rel_angle_rad);
    if (!(isfinite(ship_speed_mps) && ship_speed_mps >= 0))
        return zm_error_set(err, ZM_EINVAL, "ship speed must be finite and >= 0, got %g m/s",
                            ship_speed_mps);
    int rc = check_for_loads(w, err);
    if (rc)
        return rc;

    /* Dynamic pressures of the relative wind and of the still-air flow. */
    const double q = 0.5 * ZM_RHO_AIR * rel_speed_mps * rel_speed_mps;
    const double q0 = 0.5 * ZM_RHO_AIR * ship_speed_mps * ship_speed_mps;
    const double AX = w->frontal_area_m2, AY = w->lateral_area_m2, L = w->loa_m;
    double cx, cy, cn, cx0;

    if (w->coefficients) {
        /* Tabulated cx, cy, cn over 0..180 deg, mirrored: cx even, cy, cn odd. */
        const zm_table *t = w->coefficients;
        const double a = wrap_pi(rel_angle_rad);
        const double deg = fabs(a) * (180.0 / PI), side = (a < 0) ? -1.0 : 1.0;
        cx = zm_table_eval(t, ZM_WIND_COL_CX, deg, NULL);
        cy = side * zm_table_eval(t, ZM_WIND_COL_CY, deg, NULL);
        cn = side * zm_table_eval(t, ZM_WIND_COL_CN, deg, NULL);
        cx0 = zm_table_eval(t, ZM_WIND_COL_CX, 0.0, NULL);
    } else {
        double bx;
        blendermann_core(w, rel_angle_rad, &bx, &cy, &cn);
        /* Surge from Fujiwara: cx = -C_AA (C_AA positive = resistance). */
        cx = -zm_fujiwara_caa(w, rel_angle_rad);
        cx0 = -zm_fujiwara_caa(w, 0.0);
    }
    if (!(isfinite(cx) && isfinite(cy) && isfinite(cn) && isfinite(cx0)))
        return zm_error_set(err, ZM_EINVAL, "wind loads: coefficients are not finite at %g rad",
                            rel_angle_rad);

    /* ISO 15016:2015 eq. for R_AA: R_AA = q C_AA(psi) A_XV - q0 C_AA(0) A_XV;
     * x = -R_AA. The still-air part is already in Holtrop's R_A. */
    out->x_n = (cx * q - cx0 * q0) * AX;
    /* Y = q C_Y A_YV, N = q C_N A_YV L_OA (Blendermann 1994). */
    out->y_n = q * cy * AY;
    out->mz_nm = q * cn * AY * L;
    return ZM_OK;
}

void zm_wind_relative(double true_speed_mps, double true_from_rel_rad, double ship_u_mps,
                      double ship_v_mps, double *rel_speed_mps, double *rel_from_rel_rad)
{
    /* The relative wind comes from the vector sum of the true wind's "from"
     * vector and the ship's own velocity (the air seen from a moving ship
     * comes from where the ship is heading): ISO 15016:2015 eqs. for V_WR and
     * psi_WR, V_WR = sqrt(V_WT^2 + V^2 + 2 V_WT V cos psi_WT), generalised to
     * a sway component. */
    const double ax = true_speed_mps * cos(true_from_rel_rad) + ship_u_mps;
    double ay = true_speed_mps * sin(true_from_rel_rad) + ship_v_mps;
    if (ay == 0.0)
        ay = 0.0; /* -0 -> +0, so that dead astern is +pi, not -pi */
    const double vr = hypot(ax, ay);
    if (rel_speed_mps)
        *rel_speed_mps = vr;
    if (rel_from_rel_rad)
        *rel_from_rel_rad = (vr > 0) ? atan2(ay, ax) : 0.0;
}
