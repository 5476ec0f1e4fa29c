/* Cheap structural checks of a forecast file before a library parses it
 * (not installed; not API). A damaged download can crash, hang or exhaust
 * the memory of the libraries underneath (ecCodes, netCDF-C, HDF5); what
 * can be told from a few header bytes is refused here with a message
 * naming the file and the byte offset. Passing is no promise that the file
 * is good: what a library may still choke on is read in a guarded child
 * process (file_guard.h).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_FILE_CHECK_H
#define ZERMELO_FILE_CHECK_H

#include <stddef.h>
#include <stdint.h>

#include "zermelo/error.h"

/* Classic netCDF (CDF1, CDF2 = 64-bit offset, CDF5) header in b[0..n-1],
 * the first n bytes of a file of fsize bytes: every count of dimensions,
 * attributes and variables must fit in the bytes that follow it, every
 * name and attribute value in the file, and the data the header promises
 * (non-record variables, numrecs records) in fsize (netCDF-C reads zeros
 * past the end of a short file). A header longer than n (when n < fsize) is
 * checked as far as it goes. ZM_OK, or ZM_EPARSE (damaged header) / ZM_EIO
 * (truncated) with a message starting "path: ". Not a classic file: ZM_OK. */
int zm_check_netcdf_classic_bytes(const char *path, const unsigned char *b, size_t n,
                                  uint64_t fsize, zm_error *err);
/* The same on the file at path (its first 4 MB). */
int zm_check_netcdf_classic(const char *path, zm_error *err);

/* GRIB edition 1 and 2 messages of the file at path, one after another
 * (anything between them, such as WMO bulletin headers, is skipped as
 * ecCodes does): "GRIB", an edition of 1 or 2, a total length that fits in
 * the file, the "7777" end marker where that length ends, and GRIB2's
 * sections 1-7 chaining exactly up to it (GRIB1: sections 1-4). Reads only
 * headers (a few small reads per message). ZM_OK, or ZM_EPARSE / ZM_EIO
 * (truncated) with a message naming the file, message number and offset. */
int zm_check_grib(const char *path, zm_error *err);
/* The same on a file's bytes in memory (tests, fuzzing). */
int zm_check_grib_bytes(const char *path, const unsigned char *b, size_t n, zm_error *err);

#endif
