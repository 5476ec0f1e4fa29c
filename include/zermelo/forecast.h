/* Gridded forecasts of waves, wind and current, read from NetCDF (CF) and
 * GRIB files into one internal layout, and sampled at any (time, lat, lon).
 *
 * Internal layout of a field (the one layout every reader converts to; see
 * docs/methods-weather.md): a grid of nt times x nlat latitudes (ascending)
 * x nlon longitudes lon0_deg + i*dlon_deg (with `periodic` when the grid
 * wraps round the globe), SI units, NaN where the file has no data; the
 * values are stored row by row, each (time, latitude) row holding one
 * interval of its longitudes (zm_field_row: the whole row, or only the part
 * a voyage's corridor can reach). Time: UTC seconds since 1970-01-01. Geographic
 * coordinates are the one place where degrees are used inside (as in PROJ's
 * geodesic API): latitude -90..90, longitude any (wrapped by the sampler).
 * Layer: weather
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_FORECAST_H
#define ZERMELO_FORECAST_H

#include <stddef.h>

#include "zermelo/error.h"
#include "zermelo/seastate.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a field means for the router. Wave periods other than T1 are kept
 * only to derive T1 (through the ITTC 1978 two-parameter spectrum,
 * zm_forecast_derive_t1); components are in SI (m/s). */
typedef enum zm_field_role {
    ZM_ROLE_HS = 0,     /* significant wave height [m] */
    ZM_ROLE_T1,         /* mean period Tm01 [s] */
    ZM_ROLE_TM10,       /* energy period Tm-1,0 [s] */
    ZM_ROLE_TM02,       /* zero-crossing period Tm02 [s] */
    ZM_ROLE_TP,         /* peak period [s] */
    ZM_ROLE_WAVE_FROM,  /* mean wave direction, coming from, rad clockwise from north */
    ZM_ROLE_WIND_U,     /* 10 m wind, eastward [m/s] */
    ZM_ROLE_WIND_V,     /* 10 m wind, northward [m/s] */
    ZM_ROLE_CURRENT_U,  /* surface current, eastward [m/s] */
    ZM_ROLE_CURRENT_V,  /* surface current, northward [m/s] */
    ZM_ROLE_COUNT
} zm_field_role;

/* Short name of a role ("hs", "t1", "tm10", "tm02", "tp", "wave_from",
 * "wind_u", "wind_v", "current_u", "current_v"); NULL if out of range. */
const char *zm_field_role_name(zm_field_role role);
/* Role of a short name, or -1. */
int zm_field_role_parse(const char *name);

/* Where one (time step, latitude) row's values are: columns i0 .. i0+n-1
 * (on a periodic grid modulo nlon; n == nlon only with i0 == 0) at
 * data[off .. off+n-1]. n == 0: nothing of this row is held. */
typedef struct zm_field_row {
    size_t off;
    int i0, n;
} zm_field_row;

/* What zm_field_check_values found in one field. */
typedef struct zm_field_check {
    size_t n;                /* values held (nvalues) */
    size_t nmissing;         /* NaN (no data) */
    size_t nbad;             /* outside zm_field_role_range */
    double lo, hi;           /* the range checked [SI] */
    double bad_min, bad_max; /* smallest and largest bad value [SI]; NaN if none */
    size_t first;            /* storage index of the first bad value */
    double first_value;      /* it [SI] */
    double first_time_s, first_lat_deg, first_lon_deg; /* where it is */
} zm_field_check;

/* One field on the internal layout. Owned by the forecast that holds it.
 *
 * Storage: the value of time step k, latitude j, longitude i is
 *   rows == NULL (dense):  data[((size_t)k*nlat + j)*nlon + i]
 *   rows != NULL (ragged): r = rows[(size_t)k*nlat + j], m = i - r.i0 (plus
 *     nlon when negative on a periodic grid); held when 0 <= m < r.n, at
 *     data[r.off + m]; not held otherwise (the sampler answers
 *     ZM_SAMPLE_OUTSIDE where a corner it needs is not held).
 * Rows are stored in (k, j) order: rows[q].off = sum of n of the rows
 * before q; nvalues = the sum of all n (dense: nt*nlat*nlon).
 * A field the forecast holds (zm_forecast_field) keeps its description,
 * time axis, rows and `check`, but data is NULL for the roles the sampler
 * keeps in its own storage (hs, t1, wave_from, wind and current: one copy
 * of the values, not two); Tm-1,0, Tm02 and Tp keep data. Read values
 * with zm_forecast_value. */
typedef struct zm_field {
    zm_field_role role;
    char file[256];        /* source file */
    char variable[128];    /* variable name (NetCDF) or shortName/paramId (GRIB) */
    char units[64];        /* units as the file wrote them */
    char conversion[160];  /* what was done: "K -> ...", "Tp -> T1 (ITTC: T1 = Tp/1.296)", ... */
    int nt, nlat, nlon;
    double *time_s;        /* nt times, strictly increasing */
    double lat0_deg, dlat_deg; /* dlat > 0 (ascending) */
    double lon0_deg, dlon_deg; /* dlon > 0 */
    int periodic;          /* 1: nlon*dlon == 360, the grid wraps */
    float *data;           /* nvalues values (above); NULL once packed by a forecast */
    zm_field_row *rows;    /* nt*nlat rows (malloc, owned), or NULL: dense */
    size_t nvalues;        /* values in data (0 with rows NULL: nt*nlat*nlon) */
    double missing_share;  /* fraction of NaN values among those held (diagnostics) */
    zm_field_check check;  /* zm_field_check_values, made when the forecast took it */
    /* Ensembles (zermelo/ensemble.h): in_ensemble 1 if the field is one
     * member of an ensemble forecast (GRIB2 ensemble keys, a NetCDF member
     * dimension), with its number (0: the control forecast) and the
     * ensemble's size as the file states it (0: not stated). All 0 for a
     * deterministic field. */
    int in_ensemble, member, ensemble_size;
} zm_field;

/* A voyage's corridor in space and time (zm_forecast_options.corridor):
 * what the router can reach, so that only that is read and kept.
 * Space: the union over the legs w (points w, w+1) of the spherical
 * ellipses d(P_w, p) + d(p, P_w+1) <= D_w, with D_w chosen so that the
 * ellipse's half-width at mid-leg is h = half_width_m: on the sphere of
 * radius R = ZM_CORRIDOR_EARTH_RADIUS_M by the spherical Pythagorean
 * theorem cos(D_w/2R) = cos(c_w/R) cos(h/R), c_w half the leg's length.
 * Distances d are great-circle distances on that sphere; every bound is
 * widened by 1 % (geodesic distances on the WGS 84 ellipsoid, zm_geo, differ
 * from spherical ones by less than 0.6 %).
 * Time: at time t only points with d(P_0, p) <= max_sog_mps * (t -
 * t_depart_s) + start_radius_m (a cone from the departure: a ship no
 * faster over the ground than max_sog_mps cannot be farther). max_sog_mps
 * <= 0: no cone; nor on a periodic grid or one wider than 180 deg (the
 * ellipses alone cut those). A time step k is kept where the cone of the next step's
 * time reaches (the sampler interpolates in time), or, for a file's last
 * step, of t_k + step_slack_s (files of one step each are joined in time
 * later; 12 h if <= 0). Grid nodes are tested with the bounds widened by a
 * cell's diagonal, and each row's interval widened by 2 cells: every point
 * inside has its interpolation corners held. */
#define ZM_CORRIDOR_MAX_POINTS 18
/* The mean Earth radius R1 = (2a + b)/3 of GRS 80 (Moritz 2000, Geodetic
 * Reference System 1980, J. Geodesy 74, 128-133) [m]. */
#define ZM_CORRIDOR_EARTH_RADIUS_M 6371008.8
typedef struct zm_corridor {
    int npoints; /* 2..ZM_CORRIDOR_MAX_POINTS; 0: no corridor */
    double lat_deg[ZM_CORRIDOR_MAX_POINTS], lon_deg[ZM_CORRIDOR_MAX_POINTS];
    double half_width_m; /* > 0 */
    double t_depart_s;
    double max_sog_mps;    /* <= 0: no cone */
    double start_radius_m; /* the cone's radius at the departure */
    double step_slack_s;   /* <= 0: 12 h */
} zm_corridor;

/* Where and when to read: a box with margin and a time window; readers read
 * only this part (hyperslabs), so memory stays bounded. A zero region
 * (all fields 0, or lat_min >= lat_max) means "everything". (The corridor
 * is a separate option, zm_forecast_options.corridor, not a member of
 * zm_region: zm_region is written with positional initializers in many
 * places, which a new member would break under -Wextra.) */
typedef struct zm_region {
    double lat_min_deg, lat_max_deg;
    double lon_min_deg, lon_max_deg; /* lon_max may exceed 180 to cross the antimeridian */
    double t_start_s, t_end_s;       /* t_end <= t_start: all times */
} zm_region;

/* User's naming of variables: "--var hs=NAME" (role -> variable name). */
typedef struct zm_var_override {
    zm_field_role role;
    char name[128];
} zm_var_override;

typedef struct zm_forecast_options {
    zm_region region;
    const zm_var_override *overrides;
    int noverrides;
    /* 1: where the files give Hs but no wave period at all (no T1, Tm-1,0,
     * Tm02 or Tp: GFS-Wave's HTSGW, a met.no WAM file), derive T1 from Hs
     * by T1 = 3.86 sqrt(Hs) (zm_forecast_derive_t1_from_hs). An explicit,
     * stated fallback, never a default; where the files have a period it is
     * used and this changes nothing. */
    int t1_from_hs;
    /* NULL: the whole region. Else only the corridor's part of the region
     * is read and kept (ragged rows, zm_field_row). */
    const zm_corridor *corridor;
    /* 1: the values of Tm-1,0, Tm02 and Tp are not kept (the router
     * samples T1 only): those T1 is not derived from are left out of the
     * forecast before any field is stored (a lower peak); the one it is
     * derived from stays, described, with data NULL (sampling it gives
     * ZM_SAMPLE_OUTSIDE, zm_forecast_value NaN). 0: all kept (forecast
     * info/sample). zm_surroundings_open sets it. */
    int drop_other_periods;
    /* Ensembles: which members of ensemble files the readers keep.
     * ZM_MEMBERS_DEFAULT (0): the control (see zm_forecast_open);
     * ZM_MEMBERS_ALL: every member, each field tagged with its number
     * (zm_ensemble_open sets this); ZM_MEMBERS_ONE: only member number
     * `member` (an ensemble variable without it is skipped; deterministic
     * fields are kept); ZM_MEMBERS_FIRST: the control, or without one the
     * lowest-numbered member, with a warning (ECMWF's ENS files hold only
     * the perturbed members 1-50 since IFS cycle 50r1; forecast info). */
    int members;
    int member;
} zm_forecast_options;

enum { ZM_MEMBERS_DEFAULT = 0, ZM_MEMBERS_ALL = 1, ZM_MEMBERS_ONE = 2, ZM_MEMBERS_FIRST = 3 };

typedef struct zm_forecast zm_forecast;

/* Opens one or more files (NetCDF or GRIB, told apart by content) and merges
 * their fields into one forecast; each field keeps its own grid and time
 * axis. Where several files give the same role, the first wins and a
 * warning says so. Ensemble files (several members: GRIB2 perturbationNumber,
 * a NetCDF number/realization/member dimension) give their control member
 * (number 0) with a warning naming the members; files holding members but
 * no control are refused, naming the members (zm_ensemble_open,
 * zermelo/ensemble.h, reads every member); a file of one member alone (a
 * GEFS gep05 file) gives that member. Derives T1 from Tm-1,0, Tm02 or Tp when the files have no
 * T1 (zm_forecast_derive_t1; the conversion is recorded in the field). Errors name
 * the file and the variable or attribute. */
int zm_forecast_open(const char *const *paths, int npaths, const zm_forecast_options *opt,
                     zm_forecast **out, zm_warnings *warn, zm_error *err);

/* Damaged files (README "Damaged files"): zm_forecast_open checks each
 * file's structure cheaply first (GRIB lengths and end markers, a classic
 * netCDF header's counts against the file's size), then reads it in a child
 * process with a time and a memory limit, so that a file that crashes, hangs
 * or exhausts the libraries underneath (ecCodes, netCDF-C, HDF5) gives
 * ZM_EDAMAGED ("FILE is damaged: the reader crashed (signal 11, ...)")
 * instead of ending the program. On by default; timeout_s <= 0 means 60 s
 * plus 0.1 s per MB of the file, memory_mb <= 0 three quarters of the
 * machine's memory. enabled 0 reads in this process (faster by a fork and a
 * copy; for trusted files). Not thread-safe: set it before opening. */
void zm_forecast_set_guard(int enabled, double timeout_s, double memory_mb);

/* Adds a field built in memory (tests, synthetic scenarios); the forecast
 * takes ownership of f->time_s, f->data and f->rows (on every return, also
 * on error: they are set to NULL in *f). Rows NULL: dense; else ragged
 * (checked: in order, within the grid). A role the forecast already has, an empty or
 * inconsistent grid, a time axis that does not strictly increase, or an
 * infinite value is an error naming file and variable. missing_share is
 * computed here; `periodic` is set when nlon*dlon is 360. */
int zm_forecast_add_field(zm_forecast *fc, zm_field *f, zm_error *err);

/* Derives a T1 field (ITTC 1978 two-parameter spectrum) when the
 * forecast has none, from the first of Tm-1,0 (T1 = Tm-1,0/1.1107), Tm02
 * (T1 = 1.086 Tm02) and Tp (T1 = Tp/1.296); the new field keeps the source's
 * file, variable and grid and records the conversion, and a warning says so.
 * zm_forecast_open calls it; after zm_forecast_add_field call it yourself.
 * Nothing to derive is not an error. */
int zm_forecast_derive_t1(zm_forecast *fc, zm_warnings *warn, zm_error *err);

/* The relation of zm_forecast_derive_t1_from_hs as text, for messages. */
#define ZM_T1_FROM_HS_RELATION "T1 = 3.86 sqrt(Hs), IMO MEPC.1/Circ.796"

/* Derives a T1 field from Hs when the forecast has neither T1 nor a period
 * to derive it from (call zm_forecast_derive_t1 first): T1 = 3.86 sqrt(Hs)
 * [s, m], the mean period of fully developed wind waves of that height
 * (IMO MEPC.1/Circ.796, Part 1, 2.3.3; its Beaufort 6 sea state, Hs 3.0 m,
 * has T 6.7 s), at each grid point of the Hs field, whose file, variable
 * and grid it keeps; the conversion is recorded and a warning says so.
 * Swell and young seas are not fully developed: their periods differ, so
 * this is a stated fallback for files without a period, never a default.
 * Nothing to derive (T1 present, or no Hs) is not an error.
 * zm_forecast_open calls it when opt->t1_from_hs is set. */
int zm_forecast_derive_t1_from_hs(zm_forecast *fc, zm_warnings *warn, zm_error *err);

/* 1 if the forecast's T1 was derived from Hs (zm_forecast_derive_t1_from_hs),
 * 0 if it came from the files (or there is none). */
int zm_forecast_t1_from_hs(const zm_forecast *fc);

/* An empty forecast to which fields are added. */
int zm_forecast_create(zm_forecast **out, zm_error *err);

void zm_forecast_destroy(zm_forecast *fc);

/* The field with this role, or NULL. */
const zm_field *zm_forecast_field(const zm_forecast *fc, zm_field_role role);

/* Time span covered by all of hs, t1, wave_from (and wind, current if
 * present) — the window in which routing is possible. */
int zm_forecast_time_range(const zm_forecast *fc, double *t_start_s, double *t_end_s);

/* An upper bound of the current speed anywhere and at any time in the
 * forecast [m/s]: sqrt(max|u|^2 + max|v|^2) over the current fields (0
 * without them). For the router's A* bound. */
double zm_forecast_max_current(const zm_forecast *fc);

/* An upper bound of the current speed that zm_forecast_sample can give at
 * any time at any point of the box lat_min..lat_max, lon_min..lon_max
 * [deg; longitudes in any turn] [m/s]: sqrt(a^2 + b^2) with a, b the
 * largest |u|, |v| held at the nodes around the box (by tiles of 8 x 8
 * nodes, so a little larger than the box's own); at most
 * zm_forecast_max_current. For the router's local A* bound. */
double zm_forecast_max_current_in(const zm_forecast *fc, double lat_min_deg, double lat_max_deg,
                                  double lon_min_deg, double lon_max_deg);

/* ---- plausibility ------------------------------------------------------
 * A value outside what the sea, the wind or a current can physically be is
 * not weather but a wrong unit or variable (Hs declared in 'furlong' or
 * 'km', which udunits converts faithfully to 400 m or 2000 m; a current in
 * cm/s declared m/s) or a damaged file. These bounds are physical, not the
 * models': a value inside them may still be beyond what a ship model
 * covers (the CLI's `speed --hs 25` is refused by the model's own range). */

/* The physically possible values of a role in SI: [*lo, *hi], with the
 * reason in *why (static text). Hs 0-30 m (the highest significant wave
 * height measured is 19 m, the highest single waves about 30 m); periods
 * 0-40 s (wind sea and swell lie within 2-30 s; longer waves are infragravity
 * motion, not in a wave model's spectrum); wind components -100..100 m/s
 * (the strongest 10 m wind measured, hurricane Patricia 2015, was 96 m/s);
 * current components -12..12 m/s (the strongest tidal currents, e.g.
 * Saltstraumen, reach about 10 m/s; ocean currents stay below 3 m/s); the
 * wave direction any finite angle (readers wrap it into [0, 2 pi)).
 * ZM_EINVAL for a role out of range. */
int zm_field_role_range(zm_field_role role, double *lo, double *hi, const char **why);

/* Counts a field's missing values and those outside its role's physical
 * range, and locates the first (time, latitude, longitude of its grid
 * point). No allocation; the field is not changed. A field without data
 * (one a forecast holds) gives its f->check, made from its values when
 * the forecast took it. */
void zm_field_check_values(const zm_field *f, zm_field_check *out);

/* Every field of the forecast, in role order: ZM_ERANGE for the first field
 * with values outside its role's range, the message naming the file, the
 * variable, the units the file declared, how many values, their extremes
 * and where the first lies; ZM_EPARSE for a field of which every value is
 * missing (within the region read: no data where the voyage goes). ZM_OK
 * otherwise. Call it before a search: the router trusts the values. */
int zm_forecast_check_values(const zm_forecast *fc, zm_error *err);

typedef enum zm_sample_status {
    ZM_SAMPLE_OK = 0,
    ZM_SAMPLE_NO_DATA,   /* inside the grid, but no valid value at or around the point */
    ZM_SAMPLE_OUTSIDE,   /* outside the field's grid in space or time */
    ZM_SAMPLE_ABSENT     /* the forecast has no such field */
} zm_sample_status;

/* The sea state at a point, with a status for each part. */
typedef struct zm_sample {
    zm_sea_state sea;
    zm_sample_status waves;   /* hs, t1, wave direction */
    zm_sample_status wind;
    zm_sample_status current;
} zm_sample;

/* Bilinear in space, linear in time, directions through vector components;
 * near coasts (NaN corners) the valid corners are reweighted, and no valid
 * corner gives ZM_SAMPLE_NO_DATA. Values of parts that are not OK are 0 in
 * out->sea and must not be used. Thread-safe; no allocation. */
void zm_forecast_sample(const zm_forecast *fc, double time_s, double lat_deg, double lon_deg,
                        zm_sample *out);

/* One role's value at a point, from its own field (for ZM_ROLE_WAVE_FROM
 * the direction through its components, rad in [0, 2 pi)); *value is 0
 * unless the status is ZM_SAMPLE_OK. Thread-safe; no allocation. */
zm_sample_status zm_forecast_sample_role(const zm_forecast *fc, zm_field_role role,
                                         double time_s, double lat_deg, double lon_deg,
                                         double *value);

/* The value a forecast holds for role at time step k, latitude j,
 * longitude i of the role's field (SI; the wave direction in rad, from its
 * stored components); NaN where it holds none (no data, not in the
 * field's rows, indices out of range, no such field). */
double zm_forecast_value(const zm_forecast *fc, zm_field_role role, int k, int j, int i);

/* Bytes of memory the forecast holds: the sampler's storage, the values
 * of unpacked fields, rows, time axes and the container itself. */
size_t zm_forecast_bytes(const zm_forecast *fc);

/* Cuts a dense field (rows NULL, as built in memory) to a corridor: its
 * rows are computed (zm_corridor above, on the field's own grid and time
 * axis) and its values outside them dropped (data reallocated). Corridor
 * NULL or npoints 0: unchanged. ZM_EINVAL for a field that is already
 * ragged or inconsistent; ZM_ENOMEM. */
int zm_field_apply_corridor(zm_field *f, const zm_corridor *c, zm_error *err);

/* "ok", "no data", "outside", "absent". */
const char *zm_sample_status_name(zm_sample_status s);

#ifdef __cplusplus
}
#endif
#endif
