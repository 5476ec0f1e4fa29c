/* Tests of the direct chunk reader for netCDF-4 variables
 * (src/core/nc4_direct.c): for every storage layout netCDF-C can write,
 * either the reader declines it or its values equal nc_get_vara_float's (as
 * floats) and nc_get_vara_double's (as doubles) bit for bit, over
 * hyperslabs that start, end and cross chunks anywhere.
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

#include "../src/core/nc4_direct.h"

#define DATA_DIR ZM_SOURCE_DIR "/../shared/data"

#define NT 7
#define NY 13
#define NX 17

/* the variables of the fixture, their type and whether the reader takes
 * them as floats and as doubles (-1: half_written, below) */
typedef struct layout {
    const char *name;
    nc_type type;
    int as_float, as_double;
} layout;

static const layout LAYOUTS[] = {
    /* chunks 2 x 5 x 6: partial chunks at every far edge */
    {"shuffle_deflate", NC_FLOAT, 1, 1},
    {"deflate", NC_FLOAT, 1, 1},      /* one chunk, level 9 */
    {"shuffle", NC_FLOAT, 1, 1},      /* shuffle without deflate */
    {"plain_chunks", NC_FLOAT, 1, 1}, /* chunked, no filter */
    {"depth_first", NC_FLOAT, 1, 1},  /* 4-D, a size-1 dimension first (Copernicus) */
    {"fletcher32", NC_FLOAT, 0, 0},   /* a checksum filter: not taken */
    {"big_endian", NC_FLOAT, 0, 0},   /* floats stored big-endian: not taken */
    {"contiguous", NC_FLOAT, 0, 0},   /* not chunked: not taken */
    {"double", NC_DOUBLE, 0, 1},      /* doubles: as doubles only */
    {"short_packed", NC_SHORT, 0, 1}, /* packed shorts (HYCOM, GEBCO): raw, as doubles */
    {"int32", NC_INT, 0, 1},          /* 32-bit integers, deflate only */
    {"byte", NC_BYTE, 0, 0},          /* a type not taken */
    /* time steps 3-6 never written: the chunks of steps 4-6 are not in the
     * file (declined), those of 0-3 are (step 3 filled) */
    {"half_written", NC_FLOAT, -1, -1},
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
        nc_type ty = LAYOUTS[k].type;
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
            strcmp(nm, "big_endian") == 0 || strcmp(nm, "fletcher32") == 0 ||
            strcmp(nm, "short_packed") == 0 || strcmp(nm, "byte") == 0)
            check_nc(nc_def_var_deflate(nc, v[k], 1, 1, 2), nm);
        else if (strcmp(nm, "deflate") == 0 || strcmp(nm, "int32") == 0)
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
    short *sh = malloc(NT * NY * NX * sizeof *sh);
    int *in = malloc(NT * NY * NX * sizeof *in);
    signed char *by = malloc(NT * NY * NX * sizeof *by);
    cr_assert(f && d && sh && in && by);
    for (int k = 0; k < NLAYOUT; k++) {
        for (size_t t = 0; t < NT; t++)
            for (size_t y = 0; y < NY; y++)
                for (size_t x = 0; x < NX; x++) {
                    size_t i = (t * NY + y) * NX + x;
                    float vv = value(t, y, x, k);
                    f[i] = vv;
                    d[i] = (double)vv / 3.0;
                    /* packed: -32767 (the fill) where missing, negatives too */
                    sh[i] = isnan(vv) ? (short)-32767 : (short)lrintf(vv * 900.0f);
                    in[i] = isnan(vv) ? -2147483647 : (int)lrintf(vv * 1e5f);
                    by[i] = isnan(vv) ? (signed char)-127 : (signed char)lrintf(vv * 3.0f);
                }
        const char *nm = LAYOUTS[k].name;
        if (strcmp(nm, "double") == 0)
            check_nc(nc_put_var_double(nc, v[k], d), nm);
        else if (strcmp(nm, "short_packed") == 0)
            check_nc(nc_put_var_short(nc, v[k], sh), nm);
        else if (strcmp(nm, "int32") == 0)
            check_nc(nc_put_var_int(nc, v[k], in), nm);
        else if (strcmp(nm, "byte") == 0)
            check_nc(nc_put_var_schar(nc, v[k], by), nm);
        else if (strcmp(nm, "half_written") == 0) {
            size_t st[3] = {0, 0, 0}, ct[3] = {3, NY, NX}; /* time steps 3-6 never written */
            check_nc(nc_put_vara_float(nc, v[k], st, ct, f), nm);
        } else
            check_nc(nc_put_var_float(nc, v[k], f), nm);
    }
    check_nc(nc_close(nc), "close");
    free(f);
    free(d);
    free(sh);
    free(in);
    free(by);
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
    double *da = malloc(NT * NY * NX * sizeof *da), *db = malloc(NT * NY * NX * sizeof *db);
    cr_assert(a && b && da && db);
    int compared = 0, compared_d = 0, nans = 0;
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
            int within = st[o] + ct[o] <= 4; /* half_written: steps 0-3 only */
            int want = LAYOUTS[k].as_float >= 0 ? LAYOUTS[k].as_float : within;
            cr_assert_eq(got, want, "%s, hyperslab %d: reader %s it as floats", nm, s,
                         got ? "took" : "declined");
            if (got) {
                check_nc(nc_get_vara_float(nc, v, st, ct, b), nm);
                for (size_t i = 0; i < n; i++)
                    nans += isnan(b[i]) != 0;
                cr_assert(memcmp(a, b, n * sizeof *a) == 0,
                          "%s, hyperslab %d: values differ from nc_get_vara_float", nm, s);
                compared++;
            }
            memset(da, 0xA5, n * sizeof *da);
            got = zm_nc4_direct_read_double(d, nm, four ? 4 : 3, four ? len : len + 1, st, ct, da);
            want = LAYOUTS[k].as_double >= 0 ? LAYOUTS[k].as_double : within;
            cr_assert_eq(got, want, "%s, hyperslab %d: reader %s it as doubles", nm, s,
                         got ? "took" : "declined");
            if (got) {
                check_nc(nc_get_vara_double(nc, v, st, ct, db), nm);
                cr_assert(memcmp(da, db, n * sizeof *da) == 0,
                          "%s, hyperslab %d: values differ from nc_get_vara_double", nm, s);
                compared_d++;
            }
        }
    }
    /* floats: five layouts, and half_written's 3 hyperslabs within steps 0-3;
     * doubles: those and the double, short and int layouts */
    cr_assert_eq(compared, 5 * NSLAB + 3);
    cr_assert_eq(compared_d, 8 * NSLAB + 3);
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
    free(da);
    free(db);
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
 * (float, NaN over land; shared/data/MANIFEST.md), stored contiguous
 * (ncdump -hs: _Storage "contiguous"): declined, so netCDF reads it. */
Test(nc4_direct, real_contiguous_file_is_declined)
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
    cr_assert_eq(zm_nc4_direct_read_float(d, "uo", nd, len, st, len, a), 0,
                 "uo is contiguous: the direct reader must leave it to netCDF");
    check_nc(nc_get_vara_float(nc, v, st, len, b), "uo");
    zm_nc4_direct_close(d);
    nc_close(nc);
    free(a);
    free(b);
}

/* A real bathymetry tile: ETOPO 2022 30" over the Dover Strait (float z,
 * chunked 240 x 120, shuffle and deflate level 5; shared/data/MANIFEST.md),
 * read as the bathymetry reader reads it (doubles), whole and a window that
 * starts inside the chunk. */
Test(nc4_direct, real_etopo_tile_same_as_netcdf)
{
    const char *path = DATA_DIR "/etopo2022_dover-strait.nc";
    if (access(path, R_OK) != 0) {
        cr_skip_test("%s not found (../shared/data is absent)", path);
        return;
    }
    int nc, v;
    check_nc(nc_open(path, NC_NOWRITE, &nc), path);
    check_nc(nc_inq_varid(nc, "z", &v), "z");
    size_t len[2] = {240, 120}, st[2] = {0, 0}, st2[2] = {17, 33}, ct2[2] = {200, 61};
    double *a = malloc(240 * 120 * sizeof *a), *b = malloc(240 * 120 * sizeof *b);
    cr_assert(a && b);
    zm_nc4_direct *d = zm_nc4_direct_open(path);
    cr_assert(d != NULL);
    cr_assert_eq(zm_nc4_direct_read_double(d, "z", 2, len, st, len, a), 1,
                 "a shuffled and deflated float tile: the reader takes it");
    check_nc(nc_get_vara_double(nc, v, st, len, b), "z");
    cr_assert(memcmp(a, b, 240 * 120 * sizeof *a) == 0, "z differs from nc_get_vara_double");
    cr_assert_eq(zm_nc4_direct_read_double(d, "z", 2, len, st2, ct2, a), 1);
    check_nc(nc_get_vara_double(nc, v, st2, ct2, b), "z window");
    cr_assert(memcmp(a, b, 200 * 61 * sizeof *a) == 0, "z window differs");
    zm_nc4_direct_close(d);
    nc_close(nc);
    free(a);
    free(b);
}
