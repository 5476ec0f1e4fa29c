/* Fast response model of the speed core. Tables are built from the core
 * itself: the net surge force of the engine setting in calm water A(U) and
 * its state; wave loads per Hs^2 over (T1, relative direction, U) (exact:
 * mean second-order loads scale with the square of the wave height for a
 * given spectrum shape); wind loads per squared relative wind speed over the
 * relative angle (exact by definition of the coefficients); and the surge
 * force, drift, rudder angle and power change that balancing external
 * lateral loads costs, over (U, Y', N'). Evaluation solves the surge balance
 * for U by Newton's method on these tables, with their exact slopes
 * (response_eval.c).
 * SPDX-License-Identifier: MIT */
#include "zermelo/response.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/speed.h"
#include "zermelo/waves.h"
#include "zermelo/wind.h"

#include "response_tables.h"

/* The lateral table, free regime: per speed row the map from (Y', N') to
 * the coordinates (a, b) from small probes (the linear balance), the
 * free engine at every node (viol: 1 where it breaks a limit of the load
 * diagram, 2 where the lateral balance cannot hold), and the zero-load
 * probes of both regimes (p0s, p0p, p0r: surge, power, revolutions). */
static int lateral_free(zm_response *m, const zm_engine_setting *setting,
                        const zm_engine_setting *lset, unsigned char *viol,
                        double p0s[NREG][NIU], double p0p[NREG][NIU], double p0r[NREG][NIU],
                        zm_error *err)
{
    const zm_ship *ship = m->ship;
    int condition = m->cond, rc;
    zm_force zero = {0, 0, 0};
    for (int u = 0; u < NIU; u++) {
        double U = m->u_lo + u * m->l_du, qq = m->q_coef * U * U, eps = 1e-3;
        zm_speed_probe p, py, pn;
        zm_force fy = {0, eps * qq, 0}, fn = {0, 0, eps * qq * m->lpp};
        if ((rc = zm_speed_probe_free(ship, condition, setting, U, &zero, &p, err)) ||
            (rc = zm_speed_probe_free(ship, condition, setting, U, &fy, &py, err)) ||
            (rc = zm_speed_probe_free(ship, condition, setting, U, &fn, &pn, err)))
            return rc;
        p0s[0][u] = p.surge_n;
        p0p[0][u] = p.power_w;
        p0r[0][u] = p.prop_rev_s;
        /* (a, b) = M (Y', N'): the linear drift and rudder in units of their limits */
        double *M = m->lmap[u];
        M[0] = (py.drift_rad - p.drift_rad) / eps / DRIFT_MAX;
        M[1] = (pn.drift_rad - p.drift_rad) / eps / DRIFT_MAX;
        M[2] = (py.rudder_rad - p.rudder_rad) / eps / m->rudder_max;
        M[3] = (pn.rudder_rad - p.rudder_rad) / eps / m->rudder_max;
        double det = M[0] * M[3] - M[1] * M[2];
        if (!(fabs(det) > 0)) {
            rc = zm_error_set(err, ZM_ENOCONV,
                              "response model: the lateral balance does not respond to loads at "
                              "%.2f m/s",
                              U);
            return rc;
        }
        if ((rc = zm_speed_probe_at(ship, condition, lset, U, &zero, &p, err)))
            return rc;
        p0s[1][u] = p.surge_n;
        p0p[1][u] = p.power_w;
        p0r[1][u] = p.prop_rev_s;
        for (int y = 0; y < NY; y++)
            for (int n = 0; n < NN; n++) {
                double a = LAT_AMAX * y / (NY - 1), b = LAT_BMAX * (2.0 * n / (NN - 1) - 1);
                double yp = (M[3] * a - M[1] * b) / det, np = (M[0] * b - M[2] * a) / det;
                zm_force ext = {0, yp * qq, np * qq * m->lpp};
                size_t node = LAT_NODE(u, y, n);
                rc = zm_speed_probe_free(ship, condition, setting, U, &ext, &p, err);
                if (rc == ZM_ENOCONV) { /* beyond what the lateral balance can hold */
                    zm_error_clear(err);
                    viol[node] = 2;
                    continue;
                }
                if (rc)
                    return rc;
                double *l = &m->lat[node];
                l[LAT_VAL(0, 0)] = p.surge_n - p0s[0][u];
                l[LAT_VAL(0, 1)] = p.drift_rad;
                l[LAT_VAL(0, 2)] = p.rudder_rad;
                l[LAT_VAL(0, 3)] = p.power_w - p0p[0][u];
                l[LAT_VAL(0, 4)] = p.prop_rev_s - p0r[0][u];
                l[LAT_VAL(0, 5)] = 0;
                viol[node] = zm_engine_check(&ship->engine, p.prop_rev_s * ship->engine.gear_ratio,
                                             p.power_w, setting->overload) != ZM_LIMIT_NONE;
            }
    }
    return ZM_OK;
}

/* Marks in needb the nodes of every stencil that holds a node where the
 * free engine breaks a limit (viol 1). */
static void lateral_mark_limit(const unsigned char *viol, unsigned char *needb)
{
    /* the stencils reach 1 row in U, 2 in a and b */
    for (int u = 0; u < NIU; u++)
        for (int y = 0; y < NY; y++)
            for (int n = 0; n < NN; n++) {
                if (viol[LAT_NODE(u, y, n)] != 1)
                    continue;
                for (int du = -1; du <= 1; du++)
                    for (int dy = -2; dy <= 2; dy++)
                        for (int dn = -2; dn <= 2; dn++) {
                            int uu = u + du, yy = y + dy, nn = n + dn;
                            if (uu >= 0 && uu < NIU && yy >= 0 && yy < NY && nn >= 0 && nn < NN)
                                needb[LAT_NODE(uu, yy, nn)] = 1;
                        }
            }
}

/* The lateral table, limit regime, at the nodes marked in needb. */
static int lateral_limit(zm_response *m, const zm_engine_setting *lset,
                         const unsigned char *needb, double p0s[NREG][NIU],
                         double p0p[NREG][NIU], double p0r[NREG][NIU], zm_error *err)
{
    const zm_ship *ship = m->ship;
    int condition = m->cond, rc;
    for (int u = 0; u < NIU; u++) {
        double U = m->u_lo + u * m->l_du, qq = m->q_coef * U * U;
        const double *M = m->lmap[u];
        double det = M[0] * M[3] - M[1] * M[2];
        for (int y = 0; y < NY; y++)
            for (int n = 0; n < NN; n++) {
                size_t node = LAT_NODE(u, y, n);
                if (!needb[node])
                    continue;
                double a = LAT_AMAX * y / (NY - 1), b = LAT_BMAX * (2.0 * n / (NN - 1) - 1);
                double yp = (M[3] * a - M[1] * b) / det, np = (M[0] * b - M[2] * a) / det;
                zm_force ext = {0, yp * qq, np * qq * m->lpp};
                zm_speed_probe p;
                rc = zm_speed_probe_at(ship, condition, lset, U, &ext, &p, err);
                if (rc == ZM_ENOCONV) {
                    zm_error_clear(err);
                    continue;
                }
                if (rc)
                    return rc;
                double *l = &m->lat[node];
                l[LAT_VAL(1, 0)] = p.surge_n - p0s[1][u];
                l[LAT_VAL(1, 1)] = p.drift_rad;
                l[LAT_VAL(1, 2)] = p.rudder_rad;
                l[LAT_VAL(1, 3)] = p.power_w - p0p[1][u];
                l[LAT_VAL(1, 4)] = p.prop_rev_s - p0r[1][u];
                l[LAT_VAL(1, 5)] = (double)p.limit;
            }
    }
    return ZM_OK;
}

/* Per stencil: the regimes that can bind at one of its nodes, and
 * whether their 18 nodes are all balanced (and, for the limit regime,
 * on one line of the load diagram: a kink no polynomial follows). */
static void lateral_codes(zm_response *m, const unsigned char *viol)
{
    for (int u = 0; u + 1 < NIU; u++)
        for (int y = 0; y + 2 < NY; y++)
            for (int n = 0; n + 2 < NN; n++) {
                int use = 0, bad = 0;
                double lim = NAN;
                for (int a = 0; a < 2; a++)
                    for (int b = 0; b < 3; b++)
                        for (int k = 0; k < 3; k++) {
                            size_t node = LAT_NODE(u + a, y + b, n + k);
                            use |= viol[node] == 1 ? 2 : viol[node] == 2 ? 3 : 1;
                        }
                for (int a = 0; a < 2; a++)
                    for (int b = 0; b < 3; b++)
                        for (int k = 0; k < 3; k++) {
                            const double *l = &m->lat[LAT_NODE(u + a, y + b, n + k)];
                            if ((use & 1) && isnan(l[LAT_VAL(0, 0)]))
                                bad |= ZM_OUTSIDE_LATERAL;
                            if (use & 2) {
                                double li = l[LAT_VAL(1, 5)];
                                if (isnan(l[LAT_VAL(1, 0)]))
                                    bad |= ZM_OUTSIDE_LATERAL;
                                else if (lim == lim && li != lim)
                                    bad |= ZM_OUTSIDE_LIMIT_ONSET;
                                else
                                    lim = li;
                            }
                        }
                m->lat_code[LAT_NODE(u, y, n)] = (unsigned char)(bad ? bad : use);
            }
}

/* Per stencil outside the lateral balance: the nearest neighbouring
 * stencil that is inside (m->lat_alt, 4 = none). */
static int lateral_alternatives(zm_response *m, zm_error *err)
{
    const size_t nodes = LAT_PLANE;
    m->lat_alt = calloc(nodes, 1); /* every byte defined: the file cache saves them all */
    if (!m->lat_alt)
        return zm_error_set(err, ZM_ENOMEM, "response model: out of memory");
    for (int u = 0; u + 1 < NIU; u++)
        for (int y = 0; y + 2 < NY; y++)
            for (int n = 0; n + 2 < NN; n++) {
                size_t base = LAT_NODE(u, y, n);
                int alt = 4, c = m->lat_code[base];
                /* shifts in b first (the rudder's edge), then in a */
                static const int order[8][2] = {{0, -1}, {0, 1}, {-1, 0}, {1, 0},
                                                {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
                for (int k = 0; k < 8 && (c & ZM_OUTSIDE_LATERAL) && alt == 4; k++) {
                    int yy = y + order[k][0], nn = n + order[k][1];
                    if (yy < 0 || yy + 2 >= NY || nn < 0 || nn + 2 >= NN)
                        continue;
                    int cc = m->lat_code[LAT_NODE(u, yy, nn)];
                    if ((cc & 3) && !(cc & ~3))
                        alt = (order[k][0] + 1) * 3 + order[k][1] + 1;
                }
                m->lat_alt[base] = (unsigned char)alt;
            }
    return ZM_OK;
}

/* The lateral table of both engine regimes. Per speed row the map from
 * (Y', N') to the coordinates (a, b) comes from small probes (the linear
 * balance); the free regime is probed at every node, the limit regime only
 * near nodes where the free engine breaks a limit of the load diagram
 * (elsewhere it cannot bind: its revolutions are higher). */
static int build_lateral(zm_response *m, const zm_engine_setting *setting,
                         const zm_engine_setting *lset, zm_error *err)
{
    const size_t nodes = LAT_PLANE;
    m->lat = malloc(sizeof(double) * NREG * LATV * nodes);
    m->lat_code = calloc(nodes, 1);
    unsigned char *viol = calloc(nodes, 1), *needb = calloc(nodes, 1);
    double p0s[NREG][NIU], p0p[NREG][NIU], p0r[NREG][NIU];
    if (!m->lat || !m->lat_code || !viol || !needb) {
        free(viol);
        free(needb);
        return zm_error_set(err, ZM_ENOMEM, "response model: out of memory");
    }
    for (size_t k = 0; k < NREG * LATV * nodes; k++)
        m->lat[k] = NAN;
    m->l_du = (m->u_hi - m->u_lo) / (NIU - 1);
    int rc = lateral_free(m, setting, lset, viol, p0s, p0p, p0r, err);
    if (!rc) {
        lateral_mark_limit(viol, needb);
        rc = lateral_limit(m, lset, needb, p0s, p0p, p0r, err);
    }
    if (!rc) {
        lateral_codes(m, viol);
        rc = lateral_alternatives(m, err);
    }
    free(viol);
    free(needb);
    return rc;
}

/* Wave loads per Hs^2 for T1 row t at nu speeds from u0 every du into v
 * (the row's NM x nu x 3 values). */
static int wave_row(const zm_ship *ship, int condition, int t, double u0, double du, int nu,
                    double *v, zm_error *err)
{
    const zm_hull *h = &ship->cond[condition].hull;
    const double dt = (T1_MAX - T1_MIN) / (NT - 1), dm = M_PI / (NM - 1);
    for (int a = 0; a < NM; a++)
        for (int u = 0; u < nu; u++) {
            zm_force f;
            int rc = zm_wave_loads(h, &ship->water, &ship->waves, u0 + u * du, 1.0,
                                   T1_MIN + t * dt, a * dm, &f, NULL, err);
            if (rc)
                return rc;
            zm_force_scale(&f, ship->corrections.waves); /* ship.h: zm_corrections */
            double *w = &v[(((size_t)t * NM + a) * nu + u) * 3];
            w[0] = f.x_n;
            w[1] = f.y_n;
            w[2] = f.mz_nm;
        }
    return ZM_OK;
}

/* The whole wave table, its T1 rows in parallel; *out owned by the caller. */
static int wave_table(const zm_ship *ship, int condition, double u0, double du, int nu,
                      double **out, zm_error *err)
{
    double *v = malloc(sizeof(double) * NT * NM * (size_t)nu * 3);
    if (!v)
        return zm_error_set(err, ZM_ENOMEM, "response model: out of memory");
    int rcs[NT];
    zm_error errs[NT];
#pragma omp parallel for schedule(dynamic, 1)
    for (int t = 0; t < NT; t++) {
        zm_error_clear(&errs[t]);
        rcs[t] = wave_row(ship, condition, t, u0, du, nu, v, &errs[t]);
    }
    for (int t = 0; t < NT; t++)
        if (rcs[t]) {
            if (err)
                *err = errs[t];
            free(v);
            return rcs[t];
        }
    *out = v;
    return ZM_OK;
}

typedef struct shared_waves {
    double *v, u0, du;
    int nu;
    int *refs;
} shared_waves;

/* u_calm_mps > 0: the setting's calm-water speed, already solved for. */
static int build_one(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                     double u_calm_mps, const shared_waves *sw, zm_response **out,
                     zm_error *err);

int zm_response_build(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                      zm_response **out, zm_error *err)
{
    return build_one(ship, condition, setting, 0, NULL, out, err);
}

/* Calm-water speed of a setting, by the full solver. */
static int calm_speed(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                      double *u, zm_error *err)
{
    zm_speed_request q;
    memset(&q, 0, sizeof q);
    q.ship = ship;
    q.condition = condition;
    q.engine = *setting;
    zm_speed_result r;
    int rc = zm_speed_solve(&q, &r, err);
    if (!rc)
        *u = r.stw_mps;
    return rc;
}

int zm_response_build_set(const zm_ship *ship, int condition, const zm_engine_setting *settings,
                          int n, zm_response **out, zm_error *err)
{
    for (int s = 0; s < n; s++)
        out[s] = NULL;
    if (n < 1 || n > 64)
        return zm_error_set(err, ZM_EINVAL, "response model set: 1-64 settings, got %d", n);
    if (condition < 0 || condition >= ship->ncond)
        return zm_error_set(err, ZM_EINVAL, "loading condition index %d out of range", condition);
    for (int s = 0; s < n; s++)
        if (settings[s].mode == ZM_MODE_SPEED)
            return zm_error_set(err, ZM_EINVAL,
                                "the response model takes rpm, power, sfoc or fuel settings, not "
                                "a constant speed");
    /* The shared speed axis: every setting's range (0.25-1.12 x its calm
     * speed) at no coarser a step than a model of its own would have. */
    double lo = INFINITY, hi = 0, du = INFINITY, ucalm[64];
    for (int s = 0; s < n; s++) {
        int rc = calm_speed(ship, condition, &settings[s], &ucalm[s], err);
        if (rc)
            return rc;
        double u = ucalm[s];
        lo = fmin(lo, U_LO_FRAC * u);
        hi = fmax(hi, U_HI_FRAC * u);
        du = fmin(du, (U_HI_FRAC - U_LO_FRAC) * u / (NU - 1));
    }
    if (!(hi > lo && du > 0))
        return zm_error_set(err, ZM_ENOCONV, "response model set: no calm-water speed");
    int nu = (int)ceil((hi - lo) / du - 1e-9) + 1;
    shared_waves sw = {NULL, lo, (hi - lo) / (nu - 1), nu, NULL};
    sw.refs = malloc(sizeof *sw.refs);
    if (!sw.refs)
        return zm_error_set(err, ZM_ENOMEM, "response model: out of memory");
    int rc = wave_table(ship, condition, sw.u0, sw.du, sw.nu, &sw.v, err);
    if (rc) {
        free(sw.refs);
        return rc;
    }
    *sw.refs = 0;
    int rcs[64];
    zm_error errs[64];
#pragma omp parallel for schedule(dynamic, 1)
    for (int s = 0; s < n; s++) {
        zm_error_clear(&errs[s]);
        rcs[s] = build_one(ship, condition, &settings[s], ucalm[s], &sw, &out[s], &errs[s]);
    }
    for (int s = 0; s < n; s++)
        *sw.refs += out[s] != NULL;
    if (*sw.refs == 0) {
        free(sw.v);
        free(sw.refs);
    }
    for (int s = 0; s < n; s++)
        if (rcs[s]) {
            if (err)
                *err = errs[s];
            for (int k = 0; k < n; k++) {
                zm_response_destroy(out[k]);
                out[k] = NULL;
            }
            return rcs[s];
        }
    return ZM_OK;
}

static int build_one(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                     double u_calm_mps, const shared_waves *sw, zm_response **out,
                     zm_error *err)
{
    *out = NULL;
    if (setting->mode == ZM_MODE_SPEED)
        return zm_error_set(err, ZM_EINVAL,
                            "the response model takes rpm, power, sfoc or fuel settings, not a "
                            "constant speed");
    if (condition < 0 || condition >= ship->ncond)
        return zm_error_set(err, ZM_EINVAL, "loading condition index %d out of range", condition);
    int rc0 = zm_ship_require(ship, ZM_SHIP_PROPULSION, "the response model", err);
    if (rc0)
        return rc0;
    zm_response *m = calloc(1, sizeof *m);
    if (!m)
        return zm_error_set(err, ZM_ENOMEM, "response model: out of memory");
    m->ship = ship;
    m->cond = condition;
    m->set = *setting;
    const zm_condition *c = &ship->cond[condition];
    const zm_hull *h = &c->hull;
    m->lpp = h->lpp_m;
    m->q_coef = 0.5 * ship->water.rho_kg_m3 * h->lpp_m * zm_hull_mean_draught(h);
    double wh = c->windage.wind_height_m > 0 ? c->windage.wind_height_m : 10;
    m->wind_factor = zm_wind_height_factor(10.0, wh);

    /* Calm speed from the full solver. */
    int rc = u_calm_mps > 0 ? ZM_OK : calm_speed(ship, condition, setting, &u_calm_mps, err);
    if (rc) {
        zm_response_destroy(m);
        return rc;
    }
    m->u_calm = u_calm_mps;
    m->u_lo = U_LO_FRAC * m->u_calm;
    m->u_hi = U_HI_FRAC * m->u_calm;

    zm_force zero = {0, 0, 0};
    /* The limit regime: the engine asked for more revolutions than it has
     * (1.5 x MCR), so that the probe sails on the load diagram's boundary. */
    zm_engine_setting lset = {ZM_MODE_REVS, 1.5 * ship->engine.mcr_rev_s, setting->overload};
    m->a_du = (m->u_hi - m->u_lo) / (NA - 1);
    for (int i = 0; i < NA; i++) {
        double U = m->u_lo + i * m->a_du;
        for (int g = 0; g < NREG; g++) {
            zm_speed_probe p;
            rc = g == 0 ? zm_speed_probe_free(ship, condition, setting, U, &zero, &p, err)
                        : zm_speed_probe_at(ship, condition, &lset, U, &zero, &p, err);
            if (rc) {
                zm_response_destroy(m);
                return rc;
            }
            m->a_surge[g][i] = p.surge_n;
            m->a_power[g][i] = p.power_w;
            m->a_rev[g][i] = p.prop_rev_s;
            m->a_limit[g][i] = g == 0 ? ZM_LIMIT_NONE : p.limit;
        }
    }

    {
        int i = (int)((m->u_calm - m->u_lo) / m->a_du);
        if (i > NA - 2)
            i = NA - 2;
        int g = m->a_surge[1][i] < m->a_surge[0][i] ? 1 : 0;
        m->a_slope_calm = (m->a_surge[g][i + 1] - m->a_surge[g][i]) / m->a_du;
        if (!(m->a_slope_calm < 0)) {
            zm_response_destroy(m);
            return zm_error_set(err, ZM_ENOCONV,
                                "response model: net thrust does not fall with speed at the calm "
                                "point");
        }
    }
    if (sw) { /* zm_response_build_set's table, over every setting's speeds */
        m->wave = sw->v;
        m->wave_refs = sw->refs;
        m->w_u0 = sw->u0;
        m->w_du = sw->du;
        m->w_nu = sw->nu;
    } else {
        m->w_u0 = m->u_lo;
        m->w_du = (m->u_hi - m->u_lo) / (NU - 1);
        m->w_nu = NU;
        /* its own table, rows one after another: zm_response_build_set
         * builds several models in parallel */
        m->wave = malloc(sizeof(double) * NT * NM * NU * 3);
        if (!m->wave) {
            zm_response_destroy(m);
            return zm_error_set(err, ZM_ENOMEM, "response model: out of memory");
        }
        for (int t = 0; t < NT && !rc; t++)
            rc = wave_row(ship, condition, t, m->w_u0, m->w_du, NU, m->wave, err);
        if (rc) {
            zm_response_destroy(m);
            return rc;
        }
    }

    for (int i = 0; i < NP; i++) {
        zm_force f;
        if ((rc = zm_wind_loads(&c->windage, 1.0, i * M_PI / (NP - 1), 0.0, &f, err))) {
            zm_response_destroy(m);
            return rc;
        }
        zm_force_scale(&f, ship->corrections.wind);
        m->wind[i][0] = f.x_n;
        m->wind[i][1] = f.y_n;
        m->wind[i][2] = f.mz_nm;
    }

    m->rudder_max = ship->rudder.max_angle_rad > 0 ? ship->rudder.max_angle_rad : 35 * M_PI / 180;
    rc = build_lateral(m, setting, &lset, err);
    if (rc) {
        zm_response_destroy(m);
        return rc;
    }
    m->inv_a = 1 / m->a_du;
    m->inv_w = 1 / m->w_du;
    m->inv_l = 1 / m->l_du;
    m->inv_y = (NY - 1) / LAT_AMAX;
    m->inv_n = (NN - 1) / (2 * LAT_BMAX);
    m->inv_t = (NT - 1) / (T1_MAX - T1_MIN);
    m->inv_m = (NM - 1) / M_PI;
    m->inv_p = (NP - 1) / M_PI;
    m->inv_q_coef = 1 / m->q_coef;
    m->inv_q_lpp = 1 / (m->q_coef * m->lpp);
    zm_error_clear(err);
    *out = m;
    return ZM_OK;
}

void zm_response_destroy(zm_response *m)
{
    if (!m)
        return;
    if (!m->wave_refs || --*m->wave_refs == 0) {
        free(m->wave);
        free(m->wave_refs);
    }
    free(m->lat);
    free(m->lat_code);
    free(m->lat_alt);
    free(m);
}

double zm_response_calm_speed(const zm_response *m) { return m->u_calm; }
