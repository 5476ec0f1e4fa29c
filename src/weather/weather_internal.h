/* Internal interface between the forecast container and its file readers
 * (not installed; not API).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_WEATHER_INTERNAL_H
#define ZERMELO_WEATHER_INTERNAL_H

#include "zermelo/ensemble.h"
#include "zermelo/forecast.h"

/* A reader fills an array of fields (allocated with malloc; the caller owns
 * it and each field's time_s and data) from one file, already on the
 * internal layout: lat ascending, lon0 + i dlon, SI units, NaN = no data,
 * time in UTC seconds since 1970, restricted to opt->region. Directions
 * (wave "from") in rad. Components of wind and current eastward/northward.
 * T1 is NOT derived here (the container does it once for all files).
 * Each reader warns about what it converted or assumed (wind height power
 * law, ...) and fails with ZM_EPARSE/ZM_ERANGE/ZM_EIO and a message naming
 * file and variable/attribute for what the router cannot use. */
int zm_read_netcdf(const char *path, const zm_forecast_options *opt, zm_field **fields,
                   int *nfields, zm_warnings *warn, zm_error *err);
int zm_read_grib(const char *path, const zm_forecast_options *opt, zm_field **fields, int *nfields,
                 zm_warnings *warn, zm_error *err);

/* Reads every file once (GRIB or NetCDF by content, through the guard),
 * every field and member kept, into *all (malloc'd, *nall of them; the
 * caller frees them, also on error); fidx (or NULL): *fidx[k] is the path
 * field k came from (malloc'd). forecast.c; zm_forecast_open and
 * zm_ensemble_open read with it. Files are read on zm_guard_children(npaths)
 * guarded children at once (file_guard.h); the fields, warnings and error
 * (the first failing file's, in argument order) are those of reading one
 * file after another. */
int zm_read_files(const char *const *paths, int npaths, const zm_forecast_options *opt,
                  zm_field **all, int **fidx, int *nall, zm_warnings *warn, zm_error *err);

/* Loads ecCodes' definitions in this process once (read_grib.c), so that
 * the guard's reader children, forked from it, inherit them. */
void zm_grib_warm_up(void);

/* 1 if the file starts like a GRIB message ("GRIB" in the first bytes),
 * 0 if it looks like NetCDF/HDF5 ("CDF\x01", "CDF\x02", "\x89HDF"), -1
 * (with err) if it is neither or cannot be read. */
int zm_forecast_sniff(const char *path, zm_error *err);

/* Sets f->rows and f->nvalues for corridor c on f's grid and time axis
 * (nt, nlat, nlon, lat0, dlat, lon0, dlon, periodic, time_s set): rows
 * NULL and nvalues nt*nlat*nlon without a corridor (c NULL or npoints < 2).
 * The rows follow forecast.h (zm_corridor); f->data is not touched. */
int zm_field_rows_init(zm_field *f, const zm_corridor *c, zm_error *err);

/* Copies the held part of time step k's dense plane (nlat*nlon values,
 * index j*nlon + i) into f->data (nvalues allocated); returns how many of
 * the values stored are NaN. */
size_t zm_field_store_plane(zm_field *f, int k, const float *plane);
/* The merging half of zm_forecast_open (forecast.c): the fields read from
 * the files (all[0..nall-1], malloc'd; consumed: freed on every return)
 * joined by role (steps of one variable on one grid in several files joined
 * in time; otherwise the first wins, with a warning), T1 derived, the
 * overrides checked; `what` names the files in the "nothing found" error.
 * zm_ensemble_open builds each member's forecast with it. */
int zm_forecast_from_fields(zm_field *all, int nall, const zm_forecast_options *opt,
                            const char *what, zm_forecast **out, zm_warnings *warn, zm_error *err);

/* zm_forecast_open's contract for ensembles (forecast.h; ensemble.c): when
 * the fields read carry several member numbers, keeps the control's (number
 * 0) and the deterministic ones, frees the others and warns naming the
 * members; without a control, ZM_EPARSE naming the members and files, or
 * with opt->members ZM_MEMBERS_FIRST the lowest-numbered member's, with a
 * warning (members.c). Fields of one member, or none, are left as they are. */
int zm_ensemble_pick_default(zm_field *all, int *nall, const zm_forecast_options *opt,
                             zm_warnings *warn, zm_error *err);

/* The distinct member numbers of the ensemble fields all[0..n-1],
 * ascending, into nums (ZM_MAX_MEMBERS of them at most; -1 beyond). */
int zm_member_numbers(const zm_field *all, int n, int *nums);

/* Member numbers as text, runs joined: {0,1,2,3,7,9,10} -> "0-3, 7, 9-10".
 * nums ascending. */
void zm_members_text(const int *nums, int n, char *buf, size_t len);

/* Frees the arrays of a field (not the struct). */
void zm_field_free(zm_field *f);

/* malloc for a field's values (free with free()), asking for transparent
 * huge pages (madvise): a block of 8 MB or more is 2 MB-aligned and rounded
 * up to whole huge pages (up to 2 MB of its last one unused). Filling fresh
 * memory costs a page fault per 4 kB page otherwise, 5-10 us each on the
 * project's shared VM (0.4 s for the 169 MB of the demo forecast's values);
 * with huge pages one per 2 MB. */
void *zm_field_data_alloc(size_t bytes);

/* Asks for transparent huge pages in the 2 MB-aligned interior of a block
 * of 8 MB or more (field.c; a no-op where madvise has no MADV_HUGEPAGE). */
void zm_field_advise_huge(void *p, size_t bytes);

/* The largest |value| of a current component over all its times, by
 * tiles of ZM_CURRENT_TILE x ZM_CURRENT_TILE nodes of its grid
 * (current_bound.c): amax[tj * tnlon + ti], owned. */
#define ZM_CURRENT_TILE 8
typedef struct zm_current_tiles {
    float *amax;
    int tnlat, tnlon;
} zm_current_tiles;

/* t from f's values (f->data, dense or by rows). ZM_OK or ZM_ENOMEM. */
int zm_current_tiles_build(const zm_field *f, zm_current_tiles *t);

/* The largest |value| held at the nodes of f that sampling within the box
 * can reach (the cells of the box's points), at any time; 0 where none. */
float zm_current_tiles_max(const zm_current_tiles *t, const zm_field *f, double lat_min,
                           double lat_max, double lon_min, double lon_max);

#endif
