/* Sea spectra in significant height Hs and mean period T1 = 2 pi m0/m1
 * (ITTC two-parameter and ITTC-form JONSWAP) and directional spreading.
 * SPDX-License-Identifier: MIT */
#include "zermelo/waves.h"

#include <gsl/gsl_math.h> /* M_PI, M_SQRT2, M_2_PI */
#include <math.h>

double zm_spectrum(zm_spectrum_kind kind, double hs_m, double t1_s, double omega)
{
    if (!(omega > 0) || !(t1_s > 0) || !(hs_m > 0) || isinf(omega))
        return 0.0;
    double t4 = t1_s * t1_s * t1_s * t1_s;
    double w4 = omega * omega * omega * omega;
    double h2 = hs_m * hs_m;
    if (kind == ZM_SPECTRUM_JONSWAP) {
        /* ITTC (1984) JONSWAP in T1, gamma = 3.3: 155 Hs^2/T1^4 w^-5
         * exp(-944/(T1^4 w^4)) 3.3^Y, Y = exp(-((0.191 w T1 - 1)/(sqrt2 sigma))^2),
         * sigma 0.07 below the peak 5.24/T1, 0.09 above (ITTC 7.5-02-07-02.1). */
        double sigma = omega <= 5.24 / t1_s ? 0.07 : 0.09;
        double z = (0.191 * omega * t1_s - 1.0) / (M_SQRT2 * sigma);
        double y = exp(-z * z);
        return 155.0 * h2 / (t4 * w4 * omega) * exp(-944.0 / (t4 * w4)) * pow(3.3, y);
    }
    /* ITTC (1978) two-parameter (Bretschneider / modified Pierson-Moskowitz)
     * in T1: 173 Hs^2/T1^4 w^-5 exp(-691/(T1^4 w^4)) (ITTC 7.5-02-07-02.1). Its
     * m0 is 173/(4 * 691) Hs^2 = Hs^2/15.98, 0.14 % above Hs^2/16 from the
     * rounded coefficients. */
    return 173.0 * h2 / (t4 * w4 * omega) * exp(-691.0 / (t4 * w4));
}

double zm_spreading(zm_spreading_kind kind, double dtheta_rad)
{
    if (!isfinite(dtheta_rad))
        return 0.0;
    double d = remainder(dtheta_rad, 2.0 * M_PI); /* (-pi, pi] */
    if (kind == ZM_SPREADING_NONE)
        return d == 0.0 ? 1.0 : 0.0;
    /* cos^2 spreading (2/pi) cos^2(dtheta), |dtheta| <= pi/2 (ITTC;
     * IMO MEPC.1/Circ.796 Part 2, 2.3.4). */
    if (fabs(d) > M_PI_2)
        return 0.0;
    double c = cos(d);
    return M_2_PI * c * c;
}
