/* Hull forces in steady drift, propeller wake in drift and rudder forces on a
 * straight course (r = 0) in the structure of the MMG standard method
 * (Yasukawa & Yoshimura 2015, J Mar Sci Technol 20:37-52), with regression
 * defaults for the hull derivatives and interaction coefficients.
 * SPDX-License-Identifier: MIT */
#include "zermelo/manoeuvring.h"

#include <math.h>
#include <stddef.h>

/* pi (PI is not in strict C11). */
#define PI 3.14159265358979323846

/* Wake-in-drift constants, KVLCC2 (Yasukawa & Yoshimura 2015, table of
 * propeller data [PUB]). beta_P > 0 means v < 0 (moving to
 * port): MMG uses our axes (x fwd, y stbd, z down) and beta = atan(-v/u). */
#define WAKE_C1 2.0
/* KVLCC2 has C2 = 1.6 for beta_P > 0 and 1.1 for beta_P < 0: the asymmetry
 * of a right-handed propeller. Zermelo models no other handedness effect
 * (no propeller side force, no rudder offset at zero drift), so it uses the
 * mean of the two for both signs, which keeps port and starboard mirror
 * images of each other (an invariant tested in tests/test_speed.c). */
#define WAKE_C2 1.35

/* Flow-straightening coefficient defaults: KVLCC2 (Yasukawa & Yoshimura
 * 2015), 0.395 for beta_R < 0 and 0.640 for beta_R > 0, used as typical
 * values for a single-screw ship; no regression with the sign split found. */
/* As for C2, Zermelo uses the mean of the pair for both signs by default
 * (0.5175); the pair stays available to callers of zm_rudder_coeffs_resolve
 * who set gamma_r explicitly per sign. */
#define GAMMA_R_NEG 0.5175
#define GAMMA_R_POS 0.5175

/* Regression ranges checked by zm_manoeuvring_check. The data ranges of
 * Kijima et al. (1990) and Yoshimura & Masumoto (2012) could not be read in
 * any stored source: these bracket conventional single-screw merchant hulls
 * and should be replaced by the papers' tables [VERIFY]. The C_B and
 * C_B B/L ends follow the remark (MARSIM 2003 proceedings, regressions of the
 * same family) that ships with C_B > 0.83 or C_B B/L > 0.155 lie at the edge
 * of such databases. */
#define LB_MIN 4.0
#define LB_MAX 7.5
#define BD_MIN 2.0
#define BD_MAX 4.5
#define CB_MIN 0.50
#define CB_MAX 0.83
#define CBBL_MAX 0.155
/* Kijima's eps parabola leaves [0.6, 1.2] below C_B B/L = 0.082. */
#define CBBL_MIN 0.082
#define TRIM_MAX 0.10 /* |T_A - T_F| / d */

static int finite_pos(double x) { return isfinite(x) && x > 0; }

/* Block coefficient on Lpp and mean draught, the basis of the MMG
 * non-dimensionalisation and of the regressions (zm_hull_cb uses Lwl). */
static double cb_pp(const zm_hull *h)
{
    return h->displacement_m3 / (h->lpp_m * h->beam_m * zm_hull_mean_draught(h));
}

static double keep_or(double given, double estimate)
{
    return zm_is_set(given) ? given : estimate;
}

void zm_hull_derivatives_estimate(const zm_hull *h, const zm_hull_derivatives *given,
                                  zm_hull_derivatives *out)
{
    zm_hull_derivatives g = {ZM_UNSET, ZM_UNSET, ZM_UNSET, ZM_UNSET, ZM_UNSET, ZM_UNSET};
    if (given)
        g = *given; /* copy first: given may alias out */
    const double L = h->lpp_m, B = h->beam_m, d = zm_hull_mean_draught(h);
    const double cb = cb_pp(h);
    const double k = 2 * d / L;     /* Kijima's k = 2d/L */
    const double cbbl = cb * B / L; /* C_B B/L = C_B/(L/B) */

    /* Linear terms: Kijima et al. (1990) give Y'_beta = (pi/2) k + 1.4 C_B B/L
     * and N'_beta = k for the beta-formulation Y' = Y'_beta beta + ...; with
     * v' = -sin(beta) ~ -beta to first order, Y'_v = -Y'_beta, N'_v =
     * -N'_beta. Yoshimura & Masumoto (2012) adopt the same in v' form
     * (transcribed identically in nikpau/mmgdynamics calibrate() and
     * martinlarsalbert/VesselManoeuvringModels, checked 2 sources). */
    double yv = -(0.5 * PI * k + 1.4 * cbbl);
    double nv = -k;
    /* Cubic terms: Kijima's nonlinear terms multiply beta|beta|, not beta^3,
     * so they have no exact v'^3 counterpart (a cubic fitted to them depends
     * on the drift range chosen). The MMG form needs v'^3: the v'^3
     * regressions of Yoshimura & Masumoto (2012) are used, Y'vvv = -0.185 L/B
     * + 0.48 and N'vvv = 0.69 C_B - 0.66 (same two transcriptions; the
     * cross-coupling terms, swapped in some transcriptions, enter
     * only with r' != 0 and are not used here). */
    double yvvv = -0.185 * L / B + 0.48;
    double nvvv = 0.69 * cb - 0.66;
    /* Surge in drift, Yoshimura & Masumoto (2012): X'vv = 1.15 C_B/(L/B) -
     * 0.18, X'vvvv = -6.68 C_B/(L/B) + 1.1 (the two
     * transcriptions agree). */
    double xvv = 1.15 * cbbl - 0.18;
    double xvvvv = -6.68 * cbbl + 1.1;

    out->xvv = keep_or(g.xvv, xvv);
    out->xvvvv = keep_or(g.xvvvv, xvvvv);
    out->yv = keep_or(g.yv, yv);
    out->yvvv = keep_or(g.yvvv, yvvv);
    out->nv = keep_or(g.nv, nv);
    out->nvvv = keep_or(g.nvvv, nvvv);
}

void zm_hull_drift_forces(const zm_hull *h, const zm_hull_derivatives *d, double rho_kg_m3,
                          double u_mps, double v_mps, zm_force *out)
{
    const double U2 = u_mps * u_mps + v_mps * v_mps;
    if (U2 == 0) {
        out->x_n = out->y_n = out->mz_nm = 0;
        return;
    }
    const double L = h->lpp_m, T = zm_hull_mean_draught(h);
    const double vp = v_mps / sqrt(U2); /* v' = v/U = -sin(beta) */
    const double vp2 = vp * vp;
    const double q = 0.5 * rho_kg_m3 * L * T * U2;
    /* Yasukawa & Yoshimura (2015) eqs. for X_H, Y_H, N_H with r' = 0; the
     * resistance term -R'0 is left to the calm-water method. */
    out->x_n = q * vp2 * (d->xvv + d->xvvvv * vp2);
    out->y_n = q * vp * (d->yv + d->yvvv * vp2);
    out->mz_nm = q * L * vp * (d->nv + d->nvvv * vp2);
}

double zm_wake_in_drift(double wake0, double u_mps, double v_mps)
{
    if (!(u_mps > 0) || v_mps == 0)
        return wake0;
    /* beta_P = beta - x'_P r' = beta at r = 0; beta = atan(-v/u). */
    const double beta_p = atan(-v_mps / u_mps);
    const double c2 = WAKE_C2;
    /* Yasukawa & Yoshimura (2015): (1 - w_P)/(1 - w_P0) =
     * 1 + [1 - exp(-C1 |beta_P|)] (C2 - 1) -- the bracket closes before
     * (C2 - 1) (some transcriptions misplace it). */
    const double ratio = 1 + (1 - exp(-WAKE_C1 * fabs(beta_p))) * (c2 - 1);
    return 1 - (1 - wake0) * ratio;
}

double zm_rudder_fujii_falpha(double aspect_ratio)
{
    /* Fujii & Tsuda (1961), as eq. for f_alpha in Yasukawa & Yoshimura (2015). */
    return 6.13 * aspect_ratio / (aspect_ratio + 2.25);
}

void zm_rudder_coeffs_resolve(const zm_rudder *r, const zm_hull *h, zm_rudder_coeffs *out)
{
    const double L = h->lpp_m;
    const double cb = cb_pp(h);
    const double cbbl = cb * h->beam_m / L;

    /* Kijima et al. (1990): 1 - t_R = 0.28 C_B + 0.55 (as quoted by
     * later MMG papers; not verified against the original; KVLCC2 gives 0.223 against the measured
     * 0.387). */
    out->t_r = keep_or(r->t_r, 1 - (0.28 * cb + 0.55));
    /* Quadvlieg (2013, Manoeuvring criteria: more than IMO A.751 requirements
     * alone) a_H = 0.627 C_B - 0.153, as transcribed in nikpau/mmgdynamics
     * calibrate(); KVLCC2 gives 0.355 against the measured 0.312. */
    double a_h = 0.627 * cb - 0.153;
    out->a_h = keep_or(r->a_h, a_h > 0 ? a_h : 0);
    /* Aoki et al. (2006) x'_H = -0.45 (same transcription; KVLCC2 -0.464). */
    out->x_h_ratio = keep_or(r->x_h_ratio, -0.45);
    out->gamma_r_minus = keep_or(r->gamma_r, GAMMA_R_NEG);
    out->gamma_r_plus = keep_or(r->gamma_r, GAMMA_R_POS);
    /* Kijima et al. (1990) eps = -156.5 (C_B B/L)^2 + 41.6 C_B B/L - 1.76
     * (transcribed in nikpau/mmgdynamics; [VERIFY]); KVLCC2 gives 0.974
     * against 1.09. The parabola has no meaning outside its data (it turns
     * negative below C_B B/L ~ 0.05): limited to [0.6, 1.2], and
     * zm_manoeuvring_check warns there. */
    double eps = -156.5 * cbbl * cbbl + 41.6 * cbbl - 1.76;
    eps = eps < 0.6 ? 0.6 : eps > 1.2 ? 1.2 : eps;
    out->epsilon = keep_or(r->epsilon, eps);
    /* kappa and l'_R: KVLCC2 (Yasukawa & Yoshimura 2015) as typical.
     * Kijima's (1990) inflow model has another form, so no regression of the
     * MMG kappa is available from it; l'_R enters only with r' != 0. */
    out->kappa = keep_or(r->kappa, 0.50);
    out->l_r_ratio = keep_or(r->l_r_ratio, -0.710);
    /* x'_R = -0.5 in the MMG standard method. */
    out->x_r_m = keep_or(r->x_m, -0.5 * L);
    out->aspect = r->span_m * r->span_m / r->area_m2;
    out->f_alpha = zm_rudder_fujii_falpha(out->aspect);
    out->count = h->screws >= 2 ? h->screws : 1;
}

void zm_rudder_forces(const zm_rudder *r, const zm_hull *h, double rho_kg_m3, double u_mps,
                      double v_mps, double prop_d_m, double wake_p, double kt, double J,
                      double rudder_rad, zm_force *out)
{
    zm_rudder_coeffs c;
    zm_rudder_coeffs_resolve(r, h, &c);
    const double L = h->lpp_m;

    /* eta = D_P/H_R, the part of the rudder in the slipstream (at most 1). */
    double eta = prop_d_m > 0 ? prop_d_m / r->span_m : 0;
    if (eta > 1)
        eta = 1;
    /* Slipstream factor 1 + kappa (sqrt(1 + 8 K_T/(pi J^2)) - 1): momentum
     * theory; left out without thrust loading, the root kept real for a
     * propeller braking (K_T < 0) at high J. */
    double slip = 1;
    if (J > 0) {
        double s = 1 + 8 * kt / (PI * J * J);
        slip = 1 + c.kappa * (sqrt(s > 0 ? s : 0) - 1);
    }
    /* u_R = eps u (1 - w_P) sqrt(eta slip^2 + (1 - eta)), Yasukawa &
     * Yoshimura (2015) eq. for u_R. */
    const double u_r = c.epsilon * u_mps * (1 - wake_p) * sqrt(eta * slip * slip + (1 - eta));
    /* v_R = U gamma_R beta_R, beta_R = beta - l'_R r' = beta at r = 0,
     * beta = atan(-v/u) (atan2 keeps it finite at u = 0). */
    const double U = sqrt(u_mps * u_mps + v_mps * v_mps);
    const double beta = U > 0 ? atan2(-v_mps, u_mps) : 0;
    const double gamma = beta < 0 ? c.gamma_r_minus : c.gamma_r_plus;
    const double v_r = U * gamma * beta;
    /* alpha_R = delta - atan(v_R/u_R); F_N = 1/2 rho A_R U_R^2 f_alpha
     * sin(alpha_R). */
    const double alpha = rudder_rad - atan2(v_r, u_r);
    const double fn =
        0.5 * rho_kg_m3 * r->area_m2 * (u_r * u_r + v_r * v_r) * c.f_alpha * sin(alpha);
    const double sd = sin(rudder_rad), cd = cos(rudder_rad);
    const double n = (double)c.count;
    /* X_R = -(1 - t_R) F_N sin(delta), Y_R = -(1 + a_H) F_N cos(delta),
     * N_R = -(x_R + a_H x_H) F_N cos(delta). */
    out->x_n = -n * (1 - c.t_r) * fn * sd;
    out->y_n = -n * (1 + c.a_h) * fn * cd;
    out->mz_nm = -n * (c.x_r_m + c.a_h * c.x_h_ratio * L) * fn * cd;
}

int zm_manoeuvring_check(const zm_hull *h, zm_warnings *w)
{
    const double d = zm_hull_mean_draught(h);
    if (!finite_pos(h->lpp_m)) {
        zm_warn(w, "manoeuvring: lpp_m must be positive, got %g", h->lpp_m);
        return ZM_EINVAL;
    }
    if (!finite_pos(h->beam_m)) {
        zm_warn(w, "manoeuvring: beam_m must be positive, got %g", h->beam_m);
        return ZM_EINVAL;
    }
    if (!finite_pos(h->draught_fore_m) || !finite_pos(h->draught_aft_m)) {
        zm_warn(w, "manoeuvring: draught_fore_m and draught_aft_m must be positive, got %g, %g",
                h->draught_fore_m, h->draught_aft_m);
        return ZM_EINVAL;
    }
    if (!finite_pos(h->displacement_m3)) {
        zm_warn(w, "manoeuvring: displacement_m3 must be positive, got %g", h->displacement_m3);
        return ZM_EINVAL;
    }
    const double lb = h->lpp_m / h->beam_m, bd = h->beam_m / d, cb = cb_pp(h);
    if (lb < LB_MIN || lb > LB_MAX)
        zm_warn(w, "manoeuvring: L/B = %.2f outside the regression range %.1f-%.1f", lb, LB_MIN,
                LB_MAX);
    if (bd < BD_MIN || bd > BD_MAX)
        zm_warn(w, "manoeuvring: B/d = %.2f outside the regression range %.1f-%.1f", bd, BD_MIN,
                BD_MAX);
    if (cb < CB_MIN || cb > CB_MAX)
        zm_warn(w, "manoeuvring: C_B (on Lpp) = %.3f outside the regression range %.2f-%.2f", cb,
                CB_MIN, CB_MAX);
    if (cb / lb < CBBL_MIN || cb / lb > CBBL_MAX)
        zm_warn(w, "manoeuvring: C_B B/L = %.3f outside the regression range %.3f-%.3f",
                cb / lb, CBBL_MIN, CBBL_MAX);
    const double trim = fabs(h->draught_aft_m - h->draught_fore_m) / d;
    if (trim > TRIM_MAX)
        zm_warn(w, "manoeuvring: trim %.0f %% of the mean draught; the regressions are for even "
                   "keel", 100 * trim);
    if (h->screws > 2)
        zm_warn(w, "manoeuvring: %d screws; the rudder model is for one or two", h->screws);
    return ZM_OK;
}

int zm_rudder_check(const zm_rudder *r, const zm_hull *h, zm_error *err)
{
    if (!finite_pos(r->area_m2))
        return zm_error_set(err, ZM_EINVAL, "rudder area_m2 must be positive, got %g", r->area_m2);
    if (!finite_pos(r->span_m))
        return zm_error_set(err, ZM_EINVAL, "rudder span_m must be positive, got %g", r->span_m);
    if (!finite_pos(h->lpp_m))
        return zm_error_set(err, ZM_EINVAL, "hull lpp_m must be positive, got %g", h->lpp_m);
    if (zm_is_set(r->x_m) && !(r->x_m < 0 && r->x_m >= -0.6 * h->lpp_m))
        return zm_error_set(err, ZM_EINVAL,
                            "rudder x_m must lie abaft midship within the hull (-0.6 Lpp to 0), "
                            "got %g m for Lpp %g m",
                            r->x_m, h->lpp_m);
    if (!(r->max_angle_rad > 0 && r->max_angle_rad < PI / 2))
        return zm_error_set(err, ZM_EINVAL, "rudder max_angle_rad must be in (0, pi/2), got %g",
                            r->max_angle_rad);
    /* Set coefficients: NaN means unset, so only infinities and values
     * outside their physical bounds are refused. */
    const struct {
        const char *name;
        double value, lo, hi;
    } c[] = {
        {"t_r", r->t_r, 0, 1},           {"a_h", r->a_h, 0, 2},
        {"x_h_ratio", r->x_h_ratio, -1, 0}, {"gamma_r", r->gamma_r, 0, 2},
        {"epsilon", r->epsilon, 0.1, 2},  {"kappa", r->kappa, 0, 2},
        {"l_r_ratio", r->l_r_ratio, -2, 0},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        double x = c[i].value;
        if (zm_is_set(x) && !(x >= c[i].lo && x <= c[i].hi))
            return zm_error_set(err, ZM_EINVAL, "rudder %s must be in [%g, %g], got %g",
                                c[i].name, c[i].lo, c[i].hi, x);
    }
    return ZM_OK;
}
