/* Fast seakeeping for the router: unit-wave response moments tabulated over
 * (T1, |relative heading|, speed); variances scale with Hs^2 exactly in
 * linear theory, so probabilities and rates follow in closed form.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>

#include "zermelo/seakeeping.h"
#include "zermelo/types.h"

#define NH 91 /* table headings 0..180 deg at DH_DEG */
#define DH_DEG 2.0
#define NC 72  /* component directions round the ship at ZM_SK_DDIR_DEG */
#define NCH 37 /* of which distinct by symmetry, 0..180 deg */
#define TINY 1e-300
#define LOG_TINY_CUT (-690.0) /* log(TINY) = -690.8: an exact zero */

struct zm_sk_table {
    zm_seakeeping_config cfg;
    double t1_min, dt1, v_max, dv;
    int n_t1, n_v;
    double *m; /* [(it * NH + ih) * n_v + iv][ZM_SKM_COUNT] */
};

/* Component index round the ship (0..NC-1) to its mirror in 0..NCH-1: the
 * hull is symmetric port/starboard. */
static int fold(int a)
{
    return a > NCH - 1 ? NC - a : a;
}

/* The table's moments at speed node iv (dens: scratch for NCH directions'
 * densities). Speed rows are independent: built in parallel. */
static void build_speed_row(const zm_seakeeping_config *cfg, zm_sk_table *t, int iv,
                            const double *wh, double *dens)
{
    const double ddir = ZM_SK_DDIR_DEG * M_PI / 180.0;
    const int n_t1 = t->n_t1, n_speed = t->n_v;
    const double t1_min_s = t->t1_min;
    double sw[ZM_SK_NOMEGA];
    double v = iv * t->dv;
    for (int d = 0; d < NCH; d++)
        zm_sk_internal_densities(cfg, v, d * ddir, dens + d * ZM_SK_NOMEGA * ZM_SKM_COUNT);
    for (int it = 0; it < n_t1; it++) {
        double t1 = t1_min_s + it * t->dt1;
        for (int i = 0; i < ZM_SK_NOMEGA; i++) {
            double om, wo;
            zm_sk_internal_omega(i, &om, &wo);
            sw[i] = zm_spectrum(cfg->spectrum, 1.0, t1, om) * wo;
        }
        /* long-crested moments per component direction */
        double lc[NCH][ZM_SKM_COUNT];
        for (int d = 0; d < NCH; d++) {
            const double *dd = dens + d * ZM_SK_NOMEGA * ZM_SKM_COUNT;
            for (int q = 0; q < ZM_SKM_COUNT; q++)
                lc[d][q] = 0;
            for (int i = 0; i < ZM_SK_NOMEGA; i++)
                for (int q = 0; q < ZM_SKM_COUNT; q++)
                    lc[d][q] += sw[i] * dd[i * ZM_SKM_COUNT + q];
        }
        /* short-crested: the same direction quadrature as
         * zm_seakeeping_moments, so nodes agree to rounding */
        for (int ih = 0; ih < NH; ih++) {
            double *mm =
                t->m + ((size_t)(it * NH + ih) * (size_t)n_speed + (size_t)iv) * ZM_SKM_COUNT;
            for (int q = 0; q < ZM_SKM_COUNT; q++)
                mm[q] = 0;
            if (cfg->spreading == ZM_SPREADING_NONE) {
                /* long-crested: the exact heading, at the table nodes */
                double lcd[ZM_SK_NOMEGA * ZM_SKM_COUNT];
                zm_sk_internal_densities(cfg, v, ih * DH_DEG * M_PI / 180.0, lcd);
                for (int i = 0; i < ZM_SK_NOMEGA; i++)
                    for (int q = 0; q < ZM_SKM_COUNT; q++)
                        mm[q] += sw[i] * lcd[i * ZM_SKM_COUNT + q];
            }
            for (int kc = 0; kc < NC; kc++) {
                double w = wh[ih * NC + kc];
                if (w <= 0)
                    continue;
                const double *l = lc[fold(kc)];
                for (int q = 0; q < ZM_SKM_COUNT; q++)
                    mm[q] += w * l[q];
            }
            /* stored as logarithms: the moments vary over decades with
             * T1 (spectral tail) and are interpolated in log */
            for (int q = 0; q < ZM_SKM_COUNT; q++)
                mm[q] = log(fmax(mm[q], TINY));
        }
    }
}

int zm_sk_table_build(const zm_seakeeping_config *cfg, double t1_min_s, double t1_max_s, int n_t1,
                      double speed_max_mps, int n_speed, zm_sk_table **out, zm_error *err)
{
    *out = NULL;
    if (!(t1_min_s > 0) || !(t1_max_s > t1_min_s) || t1_max_s > ZM_T1_MAX_S)
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping table: T1 range must satisfy 0 < min < max <= %g s "
                            "(got %g..%g s)",
                            ZM_T1_MAX_S, t1_min_s, t1_max_s);
    if (n_t1 < 2 || n_speed < 2 || n_t1 > 1000 || n_speed > 1000)
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping table: 2..1000 T1 and speed points needed (got %d, %d)",
                            n_t1, n_speed);
    if (!(speed_max_mps > 0) || speed_max_mps > 40)
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping table: maximum speed must lie in (0, 40] m/s (got %g)",
                            speed_max_mps);
    zm_sk_table *t = calloc(1, sizeof *t);
    double *wh = malloc(sizeof(double) * NH * NC);
    if (t)
        t->m = malloc(sizeof(double) * (size_t)n_t1 * NH * (size_t)n_speed * ZM_SKM_COUNT);
    if (!t || !wh || !t->m) {
        free(wh);
        zm_sk_table_destroy(t);
        return zm_error_set(err, ZM_ENOMEM, "seakeeping table: out of memory");
    }
    t->cfg = *cfg;
    t->t1_min = t1_min_s;
    t->n_t1 = n_t1;
    t->dt1 = (t1_max_s - t1_min_s) / (n_t1 - 1);
    t->n_v = n_speed;
    t->v_max = speed_max_mps;
    t->dv = speed_max_mps / (n_speed - 1);
    const double ddir = ZM_SK_DDIR_DEG * M_PI / 180.0;
    /* weights of the components for each table heading: the quadrature of
     * zm_seakeeping_moments, so the table is exact at its nodes */
    for (int ih = 0; ih < NH; ih++) {
        double mu = ih * DH_DEG * M_PI / 180.0, sum = 0;
        double *w = wh + ih * NC;
        for (int kc = 0; kc < NC; kc++) {
            if (cfg->spreading == ZM_SPREADING_NONE)
                w[kc] = 0;
            else
                w[kc] = zm_spreading(cfg->spreading, kc * ddir - mu) * ddir;
            sum += w[kc];
        }
        for (int kc = 0; kc < NC && sum > 0; kc++)
            w[kc] /= sum;
    }
    /* speed rows in parallel: each writes its own nodes, with the same
     * arithmetic as one thread (the table does not depend on the thread
     * count) */
    int nomem = 0;
#pragma omp parallel reduction(| : nomem)
    {
        double *dr = malloc(sizeof(double) * NCH * ZM_SK_NOMEGA * ZM_SKM_COUNT);
        nomem = !dr;
#pragma omp for schedule(dynamic, 1)
        for (int iv = 0; iv < n_speed; iv++)
            if (dr)
                build_speed_row(cfg, t, iv, wh, dr);
        free(dr);
    }
    if (nomem) {
        free(wh);
        zm_sk_table_destroy(t);
        return zm_error_set(err, ZM_ENOMEM, "seakeeping table: out of memory");
    }
    free(wh);
    *out = t;
    return ZM_OK;
}

void zm_sk_table_destroy(zm_sk_table *t)
{
    if (!t)
        return;
    free(t->m);
    free(t);
}

/* Index and fraction of x on a uniform grid of n points, clamped. */
static inline int cell(double x, double x0, double dx, int n, double *f)
{
    double u = (x - x0) / dx;
    if (!(u > 0)) {
        *f = 0;
        return 0;
    }
    if (u >= n - 1) {
        *f = 1;
        return n - 2;
    }
    int i = (int)u;
    *f = u - i;
    return i;
}

void zm_sk_table_moments(const zm_sk_table *t, double speed_mps, double t1_s, double rel_rad,
                         double m[ZM_SKM_COUNT])
{
    /* |relative heading| folded into [0, pi] */
    double a = fabs(remainder(rel_rad, 2.0 * M_PI));
    double fh, ft, fv;
    int ih = cell(a, 0.0, DH_DEG * M_PI / 180.0, NH, &fh);
    int it = cell(t1_s, t->t1_min, t->dt1, t->n_t1, &ft);
    int iv = cell(speed_mps, 0.0, t->dv, t->n_v, &fv);
    const size_t nv = (size_t)t->n_v, q = ZM_SKM_COUNT;
    const double *p000 = t->m + (((size_t)it * NH + (size_t)ih) * nv + (size_t)iv) * q;
    const double *p010 = p000 + nv * q;      /* ih + 1 */
    const double *p100 = p000 + NH * nv * q; /* it + 1 */
    const double *p110 = p100 + nv * q;
    double w000 = (1 - ft) * (1 - fh) * (1 - fv), w001 = (1 - ft) * (1 - fh) * fv;
    double w010 = (1 - ft) * fh * (1 - fv), w011 = (1 - ft) * fh * fv;
    double w100 = ft * (1 - fh) * (1 - fv), w101 = ft * (1 - fh) * fv;
    double w110 = ft * fh * (1 - fv), w111 = ft * fh * fv;
    for (size_t k = 0; k < q; k++)
        m[k] = w000 * p000[k] + w001 * p000[q + k] + w010 * p010[k] + w011 * p010[q + k] +
               w100 * p100[k] + w101 * p100[q + k] + w110 * p110[k] + w111 * p110[q + k];
    for (size_t k = 0; k < q; k++)
        m[k] = m[k] < LOG_TINY_CUT ? 0.0 : exp(m[k]);
}

void zm_sk_table_eval(const zm_sk_table *t, double speed_mps, double hs_m, double t1_s,
                      double rel_rad, zm_seakeeping_values *out)
{
    double m[ZM_SKM_COUNT];
    zm_sk_table_moments(t, speed_mps, t1_s, rel_rad, m);
    zm_seakeeping_from_moments(&t->cfg, t->cfg.rao.L, hs_m, m, out);
}
