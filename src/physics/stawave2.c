/* Mean added resistance in regular head waves by STAWAVE-2 (STA-JIP; ITTC
 * 7.5-04-01-01.2 (2014) / 7.5-04-01-01.1 (2017, 2021); ISO 15016:2015
 * Annex): an empirical motion part plus the wave reflection of a finite draught.
 * SPDX-License-Identifier: MIT */
#include "zermelo/waves.h"

#include <gsl/gsl_math.h> /* M_PI */
#include <gsl/gsl_sf_bessel.h>
#include <math.h>

/* alpha_1 without f_1: pi^2 I1^2(x) / (pi^2 I1^2(x) + K1^2(x)), x = 1.5 k T_M,
 * written as 1/(1 + r^2), r = K1/(pi I1) = K1s/(pi I1s) e^(-2x) with GSL's
 * exponentially scaled functions, so that short waves (x of a few hundred)
 * neither overflow I1 nor underflow K1. */
static double reflection_ratio(double x)
{
    if (!(x > 1e-8))
        return 0.0; /* below 1e-8 the ratio is pi^2 x^4/4 < 1e-31 */
    double r = gsl_sf_bessel_K1_scaled(x) / (M_PI * gsl_sf_bessel_I1_scaled(x)) * exp(-2.0 * x);
    return 1.0 / (1.0 + r * r);
}

typedef struct sta2_ship {
    double L, B, TM, CB, rho_g, Fr, wbar_c, d1_hi, a1fr, f1;
} sta2_ship;

static int sta2_init(sta2_ship *s, const zm_hull *h, const zm_water *water, double V)
{
    if (zm_wave_hull_check(h, NULL) != ZM_OK || !water || !(water->rho_kg_m3 > 0) || !(V >= 0) ||
        !isfinite(V))
        return -1;
    s->L = h->lpp_m;
    s->B = h->beam_m;
    s->TM = zm_hull_mean_draught(h);
    /* C_B on L_pp (ITTC symbols), as the method was fitted. */
    s->CB = h->displacement_m3 / (s->L * s->B * s->TM);
    s->rho_g = water->rho_kg_m3 * ZM_G;
    s->Fr = V / sqrt(ZM_G * s->L);
    /* Motion part R_AWML = 4 rho g zeta^2 B^2/L rbar(omega),
     * rbar = wbar^b1 exp[(b1/d1)(1 - wbar^d1)] a1 Fr^1.5 exp(-3.5 Fr),
     * wbar = sqrt(L/g) k_yy^(1/3) / (1.17 Fr^-0.143) omega, a1 = 60.3 C_B^1.34,
     * b1 = 11.0 / -8.5 and d1 = 14.0 / -566 (L/B)^-2.66 below / from wbar = 1.
     * d1 for wbar >= 1: -566 (L_pp/B)^-2.66 is the
     * value of ITTC 7.5-04-01-01.2 Rev. 01 (2014) as quoted by the public
     * ship_model_lib documentation and used by Johann426/sta.js and a third
     * public transcription, and it reproduces sta.js's values (test_waves.c).
     * The -14.0 that some summaries attribute to the 2014/ISO text is the
     * exponent of the ancestor formula (Jinkine & Ferdinande 1974); it could
     * not be found in any ITTC text consulted and is not used. */
    s->wbar_c = sqrt(s->L / ZM_G) * cbrt(h->kyy) * pow(s->Fr, 0.143) / 1.17;
    s->d1_hi = -566.0 * pow(s->L / s->B, -2.66);
    s->a1fr = 60.3 * pow(s->CB, 1.34) * pow(s->Fr, 1.5) * exp(-3.5 * s->Fr);
    /* f1 = 0.692 (V/sqrt(T_M g))^0.769 + 1.81 C_B^6.95 */
    s->f1 = 0.692 * pow(V / sqrt(s->TM * ZM_G), 0.769) + 1.81 * pow(s->CB, 6.95);
    return 0;
}

static double sta2_eval(const sta2_ship *s, double omega)
{
    double rbar = 0.0;
    double wbar = s->wbar_c * omega;
    if (wbar > 0) {
        double b1 = wbar < 1.0 ? 11.0 : -8.5, d1 = wbar < 1.0 ? 14.0 : s->d1_hi;
        double lw = log(wbar);
        rbar = exp(b1 * lw + b1 / d1 * (1.0 - exp(d1 * lw))) * s->a1fr;
    }
    /* Reflection R_AWRL = 1/2 rho g zeta^2 B alpha_1,
     * alpha_1 = [pi^2 I1^2 / (pi^2 I1^2 + K1^2)](1.5 k T_M) f1. */
    double k = omega * omega / ZM_G;
    double alpha1 = reflection_ratio(1.5 * k * s->TM) * s->f1;
    return 4.0 * s->rho_g * s->B * s->B / s->L * rbar + 0.5 * s->rho_g * s->B * alpha1;
}

void zm_raw_stawave2_grid(const zm_hull *h, const zm_water *water, double speed_mps,
                          const double *omega, int n_omega, double *out)
{
    sta2_ship s = {0};
    int bad = sta2_init(&s, h, water, speed_mps);
    for (int i = 0; i < n_omega; i++) {
        if (bad || !isfinite(omega[i]))
            out[i] = NAN;
        else
            out[i] = omega[i] > 0 ? sta2_eval(&s, omega[i]) : 0.0;
    }
}

double zm_raw_stawave2(const zm_hull *h, const zm_water *water, double speed_mps, double omega)
{
    double r;
    zm_raw_stawave2_grid(h, water, speed_mps, &omega, 1, &r);
    return r;
}
