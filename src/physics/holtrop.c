/* Calm-water resistance and hull-propeller interaction factors by Holtrop &
 * Mennen, ISP 29 (1982) 166-170 ("HM82") and Holtrop, ISP 31 (1984) 272-276
 * ("H84"): speed-independent terms once per hull, then cheap per-speed sums.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "zermelo/resistance.h"

#define DEG_PER_RAD 57.295779513082321
#define HALF_PI 1.5707963267948966

/* Below this Reynolds number the ITTC-1957 line is evaluated at RN_MIN: the
 * line diverges at Rn = 100 and a full-scale ship is below 1e5 only when
 * practically at rest (V < 1e-3 m/s for L = 100 m). */
#define RN_MIN 1.0e5
/* Below this Froude number R_W is set to 0: exp(m1 Fn^-0.9) < 1e-200 there
 * for every m1 < -1, and Fn^-2 inside the cosine would lose all meaning. */
#define FN_MIN 1.0e-3
/* Holtrop's k_s threshold for the roughness allowance dC_A. */
#define KS_REF_M 150.0e-6

static const char *mname(zm_resistance_method m)
{
    return m == ZM_RES_HOLTROP1982 ? "Holtrop & Mennen 1982" : "Holtrop 1984";
}

static int bad(double x) { return !isfinite(x); }

/* ---------------------------------------------------------------- form factor */

/* Length of run, HM82 p. 166: L_R = L (1 - C_P + 0.06 C_P lcb / (4 C_P - 1)). */
static int length_of_run(double L, double cp, double lcb, double *lr, zm_error *err)
{
    if (!(cp > 0.25))
        return zm_error_set(err, ZM_ERANGE,
                            "prismatic coefficient C_P %.4f: the length-of-run formula "
                            "(Holtrop & Mennen 1982) needs C_P > 0.25",
                            cp);
    *lr = L * (1.0 - cp + 0.06 * cp * lcb / (4.0 * cp - 1.0));
    if (!(*lr > 0.0))
        return zm_error_set(err, ZM_ERANGE,
                            "length of run L_R = %.3g m from C_P %.4f and lcb %.3g %%: must be "
                            "positive (Holtrop & Mennen 1982)",
                            *lr, cp, lcb);
    return ZM_OK;
}

/* 1+k1 with its sub-coefficients (c12, c13 for 1982; c14 for 1984). */
static int form_factor_terms(zm_resistance_method method, double L, double B, double T, double V,
                             double cp, double lcb, double cstern, double *lr, double *c12,
                             double *c13, double *c14, double *k1, zm_error *err)
{
    int rc = length_of_run(L, cp, lcb, lr, err);
    if (rc)
        return rc;
    *c12 = *c13 = *c14 = 0.0;
    if (method == ZM_RES_HOLTROP1982) {
        /* HM82 p. 166: 1+k1 = c13 {0.93 + c12 (B/L_R)^0.92497 (0.95 - C_P)^-0.521448
         * (1 - C_P + 0.0225 lcb)^0.6906}, c13 = 1 + 0.003 C_stern. */
        double tl = T / L;
        if (tl > 0.05)
            *c12 = pow(tl, 0.2228446);
        else if (tl > 0.02)
            *c12 = 48.20 * pow(tl - 0.02, 2.078) + 0.479948;
        else
            *c12 = 0.479948;
        *c13 = 1.0 + 0.003 * cstern;
        double a = 1.0 - cp + 0.0225 * lcb;
        if (!(cp < 0.95))
            return zm_error_set(err, ZM_ERANGE,
                                "prismatic coefficient C_P %.4f: the 1982 form factor "
                                "(0.95 - C_P)^-0.52 needs C_P < 0.95; use Holtrop 1984",
                                cp);
        if (!(a > 0.0))
            return zm_error_set(err, ZM_ERANGE,
                                "1 - C_P + 0.0225 lcb = %.4g (C_P %.4f, lcb %.3g %%): the 1982 "
                                "form factor needs a positive value",
                                a, cp, lcb);
        *k1 = *c13 * (0.93 + *c12 * pow(B / *lr, 0.92497) * pow(0.95 - cp, -0.521448) *
                                 pow(a, 0.6906));
    } else {
        /* H84 p. 272: 1+k1 = 0.93 + 0.487118 c14 (B/L)^1.06806 (T/L)^0.46106
         * (L/L_R)^0.121563 (L^3/V)^0.36486 (1 - C_P)^-0.604247, c14 = 1 + 0.011 C_stern.
         * B/L with L = Lwl (checked against the EPA ShipPowerModel examples, tests). */
        *c14 = 1.0 + 0.011 * cstern;
        *k1 = 0.93 + 0.487118 * *c14 * pow(B / L, 1.06806) * pow(T / L, 0.46106) *
                         pow(L / *lr, 0.121563) * pow(L * L * L / V, 0.36486) *
                         pow(1.0 - cp, -0.604247);
    }
    return ZM_OK;
}

int zm_holtrop_form_factor(zm_resistance_method method, double lwl_m, double beam_m,
                           double draught_m, double displacement_m3, double cp, double lcb_pct,
                           double stern_coefficient, double *one_plus_k1, zm_error *err)
{
    if (method != ZM_RES_HOLTROP1982 && method != ZM_RES_HOLTROP1984)
        return zm_error_set(err, ZM_EINVAL, "form factor: method %d is not a Holtrop method",
                            (int)method);
    if (!one_plus_k1)
        return zm_error_set(err, ZM_EINVAL, "form factor: no output given");
    const struct {
        const char *name;
        double v;
    } pos[] = {{"lwl_m", lwl_m},
               {"beam_m", beam_m},
               {"draught_m", draught_m},
               {"displacement_m3", displacement_m3},
               {"cp", cp}};
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
        if (!(pos[i].v > 0.0) || bad(pos[i].v))
            return zm_error_set(err, ZM_EINVAL, "form factor: %s must be positive, got %g",
                                pos[i].name, pos[i].v);
    if (!(cp < 1.0))
        return zm_error_set(err, ZM_EINVAL, "form factor: cp must be below 1, got %g", cp);
    if (bad(lcb_pct) || bad(stern_coefficient))
        return zm_error_set(err, ZM_EINVAL, "form factor: %s is not a finite number",
                            bad(lcb_pct) ? "lcb_pct" : "stern_coefficient");
    double lr, c12, c13, c14;
    return form_factor_terms(method, lwl_m, beam_m, draught_m, displacement_m3, cp, lcb_pct,
                             stern_coefficient, &lr, &c12, &c13, &c14, one_plus_k1, err);
}

/* ---------------------------------------------------------------- preparation */

static int check_hull(const zm_hull *h, zm_error *err)
{
    const struct {
        const char *name;
        double v;
    } pos[] = {{"lwl_m", h->lwl_m},
               {"beam_m", h->beam_m},
               {"draught_fore_m", h->draught_fore_m},
               {"draught_aft_m", h->draught_aft_m},
               {"displacement_m3", h->displacement_m3},
               {"cm", h->cm},
               {"cwp", h->cwp}};
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
        if (!(pos[i].v > 0.0) || bad(pos[i].v))
            return zm_error_set(err, ZM_EINVAL, "hull: %s must be positive, got %g",
                                pos[i].name, pos[i].v);
    if (h->cm > 1.0)
        return zm_error_set(err, ZM_EINVAL,
                            "hull: cm (midship section coefficient) must not exceed 1, got %g",
                            h->cm);
    if (h->cwp > 1.0)
        return zm_error_set(err, ZM_EINVAL,
                            "hull: cwp (waterplane coefficient) must not exceed 1, got %g",
                            h->cwp);
    const struct {
        const char *name;
        double v;
    } nonneg[] = {{"bulb_area_m2", h->bulb_area_m2},
                  {"transom_area_m2", h->transom_area_m2},
                  {"appendage_area_m2", h->appendage_area_m2}};
    for (size_t i = 0; i < sizeof nonneg / sizeof nonneg[0]; i++)
        if (!(nonneg[i].v >= 0.0) || bad(nonneg[i].v))
            return zm_error_set(err, ZM_EINVAL, "hull: %s must be >= 0, got %g",
                                nonneg[i].name, nonneg[i].v);
    if (bad(h->lcb_pct))
        return zm_error_set(err, ZM_EINVAL, "hull: lcb_pct is not a finite number");
    if (bad(h->stern_coefficient))
        return zm_error_set(err, ZM_EINVAL, "hull: stern_coefficient is not a finite number");
    if (h->bulb_area_m2 > 0.0 &&
        (!(h->bulb_centre_m >= 0.0) || !(h->bulb_centre_m < h->draught_fore_m)))
        return zm_error_set(err, ZM_EINVAL,
                            "hull: bulb_centre_m (centroid of the immersed bulb section) must "
                            "lie in [0, draught_fore_m = %g), got %g",
                            h->draught_fore_m, h->bulb_centre_m);
    if (h->appendage_area_m2 > 0.0 && (!(h->appendage_k2 > 0.0) || bad(h->appendage_k2)))
        return zm_error_set(err, ZM_EINVAL,
                            "hull: appendage_k2 ((1+k2)_eq) must be positive when "
                            "appendage_area_m2 > 0, got %g",
                            h->appendage_k2);
    if (zm_is_set(h->wetted_surface_m2) &&
        (!(h->wetted_surface_m2 > 0.0) || bad(h->wetted_surface_m2)))
        return zm_error_set(err, ZM_EINVAL, "hull: wetted_surface_m2 must be positive, got %g",
                            h->wetted_surface_m2);
    if (zm_is_set(h->half_entrance_rad) &&
        (!(h->half_entrance_rad > 0.0) || !(h->half_entrance_rad < HALF_PI)))
        return zm_error_set(err, ZM_EINVAL,
                            "hull: half_entrance_rad must lie in (0, pi/2), got %g",
                            h->half_entrance_rad);
    if (zm_is_set(h->roughness_m) && (!(h->roughness_m >= 0.0) || bad(h->roughness_m)))
        return zm_error_set(err, ZM_EINVAL, "hull: roughness_m must be >= 0, got %g",
                            h->roughness_m);
    return ZM_OK;
}

static void range_warning(zm_warnings *warn, zm_resistance_method m, const char *what, double v,
                          double lo, double hi)
{
    if (v < lo || v > hi)
        zm_warn(warn, "%s: %s %.3f outside the regression range %.2f-%.2f", mname(m), what, v, lo,
                hi);
}

/* The wave-resistance coefficients of the prepared hull p, shared by HM82
 * p. 167 and H84 p. 273 (c1, c2, c3, c5, c7, lambda, c15, c16, m1; d = -0.9),
 * and H84's c17 and m3 for Fn > 0.55. */
static int wave_coefficients(zm_holtrop_hull *p, zm_error *err)
{
    const zm_resistance_method method = p->method;
    const double L = p->L, B = p->B, T = p->T, TF = p->TF, V = p->V;
    const double cm = p->cm, abt = p->abt, at = p->at, cp = p->cp;
    const double BL = B / L;
    if (BL < 0.11)
        p->c7 = 0.229577 * pow(BL, 0.33333);
    else if (BL <= 0.25)
        p->c7 = BL;
    else
        p->c7 = 0.5 - 0.0625 * L / B;
    p->c1 = 2223105.0 * pow(p->c7, 3.78613) * pow(T / B, 1.07961) * pow(90.0 - p->ie_deg, -1.37565);
    if (abt > 0.0) {
        double sa = sqrt(abt);
        p->c3 = 0.56 * abt * sa / (B * T * (0.31 * sa + TF - p->hb));
    }
    p->c2 = exp(-1.89 * sqrt(p->c3));
    p->c5 = 1.0 - 0.8 * at / (B * T * cm);
    if (!(p->c5 > 0.0))
        return zm_error_set(err, ZM_ERANGE,
                            "transom_area_m2 %g: c5 = 1 - 0.8 A_T/(B T C_M) = %.3g must be "
                            "positive",
                            at, p->c5);
    p->lambda = L / B < 12.0 ? 1.446 * cp - 0.03 * L / B : 1.446 * cp - 0.36;
    if (cp < 0.8)
        p->c16 = 8.07981 * cp - 13.8673 * cp * cp + 6.984388 * cp * cp * cp;
    else
        p->c16 = 1.73014 - 0.7067 * cp;
    const double cbrtV = cbrt(V);
    p->m1 = 0.0140407 * L / T - 1.75254 * cbrtV / L - 4.79323 * BL - p->c16;
    /* c15: upper bound 1726.91 as in H84 (some codes use 1727); c15 is
     * continuous there since L/V^(1/3) = 12.0. */
    const double l3v = L * L * L / V;
    if (l3v < 512.0)
        p->c15 = -1.69385;
    else if (l3v <= 1726.91)
        p->c15 = -1.69385 + (L / cbrtV - 8.0) / 2.36;
    else
        p->c15 = 0.0;
    if (method == ZM_RES_HOLTROP1984) {
        /* H84 p. 272, R_W-B for Fn > 0.55. */
        if (!(L / B > 2.0))
            return zm_error_set(err, ZM_ERANGE,
                                "L/B %.3g: Holtrop 1984 c17 = ... (L/B - 2)^1.40692 needs "
                                "L/B > 2",
                                L / B);
        p->c17 = 6919.3 * pow(cm, -1.3346) * pow(V / (L * L * L), 2.00977) *
                 pow(L / B - 2.0, 1.40692);
        p->m3 = -7.2035 * pow(BL, 0.326869) * pow(T / B, 0.605375);
    }

    return ZM_OK;
}

/* The bulb, transom and correlation-allowance terms of the prepared hull p
 * (HM82 p. 168), with the roughness allowance of h. */
static void bulb_transom_allowance(const zm_hull *h, zm_holtrop_hull *p, zm_warnings *warn)
{
    const zm_resistance_method method = p->method;
    const double g = ZM_G;
    const double L = p->L, B = p->B, TF = p->TF, cwp = p->cwp, cb = p->cb;
    const double abt = p->abt, at = p->at;
    /* Bulb, HM82 p. 168: P_B = 0.56 sqrt(A_BT)/(T_F - 1.5 h_B), immersion
     * T_F - h_B - 0.25 sqrt(A_BT) in Fn_i. */
    if (abt > 0.0) {
        double sa = sqrt(abt);
        double den = TF - 1.5 * p->hb;
        double f;
        if (den > 0.0) {
            p->pb = 0.56 * sa / den;
            f = exp(-3.0 / (p->pb * p->pb));
        } else {
            /* The limit P_B -> inf: the bulb emerges, exp(-3 P_B^-2) -> 1. */
            p->pb = INFINITY;
            f = 1.0;
            zm_warn(warn, "%s: bulb emerging (T_F %.2f m <= 1.5 h_B %.2f m), P_B taken as infinite",
                    mname(method), TF, 1.5 * p->hb);
        }
        p->bulb_depth = TF - p->hb - 0.25 * sa;
        if (p->bulb_depth < 0.0) {
            zm_warn(warn, "%s: bulb immersion T_F - h_B - 0.25 sqrt(A_BT) = %.2f m < 0, taken as 0",
                    mname(method), p->bulb_depth);
            p->bulb_depth = 0.0;
        }
        p->bulb_coef = 0.11 * f * abt * sa * g;
    }
    /* Transom, HM82 p. 168: Fn_T = V / sqrt(2 g A_T / (B + B C_WP)). */
    p->transom_g = 2.0 * g * at / (B + B * cwp);

    /* Correlation allowance, HM82 p. 168, with c4 = min(T_F/L, 0.04). */
    const double c4 = TF / L <= 0.04 ? TF / L : 0.04;
    p->ca = 0.006 * pow(L + 100.0, -0.16) - 0.00205 +
            0.003 * sqrt(L / 7.5) * cb * cb * cb * cb * p->c2 * (0.04 - c4);
    /* Roughness allowance above k_s = 150 um (HM82 p. 168, kept in H84):
     * dC_A = (0.105 k_s^(1/3) - 0.005579)/L^(1/3), k_s and L in m; it is 0 at
     * k_s = 150 um, so the allowance starts continuously. */
    if (zm_is_set(h->roughness_m) && h->roughness_m > KS_REF_M)
        p->ca_roughness = (0.105 * cbrt(h->roughness_m) - 0.005579) / cbrt(L);
    p->ca += p->ca_roughness;
}

int zm_holtrop_prepare(const zm_hull *h, zm_resistance_method method, zm_holtrop_hull *p,
                       zm_warnings *warn, zm_error *err)
{
    if (method != ZM_RES_HOLTROP1982 && method != ZM_RES_HOLTROP1984)
        return zm_error_set(err, ZM_EINVAL, "resistance method %d is not a Holtrop method",
                            (int)method);
    if (!h || !p)
        return zm_error_set(err, ZM_EINVAL, "Holtrop resistance: no hull or no output given");
    int rc = check_hull(h, err);
    if (rc)
        return rc;
    memset(p, 0, sizeof *p);
    const double L = h->lwl_m, B = h->beam_m, TF = h->draught_fore_m, TA = h->draught_aft_m;
    const double T = 0.5 * (TF + TA), V = h->displacement_m3, lcb = h->lcb_pct;
    const double cm = h->cm, cwp = h->cwp, cst = h->stern_coefficient;
    const double abt = h->bulb_area_m2, at = h->transom_area_m2;
    p->method = method;
    p->screws = h->screws;
    p->L = L, p->B = B, p->T = T, p->TF = TF, p->TA = TA, p->V = V;
    p->lcb = lcb, p->cm = cm, p->cwp = cwp, p->cstern = cst;
    p->abt = abt, p->hb = abt > 0.0 ? h->bulb_centre_m : 0.0, p->at = at;
    p->sapp = h->appendage_area_m2;
    p->k2 = p->sapp > 0.0 ? h->appendage_k2 : 0.0;

    /* C_B on the waterline length (HM82 p. 166; reproduces S = 7381.45 m^2). */
    p->cb = V / (L * B * T);
    if (!(p->cb < 1.0))
        return zm_error_set(err, ZM_EINVAL,
                            "hull: block coefficient V/(lwl_m beam_m T) = %.4f must be below 1: "
                            "displacement_m3 %g too large for the dimensions",
                            p->cb, V);
    p->cp = p->cb / cm;
    if (!(p->cp < 1.0))
        return zm_error_set(err, ZM_EINVAL,
                            "hull: prismatic coefficient C_B/cm = %.4f must be below 1 (cm %g too "
                            "small for C_B %.4f)",
                            p->cp, cm, p->cb);
    const double cp = p->cp, cb = p->cb;

    /* Regression envelope: union of Holtrop's per-ship-type limits (max Fn 0.45,
     * C_P 0.55-0.85, L/B 3.9-9.5, B/T 2.1-4.0); the C_P columns agree with the
     * EPA ShipPowerModel calcCp bounds. The Fn limit is checked per speed. */
    range_warning(warn, method, "prismatic coefficient C_P", cp, 0.55, 0.85);
    range_warning(warn, method, "L/B", L / B, 3.9, 9.5);
    range_warning(warn, method, "B/T", B / T, 2.1, 4.0);

    rc = form_factor_terms(method, L, B, T, V, cp, lcb, cst, &p->lr, &p->c12, &p->c13, &p->c14,
                           &p->form_factor, err);
    if (rc)
        return rc;

    /* Wetted surface of the bare hull, HM82. */
    if (zm_is_set(h->wetted_surface_m2))
        p->S = h->wetted_surface_m2;
    else
        p->S = L * (2.0 * T + B) * sqrt(cm) *
                   (0.453 + 0.4425 * cb - 0.2862 * cm - 0.003467 * B / T + 0.3696 * cwp) +
               2.38 * abt / cb;
    if (!(p->S > 0.0))
        return zm_error_set(err, ZM_ERANGE,
                            "estimated wetted surface %.4g m^2 is not positive (Holtrop & "
                            "Mennen 1982 formula outside its range); give wetted_surface_m2",
                            p->S);

    /* Half angle of entrance [deg], HM82 p. 167. */
    if (zm_is_set(h->half_entrance_rad)) {
        p->ie_deg = h->half_entrance_rad * DEG_PER_RAD;
    } else {
        double a = 1.0 - cp - 0.0225 * lcb;
        if (!(a > 0.0))
            return zm_error_set(err, ZM_ERANGE,
                                "1 - C_P - 0.0225 lcb = %.4g: the half-entrance-angle estimate "
                                "needs a positive value; give half_entrance_rad",
                                a);
        p->ie_deg = 1.0 + 89.0 * exp(-pow(L / B, 0.80856) * pow(1.0 - cwp, 0.30484) *
                                     pow(a, 0.6367) * pow(p->lr / B, 0.34574) *
                                     pow(100.0 * V / (L * L * L), 0.16302));
        if (!(p->ie_deg < 90.0))
            return zm_error_set(err, ZM_ERANGE,
                                "estimated half entrance angle %.3g deg (cwp %g): c1 needs "
                                "i_E < 90 deg; give half_entrance_rad",
                                p->ie_deg, cwp);
    }

    rc = wave_coefficients(p, err);
    if (rc)
        return rc;
    bulb_transom_allowance(h, p, warn);
    return ZM_OK;
}

/* ---------------------------------------------------------------- per speed */

static int check_water(const zm_water *water, zm_error *err)
{
    if (!water)
        return zm_error_set(err, ZM_EINVAL, "Holtrop resistance: no water properties given");
    if (!(water->rho_kg_m3 > 0.0) || bad(water->rho_kg_m3))
        return zm_error_set(err, ZM_EINVAL, "water: rho_kg_m3 must be positive, got %g",
                            water->rho_kg_m3);
    if (!(water->nu_m2_s > 0.0) || bad(water->nu_m2_s))
        return zm_error_set(err, ZM_EINVAL, "water: nu_m2_s must be positive, got %g",
                            water->nu_m2_s);
    return ZM_OK;
}

/* ITTC-1957 model-ship correlation line, C_F = 0.075/(log10 Rn - 2)^2. */
static double ittc57(double rn)
{
    double x = log10(rn > RN_MIN ? rn : RN_MIN) - 2.0;
    return 0.075 / (x * x);
}

/* H84 p. 273: m4 = 0.4 c15 exp(-0.034 Fn^-3.29). */
static double m4_of(const zm_holtrop_hull *p, double fn)
{
    return 0.4 * p->c15 * exp(-0.034 * pow(fn, -3.29));
}

/* H84 p. 273: R_W-A = c1 c2 c5 V rho g exp{m1 Fn^d + m4 cos(lambda Fn^-2)}, d = -0.9. */
static double rw_a(const zm_holtrop_hull *p, double rho, double fn)
{
    return p->c1 * p->c2 * p->c5 * p->V * rho * ZM_G *
           exp(p->m1 * pow(fn, -0.9) + m4_of(p, fn) * cos(p->lambda / (fn * fn)));
}

/* H84 p. 272: R_W-B = c17 c2 c5 V rho g exp{m3 Fn^d + m4 cos(lambda Fn^-2)}. */
static double rw_b(const zm_holtrop_hull *p, double rho, double fn)
{
    return p->c17 * p->c2 * p->c5 * p->V * rho * ZM_G *
           exp(p->m3 * pow(fn, -0.9) + m4_of(p, fn) * cos(p->lambda / (fn * fn)));
}

static void copy_terms(const zm_holtrop_hull *p, zm_resistance *out)
{
    memset(out, 0, sizeof *out);
    out->form_factor = p->form_factor;
    out->ca = p->ca;
    out->ca_roughness = p->ca_roughness;
    out->wetted_surface_m2 = p->S;
    out->lr_m = p->lr;
    out->ie_deg = p->ie_deg;
    out->c1 = p->c1, out->c2 = p->c2, out->c3 = p->c3, out->c5 = p->c5, out->c7 = p->c7;
    out->c12 = p->c12, out->c13 = p->c13, out->c14 = p->c14;
    out->c15 = p->c15, out->c16 = p->c16, out->c17 = p->c17;
    out->m1 = p->m1, out->m3 = p->m3, out->lambda = p->lambda;
    out->pb = p->pb;
}

int zm_holtrop_eval(const zm_holtrop_hull *p, const zm_water *water, double speed_mps,
                    zm_resistance *out, zm_warnings *warn, zm_error *err)
{
    if (!p || !out)
        return zm_error_set(err, ZM_EINVAL, "Holtrop resistance: no hull or no output given");
    int rc = check_water(water, err);
    if (rc)
        return rc;
    if (!(speed_mps >= 0.0) || bad(speed_mps))
        return zm_error_set(err, ZM_EINVAL, "Holtrop resistance: speed_mps must be >= 0, got %g",
                            speed_mps);
    copy_terms(p, out);
    if (speed_mps == 0.0)
        return ZM_OK;
    const double U = speed_mps, rho = water->rho_kg_m3, g = ZM_G;
    const double fn = U / sqrt(g * p->L);
    const double q = 0.5 * rho * U * U;
    out->speed_mps = U;
    out->froude = fn;
    out->reynolds = U * p->L / water->nu_m2_s;
    out->cf = ittc57(out->reynolds);
    if (p->method == ZM_RES_HOLTROP1982 ? fn > 0.45 : fn > 1.0)
        zm_warn(warn, "%s: Froude number %.2f above the regression range (max %.2f)",
                mname(p->method), fn, p->method == ZM_RES_HOLTROP1982 ? 0.45 : 1.0);

    /* HM82 p. 166: R_F = 1/2 rho V^2 S C_F; R_APP = 1/2 rho V^2 S_APP (1+k2)_eq C_F. */
    out->friction_n = q * p->S * out->cf;
    out->appendages_n = q * p->sapp * p->k2 * out->cf;

    if (fn >= FN_MIN) {
        if (p->method == ZM_RES_HOLTROP1982) {
            /* HM82 p. 167: R_W = c1 c2 c5 V rho g exp{m1 Fn^d + m2 cos(lambda Fn^-2)},
             * m2 = c15 C_P^2 exp(-0.1 Fn^-2). */
            out->m2 = p->c15 * p->cp * p->cp * exp(-0.1 / (fn * fn));
            out->wave_n = p->c1 * p->c2 * p->c5 * p->V * rho * g *
                          exp(p->m1 * pow(fn, -0.9) + out->m2 * cos(p->lambda / (fn * fn)));
        } else {
            out->m4 = m4_of(p, fn);
            if (fn <= 0.40) {
                out->wave_n = rw_a(p, rho, fn);
            } else if (fn > 0.55) {
                out->wave_n = rw_b(p, rho, fn);
            } else {
                /* H84 p. 273: linear in Fn between the full predictions R_W-A(0.40)
                 * and R_W-B(0.55), each with its own m4 (continuous at both ends). */
                double a = rw_a(p, rho, 0.40), b = rw_b(p, rho, 0.55);
                out->wave_n = a + (10.0 * fn - 4.0) * (b - a) / 1.5;
            }
        }
    }

    /* HM82 p. 168: R_B = 0.11 exp(-3 P_B^-2) Fn_i^3 A_BT^1.5 rho g / (1 + Fn_i^2),
     * Fn_i = V / sqrt(g (T_F - h_B - 0.25 sqrt(A_BT)) + 0.15 V^2). */
    if (p->abt > 0.0) {
        out->fni = U / sqrt(g * p->bulb_depth + 0.15 * U * U);
        double f2 = out->fni * out->fni;
        out->bulb_n = p->bulb_coef * rho * f2 * out->fni / (1.0 + f2);
    }
    /* HM82 p. 168: R_TR = 1/2 rho V^2 A_T c6, c6 = 0.2 (1 - 0.2 Fn_T) for Fn_T < 5
     * else 0 (threshold 5, not 0.5 as in one public code). */
    if (p->at > 0.0) {
        out->fnt = U / sqrt(p->transom_g);
        if (out->fnt < 5.0)
            out->transom_n = q * p->at * 0.2 * (1.0 - 0.2 * out->fnt);
    }
    /* HM82 p. 168: R_A = 1/2 rho V^2 S C_A, with S the total wetted surface
     * S + S_APP as both papers' worked examples evaluate it: HM82's R_A =
     * 221.98 kN at 25 kn is q (7381.45 + 50) m2 x 0.000352 (q x 7381.45 m2
     * would need C_A = 0.000355), and H84's six totals R_T at 25-35 kn
     * (50 m ship, S_APP = 50 m2) are reproduced to their 1-kN rounding only
     * so (0.40-0.53 % low with S alone). H84 p. 274 likewise weights the form
     * factor by S_APP/S_tot. */
    out->correlation_n = q * (p->S + p->sapp) * p->ca;
    out->total_n = p->form_factor * out->friction_n + out->appendages_n + out->wave_n +
                   out->bulb_n + out->transom_n + out->correlation_n;
    out->effective_power_w = out->total_n * U;
    if (!isfinite(out->total_n))
        return zm_error_set(err, ZM_ERANGE, "%s: resistance not finite at %.3g m/s (Fn %.3g)",
                            mname(p->method), U, fn);
    return ZM_OK;
}

int zm_holtrop_resistance(const zm_hull *h, zm_resistance_method method, const zm_water *water,
                          double speed_mps, zm_resistance *out, zm_warnings *warn, zm_error *err)
{
    zm_holtrop_hull p;
    int rc = zm_holtrop_prepare(h, method, &p, warn, err);
    if (rc)
        return rc;
    return zm_holtrop_eval(&p, water, speed_mps, out, warn, err);
}

/* ---------------------------------------------------------------- interaction */

int zm_holtrop_interaction_eval(const zm_holtrop_hull *p, const zm_water *water,
                                const zm_resistance_prop *prop, double speed_mps,
                                zm_interaction *out, zm_warnings *warn, zm_error *err)
{
    (void)warn;
    if (!p || !out || !prop)
        return zm_error_set(err, ZM_EINVAL,
                            "Holtrop interaction: no hull, propeller or output given");
    int rc = check_water(water, err);
    if (rc)
        return rc;
    if (!(speed_mps >= 0.0) || bad(speed_mps))
        return zm_error_set(err, ZM_EINVAL, "Holtrop interaction: speed_mps must be >= 0, got %g",
                            speed_mps);
    if (p->screws != 1 && p->screws != 2)
        return zm_error_set(err, ZM_EINVAL, "hull: screws must be 1 or 2, got %d", p->screws);
    const double D = prop->diameter_m;
    if (!(D > 0.0) || bad(D))
        return zm_error_set(err, ZM_EINVAL, "propeller: diameter_m must be positive, got %g", D);

    const double L = p->L, B = p->B, T = p->T, TA = p->TA, cp = p->cp, cb = p->cb;
    const double lcb = p->lcb, cst = p->cstern;
    /* C_V = (1+k) C_F + C_A with 1+k the form factor including appendages,
     * 1+k = 1+k1 + [(1+k2) - (1+k1)] S_APP/S_tot (HM82; H84 p. 274). C_F at V = 0
     * is taken at Rn = 1e5 (see ittc57). */
    const double cf = ittc57(speed_mps * L / water->nu_m2_s);
    const double k = p->form_factor + (p->k2 - p->form_factor) * p->sapp / (p->S + p->sapp);
    const double cv = k * cf + p->ca;
    const double sqbt = sqrt(B * T);

    if (p->screws == 2) {
        /* Twin screw, HM82; H84 revised only the single-screw formulas and keeps
         * these for twin-screw ships (as the EPA ShipPowerModel notes say). */
        double pd = prop->pitch_ratio;
        if (!(pd > 0.0) || bad(pd))
            return zm_error_set(err, ZM_EINVAL,
                                "propeller: pitch_ratio must be positive for the twin-screw "
                                "eta_R, got %g",
                                pd);
        out->wake = 0.3095 * cb + 10.0 * cv * cb - 0.23 * D / sqbt;
        out->thrust_deduction = 0.325 * cb - 0.1885 * D / sqbt;
        out->eta_r = 0.9737 + 0.111 * (cp - 0.0225 * lcb) - 0.06325 * pd;
    } else {
        double ae = prop->area_ratio;
        if (!(ae > 0.0) || bad(ae))
            return zm_error_set(err, ZM_EINVAL, "propeller: area_ratio must be positive, got %g",
                                ae);
        /* Single screw, HM82 (c8, c9, c11, C_P1 shared with H84). */
        double bt = B / TA;
        double c8 = bt < 5.0 ? B * p->S / (L * D * TA)
                             : p->S * (7.0 * bt - 25.0) / (L * D * (bt - 3.0));
        double c9 = c8 < 28.0 ? c8 : 32.0 - 16.0 / (c8 - 24.0);
        double td = TA / D;
        double c11 = td < 2.0 ? td : 0.0833333 * td * td * td + 1.33333;
        double cp1 = 1.45 * cp - 0.315 - 0.0225 * lcb;
        if (!(cp1 < 1.0))
            return zm_error_set(err, ZM_ERANGE,
                                "C_P1 = 1.45 C_P - 0.315 - 0.0225 lcb = %.4f: the Holtrop wake "
                                "formula needs C_P1 < 1",
                                cp1);
        if (p->method == ZM_RES_HOLTROP1982) {
            /* HM82, single screw. */
            out->wake = c9 * cv * L / TA * (0.0661875 + 1.21756 * c11 * cv / (1.0 - cp1)) +
                        0.24558 * sqrt(B / (L * (1.0 - cp1))) - 0.09726 / (0.95 - cp) +
                        0.11434 / (0.95 - cb) + 0.75 * cst * cv + 0.002 * cst;
            /* HM82, c10 = B/L for L/B > 5.2. */
            double c10 = L / B > 5.2 ? B / L : 0.25 - 0.003328402 / (B / L - 0.134615385);
            out->thrust_deduction = 0.001979 * L / (B - B * cp1) + 1.0585 * c10 - 0.00524 -
                                    0.1418 * D * D / (B * T) + 0.0015 * cst;
        } else {
            /* H84, single screw with conventional stern. */
            double c19 = cp < 0.7 ? 0.12997 / (0.95 - cb) - 0.11056 / (0.95 - cp)
                                  : 0.18567 / (1.3571 - p->cm) - 0.71276 + 0.38648 * cp;
            double c20 = 1.0 + 0.015 * cst;
            out->wake =
                c9 * c20 * cv * L / TA * (0.050776 + 0.93405 * c11 * cv / (1.0 - cp1)) +
                0.27915 * c20 * sqrt(B / (L * (1.0 - cp1))) + c19 * c20;
            double a = 1.0 - cp + 0.0225 * lcb;
            out->thrust_deduction = 0.25014 * pow(B / L, 0.28956) * pow(sqbt / D, 0.2624) /
                                        pow(a, 0.01762) +
                                    0.0015 * cst;
        }
        /* HM82 single screw (unchanged in H84). */
        out->eta_r = 0.9922 - 0.05908 * ae + 0.07424 * (cp - 0.0225 * lcb);
    }
    if (!(out->wake < 1.0) || !(out->thrust_deduction < 1.0) || !(out->eta_r > 0.0))
        return zm_error_set(err, ZM_ERANGE,
                            "%s: propulsion factors w %.3g, t %.3g, eta_R %.3g outside (w, t < "
                            "1, eta_R > 0) for this hull and propeller",
                            mname(p->method), out->wake, out->thrust_deduction, out->eta_r);
    return ZM_OK;
}

int zm_holtrop_interaction(const zm_hull *h, zm_resistance_method method, const zm_water *water,
                           const zm_resistance_prop *prop, double speed_mps, zm_interaction *out,
                           zm_warnings *warn, zm_error *err)
{
    /* A measured resistance curve still takes its interaction factors from Holtrop 1984. */
    if (method == ZM_RES_TABLE)
        method = ZM_RES_HOLTROP1984;
    zm_holtrop_hull p;
    int rc = zm_holtrop_prepare(h, method, &p, warn, err);
    if (rc)
        return rc;
    return zm_holtrop_interaction_eval(&p, water, prop, speed_mps, out, warn, err);
}
