/* Open-water propeller characteristics: Wageningen B-series polynomials
 * (Oosterveld & van Oossanen 1975) with the Reynolds-number correction, or a
 * measured K_T/K_Q table.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_PROPELLER_H
#define ZERMELO_PROPELLER_H

#include "zermelo/error.h"
#include "zermelo/ship.h"
#include "zermelo/table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Open-water point. */
typedef struct zm_open_water {
    double kt, kq;   /* thrust and torque coefficients (Reynolds-corrected) */
    double eta0;     /* J K_T / (2 pi K_Q) */
} zm_open_water;

/* Wageningen B-series open-water coefficients (Oosterveld & van Oossanen
 * 1975 polynomials) for Z blades, A_E/A_0 and P/D at advance ratio J, with the
 * Reynolds correction for reynolds > 2e6 (pass 0 for none: Rn = 2e6 values).
 * Outside the series range (2 <= Z <= 7, 0.30 <= A_E/A_0 <= 1.05,
 * 0.5 <= P/D <= 1.4, J >= 0) or past zero thrust (K_T < 0): warning, and the
 * polynomials are extrapolated. eta0 = 0 where undefined (J = 0, K_Q <= 0).
 * ZM_EINVAL (message naming the quantity) for Z < 1, A_E/A_0 <= 0, P/D <= 0,
 * J not finite or reynolds < 0 / NaN; out is not written then. */
int zm_bseries(int blades, double area_ratio, double pitch_ratio, double J, double reynolds,
               zm_open_water *out, zm_warnings *warn, zm_error *err);

/* Blade-section Reynolds number of Oosterveld & van Oossanen (1975) at 0.75 R,
 * Rn = c_0.75 sqrt(V_A^2 + (0.75 pi n D)^2)/nu, c_0.75 = 2.073 (A_E/A_0) D / Z
 * (2.073 is the B-series chord ratio at 0.75 R, not 0.7 R). n in rev/s, V_A
 * in m/s, nu in m^2/s. NAN if D <= 0, Z < 1, A_E/A_0 <= 0, nu <= 0 or an
 * input is not finite. */
double zm_propeller_reynolds(const zm_propeller *p, double va_mps, double n_rev_s, double nu_m2_s);

/* Open-water point of this propeller: its K_T/K_Q table if it has one
 * (columns J, KT, KQ; linear in J, end values held outside with a warning),
 * otherwise the B-series with the Reynolds correction at (va, n, nu).
 * ZM_EINVAL for J not finite and, for the B-series, D <= 0, Z < 1, nu <= 0. */
int zm_propeller_open_water(const zm_propeller *p, double J, double va_mps, double n_rev_s,
                            double nu_m2_s, zm_open_water *out, zm_warnings *warn, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
