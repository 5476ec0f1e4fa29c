/* Closed-form heave, pitch and roll transfer functions of Jensen, Mansour &
 * Olsen (2004, Ocean Eng. 31:61-85) for a box-like uniformly loaded hull,
 * with the complex phases of heave and pitch that relative motion needs.
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/seakeeping.h"
#include "zermelo/types.h"

/* re + i im without the float-complex I (C11 CMPLX is missing in some
 * compilers' complex.h); a complex is an array of two reals (C11 6.2.5). */
static inline double complex cplx(double re, double im)
{
    double complex z;
    ((double *)&z)[0] = re;
    ((double *)&z)[1] = im;
    return z;
}

/* sin(x)/x, with its series near 0 (k_e -> 0 in beam seas). */
static double sinc(double x)
{
    double x2 = x * x;
    if (x2 < 1e-6)
        return 1.0 - x2 / 6.0 + x2 * x2 / 120.0;
    return sin(x) / x;
}

/* (sin a - a cos a)/a^3, -> 1/3 as a -> 0 (pitch moment integral). */
static double qfun(double a)
{
    double a2 = a * a;
    if (a2 < 1e-3)
        return 1.0 / 3.0 - a2 / 30.0 + a2 * a2 / 840.0;
    return (sin(a) - a * cos(a)) / (a2 * a);
}

/* Coefficients (a, b, d) of the 2-D wave-radiation roll damping fit of JMO
 * (2004) sec. 4 (as in NetSSE rollCF), in B/T; B/T is clamped
 * to the fit's range [0.99, 6] (NetSSE clamps the draught to [B/6, B]
 * instead, which is the same for the fit). */
static void damping_fit(double bt, double *a, double *b, double *d)
{
    if (bt < 0.99)
        bt = 0.99;
    if (bt > 6.0)
        bt = 6.0;
    if (bt >= 3.0) {
        *a = 0.256 * bt - 0.286;
        *b = -0.11 * bt - 2.55;
        *d = 0.033 * bt - 1.419;
    } else {
        *a = -3.94 * bt + 13.69;
        *b = -2.12 * bt - 1.89;
        *d = 1.16 * bt - 7.97;
    }
}

/* 2-D roll damping per unit length of a box section of breadth Bs and area
 * As at encounter frequency w (JMO 2004 sec. 4): in the non-dimensional
 * form of Ikeda / Himeno (1981), b^ = b44 sqrt(Bs/(2g)) / (rho As Bs^2) =
 * a exp(b w^-1.3) w^^d with the non-dimensional frequency
 * w^ = w sqrt(Bs/(2g)). NetSSE rollCF (and transcriptions
 * of it) put the dimensional w into the fit, which makes the result
 * depend on the unit of time: it underestimates the damping, and with it the
 * Haskind excitation, for Bs > 2g = 19.6 m (for Bs = 32 m by a factor 5 at
 * w = 0.5 rad/s) and overestimates it for narrower sections. */
static double b44_section(double rho, double As, double Bs, double a, double b, double d, double w)
{
    double lw = log(w * sqrt(Bs / (2.0 * ZM_G)));
    return rho * As * Bs * Bs * sqrt(2.0 * ZM_G / Bs) * a * exp(b * exp(-1.3 * lw) + d * lw);
}

int zm_rao_model_init(zm_rao_model *m, const zm_hull *h, const zm_water *water,
                      double roll_period_s, double mu_visc, double kappa_r, zm_error *err)
{
    double L = h->lpp_m, B = h->beam_m, T = zm_hull_mean_draught(h);
    if (!(L > 0))
        return zm_error_set(err, ZM_EINVAL, "seakeeping: Lpp must be positive (got %g m)", L);
    if (!(B > 0))
        return zm_error_set(err, ZM_EINVAL, "seakeeping: beam must be positive (got %g m)", B);
    if (!(T > 0))
        return zm_error_set(err, ZM_EINVAL, "seakeeping: mean draught must be positive (got %g m)",
                            T);
    if (!(h->displacement_m3 > 0))
        return zm_error_set(err, ZM_EINVAL, "seakeeping: displacement must be positive (got %g m3)",
                            h->displacement_m3);
    if (!(h->gm_m > 0))
        return zm_error_set(err, ZM_EINVAL, "seakeeping: GM must be positive for roll (got %g m)",
                            h->gm_m);
    double cwp = h->cwp;
    double cb = h->displacement_m3 / (L * B * T);
    if (!zm_is_set(cwp))
        cwp = (1.0 + 2.0 * cb) / 3.0; /* common estimate when C_WP is not given */
    if (!(cwp > 0 && cwp <= 1))
        return zm_error_set(err, ZM_EINVAL, "seakeeping: C_WP must lie in (0, 1] (got %g)", cwp);
    if (!(cb > 0 && cb <= 1))
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: block coefficient V/(Lpp B T) must lie in (0, 1] (got %g)",
                            cb);
    m->L = L;
    m->B = B;
    m->T = T;
    m->cb = cb;
    m->cwp = cwp;
    m->gm_m = h->gm_m;
    m->rho_kg_m3 = water && water->rho_kg_m3 > 0 ? water->rho_kg_m3 : ZM_RHO_SEA_WATER;
    m->mu_visc = isnan(mu_visc) ? 0.05 : mu_visc;
    if (!(m->mu_visc >= 0 && m->mu_visc < 1))
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: viscous roll damping fraction must lie in [0, 1) (got %g)",
                            m->mu_visc);
    m->kappa_r = isnan(kappa_r) ? 0.5 * cwp : kappa_r;
    if (!(m->kappa_r > 0 && m->kappa_r <= cwp))
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: roll-model kappa must lie in (0, C_WP = %g] (got %g)", cwp,
                            m->kappa_r);
    /* JMO (2004) sec. 4 roll model: a beam of breadth B over delta L and one
     * of breadth B1 = gamma B over the rest, waterplane delta + gamma (1 -
     * delta) = C_WP, both with the draught T and the same sectional area
     * ratio, so that the volume is C_B L B T (JMO 2004 sec. 4; NetSSE rollCF). */
    m->delta = fmax(cwp - m->kappa_r, 0.0);
    m->gamma = fmax(m->kappa_r / (1.0 - m->delta), 1.0 / 6.0);
    m->B1 = m->gamma * B;
    /* The damping fit holds for 1 <= B/T <= 6: NetSSE rollCF takes its B/T
     * ratios with the draught kept within [B/6, min(B, B1)]; used only there. */
    m->Troll = fmax(fmin(fmin(T, B), m->B1), fmax(B / 6.0, m->B1 / 6.0));
    if (roll_period_s > 0) {
        m->roll_period_s = roll_period_s;
    } else {
        /* IMO 2008 IS Code (MSC.267(85)) Part A 2.3.4, as Res. A.749(18)
         * 3.2.2.3 (weather criterion): T_N = 2 C B / sqrt(GM),
         * C = 0.373 + 0.023 B/d - 0.043 L_wl/100 with the mean draught d and
         * the waterline length (JMO 2004 leave T_N to the user; NetSSE uses
         * this formula with its clamped draught and L). */
        double lwl = h->lwl_m > 0 ? h->lwl_m : L;
        double f = lwl < 45 ? 0.4 : 0.373 + 0.023 * (B / T) - 0.043 * (lwl / 100.0);
        m->roll_period_s = 2.0 * f * B / sqrt(h->gm_m);
    }
    /* C44 = rho g V GM_T with the displacement of the condition */
    m->c44 = ZM_G * m->rho_kg_m3 * h->displacement_m3 * h->gm_m;
    /* critical damping 2 sqrt(C44 (I44 + A44)) = 2 C44 / omega_n = C44 T_N / pi */
    m->b44_crit = m->c44 * m->roll_period_s / M_PI;
    /* sectional areas A0 delta L + A1 (1 - delta) L = C_B B T L, A1 = gamma A0 */
    m->a0 = cb * B * T / (m->delta + m->gamma * (1.0 - m->delta));
    m->a1 = m->gamma * m->a0;
    damping_fit(B / m->Troll, &m->aBT0, &m->bBT0, &m->dBT0);
    damping_fit(m->B1 / m->Troll, &m->aBT1, &m->bBT1, &m->dBT1);
    return ZM_OK;
}

double zm_encounter_frequency(double omega, double speed_mps, double rel_rad)
{
    /* omega_e = omega - k U cos(beta), beta = pi - rel (JMO 2004 eq. 1). */
    return omega + omega * omega / ZM_G * speed_mps * cos(rel_rad);
}

int zm_encounter_branches(double omega_e_abs, double speed_mps, double rel_rad, double omega[3],
                          double jac[3])
{
    /* omega_e = omega - a omega^2/g with a = -U cos(rel) (> 0 in following seas). */
    double a = -speed_mps * cos(rel_rad), we = fabs(omega_e_abs);
    int n = 0;
    if (fabs(a) < 1e-12) {
        omega[0] = we;
        jac[0] = 1.0;
        return 1;
    }
    double c = 2.0 * a / ZM_G;
    if (a < 0) {
        /* head to beam: monotonic; stable form of the positive root */
        omega[0] = 2.0 * we / (1.0 + sqrt(1.0 - 2.0 * c * we));
        jac[0] = 1.0 - c * omega[0];
        return 1;
    }
    double disc = 1.0 - 2.0 * c * we;
    if (disc >= 0) {
        double s = sqrt(disc);
        omega[n] = 2.0 * we / (1.0 + s);
        jac[n] = fabs(1.0 - c * omega[n]);
        n++;
        if (s > 0) {
            omega[n] = (1.0 + s) / c;
            jac[n] = fabs(1.0 - c * omega[n]);
            n++;
        }
    }
    /* negative encounter frequency: waves overtaking the ship */
    omega[n] = (1.0 + sqrt(1.0 + 2.0 * c * we)) / c;
    jac[n] = fabs(1.0 - c * omega[n]);
    return n + 1;
}

void zm_rao_eval(const zm_rao_model *m, double speed_mps, double omega, double rel_rad,
                 zm_rao_value *out)
{
    const double g = ZM_G, L = m->L, T = m->T, Bs = m->cb * m->B; /* B* = C_B B */
    double cr = cos(rel_rad), sr = fabs(sin(rel_rad));
    double k = omega * omega / g;
    if (k < 1e-12)
        k = 1e-12;
    double we = omega + k * speed_mps * cr; /* omega - k U cos(beta) */
    double alpha = we / omega;              /* = 1 - Fn sqrt(kL) cos(beta) */
    double ke = k * fabs(cr);
    out->omega_e = we;

    /* Heave and pitch, JMO (2004) sec. 2 (magnitudes checked
     * against NetSSE heaveCF/pitchCF): per unit length the strip equation
     * (c - omega_e^2 m_tot + i omega_e b) z = kappa zeta (c - omega^2 a + i omega b)
     * with m_tot = 2 rho B* T, a = rho B* T, c = rho g B*, b = rho g^2 A^2/|omega_e|^3.
     * Dividing by c: excitation (1 - kT) + i A^2/(k B* |alpha|^3) and response
     * denominator (1 - 2kT alpha^2) + i sgn(alpha) A^2/(k B* alpha^2), whose
     * moduli are JMO's f and 1/eta. The phase is that of this ratio in the
     * signed exp(i omega_e t) convention (our derivation; JMO give moduli). */
    double x = we * we * Bs / (2.0 * g);
    double A = 2.0 * sin(x) * exp(-we * we * T / g);
    double a2 = fabs(alpha) < 1e-12 ? 0.0 : A * A / (k * Bs * alpha * alpha);
    double complex F = cplx(1.0 - k * T, fabs(alpha) < 1e-12 ? 0.0 : a2 / fabs(alpha));
    double complex D = cplx(1.0 - 2.0 * k * T * alpha * alpha, alpha < 0 ? -a2 : a2);
    /* kappa = exp(-kT) with the absolute wavenumber: the pressure decay with
     * depth depends on the wave, not on the encounter (JMO 2004
     * sec. 2; NetSSE; MSS's exp(-k_e T) is the wrong one). */
    double complex R = exp(-k * T) * F / D;
    double ah = 0.5 * ke * L;
    /* Integrals over the length of exp(i k x cos rel): heave (2/(k_e L)) sin(k_e L/2);
     * pitch (about midship, bow up) i 3 k cos(rel) q(k_e L/2), whose modulus is
     * JMO's G = 24/((k_e L)^2 L) [sin - (k_e L/2) cos]. */
    out->heave = R * sinc(ah);
    out->pitch = R * cplx(0.0, 3.0 * k * cr * qfun(ah));

    /* Roll, JMO (2004) sec. 4: one degree of freedom,
     * |Phi| = M / sqrt[(1 - omega_e^2 T_N^2/(4 pi^2))^2 C44^2 + omega_e^2 B44^2].
     * Per unit length the Haskind relation of a 2-D section in deep water
     * gives the excitation from the damping, |m4| = sqrt(rho g^2 b44/omega_e)
     * per unit wave amplitude (with X = rho g A/k and b = rho g^2 A^2/omega^3,
     * A the radiated-wave ratio), so the two beams integrate along the hull
     * with the phase k_e x to
     * M = |sin beta| sqrt(rho g^2/omega_e) sqrt(b0) (2/k_e) sqrt(s0^2 + kap^2 s1^2
     *     + 2 kap s0 s1 cos(k_e L/2)),  s0 = sin(delta L k_e/2),
     *     s1 = sin((1 - delta) L k_e/2),  kap = sqrt(b1/b0)
     * (the beams' centres lie L/2 apart), and the damping to
     * B44 = L b0 (delta + kap^2 (1 - delta)) + mu B44_crit, the viscous part
     * a fraction mu of critical. */
    double w = fabs(we);
    if (w < 1e-6 || sr < 1e-12) {
        out->roll = 0.0;
        return;
    }
    double rho = m->rho_kg_m3;
    double b0 = b44_section(rho, m->a0, m->B, m->aBT0, m->bBT0, m->dBT0, w);
    double b1 = b44_section(rho, m->a1, m->B1, m->aBT1, m->bBT1, m->dBT1, w);
    if (!(b0 > 1e-300)) {
        out->roll = 0.0;
        return;
    }
    double kap = sqrt(b1 / b0), dl = m->delta;
    double b44 = L * b0 * (dl + kap * kap * (1.0 - dl)) + m->mu_visc * m->b44_crit;
    /* (2/k_e) sin(delta L k_e/2) = delta L sinc(.), likewise for 1 - delta */
    double s1 = dl * L * sinc(0.5 * dl * L * ke);
    double s2 = (1.0 - dl) * L * sinc(0.5 * (1.0 - dl) * L * ke);
    double sum = s1 * s1 + kap * kap * s2 * s2 + 2.0 * kap * s1 * s2 * cos(0.5 * L * ke);
    double M = sr * sqrt(rho * g * g / w) * sqrt(b0) * sqrt(fmax(sum, 0.0));
    double tn = m->roll_period_s / (2.0 * M_PI);
    double r = 1.0 - w * w * tn * tn;
    out->roll = M / sqrt(r * r * m->c44 * m->c44 + w * w * b44 * b44);
}

/* ---- Transfer functions from a table (strip theory, panel codes) ----- */

struct zm_rao_table {
    int nf, nh;
    double *omega;                 /* [nf] wave frequencies, increasing */
    double *head;                  /* [nh] relative headings [rad], 0 (head) .. pi, increasing */
    double complex *heave, *pitch; /* [ih * nf + i] */
    double *roll;
};

void zm_rao_table_destroy(zm_rao_table *t)
{
    if (!t)
        return;
    free(t->omega);
    free(t->head);
    free(t->heave);
    free(t->pitch);
    free(t->roll);
    free(t);
}

int zm_rao_table_create(int nfreq, int nhead, const double *omega, const double *heading_rad,
                        const double *heave_m_m, const double *heave_phase_rad,
                        const double *pitch_rad_m, const double *pitch_phase_rad,
                        const double *roll_rad_m, zm_rao_table **out, zm_error *err)
{
    *out = NULL;
    if (nfreq < 2 || nhead < 2 || nfreq > 100000 || nhead > 100000)
        return zm_error_set(err, ZM_EINVAL,
                            "RAO table: 2 to 100000 frequencies and headings needed (got %d x %d)",
                            nfreq, nhead);
    for (int i = 0; i < nfreq; i++)
        if (!(omega[i] > 0) || !isfinite(omega[i]) || (i > 0 && !(omega[i] > omega[i - 1])))
            return zm_error_set(err, ZM_EINVAL,
                                "RAO table: frequency %d (%g rad/s) must be positive, finite and "
                                "above the one before",
                                i, omega[i]);
    for (int h = 0; h < nhead; h++)
        if (!(heading_rad[h] >= 0 && heading_rad[h] <= M_PI) ||
            (h > 0 && !(heading_rad[h] > heading_rad[h - 1])))
            return zm_error_set(err, ZM_EINVAL,
                                "RAO table: heading %d (%g rad) must lie in [0, pi] and above the "
                                "one before",
                                h, heading_rad[h]);
    if (heading_rad[0] != 0.0 || fabs(heading_rad[nhead - 1] - M_PI) > 1e-12)
        return zm_error_set(err, ZM_EINVAL,
                            "RAO table: headings must run from 0 (head) to pi (following); got "
                            "%g..%g rad",
                            heading_rad[0], heading_rad[nhead - 1]);
    int n = nfreq * nhead;
    for (int r = 0; r < n; r++)
        if (!(heave_m_m[r] >= 0) || !(pitch_rad_m[r] >= 0) || !(roll_rad_m[r] >= 0) ||
            !isfinite(heave_m_m[r] + pitch_rad_m[r] + roll_rad_m[r] + heave_phase_rad[r] +
                      pitch_phase_rad[r]))
            return zm_error_set(err, ZM_EINVAL,
                                "RAO table: point %d (heading %d, frequency %d): amplitudes must "
                                "be finite and non-negative, phases finite",
                                r, r / nfreq, r % nfreq);
    zm_rao_table *t = calloc(1, sizeof *t);
    if (t) {
        t->omega = malloc(sizeof(double) * (size_t)nfreq);
        t->head = malloc(sizeof(double) * (size_t)nhead);
        t->heave = malloc(sizeof(double complex) * (size_t)n);
        t->pitch = malloc(sizeof(double complex) * (size_t)n);
        t->roll = malloc(sizeof(double) * (size_t)n);
    }
    if (!t || !t->omega || !t->head || !t->heave || !t->pitch || !t->roll) {
        zm_rao_table_destroy(t);
        return zm_error_set(err, ZM_ENOMEM, "RAO table: out of memory");
    }
    t->nf = nfreq;
    t->nh = nhead;
    memcpy(t->omega, omega, sizeof(double) * (size_t)nfreq);
    memcpy(t->head, heading_rad, sizeof(double) * (size_t)nhead);
    for (int r = 0; r < n; r++) {
        t->heave[r] = heave_m_m[r] * cplx(cos(heave_phase_rad[r]), sin(heave_phase_rad[r]));
        t->pitch[r] = pitch_rad_m[r] * cplx(cos(pitch_phase_rad[r]), sin(pitch_phase_rad[r]));
        t->roll[r] = roll_rad_m[r];
    }
    *out = t;
    return ZM_OK;
}

void zm_rao_table_range(const zm_rao_table *t, double *omega_min, double *omega_max)
{
    *omega_min = t->omega[0];
    *omega_max = t->omega[t->nf - 1];
}

/* Bracketing index and fraction in an increasing array, clamped. */
static int bracket(const double *x, int n, double v, double *f)
{
    if (v <= x[0]) {
        *f = 0;
        return 0;
    }
    if (v >= x[n - 1]) {
        *f = 1;
        return n - 2;
    }
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (x[mid] <= v)
            lo = mid;
        else
            hi = mid;
    }
    *f = (v - x[lo]) / (x[lo + 1] - x[lo]);
    return lo;
}

void zm_rao_table_eval(const zm_rao_table *t, double speed_mps, double omega, double rel_rad,
                       zm_rao_value *out)
{
    double a = fabs(remainder(rel_rad, 2.0 * M_PI)), fh, fw;
    int ih = bracket(t->head, t->nh, a, &fh), iw = bracket(t->omega, t->nf, omega, &fw);
    int nf = t->nf, i00 = ih * nf + iw, i10 = i00 + nf;
    double w00 = (1 - fh) * (1 - fw), w01 = (1 - fh) * fw, w10 = fh * (1 - fw), w11 = fh * fw;
    /* complex values interpolated in real and imaginary parts */
    out->heave = w00 * t->heave[i00] + w01 * t->heave[i00 + 1] + w10 * t->heave[i10] +
                 w11 * t->heave[i10 + 1];
    out->pitch = w00 * t->pitch[i00] + w01 * t->pitch[i00 + 1] + w10 * t->pitch[i10] +
                 w11 * t->pitch[i10 + 1];
    out->roll =
        w00 * t->roll[i00] + w01 * t->roll[i00 + 1] + w10 * t->roll[i10] + w11 * t->roll[i10 + 1];
    out->omega_e = zm_encounter_frequency(omega, speed_mps, rel_rad);
}
