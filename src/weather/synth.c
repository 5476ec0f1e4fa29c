/* Synthetic forecasts: analytic scenario physics (a Holland-type winter low
 * with fetch- and duration-limited wind sea, swell radiating ahead and a
 * Gulf-Stream-like jet) and the CF/CMEMS-style NetCDF-4 writer.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <netcdf.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "zermelo/synth.h"
#include "zermelo/zermelo.h" /* ZM_VERSION */

#define G_MPS2 9.80665           /* standard gravity (CGPM 1901) */
#define R_EARTH_M 6371008.8      /* mean Earth radius (IUGG) */
#define DEG (M_PI / 180.0)
/* ITTC (1978) two-parameter spectrum: Tz = 0.921 T1 (Journee and Massie
 * 2001, Offshore Hydromechanics, ch. 5: T1 = 1.086 T2) */
#define T1_PER_TM02 1.086
/* JONSWAP, gamma 3.3 (Hasselmann et al. 1973, Dtsch. Hydrogr. Z. A8(12)):
 * T1 = 0.834 Tp (Journee and Massie 2001, ch. 5), i.e. Tp = 1.199 T1 */
#define TP_PER_T1_JONSWAP 1.199

/* ---- storm scenario constants (documented in forecasts/README.md) ---- */
#define TRACK_LAT0 40.0   /* start of track, deg N */
#define TRACK_LON0 -60.0  /* deg E */
#define TRACK_DLAT 18.0   /* to 58 N ... */
#define TRACK_DLON 50.0   /* ... 10 W at the end of the storm's life */
#define TRACK_BOW 2.0     /* northward bow of the track at mid-life, deg */
#define VORTEX_V0 10.0    /* vortex max wind when young / filled, m/s */
#define VORTEX_DV 12.0    /* deepening adds up to this, m/s (peak 22 + westerly) */
#define PEAK_S 0.4        /* peak intensity at 40 % of life (day 4) */
#define RMAX0_M 350e3     /* radius of maximum wind, growing while filling */
#define RMAX_GROWTH_M 150e3
#define HOLLAND_B 1.3     /* profile peakedness; broad, as extratropical lows */
#define R_OUTER_M 1800e3  /* Gaussian taper of the vortex far field */
#define INFLOW_RAD (20.0 * DEG) /* cyclonic inflow angle across isobars */
#define WESTERLY_MPS 6.0  /* background westerly, centred on 48 N */
#define FETCH_M 600e3     /* effective fetch of the synoptic wind field */
#define SPINUP_S (24.0 * 3600.0) /* wind has blown this long before the first step */
#define SWELL_SRC_FRAC 0.5       /* swell leaving the storm vs its peak wind sea */
#define SWELL_DECAY_M 4000e3     /* e-folding distance of swell height */
#define SWELL_SPREAD_DEG 30.0    /* swell radiates to the right of the track heading */
#define SWELL_T_GAIN 0.2          /* swell T1 grows by up to 20 % with distance ... */
#define SWELL_T_SCALE_M 2500e3    /* ... over this e-folding distance */
#define OLD_SEA_EFOLD_S (12.0 * 3600.0) /* energy e-folding of sea left behind by the wind */
#define QUANT_BITS 12             /* significant bits kept in the storm's values */

/* ---- Gulf Stream ---- */
#define GS_LAT0 35.25    /* Cape Hatteras */
#define GS_LON0 -75.5
#define GS_CORE_MPS 1.8  /* core speed off Hatteras */
#define GS_DECAY_DEG 25.0 /* e-folding of the core speed eastward, deg lon */
#define GS_RISE_DEG 5.0  /* axis rises 5 deg northward ... */
#define GS_RISE_SCALE 15.0 /* ... over this e-folding in deg lon */
#define GS_MEANDER_DEG 0.8 /* meander amplitude (deg lat) far from Hatteras */
#define GS_WAVELENGTH_DEG 5.0
#define GS_HALF_WIDTH_M 45e3 /* Gaussian e-folding half-width of the jet */

void zm_synth_defaults(zm_synth_params *p, zm_synth_scenario scenario)
{
    memset(p, 0, sizeof *p);
    p->scenario = scenario;
    p->lat_min_deg = 20;
    p->lat_max_deg = 65;
    p->lon_min_deg = -80;
    p->lon_max_deg = 10;
    p->res_deg = 0.25;
    p->t_start_s = 1768003200.0; /* 2026-01-10T00:00:00Z */
    p->duration_s = 240 * 3600.0;
    p->step_s = 3 * 3600.0;
    p->deflate_level = 2;
}

static const char *const scenario_names[] = {"calm", "uniform-current", "north-atlantic-storm"};

const char *zm_synth_scenario_name(zm_synth_scenario s)
{
    if ((int)s < 0 || (int)s > (int)ZM_SYNTH_NORTH_ATLANTIC_STORM)
        return NULL;
    return scenario_names[s];
}

int zm_synth_scenario_parse(const char *name)
{
    for (int i = 0; name && i <= (int)ZM_SYNTH_NORTH_ATLANTIC_STORM; i++)
        if (strcmp(name, scenario_names[i]) == 0)
            return i;
    return -1;
}

static int finite_all(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int zm_synth_grid(const zm_synth_params *p, int *nt, int *nlat, int *nlon, zm_error *err)
{
    if (!p)
        return zm_error_set(err, ZM_EINVAL, "no parameters");
    if (!zm_synth_scenario_name(p->scenario))
        return zm_error_set(err, ZM_EINVAL, "unknown scenario %d", (int)p->scenario);
    const double v[] = {p->lat_min_deg, p->lat_max_deg, p->lon_min_deg, p->lon_max_deg,
                        p->res_deg, p->t_start_s, p->duration_s, p->step_s};
    if (!finite_all(v, (int)(sizeof v / sizeof v[0])))
        return zm_error_set(err, ZM_EINVAL, "grid parameters must be finite numbers");
    if (!(p->res_deg > 0) || p->res_deg > 10)
        return zm_error_set(err, ZM_ERANGE, "resolution res must be in (0, 10] deg, got %g",
                            p->res_deg);
    if (p->lat_min_deg < -90 || p->lat_max_deg > 90 || p->lat_min_deg >= p->lat_max_deg)
        return zm_error_set(err, ZM_ERANGE,
                            "latitude range %g..%g must be increasing within -90..90",
                            p->lat_min_deg, p->lat_max_deg);
    if (p->lon_min_deg < -180 || p->lon_max_deg > 180 || p->lon_min_deg >= p->lon_max_deg)
        return zm_error_set(err, ZM_ERANGE,
                            "longitude range %g..%g must be increasing within -180..180",
                            p->lon_min_deg, p->lon_max_deg);
    if (!(p->step_s > 0))
        return zm_error_set(err, ZM_ERANGE, "time step must be positive, got %g s",
                            p->step_s);
    if (p->duration_s < 0)
        return zm_error_set(err, ZM_ERANGE, "duration must not be negative, got %g s",
                            p->duration_s);
    if (p->deflate_level < 0 || p->deflate_level > 9)
        return zm_error_set(err, ZM_ERANGE, "deflate level must be 0..9, got %d",
                            p->deflate_level);
    /* A small tolerance so that 45/0.25 gives 181 rows despite rounding. */
    double ny = floor((p->lat_max_deg - p->lat_min_deg) / p->res_deg + 1e-9) + 1;
    double nx = floor((p->lon_max_deg - p->lon_min_deg) / p->res_deg + 1e-9) + 1;
    double ntt = floor(p->duration_s / p->step_s + 1e-9) + 1;
    if (ny < 2 || nx < 2)
        return zm_error_set(err, ZM_ERANGE,
                            "region must span at least two grid points (res %g deg)",
                            p->res_deg);
    if (ny * nx * ntt > 2147483647.0 || ntt > 100000)
        return zm_error_set(err, ZM_ERANGE,
                            "grid of %.0f x %.0f x %.0f values is too large", ntt, ny, nx);
    if (p->scenario == ZM_SYNTH_UNIFORM_CURRENT) {
        const double u[] = {p->current_mps, p->current_to_rad, p->hs_m, p->t1_s,
                            p->wave_from_rad, p->wind_mps, p->wind_from_rad};
        if (!finite_all(u, (int)(sizeof u / sizeof u[0])))
            return zm_error_set(err, ZM_EINVAL, "uniform fields must be finite numbers");
        if (p->current_mps < 0 || p->current_mps > 10)
            return zm_error_set(err, ZM_ERANGE, "current speed must be 0..10 m/s, got %g",
                                p->current_mps);
        if (p->wind_mps < 0 || p->wind_mps > 100)
            return zm_error_set(err, ZM_ERANGE, "wind speed must be 0..100 m/s, got %g",
                                p->wind_mps);
        if (p->hs_m < 0 || p->hs_m > 30)
            return zm_error_set(err, ZM_ERANGE, "hs must be 0..30 m, got %g", p->hs_m);
        if (p->hs_m > 0 && !(p->t1_s > 0))
            return zm_error_set(err, ZM_EINVAL, "t1 must be positive when hs > 0, got %g",
                                p->t1_s);
        if (p->t1_s > 40)
            return zm_error_set(err, ZM_ERANGE, "t1 must be at most 40 s, got %g",
                                p->t1_s);
    }
    if (nt)
        *nt = (int)ntt;
    if (nlat)
        *nlat = (int)ny;
    if (nlon)
        *nlon = (int)nx;
    return ZM_OK;
}

/* ---- geometry on the sphere ---- */

/* Great-circle distance (haversine), initial bearing from 1 to 2 and from 2
 * back to 1. */
static void dist_bearing(double lat1, double lon1, double lat2, double lon2, double *d_m,
                         double *brg12_rad, double *brg21_rad)
{
    double p1 = lat1 * DEG, p2 = lat2 * DEG, dl = (lon2 - lon1) * DEG;
    double sp = sin(0.5 * (p2 - p1)), sl = sin(0.5 * dl);
    double c1 = cos(p1), c2 = cos(p2), s1 = sin(p1), s2 = sin(p2), sdl = sin(dl), cdl = cos(dl);
    double a = sp * sp + c1 * c2 * sl * sl;
    *d_m = 2 * R_EARTH_M * asin(sqrt(fmin(1.0, a)));
    *brg12_rad = atan2(sdl * c2, c1 * s2 - s1 * c2 * cdl);
    *brg21_rad = atan2(-sdl * c1, c2 * s1 - s2 * c1 * cdl);
}

/* Where a point lies relative to the storm centre. */
typedef struct geo {
    double d_m;       /* distance from the centre */
    double brg_rad;   /* bearing of the point seen from the centre */
    double back_rad;  /* bearing of the centre seen from the point */
} geo;

/* ---- storm ---- */

typedef struct storm_now {
    double t_s;
    double lat, lon;      /* centre, deg */
    double vmax, rmax_m;  /* vortex */
    double heading_rad;   /* direction of motion */
    double swell_t1_s;    /* T1 of the swell leaving the storm */
} storm_now;

/* Deep-water wind-sea growth with U10 (JONSWAP, Hasselmann et al. 1973,
 * DHZ A8(12); capped by Pierson & Moskowitz 1964):
 *   fetch-limited    g Hs/U^2 = 1.6e-3 (gX/U^2)^(1/2)
 *                    g Tp/U   = 0.286 (gX/U^2)^(1/3)   (f_p U/g = 3.5 chi^-0.33)
 *   duration needed  g t/U    = 65.6 (gX/U^2)^(2/3)
 *   fully developed  g Hs/U^2 = 0.2433, g Tp/U = 8.134 (SPM 1984)
 * Checked: the fully-developed pair against ACES WGFD.m, the duration
 * coefficient against ScientiMate's equivalentfetchdeep ('jonswap'; SPM's
 * 68.8 goes with its adjusted wind U_A), the fetch law against a worked
 * SPM-style textbook example. Varying wind: the equivalent-duration method
 * (SPM 1984 ch. 3; CEM II-2): the present sea becomes the duration the
 * present wind would need to raise it, the step is added, and the result is
 * capped by the fetch-limited and fully-developed values. */
#define FD_HS 0.2433
#define FD_TP 8.134
#define FL_HS 1.6e-3
#define FL_TP 0.286
#define DUR_C 65.6

static double hs_fetch_limit(double U)
{
    double chi = G_MPS2 * FETCH_M / (U * U);
    return fmin(FL_HS * sqrt(chi), FD_HS) * U * U / G_MPS2;
}

/* Wind-sea Hs after blowing dt with speed U over a sea of height h_prev. */
static double windsea_grow(double U, double h_prev, double dt_s)
{
    if (U < 0.1)
        return 0; /* no wind: the local wind sea is gone (what is left is swell) */
    double hmax = hs_fetch_limit(U);
    if (h_prev >= hmax)
        return hmax;
    double h_nd = G_MPS2 * h_prev / (FL_HS * U * U);
    double chi_eq = h_nd * h_nd;
    double t_eq = DUR_C * pow(chi_eq, 2.0 / 3.0) * U / G_MPS2;
    double chi_t = pow(G_MPS2 * (t_eq + dt_s) / (DUR_C * U), 1.5);
    return fmin(FL_HS * sqrt(chi_t) * U * U / G_MPS2, hmax);
}

/* Peak period of a wind sea of height h under wind U (same growth curves). */
static double windsea_tp(double U, double h)
{
    if (U < 0.1 || h <= 0)
        return 0;
    double h_nd = G_MPS2 * h / (FL_HS * U * U);
    return fmin(FL_TP * cbrt(h_nd * h_nd), FD_TP) * U / G_MPS2;
}

/* Track parameter s = 0..1 over the storm's life; beyond, the track goes
 * straight on along its final direction and the intensity stays filled. */
static void storm_at(const zm_synth_params *p, double t_s, storm_now *s)
{
    double x = (t_s - p->t_start_s) / ZM_SYNTH_STORM_LIFE_S;
    if (x < 0)
        x = 0;
    double xc = fmin(x, 1.0), dx = x - xc;
    double dlat_ds = TRACK_DLAT + TRACK_BOW * M_PI * cos(M_PI * xc);
    s->t_s = t_s;
    s->lat = TRACK_LAT0 + TRACK_DLAT * xc + TRACK_BOW * sin(M_PI * xc) + dlat_ds * dx;
    s->lon = TRACK_LON0 + TRACK_DLON * x;
    s->heading_rad = atan2(TRACK_DLON * cos(s->lat * DEG), dlat_ds);
    /* Deepening (faster) then filling (slower): asymmetric Gaussian bump. */
    double w = xc < PEAK_S ? 0.25 : 0.35;
    double z = (xc - PEAK_S) / w;
    s->vmax = VORTEX_V0 + VORTEX_DV * exp(-z * z);
    s->rmax_m = RMAX0_M + RMAX_GROWTH_M * xc;
    double u_peak = s->vmax + WESTERLY_MPS;
    s->swell_t1_s = windsea_tp(u_peak, hs_fetch_limit(u_peak)) / TP_PER_T1_JONSWAP;
}

/* Normalised Holland (1980) profile, MWR 108:1212, cyclostrophic form:
 * V/Vmax = [(R/r)^B exp(1 - (R/r)^B)]^(1/2), peak 1 at r = R (the same form
 * as Holland et al. 2010 with exponent x = 1/2, checked against the
 * DelftDashBoard implementation holland2010_v02.m); times a Gaussian taper
 * so that the vortex does not reach across the whole basin. */
static double holland_shape(double r_m, double rmax_m)
{
    if (r_m <= 0)
        return 0;
    double q = pow(rmax_m / r_m, HOLLAND_B);
    double taper = exp(-(r_m / R_OUTER_M) * (r_m / R_OUTER_M));
    return sqrt(q * exp(1 - q)) * taper;
}

static double westerly(double lat_deg)
{
    double z = (lat_deg - 48.0) / 14.0;
    return WESTERLY_MPS * exp(-z * z);
}

static void storm_wind(const storm_now *s, const geo *g, double lat, double *u, double *v)
{
    double V = s->vmax * holland_shape(g->d_m, s->rmax_m);
    /* Northern-hemisphere cyclone: counter-clockwise, i.e. the wind blows
     * towards bearing - 90 deg, turned further towards the centre by the
     * inflow angle. */
    double to = g->brg_rad - M_PI / 2 - INFLOW_RAD;
    *u = V * sin(to) + westerly(lat);
    *v = V * cos(to);
}

/* Swell from the storm: a source of SWELL_SRC_FRAC times the fetch-limited
 * sea of the storm's peak wind, radiating mostly to the right of the track
 * (where the strongest winds blow the waves), spreading cylindrically
 * (height ~ r^-1/2) and decaying over thousands of km (swell crosses
 * oceans: Snodgrass et al. 1966; Ardhuin et al. 2009 report e-folding
 * scales of swell energy of thousands of km -- order of magnitude only, the
 * 4000 km height scale here is a choice, not a fit). Period lengthens with distance (dispersion: the
 * long waves outrun the short ones). The source is taken at the retarded
 * time t - d/cg with the deep-water group speed cg = g T/(4 pi). */
static void storm_swell(const zm_synth_params *p, const storm_now *s, const geo *g, double *hs,
                        double *t1, double *from_rad)
{
    double d = g->d_m;
    double r_src = 2 * s->rmax_m;
    double dd = fmax(0.0, d - r_src);
    double ahead = s->heading_rad + SWELL_SPREAD_DEG * DEG;
    double w = 0.5 * (1 + cos(g->brg_rad - ahead));
    w *= w;
    double ramp = 1 - exp(-(d / r_src) * (d / r_src)); /* inside: mostly wind sea */
    /* Source period from the peak wind; retarded time through cg. */
    double T1 = s->swell_t1_s * (1 + SWELL_T_GAIN * (1 - exp(-dd / SWELL_T_SCALE_M)));
    double cg = G_MPS2 * (T1 * TP_PER_T1_JONSWAP) / (4 * M_PI);
    storm_now sr;
    storm_at(p, s->t_s - dd / cg, &sr);
    double h_src = SWELL_SRC_FRAC * hs_fetch_limit(sr.vmax + WESTERLY_MPS);
    *hs = h_src * w * ramp * sqrt(r_src / (r_src + dd)) * exp(-dd / SWELL_DECAY_M);
    *t1 = T1;
    *from_rad = g->back_rad;
}

/* ---- Gulf Stream ---- */

static void gs_axis(double lon, double *lat, double *slope, double *core)
{
    double x = lon - GS_LON0; /* deg east of Hatteras */
    double xp = fmax(x, 0.0);
    double rise = exp(-xp / GS_RISE_SCALE);
    double amp = GS_MEANDER_DEG * (1 - exp(-xp / 6.0));
    double damp = GS_MEANDER_DEG * exp(-xp / 6.0) / 6.0;
    double k = 2 * M_PI / GS_WAVELENGTH_DEG;
    *lat = GS_LAT0 + GS_RISE_DEG * (1 - rise) + amp * sin(k * xp);
    *slope = x > 0 ? GS_RISE_DEG * rise / GS_RISE_SCALE + damp * sin(k * xp) +
                         amp * k * cos(k * xp)
                   : 0;
    /* The jet leaves the coast at Hatteras: smooth onset over ~1 deg. */
    *core = GS_CORE_MPS * exp(-xp / GS_DECAY_DEG) * 0.5 * (1 + tanh(2 * (x + 0.5)));
    if (x < -3)
        *core = 0;
}

void zm_synth_gulf_stream_axis(double lon_deg, double *lat_deg, double *core_mps)
{
    double slope;
    gs_axis(lon_deg, lat_deg, &slope, core_mps);
}

static void gulf_stream(double lat, double lon, double *u, double *v)
{
    double alat, slope, core;
    gs_axis(lon, &alat, &slope, &core);
    *u = *v = 0;
    if (core <= 0)
        return;
    /* Axis direction in local metres: d(north)/d(east) = slope / cos(lat). */
    double a = atan2(slope, cos(alat * DEG));
    double n = (lat - alat) * DEG * R_EARTH_M * cos(a); /* cross-stream distance */
    double z = n / GS_HALF_WIDTH_M;
    double sp = core * exp(-z * z);
    *u = sp * cos(a);
    *v = sp * sin(a);
}

/* ---- one point of a scenario ---- */

static double wrap_rad(double a)
{
    a = fmod(a, 2 * M_PI);
    return a < 0 ? a + 2 * M_PI : a;
}

static void uniform_point(const zm_synth_params *p, zm_synth_point *o)
{
    memset(o, 0, sizeof *o);
    if (p->scenario == ZM_SYNTH_UNIFORM_CURRENT) {
        o->hs_m = p->hs_m;
        o->t1_s = p->t1_s > 0 ? p->t1_s : ZM_SYNTH_CALM_T1_S;
        o->wave_from_rad = wrap_rad(p->wave_from_rad);
        /* current "to", wind "from" */
        o->current_east_mps = p->current_mps * sin(p->current_to_rad);
        o->current_north_mps = p->current_mps * cos(p->current_to_rad);
        o->wind_east_mps = -p->wind_mps * sin(p->wind_from_rad);
        o->wind_north_mps = -p->wind_mps * cos(p->wind_from_rad);
    } else {
        o->t1_s = ZM_SYNTH_CALM_T1_S;
    }
    o->windsea_hs_m = o->hs_m;
    o->windsea_t1_s = o->t1_s;
    o->tm02_s = o->t1_s / T1_PER_TM02;
}

/* Sea-state memory of one grid point between time steps. */
typedef struct sea_mem {
    double h_ws, t1_ws, from_ws; /* wind sea */
    double e_old, t1_old;        /* old sea left behind by a dropping wind: m0 [m^2], T1 */
    double x_old, y_old;         /* its mean direction "from" as an energy-weighted vector */
} sea_mem;

/* Adds a partition (height h, period t1, direction from) to the totals. */
static void add_partition(double h, double t1, double from, double *e, double *m1, double *x,
                          double *y)
{
    if (!(h > 0) || !(t1 > 0))
        return;
    *e += h * h;
    *m1 += h * h / t1;
    *x += h * h * sin(from);
    *y += h * h * cos(from);
}

/* Storm point at the time of s; m is the point's memory (updated);
 * first: no history yet (spin-up). */
static void storm_point(const zm_synth_params *p, const storm_now *s, double lat, double lon,
                        sea_mem *m, int first, zm_synth_point *o)
{
    memset(o, 0, sizeof *o);
    geo g;
    dist_bearing(s->lat, s->lon, lat, lon, &g.d_m, &g.brg_rad, &g.back_rad);
    double u, v;
    storm_wind(s, &g, lat, &u, &v);
    o->wind_east_mps = u;
    o->wind_north_mps = v;
    double U = hypot(u, v);
    double wind_from = atan2(-u, -v);
    if (first) {
        memset(m, 0, sizeof *m);
        m->h_ws = windsea_grow(U, 0.0, SPINUP_S);
    } else {
        /* Old sea decays (it mostly propagates out of the cell). */
        double f = exp(-p->step_s / OLD_SEA_EFOLD_S);
        m->e_old *= f;
        m->x_old *= f;
        m->y_old *= f;
        double hmax = U < 0.1 ? 0.0 : hs_fetch_limit(U);
        if (m->h_ws > hmax) {
            /* The wind dropped or turned weaker: what it cannot sustain is no
             * longer wind sea; it is released as old sea with its period. */
            double e_rel = m->h_ws * m->h_ws - hmax * hmax;
            double m1 = (m->e_old > 0 ? m->e_old / m->t1_old : 0) + e_rel / m->t1_ws;
            m->e_old += e_rel;
            m->t1_old = m->e_old / m1;
            m->x_old += e_rel * sin(m->from_ws);
            m->y_old += e_rel * cos(m->from_ws);
            m->h_ws = hmax;
        } else {
            m->h_ws = windsea_grow(U, m->h_ws, p->step_s);
        }
    }
    m->t1_ws = windsea_tp(U, m->h_ws) / TP_PER_T1_JONSWAP;
    m->from_ws = wind_from;
    double hsw, tsw, sw_from;
    storm_swell(p, s, &g, &hsw, &tsw, &sw_from);
    o->windsea_hs_m = m->h_ws;
    o->windsea_t1_s = m->t1_ws;
    o->swell_hs_m = hsw;
    o->swell_t1_s = tsw;
    o->old_sea_hs_m = sqrt(m->e_old);
    o->old_sea_t1_s = m->e_old > 0 ? m->t1_old : 0;
    /* Partitions add in energy (m0); T1 = 2 pi m0/m1 with m1 = sum 2 pi m0_i/T1_i. */
    double e = 0, m1 = 0, x = 0, y = 0;
    add_partition(m->h_ws, m->t1_ws, wind_from, &e, &m1, &x, &y);
    add_partition(hsw, tsw, sw_from, &e, &m1, &x, &y);
    add_partition(o->old_sea_hs_m, o->old_sea_t1_s, atan2(m->x_old, m->y_old), &e, &m1, &x, &y);
    if (e > 0 && m1 > 0) {
        o->hs_m = sqrt(e);
        o->t1_s = e / m1;
        o->wave_from_rad = wrap_rad(atan2(x, y));
    } else {
        o->t1_s = ZM_SYNTH_CALM_T1_S;
        o->wave_from_rad = wrap_rad(wind_from);
    }
    o->tm02_s = o->t1_s / T1_PER_TM02;
    gulf_stream(lat, lon, &o->current_east_mps, &o->current_north_mps);
}

int zm_synth_storm_centre(const zm_synth_params *p, double t_s, double *lat_deg,
                          double *lon_deg, double *vmax_mps, zm_error *err)
{
    if (!p || p->scenario != ZM_SYNTH_NORTH_ATLANTIC_STORM)
        return zm_error_set(err, ZM_EINVAL, "storm centre asked of a scenario without one");
    if (!isfinite(t_s))
        return zm_error_set(err, ZM_EINVAL, "storm centre time must be finite");
    storm_now s;
    storm_at(p, t_s, &s);
    if (lat_deg)
        *lat_deg = s.lat;
    if (lon_deg)
        *lon_deg = s.lon;
    if (vmax_mps)
        *vmax_mps = s.vmax;
    return ZM_OK;
}

int zm_synth_eval(const zm_synth_params *p, int it, double lat_deg, double lon_deg,
                  zm_synth_point *out, zm_error *err)
{
    int nt;
    int rc = zm_synth_grid(p, &nt, NULL, NULL, err);
    if (rc)
        return rc;
    if (it < 0 || it >= nt)
        return zm_error_set(err, ZM_ERANGE, "time index %d outside 0..%d", it, nt - 1);
    if (!isfinite(lat_deg) || !isfinite(lon_deg) || fabs(lat_deg) > 90)
        return zm_error_set(err, ZM_EINVAL, "position %g, %g is not a valid point",
                            lat_deg, lon_deg);
    if (p->scenario != ZM_SYNTH_NORTH_ATLANTIC_STORM) {
        uniform_point(p, out);
        return ZM_OK;
    }
    sea_mem m;
    for (int k = 0; k <= it; k++) {
        storm_now s;
        storm_at(p, p->t_start_s + k * p->step_s, &s);
        storm_point(p, &s, lat_deg, lon_deg, &m, k == 0, out);
    }
    return ZM_OK;
}

/* ---- NetCDF writer ---- */

enum { V_HS, V_T1, V_TM02, V_DIR, V_UO, V_VO, V_UW, V_VW, NVAR };

static const struct varinfo {
    const char *name, *standard_name, *long_name, *units;
} vars[NVAR] = {
    {"VHM0", "sea_surface_wave_significant_height", "Spectral significant wave height (Hm0)",
     "m"},
    {"VTM01", "sea_surface_wave_mean_period_from_variance_spectral_density_first_frequency_moment",
     "Spectral moments (0,1) wave period (Tm01)", "s"},
    {"VTM02",
     "sea_surface_wave_mean_period_from_variance_spectral_density_second_frequency_moment",
     "Spectral moments (0,2) wave period (Tm02)", "s"},
    {"VMDR", "sea_surface_wave_from_direction", "Mean wave direction from (Mdir)", "degree"},
    {"uo", "eastward_sea_water_velocity", "Eastward velocity", "m s-1"},
    {"vo", "northward_sea_water_velocity", "Northward velocity", "m s-1"},
    {"eastward_wind", "eastward_wind", "Eastward wind speed at 10 m", "m s-1"},
    {"northward_wind", "northward_wind", "Northward wind speed at 10 m", "m s-1"},
};

typedef struct writer {
    const char *path; /* final path */
    char tmp[4200];
    int nc;
    int open;
    zm_error *err;
} writer;

static int nc_fail(writer *w, int status, const char *what)
{
    return zm_error_set(w->err, ZM_EIO, "%s: %s: %s", w->path, what, nc_strerror(status));
}

static int put_text(writer *w, int var, const char *name, const char *text)
{
    int st = nc_put_att_text(w->nc, var, name, strlen(text), text);
    return st ? nc_fail(w, st, name) : ZM_OK;
}

#define TRY(x)                                                                                   \
    do {                                                                                         \
        int rc_ = (x);                                                                           \
        if (rc_)                                                                                 \
            return rc_;                                                                          \
    } while (0)
#define NCTRY(x, what)                                                                           \
    do {                                                                                         \
        int st_ = (x);                                                                           \
        if (st_)                                                                                 \
            return nc_fail(w, st_, what);                                                        \
    } while (0)

static void describe(const zm_synth_params *p, char *buf, size_t len)
{
    int n = snprintf(buf, len,
                     "scenario=%s region=%g,%g,%g,%g res=%g deg start=%.0f s since 1970 "
                     "duration=%g h step=%g h",
                     zm_synth_scenario_name(p->scenario), p->lat_min_deg, p->lat_max_deg,
                     p->lon_min_deg, p->lon_max_deg, p->res_deg, p->t_start_s,
                     p->duration_s / 3600, p->step_s / 3600);
    if (p->scenario == ZM_SYNTH_UNIFORM_CURRENT && n > 0 && (size_t)n < len)
        snprintf(buf + n, len - (size_t)n,
                 " current=%g m/s to %g deg hs=%g m t1=%g s from %g deg wind=%g m/s from %g deg",
                 p->current_mps, p->current_to_rad / DEG, p->hs_m, p->t1_s,
                 p->wave_from_rad / DEG, p->wind_mps, p->wind_from_rad / DEG);
}

static const char *scenario_comment(zm_synth_scenario s)
{
    switch (s) {
    case ZM_SYNTH_CALM:
        return "Calm: no waves (VHM0 = 0; VTM01 = 4 s is a placeholder, irrelevant with no "
               "waves), no wind, no current.";
    case ZM_SYNTH_UNIFORM_CURRENT:
        return "Uniform fields everywhere and at all times, as given on the command line.";
    default:
        return "Winter low moving from 40N 60W to 58N 10W over 10 days, deepening to day 4 "
               "then filling; Holland (1980) vortex with 20 deg inflow plus a background "
               "westerly; wind sea from SPM/JONSWAP fetch- and duration-limited growth "
               "(equivalent-duration method, 600 km fetch, Pierson-Moskowitz cap); swell "
               "radiating ahead of the track; Gulf-Stream-like meandering jet from Cape "
               "Hatteras. Idealised: no land, not a real forecast.";
    }
}

/* A coordinate variable (double, named as its dimension and as its CF
 * standard_name) with its long_name, units, calendar (time only) and axis. */
static int define_axis(writer *w, const char *name, int dim, const char *long_name,
                       const char *units, const char *calendar, const char *axis, int *var)
{
    char what[64];
    snprintf(what, sizeof what, "defining %s", name);
    NCTRY(nc_def_var(w->nc, name, NC_DOUBLE, 1, &dim, var), what);
    TRY(put_text(w, *var, "standard_name", name));
    TRY(put_text(w, *var, "long_name", long_name));
    TRY(put_text(w, *var, "units", units));
    if (calendar)
        TRY(put_text(w, *var, "calendar", calendar));
    return put_text(w, *var, "axis", axis);
}

static int define_file(writer *w, const zm_synth_params *p, int nt, int nlat, int nlon,
                       int *dimv, int *varid)
{
    int nc = w->nc, dt, dy, dx;
    NCTRY(nc_def_dim(nc, "time", (size_t)nt, &dt), "defining dimension time");
    NCTRY(nc_def_dim(nc, "latitude", (size_t)nlat, &dy), "defining dimension latitude");
    NCTRY(nc_def_dim(nc, "longitude", (size_t)nlon, &dx), "defining dimension longitude");
    TRY(define_axis(w, "time", dt, "Time", "hours since 1970-01-01 00:00:00", "standard", "T",
                    &dimv[0]));
    TRY(define_axis(w, "latitude", dy, "Latitude", "degrees_north", NULL, "Y", &dimv[1]));
    TRY(define_axis(w, "longitude", dx, "Longitude", "degrees_east", NULL, "X", &dimv[2]));
    /* Scalar coordinate: the wind is at 10 m (CF 5.7). */
    NCTRY(nc_def_var(nc, "height", NC_DOUBLE, 0, NULL, &dimv[3]), "defining height");
    TRY(put_text(w, dimv[3], "standard_name", "height"));
    TRY(put_text(w, dimv[3], "long_name", "height above sea surface of the wind"));
    TRY(put_text(w, dimv[3], "units", "m"));
    TRY(put_text(w, dimv[3], "positive", "up"));

    int dims[3] = {dt, dy, dx};
    size_t chunk[3] = {1, (size_t)nlat, (size_t)nlon};
    float nan = NAN;
    for (int v = 0; v < NVAR; v++) {
        NCTRY(nc_def_var(nc, vars[v].name, NC_FLOAT, 3, dims, &varid[v]), vars[v].name);
        NCTRY(nc_def_var_chunking(nc, varid[v], NC_CHUNKED, chunk), vars[v].name);
        if (p->deflate_level > 0)
            NCTRY(nc_def_var_deflate(nc, varid[v], 1, 1, p->deflate_level), vars[v].name);
        if (p->scenario == ZM_SYNTH_NORTH_ATLANTIC_STORM) {
            int bits = QUANT_BITS;
            NCTRY(nc_put_att_int(nc, varid[v], "zermelo_bitround_significant_bits", NC_INT, 1,
                                 &bits),
                  vars[v].name);
        }
        NCTRY(nc_put_att_float(nc, varid[v], "_FillValue", NC_FLOAT, 1, &nan), vars[v].name);
        TRY(put_text(w, varid[v], "standard_name", vars[v].standard_name));
        TRY(put_text(w, varid[v], "long_name", vars[v].long_name));
        TRY(put_text(w, varid[v], "units", vars[v].units));
        TRY(put_text(w, varid[v], "cell_methods", "time: point"));
        if (v == V_UW || v == V_VW)
            TRY(put_text(w, varid[v], "coordinates", "height"));
        if (v == V_T1)
            TRY(put_text(w, varid[v], "comment",
                         "Tm01 = 1.086 Tm02 (ITTC / Pierson-Moskowitz spectrum shape)"));
    }
    char desc[512];
    describe(p, desc, sizeof desc);
    char title[160];
    snprintf(title, sizeof title, "Zermelo synthetic forecast: %s (not a real forecast)",
             zm_synth_scenario_name(p->scenario));
    TRY(put_text(w, NC_GLOBAL, "Conventions", "CF-1.8"));
    TRY(put_text(w, NC_GLOBAL, "title", title));
    TRY(put_text(w, NC_GLOBAL, "institution", "Zermelo weather-routing project (synthetic)"));
    TRY(put_text(w, NC_GLOBAL, "source",
                 "zermelo synth " ZM_VERSION ": synthetic, deterministic analytic scenario "
                 "(no observations, no model run); CMEMS-style variable names"));
    char hist[700];
    snprintf(hist, sizeof hist,
             "Created by zermelo synth " ZM_VERSION " (%s). Deterministic: the same parameters "
             "give the same values.",
             desc);
    TRY(put_text(w, NC_GLOBAL, "history", hist));
    TRY(put_text(w, NC_GLOBAL, "comment", scenario_comment(p->scenario)));
    TRY(put_text(w, NC_GLOBAL, "zermelo_synth_scenario", zm_synth_scenario_name(p->scenario)));
    TRY(put_text(w, NC_GLOBAL, "zermelo_synth_parameters", desc));
    NCTRY(nc_enddef(nc), "ending definitions");
    return ZM_OK;
}

/* The storm's smooth fields have noisy low mantissa bits that zlib cannot
 * compress: keep QUANT_BITS significant bits (BitRound, Kloewer et al. 2021,
 * Nat. Comput. Sci. 1:713; relative error <= 2^-13, e.g. 1 mm of a 10 m Hs),
 * which halves the file. Done here rather than by nc_def_var_quantize so
 * that directions can be kept below 360 after rounding. Uniform scenarios
 * stay exact (they compress anyway). */
static float bitround(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    const int drop = 23 - QUANT_BITS;
    u = (u + (1u << (drop - 1))) & ~((1u << drop) - 1u); /* round half away from zero */
    memcpy(&x, &u, sizeof x);
    return x;
}

static float to_deg360(double rad, int quantise)
{
    double d = fmod(rad / DEG, 360.0);
    if (d < 0)
        d += 360.0;
    float f = (float)d;
    if (quantise)
        f = bitround(f);
    return f >= 360.0f ? 0.0f : f;
}

static int write_data(writer *w, const zm_synth_params *p, int nt, int nlat, int nlon,
                      const int *dimv, const int *varid)
{
    size_t npt = (size_t)nlat * (size_t)nlon;
    double *lat = malloc(sizeof *lat * (size_t)nlat), *lon = malloc(sizeof *lon * (size_t)nlon);
    double *time = malloc(sizeof *time * (size_t)nt);
    sea_mem *mem = calloc(npt, sizeof *mem);
    float *buf = malloc(sizeof *buf * npt * NVAR);
    int rc = ZM_OK;
    if (!lat || !lon || !time || !mem || !buf) {
        rc = zm_error_set(w->err, ZM_ENOMEM, "%s: out of memory for a %d x %d grid", w->path,
                          nlat, nlon);
        goto done;
    }
    for (int j = 0; j < nlat; j++)
        lat[j] = p->lat_min_deg + j * p->res_deg;
    for (int i = 0; i < nlon; i++)
        lon[i] = p->lon_min_deg + i * p->res_deg;
    for (int k = 0; k < nt; k++)
        time[k] = (p->t_start_s + k * p->step_s) / 3600.0;
    int st;
    double height = 10.0;
    if ((st = nc_put_var_double(w->nc, dimv[0], time)) ||
        (st = nc_put_var_double(w->nc, dimv[1], lat)) ||
        (st = nc_put_var_double(w->nc, dimv[2], lon)) ||
        (st = nc_put_var_double(w->nc, dimv[3], &height))) {
        rc = nc_fail(w, st, "writing coordinates");
        goto done;
    }
    zm_synth_point o;
    int storm = p->scenario == ZM_SYNTH_NORTH_ATLANTIC_STORM;
    for (int k = 0; k < nt; k++) {
        storm_now s;
        if (storm)
            storm_at(p, p->t_start_s + k * p->step_s, &s);
        else
            uniform_point(p, &o);
        for (size_t n = 0; n < npt; n++) {
            if (storm)
                storm_point(p, &s, lat[n / (size_t)nlon], lon[n % (size_t)nlon], &mem[n],
                            k == 0, &o);
            const double val[NVAR] = {o.hs_m,           o.t1_s,           o.tm02_s,
                                      0,                o.current_east_mps, o.current_north_mps,
                                      o.wind_east_mps, o.wind_north_mps};
            for (int v = 0; v < NVAR; v++) {
                if (!isfinite(val[v])) {
                    rc = zm_error_set(w->err, ZM_ERANGE,
                                      "%s: %s is not finite at time index %d, lat %g, lon %g "
                                      "(scenario bug)",
                                      w->path, vars[v].name, k, lat[n / (size_t)nlon],
                                      lon[n % (size_t)nlon]);
                    goto done;
                }
                buf[(size_t)v * npt + n] = storm ? bitround((float)val[v]) : (float)val[v];
            }
            buf[(size_t)V_DIR * npt + n] = to_deg360(o.wave_from_rad, storm);
        }
        size_t start[3] = {(size_t)k, 0, 0}, count[3] = {1, (size_t)nlat, (size_t)nlon};
        for (int v = 0; v < NVAR; v++)
            if ((st = nc_put_vara_float(w->nc, varid[v], start, count, buf + (size_t)v * npt))) {
                rc = nc_fail(w, st, vars[v].name);
                goto done;
            }
    }
done:
    free(lat);
    free(lon);
    free(time);
    free(mem);
    free(buf);
    return rc;
}

/* Temporary name in the folder of path: "DIR/.BASE.tmp-PID-N". */
static int temp_name(writer *w)
{
    static unsigned counter;
    const char *slash = strrchr(w->path, '/');
    int dirlen = slash ? (int)(slash - w->path + 1) : 0;
    const char *base = slash ? slash + 1 : w->path;
    if (!*base)
        return zm_error_set(w->err, ZM_EINVAL, "output path '%s' names a folder",
                            w->path);
    int n = snprintf(w->tmp, sizeof w->tmp, "%.*s.%s.tmp-%ld-%u", dirlen, w->path, base,
                     (long)getpid(), counter++);
    if (n < 0 || (size_t)n >= sizeof w->tmp)
        return zm_error_set(w->err, ZM_EINVAL, "output path too long");
    return ZM_OK;
}

int zm_synth_write(const zm_synth_params *p, const char *path, zm_error *err)
{
    int nt, nlat, nlon;
    int rc = zm_synth_grid(p, &nt, &nlat, &nlon, err);
    if (rc)
        return rc;
    if (!path || !*path)
        return zm_error_set(err, ZM_EINVAL, "no output path");
    writer w = {.path = path, .err = err};
    if ((rc = temp_name(&w)))
        return rc;
    int st = nc_create(w.tmp, NC_NETCDF4 | NC_NOCLOBBER, &w.nc);
    if (st) {
        /* netCDF's codes for a missing or read-only folder are vague: ask the system. */
        char dir[4200];
        const char *slash = strrchr(path, '/');
        snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) + (slash == path) : 1,
                 slash ? path : ".");
        const char *why = access(dir, W_OK) != 0 ? strerror(errno) : nc_strerror(st);
        return zm_error_set(err, ZM_EIO, "%s: cannot create a file in folder '%s': %s", path,
                            dir, why);
    }
    /* so that a signal handler can remove it (zermelo/tempfiles.h) */
    int slot = zm_temp_register(w.tmp);
    int dimv[4], varid[NVAR];
    rc = define_file(&w, p, nt, nlat, nlon, dimv, varid);
    if (!rc)
        rc = write_data(&w, p, nt, nlat, nlon, dimv, varid);
    if (!rc) {
        st = nc_close(w.nc);
        if (st)
            rc = zm_error_set(err, ZM_EIO, "%s: closing: %s", path, nc_strerror(st));
    } else {
        nc_abort(w.nc);
    }
    if (!rc && rename(w.tmp, path) != 0)
        rc = zm_error_set(err, ZM_EIO, "%s: cannot rename the temporary file into place: %s",
                          path, strerror(errno));
    if (rc)
        remove(w.tmp); /* no partial file; ENOENT (already removed by nc_abort) is fine */
    zm_temp_unregister(slot);
    return rc;
}
