/* Mean wave drift side force and yaw moment in regular waves from the
 * short-wave asymptotic waterline integral of Faltinsen et al. (1980) on a
 * parametric waterline: entrance, parallel middle body, run.
 * SPDX-License-Identifier: MIT */
#include "zermelo/waves.h"

#include <gsl/gsl_math.h> /* M_PI */
#include <math.h>
#include <stddef.h>

/* Faltinsen, Minsaas, Liapis & Skjordal (1980), "Prediction of resistance and
 * propulsion of a ship in a seaway", 13th Symp. Naval Hydrodynamics, as
 * quoted in secondary summaries: on a vertical-sided waterline in short waves
 *   F_i = 1/2 rho g zeta^2 int_L1 [sin^2(t + b)
 *                                  + (2 omega U/g)(1 - cos t cos(t + b))] n_i dl
 * over the non-shadowed part L1 (t waterline slope, b wave angle). Here it
 * is evaluated per straight segment in vector form,
 *   F = 1/2 rho g zeta^2 sum_L1 l [sin^2 g + (2 omega U/g) sin g n_x] (-n),
 * n the outward normal, sin g = -k.n (k the direction the waves travel),
 * n_x the normal's forward component; moments about midship. sin^2 g is
 * Faltinsen's sin^2(t + b); the speed term is the form Liu & Papanikolaou
 * (2020) use for their four reflection segments R1-R4 (their
 * [cos E cos(E -+ a) - cos a] equals sin g n_x on each), which equals
 * Faltinsen's in head seas and, unlike the quoted form, vanishes on the
 * parallel body (n_x = 0) in beam seas, as Galilean invariance requires for
 * a wall moving along itself.
 *
 * Not verified against the 1980 paper itself (not accessible): the formula
 * is taken from a secondary summary (unverified) and made consistent with
 * L&P's segment terms as two public transcriptions give them (snnm.c).
 *
 * Finite draught: the asymptotic theory assumes infinite draught and no
 * ship motions. The force is multiplied by L&P's draught factor
 * alpha_T(T) = 1 - exp[-4 pi (T/lambda - T/(2.5 L))] (0 for lambda > 2.5 L),
 * i.e. 1 - exp(-2kT) (the share of the incident energy flux above the keel)
 * shifted to vanish at lambda = 2.5 L, where L&P fitted the ship to follow
 * the waves. It makes the forces vanish in long waves, as those of a freely
 * floating hull do, and keeps Y and N consistent with SNNM's X. L&P's
 * empirical factors (2.25, (0.87/C_B)^..., T* on the run) were fitted to
 * resistance data only and are not applied to the side force. */

enum { NSEG = 6 };

typedef struct drift_ship {
    double rho_g_half, sp; /* 1/2 rho g; 2 U/g */
    double L, T;
    double nx[NSEG], ny[NSEG], len[NSEG], mx[NSEG], my[NSEG];
} drift_ship;

static int drift_ship_init(drift_ship *s, const zm_hull *h, const zm_water *water, double U)
{
    double le, lr;
    if (zm_wave_hull_check(h, NULL) != ZM_OK || zm_wave_entrance_run(h, &le, &lr, NULL) != ZM_OK ||
        !water || !(water->rho_kg_m3 > 0) || !(U >= 0) || !isfinite(U))
        return -1;
    double L = h->lpp_m;
    /* Shoulders at 99 % of the half-breadth, where L&P (2020) end the
     * entrance and start the run; x from midship, y to starboard. */
    double b = 0.495 * h->beam_m;
    double xf = 0.5 * L, xa = -0.5 * L, x1 = xf - le, x2 = xa + lr;
    double e1 = atan2(b, le), e2 = atan2(b, lr);
    s->rho_g_half = 0.5 * water->rho_kg_m3 * ZM_G;
    s->sp = 2.0 * U / ZM_G;
    s->L = L;
    s->T = fmax(h->draught_fore_m, h->draught_aft_m);
    for (int side = 0; side < 2; side++) {
        double sg = side == 0 ? 1.0 : -1.0; /* starboard, port */
        int i = 3 * side;
        /* entrance */
        s->nx[i] = sin(e1);
        s->ny[i] = sg * cos(e1);
        s->len[i] = hypot(le, b);
        s->mx[i] = 0.5 * (xf + x1);
        s->my[i] = 0.5 * sg * b;
        /* parallel middle body (may have zero length) */
        s->nx[i + 1] = 0.0;
        s->ny[i + 1] = sg;
        s->len[i + 1] = fmax(x1 - x2, 0.0);
        s->mx[i + 1] = 0.5 * (x1 + x2);
        s->my[i + 1] = sg * b;
        /* run */
        s->nx[i + 2] = -sin(e2);
        s->ny[i + 2] = sg * cos(e2);
        s->len[i + 2] = hypot(lr, b);
        s->mx[i + 2] = 0.5 * (x2 + xa);
        s->my[i + 2] = 0.5 * sg * b;
    }
    return 0;
}

/* Per-direction sums over the illuminated segments: Y = 1/2 rho g alpha_T
 * (ay + omega qy), N likewise. */
static void drift_dir(const drift_ship *s, double rel_angle, double *ay, double *qy, double *an,
                      double *qn)
{
    /* Direction the waves travel: opposite to where they come from. */
    double kx = -cos(rel_angle), ky = -sin(rel_angle);
    *ay = *qy = *an = *qn = 0.0;
    for (int i = 0; i < NSEG; i++) {
        double c = kx * s->nx[i] + ky * s->ny[i];
        if (!(c < 0.0) || s->len[i] <= 0.0)
            continue; /* shadowed, or grazing */
        double sg = -c;
        double p = s->len[i] * sg * sg, q = s->len[i] * s->sp * sg * s->nx[i];
        /* force per unit (p or q) along -n; moment about midship x Fy - y Fx */
        double fy = -s->ny[i], fx = -s->nx[i];
        double m = s->mx[i] * fy - s->my[i] * fx;
        *ay += p * fy;
        *qy += q * fy;
        *an += p * m;
        *qn += q * m;
    }
}

static double drift_alpha_t(const drift_ship *s, double omega)
{
    double lambda = 2.0 * M_PI * ZM_G / (omega * omega);
    if (lambda > 2.5 * s->L)
        return 0.0;
    return -expm1(-4.0 * M_PI * (s->T / lambda - s->T / (2.5 * s->L)));
}

/* One block of frequencies (alpha_T given per frequency); out stride n_stride per angle. */
static void drift_block(const drift_ship *s, int bad, const double *omega, int n_omega,
                        const double *at, const double *rel_angle_rad, int n_angle, int n_stride,
                        double *y_out, double *mz_out)
{
    for (int j = 0; j < n_angle; j++) {
        double ay = 0, qy = 0, an = 0, qn = 0;
        int bad_j = bad || !isfinite(rel_angle_rad[j]);
        if (!bad_j)
            drift_dir(s, rel_angle_rad[j], &ay, &qy, &an, &qn);
        for (int i = 0; i < n_omega; i++) {
            size_t o = (size_t)j * (size_t)n_stride + (size_t)i;
            double w = omega[i];
            if (bad_j || !isfinite(w)) {
                y_out[o] = mz_out[o] = NAN;
                continue;
            }
            y_out[o] = at[i] * (ay + w * qy);
            mz_out[o] = at[i] * (an + w * qn);
        }
    }
}

void zm_drift_regular_grid(const zm_hull *h, const zm_water *water, double speed_mps,
                           const double *omega, int n_omega, const double *rel_angle_rad,
                           int n_angle, double *y_out, double *mz_out)
{
    drift_ship s = {0};
    int bad = drift_ship_init(&s, h, water, speed_mps);
    enum { CHUNK = 64 };
    double at[CHUNK];
    for (int i0 = 0; i0 < n_omega; i0 += CHUNK) {
        int ni = n_omega - i0 < CHUNK ? n_omega - i0 : CHUNK;
        for (int i = 0; i < ni; i++) {
            double w = omega[i0 + i];
            at[i] = !bad && w > 0 && isfinite(w) ? s.rho_g_half * drift_alpha_t(&s, w) : 0.0;
        }
        drift_block(&s, bad, &omega[i0], ni, at, rel_angle_rad, n_angle, n_omega, &y_out[i0],
                    &mz_out[i0]);
    }
}

void zm_drift_regular(const zm_hull *h, const zm_water *water, double speed_mps, double omega,
                      double rel_angle_rad, zm_force *per_amp2)
{
    if (!per_amp2)
        return;
    per_amp2->x_n = 0.0;
    zm_drift_regular_grid(h, water, speed_mps, &omega, 1, &rel_angle_rad, 1, &per_amp2->y_n,
                          &per_amp2->mz_nm);
}
