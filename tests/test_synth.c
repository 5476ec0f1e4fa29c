/* Tests of the synthetic forecasts: files read back with netCDF-C directly
 * (dims, CF attributes, values), the storm's physics against its stated
 * ranges and growth limits, atomic writing and determinism.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <dirent.h>
#include <math.h>
#include <netcdf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "helpers.h"
#include "zermelo/forecast.h"
#include "zermelo/synth.h"

#define DEGR (M_PI / 180.0)
#define G 9.80665

static char tmpdir[64];

static void mk_tmpdir(void)
{
    temp_dir_make(tmpdir, sizeof tmpdir, "synth");
}

/* Removes the test folder and everything in it (plain files only). */
static void rm_tmpdir(void)
{
    temp_dir_remove(tmpdir);
}

static void path_in(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", tmpdir, name);
}

/* Whole variable as float (any shape); returns the number of values. */
static size_t read_float(int nc, const char *name, float **out)
{
    int v, nd, dims[8];
    cr_assert_eq(nc_inq_varid(nc, name, &v), NC_NOERR, "variable %s missing", name);
    cr_assert_eq(nc_inq_varndims(nc, v, &nd), NC_NOERR);
    cr_assert_eq(nc_inq_vardimid(nc, v, dims), NC_NOERR);
    size_t n = 1;
    for (int i = 0; i < nd; i++) {
        size_t len;
        nc_inq_dimlen(nc, dims[i], &len);
        n *= len;
    }
    *out = malloc(n * sizeof **out);
    cr_assert(*out);
    cr_assert_eq(nc_get_var_float(nc, v, *out), NC_NOERR, "reading %s", name);
    return n;
}

static size_t read_double(int nc, const char *name, double **out)
{
    int v, dim;
    cr_assert_eq(nc_inq_varid(nc, name, &v), NC_NOERR, "variable %s missing", name);
    nc_inq_vardimid(nc, v, &dim);
    size_t n;
    nc_inq_dimlen(nc, dim, &n);
    *out = malloc(n * sizeof **out);
    cr_assert(*out);
    cr_assert_eq(nc_get_var_double(nc, v, *out), NC_NOERR);
    return n;
}

static void expect_att(int nc, int var, const char *att, const char *want)
{
    size_t len;
    char buf[1024];
    cr_assert_eq(nc_inq_attlen(nc, var, att, &len), NC_NOERR, "attribute %s missing", att);
    cr_assert(len < sizeof buf);
    cr_assert_eq(nc_get_att_text(nc, var, att, buf), NC_NOERR);
    buf[len] = '\0';
    cr_assert_str_eq(buf, want, "attribute %s", att);
}

static int var_id(int nc, const char *name)
{
    int v;
    cr_assert_eq(nc_inq_varid(nc, name, &v), NC_NOERR, "variable %s missing", name);
    return v;
}

static const char *const names[8] = {"VHM0", "VTM01", "VTM02", "VMDR",
                                     "uo",   "vo",    "eastward_wind", "northward_wind"};

/* A small grid used by most tests. */
static void small(zm_synth_params *p, zm_synth_scenario s)
{
    zm_synth_defaults(p, s);
    p->lat_min_deg = 40;
    p->lat_max_deg = 42;
    p->lon_min_deg = -20;
    p->lon_max_deg = -17;
    p->res_deg = 0.5;
    p->duration_s = 12 * 3600.0;
}

/* The CF/CMEMS layout every scenario writes (CMEMS product user manuals of
 * GLOBAL_ANALYSISFORECAST_WAV_001_027 and _PHY_001_024, CF conventions 1.8). */
static void check_layout(int nc, const zm_synth_params *p, int nt, int ny, int nx)
{
    const char *dn[3] = {"time", "latitude", "longitude"};
    size_t want[3] = {(size_t)nt, (size_t)ny, (size_t)nx};
    for (int i = 0; i < 3; i++) {
        int d;
        size_t len;
        cr_assert_eq(nc_inq_dimid(nc, dn[i], &d), NC_NOERR, "dimension %s", dn[i]);
        nc_inq_dimlen(nc, d, &len);
        cr_assert_eq(len, want[i], "length of %s", dn[i]);
    }
    expect_att(nc, NC_GLOBAL, "Conventions", "CF-1.8");
    expect_att(nc, var_id(nc, "time"), "units", "hours since 1970-01-01 00:00:00");
    expect_att(nc, var_id(nc, "time"), "calendar", "standard");
    expect_att(nc, var_id(nc, "latitude"), "units", "degrees_north");
    expect_att(nc, var_id(nc, "longitude"), "units", "degrees_east");
    const char *sn[8] = {
        "sea_surface_wave_significant_height",
        "sea_surface_wave_mean_period_from_variance_spectral_density_first_frequency_moment",
        "sea_surface_wave_mean_period_from_variance_spectral_density_second_frequency_moment",
        "sea_surface_wave_from_direction",
        "eastward_sea_water_velocity",
        "northward_sea_water_velocity",
        "eastward_wind",
        "northward_wind"};
    const char *un[8] = {"m", "s", "s", "degree", "m s-1", "m s-1", "m s-1", "m s-1"};
    for (int i = 0; i < 8; i++) {
        int v = var_id(nc, names[i]), nd, dims[3];
        nc_type type;
        nc_inq_vartype(nc, v, &type);
        cr_assert_eq(type, NC_FLOAT, "%s is float32", names[i]);
        nc_inq_varndims(nc, v, &nd);
        cr_assert_eq(nd, 3);
        nc_inq_vardimid(nc, v, dims);
        for (int k = 0; k < 3; k++) {
            char dname[NC_MAX_NAME + 1];
            nc_inq_dimname(nc, dims[k], dname);
            cr_assert_str_eq(dname, dn[k], "%s dimension %d", names[i], k);
        }
        expect_att(nc, v, "standard_name", sn[i]);
        expect_att(nc, v, "units", un[i]);
    }
    /* Global title/source/history say what the file is. */
    char buf[1024];
    size_t len;
    const char *g[3] = {"title", "source", "history"};
    for (int i = 0; i < 3; i++) {
        cr_assert_eq(nc_inq_attlen(nc, NC_GLOBAL, g[i], &len), NC_NOERR);
        cr_assert(len < sizeof buf);
        nc_get_att_text(nc, NC_GLOBAL, g[i], buf);
        buf[len] = '\0';
        cr_assert(strstr(buf, "synthetic") || strstr(buf, "Deterministic") ||
                      strstr(buf, "not a real forecast"),
                  "%s: %s", g[i], buf);
    }
    /* Coordinates: latitude ascending, longitude in -180..180, times 3-hourly. */
    double *lat, *lon, *t;
    read_double(nc, "latitude", &lat);
    read_double(nc, "longitude", &lon);
    read_double(nc, "time", &t);
    for (int j = 0; j < ny; j++)
        cr_assert_float_eq(lat[j], p->lat_min_deg + j * p->res_deg, 1e-12);
    for (int i = 0; i < nx; i++) {
        cr_assert_float_eq(lon[i], p->lon_min_deg + i * p->res_deg, 1e-12);
        cr_assert(lon[i] >= -180 && lon[i] <= 180);
    }
    for (int k = 0; k < nt; k++) /* hours since 1970, exact in double */
        cr_assert_float_eq(t[k], p->t_start_s / 3600 + k * p->step_s / 3600, 1e-9);
    free(lat);
    free(lon);
    free(t);
}

Test(synth, calm_file_is_cf_and_all_zero)
{
    mk_tmpdir();
    zm_synth_params p;
    small(&p, ZM_SYNTH_CALM);
    char path[128];
    path_in(path, sizeof path, "calm.nc");
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    int nt, ny, nx;
    cr_assert_eq(zm_synth_grid(&p, &nt, &ny, &nx, NULL), ZM_OK);
    /* 2 deg / 0.5 + 1, 3 deg / 0.5 + 1, 12 h / 3 h + 1 */
    cr_assert(nt == 5 && ny == 5 && nx == 7);
    int nc;
    cr_assert_eq(nc_open(path, NC_NOWRITE, &nc), NC_NOERR);
    check_layout(nc, &p, nt, ny, nx);
    /* Calm by definition: zero waves, wind, current; T1 the documented
     * placeholder and Tm02 = T1/1.086 (ITTC 1978 spectrum). Exact in float
     * up to one rounding of the division. */
    const double want[8] = {0, ZM_SYNTH_CALM_T1_S, ZM_SYNTH_CALM_T1_S / 1.086, 0, 0, 0, 0, 0};
    for (int i = 0; i < 8; i++) {
        float *d;
        size_t n = read_float(nc, names[i], &d);
        cr_assert_eq(n, (size_t)(nt * ny * nx));
        for (size_t k = 0; k < n; k++)
            cr_assert_float_eq((double)d[k], want[i], 1e-6 * (1 + want[i]), "%s[%zu] = %g",
                               names[i], k, (double)d[k]);
        free(d);
    }
    nc_close(nc);
    rm_tmpdir();
}

Test(synth, uniform_current_equals_parameters)
{
    mk_tmpdir();
    zm_synth_params p;
    small(&p, ZM_SYNTH_UNIFORM_CURRENT);
    p.current_mps = 1.37;
    p.current_to_rad = 63.5 * DEGR;
    p.hs_m = 2.85;
    p.t1_s = 7.35;
    p.wave_from_rad = 212.5 * DEGR;
    p.wind_mps = 12.4;
    p.wind_from_rad = 251.0 * DEGR;
    char path[128];
    path_in(path, sizeof path, "u.nc");
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    int nc;
    cr_assert_eq(nc_open(path, NC_NOWRITE, &nc), NC_NOERR);
    int nt, ny, nx;
    zm_synth_grid(&p, &nt, &ny, &nx, NULL);
    check_layout(nc, &p, nt, ny, nx);
    /* Conventions (CMEMS and CF 1.8): current "to", waves and wind "from",
     * components eastward/northward. Float32 storage: relative 1e-6. */
    const double want[8] = {2.85,
                            7.35,
                            7.35 / 1.086,
                            212.5,
                            1.37 * sin(63.5 * DEGR),
                            1.37 * cos(63.5 * DEGR),
                            -12.4 * sin(251.0 * DEGR),
                            -12.4 * cos(251.0 * DEGR)};
    for (int i = 0; i < 8; i++) {
        float *d;
        size_t n = read_float(nc, names[i], &d);
        for (size_t k = 0; k < n; k++)
            cr_assert_float_eq((double)d[k], want[i], 1e-6 * (1 + fabs(want[i])), "%s = %g, want %g",
                               names[i], (double)d[k], want[i]);
        free(d);
    }
    nc_close(nc);
    /* Current only: waves and wind are zero unless given. */
    small(&p, ZM_SYNTH_UNIFORM_CURRENT);
    p.current_mps = 0.8;
    p.current_to_rad = M_PI; /* to the south */
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(nc_open(path, NC_NOWRITE, &nc), NC_NOERR);
    float *hs, *vo, *uw;
    size_t n = read_float(nc, "VHM0", &hs);
    read_float(nc, "vo", &vo);
    read_float(nc, "eastward_wind", &uw);
    for (size_t k = 0; k < n; k++) {
        cr_assert_eq(hs[k], 0.0f);
        cr_assert_eq(uw[k], 0.0f);
        cr_assert_float_eq((double)vo[k], -0.8, 1e-6);
    }
    free(hs);
    free(vo);
    free(uw);
    nc_close(nc);
    rm_tmpdir();
}

/* Storm on a 1-degree grid over the whole track (fast, also under ASan). */
static void storm_grid(zm_synth_params *p)
{
    zm_synth_defaults(p, ZM_SYNTH_NORTH_ATLANTIC_STORM);
    p->lat_min_deg = 28;
    p->lat_max_deg = 64;
    p->lon_min_deg = -80;
    p->lon_max_deg = -4;
    p->res_deg = 1.0;
}

/* Great-circle distance, haversine, m. */
static double gc_m(double la1, double lo1, double la2, double lo2)
{
    double a = pow(sin(0.5 * (la2 - la1) * DEGR), 2) +
               cos(la1 * DEGR) * cos(la2 * DEGR) * pow(sin(0.5 * (lo2 - lo1) * DEGR), 2);
    return 2 * 6371008.8 * asin(sqrt(a));
}

Test(synth, storm_waves_wind_and_current)
{
    mk_tmpdir();
    zm_synth_params p;
    storm_grid(&p);
    char path[128];
    path_in(path, sizeof path, "storm.nc");
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    int nt, ny, nx, nc;
    zm_synth_grid(&p, &nt, &ny, &nx, NULL);
    cr_assert(nt == 81 && ny == 37 && nx == 77);
    cr_assert_eq(nc_open(path, NC_NOWRITE, &nc), NC_NOERR);
    check_layout(nc, &p, nt, ny, nx);
    float *f[8];
    for (int i = 0; i < 8; i++)
        read_float(nc, names[i], &f[i]);
    nc_close(nc);
    size_t npt = (size_t)ny * (size_t)nx;
    double hs_all = 0, wind_all = 0;
    int k_hs_all = -1;
    for (int k = 0; k < nt; k++) {
        double hmax = 0, wmax = 0;
        size_t imax = 0;
        for (size_t n = 0; n < npt; n++) {
            size_t q = (size_t)k * npt + n;
            double x[8];
            for (int i = 0; i < 8; i++) {
                x[i] = (double)f[i][q];
                cr_assert(isfinite(x[i]), "%s not finite", names[i]);
            }
            /* Periods positive; direction in [0, 360); Tm01 = 1.086 Tm02
             * (ITTC 1978 spectrum) within BitRound quantisation (12
             * bits: 2^-13 relative each). */
            cr_assert(x[0] >= 0 && x[1] > 0 && x[2] > 0);
            cr_assert(x[3] >= 0 && x[3] < 360);
            cr_assert_float_eq(x[1] / x[2], 1.086, 1.086 * 3e-4);
            double w = hypot(x[6], x[7]);
            if (x[0] > hmax) {
                hmax = x[0];
                imax = n;
            }
            wmax = fmax(wmax, w);
        }
        if (hmax > hs_all) {
            hs_all = hmax;
            k_hs_all = k;
        }
        wind_all = fmax(wind_all, wmax);
        /* From day 2 to day 8 the storm's sea dominates: the Hs maximum lies
         * within 900 km of the centre (2-3 radii of maximum wind of
         * 350-500 km, the brief's "several hundred km"). */
        if (k >= 16 && k <= 64) {
            double la, lo;
            cr_assert_eq(zm_synth_storm_centre(&p, p.t_start_s + k * p.step_s, &la, &lo, NULL,
                                               NULL),
                         ZM_OK);
            double jla = p.lat_min_deg + (double)(imax / (size_t)nx) * p.res_deg;
            double ilo = p.lon_min_deg + (double)(imax % (size_t)nx) * p.res_deg;
            double d = gc_m(la, lo, jla, ilo);
            cr_assert(d < 900e3, "step %d: Hs max %.2f m at %g,%g is %.0f km from centre %g,%g",
                      k, hmax, jla, ilo, d / 1e3, la, lo);
        }
    }
    /* Brief: Hs 8-12 m near the maximum winds, winds 25-30 m/s; peak
     * intensity on day 4 (documented track), the sea peaks with it or after
     * (growth lag) but before day 6. */
    cr_assert(hs_all >= 8 && hs_all <= 12, "Hs max %.2f m", hs_all);
    cr_assert(wind_all >= 25 && wind_all <= 30, "wind max %.2f m/s", wind_all);
    cr_assert(k_hs_all >= 24 && k_hs_all <= 48, "Hs peaks at step %d", k_hs_all);

    /* Gulf Stream: at 70 W the strongest current of the column is the jet
     * core, 1-2 m/s (brief), at the documented axis latitude within the grid
     * spacing, and equal to the stated core 1.8 exp(-x/25), x = 5.5 deg east
     * of Hatteras (synth.h / README formula), in the file within float
     * rounding and quantisation. */
    double alat, core;
    zm_synth_gulf_stream_axis(-70, &alat, &core);
    cr_assert_float_eq(core, 1.8 * exp(-5.5 / 25), 1e-3, "core %.4f", core);
    int i70 = (int)lround((-70 - p.lon_min_deg) / p.res_deg);
    double smax = 0, slat = 0;
    for (int j = 0; j < ny; j++) {
        size_t q = (size_t)j * (size_t)nx + (size_t)i70;
        double s = hypot((double)f[4][q], (double)f[5][q]);
        if (s > smax) {
            smax = s;
            slat = p.lat_min_deg + j * p.res_deg;
        }
    }
    cr_assert(fabs(slat - alat) <= 0.5 * p.res_deg + 1e-9, "core at %g, axis %g", slat, alat);
    cr_assert(smax > 1.0 && smax <= 2.0, "core speed on the grid %.3f", smax);
    zm_synth_point o;
    cr_assert_eq(zm_synth_eval(&p, 0, alat, -70, &o, &err), ZM_OK, "%s", err.msg);
    cr_assert_float_eq(hypot(o.current_east_mps, o.current_north_mps), core, 1e-9);
    /* Tens of km wide: at 100 km across the axis less than a tenth remains
     * (Gaussian half-width 45 km: exp(-(100/45)^2) = 0.007). */
    cr_assert_eq(zm_synth_eval(&p, 0, alat + 100e3 / 6371008.8 / DEGR, -70, &o, &err), ZM_OK);
    cr_assert(hypot(o.current_east_mps, o.current_north_mps) < 0.1 * core);

    /* The file holds what zm_synth_eval computes (same code path) within
     * the quantisation (2^-13 relative) -- checked at a few points. */
    const int pts[][3] = {{32, 18, 38}, {40, 20, 45}, {8, 12, 20}, {72, 25, 60}};
    for (int c = 0; c < 4; c++) {
        int k = pts[c][0], j = pts[c][1], i = pts[c][2];
        cr_assert_eq(zm_synth_eval(&p, k, p.lat_min_deg + j, p.lon_min_deg + i, &o, &err), ZM_OK);
        size_t q = (size_t)k * npt + (size_t)j * (size_t)nx + (size_t)i;
        cr_assert_float_eq((double)f[0][q], o.hs_m, 2.5e-4 * o.hs_m + 1e-6);
        cr_assert_float_eq((double)f[1][q], o.t1_s, 2.5e-4 * o.t1_s);
        cr_assert_float_eq((double)f[6][q], o.wind_east_mps,
                           2.5e-4 * fabs(o.wind_east_mps) + 1e-6);
        cr_assert_float_eq((double)f[5][q], o.current_north_mps,
                           2.5e-4 * fabs(o.current_north_mps) + 1e-6);
    }
    for (int i = 0; i < 8; i++)
        free(f[i]);
    rm_tmpdir();
}

Test(synth, storm_growth_limits_and_swell)
{
    zm_synth_params p;
    storm_grid(&p);
    zm_error err = {0};
    zm_synth_point o;
    /* The wind sea never exceeds the fully-developed limit of the local
     * wind, g Hs/U^2 = 0.2433 (Pierson-Moskowitz via SPM 1984, ACES WGFD)
     * nor the fetch-limited JONSWAP value for the 600 km fetch,
     * g Hs/U^2 = 1.6e-3 (gX/U^2)^(1/2) (Hasselmann et al. 1973). Sampled on
     * a 4-degree lattice at days 2, 4 and 6; tolerance: rounding only. */
    const int ks[3] = {16, 32, 48};
    for (int c = 0; c < 3; c++)
        for (double la = 30; la <= 62; la += 4)
            for (double lo = -76; lo <= -6; lo += 4) {
                cr_assert_eq(zm_synth_eval(&p, ks[c], la, lo, &o, &err), ZM_OK, "%s", err.msg);
                double U = hypot(o.wind_east_mps, o.wind_north_mps);
                double fd = 0.2433 * U * U / G;
                double fl = 1.6e-3 * sqrt(G * 600e3 / (U * U)) * U * U / G;
                cr_assert(o.windsea_hs_m <= fmin(fd, fl) * (1 + 1e-12) + 1e-12,
                          "wind sea %.3f m > limit %.3f m at U %.2f m/s", o.windsea_hs_m,
                          fmin(fd, fl), U);
                /* Partitions add in energy. */
                double e = o.windsea_hs_m * o.windsea_hs_m + o.swell_hs_m * o.swell_hs_m +
                           o.old_sea_hs_m * o.old_sea_hs_m;
                cr_assert_float_eq(o.hs_m, sqrt(e), 1e-9);
            }
    /* Swell radiates ahead: on day 4 the centre is near 49 N 40 W
     * (documented track); 2000 km to its east-south-east (45 N 20 W) the
     * swell exceeds 1.5 m with a longer period than the local wind sea, and
     * the total exceeds what the light local wind could raise; 2000 km
     * behind (west, 45 N 66 W) there is no swell to speak of (< 0.3 m). */
    cr_assert_eq(zm_synth_eval(&p, 32, 45, -20, &o, &err), ZM_OK);
    double U = hypot(o.wind_east_mps, o.wind_north_mps);
    cr_assert(o.swell_hs_m > 1.5, "swell ahead %.2f m", o.swell_hs_m);
    cr_assert(o.swell_t1_s > o.windsea_t1_s + 3, "swell T1 %.1f s, wind sea %.1f s",
              o.swell_t1_s, o.windsea_t1_s);
    cr_assert(o.hs_m > 0.2433 * U * U / G, "Hs %.2f m, local wind %.1f m/s", o.hs_m, U);
    cr_assert_eq(zm_synth_eval(&p, 32, 45, -66, &o, &err), ZM_OK);
    cr_assert(o.swell_hs_m < 0.3, "swell behind %.2f m", o.swell_hs_m);
    /* The storm is cyclonic (counter-clockwise): south of the centre the
     * wind blows from the west, north of it from the east. */
    double la, lo;
    zm_synth_storm_centre(&p, p.t_start_s + 32 * p.step_s, &la, &lo, NULL, NULL);
    cr_assert_eq(zm_synth_eval(&p, 32, la - 4, lo, &o, &err), ZM_OK);
    cr_assert(o.wind_east_mps > 10, "south of centre u = %.1f", o.wind_east_mps);
    cr_assert_eq(zm_synth_eval(&p, 32, la + 4, lo, &o, &err), ZM_OK);
    cr_assert(o.wind_east_mps < -5, "north of centre u = %.1f", o.wind_east_mps);
    /* Track: documented end points 40 N 60 W -> 58 N 10 W over 240 h. */
    double vmax;
    zm_synth_storm_centre(&p, p.t_start_s, &la, &lo, &vmax, NULL);
    cr_assert(fabs(la - 40) < 1e-9 && fabs(lo + 60) < 1e-9);
    zm_synth_storm_centre(&p, p.t_start_s + ZM_SYNTH_STORM_LIFE_S, &la, &lo, &vmax, NULL);
    cr_assert(fabs(la - 58) < 1e-9 && fabs(lo + 10) < 1e-9);
}

/* Variables' bytes of two files. */
static void same_data(const char *a, const char *b)
{
    int na, nb;
    cr_assert_eq(nc_open(a, NC_NOWRITE, &na), NC_NOERR);
    cr_assert_eq(nc_open(b, NC_NOWRITE, &nb), NC_NOERR);
    for (int i = 0; i < 8; i++) {
        float *x, *y;
        size_t n = read_float(na, names[i], &x);
        size_t m = read_float(nb, names[i], &y);
        cr_assert_eq(n, m);
        cr_assert(memcmp(x, y, n * sizeof *x) == 0, "%s differs between runs", names[i]);
        free(x);
        free(y);
    }
    nc_close(na);
    nc_close(nb);
}

Test(synth, deterministic)
{
    mk_tmpdir();
    zm_synth_params p;
    storm_grid(&p);
    p.res_deg = 2.0;
    p.duration_s = 120 * 3600.0;
    char a[128], b[128];
    path_in(a, sizeof a, "a.nc");
    path_in(b, sizeof b, "b.nc");
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&p, a, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_synth_write(&p, b, &err), ZM_OK, "%s", err.msg);
    same_data(a, b);
    rm_tmpdir();
}

Test(synth, atomic_write_leaves_nothing_on_error)
{
    mk_tmpdir();
    zm_synth_params p;
    small(&p, ZM_SYNTH_CALM);
    zm_error err = {0};
    char path[160];
    /* A folder that does not exist: ZM_EIO naming the folder, nothing made. */
    path_in(path, sizeof path, "no-such-dir/x.nc");
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_EIO);
    cr_assert(strstr(err.msg, "no-such-dir"), "%s", err.msg);
    cr_assert_eq(count_entries(tmpdir), 0);
    /* The target is a folder: the rename fails after a complete write; the
     * temporary file is removed and the folder untouched. */
    path_in(path, sizeof path, "adir");
    cr_assert_eq(mkdir(path, 0755), 0);
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_EIO);
    cr_assert(strstr(err.msg, "rename"), "%s", err.msg);
    cr_assert_eq(count_entries(tmpdir), 1, "a temporary file was left behind");
    struct stat st;
    cr_assert(stat(path, &st) == 0 && S_ISDIR(st.st_mode));
    /* Bad parameters leave an existing file as it was. */
    path_in(path, sizeof path, "keep.nc");
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(stat(path, &st), 0);
    off_t size = st.st_size;
    zm_synth_params bad = p;
    bad.res_deg = -1;
    cr_assert_eq(zm_synth_write(&bad, path, &err), ZM_ERANGE);
    cr_assert(stat(path, &st) == 0 && st.st_size == size);
    /* A good write replaces it (rename over the old file). */
    p.lat_max_deg = 44;
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    int nc, d;
    size_t len;
    cr_assert_eq(nc_open(path, NC_NOWRITE, &nc), NC_NOERR);
    nc_inq_dimid(nc, "latitude", &d);
    nc_inq_dimlen(nc, d, &len);
    nc_close(nc);
    cr_assert_eq(len, 9); /* 40..44 every 0.5 */
    cr_assert_eq(count_entries(tmpdir), 2); /* adir and keep.nc, no temporaries */
    rm_tmpdir();
}

Test(synth, bad_parameters_name_the_quantity)
{
    zm_synth_params p;
    zm_error err = {0};
    small(&p, ZM_SYNTH_CALM);
    p.res_deg = 0;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "res"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    p.lat_min_deg = 50;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "latitude"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    p.lon_max_deg = 200;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "longitude"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    p.step_s = 0;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "time step"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    p.duration_s = NAN;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "finite"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    p.deflate_level = 12;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "deflate"), "%s", err.msg);
    small(&p, ZM_SYNTH_UNIFORM_CURRENT);
    p.hs_m = 2;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "t1"), "%s", err.msg);
    small(&p, ZM_SYNTH_UNIFORM_CURRENT);
    p.current_mps = -1;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "current"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    p.res_deg = 1e-4; /* 2e4 x 3e4 x 5 values */
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "too large"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    p.scenario = (zm_synth_scenario)7;
    cr_assert_eq(zm_synth_grid(&p, NULL, NULL, NULL, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "scenario"), "%s", err.msg);
    small(&p, ZM_SYNTH_CALM);
    cr_assert_eq(zm_synth_write(&p, "", &err), ZM_EINVAL);
    cr_assert_eq(zm_synth_write(&p, "/tmp/", &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "folder"), "%s", err.msg);
    zm_synth_point o;
    cr_assert_eq(zm_synth_eval(&p, 5, 41, -18, &o, &err), ZM_ERANGE); /* nt = 5 */
    cr_assert(strstr(err.msg, "time index"), "%s", err.msg);
    cr_assert_eq(zm_synth_eval(&p, 0, NAN, -18, &o, &err), ZM_EINVAL);
    cr_assert_eq(zm_synth_storm_centre(&p, 0, NULL, NULL, NULL, &err), ZM_EINVAL);
    /* Names round-trip. */
    for (int s = 0; s <= (int)ZM_SYNTH_NORTH_ATLANTIC_STORM; s++)
        cr_assert_eq(zm_synth_scenario_parse(zm_synth_scenario_name((zm_synth_scenario)s)), s);
    cr_assert_eq(zm_synth_scenario_parse("hurricane"), -1);
    cr_assert_null(zm_synth_scenario_name((zm_synth_scenario)3));
}

/* The project's own reader (issue 4) finds every field of a synthetic file
 * by its CF standard_name / CMEMS name and samples at a grid node what
 * zm_synth_eval gives there (bilinear and linear interpolation are exact at
 * nodes and steps; tolerance: the storm's 12-bit quantisation, 2^-13). */
Test(synth, read_back_through_zm_forecast_open)
{
    mk_tmpdir();
    zm_synth_params p;
    storm_grid(&p);
    p.res_deg = 2.0;
    p.duration_s = 120 * 3600.0;
    char path[128];
    path_in(path, sizeof path, "fc.nc");
    zm_error err = {0};
    cr_assert_eq(zm_synth_write(&p, path, &err), ZM_OK, "%s", err.msg);
    const char *paths[1] = {path};
    zm_forecast_options opt;
    memset(&opt, 0, sizeof opt);
    zm_forecast *fc = NULL;
    zm_warnings warn = {0};
    cr_assert_eq(zm_forecast_open(paths, 1, &opt, &fc, &warn, &err), ZM_OK, "%s", err.msg);
    const struct {
        zm_field_role role;
        const char *var;
    } want[] = {{ZM_ROLE_HS, "VHM0"},          {ZM_ROLE_T1, "VTM01"},
                {ZM_ROLE_WAVE_FROM, "VMDR"},   {ZM_ROLE_WIND_U, "eastward_wind"},
                {ZM_ROLE_WIND_V, "northward_wind"}, {ZM_ROLE_CURRENT_U, "uo"},
                {ZM_ROLE_CURRENT_V, "vo"}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const zm_field *f = zm_forecast_field(fc, want[i].role);
        cr_assert(f, "role %s not found", zm_field_role_name(want[i].role));
        cr_assert_str_eq(f->variable, want[i].var);
        cr_assert_float_eq(f->lat0_deg, p.lat_min_deg, 1e-9);
        cr_assert_float_eq(f->dlat_deg, p.res_deg, 1e-9);
        cr_assert_float_eq(f->lon0_deg, p.lon_min_deg, 1e-9);
    }
    const double node[][3] = {{24, 46, -42}, {16, 30, -70}, {32, 44, -20}};
    for (int c = 0; c < 3; c++) {
        int k = (int)node[c][0];
        zm_sample s;
        zm_forecast_sample(fc, p.t_start_s + k * p.step_s, node[c][1], node[c][2], &s);
        cr_assert(s.waves == ZM_SAMPLE_OK && s.wind == ZM_SAMPLE_OK &&
                  s.current == ZM_SAMPLE_OK);
        zm_synth_point o;
        cr_assert_eq(zm_synth_eval(&p, k, node[c][1], node[c][2], &o, &err), ZM_OK);
        cr_assert_float_eq(s.sea.hs_m, o.hs_m, 2.5e-4 * o.hs_m + 1e-6);
        cr_assert_float_eq(s.sea.t1_s, o.t1_s, 2.5e-4 * o.t1_s);
        double dd = remainder(s.sea.wave_from_rad - o.wave_from_rad, 2 * M_PI);
        cr_assert(fabs(dd) < 1e-3, "wave from %g vs %g rad", s.sea.wave_from_rad,
                  o.wave_from_rad);
        cr_assert_float_eq(s.sea.wind_speed_mps, hypot(o.wind_east_mps, o.wind_north_mps),
                           2.5e-4 * s.sea.wind_speed_mps + 1e-6);
        cr_assert_float_eq(s.sea.current_east_mps, o.current_east_mps,
                           2.5e-4 * fabs(o.current_east_mps) + 1e-6);
    }
    zm_forecast_destroy(fc);
    rm_tmpdir();
}
