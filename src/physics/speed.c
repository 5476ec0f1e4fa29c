/* The speed core: steady balance of surge, sway and yaw (PRESTAT,
 * Szelangiewicz & Zelazny) for speed through water, drift and rudder angle,
 * with the propeller (B-series) and the engine's mode and load diagram.
 * SPDX-License-Identifier: MIT */
#include "zermelo/speed.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <string.h>

#include "zermelo/manoeuvring.h"
#include "zermelo/propeller.h"
#include "zermelo/resistance.h"
#include "zermelo/waves.h"
#include "zermelo/wind.h"

/* Internal engine modes after conversion of the user's setting. */
enum { MODE_REVS, MODE_POWER, MODE_LIMIT };

/* Tolerances. Speed to 1e-6 m/s (far below the 0.05 kn the router cares
 * about); lateral balance to 1e-9 of the hull's dynamic-pressure scale. */
#define SPEED_TOL_MPS 1e-6
#define REV_TOL 1e-9
#define LATERAL_TOL 1e-9
#define U_MIN_MPS 0.05 /* below this the ship is said to make no headway */

typedef struct ctx {
    const zm_ship *ship;
    const zm_hull *h;
    const zm_windage *wnd;
    const zm_propeller *p;
    const zm_engine *e;
    zm_hull_derivatives der;
    zm_resistance_prop rprop;
    zm_water water;
    double n_props;
    /* weather in ship axes (u forward, v starboard) */
    double cur_u, cur_v;   /* current velocity */
    double air_u, air_v;   /* true wind velocity (towards) */
    double hs, t1, wave_rel;
    /* engine */
    int mode;
    double target; /* rev/s of the propeller (REVS) or brake power W (POWER) */
    int overload;
    /* per-speed state */
    double U;
    zm_force wave;
    zm_resistance res;
    zm_interaction ia;
    /* unknowns carried between evaluations */
    double beta, delta, n;
    /* outputs of the last evaluation */
    double J, kt, kq, wake, thrust, torque, power;
    zm_force wind, hull_f, rudder; /* hull_f: -R_calm + drift forces */
    double rel_wind_speed, rel_wind_angle;
    int evals;
    int fail;
    zm_warnings *warn;
    zm_error *err;
} ctx;

static double wrap_pi(double a)
{
    a = fmod(a + M_PI, 2 * M_PI);
    if (a < 0)
        a += 2 * M_PI;
    return a - M_PI;
}

/* Propeller at revolutions n [rev/s], surge u, sway v: open-water point with
 * the wake in drift; thrust [N] and brake power [W] of all propellers. */
static int propeller_state(ctx *c, double n, double u, double v)
{
    double w = zm_wake_in_drift(c->ia.wake, u, v);
    double va = u * (1 - w);
    double D = c->p->diameter_m;
    double J = n > 0 ? va / (n * D) : 0;
    zm_open_water ow;
    int rc = zm_propeller_open_water(c->p, J, va, n, c->water.nu_m2_s, &ow, c->warn, c->err);
    if (rc)
        return rc;
    double rho = c->water.rho_kg_m3;
    c->J = J;
    c->kt = ow.kt;
    c->kq = ow.kq;
    c->wake = w;
    /* T = rho n^2 D^4 K_T; behind the hull Q = rho n^2 D^5 K_Q / eta_R;
     * P_B = 2 pi n Q / eta_S (the open-water relations of the B-series,
     * Oosterveld & van Oossanen 1975; eta_R of Holtrop 1984). */
    c->thrust = c->n_props * rho * n * n * pow(D, 4) * ow.kt;
    c->torque = rho * n * n * pow(D, 5) * ow.kq / c->ia.eta_r;
    c->power = c->n_props * 2 * M_PI * n * c->torque / c->e->shaft_efficiency;
    return ZM_OK;
}

/* Brake power minus the target of the current mode, as a function of n. */
static double power_residual(double n, void *params)
{
    ctx *c = params;
    double u = c->U * cos(c->beta), v = c->U * sin(c->beta);
    if (propeller_state(c, n, u, v)) {
        c->fail = 1;
        return 0;
    }
    double target = c->target;
    if (c->mode == MODE_LIMIT)
        target = zm_engine_max_power(c->e, n * c->e->gear_ratio, c->overload, NULL);
    return c->power - target;
}

/* Brent's method on [lo, hi] for f; returns ZM_ENOCONV if no sign change. */
static int brent(double (*f)(double, void *), ctx *c, double lo, double hi, double tol,
                 double *root)
{
    gsl_function F = {f, c};
    double flo = f(lo, c), fhi = f(hi, c);
    if (c->fail)
        return c->err && c->err->code ? c->err->code : ZM_ENOCONV;
    if (flo == 0) {
        *root = lo;
        return ZM_OK;
    }
    if (fhi == 0) {
        *root = hi;
        return ZM_OK;
    }
    if ((flo > 0) == (fhi > 0))
        return ZM_ERANGE;
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s)
        return zm_error_set(c->err, ZM_ENOMEM, "speed solver: out of memory");
    gsl_root_fsolver_set(s, &F, lo, hi);
    int status = GSL_CONTINUE;
    for (int it = 0; it < 100 && status == GSL_CONTINUE; it++) {
        if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS || c->fail)
            break;
        double a = gsl_root_fsolver_x_lower(s), b = gsl_root_fsolver_x_upper(s);
        status = gsl_root_test_interval(a, b, tol, 0);
    }
    *root = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    if (c->fail)
        return c->err && c->err->code ? c->err->code : ZM_ENOCONV;
    return status == GSL_SUCCESS ? ZM_OK : ZM_ENOCONV;
}

/* Lowest propeller revolutions worth trying at the current speed: those at
 * an advance ratio of 1.2 P/D, beyond the zero-thrust point of any B-series
 * screw (K_T = 0 near J = P/D). The open-water polynomials are meaningless
 * far beyond it (their J^3 terms dominate), so the root brackets stay inside. */
static double rev_floor(const ctx *c)
{
    double va = c->U * (1 - c->ia.wake);
    double jmax = 1.2 * fmax(c->p->pitch_ratio, 0.5);
    double n_mcr = c->e->mcr_rev_s / c->e->gear_ratio;
    return fmax(va / (jmax * c->p->diameter_m), 1e-3 * n_mcr);
}

/* Propeller revolutions for the engine mode at the current speed and drift. */
static int solve_revs(ctx *c)
{
    if (c->mode == MODE_REVS) {
        c->n = c->target;
        return ZM_OK;
    }
    double n_mcr = c->e->mcr_rev_s / c->e->gear_ratio;
    double n;
    int rc = brent(power_residual, c, rev_floor(c), 2.0 * n_mcr, REV_TOL * n_mcr, &n);
    if (rc == ZM_ERANGE)
        return zm_error_set(c->err, ZM_ENOCONV,
                            "no propeller revolutions up to twice the MCR revolutions give the "
                            "engine power at %.2f m/s",
                            c->U);
    if (rc)
        return rc;
    c->n = n;
    return ZM_OK;
}

/* Lateral forces for the current (U, beta, delta, n): fills c->wind,
 * c->water, c->rudder and returns Y, N. */
static int lateral_forces(ctx *c, double beta, double delta, double *Y, double *N)
{
    double u = c->U * cos(beta), v = c->U * sin(beta);
    int rc = propeller_state(c, c->n, u, v);
    if (rc)
        return rc;
    /* Relative wind: true wind minus the ship's velocity over ground, in ship
     * axes; "from" angle relative to the bow (ISO 15016:2015 Annex C). */
    double au = c->air_u - (u + c->cur_u), av = c->air_v - (v + c->cur_v);
    c->rel_wind_speed = hypot(au, av);
    c->rel_wind_angle = c->rel_wind_speed > 0 ? atan2(-av, -au) : 0;
    rc = zm_wind_loads(c->wnd, c->rel_wind_speed, c->rel_wind_angle, c->U, &c->wind, c->err);
    if (rc)
        return rc;
    zm_force_scale(&c->wind, c->ship->corrections.wind); /* ship.h: zm_corrections */
    zm_force drift;
    zm_hull_drift_forces(c->h, &c->der, c->water.rho_kg_m3, u, v, &drift);
    c->hull_f.x_n = -c->res.total_n + drift.x_n;
    c->hull_f.y_n = drift.y_n;
    c->hull_f.mz_nm = drift.mz_nm;
    zm_rudder_forces(&c->ship->rudder, c->h, c->water.rho_kg_m3, u, v, c->p->diameter_m,
                     c->wake, c->kt, c->J, delta, &c->rudder);
    *Y = c->hull_f.y_n + c->rudder.y_n + c->wind.y_n + c->wave.y_n;
    *N = c->hull_f.mz_nm + c->rudder.mz_nm + c->wind.mz_nm + c->wave.mz_nm;
    return ZM_OK;
}

/* Sway and yaw balance for drift and rudder angle at fixed U and n: Newton
 * with a finite-difference Jacobian (the forces are smooth and nearly linear
 * in beta and delta for the small angles of a straight course). */
static int solve_lateral_from(ctx *c, double b, double d);

static int solve_lateral(ctx *c)
{
    int rc = solve_lateral_from(c, c->beta, c->delta);
    if (rc == ZM_ENOCONV && (c->beta != 0 || c->delta != 0)) {
        /* the carried guess may lie in another basin: start straight */
        zm_error_clear(c->err);
        rc = solve_lateral_from(c, 0, 0);
    }
    return rc;
}

static int solve_lateral_from(ctx *c, double b, double d)
{
    if (c->U < U_MIN_MPS) {
        c->beta = c->delta = 0;
        double Y, N;
        return lateral_forces(c, 0, 0, &Y, &N);
    }
    const zm_hull *h = c->h;
    double q = 0.5 * c->water.rho_kg_m3 * h->lpp_m * zm_hull_mean_draught(h) * c->U * c->U;
    for (int it = 0; it < 30; it++) {
        double Y, N, Yb, Nb, Yd, Nd;
        int rc = lateral_forces(c, b, d, &Y, &N);
        if (rc)
            return rc;
        double ry = Y / q, rn = N / (q * h->lpp_m);
        if (fabs(ry) < LATERAL_TOL && fabs(rn) < LATERAL_TOL) {
            c->beta = b;
            c->delta = d;
            return ZM_OK;
        }
        const double hb = 1e-6, hd = 1e-6;
        if ((rc = lateral_forces(c, b + hb, d, &Yb, &Nb)) ||
            (rc = lateral_forces(c, b, d + hd, &Yd, &Nd)))
            return rc;
        double a11 = (Yb - Y) / (q * hb), a12 = (Yd - Y) / (q * hd);
        double a21 = (Nb - N) / (q * h->lpp_m * hb), a22 = (Nd - N) / (q * h->lpp_m * hd);
        double det = a11 * a22 - a12 * a21;
        if (!(fabs(det) > 1e-300))
            break;
        double db = (-ry * a22 + rn * a12) / det;
        double dd = (-rn * a11 + ry * a21) / det;
        /* Damp steps beyond 5 degrees: the hull polynomials are a small-angle fit. */
        double lim = 5 * M_PI / 180, big = fmax(fabs(db), fabs(dd));
        if (big > lim) {
            db *= lim / big;
            dd *= lim / big;
        }
        b += db;
        d += dd;
        if (fabs(b) > 1.2 || fabs(d) > 1.2)
            break;
    }
    return zm_error_set(c->err, ZM_ENOCONV,
                        "lateral balance (sway/yaw) did not converge at %.2f m/s: drift %.1f deg, "
                        "rudder %.1f deg",
                        c->U, b * 180 / M_PI, d * 180 / M_PI);
}

/* Everything that depends on speed alone: calm resistance, interaction
 * factors and wave loads (the expensive part: computed once per speed). */
static int set_speed(ctx *c, double U)
{
    c->U = U;
    const zm_ship *s = c->ship;
    int rc = zm_resistance_calm(c->h, s->resistance_method, s->resistance_curve, &c->water, U,
                                &c->res, c->warn, c->err);
    if (rc)
        return rc;
    /* ship.h zm_corrections: the solver's R_calm; the breakdown of
     * `zermelo resistance` stays the method's own */
    c->res.total_n *= s->corrections.calm_resistance;
    c->res.effective_power_w *= s->corrections.calm_resistance;
    /* Holtrop's w, t, eta_R contain C_F(Rn): evaluate them at 0.5 m/s or more
     * so that a ship at a standstill still gets finite factors. */
    zm_resistance_method im =
        s->resistance_method == ZM_RES_TABLE ? ZM_RES_HOLTROP1984 : s->resistance_method;
    rc = zm_holtrop_interaction(c->h, im, &c->water, &c->rprop, fmax(U, 0.5), &c->ia, c->warn,
                                c->err);
    if (rc)
        return rc;
    if (zm_is_set(s->interaction.wake))
        c->ia.wake = s->interaction.wake;
    if (zm_is_set(s->interaction.thrust_deduction))
        c->ia.thrust_deduction = s->interaction.thrust_deduction;
    if (zm_is_set(s->interaction.eta_r))
        c->ia.eta_r = s->interaction.eta_r;
    memset(&c->wave, 0, sizeof c->wave);
    if (c->hs > 0) {
        rc = zm_wave_loads(c->h, &c->water, &s->waves, U, c->hs, c->t1, c->wave_rel, &c->wave,
                           c->warn, c->err);
        if (rc)
            return rc;
        zm_force_scale(&c->wave, s->corrections.waves);
    }
    return ZM_OK;
}

/* Lateral balance and engine revolutions at the current speed: alternate
 * until the drift (which changes the wake, hence n) settles. */
static int balance_at_speed(ctx *c)
{
    for (int it = 0; it < 20; it++) {
        double b0 = c->beta, n0 = c->n;
        int rc = solve_revs(c);
        if (rc)
            return rc;
        if ((rc = solve_lateral(c)))
            return rc;
        if (fabs(c->beta - b0) < 1e-10 && fabs(c->n - n0) <= 1e-10 * fmax(c->n, 1))
            return ZM_OK;
    }
    return ZM_OK; /* converged to the loop's resolution; residual checked by the caller */
}

/* Surge residual [N]: (1-t) T + hull + rudder + wind + waves. */
static double surge(ctx *c)
{
    return (1 - c->ia.thrust_deduction) * c->thrust + c->hull_f.x_n + c->rudder.x_n + c->wind.x_n +
           c->wave.x_n;
}

static double surge_of_speed(double U, void *params)
{
    ctx *c = params;
    c->evals++;
    if (c->fail)
        return 0;
    if (set_speed(c, U) || balance_at_speed(c)) {
        c->fail = 1;
        return 0;
    }
    return surge(c);
}

static double surge_of_revs(double n, void *params)
{
    ctx *c = params;
    c->evals++;
    if (c->fail)
        return 0;
    c->mode = MODE_REVS;
    c->target = n;
    if (balance_at_speed(c)) {
        c->fail = 1;
        return 0;
    }
    return surge(c);
}

/* Surge residual at U, with failures (lateral balance not held) reported
 * through *ok instead of aborting. */
static double try_surge(ctx *c, double U, int *ok)
{
    c->fail = 0;
    double g = surge_of_speed(U, c);
    *ok = !c->fail;
    c->fail = 0;
    return g;
}

/* Speed where surge balances for the current engine mode. *headway = 0 if
 * no speed from U_MIN_MPS up balances (or the ship cannot hold its heading
 * at the speeds where it would: in heavy beam seas the lateral balance
 * fails at low speed before the surge balance does). */
static int solve_speed(ctx *c, double U_guess, int *headway)
{
    *headway = 1;
    int ok;
    /* A first point where the lateral balance holds, tried outward from the
     * guess. */
    static const double tries[] = {1.0, 0.8, 1.25, 0.6, 1.5, 0.45, 0.3, 0.2, 0.12};
    double U0 = 0, g0 = 0;
    int found = 0;
    for (size_t i = 0; i < sizeof tries / sizeof tries[0] && !found; i++) {
        U0 = fmax(tries[i] * U_guess, U_MIN_MPS);
        g0 = try_surge(c, U0, &ok);
        found = ok;
    }
    if (!found) {
        *headway = 0;
        zm_error_clear(c->err);
        return ZM_OK;
    }
    double lo, hi;
    if (g0 > 0) {
        /* expand upwards; where the lateral balance fails above, bisect back */
        lo = U0;
        hi = 1.3 * U0;
        int k = 0;
        for (; k < 40; k++) {
            double ghi = try_surge(c, hi, &ok);
            if (!ok) {
                hi = 0.5 * (lo + hi);
                continue;
            }
            if (ghi < 0)
                break;
            lo = hi;
            hi *= 1.3;
        }
        if (k == 40)
            return zm_error_set(c->err, ZM_ENOCONV, "no speed balances thrust below %.1f m/s", hi);
    } else {
        /* go down until the surge force turns positive */
        hi = U0;
        lo = U0;
        for (;;) {
            if (lo <= U_MIN_MPS) {
                *headway = 0;
                zm_error_clear(c->err);
                return ZM_OK;
            }
            lo = fmax(0.7 * lo, U_MIN_MPS);
            double glo = try_surge(c, lo, &ok);
            if (!ok) {
                /* Cannot steer at this lower speed. The surge force may
                 * still turn positive between it and hi, where the rudder
                 * holds the heading: bisection for such a speed (the
                 * lateral balance holds from some speed up), to 2^-12 of
                 * the step; none, no steady state. (With the step alone,
                 * 54 of 66 heavy-weather pieces of the demo voyage where
                 * the response model found a balance at 25-33 deg of
                 * rudder were "no steady state" here, and balanced when
                 * the search started at the model's speed.) */
                double fail = lo;
                int pos = 0;
                for (int k = 0; k < 12 && !pos; k++) {
                    double mid = 0.5 * (fail + hi), gm = try_surge(c, mid, &ok);
                    if (!ok)
                        fail = mid;
                    else if (gm > 0)
                        pos = 1, lo = mid;
                    else
                        hi = mid;
                }
                if (!pos) {
                    *headway = 0;
                    zm_error_clear(c->err);
                    return ZM_OK;
                }
                break;
            }
            if (glo > 0)
                break;
            hi = lo;
        }
    }
    double U;
    c->fail = 0;
    int rc = brent(surge_of_speed, c, lo, hi, SPEED_TOL_MPS, &U);
    if (rc)
        return rc == ZM_ERANGE ? zm_error_set(c->err, ZM_ENOCONV, "speed root not bracketed") : rc;
    /* Leave the context at the root. */
    surge_of_speed(U, c);
    return c->fail ? ZM_ENOCONV : ZM_OK;
}

/* Engine revolutions (engine side) of the current state. */
static double engine_rev(const ctx *c) { return c->n * c->e->gear_ratio; }

/* Re-evaluates the converged state with warnings enabled, so that the
 * result warns about what holds at the answer (e.g. a propeller working
 * outside its series), not about the solver's trial points. */
static void collect_warnings(ctx *c, zm_warnings *w)
{
    int mode = c->mode;
    double target = c->target;
    c->mode = MODE_REVS; /* at the converged revolutions: no bracketing */
    c->target = c->n;
    c->warn = w;
    if (!set_speed(c, c->U))
        balance_at_speed(c);
    c->warn = NULL;
    c->mode = mode;
    c->target = target;
    zm_error_clear(c->err);
}

static void fill_result(ctx *c, double heading, zm_speed_result *r)
{
    collect_warnings(c, &r->warnings);
    r->stw_mps = c->U;
    r->heading_rad = heading;
    r->drift_rad = c->beta;
    r->rudder_rad = c->delta;
    r->prop_rev_s = c->n;
    r->engine_rev_s = engine_rev(c);
    r->power_w = c->power;
    r->fuel_kg_s = zm_engine_fuel_rate(c->e, c->power);
    r->thrust_n = c->thrust;
    r->torque_nm = c->torque;
    r->advance_ratio = c->J;
    r->kt = c->kt;
    r->kq = c->kq;
    r->wake = c->wake;
    r->thrust_deduction = c->ia.thrust_deduction;
    r->eta_r = c->ia.eta_r;
    r->resistance_calm_n = c->res.total_n;
    r->rel_wind_speed_mps = c->rel_wind_speed;
    r->rel_wind_angle_rad = c->rel_wind_angle;
    r->rel_wave_angle_rad = c->wave_rel;
    r->wave = c->wave;
    r->wind = c->wind;
    r->water = c->hull_f;
    r->rudder = c->rudder;
    r->iterations = c->evals;
    /* over ground: water velocity along heading+drift plus current */
    double u = c->U * cos(c->beta), v = c->U * sin(c->beta);
    double gu = u + c->cur_u, gv = v + c->cur_v;
    r->sog_mps = hypot(gu, gv);
    double east = gu * sin(heading) + gv * cos(heading);
    double north = gu * cos(heading) - gv * sin(heading);
    double cog = atan2(east, north);
    r->cog_rad = cog < 0 ? cog + 2 * M_PI : cog;
}

static int setup(ctx *c, const zm_speed_request *req, double heading, zm_warnings *warn,
                 zm_error *err)
{
    memset(c, 0, sizeof *c);
    const zm_ship *s = req->ship;
    const zm_condition *cond = &s->cond[req->condition];
    c->ship = s;
    c->h = &cond->hull;
    c->wnd = &cond->windage;
    c->p = &s->propeller;
    c->e = &s->engine;
    c->water = s->water;
    c->n_props = cond->hull.screws > 1 ? cond->hull.screws : 1;
    c->warn = warn;
    c->err = err;
    zm_hull_derivatives_estimate(c->h, &s->derivatives, &c->der);
    c->rprop.diameter_m = s->propeller.diameter_m;
    c->rprop.area_ratio = s->propeller.area_ratio;
    c->rprop.pitch_ratio = s->propeller.pitch_ratio;
    /* Weather into ship axes: x along (sin psi, cos psi) in (east, north),
     * y along (cos psi, -sin psi). */
    double sp = sin(heading), cp = cos(heading);
    const zm_sea_state *sea = &req->sea;
    c->cur_u = sea->current_east_mps * sp + sea->current_north_mps * cp;
    c->cur_v = sea->current_east_mps * cp - sea->current_north_mps * sp;
    double we = -sea->wind_speed_mps * sin(sea->wind_from_rad);
    double wn = -sea->wind_speed_mps * cos(sea->wind_from_rad);
    double hf = zm_wind_height_factor(10.0, c->wnd->wind_height_m > 0 ? c->wnd->wind_height_m : 10);
    c->air_u = hf * (we * sp + wn * cp);
    c->air_v = hf * (we * cp - wn * sp);
    c->hs = sea->hs_m;
    c->t1 = sea->t1_s;
    c->wave_rel = wrap_pi(sea->wave_from_rad - heading);
    return ZM_OK;
}

/* Internal mode and target from a user setting (not ZM_MODE_SPEED). */
static int set_mode(ctx *c, const zm_engine_setting *set)
{
    const zm_engine *e = c->e;
    c->overload = set->overload;
    switch (set->mode) {
    case ZM_MODE_REVS:
        c->mode = MODE_REVS;
        c->target = set->value / e->gear_ratio;
        return ZM_OK;
    case ZM_MODE_POWER:
        c->mode = MODE_POWER;
        c->target = set->value;
        return ZM_OK;
    case ZM_MODE_FUEL:
    case ZM_MODE_SFOC: {
        double P;
        int rc = set->mode == ZM_MODE_FUEL
                     ? zm_engine_power_for_fuel_rate(e, set->value, &P, c->err)
                     : zm_engine_power_for_sfoc(e, set->value, &P, c->err);
        if (rc)
            return rc;
        c->mode = MODE_POWER;
        c->target = P;
        return ZM_OK;
    }
    case ZM_MODE_SPEED: break;
    }
    return zm_error_set(c->err, ZM_EINVAL, "engine mode %d not usable here", (int)set->mode);
}

/* One solve at a fixed heading. */
static int solve_heading(const zm_speed_request *req, double heading, zm_speed_result *res,
                         zm_error *err)
{
    ctx c;
    /* Intermediate states of the iteration (bracketing far from the root)
     * must not warn: warnings come from the final state only. */
    setup(&c, req, heading, NULL, err);
    const zm_engine *e = c.e;
    const zm_engine_setting *set = &req->engine;
    double n_mcr = e->mcr_rev_s / e->gear_ratio;
    /* Speed guess: a sixth-power law from the service speed is close enough
     * to bracket the root. */
    double U_guess = req->ship->service_speed_mps > 0 ? req->ship->service_speed_mps : 7.0;
    c.overload = set->overload;
    int rc = ZM_OK, headway = 1;
    res->limit = ZM_LIMIT_NONE;
    res->status = ZM_SPEED_OK;

    if (set->mode == ZM_MODE_SPEED) {
        c.U = set->value;
        if ((rc = set_speed(&c, set->value)))
            return rc;
        double n;
        rc = brent(surge_of_revs, &c, rev_floor(&c), 3.0 * n_mcr, REV_TOL * n_mcr, &n);
        if (rc == ZM_ERANGE) {
            fill_result(&c, heading, res);
            res->status = ZM_SPEED_NOT_ATTAINABLE;
            res->limit = ZM_LIMIT_POWER;
            return ZM_OK;
        }
        if (rc)
            return rc;
        surge_of_revs(n, &c);
        if (c.fail)
            return ZM_ENOCONV;
        fill_result(&c, heading, res);
        zm_engine_limit lim = zm_engine_check(e, engine_rev(&c), c.power, set->overload);
        if (lim != ZM_LIMIT_NONE) {
            res->status = ZM_SPEED_NOT_ATTAINABLE;
            res->limit = lim;
        }
    } else {
        if ((rc = set_mode(&c, set)))
            return rc;
        if ((rc = solve_speed(&c, U_guess, &headway)))
            return rc;
        /* Load diagram: if the point lies outside the allowed range, sail on
         * the limit instead (revolutions capped, or power on the limit line). */
        zm_engine_limit lim =
            headway ? zm_engine_check(e, engine_rev(&c), c.power, set->overload) : ZM_LIMIT_NONE;
        if (lim == ZM_LIMIT_REVS) {
            c.mode = MODE_REVS;
            c.target = zm_engine_max_rev(e, set->overload) / e->gear_ratio;
            if ((rc = solve_speed(&c, c.U, &headway)))
                return rc;
            res->limit = ZM_LIMIT_REVS;
            if (headway && zm_engine_check(e, engine_rev(&c), c.power, set->overload) !=
                               ZM_LIMIT_NONE)
                lim = ZM_LIMIT_POWER; /* capped revolutions still too much power */
        }
        if (lim != ZM_LIMIT_NONE && lim != ZM_LIMIT_REVS) {
            c.mode = MODE_LIMIT;
            if ((rc = solve_speed(&c, c.U, &headway)))
                return rc;
            zm_engine_max_power(e, engine_rev(&c), set->overload, &res->limit);
            if (res->limit == ZM_LIMIT_NONE)
                res->limit = lim;
        }
        fill_result(&c, heading, res);
        if (res->limit != ZM_LIMIT_NONE)
            res->status = ZM_SPEED_ENGINE_LIMIT;
        if (!headway) {
            res->status = ZM_SPEED_NOT_ATTAINABLE;
            res->stw_mps = 0;
            res->sog_mps = hypot(c.cur_u, c.cur_v);
            zm_warn(&res->warnings,
                    "no steady state on this heading: thrust cannot overcome the resistance, or "
                    "drift and rudder cannot hold the heading at the speeds where it could");
        }
    }
    if (fabs(res->rudder_rad) > req->ship->rudder.max_angle_rad &&
        res->status != ZM_SPEED_NOT_ATTAINABLE)
        res->status = ZM_SPEED_RUDDER_LIMIT;
    if (fabs(res->drift_rad) > 15 * M_PI / 180)
        zm_warn(&res->warnings,
                "drift angle %.1f deg beyond the ~15 deg validity of the hull regressions",
                res->drift_rad * 180 / M_PI);
    return ZM_OK;
}

static int check_request(const zm_speed_request *req, zm_speed_result *res, zm_error *err)
{
    if (!req || !req->ship)
        return zm_error_set(err, ZM_EINVAL, "speed request without a ship");
    if (req->condition < 0 || req->condition >= req->ship->ncond)
        return zm_error_set(err, ZM_EINVAL, "loading condition index %d out of range 0-%d",
                            req->condition, req->ship->ncond - 1);
    int rc = zm_ship_require(req->ship, ZM_SHIP_PROPULSION, "the speed solver", err);
    if (rc)
        return rc;
    if (!isfinite(req->heading_rad))
        return zm_error_set(err, ZM_EINVAL, "heading must be finite");
    const zm_engine_setting *s = &req->engine;
    if (!isfinite(s->value) || s->value <= 0)
        return zm_error_set(err, ZM_EINVAL, "engine setting value must be positive, got %g",
                            s->value);
    return zm_sea_state_check(&req->sea, &res->warnings, err);
}

int zm_speed_solve(const zm_speed_request *req, zm_speed_result *res, zm_error *err)
{
    zm_init();
    memset(res, 0, sizeof *res);
    int rc = check_request(req, res, err);
    if (rc)
        return rc;
    double heading = req->heading_rad;
    if (!req->solve_track) {
        rc = solve_heading(req, heading, res, err);
    } else {
        /* Secant iteration on the heading so that the course over ground equals
         * the track (crab angle for current, wind and wave drift). */
        double track = req->heading_rad, h0 = track, h1;
        zm_speed_result r0;
        memset(&r0, 0, sizeof r0);
        if ((rc = solve_heading(req, h0, &r0, err)))
            goto out;
        double f0 = wrap_pi(r0.cog_rad - track);
        h1 = h0 - f0;
        *res = r0;
        for (int it = 0; it < 30 && fabs(f0) > 1e-9; it++) {
            memset(res, 0, sizeof *res);
            if ((rc = solve_heading(req, h1, res, err)))
                goto out;
            double f1 = wrap_pi(res->cog_rad - track);
            if (fabs(f1) <= 1e-9)
                break;
            double den = f1 - f0;
            double h2 = fabs(den) > 1e-15 ? h1 - f1 * (h1 - h0) / den : h1 - f1;
            h0 = h1;
            f0 = f1;
            h1 = h2;
            if (it == 29)
                rc = zm_error_set(err, ZM_ENOCONV, "no heading makes good the track %.2f deg",
                                  track * 180 / M_PI);
        }
        res->heading_rad = fmod(res->heading_rad + 4 * M_PI, 2 * M_PI);
    }
    if (!rc && req->want_calm) {
        zm_speed_request calm = *req;
        memset(&calm.sea, 0, sizeof calm.sea);
        calm.want_calm = 0;
        calm.solve_track = 0;
        zm_speed_result rc_res;
        rc = zm_speed_solve(&calm, &rc_res, err);
        if (!rc)
            res->calm_stw_mps = rc_res.stw_mps;
    }
out:
    if (rc) {
        res->status = ZM_SPEED_NO_CONVERGENCE;
        if (rc == ZM_ENOCONV && err && !err->msg[0])
            zm_error_set(err, rc, "speed solver did not converge");
    }
    return rc;
}

static int probe(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                 double stw_mps, const zm_force *ext, int limits, zm_speed_probe *out,
                 zm_error *err)
{
    zm_init();
    if (condition < 0 || condition >= ship->ncond)
        return zm_error_set(err, ZM_EINVAL, "loading condition index %d out of range", condition);
    if (!(stw_mps >= 0) || !isfinite(stw_mps))
        return zm_error_set(err, ZM_EINVAL, "probe speed must be >= 0, got %g", stw_mps);
    zm_speed_request req;
    memset(&req, 0, sizeof req);
    req.ship = ship;
    req.condition = condition;
    req.engine = *setting;
    zm_warnings warn = {0};
    ctx c;
    setup(&c, &req, 0, &warn, err);
    int rc = set_mode(&c, setting);
    if (rc)
        return rc;
    if ((rc = set_speed(&c, stw_mps)))
        return rc;
    c.wave.y_n = ext->y_n;
    c.wave.mz_nm = ext->mz_nm;
    if ((rc = balance_at_speed(&c)))
        return rc;
    /* Load-diagram limits at this speed, as the full solver applies them. */
    zm_engine_limit lim =
        limits ? zm_engine_check(c.e, engine_rev(&c), c.power, c.overload) : ZM_LIMIT_NONE;
    out->limit = ZM_LIMIT_NONE;
    if (lim == ZM_LIMIT_REVS) {
        c.mode = MODE_REVS;
        c.target = zm_engine_max_rev(c.e, c.overload) / c.e->gear_ratio;
        if ((rc = balance_at_speed(&c)))
            return rc;
        out->limit = ZM_LIMIT_REVS;
        lim = zm_engine_check(c.e, engine_rev(&c), c.power, c.overload) != ZM_LIMIT_NONE
                  ? ZM_LIMIT_POWER
                  : ZM_LIMIT_NONE;
    }
    if (lim != ZM_LIMIT_NONE && lim != ZM_LIMIT_REVS) {
        c.mode = MODE_LIMIT;
        if ((rc = balance_at_speed(&c)))
            return rc;
        zm_engine_max_power(c.e, engine_rev(&c), c.overload, &out->limit);
        if (out->limit == ZM_LIMIT_NONE)
            out->limit = lim;
    }
    out->surge_n = surge(&c) - c.wave.x_n;
    out->drift_rad = c.beta;
    out->rudder_rad = c.delta;
    out->prop_rev_s = c.n;
    out->power_w = c.power;
    out->thrust_n = c.thrust;
    return ZM_OK;
}

int zm_speed_probe_at(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                      double stw_mps, const zm_force *ext, zm_speed_probe *out, zm_error *err)
{
    return probe(ship, condition, setting, stw_mps, ext, 1, out, err);
}

int zm_speed_probe_free(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                        double stw_mps, const zm_force *ext, zm_speed_probe *out, zm_error *err)
{
    return probe(ship, condition, setting, stw_mps, ext, 0, out, err);
}

zm_engine_setting zm_speed_default_setting(const zm_ship *ship)
{
    zm_engine_setting s;
    s.mode = ZM_MODE_POWER;
    s.value = ship->engine.service_power_frac * ship->engine.mcr_power_w;
    s.overload = 0;
    return s;
}

const char *zm_speed_status_name(zm_speed_status s)
{
    switch (s) {
    case ZM_SPEED_OK: return "ok";
    case ZM_SPEED_ENGINE_LIMIT: return "engine limit";
    case ZM_SPEED_RUDDER_LIMIT: return "rudder limit";
    case ZM_SPEED_NOT_ATTAINABLE: return "not attainable";
    case ZM_SPEED_NO_CONVERGENCE: return "no convergence";
    }
    return "unknown";
}
