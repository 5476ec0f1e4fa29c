/* The hull inputs of the wave methods (STAWAVE-2, SNNM, the short-wave drift
 * and the irregular-sea loads built on them): the validity check they share
 * and the entrance and run lengths (given, or estimated from C_P and lcb).
 * SPDX-License-Identifier: MIT */
#include "zermelo/waves.h"

#include <math.h>

int zm_wave_hull_check(const zm_hull *h, zm_error *err)
{
    if (!h)
        return zm_error_set(err, ZM_EINVAL, "wave loads: no hull given");
    if (!(h->lpp_m > 0) || !isfinite(h->lpp_m))
        return zm_error_set(err, ZM_EINVAL, "wave loads: lpp_m must be positive, got %g", h->lpp_m);
    if (!(h->beam_m > 0) || !isfinite(h->beam_m))
        return zm_error_set(err, ZM_EINVAL, "wave loads: beam_m must be positive, got %g",
                            h->beam_m);
    if (!(h->draught_fore_m > 0) || !isfinite(h->draught_fore_m))
        return zm_error_set(err, ZM_EINVAL, "wave loads: draught_fore_m must be positive, got %g",
                            h->draught_fore_m);
    if (!(h->draught_aft_m > 0) || !isfinite(h->draught_aft_m))
        return zm_error_set(err, ZM_EINVAL, "wave loads: draught_aft_m must be positive, got %g",
                            h->draught_aft_m);
    double tmax = fmax(h->draught_fore_m, h->draught_aft_m);
    if (!(h->beam_m > tmax))
        return zm_error_set(err, ZM_EINVAL,
                            "wave loads: beam_m (%g) must exceed the draught (%g): SNNM uses "
                            "ln(B/T)",
                            h->beam_m, tmax);
    if (!(h->displacement_m3 > 0) || !isfinite(h->displacement_m3))
        return zm_error_set(err, ZM_EINVAL, "wave loads: displacement_m3 must be positive, got %g",
                            h->displacement_m3);
    double cb = h->displacement_m3 / (h->lpp_m * h->beam_m * zm_hull_mean_draught(h));
    if (!(cb <= 1.0))
        return zm_error_set(err, ZM_EINVAL,
                            "wave loads: displacement_m3 gives C_B = %g on Lpp, above 1", cb);
    if (!(h->kyy > 0 && h->kyy < 1))
        return zm_error_set(err, ZM_EINVAL,
                            "wave loads: kyy (pitch radius of gyration / Lpp) must lie in "
                            "(0, 1), got %g",
                            h->kyy);
    double le, lr;
    return zm_wave_entrance_run(h, &le, &lr, err);
}

int zm_wave_entrance_run(const zm_hull *h, double *le_m, double *lr_m, zm_error *err)
{
    double le = h->entrance_length_m, lr = h->run_length_m;
    if (zm_is_set(le) && !(le > 0 && isfinite(le)))
        return zm_error_set(err, ZM_EINVAL,
                            "wave loads: entrance_length_m must be positive, got %g", le);
    if (zm_is_set(lr) && !(lr > 0 && isfinite(lr)))
        return zm_error_set(err, ZM_EINVAL, "wave loads: run_length_m must be positive, got %g",
                            lr);
    if (!zm_is_set(le) || !zm_is_set(lr)) {
        /* Holtrop & Mennen (1982): L_R = L (1 - C_P + 0.06 C_P lcb/(4 C_P - 1)),
         * L on the waterline, lcb in % of L forward of L/2. The entrance is
         * estimated by the mirror image, L_E = L (1 - C_P - 0.06 C_P lcb/(4 C_P - 1)):
         * a fuller fore body (lcb forward) shortens the entrance as it
         * lengthens the run. Not a published formula; L&P (2020) give none. */
        double L = zm_is_set(h->lwl_m) && h->lwl_m > 0 ? h->lwl_m : h->lpp_m;
        if (!(h->cm > 0 && h->cm <= 1))
            return zm_error_set(err, ZM_EINVAL,
                                "wave loads: entrance_length_m/run_length_m not given and cm "
                                "(needed for their estimate) must lie in (0, 1], got %g",
                                h->cm);
        double cp = h->displacement_m3 / (L * h->beam_m * zm_hull_mean_draught(h)) / h->cm;
        double lcb = zm_is_set(h->lcb_pct) ? h->lcb_pct : 0.0;
        if (!(cp > 0.3 && cp < 1))
            return zm_error_set(err, ZM_EINVAL,
                                "wave loads: prismatic coefficient C_P = %g outside (0.3, 1): "
                                "cannot estimate entrance and run lengths",
                                cp);
        double c = 0.06 * cp * lcb / (4.0 * cp - 1.0);
        if (!zm_is_set(lr))
            lr = L * (1.0 - cp + c);
        if (!zm_is_set(le))
            le = L * (1.0 - cp - c);
        if (!(le > 0 && lr > 0))
            return zm_error_set(err, ZM_EINVAL,
                                "wave loads: estimated entrance/run lengths %g/%g m are not "
                                "positive (lcb_pct = %g)",
                                le, lr, lcb);
    }
    /* Without parallel middle body the two meet: scale them to fill L_pp. */
    if (le + lr > h->lpp_m) {
        double f = h->lpp_m / (le + lr);
        le *= f;
        lr *= f;
    }
    *le_m = le;
    *lr_m = lr;
    return ZM_OK;
}
