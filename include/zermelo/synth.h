/* Deterministic synthetic forecasts (calm, uniform current, a North Atlantic
 * winter storm) written as CF-1.8 NetCDF-4 with CMEMS-style variable names,
 * for the demo and the tests. No random numbers: same parameters, same bytes.
 * Layer: weather
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_SYNTH_H
#define ZERMELO_SYNTH_H

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum zm_synth_scenario {
    ZM_SYNTH_CALM = 0,          /* Hs 0, wind 0, current 0 (T1 = ZM_SYNTH_CALM_T1_S) */
    ZM_SYNTH_UNIFORM_CURRENT,   /* the uniform fields of zm_synth_params, everywhere */
    ZM_SYNTH_NORTH_ATLANTIC_STORM
} zm_synth_scenario;

/* With Hs = 0 the wave spectrum is zero whatever T1 is; calm files still
 * carry a positive period so that readers converting periods never divide
 * by zero. */
#define ZM_SYNTH_CALM_T1_S 4.0

/* The storm scenario's nominal life: track and intensity are defined over
 * this span after t_start_s (times beyond it extrapolate the track). */
#define ZM_SYNTH_STORM_LIFE_S (240.0 * 3600.0)

/* Scenario and grid. Grid: latitudes lat_min..lat_max and longitudes
 * lon_min..lon_max (both ends included, within -90..90 and -180..180)
 * every res_deg; times t_start_s + k*step_s for k = 0..duration_s/step_s (UTC seconds since
 * 1970). Directions in rad clockwise from true north: waves and wind "from",
 * current "to". */
typedef struct zm_synth_params {
    zm_synth_scenario scenario;
    double lat_min_deg, lat_max_deg;
    double lon_min_deg, lon_max_deg;
    double res_deg;
    double t_start_s, duration_s, step_s;
    /* uniform-current fields (ignored by the other scenarios) */
    double current_mps, current_to_rad;
    double hs_m, t1_s, wave_from_rad; /* t1_s <= 0 with hs_m == 0: ZM_SYNTH_CALM_T1_S */
    double wind_mps, wind_from_rad;
    int deflate_level;                /* zlib level 0..9 (0: none); default 2 */
} zm_synth_params;

/* Defaults of a scenario: 0.25 deg over 20-65 N, 80 W-10 E, 3-hourly for
 * 240 h from 2026-01-10T00:00Z, uniform fields zero, deflate level 2. */
void zm_synth_defaults(zm_synth_params *p, zm_synth_scenario scenario);

/* "calm", "uniform-current", "north-atlantic-storm"; NULL if out of range. */
const char *zm_synth_scenario_name(zm_synth_scenario s);
/* Scenario of a name, or -1. */
int zm_synth_scenario_parse(const char *name);

/* Grid sizes of p (ZM_EINVAL/ZM_ERANGE with a message naming the parameter
 * when p is unusable). Any of the outputs may be NULL. */
int zm_synth_grid(const zm_synth_params *p, int *nt, int *nlat, int *nlon, zm_error *err);

/* The scenario at one grid time index and any point: what the file holds
 * there (the writer uses the same code), with the wave partitions. */
typedef struct zm_synth_point {
    double hs_m, t1_s, tm02_s, wave_from_rad;  /* total sea */
    double windsea_hs_m, windsea_t1_s;         /* local wind sea */
    double swell_hs_m, swell_t1_s;             /* swell radiated by the storm */
    double old_sea_hs_m, old_sea_t1_s;         /* sea left behind where the wind dropped */
    double wind_east_mps, wind_north_mps;      /* 10 m */
    double current_east_mps, current_north_mps;
} zm_synth_point;

/* Evaluates the scenario at time index it (0..nt-1) at (lat, lon). The wind
 * sea has memory (duration-limited growth), so this marches the point's
 * history from index 0: O(it). */
int zm_synth_eval(const zm_synth_params *p, int it, double lat_deg, double lon_deg,
                  zm_synth_point *out, zm_error *err);

/* Storm centre (deg) and maximum vortex wind (m/s, before the background
 * westerly is added) at time t_s; for the storm scenario only (other
 * parameters give ZM_EINVAL). */
int zm_synth_storm_centre(const zm_synth_params *p, double t_s, double *lat_deg,
                          double *lon_deg, double *vmax_mps, zm_error *err);

/* Latitude (deg) of the Gulf-Stream-like jet axis at lon_deg and its core
 * speed (m/s): the jet leaves Cape Hatteras (35.25 N, 75.5 W), its core
 * 1.8 exp(-x/25) m/s at x deg east of Hatteras (smooth onset within 1 deg
 * of it, 0 more than 3 deg west); Gaussian half-width 45 km. */
void zm_synth_gulf_stream_axis(double lon_deg, double *lat_deg, double *core_mps);

/* Writes the scenario to path as NetCDF-4 (zlib + shuffle, one chunk per
 * time step): dims (time, latitude, longitude), latitude ascending,
 * longitude -180..180, time "hours since 1970-01-01 00:00:00"; float32
 * VHM0, VTM01, VTM02 (T1 = 1.086 Tm02), VMDR, uo, vo, eastward_wind,
 * northward_wind; the storm's values keep 12 significant bits (BitRound,
 * relative error <= 2^-13) so that they compress. Atomic: writes a
 * temporary file in the same folder and renames it over path; on any error
 * no file (partial or temporary) is left and path is untouched. ZM_EINVAL/ZM_ERANGE for bad parameters, ZM_EIO for
 * files, ZM_ENOMEM. */
int zm_synth_write(const zm_synth_params *p, const char *path, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
