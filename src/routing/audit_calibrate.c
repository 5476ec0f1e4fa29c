/* Calibration of the ship's correction factors (zermelo/ship.h
 * zm_corrections) to the speeds a track reports: nonlinear least squares
 * with NLopt's BOBYQA, uncertainty from the Gauss-Newton covariance.
 * SPDX-License-Identifier: MIT */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/audit.h"
#include "zermelo/speed.h"

/* the ship file accepts factors in (0.2, 5) (ships/README.md) */
#define FACTOR_MIN 0.25
#define FACTOR_MAX 4.5

typedef struct fit_leg {
    zm_sea_state sea;
    double course_rad;
    zm_engine_setting setting;
    double v_reported;
    int use_stw;
} fit_leg;

typedef struct fit_ctx {
    zm_ship *ship; /* a shallow copy whose corrections the fit varies */
    int condition;
    fit_leg *legs;
    int n;
    int npar, par[ZM_AUDIT_NFACTORS]; /* which factors are free */
    double base[ZM_AUDIT_NFACTORS];
    int evaluations;
    int failed;
    zm_error err;
} fit_ctx;

static void set_factors(fit_ctx *c, const double *x)
{
    double f[ZM_AUDIT_NFACTORS];
    memcpy(f, c->base, sizeof f);
    for (int k = 0; k < c->npar; k++)
        f[c->par[k]] = x[k];
    c->ship->corrections.calm_resistance = f[0];
    c->ship->corrections.wind = f[1];
    c->ship->corrections.waves = f[2];
}

/* residuals V_model - V_reported at factors x */
static int residuals(fit_ctx *c, const double *x, double *res)
{
    set_factors(c, x);
    c->evaluations++;
    for (int i = 0; i < c->n; i++) {
        const fit_leg *L = &c->legs[i];
        zm_speed_request q;
        memset(&q, 0, sizeof q);
        q.ship = c->ship;
        q.condition = c->condition;
        q.sea = L->sea;
        q.heading_rad = L->course_rad;
        q.solve_track = 1;
        q.engine = L->setting;
        zm_speed_result r;
        int rc = zm_speed_solve(&q, &r, &c->err);
        double v;
        if (rc == ZM_ENOCONV || (rc == ZM_OK && r.status == ZM_SPEED_NOT_ATTAINABLE)) {
            zm_error_clear(&c->err);
            v = 0; /* no headway at these factors: as far from any report as it gets */
        } else if (rc)
            return rc;
        else
            v = L->use_stw ? r.stw_mps : r.sog_mps;
        res[i] = v - L->v_reported;
    }
    return ZM_OK;
}

static double objective(unsigned npar, const double *x, double *grad, void *data)
{
    (void)npar;
    (void)grad; /* BOBYQA is derivative-free */
    fit_ctx *c = data;
    double *res = malloc((size_t)c->n * sizeof *res);
    if (!res) {
        c->failed = zm_error_set(&c->err, ZM_ENOMEM, "calibration: out of memory");
        return HUGE_VAL;
    }
    int rc = residuals(c, x, res);
    double s = 0;
    for (int i = 0; i < c->n; i++)
        s += res[i] * res[i];
    free(res);
    if (rc) {
        c->failed = rc;
        return HUGE_VAL;
    }
    return s;
}

/* The legs of the fit: those audited at a reported setting with a
 * reported speed, in the weather the audit met; and which factors the
 * track informs (calm resistance always; wind and waves where some leg met
 * them). */
static void fit_legs(const zm_audit_report *r, fit_ctx *c)
{
    double max_wind = 0, max_hs = 0;
    for (int i = 0; i < r->nlegs; i++) {
        const zm_audit_leg *L = &r->legs[i];
        if (L->basis != ZM_AUDIT_POWER && L->basis != ZM_AUDIT_RPM)
            continue;
        double v = r->speed_is_stw ? L->stw_mps : L->sog_mps;
        if (isnan(v))
            continue;
        fit_leg *f = &c->legs[c->n++];
        const zm_leg *m = &L->model;
        memset(&f->sea, 0, sizeof f->sea);
        f->sea.hs_m = m->hs_m;
        f->sea.t1_s = m->t1_s;
        f->sea.wave_from_rad = m->wave_from_rad;
        f->sea.wind_speed_mps = m->wind_speed_mps;
        f->sea.wind_from_rad = m->wind_from_rad;
        f->sea.current_east_mps = m->current_east_mps;
        f->sea.current_north_mps = m->current_north_mps;
        f->course_rad = m->cog_rad;
        f->setting = L->setting;
        f->v_reported = v;
        f->use_stw = r->speed_is_stw;
        max_wind = fmax(max_wind, m->wind_speed_mps);
        max_hs = fmax(max_hs, m->hs_m);
    }
    c->par[c->npar++] = 0;
    if (max_wind > 2.0)
        c->par[c->npar++] = 1;
    if (max_hs > 0.5)
        c->par[c->npar++] = 2;
}

/* BOBYQA from x (the factors within [FACTOR_MIN, FACTOR_MAX]) to the
 * least-squares optimum, left in x with its sum of squares in *ssr. */
static int fit(fit_ctx *c, double *x, double *ssr, zm_error *err)
{
    double lb[ZM_AUDIT_NFACTORS], ub[ZM_AUDIT_NFACTORS];
    for (int k = 0; k < c->npar; k++) {
        lb[k] = FACTOR_MIN;
        ub[k] = FACTOR_MAX;
    }
    nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)c->npar);
    if (!opt)
        return zm_error_set(err, ZM_ENOMEM, "calibration: NLopt could not start");
    nlopt_set_lower_bounds(opt, lb);
    nlopt_set_upper_bounds(opt, ub);
    nlopt_set_min_objective(opt, objective, c);
    nlopt_set_xtol_abs1(opt, 3e-4); /* well below any sigma a track gives */
    nlopt_set_ftol_rel(opt, 1e-10);
    nlopt_set_maxeval(opt, 400);
    double step[ZM_AUDIT_NFACTORS] = {0.05, 0.2, 0.2};
    for (int k = 0; k < c->npar; k++)
        step[k] = c->par[k] == 0 ? 0.05 : 0.2;
    nlopt_set_initial_step(opt, step);
    *ssr = 0;
    nlopt_result nr = nlopt_optimize(opt, x, ssr);
    nlopt_destroy(opt);
    if (c->failed) {
        *err = c->err;
        return c->failed;
    }
    if (nr < 0)
        return zm_error_set(err, ZM_ENOCONV, "calibration: NLopt BOBYQA failed (code %d)", (int)nr);
    return ZM_OK;
}

/* The Jacobian of the residuals at x by central differences (step 0.01,
 * small against the factors' uncertainty, large against the solver's
 * tolerance), row-major n x npar. */
static int jacobian(fit_ctx *c, const double *x, double *jac, zm_error *err)
{
    const double h = 0.01;
    double *rp = malloc((size_t)c->n * sizeof *rp), *rm = malloc((size_t)c->n * sizeof *rm);
    if (!rp || !rm) {
        free(rp);
        free(rm);
        return zm_error_set(err, ZM_ENOMEM, "calibration: out of memory");
    }
    int rc = ZM_OK;
    for (int k = 0; k < c->npar && !rc; k++) {
        double xp[ZM_AUDIT_NFACTORS], xm[ZM_AUDIT_NFACTORS];
        memcpy(xp, x, sizeof xp);
        memcpy(xm, x, sizeof xm);
        xp[k] += h;
        xm[k] -= h;
        rc = residuals(c, xp, rp);
        if (!rc)
            rc = residuals(c, xm, rm);
        for (int i = 0; i < c->n && !rc; i++)
            jac[i * c->npar + k] = (rp[i] - rm[i]) / (2 * h);
    }
    free(rp);
    free(rm);
    if (rc)
        *err = c->err;
    return rc;
}

/* Standard errors and correlations from the covariance s^2 (J^T J)^-1,
 * s^2 = SSR / (n - p); a note in the method where J^T J is singular. */
static int covariance(const fit_ctx *c, const double *jac, double ssr, zm_audit_calibration *out,
                      zm_error *err)
{
    gsl_matrix *jtj = gsl_matrix_alloc((size_t)c->npar, (size_t)c->npar);
    if (!jtj)
        return zm_error_set(err, ZM_ENOMEM, "calibration: out of memory");
    for (int a = 0; a < c->npar; a++)
        for (int b = 0; b < c->npar; b++) {
            double s = 0;
            for (int i = 0; i < c->n; i++)
                s += jac[i * c->npar + a] * jac[i * c->npar + b];
            gsl_matrix_set(jtj, (size_t)a, (size_t)b, s);
        }
    zm_init();
    double s2 = ssr / (c->n - c->npar);
    int chol = gsl_linalg_cholesky_decomp1(jtj);
    if (chol == 0)
        chol = gsl_linalg_cholesky_invert(jtj);
    if (chol == 0) {
        for (int a = 0; a < c->npar; a++)
            out->sigma[c->par[a]] = sqrt(s2 * gsl_matrix_get(jtj, (size_t)a, (size_t)a));
        for (int a = 0; a < c->npar; a++)
            for (int b = 0; b < c->npar; b++)
                out->corr[c->par[a]][c->par[b]] = gsl_matrix_get(jtj, (size_t)a, (size_t)b) /
                                                  sqrt(gsl_matrix_get(jtj, (size_t)a, (size_t)a) *
                                                       gsl_matrix_get(jtj, (size_t)b, (size_t)b));
    } else {
        snprintf(out->method + strlen(out->method), sizeof out->method - strlen(out->method),
                 "; J^T J is singular: the factors are not separable on this track");
    }
    gsl_matrix_free(jtj);
    return ZM_OK;
}

int zm_audit_calibrate(const zm_audit_config *cfg, const zm_audit_report *r,
                       zm_audit_calibration *out, zm_error *err)
{
    memset(out, 0, sizeof *out);
    for (int k = 0; k < ZM_AUDIT_NFACTORS; k++)
        out->sigma[k] = NAN;
    out->before = cfg->ship->corrections;
    out->after = out->before;
    out->rms_before_mps = out->rms_after_mps = NAN;
    snprintf(out->method, sizeof out->method,
             "least squares on %s, NLopt BOBYQA; standard errors from s^2 (J^T J)^-1",
             r->speed_is_stw ? "speed through water" : "speed over ground");
    fit_ctx c;
    memset(&c, 0, sizeof c);
    c.condition = cfg->condition;
    c.legs = calloc((size_t)(r->nlegs > 0 ? r->nlegs : 1), sizeof *c.legs);
    c.ship = malloc(sizeof *c.ship);
    double *jac = NULL;
    int rc = ZM_OK;
    if (!c.legs || !c.ship) {
        rc = zm_error_set(err, ZM_ENOMEM, "calibration: out of memory");
        goto done;
    }
    *c.ship = *cfg->ship; /* shallow: tables stay the original's, read only */
    fit_legs(r, &c);
    out->nlegs = c.n;
    c.base[0] = out->before.calm_resistance;
    c.base[1] = out->before.wind;
    c.base[2] = out->before.waves;
    if (c.n <= c.npar + 1) {
        rc = zm_error_set(err, ZM_EINVAL,
                          "calibration needs more than %d legs with a reported setting (power or "
                          "rpm) and a reported speed; the track has %d",
                          c.npar + 1, c.n);
        goto done;
    }
    jac = malloc((size_t)c.n * (size_t)c.npar * sizeof *jac);
    if (!jac) {
        rc = zm_error_set(err, ZM_ENOMEM, "calibration: out of memory");
        goto done;
    }
    double x[ZM_AUDIT_NFACTORS];
    for (int k = 0; k < c.npar; k++)
        x[k] = fmin(fmax(c.base[c.par[k]], FACTOR_MIN), FACTOR_MAX);
    double s0 = objective((unsigned)c.npar, x, NULL, &c), ssr;
    if (c.failed) {
        rc = c.failed;
        *err = c.err;
        goto done;
    }
    out->rms_before_mps = sqrt(s0 / c.n);
    if ((rc = fit(&c, x, &ssr, err)))
        goto done;
    out->rms_after_mps = sqrt(ssr / c.n);
    if ((rc = jacobian(&c, x, jac, err)) || (rc = covariance(&c, jac, ssr, out, err)))
        goto done;
    for (int k = 0; k < c.npar; k++)
        out->fitted[c.par[k]] = 1;
    set_factors(&c, x);
    out->after = c.ship->corrections;
    out->evaluations = c.evaluations;
done:
    free(jac);
    free(c.legs);
    free(c.ship);
    return rc;
}
