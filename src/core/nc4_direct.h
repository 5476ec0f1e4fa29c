/* Direct reading of netCDF-4 variables from their compressed chunks: the
 * raw chunks read with HDF5's H5Dread_chunk, inflated with libdeflate and
 * unshuffled on all cores. netCDF-C reads the same chunks through HDF5's
 * filter pipeline (zlib) on one thread; the values are the same bit for bit
 * (deflate is lossless and libdeflate checks each chunk's Adler-32). Only
 * the layouts most forecast and bathymetry products have are taken: a
 * chunked dataset of little-endian floats, doubles or 16- or 32-bit
 * integers whose filters are shuffle and deflate, either or both, every
 * chunk of the hyperslab written. For anything else the caller reads
 * through netCDF, which also reports any damage in the file. Private to the
 * library: a core reader under both weather (read_netcdf.c) and geography
 * (bathymetry.c).
 * SPDX-License-Identifier: MIT */
#ifndef ZM_CORE_NC4_DIRECT_H
#define ZM_CORE_NC4_DIRECT_H

#include <stddef.h>

typedef struct zm_nc4_direct zm_nc4_direct;

/* The HDF5 file of a netCDF-4 file, opened read-only beside netCDF's own
 * handle; NULL where it is not an HDF5 file or cannot be opened (then every
 * variable is read through netCDF). Prints nothing. */
zm_nc4_direct *zm_nc4_direct_open(const char *path);
void zm_nc4_direct_close(zm_nc4_direct *d);

/* The hyperslab start[0..ndims-1], count[0..ndims-1] of the root-group
 * variable `name` (whose dimensions have the lengths dimlen[0..ndims-1])
 * into out, in C order over count, as nc_get_vara_float would store it.
 * Returns 1 when read; 0 when the variable's storage is not one this reader
 * takes, or any step fails (a chunk not written, a chunk that does not
 * inflate to its size): then out holds nothing of use and the caller reads
 * through netCDF. Not thread-safe (HDF5's serial library); it runs its own
 * threads (OpenMP) only to inflate. */
int zm_nc4_direct_read_float(zm_nc4_direct *d, const char *name, int ndims, const size_t *dimlen,
                             const size_t *start, const size_t *count, float *out);

/* The same as doubles, as nc_get_vara_double stores them, from a dataset of
 * little-endian floats, doubles, or 16- or 32-bit signed integers (packed
 * variables: the raw integers, unpacked by the caller); each converts
 * exactly. Returns 1 when read, 0 when declined (as above). */
int zm_nc4_direct_read_double(zm_nc4_direct *d, const char *name, int ndims, const size_t *dimlen,
                              const size_t *start, const size_t *count, double *out);

#endif
