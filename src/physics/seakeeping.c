/* Linear spectral analysis of ship motions in a short-crested sea: response
 * moments in encounter frequency over the closed-form transfer functions,
 * and the statistics of accelerations, deck wetness, slamming and propeller
 * emergence (Ochi 1964; Price & Bishop 1974). SPDX-License-Identifier: MIT */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "zermelo/seakeeping.h"
#include "zermelo/speed.h"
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

#define OMEGA_MIN 0.1
#define OMEGA_MAX 4.0
#define SPEED_MAX_MPS 40.0

int zm_seakeeping_config_default(const zm_ship *ship, int condition, zm_seakeeping_config *cfg,
                                 zm_error *err)
{
    if (!ship || condition < 0 || condition >= ship->ncond)
        return zm_error_set(err, ZM_EINVAL, "seakeeping: condition index %d out of range",
                            condition);
    const zm_condition *c = &ship->cond[condition];
    const zm_hull *h = &c->hull;
    memset(cfg, 0, sizeof *cfg);
    const zm_seakeeping_data *sk = &ship->seakeeping;
    double tn = sk->roll_period_s > 0 ? sk->roll_period_s : 0.0;
    double mu = zm_is_set(sk->roll_damping_viscous) ? sk->roll_damping_viscous : (double)NAN;
    int rc = zm_rao_model_init(&cfg->rao, h, &ship->water, tn, mu, (double)NAN, err);
    if (rc)
        return zm_error_prefix(err, "condition '%s': ", c->name);
    double L = h->lpp_m;
    cfg->spectrum = ship->waves.spectrum;
    cfg->spreading = ship->waves.spreading;
    cfg->x_fp_m = 0.5 * L;
    cfg->freeboard_fp_m = c->freeboard_fp_m;
    if (!(cfg->freeboard_fp_m > 0))
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: condition '%s' needs a positive freeboard_fp_m (got %g m)",
                            c->name, cfg->freeboard_fp_m);
    /* Ochi (1964): slamming judged at 0.1 L aft of the FP. */
    cfg->x_slam_m = zm_is_set(sk->slamming_x_m) ? sk->slamming_x_m : 0.4 * L;
    double tf = h->draught_fore_m, ta = h->draught_aft_m;
    cfg->draught_slam_m = ta + (tf - ta) * (cfg->x_slam_m + 0.5 * L) / L;
    /* assumed: aft deckhouse of a merchant ship, 0.4 L aft of midship */
    cfg->x_bridge_m = zm_is_set(sk->wheelhouse_x_m) ? sk->wheelhouse_x_m : -0.4 * L;
    cfg->h_bridge_m = sk->wheelhouse_height_m > 0       ? sk->wheelhouse_height_m
                      : c->windage.bridge_height_m > 0 ? c->windage.bridge_height_m
                                                       : 15.0;
    const zm_propeller *p = &ship->propeller;
    cfg->x_prop_m = zm_is_set(p->x_m) ? p->x_m : -0.48 * L;
    double shaft = p->shaft_height_m > 0 ? p->shaft_height_m : 0.5 * p->diameter_m + 0.1 * ta;
    double tp = ta + (tf - ta) * (cfg->x_prop_m + 0.5 * L) / L;
    cfg->prop_immersion_m = tp - shaft - 0.5 * p->diameter_m;
    if (!(cfg->prop_immersion_m > 0))
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: condition '%s': propeller tip immersion must be positive "
                            "(draught %g m - shaft height %g m - D/2 %g m)",
                            c->name, tp, shaft, 0.5 * p->diameter_m);
    return ZM_OK;
}

static inline double complex wave_at(double phase) { return cplx(cos(phase), sin(phase)); }

/* Response densities per unit wave amplitude squared at one (omega, direction). */
static void densities(const zm_seakeeping_config *cfg, double speed_mps, double omega,
                      double dir_rad, double d[ZM_SKM_COUNT])
{
    zm_rao_value r;
    if (cfg->table)
        zm_rao_table_eval(cfg->table, speed_mps, omega, dir_rad, &r);
    else
        zm_rao_eval(&cfg->rao, speed_mps, omega, dir_rad, &r);
    double we2 = r.omega_e * r.omega_e, k = omega * omega / ZM_G, kc = k * cos(dir_rad);
    double complex zfp = r.heave + cfg->x_fp_m * r.pitch;
    double complex zbr = r.heave + cfg->x_bridge_m * r.pitch;
    /* relative motion r(x) = z(x) - zeta(x), zeta(x) = exp(i k x cos rel) */
    double complex rfp = zfp - wave_at(kc * cfg->x_fp_m);
    double complex rsl = r.heave + cfg->x_slam_m * r.pitch - wave_at(kc * cfg->x_slam_m);
    double complex rpr = r.heave + cfg->x_prop_m * r.pitch - wave_at(kc * cfg->x_prop_m);
    double p;
    d[ZM_SKM_ROLL0] = r.roll * r.roll;
    d[ZM_SKM_PITCH0] = creal(r.pitch * conj(r.pitch));
    d[ZM_SKM_HEAVE0] = creal(r.heave * conj(r.heave));
    d[ZM_SKM_AFP4] = creal(zfp * conj(zfp)) * we2 * we2;
    d[ZM_SKM_ABR4] = creal(zbr * conj(zbr)) * we2 * we2;
    /* lateral specific force at height h, roll only: (g + h omega_e^2) |eta4|
     * (Lloyd 1989, "Seakeeping: ship behaviour in rough weather"; sway and
     * yaw neglected) */
    p = (ZM_G + cfg->h_bridge_m * we2) * r.roll;
    d[ZM_SKM_ALAT0] = p * p;
    p = creal(rfp * conj(rfp));
    d[ZM_SKM_RFP0] = p;
    d[ZM_SKM_RFP2] = p * we2;
    p = creal(rsl * conj(rsl));
    d[ZM_SKM_RSL0] = p;
    d[ZM_SKM_RSL2] = p * we2;
    p = creal(rpr * conj(rpr));
    d[ZM_SKM_RPR0] = p;
    d[ZM_SKM_RPR2] = p * we2;
}

/* Log-spaced frequencies with trapezoid weights (shared with the table). */
static void omega_node(int i, double *omega, double *w)
{
    double h = log(OMEGA_MAX / OMEGA_MIN) / (ZM_SK_NOMEGA - 1);
    double om = OMEGA_MIN * exp(h * i);
    /* d omega = omega h d i; half weight at the ends */
    *omega = om;
    *w = om * h * ((i == 0 || i == ZM_SK_NOMEGA - 1) ? 0.5 : 1.0);
}

int zm_seakeeping_moments(const zm_seakeeping_config *cfg, double speed_mps, double t1_s,
                          double rel_rad, double m[ZM_SKM_COUNT], zm_error *err)
{
    if (!(t1_s > 0) || t1_s > ZM_T1_MAX_S)
        return zm_error_set(err, t1_s > 0 ? ZM_ERANGE : ZM_EINVAL,
                            "seakeeping: wave period T1 must lie in (0, %g] s (got %g s)",
                            ZM_T1_MAX_S, t1_s);
    if (!(speed_mps >= 0) || speed_mps > SPEED_MAX_MPS)
        return zm_error_set(err, speed_mps >= 0 ? ZM_ERANGE : ZM_EINVAL,
                            "seakeeping: speed must lie in [0, %g] m/s (got %g m/s)",
                            SPEED_MAX_MPS, speed_mps);
    if (!isfinite(rel_rad))
        return zm_error_set(err, ZM_EINVAL, "seakeeping: relative wave heading is not finite");
    /* Component directions are fixed in ship axes, at multiples of
     * ZM_SK_DDIR_DEG from the bow, weighted by the spreading about the mean
     * direction and normalised: the same quadrature as the response table at
     * its nodes, and smooth in the mean direction between them. */
    const double ddir = ZM_SK_DDIR_DEG * M_PI / 180.0;
    const int ncomp = (int)lround(360.0 / ZM_SK_DDIR_DEG);
    double wdir[720];
    int kdir[720], nd = 0;
    double sum = 0;
    if (cfg->spreading == ZM_SPREADING_NONE) {
        wdir[0] = 1.0;
        nd = 1;
        sum = 1.0;
    } else {
        for (int kc = 0; kc < ncomp; kc++) {
            double wk = zm_spreading(cfg->spreading, kc * ddir - rel_rad) * ddir;
            if (wk > 0) {
                wdir[nd] = wk;
                kdir[nd++] = kc;
                sum += wk;
            }
        }
    }
    for (int q = 0; q < ZM_SKM_COUNT; q++)
        m[q] = 0;
    for (int i = 0; i < ZM_SK_NOMEGA; i++) {
        double om, wo;
        omega_node(i, &om, &wo);
        double s = zm_spectrum(cfg->spectrum, 1.0, t1_s, om) * wo / sum;
        for (int j = 0; j < nd; j++) {
            double d[ZM_SKM_COUNT], dir = nd == 1 && cfg->spreading == ZM_SPREADING_NONE
                                              ? rel_rad
                                              : kdir[j] * ddir;
            densities(cfg, speed_mps, om, dir, d);
            for (int q = 0; q < ZM_SKM_COUNT; q++)
                m[q] += wdir[j] * s * d[q];
        }
    }
    return ZM_OK;
}

void zm_sk_internal_densities(const zm_seakeeping_config *cfg, double speed_mps, double dir_rad,
                              double *dens)
{
    for (int i = 0; i < ZM_SK_NOMEGA; i++) {
        double om, wo;
        omega_node(i, &om, &wo);
        densities(cfg, speed_mps, om, dir_rad, dens + i * ZM_SKM_COUNT);
    }
}
void zm_sk_internal_omega(int i, double *omega, double *w) { omega_node(i, omega, w); }

static void rayleigh_event(double level, double m0, double m2, double extra, double *prob,
                           double *per_h)
{
    if (!(m0 > 0)) {
        *prob = 0;
        *per_h = 0;
        return;
    }
    /* P = exp(-level^2/(2 m0)) (Rayleigh amplitudes); Ochi's slamming adds the
     * velocity term in `extra`. Rate = zero up-crossings per hour times P:
     * 3600/(2 pi) sqrt(m2/m0) (Rice 1944). */
    *prob = exp(-level * level / (2.0 * m0) - extra);
    *per_h = 3600.0 / (2.0 * M_PI) * sqrt(m2 / m0) * *prob;
}

void zm_seakeeping_from_moments(const zm_seakeeping_config *cfg, double L, double hs_m,
                                const double m[ZM_SKM_COUNT], zm_seakeeping_values *out)
{
    double h2 = hs_m * hs_m;
    out->roll_sig_rad = 2.0 * sqrt(m[ZM_SKM_ROLL0] * h2);
    out->pitch_sig_rad = 2.0 * sqrt(m[ZM_SKM_PITCH0] * h2);
    out->heave_sig_m = 2.0 * sqrt(m[ZM_SKM_HEAVE0] * h2);
    out->acc_vert_fp_rms_mps2 = sqrt(m[ZM_SKM_AFP4] * h2);
    out->acc_vert_bridge_rms_mps2 = sqrt(m[ZM_SKM_ABR4] * h2);
    out->acc_lat_bridge_rms_mps2 = sqrt(m[ZM_SKM_ALAT0] * h2);
    rayleigh_event(cfg->freeboard_fp_m, m[ZM_SKM_RFP0] * h2, m[ZM_SKM_RFP2] * h2, 0.0,
                   &out->deck_wetness_prob, &out->deck_wetness_per_h);
    /* Ochi (1964): slam when the bow emerges and re-enters faster than
     * v_cr = 0.093 sqrt(g L). */
    double vcr = 0.093 * sqrt(ZM_G * L), m2 = m[ZM_SKM_RSL2] * h2;
    double extra = m2 > 0 ? vcr * vcr / (2.0 * m2) : 0.0;
    rayleigh_event(cfg->draught_slam_m, m[ZM_SKM_RSL0] * h2, m2, extra, &out->slamming_prob,
                   &out->slamming_per_h);
    rayleigh_event(cfg->prop_immersion_m, m[ZM_SKM_RPR0] * h2, m[ZM_SKM_RPR2] * h2, 0.0,
                   &out->propeller_emergence_prob, &out->propeller_emergence_per_h);
}

static int check_sea(const zm_sea_state *sea, double heading_rad, zm_error *err)
{
    if (!(sea->hs_m >= 0) || sea->hs_m > ZM_HS_MAX_M)
        return zm_error_set(err, sea->hs_m >= 0 ? ZM_ERANGE : ZM_EINVAL,
                            "seakeeping: significant wave height Hs must lie in [0, %g] m (got %g m)",
                            ZM_HS_MAX_M, sea->hs_m);
    if (!isfinite(heading_rad) || !isfinite(sea->wave_from_rad))
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: heading and wave direction must be finite (got %g, %g)",
                            heading_rad, sea->wave_from_rad);
    return ZM_OK;
}

int zm_seakeeping_evaluate(const zm_seakeeping_config *cfg, double speed_mps, double heading_rad,
                           const zm_sea_state *sea, const zm_criteria *c,
                           zm_seakeeping_result *out, zm_error *err)
{
    int rc = check_sea(sea, heading_rad, err);
    if (rc)
        return rc;
    double m[ZM_SKM_COUNT];
    /* relative direction the waves come from: 0 = ahead, + from starboard */
    double rel = sea->wave_from_rad - heading_rad;
    if ((rc = zm_seakeeping_moments(cfg, speed_mps, sea->t1_s, rel, m, err)))
        return rc;
    zm_seakeeping_values v;
    zm_seakeeping_from_moments(cfg, cfg->rao.L, sea->hs_m, m, &v);
    zm_criteria_apply(c, &v, out);
    out->extrapolated = 0;
    if (cfg->table && sea->hs_m > 0) {
        /* wave energy on the integration grid outside the table's frequencies */
        double lo, hi, out_e = 0, all_e = 0;
        zm_rao_table_range(cfg->table, &lo, &hi);
        for (int i = 0; i < ZM_SK_NOMEGA; i++) {
            double om, wo;
            omega_node(i, &om, &wo);
            double e = zm_spectrum(cfg->spectrum, 1.0, sea->t1_s, om) * wo;
            all_e += e;
            if (om < lo || om > hi)
                out_e += e;
        }
        out->extrapolated = out_e > 1e-3 * all_e;
    }
    return ZM_OK;
}

int zm_seakeeping_speed_reduction(const zm_ship *ship, int condition,
                                  const zm_seakeeping_config *cfg, const zm_sea_state *sea,
                                  double heading_rad, const zm_engine_setting *max_setting,
                                  int nsteps, const zm_criteria *c, zm_speed_reduction *out,
                                  zm_error *err)
{
    if (nsteps < 1 || nsteps > 1000)
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: speed reduction needs 1..1000 steps (got %d)", nsteps);
    if (!(max_setting->value > 0))
        return zm_error_set(err, ZM_EINVAL,
                            "seakeeping: the highest engine setting must be positive (got %g)",
                            max_setting->value);
    memset(out, 0, sizeof *out);
    for (int s = nsteps; s >= 1; s--) {
        zm_engine_setting set = *max_setting;
        set.value = max_setting->value * s / nsteps;
        double stw;
        if (set.mode == ZM_MODE_SPEED) {
            stw = set.value;
        } else {
            zm_speed_request q;
            memset(&q, 0, sizeof q);
            q.ship = ship;
            q.condition = condition;
            q.sea = *sea;
            q.heading_rad = heading_rad;
            q.engine = set;
            zm_speed_result r;
            int rc = zm_speed_solve(&q, &r, err);
            if (rc)
                return rc;
            if (r.status == ZM_SPEED_NOT_ATTAINABLE || r.status == ZM_SPEED_NO_CONVERGENCE)
                continue;
            stw = r.stw_mps;
        }
        zm_seakeeping_result res;
        int rc = zm_seakeeping_evaluate(cfg, stw, heading_rad, sea, c, &res, err);
        if (rc)
            return rc;
        out->setting = set;
        out->stw_mps = stw;
        out->result = res;
        int below = 1;
        for (int k = 0; k < ZM_CRIT_COUNT; k++)
            if (c->enabled[k] && res.status[k] == ZM_SK_DANGER)
                below = 0;
        if (below) {
            out->found = 1;
            return ZM_OK;
        }
    }
    return ZM_OK;
}
