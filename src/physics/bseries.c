/* Wageningen B-series open-water characteristics: the K_T/K_Q regression
 * polynomials of Oosterveld & van Oossanen (1975) with their Reynolds-number
 * correction, the blade Reynolds number, and measured K_T/K_Q tables.
 * SPDX-License-Identifier: MIT */
#include "zermelo/propeller.h"

#include <gsl/gsl_math.h> /* M_PI */
#include <math.h>

/* One polynomial term C J^s (P/D)^t (A_E/A_0)^u Z^v. */
typedef struct term {
    double c;
    unsigned char s, t, u, v;
} term;

/* Oosterveld & van Oossanen (1975), Table 1 (Rn = 2e6), as tabulated by
 * Bernitsas, Ray & Kinley (1981, UMich NAME report 237). Verified term by
 * term (coefficient and all four exponents)
 * against two independent public transcriptions (a Python OpenWaterCurve
 * class and the Modelica ShipSIM WageningenB_Kt_Kq function): identical, and
 * the sums reproduce Kuiper's (1992) printed K_T, 10 K_Q to all 6 digits
 * (tests/test_propeller.c). */
static const term kt_terms[39] = {
    {0.00880496, 0, 0, 0, 0},   {-0.204554, 1, 0, 0, 0},    {0.166351, 0, 1, 0, 0},
    {0.158114, 0, 2, 0, 0},     {-0.147581, 2, 0, 1, 0},    {-0.481497, 1, 1, 1, 0},
    {0.415437, 0, 2, 1, 0},     {0.0144043, 0, 0, 0, 1},    {-0.0530054, 2, 0, 0, 1},
    {0.0143481, 0, 1, 0, 1},    {0.0606826, 1, 1, 0, 1},    {-0.0125894, 0, 0, 1, 1},
    {0.0109689, 1, 0, 1, 1},    {-0.133698, 0, 3, 0, 0},    {0.00638407, 0, 6, 0, 0},
    {-0.00132718, 2, 6, 0, 0},  {0.168496, 3, 0, 1, 0},     {-0.0507214, 0, 0, 2, 0},
    {0.0854559, 2, 0, 2, 0},    {-0.0504475, 3, 0, 2, 0},   {0.010465, 1, 6, 2, 0},
    {-0.00648272, 2, 6, 2, 0},  {-0.00841728, 0, 3, 0, 1},  {0.0168424, 1, 3, 0, 1},
    {-0.00102296, 3, 3, 0, 1},  {-0.0317791, 0, 3, 1, 1},   {0.018604, 1, 0, 2, 1},
    {-0.00410798, 0, 2, 2, 1},  {-0.000606848, 0, 0, 0, 2}, {-0.0049819, 1, 0, 0, 2},
    {0.0025983, 2, 0, 0, 2},    {-0.000560528, 3, 0, 0, 2}, {-0.00163652, 1, 2, 0, 2},
    {-0.000328787, 1, 6, 0, 2}, {0.000116502, 2, 6, 0, 2},  {0.000690904, 0, 0, 1, 2},
    {0.00421749, 0, 3, 1, 2},   {5.65229e-05, 3, 6, 1, 2},  {-0.00146564, 0, 3, 2, 2},
};

static const term kq_terms[47] = {
    {0.00379368, 0, 0, 0, 0},   {0.00886523, 2, 0, 0, 0},   {-0.032241, 1, 1, 0, 0},
    {0.00344778, 0, 2, 0, 0},   {-0.0408811, 0, 1, 1, 0},   {-0.108009, 1, 1, 1, 0},
    {-0.0885381, 2, 1, 1, 0},   {0.188561, 0, 2, 1, 0},     {-0.00370871, 1, 0, 0, 1},
    {0.00513696, 0, 1, 0, 1},   {0.0209449, 1, 1, 0, 1},    {0.00474319, 2, 1, 0, 1},
    {-0.00723408, 2, 0, 1, 1},  {0.00438388, 1, 1, 1, 1},   {-0.0269403, 0, 2, 1, 1},
    {0.0558082, 3, 0, 1, 0},    {0.0161886, 0, 3, 1, 0},    {0.00318086, 1, 3, 1, 0},
    {0.015896, 0, 0, 2, 0},     {0.0471729, 1, 0, 2, 0},    {0.0196283, 3, 0, 2, 0},
    {-0.0502782, 0, 1, 2, 0},   {-0.030055, 3, 1, 2, 0},    {0.0417122, 2, 2, 2, 0},
    {-0.0397722, 0, 3, 2, 0},   {-0.00350024, 0, 6, 2, 0},  {-0.0106854, 3, 0, 0, 1},
    {0.00110903, 3, 3, 0, 1},   {-0.000313912, 0, 6, 0, 1}, {0.0035985, 3, 0, 1, 1},
    {-0.00142121, 0, 6, 1, 1},  {-0.00383637, 1, 0, 2, 1},  {0.0126803, 0, 2, 2, 1},
    {-0.00318278, 2, 3, 2, 1},  {0.00334268, 0, 6, 2, 1},   {-0.00183491, 1, 1, 0, 2},
    {0.000112451, 3, 2, 0, 2},  {-2.97228e-05, 3, 6, 0, 2}, {0.000269551, 1, 0, 1, 2},
    {0.00083265, 2, 0, 1, 2},   {0.00155334, 0, 2, 1, 2},   {0.000302683, 0, 6, 1, 2},
    {-0.0001843, 0, 0, 2, 2},   {-0.000425399, 0, 3, 2, 2}, {8.69243e-05, 3, 3, 2, 2},
    {-0.0004659, 0, 6, 2, 2},   {5.54194e-05, 1, 6, 2, 2},
};

/* Powers by multiplication: the polynomial is evaluated for every solver
 * iteration, so no pow() in the loop. */
typedef struct powers {
    double j[4], p[7], a[3], z[3];
} powers;

static void fill_powers(powers *w, double J, double PD, double A, double Z)
{
    w->j[0] = 1, w->j[1] = J, w->j[2] = J * J, w->j[3] = J * J * J;
    w->p[0] = 1;
    for (int i = 1; i < 7; i++)
        w->p[i] = w->p[i - 1] * PD;
    w->a[0] = 1, w->a[1] = A, w->a[2] = A * A;
    w->z[0] = 1, w->z[1] = Z, w->z[2] = Z * Z;
}

static double poly(const term *tt, int n, const powers *w)
{
    double sum = 0;
    for (int i = 0; i < n; i++)
        sum += tt[i].c * w->j[tt[i].s] * w->p[tt[i].t] * w->a[tt[i].u] * w->z[tt[i].v];
    return sum;
}

/* Reynolds correction of Oosterveld & van Oossanen (1975), applied for
 * Rn > 2e6, with x = log10(Rn) - 0.301 of the REAL Rn (so x = 6 at Rn = 2e6,
 * where both corrections nearly vanish; docs/methods.md, B-series).
 * Verified against independent transcriptions (two MATLAB/Octave propeller
 * codes, a Python term table, a C++ one): all agree on every term. Pitfalls
 * of published transcriptions avoided: log10 not ln, not log10(Rn/1e6); A^2 (not A) in
 * the last two dK_Q terms; x (not x^2) in the last dK_T term. */
static void reynolds_correction(double J, double PD, double A, double Z, double Rn, double *dkt,
                                double *dkq)
{
    double x = log10(Rn) - 0.301, x2 = x * x;
    double J2 = J * J, PD2 = PD * PD, PD3 = PD2 * PD, PD6 = PD3 * PD3, A2 = A * A;
    *dkt = 0.000353485 - 0.00333758 * A * J2 - 0.00478125 * A * PD * J
           + 0.000257792 * x2 * A * J2 + 0.0000643192 * x * PD6 * J2
           - 0.0000110636 * x2 * PD6 * J2 - 0.0000276305 * x2 * Z * A * J2
           + 0.0000954 * x * Z * A * PD * J + 0.0000032049 * x * Z * Z * A * PD3 * J;
    *dkq = -0.000591412 + 0.00696898 * PD - 0.0000666654 * Z * PD6 + 0.0160818 * A2
           - 0.000938091 * x * PD - 0.00059593 * x * PD2 + 0.0000782099 * x2 * PD2
           + 0.0000052199 * x * Z * A * J2 - 0.00000088528 * x2 * Z * A * PD * J
           + 0.0000230171 * x * Z * PD6 - 0.00000184341 * x2 * Z * PD6 - 0.00400252 * x * A2
           + 0.000220915 * x2 * A2;
}

/* eta0 = J K_T / (2 pi K_Q); 0 where it is undefined (J = 0, K_Q <= 0). */
static double efficiency(double J, double kt, double kq)
{
    return (J != 0 && kq > 0) ? J * kt / (2 * M_PI * kq) : 0;
}

int zm_bseries(int blades, double area_ratio, double pitch_ratio, double J, double reynolds,
               zm_open_water *out, zm_warnings *warn, zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "B-series: no output given");
    if (blades < 1)
        return zm_error_set(err, ZM_EINVAL, "B-series: number of blades Z must be >= 1, got %d",
                            blades);
    if (!isfinite(area_ratio) || area_ratio <= 0)
        return zm_error_set(err, ZM_EINVAL,
                            "B-series: blade area ratio A_E/A_0 must be positive, got %g",
                            area_ratio);
    if (!isfinite(pitch_ratio) || pitch_ratio <= 0)
        return zm_error_set(err, ZM_EINVAL, "B-series: pitch ratio P/D must be positive, got %g",
                            pitch_ratio);
    if (!isfinite(J))
        return zm_error_set(err, ZM_EINVAL, "B-series: advance ratio J must be finite, got %g",
                            J);
    if (isnan(reynolds) || reynolds < 0)
        return zm_error_set(err, ZM_EINVAL,
                            "B-series: Reynolds number must be >= 0 (0 = none), got %g",
                            reynolds);

    /* Range of the series (Oosterveld & van Oossanen 1975; Bernitsas et al.
     * 1981): outside it the regression is extrapolated. */
    if (blades < 2 || blades > 7)
        zm_warn(warn, "B-series: Z = %d outside the series range 2-7", blades);
    if (area_ratio < 0.30 || area_ratio > 1.05)
        zm_warn(warn, "B-series: A_E/A_0 = %.3f outside the series range 0.30-1.05", area_ratio);
    if (pitch_ratio < 0.5 || pitch_ratio > 1.4)
        zm_warn(warn, "B-series: P/D = %.3f outside the series range 0.5-1.4", pitch_ratio);
    /* No value in the text: warnings are stored once per distinct text, and
     * a solve visits many J. */
    if (J < 0)
        zm_warn(warn, "B-series: negative advance ratio J, polynomials extrapolated");

    double Z = (double)blades;
    powers w;
    fill_powers(&w, J, pitch_ratio, area_ratio, Z);
    double kt = poly(kt_terms, 39, &w);
    double kq = poly(kq_terms, 47, &w);
    if (reynolds > 2e6) {
        double dkt, dkq;
        reynolds_correction(J, pitch_ratio, area_ratio, Z, reynolds, &dkt, &dkq);
        kt += dkt;
        kq += dkq;
    }
    if (kt < 0)
        zm_warn(warn, "B-series: K_T < 0 (J beyond zero thrust), polynomials extrapolated");
    out->kt = kt;
    out->kq = kq;
    out->eta0 = efficiency(J, kt, kq);
    return ZM_OK;
}

double zm_propeller_reynolds(const zm_propeller *p, double va_mps, double n_rev_s, double nu_m2_s)
{
    if (!p || !(p->diameter_m > 0) || p->blades < 1 || !(p->area_ratio > 0) || !(nu_m2_s > 0) ||
        !isfinite(va_mps) || !isfinite(n_rev_s))
        return NAN;
    double D = p->diameter_m;
    /* Chord at 0.75 R of the B-series blade outline, c = 2.073 (A_E/A_0) D/Z,
     * and the section inflow speed there (Oosterveld & van Oossanen 1975;
     * Bernitsas et al. 1981 nomenclature). 2.073 is the B-series chord ratio
     * c Z/(D A_E/A_0) at r/R = 0.75: quadratic interpolation of the outline
     * table (Kuiper 1992, Z >= 4: 2.187, 2.144, 1.970 at r/R = 0.6, 0.7, 0.8)
     * gives 2.0734 there and 2.144 at 0.7 R, so the constant belongs with the
     * 0.75 R velocity, as in the public implementations checked. */
    double c = 2.073 * p->area_ratio * D / (double)p->blades;
    double ut = 0.75 * M_PI * n_rev_s * D;
    return c * sqrt(va_mps * va_mps + ut * ut) / nu_m2_s;
}

int zm_propeller_open_water(const zm_propeller *p, double J, double va_mps, double n_rev_s,
                            double nu_m2_s, zm_open_water *out, zm_warnings *warn, zm_error *err)
{
    if (!p || !out)
        return zm_error_set(err, ZM_EINVAL, "propeller: no propeller or output given");
    if (!isfinite(J))
        return zm_error_set(err, ZM_EINVAL, "propeller: advance ratio J must be finite, got %g",
                            J);
    if (p->kt_kq) {
        const zm_table *t = p->kt_kq;
        if (t->cols < 3 || t->rows < 1 || !t->data)
            return zm_error_set(err, ZM_EINVAL,
                                "propeller: K_T/K_Q table %s needs columns J, KT, KQ and a row",
                                t->source);
        int out1 = 0, out2 = 0;
        double kt = zm_table_eval(t, 1, J, &out1);
        double kq = zm_table_eval(t, 2, J, &out2);
        if (out1 || out2)
            zm_warn(warn, "propeller: J outside the K_T/K_Q table %s (%g-%g), end values held",
                    t->source, zm_table_at(t, 0, 0), zm_table_at(t, t->rows - 1, 0));
        out->kt = kt;
        out->kq = kq;
        out->eta0 = efficiency(J, kt, kq);
        return ZM_OK;
    }
    if (!(p->diameter_m > 0))
        return zm_error_set(err, ZM_EINVAL, "propeller: diameter_m must be positive, got %g",
                            p->diameter_m);
    if (p->blades < 1)
        return zm_error_set(err, ZM_EINVAL, "propeller: number of blades Z must be >= 1, got %d",
                            p->blades);
    if (!(nu_m2_s > 0))
        return zm_error_set(err, ZM_EINVAL,
                            "propeller: kinematic viscosity nu must be positive, got %g", nu_m2_s);
    if (!isfinite(va_mps) || !isfinite(n_rev_s))
        return zm_error_set(err, ZM_EINVAL,
                            "propeller: advance speed and revolutions must be finite (%g, %g)",
                            va_mps, n_rev_s);
    double Rn = zm_propeller_reynolds(p, va_mps, n_rev_s, nu_m2_s);
    if (isnan(Rn)) /* only if A_E/A_0 is impossible; zm_bseries names it */
        Rn = 0;
    return zm_bseries(p->blades, p->area_ratio, p->pitch_ratio, J, Rn, out, warn, err);
}
