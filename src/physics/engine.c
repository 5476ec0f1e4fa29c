/* Main engine: the MAN B&W two-stroke load diagram (continuous and overload
 * ranges), the SFOC-load curve of the IMO Third GHG Study / Jalkanen et al.
 * (2012) or a tabulated one, fuel rate, and the inverses the engine modes need.
 * SPDX-License-Identifier: MIT */
#include "zermelo/engine.h"

#include <gsl/gsl_poly.h>
#include <math.h>

/* 1 g/kWh in kg/J, for messages only (SI inside). */
#define G_KWH 2.7777777777777777e-10

/* Jalkanen et al. (2012), eq. for SFOC(L); IMO Third GHG Study 2014 eq. 10;
 * Fourth GHG Study 2020 Annex B.2: SFOC = SFOC_base (A L^2 + B L + C).
 * Checked against the EPA ShipPowerModel calcLoadBSFC examples (US EPA
 * ShipPowerModel R package documentation, 2022) and several independent
 * implementations using the same constants. */
static const double SFOC_A = 0.455, SFOC_B = -0.710, SFOC_C = 1.280;

/* Load-diagram defaults (engine.h; MAN B&W project guides 2.04: line 3 105 %,
 * line 9 107 %, overload ceiling 110 % SMCR). The corner of lines 4/5 is not
 * printed in the guides: 0.95 is an assumption [VERIFY]. */
#define DEF_MAX_REV 1.05
#define DEF_OVERLOAD_REV 1.07
#define DEF_OVERLOAD_POWER 1.10
#define DEF_TORQUE_CORNER 0.95

/* Relative tolerance of the limit lines: points on a line (solver results)
 * count as inside. */
#define CHECK_TOL 1e-9

static double or_default(double v, double def) { return v > 0 ? v : def; }

static double rev_max_frac(const zm_engine *e, int overload)
{
    return overload ? or_default(e->overload_rev_frac, DEF_OVERLOAD_REV)
                    : or_default(e->max_rev_frac, DEF_MAX_REV);
}

static double power_ceiling_frac(const zm_engine *e)
{
    return or_default(e->overload_power_frac, DEF_OVERLOAD_POWER);
}

static double gear(const zm_engine *e) { return or_default(e->gear_ratio, 1.0); }

static int usable(const zm_engine *e)
{
    return e && e->mcr_power_w > 0 && isfinite(e->mcr_power_w) && e->mcr_rev_s > 0 &&
           isfinite(e->mcr_rev_s);
}

void zm_engine_init(zm_engine *e, double mcr_power_w, double mcr_rev_s, double sfoc_base_kg_j)
{
    if (!e)
        return;
    e->mcr_power_w = mcr_power_w;
    e->mcr_rev_s = mcr_rev_s;
    e->gear_ratio = 1.0;
    e->shaft_efficiency = 0.99; /* eta_S 0.98-0.99: a typical direct-drive shaft line */
    e->service_power_frac = 0.85; /* CSR typically 85-90 % SMCR (MAN B&W load diagram) */
    e->max_rev_frac = DEF_MAX_REV;
    e->overload_rev_frac = DEF_OVERLOAD_REV;
    e->overload_power_frac = DEF_OVERLOAD_POWER;
    e->sfoc_base_kg_j = sfoc_base_kg_j;
    e->sfoc = NULL;
    e->co2_per_fuel = 3.114; /* IMO C_F of HFO */
    e->torque_corner_rev_frac = DEF_TORQUE_CORNER;
    e->overload_mep_frac = DEF_OVERLOAD_POWER;
    e->min_rev_frac = 0;
}

int zm_engine_validate(const zm_engine *e, zm_error *err)
{
    if (!e)
        return zm_error_set(err, ZM_EINVAL, "engine: none given");
    if (!(e->mcr_power_w > 0) || !isfinite(e->mcr_power_w))
        return zm_error_set(err, ZM_EINVAL, "engine: MCR power must be positive, got %g W",
                            e->mcr_power_w);
    if (!(e->mcr_rev_s > 0) || !isfinite(e->mcr_rev_s))
        return zm_error_set(err, ZM_EINVAL, "engine: MCR revolutions must be positive, got %g rpm",
                            e->mcr_rev_s * 60);
    if (!(e->gear_ratio > 0) || !isfinite(e->gear_ratio))
        return zm_error_set(err, ZM_EINVAL, "engine: gear ratio must be positive, got %g",
                            e->gear_ratio);
    if (!(e->shaft_efficiency > 0 && e->shaft_efficiency <= 1))
        return zm_error_set(err, ZM_EINVAL, "engine: shaft efficiency must lie in (0, 1], got %g",
                            e->shaft_efficiency);
    /* Fractions: 0 = default; otherwise in the order the diagram needs. */
    double r3 = rev_max_frac(e, 0), r9 = rev_max_frac(e, 1), p8 = power_ceiling_frac(e);
    double r45 = or_default(e->torque_corner_rev_frac, DEF_TORQUE_CORNER);
    double m8 = or_default(e->overload_mep_frac, p8);
    if (isnan(e->max_rev_frac) || isnan(e->overload_rev_frac) || isnan(e->overload_power_frac) ||
        isnan(e->torque_corner_rev_frac) || isnan(e->overload_mep_frac) || isnan(e->min_rev_frac))
        return zm_error_set(err, ZM_EINVAL, "engine: a load-diagram fraction is NaN");
    if (e->max_rev_frac < 0 || e->overload_rev_frac < 0 || e->overload_power_frac < 0 ||
        e->torque_corner_rev_frac < 0 || e->overload_mep_frac < 0)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: load-diagram fractions must be positive (0 = default)");
    if (r3 < 1 || r3 > 1.3)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: max. continuous speed fraction (line 3) must lie in "
                            "[1, 1.3], got %g", r3);
    if (r9 < r3 || r9 > 1.3)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: overload speed fraction (line 9) must lie in [%g, 1.3], got %g",
                            r3, r9);
    if (p8 < 1 || p8 > 1.5)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: overload power fraction (line 8) must lie in [1, 1.5], got %g",
                            p8);
    if (r45 > 1)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: torque corner speed fraction (lines 4/5) must lie in (0, 1], "
                            "got %g", r45);
    if (m8 < 1)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: overload mep fraction (line 8) must be >= 1, got %g", m8);
    if (e->min_rev_frac < 0 || e->min_rev_frac >= 1)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: minimum speed fraction must lie in [0, 1), got %g",
                            e->min_rev_frac);
    if (isnan(e->service_power_frac) || e->service_power_frac < 0 || e->service_power_frac > p8)
        return zm_error_set(err, ZM_EINVAL,
                            "engine: service power fraction must lie in [0, %g], got %g", p8,
                            e->service_power_frac);
    if (e->sfoc) {
        const zm_table *t = e->sfoc;
        if (t->cols < 2 || t->rows < 1 || !t->data)
            return zm_error_set(err, ZM_EINVAL,
                                "engine: SFOC table %s needs columns load_frac, sfoc_kg_j", t->source);
        for (int i = 0; i < t->rows; i++)
            if (!(zm_table_at(t, i, 1) > 0))
                return zm_error_set(err, ZM_EINVAL,
                                    "engine: SFOC table %s row %d: SFOC must be positive, got "
                                    "%g g/kWh", t->source, i + 1, zm_table_at(t, i, 1) / G_KWH);
    } else if (!(e->sfoc_base_kg_j > 0) || !isfinite(e->sfoc_base_kg_j)) {
        return zm_error_set(err, ZM_EINVAL, "engine: SFOC_base must be positive, got %g g/kWh",
                            e->sfoc_base_kg_j / G_KWH);
    }
    return ZM_OK;
}

double zm_engine_propeller_rev(const zm_engine *e, double engine_rev_s)
{
    return engine_rev_s / gear(e);
}

double zm_engine_engine_rev(const zm_engine *e, double propeller_rev_s)
{
    return propeller_rev_s * gear(e);
}

double zm_engine_propeller_law_power(const zm_engine *e, double engine_rev_s)
{
    if (!usable(e))
        return 0;
    /* MAN B&W 2.04, line 1: P = c n^i with i = 3, through A. */
    double x = engine_rev_s / e->mcr_rev_s;
    return e->mcr_power_w * x * x * x;
}

/* Power limit as a fraction of P_A at speed fraction x, 0 <= x <= max. */
static double limit_frac(const zm_engine *e, double x, int overload, zm_engine_limit *limit)
{
    double r45 = or_default(e->torque_corner_rev_frac, DEF_TORQUE_CORNER);
    double line4 = x * x / r45; /* i = 2 through the corner (r45, r45) */
    double torque, ceiling;
    if (overload) {
        double p8 = power_ceiling_frac(e);
        double m8 = or_default(e->overload_mep_frac, p8);
        torque = fmin(line4, m8 * x); /* lines 4 and 8 (i = 1 part) */
        ceiling = p8;                 /* line 8, 110 % ceiling */
    } else {
        torque = fmin(line4, x); /* lines 4 and 5 */
        ceiling = 1.0;           /* line 7 */
    }
    if (torque < ceiling) {
        *limit = ZM_LIMIT_TORQUE;
        return torque;
    }
    *limit = ZM_LIMIT_POWER;
    return ceiling;
}

double zm_engine_max_power(const zm_engine *e, double engine_rev_s, int overload,
                           zm_engine_limit *limit)
{
    zm_engine_limit dummy;
    if (!limit)
        limit = &dummy;
    if (!usable(e)) {
        *limit = ZM_LIMIT_POWER;
        return 0;
    }
    double x = engine_rev_s / e->mcr_rev_s;
    /* same 1e-9 tolerance as zm_engine_check: revolutions set to the maximum
     * (and rounded on the way through the gear) still count as inside */
    if (isnan(x) || x > rev_max_frac(e, overload) * (1 + CHECK_TOL)) {
        *limit = ZM_LIMIT_REVS;
        return 0;
    }
    if (x < 0 || x < e->min_rev_frac * (1 - CHECK_TOL)) {
        *limit = ZM_LIMIT_REVS_MIN;
        return 0;
    }
    return e->mcr_power_w * limit_frac(e, x, overload, limit);
}

double zm_engine_max_rev(const zm_engine *e, int overload)
{
    if (!usable(e))
        return 0;
    return rev_max_frac(e, overload) * e->mcr_rev_s;
}

zm_engine_limit zm_engine_check(const zm_engine *e, double engine_rev_s, double power_w,
                                int overload)
{
    const double tol = CHECK_TOL;
    if (!usable(e))
        return ZM_LIMIT_POWER;
    double x = engine_rev_s / e->mcr_rev_s;
    if (isnan(x) || x > rev_max_frac(e, overload) * (1 + tol))
        return ZM_LIMIT_REVS;
    if (x < 0 || x < e->min_rev_frac * (1 - tol))
        return ZM_LIMIT_REVS_MIN;
    if (isnan(power_w))
        return ZM_LIMIT_POWER;
    zm_engine_limit lim;
    double pmax = limit_frac(e, fmax(x, 0), overload, &lim);
    if (power_w / e->mcr_power_w > pmax * (1 + tol) + tol)
        return lim;
    return ZM_LIMIT_NONE;
}

const char *zm_engine_limit_name(zm_engine_limit limit)
{
    switch (limit) {
    case ZM_LIMIT_NONE: return "none";
    case ZM_LIMIT_POWER: return "power";
    case ZM_LIMIT_TORQUE: return "torque";
    case ZM_LIMIT_REVS: return "rpm";
    case ZM_LIMIT_REVS_MIN: return "rpm-min";
    }
    return "unknown";
}

double zm_engine_sfoc(const zm_engine *e, double power_w)
{
    if (!usable(e) || isnan(power_w))
        return NAN;
    double L = fmax(power_w, 0) / e->mcr_power_w;
    if (e->sfoc)
        return zm_table_eval(e->sfoc, 1, L, NULL);
    return e->sfoc_base_kg_j * ((SFOC_A * L + SFOC_B) * L + SFOC_C);
}

double zm_engine_fuel_rate(const zm_engine *e, double power_w)
{
    if (!usable(e) || isnan(power_w))
        return NAN;
    if (power_w <= 0)
        return 0;
    return zm_engine_sfoc(e, power_w) * power_w;
}

int zm_engine_power_for_fuel_rate(const zm_engine *e, double fuel_kg_s, double *power_w,
                                  zm_error *err)
{
    int rc = zm_engine_validate(e, err);
    if (rc)
        return rc;
    if (!power_w)
        return zm_error_set(err, ZM_EINVAL, "engine: no output for the power");
    if (!(fuel_kg_s >= 0) || !isfinite(fuel_kg_s))
        return zm_error_set(err, ZM_EINVAL, "engine: fuel rate must be >= 0, got %g kg/h",
                            fuel_kg_s * 3600);
    double pmax = power_ceiling_frac(e) * e->mcr_power_w;
    double fuel_max = zm_engine_fuel_rate(e, pmax);
    if (fuel_kg_s > fuel_max * (1 + 1e-12))
        return zm_error_set(err, ZM_ERANGE,
                            "engine: fuel rate %.1f kg/h beyond %.1f kg/h at the overload "
                            "ceiling (%.0f %% MCR)",
                            fuel_kg_s * 3600, fuel_max * 3600, 100 * power_ceiling_frac(e));
    if (fuel_kg_s == 0) {
        *power_w = 0;
        return ZM_OK;
    }
    double P;
    if (!e->sfoc) {
        /* F = SFOC_base MCR (A L^3 + B L^2 + C L): monotonic in L since
         * 3A L^2 + 2B L + C has no real root (4B^2 < 12AC), so exactly one
         * real root; closed form (gsl_poly_solve_cubic), one Newton polish. */
        double q = fuel_kg_s / (e->sfoc_base_kg_j * e->mcr_power_w);
        double r[3];
        int nr = gsl_poly_solve_cubic(SFOC_B / SFOC_A, SFOC_C / SFOC_A, -q / SFOC_A, &r[0], &r[1],
                                      &r[2]);
        double L = r[0], best = INFINITY;
        for (int i = 0; i < nr; i++) { /* nr is 1; keep the best root if not */
            double res = fabs(((SFOC_A * r[i] + SFOC_B) * r[i] + SFOC_C) * r[i] - q);
            if (res < best)
                best = res, L = r[i];
        }
        double f = ((SFOC_A * L + SFOC_B) * L + SFOC_C) * L - q;
        double df = (3 * SFOC_A * L + 2 * SFOC_B) * L + SFOC_C;
        L -= f / df;
        P = L * e->mcr_power_w;
    } else {
        /* Table: bisection on [0, ceiling]; the fuel rate is continuous and,
         * for any physical table, increasing. */
        double lo = 0, hi = pmax;
        for (int i = 0; i < 200 && hi - lo > 1e-13 * pmax; i++) {
            double mid = 0.5 * (lo + hi);
            if (zm_engine_fuel_rate(e, mid) < fuel_kg_s)
                lo = mid;
            else
                hi = mid;
        }
        P = 0.5 * (lo + hi);
    }
    *power_w = fmin(fmax(P, 0), pmax);
    return ZM_OK;
}

int zm_engine_power_for_sfoc(const zm_engine *e, double sfoc_kg_j, double *power_w,
                             zm_error *err)
{
    int rc = zm_engine_validate(e, err);
    if (rc)
        return rc;
    if (!power_w)
        return zm_error_set(err, ZM_EINVAL, "engine: no output for the power");
    if (!(sfoc_kg_j > 0) || !isfinite(sfoc_kg_j))
        return zm_error_set(err, ZM_EINVAL, "engine: SFOC must be positive, got %g g/kWh",
                            sfoc_kg_j / G_KWH);
    double p8 = power_ceiling_frac(e), L;
    if (!e->sfoc) {
        /* A L^2 + B L + (C - s/SFOC_base) = 0, larger root (high-load branch). */
        double c = SFOC_C - sfoc_kg_j / e->sfoc_base_kg_j;
        double disc = SFOC_B * SFOC_B - 4 * SFOC_A * c;
        if (disc < 0)
            return zm_error_set(err, ZM_ERANGE,
                                "engine: SFOC %.2f g/kWh below the curve's minimum %.2f g/kWh",
                                sfoc_kg_j / G_KWH,
                                e->sfoc_base_kg_j * (SFOC_C - SFOC_B * SFOC_B / (4 * SFOC_A)) /
                                    G_KWH);
        L = (-SFOC_B + sqrt(disc)) / (2 * SFOC_A);
    } else {
        /* Piecewise linear: invert the first segment after the smallest
         * tabulated SFOC that contains the value. */
        const zm_table *t = e->sfoc;
        int imin = 0;
        for (int i = 1; i < t->rows; i++)
            if (zm_table_at(t, i, 1) <= zm_table_at(t, imin, 1))
                imin = i;
        double smin = zm_table_at(t, imin, 1);
        if (sfoc_kg_j < smin)
            return zm_error_set(err, ZM_ERANGE,
                                "engine: SFOC %.2f g/kWh below the minimum %.2f g/kWh of table %s",
                                sfoc_kg_j / G_KWH, smin / G_KWH, t->source);
        L = NAN;
        if (sfoc_kg_j == smin)
            L = zm_table_at(t, imin, 0);
        for (int i = imin; isnan(L) && i + 1 < t->rows; i++) {
            double s0 = zm_table_at(t, i, 1), s1 = zm_table_at(t, i + 1, 1);
            double l0 = zm_table_at(t, i, 0), l1 = zm_table_at(t, i + 1, 0);
            if ((sfoc_kg_j - s0) * (sfoc_kg_j - s1) <= 0)
                L = s1 == s0 ? l0 : l0 + (sfoc_kg_j - s0) * (l1 - l0) / (s1 - s0);
        }
        if (isnan(L))
            return zm_error_set(err, ZM_ERANGE,
                                "engine: no load above the SFOC minimum of table %s has "
                                "%.2f g/kWh",
                                t->source, sfoc_kg_j / G_KWH);
    }
    if (L > p8 * (1 + 1e-12))
        return zm_error_set(err, ZM_ERANGE,
                            "engine: SFOC %.2f g/kWh needs %.1f %% MCR, beyond the overload "
                            "ceiling %.0f %%",
                            sfoc_kg_j / G_KWH, 100 * L, 100 * p8);
    *power_w = fmin(L, p8) * e->mcr_power_w;
    return ZM_OK;
}
