/* Evaluation of the response model (its tables: response.c): the surge
 * balance solved for the speed through water by Newton's method on the
 * tables, with their exact slopes, and the course over ground made good by
 * iterating on the heading.
 * SPDX-License-Identifier: MIT */
#include "zermelo/response.h"

#include <math.h>
#include <string.h>

#include "zermelo/engine.h"

#include "response_tables.h"

static double wrap_pi(double a)
{
    if (a > -M_PI && a <= M_PI) /* the common cases, without fmod */
        return a;
    if (a > M_PI && a <= 3 * M_PI)
        return a - 2 * M_PI;
    if (a > -3 * M_PI && a <= -M_PI)
        return a + 2 * M_PI;
    a = fmod(a + M_PI, 2 * M_PI);
    if (a < 0)
        a += 2 * M_PI;
    return a - M_PI;
}

/* Index and weight of x on a uniform grid x0 + i dx, i in [0, n-1]; clamps
 * and reports whether x was outside. inv_dx = 1/dx (no division in the
 * evaluation path). */
static inline int locate(double x, double x0, double inv_dx, int n, double *w, int *outside)
{
    double f = (x - x0) * inv_dx;
    if (!(f >= 0)) { /* also NaN */
        *outside |= !(f >= -1e-9);
        f = 0;
    }
    if (f > n - 1) {
        *outside |= f > n - 1 + 1e-9;
        f = n - 1;
    }
    int i = (int)f;
    if (i >= n - 1)
        i = n - 2;
    *w = f - i;
    return i;
}

/* sin and cos together, to a few units of 1e-16 for |x| < 1e5 (libm
 * beyond): reduction by pi/2 in two parts (Cody and Waite 1980, the split
 * of fdlibm's __rem_pio2: PIO2_HI has 33 bits, so k PIO2_HI is exact for
 * |k| < 2^20) and Taylor polynomials on [-pi/4, pi/4], whose truncation
 * error (pi/4)^15/15! = 3e-14 is below the headings' own rounding. */
static inline void fast_sincos(double x, double *s, double *c)
{
    if (!(fabs(x) < 1e5)) {
        *s = sin(x);
        *c = cos(x);
        return;
    }
    const double shift = 6755399441055744.0; /* 1.5 2^52: rounds to an integer */
    const double PIO2_HI = 1.57079632673412561417e+00, PIO2_LO = 6.07710050650619224932e-11;
    double k = (x * M_2_PI + shift) - shift;
    double r = (x - k * PIO2_HI) - k * PIO2_LO, r2 = r * r;
    double sr =
        r + r * r2 *
                (-1.0 / 6 +
                 r2 * (1.0 / 120 + r2 * (-1.0 / 5040 +
                                         r2 * (1.0 / 362880 + r2 * (-1.0 / 39916800 +
                                                                    r2 * (1.0 / 6227020800.0))))));
    double cr =
        1 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 +
                                                r2 * (1.0 / 40320 +
                                                      r2 * (-1.0 / 3628800 +
                                                            r2 * (1.0 / 479001600.0 +
                                                                  r2 * (-1.0 / 87178291200.0)))))));
    switch ((int)k & 3) {
    case 0:
        *s = sr;
        *c = cr;
        break;
    case 1:
        *s = cr;
        *c = -sr;
        break;
    case 2:
        *s = -sr;
        *c = -cr;
        break;
    default:
        *s = -cr;
        *c = sr;
        break;
    }
}

/* atan2 to about 1e-6 rad (the wind table is 1 deg apart): octant
 * reduction and a minimax polynomial for atan on [0, 1]. */
static inline double fast_atan2(double y, double x)
{
    double ax = fabs(x), ay = fabs(y);
    double mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    if (mx == 0)
        return 0;
    double a = mn / mx, a2 = a * a, a4 = a2 * a2, a8 = a4 * a4;
    /* atan(a), |a| <= 1: odd minimax polynomial (max error ~1e-6 rad), in
     * Estrin's scheme (the evaluation's critical path runs through it) */
    double r = a * ((0.99997726 - 0.33262347 * a2) + a4 * (0.19354346 - 0.11643287 * a2) +
                    a8 * (0.05265332 - 0.01172120 * a2));
    if (ay > ax)
        r = M_PI_2 - r;
    if (x < 0)
        r = M_PI - r;
    return y < 0 ? -r : r;
}

/* atan(k/8), k = 0..8 */
static const double ATAN_EIGHTHS[9] = {0,
                                       0.12435499454676144,
                                       0.24497866312686414,
                                       0.35877067027057225,
                                       0.46364760900080609,
                                       0.55859931534356244,
                                       0.64350110879328437,
                                       0.71882999962162453,
                                       0.78539816339744828};

/* atan2 to about 1e-14 rad, for the course over ground (eval_track
 * compares courses to 1e-7 rad): octant reduction to a = mn/mx in [0, 1],
 * then atan a = atan c + atan t with c = k/8 the eighth nearest a (found by
 * comparisons, so that one division remains) and t = (a - c)/(1 + a c) =
 * (mn - c mx)/(mx + c mn), |t| <= 1/16, where the series to t^9 is off by
 * under t^11/11 = 5e-15. */
static inline double acc_atan2(double y, double x)
{
    double ax = fabs(x), ay = fabs(y);
    double mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    if (mx == 0)
        return 0;
    int k = (mn > 0.0625 * mx) + (mn > 0.1875 * mx) + (mn > 0.3125 * mx) + (mn > 0.4375 * mx) +
            (mn > 0.5625 * mx) + (mn > 0.6875 * mx) + (mn > 0.8125 * mx) + (mn > 0.9375 * mx);
    double c = 0.125 * k;
    double t = (mn - c * mx) / (mx + c * mn), t2 = t * t, t4 = t2 * t2;
    double r = ATAN_EIGHTHS[k] +
               t * ((1 - t2 * (1.0 / 3)) + t4 * ((1.0 / 5 - t2 * (1.0 / 7)) + t4 * (1.0 / 9)));
    if (ay > ax)
        r = M_PI_2 - r;
    if (x < 0)
        r = M_PI - r;
    return y < 0 ? -r : r;
}

/* cos and sin of a drift angle by their series: |beta| < 0.3 inside the
 * lateral table, where the truncation error is below 2e-9. */
static inline void small_sincos(double b, double *s, double *c)
{
    double b2 = b * b, b4 = b2 * b2; /* Estrin's scheme: a shorter critical path */
    *c = (1 - 0.5 * b2) + b4 * ((1.0 / 24 - b2 * (1.0 / 720)) + b4 * (1.0 / 40320));
    *s = b * ((1 - b2 * (1.0 / 6)) + b4 * (1.0 / 120 - b2 * (1.0 / 5040)));
}

/* The sea in earth axes, the same for every heading (eval_track iterates
 * the heading only). */
typedef struct seactx {
    double hs2;
    int t_i, period_outside;
    double t_w;
    double air_e, air_n; /* air velocity at the windage height [m/s], towards */
    double cur_e, cur_n;
    double wave_from_rad;
} seactx;

/* Per evaluation: the weather in ship axes and the wave table's cell. */
typedef struct evalctx {
    const zm_response *m;
    double hs2, sgn_wave;
    const double *wave0; /* wave node (t_i, m_i) at the lowest speed */
    double ww[4]; /* bilinear weights of the corners (t, m), (t, m+1), (t+1, m), (t+1, m+1) */
    /* the wave loads at the speed nodes w_ui, w_ui + 1 of the last call (scaled
     * by Hs^2 and the side), -1 before the first */
    int w_ui;
    double w_lo[3], w_hi[3];
    double air_u, air_v, cur_u, cur_v;
    double sp, cp; /* sin and cos of the heading */
    int period_outside;
} evalctx;

/* Periods below the table with at most this Hs [m]: the wave table's first
 * row. Waves of T1 < 1 s are at most about 0.16 m high (a steepness Hs/L of
 * 1/10 at L = g T1^2 / 2 pi), and their mean load per Hs^2 at T1 0.5-1 s is
 * at most 2 x the table's (SNNM's short-wave term, bulk carrier at 14 kn):
 * under 0.3 % of the calm-water resistance, under 0.1 % in speed. Calm
 * patches of a forecast (coasts, the start of the demo voyage) have them. */
#define SHORT_WAVE_HS_M 0.16

static void sea_setup(const zm_response *m, const zm_sea_state *sea, seactx *c)
{
    int dummy = 0;
    c->hs2 = sea->hs_m * sea->hs_m;
    c->period_outside = 0;
    double t1 = sea->t1_s < T1_MIN && sea->hs_m <= SHORT_WAVE_HS_M ? T1_MIN : sea->t1_s;
    c->t_i = locate(t1, T1_MIN, m->inv_t, NT, &c->t_w, c->hs2 > 0 ? &c->period_outside : &dummy);
    double sw, cw;
    fast_sincos(sea->wind_from_rad, &sw, &cw);
    c->air_e = -sea->wind_speed_mps * sw * m->wind_factor;
    c->air_n = -sea->wind_speed_mps * cw * m->wind_factor;
    c->cur_e = sea->current_east_mps;
    c->cur_n = sea->current_north_mps;
    c->wave_from_rad = sea->wave_from_rad;
}

static void heading_setup(const zm_response *m, const seactx *c, double heading_rad, evalctx *e)
{
    e->m = m;
    e->hs2 = c->hs2;
    e->period_outside = c->period_outside;
    double mu = wrap_pi(c->wave_from_rad - heading_rad), m_w;
    e->sgn_wave = mu < 0 ? -1 : 1;
    int dummy = 0;
    int m_i = locate(fabs(mu), 0, m->inv_m, NM, &m_w, &dummy);
    e->wave0 = &m->wave[((size_t)c->t_i * NM + m_i) * m->w_nu * 3];
    e->ww[0] = (1 - c->t_w) * (1 - m_w);
    e->ww[1] = (1 - c->t_w) * m_w;
    e->ww[2] = c->t_w * (1 - m_w);
    e->ww[3] = c->t_w * m_w;
    e->w_ui = -1;
    fast_sincos(heading_rad, &e->sp, &e->cp);
    e->cur_u = c->cur_e * e->sp + c->cur_n * e->cp;
    e->cur_v = c->cur_e * e->cp - c->cur_n * e->sp;
    e->air_u = c->air_e * e->sp + c->air_n * e->cp;
    e->air_v = c->air_e * e->cp - c->air_n * e->sp;
}

/* Wave loads at U (f: surge, sway, yaw, the last two signed for the side
 * the waves come from) and their U-derivatives (df): bilinear in (T1, mu)
 * within the evaluation's cell, linear in U. */
static inline void wave_at(evalctx *e, double U, double f[3], double df[3], int *outside)
{
    const zm_response *m = e->m;
    double uw;
    int ui = locate(U, m->w_u0, m->inv_w, m->w_nu, &uw, outside);
    if (ui != e->w_ui) { /* the iteration's later speeds often share the cell */
        const double *p = e->wave0 + ui * 3;
        const size_t om = (size_t)m->w_nu * 3, ot = (size_t)NM * m->w_nu * 3;
        const double *p0 = p, *p1 = p + om, *p2 = p + ot, *p3 = p + ot + om;
        const double w0 = e->ww[0], w1 = e->ww[1], w2 = e->ww[2], w3 = e->ww[3];
        double sy = e->hs2 * e->sgn_wave;
#define BLEND(k) (w0 * p0[k] + w1 * p1[k] + w2 * p2[k] + w3 * p3[k])
        e->w_lo[0] = e->hs2 * BLEND(0);
        e->w_lo[1] = sy * BLEND(1);
        e->w_lo[2] = sy * BLEND(2);
        e->w_hi[0] = e->hs2 * BLEND(3);
        e->w_hi[1] = sy * BLEND(4);
        e->w_hi[2] = sy * BLEND(5);
#undef BLEND
        e->w_ui = ui;
    }
    double d0 = e->w_hi[0] - e->w_lo[0], d1 = e->w_hi[1] - e->w_lo[1], d2 = e->w_hi[2] - e->w_lo[2];
    f[0] = e->w_lo[0] + uw * d0;
    f[1] = e->w_lo[1] + uw * d1;
    f[2] = e->w_lo[2] + uw * d2;
    df[0] = d0 * m->inv_w;
    df[1] = d1 * m->inv_w;
    df[2] = d2 * m->inv_w;
}

/* Three-point Lagrange weights (w) and their derivatives per unit x (dw)
 * on a uniform grid: returns the first node i0 of the stencil i0..i0+2.
 * Quadratic interpolation is exact for the nearly quadratic rudder and
 * drift resistance in the loads. */
static inline void lag_weights(double t, double inv_dx, double w[3], double dw[3]);
static inline int lagrange3(double x, double x0, double inv_dx, int n, double w[3], double dw[3],
                            int *outside)
{
    double f = (x - x0) * inv_dx;
    if (!(f >= -1e-9) || f > n - 1 + 1e-9)
        *outside = 1;
    if (!(f >= 0))
        f = 0;
    if (f > n - 1)
        f = n - 1;
    int i0 = (int)(f + 0.5) - 1; /* f >= 0: truncation is floor */
    if (i0 < 0)
        i0 = 0;
    if (i0 > n - 3)
        i0 = n - 3;
    lag_weights(f - i0, inv_dx, w, dw);
    return i0;
}

/* The weights of lagrange3 at t, the position relative to the stencil's
 * first node (nodes at 0, 1, 2). */
static inline void lag_weights(double t, double inv_dx, double w[3], double dw[3])
{
    w[0] = 0.5 * (t - 1) * (t - 2);
    w[1] = -t * (t - 2);
    w[2] = 0.5 * t * (t - 1);
    dw[0] = (t - 1.5) * inv_dx;
    dw[1] = (2 - 2 * t) * inv_dx;
    dw[2] = (t - 0.5) * inv_dx;
}

/* one row of a 3-point stencil in N' */
#define DOT3(w0, w1, w2, p) ((w0) * (p)[0] + (w1) * (p)[LAT_SN] + (w2) * (p)[2 * LAT_SN])

/* A point of the lateral table: the stencil (linear in U, quadratic in a
 * and b), kept so that the values not needed inside the iteration can be
 * read at the answer. */
typedef struct latpt {
    size_t base; /* node (ui, yi, ni) */
    double uw, wy[3], wn[3], dwy[3], dwn[3];
    double s;        /* -1 where the loads were mirrored to a >= 0 */
    double M[4];     /* the map (Y', N') -> (a, b) at U */
    double a_u, b_u; /* d(a, b)/dU at fixed Y', N' (before mirroring) */
    int code;        /* the stencil's regimes (bits 0, 1) or ZM_OUTSIDE_* bits */
    int ok;
} latpt;

/* Locates (U, Y', N') in the lateral table. */
static inline void lateral_locate(const zm_response *m, double U, double yp, double np, latpt *l,
                                  int *outside)
{
    int o = 0;
    int ui = locate(U, m->u_lo, m->inv_l, NIU, &l->uw, &o);
    const double *M0 = m->lmap[ui], *M1 = m->lmap[ui + 1];
    double uw = l->uw;
    for (int k = 0; k < 4; k++)
        l->M[k] = M0[k] + uw * (M1[k] - M0[k]);
    l->a_u = ((M1[0] - M0[0]) * yp + (M1[1] - M0[1]) * np) * m->inv_l;
    l->b_u = ((M1[2] - M0[2]) * yp + (M1[3] - M0[3]) * np) * m->inv_l;
    double a = l->M[0] * yp + l->M[1] * np, b = l->M[2] * yp + l->M[3] * np;
    l->s = 1;
    if (a < 0) { /* odd symmetry: flip both loads */
        l->s = -1;
        a = -a;
        b = -b;
    }
    int yi = lagrange3(a, 0, m->inv_y, NY, l->wy, l->dwy, &o);
    int ni = lagrange3(b, -LAT_BMAX, m->inv_n, NN, l->wn, l->dwn, &o);
    l->base = LAT_NODE(ui, yi, ni);
    l->code = m->lat_code[l->base];
    if ((l->code & ZM_OUTSIDE_LATERAL) && m->lat_alt[l->base] != 4) {
        int alt = m->lat_alt[l->base], dy = alt / 3 - 1, dn = alt % 3 - 1;
        yi += dy;
        ni += dn;
        double ty = a * m->inv_y - yi, tn = (b + LAT_BMAX) * m->inv_n - ni;
        lag_weights(ty, m->inv_y, l->wy, l->dwy);
        lag_weights(tn, m->inv_n, l->wn, l->dwn);
        l->base = LAT_NODE(ui, yi, ni);
        l->code = m->lat_code[l->base];
        /* further beyond the last balanced nodes the lateral loads are
         * beyond what the rudder holds (on lat.txt of the demo voyage the
         * full solver finds no steady state for 26 of 33 such points) */
        if (!(ty >= -LAT_EXTRAP && ty <= 2 + LAT_EXTRAP && tn >= -LAT_EXTRAP &&
              tn <= 2 + LAT_EXTRAP))
            l->code = ZM_OUTSIDE_LATERAL;
    }
    l->ok = !o && (l->code & 3) && !(l->code & ~3);
    *outside |= o;
}

/* Surge cost of the lateral balance of regime g at the located point and
 * its partial derivatives in U, Y', N', and the drift angle there. */
static inline void lateral_values(const zm_response *m, const latpt *l, int g, double *dx,
                                  double *dx_u, double *dx_y, double *dx_n, double *beta,
                                  double *beta_u)
{
    /* written out: at -O2 the compiler keeps the 2 x 3 x 3 loops, whose
     * counters cost as much as the arithmetic */
    const double wn0 = l->wn[0], wn1 = l->wn[1], wn2 = l->wn[2];
    const double dn0 = l->dwn[0], dn1 = l->dwn[1], dn2 = l->dwn[2];
    const double wy0 = l->wy[0], wy1 = l->wy[1], wy2 = l->wy[2];
    const double dy0 = l->dwy[0], dy1 = l->dwy[1], dy2 = l->dwy[2];
    double v[2], vy[2], vn[2], bv[2];
    const double *lat = m->lat + LAT_VAL(g, 0);
    for (int a = 0; a < 2; a++) {
        const double *r0 = lat + l->base + a, *r1 = r0 + LAT_SY, *r2 = r1 + LAT_SY;
        const double *b0 = r0 + LAT_PLANE, *b1 = r1 + LAT_PLANE, *b2 = r2 + LAT_PLANE;
        double c0 = DOT3(wn0, wn1, wn2, r0), c1 = DOT3(wn0, wn1, wn2, r1),
               c2 = DOT3(wn0, wn1, wn2, r2);
        double n0 = DOT3(dn0, dn1, dn2, r0), n1 = DOT3(dn0, dn1, dn2, r1),
               n2 = DOT3(dn0, dn1, dn2, r2);
        v[a] = wy0 * c0 + wy1 * c1 + wy2 * c2;
        vy[a] = dy0 * c0 + dy1 * c1 + dy2 * c2;
        vn[a] = wy0 * n0 + wy1 * n1 + wy2 * n2;
        bv[a] = wy0 * DOT3(wn0, wn1, wn2, b0) + wy1 * DOT3(wn0, wn1, wn2, b1) +
                wy2 * DOT3(wn0, wn1, wn2, b2);
    }
    double uw = l->uw, s = l->s;
    /* slopes in the mirrored coordinates; dx is even in the loads */
    double ga = vy[0] + uw * (vy[1] - vy[0]), gb = vn[0] + uw * (vn[1] - vn[0]);
    *dx = v[0] + uw * (v[1] - v[0]);
    *dx_u = (v[1] - v[0]) * m->inv_l + s * (ga * l->a_u + gb * l->b_u);
    *dx_y = s * (ga * l->M[0] + gb * l->M[2]);
    *dx_n = s * (ga * l->M[1] + gb * l->M[3]);
    *beta = s * (bv[0] + uw * (bv[1] - bv[0]));
    *beta_u = s * (bv[1] - bv[0]) * m->inv_l; /* at fixed (a, b): lat_final adds the rest */
}

/* At the answer: rudder angle, power and revolution changes (values 2-4)
 * and the drift angle's slopes in Y' and N' and the rest of its slope in U
 * (the coordinates' change with U) at the stencil of regime g, in one pass
 * over its 18 nodes. */
/* 9-node sum of the value at p (a node of the stencil) with weights
 * wy x wn over (a, b) */
#define SUM9(wy0, wy1, wy2, w0, w1, w2, p)                                                         \
    ((wy0)*DOT3(w0, w1, w2, p) + (wy1)*DOT3(w0, w1, w2, (p) + LAT_SY) +                            \
     (wy2)*DOT3(w0, w1, w2, (p) + 2 * LAT_SY))

static void lat_final(const zm_response *m, const latpt *l, int g, double v[3], double *beta_y,
                      double *beta_n, double *beta_u_extra)
{
    const double wn0 = l->wn[0], wn1 = l->wn[1], wn2 = l->wn[2];
    const double dn0 = l->dwn[0], dn1 = l->dwn[1], dn2 = l->dwn[2];
    const double wy0 = l->wy[0], wy1 = l->wy[1], wy2 = l->wy[2];
    const double dy0 = l->dwy[0], dy1 = l->dwy[1], dy2 = l->dwy[2];
    double by[2], bn[2], d[2], pw[2], rv[2];
    for (int a = 0; a < 2; a++) { /* the two speed rows: neighbours, one vector operation */
        const double *q = m->lat + LAT_VAL(g, 1) + l->base + a;
        by[a] = SUM9(dy0, dy1, dy2, wn0, wn1, wn2, q);
        bn[a] = SUM9(wy0, wy1, wy2, dn0, dn1, dn2, q);
        d[a] = SUM9(wy0, wy1, wy2, wn0, wn1, wn2, q + LAT_PLANE);
        pw[a] = SUM9(wy0, wy1, wy2, wn0, wn1, wn2, q + 2 * LAT_PLANE);
        rv[a] = SUM9(wy0, wy1, wy2, wn0, wn1, wn2, q + 3 * LAT_PLANE);
    }
    double uw = l->uw;
    /* beta = s h(s a, s b): its slopes in (a, b) are even */
    double ha = by[0] + uw * (by[1] - by[0]), hb = bn[0] + uw * (bn[1] - bn[0]);
    *beta_y = ha * l->M[0] + hb * l->M[2];
    *beta_n = ha * l->M[1] + hb * l->M[3];
    *beta_u_extra = ha * l->a_u + hb * l->b_u;
    v[0] = l->s * (d[0] + uw * (d[1] - d[0])); /* rudder angle: odd in the loads */
    v[1] = pw[0] + uw * (pw[1] - pw[0]);
    v[2] = rv[0] + uw * (rv[1] - rv[0]);
}

typedef struct state {
    double resid, slope, beta;
    double a, a_slope; /* calm surge A(U) and dA/dU, parts of resid and slope */
    double r_beta;     /* dR/d(beta_in) [N/rad]: the drift's effect through the relative wind */
    double beta_u;     /* partial d(beta)/dU at fixed loads */
    double yp_u, np_u; /* dY'/dU, dN'/dU */
    double yp_b, np_b; /* dY'/dbeta_in, dN'/dbeta_in */
    latpt lat;
    int g;       /* the binding engine regime */
    int outside; /* ZM_OUTSIDE_SPEED, _LATERAL, _LIMIT_ONSET at this U */
} state;

/* Surge residual R(U) (net surge force [N]) with drift beta for the
 * relative wind, dR/dU [N s/m] and dR/dbeta: derivatives of the
 * interpolated tables themselves (calm surge, waves, wind through the
 * relative wind's speed and angle, and the lateral cost through U, Y' and
 * N'), so that Newton's method converges quadratically on them. Of the two
 * engine regimes the one with the lower net surge binds. */
static void residual(evalctx *e, double U, double beta, state *st)
{
    const zm_response *m = e->m;
    int o_speed = 0, o_lat = 0;
    st->outside = 0;
    double a_w;
    int a_i = locate(U, m->u_lo, m->inv_a, NA, &a_w, &o_speed);
    double fw[3], dfw[3];
    wave_at(e, U, fw, dfw, &o_speed);
    /* relative wind from the ship's ground velocity (as the core does) */
    double sb, cb;
    small_sincos(beta, &sb, &cb);
    double au = e->air_u - (U * cb + e->cur_u), av = e->air_v - (U * sb + e->cur_v);
    double vr2 = au * au + av * av;
    /* changes of V_R^2 and of psi = atan2(-av, -au) with U (d(au, av) =
     * -(cb, sb) dU) and with beta_in (d(au, av) = U (sb, -cb) dbeta) */
    double ivr2 = vr2 > 0 ? 1 / vr2 : 0;
    double vr2_u = -2 * (au * cb + av * sb), psi_u = (av * cb - au * sb) * ivr2;
    double vr2_b = 2 * U * (au * sb - av * cb), psi_b = -U * (au * cb + av * sb) * ivr2;
    double psi = vr2 > 0 ? fast_atan2(-av, -au) : 0;
    double sg = psi < 0 ? -1 : 1, pw;
    int dummy = 0;
    int pi = locate(fabs(psi), 0, m->inv_p, NP, &pw, &dummy);
    const double *c0 = m->wind[pi], *c1 = m->wind[pi + 1];
    /* coefficients at psi (the side ones odd in psi) and their slopes per
     * radian of psi */
    double wx = c0[0] + pw * (c1[0] - c0[0]), swx = sg * (c1[0] - c0[0]) * m->inv_p;
    double wy = sg * (c0[1] + pw * (c1[1] - c0[1])), swy = (c1[1] - c0[1]) * m->inv_p;
    double wn = sg * (c0[2] + pw * (c1[2] - c0[2])), swn = (c1[2] - c0[2]) * m->inv_p;
    /* x: C_AA(psi) V_R^2 term minus the still-air term at the speed through water */
    double w00 = m->wind[0][0];
    double X = fw[0] + wx * vr2 - w00 * U * U;
    double Y = fw[1] + wy * vr2, N = fw[2] + wn * vr2;
    double X_u = dfw[0] + swx * psi_u * vr2 + wx * vr2_u - 2 * w00 * U;
    double Y_u = dfw[1] + swy * psi_u * vr2 + wy * vr2_u;
    double N_u = dfw[2] + swn * psi_u * vr2 + wn * vr2_u;
    double X_b = swx * psi_b * vr2 + wx * vr2_b;
    double Y_b = swy * psi_b * vr2 + wy * vr2_b;
    double N_b = swn * psi_b * vr2 + wn * vr2_b;
    double iu = 1 / U, iq = m->inv_q_coef * iu * iu, iqn = m->inv_q_lpp * iu * iu;
    double yp = Y * iq, np = N * iqn;
    double yp_u = (Y_u - 2 * Y * iu) * iq, np_u = (N_u - 2 * N * iu) * iqn;
    latpt *l = &st->lat;
    lateral_locate(m, U, yp, np, l, &o_lat);
    /* the regimes to compare: those of the stencil, both where it is unusable */
    int use = l->ok ? l->code & 3 : 3;
    double best = INFINITY;
    int first = 1;
    for (int g = 0; g < NREG; g++) {
        if (!(use & (1 << g)))
            continue;
        const double *as = m->a_surge[g];
        double A = as[a_i] + a_w * (as[a_i + 1] - as[a_i]);
        double dA = (as[a_i + 1] - as[a_i]) * m->inv_a;
        double lx = 0, lx_u = 0, lx_y = 0, lx_n = 0, bt = 0, bt_u = 0;
        if (l->ok)
            lateral_values(m, l, g, &lx, &lx_u, &lx_y, &lx_n, &bt, &bt_u);
        double r = A + X + lx;
        if (!first && !(r < best))
            continue;
        first = 0;
        best = r;
        st->g = g;
        st->a = A;
        st->a_slope = dA;
        st->resid = r;
        st->slope = dA + X_u + lx_u + lx_y * yp_u + lx_n * np_u;
        st->r_beta = X_b + lx_y * Y_b * iq + lx_n * N_b * iqn;
        st->beta = bt;
        st->beta_u = bt_u;
    }
    /* an onset of the limit regime's binding line between the rows */
    if (st->g == 1 && m->a_limit[1][a_i] != m->a_limit[1][a_i + 1])
        st->outside |= ZM_OUTSIDE_LIMIT_ONSET;
    if (!l->ok)
        st->outside |= l->code & ~3 ? l->code & ~3 : ZM_OUTSIDE_LATERAL;
    if (o_speed)
        st->outside |= ZM_OUTSIDE_SPEED;
    if (o_lat)
        st->outside |= ZM_OUTSIDE_LATERAL;
    st->yp_u = yp_u;
    st->np_u = np_u;
    st->yp_b = Y_b * iq;
    st->np_b = N_b * iqn;
}

/* Steps below this [m/s] end the iteration: the next step is of the order
 * of its square times R''/R' (under 1e-5 m/s), far inside the model's
 * error bound (0.5 % or 0.05 kn). */
#define U_TOL 1e-2
/* A last step up to U_STEP_MAX [m/s] ends the iteration where its estimated
 * error is below U_ERR [m/s] (1 % of the 0.05 kn bound). */
#define U_STEP_MAX 0.1
#define U_ERR 2.5e-4
/* Drift changes below this [rad] between the relative wind's drift and the
 * lateral table's: their effect is taken to first order (r_beta). */
#define BETA_TOL 1e-2
/* eval_track ends where the course over ground is within TRACK_TOL of the
 * track [rad] (1.9 m across the track after 1000 nm). The speed's own
 * tolerance (U_ERR) moves the course by up to about current / U^2 U_ERR,
 * some 1e-6 to 1e-5 rad: where the iteration stops improving, the best
 * course within TRACK_NOISE (0.006 deg) is the answer. */
#define TRACK_TOL 1e-6
#define TRACK_NOISE 1e-4
/* eval_track's last secant step, taken on the line through the last two
 * solves: at most TRACK_LIN [rad], within TRACK_LIN_SPAN [rad] of the
 * earlier solve */
#define TRACK_LIN 2e-3
#define TRACK_LIN_SPAN 2e-2

/* Newton step that keeps the calm surge exact: the root V of
 * A(V) + E + E'(V - U) = 0, where E = R - A is the external load (waves,
 * wind, lateral balance) linearised at U. A(U) is the part that bends most
 * over the table (thrust and resistance at very different speeds) and is
 * piecewise linear, so inner Newton steps on it end in a few steps at
 * about 20 instructions each. Falls back to the plain step (V - U = -r/slope)
 * where A + E' does not fall with V. */
static double calm_exact_step(const zm_response *m, int g, double U, double r, double slope,
                              double a, double a_slope)
{
    const double *as = m->a_surge[g];
    double plain = U - r / (slope < 0 ? slope : m->a_slope_calm);
    /* short steps: A's own curvature leaves under 0.5 (0.02)^2 / U, 3e-5 m/s */
    if (fabs(plain - U) < 0.02)
        return plain;
    double e0 = r - a, e1 = slope - a_slope, V = plain;
    for (int k = 0; k < 12; k++) {
        V = V < m->u_lo ? m->u_lo : V > m->u_hi ? m->u_hi : V;
        int i = (int)((V - m->u_lo) * m->inv_a);
        i = i > NA - 2 ? NA - 2 : i;
        double x0 = m->u_lo + i * m->a_du, d = as[i + 1] - as[i];
        double Gs = d * m->inv_a + e1;
        if (!(Gs < 0))
            break;
        /* the root of the linear piece in cell i: the answer if it lies there */
        double Vn = V - (as[i] + (V - x0) * m->inv_a * d + e0 + e1 * (V - U)) / Gs;
        if (Vn >= x0 - 1e-9 && Vn <= x0 + m->a_du + 1e-9)
            return Vn < m->u_lo ? m->u_lo : Vn > m->u_hi ? m->u_hi : Vn;
        if ((Vn < x0 && i == 0) || (Vn > x0 && i == NA - 2))
            return Vn < x0 ? m->u_lo : m->u_hi; /* beyond an end of the table */
        V = Vn;
    }
    return plain;
}

/* The iteration of solve: Newton's method on the surge residual from U0
 * (drift beta0), kept inside the table and, once the root is bracketed,
 * inside the bracket (bisection where a step would leave it). Leaves the
 * last residual's state in s, its speed in *U_out and the answer in
 * *Unext_out, the last drift step in *db_end_out, and whether it converged
 * or is pinned at an end of the table (-1 low, 1 high). */
static void solve_iterate(evalctx *e, double U0, double beta0, int quick, state *s,
                          double *U_out, double *Unext_out, double *db_end_out,
                          int *converged_out, int *pinned_out)
{
    const zm_response *m = e->m;
    double U = U0 < m->u_lo ? m->u_lo : U0 > m->u_hi ? m->u_hi : U0, beta = beta0, Unext = U;
    double blo = m->u_lo, bhi = m->u_hi; /* R(blo) > 0 > R(bhi) once have_lo, have_hi */
    double Uprev = NAN, es_prev = 0;     /* previous U and external-load slope */
    double db_end = 0;
    int have_lo = 0, have_hi = 0, converged = 0, pinned = 0;
    s->g = 0; /* set by residual (the compiler cannot see that it always is) */
    s->a = s->a_slope = s->resid = s->slope = s->r_beta = s->beta = s->beta_u = 0;
    for (int it = 0; it < 40; it++) {
        residual(e, U, beta, s);
        /* The drift found here feeds the relative wind (a fixed point
         * beta = F(beta), F' small): R at the new drift to first order. */
        double db = s->beta - beta, r = s->resid + s->r_beta * db;
        db_end = db;
        beta += db;
        s->beta = beta;
        if (r > 0) {
            blo = U;
            have_lo = 1;
        } else {
            bhi = U;
            have_hi = 1;
        }
        int settled = fabs(db) < BETA_TOL;
        if (r == 0 && settled) {
            converged = 1;
            Unext = U;
            break;
        }
        Unext = calm_exact_step(m, s->g, U, r, s->slope, s->a, s->a_slope);
        /* A root beyond an end of the table: pinned there. */
        if (Unext <= m->u_lo) {
            if (U <= m->u_lo) {
                pinned = -1;
                break;
            }
            Unext = m->u_lo;
        } else if (Unext >= m->u_hi) {
            if (U >= m->u_hi) {
                pinned = 1;
                break;
            }
            Unext = m->u_hi;
        }
        int newton = 1;
        if (have_lo && have_hi) {
            if (bhi - blo < U_TOL && settled) {
                converged = 1;
                Unext = U;
                break;
            }
            if (!(Unext > blo && Unext < bhi)) {
                Unext = 0.5 * (blo + bhi);
                newton = 0;
            }
        }
        double d = Unext - U, es = s->slope - s->a_slope;
        if (quick || (settled && fabs(d) < U_TOL)) {
            converged = 1;
            break;
        }
        /* A longer last step where it is as good: the calm surge is exact
         * in the step, the external load's curvature E'' (from the last two
         * slopes) leaves an error of about |E''/(2 R')| d^2. */
        if (settled && newton && fabs(d) < U_STEP_MAX && Uprev == Uprev && U != Uprev) {
            double e2 = (es - es_prev) / (U - Uprev);
            if (fabs(0.5 * e2 / s->slope) * d * d < U_ERR) {
                converged = 1;
                break;
            }
        }
        Uprev = U;
        es_prev = es;
        /* The side loads per dynamic pressure, and so the drift, grow
         * about as 1/U^2 when the ship slows: the next relative wind's drift. */
        beta *= (U * U) / (Unext * Unext);
        U = Unext;
    }
    *U_out = U;
    *Unext_out = Unext;
    *db_end_out = db_end;
    *converged_out = converged;
    *pinned_out = pinned;
}

/* Root of the surge residual (it decreases with U) by Newton's method from
 * U0 (drift beta0 for the relative wind), kept inside the table and, once
 * the root is bracketed, inside the bracket (bisection where a step would
 * leave it: the quadratic lateral interpolation makes the residual jump
 * slightly where its stencil moves). Fills out at the heading of e; with
 * quick, after the first step (an estimate, for eval_track's first crab
 * angle). */
static int solve(evalctx *e, double U0, double beta0, double heading_rad, int quick,
                 zm_response_point *out)
{
    const zm_response *m = e->m;
    double U, Unext, db_end;
    int converged, pinned;
    state s;
    solve_iterate(e, U0, beta0, quick, &s, &U, &Unext, &db_end, &converged, &pinned);
    int outside = s.outside, decisive = 0;
    if (e->period_outside)
        outside |= ZM_OUTSIDE_PERIOD;
    /* At the low end the resistance still exceeds the thrust (hove-to
     * weather): decisive, the ship makes no useful headway on this heading
     * (the lateral cost only adds resistance, and where the lateral table
     * did not answer the residual is without it). */
    if (pinned < 0) {
        outside |= ZM_OUTSIDE_SPEED | ZM_OUTSIDE_SLOW;
        decisive |= ZM_OUTSIDE_SLOW;
    }
    if (pinned > 0)
        outside |= ZM_OUTSIDE_SPEED;
    /* Not settled, or settled on a jump of the interpolated residual larger
     * than 1 % of the table's surge scale. */
    if (!converged)
        Unext = U;
    double r_end = s.resid + s.r_beta * db_end + s.slope * (Unext - U);
    int settled = (converged || pinned) && !(fabs(r_end) > 1e-2 * fabs(m->a_surge[0][0]) + 1.0);
    if (!settled)
        outside |= ZM_OUTSIDE_NOCONV;
    /* The drift at the answer: the last fixed-point step's remainder,
     * db F'/(1 - F') with F' = dbeta/dbeta_in (an Aitken step, so that the
     * drift does not depend on where the iteration started: eval_track
     * compares courses to 1e-7 rad), with its effect on U, then the change
     * from the last residual's U to the answer, to first order. */
    double lv[3] = {0, 0, 0};
    int g = s.g;
    if (s.lat.ok) {
        double b_y, b_n, b_u;
        lat_final(m, &s.lat, g, lv, &b_y, &b_n, &b_u);
        double fb = b_y * s.yp_b + b_n * s.np_b;
        if (converged && fabs(fb) < 0.5) {
            double extra = db_end * fb / (1 - fb);
            s.beta += extra;
            Unext -= s.r_beta * extra / (s.slope < 0 ? s.slope : m->a_slope_calm);
            Unext = Unext < m->u_lo ? m->u_lo : Unext > m->u_hi ? m->u_hi : Unext;
        }
        s.beta += (s.beta_u + b_u + b_y * s.yp_u + b_n * s.np_u) * (Unext - U);
        /* Beyond DRIFT_MAX the hull regressions no longer hold (the solver
         * warns); beyond the rudder's maximum angle the full solver says
         * RUDDER_LIMIT. Both found on the tables at a settled balance:
         * decisive (the router blocks the course for steering). */
        if (!quick && (fabs(s.beta) > DRIFT_MAX || fabs(lv[0]) > m->rudder_max)) {
            outside |= ZM_OUTSIDE_LATERAL;
            if (settled && !pinned && !(outside & ~(ZM_OUTSIDE_LATERAL | ZM_OUTSIDE_LIMIT_ONSET)))
                decisive |= ZM_OUTSIDE_LATERAL;
        }
    }
    out->outside = outside;
    out->status = outside ? ZM_RESPONSE_OUTSIDE : ZM_RESPONSE_OK;
    out->limit = ZM_LIMIT_NONE;
    /* The answer Unext lies within U_TOL of the last residual's U: the
     * lateral values from there (they change by under 1e-4 of their
     * range), the calm-water state at Unext. */
    double delta = lv[0], dpower = lv[1], drev = lv[2];
    double w;
    int dummy = 0;
    int i = locate(Unext, m->u_lo, m->inv_a, NA, &w, &dummy);
    zm_engine_limit lim = m->a_limit[g][w < 0.5 ? i : i + 1];
    if (lim != ZM_LIMIT_NONE && out->status == ZM_RESPONSE_OK) {
        out->status = ZM_RESPONSE_ENGINE_LIMIT;
        out->limit = lim;
    }
    const double *ap = m->a_power[g], *ar = m->a_rev[g];
    out->stw_mps = Unext;
    out->heading_rad = heading_rad;
    out->drift_rad = s.beta;
    out->rudder_rad = delta;
    out->power_w = ap[i] + w * (ap[i + 1] - ap[i]) + dpower;
    out->prop_rev_s = ar[i] + w * (ar[i + 1] - ar[i]) + drev;
    out->fuel_kg_s = NAN; /* set by the callers at their answer (eval_track's last
                           * step changes the power) */
    double sb, cb;
    small_sincos(s.beta, &sb, &cb);
    double gu = Unext * cb + e->cur_u, gv = Unext * sb + e->cur_v;
    out->sog_mps = sqrt(gu * gu + gv * gv);
    /* the estimate (quick) needs only the crab angle to the next heading's
     * accuracy: the polynomial atan2 (1e-6 rad) */
    double cog = quick ? fast_atan2(gu * e->sp + gv * e->cp, gu * e->cp - gv * e->sp)
                       : acc_atan2(gu * e->sp + gv * e->cp, gu * e->cp - gv * e->sp);
    out->cog_rad = cog < 0 ? cog + 2 * M_PI : cog;
    return decisive;
}

void zm_response_eval(const zm_response *m, const zm_sea_state *sea, double heading_rad,
                      zm_response_point *out)
{
    seactx c;
    evalctx e;
    sea_setup(m, sea, &c);
    heading_setup(m, &c, heading_rad, &e);
    (void)solve(&e, m->u_calm, 0, heading_rad, 0, out);
    out->fuel_kg_s = zm_engine_fuel_rate(&m->ship->engine, out->power_w);
}

void zm_response_eval_track(const zm_response *m, const zm_sea_state *sea, double track_rad,
                            zm_response_point *out)
{
    zm_response_eval_track_from(m, sea, track_rad, NULL, out);
}

void zm_response_eval_track_from(const zm_response *m, const zm_sea_state *sea, double track_rad,
                                 const zm_response_point *hint, zm_response_point *out)
{
    seactx c;
    evalctx e;
    sea_setup(m, sea, &c);
    /* A settled answer nearby (the leg's previous piece) starts the search
     * at its crab angle, speed and drift: the first, quick solve that only
     * estimates the crab angle is not needed. */
    if (hint && !(hint->status == ZM_RESPONSE_OK || hint->status == ZM_RESPONSE_ENGINE_LIMIT))
        hint = NULL;
    /* Heading h with cog(h) = track: secant steps on d(h) = cog(h) - track
     * after a first step with d' from the current's turn with the ship,
     * kept inside the bracket once d has changed sign (bisection where a
     * step would leave it). The first solve, at the track itself, only has
     * to give the crab angle: one Newton step (its speed and drift start
     * the next); the later ones start from the previous speed and drift
     * (the heading moves by the crab angle at first, then by far less). A
     * course that does not settle is reported as ZM_OUTSIDE_NOCONV. */
    double h = track_rad, U = m->u_calm, beta = 0, hp = 0, dp = 0;
    if (hint) {
        h = track_rad + wrap_pi(hint->heading_rad - hint->cog_rad);
        U = hint->stw_mps;
        beta = hint->drift_rad;
    }
    double h_neg = NAN, h_pos = NAN; /* headings with d < 0 and d > 0 */
    zm_response_point best;          /* the full solve with the smallest |d| */
    zm_response_point prev;          /* the previous full solve (at hp) */
    memset(&prev, 0, sizeof prev);   /* (set before use: the compiler cannot see it) */
    double best_d = INFINITY;
    int have_prev = 0, converged = 0, n_outside = 0;
    /* The decisive reasons (ZM_OUTSIDE_SLOW, a settled balance beyond the
     * drift or rudder limit) common to every heading that was outside: a
     * course that does not settle there is reported with them, so that the
     * router blocks it instead of asking the full solver, which finds no
     * steady state either. */
    int decisive = ZM_OUTSIDE_SLOW | ZM_OUTSIDE_LATERAL;
    for (int it = 0; it < 12; it++) {
        heading_setup(m, &c, h, &e);
        int quick = it == 0 && !hint;
        int dec = solve(&e, U, beta, h, quick, out);
        /* A warm start can settle where the tables end (the residual
         * without its lateral part has roots there too): the cold start of
         * zm_response_eval decides, unless it settles nowhere (then the
         * warm start's decisive reason stands). */
        if (!quick && out->status == ZM_RESPONSE_OUTSIDE && U != m->u_calm) {
            int dec_cold = solve(&e, m->u_calm, 0, h, 0, out);
            dec = out->outside & ZM_OUTSIDE_NOCONV ? dec | dec_cold : dec_cold;
        }
        if (!quick && out->status == ZM_RESPONSE_OUTSIDE)
            decisive &= dec;
        /* outside twice: the router asks the full solver anyway */
        if (!quick && out->status == ZM_RESPONSE_OUTSIDE && ++n_outside >= 2)
            break;
        U = out->stw_mps;
        beta = out->drift_rad;
        double d = wrap_pi(out->cog_rad - track_rad);
        if (!quick) {
            if (fabs(d) < TRACK_TOL) {
                converged = 1;
                break;
            }
            if (fabs(d) < best_d) {
                best_d = fabs(d);
                best = *out;
            } else if (best_d < TRACK_NOISE) {
                break; /* no better than before: the course's noise floor */
            }
            if (d < 0)
                h_neg = h;
            else
                h_pos = h;
        }
        /* d'(h): from the current's turn with the ship (gu, gv: ground
         * velocity in ship axes; the current in ship axes turns by -dh:
         * d(gu)/dh = cur_v, d(gv)/dh = -cur_u), then secant between full
         * solves */
        double slope = 0;
        if (have_prev && h != hp)
            slope = (d - dp) / (h - hp);
        int secant = slope > 0.05 && slope < 20;
        if (!secant) {
            double sb, cb;
            small_sincos(out->drift_rad, &sb, &cb);
            double gu = U * cb + e.cur_u, gv = U * sb + e.cur_v, g2 = gu * gu + gv * gv;
            slope = g2 > 0 ? 1 - (gu * e.cur_u + gv * e.cur_v) / g2 : 1;
            if (!(slope > 0.05 && slope < 20))
                slope = 1;
        }
        double hn = h - d / slope;
        if (h_neg == h_neg && h_pos == h_pos) {
            double lo = fmin(h_neg, h_pos), hi = fmax(h_neg, h_pos);
            if (!(hn > lo && hn < hi)) {
                hn = 0.5 * (lo + hi);
                secant = 0;
            }
        }
        /* A last secant step shorter than TRACK_LIN is taken without a
         * further solve: the answer at hn lies on the line through the two
         * solves (at h and hp, in the same regime), off the true course and
         * speed by 1/2 f'' |hn - h| |hn - hp| (f'' of cog(h) about the crab
         * angle, some 0.1/rad: 2e-6 rad at the largest spans allowed, 1e-7
         * in most cases; the speed's U'' of a few m/s per rad^2: under 1e-4
         * m/s, 0.4 % of the 0.05 kn bound). Checked against zm_response_eval
         * at the heading found: courses and speeds off by as much as before
         * (cold and warm starts of the speed iteration differ by more). */
        if (!quick && secant && fabs(hn - h) < TRACK_LIN && fabs(hn - hp) < TRACK_LIN_SPAN &&
            out->status != ZM_RESPONSE_OUTSIDE && prev.status == out->status &&
            prev.limit == out->limit) {
            double t = (hn - h) / (hp - h);
#define TOWARDS_PREV(f) out->f += t * (prev.f - out->f)
            TOWARDS_PREV(stw_mps);
            TOWARDS_PREV(sog_mps);
            TOWARDS_PREV(drift_rad);
            TOWARDS_PREV(rudder_rad);
            TOWARDS_PREV(prop_rev_s);
            TOWARDS_PREV(power_w);
#undef TOWARDS_PREV
            out->heading_rad = hn;
            double cog = wrap_pi(track_rad); /* the line's zero */
            out->cog_rad = cog < 0 ? cog + 2 * M_PI : cog;
            converged = 1;
            break;
        }
        if (!quick) {
            hp = h;
            dp = d;
            prev = *out;
            have_prev = 1;
        }
        h = hn;
    }
    if (!converged) {
        if (best_d < TRACK_NOISE) {
            *out = best;
        } else {
            out->status = ZM_RESPONSE_OUTSIDE;
            out->outside |= ZM_OUTSIDE_NOCONV;
            if (n_outside)
                out->outside |= decisive;
        }
    }
    out->fuel_kg_s = zm_engine_fuel_rate(&m->ship->engine, out->power_w);
    h = out->heading_rad;
    if (h < 0)
        h += 2 * M_PI;
    else if (h >= 2 * M_PI)
        h -= 2 * M_PI;
    if (!(h >= 0 && h < 2 * M_PI))
        h = fmod(fmod(h, 2 * M_PI) + 2 * M_PI, 2 * M_PI);
    out->heading_rad = h;
}
