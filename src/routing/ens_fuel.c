/* Least fuel by a deadline under an ensemble (ensemble_route.c,
 * ZM_ENS_MIN_FUEL): a minimum-fuel route's setting schedule recovered from
 * its legs, and a candidate sailed through a member at that schedule leg by
 * leg, with the router's reductions and waits.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ens_internal.h"
#include "route_plan.h"

/* What a leg sailed at a setting of `mode` shows of its value: the
 * governor holds it on every piece the load diagram does not cap (a
 * capped piece only lowers it), so the time-weighted mean of a leg where
 * nothing binds is the value itself. NAN for a mode without reductions. */
static double shown_value(const zm_leg *l, zm_engine_mode mode)
{
    double t = l->t_end_s - l->t_start_s;
    switch (mode) {
    case ZM_MODE_POWER: return l->power_w;
    case ZM_MODE_REVS: return l->prop_rev_s;
    case ZM_MODE_SPEED: return l->stw_mps;
    case ZM_MODE_FUEL: return t > 0 ? (l->fuel_kg - l->wait_fuel_kg) / t : (double)NAN;
    case ZM_MODE_SFOC: break;
    }
    return NAN;
}

int zm_ens_fitted_build(const zm_leg_evaluator *base, const zm_engine_setting *at,
                        zm_ens_candidate *k, zm_error *err)
{
    const zm_leg_config *cfg = zm_leg_evaluator_config(base);
    zm_leg_config c1 = *cfg;
    c1.settings[0] = *at;
    c1.nsettings = 1;
    c1.models = NULL; /* not cached: the value is the deadline's own (as route_fuel.c) */
    int rc = zm_leg_evaluator_create(&c1, &k->fitted_ev, err);
    if (rc)
        return rc;
    k->has_fitted = 1;
    k->fitted = *at;
    /* blocked at the value: the first of the evaluator's settings below it */
    k->fitted_fallback = cfg->nsettings - 1;
    for (int s = 0; s < cfg->nsettings; s++)
        if (cfg->settings[s].mode == at->mode && cfg->settings[s].value < at->value) {
            k->fitted_fallback = s;
            break;
        }
    return ZM_OK;
}

/* 1 when r reproduces leg l (its time, and its fuel less its wait's): to
 * the rounding of a re-summed leg, as zm_route_leg_setting judges (1 us,
 * 1e-9 of the fuel). */
static int reproduces(const zm_leg_result *r, const zm_leg *l)
{
    return r->block == ZM_BLOCK_NONE && fabs(r->leg.t_end_s - l->t_end_s) <= 1e-6 &&
           fabs(r->leg.fuel_kg - (l->fuel_kg - l->wait_fuel_kg)) <= 1e-9 * fmax(1, l->fuel_kg);
}

/* The fitted value of v's legs that no setting of evp reproduces
 * (setting[i] < 0): the largest value they show, an evaluator built for it,
 * each such leg checked against it. */
static int fit_unmatched(const zm_leg_evaluator *base, const zm_leg_evaluator *evp,
                         const zm_voyage *v, zm_ens_candidate *k, zm_error *err)
{
    const zm_leg_config *cfg = zm_leg_evaluator_config(base);
    double x = -INFINITY;
    for (int i = 0; i < v->nlegs; i++)
        if (k->setting[i] < 0)
            x = fmax(x, shown_value(&v->legs[i], cfg->settings[0].mode));
    if (!(x > 0 && isfinite(x)))
        return ZM_OK; /* nothing to fit: the legs stay unmatched */
    /* the mode and range of the setting just above the value */
    int above = 0;
    for (int s = 0; s < cfg->nsettings; s++)
        if (cfg->settings[s].mode == cfg->settings[0].mode && cfg->settings[s].value >= x)
            above = s;
    zm_engine_setting at = cfg->settings[above];
    at.value = x;
    int rc = zm_ens_fitted_build(base, &at, k, err);
    if (rc)
        return rc;
    zm_leg_evaluator *fe = NULL; /* the fitted evaluator through the planning member */
    if ((rc = zm_leg_evaluator_share(k->fitted_ev, zm_leg_evaluator_config(evp)->forecast, &fe,
                                     err)))
        return rc;
    for (int i = 0; i < v->nlegs && !rc; i++) {
        if (k->setting[i] >= 0)
            continue;
        const zm_leg *l = &v->legs[i];
        const zm_leg_request lq = {.lat1_deg = l->lat_start_deg,
                                   .lon1_deg = l->lon_start_deg,
                                   .lat2_deg = l->lat_end_deg,
                                   .lon2_deg = l->lon_end_deg,
                                   .t_depart_s = l->t_start_s,
                                   .setting = 0,
                                   .flags = ZM_LEG_MODEL_ONLY};
        zm_leg_result r;
        if ((rc = zm_leg_evaluate(fe, &lq, &r, err)))
            break;
        k->setting[i] = ZM_ENS_FITTED;
        if (!reproduces(&r, l))
            k->unmatched++;
    }
    zm_leg_evaluator_destroy(fe);
    return rc;
}

int zm_ens_schedule_of(const zm_leg_evaluator *base, const zm_leg_evaluator *evp,
                       const zm_voyage *v, zm_ens_candidate *k, zm_error *err)
{
    int n = v->nlegs, rc = ZM_OK;
    k->setting = malloc(((size_t)n + 1) * sizeof *k->setting);
    if (!k->setting)
        return zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
    for (int i = 0, hint = 0; i < n; i++) {
        if ((rc = zm_route_leg_setting(evp, &v->legs[i], NULL, hint, &k->setting[i], err)))
            return rc;
        if (k->setting[i] >= 0)
            hint = k->setting[i];
    }
    int any = 0;
    for (int i = 0; i < n; i++)
        any |= k->setting[i] < 0;
    if (any && (rc = fit_unmatched(base, evp, v, k, err)))
        return rc;
    for (int i = 0; i < n; i++) {
        int *s = &k->setting[i];
        if (*s == ZM_ENS_FITTED && !k->has_fitted) { /* no value: the previous leg's */
            k->unmatched++;
            *s = i > 0 ? k->setting[i - 1] : 0;
        }
        /* sailed below a blocked setting (not after a wait): one rung up
         * the ladder of the settings and the fitted value */
        const zm_leg *l = &v->legs[i];
        if (!l->reduced_because[0] || l->wait_s > 0)
            continue;
        if (*s == ZM_ENS_FITTED) /* the setting just above the value */
            *s = k->fitted_fallback > 0 ? k->fitted_fallback - 1 : ZM_ENS_FITTED;
        else if (k->has_fitted && *s == k->fitted_fallback)
            *s = ZM_ENS_FITTED;
        else if (*s > 0)
            *s -= 1;
    }
    return ZM_OK;
}

int zm_ens_sail_schedule(const zm_leg_evaluator *ev, const zm_leg_evaluator *fev,
                         const zm_ens_candidate *k, double t_depart_s, double max_wait_s,
                         double wait_step_s, zm_ens_replay *r, zm_voyage *keep, zm_error *err)
{
    const zm_wait_policy w = {wait_step_s > 0 ? wait_step_s : 3 * 3600.0,
                              max_wait_s > 0 ? max_wait_s : 0};
    zm_voyage v;
    memset(&v, 0, sizeof v);
    snprintf(v.name, sizeof v.name, "replay");
    double t = t_depart_s;
    int rc = ZM_OK;
    for (int i = 0; i + 1 < k->n && !rc; i++) {
        zm_leg_request lq = {.lat1_deg = k->lat_deg[i],
                             .lon1_deg = k->lon_deg[i],
                             .lat2_deg = k->lat_deg[i + 1],
                             .lon2_deg = k->lon_deg[i + 1],
                             .t_depart_s = t,
                             .setting = k->setting[i]};
        zm_leg_result res;
        res.block = ZM_BLOCK_NONE;
        if (lq.setting == ZM_ENS_FITTED) {
            /* at the value, as the plan's fitted legs (route_fuel.c: the
             * response model alone); blocked: the lower settings */
            lq.setting = 0;
            lq.flags = ZM_LEG_MODEL_ONLY;
            if (fev && (rc = zm_leg_evaluate(fev, &lq, &res, err)))
                break;
            if (fev && res.block == ZM_BLOCK_NONE) {
                zm_leg *grown = realloc(v.legs, ((size_t)v.nlegs + 1) * sizeof *grown);
                if (!grown) {
                    rc = zm_error_set(err, ZM_ENOMEM, "ensemble route: out of memory");
                    break;
                }
                v.legs = grown;
                v.legs[v.nlegs++] = res.leg;
                t = res.leg.t_end_s;
                continue;
            }
            lq.setting = k->fitted_fallback;
            lq.flags = 0;
        }
        if ((rc = zm_route_append_leg(ev, &w, 1, &lq, lq.setting, &v, err)))
            break;
        zm_leg *l = &v.legs[v.nlegs - 1];
        if (res.block != ZM_BLOCK_NONE && !l->reduced_because[0])
            snprintf(l->reduced_because, sizeof l->reduced_because, "%.70s at the higher setting",
                     zm_block_name(res.block));
        t = l->t_end_s;
    }
    if (rc == ZM_ENOTATTAINABLE) {
        zm_voyage_free(&v);
        zm_error_clear(err);
        zm_ens_replay_blocked(r);
        return ZM_OK;
    }
    if (rc) {
        zm_voyage_free(&v);
        return rc;
    }
    zm_voyage_totals(&v, zm_leg_evaluator_ship(ev)->engine.co2_per_fuel);
    zm_ens_replay_of(&v, r);
    if (keep)
        *keep = v;
    else
        zm_voyage_free(&v);
    return ZM_OK;
}
