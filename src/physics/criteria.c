/* NORDFORSK (1987) seakeeping criteria with a warning level and a limit per
 * phenomenon, and the safe / warning / danger status PRESTAT displays.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <string.h>
#include <strings.h>

#include "zermelo/seakeeping.h"
#include "zermelo/types.h"

static const char *const crit_names[ZM_CRIT_COUNT] = {
    "acc_vert_fp", "acc_vert_bridge", "acc_lat_bridge", "roll_rms",
    "slamming_prob", "deck_wetness_prob", "propeller_emergence_prob"};

const char *zm_criteria_name(int criterion)
{
    return criterion >= 0 && criterion < ZM_CRIT_COUNT ? crit_names[criterion] : "unknown";
}

const char *zm_criteria_set_name(zm_criteria_set s)
{
    switch (s) {
    case ZM_CRITERIA_MERCHANT: return "merchant";
    case ZM_CRITERIA_NAVAL: return "naval";
    case ZM_CRITERIA_FAST: return "fast";
    }
    return "unknown";
}

int zm_criteria_set_parse(const char *name, zm_criteria_set *out, zm_error *err)
{
    static const zm_criteria_set all[] = {ZM_CRITERIA_MERCHANT, ZM_CRITERIA_NAVAL,
                                          ZM_CRITERIA_FAST};
    for (int i = 0; i < 3; i++)
        if (name && strcasecmp(name, zm_criteria_set_name(all[i])) == 0) {
            *out = all[i];
            return ZM_OK;
        }
    return zm_error_set(err, ZM_EINVAL,
                        "criteria set must be merchant, naval or fast (got '%s')",
                        name ? name : "(null)");
}

const char *zm_sk_status_name(zm_sk_status s)
{
    return s == ZM_SK_DANGER ? "danger" : s == ZM_SK_WARNING ? "warning" : "safe";
}

/* Linear in L between the two lengths, constant outside. */
static double by_length(double L, double l0, double v0, double l1, double v1)
{
    if (L <= l0)
        return v0;
    if (L >= l1)
        return v1;
    return v0 + (v1 - v0) * (L - l0) / (l1 - l0);
}

/* Warning level of a criterion: its value at ZM_SK_WARNING_HS_FRACTION of
 * the wave height that reaches the limit. RMS values scale with Hs, so
 * w = f lim; a Rayleigh probability P = exp(-c/Hs^2) gives w = lim^(1/f^2)
 * (Ochi's slamming probability too: both of its terms go as 1/Hs^2). This is
 * the project's choice: PRESTAT draws a lower line but does not print its
 * values (Szelangiewicz & Zelazny), so one sea-state margin is used for all. */
static double warning_of(int k, double lim)
{
    const double f = ZM_SK_WARNING_HS_FRACTION;
    if (k == ZM_CRIT_SLAMMING || k == ZM_CRIT_WETNESS || k == ZM_CRIT_PROPELLER)
        return pow(lim, 1.0 / (f * f));
    return f * lim;
}

int zm_criteria_init(zm_criteria *c, zm_criteria_set set, double lpp_m, zm_error *err)
{
    if (!(lpp_m > 0))
        return zm_error_set(err, ZM_EINVAL, "criteria: ship length must be positive (got %g m)",
                            lpp_m);
    const double g = ZM_G, deg = M_PI / 180.0;
    double lim[ZM_CRIT_COUNT];
    /* NORDFORSK (1987) general operability limiting criteria, RMS values
     * ([PUB], as reproduced by Tello, Ribeiro e Silva &
     * Guedes Soares 2011). */
    switch (set) {
    case ZM_CRITERIA_MERCHANT:
        lim[ZM_CRIT_ACC_FP] = by_length(lpp_m, 100.0, 0.275, 330.0, 0.050) * g;
        lim[ZM_CRIT_ACC_BRIDGE] = 0.15 * g;
        lim[ZM_CRIT_ACC_LAT] = 0.12 * g;
        lim[ZM_CRIT_ROLL] = 6.0 * deg;
        lim[ZM_CRIT_SLAMMING] = by_length(lpp_m, 100.0, 0.03, 300.0, 0.01);
        lim[ZM_CRIT_WETNESS] = 0.05;
        break;
    case ZM_CRITERIA_NAVAL:
        lim[ZM_CRIT_ACC_FP] = 0.275 * g;
        lim[ZM_CRIT_ACC_BRIDGE] = 0.20 * g;
        lim[ZM_CRIT_ACC_LAT] = 0.10 * g;
        lim[ZM_CRIT_ROLL] = 4.0 * deg;
        lim[ZM_CRIT_SLAMMING] = 0.03;
        lim[ZM_CRIT_WETNESS] = 0.05;
        break;
    case ZM_CRITERIA_FAST:
        lim[ZM_CRIT_ACC_FP] = 0.65 * g;
        lim[ZM_CRIT_ACC_BRIDGE] = 0.275 * g;
        lim[ZM_CRIT_ACC_LAT] = 0.10 * g;
        lim[ZM_CRIT_ROLL] = 4.0 * deg;
        lim[ZM_CRIT_SLAMMING] = 0.03;
        lim[ZM_CRIT_WETNESS] = 0.05;
        break;
    default:
        return zm_error_set(err, ZM_EINVAL, "criteria: unknown set %d", (int)set);
    }
    /* Propeller emergence is not in the NORDFORSK table; a commonly used
     * limit is 0.1 per wave (e.g. in seakeeping operability studies after
     * NORDFORSK; not verified against a primary source). Off unless the ship
     * file or the caller enables it. */
    lim[ZM_CRIT_PROPELLER] = 0.1;
    for (int k = 0; k < ZM_CRIT_COUNT; k++) {
        c->enabled[k] = k != ZM_CRIT_PROPELLER;
        c->limit[k] = lim[k];
        c->warning[k] = warning_of(k, lim[k]);
    }
    return ZM_OK;
}

int zm_criteria_override(zm_criteria *c, int criterion, double warning, double limit,
                         zm_error *err)
{
    if (criterion < 0 || criterion >= ZM_CRIT_COUNT)
        return zm_error_set(err, ZM_EINVAL, "criteria: unknown criterion %d", criterion);
    if (isnan(warning) && limit > 0 && isfinite(limit))
        warning = warning_of(criterion, limit);
    if (!(warning > 0 && warning <= limit && isfinite(limit)))
        return zm_error_set(err, ZM_EINVAL,
                            "criteria: %s needs 0 < warning <= limit (got warning %g, limit %g)",
                            crit_names[criterion], warning, limit);
    c->enabled[criterion] = 1;
    c->warning[criterion] = warning;
    c->limit[criterion] = limit;
    return ZM_OK;
}

int zm_criteria_for_ship(const zm_ship *ship, int condition, int set_override, zm_criteria *c,
                         zm_error *err)
{
    if (!ship || condition < 0 || condition >= ship->ncond)
        return zm_error_set(err, ZM_EINVAL, "criteria: condition index %d out of range",
                            condition);
    const zm_seakeeping_data *d = &ship->seakeeping;
    int set = set_override >= 0 ? set_override : d->criteria_set;
    int rc = zm_criteria_init(c, (zm_criteria_set)set, ship->cond[condition].hull.lpp_m, err);
    if (rc)
        return rc;
    for (int k = 0; k < ZM_CRIT_COUNT; k++)
        if (d->limit[k] > 0 &&
            (rc = zm_criteria_override(c, k, d->warning[k], d->limit[k], err)))
            return zm_error_prefix(err, "%s: [seakeeping]: ", ship->path);
    return ZM_OK;
}

zm_sk_status zm_criteria_status(double value, double warning, double limit)
{
    if (isnan(value) || value >= limit)
        return ZM_SK_DANGER;
    return value >= warning ? ZM_SK_WARNING : ZM_SK_SAFE;
}

void zm_criteria_apply(const zm_criteria *c, const zm_seakeeping_values *v,
                       zm_seakeeping_result *out)
{
    out->v = *v;
    out->value[ZM_CRIT_ACC_FP] = v->acc_vert_fp_rms_mps2;
    out->value[ZM_CRIT_ACC_BRIDGE] = v->acc_vert_bridge_rms_mps2;
    out->value[ZM_CRIT_ACC_LAT] = v->acc_lat_bridge_rms_mps2;
    out->value[ZM_CRIT_ROLL] = 0.5 * v->roll_sig_rad; /* RMS = significant / 2 */
    out->value[ZM_CRIT_SLAMMING] = v->slamming_prob;
    out->value[ZM_CRIT_WETNESS] = v->deck_wetness_prob;
    out->value[ZM_CRIT_PROPELLER] = v->propeller_emergence_prob;
    out->worst = ZM_SK_SAFE;
    out->worst_criterion = -1;
    double worst_ratio = -1;
    for (int k = 0; k < ZM_CRIT_COUNT; k++) {
        if (!c->enabled[k]) {
            out->status[k] = ZM_SK_SAFE;
            continue;
        }
        out->status[k] = zm_criteria_status(out->value[k], c->warning[k], c->limit[k]);
        double ratio = out->value[k] / c->limit[k];
        if (out->status[k] > out->worst ||
            (out->status[k] == out->worst && out->status[k] != ZM_SK_SAFE && ratio > worst_ratio)) {
            out->worst = out->status[k];
            out->worst_criterion = k;
            worst_ratio = ratio;
        }
    }
}
