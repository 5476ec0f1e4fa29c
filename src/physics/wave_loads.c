/* Mean wave loads in irregular short-crested seas: added resistance, drift
 * side force and yaw moment integrated over the spectrum and the directional
 * spreading by fixed Gauss-Legendre rules, from the regular-wave methods
 * (stawave2.c, snnm.c, wave_drift.c). The hull checks they share are in
 * wave_hull.c, so that the methods never call back into this file.
 * SPDX-License-Identifier: MIT */
#include "zermelo/seastate.h"
#include "zermelo/waves.h"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h> /* M_PI */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>

/* ---------------------------------------------------- Gauss-Legendre --- */

enum { GL_MAX = 48 };
static double gl_x[GL_MAX + 1][GL_MAX], gl_w[GL_MAX + 1][GL_MAX];
static int gl_ok;
static pthread_once_t gl_once = PTHREAD_ONCE_INIT;

/* Nodes and weights on [-1, 1] for n = 1..GL_MAX, from GSL, once per
 * process (pthread_once: safe when several threads start together); the
 * GSL tables are freed at once, the static copies stay. */
static void gl_init(void)
{
    int ok = 1;
    for (int n = 1; n <= GL_MAX && ok; n++) {
        gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc((size_t)n);
        if (!t) {
            ok = 0;
            break;
        }
        for (int i = 0; i < n; i++)
            if (gsl_integration_glfixed_point(-1.0, 1.0, (size_t)i, &gl_x[n][i], &gl_w[n][i], t))
                ok = 0;
        gsl_integration_glfixed_table_free(t);
    }
    gl_ok = ok;
}

/* Appends the n-point rule on [a, b] to x/w at *m. */
static void gl_append(double a, double b, int n, double *x, double *w, int *m)
{
    double h = 0.5 * (b - a), c = 0.5 * (a + b);
    for (int i = 0; i < n; i++) {
        x[*m] = c + h * gl_x[n][i];
        w[*m] = h * gl_w[n][i];
        (*m)++;
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Rule on [a, b] split at the points inside (sorted here), nodes shared
 * in proportion to the pieces' lengths, at least nmin and at most GL_MAX
 * each, at most cap in all (the largest pieces give way). */
static void gl_pieces(double a, double b, double *pts, int npts, int ntot, int nmin, int cap,
                      double *x, double *w, int *m)
{
    enum { MAXCUT = 20 };
    double cut[MAXCUT];
    int nc = 0, n[MAXCUT];
    cut[nc++] = a;
    qsort(pts, (size_t)npts, sizeof *pts, cmp_double);
    for (int i = 0; i < npts && nc < MAXCUT - 1; i++)
        if (pts[i] > cut[nc - 1] + 1e-9 * (b - a) && pts[i] < b - 1e-9 * (b - a))
            cut[nc++] = pts[i];
    cut[nc++] = b;
    int tot = 0;
    for (int p = 0; p + 1 < nc; p++) {
        int k = (int)lround(ntot * (cut[p + 1] - cut[p]) / (b - a));
        n[p] = k < nmin ? nmin : k > GL_MAX ? GL_MAX : k;
        tot += n[p];
    }
    while (tot > cap) {
        int big = 0;
        for (int p = 1; p + 1 < nc; p++)
            if (n[p] > n[big])
                big = p;
        if (n[big] <= 1)
            break;
        n[big]--;
        tot--;
    }
    *m = 0;
    for (int p = 0; p + 1 < nc; p++)
        if (*m + n[p] <= cap)
            gl_append(cut[p], cut[p + 1], n[p], x, w, m);
}

/* ------------------------------------------------------- wave loads --- */

/* Node counts: 40 frequencies and 20 directions (at least 3 per piece of
 * the direction range), chosen by comparison with adaptive quadrature of
 * the pointwise functions (test_waves.c): over Hs, T1, heading, speed,
 * both spectra and both spreadings the loads agree to 4e-4 or better
 * (relative, or relative to the head-sea value where following-sea
 * components nearly cancel). About 20 us for SNNM with cos^2 spreading. */
enum { NW_TOT = 40, NW_MIN = 6, ND_TOT = 20, ND_MIN = 3, NW_BUF = 96, ND_BUF = 128, ND_CHUNK = 32 };

/* Share of the cos^2 spreading around mean direction m that falls into the
 * sector |theta| <= s (STAWAVE-2's +-45 deg of head), all directions wrapped. */
static double cos2_sector_weight(double m, double s)
{
    /* integral of (2/pi) cos^2 u du = (u + sin(2u)/2)/pi */
    double tot = 0.0;
    for (int k = -1; k <= 1; k++) {
        double lo = fmax(-s + 2.0 * M_PI * k, m - M_PI_2),
               hi = fmin(s + 2.0 * M_PI * k, m + M_PI_2);
        if (hi > lo)
            tot += ((hi - m) + 0.5 * sin(2.0 * (hi - m)) - (lo - m) - 0.5 * sin(2.0 * (lo - m))) /
                   M_PI;
    }
    return tot;
}

static void warn_stawave2_range(const zm_hull *h, double V, zm_warnings *warn)
{
    /* Validity of STAWAVE-2 (ITTC 7.5-04-01-01.2, 2014). */
    double L = h->lpp_m, B = h->beam_m, T = zm_hull_mean_draught(h);
    double cb = h->displacement_m3 / (L * B * T), fr = V / sqrt(ZM_G * L);
    if (L < 75 || L > 350)
        zm_warn(warn, "STAWAVE-2: Lpp = %.1f m outside its range 75-350 m", L);
    if (L / B < 4.0 || L / B > 9.0)
        zm_warn(warn, "STAWAVE-2: Lpp/B = %.2f outside its range 4.0-9.0", L / B);
    if (B / T < 2.2 || B / T > 5.5)
        zm_warn(warn, "STAWAVE-2: B/T = %.2f outside its range 2.2-5.5", B / T);
    if (cb < 0.5 || cb > 0.9)
        zm_warn(warn, "STAWAVE-2: C_B = %.3f outside its range 0.5-0.9", cb);
    if (fr < 0.1 || fr > 0.3)
        zm_warn(warn, "STAWAVE-2: Froude number %.2f outside its range 0.10-0.30", fr);
}

/* The sea's Hs and T1 are numbers within the physical range. */
static int check_sea(double hs_m, double t1_s, zm_error *err)
{
    if (isnan(hs_m))
        return zm_error_set(err, ZM_EINVAL, "wave loads: significant wave height Hs is NaN");
    if (hs_m < 0 || hs_m > ZM_HS_MAX_M)
        return zm_error_set(err, ZM_ERANGE,
                            "wave loads: significant wave height Hs = %g m outside 0-%g m", hs_m,
                            ZM_HS_MAX_M);
    if (isnan(t1_s))
        return zm_error_set(err, ZM_EINVAL, "wave loads: mean wave period T1 is NaN");
    if (t1_s < 0 || t1_s > ZM_T1_MAX_S)
        return zm_error_set(err, ZM_ERANGE, "wave loads: mean wave period T1 = %g s outside 0-%g s",
                            t1_s, ZM_T1_MAX_S);
    return ZM_OK;
}

/* The rest of a request with waves (Hs > 0): period, speed, direction,
 * water, the options' kinds and the hull. */
static int check_request(const zm_hull *h, const zm_water *water, const zm_wave_options *opt,
                         double speed_mps, double hs_m, double t1_s, double rel_from_rad,
                         zm_error *err)
{
    if (t1_s == 0)
        return zm_error_set(err, ZM_EINVAL,
                            "wave loads: mean wave period T1 = 0 s with Hs = %g m > 0", hs_m);
    if (!(speed_mps >= 0) || !isfinite(speed_mps))
        return zm_error_set(err, ZM_EINVAL,
                            "wave loads: speed through water must be finite and >= 0, got %g m/s",
                            speed_mps);
    if (!isfinite(rel_from_rad))
        return zm_error_set(err, ZM_EINVAL, "wave loads: relative wave direction is %g",
                            rel_from_rad);
    if (!(water->rho_kg_m3 > 0) || !isfinite(water->rho_kg_m3))
        return zm_error_set(err, ZM_EINVAL, "wave loads: water density must be positive, got %g",
                            water->rho_kg_m3);
    if (opt->spectrum != ZM_SPECTRUM_ITTC && opt->spectrum != ZM_SPECTRUM_JONSWAP)
        return zm_error_set(err, ZM_EINVAL, "wave loads: unknown spectrum kind %d",
                            (int)opt->spectrum);
    if (opt->spreading != ZM_SPREADING_COS2 && opt->spreading != ZM_SPREADING_NONE)
        return zm_error_set(err, ZM_EINVAL, "wave loads: unknown spreading kind %d",
                            (int)opt->spreading);
    if (opt->method != ZM_RAW_SNNM && opt->method != ZM_RAW_STAWAVE2)
        return zm_error_set(err, ZM_EINVAL, "wave loads: unknown added-resistance method %d",
                            (int)opt->method);
    return zm_wave_hull_check(h, err);
}

/* Frequencies. In tau = 1/omega the spectrum's S d(omega) is
 * A tau^3 exp(-B tau^4) d(tau) (times JONSWAP's peak factor): smooth, and
 * zero at tau = 0, so the rule covers the short waves to omega = infinity
 * with no truncation. It stops at B tau^4 = 10, beyond which lies
 * exp(-10) = 4.5e-5 of m0 (ITTC; JONSWAP less), in waves longer than
 * the ship's motion peak where R_AW and the drift forces are small.
 * Pieces are cut where the integrands have kinks: lambda = 2.5 L (the
 * cut-off of alpha_T), and for following seas V = V_g and
 * Fr_rel = 0.12 (the branches of SNNM's a1, a2). Fills om[] with the nodes
 * and ws[] with the weights times 2 S(omega), *nw their count. */
static void frequency_rule(const zm_wave_options *opt, double hs_m, double t1_s, double L,
                           double V, double *om, double *ws, int *nw_out)
{
    double bspec = (opt->spectrum == ZM_SPECTRUM_JONSWAP ? 944.0 : 691.0) / pow(t1_s, 4.0);
    double tau_hi = pow(10.0 / bspec, 0.25);
    double tpts[6];
    int nt = 0;
    tpts[nt++] = sqrt(2.5 * L / (2.0 * M_PI * ZM_G));
    tpts[nt++] = 2.0 * V / ZM_G;
    tpts[nt++] = 2.0 * (V - 0.12 * sqrt(ZM_G * L)) / ZM_G;
    if (opt->spectrum == ZM_SPECTRUM_JONSWAP) {
        /* JONSWAP's narrow peak, and its sigma switch at omega = 5.24/T1. */
        tpts[nt++] = t1_s / 5.24;
        tpts[nt++] = t1_s / 5.24 / 1.25;
        tpts[nt++] = t1_s / 5.24 / 0.8;
    }
    double tau[NW_BUF], wt[NW_BUF];
    int nw = 0;
    gl_pieces(0.0, tau_hi, tpts, nt, NW_TOT, NW_MIN, NW_BUF, tau, wt, &nw);
    for (int i = 0; i < nw; i++) {
        om[i] = 1.0 / tau[i];
        ws[i] = 2.0 * wt[i] * om[i] * om[i] * zm_spectrum(opt->spectrum, hs_m, t1_s, om[i]);
    }
    *nw_out = nw;
}

/* Directions: long-crested, or cos^2 over mean +- pi/2 cut at the
 * headings where SNNM's segments switch (E1, E2, pi - E1, pi - E2, in
 * either bow), where its motion part changes branch (beam) and at
 * following seas. Fills th[] with the directions and wth[] with their
 * weights, *nd their count. */
static void direction_rule(const zm_hull *h, const zm_wave_options *opt, double mean, double le,
                           double lr, double *th, double *wth, int *nd_out)
{
    int nd = 0;
    if (opt->spreading == ZM_SPREADING_NONE) {
        th[0] = mean;
        wth[0] = 1.0;
        nd = 1;
    } else {
        double e1 = atan(0.495 * h->beam_m / le), e2 = atan(0.495 * h->beam_m / lr);
        double base[6] = {e1, M_PI - e1, e2, M_PI - e2, M_PI_2, M_PI};
        double pts[14];
        int np = 0;
        double lo = mean - M_PI_2, hi = mean + M_PI_2;
        for (int b = 0; b < 6; b++)
            for (int sg = -1; sg <= 1; sg += 2) {
                double c = sg * base[b];
                double k = ceil((lo - c) / (2.0 * M_PI));
                double v = c + 2.0 * M_PI * k;
                if (v > lo && v < hi && np < 14)
                    pts[np++] = v;
            }
        double x[ND_BUF], w[ND_BUF];
        gl_pieces(lo, hi, pts, np, ND_TOT, ND_MIN, ND_BUF, x, w, &nd);
        for (int j = 0; j < nd; j++) {
            th[j] = x[j];
            wth[j] = w[j] * zm_spreading(ZM_SPREADING_COS2, x[j] - mean);
        }
    }
    *nd_out = nd;
}

/* Side force and yaw moment (either method), and SNNM's resistance, in
 * chunks of directions (the grids evaluate each frequency's factors
 * once per chunk), on the rules of frequency_rule and direction_rule. */
static void sum_drift_snnm(const zm_hull *h, const zm_water *water, const zm_wave_options *opt,
                           double V, const double *om, const double *ws, int nw,
                           const double *th, const double *wth, int nd, double *x_n,
                           double *y_n, double *mz_nm)
{
    double ga[ND_CHUNK * NW_BUF], gb[ND_CHUNK * NW_BUF];
    double X = 0.0, Y = 0.0, N = 0.0;
    for (int j0 = 0; j0 < nd; j0 += ND_CHUNK) {
        int nj = nd - j0 < ND_CHUNK ? nd - j0 : ND_CHUNK;
        zm_drift_regular_grid(h, water, V, om, nw, &th[j0], nj, ga, gb);
        for (int j = 0; j < nj; j++) {
            double sy = 0.0, sn = 0.0;
            for (int i = 0; i < nw; i++) {
                sy += ws[i] * ga[j * nw + i];
                sn += ws[i] * gb[j * nw + i];
            }
            Y += wth[j0 + j] * sy;
            N += wth[j0 + j] * sn;
        }
        if (opt->method == ZM_RAW_SNNM) {
            zm_raw_snnm_grid(h, water, V, om, nw, &th[j0], nj, ga);
            for (int j = 0; j < nj; j++) {
                double sx = 0.0;
                for (int i = 0; i < nw; i++)
                    sx += ws[i] * ga[j * nw + i];
                X -= wth[j0 + j] * sx;
            }
        }
    }
    *x_n = X;
    *y_n = Y;
    *mz_nm = N;
}

int zm_wave_loads(const zm_hull *h, const zm_water *water, const zm_wave_options *opt,
                  double speed_mps, double hs_m, double t1_s, double rel_from_rad, zm_force *out,
                  zm_warnings *warn, zm_error *err)
{
    if (!out || !opt || !water)
        return zm_error_set(err, ZM_EINVAL, "wave loads: missing %s",
                            !out   ? "output"
                            : !opt ? "wave options"
                                   : "water properties");
    out->x_n = out->y_n = out->mz_nm = 0.0;
    int rc = check_sea(hs_m, t1_s, err);
    if (rc)
        return rc;
    if (hs_m == 0)
        return ZM_OK;
    rc = check_request(h, water, opt, speed_mps, hs_m, t1_s, rel_from_rad, err);
    if (rc)
        return rc;
    zm_init(); /* GSL errors return codes instead of aborting */
    pthread_once(&gl_once, gl_init);
    if (!gl_ok)
        return zm_error_set(err, ZM_ENOMEM, "wave loads: no memory for the quadrature tables");

    double le, lr;
    zm_wave_entrance_run(h, &le, &lr, NULL);
    double L = h->lpp_m, V = speed_mps;
    double mean = remainder(rel_from_rad, 2.0 * M_PI);

    double om[NW_BUF], ws[NW_BUF];
    int nw = 0;
    frequency_rule(opt, hs_m, t1_s, L, V, om, ws, &nw);
    double th[ND_BUF], wth[ND_BUF];
    int nd = 0;
    direction_rule(h, opt, mean, le, lr, th, wth, &nd);
    double X, Y, N;
    sum_drift_snnm(h, water, opt, V, om, ws, nw, th, wth, nd, &X, &Y, &N);
    if (opt->method == ZM_RAW_SNNM &&
        4.0 - 125.0 * atan(fabs(h->draught_aft_m - h->draught_fore_m) / L) < 0.4)
        zm_warn(warn,
                "SNNM: trim %.2f m beyond the range of its d1 formula (about 0.029 Lpp); "
                "trim factor held at 0.4",
                h->draught_aft_m - h->draught_fore_m);
    if (opt->method == ZM_RAW_STAWAVE2) {
        /* Head-sea method: waves within +-45 deg of the bow count as head
         * waves, the others are not corrected for (ITTC 7.5-04-01-01.1). */
        warn_stawave2_range(h, V, warn);
        double sector = opt->spreading == ZM_SPREADING_NONE
                            ? (fabs(mean) <= M_PI / 4.0 + 1e-12 ? 1.0 : 0.0)
                            : cos2_sector_weight(mean, M_PI / 4.0);
        if (sector > 0) {
            double ga[NW_BUF];
            zm_raw_stawave2_grid(h, water, V, om, nw, ga);
            double sx = 0.0;
            for (int i = 0; i < nw; i++)
                sx += ws[i] * ga[i];
            X = -sector * sx;
        }
    }
    if (!isfinite(X) || !isfinite(Y) || !isfinite(N))
        return zm_error_set(err, ZM_EINVAL,
                            "wave loads: non-finite result (Hs %g m, T1 %g s, V %g m/s)", hs_m,
                            t1_s, V);
    out->x_n = X;
    out->y_n = Y;
    out->mz_nm = N;
    return ZM_OK;
}
