/* Tests of the direct chunk reader for netCDF-4 float variables
 * (src/weather/nc4_direct.c): for every storage layout netCDF-C can write,
 * either the reader declines it or its values equal nc_get_vara_float's bit
 * for bit, over hyperslabs that start, end and cross chunks anywhere.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <hdf5.h>
#include <math.h>
#include <netcdf.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../src/weather/nc4_direct.h"

#define DATA_DIR ZM_SOURCE_DIR "/../shared/data"

#define NT 7
#define NY 13
#define NX 17

/* the variables of the fixture and whether the reader takes them */
typedef struct layout {
    const char *name;
    int taken;
} layout;

static const layout LAYOUTS[] = {
    {"shuffle_deflate", 1}, /* chunks 2 x 5 x 6: partial chunks at every far edge */
    {"deflate", 1},         /* one chunk, level 9 */
    {"shuffle", 1},         /* shuffle without deflate */
    {"plain_chunks", 1},    /* chunked, no filter */
    {"depth_first", 1},     /* 4-D, a size-1 dimension first (as Copernicus files) */
    {"fletcher32", 0},      /* a checksum filter: not taken */
    {"big_endian", 0},      /* floats stored big-endian: not taken */
    {"contiguous", 0},      /* not chunked: not taken */
    {"double", 0},          /* doubles: not taken (read_netcdf reads them through netCDF) */
    {"half_written", -1},   /* time steps 3-6 never written: the chunks of steps 4-6 are not
                               in the file (declined), those of 0-3 are (step 3 filled) */
};
#define NLAYOUT ((int)(sizeof LAYOUTS / sizeof LAYOUTS[0]))

static void check_nc(int st, const char *what)
{
    cr_assert_eq(st, NC_NOERR, "%s: %s", what, nc_strerror(st));
}

/* A deterministic field with NaNs (land) and values of every magnitude. */
static float value(size_t t, size_t y, size_t x, int var)
{
    uint64_t h = (uint64_t)(((t * 131 + y) * 137 + x) * 139 + (size_t)var) * 0x9E3779B97F4A7C15ULL;
    h ^= h >> 29;
    if ((h & 31) == 0)
        return NAN;
    return (float)((double)(h >> 11) / 9007199254740992.0 * 40.0 - 5.0) *
           (float)((h >> 5 & 3) == 0 ? 1e-3 : 1.0);
}

static void make_fixture(char *path, size_t n)
{
    snprintf(path, n, "/tmp/zm_nc4direct_XXXXXX");
    int fd = mkstemp(path);
    cr_assert(fd >= 0, "mkstemp failed");
    close(fd);
    int nc, dt, dy, dx, dd;
    check_nc(nc_create(path, NC_CLOBBER | NC_NETCDF4, &nc), "create");
    check_nc(nc_def_dim(nc, "depth", 1, &dd), "dim");
    check_nc(nc_def_dim(nc, "time", NT, &dt), "dim");
    check_nc(nc_def_dim(nc, "latitude", NY, &dy), "dim");
    check_nc(nc_def_dim(nc, "longitude", NX, &dx), "dim");
    int dims3[3] = {dt, dy, dx}, dims4[4] = {dd, dt, dy, dx}, v[NLAYOUT];
    for (int k = 0; k < NLAYOUT; k++) {
        const char *nm = LAYOUTS[k].name;
        int four = strcmp(nm, "depth_first") == 0;
        nc_type ty = strcmp(nm, "double") == 0 ? NC_DOUBLE : NC_FLOAT;
        check_nc(nc_def_var(nc, nm, ty, four ? 4 : 3, four ? dims4 : dims3, &v[k]), nm);
        size_t c3[3] = {2, 5, 6}, c4[4] = {1, 3, 4, 5}, one[3] = {NT, NY, NX};
        if (strcmp(nm, "contiguous") == 0) {
            check_nc(nc_def_var_chunking(nc, v[k], NC_CONTIGUOUS, NULL), nm);
            continue;
        }
        check_nc(nc_def_var_chunking(nc, v[k], NC_CHUNKED,
                                     four                         ? c4
                                     : strcmp(nm, "deflate") == 0 ? one
                                                                  : c3),
                 nm);
        if (strcmp(nm, "shuffle_deflate") == 0 || strcmp(nm, "depth_first") == 0 ||
            strcmp(nm, "double") == 0 || strcmp(nm, "half_written") == 0 ||
            strcmp(nm, "big_endian") == 0 || strcmp(nm, "fletcher32") == 0)
            check_nc(nc_def_var_deflate(nc, v[k], 1, 1, 2), nm);
        else if (strcmp(nm, "deflate") == 0)
            check_nc(nc_def_var_deflate(nc, v[k], 0, 1, 9), nm);
        else if (strcmp(nm, "shuffle") == 0)
            check_nc(nc_def_var_deflate(nc, v[k], 1, 0, 0), nm);
        if (strcmp(nm, "fletcher32") == 0)
            check_nc(nc_def_var_fletcher32(nc, v[k], NC_FLETCHER32), nm);
        if (strcmp(nm, "big_endian") == 0)
            check_nc(nc_def_var_endian(nc, v[k], NC_ENDIAN_BIG), nm);
    }
    check_nc(nc_enddef(nc), "enddef");
    float *f = malloc(NT * NY * NX * sizeof *f);
    double *d = malloc(NT * NY * NX * sizeof *d);
    cr_assert(f && d);
    for (int k = 0; k < NLAYOUT; k++) {
        for (size_t t = 0; t < NT; t++)
            for (size_t y = 0; y < NY; y++)
                for (size_t x = 0; x < NX; x++) {
                    f[(t * NY + y) * NX + x] = value(t, y, x, k);
                    d[(t * NY + y) * NX + x] = (double)value(t, y, x, k) / 3.0;
                }
        const char *nm = LAYOUTS[k].name;
        if (strcmp(nm, "double") == 0)
            check_nc(nc_put_var_double(nc, v[k], d), nm);
        else if (strcmp(nm, "half_written") == 0) {
            size_t st[3] = {0, 0, 0}, ct[3] = {3, NY, NX}; /* time steps 3-6 never written */
            check_nc(nc_put_vara_float(nc, v[k], st, ct, f), nm);
        } else
            check_nc(nc_put_var_float(nc, v[k], f), nm);
    }
    check_nc(nc_close(nc), "close");
    free(f);
    free(d);
}

/* Hyperslabs of a (NT, NY, NX) variable: whole, a point, single chunks,
 * ranges from and to the middle of chunks, edges. */
static const size_t SLABS[][6] = {
    {0, 0, 0, NT, NY, NX}, {0, 0, 0, 1, 1, 1},  {6, 12, 16, 1, 1, 1}, {2, 5, 6, 2, 5, 6},
    {1, 3, 4, 5, 8, 11},   {0, 4, 5, NT, 2, 2}, {3, 0, 0, 1, NY, NX}, {5, 7, 1, 2, 6, 16},
    {0, 12, 0, NT, 1, NX}, {4, 2, 11, 3, 9, 6},
};
#define NSLAB ((int)(sizeof SLABS / sizeof SLABS[0]))

Test(nc4_direct, same_values_as_netcdf_or_declined)
{
    char path[64];
    make_fixture(path, sizeof path);
    omp_set_num_threads(2); /* chunks inflated on two threads (make test sets one) */
    zm_nc4_direct *d = zm_nc4_direct_open(path);
    cr_assert(d != NULL, "a netCDF-4 file is an HDF5 file: the reader must open it");
    int nc;
    check_nc(nc_open(path, NC_NOWRITE, &nc), "open");
    float *a = malloc(NT * NY * NX * sizeof *a), *b = malloc(NT * NY * NX * sizeof *b);
    cr_assert(a && b);
    int compared = 0, nans = 0;
    for (int k = 0; k < NLAYOUT; k++) {
        const char *nm = LAYOUTS[k].name;
        int four = strcmp(nm, "depth_first") == 0, v;
        check_nc(nc_inq_varid(nc, nm, &v), nm);
        for (int s = 0; s < NSLAB; s++) {
            size_t st[4], ct[4], len[4] = {1, NT, NY, NX};
            int o = four ? 1 : 0;
            st[0] = 0;
            ct[0] = 1;
            for (int j = 0; j < 3; j++) {
                st[o + j] = SLABS[s][j];
                ct[o + j] = SLABS[s][3 + j];
            }
            size_t n = ct[o] * ct[o + 1] * ct[o + 2];
            memset(a, 0xA5, n * sizeof *a);
            int got =
                zm_nc4_direct_read_float(d, nm, four ? 4 : 3, four ? len : len + 1, st, ct, a);
            int want = LAYOUTS[k].taken >= 0 ? LAYOUTS[k].taken : st[o] + ct[o] <= 4;
            cr_assert_eq(got, want, "%s, hyperslab %d: reader %s it", nm, s,
                         got ? "took" : "declined");
            if (!got)
                continue;
            check_nc(nc_get_vara_float(nc, v, st, ct, b), nm);
            for (size_t i = 0; i < n; i++)
                nans += isnan(b[i]) != 0;
            cr_assert(memcmp(a, b, n * sizeof *a) == 0,
                      "%s, hyperslab %d: values differ from nc_get_vara_float", nm, s);
            compared++;
        }
    }
    cr_assert_eq(compared, 5 * NSLAB + 3); /* half_written: the 3 hyperslabs within steps 0-3 */
    cr_assert_gt(nans, 0, "the fixture's NaNs must be read too");
    /* a hyperslab beyond the variable, or a name that is not a dataset */
    size_t len[3] = {NT, NY, NX}, st[3] = {0, 0, 0}, ct[3] = {NT + 1, NY, NX};
    cr_assert_eq(zm_nc4_direct_read_float(d, "shuffle_deflate", 3, len, st, ct, a), 0);
    ct[0] = NT;
    cr_assert_eq(zm_nc4_direct_read_float(d, "no_such_variable", 3, len, st, ct, a), 0);
    size_t wrong[3] = {NT, NY, NX + 1}; /* not the dataset's shape */
    cr_assert_eq(zm_nc4_direct_read_float(d, "shuffle_deflate", 3, wrong, st, ct, a), 0);
    nc_close(nc);
    zm_nc4_direct_close(d);
    free(a);
    free(b);
    unlink(path);
}

/* A damaged chunk (bytes flipped inside its deflate stream) is declined,
 * so that netCDF reads the variable and reports the damage; hyperslabs
 * that do not touch it are still read directly. */
Test(nc4_direct, damaged_chunk_is_left_to_netcdf)
{
    char path[64];
    make_fixture(path, sizeof path);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    cr_assert(f >= 0);
    hid_t ds = H5Dopen2(f, "shuffle_deflate", H5P_DEFAULT);
    cr_assert(ds >= 0);
    hsize_t off[3] = {2, 5, 6}, size = 0;
    haddr_t addr = 0;
    unsigned mask = 0;
    cr_assert(H5Dget_chunk_info_by_coord(ds, off, &mask, &addr, &size) >= 0 && size > 16);
    H5Dclose(ds);
    H5Fclose(f);
    FILE *fp = fopen(path, "r+b");
    cr_assert(fp);
    unsigned char b[8];
    cr_assert(fseek(fp, (long)(addr + size / 2), SEEK_SET) == 0 && fread(b, 1, 8, fp) == 8);
    for (int k = 0; k < 8; k++)
        b[k] ^= 0xFF;
    cr_assert(fseek(fp, (long)(addr + size / 2), SEEK_SET) == 0 && fwrite(b, 1, 8, fp) == 8);
    fclose(fp);
    zm_nc4_direct *d = zm_nc4_direct_open(path);
    cr_assert(d);
    float *a = malloc(NT * NY * NX * sizeof *a);
    cr_assert(a);
    size_t len[3] = {NT, NY, NX}, st[3] = {0, 0, 0};
    cr_assert_eq(zm_nc4_direct_read_float(d, "shuffle_deflate", 3, len, st, len, a), 0,
                 "a damaged chunk must be left to netCDF");
    size_t st2[3] = {0, 0, 0}, ct2[3] = {2, NY, NX}; /* time steps 0-1: other chunks */
    cr_assert_eq(zm_nc4_direct_read_float(d, "shuffle_deflate", 3, len, st2, ct2, a), 1);
    zm_nc4_direct_close(d);
    int nc, v;
    check_nc(nc_open(path, NC_NOWRITE, &nc), "open");
    check_nc(nc_inq_varid(nc, "shuffle_deflate", &v), "varid");
    cr_assert_neq(nc_get_vara_float(nc, v, st, len, a), NC_NOERR,
                  "netCDF reports the damaged chunk");
    nc_close(nc);
    free(a);
    unlink(path);
}

Test(nc4_direct, declines_files_that_are_not_hdf5)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/zm_nc4direct_XXXXXX");
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    close(fd);
    int nc, dx, v;
    check_nc(nc_create(path, NC_CLOBBER, &nc), "create classic");
    check_nc(nc_def_dim(nc, "x", 3, &dx), "dim");
    check_nc(nc_def_var(nc, "v", NC_FLOAT, 1, &dx, &v), "var");
    check_nc(nc_close(nc), "close");
    cr_assert_null(zm_nc4_direct_open(path), "a netCDF-3 file is not HDF5");
    cr_assert_null(zm_nc4_direct_open("/nonexistent/zm.nc"));
    zm_nc4_direct_close(NULL);
    size_t len = 3, st = 0, ct = 3;
    float out[3];
    cr_assert_eq(zm_nc4_direct_read_float(NULL, "v", 1, &len, &st, &ct, out), 0);
    unlink(path);
}

/* A real forecast file: Copernicus GLO12 surface currents coarsened to 1 deg
 * (float, NaN over land; shared/data/MANIFEST.md). */
Test(nc4_direct, real_currents_file_same_as_netcdf)
{
    const char *path = DATA_DIR "/cmems-currents_global-1deg_2024-01.nc";
    if (access(path, R_OK) != 0) {
        cr_skip_test("%s not found (../shared/data is absent)", path);
        return;
    }
    int nc, v, nd, dimids[NC_MAX_VAR_DIMS];
    check_nc(nc_open(path, NC_NOWRITE, &nc), path);
    check_nc(nc_inq_varid(nc, "uo", &v), "uo");
    check_nc(nc_inq_varndims(nc, v, &nd), "uo");
    check_nc(nc_inq_vardimid(nc, v, dimids), "uo");
    size_t len[NC_MAX_VAR_DIMS], st[NC_MAX_VAR_DIMS], n = 1;
    for (int k = 0; k < nd; k++) {
        nc_inq_dimlen(nc, dimids[k], &len[k]);
        st[k] = 0;
        n *= len[k];
    }
    float *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    cr_assert(a && b);
    zm_nc4_direct *d = zm_nc4_direct_open(path);
    cr_assert(d != NULL);
    int got = zm_nc4_direct_read_float(d, "uo", nd, len, st, len, a);
    check_nc(nc_get_vara_float(nc, v, st, len, b), "uo");
    if (got)
        cr_assert(memcmp(a, b, n * sizeof *a) == 0, "uo: values differ from nc_get_vara_float");
    else
        cr_log_info("uo of %s: not in a layout the direct reader takes (read through netCDF)",
                    path);
    zm_nc4_direct_close(d);
    nc_close(nc);
    free(a);
    free(b);
}
